//! `gbpm bench --cases`: the speed of whole case files (a drum, a hopper) in gbpm beside the
//! reference codes on the same deck, with each code's split of its step, so that the cost of
//! the wall contacts shows: gbpm's `walls` phase beside LIGGGHTS's `Modify` (its mesh and wall
//! fixes). Particle-steps are counted step by step (a hopper's spheres come and go).

use crate::case::Case;
use crate::harness::compare::{self, Code};
use crate::{Error, Real, Result};
use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

/// One code's run of one case.
#[derive(Debug, Clone)]
pub struct CaseTiming {
    /// The case's name.
    pub case: String,
    /// `gbpm` or the reference code's name.
    pub code: String,
    /// Particle-steps run (the sum over steps of the spheres in the run).
    pub particle_steps: Real,
    /// Wall time of the stepping loop, s.
    pub wall_time_s: Real,
    /// The code's split of the loop, (phase, s).
    pub split: Vec<(String, Real)>,
}

impl CaseTiming {
    /// Wall nanoseconds per particle-step.
    pub fn ns_per_particle_step(&self) -> Real {
        self.wall_time_s * 1e9 / self.particle_steps.max(1.0)
    }
}

/// Runs `case` in gbpm (its own integrator and search) and in each code of `against`, into
/// `out/CASE/CODE`.
pub(crate) fn time_case(case: &Case, against: &[Code], out: &Path) -> Result<Vec<CaseTiming>> {
    let mut sim = case.simulation(case.integrator, case.search)?;
    let mut particle_steps = 0.0;
    let start = Instant::now();
    for _ in 0..case.steps {
        sim.step()?;
        particle_steps += sim.particles.len() as Real;
    }
    let wall_time_s = start.elapsed().as_secs_f64();
    let t = sim.phase_times;
    let mut timings = vec![CaseTiming {
        case: case.name.clone(),
        code: "gbpm".into(),
        particle_steps,
        wall_time_s,
        split: vec![
            ("integrate".into(), t.integrate_s),
            ("search".into(), t.search_s),
            ("narrow".into(), t.narrow_s),
            ("pairs".into(), t.force_s),
            ("walls".into(), t.walls_s),
            ("check".into(), t.check_s),
        ],
    }];
    for &code in against {
        let dir = out.join(case.folder_name()).join(code.name());
        let outputs = compare::run_reference(code, case, &dir)?;
        // The thermo rows' sphere counts (every dump) stand for the steps between them.
        let mean = compare::observe::mean_spheres(case, &outputs);
        let split = code.reference().time_split(&dir)?;
        timings.push(CaseTiming {
            case: case.name.clone(),
            code: code.name().into(),
            particle_steps: mean * case.steps as Real,
            wall_time_s: outputs.wall_time_s,
            split,
        });
    }
    Ok(timings)
}

/// The timings as a markdown table: per case and code, ns per particle-step, the ratio to
/// gbpm's, and each phase's share of the loop.
pub fn markdown(timings: &[CaseTiming]) -> String {
    let mut s = String::from(
        "| case | code | particle-steps | ns / particle-step | / gbpm | split of the loop |\n\
         |---|---|---|---|---|---|\n",
    );
    for t in timings {
        let gbpm = timings
            .iter()
            .find(|g| g.case == t.case && g.code == "gbpm")
            .map_or(Real::NAN, CaseTiming::ns_per_particle_step);
        let total: Real = t.split.iter().map(|(_, s)| s).sum::<Real>().max(1e-300);
        let split: Vec<String> = (t.split.iter())
            .map(|(name, s)| format!("{name} {:.0} %", 100.0 * s / total))
            .collect();
        let _ = writeln!(
            s,
            "| {} | {} | {:.3e} | {:.0} | {:.2} | {} |",
            t.case,
            t.code,
            t.particle_steps,
            t.ns_per_particle_step(),
            t.ns_per_particle_step() / gbpm,
            split.join(", ")
        );
    }
    s
}

/// Times every case of `names` (shipped names or files) against `against`; writes
/// `out/cases.md` and returns the timings.
pub fn run(
    names: &[String],
    against: &[Code],
    threads: usize,
    out: &Path,
) -> Result<Vec<CaseTiming>> {
    let mut all = Vec::new();
    for name in names {
        let path = compare::suite::find(name)?;
        let mut cases = crate::case::load(&path)?;
        if cases.len() != 1 {
            return Err(Error::field(
                "--cases",
                format!(
                    "{name}: a case with a sweep ({} points); give one point",
                    cases.len()
                ),
            ));
        }
        let case = cases.remove(0);
        let timed = crate::parallel::run_in_pool(threads, || time_case(&case, against, out))?;
        all.extend(timed);
    }
    std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
    let path = out.join("cases.md");
    std::fs::write(&path, markdown(&all)).map_err(|e| Error::io(&path, e))?;
    Ok(all)
}
