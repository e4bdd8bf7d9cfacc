//! The results table of one matrix, cell by cell: the one place that decides
//! column order, headers and values, shared by the CSV, JSON and HTML writers.

use crate::batch::MatrixResults;
use crate::solver::{ParamKind, Value};

/// One cell of the results table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Cell<'a> {
    Empty,
    Text(&'a str),
    Number(f64),
    Integer(i64),
    Bool(bool),
}

use crate::format::results::{META, Role};

/// A column header as the writer sees it: the solvers' own names and units.
pub type Column<'r> = crate::format::results::Column<&'r str>;

/// All columns: `case, solver, status, message`, inputs, outputs.
pub fn columns(r: &MatrixResults) -> Vec<Column<'_>> {
    let mut cols: Vec<Column> = META
        .iter()
        .map(|&name| Column {
            name,
            unit: None,
            role: Role::Meta,
        })
        .collect();
    cols.extend(r.matrix.columns.iter().map(|c| Column {
        name: &c.name,
        unit: (!c.unit.is_empty()).then_some(&*c.unit),
        role: Role::Input,
    }));
    cols.extend(r.outputs.iter().map(|o| Column {
        name: &o.name,
        unit: Some(&o.unit),
        role: o.role(),
    }));
    cols
}

/// Precomputed lookups so that producing a row costs no searching.
pub struct RowMaker<'r> {
    r: &'r MatrixResults,
    /// Per solver: per input column, the solver's parameter index.
    inputs: Vec<Vec<Option<usize>>>,
}

impl<'r> RowMaker<'r> {
    pub fn new(r: &'r MatrixResults) -> Self {
        let inputs = r
            .matrix
            .solvers
            .iter()
            .map(|s| {
                r.matrix
                    .columns
                    .iter()
                    .map(|c| s.params().iter().position(|p| p.name == c.name))
                    .collect()
            })
            .collect();
        RowMaker { r, inputs }
    }

    /// Fill `out` with the cells of case `i`, in [`columns`] order.
    pub fn row(&self, i: usize, out: &mut Vec<Cell<'r>>) {
        out.clear();
        let r = self.r;
        let cases = &r.matrix.cases;
        let s = cases.solver(i);
        let solver: &'r dyn crate::solver::Solver = &*r.matrix.solvers[s];
        out.push(Cell::Text(cases.id(i)));
        out.push(Cell::Text(solver.name()));
        match r.error(i) {
            None => {
                out.push(Cell::Text("ok"));
                out.push(Cell::Empty);
            }
            Some(e) => {
                out.push(Cell::Text("error"));
                out.push(Cell::Text(e));
            }
        }
        let outputs = r.outcomes.outputs(i);
        for (c, col) in r.matrix.columns.iter().enumerate() {
            let v = self.inputs[s][c].and_then(|p| cases.value(i, p));
            out.push(match (v, &col.kind) {
                (None, _) => Cell::Empty,
                (Some(Value::Number(x)), _) => Cell::Number(col.conversion.from_si(x)),
                (Some(Value::Integer(x)), _) => Cell::Integer(x),
                (Some(Value::Bool(b)), _) => Cell::Bool(b),
                (Some(Value::Choice(k)), ParamKind::Choice(names)) => {
                    names.get(k).map_or(Cell::Empty, Cell::Text)
                }
                (Some(Value::Choice(_)), _) => Cell::Empty,
            });
        }
        for o in &r.outputs {
            let v = o.per_solver[s].and_then(|k| outputs.get(k));
            out.push(v.map_or(Cell::Empty, |x| Cell::Number(o.conversion.from_si(x))));
        }
    }
}
