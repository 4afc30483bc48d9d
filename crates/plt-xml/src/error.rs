use crate::Location;
use std::fmt;

/// A loader or plugin-construction error. Its `Display` always starts with `file:line:column: `
/// when a location is known.
#[derive(Debug, Clone)]
pub struct Error {
    pub location: Option<Location>,
    pub message: String,
}

pub type Result<T, E = Error> = std::result::Result<T, E>;

impl Error {
    pub fn at(location: &Location, message: impl Into<String>) -> Self {
        Error {
            location: Some(location.clone()),
            message: message.into(),
        }
    }
    pub fn new(message: impl Into<String>) -> Self {
        Error {
            location: None,
            message: message.into(),
        }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.location {
            Some(l) => write!(f, "{l}: {}", self.message),
            None => write!(f, "{}", self.message),
        }
    }
}

impl std::error::Error for Error {}
