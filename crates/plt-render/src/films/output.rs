//! What a film writes: `pixelFormat`, `channelNames` and `componentFormat` of Mitsuba 0.6's
//! `hdrfilm`, and the named planes they make of a developed image.
//!
//! `pixelFormat` is one format or a list separated by commas or spaces; each format writes these
//! channels (Mitsuba 0.6's naming):
//!
//! | format | channels |
//! |---|---|
//! | `luminance` | `Y` (CIE Y) |
//! | `luminanceAlpha` | `Y`, `A` |
//! | `rgb` | `R`, `G`, `B` (linear sRGB / Rec. 709) |
//! | `rgba` | `R`, `G`, `B`, `A` |
//! | `xyz` | `X`, `Y`, `Z` (CIE 1931) |
//! | `xyza` | `X`, `Y`, `Z`, `A` |
//!
//! `A` is the pixel coverage: the filter-weighted fraction of the pixel's camera samples whose
//! primary ray hit geometry (1 on geometry, 0 on the background, fractional on edges); colour is
//! not premultiplied by it. With several formats, `channelNames` (as many names, separated by
//! commas or spaces) prefixes each format's channels with `name.`; a single format takes at most
//! one name. Since plt renders one image, every format of a list shows that image (Mitsuba fills
//! them from a `multichannel` integrator).
//!
//! `componentFormat` `float16` (Mitsuba's default) or `float32` sets the sample type of these
//! channels; the sums that `plt merge` and `--resume` read are always `float32`.

use plt_spectrum::xyz_to_linear_srgb;

/// One entry of `pixelFormat`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PixelFormat {
    Luminance,
    LuminanceAlpha,
    Rgb,
    Rgba,
    Xyz,
    Xyza,
}

/// The formats `hdrfilm` accepts, with their (lower-case) names.
const FORMATS: &[(&str, PixelFormat)] = &[
    ("luminance", PixelFormat::Luminance),
    ("luminancealpha", PixelFormat::LuminanceAlpha),
    ("rgb", PixelFormat::Rgb),
    ("rgba", PixelFormat::Rgba),
    ("xyz", PixelFormat::Xyz),
    ("xyza", PixelFormat::Xyza),
];

impl PixelFormat {
    /// The channel suffixes this format writes, in order.
    pub fn channels(self) -> &'static [&'static str] {
        match self {
            PixelFormat::Luminance => &["Y"],
            PixelFormat::LuminanceAlpha => &["Y", "A"],
            PixelFormat::Rgb => &["R", "G", "B"],
            PixelFormat::Rgba => &["R", "G", "B", "A"],
            PixelFormat::Xyz => &["X", "Y", "Z"],
            PixelFormat::Xyza => &["X", "Y", "Z", "A"],
        }
    }

    pub fn has_alpha(self) -> bool {
        self.channels().contains(&"A")
    }

    fn name(self) -> &'static str {
        FORMATS
            .iter()
            .find(|(_, f)| *f == self)
            .expect("every format is listed")
            .0
    }
}

/// Sample type of the developed channels.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ComponentFormat {
    Float16,
    Float32,
}

/// A film's output: formats with their channel-name prefixes (`""` or `"name."`) and the
/// component format.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct OutputFormat {
    pub formats: Vec<(PixelFormat, String)>,
    pub component: ComponentFormat,
}

impl Default for OutputFormat {
    /// What plt writes without a film: RGB, float32.
    fn default() -> Self {
        OutputFormat {
            formats: vec![(PixelFormat::Rgb, String::new())],
            component: ComponentFormat::Float32,
        }
    }
}

fn tokens(s: &str) -> Vec<&str> {
    s.split([',', ' ', '\t', '\n'])
        .filter(|t| !t.is_empty())
        .collect()
}

impl OutputFormat {
    /// Parses the three film parameters; `allowed` lists the pixel formats the film supports.
    /// The error says what was expected (the caller adds the location).
    pub fn parse(
        pixel_format: &str,
        channel_names: &str,
        component_format: &str,
        allowed: &[PixelFormat],
    ) -> Result<Self, String> {
        let names: Vec<&str> = tokens(channel_names);
        let list = tokens(pixel_format);
        if list.is_empty() {
            return Err("pixelFormat is empty: expected at least one pixel format".into());
        }
        if (list.len() > 1 && names.len() != list.len()) || (list.len() == 1 && names.len() > 1) {
            return Err(format!(
                "{} pixel formats ({pixel_format:?}) but {} channelNames ({channel_names:?}): \
                 expected one name per format (at most one for a single format)",
                list.len(),
                names.len()
            ));
        }
        let expected = || {
            allowed
                .iter()
                .map(|f| f.name())
                .collect::<Vec<_>>()
                .join(", ")
        };
        let mut formats = Vec::new();
        for (i, t) in list.iter().enumerate() {
            let lower = t.to_ascii_lowercase();
            let Some(f) = FORMATS
                .iter()
                .find(|(n, f)| *n == lower && allowed.contains(f))
                .map(|(_, f)| *f)
            else {
                let why = if lower.starts_with("spectrum") {
                    " (plt writes no spectral channels)"
                } else {
                    ""
                };
                return Err(format!(
                    "pixelFormat {t:?}{why}: expected one of {} or a comma-separated list of them",
                    expected()
                ));
            };
            let prefix = names.get(i).map_or(String::new(), |n| format!("{n}."));
            formats.push((f, prefix));
        }
        let component = match component_format.to_ascii_lowercase().as_str() {
            "float16" => ComponentFormat::Float16,
            "float32" => ComponentFormat::Float32,
            other => {
                return Err(format!(
                    "componentFormat {other:?}: expected float16 or float32"
                ))
            }
        };
        let out = OutputFormat { formats, component };
        let mut seen = std::collections::HashSet::new();
        if let Some(dup) = out
            .channel_names()
            .into_iter()
            .find(|n| !seen.insert(n.clone()))
        {
            return Err(format!(
                "channel {dup} is written twice: give each pixel format its own channelNames entry"
            ));
        }
        Ok(out)
    }

    /// Every channel name written, in order.
    pub fn channel_names(&self) -> Vec<String> {
        self.formats
            .iter()
            .flat_map(|(f, p)| f.channels().iter().map(move |c| format!("{p}{c}")))
            .collect()
    }

    pub fn has_alpha(&self) -> bool {
        self.formats.iter().any(|(f, _)| f.has_alpha())
    }

    /// The named planes of a developed image: `xyz` per pixel and `alpha` per pixel, row-major.
    pub fn planes(&self, xyz: &[[f32; 3]], alpha: &[f32]) -> Vec<(String, Vec<f32>)> {
        let rgb: Vec<[f32; 3]> = xyz.iter().map(|v| xyz_to_linear_srgb(*v)).collect();
        let mut out = Vec::new();
        for (f, prefix) in &self.formats {
            for c in f.channels() {
                let plane: Vec<f32> = match *c {
                    "R" => rgb.iter().map(|p| p[0]).collect(),
                    "G" => rgb.iter().map(|p| p[1]).collect(),
                    "B" => rgb.iter().map(|p| p[2]).collect(),
                    "X" => xyz.iter().map(|p| p[0]).collect(),
                    "Y" => xyz.iter().map(|p| p[1]).collect(),
                    "Z" => xyz.iter().map(|p| p[2]).collect(),
                    _ => alpha.to_vec(),
                };
                out.push((format!("{prefix}{c}"), plane));
            }
        }
        out
    }

    /// One line that [`OutputFormat::from_text`] reads back (the `plt.output` header attribute,
    /// so that `plt merge` writes what the render wrote).
    pub fn to_text(&self) -> String {
        let f: Vec<&str> = self.formats.iter().map(|(f, _)| f.name()).collect();
        let n: Vec<&str> = self
            .formats
            .iter()
            .map(|(_, p)| p.trim_end_matches('.'))
            .filter(|p| !p.is_empty())
            .collect();
        let c = match self.component {
            ComponentFormat::Float16 => "float16",
            ComponentFormat::Float32 => "float32",
        };
        format!("{};{};{c}", f.join(","), n.join(","))
    }

    pub fn from_text(text: &str) -> Option<Self> {
        let mut it = text.split(';');
        let (f, n, c) = (it.next()?, it.next()?, it.next()?);
        let all: Vec<PixelFormat> = FORMATS.iter().map(|(_, f)| *f).collect();
        OutputFormat::parse(f, n, c, &all).ok()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const ALL: &[PixelFormat] = &[
        PixelFormat::Luminance,
        PixelFormat::LuminanceAlpha,
        PixelFormat::Rgb,
        PixelFormat::Rgba,
        PixelFormat::Xyz,
        PixelFormat::Xyza,
    ];

    fn names(pf: &str, cn: &str) -> Vec<String> {
        OutputFormat::parse(pf, cn, "float16", ALL)
            .unwrap()
            .channel_names()
    }

    /// Mitsuba 0.6's naming: bare channels for one format, `name.` prefixes for a list.
    #[test]
    fn channel_names_follow_mitsuba() {
        assert_eq!(names("rgba", ""), ["R", "G", "B", "A"]);
        assert_eq!(names("RGB", ""), ["R", "G", "B"]);
        assert_eq!(names("luminance", ""), ["Y"]);
        assert_eq!(names("luminanceAlpha", ""), ["Y", "A"]);
        assert_eq!(names("xyz", ""), ["X", "Y", "Z"]);
        assert_eq!(names("xyzA", ""), ["X", "Y", "Z", "A"]);
        assert_eq!(names("rgb", "beauty"), ["beauty.R", "beauty.G", "beauty.B"]);
        assert_eq!(
            names("rgb, luminance,xyza", "color,lum , cie"),
            ["color.R", "color.G", "color.B", "lum.Y", "cie.X", "cie.Y", "cie.Z", "cie.A"]
        );
    }

    #[test]
    fn bad_formats_say_what_was_expected() {
        let e = OutputFormat::parse("rgbx", "", "float16", ALL).unwrap_err();
        assert!(e.contains("\"rgbx\"") && e.contains("rgba"), "{e}");
        let e = OutputFormat::parse("spectrum", "", "float16", ALL).unwrap_err();
        assert!(e.contains("spectral"), "{e}");
        let e = OutputFormat::parse("rgb,xyz", "a", "float16", ALL).unwrap_err();
        assert!(e.contains("one name per format"), "{e}");
        let e = OutputFormat::parse("rgb,rgb", "a,a", "float16", ALL).unwrap_err();
        assert!(e.contains("a.R"), "{e}");
        let e = OutputFormat::parse("rgb", "", "uint8", ALL).unwrap_err();
        assert!(e.contains("float16 or float32"), "{e}");
        let e = OutputFormat::parse(" , ", "", "float16", ALL).unwrap_err();
        assert!(e.contains("at least one"), "{e}");
        let e = OutputFormat::parse("xyz", "", "float16", &[PixelFormat::Rgb]).unwrap_err();
        assert!(e.contains("expected one of rgb"), "{e}");
    }

    /// Planes hold the developed values: R,G,B from XYZ, Y = CIE Y, A = alpha; the text form
    /// reads back to the same format.
    #[test]
    fn planes_and_text_round_trip() {
        let f = OutputFormat::parse("rgba,luminance", "c,l", "float32", ALL).unwrap();
        let xyz = [[0.9505f32, 1.0, 1.089], [0.0, 0.0, 0.0]];
        let p = f.planes(&xyz, &[1.0, 0.25]);
        let get = |n: &str| &p.iter().find(|(k, _)| k == n).unwrap().1;
        for c in ["c.R", "c.G", "c.B"] {
            assert!((get(c)[0] - 1.0).abs() < 2e-3, "{c} {:?}", get(c));
        }
        assert_eq!(get("c.A"), &vec![1.0, 0.25]);
        assert_eq!(get("l.Y"), &vec![1.0, 0.0]);
        assert_eq!(OutputFormat::from_text(&f.to_text()), Some(f));
        let d = OutputFormat::default();
        assert_eq!(OutputFormat::from_text(&d.to_text()), Some(d));
    }
}
