//! Runs a case file from Rust: `cases/two-sphere.toml` (or the file given as the first
//! argument) is read and checked as `gbpm run` does, each point of its sweep is stepped with
//! the integrator and search it names, and the final state of its spheres is printed.
//!
//! `cargo run --example run_case_file [-- CASE.toml]`

use std::path::PathBuf;

fn main() -> gbpm::Result<()> {
    let path = std::env::args_os().nth(1).map_or_else(
        || PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("cases/two-sphere.toml"),
        PathBuf::from,
    );
    // A bad file is an error naming the file, the line and the field.
    for case in gbpm::case::load(&path)? {
        let mut sim = case.simulation(case.integrator, case.search)?;
        sim.run(case.steps, |_| {})?;
        println!(
            "{}: {} steps of {:e} s ({}, {})",
            case.name, case.steps, case.dt, case.integrator, case.search
        );
        let p = &sim.particles;
        for i in 0..p.len() {
            println!(
                "  sphere {i}: x = {:?} m, v = {:?} m/s",
                p.position[i].as_slice(),
                p.velocity[i].as_slice()
            );
        }
    }
    Ok(())
}
