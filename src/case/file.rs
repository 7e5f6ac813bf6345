//! The case file as written: TOML read through serde, every table closed to unknown keys.
//! SI units throughout; `cases/example.toml` (printed by `gbpm case --example`) comments
//! every field. [`super::load()`] turns it into runnable [`super::Case`]s.

use crate::Real;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// A whole case file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaseFile {
    /// Name of the case; output directories and reference folders are named after it, so it
    /// is one plain path component of at most 100 bytes (`limits::check_component`).
    pub name: String,
    /// One line on what the case is for.
    #[serde(default)]
    pub description: String,
    /// The contact model, the same for sphere-sphere and sphere-wall contacts.
    pub model: ModelFile,
    /// Materials by name.
    pub materials: BTreeMap<String, MaterialFile>,
    /// Values per pair of materials (friction, restitution, Hooke constants).
    #[serde(default, rename = "pair")]
    pub pairs: Vec<PairFile>,
    /// Spheres listed one by one.
    #[serde(default, rename = "sphere")]
    pub spheres: Vec<SphereFile>,
    /// Spheres read from files.
    #[serde(default, rename = "particles_file")]
    pub particle_files: Vec<ParticlesFile>,
    /// Spheres generated on the sand fill's jittered lattice.
    #[serde(default, rename = "lattice")]
    pub lattices: Vec<LatticeFile>,
    /// Spheres added during the run.
    #[serde(default, rename = "insert")]
    pub insertions: Vec<InsertFile>,
    /// Walls.
    #[serde(default, rename = "wall")]
    pub walls: Vec<WallFile>,
    /// The box particle centres must stay in (also the reference codes' simulation box).
    pub domain: DomainFile,
    /// Time stepping and gravity.
    pub time: TimeFile,
    /// Integrator and neighbour search of gbpm's run.
    #[serde(default)]
    pub run: RunFile,
    /// Output cadence.
    pub output: OutputFile,
    /// Named values that expressions (`"= ..."`) read; `--set parameters.NAME=V` changes one.
    #[serde(default)]
    pub parameters: BTreeMap<String, Real>,
    /// Parameters varied over lists: one run per point.
    #[serde(default)]
    pub sweep: SweepFile,
    /// Named values derived from the sweep's parameters (expressions).
    #[serde(default)]
    pub derive: BTreeMap<String, String>,
    /// What is compared, and how closely.
    #[serde(default, rename = "observe")]
    pub observables: Vec<ObservableFile>,
}

/// The sub-models' names, registered in [`crate::contact::model`].
pub use crate::contact::model::{NormalKind, TangentialKind};

/// `[model]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelFile {
    /// `hooke` or `hertz`.
    pub normal: NormalKind,
    /// `history`.
    #[serde(default)]
    pub tangential: TangentialKind,
    /// Clamp the normal force at zero (LIGGGHTS `limitForce on`).
    pub limit_force: bool,
    /// Tangential damping while sticking (LIGGGHTS `tangential_damping on`).
    pub tangential_damping: bool,
    /// `liggghts` (the default) or `lammps`: whose lever arms and spring frame the law
    /// follows ([`crate::contact::Conventions`]).
    #[serde(default)]
    pub conventions: crate::contact::Conventions,
}

/// `[materials.NAME]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialFile {
    /// kg/m^3.
    pub density: Real,
    /// Pa (hertz).
    pub youngs_modulus: Option<Real>,
    /// 1, in [0, 0.5] (hertz).
    pub poisson_ratio: Option<Real>,
}

/// `[[pair]]`: values of one unordered pair of materials.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PairFile {
    /// The two materials (the same name twice for a material with itself).
    pub materials: [String; 2],
    /// Coulomb friction coefficient, >= 0.
    pub friction: Real,
    /// Coefficient of restitution in (0.05, 1] (hertz).
    pub restitution: Option<Real>,
    /// N/m (hooke).
    pub kn: Option<Real>,
    /// N/m (hooke).
    pub kt: Option<Real>,
    /// N s/m, absolute (hooke).
    pub gamma_n: Option<Real>,
    /// N s/m, absolute (hooke; read only with tangential_damping).
    pub gamma_t: Option<Real>,
}

/// `[[sphere]]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SphereFile {
    /// Material name.
    pub material: String,
    /// m.
    pub radius: Real,
    /// m.
    pub position: [Real; 3],
    /// m/s.
    #[serde(default)]
    pub velocity: [Real; 3],
    /// rad/s.
    #[serde(default)]
    pub spin: [Real; 3],
}

/// Formats of particle files.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ParticlesFormat {
    /// CSV with a header: `x,y,z,radius` and optionally `vx,vy,vz,wx,wy,wz,material`
    /// (gbpm's `state.csv` is one).
    Csv,
    /// A LIGGGHTS `read_data` file of `atom_style granular`.
    LiggghtsData,
}

/// `[[particles_file]]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParticlesFile {
    /// `csv` or `liggghts-data`.
    pub format: ParticlesFormat,
    /// Relative to the case file's folder.
    pub path: String,
    /// Material of rows that name none (CSV without a `material` column).
    pub material: Option<String>,
    /// Material of each LIGGGHTS atom type, type 1 first.
    #[serde(default)]
    pub types: Vec<String>,
}

/// `[[lattice]]`: the sand fill's jittered lattice (SPEC section 4).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LatticeFile {
    /// Material name.
    pub material: String,
    /// Number of spheres N.
    pub count: usize,
    /// The radii.
    pub radius: RadiusFile,
    /// m, lattice spacing S; n = round((N/2)^(1/3)) columns, width W = n S.
    pub spacing: Real,
    /// m, each coordinate jittered uniformly in [-jitter, jitter].
    pub jitter: Real,
    /// Seed of the ChaCha8 stream of jitters and radii.
    pub seed: u64,
}

/// `[[insert]]`: spheres added in a box at a rate during the run (LIGGGHTS's
/// `fix insert/rate/region`), each clear of every sphere and wall.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InsertFile {
    /// Material name.
    pub material: String,
    /// The radii.
    pub radius: RadiusFile,
    /// m, lower corner of the box the centres are drawn in.
    pub min: [Real; 3],
    /// m, upper corner.
    pub max: [Real; 3],
    /// Spheres per second.
    pub rate: Real,
    /// Spheres in all.
    pub count: u64,
    /// Steps between two batches; the first follows step 1.
    pub every: u64,
    /// m/s, initial velocity (default still).
    #[serde(default)]
    pub velocity: [Real; 3],
    /// Seed of the batches' ChaCha8 streams.
    pub seed: u64,
    /// Random centres tried per sphere before it is given up and counted as missed
    /// (default 100).
    pub attempts: Option<u32>,
}

/// A face of the domain, by the axis and the side it bounds: `-z` is the floor.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Face {
    /// x = min.
    #[serde(rename = "-x")]
    LowX,
    /// x = max.
    #[serde(rename = "+x")]
    HighX,
    /// y = min.
    #[serde(rename = "-y")]
    LowY,
    /// y = max.
    #[serde(rename = "+y")]
    HighY,
    /// z = min.
    #[serde(rename = "-z")]
    LowZ,
    /// z = max.
    #[serde(rename = "+z")]
    HighZ,
}

impl Face {
    /// (axis, side): side 0 the lower face, 1 the upper.
    pub fn axis_side(self) -> (usize, usize) {
        let k = self as usize;
        (k / 2, k % 2)
    }
}

/// How a generator's radii are drawn.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged, deny_unknown_fields)]
pub enum RadiusFile {
    /// One radius, m.
    Single(Real),
    /// Uniform in `[largest (1 - polydispersity), largest]` (the sand fill's draw).
    Uniform {
        /// m.
        largest: Real,
        /// 1, in [0, 1).
        polydispersity: Real,
    },
    /// A discrete list of radii with number fractions or mass fractions.
    Discrete {
        /// m.
        radii: Vec<Real>,
        /// Fractions by number (they are normalised).
        number_fractions: Option<Vec<Real>>,
        /// Fractions by mass (they are normalised; turned into number fractions).
        mass_fractions: Option<Vec<Real>>,
    },
}

/// Wall shapes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum WallShape {
    /// A plane: axis-aligned (`axis`, `position`, `inward`; LIGGGHTS `xplane`/`yplane`/
    /// `zplane`) or of any orientation (`point`, `normal`).
    #[default]
    Plane,
    /// An infinite cylinder along `axis` through `centre` of `radius`, with the spheres on its
    /// `side` (LIGGGHTS `xcylinder`/`ycylinder`/`zcylinder`).
    Cylinder,
    /// A triangle mesh read from an STL `file` (ASCII or binary; relative to the case file),
    /// its coordinates times `scale` (LIGGGHTS `fix mesh/surface`).
    Mesh,
}

/// An axis name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Axis {
    /// x.
    X,
    /// y.
    Y,
    /// z.
    Z,
}

/// Which side of a cylinder the spheres are on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Side {
    /// Inside (a drum, a silo).
    Inside,
    /// Outside (a rod, an obstacle).
    Outside,
}

/// `[[wall]]`: a shape, a material and an optional rigid motion. Each shape reads its own
/// fields and refuses the others'.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WallFile {
    /// `plane` (the default), `cylinder` or `mesh`.
    #[serde(default)]
    pub shape: WallShape,
    /// Axis normal to an axis-aligned plane, or along a cylinder.
    pub axis: Option<Axis>,
    /// m, an axis-aligned plane's coordinate.
    pub position: Option<Real>,
    /// +1 when the particles are at larger coordinates than an axis-aligned plane, -1 otherwise.
    pub inward: Option<Real>,
    /// m, a point of a plane of any orientation.
    pub point: Option<[Real; 3]>,
    /// A plane's normal towards the particles (normalised on reading).
    pub normal: Option<[Real; 3]>,
    /// m, a point of a cylinder's axis.
    pub centre: Option<[Real; 3]>,
    /// m, a cylinder's radius.
    pub radius: Option<Real>,
    /// `inside` or `outside`: where a cylinder's particles are.
    pub side: Option<Side>,
    /// A mesh's STL file, relative to the case file.
    pub file: Option<String>,
    /// A mesh's scale: its coordinates in the file times this are metres (default 1).
    pub scale: Option<Real>,
    /// Material name.
    pub material: String,
    /// m/s, velocity of translation (default still).
    pub velocity: Option<[Real; 3]>,
    /// rad/s, angular velocity; its direction is the axis of rotation (default still).
    pub angular_velocity: Option<[Real; 3]>,
    /// m, a point of the axis of rotation at time 0 (default the origin).
    pub pivot: Option<[Real; 3]>,
}

/// `[domain]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DomainFile {
    /// m.
    pub min: [Real; 3],
    /// m.
    pub max: [Real; 3],
    /// The axes along which the box repeats (periodic boundaries); none by default.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub periodic: Vec<Axis>,
    /// Faces that are outlets: a sphere whose centre passes one leaves the run, counted (a
    /// hopper's orifice under it); none by default.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub outlets: Vec<Face>,
}

/// `[time]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TimeFile {
    /// s.
    pub dt: Real,
    /// Steps to run (give this or `duration`).
    pub steps: Option<u64>,
    /// s, simulated time (give this or `steps`).
    pub duration: Option<Real>,
    /// m/s^2, a vector.
    pub gravity: [Real; 3],
    /// Largest dt as a fraction of the shortest contact time; default 0.1. A case that needs
    /// coarser steps (an integrator study) raises it, and its summary says so.
    pub max_dt_fraction: Option<Real>,
}

/// `[run]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunFile {
    /// gear4 | gear5 | gear6 | verlet.
    pub integrator: String,
    /// Neighbour-search structure.
    pub search: String,
    /// Gear corrector coefficients: `velocity-dependent` (the default, the chapter's) or
    /// `position-only` (the textbook's); Verlet has none.
    #[serde(default)]
    pub corrector: crate::integrate::CorrectorSet,
}

impl Default for RunFile {
    fn default() -> Self {
        RunFile {
            integrator: "verlet".into(),
            search: "neighbourhood-grid".into(),
            corrector: Default::default(),
        }
    }
}

/// `[output]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputFile {
    /// Steps between two dumps (state and energies; step 0 included).
    pub dump_every: u64,
    /// Steps between two VTK snapshots, step 0 included; 0 (the default) is none. `gbpm run
    /// --vtk-every M` overrides it.
    #[serde(default)]
    pub vtk_every: u64,
    /// `xml` (the default: binary `.vtp` series of the spheres, walls and contacts, with
    /// `.pvd` collections) or `legacy` (ASCII `.vtk` of the spheres).
    #[serde(default = "xml")]
    pub vtk_format: String,
    /// Steps between two LIGGGHTS dumps (`dump custom` of the spheres, `dump local` of the
    /// contacts), step 0 included; 0 (the default) is none.
    #[serde(default)]
    pub liggghts_every: u64,
}

fn xml() -> String {
    "xml".into()
}

/// `[sweep]`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepFile {
    /// `grid`: every combination of the lists; `zip`: the i-th value of every list together.
    #[serde(default)]
    pub mode: SweepMode,
    /// Each parameter's values. A name with dots (`pair.0.friction`) is a field of this file
    /// set to each value; a plain name is a parameter that expressions (`"= ..."`) read.
    #[serde(default)]
    pub values: BTreeMap<String, Vec<Real>>,
}

/// How a sweep's lists combine.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SweepMode {
    /// Every combination.
    #[default]
    Grid,
    /// Lists of one length, taken together.
    Zip,
}

/// `[[observe]]`: one observable and its bounds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObservableFile {
    /// What is measured (see [`super::observables::Quantity`]).
    pub quantity: String,
    /// Largest relative difference per reference code (`liggghts`, `yade`) or closed form
    /// (`closed-form`); a code left out is reported, not tested.
    #[serde(default)]
    pub tolerance: BTreeMap<String, Bound>,
}

/// A tolerance: a number, or a bound derived from the case by name.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Bound {
    /// A relative tolerance.
    Value(Real),
    /// `lever-arm`: delta_max / 2R of the first impact (sphere 0 on the first wall, or on
    /// sphere 1), the size of YADE's r - delta lever against a wall and LAMMPS's r (see
    /// `harness::codes`) against r - delta/2; `report`: compared and reported, not tested.
    Named(String),
}
