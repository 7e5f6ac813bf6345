//! Everything a user can get wrong gives a clear error that names the field (or particle and
//! step) and the bound, never a panic; a run that goes bad still writes its last good state.

use crate::common;

use common::*;
use gbpm::particles::Particles;
use gbpm::run::{self, RunOptions};
use gbpm::scenario::Scenario;
use gbpm::{Error, Vec3};
use std::process::Command;

fn gbpm() -> Command {
    Command::new(env!("CARGO_BIN_EXE_gbpm"))
}

/// Writes the shipped fill's case file with `edit` applied to its text and runs it for one
/// step through `gbpm sandfill --config`; returns stderr and asserts a clean failure (exit 2,
/// no panic).
fn run_edited(edit: impl Fn(String) -> String) -> String {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("s.toml");
    let text = edit(sandfill_case(&[]));
    std::fs::write(&path, text).unwrap();
    let out = gbpm()
        .args(["sandfill", "--steps", "1", "--particles", "20", "--config"])
        .arg(&path)
        .arg("--out")
        .arg(dir.path().join("out"))
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr).to_string();
    assert_eq!(out.status.code(), Some(2), "stderr: {stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    stderr
}

/// The fill's case file with the field `field` set to the TOML `value`.
fn replace(field: &str, value: &str) -> impl Fn(String) -> String {
    let (field, value) = (field.to_string(), value.to_string());
    move |_| sandfill_case(&[(&field, Some(&value))])
}

#[test]
fn missing_field_is_named() {
    let err = run_edited(|_| sandfill_case(&[("time.dt", None)]));
    assert!(err.contains("missing field `dt`"), "{err}");
}

#[test]
fn wrong_type_is_named() {
    let err = run_edited(replace("time.dt", "\"small\""));
    // The file's own line of the field, though the loader parses the text with the `[derive]`
    // expressions replaced (an edited value may take other lines).
    let text = sandfill_case(&[("time.dt", Some("\"small\""))]);
    let line = 1 + text.lines().position(|l| l.starts_with("dt = ")).unwrap();
    assert!(
        err.contains(&format!("s.toml:{line}: ")) && err.contains("invalid type: string \"small\""),
        "{err}"
    );
}

#[test]
fn unknown_field_is_named() {
    let err = run_edited(|t| t.replace("dt = ", "dtt = 1e-5\ndt = "));
    assert!(err.contains("unknown field `dtt`"), "{err}");
}

#[test]
fn non_positive_values_are_named_with_their_bound() {
    for (field, value) in [
        ("lattice.0.radius", "-0.001"),
        ("materials.grain.density", "0.0"),
        ("pair.0.kn", "0.0"),
        ("pair.0.gamma_n", "-1.0"),
        ("time.duration", "0.0"),
    ] {
        let err = run_edited(replace(field, value));
        assert!(
            err.contains(&format!("`{field}`")) && err.contains("must be"),
            "{field}: {err}"
        );
    }
}

#[test]
fn nan_is_rejected() {
    let err = run_edited(replace("pair.0.kt", "nan"));
    assert!(
        err.contains("`pair.0.kt`") && err.contains("finite"),
        "{err}"
    );
}

#[test]
fn negative_friction_is_rejected() {
    let err = run_edited(replace("pair.0.friction", "-0.1"));
    assert!(
        err.contains("`pair.0.friction`") && err.contains(">= 0"),
        "{err}"
    );
}

#[test]
fn overlapping_lattice_is_rejected() {
    let err = run_edited(replace("parameters.spacing", "0.0021"));
    assert!(err.contains("lattice") && err.contains("overlap"), "{err}");
}

#[test]
fn time_step_above_the_stability_limit_is_rejected() {
    let err = run_edited(replace("time.dt", "2e-5"));
    assert!(
        err.contains("`time.dt`") && err.contains("contact time"),
        "{err}"
    );
}

/// A bad choice on the command line names the flag (not the scenario field it sets) and
/// lists the choices, from the one list of each kind.
#[test]
fn unknown_integrator_and_search_name_the_flag_and_list_the_choices() {
    let dir = tempfile::tempdir().unwrap();
    for (flag, value, field, names) in [
        (
            "--integrator",
            "rk4",
            "run.integrator",
            &gbpm::integrate::NAMES[..],
        ),
        (
            "--search",
            "octree",
            "run.search",
            &gbpm::neighbour::NAMES[..],
        ),
        (
            "--corrector",
            "chapter",
            "run.corrector",
            &["velocity-dependent", "position-only"],
        ),
    ] {
        let out = gbpm()
            .args(["sandfill", "--steps", "1", flag, value, "--out"])
            .arg(dir.path())
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2));
        assert!(
            err.contains(&format!("invalid value '{value}' for '{flag}")) && !err.contains(field),
            "{err}"
        );
        assert!(
            err.contains(&format!("[possible values: {}]", names.join(", "))),
            "{err}"
        );
    }
}

#[test]
fn initial_overlap_and_particles_outside_the_domain_are_rejected() {
    let two = |a: Vec3, b: Vec3| {
        let mut p = Particles::new();
        p.push(1e-3, 2500.0, a, Vec3::zeros(), Vec3::zeros());
        p.push(1e-3, 2500.0, b, Vec3::zeros(), Vec3::zeros());
        p
    };
    let build = |p: Particles| {
        let forces = gbpm::forces::ForceField {
            laws: hooke_law(0.5).into(),
            walls: vec![],
            gravity: Vec3::zeros(),
        };
        let domain = gbpm::simulation::Domain::new(Vec3::repeat(-0.1), Vec3::repeat(0.1));
        let integ = integrator("verlet", Default::default());
        gbpm::simulation::Simulation::new(
            p,
            forces,
            integ,
            Box::new(gbpm::neighbour::BruteForce::new(2e-3)),
            domain,
            1e-5,
        )
    };
    let overlap = build(two(Vec3::zeros(), Vec3::new(1.5e-3, 0.0, 0.0)))
        .err()
        .unwrap();
    assert!(
        matches!(overlap, Error::InitialOverlap { i: 0, j: 1, .. }),
        "{overlap}"
    );
    let outside = build(two(Vec3::zeros(), Vec3::new(0.5, 0.0, 0.0)))
        .err()
        .unwrap();
    assert!(
        matches!(
            outside,
            Error::Run {
                step: 0,
                particle: 1,
                ..
            }
        ),
        "{outside}"
    );
    assert!(outside.to_string().contains("left the domain"), "{outside}");
}

#[test]
fn nan_during_a_run_stops_with_particle_and_step() {
    for name in ["gear5", "verlet"] {
        nan_during_a_run_stops(name);
    }
}

fn nan_during_a_run_stops(name: &str) {
    let mut p = Particles::new();
    for k in 0..4 {
        p.push(
            1e-3,
            2500.0,
            Vec3::new(3e-3 * k as f64, 0.0, 0.0),
            Vec3::new(0.1, 0.0, 0.0),
            Vec3::zeros(),
        );
    }
    let mut sim = simulation(
        p,
        hooke_law(0.5),
        vec![],
        Vec3::zeros(),
        integrator(name, Default::default()),
        1e-5,
    );
    for _ in 0..10 {
        sim.step().unwrap();
    }
    let time = sim.time;
    sim.particles.velocity[2].y = f64::NAN;
    let err = sim.step().err().unwrap();
    assert!(
        matches!(
            err,
            Error::Run {
                step: 11,
                particle: 2,
                ..
            }
        ),
        "{name}: {err}"
    );
    assert!(err.to_string().contains("non-finite"), "{err}");
    assert_eq!(sim.step, 10, "{name}: the failed step is not counted");
    assert_eq!(sim.time, time, "{name}");
}

#[test]
fn a_particle_leaving_the_domain_stops_the_run_and_the_last_good_state_is_written() {
    // Gravity pointing up (a legal, finite value) lifts the column out of the domain.
    let dir = tempfile::tempdir().unwrap();
    let opts = RunOptions {
        steps: Some(40_000),
        ..RunOptions::new(rising_column(), dir.path())
    };
    let err = run::sandfill(&opts).err().unwrap();
    let Error::Run {
        step,
        particle,
        reason,
    } = &err
    else {
        panic!("{err}")
    };
    assert!(reason.contains("left the domain"), "{err}");
    let state = gbpm::io::state::read(&dir.path().join("state.csv")).unwrap();
    assert_eq!(state.len(), 30);
    let summary = gbpm::io::summary::Summary::read(&dir.path().join("summary.json")).unwrap();
    assert!(
        summary.status.starts_with("stopped: step"),
        "{}",
        summary.status
    );
    assert_eq!(
        summary.steps,
        step - 1,
        "the state written is the last good one"
    );
    let top = 2.0 * (opts.scenario.column_top() + opts.scenario.fill.spacing);
    assert!(
        state[*particle].position.z <= top,
        "last good state is inside the domain"
    );
}

/// A column that gravity pointing up lifts out of the domain.
fn rising_column() -> Scenario {
    let mut s = Scenario::default();
    s.particles.count = 30;
    s.time.gravity = -9.81;
    s
}

/// Steps the rising column through `run::step_and_write` into `dir` (to 40000 steps, far past
/// its failure) with `output`'s cadence, `save` for its checkpoints and `rebuild` for its replay.
fn step_rising_column(
    dir: &std::path::Path,
    output: run::Output,
    save: Option<&mut run::WriteCheckpoint>,
    rebuild: &mut run::Rebuild,
) -> run::Ran {
    let (mut sim, _) = run::build_simulation(&rising_column()).unwrap();
    let mut out = gbpm::io::out_dir::OutDir::claim(dir, false).unwrap();
    let output = run::Output {
        steps: 40_000,
        trace_every: 1000,
        ..output
    };
    run::step_and_write(
        &mut sim,
        &mut out,
        &output,
        None,
        &mut |_| {},
        save,
        rebuild,
    )
    .unwrap()
}

/// The state a failed run writes is replayed (nothing of it is kept while stepping): from
/// the start, or from the last periodic checkpoint, it has the bits of a run that stopped
/// at the step before the failure.
#[test]
fn the_last_good_state_is_replayed_to_the_bit() {
    let failed = |checkpoint_every: u64| {
        let dir = tempfile::tempdir().unwrap();
        let opts = RunOptions {
            steps: Some(40_000),
            checkpoint_every,
            ..RunOptions::new(rising_column(), dir.path())
        };
        let Err(Error::Run { step, .. }) = run::sandfill(&opts) else {
            panic!("the column rises out of the domain")
        };
        let state = std::fs::read(dir.path().join("state.csv")).unwrap();
        (step, state)
    };
    let (step, from_start) = failed(0);
    let dir = tempfile::tempdir().unwrap();
    let opts = RunOptions {
        steps: Some(step - 1),
        ..RunOptions::new(rising_column(), dir.path())
    };
    run::sandfill(&opts).unwrap();
    let stopped = std::fs::read(dir.path().join("state.csv")).unwrap();
    assert!(from_start == stopped, "replayed from the start");
    let (again, from_checkpoint) = failed(step / 3);
    assert_eq!(again, step);
    assert!(from_checkpoint == stopped, "replayed from a checkpoint");
}

/// The replay starts from the last checkpoint the run wrote, else from the start; one that
/// cannot be done (here, its set-up cannot be rebuilt) is reported with the failed step, and
/// no state is written.
#[test]
fn a_failed_replay_is_reported_with_the_step() {
    use gbpm::io::checkpoint;
    for checkpoint_every in [0, 500] {
        let dir = tempfile::tempdir().unwrap();
        let scenario = rising_column();
        let output = run::Output {
            checkpoint_every,
            ..Default::default()
        };
        let mut save = |sim: &gbpm::simulation::Simulation, out: &mut _, peak| {
            checkpoint::save(out, checkpoint::SANDFILL, &scenario, 40_000, 0, sim, peak)
        };
        let mut asked = None;
        let ran = step_rising_column(dir.path(), output, Some(&mut save), &mut |at| {
            asked = Some(at.map(|p| p.to_path_buf()));
            Err(Error::field("rebuild", "gone"))
        });
        let expected = (checkpoint_every > 0).then(|| dir.path().join(checkpoint::FILE));
        assert_eq!(asked, Some(expected), "every {checkpoint_every}");
        let err = ran.outcome.unwrap_err();
        let Error::Replay { first, replay } = &err else {
            panic!("{err}")
        };
        assert!(matches!(**first, Error::Run { .. }), "{first}");
        assert!(replay.to_string().contains("gone"), "{replay}");
        assert!(err.to_string().contains("no state.csv"), "{err}");
        assert!(
            !dir.path().join("state.csv").exists(),
            "a state was written"
        );
        assert_eq!(err.exit_code(), 1);
    }
}

/// `gbpm bench` options: each bad one is named, exit 2, before any run starts.
#[test]
fn bench_options_are_checked_before_running() {
    for (args, expect) in [
        (
            &["--sizes", "0"][..],
            "option `--sizes`: 0: scenario field `particles.count`",
        ),
        (
            &["--search", "octree"],
            "invalid value 'octree' for '--search",
        ),
        (&["--steps", "0"], "option `--steps`: must be at least 1"),
        (&["--threads", "0"], "invalid value '0' for '--threads <N>'"),
        (
            &["--against", "ls-dyna"],
            "invalid value 'ls-dyna' for '--against",
        ),
        (
            &["--integrator", "rk4"],
            "invalid value 'rk4' for '--integrator",
        ),
        (
            &["--thread-counts", "1,0"],
            "invalid value '0' for '--thread-counts",
        ),
        (
            &["--threads", "2", "--thread-counts", "1,2"],
            "option `--thread-counts`: give either --threads or --thread-counts, not both",
        ),
        (
            &["--thread-counts", "1,2", "--cases", "drum"],
            "option `--thread-counts`: the case timings (--cases) run one thread count",
        ),
    ] {
        let dir = tempfile::tempdir().unwrap();
        let out = gbpm()
            .arg("bench")
            .args(args)
            .arg("--out")
            .arg(dir.path())
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains(expect), "{args:?}: {stderr}");
        assert!(!dir.path().join("runs").exists(), "{args:?} started a run");
    }
}

#[test]
fn a_step_count_past_the_bound_is_refused_before_running() {
    let dir = tempfile::tempdir().unwrap();
    let out = gbpm()
        .args([
            "sandfill",
            "--particles",
            "20",
            "--steps",
            "1000000000000",
            "--out",
        ])
        .arg(dir.path().join("run"))
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("option `--steps`") && stderr.contains("at most 1e11"),
        "{stderr}"
    );
    assert!(!dir.path().join("run").exists(), "nothing is written");
}

/// A bad option of `gbpm compare` is reported as that option, before any code runs: the
/// integrator as `--integrator` (not as the case's field), a time-step factor of 0 as
/// `--dt-scale`.
#[test]
fn compare_options_are_named_and_checked_before_running() {
    for (args, expect) in [
        (
            &["--integrator", "rk4"][..],
            "invalid value 'rk4' for '--integrator",
        ),
        (
            &["--dt-scale", "0"],
            "invalid value '0' for '--dt-scale <K>'",
        ),
        (
            &["--search", "octree"],
            "invalid value 'octree' for '--search",
        ),
        (
            &["--code", "ls-dyna"],
            "invalid value 'ls-dyna' for '--code",
        ),
    ] {
        let dir = tempfile::tempdir().unwrap();
        let out = gbpm()
            .args(["compare", "two-sphere"])
            .args(args)
            .arg("--out")
            .arg(dir.path())
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains(expect), "{args:?}: {stderr}");
        assert!(!stderr.contains("run.integrator"), "{args:?}: {stderr}");
        assert!(
            std::fs::read_dir(dir.path()).unwrap().next().is_none(),
            "{args:?} wrote outputs"
        );
    }
}

/// A signal during the replay stops it: the error says so, and no state is written.
#[test]
fn a_signal_stops_the_replay() {
    use std::sync::Arc;
    use std::sync::atomic::{AtomicUsize, Ordering};
    let dir = tempfile::tempdir().unwrap();
    let stop = Arc::new(AtomicUsize::new(0));
    let output = run::Output {
        stop: Some(stop.clone()),
        ..Default::default()
    };
    let ran = step_rising_column(dir.path(), output, None, &mut |_| {
        // Ctrl-C while the replay runs.
        stop.store(2, Ordering::SeqCst);
        Ok(run::build_simulation(&rising_column()).unwrap().0)
    });
    let err = ran.outcome.unwrap_err();
    let Error::Replay { replay, .. } = &err else {
        panic!("{err}")
    };
    assert!(
        matches!(**replay, Error::Interrupted { signal: 2, .. }),
        "{replay}"
    );
    assert!(
        !dir.path().join("state.csv").exists(),
        "a state was written"
    );
}

fn two_sphere() -> String {
    std::fs::read_to_string("cases/two-sphere.toml").unwrap()
}

/// Bad input is exit code 2, not 74 (an I/O failure): a case file or scenario that is not
/// UTF-8 (named with its line), and a case name with a NUL or too long for a folder name.
#[test]
fn a_non_utf8_file_and_a_nul_or_overlong_name_are_bad_input() {
    let dir = tempfile::tempdir().unwrap();
    let mut bytes = two_sphere().into_bytes();
    let at = bytes.windows(4).position(|w| w == b"[mod").unwrap();
    bytes.splice(at..at, b"# caf\xe9\n".iter().copied());
    let line = bytes[..at].iter().filter(|&&b| b == b'\n').count() + 1;
    let path = dir.path().join("latin1.toml");
    std::fs::write(&path, &bytes).unwrap();
    let out = gbpm()
        .args(["case", "--check"])
        .arg(&path)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains(&format!("latin1.toml:{line}:")) && stderr.contains("UTF-8"),
        "{stderr}"
    );
    let scenario = dir.path().join("s.toml");
    let mut text = sandfill_case(&[]).into_bytes();
    text.extend_from_slice(b"# \xff\n");
    std::fs::write(&scenario, text).unwrap();
    let out = gbpm()
        .args(["sandfill", "--particles", "20", "--steps", "1", "--config"])
        .arg(&scenario)
        .arg("--out")
        .arg(dir.path().join("s"))
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("UTF-8"), "{stderr}");

    for name in ["a\\u0000b".to_string(), "a".repeat(10_000)] {
        let text = two_sphere().replace("name = \"two-sphere\"", &format!("name = \"{name}\""));
        let path = dir.path().join("named.toml");
        std::fs::write(&path, text).unwrap();
        let out = gbpm()
            .arg("run")
            .arg(&path)
            .arg("--out")
            .arg(dir.path().join("named"))
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(
            out.status.code(),
            Some(2),
            "{}",
            &stderr[..stderr.len().min(300)]
        );
    }
    // An output folder whose name is too long, without a case name in between.
    let out = gbpm()
        .args(["sandfill", "--particles", "20", "--steps", "1", "--out"])
        .arg(dir.path().join("b".repeat(10_000)))
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(
        out.status.code(),
        Some(2),
        "{}",
        &stderr[..stderr.len().min(300)]
    );
}

/// Very large and very small numbers are shown in scientific notation in messages, not with
/// 300 digits.
#[test]
fn large_numbers_in_messages_are_short() {
    let text = two_sphere();
    for (from, to, shown) in [
        ("steps = 4000", "duration = 1e308", "1e308"),
        ("radius = 0.001", "radius = -1e300", "-1e300"),
        ("dt = 1e-7", "dt = -1e-300", "-1e-300"),
    ] {
        let (_, _, reason) = case_file_error(&text.replacen(from, to, 1), "x.toml");
        assert!(reason.contains(shown), "{to}: {reason}");
        assert!(reason.len() < 200, "{to}: {reason}");
    }
    let mut s = Scenario::default();
    s.time.duration = 1e308;
    let e = s.validate().unwrap_err().to_string();
    assert!(e.contains("1e308") && e.len() < 200, "{e}");
}

/// Scientific notation works in an expression, and a malformed expression is reported with
/// the expression and what is wrong, not exmex's internal tokens (function pointers).
#[test]
fn expressions_take_scientific_notation_and_say_what_is_wrong() {
    let text = two_sphere();
    for (expr, dt) in [("1e-7", 1e-7), ("2.5E-8 * 4", 1e-7), ("1e+1 * 1e-8", 1e-7)] {
        let edited = text.replace("dt = 1e-7", &format!("dt = \"= {expr}\""));
        let cases = gbpm::case::load_str(&edited, std::path::Path::new("x.toml"), &[])
            .unwrap_or_else(|e| panic!("{expr}: {e}"));
        assert!((cases[0].dt - dt).abs() <= 1e-22, "{expr}: {}", cases[0].dt);
    }
    for expr in [
        "- * 3", "2 3", "(1 + 2", "3 sin(2)", "()", "1e-7 *", "3 $ 2",
    ] {
        let edited = text.replace("dt = 1e-7", &format!("dt = \"= {expr}\""));
        let (line, field, reason) = case_file_error(&edited, "x.toml");
        assert_eq!(field, "time.dt", "{reason}");
        assert!(line.is_some(), "{reason}");
        assert!(reason.contains(&format!("`{expr}`")), "{expr}: {reason}");
        for internal in ["0x", "Operator", "BinOp", "left:", "wlog", "node."] {
            assert!(!reason.contains(internal), "{expr}: {reason}");
        }
    }
}

/// A fill of 0 spheres (`--set parameters.n=0`, which the box's expressions divide by) says
/// that the lattice count must be at least 1, not that a derived name is unknown.
#[test]
fn a_lattice_count_of_zero_is_named() {
    let overrides = [("parameters.n".to_string(), "0".to_string())];
    let e =
        gbpm::case::load::load_with(std::path::Path::new("cases/sandfill-706.toml"), &overrides)
            .err()
            .unwrap();
    let Error::CaseFile { field, reason, .. } = &e else {
        panic!("{e}")
    };
    assert_eq!(field, "lattice.0.count", "{e}");
    assert!(reason.contains("at least 1"), "{e}");
}

/// A sphere that reaches past a face of the domain is refused naming its position, but along
/// a periodic axis (where it reaches through to the other side); a mesh wall that lies wholly
/// outside the domain is refused naming its file.
#[test]
fn a_sphere_past_a_face_and_a_mesh_outside_the_domain_are_refused() {
    let text = two_sphere();
    let straddling = text.replace("[-0.001001, 0.0, 0.0]", "[-0.001001, 0.0, -0.0095]");
    assert_ne!(straddling, text);
    let (line, field, reason) = case_file_error(&straddling, "x.toml");
    assert_eq!(field, "sphere.0.position", "{reason}");
    assert!(
        line.is_some() && reason.contains("domain.min") && reason.contains('z'),
        "{reason}"
    );
    let periodic = straddling.replace(
        "max = [0.01, 0.01, 0.01]",
        "max = [0.01, 0.01, 0.01]\nperiodic = [\"z\"]",
    );
    gbpm::case::load_str(&periodic, std::path::Path::new("x.toml"), &[]).unwrap();

    let mesh = std::fs::read_to_string("cases/sphere-mesh-face.toml").unwrap();
    let above = mesh.replace("min = [-0.01, -0.01, -0.01]", "min = [-0.01, -0.01, 1e-7]");
    assert_ne!(above, mesh);
    let (_, field, reason) = case_file_error(&above, "cases/sphere-mesh-face.toml");
    assert_eq!(field, "wall.0.file", "{reason}");
    assert!(reason.contains("outside the domain"), "{reason}");
}

/// A case named `..` wrote its outputs into the parent of `--out` (rc 0): now refused as the
/// `name` field, at its line, before anything is written; a shipped case's errors name
/// `cases/NAME.toml`, not the folder gbpm was built in.
#[test]
fn a_case_named_dot_dot_writes_nothing_outside_its_out() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("dotdot.toml");
    let text = gbpm::case::EXAMPLE.replacen("\"example-two-materials\"", "\"..\"", 1);
    std::fs::write(&file, text).unwrap();
    let out = dir.path().join("parent").join("out");
    let o = gbpm()
        .args(["run", "--quiet"])
        .arg(&file)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("dotdot.toml") && stderr.contains("name"),
        "{stderr}"
    );
    assert!(!dir.path().join("parent").exists(), "nothing is written");

    let o = gbpm()
        .args([
            "run",
            "two-sphere",
            "--quiet",
            "--set",
            "time.dt=-1",
            "--out",
        ])
        .arg(dir.path().join("x"))
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("cases/two-sphere.toml"), "{stderr}");
    let built_in = gbpm::harness::compare::suite::shipped();
    assert!(!stderr.contains(built_in.to_str().unwrap()), "{stderr}");
}

/// A shipped case's data file (its mesh) is named from `cases/` in an error, as the case file
/// is, not by the folder gbpm was built in.
#[test]
fn a_shipped_cases_data_file_is_named_from_cases() {
    let dir = tempfile::tempdir().unwrap();
    let o = gbpm()
        .args(["run", "sphere-mesh-face", "--quiet"])
        .args(["--set", "wall.0.file=\"meshes/missing.stl\"", "--out"])
        .arg(dir.path().join("out"))
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("cases/meshes/missing.stl"), "{stderr}");
    let built_in = gbpm::harness::compare::suite::shipped();
    assert!(!stderr.contains(built_in.to_str().unwrap()), "{stderr}");
    assert!(!dir.path().join("out").exists(), "nothing ran");
}
