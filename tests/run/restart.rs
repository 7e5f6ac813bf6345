//! Checkpoint and restart: a fill stopped at a checkpoint and resumed ends with the same bits
//! as the fill that ran through, for every integrator, every search structure and one or two
//! threads; a checkpoint that is not this run's (another version, altered, truncated, another
//! scenario) is refused with the reason.
//!
//! The fill is 706 spheres under 20 g for 3000 steps, stopped at step 2000: by then the
//! column has hit the floor and piles up (hundreds of contacts with tangential springs, wall
//! springs, Gear derivatives far from their start-up values), so every part of the carried
//! state matters. Tolerance: none (files compared byte for byte, the checkpoint included).

use gbpm::Error;
use gbpm::io::checkpoint;
use gbpm::run::{self, RunOptions};
use gbpm::scenario::Scenario;
use std::path::Path;

const STEPS: u64 = 3000;
const STOP: u64 = 2000;

fn scenario(integrator: &str, search: &str) -> Scenario {
    let mut s = Scenario::default();
    s.particles.count = 706;
    s.time.gravity *= 20.0;
    s.run.integrator = integrator.into();
    s.run.search = search.into();
    s.output.trace_every = 500;
    s
}

fn options(s: Scenario, out: &Path, steps: u64, threads: usize) -> RunOptions {
    RunOptions {
        steps: Some(steps),
        checkpoint_every: STEPS,
        threads: Some(threads),
        ..RunOptions::new(s, out)
    }
}

fn read(path: &Path) -> Vec<u8> {
    std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

#[test]
fn a_resumed_fill_ends_bitwise_as_one_that_ran_through() {
    let root = tempfile::tempdir().unwrap();
    for integrator in gbpm::integrate::NAMES {
        let through = root.path().join(format!("{integrator}-through"));
        let s = scenario(integrator, "verlet-list-cells");
        let summary = run::sandfill(&options(s, &through, STEPS, 1)).unwrap();
        assert!(
            summary.mean_coordination > 1.0,
            "{integrator}: coordination {}: the fill did not pile up",
            summary.mean_coordination
        );
        for search in gbpm::neighbour::NAMES {
            for threads in [1, 2] {
                let what = format!("{integrator}/{search}/{threads} threads");
                let dir = root.path().join(format!("{integrator}-{search}-{threads}"));
                // Stopped at STOP (a checkpoint at the end of the shorter run), then resumed in
                // its own directory, as `gbpm resume DIR --steps 3000` does.
                let opts = options(scenario(integrator, search), &dir, STOP, threads);
                run::sandfill(&opts).unwrap();
                let c = run::read_checkpoint(&dir.join(checkpoint::FILE)).unwrap();
                assert_eq!(c.snapshot.step, STOP, "{what}");
                assert!(
                    c.snapshot.pair_springs.len() > 100 && !c.snapshot.wall_springs.is_empty(),
                    "{what}: {} pair and {} wall springs at the stop",
                    c.snapshot.pair_springs.len(),
                    c.snapshot.wall_springs.len()
                );
                let resumed = options(c.origin.clone(), &dir, STEPS, threads);
                let summary = run::restart(&resumed, &dir.join(checkpoint::FILE)).unwrap();
                assert_eq!(summary.resumed_from_step, Some(STOP), "{what}");
                assert!(
                    read(&dir.join("state.csv")) == read(&through.join("state.csv")),
                    "{what}: state.csv differs from the run that went through"
                );
                // Everything the next step would read, in its exact decimal form (Debug of a
                // double round-trips its bits): the checkpoints of the two at step 3000.
                let state = |dir: &Path| {
                    let c = run::read_checkpoint(&dir.join(checkpoint::FILE)).unwrap();
                    format!("{:?} {:?}", c.peak_kinetic_energy_j, c.snapshot)
                };
                assert!(
                    state(&dir) == state(&through),
                    "{what}: the state at step {STEPS} differs from the run that went through"
                );
                std::fs::remove_dir_all(&dir).unwrap();
            }
        }
    }
}

/// A restart that takes no step (to the checkpoint's own step) reports the checkpoint's
/// contacts, not those of the lattice its set-up starts from.
#[test]
fn a_restart_to_its_own_step_reports_the_checkpoints_contacts() {
    let dir = tempfile::tempdir().unwrap();
    let s = scenario("gear5", "verlet-list-cells");
    let stopped = run::sandfill(&options(s, dir.path(), STOP, 1)).unwrap();
    assert!(
        stopped.mean_coordination > 1.0,
        "{}",
        stopped.mean_coordination
    );
    let c = run::read_checkpoint(&dir.path().join(checkpoint::FILE)).unwrap();
    // Into a new directory: in its own, a completed run is left alone.
    let new = dir.path().join("again");
    let again = options(c.origin.clone(), &new, STOP, 1);
    let summary = run::restart(&again, &dir.path().join(checkpoint::FILE)).unwrap();
    assert_eq!(summary.steps, STOP);
    assert_eq!(summary.mean_coordination, stopped.mean_coordination);
}

/// Restarts `checkpoint` with `opts` and returns the error's text (asserting exit code 2).
fn refused(opts: &RunOptions, checkpoint: &Path) -> String {
    let e = run::restart(opts, checkpoint).expect_err("a bad checkpoint was accepted");
    assert_eq!(e.exit_code(), 2, "{e}");
    e.to_string()
}

#[test]
fn a_checkpoint_that_is_not_this_runs_is_refused_with_the_reason() {
    let root = tempfile::tempdir().unwrap();
    let dir = root.path().join("run");
    let mut s = scenario("gear5", "verlet-list-cells");
    s.particles.count = 100;
    run::sandfill(&options(s.clone(), &dir, 50, 1)).unwrap();
    let good = read(&dir.join(checkpoint::FILE));
    let bad = root.path().join("bad.gbpm");
    let resume = options(s.clone(), &root.path().join("resumed"), 100, 1);
    let with = |bytes: &[u8]| {
        std::fs::write(&bad, bytes).unwrap();
        refused(&resume, &bad)
    };

    // Another gbpm version: the version string in the header differs.
    let version = env!("CARGO_PKG_VERSION");
    let at = good
        .windows(version.len())
        .position(|w| w == version.as_bytes())
        .unwrap();
    let mut other = good.clone();
    other[at] = if other[at] == b'9' { b'8' } else { b'9' };
    let e = with(&other);
    assert!(
        e.contains("written by gbpm") && e.contains("resume it with"),
        "{e}"
    );
    // A corrupt version field (its length says 700 bytes): the message shows a bounded,
    // escaped piece of it, not the payload's binary.
    let mut long = good.clone();
    let at = b"gbpm checkpoint\n".len() + 4;
    long[at..at + 4].copy_from_slice(&700u32.to_le_bytes());
    let e = with(&long);
    assert!(e.contains("written by gbpm") && e.len() < 400, "{e}");
    assert!(e.chars().all(|c| c.is_ascii_graphic() || c == ' '), "{e}");
    // Altered: one byte of the payload flipped.
    let mut altered = good.clone();
    let middle = altered.len() / 2;
    altered[middle] ^= 0x10;
    assert!(with(&altered).contains("checksum"));
    // Truncated, at several places.
    for cut in [0, 10, 40, good.len() / 2, good.len() - 1] {
        let e = with(&good[..cut]);
        assert!(
            e.contains("truncated") || e.contains("not a gbpm checkpoint"),
            "{cut}: {e}"
        );
    }
    // Not a checkpoint at all.
    assert!(with(b"id,x,y,z\n").contains("not a gbpm checkpoint"));

    // The command line's scenario differs in a field that changes the result: named.
    let checkpoint = dir.join(checkpoint::FILE);
    for (edit, field) in [
        (
            (|s: &mut Scenario| s.contact.restitution = 0.3) as fn(&mut Scenario),
            "contact.restitution",
        ),
        (|s| s.particles.count = 101, "particles.count"),
        (|s| s.run.integrator = "verlet".into(), "run.integrator"),
        (|s| s.time.dt *= 0.5, "time.dt"),
    ] {
        let mut other = s.clone();
        edit(&mut other);
        let e = refused(&options(other, &root.path().join("x"), 100, 1), &checkpoint);
        assert!(e.contains(&format!("`{field}`")), "{field}: {e}");
    }
    // What gives the same bits may change: the search, the output cadence, the duration.
    let mut free = s.clone();
    free.run.search = "linked-cells".into();
    free.output.trace_every = 7;
    free.time.duration = 1.0;
    let summary = run::restart(&options(free, &root.path().join("y"), 100, 1), &checkpoint);
    assert_eq!(summary.unwrap().steps, 100);
    // Going back is refused.
    let e = refused(&options(s, &root.path().join("z"), 10, 1), &checkpoint);
    assert!(e.contains("--steps"), "{e}");
    assert!(matches!(
        run::restart(&resume, &root.path().join("missing.gbpm")),
        Err(Error::Io { .. })
    ));
}

/// The rows and final states of every point of a case file run by `gbpm run` into `out`.
fn run_case(
    cases: &[gbpm::case::Case],
    out: &Path,
    alone: &gbpm::harness::compare::suite::Alone,
) -> gbpm::Result<(String, Vec<Vec<u8>>)> {
    let mut rows = Vec::new();
    for case in cases {
        rows.extend(gbpm::harness::compare::suite::run_alone(
            case,
            &out.join(case.folder_name()),
            alone,
        )?);
    }
    // The final state, and the frames the closed forms read (in the end checkpoint).
    let states = cases
        .iter()
        .map(|c| {
            let dir = out.join(c.folder_name());
            let mut state = read(&dir.join("state.csv"));
            let file = dir.join(gbpm::io::checkpoint::FILE);
            let end: gbpm::io::checkpoint::Checkpoint<gbpm::harness::compare::suite::CaseOrigin> =
                gbpm::io::checkpoint::read(&file, gbpm::io::checkpoint::CASE).unwrap();
            let f = &end.origin.frames;
            state.extend(format!("{:?} {:?} {:?}", f.frames, f.pairs, f.thermo).bytes());
            state
        })
        .collect();
    Ok((format!("{rows:?}"), states))
}

#[test]
fn a_case_stopped_and_resumed_gives_the_same_rows_and_states() {
    use gbpm::harness::compare::suite::Alone;
    use std::sync::Arc;
    use std::sync::atomic::AtomicUsize;
    let root = tempfile::tempdir().unwrap();
    let path = gbpm::harness::compare::suite::find("chung-ooi/test4").unwrap();
    let cases = gbpm::case::load(&path).unwrap();
    assert!(cases.len() > 1, "a sweep");
    // A checkpoint at the end of every point, whose frames are compared too.
    let alone = |a: Alone| Alone {
        identity: "test4".into(),
        checkpoint_every: Some(1_000_000),
        ..a
    };
    let straight = root.path().join("straight");
    let (rows, states) = run_case(&cases, &straight, &alone(Alone::default())).unwrap();
    assert!(rows.contains("closed form"), "{rows}");

    // SIGTERM already raised: the first point stops after its first step, with a checkpoint
    // that carries the frames its closed forms read.
    let stopped = root.path().join("stopped");
    let stop = Some(Arc::new(AtomicUsize::new(15)));
    let e = run_case(
        &cases,
        &stopped,
        &alone(Alone {
            stop,
            ..Default::default()
        }),
    );
    assert!(
        matches!(e, Err(gbpm::Error::Interrupted { step: 1, .. })),
        "{e:?}"
    );
    let resume = alone(Alone {
        resume: true,
        ..Default::default()
    });
    assert!(read(&stopped.join(cases[0].folder_name()).join("summary.json")).len() > 10);
    let resumed = run_case(&cases, &stopped, &resume).unwrap();
    assert!(
        resumed == (rows.clone(), states.clone()),
        "the resumed case differs"
    );
    // A completed run resumed: every point is kept, its rows read back from its summary.
    let again = run_case(&cases, &straight, &resume).unwrap();
    assert_eq!(again.0, rows, "the rows read back differ");
    assert!(again.1 == states);
    // A checkpoint of another case file (or other --set) is refused.
    let stop = Some(Arc::new(AtomicUsize::new(15)));
    let other = root.path().join("other");
    let _ = run_case(
        &cases,
        &other,
        &alone(Alone {
            stop,
            ..Default::default()
        }),
    );
    let changed = Alone {
        identity: "edited".into(),
        resume: true,
        checkpoint_every: Some(1_000_000),
        ..Default::default()
    };
    let e = run_case(&cases, &other, &changed).unwrap_err().to_string();
    assert!(e.contains("another case file"), "{e}");
}

/// The snapshot series of a resumed run are those of the run that went through, file for
/// file and byte for byte (the `.pvd` collections included: no step listed twice), in
/// either VTK format and with the LIGGGHTS dumps; also when the stopped run had written
/// files past its last checkpoint (a kill between two checkpoints): those are removed and
/// written again. 100 spheres of the fill, 300 steps, a snapshot every 50, stopped at 150.
#[test]
fn a_resumed_run_continues_its_snapshot_series_without_duplicates() {
    use gbpm::case::output::VtkFormat;
    let root = tempfile::tempdir().unwrap();
    let files = |dir: &Path| -> Vec<(String, Vec<u8>)> {
        let mut names: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
            .filter(|n| gbpm::io::snapshots::is_snapshot(n))
            .collect();
        names.sort();
        names
            .into_iter()
            .map(|n| (n.clone(), read(&dir.join(&n))))
            .collect()
    };
    for format in [VtkFormat::Xml, VtkFormat::Legacy] {
        let mut s = scenario("verlet", "verlet-list-cells");
        s.particles.count = 100;
        s.output.vtk_every = 50;
        s.output.vtk_format = format;
        s.output.liggghts_every = 100;
        let through = root.path().join(format!("{format:?}-through"));
        run::sandfill(&options(s.clone(), &through, 300, 1)).unwrap();
        let want = files(&through);
        let count = match format {
            VtkFormat::Xml => 7 * 3 + 3 + 4 * 2,
            VtkFormat::Legacy => 7 + 4 * 2,
        };
        assert_eq!(
            want.len(),
            count,
            "{format:?}: {:?}",
            want.iter().map(|f| &f.0).collect::<Vec<_>>()
        );

        // Stopped at 150 (its checkpoint kept), then run on to 300 as if never stopped, and
        // the checkpoint of 150 put back: the directory of a run killed after step 300's
        // files, resumed from its last checkpoint.
        let dir = root.path().join(format!("{format:?}-resumed"));
        run::sandfill(&options(s.clone(), &dir, 150, 1)).unwrap();
        let at_150 = read(&dir.join(checkpoint::FILE));
        let cp = dir.join(checkpoint::FILE);
        run::restart(&options(s.clone(), &dir, 300, 1), &cp).unwrap();
        std::fs::write(&cp, &at_150).unwrap();
        run::restart(&options(s.clone(), &dir, 300, 1), &cp).unwrap();
        let got = files(&dir);
        assert_eq!(
            got.iter().map(|f| &f.0).collect::<Vec<_>>(),
            want.iter().map(|f| &f.0).collect::<Vec<_>>(),
            "{format:?}"
        );
        for ((name, a), (_, b)) in got.iter().zip(&want) {
            assert!(
                a == b,
                "{format:?}: {name} differs from the run that went through"
            );
        }
    }
}

/// Every file of `dir` by name, with its bytes.
fn contents(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut files: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
        .map(|n| (n.clone(), read(&dir.join(&n))))
        .collect();
    files.sort();
    files
}

/// Issue 35, 1: a checkpoint copied into another run's directory (a run of 120 spheres,
/// given the checkpoint of one of 100) is refused there, naming both run ids, and nothing
/// in that directory changes; the same checkpoint restarts into a new directory, and the
/// run it belongs to resumes in its own.
#[test]
fn a_checkpoint_copied_from_another_run_is_refused_in_its_directory() {
    let root = tempfile::tempdir().unwrap();
    let (a, b) = (root.path().join("A"), root.path().join("B"));
    let mut small = scenario("verlet", "verlet-list-cells");
    small.particles.count = 100;
    let mut large = small.clone();
    large.particles.count = 120;
    run::sandfill(&options(small, &a, 40, 1)).unwrap();
    run::sandfill(&options(large, &b, 60, 1)).unwrap();
    std::fs::copy(a.join(checkpoint::FILE), b.join(checkpoint::FILE)).unwrap();
    let before = contents(&b);
    // As `gbpm resume B` does: the scenario is the checkpoint's own.
    let copied = b.join(checkpoint::FILE);
    let c = run::read_checkpoint(&copied).unwrap();
    let e = refused(&options(c.origin.clone(), &b, 80, 1), &copied);
    assert!(
        e.contains("not this directory's run") && e.contains("--restart"),
        "{e}"
    );
    assert!(contents(&b) == before, "the refused resume changed B");
    // Into a new directory: a run of its own, which resumes there.
    let new = root.path().join("C");
    run::restart(&options(c.origin.clone(), &new, 60, 1), &copied).unwrap();
    let own = new.join(checkpoint::FILE);
    run::restart(&options(c.origin.clone(), &new, 80, 1), &own).unwrap();
    let own = a.join(checkpoint::FILE);
    run::restart(&options(c.origin, &a, 80, 1), &own).unwrap();
    assert!(read(&a.join("state.csv")) == read(&new.join("state.csv")));
}

/// Issue 35, 1, for `gbpm run CASE --resume`: a point's checkpoint copied from another run of
/// the same case into this run's point directory is refused.
#[test]
fn a_case_points_checkpoint_from_another_run_is_refused() {
    use gbpm::harness::compare::suite::{Alone, run_alone};
    use std::sync::Arc;
    use std::sync::atomic::AtomicUsize;
    let root = tempfile::tempdir().unwrap();
    let path = gbpm::harness::compare::suite::find("two-sphere").unwrap();
    let case = &gbpm::case::load(&path).unwrap()[0];
    let stopped = |dir: &Path| {
        let alone = Alone {
            identity: "two-sphere".into(),
            stop: Some(Arc::new(AtomicUsize::new(15))),
            quiet: true,
            ..Default::default()
        };
        let e = run_alone(case, dir, &alone).unwrap_err();
        assert!(matches!(e, Error::Interrupted { .. }), "{e}");
    };
    let (x, y) = (root.path().join("X"), root.path().join("Y"));
    stopped(&x);
    stopped(&y);
    std::fs::copy(x.join(checkpoint::FILE), y.join(checkpoint::FILE)).unwrap();
    let before = contents(&y);
    let resume = Alone {
        identity: "two-sphere".into(),
        resume: true,
        quiet: true,
        ..Default::default()
    };
    let e = run_alone(case, &y, &resume).unwrap_err();
    assert_eq!(e.exit_code(), 2, "{e}");
    assert!(e.to_string().contains("not this directory's run"), "{e}");
    assert!(contents(&y) == before, "the refused resume changed Y");
    run_alone(case, &x, &resume).unwrap();
}

/// A writer onto a disk that fills after `room` bytes, as a file on a full disk fails.
struct Full {
    room: usize,
}

impl std::io::Write for Full {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        if self.room == 0 {
            return Err(std::io::Error::from_raw_os_error(libc::ENOSPC));
        }
        let n = buf.len().min(self.room);
        self.room -= n;
        Ok(n)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

/// Issue 35, 7: a disk that fills while the payload is written is reported as the OS's
/// error, not as postcard's "serialize buffer is full"; at every place it can fill.
#[test]
fn a_full_disk_is_reported_as_the_os_error() {
    let mut s = Scenario::default();
    s.particles.count = 20;
    let (sim, _) = run::build_simulation(&s).unwrap();
    let c = checkpoint::Checkpoint {
        kind: checkpoint::SANDFILL.into(),
        run_id: "run".into(),
        origin: s,
        steps: 10,
        checkpoint_every: 5,
        integrator: sim.integrator.describe(),
        search: sim.search.name().into(),
        peak_kinetic_energy_j: 0.0,
        snapshot: sim.snapshot(),
    };
    let mut whole = Vec::new();
    checkpoint::write_to(&mut whole, &c).unwrap();
    for room in (0..whole.len()).step_by(97) {
        let e = checkpoint::write_to(&mut Full { room }, &c).unwrap_err();
        assert_eq!(e.raw_os_error(), Some(libc::ENOSPC), "room {room}: {e}");
        assert!(!e.to_string().contains("serialize"), "room {room}: {e}");
    }
}

/// A checkpoint of another format is refused naming its format, the gbpm that wrote it and
/// what to do.
#[test]
fn a_checkpoint_of_format_5_says_who_wrote_it_and_what_to_do() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let mut s = scenario("gear5", "verlet-list-cells");
    s.particles.count = 20;
    let opts = RunOptions {
        steps: Some(10),
        checkpoint_every: 10,
        ..RunOptions::new(s, &out)
    };
    run::sandfill(&opts).unwrap();
    let path = out.join(checkpoint::FILE);
    run::read_checkpoint(&path).unwrap();
    let mut bytes = std::fs::read(&path).unwrap();
    // The format number follows the 16-byte magic line.
    bytes[16..20].copy_from_slice(&5u32.to_le_bytes());
    std::fs::write(&path, &bytes).unwrap();
    let e = run::read_checkpoint(&path).unwrap_err().to_string();
    let by = format!(
        "checkpoint format 5, written by gbpm {}",
        env!("CARGO_PKG_VERSION")
    );
    assert!(
        e.contains(&by) && e.contains("resume it with the gbpm that wrote it"),
        "{e}"
    );
}

/// `gbpm resume DIR` continues a case point as `gbpm run CASE --out ROOT --resume` does:
/// from its checkpoint (here the one at its end, its summary made to say it did not complete),
/// to the same state and rows.
#[test]
fn gbpm_resume_continues_a_case_point() {
    let root = tempfile::tempdir().unwrap();
    let out = root.path().join("r");
    let gbpm = || std::process::Command::new(env!("CARGO_BIN_EXE_gbpm"));
    let ok = |c: &mut std::process::Command| {
        let o = c.output().unwrap();
        let stderr = String::from_utf8_lossy(&o.stderr).to_string();
        assert!(o.status.success(), "{stderr}");
        String::from_utf8_lossy(&o.stdout).to_string()
    };
    let first = ok(gbpm()
        .args([
            "-q",
            "run",
            "two-sphere",
            "--checkpoint-every",
            "1000000",
            "--out",
        ])
        .arg(&out));
    let point = out.join("two-sphere");
    let state = std::fs::read(point.join("state.csv")).unwrap();
    let summary = point.join("summary.json");
    let text = std::fs::read_to_string(&summary).unwrap();
    std::fs::write(&summary, text.replace("\"completed\"", "\"interrupted\"")).unwrap();
    let again = ok(gbpm().args(["-q", "resume"]).arg(&point));
    assert_eq!(again, first, "the resumed point's rows");
    assert!(std::fs::read(point.join("state.csv")).unwrap() == state);
    let s = gbpm::io::summary::Summary::read(&summary).unwrap();
    assert_eq!(s.status, "completed");
    assert!(s.resumed_from_step.is_some(), "resumed from its checkpoint");
}
