//! Directive references checked against the solvers' declarations: a chart,
//! `# units:` or `# columns:` directive that names a column, series or unit
//! the matrix does not have is a file error, found by `casebook check` before
//! anything is solved — not a gap discovered while drawing the report.

use super::Matrix;
use super::directives::{NameAt, NameKind};
use crate::solver::{ParamKind, SolverRef, Text};
use crate::units;

/// One bad reference: where, what is wrong, and what would be accepted.
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    pub at: NameAt,
    pub message: String,
    pub help: String,
}

/// The columns a directive may name and each one's dimension (exponents), or
/// `None` for a non-numeric column (choice, integer, bool).
fn known_columns(m: &Matrix) -> Vec<(Text, Option<[i8; 5]>)> {
    let mut out: Vec<(Text, Option<[i8; 5]>)> = m
        .columns
        .iter()
        .map(|c| {
            let exps = match &c.kind {
                ParamKind::Number(d) => Some(d.exps),
                _ => None,
            };
            (c.name.clone(), exps)
        })
        .collect();
    for o in m.output_names() {
        let exps = units::parse(&o.unit).ok().map(|(e, _)| e);
        out.push((o.name, exps));
    }
    // `by=solver` draws one curve per solver.
    out.push((Text::Borrowed("solver"), None));
    out
}

/// Check every name the matrix's directives refer to; the first problem in
/// file order, if any.
pub fn check(m: &Matrix) -> Result<(), Problem> {
    let known = known_columns(m);
    let names: Vec<&str> = known.iter().map(|(n, _)| &**n).collect();
    let series: Vec<&str> = m
        .solvers
        .iter()
        .flat_map(|s| s.series().iter().map(|n| &**n))
        .collect();
    let mut refs: Vec<&NameAt> = m
        .directives
        .charts
        .iter()
        .flat_map(|c| &c.refs)
        .chain(&m.directives.refs)
        .collect();
    refs.sort_by_key(|r| (r.line, r.column));
    // A unit refers to the column named just before it on the same line.
    let mut last_column: Option<[i8; 5]> = None;
    for r in refs {
        match r.kind {
            NameKind::Column => {
                let Some((_, exps)) = known.iter().find(|(n, _)| *n == r.name) else {
                    return Err(Problem {
                        at: r.clone(),
                        message: format!(
                            "directive names column `{}`, which this matrix does not have",
                            r.name
                        ),
                        help: format!(
                            "{}columns of this matrix (inputs and outputs of {}): {}",
                            crate::suggest::did_you_mean(&r.name, names.iter().copied()),
                            solver_names(&m.solvers),
                            names.join(", ")
                        ),
                    });
                };
                last_column = Some(exps.unwrap_or([0; 5]));
            }
            NameKind::Series => {
                if !series.contains(&r.name.as_str()) {
                    return Err(Problem {
                        at: r.clone(),
                        message: format!(
                            "chart names series `{}`, which no solver of this matrix returns",
                            r.name
                        ),
                        help: if series.is_empty() {
                            "this matrix's solvers return no series; chart columns with x=COL | y=COL".into()
                        } else {
                            format!(
                                "{}series: {}",
                                crate::suggest::did_you_mean(&r.name, series.iter().copied()),
                                series.join(", ")
                            )
                        },
                    });
                }
            }
            NameKind::Unit => {
                let expected = last_column.unwrap_or([0; 5]);
                let dim = units::describe(expected);
                let accepted = units::dims::by_exps(expected)
                    .map(|d| d.common_units.join(", "))
                    .unwrap_or_default();
                match units::parse(&r.name) {
                    Ok((exps, _)) if exps == expected => {}
                    Ok((exps, _)) => {
                        return Err(Problem {
                            at: r.clone(),
                            message: format!(
                                "unit `{}` measures {}, but the column is a {dim}",
                                r.name,
                                units::describe(exps)
                            ),
                            help: format!("accepted units for {dim}: {accepted}"),
                        });
                    }
                    Err(e) => {
                        // A near miss among the column's own units first.
                        let own = units::dims::by_exps(expected).and_then(|d| {
                            crate::suggest::closest(&r.name, d.common_units.iter().copied())
                        });
                        let hint = match own {
                            Some(u) => format!("did you mean `{u}`? "),
                            None => e.did_you_mean(),
                        };
                        return Err(Problem {
                            at: r.clone(),
                            message: format!("{e}"),
                            help: format!("{hint}accepted units for {dim}: {accepted}"),
                        });
                    }
                }
            }
        }
    }
    Ok(())
}

fn solver_names(solvers: &[SolverRef]) -> String {
    solvers
        .iter()
        .map(|s| s.name())
        .collect::<Vec<_>>()
        .join(", ")
}

#[cfg(test)]
mod tests {
    use crate::matrix::{FileError, parse};
    use std::path::Path;

    const ROWS: &str = "case,solver,n,tf_T\nc,parachute.linear,2,3\n";

    fn err(directive: &str) -> FileError {
        parse(
            Path::new("r.csv"),
            format!("{directive}\n{ROWS}").as_bytes(),
            &Default::default(),
        )
        .unwrap_err()
    }

    #[test]
    fn unknown_chart_column_points_at_the_name() {
        let e = err("# chart: M | x=tf_T | y=M,Mx | by=n");
        assert_eq!(e.position(), "r.csv:1:27", "{e}");
        assert!(e.message.contains("column `Mx`"), "{e}");
        assert!(e.help.as_deref().unwrap().contains("M_approx"), "{e:?}");
    }

    #[test]
    fn unknown_series_and_case_are_errors() {
        let e = err("# chart: t | series=E_history");
        assert_eq!(e.position(), "r.csv:1:21", "{e}");
        assert!(e.message.contains("series `E_history`"));
        // `case` is a meta column, not a chartable one.
        let e = err("# chart: t | x=tf_T | y=M | by=case");
        assert_eq!(e.position(), "r.csv:1:32", "{e}");
    }

    #[test]
    fn units_directive_is_checked() {
        let e = err("#  units: tf_T:-, nope:ft");
        assert_eq!(e.position(), "r.csv:1:19", "{e}");
        let e = err("# units: M_approx:ft");
        assert_eq!(e.position(), "r.csv:1:19", "{e}");
        assert!(e.message.contains("measures length"), "{e}");
        let e = err("# units: t_max:fortnight");
        assert_eq!(e.position(), "r.csv:1:16", "{e}");
        assert!(e.help.as_deref().unwrap().contains("ms"), "{e:?}");
        let e = err("# chart: t | x=tf_T | y=t_max | unit=t_max:kg");
        assert_eq!(e.position(), "r.csv:1:44", "{e}");
    }

    #[test]
    fn good_references_pass() {
        let ok = format!(
            "# units: t_max:ms\n# columns: n, M\n# chart: M | x=tf_T | y=M,M_approx | by=n | dashed=M_approx | unit=t_max:s\n{ROWS}"
        );
        let m = parse(Path::new("r.csv"), ok.as_bytes(), &Default::default()).unwrap();
        assert_eq!(m.directives.units[0].unit, "ms");
    }
}
