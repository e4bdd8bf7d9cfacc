//! The automatic figure of a matrix that declares no `# chart:`.
//!
//! An engineer's first matrix is often a sweep and nothing else: a few rows,
//! one input stepped, no directive. Its page should still show the curve. The
//! rule, applied only when the matrix has no `# chart:` and no dispersion
//! section (which has figures of its own):
//!
//! * An input *sweeps* when its cases hold two or more distinct values.
//! * When exactly one **numeric** input sweeps, it is the x axis. The y axis
//!   is the matrix's `# columns:` outputs, or else its first
//!   [`FIRST_OUTPUTS`] outputs: one figure per output, at most
//!   [`MAX_FIGURES`], so that no axis mixes two quantities (a force and a
//!   time, or two unrelated ratios) and a legend names only curves. Every other
//!   sweeping input (a choice such as `method`, a flag, or the solver when
//!   the matrix has several) gives one curve per value: the chart's `by`.
//! * When two or more numeric inputs sweep, no figure is guessed: which one
//!   is the x axis is the engineer's choice. The page names them and gives the
//!   `# chart:` line that would draw the one with the most values against
//!   the others.
//!
//! The specs built here are ordinary [`ChartSpec`]s, drawn by the same code
//! as a declared chart; the page labels them as automatic and shows the
//! `# chart:` line each one stands for, to copy and edit.

use crate::batch::MatrixResults;
use crate::matrix::directives::ChartSpec;
use crate::solver::ParamKind;
use std::collections::HashSet;

use super::BY_SOLVER;

/// Outputs charted when the matrix declares no `# columns:`.
pub const FIRST_OUTPUTS: usize = 3;
/// Figures drawn at most (one per charted output).
pub const MAX_FIGURES: usize = 4;
/// Distinct values counted per input, at most: enough to tell a sweep from a
/// constant and to rank sweeps, with memory bounded for 10⁷ cases.
const COUNT_CAP: usize = 10_000;

/// What the automatic rule gives for one matrix.
#[derive(Debug, Clone, PartialEq)]
pub enum Automatic {
    /// The matrix declares its own charts, has a dispersion section, or
    /// sweeps nothing: no automatic figure and nothing to say.
    None,
    /// Figures to draw, with the one swept input they are drawn against.
    Charts { x: String, specs: Vec<ChartSpec> },
    /// Two or more numeric inputs sweep: their names (most values first) and
    /// the `# chart:` line that would draw them.
    Suggest { swept: Vec<String>, line: String },
}

/// An input column that takes several values across the cases.
struct Swept<'r> {
    name: &'r str,
    numeric: bool,
    /// Distinct values, capped at [`COUNT_CAP`].
    values: usize,
}

/// The automatic figures of `r` (see the module doc).
pub fn automatic(r: &MatrixResults) -> Automatic {
    let m = &r.matrix;
    if !m.directives.charts.is_empty() || !m.sample_groups.is_empty() || m.cases.len() < 2 {
        return Automatic::None;
    }
    let swept = swept_inputs(r);
    let numeric: Vec<&Swept> = swept.iter().filter(|s| s.numeric).collect();
    let mut by: Vec<&str> = swept
        .iter()
        .filter(|s| !s.numeric)
        .map(|s| s.name)
        .collect();
    if m.solvers.len() > 1 {
        by.push(BY_SOLVER);
    }
    let outputs = charted_outputs(r);
    match numeric.as_slice() {
        [] => Automatic::None,
        [x] => {
            if outputs.is_empty() {
                return Automatic::None;
            }
            let specs = outputs
                .iter()
                .take(MAX_FIGURES)
                .map(|y| spec(x.name, &[y], &by))
                .collect();
            Automatic::Charts {
                x: x.name.to_string(),
                specs,
            }
        }
        several => {
            let mut ranked: Vec<&Swept> = several.to_vec();
            // Most values first; the column order breaks ties (stable sort).
            ranked.sort_by_key(|s| std::cmp::Reverse(s.values));
            let x = ranked[0].name;
            let mut line_by: Vec<&str> = ranked[1..].iter().map(|s| s.name).collect();
            line_by.extend(by.iter().copied());
            let line = match outputs.first() {
                Some(y) => spec(x, &[y], &line_by).directive(),
                None => String::new(),
            };
            Automatic::Suggest {
                swept: ranked.iter().map(|s| s.name.to_string()).collect(),
                line,
            }
        }
    }
}

/// The inputs whose cases hold two or more distinct values, in column order.
fn swept_inputs(r: &MatrixResults) -> Vec<Swept<'_>> {
    let n = r.matrix.cases.len();
    let mut out = Vec::new();
    for c in &r.matrix.columns {
        let Some(col) = r.column(&c.name) else {
            continue;
        };
        let mut seen: HashSet<u64> = HashSet::new();
        for i in 0..n {
            if let Some(v) = r.value_at(i, &col) {
                seen.insert(v.to_bits());
                if seen.len() >= COUNT_CAP {
                    break;
                }
            }
        }
        if seen.len() >= 2 {
            out.push(Swept {
                name: &c.name,
                numeric: matches!(c.kind, ParamKind::Number(_) | ParamKind::Integer),
                values: seen.len(),
            });
        }
    }
    out
}

/// The outputs to chart: the `# columns:` that are outputs, else the first
/// [`FIRST_OUTPUTS`] outputs.
fn charted_outputs(r: &MatrixResults) -> Vec<&str> {
    let outputs = &r.outputs;
    match &r.matrix.directives.columns {
        Some(declared) => declared
            .iter()
            .filter_map(|d| outputs.iter().find(|o| *o.name == **d))
            .map(|o| &*o.name)
            .collect(),
        None => outputs
            .iter()
            .take(FIRST_OUTPUTS)
            .map(|o| &*o.name)
            .collect(),
    }
}

fn spec(x: &str, ys: &[&str], by: &[&str]) -> ChartSpec {
    ChartSpec {
        title: format!("{} vs {x}", ys.join(", ")),
        x: x.to_string(),
        y: ys.iter().map(|y| y.to_string()).collect(),
        by: (!by.is_empty()).then(|| by.join(",")),
        ..ChartSpec::default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn solved(body: &str) -> MatrixResults {
        crate::batch::testing::solve_csv("a.csv", body)
    }

    fn charts(a: Automatic) -> (String, Vec<ChartSpec>) {
        match a {
            Automatic::Charts { x, specs } => (x, specs),
            other => panic!("expected charts, got {other:?}"),
        }
    }

    #[test]
    fn one_swept_number_is_the_x_axis_and_each_output_a_figure() {
        let r = solved("case,solver,n [-],tf_T [-]\na,parachute.linear,2,lin:1:3:5\n");
        let (x, specs) = charts(automatic(&r));
        assert_eq!(x, "tf_T");
        let first: Vec<&str> = r
            .outputs
            .iter()
            .take(FIRST_OUTPUTS)
            .map(|o| &*o.name)
            .collect();
        let ys: Vec<&str> = specs.iter().map(|s| s.y[0].as_str()).collect();
        assert_eq!(ys, first, "one figure per output, in output order");
        assert!(specs.iter().all(|s| s.y.len() == 1 && s.by.is_none()));
        assert_eq!(
            specs[0].directive(),
            format!("# chart: {} vs tf_T | x=tf_T | y={}", first[0], first[0])
        );
    }

    #[test]
    fn declared_columns_choose_the_outputs() {
        let r = solved(
            "# columns: tf_T, dt_T, M\ncase,solver,n [-],tf_T [-]\na,parachute.linear,2,lin:1:3:5\n",
        );
        let (_, specs) = charts(automatic(&r));
        let ys: Vec<&str> = specs.iter().map(|s| s.y[0].as_str()).collect();
        assert_eq!(ys, ["dt_T", "M"], "inputs among # columns: are not charted");
    }

    #[test]
    fn other_swept_inputs_give_the_curves() {
        let r = solved(
            "case,solver,method,alpha [deg]\na,heating.glide,eckert;spalding_chi,lin:10:50:3\n",
        );
        let (x, specs) = charts(automatic(&r));
        assert_eq!(x, "alpha");
        assert_eq!(specs[0].by.as_deref(), Some("method"));
    }

    #[test]
    fn several_swept_numbers_are_named_not_guessed() {
        let r = solved("case,solver,n [-],tf_T [-]\na,parachute.linear,1;2,lin:1:3:5\n");
        match automatic(&r) {
            Automatic::Suggest { swept, line } => {
                assert_eq!(swept, ["tf_T", "n"], "most values first");
                assert!(
                    line.contains("| x=tf_T |") && line.ends_with("| by=n"),
                    "{line}"
                );
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn no_figure_for_a_declared_chart_a_constant_or_one_case() {
        let declared = solved(
            "# chart: M | x=tf_T | y=M\ncase,solver,n [-],tf_T [-]\na,parachute.linear,2,lin:1:3:5\n",
        );
        assert_eq!(automatic(&declared), Automatic::None);
        let constant =
            solved("case,solver,n [-],tf_T [-]\na,parachute.linear,2,2\nb,parachute.linear,2,2\n");
        assert_eq!(automatic(&constant), Automatic::None);
        let one = solved("case,solver,n [-],tf_T [-]\na,parachute.linear,2,2\n");
        assert_eq!(automatic(&one), Automatic::None);
    }
}
