//! The parameters and outputs the heating solvers share, declared once:
//! `heating.flat_plate` and `heating.glide` take the same correlation choices
//! and report the same boundary-layer quantities (each solver may say in its
//! own words what an output means for it, keeping the name and unit).

use super::analogy::ANALOGY_NAMES;
use super::incompressible::LAW_NAMES;
use super::methods::METHOD_NAMES;
use crate::solver::{Bound, OutputSpec, ParamKind, ParamSpec, Presence, Range, Value};
use crate::solver::{Choices, Text};
use crate::units::dims;

pub const METHOD: ParamSpec = ParamSpec {
    name: Text::Borrowed("method"),
    kind: ParamKind::Choice(Choices::Static(METHOD_NAMES)),
    presence: Presence::Required,
    range: Range::ANY,
    doc: Text::Borrowed(
        "Turbulent heating method: eckert (reference enthalpy, 1955), sommer_short (T', 1955), van_driest_ii (1956), spalding_chi (1964), white_christoph (1972).",
    ),
};

pub const INCOMP_LAW: ParamSpec = ParamSpec {
    name: Text::Borrowed("incomp_law"),
    kind: ParamKind::Choice(Choices::Static(LAW_NAMES)),
    presence: Presence::Optional,
    range: Range::ANY,
    doc: Text::Borrowed(
        "Incompressible local c_f law: karman_schoenherr, schultz_grunow, spalding (wall-law integration), white. Empty: the method's own (eckert: schultz_grunow; white_christoph: white; others: karman_schoenherr).",
    ),
};

pub const ANALOGY: ParamSpec = ParamSpec {
    name: Text::Borrowed("analogy"),
    kind: ParamKind::Choice(Choices::Static(ANALOGY_NAMES)),
    presence: Presence::Default(Value::choice(ANALOGY_NAMES, "colburn")),
    range: Range::ANY,
    doc: Text::Borrowed(
        "Reynolds-analogy factor s = 2St/c_f: reynolds (1), colburn (Pr^-2/3; Pr at the reference state for eckert/sommer_short, at the edge otherwise), von_karman.",
    ),
};

/// Surface emissivity of a radiation-equilibrium wall (optional: each solver
/// says whether it has a default).
pub const EMISSIVITY: ParamSpec = ParamSpec {
    name: Text::Borrowed("emissivity"),
    kind: ParamKind::Number(&dims::DIMENSIONLESS),
    presence: Presence::Optional,
    range: Range {
        min: Bound::Exclusive(0.0),
        max: Bound::Inclusive(1.0),
    },
    doc: Text::Borrowed(
        "Surface emissivity: solve radiation equilibrium q_conv(T_w) = eps sigma T_w^4 for T_w.",
    ),
};

pub const CF: OutputSpec = OutputSpec {
    name: Text::Borrowed("cf"),
    unit: Text::Borrowed("-"),
    doc: Text::Borrowed("Local skin friction tau_w/(rho_e u_e^2/2)."),
};

pub const ST: OutputSpec = OutputSpec {
    name: Text::Borrowed("St"),
    unit: Text::Borrowed("-"),
    doc: Text::Borrowed("Stanton number q_w/(rho_e u_e (h_aw - h_w))."),
};

pub const T_AW: OutputSpec = OutputSpec {
    name: Text::Borrowed("T_aw"),
    unit: Text::Borrowed("K"),
    doc: Text::Borrowed("Adiabatic-wall (recovery) temperature."),
};

pub const U_E: OutputSpec = OutputSpec {
    name: Text::Borrowed("u_e"),
    unit: Text::Borrowed("m/s"),
    doc: Text::Borrowed("Edge velocity M_e a_e."),
};

pub const RHO_E: OutputSpec = OutputSpec {
    name: Text::Borrowed("rho_e"),
    unit: Text::Borrowed("kg/m^3"),
    doc: Text::Borrowed("Edge density."),
};
