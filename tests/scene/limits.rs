//! Limits checked before a run: the damped contact's time-step bound is real (a contact just
//! inside it settles, just outside it blows up), the sand fill's `gamma_n = 100` is refused
//! before step 1 (and does blow up when the check is bypassed), particle counts and memory
//! are refused before anything is allocated, and step counts are bounded.

use crate::common;

use common::*;
use gbpm::contact::{ContactLaw, NormalModel};
use gbpm::integrate::stability::Scheme;
use gbpm::particles::Particles;
use gbpm::scenario::Scenario;
use gbpm::walls::Wall;
use gbpm::{Error, Real, Vec3};
use std::f64::consts::PI;
use std::process::Command;

const RADIUS: Real = 1e-3;
const DENSITY: Real = 2500.0;
const KN: Real = 2000.0;
const G: Real = 9.81;

fn mass() -> Real {
    4.0 / 3.0 * PI * RADIUS.powi(3) * DENSITY
}

/// A sphere settling on the floor under gravity (Hooke, kn 2000 N/m, `gamma_n`, no clamp):
/// it starts touching the floor at v0 = d_eq w0 downwards (d_eq = m g / kn, the resting
/// overlap: the speed of its fall into it). Returns the largest |v_z| / v0 over `steps`
/// steps and over their last tenth (infinite if the run stopped).
fn settling_sphere(name: &str, gamma_n: Real, dt: Real, steps: u64) -> (Real, Real) {
    let m = mass();
    let overlap = m * G / KN;
    let v0 = overlap * (KN / m).sqrt();
    let mut p = Particles::new();
    p.push(
        RADIUS,
        DENSITY,
        Vec3::new(0.0, 0.0, RADIUS),
        Vec3::new(0.0, 0.0, -v0),
        Vec3::zeros(),
    );
    let law = ContactLaw {
        normal: NormalModel::Hooke(gbpm::contact::model::Hooke {
            kn: KN,
            kt: 500.0,
            gamma_n,
            gamma_t: 0.0,
        }),
        friction: 0.5,
        limit_force: false,
        tangential_damping: false,
        conventions: gbpm::contact::Conventions::Liggghts,
    };
    let floor = Wall::plane(2, 0.0, 1.0, 0);
    let mut sim = simulation(
        p,
        law,
        vec![floor],
        Vec3::new(0.0, 0.0, -G),
        integrator(name_ok(name), Default::default()),
        dt,
    );
    let (mut peak, mut tail): (Real, Real) = (0.0, 0.0);
    for k in 0..steps {
        if sim.step().is_err() {
            return (Real::INFINITY, Real::INFINITY);
        }
        let v = sim.particles.velocity[0].z.abs() / v0;
        if !v.is_finite() {
            return (Real::INFINITY, Real::INFINITY);
        }
        peak = peak.max(v);
        if k >= steps - steps / 10 {
            tail = tail.max(v);
        }
    }
    (peak, tail)
}

fn name_ok(name: &str) -> &str {
    assert!(gbpm::integrate::NAMES.contains(&name), "{name}");
    name
}

/// The bound of the settling sphere's contact (effective mass m: a wall) under `name`, s.
fn bound(name: &str, gamma_n: Real) -> Real {
    let m = mass();
    let (omega, zeta) = ((KN / m).sqrt(), gamma_n / (2.0 * (KN * m).sqrt()));
    let kind = gbpm::integrate::IntegratorKind::by_name(name).unwrap();
    let scheme = Scheme::from((kind, Default::default()));
    scheme.omega_dt_limit(zeta) / omega
}

const STEPS: u64 = 5000;

/// At rest at the end: over the last tenth of the run the speed stays below a hundredth of
/// the fall-in speed (stable runs end 1e-10 below it, or creep into the overlap at 1.4e-3
/// when overdamped; unstable ones keep bouncing at 0.1 to 100 of it).
fn settles(name: &str, gamma_n: Real, dt: Real) -> bool {
    settling_sphere(name, gamma_n, dt, STEPS).1 < 1e-2
}

/// Just inside the bound the contact settles, just outside it never comes to rest (the
/// instability pumps the contact until the sphere bounces off the floor), for Verlet (whose
/// bound is the closed form) and Gear 5, from the sand fill's light damping to the
/// `gamma_n = 100` of the issue; the threshold measured by bisection lies within 1 % of the
/// bound. Printed for docs/limits.md.
#[test]
fn the_damped_bound_is_where_a_settling_contact_stops_settling() {
    let m = mass();
    println!("scheme gamma_n zeta bound_s measured/bound closed_form/bound");
    for name in ["verlet", "gear5"] {
        for gamma_n in [0.044, 1.0, 100.0] {
            let b = bound(name, gamma_n);
            let (peak, tail) = settling_sphere(name, gamma_n, 0.98 * b, STEPS);
            assert!(
                peak.is_finite() && tail < 1e-2,
                "{name} gamma_n {gamma_n}: at 0.98 of the bound it does not settle ({peak}, {tail})"
            );
            assert!(
                !settles(name, gamma_n, 1.02 * b),
                "{name} gamma_n {gamma_n}: at 1.02 of the bound it settles"
            );
            let (mut lo, mut hi) = (0.98, 1.02);
            for _ in 0..12 {
                let mid = 0.5 * (lo + hi);
                if settles(name, gamma_n, mid * b) {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            let measured = 0.5 * (lo + hi);
            let zeta = gamma_n / (2.0 * (KN * m).sqrt());
            let closed = 2.0 * ((1.0 + zeta * zeta).sqrt() - zeta) / (KN / m).sqrt();
            println!(
                "{name} {gamma_n} {zeta:.4} {b:.4e} {measured:.4} {:.4}",
                closed / b
            );
            assert!(
                (measured - 1.0).abs() < 0.01,
                "{name} gamma_n {gamma_n}: measured threshold {measured} of the bound"
            );
        }
    }
}

fn gbpm() -> Command {
    Command::new(env!("CARGO_BIN_EXE_gbpm"))
}

fn field_error(e: Error) -> (String, String) {
    match e {
        Error::Field { field, reason } => (field, reason),
        e => panic!("not a field error: {e}"),
    }
}

/// The case-file error of loading `text` as `bad.toml`: (line, field, reason).
fn case_error(text: &str) -> (Option<usize>, String, String) {
    case_file_error(text, "bad.toml")
}

fn line_of(text: &str, needle: &str) -> usize {
    text[..text.find(needle).unwrap()].matches('\n').count() + 1
}

/// The symptom: the sand fill with gamma_n = 100 passed the (undamped) check and blew
/// up at step 1468. It is refused now, naming the field, the bound and both fixes; with the
/// check bypassed it still blows up, so the refusal is no false alarm.
#[test]
fn gamma_n_100_is_refused_before_step_one_and_would_blow_up() {
    let mut s = Scenario::default();
    s.contact.gamma_n = 100.0;
    let (field, reason) = field_error(s.validate().unwrap_err());
    assert_eq!(field, "contact.gamma_n", "{reason}");
    for part in [
        "unstable under gear5",
        "dt < ",
        "lower time.dt",
        "gamma_n below",
    ] {
        assert!(reason.contains(part), "{part}: {reason}");
    }
    // The suggested gamma_n is stable at the scenario's dt, and the default damping is too.
    let suggested: Real = reason
        .split("gamma_n below ")
        .nth(1)
        .and_then(|r| r.split(' ').next())
        .unwrap()
        .parse()
        .unwrap();
    s.contact.gamma_n = suggested;
    s.validate().unwrap();
    Scenario::default().validate().unwrap();

    // Bypassing the check: 30 grains, the constants, fall and blow up on the floor.
    let mut s = Scenario::default();
    s.particles.count = 30;
    s.contact.gamma_n = 100.0;
    let fill = gbpm::sandfill::build(&s);
    let mut sim = gbpm::simulation::Simulation::new(
        fill.particles,
        gbpm::forces::ForceField {
            laws: s.contact_law().into(),
            walls: fill.walls,
            gravity: Vec3::new(0.0, 0.0, -s.time.gravity),
        },
        integrator(&s.run.integrator, s.run.corrector),
        Box::new(gbpm::neighbour::BruteForce::new(2.0 * s.particles.radius)),
        fill.domain,
        s.time.dt,
    )
    .unwrap();
    let stopped = (0..3000).find_map(|_| sim.step().err());
    assert!(
        matches!(stopped, Some(Error::Run { .. })),
        "the unstable fill ran 3000 steps: {stopped:?}"
    );
}

/// A case file's pair with too much damping for its dt names `pair.K.gamma_n` and its line.
#[test]
fn a_case_files_unstable_damping_names_the_pair_and_line() {
    let text = std::fs::read_to_string("cases/sphere-wall.toml").unwrap();
    let bad = text.replace("gamma_n = 0.044", "gamma_n = 1000.0");
    assert_ne!(bad, text);
    let (line, field, reason) = case_error(&bad);
    assert_eq!(field, "pair.0.gamma_n", "{reason}");
    assert_eq!(line, Some(line_of(&bad, "gamma_n = 1000.0")), "{reason}");
    assert!(
        reason.contains("grain sphere on a grain wall") && reason.contains("unstable under verlet"),
        "{reason}"
    );
    // Hertz at 0.09 of the contact time with restitution 0.1: stable under Verlet, not
    // under Gear 5, whose refusal names the pair's restitution.
    let text = std::fs::read_to_string("cases/two-sphere-hertz.toml").unwrap();
    let tc = gbpm::case::load_str(&text, std::path::Path::new("x.toml"), &[]).unwrap()[0]
        .contact_time
        .0;
    let coarse = text
        .replace("dt = 1e-7", &format!("dt = {:e}", 0.09 * tc))
        .replace("restitution = 0.5", "restitution = 0.1");
    assert!(coarse.contains("restitution = 0.1") && coarse.contains("integrator = \"verlet\""));
    gbpm::case::load_str(&coarse, std::path::Path::new("x.toml"), &[]).unwrap();
    let gear = coarse.replace("integrator = \"verlet\"", "integrator = \"gear5\"");
    let (line, field, reason) = case_error(&gear);
    assert_eq!(field, "pair.0.restitution", "{reason}");
    assert_eq!(line, Some(line_of(&gear, "restitution = 0.1")), "{reason}");
    assert!(reason.contains("restitution above"), "{reason}");
}

/// Counts above u32::MAX are refused before anything is allocated (a lattice of 2^32 spheres
/// would otherwise be built first), in a scenario, a case file and on the command line.
#[test]
fn counts_above_u32_are_refused_before_allocating() {
    let mut s = Scenario::default();
    s.particles.count = u32::MAX as usize + 1;
    let (field, reason) = field_error(s.validate().unwrap_err());
    assert_eq!(field, "particles.count");
    assert!(reason.contains("at most 4294967295"), "{reason}");

    let text = gbpm::case::SANDFILL.replace("n = 4060", "n = 4294967296");
    assert_ne!(text, gbpm::case::SANDFILL);
    let started = std::time::Instant::now();
    let (line, field, reason) = case_error(&text);
    assert_eq!(field, "lattice.0.count", "{reason}");
    assert!(
        line.is_some() && reason.contains("at most 4294967295"),
        "{reason}"
    );
    assert!(
        started.elapsed().as_secs_f64() < 5.0,
        "the lattice was built"
    );

    let out = gbpm()
        .args([
            "sandfill",
            "--particles",
            "4294967296",
            "--steps",
            "1",
            "--out",
        ])
        .arg(tempfile::tempdir().unwrap().path())
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    // The flag that was wrong, with the scenario field it sets.
    assert!(
        stderr.contains("option `--particles (particles.count)`"),
        "{stderr}"
    );
}

/// A count whose estimated memory exceeds the memory available is refused with the estimate,
/// the memory available and the override; the override (and an unreadable meminfo) let it
/// pass. The only test here that sets the override, so none races with it.
#[test]
fn a_run_that_needs_more_memory_than_available_is_refused_with_the_override() {
    use gbpm::limits::{ALLOW_MEMORY_ENV, check_particles, estimated_bytes};
    let gib = 1u64 << 30;
    let reason = check_particles(1_000_000_000, Some(24 * gib)).unwrap_err();
    for part in [
        "estimated 1907",
        "24.00 GiB",
        "available",
        "GBPM_ALLOW_MEMORY=1",
    ] {
        assert!(reason.contains(part), "{part}: {reason}");
    }
    check_particles(1_000_000_000, None).unwrap();
    check_particles(4060, Some(estimated_bytes(4060))).unwrap();
    check_particles(4060, Some(estimated_bytes(4060) - 1)).unwrap_err();
    // The machine's own memory: a billion particles is more than this one has.
    if let Some(free) = gbpm::limits::available_bytes()
        && free < estimated_bytes(1_000_000_000)
    {
        let mut s = Scenario::default();
        s.particles.count = 1_000_000_000;
        let (field, reason) = field_error(s.validate().unwrap_err());
        assert_eq!(field, "particles.count");
        assert!(reason.contains(ALLOW_MEMORY_ENV), "{reason}");
    }
    // SAFETY: no other test of this binary reads or writes the environment concurrently
    // except through check_particles, which the override only relaxes.
    unsafe { std::env::set_var(ALLOW_MEMORY_ENV, "1") };
    let passed = check_particles(1_000_000_000, Some(24 * gib));
    unsafe { std::env::remove_var(ALLOW_MEMORY_ENV) };
    passed.unwrap();
    check_particles(u32::MAX as usize + 1, None).unwrap_err();
}

/// Step counts are bounded (1e11), naming the field: `duration = 1e308` no longer runs forever.
#[test]
fn step_counts_are_bounded() {
    let mut s = Scenario::default();
    s.time.duration = 1e308;
    let (field, reason) = field_error(s.validate().unwrap_err());
    assert_eq!(field, "time.duration");
    assert!(reason.contains("at most 1e11"), "{reason}");
    s.time.duration = 1e6; // 1e11 steps of 1e-5 s: the bound itself is accepted.
    s.validate().unwrap();
    s.time.duration = 1.00001e6;
    s.validate().unwrap_err();

    let text = std::fs::read_to_string("cases/sphere-wall.toml").unwrap();
    let bad = text.replace("steps = 4000", "steps = 100000000100");
    let (line, field, reason) = case_error(&bad);
    assert_eq!(field, "time.steps", "{reason}");
    assert_eq!(line, Some(line_of(&bad, "steps = 100000000100")));
    assert!(reason.contains("at most 1e11"), "{reason}");
    let bad = text.replace("steps = 4000", "duration = 1e308");
    let (_, field, reason) = case_error(&bad);
    assert_eq!(field, "time.duration", "{reason}");
    assert!(reason.contains("at most 1e11"), "{reason}");

    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("s.toml");
    std::fs::write(&path, sandfill_case(&[("time.duration", Some("1e308"))])).unwrap();
    let out = gbpm()
        .args(["sandfill", "--particles", "20", "--config"])
        .arg(&path)
        .arg("--out")
        .arg(dir.path().join("out"))
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("`time.duration`") && stderr.contains("at most 1e11"),
        "{stderr}"
    );
}

/// A run of 0 steps is refused alike in a case file (`steps = 0`, or a `duration` that
/// rounds to 0 steps), a scenario and on the command line (`--steps 0`, `--time 1e-300`).
#[test]
fn zero_steps_are_refused_by_one_rule() {
    const RULE: &str = "a run takes at least 1 step";
    let text = std::fs::read_to_string("cases/sphere-wall.toml").unwrap();
    for (to, expect) in [
        ("steps = 0", "time.steps"),
        ("duration = 1e-300", "time.duration"),
    ] {
        let (_, field, reason) = case_error(&text.replace("steps = 4000", to));
        assert_eq!(field, expect, "{reason}");
        assert!(reason.contains(RULE), "{to}: {reason}");
    }
    let mut s = Scenario::default();
    s.time.duration = 1e-300;
    let (field, reason) = field_error(s.validate().unwrap_err());
    assert_eq!(field, "time.duration");
    assert!(reason.contains(RULE), "{reason}");
    for (flag, value) in [("--steps", "0"), ("--time", "1e-300")] {
        let dir = tempfile::tempdir().unwrap();
        let out = gbpm()
            .args(["sandfill", "--particles", "20", flag, value, "--out"])
            .arg(dir.path().join("run"))
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{flag}: {stderr}");
        assert!(stderr.contains(flag) && stderr.contains(RULE), "{stderr}");
        assert!(
            !dir.path().join("run").exists(),
            "{flag}: a run was written"
        );
    }
}

/// Domain bounds beyond 1e6 m are refused, naming the field.
#[test]
fn domain_bounds_are_bounded() {
    let text = std::fs::read_to_string("cases/two-sphere.toml").unwrap();
    let huge = text.replace(
        "min = [-0.01, -0.01, -0.01]",
        "min = [-1e300, -0.01, -0.01]",
    );
    assert_ne!(huge, text);
    let (line, field, reason) = case_error(&huge);
    assert_eq!(field, "domain.min", "{reason}");
    assert_eq!(line, Some(line_of(&huge, "min = [-1e300")));
    assert!(reason.contains("1e6"), "{reason}");
    let wide = text.replace("max = [0.01, 0.01, 0.01]", "max = [0.01, 1e6, 0.01]");
    gbpm::case::load_str(&wide, std::path::Path::new("x.toml"), &[]).unwrap();
}

/// `[[insert]] count = 1e12` is refused as the particle count before anything runs (it ran
/// 38 s before failing), naming the insertion's count.
#[test]
fn an_insertion_count_past_the_particle_bound_is_refused_before_running() {
    let text = std::fs::read_to_string("cases/hopper-short.toml").unwrap();
    let bad = text.replace("count = 1500", "count = 1000000000000");
    assert_ne!(bad, text);
    let started = std::time::Instant::now();
    let e = gbpm::case::load_str(&bad, std::path::Path::new("cases/hopper-short.toml"), &[])
        .err()
        .unwrap();
    let Error::CaseFile {
        field,
        line,
        reason,
        ..
    } = &e
    else {
        panic!("{e}")
    };
    assert_eq!(field, "insert.0.count", "{e}");
    assert_eq!(*line, Some(line_of(&bad, "count = 1000000000000")), "{e}");
    assert!(reason.contains("at most 4294967295"), "{e}");
    assert!(started.elapsed().as_secs_f64() < 5.0);
}

/// A shortened hopper (`--set time.duration=0.01`) whose insertions cannot have put in the
/// mass its discharge rate is measured over is refused before it runs; a run whose
/// observable still fails after stepping writes its summary.json.
#[test]
fn a_discharge_rate_the_run_cannot_reach_is_refused_or_summarised() {
    // 0.01 s: one thermo row past the start; 0.04 s: five rows, but 800 of the 1500 spheres.
    for (duration, expect) in [("0.01", "five thermo rows"), ("0.04", "insert.0")] {
        let overrides = [("time.duration".to_string(), duration.to_string())];
        let e = gbpm::case::load::load_with(
            std::path::Path::new("cases/hopper-short.toml"),
            &overrides,
        )
        .err()
        .unwrap();
        let Error::CaseFile { field, reason, .. } = &e else {
            panic!("{e}")
        };
        assert_eq!(field, "observe.0.quantity", "{e}");
        assert!(
            reason.contains("discharge-rate") && reason.contains(expect),
            "{e}"
        );
    }
    let overrides = [("time.duration".to_string(), "0.05".to_string())];
    gbpm::case::load::load_with(std::path::Path::new("cases/hopper-short.toml"), &overrides)
        .unwrap();

    // Spheres at rest without gravity above an outlet (and one inserted, as Beverloo's
    // correlation wants): none leaves, so the rate cannot be measured.
    let dir = tempfile::tempdir().unwrap();
    let still = std::fs::read_to_string("cases/two-sphere.toml")
        .unwrap()
        .replace("name = \"two-sphere\"", "name = \"still\"")
        .replace(
            "max = [0.01, 0.01, 0.01]",
            "max = [0.01, 0.01, 0.01]\noutlets = [\"-z\"]",
        )
        .replace("[0.001001, 0.0, 0.0]", "[0.005, 0.0, 0.0]")
        .replace("velocity = [0.5, 0.0, 0.0]", "velocity = [0.0, 0.0, 0.0]")
        .replace("velocity = [-0.5, 0.0, 0.0]", "velocity = [0.0, 0.0, 0.0]")
        .replace("steps = 4000", "steps = 1000");
    let observe = still.find("[[observe]]").unwrap();
    let still = format!(
        "{}[[observe]]\nquantity = \"discharge-rate\"\ntolerance = {{ closed-form = \"report\" }}\n",
        &still[..observe]
    )
    .replace(
        "[domain]",
        "[parameters]\norifice_diameter = 0.005\n\n[[insert]]\nmaterial = \"grain\"\n\
         radius = 0.001\nmin = [-0.005, -0.005, 0.004]\nmax = [0.005, 0.005, 0.008]\n\
         rate = 100.0\ncount = 1\nevery = 100\nseed = 1\n\n[domain]",
    );
    let path = dir.path().join("still.toml");
    std::fs::write(&path, still).unwrap();
    let out = gbpm()
        .arg("run")
        .arg(&path)
        .arg("--out")
        .arg(dir.path().join("out"))
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("discharge-rate"), "{stderr}");
    let summary = dir.path().join("out/still/summary.json");
    let text = std::fs::read_to_string(&summary).unwrap_or_else(|e| panic!("{e}: {stderr}"));
    let s: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_ne!(s["status"], "completed", "{text}");
    assert!(
        s["status"].as_str().unwrap().contains("discharge-rate"),
        "{text}"
    );
}
