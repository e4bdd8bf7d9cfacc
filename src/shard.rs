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
use crate::format::folder_name;
use crate::format::manifest::InputFile;
use crate::format::shard::{CaseOutcome, OUTCOMES_FORMAT, SHARD_FORMAT, SeriesData, ShardManifest};
use crate::format::{self, FormatError};
use crate::matrix::{FileError, Limits, Matrix};
use crate::report::{self, ReportError, io_err, write_file};
use crate::run::{Run, RunOptions, display_path};
use crate::solver::{Outcome, Series};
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

/// What `--shard` asks for: a fixed `K/N`, or `auto` (from the scheduler).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ShardSpec {
    Fixed(Shard),
    Auto,
}

impl std::str::FromStr for ShardSpec {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        if s.trim().eq_ignore_ascii_case("auto") {
            Ok(ShardSpec::Auto)
        } else {
            s.parse()
                .map(ShardSpec::Fixed)
                .map_err(|e| format!("{e}, or `auto`"))
        }
    }
}

/// The environment variables `--shard auto` reads, per scheduler, in the
/// order the schedulers are tried (see [`ShardSpec::resolve`]). The README's
/// scheduler table and job files are checked against this list, and a test
/// checks that `resolve` asks for exactly these names.
pub const AUTO_VARIABLES: &[(&str, &[&str])] = &[
    ("GitLab", &["CI_NODE_INDEX", "CI_NODE_TOTAL"]),
    (
        "Slurm",
        &[
            "SLURM_ARRAY_TASK_ID",
            "SLURM_ARRAY_TASK_MIN",
            "SLURM_ARRAY_TASK_COUNT",
            "SLURM_ARRAY_TASK_STEP",
        ],
    ),
    ("Kubernetes", &["JOB_COMPLETION_INDEX"]),
];

impl ShardSpec {
    /// The shard to run. `auto` reads, in this order: GitLab `parallel:`
    /// (`CI_NODE_INDEX`, 1-based, of `CI_NODE_TOTAL`); a Slurm job array
    /// (`SLURM_ARRAY_TASK_ID` counted from `SLURM_ARRAY_TASK_MIN` in steps of
    /// `SLURM_ARRAY_TASK_STEP`, default 1, of `SLURM_ARRAY_TASK_COUNT`); a
    /// Kubernetes Indexed Job (`JOB_COMPLETION_INDEX`, 0-based, of `shards`,
    /// the Job's `completions`, which Kubernetes does not put in the
    /// environment). `shards`, when given, must agree with the scheduler's
    /// count. `var` looks up an environment variable.
    pub fn resolve(
        self,
        shards: Option<u64>,
        var: impl Fn(&str) -> Option<String>,
    ) -> Result<Shard, String> {
        let fixed = match self {
            ShardSpec::Fixed(s) => {
                return match shards {
                    Some(n) if n != s.n => Err(format!(
                        "--shard {s} and --shards {n} disagree; give one of them"
                    )),
                    _ => Ok(s),
                };
            }
            ShardSpec::Auto => auto_shard(shards, &var)?,
        };
        match shards {
            Some(n) if n != fixed.n => Err(format!(
                "--shards {n} but the scheduler runs {} tasks (shard {fixed}); drop --shards or make them agree",
                fixed.n
            )),
            _ => Ok(fixed),
        }
    }
}

fn auto_shard(shards: Option<u64>, var: &dyn Fn(&str) -> Option<String>) -> Result<Shard, String> {
    let num = |name: &str| -> Result<Option<u64>, String> {
        match var(name).filter(|v| !v.trim().is_empty()) {
            None => Ok(None),
            Some(v) => v
                .trim()
                .parse::<u64>()
                .map(Some)
                .map_err(|_| format!("--shard auto: {name}=`{v}` is not a whole number ≥ 0")),
        }
    };
    let need = |name: &str, with: &str| -> Result<u64, String> {
        num(name)?.ok_or_else(|| format!("--shard auto: {with} is set but {name} is not"))
    };
    let check = |k: u64, n: u64, from: &str| -> Result<Shard, String> {
        if n == 0 || k == 0 || k > n {
            Err(format!(
                "--shard auto: {from} gives shard {k} of {n}, which does not exist"
            ))
        } else {
            Ok(Shard { k, n })
        }
    };
    if let Some(index) = num("CI_NODE_INDEX")? {
        let total = need("CI_NODE_TOTAL", "CI_NODE_INDEX")?;
        return check(index, total, "GitLab's CI_NODE_INDEX/CI_NODE_TOTAL");
    }
    if let Some(id) = num("SLURM_ARRAY_TASK_ID")? {
        let min = need("SLURM_ARRAY_TASK_MIN", "SLURM_ARRAY_TASK_ID")?;
        let count = need("SLURM_ARRAY_TASK_COUNT", "SLURM_ARRAY_TASK_ID")?;
        let step = num("SLURM_ARRAY_TASK_STEP")?.unwrap_or(1).max(1);
        let from = "Slurm's SLURM_ARRAY_TASK_ID/_MIN/_STEP/_COUNT";
        if id < min || (id - min) % step != 0 {
            return Err(format!(
                "--shard auto: {from}: task {id} is not in the array starting at {min} in steps of {step}"
            ));
        }
        return check((id - min) / step + 1, count, from);
    }
    if let Some(index) = num("JOB_COMPLETION_INDEX")? {
        let Some(n) = shards else {
            return Err(
                "--shard auto: JOB_COMPLETION_INDEX (a Kubernetes Indexed Job) gives the index but not the count: add --shards N, N = the Job's `completions`".into(),
            );
        };
        return check(
            index + 1,
            n,
            "Kubernetes' JOB_COMPLETION_INDEX with --shards",
        );
    }
    Err("--shard auto: no scheduler's job index is set; expected CI_NODE_INDEX and CI_NODE_TOTAL (GitLab `parallel:`), SLURM_ARRAY_TASK_ID with SLURM_ARRAY_TASK_MIN and SLURM_ARRAY_TASK_COUNT (Slurm `--array`), or JOB_COMPLETION_INDEX with --shards N (Kubernetes Indexed Job); or give --shard K/N".into())
}

impl Shard {
    /// Whether the case with this id belongs to this shard.
    pub fn selects(&self, case_id: &str) -> bool {
        crate::format::fnv1a(case_id.as_bytes()) % self.n + 1 == self.k
    }
}

/// The cases of one matrix that a shard computed.
pub struct PartialMatrix {
    pub matrix: Matrix,
    /// The shard's cases, ascending case indices.
    pub picked: Vec<usize>,
    /// Their outcomes, by position in `picked`: compact, as a run keeps its
    /// outcomes ([`batch::OutcomeTable`]), not a `Vec` per case.
    pub outcomes: batch::OutcomeTable,
}

impl PartialMatrix {
    /// The number of cases the shard solved.
    pub fn len(&self) -> usize {
        self.picked.len()
    }

    /// Whether the shard holds none of the matrix's cases.
    pub fn is_empty(&self) -> bool {
        self.picked.is_empty()
    }

    /// The number of them that failed.
    pub fn failed(&self) -> usize {
        self.outcomes.error_count()
    }

    /// The `k`-th case as `outcomes.json` records it: its values padded to
    /// its solver's outputs (and the matrix's `# let:` columns), absent ones
    /// as `null`.
    fn case_outcome(&self, k: usize) -> CaseOutcome {
        let i = self.picked[k];
        if let Some(e) = self.outcomes.error(k) {
            return CaseOutcome {
                i,
                values: None,
                series: Vec::new(),
                error: Some(e.to_string()),
            };
        }
        let solver = &self.matrix.solvers[self.matrix.cases.solver(i)];
        let width = solver.outputs().len() + self.matrix.formulas.lets.len();
        let outputs = self.outcomes.outputs(k);
        CaseOutcome {
            i,
            values: Some((0..width).map(|j| outputs.get(j)).collect()),
            series: self
                .outcomes
                .series(k)
                .iter()
                .map(|s| SeriesData {
                    name: s.name.to_string(),
                    x_label: s.x_label.to_string(),
                    y_label: s.y_label.to_string(),
                    points: s.points.clone(),
                })
                .collect(),
            error: None,
        }
    }
}

/// Solve the cases of `shard` only.
pub fn solve_shard(
    matrices: Vec<Matrix>,
    shard: Shard,
    tick: &(dyn Fn(u64) + Sync),
) -> Vec<PartialMatrix> {
    const CHUNK: usize = 256;
    matrices
        .into_iter()
        .map(|matrix| {
            let picked: Vec<usize> = (0..matrix.cases.len())
                .filter(|&i| shard.selects(matrix.cases.id(i)))
                .collect();
            let outcomes = batch::OutcomeTable::fill_parallel(
                picked.len(),
                matrix.output_width(),
                CHUNK,
                |part| {
                    let mut scratch = batch::Scratch::default();
                    for k in 0..part.len() {
                        let i = picked[part.case(k)];
                        part.set(k, batch::solve_case(&matrix, i, &mut scratch));
                    }
                    tick(part.len() as u64);
                },
            );
            PartialMatrix {
                matrix,
                picked,
                outcomes,
            }
        })
        .collect()
}

/// Cases per parallel piece of `outcomes.json`.
const OUTCOMES_PIECE: usize = 4_096;

/// Write one matrix's `outcomes.json`: the JSON of a [`MatrixOutcomes`](crate::format::shard::MatrixOutcomes),
/// byte for byte as `serde_json::to_writer` writes one, streamed — pieces of
/// cases serialized on every core and written in order
/// ([`report::write_pieces_in_order`]) — so the shard never holds its table
/// as JSON values or text.
fn write_outcomes(p: &PartialMatrix, w: &mut impl std::io::Write) -> std::io::Result<()> {
    // Strings, integers and these derived structs always serialize.
    fn json<T: serde::Serialize + ?Sized>(v: &T) -> Vec<u8> {
        serde_json::to_vec(v).unwrap_or_default()
    }
    w.write_all(b"{\"format\":")?;
    w.write_all(&json(OUTCOMES_FORMAT))?;
    w.write_all(b",\"matrix\":")?;
    w.write_all(&json(&p.matrix.name))?;
    write!(w, ",\"cases\":{},\"outcomes\":[", p.matrix.cases.len())?;
    report::write_pieces_in_order(w, p.len(), OUTCOMES_PIECE, |cases| {
        let mut out = Vec::new();
        for k in cases {
            if k > 0 {
                out.push(b',');
            }
            out.extend(json(&p.case_outcome(k)));
        }
        out
    })?;
    w.write_all(b"]}")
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
            format: SHARD_FORMAT.into(),
            casebook_version: env!("CARGO_PKG_VERSION").into(),
            shard: shard.to_string(),
            keep_going: options.keep_going,
            units: options.units,
            files: files.iter().map(|f| display_path(f)).collect(),
            inputs: parts
                .iter()
                .map(|p| InputFile {
                    file: display_path(&p.matrix.path),
                    sheet: p.matrix.origin.sheet.clone(),
                    sha256: p.matrix.sha256.clone(),
                })
                .collect(),
            solvers: crate::solvers::user::manifest_entries(parts.iter().map(|p| &p.matrix)),
        };
        let text = serde_json::to_string_pretty(&manifest).unwrap_or_default();
        write_file(&dir.join(format::MANIFEST), text.as_bytes())?;
        for p in parts {
            let sub = dir.join(folder_name(&p.matrix.name));
            std::fs::create_dir(&sub).map_err(io_err(&sub))?;
            report::write_with(&sub.join(format::SHARD_OUTCOMES), |w| write_outcomes(p, w))?;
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

/// Read one shard's `outcomes.json` case by case, handing each to `each`: the
/// file is streamed, so merging holds neither its bytes nor its parsed table
/// (together larger than the outcomes they become). `cases` must come before
/// `outcomes`, as [`MatrixOutcomes`](crate::format::shard::MatrixOutcomes) writes them, and equal `total`.
fn read_outcomes(
    path: &Path,
    total: usize,
    each: impl FnMut(CaseOutcome) -> Result<(), MergeError>,
) -> Result<(), MergeError> {
    use serde::de::{self, DeserializeSeed, Deserializer as _, IgnoredAny, MapAccess, SeqAccess};
    use std::fmt;

    struct File<'a, F> {
        path: &'a Path,
        total: usize,
        each: F,
        failure: &'a mut Option<MergeError>,
    }
    struct Cases<'a, 'b, F>(&'a mut File<'b, F>);

    impl<'de, F: FnMut(CaseOutcome) -> Result<(), MergeError>> de::Visitor<'de> for File<'_, F> {
        type Value = ();
        fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
            f.write_str("a shard outcomes object")
        }
        fn visit_map<A: MapAccess<'de>>(mut self, mut map: A) -> Result<(), A::Error> {
            let (mut format, mut matrix, mut cases, mut outcomes) = (false, false, false, false);
            while let Some(key) = map.next_key::<String>()? {
                match key.as_str() {
                    "format" => format = map.next_value::<String>().map(|_| true)?,
                    "matrix" => matrix = map.next_value::<String>().map(|_| true)?,
                    "cases" => {
                        let n: usize = map.next_value()?;
                        if n != self.total {
                            *self.failure = Some(MergeError::Shard {
                                path: self.path.to_path_buf(),
                                message: format!("has {n} cases, the matrix has {}", self.total),
                            });
                            return Err(de::Error::custom("stopped"));
                        }
                        cases = true;
                    }
                    "outcomes" if !cases => {
                        return Err(de::Error::custom("`outcomes` before `cases`"));
                    }
                    "outcomes" => {
                        map.next_value_seed(Cases(&mut self))?;
                        outcomes = true;
                    }
                    _ => {
                        map.next_value::<IgnoredAny>()?;
                    }
                }
            }
            for (present, field) in [
                (format, "format"),
                (matrix, "matrix"),
                (cases, "cases"),
                (outcomes, "outcomes"),
            ] {
                if !present {
                    return Err(de::Error::missing_field(field));
                }
            }
            Ok(())
        }
    }

    impl<'de, F: FnMut(CaseOutcome) -> Result<(), MergeError>> DeserializeSeed<'de>
        for Cases<'_, '_, F>
    {
        type Value = ();
        fn deserialize<D: de::Deserializer<'de>>(self, d: D) -> Result<(), D::Error> {
            d.deserialize_seq(self)
        }
    }

    impl<'de, F: FnMut(CaseOutcome) -> Result<(), MergeError>> de::Visitor<'de> for Cases<'_, '_, F> {
        type Value = ();
        fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
            f.write_str("an array of case outcomes")
        }
        fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<(), A::Error> {
            while let Some(c) = seq.next_element::<CaseOutcome>()? {
                if let Err(e) = (self.0.each)(c) {
                    *self.0.failure = Some(e);
                    return Err(de::Error::custom("stopped"));
                }
            }
            Ok(())
        }
    }

    let shard_error = |message: String| MergeError::Shard {
        path: path.to_path_buf(),
        message,
    };
    let file = std::fs::File::open(path).map_err(|e| shard_error(format!("cannot read: {e}")))?;
    let mut de =
        serde_json::Deserializer::from_reader(std::io::BufReader::with_capacity(1 << 20, file));
    let mut failure = None;
    let read = de
        .deserialize_map(File {
            path,
            total,
            each,
            failure: &mut failure,
        })
        .and_then(|()| de.end());
    match (read, failure) {
        (_, Some(failure)) => Err(failure),
        (Err(e), None) if e.is_io() => Err(shard_error(format!("cannot read: {e}"))),
        (Err(e), None) => Err(shard_error(format!("not a casebook shard file: {e}"))),
        (Ok(()), None) => Ok(()),
    }
}

fn read_json<T: for<'de> serde::Deserialize<'de>>(path: &Path) -> Result<T, MergeError> {
    format::read_json(path, "shard file").map_err(|e| MergeError::Shard {
        path: path.to_path_buf(),
        message: match e {
            FormatError::Io { source, .. } => format!("cannot read: {source}"),
            FormatError::Corrupt { message, .. } => {
                format!("not a casebook shard file: {message}")
            }
            other => other.to_string(),
        },
    })
}

/// Merge shard folders into the run one unsharded run would have made.
pub fn merge(dirs: &[PathBuf], limits: &Limits) -> Result<Run, MergeError> {
    let mut manifests = Vec::new();
    for d in dirs {
        let path = d.join(format::MANIFEST);
        let m: ShardManifest = read_json(&path)?;
        if m.format != SHARD_FORMAT {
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
    // The user solvers are read again (merging starts no worker).
    let declared: Vec<PathBuf> = first
        .solvers
        .iter()
        .map(|s| PathBuf::from(&s.provenance.declaration))
        .collect();
    let (solvers, errors) = crate::solvers::user::load(&declared, 1);
    if !errors.is_empty() {
        return Err(MergeError::Files(errors));
    }
    for (s, recorded) in solvers.iter().zip(&first.solvers) {
        if s.declaration().sha256 != recorded.provenance.sha256 {
            return Err(MergeError::Inputs(format!(
                "{} changed since the shards ran (SHA-256 differs): re-run the shards",
                recorded.provenance.declaration
            )));
        }
    }
    let catalogue = crate::solvers::Catalogue::with_declared(crate::solvers::user::refs(&solvers));
    let (matrices, errors) = crate::run::load_all_with(&files, limits, &catalogue);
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
        let mut table = batch::TableBuilder::new(total, matrix.output_width());
        for (d, shard, _) in &manifests {
            let path = d
                .join(folder_name(&matrix.name))
                .join(format::SHARD_OUTCOMES);
            let bad = |message: String| MergeError::Shard {
                path: path.clone(),
                message,
            };
            read_outcomes(&path, total, |c| {
                if c.i >= matrix.cases.len() {
                    return Err(bad(format!("case index {} out of range", c.i)));
                }
                let id = matrix.cases.id(c.i);
                if !shard.selects(id) || !table.is_free(c.i) {
                    return Err(bad(format!("case `{id}` does not belong to shard {shard}")));
                }
                let outcome = match (c.values, c.error) {
                    (Some(values), None) => Ok(Outcome {
                        values,
                        series: c
                            .series
                            .into_iter()
                            .map(|s| Series {
                                name: s.name.into(),
                                x_label: s.x_label.into(),
                                y_label: s.y_label.into(),
                                points: s.points,
                            })
                            .collect(),
                    }),
                    (None, Some(e)) => Err(e),
                    _ => {
                        return Err(bad(format!("case `{id}` has neither values nor an error")));
                    }
                };
                table.set(c.i, outcome);
                Ok(())
            })?;
        }
        let missing = table.missing();
        if missing > 0 {
            return Err(MergeError::Inputs(format!(
                "{missing} cases of matrix `{}` are in no shard",
                matrix.name
            )));
        }
        let outputs = batch::output_columns(&matrix);
        results.push(MatrixResults {
            matrix,
            outputs,
            outcomes: table.finish(),
            solver_logs: Vec::new(),
        });
    }
    Ok(Run::new(
        results,
        errors,
        RunOptions {
            strict: false,
            keep_going: first.keep_going,
            units: first.units,
        },
        crate::report::figure_errors,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::format::shard::MatrixOutcomes;

    #[test]
    fn shard_syntax_and_stability() {
        assert_eq!("2/8".parse::<Shard>(), Ok(Shard { k: 2, n: 8 }));
        for bad in ["0/3", "4/3", "1/0", "a/b", "3"] {
            assert!(bad.parse::<Shard>().is_err(), "{bad}");
        }
        assert_eq!("auto".parse::<ShardSpec>(), Ok(ShardSpec::Auto));
        assert!("x".parse::<ShardSpec>().unwrap_err().contains("auto"));
        // Every id lands in exactly one shard.
        for id in ["fig2.1.001", "x", "<script>"] {
            let hits = (1..=5).filter(|&k| Shard { k, n: 5 }.selects(id)).count();
            assert_eq!(hits, 1);
        }
    }

    /// Read `json` as an outcomes file of a `total`-case matrix: the case
    /// indices handed over, or the error text.
    fn streamed(json: &str, total: usize) -> Result<Vec<usize>, String> {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join(format::SHARD_OUTCOMES);
        std::fs::write(&path, json).unwrap();
        let mut seen = Vec::new();
        read_outcomes(&path, total, |c| {
            if c.i == 99 {
                return Err(MergeError::Inputs("case 99 refused".into()));
            }
            seen.push(c.i);
            Ok(())
        })
        .map(|()| seen)
        .map_err(|e| e.to_string())
    }

    #[test]
    fn outcomes_are_streamed_case_by_case_and_bad_files_are_refused() {
        let head = r#"{"format":"casebook-shard-outcomes","matrix":"m","cases":3,"#;
        let good =
            format!(r#"{head}"outcomes":[{{"i":2,"values":[1.5,null]}},{{"i":0,"error":"e"}}]}}"#);
        assert_eq!(streamed(&good, 3), Ok(vec![2, 0]));
        // The same file written by serde's derive reads the same.
        let typed: MatrixOutcomes = serde_json::from_str(&good).unwrap();
        assert_eq!(typed.outcomes.len(), 2);
        let err = |json: &str, total| streamed(json, total).unwrap_err();
        assert!(err(&good, 4).contains("has 3 cases, the matrix has 4"));
        assert!(err(&good[..good.len() - 3], 3).contains("not a casebook shard file"));
        assert!(err(&format!("{good} x"), 3).contains("not a casebook shard file"));
        let early = r#"{"format":"f","matrix":"m","outcomes":[],"cases":0}"#;
        assert!(err(early, 0).contains("before `cases`"));
        let no_format = r#"{"matrix":"m","cases":0,"outcomes":[]}"#;
        assert!(err(no_format, 0).contains("missing field `format`"));
        let refused = format!(r#"{head}"outcomes":[{{"i":99,"error":"e"}}]}}"#);
        assert!(err(&refused, 3).contains("case 99 refused"));
        assert!(
            streamed("", 0)
                .unwrap_err()
                .contains("not a casebook shard file")
        );
    }

    #[test]
    fn outcomes_json_is_what_serde_writes_for_the_whole_table() {
        // Over two pieces of cases, failures (an out-of-range row) and a
        // solver with fewer outputs than the matrix's widest.
        let mut text = String::from("case,solver,n,tf_T,altitude\n");
        for i in 0..(OUTCOMES_PIECE + 700) {
            let n = if i % 97 == 3 {
                -1.0
            } else {
                1.0 + (i % 5) as f64
            };
            text.push_str(&format!(
                "a{i},parachute.linear,{n},{},\n",
                0.1 + (i % 11) as f64
            ));
            if i % 13 == 0 {
                text.push_str(&format!("b{i},atmosphere.us1976,,,{}\n", i % 80));
            }
        }
        let matrix = crate::matrix::parse(Path::new("m.csv"), text.as_bytes(), &Limits::default())
            .expect("the matrix reads");
        let shard = Shard { k: 2, n: 3 };
        let p = solve_shard(vec![matrix], shard, &|_| {}).remove(0);
        assert!(p.failed() > 0 && p.failed() < p.len());
        let mut streamed = Vec::new();
        write_outcomes(&p, &mut streamed).unwrap();
        let whole = MatrixOutcomes {
            format: OUTCOMES_FORMAT.into(),
            matrix: p.matrix.name.clone(),
            cases: p.matrix.cases.len(),
            outcomes: (0..p.len()).map(|k| p.case_outcome(k)).collect(),
        };
        assert_eq!(
            String::from_utf8(streamed.clone()).unwrap(),
            serde_json::to_string(&whole).unwrap()
        );
        // Every case of the shard, each once, with the solver's own outputs.
        let read: MatrixOutcomes = serde_json::from_slice(&streamed).unwrap();
        let ids: Vec<usize> = read.outcomes.iter().map(|c| c.i).collect();
        let want: Vec<usize> = (0..p.matrix.cases.len())
            .filter(|&i| shard.selects(p.matrix.cases.id(i)))
            .collect();
        assert_eq!(ids, want);
        for c in &read.outcomes {
            let solver = &p.matrix.solvers[p.matrix.cases.solver(c.i)];
            let direct = batch::solve_case(&p.matrix, c.i, &mut Default::default());
            match direct {
                Ok(o) => {
                    let got = c.values.as_ref().expect("values");
                    assert_eq!(got.len(), solver.outputs().len());
                    assert_eq!(got[..o.values.len()], o.values[..], "case {}", c.i);
                }
                Err(e) => assert_eq!(c.error.as_deref(), Some(e.as_str())),
            }
        }
    }

    fn env<'a>(pairs: &'a [(&'a str, &'a str)]) -> impl Fn(&str) -> Option<String> + 'a {
        move |k| {
            pairs
                .iter()
                .find(|(n, _)| *n == k)
                .map(|(_, v)| v.to_string())
        }
    }

    /// `AUTO_VARIABLES` is what `resolve` reads: every name it asks for,
    /// with each scheduler's variables set in turn and with none, is listed,
    /// and every listed name is asked for.
    #[test]
    fn auto_variables_are_the_ones_read() {
        use std::cell::RefCell;
        let asked = RefCell::new(std::collections::BTreeSet::new());
        let mut scenarios: Vec<Vec<(&str, &str)>> = vec![vec![]];
        for (_, vars) in AUTO_VARIABLES {
            // "1" is a valid value of every variable: shard 1 of 1, or the
            // Kubernetes index 1 with --shards 2.
            scenarios.push(vars.iter().map(|v| (*v, "1")).collect());
        }
        for vars in &scenarios {
            let kubernetes = vars.iter().any(|(n, _)| *n == "JOB_COMPLETION_INDEX");
            let got = ShardSpec::Auto.resolve(kubernetes.then_some(2), |name| {
                asked.borrow_mut().insert(name.to_string());
                vars.iter()
                    .find(|(n, _)| *n == name)
                    .map(|(_, v)| v.to_string())
            });
            assert_eq!(got.is_ok(), !vars.is_empty(), "{vars:?}: {got:?}");
        }
        let listed: std::collections::BTreeSet<String> = AUTO_VARIABLES
            .iter()
            .flat_map(|(_, vars)| vars.iter().map(|v| v.to_string()))
            .collect();
        assert_eq!(asked.into_inner(), listed);
    }

    #[test]
    fn auto_reads_each_scheduler() {
        let auto = |vars: &[(&str, &str)], n| ShardSpec::Auto.resolve(n, env(vars));
        let gitlab = [("CI_NODE_INDEX", "3"), ("CI_NODE_TOTAL", "4")];
        assert_eq!(auto(&gitlab, None), Ok(Shard { k: 3, n: 4 }));
        // Slurm arrays may start anywhere and step: --array=10-16:2 is 4 tasks.
        let slurm = [
            ("SLURM_ARRAY_TASK_ID", "14"),
            ("SLURM_ARRAY_TASK_MIN", "10"),
            ("SLURM_ARRAY_TASK_STEP", "2"),
            ("SLURM_ARRAY_TASK_COUNT", "4"),
        ];
        assert_eq!(auto(&slurm, None), Ok(Shard { k: 3, n: 4 }));
        let slurm0 = [
            ("SLURM_ARRAY_TASK_ID", "0"),
            ("SLURM_ARRAY_TASK_MIN", "0"),
            ("SLURM_ARRAY_TASK_COUNT", "8"),
        ];
        assert_eq!(auto(&slurm0, None), Ok(Shard { k: 1, n: 8 }));
        // Kubernetes: 0-based index, count from --shards.
        let k8s = [("JOB_COMPLETION_INDEX", "7")];
        assert_eq!(auto(&k8s, Some(8)), Ok(Shard { k: 8, n: 8 }));
        assert!(auto(&k8s, None).unwrap_err().contains("--shards N"));
        assert!(auto(&[("JOB_COMPLETION_INDEX", "8")], Some(8)).is_err());
        // Nothing set, a half-set pair, garbage, a disagreeing --shards.
        assert!(auto(&[], None).unwrap_err().contains("CI_NODE_INDEX"));
        assert!(
            auto(&[("CI_NODE_INDEX", "1")], None)
                .unwrap_err()
                .contains("CI_NODE_TOTAL")
        );
        assert!(auto(&[("CI_NODE_INDEX", "x"), ("CI_NODE_TOTAL", "2")], None).is_err());
        assert!(auto(&[("CI_NODE_INDEX", "0"), ("CI_NODE_TOTAL", "2")], None).is_err());
        assert!(auto(&gitlab, Some(5)).is_err());
        assert!(
            auto(
                &[
                    ("SLURM_ARRAY_TASK_ID", "13"),
                    ("SLURM_ARRAY_TASK_MIN", "10"),
                    ("SLURM_ARRAY_TASK_STEP", "2"),
                    ("SLURM_ARRAY_TASK_COUNT", "4")
                ],
                None
            )
            .is_err()
        );
        let fixed = ShardSpec::Fixed(Shard { k: 1, n: 2 });
        assert_eq!(fixed.resolve(None, env(&gitlab)), Ok(Shard { k: 1, n: 2 }));
        assert!(fixed.resolve(Some(3), env(&[])).is_err());
    }
}
