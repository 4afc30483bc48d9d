//! Regression image tests (one module per bundled scene).

mod cornell_box;
mod material_preview;
