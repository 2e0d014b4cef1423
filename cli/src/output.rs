//! Writing a command's files: only after everything was computed, each through a temporary file
//! renamed into place, every failure reported with its path. And printing: [`say!`](crate::say)
//! returns an error where `print!` would panic, so a closed pipe (`kinegen generate | head -1`)
//! ends the command quietly.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};

/// One output file, rendered in memory before anything touches the disk.
pub struct File {
    /// The file name inside the output directory.
    pub name: String,
    /// Its whole contents.
    pub contents: Vec<u8>,
}

impl File {
    /// A text file.
    pub fn text(name: impl Into<String>, contents: String) -> Self {
        File { name: name.into(), contents: contents.into_bytes() }
    }
}

/// Creates `dir` (and its parents) and writes every file into it; returns the paths written.
///
/// Each file goes to a hidden `.<name>.tmp` first and is renamed over `<name>` once it is
/// complete, so a reader never sees a half-written file and a failed run never leaves one under
/// the final name.
///
/// # Errors
/// The first I/O failure, naming the path it happened on (the directory, or the file).
pub fn write_all(dir: &Path, files: &[File]) -> Result<Vec<PathBuf>> {
    fs::create_dir_all(dir)
        .with_context(|| format!("cannot create the output directory {}", dir.display()))?;
    let mut written = Vec::with_capacity(files.len());
    for file in files {
        let path = dir.join(&file.name);
        let tmp = dir.join(format!(".{}.tmp", file.name));
        let result = write_file(&tmp, &file.contents).and_then(|()| fs::rename(&tmp, &path));
        if let Err(e) = result {
            // Best effort: a leftover temporary file is only clutter, the error is what matters.
            let _ = fs::remove_file(&tmp);
            return Err(e).with_context(|| format!("cannot write {}", path.display()));
        }
        written.push(path);
    }
    Ok(written)
}

fn write_file(path: &Path, contents: &[u8]) -> std::io::Result<()> {
    let mut f = fs::File::create(path)?;
    f.write_all(contents)?;
    f.sync_all()
}

/// Writes `text` to standard output and flushes it.
///
/// # Errors
/// The I/O error, for example [`std::io::ErrorKind::BrokenPipe`] when the reader has gone.
pub fn print(text: &str) -> Result<()> {
    let mut out = std::io::stdout().lock();
    out.write_all(text.as_bytes())?;
    out.flush()?;
    Ok(())
}

/// `print!` that returns from the enclosing function with the error instead of panicking.
#[macro_export]
macro_rules! say {
    ($($arg:tt)*) => {
        $crate::output::print(&::std::format!($($arg)*))?
    };
}

/// Whether `e` comes from writing to a pipe whose reader has closed it.
pub fn is_broken_pipe(e: &anyhow::Error) -> bool {
    e.chain().any(|c| {
        c.downcast_ref::<std::io::Error>()
            .is_some_and(|e| e.kind() == std::io::ErrorKind::BrokenPipe)
    })
}

/// `e` and its causes on one line, `outer: inner`, leaving out a cause whose text the message
/// already holds (an I/O error that names its path and then repeats its OS error).
pub fn message(e: &anyhow::Error) -> String {
    let mut out = String::new();
    for cause in e.chain() {
        let text = cause.to_string();
        if out.contains(&text) {
            continue;
        }
        if !out.is_empty() {
            out += ": ";
        }
        out += &text;
    }
    out
}
