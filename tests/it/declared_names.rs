//! Charts, includes and claims name only what exists: a bundled matrix whose
//! chart or include names an undeclared output, series or fragment does not
//! load (a file error), and every claim's row names a registered solver and
//! outputs it declares.

use casebook::matrix::{self, Limits};
use std::path::{Path, PathBuf};

const HEAD: &str = "case,solver,altitude [km]\na,atmosphere.us1976,lin:0:10:6\n";

fn parse(directives: &str) -> Result<matrix::Matrix, String> {
    let text = format!("{directives}\n{HEAD}");
    matrix::parse(Path::new("names.csv"), text.as_bytes(), &Limits::default())
        .map_err(|e| e.to_string())
}

#[test]
fn bundled_matrices_name_declared_outputs_and_fragments() {
    let dir = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/inputs"));
    let files = casebook::run::discover(&[dir]).unwrap();
    let (matrices, errors) = casebook::run::load_all(&files, &Limits::default());
    assert!(errors.is_empty(), "{errors:?}");
    assert!(matrices.iter().any(|m| !m.directives.charts.is_empty()));
    assert!(matrices.iter().any(|m| !m.directives.includes.is_empty()));
}

#[test]
fn a_chart_or_include_naming_nothing_is_a_file_error() {
    assert!(parse("# chart: Density | x=altitude | y=rho").is_ok());
    let e = parse("# chart: Density | x=altitude | y=rho_typo").unwrap_err();
    assert!(e.contains("rho_typo"), "{e}");
    assert!(parse("# include: heating-fig2").is_ok());
    let e = parse("# include: heating-fig9").unwrap_err();
    assert!(
        e.contains("heating-fig9") && e.contains("heating-fig2"),
        "{e}"
    );
}

#[test]
fn every_claim_row_names_a_declared_solver_and_outputs() {
    for row in casebook::claims::table::TABLE {
        let solver = casebook::solvers::find(row.solver)
            .unwrap_or_else(|| panic!("claim {}: no solver {}", row.id, row.solver));
        for o in row.outputs {
            assert!(
                solver.outputs().iter().any(|d| d.name == *o)
                    || solver.series().iter().any(|s| s == o),
                "claim {}: {} declares no output {o}",
                row.id,
                row.solver
            );
        }
    }
}
