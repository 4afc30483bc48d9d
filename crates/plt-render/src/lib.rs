//! plt-render
