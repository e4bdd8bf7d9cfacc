//! The results reader of `diff`: bytes → a schema and a table, or an error;
//! a table compared with itself has no differences. The input is the
//! `results.schema.json` bytes, a NUL, then the `results.csv` bytes.
#![no_main]
use casebook::diff::{self, stream};
use casebook::format::results::ResultsSchema;
use libfuzzer_sys::fuzz_target;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    let Some(split) = data.iter().position(|&b| b == 0) else {
        return;
    };
    let (schema, table) = (&data[..split], &data[split + 1..]);
    let Ok(schema) = ResultsSchema::parse(Path::new("results.schema.json"), schema) else {
        return;
    };
    let p = Path::new("results.csv");
    let (Ok(a), Ok(b)) = (
        stream::Table::new(p, table, &schema),
        stream::Table::new(p, table, &schema),
    ) else {
        return;
    };
    let mut d = diff::MatrixDiff::default();
    if stream::compare_tables(a, b, &schema, &schema, &diff::Tolerances::default(), &mut d).is_ok() {
        // Duplicate ids may pair up differently, so only the structure is checked.
        assert!(d.cases_added.is_empty() && d.cases_removed.is_empty());
        let _ = diff::render::markdown(&diff::Diff { matrices: vec![d], ..Default::default() });
    }
});
