//! The contact law of every pair of materials, as LIGGGHTS's `peratomtypepair` properties and
//! YADE's materials give it: sphere-sphere and sphere-wall contacts look up the same table,
//! a wall being a body of its own material.

use super::ContactLaw;
use crate::particles::Material;

/// The law of each unordered pair of materials.
#[derive(Debug, Clone, PartialEq)]
pub struct LawTable {
    materials: usize,
    /// Row-major `materials x materials`, symmetric.
    laws: Vec<ContactLaw>,
    /// Every entry is the same law: the force pass takes the lanes of one law.
    uniform: bool,
}

impl From<ContactLaw> for LawTable {
    /// One material, one law.
    fn from(law: ContactLaw) -> Self {
        LawTable {
            materials: 1,
            laws: vec![law],
            uniform: true,
        }
    }
}

impl LawTable {
    /// The table of `materials` materials, `law(a, b)` for a <= b (mirrored for a > b).
    pub fn new(materials: usize, law: impl Fn(usize, usize) -> ContactLaw) -> Self {
        assert!(materials >= 1, "a law table needs at least one material");
        let laws: Vec<ContactLaw> = (0..materials * materials)
            .map(|k| {
                let (a, b) = (k / materials, k % materials);
                law(a.min(b), a.max(b))
            })
            .collect();
        let uniform = laws.iter().all(|l| *l == laws[0]);
        LawTable {
            materials,
            laws,
            uniform,
        }
    }

    /// Number of materials.
    pub fn materials(&self) -> usize {
        self.materials
    }

    /// The law between materials `a` and `b`.
    #[inline(always)]
    pub fn get(&self, a: Material, b: Material) -> &ContactLaw {
        &self.laws[a as usize * self.materials + b as usize]
    }

    /// The one law of every pair, when all pairs have the same.
    #[inline]
    pub fn uniform(&self) -> Option<&ContactLaw> {
        self.uniform.then(|| &self.laws[0])
    }

    /// True when some pair's law reads the contact's effective mass and radius (Hertz).
    pub fn uses_effective_properties(&self) -> bool {
        self.laws.iter().any(|l| l.uses_effective_properties())
    }
}
