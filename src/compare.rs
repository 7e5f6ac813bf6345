//! Cross-code comparison: run a case in gbpm and in a reference code (LIGGGHTS or YADE), and
//! compare what is physically meaningful for that case (SPEC section 5):
//! exact trajectories for collisions of a few bodies over one collision; contact sets and the
//! divergence step (chaos horizon) for a small cluster; statistics for sand fills.

use crate::cases::{Case, CaseKind};
use crate::contact::closed_form;
use crate::io::liggghts::{self, DumpAtom, Frame, PairFrame, Thermo};
use crate::particles::Particles;
use crate::{Error, Real, Result, metrics};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

/// A reference DEM code.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Code {
    /// LIGGGHTS 3.8 (`liggghts`).
    Liggghts,
    /// YADE 2023.02a (`yade`).
    Yade,
}

impl Code {
    /// Parses `liggghts` or `yade`.
    pub fn by_name(name: &str) -> Result<Code> {
        match name {
            "liggghts" => Ok(Code::Liggghts),
            "yade" => Ok(Code::Yade),
            _ => Err(Error::UnknownName {
                kind: "code",
                name: name.into(),
                expected: "liggghts, yade".into(),
            }),
        }
    }

    /// Its name and executable.
    pub fn name(&self) -> &'static str {
        match self {
            Code::Liggghts => "liggghts",
            Code::Yade => "yade",
        }
    }

    /// True when the program is on PATH.
    pub fn installed(&self) -> bool {
        std::env::var_os("PATH")
            .map(|paths| std::env::split_paths(&paths).any(|d| d.join(self.name()).is_file()))
            .unwrap_or(false)
    }
}

/// What a code produced for a case: state frames, contact-pair frames, energies, wall time.
#[derive(Debug, Clone, Default)]
pub struct Outputs {
    /// State frames.
    pub frames: Vec<Frame>,
    /// Contacting pairs per frame.
    pub pairs: Vec<PairFrame>,
    /// Kinetic energies over time.
    pub thermo: Vec<Thermo>,
    /// Wall time of the stepping loop, s.
    pub wall_time_s: Real,
    /// Steps with at least one contact (pair or wall); gbpm runs only.
    pub contact_steps: u64,
}

/// Writes the deck of `case` for `code` into `dir`.
pub fn write_deck(code: Code, case: &Case, dir: &Path) -> Result<()> {
    match code {
        Code::Liggghts => liggghts::write_deck(case, dir),
        Code::Yade => crate::io::yade::write_script(case, dir),
    }
}

/// Writes the deck, runs the real program in `dir`, and parses its outputs.
pub fn run_reference(code: Code, case: &Case, dir: &Path) -> Result<Outputs> {
    write_deck(code, case, dir)?;
    if !code.installed() {
        return Err(Error::Format {
            path: PathBuf::from(code.name()),
            reason: format!(
                "`{}` is not on PATH; install it with `apt-get install -y {}` (as root)",
                code.name(),
                code.name()
            ),
        });
    }
    let mut cmd = match code {
        Code::Liggghts => {
            let mut c = Command::new("liggghts");
            c.args(["-in", liggghts::DECK, "-log", liggghts::LOG]);
            c
        }
        Code::Yade => {
            let mut c = Command::new("yade");
            c.args(["-n", "-j1", "-x", crate::io::yade::SCRIPT]);
            c
        }
    };
    let output = cmd
        .current_dir(dir)
        .output()
        .map_err(|e| Error::io(code.name(), e))?;
    let log = dir.join("stdout.txt");
    std::fs::write(&log, [&output.stdout[..], &output.stderr[..]].concat())
        .map_err(|e| Error::io(&log, e))?;
    if !output.status.success() {
        return Err(Error::Format {
            path: log,
            reason: format!("{} exited with {}", code.name(), output.status),
        });
    }
    load_reference(code, case, dir)
}

/// Parses the outputs a reference code left in `dir` (a live run or a recorded reference).
pub fn load_reference(code: Code, case: &Case, dir: &Path) -> Result<Outputs> {
    match code {
        Code::Liggghts => {
            let frames = liggghts::read_dump(&dir.join(liggghts::DUMP), case.particles.len())?;
            let pairs = liggghts::read_pairs(&dir.join(liggghts::PAIRS))?;
            let (thermo, wall_time_s) = liggghts::read_log(&dir.join(liggghts::LOG))?;
            Ok(Outputs {
                frames,
                pairs,
                thermo,
                wall_time_s,
                contact_steps: 0,
            })
        }
        Code::Yade => crate::io::yade::read_outputs(case, dir),
    }
}

fn frame(step: u64, p: &Particles) -> Frame {
    let atoms = (0..p.len())
        .map(|i| DumpAtom {
            id: i,
            radius: p.radius[i],
            position: p.position[i],
            velocity: p.velocity[i],
            omega: p.omega[i],
        })
        .collect();
    Frame { step, atoms }
}

/// Steps at which state frames are taken: every dump for collisions and clusters, the first and
/// last for sand fills (their comparison is statistical).
pub fn frame_every(case: &Case) -> u64 {
    match case.kind {
        CaseKind::SandFill { .. } => case.steps,
        _ => case.dump_every,
    }
}

/// Runs `case` in gbpm, recording the same frames the decks make the reference codes write.
pub fn run_gbpm(case: &Case, integrator: &str, search: &str) -> Result<Outputs> {
    let threads = crate::parallel::threads();
    crate::parallel::run_in_pool(threads, || run_gbpm_in_pool(case, integrator, search))
}

fn run_gbpm_in_pool(case: &Case, integrator: &str, search: &str) -> Result<Outputs> {
    let mut sim = case.simulation(integrator, search)?;
    let every = frame_every(case);
    let mut out = Outputs::default();
    let record = |sim: &crate::simulation::Simulation, out: &mut Outputs| {
        let k = sim.step;
        if k.is_multiple_of(every) {
            out.frames.push(frame(k, &sim.particles));
            let pairs = sim
                .contacts
                .pairs()
                .iter()
                .map(|&(i, j)| (i as usize, j as usize))
                .collect();
            out.pairs.push(PairFrame { step: k, pairs });
        }
        if k.is_multiple_of(case.dump_every) {
            out.thermo.push(Thermo {
                step: k,
                kinetic_energy: sim.particles.kinetic_energy(),
                rotational_energy: sim.particles.rotational_energy(),
            });
        }
    };
    record(&sim, &mut out);
    let start = Instant::now();
    for _ in 0..case.steps {
        sim.step()?;
        record(&sim, &mut out);
        if sim.stats.contacts + sim.contacts.wall_contacts() > 0 {
            out.contact_steps += 1;
        }
    }
    out.wall_time_s = start.elapsed().as_secs_f64();
    Ok(out)
}

/// One row of compare.csv.
#[derive(Debug, Clone, PartialEq)]
pub struct Metric {
    /// What is compared.
    pub metric: String,
    /// gbpm's value.
    pub gbpm: Real,
    /// The reference's value (the other code, or a closed form, as the name says).
    pub reference: Real,
    /// |gbpm - reference|.
    pub abs_error: Real,
    /// abs_error over the metric's scale (stated in its name or the README).
    pub rel_error: Real,
    /// Largest admissible rel_error; `None` for rows that are reported, not tested.
    pub tolerance: Option<Real>,
}

impl Metric {
    /// A metric whose relative error is |a - b| / scale.
    pub fn new(
        metric: impl Into<String>,
        gbpm: Real,
        reference: Real,
        scale: Real,
        tolerance: Option<Real>,
    ) -> Self {
        let abs_error = (gbpm - reference).abs();
        Metric {
            metric: metric.into(),
            gbpm,
            reference,
            abs_error,
            rel_error: abs_error / scale,
            tolerance,
        }
    }

    /// True when reported only, or within tolerance.
    pub fn pass(&self) -> bool {
        self.tolerance.is_none_or(|t| self.rel_error <= t)
    }
}

/// Largest |a - b| over matching frames and atoms, for the chosen quantity.
fn max_difference(
    a: &[Frame],
    b: &[Frame],
    quantity: impl Fn(&DumpAtom) -> crate::Vec3,
) -> Result<Real> {
    let mut worst: Real = 0.0;
    for fb in b {
        let Some(fa) = a.iter().find(|f| f.step == fb.step) else {
            continue;
        };
        if fa.atoms.len() != fb.atoms.len() {
            return Err(Error::Format {
                path: "frames".into(),
                reason: format!("step {}: atom counts differ", fb.step),
            });
        }
        for (x, y) in fa.atoms.iter().zip(&fb.atoms) {
            worst = worst.max((quantity(x) - quantity(y)).norm());
        }
    }
    Ok(worst)
}

fn particles_of(frame: &Frame, density: Real) -> Particles {
    let mut p = Particles::new();
    for a in &frame.atoms {
        p.push(a.radius, density, a.position, a.velocity, a.omega);
    }
    p
}

/// Time at which the kinetic energy first falls below `fraction` of its peak (after it), s.
pub fn decay_time(thermo: &[Thermo], dt: Real, fraction: Real) -> Real {
    let Some((k_peak, peak)) = thermo
        .iter()
        .enumerate()
        .map(|(k, t)| (k, t.kinetic_energy))
        .max_by(|a, b| a.1.total_cmp(&b.1))
    else {
        return Real::NAN;
    };
    thermo[k_peak..]
        .iter()
        .find(|t| t.kinetic_energy < fraction * peak)
        .map_or(Real::NAN, |t| t.step as Real * dt)
}

/// Tolerances of the statistical sand-fill comparisons, relative: bed height, packing fraction,
/// coordination number, kinetic-energy decay time, peak kinetic energy.
pub fn sandfill_tolerances(n: usize) -> [Real; 5] {
    if n >= 4000 {
        // The targets at 4060 for the bed; the energy rows keep the 706 spread (a
        // larger bed fluctuates less, so this is conservative).
        [0.01, 0.01, 0.03, SEED_SPREAD_706[3], SEED_SPREAD_706[4]]
    } else {
        SEED_SPREAD_706
    }
}

/// Tolerances at 706 particles: 3 sqrt(2) sigma, sigma the relative standard deviation over
/// jitter seeds 1-5 in gbpm, LIGGGHTS and YADE together (reference/seed-spread-706/spread.md,
/// made by scripts/seed-spread.sh); the difference of two independent runs has standard
/// deviation sqrt(2) sigma.
pub const SEED_SPREAD_706: [Real; 5] = [0.030, 0.037, 0.043, 0.13, 0.033];

/// The metrics of `case`, gbpm against `reference` from `code`.
pub fn compare(
    case: &Case,
    code: Code,
    gbpm: &Outputs,
    reference: &Outputs,
) -> Result<Vec<Metric>> {
    let p0 = &case.particles;
    let r = p0.max_radius();
    let v_scale = p0
        .velocity
        .iter()
        .map(|v| v.norm())
        .fold(0.0, Real::max)
        .max(1e-3);
    let bound = |yade: Real, liggghts: Real| Some(if code == Code::Yade { yade } else { liggghts });
    let mut m = Vec::new();
    match case.kind {
        CaseKind::Collision if code == Code::Yade && !case.walls.is_empty() => {
            // YADE's lever arm against a wall is r - delta (contact point = centre projected on
            // the plane), LIGGGHTS's and gbpm's r - delta/2. Motion normal to a flat wall does
            // not feel the lever, so it is held to the YADE bound; the tangential velocity and
            // the spin differ by up to the lever ratio, delta_max / (2 R).
            let n = case.walls[0].normal();
            let normal = |v: crate::Vec3| n * v.dot(&n);
            let dx = max_difference(&gbpm.frames, &reference.frames, |a| normal(a.position))?;
            let dv = max_difference(&gbpm.frames, &reference.frames, |a| normal(a.velocity))?;
            let dvt = max_difference(&gbpm.frames, &reference.frames, |a| {
                a.velocity - normal(a.velocity)
            })?;
            let dw = max_difference(&gbpm.frames, &reference.frames, |a| a.omega)?;
            let v_n = p0.velocity[0].dot(&n).abs();
            let delta_max = v_n * (p0.mass[0] / case.contact.kn).sqrt();
            let lever = Some(delta_max / (2.0 * r));
            m.push(Metric::new(
                "normal position / R",
                dx / r,
                0.0,
                1.0,
                Some(1e-6),
            ));
            m.push(Metric::new(
                "normal velocity / v0",
                dv / v_scale,
                0.0,
                1.0,
                Some(1e-6),
            ));
            m.push(Metric::new(
                "tangential velocity / v0 (lever r-delta in YADE)",
                dvt / v_scale,
                0.0,
                1.0,
                lever,
            ));
            m.push(Metric::new(
                "omega / (v0/R) (lever r-delta in YADE)",
                dw * r / v_scale,
                0.0,
                1.0,
                lever,
            ));
        }
        CaseKind::Collision => {
            let dx = max_difference(&gbpm.frames, &reference.frames, |a| a.position)?;
            let dv = max_difference(&gbpm.frames, &reference.frames, |a| a.velocity)?;
            let dw = max_difference(&gbpm.frames, &reference.frames, |a| a.omega)?;
            // Relative to the radius, the impact speed and impact speed / radius.
            let tol = bound(1e-6, 1e-9);
            m.push(Metric::new(
                "trajectory position / R",
                dx / r,
                0.0,
                1.0,
                tol,
            ));
            m.push(Metric::new(
                "trajectory velocity / v0",
                dv / v_scale,
                0.0,
                1.0,
                tol,
            ));
            m.push(Metric::new(
                "trajectory omega / (v0/R)",
                dw * r / v_scale,
                0.0,
                1.0,
                tol,
            ));
            if let (Some(g), Some(x)) = (gbpm.frames.last(), reference.frames.last()) {
                let e = |f: &Frame| restitution(case, f);
                if let (Some(eg), Some(ex)) = (e(g), e(x)) {
                    m.push(Metric::new(
                        "restitution",
                        eg,
                        ex,
                        ex.abs(),
                        bound(1e-6, 1e-9),
                    ));
                    if let Some((closed, duration)) = closed_form_collision(case) {
                        // dt = t_c / 1600: the integrator's first-order error from the force's
                        // kinks at onset and clamp is ~5e-4 (measured 5.3e-3 at t_c / 160).
                        m.push(Metric::new(
                            "restitution vs closed form (gbpm)",
                            eg,
                            closed,
                            closed,
                            Some(1e-3),
                        ));
                        // Counting steps in contact resolves the duration to 2 steps.
                        let measured = gbpm.contact_steps as Real * case.dt;
                        m.push(Metric::new(
                            "contact time vs closed form (gbpm, s)",
                            measured,
                            duration,
                            duration,
                            Some(2.0 * case.dt / duration),
                        ));
                    }
                }
            }
        }
        CaseKind::Cluster => {
            let mut mismatches = 0;
            let mut compared = 0;
            for rf in &reference.pairs {
                if let Some(gf) = gbpm.pairs.iter().find(|f| f.step == rf.step) {
                    compared += 1;
                    if gf.pairs != rf.pairs {
                        mismatches += 1;
                    }
                }
            }
            if compared == 0 {
                return Err(Error::Format {
                    path: "pairs".into(),
                    reason: "no common dump step with contact pairs".into(),
                });
            }
            // LIGGGHTS has gbpm's law term by term: the contact sets must be equal. YADE's
            // tangential law differs (wall lever r - delta, shear force rotated with twist), so
            // its trajectories leave gbpm's with the first sliding wall contact: reported only.
            let (tolerance, what) = match code {
                Code::Liggghts => (Some(0.0), ""),
                Code::Yade => (None, ", report: tangential laws differ"),
            };
            let n = mismatches as Real;
            m.push(Metric::new(
                format!("dumps whose contact sets differ (of {compared}{what})"),
                n,
                0.0,
                1.0,
                tolerance,
            ));
            let horizon = chaos_horizon(&gbpm.frames, &reference.frames, 1e-6 * r);
            let metric = match horizon {
                Some(_) => "chaos horizon: first step with |dx| > 1e-6 R (report)",
                None => "chaos horizon: none within the run (report)",
            };
            let step = horizon.unwrap_or(case.steps) as Real;
            m.push(Metric {
                metric: metric.into(),
                gbpm: step,
                reference: step,
                abs_error: 0.0,
                rel_error: 0.0,
                tolerance: None,
            });
            let dx = max_difference(&gbpm.frames, &reference.frames, |a| a.position)?;
            m.push(Metric {
                metric: "largest position difference / R (report)".into(),
                gbpm: dx / r,
                reference: 0.0,
                abs_error: dx,
                rel_error: dx / r,
                tolerance: None,
            });
        }
        CaseKind::SandFill { width } => {
            let (Some(g), Some(x)) = (gbpm.frames.last(), reference.frames.last()) else {
                return Err(Error::Format {
                    path: "frames".into(),
                    reason: "no final frame".into(),
                });
            };
            let (pg, px) = (particles_of(g, case.density), particles_of(x, case.density));
            let z = |o: &Outputs| {
                o.pairs
                    .last()
                    .map_or(0.0, |f| metrics::mean_coordination(f.pairs.len(), p0.len()))
            };
            let tol = sandfill_tolerances(p0.len());
            let (hg, hx) = (metrics::bed_height(&pg), metrics::bed_height(&px));
            m.push(Metric::new("bed height (m)", hg, hx, hx, Some(tol[0])));
            let (fg, fx) = (
                metrics::packing_fraction(&pg, width),
                metrics::packing_fraction(&px, width),
            );
            m.push(Metric::new(
                "packing fraction (core)",
                fg,
                fx,
                fx,
                Some(tol[1]),
            ));
            let (zg, zx) = (z(gbpm), z(reference));
            m.push(Metric::new(
                "mean coordination number",
                zg,
                zx,
                zx,
                Some(tol[2]),
            ));
            let (tg, tx) = (
                decay_time(&gbpm.thermo, case.dt, 1e-3),
                decay_time(&reference.thermo, case.dt, 1e-3),
            );
            m.push(Metric::new(
                "time for KE to fall to 1e-3 of its peak (s)",
                tg,
                tx,
                tx,
                Some(tol[3]),
            ));
            let peak = |o: &Outputs| {
                o.thermo
                    .iter()
                    .map(|t| t.kinetic_energy)
                    .fold(0.0, Real::max)
            };
            m.push(Metric::new(
                "peak kinetic energy (J)",
                peak(gbpm),
                peak(reference),
                peak(reference),
                Some(tol[4]),
            ));
            let ns = |o: &Outputs| o.wall_time_s * 1e9 / (p0.len() as Real * case.steps as Real);
            m.push(Metric {
                metric: "ns per particle-step (report)".into(),
                gbpm: ns(gbpm),
                reference: ns(reference),
                abs_error: Real::NAN,
                rel_error: ns(gbpm) / ns(reference),
                tolerance: None,
            });
        }
    }
    Ok(m)
}

/// Restitution of a head-on case from its final frame: relative normal speed after over before.
fn restitution(case: &Case, last: &Frame) -> Option<Real> {
    let p = &case.particles;
    let head_on = |v: &crate::Vec3| {
        v.y == 0.0 && p.omega.iter().all(|w| w.norm() == 0.0) && (v.x == 0.0 || v.z == 0.0)
    };
    if !p.velocity.iter().all(head_on) {
        return None;
    }
    match (p.len(), case.walls.len()) {
        (2, 0) => Some(
            (last.atoms[1].velocity.x - last.atoms[0].velocity.x)
                / (p.velocity[0].x - p.velocity[1].x),
        ),
        (1, 1) => Some(last.atoms[0].velocity.z / -p.velocity[0].z),
        _ => None,
    }
}

fn closed_form_collision(case: &Case) -> Option<(Real, Real)> {
    let c = &case.contact;
    if c.model != crate::scenario::ModelKind::Hooke {
        return None;
    }
    let m = case.particles.mass[0];
    let m_eff = if case.walls.is_empty() { m / 2.0 } else { m };
    Some(closed_form::spring_dashpot(
        m_eff,
        c.kn,
        c.gamma_n,
        c.limit_force,
    ))
}

/// First common step at which the positions differ by more than `threshold` (m).
fn chaos_horizon(a: &[Frame], b: &[Frame], threshold: Real) -> Option<u64> {
    b.iter().find_map(|fb| {
        let fa = a.iter().find(|f| f.step == fb.step)?;
        let worst = fa
            .atoms
            .iter()
            .zip(&fb.atoms)
            .map(|(x, y)| (x.position - y.position).norm())
            .fold(0.0, Real::max);
        (worst > threshold).then_some(fb.step)
    })
}

/// Writes compare.csv: `metric,gbpm,reference,abs_error,rel_error,tolerance,pass`.
pub fn write_csv(path: &Path, metrics: &[Metric]) -> Result<()> {
    let mut s = String::from("metric,gbpm,reference,abs_error,rel_error,tolerance,pass\n");
    for m in metrics {
        let tol = m
            .tolerance
            .map_or("report".to_string(), |t| format!("{t:e}"));
        s.push_str(&format!(
            "\"{}\",{:e},{:e},{:e},{:e},{tol},{}\n",
            m.metric,
            m.gbpm,
            m.reference,
            m.abs_error,
            m.rel_error,
            m.pass()
        ));
    }
    std::fs::write(path, s).map_err(|e| Error::io(path, e))
}

/// A plain-text table of the metrics.
pub fn table(metrics: &[Metric]) -> String {
    let mut s = format!(
        "{:<58} {:>14} {:>14} {:>10} {:>9} {:>5}\n",
        "metric", "gbpm", "reference", "rel_error", "tolerance", "pass"
    );
    for m in metrics {
        let tol = m
            .tolerance
            .map_or("report".to_string(), |t| format!("{t:.0e}"));
        s.push_str(&format!(
            "{:<58} {:>14.7e} {:>14.7e} {:>10.2e} {:>9} {:>5}\n",
            m.metric,
            m.gbpm,
            m.reference,
            m.rel_error,
            tol,
            if m.pass() { "ok" } else { "FAIL" }
        ));
    }
    s
}
