//! plt-geometry
