//! Hostile workbooks, generated here, each run through the real binary:
//! its exit code, where its message points, its peak memory (the child's
//! maximum resident set, measured by `wait4`) and that no report is
//! written. Decompression bombs are deflate streams assembled by hand (a
//! gigabyte of one byte in a few megabytes), so making them costs nothing.
//! Each test runs in a process of its own (`alone!`): the peak `wait4`
//! gives starts from the peak of the process that spawned the child.

use crate::common::alone;
use std::io::{Read, Write};
use std::path::Path;
use std::process::{Command, Stdio};

/// Every hostile file is refused, or read, within this peak.
const PEAK_BOUND: u64 = 1 << 30;

/// What one run of the binary gave.
struct Run {
    code: i32,
    stdout: String,
    stderr: String,
    /// Peak resident memory, bytes.
    peak: u64,
}

/// Run `casebook ARGS` in `dir`, with the child's peak memory (the child is
/// reaped by `wait4`, which gives its resource usage, not by `Child::wait`).
#[allow(clippy::zombie_processes)]
fn run(dir: &Path, args: &[&str]) -> Run {
    let mut child = Command::new(env!("CARGO_BIN_EXE_casebook"))
        .args(args)
        .current_dir(dir)
        .env("CI", "true")
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut err = child.stderr.take().unwrap();
    let reader = std::thread::spawn(move || {
        let mut s = String::new();
        err.read_to_string(&mut s).unwrap();
        s
    });
    let mut stdout = String::new();
    child
        .stdout
        .take()
        .unwrap()
        .read_to_string(&mut stdout)
        .unwrap();
    let mut status = 0;
    // SAFETY: rusage is plain data, filled by the kernel; the pid is our
    // child's, reaped here once (std's Child is not waited on afterwards).
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    let pid = unsafe { libc::wait4(child.id() as i32, &mut status, 0, &mut usage) };
    assert_eq!(pid, child.id() as i32);
    assert!(libc::WIFEXITED(status), "killed by a signal");
    Run {
        code: libc::WEXITSTATUS(status),
        stdout,
        stderr: reader.join().unwrap(),
        peak: usage.ru_maxrss as u64 * 1024,
    }
}

/// Bits, least significant first, as deflate packs them (RFC 1951 §3.1.1).
#[derive(Default)]
struct Bits {
    out: Vec<u8>,
    acc: u64,
    n: u32,
}

impl Bits {
    fn put(&mut self, value: u64, count: u32) {
        self.acc |= value << self.n;
        self.n += count;
        while self.n >= 8 {
            self.out.push(self.acc as u8);
            self.acc >>= 8;
            self.n -= 8;
        }
    }
    /// A Huffman code: its bits go most significant first (§3.1.1).
    fn code(&mut self, code: u32, len: u32) {
        let rev = code.reverse_bits() >> (32 - len);
        self.put(u64::from(rev), len);
    }
    fn literal(&mut self, b: u8) {
        // Fixed codes (§3.2.6): 0–143 in 8 bits from 0x30, 144–255 in 9 from 0x190.
        if b < 144 {
            self.code(0x30 + u32::from(b), 8);
        } else {
            self.code(0x190 + u32::from(b) - 144, 9);
        }
    }
    fn finish(mut self) -> Vec<u8> {
        self.code(0, 7); // end of block
        if self.n > 0 {
            self.out.push(self.acc as u8);
        }
        self.out
    }
}

/// A part's content: bytes, or `prefix`, `count` copies of `byte`, `suffix`.
enum Content {
    Bytes(Vec<u8>),
    Bomb {
        prefix: Vec<u8>,
        byte: u8,
        count: u64,
        suffix: Vec<u8>,
    },
}

impl Content {
    /// Its deflate stream (one fixed-Huffman block), CRC-32 and size.
    fn deflate(&self) -> (Vec<u8>, u32, u64) {
        let mut bits = Bits::default();
        bits.put(0b011, 3); // BFINAL, BTYPE = fixed Huffman
        let mut crc = crc32fast::Hasher::new();
        match self {
            Content::Bytes(b) => {
                b.iter().for_each(|&x| bits.literal(x));
                crc.update(b);
                (bits.finish(), crc.finalize(), b.len() as u64)
            }
            Content::Bomb {
                prefix,
                byte,
                count,
                suffix,
            } => {
                prefix.iter().for_each(|&x| bits.literal(x));
                crc.update(prefix);
                bits.literal(*byte);
                let mut left = count - 1;
                while left >= 258 {
                    bits.code(0b1100_0101, 8); // length code 285: 258 bytes
                    bits.code(0, 5); // distance code 0: 1 byte back
                    left -= 258;
                }
                for _ in 0..left {
                    bits.literal(*byte);
                }
                let block = [*byte; 1 << 16];
                let mut n = *count;
                while n > 0 {
                    let k = n.min(block.len() as u64) as usize;
                    crc.update(&block[..k]);
                    n -= k as u64;
                }
                suffix.iter().for_each(|&x| bits.literal(x));
                crc.update(suffix);
                let size = prefix.len() as u64 + count + suffix.len() as u64;
                (bits.finish(), crc.finalize(), size)
            }
        }
    }
}

/// A zip package written by hand (APPNOTE §4.3), so that its entries can
/// repeat names or share data. `shared`: every entry after the first points
/// at the first one's data.
fn package(parts: &[(&str, Content)], shared: bool) -> Vec<u8> {
    let mut out = Vec::new();
    let mut central = Vec::new();
    let mut first = None;
    for (name, content) in parts {
        let (data, crc, size) = content.deflate();
        let offset = match (shared, first) {
            (true, Some(at)) => at,
            _ => {
                let at = out.len() as u32;
                out.extend_from_slice(&0x0403_4b50u32.to_le_bytes());
                out.extend_from_slice(&[20, 0, 0, 0, 8, 0, 0, 0, 0, 0]);
                out.extend_from_slice(&crc.to_le_bytes());
                out.extend_from_slice(&(data.len() as u32).to_le_bytes());
                out.extend_from_slice(&(size as u32).to_le_bytes());
                out.extend_from_slice(&(name.len() as u16).to_le_bytes());
                out.extend_from_slice(&0u16.to_le_bytes());
                out.extend_from_slice(name.as_bytes());
                out.extend_from_slice(&data);
                first.get_or_insert(at);
                at
            }
        };
        central.extend_from_slice(&0x0201_4b50u32.to_le_bytes());
        central.extend_from_slice(&[20, 0, 20, 0, 0, 0, 8, 0, 0, 0, 0, 0]);
        central.extend_from_slice(&crc.to_le_bytes());
        central.extend_from_slice(&(data.len() as u32).to_le_bytes());
        central.extend_from_slice(&(size as u32).to_le_bytes());
        central.extend_from_slice(&(name.len() as u16).to_le_bytes());
        central.extend_from_slice(&[0; 12]);
        central.extend_from_slice(&offset.to_le_bytes());
        central.extend_from_slice(name.as_bytes());
    }
    let cd = out.len() as u32;
    out.extend_from_slice(&central);
    out.extend_from_slice(&0x0605_4b50u32.to_le_bytes());
    out.extend_from_slice(&[0; 4]);
    out.extend_from_slice(&(parts.len() as u16).to_le_bytes());
    out.extend_from_slice(&(parts.len() as u16).to_le_bytes());
    out.extend_from_slice(&(central.len() as u32).to_le_bytes());
    out.extend_from_slice(&cd.to_le_bytes());
    out.extend_from_slice(&0u16.to_le_bytes());
    out
}

const SHEET_HEAD: &str = r#"<?xml version="1.0" encoding="UTF-8" standalone="yes"?><worksheet xmlns="http://schemas.openxmlformats.org/spreadsheetml/2006/main"><sheetData>"#;

/// The parts of a one-sheet .xlsx (sheet `Loads`) but its sheet and
/// shared strings, which the caller gives.
fn xlsx(sheet: Content, sst: Option<Content>, extra: Vec<(&'static str, Content)>) -> Vec<u8> {
    let b = |s: &str| Content::Bytes(s.as_bytes().to_vec());
    let mut parts = vec![
        (
            "[Content_Types].xml",
            b(
                r#"<?xml version="1.0" encoding="UTF-8"?><Types xmlns="http://schemas.openxmlformats.org/package/2006/content-types"><Default Extension="rels" ContentType="application/vnd.openxmlformats-package.relationships+xml"/><Default Extension="xml" ContentType="application/xml"/><Override PartName="/xl/workbook.xml" ContentType="application/vnd.openxmlformats-officedocument.spreadsheetml.sheet.main+xml"/><Override PartName="/xl/worksheets/sheet1.xml" ContentType="application/vnd.openxmlformats-officedocument.spreadsheetml.worksheet+xml"/><Override PartName="/xl/sharedStrings.xml" ContentType="application/vnd.openxmlformats-officedocument.spreadsheetml.sharedStrings+xml"/><Override PartName="/xl/styles.xml" ContentType="application/vnd.openxmlformats-officedocument.spreadsheetml.styles+xml"/></Types>"#,
            ),
        ),
        (
            "_rels/.rels",
            b(
                r#"<?xml version="1.0" encoding="UTF-8"?><Relationships xmlns="http://schemas.openxmlformats.org/package/2006/relationships"><Relationship Id="rId1" Type="http://schemas.openxmlformats.org/officeDocument/2006/relationships/officeDocument" Target="xl/workbook.xml"/></Relationships>"#,
            ),
        ),
        (
            "xl/workbook.xml",
            b(
                r#"<?xml version="1.0" encoding="UTF-8"?><workbook xmlns="http://schemas.openxmlformats.org/spreadsheetml/2006/main" xmlns:r="http://schemas.openxmlformats.org/officeDocument/2006/relationships"><sheets><sheet name="Loads" sheetId="1" r:id="rId1"/></sheets></workbook>"#,
            ),
        ),
        (
            "xl/_rels/workbook.xml.rels",
            b(
                r#"<?xml version="1.0" encoding="UTF-8"?><Relationships xmlns="http://schemas.openxmlformats.org/package/2006/relationships"><Relationship Id="rId1" Type="http://schemas.openxmlformats.org/officeDocument/2006/relationships/worksheet" Target="worksheets/sheet1.xml"/><Relationship Id="rId2" Type="http://schemas.openxmlformats.org/officeDocument/2006/relationships/sharedStrings" Target="sharedStrings.xml"/><Relationship Id="rId3" Type="http://schemas.openxmlformats.org/officeDocument/2006/relationships/styles" Target="styles.xml"/></Relationships>"#,
            ),
        ),
        (
            "xl/styles.xml",
            b(
                r#"<?xml version="1.0" encoding="UTF-8"?><styleSheet xmlns="http://schemas.openxmlformats.org/spreadsheetml/2006/main"><cellXfs count="2"><xf numFmtId="0"/><xf numFmtId="2"/></cellXfs></styleSheet>"#,
            ),
        ),
        ("xl/worksheets/sheet1.xml", sheet),
    ];
    parts.push((
        "xl/sharedStrings.xml",
        sst.unwrap_or_else(|| b(r#"<?xml version="1.0" encoding="UTF-8"?><sst xmlns="http://schemas.openxmlformats.org/spreadsheetml/2006/main"><si><t>case</t></si><si><t>solver</t></si><si><t>n</t></si></sst>"#)),
    ));
    parts.extend(extra);
    package(&parts, false)
}

/// A sheet: the header row `case, solver, n` (shared strings 0–2) and the
/// given rows' XML. The rows are `formula` rows, whose only input is `n`, so
/// the sheet is a whole matrix that `check` passes.
fn sheet(rows: &str) -> Content {
    Content::Bytes(
        format!(
            r#"{SHEET_HEAD}<row r="1"><c r="A1" t="s"><v>0</v></c><c r="B1" t="s"><v>1</v></c><c r="C1" t="s"><v>2</v></c></row><row r="2"><c r="A2" t="inlineStr"><is><t>a</t></is></c><c r="B2" t="inlineStr"><is><t>formula</t></is></c><c r="C2"><v>2</v></c></row>{rows}</sheetData></worksheet>"#
        )
        .into_bytes(),
    )
}

const CASE3: &str = r#"<c r="A3" t="inlineStr"><is><t>b</t></is></c><c r="B3" t="inlineStr"><is><t>formula</t></is></c>"#;

/// Run `check` and `run` on a file: both refuse it (exit 2) with `message`
/// at `position`, write no report, and stay under the peak bound.
fn refused(name: &str, bytes: &[u8], position: &str, message: &str) {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join(name), bytes).unwrap();
    for args in [vec!["check", name], vec!["run", name, "-o", "out"]] {
        let r = run(dir.path(), &args);
        assert_eq!(r.code, 2, "{args:?}: {}{}", r.stdout, r.stderr);
        assert!(r.stderr.contains(message), "{args:?}: {}", r.stderr);
        assert!(
            r.stderr.contains(&format!("--> {position}")),
            "{args:?}: no `--> {position}` in {}",
            r.stderr
        );
        assert!(
            r.peak < PEAK_BOUND,
            "{name}: {args:?} peaked at {} MiB",
            r.peak >> 20
        );
        eprintln!("{name} {}: peak {} MiB", args[0], r.peak >> 20);
        assert!(!dir.path().join("out").exists(), "a report was written");
    }
}

fn bytes(s: &str) -> Content {
    Content::Bytes(s.as_bytes().to_vec())
}

#[test]
fn a_cell_text_bomb_is_refused_at_its_cell_in_bounded_memory() {
    alone!();
    // C3 inflates to 200 MiB, within the part limit (256 MiB): the read
    // buffer's limit (64 MiB) stops it at its cell.
    let bomb = Content::Bomb {
        prefix: format!(r#"{SHEET_HEAD}<row r="1"><c r="A1" t="s"><v>0</v></c><c r="B1" t="s"><v>1</v></c><c r="C1" t="s"><v>2</v></c></row><row r="3">{CASE3}<c r="C3" t="inlineStr"><is><t>"#).into_bytes(),
        byte: b'7',
        count: 200 << 20,
        suffix: b"</t></is></c></row></sheetData></worksheet>".to_vec(),
    };
    let book = xlsx(bomb, None, vec![]);
    assert!(book.len() < 2 << 20, "{} bytes", book.len());
    refused(
        "book.xlsx",
        &book,
        "book.xlsx[Loads]!C3",
        "cell text longer than 1048576 bytes",
    );
}

#[test]
fn a_part_that_declares_or_reaches_more_than_the_limit_is_refused() {
    alone!();
    // 1.1 GiB in one cell: over --max-part-bytes from its declared size.
    let bomb = Content::Bomb {
        prefix: SHEET_HEAD.as_bytes().to_vec(),
        byte: b'7',
        count: 1100 << 20,
        suffix: b"</sheetData></worksheet>".to_vec(),
    };
    refused(
        "book.xlsx",
        &xlsx(bomb, None, vec![]),
        "book.xlsx",
        "the part `xl/worksheets/sheet1.xml` inflates to more than 268435456 bytes (--max-part-bytes)",
    );
}

#[test]
fn a_shared_strings_bomb_is_refused_at_the_cell_that_uses_it() {
    alone!();
    let sst = Content::Bomb {
        prefix: br#"<?xml version="1.0" encoding="UTF-8"?><sst xmlns="x"><si><t>case</t></si><si><t>solver</t></si><si><t>n</t></si><si><t>"#.to_vec(),
        byte: b'x',
        count: 200 << 20,
        suffix: b"</t></si></sst>".to_vec(),
    };
    let book = xlsx(
        sheet(&format!(
            r#"<row r="3">{CASE3}<c r="C3" t="s"><v>3</v></c></row>"#
        )),
        Some(sst),
        vec![],
    );
    refused(
        "book.xlsx",
        &book,
        "book.xlsx[Loads]!C3",
        "cell text longer than 1048576 bytes (shared string 3",
    );
}

#[test]
fn shared_string_indices_that_do_not_resolve_are_errors_at_their_cell() {
    alone!();
    for v in ["-1", "99999999999999999999", "3", " x"] {
        let s = sheet(&format!(
            r#"<row r="3">{CASE3}<c r="C3" t="s"><v>{v}</v></c></row>"#
        ));
        refused(
            "book.xlsx",
            &xlsx(s, None, vec![]),
            "book.xlsx[Loads]!C3",
            &format!(
                "the cell refers to shared string `{v}`, which the workbook does not have (its table has 3 strings"
            ),
        );
    }
    // The same behind a construct the fast reader leaves to calamine (an
    // unknown element in an earlier cell): the audit before calamine
    // reads finds it all the same.
    let s = sheet(&format!(
        r#"<row r="3">{CASE3}<c r="C3" t="s"><v>-1</v></c></row><row r="4"><c r="A4"><v>1</v><extLst/></c></row>"#
    ));
    let s = match s {
        Content::Bytes(b) => Content::Bytes(
            String::from_utf8(b)
                .unwrap()
                .replace(
                    r#"<c r="C2"><v>2</v></c>"#,
                    r#"<c r="C2"><v>2</v><foo/></c>"#,
                )
                .into_bytes(),
        ),
        other => other,
    };
    refused(
        "book.xlsx",
        &xlsx(s, None, vec![]),
        "book.xlsx[Loads]!C3",
        "the cell refers to shared string `-1`",
    );
}

#[test]
fn references_are_audited_even_where_the_fast_reader_cannot_read_the_table() {
    alone!();
    // CDATA in the shared strings: the fast reader declines the workbook,
    // calamine would read `-1` as string 0; the audit counts the table.
    let sst = bytes(
        r#"<?xml version="1.0" encoding="UTF-8"?><sst xmlns="x"><si><t><![CDATA[case]]></t></si><si><t>solver</t></si><si><t>n</t></si></sst>"#,
    );
    let s = || {
        sheet(&format!(
            r#"<row r="3">{CASE3}<c r="C3" t="s"><v>-1</v></c></row>"#
        ))
    };
    refused(
        "book.xlsx",
        &xlsx(s(), Some(sst), vec![]),
        "book.xlsx[Loads]!C3",
        "the cell refers to shared string `-1`, which the workbook does not have (its table has 3 strings",
    );
    // The same table with good indices reads (calamine, after the audit).
    let sst = bytes(
        r#"<?xml version="1.0" encoding="UTF-8"?><sst xmlns="x"><si><t><![CDATA[case]]></t></si><si><t>solver</t></si><si><t>n</t></si></sst>"#,
    );
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("ok.xlsx"),
        xlsx(sheet(""), Some(sst), vec![]),
    )
    .unwrap();
    let r = run(dir.path(), &["check", "ok.xlsx"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    // A sheet part the audit cannot read is refused, not left unchecked.
    let cdata = bytes(&format!(
        r#"{SHEET_HEAD}<row r="1"><c r="A1" t="s"><v>0</v></c><c r="B1" t="s"><v>1</v></c><c r="C1" t="s"><v>2</v></c></row><row r="2"><c r="A2" t="inlineStr"><is><t><![CDATA[a]]></t></is></c></row></sheetData></worksheet>"#
    ));
    refused(
        "cdata.xlsx",
        &xlsx(cdata, None, vec![]),
        "cdata.xlsx[Loads]",
        "holds XML that casebook does not check",
    );
}

#[test]
fn a_style_past_the_cell_formats_is_an_error_at_its_cell() {
    alone!();
    let s = sheet(&format!(
        r#"<row r="3">{CASE3}<c r="C3" s="7"><v>2</v></c></row>"#
    ));
    refused(
        "book.xlsx",
        &xlsx(s, None, vec![]),
        "book.xlsx[Loads]!C3",
        "the cell's format `s=\"7\"` is not one of the workbook's 2 cell formats",
    );
    // Format 1 exists: the same cell reads.
    let dir = tempfile::tempdir().unwrap();
    let s = sheet(&format!(
        r#"<row r="3">{CASE3}<c r="C3" s="1"><v>2</v></c></row>"#
    ));
    std::fs::write(dir.path().join("ok.xlsx"), xlsx(s, None, vec![])).unwrap();
    let r = run(dir.path(), &["check", "ok.xlsx"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
}

#[test]
fn duplicate_case_variant_and_overlapping_entries_are_refused() {
    alone!();
    let s = || sheet("");
    let book = xlsx(
        s(),
        None,
        vec![(
            "xl/worksheets/sheet1.xml",
            sheet(&format!(
                r#"<row r="3">{CASE3}<c r="C3"><v>4</v></c></row>"#
            )),
        )],
    );
    refused(
        "book.xlsx",
        &book,
        "book.xlsx",
        "the package has two entries named `xl/worksheets/sheet1.xml`",
    );
    let book = xlsx(s(), None, vec![("XL/Worksheets/Sheet1.xml", sheet(""))]);
    refused(
        "book.xlsx",
        &book,
        "book.xlsx",
        "differ only in case or separators",
    );
    // 40 entries, one 8 MiB stream of zeros (330 MB inflated in all).
    let bomb = || Content::Bomb {
        prefix: vec![],
        byte: 0,
        count: 8 << 20,
        suffix: vec![],
    };
    let names: Vec<String> = (0..40).map(|i| format!("xl/media/image{i}.bin")).collect();
    let parts: Vec<(&str, Content)> = names.iter().map(|n| (n.as_str(), bomb())).collect();
    refused(
        "book.xlsx",
        &package(&parts, true),
        "book.xlsx",
        "overlap: they share compressed data",
    );
}

/// A committed workbook of `tests/workbooks/`.
fn workbook_fixture(name: &str) -> Vec<u8> {
    std::fs::read(
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("tests/workbooks")
            .join(name),
    )
    .unwrap()
}

/// An .ods package: the fixture's parts, with `content` as content.xml.
fn ods(content: Content) -> Vec<u8> {
    let fixture = workbook_fixture("libreoffice.ods");
    let mut zip = zip::ZipArchive::new(std::io::Cursor::new(fixture)).unwrap();
    let mut parts: Vec<(String, Content)> = Vec::new();
    for i in 0..zip.len() {
        let mut f = zip.by_index(i).unwrap();
        let name = f.name().unwrap().to_string();
        let mut data = Vec::new();
        f.read_to_end(&mut data).unwrap();
        if name != "content.xml" {
            parts.push((name, Content::Bytes(data)));
        }
    }
    parts.push(("content.xml".into(), content));
    let refs: Vec<(&str, Content)> = parts
        .into_iter()
        .map(|(n, c)| (&*Box::leak(n.into_boxed_str()), c))
        .collect();
    package(&refs, false)
}

const ODS_HEAD: &str = r#"<?xml version="1.0" encoding="UTF-8"?><office:document-content xmlns:office="urn:oasis:names:tc:opendocument:xmlns:office:1.0" xmlns:table="urn:oasis:names:tc:opendocument:xmlns:table:1.0" xmlns:text="urn:oasis:names:tc:opendocument:xmlns:text:1.0" office:version="1.3"><office:body><office:spreadsheet><table:table table:name="Loads"><table:table-row><table:table-cell office:value-type="string"><text:p>case</text:p></table:table-cell><table:table-cell office:value-type="string"><text:p>solver</text:p></table:table-cell><table:table-cell office:value-type="string"><text:p>n</text:p></table:table-cell></table:table-row><table:table-row><table:table-cell office:value-type="string"><text:p>a</text:p></table:table-cell><table:table-cell office:value-type="string"><text:p>formula</text:p></table:table-cell><table:table-cell office:value-type="float" office:value="2"><text:p>2</text:p></table:table-cell></table:table-row>"#;
const ODS_TAIL: &str =
    "</table:table></office:spreadsheet></office:body></office:document-content>";

#[test]
fn ods_bombs_are_refused_and_far_cells_cost_what_they_hold() {
    alone!();
    let bomb = Content::Bomb {
        prefix: format!(r#"{ODS_HEAD}<table:table-row><table:table-cell office:value-type="string"><text:p>b</text:p></table:table-cell><table:table-cell office:value-type="string"><text:p>formula</text:p></table:table-cell><table:table-cell office:value-type="string"><text:p>"#).into_bytes(),
        byte: b'7',
        count: 200 << 20,
        suffix: format!("</text:p></table:table-cell></table:table-row>{ODS_TAIL}").into_bytes(),
    };
    refused(
        "book.ods",
        &ods(bomb),
        "book.ods[Loads]!C3",
        "cell text longer than 1048576 bytes",
    );
    // A comment at A1000000 after a million repeated empty rows of 1024
    // columns, and a cell at CU1 beside the matrix (calamine's reader
    // built the 99,000,000-cell grid): read, in the memory of the cells
    // they hold.
    let dir = tempfile::tempdir().unwrap();
    let notes = r#"<table:table table:name="Notes"><table:table-row><table:table-cell table:number-columns-repeated="98"/><table:table-cell office:value-type="string"><text:p>far</text:p></table:table-cell></table:table-row><table:table-row table:number-rows-repeated="999998"><table:table-cell/></table:table-row><table:table-row><table:table-cell table:number-columns-repeated="98"/><table:table-cell office:value-type="float" office:value="1"/></table:table-row></table:table>"#;
    let head = ODS_HEAD.replacen(
        r#"<table:table table:name="Loads">"#,
        &format!(r#"{notes}<table:table table:name="Loads">"#),
        1,
    );
    let far = bytes(&format!(
        r#"{head}<table:table-row table:number-rows-repeated="999997"><table:table-cell table:number-columns-repeated="1024"/></table:table-row><table:table-row><table:table-cell office:value-type="string"><text:p># far</text:p></table:table-cell></table:table-row>{ODS_TAIL}"#
    ));
    std::fs::write(dir.path().join("far.ods"), ods(far)).unwrap();
    let r = run(dir.path(), &["check", "far.ods"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(r.peak < 64 << 20, "peaked at {} MiB", r.peak >> 20);
    eprintln!("far.ods check: peak {} MiB", r.peak >> 20);
    // A far case row is a case like any other, named at its own row.
    let far_case = bytes(&format!(
        r#"{ODS_HEAD}<table:table-row table:number-rows-repeated="999997"><table:table-cell/></table:table-row><table:table-row><table:table-cell office:value-type="string"><text:p>far</text:p></table:table-cell><table:table-cell office:value-type="string"><text:p>formula</text:p></table:table-cell><table:table-cell office:value-type="string"><text:p>many</text:p></table:table-cell></table:table-row>{ODS_TAIL}"#
    ));
    refused(
        "book.ods",
        &ods(far_case),
        "book.ods[Loads]!C1000000",
        "many",
    );
}

#[test]
fn far_cells_of_a_streamed_xlsx_cost_what_they_hold() {
    alone!();
    // A comment cell at A1000000: read, in the memory of the cells (the
    // sheet is streamed; no grid is built).
    let s = sheet(
        r##"<row r="1000000"><c r="A1000000" t="inlineStr"><is><t># far</t></is></c></row>"##,
    );
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("far.xlsx"), xlsx(s, None, vec![])).unwrap();
    let r = run(dir.path(), &["check", "far.xlsx"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    eprintln!("far.xlsx check: peak {} MiB", r.peak >> 20);
    assert!(r.peak < 256 << 20, "peaked at {} MiB", r.peak >> 20);
    // A value at CU1000000 is outside the table: named where it is.
    let s = sheet(r#"<row r="1000000"><c r="CU1000000"><v>1</v></c></row>"#);
    refused(
        "far.xlsx",
        &xlsx(s, None, vec![]),
        "far.xlsx[Loads]!CU1",
        "has no name",
    );
    // Merged cells and a formula without a value, far from the data: the
    // calamine path names them without building the grid.
    let merged = Content::Bytes(
        format!(
            r#"{SHEET_HEAD}<row r="1"><c r="A1" t="s"><v>0</v></c><c r="B1" t="s"><v>1</v></c><c r="C1" t="s"><v>2</v></c></row><row r="1000000"><c r="CU1000000"><v>1</v></c></row></sheetData><mergeCells count="1"><mergeCell ref="A2:B2"/></mergeCells></worksheet>"#
        )
        .into_bytes(),
    );
    refused(
        "merged.xlsx",
        &xlsx(merged, None, vec![]),
        "merged.xlsx[Loads]!A2",
        "cells A2:B2 are merged",
    );
    let formula = sheet(&format!(
        r#"<row r="3">{CASE3}<c r="C3"><f>1+1</f></c></row><row r="1000000"><c r="CU1000000"><v>1</v></c></row>"#
    ));
    refused(
        "formula.xlsx",
        &xlsx(formula, None, vec![]),
        "formula.xlsx[Loads]!C3",
        "the formula's saved value is empty",
    );
}

/// An .xls file (a compound file with a BIFF8 `Workbook` stream, [MS-XLS]
/// §2.1.7) of one sheet `Loads`: `xfs` XF records, an SST claiming
/// `strings` strings, and the sheet's cell records.
fn xls(xfs: usize, strings: u32, cells: &[(u16, Vec<u8>)]) -> Vec<u8> {
    let sst = [&strings.to_le_bytes()[..], &strings.to_le_bytes()].concat();
    xls_sst(xfs, &sst, cells)
}

/// [`xls`] with the SST record's data given.
fn xls_sst(xfs: usize, sst: &[u8], cells: &[(u16, Vec<u8>)]) -> Vec<u8> {
    xls_raw(0x0600, xfs, sst, cells)
}

/// [`xls_sst`] with the BOF records' BIFF version given (0x0600: BIFF8).
fn xls_raw(version: u16, xfs: usize, sst: &[u8], cells: &[(u16, Vec<u8>)]) -> Vec<u8> {
    fn record(out: &mut Vec<u8>, typ: u16, data: &[u8]) {
        out.extend_from_slice(&typ.to_le_bytes());
        out.extend_from_slice(&(data.len() as u16).to_le_bytes());
        out.extend_from_slice(data);
    }
    let bof = |kind: u16| [&version.to_le_bytes()[..], &kind.to_le_bytes(), &[0; 12]].concat();
    let mut globals = Vec::new();
    record(&mut globals, 0x0809, &bof(0x0005));
    for _ in 0..xfs {
        record(&mut globals, 0x00E0, &[0; 20]);
    }
    record(&mut globals, 0x00FC, sst);
    let boundsheet_at = globals.len();
    let name = b"Loads";
    let bs = [&[0u8; 4][..], &[0, 0, name.len() as u8, 0], name].concat();
    record(&mut globals, 0x0085, &bs);
    record(&mut globals, 0x000A, &[]);
    let sheet_at = globals.len() as u32;
    globals[boundsheet_at + 4..boundsheet_at + 8].copy_from_slice(&sheet_at.to_le_bytes());
    record(&mut globals, 0x0809, &bof(0x0010));
    for (typ, data) in cells {
        record(&mut globals, *typ, data);
    }
    record(&mut globals, 0x000A, &[]);
    let mut cfb = cfb::CompoundFile::create(std::io::Cursor::new(Vec::new())).unwrap();
    cfb.create_stream("/Workbook")
        .unwrap()
        .write_all(&globals)
        .unwrap();
    cfb.flush().unwrap();
    cfb.into_inner().into_inner()
}

/// A NUMBER record ([MS-XLS] §2.4.180): row, column, XF, the value.
fn number(row: u16, col: u16, xf: u16, v: f64) -> (u16, Vec<u8>) {
    let d = [
        &row.to_le_bytes()[..],
        &col.to_le_bytes(),
        &xf.to_le_bytes(),
        &v.to_le_bytes(),
    ]
    .concat();
    (0x0203, d)
}

/// A LABEL record ([MS-XLS] §2.4.148): row, column, XF, an
/// XLUnicodeString of Latin-1 text.
fn label(row: u16, col: u16, text: &str) -> (u16, Vec<u8>) {
    let d = [
        &row.to_le_bytes()[..],
        &col.to_le_bytes(),
        &15u16.to_le_bytes(),
        &(text.len() as u16).to_le_bytes(),
        &[0],
        text.as_bytes(),
    ]
    .concat();
    (0x0204, d)
}

/// A LABELSST record (§2.4.149): row, column, XF, isst.
fn label_sst(row: u16, col: u16, isst: u32) -> (u16, Vec<u8>) {
    let d = [
        &row.to_le_bytes()[..],
        &col.to_le_bytes(),
        &15u16.to_le_bytes(),
        &isst.to_le_bytes(),
    ]
    .concat();
    (0x00FD, d)
}

#[test]
fn xls_far_cells_cost_what_they_hold_and_unresolved_references_are_refused() {
    alone!();
    // A matrix, and a comment at A65536 with a note at IV65535: the grid of
    // 65,536 × 256 cells that calamine built is not built.
    let matrix = [
        label(0, 0, "case"),
        label(0, 1, "solver"),
        label(0, 2, "n"),
        label(1, 0, "a"),
        label(1, 1, "formula"),
        number(1, 2, 15, 2.0),
        label(65534, 255, "note"),
        label(65535, 0, "# far"),
    ];
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("far.xls"), xls(16, 0, &matrix)).unwrap();
    let r = run(dir.path(), &["check", "far.xls"]);
    assert_eq!(r.code, 2, "{}", r.stderr);
    // The note at IV65535 is a cell beside the table: named, not dropped.
    assert!(r.stderr.contains("column 4 has no name"), "{}", r.stderr);
    assert!(r.stderr.contains("--> far.xls[Loads]!IV1"), "{}", r.stderr);
    assert!(r.peak < 64 << 20, "peaked at {} MiB", r.peak >> 20);
    let read = xls(
        16,
        0,
        &matrix[..6]
            .iter()
            .cloned()
            .chain([label(65535, 0, "# far")])
            .collect::<Vec<_>>(),
    );
    std::fs::write(dir.path().join("far.xls"), read).unwrap();
    let r = run(dir.path(), &["check", "far.xls"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(r.peak < 64 << 20, "peaked at {} MiB", r.peak >> 20);
    eprintln!("far.xls check: peak {} MiB", r.peak >> 20);
    // A LABELSST past the table.
    let book = xls(16, 3, &[number(0, 0, 15, 1.0), label_sst(2, 2, 5)]);
    refused(
        "sst.xls",
        &book,
        "sst.xls[Loads]!C3",
        "the cell refers to shared string 5, which the workbook does not have (its table holds 0 strings, of the 3 it claims)",
    );
    // A table cut short (calamine 0.40 panicked on it): its whole strings
    // are read, a cell past them is an error at the cell.
    let sst = [
        &3u32.to_le_bytes()[..],
        &3u32.to_le_bytes(),
        &[1, 0, 0, b'x'],
        &[9, 0, 0, b'y'],
    ]
    .concat();
    let book = xls_sst(16, &sst, &[label_sst(0, 0, 0), label_sst(0, 1, 1)]);
    refused(
        "cut.xls",
        &book,
        "cut.xls[Loads]!B1",
        "the cell refers to shared string 1, which the workbook does not have (its table holds 1 strings, of the 3 it claims)",
    );
    // A cell format past the XF records.
    let book = xls(16, 0, &[number(2, 2, 16, 1.0)]);
    refused(
        "xf.xls",
        &book,
        "xf.xls[Loads]!C3",
        "the cell's format 16 is not one of the workbook's 16 cell formats",
    );
}

#[test]
fn an_xls_record_that_made_calamine_panic_is_a_file_error() {
    alone!();
    // Found by `workbook_xls` after 268k runs: a MERGECELLS record shorter
    // than its count of ranges, on which calamine 0.40 indexes past the
    // record and panics.
    let bytes = workbook_fixture("fuzz-merge-cells-cut-short.xls");
    refused(
        "cut.xls",
        &bytes,
        "cut.xls[Now]",
        "a merged-cells record ([MS-XLS] §2.4.168) of the sheet is cut short",
    );
}

#[test]
fn an_sst_cut_short_found_by_the_fuzzer_is_a_file_error() {
    alone!();
    // Found by `workbook_xls`: an SST record cut short, on which calamine
    // 0.40 indexes past the record and panics. Read by casebook's own
    // reader, it ends in a file error at a cell of the workbook (here the
    // first the mutation left without its case id).
    let bytes = workbook_fixture("fuzz-sst-cut-short.xls");
    refused("sst.xls", &bytes, "sst.xls[Cells]!A10", "empty case id");
    // A workbook this reader leaves to calamine (not BIFF8) whose table is
    // cut short: refused before calamine reads it.
    let sst = [
        &3u32.to_le_bytes()[..],
        &3u32.to_le_bytes(),
        &[1, 0, 0, b'x'],
        &[9, 0, 0, b'y'],
    ]
    .concat();
    refused(
        "old.xls",
        &xls_raw(0x0500, 16, &sst, &[number(0, 0, 15, 1.0)]),
        "old.xls",
        "the shared string table is cut short: it holds 1 of the 3 strings it claims",
    );
}

#[test]
fn cells_out_of_order_are_refused_not_read_into_the_wrong_field() {
    alone!();
    // Found by `workbook_xlsx` at 479k runs: a header cell after its right
    // neighbour (document order C1, B1) indexed past the field table.
    let head = r#"<row r="1"><c r="A1" t="s"><v>0</v></c><c r="C1" t="s"><v>2</v></c><c r="B1" t="s"><v>1</v></c></row>"#;
    let out_of_order =
        Content::Bytes(format!(r#"{SHEET_HEAD}{head}</sheetData></worksheet>"#).into_bytes());
    refused(
        "book.xlsx",
        &xlsx(out_of_order, None, vec![]),
        "book.xlsx[Loads]",
        "cell B1 comes after cell C1: a sheet's cells must be in row and column order, each once",
    );
    // A row before the last one.
    let back = sheet(&format!(
        r#"<row r="1">{}</row>"#,
        CASE3.replace("A3", "A1").replace("B3", "B1")
    ));
    refused(
        "book.xlsx",
        &xlsx(back, None, vec![]),
        "book.xlsx[Loads]",
        "cell A1 comes after cell C2",
    );
}

#[test]
fn an_obfuscated_xls_is_refused_not_read_as_plain_records() {
    alone!();
    // Found by `workbook_xls`: a FILEPASS record of XOR obfuscation
    // (wEncryptionType 0, [MS-XLS] §2.4.117), which calamine 0.40 reads
    // past as if the records after it were plain (here into a panic).
    let bytes = workbook_fixture("fuzz-xor-obfuscated.xls");
    refused(
        "xor.xls",
        &bytes,
        "xor.xls",
        "the workbook is password protected",
    );
}

#[test]
fn an_old_xls_that_calamine_reads_is_bounded_by_its_grids() {
    alone!();
    // Found by `workbook_xls` (an out-of-memory at 810k runs): a workbook
    // whose globals are not BIFF8, so calamine reads it, with a sheet whose
    // BOUNDSHEET offset the scan did not follow. calamine built a grid of
    // 41.5 million cells (2.5 GiB); the scan now walks every sheet as
    // calamine does and refuses it first.
    let bytes = workbook_fixture("fuzz-biff5-far-cells.xls");
    refused(
        "old.xls",
        &bytes,
        "old.xls[\\x00Cell]",
        "the sheet's used cells span A1:BGKW1033, a grid of 41519369 cells: Excel 5.0/95 .xls sheets are read whole",
    );
}
