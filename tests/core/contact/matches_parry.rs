//! Invariant: the contacts gbpm finds — each search structure's candidates through the
//! sphere-sphere narrow phase, plus the walls of the open box — are exactly the contacts of
//! parry3d (an independent collision library used as the oracle, testing all pairs): the same
//! set of touching pairs and sphere-wall contacts, with the same penetration depth
//! (gbpm `overlap` = parry `-dist`) and normal (gbpm's from j to i = parry's `normal2`, which
//! points from shape 2 towards shape 1; for a wall, the half-space's outward normal, parry's
//! `normal1` with the half-space as shape 1).
//!
//! Tolerance 1e-12 (absolute, m and unit vectors): both compute a difference of centres, a
//! square root and a quotient in f64 at millimetre scale, where the rounding error is ~1e-19 m;
//! 1e-12 leaves room for a different operation order but not for any real disagreement (an
//! overlap is ~1e-5 to 1e-3 m here).

use crate::common;

use common::rng;
use gbpm::contact::geometry::sphere_sphere;
use gbpm::neighbour::NAMES;
use gbpm::walls::{Shape, Wall, open_box};
use gbpm::{Real, Vec3};
use parry3d_f64::math::{Pose, Vector};
use parry3d_f64::query::contact;
use parry3d_f64::shape::{Ball, HalfSpace};
use rand::Rng;
use std::collections::BTreeMap;

const TOL: Real = 1e-12;

struct Config {
    positions: Vec<Vec3>,
    radii: Vec<Real>,
    width: Real,
}

/// `n` spheres of radius in [rmin, rmax] at random in the box of width `width` (height
/// `height`), centres up to half a radius beyond the walls so that wall contacts are deep.
fn config(seed: u64, n: usize, width: Real, height: Real, rmin: Real, rmax: Real) -> Config {
    let mut r = rng(seed);
    let radii: Vec<Real> = (0..n).map(|_| r.gen_range(rmin..=rmax)).collect();
    let positions = (0..n)
        .map(|_| {
            let m = 0.5 * rmin;
            Vec3::new(
                r.gen_range(-m..width + m),
                r.gen_range(-m..width + m),
                r.gen_range(-m..height),
            )
        })
        .collect();
    Config {
        positions,
        radii,
        width,
    }
}

fn pose(x: &Vec3) -> Pose {
    Pose::translation(x.x, x.y, x.z)
}

fn vector(v: Vector) -> Vec3 {
    Vec3::new(v.x, v.y, v.z)
}

/// (overlap, normal from j to i) of every touching pair, by parry over all pairs.
fn parry_pairs(c: &Config) -> BTreeMap<(u32, u32), (Real, Vec3)> {
    let mut out = BTreeMap::new();
    let n = c.positions.len();
    for i in 0..n {
        let (pi, bi) = (pose(&c.positions[i]), Ball::new(c.radii[i]));
        for j in i + 1..n {
            let bj = Ball::new(c.radii[j]);
            let k = contact(&pi, &bi, &pose(&c.positions[j]), &bj, 0.0).expect("ball-ball");
            if let Some(k) = k {
                out.insert((i as u32, j as u32), (-k.dist, vector(k.normal2)));
            }
        }
    }
    out
}

/// The same through a gbpm search structure and the narrow phase.
fn gbpm_pairs(c: &Config, search: &str) -> BTreeMap<(u32, u32), (Real, Vec3)> {
    let rmax = c.radii.iter().cloned().fold(0.0, Real::max);
    let mut s = gbpm::neighbour::by_name(search, 2.0 * rmax).unwrap();
    s.update(&c.positions);
    let mut cand = Vec::new();
    s.candidate_pairs(&c.positions, &mut cand);
    let mut out = BTreeMap::new();
    for (a, b) in cand {
        let (i, j) = (a.min(b) as usize, a.max(b) as usize);
        let g = sphere_sphere(&c.positions[i], c.radii[i], &c.positions[j], c.radii[j]);
        if let Some(g) = g {
            let old = out.insert((i as u32, j as u32), (g.overlap, g.normal));
            assert!(old.is_none(), "{search}: pair ({i}, {j}) twice");
        }
    }
    out
}

fn half_space(w: &Wall) -> (Pose, HalfSpace) {
    let Shape::AxisPlane { axis, position, .. } = w.shape else {
        panic!("the box's walls are axis-aligned planes");
    };
    let mut at = Vec3::zeros();
    at[axis] = position;
    let n = w.plane_normal().expect("a plane");
    // The solid wall fills the side opposite to the domain; its outward normal is the
    // domain's inward normal.
    (pose(&at), HalfSpace::new(Vector::new(n.x, n.y, n.z)))
}

fn assert_close(a: (Real, Vec3), b: (Real, Vec3), what: &str) {
    assert!(
        (a.0 - b.0).abs() <= TOL,
        "{what}: overlap {} vs {}",
        a.0,
        b.0
    );
    assert!(
        (a.1 - b.1).amax() <= TOL,
        "{what}: normal {:?} vs {:?}",
        a.1,
        b.1
    );
}

fn check(c: &Config, what: &str) {
    let oracle = parry_pairs(c);
    assert!(
        !oracle.is_empty(),
        "{what}: the configuration has no contact"
    );
    for name in NAMES {
        let found = gbpm_pairs(c, name);
        let keys: Vec<_> = found.keys().collect();
        let want: Vec<_> = oracle.keys().collect();
        assert_eq!(keys, want, "{name} on {what}: touching pairs differ");
        for (k, v) in &oracle {
            assert_close(found[k], *v, &format!("{name} on {what}, pair {k:?}"));
        }
    }
    let mut wall_contacts = 0;
    for w in open_box(c.width) {
        let (wp, hs) = half_space(&w);
        for (i, x) in c.positions.iter().enumerate() {
            let ball = Ball::new(c.radii[i]);
            let ours = w.at(0.0).shape.touch(x, c.radii[i]).map(|t| t.geometry);
            // The half-space goes first: parry 0.31.1's (support map, half-space) order passes
            // the relative pose to its kernel without inverting it (wrong contacts away from
            // the origin), while the (half-space, support map) order is right. Its `normal1`
            // is then the wall's normal, pointing from the wall (j) to the sphere (i).
            let theirs = contact(&wp, &hs, &pose(x), &ball, 0.0).expect("half-space-ball");
            match (ours, theirs) {
                (None, None) => {}
                (Some(g), Some(k)) => {
                    wall_contacts += 1;
                    assert_close(
                        (g.overlap, g.normal),
                        (-k.dist, vector(k.normal1)),
                        &format!("{what}, particle {i}, {} wall", w.describe()),
                    );
                }
                (a, b) => panic!("{what}, particle {i}, wall {w:?}: gbpm {a:?}, parry {b:?}"),
            }
        }
    }
    assert!(wall_contacts > 0, "{what}: no wall contact tested");
}

#[test]
fn dilute_monodisperse_contacts_match_parry() {
    for seed in 0..3 {
        check(&config(seed, 400, 0.03, 0.03, 1e-3, 1e-3), "dilute");
    }
}

#[test]
fn dense_polydisperse_contacts_match_parry() {
    for seed in 10..13 {
        check(&config(seed, 700, 0.012, 0.012, 0.5e-3, 1e-3), "dense");
    }
}

#[test]
fn very_polydisperse_contacts_match_parry() {
    check(
        &config(20, 600, 0.015, 0.01, 0.1e-3, 1.2e-3),
        "very polydisperse",
    );
}
