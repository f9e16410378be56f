//! The crate's error type.
//!
//! Every failure names what it is about: a file (and the line, byte offset or element inside
//! it), or the element of a mesh that broke a precondition. Numeric failures inside small
//! kernels are `Option`s, not errors.

use std::fmt;
use std::path::PathBuf;

/// Where inside an input file a problem was found.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Location {
    /// A 1-based line of a text file.
    Line(u64),
    /// A byte offset into a binary file, with the element being read when known
    /// (for example `vertex 12 of 5000`).
    Byte {
        offset: u64,
        element: Option<String>,
    },
    /// The file's header.
    Header,
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Location::Line(n) => write!(f, "line {n}"),
            Location::Byte {
                offset,
                element: Some(e),
            } => write!(f, "byte {offset} ({e})"),
            Location::Byte {
                offset,
                element: None,
            } => write!(f, "byte {offset}"),
            Location::Header => write!(f, "header"),
        }
    }
}

/// A malformed input file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ParseError {
    /// The file, when the input came from one.
    pub path: Option<PathBuf>,
    /// Where in the file, when it can be told.
    pub location: Option<Location>,
    /// What is wrong.
    pub message: String,
}

impl ParseError {
    /// An error at a location, not yet tied to a file.
    pub fn at(location: Location, message: impl Into<String>) -> Self {
        ParseError {
            path: None,
            location: Some(location),
            message: message.into(),
        }
    }

    /// An error about the whole input, not yet tied to a file.
    pub fn whole(message: impl Into<String>) -> Self {
        ParseError {
            path: None,
            location: None,
            message: message.into(),
        }
    }
}

impl fmt::Display for ParseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some(p) = &self.path {
            write!(f, "{}: ", p.display())?;
        }
        if let Some(l) = &self.location {
            write!(f, "{l}: ")?;
        }
        f.write_str(&self.message)
    }
}

impl std::error::Error for ParseError {}

/// Everything that can go wrong in trimetric.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// Reading or writing a file failed at the operating-system level. The message carries
    /// the OS error itself (it is not also chained as a source, so that reports built from
    /// the error chain do not print it twice).
    #[error("{}: {error}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// What the operating system said.
        error: std::io::Error,
    },
    /// An input file is malformed.
    #[error(transparent)]
    Parse(#[from] ParseError),
    /// An argument or a mesh breaks a documented precondition.
    #[error("{0}")]
    InvalidInput(String),
    /// The mesh's connectivity does not allow the operation (non-manifold, non-orientable ...).
    #[error("{0}")]
    Topology(String),
}

impl Error {
    /// Wraps an I/O error with the path it concerns.
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Error::Io {
            path: path.into(),
            error: source,
        }
    }
}

/// Result with the crate's [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;
