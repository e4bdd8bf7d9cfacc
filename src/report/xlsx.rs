//! `results.xlsx` (with `--xlsx`): one sheet per matrix, the same table as
//! results.csv — header with units, numbers as numbers, a frozen header row,
//! failed cases visible (status and message columns, highlighted rows).
//!
//! Byte-deterministic: rust_xlsxwriter writes fixed zip timestamps, and the
//! document's creation time is pinned to SOURCE_DATE_EPOCH, or to the fixed
//! epoch 2000-01-01T00:00:00Z when it is not set.

use super::table::{self, Cell, RowMaker};
use crate::run::Run;
use rust_xlsxwriter::{Color, DocProperties, ExcelDateTime, Format, Workbook, XlsxError};

/// Excel's row limit, header included.
const MAX_ROWS: usize = 1_048_576;
/// Used for the creation time when SOURCE_DATE_EPOCH is not set.
const FIXED_EPOCH: i64 = 946_684_800;

/// A valid, unique sheet name: at most 31 characters, none of `[]:*?/\`.
fn sheet_name(name: &str, taken: &[String]) -> String {
    let base: String = name
        .chars()
        .map(|c| {
            if "[]:*?/\\'".contains(c) || c.is_control() {
                '_'
            } else {
                c
            }
        })
        .take(28)
        .collect();
    let base = if base.trim().is_empty() {
        "matrix".to_string()
    } else {
        base
    };
    let mut candidate = base.clone();
    let mut k = 2;
    while taken.iter().any(|t| t.eq_ignore_ascii_case(&candidate)) {
        candidate = format!("{base}~{k}");
        k += 1;
    }
    candidate
}

/// The workbook's bytes.
pub fn workbook(run: &Run) -> Result<Vec<u8>, XlsxError> {
    let mut wb = Workbook::new();
    let epoch = std::env::var("SOURCE_DATE_EPOCH")
        .ok()
        .and_then(|s| s.trim().parse::<i64>().ok())
        .unwrap_or(FIXED_EPOCH);
    let created = ExcelDateTime::from_timestamp(epoch)?;
    wb.set_properties(
        &DocProperties::new()
            .set_title("casebook results")
            .set_creation_datetime(&created),
    );
    let bold = Format::new()
        .set_bold()
        .set_background_color(Color::RGB(0xF0F0F0));
    let error = Format::new().set_background_color(Color::RGB(0xFFE0E0));
    let mut taken: Vec<String> = Vec::new();
    for r in &run.matrices {
        let name = sheet_name(&r.matrix.name, &taken);
        taken.push(name.clone());
        let ws = wb.add_worksheet();
        ws.set_name(&name)?;
        let cols = table::columns(r);
        for (c, col) in cols.iter().enumerate() {
            ws.write_string_with_format(0, c as u16, col.header(), &bold)?;
            ws.set_column_width(
                c as u16,
                (col.header().chars().count() as f64 + 2.0).max(10.0),
            )?;
        }
        ws.set_freeze_panes(1, 0)?;
        let maker = RowMaker::new(r);
        let mut cells = Vec::with_capacity(cols.len());
        let n = r.matrix.cases.len().min(MAX_ROWS - 2);
        for i in 0..n {
            maker.row(i, &mut cells);
            let row = (i + 1) as u32;
            let failed = !r.is_ok(i);
            for (c, cell) in cells.iter().enumerate() {
                let c = c as u16;
                match (*cell, failed) {
                    (Cell::Empty, false) => {}
                    (Cell::Empty, true) => {
                        ws.write_blank(row, c, &error)?;
                    }
                    (Cell::Text(t), false) => {
                        ws.write_string(row, c, t)?;
                    }
                    (Cell::Text(t), true) => {
                        ws.write_string_with_format(row, c, t, &error)?;
                    }
                    (Cell::Number(v), _) => {
                        ws.write_number(row, c, v)?;
                    }
                    (Cell::Integer(v), _) => {
                        ws.write_number(row, c, v as f64)?;
                    }
                    (Cell::Bool(b), _) => {
                        ws.write_boolean(row, c, b)?;
                    }
                }
            }
        }
        if r.matrix.cases.len() > n {
            ws.write_string(
                (n + 1) as u32,
                0,
                format!(
                    "… {} more cases: over Excel's row limit, see results.csv",
                    r.matrix.cases.len() - n
                ),
            )?;
        }
    }
    if run.matrices.is_empty() {
        wb.add_worksheet().write_string(0, 0, "no matrices")?;
    }
    wb.save_to_buffer()
}

#[cfg(test)]
mod tests {
    use super::sheet_name;

    #[test]
    fn sheet_names_are_valid_and_unique() {
        let taken = vec!["results".to_string()];
        assert_eq!(sheet_name("Results", &taken), "Results~2");
        assert_eq!(sheet_name("a[b]:c*?/", &[]), "a_b__c___");
        assert!(sheet_name(&"x".repeat(100), &[]).chars().count() <= 31);
    }
}
