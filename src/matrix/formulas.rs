//! `# let:` derived columns and `# check:` requirements, compiled once per
//! matrix when it is read: names resolved against each solver's inputs and
//! outputs (and earlier lets), dimensions checked, the declared unit checked.
//! Batch evaluates the lets per case ([`Formulas::apply`]); the claims layer
//! evaluates the checks over the solved cases.
//!
//! Each solver of a matrix gets its own slot layout ([`Layout`]): its
//! parameters (numbers, integers and booleans; choices are not values), then
//! its outputs, then the lets in file order. A let or check is compiled once
//! per solver, so a row reads its own solver's columns.

use super::directives::{Directives, UnitChoice};
use crate::formula::{self, Compiled, FormulaError, Requirement, Scope};
use crate::solver::{ParamKind, Solver, SolverRef, Text, Value};
use crate::units::{self, Conversion};

/// A formula problem at a place in the file: 1-based line, character
/// column and width in that line.
#[derive(Debug, Clone, PartialEq)]
pub struct Located {
    pub line: u64,
    pub column: usize,
    pub width: usize,
    pub message: String,
    pub help: Option<String>,
}

/// Where one solver's values sit in the slots of its formulas.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Layout {
    /// (parameter index, slot).
    pub inputs: Vec<(usize, usize)>,
    /// (output index, slot).
    pub outputs: Vec<(usize, usize)>,
    /// The slot of let `j` is `lets_from + j`.
    pub lets_from: usize,
    /// Slots in all: `lets_from` + the number of lets.
    pub width: usize,
    /// The name in each slot, for messages.
    pub names: Vec<Text>,
}

/// One `# let:` column.
#[derive(Debug, Clone, PartialEq)]
pub struct Let {
    pub name: Text,
    /// The unit of its results column: the SI (default) unit of its dimension.
    pub unit: Text,
    /// The unit written in the directive (the page's display unit).
    pub declared: String,
    pub line: u64,
    /// Compiled per solver of the matrix.
    pub per_solver: Vec<Compiled>,
}

/// One `# check:` requirement.
#[derive(Debug, Clone, PartialEq)]
pub struct Check {
    pub id: String,
    pub statement: String,
    /// The requirement as written (`F_lbf <= 1300 [lbf] / 1.5`).
    pub expr: String,
    pub line: u64,
    /// Compiled per solver of the matrix.
    pub per_solver: Vec<Requirement>,
    /// The columns it reads (inputs, outputs, lets), in slot order, for
    /// placing it beside the figure that charts them.
    pub columns: Vec<String>,
    /// The unit its values and margin are shown in, and from SI to it.
    pub unit: String,
    pub conversion: Conversion,
}

/// The compiled formulas of a matrix.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Formulas {
    pub lets: Vec<Let>,
    pub checks: Vec<Check>,
    /// Per solver of the matrix.
    pub layouts: Vec<Layout>,
}

/// Where a solver's value for a case is absent: the case left an optional
/// input empty, or the solver does not give the output for it.
const ABSENT: f64 = f64::NAN;

impl Formulas {
    pub fn is_empty(&self) -> bool {
        self.lets.is_empty() && self.checks.is_empty()
    }

    /// Fill `slots` with the values of a case of solver `s`: its inputs
    /// (SI), its solver's outputs (`values`, SI), then its lets, each
    /// computed in file order and appended to `values`. A let that reads an
    /// absent value is absent (`None`); one that is not finite otherwise is
    /// the case's error, naming the let.
    pub fn apply(
        &self,
        s: usize,
        inputs: &[Option<Value>],
        values: &mut Vec<Option<f64>>,
        slots: &mut Vec<f64>,
    ) -> Result<(), String> {
        let layout = &self.layouts[s];
        self.fill(s, inputs, |k| values.get(k).copied().flatten(), slots);
        for (j, l) in self.lets.iter().enumerate() {
            let code = &l.per_solver[s];
            let v = code.eval(slots);
            let slot = layout.lets_from + j;
            if v.is_finite() {
                slots[slot] = v;
                values.push(Some(v));
                continue;
            }
            let absent: Vec<&str> = code
                .slots()
                .iter()
                .filter(|k| slots[k.index()].is_nan())
                .map(|k| &*layout.names[k.index()])
                .collect();
            if absent.is_empty() {
                let read: Vec<String> = code
                    .slots()
                    .iter()
                    .map(|k| {
                        format!(
                            "{} = {}",
                            layout.names[k.index()],
                            crate::format::number::fmt_num(slots[k.index()])
                        )
                    })
                    .collect();
                return Err(format!(
                    "let `{}` (line {}) is {} for this case{}",
                    l.name,
                    l.line,
                    if v.is_nan() {
                        "not a number"
                    } else {
                        "infinite"
                    },
                    if read.is_empty() {
                        String::new()
                    } else {
                        format!(", from {} (SI)", read.join(", "))
                    }
                ));
            }
            slots[slot] = ABSENT;
            values.push(None);
        }
        Ok(())
    }

    /// The slots of a case of solver `s`: its inputs, and its outputs and
    /// lets where `output(k)` (k indexes the solver's outputs, then the lets)
    /// gives them; absent otherwise.
    pub fn fill(
        &self,
        s: usize,
        inputs: &[Option<Value>],
        output: impl Fn(usize) -> Option<f64>,
        slots: &mut Vec<f64>,
    ) {
        let layout = &self.layouts[s];
        slots.clear();
        slots.resize(layout.width, ABSENT);
        for &(p, slot) in &layout.inputs {
            slots[slot] = match inputs.get(p).copied().flatten() {
                Some(Value::Number(v)) => v,
                Some(Value::Integer(v)) => v as f64,
                Some(Value::Bool(b)) => f64::from(u8::from(b)),
                _ => ABSENT,
            };
        }
        for &(k, slot) in &layout.outputs {
            slots[slot] = output(k).unwrap_or(ABSENT);
        }
    }

    /// The slots of a solved case of solver `s` that declares `n_outputs`
    /// outputs: [`Formulas::fill`], then its lets from `output(n_outputs + j)`.
    pub fn fill_solved(
        &self,
        s: usize,
        n_outputs: usize,
        inputs: &[Option<Value>],
        output: impl Fn(usize) -> Option<f64>,
        slots: &mut Vec<f64>,
    ) {
        self.fill(s, inputs, &output, slots);
        let layout = &self.layouts[s];
        for j in 0..self.lets.len() {
            slots[layout.lets_from + j] = output(n_outputs + j).unwrap_or(ABSENT);
        }
    }
}

/// Compile the matrix's lets and checks for its solvers. `sampled` allows
/// statistics (`p99(F)`) in checks. Each let's declared unit becomes the
/// display unit of its column unless `# units:` chose one.
pub fn compile(
    directives: &mut Directives,
    solvers: &[SolverRef],
    sampled: bool,
) -> Result<Formulas, Located> {
    let mut out = Formulas::default();
    if directives.lets.is_empty() && directives.checks.is_empty() {
        return Ok(out);
    }
    let mut scopes = Vec::with_capacity(solvers.len());
    for solver in solvers {
        let (scope, layout) = solver_scope(&**solver);
        scopes.push(scope);
        out.layouts.push(layout);
    }
    let taken = |name: &str| {
        solvers.iter().find(|s| {
            s.params().iter().any(|p| p.name == name) || s.outputs().iter().any(|o| o.name == name)
        })
    };
    let prefix = |s: usize| {
        if solvers.len() > 1 {
            format!("in rows of {}: ", solvers[s].name())
        } else {
            String::new()
        }
    };
    for spec in &directives.lets {
        let at_name = |message: String, help: Option<String>| Located {
            line: spec.line,
            column: spec.name_column,
            width: spec.name.chars().count().max(1),
            message,
            help,
        };
        if let Some(s) = taken(&spec.name) {
            return Err(at_name(
                format!(
                    "let `{}` would name a second column `{}`: {} has one",
                    spec.name,
                    spec.name,
                    s.name()
                ),
                Some("give the let a name of its own, e.g. `F_lbf`".into()),
            ));
        }
        let unit = spec.unit.as_deref().unwrap_or("");
        let mut per_solver = Vec::with_capacity(solvers.len());
        let mut exps = [0i8; 5];
        for (s, scope) in scopes.iter().enumerate() {
            let code = formula::compile(&spec.expr, scope)
                .map_err(|e| later_let(e, directives, spec.line))
                .map_err(|e| at_expr(e, &spec.expr, spec.line, spec.expr_column, &prefix(s)))?;
            formula::check_declared(&code, unit)
                .map_err(|e| at_expr(e, &spec.expr, spec.line, spec.expr_column, &prefix(s)))?;
            exps = code.dimension();
            per_solver.push(code);
        }
        for scope in &mut scopes {
            scope
                .add(&spec.name, exps)
                .map_err(|e| at_name(e.to_string(), None))?;
        }
        for layout in &mut out.layouts {
            layout.names.push(Text::Owned(spec.name.clone()));
            layout.width += 1;
        }
        let results_unit = results_unit(exps);
        if !unit.is_empty()
            && unit != &*results_unit
            && !directives.units.iter().any(|u| u.column == spec.name)
        {
            directives.units.push(UnitChoice {
                column: spec.name.clone(),
                unit: unit.to_string(),
            });
        }
        out.lets.push(Let {
            name: Text::Owned(spec.name.clone()),
            unit: results_unit,
            declared: unit.to_string(),
            line: spec.line,
            per_solver,
        });
    }
    for spec in &directives.checks {
        let mut per_solver = Vec::with_capacity(solvers.len());
        for (s, scope) in scopes.iter().enumerate() {
            let r = formula::compile_requirement(&spec.expr, scope, sampled)
                .map_err(|e| later_let(e, directives, spec.line))
                .map_err(|e| at_expr(e, &spec.expr, spec.line, spec.expr_column, &prefix(s)))?;
            if !r.statistics.is_empty() {
                let layout = &out.layouts[s];
                let stat_from = layout.width;
                let plain = r
                    .comparison
                    .lhs
                    .slots()
                    .iter()
                    .chain(r.comparison.rhs.slots())
                    .map(|k| k.index())
                    .find(|&k| k < stat_from && !layout.inputs.iter().any(|&(_, i)| i == k));
                if let Some(k) = plain {
                    let name = &layout.names[k];
                    return Err(Located {
                        line: spec.line,
                        column: spec.expr_column,
                        width: spec.expr.chars().count().max(1),
                        message: format!(
                            "{}this check compares statistics of the samples, and `{name}` is a value of each sample",
                            prefix(s)
                        ),
                        help: Some(format!(
                            "use a statistic of it, e.g. `p99865({name})` or `mean({name})`, or check it per sample in a separate `# check:`"
                        )),
                    });
                }
            }
            per_solver.push(r);
        }
        let first = &per_solver[0];
        let names = &out.layouts[0].names;
        let mut columns: Vec<String> = Vec::new();
        let read = first
            .comparison
            .lhs
            .slots()
            .iter()
            .chain(first.comparison.rhs.slots())
            .map(|k| k.index())
            .chain(first.statistics.iter().map(|st| st.column.index()));
        for k in read {
            if let Some(n) = names.get(k)
                && !columns.iter().any(|c| c == n)
            {
                columns.push(n.to_string());
            }
        }
        let exps = first.comparison.lhs.dimension();
        let (unit, conversion) = check_unit(exps, &columns, directives);
        out.checks.push(Check {
            id: spec.id.clone(),
            statement: spec.statement.clone(),
            expr: spec.expr.clone(),
            line: spec.line,
            per_solver,
            columns,
            unit,
            conversion,
        });
    }
    Ok(out)
}

/// The scope of one solver's formulas and its slot layout: parameters
/// that hold numbers (a choice is not a value), then outputs. Names a
/// formula cannot use (`t_f/T`, or the constant names `e`, `pi`, `g0`,
/// `sigma`) are left out.
fn solver_scope(solver: &dyn Solver) -> (Scope, Layout) {
    let mut scope = Scope::new();
    let mut layout = Layout::default();
    for (p, spec) in solver.params().iter().enumerate() {
        let exps = match &spec.kind {
            ParamKind::Number(d) => d.exps,
            ParamKind::Integer | ParamKind::Bool => [0; 5],
            ParamKind::Choice(_) => continue,
        };
        if let Ok(slot) = scope.add(&spec.name, exps) {
            layout.inputs.push((p, slot.index()));
            layout.names.push(spec.name.clone());
        }
    }
    for (k, o) in solver.outputs().iter().enumerate() {
        let exps = units::parse(&o.unit).map_or([0; 5], |(e, _)| e);
        if let Ok(slot) = scope.add(&o.name, exps) {
            layout.outputs.push((k, slot.index()));
            layout.names.push(o.name.clone());
        }
    }
    layout.lets_from = scope.len();
    layout.width = scope.len();
    (scope, layout)
}

/// The unit of a let's results column: its dimension's default unit (SI,
/// degrees for angles, as for inputs), or the SI unit built from the
/// exponents for a dimension casebook has no name for.
pub fn results_unit(exps: [i8; 5]) -> Text {
    match units::dims::by_exps(exps) {
        Some(d) => Text::Borrowed(d.default_unit),
        None => Text::Owned(units::si_symbol(exps)),
    }
}

/// The unit a check's values are shown in: the declared unit of the first
/// let it reads of its dimension, else the display unit `# units:` gives
/// such a column, else the SI unit.
fn check_unit(exps: [i8; 5], columns: &[String], d: &Directives) -> (String, Conversion) {
    let of_dimension = |u: &str| {
        units::parse(u)
            .ok()
            .filter(|(e, _)| *e == exps)
            .map(|(_, c)| (u.to_string(), c))
    };
    for c in columns {
        if let Some(found) = d
            .units
            .iter()
            .find(|u| u.column == *c)
            .and_then(|u| of_dimension(&u.unit))
        {
            return found;
        }
    }
    let si = results_unit(exps);
    of_dimension(&si).unwrap_or((si.to_string(), Conversion::IDENTITY))
}

/// An unknown name that a later `# let:` defines gets a message that says so.
fn later_let(e: FormulaError, d: &Directives, line: u64) -> FormulaError {
    if let Some(name) = e.unknown_name.as_deref()
        && let Some(l) = d.lets.iter().find(|l| l.name == name && l.line >= line)
    {
        return FormulaError {
            message: format!(
                "`{name}` is the let on line {}, which comes after this line",
                l.line
            ),
            help: Some("lets are computed in file order: move that `# let:` above this one".into()),
            ..e
        };
    }
    e
}

/// A formula error at its place in the line: the expression starts at
/// character column `column`.
fn at_expr(e: FormulaError, text: &str, line: u64, column: usize, prefix: &str) -> Located {
    let start = text.get(..e.span.0).map_or(0, |t| t.chars().count());
    let width = e.snippet(text).chars().count().max(1);
    Located {
        line,
        column: column + start,
        width,
        message: format!("{prefix}{}", e.message),
        help: e.help,
    }
}
