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
    }
});
