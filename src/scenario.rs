//! The sand-fill scenario as data: every parameter with its unit, its default (SPEC section 4)
//! and its validation. It is made from a case file only ([`crate::case::sandfill_scenario`]:
//! the shipped `cases/sandfill-4060.toml` or `gbpm sandfill --config`); the scenario file
//! format of earlier versions is gone (CHANGELOG.md).

use crate::case::validate;
use crate::contact::{ContactLaw, NormalModel};
use crate::integrate::CorrectorSet;
use crate::{Error, Real, Result};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Largest admissible dt as a fraction of the shortest collision time: at least this many
/// steps resolve one contact. Stability alone would allow more (velocity Verlet is stable
/// for omega dt < 2, i.e. dt < 0.64 t_c); 10 steps per collision is the usual DEM accuracy
/// rule and keeps every Gear variant well inside its stability region.
pub const MAX_DT_FRACTION_OF_COLLISION: Real = 0.1;

/// The whole scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// The spheres.
    pub particles: ParticleSpec,
    /// The initial lattice above the box.
    pub fill: FillSpec,
    /// The contact law (particle-particle and particle-wall).
    pub contact: ContactSpec,
    /// Time stepping and gravity.
    pub time: TimeSpec,
    /// Integrator and neighbour search.
    pub run: RunSpec,
    /// What is written and how often.
    pub output: OutputSpec,
}

/// The spheres.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParticleSpec {
    /// Number of spheres N.
    pub count: usize,
    /// Largest radius, m.
    pub radius: Real,
    /// Radii uniform in [radius (1 - p), radius]; 0 is monodisperse.
    pub polydispersity: Real,
    /// Density, kg/m^3.
    pub density: Real,
}

/// The initial lattice.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FillSpec {
    /// Lattice spacing S, m; the box width is n S with n = round((N/2)^(1/3)).
    pub spacing: Real,
    /// Each coordinate jittered uniformly in [-jitter, jitter], m.
    pub jitter: Real,
    /// Seed of the jitter (and radius) generator, ChaCha8.
    pub seed: u64,
}

/// Which normal model.
pub use crate::contact::model::NormalKind as ModelKind;

/// The contact law's constants.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContactSpec {
    /// `hooke` or `hertz`.
    pub model: ModelKind,
    /// Normal stiffness (hooke), N/m.
    pub kn: Real,
    /// Tangential stiffness (hooke), N/m.
    pub kt: Real,
    /// Normal damping, absolute (hooke), N s/m.
    pub gamma_n: Real,
    /// Tangential damping, absolute (hooke), N s/m.
    pub gamma_t: Real,
    /// Young's modulus (hertz), Pa.
    pub youngs_modulus: Real,
    /// Poisson ratio (hertz).
    pub poisson_ratio: Real,
    /// Coefficient of restitution (hertz).
    pub restitution: Real,
    /// Coulomb friction coefficient.
    pub friction: Real,
    /// Clamp the normal force at zero (LIGGGHTS `limitForce on`).
    pub limit_force: bool,
    /// Tangential damping while sticking (LIGGGHTS `tangential_damping on`).
    pub tangential_damping: bool,
}

/// Time stepping.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TimeSpec {
    /// Time step, s.
    pub dt: Real,
    /// Simulated time, s.
    pub duration: Real,
    /// Gravitational acceleration along -z, m/s^2.
    pub gravity: Real,
}

/// Integrator and search.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunSpec {
    /// gear4, gear5, gear6 or verlet.
    pub integrator: String,
    /// Gear corrector set: velocity-dependent (chapter) or position-only (textbook).
    pub corrector: CorrectorSet,
    /// Neighbour-search structure.
    pub search: String,
}

/// Output.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputSpec {
    /// A trace.csv row every this many steps.
    pub trace_every: u64,
    /// A VTK snapshot every this many steps; 0 is off.
    pub vtk_every: u64,
    /// The VTK snapshots' format: `xml` (binary `.vtp` series with `.pvd` collections) or
    /// `legacy` (ASCII `.vtk`).
    pub vtk_format: crate::case::output::VtkFormat,
    /// LIGGGHTS dumps (`dump custom`, `dump local`) every this many steps; 0 is off.
    pub liggghts_every: u64,
}

impl OutputSpec {
    /// The snapshot files of this output.
    pub fn snapshots(&self) -> crate::case::output::Snapshots {
        crate::case::output::Snapshots {
            vtk_every: self.vtk_every,
            vtk_format: self.vtk_format,
            liggghts_every: self.liggghts_every,
        }
    }
}

impl Default for Scenario {
    /// SPEC section 4: the sand fill at 4060 particles, checked to run in LIGGGHTS and YADE.
    fn default() -> Self {
        Scenario {
            particles: ParticleSpec {
                count: 4060,
                radius: 1e-3,
                polydispersity: 0.0,
                density: 2500.0,
            },
            fill: FillSpec {
                spacing: 3e-3,
                jitter: 0.25e-3,
                seed: 1,
            },
            contact: ContactSpec {
                model: ModelKind::Hooke,
                kn: 2000.0,
                kt: 500.0,
                gamma_n: 0.044,
                gamma_t: 0.0,
                youngs_modulus: 5e6,
                poisson_ratio: 0.3,
                restitution: 0.5,
                friction: 0.5,
                limit_force: true,
                tangential_damping: false,
            },
            time: TimeSpec {
                dt: 1e-5,
                duration: 0.4,
                gravity: 9.81,
            },
            run: RunSpec {
                integrator: "gear5".into(),
                corrector: CorrectorSet::VelocityDependent,
                search: "verlet-list-cells".into(),
            },
            output: OutputSpec {
                trace_every: 100,
                vtk_every: 0,
                vtk_format: crate::case::output::VtkFormat::Xml,
                liggghts_every: 0,
            },
        }
    }
}

fn finite(field: &str, v: Real) -> Result<Real> {
    validate::finite(v).map_err(|r| Error::field(field, r))
}

fn positive(field: &str, v: Real) -> Result<()> {
    validate::positive(v)
        .map(drop)
        .map_err(|r| Error::field(field, r))
}

fn non_negative(field: &str, v: Real) -> Result<()> {
    validate::non_negative(v)
        .map(drop)
        .map_err(|r| Error::field(field, r))
}

impl Scenario {
    /// Number of steps for the scenario's duration.
    pub fn steps(&self) -> u64 {
        (self.time.duration / self.time.dt).round() as u64
    }

    /// Lattice columns per side n = round((N/2)^(1/3)), at least 1.
    pub fn columns(&self) -> usize {
        lattice_columns(self.particles.count)
    }

    /// Box width W = n S, m.
    pub fn box_width(&self) -> Real {
        self.columns() as Real * self.fill.spacing
    }

    /// Height of the highest lattice layer's centres, m.
    pub fn column_top(&self) -> Real {
        let n = self.columns();
        let layers = self.particles.count.div_ceil(n * n);
        self.box_width() / 2.0
            + self.fill.spacing / 2.0
            + (layers.max(1) - 1) as Real * self.fill.spacing
    }

    /// The contact law of this scenario.
    pub fn contact_law(&self) -> ContactLaw {
        let c = &self.contact;
        let normal = match c.model {
            ModelKind::Hooke => NormalModel::Hooke(crate::contact::model::hooke::Hooke {
                kn: c.kn,
                kt: c.kt,
                gamma_n: c.gamma_n,
                gamma_t: c.gamma_t,
            }),
            ModelKind::Hertz => NormalModel::from(crate::contact::model::Hertz::new(
                c.youngs_modulus,
                c.poisson_ratio,
                c.restitution,
            )),
        };
        ContactLaw {
            normal,
            friction: c.friction,
            limit_force: c.limit_force,
            tangential_damping: c.tangential_damping,
            conventions: crate::contact::Conventions::Liggghts,
        }
    }

    /// The shortest collision time of the scenario, s, and how it was estimated.
    ///
    /// Hooke: the undamped half period pi sqrt(m_eff / kn) of the lightest pair
    /// (m_eff = m_min / 2); damping lengthens the contact but does not relax the stability
    /// limit, which is set by the spring's frequency. Hertz: the Hertz contact time
    /// 2.87 (m_eff^2 / (R_eff Y*^2 v))^(1/5) at the free-fall speed from the top of the column,
    /// the fastest impact of the fill.
    pub fn collision_time(&self) -> (Real, String) {
        let r_min = self.particles.radius * (1.0 - self.particles.polydispersity);
        let m_min = 4.0 / 3.0 * PI * r_min.powi(3) * self.particles.density;
        let m_eff = m_min / 2.0;
        match self.contact.model {
            ModelKind::Hooke => (
                PI * (m_eff / self.contact.kn).sqrt(),
                "pi sqrt(m_eff / kn), lightest pair".into(),
            ),
            ModelKind::Hertz => {
                let NormalModel::Hertz(h) = self.contact_law().normal else {
                    unreachable!()
                };
                let v = self.impact_speed();
                let r_eff = r_min / 2.0;
                let y_eff = h.y_eff;
                let t = 2.87 * (m_eff * m_eff / (r_eff * y_eff * y_eff * v)).powf(0.2);
                (
                    t,
                    format!("Hertz contact time at the free-fall impact speed {v:.3} m/s"),
                )
            }
        }
    }

    /// The fastest impact of the fill, m/s: free fall from the top of the column (at least
    /// 1 mm/s).
    fn impact_speed(&self) -> Real {
        (2.0 * self.time.gravity.abs() * self.column_top())
            .sqrt()
            .max(1e-3)
    }

    /// The damped contact's own stability at dt (see [`crate::integrate::stability`]), for the
    /// lightest pair and the lightest sphere on a wall; the error names the damping field
    /// (`contact.gamma_n` or `contact.restitution`) with the bound and the fixes.
    fn check_damped_stability(&self) -> Result<()> {
        let r_min = self.particles.radius * (1.0 - self.particles.polydispersity);
        let m_min = 4.0 / 3.0 * PI * r_min.powi(3) * self.particles.density;
        let law = self.contact_law();
        let field = match self.contact.model {
            ModelKind::Hooke => "contact.gamma_n",
            ModelKind::Hertz => "contact.restitution",
        };
        for (m_eff, r_eff, what) in [
            (m_min / 2.0, r_min / 2.0, "lightest grain-grain"),
            (m_min, r_min, "lightest grain-wall"),
        ] {
            crate::integrate::stability::check_contact(
                &law.normal,
                m_eff,
                r_eff,
                self.impact_speed(),
                crate::integrate::IntegratorKind::by_name(&self.run.integrator)
                    .map_err(|e| Error::field("run.integrator", e.to_string()))?,
                self.run.corrector,
                self.time.dt,
                what,
            )
            .map_err(|reason| Error::field(field, reason))?;
        }
        Ok(())
    }

    /// Checks every field; the error names the first bad field and its bound.
    pub fn validate(&self) -> Result<()> {
        let p = &self.particles;
        if p.count == 0 {
            return Err(Error::field("particles.count", "must be >= 1, got 0"));
        }
        crate::limits::check_particles(p.count, crate::limits::available_bytes())
            .map_err(|reason| Error::field("particles.count", reason))?;
        positive("particles.radius", p.radius)?;
        positive("particles.density", p.density)?;
        non_negative("particles.polydispersity", p.polydispersity)?;
        if p.polydispersity >= 1.0 {
            return Err(Error::field(
                "particles.polydispersity",
                format!("must be < 1, got {}", p.polydispersity),
            ));
        }
        let f = &self.fill;
        non_negative("fill.jitter", f.jitter)?;
        positive("fill.spacing", f.spacing)?;
        validate::lattice_spacing(f.spacing, p.radius, f.jitter)
            .map_err(|r| Error::field("fill.spacing", r))?;
        let c = &self.contact;
        match c.model {
            ModelKind::Hooke => {
                positive("contact.kn", c.kn)?;
                non_negative("contact.kt", c.kt)?;
                non_negative("contact.gamma_n", c.gamma_n)?;
                non_negative("contact.gamma_t", c.gamma_t)?;
            }
            ModelKind::Hertz => {
                positive("contact.youngs_modulus", c.youngs_modulus)?;
                validate::poisson_ratio(c.poisson_ratio)
                    .map_err(|r| Error::field("contact.poisson_ratio", r))?;
                validate::restitution(c.restitution)
                    .map_err(|r| Error::field("contact.restitution", r))?;
            }
        }
        non_negative("contact.friction", c.friction)?;
        let t = &self.time;
        positive("time.dt", t.dt)?;
        positive("time.duration", t.duration)?;
        crate::limits::check_fresh_steps((t.duration / t.dt).round()).map_err(|reason| {
            Error::field(
                "time.duration",
                format!(
                    "{} s at dt = {:e} s is {reason}",
                    crate::error::number(t.duration),
                    t.dt
                ),
            )
        })?;
        finite("time.gravity", t.gravity)?;
        let (tc, how) = self.collision_time();
        let limit = MAX_DT_FRACTION_OF_COLLISION * tc;
        if t.dt > limit {
            return Err(Error::field(
                "time.dt",
                format!(
                    "{:e} s is above the stability limit {limit:.3e} s = 1/10 of the collision time {tc:.3e} s ({how}); \
                     at least 10 steps must resolve a contact",
                    t.dt
                ),
            ));
        }
        self.check_damped_stability()?;
        crate::integrate::by_name(&self.run.integrator, self.run.corrector)
            .map_err(|e| Error::field("run.integrator", e.to_string()))?;
        crate::neighbour::by_name(&self.run.search, 1.0)
            .map_err(|e| Error::field("run.search", e.to_string()))?;
        if self.output.trace_every == 0 {
            return Err(Error::field("output.trace_every", "must be >= 1, got 0"));
        }
        Ok(())
    }
}

/// Columns per side of the lattice of `count` spheres: round((N/2)^(1/3)), at least 1.
pub fn lattice_columns(count: usize) -> usize {
    ((count as Real / 2.0).cbrt().round() as usize).max(1)
}
