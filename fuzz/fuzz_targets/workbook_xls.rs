//! .xls workbook bytes → matrices or a file error; never a panic, hang or
//! runaway allocation.
#![no_main]
use casebook::matrix::{Limits, workbook};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let limits = Limits {
        max_file_bytes: 1 << 20,
        max_cell_bytes: 1 << 12,
        max_cases: 10_000,
        max_part_bytes: 64 << 20,
        max_inflated_bytes: 128 << 20,
        ..Limits::default()
    };
    let path = std::path::Path::new("fuzz.xls");
    if let Ok(matrices) = workbook::parse(path, data.to_vec(), &limits) {
        for m in &matrices {
            assert!(m.cases.len() <= limits.max_cases);
            for c in m.cases.iter() {
                assert_eq!(c.values.len(), m.solvers[c.solver].params().len());
            }
        }
    }
});
