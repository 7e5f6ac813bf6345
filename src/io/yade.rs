//! YADE 2023.02a: the script written from a case, and the parser of its state export.

use crate::cases::Case;
use crate::compare::Outputs;
use crate::{Error, Result};
use std::path::Path;

/// The script's file name.
pub const SCRIPT: &str = "script.py";

/// Writes the YADE script of `case` into `dir`.
pub fn write_script(_case: &Case, dir: &Path) -> Result<()> {
    Err(Error::Format {
        path: dir.into(),
        reason: "the YADE script writer is not written yet".into(),
    })
}

/// Parses the outputs of a YADE run in `dir`.
pub fn read_outputs(_case: &Case, dir: &Path) -> Result<Outputs> {
    Err(Error::Format {
        path: dir.into(),
        reason: "the YADE export parser is not written yet".into(),
    })
}
