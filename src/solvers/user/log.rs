//! Bounded keeping of workers' stderr: the solver's log (written to the
//! report folder of the matrix being solved) and a worker's last lines
//! (quoted when it exits).

use std::collections::VecDeque;

/// Most bytes of stderr kept per solver and matrix; the rest is counted.
pub const MAX_LOG_BYTES: usize = 1 << 20;
/// Lines of a worker's stderr quoted when it exits.
pub const TAIL_LINES: usize = 10;
/// Longest line quoted, in characters.
const TAIL_LINE_CHARS: usize = 300;

/// A solver's stderr since the last [`Log::take`], cut to [`MAX_LOG_BYTES`].
#[derive(Debug, Default)]
pub struct Log {
    text: String,
    cut_bytes: u64,
}

impl Log {
    pub fn push(&mut self, line: &str) {
        if self.text.len() + line.len() < MAX_LOG_BYTES {
            self.text.push_str(line);
            self.text.push('\n');
        } else {
            self.cut_bytes += line.len() as u64 + 1;
        }
    }

    /// The text so far (with a last line saying how much was cut), or
    /// `None` when there was none; the log starts empty again.
    pub fn take(&mut self) -> Option<String> {
        let Log {
            mut text,
            cut_bytes,
        } = std::mem::take(self);
        if cut_bytes > 0 {
            text.push_str(&format!(
                "[casebook: {cut_bytes} more bytes of stderr not kept; the log is cut at {MAX_LOG_BYTES} bytes]\n"
            ));
        }
        (!text.is_empty()).then_some(text)
    }
}

/// A worker's last stderr lines.
#[derive(Debug, Default)]
pub struct Tail {
    lines: VecDeque<String>,
}

impl Tail {
    pub fn push(&mut self, line: &str) {
        if self.lines.len() == TAIL_LINES {
            self.lines.pop_front();
        }
        let mut kept: String = line.chars().take(TAIL_LINE_CHARS).collect();
        if kept.len() < line.len() {
            kept.push('…');
        }
        self.lines.push_back(kept);
    }

    /// The lines, joined by " | " for a one-line message ("" when none).
    pub fn text(&self) -> String {
        self.lines
            .iter()
            .map(String::as_str)
            .collect::<Vec<_>>()
            .join(" | ")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_log_is_cut_at_its_bound_and_says_so() {
        let mut log = Log::default();
        assert_eq!(log.take(), None);
        let line = "x".repeat(1000);
        for _ in 0..2000 {
            log.push(&line);
        }
        let text = log.take().unwrap();
        assert!(text.len() <= MAX_LOG_BYTES + 200, "{}", text.len());
        assert!(text.ends_with("bytes]\n"), "{}", &text[text.len() - 120..]);
        assert!(text.contains("more bytes of stderr not kept"));
        assert_eq!(log.take(), None, "taken once");
    }

    #[test]
    fn the_tail_keeps_the_last_lines_cut_short() {
        let mut t = Tail::default();
        for i in 0..25 {
            t.push(&format!("line {i}"));
        }
        assert_eq!(t.text().matches(" | ").count(), TAIL_LINES - 1);
        assert!(t.text().starts_with("line 15") && t.text().ends_with("line 24"));
        t.push(&"y".repeat(1000));
        assert!(t.text().ends_with('…'));
    }
}
