//! The contact law for a batch of pair contacts at once, so that the compiler evaluates it in
//! the machine's vector lanes.
//!
//! The inputs are gathered into one array per component and every lane runs the scalar law's
//! own code (`ContactLaw::respond_sticking`, then `ContactLaw::respond_sliding`), with
//! the slide decision, the one branch of [`ContactLaw::respond`], taken as a select: every
//! lane performs the scalar operations in the scalar order, and IEEE arithmetic gives the
//! same bits in a vector lane. The lanes are eight doubles wide on a CPU with AVX-512, four
//! with AVX2, two elsewhere ([`crate::vector`]). The Coulomb cap stays in the lanes' loop: running it
//! apart for the lanes near it cost more than it saved (docs/kernels.md).

use super::geometry::overlapping;
use super::law::{ContactLaw, Conventions, Motion};
use super::model::{Normal, NormalVisitor};
use super::table::LawTable;
use crate::domain::Periodic;
use crate::particles::Particles;
use crate::vector::Width;
use crate::{Real, Vec3};

/// Contacts a batch holds: several vectors' worth, few enough that a batch stays in L1.
pub const BATCH: usize = 64;

type Column = [Real; BATCH];

/// One vector per lane, as three columns.
#[derive(Clone, Copy)]
struct Columns3([Column; 3]);

impl Columns3 {
    const ZERO: Self = Columns3([[0.0; BATCH]; 3]);

    #[inline(always)]
    fn get(&self, lane: usize) -> Vec3 {
        Vec3::new(self.0[0][lane], self.0[1][lane], self.0[2][lane])
    }

    #[inline(always)]
    fn set(&mut self, lane: usize, v: &Vec3) {
        self.0[0][lane] = v.x;
        self.0[1][lane] = v.y;
        self.0[2][lane] = v.z;
    }
}

/// Up to [`BATCH`] pair contacts (i, j): their inputs, then their responses. Lanes past
/// `len` hold stale values; they are computed and never read.
pub struct PairBatch {
    /// Separations are gathered as their nearest image along these axes.
    periodic: Periodic,
    len: usize,
    delta: Columns3,
    radius_i: Column,
    radius_j: Column,
    mass_i: Column,
    mass_j: Column,
    velocity: Columns3,
    omega_i: Columns3,
    omega_j: Columns3,
    shear: Columns3,
    next_shear: Columns3,
    force: Columns3,
    torque_i: Columns3,
    torque_j: Columns3,
}

impl Default for PairBatch {
    fn default() -> Self {
        PairBatch {
            periodic: Periodic::NONE,
            len: 0,
            delta: Columns3::ZERO,
            radius_i: [0.0; BATCH],
            radius_j: [0.0; BATCH],
            mass_i: [0.0; BATCH],
            mass_j: [0.0; BATCH],
            velocity: Columns3::ZERO,
            omega_i: Columns3::ZERO,
            omega_j: Columns3::ZERO,
            shear: Columns3::ZERO,
            next_shear: Columns3::ZERO,
            force: Columns3::ZERO,
            torque_i: Columns3::ZERO,
            torque_j: Columns3::ZERO,
        }
    }
}

impl PairBatch {
    /// An empty batch that gathers separations to their nearest image along the axes of
    /// `periodic`.
    pub fn in_box(periodic: Periodic) -> Self {
        PairBatch {
            periodic,
            ..Self::default()
        }
    }

    /// x_i - x_j, to its nearest image in a periodic box.
    #[inline(always)]
    fn separation(&self, p: &Particles, i: usize, j: usize) -> Vec3 {
        let d = p.position[i] - p.position[j];
        if self.periodic.any() {
            self.periodic.image(d)
        } else {
            d
        }
    }

    /// Reads the contacts `keys` (at most [`BATCH`]) and their springs `shear`; the masses only
    /// for a law that reads them.
    pub fn gather(&mut self, law: &ContactLaw, p: &Particles, keys: &[(u32, u32)], shear: &[Vec3]) {
        let masses = law.uses_effective_properties();
        debug_assert!(keys.len() <= BATCH && shear.len() == keys.len());
        self.len = keys.len();
        for (l, (&(i, j), s)) in keys.iter().zip(shear).enumerate() {
            let (i, j) = (i as usize, j as usize);
            self.delta.set(l, &self.separation(p, i, j));
            self.radius_i[l] = p.radius[i];
            self.radius_j[l] = p.radius[j];
            if masses {
                self.mass_i[l] = p.mass[i];
                self.mass_j[l] = p.mass[j];
            }
            self.velocity.set(l, &(p.velocity[i] - p.velocity[j]));
            self.omega_i.set(l, &p.omega[i]);
            self.omega_j.set(l, &p.omega[j]);
            self.shear.set(l, s);
        }
    }

    /// Evaluates every contact of the batch; [`Self::accumulate`] and
    /// [`Self::accumulate_on_j`] add the responses into the particles.
    pub fn respond(&mut self, law: &ContactLaw, dt: Real, shear_update: bool) {
        self.respond_at(crate::vector::width(), law, dt, shear_update);
    }

    /// [`Self::respond`] in the lanes of `width`, which the CPU must have.
    fn respond_at(&mut self, width: Width, law: &ContactLaw, dt: Real, shear_update: bool) {
        assert!(
            crate::vector::has(width),
            "{width:?} lanes on a CPU without them"
        );
        match width {
            // SAFETY: the CPU has the width's instructions, asserted just above.
            #[cfg(target_arch = "x86_64")]
            Width::Avx512 => unsafe { self.respond_avx512(law, dt, shear_update) },
            #[cfg(target_arch = "x86_64")]
            Width::Avx2 => unsafe { self.respond_avx2(law, dt, shear_update) },
            _ => self.respond_lanes(law, dt, shear_update),
        }
    }

    /// [`Self::respond_lanes`] compiled for AVX-512 (see [`crate::vector`]).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f")]
    fn respond_avx512(&mut self, law: &ContactLaw, dt: Real, shear_update: bool) {
        self.respond_lanes(law, dt, shear_update);
    }

    /// [`Self::respond_lanes`] compiled for AVX2 (see [`crate::vector`]).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn respond_avx2(&mut self, law: &ContactLaw, dt: Real, shear_update: bool) {
        self.respond_lanes(law, dt, shear_update);
    }

    /// Every branch taken once for the whole batch, so that the lane loops have none.
    #[inline(always)]
    fn respond_lanes(&mut self, law: &ContactLaw, dt: Real, shear_update: bool) {
        match law.conventions {
            Conventions::Liggghts => self.respond_lanes_as::<false>(law, dt, shear_update),
            Conventions::Lammps => self.respond_lanes_as::<true>(law, dt, shear_update),
        }
    }

    /// [`Self::respond_lanes`] under LIGGGHTS's conventions or (`LAMMPS`) LAMMPS's.
    #[inline(always)]
    fn respond_lanes_as<const LAMMPS: bool>(
        &mut self,
        law: &ContactLaw,
        dt: Real,
        shear_update: bool,
    ) {
        /// The batch's loop for the pair's sub-model, chosen once per batch.
        struct Lanes<'a, const LAMMPS: bool> {
            batch: &'a mut PairBatch,
            law: &'a ContactLaw,
            dt: Real,
            shear_update: bool,
        }
        impl<const LAMMPS: bool> NormalVisitor for Lanes<'_, LAMMPS> {
            type Output = ();
            #[inline(always)]
            fn visit<N: Normal>(self, n: &N) {
                match self.shear_update {
                    true => self
                        .batch
                        .respond_model::<N, true, LAMMPS>(self.law, n, self.dt),
                    false => self
                        .batch
                        .respond_model::<N, false, LAMMPS>(self.law, n, self.dt),
                }
            }
        }
        law.normal.visit(Lanes::<LAMMPS> {
            batch: self,
            law,
            dt,
            shear_update,
        });
    }

    /// [`Self::respond_with`] with the coefficients of the sub-model `n`: computed once for
    /// the batch when they do not depend on the contact, per lane from the effective mass and
    /// radius (computed as the scalar callers of [`ContactLaw::respond`] do) otherwise.
    #[inline(always)]
    fn respond_model<N: Normal, const SHEAR_UPDATE: bool, const LAMMPS: bool>(
        &mut self,
        law: &ContactLaw,
        n: &N,
        dt: Real,
    ) {
        if N::EFFECTIVE_PROPERTIES {
            self.respond_with::<SHEAR_UPDATE, LAMMPS>(law, dt, |b, l, overlap| {
                let (mi, mj) = (b.mass_i[l], b.mass_j[l]);
                let (ri, rj) = (b.radius_i[l], b.radius_j[l]);
                law.coefficients_of(n, overlap, mi * mj / (mi + mj), ri * rj / (ri + rj))
            });
        } else {
            let c = law.coefficients_of(n, 0.0, Real::NAN, Real::NAN);
            self.respond_with::<SHEAR_UPDATE, LAMMPS>(law, dt, |_, _, _| c);
        }
    }

    /// Every lane through the scalar law's operations, in its order: the sticking response,
    /// then the slide test and cap of [`ContactLaw::respond`], computed for every lane and
    /// selected (the unit test below holds the two to the same bits).
    #[inline(always)]
    fn respond_with<const SHEAR_UPDATE: bool, const LAMMPS: bool>(
        &mut self,
        law: &ContactLaw,
        dt: Real,
        coefficients: impl Fn(&Self, usize, Real) -> (Real, Real, Real, Real),
    ) {
        for l in 0..BATCH {
            let delta = self.delta.get(l);
            let g = overlapping(
                &delta,
                delta.norm_squared(),
                self.radius_i[l],
                self.radius_j[l],
            );
            let motion = Motion {
                relative_velocity: self.velocity.get(l),
                omega_i: self.omega_i.get(l),
                omega_j: self.omega_j.get(l),
                mass_eff: Real::NAN,
                radius_eff: Real::NAN,
            };
            let mut shear = self.shear.get(l);
            let c = coefficients(self, l, g.overlap);
            let kt = c.2;
            let sticking =
                law.respond_sticking::<LAMMPS>(&g, &motion, c, &mut shear, dt, SHEAR_UPDATE);
            let ft_shear = ContactLaw::tangential_load::<LAMMPS>(&sticking, kt, &shear);
            let mut capped = shear;
            let sliding =
                ContactLaw::respond_sliding::<LAMMPS>(&g, &sticking, kt, &mut capped, ft_shear);
            let (r, spring) = if !sticking.surely && ft_shear > sticking.ft_friction {
                (sliding, capped)
            } else {
                (sticking.response, shear)
            };
            self.next_shear.set(l, &spring);
            self.force.set(l, &r.force_i);
            self.torque_i.set(l, &r.torque_i);
            self.torque_j.set(l, &r.torque_j);
        }
    }

    /// Evaluates the contacts `keys` with their springs `shear`, each through the law of its
    /// pair's materials, with the scalar [`ContactLaw::respond`]: for a table of several laws,
    /// where lanes of one law do not apply.
    pub fn respond_each(
        &mut self,
        laws: &LawTable,
        p: &Particles,
        keys: &[(u32, u32)],
        shear: &[Vec3],
        dt: Real,
        shear_update: bool,
    ) {
        debug_assert!(keys.len() <= BATCH && shear.len() == keys.len());
        self.len = keys.len();
        for (l, (&(i, j), s)) in keys.iter().zip(shear).enumerate() {
            let (i, j) = (i as usize, j as usize);
            let delta = self.separation(p, i, j);
            let g = overlapping(&delta, delta.norm_squared(), p.radius[i], p.radius[j]);
            let motion = Motion::of_pair(p, i, j);
            let mut spring = *s;
            let law = laws.get(p.material[i], p.material[j]);
            let r = law.respond(&g, &motion, &mut spring, dt, shear_update);
            self.next_shear.set(l, &spring);
            self.force.set(l, &r.force_i);
            self.torque_i.set(l, &r.torque_i);
            self.torque_j.set(l, &r.torque_j);
        }
    }

    /// Writes the batch's springs and responses, lane by lane: the unit test's view of a batch.
    #[cfg(test)]
    fn scatter(
        &self,
        shear: &mut [Vec3],
        force: &mut [Vec3],
        torque_i: &mut [Vec3],
        torque_j: &mut [Vec3],
    ) {
        for l in 0..self.len {
            shear[l] = self.next_shear.get(l);
            force[l] = self.force.get(l);
            torque_i[l] = self.torque_i.get(l);
            torque_j[l] = self.torque_j.get(l);
        }
    }

    /// Writes the batch's springs, and adds its responses into `sums`, in the batch's order:
    /// the force to `i`, its negative to `j` when `j` is among the sums' particles (when not,
    /// the part that holds `j` adds it: see [`crate::forces`]).
    pub fn accumulate(&self, keys: &[(u32, u32)], shear: &mut [Vec3], sums: &mut PairSums) {
        for (l, &(i, j)) in keys.iter().enumerate().take(self.len) {
            shear[l] = self.next_shear.get(l);
            let (i, j) = (i as usize - sums.first, j as usize - sums.first);
            let f = self.force.get(l);
            sums.force[i] += f;
            sums.torque[i] += self.torque_i.get(l);
            if j < sums.force.len() {
                sums.force[j] -= f;
                sums.torque[j] += self.torque_j.get(l);
            }
        }
    }

    /// Adds the batch's responses on `j` into `sums`, in the batch's order: pairs whose `j`
    /// only is among the sums' particles.
    pub fn accumulate_on_j(&self, keys: &[(u32, u32)], sums: &mut PairSums) {
        for (l, &(_, j)) in keys.iter().enumerate().take(self.len) {
            let j = j as usize - sums.first;
            sums.force[j] -= self.force.get(l);
            sums.torque[j] += self.torque_j.get(l);
        }
    }
}

/// The pair sums of force and torque of the particles `first..first + force.len()`.
pub struct PairSums<'a> {
    /// The first particle's id.
    pub first: usize,
    /// Force of each particle, N.
    pub force: &'a mut [Vec3],
    /// Torque of each particle, N m.
    pub torque: &'a mut [Vec3],
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::NormalModel;
    use crate::contact::model::hooke::Hooke;
    use rand::{Rng, SeedableRng};

    fn laws() -> Vec<ContactLaw> {
        let hooke = NormalModel::from(Hooke {
            kn: 2.0e3,
            kt: 600.0,
            gamma_n: 0.02,
            gamma_t: 0.01,
        });
        let hertz = NormalModel::from(crate::contact::model::Hertz::new(5.0e6, 0.45, 0.3));
        let mut out = Vec::new();
        for normal in [hooke, hertz] {
            for (limit_force, tangential_damping) in [(true, true), (false, false)] {
                for conventions in [Conventions::Liggghts, Conventions::Lammps] {
                    out.push(ContactLaw {
                        normal,
                        friction: 0.5,
                        limit_force,
                        tangential_damping,
                        conventions,
                    });
                }
            }
        }
        out
    }

    /// Bitwise the scalar law, lane by lane, for sticking, sliding and separating contacts,
    /// Hooke and Hertz, with and without the shear update, in full and partial batches.
    #[test]
    fn every_lane_gives_the_scalar_laws_bits() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        let mut p = Particles::new();
        let unit = |rng: &mut rand_chacha::ChaCha8Rng| {
            Vec3::new(
                rng.gen_range(-1.0..1.0),
                rng.gen_range(-1.0..1.0),
                rng.gen_range(-1.0..1.0),
            )
        };
        for _ in 0..400 {
            let r = rng.gen_range(1.0e-3..2.0e-3);
            let x = unit(&mut rng) * 0.01;
            p.push(r, 2500.0, x, unit(&mut rng) * 0.5, unit(&mut rng) * 50.0);
        }
        let mut keys = Vec::new();
        for i in 0..p.len() {
            for j in i + 1..p.len() {
                let r = p.radius[i] + p.radius[j];
                if (p.position[i] - p.position[j]).norm_squared() < r * r {
                    keys.push((i as u32, j as u32));
                }
            }
        }
        assert!(keys.len() > 2 * BATCH, "{} contacts", keys.len());
        // Springs from zero to far past the cap (kt |s| against mu Fn of about 1e-3 N).
        let springs: Vec<Vec3> = keys
            .iter()
            .map(|_| unit(&mut rng) * 10f64.powf(rng.gen_range(-9.0..-4.0)))
            .collect();
        let dt = 1.0e-5;
        let (mut slid, mut stuck) = (0, 0);
        // Full batches and partial ones, through one batch (stale lanes from the last), at
        // every width the CPU has in turn.
        let widths = crate::vector::available();
        let mut cuts = Vec::new();
        let mut start = 0;
        for size in [BATCH, 37, BATCH, 1, BATCH].iter().cycle() {
            let end = (start + size).min(keys.len());
            cuts.push(start..end);
            start = end;
            if start == keys.len() {
                break;
            }
        }
        let mut batch = PairBatch::default();
        for law in laws() {
            for shear_update in [true, false] {
                for (k, cut) in cuts.iter().enumerate() {
                    let (keys, springs) = (&keys[cut.clone()], &springs[cut.clone()]);
                    batch.gather(&law, &p, keys, springs);
                    batch.respond_at(widths[k % widths.len()], &law, dt, shear_update);
                    let n = keys.len();
                    let (mut s, mut f) = (vec![Vec3::zeros(); n], vec![Vec3::zeros(); n]);
                    let (mut ti, mut tj) = (vec![Vec3::zeros(); n], vec![Vec3::zeros(); n]);
                    batch.scatter(&mut s, &mut f, &mut ti, &mut tj);
                    for (c, &(i, j)) in keys.iter().enumerate() {
                        let (i, j) = (i as usize, j as usize);
                        let delta = p.position[i] - p.position[j];
                        let (ri, rj) = (p.radius[i], p.radius[j]);
                        let g = overlapping(&delta, delta.norm_squared(), ri, rj);
                        let (mi, mj) = (p.mass[i], p.mass[j]);
                        let motion = Motion {
                            relative_velocity: p.velocity[i] - p.velocity[j],
                            omega_i: p.omega[i],
                            omega_j: p.omega[j],
                            mass_eff: mi * mj / (mi + mj),
                            radius_eff: ri * rj / (ri + rj),
                        };
                        let mut spring = springs[c];
                        let r = law.respond(&g, &motion, &mut spring, dt, shear_update);
                        let bits = |v: &Vec3| v.map(f64::to_bits);
                        assert_eq!(bits(&s[c]), bits(&spring), "spring, contact {c}");
                        assert_eq!(bits(&f[c]), bits(&r.force_i), "force, contact {c}");
                        assert_eq!(bits(&ti[c]), bits(&r.torque_i), "torque i, contact {c}");
                        assert_eq!(bits(&tj[c]), bits(&r.torque_j), "torque j, contact {c}");
                        let ft_friction = law.friction * r.normal_force.abs();
                        if (r.force_i - r.normal_force * g.normal).norm() >= ft_friction * 0.999 {
                            slid += 1;
                        } else {
                            stuck += 1;
                        }
                    }
                }
            }
        }
        assert!(slid > 100 && stuck > 100, "slid {slid}, stuck {stuck}");
    }

    /// A spring just below the Coulomb cap, within the round-off band where the law does not
    /// take it as surely sticking: the lanes decide as the scalar law does (it sticks, its
    /// force is -kt s to the bit), not by the band alone. Still spheres, so the spring is not
    /// advanced and the normal force is kn delta.
    #[test]
    fn a_spring_at_the_edge_of_the_cap_sticks_as_in_the_scalar_law() {
        let law = laws()[0];
        let NormalModel::Hooke(Hooke { kn, kt, .. }) = law.normal else {
            unreachable!()
        };
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let (mut p, mut keys, mut springs) = (Particles::new(), Vec::new(), Vec::new());
        for k in 0..5 {
            let n = Vec3::new(rng.gen_range(-1.0..1.0), rng.gen_range(-1.0..1.0), 1.0).normalize();
            let x = Vec3::new(0.01 * k as Real, 0.0, 0.0);
            p.push(1e-3, 2500.0, x + 0.95e-3 * n, Vec3::zeros(), Vec3::zeros());
            p.push(1e-3, 2500.0, x - 0.95e-3 * n, Vec3::zeros(), Vec3::zeros());
            keys.push((2 * k, 2 * k + 1));
            let delta = p.position[2 * k as usize] - p.position[2 * k as usize + 1];
            let g = overlapping(&delta, delta.norm_squared(), 1e-3, 1e-3);
            let tangent = Vec3::x() - Vec3::x().dot(&g.normal) * g.normal;
            let cap = law.friction * kn * g.overlap;
            springs.push(tangent.normalize() * (cap / kt) * (1.0 - 1e-10));
        }
        let mut batch = PairBatch::default();
        batch.gather(&law, &p, &keys, &springs);
        batch.respond_lanes(&law, 1e-5, false);
        let n = keys.len();
        let (mut s, mut f) = (vec![Vec3::zeros(); n], vec![Vec3::zeros(); n]);
        let (mut ti, mut tj) = (vec![Vec3::zeros(); n], vec![Vec3::zeros(); n]);
        batch.scatter(&mut s, &mut f, &mut ti, &mut tj);
        let bits = |v: &Vec3| v.map(f64::to_bits);
        for (c, &(i, j)) in keys.iter().enumerate() {
            let (i, j) = (i as usize, j as usize);
            let delta = p.position[i] - p.position[j];
            let g = overlapping(&delta, delta.norm_squared(), 1e-3, 1e-3);
            let motion = Motion {
                relative_velocity: Vec3::zeros(),
                omega_i: Vec3::zeros(),
                omega_j: Vec3::zeros(),
                mass_eff: p.mass[i] / 2.0,
                radius_eff: 0.5e-3,
            };
            let mut spring = springs[c];
            let r = law.respond(&g, &motion, &mut spring, 1e-5, false);
            let tangential = r.force_i - r.normal_force * g.normal;
            assert!(
                tangential.norm() < law.friction * r.normal_force.abs(),
                "contact {c} slid"
            );
            assert_eq!(
                bits(&spring),
                bits(&springs[c]),
                "contact {c}: spring changed"
            );
            assert_eq!(bits(&s[c]), bits(&spring), "spring, contact {c}");
            assert_eq!(bits(&f[c]), bits(&r.force_i), "force, contact {c}");
        }
    }
}
