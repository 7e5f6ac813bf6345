//! What a reference code's run gives back, parsed: state frames, contact-pair frames and the
//! thermo table, in gbpm's terms (0-based ids, SI units), whichever code wrote them; and the
//! checked readers both adapters parse their files with (errors name the file and line).

use crate::{Error, Real, Result, Vec3};
use std::path::Path;

/// What a code produced for a case: state frames, contact-pair frames, energies, wall time.
#[derive(Debug, Clone, Default, serde::Serialize, serde::Deserialize)]
pub struct Outputs {
    /// State frames.
    pub frames: Vec<Frame>,
    /// Contacting pairs per frame.
    pub pairs: Vec<PairFrame>,
    /// Kinetic energies over time.
    pub thermo: Vec<Thermo>,
    /// Wall time of the stepping loop, s.
    pub wall_time_s: Real,
}

/// One atom of a dump frame (gbpm's 0-based id).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct DumpAtom {
    /// gbpm id (LIGGGHTS id - 1).
    pub id: usize,
    /// Radius, m.
    pub radius: Real,
    /// Position, m.
    pub position: Vec3,
    /// Velocity, m/s.
    pub velocity: Vec3,
    /// Angular velocity, rad/s.
    pub omega: Vec3,
}

/// A dump frame: the step and its atoms sorted by id.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Frame {
    /// Step.
    pub step: u64,
    /// Atoms, sorted by id.
    pub atoms: Vec<DumpAtom>,
}

/// A frame of contacting pairs (gbpm ids, lower first, sorted).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PairFrame {
    /// Step.
    pub step: u64,
    /// Contacting pairs.
    pub pairs: Vec<(usize, usize)>,
}

/// One row of the thermo table: step, translational and rotational kinetic energy (J), and,
/// where the code reports them, the spheres in the run and the mass that left it.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Thermo {
    /// Step.
    pub step: u64,
    /// Translational kinetic energy, J.
    pub kinetic_energy: Real,
    /// Rotational kinetic energy, J.
    pub rotational_energy: Real,
    /// Spheres in the run (0 where the code does not report it).
    #[serde(default)]
    pub atoms: usize,
    /// Mass that left through the outlets so far, kg (0 for a case without insertion or
    /// outlets).
    #[serde(default)]
    pub discharged_mass_kg: Real,
    /// The torque the spheres exert on the first turning wall about its pivot, N m, where the
    /// code reports it (a drum's driving torque is its opposite).
    #[serde(default)]
    pub turning_wall_torque: Option<[Real; 3]>,
    /// Wall seconds since the run's start, where the case asked for the clock
    /// ([`Case::clock`](crate::case::Case::clock)).
    #[serde(default)]
    pub wall_clock_s: Option<Real>,
}

/// A format error at `line` (1-based) of `path`.
pub(super) fn at(path: &Path, line: usize, reason: impl std::fmt::Display) -> Error {
    Error::Format {
        path: path.into(),
        reason: format!("line {line}: {reason}"),
    }
}

/// The text of an output file that must hold something and end with a newline: the codes
/// end every line they write, so a last line without one is a file cut short.
pub(super) fn read_output(path: &Path, what: &str) -> Result<String> {
    let text = read_utf8(path)?;
    if text.trim().is_empty() {
        return Err(Error::Format {
            path: path.into(),
            reason: format!("empty file: the program wrote no {what}"),
        });
    }
    Ok(text)
}

/// A file's text; bytes that are not UTF-8 are bad input (exit code 2) at their line, not a
/// failure to read.
pub(super) fn read_utf8(path: &Path) -> Result<String> {
    let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    String::from_utf8(bytes).map_err(|e| {
        let good = e.utf8_error().valid_up_to();
        let bytes = e.as_bytes();
        let line = bytes[..good].iter().filter(|&&b| b == b'\n').count() + 1;
        at(
            path,
            line,
            format!(
                "byte {} is not UTF-8 text: not an output of the program",
                good + 1
            ),
        )
    })
}

/// The error of a file whose last line has no newline, checked after the content parsed (a
/// truncation the content does not show, such as one inside the last number).
pub(super) fn ends_with_newline(path: &Path, text: &str) -> Result<()> {
    if text.ends_with('\n') {
        Ok(())
    } else {
        Err(at(
            path,
            text.lines().count(),
            "the last line has no newline: the file is truncated",
        ))
    }
}

/// A finite number, or the error naming the line and column.
pub(super) fn finite(path: &Path, line: usize, column: &str, field: &str) -> Result<Real> {
    match field.parse::<Real>() {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(_) => Err(at(
            path,
            line,
            format!("{column} `{field}` is not a finite number"),
        )),
        Err(_) => Err(at(
            path,
            line,
            format!("{column} `{field}` is not a number"),
        )),
    }
}

/// A whole-number id, or the error naming the line.
pub(super) fn integer(path: &Path, line: usize, what: &str, field: &str) -> Result<usize> {
    field
        .parse::<usize>()
        .map_err(|_| at(path, line, format!("{what} `{field}` is not an integer")))
}
