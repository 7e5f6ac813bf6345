//! gbpm against the real LIGGGHTS and YADE on every validation case (SPEC section 5), each
//! compared on what is physically meaningful for it (see `gbpm::compare`):
//! - collisions of one or two bodies: exact trajectories. gbpm-verlet is LIGGGHTS's scheme and
//!   law, so they must agree to 1e-9 (measured: 0 to 3e-16); YADE is leapfrog with its own
//!   tangential conventions, bound 1e-6 (measured 1e-14 head-on, 3e-7 oblique), and against a
//!   wall its lever arm r - delta bounds the tangential difference by delta_max / 2R;
//! - the cluster: identical contact sets at every dump against LIGGGHTS; the chaos horizon is
//!   reported;
//! - sand fills: statistics (bed height, packing, coordination, kinetic-energy decay), because
//!   granular flow is chaotic; tolerances from the seed spread at 706 (reference/seed-spread-706)
//!   and the 1 % / 3 % at 4060.
//!
//! When a program is on PATH the test runs it live; otherwise it compares with the recorded
//! outputs under reference/<code>/<case>/ and prints a loud SKIP-LIVE line.
//! GBPM_REQUIRE_REFERENCE_CODES=1 (as in CI) turns a missing program into a failure.

use gbpm::case::Case;
use gbpm::compare::{self, Code, Outputs, suite};
use std::path::PathBuf;

/// The eight validation cases, each a file under cases/.
const NAMES: [&str; 8] = [
    "two-sphere",
    "two-sphere-oblique",
    "sphere-wall",
    "sphere-wall-oblique",
    "cluster",
    "sandfill-706",
    "sandfill-4060",
    "two-sphere-hertz",
];

/// The one case of a shipped file without a sweep.
fn case(name: &str) -> Case {
    let mut cases = gbpm::case::load(&suite::find(name).unwrap()).unwrap();
    assert_eq!(cases.len(), 1, "{name} has a sweep");
    cases.remove(0)
}

fn recorded(code: Code, case: &Case) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("reference")
        .join(code.name())
        .join(case.folder_name())
}

/// The reference code's outputs: live when installed, recorded otherwise.
fn reference(code: Code, case: &Case, live_allowed: bool) -> Outputs {
    let required = std::env::var("GBPM_REQUIRE_REFERENCE_CODES").is_ok_and(|v| v == "1");
    if code.installed() && live_allowed {
        let dir = tempfile::tempdir().unwrap();
        return compare::run_reference(code, case, dir.path()).unwrap();
    }
    if !code.installed() {
        assert!(
            !required,
            "{} is not installed and GBPM_REQUIRE_REFERENCE_CODES=1",
            code.name()
        );
        eprintln!(
            "SKIP-LIVE: {} not installed; {} compared with the recorded {}",
            code.name(),
            case.name,
            recorded(code, case).display()
        );
    }
    compare::load_reference(code, case, &recorded(code, case)).unwrap()
}

fn check(code: Code, name: &str, live_allowed: bool) {
    let case = case(name);
    let ours = compare::run_gbpm(&case, "verlet", "neighbourhood-grid").unwrap();
    let theirs = reference(code, &case, live_allowed);
    let mut metrics = compare::compare(&case, code, &ours, &theirs).unwrap();
    metrics.extend(compare::closed_forms(&case, &ours, &[(code, &theirs)]).unwrap());
    let rows: Vec<suite::Row> = (metrics.iter().cloned())
        .map(|metric| suite::Row {
            run: case.name.clone(),
            point: Vec::new(),
            metric,
        })
        .collect();
    println!("{name} against {}:\n{}", code.name(), suite::table(&rows));
    assert!(!metrics.is_empty());
    for m in &metrics {
        assert!(
            m.pass(),
            "{name} against {}: {} = {:e}, tolerance {:?}",
            code.name(),
            m.metric,
            m.rel_error,
            m.tolerance
        );
    }
}

macro_rules! cross_code {
    ($($test:ident: $code:expr, $case:literal, $live:expr;)*) => {
        $(#[test] fn $test() { check($code, $case, $live) })*
    };
}

cross_code! {
    two_sphere_liggghts: Code::Liggghts, "two-sphere", true;
    two_sphere_yade: Code::Yade, "two-sphere", true;
    two_sphere_oblique_liggghts: Code::Liggghts, "two-sphere-oblique", true;
    two_sphere_oblique_yade: Code::Yade, "two-sphere-oblique", true;
    sphere_wall_liggghts: Code::Liggghts, "sphere-wall", true;
    sphere_wall_yade: Code::Yade, "sphere-wall", true;
    sphere_wall_oblique_liggghts: Code::Liggghts, "sphere-wall-oblique", true;
    sphere_wall_oblique_yade: Code::Yade, "sphere-wall-oblique", true;
    two_sphere_hertz_liggghts: Code::Liggghts, "two-sphere-hertz", true;
    two_sphere_hertz_yade: Code::Yade, "two-sphere-hertz", true;
    // Two materials in one Hertz contact: the moduli's mixing and the scalar path of a
    // table of laws, against LIGGGHTS (YADE mixes G differently: reported in the file).
    two_materials_liggghts: Code::Liggghts, "two-materials", true;
    cluster_liggghts: Code::Liggghts, "cluster", true;
    cluster_yade: Code::Yade, "cluster", true;
    sandfill_706_liggghts: Code::Liggghts, "sandfill-706", true;
    sandfill_706_yade: Code::Yade, "sandfill-706", true;
    // The 4060 fill takes minutes in YADE: recorded only here, live through `gbpm compare`.
    sandfill_4060_liggghts_recorded: Code::Liggghts, "sandfill-4060", false;
    sandfill_4060_yade_recorded: Code::Yade, "sandfill-4060", false;
}

#[test]
fn recorded_references_carry_their_provenance() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("reference");
    let mut seen = 0;
    for code in [Code::Liggghts, Code::Yade] {
        for name in NAMES {
            assert!(
                recorded(code, &case(name)).is_dir(),
                "{name} has no {} recording",
                code.name()
            );
        }
        for dir in std::fs::read_dir(root.join(code.name())).unwrap() {
            let dir = dir.unwrap().path();
            let provenance = std::fs::read_to_string(dir.join("PROVENANCE"))
                .unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
            let field = |name: &str| {
                provenance
                    .lines()
                    .find_map(|l| l.strip_prefix(name))
                    .map(str::trim)
                    .unwrap_or_else(|| panic!("{}: PROVENANCE lacks {name}", dir.display()))
            };
            assert!(
                field("program:").starts_with(code.name()),
                "{}: program",
                dir.display()
            );
            assert!(
                field("command:").contains(code.name()),
                "{}: command",
                dir.display()
            );
            assert!(field("date:").starts_with("20"), "{}: date", dir.display());
            let commit = field("gbpm commit:");
            assert!(
                commit.len() >= 40 && commit[..40].chars().all(|c| c.is_ascii_hexdigit()),
                "{}: gbpm commit `{commit}` is not a commit",
                dir.display()
            );
            seen += 1;
        }
    }
    assert!(seen >= 16, "{seen} recordings");
}

#[test]
fn gear5_minus_liggghts_verlet_shrinks_first_order_in_dt() {
    // Gear and LIGGGHTS's Verlet integrate the same law: their difference is integrator error.
    // On the spring-dashpot collision the force has kinks (contact onset, the clamp), where
    // every scheme drops to first order: the integrator study measures slopes 0.97-1.01 for
    // gear4/5/6 against Verlet over dt = 1e-7..8e-7. The band [0.85, 1.15] is that spread plus
    // the pre-asymptotic drift of a three-point fit.
    for name in ["two-sphere", "sphere-wall"] {
        let mut dts = Vec::new();
        let mut diffs = Vec::new();
        for k in [4, 2, 1] {
            let case = case(name).with_dt_scale(k);
            let gear = compare::run_gbpm(&case, "gear5", "brute-force").unwrap();
            let verlet = reference(Code::Liggghts, &case, true);
            let (g, v) = (gear.frames.last().unwrap(), verlet.frames.last().unwrap());
            assert_eq!(g.step, v.step);
            let d = g
                .atoms
                .iter()
                .zip(&v.atoms)
                .map(|(a, b)| (a.velocity - b.velocity).norm())
                .fold(0.0, f64::max);
            dts.push(case.dt.ln());
            diffs.push(d.ln());
        }
        let n = dts.len() as f64;
        let (mx, my) = (dts.iter().sum::<f64>() / n, diffs.iter().sum::<f64>() / n);
        let slope = dts
            .iter()
            .zip(&diffs)
            .map(|(x, y)| (x - mx) * (y - my))
            .sum::<f64>()
            / dts.iter().map(|x| (x - mx) * (x - mx)).sum::<f64>();
        assert!(
            (0.85..=1.15).contains(&slope),
            "{name}: gear5 - LIGGGHTS slope {slope:.3}"
        );
    }
}

/// Every recorded reference was made from exactly the deck gbpm writes today for its case
/// (and every recording belongs to a shipped case): a case file or a deck writer that drifted
/// from its recording fails here, not silently in the fallback comparison.
#[test]
fn recorded_decks_are_the_decks_written_today() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("reference");
    let mut checked = 0;
    for code in [Code::Liggghts, Code::Yade] {
        let files: &[&str] = match code {
            Code::Liggghts => &["deck.in", "data.lmp"],
            Code::Yade => &["script.py", "initial.txt"],
        };
        let mut cases = Vec::new();
        for name in suite::list() {
            cases.extend(gbpm::case::load(&suite::find(&name).unwrap()).unwrap());
        }
        if code == Code::Liggghts {
            // The convergence test's coarser steps (see gear5_minus_liggghts_verlet_...).
            for k in [2, 4] {
                cases.push(case("two-sphere").with_dt_scale(k));
                cases.push(case("sphere-wall").with_dt_scale(k));
            }
        }
        let folders: Vec<String> = cases.iter().map(|c| c.folder_name()).collect();
        for dir in std::fs::read_dir(root.join(code.name())).unwrap() {
            let name = dir.unwrap().file_name().to_string_lossy().to_string();
            assert!(
                folders.contains(&name),
                "reference/{}/{name} belongs to no shipped case",
                code.name()
            );
        }
        for case in &cases {
            let recorded = recorded(code, case);
            if !recorded.is_dir() {
                continue;
            }
            let dir = tempfile::tempdir().unwrap();
            compare::write_deck(code, case, dir.path()).unwrap();
            for file in files {
                let today = std::fs::read(dir.path().join(file)).unwrap();
                let then = std::fs::read(recorded.join(file)).unwrap();
                assert!(
                    today == then,
                    "{}: {file} differs from reference/{}/{}: re-record with scripts/regen-reference.sh",
                    case.name,
                    code.name(),
                    case.folder_name()
                );
            }
            checked += 1;
        }
    }
    assert!(checked >= 100, "{checked} recordings checked");
}

/// Every point of each case file `names` against LIGGGHTS (live, or recorded): every row
/// the files bound must pass; returns the number of tested rows.
fn against_liggghts(names: &[String]) -> usize {
    let mut tested = 0;
    for name in names {
        let cases = gbpm::case::load(&suite::find(name).unwrap()).unwrap();
        let dir = tempfile::tempdir().unwrap();
        let rows = suite::run(
            &cases,
            &[Code::Liggghts],
            dir.path(),
            None,
            None,
            &|code, case, _| Ok(reference(code, case, true)),
        )
        .unwrap();
        for r in &rows {
            assert!(
                r.metric.pass(),
                "{}: {} = {:e}",
                r.run,
                r.metric.metric,
                r.metric.rel_error
            );
            tested += r.metric.tolerance.is_some() as usize;
        }
    }
    tested
}

/// Every Chung & Ooi file (every point of its sweep) against LIGGGHTS, whose `model hertz
/// tangential history` gbpm follows term by term: every observable the files bound to 1e-9;
/// live when installed, recorded (reference/liggghts/chung-ooi-*) otherwise.
#[test]
fn chung_ooi_against_liggghts() {
    let names: Vec<String> = suite::list()
        .into_iter()
        .filter(|n| n.starts_with("chung-ooi/"))
        .collect();
    assert_eq!(names.len(), 15, "{names:?}");
    let tested = against_liggghts(&names);
    assert!(tested >= 650, "only {tested} rows tested");
}

/// Every branch of the tangential law against LIGGGHTS: Hooke with tangential damping
/// (gamma_t > 0), Hertz with tangential damping on and off, each over impacts that stick and
/// that slide; trajectories to 1e-9 (measured <= 6e-17). A sign flip of the tangential damping
/// or a wrong Hertz kt fails here.
#[test]
fn tangential_law_branches_against_liggghts() {
    let names = [
        "hooke-damped-oblique",
        "hertz-oblique",
        "hertz-oblique-damped",
    ]
    .map(String::from);
    let tested = against_liggghts(&names);
    assert!(tested >= 48, "only {tested} rows tested");
}

/// YADE's Hertz against a wall takes half the sphere's radius: `Ig2_Wall_Sphere_ScGeom` gives
/// the wall the sphere's radius, and `Ip2_FrictMat_FrictMat_MindlinPhys` combines the two as
/// R = r r / (r + r) = r / 2, where LIGGGHTS and gbpm use R = r. The Chung & Ooi test 2 runs in
/// YADE must then meet the elastic Hertz closed form with r / 2 (overlap x 2^(1/5), duration
/// x 2^(1/5)) to the bound gbpm meets with r, 1e-4: this holds YADE's script to its known
/// convention, and the YADE rows of sphere-wall Hertz cases are reported, not tested.
#[test]
fn yade_hertz_against_a_wall_takes_half_the_radius() {
    use gbpm::compare::observe::{self, Quantity};
    use gbpm::contact::{NormalModel, closed_form};
    for name in ["chung-ooi/test2", "chung-ooi/test2-mg"] {
        let case = case(name);
        let yade = reference(Code::Yade, &case, true);
        let p = &case.particles;
        let law = case
            .materials
            .law(p.material[0] as usize, case.walls[0].material as usize);
        let NormalModel::Hertz { y_eff, .. } = law.normal else {
            panic!("{name} is not Hertz")
        };
        let (m, r, v) = (p.mass[0], p.radius[0], -p.velocity[0].z);
        let (overlap, _) = closed_form::hertz_elastic_peak(m, y_eff, r / 2.0, v);
        let duration = closed_form::hertz_elastic_duration(m, y_eff, r / 2.0, v);
        for (q, exact) in [
            (Quantity::MaxOverlap, overlap),
            (Quantity::ContactDuration, duration),
        ] {
            let measured = observe::value(q, &case, &yade).unwrap();
            let rel = (measured - exact).abs() / exact;
            assert!(
                rel <= 1e-4,
                "{name}: YADE {} {measured:e} vs {exact:e} (R = r/2): {rel:e}",
                q.name()
            );
        }
    }
}
