//! A case's materials and the values of each pair of them, resolved from the case file: the
//! contact law of every pair (a [`LawTable`]), and what the decks write for each code.

use super::file::NormalKind;
use crate::contact::{ContactLaw, LawTable, NormalModel};
use crate::{Real, scenario};
use std::f64::consts::PI;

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
    /// Hooke or Hertz.
    pub normal: NormalKind,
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
        let hertz = c.model == scenario::ModelKind::Hertz;
        let nan_unless = |yes: bool, v: Real| if yes { v } else { Real::NAN };
        Materials {
            normal: if hertz {
                NormalKind::Hertz
            } else {
                NormalKind::Hooke
            },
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

    /// The law between materials `a` and `b`. Hertz combines the two materials' moduli as
    /// LIGGGHTS does (`global_properties.cpp`): Y* = 1 / sum (1 - nu^2) / E,
    /// G* = 1 / sum 2 (2 - nu)(1 + nu) / E.
    pub fn law(&self, a: usize, b: usize) -> ContactLaw {
        let v = self.pair(a, b);
        let normal = match self.normal {
            NormalKind::Hooke => NormalModel::HookeStiffness {
                kn: v.kn,
                kt: v.kt,
                gamma_n: v.gamma_n,
                gamma_t: v.gamma_t,
            },
            NormalKind::Hertz => {
                let (ma, mb) = (&self.list[a], &self.list[b]);
                NormalModel::hertz_pair(
                    (ma.youngs_modulus, ma.poisson_ratio),
                    (mb.youngs_modulus, mb.poisson_ratio),
                    v.restitution,
                )
            }
        };
        ContactLaw {
            normal,
            friction: v.friction,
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
    /// effective radius `r_eff` at speed `v`, s: Hooke's undamped half period
    /// pi sqrt(m_eff / kn) (damping lengthens the contact but does not relax the stability
    /// limit, set by the spring's frequency); Hertz's elastic contact time
    /// 2.87 (m_eff^2 / (R_eff Y*^2 v))^(1/5).
    pub fn contact_time(&self, a: usize, b: usize, m_eff: Real, r_eff: Real, v: Real) -> Real {
        match self.law(a, b).normal {
            NormalModel::HookeStiffness { kn, .. } => PI * (m_eff / kn).sqrt(),
            NormalModel::Hertz { y_eff, .. } => {
                2.87 * (m_eff * m_eff / (r_eff * y_eff * y_eff * v)).powf(0.2)
            }
        }
    }
}
