//! HTML pages from minijinja templates. Templates are compiled into the binary
//! (`include_str!`) and can be overridden with `--templates DIR`; auto-escaping
//! is on for every `.html` template, so text from CSV files is always escaped.

use super::display::{Display, DisplayUnits};
use super::table::{self, Cell, RowMaker};
use crate::batch::MatrixResults;
use crate::claims::{self, Claim, Status};
use crate::format::number as page_number;
use crate::format::results::{META, Role};
use crate::format::templates;
use crate::matrix::directives::ChartSpec;
use crate::run::{Run, display_path};
use crate::units::UnitSystem;
use minijinja::{Environment, Value, context};
use std::path::Path;

/// Failed cases listed on a matrix page.
pub const MAX_ERROR_ROWS: usize = 200;

/// The template environment: built-ins, each replaced by `DIR/NAME` when a
/// template folder is given and holds that file.
pub fn environment(dir: Option<&Path>) -> Result<Environment<'static>, String> {
    let mut env = Environment::new();
    // Auto-escaping as usual, and control characters (terminal escapes from a
    // CSV cell, say) are not valid in HTML: replace them first.
    env.set_formatter(|out, state, value| match value.as_str() {
        Some(s) if s.chars().any(|c| c.is_control() && c != '\n' && c != '\t') => {
            let clean = crate::report::escape::replace_controls(s);
            minijinja::escape_formatter(out, state, &Value::from(clean))
        }
        _ => minijinja::escape_formatter(out, state, value),
    });
    let includes = templates::INCLUDES
        .iter()
        .map(|(name, src)| (format!("includes/{name}.html"), *src));
    let pages = templates::PAGES.iter().map(|(n, s)| (n.to_string(), *s));
    for (name, src) in pages.chain(includes) {
        let name = name.as_str();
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

/// One cell as the page shows it (`scale`: the column's largest magnitude,
/// for the round-off rule of [`page_number::page_number`]).
fn cell_text(c: &Cell<'_>, scale: f64) -> (String, bool) {
    match *c {
        Cell::Empty => (String::new(), false),
        Cell::Text(t) => (t.to_string(), false),
        Cell::Number(v) => (page_number::page_number(v, scale), true),
        Cell::Integer(v) => (v.to_string().replace('-', "\u{2212}"), true),
        Cell::Bool(b) => (b.to_string(), false),
    }
}

/// Each input file once (a workbook's sheets share their file).
fn inputs_footer(run: &Run) -> Vec<Value> {
    let mut files: Vec<&std::path::Path> = Vec::new();
    run.matrices
        .iter()
        .filter(|m| {
            let first = !files.contains(&m.matrix.path.as_path());
            files.push(&m.matrix.path);
            first
        })
        .map(|m| context! { file => display_path(&m.matrix.path), sha256 => m.matrix.sha256.clone() })
        .collect()
}

fn status_class(s: Status) -> &'static str {
    match s {
        Status::Pass => "pass",
        Status::Fail => "fail",
        Status::Info => "info",
        Status::NotEvaluated => "not-evaluated",
        Status::Differs => "differs",
    }
}

/// A chart embedded in a matrix page.
pub struct ChartRef {
    pub file: String,
    pub title: String,
    /// Position of its `# chart:` directive in the matrix (past the last
    /// one for an automatic figure, so no claim is placed beside it).
    pub spec: usize,
    /// For an automatic figure (no `# chart:`): the `# chart:` line that
    /// draws it, shown under it to copy.
    pub automatic: Option<String>,
}

/// What the page says about the automatic figure rule
/// ([`super::charts::automatic`]) when it drew nothing.
#[derive(Debug, Clone, PartialEq)]
pub enum AutomaticNote {
    /// Two or more numeric inputs sweep: which, and the line that would
    /// draw them.
    Suggest { swept: Vec<String>, line: String },
    /// The automatic figure could not be drawn (no ok case has its values).
    NotDrawn(String),
}

/// The figures of one matrix as written: the charts drawn and the error of
/// each chart that could not be drawn (which fails the matrix on the index),
/// and the dispersion section's chart files, in page order.
#[derive(Default)]
pub struct Figures {
    pub charts: Vec<ChartRef>,
    pub automatic: Option<AutomaticNote>,
    pub errors: Vec<String>,
    pub dispersion: Vec<String>,
}

impl Figures {
    /// The index card's thumbnail: the first line chart, else the first
    /// dispersion histogram (a sampled matrix often has no `# chart:`).
    pub fn thumbnail(&self) -> Option<&str> {
        self.charts.first().map(|c| c.file.as_str()).or_else(|| {
            self.dispersion
                .iter()
                .find(|f| f.ends_with("-hist.svg"))
                .map(String::as_str)
        })
    }
}

/// Where a claim is shown: on a matrix page, beside the figure of the
/// `# chart:` directive at `chart`, or (None) in the page's claims section.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ClaimHome {
    pub claim: usize,
    pub chart: Option<usize>,
}

fn charts_output(spec: &ChartSpec, outputs: &[&str]) -> bool {
    spec.y.iter().any(|y| outputs.contains(&y.as_str()))
        || spec.series.as_deref().is_some_and(|s| outputs.contains(&s))
}

/// The claims of each matrix page (aligned with `run.matrices`). A claim is
/// shown on the pages of its solver that chart one of its outputs, beside
/// the first such chart; when no page charts them, on every page of its
/// solver. A claim without a [`claims::subject`] is on the index only.
pub fn claim_homes(run: &Run) -> Vec<Vec<ClaimHome>> {
    let mut homes = vec![Vec::new(); run.matrices.len()];
    for (ci, c) in run.claims.iter().enumerate() {
        // A user's check: on its matrix's page, beside the first figure
        // that charts a column it reads (x, y or by), else in the Checks
        // section.
        if let Some(u) = &c.user {
            let charts = &run.matrices[u.matrix].matrix.directives.charts;
            let reads = |col: &str| u.columns.iter().any(|c| c == col);
            let chart = charts.iter().position(|spec| {
                spec.y.iter().any(|y| reads(y))
                    || reads(&spec.x)
                    || spec.by_columns().into_iter().any(reads)
            });
            homes[u.matrix].push(ClaimHome { claim: ci, chart });
            continue;
        }
        let Some(subject) = claims::subject(c.id) else {
            continue;
        };
        // The pages of the matrices that opted in to it and ran its solver.
        let row = claims::table::row(c.id);
        let of_solver: Vec<usize> = (0..run.matrices.len())
            .filter(|&m| {
                let matrix = &run.matrices[m].matrix;
                matrix.solvers.iter().any(|s| s.name() == subject.solver)
                    && matrix
                        .directives
                        .claims
                        .iter()
                        .any(|n| claims::selects(n, row))
            })
            .collect();
        let charted: Vec<(usize, usize)> = of_solver
            .iter()
            .filter_map(|&m| {
                run.matrices[m]
                    .matrix
                    .directives
                    .charts
                    .iter()
                    .position(|spec| charts_output(spec, subject.outputs))
                    .map(|k| (m, k))
            })
            .collect();
        if charted.is_empty() {
            for m in of_solver {
                homes[m].push(ClaimHome {
                    claim: ci,
                    chart: None,
                });
            }
        } else {
            for (m, k) in charted {
                homes[m].push(ClaimHome {
                    claim: ci,
                    chart: Some(k),
                });
            }
        }
    }
    homes
}

fn claim_value(c: &Claim, href: Option<String>) -> Value {
    context! {
        id => c.id, source => c.source, statement => c.statement, check => c.check,
        status => c.status.as_str(), status_class => status_class(c.status),
        detail => page_number::numbers_in_text(&c.detail),
        reason => c.reason, href => href,
    }
}

/// The group a matrix is listed under on the index (`# group:`).
fn group_of(r: &MatrixResults) -> &str {
    r.matrix
        .directives
        .group
        .as_deref()
        .unwrap_or("Other matrices")
}

/// The index page: matrices under their groups (in order of first
/// appearance), each with a thumbnail of its first figure (see
/// [`Figures::thumbnail`]) and the verdict of
/// its claims; then every claim, linked to the page that shows it.
pub fn index(
    env: &Environment<'_>,
    run: &Run,
    figures: &[Figures],
    generated: Option<&str>,
) -> Result<String, String> {
    let homes = claim_homes(run);
    let mut groups: Vec<(String, Vec<Value>)> = Vec::new();
    for (mi, m) in run.matrices.iter().enumerate() {
        let href = format!("{}/", crate::format::folder_name(&m.matrix.name));
        let fig = figures.get(mi);
        let thumb = fig
            .and_then(Figures::thumbnail)
            .map(|file| format!("{href}{file}"));
        let figure_errors = fig.map_or(0, |f| f.errors.len());
        // The Notes' claims shown on the page, and the matrix's own checks.
        let of = |user: bool, st: Status| {
            homes[mi]
                .iter()
                .map(|h| &run.claims[h.claim])
                .filter(|c| c.user.is_some() == user && c.status == st)
                .count()
        };
        let count = |st: Status| of(false, st);
        let failed = m.error_count() > 0
            || figure_errors > 0
            || count(Status::Fail) > 0
            || of(true, Status::Fail) > 0;
        let entry = context! {
            name => m.matrix.name.clone(),
            href => href,
            title => m.matrix.directives.title.clone().unwrap_or_else(|| m.matrix.name.clone()),
            solvers => m.matrix.solvers.iter().map(|s| s.name()).collect::<Vec<_>>().join(", "),
            cases => m.matrix.cases.len(),
            ok => m.ok_count(),
            error => m.error_count(),
            figure_errors => figure_errors,
            failed => failed,
            thumb => thumb,
            claims_pass => count(Status::Pass),
            claims_fail => count(Status::Fail),
            claims_differ => count(Status::Differs),
            claims_other => count(Status::Info),
            checks_pass => of(true, Status::Pass),
            checks_fail => of(true, Status::Fail),
        };
        let g = group_of(m);
        match groups.iter_mut().find(|(name, _)| name == g) {
            Some((_, list)) => list.push(entry),
            None => groups.push((g.to_string(), vec![entry])),
        }
    }
    let groups: Vec<Value> = groups
        .into_iter()
        .enumerate()
        .map(|(i, (name, matrices))| context! { name => name, id => format!("group-{}", i + 1), matrices => matrices })
        .collect();
    // Each claim links to the first page that shows it.
    let mut home_page: Vec<Option<String>> = vec![None; run.claims.len()];
    for (mi, hs) in homes.iter().enumerate() {
        for h in hs {
            home_page[h.claim].get_or_insert_with(|| {
                format!(
                    "{}/index.html#claim-{}",
                    crate::format::folder_name(&run.matrices[mi].matrix.name),
                    run.claims[h.claim].id
                )
            });
        }
    }
    // Claims evaluated are listed; those a matrix opted in to but that found
    // no case in scope are named on one line after them.
    let claims: Vec<Value> = run
        .claims
        .iter()
        .zip(home_page)
        .filter(|(c, _)| c.status != Status::NotEvaluated)
        .map(|(c, href)| claim_value(c, href))
        .collect();
    let not_evaluated: Vec<&str> = run
        .claims
        .iter()
        .filter(|c| c.status == Status::NotEvaluated)
        .map(|c| c.id)
        .collect();
    let failed_files: Vec<Value> = run
        .failed_files
        .iter()
        .map(|f| context! { position => f.position(), message => f.message.clone() })
        .collect();
    let sheets = |of: fn(&crate::matrix::Origin) -> &Vec<String>| -> Vec<Value> {
        run.matrices
            .iter()
            .flat_map(|m| {
                let file = display_path(&m.matrix.path);
                of(&m.matrix.origin)
                    .iter()
                    .map(move |s| context! { file => file.clone(), sheet => s.clone() })
            })
            .collect()
    };
    let skipped_sheets = sheets(|o| &o.skipped_sheets);
    let hidden_sheets = sheets(|o| &o.hidden_sheets);
    let count = |s: Status| run.notes_with(s);
    let figure_errors: usize = figures.iter().map(|f| f.errors.len()).sum();
    env.get_template("index.html")
        .and_then(|t| {
            t.render(context! {
                title => "casebook report",
                root => "",
                version => env!("CARGO_PKG_VERSION"),
                generated => generated,
                inputs => inputs_footer(run),
                groups => groups,
                matrix_count => run.matrices.len(),
                failed_files => failed_files,
                skipped_sheets => skipped_sheets,
                hidden_sheets => hidden_sheets,
                claims => claims,
                not_evaluated => not_evaluated,
                notes_claims => run.claims.iter().any(|c| c.user.is_none()),
                claims_pass => count(Status::Pass),
                claims_fail => count(Status::Fail),
                claims_differ => count(Status::Differs),
                claims_info => count(Status::Info),
                checks_pass => run.checks_with(Status::Pass),
                checks_fail => run.failed_checks(),
                total_cases => run.case_count(),
                total_ok => run.case_count() - run.error_count(),
                total_error => run.error_count(),
                figure_errors => figure_errors,
            })
        })
        .map_err(|e| format!("rendering index.html: {e:#}"))
}

/// The display units of each table column (meta columns as they are).
fn column_displays(cols: &[table::Column], units: &DisplayUnits) -> Vec<Display> {
    cols.iter()
        .map(|c| match c.role {
            Role::Meta => Display::PLAIN,
            Role::Input | Role::Output | Role::Derived => units.of(c.name),
        })
        .collect()
}

/// A row's cells in display units.
fn to_display<'r>(cells: &mut [Cell<'r>], displays: &[Display]) {
    for (c, d) in cells.iter_mut().zip(displays) {
        if let Cell::Number(v) = c {
            *v = d.reported_to_display(*v);
        }
    }
}

/// The unit row's text of a column.
fn unit_text(c: &table::Column, d: &Display) -> String {
    match c.role {
        Role::Meta => String::new(),
        _ => {
            let u = d.unit_label();
            if u.is_empty() && c.unit.is_some() {
                "–".into()
            } else {
                u
            }
        }
    }
}

/// The values of one column, for their distinct values: at most
/// [`DistinctNumbers::FEW`] distinct ones are kept as a set, and only a
/// column with more keeps every value (a swept input), so the constant and
/// few-valued columns of a 10⁷-row table cost nothing per row.
#[derive(Default)]
struct DistinctNumbers {
    /// Distinct values so far (by `==`: every NaN is its own), unsorted.
    few: Vec<f64>,
    /// Every value from the first one past [`DistinctNumbers::FEW`], after
    /// the `few` found before it.
    many: Option<Vec<f64>>,
}

impl DistinctNumbers {
    const FEW: usize = 16;

    fn push(&mut self, v: f64) {
        match &mut self.many {
            Some(all) => all.push(v),
            None if self.few.contains(&v) => {}
            None if self.few.len() < Self::FEW => self.few.push(v),
            None => {
                let mut all = std::mem::take(&mut self.few);
                all.push(v);
                self.many = Some(all);
            }
        }
    }

    /// The distinct values in ascending order (`total_cmp`, then `==`
    /// duplicates dropped): what sorting and deduplicating every value gives,
    /// as a repeat dropped early is a duplicate of one kept — up to the sign
    /// of a zero (`-0 == 0`; either prints as 0).
    fn into_sorted(self) -> Vec<f64> {
        let mut v = self.many.unwrap_or(self.few);
        v.sort_by(f64::total_cmp);
        v.dedup();
        v
    }
}

/// A short description of the values each input column takes (one pass).
fn input_summaries(r: &MatrixResults, units: &DisplayUnits) -> Vec<String> {
    let displays = column_displays(&table::columns(r), units);
    let ncols = r.matrix.columns.len();
    let mut nums: Vec<DistinctNumbers> = (0..ncols).map(|_| DistinctNumbers::default()).collect();
    let mut texts: Vec<Vec<String>> = vec![Vec::new(); ncols];
    let maker = RowMaker::new(r);
    let mut cells = Vec::new();
    for i in 0..r.matrix.cases.len() {
        maker.row(i, &mut cells);
        to_display(&mut cells, &displays);
        for c in 0..ncols {
            match cells[META.len() + c] {
                Cell::Number(v) => nums[c].push(v),
                Cell::Integer(v) => nums[c].push(v as f64),
                Cell::Text(t) => {
                    let solver = &r.matrix.solvers[r.matrix.cases.solver(i)];
                    let t = solver
                        .choice_label(&r.matrix.columns[c].name, t)
                        .unwrap_or(t);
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
        .map(|(nums, texts)| {
            if !texts.is_empty() {
                return texts.join(", ");
            }
            let nums = nums.into_sorted();
            if nums.is_empty() {
                return String::new(); // never given: not listed
            }
            let scale = page_number::scale_of(nums.iter().copied());
            let show = |v: f64| page_number::page_number(v, scale);
            if nums.len() <= 8 {
                nums.iter().map(|v| show(*v)).collect::<Vec<_>>().join(", ")
            } else {
                format!(
                    "{} values from {} to {}",
                    nums.len(),
                    show(nums[0]),
                    show(nums[nums.len() - 1])
                )
            }
        })
        .collect()
}

/// A matrix with more cases than this shows a summary table instead of
/// every row (results.csv has them all).
pub const MAX_FULL_ROWS: usize = 100;
/// Groups shown in a summary table; the rest are counted.
pub const MAX_SUMMARY_GROUPS: usize = 40;

/// What one pass over the table says about each column.
struct ColumnStats {
    /// Not empty in some row.
    used: Vec<bool>,
    /// Largest magnitude of its numbers (for the round-off rule).
    scale: Vec<f64>,
    /// How often its cell changes from one row to the next.
    changes: Vec<usize>,
}

/// Rows per parallel piece of [`column_stats`].
const STATS_CHUNK_ROWS: usize = 8_192;

fn column_stats(r: &MatrixResults, displays: &[Display], maker: &RowMaker<'_>) -> ColumnStats {
    use rayon::prelude::*;
    let ncols = displays.len();
    let n = r.matrix.cases.len();
    let empty = || ColumnStats {
        used: vec![false; ncols],
        scale: vec![0.0; ncols],
        changes: vec![0; ncols],
    };
    // Pieces of rows on every core; a piece starts from the row before it,
    // so every row is compared with its predecessor as in one pass.
    let pieces: Vec<ColumnStats> = (0..n.div_ceil(STATS_CHUNK_ROWS))
        .into_par_iter()
        .map(|c| {
            let rows = c * STATS_CHUNK_ROWS..((c + 1) * STATS_CHUNK_ROWS).min(n);
            let mut st = empty();
            let (mut cells, mut prev) = (Vec::with_capacity(ncols), Vec::with_capacity(ncols));
            if rows.start > 0 {
                maker.row(rows.start - 1, &mut prev);
                to_display(&mut prev, displays);
            }
            for i in rows {
                maker.row(i, &mut cells);
                to_display(&mut cells, displays);
                for (k, c) in cells.iter().enumerate() {
                    st.used[k] |= !matches!(c, Cell::Empty);
                    match *c {
                        Cell::Number(v) if v.is_finite() => st.scale[k] = st.scale[k].max(v.abs()),
                        Cell::Integer(v) => st.scale[k] = st.scale[k].max(v.unsigned_abs() as f64),
                        _ => {}
                    }
                    if i > 0 && prev.get(k) != Some(c) {
                        st.changes[k] += 1;
                    }
                }
                std::mem::swap(&mut cells, &mut prev);
            }
            st
        })
        .collect();
    let mut st = empty();
    for p in pieces {
        for k in 0..ncols {
            st.used[k] |= p.used[k];
            st.scale[k] = st.scale[k].max(p.scale[k]);
            st.changes[k] += p.changes[k];
        }
    }
    st
}

/// The columns of the page's table, key columns first: `case` (with `solver`
/// when the matrix has several and `status` when a case failed), then the
/// columns a `# columns:` directive names, or else the inputs that vary
/// (constant ones are in the inputs table) and every output that is not
/// empty in all rows. results.csv always has every column.
fn shown_columns(r: &MatrixResults, cols: &[table::Column], st: &ColumnStats) -> Vec<usize> {
    let mut shown: Vec<usize> = vec![0];
    if r.matrix.solvers.len() > 1 {
        shown.push(1);
    }
    if r.error_count() > 0 {
        shown.push(2);
    }
    if let Some(names) = &r.matrix.directives.columns {
        for k in names
            .iter()
            .filter_map(|n| cols.iter().position(|c| c.name == n))
        {
            if !shown.contains(&k) {
                shown.push(k);
            }
        }
        return shown;
    }
    shown.extend((0..cols.len()).filter(|&k| {
        st.used[k]
            && match cols[k].role {
                Role::Meta => false,
                Role::Input => st.changes[k] > 0,
                Role::Output | Role::Derived => true,
            }
    }));
    shown
}

/// The solver of a row and the parameter of a column, for choice names.
type ChoiceOf<'a> = (&'a dyn crate::solver::Solver, &'a str);

/// Human names of column values, from the charts' `label=VALUE:NAME`
/// options for their `by` column (e.g. `k_wall` 107 → "BeCu").
struct ValueLabels {
    /// (column index, VALUE as written, its number if it is one, NAME)
    labels: Vec<(usize, String, Option<f64>, String)>,
}

impl ValueLabels {
    fn new(r: &MatrixResults, cols: &[table::Column]) -> ValueLabels {
        let mut labels = Vec::new();
        for spec in &r.matrix.directives.charts {
            let Some(k) = spec.by.as_deref().and_then(|by| {
                cols.iter()
                    .position(|c| c.role != Role::Meta && c.name == by)
            }) else {
                continue;
            };
            for (value, name) in &spec.labels {
                if !labels.iter().any(|(j, v, _, _)| *j == k && v == value) {
                    let number = value.replace('\u{2212}', "-").parse::<f64>().ok();
                    labels.push((k, value.clone(), number, name.clone()));
                }
            }
        }
        ValueLabels { labels }
    }

    /// The name of the value of cell `c` of column `k`, if one is given.
    fn of(&self, k: usize, c: &Cell<'_>) -> Option<&str> {
        self.labels
            .iter()
            .find(|(j, value, number, _)| {
                *j == k
                    && match *c {
                        Cell::Text(t) => t == value,
                        Cell::Number(v) => {
                            number.is_some_and(|n| (n - v).abs() <= 1e-9 * n.abs().max(v.abs()))
                        }
                        Cell::Integer(v) => number.is_some_and(|n| n == v as f64),
                        _ => false,
                    }
            })
            .map(|(_, _, _, name)| name.as_str())
    }

    /// Cell text with its name: `Sommer & Short` for a choice, `BeCu (107)`
    /// for a number.
    /// A choice without a chart label takes the solver's display name.
    fn cell(
        &self,
        k: usize,
        c: &Cell<'_>,
        scale: f64,
        choice: Option<ChoiceOf<'_>>,
    ) -> (String, bool) {
        let (text, num) = cell_text(c, scale);
        match self.of(k, c) {
            // A legend name that already shows the number (`ε_i = 0`) adds
            // nothing to the table: the number alone.
            Some(name) if num && name.contains(text.as_str()) => (text, num),
            Some(name) if num => (format!("{name} ({text})"), false),
            Some(name) => (name.to_string(), false),
            None => match (c, choice) {
                (Cell::Text(t), Some((solver, param))) => (
                    solver.choice_label(param, t).unwrap_or(t).to_string(),
                    false,
                ),
                _ => (text, num),
            },
        }
    }
}

/// The results table of a matrix page: every row of a small matrix, or a
/// summary of a big one.
fn results_table<'r>(r: &'r MatrixResults, units: &DisplayUnits) -> Value {
    let cols = table::columns(r);
    let displays = column_displays(&cols, units);
    let maker = RowMaker::new(r);
    let st = column_stats(r, &displays, &maker);
    let shown = shown_columns(r, &cols, &st);
    let names = ValueLabels::new(r, &cols);
    let choice_of = |i: usize, k: usize| -> Option<ChoiceOf<'_>> {
        (cols[k].role == Role::Input)
            .then(|| (&*r.matrix.solvers[r.matrix.cases.solver(i)], cols[k].name))
    };
    let n = r.matrix.cases.len();
    let headers: Vec<Value> = shown
        .iter()
        .map(|&k| {
            let c = &cols[k];
            context! { name => c.name, unit => unit_text(c, &displays[k]), key => !matches!(c.role, Role::Output | Role::Derived) }
        })
        .collect();
    let mut cells = Vec::with_capacity(cols.len());
    let row_value = |i: usize, label: Option<&str>, cells: &mut Vec<Cell<'r>>| {
        maker.row(i, cells);
        to_display(cells, &displays);
        let cs: Vec<Value> = shown
            .iter()
            .map(|&k| {
                let (text, num) = names.cell(k, &cells[k], st.scale[k], choice_of(i, k));
                context! { text => text, num => num }
            })
            .collect();
        context! { label => label, cells => cs, error => !r.is_ok(i) }
    };
    if n <= MAX_FULL_ROWS {
        let rows: Vec<Value> = (0..n).map(|i| row_value(i, None, &mut cells)).collect();
        return context! {
            headers => headers,
            summary => false,
            sections => vec![context! { title => None::<String>, rows => rows }],
        };
    }
    // Summary: one group per combination of the varying inputs other than
    // the fastest-changing one (the innermost sweep). Dispersed inputs are
    // no key: their samples vary at random, so a sampled row is one group
    // per sweep point, not one per sample.
    let dispersed: std::collections::HashSet<&str> = r
        .matrix
        .sample_groups
        .iter()
        .flat_map(|g| {
            let specs = r.matrix.solvers[g.solver].params();
            g.inputs.iter().map(move |&p| &*specs[p].name)
        })
        .collect();
    let inputs: Vec<usize> = (0..cols.len())
        .filter(|&k| {
            cols[k].role == Role::Input && st.changes[k] > 0 && !dispersed.contains(cols[k].name)
        })
        .collect();
    // In a sampled matrix the samples are the innermost variation: every
    // other varying input is a key.
    let fastest = if dispersed.is_empty() {
        inputs.iter().copied().max_by_key(|&k| (st.changes[k], k))
    } else {
        None
    };
    let keys: Vec<usize> = inputs.into_iter().filter(|&k| Some(k) != fastest).collect();
    struct Group {
        title: String,
        first: usize,
        last: usize,
        count: usize,
        failed: usize,
        min: Vec<f64>,
        max: Vec<f64>,
    }
    // Only the groups shown are kept whole; the others are only counted, by
    // a 128-bit hash of their title, so a table whose every row is its own
    // group (three inputs varying at random) costs 16 B per group, not a
    // title and two rows of numbers. A group is its title (the key columns
    // as the page prints them); the title is formatted once per distinct raw
    // key (the key cells and the row's solver), remembered for the last
    // RAW_KEYS_KEPT keys, not once per row.
    //
    // Rows are grouped in pieces on every core, a piece's groups in the
    // order they first appear in it, and the pieces joined in file order, a
    // window of pieces at a time: the groups, their order and their numbers
    // are those of one pass over the rows.
    const RAW_KEYS_KEPT: usize = 4_096;
    const GROUP_PIECE_ROWS: usize = 8_192;
    let title_of = |i: usize, cells: &[Cell<'r>]| -> String {
        keys.iter()
            .map(|&k| {
                format!(
                    "{} = {}",
                    cols[k].name,
                    names.cell(k, &cells[k], st.scale[k], choice_of(i, k)).0
                )
            })
            .collect::<Vec<_>>()
            .join(", ")
    };
    let piece = |rows: std::ops::Range<usize>| -> Vec<Group> {
        let mut local: Vec<Group> = Vec::new();
        let mut index: std::collections::HashMap<String, usize> = std::collections::HashMap::new();
        let mut raw_keys: std::collections::HashMap<Vec<RawCell<'_>>, usize> =
            std::collections::HashMap::new();
        // The row's raw key, rebuilt in place for every row (no allocation).
        let mut raw: Vec<RawCell<'_>> = Vec::with_capacity(keys.len() + 1);
        let mut cells = Vec::with_capacity(cols.len());
        for i in rows {
            maker.row(i, &mut cells);
            to_display(&mut cells, &displays);
            raw_key(
                &mut raw,
                r.matrix.cases.solver(i),
                keys.iter().map(|&k| cells[k]),
            );
            let g = match raw_keys.get(raw.as_slice()) {
                Some(&g) => g,
                None => {
                    let title = title_of(i, &cells);
                    let g = match index.get(&title) {
                        Some(&g) => g,
                        None => {
                            index.insert(title.clone(), local.len());
                            local.push(Group {
                                title,
                                first: i,
                                last: i,
                                count: 0,
                                failed: 0,
                                min: vec![f64::INFINITY; shown.len()],
                                max: vec![f64::NEG_INFINITY; shown.len()],
                            });
                            local.len() - 1
                        }
                    };
                    if raw_keys.len() == RAW_KEYS_KEPT {
                        raw_keys.clear();
                    }
                    raw_keys.insert(raw.clone(), g);
                    g
                }
            };
            let g = &mut local[g];
            g.last = i;
            g.count += 1;
            if !r.is_ok(i) {
                g.failed += 1;
                continue;
            }
            for (j, &k) in shown.iter().enumerate() {
                let v = match cells[k] {
                    Cell::Number(v) if v.is_finite() => v,
                    Cell::Integer(v) => v as f64,
                    _ => continue,
                };
                g.min[j] = g.min[j].min(v);
                g.max[j] = g.max[j].max(v);
            }
        }
        local
    };
    let mut groups: Vec<Group> = Vec::new();
    let mut index: std::collections::HashMap<String, usize> = std::collections::HashMap::new();
    let mut others: std::collections::HashSet<u128> = std::collections::HashSet::new();
    let pieces = n.div_ceil(GROUP_PIECE_ROWS);
    let window = 4 * rayon::current_num_threads().max(1);
    for start in (0..pieces).step_by(window) {
        use rayon::prelude::*;
        let locals: Vec<Vec<Group>> = (start..(start + window).min(pieces))
            .into_par_iter()
            .map(|p| piece(p * GROUP_PIECE_ROWS..((p + 1) * GROUP_PIECE_ROWS).min(n)))
            .collect();
        for g in locals.into_iter().flatten() {
            match index.get(&g.title) {
                Some(&k) => {
                    let ours = &mut groups[k];
                    ours.last = g.last;
                    ours.count += g.count;
                    ours.failed += g.failed;
                    for j in 0..shown.len() {
                        ours.min[j] = ours.min[j].min(g.min[j]);
                        ours.max[j] = ours.max[j].max(g.max[j]);
                    }
                }
                None if groups.len() < MAX_SUMMARY_GROUPS => {
                    index.insert(g.title.clone(), groups.len());
                    groups.push(g);
                }
                None => {
                    others.insert(hash128(&g.title));
                }
            }
        }
    }
    let group_count = groups.len() + others.len();
    let sections: Vec<Value> = groups
        .iter()
        .take(MAX_SUMMARY_GROUPS)
        .map(|g| {
            let extreme = |label: &str, v: &[f64]| {
                let cs: Vec<Value> = shown
                    .iter()
                    .zip(v)
                    .map(|(&k, &x)| {
                        let text = if x.is_finite() {
                            page_number::page_number(x, st.scale[k])
                        } else {
                            String::new()
                        };
                        context! { text => text, num => true }
                    })
                    .collect();
                context! { label => label, cells => cs, error => false }
            };
            let mut title = if g.title.is_empty() {
                format!("all {} cases", g.count)
            } else {
                format!("{} — {} cases", g.title, g.count)
            };
            if g.failed > 0 {
                title.push_str(&format!(", {} failed", g.failed));
            }
            let rows = vec![
                row_value(g.first, Some("first"), &mut cells),
                row_value(g.last, Some("last"), &mut cells),
                extreme("min", &g.min),
                extreme("max", &g.max),
            ];
            context! { title => title, rows => rows }
        })
        .collect();
    let by: Vec<String> = keys.iter().map(|&k| cols[k].name.to_string()).collect();
    context! {
        headers => headers,
        summary => true,
        by => by,
        fastest => fastest.map(|k| cols[k].name),
        sections => sections,
        groups => group_count,
        groups_truncated => group_count.saturating_sub(MAX_SUMMARY_GROUPS),
    }
}

/// One part of a summary row's raw key: a tag, a number's bits, a text.
type RawCell<'r> = (u8, u64, &'r str);

/// The raw key of a summary row into `out`: the row's solver (a choice's
/// label depends on it), then its key cells as the table holds them. Equal
/// raw keys give equal group titles, so a title is formatted once per raw key.
fn raw_key<'r>(out: &mut Vec<RawCell<'r>>, solver: usize, cells: impl Iterator<Item = Cell<'r>>) {
    out.clear();
    out.push((u8::MAX, solver as u64, ""));
    out.extend(cells.map(|c| match c {
        Cell::Empty => (0, 0, ""),
        Cell::Number(x) => (1, x.to_bits(), ""),
        Cell::Integer(x) => (2, x as u64, ""),
        Cell::Bool(b) => (3, u64::from(b), ""),
        Cell::Text(t) => (4, 0, t),
    }));
}

/// A 128-bit hash of `text` (two SipHash-1-3 passes with fixed keys, so the
/// same in every process): for counting distinct titles without keeping them.
fn hash128(text: &str) -> u128 {
    use std::hash::{Hash, Hasher};
    let half = |salt: u8| {
        let mut h = std::collections::hash_map::DefaultHasher::new();
        salt.hash(&mut h);
        text.hash(&mut h);
        h.finish()
    };
    (u128::from(half(1)) << 64) | u128::from(half(2))
}

/// The page of one matrix.
pub fn matrix_page(
    env: &Environment<'_>,
    run: &Run,
    mi: usize,
    figures: &Figures,
    units: &DisplayUnits,
    dispersion: Option<Value>,
    generated: Option<&str>,
) -> Result<String, String> {
    let r = &run.matrices[mi];
    let n = r.matrix.cases.len();
    let homes = claim_homes(run).swap_remove(mi);
    let failed: Vec<usize> = r.outcomes.errors().map(|(i, _)| i).collect();
    let errors: Vec<Value> = failed
        .iter()
        .take(MAX_ERROR_ROWS)
        .map(|&i| {
            context! {
                case => r.matrix.cases.id(i),
                line => r.matrix.cases.line(i),
                message => r.error(i).unwrap_or_default(),
            }
        })
        .collect();
    let inputs_summary: Vec<Value> = r
        .matrix
        .columns
        .iter()
        .zip(input_summaries(r, units))
        .filter(|(_, values)| !values.is_empty())
        .map(|(c, values)| {
            let numeric = matches!(&c.kind, crate::solver::ParamKind::Number(_));
            let unit = match units.of(&c.name).unit_label() {
                u if u.is_empty() && numeric => "–".to_string(),
                u => u,
            };
            context! { name => &*c.name, unit => unit, values => values }
        })
        .collect();
    let d = &r.matrix.directives;
    let solvers: Vec<Value> = r
        .matrix
        .solvers
        .iter()
        .map(|s| context! { name => s.name(), title => s.title() })
        .collect();
    let claims_beside = |spec: Option<usize>| -> Vec<Value> {
        homes
            .iter()
            .filter(|h| h.chart == spec)
            .map(|h| claim_value(&run.claims[h.claim], None))
            .collect()
    };
    let charts: Vec<Value> = figures
        .charts
        .iter()
        .enumerate()
        .map(|(i, c)| {
            context! {
                number => i + 1, file => c.file.clone(), title => c.title.clone(),
                claims => claims_beside(Some(c.spec)),
                automatic => c.automatic.clone(),
            }
        })
        .collect();
    // Claims whose figure was not drawn join the page's claims section.
    let drawn: Vec<usize> = figures.charts.iter().map(|c| c.spec).collect();
    let other_claims: Vec<Value> = homes
        .iter()
        .filter(|h| h.chart.is_none_or(|k| !drawn.contains(&k)))
        .map(|h| claim_value(&run.claims[h.claim], None))
        .collect();
    let results = results_table(r, units);
    env.get_template("matrix.html")
        .and_then(|t| {
            t.render(context! {
                title => d.title.clone().unwrap_or_else(|| r.matrix.name.clone()),
                name => r.matrix.name.clone(),
                root => "../",
                version => env!("CARGO_PKG_VERSION"),
                generated => generated,
                inputs => vec![context! { file => display_path(&r.matrix.path), sha256 => r.matrix.sha256.clone() }],
                description => d.description.clone(),
                includes => d.includes.clone(),
                file => r.matrix.source_name(),
                read_as => r.matrix.origin.read_as.clone(),
                units => context! {
                    auto => run.options.units == UnitSystem::Auto,
                    us => units.system() == UnitSystem::Us,
                },
                warnings => r.matrix.warnings.clone(),
                lets => d.lets.iter().map(|l| context! {
                    name => l.name.clone(),
                    unit => l.unit.clone().unwrap_or_default(),
                    expr => l.expr.clone(),
                }).collect::<Vec<_>>(),
                cases => n,
                ok => r.ok_count(),
                error => r.error_count(),
                solvers => solvers,
                charts => charts,
                chart_errors => figures.errors.clone(),
                automatic_note => match &figures.automatic {
                    Some(AutomaticNote::Suggest { swept, line }) => Some(context! {
                        swept => swept.clone(), line => line.clone(),
                    }),
                    Some(AutomaticNote::NotDrawn(why)) => Some(context! { not_drawn => why.clone() }),
                    None => None,
                },
                claims => other_claims,
                dispersion => dispersion,
                inputs_summary => inputs_summary,
                errors => errors,
                errors_truncated => failed.len().saturating_sub(MAX_ERROR_ROWS),
                results => results,
            })
        })
        .map_err(|e| format!("rendering the page of {}: {e:#}", r.matrix.name))
}

#[cfg(test)]
mod tests {
    use crate::format::number::fmt_sig;

    #[test]
    fn significant_digits() {
        assert_eq!(fmt_sig(1.23456789), "1.23457");
        assert_eq!(fmt_sig(2.0), "2");
        assert_eq!(fmt_sig(123456.7), "123457");
        assert_eq!(fmt_sig(1.5e-7), "1.5e-7");
        assert_eq!(fmt_sig(-0.25), "-0.25");
    }

    /// The few-values set gives what sorting and deduplicating every value
    /// gives, through the switch to keeping every value, with repeats, NaNs
    /// and both zeros (compared as the page prints them: ±0 alike).
    #[test]
    fn distinct_numbers_match_sort_and_dedup_of_every_value() {
        let palette = [0.5, -0.0, 0.0, 3.0, f64::NAN, 1e300, -2.0, 7.25];
        let key = |v: &[f64]| -> Vec<u64> {
            v.iter()
                .map(|x| if *x == 0.0 { 0 } else { x.to_bits() })
                .collect()
        };
        let mut state = 7u64;
        for round in 0..300 {
            let n = round % 60;
            let mut all = Vec::new();
            let mut d = super::DistinctNumbers::default();
            for j in 0..n {
                state = state
                    .wrapping_mul(6_364_136_223_846_793_005)
                    .wrapping_add(1);
                // Every third round mixes new values (past the few-values
                // limit) with repeats of the palette, before and after it.
                let v = if round % 3 == 0 && j % 2 == 0 {
                    j as f64
                } else {
                    palette[(state >> 33) as usize % palette.len()]
                };
                all.push(v);
                d.push(v);
            }
            all.sort_by(f64::total_cmp);
            all.dedup();
            assert_eq!(key(&d.into_sorted()), key(&all), "round {round}");
        }
    }
}
