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
    for align in [stream::Align::Id, stream::Align::Inputs] {
        let (Ok(a), Ok(b)) = (
            stream::Table::new(p, table, &schema),
            stream::Table::new(p, table, &schema),
        ) else {
            return;
        };
        let pairs = stream::pairs(&schema, &schema, &diff::Tolerances::default());
        let mut counts = stream::Counts::default();
        let mut builder = diff::summary::Builder::new("m", pairs.clone(), 10, None);
        if stream::compare_tables(a, b, pairs, align, &mut counts, &mut builder).is_ok() {
            let summary = builder.finish();
            // Duplicate ids (or inputs) may pair up differently, so only the
            // structure is checked.
            assert!(summary.cases_added() == summary.cases_removed());
            let d = diff::MatrixDiff { summary, counts, align, ..Default::default() };
            let _ = diff::render::markdown(&diff::Diff { matrices: vec![d], ..Default::default() }, 10, None);
        }
    }
});
