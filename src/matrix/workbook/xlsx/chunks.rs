//! A part's XML read in pieces that end at element boundaries, so the whole
//! decompressed part (ten times the size of the .xlsx) is never held.

use super::Decline;
use memchr::memmem::FinderRev;
use std::io::Read;

/// What is read at a time (the buffer grows for a longer element).
const CHUNK: usize = 1 << 18;

/// A part read region by region: each region ends just after the last
/// `boundary` (an end tag, `</row>`) read so far, so the elements it closes
/// are whole; the last region is the rest of the part.
pub struct Chunks<R> {
    src: R,
    buf: Vec<u8>,
    /// End of the current region in `buf`.
    end: usize,
    /// Bytes of `buf` read from `src`.
    filled: usize,
    eof: bool,
    boundary: FinderRev<'static>,
    /// Why reading the part failed (a corrupt deflate stream, a CRC-32
    /// that does not match, an inflate limit).
    pub error: Option<std::io::Error>,
    /// The longest region: a longer element is refused, not buffered.
    limit: usize,
    /// Set when a region would have grown past `limit`; the bytes read so
    /// far are then [`Chunks::partial`].
    pub overlong: bool,
}

impl<R: Read> Chunks<R> {
    pub fn new(src: R, boundary: &'static [u8]) -> Self {
        Chunks {
            src,
            buf: vec![0; CHUNK],
            end: 0,
            filled: 0,
            eof: false,
            boundary: FinderRev::new(boundary),
            error: None,
            limit: usize::MAX,
            overlong: false,
        }
    }

    /// Regions of at most `limit` bytes: an element longer than that (a
    /// cell that inflates to a gigabyte) stops the reading with
    /// [`Chunks::overlong`] set, in bounded memory.
    pub fn with_limit(mut self, limit: usize) -> Self {
        self.limit = limit;
        self
    }

    /// After [`Chunks::overlong`]: drop the element that did not fit, up to
    /// and including the next `boundary`, reading on in bounded memory; the
    /// next region starts after it. Gives the bytes dropped.
    pub fn skip_past_boundary(&mut self) -> Result<u64, Decline> {
        self.overlong = false;
        let needle = self.boundary.needle().to_vec();
        let mut dropped = 0u64;
        loop {
            if let Some(i) = memchr::memmem::find(&self.buf[..self.filled], &needle) {
                let after = i + needle.len();
                self.buf.copy_within(after..self.filled, 0);
                self.filled -= after;
                self.end = 0;
                return Ok(dropped + after as u64);
            }
            if self.eof {
                return Err(Decline);
            }
            // Keep a boundary's length less one: it may start there.
            let keep = (needle.len() - 1).min(self.filled);
            dropped += (self.filled - keep) as u64;
            self.buf.copy_within(self.filled - keep..self.filled, 0);
            self.filled = keep;
            self.fill()?;
        }
    }

    /// The bytes read into the region being built when it grew too long.
    pub fn partial(&self) -> &[u8] {
        &self.buf[..self.filled]
    }

    /// The next region (`None` once the part is read); the previous one is
    /// dropped. A read error is kept in [`Chunks::error`].
    pub fn next_region(&mut self) -> Result<Option<&[u8]>, Decline> {
        self.buf.copy_within(self.end..self.filled, 0);
        self.filled -= self.end;
        self.end = 0;
        loop {
            let searched = self.filled;
            self.fill()?;
            // Only the new bytes (and a boundary's length before them) can
            // hold a boundary the last search did not find.
            let from = searched.saturating_sub(self.boundary.needle().len());
            if let Some(i) = self.boundary.rfind(&self.buf[from..self.filled]) {
                self.end = from + i + self.boundary.needle().len();
                return Ok(Some(&self.buf[..self.end]));
            }
            if self.eof {
                if self.filled == 0 {
                    return Ok(None);
                }
                self.end = self.filled;
                return Ok(Some(&self.buf[..self.end]));
            }
            if self.filled == self.buf.len() {
                if self.buf.len() >= self.limit {
                    self.overlong = true;
                    return Err(Decline);
                }
                let grown = (self.buf.len() * 2).min(self.limit.max(self.buf.len() + 1));
                self.buf.resize(grown, 0);
            }
        }
    }

    /// The current region.
    pub fn region(&self) -> &[u8] {
        &self.buf[..self.end]
    }

    /// Read until the buffer is full or the part ends.
    fn fill(&mut self) -> Result<(), Decline> {
        while !self.eof && self.filled < self.buf.len() {
            match self.src.read(&mut self.buf[self.filled..]) {
                Ok(0) => self.eof = true,
                Ok(n) => self.filled += n,
                Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
                Err(e) => {
                    self.error = Some(e);
                    return Err(Decline);
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn regions_end_at_boundaries_and_cover_the_part() {
        let mut part = Vec::new();
        for i in 0..100_000 {
            part.extend_from_slice(format!("<row r=\"{i}\"></row>").as_bytes());
        }
        part.extend_from_slice(b"<tail/>");
        let mut chunks = Chunks::new(&part[..], b"</row>");
        let mut all = Vec::new();
        let mut n = 0;
        while let Some(r) = chunks.next_region().unwrap() {
            n += 1;
            if !r.ends_with(b"<tail/>") {
                assert!(r.ends_with(b"</row>"));
            }
            all.extend_from_slice(r);
        }
        assert!(n > 2, "{n} regions");
        assert_eq!(all, part);
    }

    #[test]
    fn a_region_longer_than_the_limit_stops_the_reading() {
        let mut part = b"<row>".to_vec();
        part.extend(std::iter::repeat_n(b'x', 3 * CHUNK));
        part.extend_from_slice(b"</row>");
        let mut chunks = Chunks::new(&part[..], b"</row>").with_limit(2 * CHUNK);
        assert_eq!(chunks.next_region().unwrap_err(), Decline);
        assert!(chunks.overlong);
        assert_eq!(chunks.partial().len(), 2 * CHUNK);
        assert!(chunks.partial().starts_with(b"<row>x"));
        // With room for it, the same part reads whole.
        let mut chunks = Chunks::new(&part[..], b"</row>").with_limit(4 * CHUNK);
        assert_eq!(chunks.next_region().unwrap().unwrap(), &part[..]);
        assert!(!chunks.overlong);
    }
}
