//! Accumulation files: an [`Accumulation`] with the [`Settings`] it was rendered with, as one
//! OpenEXR file. `plt render` writes its EXR output and its checkpoints in this form, so any of
//! them can be viewed (the developed image is the file's RGB, the integrator's layers `name.R…`),
//! continued (`--resume`) or merged (`plt merge`).
//!
//! | channels | what |
//! |---|---|
//! | `R`, `G`, `B` (or what the film's `pixelFormat` names: `A`, `Y`, `X`, `prefix.R`, …) | the developed image in the film's `componentFormat` (see [`crate::films::output`]) |
//! | `name.R`, … | the integrator's layers (linear sRGB), in the same component format |
//! | `plt.weight` | Σ w, the filter weights per pixel |
//! | `plt.alpha` | Σ w·α, the weighted coverage |
//! | `plt.sum.X/Y/Z`, `plt.sum.name.X/…` | Σ w·v (XYZ), unnormalised |
//! | `plt.splat.X/Y/Z`, `plt.splat.name.X/…` | the splat film's sums (bdpt's light image), unnormalised |
//!
//! | header attribute | what |
//! |---|---|
//! | `plt.format` | `plt-accumulation 2` |
//! | `plt.output` | the film's output format (`formats;names;component`), which `plt merge` writes again |
//! | `plt.samples` | `seed:block:start-end`, one per merged render, `;`-separated |
//! | `plt.layers` | the layer names, space-separated |
//! | `plt.settings` | `key=value` lines: scene content hash, integrator, film, wavelengths, … |
//! | `plt.settings_hash` | FNV-1a 64 of `plt.settings`, hex |
//!
//! Every sum is float32 whatever the component format, so merging and continuing stay exact. A
//! file is read back only when all of this is present and consistent; anything else is an error
//! naming the file and what was wrong.

use crate::accumulation::{Accumulation, SampleRange};
use crate::films::{block, ComponentFormat, ImageBlock, OutputFormat, SplatFilm};
use crate::render::RenderOptions;
use crate::scene::Scene;
use anyhow::{bail, Context, Result};
use plt_image::ExrChannels;
use std::collections::BTreeMap;
use std::path::Path;

/// The value of `plt.format`.
pub const FORMAT: &str = "plt-accumulation 2";

/// What a render's result depends on besides its samples: compared key by key when a render is
/// continued or merged.
#[derive(Clone, Debug, PartialEq, Eq, Default)]
pub struct Settings(pub BTreeMap<String, String>);

/// FNV-1a, 64 bit: a hash that is the same on every platform and Rust version.
pub fn fnv1a(bytes: &[u8]) -> u64 {
    let mut h = 0xcbf2_9ce4_8422_2325u64;
    for b in bytes {
        h ^= *b as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

impl Settings {
    /// The settings of rendering `scene` (loaded from `tree`, the file `scene_path` with `defines`)
    /// with `opts`. The scene enters as a hash of its whole loaded tree (every plugin and value,
    /// includes and `-D` parameters applied; file paths relative to the scene's folder, so a scene
    /// may be rendered from any working directory); mesh and texture files enter by name.
    pub fn new(
        scene: &Scene,
        tree: &plt_xml::SceneTree,
        scene_path: &Path,
        defines: &[(String, String)],
        opts: &RenderOptions,
    ) -> Self {
        let mut text = format!("{:?}", tree.root);
        if let Some(dir) = scene_path.parent().filter(|d| !d.as_os_str().is_empty()) {
            text = text.replace(&dir.display().to_string(), "<scene dir>");
        }
        let mut m = BTreeMap::new();
        m.insert("scene".into(), format!("{:016x}", fnv1a(text.as_bytes())));
        m.insert(
            "scene file".into(),
            scene_path
                .file_name()
                .map(|f| f.to_string_lossy().into_owned())
                .unwrap_or_default(),
        );
        let d: Vec<String> = defines.iter().map(|(k, v)| format!("{k}={v}")).collect();
        m.insert("defines".into(), d.join(" "));
        m.insert("integrator".into(), format!("{:?}", scene.integrator));
        m.insert("wavelengths".into(), opts.wavelengths.to_string());
        m.insert("strategies".into(), opts.strategy_layers.to_string());
        let f = &scene.film;
        m.insert(
            "film".into(),
            format!(
                "{}x{} crop {}x{}+{}+{}",
                f.width, f.height, f.crop.width, f.crop.height, f.crop.x, f.crop.y
            ),
        );
        m.insert("rfilter".into(), format!("{:?}", f.filter));
        // as stored: ASCII, one line per value
        for v in m.values_mut() {
            *v = plt_image::ascii_escape(&v.replace('\n', " "));
        }
        Settings(m)
    }

    /// `key=value` lines (sorted by key).
    pub fn to_text(&self) -> String {
        let mut s = String::new();
        for (k, v) in &self.0 {
            s.push_str(&format!(
                "{k}={}\n",
                plt_image::ascii_escape(&v.replace('\n', " "))
            ));
        }
        s
    }

    pub fn from_text(text: &str) -> Self {
        Settings(
            text.lines()
                .filter_map(|l| l.split_once('='))
                .map(|(k, v)| (k.to_string(), v.to_string()))
                .collect(),
        )
    }

    pub fn hash(&self) -> u64 {
        fnv1a(self.to_text().as_bytes())
    }

    /// One line per key whose value differs (`key: A vs B`), empty when they agree. The scene file's
    /// name alone is not a difference (a copied or renamed scene is the same scene).
    pub fn differences(&self, other: &Settings) -> Vec<String> {
        let keys: std::collections::BTreeSet<&String> =
            self.0.keys().chain(other.0.keys()).collect();
        keys.into_iter()
            .filter(|k| k.as_str() != "scene file")
            .filter_map(|k| {
                let (a, b) = (self.0.get(k), other.0.get(k));
                (a != b).then(|| {
                    let show = |v: Option<&String>| v.map_or("(none)".to_string(), |v| format!("{v:?}"));
                    if k == "scene" {
                        format!(
                            "scene: the scene's content differs ({} vs {}; a changed file, include or -D parameter)",
                            show(a),
                            show(b)
                        )
                    } else {
                        format!("{k}: {} vs {}", show(a), show(b))
                    }
                })
            })
            .collect()
    }
}

/// The channels of `acc` with the developed image in `output`'s format, as [`write`] stores them.
pub fn to_channels(acc: &Accumulation, settings: &Settings, output: &OutputFormat) -> ExrChannels {
    let (w, h) = (acc.width() as usize, acc.height() as usize);
    let n = w * h;
    let mut ch: Vec<(String, Vec<f32>)> = output.planes(&acc.develop_xyz(0), &acc.develop_alpha());
    for (i, name) in acc.names.iter().enumerate() {
        let img = acc.develop(1 + i);
        for (c, rgb) in ["R", "G", "B"].iter().enumerate() {
            ch.push((
                format!("{name}.{rgb}"),
                img.data.chunks_exact(3).map(|p| p[c]).collect(),
            ));
        }
    }
    let half = match output.component {
        ComponentFormat::Float16 => ch.iter().map(|(n, _)| n.clone()).collect(),
        ComponentFormat::Float32 => Vec::new(),
    };
    let stride = block::stride(acc.names.len());
    let data = acc.film.data();
    ch.push((
        "plt.weight".into(),
        data.chunks_exact(stride).map(|p| p[0]).collect(),
    ));
    ch.push((
        "plt.alpha".into(),
        data.chunks_exact(stride).map(|p| p[1]).collect(),
    ));
    let image_names: Vec<String> = std::iter::once(String::new())
        .chain(acc.names.iter().map(|n| format!("{n}.")))
        .collect();
    for (i, prefix) in image_names.iter().enumerate() {
        for (c, xyz) in ["X", "Y", "Z"].iter().enumerate() {
            ch.push((
                format!("plt.sum.{prefix}{xyz}"),
                data.chunks_exact(stride)
                    .map(|p| p[2 + 3 * i + c])
                    .collect(),
            ));
        }
    }
    if acc.splatting() {
        let sstride = 3 * (1 + acc.names.len());
        let sdata = acc.splats.data();
        for (i, prefix) in image_names.iter().enumerate() {
            for (c, xyz) in ["X", "Y", "Z"].iter().enumerate() {
                ch.push((
                    format!("plt.splat.{prefix}{xyz}"),
                    sdata.chunks_exact(sstride).map(|p| p[3 * i + c]).collect(),
                ));
            }
        }
    }
    debug_assert!(ch.iter().all(|(_, v)| v.len() == n));
    let samples: Vec<String> = acc
        .ranges
        .iter()
        .map(|r| format!("{}:{}:{}-{}", r.seed, r.block, r.start, r.end))
        .collect();
    let text = settings.to_text();
    ExrChannels {
        width: w,
        height: h,
        channels: ch,
        half,
        attributes: vec![
            ("plt.format".into(), FORMAT.into()),
            ("plt.output".into(), output.to_text()),
            ("plt.samples".into(), samples.join(";")),
            ("plt.layers".into(), acc.names.join(" ")),
            (
                "plt.settings_hash".into(),
                format!("{:016x}", fnv1a(text.as_bytes())),
            ),
            ("plt.settings".into(), text),
        ],
    }
}

/// Writes `acc` and its settings to `path` atomically (temporary file, then rename): a reader, or
/// a render killed while writing, never sees a partial file. The developed image is written in
/// `output`'s format.
pub fn write(
    path: &Path,
    acc: &Accumulation,
    settings: &Settings,
    output: &OutputFormat,
) -> Result<()> {
    plt_image::write_exr_channels(path, &to_channels(acc, settings, output))
}

/// What an accumulation file holds.
pub struct Stored {
    pub acc: Accumulation,
    pub settings: Settings,
    /// The output format its image was written in.
    pub output: OutputFormat,
}

/// Reads an accumulation file; `filter` is the reconstruction filter of the scene it will be used
/// with (the splat film needs its integral; the settings comparison checks it is the same filter).
pub fn read(path: &Path, filter: &crate::rfilters::RFilter) -> Result<(Accumulation, Settings)> {
    read_stored(path, filter).map(|s| (s.acc, s.settings))
}

/// [`read`], with the file's output format.
pub fn read_stored(path: &Path, filter: &crate::rfilters::RFilter) -> Result<Stored> {
    let c = plt_image::read_exr_channels(path)?;
    from_channels(&c, filter).with_context(|| {
        format!(
            "{}: not a usable plt render or checkpoint (expected an EXR written by plt render)",
            path.display()
        )
    })
}

/// Parses `seed:block:start-end`.
fn parse_range(s: &str) -> Option<SampleRange> {
    let mut it = s.split(':');
    let seed = it.next()?.parse().ok()?;
    let block = it.next()?.parse().ok()?;
    let (a, b) = it.next()?.split_once('-')?;
    let (start, end) = (a.parse().ok()?, b.parse().ok()?);
    (it.next().is_none() && block > 0 && start <= end).then_some(SampleRange {
        seed,
        block,
        start,
        end,
    })
}

fn from_channels(c: &ExrChannels, filter: &crate::rfilters::RFilter) -> Result<Stored> {
    let attr = |k: &str| {
        c.attribute(k)
            .with_context(|| format!("the header has no {k}"))
    };
    let format = attr("plt.format")?;
    if format != FORMAT {
        bail!("plt.format is {format:?}, expected {FORMAT:?}");
    }
    let text = attr("plt.settings")?;
    let hash = attr("plt.settings_hash")?;
    if hash != format!("{:016x}", fnv1a(text.as_bytes())) {
        bail!("plt.settings_hash {hash} does not match plt.settings (the header was altered)");
    }
    let out_text = attr("plt.output")?;
    let output = OutputFormat::from_text(out_text)
        .with_context(|| format!("bad plt.output {out_text:?}"))?;
    let samples = attr("plt.samples")?;
    let ranges: Vec<SampleRange> = samples
        .split(';')
        .map(|s| parse_range(s).with_context(|| format!("bad plt.samples entry {s:?}")))
        .collect::<Result<_>>()?;
    if ranges.is_empty() {
        bail!("plt.samples lists no samples");
    }
    let names: Vec<String> = attr("plt.layers")?
        .split_whitespace()
        .map(str::to_string)
        .collect();
    let (w, h) = (c.width as u32, c.height as u32);
    let plane = |name: &str| {
        c.channel(name)
            .with_context(|| format!("channel {name} is missing"))
    };
    let prefixes: Vec<String> = std::iter::once(String::new())
        .chain(names.iter().map(|n| format!("{n}.")))
        .collect();
    let weight = plane("plt.weight")?;
    let alpha = plane("plt.alpha")?;
    let mut sums = Vec::new();
    for p in &prefixes {
        for xyz in ["X", "Y", "Z"] {
            sums.push(plane(&format!("plt.sum.{p}{xyz}"))?);
        }
    }
    let npix = c.width * c.height;
    let mut data = Vec::with_capacity(npix * (2 + sums.len()));
    for i in 0..npix {
        data.push(weight[i]);
        data.push(alpha[i]);
        data.extend(sums.iter().map(|s| s[i]));
    }
    if !data.iter().all(|v| v.is_finite()) {
        bail!("the sums hold non-finite values");
    }
    let film =
        ImageBlock::from_data(w, h, names.len(), data).context("the sums have the wrong size")?;
    let splatting = c.channel("plt.splat.X").is_some();
    let splats = if splatting {
        let mut planes = Vec::new();
        for p in &prefixes {
            for xyz in ["X", "Y", "Z"] {
                planes.push(plane(&format!("plt.splat.{p}{xyz}"))?);
            }
        }
        let mut data = Vec::with_capacity(npix * planes.len());
        for i in 0..npix {
            data.extend(planes.iter().map(|s| s[i]));
        }
        SplatFilm::from_data(w, h, names.len(), filter, data)
            .context("the splat sums have the wrong size")?
    } else {
        SplatFilm::new(0, 0, names.len(), filter)
    };
    Ok(Stored {
        acc: Accumulation {
            film,
            splats,
            names,
            ranges,
        },
        settings: Settings::from_text(text),
        output,
    })
}
