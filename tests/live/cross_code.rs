//! gbpm against the real LIGGGHTS and YADE on every validation case (SPEC section 5), each
//! compared on what is physically meaningful for it (see `gbpm::harness::compare`):
//! - collisions of one or two bodies: exact trajectories. gbpm-verlet is LIGGGHTS's scheme and
//!   law, so they must agree to 1e-9 (measured: 0 to 3e-16); YADE is leapfrog with its own
//!   tangential conventions, bound 1e-6 (measured 1e-14 head-on, 3e-7 oblique), and against a
//!   wall its lever arm r - delta bounds the tangential difference by delta_max / 2R;
//! - the cluster: identical contact sets at every dump against LIGGGHTS; the chaos horizon is
//!   reported;
//! - sand fills: statistics (bed height, packing, coordination, kinetic-energy decay), because
//!   granular flow is chaotic; tolerances from each fill's own seed spread
//!   (reference/seed-spread-706, reference/seed-spread-4060).
//!
//! A `libtest-mimic` harness (`harness = false`): each comparison is two trials, `(live)`,
//! which runs the program in a temporary folder, and `(recorded)`, which compares with the
//! outputs recorded under reference/<code>/<case>/. When a program is not on PATH its live
//! trials are reported as ignored, with the reason (`... ignored (liggghts not installed)`);
//! GBPM_REQUIRE_REFERENCE_CODES=1 (as in CI) makes them fail instead, and `--ignored` runs
//! them (to fail on the missing program). The table of each comparison is printed with
//! `--nocapture` and in the message of a failure.

use gbpm::case::Case;
use gbpm::harness::codes::Outputs;
use gbpm::harness::compare::{self, Code, suite};
use gbpm::integrate::IntegratorKind;
use gbpm::neighbour::SearchKind;
use libtest_mimic::{Arguments, Completion, Trial};
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::sync::{Arc, Mutex, OnceLock};

/// The validation cases recorded for both codes, each a file under cases/.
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

/// Where a trial takes the reference code's outputs from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Source {
    /// The program, run now in a temporary folder.
    Live,
    /// The outputs recorded under reference/<code>/<case>/.
    Recorded,
}

impl Source {
    fn name(self) -> &'static str {
        match self {
            Source::Live => "live",
            Source::Recorded => "recorded",
        }
    }
}

/// The reference code's outputs for `case` from `source`.
fn reference(code: Code, case: &Case, source: Source) -> Outputs {
    match source {
        Source::Live => {
            let dir = tempfile::tempdir().unwrap();
            compare::run_reference(code, case, dir.path()).unwrap()
        }
        Source::Recorded => compare::load_reference(code, case, &recorded(code, case)).unwrap(),
    }
}

/// gbpm's outputs for the case file `name` (verlet, neighbourhood grid), run once for all
/// the trials that compare with it: gbpm's runs are bitwise reproducible.
fn gbpm_outputs(name: &str) -> Arc<OnceLock<Outputs>> {
    static RUNS: Mutex<BTreeMap<String, Arc<OnceLock<Outputs>>>> = Mutex::new(BTreeMap::new());
    let run = RUNS.lock().unwrap().entry(name.into()).or_default().clone();
    run.get_or_init(|| {
        compare::run_gbpm(
            &case(name),
            IntegratorKind::Verlet,
            SearchKind::NeighbourhoodGrid,
        )
        .unwrap()
    });
    run
}

fn check(code: Code, name: &str, source: Source, print: bool) {
    let case = case(name);
    let ours = gbpm_outputs(name);
    let ours = ours.get().unwrap();
    let theirs = reference(code, &case, source);
    let mut metrics = compare::compare(&case, code, ours, &theirs).unwrap();
    metrics.extend(compare::closed_forms(&case, ours, &[(code, &theirs)]).unwrap());
    let rows: Vec<suite::Row> = (metrics.iter().cloned())
        .map(|metric| suite::Row {
            run: case.name.clone(),
            point: Vec::new(),
            metric,
        })
        .collect();
    let table = format!(
        "{name} against {} ({}):\n{}",
        code.name(),
        source.name(),
        suite::table(&rows)
    );
    if print {
        println!("{table}");
    }
    assert!(!metrics.is_empty());
    for m in &metrics {
        assert!(
            m.pass(),
            "{name} against {}: {} = {:e}, tolerance {:?}\n{table}",
            code.name(),
            m.metric,
            m.rel_error,
            m.tolerance
        );
    }
}

/// The comparisons of the validation cases: code, case file, and whether it runs live too.
const CHECKS: [(Code, &str, bool); 49] = [
    // The 4060 fill takes minutes in YADE: recorded only here, live through `gbpm compare`.
    (Code::Liggghts, "sandfill-4060", false),
    (Code::Yade, "sandfill-4060", false),
    (Code::Liggghts, "sandfill-706", true),
    (Code::Yade, "sandfill-706", true),
    (Code::Liggghts, "cluster", true),
    (Code::Yade, "cluster", true),
    (Code::Liggghts, "two-sphere", true),
    (Code::Yade, "two-sphere", true),
    (Code::Liggghts, "two-sphere-oblique", true),
    (Code::Yade, "two-sphere-oblique", true),
    (Code::Liggghts, "sphere-wall", true),
    (Code::Yade, "sphere-wall", true),
    (Code::Liggghts, "sphere-wall-oblique", true),
    (Code::Yade, "sphere-wall-oblique", true),
    (Code::Liggghts, "two-sphere-hertz", true),
    (Code::Yade, "two-sphere-hertz", true),
    // Two materials in one Hertz contact: the moduli's mixing and the scalar path of a
    // table of laws, against LIGGGHTS (YADE mixes G differently: reported in the file).
    (Code::Liggghts, "two-materials", true),
    // A cylinder (LIGGGHTS's primitive; YADE has none) and mesh walls on a face, an edge and
    // a vertex (one contact each in LIGGGHTS's `fix mesh/surface`; YADE's facets push once
    // per facet: its edge and vertex rows are reported).
    (Code::Liggghts, "sphere-cylinder", true),
    // A moving wall: a rising, sliding plate (LIGGGHTS: a square mesh and `fix move/mesh`).
    (Code::Liggghts, "sphere-moving-plate", true),
    // A turning mesh: a triangulated turntable (`fix move/mesh rotate`; YADE's
    // RotationEngine on facets, reported: its tangential conventions, see two-sphere-oblique).
    (Code::Liggghts, "sphere-turntable", true),
    (Code::Yade, "sphere-turntable", true),
    (Code::Liggghts, "sphere-mesh-face", true),
    (Code::Yade, "sphere-mesh-face", true),
    (Code::Liggghts, "sphere-mesh-edge", true),
    (Code::Yade, "sphere-mesh-edge", true),
    (Code::Liggghts, "sphere-mesh-vertex", true),
    (Code::Yade, "sphere-mesh-vertex", true),
    // Rolling over a convex crease: reported only (LIGGGHTS's ghost edge contact; the case
    // file says why); the data must still be sound.
    (Code::Liggghts, "sphere-mesh-roll", true),
    (Code::Yade, "sphere-mesh-roll", true),
    // The 4060 fill in a box periodic along x and y (LIGGGHTS `boundary p p f`; YADE's
    // periodic cell is not written): statistics within the fill's own seed spread.
    (Code::Liggghts, "periodic-box", true),
    // A turning drum's dynamic angle of repose (a mesh turned by `fix move/mesh rotate` and
    // by YADE's RotationEngine), within the drum's seed spread. YADE takes 12 minutes on the
    // full drum: recorded only there, live on the shortened drum (1000 spheres, 0.8 s).
    (Code::Liggghts, "rotating-drum", true),
    (Code::Yade, "rotating-drum", false),
    (Code::Yade, "rotating-drum-short", true),
    // Insertion and an outlet: a conical hopper and a flat silo filled by `fix
    // insert/rate/region` (YADE: a BoxFactory, a DomainLimiter) and discharging, the steady
    // discharge rate within the hopper's seed spread; Beverloo's correlation reported
    // (docs/flow.md). YADE's full hopper is recorded only (minutes a run), its shortened one
    // (1500 spheres, 0.5 s) live.
    (Code::Liggghts, "hopper", true),
    (Code::Liggghts, "silo", true),
    (Code::Yade, "hopper", false),
    (Code::Yade, "hopper-short", true),
    // LAMMPS's `pair_style granular`: every case without a mesh wall or an insertion (it has
    // no mesh walls; gbpm writes no LAMMPS insertion). Bitwise where the laws are the same
    // (head-on Hooke); elsewhere its lever arms (r in a pair's surface velocity and against
    // a wall) bound the difference (see src/harness/codes/lammps.rs, docs/lammps.md).
    (Code::Lammps, "sandfill-4060", true),
    (Code::Lammps, "sandfill-706", true),
    (Code::Lammps, "cluster", true),
    (Code::Lammps, "two-sphere", true),
    (Code::Lammps, "two-sphere-oblique", true),
    (Code::Lammps, "sphere-wall", true),
    (Code::Lammps, "sphere-wall-oblique", true),
    (Code::Lammps, "two-sphere-hertz", true),
    (Code::Lammps, "two-materials", true),
    (Code::Lammps, "sphere-cylinder", true),
    (Code::Lammps, "sphere-moving-plate", true),
    (Code::Lammps, "periodic-box", true),
];

/// The trial `name (source)`, comparing with `code`'s outputs from `source`. A live trial
/// whose program is not on PATH is ignored at run time with the reason, unless
/// GBPM_REQUIRE_REFERENCE_CODES=1 (then it fails) or the run asked for ignored trials
/// (`--ignored`, `--include-ignored`: then it runs, and fails on the missing program).
fn trial(
    args: &Arguments,
    name: &str,
    code: Code,
    source: Source,
    test: impl FnOnce(Source) + Send + 'static,
) -> Trial {
    let missing = source == Source::Live && !code.installed();
    let run_ignored = args.ignored || args.include_ignored;
    Trial::ignorable_test(format!("{name} ({})", source.name()), move || {
        if missing && !run_ignored {
            if std::env::var("GBPM_REQUIRE_REFERENCE_CODES").is_ok_and(|v| v == "1") {
                return Err(format!(
                    "{} is not installed and GBPM_REQUIRE_REFERENCE_CODES=1",
                    code.name()
                )
                .into());
            }
            return Ok(Completion::ignored_with(format!(
                "{} not installed",
                code.name()
            )));
        }
        test(source);
        Ok(Completion::Completed)
    })
    .with_ignored_flag(missing && args.ignored)
}

/// Every trial of this module (`live/main.rs` runs them).
pub fn trials(args: &Arguments) -> Vec<Trial> {
    let print = args.nocapture;
    let mut trials = Vec::new();
    // The long ones first, so that the two cores finish together.
    for source in [Source::Live, Source::Recorded] {
        trials.push(trial(
            args,
            "chung_ooi_against_liggghts",
            Code::Liggghts,
            source,
            chung_ooi_against_liggghts,
        ));
        trials.push(trial(
            args,
            "chung_ooi_against_lammps",
            Code::Lammps,
            source,
            chung_ooi_against_lammps,
        ));
    }
    for (code, name, live) in CHECKS {
        for source in [Source::Live, Source::Recorded] {
            if source == Source::Live && !live {
                continue;
            }
            let id = format!("{}/{name}", code.name());
            trials.push(trial(args, &id, code, source, move |source| {
                check(code, name, source, print)
            }));
        }
    }
    for source in [Source::Live, Source::Recorded] {
        trials.push(trial(
            args,
            "lammps_conventions_reproduce_lammps",
            Code::Lammps,
            source,
            lammps_conventions_reproduce_lammps,
        ));
        if source == Source::Recorded {
            trials.push(Trial::test(
                "classic_lammps_deck_refuses_two_materials",
                || {
                    classic_lammps_deck_refuses_two_materials();
                    Ok(())
                },
            ));
        }
        if source == Source::Live {
            trials.push(trial(
                args,
                "classic_lammps_against_gbpm",
                Code::Lammps,
                source,
                classic_lammps_against_gbpm,
            ));
        }
        trials.push(trial(
            args,
            "tangential_law_branches_against_liggghts",
            Code::Liggghts,
            source,
            tangential_law_branches_against_liggghts,
        ));
        trials.push(trial(
            args,
            "gear5_minus_liggghts_verlet_shrinks_first_order_in_dt",
            Code::Liggghts,
            source,
            gear5_minus_liggghts_verlet_shrinks_first_order_in_dt,
        ));
        trials.push(trial(
            args,
            "yade_hertz_against_a_wall_takes_half_the_radius",
            Code::Yade,
            source,
            yade_hertz_against_a_wall_takes_half_the_radius,
        ));
    }
    trials.push(Trial::test(
        "recorded_references_carry_their_provenance",
        || {
            recorded_references_carry_their_provenance();
            Ok(())
        },
    ));
    trials.push(Trial::test(
        "recorded_decks_are_the_decks_written_today",
        || {
            recorded_decks_are_the_decks_written_today();
            Ok(())
        },
    ));
    trials
}

/// Points TMPDIR (read before any trial starts) at a fresh folder where Open MPI's shared
/// session directory, `ompi.HOST.UID`, is a file. Two runs that share that directory race
/// each other's clean-up (open-mpi/ompi#3818: LIGGGHTS exited 1 once in CI), so a live run
/// of LIGGGHTS or LAMMPS must keep its own; one that used the shared one fails here.
pub fn block_shared_mpi_session_dir() -> tempfile::TempDir {
    let dir = tempfile::Builder::new()
        .prefix("gbpm-cross-code")
        .tempdir()
        .unwrap();
    let mut name = [0u8; 256];
    // SAFETY: gethostname writes at most the buffer's length; getuid has no preconditions.
    let (named, uid) = unsafe {
        (
            libc::gethostname(name.as_mut_ptr().cast(), name.len()),
            libc::getuid(),
        )
    };
    assert_eq!(named, 0, "gethostname failed");
    let host = std::ffi::CStr::from_bytes_until_nul(&name)
        .unwrap()
        .to_str()
        .unwrap();
    let short = host.split('.').next().unwrap();
    for name in [host, short] {
        std::fs::write(dir.path().join(format!("ompi.{name}.{uid}")), "").unwrap();
    }
    // SAFETY: no other thread runs yet.
    unsafe { std::env::set_var("TMPDIR", dir.path()) };
    dir
}

fn recorded_references_carry_their_provenance() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("reference");
    let mut seen = 0;
    for code in Code::ALL {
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
                field("command:").starts_with(code.executable()),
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

fn gear5_minus_liggghts_verlet_shrinks_first_order_in_dt(source: Source) {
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
            let gear =
                compare::run_gbpm(&case, IntegratorKind::Gear5, SearchKind::BruteForce).unwrap();
            let verlet = reference(Code::Liggghts, &case, source);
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
fn recorded_decks_are_the_decks_written_today() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("reference");
    let mut checked = 0;
    for code in Code::ALL {
        let files: &[&str] = match code {
            Code::Liggghts | Code::Lammps => &["deck.in", "data.lmp"],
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
            // The meshes a deck reads are part of it.
            let meshes: Vec<String> = (0..case.walls.len())
                .map(|k| format!("mesh{k}.stl"))
                .filter(|f| dir.path().join(f).is_file())
                .collect();
            let files = files
                .iter()
                .copied()
                .chain(meshes.iter().map(|s| s.as_str()));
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

/// Every point of each case file `names` against `code` (live, or recorded): every row the
/// files bound must pass; returns the number of tested rows.
fn against(code: Code, names: &[String], source: Source) -> usize {
    let mut tested = 0;
    for name in names {
        let cases = gbpm::case::load(&suite::find(name).unwrap()).unwrap();
        let dir = tempfile::tempdir().unwrap();
        let rows = suite::run(&cases, &[code], dir.path(), None, None, &|code, case, _| {
            Ok(reference(code, case, source))
        })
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
/// live, and recorded (reference/liggghts/chung-ooi-*).
fn chung_ooi_against_liggghts(source: Source) {
    let tested = against(Code::Liggghts, &chung_ooi_files(), source);
    assert!(tested >= 650, "only {tested} rows tested");
}

/// The 15 Chung & Ooi case files.
fn chung_ooi_files() -> Vec<String> {
    let names: Vec<String> = suite::list()
        .into_iter()
        .filter(|n| n.starts_with("chung-ooi/"))
        .collect();
    assert_eq!(names.len(), 15, "{names:?}");
    names
}

/// Every Chung & Ooi file against LAMMPS's `pair_style granular` (`hertz`, `mindlin`, Tsuji
/// damping set to LIGGGHTS's): the normal quantities to rounding, the tangential ones within
/// the lever arm's delta_max / 2R (LAMMPS's r against a wall, gbpm's r - delta/2); live, and
/// recorded (reference/lammps/chung-ooi-*).
fn chung_ooi_against_lammps(source: Source) {
    // 315 rows: the sticking rows are reported (see the files), the rest tested.
    let tested = against(Code::Lammps, &chung_ooi_files(), source);
    assert!(tested >= 315, "only {tested} rows tested");
}

/// With LAMMPS's conventions (`[model] conventions = "lammps"`: its lever arms, its spring
/// frame, its Coulomb cap on spring and damping), gbpm follows LAMMPS to round-off on every
/// case LAMMPS runs term by term: pairs and walls, planes, a cylinder and a moving plate, Hooke
/// and Hertz, every tangential branch, two materials (measured <= 1e-15); the cluster's
/// contact sets are the same at every dump. This holds each line of the LAMMPS deck to its
/// meaning: a wrong coefficient, lever or wall in the deck fails here, where the default
/// conventions' bounds (delta_max / 2R) are loose.
fn lammps_conventions_reproduce_lammps(source: Source) {
    use gbpm::contact::Conventions;
    let mut tested = 0;
    for name in LAMMPS_TERM_BY_TERM {
        for mut case in gbpm::case::load(&suite::find(name).unwrap()).unwrap() {
            let theirs = reference(Code::Lammps, &case, source);
            case.materials.conventions = Conventions::Lammps;
            let ours =
                compare::run_gbpm(&case, IntegratorKind::Verlet, SearchKind::NeighbourhoodGrid)
                    .unwrap();
            for m in compare::compare(&case, Code::Lammps, &ours, &theirs).unwrap() {
                let quantity = m.metric.split(" vs ").next().unwrap();
                let bound = match quantity {
                    // The cluster's reported rows: the horizon is the run's length.
                    "chaos-horizon" | "max-position-difference" => continue,
                    "contact-sets" => 0.0,
                    _ => 1e-12,
                };
                assert!(
                    m.rel_error <= bound,
                    "{} with LAMMPS's conventions: {} = {:e} (bound {bound:e})",
                    case.name,
                    m.metric,
                    m.rel_error
                );
                tested += 1;
            }
        }
    }
    assert!(tested >= 300, "only {tested} rows tested");
}

/// LAMMPS's classic `gran/hooke/history` deck, the bench's yardstick, against gbpm: head-on
/// impacts of spheres and on a wall to 1e-12 (its dampings are per unit effective mass, m/2
/// for a pair and m for a wall: a wrong m_eff fails here); oblique impacts, a cylinder and a
/// moving plate within the case files' LAMMPS bounds (delta_max / 2R: its lever arms are
/// LAMMPS's, and it adds the spring's increment before it projects, unlike `granular`).
/// Only rows with a bound count. Not `hooke-damped-oblique`: its LAMMPS rows are reported,
/// not bounded, so the classic tangential damping (dampflag 1) is not tested here.
/// Live only: the classic deck is a speed yardstick, not recorded.
fn classic_lammps_against_gbpm(_: Source) {
    let mut tested = 0;
    let head_on = ["two-sphere", "sphere-wall"];
    let oblique = [
        "two-sphere-oblique",
        "sphere-wall-oblique",
        "sphere-cylinder",
        "sphere-moving-plate",
    ];
    for name in head_on.into_iter().chain(oblique) {
        for mut case in gbpm::case::load(&suite::find(name).unwrap()).unwrap() {
            case.classic_lammps = true;
            let theirs = reference(Code::Lammps, &case, Source::Live);
            let ours =
                compare::run_gbpm(&case, IntegratorKind::Verlet, SearchKind::NeighbourhoodGrid)
                    .unwrap();
            for m in compare::compare(&case, Code::Lammps, &ours, &theirs).unwrap() {
                let pass = match head_on.contains(&name) {
                    true => m.rel_error <= 1e-12,
                    false if m.tolerance.is_none() => continue,
                    false => m.pass(),
                };
                assert!(
                    pass,
                    "{}, classic LAMMPS deck: {} = {:e} (tolerance {:?}, head-on 1e-12)",
                    case.name, m.metric, m.rel_error, m.tolerance
                );
                tested += 1;
            }
        }
    }
    assert!(tested >= 25, "only {tested} rows tested");
}

/// The classic deck refuses two materials (so two masses): one set of per-mass dampings
/// cannot hold them. Needs no LAMMPS.
fn classic_lammps_deck_refuses_two_materials() {
    let dir = tempfile::tempdir().unwrap();
    let mut case = gbpm::case::load(&suite::find("two-materials").unwrap()).unwrap()[0].clone();
    case.classic_lammps = true;
    let refused = compare::write_deck(Code::Lammps, &case, dir.path()).unwrap_err();
    assert!(
        matches!(refused, gbpm::Error::NotExpressible { .. }),
        "{refused}"
    );
    assert!(
        refused.to_string().contains("differ in material or mass"),
        "{refused}"
    );
}

/// The cases LAMMPS runs with the law gbpm has under LAMMPS's conventions. Chung & Ooi's
/// tests 7 and 8 are left out: their sticking residues (a final spin 2e-2 of the initial) carry
/// round-off relative to themselves to 2e-11.
const LAMMPS_TERM_BY_TERM: [&str; 14] = [
    "two-sphere-oblique",
    "sphere-wall-oblique",
    "two-materials",
    "sphere-cylinder",
    "sphere-moving-plate",
    "cluster",
    "hooke-damped-oblique",
    "hertz-oblique",
    "hertz-oblique-damped",
    "chung-ooi/test1",
    "chung-ooi/test4",
    "chung-ooi/test5",
    "chung-ooi/test6",
    "chung-ooi/test7-sliding",
];

/// Every branch of the tangential law against LIGGGHTS: Hooke with tangential damping
/// (gamma_t > 0), Hertz with tangential damping on and off, each over impacts that stick and
/// that slide; trajectories to 1e-9 (measured <= 4e-16). A sign flip of the tangential damping
/// or a wrong Hertz kt fails here.
fn tangential_law_branches_against_liggghts(source: Source) {
    let names = [
        "hooke-damped-oblique",
        "hertz-oblique",
        "hertz-oblique-damped",
    ]
    .map(String::from);
    let tested = against(Code::Liggghts, &names, source);
    assert!(tested >= 48, "only {tested} rows tested");
}

/// YADE's Hertz against a wall takes half the sphere's radius: `Ig2_Wall_Sphere_ScGeom` gives
/// the wall the sphere's radius, and `Ip2_FrictMat_FrictMat_MindlinPhys` combines the two as
/// R = r r / (r + r) = r / 2, where LIGGGHTS and gbpm use R = r. The Chung & Ooi test 2 runs in
/// YADE must then meet the elastic Hertz closed form with r / 2 (overlap x 2^(1/5), duration
/// x 2^(1/5)) to the bound gbpm meets with r, 1e-4: this holds YADE's script to its known
/// convention, and the YADE rows of sphere-wall Hertz cases are reported, not tested.
fn yade_hertz_against_a_wall_takes_half_the_radius(source: Source) {
    use gbpm::contact::{NormalModel, closed_form};
    use gbpm::harness::compare::observe::{self, Quantity};
    for name in ["chung-ooi/test2", "chung-ooi/test2-mg"] {
        let case = case(name);
        let yade = reference(Code::Yade, &case, source);
        let p = &case.particles;
        let law = case
            .materials
            .law(p.material[0] as usize, case.walls[0].material as usize);
        let NormalModel::Hertz(gbpm::contact::model::Hertz { y_eff, .. }) = law.normal else {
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
