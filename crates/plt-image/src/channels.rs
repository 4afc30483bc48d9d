//! Raw OpenEXR channels with text attributes: what plt's accumulation files (checkpoints, mergeable
//! renders) are made of. [`write_exr_channels`] writes every named plane (as `f32`, or as `f16`
//! for the names listed in [`ExrChannels::half`]) and every `(name, text)` header attribute
//! atomically (temporary file + rename, as the image writers do); [`read_exr_channels`] reads them
//! back as `f32`, checking that every plane has `width·height` samples.

use anyhow::{bail, Context, Result};
use std::path::Path;

/// Named full-resolution `f32` planes of one EXR part and its text header attributes.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct ExrChannels {
    pub width: usize,
    pub height: usize,
    /// `(channel name, width·height samples, row-major)`.
    pub channels: Vec<(String, Vec<f32>)>,
    /// `(attribute name, text)`: ASCII only (the writer escapes anything else as `\u{…}`).
    pub attributes: Vec<(String, String)>,
    /// Names of the channels stored as 16-bit floats (the rest are 32-bit); on reading, the
    /// channels the file stores as `f16`.
    pub half: Vec<String>,
}

impl ExrChannels {
    /// The samples of channel `name`.
    pub fn channel(&self, name: &str) -> Option<&[f32]> {
        self.channels
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v.as_slice())
    }

    /// The text of attribute `name`.
    pub fn attribute(&self, name: &str) -> Option<&str> {
        self.attributes
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v.as_str())
    }
}

/// `s` with every non-printable-ASCII character (but newline) written as `\u{hex}` (EXR text is
/// bytes; plt's attributes stay ASCII so any reader shows them). Escaping twice changes nothing.
pub fn ascii_escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        if c == '\n' || (' '..='~').contains(&c) {
            out.push(c);
        } else {
            out.push_str(&format!("\\u{{{:x}}}", c as u32));
        }
    }
    out
}

/// Writes `img` as a float OpenEXR file (ZIP compressed) atomically.
pub fn write_exr_channels(path: impl AsRef<Path>, img: &ExrChannels) -> Result<()> {
    use exr::prelude::*;
    let path = path.as_ref();
    let n = img.width * img.height;
    let mut seen = std::collections::HashSet::new();
    let mut list: SmallVec<[AnyChannel<FlatSamples>; 4]> = SmallVec::new();
    for (name, plane) in &img.channels {
        if plane.len() != n {
            bail!(
                "{}: channel {name} has {} samples, expected {}x{}",
                path.display(),
                plane.len(),
                img.width,
                img.height
            );
        }
        if name.is_empty() || !name.is_ascii() || !seen.insert(name) {
            bail!("{}: bad or repeated channel name {name:?}", path.display());
        }
        let samples = if img.half.contains(name) {
            FlatSamples::F16(plane.iter().map(|v| f16::from_f32(*v)).collect())
        } else {
            FlatSamples::F32(plane.clone())
        };
        list.push(AnyChannel::new(Text::from(name.as_str()), samples));
    }
    if list.is_empty() {
        bail!("{}: no channels to write", path.display());
    }
    let mut attributes = LayerAttributes::default();
    for (name, text) in &img.attributes {
        let (Some(key), Some(value)) = (
            Text::new_or_none(name.as_str()),
            Text::new_or_none(ascii_escape(text).as_str()),
        ) else {
            bail!("{}: attribute {name:?} is not ASCII", path.display());
        };
        attributes.other.insert(key, AttributeValue::Text(value));
    }
    let layer = Layer::new(
        (img.width, img.height),
        attributes,
        Encoding::SMALL_LOSSLESS,
        AnyChannels::sort(list),
    );
    let exr_img = exr::image::Image::from_layer(layer);
    crate::write::write_atomically(path, |w| {
        exr_img.write().to_buffered(w).map_err(anyhow::Error::from)
    })
}

/// Reads every channel (as `f32`) and every text attribute of the first layer of an OpenEXR file.
pub fn read_exr_channels(path: impl AsRef<Path>) -> Result<ExrChannels> {
    use exr::prelude::*;
    let path = path.as_ref();
    let img = read_first_flat_layer_from_file(path)
        .with_context(|| format!("{}: cannot read OpenEXR file", path.display()))?;
    let layer = &img.layer_data;
    let (width, height) = (layer.size.width(), layer.size.height());
    let mut channels = Vec::new();
    let mut half = Vec::new();
    for c in layer.channel_data.list.iter() {
        if c.sampling != Vec2(1, 1) {
            bail!(
                "{}: channel {} is subsampled; expected full resolution",
                path.display(),
                c.name
            );
        }
        let v: Vec<f32> = c.sample_data.values_as_f32().collect();
        if v.len() != width * height {
            bail!(
                "{}: channel {} has {} samples, expected {}",
                path.display(),
                c.name,
                v.len(),
                width * height
            );
        }
        if matches!(c.sample_data, FlatSamples::F16(_)) {
            half.push(c.name.to_string());
        }
        channels.push((c.name.to_string(), v));
    }
    let mut attributes: Vec<(String, String)> = layer
        .attributes
        .other
        .iter()
        .chain(img.attributes.other.iter())
        .filter_map(|(k, v)| match v {
            AttributeValue::Text(t) => Some((k.to_string(), t.to_string())),
            _ => None,
        })
        .collect();
    attributes.sort();
    Ok(ExrChannels {
        width,
        height,
        channels,
        attributes,
        half,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn channels_and_attributes_round_trip() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("c.exr");
        let img = ExrChannels {
            width: 3,
            height: 2,
            channels: vec![
                ("a.X".into(), vec![1.0, 2.0, 3.0, 4.0, 5.0, f32::MAX]),
                ("w".into(), vec![0.5; 6]),
            ],
            attributes: vec![
                ("plt.k".into(), "x=1\ny=2".into()),
                ("plt.n".into(), "héllo".into()),
            ],
            half: vec![],
        };
        write_exr_channels(&p, &img).unwrap();
        let back = read_exr_channels(&p).unwrap();
        assert_eq!((back.width, back.height), (3, 2));
        assert_eq!(back.channel("a.X"), img.channel("a.X"));
        assert_eq!(back.channel("w"), img.channel("w"));
        assert_eq!(back.attribute("plt.k"), Some("x=1\ny=2"));
        assert_eq!(back.attribute("plt.n"), Some("h\\u{e9}llo"));
        // a wrong plane size is refused and nothing is written
        let bad = ExrChannels {
            channels: vec![("w".into(), vec![0.0; 5])],
            ..img
        };
        let q = dir.path().join("bad.exr");
        assert!(write_exr_channels(&q, &bad).is_err());
        assert!(!q.exists());
    }

    /// A channel listed in `half` is stored as f16 and reads back within f16 rounding (relative
    /// error ≤ 2⁻¹¹ for normal values, half an ulp); the f32 channel beside it is exact.
    #[test]
    fn half_channels_round_trip_within_f16_rounding() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("h.exr");
        let values = vec![0.1f32, 1.0 / 3.0, 2.5e-3, 1234.567, -7.0, 0.0];
        let img = ExrChannels {
            width: 3,
            height: 2,
            channels: vec![
                ("Y".into(), values.clone()),
                ("plt.weight".into(), values.clone()),
            ],
            attributes: vec![],
            half: vec!["Y".into()],
        };
        write_exr_channels(&p, &img).unwrap();
        let back = read_exr_channels(&p).unwrap();
        assert_eq!(back.half, vec!["Y".to_string()]);
        assert_eq!(back.channel("plt.weight").unwrap(), values.as_slice());
        let y = back.channel("Y").unwrap();
        for (a, b) in y.iter().zip(&values) {
            assert!((a - b).abs() <= b.abs() * 2f32.powi(-11), "{a} vs {b}");
        }
        assert_ne!(y, values.as_slice(), "the values were rounded to f16");
    }
}
