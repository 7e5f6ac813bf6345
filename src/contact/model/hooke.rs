//! Hooke's law with absolute damping, LIGGGHTS 3.8 `model hooke/stiffness` with
//! `absolute_damping on` (`normal_model_hooke_stiffness.h`): Fn = kn d - gamma_n v_n, the
//! tangential spring kt and damping gamma_t given per pair.

use super::normal::{
    LammpsClassic, LammpsNormal, Liggghts, LiggghtsProperty, Normal, Value, Values, YadeLaw,
};
use crate::Real;
use crate::contact::closed_form;
use std::f64::consts::PI;

/// Hooke's per-pair constants, as the case gives them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hooke {
    /// Normal stiffness kn, N/m.
    pub kn: Real,
    /// Tangential stiffness kt, N/m.
    pub kt: Real,
    /// Normal damping gamma_n (absolute), N s/m.
    pub gamma_n: Real,
    /// Tangential damping gamma_t (absolute), N s/m.
    pub gamma_t: Real,
}

impl Normal for Hooke {
    const TITLE: &'static str = "Hooke";
    const EFFECTIVE_PROPERTIES: bool = false;
    const MATERIAL_VALUES: &'static [&'static str] = &[];
    const PAIR_VALUES: &'static [&'static str] = &["kn", "kt", "gamma_n", "gamma_t"];
    const LIGGGHTS: Option<Liggghts> = Some(Liggghts {
        model: "hooke/stiffness",
        keywords: "absolute_damping on ",
        properties: &[
            LiggghtsProperty {
                fix: "m1",
                name: "kn",
                value: Value::Pair("kn"),
            },
            LiggghtsProperty {
                fix: "m2",
                name: "kt",
                value: Value::Pair("kt"),
            },
            LiggghtsProperty {
                fix: "m3",
                name: "gamman_abs",
                value: Value::Pair("gamma_n"),
            },
            LiggghtsProperty {
                fix: "m4",
                name: "gammat_abs",
                value: Value::Pair("gamma_t"),
            },
        ],
    });
    const YADE: Option<YadeLaw> = Some(YadeLaw::ViscEl);

    fn from_values(values: &dyn Values, a: usize, b: usize) -> Self {
        Hooke {
            kn: values.pair(a, b, "kn"),
            kt: values.pair(a, b, "kt"),
            gamma_n: values.pair(a, b, "gamma_n"),
            gamma_t: values.pair(a, b, "gamma_t"),
        }
    }

    #[inline(always)]
    fn coefficients(&self, _: Real, _: Real, _: Real) -> (Real, Real, Real, Real) {
        (self.kn, self.gamma_n, self.kt, self.gamma_t)
    }

    /// w0 = sqrt(kn / m), zeta = gamma_n / (2 sqrt(kn m)).
    fn linearised(&self, m_eff: Real, _: Real, _: Real) -> (Real, Real) {
        let (kn, gamma_n) = (self.kn, self.gamma_n);
        ((kn / m_eff).sqrt(), gamma_n / (2.0 * (kn * m_eff).sqrt()))
    }

    fn damping_advice(
        &self,
        m_eff: Real,
        _: Real,
        zeta_limit: Option<Real>,
    ) -> (String, Option<String>) {
        let (kn, gamma_n) = (self.kn, self.gamma_n);
        (
            format!("gamma_n = {gamma_n} N s/m"),
            zeta_limit.map(|z| {
                format!(
                    "gamma_n below {:e} N s/m",
                    super::normal::round_down(z * 2.0 * (kn * m_eff).sqrt())
                )
            }),
        )
    }

    /// The undamped half period pi sqrt(m_eff / kn): damping lengthens the contact but does
    /// not relax the stability limit, set by the spring's frequency.
    fn contact_time(&self, m_eff: Real, _: Real, _: Real) -> Real {
        PI * (m_eff / self.kn).sqrt()
    }

    fn damped(&self) -> bool {
        self.gamma_n != 0.0
    }

    /// d_max = v sqrt(m_eff / kn), F_max = kn d_max.
    fn elastic_peak(&self, m_eff: Real, _: Real, v: Real) -> (Real, Real) {
        let d = v * (m_eff / self.kn).sqrt();
        (d, self.kn * d)
    }

    fn restitution(&self, m_eff: Real, limit_force: bool) -> Result<Real, String> {
        Ok(closed_form::spring_dashpot(m_eff, self.kn, self.gamma_n, limit_force).0)
    }

    fn contact_duration(
        &self,
        m_eff: Real,
        _: Real,
        _: Real,
        limit_force: bool,
    ) -> Result<Real, String> {
        Ok(closed_form::spring_dashpot(m_eff, self.kn, self.gamma_n, limit_force).1)
    }

    /// `hooke kn gamma_n damping velocity` (absolute damping), `tangential linear_history kt
    /// xgammat` with xgammat = gamma_t / gamma_n, the ratio LAMMPS multiplies the normal
    /// damping by.
    fn lammps(
        &self,
        _: &dyn Values,
        a: usize,
        b: usize,
        tangential_damping: bool,
    ) -> Result<LammpsNormal, String> {
        let Hooke {
            kn,
            kt,
            gamma_n,
            gamma_t,
        } = *self;
        let xgammat = match (tangential_damping, gamma_t) {
            (false, _) | (true, 0.0) => 0.0,
            (true, g) if gamma_n > 0.0 => g / gamma_n,
            (true, _) => {
                return Err(format!(
                    "materials {a} and {b}: LAMMPS's tangential damping is a multiple of \
                     the normal one, which is 0 here"
                ));
            }
        };
        Ok(LammpsNormal {
            normal: format!("hooke {kn:.17e} {gamma_n:.17e}"),
            damping: "velocity",
            tangential: "linear_history",
            kt,
            xgammat,
        })
    }

    fn lammps_classic(&self) -> Option<LammpsClassic> {
        Some(LammpsClassic {
            kn: self.kn,
            kt: self.kt,
            gamma_n: self.gamma_n,
            gamma_t: self.gamma_t,
        })
    }
}
