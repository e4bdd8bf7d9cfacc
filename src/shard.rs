//! Splitting a big run across machines (`run --shard K/N`) and merging the
//! parts into the report one run would have made (`merge`).
//!
//! A case belongs to shard `fnv1a(case id) mod N + 1`: stable across machines,
//! versions and the order of the matrix. A shard folder holds a
//! `manifest.json` (`"format": "casebook-shard"`: version, shard, input files
//! with SHA-256) and per matrix an `outcomes.json` with the outcomes of its
//! cases in SI, floats in shortest round-trip form, so nothing is lost. `merge`
//! re-reads the inputs (checking their SHA-256), fills in every case from
//! exactly one shard, evaluates the claims and writes the report with the same
//! writer as `run`: byte for byte what an unsharded run writes.

use crate::batch::{self, MatrixResults};
use crate::claims;
use crate::matrix::{FileError, Limits, Matrix};
use crate::report::{self, ReportError, io_err, write_file};
use crate::run::{Run, RunOptions, display_path, report_name};
use crate::solver::{Outcome, Series};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Shard `k` of `n` (1-based).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    pub k: u64,
    pub n: u64,
}

impl std::str::FromStr for Shard {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        let bad = || format!("shard `{s}`: expected K/N with 1 ≤ K ≤ N, e.g. 2/8");
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let (k, n): (u64, u64) = (
            k.trim().parse().map_err(|_| bad())?,
            n.trim().parse().map_err(|_| bad())?,
        );
        if n == 0 || k == 0 || k > n {
            return Err(bad());
        }
        Ok(Shard { k, n })
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.k, self.n)
    }
}

/// 64-bit FNV-1a of the case id (a published, platform-independent hash).
fn fnv1a(s: &str) -> u64 {
    s.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    })
}

impl Shard {
    /// Whether the case with this id belongs to this shard.
    pub fn selects(&self, case_id: &str) -> bool {
        fnv1a(case_id) % self.n + 1 == self.k
    }
}

/// The cases of one matrix that a shard computed.
pub struct PartialMatrix {
    pub matrix: Matrix,
    pub outcomes: Vec<(usize, Result<Outcome, String>)>,
}

/// Solve the cases of `shard` only.
pub fn solve_shard(
    matrices: Vec<Matrix>,
    shard: Shard,
    tick: &(dyn Fn(u64) + Sync),
) -> Vec<PartialMatrix> {
    matrices
        .into_iter()
        .map(|matrix| {
            let picked: Vec<usize> = (0..matrix.cases.len())
                .filter(|&i| shard.selects(&matrix.cases[i].id))
                .collect();
            let outcomes = picked
                .par_chunks(256)
                .flat_map_iter(|chunk| {
                    let v: Vec<_> = chunk
                        .iter()
                        .map(|&i| (i, batch::solve_case(&matrix, i)))
                        .collect();
                    tick(chunk.len() as u64);
                    v
                })
                .collect();
            PartialMatrix { matrix, outcomes }
        })
        .collect()
}

#[derive(Serialize, Deserialize)]
struct InputFile {
    file: String,
    sha256: String,
}

#[derive(Serialize, Deserialize)]
struct ShardManifest {
    format: String,
    casebook_version: String,
    shard: String,
    keep_going: bool,
    /// The `--units` preset (older shards without it were SI).
    #[serde(default)]
    units: crate::report::display::UnitSystem,
    /// Every matrix file of the run, in run order (readable or not).
    files: Vec<String>,
    inputs: Vec<InputFile>,
}

#[derive(Serialize, Deserialize)]
struct SeriesData {
    name: String,
    x_label: String,
    y_label: String,
    points: Vec<(f64, f64)>,
}

#[derive(Serialize, Deserialize)]
struct CaseOutcome {
    i: usize,
    #[serde(skip_serializing_if = "Option::is_none", default)]
    values: Option<Vec<Option<f64>>>,
    #[serde(skip_serializing_if = "Vec::is_empty", default)]
    series: Vec<SeriesData>,
    #[serde(skip_serializing_if = "Option::is_none", default)]
    error: Option<String>,
}

#[derive(Serialize, Deserialize)]
struct MatrixOutcomes {
    format: String,
    matrix: String,
    cases: usize,
    outcomes: Vec<CaseOutcome>,
}

/// Write a shard folder.
pub fn write_shard(
    parts: &[PartialMatrix],
    files: &[PathBuf],
    options: &RunOptions,
    shard: Shard,
    out: &Path,
    force: bool,
) -> Result<(), ReportError> {
    report::write_atomically(out, force, |dir| {
        let manifest = ShardManifest {
            format: "casebook-shard".into(),
            casebook_version: env!("CARGO_PKG_VERSION").into(),
            shard: shard.to_string(),
            keep_going: options.keep_going,
            units: options.units,
            files: files.iter().map(|f| display_path(f)).collect(),
            inputs: parts
                .iter()
                .map(|p| InputFile {
                    file: display_path(&p.matrix.path),
                    sha256: p.matrix.sha256.clone(),
                })
                .collect(),
        };
        let text = serde_json::to_string_pretty(&manifest).unwrap_or_default();
        write_file(&dir.join("manifest.json"), text.as_bytes())?;
        for p in parts {
            let sub = dir.join(report_name(&p.matrix.name));
            std::fs::create_dir(&sub).map_err(io_err(&sub))?;
            let data = MatrixOutcomes {
                format: "casebook-shard-outcomes".into(),
                matrix: p.matrix.name.clone(),
                cases: p.matrix.cases.len(),
                outcomes: p
                    .outcomes
                    .iter()
                    .map(|(i, o)| match o {
                        Ok(o) => CaseOutcome {
                            i: *i,
                            values: Some(o.values.clone()),
                            series: o
                                .series
                                .iter()
                                .map(|s| SeriesData {
                                    name: s.name.into(),
                                    x_label: s.x_label.into(),
                                    y_label: s.y_label.into(),
                                    points: s.points.clone(),
                                })
                                .collect(),
                            error: None,
                        },
                        Err(e) => CaseOutcome {
                            i: *i,
                            values: None,
                            series: Vec::new(),
                            error: Some(e.clone()),
                        },
                    })
                    .collect(),
            };
            let text = serde_json::to_string(&data).unwrap_or_default();
            write_file(&sub.join("outcomes.json"), text.as_bytes())?;
        }
        Ok(())
    })
}

/// Why shards cannot be merged.
#[derive(Debug, thiserror::Error)]
pub enum MergeError {
    #[error("{path}: {message}")]
    Shard { path: PathBuf, message: String },
    #[error("{0}")]
    Inputs(String),
    #[error("{}", .0.iter().map(|e| e.to_string()).collect::<Vec<_>>().join("\n\n"))]
    Files(Vec<FileError>),
}

/// Labels of series read back: interned once per distinct text, because a
/// [`Series`] holds `&'static str` labels (the solvers' own literals).
fn intern(s: &str) -> &'static str {
    use std::collections::HashSet;
    use std::sync::{Mutex, OnceLock};
    static TABLE: OnceLock<Mutex<HashSet<&'static str>>> = OnceLock::new();
    let mut t = TABLE
        .get_or_init(Default::default)
        .lock()
        .unwrap_or_else(|e| e.into_inner());
    if let Some(&x) = t.get(s) {
        return x;
    }
    let x: &'static str = Box::leak(s.to_string().into_boxed_str());
    t.insert(x);
    x
}

fn read_json<T: for<'de> Deserialize<'de>>(path: &Path) -> Result<T, MergeError> {
    let bytes = std::fs::read(path).map_err(|e| MergeError::Shard {
        path: path.to_path_buf(),
        message: format!("cannot read: {e}"),
    })?;
    serde_json::from_slice(&bytes).map_err(|e| MergeError::Shard {
        path: path.to_path_buf(),
        message: format!("not a casebook shard file: {e}"),
    })
}

/// Merge shard folders into the run one unsharded run would have made.
pub fn merge(dirs: &[PathBuf], limits: &Limits) -> Result<Run, MergeError> {
    let mut manifests = Vec::new();
    for d in dirs {
        let path = d.join("manifest.json");
        let m: ShardManifest = read_json(&path)?;
        if m.format != "casebook-shard" {
            return Err(MergeError::Shard {
                path,
                message: format!(
                    "format `{}` is not a shard (made with `casebook run --shard K/N`)",
                    m.format
                ),
            });
        }
        if m.casebook_version != env!("CARGO_PKG_VERSION") {
            return Err(MergeError::Shard {
                path,
                message: format!(
                    "made by casebook {}, this is {}: re-run the shards with one version",
                    m.casebook_version,
                    env!("CARGO_PKG_VERSION")
                ),
            });
        }
        let shard: Shard = m.shard.parse().map_err(|e: String| MergeError::Shard {
            path: path.clone(),
            message: e,
        })?;
        manifests.push((d.clone(), shard, m));
    }
    let Some((_, first_shard, first)) = manifests.first() else {
        return Err(MergeError::Inputs("no shard folders given".into()));
    };
    let n = first_shard.n;
    for (d, s, m) in &manifests {
        if s.n != n
            || m.files != first.files
            || m.keep_going != first.keep_going
            || m.units != first.units
        {
            return Err(MergeError::Shard {
                path: d.clone(),
                message: format!(
                    "shard {s} is not from the same run as {} (shard count, input files or options differ)",
                    dirs[0].display()
                ),
            });
        }
    }
    for k in 1..=n {
        match manifests.iter().filter(|(_, s, _)| s.k == k).count() {
            1 => {}
            0 => return Err(MergeError::Inputs(format!("shard {k}/{n} is missing"))),
            _ => return Err(MergeError::Inputs(format!("shard {k}/{n} is given twice"))),
        }
    }
    let files: Vec<PathBuf> = first.files.iter().map(PathBuf::from).collect();
    let (matrices, errors) = crate::run::load_all(&files, limits);
    if !errors.is_empty() && !first.keep_going {
        return Err(MergeError::Files(errors));
    }
    for m in &matrices {
        let recorded = first
            .inputs
            .iter()
            .find(|i| i.file == display_path(&m.path));
        if recorded.map(|r| &r.sha256) != Some(&m.sha256) {
            return Err(MergeError::Inputs(format!(
                "{} changed since the shards ran (SHA-256 differs): re-run the shards",
                m.path.display()
            )));
        }
    }
    let mut results = Vec::new();
    for matrix in matrices {
        let total = matrix.cases.len();
        let mut slots: Vec<Option<Result<Outcome, String>>> = vec![None; total];
        for (d, shard, _) in &manifests {
            let path = d.join(report_name(&matrix.name)).join("outcomes.json");
            let data: MatrixOutcomes = read_json(&path)?;
            let bad = |message: String| MergeError::Shard {
                path: path.clone(),
                message,
            };
            if data.cases != total {
                return Err(bad(format!(
                    "has {} cases, the matrix has {total}",
                    data.cases
                )));
            }
            for c in data.outcomes {
                let case = matrix
                    .cases
                    .get(c.i)
                    .ok_or_else(|| bad(format!("case index {} out of range", c.i)))?;
                if !shard.selects(&case.id) || slots[c.i].is_some() {
                    return Err(bad(format!(
                        "case `{}` does not belong to shard {shard}",
                        case.id
                    )));
                }
                slots[c.i] = Some(match (c.values, c.error) {
                    (Some(values), None) => Ok(Outcome {
                        values,
                        series: c
                            .series
                            .into_iter()
                            .map(|s| Series {
                                name: intern(&s.name),
                                x_label: intern(&s.x_label),
                                y_label: intern(&s.y_label),
                                points: s.points,
                            })
                            .collect(),
                    }),
                    (None, Some(e)) => Err(e),
                    _ => {
                        return Err(bad(format!(
                            "case `{}` has neither values nor an error",
                            case.id
                        )));
                    }
                });
            }
        }
        let missing = slots.iter().filter(|s| s.is_none()).count();
        if missing > 0 {
            return Err(MergeError::Inputs(format!(
                "{missing} cases of matrix `{}` are in no shard",
                matrix.name
            )));
        }
        let outputs = batch::output_columns(&matrix.solvers);
        results.push(MatrixResults {
            matrix,
            outputs,
            outcomes: slots
                .into_iter()
                .map(|s| s.unwrap_or_else(|| Err(String::new())))
                .collect(),
        });
    }
    let claims = claims::evaluate(&results);
    Ok(Run {
        matrices: results,
        claims,
        failed_files: errors,
        options: RunOptions {
            strict: false,
            keep_going: first.keep_going,
            units: first.units,
        },
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shard_syntax_and_stability() {
        assert_eq!("2/8".parse::<Shard>(), Ok(Shard { k: 2, n: 8 }));
        for bad in ["0/3", "4/3", "1/0", "a/b", "3"] {
            assert!(bad.parse::<Shard>().is_err(), "{bad}");
        }
        // FNV-1a test vectors (Fowler–Noll–Vo reference): "" and "a".
        assert_eq!(fnv1a(""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a("a"), 0xaf63_dc4c_8601_ec8c);
        // Every id lands in exactly one shard.
        for id in ["fig2.1.001", "x", "<script>"] {
            let hits = (1..=5).filter(|&k| Shard { k, n: 5 }.selects(id)).count();
            assert_eq!(hits, 1);
        }
    }
}
