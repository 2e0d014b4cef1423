//! The geometric method's construction drawn (an analog of the paper's Fig. 3) and the interior
//! angles `ψ_i` along each path with the two chains it selects (docs/model.md §5).

use anyhow::Result;

use super::PathDef;
use crate::output::File;

/// The figures of this module for every path.
pub(super) fn figures(_paths: &[PathDef]) -> Result<Vec<File>> {
    Ok(Vec::new())
}
