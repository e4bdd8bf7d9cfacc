//! Unit atoms: the exact definitions of non-SI units and the table of
//! symbols a unit expression may use (see the module doc of `units` for
//! the sources).

use super::Dimension;
use super::dims;
use std::f64::consts::PI;

// ---------------------------------------------------------------------------
// Exact definitions (see the module doc for sources).

/// International inch (1959 agreement).
pub const INCH: f64 = 0.0254;
/// International foot = 12 in (1959 agreement).
pub const FOOT: f64 = 0.3048;
/// Statute mile = 5280 ft.
pub(super) const MILE: f64 = 1609.344;
/// International nautical mile.
pub(super) const NAUTICAL_MILE: f64 = 1852.0;
/// International avoirdupois pound (1959 agreement).
pub const POUND: f64 = 0.453_592_37;
/// Standard acceleration of gravity (3rd CGPM, 1901).
pub(super) const G0: f64 = 9.806_65;
/// Pound-force = lb × g₀.
pub(super) const POUND_FORCE: f64 = POUND * G0;
/// Slug = lbf·s²/ft.
pub(super) const SLUG: f64 = POUND_FORCE / FOOT;
pub const MINUTE: f64 = 60.0;
pub const HOUR: f64 = 3600.0;
/// International Table Btu (NIST SP 811 B.8), exact.
pub const BTU: f64 = 1_055.055_852_62;
/// International Table calorie.
pub(super) const CALORIE: f64 = 4.1868;
/// Standard atmosphere (NIST SP 811), exact.
pub(super) const ATMOSPHERE: f64 = 101_325.0;
/// One degree Rankine/Fahrenheit interval in kelvin.
pub const RANKINE: f64 = 5.0 / 9.0;
/// 0 °C in kelvin.
pub(super) const CELSIUS_ZERO: f64 = 273.15;
/// 0 °F in kelvin = 459.67 °R.
pub(super) const FAHRENHEIT_ZERO: f64 = 459.67 * RANKINE;
/// One degree of arc in radians.
pub(super) const DEGREE: f64 = PI / 180.0;

/// One known unit symbol.
pub(super) struct Atom {
    pub(super) symbol: &'static str,
    pub(super) exps: [i8; 5],
    /// SI value of one unit (for temperatures: of one degree interval).
    pub(super) scale: f64,
    /// Offset of an absolute temperature scale, used only when the atom stands
    /// alone (see the module doc).
    pub(super) offset: f64,
}

pub(super) const fn atom(symbol: &'static str, dim: Dimension, scale: f64) -> Atom {
    Atom {
        symbol,
        exps: dim.exps,
        scale,
        offset: 0.0,
    }
}

pub(super) const fn temperature(symbol: &'static str, scale: f64, offset: f64) -> Atom {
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
pub(super) const ATOMS: &[Atom] = &[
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

/// The unit system a symbol belongs to, for `run --units auto` (see
/// [`super::family`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Family {
    /// SI and the metric units used beside it (`cm`, `bar`, `degC`, `kcal`).
    Metric,
    /// US customary (`ft`, `lb`, `lbf`, `psf`, `degF`, `Btu`, `mph`, ...).
    UsCustomary,
    /// Used in both systems alike: time (`s`, `hr`), angle (`deg`, `rad`),
    /// frequency, dimensionless (`%`, `ppm`), and the nautical units of
    /// aviation (`nmi`, `kt`).
    Neutral,
}

/// US customary symbols (NIST Handbook 44 Appendix C, NIST SP 811 B.8).
const US_CUSTOMARY_SYMBOLS: &[&str] = &[
    "in", "ft", "mi", "lb", "lbm", "slug", "lbf", "psi", "psf", "degF", "°F", "degR", "°R", "fps",
    "mph", "Btu", "BTU",
];

/// Symbols of either system (see [`Family::Neutral`]).
const NEUTRAL_SYMBOLS: &[&str] = &[
    "s", "ms", "min", "hr", "h", "Hz", "rad", "deg", "°", "%", "ppm", "nmi", "kn", "kt", "knot",
];

/// The family of one atom symbol; every known symbol that is neither US
/// customary nor neutral is metric.
pub(super) fn family_of_symbol(symbol: &str) -> Family {
    if US_CUSTOMARY_SYMBOLS.contains(&symbol) {
        Family::UsCustomary
    } else if NEUTRAL_SYMBOLS.contains(&symbol) {
        Family::Neutral
    } else {
        Family::Metric
    }
}

pub(super) fn lookup_atom(symbol: &str) -> Option<&'static Atom> {
    ATOMS.iter().find(|a| a.symbol == symbol)
}

/// Every symbol [`parse`] accepts as an atom (plus `1`, and `-` alone).
pub fn atom_symbols() -> Vec<&'static str> {
    let mut v = vec!["-", "1"];
    v.extend(ATOMS.iter().map(|a| a.symbol));
    v
}
