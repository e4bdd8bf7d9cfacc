//! Path safety, input limits and hostile strings in every output sink.

use crate::common::*;
use std::time::Instant;

#[test]
fn matrix_names_cannot_escape_or_clobber() {
    let t = tempfile::tempdir().unwrap();
    let inputs = t.path().join("in");
    std::fs::create_dir(&inputs).unwrap();
    let body = "case,solver,n,tf_T\na,parachute.linear,2,1\n";
    for name in [
        "index.html.csv",
        ".hidden.csv",
        "CON.csv",
        "ok.csv",
        "ünïcode.csv",
    ] {
        write(&inputs, name, body);
    }
    let o = casebook(t.path(), &["in", "-o", "out"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let out = t.path().join("out");
    for folder in ["_index.html", "_.hidden", "_CON", "ok", "_n_code"] {
        assert!(
            out.join(folder).join("results.csv").is_file(),
            "{folder} missing"
        );
    }
    // The report's own index.html is still the index.
    assert!(
        std::fs::read_to_string(out.join("index.html"))
            .unwrap()
            .contains("<h1>casebook report</h1>")
    );
    // Nothing was written beside the output folder.
    let mut top: Vec<String> = std::fs::read_dir(t.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    top.sort();
    assert_eq!(top, vec!["in", "out"]);
}

#[test]
fn colliding_names_are_file_errors() {
    for pair in [["a b.csv", "a_b.csv"], ["Fig.csv", "fig.csv"]] {
        let t = tempfile::tempdir().unwrap();
        for f in pair {
            write(t.path(), f, "case,solver,n,tf_T\na,parachute.linear,2,1\n");
        }
        let o = casebook(t.path(), &[".", "-o", "out"]);
        assert_eq!(code(&o), 2, "{pair:?}");
        assert!(
            stderr(&o).contains("would write the same report folder"),
            "{}",
            stderr(&o)
        );
        assert!(!t.path().join("out").exists());
    }
}

#[test]
fn over_limit_inputs_are_refused_early() {
    let t = tempfile::tempdir().unwrap();
    // 10^8 cases from one row.
    write(
        t.path(),
        "sweep.csv",
        "case,solver,n,tf_T\ns,parachute.linear,lin:1:4:10000,lin:0.1:5:10000\n",
    );
    let t0 = Instant::now();
    let o = casebook(t.path(), &["sweep.csv", "-o", "out"]);
    let refused_in = t0.elapsed();
    assert_eq!(code(&o), 2);
    assert!(
        stderr(&o).contains("expand to more than 20000000 cases"),
        "{}",
        stderr(&o)
    );
    assert!(refused_in.as_secs_f64() < 5.0, "took {refused_in:?}");
    let o = casebook(t.path(), &["sweep.csv", "-o", "out", "--max-cases", "1000"]);
    assert_eq!(code(&o), 2);
    assert!(
        stderr(&o).contains("more than 1000 values"),
        "{}",
        stderr(&o)
    );
    // A big cell and a big file, with the limits lowered.
    write(
        t.path(),
        "cell.csv",
        &format!(
            "case,solver,n,tf_T\n{},parachute.linear,2,1\n",
            "x".repeat(500)
        ),
    );
    let o = casebook(
        t.path(),
        &["cell.csv", "-o", "out", "--max-cell-bytes", "100"],
    );
    assert_eq!(code(&o), 2);
    assert!(
        stderr(&o).contains("over the limit of 100 bytes"),
        "{}",
        stderr(&o)
    );
    let o = casebook(
        t.path(),
        &["cell.csv", "-o", "out", "--max-file-bytes", "64"],
    );
    assert_eq!(code(&o), 2);
    assert!(
        stderr(&o).contains("over the limit of 64 bytes"),
        "{}",
        stderr(&o)
    );
    assert!(!t.path().join("out").exists());
    // A 10 GB file (sparse: no disk used) is refused from its size, unread.
    let big = t.path().join("huge.csv");
    std::fs::File::create(&big)
        .unwrap()
        .set_len(10 << 30)
        .unwrap();
    let t0 = Instant::now();
    let o = casebook(t.path(), &["huge.csv", "-o", "out"]);
    assert_eq!(code(&o), 2);
    assert!(
        stderr(&o).contains("10737418240 bytes, over the limit"),
        "{}",
        stderr(&o)
    );
    assert!(t0.elapsed().as_secs_f64() < 5.0);
}

/// An id that tries every sink: HTML/XML markup, a Markdown table pipe and
/// emphasis, a CDATA end, quotes, and a terminal escape sequence.
const HOSTILE: &str = "<script>alert(1)</script>|*x*]]>\"'&\u{1b}[2J";

#[test]
fn hostile_strings_are_escaped_in_every_sink() {
    let t = tempfile::tempdir().unwrap();
    let id = HOSTILE.replace('"', "\"\"");
    write(
        t.path(),
        "h.csv",
        &format!(
            "# title: <img src=x onerror=alert(3)> | title\n# chart: <b>{}</b> | x=tf_T | y=M\ncase,solver,n,tf_T\n\"{id}\",parachute.linear,2,1\n\"{id}-bad\",parachute.linear,-2,1\n",
            HOSTILE.replace('|', "/")
        ),
    );
    let o = casebook(t.path(), &["h.csv", "-o", "out"]);
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    assert!(!stderr(&o).contains('\u{1b}'), "raw escape on the terminal");
    let out = t.path().join("out");
    for page in ["index.html", "h/index.html"] {
        let html = std::fs::read_to_string(out.join(page)).unwrap();
        for raw in ["<script>", "<img src=x", "<b>"] {
            assert!(!html.contains(raw), "{page} holds raw `{raw}`");
        }
        assert!(!html.contains('\u{1b}'), "{page} holds an escape character");
    }
    let svg = std::fs::read_to_string(out.join("h/chart-1.svg")).unwrap();
    assert!(!svg.contains("<script>") && !svg.contains("<b>") && svg.contains("&lt;b&gt;"));
    let junit = std::fs::read_to_string(out.join("junit.xml")).unwrap();
    let doc = roxmltree::Document::parse(&junit).expect("junit.xml stays well-formed");
    let names: Vec<&str> = doc
        .descendants()
        .filter_map(|n| n.attribute("name"))
        .collect();
    assert!(
        names
            .iter()
            .any(|n| n.starts_with("<script>alert(1)</script>|*x*]]>")),
        "{names:?}"
    );
    let md = std::fs::read_to_string(out.join("summary.md")).unwrap();
    for line in md.lines().filter(|l| l.contains("script")) {
        // Escaped pipes keep the table's column count: 3 columns → 4 bare pipes.
        let bare = line.replace("\\|", "").matches('|').count();
        assert_eq!(bare, 4, "{line}");
        assert!(
            !line.contains("<script>") && !line.contains('\u{1b}'),
            "{line}"
        );
    }
    let o = casebook(t.path(), &["check", "h.csv"]);
    assert!(!stdout(&o).contains('\u{1b}'), "check printed a raw escape");
    let o = casebook(t.path(), &["diff", "out", "out"]);
    assert!(!stdout(&o).contains('\u{1b}'));
}

/// Terminal escapes, a forged line and a C1 control, as a file, sheet,
/// column or case name may hold them.
const CONTROLS: &str = "\u{1b}]0;p\u{7}\u{1b}[2J\nerror: f\u{9b}1m";

/// What reached the terminal holds no control character but its own line
/// breaks, and shows the hostile names' escapes.
fn assert_terminal_safe(what: &str, text: &str) {
    let bad: Vec<char> = text
        .chars()
        .filter(|&c| c.is_control() && c != '\n')
        .collect();
    assert!(bad.is_empty(), "{what} printed raw {bad:?}:\n{text}");
    assert!(
        !text.lines().any(|l| l.starts_with("error: f")),
        "{what} printed a forged line:\n{text}"
    );
}

/// The package with its sheets `SHEET_M` and `SHEET_H` renamed to `M` and
/// `H` followed by [`CONTROLS`] (`[` made `<`, as no sheet name holds it).
fn renamed(xlsx: &[u8]) -> Vec<u8> {
    use std::io::{Read, Write};
    let mut zip = zip::ZipArchive::new(std::io::Cursor::new(xlsx)).unwrap();
    let mut out = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    for i in 0..zip.len() {
        let mut f = zip.by_index(i).unwrap();
        let name = f.name().unwrap().to_string();
        let mut data = Vec::new();
        f.read_to_end(&mut data).unwrap();
        if name == "xl/workbook.xml" {
            // Raw control characters, but the line break as a character
            // reference (a raw one in an attribute reads as a space).
            let hostile = CONTROLS
                .replace('[', "<")
                .replace('<', "&lt;")
                .replace('\n', "&#10;");
            data = String::from_utf8(data)
                .unwrap()
                .replace("SHEET_M", &format!("M{hostile}"))
                .replace("SHEET_H", &format!("H{hostile}"))
                .into_bytes();
        }
        out.start_file(name, zip::write::SimpleFileOptions::default())
            .unwrap();
        out.write_all(&data).unwrap();
    }
    out.finish().unwrap().into_inner()
}

#[test]
fn names_from_files_reach_the_terminal_escaped() {
    use rust_xlsxwriter::Workbook;
    let t = tempfile::tempdir().unwrap();
    // rust_xlsxwriter refuses such sheet names: they are put in afterwards.
    let sheet = "SHEET_M";
    // A workbook whose file, sheets and a case id carry the controls, one
    // sheet hidden (its name is in a warning) …
    let mut wb = Workbook::new();
    let ws = wb.add_worksheet().set_name(sheet).unwrap();
    for (c, h) in ["case", "solver", "n", "tf_T"].iter().enumerate() {
        ws.write_string(0, c as u16, *h).unwrap();
    }
    ws.write_string(1, 0, format!("ok{CONTROLS}")).unwrap();
    ws.write_string(1, 1, "parachute.linear").unwrap();
    ws.write_number(1, 2, 2.0).unwrap();
    ws.write_number(1, 3, 0.5).unwrap();
    ws.write_string(2, 0, format!("bad{CONTROLS}")).unwrap();
    ws.write_string(2, 1, "parachute.linear").unwrap();
    ws.write_number(2, 2, -2.0).unwrap();
    ws.write_number(2, 3, 0.5).unwrap();
    let hidden = wb.add_worksheet().set_name("SHEET_H").unwrap();
    hidden.write_string(0, 0, "x").unwrap();
    hidden.set_hidden(true);
    let book = format!("b{CONTROLS}.xlsx");
    std::fs::write(t.path().join(&book), renamed(&wb.save_to_buffer().unwrap())).unwrap();
    // … and one whose column name does (a file error, with its snippet).
    let mut wb = Workbook::new();
    let ws = wb.add_worksheet().set_name(sheet).unwrap();
    for (c, h) in ["case", "solver", &format!("n{CONTROLS}"), "tf_T"]
        .iter()
        .enumerate()
    {
        ws.write_string(0, c as u16, *h).unwrap();
    }
    ws.write_string(1, 0, "a").unwrap();
    ws.write_string(1, 1, "parachute.linear").unwrap();
    std::fs::write(
        t.path().join("column.xlsx"),
        renamed(&wb.save_to_buffer().unwrap()),
    )
    .unwrap();

    let check = casebook(t.path(), &["check", &book, "column.xlsx"]);
    assert_eq!(code(&check), 2, "{}", stderr(&check));
    let run = casebook(
        t.path(),
        &["run", &book, "column.xlsx", "--keep-going", "-o", "out"],
    );
    assert_eq!(code(&run), 2, "{}", stderr(&run));
    for (what, text) in [
        ("check stdout", stdout(&check)),
        ("check stderr", stderr(&check)),
        ("run stdout", stdout(&run)),
        ("run stderr", stderr(&run)),
    ] {
        assert_terminal_safe(what, &text);
    }
    let shown = "\\x1b]0;p\\x07\\x1b<2J\\nerror: f\\u{9b}1m";
    let file = format!("b{}.xlsx", shown.replace('<', "["));
    let listing = stdout(&check);
    assert!(
        listing.contains(&format!("{file}[M{shown}]: 2 cases")),
        "{listing}"
    );
    assert!(listing.contains("  bad\\x1b]0;p\\x07"), "{listing}");
    for o in [&check, &run] {
        let err = stderr(o);
        // The hidden sheet's warning (run) or the column's file error.
        assert!(err.contains("`n\\x1b]0;p\\x07"), "{err}");
        assert!(err.contains(&format!("--> column.xlsx[M{shown}]")), "{err}");
    }
    assert!(
        stderr(&run).contains(&format!("sheet `H{shown}` is hidden")),
        "{}",
        stderr(&run)
    );
}
