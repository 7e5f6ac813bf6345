//! Random bytes, and random mutations of real recorded files (bytes flipped, inserted or
//! cut, lines deleted, repeated, swapped, fields replaced by `nan`, `1.5`, `-1`...), fed to
//! the LIGGGHTS and YADE parsers: they never panic, and each result is either `Ok` with
//! well-formed frames (a mutation that left a valid file) or a bad-input error (exit code 2)
//! naming the file and, unless the reason concerns the whole file, the line.
//!
//! Case counts: 300 per property, about 2 s in release on one core of the 2-core machine.

use gbpm::case::Case;
use gbpm::harness::codes::{liggghts, yade};
use gbpm::harness::compare::suite;
use proptest::prelude::*;
use std::path::PathBuf;

fn recording(code: &str, file: &str) -> String {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("reference")
        .join(code)
        .join("two-sphere")
        .join(file);
    std::fs::read_to_string(path).unwrap()
}

fn two_sphere() -> Case {
    gbpm::case::load(&suite::find("two-sphere").unwrap())
        .unwrap()
        .remove(0)
}

/// An edit of a file, its positions as fractions of the file (so that one strategy fits every
/// file).
#[derive(Debug, Clone)]
enum Mutation {
    FlipBit(f64, u8),
    InsertByte(f64, u8),
    DeleteBytes(f64, usize),
    Truncate(f64),
    DeleteLine(f64),
    DuplicateLine(f64),
    SwapLines(f64, f64),
    ReplaceField(f64, usize, &'static str),
}

/// What a corrupt field may become.
const TOKENS: [&str; 14] = [
    "nan",
    "NaN",
    "inf",
    "-inf",
    "infinity",
    "1.5",
    "-1",
    "0",
    "x",
    "",
    "1e400",
    "3",
    "99999999999999999999999",
    "ITEM: TIMESTEP",
];

fn mutation() -> impl Strategy<Value = Mutation> {
    let at = 0.0..1.0f64;
    prop_oneof![
        (at.clone(), 0..8u8).prop_map(|(p, b)| Mutation::FlipBit(p, b)),
        (at.clone(), any::<u8>()).prop_map(|(p, b)| Mutation::InsertByte(p, b)),
        (at.clone(), 1..40usize).prop_map(|(p, n)| Mutation::DeleteBytes(p, n)),
        at.clone().prop_map(Mutation::Truncate),
        at.clone().prop_map(Mutation::DeleteLine),
        at.clone().prop_map(Mutation::DuplicateLine),
        (at.clone(), at.clone()).prop_map(|(a, b)| Mutation::SwapLines(a, b)),
        (at, 0..12usize, proptest::sample::select(&TOKENS[..]))
            .prop_map(|(p, f, t)| Mutation::ReplaceField(p, f, t)),
    ]
}

fn index(p: f64, len: usize) -> usize {
    ((p * len as f64) as usize).min(len.saturating_sub(1))
}

fn apply(bytes: &mut Vec<u8>, m: &Mutation) {
    let lines = |b: &[u8]| -> Vec<Vec<u8>> {
        b.split_inclusive(|&c| c == b'\n')
            .map(<[u8]>::to_vec)
            .collect()
    };
    match *m {
        Mutation::FlipBit(p, bit) if !bytes.is_empty() => {
            let k = index(p, bytes.len());
            bytes[k] ^= 1 << bit;
        }
        Mutation::InsertByte(p, b) => {
            let k = index(p, bytes.len() + 1);
            bytes.insert(k, b);
        }
        Mutation::DeleteBytes(p, n) if !bytes.is_empty() => {
            let k = index(p, bytes.len());
            bytes.drain(k..(k + n).min(bytes.len()));
        }
        Mutation::Truncate(p) => bytes.truncate(index(p, bytes.len() + 1)),
        Mutation::DeleteLine(p) | Mutation::DuplicateLine(p) | Mutation::SwapLines(p, _) => {
            let mut l = lines(bytes);
            if l.is_empty() {
                return;
            }
            let k = index(p, l.len());
            match *m {
                Mutation::DeleteLine(_) => {
                    l.remove(k);
                }
                Mutation::DuplicateLine(_) => l.insert(k, l[k].clone()),
                Mutation::SwapLines(_, q) => {
                    let j = index(q, l.len());
                    l.swap(k, j);
                }
                _ => unreachable!(),
            }
            *bytes = l.concat();
        }
        Mutation::ReplaceField(p, f, token) => {
            let mut l = lines(bytes);
            if l.is_empty() {
                return;
            }
            let k = index(p, l.len());
            let text = String::from_utf8_lossy(&l[k]).to_string();
            let mut fields: Vec<&str> = text.split_whitespace().collect();
            if fields.is_empty() {
                return;
            }
            let j = f % fields.len();
            fields[j] = token;
            l[k] = format!("{}\n", fields.join(" ")).into_bytes();
            *bytes = l.concat();
        }
        _ => {}
    }
}

/// The property: an error is bad input naming `file` and a line (or a whole-file reason).
fn check_error(e: &gbpm::Error, file: &str) -> Result<(), TestCaseError> {
    let text = e.to_string();
    prop_assert_eq!(e.exit_code(), 2, "{}", text);
    prop_assert!(
        text.contains(file),
        "the error does not name {}: {}",
        file,
        text
    );
    let whole_file = ["empty file", "no `Loop time of` line", "no wall time"];
    prop_assert!(
        text.contains(": line ") || whole_file.iter().any(|w| text.contains(w)),
        "no line in: {}",
        text
    );
    Ok(())
}

/// The well-formed frames `Ok` promises: `n` atoms with ids 0..n, finite values.
fn check_frames(frames: &[gbpm::harness::codes::Frame], n: usize) -> Result<(), TestCaseError> {
    for w in frames.windows(2) {
        prop_assert!(w[0].step < w[1].step);
    }
    for f in frames {
        prop_assert_eq!(f.atoms.len(), n);
        for (k, a) in f.atoms.iter().enumerate() {
            prop_assert_eq!(a.id, k);
            let v = [a.position, a.velocity, a.omega];
            prop_assert!(a.radius > 0.0 && v.iter().all(|x| x.iter().all(|c| c.is_finite())));
        }
    }
    Ok(())
}

fn check_pairs(frames: &[gbpm::harness::codes::PairFrame], n: usize) -> Result<(), TestCaseError> {
    for f in frames {
        for w in f.pairs.windows(2) {
            prop_assert!(w[0] < w[1], "pairs sorted and distinct");
        }
        prop_assert!(f.pairs.iter().all(|&(a, b)| a < b && b < n));
    }
    Ok(())
}

/// Parses `bytes` as LIGGGHTS's `file` (dump, pairs or log of a two-atom run).
fn liggghts_property(file: &str, bytes: &[u8]) -> Result<(), TestCaseError> {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join(file);
    std::fs::write(&path, bytes).unwrap();
    match file {
        liggghts::DUMP => match liggghts::read_dump(&path, 2) {
            Ok(frames) => check_frames(&frames, 2),
            Err(e) => check_error(&e, file),
        },
        liggghts::PAIRS => match liggghts::read_pairs(&path, 2) {
            Ok(frames) => check_pairs(&frames, 2),
            Err(e) => check_error(&e, file),
        },
        _ => match liggghts::read_log(&path) {
            Ok((thermo, t)) => {
                prop_assert!(t.is_finite() && t >= 0.0);
                for w in thermo.windows(2) {
                    prop_assert!(w[0].step < w[1].step);
                }
                prop_assert!(
                    thermo
                        .iter()
                        .all(|r| r.kinetic_energy.is_finite() && r.rotational_energy.is_finite())
                );
                Ok(())
            }
            Err(e) => check_error(&e, file),
        },
    }
}

/// Parses a YADE run whose `file` holds `bytes`, the other two files as recorded.
fn yade_property(case: &Case, file: &str, bytes: &[u8]) -> Result<(), TestCaseError> {
    let dir = tempfile::tempdir().unwrap();
    for name in [yade::FRAMES, yade::THERMO, yade::TIMING] {
        std::fs::write(dir.path().join(name), recording("yade", name)).unwrap();
    }
    std::fs::write(dir.path().join(file), bytes).unwrap();
    match yade::read_outputs(case, dir.path()) {
        Ok(out) => {
            check_frames(&out.frames, 2)?;
            check_pairs(&out.pairs, 2)?;
            prop_assert!(out.wall_time_s.is_finite() && out.wall_time_s >= 0.0);
            prop_assert!(out.thermo.iter().all(|r| r.kinetic_energy.is_finite()));
            Ok(())
        }
        Err(e) => check_error(&e, file),
    }
}

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: 300,
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

const LIGGGHTS_FILES: [&str; 3] = [liggghts::DUMP, liggghts::PAIRS, liggghts::LOG];
const YADE_FILES: [&str; 3] = [yade::FRAMES, yade::THERMO, yade::TIMING];

proptest! {
    #![proptest_config(config())]

    #[test]
    fn random_bytes_into_the_liggghts_parsers(
        file in proptest::sample::select(&LIGGGHTS_FILES[..]),
        bytes in proptest::collection::vec(any::<u8>(), 0..600),
    ) {
        liggghts_property(file, &bytes)?;
    }

    #[test]
    fn mutated_liggghts_recordings(
        file in proptest::sample::select(&LIGGGHTS_FILES[..]),
        edits in proptest::collection::vec(mutation(), 1..5),
    ) {
        let mut bytes = recording("liggghts", file).into_bytes();
        for m in &edits {
            apply(&mut bytes, m);
        }
        liggghts_property(file, &bytes)?;
    }

    #[test]
    fn random_bytes_into_the_yade_parser(
        file in proptest::sample::select(&YADE_FILES[..]),
        bytes in proptest::collection::vec(any::<u8>(), 0..600),
    ) {
        yade_property(&two_sphere(), file, &bytes)?;
    }

    #[test]
    fn mutated_yade_recordings(
        file in proptest::sample::select(&YADE_FILES[..]),
        edits in proptest::collection::vec(mutation(), 1..5),
    ) {
        let mut bytes = recording("yade", file).into_bytes();
        for m in &edits {
            apply(&mut bytes, m);
        }
        yade_property(&two_sphere(), file, &bytes)?;
    }
}

/// The mutations reach both outcomes (a valid file, and one the parser must refuse), so that
/// the properties above are not vacuous.
#[test]
fn mutations_give_both_valid_and_invalid_files() {
    let text = recording("liggghts", liggghts::DUMP).into_bytes();
    let parse = |bytes: &[u8]| {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join(liggghts::DUMP);
        std::fs::write(&path, bytes).unwrap();
        liggghts::read_dump(&path, 2).is_ok()
    };
    // Swapping a line with itself leaves the file valid; a field made `nan` does not.
    let mut same = text.clone();
    apply(&mut same, &Mutation::SwapLines(0.5, 0.5));
    assert!(parse(&same));
    // Line 32 is a row of atom 1 (x in field 2).
    let mut nan = text.clone();
    apply(&mut nan, &Mutation::ReplaceField(31.5 / 451.0, 2, "nan"));
    assert!(!parse(&nan));
}
