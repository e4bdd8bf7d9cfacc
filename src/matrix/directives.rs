//! `#` directive lines at the top of a matrix file.
//!
//! ```text
//! # title: Fig. 2 — load amplification factor
//! # description: M vs t_f/T for n = 1..4 (free text; may repeat)
//! # chart: Load amplification | x=tf_T | y=M,M_approx | by=n | dashed=M_approx | log=x
//! # include: parachute-table1
//! # columns: n, tf_T, M                 ← columns of the HTML table (the CSV has all)
//! # group: Parachute Note               ← the index lists matrices by group
//! # units: altitude:ft, T_peak:degF     ← display units on pages and charts
//! ```
//!
//! Names are only recorded here, with their positions ([`NameAt`]);
//! [`super::references`] checks them against the solvers' declarations once
//! the matrix's solvers are known.
//!
//! Lines starting with `#` whose key is not one of these are comments.
//! Chart options: `x=COL` and `y=COL[,COL…]` (inputs or outputs), `by=COL`
//! (one curve per distinct value), `dashed=COL[,COL…]`, `log=x|y|xy`,
//! `series=NAME` (plot a series the solver returns, one curve per case, e.g. a
//! force history; `by=COL` then labels the curves by that column),
//! `xrange=LOW..HIGH`, `yrange=LOW..HIGH`, `xlabel=…`, `ylabel=…`,
//! `xmark=X[,X…]` (dashed vertical reference lines, in the x axis's unit),
//! `unit=COL:UNIT[,COL:UNIT…]` (chart these columns in this unit, e.g.
//! `unit=altitude:ft`), `label=VALUE:NAME[,…]` (legend names of `by` values).
//! The first option without `=` is the chart title.
//!
//! Sampled matrices (see [`super::distribution`]):
//!
//! ```text
//! # samples: 10000                      ← samples per row with distribution cells
//! # seed: 42                            ← default DEFAULT_SEED
//! # sampling: lhs                       ← random (default) or lhs (Latin hypercube)
//! # design: E_max:p99865                ← show this percentile of an output as the design value
//! # correlation: t_f, CdS = 0.6          ← target rank correlation of two dispersed inputs (repeatable)
//! # sensitivity: sobol                   ← add Sobol' indices (Saltelli's design) to the rank measures
//! ```

use super::distribution::Sampling;
use crate::format::templates::include_names;

/// A `# design: OUTPUT:pXX` directive: the percentile of an output a design
/// is set to (`p99865` = 99.865 %, the one-sided 3σ level).
#[derive(Debug, Clone, PartialEq)]
pub struct DesignSpec {
    pub output: String,
    /// The percentile as written, e.g. `p99865`.
    pub label: String,
    /// The probability, e.g. 0.99865.
    pub probability: f64,
    pub line: u64,
}

/// A `# correlation: A, B = RHO` directive: the target rank (Spearman)
/// correlation of two dispersed inputs (see [`super::correlation`]).
#[derive(Debug, Clone, PartialEq)]
pub struct CorrelationSpec {
    pub a: String,
    pub b: String,
    pub rho: f64,
    pub line: u64,
    /// 1-based character columns of `a` and `b` on the line.
    pub columns: (usize, usize),
}

/// Which sensitivity measures a sampled matrix reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SensitivityKind {
    /// Spearman and PRCC of the sample (no extra solves).
    #[default]
    Rank,
    /// The rank measures, plus Sobol' first-order and total indices from
    /// Saltelli's design: N·(d + 2) solves for d dispersed inputs.
    Sobol,
}

/// A chart requested by a `# chart:` line.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ChartSpec {
    pub title: String,
    pub x: String,
    pub y: Vec<String>,
    pub by: Option<String>,
    pub dashed: Vec<String>,
    pub log_x: bool,
    pub log_y: bool,
    pub x_label: Option<String>,
    pub y_label: Option<String>,
    /// Fixed axis ranges (`xrange=0..5`); data outside is clipped.
    pub x_range: Option<(f64, f64)>,
    pub y_range: Option<(f64, f64)>,
    /// Plot a series the solver returns (e.g. a force history), one curve per
    /// case, instead of scalar columns across cases.
    pub series: Option<String>,
    /// Vertical reference lines at these x values (`xmark=80000`), in the
    /// x column's unit, e.g. a threshold the Note names.
    pub x_marks: Vec<f64>,
    /// Units to chart columns in (`unit=altitude:ft,V_peak:ft/s`), instead of
    /// the columns' reporting units.
    pub units: Vec<(String, String)>,
    /// Legend names for curves, keyed by the `by` value as the legend would
    /// print it (`label=107:BeCu,16.2:AISI 304`, `label=van_driest_ii:Van Driest II`).
    pub labels: Vec<(String, String)>,
    /// 1-based line of the directive, for error messages.
    pub line: u64,
    /// Every column, series and unit the chart names, with its position, so
    /// that reading the matrix can check them against the solvers' declarations.
    pub refs: Vec<NameAt>,
}

impl ChartSpec {
    /// The `by=` columns: one, or several joined by commas (`by=method,gas`:
    /// one curve per combination); empty without `by=`.
    pub fn by_columns(&self) -> Vec<&str> {
        self.by
            .as_deref()
            .map(|b| split_list(b).collect())
            .unwrap_or_default()
    }

    /// The `# chart:` line of a spec's title, x, y and `by` (the options the
    /// automatic figure sets), to show a user what to write.
    pub fn directive(&self) -> String {
        let mut line = format!(
            "# chart: {} | x={} | y={}",
            self.title,
            self.x,
            self.y.join(",")
        );
        if let Some(by) = &self.by {
            line.push_str(&format!(" | by={by}"));
        }
        line
    }
}

/// What a name in a directive refers to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NameKind {
    /// An input or output column.
    Column,
    /// A series a solver returns (`series=NAME`).
    Series,
    /// A unit for the column named just before it (`unit=COL:UNIT`, `# units:`).
    Unit,
}

/// A name written in a directive and where: 1-based line and character column.
#[derive(Debug, Clone, PartialEq)]
pub struct NameAt {
    pub name: String,
    pub kind: NameKind,
    pub line: u64,
    pub column: usize,
}

/// One `COL:UNIT` entry of a `# units:` directive.
#[derive(Debug, Clone, PartialEq)]
pub struct UnitChoice {
    pub column: String,
    pub unit: String,
}

/// A `# let: NAME [UNIT] = EXPR` directive, as written: compiled once the
/// matrix's solvers are known ([`super::formulas`]).
#[derive(Debug, Clone, PartialEq)]
pub struct LetSpec {
    pub name: String,
    /// The declared unit (`lbf`, `-`), `None` when the brackets are missing.
    pub unit: Option<String>,
    pub expr: String,
    pub line: u64,
    /// 1-based character columns of the name and of the expression's first
    /// character in the line.
    pub name_column: usize,
    pub expr_column: usize,
}

/// A `# check: ID | A OP B | STATEMENT` requirement, as written.
#[derive(Debug, Clone, PartialEq)]
pub struct CheckSpec {
    pub id: String,
    pub expr: String,
    /// The requirement in words; the expression when none is given.
    pub statement: String,
    pub line: u64,
    pub expr_column: usize,
}

/// A `# word:` line whose word is not a directive: read as a comment, and
/// reported (a warning; an error with `--strict`).
#[derive(Debug, Clone, PartialEq)]
pub struct UnknownDirective {
    pub word: String,
    pub line: u64,
    pub column: usize,
    /// The directive it most resembles.
    pub suggestion: Option<&'static str>,
}

/// Every directive key, for the did-you-mean of an unknown one. `delimiter`
/// and `decimal` are read by [`super::dialect`] before the rest.
pub const KEYS: &[&str] = &[
    "title",
    "description",
    "include",
    "chart",
    "columns",
    "group",
    "units",
    "samples",
    "seed",
    "sampling",
    "design",
    "correlation",
    "sensitivity",
    "let",
    "check",
    "claims",
    "delimiter",
    "decimal",
];

/// Everything the directives of one matrix say.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Directives {
    pub title: Option<String>,
    pub description: Vec<String>,
    pub charts: Vec<ChartSpec>,
    pub includes: Vec<String>,
    /// Columns of the HTML results table (`# columns: n, tf_T, M`).
    pub columns: Option<Vec<String>>,
    /// The item of the source the matrix reproduces (`# group: Parachute
    /// Note`); the index lists matrices under their group.
    pub group: Option<String>,
    /// Display units chosen for columns (`# units: altitude:ft, T_peak:degF`).
    pub units: Vec<UnitChoice>,
    /// Names the `# units:` and `# columns:` directives refer to, with positions.
    pub refs: Vec<NameAt>,
    /// `# samples: N`.
    pub samples: Option<usize>,
    /// `# seed: S`.
    pub seed: Option<u64>,
    pub sampling: Sampling,
    pub design: Vec<DesignSpec>,
    /// `# correlation:` targets, in file order.
    pub correlations: Vec<CorrelationSpec>,
    /// `# sensitivity:`, with the line it was given on.
    pub sensitivity: SensitivityKind,
    pub sensitivity_line: Option<u64>,
    /// `# let:` derived columns, in file order.
    pub lets: Vec<LetSpec>,
    /// `# check:` requirements, in file order.
    pub checks: Vec<CheckSpec>,
    /// The Notes' claims this matrix reproduces (`# claims:
    /// parachute.linear`): claim families by solver, or claim ids.
    pub claims: Vec<String>,
    /// `# word:` lines whose word is no directive.
    pub unknown: Vec<UnknownDirective>,
}

/// Parse one directive line (without the leading `#`). `Ok(false)` means the
/// line is a plain comment.
pub fn parse_line(d: &mut Directives, text: &str, line: u64) -> Result<bool, String> {
    parse_line_at(d, text, line, 1)
}

/// [`parse_line`] for directive text that starts at character column `base`
/// (1-based) of its line, so recorded positions are columns of the line.
pub fn parse_line_at(
    d: &mut Directives,
    text: &str,
    line: u64,
    base: usize,
) -> Result<bool, String> {
    let Some((key, value)) = text.split_once(':') else {
        return Ok(false);
    };
    let value = value.trim();
    let at = Pos { text, line, base };
    match key.trim() {
        "title" => d.title = Some(value.to_string()),
        "description" => d.description.push(value.to_string()),
        "include" => {
            if !include_names().any(|n| n == value) {
                return Err(format!(
                    "unknown include `{value}`; {}available: {}",
                    crate::suggest::did_you_mean(value, include_names()),
                    include_names().collect::<Vec<_>>().join(", ")
                ));
            }
            d.includes.push(value.to_string());
        }
        "chart" => d.charts.push(parse_chart(value, at)?),
        "columns" => {
            let names = list(value);
            for n in split_list(value) {
                d.refs.push(at.name(n, NameKind::Column));
            }
            d.columns = Some(names);
        }
        "units" => {
            for (col, unit) in unit_pairs(value, "# units:")? {
                d.refs.push(at.name(col, NameKind::Column));
                d.refs.push(at.name(unit, NameKind::Unit));
                d.units.push(UnitChoice {
                    column: col.to_string(),
                    unit: unit.to_string(),
                });
            }
        }
        "claims" => {
            let known = crate::claims::names();
            for name in split_list(value) {
                if !known.contains(&name) {
                    let families: Vec<&str> = known
                        .iter()
                        .copied()
                        .filter(|n| crate::claims::table::TABLE.iter().any(|r| r.solver == *n))
                        .collect();
                    return Err(format!(
                        "unknown claims `{name}`; {}the Notes' claims are named by solver ({}) or by claim id (the README's table of claims lists them)",
                        crate::suggest::did_you_mean(name, known.iter().copied()),
                        families.join(", ")
                    ));
                }
                if !d.claims.iter().any(|c| c == name) {
                    d.claims.push(name.to_string());
                }
            }
            if d.claims.is_empty() {
                return Err("`# claims:` needs a name, e.g. `# claims: parachute.linear`".into());
            }
        }
        "group" => {
            if value.is_empty() {
                return Err("`# group:` needs a name, e.g. `# group: Parachute Note`".into());
            }
            if let Some(old) = &d.group
                && old != value
            {
                return Err(format!(
                    "second `# group:` `{value}`; this matrix is already in group `{old}` (a matrix belongs to one group)"
                ));
            }
            d.group = Some(value.to_string());
        }
        "samples" => {
            d.samples = Some(
                value
                    .parse::<usize>()
                    .ok()
                    .filter(|&n| n > 0)
                    .ok_or_else(|| {
                        format!(
                            "samples `{value}`: expected a whole number ≥ 1, e.g. `# samples: 1000`"
                        )
                    })?,
            );
        }
        "seed" => {
            d.seed = Some(value.parse::<u64>().map_err(|_| {
                format!("seed `{value}`: expected a whole number from 0 to 18446744073709551615")
            })?);
        }
        "sampling" => {
            d.sampling = match value.to_ascii_lowercase().as_str() {
                "random" => Sampling::Random,
                "lhs" => Sampling::Lhs,
                _ => {
                    return Err(format!(
                        "sampling `{value}`: {}expected random or lhs",
                        crate::suggest::did_you_mean(value, ["random", "lhs"])
                    ));
                }
            }
        }
        "design" => d.design.push(parse_design(value, line)?),
        "correlation" => {
            let c = parse_correlation(value)?;
            let columns = (
                at.name(c.0, NameKind::Column).column,
                at.name(c.1, NameKind::Column).column,
            );
            let (a, b) = (c.0.to_string(), c.1.to_string());
            if let Some(old) = d
                .correlations
                .iter()
                .find(|o| (o.a == a && o.b == b) || (o.a == b && o.b == a))
            {
                return Err(format!(
                    "the correlation of `{a}` and `{b}` is already set on line {}; give each pair once",
                    old.line
                ));
            }
            d.correlations.push(CorrelationSpec {
                a,
                b,
                rho: c.2,
                line,
                columns,
            });
        }
        "sensitivity" => {
            d.sensitivity = match value.to_ascii_lowercase().as_str() {
                "sobol" => SensitivityKind::Sobol,
                "rank" => SensitivityKind::Rank,
                _ => {
                    return Err(format!(
                        "sensitivity `{value}`: {}expected sobol (Sobol' indices, N·(d + 2) solves) or rank (Spearman and PRCC, the default)",
                        crate::suggest::did_you_mean(value, ["sobol", "rank"])
                    ));
                }
            };
            d.sensitivity_line = Some(line);
        }
        "let" => {
            let spec = parse_let(value, at)?;
            if d.lets.iter().any(|l| l.name == spec.name) {
                return Err(format!(
                    "`{}` is defined by an earlier `# let:`; each let names a new column",
                    spec.name
                ));
            }
            d.lets.push(spec);
        }
        "check" => {
            let spec = parse_check(value, at)?;
            if d.checks.iter().any(|c| c.id == spec.id) {
                return Err(format!(
                    "check id `{}` is used by an earlier `# check:`; ids name the check in junit.xml and must differ",
                    spec.id
                ));
            }
            d.checks.push(spec);
        }
        "delimiter" | "decimal" => return Ok(false),
        word => {
            // `# Word: text` with one word before the colon reads as a
            // directive meant; a sentence with a colon is a comment.
            let word = word.trim();
            let looks_like_key = !word.is_empty()
                && word.len() <= 32
                && word
                    .bytes()
                    .all(|b| b.is_ascii_alphanumeric() || b == b'_' || b == b'-');
            if looks_like_key {
                let lower = word.to_ascii_lowercase();
                let suggestion = KEYS
                    .iter()
                    .copied()
                    .find(|k| *k == lower)
                    .or_else(|| crate::suggest::closest(&lower, KEYS.iter().copied()));
                let at_word = at.name(word, NameKind::Column);
                d.unknown.push(UnknownDirective {
                    word: word.to_string(),
                    line,
                    column: at_word.column,
                    suggestion,
                });
            }
            return Ok(false);
        }
    }
    Ok(true)
}

/// `NAME [UNIT] = EXPR`.
fn parse_let(value: &str, at: Pos<'_>) -> Result<LetSpec, String> {
    let bad = |why: &str| {
        format!(
            "`# let: {value}`: {why}; expected `# let: NAME [UNIT] = EXPRESSION`, e.g. `# let: F_lbf [lbf] = F_max`"
        )
    };
    let (left, expr) = value.split_once('=').ok_or_else(|| bad("no `=`"))?;
    let left = left.trim();
    let (name, unit) = match left.find('[') {
        Some(open) if left.ends_with(']') => (
            left[..open].trim(),
            Some(left[open + 1..left.len() - 1].trim().to_string()),
        ),
        Some(_) => return Err(bad("the unit's brackets are not closed")),
        None => (left, None),
    };
    if name.is_empty() {
        return Err(bad("no name before `=`"));
    }
    if !crate::formula::is_name(name) {
        return Err(format!(
            "`{name}` cannot name a let: a name is a letter or `_` followed by letters, digits or `_`"
        ));
    }
    let expr_trimmed = expr.trim();
    if expr_trimmed.is_empty() {
        return Err(bad("no expression after `=`"));
    }
    Ok(LetSpec {
        name: name.to_string(),
        unit,
        expr: expr_trimmed.to_string(),
        line: at.line,
        name_column: at.name(name, NameKind::Column).column,
        expr_column: at.name(expr_trimmed, NameKind::Column).column,
    })
}

/// `ID | A OP B | STATEMENT` (the statement may be left out).
fn parse_check(value: &str, at: Pos<'_>) -> Result<CheckSpec, String> {
    let mut parts = value.splitn(3, '|');
    let id = parts.next().unwrap_or("").trim();
    let expr = parts.next().map(str::trim).unwrap_or("");
    let statement = parts.next().map(str::trim).unwrap_or("");
    let ok_id = !id.is_empty()
        && id
            .bytes()
            .all(|b| b.is_ascii_alphanumeric() || b == b'_' || b == b'-' || b == b'.');
    if !ok_id || expr.is_empty() {
        return Err(format!(
            "`# check: {value}`: expected `# check: ID | A OP B | STATEMENT`, with an ID of letters, digits, `_`, `-` or `.`, e.g. `# check: riser | F_max <= 1300 [lbf] / 1.5 | the riser holds at a factor of 1.5`"
        ));
    }
    Ok(CheckSpec {
        id: id.to_string(),
        expr: expr.to_string(),
        statement: if statement.is_empty() {
            expr.to_string()
        } else {
            statement.to_string()
        },
        line: at.line,
        expr_column: at.name(expr, NameKind::Column).column,
    })
}

/// Positions inside one directive's text.
#[derive(Clone, Copy)]
struct Pos<'t> {
    text: &'t str,
    line: u64,
    base: usize,
}

impl Pos<'_> {
    /// `part` must be a sub-slice of `text`.
    fn name(&self, part: &str, kind: NameKind) -> NameAt {
        let offset = (part.as_ptr() as usize).saturating_sub(self.text.as_ptr() as usize);
        let offset = offset.min(self.text.len());
        NameAt {
            name: part.to_string(),
            kind,
            line: self.line,
            column: self.base + self.text[..offset].chars().count(),
        }
    }
}

/// `A, B = RHO`: two names (sub-slices of the text) and a correlation in
/// [−1, 1].
fn parse_correlation(value: &str) -> Result<(&str, &str, f64), String> {
    const FORM: &str = "expected `# correlation: A, B = RHO`, two dispersed inputs and a rank correlation from −1 to 1, e.g. `# correlation: t_f, CdS = 0.6`";
    let (names, rho) = value.split_once('=').ok_or_else(|| FORM.to_string())?;
    let mut it = names.split(',').map(str::trim);
    let (Some(a), Some(b), None) = (it.next(), it.next(), it.next()) else {
        return Err(FORM.into());
    };
    if a.is_empty() || b.is_empty() {
        return Err(FORM.into());
    }
    if a == b {
        return Err(format!(
            "`{a}` is correlated with itself; name two different inputs"
        ));
    }
    let text = rho.trim();
    let rho = crate::format::number::parse_number(text)
        .filter(|r| r.is_finite())
        .ok_or_else(|| format!("correlation `{text}` is not a number; {FORM}"))?;
    if !(-1.0..=1.0).contains(&rho) {
        return Err(format!("correlation {text} is outside −1 … 1; {FORM}"));
    }
    Ok((a, b, rho))
}

/// The trimmed, non-empty items of a comma list, as sub-slices.
fn split_list(v: &str) -> impl Iterator<Item = &str> {
    v.split(',').map(str::trim).filter(|s| !s.is_empty())
}

/// `COL:UNIT[, COL:UNIT…]` as trimmed sub-slices.
fn unit_pairs<'v>(v: &'v str, what: &str) -> Result<Vec<(&'v str, &'v str)>, String> {
    split_list(v)
        .map(|item| {
            // The last `:` (units have none), so a qualified column
            // `SOLVER:OUTPUT` may be named: `atmosphere.us1976:p:kPa`.
            item.rsplit_once(':')
                .map(|(c, u)| (c.trim(), u.trim()))
                .filter(|(c, u)| !c.is_empty() && !u.is_empty())
                .ok_or_else(|| {
                    format!(
                        "{what} `{item}`: expected COLUMN:UNIT[, COLUMN:UNIT…], e.g. altitude:ft"
                    )
                })
        })
        .collect()
}

/// `OUTPUT:pXX`, the digits after `p` read as a percentage with the decimal
/// point after the second digit (`p05` = 5 %, `p99865` = 99.865 %).
fn parse_design(value: &str, line: u64) -> Result<DesignSpec, String> {
    let bad = || {
        format!(
            "design `{value}`: expected OUTPUT:pXX, e.g. `E_max:p99865` (99.865 %) or `q_peak:p99`"
        )
    };
    // The last `:`, so a qualified output `SOLVER:OUTPUT` may be named.
    let (output, label) = value.rsplit_once(':').ok_or_else(bad)?;
    let (output, label) = (output.trim(), label.trim());
    if output.is_empty() {
        return Err(bad());
    }
    let probability = crate::formula::percentile_label(label).ok_or_else(bad)?;
    Ok(DesignSpec {
        output: output.to_string(),
        label: label.to_string(),
        probability,
        line,
    })
}

fn list(v: &str) -> Vec<String> {
    v.split(',')
        .map(|s| s.trim().to_string())
        .filter(|s| !s.is_empty())
        .collect()
}

fn parse_range(v: &str) -> Result<(f64, f64), String> {
    let bad = || format!("axis range `{v}`: expected LOW..HIGH with LOW < HIGH, e.g. 1..2.2");
    let (a, b) = v.split_once("..").ok_or_else(bad)?;
    let (a, b): (f64, f64) = (
        a.trim().parse().map_err(|_| bad())?,
        b.trim().parse().map_err(|_| bad())?,
    );
    if a.is_finite() && b.is_finite() && a < b {
        Ok((a, b))
    } else {
        Err(bad())
    }
}

fn parse_chart(value: &str, at: Pos<'_>) -> Result<ChartSpec, String> {
    let mut c = ChartSpec {
        line: at.line,
        ..ChartSpec::default()
    };
    let mut refs = Vec::new();
    for (i, part) in value.split('|').map(str::trim).enumerate() {
        match part.split_once('=') {
            None if i == 0 => c.title = part.to_string(),
            None => {
                return Err(format!(
                    "chart option `{part}` is not of the form key=value"
                ));
            }
            Some((k, v)) => {
                let v = v.trim();
                let mut columns = |v| {
                    for n in split_list(v) {
                        refs.push(at.name(n, NameKind::Column));
                    }
                };
                match k.trim() {
                    "x" => {
                        columns(v);
                        c.x = v.to_string();
                    }
                    "series" => {
                        refs.push(at.name(v, NameKind::Series));
                        c.series = Some(v.to_string());
                    }
                    "y" => {
                        columns(v);
                        c.y = list(v);
                    }
                    "by" => {
                        columns(v);
                        c.by = Some(v.to_string());
                    }
                    "dashed" => {
                        columns(v);
                        c.dashed = list(v);
                    }
                    "log" => match v {
                        "x" => c.log_x = true,
                        "y" => c.log_y = true,
                        "xy" | "yx" => (c.log_x, c.log_y) = (true, true),
                        _ => return Err(format!("chart option log={v}: expected x, y or xy")),
                    },
                    "xrange" => c.x_range = Some(parse_range(v)?),
                    "yrange" => c.y_range = Some(parse_range(v)?),
                    "xlabel" => c.x_label = Some(v.to_string()),
                    "ylabel" => c.y_label = Some(v.to_string()),
                    "unit" => {
                        for (col, unit) in unit_pairs(v, "chart option unit=")? {
                            refs.push(at.name(col, NameKind::Column));
                            refs.push(at.name(unit, NameKind::Unit));
                            c.units.push((col.to_string(), unit.to_string()));
                        }
                    }
                    "label" => {
                        for item in split_list(v) {
                            let (key, name) = item
                                .split_once(':')
                                .map(|(a, b)| (a.trim(), b.trim()))
                                .filter(|(a, b)| !a.is_empty() && !b.is_empty())
                                .ok_or_else(|| {
                                    format!("chart option label=`{item}`: expected VALUE:NAME[, VALUE:NAME…], e.g. label=107:BeCu")
                                })?;
                            c.labels.push((key.to_string(), name.to_string()));
                        }
                    }
                    "xmark" => {
                        for m in list(v) {
                            let x: f64 = m
                                .parse()
                                .ok()
                                .filter(|x: &f64| x.is_finite())
                                .ok_or_else(|| {
                                    format!(
                                        "chart option xmark={v}: expected numbers, e.g. xmark=80000"
                                    )
                                })?;
                            c.x_marks.push(x);
                        }
                    }
                    other => {
                        return Err(format!(
                            "unknown chart option `{other}`; {}accepted: {}",
                            crate::suggest::did_you_mean(other, CHART_OPTIONS.iter().copied()),
                            CHART_OPTIONS.join(", ")
                        ));
                    }
                }
            }
        }
    }
    if c.series.is_none() && (c.x.is_empty() || c.y.is_empty()) {
        return Err("a chart needs x=COLUMN and y=COLUMN[,COLUMN…], or series=NAME".into());
    }
    c.refs = refs;
    Ok(c)
}

/// Every chart option key.
pub const CHART_OPTIONS: &[&str] = &[
    "x", "y", "series", "by", "dashed", "log", "xrange", "yrange", "xlabel", "ylabel", "xmark",
    "unit", "label",
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn claims_directive_names_families_or_ids() {
        let mut d = Directives::default();
        parse_line(&mut d, " claims: parachute.linear, boom.erratum_T_av", 1).unwrap();
        parse_line(&mut d, " claims: parachute.linear", 2).unwrap();
        assert_eq!(d.claims, vec!["parachute.linear", "boom.erratum_T_av"]);
        for bad in [
            " claims: parachute",
            " claims: parachute.linaer",
            " claims: atmosphere.us1976",
        ] {
            let e = parse_line(&mut Directives::default(), bad, 1).unwrap_err();
            assert!(
                e.contains("unknown claims") && e.contains("heating.glide"),
                "{e}"
            );
        }
        let e = parse_line(&mut Directives::default(), " claims: parachute.linaer", 1).unwrap_err();
        assert!(e.contains("did you mean `parachute.linear`?"), "{e}");
        let e = parse_line(&mut Directives::default(), " claims: furlong", 1).unwrap_err();
        assert!(!e.contains("did you mean"), "{e}");
        let e = parse_line(&mut Directives::default(), " claims: ,", 1).unwrap_err();
        assert!(e.contains("needs a name"), "{e}");
    }

    #[test]
    fn chart_directive() {
        let mut d = Directives::default();
        assert!(
            parse_line(
                &mut d,
                " chart: Fig 2 | x=tf_T | y=M, M_approx | by=n | dashed=M_approx | log=x",
                2
            )
            .unwrap()
        );
        let c = &d.charts[0];
        assert_eq!(c.title, "Fig 2");
        assert_eq!(c.y, vec!["M", "M_approx"]);
        assert_eq!(c.by.as_deref(), Some("n"));
        assert!(c.log_x && !c.log_y);
    }

    #[test]
    fn group_directive() {
        let mut d = Directives::default();
        assert!(parse_line(&mut d, " group: Parachute Note", 1).unwrap());
        assert_eq!(d.group.as_deref(), Some("Parachute Note"));
        // Repeating the same group is harmless; a second, different one is not.
        assert!(parse_line(&mut d, " group: Parachute Note", 2).unwrap());
        let e = parse_line(&mut d, " group: Heating Note", 3).unwrap_err();
        assert!(
            e.contains("Parachute Note") && e.contains("Heating Note"),
            "{e}"
        );
        assert!(parse_line(&mut Directives::default(), " group:  ", 1).is_err());
    }

    #[test]
    fn comments_and_errors() {
        let mut d = Directives::default();
        assert!(!parse_line(&mut d, " just a comment", 1).unwrap());
        assert!(!parse_line(&mut d, " Note: a remark", 1).unwrap());
        assert!(parse_line(&mut d, " chart: t | x=a", 1).is_err());
        assert!(parse_line(&mut d, " chart: t | x=a | y=b | log=z", 1).is_err());
        assert!(parse_line(&mut d, " include: nope", 1).is_err());
        assert!(parse_line(&mut d, " chart: t | x=a | y=b | xmark=high", 1).is_err());
        assert!(parse_line(&mut d, " chart: t | x=a | y=b | xmark=80000, 1e5", 1).unwrap());
        assert_eq!(d.charts.last().unwrap().x_marks, vec![80000.0, 1e5]);
    }

    #[test]
    fn sampling_directives() {
        let mut d = Directives::default();
        for line in [
            "samples: 100",
            "seed: 7",
            "sampling: LHS",
            "design: E_max:p99865",
            "design: q:p05",
        ] {
            assert!(parse_line(&mut d, line, 1).unwrap(), "{line}");
        }
        assert_eq!(
            (d.samples, d.seed, d.sampling),
            (Some(100), Some(7), Sampling::Lhs)
        );
        assert_eq!(d.design[0].probability, 0.99865);
        assert_eq!(d.design[1].probability, 0.05);
        for bad in [
            "samples: 0",
            "samples: -3",
            "samples: 1e3",
            "seed: x",
            "sampling: sobol",
            "design: E_max",
            "design: E_max:99",
            "design: E_max:p9",
            "design: :p99",
            "design: E:p00",
        ] {
            assert!(parse_line(&mut d, bad, 1).is_err(), "{bad}");
        }
    }
}
