//! plt-beam
