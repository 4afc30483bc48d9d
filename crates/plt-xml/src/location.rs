use std::fmt;
use std::path::PathBuf;
use std::sync::Arc;

/// A position in a scene file: 1-based line and column.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Location {
    pub file: Arc<PathBuf>,
    pub line: u32,
    pub column: u32,
}

impl Location {
    /// A location for values that did not come from a file (command line, defaults, tests).
    pub fn synthetic(what: &str) -> Self {
        Location {
            file: Arc::new(PathBuf::from(format!("<{what}>"))),
            line: 0,
            column: 0,
        }
    }
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}:{}", self.file.display(), self.line, self.column)
    }
}
