//! Loops compiled for the widest vector unit the CPU has.
//!
//! The build targets the x86-64 baseline (two doubles a vector), so that the binary runs on
//! any x86-64 machine; the loops written lane by lane (the contact law over a batch of
//! contacts, the Gear sweep over a block of components) are compiled a second time for
//! AVX-512 (eight doubles), in a `#[target_feature(enable = "avx512f")]` function into
//! which the loop is inlined (`#[inline(always)]`), and chosen at run time by [`avx512`].
//! Lane-wise IEEE operations give the same bits at any width (Rust fuses no multiply and add
//! unasked), so the choice changes only the speed.

/// True when the CPU has AVX-512F, so that the AVX-512 copies of the loops may run.
#[inline]
pub fn avx512() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx512f")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}
