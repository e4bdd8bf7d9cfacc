//! BIFF8 records and strings ([MS-XLS], Excel Binary File Format, §2.1.4
//! records, §2.5.293 `XLUnicodeRichExtendedString`, §2.5.294
//! `XLUnicodeString`) and the workbook globals a sheet's cells need: the
//! sheets (§2.4.28 `BoundSheet8`), the cell formats (§2.4.353 `XF`, §2.4.126
//! `Format`), the date system (§2.4.77 `DateMode`) and the shared strings
//! (§2.4.265 `SST`, continued in §2.4.58 `Continue` records).
//!
//! Every length and count is the file's claim: reading never goes past a
//! record, never allocates by a count, and a string cut short ends the
//! table where it is (a cell that refers past it is then an error at the
//! cell, never a blank).

use super::super::archive::{u16_at, u32_at};
use super::super::xlsx::styles::{self, Kind};

/// Record types ([MS-XLS] §2.3).
pub mod rt {
    pub const BOF: u16 = 0x0809;
    pub const EOF: u16 = 0x000A;
    pub const CONTINUE: u16 = 0x003C;
    pub const FILEPASS: u16 = 0x002F;
    pub const DATEMODE: u16 = 0x0022;
    pub const FORMAT: u16 = 0x041E;
    pub const BOUNDSHEET: u16 = 0x0085;
    pub const XF: u16 = 0x00E0;
    pub const SST: u16 = 0x00FC;
    pub const NUMBER: u16 = 0x0203;
    pub const RK: u16 = 0x027E;
    pub const LABELSST: u16 = 0x00FD;
    pub const LABEL: u16 = 0x0204;
    pub const RSTRING: u16 = 0x00D6;
    pub const BOOLERR: u16 = 0x0205;
    pub const FORMULA: u16 = 0x0006;
    pub const STRING: u16 = 0x0207;
    pub const MULRK: u16 = 0x00BD;
    pub const MERGECELLS: u16 = 0x00E5;
}

/// One record: its type and data.
#[derive(Clone, Copy)]
pub struct Record<'s> {
    pub typ: u16,
    pub data: &'s [u8],
}

/// The records of a stream from an offset, until one would run past its
/// end.
#[derive(Clone)]
pub struct Records<'s> {
    stream: &'s [u8],
    pos: usize,
}

impl<'s> Records<'s> {
    pub fn at(stream: &'s [u8], pos: usize) -> Self {
        Records { stream, pos }
    }

    /// The `Continue` records that follow, as data segments.
    pub fn continues(&mut self) -> Vec<&'s [u8]> {
        let mut out = Vec::new();
        while u16_at(self.stream, self.pos) == Some(rt::CONTINUE) {
            match self.next() {
                Some(r) => out.push(r.data),
                None => break,
            }
        }
        out
    }
}

impl<'s> Iterator for Records<'s> {
    type Item = Record<'s>;
    fn next(&mut self) -> Option<Record<'s>> {
        let typ = u16_at(self.stream, self.pos)?;
        let len = usize::from(u16_at(self.stream, self.pos + 2)?);
        let data = self.stream.get(self.pos + 4..self.pos + 4 + len)?;
        self.pos += 4 + len;
        Some(Record { typ, data })
    }
}

/// Data split over a record and its `Continue` records. A string's
/// characters that continue in the next segment start it with a new
/// `fHighByte` flag byte (§2.5.293); other fields simply continue.
pub struct Segments<'s> {
    segs: Vec<&'s [u8]>,
    i: usize,
    pos: usize,
}

impl<'s> Segments<'s> {
    pub fn new(segs: Vec<&'s [u8]>) -> Self {
        Segments { segs, i: 0, pos: 0 }
    }

    /// Move to the next segment when this one is read to its end.
    fn advance(&mut self) -> bool {
        while self.pos >= self.segs.get(self.i).map_or(0, |s| s.len()) {
            if self.i + 1 >= self.segs.len() {
                return false;
            }
            self.i += 1;
            self.pos = 0;
        }
        true
    }

    fn u8(&mut self) -> Option<u8> {
        if !self.advance() {
            return None;
        }
        let b = self.segs[self.i][self.pos];
        self.pos += 1;
        Some(b)
    }

    fn u16(&mut self) -> Option<u16> {
        Some(u16::from_le_bytes([self.u8()?, self.u8()?]))
    }

    fn u32(&mut self) -> Option<u32> {
        Some(u32::from_le_bytes([
            self.u8()?,
            self.u8()?,
            self.u8()?,
            self.u8()?,
        ]))
    }

    /// Skip `n` bytes (runs, phonetic data), across segments.
    fn skip(&mut self, mut n: u64) -> Option<()> {
        while n > 0 {
            if !self.advance() {
                return None;
            }
            let left = (self.segs[self.i].len() - self.pos) as u64;
            let k = left.min(n);
            self.pos += k as usize;
            n -= k;
        }
        Some(())
    }

    /// `cch` characters, one or two bytes each by `high`, into `out`; a
    /// new segment starts with its own flag byte.
    fn chars(&mut self, cch: u16, mut high: bool, out: &mut String) -> Option<()> {
        let mut left = usize::from(cch);
        let mut units: Vec<u16> = Vec::new();
        while left > 0 {
            let at_end = self.pos >= self.segs.get(self.i).map_or(0, |s| s.len());
            if at_end {
                if self.i + 1 >= self.segs.len() {
                    return None;
                }
                self.i += 1;
                self.pos = 0;
                high = self.u8()? & 1 == 1;
            }
            let seg = &self.segs[self.i][self.pos..];
            let width = if high { 2 } else { 1 };
            let n = left.min(seg.len() / width);
            if n == 0 {
                return None; // half a character at a segment's end
            }
            if high {
                units.extend(
                    seg[..2 * n]
                        .chunks_exact(2)
                        .map(|c| u16::from_le_bytes([c[0], c[1]])),
                );
            } else {
                units.extend(seg[..n].iter().map(|&b| u16::from(b)));
            }
            self.pos += n * width;
            left -= n;
        }
        out.push_str(&String::from_utf16_lossy(&units));
        Some(())
    }

    /// An `XLUnicodeRichExtendedString` (§2.5.293): the SST's strings.
    fn rich_string(&mut self) -> Option<String> {
        let cch = self.u16()?;
        let flags = self.u8()?;
        let runs = if flags & 0x08 != 0 { self.u16()? } else { 0 };
        let ext = if flags & 0x04 != 0 { self.u32()? } else { 0 };
        let mut s = String::new();
        self.chars(cch, flags & 1 == 1, &mut s)?;
        self.skip(u64::from(runs) * 4)?;
        self.skip(u64::from(ext))?;
        Some(s)
    }
}

/// An `XLUnicodeString` (§2.5.294: `cch`, `fHighByte`, characters) at the
/// start of `segs` (a LABEL's, a FORMAT's, a STRING record's, continued).
pub fn unicode_string(segs: Vec<&[u8]>) -> Option<String> {
    let mut s = Segments::new(segs);
    let cch = s.u16()?;
    let flags = s.u8()?;
    let mut out = String::new();
    s.chars(cch, flags & 1 == 1, &mut out)?;
    Some(out)
}

/// The strings of an SST record and its continuations, as many as are
/// whole (at most the count it claims).
pub fn shared_strings(segs: Vec<&[u8]>) -> Vec<String> {
    let mut s = Segments::new(segs);
    let (Some(_total), Some(unique)) = (s.u32(), s.u32()) else {
        return Vec::new();
    };
    let mut out = Vec::new();
    while (out.len() as u64) < u64::from(unique) {
        match s.rich_string() {
            Some(t) => out.push(t),
            None => break,
        }
    }
    out
}

/// Whether calamine 0.40 reads an SST without a panic: it reads strings
/// while data is left, and indexes past a segment where a string's
/// `cRun` or `cbExtRst` field is cut by a record's end, or where a
/// `Continue` record that continues a string's characters is empty (the
/// fuzzer found both; Excel writes neither). Only workbooks left to
/// calamine need this: this module's reader reads such a table as far as
/// it is whole. Simulates calamine's `parse_sst` step for step.
pub fn calamine_reads_sst(segs: &[&[u8]]) -> bool {
    let Some(mut data) = segs.first().and_then(|s| s.get(8..)) else {
        return true; // no table, or calamine reports the short record
    };
    let mut rest = segs.get(1..).unwrap_or(&[]).iter();
    loop {
        while data.is_empty() {
            match rest.next() {
                Some(s) => data = s,
                None => return true,
            }
        }
        if data.len() < 3 {
            return true; // an error, not a panic
        }
        let mut left = usize::from(u16::from_le_bytes([data[0], data[1]]));
        let flags = data[2];
        data = &data[3..];
        let mut skip = 0u64;
        if flags & 0x08 != 0 {
            let Some(d) = data.get(..2) else {
                return false;
            };
            skip += u64::from(u16::from_le_bytes([d[0], d[1]])) * 4;
            data = &data[2..];
        }
        if flags & 0x04 != 0 {
            let Some(d) = data.get(..4) else {
                return false;
            };
            // calamine reads it as an i32 cast to usize.
            skip =
                skip.saturating_add(i32::from_le_bytes([d[0], d[1], d[2], d[3]]) as usize as u64);
            data = &data[4..];
        }
        let mut high = flags & 1 == 1;
        loop {
            let width = if high { 2 } else { 1 };
            let n = left.min(data.len() / width);
            data = &data[n * width..];
            left -= n;
            if left == 0 {
                break;
            }
            match rest.next() {
                None => return true, // an error
                Some([]) => return false,
                Some(s) => {
                    high = s[0] & 1 == 1;
                    data = &s[1..];
                }
            }
        }
        while skip > 0 {
            if data.is_empty() {
                match rest.next() {
                    Some(s) => data = s,
                    None => return true, // an error
                }
            }
            let k = (data.len() as u64).min(skip);
            data = &data[k as usize..];
            skip -= k;
        }
    }
}

/// A worksheet of the workbook (`BoundSheet8`).
pub struct SheetEntry {
    pub name: String,
    /// Offset of its BOF in the stream.
    pub offset: usize,
    /// `dt` 0: a worksheet (not a chart, macro sheet or VBA module).
    pub worksheet: bool,
    /// `hsState` 1 (hidden) or 2 (very hidden).
    pub hidden: bool,
}

/// What the cells of every sheet are read with.
pub struct Globals {
    pub sheets: Vec<SheetEntry>,
    /// The number format kind of each XF record, by index, and whether it
    /// shows a percentage.
    pub formats: Vec<(Kind, bool)>,
    pub is_1904: bool,
    pub strings: Vec<String>,
    /// The count of strings the SST claims (`cstUnique`).
    pub claimed: u32,
}

/// Why the globals are not read here.
pub enum NotRead {
    /// A BIFF5 (or older) workbook: calamine reads it.
    NotBiff8,
    /// A `FilePass` record (§2.4.117): the records after it are encrypted
    /// or obfuscated.
    Encrypted,
}

/// Read the workbook globals (the records up to the first EOF).
pub fn globals(stream: &[u8]) -> Result<Globals, NotRead> {
    let mut records = Records::at(stream, 0);
    match records.next() {
        Some(r) if r.typ == rt::BOF && u16_at(r.data, 0) == Some(0x0600) => {}
        _ => return Err(NotRead::NotBiff8),
    }
    let mut out = Globals {
        sheets: Vec::new(),
        formats: Vec::new(),
        is_1904: false,
        strings: Vec::new(),
        claimed: 0,
    };
    let mut custom: std::collections::HashMap<u16, String> = Default::default();
    let mut xf_formats: Vec<u16> = Vec::new();
    while let Some(r) = records.next() {
        match r.typ {
            rt::EOF => break,
            rt::FILEPASS => return Err(NotRead::Encrypted),
            rt::DATEMODE => out.is_1904 = u16_at(r.data, 0) == Some(1),
            rt::FORMAT => {
                let mut segs = vec![r.data.get(2..).unwrap_or(&[])];
                segs.extend(records.continues());
                if let (Some(id), Some(code)) = (u16_at(r.data, 0), unicode_string(segs)) {
                    custom.insert(id, code);
                }
            }
            rt::XF => xf_formats.push(u16_at(r.data, 2).unwrap_or(0)),
            rt::BOUNDSHEET => {
                if let Some(offset) = u32_at(r.data, 0) {
                    out.sheets.push(SheetEntry {
                        name: super::bounds::sheet_name(r.data, true),
                        offset: offset as usize,
                        worksheet: r.data.get(5) == Some(&0),
                        hidden: r.data.get(4).is_some_and(|h| h & 0x03 != 0),
                    });
                }
            }
            rt::SST => {
                let mut segs = vec![r.data];
                segs.extend(records.continues());
                out.claimed = u32_at(r.data, 4).unwrap_or(0);
                out.strings = shared_strings(segs);
            }
            _ => {}
        }
    }
    out.formats = xf_formats
        .into_iter()
        .map(|id| match custom.get(&id) {
            Some(code) => (
                styles::custom_kind(code),
                super::super::is_percent_format(code),
            ),
            None => (
                styles::builtin_kind(id.to_string().as_bytes()),
                matches!(id, 9 | 10),
            ),
        })
        .collect();
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An SST's data: counts, then each string as (flags, bytes).
    fn sst_head(unique: u32) -> Vec<u8> {
        let mut d = 10u32.to_le_bytes().to_vec();
        d.extend(unique.to_le_bytes());
        d
    }

    #[test]
    fn shared_strings_continue_across_records_with_a_new_flag_byte() {
        // "abc" compressed; then "dé€" whose characters continue: "d"
        // compressed in the SST record, "é€" as UTF-16 in the Continue
        // record (its first byte, 1, is the new fHighByte).
        let mut sst = sst_head(3);
        sst.extend([3, 0, 0, b'a', b'b', b'c']);
        sst.extend([3, 0, 0, b'd']);
        let mut cont = vec![1u8];
        cont.extend("é€".encode_utf16().flat_map(|u| u.to_le_bytes()));
        // A rich string with 1 run and 2 bytes of phonetic data.
        cont.extend([2, 0, 0x0C, 1, 0, 2, 0, 0, 0, b'x', b'y', 0, 0, 0, 0, 9, 9]);
        let got = shared_strings(vec![&sst, &cont]);
        assert_eq!(got, ["abc", "dé€", "xy"]);
    }

    #[test]
    fn a_table_cut_short_keeps_its_whole_strings() {
        let mut sst = sst_head(1000);
        sst.extend([1, 0, 0, b'a']);
        sst.extend([5, 0, 0, b'b']); // five characters claimed, one given
        assert_eq!(shared_strings(vec![&sst]), ["a"]);
        assert!(shared_strings(vec![&[1, 2, 3][..]]).is_empty());
        // Half a UTF-16 character at the end.
        let mut sst = sst_head(1);
        sst.extend([1, 0, 1, 0x41]);
        assert!(shared_strings(vec![&sst]).is_empty());
    }

    #[test]
    fn tables_calamine_would_panic_on_are_found() {
        let mut sst = sst_head(2);
        sst.extend([1, 0, 0, b'a']);
        assert!(calamine_reads_sst(&[&sst]));
        // A rich string whose cRun is cut by the record's end.
        let mut cut = sst.clone();
        cut.extend([1, 0, 0x08, 1]);
        assert!(!calamine_reads_sst(&[&cut]));
        // Its cbExtRst.
        let mut cut = sst.clone();
        cut.extend([1, 0, 0x04, 1, 0, 0]);
        assert!(!calamine_reads_sst(&[&cut]));
        // Characters continued in an empty Continue record.
        let mut cont = sst.clone();
        cont.extend([3, 0, 0, b'x']);
        assert!(!calamine_reads_sst(&[&cont, &[]]));
        assert!(calamine_reads_sst(&[&cont, &[0, b'y', b'z']]));
        // Whole fields, runs skipped across a record: read.
        let mut rich = sst.clone();
        rich.extend([1, 0, 0x08, 1, 0, b'r', 0, 0]);
        assert!(calamine_reads_sst(&[&rich, &[0, 0]]));
    }

    #[test]
    fn records_stop_where_one_would_run_past_the_stream() {
        let stream = [0x09, 0x08, 2, 0, 0, 6, 0x0A, 0, 9, 0, 1];
        let got: Vec<u16> = Records::at(&stream, 0).map(|r| r.typ).collect();
        assert_eq!(got, [0x0809]);
    }
}
