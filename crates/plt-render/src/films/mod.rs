//! Films (`<film>`): image size, crop window, reconstruction filter and output settings.
//!
//! The integrator splats samples into [`ImageBlock`]s (one per tile, padded by the filter radius),
//! which are merged into the final block in tile order, so the result does not depend on the number
//! of threads. See [`hdrfilm`] and [`ldrfilm`] for the parameters.

pub mod block;
pub mod hdrfilm;
pub mod ldrfilm;
pub mod output;
mod round;
pub mod splat;

pub use block::ImageBlock;
pub use ldrfilm::{LdrSettings, Tonemap};
pub use output::{ComponentFormat, OutputFormat, PixelFormat};
pub use splat::{Splat, SplatFilm};

use crate::rfilters::RFilter;
use plt_xml::{Error, Object, ObjectKind, Properties, Result};

/// Which film plugin was used: decides the default output format.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FilmKind {
    /// `hdrfilm`: linear output, OpenEXR by default.
    Hdr,
    /// `ldrfilm`: tonemapped 8-bit output (PNG).
    Ldr(LdrSettings),
}

/// The sub-rectangle of the film that is rendered and written, in pixels.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct CropWindow {
    pub x: u32,
    pub y: u32,
    pub width: u32,
    pub height: u32,
}

/// A film's settings.
#[derive(Clone, Debug, PartialEq)]
pub struct Film {
    pub kind: FilmKind,
    /// Full film size in pixels (the camera's projection uses it).
    pub width: u32,
    pub height: u32,
    pub crop: CropWindow,
    pub filter: RFilter,
    /// `fileFormat` as written (`openexr`, `png`, ...), lower case.
    pub file_format: String,
    /// `pixelFormat`, `channelNames` and `componentFormat`: the channels written.
    pub output: OutputFormat,
}

type Constructor = fn(&Object) -> Result<Film>;

/// The plugin table: XML `type` → constructor.
pub const FILMS: &[(&str, Constructor)] =
    &[("hdrfilm", hdrfilm::build), ("ldrfilm", ldrfilm::build)];

impl Film {
    /// Builds a film from a `<film>` object (with its nested `<rfilter>`, if any).
    pub fn from_object(obj: &Object) -> Result<Self> {
        plt_xml::plugins::constructor(FILMS, obj)?(obj)
    }

    /// Mitsuba 0.6's default film: a 768×576 hdrfilm with a gaussian filter.
    pub fn default_hdr() -> Self {
        Film {
            kind: FilmKind::Hdr,
            width: 768,
            height: 576,
            crop: CropWindow {
                x: 0,
                y: 0,
                width: 768,
                height: 576,
            },
            filter: RFilter::default(),
            file_format: "openexr".into(),
            output: OutputFormat {
                component: ComponentFormat::Float16,
                ..OutputFormat::default()
            },
        }
    }
}

/// Reads width, height, crop window, rfilter and the output format: the part shared by both
/// films. `formats` are the pixel formats the film writes; `components` whether it reads
/// `componentFormat` (else its output is float32 until it is quantised).
pub(crate) fn common(
    obj: &Object,
    kind: FilmKind,
    default_format: &str,
    formats: &[PixelFormat],
    components: bool,
) -> Result<Film> {
    let p = &obj.props;
    let width = positive(p, "width", 768)?;
    let height = positive(p, "height", 576)?;
    let crop_x = non_negative(p, "cropOffsetX", 0)?;
    let crop_y = non_negative(p, "cropOffsetY", 0)?;
    let crop_w = positive(p, "cropWidth", width as i64 - crop_x as i64)?;
    let crop_h = positive(p, "cropHeight", height as i64 - crop_y as i64)?;
    if crop_x + crop_w > width || crop_y + crop_h > height {
        return Err(Error::at(
            &obj.location,
            format!(
                "crop window {crop_w}×{crop_h} at ({crop_x}, {crop_y}) does not fit the {width}×{height} film"
            ),
        ));
    }
    let filters = p.objects(ObjectKind::RFilter);
    let filter = match filters.as_slice() {
        [] => RFilter::default(),
        [f] => RFilter::from_object(f)?,
        [_, second, ..] => {
            return Err(Error::at(
                &second.location,
                "a film takes at most one rfilter",
            ))
        }
    };
    // Output decorations without effect on the pixel values.
    for ignored in ["banner", "highQualityEdges", "attachLog"] {
        let _ = p.get(ignored);
    }
    let component = if components {
        p.string("componentFormat", "float16")?
    } else {
        let _ = p.get("componentFormat");
        "float32".into()
    };
    let output = OutputFormat::parse(
        &p.string("pixelFormat", "rgb")?,
        &p.string("channelNames", "")?,
        &component,
        formats,
    )
    .map_err(|e| {
        // at the parameter the message is about (the film's line when it was not written)
        let name = if e.starts_with("componentFormat") {
            "componentFormat"
        } else {
            "pixelFormat"
        };
        let loc = p
            .iter()
            .find(|q| q.name == name)
            .map_or(&obj.location, |q| &q.location);
        Error::at(loc, format!("{}: {e}", p.plugin))
    })?;
    Ok(Film {
        kind,
        width,
        height,
        crop: CropWindow {
            x: crop_x,
            y: crop_y,
            width: crop_w,
            height: crop_h,
        },
        filter,
        file_format: p.string("fileFormat", default_format)?.to_ascii_lowercase(),
        output,
    })
}

fn positive(p: &Properties, name: &str, default: i64) -> Result<u32> {
    let v = p.int(name, default)?;
    if !(1..=1 << 16).contains(&v) {
        return Err(Error::at(
            &p.location,
            format!("{} of {} must be in 1..=65536, got {v}", name, p.plugin),
        ));
    }
    Ok(v as u32)
}

fn non_negative(p: &Properties, name: &str, default: i64) -> Result<u32> {
    let v = p.int(name, default)?;
    if !(0..=1 << 16).contains(&v) {
        return Err(Error::at(
            &p.location,
            format!("{} of {} must be in 0..=65536, got {v}", name, p.plugin),
        ));
    }
    Ok(v as u32)
}
