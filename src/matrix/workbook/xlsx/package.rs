//! The parts of an .xlsx/.xlsm package (ECMA-376 Part 2, Open Packaging
//! Conventions: a zip archive of parts linked by relationship parts, §9):
//! `_rels/.rels` names the workbook part (the `officeDocument`
//! relationship), the workbook (Part 1 §18.2.27 `workbook`, §18.2.19
//! `sheet`) lists the sheets in order, and the workbook's relationships
//! give each sheet's part and type. Parts are looked up as calamine does
//! (ASCII case and `\` or `/` do not matter), paths joined as calamine does.

use super::Decline;
use super::xml::{self, next_tag};
use std::collections::HashMap;
use std::io::{Cursor, Read};

pub type Zip<'b> = zip::ZipArchive<Cursor<&'b [u8]>>;

/// One sheet of the workbook, in workbook order.
#[derive(Debug)]
pub struct SheetPart {
    pub name: String,
    /// The part path inside the package.
    pub path: String,
    /// A worksheet (not a chart, dialog or macro sheet).
    pub worksheet: bool,
    /// `state="hidden"` or `"veryHidden"`.
    pub hidden: bool,
}

/// The package's workbook: its sheets, its folder (`xl/`) and date system.
#[derive(Debug)]
pub struct Workbook {
    pub sheets: Vec<SheetPart>,
    /// The folder of the workbook part, with its `/` (`xl/`).
    pub folder: String,
    /// `workbookPr date1904` (§18.2.28): serial dates count from 1904.
    pub is_1904: bool,
}

/// The lookup name of a part: ASCII lowercase, `/` separators.
fn normal(name: &[u8]) -> Vec<u8> {
    name.iter()
        .map(|&b| {
            if b == b'\\' {
                b'/'
            } else {
                b.to_ascii_lowercase()
            }
        })
        .collect()
}

/// The zip entry of part `path` (`None`: no such part).
pub fn index_of(zip: &Zip, path: &str) -> Option<usize> {
    zip.index_for_name(path).or_else(|| {
        let want = normal(path.as_bytes());
        zip.file_names_raw().position(|n| normal(n) == want)
    })
}

/// The largest small part read whole (relationships, the workbook part,
/// the styles): a workbook's styles are kilobytes; a larger part declines,
/// and the calamine path then checks it against the inflate limits.
const SMALL_PART: u64 = 64 << 20;

/// The whole of a (small) part, `None` when the package has none.
pub fn read_part(zip: &mut Zip, path: &str) -> Result<Option<Vec<u8>>, Decline> {
    let Some(i) = index_of(zip, path) else {
        return Ok(None);
    };
    let f = zip.by_index(i).map_err(|_| Decline)?;
    let mut out = Vec::new();
    f.take(SMALL_PART + 1)
        .read_to_end(&mut out)
        .map_err(|_| Decline)?;
    if out.len() as u64 > SMALL_PART {
        return Err(Decline);
    }
    Ok(Some(out))
}

fn decoded(raw: &[u8]) -> Result<String, Decline> {
    let mut s = String::new();
    xml::decode(raw, &mut s)?;
    Ok(s)
}

/// Read the package relationships, the workbook and its relationships.
pub fn workbook(zip: &mut Zip) -> Result<Workbook, Decline> {
    let rels = read_part(zip, "_rels/.rels")?.ok_or(Decline)?;
    let mut target = None;
    let mut pos = 0;
    while let Some(t) = next_tag(&rels, &mut pos)? {
        if !t.end && t.local == b"Relationship" {
            let typ = xml::attr(t.attrs, b"Type")?.unwrap_or_default();
            if typ.ends_with(b"/relationships/officeDocument")
                && let Some(to) = xml::attr(t.attrs, b"Target")?
            {
                target = Some(decoded(to)?);
            }
        }
    }
    let target = target.ok_or(Decline)?;
    let (dir, name) = match target.rfind('/') {
        Some(i) => target.split_at(i + 1),
        None => ("", target.as_str()),
    };
    let folder = dir.strip_prefix('/').unwrap_or(dir).to_string();
    let name = if name.is_empty() {
        "workbook.xml"
    } else {
        name
    };

    let rels_path = format!("{folder}_rels/{name}.rels");
    let rels = read_part(zip, &rels_path)?.ok_or(Decline)?;
    let mut by_id: HashMap<Vec<u8>, (Vec<u8>, Vec<u8>)> = HashMap::new();
    let mut pos = 0;
    while let Some(t) = next_tag(&rels, &mut pos)? {
        if !t.end
            && t.local == b"Relationship"
            && let Some(id) = xml::attr(t.attrs, b"Id")?
        {
            let target = xml::attr(t.attrs, b"Target")?.unwrap_or_default();
            let typ = xml::attr(t.attrs, b"Type")?.unwrap_or_default();
            by_id.insert(id.to_vec(), (target.to_vec(), typ.to_vec()));
        }
    }

    let wb = read_part(zip, &format!("{folder}{name}"))?.ok_or(Decline)?;
    let mut book = Workbook {
        sheets: Vec::new(),
        folder: folder.clone(),
        is_1904: false,
    };
    let mut pos = 0;
    while let Some(t) = next_tag(&wb, &mut pos)? {
        if t.end {
            continue;
        }
        match t.local {
            b"sheet" => book.sheets.push(sheet(t.attrs, &by_id, &folder)?),
            b"workbookPr" => {
                if let Some(v) = xml::attr(t.attrs, b"date1904")? {
                    book.is_1904 = v == b"1" || v == b"true";
                }
            }
            _ => {}
        }
    }
    Ok(book)
}

/// A `sheet` element: its name, state and relationship.
fn sheet(
    attrs: &[u8],
    rels: &HashMap<Vec<u8>, (Vec<u8>, Vec<u8>)>,
    folder: &str,
) -> Result<SheetPart, Decline> {
    let (mut name, mut hidden, mut id): (String, bool, &[u8]) = (String::new(), false, b"");
    let mut it = xml::Attrs { rest: attrs };
    while let Some((k, v)) = it.next_attr()? {
        match k {
            b"name" => name = decoded(v)?,
            b"state" => {
                hidden = match v {
                    b"visible" => false,
                    b"hidden" | b"veryHidden" => true,
                    _ => return Err(Decline),
                }
            }
            k if k == b"id" || k.ends_with(b":id") => id = v,
            _ => {}
        }
    }
    let (target, typ) = rels.get(id).ok_or(Decline)?;
    let target = std::str::from_utf8(target).map_err(|_| Decline)?;
    let path = match target.strip_prefix('/') {
        Some(abs) => abs.to_string(),
        None => format!("{folder}{target}"),
    };
    let worksheet = match typ.rsplit(|&b| b == b'/').next() {
        Some(b"worksheet") => true,
        Some(b"chartsheet" | b"dialogsheet" | b"xlMacrosheet" | b"xlIntlMacrosheet") => false,
        _ => return Err(Decline),
    };
    Ok(SheetPart {
        name,
        path,
        worksheet,
        hidden,
    })
}
