//! Writes the seed corpora of the workbook fuzz targets into `fuzz/seeds/`:
//! small valid workbooks and hostile ones (a small decompression bomb, far
//! cells, bad shared-string and style indexes, duplicate, case-variant and
//! overlapping zip entries, XML entities). Run from `fuzz/`:
//! `cargo run --example seeds`.
use std::io::{Cursor, Write};
use std::path::Path;
use zip::write::SimpleFileOptions;

const CONTENT_TYPES: &str = r#"<?xml version="1.0" encoding="UTF-8" standalone="yes"?>
<Types xmlns="http://schemas.openxmlformats.org/package/2006/content-types"><Default Extension="rels" ContentType="application/vnd.openxmlformats-package.relationships+xml"/><Default Extension="xml" ContentType="application/xml"/><Override PartName="/xl/workbook.xml" ContentType="application/vnd.openxmlformats-officedocument.spreadsheetml.sheet.main+xml"/><Override PartName="/xl/worksheets/sheet1.xml" ContentType="application/vnd.openxmlformats-officedocument.spreadsheetml.worksheet+xml"/></Types>"#;
const ROOT_RELS: &str = r#"<?xml version="1.0" encoding="UTF-8" standalone="yes"?>
<Relationships xmlns="http://schemas.openxmlformats.org/package/2006/relationships"><Relationship Id="rId1" Type="http://schemas.openxmlformats.org/officeDocument/2006/relationships/officeDocument" Target="xl/workbook.xml"/></Relationships>"#;
const WORKBOOK_RELS: &str = r#"<?xml version="1.0" encoding="UTF-8" standalone="yes"?>
<Relationships xmlns="http://schemas.openxmlformats.org/package/2006/relationships"><Relationship Id="rId1" Type="http://schemas.openxmlformats.org/officeDocument/2006/relationships/worksheet" Target="worksheets/sheet1.xml"/><Relationship Id="rId2" Type="http://schemas.openxmlformats.org/officeDocument/2006/relationships/sharedStrings" Target="sharedStrings.xml"/><Relationship Id="rId3" Type="http://schemas.openxmlformats.org/officeDocument/2006/relationships/styles" Target="styles.xml"/></Relationships>"#;
const STYLES: &str = r#"<?xml version="1.0" encoding="UTF-8" standalone="yes"?>
<styleSheet xmlns="http://schemas.openxmlformats.org/spreadsheetml/2006/main"><numFmts count="1"><numFmt numFmtId="164" formatCode="0.0%"/></numFmts><cellXfs count="2"><xf numFmtId="0"/><xf numFmtId="164" applyNumberFormat="1"/></cellXfs></styleSheet>"#;
const STRINGS: &str = r#"<?xml version="1.0" encoding="UTF-8" standalone="yes"?>
<sst xmlns="http://schemas.openxmlformats.org/spreadsheetml/2006/main" count="6" uniqueCount="6"><si><t>case</t></si><si><t>solver</t></si><si><t>n</t></si><si><t>tf_T</t></si><si><t>a</t></si><si><t>parachute.linear</t></si></sst>"#;

fn workbook_xml(sheet_name: &str) -> String {
    format!(
        r#"<?xml version="1.0" encoding="UTF-8" standalone="yes"?>
<workbook xmlns="http://schemas.openxmlformats.org/spreadsheetml/2006/main" xmlns:r="http://schemas.openxmlformats.org/officeDocument/2006/relationships"><sheets><sheet name="{sheet_name}" sheetId="1" r:id="rId1"/></sheets></workbook>"#
    )
}

/// A worksheet part holding `rows` (already `<row>` elements).
fn sheet_xml(rows: &str) -> String {
    format!(
        r#"<?xml version="1.0" encoding="UTF-8" standalone="yes"?>
<worksheet xmlns="http://schemas.openxmlformats.org/spreadsheetml/2006/main"><sheetData>{rows}</sheetData></worksheet>"#
    )
}

/// The valid matrix (header and one case), shared strings 0..=5.
const ROWS: &str = r#"<row r="1"><c r="A1" t="s"><v>0</v></c><c r="B1" t="s"><v>1</v></c><c r="C1" t="s"><v>2</v></c><c r="D1" t="s"><v>3</v></c></row><row r="2"><c r="A2" t="s"><v>4</v></c><c r="B2" t="s"><v>5</v></c><c r="C2"><v>2</v></c><c r="D2"><v>0.5</v></c></row>"#;

/// The parts of a valid package, with the given sheet part.
fn parts(sheet: &str) -> Vec<(String, Vec<u8>)> {
    vec![
        ("[Content_Types].xml".into(), CONTENT_TYPES.into()),
        ("_rels/.rels".into(), ROOT_RELS.into()),
        ("xl/workbook.xml".into(), workbook_xml("M").into_bytes()),
        ("xl/_rels/workbook.xml.rels".into(), WORKBOOK_RELS.into()),
        ("xl/sharedStrings.xml".into(), STRINGS.into()),
        ("xl/styles.xml".into(), STYLES.into()),
        ("xl/worksheets/sheet1.xml".into(), sheet.as_bytes().to_vec()),
    ]
}

fn zip_of(parts: &[(String, Vec<u8>)]) -> Vec<u8> {
    let mut w = zip::ZipWriter::new(Cursor::new(Vec::new()));
    for (name, data) in parts {
        let opts = SimpleFileOptions::default()
            .compression_method(zip::CompressionMethod::Deflated)
            .compression_level(Some(9));
        w.start_file(name.as_str(), opts).unwrap();
        w.write_all(data).unwrap();
    }
    w.finish().unwrap().into_inner()
}

/// Rename every occurrence of the (same-length) entry name `from` to `to`
/// in local and central headers: two entries of one name.
fn rename(bytes: &mut [u8], from: &str, to: &str) {
    assert_eq!(from.len(), to.len());
    let (f, t) = (from.as_bytes(), to.as_bytes());
    let mut i = 0;
    while i + f.len() <= bytes.len() {
        if &bytes[i..i + f.len()] == f {
            bytes[i..i + f.len()].copy_from_slice(t);
            i += f.len();
        } else {
            i += 1;
        }
    }
}

/// Central directory records: (offset of the record, local header offset).
fn central_records(bytes: &[u8]) -> Vec<(usize, u32)> {
    let le32 = |i: usize| u32::from_le_bytes(bytes[i..i + 4].try_into().unwrap());
    let le16 = |i: usize| u16::from_le_bytes(bytes[i..i + 2].try_into().unwrap()) as usize;
    let eocd = (0..=bytes.len() - 22)
        .rev()
        .find(|&i| le32(i) == 0x0605_4b50)
        .unwrap();
    let mut at = le32(eocd + 16) as usize;
    let mut out = Vec::new();
    while le32(at) == 0x0201_4b50 {
        out.push((at, le32(at + 42)));
        at += 46 + le16(at + 28) + le16(at + 30) + le16(at + 32);
    }
    out
}

fn xlsx_seeds(dir: &Path) {
    let valid = sheet_xml(ROWS);
    let mut seeds: Vec<(&str, Vec<u8>)> = vec![("valid.xlsx", zip_of(&parts(&valid)))];

    // rust_xlsxwriter's output: the shape Excel writes.
    let mut book = rust_xlsxwriter::Workbook::new();
    let ws = book.add_worksheet().set_name("Fig 2").unwrap();
    for (c, h) in ["case", "solver", "n", "tf_T [-]"].iter().enumerate() {
        ws.write_string(0, c as u16, *h).unwrap();
    }
    for r in 1..4u32 {
        ws.write_string(r, 0, format!("c{r}")).unwrap();
        ws.write_string(r, 1, "parachute.linear").unwrap();
        ws.write_number(r, 2, r as f64).unwrap();
        ws.write_number(r, 3, 0.25 * r as f64).unwrap();
    }
    seeds.push(("xlsxwriter.xlsx", book.save_to_buffer().unwrap()));

    // One inline-string cell that inflates to 4 MB.
    let big = "A".repeat(4 << 20);
    let bomb = sheet_xml(&format!(
        r#"<row r="1"><c r="A1" t="inlineStr"><is><t>{big}</t></is></c></row>"#
    ));
    seeds.push(("bomb-cell.xlsx", zip_of(&parts(&bomb))));
    // A shared string that inflates to 4 MB.
    let mut p = parts(&valid);
    p[4].1 = format!(r#"<sst><si><t>case</t></si><si><t>{big}</t></si></sst>"#).into_bytes();
    seeds.push(("bomb-string.xlsx", zip_of(&p)));
    // 4 MB of empty rows.
    let rows = r#"<row r="1"/>"#.repeat(300_000);
    seeds.push(("bomb-rows.xlsx", zip_of(&parts(&sheet_xml(&rows)))));

    let far = |r: &str| sheet_xml(&format!(r#"{ROWS}<row><c r="{r}"><v>1</v></c></row>"#));
    seeds.push(("far-CU1000000.xlsx", zip_of(&parts(&far("CU1000000")))));
    seeds.push(("far-XFD1048576.xlsx", zip_of(&parts(&far("XFD1048576")))));
    seeds.push(("far-beyond.xlsx", zip_of(&parts(&far("ZZZZZ99999999999")))));
    let row_num = sheet_xml(r#"<row r="4294967296"><c><v>1</v></c></row>"#);
    seeds.push(("far-row.xlsx", zip_of(&parts(&row_num))));

    for (name, v) in [
        ("sst-negative.xlsx", "-1"),
        ("sst-huge.xlsx", "99999999999999999999"),
        ("sst-past-end.xlsx", "6"),
        ("sst-empty.xlsx", " "),
        ("sst-float.xlsx", "1.5"),
    ] {
        let rows = ROWS.replace(
            r#"<c r="A2" t="s"><v>4</v>"#,
            &format!(r#"<c r="A2" t="s"><v>{v}</v>"#),
        );
        seeds.push((name, zip_of(&parts(&sheet_xml(&rows)))));
    }
    let styled = ROWS.replace(r#"<c r="C2">"#, r#"<c r="C2" s="999">"#);
    seeds.push(("style-past-end.xlsx", zip_of(&parts(&sheet_xml(&styled)))));
    let styled = ROWS.replace(r#"<c r="C2">"#, r#"<c r="C2" s="-1">"#);
    seeds.push(("style-negative.xlsx", zip_of(&parts(&sheet_xml(&styled)))));
    let percent = ROWS.replace(r#"<c r="D2">"#, r#"<c r="D2" s="1">"#);
    seeds.push(("style-percent.xlsx", zip_of(&parts(&sheet_xml(&percent)))));

    // Two entries named xl/worksheets/sheet1.xml (the second one hostile).
    let mut p = parts(&valid);
    p.push((
        "xl/worksheets/sheetX.xml".into(),
        far("CU1000000").into_bytes(),
    ));
    let mut dup = zip_of(&p);
    rename(
        &mut dup,
        "xl/worksheets/sheetX.xml",
        "xl/worksheets/sheet1.xml",
    );
    seeds.push(("duplicate-entry.xlsx", dup));
    // Entry names that differ from the relationship targets in case and slash.
    let mut p = parts(&valid);
    p[6].0 = "XL\\Worksheets\\Sheet1.XML".into();
    p[4].0 = "xl/SHAREDSTRINGS.xml".into();
    seeds.push(("case-variant.xlsx", zip_of(&p)));
    // Both a lower- and an upper-case sheet part.
    let mut p = parts(&valid);
    p.push((
        "XL/WORKSHEETS/SHEET1.XML".into(),
        far("XFD1048576").into_bytes(),
    ));
    seeds.push(("case-duplicate.xlsx", zip_of(&p)));
    // Every central record pointing at the first local header.
    let mut overlap = zip_of(&parts(&valid));
    let records = central_records(&overlap);
    let first = records[0].1.to_le_bytes();
    for &(at, _) in &records[1..] {
        overlap[at + 42..at + 46].copy_from_slice(&first);
    }
    seeds.push(("overlapping-entries.xlsx", overlap));
    // The sheet part pointing at the shared strings' data.
    let mut overlap = zip_of(&parts(&valid));
    let records = central_records(&overlap);
    let strings = records[4].1.to_le_bytes();
    overlap[records[6].0 + 42..records[6].0 + 46].copy_from_slice(&strings);
    seeds.push(("overlapping-sheet.xlsx", overlap));

    // XML entity tricks.
    let laughs = r#"<!DOCTYPE lolz [<!ENTITY lol "lol"><!ENTITY lol2 "&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;"><!ENTITY lol3 "&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;"><!ENTITY lol4 "&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;"><!ENTITY lol5 "&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;"><!ENTITY lol6 "&lol5;&lol5;&lol5;&lol5;&lol5;&lol5;&lol5;&lol5;&lol5;&lol5;"><!ENTITY lol7 "&lol6;&lol6;&lol6;&lol6;&lol6;&lol6;&lol6;&lol6;&lol6;&lol6;"><!ENTITY lol8 "&lol7;&lol7;&lol7;&lol7;&lol7;&lol7;&lol7;&lol7;&lol7;&lol7;"><!ENTITY lol9 "&lol8;&lol8;&lol8;&lol8;&lol8;&lol8;&lol8;&lol8;&lol8;&lol8;">]>"#;
    let with_doctype = |xml: &str, dtd: &str| xml.replacen("?>\n", &format!("?>\n{dtd}"), 1);
    let mut p = parts(&sheet_xml(&ROWS.replace(
        r#"<c r="C2"><v>2</v>"#,
        r#"<c r="C2" t="inlineStr"><is><t>&lol9;</t></is>"#,
    )));
    p[6].1 = with_doctype(std::str::from_utf8(&p[6].1).unwrap(), laughs).into_bytes();
    seeds.push(("billion-laughs-sheet.xlsx", zip_of(&p)));
    let mut p = parts(&valid);
    p[4].1 = with_doctype(&STRINGS.replace("<t>a</t>", "<t>&lol9;</t>"), laughs).into_bytes();
    seeds.push(("billion-laughs-strings.xlsx", zip_of(&p)));
    let external = r#"<!DOCTYPE x [<!ENTITY xxe SYSTEM "file:///etc/passwd">]>"#;
    let mut p = parts(&valid);
    p[4].1 = with_doctype(&STRINGS.replace("<t>a</t>", "<t>&xxe;</t>"), external).into_bytes();
    seeds.push(("external-entity.xlsx", zip_of(&p)));
    let mut p = parts(&valid);
    p[4].1 = STRINGS
        .replace(
            "<t>a</t>",
            "<t>&#0;&#x1b;&#xD800;&#99999999;&bogus;&amp</t>",
        )
        .into_bytes();
    seeds.push(("bad-references.xlsx", zip_of(&p)));
    // A sheet name with terminal escapes and a newline.
    let mut p = parts(&valid);
    p[2].1 = workbook_xml("&#x1b;]0;pwned&#x7;&#x1b;[2J&#xA;x\u{9b}1m").into_bytes();
    seeds.push(("control-sheet-name.xlsx", zip_of(&p)));
    // Truncated and empty packages.
    let v = zip_of(&parts(&valid));
    seeds.push(("truncated.xlsx", v[..v.len() / 2].to_vec()));
    seeds.push(("empty.xlsx", Vec::new()));
    write_all(dir, &seeds);
}

fn ods_content(table: &str) -> String {
    format!(
        r#"<?xml version="1.0" encoding="UTF-8"?>
<office:document-content xmlns:office="urn:oasis:names:tc:opendocument:xmlns:office:1.0" xmlns:table="urn:oasis:names:tc:opendocument:xmlns:table:1.0" xmlns:text="urn:oasis:names:tc:opendocument:xmlns:text:1.0" office:version="1.2"><office:body><office:spreadsheet>{table}</office:spreadsheet></office:body></office:document-content>"#
    )
}

fn ods_row(cells: &[&str]) -> String {
    let cells: String = cells
        .iter()
        .map(|c| match c.parse::<f64>() {
            Ok(_) => format!(
                r#"<table:table-cell office:value-type="float" office:value="{c}"><text:p>{c}</text:p></table:table-cell>"#
            ),
            Err(_) => format!(
                r#"<table:table-cell office:value-type="string"><text:p>{c}</text:p></table:table-cell>"#
            ),
        })
        .collect();
    format!("<table:table-row>{cells}</table:table-row>")
}

fn ods_table(name: &str, extra: &str) -> String {
    format!(
        r#"<table:table table:name="{name}">{}{}{extra}</table:table>"#,
        ods_row(&["case", "solver", "n", "tf_T"]),
        ods_row(&["a", "parachute.linear", "2", "0.5"])
    )
}

fn ods_of(content: &str) -> Vec<u8> {
    let mut w = zip::ZipWriter::new(Cursor::new(Vec::new()));
    let stored = SimpleFileOptions::default().compression_method(zip::CompressionMethod::Stored);
    let deflated = SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .compression_level(Some(9));
    w.start_file("mimetype", stored).unwrap();
    w.write_all(b"application/vnd.oasis.opendocument.spreadsheet")
        .unwrap();
    w.start_file("META-INF/manifest.xml", deflated).unwrap();
    w.write_all(br#"<?xml version="1.0" encoding="UTF-8"?>
<manifest:manifest xmlns:manifest="urn:oasis:names:tc:opendocument:xmlns:manifest:1.0" manifest:version="1.2"><manifest:file-entry manifest:full-path="/" manifest:media-type="application/vnd.oasis.opendocument.spreadsheet"/><manifest:file-entry manifest:full-path="content.xml" manifest:media-type="text/xml"/></manifest:manifest>"#).unwrap();
    w.start_file("content.xml", deflated).unwrap();
    w.write_all(content.as_bytes()).unwrap();
    w.finish().unwrap().into_inner()
}

fn ods_seeds(dir: &Path, fixtures: &Path) {
    let mut seeds: Vec<(&str, Vec<u8>)> =
        vec![("valid.ods", ods_of(&ods_content(&ods_table("M", ""))))];
    for f in ["libreoffice.ods", "hidden.ods", "merged.ods"] {
        seeds.push((f, std::fs::read(fixtures.join(f)).unwrap()));
    }
    let rows_repeated = r#"<table:table-row table:number-rows-repeated="1000000"><table:table-cell office:value-type="float" office:value="1"/></table:table-row>"#;
    seeds.push((
        "rows-repeated.ods",
        ods_of(&ods_content(&ods_table("M", rows_repeated))),
    ));
    let cols_repeated = r#"<table:table-row><table:table-cell table:number-columns-repeated="16384" office:value-type="float" office:value="1"/></table:table-row>"#;
    seeds.push((
        "columns-repeated.ods",
        ods_of(&ods_content(&ods_table("M", cols_repeated))),
    ));
    let both = r#"<table:table-row table:number-rows-repeated="1048576"><table:table-cell table:number-columns-repeated="16384" office:value-type="string"><text:p>x</text:p></table:table-cell></table:table-row>"#;
    seeds.push((
        "rows-columns-repeated.ods",
        ods_of(&ods_content(&ods_table("M", both))),
    ));
    let huge = r#"<table:table-row table:number-rows-repeated="99999999999999999999"><table:table-cell/></table:table-row>"#;
    seeds.push((
        "repeat-overflow.ods",
        ods_of(&ods_content(&ods_table("M", huge))),
    ));
    let spaces = r#"<table:table-row><table:table-cell office:value-type="string"><text:p>a<text:s text:c="100000000"/>b</text:p></table:table-cell></table:table-row>"#;
    seeds.push((
        "text-s-repeated.ods",
        ods_of(&ods_content(&ods_table("M", spaces))),
    ));
    let big = "A".repeat(4 << 20);
    let bomb = format!(
        r#"<table:table-row><table:table-cell office:value-type="string"><text:p>{big}</text:p></table:table-cell></table:table-row>"#
    );
    seeds.push((
        "bomb-cell.ods",
        ods_of(&ods_content(&ods_table("M", &bomb))),
    ));
    let merged = r#"<table:table-row><table:table-cell table:number-columns-spanned="1000000" table:number-rows-spanned="1000000"/></table:table-row>"#;
    seeds.push(("spanned.ods", ods_of(&ods_content(&ods_table("M", merged)))));
    let laughs = r#"<!DOCTYPE lolz [<!ENTITY lol "lol"><!ENTITY lol2 "&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;"><!ENTITY lol3 "&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;"><!ENTITY lol4 "&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;"><!ENTITY lol5 "&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;"><!ENTITY lol6 "&lol5;&lol5;&lol5;&lol5;&lol5;&lol5;&lol5;&lol5;&lol5;&lol5;"><!ENTITY lol7 "&lol6;&lol6;&lol6;&lol6;&lol6;&lol6;&lol6;&lol6;&lol6;&lol6;"><!ENTITY lol8 "&lol7;&lol7;&lol7;&lol7;&lol7;&lol7;&lol7;&lol7;&lol7;&lol7;"><!ENTITY lol9 "&lol8;&lol8;&lol8;&lol8;&lol8;&lol8;&lol8;&lol8;&lol8;&lol8;">]>"#;
    let content = ods_content(&ods_table("M", &ods_row(&["&lol9;"]))).replacen(
        "?>\n",
        &format!("?>\n{laughs}"),
        1,
    );
    seeds.push(("billion-laughs.ods", ods_of(&content)));
    let name = "&#x1b;]0;pwned&#x7;&#x1b;[2J&#xA;x\u{9b}1m";
    seeds.push((
        "control-sheet-name.ods",
        ods_of(&ods_content(&ods_table(name, ""))),
    ));
    let two = format!("{}{}", ods_table("M", ""), ods_table("M", ""));
    seeds.push(("duplicate-sheet-names.ods", ods_of(&ods_content(&two))));
    let v = ods_of(&ods_content(&ods_table("M", "")));
    seeds.push(("truncated.ods", v[..v.len() / 2].to_vec()));
    write_all(dir, &seeds);
}

fn xls_seeds(dir: &Path, fixtures: &Path) {
    let mut seeds: Vec<(String, Vec<u8>)> = Vec::new();
    for f in [
        "libreoffice.xls",
        "hidden.xls",
        "merged.xls",
        "date.xls",
        "div0.xls",
    ] {
        let bytes = std::fs::read(fixtures.join(f)).unwrap();
        if f == "libreoffice.xls" {
            // Cut short inside the stream, and cut at the header.
            seeds.push((
                "truncated.xls".into(),
                bytes[..bytes.len() * 3 / 4].to_vec(),
            ));
            seeds.push(("header-only.xls".into(), bytes[..512].to_vec()));
            // Every 4-byte little-endian 1..=16 after the header made huge
            // (counts, sizes, sector numbers): one seed per region.
            for (k, region) in [(0, 512..1024), (1, 1024..2048), (2, 2048..bytes.len())] {
                let mut b = bytes.clone();
                for i in region.step_by(2) {
                    if i + 4 <= b.len()
                        && (1..=16).contains(&u32::from_le_bytes(b[i..i + 4].try_into().unwrap()))
                    {
                        b[i..i + 4].copy_from_slice(&0x7fff_fff0u32.to_le_bytes());
                    }
                }
                seeds.push((format!("huge-counts-{k}.xls"), b));
            }
        }
        seeds.push((f.to_string(), bytes));
    }
    let seeds: Vec<(&str, Vec<u8>)> = seeds.iter().map(|(n, b)| (n.as_str(), b.clone())).collect();
    write_all(dir, &seeds);
}

fn write_all(dir: &Path, seeds: &[(&str, Vec<u8>)]) {
    std::fs::create_dir_all(dir).unwrap();
    for (name, bytes) in seeds {
        assert!(bytes.len() < 100_000, "{name} is {} bytes", bytes.len());
        std::fs::write(dir.join(name), bytes).unwrap();
    }
}

fn main() {
    let fuzz = Path::new(env!("CARGO_MANIFEST_DIR"));
    let fixtures = fuzz.join("../tests/workbooks");
    xlsx_seeds(&fuzz.join("seeds/workbook_xlsx"));
    ods_seeds(&fuzz.join("seeds/workbook_ods"), &fixtures);
    xls_seeds(&fuzz.join("seeds/workbook_xls"), &fixtures);
}
