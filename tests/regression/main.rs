//! Regression image tests: every demo scene against its reference ([`scenes`], one line per
//! scene), and scene-specific checks.

mod cornell_box;
mod scenes;
