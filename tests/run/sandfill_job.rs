//! The main job end to end on a small N: `gbpm sandfill` writes trace.csv, walls.csv, state.csv,
//! summary.json and VTK files with the promised columns and precision; `--config` takes a
//! case file of one fill, and the removed `gbpm scenario` says what replaces it.

use crate::common;

use gbpm::io::summary::Summary;
use std::process::Command;

fn gbpm() -> Command {
    Command::new(env!("CARGO_BIN_EXE_gbpm"))
}

#[test]
fn sandfill_writes_every_output_file() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let status = gbpm()
        .args([
            "sandfill",
            "--particles",
            "120",
            "--steps",
            "3000",
            "--integrator",
            "gear6",
            "--search",
            "brute-force",
            "--trace-every",
            "500",
        ])
        .args(["--vtk-every", "1500", "--out"])
        .arg(&out)
        .status()
        .unwrap();
    assert!(status.success());

    let trace = std::fs::read_to_string(out.join("trace.csv")).unwrap();
    let header = trace.lines().next().unwrap();
    for column in [
        "step",
        "time_s",
        "wall_s",
        "steps_per_s",
        "kinetic_energy_j",
        "rotational_energy_j",
        "contacts",
        "candidates",
        "false_neighbours",
        "search_bytes",
        "rss_bytes",
    ] {
        assert!(
            header.split(',').any(|c| c == column),
            "trace.csv lacks {column}: {header}"
        );
    }
    let rows = gbpm::io::trace::read(&out.join("trace.csv")).unwrap();
    assert_eq!(
        rows.iter().map(|r| r.step).collect::<Vec<_>>(),
        vec![0, 500, 1000, 1500, 2000, 2500, 3000]
    );
    assert!(
        rows.last().unwrap().kinetic_energy_j > 0.0,
        "the column is falling"
    );
    assert!(
        rows.iter().all(|r| r.false_neighbours == 0),
        "brute force has no false neighbours"
    );

    // walls.csv: the load on each of the five walls at every trace step.
    let walls = gbpm::io::trace::read_walls(&out.join("walls.csv")).unwrap();
    let want: Vec<(u64, usize)> = (rows.iter())
        .flat_map(|r| (0..5).map(move |w| (r.step, w)))
        .collect();
    assert_eq!(
        walls.iter().map(|r| (r.step, r.wall)).collect::<Vec<_>>(),
        want
    );

    let state = std::fs::read_to_string(out.join("state.csv")).unwrap();
    let mut lines = state.lines();
    assert_eq!(lines.next().unwrap(), "id,x,y,z,vx,vy,vz,wx,wy,wz,radius");
    let first: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(first.len(), 11);
    // 17 significant digits: d.dddddddddddddddde±XX.
    let mantissa = first[1].split('e').next().unwrap().replace(['-', '.'], "");
    assert_eq!(mantissa.len(), 17, "{}", first[1]);
    assert_eq!(
        gbpm::io::state::read(&out.join("state.csv")).unwrap().len(),
        120
    );

    let summary = Summary::read(&out.join("summary.json")).unwrap();
    assert_eq!(summary.status, "completed");
    assert_eq!((summary.particles, summary.steps), (120, 3000));
    assert!(summary.integrator.starts_with("gear6"));
    assert_eq!(summary.search, "brute-force");
    assert!(summary.ns_per_particle_step.is_some_and(|ns| ns > 0.0) && summary.bed_height_m > 0.0);
    assert!(
        !summary.settled,
        "a falling column is flagged as not settled"
    );
    assert_eq!(summary.scenario.as_ref().unwrap().particles.count, 120);

    // The VTK XML snapshots (the default format; tests/live/snapshot_readers.rs opens
    // them in VTK): the spheres' header, and each series listed in its collection.
    for step in [0, 1500, 3000] {
        let vtp = std::fs::read(out.join(format!("particles-{step:08}.vtp"))).unwrap();
        let vtp = String::from_utf8_lossy(&vtp);
        for section in [
            "<VTKFile type=\"PolyData\"",
            "NumberOfPoints=\"120\" NumberOfVerts=\"120\"",
            "Name=\"radius\"",
            "Name=\"velocity\"",
            "Name=\"omega\"",
        ] {
            assert!(vtp.contains(section), "VTK lacks {section}");
        }
        for series in ["particles", "walls", "contacts"] {
            let pvd = std::fs::read_to_string(out.join(format!("{series}.pvd"))).unwrap();
            assert!(
                pvd.contains(&format!("file=\"{series}-{step:08}.vtp\"")),
                "{pvd}"
            );
        }
    }
}

/// The scenario files' command is gone: it fails as bad input and names the case file and
/// the option that replace it.
#[test]
fn the_removed_scenario_command_says_what_replaces_it() {
    let out = gbpm()
        .args(["scenario", "--print-default"])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("`gbpm scenario` is no longer part of gbpm")
            && stderr.contains("sandfill-4060.toml")
            && stderr.contains("gbpm sandfill --config"),
        "{stderr}"
    );
}

#[test]
fn config_file_and_command_line_combine() {
    let dir = tempfile::tempdir().unwrap();
    let config = dir.path().join("fill.toml");
    let text = common::sandfill_case(&[
        ("parameters.n", Some("50")),
        ("run.integrator", Some("\"verlet\"")),
    ]);
    std::fs::write(&config, text).unwrap();
    let out = dir.path().join("run");
    let status = gbpm()
        .args(["sandfill", "--steps", "200", "--config"])
        .arg(&config)
        .arg("--out")
        .arg(&out)
        .status()
        .unwrap();
    assert!(status.success());
    let summary = Summary::read(&out.join("summary.json")).unwrap();
    assert_eq!(summary.particles, 50);
    assert!(summary.integrator.starts_with("verlet"));
}

/// A case file that is not one fill in its lattice's box is refused with the reason.
#[test]
fn a_config_that_is_not_a_fill_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    for (edit, reason) in [
        (
            ("domain.max", "[\"= width\", \"= width\", 1.0]"),
            "open box of its lattice",
        ),
        (
            ("domain.min", "[-0.01, 0.0, 0.0]"),
            "open box of its lattice",
        ),
    ] {
        let config = dir.path().join("fill.toml");
        std::fs::write(&config, common::sandfill_case(&[(edit.0, Some(edit.1))])).unwrap();
        let out = gbpm()
            .args(["sandfill", "--steps", "1", "--config"])
            .arg(&config)
            .arg("--out")
            .arg(dir.path().join("run"))
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{edit:?}: {stderr}");
        assert!(
            stderr.contains("not a sand fill") && stderr.contains(reason),
            "{edit:?}: {stderr}"
        );
    }
}

/// `gbpm sandfill` and `gbpm run` of the same fill write the same state and report the same
/// statistics, in one summary type.
#[test]
fn sandfill_and_run_report_the_same_fill_alike() {
    let dir = tempfile::tempdir().unwrap();
    let (fill, case) = (dir.path().join("fill"), dir.path().join("case"));
    let ok = |c: &mut Command| assert!(c.status().unwrap().success());
    ok(gbpm()
        .args([
            "-q",
            "sandfill",
            "--particles",
            "120",
            "--time",
            "0.003",
            "--out",
        ])
        .arg(&fill));
    ok(gbpm()
        .args(["-q", "run", "sandfill-4060", "--set", "parameters.n=120"])
        .args(["--set", "time.duration=0.003", "--out"])
        .arg(&case));
    let point = case.join("sandfill-4060");
    let read = |d: &std::path::Path| std::fs::read(d.join("state.csv")).unwrap();
    assert_eq!(read(&fill), read(&point), "state.csv");
    let (a, b) = (
        Summary::read(&fill.join("summary.json")).unwrap(),
        Summary::read(&point.join("summary.json")).unwrap(),
    );
    assert_eq!(a.steps, 300);
    let same = |a: &Summary| {
        (
            a.steps,
            a.particles,
            a.dt_s,
            a.settled,
            a.bed_height_m,
            a.packing_fraction,
            a.mean_coordination,
            a.final_kinetic_energy_j,
            a.peak_kinetic_energy_j,
            a.shortest_contact_time_s,
            a.dt_bound_s,
        )
    };
    assert_eq!(same(&a), same(&b));
    assert!(a.bed_height_m > 0.0 && a.shortest_contact_time_s > 0.0);
    assert_eq!((a.case, b.case.as_deref()), (None, Some("sandfill-4060")));
}
