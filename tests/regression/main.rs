//! Regression image tests: every demo scene against its reference ([`scenes`], one line per
//! scene), and scene-specific checks.

mod cornell_box;
mod grating;
mod scarab;
mod scenes;
mod wavelengths;
mod window;
