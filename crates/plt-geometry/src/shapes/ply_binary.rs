//! A direct reader for the common binary PLY layout: one `vertex` element of scalar properties
//! followed by one `face` element whose only property is the index list.
//!
//! `ply-rs-bw` builds a map of boxed properties per vertex and per face; on a 1 M-triangle mesh
//! that was most of the load time (≈ 40 % of load + BVH build in `perf`). This reader decodes the
//! same files straight into columns of `f64` (every scalar converts to `f64` exactly, as
//! `ply::scalar` does) and index lists, and hands them to the same interpretation as the general
//! path ([`super::ply::interpret`]), so the mesh is the same. Any other layout (ASCII, other
//! elements, list vertex properties, ...) returns `None` and takes the general path.

/// A vertex property column: its name, whether its type is `uchar` (8-bit colours are /255), and
/// one value per vertex.
pub(crate) struct Column {
    pub name: String,
    pub is_uchar: bool,
    pub values: Vec<f64>,
}

/// What the fast path read: vertex columns and the faces' index lists (flattened, with counts).
pub(crate) struct Decoded {
    pub vertex_count: usize,
    pub columns: Vec<Column>,
    pub face_counts: Vec<u32>,
    pub face_indices: Vec<i64>,
}

#[derive(Clone, Copy)]
enum Ty {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}

impl Ty {
    fn parse(s: &str) -> Option<Ty> {
        Some(match s {
            "char" | "int8" => Ty::I8,
            "uchar" | "uint8" => Ty::U8,
            "short" | "int16" => Ty::I16,
            "ushort" | "uint16" => Ty::U16,
            "int" | "int32" => Ty::I32,
            "uint" | "uint32" => Ty::U32,
            "float" | "float32" => Ty::F32,
            "double" | "float64" => Ty::F64,
            _ => return None,
        })
    }

    fn is_float(self) -> bool {
        matches!(self, Ty::F32 | Ty::F64)
    }

    fn size(self) -> usize {
        match self {
            Ty::I8 | Ty::U8 => 1,
            Ty::I16 | Ty::U16 => 2,
            Ty::I32 | Ty::U32 | Ty::F32 => 4,
            Ty::F64 => 8,
        }
    }

    /// The value at the start of `b` (at least `size()` bytes).
    #[inline]
    fn read(self, b: &[u8], big: bool) -> f64 {
        macro_rules! get {
            ($t:ty, $n:expr) => {{
                let a: [u8; $n] = b[..$n].try_into().unwrap();
                if big {
                    <$t>::from_be_bytes(a)
                } else {
                    <$t>::from_le_bytes(a)
                }
            }};
        }
        match self {
            Ty::I8 => b[0] as i8 as f64,
            Ty::U8 => b[0] as f64,
            Ty::I16 => get!(i16, 2) as f64,
            Ty::U16 => get!(u16, 2) as f64,
            Ty::I32 => get!(i32, 4) as f64,
            Ty::U32 => get!(u32, 4) as f64,
            Ty::F32 => get!(f32, 4) as f64,
            Ty::F64 => get!(f64, 8),
        }
    }
}

/// Decodes `bytes` when they are a binary PLY of the simple layout; `None` otherwise (also for
/// truncated or malformed data: the general parser then reports the error).
pub(crate) fn decode(bytes: &[u8]) -> Option<Decoded> {
    let end = bytes.windows(11).position(|w| w == b"end_header\n")? + 11;
    let header = std::str::from_utf8(&bytes[..end]).ok()?;
    let mut lines = header.lines().map(str::trim);
    if lines.next()? != "ply" {
        return None;
    }
    let mut big = None;
    let mut nv = None;
    let mut nf = None;
    let mut vprops: Vec<(String, Ty)> = Vec::new();
    let mut list: Option<(Ty, Ty)> = None;
    let mut element = "";
    for line in lines {
        let w: Vec<&str> = line.split_whitespace().collect();
        match w.as_slice() {
            ["format", "binary_little_endian", "1.0"] => big = Some(false),
            ["format", "binary_big_endian", "1.0"] => big = Some(true),
            ["format", ..] => return None,
            ["comment", ..] | ["obj_info", ..] | [] | ["end_header"] => {}
            ["element", "vertex", n] if nv.is_none() && nf.is_none() => {
                nv = Some(n.parse::<usize>().ok()?);
                element = "vertex";
            }
            ["element", "face", n] if nv.is_some() && nf.is_none() => {
                nf = Some(n.parse::<usize>().ok()?);
                element = "face";
            }
            ["property", "list", c, i, "vertex_indices" | "vertex_index"]
                if element == "face" && list.is_none() =>
            {
                let (c, i) = (Ty::parse(c)?, Ty::parse(i)?);
                if c.is_float() || i.is_float() {
                    return None; // not an integer list: the general path reports it
                }
                list = Some((c, i));
            }
            ["property", t, name] if element == "vertex" => {
                vprops.push((name.to_string(), Ty::parse(t)?));
            }
            _ => return None,
        }
    }
    let (big, nv) = (big?, nv?);
    let nf = nf.unwrap_or(0);
    if nf > 0 && list.is_none() {
        return None;
    }
    let stride: usize = vprops.iter().map(|p| p.1.size()).sum();
    let mut at = end;
    let vdata = bytes.get(at..at.checked_add(nv.checked_mul(stride)?)?)?;
    at += vdata.len();
    let mut columns: Vec<Column> = vprops
        .iter()
        .map(|(name, ty)| Column {
            name: name.clone(),
            is_uchar: matches!(ty, Ty::U8),
            values: Vec::with_capacity(nv),
        })
        .collect();
    for v in vdata.chunks_exact(stride.max(1)).take(nv) {
        let mut off = 0;
        for (c, (_, ty)) in columns.iter_mut().zip(&vprops) {
            c.values.push(ty.read(&v[off..], big));
            off += ty.size();
        }
    }
    let mut face_counts = Vec::with_capacity(nf);
    let mut face_indices = Vec::with_capacity(3 * nf);
    if let Some((ct, it)) = list {
        for _ in 0..nf {
            let k = ct.read(bytes.get(at..at + ct.size())?, big);
            at += ct.size();
            if !(k >= 0.0 && k <= u32::MAX as f64) {
                return None;
            }
            let k = k as usize;
            let data = bytes.get(at..at.checked_add(k.checked_mul(it.size())?)?)?;
            for i in data.chunks_exact(it.size()) {
                face_indices.push(it.read(i, big) as i64);
            }
            at += data.len();
            face_counts.push(k as u32);
        }
    }
    Some(Decoded {
        vertex_count: nv,
        columns,
        face_counts,
        face_indices,
    })
}

#[cfg(test)]
mod tests {
    use super::super::ply::{interpret, parse_general};

    /// A binary PLY with float positions and normals, double uvs, uchar colours, a triangle and a
    /// quad (uchar counts, int or uint indices).
    fn file(big: bool, index_type: &str) -> Vec<u8> {
        let fmt = if big { "big" } else { "little" };
        let mut b = format!(
            "ply\nformat binary_{fmt}_endian 1.0\ncomment test\nelement vertex 4\n\
             property float x\nproperty float y\nproperty float z\nproperty float nx\n\
             property float ny\nproperty float nz\nproperty double u\nproperty double v\n\
             property uchar red\nproperty uchar green\nproperty uchar blue\n\
             element face 2\nproperty list uchar {index_type} vertex_indices\nend_header\n"
        )
        .into_bytes();
        let f32b = |x: f32| {
            if big {
                x.to_be_bytes()
            } else {
                x.to_le_bytes()
            }
        };
        let f64b = |x: f64| {
            if big {
                x.to_be_bytes()
            } else {
                x.to_le_bytes()
            }
        };
        let i32b = |x: i32| {
            if big {
                x.to_be_bytes()
            } else {
                x.to_le_bytes()
            }
        };
        for i in 0..4 {
            let f = i as f32;
            for x in [f * 0.3, 1.0 - f, 0.1 * f * f, 0.0, 0.6, 0.8] {
                b.extend(f32b(x));
            }
            b.extend(f64b(0.25 * f as f64));
            b.extend(f64b(1.0 / 3.0 + f as f64));
            b.extend([10 * i as u8, 255, 7]);
        }
        b.push(3);
        for i in [0, 1, 2] {
            b.extend(i32b(i));
        }
        b.push(4);
        for i in [0, 2, 3, 1] {
            b.extend(i32b(i));
        }
        b
    }

    #[test]
    fn the_fast_path_reads_what_ply_rs_reads() {
        for big in [false, true] {
            for ty in ["int", "uint"] {
                let f = file(big, ty);
                let fast = interpret(super::decode(&f).expect("the simple layout")).unwrap();
                let general = interpret(parse_general(&f).unwrap()).unwrap();
                assert_eq!(fast.positions, general.positions);
                assert_eq!(fast.normals, general.normals);
                assert_eq!(fast.uvs, general.uvs);
                assert_eq!(fast.colors, general.colors);
                assert_eq!(fast.indices, general.indices);
                assert_eq!(fast.indices.len(), 3);
                assert!(fast.colors.unwrap()[1][0] == 10.0 / 255.0);
            }
        }
    }

    #[test]
    fn other_layouts_take_the_general_path() {
        let f = file(false, "int");
        // Truncated data, ASCII, float indices, an extra element.
        assert!(super::decode(&f[..f.len() - 1]).is_none());
        let ascii = b"ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nend_header\n";
        assert!(super::decode(ascii).is_none());
        assert!(super::decode(&file(false, "float")).is_none());
        let s = String::from_utf8_lossy(&f).replace("end_header", "element edge 0\nend_header");
        assert!(super::decode(s.as_bytes()).is_none());
    }
}
