//! Triangle meshes: validation, `toWorld`, Mitsuba 0.6's normal rules (`faceNormals`, `flipNormals`,
//! generated angle-weighted vertex normals, `maxSmoothAngle` re-clustering) and orientation.
//!
//! Every mesh loader produces a [`RawMesh`] in object space and calls [`RawMesh::finish`], which
//! applies, in Mitsuba 0.6's order (`TriMesh::configure`, `computeNormals`, `rebuildTopology`):
//! 1. validation: finite positions/normals/uvs and in-range indices, else an error;
//! 2. `toWorld` (positions by the matrix, normals by its inverse transpose);
//! 3. `maxSmoothAngle`: vertices shared by faces whose normals differ by more than the angle are split,
//!    the file's normals dropped and regenerated;
//! 4. `faceNormals` drops vertex normals (and `flipNormals` then reverses the winding); otherwise
//!    missing normals are generated (Thürmer & Wüthrich 1998, angle-weighted), and `flipNormals`
//!    negates them;
//! 5. degenerate (zero-area) triangles are dropped with a warning;
//! 6. triangles whose winding disagrees with their vertex normals are re-wound, so that the geometric
//!    normal (from the winding) always lies on the side of the shading normals. Mitsuba 0.6 keeps the
//!    winding and lets the two disagree; its emitters and BSDFs follow the shading normal, and so does
//!    our `ng`, which makes `flipNormals` act on both.

use crate::parallel;
use glam::{DMat3, DMat4, DVec3, Vec2, Vec3};
use std::collections::HashMap;

/// A validated, world-space triangle mesh.
#[derive(Clone, Debug, Default)]
pub struct TriangleMesh {
    /// For messages: the file (and sub-mesh) it came from, or the plugin name.
    pub name: String,
    pub positions: Vec<Vec3>,
    pub normals: Option<Vec<Vec3>>,
    pub uvs: Option<Vec<Vec2>>,
    /// Linear RGB vertex colours (PLY `red`, `green`, `blue`), for `vertexcolors`.
    pub colors: Option<Vec<[f32; 3]>>,
    pub indices: Vec<[u32; 3]>,
    /// Non-fatal problems found while loading (dropped triangles, ...).
    pub warnings: Vec<String>,
}

impl TriangleMesh {
    pub fn num_triangles(&self) -> usize {
        self.indices.len()
    }

    pub fn vertices(&self, tri: usize) -> [Vec3; 3] {
        let [a, b, c] = self.indices[tri];
        [
            self.positions[a as usize],
            self.positions[b as usize],
            self.positions[c as usize],
        ]
    }

    /// Bytes of its vertex and index data.
    pub fn memory_bytes(&self) -> u64 {
        let v3 = std::mem::size_of::<Vec3>();
        (self.positions.len() * v3
            + self.normals.as_ref().map_or(0, |n| n.len() * v3)
            + self.uvs.as_ref().map_or(0, |u| u.len() * 8)
            + self.colors.as_ref().map_or(0, |c| c.len() * 12)
            + self.indices.len() * 12) as u64
    }

    pub fn triangle_area(&self, tri: usize) -> f32 {
        self.triangle_area_of(self.indices[tri])
    }

    /// The area of the triangle of vertex indices `idx`.
    pub fn triangle_area_of(&self, idx: [u32; 3]) -> f32 {
        let [p0, p1, p2] = idx.map(|i| self.positions[i as usize]);
        0.5 * (p1 - p0).cross(p2 - p0).length()
    }
}

/// How a mesh is to be finished: the shape's common parameters.
#[derive(Clone, Debug)]
pub struct MeshOptions {
    pub to_world: DMat4,
    pub flip_normals: bool,
    pub face_normals: bool,
    pub max_smooth_angle_deg: Option<f64>,
    /// Reverse the winding when `to_world` mirrors (negative determinant), as Mitsuba's serialized
    /// loader and rectangle do.
    pub mirror_swaps_winding: bool,
}

impl Default for MeshOptions {
    fn default() -> Self {
        MeshOptions {
            to_world: DMat4::IDENTITY,
            flip_normals: false,
            face_normals: false,
            max_smooth_angle_deg: None,
            mirror_swaps_winding: false,
        }
    }
}

/// A mesh as read from a file, in object space, not yet validated.
#[derive(Clone, Debug, Default)]
pub struct RawMesh {
    pub positions: Vec<DVec3>,
    pub normals: Option<Vec<DVec3>>,
    pub uvs: Option<Vec<Vec2>>,
    /// Linear RGB vertex colours.
    pub colors: Option<Vec<[f32; 3]>>,
    pub indices: Vec<[u32; 3]>,
}

impl RawMesh {
    /// Validates and finishes the mesh; errors are messages without the file name (the caller
    /// prefixes it).
    pub fn finish(mut self, name: &str, opts: &MeshOptions) -> Result<TriangleMesh, String> {
        let n = self.positions.len();
        for (i, p) in self.positions.iter().enumerate() {
            if !p.is_finite() {
                return Err(format!("vertex {i} has a non-finite position {p}"));
            }
        }
        if let Some(ns) = &self.normals {
            if ns.len() != n {
                return Err(format!("{} normals for {n} vertices", ns.len()));
            }
            if let Some(i) = ns.iter().position(|v| !v.is_finite()) {
                return Err(format!("vertex {i} has a non-finite normal {}", ns[i]));
            }
        }
        if let Some(uvs) = &self.uvs {
            if uvs.len() != n {
                return Err(format!(
                    "{} texture coordinates for {n} vertices",
                    uvs.len()
                ));
            }
            if let Some(i) = uvs.iter().position(|v| !v.is_finite()) {
                return Err(format!(
                    "vertex {i} has non-finite texture coordinates {}",
                    uvs[i]
                ));
            }
        }
        if let Some(cs) = &self.colors {
            if cs.len() != n {
                return Err(format!("{} vertex colours for {n} vertices", cs.len()));
            }
        }
        for (t, tri) in self.indices.iter().enumerate() {
            if let Some(&bad) = tri.iter().find(|&&i| i as usize >= n) {
                return Err(format!(
                    "triangle {t} references vertex {bad}, but there are only {n} vertices"
                ));
            }
        }

        // toWorld.
        let m = opts.to_world;
        if m != DMat4::IDENTITY {
            let m3 = DMat3::from_mat4(m);
            let normal_m = m3.inverse().transpose();
            for p in &mut self.positions {
                *p = m.transform_point3(*p);
            }
            if let Some(ns) = &mut self.normals {
                for v in ns.iter_mut() {
                    *v = (normal_m * *v).normalize_or_zero();
                }
            }
            if opts.mirror_swaps_winding && m3.determinant() < 0.0 {
                for t in &mut self.indices {
                    t.swap(0, 1);
                }
            }
            if let Some(i) = self.positions.iter().position(|p| !p.is_finite()) {
                return Err(format!("vertex {i} is not finite after toWorld"));
            }
        }

        if let Some(angle) = opts.max_smooth_angle_deg {
            self.rebuild_topology(angle);
        }

        let mut warnings = Vec::new();
        if opts.face_normals {
            self.normals = None;
            if opts.flip_normals {
                for t in &mut self.indices {
                    t.swap(0, 1);
                }
            }
        } else if let Some(ns) = &mut self.normals {
            if opts.flip_normals {
                for v in ns.iter_mut() {
                    *v = -*v;
                }
            }
        } else {
            let mut ns = angle_weighted_normals(&self.positions, &self.indices);
            if opts.flip_normals {
                for v in ns.iter_mut() {
                    *v = -*v;
                }
            }
            self.normals = Some(ns);
        }

        // Convert to f32 and drop degenerate triangles (zero area in single precision: those are
        // the ones the intersector cannot hit consistently and sampling cannot use).
        let positions = parallel::map(&self.positions, |p| p.as_vec3());
        let normals = (self.normals).map(|ns| parallel::map(&ns, |v| v.as_vec3()));
        let before = self.indices.len();
        let mut indices = parallel::filter(&self.indices, |t| {
            let [p0, p1, p2] = t.map(|i| positions[i as usize]);
            let c = (p1 - p0).cross(p2 - p0);
            c.length_squared() > 0.0 && c.is_finite()
        });
        if indices.len() < before {
            warnings.push(format!(
                "{name}: dropped {} degenerate (zero-area) triangle(s) of {before}",
                before - indices.len()
            ));
        }
        if indices.is_empty() {
            warnings.push(format!("{name}: the mesh has no triangles"));
        }

        // Orientation: the winding follows the vertex normals.
        if let Some(ns) = &normals {
            parallel::for_each_mut(&mut indices, |t| {
                let [p0, p1, p2] = t.map(|i| positions[i as usize]);
                let ng = (p1 - p0).cross(p2 - p0);
                let nsum = ns[t[0] as usize] + ns[t[1] as usize] + ns[t[2] as usize];
                if ng.dot(nsum) < 0.0 {
                    t.swap(1, 2);
                }
            });
        }

        Ok(TriangleMesh {
            name: name.to_string(),
            positions,
            normals,
            uvs: self.uvs,
            colors: self.colors,
            indices,
            warnings,
        })
    }

    /// A unit icosphere (20·4^level triangles): a closed mesh whose vertices are shared by 5 or 6
    /// triangles. For tests and benchmarks.
    pub fn icosphere(level: u32) -> RawMesh {
        let t = (1.0 + 5f64.sqrt()) / 2.0;
        let mut p: Vec<DVec3> = [
            [-1., t, 0.],
            [1., t, 0.],
            [-1., -t, 0.],
            [1., -t, 0.],
            [0., -1., t],
            [0., 1., t],
            [0., -1., -t],
            [0., 1., -t],
            [t, 0., -1.],
            [t, 0., 1.],
            [-t, 0., -1.],
            [-t, 0., 1.],
        ]
        .iter()
        .map(|v| DVec3::from_array(*v).normalize())
        .collect();
        let mut f: Vec<[u32; 3]> = vec![
            [0, 11, 5],
            [0, 5, 1],
            [0, 1, 7],
            [0, 7, 10],
            [0, 10, 11],
            [1, 5, 9],
            [5, 11, 4],
            [11, 10, 2],
            [10, 7, 6],
            [7, 1, 8],
            [3, 9, 4],
            [3, 4, 2],
            [3, 2, 6],
            [3, 6, 8],
            [3, 8, 9],
            [4, 9, 5],
            [2, 4, 11],
            [6, 2, 10],
            [8, 6, 7],
            [9, 8, 1],
        ];
        for _ in 0..level {
            let mut mid = std::collections::HashMap::new();
            let mut m = |a: u32, b: u32, p: &mut Vec<DVec3>| -> u32 {
                *mid.entry((a.min(b), a.max(b))).or_insert_with(|| {
                    p.push(((p[a as usize] + p[b as usize]) / 2.0).normalize());
                    p.len() as u32 - 1
                })
            };
            let mut nf = Vec::new();
            for [a, b, c] in f {
                let (ab, bc, ca) = (m(a, b, &mut p), m(b, c, &mut p), m(c, a, &mut p));
                nf.extend([[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
            }
            f = nf;
        }
        RawMesh {
            positions: p,
            normals: None,
            uvs: None,
            colors: None,
            indices: f,
        }
    }

    /// Mitsuba 0.6's `TriMesh::rebuildTopology`: vertices with equal position and uv are merged,
    /// then split again into greedy clusters of faces whose normals are within `max_angle_deg` of the
    /// cluster's first face. Normals are dropped (regenerated afterwards).
    pub fn rebuild_topology(&mut self, max_angle_deg: f64) {
        let thresh = max_angle_deg.to_radians().cos();
        let face_n: Vec<DVec3> = self
            .indices
            .iter()
            .map(|t| {
                let [p0, p1, p2] = t.map(|i| self.positions[i as usize]);
                (p1 - p0).cross(p2 - p0).normalize_or_zero()
            })
            .collect();
        let key = |i: u32| -> [u64; 4] {
            let p = self.positions[i as usize];
            let uv = self.uvs.as_ref().map_or(Vec2::ZERO, |u| u[i as usize]);
            [
                p.x.to_bits(),
                p.y.to_bits(),
                p.z.to_bits(),
                ((uv.x.to_bits() as u64) << 32) | uv.y.to_bits() as u64,
            ]
        };
        // Group (triangle, corner) pairs by vertex key, in triangle order.
        let mut groups: HashMap<[u64; 4], Vec<(u32, u8)>> = HashMap::new();
        let mut order: Vec<[u64; 4]> = Vec::new();
        for (t, tri) in self.indices.iter().enumerate() {
            for (c, &i) in tri.iter().enumerate() {
                let k = key(i);
                groups
                    .entry(k)
                    .or_insert_with(|| {
                        order.push(k);
                        Vec::new()
                    })
                    .push((t as u32, c as u8));
            }
        }
        let mut new_pos = Vec::new();
        let mut new_uv = Vec::new();
        let mut new_col = Vec::new();
        let mut new_idx = self.indices.clone();
        for k in order {
            let members = &groups[&k];
            let mut clustered = vec![false; members.len()];
            for a in 0..members.len() {
                if clustered[a] {
                    continue;
                }
                let (ta, ca) = members[a];
                let src = self.indices[ta as usize][ca as usize] as usize;
                let vi = new_pos.len() as u32;
                new_pos.push(self.positions[src]);
                if let Some(uvs) = &self.uvs {
                    new_uv.push(uvs[src]);
                }
                if let Some(cs) = &self.colors {
                    new_col.push(cs[src]);
                }
                let n1 = face_n[ta as usize];
                for b in a..members.len() {
                    if clustered[b] {
                        continue;
                    }
                    let (tb, cb) = members[b];
                    let n2 = face_n[tb as usize];
                    if n1 == n2 || n1.dot(n2) > thresh {
                        new_idx[tb as usize][cb as usize] = vi;
                        clustered[b] = true;
                    }
                }
            }
        }
        self.positions = new_pos;
        if self.uvs.is_some() {
            self.uvs = Some(new_uv);
        }
        if self.colors.is_some() {
            self.colors = Some(new_col);
        }
        self.indices = new_idx;
        self.normals = None;
    }
}

/// Angle-weighted vertex normals ("Computing Vertex Normals from Polygonal Facets", Thürmer &
/// Wüthrich, JGT 1998), as Mitsuba 0.6's `TriMesh::computeNormals`. Vertices of degenerate triangles
/// only get zero normals, replaced by the face normal at intersection time.
pub fn angle_weighted_normals(positions: &[DVec3], indices: &[[u32; 3]]) -> Vec<DVec3> {
    // Each triangle's weighted normals at its corners are independent of the others: a chunk of
    // triangles gets them in parallel, then they are added to the vertices in triangle order, so
    // the sums are the same for any thread count (and the same as a sequential loop's; a
    // degenerate triangle's zeros change no sum).
    const CHUNK: usize = 1 << 16;
    let corner_normals = |t: &[u32; 3]| -> [DVec3; 3] {
        let [p0, p1, p2] = t.map(|i| positions[i as usize]);
        let n = (p1 - p0).cross(p2 - p0);
        let len = n.length();
        if len == 0.0 || !len.is_finite() {
            return [DVec3::ZERO; 3];
        }
        let n = n / len;
        std::array::from_fn(|c| {
            let v0 = positions[t[c] as usize];
            let v1 = positions[t[(c + 1) % 3] as usize];
            let v2 = positions[t[(c + 2) % 3] as usize];
            n * unit_angle((v1 - v0).normalize_or_zero(), (v2 - v0).normalize_or_zero())
        })
    };
    let mut ns = vec![DVec3::ZERO; positions.len()];
    for chunk in indices.chunks(CHUNK) {
        let corners = parallel::map(chunk, corner_normals);
        for (t, c) in chunk.iter().zip(&corners) {
            for (&v, n) in t.iter().zip(c) {
                ns[v as usize] += *n;
            }
        }
    }
    parallel::for_each_mut(&mut ns, |n| *n = n.normalize_or_zero());
    ns
}

/// The angle between two unit vectors, accurate near 0 and π (Mitsuba's `unitAngle`).
fn unit_angle(u: DVec3, v: DVec3) -> f64 {
    if u.dot(v) < 0.0 {
        std::f64::consts::PI - 2.0 * ((v + u).length() / 2.0).min(1.0).asin()
    } else {
        2.0 * ((v - u).length() / 2.0).min(1.0).asin()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn quad() -> RawMesh {
        RawMesh {
            positions: vec![
                DVec3::new(0.0, 0.0, 0.0),
                DVec3::new(1.0, 0.0, 0.0),
                DVec3::new(1.0, 1.0, 0.0),
                DVec3::new(0.0, 1.0, 0.0),
            ],
            normals: None,
            uvs: None,
            colors: None,
            indices: vec![[0, 1, 2], [0, 2, 3]],
        }
    }

    #[test]
    fn generated_normals_follow_winding_and_flip() {
        let m = quad().finish("q", &MeshOptions::default()).unwrap();
        assert!(m
            .normals
            .as_ref()
            .unwrap()
            .iter()
            .all(|n| (*n - Vec3::Z).length() < 1e-6));
        let opts = MeshOptions {
            flip_normals: true,
            ..Default::default()
        };
        let f = quad().finish("q", &opts).unwrap();
        assert!(f
            .normals
            .as_ref()
            .unwrap()
            .iter()
            .all(|n| (*n + Vec3::Z).length() < 1e-6));
        // The winding was changed to agree with the flipped normals.
        let [p0, p1, p2] = f.vertices(0);
        assert!((p1 - p0).cross(p2 - p0).z < 0.0);
    }

    #[test]
    fn bad_input_is_an_error_and_degenerates_are_dropped() {
        let mut q = quad();
        q.indices.push([0, 1, 7]);
        let e = q.finish("q", &MeshOptions::default()).unwrap_err();
        assert!(e.contains("vertex 7"), "{e}");
        let mut q = quad();
        q.positions[2].y = f64::NAN;
        assert!(q
            .finish("q", &MeshOptions::default())
            .unwrap_err()
            .contains("non-finite"));
        let mut q = quad();
        q.indices.push([0, 1, 1]);
        q.indices.push([0, 1, 0]);
        let m = q.finish("q", &MeshOptions::default()).unwrap();
        assert_eq!(m.indices.len(), 2);
        assert!(
            m.warnings[0].contains("dropped 2 degenerate"),
            "{:?}",
            m.warnings
        );
    }

    #[test]
    fn max_smooth_angle_splits_creases_only() {
        // Two faces of a cube edge (90°) and a flat neighbour pair (0°) sharing vertices.
        let mut m = RawMesh {
            positions: vec![
                DVec3::new(0.0, 0.0, 0.0),
                DVec3::new(1.0, 0.0, 0.0),
                DVec3::new(0.0, 1.0, 0.0),
                DVec3::new(0.0, 0.0, 1.0),
            ],
            normals: None,
            uvs: None,
            colors: None,
            indices: vec![[0, 1, 2], [0, 3, 1]],
        };
        let mut flat = m.clone();
        m.rebuild_topology(30.0);
        assert_eq!(
            m.positions.len(),
            6,
            "a 90° crease splits both shared vertices"
        );
        flat.rebuild_topology(100.0);
        assert_eq!(
            flat.positions.len(),
            4,
            "below the threshold vertices stay shared"
        );
    }
}
