//! Closed-form solutions of single contacts, the yardsticks of the collision tests.

use crate::Real;
use std::f64::consts::PI;

/// Restitution and duration of a linear spring-dashpot contact (effective mass `m_eff`,
/// stiffness `kn`, damping `gamma`). Without the clamp the contact lasts half a damped period,
/// e = exp(-pi beta / omega). With it (LIGGGHTS `limitForce on`) the force reaches zero at t*
/// where kn d + gamma d' = 0, after which the bodies drift apart at constant speed until the
/// overlap closes: e = -d'(t*) / v, t_c = t* + d(t*) / -d'(t*).
pub fn spring_dashpot(m_eff: Real, kn: Real, gamma: Real, limit_force: bool) -> (Real, Real) {
    let beta = gamma / (2.0 * m_eff);
    let w = (kn / m_eff - beta * beta).sqrt();
    if !limit_force {
        return ((-beta * PI / w).exp(), PI / w);
    }
    let t_star = (PI - (gamma * w).atan2(kn - gamma * beta)) / w;
    // Unit impact speed: d = e^{-bt} sin(wt) / w.
    let d = (-beta * t_star).exp() * (w * t_star).sin() / w;
    let dd = (-beta * t_star).exp() * ((w * t_star).cos() - beta / w * (w * t_star).sin());
    (-dd, t_star + d / -dd)
}

/// Duration of an elastic Hertz contact at impact speed `v`: 2.9432 d_max / v with
/// d_max = (15 m_eff v^2 / (16 Y* sqrt(R_eff)))^(2/5) (Landau & Lifshitz).
pub fn hertz_elastic_duration(m_eff: Real, y_eff: Real, r_eff: Real, v: Real) -> Real {
    let d_max = (15.0 * m_eff * v * v / (16.0 * y_eff * r_eff.sqrt())).powf(0.4);
    2.943_2 * d_max / v
}

/// Peak overlap and force of an elastic Hertz contact at impact speed `v`:
/// d_max = (15 m_eff v^2 / (16 Y* sqrt(R_eff)))^(2/5), F_max = 4/3 Y* sqrt(R_eff) d_max^(3/2).
pub fn hertz_elastic_peak(m_eff: Real, y_eff: Real, r_eff: Real, v: Real) -> (Real, Real) {
    let d_max = (15.0 * m_eff * v * v / (16.0 * y_eff * r_eff.sqrt())).powf(0.4);
    (d_max, 4.0 / 3.0 * y_eff * r_eff.sqrt() * d_max.powf(1.5))
}
