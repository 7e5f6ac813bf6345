//! The time-step bound of a damped contact: the largest dt at which the explicit scheme stays
//! stable on the contact's linearised normal motion m d'' = -k d - gamma d' (natural frequency
//! w0 = sqrt(k / m), damping ratio zeta = gamma / (2 sqrt(k m))).
//!
//! Velocity Verlet evaluates the dashpot with the half-step velocity (LIGGGHTS's order), the
//! central difference with a lagged velocity: stable for w0 dt < 2 (sqrt(1 + zeta^2) - zeta),
//! which tends to 4 m / (2 gamma) = 2 m / gamma for a strong dashpot (explicit Euler on
//! v' = -gamma v / m). Gear evaluates it with the predicted velocity; its bound has no closed
//! form and is found from the spectral radius of its step (a fraction of Verlet's: 0.15 for
//! gear5 under strong damping). Measurements in `docs/limits.md`.

use super::{CorrectorSet, Gear, Integrator, IntegratorKind, VelocityVerlet};
use crate::contact::NormalModel;
use crate::particles::Particles;
use crate::{Real, Vec3};

/// Growth per step above which a Gear step counts as unstable. For zeta >= 0.05 the bound
/// does not move (4 digits) for any tolerance from 1e-12 to 1e-4: a parasitic root leaves the
/// unit circle steeply. Near zeta = 0 Gear's physical root grows slowly (its known energy
/// drift, 5e-5 a step for gear5 at 10 steps a contact); that drift is not what this bound
/// guards, and 1e-3 (an e-fold in no fewer than 1000 steps) keeps it out.
pub const GEAR_GROWTH_TOLERANCE: Real = 1e-3;

/// A time-stepping scheme, as far as its stability is concerned.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scheme {
    /// Velocity Verlet (`verlet`).
    Verlet,
    /// Gear with `values` values (4..=6) and its corrector set.
    Gear(usize, CorrectorSet),
}

impl From<(IntegratorKind, CorrectorSet)> for Scheme {
    /// The scheme of an integrator (a Gear one with its corrector set).
    fn from((kind, set): (IntegratorKind, CorrectorSet)) -> Self {
        match kind {
            IntegratorKind::Verlet => Scheme::Verlet,
            IntegratorKind::Gear4 => Scheme::Gear(4, set),
            IntegratorKind::Gear5 => Scheme::Gear(5, set),
            IntegratorKind::Gear6 => Scheme::Gear(6, set),
        }
    }
}

impl Scheme {
    /// Spectral radius of one step on d'' = -d - 2 zeta d' (w0 = 1) at w0 dt = `omega_dt`,
    /// from the integrator's own code: the step is linear in its carried state (Verlet: d, d'
    /// and the force carried to the next half kick; Gear: d and its derivatives), so it is a
    /// matrix, built column by column by stepping unit states.
    pub fn amplification(self, omega_dt: Real, zeta: Real) -> Real {
        let dt = omega_dt;
        let q = match self {
            Scheme::Verlet => 3,
            Scheme::Gear(q, _) => q,
        };
        let force = |p: &Particles| -p.position[0] - 2.0 * zeta * p.velocity[0];
        let mut m = nalgebra::DMatrix::<Real>::zeros(q, q);
        for j in 0..q {
            let mut e = vec![0.0; q];
            e[j] = 1.0;
            let mut p = Particles::new();
            let x = |v: Real| Vec3::new(v, 0.0, 0.0);
            p.push(1.0, 1.0, x(e[0]), x(e[1]), Vec3::zeros());
            p.mass[0] = 1.0;
            p.inertia[0] = 1.0;
            match self {
                Scheme::Verlet => {
                    p.force[0] = x(e[2]);
                    let mut v = VelocityVerlet::default();
                    v.start(&p, dt);
                    v.predict(&mut p);
                    p.force[0] = force(&p);
                    v.correct(&mut p);
                    m[(2, j)] = p.force[0].x;
                }
                Scheme::Gear(q, set) => {
                    let mut g = Gear::new(q, set);
                    g.start(&p, dt);
                    let d: Vec<Vec3> = (2..q).map(|k| x(e[k])).collect();
                    g.set_translation_derivatives(0, &d);
                    g.predict(&mut p);
                    p.force[0] = force(&p);
                    g.correct(&mut p);
                    for k in 2..q {
                        m[(k, j)] = g.translation_derivative(k, 0).x;
                    }
                }
            }
            m[(0, j)] = p.position[0].x;
            m[(1, j)] = p.velocity[0].x;
        }
        // A non-finite entry (dt = 0, an overflow) is no stable step, and Schur's iteration
        // would not end on it.
        if dt.is_nan() || dt <= 0.0 || m.iter().any(|x| !x.is_finite()) {
            return Real::INFINITY;
        }
        // In the scaled derivatives dt^k / k! x^(k) (the same eigenvalues): the entries are
        // then of one order, where the raw ones span dt^-5 to dt^5 and Schur's eigenvalues
        // of a small dt would carry that spread as error.
        let mut scale = vec![1.0; q];
        for k in 1..q {
            scale[k] = scale[k - 1] * dt / k as Real;
        }
        for i in 0..q {
            for j in 0..q {
                m[(i, j)] *= scale[i] / scale[j];
            }
        }
        m.complex_eigenvalues()
            .iter()
            .map(|c| c.norm())
            .fold(0.0, Real::max)
    }

    /// The largest w0 dt below which the scheme is stable on the damped contact of ratio
    /// `zeta` (>= 0): Verlet's closed form 2 (sqrt(1 + zeta^2) - zeta); for Gear the first
    /// w0 dt where [`Self::amplification`] exceeds 1 + [`GEAR_GROWTH_TOLERANCE`], scanned
    /// from 0 up to Verlet's bound (Gear's lies below it at every zeta measured) and bisected.
    pub fn omega_dt_limit(self, zeta: Real) -> Real {
        // 2 (sqrt(1 + zeta^2) - zeta), written without the cancellation at large zeta.
        let verlet = 2.0 / ((1.0 + zeta * zeta).sqrt() + zeta);
        if self == Scheme::Verlet {
            return verlet;
        }
        let unstable = |x: Real| self.amplification(x, zeta) > 1.0 + GEAR_GROWTH_TOLERANCE;
        const SCAN: usize = 200;
        let mut lo = 0.0;
        for k in 1..=SCAN {
            let hi = verlet * k as Real / SCAN as Real;
            if unstable(hi) {
                let mut hi = hi;
                for _ in 0..40 {
                    let mid = 0.5 * (lo + hi);
                    if unstable(mid) {
                        hi = mid;
                    } else {
                        lo = mid;
                    }
                }
                return lo;
            }
            lo = hi;
        }
        verlet
    }
}

/// A contact's normal motion linearised at its stiffest: natural frequency w0 (rad/s) and
/// damping ratio zeta, for effective mass `m_eff`, effective radius `r_eff` and impact speed
/// `v`: the sub-model's [`crate::contact::model::Normal::linearised`].
pub fn linearised(normal: &NormalModel, m_eff: Real, r_eff: Real, v: Real) -> (Real, Real) {
    normal.linearised(m_eff, r_eff, v)
}

/// Why a damped contact is unstable at the time step, and how to fix it.
#[derive(Debug, Clone, PartialEq)]
pub struct Unstable {
    /// The largest stable dt, s.
    pub dt_limit: Real,
    /// The damping ratio.
    pub zeta: Real,
    /// The largest damping ratio stable at the time step, if any (none when even an undamped
    /// contact is unstable there).
    pub zeta_limit: Option<Real>,
}

/// Checks `dt` against the damped contact (w0 `omega`, ratio `zeta`) under `scheme`.
pub fn check(scheme: Scheme, omega: Real, zeta: Real, dt: Real) -> Result<(), Unstable> {
    let dt_limit = scheme.omega_dt_limit(zeta) / omega;
    if dt < dt_limit {
        return Ok(());
    }
    // The largest stable ratio at this dt, by bisection on zeta (lo always stable).
    let stable = |z: Real| dt < scheme.omega_dt_limit(z) / omega;
    let zeta_limit = stable(0.0).then(|| {
        let (mut lo, mut hi) = (0.0, zeta);
        for _ in 0..40 {
            let mid = 0.5 * (lo + hi);
            if stable(mid) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        lo
    });
    Err(Unstable {
        dt_limit,
        zeta,
        zeta_limit,
    })
}

/// Checks the normal motion of one kind of contact (`what`: "grain-grain", "grain on a
/// wall") of effective mass `m_eff`, radius `r_eff`, impact speed `v` at time step `dt` under
/// `integrator`. The reason gives the bound and both fixes: a smaller dt, or less
/// damping (Hooke's gamma_n, Hertz's restitution, whichever `normal` takes).
#[allow(clippy::too_many_arguments)]
pub fn check_contact(
    normal: &NormalModel,
    m_eff: Real,
    r_eff: Real,
    v: Real,
    integrator: IntegratorKind,
    set: CorrectorSet,
    dt: Real,
    what: &str,
) -> Result<(), String> {
    let scheme = Scheme::from((integrator, set));
    let (omega, zeta) = linearised(normal, m_eff, r_eff, v);
    let Err(u) = check(scheme, omega, zeta, dt) else {
        return Ok(());
    };
    let how = match scheme {
        Scheme::Verlet => "2/w0 (sqrt(1 + zeta^2) - zeta)".to_string(),
        Scheme::Gear(..) => format!("{integrator}'s damped bound, docs/limits.md"),
    };
    let (damping, fix) = normal.damping_advice(m_eff, zeta, u.zeta_limit);
    Err(format!(
        "{damping} makes the {what} contact (w0 = {omega:.4e} rad/s, damping ratio {zeta:.4}) \
         unstable under {integrator} at dt = {dt:e} s: the damped contact is stable only for \
         dt < {:.4e} s ({how}); lower time.dt below that{}",
        u.dt_limit,
        fix.map_or(String::new(), |f| format!(", or {f}"))
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The closed form used for Verlet is the threshold of Verlet's own step.
    #[test]
    fn verlet_closed_form_is_its_step_threshold() {
        for zeta in [0.0, 0.1, 0.215, 1.0, 5.0, 488.0] {
            let x = Scheme::Verlet.omega_dt_limit(zeta);
            let inside = Scheme::Verlet.amplification(x * 0.999, zeta);
            let outside = Scheme::Verlet.amplification(x * 1.001, zeta);
            assert!(inside <= 1.0 + 1e-9, "zeta {zeta}: {inside}");
            assert!(outside > 1.0 + 1e-6, "zeta {zeta}: {outside}");
        }
    }

    /// Extreme damping (a mutated kn of 2e-66 gives zeta ~ 1e32) and a zero step give a
    /// bound, and do not hang in the eigenvalue iteration.
    #[test]
    fn extreme_damping_gives_a_bound() {
        let gear = Scheme::Gear(5, CorrectorSet::VelocityDependent);
        assert_eq!(gear.amplification(0.0, 1.0), Real::INFINITY);
        assert_eq!(gear.amplification(Real::NAN, 1.0), Real::INFINITY);
        for zeta in [1e8, 1e32, 1e150] {
            let v = Scheme::Verlet.omega_dt_limit(zeta);
            assert!((v * zeta - 1.0).abs() < 1e-12, "{zeta}: {v}");
            // Gear's large-zeta bound is 0.150 of Verlet's; at 1e150 its scaled derivatives
            // underflow and the step counts as unstable (a bound of 0: refused).
            let g = gear.omega_dt_limit(zeta) / v;
            let expected = if zeta < 1e100 { 0.150 } else { 0.0 };
            assert!((g - expected).abs() < 1e-3, "{zeta}: {g}");
        }
    }
}
