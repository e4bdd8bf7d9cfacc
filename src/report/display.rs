//! Display units: the unit each column of a matrix is *shown* in on pages and
//! charts. `results.csv` and `results.json` never use them (they stay in the
//! columns' reporting units, so `diff` does not depend on the choice).
//!
//! # Contract
//!
//! [`DisplayUnits::resolve`] turns one matrix's declarations into one typed
//! value; [`DisplayUnits::of`] then gives every column's [`Display`]: the unit
//! label to print and the conversion of a value into it. For each column the
//! first of these that applies wins:
//!
//! 1. a chart's `unit=COL:UNIT` option (charts only: [`DisplayUnits::with_chart_units`]);
//! 2. the matrix's `# units: COL:UNIT[, …]` directive;
//! 3. under `run --units auto` (the default), an input column's unit as its
//!    header wrote it (`altitude [ft]` is shown in ft);
//! 4. the run's preset, `run --units us` ([`UnitSystem::Us`]): the US customary
//!    unit of the column's dimension from [`us_customary`], when it has one.
//!    `auto` is [`UnitSystem::Us`] for a matrix whose header writes only US
//!    customary units (and neutral ones: `s`, `deg`, `-`), else
//!    [`UnitSystem::Si`] ([`UnitSystem::auto`]); an explicit `--units si` or
//!    `--units us` applies to inputs too, overriding their header's unit;
//! 5. the column's reporting unit (SI for every dimension, degrees for angles,
//!    or the unit a solver declares for an output given in a Note's own unit).
//!
//! Every unit text is parsed by [`crate::units`], the one module that knows
//! conversion factors; this module only chooses unit *names*. Units named by a
//! directive are checked when the matrix is read (unknown column or unit, or a
//! unit of another dimension, is a file error with its position), so
//! resolution here cannot fail: an unparseable unit (possible only for a
//! matrix built in code) falls back to the reporting unit.
//!
//! Temperatures: a temperature *difference* (declared with
//! [`crate::solver::Solver::temperature_differences`], or an input of
//! dimension [`dims::TEMPERATURE_DIFFERENCE`]) is shown in °R under the US
//! preset — a pure scale — never in °F, whose offset would be wrong for it.

use crate::batch::MatrixResults;
use crate::format::number::superscript_char;
use crate::solver::ParamKind;
use crate::units::{self, Conversion, dims};

use crate::units::UnitSystem;

/// US customary unit per dimension (exponents of length, mass, time,
/// temperature, angle), as the Notes write them. Dimensions without a US unit
/// of their own (time, angle, frequency, dimensionless) keep their SI unit.
/// `°F` is used for absolute temperatures, `°R` inside compounds and for
/// differences.
const US_CUSTOMARY: &[([i8; 5], &str)] = &[
    (dims::LENGTH.exps, "ft"),
    (dims::MASS.exps, "slug"),
    (dims::FORCE.exps, "lbf"),
    (dims::PRESSURE.exps, "lbf/ft²"),
    (dims::TEMPERATURE.exps, "°F"),
    (dims::VELOCITY.exps, "ft/s"),
    (dims::ACCELERATION.exps, "ft/s²"),
    (dims::DENSITY.exps, "slug/ft³"),
    (dims::AREA.exps, "ft²"),
    (dims::VOLUME.exps, "ft³"),
    (dims::SPRING_RATE.exps, "lbf/ft"),
    (dims::HEAT_FLUX.exps, "Btu/(hr ft²)"),
    (dims::HEAT_TRANSFER_COEFFICIENT.exps, "Btu/(hr ft² °R)"),
    (dims::CONDUCTIVITY.exps, "Btu/(hr ft °R)"),
    (dims::SPECIFIC_ENTHALPY.exps, "Btu/lb"),
    (dims::SPECIFIC_HEAT.exps, "Btu/(lb °R)"),
    (dims::VISCOSITY.exps, "slug/(ft s)"),
    (dims::CURVATURE.exps, "1/ft"),
    (dims::THERMAL_EXPANSION.exps, "1/°R"),
    (dims::ENERGY.exps, "Btu"),
    (dims::POWER.exps, "Btu/hr"),
    (dims::MASS_FLOW.exps, "slug/s"),
];

/// The US customary unit of a dimension, if it has one (see [`US_CUSTOMARY`]).
pub fn us_customary(exps: [i8; 5]) -> Option<&'static str> {
    US_CUSTOMARY
        .iter()
        .find(|(e, _)| *e == exps)
        .map(|(_, u)| *u)
}

/// How one column is shown: its unit label and the conversion into it.
#[derive(Debug, Clone, PartialEq)]
pub struct Display {
    /// Unit text as parsed (e.g. `degF`, `ft^2`); empty for dimensionless and
    /// non-numeric columns.
    unit: String,
    /// The shown unit's conversion to SI.
    shown: Conversion,
    /// The column's reporting unit's conversion to SI (the unit of the values
    /// in `results.csv`, [`crate::report::table::Cell::Number`] and
    /// [`MatrixResults::value_at`]).
    reported: Conversion,
}

impl Display {
    /// Shown as reported, with no unit (dimensionless, choices, integers).
    pub const PLAIN: Display = Display {
        unit: String::new(),
        shown: Conversion::IDENTITY,
        reported: Conversion::IDENTITY,
    };

    /// The unit label for headers and axis titles, typographic (`°F`, `ft²`,
    /// `Btu/(hr ft²)`); empty when the column has no unit.
    pub fn unit_label(&self) -> String {
        pretty_unit(&self.unit)
    }

    /// The unit text exactly as the units module parses it.
    pub fn unit(&self) -> &str {
        &self.unit
    }

    /// A value in SI, in the display unit.
    pub fn to_display(&self, si: f64) -> f64 {
        self.shown.from_si(si)
    }

    /// A value in the column's reporting unit (as in `results.csv`), in the
    /// display unit.
    pub fn reported_to_display(&self, reported: f64) -> f64 {
        self.shown.from_si(self.reported.to_si(reported))
    }

    /// A value in the display unit, back in SI (for axis marks given by the user).
    pub fn to_si(&self, shown: f64) -> f64 {
        self.shown.to_si(shown)
    }
}

/// A column of the matrix as display resolution sees it.
struct ColumnInfo<'r> {
    name: &'r str,
    /// Reporting unit text ("" for non-numeric columns).
    unit: &'r str,
    reported: Conversion,
    exps: [i8; 5],
    /// A temperature difference (interval): never shown with an offset.
    interval: bool,
    /// The unit the header wrote, under `--units auto` (inputs only).
    header_unit: Option<&'r str>,
}

/// The display unit of every column of one matrix (see the module doc).
#[derive(Debug, Clone, PartialEq)]
pub struct DisplayUnits {
    /// Never [`UnitSystem::Auto`]: resolved for the matrix.
    system: UnitSystem,
    columns: Vec<(String, Display)>,
}

impl DisplayUnits {
    /// Resolve the display units of a solved matrix under a preset;
    /// [`UnitSystem::Auto`] is resolved for this matrix (see the module doc).
    pub fn resolve(r: &MatrixResults, system: UnitSystem) -> DisplayUnits {
        let header_units = system == UnitSystem::Auto;
        let system = r.matrix.unit_system(system);
        let mut infos: Vec<ColumnInfo> = Vec::new();
        for c in &r.matrix.columns {
            let (exps, interval) = match &c.kind {
                ParamKind::Number(d) => (d.exps, !d.absolute_temperature),
                _ => ([0; 5], false),
            };
            let numeric = matches!(&c.kind, ParamKind::Number(_));
            infos.push(ColumnInfo {
                name: &c.name,
                unit: if numeric { &c.unit } else { "" },
                reported: c.conversion,
                exps,
                interval,
                header_unit: c.header_unit.as_deref().filter(|_| header_units),
            });
        }
        for o in &r.outputs {
            let exps = units::parse(&o.unit).map_or([0; 5], |(e, _)| e);
            let interval = r.matrix.solvers.iter().enumerate().any(|(s, solver)| {
                o.per_solver[s].is_some() && solver.temperature_differences().contains(&&*o.output)
            });
            infos.push(ColumnInfo {
                name: &o.name,
                unit: &o.unit,
                reported: o.conversion,
                exps,
                interval,
                header_unit: None,
            });
        }
        let chosen = &r.matrix.directives.units;
        let columns = infos
            .iter()
            .map(|c| {
                let directive = chosen
                    .iter()
                    .find(|u| u.column == c.name)
                    .map(|u| u.unit.as_str());
                let preset = match system {
                    UnitSystem::Si | UnitSystem::Auto => None,
                    UnitSystem::Us => us_customary(c.exps).map(|u| {
                        if c.interval && c.exps == dims::TEMPERATURE.exps {
                            "°R"
                        } else {
                            u
                        }
                    }),
                };
                let unit = directive.or(c.header_unit).or(preset);
                (c.name.to_string(), display_for(c, unit))
            })
            .collect();
        DisplayUnits { system, columns }
    }

    /// The unit system the outputs follow: the run's `--units`, or what
    /// `auto` chose for this matrix (the manifest records it).
    pub fn system(&self) -> UnitSystem {
        self.system
    }

    /// The same, with a chart's `unit=COL:UNIT` options taking precedence.
    pub fn with_chart_units(&self, chart_units: &[(String, String)]) -> DisplayUnits {
        let mut out = self.clone();
        for (col, unit) in chart_units {
            if let Some((_, d)) = out.columns.iter_mut().find(|(n, _)| n == col)
                && let Ok((exps, shown)) = units::parse(unit)
                && (exps == units::parse(&d.unit).map_or([0; 5], |(e, _)| e) || d.unit.is_empty())
            {
                d.unit = unit.clone();
                d.shown = shown;
            }
        }
        out
    }

    /// How column `column` is shown; [`Display::PLAIN`] for a column the
    /// matrix does not have (meta columns such as `case`).
    pub fn of(&self, column: &str) -> Display {
        self.columns
            .iter()
            .find(|(n, _)| *n == column)
            .map_or(Display::PLAIN, |(_, d)| d.clone())
    }
}

fn display_for(c: &ColumnInfo, chosen: Option<&str>) -> Display {
    let reporting = Display {
        unit: if c.unit == "-" {
            String::new()
        } else {
            c.unit.to_string()
        },
        shown: c.reported,
        reported: c.reported,
    };
    let Some(unit) = chosen else {
        return reporting;
    };
    match units::parse(unit) {
        Ok((exps, mut shown)) if exps == c.exps => {
            if c.interval {
                shown.offset = 0.0;
            }
            Display {
                unit: unit.to_string(),
                shown,
                reported: c.reported,
            }
        }
        _ => reporting,
    }
}

/// Unit text in typographic form: `^2` → `²`, `^-1` → `⁻¹`, `degF` → `°F`,
/// `degC` → `°C`, `degR` → `°R`, `deg` → `°` alone; `-` → empty.
pub fn pretty_unit(unit: &str) -> String {
    let unit = unit.trim();
    if unit == "-" {
        return String::new();
    }
    let mut out = String::with_capacity(unit.len());
    let mut rest = unit;
    while let Some(c) = rest.chars().next() {
        if let Some(r) = rest.strip_prefix("deg")
            && let Some(t) = r.chars().next().filter(|t| matches!(t, 'F' | 'C' | 'R'))
        {
            out.push('°');
            out.push(t);
            rest = &r[1..];
            continue;
        }
        if let Some(r) = rest.strip_prefix('^') {
            let end = r
                .char_indices()
                .find(|&(i, ch)| !(ch.is_ascii_digit() || (i == 0 && matches!(ch, '-' | '+'))))
                .map_or(r.len(), |(i, _)| i);
            out.extend(r[..end].chars().map(superscript_char));
            rest = &r[end..];
            continue;
        }
        out.push(c);
        rest = &rest[c.len_utf8()..];
    }
    if out == "deg" { "°".into() } else { out }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn solved(body: &str) -> MatrixResults {
        crate::batch::testing::solve_csv("d.csv", body)
    }

    const ATMOSPHERE: &str = "case,solver,altitude [km]\na,atmosphere.us1976,11\n";

    #[test]
    fn precedence_chart_over_directive_over_preset_over_reporting() {
        let plain = solved(ATMOSPHERE);
        let si = DisplayUnits::resolve(&plain, UnitSystem::Si);
        // Reporting unit: inputs are reported in SI whatever the header says.
        assert_eq!(si.of("altitude").unit(), "m");
        assert!((si.of("altitude").reported_to_display(11_000.0) - 11_000.0).abs() < 1e-9);
        let us = DisplayUnits::resolve(&plain, UnitSystem::Us);
        let alt = us.of("altitude");
        assert_eq!(alt.unit(), "ft");
        assert!((alt.to_display(0.3048) - 1.0).abs() < 1e-12);
        // Absolute temperature in °F: 11 km is 216.65 K = −69.7 °F.
        let t = us.of("T");
        assert_eq!(t.unit_label(), "°F");
        assert!((t.to_display(216.65) - (-69.7)).abs() < 1e-9);

        let directed = solved(&format!("# units: altitude:km, T:degC\n{ATMOSPHERE}"));
        let d = DisplayUnits::resolve(&directed, UnitSystem::Us);
        assert_eq!(d.of("altitude").unit(), "km");
        assert!((d.of("T").to_display(273.15)).abs() < 1e-12);
        // Columns the directive does not name still follow the preset.
        assert_eq!(d.of("p").unit_label(), "lbf/ft²");
        let charted = d.with_chart_units(&[("altitude".into(), "mi".into())]);
        assert_eq!(charted.of("altitude").unit(), "mi");
        assert_eq!(
            d.of("altitude").unit(),
            "km",
            "the matrix's own value is unchanged"
        );
    }

    #[test]
    fn temperature_differences_are_never_offset() {
        let r = solved(
            "case,solver,D [in],t_wall [in],L [m],k_wall [W/(m K)],cte [1/K],alpha_s,eps_o,eps_i\nb,boom.solar,0.5,0.002,10,107,17.8e-6,0.5,0.3,0.3\n",
        );
        let us = DisplayUnits::resolve(&r, UnitSystem::Us);
        let dt = us.of("dT");
        assert_eq!(dt.unit_label(), "°R");
        assert!((dt.to_display(1.0) - 1.8).abs() < 1e-12);
        // An absolute temperature of the same solver does get the offset.
        assert!((us.of("T_av").to_display(255.372_222_222) - 0.0).abs() < 1e-6);
    }

    /// An input that is an absolute temperature (`T_e [K]`) takes °F with
    /// its offset under the US preset, never the interval unit °R.
    #[test]
    fn an_absolute_temperature_input_is_shown_in_degrees_fahrenheit() {
        let r = solved(
            "case,solver,method,incomp_law,M_e [-],T_e [K],p_e [Pa],Tw_Taw [-],Re_x [-]\n\
             a,heating.flat_plate,eckert,schultz_grunow,2,255.372222222,1000,0.5,1e6\n",
        );
        let us = DisplayUnits::resolve(&r, UnitSystem::Us);
        let t = us.of("T_e");
        assert_eq!(t.unit_label(), "°F");
        assert!(t.to_display(255.372_222_222).abs() < 1e-6, "0 °F");
    }

    #[test]
    fn us_preset_covers_the_notes_dimensions() {
        for (d, u) in [
            (&dims::LENGTH, "ft"),
            (&dims::VELOCITY, "ft/s"),
            (&dims::FORCE, "lbf"),
            (&dims::MASS, "slug"),
            (&dims::PRESSURE, "lbf/ft²"),
            (&dims::HEAT_FLUX, "Btu/(hr ft²)"),
            (&dims::SPRING_RATE, "lbf/ft"),
            (&dims::DENSITY, "slug/ft³"),
        ] {
            assert_eq!(us_customary(d.exps), Some(u), "{}", d.name);
        }
        assert_eq!(us_customary(dims::TIME.exps), None);
        assert_eq!(us_customary(dims::ANGLE.exps), None);
        // Every preset unit parses to the dimension it is listed for.
        for (exps, u) in US_CUSTOMARY {
            assert_eq!(units::parse(u).unwrap().0, *exps, "{u}");
        }
    }

    #[test]
    fn pretty_units() {
        assert_eq!(pretty_unit("degF"), "°F");
        assert_eq!(pretty_unit("Btu/(hr ft^2 degR)"), "Btu/(hr ft² °R)");
        assert_eq!(pretty_unit("W m^-2"), "W m⁻²");
        assert_eq!(pretty_unit("deg"), "°");
        assert_eq!(pretty_unit("-"), "");
        assert_eq!(pretty_unit("kg/m^3"), "kg/m³");
    }

    /// The drogue: a header in ft, lbf/ft², lb, lbf/ft, ft² and s.
    const DROGUE: &str = "case,solver,altitude [ft],q [lbf/ft^2],m1 [lb],m2 [lb],k [lbf/ft],CdS [ft^2],t_f [s],n [-]\n\
        a,parachute.two_body,20000,60,5,800,4000,10,0.6,2\n";

    #[test]
    fn auto_shows_inputs_in_the_header_unit_and_outputs_in_its_system() {
        let r = solved(DROGUE);
        let auto = DisplayUnits::resolve(&r, UnitSystem::Auto);
        assert_eq!(auto.system(), UnitSystem::Us);
        // Inputs: the header's own unit, not the US preset's (slug for mass).
        assert_eq!(auto.of("m2").unit(), "lb");
        assert!((auto.of("m2").reported_to_display(0.453_592_37 * 800.0) - 800.0).abs() < 1e-9);
        assert_eq!(auto.of("q").unit_label(), "lbf/ft²");
        assert_eq!(auto.of("altitude").unit(), "ft");
        assert_eq!(auto.of("t_f").unit(), "s");
        // Outputs: the US preset.
        assert_eq!(auto.of("F_max").unit(), "lbf");
        // An explicit preset wins over the header, for inputs too.
        let si = DisplayUnits::resolve(&r, UnitSystem::Si);
        assert_eq!(si.system(), UnitSystem::Si);
        assert_eq!(si.of("m2").unit(), "kg");
        assert_eq!(si.of("F_max").unit(), "N");
        let us = DisplayUnits::resolve(&r, UnitSystem::Us);
        assert_eq!(us.of("m2").unit(), "slug");
        // `# units:` wins over the header.
        let directed = solved(&format!("# units: m2:kg, F_max:kN\n{DROGUE}"));
        let d = DisplayUnits::resolve(&directed, UnitSystem::Auto);
        assert_eq!(d.of("m2").unit(), "kg");
        assert_eq!(d.of("F_max").unit(), "kN");
    }

    #[test]
    fn auto_is_si_for_a_metric_or_mixed_or_unitless_header() {
        let metric = solved(ATMOSPHERE);
        let auto = DisplayUnits::resolve(&metric, UnitSystem::Auto);
        assert_eq!(auto.system(), UnitSystem::Si);
        assert_eq!(auto.of("altitude").unit(), "km", "the header's unit");
        assert_eq!(auto.of("T").unit(), "K");
        // One metric unit among US ones: SI outputs, inputs as written.
        let mixed = solved(
            &DROGUE
                .replace("k [lbf/ft]", "k [N/m]")
                .replace(",4000,", ",58000,"),
        );
        let auto = DisplayUnits::resolve(&mixed, UnitSystem::Auto);
        assert_eq!(auto.system(), UnitSystem::Si);
        assert_eq!(auto.of("m2").unit(), "lb");
        assert_eq!(auto.of("k").unit(), "N/m");
        assert_eq!(auto.of("F_max").unit(), "N");
        // No unit written at all (default units): SI.
        let bare = solved("case,solver,altitude\na,atmosphere.us1976,11000\n");
        assert_eq!(
            DisplayUnits::resolve(&bare, UnitSystem::Auto).system(),
            UnitSystem::Si
        );
    }

    #[test]
    fn unit_system_parses() {
        assert_eq!("auto".parse(), Ok(UnitSystem::Auto));
        assert_eq!("si".parse(), Ok(UnitSystem::Si));
        assert_eq!("us".parse(), Ok(UnitSystem::Us));
        assert!("imperial".parse::<UnitSystem>().is_err());
    }
}
