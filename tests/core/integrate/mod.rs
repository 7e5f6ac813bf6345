//! `gbpm::integrate`: Gear's predictor-corrector and velocity Verlet against their closed forms.

mod gear;
mod verlet;
