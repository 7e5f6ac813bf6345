//! The contact model as a composition of registered sub-models, as LAMMPS's
//! `GRANULAR/granular_model.h` composes normal, damping, tangential, rolling and twisting
//! ones: a family is a small trait ([`Normal`], [`Tangential`]), a sub-model is one file
//! implementing it, and the lines below register each once, by the name the case file uses.
//! Registration generates the family's name enum ([`NormalKind`], [`TangentialKind`]:
//! serde, by-name parse listing the names) and, for the normal family, [`NormalModel`], which
//! holds a pair's constants and dispatches once to code generic over the sub-model.
//! Adding a sub-model: its file, its line here, its tests (docs/design.md).

#[macro_use]
mod registry;

pub mod hertz;
pub mod history;
pub mod hooke;
pub mod normal;
pub mod tangential;

pub use hertz::Hertz;
pub use history::History;
pub use hooke::Hooke;
pub use normal::{Normal, NormalKindVisitor, NormalVisitor, Values};
pub use tangential::{Tangential, TangentialVisitor};

normal_models! {
    /// Hooke's law with absolute damping (LIGGGHTS `hooke/stiffness`).
    Hooke = "hooke" => hooke::Hooke,
    /// Hertz's law with Tsuji damping (LIGGGHTS `hertz`).
    Hertz = "hertz" => hertz::Hertz,
}

tangential_models! {
    /// The history spring with its Coulomb cap (LIGGGHTS `tangential history`).
    History = "history" => history::History,
}
