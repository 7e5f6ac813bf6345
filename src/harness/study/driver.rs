//! The whole study: every case swept over the time step for every variant, the stability
//! limits, the gas runs and the costs, gathered into one [`Study`].

use super::cost::{self, Cost, CostOptions};
use super::problems::{
    self, FrictionalImpact, Gas, GasRun, HertzSqueeze, SpringDashpotCollision, StartUp, VARIANTS,
    Variant,
};
use super::sweep::{self, Point};
use crate::{Real, Result};

/// Size of the study.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StudyOptions {
    /// Finest sweep point, steps per contact time.
    pub n_max: Real,
    /// Sweep points per factor two in dt.
    pub per_octave: usize,
    /// Contact onsets per step size in the collision cases (the worst is reported).
    pub phases: usize,
    /// Gas: spheres per lattice side (side^3 spheres).
    pub gas_side: usize,
    /// Gas: steps per run.
    pub gas_steps: u64,
    /// Gas: steps between energy samples.
    pub gas_every: u64,
    /// Gas time step, s.
    pub gas_dt: Real,
    /// A second, finer gas time step, s (same number of steps), to see how drift scales.
    pub gas_fine_dt: Option<Real>,
    /// Cost measurement.
    pub cost: CostOptions,
}

impl StudyOptions {
    /// The full study (`gbpm integrators`).
    pub fn full() -> Self {
        StudyOptions {
            n_max: 2000.0,
            per_octave: 4,
            phases: 8,
            gas_side: 7,
            gas_steps: 100_000,
            gas_every: 100,
            gas_dt: 1e-5,
            gas_fine_dt: Some(5e-6),
            cost: CostOptions {
                particles: 706,
                steps: 400,
                integrator_steps: 20_000,
                rounds: 3,
            },
        }
    }

    /// The quick study (`--quick`, and the regression tests).
    pub fn quick() -> Self {
        StudyOptions {
            n_max: 1000.0,
            per_octave: 2,
            phases: 4,
            gas_side: 5,
            gas_steps: 20_000,
            gas_every: 50,
            gas_dt: 1e-5,
            gas_fine_dt: None,
            cost: CostOptions {
                particles: 706,
                steps: 100,
                integrator_steps: 5_000,
                rounds: 2,
            },
        }
    }
}

/// One variant's sweep of one case: rows of (n = t_c / dt, metric values).
#[derive(Debug, Clone)]
pub struct VariantSweep {
    /// The variant.
    pub variant: Variant,
    /// (n, one value per metric); a failed run has infinite values.
    pub rows: Vec<(Real, Vec<Real>)>,
    /// Observed order of each metric over the case's fit window (`None`: too few points).
    pub orders: Vec<Option<Real>>,
}

impl VariantSweep {
    /// The sweep points of metric `k`.
    pub fn points(&self, k: usize) -> Vec<Point> {
        self.rows
            .iter()
            .map(|(n, m)| Point { n: *n, error: m[k] })
            .collect()
    }
}

/// A case swept over dt for every variant.
#[derive(Debug, Clone)]
pub struct CaseSweep {
    /// File stem, e.g. `oscillator`.
    pub name: &'static str,
    /// What the case is, for the report.
    pub title: &'static str,
    /// Names of the error metrics (CSV columns); the first is the headline.
    pub metrics: Vec<&'static str>,
    /// The case's contact time t_c, s (n = t_c / dt).
    pub t_c: Real,
    /// Fit window of the observed order, in n.
    pub fit: (Real, Real),
    /// One sweep per variant.
    pub variants: Vec<VariantSweep>,
}

/// Everything the study measured.
#[derive(Debug, Clone)]
pub struct Study {
    /// Whether this is the quick study.
    pub quick: bool,
    /// The options used.
    pub options: StudyOptions,
    /// The variants, in the order of every per-variant vector.
    pub variants: Vec<Variant>,
    /// Largest stable omega dt of each variant on the undamped oscillator.
    pub omega_dt_max: Vec<Real>,
    /// rho - 1, rho the spectral radius of one oscillator step, at n = 16 (the sand fill's
    /// dt / t_c) and n = 50, per variant: > 0 means energy grows at every step.
    pub rho_minus_one: Vec<(Real, Real)>,
    /// The swept cases.
    pub cases: Vec<CaseSweep>,
    /// The gas run of each variant.
    pub gas: Vec<GasRun>,
    /// The gas run of each variant at the finer dt (empty without one).
    pub gas_fine: Vec<GasRun>,
    /// Cost of each variant.
    pub cost: Vec<Cost>,
}

/// Round-off floor below which errors are left out of order fits.
const FLOOR: Real = 1e-12;

/// Fills `c.variants` by running `run(variant, n)` over the grid, down to each variant's
/// stability limit, and fits the orders.
fn sweep_case(
    mut c: CaseSweep,
    grid: &[Real],
    limits: &[Real],
    mut run: impl FnMut(Variant, Real) -> Vec<Real>,
) -> CaseSweep {
    let k = c.metrics.len();
    let fit = c.fit;
    c.variants = VARIANTS
        .iter()
        .zip(limits)
        .map(|(&v, &n_limit)| {
            let points = sweep::sweep(grid, n_limit, |n| n);
            let rows: Vec<(Real, Vec<Real>)> = points.iter().map(|p| (p.n, run(v, p.n))).collect();
            let mut s = VariantSweep {
                variant: v,
                rows,
                orders: vec![],
            };
            s.orders = (0..k)
                .map(|m| sweep::observed_order(&s.points(m), fit.0, fit.1, FLOOR))
                .collect();
            s
        })
        .collect();
    c
}

fn spec(
    name: &'static str,
    title: &'static str,
    metrics: Vec<&'static str>,
    t_c: Real,
    fit: (Real, Real),
) -> CaseSweep {
    CaseSweep {
        name,
        title,
        metrics,
        t_c,
        fit,
        variants: vec![],
    }
}

/// The oscillator case with the given start-up.
pub fn oscillator_case(grid: &[Real], limits: &[Real], start: StartUp) -> CaseSweep {
    let (name, title) = match start {
        StartUp::Chapter => (
            "oscillator",
            "undamped oscillator, chapter start-up (higher derivatives zero): phase-space error at t = 10 / omega",
        ),
        StartUp::Exact => (
            "oscillator-exact-start",
            "undamped oscillator, exact start-up derivatives: phase-space error at t = 10 / omega",
        ),
    };
    sweep_case(
        spec(
            name,
            title,
            vec!["phase_error"],
            std::f64::consts::PI,
            (100.0, 400.0),
        ),
        grid,
        limits,
        |v, n| vec![problems::oscillator_error(v, n, start)],
    )
}

/// The Hertz squeeze case.
pub fn hertz_case(grid: &[Real], limits: &[Real]) -> CaseSweep {
    let h = HertzSqueeze::new();
    sweep_case(
        spec(
            "hertz",
            "long Hertzian contact (sphere squeezed between two plates, elastic): max relative energy error over 10 t_c",
            vec!["energy_error"],
            h.t_c,
            (50.0, 400.0),
        ),
        grid,
        limits,
        |v, n| vec![h.energy_error(v, n)],
    )
}

/// The spring-dashpot binary collision, with or without limitForce.
pub fn collision_case(
    grid: &[Real],
    limits: &[Real],
    limit_force: bool,
    phases: usize,
) -> CaseSweep {
    let c = SpringDashpotCollision::new(limit_force);
    let (name, title) = if limit_force {
        (
            "collision",
            "binary collision, linear spring-dashpot with limitForce (e = 0.551): relative errors, worst over contact onsets",
        )
    } else {
        (
            "collision-nolimit",
            "binary collision, linear spring-dashpot without limitForce (e = 0.501): relative errors, worst over contact onsets",
        )
    };
    sweep_case(
        spec(
            name,
            title,
            vec!["restitution_error", "contact_time_error"],
            c.t_c,
            (50.0, 2000.0),
        ),
        grid,
        limits,
        |v, n| match c.errors(v, n, phases) {
            Some(e) => vec![e.restitution, e.contact_time],
            None => vec![Real::INFINITY; 2],
        },
    )
}

/// The oblique frictional wall impact.
pub fn impact_case(grid: &[Real], limits: &[Real], phases: usize) -> CaseSweep {
    let c = FrictionalImpact::new();
    sweep_case(
        spec(
            "wall-impact",
            "sphere-wall impact with friction and spin (sliding throughout): errors of d omega, dv_t, e_n, worst over contact onsets",
            vec!["spin_error", "tangential_error", "normal_restitution_error"],
            c.t_c,
            (50.0, 2000.0),
        ),
        grid,
        limits,
        |v, n| match c.errors(v, n, phases) {
            Some(e) => vec![e.spin, e.tangential, e.normal_restitution],
            None => vec![Real::INFINITY; 3],
        },
    )
}

/// Runs the whole study on one thread. `progress` is told what is being done.
pub fn run(quick: bool, progress: impl FnMut(&str) + Send) -> Result<Study> {
    // One thread: the study's costs are per-core costs, and its small systems would only
    // measure the threads' hand-offs.
    run_on(1, quick, progress)
}

/// Runs the whole study on `threads` threads (the same results; only the costs change).
pub fn run_on(threads: usize, quick: bool, progress: impl FnMut(&str) + Send) -> Result<Study> {
    crate::parallel::run_in_pool(threads.max(1), || run_in_pool(quick, progress))
}

fn run_in_pool(quick: bool, mut progress: impl FnMut(&str)) -> Result<Study> {
    let options = if quick {
        StudyOptions::quick()
    } else {
        StudyOptions::full()
    };
    let variants = VARIANTS.to_vec();
    progress("stability limits");
    let omega_dt_max: Vec<Real> = variants
        .iter()
        .map(|&v| sweep::stability_limit(v))
        .collect();
    let limits: Vec<Real> = omega_dt_max
        .iter()
        .map(|&w| sweep::min_steps_per_contact(w))
        .collect();
    let rho_minus_one = variants
        .iter()
        .map(|&v| {
            let pi = std::f64::consts::PI;
            (
                sweep::amplification(v, pi / 16.0) - 1.0,
                sweep::amplification(v, pi / 50.0) - 1.0,
            )
        })
        .collect();
    let grid = sweep::grid(options.n_max, 1.0, options.per_octave);
    progress("oscillator");
    let mut cases_out = vec![
        oscillator_case(&grid, &limits, StartUp::Chapter),
        oscillator_case(&grid, &limits, StartUp::Exact),
    ];
    progress("hertz");
    cases_out.push(hertz_case(&grid, &limits));
    progress("collisions");
    cases_out.push(collision_case(&grid, &limits, true, options.phases));
    cases_out.push(collision_case(&grid, &limits, false, options.phases));
    progress("wall impact");
    cases_out.push(impact_case(&grid, &limits, options.phases));
    let gas_case = Gas {
        side: options.gas_side,
        dt: options.gas_dt,
    };
    let mut gas = Vec::new();
    for v in &variants {
        progress(&format!("gas {}", v.label()));
        gas.push(gas_case.run(*v, options.gas_steps, options.gas_every)?);
    }
    let mut gas_fine = Vec::new();
    if let Some(dt) = options.gas_fine_dt {
        let fine = Gas {
            side: options.gas_side,
            dt,
        };
        for v in &variants {
            progress(&format!("gas {} at dt {dt:e} s", v.label()));
            gas_fine.push(fine.run(*v, options.gas_steps, options.gas_every)?);
        }
    }
    progress("cost");
    let cost = cost::measure(&variants, &options.cost)?;
    Ok(Study {
        quick,
        options,
        variants,
        omega_dt_max,
        rho_minus_one,
        cases: cases_out,
        gas,
        gas_fine,
        cost,
    })
}
