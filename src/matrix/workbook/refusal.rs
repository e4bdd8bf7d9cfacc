//! The file errors that the bounds checks of every workbook format share
//! ([`super::xlsx`], [`super::ods`], [`super::xls`]): one wording for one
//! limit, whichever reader meets it.

use crate::matrix::Limits;
use crate::matrix::error::{FileError, Location, cell_name};
use std::path::Path;

/// What to do with a file no spreadsheet program writes.
pub const RESAVE: &str = "open the workbook in Excel or LibreOffice and save it again (a program that writes this is not a spreadsheet program, or the file was altered)";

/// An error at the 0-based cell `at` of `sheet` (its snippet left to the
/// caller: these cells are not held).
pub fn at_cell(path: &Path, sheet: &str, at: (u32, u32), message: impl Into<String>) -> FileError {
    FileError::new(path, message).in_sheet(sheet).at(Location {
        line: u64::from(at.0) + 1,
        column: at.1 as usize + 1,
        source_line: String::new(),
        width: 0,
    })
}

/// More used cells than `--max-sheet-cells`; `at` is the 0-based cell where
/// the count passed it.
pub fn too_many_cells(path: &Path, sheet: &str, at: (u64, u64), limits: &Limits) -> FileError {
    FileError::new(
        path,
        format!(
            "the sheet holds more than {} cells (the limit was reached at {})",
            limits.max_sheet_cells,
            cell_name(at.0 + 1, at.1 as usize + 1)
        ),
    )
    .in_sheet(sheet)
    .help("split the sheet into several sheets or workbooks, or raise --max-sheet-cells")
}

/// A sheet read whole (`format`: `.ods`, `.xls`) whose grid, 0-based rows
/// `first..=last` by columns A to `last_col`, is over `--max-grid-cells`;
/// `None` when it is within it.
pub fn grid(
    path: &Path,
    sheet: &str,
    format: &str,
    (first, last, last_col): (u64, u64, u64),
    limits: &Limits,
) -> Option<FileError> {
    let cells = (last - first + 1).saturating_mul(last_col + 1);
    if cells <= limits.max_grid_cells {
        return None;
    }
    let (a, b) = (
        cell_name(first + 1, 1),
        cell_name(last + 1, last_col as usize + 1),
    );
    Some(
        FileError::new(
            path,
            format!(
                "the sheet's used cells span {a}:{b}, a grid of {cells} cells: {format} sheets are read whole, and a sheet's grid may have at most {} cells (--max-grid-cells)",
                limits.max_grid_cells
            ),
        )
        .in_sheet(sheet)
        .help(format!(
            "delete the cells far from the table (the last used cell is {b}: select the rows or columns past the table and delete them), save the workbook as .xlsx (read as a stream, a far cell costs nothing), or raise --max-grid-cells"
        )),
    )
}
