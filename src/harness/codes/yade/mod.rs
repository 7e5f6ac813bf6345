//! YADE 2023.02a: the script written from a [`Case`], its initial-state file, and the parser of
//! the state export its PyRunner writes.
//!
//! Conventions that differ from gbpm and LIGGGHTS, and how the script handles them:
//! - **Leapfrog.** NewtonIntegrator stores velocities at half steps: after step n, `pos` is
//!   x_n and `vel` is v_{n-1/2}. Velocity Verlet in `fix nve/sphere` order evaluates forces
//!   with the same half-step velocities, so both are one scheme; only start and output differ.
//!   The script starts from vel = v0 - dt/2 g (no contact at t = 0, so the initial
//!   acceleration is gravity), and its PyRunner, placed between InteractionLoop and
//!   NewtonIntegrator, exports x_n with the on-step velocity v_n = v_{n-1/2} + dt/2 a_n.
//! - **Stiffness.** ViscElMat's kn, ks, cn, cs are per material; a contact gets
//!   1 / (1/k1 + 1/k2). The script gives spheres and walls twice the contact values.
//! - **Friction** is an angle: frictionAngle = atan(mu).
//! - **Normal force** is always clamped at zero (LIGGGHTS `limitForce on`); a pair touches
//!   while the overlap is >= 0 (LIGGGHTS: > 0).
//! - **Tangential spring.** YADE keeps the shear *force*, rotates it with the normal and
//!   also about the normal by the mean spin (twist); LIGGGHTS projects the shear
//!   displacement and has no twist term. The collision cases keep spins normal to the plane of
//!   motion, where the twist vanishes.
//! - **Wall lever arm.** YADE's contact point on a wall is the sphere centre projected on the
//!   plane, lever r - delta; LIGGGHTS and gbpm use r - delta/2. Normal motion against a flat
//!   wall does not feel it; the tangential velocity and spin do, by O(delta / r).
//! - **Hertz** (FrictMat + MindlinPhys): kn and the damping of LIGGGHTS's `model hertz` when
//!   betan = betas = sqrt(5/6) (-ln e) / sqrt(ln^2 e + pi^2); the tangential force is
//!   incremental with the current ks (LIGGGHTS: ks times the stored displacement).
//! - **Hertz against a wall** takes R = r/2: `Ig2_Wall_Sphere_ScGeom` gives the wall the
//!   sphere's radius and `Ip2_FrictMat_FrictMat_MindlinPhys` combines the two as r r/(r + r);
//!   LIGGGHTS and gbpm take R = r. Overlap and duration grow by 2^(1/5), the force falls by
//!   2^(-1/5), the restitution is unchanged (tested). A per-interaction MindlinPhys made in a
//!   PyRunner reproduces LIGGGHTS to 1e-15, but YADE frees Python-made physics without the
//!   GIL unless each is kept alive from Python; not adopted.
//! - **Several materials**: friction is the smaller angle, Hooke stiffnesses combine in series,
//!   Hertz takes one restitution; a case whose pair values break those rules is refused.
//! - **Damping.** NewtonIntegrator's default damping is 0.2; the script sets 0.
//! - **Meshes** are facets, one interaction per facet touched: a sphere on an edge or a vertex
//!   shared by several facets is pushed once per facet (gbpm and LIGGGHTS: once).
//! - Body ids: walls (planes, facets) come first in YADE; the export gives gbpm's sphere ids.

mod code;

use super::outputs::{
    DumpAtom, Frame, Outputs, PairFrame, Thermo, at, ends_with_newline, finite, integer,
    read_output, read_utf8,
};
use crate::case::Case;
use crate::contact::model::normal::YadeLaw;
use crate::walls::Shape;
use crate::{Error, Real, Result, Vec3};
pub use code::Yade;
use std::fmt::Write as _;
use std::path::Path;

/// The script's file name.
pub const SCRIPT: &str = "script.py";
/// The initial state gbpm writes for the script.
pub const INITIAL: &str = "initial.txt";
/// The state export.
pub const FRAMES: &str = "frames.txt";
/// Kinetic energies over time.
pub const THERMO: &str = "thermo.txt";
/// The stepping loop's wall time.
pub const TIMING: &str = "timing.txt";
/// `step seconds` of every thermo row, where the case asks for the clock ([`Case::clock`]).
pub const CLOCK: &str = "clock.txt";

/// Writes the script and its initial state into `dir`; a case whose pair values YADE cannot
/// express (its materials combine per-material values) is an error that says which.
pub fn write_script(case: &Case, dir: &Path) -> Result<()> {
    if case.materials.conventions != crate::contact::Conventions::Liggghts {
        return Err(Error::NotExpressible {
            code: "yade",
            reason: "the case follows LAMMPS's lever arms and spring ([model] conventions)".into(),
        });
    }
    let law = (case.materials.normal.yade()).ok_or_else(|| Error::NotExpressible {
        code: "yade",
        reason: format!(
            "YADE has no law for the normal model `{}`",
            case.materials.normal
        ),
    })?;
    let materials = yade_materials(case, law)?;
    yade_walls(case)?;
    if case.domain.periodic.iter().any(|&p| p) {
        // YADE's periodic cell repeats along all three axes: a box periodic along some
        // only would need its other faces as walls inside the cell, not written yet.
        return Err(Error::NotExpressible {
            code: "yade",
            reason: format!(
                "{}: periodic boundaries are not written for YADE (its cell repeats along \
                 every axis)",
                case.name
            ),
        });
    }
    if let Some(k) = (case.insertions.iter()).position(|i| i.radius.fractions().is_empty()) {
        return Err(Error::NotExpressible {
            code: "yade",
            reason: format!("insert {k}: a uniform radius draw is not written for YADE"),
        });
    }
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    let p = &case.particles;
    let mut init = String::from(
        "# id x y z vx vy vz wx wy wz radius material (on-step velocities at t = 0)\n",
    );
    for i in 0..p.len() {
        let _ = write!(init, "{i}");
        for v in [&p.position[i], &p.velocity[i], &p.omega[i]] {
            for c in v.iter() {
                let _ = write!(init, " {c:.17e}");
            }
        }
        let _ = writeln!(init, " {:.17e} {}", p.radius[i], p.material[i]);
    }
    let path = dir.join(INITIAL);
    std::fs::write(&path, init).map_err(|e| Error::io(&path, e))?;
    let path = dir.join(SCRIPT);
    std::fs::write(&path, script(case, &materials, law)).map_err(|e| Error::io(&path, e))
}

/// What YADE is given per material: the friction coefficient (YADE takes the smaller angle
/// of a contact's two materials) and, for Hooke, the stiffnesses and dampings that contacts
/// combine in series, 1 / (1/x_a + 1/x_b).
struct YadeMaterial {
    friction: Real,
    /// kn, ks, cn, cs.
    springs: [Real; 4],
}

/// YADE's per-material values of `case`: from each material's pair with itself where two of
/// its spheres meet (twice the contact values), else from its pair with the first material
/// already set that it meets (the series solved for it); then every pair that meets must be
/// what YADE's rules give. Pairs that never meet (two walls) are free.
/// How a wall goes into the script.
enum YadeWall {
    /// `utils.wall(position, axis)`.
    Plane(Real, usize),
    /// One `utils.facet` per triangle, moved by a kinematic engine when the wall moves.
    Facets(
        std::sync::Arc<crate::mesh::TriMesh>,
        Option<crate::walls::Motion>,
    ),
}

/// Each wall as a YADE `utils.wall` (still axis-aligned planes) or facets (meshes; YADE makes
/// one interaction per facet touched, with no look at the neighbours), a moving mesh turned by
/// a `RotationEngine` about its pivot or carried by a `TranslationEngine` (one of the two:
/// YADE's rotation turns about a fixed point). Other shapes and moving planes are refused.
fn yade_walls(case: &Case) -> Result<Vec<YadeWall>> {
    (case.walls.iter().enumerate())
        .map(|(k, w)| match &w.shape {
            Shape::AxisPlane { axis, position, .. } if w.motion.is_still() => {
                Ok(YadeWall::Plane(*position, *axis))
            }
            Shape::Mesh(mesh) if w.motion.is_still() => Ok(YadeWall::Facets(mesh.clone(), None)),
            Shape::Mesh(mesh)
                if w.motion.velocity == Vec3::zeros()
                    || w.motion.angular_velocity == Vec3::zeros() =>
            {
                Ok(YadeWall::Facets(mesh.clone(), Some(w.motion)))
            }
            _ => Err(Error::NotExpressible {
                code: "yade",
                reason: format!(
                    "wall {k} ({}): only still axis-aligned planes (`utils.wall`) and meshes (facets) that translate or turn are written for YADE",
                    w.describe()
                ),
            }),
        })
        .collect()
}

fn yade_materials(case: &Case, law: YadeLaw) -> Result<Vec<YadeMaterial>> {
    let m = &case.materials;
    let n = m.len();
    let refuse = |a: usize, b: usize, what: String| Error::NotExpressible {
        code: "yade",
        reason: format!(
            "{}: the pair ({}, {}): {what}",
            case.name, m.list[a].name, m.list[b].name
        ),
    };
    let springs = |v: &crate::case::materials::PairValues| {
        let gt = if m.tangential_damping { v.gamma_t } else { 0.0 };
        [v.kn, v.kt, v.gamma_n, gt]
    };
    let mut set: Vec<Option<YadeMaterial>> = (0..n)
        .map(|a| {
            m.meets(a, a).then(|| YadeMaterial {
                friction: m.pair(a, a).friction,
                springs: springs(m.pair(a, a)).map(|x| 2.0 * x),
            })
        })
        .collect();
    for a in 0..n {
        if set[a].is_some() {
            continue;
        }
        let partner = (0..n).find(|&b| m.meets(a, b) && set[b].is_some());
        let value = match partner {
            Some(b) => {
                let kb = &set[b].as_ref().expect("a set partner").springs;
                let kab = springs(m.pair(a, b));
                // 1/k_ab = 1/k_a + 1/k_b, so k_a = 1 / (1/k_ab - 1/k_b); 0 stays 0.
                let mut k = [0.0; 4];
                for i in 0..4 {
                    k[i] = if kab[i] == 0.0 {
                        0.0
                    } else {
                        1.0 / (1.0 / kab[i] - 1.0 / kb[i])
                    };
                }
                YadeMaterial {
                    friction: m.pair(a, b).friction,
                    springs: k,
                }
            }
            None => YadeMaterial {
                friction: m.pair(a, a).friction,
                springs: springs(m.pair(a, a)).map(|x| 2.0 * x),
            },
        };
        set[a] = Some(value);
    }
    let set: Vec<YadeMaterial> = set
        .into_iter()
        .map(|v| v.expect("every material set"))
        .collect();
    let first_restitution = (0..n * n)
        .find(|&k| m.meets(k / n, k % n))
        .map(|k| m.pairs[k].restitution);
    for a in 0..n {
        for b in a..n {
            if !m.meets(a, b) {
                continue;
            }
            let ab = m.pair(a, b);
            let (fa, fb) = (set[a].friction, set[b].friction);
            if ab.friction != fa.min(fb) {
                return Err(refuse(
                    a,
                    b,
                    format!(
                        "YADE takes the smaller of the two materials' frictions, and the pairs give {} a friction of {fa} and {} one of {fb}, where this pair has {}",
                        m.list[a].name, m.list[b].name, ab.friction
                    ),
                ));
            }
            match law {
                YadeLaw::ViscEl => {
                    let names = ["kn", "kt", "gamma_n", "gamma_t"];
                    for (i, want) in springs(ab).into_iter().enumerate() {
                        let (x, y) = (set[a].springs[i], set[b].springs[i]);
                        let got = if x == 0.0 || y == 0.0 {
                            0.0
                        } else {
                            x * y / (x + y)
                        };
                        if !(x >= 0.0 && y >= 0.0) || (got - want).abs() > 1e-12 * want.abs() {
                            return Err(refuse(
                                a,
                                b,
                                format!(
                                    "YADE combines per-material {0} in series, and the other pairs fix them so that this pair's {0} would be {got}, not {want}",
                                    names[i]
                                ),
                            ));
                        }
                    }
                }
                YadeLaw::Mindlin if Some(ab.restitution) != first_restitution => {
                    return Err(refuse(
                        a,
                        b,
                        "YADE's Hertz takes one restitution for every pair that meets".into(),
                    ));
                }
                YadeLaw::Mindlin => {}
            }
        }
    }
    Ok(set)
}

fn script(case: &Case, yade: &[YadeMaterial], law: YadeLaw) -> String {
    let c = &case.materials;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# YADE 2023.02a script written by gbpm for case {}; run: yade -n -j1 -x {SCRIPT}",
        case.name
    );
    s.push_str("import math, time\nfrom yade import *\nfrom yade import utils\n\n");
    let _ = writeln!(
        s,
        "DT = {:.17e}\nSTEPS = {}\nDUMP = {}\nFRAME = {}",
        case.dt,
        case.steps,
        case.dump_every,
        case.frame_every()
    );
    let g = case.gravity;
    let _ = writeln!(s, "G = Vector3({:.17e}, {:.17e}, {:.17e})", g.x, g.y, g.z);
    s.push_str("MATS = []\n");
    for (k, (mat, y)) in c.list.iter().zip(yade).enumerate() {
        let _ = writeln!(s, "# material {k}: {}", mat.name);
        match law {
            YadeLaw::ViscEl => {
                let [kn, ks, cn, cs] = y.springs;
                let _ = writeln!(
                    s,
                    "# Per-material values: contacts combine them in series (twice the contact values for one material).\n\
                     MATS.append(O.materials.append(ViscElMat(kn={kn:.17e}, ks={ks:.17e}, cn={cn:.17e}, cs={cs:.17e}, frictionAngle=math.atan({:.17e}), density={:.17e})))",
                    y.friction, mat.density
                );
            }
            YadeLaw::Mindlin => {
                let _ = writeln!(
                    s,
                    "MATS.append(O.materials.append(FrictMat(young={:.17e}, poisson={:.17e}, frictionAngle=math.atan({:.17e}), density={:.17e})))",
                    mat.youngs_modulus, mat.poisson_ratio, y.friction, mat.density
                );
            }
        }
    }
    match law {
        YadeLaw::ViscEl => {
            s.push_str("IP2 = Ip2_ViscElMat_ViscElMat_ViscElPhys()\nLAW2 = Law2_ScGeom_ViscElPhys_Basic()\n");
        }
        YadeLaw::Mindlin => {
            let _ = writeln!(
                s,
                "LN_E = math.log({:.17e})\n\
                 # LIGGGHTS's damping: 2 sqrt(5/6) |beta| sqrt(S m*), beta = ln e / sqrt(ln^2 e + pi^2).\n\
                 BETA = math.sqrt(5.0/6.0) * (-LN_E) / math.sqrt(LN_E**2 + math.pi**2)",
                (0..c.len() * c.len())
                    .find(|&k| c.meets(k / c.len(), k % c.len()))
                    .map_or(c.pairs[0].restitution, |k| c.pairs[k].restitution)
            );
            let betas = if c.tangential_damping { "BETA" } else { "0.0" };
            let _ = writeln!(
                s,
                "IP2 = Ip2_FrictMat_FrictMat_MindlinPhys(betan=BETA, betas={betas})\nLAW2 = Law2_ScGeom_MindlinPhys_Mindlin()"
            );
        }
    }
    let mut bodies = 0;
    // The kinematic engines of the moving facets, run before NewtonIntegrator moves them.
    let mut engines = String::new();
    // The facets of the first turning wall and its pivot, whose torque the export writes.
    let turning = crate::walls::first_turning(&case.walls);
    let mut torque_of = None;
    for (k, (w, yade_wall)) in
        (case.walls.iter().zip(yade_walls(case).unwrap_or_default())).enumerate()
    {
        match yade_wall {
            YadeWall::Plane(position, axis) => {
                let _ = writeln!(
                    s,
                    "O.bodies.append(utils.wall({position:.17e}, axis={axis}, sense=0, material=MATS[{}]))",
                    w.material
                );
                bodies += 1;
            }
            YadeWall::Facets(mesh, motion) => {
                let first = bodies;
                let v = mesh.vertices();
                for t in mesh.triangles() {
                    let [a, b, c] = t.map(|i| v[i as usize]);
                    let _ = writeln!(
                        s,
                        "O.bodies.append(utils.facet([Vector3({:.17e}, {:.17e}, {:.17e}), Vector3({:.17e}, {:.17e}, {:.17e}), Vector3({:.17e}, {:.17e}, {:.17e})], fixed=True, material=MATS[{}]))",
                        a.x, a.y, a.z, b.x, b.y, b.z, c.x, c.y, c.z, w.material
                    );
                    bodies += 1;
                }
                let ids = format!("list(range({first}, {bodies}))");
                let vec = |v: Vec3| format!("Vector3({:.17e}, {:.17e}, {:.17e})", v.x, v.y, v.z);
                if turning == Some(k) {
                    torque_of = Some(format!("TURNING = ({ids}, {})", vec(w.motion.pivot)));
                }
                match motion {
                    Some(m) if m.angular_velocity != Vec3::zeros() => {
                        let omega = m.angular_velocity;
                        let _ = writeln!(
                            engines,
                            "    RotationEngine(ids={ids}, rotationAxis={}, angularVelocity={:.17e}, rotateAroundZero=True, zeroPoint={}),",
                            vec(omega.normalize()),
                            omega.norm(),
                            vec(m.pivot)
                        );
                    }
                    Some(m) => {
                        let _ = writeln!(
                            engines,
                            "    TranslationEngine(ids={ids}, translationAxis={}, velocity={:.17e}),",
                            vec(m.velocity.normalize()),
                            m.velocity.norm()
                        );
                    }
                    None => {}
                }
            }
        }
    }
    if case.has_flow() {
        flow_engines(case, &mut engines);
    }
    // Wall bodies (planes and facets) come first; the spheres' YADE ids start here.
    let _ = writeln!(s, "NW = {bodies}");
    // A turning mesh's torque about its pivot, from its facets' forces and torques (each
    // about the facet's centroid), after the spheres' `ke rke` on each thermo row.
    let torque = match &torque_of {
        Some(line) => format!(
            "{line}\ndef torque():\n    t = Vector3(0, 0, 0)\n    for i in TURNING[0]:\n        \
             t += O.forces.t(i) + (O.bodies[i].state.pos - TURNING[1]).cross(O.forces.f(i))\n    \
             return ' %r %r %r' % (t[0], t[1], t[2])\n"
        ),
        // Without one, the script is as it was before torques were written (its recordings
        // stay valid).
        None => String::new(),
    };
    s.push_str(&torque);
    s.push_str(
        r#"ids = []
for line in open('initial.txt'):
    if line.startswith('#'): continue
    f = [float(v) for v in line.split()]
    b = O.bodies.append(utils.sphere(Vector3(f[1], f[2], f[3]), f[10], material=MATS[int(f[11])]))
    # Leapfrog start: v_{-1/2} = v0 - dt/2 a0, with a0 = g (no contact at t = 0).
    O.bodies[b].state.vel = Vector3(f[4], f[5], f[6]) - 0.5 * DT * G
    O.bodies[b].state.angVel = Vector3(f[7], f[8], f[9])
    ids.append(b)

frames = open('frames.txt', 'w')
thermo = open('thermo.txt', 'w')
def export():
    # Between InteractionLoop and NewtonIntegrator of step n: pos = x_n, vel = v_{n-1/2},
    # forces and contacts at x_n. On-step velocities: v_n = v_{n-1/2} + dt/2 a_n.
    n = O.iter
    frame = n % FRAME == 0
    ke = rke = 0.0
    rows = []
    for k, b in enumerate(ids):
        s = O.bodies[b].state
        v = s.vel + 0.5 * DT * (O.forces.f(b) / s.mass + G)
        w = s.angVel + 0.5 * DT * O.forces.t(b) / s.inertia[0]
        ke += 0.5 * s.mass * v.dot(v)
        rke += 0.5 * s.inertia[0] * w.dot(w)
        if frame:
            rows.append('%d %r %r %r %r %r %r %r %r %r %r' % (k, s.pos[0], s.pos[1], s.pos[2], v[0], v[1], v[2], w[0], w[1], w[2], O.bodies[b].shape.radius))
    thermo.write('%d %r %r\n' % (n, ke, rke))
    if frame:
        frames.write('frame %d %d\n' % (n, len(rows)))
        frames.write('\n'.join(rows) + '\n')
        pairs = sorted((min(i.id1, i.id2) - NW, max(i.id1, i.id2) - NW) for i in O.interactions
                       if i.isReal and i.id1 >= NW and i.id2 >= NW and i.geom.penetrationDepth > 0)
        frames.write('pairs %d %d\n' % (n, len(pairs)))
        for a, b in pairs:
            frames.write('%d %d\n' % (a, b))

O.engines = [
    ForceResetter(),
    InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Wall_Aabb()FACET_BOUND]),
    InteractionLoop([Ig2_Sphere_Sphere_ScGeom(), Ig2_Wall_Sphere_ScGeom()FACET_GEOM], [IP2], [LAW2]),
    PyRunner(command='export()', iterPeriod=DUMP, initRun=True),
KINEMATIC    NewtonIntegrator(damping=0.0, gravity=G),
]
O.dt = DT
start = time.time()
# One step more, so that the export of step STEPS (before its integration) happens.
O.run(STEPS + 1, True)
elapsed = time.time() - start
frames.close()
thermo.close()
open('timing.txt', 'w').write('%r\n' % elapsed)
"#,
    );
    // The facet functors only when there are facets (the other scripts stay as recorded).
    let facets = case.walls.iter().any(|w| matches!(w.shape, Shape::Mesh(_)));
    let (bound, geom) = match facets {
        true => (", Bo1_Facet_Aabb()", ", Ig2_Facet_Sphere_ScGeom()"),
        false => ("", ""),
    };
    let s = match torque_of {
        Some(_) => s.replace(
            "thermo.write('%d %r %r\\n' % (n, ke, rke))",
            "thermo.write('%d %r %r%s\\n' % (n, ke, rke, torque()))",
        ),
        None => s,
    };
    // Spheres that come and go: the energies over every sphere in the run, then its count
    // and the mass the limiter removed, after `ke rke` (the frames are not read).
    let s = match case.has_flow() {
        true => s
            .replace(
                "    for k, b in enumerate(ids):",
                "    spheres = [b.id for b in O.bodies if isinstance(b.shape, Sphere)]\n    \
                 for k, b in enumerate(spheres):",
            )
            .replace("thermo.write('%d %r %r", "thermo.write('%d %r %r %d %r")
            .replace(
                "% (n, ke, rke",
                "% (n, ke, rke, len(spheres), limiter.mDeleted",
            )
            // With no sphere at the start, YADE would set the collider's Verlet distance to 0
            // (a sort every step): the decks' skin instead.
            .replace(
                "Bo1_Wall_Aabb()FACET_BOUND])",
                &format!(
                    "Bo1_Wall_Aabb()FACET_BOUND], verletDist={:.17e})",
                    case.skin()
                ),
            ),
        false => s,
    };
    // The wall clock of every thermo row, in a file of its own (the bench's speed over time).
    let s = match case.clock {
        true => s
            .replace(
                "thermo = open('thermo.txt', 'w')\n",
                "thermo = open('thermo.txt', 'w')\nclock = open('clock.txt', 'w')\n",
            )
            .replace(
                "    if frame:\n        frames.write",
                "    clock.write('%d %r\\n' % (n, time.time() - start))\n    if frame:\n        frames.write",
            )
            .replace("thermo.close()\n", "thermo.close()\nclock.close()\n"),
        false => s,
    };
    s.replace("FACET_BOUND", bound)
        .replace("FACET_GEOM", geom)
        .replace("KINEMATIC", &engines)
}

/// A `BoxFactory` per insertion (the same box, mass rate, count, speed along the velocity's
/// direction and radii; YADE draws its own positions and inserts every step the mass due:
/// statistics only) and a `DomainLimiter` on the domain, which erases a sphere past any face
/// (as LIGGGHTS loses it) and counts the mass it removed.
fn flow_engines(case: &Case, engines: &mut String) {
    let vec = |v: Vec3| format!("Vector3({:.17e}, {:.17e}, {:.17e})", v.x, v.y, v.z);
    for (k, ins) in case.insertions.iter().enumerate() {
        let speed = ins.velocity.norm();
        let normal = match speed > 0.0 {
            true => ins.velocity / speed,
            false => Vec3::new(0.0, 0.0, -1.0),
        };
        let fractions = ins.radius.fractions();
        let radii = match &fractions[..] {
            [(r, _)] => format!("rMin={r:.17e}, rMax={r:.17e}"),
            _ => {
                let mut below = 0.0;
                let sizes: Vec<String> = fractions
                    .iter()
                    .map(|(r, _)| format!("{:.17e}", 2.0 * r))
                    .collect();
                let cum: Vec<String> = (fractions.iter())
                    .map(|(_, f)| {
                        below += f;
                        format!("{below:.17e}")
                    })
                    .collect();
                format!(
                    "PSDsizes=[{}], PSDcum=[{}], PSDcalculateMass=False",
                    sizes.join(", "),
                    cum.join(", ")
                )
            }
        };
        let _ = writeln!(
            engines,
            "    BoxFactory(maxParticles={}, extents={}, center={}, vMin={speed:.17e}, \
             vMax={speed:.17e}, vAngle=0, normal={}, massFlowRate={:.17e}, {radii}, \
             materialId=MATS[{}], maxAttempt={}, stopIfFailed=False, silent=True, label='ins{k}'),",
            ins.count,
            vec(0.5 * (ins.max - ins.min)),
            vec(0.5 * (ins.max + ins.min)),
            vec(normal),
            ins.rate * ins.mean_mass(),
            ins.material,
            ins.attempts,
        );
    }
    let _ = writeln!(
        engines,
        "    DomainLimiter(lo={}, hi={}, iterPeriod=1, label='limiter'),",
        vec(case.domain.min),
        vec(case.domain.max)
    );
}

/// Parses the export of a YADE run in `dir`: `frames.txt` (each frame's spheres, ids 0..n once
/// each, finite values, then its contact pairs, two different ids each, each pair once),
/// `thermo.txt` (`step ke rke`, finite) and `timing.txt`. Steps increase in each file; an
/// empty or truncated file, or any malformed line, is an error naming the file and the line.
pub fn read_outputs(case: &Case, dir: &Path) -> Result<Outputs> {
    let n = case.particles.len();
    let path = dir.join(FRAMES);
    let text = read_output(&path, "frame")?;
    let bad = |line: usize, reason: String| at(&path, line, reason);
    let lines: Vec<&str> = text.lines().collect();
    let mut out = Outputs::default();
    // A case whose spheres come and go: its frames are not read (ids change).
    let mut k = if case.has_flow() { lines.len() } else { 0 };
    let header = |k: usize, word: &str| -> Result<(u64, usize)> {
        let f: Vec<&str> = lines
            .get(k)
            .map(|l| l.split_whitespace().collect())
            .unwrap_or_default();
        match f[..] {
            [w, step, count] if w == word => Ok((
                step.parse()
                    .map_err(|_| bad(k + 1, format!("bad step `{step}`")))?,
                count
                    .parse()
                    .map_err(|_| bad(k + 1, format!("bad count `{count}`")))?,
            )),
            _ => Err(bad(
                k + 1,
                format!(
                    "expected `{word} STEP COUNT`, found `{}` (truncated?)",
                    lines.get(k).unwrap_or(&"end of file")
                ),
            )),
        }
    };
    while k < lines.len() {
        let (step, count) = header(k, "frame")?;
        if let Some(prev) = out.frames.last().map(|f| f.step)
            && step <= prev
        {
            return Err(bad(
                k + 1,
                format!(
                    "step {step} after step {prev}: steps must increase (a frame written twice or out of order)"
                ),
            ));
        }
        if count != n {
            return Err(bad(
                k + 1,
                format!("step {step}: {count} spheres, expected {n}"),
            ));
        }
        let mut atoms = Vec::with_capacity(count);
        let mut seen: Vec<Option<usize>> = vec![None; n];
        for j in 0..count {
            let line = k + 2 + j;
            let f: Vec<&str> = lines
                .get(line - 1)
                .ok_or_else(|| {
                    bad(
                        line,
                        format!("step {step}: file ends after {j} of {count} spheres"),
                    )
                })?
                .split_whitespace()
                .collect();
            if f.len() != 11 {
                return Err(bad(
                    line,
                    format!(
                        "expected 11 columns (id x y z vx vy vz wx wy wz radius), found {}",
                        f.len()
                    ),
                ));
            }
            let id = integer(&path, line, "id", f[0])?;
            if id >= n {
                return Err(bad(
                    line,
                    format!(
                        "step {step}: id {id} is out of range: the case has {n} spheres, ids from 0"
                    ),
                ));
            }
            if let Some(first) = seen[id].replace(line) {
                return Err(bad(
                    line,
                    format!("step {step}: id {id} appears twice (first at line {first})"),
                ));
            }
            const NAMES: [&str; 11] = [
                "id", "x", "y", "z", "vx", "vy", "vz", "wx", "wy", "wz", "radius",
            ];
            let value = |a: usize| finite(&path, line, NAMES[a], f[a]);
            let v = |a: usize| -> Result<Vec3> {
                Ok(Vec3::new(value(a)?, value(a + 1)?, value(a + 2)?))
            };
            let radius = value(10)?;
            if radius <= 0.0 {
                return Err(bad(line, format!("radius `{radius}` is not positive")));
            }
            atoms.push(DumpAtom {
                id,
                radius,
                position: v(1)?,
                velocity: v(4)?,
                omega: v(7)?,
            });
        }
        atoms.sort_by_key(|a| a.id);
        k += 1 + count;
        let (pstep, pcount) = header(k, "pairs")?;
        if pstep != step {
            return Err(bad(
                k + 1,
                format!("the pairs of step {pstep} follow the frame of step {step}"),
            ));
        }
        // The count is the file's word: never allocate more than its lines can hold.
        let mut pairs = Vec::with_capacity(pcount.min(lines.len()));
        let mut seen = std::collections::HashMap::new();
        for j in 0..pcount {
            let line = k + 2 + j;
            let f: Vec<&str> = lines
                .get(line - 1)
                .ok_or_else(|| {
                    bad(
                        line,
                        format!("step {pstep}: file ends after {j} of {pcount} pairs"),
                    )
                })?
                .split_whitespace()
                .collect();
            let [a, b] = f[..] else {
                return Err(bad(
                    line,
                    format!("expected two sphere ids, found {} fields", f.len()),
                ));
            };
            let (a, b) = (
                integer(&path, line, "id", a)?,
                integer(&path, line, "id", b)?,
            );
            if a >= n || b >= n || a == b {
                return Err(bad(
                    line,
                    format!(
                        "step {step}: the pair ({a}, {b}) is not two different spheres of the case's {n}, ids from 0"
                    ),
                ));
            }
            let pair = (a.min(b), a.max(b));
            if let Some(first) = seen.insert(pair, line) {
                return Err(bad(
                    line,
                    format!(
                        "step {step}: the pair ({a}, {b}) appears twice (first at line {first})"
                    ),
                ));
            }
            pairs.push(pair);
        }
        pairs.sort_unstable();
        k += 1 + pcount;
        out.frames.push(Frame { step, atoms });
        out.pairs.push(PairFrame { step: pstep, pairs });
    }
    ends_with_newline(&path, &text)?;
    let path = dir.join(THERMO);
    let text = read_output(&path, "kinetic energy")?;
    for (line, row) in text.lines().enumerate() {
        let line = line + 1;
        let mut fields = row.split_whitespace().collect::<Vec<_>>();
        // A case whose spheres come and go writes its count and the mass removed after rke.
        let (atoms, discharged) = match (case.has_flow(), fields.len()) {
            (true, 5 | 8) => {
                let (a, d) = (fields[3], fields[4]);
                fields.drain(3..5);
                (
                    integer(&path, line, "sphere count", a)?,
                    finite(&path, line, "discharged", d)?,
                )
            }
            (true, _) => {
                return Err(at(
                    &path,
                    line,
                    "expected `step ke rke atoms discharged [tx ty tz]`",
                ));
            }
            (false, _) => (0, 0.0),
        };
        let (s, ke, rke, torque) = match fields[..] {
            [s, ke, rke] => (s, ke, rke, None),
            [s, ke, rke, x, y, z] => (s, ke, rke, Some([x, y, z])),
            _ => return Err(at(&path, line, "expected `step ke rke [tx ty tz]`")),
        };
        let turning_wall_torque = match torque {
            Some(t) => {
                let mut m = [0.0; 3];
                for (c, v) in m.iter_mut().zip(t) {
                    *c = finite(&path, line, "torque", v)?;
                }
                Some(m)
            }
            None => None,
        };
        let step = integer(&path, line, "step", s)? as u64;
        if let Some(prev) = out.thermo.last().map(|t| t.step)
            && step <= prev
        {
            return Err(at(
                &path,
                line,
                format!("step {step} after step {prev}: steps must increase"),
            ));
        }
        out.thermo.push(Thermo {
            step,
            kinetic_energy: finite(&path, line, "ke", ke)?,
            rotational_energy: finite(&path, line, "rke", rke)?,
            atoms,
            discharged_mass_kg: discharged,
            turning_wall_torque,
            wall_clock_s: None,
        });
    }
    ends_with_newline(&path, &text)?;
    if case.clock {
        read_clock(&dir.join(CLOCK), &mut out.thermo)?;
    }
    let path = dir.join(TIMING);
    let text = read_utf8(&path)?;
    if text.trim().is_empty() {
        return Err(Error::Format {
            path,
            reason: "no wall time: the run did not finish".into(),
        });
    }
    out.wall_time_s = finite(&path, 1, "wall time", text.trim())?;
    if out.wall_time_s < 0.0 {
        return Err(at(&path, 1, "a negative wall time"));
    }
    ends_with_newline(&path, &text)?;
    Ok(out)
}

/// Sets each thermo row's wall clock from `clock.txt` (`step seconds`, one line per row, in
/// the same order).
fn read_clock(path: &Path, thermo: &mut [Thermo]) -> Result<()> {
    let text = read_output(path, "clock")?;
    let lines: Vec<&str> = text.lines().collect();
    if lines.len() != thermo.len() {
        return Err(at(
            path,
            lines.len(),
            format!(
                "{} clock rows for {} thermo rows",
                lines.len(),
                thermo.len()
            ),
        ));
    }
    for (k, (row, t)) in lines.iter().zip(thermo.iter_mut()).enumerate() {
        let (line, bad) = (k + 1, "expected `step seconds`");
        let [step, s] = row.split_whitespace().collect::<Vec<_>>()[..] else {
            return Err(at(path, line, bad));
        };
        if integer(path, line, "step", step)? as u64 != t.step {
            return Err(at(
                path,
                line,
                format!("step {step} where thermo has {}", t.step),
            ));
        }
        t.wall_clock_s = Some(finite(path, line, "seconds", s)?);
    }
    ends_with_newline(path, &text)
}
