//! The run's tests: the sand fill job end to end, checkpoints and restart, interruption by
//! real signals, the command line, and the library used without it (a crate outside the
//! repository).

#[path = "../common/mod.rs"]
mod common;

mod cli;
mod consumer;
mod interruption;
mod restart;
mod sandfill_job;
