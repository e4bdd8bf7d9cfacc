//! Bytes → matrix or file error; never a panic, hang or runaway allocation.
#![no_main]
use casebook::matrix::{self, Limits};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let limits = Limits {
        max_file_bytes: 1 << 20,
        max_cell_bytes: 1 << 12,
        max_cases: 10_000,
        ..Limits::default()
    };
    if let Ok(m) = matrix::parse(std::path::Path::new("fuzz.csv"), data, &limits) {
        // Every case a solver would see has values aligned with its parameters.
        for c in m.cases.iter() {
            assert_eq!(c.values.len(), m.solvers[c.solver].params().len());
        }
        assert!(m.cases.len() <= limits.max_cases);
        // A matrix of formula rows is cheap to solve: its lets and checks
        // are evaluated as a run would (no physics), and must not panic.
        let formula_only = m.solvers.iter().all(|s| s.name() == "formula");
        if formula_only && !m.formulas.is_empty() && m.cases.len() <= 1_000 {
            let width = m.output_width();
            let r = casebook::batch::solve(m, &|_| {});
            for i in 0..r.outcomes.len() {
                // Nothing beyond the matrix's widest solver and its lets.
                assert!(r.outcomes.outputs(i).get(width).is_none());
            }
            let _ = casebook::claims::user::evaluate(std::slice::from_ref(&r));
        }
    }
});
