//! Every solver's declared parameter groups ("exactly one of `T`, `h`") are
//! true of the bundled cases, and the solver refuses a case that breaks one:
//! each bundled case (the first of each matrix and solver) is solved again with
//! one group broken and must give a case error.

use casebook::matrix::Limits;
use casebook::solver::{Group, Inputs, Presence, Solver, Value};
use std::path::PathBuf;

fn bundled() -> Vec<casebook::matrix::Matrix> {
    let dir = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/inputs"));
    let files = casebook::run::discover(&[dir]).expect("inputs/ is readable");
    let (matrices, errors) = casebook::run::load_all(&files, &Limits::default());
    assert!(errors.is_empty(), "bundled inputs load: {errors:?}");
    matrices
}

fn position(solver: &dyn Solver, name: &str) -> usize {
    solver
        .params()
        .iter()
        .position(|p| p.name == name)
        .unwrap_or_else(|| panic!("{}: group names undeclared `{name}`", solver.name()))
}

/// The values of a case with `group` broken: a given parameter removed, or
/// one more given.
fn broken(solver: &dyn Solver, values: &[Option<Value>], group: &Group) -> Vec<Option<Value>> {
    let mut v = values.to_vec();
    let given: Vec<usize> = group
        .names()
        .iter()
        .map(|n| position(solver, n))
        .filter(|&k| v[k].is_some())
        .collect();
    let absent = group
        .names()
        .iter()
        .map(|n| position(solver, n))
        .find(|&k| v[k].is_none());
    match group {
        Group::ExactlyOne(_) | Group::AtLeastOne(_) => {
            for k in given {
                v[k] = None;
            }
        }
        Group::AllOrNone(_) => match (given.first(), absent) {
            (Some(&k), _) if absent.is_none() => v[k] = None,
            (_, Some(k)) => v[k] = Some(Value::Number(1.0)),
            _ => unreachable!("an all-or-none group either holds fully or not at all"),
        },
    }
    v
}

#[test]
fn declared_groups_name_optional_parameters() {
    for s in casebook::solvers::registry() {
        for g in s.groups() {
            assert!(g.names().len() >= 2, "{}: {}", s.name(), g.describe());
            for n in g.names() {
                let p = &s.params()[position(*s, n)];
                assert!(
                    matches!(p.presence, Presence::Optional),
                    "{}: `{n}` of {} must be optional (a default or a required value always counts as given)",
                    s.name(),
                    g.describe()
                );
            }
        }
    }
}

#[test]
fn bundled_cases_keep_the_groups_and_breaking_one_is_a_case_error() {
    let mut checked = 0;
    for m in bundled() {
        let mut seen = vec![false; m.solvers.len()];
        for case in m.cases.iter() {
            let solver = &*m.solvers[case.solver];
            if case.error.is_some() {
                continue;
            }
            for g in solver.groups() {
                assert!(
                    g.holds(|n| case.values[position(solver, n)].is_some()),
                    "{} case {}: breaks {}",
                    m.name,
                    case.id,
                    g.describe()
                );
            }
            if std::mem::replace(&mut seen[case.solver], true) {
                continue;
            }
            for g in solver.groups() {
                let values = broken(solver, &case.values, g);
                let got = solver.solve(&Inputs {
                    case: "test",
                    specs: solver.params(),
                    values: &values,
                });
                assert!(
                    got.is_err(),
                    "{} case {} with {} broken still solves",
                    m.name,
                    case.id,
                    g.describe()
                );
                checked += 1;
            }
        }
    }
    assert!(checked >= 10, "only {checked} broken groups checked");
}
