//! The core's tests, one module per module of `gbpm`'s core (contact, neighbour search,
//! integrate, walls, mesh, periodic boxes, flow, threads, bed statistics), each test named
//! after the invariant it checks. No reference program and no `gbpm` process runs here: this
//! binary and `scene` are the fast tier (docs/tests.md).

#[path = "../common/mod.rs"]
mod common;

mod contact;
mod flow;
mod integrate;
mod mesh;
mod metrics;
mod module_graph;
mod neighbour;
mod parallel;
mod periodic;
mod walls;
