//! The scene's tests: case files (every shipped one parses, the Chung & Ooi closed forms),
//! bad input named by field and line, limits checked before a run, random and mutated inputs.
//! No reference program runs here; with `core` this is the fast tier (docs/tests.md).

#[path = "../common/mod.rs"]
mod common;

mod bad_input;
mod case;
mod limits;
mod properties;
