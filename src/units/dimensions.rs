//! Dimensions: the named dimensions parameters declare (`dims`), and how a
//! dimension is described in messages (base names and exponents).

use super::Dimension;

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

    /// The most derived dimensions one process makes (see [`of_exps`]).
    pub const MAX_DERIVED: usize = 256;

    /// The dimension of exponents `exps`: a named one ([`by_exps`]), or
    /// one derived for them (`length^2/time`, SI unit `m^2/s`).
    ///
    /// A derived dimension is a value of the exponents alone, made once
    /// per distinct exponent vector and shared for the life of the process,
    /// as the named ones are: a cache of canonical values, bounded by
    /// [`MAX_DERIVED`] (past it, an error), not a per-solver allocation.
    pub fn of_exps(exps: [i8; 5]) -> Result<&'static Dimension, super::super::UnitError> {
        use std::collections::HashMap;
        use std::sync::{Mutex, OnceLock};
        if let Some(d) = by_exps(exps) {
            return Ok(d);
        }
        static MADE: OnceLock<Mutex<HashMap<[i8; 5], &'static Dimension>>> = OnceLock::new();
        let mut made = MADE
            .get_or_init(Default::default)
            .lock()
            .unwrap_or_else(|e| e.into_inner());
        if let Some(&d) = made.get(&exps) {
            return Ok(d);
        }
        if made.len() >= MAX_DERIVED {
            return Err(super::super::UnitError::Syntax {
                unit: super::si_symbol(exps),
                reason: format!("more than {MAX_DERIVED} distinct derived dimensions in one run"),
            });
        }
        let si: &'static str = Box::leak(super::si_symbol(exps).into_boxed_str());
        let d: &'static Dimension = Box::leak(Box::new(Dimension {
            name: Box::leak(super::format_exps(exps).into_boxed_str()),
            exps,
            absolute_temperature: false,
            si_unit: si,
            default_unit: si,
            common_units: Box::leak(vec![si].into_boxed_slice()),
        }));
        made.insert(exps, d);
        Ok(d)
    }
}

// ---------------------------------------------------------------------------
// Describing dimensions.

pub(super) const BASE_NAMES: [&str; 5] = ["length", "mass", "time", "temperature", "angle"];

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

/// The SI unit of an exponent vector, written in the header grammar of
/// [`crate::units`] (so it can be pasted into a header; `-` for none): `m^2/s`, `kg/(m s^2)`.
pub fn si_symbol(exps: [i8; 5]) -> String {
    const SYMBOLS: [&str; 5] = ["m", "kg", "s", "K", "rad"];
    let side = |positive: bool| -> Vec<String> {
        SYMBOLS
            .iter()
            .zip(exps)
            .filter(|&(_, e)| if positive { e > 0 } else { e < 0 })
            .map(|(s, e)| match e.unsigned_abs() {
                1 => (*s).to_string(),
                n => format!("{s}^{n}"),
            })
            .collect()
    };
    let (num, den) = (side(true), side(false));
    let num = if num.is_empty() {
        if den.is_empty() {
            return "-".to_string();
        }
        "1".to_string()
    } else {
        num.join(" ")
    };
    match den.len() {
        0 => num,
        1 => format!("{num}/{}", den[0]),
        _ => format!("{num}/({})", den.join(" ")),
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
