//! A case's materials and the values of each pair of them, resolved from the case file: the
//! contact law of every pair (a [`LawTable`]), and what the decks write for each code.

use crate::contact::model::{NormalKind, TangentialKind, Values};
use crate::contact::{ContactLaw, LawTable};
use crate::{Real, scenario};

/// One material.
#[derive(Debug, Clone, PartialEq)]
pub struct Material {
    /// Its name in the case file.
    pub name: String,
    /// kg/m^3.
    pub density: Real,
    /// Pa (Hertz; NaN for Hooke).
    pub youngs_modulus: Real,
    /// 1 (Hertz; NaN for Hooke).
    pub poisson_ratio: Real,
}

/// The values of one pair of materials.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairValues {
    /// Coulomb friction coefficient.
    pub friction: Real,
    /// Restitution (Hertz; NaN for Hooke).
    pub restitution: Real,
    /// N/m (Hooke; NaN for Hertz).
    pub kn: Real,
    /// N/m (Hooke).
    pub kt: Real,
    /// N s/m (Hooke).
    pub gamma_n: Real,
    /// N s/m (Hooke; 0 unless given).
    pub gamma_t: Real,
}

/// The contact model of a case: the normal model and its switches, the materials, and the
/// values of every pair.
#[derive(Debug, Clone, PartialEq)]
pub struct Materials {
    /// The normal sub-model.
    pub normal: NormalKind,
    /// The tangential sub-model.
    pub tangential: TangentialKind,
    /// LIGGGHTS `limitForce`.
    pub limit_force: bool,
    /// LIGGGHTS `tangential_damping`.
    pub tangential_damping: bool,
    /// LIGGGHTS's lever arms and spring frame (the default), or LAMMPS's.
    pub conventions: crate::contact::Conventions,
    /// The materials, in index order (the case file's, sorted by name).
    pub list: Vec<Material>,
    /// Row-major `list.len()` squared, symmetric.
    pub pairs: Vec<PairValues>,
    /// Row-major like `pairs`: true where two bodies of these materials can touch (two
    /// spheres, or a sphere and a wall); the other pairs' values are placeholders.
    pub meets: Vec<bool>,
}

impl Materials {
    /// One material `name` with the sand fill's scenario law (SPEC section 4).
    pub fn from_scenario(c: &scenario::ContactSpec, density: Real) -> Self {
        let hertz = c.model == NormalKind::Hertz;
        let nan_unless = |yes: bool, v: Real| if yes { v } else { Real::NAN };
        Materials {
            normal: c.model,
            tangential: TangentialKind::History,
            limit_force: c.limit_force,
            tangential_damping: c.tangential_damping,
            conventions: crate::contact::Conventions::Liggghts,
            list: vec![Material {
                name: "grain".into(),
                density,
                youngs_modulus: nan_unless(hertz, c.youngs_modulus),
                poisson_ratio: nan_unless(hertz, c.poisson_ratio),
            }],
            pairs: vec![PairValues {
                friction: c.friction,
                restitution: nan_unless(hertz, c.restitution),
                kn: nan_unless(!hertz, c.kn),
                kt: nan_unless(!hertz, c.kt),
                gamma_n: nan_unless(!hertz, c.gamma_n),
                gamma_t: if hertz { Real::NAN } else { c.gamma_t },
            }],
            meets: vec![true],
        }
    }

    /// Number of materials.
    pub fn len(&self) -> usize {
        self.list.len()
    }

    /// True when there is none.
    pub fn is_empty(&self) -> bool {
        self.list.is_empty()
    }

    /// True when bodies of materials `a` and `b` can touch in this case.
    pub fn meets(&self, a: usize, b: usize) -> bool {
        self.meets[a * self.len() + b]
    }

    /// The values of the pair (a, b).
    pub fn pair(&self, a: usize, b: usize) -> &PairValues {
        &self.pairs[a * self.len() + b]
    }

    /// The law between materials `a` and `b`: the normal sub-model's constants from the
    /// case's values ([`crate::contact::model::Normal::from_values`]).
    pub fn law(&self, a: usize, b: usize) -> ContactLaw {
        ContactLaw {
            normal: self.normal.from_values(self, a, b),
            friction: self.pair(a, b).friction,
            limit_force: self.limit_force,
            tangential_damping: self.tangential_damping,
            conventions: self.conventions,
        }
    }

    /// The law of every pair.
    pub fn table(&self) -> LawTable {
        LawTable::new(self.len(), |a, b| self.law(a, b))
    }

    /// The contact time of a pair of materials `a`, `b` meeting with effective mass `m_eff`,
    /// effective radius `r_eff` at speed `v`, s
    /// ([`crate::contact::model::Normal::contact_time`]).
    pub fn contact_time(&self, a: usize, b: usize, m_eff: Real, r_eff: Real, v: Real) -> Real {
        self.law(a, b).normal.contact_time(m_eff, r_eff, v)
    }
}

impl Material {
    /// The case-file value `name` (`[materials.NAME]` key); NaN for one it has none of.
    pub fn value(&self, name: &str) -> Real {
        match name {
            "density" => self.density,
            "youngs_modulus" => self.youngs_modulus,
            "poisson_ratio" => self.poisson_ratio,
            _ => Real::NAN,
        }
    }
}

impl PairValues {
    /// The case-file value `name` (`[[pair]]` key); NaN for one it has none of.
    pub fn value(&self, name: &str) -> Real {
        match name {
            "friction" => self.friction,
            "restitution" => self.restitution,
            "kn" => self.kn,
            "kt" => self.kt,
            "gamma_n" => self.gamma_n,
            "gamma_t" => self.gamma_t,
            _ => Real::NAN,
        }
    }
}

/// The values the sub-models read, by their case-file names.
impl Values for Materials {
    fn material(&self, m: usize, name: &str) -> Real {
        self.list[m].value(name)
    }

    fn pair(&self, a: usize, b: usize, name: &str) -> Real {
        self.pair(a, b).value(name)
    }
}
