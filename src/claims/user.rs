//! A user's `# check: ID | A OP B | STATEMENT` requirements, evaluated over
//! the solved cases of their matrix: the runtime rows beside
//! [`super::table::TABLE`], shown on the same page, summary and JUnit paths.
//!
//! A check passes when it holds on every ok case (or, when it reads
//! statistics such as `p99865(F_max)`, at every sweep point of every sampled
//! row). A case where a side cannot be computed (an output the solver does
//! not give for it) fails the check: a requirement not shown to hold does
//! not pass. With no ok case the check is not evaluated.
//!
//! The margin (pytest's "by how much"): for `A <= B` (or `<`) with A and B
//! positive in every evaluated case, the margin of safety B/A − 1; for `>=`
//! (or `>`) A/B − 1; otherwise the difference B − A (or A − B), in the
//! check's unit. The worst case is the one with the smallest margin. The
//! margin of safety is the structural one, MS = allowable/(FS × limit
//! load) − 1 (NASA-STD-5001B, "Structural Design and Test Factors of Safety
//! for Spaceflight Hardware", §3 definitions), with A the factored load and B
//! the allowable: `F_design <= 1300 [lbf]` with `F_design = 1.5 * F_max`.

use super::{Claim, Status};
use crate::batch::MatrixResults;
use crate::format::number::fmt_sig;
use crate::formula::{CmpOp, Requirement, Statistic};
use crate::matrix::formulas::Check;
use crate::stats;

/// What ties a user's check to its matrix.
#[derive(Debug, Clone, PartialEq)]
pub struct UserCheck {
    /// Index of the matrix in the run.
    pub matrix: usize,
    /// The id as written (`riser`); the claim's id is `check.riser`.
    pub id: String,
    /// The columns the check reads, for placing it beside a figure.
    pub columns: Vec<String>,
    pub line: u64,
}

/// One evaluated point: a case, or a sampled row at one sweep point.
struct Point {
    /// The case id, or the row id for statistics.
    at: String,
    a: f64,
    b: f64,
    holds: bool,
}

/// Every `# check:` of every matrix, in matrix then file order.
pub fn evaluate(results: &[MatrixResults]) -> Vec<Claim> {
    let mut out = Vec::new();
    for (mi, r) in results.iter().enumerate() {
        for check in &r.matrix.formulas.checks {
            out.push(evaluate_check(mi, r, check));
        }
    }
    out
}

fn evaluate_check(mi: usize, r: &MatrixResults, check: &Check) -> Claim {
    let points = if check.per_solver[0].statistics.is_empty() {
        Ok(per_case(r, check))
    } else {
        per_sample_group(r, check)
    };
    let file = r.matrix.source_name();
    let mut claim = Claim {
        id: intern(&format!("check.{}", check.id)),
        source: intern(&format!("{}:{}", file, check.line)),
        statement: intern(&check.statement),
        check: intern(&check.expr),
        status: Status::NotEvaluated,
        detail: String::new(),
        reason: None,
        user: Some(UserCheck {
            matrix: mi,
            id: check.id.clone(),
            columns: check.columns.clone(),
            line: check.line,
        }),
    };
    let points = match points {
        Ok(p) => p,
        Err(why) => {
            claim.status = Status::Fail;
            claim.detail = why;
            return claim;
        }
    };
    if points.is_empty() {
        claim.detail = "no ok case to evaluate it on".into();
        return claim;
    }
    let op = check.per_solver[0].comparison.op;
    let ratio = points.iter().all(|p| p.a > 0.0 && p.b > 0.0);
    let margin = |p: &Point| margin(op, p.a, p.b, ratio);
    let worst = points
        .iter()
        .filter(|p| !p.a.is_nan() && !p.b.is_nan())
        .min_by(|x, y| margin(x).total_cmp(&margin(y)));
    let failed: Vec<&Point> = points.iter().filter(|p| !p.holds).collect();
    let absent = points.iter().find(|p| p.a.is_nan() || p.b.is_nan());
    claim.status = Status::passed_if(failed.is_empty());
    let unit = |v: f64| {
        let u = check.unit.as_str();
        let shown = fmt_sig(check.conversion.from_si(v));
        if u == "-" {
            shown
        } else {
            format!("{shown} {u}")
        }
    };
    let what = if check.per_solver[0].statistics.is_empty() {
        "cases"
    } else {
        "sampled rows"
    };
    let mut detail = format!(
        "{} of {} {what} hold",
        points.len() - failed.len(),
        points.len()
    );
    if let Some(p) = absent {
        detail.push_str(&format!(
            "; in {} a side cannot be computed (a value the solver does not give)",
            p.at
        ));
    }
    if let Some(w) = worst {
        // Each side as written, with its value; a side that reads no
        // column is shown by its value alone.
        let comparison = &check.per_solver[0].comparison;
        let side = |f: &crate::formula::Compiled, v: f64| {
            let (start, end) = f.span();
            match check.expr.get(start..end) {
                Some(text) if !f.slots().is_empty() => format!("{text} = {}", unit(v)),
                _ => unit(v),
            }
        };
        let lhs = side(&comparison.lhs, w.a);
        let rhs = side(&comparison.rhs, w.b);
        let m = margin(w);
        let margin_text = if ratio {
            format!("margin of safety {}", fmt_sig(m))
        } else {
            format!("margin {}", unit_diff(check, m))
        };
        detail.push_str(&format!(
            "; worst {}: {lhs} {} {rhs}; {margin_text}",
            w.at,
            if w.holds { op.symbol() } else { negated(op) },
        ));
    }
    claim.detail = detail;
    claim
}

/// A difference in the check's unit (no offset: a temperature difference).
fn unit_diff(check: &Check, d: f64) -> String {
    let shown = fmt_sig(d / check.conversion.scale);
    if check.unit == "-" {
        shown
    } else {
        format!("{shown} {}", check.unit)
    }
}

/// The margin of `A op B` (see the module documentation).
fn margin(op: CmpOp, a: f64, b: f64, ratio: bool) -> f64 {
    match (op, ratio) {
        (CmpOp::Le | CmpOp::Lt, true) => b / a - 1.0,
        (CmpOp::Ge | CmpOp::Gt, true) => a / b - 1.0,
        (CmpOp::Le | CmpOp::Lt, false) => b - a,
        _ => a - b,
    }
}

/// The operator that held instead, for a failed point (`>` for `<=`).
fn negated(op: CmpOp) -> &'static str {
    match op {
        CmpOp::Le => ">",
        CmpOp::Lt => ">=",
        CmpOp::Ge => "<",
        CmpOp::Gt => "<=",
        CmpOp::Eq => "!=",
        CmpOp::Ne => "==",
    }
}

/// The check on every ok case.
fn per_case(r: &MatrixResults, check: &Check) -> Vec<Point> {
    let m = &r.matrix;
    let (mut inputs, mut slots) = (Vec::new(), Vec::new());
    let mut points = Vec::new();
    for i in 0..m.cases.len() {
        if !r.is_ok(i) {
            continue;
        }
        let s = m.cases.solver(i);
        m.cases.values_into(i, &mut inputs);
        let n = m.solvers[s].outputs().len();
        m.formulas
            .fill_solved(s, n, &inputs, |k| r.output(i, k), &mut slots);
        let req = &check.per_solver[s];
        points.push(point(m.cases.id(i).to_string(), req, &slots));
    }
    points
}

fn point(at: String, req: &Requirement, slots: &[f64]) -> Point {
    let a = req.comparison.lhs.eval(slots);
    let b = req.comparison.rhs.eval(slots);
    Point {
        at,
        a,
        b,
        holds: req.comparison.op.holds(a, b),
    }
}

/// The check on the statistics of each sampled row at each sweep point; the
/// plain names it reads are inputs (checked when the matrix is read), taken
/// from the row, and must not be dispersed.
fn per_sample_group(r: &MatrixResults, check: &Check) -> Result<Vec<Point>, String> {
    let m = &r.matrix;
    let (mut inputs, mut slots) = (Vec::new(), Vec::new());
    let mut points = Vec::new();
    for g in &m.sample_groups {
        let s = g.solver;
        let req = &check.per_solver[s];
        let layout = &m.formulas.layouts[s];
        let n = m.solvers[s].outputs().len();
        let cases = g.first..g.first + g.count;
        let Some(first) = cases.clone().find(|&i| r.is_ok(i)) else {
            continue;
        };
        for k in req
            .comparison
            .lhs
            .slots()
            .iter()
            .chain(req.comparison.rhs.slots())
        {
            if let Some(&(p, _)) = layout.inputs.iter().find(|&&(_, slot)| slot == k.index())
                && g.inputs.contains(&p)
            {
                return Err(format!(
                    "`{}` is dispersed in row {} (line {}): use a statistic of it, e.g. `mean({})`",
                    layout.names[k.index()],
                    g.row,
                    g.line,
                    layout.names[k.index()]
                ));
            }
        }
        // The values of each column a statistic reads, over the ok samples.
        let mut columns: Vec<Vec<f64>> = vec![Vec::with_capacity(g.count); req.statistics.len()];
        for i in cases.clone().filter(|&i| r.is_ok(i)) {
            m.cases.values_into(i, &mut inputs);
            m.formulas
                .fill_solved(s, n, &inputs, |k| r.output(i, k), &mut slots);
            for (col, st) in columns.iter_mut().zip(&req.statistics) {
                col.push(slots[st.column.index()]);
            }
        }
        m.cases.values_into(first, &mut inputs);
        m.formulas
            .fill_solved(s, n, &inputs, |k| r.output(first, k), &mut slots);
        let base = layout.width;
        slots.resize(base + req.statistics.len(), f64::NAN);
        for (k, (col, st)) in columns.iter_mut().zip(&req.statistics).enumerate() {
            slots[base + k] = statistic(st.statistic, col);
        }
        points.push(point(g.row.clone(), req, &slots));
    }
    Ok(points)
}

/// A statistic of `values` (NaN when any value is absent: a statistic of
/// values that are not all there is not known).
fn statistic(st: Statistic, values: &mut [f64]) -> f64 {
    if values.is_empty() || values.iter().any(|v| v.is_nan()) {
        return f64::NAN;
    }
    values.sort_by(f64::total_cmp);
    match st {
        Statistic::Percentile(p) => stats::percentile(values, p),
        Statistic::Mean => stats::mean_sd(values).0,
        Statistic::Sd => stats::mean_sd(values).1,
        Statistic::Min => values[0],
        Statistic::Max => values[values.len() - 1],
    }
}

/// Text interned once per distinct value: a [`Claim`]'s text fields are
/// `&'static str` (the Notes' claims table), and a user's check is shown as
/// one. Each distinct text is allocated once for the life of the process,
/// bounded by the checks in the input files. (The solver contract holds no
/// such text: solvers own their declarations.)
fn intern(s: &str) -> &'static str {
    use std::collections::HashSet;
    use std::sync::{Mutex, OnceLock};
    static TABLE: OnceLock<Mutex<HashSet<&'static str>>> = OnceLock::new();
    let mut t = TABLE
        .get_or_init(Default::default)
        .lock()
        .unwrap_or_else(|e| e.into_inner());
    if let Some(&x) = t.get(s) {
        return x;
    }
    let x: &'static str = Box::leak(s.to_string().into_boxed_str());
    t.insert(x);
    x
}
