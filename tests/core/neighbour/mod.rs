//! `gbpm::neighbour`: every structure finds exactly brute force's neighbours, after a fresh
//! build and after incremental updates, and no structure changes a bit of a run.

mod brute_force;
mod incremental;
mod same_bits;
