//! plt-image
