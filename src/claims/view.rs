//! One typed view of a run's results for the claims: the ok cases of one
//! solver, read by declared name in SI. Reading a parameter or output the
//! solver does not declare is a bug in the claim and panics (the claims' tests
//! run every evaluator), so renaming an output cannot silently turn a claim
//! into "not evaluated".

use crate::batch::{MatrixResults, Outputs};
use crate::matrix::Cases;
use crate::solver::{ParamKind, Solver, Value};

/// One successfully solved case.
#[derive(Clone, Copy)]
pub struct CaseView<'a> {
    /// The matrix's name.
    pub matrix: &'a str,
    /// The case id.
    pub id: &'a str,
    solver: &'a dyn Solver,
    /// The matrix's cases and this one's index in them.
    cases: &'a Cases,
    i: usize,
    /// SI (see [`crate::batch::OutcomeTable`]).
    outputs: Outputs<'a>,
}

/// The ok cases of the solver named `solver`, in run order (matrices, then rows).
pub fn cases_of<'a>(
    results: &'a [&'a MatrixResults],
    solver: &'a str,
) -> impl Iterator<Item = CaseView<'a>> + 'a {
    results.iter().flat_map(move |&r| {
        let cases = &r.matrix.cases;
        (0..cases.len()).filter_map(move |i| {
            let s: &'a dyn Solver = &*r.matrix.solvers[cases.solver(i)];
            (s.name() == solver && r.is_ok(i)).then(|| CaseView {
                matrix: &r.matrix.name,
                id: cases.id(i),
                solver: s,
                cases,
                i,
                outputs: r.outcomes.outputs(i),
            })
        })
    })
}

/// An ok case of one solver with the inputs and outputs a claim named,
/// read by position (SI; `None` when empty or not applicable).
pub struct Row<'a, const P: usize, const O: usize> {
    pub case: CaseView<'a>,
    pub inputs: [Option<f64>; P],
    pub outputs: [Option<f64>; O],
}

/// The ok cases of the solver named `solver`, in run order, each with the
/// numeric `inputs` and `outputs` named here. The names are resolved to
/// positions once per matrix, not per case; a name the solver does not
/// declare panics, as [`CaseView::number`] and [`CaseView::output`] do.
pub fn cases_with<'a, const P: usize, const O: usize>(
    results: &'a [&'a MatrixResults],
    solver: &'a str,
    inputs: [&'a str; P],
    outputs: [&'a str; O],
) -> impl Iterator<Item = Row<'a, P, O>> + 'a {
    results.iter().flat_map(move |&r| {
        let cases = &r.matrix.cases;
        let found = r.matrix.solvers.iter().position(|s| s.name() == solver);
        let resolved = found.map(|s| {
            let solver: &'a dyn Solver = &*r.matrix.solvers[s];
            let param = |name: &str| {
                solver
                    .params()
                    .iter()
                    .position(|p| p.name == name)
                    .unwrap_or_else(|| panic!("{} declares no parameter `{name}`", solver.name()))
            };
            let output = |name: &str| {
                solver
                    .outputs()
                    .iter()
                    .position(|o| o.name == name)
                    .unwrap_or_else(|| panic!("{} declares no output `{name}`", solver.name()))
            };
            (s, solver, inputs.map(param), outputs.map(output))
        });
        let n = if resolved.is_some() { cases.len() } else { 0 };
        (0..n).filter_map(move |i| {
            let (s, solver, params, outs) = resolved.as_ref()?;
            if cases.solver(i) != *s || !r.is_ok(i) {
                return None;
            }
            let values = r.outcomes.outputs(i);
            Some(Row {
                case: CaseView {
                    matrix: &r.matrix.name,
                    id: cases.id(i),
                    solver: *solver,
                    cases,
                    i,
                    outputs: values,
                },
                inputs: params.map(|k| number_of(cases.value(i, k))),
                outputs: outs.map(|k| values.get(k)),
            })
        })
    })
}

/// A parameter's value as a real number.
fn number_of(v: Option<Value>) -> Option<f64> {
    match v {
        Some(Value::Number(v)) => Some(v),
        Some(Value::Integer(v)) => Some(v as f64),
        _ => None,
    }
}

impl<'a> CaseView<'a> {
    fn param(&self, name: &str) -> (Option<Value>, &'a ParamKind) {
        let k = self
            .solver
            .params()
            .iter()
            .position(|p| p.name == name)
            .unwrap_or_else(|| panic!("{} declares no parameter `{name}`", self.solver.name()));
        let solver: &'a dyn Solver = self.solver;
        (self.cases.value(self.i, k), &solver.params()[k].kind)
    }

    /// A numeric input (SI), `None` when empty.
    pub fn number(&self, name: &str) -> Option<f64> {
        number_of(self.param(name).0)
    }

    /// The chosen name of a choice input, `None` when empty.
    pub fn choice(&self, name: &str) -> Option<&'a str> {
        match self.param(name) {
            (Some(Value::Choice(k)), ParamKind::Choice(names)) => names.get(k),
            _ => None,
        }
    }

    /// Every parameter of the solver with this case's value (SI), in the
    /// solver's order: for claims that group cases by "all inputs equal but…".
    pub fn inputs(&self) -> impl Iterator<Item = (&'a str, Option<Value>)> + '_ {
        let solver: &'a dyn Solver = self.solver;
        solver
            .params()
            .iter()
            .enumerate()
            .map(|(k, p)| (&*p.name, self.cases.value(self.i, k)))
    }

    /// An output (SI), `None` where it does not apply to this case.
    pub fn output(&self, name: &str) -> Option<f64> {
        let k = self
            .solver
            .outputs()
            .iter()
            .position(|o| o.name == name)
            .unwrap_or_else(|| panic!("{} declares no output `{name}`", self.solver.name()));
        self.outputs.get(k)
    }
}

#[cfg(test)]
mod tests {
    use super::cases_of;
    use crate::claims::testing::results;

    const CSV: &str = "case,solver,p,T,theta,M1,altitude\na,gas.equilibrium_air,1e5,300,,,\nb,shock.oblique,,,10,5,0\n";

    #[test]
    fn reads_declared_names_of_one_solver() {
        let m = results("view", CSV, |i, name| {
            (i == 0 && name == "rho").then_some(1.25)
        });
        let r = [&m];
        let cases: Vec<_> = cases_of(&r, "gas.equilibrium_air").collect();
        assert_eq!(cases.len(), 1);
        assert_eq!((cases[0].matrix, cases[0].id), ("view", "a"));
        assert_eq!(cases[0].number("p"), Some(1e5));
        assert_eq!(cases[0].output("rho"), Some(1.25));
        assert_eq!(cases[0].output("a"), None);
        assert_eq!(cases_of(&r, "shock.oblique").count(), 1);
    }

    #[test]
    #[should_panic(expected = "declares no output `rho_typo`")]
    fn an_undeclared_output_is_a_bug() {
        let m = results("view", CSV, |_, _| None);
        let r = [&m];
        let case = cases_of(&r, "gas.equilibrium_air").next().unwrap();
        case.output("rho_typo");
    }
}
