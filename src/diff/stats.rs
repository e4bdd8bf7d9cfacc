//! Comparing the `stats.csv` of two reports: each (row, output) line matched
//! by its key, each statistic compared with the column tolerances of the
//! output (`--tol OUTPUT=…` applies to its statistics too). With the same seed
//! and version the samples are bit-identical, so the default tolerances apply.

use super::value::{ReadError, Value};
use super::{Change, Tolerances, cell_change};
use std::collections::HashMap;
use std::path::Path;

/// `stats.csv` of one matrix as read back: the header, and per `row/output`
/// key its cells after the key columns.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct StatsTable {
    pub columns: Vec<String>,
    pub rows: Vec<(String, Vec<Value>)>,
}

/// Read `DIR/stats.csv`; `None` when the matrix has no samples.
pub fn read(dir: &Path) -> Result<Option<StatsTable>, ReadError> {
    let path = dir.join("stats.csv");
    if !path.is_file() {
        return Ok(None);
    }
    let corrupt = |message: String| ReadError::corrupt(&path, "stats.csv", message);
    let mut reader = csv::Reader::from_path(&path).map_err(|e| corrupt(e.to_string()))?;
    let header: Vec<String> = reader
        .headers()
        .map_err(|e| corrupt(e.to_string()))?
        .iter()
        .map(str::to_string)
        .collect();
    if header.len() < 3 || header[0] != "row" || header[1] != "output" {
        return Err(corrupt("the first columns must be row, output".into()));
    }
    let mut table = StatsTable {
        columns: header[2..].to_vec(),
        rows: Vec::new(),
    };
    for rec in reader.records() {
        let rec = rec.map_err(|e| corrupt(e.to_string()))?;
        let cells = rec
            .iter()
            .skip(2)
            .map(|c| match c.parse::<f64>() {
                _ if c.is_empty() => Value::Null,
                Ok(v) => Value::Number(v),
                Err(_) => Value::Text(c.to_string()),
            })
            .collect();
        table.rows.push((format!("{}/{}", &rec[0], &rec[1]), cells));
    }
    Ok(Some(table))
}

/// The statistics that differ beyond tolerance, as changes of case
/// `ROW/OUTPUT` and column `stats:COLUMN`; lines present on one side only
/// are reported with an empty other side.
pub fn compare(old: &StatsTable, new: &StatsTable, tol: &Tolerances) -> Vec<Change> {
    let mut out = Vec::new();
    let old_rows: HashMap<&str, &Vec<Value>> =
        old.rows.iter().map(|(k, v)| (k.as_str(), v)).collect();
    let new_keys: std::collections::HashSet<&str> =
        new.rows.iter().map(|(k, _)| k.as_str()).collect();
    for (key, cells) in &new.rows {
        let output = key.rsplit('/').next().unwrap_or("");
        let Some(old_cells) = old_rows.get(key.as_str()) else {
            out.push(Change {
                case: key.clone(),
                column: "stats".into(),
                role: "stats".into(),
                old: Value::Null,
                new: Value::Text("added".into()),
                abs: None,
                rel: None,
            });
            continue;
        };
        for (j, name) in new.columns.iter().enumerate() {
            let Some(i) = old.columns.iter().position(|c| c == name) else {
                continue;
            };
            let (a, b) = (&old_cells[i], &cells[j]);
            if let Some((abs, rel)) = cell_change(a, b, tol.for_column(output)) {
                out.push(Change {
                    case: key.clone(),
                    column: format!("stats:{name}"),
                    role: "stats".into(),
                    old: a.clone(),
                    new: b.clone(),
                    abs,
                    rel,
                });
            }
        }
    }
    for (key, _) in &old.rows {
        if !new_keys.contains(key.as_str()) {
            out.push(Change {
                case: key.clone(),
                column: "stats".into(),
                role: "stats".into(),
                old: Value::Text("removed".into()),
                new: Value::Null,
                abs: None,
                rel: None,
            });
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn changed_statistics_beyond_tolerance_are_reported() {
        let t = tempfile::tempdir().unwrap();
        let write = |name: &str, body: &str| {
            let d = t.path().join(name);
            std::fs::create_dir(&d).unwrap();
            std::fs::write(d.join("stats.csv"), body).unwrap();
            d
        };
        let a = write(
            "a",
            "row,output,unit,n,mean,p99_ci_hi\r\nr,E,-,100,1.5,\r\nr,F,N,100,2,3\r\n",
        );
        let b = write(
            "b",
            "row,output,unit,n,mean,p99_ci_hi\r\nr,E,-,100,1.5000000000001,\r\nr,F,N,99,2.1,3\r\n",
        );
        let (a, b) = (read(&a).unwrap().unwrap(), read(&b).unwrap().unwrap());
        let tol = Tolerances::default();
        assert!(compare(&a, &a, &tol).is_empty());
        let c = compare(&a, &b, &tol);
        let cols: Vec<(&str, &str)> = c
            .iter()
            .map(|c| (c.case.as_str(), c.column.as_str()))
            .collect();
        // E's mean moved by 1e-13 relative (within 1e-9); F's n and mean changed.
        assert_eq!(cols, vec![("r/F", "stats:n"), ("r/F", "stats:mean")]);
        assert!(read(t.path()).unwrap().is_none());
    }
}
