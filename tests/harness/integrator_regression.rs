//! Integrator regression (issue 6): the measured behaviour of every integrator variant is
//! pinned, so that a change that breaks an integrator (a coefficient, the predictor, the
//! start-up, the force evaluation point) fails here.
//!
//! Invariants and why each tolerance is what it is:
//! - observed order on smooth problems (oscillator, Hertz squeeze) within a band around the
//!   nominal order: the nominal is q - 1 for Gear with exact start-up, min(q - 1, 4) with the
//!   chapter's zero start-up (the fourth derivative starts O(1) wrong), 2 for Verlet. The
//!   bands are the measured pre-asymptotic spread plus a margin, asymmetric where the
//!   position-only sets converge from above;
//! - degraded order on the spring-dashpot collision (the force jumps at contact onset) within
//!   a band around what was measured: order 1 in the restitution for every scheme, about 2 in
//!   the contact time for Gear and 1 for Verlet (Verlet evaluates the damping with the
//!   half-step velocity);
//! - deterministic numbers pinned tightly: the largest stable omega dt (bisection, 1e-4
//!   relative precision, pinned at 2 %), the spectral radius of one step at the sand fill's
//!   dt (pinned at 10 %), the oscillator error at one dt (pinned at 10 %). These are exact
//!   functions of the coefficients, so a swapped c0 (19/90 vs 19/120 changes them by 10-75 %)
//!   fails while round-off (1e-12) never does;
//! - the elastic gas: Verlet's energy error stays bounded, each Gear variant's drift per
//!   second is under a bound at dt = t_c / 16; the gas is chaotic, so these bounds are 2-3
//!   times the measured value, and the sign of Gear's drift follows its spectral radius.
//!
//! Sizes are those of `gbpm integrators --quick`; the whole file runs in well under a minute
//! with `cargo test --release`. The measured values quoted come from the quick study
//! (`gbpm integrators --quick`, 2026-12-14).

use gbpm::harness::study::driver::{self, CaseSweep};
use gbpm::harness::study::problems::{self, Gas, HertzSqueeze, StartUp, VARIANTS, Variant};
use gbpm::harness::study::sweep;
use std::f64::consts::PI;
use std::process::Command;
use std::sync::OnceLock;

/// Stability limits (steps per t_c) of every variant, computed once.
fn limits() -> &'static Vec<f64> {
    static L: OnceLock<Vec<f64>> = OnceLock::new();
    L.get_or_init(|| {
        VARIANTS
            .iter()
            .map(|&v| sweep::min_steps_per_contact(sweep::stability_limit(v)))
            .collect()
    })
}

/// The quick study's grid.
fn grid() -> Vec<f64> {
    let o = driver::StudyOptions::quick();
    sweep::grid(o.n_max, 1.0, o.per_octave)
}

fn order(c: &CaseSweep, v: usize, metric: usize) -> f64 {
    c.variants[v].orders[metric].unwrap_or_else(|| {
        panic!(
            "{} {}: no order fitted",
            c.name,
            c.variants[v].variant.label()
        )
    })
}

fn check_band(what: &str, v: Variant, value: f64, lo: f64, hi: f64) {
    assert!(
        value > lo && value < hi,
        "{what} {}: {value:.4e} outside ({lo:.4e}, {hi:.4e})",
        v.label()
    );
}

#[test]
fn smooth_oscillator_order_is_nominal_with_exact_start_up() {
    // Measured (quick): gear4 3.14, gear5 4.00 / 4.21, gear6 5.01 / 5.26, verlet 2.00.
    // Band [nominal - 0.25, nominal + 0.4]: the position-only sets converge from above.
    let c = driver::oscillator_case(&grid(), limits(), StartUp::Exact);
    for (i, v) in VARIANTS.iter().enumerate() {
        let nominal = v.gear_values().map_or(2.0, |q| (q - 1) as f64);
        check_band(
            "oscillator order (exact start)",
            *v,
            order(&c, i, 0),
            nominal - 0.25,
            nominal + 0.4,
        );
    }
}

#[test]
fn smooth_problems_order_with_chapter_start_up_is_capped_at_four() {
    // Oscillator, measured (quick): gear4 3.14, gear5 4.00 / 4.16, gear6 4.25 / 3.96, verlet
    // 2.00. Hertz squeeze energy error: gear4 3.10, gear5 4.52 / 4.51, gear6 4.00 / 4.00,
    // verlet 2.00. Nominal min(q - 1, 4); band [nominal - 0.3, nominal + 0.7]: gear5's energy
    // error on the Hertz contact converges from above (4.5 at these dt), and the zero
    // start-up makes gear6's slope wander around 4 by +-0.3.
    let g = grid();
    let osc = driver::oscillator_case(&g, limits(), StartUp::Chapter);
    let hertz = driver::hertz_case(&g, limits());
    for (i, v) in VARIANTS.iter().enumerate() {
        let nominal = v.gear_values().map_or(2.0, |q| ((q - 1) as f64).min(4.0));
        for c in [&osc, &hertz] {
            check_band(
                &format!("{} order (chapter start)", c.name),
                *v,
                order(c, i, 0),
                nominal - 0.3,
                nominal + 0.7,
            );
        }
    }
}

#[test]
fn spring_dashpot_collision_has_the_measured_degraded_order() {
    // The damping force jumps from 0 to gamma_n v at contact onset (and, without limitForce,
    // from -gamma_n v to 0 at the end): every scheme's restitution error is first order
    // (measured, quick, worst over 4 x 4 entry/exit phases: 0.99-1.02 for Gear, 0.99 and
    // 1.05 for Verlet, with and without limitForce). The contact time is second order for
    // Gear (1.96-2.04) but first order for Verlet (1.01), whose damping sees the half-step
    // velocity. Bands +-0.2 around the measurement: the envelope over 16 phases still wobbles
    // by ~0.05 between grid points, and a change of the order by 1 is what must fail.
    let g = grid();
    for limit_force in [true, false] {
        let c = driver::collision_case(&g, limits(), limit_force, 4);
        for (i, v) in VARIANTS.iter().enumerate() {
            let tag = format!("{} restitution order", c.name);
            check_band(&tag, *v, order(&c, i, 0), 0.8, 1.25);
            let tag = format!("{} contact-time order", c.name);
            match v.gear_values() {
                Some(_) => check_band(&tag, *v, order(&c, i, 1), 1.75, 2.25),
                None => check_band(&tag, *v, order(&c, i, 1), 0.8, 1.2),
            }
        }
    }
}

#[test]
fn frictional_wall_impact_spin_error_converges() {
    // Sliding impact with spin: the force has a kink (not a jump) at onset, so errors fall
    // faster than on the dashpot. Measured spin-error order (quick) 2.05 (gear4), 2.13
    // (gear5), 2.24 (gear6), 2.09 (verlet); band [1.7, 2.7], the envelope's wobble plus a
    // margin that still fails an order-1 error. Plus every error at n = 1000 below 5e-6
    // (measured at most 1.22e-6, gear4's e_n; 4 x margin, while a lost order would put it
    // near 1e-3).
    let c = driver::impact_case(&grid(), limits(), 4);
    for (i, v) in VARIANTS.iter().enumerate() {
        check_band("wall-impact spin order", *v, order(&c, i, 0), 1.7, 2.7);
        let finest = &c.variants[i].rows[0];
        assert!(finest.0 >= 999.0);
        assert!(
            finest.1.iter().all(|&e| e < 5e-6),
            "{}: errors at n = 1000 {:?}",
            v.label(),
            finest.1
        );
    }
}

#[test]
fn stability_limits_and_spectral_radius_are_pinned() {
    // Deterministic: the largest omega dt before the oscillator's energy doubles within
    // 20 000 steps, and rho - 1 of one step at n = 16 (omega dt = pi / 16, the sand fill).
    // Measured (quick and full alike, they do not depend on the study's size):
    let measured = [
        // (omega dt max, rho - 1 at n = 16)
        (1.4144, -2.4e-6), // gear4: dissipative (rho < 1)
        (0.2575, 3.5e-6),  // gear5-vd: rho > 1 at every dt, energy grows slowly
        (0.2831, 2.0e-6),  // gear5-po
        (0.3925, -3.2e-7), // gear6-vd: dissipative below omega dt ~ 0.35
        (0.3572, 1.6e-7),  // gear6-po
        (1.9999, 0.0),     // verlet: |rho| = 1 exactly below omega dt = 2
    ];
    for (v, (w_max, rho1)) in VARIANTS.iter().zip(measured) {
        let w = sweep::stability_limit(*v);
        check_band("omega dt max", *v, w, 0.98 * w_max, 1.02 * w_max);
        let r = sweep::amplification(*v, PI / 16.0) - 1.0;
        if rho1 == 0.0 {
            assert!(r.abs() < 1e-12, "verlet rho - 1 = {r:e}");
        } else {
            let (lo, hi) = if rho1 > 0.0 {
                (0.9 * rho1, 1.1 * rho1)
            } else {
                (1.1 * rho1, 0.9 * rho1)
            };
            check_band("rho - 1 at n = 16", *v, r, lo, hi);
        }
    }
}

#[test]
fn oscillator_error_at_one_step_size_is_pinned() {
    // Deterministic error constants at n = 125 (omega dt = 0.025): a 10 % band catches a
    // changed coefficient (19/90 -> 19/120 changes gear5's error by a factor ~2) but not
    // round-off. Measured values are in the table below (`--quick` oscillator.csv and
    // oscillator-exact-start.csv).
    let measured = MEASURED_OSCILLATOR_ERRORS;
    for (v, (chapter, exact)) in VARIANTS.iter().zip(measured) {
        let e = problems::oscillator_error(*v, 125.0, StartUp::Chapter);
        check_band(
            "oscillator error (chapter)",
            *v,
            e,
            0.9 * chapter,
            1.1 * chapter,
        );
        let e = problems::oscillator_error(*v, 125.0, StartUp::Exact);
        check_band("oscillator error (exact)", *v, e, 0.9 * exact, 1.1 * exact);
    }
}

/// Oscillator phase error at n = 125, (chapter start-up, exact start-up), per variant, from
/// `gbpm integrators` oscillator.csv and oscillator-exact-start.csv (n = 125 is on both the
/// quick and the full grid). gear5-vd and gear5-po differ by a factor 9 (chapter start) and
/// 7 (exact start): the c0 of the corrector sets the error constant.
const MEASURED_OSCILLATOR_ERRORS: [(f64, f64); 6] = [
    (7.0598e-7, 7.0598e-7),  // gear4
    (5.5938e-8, 5.5270e-8),  // gear5-vd
    (6.2339e-9, 8.0375e-9),  // gear5-po
    (2.5596e-9, 9.3365e-10), // gear6-vd
    (1.5656e-9, 2.4663e-10), // gear6-po
    (2.2822e-4, 2.2822e-4),  // verlet
];

/// Quick gas runs, once.
fn gas() -> &'static Vec<problems::GasRun> {
    static G: OnceLock<Vec<problems::GasRun>> = OnceLock::new();
    G.get_or_init(|| {
        let o = driver::StudyOptions::quick();
        let gas = Gas {
            side: o.gas_side,
            dt: o.gas_dt,
        };
        VARIANTS
            .iter()
            .map(|&v| gas.run(v, o.gas_steps, o.gas_every).unwrap())
            .collect()
    })
}

#[test]
fn verlet_energy_error_in_the_elastic_gas_is_bounded() {
    // 125 spheres, 20 000 steps at dt = t_c / 16 (0.2 s). Verlet is symplectic: its energy
    // error does not drift secularly; the contact onset (a kink in the force) adds a small
    // random error per collision. Measured max |dE/E| 1.69e-3, fitted drift -6.8e-3 / s
    // (random walk, not a trend: gear4's is 10 x larger). Bounds 3 x the measurement.
    let g = &gas()[5];
    assert!(g.failed.is_none(), "{:?}", g.failed);
    assert!(g.max_error < 5e-3, "verlet max |dE/E| {:e}", g.max_error);
    assert!(
        g.drift_per_s.abs() < 2e-2,
        "verlet drift {:e} / s",
        g.drift_per_s
    );
}

#[test]
fn gear_energy_drift_in_the_elastic_gas_is_under_its_bound() {
    // Same gas. Measured drift per second (quick): gear4 -6.45e-2 (dissipative, rho < 1),
    // gear5-vd +2.35e-2, gear5-po +1.68e-2, gear6-vd -5.4e-3, gear6-po +9.6e-3. Bounds
    // 2-4 x the measurement (0.13, 0.06, 0.05, 0.02, 0.03): the gas is chaotic and the drift
    // of the higher orders is a random walk plus a small trend (gear6-vd's changes sign between
    // the quick and the full gas), while a broken corrector drifts by 10-100 x; gear4's sign is pinned (its rho < 1 at this dt, so its
    // energy can only decay: a change that made it grow is a broken corrector).
    let bounds = [0.13, 0.06, 0.05, 0.02, 0.03];
    for (i, (v, bound)) in VARIANTS.iter().zip(bounds).enumerate() {
        let g = &gas()[i];
        assert!(g.failed.is_none(), "{}: {:?}", v.label(), g.failed);
        assert!(
            g.drift_per_s.abs() < bound,
            "{}: drift {:e} / s over bound {bound}",
            v.label(),
            g.drift_per_s
        );
    }
    assert!(
        gas()[0].drift_per_s < -0.02,
        "gear4 must lose energy: {}",
        gas()[0].drift_per_s
    );
}

#[test]
fn hertz_squeeze_is_stable_and_accurate_at_the_sand_fill_resolution() {
    // n = 16 steps per t_c: every variant keeps the energy of the smooth Hertz contact to
    // better than 1e-2 over 10 t_c (measured at n = 15.6, hertz.csv: verlet 1.06e-3, Gear at
    // most 1.4e-4; the bound is 10 x the worst, a blow-up or lost order exceeds it).
    let h = HertzSqueeze::new();
    for v in VARIANTS {
        let e = h.energy_error(v, 16.0);
        assert!(e < 1e-2, "{}: {e:e}", v.label());
    }
}

#[test]
fn the_command_writes_its_files() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("integrators");
    let status = Command::new(env!("CARGO_BIN_EXE_gbpm"))
        .args(["integrators", "--quick", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(
        status.status.success(),
        "{}",
        String::from_utf8_lossy(&status.stderr)
    );
    let read = |name: &str| std::fs::read(out.join(name)).unwrap();
    let header = |name: &str| {
        let text = String::from_utf8(read(name)).unwrap();
        assert!(text.lines().count() > 2, "{name} has no rows");
        text.lines().next().unwrap().to_string()
    };
    let case_cols = "variant,scheme,corrector,steps_per_tc,dt_s";
    assert_eq!(header("oscillator.csv"), format!("{case_cols},phase_error"));
    assert_eq!(
        header("oscillator-exact-start.csv"),
        format!("{case_cols},phase_error")
    );
    assert_eq!(header("hertz.csv"), format!("{case_cols},energy_error"));
    for c in ["collision.csv", "collision-nolimit.csv"] {
        assert_eq!(
            header(c),
            format!("{case_cols},restitution_error,contact_time_error")
        );
    }
    assert_eq!(
        header("wall-impact.csv"),
        format!("{case_cols},spin_error,tangential_error,normal_restitution_error")
    );
    assert_eq!(header("gas.csv"), "variant,time_s,relative_energy_error");
    assert_eq!(
        header("cost.csv"),
        "variant,step_ns_per_particle,step_ratio_to_verlet,integrator_ns_per_particle,integrator_ratio_to_verlet"
    );
    assert!(header("stability.csv").starts_with("variant,omega_dt_max,min_steps_per_tc"));
    assert_eq!(header("orders.csv"), "case,metric,variant,order");
    let md = String::from_utf8(read("summary.md")).unwrap();
    assert!(md.contains("| gear5-vd |") && md.contains("| verlet |"));
    for stem in [
        "error-vs-dt-oscillator",
        "error-vs-dt-collision",
        "error-vs-dt-hertz",
        "error-vs-dt-wall-impact",
        "gas-energy",
        "error-vs-cost-collision",
        "error-vs-cost-oscillator",
    ] {
        let png = read(&format!("{stem}.png"));
        assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n", "{stem}.png signature");
        assert!(png.len() > 1000, "{stem}.png is empty");
        let svg = String::from_utf8(read(&format!("{stem}.svg"))).unwrap();
        assert!(svg.trim_start().starts_with("<svg"), "{stem}.svg start");
        assert!(svg.contains("<text"), "{stem}.svg has its labels");
    }
}
