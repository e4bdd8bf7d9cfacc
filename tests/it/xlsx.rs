//! `--xlsx`: a sheet per matrix, numbers as numbers, frozen header, and the
//! same bytes on every run.

use crate::common::*;
use std::io::Read;

fn entry(bytes: &[u8], name: &str) -> String {
    let mut z = zip::ZipArchive::new(std::io::Cursor::new(bytes)).unwrap();
    let mut s = String::new();
    z.by_name(name).unwrap().read_to_string(&mut s).unwrap();
    s
}

#[test]
fn xlsx_is_deterministic_and_typed() {
    let t = tempfile::tempdir().unwrap();
    write(
        t.path(),
        "m.csv",
        "case,solver,n,tf_T\nok,parachute.linear,2,1\nbad,parachute.linear,-1,1\n",
    );
    assert_eq!(
        code(&casebook(t.path(), &["m.csv", "-o", "a", "--xlsx"])),
        1
    );
    std::thread::sleep(std::time::Duration::from_millis(1100));
    assert_eq!(
        code(&casebook(t.path(), &["m.csv", "-o", "b", "--xlsx"])),
        1
    );
    let a = std::fs::read(t.path().join("a/results.xlsx")).unwrap();
    let b = std::fs::read(t.path().join("b/results.xlsx")).unwrap();
    assert!(a == b, "results.xlsx differs between runs a second apart");
    let workbook = entry(&a, "xl/workbook.xml");
    assert!(workbook.contains("name=\"m\""), "{workbook}");
    let sheet = entry(&a, "xl/worksheets/sheet1.xml");
    assert!(
        sheet.contains("ySplit=\"1\"") && sheet.contains("state=\"frozen\""),
        "header row frozen"
    );
    // Row 2 (case ok): n = 2 in column E is a number cell, not a string.
    assert!(sheet.contains("<c r=\"E2\"><v>2</v></c>"), "{sheet}");
    let strings = entry(&a, "xl/sharedStrings.xml");
    for s in ["n [-]", "M [-]", "error", "out of range"] {
        assert!(strings.contains(s), "`{s}` missing from the shared strings");
    }
    let core = entry(&a, "docProps/core.xml");
    assert!(core.contains("2000-01-01T00:00:00Z"), "{core}");
}
