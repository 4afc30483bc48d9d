//! plt-materials
