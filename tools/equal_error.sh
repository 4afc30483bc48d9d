#!/usr/bin/env bash
# Equal-error time ratios from `plt converge` output folders (converge.csv), each setting against the
# first: for an unbiased estimator relMSE·t is a constant of the setting, so the time a setting needs
# for a given relMSE, relative to the first setting's, is the ratio of those constants (geometric mean
# over the budgets). Split into cost per sample (t/spp) and variance per sample (relMSE·spp), the
# second of which does not depend on how loaded the machine was. relMSE (per pixel, relative to the
# reference) compares renders of unlike brightness (an analyser, diffraction orders) fairly; with
# `--own-reference` each setting is measured against its own converged image.
#
#   plt converge SCENE.xml --own-reference --set integrator=bdpt,bdpt_plt -o DIR; tools/equal_error.sh DIR...
set -euo pipefail
[ $# -ge 1 ] || { sed -n '2,9p' "$0"; exit 2; }
printf '%-22s %-36s %9s %9s %9s %9s\n' scene setting ms/spp cost var/spp time
for d in "$@"; do
  awk -F, -v scene="$(basename "$d")" '
    NR > 1 {
      s = $1; gsub(/"/, "", s)
      if (!(s in n)) order[++k] = s
      n[s]++; lt[s] += log($7 * $3); lv[s] += log($7 * $4)
      t[s] += $3; spp[s] += $4
    }
    END {
      b = order[1]
      cb = t[b] / spp[b]; vb = exp(lv[b] / n[b]); eb = exp(lt[b] / n[b])
      for (i = 1; i <= k; i++) {
        s = order[i]
        printf "%-22s %-36s %9.1f %9.2f %9.2f %9.2f\n", scene, s, 1e3 * t[s] / spp[s], (t[s] / spp[s]) / cb,
          exp(lv[s] / n[s]) / vb, exp(lt[s] / n[s]) / eb
      }
    }' "$d/converge.csv"
done
