//! What every workbook fuzz target checks: bytes named `fuzz.EXT` give
//! matrices or a file error, never a panic, hang or runaway allocation, and
//! every case a solver would see has values aligned with its parameters.
use casebook::matrix::{Limits, workbook};

pub fn check(extension: &str, data: &[u8]) {
    let limits = Limits {
        max_file_bytes: 1 << 20,
        max_cell_bytes: 1 << 12,
        max_cases: 10_000,
        // Small inflate limits: a bomb is refused after a few MiB, so an
        // execution stays fast (at 64 MiB the xlsx target ran 90 inputs/s,
        // most of it inflating), and the limits are still exercised.
        max_part_bytes: 1 << 20,
        max_inflated_bytes: 4 << 20,
        ..Limits::default()
    };
    let path = std::path::PathBuf::from(format!("fuzz.{extension}"));
    if let Ok(matrices) = workbook::parse(&path, data.to_vec(), &limits) {
        for m in &matrices {
            assert!(m.cases.len() <= limits.max_cases);
            for c in m.cases.iter() {
                assert_eq!(c.values.len(), m.solvers[c.solver].params().len());
            }
        }
    }
}
