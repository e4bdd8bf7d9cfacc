//! Units of measure: parsing unit text from matrix headers and converting to and
//! from SI. This is the only module that knows conversion factors.
//!
//! # Dimensions
//!
//! A [`Dimension`] is a vector of integer exponents of five base quantities:
//! length, mass, time, temperature and **angle**. Angle is a base of its own
//! (unlike in SI, where the radian is dimensionless) so that a `deg` or `rad`
//! column can never be mistaken for a plain number, and a dimensionless column
//! never silently accepts `deg`. [`dims`] lists the dimensions casebook knows;
//! [`dims::all`] returns all of them.
//!
//! # Grammar
//!
//! A unit is an *expression* of atoms (`m`, `lbf`, `Btu`, ...; see the table
//! below), written as engineers write them in a header:
//!
//! ```text
//! unit     := "-"                      (the whole text: dimensionless)
//!           | quotient
//! quotient := product ( "/" product )*
//! product  := power ( [ "*" | "·" | "⋅" | "×" ] power )*   (no operator = juxtaposition)
//! power    := primary [ "^" ["+"|"-"|"−"] DIGITS | SUPERSCRIPTS ]
//! primary  := ATOM | "1" | "(" quotient ")"
//! ```
//!
//! * Superscript exponents `²`, `³`, `⁻¹`, `⁴`, ... are the same as `^2`,
//!   `^3`, `^-1`, `^4`. Exponents are integers.
//! * The only number allowed as a factor is `1`, as in `1/K`.
//! * Whitespace only separates tokens; `m²K` and `m² K` are the same.
//!
//! ## Precedence
//!
//! **Every multiplication binds tighter than `/`**, whether it is written as
//! juxtaposition (a space), `*` or `·`; a chain of `/` is left-associative, so
//! everything after one `/` up to the next `/` (or closing parenthesis) is the
//! denominator:
//!
//! | written              | means                   |
//! |----------------------|-------------------------|
//! | `W/m^2 K`            | W / (m²·K)              |
//! | `W/m·K`, `W/m*K`     | W / (m·K)               |
//! | `J/kg K`             | J / (kg·K)              |
//! | `Btu/hr/ft^2`        | (Btu/hr) / ft² = Btu/(hr·ft²) |
//! | `kg m/s^2`           | (kg·m) / s²             |
//! | `m/s/s`              | m / s²                  |
//!
//! This is how textbooks write compound units (`W/m·K` for conductivity), so
//! `*` and `·` deliberately do *not* follow the programming-language rule
//! `a/b*c = (a/b)*c`. Parenthesise when in doubt: `Btu/(hr ft² °R)`.
//!
//! # Temperature
//!
//! A *lone* absolute temperature unit — the whole expression is exactly one of
//! `K`, `degC`, `°C`, `degF`, `°F`, `degR`, `°R` (parentheses allowed) — is
//! affine: `si = v·scale + offset`, e.g. `°F`: `K = (v + 459.67)·5/9`. Inside a
//! compound expression (`Btu/(lb degR)`, `1/degF`, `degC^2`) a temperature atom
//! is an interval: `K` and `°C` scale by 1, `°F` and `°R` by 5/9, no offset.
//! [`conversion`] into a temperature-*difference* dimension
//! ([`dims::TEMPERATURE_DIFFERENCE`], `absolute_temperature == false`) also
//! treats a lone `degF` as the interval 5/9 with offset 0.
//!
//! The bare letters `C` and `F` are **not** accepted (they are coulomb and
//! farad in SI, and too easy to mistype); neither is `deg C`.
//!
//! # Atoms and where their factors come from
//!
//! All factors are exact by definition (no measured constants):
//!
//! * SI units and decimal prefixes, and `bar`, `atm`, `torr`, `cal` (IT):
//!   NIST SP 811 (2008), Appendix B.
//! * `in` = 0.0254 m, `ft` = 0.3048 m, `lb` = 0.453 592 37 kg: the 1959
//!   international yard and pound agreement; `mi` = 5280 ft = 1609.344 m.
//! * `nmi` = 1852 m (international nautical mile, 1929); `kn` = `kt` = `knot`
//!   = 1 nmi/hr.
//! * `lbf` = lb × g₀ with standard gravity g₀ = 9.806 65 m/s² (3rd CGPM,
//!   1901); `slug` = lbf·s²/ft; `psi` = lbf/in²; `psf` = lbf/ft².
//! * `Btu` is the International Table Btu, 1055.055 852 62 J (exact; NIST
//!   SP 811 B.8); `cal` is the IT calorie, 4.1868 J.
//! * `degR` = 5/9 K (Rankine interval); 0 °F = 459.67 °R; 0 °C = 273.15 K.
//! * `deg` = `°` = π/180 rad.
//!
//! Prefixes are not parsed generally; each prefixed unit (`kPa`, `mm`, ...) is
//! its own atom, which keeps `min`, `mi`, `ms`, `nmi` unambiguous.
//!
//! # Examples
//!
//! ```
//! use casebook::units::{conversion, dims};
//! let c = conversion("Btu/(hr ft^2)", &dims::HEAT_FLUX).unwrap();
//! assert!((c.to_si(1.0) - 3.154_591).abs() < 1e-6);
//! let t = conversion("degF", &dims::TEMPERATURE).unwrap();
//! assert!((t.to_si(32.0) - 273.15).abs() < 1e-12);
//! ```

/// A physical dimension as exponents of (length, mass, time, temperature, angle).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dimension {
    /// Human name used in messages, e.g. `"pressure"`.
    pub name: &'static str,
    /// Exponents of L, M, T, Θ, angle.
    pub exps: [i8; 5],
    /// True for absolute temperature, where a lone °C/°F unit is affine.
    pub absolute_temperature: bool,
    /// The SI unit symbol, e.g. `"Pa"`.
    pub si_unit: &'static str,
    /// What a header without a unit means: SI, except angles (`deg`).
    pub default_unit: &'static str,
    /// A list of commonly used units, shown when a unit is not accepted.
    pub common_units: &'static [&'static str],
}

/// `si = value * scale + offset`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Conversion {
    pub scale: f64,
    pub offset: f64,
}

impl Conversion {
    pub const IDENTITY: Conversion = Conversion {
        scale: 1.0,
        offset: 0.0,
    };
    pub fn to_si(self, v: f64) -> f64 {
        v * self.scale + self.offset
    }
    pub fn from_si(self, si: f64) -> f64 {
        (si - self.offset) / self.scale
    }
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum UnitError {
    /// An atom is not known. `unit` is the unknown atom itself (e.g. `ftt` in
    /// `Btu/(hr ftt^2)`), which is the whole text when the unit is one atom.
    #[error("unknown unit `{unit}`; accepted units for {dimension}: {}", accepted.join(", "))]
    Unknown {
        unit: String,
        dimension: &'static str,
        accepted: Vec<&'static str>,
        /// The known unit nearest to `unit` ([`crate::suggest`]), for the help line.
        suggestion: Option<&'static str>,
    },
    #[error("unit `{unit}` measures {found}, but this column needs {expected}; accepted: {}", accepted.join(", "))]
    WrongDimension {
        unit: String,
        found: String,
        expected: &'static str,
        accepted: Vec<&'static str>,
    },
    #[error("cannot read unit `{unit}`: {reason}")]
    Syntax { unit: String, reason: String },
}

impl UnitError {
    /// `"did you mean `ft`? "` when an unknown unit is near a known one,
    /// else nothing: the start of a help line.
    pub fn did_you_mean(&self) -> String {
        match self {
            UnitError::Unknown {
                suggestion: Some(s),
                ..
            } => format!("did you mean `{s}`? "),
            _ => String::new(),
        }
    }
}

mod atoms;
mod conversion;
mod dimensions;
mod grammar;

pub use atoms::Family;
pub use atoms::{BTU, FOOT, HOUR, INCH, MINUTE, POUND, RANKINE, atom_symbols};
pub use conversion::{conversion, parse};
pub use dimensions::{describe, dims, format_exps, si_symbol};

/// The unit system a unit text is written in: US customary when its atoms
/// are US customary or neutral (`lbf/ft^2`, `ft/s`, `Btu/(hr ft² °R)`),
/// metric when they are metric or neutral (`kg/m^3`, `W/(m K)`), neutral when
/// every atom is (`s`, `deg`, `-`), and metric for a mix (`lbf/m`): a mixed
/// unit is not US customary. `None` for text that is not a unit.
pub fn family(unit: &str) -> Option<Family> {
    let unit = unit.trim();
    if unit == "-" || unit.is_empty() {
        return Some(Family::Neutral);
    }
    parse(unit).ok()?;
    let tokens = grammar::lex(unit).ok()?;
    let (mut us, mut metric) = (false, false);
    for t in &tokens {
        if let grammar::Tok::Atom(symbol) = t {
            match atoms::family_of_symbol(symbol) {
                Family::UsCustomary => us = true,
                Family::Metric => metric = true,
                Family::Neutral => {}
            }
        }
    }
    Some(match (us, metric) {
        (true, false) => Family::UsCustomary,
        (false, false) => Family::Neutral,
        _ => Family::Metric,
    })
}

/// A preset for `run --units`: which unit system the pages use where no
/// directive chooses.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum UnitSystem {
    /// Per matrix, from the units its header wrote ([`UnitSystem::auto`]):
    /// input columns in their header's unit, outputs in [`UnitSystem::Us`]
    /// when every unit written is US customary, else [`UnitSystem::Si`].
    #[default]
    Auto,
    /// Each column's reporting unit (SI; degrees for angles).
    Si,
    /// US customary units for every dimension that has one (see `report::display`).
    Us,
}

impl UnitSystem {
    pub fn as_str(self) -> &'static str {
        match self {
            UnitSystem::Auto => "auto",
            UnitSystem::Si => "si",
            UnitSystem::Us => "us",
        }
    }

    /// The system `auto` chooses for a header whose written units are
    /// `written`: [`UnitSystem::Us`] when at least one is US customary and
    /// none is metric (neutral units such as `s`, `deg` and `-` do not vote),
    /// else [`UnitSystem::Si`] — also for a header that writes no unit, or
    /// only neutral ones, since SI is what the pages showed before `auto`.
    pub fn auto<'u>(written: impl IntoIterator<Item = &'u str>) -> UnitSystem {
        let (mut us, mut metric) = (false, false);
        for unit in written {
            match family(unit) {
                Some(Family::UsCustomary) => us = true,
                Some(Family::Metric) | None => metric = true,
                Some(Family::Neutral) => {}
            }
        }
        if us && !metric {
            UnitSystem::Us
        } else {
            UnitSystem::Si
        }
    }
}

impl std::str::FromStr for UnitSystem {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "auto" => Ok(UnitSystem::Auto),
            "si" => Ok(UnitSystem::Si),
            "us" => Ok(UnitSystem::Us),
            other => Err(format!(
                "unknown unit system `{other}`; accepted: auto, si, us"
            )),
        }
    }
}

#[cfg(test)]
mod tests;
