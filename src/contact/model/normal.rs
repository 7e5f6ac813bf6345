//! The normal family: what a normal sub-model provides ([`Normal`]), the per-code forms it
//! is written in, and the methods of [`NormalModel`] that forward to its sub-model.

use super::{NormalKind, NormalModel};
use crate::Real;

/// The case-file values sub-models read, by the names the case file gives them
/// (`[materials.NAME]` and `[[pair]]` keys). A value the case does not give is NaN.
pub trait Values {
    /// Material `m`'s value `name`.
    fn material(&self, m: usize, name: &str) -> Real;
    /// The value `name` of the pair of materials (a, b).
    fn pair(&self, a: usize, b: usize, name: &str) -> Real;
}

/// Where a deck's value comes from: a material's case-file value or a pair's.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Value {
    /// `[materials.NAME]` key, one value per material (LIGGGHTS `peratomtype`).
    Material(&'static str),
    /// `[[pair]]` key, one value per pair of materials (LIGGGHTS `peratomtypepair`).
    Pair(&'static str),
}

/// A `fix ID all property/global NAME ...` line of a LIGGGHTS deck.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LiggghtsProperty {
    /// The fix's id.
    pub fix: &'static str,
    /// LIGGGHTS's name of the property.
    pub name: &'static str,
    /// The case-file value it is written from.
    pub value: Value,
}

/// How a sub-model is written in a LIGGGHTS 3.8 deck.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Liggghts {
    /// The model's name after `model` (`pair_style gran`, `fix wall/gran`).
    pub model: &'static str,
    /// Its own keywords, each followed by a space, written before the shared switches.
    pub keywords: &'static str,
    /// The `fix property/global` lines it reads.
    pub properties: &'static [LiggghtsProperty],
}

/// A normal sub-model in LAMMPS's `pair_style granular` terms, for the pair (a, b): the
/// normal and damping keywords, and the tangential stiffness and damping ratio the
/// tangential sub-model writes (gbpm's normal model fixes them, as LIGGGHTS's does).
#[derive(Debug, Clone, PartialEq)]
pub struct LammpsNormal {
    /// `NAME ARGS` of the normal sub-model.
    pub normal: String,
    /// The `damping` keyword's style.
    pub damping: &'static str,
    /// The `tangential` keyword's style.
    pub tangential: &'static str,
    /// The tangential stiffness LAMMPS takes, N/m (or its per-area form).
    pub kt: Real,
    /// LAMMPS's tangential damping as a multiple of the normal one.
    pub xgammat: Real,
}

/// The constants of `pair_style gran/hooke/history` (LAMMPS's classic style, Hooke only).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LammpsClassic {
    /// N/m.
    pub kn: Real,
    /// N/m.
    pub kt: Real,
    /// Absolute normal damping, N s/m.
    pub gamma_n: Real,
    /// Absolute tangential damping, N s/m.
    pub gamma_t: Real,
}

/// YADE's (2023.02a) contact laws gbpm's normal sub-models are written as.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum YadeLaw {
    /// `ViscElMat` materials (kn, ks, cn, cs, combined in series),
    /// `Ip2_ViscElMat_ViscElMat_ViscElPhys`, `Law2_ScGeom_ViscElPhys_Basic`.
    ViscEl,
    /// `FrictMat` materials (young, poisson), `Ip2_FrictMat_FrictMat_MindlinPhys` (betan,
    /// betas: one restitution for every pair), `Law2_ScGeom_MindlinPhys_Mindlin`.
    Mindlin,
}

/// A normal sub-model: its per-pair constants (the implementing type), the force law, its
/// stability and closed-form estimates, its case-file values and its forms in the reference
/// codes. Registered once in [`super`]; [`NormalModel`] holds one of them per pair.
pub trait Normal: Copy + std::fmt::Debug + PartialEq + Into<NormalModel> {
    /// Its name in messages ("Hooke", "Hertz").
    const TITLE: &'static str;
    /// True when the law reads the contact's effective mass and radius; when false the
    /// batch computes the coefficients once for all its contacts.
    const EFFECTIVE_PROPERTIES: bool;
    /// The `[materials.NAME]` keys it reads.
    const MATERIAL_VALUES: &'static [&'static str];
    /// The `[[pair]]` keys it reads (besides friction, the tangential model's).
    const PAIR_VALUES: &'static [&'static str];
    /// Its LIGGGHTS form, or `None` when LIGGGHTS cannot express it.
    const LIGGGHTS: Option<Liggghts>;
    /// Its YADE form, or `None` when YADE cannot express it.
    const YADE: Option<YadeLaw>;

    /// The constants of the pair (a, b) from the case's values.
    fn from_values(values: &dyn Values, a: usize, b: usize) -> Self;

    /// Normal stiffness, normal damping, tangential stiffness and tangential damping at this
    /// overlap, before the tangential-damping switch.
    fn coefficients(
        &self,
        overlap: Real,
        mass_eff: Real,
        radius_eff: Real,
    ) -> (Real, Real, Real, Real);

    /// The normal motion linearised at its stiffest, for the time-step bound: natural
    /// frequency w0 (rad/s) and damping ratio zeta, at impact speed `v`.
    fn linearised(&self, m_eff: Real, r_eff: Real, v: Real) -> (Real, Real);

    /// For an unstable contact's message: the damping as given and, from the largest stable
    /// damping ratio `zeta_limit`, the value that would fix it.
    fn damping_advice(
        &self,
        m_eff: Real,
        zeta: Real,
        zeta_limit: Option<Real>,
    ) -> (String, Option<String>);

    /// The contact time at impact speed `v` that bounds dt, s.
    fn contact_time(&self, m_eff: Real, r_eff: Real, v: Real) -> Real;

    /// True when the contact dissipates (a damping or restitution below 1).
    fn damped(&self) -> bool;

    /// Peak overlap (m) and normal force (N) of an elastic impact at speed `v`.
    fn elastic_peak(&self, m_eff: Real, r_eff: Real, v: Real) -> (Real, Real);

    /// The closed-form restitution of a head-on impact, or why there is none.
    fn restitution(&self, m_eff: Real, limit_force: bool) -> Result<Real, String>;

    /// The closed-form contact duration at impact speed `v`, or why there is none.
    fn contact_duration(
        &self,
        m_eff: Real,
        r_eff: Real,
        v: Real,
        limit_force: bool,
    ) -> Result<Real, String>;

    /// Its `pair_style granular` form for the pair (a, b), or why LAMMPS cannot express it.
    fn lammps(
        &self,
        values: &dyn Values,
        a: usize,
        b: usize,
        tangential_damping: bool,
    ) -> Result<LammpsNormal, String>;

    /// Its constants in LAMMPS's classic `gran/hooke/history`, which only Hooke's law has.
    fn lammps_classic(&self) -> Option<LammpsClassic> {
        None
    }
}

/// Code generic over the normal sub-model, called by [`NormalModel::visit`].
pub trait NormalVisitor {
    /// What the visit returns.
    type Output;
    /// Runs with the pair's sub-model `m`.
    fn visit<N: Normal>(self, m: &N) -> Self::Output;
}

/// Code generic over the normal sub-model's type, called by [`NormalKind::visit`].
pub trait NormalKindVisitor {
    /// What the visit returns.
    type Output;
    /// Runs with the sub-model type `N`.
    fn visit<N: Normal>(self) -> Self::Output;
}

/// Declares one forwarding method per line: `fn name(args) -> T => Normal::name;`.
macro_rules! forward {
    ($( $(#[$m:meta])* fn $name:ident(&self $(, $arg:ident: $t:ty)*) -> $out:ty; )+) => {
        impl NormalModel {
            $(
                $(#[$m])*
                #[inline(always)]
                pub fn $name(&self $(, $arg: $t)*) -> $out {
                    struct V<'a> { $($arg: &'a $t,)* _p: std::marker::PhantomData<&'a ()> }
                    impl NormalVisitor for V<'_> {
                        type Output = $out;
                        #[inline(always)]
                        fn visit<N: Normal>(self, m: &N) -> $out {
                            m.$name($(*self.$arg),*)
                        }
                    }
                    self.visit(V { $($arg: &$arg,)* _p: std::marker::PhantomData })
                }
            )+
        }
    };
}

forward! {
    /// [`Normal::coefficients`] of the pair's sub-model.
    fn coefficients(&self, overlap: Real, mass_eff: Real, radius_eff: Real) -> (Real, Real, Real, Real);
    /// [`Normal::linearised`].
    fn linearised(&self, m_eff: Real, r_eff: Real, v: Real) -> (Real, Real);
    /// [`Normal::damping_advice`].
    fn damping_advice(&self, m_eff: Real, zeta: Real, zeta_limit: Option<Real>)
    -> (String, Option<String>);
    /// [`Normal::contact_time`].
    fn contact_time(&self, m_eff: Real, r_eff: Real, v: Real) -> Real;
    /// [`Normal::damped`].
    fn damped(&self) -> bool;
    /// [`Normal::elastic_peak`].
    fn elastic_peak(&self, m_eff: Real, r_eff: Real, v: Real) -> (Real, Real);
    /// [`Normal::restitution`].
    fn restitution(&self, m_eff: Real, limit_force: bool) -> Result<Real, String>;
    /// [`Normal::contact_duration`].
    fn contact_duration(&self, m_eff: Real, r_eff: Real, v: Real, limit_force: bool)
    -> Result<Real, String>;
    /// [`Normal::lammps_classic`].
    fn lammps_classic(&self) -> Option<LammpsClassic>;
}

impl NormalModel {
    /// True when the law reads the contact's effective mass and radius.
    pub fn uses_effective_properties(&self) -> bool {
        self.kind().uses_effective_properties()
    }

    /// [`Normal::lammps`] of the pair's sub-model.
    pub fn lammps(
        &self,
        values: &dyn Values,
        a: usize,
        b: usize,
        tangential_damping: bool,
    ) -> Result<LammpsNormal, String> {
        struct V<'a>(&'a dyn Values, usize, usize, bool);
        impl NormalVisitor for V<'_> {
            type Output = Result<LammpsNormal, String>;
            fn visit<N: Normal>(self, m: &N) -> Self::Output {
                m.lammps(self.0, self.1, self.2, self.3)
            }
        }
        self.visit(V(values, a, b, tangential_damping))
    }
}

impl NormalKind {
    /// Its name in messages ([`Normal::TITLE`]).
    pub fn title(self) -> &'static str {
        struct V;
        impl NormalKindVisitor for V {
            type Output = &'static str;
            fn visit<N: Normal>(self) -> &'static str {
                N::TITLE
            }
        }
        self.visit(V)
    }

    /// [`Normal::EFFECTIVE_PROPERTIES`].
    pub fn uses_effective_properties(self) -> bool {
        struct V;
        impl NormalKindVisitor for V {
            type Output = bool;
            fn visit<N: Normal>(self) -> bool {
                N::EFFECTIVE_PROPERTIES
            }
        }
        self.visit(V)
    }

    /// [`Normal::LIGGGHTS`].
    pub fn liggghts(self) -> Option<Liggghts> {
        struct V;
        impl NormalKindVisitor for V {
            type Output = Option<Liggghts>;
            fn visit<N: Normal>(self) -> Option<Liggghts> {
                N::LIGGGHTS
            }
        }
        self.visit(V)
    }

    /// [`Normal::YADE`].
    pub fn yade(self) -> Option<YadeLaw> {
        struct V;
        impl NormalKindVisitor for V {
            type Output = Option<YadeLaw>;
            fn visit<N: Normal>(self) -> Option<YadeLaw> {
                N::YADE
            }
        }
        self.visit(V)
    }

    /// The constants of the pair (a, b) of this sub-model from the case's values
    /// ([`Normal::from_values`]).
    pub fn from_values(self, values: &dyn Values, a: usize, b: usize) -> NormalModel {
        struct V<'a>(&'a dyn Values, usize, usize);
        impl NormalKindVisitor for V<'_> {
            type Output = NormalModel;
            fn visit<N: Normal>(self) -> NormalModel {
                N::from_values(self.0, self.1, self.2).into()
            }
        }
        self.visit(V(values, a, b))
    }
}

/// `x` > 0 rounded down to 3 significant digits: a suggested value inside its bound.
pub(crate) fn round_down(x: Real) -> Real {
    let unit = (10.0 as Real).powf(x.log10().floor() - 2.0);
    (x / unit).floor() * unit
}

/// `x` > 0 rounded up to 3 significant digits.
pub(crate) fn round_up(x: Real) -> Real {
    let unit = (10.0 as Real).powf(x.log10().floor() - 2.0);
    (x / unit).ceil() * unit
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each registered sub-model's LIGGGHTS properties read only the case-file values it
    /// declares, each declared value is written, and the fix ids of a deck are distinct.
    #[test]
    fn each_sub_models_liggghts_lines_read_the_values_it_declares() {
        struct V;
        impl NormalKindVisitor for V {
            type Output = ();
            fn visit<N: Normal>(self) {
                let Some(l) = N::LIGGGHTS else { return };
                let mut written = Vec::new();
                for p in l.properties {
                    let (key, declared) = match p.value {
                        Value::Material(k) => (k, N::MATERIAL_VALUES),
                        Value::Pair(k) => (k, N::PAIR_VALUES),
                    };
                    assert!(declared.contains(&key), "{}: {key}", N::TITLE);
                    assert!(!written.contains(&p.fix), "{}: fix {}", N::TITLE, p.fix);
                    written.push(p.fix);
                }
                let all = N::MATERIAL_VALUES.iter().chain(N::PAIR_VALUES);
                for key in all {
                    assert!(
                        l.properties.iter().any(|p| p.value == Value::Material(key)
                            || p.value == Value::Pair(key)),
                        "{}: {key} is not written",
                        N::TITLE
                    );
                }
            }
        }
        for &k in NormalKind::ALL {
            k.visit(V);
        }
    }
}
