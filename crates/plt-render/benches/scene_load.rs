//! Scene loading and BVH construction of a generated mesh of 1.3 M triangles (an icosphere of
//! level 8, written once as a binary PLY into a temporary folder): `load` parses the XML, reads
//! the PLY and builds the scene with its BVH, as `plt render` does before the first sample;
//! `bvh` builds the BVH alone from the finished mesh.
//!
//! `cargo bench -p plt-render --bench scene_load`

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use plt_geometry::{Geometry, MeshOptions, RawMesh, ShapeGeometry};
use std::io::Write;
use std::path::Path;

const LEVEL: u32 = 8;

fn write_ply(path: &Path, m: &RawMesh) {
    let mut f = std::io::BufWriter::new(std::fs::File::create(path).unwrap());
    write!(
        f,
        "ply\nformat binary_little_endian 1.0\nelement vertex {}\nproperty float x\nproperty float y\n\
         property float z\nelement face {}\nproperty list uchar int vertex_indices\nend_header\n",
        m.positions.len(),
        m.indices.len()
    )
    .unwrap();
    for p in &m.positions {
        for v in [p.x as f32, p.y as f32, p.z as f32] {
            f.write_all(&v.to_le_bytes()).unwrap();
        }
    }
    for t in &m.indices {
        f.write_all(&[3u8]).unwrap();
        for i in t {
            f.write_all(&(*i as i32).to_le_bytes()).unwrap();
        }
    }
}

fn bench(c: &mut Criterion) {
    let dir = tempfile::tempdir().unwrap();
    let mesh = RawMesh::icosphere(LEVEL);
    let triangles = mesh.indices.len() as u64;
    assert!(triangles >= 1_000_000, "{triangles} triangles");
    write_ply(&dir.path().join("mesh.ply"), &mesh);
    let xml = dir.path().join("scene.xml");
    std::fs::write(
        &xml,
        r#"<scene version="0.6.0">
            <sensor type="perspective">
                <transform name="toWorld"><lookat origin="0, 0, 4" target="0, 0, 0" up="0, 1, 0"/></transform>
                <film type="hdrfilm"><integer name="width" value="64"/><integer name="height" value="64"/></film>
            </sensor>
            <shape type="ply"><string name="filename" value="mesh.ply"/></shape>
            <emitter type="constant"/>
        </scene>"#,
    )
    .unwrap();
    let mut g = c.benchmark_group("scene");
    g.sample_size(10);
    g.throughput(Throughput::Elements(triangles));
    g.bench_function("load_1.3M_triangles", |b| {
        b.iter(|| {
            let tree = plt_xml::load_file(&xml, &Default::default()).unwrap();
            plt_render::Scene::build(&tree).unwrap()
        })
    });
    let finished = mesh.finish("ico", &MeshOptions::default()).unwrap();
    g.bench_function("bvh_1.3M_triangles", |b| {
        b.iter(|| Geometry::build(vec![ShapeGeometry::Mesh(finished.clone())]))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
