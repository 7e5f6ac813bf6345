//! The contact law: a normal sub-model plus the tangential history spring with its Coulomb
//! cap ([`super::model`]), and the switches and conventions around them.
//!
//! Formulas and their order follow LIGGGHTS 3.8 (`normal_model_hooke_stiffness.h`,
//! `normal_model_hertz.h`, `tangential_model_history.h`, `surface_model_default.h`), so that
//! gbpm with velocity Verlet reproduces LIGGGHTS's `fix nve/sphere` trajectories to round-off.

use super::Geometry;
use super::model::history::History;
use super::model::{Normal, NormalModel};
use crate::{Real, Vec3};

/// Whose conventions a law follows where the DEM codes it is compared with differ.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Conventions {
    /// LIGGGHTS's, gbpm's default: the lever arm r - delta/2 for the surface velocity and the
    /// torque, of a pair and against a wall; the tangential spring advanced by v_t dt, then
    /// projected on the tangent plane.
    #[default]
    Liggghts,
    /// LAMMPS's `pair_style granular` and `fix wall/gran` (29Sep2021): a pair's surface
    /// velocity with the radius r as lever (its torque with r - delta/2), a wall's velocity
    /// and torque both with r; the spring projected on the tangent plane and rescaled to its
    /// length before it is advanced. With them gbpm follows LAMMPS to round-off, which
    /// validates the LAMMPS decks term by term (docs/lammps.md).
    Lammps,
}

/// A whole contact law, the same for particle-particle and particle-wall contacts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactLaw {
    /// Normal model (and tangential stiffness/damping that go with it).
    pub normal: NormalModel,
    /// Coulomb friction coefficient mu.
    pub friction: Real,
    /// Clamp the normal force at zero (LIGGGHTS `limitForce on`): no attraction at separation.
    pub limit_force: bool,
    /// Apply tangential damping while sticking (LIGGGHTS `tangential_damping on`).
    pub tangential_damping: bool,
    /// LIGGGHTS's lever arms and spring frame, or LAMMPS's.
    pub conventions: Conventions,
}

/// The motion of the two bodies at the contact, as the law needs it.
#[derive(Debug, Clone, Copy)]
pub struct Motion {
    /// Velocity of i minus velocity of j, m/s.
    pub relative_velocity: Vec3,
    /// Angular velocity of i, rad/s.
    pub omega_i: Vec3,
    /// Angular velocity of j (zero for a wall), rad/s.
    pub omega_j: Vec3,
    /// Effective mass m_i m_j / (m_i + m_j) (m_i for a wall), kg.
    pub mass_eff: Real,
    /// Effective radius r_i r_j / (r_i + r_j) (r_i for a wall), m.
    pub radius_eff: Real,
}

impl Motion {
    /// The motion at a contact between spheres i and j of `p`.
    #[inline(always)]
    pub fn of_pair(p: &crate::particles::Particles, i: usize, j: usize) -> Motion {
        let (mi, mj, ri, rj) = (p.mass[i], p.mass[j], p.radius[i], p.radius[j]);
        Motion {
            relative_velocity: p.velocity[i] - p.velocity[j],
            omega_i: p.omega[i],
            omega_j: p.omega[j],
            mass_eff: mi * mj / (mi + mj),
            radius_eff: ri * rj / (ri + rj),
        }
    }
}

/// What a contact does to its bodies. j receives `-force_i` and `torque_j`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactResponse {
    /// Force on i, N.
    pub force_i: Vec3,
    /// Torque on i, N m.
    pub torque_i: Vec3,
    /// Torque on j, N m.
    pub torque_j: Vec3,
    /// Signed normal force magnitude Fn (after the clamp if any), N.
    pub normal_force: Real,
}

impl ContactLaw {
    /// True when the law reads the effective mass and radius of a contact (Hertz; Hooke with
    /// absolute damping does not).
    pub fn uses_effective_properties(&self) -> bool {
        self.normal.uses_effective_properties()
    }

    /// [`Self::coefficients`] of the normal sub-model `n`, the law's own: the batch's
    /// coefficients, generic over the sub-model.
    #[inline(always)]
    pub(crate) fn coefficients_of<N: Normal>(
        &self,
        n: &N,
        overlap: Real,
        mass_eff: Real,
        radius_eff: Real,
    ) -> (Real, Real, Real, Real) {
        self.switched(n.coefficients(overlap, mass_eff, radius_eff))
    }

    /// Normal stiffness, normal damping, tangential stiffness and tangential damping at this
    /// overlap (constants for Hooke; functions of the overlap for Hertz).
    #[inline(always)]
    pub(crate) fn coefficients(
        &self,
        overlap: Real,
        mass_eff: Real,
        radius_eff: Real,
    ) -> (Real, Real, Real, Real) {
        self.switched(self.normal.coefficients(overlap, mass_eff, radius_eff))
    }

    /// The sub-model's coefficients with the tangential damping switched off unless the law
    /// damps a sticking contact.
    #[inline(always)]
    fn switched(&self, (kn, gn, kt, gt): (Real, Real, Real, Real)) -> (Real, Real, Real, Real) {
        (kn, gn, kt, if self.tangential_damping { gt } else { 0.0 })
    }

    /// Evaluates the contact. `shear` is the contact's tangential spring (its history); it is
    /// advanced by `dt` when `shear_update` is set (LIGGGHTS does not advance it in the set-up
    /// force evaluation before the first step).
    // Inlined into both callers (pair and wall loops): the call and its returned struct cost
    // a tenth of the pair loop otherwise.
    #[inline(always)]
    pub fn respond(
        &self,
        g: &Geometry,
        m: &Motion,
        shear: &mut Vec3,
        dt: Real,
        shear_update: bool,
    ) -> ContactResponse {
        match self.conventions {
            Conventions::Liggghts => self.respond_as::<false>(g, m, shear, dt, shear_update),
            Conventions::Lammps => self.respond_as::<true>(g, m, shear, dt, shear_update),
        }
    }

    /// [`Self::respond`] under LIGGGHTS's conventions or (`LAMMPS`) LAMMPS's: a parameter of
    /// the code, not a test per contact, so that the default's loops are the ones they were.
    #[inline(always)]
    fn respond_as<const LAMMPS: bool>(
        &self,
        g: &Geometry,
        m: &Motion,
        shear: &mut Vec3,
        dt: Real,
        shear_update: bool,
    ) -> ContactResponse {
        let coefficients = self.coefficients(g.overlap, m.mass_eff, m.radius_eff);
        let sticking = self.respond_sticking::<LAMMPS>(g, m, coefficients, shear, dt, shear_update);
        if sticking.surely {
            return sticking.response;
        }
        let kt = coefficients.2;
        let ft_shear = Self::tangential_load::<LAMMPS>(&sticking, kt, shear);
        if ft_shear > sticking.ft_friction {
            Self::respond_sliding::<LAMMPS>(g, &sticking, kt, shear, ft_shear)
        } else {
            sticking.response
        }
    }

    /// What the Coulomb cap bounds: the spring's force kt |shear| (LIGGGHTS, which damps only
    /// a sticking contact), or the spring's and the damping's together (LAMMPS).
    #[inline(always)]
    pub(crate) fn tangential_load<const LAMMPS: bool>(
        sticking: &Sticking,
        kt: Real,
        shear: &Vec3,
    ) -> Real {
        History::load::<LAMMPS>(kt, shear, &sticking.ft)
    }

    /// The response of a contact whose spring sticks (below the Coulomb cap), the shear
    /// advanced, and whether it surely sticks; [`Self::respond`] corrects the others. Branch
    /// free, so that [`super::lanes`] evaluates it for several contacts at once with the same
    /// operations, in the same order.
    #[inline(always)]
    pub(crate) fn respond_sticking<const LAMMPS: bool>(
        &self,
        g: &Geometry,
        m: &Motion,
        (kn, gamma_n, kt, gamma_t): (Real, Real, Real, Real),
        shear: &mut Vec3,
        dt: Real,
        shear_update: bool,
    ) -> Sticking {
        let en = g.normal;
        let vr = m.relative_velocity;
        let vn = vr.dot(&en);
        let vt = vr - vn * en;
        let wr = match LAMMPS {
            false => g.lever_i * m.omega_i + g.lever_j * m.omega_j,
            // The radii, r - delta/2 + delta/2 (a wall's lever_j is 0 and its spin too).
            true => {
                let half = 0.5 * g.overlap;
                (g.lever_i + half) * m.omega_i + (g.lever_j + half) * m.omega_j
            }
        };
        // Relative velocity of the contact points, tangential part.
        let vtr = vt + en.cross(&wr);

        let mut fn_ = kn * g.overlap - gamma_n * vn;
        if self.limit_force && fn_ < 0.0 {
            fn_ = 0.0;
        }

        if shear_update {
            History::advance::<LAMMPS>(shear, &en, &vtr, dt);
        }
        let ft_friction = self.friction * fn_.abs();
        // Most contacts stick far below the Coulomb cap. Decided on squares with a margin far
        // above their round-off, that needs no square root and agrees with the exact test,
        // which every other contact takes.
        let damping = gamma_t * vtr;
        let ft = -kt * *shear - damping;
        let load = History::load_squared::<LAMMPS>(kt, shear, &ft);
        let surely = load < ft_friction * ft_friction * (1.0 - 1e-9);
        Sticking {
            response: Self::response::<LAMMPS>(g, fn_, ft),
            ft_friction,
            surely,
            ft,
            damping,
        }
    }

    /// The response of a sliding contact: the tangential force capped at Coulomb
    /// (`sticking.ft_friction`, below `ft_shear`, the [`Self::tangential_load`]) and the spring
    /// truncated to match. LIGGGHTS caps the spring's force, LAMMPS the spring's and the
    /// damping's together, and keeps the spring that gives the capped force with the damping.
    #[inline(always)]
    pub(crate) fn respond_sliding<const LAMMPS: bool>(
        g: &Geometry,
        sticking: &Sticking,
        kt: Real,
        shear: &mut Vec3,
        ft_shear: Real,
    ) -> ContactResponse {
        let (fn_, ft_friction) = (sticking.response.normal_force, sticking.ft_friction);
        let ft = History::slide::<LAMMPS>(
            kt,
            shear,
            ft_friction,
            ft_shear,
            &sticking.ft,
            &sticking.damping,
        );
        Self::response::<LAMMPS>(g, fn_, ft)
    }

    /// What the normal force `fn_` and tangential force `ft` on i do to both bodies.
    #[inline(always)]
    fn response<const LAMMPS: bool>(g: &Geometry, fn_: Real, ft: Vec3) -> ContactResponse {
        let tor = g.normal.cross(&ft);
        // LAMMPS's torque lever against a wall (lever_j = 0) is the radius.
        let lever_i = match LAMMPS && g.lever_j == 0.0 {
            true => g.lever_i + 0.5 * g.overlap,
            false => g.lever_i,
        };
        ContactResponse {
            force_i: fn_ * g.normal + ft,
            torque_i: -lever_i * tor,
            torque_j: -g.lever_j * tor,
            normal_force: fn_,
        }
    }
}

/// A contact's response if its spring sticks.
pub(crate) struct Sticking {
    /// The response with the spring below the Coulomb cap.
    pub response: ContactResponse,
    /// The Coulomb cap mu |Fn|, N.
    pub ft_friction: Real,
    /// The spring is below the cap by more than round-off: the response is the contact's.
    pub surely: bool,
    /// The tangential force on i while sticking, spring and damping, N.
    pub ft: Vec3,
    /// Its damping part gamma_t v_t, N.
    pub damping: Vec3,
}
