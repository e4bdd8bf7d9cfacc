//! Gas models as solvers, and the one `gas` choice every solver that takes a
//! gas model shares (`shock.oblique`, `heating.flat_plate`, `heating.glide`):
//! the same names in the same order, so a choice means the same gas
//! everywhere.

pub mod equilibrium_air;

use crate::solver::{CaseError, Inputs, ParamKind, ParamSpec, Presence, Range, Value};
use crate::solver::{Choices, Text};

/// A gas model a case may ask for in its `gas` column.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Gas {
    /// 5-species equilibrium air ([`crate::physics::equilibrium_air`]).
    Equilibrium,
    /// A calorically perfect gas ([`crate::physics::gas::PerfectGas`]).
    Perfect,
}

/// The names of [`Gas`], in the order of its variants.
pub const GAS_MODELS: &[&str] = &["equilibrium", "perfect"];

impl Gas {
    /// The name a matrix writes.
    pub const fn name(self) -> &'static str {
        match self {
            Gas::Equilibrium => "equilibrium",
            Gas::Perfect => "perfect",
        }
    }

    /// The `gas` parameter: the shared name and choices; each solver gives
    /// its default and says what the choice means for it.
    pub const fn param(default: Gas, doc: &'static str) -> ParamSpec {
        ParamSpec {
            name: Text::Borrowed("gas"),
            kind: ParamKind::Choice(Choices::Static(GAS_MODELS)),
            presence: Presence::Default(Value::choice(GAS_MODELS, default.name())),
            range: Range::ANY,
            doc: Text::Borrowed(doc),
        }
    }

    /// The gas a case asks for; `default` when the column is empty (library
    /// callers that build [`Inputs`] without the declared default).
    pub fn of(inputs: &Inputs<'_>, default: Gas) -> Result<Gas, CaseError> {
        match inputs.choice("gas") {
            None => Ok(default),
            Some("equilibrium") => Ok(Gas::Equilibrium),
            Some("perfect") => Ok(Gas::Perfect),
            Some(other) => Err(CaseError::new(format!("unknown gas model `{other}`"))),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_follow_the_variants() {
        for (i, g) in [Gas::Equilibrium, Gas::Perfect].into_iter().enumerate() {
            assert_eq!(GAS_MODELS[i], g.name());
            assert_eq!(Gas::param(g, "").presence_choice(), Some(i));
        }
    }

    impl ParamSpec {
        fn presence_choice(&self) -> Option<usize> {
            match self.presence {
                Presence::Default(Value::Choice(k)) => Some(k),
                _ => None,
            }
        }
    }
}
