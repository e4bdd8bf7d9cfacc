//! The Notes' textual claims, checked against the results of a run.
//!
//! A claim applies to every matrix whose cases its solver ran; where no case
//! is in its scope it is reported as not evaluated (never as a pass).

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

/// Every claim of [`table::TABLE`], evaluated over the run's results, in
/// table order (each family's evaluator runs once, for all its rows).
pub fn evaluate(results: &[MatrixResults]) -> Vec<Claim> {
    let mut claims: Vec<Claim> = Vec::new();
    for row in table::TABLE {
        // A family's evaluator produces all its rows at once.
        if !claims.iter().any(|c| c.id == row.id) {
            claims.extend((row.evaluator)(results));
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
        let claims = super::evaluate(&[]);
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
        let ids: Vec<&str> = super::evaluate(&[]).iter().map(|c| c.id).collect();
        let rows: Vec<&str> = super::table::TABLE.iter().map(|r| r.id).collect();
        assert_eq!(ids, rows);
        for c in super::evaluate(&[]) {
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
