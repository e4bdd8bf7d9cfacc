//! Turbulent flat-plate heating: the methods compared by the heating Note
//! (Eckert, Sommer & Short, Van Driest II, Spalding & Chi, White & Christoph),
//! the incompressible laws they are built on, Reynolds-analogy factors,
//! radiation equilibrium, and the `heating.flat_plate` solver.
//!
//! Layers: [`incompressible`] and [`analogy`] are pure correlations;
//! [`methods`] map an edge state and a wall state (through any
//! [`crate::physics::gas::GasModel`]) to c_f and St; [`flat_plate::model`]
//! builds the edge conditions and solves radiation equilibrium;
//! [`flat_plate`] maps matrix columns to it; [`spec`] declares the
//! parameters and outputs both heating solvers share.

pub mod analogy;
pub mod flat_plate;
pub mod glide;
pub mod incompressible;
pub mod methods;
pub mod spec;

use crate::physics::gas::GasError;
use crate::solver::{CaseError, Inputs};
use analogy::Analogy;
use incompressible::IncompressibleLaw;
use methods::Method;

/// The correlation a heating case asks for: the `method` (required), its
/// `incomp_law` (the method's documented default when empty) and `analogy`
/// (Colburn when empty). Shared by `heating.flat_plate` and `heating.glide`.
pub fn correlation_choice(
    inputs: &Inputs<'_>,
) -> Result<(Method, IncompressibleLaw, Analogy), CaseError> {
    fn named<T>(
        inputs: &Inputs<'_>,
        name: &str,
        parse: impl Fn(&str) -> Option<T>,
    ) -> Result<Option<T>, CaseError> {
        match inputs.choice(name) {
            None => Ok(None),
            Some(n) => parse(n)
                .map(Some)
                .ok_or_else(|| CaseError::new(format!("unknown `{name}` `{n}`"))),
        }
    }
    let method = named(inputs, &spec::METHOD.name, Method::from_name)?
        .ok_or_else(|| CaseError::new("missing required value `method`"))?;
    let law = named(inputs, &spec::INCOMP_LAW.name, IncompressibleLaw::from_name)?
        .unwrap_or(method.default_law());
    let analogy =
        named(inputs, &spec::ANALOGY.name, Analogy::from_name)?.unwrap_or(Analogy::Colburn);
    Ok((method, law, analogy))
}

/// Why a heating evaluation failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum HeatingError {
    #[error(transparent)]
    Gas(#[from] GasError),
    #[error(
        "the {law} law is evaluated at Re = {re:e}, outside its range 10 to 1e15 (the transformed Reynolds number F_Rx Re_x)"
    )]
    Reynolds { law: &'static str, re: f64 },
    #[error("{0}")]
    Input(String),
    #[error("{0}")]
    NoConvergence(String),
}

/// The display name of a choice of the heating solvers' `method`,
/// `incomp_law` and `analogy` parameters.
pub fn choice_label(param: &str, choice: &str) -> Option<&'static str> {
    let (names, labels) = match param {
        "method" => (methods::METHOD_NAMES, methods::METHOD_LABELS),
        "incomp_law" => (incompressible::LAW_NAMES, incompressible::LAW_LABELS),
        "analogy" => (analogy::ANALOGY_NAMES, analogy::ANALOGY_LABELS),
        _ => return None,
    };
    names
        .iter()
        .position(|n| *n == choice)
        .and_then(|i| labels.get(i).copied())
}

#[cfg(test)]
mod label_tests {
    #[test]
    fn every_choice_has_a_label() {
        assert_eq!(
            super::methods::METHOD_NAMES.len(),
            super::methods::METHOD_LABELS.len()
        );
        assert_eq!(
            super::incompressible::LAW_NAMES.len(),
            super::incompressible::LAW_LABELS.len()
        );
        assert_eq!(
            super::analogy::ANALOGY_NAMES.len(),
            super::analogy::ANALOGY_LABELS.len()
        );
        assert_eq!(
            super::choice_label("method", "sommer_short"),
            Some("Sommer & Short")
        );
        assert_eq!(super::choice_label("method", "nope"), None);
        assert_eq!(super::choice_label("gas", "perfect"), None);
    }
}
