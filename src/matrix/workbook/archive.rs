//! The zip container of .xlsx, .xlsm and .ods workbooks, checked before any
//! reader trusts it (PKWARE APPNOTE 6.3.10: §4.3.12 central directory
//! header, §4.3.7 local file header, §4.3.14–16 the end of central directory
//! records, §4.5.3 the Zip64 extra field).
//!
//! A hostile package can claim anything, so nothing here takes a size on
//! trust; it does what hardened zip readers do (libarchive, the `zip`
//! crate's hardened users, Go's `archive/zip` with its `zipinsecurename`):
//!
//! * **One entry per name.** Two entries with one name (or names that differ
//!   only in ASCII case or `\`/`/`, which the workbook readers treat as one)
//!   are refused: a reader would silently take one of them, and which one
//!   differs between readers. The `zip` crate keeps only the last of a name,
//!   so the central directory is walked here, record by record.
//! * **No shared data.** Entries whose data overlap (the "many entries, one
//!   stream" bomb: 40 entries pointing at one 256 MiB stream) are refused.
//! * **Bounded inflation.** Each entry's inflated size is limited
//!   ([`Limits::max_part_bytes`]) and so is the whole workbook's
//!   ([`Limits::max_inflated_bytes`]): checked from the declared sizes first,
//!   then counted while inflating ([`Budget`], [`Limited`]), never after, so
//!   a size that lies is caught at the limit, in bounded memory.

use crate::matrix::Limits;
use crate::matrix::error::{FileError, quote};
use std::cell::Cell;
use std::io::{self, Read};
use std::path::Path;

/// Entries a workbook package may have: an .xlsx has a few dozen parts
/// (a sheet, a drawing, a relationship part each); ten thousand is far
/// beyond any workbook, and keeps the walk of a hostile directory short.
pub const MAX_ENTRIES: usize = 10_000;

/// Signatures (APPNOTE §4.3.7, §4.3.12, §4.3.16, §4.3.14, §4.3.15).
const LOCAL: u32 = 0x0403_4b50;
const CENTRAL: u32 = 0x0201_4b50;
const END: u32 = 0x0605_4b50;
const END64: u32 = 0x0606_4b50;
const LOCATOR64: u32 = 0x0706_4b50;

/// One entry as the central directory declares it.
#[derive(Debug, Clone)]
struct Entry {
    name: String,
    /// Offset of its local header.
    local: u64,
    compressed: u64,
    /// Declared inflated size.
    size: u64,
}

/// Little-endian integers at a byte offset (`None` past the end), as zip
/// and BIFF records store them.
pub(super) fn u16_at(b: &[u8], at: usize) -> Option<u16> {
    Some(u16::from_le_bytes(b.get(at..at + 2)?.try_into().ok()?))
}
pub(super) fn u32_at(b: &[u8], at: usize) -> Option<u32> {
    Some(u32::from_le_bytes(b.get(at..at + 4)?.try_into().ok()?))
}
fn u64_at(b: &[u8], at: usize) -> Option<u64> {
    Some(u64::from_le_bytes(b.get(at..at + 8)?.try_into().ok()?))
}

/// The name a workbook reader looks a part up by: ASCII lowercase, `/`
/// separators, no leading `/` (as calamine and [`super::xlsx`] do).
fn lookup_name(name: &str) -> String {
    let n: String = name
        .chars()
        .map(|c| {
            if c == '\\' {
                '/'
            } else {
                c.to_ascii_lowercase()
            }
        })
        .collect();
    n.trim_start_matches('/').to_string()
}

/// The error for a package that breaks a rule of this module.
fn refused(path: &Path, message: String) -> FileError {
    FileError::new(path, message).help(
        "the package is not one a spreadsheet program writes (it may be crafted): open the workbook in Excel or LibreOffice and save it again, or export each sheet as CSV UTF-8",
    )
}

/// The central directory's entries; `None` when `bytes` is not a zip at
/// all (the readers then say what it is not).
fn entries(path: &Path, bytes: &[u8]) -> Result<Option<Vec<Entry>>, FileError> {
    // The end record is the last 22 bytes but for a comment of ≤ 65,535.
    let Some(last) = bytes.len().checked_sub(22) else {
        return Ok(None);
    };
    let first = last.saturating_sub(65_535);
    let Some(end) = (first..=last)
        .rev()
        .find(|&i| u32_at(bytes, i) == Some(END))
    else {
        return Ok(None);
    };
    let truncated = || refused(path, "the zip's central directory is cut short".into());
    let mut count = u64::from(u16_at(bytes, end + 10).ok_or_else(truncated)?);
    let mut offset = u64::from(u32_at(bytes, end + 16).ok_or_else(truncated)?);
    if (count == 0xFFFF || offset == 0xFFFF_FFFF)
        && end >= 20
        && u32_at(bytes, end - 20) == Some(LOCATOR64)
    {
        let at = u64_at(bytes, end - 20 + 8).ok_or_else(truncated)?;
        let at = usize::try_from(at).map_err(|_| truncated())?;
        if u32_at(bytes, at) != Some(END64) {
            return Err(truncated());
        }
        count = u64_at(bytes, at + 32).ok_or_else(truncated)?;
        offset = u64_at(bytes, at + 48).ok_or_else(truncated)?;
    }
    if count > MAX_ENTRIES as u64 {
        return Err(refused(
            path,
            format!(
                "the package declares {count} entries, over the limit of {MAX_ENTRIES} (a workbook has a few dozen parts)"
            ),
        ));
    }
    let mut at = usize::try_from(offset).map_err(|_| truncated())?;
    let mut out = Vec::with_capacity(count as usize);
    for _ in 0..count {
        if u32_at(bytes, at) != Some(CENTRAL) {
            return Err(truncated());
        }
        let mut compressed = u64::from(u32_at(bytes, at + 20).ok_or_else(truncated)?);
        let mut size = u64::from(u32_at(bytes, at + 24).ok_or_else(truncated)?);
        let name_len = usize::from(u16_at(bytes, at + 28).ok_or_else(truncated)?);
        let extra_len = usize::from(u16_at(bytes, at + 30).ok_or_else(truncated)?);
        let comment_len = usize::from(u16_at(bytes, at + 32).ok_or_else(truncated)?);
        let mut local = u64::from(u32_at(bytes, at + 42).ok_or_else(truncated)?);
        let name = bytes
            .get(at + 46..at + 46 + name_len)
            .ok_or_else(truncated)?;
        let extra = bytes
            .get(at + 46 + name_len..at + 46 + name_len + extra_len)
            .ok_or_else(truncated)?;
        // The Zip64 extra field holds, in this order, the sizes and the
        // offset whose 32-bit fields are all ones (§4.5.3).
        let mut e = 0;
        while e + 4 <= extra.len() {
            let id = u16_at(extra, e).unwrap_or(0);
            let len = usize::from(u16_at(extra, e + 2).unwrap_or(0));
            let body = extra.get(e + 4..e + 4 + len).unwrap_or(&[]);
            if id == 0x0001 {
                let mut k = 0;
                for field in [&mut size, &mut compressed, &mut local] {
                    if *field == 0xFFFF_FFFF {
                        *field = u64_at(body, k).ok_or_else(truncated)?;
                        k += 8;
                    }
                }
            }
            e += 4 + len;
        }
        out.push(Entry {
            name: String::from_utf8_lossy(name).into_owned(),
            local,
            compressed,
            size,
        });
        at += 46 + name_len + extra_len + comment_len;
    }
    Ok(Some(out))
}

/// Check the package before any reader inflates it: one entry per name, no
/// entries sharing data, declared sizes within the limits. A file that is
/// not a zip passes (the readers then say what is wrong with it).
pub fn check(path: &Path, bytes: &[u8], limits: &Limits) -> Result<(), FileError> {
    let Some(entries) = entries(path, bytes)? else {
        return Ok(());
    };
    // One entry per name, as the readers look names up.
    let mut names: Vec<(String, &str)> = entries
        .iter()
        .map(|e| (lookup_name(&e.name), e.name.as_str()))
        .collect();
    names.sort();
    for pair in names.windows(2) {
        if pair[0].0 == pair[1].0 {
            let message = if pair[0].1 == pair[1].1 {
                format!("the package has two entries named {}", quote(pair[0].1))
            } else {
                format!(
                    "the package has entries {} and {}, names that differ only in case or separators (readers take them for one part)",
                    quote(pair[0].1),
                    quote(pair[1].1)
                )
            };
            return Err(refused(path, message));
        }
    }
    // Each entry's local header and data lie apart from every other's.
    let mut spans = Vec::with_capacity(entries.len());
    let truncated = |e: &Entry| {
        refused(
            path,
            format!("the entry {} lies outside the file", quote(&e.name)),
        )
    };
    for e in &entries {
        let local = usize::try_from(e.local).map_err(|_| truncated(e))?;
        if u32_at(bytes, local) != Some(LOCAL) {
            return Err(truncated(e));
        }
        let name_len = u64::from(u16_at(bytes, local + 26).ok_or_else(|| truncated(e))?);
        let extra_len = u64::from(u16_at(bytes, local + 28).ok_or_else(|| truncated(e))?);
        let end = e
            .local
            .checked_add(30 + name_len + extra_len)
            .and_then(|d| d.checked_add(e.compressed))
            .filter(|&end| end <= bytes.len() as u64)
            .ok_or_else(|| truncated(e))?;
        spans.push((e.local, end, e.name.as_str()));
    }
    spans.sort();
    for pair in spans.windows(2) {
        if pair[1].0 < pair[0].1 {
            return Err(refused(
                path,
                format!(
                    "the entries {} and {} overlap: they share compressed data (a decompression-bomb pattern)",
                    quote(pair[0].2),
                    quote(pair[1].2)
                ),
            ));
        }
    }
    let mut total: u64 = 0;
    for e in &entries {
        if e.size > limits.max_part_bytes {
            return Err(Exceeded {
                part: e.name.clone(),
                limit: limits.max_part_bytes,
                whole: false,
            }
            .file_error(path));
        }
        total = total.saturating_add(e.size);
    }
    if total > limits.max_inflated_bytes {
        return Err(Exceeded {
            part: String::new(),
            limit: limits.max_inflated_bytes,
            whole: true,
        }
        .file_error(path));
    }
    Ok(())
}

/// Inflate every entry once, counting, before a reader that does its own
/// inflating (calamine) is given the package: any entry that inflates past
/// a limit (whatever its header says) is refused here, in bounded memory.
/// Other read errors (a bad checksum, encryption) are left to the reader,
/// which reports them as it always has.
pub fn inflate_all(path: &Path, bytes: &[u8], limits: &Limits) -> Result<(), FileError> {
    let Ok(mut zip) = zip::ZipArchive::new(io::Cursor::new(bytes)) else {
        return Ok(());
    };
    let budget = Budget::new(limits);
    let mut buf = vec![0u8; 1 << 16];
    for i in 0..zip.len() {
        let Ok(entry) = zip.by_index(i) else {
            continue;
        };
        let name = entry.name().map(|n| n.into_owned()).unwrap_or_default();
        let mut limited = budget.reader(entry, &name);
        loop {
            match limited.read(&mut buf) {
                Ok(0) => break,
                Ok(_) => {}
                Err(e) => match Exceeded::of(&e) {
                    Some(x) => return Err(x.clone().file_error(path)),
                    None => break,
                },
            }
        }
    }
    Ok(())
}

/// An entry inflated past a limit.
#[derive(Debug, Clone, PartialEq)]
pub struct Exceeded {
    pub part: String,
    pub limit: u64,
    /// The whole workbook's limit (else the part's).
    pub whole: bool,
}

impl std::fmt::Display for Exceeded {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.whole {
            write!(
                f,
                "the workbook inflates to more than {} bytes (--max-inflated-bytes)",
                self.limit
            )
        } else {
            write!(
                f,
                "the part {} inflates to more than {} bytes (--max-part-bytes)",
                quote(&self.part),
                self.limit
            )
        }
    }
}

impl std::error::Error for Exceeded {}

impl Exceeded {
    /// The limit error inside an I/O error from a [`Limited`] reader.
    pub fn of(e: &io::Error) -> Option<&Exceeded> {
        e.get_ref()?.downcast_ref::<Exceeded>()
    }

    pub fn file_error(self, path: &Path) -> FileError {
        let option = if self.whole {
            "--max-inflated-bytes"
        } else {
            "--max-part-bytes"
        };
        FileError::new(path, self.to_string()).help(format!(
            "a workbook this large (or a decompression bomb) is refused before it fills memory: raise {option} if the workbook is genuine, or split its sheets into several workbooks or CSV files"
        ))
    }
}

/// What a workbook may still inflate to, shared by all its parts' readers.
pub struct Budget {
    part: u64,
    whole: u64,
    used: Cell<u64>,
}

impl Budget {
    pub fn new(limits: &Limits) -> Self {
        Budget {
            part: limits.max_part_bytes,
            whole: limits.max_inflated_bytes,
            used: Cell::new(0),
        }
    }

    /// A reader of one part that fails once the part, or the workbook,
    /// inflates past its limit.
    pub fn reader<'b, R: Read>(&'b self, inner: R, name: &str) -> Limited<'b, R> {
        Limited {
            inner,
            name: name.to_string(),
            read: 0,
            budget: self,
        }
    }
}

/// One part's inflated bytes, counted as they are read.
pub struct Limited<'b, R> {
    inner: R,
    name: String,
    read: u64,
    budget: &'b Budget,
}

impl<R: Read> Read for Limited<'_, R> {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        let n = self.inner.read(buf)?;
        self.read += n as u64;
        let used = self.budget.used.get() + n as u64;
        self.budget.used.set(used);
        let exceeded = |whole: bool, limit: u64| {
            io::Error::other(Exceeded {
                part: self.name.clone(),
                limit,
                whole,
            })
        };
        if self.read > self.budget.part {
            return Err(exceeded(false, self.budget.part));
        }
        if used > self.budget.whole {
            return Err(exceeded(true, self.budget.whole));
        }
        Ok(n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Write;
    use zip::write::SimpleFileOptions;

    fn package(parts: &[(&str, &[u8])]) -> Vec<u8> {
        let mut out = zip::ZipWriter::new(io::Cursor::new(Vec::new()));
        for (name, data) in parts {
            out.start_file(*name, SimpleFileOptions::default()).unwrap();
            out.write_all(data).unwrap();
        }
        out.finish().unwrap().into_inner()
    }

    fn limits(part: u64, whole: u64) -> Limits {
        Limits {
            max_part_bytes: part,
            max_inflated_bytes: whole,
            ..Limits::default()
        }
    }

    #[test]
    fn a_plain_package_passes_and_a_non_zip_is_left_to_the_readers() {
        let p = package(&[("a.xml", b"<a/>"), ("b/c.xml", b"<c/>")]);
        let path = Path::new("book.xlsx");
        assert_eq!(check(path, &p, &Limits::default()), Ok(()));
        assert_eq!(inflate_all(path, &p, &Limits::default()), Ok(()));
        assert_eq!(check(path, b"not a zip", &Limits::default()), Ok(()));
        let e = entries(path, &p).unwrap().unwrap();
        assert_eq!(e.len(), 2);
        assert_eq!((e[0].name.as_str(), e[0].size), ("a.xml", 4));
    }

    /// Rename an entry in both its headers (same length, so offsets hold).
    fn rename(mut p: Vec<u8>, from: &str, to: &str) -> Vec<u8> {
        assert_eq!(from.len(), to.len());
        let f = memchr::memmem::find_iter(&p, from.as_bytes()).collect::<Vec<_>>();
        for at in f {
            p[at..at + to.len()].copy_from_slice(to.as_bytes());
        }
        p
    }

    #[test]
    fn duplicate_and_case_variant_names_are_refused() {
        let p = rename(
            package(&[("s1.xml", b"<a/>"), ("s2.xml", b"<b/>")]),
            "s2",
            "s1",
        );
        let e = check(Path::new("b.xlsx"), &p, &Limits::default()).unwrap_err();
        assert_eq!(e.message, "the package has two entries named `s1.xml`");
        let p = rename(
            package(&[("s1.xml", b"<a/>"), ("s2.xml", b"<b/>")]),
            "s2",
            "S1",
        );
        let e = check(Path::new("b.xlsx"), &p, &Limits::default()).unwrap_err();
        assert!(e.message.contains("`S1.xml` and `s1.xml`"), "{}", e.message);
        // zip's own reader sees one entry of the name: the walk here is what
        // finds the other.
        let p = rename(
            package(&[("s1.xml", b"<a/>"), ("s2.xml", b"<b/>")]),
            "s2",
            "s1",
        );
        assert_eq!(zip::ZipArchive::new(io::Cursor::new(&p)).unwrap().len(), 1);
    }

    #[test]
    fn entries_that_share_data_are_refused() {
        let mut p = package(&[("a.xml", &[b'x'; 2000]), ("b.xml", &[b'y'; 2000])]);
        // Point b's central record at a's local header.
        let cd = memchr::memmem::find_iter(&p, &CENTRAL.to_le_bytes())
            .nth(1)
            .unwrap();
        p[cd + 42..cd + 46].copy_from_slice(&0u32.to_le_bytes());
        let e = check(Path::new("b.xlsx"), &p, &Limits::default()).unwrap_err();
        assert!(e.message.contains("overlap"), "{}", e.message);
    }

    #[test]
    fn sizes_are_limited_as_declared_and_as_inflated() {
        let p = package(&[("a.xml", &[b'x'; 5000]), ("b.xml", &[b'y'; 5000])]);
        let path = Path::new("b.xlsx");
        assert_eq!(check(path, &p, &limits(5000, 10_000)), Ok(()));
        let e = check(path, &p, &limits(4999, 10_000)).unwrap_err();
        assert_eq!(
            e.message,
            "the part `a.xml` inflates to more than 4999 bytes (--max-part-bytes)"
        );
        let e = check(path, &p, &limits(5000, 9999)).unwrap_err();
        assert!(e.message.contains("--max-inflated-bytes"), "{}", e.message);
        // A header that understates the size: zip inflates about what it
        // declares (then fails its checksum), so the declared sizes checked
        // above bound what any reader is given.
        let mut lying = p.clone();
        for at in memchr::memmem::find_iter(&p, &5000u32.to_le_bytes()) {
            lying[at..at + 4].copy_from_slice(&10u32.to_le_bytes());
        }
        assert_eq!(check(path, &lying, &limits(4999, 10_000)), Ok(()));
        let mut zip = zip::ZipArchive::new(io::Cursor::new(&lying)).unwrap();
        let mut got = Vec::new();
        let read = zip.by_index(0).unwrap().read_to_end(&mut got);
        // (11 bytes are read of the 5,000: the declared 10 and one the
        // decoder had in hand.)
        assert!(read.is_err() && got.len() < 64, "{} bytes", got.len());
        // The count while inflating, on its own: one byte past the part's
        // limit, or the workbook's, is an error.
        let budget = Budget::new(&limits(4999, 10_000));
        let e = budget
            .reader(&[b'x'; 5000][..], "a.xml")
            .read_to_end(&mut Vec::new());
        let e = e.unwrap_err();
        assert_eq!(
            Exceeded::of(&e),
            Some(&Exceeded {
                part: "a.xml".into(),
                limit: 4999,
                whole: false
            })
        );
        let budget = Budget::new(&limits(5000, 9999));
        assert!(
            budget
                .reader(&[b'x'; 5000][..], "a")
                .read_to_end(&mut Vec::new())
                .is_ok()
        );
        let e = budget
            .reader(&[b'x'; 5000][..], "b")
            .read_to_end(&mut Vec::new())
            .unwrap_err();
        assert!(Exceeded::of(&e).is_some_and(|x| x.whole && x.limit == 9999));
        assert_eq!(inflate_all(path, &p, &limits(5000, 10_000)), Ok(()));
        let e = inflate_all(path, &p, &limits(5000, 9999)).unwrap_err();
        assert!(e.message.contains("--max-inflated-bytes"), "{}", e.message);
    }

    #[test]
    fn too_many_entries_are_refused_before_the_walk() {
        let mut p = package(&[("a.xml", b"<a/>")]);
        let end = p.len() - 22;
        p[end + 10..end + 12].copy_from_slice(&60_000u16.to_le_bytes());
        let e = check(Path::new("b.xlsx"), &p, &Limits::default()).unwrap_err();
        assert!(e.message.contains("60000 entries"), "{}", e.message);
    }
}
