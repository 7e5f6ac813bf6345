//! The command line lists its choices and takes the same options everywhere: every command's
//! `--help` lists the integrators, correctors, searches and codes from the library's one list
//! of each (the names case files use, spelled the same by serde), takes `--threads` and
//! `--quiet`, and carries no internal labels; `--threads` changes no bit of a result and
//! `--quiet` silences the progress lines.

use gbpm::harness::compare::Code;
use gbpm::integrate::{CorrectorSet, IntegratorKind};
use gbpm::neighbour::SearchKind;
use std::process::{Command, Output};

fn gbpm(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_gbpm"))
        .args(args)
        .output()
        .unwrap()
}

fn help(command: &str) -> String {
    let out = gbpm(&[command, "--help"]);
    assert!(out.status.success(), "gbpm {command} --help");
    String::from_utf8(out.stdout).unwrap()
}

const COMMANDS: [&str; 8] = [
    "sandfill",
    "run",
    "resume",
    "deck",
    "compare",
    "case",
    "bench",
    "integrators",
];

/// The name serde writes for `value` (a TOML file reads the same string).
fn serde_name(value: impl serde::Serialize) -> String {
    serde_json::to_value(value)
        .unwrap()
        .as_str()
        .unwrap()
        .to_string()
}

#[test]
fn each_kind_has_one_spelling_for_serde_clap_and_its_name() {
    use clap::ValueEnum;
    let clap_name = |v: Option<clap::builder::PossibleValue>| v.unwrap().get_name().to_string();
    for (k, name) in IntegratorKind::ALL.iter().zip(gbpm::integrate::NAMES) {
        assert_eq!((k.name(), serde_name(k)), (name, name.to_string()));
        assert_eq!(clap_name(k.to_possible_value()), name);
        assert_eq!(IntegratorKind::by_name(name).unwrap(), *k);
    }
    for (k, name) in SearchKind::ALL.iter().zip(gbpm::neighbour::NAMES) {
        assert_eq!((k.name(), serde_name(k)), (name, name.to_string()));
        assert_eq!(clap_name(k.to_possible_value()), name);
        assert_eq!(SearchKind::by_name(name).unwrap(), *k);
    }
    for c in Code::value_variants() {
        assert_eq!(clap_name(c.to_possible_value()), c.name());
        assert_eq!(serde_name(c), c.name());
        assert_eq!(Code::by_name(c.name()).unwrap(), *c);
    }
    for c in CorrectorSet::value_variants() {
        assert_eq!(clap_name(c.to_possible_value()), serde_name(c));
    }
}

#[test]
fn help_lists_the_choices_of_each_flag() {
    let names = |list: &[&str]| list.iter().map(|n| format!("- {n}:")).collect::<Vec<_>>();
    let sandfill = help("sandfill");
    let mut wanted = names(&gbpm::integrate::NAMES);
    wanted.extend(names(&gbpm::neighbour::NAMES));
    wanted.extend(names(&["velocity-dependent", "position-only"]));
    for w in &wanted {
        assert!(
            sandfill.contains(w.as_str()),
            "sandfill --help lacks {w}:\n{sandfill}"
        );
    }
    let compare = help("compare");
    for w in names(&["liggghts", "yade"])
        .iter()
        .chain(&names(&gbpm::integrate::NAMES))
    {
        assert!(
            compare.contains(w.as_str()),
            "compare --help lacks {w}:\n{compare}"
        );
    }
    let bench = help("bench");
    assert!(bench.contains("- all:"), "{bench}");
    assert!(help("deck").contains("- yade:"));
}

#[test]
fn every_command_takes_threads_and_quiet_and_no_help_names_an_issue() {
    for command in COMMANDS {
        let text = help(command);
        assert!(text.contains("--threads <N>"), "{command}: {text}");
        assert!(text.contains("--quiet"), "{command}: {text}");
        assert!(!text.to_lowercase().contains("issue"), "{command}: {text}");
    }
    let top = String::from_utf8(gbpm(&["--help"]).stdout).unwrap();
    assert!(!top.to_lowercase().contains("issue"), "{top}");
}

/// `--threads` changes the wall time only: a case run on one and on two threads writes the
/// same final state, byte for byte.
#[test]
fn threads_leave_a_runs_bits_unchanged() {
    let dir = tempfile::tempdir().unwrap();
    let mut states = Vec::new();
    for threads in ["1", "2"] {
        let out_dir = dir.path().join(threads);
        let out = gbpm(&[
            "run",
            "two-sphere",
            "--threads",
            threads,
            "--quiet",
            "--out",
            out_dir.to_str().unwrap(),
        ]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        states.push(std::fs::read(out_dir.join("two-sphere/state.csv")).unwrap());
    }
    assert!(!states[0].is_empty());
    assert_eq!(states[0], states[1]);
}

/// `gbpm bench` prints a progress line per run when its bar is hidden (not a terminal);
/// `--quiet` prints none, and the report still goes to stdout.
#[test]
fn quiet_silences_the_progress_lines() {
    let dir = tempfile::tempdir().unwrap();
    let bench = |out: &str, quiet: bool| {
        let out_dir = dir.path().join(out);
        let mut args = vec!["bench", "--sizes", "20", "--search", "brute-force"];
        args.extend(["--steps", "200", "--out", out_dir.to_str().unwrap()]);
        if quiet {
            args.push("--quiet");
        }
        let out = gbpm(&args);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        (
            String::from_utf8(out.stdout).unwrap(),
            String::from_utf8(out.stderr).unwrap(),
        )
    };
    let (stdout, stderr) = bench("loud", false);
    assert!(stderr.contains("1/1"), "{stderr}");
    assert!(stdout.contains("brute-force"), "{stdout}");
    let (stdout, stderr) = bench("quiet", true);
    assert_eq!(stderr, "");
    assert!(stdout.contains("brute-force"), "{stdout}");
}

/// `compare.csv` at the root of a case run's `--out` is an output like any other: listed in
/// that root's `manifest.json` and under the same reuse rules. Another case run into the
/// same root is refused unless `--replace`; `--resume` is for the case that wrote it; a
/// user's own `compare.csv` there is never overwritten, not even with `--replace`.
#[test]
fn a_case_runs_compare_csv_is_listed_and_never_silently_replaced() {
    let dir = tempfile::tempdir().unwrap();
    let root = dir.path().join("X");
    let run = |case: &str, flags: &[&str]| {
        let mut args = vec!["run", case, "--quiet", "--out", root.to_str().unwrap()];
        args.extend(flags);
        let out = gbpm(&args);
        let text = String::from_utf8_lossy(&out.stdout).to_string()
            + &String::from_utf8_lossy(&out.stderr);
        (out.status.code(), text)
    };
    let compare = root.join("compare.csv");
    let (code, text) = run("two-sphere", &[]);
    assert_eq!(code, Some(0), "{text}");
    let first = std::fs::read(&compare).unwrap();
    let manifest = std::fs::read_to_string(root.join("manifest.json")).unwrap_or_default();
    assert!(
        manifest.contains("\"compare.csv\""),
        "the root's manifest: {manifest}"
    );

    // Another case into the same root: refused, nothing replaced.
    let (code, text) = run("sphere-wall", &[]);
    assert_eq!(code, Some(2), "{text}");
    assert!(text.contains("--replace"), "{text}");
    assert!(!root.join("sphere-wall").exists(), "nothing ran: {text}");
    let (code, text) = run("sphere-wall", &["--resume"]);
    assert_eq!(code, Some(2), "{text}");
    assert!(text.contains("another case"), "{text}");
    assert_eq!(std::fs::read(&compare).unwrap(), first);
    // The same case resumes; --replace replaces.
    let (code, text) = run("two-sphere", &["--resume"]);
    assert_eq!(code, Some(0), "{text}");
    let (code, text) = run("sphere-wall", &["--replace"]);
    assert_eq!(code, Some(0), "{text}");
    assert!(
        std::fs::read_to_string(&compare)
            .unwrap()
            .contains("sphere-wall")
    );
    assert!(
        root.join("two-sphere").is_dir(),
        "the other case's point is kept"
    );

    // A user's own compare.csv is refused, with --replace too, and kept.
    let mine = dir.path().join("mine");
    std::fs::create_dir(&mine).unwrap();
    std::fs::write(mine.join("compare.csv"), "my notes\n").unwrap();
    for flags in [&[][..], &["--replace"][..]] {
        let mut args = vec![
            "run",
            "two-sphere",
            "--quiet",
            "--out",
            mine.to_str().unwrap(),
        ];
        args.extend(flags);
        let out = gbpm(&args);
        assert_eq!(out.status.code(), Some(2), "{flags:?}");
        assert_eq!(
            std::fs::read_to_string(mine.join("compare.csv")).unwrap(),
            "my notes\n"
        );
        assert!(!mine.join("two-sphere").exists(), "nothing ran");
    }
}

/// `gbpm compare` claims its root the same way: its compare.csv and figures are listed, a
/// second comparison into the same `--out` is refused unless `--replace`, and a user's own
/// figure of a plot's name is kept.
#[test]
fn a_comparisons_compare_csv_and_figures_are_listed_and_kept() {
    let dir = tempfile::tempdir().unwrap();
    let reference = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("reference");
    let compare = |out: &std::path::Path, flags: &[&str]| {
        let mut args = vec![
            "compare",
            "chung-ooi/test4",
            "--code",
            "liggghts",
            "--quiet",
        ];
        args.extend(["--reference", reference.to_str().unwrap()]);
        args.extend(["--out", out.to_str().unwrap()]);
        args.extend(flags);
        let out = gbpm(&args);
        let text = String::from_utf8_lossy(&out.stdout).to_string()
            + &String::from_utf8_lossy(&out.stderr);
        (out.status.code(), text)
    };
    let root = dir.path().join("X");
    let (code, text) = compare(&root, &[]);
    assert_eq!(code, Some(0), "{text}");
    let manifest = std::fs::read_to_string(root.join("manifest.json")).unwrap_or_default();
    for name in [
        "\"compare.csv\"",
        "\"plot-restitution.png\"",
        "\"plot-restitution.svg\"",
    ] {
        assert!(manifest.contains(name), "{name}: {manifest}");
    }
    let (code, text) = compare(&root, &[]);
    assert_eq!(code, Some(2), "{text}");
    assert!(text.contains("--replace"), "{text}");
    let (code, text) = compare(&root, &["--replace"]);
    assert_eq!(code, Some(0), "{text}");

    let mine = dir.path().join("mine");
    std::fs::create_dir(&mine).unwrap();
    std::fs::write(mine.join("plot-restitution.png"), "mine").unwrap();
    let (code, text) = compare(&mine, &["--replace"]);
    assert_eq!(code, Some(2), "{text}");
    assert_eq!(
        std::fs::read_to_string(mine.join("plot-restitution.png")).unwrap(),
        "mine"
    );
}
