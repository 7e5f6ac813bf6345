//! The harness's tests that run no reference program: the LIGGGHTS and YADE parsers on good,
//! malformed and fuzzed files, broken references refused, a changed law failing its recorded
//! comparison, the integrators' pinned behaviour (`gbpm::harness::study`), and the README's
//! tables against the case files and the recorded bench.

#[path = "../common/mod.rs"]
mod common;

mod broken_references;
mod integrator_regression;
mod law_sensitivity;
mod parsers;
mod parsers_fuzz;
mod readme_bounds;
mod readme_speed;
