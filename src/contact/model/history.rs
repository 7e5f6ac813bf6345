//! The tangential history spring with its Coulomb cap, LIGGGHTS 3.8 `tangential history`
//! (`tangential_model_history.h`): the spring advanced by the contact points' tangential
//! velocity, kept in the tangent plane, and truncated to mu |Fn| when it slides. Under
//! LAMMPS's conventions (`Conventions::Lammps`) it follows `tangential linear_history` /
//! `mindlin` instead: projected and rescaled before it is advanced, the cap bounding the
//! spring's and the damping's force together.

use super::normal::{LammpsNormal, LiggghtsProperty, Value};
use super::tangential::{Tangential, TangentialLiggghts};
use crate::{Real, Vec3};

/// The history spring (no constants of its own: the normal sub-model gives kt and gamma_t).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct History;

impl History {
    /// Advances the spring `shear` by the contact points' tangential velocity `vtr` over
    /// `dt`, keeping it in the tangent plane of normal `en`: LIGGGHTS projects it after, without
    /// restoring its length; LAMMPS projects and rescales it before.
    #[inline(always)]
    pub fn advance<const LAMMPS: bool>(shear: &mut Vec3, en: &Vec3, vtr: &Vec3, dt: Real) {
        let en = *en;
        match LAMMPS {
            false => {
                *shear += vtr * dt;
                let rsht = shear.dot(&en);
                *shear -= rsht * en;
            }
            true => {
                let rsht = shear.dot(&en);
                let length = shear.norm();
                *shear -= rsht * en;
                let projected = shear.norm();
                *shear *= if projected > 0.0 {
                    length / projected
                } else {
                    0.0
                };
                *shear += vtr * dt;
            }
        }
    }

    /// The square of what the Coulomb cap bounds, without a square root: (kt |shear|)^2
    /// (LIGGGHTS) or |ft|^2, the spring's and the damping's force `ft` together (LAMMPS).
    #[inline(always)]
    pub fn load_squared<const LAMMPS: bool>(kt: Real, shear: &Vec3, ft: &Vec3) -> Real {
        match LAMMPS {
            false => kt * kt * shear.norm_squared(),
            true => ft.norm_squared(),
        }
    }

    /// What the Coulomb cap bounds: the spring's force kt |shear| (LIGGGHTS, which damps only
    /// a sticking contact), or the spring's and the damping's together, |ft| (LAMMPS).
    #[inline(always)]
    pub fn load<const LAMMPS: bool>(kt: Real, shear: &Vec3, ft: &Vec3) -> Real {
        match LAMMPS {
            false => kt * shear.norm(),
            true => ft.norm(),
        }
    }

    /// The tangential force of a sliding contact, capped at `ft_friction` (below `ft_shear`,
    /// the [`Self::load`]), and the spring truncated to match. LIGGGHTS caps the spring's
    /// force; LAMMPS the sticking force `ft` (spring and `damping`), and keeps the spring that
    /// gives the capped force with the damping.
    #[inline(always)]
    pub fn slide<const LAMMPS: bool>(
        kt: Real,
        shear: &mut Vec3,
        ft_friction: Real,
        ft_shear: Real,
        ft: &Vec3,
        damping: &Vec3,
    ) -> Vec3 {
        match LAMMPS {
            false => {
                let mut ft = -kt * *shear;
                if ft_shear != 0.0 {
                    ft *= ft_friction / ft_shear;
                    *shear = -ft / kt;
                } else {
                    ft = Vec3::zeros();
                }
                ft
            }
            true => {
                if *shear != Vec3::zeros() {
                    let ft = *ft;
                    *shear = (-1.0 / kt) * (ft * ft_friction / ft_shear + damping);
                    ft * (ft_friction / ft_shear)
                } else {
                    Vec3::zeros()
                }
            }
        }
    }
}

impl Tangential for History {
    const LIGGGHTS: Option<TangentialLiggghts> = Some(TangentialLiggghts {
        model: "history",
        properties: &[LiggghtsProperty {
            fix: "m5",
            name: "coefficientFriction",
            value: Value::Pair("friction"),
        }],
    });

    /// `NORMAL tangential STYLE kt xgammat mu damping DAMPING[ limit_damping]`.
    fn lammps(normal: &LammpsNormal, mu: Real, limit: bool) -> Option<String> {
        let LammpsNormal {
            normal,
            damping,
            tangential,
            kt,
            xgammat,
        } = normal;
        let limit = if limit { " limit_damping" } else { "" };
        Some(format!(
            "{normal} tangential {tangential} {kt:.17e} {xgammat:.17e} {mu:.17e} damping \
             {damping}{limit}"
        ))
    }
}
