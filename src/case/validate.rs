//! The scene's value checks, in one place: each returns the value or the reason it is refused
//! (`must be > 0, got -1`); the caller names the field (and the file's line) in its own error
//! type. The same value gets the same reason wherever it is read: case file, particle source,
//! wall, sand-fill scenario.

use crate::{Real, Vec3};

/// Why a value is refused.
pub type Reason = String;

/// `v`, if finite.
pub fn finite(v: Real) -> Result<Real, Reason> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(format!(
            "must be a finite number, got {}",
            crate::error::number(v)
        ))
    }
}

/// `v`, each component finite.
pub fn finite3(v: [Real; 3]) -> Result<Vec3, Reason> {
    for c in v {
        finite(c)?;
    }
    Ok(Vec3::from(v))
}

/// `v`, if finite (checked first, with its own reason) and > 0.
pub fn positive(v: Real) -> Result<Real, Reason> {
    if finite(v)? > 0.0 {
        Ok(v)
    } else {
        Err(greater_than_zero_reason(v))
    }
}

/// `v`, if finite (checked first, with its own reason) and >= 0.
pub fn non_negative(v: Real) -> Result<Real, Reason> {
    if finite(v)? >= 0.0 {
        Ok(v)
    } else {
        Err(at_least_zero_reason(v))
    }
}

/// `v`, if finite and > 0; one reason (`must be > 0`) for both, as a size or a rate in a
/// particle source reads it.
pub fn above_zero(v: Real) -> Result<Real, Reason> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(greater_than_zero_reason(v))
    }
}

/// `v`, if finite and >= 0; one reason (`must be >= 0`) for both.
pub fn at_least_zero(v: Real) -> Result<Real, Reason> {
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        Err(at_least_zero_reason(v))
    }
}

fn greater_than_zero_reason(v: Real) -> Reason {
    format!("must be > 0, got {}", crate::error::number(v))
}

fn at_least_zero_reason(v: Real) -> Reason {
    format!("must be >= 0, got {}", crate::error::number(v))
}

/// A Poisson ratio: finite, in [0, 0.5].
pub fn poisson_ratio(nu: Real) -> Result<Real, Reason> {
    if (0.0..=0.5).contains(&finite(nu)?) {
        Ok(nu)
    } else {
        Err(format!("must be in [0, 0.5], got {nu}"))
    }
}

/// A coefficient of restitution: finite, in (0.05, 1] (LIGGGHTS' range).
pub fn restitution(e: Real) -> Result<Real, Reason> {
    if finite(e)? > 0.05 && e <= 1.0 {
        Ok(e)
    } else {
        Err(format!(
            "must be in (0.05, 1] (as LIGGGHTS requires), got {e}"
        ))
    }
}

/// A lattice's spacing, m: more than 2 `radius` + 2 `jitter`, so that no two jittered spheres
/// of radius up to `radius` overlap.
pub fn lattice_spacing(spacing: Real, radius: Real, jitter: Real) -> Result<Real, Reason> {
    let min_spacing = 2.0 * radius + 2.0 * jitter;
    if spacing <= min_spacing {
        Err(format!(
            "must exceed 2 radius + 2 jitter = {min_spacing:e} m so that no two jittered spheres overlap, got {spacing:e}"
        ))
    } else {
        Ok(spacing)
    }
}

/// The search's periodic-length rule for spheres of radius up to `largest` (m) with the
/// default skin: a periodic axis of length `length` (m) at least
/// [`crate::neighbour::shortest_period`] long; the reason (naming the axis) otherwise.
pub fn periodic_length(axis: usize, length: Real, largest: Real) -> Result<(), Reason> {
    let eps = 2.0 * largest;
    let skin = crate::neighbour::DEFAULT_SKIN_FRACTION * eps;
    crate::neighbour::check_period(axis, length, eps, skin)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_check_refuses_what_it_names_and_passes_the_rest() {
        assert_eq!(finite(1.5), Ok(1.5));
        assert_eq!(
            finite(Real::NAN).unwrap_err(),
            "must be a finite number, got NaN"
        );
        assert_eq!(positive(0.0).unwrap_err(), "must be > 0, got 0");
        assert!(positive(Real::INFINITY).unwrap_err().contains("finite"));
        assert_eq!(non_negative(0.0), Ok(0.0));
        assert_eq!(non_negative(-1.0).unwrap_err(), "must be >= 0, got -1");
        assert_eq!(above_zero(Real::NAN).unwrap_err(), "must be > 0, got NaN");
        assert_eq!(
            at_least_zero(Real::INFINITY).unwrap_err(),
            "must be >= 0, got inf"
        );
        assert!(finite3([0.0, Real::NAN, 1.0]).is_err());
        assert_eq!(poisson_ratio(0.5), Ok(0.5));
        assert_eq!(
            poisson_ratio(0.6).unwrap_err(),
            "must be in [0, 0.5], got 0.6"
        );
        assert!(restitution(0.05).is_err() && restitution(1.0).is_ok());
        assert!(lattice_spacing(2.0, 1.0, 0.0).is_err() && lattice_spacing(2.1, 1.0, 0.0).is_ok());
    }
}
