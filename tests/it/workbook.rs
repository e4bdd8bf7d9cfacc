//! Workbooks as matrix files: every cell type, the layouts spreadsheets
//! produce (directive cells, blank rows and columns, comment rows), the file
//! errors with `book.xlsx[Sheet]!A1` positions, a file saved by LibreOffice,
//! and the bundled example workbook, which must give exactly the results of
//! the CSV matrices it was generated from.
//!
//! `CASEBOOK_BLESS=1 cargo test --test it workbook::` rewrites the bundled
//! workbook (`inputs/notes_workbook.xlsx`) from its CSV sources.

use crate::common::*;
use casebook::matrix::{self, FileError, Limits, Matrix, workbook};
use casebook::solver::Value;
use rust_xlsxwriter::{DocProperties, ExcelDateTime, Formula, Workbook, Worksheet};
use std::io::{Read, Write};
use std::path::{Path, PathBuf};

/// The bundled example: these sheets, from these CSV matrices.
const BUNDLED: &str = "notes_workbook.xlsx";
const BUNDLED_SHEETS: &[(&str, &str)] = &[
    ("Fig 3", "parachute_fig3.csv"),
    ("Boom erratum", "boom_erratum.csv"),
];
const README_SHEET: &str = "Read me";

fn fixtures() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/workbooks")
}

fn parse_book(name: &str, bytes: Vec<u8>) -> Result<Vec<Matrix>, FileError> {
    workbook::parse(Path::new(name), bytes, &Limits::default())
}

fn book_bytes(build: impl FnOnce(&mut Workbook)) -> Vec<u8> {
    let mut wb = Workbook::new();
    wb.set_properties(
        &DocProperties::new().set_creation_datetime(&ExcelDateTime::from_timestamp(0).unwrap()),
    );
    build(&mut wb);
    let bytes = wb.save_to_buffer().unwrap();
    assert_cells_as_calamine(&bytes);
    bytes
}

/// The fast .xlsx reader (`workbook::xlsx_cells`) gives calamine's cells:
/// every cell's position, value and type and whether it has a formula, in
/// the same order, sheet by sheet; and it does not decline the workbook.
/// Every workbook [`book_bytes`] builds is checked.
fn assert_cells_as_calamine(bytes: &[u8]) {
    use calamine::{Reader, SheetType, Xlsx};
    let fast = workbook::xlsx_cells(bytes).unwrap_or_else(|e| panic!("{e}"));
    let mut book = Xlsx::new(std::io::Cursor::new(bytes.to_vec())).unwrap();
    let names: Vec<String> = book
        .sheets_metadata()
        .iter()
        .filter(|s| s.typ == SheetType::WorkSheet)
        .map(|s| s.name.clone())
        .collect();
    assert_eq!(
        fast.iter().map(|s| &s.0).collect::<Vec<_>>(),
        names.iter().collect::<Vec<_>>()
    );
    for (name, cells) in &fast {
        let mut reader = book.worksheet_cells_reader(name).unwrap();
        let mut want = Vec::new();
        while let Some(c) = reader.next_cell_with_formula_metadata().unwrap() {
            want.push((c.pos, calamine::Data::from(c.value), c.formula.is_some()));
        }
        assert_eq!(cells, &want, "sheet {name}");
    }
}

/// Rewrite the parts of an .xlsx for which `edit` gives new content.
fn with_parts(bytes: &[u8], edit: impl Fn(&str, &str) -> Option<String>) -> Vec<u8> {
    let mut zin = zip::ZipArchive::new(std::io::Cursor::new(bytes)).unwrap();
    let mut out = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    for i in 0..zin.len() {
        let mut f = zin.by_index(i).unwrap();
        let name = f.name().unwrap().to_string();
        let mut data = Vec::new();
        f.read_to_end(&mut data).unwrap();
        if let Some(new) = edit(&name, std::str::from_utf8(&data).unwrap_or("")) {
            data = new.into_bytes();
        }
        out.start_file(name, zip::write::SimpleFileOptions::default())
            .unwrap();
        out.write_all(&data).unwrap();
    }
    out.finish().unwrap().into_inner()
}

/// Write a CSV matrix into a worksheet as a spreadsheet user would type it:
/// `#` lines into column A, header cells as text, numbers as numbers, other
/// cells (sweeps, names) as text.
fn csv_to_sheet(ws: &mut Worksheet, text: &str) {
    let mut row = 0u32;
    let mut body = String::new();
    for line in text.lines() {
        if body.is_empty() && line.starts_with('#') {
            ws.write_string(row, 0, line).unwrap();
            row += 1;
        } else {
            body.push_str(line);
            body.push('\n');
        }
    }
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .from_reader(body.as_bytes());
    for (i, rec) in reader.records().enumerate() {
        for (c, cell) in rec.unwrap().iter().enumerate() {
            let c = c as u16;
            match casebook::format::number::parse_number(cell) {
                Some(v) if i > 0 && v.is_finite() => ws.write_number(row, c, v).unwrap(),
                _ if cell.is_empty() => ws,
                _ => ws.write_string(row, c, cell).unwrap(),
            };
        }
        row += 1;
    }
}

/// The bundled workbook's bytes, generated from the bundled CSV matrices.
fn bundled_workbook() -> Vec<u8> {
    book_bytes(|wb| {
        for (sheet, csv) in BUNDLED_SHEETS {
            let text = std::fs::read_to_string(bundled_inputs().join(csv)).unwrap();
            let ws = wb.add_worksheet().set_name(*sheet).unwrap();
            csv_to_sheet(ws, &text);
        }
        let ws = wb.add_worksheet().set_name(README_SHEET).unwrap();
        for (r, line) in [
            "Each sheet whose first row (after `#` directive cells in column A) names `case` and `solver` is one matrix.",
            "This sheet has no such row: casebook skips it and lists it on the report's index.",
            "`Fig 3` is inputs/parachute_fig3.csv and `Boom erratum` is inputs/boom_erratum.csv, cell for cell.",
        ]
        .iter()
        .enumerate()
        {
            ws.write_string(r as u32, 0, *line).unwrap();
        }
    })
}

#[test]
fn bundled_workbook_is_generated_from_the_csv_matrices() {
    let fresh = bundled_workbook();
    let path = bundled_inputs().join(BUNDLED);
    if std::env::var_os("CASEBOOK_BLESS").is_some() {
        std::fs::write(&path, &fresh).unwrap();
    }
    let committed = std::fs::read(&path).unwrap_or_default();
    assert!(
        committed == fresh,
        "{} is not what the generator writes from the CSV matrices; regenerate it with CASEBOOK_BLESS=1 cargo test --test workbook",
        path.display()
    );
}

#[test]
fn bundled_workbook_gives_exactly_the_results_of_its_csv_matrices() {
    let t = tempfile::tempdir().unwrap();
    let mut args = vec![BUNDLED.to_string()];
    std::fs::copy(bundled_inputs().join(BUNDLED), t.path().join(BUNDLED)).unwrap();
    for (_, csv) in BUNDLED_SHEETS {
        std::fs::copy(bundled_inputs().join(csv), t.path().join(csv)).unwrap();
        args.push(csv.to_string());
    }
    args.extend(["-o".into(), "out".into()]);
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let o = casebook(t.path(), &args);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let out = t.path().join("out");
    for (sheet, csv) in BUNDLED_SHEETS {
        let folder = format!("notes_workbook.{}", sheet.replace(' ', "_"));
        let stem = csv.trim_end_matches(".csv");
        let from_book = std::fs::read(out.join(&folder).join("results.csv")).unwrap();
        let from_csv = std::fs::read(out.join(stem).join("results.csv")).unwrap();
        assert!(from_book.len() > 100, "{folder}: results.csv too short");
        assert!(
            from_book == from_csv,
            "{folder}/results.csv differs from {stem}/results.csv"
        );
    }
    let index = std::fs::read_to_string(out.join("index.html")).unwrap();
    assert!(
        index.contains("notes_workbook.xlsx[Read me]"),
        "the skipped sheet is listed"
    );
    let page = std::fs::read_to_string(out.join("notes_workbook.Fig_3/index.html")).unwrap();
    assert!(page.contains("notes_workbook.xlsx[Fig 3]"), "{page}");
    let manifest: casebook::format::manifest::Manifest =
        serde_json::from_str(&std::fs::read_to_string(out.join("manifest.json")).unwrap()).unwrap();
    for (sheet, _) in BUNDLED_SHEETS {
        assert!(
            manifest
                .inputs
                .iter()
                .any(|i| i.file == "notes_workbook.xlsx" && i.sheet.as_deref() == Some(sheet)),
            "{:?}",
            manifest.inputs
        );
    }
}

/// One sheet that uses every cell type a matrix takes.
fn every_cell_type(wb: &mut Workbook) {
    let ws = wb.add_worksheet().set_name("Cells").unwrap();
    // Directive cells, a blank row, then the header; a wholly blank column C.
    ws.write_string(0, 0, "# title: every cell type").unwrap();
    ws.write_string(1, 0, "# a plain comment").unwrap();
    let header = ["case", "solver", "", "n", "tf_T [-]", "t_f [ms]"];
    for (c, h) in header.iter().enumerate() {
        if !h.is_empty() {
            ws.write_string(3, c as u16, *h).unwrap();
        }
    }
    // Row 5: numbers as numbers (n an integer-valued float, tf_T a float).
    ws.write_string(4, 0, "num").unwrap();
    ws.write_string(4, 1, "parachute.linear").unwrap();
    ws.write_number(4, 3, 2.0).unwrap();
    ws.write_number(4, 4, 0.1 + 0.2).unwrap();
    // Row 6: numbers typed as text, and a text sweep.
    ws.write_string(5, 0, "text").unwrap();
    ws.write_string(5, 1, "parachute.linear").unwrap();
    ws.write_string(5, 3, " 1 ").unwrap();
    ws.write_string(5, 4, "0.5;2").unwrap();
    // Row 7: blank (skipped); row 8: a comment row.
    ws.write_string(7, 0, "# not a case").unwrap();
    ws.write_number(7, 3, 99.0).unwrap();
    // Row 9: a numeric case id, formulas with cached values, a unit conversion.
    ws.write_number(8, 0, 7.0).unwrap();
    ws.write_string(8, 1, "parachute.linear").unwrap();
    ws.write_formula(8, 3, Formula::new("=1+1").set_result("2"))
        .unwrap();
    ws.write_formula(
        8,
        4,
        Formula::new("=E5*10").set_result("3.0000000000000004"),
    )
    .unwrap();
    // Row 10: an empty tf_T cell is a missing required value (a case error).
    ws.write_string(9, 0, "empty").unwrap();
    ws.write_string(9, 1, "parachute.linear").unwrap();
    ws.write_number(9, 3, 1.0).unwrap();
    ws.write_blank(9, 4, &rust_xlsxwriter::Format::new())
        .unwrap();
    // A boolean for a yes/no parameter, on another sheet (with the inputs
    // parachute.two_body requires, so the sheet is a whole matrix).
    let ws = wb.add_worksheet().set_name("Bool").unwrap();
    let header = [
        "case", "solver", "slack", "m1", "m2", "CdS", "t_f", "n", "rho", "q", "tf_T",
    ];
    for (c, h) in header.iter().enumerate() {
        ws.write_string(0, c as u16, *h).unwrap();
    }
    ws.write_string(1, 0, "b").unwrap();
    ws.write_string(1, 1, "parachute.two_body").unwrap();
    ws.write_boolean(1, 2, true).unwrap();
    for (c, v) in [2.0, 500.0, 1.0, 0.5, 2.0, 1.225, 2000.0, 0.5]
        .iter()
        .enumerate()
    {
        ws.write_number(1, 3 + c as u16, *v).unwrap();
    }
}

fn number(m: &Matrix, case: usize, param: &str) -> Option<f64> {
    let s = m.cases.solver(case);
    let k = m.solvers[s].params().iter().position(|p| p.name == param)?;
    match m.cases.value(case, k)? {
        Value::Number(v) => Some(v),
        Value::Integer(v) => Some(v as f64),
        _ => None,
    }
}

#[test]
fn every_cell_type_is_read_as_its_csv_equivalent() {
    let ms = parse_book("cells.xlsx", book_bytes(every_cell_type)).unwrap();
    assert_eq!(ms.len(), 2);
    let m = &ms[0];
    assert_eq!(m.name, "cells.Cells");
    assert_eq!(m.origin.sheet.as_deref(), Some("Cells"));
    assert_eq!(m.directives.title.as_deref(), Some("every cell type"));
    let ids: Vec<&str> = (0..m.cases.len()).map(|i| m.cases.id(i)).collect();
    assert_eq!(ids, ["num", "text.1", "text.2", "7", "empty"]);
    // Rows are numbered as the sheet numbers them.
    let lines: Vec<u64> = m.cases.iter().map(|c| c.line).collect();
    assert_eq!(lines, [5, 6, 6, 9, 10]);
    // A number cell's f64 goes to the value unchanged: 0.1 + 0.2, not 0.3.
    assert_eq!(number(m, 0, "tf_T"), Some(0.1 + 0.2));
    assert_eq!(number(m, 0, "n"), Some(2.0));
    assert_eq!(number(m, 1, "n"), Some(1.0));
    assert_eq!(number(m, 1, "tf_T"), Some(0.5));
    assert_eq!(number(m, 2, "tf_T"), Some(2.0));
    // Formulas give their cached values.
    assert_eq!(number(m, 3, "n"), Some(2.0));
    assert_eq!(number(m, 3, "tf_T"), Some(3.0000000000000004));
    // A blank cell takes the default (none for tf_T: the solver then reports
    // the case as failed, as for an empty CSV field).
    assert_eq!(number(m, 4, "tf_T"), None);
    assert!(m.cases.iter().all(|c| c.error.is_none()));
    let b = &ms[1];
    let k = b.solvers[0]
        .params()
        .iter()
        .position(|p| p.name == "slack")
        .unwrap();
    assert_eq!(b.cases.value(0, k), Some(Value::Bool(true)));
}

#[test]
fn units_in_headers_convert_worksheet_numbers() {
    let bytes = book_bytes(|wb| {
        let ws = wb.add_worksheet().set_name("U").unwrap();
        for (c, h) in [
            "case",
            "solver",
            "n",
            "t_f [ms]",
            "k [lbf/ft]",
            "m1 [lb]",
            "m2 [lb]",
        ]
        .iter()
        .enumerate()
        {
            ws.write_string(0, c as u16, *h).unwrap();
        }
        ws.write_string(1, 0, "a").unwrap();
        ws.write_string(1, 1, "parachute.linear").unwrap();
        for (c, v) in [2.0, 250.0, 500.0, 4.0, 1000.0].iter().enumerate() {
            ws.write_number(1, c as u16 + 2, *v).unwrap();
        }
    });
    let book = &parse_book("u.xlsx", bytes).unwrap()[0];
    let csv = matrix::parse(
        Path::new("u.csv"),
        b"case,solver,n,t_f [ms],k [lbf/ft],m1 [lb],m2 [lb]\na,parachute.linear,2,250,500,4,1000\n",
        &Limits::default(),
    )
    .unwrap();
    assert_eq!(number(book, 0, "t_f"), Some(0.25));
    assert_eq!(book.cases.get(0).values, csv.cases.get(0).values);
}

/// The error for a one-sheet workbook `S` whose row 2 holds `cell` in column C (`n`).
fn error_for(cell: impl FnOnce(&mut Worksheet)) -> FileError {
    let bytes = book_bytes(|wb| {
        let ws = wb.add_worksheet().set_name("S").unwrap();
        for (c, h) in ["case", "solver", "n", "tf_T"].iter().enumerate() {
            ws.write_string(0, c as u16, *h).unwrap();
        }
        ws.write_string(1, 0, "a").unwrap();
        ws.write_string(1, 1, "parachute.linear").unwrap();
        ws.write_number(1, 3, 1.0).unwrap();
        cell(ws);
    });
    parse_book("book.xlsx", bytes).unwrap_err()
}

#[test]
fn dates_booleans_and_formula_errors_are_file_errors_at_their_cell() {
    let date = error_for(|ws| {
        let d = ExcelDateTime::from_ymd(2024, 3, 1).unwrap();
        ws.write_datetime_with_format(
            1,
            2,
            &d,
            &rust_xlsxwriter::Format::new().set_num_format("yyyy-mm-dd"),
        )
        .unwrap();
    });
    assert_eq!(date.position(), "book.xlsx[S]!C2");
    assert!(
        date.message
            .contains("a date or time is not a valid value for `n`"),
        "{date}"
    );
    assert!(date.help.as_deref().unwrap().contains("a number"), "{date}");

    let boolean = error_for(|ws| {
        ws.write_boolean(1, 2, true).unwrap();
    });
    assert_eq!(boolean.position(), "book.xlsx[S]!C2");
    assert!(boolean.message.contains("the boolean TRUE"), "{boolean}");
    assert!(boolean.to_string().contains(" C2 | TRUE"), "{boolean}");

    let div0 = error_for(|ws| {
        ws.write_formula(1, 2, Formula::new("=1/0").set_result("#DIV/0!"))
            .unwrap();
    });
    assert_eq!(div0.position(), "book.xlsx[S]!C2");
    assert!(
        div0.message.contains("the formula error `#DIV/0!`"),
        "{div0}"
    );
    assert!(
        div0.help.as_deref().unwrap().contains("fix the formula"),
        "{div0}"
    );

    let text = error_for(|ws| {
        ws.write_string(1, 2, "two").unwrap();
    });
    assert_eq!(text.position(), "book.xlsx[S]!C2");
    assert!(
        text.to_string()
            .contains("`two` is not a valid value for `n`"),
        "{text}"
    );
    assert!(text.to_string().contains(" C2 | two\n    | ^^^"), "{text}");

    // A case error (a value that parses but is not allowed) is not a file error.
    let bytes = book_bytes(|wb| {
        let ws = wb.add_worksheet().set_name("S").unwrap();
        for (c, h) in ["case", "solver", "n", "tf_T"].iter().enumerate() {
            ws.write_string(0, c as u16, *h).unwrap();
        }
        ws.write_string(1, 0, "a").unwrap();
        ws.write_string(1, 1, "parachute.linear").unwrap();
        ws.write_number(1, 2, -1.0).unwrap();
        ws.write_number(1, 3, 1.0).unwrap();
    });
    let m = &parse_book("book.xlsx", bytes).unwrap()[0];
    let e = m.cases.error(0).unwrap();
    assert!(e.contains("cell C2 `n`: -1 is out of range"), "{e}");
}

#[test]
fn header_and_solver_errors_name_the_cell() {
    let unknown_unit = error_for(|ws| {
        ws.write_string(0, 3, "tf_T [furlong]").unwrap();
    });
    assert_eq!(unknown_unit.position(), "book.xlsx[S]!D1");
    let unknown_solver = error_for(|ws| {
        ws.write_string(1, 1, "parachute.nope").unwrap();
    });
    assert_eq!(unknown_solver.position(), "book.xlsx[S]!B2");
    assert!(
        unknown_solver
            .help
            .as_deref()
            .unwrap()
            .contains("parachute.linear")
    );
    let duplicate = error_for(|ws| {
        ws.write_string(2, 0, "a").unwrap();
        ws.write_string(2, 1, "parachute.linear").unwrap();
        ws.write_number(2, 2, 2.0).unwrap();
        ws.write_number(2, 3, 1.0).unwrap();
    });
    assert_eq!(duplicate.position(), "book.xlsx[S]!A3");
    assert!(
        duplicate.message.contains("duplicate case id `a`"),
        "{duplicate}"
    );
    // A stray cell right of the table makes a column without a name.
    let stray = error_for(|ws| {
        ws.write_number(5, 7, 1.0).unwrap();
    });
    assert_eq!(stray.position(), "book.xlsx[S]!H1");
    assert!(stray.message.contains("has no name"), "{stray}");
}

/// A table that does not start in column A: directives stay in column A,
/// a row is a comment when its first cell starts with `#`, and a cell left
/// of the table is a column without a name, as one right of it is.
#[test]
fn a_table_right_of_column_a_reads_by_its_own_columns() {
    let table = |ws: &mut Worksheet, directive: &str| {
        ws.write_string(0, 0, directive).unwrap();
        for (c, h) in ["case", "solver", "n", "tf_T"].iter().enumerate() {
            ws.write_string(2, c as u16 + 1, *h).unwrap();
        }
        for (r, id) in [(3, "a"), (5, "b")] {
            ws.write_string(r, 1, id).unwrap();
            ws.write_string(r, 2, "parachute.linear").unwrap();
            ws.write_number(r, 3, 2.0).unwrap();
            ws.write_number(r, 4, 1.0).unwrap();
        }
        // Row 5: a comment row, its first cell in the table's first column.
        ws.write_string(4, 1, "# not a case").unwrap();
        ws.write_number(4, 3, 99.0).unwrap();
    };
    let bytes = book_bytes(|wb| table(wb.add_worksheet().set_name("S").unwrap(), "# title: t"));
    let m = &parse_book("b.xlsx", bytes).unwrap()[0];
    assert_eq!(m.directives.title.as_deref(), Some("t"));
    let lines: Vec<(&str, u64)> = (0..m.cases.len())
        .map(|i| (m.cases.id(i), m.cases.line(i)))
        .collect();
    assert_eq!(lines, [("a", 4), ("b", 6)]);
    // A bad directive is an error at its column-A cell, quoted.
    let bytes = book_bytes(|wb| {
        table(
            wb.add_worksheet().set_name("S").unwrap(),
            "# sampling: sobol",
        )
    });
    let e = parse_book("b.xlsx", bytes).unwrap_err();
    assert_eq!(e.position(), "b.xlsx[S]!A1");
    assert!(e.message.contains("bad directive"), "{e}");
    assert!(e.to_string().contains(" A1 | # sampling: sobol"), "{e}");
    // A note left of the table makes a column without a name, at its header cell.
    let bytes = book_bytes(|wb| {
        let ws = wb.add_worksheet().set_name("S").unwrap();
        table(ws, "# title: t");
        ws.write_string(5, 0, "see below").unwrap();
    });
    let e = parse_book("b.xlsx", bytes).unwrap_err();
    assert_eq!(e.position(), "b.xlsx[S]!A3");
    assert!(e.message.contains("column 1 has no name"), "{e}");
}

/// Sheets are read faster when the workbook has no formulas at all: both
/// ways of reading give the same matrix.
#[test]
fn a_formula_anywhere_in_the_workbook_reads_the_same_matrix() {
    let sheet = |wb: &mut Workbook| {
        let ws = wb.add_worksheet().set_name("M").unwrap();
        let text = std::fs::read_to_string(bundled_inputs().join("parachute_fig3.csv")).unwrap();
        csv_to_sheet(ws, &text);
    };
    let plain = parse_book("f.xlsx", book_bytes(sheet)).unwrap();
    let with_formula = parse_book(
        "f.xlsx",
        book_bytes(|wb| {
            sheet(wb);
            let ws = wb.add_worksheet().set_name("Notes").unwrap();
            ws.write_formula(0, 0, Formula::new("=1+1").set_result("2"))
                .unwrap();
        }),
    )
    .unwrap();
    let cases = |m: &Matrix| {
        m.cases
            .iter()
            .map(|c| (c.id.clone(), c.line, c.values.clone(), c.error.clone()))
            .collect::<Vec<_>>()
    };
    assert_eq!(cases(&plain[0]), cases(&with_formula[0]));
    assert!(!plain[0].cases.is_empty());
    assert_eq!(plain[0].directives, with_formula[0].directives);
}

/// A percentage cell holds its fraction (25 % is 0.25): read as it is in a
/// column without a unit, refused in a `[%]` column, which would divide it
/// by 100 again.
#[test]
fn percentage_cells_are_fractions_and_refused_under_a_percent_unit() {
    let book = |header: &str, percent: bool| {
        book_bytes(|wb| {
            let ws = wb.add_worksheet().set_name("S").unwrap();
            for (c, h) in ["case", "solver", "n", header].iter().enumerate() {
                ws.write_string(0, c as u16, *h).unwrap();
            }
            ws.write_string(1, 0, "a").unwrap();
            ws.write_string(1, 1, "parachute.linear").unwrap();
            ws.write_number(1, 2, 2.0).unwrap();
            let value = if percent { 0.5 } else { 50.0 };
            let format =
                rust_xlsxwriter::Format::new().set_num_format(if percent { "0%" } else { "0" });
            ws.write_number_with_format(1, 3, value, &format).unwrap();
        })
    };
    let e = parse_book("p.xlsx", book("tf_T [%]", true)).unwrap_err();
    assert_eq!(e.position(), "p.xlsx[S]!D2");
    assert!(e.message.contains("formatted as a percentage"), "{e}");
    assert!(e.to_string().contains(" D2 | 0.5"), "{e}");
    assert!(
        e.help.as_deref().unwrap().contains("remove the unit"),
        "{e}"
    );
    // 50 in a Number cell under `[%]` is 50 %; a 50 % cell without a unit is 0.5.
    let typed = &parse_book("p.xlsx", book("tf_T [%]", false)).unwrap()[0];
    assert_eq!(number(typed, 0, "tf_T"), Some(0.5));
    let fraction = &parse_book("p.xlsx", book("tf_T", true)).unwrap()[0];
    assert_eq!(number(fraction, 0, "tf_T"), Some(0.5));
}

#[test]
fn merged_cells_are_an_error() {
    let e = error_for(|ws| {
        ws.merge_range(1, 2, 2, 2, "2", &rust_xlsxwriter::Format::new())
            .unwrap();
    });
    assert_eq!(e.position(), "book.xlsx[S]!C2");
    assert!(e.message.contains("cells C2:C3 are merged"), "{e}");
    assert!(e.help.as_deref().unwrap().contains("unmerge"), "{e}");
}

/// Rewrite an xlsx so its formulas have no cached value (`<v>…</v>` removed),
/// as a workbook written by a program that does not compute formulas.
fn without_cached_values(bytes: &[u8]) -> Vec<u8> {
    let mut zin = zip::ZipArchive::new(std::io::Cursor::new(bytes)).unwrap();
    let mut out = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    for i in 0..zin.len() {
        let mut f = zin.by_index(i).unwrap();
        let name = f.name().unwrap().to_string();
        let mut data = Vec::new();
        f.read_to_end(&mut data).unwrap();
        if name.starts_with("xl/worksheets/") {
            let text = String::from_utf8(data).unwrap();
            let mut s = String::new();
            let mut rest = text.as_str();
            while let Some(i) = rest.find("</f><v>") {
                s.push_str(&rest[..i + 4]);
                rest = &rest[i + 4..];
                let end = rest.find("</v>").unwrap() + 4;
                rest = &rest[end..];
            }
            s.push_str(rest);
            data = s.into_bytes();
        }
        out.start_file(name, zip::write::SimpleFileOptions::default())
            .unwrap();
        out.write_all(&data).unwrap();
    }
    out.finish().unwrap().into_inner()
}

#[test]
fn formulas_without_cached_values_are_an_error_that_says_so() {
    let bytes = book_bytes(|wb| {
        let ws = wb.add_worksheet().set_name("S").unwrap();
        for (c, h) in ["case", "solver", "n", "tf_T"].iter().enumerate() {
            ws.write_string(0, c as u16, *h).unwrap();
        }
        ws.write_string(1, 0, "a").unwrap();
        ws.write_string(1, 1, "parachute.linear").unwrap();
        ws.write_number(1, 2, 2.0).unwrap();
        ws.write_formula(1, 3, Formula::new("=C2/2").set_result("1"))
            .unwrap();
    });
    // With its cached value the formula is read.
    let m = &parse_book("f.xlsx", bytes.clone()).unwrap()[0];
    assert_eq!(number(m, 0, "tf_T"), Some(1.0));
    assert_cells_as_calamine(&without_cached_values(&bytes));
    let e = parse_book("f.xlsx", without_cached_values(&bytes)).unwrap_err();
    assert_eq!(e.position(), "f.xlsx[S]!D2");
    assert!(e.message.contains("saved without calculated values"), "{e}");
    assert!(e.to_string().contains("=C2/2"), "{e}");
}

#[test]
fn sheets_without_a_matrix_are_skipped_and_hostile_names_stay_inside_the_report() {
    let hostile = "<b>..CON 'x' ∆";
    let bytes = book_bytes(|wb| {
        let ws = wb.add_worksheet().set_name("Notes").unwrap();
        ws.write_string(0, 0, "no matrix here").unwrap();
        ws.write_string(1, 1, "id").unwrap();
        wb.add_worksheet().set_name("Empty").unwrap();
        let ws = wb.add_worksheet().set_name(hostile).unwrap();
        csv_to_sheet(ws, "case,solver,n,tf_T\na,parachute.linear,2,1\n");
    });
    let t = tempfile::tempdir().unwrap();
    std::fs::write(t.path().join("b.xlsx"), &bytes).unwrap();
    let o = casebook(t.path(), &["b.xlsx", "-o", "out"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let out = t.path().join("out");
    let folders: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with("b."))
        .collect();
    assert_eq!(folders, ["b._b_..CON__x___"]);
    let index = std::fs::read_to_string(out.join("index.html")).unwrap();
    assert!(index.contains("b.xlsx[Notes]") && index.contains("b.xlsx[Empty]"));
    assert!(
        index.contains("&lt;b&gt;..CON"),
        "the sheet name is escaped"
    );
    assert!(!index.contains("<b>..CON"));
}

/// A workbook with a hidden matrix sheet `Old` and a visible one `Now`.
fn hidden_sheet_book() -> Vec<u8> {
    let matrix = "case,solver,n,tf_T\na,parachute.linear,2,1\n";
    book_bytes(|wb| {
        let ws = wb.add_worksheet().set_name("Old").unwrap();
        csv_to_sheet(ws, matrix);
        ws.set_hidden(true);
        let ws = wb.add_worksheet().set_name("Now").unwrap();
        csv_to_sheet(ws, matrix);
        ws.set_active(true);
    })
}

/// A hidden sheet is not part of the workbook its user sees (old versions,
/// scratch tables): it is skipped and listed, never run.
#[test]
fn hidden_sheets_are_skipped_listed_and_warned_about() {
    let matrix = "case,solver,n,tf_T\na,parachute.linear,2,1\n";
    let bytes = hidden_sheet_book();
    let ms = parse_book("h.xlsx", bytes.clone()).unwrap();
    let names: Vec<&str> = ms.iter().map(|m| m.name.as_str()).collect();
    assert_eq!(names, ["h.Now"]);
    assert_eq!(ms[0].origin.hidden_sheets, ["Old"]);
    assert!(ms[0].origin.skipped_sheets.is_empty());
    assert!(
        ms[0]
            .warnings
            .iter()
            .any(|w| w.contains("`Old`") && w.contains("hidden")),
        "{:?}",
        ms[0].warnings
    );
    let t = tempfile::tempdir().unwrap();
    std::fs::write(t.path().join("h.xlsx"), &bytes).unwrap();
    let o = casebook(t.path(), &["h.xlsx", "-o", "out"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert!(
        stderr(&o).contains("is hidden and was not read"),
        "{}",
        stderr(&o)
    );
    let index = std::fs::read_to_string(t.path().join("out/index.html")).unwrap();
    assert!(
        index.contains("Hidden sheets, skipped") && index.contains("h.xlsx[Old]"),
        "the index lists the hidden sheet"
    );
    assert!(!t.path().join("out/h.Old").exists());
    // The same sheet visible is read: the test's workbook is not broken.
    let visible = book_bytes(|wb| {
        csv_to_sheet(wb.add_worksheet().set_name("Old").unwrap(), matrix);
    });
    assert_eq!(parse_book("h.xlsx", visible).unwrap()[0].name, "h.Old");
    // A workbook whose only matrix is hidden has none to run.
    let only_hidden = book_bytes(|wb| {
        let ws = wb.add_worksheet().set_name("Old").unwrap();
        csv_to_sheet(ws, matrix);
        ws.set_hidden(true);
        wb.add_worksheet()
            .set_name("Notes")
            .unwrap()
            .set_active(true);
    });
    let e = parse_book("h.xlsx", only_hidden).unwrap_err();
    assert!(
        e.message
            .contains("no sheet holds a matrix (sheets: `Notes`, `Old` (hidden))"),
        "{e}"
    );
    assert!(e.help.as_deref().unwrap().contains("unhide"), "{e}");
}

#[test]
fn sheet_names_that_collide_and_books_without_matrices_are_file_errors() {
    let bytes = book_bytes(|wb| {
        for name in ["Fig 3", "fig_3"] {
            let ws = wb.add_worksheet().set_name(name).unwrap();
            csv_to_sheet(ws, "case,solver,n,tf_T\na,parachute.linear,2,1\n");
        }
    });
    let e = parse_book("c.xlsx", bytes).unwrap_err();
    assert!(
        e.message
            .contains("sheets `Fig 3` and `fig_3` would write the same report folder"),
        "{e}"
    );
    assert_eq!(e.position(), "c.xlsx[fig_3]");
    let bytes = book_bytes(|wb| {
        wb.add_worksheet().set_name("Notes").unwrap();
    });
    let e = parse_book("n.xlsx", bytes).unwrap_err();
    assert!(e.message.contains("no sheet holds a matrix"), "{e}");
}

/// The committed LibreOffice fixture (`tests/workbooks/libreoffice.ods`, and
/// the `.xlsx` LibreOffice saved from it) was made from [`every_cell_type`]
/// with `soffice --headless --convert-to ods` and back; `libreoffice.xls`
/// with `--convert-to xls` (Excel 97) from the same source: LibreOffice
/// computed and stored every formula's value.
#[test]
fn workbooks_saved_by_libreoffice_read_like_the_original() {
    let original = parse_book("cells.xlsx", book_bytes(every_cell_type)).unwrap();
    for name in ["libreoffice.ods", "libreoffice.xlsx", "libreoffice.xls"] {
        let bytes = std::fs::read(fixtures().join(name)).unwrap();
        let ms = parse_book(name, bytes).unwrap();
        assert_eq!(ms.len(), original.len(), "{name}");
        for (a, b) in ms.iter().zip(&original) {
            assert_eq!(a.origin.sheet, b.origin.sheet, "{name}");
            assert_eq!(a.directives, b.directives, "{name}");
            let ids = |m: &Matrix| m.cases.iter().map(|c| c.id.clone()).collect::<Vec<_>>();
            assert_eq!(ids(a), ids(b), "{name}");
            for (x, y) in a.cases.iter().zip(b.cases.iter()) {
                assert_eq!(x.line, y.line, "{name}: {}", x.id);
                assert_eq!(x.values.len(), y.values.len());
                for (u, v) in x.values.iter().zip(&y.values) {
                    match (u, v) {
                        // LibreOffice stores numbers to 15 significant
                        // digits (0.1 + 0.2 is saved as 0.3): equal to
                        // 1e-15 relative, not bit for bit.
                        (Some(Value::Number(u)), Some(Value::Number(v))) => assert!(
                            (u - v).abs() <= 1e-15 * v.abs(),
                            "{name}: {}: {u} vs {v}",
                            x.id
                        ),
                        _ => assert_eq!(u, v, "{name}: {}", x.id),
                    }
                }
            }
        }
    }
}

#[test]
fn merged_cells_in_an_ods_file_are_an_error() {
    let bytes = std::fs::read(fixtures().join("merged.ods")).unwrap();
    let e = parse_book("merged.ods", bytes).unwrap_err();
    assert_eq!(e.position(), "merged.ods[S]");
    assert!(e.message.contains("merged cells"), "{e}");
}

/// Excel 97 workbooks (`.xls`, saved by LibreOffice from the sources
/// [`fixture_sources`] writes) give the errors, positions and sheets the
/// .xlsx versions give.
#[test]
fn xls_workbooks_give_the_errors_and_positions_of_xlsx() {
    let read = |name: &str| parse_book(name, std::fs::read(fixtures().join(name)).unwrap());
    let e = read("merged.xls").unwrap_err();
    assert_eq!(e.position(), "merged.xls[S]!C2");
    assert!(e.message.contains("cells C2:C3 are merged"), "{e}");
    let e = read("div0.xls").unwrap_err();
    assert_eq!(e.position(), "div0.xls[S]!C2");
    assert!(e.message.contains("the formula error `#DIV/0!`"), "{e}");
    let e = read("date.xls").unwrap_err();
    assert_eq!(e.position(), "date.xls[S]!C2");
    assert!(
        e.message
            .contains("a date or time is not a valid value for `n`"),
        "{e}"
    );
    for name in ["hidden.xls", "hidden.ods"] {
        let ms = read(name).unwrap();
        assert_eq!(ms.len(), 1, "{name}");
        assert_eq!(ms[0].origin.sheet.as_deref(), Some("Now"), "{name}");
        assert_eq!(ms[0].origin.hidden_sheets, ["Old"], "{name}");
    }
}

/// Formats calamine could read but nothing here can write a test file of
/// are refused by name, not read as CSV text.
#[test]
fn unread_workbook_formats_are_a_clear_error() {
    let t = tempfile::tempdir().unwrap();
    std::fs::write(t.path().join("m.xlsb"), b"PK\x03\x04 binary").unwrap();
    let o = casebook(t.path(), &["check", "m.xlsb"]);
    assert_eq!(code(&o), 2);
    let err = stderr(&o);
    assert!(err.contains("`.xlsb` workbooks are not read"), "{err}");
    assert!(err.contains(".csv, .xlsx, .xlsm, .xls and .ods"), "{err}");
    assert!(!err.contains("UTF-8 (byte"), "{err}");
}

#[test]
fn check_and_run_report_workbook_errors_with_sheet_and_cell() {
    let t = tempfile::tempdir().unwrap();
    let bytes = book_bytes(|wb| {
        let ws = wb.add_worksheet().set_name("Fig 3").unwrap();
        csv_to_sheet(
            ws,
            "case,solver,n,tf_T\na,parachute.linear,2,1\nb,parachute.linear,x,1\n",
        );
    });
    std::fs::write(t.path().join("matrices.xlsx"), bytes).unwrap();
    for cmd in ["check", "run"] {
        let o = casebook(t.path(), &[cmd, "matrices.xlsx"]);
        assert_eq!(code(&o), 2, "{cmd}");
        let err = stderr(&o);
        assert!(err.contains("--> matrices.xlsx[Fig 3]!C3"), "{err}");
        assert!(err.contains("`x` is not a valid value for `n`"), "{err}");
    }
    assert!(!t.path().join("reports").exists());
}

/// `CASEBOOK_FIXTURE_SOURCES=DIR cargo test --test it workbook::fixture_sources`
/// writes the workbooks the LibreOffice fixtures are converted from.
#[test]
fn fixture_sources() {
    let Some(dir) = std::env::var_os("CASEBOOK_FIXTURE_SOURCES") else {
        return;
    };
    let dir = PathBuf::from(dir);
    std::fs::write(dir.join("libreoffice.xlsx"), book_bytes(every_cell_type)).unwrap();
    let merged = book_bytes(|wb| {
        let ws = wb.add_worksheet().set_name("S").unwrap();
        csv_to_sheet(
            ws,
            "case,solver,n,tf_T\na,parachute.linear,2,1\nb,parachute.linear,2,1\n",
        );
        ws.merge_range(1, 2, 2, 2, "", &rust_xlsxwriter::Format::new())
            .unwrap();
        ws.write_number(1, 2, 2.0).unwrap();
    });
    std::fs::write(dir.join("merged.xlsx"), merged).unwrap();
    // Sources of the .xls (and hidden-sheet .ods) fixtures.
    let sheet_s = |cell: fn(&mut Worksheet)| {
        book_bytes(|wb| {
            let ws = wb.add_worksheet().set_name("S").unwrap();
            csv_to_sheet(ws, "case,solver,n,tf_T\na,parachute.linear,2,1\n");
            cell(ws);
        })
    };
    let div0 = sheet_s(|ws| {
        ws.write_formula(1, 2, Formula::new("=1/0").set_result("#DIV/0!"))
            .unwrap();
    });
    std::fs::write(dir.join("div0.xlsx"), div0).unwrap();
    let date = sheet_s(|ws| {
        let d = ExcelDateTime::from_ymd(2024, 3, 1).unwrap();
        let f = rust_xlsxwriter::Format::new().set_num_format("yyyy-mm-dd");
        ws.write_datetime_with_format(1, 2, &d, &f).unwrap();
    });
    std::fs::write(dir.join("date.xlsx"), date).unwrap();
    std::fs::write(dir.join("hidden.xlsx"), hidden_sheet_book()).unwrap();
    // A 100,000-row matrix as CSV and as a workbook, for timing the readers.
    let rows = 100_000u32;
    let mut csv = String::from("case,solver,n,tf_T\n");
    let big = book_bytes(|wb| {
        let ws = wb.add_worksheet().set_name("Big").unwrap();
        for (c, h) in ["case", "solver", "n", "tf_T"].iter().enumerate() {
            ws.write_string(0, c as u16, *h).unwrap();
        }
        for r in 1..=rows {
            let (n, tf) = (1.0 + f64::from(r % 4), 0.05 + f64::from(r) * 1e-4);
            csv.push_str(&format!("c{r},parachute.linear,{n},{tf}\n"));
            ws.write_string(r, 0, format!("c{r}")).unwrap();
            ws.write_string(r, 1, "parachute.linear").unwrap();
            ws.write_number(r, 2, n).unwrap();
            ws.write_number(r, 3, tf).unwrap();
        }
    });
    std::fs::write(dir.join("big.xlsx"), big).unwrap();
    std::fs::write(dir.join("big.csv"), csv).unwrap();
}

#[test]
fn shards_of_a_workbook_merge_into_the_report_one_run_makes() {
    let t = tempfile::tempdir().unwrap();
    std::fs::copy(bundled_inputs().join(BUNDLED), t.path().join(BUNDLED)).unwrap();
    std::fs::copy(
        bundled_inputs().join("parachute_table1.csv"),
        t.path().join("parachute_table1.csv"),
    )
    .unwrap();
    let inputs = [BUNDLED, "parachute_table1.csv"];
    let run = |extra: &[&str]| {
        let mut args: Vec<&str> = inputs.to_vec();
        args.extend_from_slice(extra);
        let o = casebook(t.path(), &args);
        assert_eq!(code(&o), 0, "{}", stderr(&o));
    };
    run(&["-o", "one"]);
    run(&["--shard", "1/2", "-o", "s1"]);
    run(&["--shard", "2/2", "-o", "s2"]);
    let o = casebook(t.path(), &["merge", "s1", "s2", "-o", "merged"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert_eq!(
        snapshot(&t.path().join("one")),
        snapshot(&t.path().join("merged"))
    );
    // A workbook changed after the shards ran is refused.
    let mut bytes = std::fs::read(t.path().join(BUNDLED)).unwrap();
    bytes.push(0);
    std::fs::write(t.path().join(BUNDLED), bytes).unwrap();
    let o = casebook(t.path(), &["merge", "s1", "s2", "-o", "again"]);
    assert_ne!(code(&o), 0);
}

/// The committed workbooks (the bundled example, the one LibreOffice saved)
/// read through the fast reader as calamine reads them.
#[test]
fn the_fast_xlsx_reader_reads_committed_workbooks_as_calamine() {
    for path in [
        bundled_inputs().join(BUNDLED),
        fixtures().join("libreoffice.xlsx"),
    ] {
        assert_cells_as_calamine(&std::fs::read(path).unwrap());
    }
}

/// A sheet with what rust_xlsxwriter does not write: inline strings, `str`,
/// `e`, `d` and `b` cells, cells and rows without `r`, padded values,
/// entities and `_xHHHH_` escapes, rich and phonetic shared strings, custom
/// date, duration and number formats, the 1904 date system.
fn handwritten_book() -> Vec<u8> {
    let base = book_bytes(|wb| {
        let ws = wb.add_worksheet().set_name("S").unwrap();
        ws.write_string(0, 0, "x").unwrap();
    });
    let sheet = r#"<?xml version="1.0" encoding="UTF-8" standalone="yes"?>
<worksheet xmlns="http://schemas.openxmlformats.org/spreadsheetml/2006/main"><dimension ref="A1:F6"/><sheetData>
<row r="1"><c r="A1" t="s"><v>0</v></c><c r="B1" t="s"><v>1</v></c><c r="C1" t="s"><v> 2 </v></c><c t="s"><v>3</v></c></row>
<row r="2"><c r="A2" t="inlineStr"><is><t xml:space="preserve"> a&amp;b </t></is></c><c r="B2" t="str"><f>"x"</f><v>line_x000D_two &lt;3</v></c><c r="C2" t="e"><v>#N/A</v></c><c r="D2" t="e"><v>#WHAT?</v></c><c r="E2" t="b"><v>true</v></c><c r="F2" t="d"><v>2024-03-01T00:00:00</v></c></row>
<row><c><v>1E-3</v></c><c s="1"><v>45000</v></c><c s="2"><v>1.5</v></c><c s="3"><v>0.25</v></c><c s="4"><v>7</v></c><c r="G3" s="1"/></row>
<row r="5"><c r="A5"><v> -2.5 </v></c><c r="B5" t="n"><v/></c><c r="C5" t="inlineStr"><v>ignored</v><is><r><t>ri</t></r><r><rPr><b/></rPr><t>ch</t></r></is></c><c r="D5"><f>1+1</f><v>2</v></c><c r="E5"><f t="shared" ref="E5:E6" si="0">D5</f><v>2</v></c></row>
<row r="6"><c r="E6"><f t="shared" si="0"/><v>2</v></c><c r="F6"><f>NOW()</f></c></row>
</sheetData><pageMargins left="0.7" right="0.7" top="0.75" bottom="0.75" header="0.3" footer="0.3"/></worksheet>"#;
    let strings = r#"<?xml version="1.0" encoding="UTF-8" standalone="yes"?>
<sst xmlns="http://schemas.openxmlformats.org/spreadsheetml/2006/main" count="4" uniqueCount="4"><si><t>case</t></si><si><r><t xml:space="preserve">sol</t></r><r><rPr><i/></rPr><t>ver</t></r></si><si><t>  n&#10; </t><rPh sb="0" eb="1"><t>エヌ</t></rPh><phoneticPr fontId="1"/></si><si><t>_x005F_x000D_ &quot;q&quot; _xD83D__xDCF7_</t></si></sst>"#;
    let styles = r#"<?xml version="1.0" encoding="UTF-8" standalone="yes"?>
<styleSheet xmlns="http://schemas.openxmlformats.org/spreadsheetml/2006/main"><numFmts count="2"><numFmt numFmtId="164" formatCode="[h]:mm"/><numFmt numFmtId="165" formatCode="0.0&quot;d&quot;"/></numFmts><cellXfs count="5"><xf numFmtId="0"/><xf numFmtId="14"/><xf numFmtId="164"/><xf numFmtId="10"/><xf numFmtId="165"/></cellXfs></styleSheet>"#;
    with_parts(&base, |name, text| match name {
        "xl/worksheets/sheet1.xml" => Some(sheet.to_string()),
        "xl/sharedStrings.xml" => Some(strings.to_string()),
        "xl/styles.xml" => Some(styles.to_string()),
        "xl/workbook.xml" => Some(text.replace("<workbookPr", "<workbookPr date1904=\"1\"")),
        _ => None,
    })
}

#[test]
fn the_fast_xlsx_reader_reads_every_cell_type_as_calamine() {
    let bytes = handwritten_book();
    assert!(
        std::str::from_utf8(&bytes).is_err(),
        "the parts are compressed"
    );
    assert_cells_as_calamine(&bytes);
    let cells = &workbook::xlsx_cells(&bytes).unwrap()[0].1;
    // The cells themselves, not only agreement with calamine.
    use calamine::Data;
    let at = |r, c| &cells.iter().find(|x| x.0 == (r, c)).unwrap().1;
    assert_eq!(at(0, 1), &Data::String("solver".into()));
    assert_eq!(at(0, 2), &Data::String("n".into()));
    assert_eq!(at(0, 3), &Data::String("_x000D_ \"q\" \u{1f4f7}".into()));
    assert_eq!(at(1, 0), &Data::String(" a&b ".into()));
    assert_eq!(at(1, 1), &Data::String("line\rtwo <3".into()));
    assert_eq!(at(2, 0), &Data::Float(1e-3));
    assert!(matches!(at(2, 1), Data::DateTime(d) if d.as_f64() == 45000.0));
    assert!(matches!(at(2, 2), Data::DateTime(d) if d.is_duration()));
    assert_eq!(at(2, 3), &Data::Float(0.25));
    assert_eq!(at(2, 4), &Data::Float(7.0));
    assert_eq!(at(4, 2), &Data::String("rich".into()));
}

#[test]
fn what_the_fast_xlsx_reader_declines_calamine_still_reads() {
    let base = handwritten_book();
    let cdata = with_parts(&base, |name, text| {
        (name == "xl/sharedStrings.xml")
            .then(|| text.replace("<t>case</t>", "<t><![CDATA[case]]></t>"))
    });
    assert!(workbook::xlsx_cells(&cdata).is_err());
    let m = &parse_book("c.xlsx", book_bytes(every_cell_type)).unwrap()[0];
    let cdata_book = with_parts(&book_bytes(every_cell_type), |name, text| {
        (name == "xl/sharedStrings.xml")
            .then(|| text.replace("<t>num</t>", "<t><![CDATA[num]]></t>"))
    });
    assert!(workbook::xlsx_cells(&cdata_book).is_err());
    let declined = &parse_book("c.xlsx", cdata_book).unwrap()[0];
    assert_eq!(format!("{:?}", declined.cases), format!("{:?}", m.cases));
}

/// A sheet part cut short, or whose bytes do not match its checksum, is a
/// file error (calamine's message), not a panic; a cell of an unknown type
/// is an error naming the cell.
#[test]
fn corrupt_sheet_parts_and_unknown_cell_types_are_file_errors() {
    let bytes = book_bytes(|wb| {
        let ws = wb.add_worksheet().set_name("S").unwrap();
        csv_to_sheet(
            ws,
            "case,solver,n,tf_T\na,parachute.linear,2,1\nb,parachute.linear,3,1\n",
        );
    });
    let sheet = "xl/worksheets/sheet1.xml";
    let cut = with_parts(&bytes, |name, text| {
        (name == sheet).then(|| text[..text.find("<row r=\"3\"").unwrap() + 20].to_string())
    });
    assert!(workbook::xlsx_cells(&cut).is_err());
    let e = parse_book("t.xlsx", cut).unwrap_err();
    assert!(e.message.starts_with("cannot read the workbook"), "{e}");
    assert_eq!(e.sheet.as_deref().map(String::as_str), Some("S"), "{e}");

    // A stored (uncompressed) part with one byte changed: its CRC-32 fails.
    let stored = {
        let mut zin = zip::ZipArchive::new(std::io::Cursor::new(&bytes[..])).unwrap();
        let mut out = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
        for i in 0..zin.len() {
            let mut f = zin.by_index(i).unwrap();
            let name = f.name().unwrap().to_string();
            let mut data = Vec::new();
            f.read_to_end(&mut data).unwrap();
            let o = zip::write::SimpleFileOptions::default()
                .compression_method(zip::CompressionMethod::Stored);
            out.start_file(name, o).unwrap();
            out.write_all(&data).unwrap();
        }
        out.finish().unwrap().into_inner()
    };
    let at = memchr::memmem::find(&stored, b"<v>3</v>").unwrap() + 4;
    let mut corrupt = stored.clone();
    corrupt[at] = b'4';
    assert!(parse_book("t.xlsx", stored).is_ok());
    assert!(workbook::xlsx_cells(&corrupt).is_err());
    let e = parse_book("t.xlsx", corrupt).unwrap_err();
    assert!(e.message.starts_with("cannot read the workbook"), "{e}");

    let odd = with_parts(&bytes, |name, text| {
        (name == sheet).then(|| text.replace("<c r=\"C3\">", "<c r=\"C3\" t=\"x\">"))
    });
    assert!(odd != bytes);
    let e = parse_book("t.xlsx", odd).unwrap_err();
    assert_eq!(e.position(), "t.xlsx[S]!C3");
    assert!(e.message.contains("the unknown type `t=\"x\"`"), "{e}");
    assert!(e.to_string().contains('3'), "{e}");
}

/// The .xls and .ods readers give calamine's values: every used cell of
/// every committed fixture (LibreOffice-saved: every cell type, dates,
/// errors, merged and hidden sheets), position, value and formula flag,
/// against calamine's grid (its empty cells aside). calamine builds the
/// grid these readers avoid; on these small files it is the reference.
#[test]
fn xls_and_ods_readers_give_calamines_cells() {
    use calamine::{Data, Reader, SheetType};
    let mut compared = 0;
    for entry in std::fs::read_dir(fixtures()).unwrap() {
        let path = entry.unwrap().path();
        let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("");
        let bytes = std::fs::read(&path).unwrap();
        let (ours, mut book): (_, calamine::Sheets<_>) = match ext {
            "xls" if !path.to_string_lossy().contains("fuzz-") => (
                workbook::xls_cells(&bytes),
                calamine::Sheets::Xls(
                    calamine::Xls::new(std::io::Cursor::new(bytes.clone())).unwrap(),
                ),
            ),
            "ods" => (
                workbook::ods_cells(&bytes),
                calamine::Sheets::Ods(
                    calamine::Ods::new(std::io::Cursor::new(bytes.clone())).unwrap(),
                ),
            ),
            _ => continue,
        };
        let ours = ours.unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let names: Vec<String> = book
            .sheets_metadata()
            .iter()
            .filter(|s| s.typ == SheetType::WorkSheet)
            .map(|s| s.name.clone())
            .collect();
        assert_eq!(
            ours.iter().map(|s| &s.0).collect::<Vec<_>>(),
            names.iter().collect::<Vec<_>>()
        );
        for (name, cells) in &ours {
            let range = book.worksheet_range(name).unwrap();
            let formulas = book.worksheet_formula(name).unwrap();
            let mut want = Vec::new();
            for (r, c, v) in range.used_cells() {
                let at = (
                    range.start().unwrap().0 + r as u32,
                    range.start().unwrap().1 + c as u32,
                );
                let f = formulas.get_value(at).is_some_and(|f| !f.is_empty());
                want.push((at, v.clone(), f));
            }
            // Formula cells whose value is empty: calamine's grid has no
            // used cell there, ours keeps the formula.
            let ours: Vec<_> = cells
                .iter()
                .filter(|c| c.1 != Data::Empty)
                .cloned()
                .collect();
            let want: Vec<_> = want
                .into_iter()
                .map(|(at, v, f): ((u32, u32), Data, bool)| {
                    // calamine reads a whole-number RK as an integer.
                    let v = match v {
                        Data::Int(i) => Data::Float(i as f64),
                        v => v,
                    };
                    (at, v, f)
                })
                .collect();
            assert_eq!(ours, want, "{}[{name}]", path.display());
            compared += ours.len();
        }
    }
    assert!(compared > 50, "{compared} cells compared");
}
