//! A case's `[[insert]]` tables checked and turned into [`Insertion`]s, and the probe spheres
//! that stand for what they will insert in the case's checks (contact times, impact speeds,
//! the pairs that meet).

use super::file::InsertFile;
use super::validate;
use super::walls::FieldError;
use crate::Real;
use crate::domain::Domain;
use crate::flow::{Draw, Insertion};
use crate::particles::Particles;
use crate::{Result, Vec3};

/// Random centres tried per sphere when the table gives no `attempts`.
const DEFAULT_ATTEMPTS: u32 = 100;

/// The insertions of `tables`; `material(field, name)` gives a material's index and
/// `density(index)` its density.
pub(super) fn resolve(
    tables: &[InsertFile],
    err: FieldError,
    material: &dyn Fn(&str, &str) -> Result<usize>,
    density: &dyn Fn(usize) -> Real,
    domain: &Domain,
) -> Result<Vec<Insertion>> {
    let mut out = Vec::new();
    for (k, t) in tables.iter().enumerate() {
        let field = |n: &str| format!("insert.{k}.{n}");
        let m = material(&field("material"), &t.material)?;
        let radius =
            super::particles::radius_draw(&t.radius).map_err(|(f, r)| err(&field(&f), r))?;
        let (min, max) = (Vec3::from(t.min), Vec3::from(t.max));
        for (name, v) in [
            ("min", min),
            ("max", max),
            ("velocity", Vec3::from(t.velocity)),
        ] {
            if validate::finite3(v.into()).is_err() {
                return Err(err(&field(name), "must be finite".into()));
            }
        }
        if (0..3).any(|a| max[a] < min[a]) {
            return Err(err(&field("max"), "must be >= min on every axis".into()));
        }
        if (0..3).any(|a| min[a] < domain.min[a] || max[a] > domain.max[a]) {
            return Err(err(
                &field("max"),
                format!(
                    "the box [{:?}, {:?}] m reaches outside the domain",
                    t.min, t.max
                ),
            ));
        }
        validate::above_zero(t.rate).map_err(|r| err(&field("rate"), r))?;
        if t.every == 0 {
            return Err(err(&field("every"), "must be >= 1".into()));
        }
        if t.count == 0 {
            return Err(err(&field("count"), "must be at least 1, got 0".into()));
        }
        if t.attempts == Some(0) {
            return Err(err(&field("attempts"), "must be >= 1".into()));
        }
        out.push(Insertion {
            material: m as u16,
            density: density(m),
            radius,
            min,
            max,
            rate: t.rate,
            every: t.every,
            count: t.count,
            velocity: Vec3::from(t.velocity),
            seed: t.seed,
            attempts: t.attempts.unwrap_or(DEFAULT_ATTEMPTS),
        });
    }
    Ok(out)
}

/// `p` with, for each insertion, a sphere of its smallest and one of its largest radius at
/// its box's centre with its velocity: what the checks of a case read in place of spheres
/// that do not exist yet.
pub(super) fn with_probes(p: &Particles, insertions: &[Insertion]) -> Particles {
    let mut probe = p.clone();
    for ins in insertions {
        let smallest = match &ins.radius.kind {
            Draw::Single => ins.radius.largest,
            Draw::Uniform(q) => ins.radius.largest * (1.0 - q),
            Draw::Discrete(radii, _) => radii.iter().copied().fold(Real::INFINITY, Real::min),
        };
        let centre = 0.5 * (ins.min + ins.max);
        for r in [smallest, ins.radius.largest] {
            let v = ins.velocity;
            probe.push_material(ins.material, r, ins.density, centre, v, Vec3::zeros());
        }
    }
    probe
}
