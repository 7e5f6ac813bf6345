//! The tangential family: what a tangential sub-model provides ([`Tangential`]) and the
//! dispatch from its name.

use super::TangentialKind;
use super::normal::{LammpsNormal, LiggghtsProperty};
use crate::Real;

/// How a tangential sub-model is written in a LIGGGHTS 3.8 deck.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TangentialLiggghts {
    /// The model's name after `tangential`.
    pub model: &'static str,
    /// The `fix property/global` lines it reads.
    pub properties: &'static [LiggghtsProperty],
}

/// A tangential sub-model. Its stiffness and damping come from the normal sub-model
/// (LIGGGHTS's split); it holds the spring's update and the Coulomb cap.
pub trait Tangential {
    /// Its LIGGGHTS form, or `None` when LIGGGHTS cannot express it.
    const LIGGGHTS: Option<TangentialLiggghts>;

    /// The whole `pair_style granular` model of a pair, the normal sub-model's part
    /// `normal`, friction `mu` and LAMMPS's `limit_damping` (`limit`); `None` when LAMMPS
    /// cannot express it.
    fn lammps(normal: &LammpsNormal, mu: Real, limit: bool) -> Option<String>;
}

/// Code generic over the tangential sub-model's type, called by [`TangentialKind::visit`].
pub trait TangentialVisitor {
    /// What the visit returns.
    type Output;
    /// Runs with the sub-model type `T`.
    fn visit<T: Tangential>(self) -> Self::Output;
}

impl Default for TangentialKind {
    /// LIGGGHTS's only tangential model with a history, the case file's default.
    fn default() -> Self {
        TangentialKind::History
    }
}

impl TangentialKind {
    /// [`Tangential::LIGGGHTS`] of the sub-model of this name.
    pub fn liggghts(self) -> Option<TangentialLiggghts> {
        struct V;
        impl TangentialVisitor for V {
            type Output = Option<TangentialLiggghts>;
            fn visit<T: Tangential>(self) -> Self::Output {
                T::LIGGGHTS
            }
        }
        self.visit(V)
    }

    /// [`Tangential::lammps`] of the sub-model of this name.
    pub fn lammps(self, normal: &LammpsNormal, mu: Real, limit: bool) -> Option<String> {
        struct V<'a>(&'a LammpsNormal, Real, bool);
        impl TangentialVisitor for V<'_> {
            type Output = Option<String>;
            fn visit<T: Tangential>(self) -> Self::Output {
                T::lammps(self.0, self.1, self.2)
            }
        }
        self.visit(V(normal, mu, limit))
    }
}
