//! The Notes' claims as a table: one row per claim, with where the Note
//! makes it, its words, how it is checked, the solver and outputs it reads,
//! and the evaluator that checks it. A family's evaluator checks its rows
//! together (they share one pass over the cases) and takes each claim's text
//! from here; tests check that every row is evaluated, in table order, and
//! names a registered solver and outputs that solver declares.

use super::Claim;
use crate::batch::MatrixResults;

/// One claim of the Notes.
#[derive(Debug, Clone, Copy)]
pub struct Row {
    /// Stable id, e.g. `parachute.M_between_1_and_2`.
    pub id: &'static str,
    /// Where the claim is made (Note, equation or figure).
    pub source: &'static str,
    /// The claim in the Note's words.
    pub statement: &'static str,
    /// How it is checked (criterion and tolerance).
    pub check: &'static str,
    /// The solver whose cases it reads.
    pub solver: &'static str,
    /// The outputs (or series) of that solver it reads.
    pub outputs: &'static [&'static str],
    /// The family evaluator that checks this row (with its siblings).
    pub evaluator: Evaluator,
}

/// A family's evaluator: its claims over a run's results.
pub type Evaluator = fn(&[&MatrixResults]) -> Vec<Claim>;

/// A claim's id, statement and check, as an evaluator uses them.
pub type Text = (&'static str, &'static str, &'static str);

const PARACHUTE: &str = "Parachute Note, Analysis and Results (Fig. 2)";
const BOOM: &str =
    "Erratum, \"Solar Deflection of Thin-Walled Cylindrical, Extendible Structures\"";
const TWO_BODY: &str = "Parachute Note, Analysis and Results (Eq. 4, Fig. 3)";
const GLIDE: &str = "Heating Note, Fig. 2 and text";

/// Every claim, in the order the report lists them.
pub static TABLE: &[Row] = &[
    Row {
        id: "parachute.M_between_1_and_2",
        source: PARACHUTE,
        statement: "M varies between 1 and 2.",
        check: "1 ≤ M ≤ 2 for every parachute.linear case (no tolerance: M is computed to ~1e-12)",
        solver: "parachute.linear",
        outputs: &["M"],
        evaluator: super::parachute::evaluate,
    },
    Row {
        id: "parachute.M_decreases_with_tf_T",
        source: PARACHUTE,
        statement: "M is generally decreasing with increasing t_f/T.",
        check: "per matrix and n with ≥ 10 cases: Kendall's τ between t_f/T and M ≤ −0.5 (a clear downward trend; n = 1 has bumps where sin(π t_f/T) = 0)",
        solver: "parachute.linear",
        outputs: &["M"],
        evaluator: super::parachute::evaluate,
    },
    Row {
        id: "parachute.t_max_near_tf_plus_T_over_4",
        source: PARACHUTE,
        statement: "M occurs shortly after full inflation (at approximately t_f + T/4).",
        check: "for t_f/T > 2 and n > 1: |(t_max − t_f)/T − 1/4| ≤ 0.05 (i.e. within T/20)",
        solver: "parachute.linear",
        outputs: &["dt_T", "t_max_tf"],
        evaluator: super::parachute::evaluate,
    },
    Row {
        id: "parachute.t_max_n1",
        source: PARACHUTE,
        statement: "(the same statement, for n = 1)",
        check: "informational: for n = 1 the post-inflation response is (sin ω(t−t_f) − sin ωt)/(ω t_f), whose peak phase depends on t_f/T",
        solver: "parachute.linear",
        outputs: &["dt_T", "t_max_tf"],
        evaluator: super::parachute::evaluate,
    },
    Row {
        id: "parachute.M_approx_large_tf_T",
        source: PARACHUTE,
        statement: "For t_f/T > 2 and n > 1, M varies approximately as 1 + nT/(2π t_f).",
        check: "for t_f/T > 2 and n > 1: |M_approx − M|/M ≤ 1 %",
        solver: "parachute.linear",
        outputs: &["M", "M_approx", "approx_err"],
        evaluator: super::parachute::evaluate,
    },
    Row {
        id: "boom.erratum_sigma_Tav4",
        source: BOOM,
        statement: "σT_av⁴ = 233.43 (Btu/(hr ft²)) in the corrected example.",
        check: "|σT_av⁴ − 233.43| ≤ 0.005 Btu/(hr ft²) (the printed value's last digit) for each σ option",
        solver: "boom.solar",
        outputs: &["T_av"],
        evaluator: super::boom::evaluate,
    },
    Row {
        id: "boom.erratum_sigma_Tav3",
        source: BOOM,
        statement: "σT_av³ = 0.384 (Btu/(hr ft² °R)) in the corrected example.",
        check: "|σT_av³ − 0.384| ≤ 0.0005 Btu/(hr ft² °R) (the printed value's last digit) for each σ option",
        solver: "boom.solar",
        outputs: &["T_av"],
        evaluator: super::boom::evaluate,
    },
    Row {
        id: "boom.erratum_T_av",
        source: BOOM,
        statement: "T_av of the example (not printed in the erratum; ≈ 607.5 °R in the project notes).",
        check: "reported for information: T_av in °R per σ option",
        solver: "boom.solar",
        outputs: &["T_av"],
        evaluator: super::boom::evaluate,
    },
    Row {
        id: "parachute.two_body.opening_load_amplified",
        source: TWO_BODY,
        statement: "Note for both cases that the opening load is amplified, as predicted by the earlier analysis.",
        check: "every case of every Fig. 3 group: E_max > 1 (peak line force above the steady load q_s CdS_o)",
        solver: "parachute.two_body",
        outputs: &["E_history", "E_max"],
        evaluator: super::two_body::evaluate,
    },
    Row {
        id: "parachute.two_body.less_damping_at_altitude",
        source: TWO_BODY,
        statement: "The load oscillation following full inflation for the higher altitude case has less damping than the lower altitude case.",
        check: "per Fig. 3 group, ordered by falling density: the measured logarithmic decrement strictly decreases (every case must have one)",
        solver: "parachute.two_body",
        outputs: &["E_history", "log_decrement"],
        evaluator: super::two_body::evaluate,
    },
    Row {
        id: "parachute.two_body.low_altitude_dies_out",
        source: TWO_BODY,
        statement: "For parachute tests at lower altitudes, the elastic system will have high damping, and load oscillation due to suspension line elasticity would not be expected.",
        check: "cases of Fig. 3 groups at or below 10,000 ft: amplitude below 5 % of the first cycle within 3 cycles, i.e. measured decrement ≥ ln(20)/3 ≈ 1.0 per period",
        solver: "parachute.two_body",
        outputs: &["E_history", "log_decrement"],
        evaluator: super::two_body::evaluate,
    },
    Row {
        id: "parachute.two_body.noteworthy_above_80kft",
        source: TWO_BODY,
        statement: "This altitude or density effect can be noteworthy above about 80,000 ft.",
        check: "informational: how slowly the oscillation decays at and above 80,000 ft (cycles to halve its amplitude, ln 2/decrement); 'noteworthy' has no threshold in the Note",
        solver: "parachute.two_body",
        outputs: &["log_decrement"],
        evaluator: super::two_body::evaluate,
    },
    Row {
        id: "heating.spalding_chi_nearly_lowest",
        source: GLIDE,
        statement: "Spalding and Chi's correlation gives nearly the lowest peak temperature estimates.",
        check: "at every angle of attack with ≥ 3 methods, spalding_chi's T_peak is the lowest or second lowest",
        solver: "heating.glide",
        outputs: &["T_peak"],
        evaluator: super::glide::evaluate,
    },
    Row {
        id: "heating.spread_exceeds_200F",
        source: GLIDE,
        statement: "The difference between the lowest and highest predictions can be greater than 200 °F.",
        check: "max over α of (highest − lowest T_peak) > 200 °F (temperatures are converged to < 0.01 °F)",
        solver: "heating.glide",
        outputs: &["T_peak"],
        evaluator: super::glide::evaluate,
    },
    Row {
        id: "heating.v_peak_near_17500fps",
        source: GLIDE,
        statement: "The flight velocity for peak heating in fully turbulent flow is essentially constant at about 17,500 fps.",
        check: "every heating.glide case in equilibrium air (the Note's gas; perfect-gas rows are a model comparison) has a band of speeds within band_dT (default 10 °F) of its peak temperature, [V_band_lo, V_band_hi], that overlaps 17,500 ft/s ± 10 % (15,750–19,250 ft/s); the argmax V_peak alone wanders where two humps of T_w(V) nearly tie",
        solver: "heating.glide",
        outputs: &["V_peak"],
        evaluator: super::glide::evaluate,
    },
    Row {
        id: "heating.altitude_increases_with_alpha",
        source: GLIDE,
        statement: "The altitude of peak heating increases with increasing angle of attack.",
        check: "per matrix, method and gas, altitude_peak (at the argmax V_peak): pass if it rises at ≥ 90 % of consecutive α steps and from the lowest to the highest α; differs if it rises overall but falls over a sub-range (listed); fail if it does not rise overall",
        solver: "heating.glide",
        outputs: &["altitude_peak"],
        evaluator: super::glide::evaluate,
    },
    Row {
        id: "heating.altitude_increases_with_alpha_at_V_ref",
        source: GLIDE,
        statement: "The altitude of peak heating increases with increasing angle of attack.",
        check: "the same test on altitude_at_V_ref (the glide altitude at the reference speed, default 17,500 ft/s, where the Note places peak heating)",
        solver: "heating.glide",
        outputs: &["altitude_at_V_ref"],
        evaluator: super::glide::evaluate,
    },
    Row {
        id: "heating.corr3d_below_13pct_at_50",
        source: GLIDE,
        statement: "The 3-D correction increases nearly linearly with angle of attack and amounts to an increase in heating of less than 13 % at 50°.",
        check: "information only: the correction is an input (corr3d_at_50 · α/50°, default 0.13, the Note's bound), not a prediction; the detail shows the value applied at 50°",
        solver: "heating.glide",
        outputs: &["corr3d"],
        evaluator: super::glide::evaluate,
    },
];

/// The row of claim `id`; an id without a row is a bug in an evaluator.
pub fn row(id: &str) -> &'static Row {
    TABLE
        .iter()
        .find(|r| r.id == id)
        .unwrap_or_else(|| panic!("claim `{id}` has no row in claims::table"))
}

/// The id, statement and check of claim `id`.
pub fn text(id: &str) -> Text {
    let r = row(id);
    (r.id, r.statement, r.check)
}

/// Where claim `id` is made.
pub fn source(id: &str) -> &'static str {
    row(id).source
}
