//! The turbulent flat-plate methods, one file each, behind one signature:
//! [`Method::evaluate`] maps the edge state, the wall state and the chosen
//! incompressible law and Reynolds analogy to c_f, St and the transformation
//! functions.
//!
//! Every method is written as the generic transformation
//! c_f Fc = c_f,inc(F_Rx Re_x), F_Rx = F_Rθ / Fc (reference collection §0),
//! and in enthalpies: temperature ratios become enthalpy ratios, and reference
//! states are evaluated through [`GasModel::state_ph`] at the edge pressure. For
//! the perfect gas this is exactly the published temperature form; a real gas
//! plugs in through the [`GasModel`] without touching these files.

pub mod eckert;
pub mod sommer_short;
pub mod spalding_chi;
pub mod van_driest_ii;
pub mod white_christoph;

use super::HeatingError;
use super::analogy::Analogy;
use super::incompressible::IncompressibleLaw;
use crate::physics::gas::{GasModel, GasState};

/// The flow a method sees at one station.
#[derive(Debug, Clone, Copy)]
pub struct Conditions<'g> {
    pub gas: &'g dyn GasModel,
    /// Boundary-layer edge state.
    pub edge: GasState,
    /// Edge velocity [m/s].
    pub u_e: f64,
    /// Adiabatic-wall (recovery) enthalpy h_e + r u_e²/2 [J/kg].
    pub h_aw: f64,
    /// Edge Reynolds number ρ_e u_e x / μ_e, x from the virtual origin.
    pub re_x: f64,
}

impl Conditions<'_> {
    /// Edge Mach number u_e / a_e.
    pub fn mach(&self) -> f64 {
        self.u_e / self.edge.a
    }
}

/// What a method returns at one wall state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Correlation {
    /// Skin friction τ_w / (½ ρ_e u_e²).
    pub cf: f64,
    /// Incompressible-equivalent c_f,inc(F_Rx Re_x) = c_f Fc.
    pub cf_inc: f64,
    /// Stanton number q_w / (ρ_e u_e (h_aw − h_w)).
    pub st: f64,
    /// Reynolds-analogy factor s = 2 St / c_f.
    pub s: f64,
    pub fc: f64,
    pub f_rx: f64,
    pub f_rth: f64,
    /// The reference state (reference-temperature methods only).
    pub reference: Option<GasState>,
}

/// The methods, by their matrix names.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    Eckert,
    SommerShort,
    VanDriestII,
    SpaldingChi,
    WhiteChristoph,
}

/// Matrix names, in the order of [`Method::ALL`].
pub const METHOD_NAMES: &[&str] = &[
    "eckert",
    "sommer_short",
    "van_driest_ii",
    "spalding_chi",
    "white_christoph",
];

/// Display names (authors as the heating Note cites them), in the order of
/// [`METHOD_NAMES`].
pub const METHOD_LABELS: &[&str] = &[
    "Eckert",
    "Sommer & Short",
    "Van Driest II",
    "Spalding & Chi",
    "White & Christoph",
];

impl Method {
    pub const ALL: [Method; 5] = [
        Method::Eckert,
        Method::SommerShort,
        Method::VanDriestII,
        Method::SpaldingChi,
        Method::WhiteChristoph,
    ];

    pub fn name(self) -> &'static str {
        METHOD_NAMES[self as usize]
    }

    pub fn from_name(name: &str) -> Option<Self> {
        METHOD_NAMES
            .iter()
            .position(|n| n.eq_ignore_ascii_case(name))
            .map(|i| Self::ALL[i])
    }

    /// The incompressible law a method uses when `incomp_law` is left empty:
    /// Eckert — Schultz-Grunow (the law of Eckert 1955); White & Christoph —
    /// White's 0.455/ln²(0.06 Re) (the law inside their published formula, see
    /// [`white_christoph`]); the others — Kármán–Schoenherr.
    pub fn default_law(self) -> IncompressibleLaw {
        match self {
            Method::Eckert => IncompressibleLaw::SchultzGrunow,
            Method::WhiteChristoph => IncompressibleLaw::White,
            _ => IncompressibleLaw::KarmanSchoenherr,
        }
    }

    /// Whether the method defines a reference temperature (T*, T′).
    pub fn has_reference_state(self) -> bool {
        matches!(self, Method::Eckert | Method::SommerShort)
    }

    /// c_f, St and the transformation functions at wall state `wall`.
    pub fn evaluate(
        self,
        c: &Conditions<'_>,
        wall: &GasState,
        law: IncompressibleLaw,
        analogy: Analogy,
    ) -> Result<Correlation, HeatingError> {
        match self {
            Method::Eckert => eckert::evaluate(c, wall, law, analogy),
            Method::SommerShort => sommer_short::evaluate(c, wall, law, analogy),
            Method::VanDriestII => van_driest_ii::evaluate(c, wall, law, analogy),
            Method::SpaldingChi => spalding_chi::evaluate(c, wall, law, analogy),
            Method::WhiteChristoph => white_christoph::evaluate(c, wall, law, analogy),
        }
    }
}

/// The common tail of every method: c_f,inc = law(F_Rx Re_x), c_f = c_f,inc/Fc,
/// s = analogy(Pr, c_f,inc), St = s c_f / 2.
pub(crate) fn finish(
    c: &Conditions<'_>,
    fc: f64,
    f_rth: f64,
    pr: f64,
    law: IncompressibleLaw,
    analogy: Analogy,
    reference: Option<GasState>,
) -> Result<Correlation, HeatingError> {
    let f_rx = f_rth / fc;
    if !(fc.is_finite() && fc > 0.0 && f_rx.is_finite() && f_rx > 0.0) {
        return Err(HeatingError::NoConvergence(format!(
            "transformation functions are not finite (Fc = {fc}, F_Rx = {f_rx})"
        )));
    }
    let cf_inc = law.cf(f_rx * c.re_x)?;
    let cf = cf_inc / fc;
    let s = analogy.factor(pr, cf_inc);
    Ok(Correlation {
        cf,
        cf_inc,
        st: 0.5 * s * cf,
        s,
        fc,
        f_rx,
        f_rth,
        reference,
    })
}

/// The state at edge pressure and reference enthalpy `h_ref`.
pub(crate) fn reference_state(c: &Conditions<'_>, h_ref: f64) -> Result<GasState, HeatingError> {
    Ok(c.gas.state_ph(c.edge.p, h_ref)?)
}
