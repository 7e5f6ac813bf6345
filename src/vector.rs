//! Loops compiled for the widest vector unit the CPU has.
//!
//! The repository builds gbpm for x86-64-v3 (AVX2 and FMA, `.cargo/config.toml`); a build
//! without that (`cargo install`, or RUSTFLAGS set) targets the x86-64 baseline, two doubles
//! a vector. For either, the loops written lane by lane (the contact law over a batch of
//! contacts, the Gear sweep over a block of components) are compiled again for AVX2 (four
//! doubles) and AVX-512 (eight), each in a `#[target_feature]` function into which the loop
//! is inlined (`#[inline(always)]`), and the widest the CPU has is chosen at run time
//! ([`width`]). Lane-wise IEEE operations give the same bits at any width (Rust fuses no
//! multiply and add unasked), so the choice changes only the speed.

/// A vector unit the lane loops have a copy for, narrowest first.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Width {
    /// The build's own target: two doubles on the x86-64 baseline, four for x86-64-v3.
    Baseline,
    /// AVX2, four doubles.
    Avx2,
    /// AVX-512F, eight doubles.
    Avx512,
}

/// Whether this CPU can run the loops' copy for `width`.
#[inline]
pub fn has(width: Width) -> bool {
    match width {
        Width::Baseline => true,
        #[cfg(target_arch = "x86_64")]
        Width::Avx2 => std::arch::is_x86_feature_detected!("avx2"),
        #[cfg(target_arch = "x86_64")]
        Width::Avx512 => std::arch::is_x86_feature_detected!("avx512f"),
        #[cfg(not(target_arch = "x86_64"))]
        _ => false,
    }
}

/// The widest vector unit of this CPU that the lane loops have a copy for.
#[inline]
pub fn width() -> Width {
    if has(Width::Avx512) {
        Width::Avx512
    } else if has(Width::Avx2) {
        Width::Avx2
    } else {
        Width::Baseline
    }
}

/// Every width this CPU can run, narrowest first (for tests that compare them).
pub fn available() -> Vec<Width> {
    [Width::Baseline, Width::Avx2, Width::Avx512]
        .into_iter()
        .filter(|w| has(*w))
        .collect()
}

/// The CPU features the build was compiled for (its `target-cpu`) that this CPU lacks: code
/// compiled for them would stop on an illegal instruction, so the binary checks first.
pub fn missing_features() -> Vec<&'static str> {
    #[allow(unused_mut)]
    let mut missing = Vec::new();
    #[cfg(target_arch = "x86_64")]
    macro_rules! check {
        ($($feature:tt),*) => {$(
            if cfg!(target_feature = $feature) && !std::arch::is_x86_feature_detected!($feature) {
                missing.push($feature);
            }
        )*};
    }
    #[cfg(target_arch = "x86_64")]
    check!(
        "sse3", "ssse3", "sse4.1", "sse4.2", "popcnt", "avx", "avx2", "bmi1", "bmi2", "f16c",
        "fma", "lzcnt", "movbe", "avx512f"
    );
    missing
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_width_is_the_widest_the_cpu_has() {
        let available = available();
        assert_eq!(available[0], Width::Baseline);
        assert_eq!(width(), *available.last().unwrap());
        assert!(missing_features().is_empty(), "{:?}", missing_features());
    }
}
