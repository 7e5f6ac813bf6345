//! The spheres of a case file: listed, read from a CSV or LIGGGHTS `read_data` file, or
//! generated on the sand fill's lattice with one radius, uniform radii or a discrete mix.

use super::file::{LatticeFile, ParticlesFile, ParticlesFormat, RadiusFile};
use super::validate;
use crate::flow::{Draw, RadiusDraw};
use crate::{Real, Vec3, sandfill};
use std::path::Path;

/// One sphere before it is placed in [`crate::particles::Particles`].
#[derive(Debug, Clone, PartialEq)]
pub struct Sphere {
    /// Material name.
    pub material: String,
    /// m.
    pub radius: Real,
    /// m.
    pub position: Vec3,
    /// m/s.
    pub velocity: Vec3,
    /// rad/s.
    pub spin: Vec3,
    /// kg/m^3, where the source gives one (a `read_data` file); it must be the material's.
    pub density: Option<Real>,
}

/// A problem in a particle source: the field (relative to the source's table) and why.
pub type SourceError = (String, String);

/// The spheres of a lattice generator.
pub fn lattice(l: &LatticeFile) -> Result<Vec<Sphere>, SourceError> {
    let bad = |field: &str, reason: String| Err((field.to_string(), reason));
    if l.count == 0 {
        return bad("count", "must be at least 1, got 0".into());
    }
    if let Err(reason) = validate::above_zero(l.spacing) {
        return bad("spacing", reason);
    }
    if let Err(reason) = validate::at_least_zero(l.jitter) {
        return bad("jitter", reason);
    }
    let draw = radius_draw(&l.radius)?;
    let largest = draw.largest;
    if let Err(reason) = validate::lattice_spacing(l.spacing, largest, l.jitter) {
        return bad("spacing", reason);
    }
    let spheres = sandfill::lattice(l.count, l.spacing, l.jitter, l.seed, |rng| draw.draw(rng));
    Ok(spheres
        .into_iter()
        .map(|(position, radius)| Sphere {
            material: l.material.clone(),
            radius,
            position,
            velocity: Vec3::zeros(),
            spin: Vec3::zeros(),
            density: None,
        })
        .collect())
}

/// The draw of a radius table, checked: errors name the field.
pub(crate) fn radius_draw(r: &RadiusFile) -> Result<RadiusDraw, SourceError> {
    let positive =
        |field: &str, v: Real| validate::above_zero(v).map_err(|r| (field.to_string(), r));
    Ok(match r {
        RadiusFile::Single(v) => RadiusDraw {
            largest: positive("radius", *v)?,
            kind: Draw::Single,
        },
        RadiusFile::Uniform {
            largest,
            polydispersity,
        } => {
            if !(0.0..1.0).contains(polydispersity) {
                return Err((
                    "radius.polydispersity".into(),
                    format!("must be in [0, 1), got {polydispersity}"),
                ));
            }
            RadiusDraw {
                largest: positive("radius.largest", *largest)?,
                kind: Draw::Uniform(*polydispersity),
            }
        }
        RadiusFile::Discrete {
            radii,
            number_fractions,
            mass_fractions,
        } => {
            if radii.is_empty() {
                return Err((
                    "radius.radii".into(),
                    "must list at least one radius".into(),
                ));
            }
            for r in radii {
                positive("radius.radii", *r)?;
            }
            let weights: Vec<Real> = match (number_fractions, mass_fractions) {
                (Some(w), None) => w.clone(),
                // A mass fraction w of spheres of radius r is w / r^3 by number.
                (None, Some(w)) => w.iter().zip(radii).map(|(w, r)| w / r.powi(3)).collect(),
                _ => {
                    return Err((
                        "radius".into(),
                        "give exactly one of number_fractions and mass_fractions".into(),
                    ));
                }
            };
            if weights.len() != radii.len() {
                return Err((
                    "radius".into(),
                    format!(
                        "{} fractions for {} radii: give one fraction per radius",
                        weights.len(),
                        radii.len()
                    ),
                ));
            }
            if weights.iter().any(|&w| validate::at_least_zero(w).is_err()) {
                return Err(("radius".into(), "fractions must be >= 0".into()));
            }
            let total: Real = weights.iter().sum();
            if total <= 0.0 {
                return Err(("radius".into(), "fractions must not all be 0".into()));
            }
            let mut acc = 0.0;
            let cumulative = weights
                .iter()
                .map(|w| {
                    acc += w / total;
                    acc
                })
                .collect();
            RadiusDraw {
                largest: radii.iter().copied().fold(0.0, Real::max),
                kind: Draw::Discrete(radii.clone(), cumulative),
            }
        }
    })
}

/// The spheres of a particle file, `dir` the case file's folder. Errors name the data file
/// and its line.
pub fn from_file(f: &ParticlesFile, dir: &Path) -> Result<Vec<Sphere>, SourceError> {
    let path = dir.join(&f.path);
    let text = std::fs::read_to_string(&path)
        .map_err(|e| ("path".to_string(), format!("{}: {e}", path.display())))?;
    let at = |line: usize, reason: String| {
        (
            "path".to_string(),
            format!("{}:{line}: {reason}", path.display()),
        )
    };
    match f.format {
        ParticlesFormat::Csv => csv_spheres(&text, f.material.as_deref(), at),
        ParticlesFormat::LiggghtsData => read_data(&text, &f.types, at),
    }
}

fn number(s: &str) -> Result<Real, String> {
    let v: Real = s
        .trim()
        .parse()
        .map_err(|_| format!("`{s}` is not a number"))?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(format!("`{s}` is not finite"))
    }
}

fn csv_spheres(
    text: &str,
    material: Option<&str>,
    at: impl Fn(usize, String) -> SourceError,
) -> Result<Vec<Sphere>, SourceError> {
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_reader(text.as_bytes());
    let header = reader.headers().map_err(|e| at(1, e.to_string()))?.clone();
    let column = |name: &str| header.iter().position(|h| h == name);
    let required = ["x", "y", "z", "radius"];
    let mut index = Vec::new();
    for name in required {
        index
            .push(column(name).ok_or_else(|| at(1, format!("the header has no `{name}` column")))?);
    }
    let optional: Vec<Option<usize>> = ["vx", "vy", "vz", "wx", "wy", "wz"]
        .iter()
        .map(|n| column(n))
        .collect();
    let material_column = column("material");
    if material_column.is_none() && material.is_none() {
        return Err(at(
            1,
            "no `material` column: give `material` in the [[particles_file]] table".into(),
        ));
    }
    let mut spheres = Vec::new();
    for (k, record) in reader.records().enumerate() {
        let line = k + 2;
        let record = record.map_err(|e| at(line, e.to_string()))?;
        let get = |i: usize| -> Result<Real, SourceError> {
            let field = record
                .get(i)
                .ok_or_else(|| at(line, "row too short".into()))?;
            number(field).map_err(|e| at(line, format!("{}: {e}", &header[i])))
        };
        let opt = |i: Option<usize>| i.map_or(Ok(0.0), get);
        let v = |a: usize| -> Result<Vec3, SourceError> {
            Ok(Vec3::new(
                opt(optional[a])?,
                opt(optional[a + 1])?,
                opt(optional[a + 2])?,
            ))
        };
        spheres.push(Sphere {
            material: match material_column {
                Some(i) => record.get(i).unwrap_or_default().to_string(),
                None => material.unwrap_or_default().to_string(),
            },
            radius: get(index[3])?,
            position: Vec3::new(get(index[0])?, get(index[1])?, get(index[2])?),
            velocity: v(0)?,
            spin: v(3)?,
            density: None,
        });
    }
    if spheres.is_empty() {
        return Err(at(1, "no rows".into()));
    }
    Ok(spheres)
}

/// A LIGGGHTS `read_data` file of `atom_style granular`: `N atoms`, an `Atoms` section of
/// `id type diameter density x y z`, and an optional `Velocities` section of
/// `id vx vy vz wx wy wz`.
fn read_data(
    text: &str,
    types: &[String],
    at: impl Fn(usize, String) -> SourceError,
) -> Result<Vec<Sphere>, SourceError> {
    let lines: Vec<&str> = text.lines().collect();
    let mut count = None;
    for (k, l) in lines.iter().enumerate().skip(1) {
        let words: Vec<&str> = l.split_whitespace().collect();
        if words.len() == 2 && words[1] == "atoms" {
            count = Some(
                words[0]
                    .parse::<usize>()
                    .map_err(|_| at(k + 1, format!("`{}` is not an atom count", words[0])))?,
            );
        }
    }
    let count = count.ok_or_else(|| at(1, "no `N atoms` line in the header".into()))?;
    let section = |name: &str| {
        lines
            .iter()
            .position(|l| l.split('#').next().unwrap_or("").trim() == name)
    };
    let rows = |start: usize, what: &str| -> Result<Vec<(usize, Vec<&str>)>, SourceError> {
        let mut out = Vec::new();
        let mut k = start + 1;
        while k < lines.len() && out.len() < count {
            let l = lines[k].split('#').next().unwrap_or("").trim();
            if !l.is_empty() {
                out.push((k + 1, l.split_whitespace().collect()));
            } else if !out.is_empty() {
                break;
            }
            k += 1;
        }
        if out.len() != count {
            return Err(at(
                start + 1,
                format!("{what}: {} rows for {count} atoms (truncated?)", out.len()),
            ));
        }
        Ok(out)
    };
    let atoms = rows(
        section("Atoms").ok_or_else(|| at(1, "no `Atoms` section".into()))?,
        "Atoms",
    )?;
    let mut by_id = std::collections::BTreeMap::new();
    for (line, w) in &atoms {
        if w.len() < 7 {
            return Err(at(
                *line,
                "an atom needs `id type diameter density x y z`".into(),
            ));
        }
        let id: usize = w[0]
            .parse()
            .map_err(|_| at(*line, format!("`{}` is not an atom id", w[0])))?;
        let kind: usize = w[1]
            .parse()
            .map_err(|_| at(*line, format!("`{}` is not an atom type", w[1])))?;
        let material = types.get(kind.wrapping_sub(1)).ok_or_else(|| {
            at(
                *line,
                format!(
                    "atom type {kind} has no material: `types` names {} type(s)",
                    types.len()
                ),
            )
        })?;
        let n = |i: usize| number(w[i]).map_err(|e| at(*line, e));
        let sphere = Sphere {
            material: material.clone(),
            radius: n(2)? / 2.0,
            position: Vec3::new(n(4)?, n(5)?, n(6)?),
            velocity: Vec3::zeros(),
            spin: Vec3::zeros(),
            density: Some(n(3)?),
        };
        if by_id.insert(id, sphere).is_some() {
            return Err(at(*line, format!("atom id {id} appears twice")));
        }
    }
    if let Some(start) = section("Velocities") {
        for (line, w) in rows(start, "Velocities")? {
            if w.len() < 7 {
                return Err(at(line, "a velocity needs `id vx vy vz wx wy wz`".into()));
            }
            let id: usize = w[0]
                .parse()
                .map_err(|_| at(line, format!("`{}` is not an atom id", w[0])))?;
            let n = |i: usize| number(w[i]).map_err(|e| at(line, e));
            let sphere = by_id
                .get_mut(&id)
                .ok_or_else(|| at(line, format!("velocity of unknown atom id {id}")))?;
            sphere.velocity = Vec3::new(n(1)?, n(2)?, n(3)?);
            sphere.spin = Vec3::new(n(4)?, n(5)?, n(6)?);
        }
    }
    Ok(by_id.into_values().collect())
}
