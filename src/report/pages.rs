//! HTML pages from minijinja templates. Templates are compiled into the binary
//! (`include_str!`) and can be overridden with `--templates DIR`; auto-escaping
//! is on for every `.html` template, so text from CSV files is always escaped.

use super::table::{self, Cell, RowMaker};
use crate::batch::MatrixResults;
use crate::claims::Status;
use crate::run::{Run, display_path};
use minijinja::{Environment, Value, context};
use std::path::Path;

/// Rows shown in a matrix page's table; the rest are in results.csv.
pub const MAX_TABLE_ROWS: usize = 500;
/// Failed cases listed on a matrix page.
pub const MAX_ERROR_ROWS: usize = 200;

const BUILTIN: &[(&str, &str)] = &[
    ("style.css", include_str!("../../templates/style.css")),
    ("base.html", include_str!("../../templates/base.html")),
    ("index.html", include_str!("../../templates/index.html")),
    ("matrix.html", include_str!("../../templates/matrix.html")),
    ("diff.html", include_str!("../../templates/diff.html")),
    (
        "includes/parachute-table1.html",
        include_str!("../../templates/includes/parachute-table1.html"),
    ),
    (
        "includes/parachute-fig2.html",
        include_str!("../../templates/includes/parachute-fig2.html"),
    ),
    (
        "includes/boom-erratum.html",
        include_str!("../../templates/includes/boom-erratum.html"),
    ),
    (
        "includes/heating-methods.html",
        include_str!("../../templates/includes/heating-methods.html"),
    ),
    (
        "includes/heating-data-ranges.html",
        include_str!("../../templates/includes/heating-data-ranges.html"),
    ),
    (
        "includes/parachute-fig3.html",
        include_str!("../../templates/includes/parachute-fig3.html"),
    ),
    (
        "includes/heating-fig2.html",
        include_str!("../../templates/includes/heating-fig2.html"),
    ),
    (
        "includes/dispersion.html",
        include_str!("../../templates/includes/dispersion.html"),
    ),
];

/// The template environment: built-ins, each replaced by `DIR/NAME` when a
/// template folder is given and holds that file.
pub fn environment(dir: Option<&Path>) -> Result<Environment<'static>, String> {
    let mut env = Environment::new();
    // Auto-escaping as usual, and control characters (terminal escapes from a
    // CSV cell, say) are not valid in HTML: replace them first.
    env.set_formatter(|out, state, value| match value.as_str() {
        Some(s) if s.chars().any(|c| c.is_control() && c != '\n' && c != '\t') => {
            let clean = crate::report::escape::terminal(s);
            minijinja::escape_formatter(out, state, &Value::from(clean))
        }
        _ => minijinja::escape_formatter(out, state, value),
    });
    for (name, src) in BUILTIN {
        let text = match dir.map(|d| d.join(name)).filter(|p| p.is_file()) {
            Some(p) => std::fs::read_to_string(&p)
                .map_err(|e| format!("cannot read template {}: {e}", p.display()))?,
            None => src.to_string(),
        };
        env.add_template_owned(name.to_string(), text)
            .map_err(|e| format!("template {name}: {e}"))?;
    }
    Ok(env)
}

/// The report's stylesheet (built in, or `style.css` of the templates folder).
pub fn stylesheet(env: &Environment<'_>) -> Result<String, String> {
    env.get_template("style.css")
        .map(|t| t.source().to_string())
        .map_err(|e| format!("style.css: {e}"))
}

/// Six significant digits for reading; the CSV keeps every digit.
pub fn fmt_sig(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if (1e-4..1e6).contains(&a) {
        let digits = 5 - a.log10().floor() as i32;
        let s = format!("{v:.*}", digits.max(0) as usize);
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    } else {
        let s = format!("{v:.5e}");
        match s.split_once('e') {
            Some((m, e)) => {
                let m = if m.contains('.') {
                    m.trim_end_matches('0').trim_end_matches('.')
                } else {
                    m
                };
                format!("{m}e{e}")
            }
            None => s,
        }
    }
}

fn cell_text(c: &Cell<'_>) -> (String, bool) {
    match *c {
        Cell::Empty => (String::new(), false),
        Cell::Text(t) => (t.to_string(), false),
        Cell::Number(v) => (fmt_sig(v), true),
        Cell::Integer(v) => (v.to_string(), true),
        Cell::Bool(b) => (b.to_string(), false),
    }
}

fn inputs_footer(run: &Run) -> Vec<Value> {
    run.matrices
        .iter()
        .map(|m| context! { file => display_path(&m.matrix.path), sha256 => m.matrix.sha256.clone() })
        .collect()
}

fn status_class(s: Status) -> &'static str {
    match s {
        Status::Pass => "pass",
        Status::Fail => "fail",
        Status::Info => "info",
        Status::NotEvaluated => "not-evaluated",
    }
}

/// The index page.
pub fn index(env: &Environment<'_>, run: &Run, generated: Option<&str>) -> Result<String, String> {
    let matrices: Vec<Value> = run
        .matrices
        .iter()
        .map(|m| {
            context! {
                name => m.matrix.name.clone(),
                href => format!("{}/", crate::run::report_name(&m.matrix.name)),
                title => m.matrix.directives.title.clone().unwrap_or_default(),
                solvers => m.matrix.solvers.iter().map(|s| s.name()).collect::<Vec<_>>().join(", "),
                cases => m.matrix.cases.len(),
                ok => m.ok_count(),
                error => m.error_count(),
            }
        })
        .collect();
    let claims: Vec<Value> = run
        .claims
        .iter()
        .map(|c| {
            context! {
                id => c.id, source => c.source, statement => c.statement, check => c.check,
                status => c.status.as_str(), status_class => status_class(c.status), detail => c.detail.clone(),
            }
        })
        .collect();
    let failed_files: Vec<Value> = run
        .failed_files
        .iter()
        .map(|f| context! { position => f.position(), message => f.message.clone() })
        .collect();
    let count = |s: Status| run.claims.iter().filter(|c| c.status == s).count();
    env.get_template("index.html")
        .and_then(|t| {
            t.render(context! {
                title => "casebook report",
                root => "",
                version => env!("CARGO_PKG_VERSION"),
                generated => generated,
                inputs => inputs_footer(run),
                matrices => matrices,
                failed_files => failed_files,
                claims => claims,
                claims_pass => count(Status::Pass),
                claims_fail => count(Status::Fail),
                claims_other => count(Status::Info) + count(Status::NotEvaluated),
                total_cases => run.case_count(),
                total_ok => run.case_count() - run.error_count(),
                total_error => run.error_count(),
            })
        })
        .map_err(|e| format!("rendering index.html: {e:#}"))
}

/// A short description of the values each input column takes (one pass).
fn input_summaries(r: &MatrixResults) -> Vec<String> {
    let ncols = r.matrix.columns.len();
    let mut nums: Vec<Vec<f64>> = vec![Vec::new(); ncols];
    let mut texts: Vec<Vec<String>> = vec![Vec::new(); ncols];
    let maker = RowMaker::new(r);
    let mut cells = Vec::new();
    for i in 0..r.matrix.cases.len() {
        maker.row(i, &mut cells);
        for c in 0..ncols {
            match cells[table::META.len() + c] {
                Cell::Number(v) => nums[c].push(v),
                Cell::Integer(v) => nums[c].push(v as f64),
                Cell::Text(t) => {
                    if texts[c].len() < 20 && !texts[c].iter().any(|x| x == t) {
                        texts[c].push(t.to_string());
                    }
                }
                Cell::Bool(b) => {
                    let t = b.to_string();
                    if !texts[c].contains(&t) {
                        texts[c].push(t);
                    }
                }
                Cell::Empty => {}
            }
        }
    }
    nums.into_iter()
        .zip(texts)
        .map(|(mut nums, texts)| {
            if !texts.is_empty() {
                return texts.join(", ");
            }
            if nums.is_empty() {
                return String::new(); // never given: not listed
            }
            nums.sort_by(f64::total_cmp);
            nums.dedup();
            if nums.len() <= 8 {
                nums.iter()
                    .map(|v| fmt_sig(*v))
                    .collect::<Vec<_>>()
                    .join(", ")
            } else {
                format!(
                    "{} values from {} to {}",
                    nums.len(),
                    fmt_sig(nums[0]),
                    fmt_sig(nums[nums.len() - 1])
                )
            }
        })
        .collect()
}

/// The columns of the page's table: those a `# columns:` directive names
/// (after `case` and `status`), or else every column that is not empty in all
/// of the rows shown. results.csv always has every column.
fn shown_columns(r: &MatrixResults, cols: &[table::Column], maker: &RowMaker<'_>) -> Vec<usize> {
    if let Some(names) = &r.matrix.directives.columns {
        let mut shown: Vec<usize> = vec![0, 2];
        if r.error_count() > 0 {
            shown.push(3);
        }
        shown.extend(
            names
                .iter()
                .filter_map(|n| cols.iter().position(|c| c.name == n)),
        );
        return shown;
    }
    let n = r.matrix.cases.len().min(MAX_TABLE_ROWS);
    let mut used = vec![false; cols.len()];
    let mut cells = Vec::with_capacity(cols.len());
    for i in 0..n {
        maker.row(i, &mut cells);
        for (u, c) in used.iter_mut().zip(&cells) {
            *u |= !matches!(c, Cell::Empty);
        }
    }
    (0..cols.len()).filter(|&k| used[k]).collect()
}

/// A chart embedded in a matrix page.
pub struct ChartRef {
    pub file: String,
    pub title: String,
}

/// The page of one matrix.
pub fn matrix_page(
    env: &Environment<'_>,
    run: &Run,
    r: &MatrixResults,
    charts: &[ChartRef],
    chart_errors: &[String],
    dispersion: Option<Value>,
    generated: Option<&str>,
) -> Result<String, String> {
    let cols = table::columns(r);
    let maker = RowMaker::new(r);
    let mut cells = Vec::with_capacity(cols.len());
    let n = r.matrix.cases.len();
    let shown = shown_columns(r, &cols, &maker);
    let headers: Vec<String> = shown.iter().map(|&k| cols[k].header()).collect();
    let rows: Vec<Value> = (0..n.min(MAX_TABLE_ROWS))
        .map(|i| {
            maker.row(i, &mut cells);
            let cs: Vec<Value> = shown
                .iter()
                .map(|&k| &cells[k])
                .map(|c| {
                    let (text, num) = cell_text(c);
                    context! { text => text, num => num }
                })
                .collect();
            context! { cells => cs, error => r.outcomes[i].is_err() }
        })
        .collect();
    let failed: Vec<usize> = (0..n).filter(|&i| r.outcomes[i].is_err()).collect();
    let errors: Vec<Value> = failed
        .iter()
        .take(MAX_ERROR_ROWS)
        .map(|&i| {
            context! {
                case => r.matrix.cases[i].id.clone(),
                line => r.matrix.cases[i].line,
                message => r.outcomes[i].as_ref().err().cloned().unwrap_or_default(),
            }
        })
        .collect();
    let inputs_summary: Vec<Value> = r
        .matrix
        .columns
        .iter()
        .zip(input_summaries(r))
        .filter(|(_, values)| !values.is_empty())
        .map(|(c, values)| context! { name => c.name, unit => c.unit, values => values })
        .collect();
    let d = &r.matrix.directives;
    let solvers: Vec<Value> = r
        .matrix
        .solvers
        .iter()
        .map(|s| context! { name => s.name(), title => s.title() })
        .collect();
    let charts: Vec<Value> = charts
        .iter()
        .map(|c| context! { file => c.file.clone(), title => c.title.clone() })
        .collect();
    env.get_template("matrix.html")
        .and_then(|t| {
            t.render(context! {
                title => d.title.clone().unwrap_or_else(|| r.matrix.name.clone()),
                name => r.matrix.name.clone(),
                root => "../",
                version => env!("CARGO_PKG_VERSION"),
                generated => generated,
                inputs => inputs_footer(run),
                description => d.description.clone(),
                includes => d.includes.clone(),
                file => display_path(&r.matrix.path),
                cases => n,
                ok => r.ok_count(),
                error => r.error_count(),
                solvers => solvers,
                charts => charts,
                chart_errors => chart_errors.to_vec(),
                dispersion => dispersion,
                inputs_summary => inputs_summary,
                errors => errors,
                errors_truncated => failed.len().saturating_sub(MAX_ERROR_ROWS),
                headers => headers,
                rows => rows,
                rows_truncated => n > MAX_TABLE_ROWS,
            })
        })
        .map_err(|e| format!("rendering the page of {}: {e:#}", r.matrix.name))
}

#[cfg(test)]
mod tests {
    use super::fmt_sig;

    #[test]
    fn significant_digits() {
        assert_eq!(fmt_sig(1.23456789), "1.23457");
        assert_eq!(fmt_sig(2.0), "2");
        assert_eq!(fmt_sig(123456.7), "123457");
        assert_eq!(fmt_sig(1.5e-7), "1.5e-7");
        assert_eq!(fmt_sig(-0.25), "-0.25");
    }
}
