//! Observables: what a case compares, each computed one way from any code's outputs (gbpm's,
//! LIGGGHTS's, YADE's), and, where one exists, its closed form.
//!
//! Kinds, by what is physically meaningful (SPEC section 5):
//! - trajectories, frame by frame (few bodies, short times): the largest difference over
//!   every dump, of position / R, velocity / v0, spin / (v0 / R);
//! - contact sets per dump, and the chaos horizon (a small cluster);
//! - per-run quantities of an impact, from the first and last frames or the frames between
//!   (restitution, rebound angles, spin, contact duration, overlap, force);
//! - statistics of a fill (bed height, packing, coordination, kinetic energy).

use crate::case::Case;
pub use crate::case::observables::{Observable, Quantity, Target};

use crate::harness::codes::{DumpAtom, Frame, Outputs};
use crate::{Real, Vec3};

/// The scales of a case: the largest radius and initial speed (at least 1 mm/s).
fn scales(case: &Case) -> (Real, Real) {
    let p = &case.particles;
    let v = p
        .velocity
        .iter()
        .map(|v| v.norm())
        .fold(0.0, Real::max)
        .max(1e-3);
    (p.max_radius(), v)
}

/// Frame pairs at the same step. Every frame of either side must have its partner, and there
/// must be as many as the case dumps: a missing, extra or stale frame is an error, never a
/// smaller difference.
pub fn paired<'a>(
    case: &Case,
    a: &'a [Frame],
    b: &'a [Frame],
) -> Result<Vec<(&'a Frame, &'a Frame)>, String> {
    let every = case.frame_every();
    let expected: Vec<u64> = (0..=case.steps).step_by(every as usize).collect();
    for (side, frames) in [("gbpm", a), ("reference", b)] {
        let steps: Vec<u64> = frames.iter().map(|f| f.step).collect();
        if steps != expected {
            let missing: Vec<&u64> = expected
                .iter()
                .filter(|s| !steps.contains(s))
                .take(3)
                .collect();
            let extra: Vec<&u64> = steps
                .iter()
                .filter(|s| !expected.contains(s))
                .take(3)
                .collect();
            return Err(format!(
                "{side} has {} frames where the case dumps {} (every {every} steps to {}); missing {missing:?}, unexpected {extra:?}",
                steps.len(),
                expected.len(),
                case.steps
            ));
        }
        let n = case.particles.len();
        if let Some(f) = frames.iter().find(|f| f.atoms.len() != n) {
            return Err(format!(
                "{side}: step {} holds {} atoms, the case {n}",
                f.step,
                f.atoms.len()
            ));
        }
    }
    Ok(a.iter().zip(b).collect())
}

/// Largest |q(a) - q(b)| over paired frames and atoms.
fn max_difference(pairs: &[(&Frame, &Frame)], q: impl Fn(&DumpAtom) -> Vec3) -> Real {
    let mut worst: Real = 0.0;
    for (fa, fb) in pairs {
        for (x, y) in fa.atoms.iter().zip(&fb.atoms) {
            let d = (q(x) - q(y)).norm();
            // A NaN in either side is the worst difference, never none.
            worst = if d.is_nan() {
                Real::INFINITY
            } else {
                worst.max(d)
            };
        }
    }
    worst
}

/// A trajectory observable between gbpm and a reference: the value (its relative size).
pub fn trajectory(
    q: Quantity,
    case: &Case,
    gbpm: &Outputs,
    reference: &Outputs,
) -> Result<Real, String> {
    let (r, v0) = scales(case);
    let pairs = paired(case, &gbpm.frames, &reference.frames)?;
    // The first wall's normal where sphere 0 starts (a plane's everywhere).
    let n = (case.walls.first())
        .filter(|_| !case.particles.is_empty())
        .map(|w| w.shape.normal_at(&case.particles.position[0]));
    let wall = || n.ok_or_else(|| format!("`{}` needs a wall", q.name()));
    Ok(match q {
        Quantity::Position => max_difference(&pairs, |a| a.position) / r,
        Quantity::Velocity => max_difference(&pairs, |a| a.velocity) / v0,
        Quantity::Spin => max_difference(&pairs, |a| a.omega) * r / v0,
        Quantity::WallNormalPosition => {
            let n = wall()?;
            max_difference(&pairs, |a| n * a.position.dot(&n)) / r
        }
        Quantity::WallNormalVelocity => {
            let n = wall()?;
            max_difference(&pairs, |a| n * a.velocity.dot(&n)) / v0
        }
        Quantity::WallTangentialVelocity => {
            let n = wall()?;
            max_difference(&pairs, |a| a.velocity - n * a.velocity.dot(&n)) / v0
        }
        Quantity::MaxPositionDifference => max_difference(&pairs, |a| a.position) / r,
        Quantity::ChaosHorizon => {
            let threshold = 1e-6 * r;
            let step = pairs.iter().find(|(fa, fb)| {
                fa.atoms.iter().zip(&fb.atoms).any(|(x, y)| {
                    // A NaN difference is never within the threshold.
                    let d = (x.position - y.position).norm();
                    d.is_nan() || d > threshold
                })
            });
            step.map_or(case.steps, |(f, _)| f.step) as Real
        }
        Quantity::ContactSets => {
            let every = case.frame_every();
            let expected = (case.steps / every + 1) as usize;
            for (side, o) in [("gbpm", gbpm), ("reference", reference)] {
                let steps: Vec<u64> = o.pairs.iter().map(|f| f.step).collect();
                let want: Vec<u64> = (0..=case.steps).step_by(every as usize).collect();
                if steps != want {
                    return Err(format!(
                        "{side} has contact pairs at {} dumps where the case has {expected}",
                        steps.len()
                    ));
                }
            }
            let differ = gbpm
                .pairs
                .iter()
                .zip(&reference.pairs)
                .filter(|(a, b)| a.pairs != b.pairs)
                .count();
            differ as Real
        }
        _ => unreachable!("{} is not a trajectory", q.name()),
    })
}

/// The impact geometry of sphere 0 against its target (wall 0 for one sphere with walls,
/// sphere 1 otherwise), from a frame: contact normal n (target to sphere), relative velocity
/// u, contact-point relative velocity c, overlap.
struct Impact {
    n: Vec3,
    u: Vec3,
    c: Vec3,
    overlap: Real,
    omega: Vec3,
}

fn impact(case: &Case, f: &Frame) -> Result<Impact, String> {
    let a = f.atoms.first().ok_or("an empty frame")?;
    let (n, u, c, overlap) = if case.particles.len() == 1 {
        let w = case
            .walls
            .first()
            .ok_or("one sphere and no wall: nothing to hit")?;
        let n = w.shape.normal_at(&a.position);
        let overlap = a.radius - w.shape.distance(&a.position);
        (
            n,
            a.velocity,
            a.velocity + a.omega.cross(&(-a.radius * n)),
            overlap,
        )
    } else if case.particles.len() == 2 {
        let b = &f.atoms[1];
        let d = a.position - b.position;
        let n = d.normalize();
        let u = a.velocity - b.velocity;
        let c = u + a.omega.cross(&(-a.radius * n)) - b.omega.cross(&(b.radius * n));
        (n, u, c, a.radius + b.radius - d.norm())
    } else {
        return Err("impact quantities need one sphere and a wall, or two spheres".into());
    };
    Ok(Impact {
        n,
        u,
        c,
        overlap,
        omega: a.omega,
    })
}

/// The per-run value of `q` from `o`'s outputs.
pub fn value(q: Quantity, case: &Case, o: &Outputs) -> Result<Real, String> {
    use Quantity::*;
    match q {
        BedHeight | PackingFraction | Coordination | KeDecayTime | PeakKineticEnergy | Speed => {
            return statistic(q, case, o);
        }
        ReposeAngle => return repose_angle(case, o),
        DischargeRate => return discharge_rate(case, o),
        DrivingTorque => return driving_torque(case, o),
        _ => {}
    }
    let (first, last) = match (o.frames.first(), o.frames.last()) {
        (Some(f), Some(l)) if f.step == 0 && l.step == case.steps => (f, l),
        _ => {
            return Err(format!(
                "`{}` needs the frames of step 0 and step {}",
                q.name(),
                case.steps
            ));
        }
    };
    let (i0, i1) = (impact(case, first)?, impact(case, last)?);
    let n = i0.n;
    let un = i0.u.dot(&n);
    if un >= 0.0 {
        return Err("sphere 0 does not approach its target at the start".into());
    }
    // The slip direction: of the contact point at the start (Chung & Ooi's sliding analysis).
    let ct = i0.c - n * i0.c.dot(&n);
    let t = (ct.norm() > 0.0).then(|| ct.normalize());
    let need_t = || {
        t.ok_or_else(|| {
            format!(
                "`{}` is undefined: the contact point does not slip at the start",
                q.name()
            )
        })
    };
    let un1 = i1.u.dot(&n);
    Ok(match q {
        Restitution => -un1 / un,
        TangentialRestitution => {
            let t = need_t()?;
            let ut = i0.u.dot(&t);
            if ut == 0.0 {
                return Err(
                    "`tangential-restitution` is undefined: the centre has no tangential velocity"
                        .into(),
                );
            }
            i1.u.dot(&t) / ut
        }
        ReboundAngle => i1.u.dot(&need_t()?).atan2(un1).to_degrees(),
        ContactPointReboundAngle => i1.c.dot(&need_t()?).atan2(un1).to_degrees(),
        FinalSpin => i1.omega.dot(&n.cross(&need_t()?)),
        ContactDuration | MaxOverlap | MaxNormalForce => {
            let series: Vec<(Real, Impact)> = o
                .frames
                .iter()
                .map(|f| Ok((f.step as Real * case.dt, impact(case, f)?)))
                .collect::<Result<_, String>>()?;
            match q {
                MaxOverlap => series.iter().map(|(_, i)| i.overlap).fold(0.0, Real::max),
                MaxNormalForce => series
                    .iter()
                    .map(|(_, i)| normal_force(case, i))
                    .fold(0.0, Real::max),
                _ => duration(&series)?,
            }
        }
        _ => unreachable!(),
    })
}

/// The contact's duration: the first and last crossings of zero overlap, each interpolated
/// linearly between the two dumps around it (the overlap is linear in time where it is zero,
/// the force being zero there).
fn duration(series: &[(Real, Impact)]) -> Result<Real, String> {
    let crossing = |k: usize| {
        let ((t0, a), (t1, b)) = (&series[k], &series[k + 1]);
        t0 + (t1 - t0) * (0.0 - a.overlap) / (b.overlap - a.overlap)
    };
    let start = (0..series.len() - 1)
        .find(|&k| series[k].1.overlap <= 0.0 && series[k + 1].1.overlap > 0.0);
    let end = (0..series.len() - 1)
        .rev()
        .find(|&k| series[k].1.overlap > 0.0 && series[k + 1].1.overlap <= 0.0);
    match (start, end) {
        (Some(s), Some(e)) if e >= s => Ok(crossing(e) - crossing(s)),
        _ => Err(
            "no whole contact between the dumps (it starts before step 0 or lasts past the end)"
                .into(),
        ),
    }
}

/// The normal force of the case's law at an impact state (0 when apart).
fn normal_force(case: &Case, i: &Impact) -> Real {
    if i.overlap <= 0.0 {
        return 0.0;
    }
    let (a, b, m, r) = pair_of(case);
    let law = case.materials.law(a, b);
    let (kn, gn, _, _) = law.coefficients(i.overlap, m, r);
    let f = kn * i.overlap - gn * i.u.dot(&i.n);
    if law.limit_force { f.max(0.0) } else { f }
}

/// Materials of sphere 0 and its target, and their effective mass and radius.
fn pair_of(case: &Case) -> (usize, usize, Real, Real) {
    let p = &case.particles;
    if p.len() == 1 {
        let w = &case.walls[0];
        (
            p.material[0] as usize,
            w.material as usize,
            p.mass[0],
            p.radius[0],
        )
    } else {
        let (m0, m1, r0, r1) = (p.mass[0], p.mass[1], p.radius[0], p.radius[1]);
        (
            p.material[0] as usize,
            p.material[1] as usize,
            m0 * m1 / (m0 + m1),
            r0 * r1 / (r0 + r1),
        )
    }
}

/// The dynamic angle of repose of the bed in a turning drum (the first wall with an angular
/// velocity), degrees: in the plane across the drum's axis, the angle between straight down and
/// the line from the axis to the centroid of the sphere centres, averaged over the frames of the
/// second half of the run (the steady state). For a flat free surface the centroid of the bed,
/// a circular segment, lies on the perpendicular bisector of its chord, so this is the slope of
/// the surface; no fit of a surface that grains jump off, and every grain counts.
fn repose_angle(case: &Case, o: &Outputs) -> Result<Real, String> {
    let drum = crate::walls::first_turning(&case.walls)
        .map(|k| &case.walls[k])
        .ok_or("`repose-angle` needs a turning wall (the drum)")?;
    let axis = drum.motion.angular_velocity.normalize();
    let g = case.gravity - axis * axis.dot(&case.gravity);
    if g.norm() <= 1e-12 * case.gravity.norm().max(1.0) {
        return Err("`repose-angle` needs gravity across the drum's axis".into());
    }
    let down = g.normalize();
    let across = axis.cross(&down);
    let n = case.particles.len();
    let steady: Vec<_> = (o.frames.iter())
        .filter(|f| 2 * f.step >= case.steps)
        .collect();
    if steady.len() < 2 || steady.last().map(|f| f.step) != Some(case.steps) {
        return Err(format!(
            "`repose-angle` needs the frames of the second half of the run up to step {}; {} found",
            case.steps,
            steady.len()
        ));
    }
    let mut sum = 0.0;
    for f in &steady {
        if f.atoms.len() != n {
            return Err(format!(
                "the frame of step {} holds {} atoms, the case {n}",
                f.step,
                f.atoms.len()
            ));
        }
        let centroid = f.atoms.iter().map(|a| a.position).sum::<Vec3>() / n as Real;
        let d = centroid - drum.motion.pivot;
        sum += d.dot(&across).atan2(d.dot(&down)).to_degrees();
    }
    Ok((sum / steady.len() as Real).abs())
}

/// The mean torque that keeps a drum (the first turning wall) turning, N m: minus the torque
/// the spheres exert on it about its pivot, along its angular velocity, averaged over the
/// thermo rows of the second half of the run (the steady state). Positive when the bed resists
/// the turn, as a rolling bed does.
pub fn driving_torque(case: &Case, o: &Outputs) -> Result<Real, String> {
    let drum = crate::walls::first_turning(&case.walls)
        .map(|k| &case.walls[k])
        .ok_or("`driving-torque` needs a turning wall (the drum)")?;
    let axis = drum.motion.angular_velocity.normalize();
    let steady: Vec<_> = (o.thermo.iter())
        .filter(|t| 2 * t.step >= case.steps)
        .collect();
    let torques: Option<Vec<Real>> = (steady.iter())
        .map(|t| t.turning_wall_torque.map(|m| -Vec3::from(m).dot(&axis)))
        .collect();
    match torques {
        Some(t) if t.len() >= 2 => Ok(t.iter().sum::<Real>() / t.len() as Real),
        _ => Err(format!(
            "`driving-torque` needs the turning wall's torque in the thermo rows of the second \
             half ({} rows there; a code that does not report it cannot be compared)",
            steady.len()
        )),
    }
}

pub use crate::case::observables::STEADY_DISCHARGE;

/// The steady discharge rate, kg/s: the least-squares slope of the discharged mass against
/// time over the thermo rows where it lies within [`STEADY_DISCHARGE`] of the mass the run
/// will have held (the initial spheres' and every insertion's count times its mean sphere
/// mass). An error when the run does not discharge that far or no outlet is open.
pub fn discharge_rate(case: &Case, o: &Outputs) -> Result<Real, String> {
    if !case.domain.has_outlets() {
        return Err("`discharge-rate` needs an outlet ([domain] outlets)".into());
    }
    let held = case.particles.mass.iter().sum::<Real>()
        + (case.insertions.iter())
            .map(|i| i.count as Real * i.mean_mass())
            .sum::<Real>();
    let (lo, hi) = (STEADY_DISCHARGE.0 * held, STEADY_DISCHARGE.1 * held);
    let rows: Vec<(Real, Real)> = (o.thermo.iter())
        .filter(|t| (lo..=hi).contains(&t.discharged_mass_kg))
        .map(|t| (t.step as Real * case.dt, t.discharged_mass_kg))
        .collect();
    let reached = o
        .thermo
        .iter()
        .map(|t| t.discharged_mass_kg)
        .fold(0.0, Real::max);
    if reached < hi || rows.len() < 5 {
        return Err(format!(
            "`discharge-rate` needs the discharged mass to pass {:.0} % of the {held:.4e} kg the run \
             holds over five thermo rows or more; it reached {:.1} % ({} rows in the window): \
             run longer",
            100.0 * STEADY_DISCHARGE.1,
            100.0 * reached / held,
            rows.len()
        ));
    }
    let k = rows.len() as Real;
    let (mt, mm) = rows
        .iter()
        .fold((0.0, 0.0), |(a, b), (t, m)| (a + t / k, b + m / k));
    let (sxy, sxx) = rows.iter().fold((0.0, 0.0), |(a, b), (t, m)| {
        (a + (t - mt) * (m - mm), b + (t - mt) * (t - mt))
    });
    Ok(sxy / sxx)
}

/// The mean number of spheres in a run: from the thermo rows where the code reports them
/// (it changes in a run with insertions or outlets), the case's initial number otherwise.
pub fn mean_spheres(case: &Case, o: &Outputs) -> Real {
    match o.thermo.iter().any(|t| t.atoms > 0) {
        true => o.thermo.iter().map(|t| t.atoms as Real).sum::<Real>() / o.thermo.len() as Real,
        false => case.particles.len() as Real,
    }
}

/// Wall nanoseconds per particle-step, the particles counted by [`mean_spheres`].
fn speed(case: &Case, o: &Outputs) -> Result<Real, String> {
    let n = mean_spheres(case, o);
    if n == 0.0 {
        return Err("no particle-steps to time".into());
    }
    Ok(o.wall_time_s * 1e9 / (n * case.steps as Real))
}

fn statistic(q: Quantity, case: &Case, o: &Outputs) -> Result<Real, String> {
    if q == Quantity::Speed {
        return speed(case, o);
    }
    let n = case.particles.len();
    let last = o
        .frames
        .last()
        .filter(|f| f.step == case.steps)
        .ok_or("no frame at the last step")?;
    if last.atoms.len() != n {
        return Err(format!(
            "the last frame holds {} atoms, the case {n}",
            last.atoms.len()
        ));
    }
    let mut p = crate::particles::Particles::new();
    for (a, k) in last.atoms.iter().zip(0..) {
        let density = case.materials.list[case.particles.material[k] as usize].density;
        p.push(a.radius, density, a.position, a.velocity, a.omega);
    }
    let width = case.domain.max.x - case.domain.min.x;
    let thermo_ok = || {
        let want = case.steps / case.dump_every + 1;
        if o.thermo.len() as u64 != want || o.thermo.iter().any(|t| !t.kinetic_energy.is_finite()) {
            Err(format!(
                "{} finite kinetic energies where the case dumps {want}",
                o.thermo.len()
            ))
        } else {
            Ok(())
        }
    };
    Ok(match q {
        Quantity::BedHeight => crate::metrics::bed_height(&p),
        Quantity::PackingFraction => {
            if crate::metrics::core_region(&p, width).is_none() {
                return Err(format!(
                    "the core region (two diameters from the side walls and floor, one below the surface; the box width is the domain's x extent, {width:e} m) is too small: the bed is too small for a packing fraction"
                ));
            }
            crate::metrics::packing_fraction(&p, width)
        }
        Quantity::Coordination => {
            let f = o
                .pairs
                .last()
                .filter(|f| f.step == case.steps)
                .ok_or("no contact pairs at the last step")?;
            crate::metrics::mean_coordination(f.pairs.len(), n)
        }
        Quantity::KeDecayTime => {
            thermo_ok()?;
            super::decay_time(&o.thermo, case.dt, 1e-3)
        }
        Quantity::PeakKineticEnergy => {
            thermo_ok()?;
            o.thermo
                .iter()
                .map(|t| t.kinetic_energy)
                .fold(0.0, Real::max)
        }
        _ => unreachable!(),
    })
}

/// The relative error of `a` against `b` for quantity `q`: |a - b| / max(|b|, floor), the
/// floor the quantity's natural small scale (an angle of 1 degree, a spin of 1e-3 v0 / R,...),
/// so that a value near zero is not divided by round-off.
pub fn relative(q: Quantity, case: &Case, a: Real, b: Real) -> Real {
    use Quantity::*;
    let (r, v0) = scales(case);
    let floor = match q {
        ReboundAngle | ContactPointReboundAngle => 1.0,
        FinalSpin => 1e-3 * v0 / r,
        _ => 0.0,
    };
    let d = (a - b).abs();
    if d.is_nan() {
        Real::INFINITY
    } else {
        d / b.abs().max(floor)
    }
}

/// The closed form of `q` for this case, given gbpm's own outputs where the form reads the
/// run's normal restitution; `None` where there is none (the reason says why).
pub fn closed_form(q: Quantity, case: &Case, gbpm: &Outputs) -> Result<Real, String> {
    use Quantity::*;
    if q == DischargeRate {
        return beverloo(case);
    }
    let (a, b, m_eff, r_eff) = pair_of(case);
    let law = case.materials.law(a, b);
    let first = gbpm.frames.first().ok_or("no frame")?;
    let i0 = impact(case, first)?;
    let v = -i0.u.dot(&i0.n);
    let elastic = |what: &str| -> Result<(), String> {
        if law.normal.damped() {
            Err(format!(
                "{what} has a closed form only for an elastic (undamped) contact"
            ))
        } else {
            Ok(())
        }
    };
    match q {
        Restitution => law.normal.restitution(m_eff, law.limit_force),
        ContactDuration => law
            .normal
            .contact_duration(m_eff, r_eff, v, law.limit_force),
        MaxOverlap | MaxNormalForce => {
            elastic(q.name())?;
            let (d, f) = law.normal.elastic_peak(m_eff, r_eff, v);
            Ok(if q == MaxOverlap { d } else { f })
        }
        TangentialRestitution | ReboundAngle | ContactPointReboundAngle | FinalSpin => {
            let e = value(Restitution, case, gbpm)?;
            sliding_limit(q, case, &law, e)
        }
        _ => Err(format!("`{}` has no closed form", q.name())),
    }
}

/// Beverloo's constants (Beverloo, Leniger & van de Velde 1961; Nedderman 1992, ch. 10):
/// C and k of a circular orifice, and the bulk packing fraction of the flowing bed.
pub const BEVERLOO: (Real, Real, Real) = (0.58, 1.5, 0.6);

/// Beverloo's discharge rate of a circular orifice of diameter D (the case's
/// `[parameters] orifice_diameter`), kg/s: C rho_b sqrt(g) (D - k d)^(5/2), d the mean
/// diameter of the inserted spheres, rho_b their density times the bulk packing fraction
/// ([`BEVERLOO`]). A flat-bottomed silo's correlation: a steep cone discharges somewhat faster
/// (see `cases/hopper.toml`).
pub fn beverloo(case: &Case) -> Result<Real, String> {
    let d_orifice = *case.parameters.get("orifice_diameter").ok_or(
        "Beverloo's correlation needs the orifice diameter: [parameters] orifice_diameter (m)",
    )?;
    let [ins] = &case.insertions[..] else {
        return Err("Beverloo's correlation is computed for a case with one [[insert]]".into());
    };
    let fractions = ins.radius.fractions();
    if fractions.is_empty() {
        return Err("Beverloo's correlation needs a single or discrete radius".into());
    }
    let d: Real = fractions.iter().map(|(r, f)| 2.0 * r * f).sum();
    let (c, k, packing) = BEVERLOO;
    let g = case.gravity.norm();
    let span = d_orifice - k * d;
    if span <= 0.0 {
        return Err(format!(
            "the orifice ({d_orifice:e} m) is under {k} sphere diameters ({d:e} m): it jams"
        ));
    }
    Ok(c * packing * ins.density * g.sqrt() * span.powf(2.5))
}

/// The rigid-body Coulomb limit of an impact that slides throughout (Chung & Ooi 2011,
/// after Maw et al.): normal impulse J = m* (1 + e) |u_n|, tangential impulse mu J against
/// the slip. It holds when the slip outlasts the contact, c_t >= K mu (1 + e) |u_n| with
/// K = m* (1/m0 + 1/m1 + R0^2/I0 + R1^2/I1) (7/2 for a sphere on a wall); `e` is the run's
/// own normal restitution, so that the form tests the tangential law alone.
fn sliding_limit(
    q: Quantity,
    case: &Case,
    law: &crate::contact::ContactLaw,
    e: Real,
) -> Result<Real, String> {
    let p = &case.particles;
    let first_frame_impact = {
        let mut f = Frame {
            step: 0,
            atoms: Vec::new(),
        };
        for i in 0..p.len() {
            f.atoms.push(DumpAtom {
                id: i,
                radius: p.radius[i],
                position: p.position[i],
                velocity: p.velocity[i],
                omega: p.omega[i],
            });
        }
        impact(case, &f)?
    };
    let i0 = first_frame_impact;
    let n = i0.n;
    let un = -i0.u.dot(&n);
    let ct_vec = i0.c - n * i0.c.dot(&n);
    let ct = ct_vec.norm();
    if ct == 0.0 {
        return Err("no slip at the start: the sliding limit is undefined".into());
    }
    let t = ct_vec / ct;
    let (_, _, m_eff, _) = pair_of(case);
    let mu = law.friction;
    let (m0, r0, i0m) = (p.mass[0], p.radius[0], p.inertia[0]);
    let k = if p.len() == 1 {
        m_eff * (1.0 / m0 + r0 * r0 / i0m)
    } else {
        let (m1, r1, i1) = (p.mass[1], p.radius[1], p.inertia[1]);
        m_eff * (1.0 / m0 + 1.0 / m1 + r0 * r0 / i0m + r1 * r1 / i1)
    };
    let slip = mu * (1.0 + e) * un;
    if ct < k * slip {
        return Err(format!(
            "the impact does not slide throughout (c_t = {ct:.4e} < K mu (1 + e) u_n = {:.4e} m/s): the rigid-body sliding limit does not apply",
            k * slip
        ));
    }
    let ut = i0.u.dot(&t);
    let ut1 = ut - slip;
    let un1 = e * un;
    let ct1 = ct - k * slip;
    Ok(match q {
        Quantity::TangentialRestitution => {
            if ut == 0.0 {
                return Err("the centre has no tangential velocity".into());
            }
            ut1 / ut
        }
        Quantity::ReboundAngle => ut1.atan2(un1).to_degrees(),
        Quantity::ContactPointReboundAngle => ct1.atan2(un1).to_degrees(),
        Quantity::FinalSpin => i0.omega.dot(&n.cross(&t)) + r0 * mu * m_eff * (1.0 + e) * un / i0m,
        _ => unreachable!(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::harness::codes::{DumpAtom, Frame, Outputs};

    /// A bed whose centre positions are mirror images about the line through the drum's axis
    /// at `tilt` degrees from straight down: its repose angle is `tilt`, whatever the frames
    /// before the second half hold.
    #[test]
    fn the_repose_angle_is_the_tilt_of_a_symmetric_bed() {
        let path =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/rotating-drum.toml");
        let case = crate::case::load(&path).unwrap().remove(0);
        let n = case.particles.len();
        let pivot = case.walls[0].motion.pivot;
        // The drum turns about +y, gravity along -z: down is -z, across is y x (-z) = -x.
        for tilt in [0.0_f64, 12.5, -31.0] {
            let (s, c) = tilt.to_radians().sin_cos();
            let bisector = Vec3::new(-s, 0.0, -c);
            let chord = Vec3::new(c, 0.0, -s);
            let frame = |step: u64, shift: Real| Frame {
                step,
                atoms: (0..n)
                    .map(|k| {
                        let side = if k % 2 == 0 { 1.0 } else { -1.0 };
                        let u = side * (1 + k / 2 % 7) as Real * 2e-3;
                        let w = 0.01 + (k / 14) as Real * 1e-4 + shift;
                        DumpAtom {
                            id: k,
                            radius: 1e-3,
                            position: pivot + u * chord + w * bisector + Vec3::y() * 0.01,
                            velocity: Vec3::zeros(),
                            omega: Vec3::zeros(),
                        }
                    })
                    .collect(),
            };
            let every = case.dump_every;
            let frames: Vec<Frame> = (0..=case.steps / every)
                .map(|k| k * every)
                .map(|step| {
                    // The first half far off the bisector: it must not count.
                    let mut f = frame(step, 1e-3 * (step % 3) as Real);
                    if 2 * step < case.steps {
                        f.atoms.iter_mut().for_each(|a| a.position.x += 0.02);
                    }
                    f
                })
                .collect();
            let o = Outputs {
                frames,
                ..Default::default()
            };
            let angle = value(Quantity::ReposeAngle, &case, &o).unwrap();
            assert!((angle - tilt.abs()).abs() < 1e-9, "tilt {tilt}: {angle}");
        }
    }
}
