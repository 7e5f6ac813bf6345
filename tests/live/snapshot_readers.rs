//! The snapshot files open in the field's own readers, with the values gbpm wrote:
//! - the VTK XML series in VTK's reader (`vtkXMLPolyDataReader`, Debian's python3-vtk9), and
//!   each `.pvd` collection in Python's XML parser, every file it lists opened by VTK (what
//!   ParaView's PVD reader does; VTK's Python has no PVD reader of its own);
//! - the LIGGGHTS `dump custom` in LIGGGHTS 3.8 (`read_dump`, written back by `write_dump`),
//!   and LIGGGHTS's own `compute pair/gran/local` dump of the state it read, line for line
//!   against gbpm's `dump local`;
//! - both dumps in gbpm's own readers (`io::liggghts`), to the bits.
//!
//! The scene: the two-sphere case's head-on collision (Hooke, 1 m/s) above a floor plane,
//! inside a cylinder about y, over a square mesh turning at 20 rad/s about z; snapshots every
//! 400 steps of 4000, the spheres in contact from step 10 to 1650. Tolerances: positions, radii,
//! velocities and ids are compared exactly (binary doubles, `%.16e` text, JSON shortest
//! round trip: each carries the bits); the normal force against the closed form of the
//! written state, kn delta - gamma_n v_n, within 1e-12 relative (the same terms, summed in
//! another order); LIGGGHTS's force within 1e-12 relative (it computes the same law from
//! the same doubles: measured equal to the last digit); the turned mesh's corners within
//! 1e-15 m (one rotation of a 5 mm vector).
//!
//! A trial whose reader is missing is reported as ignored with the reason, unless
//! GBPM_REQUIRE_REFERENCE_CODES=1 (as in CI): then it fails.

use gbpm::harness::compare::suite;
use libtest_mimic::{Completion, Trial};
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

const KN: f64 = 2000.0;
const GAMMA_N: f64 = 0.044;
const DT: f64 = 1e-7;
const EVERY: u64 = 400;
const STEPS: u64 = 4000;
/// A step at which the spheres touch.
const TOUCHING: u64 = 800;
const OMEGA_Z: f64 = 20.0;

fn case_text() -> String {
    let two = std::fs::read_to_string(root().join("cases/two-sphere.toml")).unwrap();
    let walls = "[[wall]]\nshape = \"plane\"\naxis = \"z\"\nposition = -0.007\ninward = 1.0\n\
                 material = \"grain\"\n\n\
                 [[wall]]\nshape = \"cylinder\"\naxis = \"y\"\ncentre = [0.0, 0.0, 0.0]\n\
                 radius = 0.008\nside = \"inside\"\nmaterial = \"grain\"\n\n\
                 [[wall]]\nshape = \"mesh\"\nfile = \"meshes/square.stl\"\nmaterial = \"grain\"\n\
                 angular_velocity = [0.0, 0.0, 20.0]\npivot = [0.0, 0.0, 0.0]\n\n[domain]";
    let text = two
        .replace("0.001001, 0.0, 0.0]", "0.001001, 0.0, 0.004]")
        .replace("[domain]", walls)
        .replace(
            "dump_every = 100",
            &format!("dump_every = 100\nvtk_every = {EVERY}\nliggghts_every = {EVERY}"),
        );
    assert_eq!(text.matches("0.004]").count(), 2, "{text}");
    text
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The run, once for all trials: its directory.
fn run() -> &'static Path {
    static RUN: OnceLock<tempfile::TempDir> = OnceLock::new();
    RUN.get_or_init(|| {
        let dir = tempfile::tempdir().unwrap();
        // Named as a shipped case, so that its mesh file is found beside it.
        let path = root().join("cases/outputs-test.toml");
        let case = gbpm::case::load::load_str(&case_text(), &path, &[])
            .unwrap()
            .remove(0);
        assert_eq!((case.dt, case.steps), (DT, STEPS));
        suite::run_alone(&case, dir.path(), &suite::Alone::default()).unwrap();
        dir
    })
    .path()
}

fn file(series: &str, step: u64, ext: &str) -> PathBuf {
    run().join(format!("{series}-{step:08}.{ext}"))
}

/// What VTK reads from every `.vtp` of the run, and the `.pvd` collections, as JSON.
const READ_VTK: &str = r#"
import json, sys, os
import xml.etree.ElementTree as ET
import vtk
from vtk.util.numpy_support import vtk_to_numpy

def arrays(data):
    return {data.GetArray(k).GetName(): vtk_to_numpy(data.GetArray(k)).tolist()
            for k in range(data.GetNumberOfArrays())}

def read(path):
    r = vtk.vtkXMLPolyDataReader()
    r.SetFileName(path)
    r.Update()
    if r.GetErrorCode() != 0:
        raise SystemExit(f"{path}: VTK error {r.GetErrorCode()}")
    d = r.GetOutput()
    cells = []
    ids = vtk.vtkIdList()
    for c in range(d.GetNumberOfCells()):
        d.GetCellPoints(c, ids)
        cells.append([ids.GetId(k) for k in range(ids.GetNumberOfIds())])
    points = d.GetPoints()
    return {
        "points": vtk_to_numpy(points.GetData()).tolist() if points else [],
        "cells": cells,
        "verts": d.GetNumberOfVerts(), "lines": d.GetNumberOfLines(), "polys": d.GetNumberOfPolys(),
        "point_data": arrays(d.GetPointData()),
        "cell_data": arrays(d.GetCellData()),
        "field": arrays(d.GetFieldData()),
    }

out = {"files": {}, "pvd": {}}
run = sys.argv[1]
for name in sorted(os.listdir(run)):
    if name.endswith(".vtp"):
        out["files"][name] = read(os.path.join(run, name))
    if name.endswith(".pvd"):
        tree = ET.parse(os.path.join(run, name))
        out["pvd"][name] = [[float(d.get("timestep")), d.get("file")] for d in tree.iter("DataSet")]
print(json.dumps(out))
"#;

/// A Python 3 that imports VTK: `GBPM_PYTHON`, Debian's `/usr/bin/python3`, or `python3`.
fn python_with_vtk() -> Option<String> {
    let candidates = std::env::var("GBPM_PYTHON")
        .into_iter()
        .chain(["/usr/bin/python3".to_string(), "python3".to_string()]);
    candidates.into_iter().find(|p| {
        Command::new(p)
            .args(["-c", "import vtk"])
            .output()
            .is_ok_and(|o| o.status.success())
    })
}

/// `liggghts` when it is on PATH.
fn liggghts() -> Option<String> {
    let paths = std::env::var_os("PATH")?;
    std::env::split_paths(&paths)
        .any(|d| d.join("liggghts").is_file())
        .then(|| "liggghts".to_string())
}

fn numbers(v: &Value) -> Vec<f64> {
    match v {
        Value::Array(a) => a.iter().flat_map(numbers).collect(),
        v => vec![v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))],
    }
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * a.abs().max(b.abs())
}

/// The VTK XML series, read by VTK: points, cells and arrays as gbpm wrote them.
fn vtk_reads_the_xml_series(python: &str) {
    let dir = run();
    let script = dir.join("read_vtk.py.txt");
    std::fs::write(&script, READ_VTK).unwrap();
    let out = Command::new(python).arg(&script).arg(dir).output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let read: Value = serde_json::from_slice(&out.stdout).unwrap();
    let files = &read["files"];
    let atoms =
        gbpm::harness::codes::liggghts::read_dump(&file("dump", TOUCHING, "liggghts"), 2).unwrap();
    let atoms = &atoms[0].atoms;

    // The spheres: two vertices, with the dump's bits.
    let p = &files[format!("particles-{TOUCHING:08}.vtp")];
    assert_eq!(p["cells"], serde_json::json!([[0], [1]]));
    assert_eq!(p["verts"], 2);
    let x: Vec<Vec<f64>> = serde_json::from_value(p["points"].clone()).unwrap();
    let v: Vec<Vec<f64>> = serde_json::from_value(p["point_data"]["velocity"].clone()).unwrap();
    for (k, a) in atoms.iter().enumerate() {
        assert_eq!(
            x[k],
            [a.position.x, a.position.y, a.position.z],
            "sphere {k}"
        );
        assert_eq!(
            v[k],
            [a.velocity.x, a.velocity.y, a.velocity.z],
            "sphere {k}"
        );
    }
    assert_eq!(numbers(&p["point_data"]["radius"]), [1e-3, 1e-3]);
    assert_eq!(numbers(&p["point_data"]["id"]), [0.0, 1.0]);
    for name in ["omega", "force", "material"] {
        assert!(p["point_data"].get(name).is_some(), "no {name}: {p}");
    }
    assert_eq!(
        numbers(&p["field"]["TimeValue"]),
        [TOUCHING as f64 * DT],
        "{p}"
    );

    // The contact: one line between the centres, its normal force the closed form of the
    // written state.
    let c = &files[format!("contacts-{TOUCHING:08}.vtp")];
    assert_eq!(
        (c["lines"].as_u64(), &c["cells"]),
        (Some(1), &serde_json::json!([[0, 1]]))
    );
    assert_eq!(c["points"], p["points"]);
    assert_eq!(numbers(&c["cell_data"]["id"]), [0.0, 1.0]);
    let d: Vec<f64> = (0..3).map(|k| x[0][k] - x[1][k]).collect();
    let r = d.iter().map(|d| d * d).sum::<f64>().sqrt();
    let vn: f64 = (0..3).map(|k| (v[0][k] - v[1][k]) * d[k] / r).sum();
    let delta = 2e-3 - r;
    let fn_ = numbers(&c["cell_data"]["normal_force"])[0];
    assert!(
        close(fn_, KN * delta - GAMMA_N * vn, 1e-12),
        "normal force {fn_}, closed form {}",
        KN * delta - GAMMA_N * vn
    );
    assert!(close(numbers(&c["cell_data"]["overlap"])[0], delta, 1e-9));
    let f = numbers(&c["cell_data"]["force"]);
    assert!(
        close(f[0], -fn_, 1e-15) && f[1] == 0.0 && f[2] == 0.0,
        "{f:?}"
    );
    // Apart at step 0: no contact.
    let c0 = &files["contacts-00000000.vtp"];
    assert_eq!(
        (c0["lines"].as_u64(), c0["points"].as_array().map(Vec::len)),
        (Some(0), Some(0))
    );

    // The walls: the floor cut by the box, the cylinder's sides, the mesh's two triangles,
    // turned by 20 rad/s x t about z.
    let w = &files[format!("walls-{TOUCHING:08}.vtp")];
    let sides = gbpm::io::vtp::CYLINDER_SIDES;
    let wall = numbers(&w["cell_data"]["wall"]);
    let expected: Vec<f64> = std::iter::once(0.0)
        .chain(std::iter::repeat_n(1.0, sides))
        .chain([2.0, 2.0])
        .collect();
    assert_eq!(wall, expected);
    assert_eq!(w["polys"].as_u64(), Some(sides as u64 + 3));
    let points: Vec<Vec<f64>> = serde_json::from_value(w["points"].clone()).unwrap();
    let cells: Vec<Vec<usize>> = serde_json::from_value(w["cells"].clone()).unwrap();
    let floor: Vec<&Vec<f64>> = cells[0].iter().map(|&k| &points[k]).collect();
    assert_eq!(floor.len(), 4);
    assert!(
        floor
            .iter()
            .all(|x| x[2] == -0.007 && x[0].abs() == 0.01 && x[1].abs() == 0.01)
    );
    for &k in &cells[1] {
        let x = &points[k];
        assert!(
            close(x[0].hypot(x[2]), 0.008, 1e-15) && x[1].abs() == 0.01,
            "{x:?}"
        );
    }
    let angle = OMEGA_Z * TOUCHING as f64 * DT;
    let (s, co) = angle.sin_cos();
    let turned = |x: f64, y: f64| [co * x - s * y, s * x + co * y, 0.0];
    let mesh: Vec<&Vec<f64>> = cells[sides + 1..]
        .iter()
        .flatten()
        .map(|&k| &points[k])
        .collect();
    assert_eq!(mesh.len(), 6);
    // The STL's first triangle: (-5, -5), (5, -5), (5, 5) mm at z = 0, in single precision.
    let mm5 = 0.005f32 as f64;
    for (got, (x, y)) in mesh.iter().zip([(-mm5, -mm5), (mm5, -mm5), (mm5, mm5)]) {
        let want = turned(x, y);
        assert!(
            (0..3).all(|k| (got[k] - want[k]).abs() <= 1e-15),
            "{got:?} against {want:?}"
        );
    }

    // The collections: every snapshot once, at its time, each file VTK opened.
    for (pvd, series) in [
        ("particles.pvd", "particles"),
        ("contacts.pvd", "contacts"),
        ("walls.pvd", "walls"),
    ] {
        let list: Vec<(f64, String)> = serde_json::from_value(read["pvd"][pvd].clone()).unwrap();
        let want: Vec<(f64, String)> = (0..=STEPS)
            .step_by(EVERY as usize)
            .map(|k| (k as f64 * DT, format!("{series}-{k:08}.vtp")))
            .collect();
        assert_eq!(list, want, "{pvd}");
        for (time, name) in list {
            assert_eq!(
                numbers(&files[&name]["field"]["TimeValue"]),
                [time],
                "{name}"
            );
        }
    }
}

/// LIGGGHTS reads gbpm's `dump custom` (`read_dump`) and, at the state it read, writes the
/// contacts of its own `compute pair/gran/local` as gbpm's `dump local` has them.
fn liggghts_reads_the_dumps(liggghts: &str) {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let dump = file("dump", TOUCHING, "liggghts");
    std::fs::copy(&dump, d.join("gbpm-dump.txt")).unwrap();
    let columns = gbpm::io::dump::PAIR_COLUMNS;
    let deck = format!(
        "atom_style granular\natom_modify map array\ncommunicate single vel yes\n\
         boundary f f f\nnewton off\nunits si\nprocessors 1 1 1\n\
         region box block -0.01 0.01 -0.01 0.01 -0.01 0.01 units box\ncreate_box 1 box\n\
         neighbor 0.0005 bin\nneigh_modify delay 0\n\
         pair_style gran model hooke/stiffness tangential history absolute_damping on \
         tangential_damping off limitForce on\npair_coeff * *\n\
         fix m1 all property/global kn peratomtypepair 1 {KN}\n\
         fix m2 all property/global kt peratomtypepair 1 500\n\
         fix m3 all property/global gamman_abs peratomtypepair 1 {GAMMA_N}\n\
         fix m4 all property/global gammat_abs peratomtypepair 1 0\n\
         fix m5 all property/global coefficientFriction peratomtypepair 1 0.5\n\
         compute pgl all pair/gran/local pos id force force_normal\n\
         read_dump gbpm-dump.txt {TOUCHING} x y z vx vy vz radius box yes add yes format native\n\
         set type 1 density 2500\ntimestep {DT}\nfix integr all nve/sphere\n\
         write_dump all custom back.txt id type x y z vx vy vz omegax omegay omegaz radius \
         modify sort id format \"%d %d{}\"\n\
         dump d2 all local 1 pairs.txt {columns}\ndump_modify d2 format \"%g %g %g{}\"\n\
         run 0\n",
        " %.16e".repeat(10),
        " %.16e".repeat(12)
    );
    std::fs::write(d.join("in.read"), deck).unwrap();
    // Open MPI's session folder in this run's own folder, as every reference run has it
    // (docs/running.md): the shared default can be removed by another job as it ends.
    let out = Command::new(liggghts)
        .args(["-in", "in.read", "-log", "log.liggghts"])
        .current_dir(d)
        .env("TMPDIR", d)
        .env("OMPI_MCA_orte_tmpdir_base", d)
        .output()
        .unwrap();
    let log = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success() && !log.contains("ERROR"), "{log}");
    assert!(log.contains("2 atoms added"), "{log}");

    // What LIGGGHTS read, written back: gbpm's values to the bits.
    let back = gbpm::harness::codes::liggghts::read_dump(&d.join("back.txt"), 2).unwrap();
    let ours = gbpm::harness::codes::liggghts::read_dump(&dump, 2).unwrap();
    assert_eq!(back[0].step, TOUCHING);
    for (a, b) in back[0].atoms.iter().zip(&ours[0].atoms) {
        assert_eq!(
            (a.id, a.radius, a.position, a.velocity),
            (b.id, b.radius, b.position, b.velocity)
        );
    }

    // LIGGGHTS's contact dump of that state and gbpm's: the same items and columns, the same
    // ids, centres and forces.
    let theirs = std::fs::read_to_string(d.join("pairs.txt")).unwrap();
    let ours = std::fs::read_to_string(file("pairs", TOUCHING, "liggghts")).unwrap();
    let (theirs, ours): (Vec<&str>, Vec<&str>) = (theirs.lines().collect(), ours.lines().collect());
    assert_eq!(theirs.len(), ours.len(), "{theirs:#?}\n{ours:#?}");
    assert_eq!(ours.len(), 10, "one contact: {ours:#?}");
    for (k, (a, b)) in theirs.iter().zip(&ours).enumerate() {
        if a.starts_with("ITEM:") || b.starts_with("ITEM:") {
            assert_eq!(a, b, "line {}", k + 1);
            continue;
        }
        let parse =
            |l: &str| -> Vec<f64> { l.split_whitespace().map(|f| f.parse().unwrap()).collect() };
        let (x, y) = (parse(a), parse(b));
        assert_eq!(x.len(), y.len(), "line {}: {a} | {b}", k + 1);
        for (u, v) in x.iter().zip(&y) {
            assert!(
                close(*u, *v, 1e-12) || (*u == 0.0 && *v == 0.0),
                "line {}: {a} | {b}",
                k + 1
            );
        }
    }
}

/// gbpm's own dump readers read every dump of the run back: the last to the bits of
/// `state.csv`, the contact pairs where the spheres touch.
fn gbpm_reads_its_dumps_back() {
    let state = gbpm::io::state::read(&run().join("state.csv")).unwrap();
    let last =
        gbpm::harness::codes::liggghts::read_dump(&file("dump", STEPS, "liggghts"), 2).unwrap();
    assert_eq!(last[0].step, STEPS);
    for (a, s) in last[0].atoms.iter().zip(&state) {
        assert_eq!(
            (a.position, a.velocity, a.radius),
            (s.position, s.velocity, s.radius),
            "sphere {}",
            a.id
        );
    }
    for k in (0..=STEPS).step_by(EVERY as usize) {
        let frames =
            gbpm::harness::codes::liggghts::read_dump(&file("dump", k, "liggghts"), 2).unwrap();
        assert_eq!(frames.len(), 1);
        let pairs =
            gbpm::harness::codes::liggghts::read_pairs(&file("pairs", k, "liggghts"), 2).unwrap();
        assert_eq!(pairs[0].step, k);
        // The contact lasts 1640 steps from step 10.
        let touching = (400..=1600).contains(&k);
        assert_eq!(
            pairs[0].pairs == [(0, 1)],
            touching,
            "step {k}: {:?}",
            pairs[0].pairs
        );
    }
}

/// A trial needing `reader`: ignored with the reason when it is missing, failed instead when
/// GBPM_REQUIRE_REFERENCE_CODES=1.
fn needs(
    name: &str,
    reader: Option<String>,
    missing: &'static str,
    test: impl FnOnce(&str) + Send + 'static,
) -> Trial {
    Trial::ignorable_test(name, move || match reader {
        Some(r) => {
            test(&r);
            Ok(Completion::Completed)
        }
        None if std::env::var("GBPM_REQUIRE_REFERENCE_CODES").is_ok_and(|v| v == "1") => {
            Err(format!("{missing} and GBPM_REQUIRE_REFERENCE_CODES=1").into())
        }
        None => Ok(Completion::ignored_with(missing)),
    })
}

/// Every trial of this module (`live/main.rs` runs them).
pub fn trials() -> Vec<Trial> {
    vec![
        needs(
            "vtk_reads_the_xml_series",
            python_with_vtk(),
            "no python3 with VTK (apt-get install python3-vtk9)",
            vtk_reads_the_xml_series,
        ),
        needs(
            "liggghts_reads_the_dumps",
            liggghts(),
            "liggghts not installed",
            liggghts_reads_the_dumps,
        ),
        Trial::test("gbpm_reads_its_dumps_back", || {
            gbpm_reads_its_dumps_back();
            Ok(())
        }),
    ]
}
