//! [`Error`]: what the build-script path ([`crate::build`]) and the CLI report.

use std::path::PathBuf;

/// An error of the build-script API: reading, parsing, validating or writing a robot.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A file could not be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The description file has a mistake at a known place.
    #[error("{}:{line}:{column}: {message}", path.display())]
    Description {
        /// The description file.
        path: PathBuf,
        /// 1-based line.
        line: usize,
        /// 1-based column (in characters).
        column: usize,
        /// What is wrong, lower-case, keys in backticks.
        message: String,
    },
    /// The generator could not produce code (a runtime path or expression that is not Rust).
    #[error("{}: {message}", path.display())]
    Generate {
        /// The description file.
        path: PathBuf,
        /// What failed.
        message: String,
    },
    /// `OUT_DIR` is not set and no output directory was given (not running under a build script).
    #[error("OUT_DIR is not set: call this from a build script or set `Builder::out_dir`")]
    NoOutDir,
}
