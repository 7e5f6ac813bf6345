//! A case: one scene (materials, particles, walls, time stepping) and what to compare on it,
//! read from a case file (`cases/*.toml`), so that gbpm, the LIGGGHTS deck and the YADE script
//! all start from the same bits (SPEC section 5). A file with a `[sweep]` expands into one
//! case per point.
//!
//! - [`mod@file`]: the file's schema;
//! - [`mod@load`]: reading, sweeping and checking it (errors name file, line and field);
//! - [`materials`]: the materials and pair values, and the contact law of every pair;
//! - [`particles`]: the spheres from lists, files and generators;
//! - [`observables`]: the `[[observe]]` tables, checked: quantities and their bounds;
//! - [`output`]: the snapshots it asks for;
//! - [`validate`]: the value checks (finite, > 0, >= 0, the periodic length) every part uses.

pub mod file;
mod insert;
pub mod load;
pub mod materials;
pub mod observables;
pub mod output;
pub mod particles;
pub mod validate;
mod walls;

pub use load::{load, load_str};
pub use materials::Materials;

use crate::case::observables::Observable;
use crate::flow::Insertion;
use crate::forces::ForceField;
use crate::integrate::{CorrectorSet, IntegratorKind};
use crate::neighbour::{self, SearchKind};
use crate::particles::Particles;
use crate::scenario::Scenario;
use crate::simulation::{Domain, Simulation};
use crate::walls::Wall;
use crate::{Real, Result, Vec3, sandfill};
use std::path::PathBuf;

/// A runnable case: one point of a case file's sweep.
#[derive(Debug, Clone)]
pub struct Case {
    /// Its name: the file's, with the sweep point appended (`NAME/angle_deg=30`).
    pub name: String,
    /// The file it came from (none for a case built from a sand-fill scenario).
    pub source: Option<PathBuf>,
    /// The swept parameters' values at this point, in the file's order.
    pub point: Vec<(String, Real)>,
    /// Initial state (all codes start from these bits).
    pub particles: Particles,
    /// Materials and pair values.
    pub materials: Materials,
    /// Walls.
    pub walls: Vec<Wall>,
    /// Gravitational acceleration, m/s^2.
    pub gravity: Vec3,
    /// Time step, s.
    pub dt: Real,
    /// Steps to run.
    pub steps: u64,
    /// A state dump every this many steps (and at step 0).
    pub dump_every: u64,
    /// The snapshot files `gbpm run` writes (`[output]` `vtk_every`, `vtk_format`,
    /// `liggghts_every`).
    pub snapshots: crate::case::output::Snapshots,
    /// The box particles must stay in; also the reference codes' simulation box.
    pub domain: Domain,
    /// gbpm's integrator.
    pub integrator: IntegratorKind,
    /// gbpm's neighbour search.
    pub search: SearchKind,
    /// Gear's corrector coefficients (`[run]` `corrector`).
    pub corrector: CorrectorSet,
    /// What is compared.
    pub observables: Vec<Observable>,
    /// Spheres added during the run.
    pub insertions: Vec<Insertion>,
    /// The file's `[parameters]` at this point (closed forms read some, e.g. an orifice).
    pub parameters: std::collections::BTreeMap<String, Real>,
    /// Set when the case raised the dt bound above 1/10 of the contact time: the bound used,
    /// as a fraction of the contact time.
    pub dt_fraction_raised: Option<Real>,
    /// The reference codes write their wall clock on every thermo row (the bench's speed over
    /// time); not a case-file field, so the recorded decks stay as they are.
    pub clock: bool,
    /// MPI ranks of LIGGGHTS and LAMMPS (`processors R 1 1`, run by `mpirun -np R`) and
    /// threads of YADE (`-jR`): 1 but in the bench; not a case-file field either.
    pub ranks: usize,
    /// LAMMPS runs its classic `gran/hooke/history` style, its fastest for Hooke's law,
    /// instead of `pair_style granular` (the bench's yardstick; one material and one mass).
    /// Its laws are LIGGGHTS's, its lever arms and spring frame LAMMPS's (docs/lammps.md).
    /// Not a case-file field.
    pub classic_lammps: bool,
    /// The shortest contact time among the pairs that meet, s, and how it was estimated.
    pub contact_time: (Real, String),
}

impl Case {
    /// The sand fill of a scenario (SPEC section 4) as a case, for the bench's reference runs;
    /// an error for an integrator or search the scenario does not name right.
    pub fn from_scenario(s: &Scenario) -> Result<Case> {
        let fill = sandfill::build(s);
        Ok(Case {
            name: format!("sandfill-{}", s.particles.count),
            source: None,
            point: Vec::new(),
            particles: fill.particles,
            materials: Materials::from_scenario(&s.contact, s.particles.density),
            walls: fill.walls,
            gravity: Vec3::new(0.0, 0.0, -s.time.gravity),
            dt: s.time.dt,
            steps: s.steps(),
            dump_every: 100,
            snapshots: s.output.snapshots(),
            domain: fill.domain,
            integrator: IntegratorKind::by_name(&s.run.integrator)?,
            search: SearchKind::by_name(&s.run.search)?,
            corrector: s.run.corrector,
            observables: Vec::new(),
            insertions: Vec::new(),
            parameters: Default::default(),
            dt_fraction_raised: None,
            clock: false,
            ranks: 1,
            classic_lammps: false,
            contact_time: s.collision_time(),
        })
    }

    /// Steps between state frames: every dump when some observable reads every frame, the
    /// first and last otherwise (statistics of a fill need only its end).
    pub fn frame_every(&self) -> u64 {
        if self.observables.iter().any(|o| o.quantity.every_frame()) {
            self.dump_every
        } else {
            self.steps
        }
    }

    /// A name fit for a folder: the sweep point's `/` and `=` made `--` and `_`; loading
    /// checks it is one plain path component of at most 200 bytes (`load::Sweep::case`).
    pub fn folder_name(&self) -> String {
        self.name.replace('/', "--").replace('=', "_")
    }

    /// The same case with a time step `k` times larger (and `k` times fewer steps and dumps):
    /// named `NAME-dtKx`, for convergence studies against the reference codes.
    pub fn with_dt_scale(mut self, k: u64) -> Case {
        if k > 1 {
            self.name = format!("{}-dt{k}x", self.name);
            self.dt *= k as Real;
            self.steps /= k;
            self.dump_every = (self.dump_every / k).max(1);
        }
        self
    }

    /// Verlet-list skin used by the reference codes' decks, m: half a radius, LIGGGHTS's usual
    /// choice for granular runs (it only changes how often lists are rebuilt, not the physics).
    pub fn skin(&self) -> Real {
        0.5 * self.largest_radius()
    }

    /// The force field of this case.
    pub fn forces(&self) -> ForceField {
        ForceField {
            laws: self.materials.table(),
            walls: self.walls.clone(),
            gravity: self.gravity,
        }
    }

    /// A gbpm simulation of this case with `integrator` and `search` (and the case's
    /// corrector).
    pub fn simulation(&self, integrator: IntegratorKind, search: SearchKind) -> Result<Simulation> {
        let integ = integrator.build(self.corrector);
        let search = neighbour::for_spheres_up_to(
            search,
            self.largest_radius(),
            self.most_spheres(),
            &self.domain,
        )?;
        Simulation::new(
            self.particles.clone(),
            self.forces(),
            integ,
            search,
            self.domain,
            self.dt,
        )?
        .with_insertions(self.insertions.clone())
    }

    /// True when spheres come and go during the run (insertions, outlets): its comparisons
    /// read the energies and counts over time, not frames of the same spheres.
    pub fn has_flow(&self) -> bool {
        !self.insertions.is_empty() || self.domain.has_outlets()
    }

    /// The largest radius the run will hold, inserted spheres included, m.
    pub fn largest_radius(&self) -> Real {
        (self.insertions.iter()).fold(self.particles.max_radius(), |r, i| r.max(i.radius.largest))
    }

    /// The most spheres the run can hold: the initial ones and every one to insert.
    pub fn most_spheres(&self) -> usize {
        let inserted: u64 = self.insertions.iter().map(|i| i.count).sum();
        self.particles.len() + inserted as usize
    }
}

/// The shipped cases' folder, where this gbpm was built (`cases/`).
pub fn shipped_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("cases")
}

/// How errors and summaries name the case file at `path`: a shipped case as
/// `cases/NAME.toml` (the build machine's folder means nothing to the reader, and may be
/// gone), any other file as given.
pub fn shown(path: &std::path::Path) -> PathBuf {
    match path.strip_prefix(shipped_dir()) {
        Ok(rest) => std::path::Path::new("cases").join(rest),
        Err(_) => path.into(),
    }
}

/// `text` with every path into the shipped cases' folder written from `cases/` on (see
/// [`shown`]): a message that names a shipped case's data file (its mesh, its particles).
pub fn shown_in(text: &str) -> String {
    text.replace(&format!("{}/", shipped_dir().display()), "cases/")
}

/// The commented example case file printed by `gbpm case --example` (`cases/example.toml`).
pub const EXAMPLE: &str = include_str!("../../cases/example.toml");

/// The main job's default: the shipped 4060-sphere fill (`cases/sandfill-4060.toml`).
pub const SANDFILL: &str = include_str!("../../cases/sandfill-4060.toml");

/// The sand-fill scenario a case file describes, for `gbpm sandfill`: one material, one
/// `[[lattice]]` of one radius or uniform radii, the pair's law, gravity along -z. The box
/// comes from the lattice (`sandfill::build`), so the file's walls and domain must be that
/// box; `tests/scene/case.rs` holds the shipped default to it.
pub fn to_scenario(f: &file::CaseFile) -> std::result::Result<Scenario, (&'static str, String)> {
    use crate::scenario::{ContactSpec, FillSpec, OutputSpec, ParticleSpec, RunSpec, TimeSpec};
    let [lattice] = &f.lattices[..] else {
        return Err(("lattice", "a sand fill has exactly one [[lattice]]".into()));
    };
    let (Some(material), 1) = (f.materials.get(&lattice.material), f.materials.len()) else {
        return Err((
            "materials",
            "a sand fill has one material, its lattice's".into(),
        ));
    };
    let [pair] = &f.pairs[..] else {
        return Err(("pair", "a sand fill has one [[pair]]".into()));
    };
    if !f.spheres.is_empty() || !f.particle_files.is_empty() {
        return Err((
            "lattice",
            "a sand fill's spheres are its lattice's only".into(),
        ));
    }
    let (radius, polydispersity) = match lattice.radius {
        file::RadiusFile::Single(r) => (r, 0.0),
        file::RadiusFile::Uniform {
            largest,
            polydispersity,
        } => (largest, polydispersity),
        file::RadiusFile::Discrete { .. } => {
            return Err((
                "lattice.0.radius",
                "a sand fill's radii are one or uniform".into(),
            ));
        }
    };
    let [0.0, 0.0, g] = f.time.gravity else {
        return Err(("time.gravity", "a sand fill's gravity is along -z".into()));
    };
    let duration = match (f.time.duration, f.time.steps) {
        (Some(d), None) => d,
        (None, Some(s)) => s as Real * f.time.dt,
        _ => {
            return Err(("time", "give exactly one of `steps` and `duration`".into()));
        }
    };
    let default = Scenario::default();
    Ok(Scenario {
        particles: ParticleSpec {
            count: lattice.count,
            radius,
            polydispersity,
            density: material.density,
        },
        fill: FillSpec {
            spacing: lattice.spacing,
            jitter: lattice.jitter,
            seed: lattice.seed,
        },
        contact: ContactSpec {
            model: f.model.normal,
            kn: pair.kn.unwrap_or(default.contact.kn),
            kt: pair.kt.unwrap_or(default.contact.kt),
            gamma_n: pair.gamma_n.unwrap_or(default.contact.gamma_n),
            gamma_t: pair.gamma_t.unwrap_or(0.0),
            youngs_modulus: material
                .youngs_modulus
                .unwrap_or(default.contact.youngs_modulus),
            poisson_ratio: material
                .poisson_ratio
                .unwrap_or(default.contact.poisson_ratio),
            restitution: pair.restitution.unwrap_or(default.contact.restitution),
            friction: pair.friction,
            limit_force: f.model.limit_force,
            tangential_damping: f.model.tangential_damping,
        },
        time: TimeSpec {
            dt: f.time.dt,
            duration,
            gravity: -g,
        },
        run: RunSpec {
            integrator: f.run.integrator.clone(),
            corrector: f.run.corrector,
            search: f.run.search.clone(),
        },
        output: OutputSpec {
            trace_every: f.output.dump_every,
            vtk_every: f.output.vtk_every,
            vtk_format: load::vtk_format(&f.output.vtk_format)
                .map_err(|r| ("output.vtk_format", r))?,
            liggghts_every: f.output.liggghts_every,
        },
    })
}

/// Where errors and summaries say the shipped default, [`SANDFILL`], comes from.
pub const SANDFILL_PATH: &str = "cases/sandfill-4060.toml";

/// [`sandfill_scenario`] of the shipped default, [`SANDFILL`].
pub fn sandfill_default() -> Result<Scenario> {
    sandfill_scenario(None)
}

/// The sand-fill scenario of the case file at `config` (`gbpm sandfill --config`), or of the
/// shipped default [`SANDFILL`] when `None`: the file is checked as `gbpm run` checks it (its
/// errors name file, line and field), then made a scenario by [`to_scenario`]; a sweep, or
/// walls and a domain other than the lattice's open box, are refused.
pub fn sandfill_scenario(config: Option<&std::path::Path>) -> Result<Scenario> {
    let (text, path) = match config {
        Some(p) => (load::read(p)?, p.to_path_buf()),
        None => (SANDFILL.to_string(), PathBuf::from(SANDFILL_PATH)),
    };
    let not_a_fill = |(field, reason): (&str, String)| crate::Error::CaseFile {
        path: shown(&path),
        line: None,
        field: field.into(),
        reason: format!("not a sand fill: {reason}"),
    };
    let cases = load::load_str(&text, &path, &[])?;
    let [case] = &cases[..] else {
        return Err(not_a_fill((
            "sweep",
            format!(
                "a sand fill is one point, this file's sweep has {}: run it with `gbpm run`",
                cases.len()
            ),
        )));
    };
    let files = load::expand(&text, &path, &[])?;
    let s = to_scenario(&files[0].1).map_err(not_a_fill)?;
    s.validate()?;
    let fill = sandfill::build(&s);
    if case.walls != fill.walls
        || (case.domain.min, case.domain.max) != (fill.domain.min, fill.domain.max)
    {
        return Err(not_a_fill((
            "domain",
            "its walls and domain must be the open box of its lattice, derived as \
             cases/sandfill-4060.toml derives them"
                .into(),
        )));
    }
    Ok(s)
}
