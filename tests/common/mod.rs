//! Helpers shared by the integration tests: small systems driven through gbpm's public API.
#![allow(dead_code, unused_imports)]

mod search;
pub use search::*;

use gbpm::contact::{ContactLaw, NormalModel};
use gbpm::forces::ForceField;
use gbpm::integrate::{self, CorrectorSet, Integrator};
use gbpm::neighbour::BruteForce;
use gbpm::particles::Particles;
use gbpm::simulation::{Domain, Simulation};
use gbpm::walls::Wall;
use gbpm::{Real, Vec3};

/// Every integrator variant: (name, corrector set).
pub const VARIANTS: [(&str, CorrectorSet); 6] = [
    ("gear4", CorrectorSet::VelocityDependent),
    ("gear5", CorrectorSet::VelocityDependent),
    ("gear5", CorrectorSet::PositionOnly),
    ("gear6", CorrectorSet::VelocityDependent),
    ("gear6", CorrectorSet::PositionOnly),
    ("verlet", CorrectorSet::VelocityDependent),
];

pub fn integrator(name: &str, set: CorrectorSet) -> Box<dyn Integrator> {
    integrate::by_name(name, set).unwrap()
}

/// A unit-mass particle on the spring x'' = -omega^2 x, started at x = 1, v = 0; returns the
/// state (x, v) at `t_end` with `steps` steps of the integrator.
pub fn oscillator(
    integ: &mut dyn Integrator,
    omega: Real,
    t_end: Real,
    steps: u64,
) -> (Real, Real) {
    oscillator_with(integ, omega, t_end, steps, |_| {})
}

/// As [`oscillator`], with `init` called after the integrator's start (to set carried
/// derivatives, for instance).
pub fn oscillator_with<I: Integrator + ?Sized>(
    integ: &mut I,
    omega: Real,
    t_end: Real,
    steps: u64,
    init: impl FnOnce(&mut I),
) -> (Real, Real) {
    let dt = t_end / steps as Real;
    let mut p = Particles::new();
    p.push(
        1.0,
        1.0,
        Vec3::new(1.0, 0.0, 0.0),
        Vec3::zeros(),
        Vec3::zeros(),
    );
    p.mass[0] = 1.0;
    p.inertia[0] = 1.0;
    let force = |p: &mut Particles| {
        p.force[0] = -omega * omega * p.mass[0] * p.position[0];
        p.torque[0] = Vec3::zeros();
    };
    force(&mut p);
    integ.start(&p, dt);
    init(integ);
    for _ in 0..steps {
        integ.predict(&mut p);
        force(&mut p);
        integ.correct(&mut p);
    }
    (p.position[0].x, p.velocity[0].x)
}

/// The sand-fill contact law (SPEC section 4): hooke/stiffness, kn 2000, kt 500, gamma_n 0.044.
pub fn hooke_law(friction: Real) -> ContactLaw {
    ContactLaw {
        normal: NormalModel::Hooke(gbpm::contact::model::Hooke {
            kn: 2000.0,
            kt: 500.0,
            gamma_n: 0.044,
            gamma_t: 0.0,
        }),
        friction,
        limit_force: true,
        tangential_damping: false,
        conventions: gbpm::contact::Conventions::Liggghts,
    }
}

/// A simulation of the given spheres (radius 1 mm, density 2500) without gravity unless given.
pub fn simulation(
    p: Particles,
    law: ContactLaw,
    walls: Vec<Wall>,
    gravity: Vec3,
    integ: Box<dyn Integrator>,
    dt: Real,
) -> Simulation {
    let forces = ForceField {
        laws: law.into(),
        walls,
        gravity,
    };
    let domain = Domain::new(Vec3::repeat(-1.0), Vec3::repeat(1.0));
    let search = Box::new(BruteForce::new(2.0 * p.max_radius()));
    Simulation::new(p, forces, integ, search, domain, dt).unwrap()
}

/// Least-squares slope of log(err) against log(dt).
pub fn log_slope(dts: &[Real], errs: &[Real]) -> Real {
    let xs: Vec<Real> = dts.iter().map(|d| d.ln()).collect();
    let ys: Vec<Real> = errs.iter().map(|e| e.ln()).collect();
    let n = xs.len() as Real;
    let (mx, my) = (xs.iter().sum::<Real>() / n, ys.iter().sum::<Real>() / n);
    let sxy: Real = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: Real = xs.iter().map(|x| (x - mx) * (x - mx)).sum();
    sxy / sxx
}

/// A CSV file as its header and its rows, each row a map from column to text.
pub fn read_csv(
    path: &std::path::Path,
) -> (Vec<String>, Vec<std::collections::BTreeMap<String, String>>) {
    let mut r = csv::Reader::from_path(path).unwrap();
    let header: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
    let rows = r
        .records()
        .map(|rec| {
            header
                .iter()
                .cloned()
                .zip(rec.unwrap().iter().map(String::from))
                .collect()
        })
        .collect();
    (header, rows)
}

/// The case-file error of loading `text` as if it were the file `path` (its data files found
/// beside it): (line, field, reason). Panics when it loads, or fails otherwise.
pub fn case_file_error(text: &str, path: &str) -> (Option<usize>, String, String) {
    match gbpm::case::load_str(text, std::path::Path::new(path), &[]) {
        Err(gbpm::Error::CaseFile {
            line,
            field,
            reason,
            ..
        }) => (line, field, reason),
        Err(e) => panic!("not a case-file error: {e}"),
        Ok(_) => panic!("accepted:\n{text}"),
    }
}

/// The shipped fill's case file (`cases/sandfill-4060.toml`) with `edits` applied, for `gbpm
/// sandfill --config`: each a dotted field (`time.dt`, `lattice.0.radius`) and the TOML value
/// it is set to, or `None` to remove it.
pub fn sandfill_case(edits: &[(&str, Option<&str>)]) -> String {
    let mut doc: toml_edit::DocumentMut = gbpm::case::SANDFILL.parse().unwrap();
    for (field, value) in edits {
        let keys: Vec<&str> = field.split('.').collect();
        let (last, tables) = keys.split_last().unwrap();
        let mut item = doc.as_item_mut();
        for k in tables {
            item = match k.parse::<usize>() {
                Ok(i) => &mut item[i],
                Err(_) => &mut item[*k],
            };
        }
        let table = item.as_table_like_mut().expect(field);
        match value {
            Some(v) => {
                let parsed: toml_edit::DocumentMut = format!("x = {v}").parse().unwrap();
                assert!(table.contains_key(last), "the file has no {field}");
                table.insert(last, parsed["x"].clone());
            }
            None => {
                table.remove(last).expect(field);
            }
        }
    }
    doc.to_string()
}
