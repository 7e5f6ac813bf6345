//! Case files: every shipped case parses and expands, bad input is an error naming file,
//! line and field before anything runs, and the Chung & Ooi benchmark (Granular Matter 13,
//! 643-656, 2011) holds its closed forms in gbpm alone.

use crate::common;

use gbpm::case::load::load_str;
use gbpm::harness::compare::{self, suite};
use std::path::Path;

fn example() -> String {
    gbpm::case::EXAMPLE.to_string()
}

/// The error of loading `text` as `bad.toml`.
fn error(text: &str) -> (Option<usize>, String, String) {
    common::case_file_error(text, "bad.toml")
}

#[test]
fn every_shipped_case_parses_expands_and_writes_its_decks() {
    let names = suite::list();
    assert!(names.len() >= 24, "{names:?}");
    for name in names {
        let cases = gbpm::case::load(&suite::find(&name).unwrap())
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(!cases.is_empty(), "{name}");
        let dir = tempfile::tempdir().unwrap();
        compare::write_deck(compare::Code::Liggghts, &cases[0], dir.path()).unwrap();
        let deck = std::fs::read_to_string(dir.path().join("deck.in")).unwrap();
        assert!(deck.contains(&format!("run {}", cases[0].steps)), "{name}");
    }
}

#[test]
fn the_example_sweeps_and_evaluates_its_expressions() {
    let cases = load_str(&example(), Path::new("cases/example.toml"), &[]).unwrap();
    assert_eq!(cases.len(), 2);
    assert_eq!(cases[1].name, "example-two-materials/v_side=0.2");
    assert_eq!(cases[1].particles.velocity[1].x, 0.2);
    assert_eq!(cases[1].materials.len(), 3);
    // --set reaches any field, and a field that does not exist is refused.
    let set = [("time.dt".to_string(), "1e-7".to_string())];
    let cases = load_str(&example(), Path::new("x.toml"), &set).unwrap();
    assert_eq!(cases[0].dt, 1e-7);
    let set = [("time.dtt".to_string(), "1e-7".to_string())];
    let e = load_str(&example(), Path::new("x.toml"), &set).unwrap_err();
    assert!(e.to_string().contains("no field `time.dtt`"), "{e}");
}

#[test]
fn bad_case_files_name_file_line_field_and_reason() {
    let ex = example();
    let line_of = |needle: &str| ex[..ex.find(needle).unwrap()].matches('\n').count() + 1;
    // The example with a sound [[insert]] of glass (and the glass pair its spheres need)
    // before its wall, `from` replaced by `to` in it.
    let insert = |from: &str, to: &str| {
        let block = "[[insert]]\nmaterial = \"glass\"\nradius = 0.001\nmin = [-0.01, -0.01, 0.01]\n\
                     max = [0.01, 0.01, 0.02]\nrate = 1000.0\ncount = 10\nevery = 100\nseed = 1\n\n\
                     [[pair]]\nmaterials = [\"glass\", \"glass\"]\nfriction = 0.3\n\
                     restitution = 0.6\n\n";
        assert!(block.contains(from), "{from}");
        ex.replace(
            "[[wall]]\nshape",
            &format!("{}[[wall]]\nshape", block.replace(from, to)),
        )
    };
    let cases: Vec<(String, &str, &str, Option<usize>)> = vec![
        (
            ex.replace(
                "max = [0.02, 0.02, 0.03]",
                "max = [0.02, 0.02, 0.03]\noutlets = [\"-z\", \"+x\", \"-z\"]",
            ),
            "domain.outlets",
            "names a face twice (entry 2)",
            Some(line_of("max = [0.02, 0.02, 0.03]") + 1),
        ),
        (
            ex.replace(
                "max = [0.02, 0.02, 0.03]",
                "max = [0.02, 0.02, 0.03]\nperiodic = [\"x\"]\noutlets = [\"+x\"]",
            ),
            "domain.outlets",
            "the axis is periodic",
            None,
        ),
        (
            insert("0.02]\nrate", "0.05]\nrate"),
            "insert.0.max",
            "reaches outside the domain",
            None,
        ),
        (
            insert("rate = 1000.0", "rate = -1.0"),
            "insert.0.rate",
            "must be > 0",
            None,
        ),
        (
            insert("every = 100", "every = 0"),
            "insert.0.every",
            "must be >= 1",
            None,
        ),
        (
            insert("material = \"glass\"", "material = \"sand\""),
            "insert.0.material",
            "unknown material `sand`",
            None,
        ),
        (
            insert(
                "radius = 0.001",
                "radius = { radii = [0.001], number_fractions = [1.0, 2.0] }",
            ),
            "insert.0.radius",
            "2 fractions for 1 radii",
            None,
        ),
        (
            insert("materials = [\"glass\", \"glass\"]", "materials = [\"steel\", \"steel\"]"),
            "pair",
            "no [[pair]] gives the values of (glass, glass), which meet in this case",
            None,
        ),
        (
            insert("seed = 1", "seed = 1"),
            "observe.0.quantity",
            "reads frames of the same spheres",
            None,
        ),
        (
            ex.replace("poisson_ratio = 0.25", "poisson_ratio = 0.25\ncolour = 1"),
            "",
            "unknown field `colour`",
            Some(line_of("poisson_ratio = 0.25") + 1),
        ),
        (
            ex.replace(
                "material = \"steel\"\nradius",
                "material = \"stee\"\nradius",
            ),
            "sphere.1.material",
            "unknown material `stee`",
            Some(line_of("material = \"steel\"\nradius")),
        ),
        (
            ex.replace(
                "materials = [\"steel\", \"plate\"]",
                "materials = [\"steel\", \"steel\"]",
            ),
            "pair",
            "no [[pair]] gives the values of (plate, steel)",
            None,
        ),
        (
            ex.replace(
                "position = [0.004, 0.0, 0.0021]",
                "position = [-0.0035, 0.0, 0.0021]",
            ),
            "sphere.1",
            "particles 0 (sphere.0) and 1 (sphere.1) overlap",
            Some(line_of("[[sphere]]\nmaterial = \"steel\"")),
        ),
        (
            ex.replace(
                "position = [0.004, 0.0, 0.0021]",
                "position = [0.004, 0.0, 0.0019]",
            ),
            "wall.0",
            "overlaps the wall",
            None,
        ),
        (
            ex.replace("dt = 2e-7", "dt = 2e-5"),
            "time.dt",
            "above 0.1 of the shortest contact time",
            Some(line_of("dt = 2e-7")),
        ),
        (
            ex.replace("v_side = [0.0, 0.2]", "\"pair.9.friction\" = [0.1]"),
            "sweep.values.pair.9.friction",
            "no field `pair.9`",
            None,
        ),
        (
            ex.replace("\"= v_side\"", "\"= v_sid\""),
            "sphere.1.velocity.0",
            "unknown name `v_sid`",
            Some(line_of("velocity = [\"= v_side\"")),
        ),
        (
            ex.replace(
                "restitution = 0.6\n\n[[pair]]\nmaterials = [\"steel\"",
                "restitution = 1.5\n\n[[pair]]\nmaterials = [\"steel\"",
            ),
            "pair.0.restitution",
            "must be in (0.05, 1]",
            None,
        ),
        (
            ex.replace("quantity = \"velocity\"", "quantity = \"speeed\""),
            "observe.1.quantity",
            "unknown quantity `speeed`",
            None,
        ),
        (
            ex.replace("steps = 5000", "steps = 5000\nduration = 1.0"),
            "time",
            "exactly one of `steps` and `duration`",
            None,
        ),
        (
            ex.replace("shape = \"plane\"\naxis", "shape = \"cylinder\"\naxis"),
            "wall.0.position",
            "a cylinder does not read `position`",
            Some(line_of("position = 0.0\ninward")),
        ),
        (
            ex.replace(
                "position = 0.0\ninward = 1.0",
                "point = [0.0, 0.0, 0.0]\nnormal = [0.0, 0.0, 0.0]",
            )
            .replace("axis = \"z\"\npoint", "point"),
            "wall.0.normal",
            "must not be zero",
            // The axis line is gone: `normal` takes the line `position` had.
            Some(line_of("position = 0.0\ninward")),
        ),
        (
            ex.replace("inward = 1.0\nmaterial = \"plate\"", "material = \"plate\""),
            "wall.0",
            "an axis-aligned plane needs `inward`",
            Some(line_of("[[wall]]")),
        ),
        (
            ex.replace(
                "shape = \"plane\"\naxis = \"z\"\nposition = 0.0\ninward = 1.0",
                "shape = \"cylinder\"\naxis = \"z\"\ncentre = [0.0, 0.0, 0.0]\nradius = 0.05\nside = \"inside\"\nangular_velocity = [1.0, 0.0, 0.0]",
            ),
            "wall.0.angular_velocity",
            "a cylinder turns only about its own axis",
            None,
        ),
        (
            ex.replace("inward = 1.0\nmaterial", "inward = 1.0\nvelocity = [0.0, 0.0, nan]\nmaterial"),
            "wall.0.velocity",
            "must be a finite number",
            None,
        ),
        (
            ex.replace("max = [0.02, 0.02, 0.03]", "max = [0.02, 0.02, 0.03]\nperiodic = [\"z\"]"),
            "wall.0",
            "would cut the box along axis z, which is periodic",
            Some(line_of("[[wall]]")),
        ),
        (
            ex.replace(
                "max = [0.02, 0.02, 0.03]",
                "max = [0.02, 0.02, 0.03]\nperiodic = [\"x\", \"y\", \"x\"]",
            ),
            "domain.periodic",
            "names axis x twice",
            Some(line_of("max = [0.02, 0.02, 0.03]") + 1),
        ),
        (
            ex.replace(
                "min = [-0.02, -0.02, -0.01]\nmax = [0.02, 0.02, 0.03]",
                "min = [-0.007, -0.02, -0.01]\nmax = [0.007, 0.02, 0.03]\nperiodic = [\"x\"]",
            ),
            "domain.periodic",
            "shorter than the 1.5000e-2 m a periodic axis needs",
            None,
        ),
        (
            ex.replace("vtk_format = \"xml\"", "vtk_format = \"vtu\""),
            "output.vtk_format",
            "unknown VTK format `vtu`: xml or legacy",
            Some(line_of("vtk_format = \"xml\"")),
        ),
        (
            ex.replace("vtk_every = 0", "vtk_every = -50"),
            "",
            "invalid value: integer `-50`",
            Some(line_of("vtk_every = 0")),
        ),
        (
            ex.replace("liggghts_every = 0", "liggghts_every = \"often\""),
            "",
            "invalid type: string \"often\"",
            Some(line_of("liggghts_every = 0")),
        ),
    ];
    for (text, field, reason, line) in cases {
        assert_ne!(text, ex, "the corpus entry for {reason} changed nothing");
        let (l, f, r) = error(&text);
        assert!(r.contains(reason), "expected `{reason}`, got `{f}`: {r}");
        assert_eq!(f, field, "{r}");
        if let Some(line) = line {
            assert_eq!(l, Some(line), "{f}: {r}");
        }
        assert!(l.is_some(), "no line for {f}: {r}");
    }
}

#[test]
fn a_particle_file_that_does_not_parse_names_its_line() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("p.csv"),
        "x,y,z,radius\n0,0,0.003,0.002\n0.01,zero,0.003,0.002\n",
    )
    .unwrap();
    let text = example().replace(
        "[[wall]]\nshape",
        "[[particles_file]]\nformat = \"csv\"\npath = \"p.csv\"\nmaterial = \"glass\"\n\n[[wall]]\nshape",
    );
    let e = load_str(&text, &dir.path().join("case.toml"), &[])
        .unwrap_err()
        .to_string();
    assert!(e.contains("p.csv:3: y: `zero` is not a number"), "{e}");
}

/// Every Chung & Ooi file's closed-form rows in gbpm: tested where the file bounds them (tests
/// 1, 2: elastic Hertz peak and duration; 4, 5: the rigid-body sliding limit), reported for
/// 6-8 (see those files for the measured cause).
#[test]
fn chung_ooi_closed_forms_hold_in_gbpm() {
    let mut tested = 0;
    for name in suite::list()
        .into_iter()
        .filter(|n| n.starts_with("chung-ooi/"))
    {
        for case in gbpm::case::load(&suite::find(&name).unwrap()).unwrap() {
            let out = compare::run_gbpm(&case, case.integrator, case.search).unwrap();
            for m in compare::closed_forms(&case, &out, &[]).unwrap() {
                assert!(
                    m.pass(),
                    "{}: {} = {:e} (bound {:?})",
                    case.name,
                    m.metric,
                    m.rel_error,
                    m.tolerance
                );
                tested += m.tolerance.is_some() as usize;
            }
        }
    }
    assert!(tested >= 70, "only {tested} closed-form rows were tested");
}

/// Test 6 with restitution 1: no damping, and the spin impacts meet the rigid-body sliding
/// limit to the file's a priori bounds: 1e-3 for the rebound angle and the spin (the lever
/// R - delta/2 against R), 2e-3 for the contact point's angle (measured 1e-15, 4e-4, 2e-3).
#[test]
fn elastic_spin_impacts_reach_the_sliding_limit() {
    let path = suite::find("chung-ooi/test6-sliding").unwrap();
    let set = [("pair.0.restitution".to_string(), "1.0".to_string())];
    let cases = gbpm::case::load::load_with(&path, &set).unwrap();
    let mut rows = 0;
    for case in &cases {
        let out = compare::run_gbpm(case, case.integrator, case.search).unwrap();
        for m in compare::closed_forms(case, &out, &[]).unwrap() {
            let bound = if m.metric.starts_with("contact-point") {
                2e-3
            } else {
                1e-3
            };
            assert!(
                m.rel_error <= bound,
                "{}: {} = {:e}",
                case.name,
                m.metric,
                m.rel_error
            );
            rows += 1;
        }
    }
    assert!(rows >= 18, "{rows} rows");
}

/// Every shipped case, at every point, survives a write and a read of its TOML unchanged.
#[test]
fn every_shipped_case_round_trips_through_toml() {
    for name in suite::list() {
        let path = suite::find(&name).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        for (point, file) in gbpm::case::load::expand(&text, &path, &[]).unwrap() {
            let written = toml::to_string(&file).unwrap_or_else(|e| panic!("{name}: {e}"));
            let read: gbpm::case::file::CaseFile = toml::from_str(&written)
                .unwrap_or_else(|e| panic!("{name} {point:?}: {e}\n{written}"));
            assert_eq!(read, file, "{name} at {point:?}");
        }
    }
}

/// `gbpm sandfill`'s default is the shipped 4060 fill, and the scenario it makes is the
/// library's default scenario; the file's walls and domain are the box `sandfill::build`
/// makes from it, at 4060 and at other sizes set through `parameters.n`.
#[test]
fn the_main_jobs_default_is_the_shipped_fill() {
    let s = gbpm::case::sandfill_default().unwrap();
    assert_eq!(s, gbpm::scenario::Scenario::default());
    let path = suite::find("sandfill-4060").unwrap();
    for n in [4060usize, 706, 100, 3] {
        let set = [("parameters.n".to_string(), n.to_string())];
        let case = gbpm::case::load::load_with(&path, &set).unwrap().remove(0);
        let mut s = s.clone();
        s.particles.count = n;
        let fill = gbpm::sandfill::build(&s);
        assert_eq!(case.walls, fill.walls, "n = {n}");
        assert_eq!(
            (case.domain.min, case.domain.max),
            (fill.domain.min, fill.domain.max),
            "n = {n}"
        );
        assert_eq!(case.particles.position, fill.particles.position, "n = {n}");
    }
}

/// The 706 fill from its case file and from the scenario step to the same bits, with either
/// Gear corrector set (`[run]` `corrector`), and the two sets give different bits.
#[test]
fn a_fill_from_its_case_file_steps_as_the_scenario() {
    use gbpm::integrate::CorrectorSet;
    let path = suite::find("sandfill-706").unwrap();
    let mut positions = Vec::new();
    for (corrector, name) in [
        (CorrectorSet::VelocityDependent, "velocity-dependent"),
        (CorrectorSet::PositionOnly, "position-only"),
    ] {
        let set = [
            ("time.duration".to_string(), "0.1".to_string()),
            ("run.corrector".to_string(), format!("\"{name}\"")),
        ];
        let case = gbpm::case::load::load_with(&path, &set).unwrap().remove(0);
        assert_eq!(case.corrector, corrector);
        let mut from_file = case.simulation(case.integrator, case.search).unwrap();
        let mut s = gbpm::scenario::Scenario::default();
        s.particles.count = 706;
        s.time.duration = 0.1;
        s.run.corrector = corrector;
        let (mut from_scenario, _) = gbpm::run::build_simulation(&s).unwrap();
        assert_eq!(case.steps, s.steps());
        for _ in 0..case.steps {
            from_file.step().unwrap();
            from_scenario.step().unwrap();
        }
        assert!(
            from_file.stats.contacts > 100,
            "the fill has not settled into contacts"
        );
        assert_eq!(
            from_file.particles.position, from_scenario.particles.position,
            "{name}"
        );
        assert_eq!(from_file.particles.omega, from_scenario.particles.omega);
        positions.push(from_file.particles.position.clone());
    }
    assert_ne!(
        positions[0], positions[1],
        "the corrector set changes nothing"
    );
}

/// An `[[observe]]` table of `quantity` with one named bound for `target`.
fn lever_observable(
    quantity: &str,
    tolerance: &[(&str, gbpm::case::file::Bound)],
) -> Result<gbpm::case::observables::Observable, String> {
    let file = gbpm::case::file::ObservableFile {
        quantity: quantity.into(),
        tolerance: tolerance
            .iter()
            .map(|(k, b)| (k.to_string(), b.clone()))
            .collect(),
    };
    gbpm::case::observables::Observable::from_file(&file).map_err(|(f, why)| format!("{f}: {why}"))
}

/// The lever-arm bound is delta_max / 2R of the first impact, from the closed forms: a
/// Hooke sphere on a wall, a Hooke pair, a Hertz pair; `report` is no bound.
#[test]
fn the_lever_arm_bound_is_half_the_peak_overlap_over_the_radius() {
    let lever = lever_observable(
        "spin",
        &[("lammps", gbpm::case::file::Bound::Named("lever-arm".into()))],
    )
    .unwrap();
    let report = lever_observable(
        "spin",
        &[("lammps", gbpm::case::file::Bound::Named("report".into()))],
    )
    .unwrap();
    let cases = ["sphere-wall-oblique", "two-sphere-oblique", "two-materials"];
    for name in cases {
        let case = gbpm::case::load(&suite::find(name).unwrap())
            .unwrap()
            .remove(0);
        let p = &case.particles;
        let (m, r) = (p.mass[0], p.radius[0]);
        let delta_max = match name {
            "sphere-wall-oblique" => {
                let law = case
                    .materials
                    .law(p.material[0] as usize, case.walls[0].material as usize);
                let gbpm::contact::NormalModel::Hooke(gbpm::contact::model::Hooke { kn, .. }) =
                    law.normal
                else {
                    panic!()
                };
                p.velocity[0].z.abs() * (m / kn).sqrt()
            }
            _ => {
                let n = (p.position[1] - p.position[0]).normalize();
                let v = (p.velocity[0] - p.velocity[1]).dot(&n).abs();
                let m_eff = m * p.mass[1] / (m + p.mass[1]);
                let r_eff = r * p.radius[1] / (r + p.radius[1]);
                match case
                    .materials
                    .law(p.material[0] as usize, p.material[1] as usize)
                    .normal
                {
                    gbpm::contact::NormalModel::Hooke(gbpm::contact::model::Hooke {
                        kn, ..
                    }) => v * (m_eff / kn).sqrt(),
                    gbpm::contact::NormalModel::Hertz(gbpm::contact::model::Hertz {
                        y_eff,
                        ..
                    }) => gbpm::contact::closed_form::hertz_elastic_peak(m_eff, y_eff, r_eff, v).0,
                }
            }
        };
        let want = delta_max / (2.0 * r);
        let got = lever
            .bound(
                gbpm::case::observables::Target::Code(gbpm::case::observables::Code::Lammps),
                &case,
            )
            .unwrap();
        assert!(
            (got - want).abs() <= 1e-12 * want,
            "{name}: {got} vs {want}"
        );
        assert!(want > 1e-3 && want < 0.1, "{name}: {want}");
        assert_eq!(
            report.bound(
                gbpm::case::observables::Target::Code(gbpm::case::observables::Code::Lammps),
                &case
            ),
            None
        );
        assert_eq!(
            lever.bound(
                gbpm::case::observables::Target::Code(gbpm::case::observables::Code::Yade),
                &case
            ),
            None
        );
    }
}

/// A case's name names its output folder (`--out/NAME`): anything but one plain path
/// component (`..` wrote into the parent of `--out`) is refused at the `name` line, and so is
/// a sweep point whose folder name would not be one.
#[test]
fn a_name_that_is_not_one_plain_path_component_is_refused_at_its_line() {
    let ex = example();
    let line = ex[..ex.find("name = \"example").unwrap()]
        .matches('\n')
        .count()
        + 1;
    let named = |name: &str| ex.replacen("\"example-two-materials\"", &format!("\"{name}\""), 1);
    let long = "x".repeat(101);
    // TOML basic strings: `\\` is a backslash, `\u0000` a NUL, `\n` a newline.
    for bad in [
        "..",
        ".",
        "",
        "  ",
        "../out",
        "a/b",
        "a\\\\b",
        "a\\u0000b",
        "a\\nb",
        "\\t",
        &long,
    ] {
        let (l, f, r) = error(&named(bad));
        assert_eq!((l, f.as_str()), (Some(line), "name"), "{bad}: {r}");
        assert!(r.contains("one plain path component"), "{bad}: {r}");
        assert!(!r.chars().any(char::is_control), "{bad}: {r:?}");
    }
    let cases = load_str(&named(&"y".repeat(100)), Path::new("ok.toml"), &[]).unwrap();
    assert_eq!(cases[0].name.len(), 100 + "/v_side=0".len());
    // A swept name's control character, or a label too long for a folder (200 bytes).
    for key in ["\"v\\u0001\"", &"w".repeat(300)] {
        let text = ex.replace(
            "v_side = [0.0, 0.2]",
            &format!("v_side = [0.0, 0.2]\n{key} = [1.0]"),
        );
        let (_, f, r) = error(&text);
        assert_eq!(f, "sweep.values", "{key}: {r}");
        assert!(r.contains("one plain path component"), "{key}: {r}");
    }
}

/// A sweep's size is bounded before any point is made: a grid's is the product of its lists'
/// lengths (20,000 points were made, 1000^3 grew to 6 GB and aborted), refused at
/// `sweep.values` with the count, in well under a second.
#[test]
fn a_sweep_of_too_many_points_is_refused_before_it_expands() {
    let ex = example();
    let list = |n: usize| {
        let v: Vec<String> = (0..n).map(|k| format!("{k}.0")).collect();
        format!("[{}]", v.join(", "))
    };
    let swept = |lists: &[(&str, usize)], zip: bool| {
        let mut values = "v_side = [0.0, 0.2]".to_string();
        for (name, n) in lists {
            values += &format!("\n{name} = {}", list(*n));
        }
        let text = ex.replace("v_side = [0.0, 0.2]", &values);
        if zip {
            text.replace("mode = \"grid\"", "mode = \"zip\"")
        } else {
            text
        }
    };
    let line = ex[..ex.find("[sweep.values]").unwrap()]
        .matches('\n')
        .count()
        + 1;
    for (text, count) in [
        (
            swept(&[("a", 100), ("b", 100)], false),
            "100 x 100 x 2 = 20000 points",
        ),
        (
            swept(&[("a", 1000), ("b", 1000), ("c", 1000)], false),
            "= 2000000000 points",
        ),
        (
            swept(&[("a", 10_001)], true).replace("v_side = [0.0, 0.2]\n", ""),
            "10001 points",
        ),
    ] {
        let start = std::time::Instant::now();
        let (l, f, r) = error(&text);
        assert!(start.elapsed().as_secs_f64() < 1.0, "{:?}", start.elapsed());
        assert_eq!((l, f.as_str()), (Some(line), "sweep.values"), "{r}");
        assert!(r.contains(count) && r.contains("at most 10000"), "{r}");
    }
    // 50 x 100 x 2 = 10,000 points is the bound.
    let cases = load_str(
        &swept(&[("a", 50), ("b", 100)], false),
        Path::new("ok.toml"),
        &[],
    );
    assert_eq!(cases.unwrap().len(), 10_000);
    // The points come in the order they always had: the last list (by name) fastest.
    let cases = load_str(
        &swept(&[("a", 3), ("b", 2)], false),
        Path::new("ok.toml"),
        &[],
    );
    let points: Vec<_> = cases.unwrap().into_iter().map(|c| c.point).collect();
    let p =
        |a: f64, b: f64, v: f64| vec![("a".to_string(), a), ("b".into(), b), ("v_side".into(), v)];
    assert_eq!(
        (points.len(), &points[1], &points[11]),
        (12, &p(0.0, 0.0, 0.2), &p(2.0, 1.0, 0.2))
    );
    assert_eq!(points[2], p(0.0, 1.0, 0.0));
    let cases = load_str(&swept(&[("a", 2)], true), Path::new("ok.toml"), &[]).unwrap();
    assert_eq!(cases.len(), 2);
    assert_eq!(cases[1].point, [("a".into(), 1.0), ("v_side".into(), 0.2)]);
}
