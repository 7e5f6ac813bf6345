//! Hertz's law with Tsuji damping, LIGGGHTS 3.8 `model hertz` (`normal_model_hertz.h`):
//! stiffness and damping from the materials' Young's moduli and Poisson ratios and the pair's
//! restitution; the tangential stiffness 8 G* sqrt(R d) (Mindlin's, without its slip).

use super::normal::{LammpsNormal, Liggghts, LiggghtsProperty, Normal, Value, Values, YadeLaw};
use crate::Real;
use crate::contact::closed_form;
use std::f64::consts::PI;

/// sqrt(5/6), the factor of LIGGGHTS's Hertz damping (Tsuji et al. form).
const SQRT_FIVE_SIXTHS: Real = 0.912_870_929_175_276_9;

/// Hertz's per-pair constants.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hertz {
    /// Effective Young's modulus Y* = 1 / sum((1 - nu^2) / E), Pa.
    pub y_eff: Real,
    /// Effective shear modulus G* = 1 / sum(2 (2 - nu)(1 + nu) / E), Pa.
    pub g_eff: Real,
    /// beta = ln(e) / sqrt(ln(e)^2 + pi^2), from the restitution e (negative).
    pub beta: Real,
}

impl Hertz {
    /// From one material's Young's modulus E (Pa), Poisson ratio and restitution, as
    /// LIGGGHTS's `fix property/global youngsModulus/poissonsRatio/coefficientRestitution`.
    pub fn new(youngs_modulus: Real, poisson_ratio: Real, restitution: Real) -> Self {
        let m = (youngs_modulus, poisson_ratio);
        Self::pair(m, m, restitution)
    }

    /// Between two materials, each (E in Pa, Poisson ratio), with the pair's restitution:
    /// Y* = 1 / sum((1 - nu^2) / E), G* = 1 / sum(2 (2 - nu)(1 + nu) / E), as LIGGGHTS's
    /// `global_properties.cpp` mixes them. (For one material the sums are twice one term,
    /// which is exact: the same bits as 2 (1 - nu^2) / E.)
    pub fn pair(a: (Real, Real), b: (Real, Real), restitution: Real) -> Self {
        let y = |(e, nu): (Real, Real)| (1.0 - nu * nu) / e;
        let g = |(e, nu): (Real, Real)| 2.0 * (2.0 - nu) * (1.0 + nu) / e;
        let y_eff = 1.0 / (y(a) + y(b));
        let g_eff = 1.0 / (g(a) + g(b));
        Hertz {
            y_eff,
            g_eff,
            beta: beta(restitution),
        }
    }
}

/// beta = ln(e) / sqrt(ln(e)^2 + pi^2) of the restitution e.
fn beta(restitution: Real) -> Real {
    let ln_e = restitution.ln();
    ln_e / (ln_e * ln_e + PI * PI).sqrt()
}

/// The restitution of a Hertz contact whose damping ratio is `zeta` (inverse of
/// zeta = -sqrt(5/6) beta, beta = ln e / sqrt(ln^2 e + pi^2)).
pub fn restitution_of_damping_ratio(zeta: Real) -> Real {
    let beta = -zeta / (5.0 as Real / 6.0).sqrt();
    if beta <= -1.0 {
        return 0.0;
    }
    (beta * PI / (1.0 - beta * beta).sqrt()).exp()
}

/// LAMMPS's Tsuji polynomial: alpha of the restitution `e` (`pair_granular.cpp`).
pub fn tsuji_alpha(e: Real) -> Real {
    1.2728 - 4.2783 * e + 11.087 * e * e - 22.348 * e.powi(3) + 27.467 * e.powi(4)
        - 18.022 * e.powi(5)
        + 4.8218 * e.powi(6)
}

/// The restitution to give LAMMPS's `damping tsuji` so that its alpha is sqrt(5) |beta(e)|,
/// LIGGGHTS's damping of restitution `e` in LAMMPS's form: the root of the polynomial by
/// bisection on [0, 1.1], where it falls from 1.27 to -0.03 (through 0 at e = 1.00015).
pub fn tsuji_restitution(e: Real) -> Result<Real, String> {
    let target = 5.0_f64.sqrt() * beta(e).abs();
    let (mut lo, mut hi) = (0.0, 1.1);
    if !(tsuji_alpha(lo) >= target && tsuji_alpha(hi) <= target) {
        return Err(format!(
            "restitution {e}: LAMMPS's Tsuji damping cannot reach LIGGGHTS's (alpha {target})"
        ));
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid == lo || mid == hi {
            break;
        }
        if tsuji_alpha(mid) > target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok(0.5 * (lo + hi))
}

impl Normal for Hertz {
    const TITLE: &'static str = "Hertz";
    const EFFECTIVE_PROPERTIES: bool = true;
    const MATERIAL_VALUES: &'static [&'static str] = &["youngs_modulus", "poisson_ratio"];
    const PAIR_VALUES: &'static [&'static str] = &["restitution"];
    const LIGGGHTS: Option<Liggghts> = Some(Liggghts {
        model: "hertz",
        keywords: "",
        properties: &[
            LiggghtsProperty {
                fix: "m1",
                name: "youngsModulus",
                value: Value::Material("youngs_modulus"),
            },
            LiggghtsProperty {
                fix: "m2",
                name: "poissonsRatio",
                value: Value::Material("poisson_ratio"),
            },
            LiggghtsProperty {
                fix: "m3",
                name: "coefficientRestitution",
                value: Value::Pair("restitution"),
            },
        ],
    });
    const YADE: Option<YadeLaw> = Some(YadeLaw::Mindlin);

    fn from_values(values: &dyn Values, a: usize, b: usize) -> Self {
        let material = |m| {
            (
                values.material(m, "youngs_modulus"),
                values.material(m, "poisson_ratio"),
            )
        };
        Hertz::pair(material(a), material(b), values.pair(a, b, "restitution"))
    }

    #[inline(always)]
    fn coefficients(
        &self,
        overlap: Real,
        mass_eff: Real,
        radius_eff: Real,
    ) -> (Real, Real, Real, Real) {
        let Hertz { y_eff, g_eff, beta } = *self;
        let sqrtval = (radius_eff * overlap).sqrt();
        let sn = 2.0 * y_eff * sqrtval;
        let st = 8.0 * g_eff * sqrtval;
        let kn = 4.0 / 3.0 * y_eff * sqrtval;
        let gn = -2.0 * SQRT_FIVE_SIXTHS * beta * (sn * mass_eff).sqrt();
        let gt = -2.0 * SQRT_FIVE_SIXTHS * beta * (st * mass_eff).sqrt();
        (kn, gn, st, gt)
    }

    /// The tangent stiffness dF/dd = 2 Y* sqrt(R d) at the elastic peak overlap d_max (the
    /// largest a damped impact at `v` reaches), and zeta = -sqrt(5/6) beta, which LIGGGHTS's
    /// damping makes independent of the overlap.
    fn linearised(&self, m_eff: Real, r_eff: Real, v: Real) -> (Real, Real) {
        let (y_eff, beta) = (self.y_eff, self.beta);
        let (d_max, _) = closed_form::hertz_elastic_peak(m_eff, y_eff, r_eff, v);
        let k = 2.0 * y_eff * (r_eff * d_max).sqrt();
        ((k / m_eff).sqrt(), -(5.0 as Real / 6.0).sqrt() * beta)
    }

    fn damping_advice(
        &self,
        _: Real,
        zeta: Real,
        zeta_limit: Option<Real>,
    ) -> (String, Option<String>) {
        (
            format!("restitution {:.4}", restitution_of_damping_ratio(zeta)),
            zeta_limit.map(|z| {
                format!(
                    "restitution above {}",
                    super::normal::round_up(restitution_of_damping_ratio(z))
                )
            }),
        )
    }

    /// The elastic contact time 2.87 (m_eff^2 / (R_eff Y*^2 v))^(1/5).
    fn contact_time(&self, m_eff: Real, r_eff: Real, v: Real) -> Real {
        let y_eff = self.y_eff;
        2.87 * (m_eff * m_eff / (r_eff * y_eff * y_eff * v)).powf(0.2)
    }

    fn damped(&self) -> bool {
        self.beta != 0.0
    }

    fn elastic_peak(&self, m_eff: Real, r_eff: Real, v: Real) -> (Real, Real) {
        closed_form::hertz_elastic_peak(m_eff, self.y_eff, r_eff, v)
    }

    fn restitution(&self, _: Real, _: bool) -> Result<Real, String> {
        Err(
            "Hertz with Tsuji damping has no closed-form restitution; the input e is reported"
                .into(),
        )
    }

    fn contact_duration(&self, m_eff: Real, r_eff: Real, v: Real, _: bool) -> Result<Real, String> {
        if self.damped() {
            return Err(
                "the Hertz contact duration has a closed form only for an elastic (undamped) \
                 contact"
                    .into(),
            );
        }
        Ok(closed_form::hertz_elastic_duration(
            m_eff, self.y_eff, r_eff, v,
        ))
    }

    /// `hertz (4/3) Y* e' damping tsuji`, `tangential mindlin 8 G* xgammat`. LAMMPS's Tsuji
    /// damping is alpha sqrt(m* k_n), alpha a polynomial of the restitution it is given;
    /// LIGGGHTS's is sqrt(5) |beta(e)| in the same form, so the deck gives the e' whose alpha
    /// is that ([`tsuji_restitution`]). Tangential damping is 2 sqrt(G* / Y*) times the
    /// normal one in LIGGGHTS, so xgammat is that.
    fn lammps(
        &self,
        values: &dyn Values,
        a: usize,
        b: usize,
        tangential_damping: bool,
    ) -> Result<LammpsNormal, String> {
        let (y_eff, g_eff) = (self.y_eff, self.g_eff);
        let e = tsuji_restitution(values.pair(a, b, "restitution"))?;
        let xgammat = match tangential_damping {
            true => 2.0 * (g_eff / y_eff).sqrt(),
            false => 0.0,
        };
        Ok(LammpsNormal {
            normal: format!("hertz {:.17e} {e:.17e}", 4.0 / 3.0 * y_eff),
            damping: "tsuji",
            tangential: "mindlin",
            kt: 8.0 * g_eff,
            xgammat,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hertz_restitution_inverts_its_damping_ratio() {
        for e in [0.06, 0.3, 0.5, 0.9, 1.0] {
            let beta = Hertz::new(5e6, 0.3, e).beta;
            let zeta = -(5.0 as Real / 6.0).sqrt() * beta;
            assert!(
                (restitution_of_damping_ratio(zeta) - e).abs() < 1e-12,
                "{e}"
            );
        }
    }

    /// The Tsuji restitution gives LIGGGHTS's alpha to rounding, over the range of
    /// restitutions cases use, a restitution of 1 an alpha of 0; below e = 0.11 LIGGGHTS's
    /// damping is beyond the polynomial's reach (alpha(0) = 1.27), and refused.
    #[test]
    fn tsuji_restitution_reproduces_liggghts_damping() {
        assert!(tsuji_restitution(0.1).is_err());
        for e in [0.2, 0.3, 0.5, 0.551, 0.7, 0.9, 0.99, 1.0] {
            let ln_e: Real = Real::ln(e);
            let beta = ln_e / (ln_e * ln_e + std::f64::consts::PI.powi(2)).sqrt();
            let alpha = tsuji_alpha(tsuji_restitution(e).unwrap());
            let want = 5.0_f64.sqrt() * beta.abs();
            assert!((alpha - want).abs() <= 1e-14, "e {e}: {alpha} vs {want}");
        }
    }
}
