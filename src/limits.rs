//! Limits checked before a run allocates or steps: the particle count (ids are `u32`), the
//! memory the run will need against the memory available, and the step count. Each returns
//! the reason with the bound; the caller names the field (scenario or case file).

use crate::Real;

/// Most particles a run may have: ids (contact pairs, neighbour lists) are `u32`.
pub const MAX_PARTICLES: usize = u32::MAX as usize;

/// Most steps a run may take: 1e11. Step counts stay exact in the f64 time step * dt (below
/// 2^53), and a run can end: the fastest case (two spheres) steps at ~1e7 steps/s, so 1e11
/// steps is hours; a fill of 4060 at 1e11 steps would be years, a typo, not a plan.
pub const MAX_STEPS: u64 = 100_000_000_000;

/// Largest |coordinate| of a domain bound, m: 1e6 (1000 km), far past any granular system,
/// so a bound beyond is a slip of units or exponent. The spacing of f64 values there is
/// 1.2e-10 m, which the sand fill's resting overlap (5e-8 m) still spans 400 times; at the
/// +-1e300 once accepted it is 1e284 m (`docs/limits.md`).
pub const MAX_DOMAIN_COORDINATE: Real = 1e6;

/// Bytes a run needs per particle, an upper bound measured on sand fills (`docs/limits.md`):
/// the particles, the integrator's carried state, the search, the contacts of a settled bed,
/// and a case file's spheres while they are read.
pub const BYTES_PER_PARTICLE: u64 = 2048;

/// Bytes a run needs besides its particles (the binary, the thread pool, buffers).
pub const BYTES_FIXED: u64 = 64 << 20;

/// Set to `1` to run past the memory check.
pub const ALLOW_MEMORY_ENV: &str = "GBPM_ALLOW_MEMORY";

/// Bytes a run of `particles` particles is estimated to need.
pub fn estimated_bytes(particles: usize) -> u64 {
    BYTES_FIXED.saturating_add((particles as u64).saturating_mul(BYTES_PER_PARTICLE))
}

/// The machine's available memory (`MemAvailable` of `/proc/meminfo`), bytes; `None` where it
/// cannot be read (another OS), and then the memory check is skipped.
pub fn available_bytes() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let kib: u64 = text
        .lines()
        .find_map(|l| l.strip_prefix("MemAvailable:"))?
        .split_whitespace()
        .next()?
        .parse()
        .ok()?;
    Some(kib.saturating_mul(1024))
}

/// Checks a particle count before anything is allocated: at most [`MAX_PARTICLES`], and an
/// estimated need ([`estimated_bytes`]) within `available` bytes (skipped when `None`, or
/// when [`ALLOW_MEMORY_ENV`] is `1`). The reason gives the estimate, the memory available
/// and the override.
pub fn check_particles(particles: usize, available: Option<u64>) -> Result<(), String> {
    if particles > MAX_PARTICLES {
        return Err(format!(
            "{particles} particles: at most {MAX_PARTICLES} (particle ids are 32-bit)"
        ));
    }
    let need = estimated_bytes(particles);
    match available {
        Some(free) if need > free && !memory_check_overridden() => Err(format!(
            "{particles} particles need an estimated {} ({BYTES_PER_PARTICLE} bytes a particle), \
             above the {} this machine has available (MemAvailable); use fewer particles, or set \
             {ALLOW_MEMORY_ENV}=1 to run anyway",
            gib(need),
            gib(free)
        )),
        _ => Ok(()),
    }
}

fn memory_check_overridden() -> bool {
    std::env::var(ALLOW_MEMORY_ENV).is_ok_and(|v| v == "1")
}

fn gib(bytes: u64) -> String {
    format!("{:.2} GiB", bytes as Real / (1u64 << 30) as Real)
}

/// Checks a step count, given as a real (`duration / dt` before rounding, or `steps`):
/// finite, and at most [`MAX_STEPS`].
pub fn check_steps(steps: Real) -> Result<(), String> {
    if steps.is_finite() && steps <= MAX_STEPS as Real {
        Ok(())
    } else {
        Err(format!(
            "{steps:e} steps: at most {:e} (so that a run ends, and step * dt stays exact)",
            MAX_STEPS as Real
        ))
    }
}

/// Checks the step count of a run from step 0 (a scenario, a case file, `gbpm sandfill
/// --steps`), given as a real after rounding: at least 1, since a run of 0 steps writes its
/// input back as a result, and [`check_steps`].
pub fn check_fresh_steps(steps: Real) -> Result<(), String> {
    if steps < 1.0 {
        return Err(format!(
            "{} steps: a run takes at least 1 step",
            crate::error::number(steps)
        ));
    }
    check_steps(steps)
}

/// Checks a domain bound (one coordinate, m): finite and within [`MAX_DOMAIN_COORDINATE`].
pub fn check_domain_coordinate(x: Real) -> Result<(), String> {
    if x.is_finite() && x.abs() <= MAX_DOMAIN_COORDINATE {
        Ok(())
    } else {
        Err(format!(
            "{} m: a domain bound is within +-{MAX_DOMAIN_COORDINATE:e} m (so that positions \
             keep their digits)",
            crate::error::number(x)
        ))
    }
}

/// Most points a case file's sweep may have: 10,000 (a grid's is the product of its lists'
/// lengths, checked before any point is made). Each point is a run: 1e4 runs of the fastest
/// case (two spheres, 0.1 s) take 17 minutes, of a 1 s case three hours; a grid of 1000^3
/// points grew to 6 GB before it ran one.
pub const MAX_SWEEP_POINTS: u64 = 10_000;

/// Longest case name, bytes: it names folders (`out/NAME`, `NAME--p_v`), which the
/// filesystem bounds at 255 bytes with the sweep point's label appended.
pub const MAX_NAME_BYTES: usize = 100;

/// Longest folder name a case point may have, bytes: 200, below the 255 of NAME_MAX (Linux
/// file systems) with room for the `-dtKx` that `gbpm compare --dt-scale K` appends.
pub const MAX_FOLDER_BYTES: usize = 200;

/// Checks that `name` is one plain path component of at most `max` bytes: not empty, not
/// `.` or `..`, no `/`, `\` or control character (NUL included), so that a folder named after
/// it stays inside its parent.
pub fn check_component(name: &str, max: usize) -> Result<(), String> {
    let shown = format!("{:?}", name.chars().take(40).collect::<String>());
    let reason = if name.is_empty() {
        "is empty".to_string()
    } else if name == "." || name == ".." {
        "is a reference to a folder, not a name".to_string()
    } else if name.contains(['/', '\\']) {
        "holds a slash".to_string()
    } else if name.chars().any(char::is_control) {
        "holds a control character".to_string()
    } else if name.len() > max {
        format!("is {} bytes long, above the {max} allowed", name.len())
    } else {
        return Ok(());
    };
    Err(format!(
        "{shown}{} {reason}: it names a folder, so it must be one plain path component",
        if name.chars().count() > 40 { "..." } else { "" }
    ))
}
