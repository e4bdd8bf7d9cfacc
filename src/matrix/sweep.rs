//! Sweep cells: one cell standing for several values.
//!
//! Syntax (chosen so it can be typed into a spreadsheet cell without quoting):
//!
//! | cell                 | values                                          |
//! |----------------------|-------------------------------------------------|
//! | `1;2;3;4`            | the list 1, 2, 3, 4 (any parameter kind, e.g. `eckert;spalding_chi`) |
//! | `lin:0.02:5:200`     | 200 evenly spaced values from 0.02 to 5 inclusive |
//! | `log:1e-4:100:61`    | 61 values evenly spaced in log10 from 1e-4 to 100 inclusive |
//! | `0.5;lin:1:4:4`      | items of a list may themselves be ranges         |
//!
//! A row with sweep cells expands to the cartesian product of its sweeps; see
//! [`super`] for the case ids this produces.

/// One value a cell stands for, before it is typed per parameter.
#[derive(Debug, Clone, PartialEq)]
pub enum Item {
    /// Text as typed (trimmed), parsed later according to the parameter kind.
    Text(String),
    /// A number produced by a range, in the column's unit.
    Number(f64),
}

/// Why a sweep cell could not be read.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepError {
    pub message: String,
    pub help: &'static str,
}

pub const SWEEP_HELP: &str = "a sweep is a list `1;2;4` or a range `lin:START:STOP:COUNT` / \
                              `log:START:STOP:COUNT` (COUNT ≥ 2 points, ends included)";

/// True when the cell holds a sweep rather than a single value.
pub fn is_sweep(cell: &str) -> bool {
    let t = cell.trim();
    t.contains(';') || range_kind(t).is_some()
}

fn range_kind(t: &str) -> Option<bool> {
    let head = t.get(..4)?;
    if head.eq_ignore_ascii_case("lin:") {
        Some(false)
    } else if head.eq_ignore_ascii_case("log:") {
        Some(true)
    } else {
        None
    }
}

/// Expand a cell into its items. A plain cell gives one `Text` item.
/// `max_items` bounds the expansion so a typo cannot exhaust memory.
pub fn expand(cell: &str, max_items: usize) -> Result<Vec<Item>, SweepError> {
    let mut items = Vec::new();
    let t = cell.trim();
    if !t.contains(';') && range_kind(t).is_none() {
        items.push(Item::Text(t.to_string()));
        return Ok(items);
    }
    for (i, part) in t.split(';').enumerate() {
        let part = part.trim();
        if part.is_empty() {
            // A trailing `;` is forgiven (spreadsheet habit); an empty middle item is not.
            if i > 0 && t.trim_end().ends_with(';') && t.split(';').count() == i + 1 {
                continue;
            }
            return Err(SweepError {
                message: format!("empty item {} in the list", i + 1),
                help: SWEEP_HELP,
            });
        }
        match range_kind(part) {
            Some(log) => expand_range(part, log, &mut items, max_items)?,
            None => items.push(Item::Text(part.to_string())),
        }
        if items.len() > max_items {
            return Err(too_many(max_items));
        }
    }
    Ok(items)
}

fn too_many(max_items: usize) -> SweepError {
    SweepError {
        message: format!("the sweep has more than {max_items} values"),
        help: "split the sweep over several rows or raise the limit",
    }
}

fn expand_range(
    part: &str,
    log: bool,
    items: &mut Vec<Item>,
    max_items: usize,
) -> Result<(), SweepError> {
    let fields: Vec<&str> = part[4..].split(':').map(str::trim).collect();
    let bad = |message: String| SweepError {
        message,
        help: SWEEP_HELP,
    };
    if fields.len() != 3 {
        return Err(bad(format!(
            "`{part}` has {} fields after `{}`, expected START:STOP:COUNT",
            fields.len(),
            &part[..3]
        )));
    }
    let number = |s: &str, what: &str| -> Result<f64, SweepError> {
        match s.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            _ => Err(bad(format!(
                "{what} `{s}` of `{part}` is not a finite number"
            ))),
        }
    };
    let start = number(fields[0], "START")?;
    let stop = number(fields[1], "STOP")?;
    let count: usize = fields[2].parse().map_err(|_| {
        bad(format!(
            "COUNT `{}` of `{part}` is not a whole number",
            fields[2]
        ))
    })?;
    if count < 2 {
        return Err(bad(format!("COUNT of `{part}` must be at least 2")));
    }
    if count > max_items || items.len() + count > max_items {
        return Err(too_many(max_items));
    }
    if log && (start <= 0.0 || stop <= 0.0) {
        return Err(bad(format!(
            "a log range needs START and STOP > 0, got `{part}`"
        )));
    }
    let last = (count - 1) as f64;
    items.reserve(count);
    for i in 0..count {
        let f = i as f64 / last;
        let v = if i == count - 1 {
            stop
        } else if log {
            let (a, b) = (start.log10(), stop.log10());
            10f64.powf(a + (b - a) * f)
        } else {
            start + (stop - start) * f
        };
        items.push(Item::Number(if i == 0 { start } else { v }));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn numbers(cell: &str) -> Vec<f64> {
        expand(cell, 1000)
            .unwrap()
            .into_iter()
            .map(|i| match i {
                Item::Number(v) => v,
                Item::Text(t) => t.parse().unwrap(),
            })
            .collect()
    }

    #[test]
    fn plain_cell_is_one_text_item() {
        assert!(!is_sweep(" 2.5 "));
        assert_eq!(expand(" 2.5 ", 10).unwrap(), vec![Item::Text("2.5".into())]);
    }

    #[test]
    fn lists_and_ranges() {
        assert_eq!(numbers("1;2; 4"), vec![1.0, 2.0, 4.0]);
        assert_eq!(numbers("lin:0:1:5"), vec![0.0, 0.25, 0.5, 0.75, 1.0]);
        let l = numbers("log:1e-2:1e2:5");
        let want = [1e-2, 1e-1, 1.0, 1e1, 1e2];
        for (a, b) in l.iter().zip(want) {
            assert!((a / b - 1.0).abs() < 1e-15, "{a} vs {b}");
        }
        assert_eq!(numbers("0.5;lin:1:2:2"), vec![0.5, 1.0, 2.0]);
        assert_eq!(numbers("1;2;"), vec![1.0, 2.0]);
    }

    #[test]
    fn malformed_sweeps_are_errors() {
        for bad in [
            "1;;2",
            "lin:0:1",
            "lin:0:1:1",
            "lin:a:1:3",
            "log:0:1:3",
            "lin:0:1:2.5",
            "lin:0:inf:3",
        ] {
            assert!(expand(bad, 100).is_err(), "{bad} should be rejected");
        }
        assert!(expand("lin:0:1:101", 100).is_err());
    }
}
