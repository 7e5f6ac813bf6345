//! The `[[observe]]` tables of a case file, checked: what is measured (a [`Quantity`]) and
//! its bound against each target (a reference code or the closed form). How each quantity is
//! measured on a code's outputs is the harness's (`harness::compare::observe`).

use super::Case;
use super::file::{Bound, ObservableFile};
use crate::Real;

/// The fraction of the mass a run will have held between which its `discharge-rate` is
/// taken as steady: past the first spheres' free fall through the orifice, before the bed
/// gets shallower than the hopper's cone.
pub const STEADY_DISCHARGE: (Real, Real) = (0.2, 0.6);

/// A reference DEM code, by the name `--code`, `--against` and a case file's `tolerance`
/// give it (serde and clap spell each as [`Code::name`]). What each is and does is its
/// adapter's (`harness::codes`, through `Code::reference`).
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, serde::Serialize, serde::Deserialize,
)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
#[serde(rename_all = "lowercase")]
pub enum Code {
    /// LIGGGHTS 3.8 (`liggghts`).
    Liggghts,
    /// YADE 2023.02a (`yade`).
    Yade,
    /// LAMMPS 29Sep2021 (`lmp`), its `pair_style granular`.
    Lammps,
}

impl Code {
    /// Every code, in the order reports list them.
    pub const ALL: [Code; 3] = [Code::Liggghts, Code::Yade, Code::Lammps];

    /// Its name (`--code`, the folder of its references, the Debian package).
    pub fn name(&self) -> &'static str {
        match self {
            Code::Liggghts => "liggghts",
            Code::Yade => "yade",
            Code::Lammps => "lammps",
        }
    }

    /// Parses `liggghts`, `yade` or `lammps`.
    pub fn by_name(name: &str) -> crate::Result<Code> {
        (Self::ALL.into_iter().find(|c| c.name() == name)).ok_or_else(|| {
            crate::Error::UnknownName {
                kind: "code",
                name: name.into(),
                expected: Self::names().join(", "),
            }
        })
    }

    fn names() -> Vec<&'static str> {
        Self::ALL.iter().map(Code::name).collect()
    }
}

/// What an observable is compared with.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Target {
    /// A reference code.
    Code(Code),
    /// The observable's closed form, for gbpm (and reported for the codes).
    ClosedForm,
}

impl Target {
    /// The key in a case file's `tolerance` table: the code's name, or `closed-form`.
    pub fn name(&self) -> &'static str {
        match self {
            Target::Code(c) => c.name(),
            Target::ClosedForm => "closed-form",
        }
    }
}

/// Every quantity, by its case-file name.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    /// Largest |x_gbpm - x_ref| / R over every dump and sphere.
    Position,
    /// Largest |v_gbpm - v_ref| / v0.
    Velocity,
    /// Largest |w_gbpm - w_ref| R / v0.
    Spin,
    /// Position along the first wall's normal, / R.
    WallNormalPosition,
    /// Velocity along the first wall's normal, / v0.
    WallNormalVelocity,
    /// Velocity parallel to the first wall, / v0.
    WallTangentialVelocity,
    /// Dumps whose sets of touching pairs differ (must be 0 where the laws are the same).
    ContactSets,
    /// First dump step where positions differ by more than 1e-6 R (reported).
    ChaosHorizon,
    /// Largest position difference / R over the run (reported).
    MaxPositionDifference,
    /// Normal restitution -u_n' / u_n of sphere 0 against its target.
    Restitution,
    /// Tangential restitution of the centre, u_t' / u_t along the initial slip direction.
    TangentialRestitution,
    /// Rebound angle of the centre, atan(u_t' / u_n'), degrees.
    ReboundAngle,
    /// Rebound angle of the contact point, atan(c_t' / u_n'), degrees.
    ContactPointReboundAngle,
    /// Final spin of sphere 0 about n x t, rad/s.
    FinalSpin,
    /// Time the two bodies overlap, s (crossings interpolated between dumps).
    ContactDuration,
    /// Largest overlap over the dumps, m.
    MaxOverlap,
    /// Largest normal force over the dumps, N (the case's law at each dump's state).
    MaxNormalForce,
    /// Twice the mean centre height, m.
    BedHeight,
    /// Packing fraction of the core region.
    PackingFraction,
    /// Mean coordination number 2 C / N at the end.
    Coordination,
    /// Time for the kinetic energy to fall to 1e-3 of its peak, s.
    KeDecayTime,
    /// Peak kinetic energy, J.
    PeakKineticEnergy,
    /// Dynamic angle of repose in a turning drum, degrees (see
    /// `repose_angle` in `harness::compare::observe`).
    ReposeAngle,
    /// Mean driving torque of a turning drum in the steady state, N m (see
    /// [`crate::harness::compare::observe::driving_torque`]).
    DrivingTorque,
    /// Steady discharge rate through the outlets, kg/s (see
    /// [`crate::harness::compare::observe::discharge_rate`]).
    DischargeRate,
    /// Wall nanoseconds per particle-step (reported).
    Speed,
}

const QUANTITIES: [(&str, Quantity); 26] = [
    ("position", Quantity::Position),
    ("velocity", Quantity::Velocity),
    ("spin", Quantity::Spin),
    ("wall-normal-position", Quantity::WallNormalPosition),
    ("wall-normal-velocity", Quantity::WallNormalVelocity),
    ("wall-tangential-velocity", Quantity::WallTangentialVelocity),
    ("contact-sets", Quantity::ContactSets),
    ("chaos-horizon", Quantity::ChaosHorizon),
    ("max-position-difference", Quantity::MaxPositionDifference),
    ("restitution", Quantity::Restitution),
    ("tangential-restitution", Quantity::TangentialRestitution),
    ("rebound-angle", Quantity::ReboundAngle),
    (
        "contact-point-rebound-angle",
        Quantity::ContactPointReboundAngle,
    ),
    ("final-spin", Quantity::FinalSpin),
    ("contact-duration", Quantity::ContactDuration),
    ("max-overlap", Quantity::MaxOverlap),
    ("max-normal-force", Quantity::MaxNormalForce),
    ("bed-height", Quantity::BedHeight),
    ("packing-fraction", Quantity::PackingFraction),
    ("coordination", Quantity::Coordination),
    ("ke-decay-time", Quantity::KeDecayTime),
    ("peak-kinetic-energy", Quantity::PeakKineticEnergy),
    ("repose-angle", Quantity::ReposeAngle),
    ("driving-torque", Quantity::DrivingTorque),
    ("discharge-rate", Quantity::DischargeRate),
    ("speed", Quantity::Speed),
];

impl Quantity {
    /// The quantity called `name`.
    pub fn by_name(name: &str) -> Option<Quantity> {
        QUANTITIES.iter().find(|(n, _)| *n == name).map(|(_, q)| *q)
    }

    /// Its case-file name.
    pub fn name(&self) -> &'static str {
        QUANTITIES
            .iter()
            .find(|(_, q)| q == self)
            .map_or("?", |(n, _)| n)
    }

    /// True when it reads every dump's state, not only the first and last (trajectories, and
    /// what happens during a contact).
    pub fn every_frame(&self) -> bool {
        use Quantity::*;
        self.is_trajectory()
            || matches!(
                self,
                ContactDuration | MaxOverlap | MaxNormalForce | ReposeAngle
            )
    }

    /// The unit of the quantity's value, as an axis label writes it ("1" for a ratio).
    pub fn unit(&self) -> &'static str {
        use Quantity::*;
        match self {
            Position | WallNormalPosition | MaxPositionDifference => "/ R",
            Velocity | WallNormalVelocity | WallTangentialVelocity => "/ v0",
            Spin => "R / v0",
            ContactSets => "dumps",
            ChaosHorizon => "step",
            Restitution | TangentialRestitution | PackingFraction | Coordination => "1",
            ReboundAngle | ContactPointReboundAngle | ReposeAngle => "degrees",
            FinalSpin => "rad/s",
            ContactDuration | KeDecayTime => "s",
            MaxOverlap | BedHeight => "m",
            MaxNormalForce => "N",
            PeakKineticEnergy => "J",
            DrivingTorque => "N m",
            DischargeRate => "kg/s",
            Speed => "ns per particle-step",
        }
    }

    /// True when it is compared frame by frame between two codes (no single value per run).
    pub fn is_trajectory(&self) -> bool {
        use Quantity::*;
        matches!(
            self,
            Position
                | Velocity
                | Spin
                | WallNormalPosition
                | WallNormalVelocity
                | WallTangentialVelocity
                | ContactSets
                | ChaosHorizon
                | MaxPositionDifference
        )
    }
}

/// An observable and its bounds.
#[derive(Debug, Clone, PartialEq)]
pub struct Observable {
    /// What is measured.
    pub quantity: Quantity,
    /// Bound per target; a target left out is reported, not tested.
    pub tolerance: Vec<(Target, Bound)>,
}

impl Observable {
    /// Checks a `[[observe]]` table; the error is (the field below it, the reason).
    pub fn from_file(o: &ObservableFile) -> Result<Observable, (String, String)> {
        let quantity = Quantity::by_name(&o.quantity).ok_or_else(|| {
            let names: Vec<&str> = QUANTITIES.iter().map(|(n, _)| *n).collect();
            (
                ".quantity".to_string(),
                format!(
                    "unknown quantity `{}`; expected one of: {}",
                    o.quantity,
                    names.join(", ")
                ),
            )
        })?;
        let mut tolerance = Vec::new();
        for (key, bound) in &o.tolerance {
            let field = format!(".tolerance.{key}");
            let target = match key.as_str() {
                "closed-form" => Target::ClosedForm,
                k => match Code::by_name(k) {
                    Ok(c) => Target::Code(c),
                    Err(_) => {
                        return Err((
                            field,
                            format!(
                                "unknown target `{key}`; expected {}, closed-form",
                                Code::names().join(", ")
                            ),
                        ));
                    }
                },
            };
            if target == Target::ClosedForm && quantity.is_trajectory() {
                return Err((field, format!("`{}` has no closed form", quantity.name())));
            }
            match bound {
                Bound::Value(v) if !(v.is_finite() && *v >= 0.0) => {
                    return Err((field, format!("must be a number >= 0, got {v}")));
                }
                Bound::Named(n) if n != "lever-arm" && n != "report" => {
                    return Err((
                        field,
                        format!("unknown bound `{n}`; a bound is a number or \"lever-arm\""),
                    ));
                }
                _ => {}
            }
            tolerance.push((target, bound.clone()));
        }
        Ok(Observable {
            quantity,
            tolerance,
        })
    }

    /// The bound for `target`, resolved on `case`; `None` where it is reported only.
    pub fn bound(&self, target: Target, case: &Case) -> Option<Real> {
        self.tolerance
            .iter()
            .find(|(t, _)| *t == target)
            .and_then(|(_, b)| match b {
                Bound::Value(v) => Some(*v),
                Bound::Named(n) if n == "report" => None,
                Bound::Named(_) => Some(lever_arm_bound(case)),
            })
    }

    /// True when the case names `target` for this observable (tested or reported).
    pub fn names(&self, target: Target) -> bool {
        self.tolerance.iter().any(|(t, _)| *t == target)
    }
}

/// delta_max / 2R of the case's first impact, sphere 0 on wall 0 (or on sphere 1 where there
/// is no wall), undamped under its pair's law: the relative size of a lever arm that differs
/// from gbpm's and LIGGGHTS's r - delta/2 by delta/2 (YADE's r - delta against a wall; LAMMPS's
/// r in the surface velocity of a pair, and in both velocity and torque against a wall).
fn lever_arm_bound(case: &Case) -> Real {
    let p = &case.particles;
    let (v_n, m_eff, r_eff, law) = match (case.walls.first(), p.len()) {
        (_, 0) => return Real::NAN,
        (Some(w), _) => (
            p.velocity[0].dot(&w.shape.normal_at(&p.position[0])).abs(),
            p.mass[0],
            p.radius[0],
            case.materials
                .law(p.material[0] as usize, w.material as usize),
        ),
        (None, 1) => return Real::NAN,
        (None, _) => {
            let n = (p.position[1] - p.position[0]).normalize();
            let (m0, m1, r0, r1) = (p.mass[0], p.mass[1], p.radius[0], p.radius[1]);
            (
                (p.velocity[0] - p.velocity[1]).dot(&n).abs(),
                m0 * m1 / (m0 + m1),
                r0 * r1 / (r0 + r1),
                case.materials
                    .law(p.material[0] as usize, p.material[1] as usize),
            )
        }
    };
    let delta_max = law.normal.elastic_peak(m_eff, r_eff, v_n).0;
    delta_max / (2.0 * p.radius[0])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case::file::{Bound, ObservableFile};

    fn observable(quantity: &str, tolerance: &[(&str, Bound)]) -> Result<Observable, String> {
        let file = ObservableFile {
            quantity: quantity.into(),
            tolerance: tolerance
                .iter()
                .map(|(k, b)| (k.to_string(), b.clone()))
                .collect(),
        };
        Observable::from_file(&file).map_err(|(field, why)| format!("{field}: {why}"))
    }

    /// Each target reads back from its own name, and only the named targets are named.
    #[test]
    fn targets_are_read_by_their_names() {
        let targets = Code::ALL.map(Target::Code);
        for target in targets.into_iter().chain([Target::ClosedForm]) {
            let o = observable("restitution", &[(target.name(), Bound::Value(1e-3))]).unwrap();
            assert!(o.names(target), "{}", target.name());
            let others = targets.into_iter().chain([Target::ClosedForm]);
            for other in others.filter(|&t| t != target) {
                assert!(!o.names(other), "{} names {}", target.name(), other.name());
            }
        }
        assert_eq!(Quantity::MaxOverlap.unit(), "m");
        assert_eq!(Quantity::Spin.unit(), "R / v0");
    }

    /// Bad bounds are refused with the field: a negative or NaN number, an unknown name, a
    /// closed form for a trajectory, an unknown target.
    #[test]
    fn bad_bounds_are_refused() {
        for (quantity, key, bound, why) in [
            (
                "restitution",
                "liggghts",
                Bound::Value(-1e-3),
                "must be a number >= 0",
            ),
            (
                "restitution",
                "liggghts",
                Bound::Value(Real::NAN),
                "must be a number >= 0",
            ),
            (
                "restitution",
                "yade",
                Bound::Named("leverarm".into()),
                "unknown bound",
            ),
            (
                "position",
                "closed-form",
                Bound::Value(1e-3),
                "has no closed form",
            ),
            ("position", "ls-dyna", Bound::Value(1e-3), "unknown target"),
        ] {
            let e = observable(quantity, &[(key, bound)]).unwrap_err();
            assert!(
                e.contains(&format!(".tolerance.{key}")) && e.contains(why),
                "{e}"
            );
        }
        for named in ["lever-arm", "report"] {
            observable("spin", &[("lammps", Bound::Named(named.into()))]).unwrap();
        }
    }
}
