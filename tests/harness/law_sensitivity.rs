//! A changed contact law fails the 4060 fill's comparison with the recorded LIGGGHTS run:
//! with gamma_n doubled (binary restitution 0.551 -> 0.342) at least one tested row of
//! `sandfill-4060` leaves its tolerance, while the case as shipped passes against the same
//! recording (`tests/live/cross_code.rs`). The fill is chaotic, so this is a statistics test: the
//! rows compared are bed height, packing, coordination, KE decay time and peak KE, within the
//! tolerances the shipped case file gives.
//!
//! What moves is the run's own integrator's response (Gear 5 leaves the more damped bed
//! vibrating and 5 % lower); under velocity Verlet the same change moves only the coordination,
//! by about 1 %: docs/fill-sensitivity.md has the measurements.

use gbpm::harness::compare::{self, Code};
use std::path::PathBuf;

#[test]
fn doubling_gamma_n_fails_the_4060_fill_against_the_recorded_liggghts_run() {
    let path = compare::suite::find("sandfill-4060").unwrap();
    let shipped = gbpm::case::load(&path).unwrap();
    let gamma_n = shipped[0].materials.law(0, 0).normal;
    let doubled = match gamma_n {
        gbpm::contact::NormalModel::Hooke(gbpm::contact::model::Hooke { gamma_n, .. }) => {
            2.0 * gamma_n
        }
        other => panic!("sandfill-4060 is a Hooke fill, not {other:?}"),
    };
    let set = [("pair.0.gamma_n".to_string(), format!("{doubled:e}"))];
    let cases = gbpm::case::load::load_with(&path, &set).unwrap();
    let recorded = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("reference/liggghts");
    let out = tempfile::tempdir().unwrap();
    let rows = compare::suite::run(
        &cases,
        &[Code::Liggghts],
        out.path(),
        None,
        None,
        &|code, case, _| compare::load_reference(code, case, &recorded.join(&case.name)),
    )
    .unwrap();
    let tested: Vec<_> = rows
        .iter()
        .filter(|r| r.metric.tolerance.is_some())
        .collect();
    println!("{}", compare::suite::table(&rows));
    assert!(tested.len() >= 4, "{}", compare::suite::table(&rows));
    assert!(
        tested.iter().any(|r| !r.metric.pass()),
        "gamma_n doubled still passes every row:\n{}",
        compare::suite::table(&rows)
    );
}
