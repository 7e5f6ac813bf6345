//! The study's test problems, each with its closed form, run for one integrator variant at one
//! time step. Every case returns plain numbers; sweeping, fitting and reporting live elsewhere.
//!
//! Time steps are given as `n = t_c / dt`, steps per contact time, with the case's own t_c:
//! the half period pi / omega for the oscillator and the Hertz contact, the closed-form
//! contact duration for the collisions, the pair contact time for the gas.

use crate::contact::{ContactLaw, ContactStore, NormalModel};
use crate::forces::ForceField;
use crate::integrate::{CorrectorSet, Gear, Integrator, IntegratorKind};
use crate::neighbour::BruteForce;
use crate::particles::Particles;
use crate::simulation::{Domain, Simulation};
use crate::walls::{Wall, open_box};
use crate::{Real, Result, Vec3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::PI;

/// Sphere radius of every DEM case, m (the sand fill's).
pub const RADIUS: Real = 1e-3;
/// Sphere density of every DEM case, kg/m^3 (the sand fill's).
pub const DENSITY: Real = 2500.0;

/// One integrator variant: a scheme and, for Gear, its corrector set.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Variant {
    /// The scheme.
    pub scheme: IntegratorKind,
    /// Gear corrector set (ignored by gear4, whose two sets coincide, and by verlet).
    pub set: CorrectorSet,
}

/// Every variant of the study. gear4 appears once: its two corrector sets are the same.
pub const VARIANTS: [Variant; 6] = [
    Variant::new(IntegratorKind::Gear4, CorrectorSet::VelocityDependent),
    Variant::new(IntegratorKind::Gear5, CorrectorSet::VelocityDependent),
    Variant::new(IntegratorKind::Gear5, CorrectorSet::PositionOnly),
    Variant::new(IntegratorKind::Gear6, CorrectorSet::VelocityDependent),
    Variant::new(IntegratorKind::Gear6, CorrectorSet::PositionOnly),
    Variant::new(IntegratorKind::Verlet, CorrectorSet::VelocityDependent),
];

impl Variant {
    /// A variant.
    pub const fn new(scheme: IntegratorKind, set: CorrectorSet) -> Self {
        Variant { scheme, set }
    }

    /// Short label for tables and file columns: `gear5-vd`, `gear5-po`, `gear4`, `verlet`.
    pub fn label(&self) -> String {
        match (self.scheme, self.set) {
            (IntegratorKind::Gear4 | IntegratorKind::Verlet, _) => self.scheme.name().into(),
            (s, CorrectorSet::VelocityDependent) => format!("{s}-vd"),
            (s, CorrectorSet::PositionOnly) => format!("{s}-po"),
        }
    }

    /// Number of Gear values q, `None` for Verlet.
    pub fn gear_values(&self) -> Option<usize> {
        match self.scheme {
            IntegratorKind::Gear4 => Some(4),
            IntegratorKind::Gear5 => Some(5),
            IntegratorKind::Gear6 => Some(6),
            IntegratorKind::Verlet => None,
        }
    }

    /// A fresh integrator of this variant.
    pub fn build(&self) -> Box<dyn Integrator> {
        self.scheme.build(self.set)
    }
}

/// Mass of a study sphere, kg.
pub(crate) fn sphere_mass() -> Real {
    4.0 / 3.0 * PI * RADIUS.powi(3) * DENSITY
}

/// The sand fill's Hooke law (SPEC section 4) with the given damping, friction and clamp.
pub fn hooke(gamma_n: Real, friction: Real, limit_force: bool) -> ContactLaw {
    ContactLaw {
        normal: NormalModel::Hooke(crate::contact::model::Hooke {
            kn: 2000.0,
            kt: 500.0,
            gamma_n,
            gamma_t: 0.0,
        }),
        friction,
        limit_force,
        tangential_damping: false,
        conventions: crate::contact::Conventions::Liggghts,
    }
}

/// Closed form of the linear spring-dashpot contact (restitution, duration).
pub use crate::contact::closed_form::spring_dashpot;

// ---------------------------------------------------------------------------------------
// 1a. Undamped harmonic oscillator
// ---------------------------------------------------------------------------------------

/// Start-up of a Gear scheme on the oscillator.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StartUp {
    /// The chapter's: acceleration from the initial forces, higher derivatives zero.
    Chapter,
    /// The exact derivatives of x = cos t (only for Gear; Verlet carries none).
    Exact,
}

/// Unit oscillator x'' = -x from x = 1, v = 0 over t in [0, 10]: the phase-space error
/// |(x, v) - (cos t, -sin t)| at t = 10 with `n = pi / dt` steps per half period.
pub fn oscillator_error(v: Variant, n: Real, start: StartUp) -> Real {
    let t_end = 10.0;
    let steps = (t_end / (PI / n)).round().max(1.0) as u64;
    let dt = t_end / steps as Real;
    let (x, vx, _) = oscillator_run(v, dt, steps, start, |_, _| {});
    ((x - t_end.cos()).powi(2) + (vx + t_end.sin()).powi(2)).sqrt()
}

/// Runs the unit oscillator for `steps` steps of `dt`, calling `observe(step, energy)`;
/// returns (x, v, max energy / initial energy) and stops early once the energy exceeds 1e6
/// times its start (blow-up).
pub(crate) fn oscillator_run(
    v: Variant,
    dt: Real,
    steps: u64,
    start: StartUp,
    mut observe: impl FnMut(u64, Real),
) -> (Real, Real, Real) {
    let mut p = Particles::new();
    p.push(
        1.0,
        1.0,
        Vec3::new(1.0, 0.0, 0.0),
        Vec3::zeros(),
        Vec3::zeros(),
    );
    p.mass[0] = 1.0;
    p.inertia[0] = 1.0;
    let force = |p: &mut Particles| {
        p.force[0] = -p.position[0];
        p.torque[0] = Vec3::zeros();
    };
    force(&mut p);
    let mut integ: Box<dyn Integrator> = match (v.gear_values(), start) {
        (Some(q), StartUp::Exact) => {
            let mut g = Gear::new(q, v.set);
            g.start(&p, dt);
            // x = cos t: x'' = -1, x''' = 0, x'''' = 1, x^(5) = 0 at t = 0.
            let exact = [-1.0, 0.0, 1.0, 0.0];
            let d: Vec<Vec3> = exact[..q - 2]
                .iter()
                .map(|&c| Vec3::new(c, 0.0, 0.0))
                .collect();
            g.set_translation_derivatives(0, &d);
            Box::new(g)
        }
        _ => {
            let mut i = v.build();
            i.start(&p, dt);
            i
        }
    };
    let e0 = 0.5;
    let mut e_max: Real = 1.0;
    for k in 1..=steps {
        integ.predict(&mut p);
        force(&mut p);
        integ.correct(&mut p);
        let (x, vx) = (p.position[0].x, p.velocity[0].x);
        let e = 0.5 * (x * x + vx * vx);
        observe(k, e / e0);
        e_max = e_max.max(e / e0);
        if !e.is_finite() || e > 1e6 * e0 {
            e_max = Real::INFINITY;
            break;
        }
    }
    (p.position[0].x, p.velocity[0].x, e_max)
}

/// True when the oscillator's energy stays below twice its start over 20 000 steps of
/// omega dt = `omega_dt` (the blow-up criterion of the stability bisection).
pub fn oscillator_is_stable(v: Variant, omega_dt: Real) -> bool {
    let (_, _, e_max) = oscillator_run(v, omega_dt, 20_000, StartUp::Chapter, |_, _| {});
    e_max < 2.0
}

// ---------------------------------------------------------------------------------------
// 1b. Long Hertzian contact
// ---------------------------------------------------------------------------------------

/// The Hertz squeeze: a sphere pressed between a floor and a ceiling with overlap delta0 =
/// 2 % R on each, started at rest displaced by delta0 / 4 (a turning point, so that the
/// chapter's start-up is wrong only in the fourth derivative, as on the oscillator); it never
/// leaves either contact: the force is smooth. Elastic
/// Hertz (E = 5 MPa, nu = 0.3, restitution 1: no damping), no friction work (no tangential
/// motion). The closed form is the conserved energy
/// E = m v^2 / 2 + 8/15 Y* sqrt(R) ((delta0 + x)^(5/2) + (delta0 - x)^(5/2)).
pub struct HertzSqueeze {
    law: ContactLaw,
    walls: Vec<Wall>,
    delta0: Real,
    y_eff: Real,
    /// Half period of the small oscillation, s (the case's t_c).
    pub t_c: Real,
    amplitude: Real,
}

impl Default for HertzSqueeze {
    fn default() -> Self {
        Self::new()
    }
}

impl HertzSqueeze {
    /// The case's parameters.
    pub fn new() -> Self {
        let law = ContactLaw {
            normal: NormalModel::from(crate::contact::model::Hertz::new(5e6, 0.3, 1.0)),
            friction: 0.5,
            limit_force: true,
            tangential_damping: false,
            conventions: crate::contact::Conventions::Liggghts,
        };
        let NormalModel::Hertz(crate::contact::model::Hertz { y_eff, .. }) = law.normal else {
            unreachable!()
        };
        let delta0 = 0.02 * RADIUS;
        // Linearised stiffness of the two contacts: 2 dF/d delta = 2 * 2 Y* sqrt(R delta0).
        let k = 2.0 * 2.0 * y_eff * (RADIUS * delta0).sqrt();
        let omega = (k / sphere_mass()).sqrt();
        let walls = vec![
            Wall::plane(2, 0.0, 1.0, 0),
            Wall::plane(2, 2.0 * (RADIUS - delta0), -1.0, 0),
        ];
        HertzSqueeze {
            law,
            walls,
            delta0,
            y_eff,
            t_c: PI / omega,
            amplitude: 0.25 * delta0,
        }
    }

    fn energy(&self, p: &Particles) -> Real {
        let x = p.position[0].z - (RADIUS - self.delta0);
        let c = 8.0 / 15.0 * self.y_eff * RADIUS.sqrt();
        0.5 * p.mass[0] * p.velocity[0].norm_squared()
            + c * ((self.delta0 + x).powf(2.5) + (self.delta0 - x).powf(2.5))
    }

    /// Largest relative energy error over 10 half periods with `n = t_c / dt`; infinite when
    /// the sphere leaves a contact (blow-up).
    pub fn energy_error(&self, v: Variant, n: Real) -> Real {
        let dt = self.t_c / n;
        let steps = (10.0 * n).round() as u64;
        let mut p = Particles::new();
        p.push(
            RADIUS,
            DENSITY,
            Vec3::new(0.0, 0.0, RADIUS - self.delta0 + self.amplitude),
            Vec3::zeros(),
            Vec3::zeros(),
        );
        let forces = ForceField {
            laws: self.law.into(),
            walls: self.walls.clone(),
            gravity: Vec3::zeros(),
        };
        let mut store = ContactStore::default();
        // A still wall: the time does not matter; the first pass does not advance the spring.
        let at = |shear_update| crate::forces::PassAt {
            dt,
            time: 0.0,
            shear_update,
            periodic: crate::domain::Periodic::NONE,
        };
        forces.evaluate(&mut p, &[], &mut store, &at(false));
        let mut integ = v.build();
        integ.start(&p, dt);
        let e0 = self.energy(&p);
        let mut worst: Real = 0.0;
        for _ in 0..steps {
            integ.predict(&mut p);
            forces.evaluate(&mut p, &[], &mut store, &at(true));
            integ.correct(&mut p);
            let x = p.position[0].z - (RADIUS - self.delta0);
            if !x.is_finite() || x.abs() >= self.delta0 {
                return Real::INFINITY;
            }
            worst = worst.max((self.energy(&p) - e0).abs() / e0);
        }
        worst
    }
}

// ---------------------------------------------------------------------------------------
// 2. Binary collision with the linear spring-dashpot
// ---------------------------------------------------------------------------------------

/// What a collision measured, against its closed form.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CollisionErrors {
    /// |e - e_exact| / e_exact (the rebound velocity error, impact speed 1 m/s).
    pub restitution: Real,
    /// |t_c - t_c,exact| / t_c,exact, with entry and exit times interpolated linearly between
    /// steps from the signed gap (so the step count does not quantise it).
    pub contact_time: Real,
}

/// Two spheres meet head-on at 1 m/s under the sand fill's Hooke law (kn 2000 N/m, gamma_n
/// 0.044 N s/m, restitution 0.551 clamped / 0.501 unclamped). The force jumps to gamma_n v at
/// contact onset and (with limitForce) has a kink where it is clamped.
pub struct SpringDashpotCollision {
    /// Clamp the normal force at zero.
    pub limit_force: bool,
    /// Closed-form restitution.
    pub restitution: Real,
    /// Closed-form contact duration, s.
    pub t_c: Real,
}

impl SpringDashpotCollision {
    /// The case with or without limitForce.
    pub fn new(limit_force: bool) -> Self {
        let (restitution, t_c) = spring_dashpot(sphere_mass() / 2.0, 2000.0, 0.044, limit_force);
        SpringDashpotCollision {
            limit_force,
            restitution,
            t_c,
        }
    }

    /// Errors at `n = t_c / dt`, the worst over the [`onsets`] (the force jumps at onset and at
    /// the end, so the error depends on where within a step the contact begins and ends);
    /// `None` if a run failed (blow-up).
    pub fn errors(&self, v: Variant, n: Real, phases: usize) -> Option<CollisionErrors> {
        let mut worst = CollisionErrors {
            restitution: 0.0,
            contact_time: 0.0,
        };
        for (dt, gap0) in onsets(self.t_c, n, phases) {
            let e = self.errors_at(v, dt, gap0)?;
            worst.restitution = worst.restitution.max(e.restitution);
            worst.contact_time = worst.contact_time.max(e.contact_time);
        }
        Some(worst)
    }

    fn errors_at(&self, v: Variant, dt: Real, gap0: Real) -> Option<CollisionErrors> {
        let mut p = Particles::new();
        p.push(
            RADIUS,
            DENSITY,
            Vec3::new(-RADIUS - gap0 / 2.0, 0.0, 0.0),
            Vec3::new(0.5, 0.0, 0.0),
            Vec3::zeros(),
        );
        p.push(
            RADIUS,
            DENSITY,
            Vec3::new(RADIUS + gap0 / 2.0, 0.0, 0.0),
            Vec3::new(-0.5, 0.0, 0.0),
            Vec3::zeros(),
        );
        let mut sim = small_simulation(p, hooke(0.044, 0.5, self.limit_force), vec![], v, dt)?;
        let gap =
            |s: &Simulation| (s.particles.position[1].x - s.particles.position[0].x) - 2.0 * RADIUS;
        let (t_in, t_out) = crossing_times(&mut sim, gap, 10.0 * self.t_c)?;
        let rebound = sim.particles.velocity[1].x - sim.particles.velocity[0].x;
        Some(CollisionErrors {
            restitution: (rebound - self.restitution).abs() / self.restitution,
            contact_time: ((t_out - t_in) - self.t_c).abs() / self.t_c,
        })
    }
}

/// The (dt, initial gap) pairs over which a collision's worst error is taken: `phases`
/// entry phases within one step (the initial gap 1 um + k/phases of the 1 m/s approach per
/// step) times `phases` exit phases (n + j/phases steps per contact, j < phases). Both
/// matter: at an integer n the exit falls at the entry's phase and the errors of the two force
/// jumps cancel for Gear; Verlet, time-symmetric, cancels at other fractions of n. The worst
/// over both is the envelope whose slope is the order.
pub fn onsets(t_c: Real, n: Real, phases: usize) -> Vec<(Real, Real)> {
    let p = phases as Real;
    let mut out = Vec::with_capacity(phases * phases);
    for j in 0..phases {
        let dt = t_c / (n + j as Real / p);
        for k in 0..phases {
            out.push((dt, 1e-6 + dt * k as Real / p));
        }
    }
    out
}

/// Steps `sim` until the signed gap has gone negative and positive again; returns the
/// interpolated entry and exit times. `None` on a failed step or no separation by `t_max`.
fn crossing_times(
    sim: &mut Simulation,
    gap: impl Fn(&Simulation) -> Real,
    t_max: Real,
) -> Option<(Real, Real)> {
    let mut previous = gap(sim);
    let mut t_in = None;
    while sim.time < t_max {
        sim.step().ok()?;
        let g = gap(sim);
        let t_cross = sim.time - sim.dt() * g / (g - previous);
        match t_in {
            None if g < 0.0 => t_in = Some(t_cross),
            Some(t0) if g >= 0.0 => return Some((t0, t_cross)),
            _ => {}
        }
        previous = g;
    }
    None
}

fn small_simulation(
    p: Particles,
    law: ContactLaw,
    walls: Vec<Wall>,
    v: Variant,
    dt: Real,
) -> Option<Simulation> {
    let forces = ForceField {
        laws: law.into(),
        walls,
        gravity: Vec3::zeros(),
    };
    let domain = Domain::new(Vec3::repeat(-1.0), Vec3::repeat(1.0));
    let search = Box::new(BruteForce::new(2.0 * p.max_radius()));
    Simulation::new(p, forces, v.build(), search, domain, dt).ok()
}

// ---------------------------------------------------------------------------------------
// 3. Sphere-wall impact with friction and spin
// ---------------------------------------------------------------------------------------

/// What an oblique impact measured, against its closed form.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImpactErrors {
    /// |e_n - 1| (undamped: the normal rebound is elastic).
    pub normal_restitution: Real,
    /// Relative error of the tangential velocity change, exact -2 mu v_n.
    pub tangential: Real,
    /// Relative error of the spin change (the lever arm R - delta/2 integrated exactly).
    pub spin: Real,
}

/// A sphere hits the floor at v = (5, 0, -1) m/s spinning at 40 rad/s about y, under the
/// Hooke law with no damping and mu = 0.3: kt v_t outgrows mu kn v_n from the first step, so
/// the contact slides throughout and the tangential impulse is mu times the normal one,
/// 2 m v_n mu. The overlap is delta(t) = (v_n / w0) sin(w0 t), so the spin changes by
/// mu / I (2 m v_n R - kn (v_n / w0)^2 pi / (4 w0)).
pub struct FrictionalImpact {
    /// Contact duration pi / w0, s.
    pub t_c: Real,
    mu: Real,
    dv_t: Real,
    dw: Real,
}

impl Default for FrictionalImpact {
    fn default() -> Self {
        Self::new()
    }
}

impl FrictionalImpact {
    /// The case's parameters and closed form.
    pub fn new() -> Self {
        let (m, kn, mu, vn) = (sphere_mass(), 2000.0, 0.3, 1.0);
        let w0 = (kn / m).sqrt();
        let inertia = 0.4 * m * RADIUS * RADIUS;
        let normal_impulse = 2.0 * m * vn;
        let lever_loss = 0.5 * kn * (vn / w0).powi(2) * PI / (2.0 * w0);
        FrictionalImpact {
            t_c: PI / w0,
            mu,
            dv_t: -mu * normal_impulse / m,
            dw: mu * (normal_impulse * RADIUS - lever_loss) / inertia,
        }
    }

    /// Errors at `n = t_c / dt`, the worst over the [`onsets`]; `None` if a run failed.
    pub fn errors(&self, v: Variant, n: Real, phases: usize) -> Option<ImpactErrors> {
        let mut worst = ImpactErrors {
            normal_restitution: 0.0,
            tangential: 0.0,
            spin: 0.0,
        };
        for (dt, gap0) in onsets(self.t_c, n, phases) {
            let e = self.errors_at(v, dt, gap0)?;
            worst.normal_restitution = worst.normal_restitution.max(e.normal_restitution);
            worst.tangential = worst.tangential.max(e.tangential);
            worst.spin = worst.spin.max(e.spin);
        }
        Some(worst)
    }

    fn errors_at(&self, v: Variant, dt: Real, gap0: Real) -> Option<ImpactErrors> {
        let (vel, w0) = (Vec3::new(5.0, 0.0, -1.0), Vec3::new(0.0, 40.0, 0.0));
        let mut p = Particles::new();
        p.push(RADIUS, DENSITY, Vec3::new(0.0, 0.0, RADIUS + gap0), vel, w0);
        let floor = Wall::plane(2, 0.0, 1.0, 0);
        let mut sim = small_simulation(p, hooke(0.0, self.mu, true), vec![floor], v, dt)?;
        crossing_times(
            &mut sim,
            |s| s.particles.position[0].z - RADIUS,
            10.0 * self.t_c,
        )?;
        let q = &sim.particles;
        Some(ImpactErrors {
            normal_restitution: (q.velocity[0].z - 1.0).abs(),
            tangential: ((q.velocity[0].x - vel.x) - self.dv_t).abs() / self.dv_t.abs(),
            spin: ((q.omega[0].y - w0.y) - self.dw).abs() / self.dw.abs(),
        })
    }
}

// ---------------------------------------------------------------------------------------
// 4. Undamped frictionless gas in the box
// ---------------------------------------------------------------------------------------

/// An elastic gas: `side`^3 spheres on a cubic lattice of spacing 3 R (packing 15 %) in the
/// open box of width `side` * 3 R with a lid at the same height, random velocities of
/// 0.5 m/s (ChaCha8, seed 7), no gravity, Hooke with gamma_n = 0, friction 0, no clamp. The
/// total energy, kinetic plus kn delta^2 / 2 per contact, is conserved by the dynamics.
pub struct Gas {
    /// Spheres per lattice side.
    pub side: usize,
    /// Time step, s.
    pub dt: Real,
}

/// The energy history of a gas run.
#[derive(Debug, Clone, Default)]
pub struct GasRun {
    /// Sample times, s.
    pub time: Vec<Real>,
    /// (E - E0) / E0 at each sample.
    pub relative_error: Vec<Real>,
    /// Least-squares slope of the relative error against time, 1/s.
    pub drift_per_s: Real,
    /// Largest |E - E0| / E0.
    pub max_error: Real,
    /// Wall time of the run, s.
    pub wall_s: Real,
    /// Set when the run stopped early (blow-up), with the reason.
    pub failed: Option<String>,
}

impl Gas {
    /// Pair contact time pi sqrt(m_eff / kn), s.
    pub fn pair_contact_time() -> Real {
        PI * (sphere_mass() / 2.0 / 2000.0).sqrt()
    }

    fn build(&self, v: Variant) -> Result<Simulation> {
        let spacing = 3.0 * RADIUS;
        let width = self.side as Real * spacing;
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let mut p = Particles::new();
        for ix in 0..self.side {
            for iy in 0..self.side {
                for iz in 0..self.side {
                    let x = Vec3::new(ix as Real, iy as Real, iz as Real).add_scalar(0.5) * spacing;
                    let dir = loop {
                        let d = Vec3::new(
                            rng.gen_range(-1.0..1.0),
                            rng.gen_range(-1.0..1.0),
                            rng.gen_range(-1.0..1.0),
                        );
                        let n = d.norm();
                        if n > 1e-3 && n <= 1.0 {
                            break d / n;
                        }
                    };
                    p.push(RADIUS, DENSITY, x, 0.5 * dir, Vec3::zeros());
                }
            }
        }
        let mut walls = open_box(width);
        walls.push(Wall::plane(2, width, -1.0, 0));
        let forces = ForceField {
            laws: hooke(0.0, 0.0, false).into(),
            walls,
            gravity: Vec3::zeros(),
        };
        let domain = Domain::new(Vec3::repeat(-width), Vec3::repeat(2.0 * width));
        let search = Box::new(BruteForce::new(2.0 * RADIUS));
        Simulation::new(p, forces, v.build(), search, domain, self.dt)
    }

    /// Total energy: kinetic (translation and rotation) plus the springs of all overlaps.
    pub fn energy(sim: &Simulation) -> Real {
        let p = &sim.particles;
        let kn = 2000.0;
        let mut e = p.kinetic_energy() + p.rotational_energy();
        for i in 0..p.len() {
            for j in i + 1..p.len() {
                let d = 2.0 * RADIUS - (p.position[i] - p.position[j]).norm();
                if d > 0.0 {
                    e += 0.5 * kn * d * d;
                }
            }
            for w in &sim.forces.walls {
                let d = RADIUS - w.distance(&p.position[i]);
                if d > 0.0 {
                    e += 0.5 * kn * d * d;
                }
            }
        }
        e
    }

    /// Runs `steps` steps, sampling the energy every `every` steps.
    pub fn run(&self, v: Variant, steps: u64, every: u64) -> Result<GasRun> {
        let mut sim = self.build(v)?;
        let e0 = Self::energy(&sim);
        let mut out = GasRun {
            time: vec![0.0],
            relative_error: vec![0.0],
            ..Default::default()
        };
        let start = std::time::Instant::now();
        for k in 1..=steps {
            if let Err(e) = sim.step() {
                out.failed = Some(e.to_string());
                break;
            }
            if k % every == 0 {
                let err = (Self::energy(&sim) - e0) / e0;
                if !err.is_finite() || err.abs() > 1.0 {
                    out.failed = Some(format!("energy error {err:.3e} at step {k}"));
                    break;
                }
                out.time.push(sim.time);
                out.relative_error.push(err);
            }
        }
        out.wall_s = start.elapsed().as_secs_f64();
        out.drift_per_s = slope(&out.time, &out.relative_error);
        out.max_error = out
            .relative_error
            .iter()
            .fold(0.0, |a: Real, e| a.max(e.abs()));
        Ok(out)
    }
}

/// Least-squares slope of `ys` against `xs` (0 for fewer than two points).
pub fn slope(xs: &[Real], ys: &[Real]) -> Real {
    let n = xs.len() as Real;
    if xs.len() < 2 {
        return 0.0;
    }
    let (mx, my) = (xs.iter().sum::<Real>() / n, ys.iter().sum::<Real>() / n);
    let sxy: Real = xs.iter().zip(ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: Real = xs.iter().map(|x| (x - mx) * (x - mx)).sum();
    if sxx == 0.0 { 0.0 } else { sxy / sxx }
}
