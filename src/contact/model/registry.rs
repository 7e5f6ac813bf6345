//! The macros behind the registration lines of [`super`]: from one line per sub-model they
//! generate a family's name enum (serde, by-name parse whose error lists the names) and, for
//! the normal family, the enum of per-pair constants with its one dispatch,
//! [`super::NormalModel::visit`].

/// A family's name enum: `kinds! { /// doc  Enum { /// doc  Variant = "name", ... } }`.
macro_rules! kinds {
    (
        $(#[$meta:meta])*
        $kind:ident { $( $(#[$vmeta:meta])* $variant:ident = $name:literal ),+ $(,)? }
    ) => {
        $(#[$meta])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
        pub enum $kind {
            $( $(#[$vmeta])* #[serde(rename = $name)] $variant, )+
        }

        impl $kind {
            /// Every registered sub-model of the family, in registration order.
            pub const ALL: &'static [$kind] = &[$($kind::$variant),+];

            /// Its name in the case file.
            pub fn name(self) -> &'static str {
                match self {
                    $($kind::$variant => $name,)+
                }
            }
        }

        impl std::fmt::Display for $kind {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(self.name())
            }
        }

        impl std::str::FromStr for $kind {
            type Err = String;

            /// The sub-model named `s`, or an error that lists the registered names.
            fn from_str(s: &str) -> Result<Self, String> {
                Self::ALL.iter().copied().find(|k| k.name() == s).ok_or_else(|| {
                    let names: Vec<&str> = Self::ALL.iter().map(|k| k.name()).collect();
                    format!("unknown model `{s}`; the models are: {}", names.join(", "))
                })
            }
        }
    };
}

/// The normal family: [`super::NormalKind`], [`super::NormalModel`] (one variant per
/// sub-model, holding its per-pair constants) and the dispatch to a generic visitor.
macro_rules! normal_models {
    ( $( $(#[$vmeta:meta])* $variant:ident = $name:literal => $model:ty ),+ $(,)? ) => {
        kinds! {
            /// The normal sub-model's name, as the case file spells it (`[model] normal`).
            NormalKind { $( $(#[$vmeta])* $variant = $name ),+ }
        }

        /// A normal sub-model with its per-pair constants; it also fixes the tangential
        /// stiffness and damping (LIGGGHTS's split).
        #[derive(Debug, Clone, Copy, PartialEq)]
        pub enum NormalModel {
            $( $(#[$vmeta])* $variant($model), )+
        }

        $(
            impl From<$model> for NormalModel {
                fn from(m: $model) -> Self {
                    NormalModel::$variant(m)
                }
            }
        )+

        impl NormalModel {
            /// The sub-model's name.
            pub fn kind(&self) -> NormalKind {
                match self {
                    $(NormalModel::$variant(_) => NormalKind::$variant,)+
                }
            }

            /// Calls `v` with the sub-model's own type: the one match on the sub-models,
            /// after which the code is generic (monomorphised, no `dyn`).
            #[inline(always)]
            pub fn visit<V: NormalVisitor>(&self, v: V) -> V::Output {
                match self {
                    $(NormalModel::$variant(m) => v.visit(m),)+
                }
            }
        }

        impl NormalKind {
            /// Calls `v` with the type of the sub-model of this name (no constants).
            pub fn visit<V: NormalKindVisitor>(self, v: V) -> V::Output {
                match self {
                    $(NormalKind::$variant => v.visit::<$model>(),)+
                }
            }
        }
    };
}

/// The tangential family: [`super::TangentialKind`] and the dispatch from a name to the
/// sub-model's type.
macro_rules! tangential_models {
    ( $( $(#[$vmeta:meta])* $variant:ident = $name:literal => $model:ty ),+ $(,)? ) => {
        kinds! {
            /// The tangential sub-model's name, as the case file spells it
            /// (`[model] tangential`).
            TangentialKind { $( $(#[$vmeta])* $variant = $name ),+ }
        }

        impl TangentialKind {
            /// Calls `v` with the type of the sub-model of this name.
            pub fn visit<V: TangentialVisitor>(self, v: V) -> V::Output {
                match self {
                    $(TangentialKind::$variant => v.visit::<$model>(),)+
                }
            }
        }
    };
}

#[cfg(test)]
mod tests {
    use super::super::{NormalKind, TangentialKind};

    /// Every registered name parses to its sub-model, in serde as by name, and back; an
    /// unknown name's error lists every registered one.
    #[test]
    fn each_registered_name_parses_to_its_sub_model_and_an_unknown_one_lists_them() {
        for &k in NormalKind::ALL {
            assert_eq!(k.name().parse::<NormalKind>(), Ok(k));
            let json = format!("\"{}\"", k.name());
            assert_eq!(serde_json::from_str::<NormalKind>(&json).unwrap(), k);
            assert_eq!(serde_json::to_string(&k).unwrap(), json);
        }
        assert_eq!(NormalKind::ALL.len(), 2);
        assert_eq!("hooke".parse(), Ok(NormalKind::Hooke));
        assert_eq!("hertz".parse(), Ok(NormalKind::Hertz));
        assert_eq!(
            "jkr".parse::<NormalKind>(),
            Err("unknown model `jkr`; the models are: hooke, hertz".into())
        );
        assert_eq!("history".parse(), Ok(TangentialKind::History));
        assert_eq!(TangentialKind::default(), TangentialKind::History);
    }

    /// The kind of a model is the registration of its constants' type.
    #[test]
    fn a_models_kind_is_the_one_its_constants_were_registered_with() {
        use super::super::{Hertz, Hooke, Normal, NormalModel};
        let hooke = Hooke {
            kn: 1.0,
            kt: 1.0,
            gamma_n: 0.0,
            gamma_t: 0.0,
        };
        assert_eq!(NormalModel::from(hooke).kind(), NormalKind::Hooke);
        let hertz = Hertz::new(1e7, 0.3, 0.9);
        assert_eq!(NormalModel::from(hertz).kind(), NormalKind::Hertz);
        assert_eq!(NormalKind::Hertz.title(), Hertz::TITLE);
        assert!(NormalKind::Hertz.uses_effective_properties());
        assert!(!NormalKind::Hooke.uses_effective_properties());
    }
}
