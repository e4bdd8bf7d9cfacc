//! The Notes' textual claims, checked against the results of a run.
//!
//! A claim judges the matrices that opt in to it with `# claims:` (the
//! Notes' own matrices do); where none of their cases is in its scope it is
//! reported as not evaluated (never as a pass). A matrix that opts in to
//! nothing gets none of the Notes' claims.

pub mod boom;
pub mod glide;
pub mod parachute;
pub mod table;
pub mod two_body;
pub mod user;
pub mod view;

use crate::batch::MatrixResults;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    Pass,
    Fail,
    /// Reported for information; never fails a run (e.g. a claim the Note
    /// makes that we found does not hold in a sub-range, shown honestly).
    Info,
    NotEvaluated,
    /// The model does not reproduce the statement; the claim's `detail`
    /// says by how much and its `reason` why. Never shown as a pass, never
    /// fails a run (not even with `--strict`): it is a finding, not a bug.
    Differs,
}

impl Status {
    /// `Pass` when the check held, `Fail` otherwise.
    pub fn passed_if(ok: bool) -> Status {
        if ok { Status::Pass } else { Status::Fail }
    }

    /// The status as the README, the pages, summary.md and junit.xml name it.
    pub fn as_str(self) -> &'static str {
        match self {
            Status::Pass => "pass",
            Status::Fail => "fail",
            Status::Info => "info",
            Status::NotEvaluated => "not evaluated",
            Status::Differs => "differs",
        }
    }
}

/// One claim checked against a run.
#[derive(Debug, Clone, PartialEq)]
pub struct Claim {
    /// Stable id, e.g. `parachute.M_between_1_and_2`.
    pub id: &'static str,
    /// Where the claim is made.
    pub source: &'static str,
    /// The claim in the Note's words.
    pub statement: &'static str,
    /// How it is checked (criterion and tolerance).
    pub check: &'static str,
    pub status: Status,
    /// What was measured, e.g. the worst error found and where.
    pub detail: String,
    /// Why the model does not reproduce the statement (set with status
    /// [`Status::Differs`]).
    pub reason: Option<&'static str>,
    /// For a user's `# check:` requirement: its matrix and the columns it
    /// reads (`None` for the Notes' claims).
    pub user: Option<user::UserCheck>,
}

impl Claim {
    /// This claim with status [`Status::Differs`] and the reason.
    pub fn differs(mut self, reason: &'static str) -> Claim {
        self.status = Status::Differs;
        self.reason = Some(reason);
        self
    }

    /// A claim with no case in its scope (`why` says what was looked for).
    pub fn not_evaluated(
        id: &'static str,
        source: &'static str,
        statement: &'static str,
        check: &'static str,
        why: &str,
    ) -> Claim {
        Claim {
            user: None,
            id,
            source,
            statement,
            check,
            status: Status::NotEvaluated,
            reason: None,
            detail: why.to_string(),
        }
    }
}

/// The Notes' claims over the matrices that opt in to them (`# claims:`), in
/// table order. A claim no matrix opts in to is not listed at all: a user's
/// own matrix is judged by its own `# check:` requirements, not by the
/// Notes' statements. A family's evaluator runs once per distinct set of
/// matrices its rows were opted in by (once, when every row has the same).
pub fn evaluate(results: &[MatrixResults]) -> Vec<Claim> {
    evaluate_rows(results, true, |row, r| {
        r.matrix.directives.claims.iter().any(|n| selects(n, row))
    })
}

/// Every claim of [`table::TABLE`] over all of `results`, whether or not a
/// matrix opted in (with no results: every claim, not evaluated): the
/// reference pages and the claims' own tests.
pub fn evaluate_all(results: &[MatrixResults]) -> Vec<Claim> {
    evaluate_rows(results, false, |_, _| true)
}

/// Whether the `# claims:` name `name` selects `row`: the row's id, or the
/// solver whose Note claims it is (`parachute.linear` selects all five of
/// Fig. 2's).
pub fn selects(name: &str, row: &table::Row) -> bool {
    name == row.id || name == row.solver
}

/// The names `# claims:` accepts: each claim family's solver, then every
/// claim id, in table order.
pub fn names() -> Vec<&'static str> {
    let mut out: Vec<&'static str> = Vec::new();
    for row in table::TABLE {
        if !out.contains(&row.solver) {
            out.push(row.solver);
        }
    }
    out.extend(table::TABLE.iter().map(|r| r.id));
    out
}

fn evaluate_rows(
    results: &[MatrixResults],
    skip_unopted: bool,
    opts_in: impl Fn(&table::Row, &MatrixResults) -> bool,
) -> Vec<Claim> {
    let mut claims: Vec<Claim> = Vec::new();
    // Evaluations made: the family, the matrices (indices), its claims.
    let mut done: Vec<(table::Evaluator, Vec<usize>, Vec<Claim>)> = Vec::new();
    for row in table::TABLE {
        let picked: Vec<usize> = (0..results.len())
            .filter(|&k| opts_in(row, &results[k]))
            .collect();
        if picked.is_empty() && skip_unopted {
            continue;
        }
        let found = done
            .iter()
            .position(|(e, k, _)| std::ptr::fn_addr_eq(*e, row.evaluator) && *k == picked);
        let k = found.unwrap_or_else(|| {
            let matrices: Vec<&MatrixResults> = picked.iter().map(|&k| &results[k]).collect();
            let claims = (row.evaluator)(&matrices);
            done.push((row.evaluator, picked, claims));
            done.len() - 1
        });
        if let Some(c) = done[k].2.iter().find(|c| c.id == row.id) {
            claims.push(c.clone());
        }
    }
    claims
}

/// What a claim is about: the solver whose cases it checks and the outputs it
/// reads, so that a page can show the claim beside the figure of those
/// outputs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Subject {
    pub solver: &'static str,
    pub outputs: &'static [&'static str],
}

/// The subject of claim `id` (its row's solver and outputs); `None` for an
/// id without a row.
pub fn subject(id: &str) -> Option<Subject> {
    table::TABLE.iter().find(|r| r.id == id).map(|r| Subject {
        solver: r.solver,
        outputs: r.outputs,
    })
}

#[cfg(test)]
mod subject_tests {
    use super::subject;
    use crate::solvers;

    /// Every claim a run can produce has a subject naming a registered solver
    /// and outputs that solver declares (or series it returns): a new claim
    /// without one would be shown on no matrix page.
    #[test]
    fn every_claim_has_a_declared_subject() {
        let claims = super::evaluate_all(&[]);
        assert!(!claims.is_empty());
        for c in &claims {
            let s = subject(c.id).unwrap_or_else(|| panic!("claim {} has no subject", c.id));
            let solver = solvers::REGISTRY
                .iter()
                .find(|x| x.name() == s.solver)
                .unwrap_or_else(|| panic!("claim {}: unknown solver {}", c.id, s.solver));
            for o in s.outputs {
                let declared = solver.outputs().iter().any(|d| d.name == *o)
                    || solver.series().iter().any(|s| s == o);
                assert!(
                    declared,
                    "claim {}: {} declares no output {o}",
                    c.id, s.solver
                );
            }
        }
        assert!(subject("no.such_claim").is_none());
    }

    /// Every row is evaluated, once, in table order, and nothing else is: a
    /// claim an evaluator produces without a row (or a row no evaluator
    /// produces) fails here.
    #[test]
    fn every_row_is_evaluated_in_table_order() {
        let ids: Vec<&str> = super::evaluate_all(&[]).iter().map(|c| c.id).collect();
        let rows: Vec<&str> = super::table::TABLE.iter().map(|r| r.id).collect();
        assert_eq!(ids, rows);
        for c in super::evaluate_all(&[]) {
            let r = super::table::row(c.id);
            assert_eq!(
                (c.source, c.statement, c.check),
                (r.source, r.statement, r.check)
            );
        }
    }
}

/// Synthetic results for the claims' tests: a matrix parsed from CSV text
/// whose cases "ran" with outputs set by hand.
#[cfg(test)]
pub(crate) mod testing {
    use crate::batch::{self, MatrixResults};
    use crate::matrix::{self, Limits};
    use crate::solver::Outcome;
    use std::path::Path;

    /// `csv` parsed as `name.csv`; case `i`'s output `name` is
    /// `output(i, name)` (SI; `None`: not given).
    pub fn results(
        name: &str,
        csv: &str,
        output: impl Fn(usize, &str) -> Option<f64>,
    ) -> MatrixResults {
        let m = matrix::parse(
            Path::new(&format!("{name}.csv")),
            csv.as_bytes(),
            &Limits::default(),
        )
        .expect("test matrix parses");
        let outcomes = (0..m.cases.len())
            .map(|i| {
                let solver = &m.solvers[m.cases.solver(i)];
                Ok(Outcome {
                    values: solver
                        .outputs()
                        .iter()
                        .map(|o| output(i, &o.name))
                        .collect(),
                    series: vec![],
                })
            })
            .collect();
        MatrixResults {
            outputs: batch::output_columns(&m),
            outcomes: batch::OutcomeTable::from_outcomes(m.output_width(), outcomes),
            matrix: m,
            solver_logs: Vec::new(),
        }
    }

    /// The claim `id` among `claims`.
    pub fn find<'c>(claims: &'c [super::Claim], id: &str) -> &'c super::Claim {
        claims
            .iter()
            .find(|c| c.id == id)
            .unwrap_or_else(|| panic!("no claim {id}"))
    }
}

#[cfg(test)]
mod status_tests {
    use super::Status;

    /// The names the README's status list documents, one per status (the
    /// pages and junit.xml key their styling and `<skipped>` on them).
    #[test]
    fn statuses_have_their_documented_names() {
        let all = [
            (Status::Pass, "pass"),
            (Status::Fail, "fail"),
            (Status::Info, "info"),
            (Status::NotEvaluated, "not evaluated"),
            (Status::Differs, "differs"),
        ];
        for (s, name) in all {
            assert_eq!(s.as_str(), name);
        }
        assert_eq!(Status::passed_if(true), Status::Pass);
        assert_eq!(Status::passed_if(false), Status::Fail);
    }
}

#[cfg(test)]
mod opt_in_tests {
    use super::testing::results;
    use super::{Status, evaluate};

    /// A parachute.linear matrix with M from the closed form's range; `head`
    /// holds its directives.
    fn linear(name: &str, head: &str, m: f64) -> crate::batch::MatrixResults {
        let csv =
            format!("{head}case,solver,n,tf_T\na,parachute.linear,2,1\nb,parachute.linear,2,3\n");
        let tf_t = [1.0, 3.0];
        results(name, &csv, move |i, o| match o {
            "M" => Some(m),
            "dt_T" => Some(0.25),
            "M_approx_raw" => Some(1.0 + 2.0 / (std::f64::consts::TAU * tf_t[i])),
            "approx_err_raw" => Some(0.0),
            _ => None,
        })
    }

    #[test]
    fn a_matrix_gets_only_the_claims_it_opts_in_to() {
        // No `# claims:`: none of the Notes' claims, not even as "not evaluated".
        assert!(evaluate(&[linear("own", "", 1.5)]).is_empty());
        // The family by its solver: Fig. 2's five claims, nothing else.
        let fam = evaluate(&[linear("fig2", "# claims: parachute.linear\n", 1.5)]);
        let ids: Vec<&str> = fam.iter().map(|c| c.id).collect();
        let want: Vec<&str> = super::table::TABLE
            .iter()
            .filter(|r| r.solver == "parachute.linear")
            .map(|r| r.id)
            .collect();
        assert_eq!(ids, want);
        assert_eq!(fam[0].status, Status::Pass, "{fam:?}");
        // One claim by id.
        let one = evaluate(&[linear(
            "one",
            "# claims: parachute.M_between_1_and_2\n",
            1.5,
        )]);
        assert_eq!(one.len(), 1);
        assert_eq!(
            (one[0].id, one[0].status),
            ("parachute.M_between_1_and_2", Status::Pass)
        );
    }

    #[test]
    fn a_claim_judges_only_the_matrices_that_opt_in_to_it() {
        // M = 2.5 breaks "M between 1 and 2": it fails only where opted in.
        let bad_own = linear("own", "", 2.5);
        let good = linear("fig2", "# claims: parachute.M_between_1_and_2\n", 1.5);
        let c = evaluate(&[bad_own, good]);
        assert_eq!(c[0].status, Status::Pass, "{c:?}");
        let bad = linear("fig2", "# claims: parachute.M_between_1_and_2\n", 2.5);
        assert_eq!(evaluate(&[bad])[0].status, Status::Fail);
        // Two rows of one family opted in by different matrices: each row
        // sees its own matrix (here the bad one only judges the other row).
        let a = linear("a", "# claims: parachute.M_between_1_and_2\n", 1.5);
        let b = linear("b", "# claims: parachute.M_decreases_with_tf_T\n", 2.5);
        let c = evaluate(&[a, b]);
        assert_eq!(c.len(), 2);
        assert_eq!(
            (c[0].id, c[0].status),
            ("parachute.M_between_1_and_2", Status::Pass)
        );
        assert_eq!(c[1].id, "parachute.M_decreases_with_tf_T");
    }

    #[test]
    fn a_matrix_without_cases_in_scope_leaves_the_claim_not_evaluated() {
        // Opted in to the two-body claims, but its cases are parachute.linear.
        let c = evaluate(&[linear("x", "# claims: parachute.two_body\n", 1.5)]);
        assert_eq!(c.len(), 4);
        assert!(c.iter().all(|c| c.status == Status::NotEvaluated), "{c:?}");
    }
}
