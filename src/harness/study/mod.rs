//! The integrator study, `gbpm integrators`: the chapter's open question (7.1) of
//! the trade-off between the Gear order, the corrector set, velocity Verlet, accuracy and
//! cost, answered with measurements.
//!
//! - [`problems`]: the test problems with their closed forms, one run per variant and time step;
//! - [`sweep`]: the time-step grid, the stability limit, the observed order;
//! - [`cost`]: ns per particle-step on a short sand fill, and of the integrator alone;
//! - [`driver`]: the whole study, quick or full, into one [`driver::Study`];
//! - [`report`]: CSV files and the Markdown summary;
//! - `plots` (feature `cli`): PNG and SVG figures.

pub mod cost;
pub mod driver;
#[cfg(feature = "cli")]
pub mod plots;
pub mod problems;
pub mod report;
pub mod sweep;
