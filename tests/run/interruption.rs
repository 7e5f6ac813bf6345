//! What a user gets when a run is stopped, killed, starved of disk or pointed at a directory
//! that holds other files: complete files only, nothing of theirs overwritten, and a run that
//! resumes to the same bits as one that was never stopped. Every run here is the real `gbpm`
//! process, stopped by real signals.

use crate::common;

use gbpm::io::checkpoint;
use gbpm::io::summary::Summary;
use gbpm::run;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output};
use std::time::{Duration, Instant};

fn gbpm() -> Command {
    Command::new(env!("CARGO_BIN_EXE_gbpm"))
}

/// A case file of a small fill under 20 g, which piles up within a few thousand steps.
fn config(dir: &Path) -> PathBuf {
    let text = common::sandfill_case(&[
        ("parameters.n", Some("300")),
        ("time.gravity", Some("[0.0, 0.0, -196.2]")),
        ("output.dump_every", Some("100")),
    ]);
    let path = dir.join("fill.toml");
    std::fs::write(&path, text).unwrap();
    path
}

fn fill(config: &Path, out: &Path, steps: u64) -> Command {
    let mut c = gbpm();
    c.args(["sandfill", "--config"])
        .arg(config)
        .args(["--steps", &steps.to_string(), "--out"])
        .arg(out);
    c
}

fn done(c: &mut Command) -> Output {
    let out = c.output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains("panicked"), "{stderr}");
    out
}

fn ok(c: &mut Command) {
    let out = done(c);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

fn signal(child: &Child, name: &str) {
    let sent = Command::new("kill")
        .args(["-s", name, &child.id().to_string()])
        .status()
        .unwrap();
    assert!(sent.success());
}

/// Waits until `path` exists and holds at least `lines` lines (the run is under way).
fn wait_for(path: &Path, lines: usize) {
    let start = Instant::now();
    while std::fs::read_to_string(path).map_or(0, |t| t.lines().count()) < lines {
        assert!(
            start.elapsed() < Duration::from_secs(60),
            "{} never grew",
            path.display()
        );
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// Every file of a run directory is whole: trace rows complete, the state, the checkpoint
/// and the summary readable; no file under a final name is cut.
fn assert_complete(dir: &Path) {
    let trace = std::fs::read_to_string(dir.join("trace.csv")).unwrap();
    assert!(
        trace.is_empty() || trace.ends_with('\n'),
        "trace.csv ends mid-row"
    );
    gbpm::io::trace::read(&dir.join("trace.csv")).unwrap();
    for (name, read) in [
        (
            "state.csv",
            (|p| gbpm::io::state::read(p).map(drop)) as fn(&Path) -> _,
        ),
        (checkpoint::FILE, |p| run::read_checkpoint(p).map(drop)),
        ("summary.json", |p| Summary::read(p).map(drop)),
    ] {
        let path = dir.join(name);
        if path.exists() {
            read(&path).unwrap_or_else(|e| panic!("{name} is not whole: {e}"));
        }
    }
}

#[test]
fn sigint_and_sigterm_stop_after_the_step_and_the_run_resumes_to_the_same_bits() {
    let root = tempfile::tempdir().unwrap();
    let config = config(root.path());
    for (name, code) in [("INT", 130), ("TERM", 143)] {
        let dir = root.path().join(name);
        let mut child = fill(&config, &dir, 1_000_000).spawn().unwrap();
        wait_for(&dir.join("trace.csv"), 4);
        signal(&child, name);
        let status = child.wait().unwrap();
        assert_eq!(status.code(), Some(code), "SIG{name}");
        let summary = Summary::read(&dir.join("summary.json")).unwrap();
        assert_eq!(summary.status, "interrupted", "SIG{name}");
        let step = summary.steps;
        let c = run::read_checkpoint(&dir.join(checkpoint::FILE)).unwrap();
        assert_eq!(
            c.snapshot.step, step,
            "the checkpoint is at the step the summary gives"
        );
        let rows = gbpm::io::trace::read(&dir.join("trace.csv")).unwrap();
        assert_eq!(rows.last().unwrap().step, step, "a trace row at the stop");
        assert_complete(&dir);

        // Resumed a thousand steps further, against a run straight there.
        let to = step + 1000;
        ok(gbpm()
            .arg("resume")
            .arg(&dir)
            .args(["--steps", &to.to_string()]));
        let straight = root.path().join(format!("{name}-straight"));
        ok(&mut fill(&config, &straight, to));
        let state = |d: &Path| std::fs::read(d.join("state.csv")).unwrap();
        assert!(
            state(&dir) == state(&straight),
            "SIG{name}: resumed state differs"
        );
        // The walls' loads continue too, byte for byte: the rows the interrupt wrote at its
        // step (not one of the cadence's) are gone, as are its trace row's.
        let walls = |d: &Path| std::fs::read(d.join("walls.csv")).unwrap();
        assert!(
            walls(&dir) == walls(&straight),
            "SIG{name}: resumed walls.csv differs"
        );
        let steps = |d: &Path| -> Vec<u64> {
            let rows = gbpm::io::trace::read(&d.join("trace.csv")).unwrap();
            rows.iter().map(|r| r.step).collect()
        };
        assert_eq!(steps(&dir), steps(&straight), "SIG{name}: trace rows");
        let summary = Summary::read(&dir.join("summary.json")).unwrap();
        assert_eq!(
            (summary.status.as_str(), summary.resumed_from_step),
            ("completed", Some(step))
        );
    }
}

/// A second SIGINT while the first one's files are written ends the process at once: exit
/// 130, no summary (it is written last), every file there whole. (50000 spheres: the first
/// signal's state and checkpoint take about 0.7 s to write, the second comes 0.1 s after the
/// first, late enough not to merge with it as a pending signal.)
#[test]
fn a_second_sigint_ends_the_process_at_once() {
    let root = tempfile::tempdir().unwrap();
    let text = common::sandfill_case(&[
        ("parameters.n", Some("50000")),
        ("output.dump_every", Some("10")),
    ]);
    let config = root.path().join("fill.toml");
    std::fs::write(&config, text).unwrap();
    let dir = root.path().join("out");
    let mut child = fill(&config, &dir, 1_000_000).spawn().unwrap();
    wait_for(&dir.join("trace.csv"), 3);
    let pid = child.id().to_string();
    let sent = Command::new("sh")
        .args([
            "-c",
            &format!("kill -s INT {pid}; sleep 0.1; kill -s INT {pid}"),
        ])
        .status()
        .unwrap();
    assert!(sent.success());
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(130));
    assert!(
        !dir.join("summary.json").exists(),
        "the run went on to write its summary after the second signal"
    );
    assert_complete(&dir);
}

#[test]
fn sigkill_at_random_moments_then_resume_ends_with_the_same_bits() {
    let root = tempfile::tempdir().unwrap();
    let config = config(root.path());
    let (dir, steps) = (root.path().join("killed"), 6000);
    let straight = root.path().join("straight");
    ok(&mut fill(&config, &straight, steps));
    // A varied, reproducible sequence of moments to kill at.
    let mut delays = [130u64, 45, 260, 90].into_iter().cycle();
    let (mut kills, mut resumed_from) = (0, Vec::new());
    loop {
        let mut c = if dir.join(checkpoint::FILE).exists() {
            resumed_from.push(
                run::read_checkpoint(&dir.join(checkpoint::FILE))
                    .unwrap()
                    .snapshot
                    .step,
            );
            let mut c = gbpm();
            c.arg("resume").arg(&dir);
            c
        } else {
            let mut c = fill(&config, &dir, steps);
            c.args(["--replace", "--checkpoint-every", "500"]);
            c
        };
        let mut child = c.spawn().unwrap();
        if kills < 3 {
            std::thread::sleep(Duration::from_millis(delays.next().unwrap()));
            signal(&child, "KILL");
            kills += 1;
        }
        let status = child.wait().unwrap();
        if dir.exists() {
            assert_complete(&dir);
        }
        if status.success() {
            break;
        }
        assert!(kills <= 3, "the last, unkilled run failed: {status}");
    }
    let state = |d: &Path| std::fs::read(d.join("state.csv")).unwrap();
    assert!(
        resumed_from.iter().any(|&k| k > 0 && k < steps),
        "no kill fell between two checkpoints: resumed from {resumed_from:?}"
    );
    assert!(
        state(&dir) == state(&straight),
        "the killed and resumed run differs"
    );
}

#[test]
fn a_reused_directory_is_refused_and_replace_removes_only_the_runs_files() {
    let root = tempfile::tempdir().unwrap();
    let config = config(root.path());
    let dir = root.path().join("out");
    ok(fill(&config, &dir, 200).args(["--vtk-every", "100"]));
    assert!(dir.join("particles-00000200.vtp").exists());
    std::fs::write(dir.join("notes.txt"), "mine").unwrap();

    let out = done(&mut fill(&config, &dir, 100));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("--replace") && stderr.contains("manifest.json"),
        "{stderr}"
    );

    // A symlink planted under an output's name: --replace removes the link, not its target.
    let target = root.path().join("precious.csv");
    std::fs::write(&target, "keep me").unwrap();
    std::fs::remove_file(dir.join("state.csv")).unwrap();
    std::os::unix::fs::symlink(&target, dir.join("state.csv")).unwrap();
    ok(fill(&config, &dir, 100).arg("--replace"));
    assert_eq!(std::fs::read_to_string(&target).unwrap(), "keep me");
    assert!(
        !std::fs::symlink_metadata(dir.join("state.csv"))
            .unwrap()
            .is_symlink()
    );
    assert_eq!(
        std::fs::read_to_string(dir.join("notes.txt")).unwrap(),
        "mine"
    );
    for stale in [
        "particles-00000000.vtp",
        "particles-00000100.vtp",
        "walls-00000200.vtp",
        "contacts.pvd",
    ] {
        assert!(
            !dir.join(stale).exists(),
            "{stale} of the earlier run is still there"
        );
    }
    let manifest = std::fs::read_to_string(dir.join("manifest.json")).unwrap();
    for name in ["trace.csv", "state.csv", "summary.json"] {
        assert!(manifest.contains(name), "{manifest}");
    }
    assert!(!manifest.contains(".vtp"), "{manifest}");

    // Files of output names that no manifest lists: refused, even with --replace.
    let foreign = root.path().join("foreign");
    std::fs::create_dir(&foreign).unwrap();
    std::fs::write(foreign.join("trace.csv"), "not gbpm's").unwrap();
    let out = done(fill(&config, &foreign, 10).arg("--replace"));
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(
        std::fs::read_to_string(foreign.join("trace.csv")).unwrap(),
        "not gbpm's"
    );
}

#[test]
fn a_full_disk_exits_74_and_leaves_the_last_complete_files() {
    let root = tempfile::tempdir().unwrap();
    let config = config(root.path());
    let dir = root.path().join("out");
    ok(fill(&config, &dir, 1000).args(["--checkpoint-every", "1000"]));
    let before = std::fs::read(dir.join("state.csv")).unwrap();
    // A file-size limit (SIGXFSZ ignored, so a write fails with EFBIG as on a full disk) that
    // the trace rows fit in and the state (60 KB) and checkpoint do not.
    let exe = env!("CARGO_BIN_EXE_gbpm");
    let out = done(Command::new("sh").arg("-c").arg(format!(
        "trap '' XFSZ; ulimit -f 40; exec {exe} resume {} --steps 2000",
        dir.display()
    )));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(74), "{stderr}");
    assert!(
        stderr.contains("state.csv") && stderr.contains("too large"),
        "{stderr}"
    );
    assert!(
        std::fs::read(dir.join("state.csv")).unwrap() == before,
        "the complete state.csv of the earlier run was overwritten"
    );
    let c = run::read_checkpoint(&dir.join(checkpoint::FILE)).unwrap();
    assert_eq!(
        c.snapshot.step, 1000,
        "the last complete checkpoint is kept"
    );
    assert_complete(&dir);
    // With the disk back, the run goes on from it.
    ok(gbpm().arg("resume").arg(&dir).args(["--steps", "2000"]));
    let straight = root.path().join("straight");
    ok(&mut fill(&config, &straight, 2000));
    let state = |d: &Path| std::fs::read(d.join("state.csv")).unwrap();
    assert!(state(&dir) == state(&straight), "the resumed state differs");
}

/// Every entry of `dir` by name, with its bytes.
fn contents(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut files: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
        .map(|n| (n.clone(), std::fs::read(dir.join(&n)).unwrap()))
        .collect();
    files.sort();
    files
}

/// Issue 35, 4: a `--replace` that is refused removes nothing: with an output-named file the
/// manifest does not list, with a manifest that is not JSON, and with one that lists a path
/// outside the directory. Once the directory is put right, `--replace` goes through.
#[test]
fn a_refused_replace_removes_nothing() {
    let root = tempfile::tempdir().unwrap();
    let config = config(root.path());
    let dir = root.path().join("out");
    ok(fill(&config, &dir, 100).args(["--checkpoint-every", "100"]));
    let outside = root.path().join("outside.txt");
    std::fs::write(&outside, "not gbpm's").unwrap();
    let manifest = std::fs::read_to_string(dir.join("manifest.json")).unwrap();
    let refused = |what: &str, says: &str| {
        let before = contents(&dir);
        let out = done(fill(&config, &dir, 100).arg("--replace"));
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{what}: {stderr}");
        assert!(stderr.contains(says), "{what}: {stderr}");
        assert!(
            contents(&dir) == before,
            "{what}: the refused --replace removed files"
        );
        assert_eq!(std::fs::read_to_string(&outside).unwrap(), "not gbpm's");
    };
    std::fs::write(dir.join("state-00000100.vtk"), "x").unwrap();
    refused("an unlisted file", "state-00000100.vtk");
    std::fs::remove_file(dir.join("state-00000100.vtk")).unwrap();
    std::fs::write(dir.join("manifest.json"), "{ garbage").unwrap();
    refused("a garbage manifest", "not a gbpm manifest");
    let tampered = manifest.replace("\"state.csv\"", "\"../outside.txt\"");
    assert_ne!(tampered, manifest);
    std::fs::write(dir.join("manifest.json"), tampered).unwrap();
    refused("a manifest naming ../outside.txt", "outside.txt");
    std::fs::write(dir.join("manifest.json"), &manifest).unwrap();
    ok(fill(&config, &dir, 100).arg("--replace"));
}

/// A run that completed, resumed with nothing left to do, says so and changes no file; a
/// resume without `--checkpoint-every` keeps the run's cadence (its checkpoint moves on).
#[test]
fn a_completed_run_is_left_alone_and_a_resume_keeps_the_cadence() {
    let root = tempfile::tempdir().unwrap();
    let config = config(root.path());
    let dir = root.path().join("out");
    ok(fill(&config, &dir, 300).args(["--checkpoint-every", "100"]));
    let before = contents(&dir);
    let out = done(gbpm().arg("resume").arg(&dir));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(stdout.contains("already complete"), "{stdout}");
    assert!(
        contents(&dir) == before,
        "the resume of a completed run changed files"
    );
    // Further, without --checkpoint-every: the run's cadence (100) goes on, and with it the
    // checkpoint at the end (at 450; with no cadence it would stay at 300).
    ok(gbpm().arg("resume").arg(&dir).args(["--steps", "450"]));
    let c = run::read_checkpoint(&dir.join(checkpoint::FILE)).unwrap();
    assert_eq!((c.snapshot.step, c.checkpoint_every), (450, 100));
}

/// A run killed before its first file leaves the manifest's temporary alone: the next run
/// takes the directory. An output directory that is a filesystem root or the home directory
/// is refused (unless empty and --replace).
#[test]
fn a_lone_temporary_is_cleaned_and_a_root_or_home_is_refused() {
    let root = tempfile::tempdir().unwrap();
    let config = config(root.path());
    let dir = root.path().join("out");
    std::fs::create_dir(&dir).unwrap();
    std::fs::write(dir.join(".manifest.json.partial"), "{\"gbpm_ver").unwrap();
    ok(&mut fill(&config, &dir, 10));
    assert!(!dir.join(".manifest.json.partial").exists());
    let home = root.path().join("home");
    std::fs::create_dir(&home).unwrap();
    std::fs::write(home.join("notes.txt"), "mine").unwrap();
    for (out, with) in [(Path::new("/"), home.as_path()), (&home, &home)] {
        let run = done(fill(&config, out, 10).env("HOME", with).arg("--replace"));
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert_eq!(run.status.code(), Some(2), "{}: {stderr}", out.display());
        assert!(
            stderr.contains("filesystem root") || stderr.contains("home directory"),
            "{stderr}"
        );
    }
    assert_eq!(
        contents(&home).len(),
        1,
        "files were written into the home directory"
    );
    assert!(!Path::new("/trace.csv").exists() && !Path::new("/manifest.json").exists());
    // Empty and --replace: accepted.
    std::fs::remove_file(home.join("notes.txt")).unwrap();
    ok(fill(&config, &home, 10).env("HOME", &home).arg("--replace"));
}
