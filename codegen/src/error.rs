//! [`Error`]: what the build-script path ([`crate::build`]) and the CLI report.

use std::fmt;
use std::path::PathBuf;

/// An error of the build-script API: reading, validating or writing a robot.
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
    /// The description file has mistakes, each at a known place.
    #[error("{}", Listing { path, problems })]
    Description {
        /// The description file.
        path: PathBuf,
        /// Every problem found, in file order of discovery (never empty).
        problems: Vec<Diagnostic>,
    },
    /// A [`Builder`](crate::build::Builder) option has a value the generator cannot use.
    #[error("`Builder::{option}`: {message}")]
    Option {
        /// The option, for example `runtime_path`.
        option: &'static str,
        /// What is wrong with its value.
        message: String,
    },
    /// Two robots of one build script map to one output file (their type names have one
    /// snake-case form), so the second would overwrite the first.
    #[error(
        "{} and {} both generate {} (types `{first_name}` and `{second_name}`): rename one",
        first.display(),
        second.display(),
        out.display()
    )]
    OutputClash {
        /// The output file.
        out: PathBuf,
        /// The description written there first.
        first: PathBuf,
        /// Its type name.
        first_name: String,
        /// The description that would overwrite it.
        second: PathBuf,
        /// Its type name.
        second_name: String,
    },
    /// `OUT_DIR` is not set and no output directory was given (not running under a build script).
    #[error("OUT_DIR is not set: call this from a build script or set `Builder::out_dir`")]
    NoOutDir,
}

impl Error {
    /// The message as `cargo::error=` instructions, one per problem and note (Cargo reads one
    /// instruction per line, so a multi-line message is split, never cut short).
    ///
    /// Printed by a build script, they make Cargo show each line as `error: <crate>: <line>`
    /// and fail the build once the script returns, without the panic and backtrace of
    /// `expect` (`cargo::error` needs Cargo 1.84, below this crate's minimum Rust).
    pub fn cargo_errors(&self) -> Vec<String> {
        self.to_string().lines().map(|line| format!("cargo::error={line}")).collect()
    }

    /// Prints [`Error::cargo_errors`] to standard output, where Cargo reads a build script's
    /// instructions. For a `build.rs` that drives a [`Builder`](crate::build::Builder):
    ///
    /// ```no_run
    /// // build.rs
    /// let mut builder = kinegen_codegen::build::Builder::new();
    /// if let Err(e) = builder.runtime_path("::kinegen").compile("robot.toml") {
    ///     e.report_to_cargo(); // the build fails with `robot.toml:line:column: …`
    /// }
    /// ```
    pub fn report_to_cargo(&self) {
        for line in self.cargo_errors() {
            println!("{line}");
        }
    }
}

/// One problem of a description file, at a 1-based line and column (in characters).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Diagnostic {
    /// 1-based line.
    pub line: usize,
    /// 1-based column, in characters.
    pub column: usize,
    /// What is wrong, lower-case, keys in backticks.
    pub message: String,
    /// Related places (a duplicate's first use, the other chain of a pair).
    pub notes: Vec<Diagnostic>,
}

/// `path:line:column: message`, one line per problem and note.
struct Listing<'a> {
    path: &'a PathBuf,
    problems: &'a [Diagnostic],
}

impl fmt::Display for Listing<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let path = self.path.display();
        for (i, d) in self.problems.iter().enumerate() {
            if i > 0 {
                writeln!(f)?;
            }
            write!(f, "{path}:{}:{}: {}", d.line, d.column, d.message)?;
            for n in &d.notes {
                write!(f, "\n{path}:{}:{}: note: {}", n.line, n.column, n.message)?;
            }
        }
        Ok(())
    }
}
