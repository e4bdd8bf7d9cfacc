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

use std::f64::consts::PI;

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

pub mod dims {
    //! The dimensions casebook knows. The default unit of each is its SI unit,
    //! except [`ANGLE`], whose default is `deg`. Every `common_units` entry
    //! parses to its dimension (tested).
    use super::Dimension;

    /// A non-temperature dimension whose default unit is its SI unit.
    const fn si(
        name: &'static str,
        exps: [i8; 5],
        si_unit: &'static str,
        common_units: &'static [&'static str],
    ) -> Dimension {
        Dimension {
            name,
            exps,
            absolute_temperature: false,
            si_unit,
            default_unit: si_unit,
            common_units,
        }
    }

    const TEMPERATURE_UNITS: &[&str] = &["K", "degC", "°C", "degF", "°F", "degR", "°R"];

    pub const DIMENSIONLESS: Dimension = si(
        "dimensionless quantity",
        [0, 0, 0, 0, 0],
        "-",
        &["-", "1", "%", "ppm"],
    );
    pub const LENGTH: Dimension = si(
        "length",
        [1, 0, 0, 0, 0],
        "m",
        &["m", "cm", "mm", "km", "in", "ft", "mi", "nmi"],
    );
    pub const MASS: Dimension = si(
        "mass",
        [0, 1, 0, 0, 0],
        "kg",
        &["kg", "g", "lb", "lbm", "slug"],
    );
    pub const TIME: Dimension = si("time", [0, 0, 1, 0, 0], "s", &["s", "ms", "min", "hr", "h"]);
    pub const FORCE: Dimension = si("force", [1, 1, -2, 0, 0], "N", &["N", "kN", "lbf"]);
    pub const PRESSURE: Dimension = si(
        "pressure",
        [-1, 1, -2, 0, 0],
        "Pa",
        &[
            "Pa", "kPa", "MPa", "GPa", "bar", "atm", "psi", "psf", "torr",
        ],
    );
    /// Absolute temperature: a lone `degC`/`degF` is affine.
    pub const TEMPERATURE: Dimension = Dimension {
        name: "temperature",
        exps: [0, 0, 0, 1, 0],
        absolute_temperature: true,
        si_unit: "K",
        default_unit: "K",
        common_units: TEMPERATURE_UNITS,
    };
    /// A temperature interval: `degF` means 5/9 K, never an offset.
    pub const TEMPERATURE_DIFFERENCE: Dimension = si(
        "temperature difference",
        [0, 0, 0, 1, 0],
        "K",
        TEMPERATURE_UNITS,
    );
    pub const VELOCITY: Dimension = si(
        "velocity",
        [1, 0, -1, 0, 0],
        "m/s",
        &["m/s", "km/s", "ft/s", "fps", "kn", "mph"],
    );
    pub const ACCELERATION: Dimension = si(
        "acceleration",
        [1, 0, -2, 0, 0],
        "m/s^2",
        &["m/s^2", "ft/s^2"],
    );
    pub const DENSITY: Dimension = si(
        "density",
        [-3, 1, 0, 0, 0],
        "kg/m^3",
        &["kg/m^3", "g/cm^3", "slug/ft^3", "lb/ft^3"],
    );
    /// Angle; a header without a unit means degrees.
    pub const ANGLE: Dimension = Dimension {
        name: "angle",
        exps: [0, 0, 0, 0, 1],
        absolute_temperature: false,
        si_unit: "rad",
        default_unit: "deg",
        common_units: &["deg", "°", "rad"],
    };
    pub const ANGULAR_RATE: Dimension = si(
        "angular rate",
        [0, 0, -1, 0, 1],
        "rad/s",
        &["rad/s", "deg/s"],
    );
    pub const FREQUENCY: Dimension = si("frequency", [0, 0, -1, 0, 0], "Hz", &["Hz", "1/s"]);
    pub const AREA: Dimension = si(
        "area",
        [2, 0, 0, 0, 0],
        "m^2",
        &["m^2", "cm^2", "mm^2", "ft^2", "in^2"],
    );
    pub const VOLUME: Dimension = si(
        "volume",
        [3, 0, 0, 0, 0],
        "m^3",
        &["m^3", "cm^3", "ft^3", "in^3"],
    );
    pub const SPRING_RATE: Dimension = si(
        "spring rate",
        [0, 1, -2, 0, 0],
        "N/m",
        &["N/m", "kN/m", "lbf/ft", "lbf/in"],
    );
    pub const HEAT_FLUX: Dimension = si(
        "heat flux",
        [0, 1, -3, 0, 0],
        "W/m^2",
        &["W/m^2", "kW/m^2", "W/cm^2", "Btu/(hr ft^2)", "Btu/(s ft^2)"],
    );
    pub const HEAT_TRANSFER_COEFFICIENT: Dimension = si(
        "heat transfer coefficient",
        [0, 1, -3, -1, 0],
        "W/(m^2 K)",
        &["W/(m^2 K)", "kW/(m^2 K)", "Btu/(hr ft^2 degR)"],
    );
    pub const CONDUCTIVITY: Dimension = si(
        "thermal conductivity",
        [1, 1, -3, -1, 0],
        "W/(m K)",
        &["W/(m K)", "Btu/(hr ft degR)"],
    );
    pub const SPECIFIC_ENTHALPY: Dimension = si(
        "specific enthalpy",
        [2, 0, -2, 0, 0],
        "J/kg",
        &["J/kg", "kJ/kg", "MJ/kg", "Btu/lb", "ft^2/s^2"],
    );
    pub const SPECIFIC_HEAT: Dimension = si(
        "specific heat",
        [2, 0, -2, -1, 0],
        "J/(kg K)",
        &["J/(kg K)", "kJ/(kg K)", "Btu/(lb degR)"],
    );
    pub const VISCOSITY: Dimension = si(
        "dynamic viscosity",
        [-1, 1, -1, 0, 0],
        "Pa s",
        &["Pa s", "kg/(m s)", "lb/(ft s)", "slug/(ft s)"],
    );
    pub const CURVATURE: Dimension = si("curvature", [-1, 0, 0, 0, 0], "1/m", &["1/m", "1/ft"]);
    pub const THERMAL_EXPANSION: Dimension = si(
        "thermal expansion coefficient",
        [0, 0, 0, -1, 0],
        "1/K",
        &["1/K", "1/degC", "1/degF", "1/degR", "ppm/K"],
    );
    pub const ENERGY: Dimension = si(
        "energy",
        [2, 1, -2, 0, 0],
        "J",
        &["J", "kJ", "MJ", "Btu", "cal", "kcal", "ft lbf"],
    );
    pub const POWER: Dimension = si(
        "power",
        [2, 1, -3, 0, 0],
        "W",
        &["W", "kW", "MW", "Btu/hr", "Btu/s"],
    );
    pub const MASS_FLOW: Dimension = si(
        "mass flow rate",
        [0, 1, -1, 0, 0],
        "kg/s",
        &["kg/s", "lb/s", "slug/s"],
    );

    /// Every dimension above. When two share exponents (temperature and
    /// temperature difference) the first is the one named in messages.
    static ALL: &[&Dimension] = &[
        &DIMENSIONLESS,
        &LENGTH,
        &MASS,
        &TIME,
        &FORCE,
        &PRESSURE,
        &TEMPERATURE,
        &TEMPERATURE_DIFFERENCE,
        &VELOCITY,
        &ACCELERATION,
        &DENSITY,
        &ANGLE,
        &ANGULAR_RATE,
        &FREQUENCY,
        &AREA,
        &VOLUME,
        &SPRING_RATE,
        &HEAT_FLUX,
        &HEAT_TRANSFER_COEFFICIENT,
        &CONDUCTIVITY,
        &SPECIFIC_ENTHALPY,
        &SPECIFIC_HEAT,
        &VISCOSITY,
        &CURVATURE,
        &THERMAL_EXPANSION,
        &ENERGY,
        &POWER,
        &MASS_FLOW,
    ];

    /// All known dimensions, in a fixed order.
    pub fn all() -> &'static [&'static Dimension] {
        ALL
    }

    /// The first known dimension with these exponents, if any.
    pub fn by_exps(exps: [i8; 5]) -> Option<&'static Dimension> {
        ALL.iter().copied().find(|d| d.exps == exps)
    }
}

// ---------------------------------------------------------------------------
// Exact definitions (see the module doc for sources).

/// International inch (1959 agreement).
pub const INCH: f64 = 0.0254;
/// International foot = 12 in (1959 agreement).
pub const FOOT: f64 = 0.3048;
/// Statute mile = 5280 ft.
const MILE: f64 = 1609.344;
/// International nautical mile.
const NAUTICAL_MILE: f64 = 1852.0;
/// International avoirdupois pound (1959 agreement).
pub const POUND: f64 = 0.453_592_37;
/// Standard acceleration of gravity (3rd CGPM, 1901).
const G0: f64 = 9.806_65;
/// Pound-force = lb × g₀.
const POUND_FORCE: f64 = POUND * G0;
/// Slug = lbf·s²/ft.
const SLUG: f64 = POUND_FORCE / FOOT;
pub const MINUTE: f64 = 60.0;
pub const HOUR: f64 = 3600.0;
/// International Table Btu (NIST SP 811 B.8), exact.
pub const BTU: f64 = 1_055.055_852_62;
/// International Table calorie.
const CALORIE: f64 = 4.1868;
/// Standard atmosphere (NIST SP 811), exact.
const ATMOSPHERE: f64 = 101_325.0;
/// One degree Rankine/Fahrenheit interval in kelvin.
pub const RANKINE: f64 = 5.0 / 9.0;
/// 0 °C in kelvin.
const CELSIUS_ZERO: f64 = 273.15;
/// 0 °F in kelvin = 459.67 °R.
const FAHRENHEIT_ZERO: f64 = 459.67 * RANKINE;
/// One degree of arc in radians.
const DEGREE: f64 = PI / 180.0;

/// One known unit symbol.
struct Atom {
    symbol: &'static str,
    exps: [i8; 5],
    /// SI value of one unit (for temperatures: of one degree interval).
    scale: f64,
    /// Offset of an absolute temperature scale, used only when the atom stands
    /// alone (see the module doc).
    offset: f64,
}

const fn atom(symbol: &'static str, dim: Dimension, scale: f64) -> Atom {
    Atom {
        symbol,
        exps: dim.exps,
        scale,
        offset: 0.0,
    }
}

const fn temperature(symbol: &'static str, scale: f64, offset: f64) -> Atom {
    Atom {
        symbol,
        exps: dims::TEMPERATURE.exps,
        scale,
        offset,
    }
}

use dims::*;

/// Every atom the parser knows. `1` is handled by the parser; `-` only as the
/// whole text.
const ATOMS: &[Atom] = &[
    // length
    atom("m", LENGTH, 1.0),
    atom("cm", LENGTH, 1e-2),
    atom("mm", LENGTH, 1e-3),
    atom("km", LENGTH, 1e3),
    atom("in", LENGTH, INCH),
    atom("ft", LENGTH, FOOT),
    atom("mi", LENGTH, MILE),
    atom("nmi", LENGTH, NAUTICAL_MILE),
    // mass
    atom("kg", MASS, 1.0),
    atom("g", MASS, 1e-3),
    atom("lb", MASS, POUND),
    atom("lbm", MASS, POUND),
    atom("slug", MASS, SLUG),
    // time
    atom("s", TIME, 1.0),
    atom("ms", TIME, 1e-3),
    atom("min", TIME, MINUTE),
    atom("hr", TIME, HOUR),
    atom("h", TIME, HOUR),
    // frequency
    atom("Hz", FREQUENCY, 1.0),
    // force
    atom("N", FORCE, 1.0),
    atom("kN", FORCE, 1e3),
    atom("lbf", FORCE, POUND_FORCE),
    // pressure
    atom("Pa", PRESSURE, 1.0),
    atom("kPa", PRESSURE, 1e3),
    atom("MPa", PRESSURE, 1e6),
    atom("GPa", PRESSURE, 1e9),
    atom("bar", PRESSURE, 1e5),
    atom("atm", PRESSURE, ATMOSPHERE),
    atom("torr", PRESSURE, ATMOSPHERE / 760.0),
    atom("psi", PRESSURE, POUND_FORCE / (INCH * INCH)),
    atom("psf", PRESSURE, POUND_FORCE / (FOOT * FOOT)),
    // temperature
    temperature("K", 1.0, 0.0),
    temperature("degC", 1.0, CELSIUS_ZERO),
    temperature("°C", 1.0, CELSIUS_ZERO),
    temperature("degF", RANKINE, FAHRENHEIT_ZERO),
    temperature("°F", RANKINE, FAHRENHEIT_ZERO),
    temperature("degR", RANKINE, 0.0),
    temperature("°R", RANKINE, 0.0),
    // velocity
    atom("fps", VELOCITY, FOOT),
    atom("kn", VELOCITY, NAUTICAL_MILE / HOUR),
    atom("kt", VELOCITY, NAUTICAL_MILE / HOUR),
    atom("knot", VELOCITY, NAUTICAL_MILE / HOUR),
    atom("mph", VELOCITY, MILE / HOUR),
    // energy
    atom("J", ENERGY, 1.0),
    atom("kJ", ENERGY, 1e3),
    atom("MJ", ENERGY, 1e6),
    atom("Btu", ENERGY, BTU),
    atom("BTU", ENERGY, BTU),
    atom("cal", ENERGY, CALORIE),
    atom("kcal", ENERGY, 1e3 * CALORIE),
    // power
    atom("W", POWER, 1.0),
    atom("kW", POWER, 1e3),
    atom("MW", POWER, 1e6),
    // angle
    atom("rad", ANGLE, 1.0),
    atom("deg", ANGLE, DEGREE),
    atom("°", ANGLE, DEGREE),
    // dimensionless
    atom("%", DIMENSIONLESS, 1e-2),
    atom("ppm", DIMENSIONLESS, 1e-6),
];

fn lookup_atom(symbol: &str) -> Option<&'static Atom> {
    ATOMS.iter().find(|a| a.symbol == symbol)
}

/// Every symbol [`parse`] accepts as an atom (plus `1`, and `-` alone).
pub fn atom_symbols() -> Vec<&'static str> {
    let mut v = vec!["-", "1"];
    v.extend(ATOMS.iter().map(|a| a.symbol));
    v
}

// ---------------------------------------------------------------------------
// Describing dimensions.

const BASE_NAMES: [&str; 5] = ["length", "mass", "time", "temperature", "angle"];

/// Plain-ASCII description of an exponent vector, e.g. `length^2/time`,
/// `mass/(length*time^2)`, `1/temperature`, `dimensionless`.
pub fn format_exps(exps: [i8; 5]) -> String {
    let side = |positive: bool| -> Vec<String> {
        BASE_NAMES
            .iter()
            .zip(exps)
            .filter(|&(_, e)| if positive { e > 0 } else { e < 0 })
            .map(|(name, e)| match e.unsigned_abs() {
                1 => (*name).to_string(),
                n => format!("{name}^{n}"),
            })
            .collect()
    };
    let (num, den) = (side(true), side(false));
    let num = match num.len() {
        0 if den.is_empty() => return "dimensionless".to_string(),
        0 => "1".to_string(),
        _ => num.join("*"),
    };
    match den.len() {
        0 => num,
        1 => format!("{num}/{}", den[0]),
        _ => format!("{num}/({})", den.join("*")),
    }
}

/// The name of the known dimension with these exponents (e.g. `pressure`),
/// else `quantity of dimension length^2/time`.
pub fn describe(exps: [i8; 5]) -> String {
    match dims::by_exps(exps) {
        Some(d) => d.name.to_string(),
        None => format!("quantity of dimension {}", format_exps(exps)),
    }
}

// ---------------------------------------------------------------------------
// Conversion.

/// The conversion for `unit` (header text between the brackets) into the SI
/// unit of `dim`. An empty string means `dim.default_unit`.
pub fn conversion(unit: &str, dim: &Dimension) -> Result<Conversion, UnitError> {
    let trimmed = unit.trim();
    let text = if trimmed.is_empty() {
        dim.default_unit
    } else {
        trimmed
    };
    let accepted = || dim.common_units.to_vec();
    let (exps, conv) = parse(text).map_err(|e| match e {
        UnitError::Unknown { unit, .. } => UnitError::Unknown {
            unit,
            dimension: dim.name,
            accepted: accepted(),
        },
        UnitError::Syntax { unit, reason } => UnitError::Syntax {
            unit,
            reason: format!(
                "{reason}; accepted units for {}: {}",
                dim.name,
                dim.common_units.join(", ")
            ),
        },
        other => other,
    })?;
    if exps != dim.exps {
        return Err(UnitError::WrongDimension {
            unit: text.to_string(),
            found: describe(exps),
            expected: dim.name,
            accepted: accepted(),
        });
    }
    if dim.absolute_temperature {
        Ok(conv)
    } else {
        // A temperature difference: a lone degF is an interval, not a scale.
        Ok(Conversion {
            scale: conv.scale,
            offset: 0.0,
        })
    }
}

/// Parse any unit expression: its dimension exponents and its conversion to
/// SI. A lone absolute-temperature unit (`degF`) is affine.
///
/// An unknown atom gives [`UnitError::Unknown`] with `dimension` "any
/// quantity" and every known atom as `accepted`; [`conversion`] narrows that
/// to the column's dimension.
pub fn parse(unit: &str) -> Result<([i8; 5], Conversion), UnitError> {
    let text = unit.trim();
    let syntax = |reason: String| UnitError::Syntax {
        unit: shorten(text),
        reason,
    };
    if text.is_empty() {
        return Err(syntax("the unit is empty".into()));
    }
    if text.chars().nth(MAX_CHARS).is_some() {
        return Err(syntax(format!(
            "a unit may have at most {MAX_CHARS} characters"
        )));
    }
    if text == "-" {
        return Ok(([0; 5], Conversion::IDENTITY));
    }
    let tokens = lex(text).map_err(syntax)?;
    let mut parser = Parser {
        tokens,
        pos: 0,
        depth: 0,
    };
    let term = parser.quotient().map_err(|e| match e {
        ParseError::Syntax(reason) => syntax(reason),
        ParseError::Unknown(atom) => UnitError::Unknown {
            unit: atom,
            dimension: "any quantity",
            accepted: atom_symbols(),
        },
    })?;
    if let Some(tok) = parser.peek() {
        let reason = match tok {
            Tok::RParen => "unbalanced parenthesis: `)` without `(`".to_string(),
            t => format!("unexpected {t}"),
        };
        return Err(syntax(reason));
    }
    let mut exps = [0i8; 5];
    for (out, e) in exps.iter_mut().zip(term.exps) {
        *out = i8::try_from(e).map_err(|_| syntax(format!("exponent larger than {MAX_EXP}")))?;
    }
    if !(term.scale.is_finite() && term.scale > 0.0) {
        return Err(syntax("conversion factor out of range".into()));
    }
    let offset = term.lone.map_or(0.0, |a| a.offset);
    Ok((
        exps,
        Conversion {
            scale: term.scale,
            offset,
        },
    ))
}

/// Longest unit text accepted (characters).
const MAX_CHARS: usize = 200;
/// Deepest parenthesis nesting accepted.
const MAX_DEPTH: usize = 16;
/// Largest exponent magnitude, per literal and in the result (fits `i8`).
const MAX_EXP: i32 = 100;

/// The unit text for an error message, cut short if very long.
fn shorten(text: &str) -> String {
    const KEEP: usize = 40;
    match text.char_indices().nth(KEEP) {
        Some((i, _)) => format!("{}…", &text[..i]),
        None => text.to_string(),
    }
}

// ---------------------------------------------------------------------------
// Lexer.

#[derive(Debug, Clone, Copy, PartialEq)]
enum Tok<'a> {
    Atom(&'a str),
    Number(&'a str),
    LParen,
    RParen,
    Slash,
    Times,
    Caret,
    Minus,
    Plus,
    /// A run of superscript characters, already a number: `⁻¹` = -1.
    Super(i32),
}

impl std::fmt::Display for Tok<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Tok::Atom(s) | Tok::Number(s) => write!(f, "`{s}`"),
            Tok::LParen => f.write_str("`(`"),
            Tok::RParen => f.write_str("`)`"),
            Tok::Slash => f.write_str("`/`"),
            Tok::Times => f.write_str("`*`"),
            Tok::Caret => f.write_str("`^`"),
            Tok::Minus => f.write_str("`-`"),
            Tok::Plus => f.write_str("`+`"),
            Tok::Super(n) => write!(f, "superscript exponent {n}"),
        }
    }
}

fn superscript_digit(c: char) -> Option<i32> {
    let d = match c {
        '⁰' => 0,
        '¹' => 1,
        '²' => 2,
        '³' => 3,
        '⁴' => 4,
        '⁵' => 5,
        '⁶' => 6,
        '⁷' => 7,
        '⁸' => 8,
        '⁹' => 9,
        _ => return None,
    };
    Some(d)
}

fn is_atom_char(c: char) -> bool {
    c.is_alphabetic() || c == '°'
}

fn lex(text: &str) -> Result<Vec<Tok<'_>>, String> {
    let mut tokens = Vec::new();
    let mut chars = text.char_indices().peekable();
    // Consume a run of chars matching `pred` starting at `start`; its slice.
    let run = |chars: &mut std::iter::Peekable<std::str::CharIndices<'_>>,
               start: usize,
               pred: fn(char) -> bool| {
        let mut end = text.len();
        while let Some(&(i, c)) = chars.peek() {
            if !pred(c) {
                end = i;
                break;
            }
            chars.next();
        }
        &text[start..end]
    };
    // Two factors must be separated by a space or an operator: `m^2m` or `%%`
    // is far more likely a typo than a product.
    let mut space_before = false;
    while let Some(&(i, c)) = chars.peek() {
        let tok = match c {
            c if c.is_whitespace() => {
                chars.next();
                space_before = true;
                continue;
            }
            c if is_atom_char(c) => Tok::Atom(run(&mut chars, i, is_atom_char)),
            '%' => {
                chars.next();
                Tok::Atom("%")
            }
            c if c.is_ascii_digit() => Tok::Number(run(&mut chars, i, |c| c.is_ascii_digit())),
            '⁻' | '¹' | '²' | '³' | '⁰' | '⁴'..='⁹' => {
                Tok::Super(lex_superscript(&mut chars)?)
            }
            _ => {
                chars.next();
                match c {
                    '(' => Tok::LParen,
                    ')' => Tok::RParen,
                    '/' => Tok::Slash,
                    '*' | '·' | '⋅' | '×' => Tok::Times,
                    '^' => Tok::Caret,
                    '-' | '−' => Tok::Minus,
                    '+' => Tok::Plus,
                    _ => {
                        return Err(format!(
                            "unexpected character `{c}`; write products with a space, `*` or `·`, \
                             quotients with `/`, powers with `^2` or `²`"
                        ));
                    }
                }
            }
        };
        let starts_factor = matches!(tok, Tok::Atom(_) | Tok::LParen);
        // After `)` or a superscript (`m²K`) the boundary is visible; after a
        // letter or an ASCII exponent digit it is not.
        let prev_ends_factor = matches!(tokens.last(), Some(Tok::Atom(_) | Tok::Number(_)));
        if starts_factor && prev_ends_factor && !space_before {
            return Err(format!(
                "`{}` follows the previous symbol without a separator; write products with a space, `*` or `·`",
                &text[i..].chars().take(8).collect::<String>()
            ));
        }
        space_before = false;
        tokens.push(tok);
    }
    Ok(tokens)
}

/// `⁻¹²` → -12. Called with the first superscript character next.
fn lex_superscript(
    chars: &mut std::iter::Peekable<std::str::CharIndices<'_>>,
) -> Result<i32, String> {
    let negative = chars.next_if(|&(_, c)| c == '⁻').is_some();
    let mut value: i32 = 0;
    let mut digits = 0;
    while let Some((_, c)) = chars.peek().copied() {
        let Some(d) = superscript_digit(c) else { break };
        chars.next();
        digits += 1;
        value = value * 10 + d;
        if value > MAX_EXP {
            return Err(format!("exponent larger than {MAX_EXP}"));
        }
    }
    if digits == 0 {
        return Err("superscript `⁻` must be followed by superscript digits, as in `m⁻¹`".into());
    }
    Ok(if negative { -value } else { value })
}

// ---------------------------------------------------------------------------
// Parser.

enum ParseError {
    Syntax(String),
    /// An atom that is not in the table.
    Unknown(String),
}

fn syn<T>(reason: impl Into<String>) -> Result<T, ParseError> {
    Err(ParseError::Syntax(reason.into()))
}

/// The value of a (sub)expression.
#[derive(Clone, Copy)]
struct Term {
    exps: [i32; 5],
    scale: f64,
    /// The atom, if this term is exactly one atom to the first power.
    lone: Option<&'static Atom>,
}

impl Term {
    const ONE: Term = Term {
        exps: [0; 5],
        scale: 1.0,
        lone: None,
    };

    fn combine(self, other: Term, sign: i32) -> Result<Term, ParseError> {
        let mut exps = self.exps;
        for (e, o) in exps.iter_mut().zip(other.exps) {
            *e += sign * o;
        }
        let scale = if sign > 0 {
            self.scale * other.scale
        } else {
            self.scale / other.scale
        };
        checked(Term {
            exps,
            scale,
            lone: None,
        })
    }

    fn pow(self, n: i32) -> Result<Term, ParseError> {
        if n == 1 {
            return Ok(self);
        }
        checked(Term {
            exps: self.exps.map(|e| e * n),
            scale: self.scale.powi(n),
            lone: None,
        })
    }
}

/// Keep exponents within `i8`; |e| ≤ MAX_EXP before each operation keeps the
/// intermediate arithmetic far from `i32` overflow.
fn checked(t: Term) -> Result<Term, ParseError> {
    if t.exps.iter().any(|e| e.abs() > MAX_EXP) {
        return syn(format!("a combined exponent exceeds {MAX_EXP}"));
    }
    Ok(t)
}

struct Parser<'a> {
    tokens: Vec<Tok<'a>>,
    pos: usize,
    depth: usize,
}

impl<'a> Parser<'a> {
    fn peek(&self) -> Option<Tok<'a>> {
        self.tokens.get(self.pos).copied()
    }

    fn eat(&mut self, tok: Tok<'_>) -> bool {
        let hit = self.peek() == Some(tok);
        if hit {
            self.pos += 1;
        }
        hit
    }

    /// `quotient := product ("/" product)*`
    fn quotient(&mut self) -> Result<Term, ParseError> {
        let mut acc = self.product()?;
        while self.eat(Tok::Slash) {
            let den = self.product()?;
            acc = acc.combine(den, -1)?;
        }
        Ok(acc)
    }

    /// `product := power ([*·] power)*`, juxtaposition included.
    fn product(&mut self) -> Result<Term, ParseError> {
        let mut acc = self.power()?;
        loop {
            let explicit = self.eat(Tok::Times);
            let starts_factor = matches!(
                self.peek(),
                Some(Tok::Atom(_) | Tok::Number(_) | Tok::LParen)
            );
            if !(explicit || starts_factor) {
                return Ok(acc);
            }
            acc = acc.combine(self.power()?, 1)?;
        }
    }

    /// `power := primary [exponent]`
    fn power(&mut self) -> Result<Term, ParseError> {
        let base = self.primary()?;
        match self.exponent()? {
            Some(n) => base.pow(n),
            None => Ok(base),
        }
    }

    fn exponent(&mut self) -> Result<Option<i32>, ParseError> {
        if let Some(Tok::Super(n)) = self.peek() {
            self.pos += 1;
            return Ok(Some(n));
        }
        if !self.eat(Tok::Caret) {
            return Ok(None);
        }
        let negative = if self.eat(Tok::Minus) {
            true
        } else {
            self.eat(Tok::Plus);
            false
        };
        let Some(Tok::Number(digits)) = self.peek() else {
            let after = self
                .peek()
                .map_or("end of text".to_string(), |t| t.to_string());
            return syn(format!(
                "`^` must be followed by an integer exponent such as `^2` or `^-1`, not {after}"
            ));
        };
        self.pos += 1;
        let n = match digits.parse::<i32>() {
            Ok(n) if n <= MAX_EXP => n,
            _ => return syn(format!("exponent larger than {MAX_EXP}")),
        };
        Ok(Some(if negative { -n } else { n }))
    }

    /// `primary := ATOM | "1" | "(" quotient ")"`
    fn primary(&mut self) -> Result<Term, ParseError> {
        let Some(tok) = self.peek() else {
            return syn(
                match self.pos.checked_sub(1).and_then(|p| self.tokens.get(p)) {
                    Some(prev) => format!("expected a unit after {prev}"),
                    None => "expected a unit".to_string(),
                },
            );
        };
        self.pos += 1;
        match tok {
            Tok::Atom(symbol) => match lookup_atom(symbol) {
                Some(a) => Ok(Term {
                    exps: a.exps.map(i32::from),
                    scale: a.scale,
                    lone: Some(a),
                }),
                None => Err(ParseError::Unknown(symbol.to_string())),
            },
            Tok::Number("1") => Ok(Term::ONE),
            Tok::Number(n) => syn(format!(
                "the number `{n}` cannot be a factor (only `1`, as in `1/K`); \
                 write powers as `m^2` or `m²`"
            )),
            Tok::LParen => self.group(),
            Tok::RParen if self.tokens.get(self.pos.wrapping_sub(2)) == Some(&Tok::LParen) => {
                syn("empty parentheses `()`")
            }
            Tok::RParen => syn("unbalanced parenthesis: `)` without `(`"),
            t => syn(format!("expected a unit, found {t}")),
        }
    }

    /// After `(`: `quotient ")"`, bounded in depth.
    fn group(&mut self) -> Result<Term, ParseError> {
        if self.depth >= MAX_DEPTH {
            return syn(format!("parentheses nested deeper than {MAX_DEPTH} levels"));
        }
        self.depth += 1;
        let inner = self.quotient()?;
        self.depth -= 1;
        if !self.eat(Tok::RParen) {
            return syn(match self.peek() {
                None => "unbalanced parenthesis: `(` without `)`".to_string(),
                Some(t) => format!("expected `)`, found {t}"),
            });
        }
        Ok(inner)
    }
}

/// A preset for `run --units`: which unit system the pages use where no
/// directive chooses.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum UnitSystem {
    /// Each column's reporting unit (SI; degrees for angles).
    #[default]
    Si,
    /// US customary units for every dimension that has one (see `report::display`).
    Us,
}

impl UnitSystem {
    pub fn as_str(self) -> &'static str {
        match self {
            UnitSystem::Si => "si",
            UnitSystem::Us => "us",
        }
    }
}

impl std::str::FromStr for UnitSystem {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "si" => Ok(UnitSystem::Si),
            "us" => Ok(UnitSystem::Us),
            other => Err(format!("unknown unit system `{other}`; accepted: si, us")),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::dims::*;
    use super::*;
    use proptest::prelude::*;

    fn to_si(unit: &str, dim: &Dimension, v: f64) -> f64 {
        match conversion(unit, dim) {
            Ok(c) => c.to_si(v),
            Err(e) => panic!("{unit}: {e}"),
        }
    }

    fn scale(unit: &str) -> f64 {
        match parse(unit) {
            Ok((_, c)) => c.scale,
            Err(e) => panic!("{unit}: {e}"),
        }
    }

    fn exps(unit: &str) -> [i8; 5] {
        match parse(unit) {
            Ok((e, _)) => e,
            Err(e) => panic!("{unit}: {e}"),
        }
    }

    fn assert_rel(actual: f64, expected: f64, rel: f64) {
        let err = ((actual - expected) / expected).abs();
        assert!(
            err <= rel,
            "{actual} vs {expected}: relative error {err:e} > {rel:e}"
        );
    }

    fn syntax_reason(unit: &str) -> String {
        match parse(unit) {
            Err(UnitError::Syntax { reason, .. }) => reason,
            other => panic!("{unit:?}: expected a syntax error, got {other:?}"),
        }
    }

    // --- known conversions, expectations from the definitions -------------

    #[test]
    fn lengths_and_masses() {
        assert_eq!(to_si("ft", &LENGTH, 1.0), 0.3048);
        assert_eq!(to_si("in", &LENGTH, 1.0), 0.0254);
        assert_eq!(to_si("mi", &LENGTH, 1.0), 1609.344);
        assert_eq!(to_si("nmi", &LENGTH, 1.0), 1852.0);
        assert_eq!(to_si("lb", &MASS, 1.0), 0.453_592_37);
        assert_eq!(to_si("lbm", &MASS, 1.0), 0.453_592_37);
        // slug = lbf s^2/ft = 14.593 902 937 206 4 kg
        assert_rel(to_si("slug", &MASS, 1.0), 14.593_902_937_206_364, 1e-15);
        assert_rel(scale("lbf s^2/ft"), scale("slug"), 1e-15);
        assert_rel(to_si("lbf", &FORCE, 1.0), 4.448_221_615_260_5, 1e-15);
        assert_eq!(to_si("hr", &TIME, 2.0), 7200.0);
        assert_eq!(to_si("h", &TIME, 1.0), 3600.0);
    }

    #[test]
    fn pressures() {
        assert_rel(to_si("psf", &PRESSURE, 1.0), 47.880_258_980_335_84, 1e-15);
        assert_rel(
            to_si("lbf/ft^2", &PRESSURE, 1.0),
            47.880_258_980_335_84,
            1e-15,
        );
        // psi = 0.45359237*9.80665/0.0254^2
        assert_rel(to_si("psi", &PRESSURE, 1.0), 6_894.757_293_168_361, 1e-15);
        assert_rel(
            to_si("lbf/in²", &PRESSURE, 1.0),
            6_894.757_293_168_361,
            1e-15,
        );
        assert_eq!(to_si("atm", &PRESSURE, 1.0), 101_325.0);
        assert_eq!(to_si("bar", &PRESSURE, 1.0), 1e5);
        assert_eq!(to_si("kPa", &PRESSURE, 1.0), 1e3);
    }

    #[test]
    fn thermal_compounds() {
        let q = to_si("Btu/(hr ft^2)", &HEAT_FLUX, 1.0);
        assert!((q - 3.154_591).abs() < 5e-7, "{q}");
        let k = to_si("Btu/(hr ft °R)", &CONDUCTIVITY, 1.0);
        assert!((k - 1.730_735).abs() < 5e-7, "{k}");
        assert_rel(
            to_si("Btu/(hr·ft²·°R)", &HEAT_TRANSFER_COEFFICIENT, 1.0),
            to_si("Btu/(hr ft^2 degR)", &HEAT_TRANSFER_COEFFICIENT, 1.0),
            1e-15,
        );
        // IT Btu/lb = 1055.05585262/0.45359237 = 2326 J/kg exactly.
        assert_rel(to_si("Btu/lb", &SPECIFIC_ENTHALPY, 1.0), 2326.0, 1e-15);
        // Btu/(lb °R) = 2326 * 9/5 = 4186.8 J/(kg K) = IT cal/(g K).
        assert_rel(to_si("Btu/(lb degR)", &SPECIFIC_HEAT, 1.0), 4186.8, 1e-15);
        assert_rel(scale("cal/(g K)"), 4186.8, 1e-15);
    }

    #[test]
    fn stefan_boltzmann_in_us_units() {
        // σ itself lives only in `physics::constants` (its tests compare the
        // derived US value with published figures); here: the parser's
        // factor for Btu/(hr ft² °R⁴) is the one the constant was derived with.
        use crate::physics::constants::{STEFAN_BOLTZMANN, STEFAN_BOLTZMANN_US};
        let us = conversion(
            "Btu/(hr ft^2 °R^4)",
            &Dimension {
                exps: [0, 1, -3, -4, 0],
                ..HEAT_FLUX
            },
        )
        .map(|c| c.from_si(STEFAN_BOLTZMANN));
        assert_rel(us.unwrap_or(f64::NAN), STEFAN_BOLTZMANN_US, 1e-15);
        assert_eq!(exps("W/(m²K⁴)"), [0, 1, -3, -4, 0]);
        assert_rel(scale("W/(m² K⁴)"), 1.0, 0.0);
    }

    #[test]
    fn absolute_temperatures_are_affine() {
        let t = |unit, v| to_si(unit, &TEMPERATURE, v);
        let close = |a: f64, b: f64| assert!((a - b).abs() < 1e-12, "{a} vs {b}");
        close(t("°F", 32.0), 273.15);
        close(t("degF", 212.0), 373.15);
        close(t("°C", 0.0), 273.15);
        close(t("degC", 100.0), 373.15);
        close(t("°R", 491.67), 273.15);
        close(t("degR", 0.0), 0.0);
        close(t("K", 300.0), 300.0);
        close(t("(degF)", 32.0), 273.15);
        close(t("", 300.0), 300.0);
        // parse() itself treats a lone temperature as absolute
        let (_, c) = parse("degC").unwrap_or((UNKNOWN_EXPS, Conversion::IDENTITY));
        assert_eq!(c.offset, 273.15);
    }

    const UNKNOWN_EXPS: [i8; 5] = [9; 5];

    #[test]
    fn temperatures_in_compounds_and_differences_are_intervals() {
        let d = |unit| conversion(unit, &TEMPERATURE_DIFFERENCE);
        assert_eq!(
            d("degF"),
            Ok(Conversion {
                scale: 5.0 / 9.0,
                offset: 0.0
            })
        );
        assert_eq!(d("°C"), Ok(Conversion::IDENTITY));
        assert_eq!(d("degR").map(|c| c.offset), Ok(0.0));
        assert_rel(to_si("1/degF", &THERMAL_EXPANSION, 1.0), 1.8, 1e-15);
        assert_eq!(to_si("1/degC", &THERMAL_EXPANSION, 1.0), 1.0);
        let (_, c) = parse("degC^1 m/m").unwrap_or((UNKNOWN_EXPS, Conversion::IDENTITY));
        assert_eq!(c.offset, 0.0);
        let (_, c) = parse("degF^2").unwrap_or((UNKNOWN_EXPS, Conversion::IDENTITY));
        assert_eq!(c.offset, 0.0);
    }

    #[test]
    fn bare_c_and_f_are_rejected() {
        for unit in ["C", "F", "deg C", "deg F", "°K", "R"] {
            assert!(
                matches!(
                    conversion(unit, &TEMPERATURE),
                    Err(UnitError::Unknown { .. })
                ),
                "{unit}"
            );
        }
    }

    #[test]
    fn dimensionless_and_angles() {
        assert_eq!(conversion("-", &DIMENSIONLESS), Ok(Conversion::IDENTITY));
        assert_eq!(conversion("1", &DIMENSIONLESS), Ok(Conversion::IDENTITY));
        assert_eq!(conversion("", &DIMENSIONLESS), Ok(Conversion::IDENTITY));
        assert_eq!(conversion("  ", &DIMENSIONLESS), Ok(Conversion::IDENTITY));
        assert_eq!(to_si("%", &DIMENSIONLESS, 50.0), 0.5);
        assert_eq!(to_si("", &ANGLE, 180.0), PI);
        assert_eq!(to_si("deg", &ANGLE, 180.0), PI);
        assert_eq!(to_si("°", &ANGLE, 90.0), PI / 2.0);
        assert_eq!(to_si("rad", &ANGLE, 1.0), 1.0);
        // angle is its own base: deg never passes as a pure number
        assert!(matches!(
            conversion("deg", &DIMENSIONLESS),
            Err(UnitError::WrongDimension { .. })
        ));
        assert!(matches!(
            conversion("-", &ANGLE),
            Err(UnitError::WrongDimension { .. })
        ));
    }

    #[test]
    fn brief_examples_parse() {
        let cases: &[(&str, &Dimension)] = &[
            ("Btu/(hr ft^2)", &HEAT_FLUX),
            ("Btu/(hr·ft²·°R)", &HEAT_TRANSFER_COEFFICIENT),
            ("lbf/ft^2", &PRESSURE),
            ("W/(m^2 K)", &HEAT_TRANSFER_COEFFICIENT),
            ("kg/m^3", &DENSITY),
            ("slug/ft^3", &DENSITY),
            ("ft/s", &VELOCITY),
            ("N/m", &SPRING_RATE),
            ("lbf/in", &SPRING_RATE),
            ("J/kg", &SPECIFIC_ENTHALPY),
            ("Btu/lb", &SPECIFIC_ENTHALPY),
            ("W/(m K)", &CONDUCTIVITY),
            ("1/K", &THERMAL_EXPANSION),
            ("1/m", &CURVATURE),
            ("Pa s", &VISCOSITY),
            ("Pa*s", &VISCOSITY),
            ("N s/m^2", &VISCOSITY),
            ("m s^-1", &VELOCITY),
            ("m s⁻¹", &VELOCITY),
            ("kg m/s^2", &FORCE),
            ("(kg)(m)/(s)^2", &FORCE),
            ("ft lbf", &ENERGY),
            ("kn", &VELOCITY),
            ("deg/s", &ANGULAR_RATE),
        ];
        for (unit, dim) in cases {
            assert!(
                conversion(unit, dim).is_ok(),
                "{unit}: {:?}",
                conversion(unit, dim)
            );
        }
        assert_rel(scale("kn"), 1852.0 / 3600.0, 1e-15);
        assert_rel(scale("mph"), 0.44704, 1e-15);
        assert_eq!(scale("ft/s"), scale("fps"));
    }

    #[test]
    fn adjacent_symbols_need_a_separator() {
        for bad in ["%%", "m^2m", "ftlbf", "m^2(s)"] {
            assert!(
                matches!(
                    parse(bad),
                    Err(UnitError::Syntax { .. } | UnitError::Unknown { .. })
                ),
                "{bad} should be rejected"
            );
        }
        for good in ["m² K", "m²K", "(kg)(m)/s^2", "m^2 K", "m*K"] {
            assert!(parse(good).is_ok(), "{good} should parse");
        }
    }

    #[test]
    fn products_bind_tighter_than_division() {
        let same = |a: &str, b: &str| {
            assert_eq!(parse(a), parse(b), "{a} vs {b}");
            assert!(parse(a).is_ok(), "{a}");
        };
        same("W/m^2 K", "W/(m^2 K)");
        same("W/m·K", "W/(m K)");
        same("W/m*K", "W/(m K)");
        same("J/kg K", "J/(kg K)");
        same("Btu/hr/ft^2", "Btu/(hr ft^2)");
        same("m/s/s", "m/s^2");
        same("kg m/s^2", "(kg m)/(s^2)");
        same("m²K", "m^2 K");
        same("m^+2", "m^2");
        assert_eq!(exps("W/m^2 K"), HEAT_TRANSFER_COEFFICIENT.exps);
        assert_eq!(exps("m/m m"), [-1, 0, 0, 0, 0]);
    }

    // --- errors -------------------------------------------------------------

    #[test]
    fn unknown_unit_lists_the_dimensions_units() {
        match conversion("furlong", &LENGTH) {
            Err(UnitError::Unknown {
                unit,
                dimension,
                accepted,
            }) => {
                assert_eq!(unit, "furlong");
                assert_eq!(dimension, "length");
                assert_eq!(accepted, LENGTH.common_units);
            }
            other => panic!("{other:?}"),
        }
        let e = conversion("Btu/(hr ftt^2)", &HEAT_FLUX);
        assert!(matches!(&e, Err(UnitError::Unknown { unit, .. }) if unit == "ftt"));
        let msg = e.err().map(|e| e.to_string()).unwrap_or_default();
        assert!(
            msg.contains("ftt") && msg.contains("Btu/(hr ft^2)"),
            "{msg}"
        );
        // Without a dimension, parse lists every atom.
        match parse("furlong") {
            Err(UnitError::Unknown { accepted, .. }) => {
                assert!(accepted.contains(&"nmi") && accepted.contains(&"°R"));
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn wrong_dimension_names_both() {
        match conversion("psi", &LENGTH) {
            Err(e @ UnitError::WrongDimension { .. }) => {
                let msg = e.to_string();
                assert!(msg.contains("pressure") && msg.contains("length"), "{msg}");
                assert!(msg.contains("nmi"), "{msg}");
                let UnitError::WrongDimension {
                    found,
                    expected,
                    accepted,
                    unit,
                } = e
                else {
                    unreachable!()
                };
                assert_eq!(
                    (unit.as_str(), found.as_str(), expected),
                    ("psi", "pressure", "length")
                );
                assert_eq!(accepted, LENGTH.common_units);
            }
            other => panic!("{other:?}"),
        }
        match conversion("m^2/s", &LENGTH) {
            Err(UnitError::WrongDimension { found, .. }) => {
                assert_eq!(found, "quantity of dimension length^2/time")
            }
            other => panic!("{other:?}"),
        }
        assert!(matches!(
            conversion("W/m^2", &HEAT_TRANSFER_COEFFICIENT),
            Err(UnitError::WrongDimension { found, .. }) if found == "heat flux"
        ));
    }

    #[test]
    fn syntax_errors() {
        for unit in [
            "(m",
            "m)",
            "m^x",
            "m/",
            "/m",
            "()",
            "m^",
            "m^2.5",
            "kg**m",
            "m$",
            "2 m",
            "m^-",
            "m^^2",
            "m²^2",
            "⁻",
            "m⁻",
            "(m))",
            "m//s",
            "*m",
            "m^999",
            "m^99 m^99",
        ] {
            let reason = syntax_reason(unit);
            assert!(!reason.is_empty(), "{unit}");
        }
        assert!(syntax_reason("(m").contains("unbalanced"));
        assert!(syntax_reason("m)").contains("unbalanced"));
        assert!(syntax_reason("m/").contains("after `/`"));
        assert!(syntax_reason("m^x").contains("integer exponent"));
        assert!(syntax_reason("()").contains("empty parentheses"));
        // conversion adds what the column accepts
        match conversion("kg/(m^3", &DENSITY) {
            Err(UnitError::Syntax { reason, .. }) => assert!(reason.contains("slug/ft^3")),
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn hostile_input_is_bounded() {
        let deep = format!("{}m{}", "(".repeat(10_000), ")".repeat(10_000));
        assert!(syntax_reason(&deep).contains("characters"));
        let nested = format!("{}m{}", "(".repeat(50), ")".repeat(50));
        assert!(syntax_reason(&nested).contains("nested"));
        let ok = format!("{}m{}", "(".repeat(MAX_DEPTH), ")".repeat(MAX_DEPTH));
        assert_eq!(exps(&ok), LENGTH.exps);
        let huge = "m ".repeat(1_000_000);
        match parse(&huge) {
            Err(UnitError::Syntax { unit, .. }) => assert!(unit.chars().count() < 50),
            other => panic!("{other:?}"),
        }
        assert!(syntax_reason("").contains("empty"));
        // scale overflow is reported, not returned as inf
        assert!(parse("nmi^100").is_err());
        assert!(parse("mi^60 nmi^40").is_err());
    }

    // --- tables ------------------------------------------------------------

    #[test]
    fn every_listed_unit_parses_to_its_dimension() {
        for dim in all() {
            for unit in dim
                .common_units
                .iter()
                .chain([&dim.si_unit, &dim.default_unit])
            {
                match parse(unit) {
                    Ok((e, _)) => assert_eq!(e, dim.exps, "{unit} in {}", dim.name),
                    Err(err) => panic!("{unit} in {}: {err}", dim.name),
                }
                assert!(conversion(unit, dim).is_ok(), "{unit} in {}", dim.name);
            }
            assert_eq!(
                conversion(dim.si_unit, dim),
                Ok(Conversion::IDENTITY),
                "{}",
                dim.name
            );
            let default_is_si = dim.default_unit == dim.si_unit;
            assert_eq!(default_is_si, dim.name != "angle", "{}", dim.name);
        }
    }

    #[test]
    fn atoms_are_unique_and_tokenize_whole() {
        for (i, a) in ATOMS.iter().enumerate() {
            assert!(
                ATOMS[..i].iter().all(|b| b.symbol != a.symbol),
                "{}",
                a.symbol
            );
            assert!(a.scale.is_finite() && a.scale > 0.0, "{}", a.symbol);
            assert!(parse(a.symbol).is_ok(), "{}", a.symbol);
        }
    }

    #[test]
    fn exps_formatting() {
        assert_eq!(format_exps([0; 5]), "dimensionless");
        assert_eq!(format_exps([1, 0, -1, 0, 0]), "length/time");
        assert_eq!(format_exps([-1, 1, -2, 0, 0]), "mass/(length*time^2)");
        assert_eq!(format_exps([0, 0, 0, -1, 0]), "1/temperature");
        assert_eq!(format_exps([0, 0, -1, 0, 1]), "angle/time");
        assert_eq!(describe([-1, 1, -2, 0, 0]), "pressure");
        assert_eq!(describe([0, 0, 0, 1, 0]), "temperature");
    }

    // --- properties ----------------------------------------------------------

    fn all_pairs() -> Vec<(&'static Dimension, &'static str)> {
        all()
            .iter()
            .flat_map(|d| d.common_units.iter().map(move |u| (*d, *u)))
            .collect()
    }

    /// Finite values spanning 60 decades, both signs.
    fn wide_value() -> impl Strategy<Value = f64> {
        (-1.0f64..1.0, -30i32..30).prop_map(|(m, e)| m * 10f64.powi(e))
    }

    proptest! {
        /// `from_si(to_si(v))` is four roundings (×, +, −, ÷), each at most
        /// u = 2⁻⁵³ relative to its own result. Propagated back to `v` that is
        /// ≤ u·(4|v| + |offset/scale|): the relative part is below 1e-15
        /// (≈ 4.5 ε), and near an affine offset the cancellation in `si −
        /// offset` costs up to an ulp of the offset, hence the absolute part.
        #[test]
        fn round_trip((dim, unit) in prop::sample::select(all_pairs()), v in wide_value()) {
            let c = conversion(unit, dim);
            prop_assert!(c.is_ok(), "{unit}: {c:?}");
            let c = c.unwrap_or(Conversion::IDENTITY);
            let back = c.from_si(c.to_si(v));
            let tol = 1e-15 * v.abs() + 4.0 * f64::EPSILON * (c.offset / c.scale).abs();
            prop_assert!((back - v).abs() <= tol, "{unit}: {v} -> {back}");
        }

        #[test]
        fn arbitrary_text_never_panics(s in any::<String>()) {
            let _ = parse(&s);
            let _ = conversion(&s, &HEAT_FLUX);
        }

        #[test]
        fn unit_like_text_never_panics(s in "[ a-zA-Z°·*/^()0-9²³⁻¹%-]{0,40}") {
            let r = parse(&s);
            if let Ok((_, c)) = r {
                prop_assert!(c.scale.is_finite() && c.scale > 0.0);
            }
            let _ = conversion(&s, &TEMPERATURE);
        }
    }
}
