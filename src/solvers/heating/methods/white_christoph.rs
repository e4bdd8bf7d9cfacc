//! White & Christoph (F. M. White and G. H. Christoph, "A simple theory for the
//! two-dimensional compressible turbulent boundary layer", J. Basic Eng. 94,
//! 1972, 636–642), flat-plate solution as given in White, *Viscous Fluid Flow*
//! (1974), §7-5 and the reference collection §6:
//!
//! c_f ≈ 0.455 / { S² ln²[ (0.06/S) Re_x (μ_e/μ_w) √(T_e/T_w) ] },
//! S = √(T_aw/T_e − 1) / (asin A + asin B), i.e. S² = Fc of Van Driest II.
//!
//! As a generic transformation this is c_f Fc = c_f,inc(F_Rx Re_x) with White's
//! law c_f,inc = 0.455/ln²(0.06 Re) and F_Rx = (μ_e/μ_w) √(T_e/T_w) / S
//! (so F_Rθ = F_Rx Fc). Default law: `white`, which reproduces the published
//! formula exactly — the default "Kármán–Schoenherr for the others"
//! would replace the law inside White & Christoph's own formula, so it is
//! offered as `incomp_law = karman_schoenherr` instead of being the default.
//! Real gas: √(T_e/T_w) → √(h_e/h_w) (temperature ratios → enthalpy ratios).
//! The paper's abstract (ASME) confirms the construction (compressible law of
//! the wall + Crocco energy approximation, integrated in inner variables, with
//! an exact flat-plate solution); the constants are White's (1974).

use super::{Conditions, Correlation, finish, van_driest_ii};
use crate::physics::gas::GasState;
use crate::solvers::heating::HeatingError;
use crate::solvers::heating::analogy::Analogy;
use crate::solvers::heating::incompressible::IncompressibleLaw;

pub fn evaluate(
    c: &Conditions<'_>,
    wall: &GasState,
    law: IncompressibleLaw,
    analogy: Analogy,
) -> Result<Correlation, HeatingError> {
    let hw_he = wall.h / c.edge.h;
    let fc = van_driest_ii::fc(hw_he, c.h_aw / c.edge.h);
    let f_rx = (c.edge.mu / wall.mu) / (hw_he * fc).sqrt();
    finish(c, fc, f_rx * fc, c.edge.pr, law, analogy, None)
}
