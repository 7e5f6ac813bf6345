//! Errors a user can cause: bad input, or a run that left physics behind. None of them panics.

use crate::Real;
use std::path::PathBuf;

/// Everything that can go wrong in gbpm, each naming what to fix.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A scenario field (its dotted path) or a command-line option (`--name`) is out of its
    /// admissible range.
    #[error("{} `{field}`: {reason}", if field.starts_with("--") { "option" } else { "scenario field" })]
    Field {
        /// Dotted path of the field, as written in the TOML file.
        field: String,
        /// Why the value is rejected, with the bound.
        reason: String,
    },
    /// A command or file format of an earlier gbpm that is gone: what replaces it.
    #[error("{what} is no longer part of gbpm: {instead} (see CHANGELOG.md)")]
    Removed {
        /// The command or format, as the user wrote it.
        what: String,
        /// What to use instead.
        instead: String,
    },
    /// A case file is malformed or out of bounds: the file, line and field, and why.
    #[error("{}{}{}{reason}", path.display(), line.map_or(String::new(), |l| format!(":{l}")), if field.is_empty() { ": ".to_string() } else { format!(": `{field}`: ") })]
    CaseFile {
        /// The file.
        path: PathBuf,
        /// The line (1-based) where the field is, when known.
        line: Option<usize>,
        /// The dotted field (`pair.0.friction`); empty for a syntax error.
        field: String,
        /// What is wrong, with the bound.
        reason: String,
    },
    /// A reference code cannot express a case (its conventions cannot give the case's values).
    #[error("{code} cannot run this case: {reason}")]
    NotExpressible {
        /// The code.
        code: &'static str,
        /// Why, naming the pair or feature.
        reason: String,
    },
    /// An unknown name on the command line or in a file (integrator, search structure...).
    #[error("unknown {kind} `{name}`; expected one of: {expected}")]
    UnknownName {
        /// What kind of name (e.g. "integrator").
        kind: &'static str,
        /// The name given.
        name: String,
        /// The admissible names.
        expected: String,
    },
    /// Two particles of the initial state overlap.
    #[error("initial state: particles {i} and {j} overlap by {overlap:.3e} m")]
    InitialOverlap {
        /// First particle id.
        i: usize,
        /// Second particle id.
        j: usize,
        /// Overlap depth, m.
        overlap: Real,
    },
    /// The state became non-physical during a run; a run's outputs hold the last good state.
    #[error("step {step}: particle {particle}: {reason}")]
    Run {
        /// The step at which the state went bad.
        step: u64,
        /// The particle id.
        particle: usize,
        /// What went wrong.
        reason: String,
    },
    /// A neighbour-search structure missed a true neighbour (its contract is broken).
    #[error(
        "step {step}: neighbour search `{search}` missed the pair ({i}, {j}) at distance {distance:.6e} m < search radius {radius:.6e} m"
    )]
    MissedNeighbour {
        /// Step.
        step: u64,
        /// Structure name.
        search: String,
        /// First particle.
        i: usize,
        /// Missed neighbour.
        j: usize,
        /// Their distance.
        distance: Real,
        /// The search radius.
        radius: Real,
    },
    /// A step failed (`first`) and so did the replay that gives the run's last good state
    /// back (`replay`): no state is written.
    #[error(
        "{first}; replaying the run to its last good step failed too ({replay}), so no \
         state.csv is written"
    )]
    Replay {
        /// Why the step failed.
        first: Box<Error>,
        /// Why the replay failed.
        replay: Box<Error>,
    },
    /// A run was stopped by a signal after finishing its step; its state, a checkpoint and
    /// its summary are written.
    #[error("interrupted by {} at step {step}", signal_name(*signal))]
    Interrupted {
        /// The signal's number (SIGINT 2, SIGTERM 15).
        signal: i32,
        /// The last step done.
        step: u64,
    },
    /// Reading or writing a file failed.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The OS error.
        source: std::io::Error,
    },
    /// A triangle mesh (an STL file, or triangles built in code when `path` is empty) that
    /// cannot be used: the file, the triangle (0-based) where there is one, and why.
    #[error("{}{}{reason}", if path.as_os_str().is_empty() { "triangle mesh: ".to_string() } else { format!("{}: ", path.display()) }, triangle.map_or(String::new(), |t| format!("triangle {t}: ")))]
    Mesh {
        /// The file; empty for a mesh built in code.
        path: PathBuf,
        /// The triangle at fault (0-based, in file order), when there is one.
        triangle: Option<usize>,
        /// What is wrong.
        reason: String,
    },
    /// A malformed input file (dump, trace...) with the place and reason.
    #[error("{path}: {reason}")]
    Format {
        /// The file.
        path: PathBuf,
        /// What is wrong and where.
        reason: String,
    },
}

/// The name of a signal gbpm handles.
pub fn signal_name(signal: i32) -> String {
    match signal {
        2 => "SIGINT".into(),
        15 => "SIGTERM".into(),
        n => format!("signal {n}"),
    }
}

/// gbpm's result type.
pub type Result<T> = std::result::Result<T, Error>;

impl Error {
    /// A field error, shorthand for validation code.
    pub fn field(field: impl Into<String>, reason: impl Into<String>) -> Self {
        Error::Field {
            field: field.into(),
            reason: reason.into(),
        }
    }

    /// The process exit code of this error: 1 for a run that left physics behind (the inputs
    /// were sound), 74 (sysexits' EX_IOERR) for a file that could not be read or written (a
    /// full disk, a permission), 2 for everything a user wrote wrong (a file, a field, an
    /// option, a path that does not exist, holds a NUL or is too long).
    pub fn exit_code(&self) -> u8 {
        match self {
            Error::Run { .. } | Error::MissedNeighbour { .. } | Error::Replay { .. } => 1,
            // A path that does not exist, holds a NUL or is too long is a path written wrong.
            Error::Io { source, .. }
                if !matches!(
                    source.kind(),
                    std::io::ErrorKind::NotFound
                        | std::io::ErrorKind::InvalidInput
                        | std::io::ErrorKind::InvalidFilename
                ) =>
            {
                74
            }
            // The shell's convention for a process ended by a signal.
            Error::Interrupted { signal, .. } => 128 + *signal as u8,
            _ => 2,
        }
    }

    /// An I/O error on `path`.
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Error::Io {
            path: path.into(),
            source,
        }
    }
}

/// A real as a message shows it: as written when that is short (0.001, 4000, 2.5e-7 as
/// 0.00000025), in scientific notation when it is very large or very small (1e308, not 309
/// digits).
pub fn number(x: Real) -> String {
    if x == 0.0 || !x.is_finite() || (1e-7..1e15).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// Text that is not UTF-8, as bad input: the line (1-based) of the first byte that is not,
/// and the reason.
pub fn not_utf8(e: &std::string::FromUtf8Error) -> (usize, String) {
    let valid = e.utf8_error().valid_up_to();
    let bytes = e.as_bytes();
    let line = bytes[..valid].iter().filter(|&&b| b == b'\n').count() + 1;
    (
        line,
        format!(
            "not UTF-8 text: byte {:#04x} at offset {valid} (save the file as UTF-8)",
            bytes[valid]
        ),
    )
}
