//! [`Errors`]: collects every spanned error of one derive so the user sees all mistakes at once.

use proc_macro2::Span;

/// An accumulator of `syn::Error`s. Finish it with [`Errors::finish`]; dropping it with errors
/// still inside is a bug, caught in debug builds.
#[derive(Default)]
pub struct Errors {
    errors: Option<syn::Error>,
    finished: bool,
}

impl Errors {
    /// An empty accumulator.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds an error at `span`.
    pub fn error(&mut self, span: Span, message: impl std::fmt::Display) {
        self.push(syn::Error::new(span, message));
    }

    /// Adds an error.
    pub fn push(&mut self, e: syn::Error) {
        match &mut self.errors {
            Some(all) => all.combine(e),
            None => self.errors = Some(e),
        }
    }

    /// Whether any error was added.
    pub fn has_errors(&self) -> bool {
        self.errors.is_some()
    }

    /// All errors merged into one (`Err`), or `Ok(())` when there were none.
    pub fn finish(mut self) -> Result<(), syn::Error> {
        self.finished = true;
        match self.errors.take() {
            Some(e) => Err(e),
            None => Ok(()),
        }
    }
}

impl Drop for Errors {
    fn drop(&mut self) {
        if !self.finished && self.errors.is_some() && !std::thread::panicking() {
            debug_assert!(false, "attr::Errors dropped without finish()");
        }
    }
}
