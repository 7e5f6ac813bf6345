//! Contacts between spheres and between a sphere and a wall.
//!
//! The law is built from parts, as LIGGGHTS does (`contact_models.h`): a normal sub-model
//! ([`model::NormalModel`], Hooke with absolute damping or Hertz) and the tangential history
//! spring with its Coulomb cap, each registered in [`model`]; the same law serves
//! particle-particle and particle-wall contacts, the wall being a body of infinite mass and
//! radius. Per-contact state (the
//! tangential spring) lives apart from the law, in [`store::ContactStore`].

pub mod closed_form;
pub mod geometry;
pub mod lanes;
pub mod law;
pub mod model;
pub mod store;
pub mod table;

pub use geometry::Geometry;
pub use law::{ContactLaw, ContactResponse, Conventions};
pub use model::{NormalKind, NormalModel};
pub use store::ContactStore;
pub use table::LawTable;
