//! plt-spectrum
