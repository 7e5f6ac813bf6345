//! The tests that run the reference programs (LIGGGHTS, YADE, LAMMPS, VTK's Python reader),
//! one libtest-mimic harness: a trial whose program is missing is reported as ignored with
//! the reason (failed under `GBPM_REQUIRE_REFERENCE_CODES=1`). Each module gives its trials;
//! Open MPI's shared session directory is blocked for all of them (`cross_code`).

#[path = "../common/mod.rs"]
mod common;

mod bench;
mod cross_code;
mod snapshot_readers;

use libtest_mimic::Arguments;

fn main() {
    let args = Arguments::from_args();
    let blocked = cross_code::block_shared_mpi_session_dir();
    let mut trials = cross_code::trials(&args);
    trials.extend(bench::trials(&args));
    trials.extend(snapshot_readers::trials());
    let conclusion = libtest_mimic::run(&args, trials);
    // `exit` runs no destructor: the blocked folder is removed first.
    drop(blocked);
    conclusion.exit();
}
