//! `gbpm bench` on a tiny case: every file is there with its columns and non-empty series,
//! the figures decode as PNG and parse as SVG, the summary's memory per particle is the
//! structures' own accounting, and false neighbours are zero for brute force and the same
//! for the two grid structures. Nothing here is timed.
//!
//! A `libtest-mimic` harness (`harness = false`): the bench runs LIGGGHTS and YADE when they
//! are on PATH, and the trial `bench_runs_<code>` is reported as ignored, with the reason,
//! when one is not; GBPM_REQUIRE_REFERENCE_CODES=1 (as in CI) makes it fail instead.

use crate::common;

use common::read_csv;
use gbpm::harness::bench::{self, BenchOptions, figures::FIGURES};
use gbpm::harness::compare::Code;
use gbpm::integrate::IntegratorKind;
use gbpm::neighbour::{NAMES, SearchKind};
use gbpm::run::build_simulation;
use libtest_mimic::{Arguments, Completion, Trial};
use std::collections::BTreeMap;
use std::path::Path;
use std::sync::OnceLock;

const SIZES: [usize; 2] = [40, 120];
const STEPS: u64 = 600;
const INTEGRATORS: [&str; 2] = ["gear5", "verlet"];
/// Thread counts; the reference codes run on as many ranks.
const THREADS: [usize; 2] = [1, 2];

/// The reference codes on PATH, which the bench runs.
fn codes() -> Vec<Code> {
    Code::ALL.into_iter().filter(Code::installed).collect()
}

/// The bench, run once for all tests of this file.
fn bench() -> &'static (tempfile::TempDir, bench::Bench) {
    static BENCH: OnceLock<(tempfile::TempDir, bench::Bench)> = OnceLock::new();
    BENCH.get_or_init(|| {
        let dir = tempfile::tempdir().unwrap();
        let options = BenchOptions {
            sizes: SIZES.to_vec(),
            searches: SearchKind::ALL.to_vec(),
            integrators: INTEGRATORS
                .map(|k| IntegratorKind::by_name(k).unwrap())
                .to_vec(),
            steps: Some(STEPS),
            brute_force_steps: None,
            against: codes(),
            threads: THREADS.to_vec(),
            trace_every: 100,
            rounds: 1,
            out: dir.path().to_path_buf(),
            exe: env!("CARGO_BIN_EXE_gbpm").into(),
        };
        let b = bench::run(&options, "test", |_, _, _| {}).unwrap();
        (dir, b)
    })
}

/// Every gbpm configuration: (structure, integrator, threads).
fn configs() -> impl Iterator<Item = (&'static str, &'static str, usize)> {
    NAMES.iter().flat_map(|s| {
        INTEGRATORS
            .iter()
            .flat_map(move |k| THREADS.iter().map(move |t| (*s, *k, *t)))
    })
}

fn every_file_has_its_columns_and_every_series_is_filled() {
    let (dir, b) = bench();
    let expect = [
        (
            "runs.csv",
            "code,particles,search,integrator,steps,dt_s,seed,threads,dir",
        ),
        (
            "speed.csv",
            "code,particles,search,integrator,threads,step,time_s,steps_per_s",
        ),
        (
            "false_neighbours.csv",
            "particles,search,integrator,threads,step,time_s,candidates,false_neighbours,\
             contacts",
        ),
        (
            "memory.csv",
            "particles,search,integrator,threads,step,time_s,search_bytes,rss_bytes",
        ),
        (
            "summary.csv",
            "code,particles,search,integrator,threads,steps,ns_per_particle_step,search_share,\
             false_neighbours,search_bytes_per_particle,particles_per_gb,time_over_liggghts,\
             time_over_yade,time_over_lammps,speedup,rounds,round_spread",
        ),
    ];
    for (file, columns) in expect {
        let (header, rows) = read_csv(&dir.path().join(file));
        assert_eq!(header.join(","), columns, "{file}");
        assert!(!rows.is_empty(), "{file} is empty");
    }
    let (_, speed) = read_csv(&dir.path().join("speed.csv"));
    for n in SIZES {
        for (s, k, t) in configs() {
            let series: Vec<f64> = speed
                .iter()
                .filter(|r| {
                    let config = (&r["search"][..], &r["integrator"][..], &r["threads"][..]);
                    r["code"] == "gbpm"
                        && r["particles"] == n.to_string()
                        && config == (s, k, &t.to_string()[..])
                })
                .map(|r| r["steps_per_s"].parse().unwrap())
                .collect();
            assert_eq!(series.len() as u64, STEPS / 100, "{n} {s} {k} {t}");
            assert!(
                series.iter().all(|v| v.is_finite() && *v > 0.0),
                "{n} {s} {k} {t}: {series:?}"
            );
        }
        for r in &b.references {
            assert!(r.wall_time_s > 0.0 && r.steps == STEPS, "{r:?}");
        }
    }
    let (_, summary) = read_csv(&dir.path().join("summary.csv"));
    let per_size = NAMES.len() * INTEGRATORS.len() + b.options.against.len();
    assert_eq!(summary.len(), SIZES.len() * THREADS.len() * per_size);
    // Each row's speed-up is its configuration's time on one thread over its own.
    for r in &summary {
        let speedup: f64 = r["speedup"].parse().unwrap();
        let (gbpm, one) = (r["code"] == "gbpm", r["threads"] == "1");
        assert!(speedup.is_finite() && speedup > 0.0, "{r:?}");
        assert!(!one || speedup == 1.0, "{r:?}");
        if gbpm && !one {
            let at_one = summary.iter().find(|o| {
                let same = ["code", "particles", "search", "integrator"];
                o["threads"] == "1" && same.iter().all(|k| o[*k] == r[*k])
            });
            let ns = |row: &BTreeMap<String, String>| -> f64 {
                row["ns_per_particle_step"].parse().unwrap()
            };
            let expected = ns(at_one.expect("the one-thread run")) / ns(r);
            assert!((speedup / expected - 1.0).abs() < 1e-12, "{r:?}");
        }
    }
    let md = std::fs::read_to_string(dir.path().join("summary.md")).unwrap();
    assert_eq!(md.matches("\n| ").count(), summary.len() + 1, "{md}");
}

fn figures_are_valid_png_and_svg() {
    let (dir, _) = bench();
    for stem in FIGURES {
        let png = image::open(dir.path().join(format!("{stem}.png"))).unwrap();
        assert!(png.width() >= 960 && png.height() == 640, "{stem}");
        let text = std::fs::read_to_string(dir.path().join(format!("{stem}.svg"))).unwrap();
        let doc = roxmltree::Document::parse(&text).unwrap();
        assert_eq!(doc.root_element().tag_name().name(), "svg", "{stem}");
        let lines = doc
            .descendants()
            .filter(|n| n.has_tag_name("polyline"))
            .count();
        assert!(lines >= NAMES.len(), "{stem}: {lines} polylines");
    }
}

fn bytes_per_particle_are_the_structures_own_accounting() {
    let (_, b) = bench();
    // Not `auto`: its memory depends on which structure won its timed trials (the loser is
    // left as it was), which two runs of the same scenario need not agree on.
    for g in b.gbpm.iter().filter(|g| g.search != SearchKind::Auto) {
        let mut s = bench::scenario(g.particles);
        s.run.search = g.search.name().into();
        s.run.integrator = g.integrator.name().into();
        let (mut sim, _) = build_simulation(&s).unwrap();
        for _ in 0..STEPS {
            sim.step().unwrap();
        }
        assert_eq!(
            g.summary.search_bytes,
            sim.search.heap_bytes(),
            "{} {}",
            g.particles,
            g.search
        );
        assert_eq!(
            g.search_bytes_per_particle(),
            sim.search.heap_bytes() as f64 / g.particles as f64
        );
    }
}

fn false_neighbours_are_zero_for_brute_force_and_equal_for_the_grids() {
    let (_, b) = bench();
    let series = |n: usize, s: &str| -> Vec<usize> {
        let g = b
            .gbpm
            .iter()
            .find(|g| g.particles == n && g.search.name() == s)
            .unwrap();
        g.trace.iter().map(|t| t.false_neighbours).collect()
    };
    for n in SIZES {
        assert!(series(n, "brute-force").iter().all(|&f| f == 0));
        let grid = series(n, "linked-cells");
        assert!(
            grid.iter().any(|&f| f > 0),
            "the grids return false neighbours"
        );
        assert_eq!(grid, series(n, "neighbourhood-grid"), "{n}");
    }
}

/// The bench ran `code` at every size on every count of ranks, for the steps asked, in a
/// measured wall time; LIGGGHTS and LAMMPS say in their logs that they ran on that many MPI
/// ranks.
fn bench_runs(code: Code) {
    let (dir, b) = bench();
    let runs: Vec<_> = b.references.iter().filter(|r| r.code == code).collect();
    let expected: Vec<_> = (SIZES.iter())
        .flat_map(|&n| THREADS.iter().map(move |&t| (n, t)))
        .collect();
    assert_eq!(
        runs.iter()
            .map(|r| (r.particles, r.ranks))
            .collect::<Vec<_>>(),
        expected,
        "{} runs",
        code.name()
    );
    for r in runs {
        assert!(r.wall_time_s > 0.0 && r.steps == STEPS, "{r:?}");
        let log = match code {
            Code::Liggghts => gbpm::harness::codes::liggghts::LOG,
            Code::Lammps => gbpm::harness::codes::lammps::LOG,
            Code::Yade => continue,
        };
        let run_dir = b.options.reference_dir(r.particles, code, r.ranks, 1);
        let text = std::fs::read_to_string(run_dir.join(log)).unwrap();
        let grid = format!("{} by 1 by 1 MPI processor grid", r.ranks);
        assert!(text.contains(&grid), "{}: no `{grid}`", run_dir.display());
    }
    let (_, summary) = read_csv(&dir.path().join("summary.csv"));
    let rows = summary.iter().filter(|r| r["code"] == code.name()).count();
    assert_eq!(rows, expected.len(), "{} rows in summary.csv", code.name());
}

/// A bench of three rounds keeps every round's run, each in its own directory, and reports
/// the median one: its row is that run's, its spread the rounds' own.
fn rounds_keep_every_run_and_report_the_median() {
    let dir = tempfile::tempdir().unwrap();
    let options = BenchOptions {
        sizes: vec![SIZES[0]],
        searches: vec![SearchKind::VerletListCells],
        integrators: vec![IntegratorKind::Verlet],
        steps: Some(STEPS),
        brute_force_steps: None,
        against: Vec::new(),
        threads: vec![1],
        trace_every: 100,
        rounds: 3,
        out: dir.path().to_path_buf(),
        exe: env!("CARGO_BIN_EXE_gbpm").into(),
    };
    let b = bench::run(&options, "test", |_, _, _| {}).unwrap();
    let runs = dir.path().join("runs");
    let dirs: Vec<_> = ["", "-round2", "-round3"]
        .iter()
        .map(|suffix| runs.join(format!("{}-verlet-list-cells{suffix}", SIZES[0])))
        .collect();
    let times: Vec<f64> = dirs
        .iter()
        .map(|dir| {
            let text = std::fs::read_to_string(dir.join("summary.json")).unwrap();
            let json: serde_json::Value = serde_json::from_str(&text).unwrap();
            json["ns_per_particle_step"].as_f64().unwrap()
        })
        .collect();
    let mut sorted = times.clone();
    sorted.sort_by(f64::total_cmp);
    let [g] = &b.gbpm[..] else {
        panic!("one configuration: {:?}", b.gbpm.len())
    };
    assert_eq!(g.rounds, times, "every round's time, in round order");
    assert_eq!(g.summary.ns_per_particle_step, Some(sorted[1]), "{times:?}");
    let median = times.iter().position(|&t| t == sorted[1]).unwrap();
    assert_eq!(g.dir, dirs[median], "{times:?}");
    let (_, runs_csv) = read_csv(&dir.path().join("runs.csv"));
    assert_eq!(runs_csv.len(), 1, "{runs_csv:?}");
    assert_eq!(runs_csv[0]["dir"], dirs[median].display().to_string());
    let (_, summary) = read_csv(&dir.path().join("summary.csv"));
    let [row] = &summary[..] else {
        panic!("one row: {summary:?}")
    };
    assert_eq!(row["rounds"], "3");
    let ns: f64 = row["ns_per_particle_step"].parse().unwrap();
    let spread: f64 = row["round_spread"].parse().unwrap();
    assert_eq!(ns, sorted[1]);
    assert!(
        (spread - (sorted[2] - sorted[0]) / sorted[1]).abs() < 1e-12,
        "{row:?}"
    );
}

/// Every configuration ends in the same state, byte for byte, on every thread count.
fn thread_counts_give_the_same_bits() {
    let (_, b) = bench();
    for g in &b.gbpm {
        assert_eq!(g.summary.threads, g.threads, "{}", g.dir.display());
        let one = b.one_thread(g).expect("the one-thread run");
        let state = |dir: &Path| std::fs::read(dir.join("state.csv")).unwrap();
        assert!(
            state(&g.dir) == state(&one.dir),
            "{}: {} threads",
            g.dir.display(),
            g.threads
        );
    }
}

/// Every trial of this module (`live/main.rs` runs them).
pub fn trials(args: &Arguments) -> Vec<Trial> {
    let run_ignored = args.ignored || args.include_ignored;
    let test = |name: &str, f: fn()| {
        Trial::test(name, move || {
            f();
            Ok(())
        })
    };
    let mut trials = vec![
        test(
            "every_file_has_its_columns_and_every_series_is_filled",
            every_file_has_its_columns_and_every_series_is_filled,
        ),
        test(
            "figures_are_valid_png_and_svg",
            figures_are_valid_png_and_svg,
        ),
        test(
            "rounds_keep_every_run_and_report_the_median",
            rounds_keep_every_run_and_report_the_median,
        ),
        test(
            "bytes_per_particle_are_the_structures_own_accounting",
            bytes_per_particle_are_the_structures_own_accounting,
        ),
        test(
            "false_neighbours_are_zero_for_brute_force_and_equal_for_the_grids",
            false_neighbours_are_zero_for_brute_force_and_equal_for_the_grids,
        ),
        test(
            "thread_counts_give_the_same_bits",
            thread_counts_give_the_same_bits,
        ),
    ];
    // A missing program: ignored with the reason, failed under GBPM_REQUIRE_REFERENCE_CODES=1,
    // run (and failed) by `--ignored`.
    for code in Code::ALL {
        let missing = !code.installed();
        let name = format!("bench_runs_{}", code.name());
        let trial = Trial::ignorable_test(name, move || {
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
            bench_runs(code);
            Ok(Completion::Completed)
        });
        trials.push(trial.with_ignored_flag(missing && args.ignored));
    }
    trials
}
