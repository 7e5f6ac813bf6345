//! `gbpm::contact`: the law against closed forms and its sub-models, the narrow phase against
//! parry, a table of laws against one law's bits.

mod collisions;
mod law_table;
mod matches_parry;
mod mindlin;
