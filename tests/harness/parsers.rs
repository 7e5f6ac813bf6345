//! The parsers of LIGGGHTS and YADE output read well-formed files exactly and reject malformed
//! ones (truncated file, missing column, wrong atom count, unfinished run) with an error that
//! names the file and says what is wrong, never a panic.

use gbpm::harness::codes::{liggghts, yade};
use std::path::Path;

const DUMP: &str = "ITEM: TIMESTEP
100
ITEM: NUMBER OF ATOMS
2
ITEM: BOX BOUNDS ff ff ff
-0.01 0.01
-0.01 0.01
-0.01 0.01
ITEM: ATOMS id radius x y z vx vy vz omegax omegay omegaz
2 1.0e-03 1.5e-03 0 0 -2.5e-01 0 0 0 0 3.0e+00
1 1.0e-03 -1.5e-03 0 0 2.5e-01 0 0 0 0 0
";

fn write(dir: &Path, name: &str, text: &str) -> std::path::PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

fn error_of<T: std::fmt::Debug>(r: gbpm::Result<T>) -> String {
    r.expect_err("a malformed file must be rejected")
        .to_string()
}

#[test]
fn liggghts_dump_reads_back_sorted_with_zero_based_ids() {
    let dir = tempfile::tempdir().unwrap();
    let frames = liggghts::read_dump(&write(dir.path(), "d", DUMP), 2).unwrap();
    assert_eq!(frames.len(), 1);
    assert_eq!(frames[0].step, 100);
    assert_eq!(frames[0].atoms[0].id, 0);
    assert_eq!(frames[0].atoms[0].position.x, -1.5e-3);
    assert_eq!(frames[0].atoms[1].omega.z, 3.0);
}

#[test]
fn liggghts_dump_errors_name_the_problem() {
    let dir = tempfile::tempdir().unwrap();
    let truncated = &DUMP[..DUMP.len() - 40];
    let e = error_of(liggghts::read_dump(&write(dir.path(), "t", truncated), 2));
    assert!(
        e.contains("t:") && (e.contains("truncated") || e.contains("not a number")),
        "{e}"
    );
    let cut = DUMP.lines().take(10).collect::<Vec<_>>().join("\n");
    let e = error_of(liggghts::read_dump(&write(dir.path(), "c", &cut), 2));
    assert!(e.contains("truncated or wrong count"), "{e}");
    let no_omega = DUMP.replace(" omegaz", "");
    let e = error_of(liggghts::read_dump(&write(dir.path(), "m", &no_omega), 2));
    assert!(e.contains("missing column `omegaz`"), "{e}");
    let e = error_of(liggghts::read_dump(&write(dir.path(), "n", DUMP), 3));
    assert!(e.contains("2 atoms, expected 3"), "{e}");
}

#[test]
fn liggghts_pairs_and_log() {
    let dir = tempfile::tempdir().unwrap();
    let local = "ITEM: TIMESTEP\n5\nITEM: NUMBER OF ENTRIES\n2\nITEM: BOX BOUNDS ff ff ff\n0 1\n0 1\n0 1\nITEM: ENTRIES c_pgl[1] c_pgl[2] \n3 1 \n1 2 \n";
    let frames = liggghts::read_pairs(&write(dir.path(), "p", local), 3).unwrap();
    assert_eq!(frames[0].pairs, vec![(0, 1), (0, 2)]);
    let e = error_of(liggghts::read_pairs(
        &write(
            dir.path(),
            "q",
            &local.replace("\n2\nITEM: BOX", "\n3\nITEM: BOX"),
        ),
        3,
    ));
    assert!(e.contains("3 rows announced"), "{e}");
    let log = "    Step    Atoms            ket            rke \n       0      2 1.0e-05 0.0e+00 \n     100      2 5.0e-06 1.0e-07 \nLoop time of 0.25 on 1 procs for 100 steps with 2 atoms\n";
    let (thermo, t) = liggghts::read_log(&write(dir.path(), "l", log)).unwrap();
    assert_eq!(
        (thermo.len(), thermo[1].step, thermo[1].rotational_energy, t),
        (2, 100, 1.0e-7, 0.25)
    );
    let e = error_of(liggghts::read_log(&write(
        dir.path(),
        "u",
        &log[..log.find("Loop").unwrap()],
    )));
    assert!(e.contains("did not finish"), "{e}");
    let e = error_of(liggghts::read_log(&write(
        dir.path(),
        "x",
        &format!("{log}ERROR: Lost atoms\n"),
    )));
    assert!(e.contains("Lost atoms"), "{e}");
}

#[test]
fn yade_export_errors_name_the_problem() {
    let path = gbpm::harness::compare::suite::find("two-sphere").unwrap();
    let case = gbpm::case::load(&path).unwrap().remove(0);
    let dir = tempfile::tempdir().unwrap();
    let frame =
        "frame 0 2\n0 -1e-3 0 0 0.5 0 0 0 0 0 1e-3\n1 1e-3 0 0 -0.5 0 0 0 0 0 1e-3\npairs 0 0\n";
    write(dir.path(), yade::THERMO, "0 1e-6 0.0\n");
    write(dir.path(), yade::TIMING, "0.5\n");
    write(dir.path(), yade::FRAMES, frame);
    let out = yade::read_outputs(&case, dir.path()).unwrap();
    assert_eq!(
        (
            out.frames.len(),
            out.frames[0].atoms[1].velocity.x,
            out.wall_time_s
        ),
        (1, -0.5, 0.5)
    );
    write(
        dir.path(),
        yade::FRAMES,
        &frame[..frame.find("pairs").unwrap()],
    );
    let e = error_of(yade::read_outputs(&case, dir.path()));
    assert!(e.contains("expected `pairs STEP COUNT`"), "{e}");
    write(
        dir.path(),
        yade::FRAMES,
        &frame.replace("frame 0 2", "frame 0 3"),
    );
    let e = error_of(yade::read_outputs(&case, dir.path()));
    assert!(e.contains("3 spheres, expected 2"), "{e}");
    write(
        dir.path(),
        yade::FRAMES,
        &frame.replace(" 1e-3\n1 ", "\n1 "),
    );
    let e = error_of(yade::read_outputs(&case, dir.path()));
    assert!(e.contains("expected 11 columns"), "{e}");
    write(dir.path(), yade::FRAMES, frame);
    write(dir.path(), yade::TIMING, "");
    let e = error_of(yade::read_outputs(&case, dir.path()));
    assert!(e.contains("did not finish"), "{e}");
}

/// The bench's clock: LIGGGHTS's `cpu` column and YADE's clock.txt reach each thermo row;
/// YADE's clock must have a row per thermo row, at the same steps.
#[test]
fn reference_clocks_reach_every_thermo_row() {
    let dir = tempfile::tempdir().unwrap();
    let log = "    Step    Atoms            ket            rke            CPU \n       0      2 1.0e-05 0.0e+00 0 \n     100      2 5.0e-06 1.0e-07 0.125 \nLoop time of 0.25 on 1 procs for 100 steps with 2 atoms\n";
    let (thermo, _) = liggghts::read_log(&write(dir.path(), "l", log)).unwrap();
    let clocks: Vec<_> = thermo.iter().map(|t| t.wall_clock_s).collect();
    assert_eq!(clocks, vec![Some(0.0), Some(0.125)]);
    let plain = log.replace("            CPU ", "").replace(" 0 \n", " \n");
    let plain = plain.replace(" 0.125 \n", " \n");
    let (thermo, _) = liggghts::read_log(&write(dir.path(), "m", &plain)).unwrap();
    assert_eq!(thermo[1].wall_clock_s, None);

    let path = gbpm::harness::compare::suite::find("two-sphere").unwrap();
    let mut case = gbpm::case::load(&path).unwrap().remove(0);
    case.clock = true;
    let script = dir.path().join("deck");
    std::fs::create_dir(&script).unwrap();
    gbpm::harness::compare::write_deck(gbpm::harness::compare::Code::Yade, &case, &script).unwrap();
    let text = std::fs::read_to_string(script.join(yade::SCRIPT)).unwrap();
    assert!(text.contains("clock.write('%d %r\\n' % (n, time.time() - start))"));
    assert!(text.contains("clock.close()"));
    let frame =
        "frame 0 2\n0 -1e-3 0 0 0.5 0 0 0 0 0 1e-3\n1 1e-3 0 0 -0.5 0 0 0 0 0 1e-3\npairs 0 0\n";
    write(dir.path(), yade::THERMO, "0 1e-6 0.0\n10 1e-6 0.0\n");
    write(dir.path(), yade::TIMING, "0.5\n");
    write(dir.path(), yade::FRAMES, frame);
    write(dir.path(), yade::CLOCK, "0 0.0\n10 0.25\n");
    let out = yade::read_outputs(&case, dir.path()).unwrap();
    let clocks: Vec<_> = out.thermo.iter().map(|t| t.wall_clock_s).collect();
    assert_eq!(clocks, vec![Some(0.0), Some(0.25)]);
    write(dir.path(), yade::CLOCK, "0 0.0\n");
    let e = error_of(yade::read_outputs(&case, dir.path()));
    assert!(e.contains("1 clock rows for 2 thermo rows"), "{e}");
    write(dir.path(), yade::CLOCK, "0 0.0\n20 0.25\n");
    let e = error_of(yade::read_outputs(&case, dir.path()));
    assert!(e.contains("step 20 where thermo has 10"), "{e}");
}

/// Each `ITEM: BOX BOUNDS` line is two finite numbers, lower first: swapped, equal, NaN,
/// infinite or missing bounds are errors at their line (the box's z line is line 8).
#[test]
fn liggghts_dump_box_bounds_are_finite_and_ordered() {
    let dir = tempfile::tempdir().unwrap();
    let triclinic = DUMP.replace("-0.01 0.01\nITEM: ATOMS", "-0.01 0.01 0.0\nITEM: ATOMS");
    liggghts::read_dump(&write(dir.path(), "tri", &triclinic), 2).unwrap();
    for (bounds, want) in [
        (
            "0.01 -0.01",
            "line 8: step 100: box bounds zlo = 1e-2 >= zhi = -1e-2: not ordered",
        ),
        (
            "0.01 0.01",
            "line 8: step 100: box bounds zlo = 1e-2 >= zhi = 1e-2: not ordered",
        ),
        ("nan 0.01", "line 8: box zlo `nan` is not a finite number"),
        ("-0.01 inf", "line 8: box zhi `inf` is not a finite number"),
        ("-0.01 x", "line 8: box zhi `x` is not a number"),
        (
            "-0.01",
            "line 8: step 100: expected the box's z bounds `lo hi`",
        ),
    ] {
        let text = DUMP.replace("-0.01 0.01\nITEM: ATOMS", &format!("{bounds}\nITEM: ATOMS"));
        let e = error_of(liggghts::read_dump(&write(dir.path(), "b", &text), 2));
        assert!(e.contains(want), "{bounds}: {e}");
    }
}
