//! Matrix ingestion: a CSV test matrix → typed, unit-converted cases.
//!
//! The format (RFC 4180, optional UTF-8 BOM, CRLF or LF):
//!
//! ```text
//! # title: Fig. 2                      ← leading `#` lines: directives or comments
//! case,solver,n [-],tf_T [-]           ← header: column names, optional [unit]
//! fig2,parachute.linear,1;2;3;4,log:0.02:5:200
//! ```
//!
//! * `case` (unique id) and `solver` are required columns; every other column
//!   is a parameter of the row's solver. An empty cell takes the default.
//! * Cells are read as text and typed per parameter, so a bad value is an
//!   error for that case, not a crash.
//! * Sweep cells ([`sweep`]) expand a row to the cartesian product of its
//!   sweeps; the last swept column varies fastest. Expanded case ids are
//!   `ID.i.j…` with one 1-based, zero-padded index per swept column (in column
//!   order), e.g. `fig2.1.017`.
//! * Distribution cells ([`distribution`]) with `# samples: N` expand a row
//!   to N seeded samples, crossed with its sweeps (sweeps outermost): ids
//!   `ID[.i.j…].s00001` … The samples are the same at every sweep point of
//!   the row (common random numbers), so sweep points compare like for like.
//! * Rows starting with `#` after the header are comments; rows whose cells are
//!   all empty (spreadsheet leftovers) are skipped.
//!
//! Two kinds of problems: a [`FileError`] (the file does not parse — stop, exit 2)
//! and a case error (a value parses but is not allowed — kept in
//! [`Cases::error`], the run goes on).
//!
//! The parser's jobs, one file each: `decode` (bytes to text), `header`
//! (columns, units, solver bindings), `rows` (directives, records, expansion
//! into cases), `cells` (one cell to a typed SI value), [`sweep`] and
//! [`distribution`] (what a cell may expand to), [`directives`], [`dialect`]
//! (delimiter and decimal comma) and [`workbook`] (xlsx sheets as matrices).

mod cases;
mod cells;
mod chunks;
mod decode;
mod header;
mod rows;

pub mod correlation;
pub mod dialect;
pub mod directives;
pub mod distribution;
pub mod error;
pub mod formulas;
pub mod record;
pub mod references;
pub mod sweep;
pub mod workbook;

use crate::format::number::{fmt_num, parse_number};
use crate::solver::{Bound, Group, ParamKind, ParamSpec, Presence, Range, SolverRef, Text, Value};
use crate::solvers::Catalogue;
use crate::units::{self, Conversion};
pub use cases::{Case, Cases};
use cells::Raw;
pub use cells::{describe_range, describe_range_in};
use chunks::{Stopped, Until, record_start};
use decode::*;
use dialect::Dialect;
use directives::{Directives, SensitivityKind};
pub use error::{FileError, Location};
use header::*;
use record::{Field, Record};
use sha2::{Digest, Sha256};
use std::borrow::Cow;
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// Limits that keep a typo or a hostile file from exhausting memory.
#[derive(Debug, Clone, Copy)]
pub struct Limits {
    pub max_file_bytes: u64,
    pub max_cell_bytes: usize,
    /// Cases one matrix may expand to.
    pub max_cases: usize,
    /// Inflated bytes of one part (zip entry) of an .xlsx/.xlsm/.ods
    /// workbook, counted while inflating.
    pub max_part_bytes: u64,
    /// Inflated bytes of a whole .xlsx/.xlsm/.ods workbook.
    pub max_inflated_bytes: u64,
    /// Used cells one worksheet may hold.
    pub max_sheet_cells: u64,
    /// For sheets read whole (.xls and .ods, by calamine), the cells of the
    /// grid calamine allocates: from the first used row to the last, and
    /// from column A to the last used column.
    pub max_grid_cells: u64,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            max_file_bytes: 2 << 30,
            max_cell_bytes: 1 << 20,
            max_cases: 20_000_000,
            max_part_bytes: 256 << 20,
            max_inflated_bytes: 1 << 30,
            max_sheet_cells: 1 << 24,
            max_grid_cells: 1 << 22,
        }
    }
}

/// One resolved input column of the results table.
#[derive(Debug, Clone)]
pub struct InputColumn {
    pub name: Text,
    pub kind: ParamKind,
    /// Unit values are reported in (the dimension's default unit).
    pub unit: Text,
    pub conversion: Conversion,
    /// The unit the header wrote for this column (`altitude [ft]`), if it
    /// wrote one: pages show the column in it under `--units auto`.
    pub header_unit: Option<Text>,
}

/// One output column of the results table: an output name of the matrix's
/// solvers, shared by the solvers that declare it in the same unit, or one
/// solver's output qualified by the solver's name when the plain name would
/// not be unique (the rule: [`crate::format::results::qualified`]).
#[derive(Debug, Clone)]
pub struct OutputName {
    /// The column's name in the results table: the output's own name, or
    /// `SOLVER:OUTPUT`.
    pub name: Text,
    /// The output's name as its solvers declare it.
    pub output: Text,
    /// The declared (reporting) unit.
    pub unit: Text,
    /// Per solver of the matrix: the index of this output in its outputs
    /// (a let's index is after its solver's outputs).
    pub per_solver: Vec<Option<usize>>,
    /// A `# let:` column rather than a solver's output.
    pub derived: bool,
}

/// The output columns of a matrix whose input columns are `columns`: the
/// union of `solvers`' outputs in first-appearance order, named by the rule of
/// [`crate::format::results::qualified`].
pub fn output_names(columns: &[InputColumn], solvers: &[SolverRef]) -> Vec<OutputName> {
    let declared = || solvers.iter().flat_map(|s| s.outputs());
    let must_qualify = |name: &str, unit: &str| {
        columns.iter().any(|c| c.name == name)
            || declared().any(|o| o.name == name && o.unit != unit)
    };
    let mut cols: Vec<OutputName> = Vec::new();
    for (s, solver) in solvers.iter().enumerate() {
        for (k, o) in solver.outputs().iter().enumerate() {
            let name: Text = if must_qualify(&o.name, &o.unit) {
                crate::format::results::qualified(solver.name(), &o.name).into()
            } else {
                o.name.clone()
            };
            let i = match cols.iter().position(|c| c.name == name) {
                Some(i) => i,
                None => {
                    cols.push(OutputName {
                        name,
                        output: o.name.clone(),
                        unit: o.unit.clone(),
                        per_solver: vec![None; solvers.len()],
                        derived: false,
                    });
                    cols.len() - 1
                }
            };
            cols[i].per_solver[s] = Some(k);
        }
    }
    cols
}

/// Where a matrix came from, beyond its file.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Origin {
    /// The worksheet, when the file is a workbook.
    pub sheet: Option<String>,
    /// Sheets of the same workbook that hold no matrix (no `case`/`solver`
    /// header row), recorded on the workbook's first matrix only.
    pub skipped_sheets: Vec<String>,
    /// Hidden sheets of the same workbook, which are not read (recorded on
    /// the workbook's first matrix only).
    pub hidden_sheets: Vec<String>,
    /// How CSV text was read when it is not comma-separated with decimal
    /// points, e.g. "`;`-separated with decimal commas (detected: …)".
    pub read_as: Option<String>,
}

/// The samples of one row at one sweep point: consecutive cases
/// `first..first + count` of the matrix, which the statistics summarise.
/// With `# sensitivity: sobol` Saltelli's design follows them: `count` cases
/// of the second sample B, then for each dispersed input i (in `inputs`
/// order) `count` cases of the sample with input i taken from B.
#[derive(Debug, Clone, PartialEq)]
pub struct SampleGroup {
    /// The case id without the sample suffix, e.g. `fig3.2`.
    pub row: String,
    /// 1-based line of the row.
    pub line: u64,
    /// Index into [`Matrix::solvers`].
    pub solver: usize,
    pub first: usize,
    pub count: usize,
    /// The dispersed parameters (indices into the solver's parameters).
    pub inputs: Vec<usize>,
    /// How each of `inputs` was declared (aligned with it).
    pub declared: Vec<Declared>,
    /// Saltelli's blocks follow the sample.
    pub sobol: bool,
}

/// A dispersed input's declaration: the distribution in the column's unit,
/// that unit as written in the header (or the parameter's default unit),
/// and its conversion to SI.
#[derive(Debug, Clone, PartialEq)]
pub struct Declared {
    pub distribution: distribution::Distribution,
    pub unit: String,
    pub conversion: Conversion,
}

impl SampleGroup {
    /// The cases of the sample (Saltelli's A).
    pub fn base(&self) -> std::ops::Range<usize> {
        self.first..self.first + self.count
    }

    /// The cases of Saltelli's second sample B.
    pub fn resample(&self) -> Option<std::ops::Range<usize>> {
        self.sobol
            .then(|| self.first + self.count..self.first + 2 * self.count)
    }

    /// The cases of the sample with input `i` (position in `inputs`) from B.
    pub fn swapped(&self, i: usize) -> Option<std::ops::Range<usize>> {
        let start = self.first + (2 + i) * self.count;
        (self.sobol && i < self.inputs.len()).then(|| start..start + self.count)
    }

    /// Every case of the group.
    pub fn len(&self) -> usize {
        if self.sobol {
            self.count * (self.inputs.len() + 2)
        } else {
            self.count
        }
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// A parsed matrix file.
#[derive(Debug)]
pub struct Matrix {
    /// The file stem (`<file stem>.<sheet>` for a worksheet): names the
    /// report sub-folder.
    pub name: String,
    pub path: PathBuf,
    /// SHA-256 of the file bytes, hex.
    pub sha256: String,
    pub directives: Directives,
    pub warnings: Vec<String>,
    /// Distinct solvers in first-appearance order.
    pub solvers: Vec<SolverRef>,
    /// Input columns of the results table (union over `solvers`).
    pub columns: Vec<InputColumn>,
    pub cases: Cases,
    pub origin: Origin,
    /// Rows with distribution cells, one group per sweep point (empty for
    /// matrices without samples).
    pub sample_groups: Vec<SampleGroup>,
    /// `# let:` columns and `# check:` requirements, compiled.
    pub formulas: formulas::Formulas,
    /// `# word:` lines whose word is no directive, as errors for `--strict`
    /// (each is also one of `warnings`).
    pub unknown_directives: Vec<FileError>,
}

impl Matrix {
    /// The unit system `--units auto` shows this matrix's outputs in: from
    /// the units its header wrote ([`crate::units::UnitSystem::auto`]).
    pub fn header_unit_system(&self) -> crate::units::UnitSystem {
        crate::units::UnitSystem::auto(self.columns.iter().filter_map(|c| c.header_unit.as_deref()))
    }

    /// The unit system this matrix's pages use under the run's `preset`:
    /// the preset, or for `auto` what the header chose.
    pub fn unit_system(&self, preset: crate::units::UnitSystem) -> crate::units::UnitSystem {
        match preset {
            crate::units::UnitSystem::Auto => self.header_unit_system(),
            explicit => explicit,
        }
    }

    /// The file, with the sheet for a workbook: `book.xlsx[Fig 3]`.
    pub fn source_name(&self) -> String {
        let file = self.path.to_string_lossy().replace('\\', "/");
        match &self.origin.sheet {
            Some(sheet) => format!("{file}[{sheet}]"),
            None => file,
        }
    }

    /// The output columns of the results table: the solvers' outputs (see
    /// [`output_names`]), then the `# let:` columns.
    pub fn output_names(&self) -> Vec<OutputName> {
        let mut names = output_names(&self.columns, &self.solvers);
        for (j, l) in self.formulas.lets.iter().enumerate() {
            names.push(OutputName {
                name: l.name.clone(),
                output: l.name.clone(),
                unit: l.unit.clone(),
                per_solver: self
                    .solvers
                    .iter()
                    .map(|s| Some(s.outputs().len() + j))
                    .collect(),
                derived: true,
            });
        }
        names
    }

    /// The values a case of this matrix holds: its solver's outputs and its
    /// lets, for the widest solver.
    pub fn output_width(&self) -> usize {
        self.solvers
            .iter()
            .map(|s| s.outputs().len())
            .max()
            .unwrap_or(0)
            + self.formulas.lets.len()
    }

    /// The position in [`Matrix::columns`] of each parameter of solver `s`.
    pub fn column_map(&self, s: usize) -> Vec<usize> {
        self.solvers[s]
            .params()
            .iter()
            .map(|p| {
                self.columns
                    .iter()
                    .position(|c| c.name == p.name)
                    .expect("every parameter has a column")
            })
            .collect()
    }
}

/// Read and validate one matrix file: a CSV file gives one matrix, a
/// workbook ([`workbook::is_workbook`]) one per sheet that holds one.
pub fn load_file(path: &Path, limits: &Limits) -> Result<Vec<Matrix>, FileError> {
    load_file_with(path, limits, &Catalogue::builtin())
}

/// [`load_file`] with the solvers of `solvers` (the built-ins and those
/// declared for the run).
pub fn load_file_with(
    path: &Path,
    limits: &Limits,
    solvers: &Catalogue,
) -> Result<Vec<Matrix>, FileError> {
    if let Some(e) = workbook::unread_format(path) {
        return Err(e);
    }
    if workbook::is_workbook(path) {
        workbook::load(path, limits, solvers)
    } else {
        let bytes = read_bounded(path, limits, "split the matrix into several files")?;
        parse_with(path, &bytes, limits, solvers).map(|m| vec![m])
    }
}

/// Read and validate one matrix CSV file.
pub fn load(path: &Path, limits: &Limits) -> Result<Matrix, FileError> {
    let bytes = read_bounded(path, limits, "split the matrix into several files")?;
    parse(path, &bytes, limits)
}

/// The bytes of an input file, refused from its size alone when it is over
/// `--max-file-bytes` (`help` says how to split it).
pub(crate) fn read_bounded(path: &Path, limits: &Limits, help: &str) -> Result<Vec<u8>, FileError> {
    let meta = std::fs::metadata(path)
        .map_err(|e| FileError::new(path, format!("cannot read the file: {e}")))?;
    if meta.len() > limits.max_file_bytes {
        return Err(FileError::new(
            path,
            format!(
                "the file is {} bytes, over the limit of {} bytes",
                meta.len(),
                limits.max_file_bytes
            ),
        )
        .help(help));
    }
    std::fs::read(path).map_err(|e| FileError::new(path, format!("cannot read the file: {e}")))
}

/// Parse matrix bytes; `path` names the file in messages and gives the matrix name.
pub fn parse(path: &Path, bytes: &[u8], limits: &Limits) -> Result<Matrix, FileError> {
    parse_with(path, bytes, limits, &Catalogue::builtin())
}

/// [`parse`] against a given set of solvers: the `solver` column names one of
/// `registry` (or `formula`).
pub fn parse_with(
    path: &Path,
    bytes: &[u8],
    limits: &Limits,
    registry: &Catalogue,
) -> Result<Matrix, FileError> {
    parse_text(path, bytes, limits, registry, chunks::PIECE_BYTES).map(|(m, _)| m)
}

/// [`parse_with`], reading a body of more than two pieces of `piece_bytes`
/// on every core ([`chunks`]); also says how many pieces were joined (0
/// when the body was read sequentially).
fn parse_text(
    path: &Path,
    bytes: &[u8],
    limits: &Limits,
    registry: &Catalogue,
    piece_bytes: usize,
) -> Result<(Matrix, usize), FileError> {
    let text = decode(path, bytes)?;
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let dialect = dialect::of(text).map_err(|e| {
        FileError::new(path, e.message)
            .at(Location {
                line: e.line,
                column: 0,
                source_line: source_line_of(text, e.line).to_string(),
                width: 0,
            })
            .help(e.help)
    })?;
    let mut parser = Parser::new(
        path,
        Source::Text {
            text,
            delimiter: dialect.delimiter,
        },
        dialect,
        limits,
        registry,
    );
    parser.piece_bytes = piece_bytes;
    // Hash the file on another core while parsing (SHA-256 of a large file
    // costs as much as reading it).
    let (sha256, parsed) = rayon::join(
        || hex(&Sha256::digest(bytes)),
        || -> Result<Vec<InputColumn>, FileError> {
            parser.directives()?;
            parser.rows()?;
            parser.check_sampling()?;
            parser.columns()
        },
    );
    let columns = parsed?;
    let origin = Origin {
        read_as: dialect.describe(),
        ..Origin::default()
    };
    let pieces = parser.pieces;
    let matrix = parser.into_matrix(file_stem(path), sha256, columns, origin)?;
    Ok((matrix, pieces))
}

/// The file name without its extension: a matrix's name.
pub(crate) fn file_stem(path: &Path) -> String {
    path.file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "matrix".into())
}

pub(crate) fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

/// A swept parameter of a row: its index, its values and each value's case error.
type SweptColumn = (usize, Vec<Option<Value>>, Vec<Option<String>>);

/// A dispersed parameter of a row: its index, its declaration, and its
/// samples (typed, in SI) with each sample's case error; `b` holds Saltelli's
/// second sample when the matrix asks for Sobol' indices.
struct DispersedColumn {
    index: usize,
    declared: Declared,
    a: TypedSamples,
    b: TypedSamples,
}

/// A dispersed cell as read, before its samples are drawn.
struct RawDispersed {
    index: usize,
    /// Header column.
    col: usize,
    conversion: Conversion,
    declared: Declared,
}

/// Samples as the cases get them, and each one's case error.
#[derive(Default)]
struct TypedSamples {
    values: Vec<Option<Value>>,
    errors: Vec<Option<String>>,
}

/// How one header column maps onto one solver's parameters.
#[derive(Debug, Clone, Copy)]
enum Binding {
    /// The `case` or `solver` column.
    Reserved,
    /// Not a parameter of this solver: its cells must be empty.
    Foreign,
    Param {
        index: usize,
        conversion: Conversion,
    },
}

#[derive(Clone)]
struct HeaderColumn {
    name: String,
    unit: Option<String>,
    field: usize,
}

/// What the parser reads records from, for error positions and snippets.
#[derive(Clone, Copy)]
enum Source<'a> {
    /// CSV text: errors point at `file:line:column` and quote the line.
    Text { text: &'a str, delimiter: u8 },
    /// A worksheet: errors point at `book.xlsx[Sheet]!D7` and quote the cell.
    Sheet(&'a workbook::Grid),
}

struct Parser<'a> {
    path: &'a Path,
    source: Source<'a>,
    dialect: Dialect,
    limits: &'a Limits,
    /// The solvers a `solver` cell may name.
    registry: &'a Catalogue,
    directives: Directives,
    warnings: Vec<String>,
    solvers: Vec<SolverRef>,
    /// Per solver (aligned with `solvers`), per header column.
    bindings: Vec<Vec<Binding>>,
    header: Vec<HeaderColumn>,
    cases: Cases,
    sample_groups: Vec<SampleGroup>,
    /// Duplicate detection without copying ids: FNV-1a hash of an id → the
    /// first case with that hash; cases whose hash collides with a different
    /// id are kept in `id_collisions`.
    ids: HashMap<u64, u32>,
    id_collisions: Vec<u32>,
    /// Per-row scratch: which parameters the row gave (reused, no allocation).
    given: Vec<bool>,
    /// Per solver (aligned with `solvers`): which parameters its rows give.
    gives: Vec<Gives>,
    /// Per-row scratch: the row's parameter values (reused).
    values: Vec<Option<Value>>,
    /// 1-based line of the header row.
    header_line_no: u64,
    /// The `# correlation:` target, once the first dispersed row needs it.
    correlation: Option<Option<correlation::Target>>,
    /// Body bytes per piece when a big file is read on every core
    /// ([`chunks`]).
    piece_bytes: usize,
    /// Pieces joined ([`chunks`]): 0 when the body was read sequentially.
    pieces: usize,
    /// For the parser of one piece of a file read on every core: the cases
    /// every piece's sweeps have expanded to so far (the `--max-cases`
    /// budget they share). Such a parser does not check ids for duplicates.
    in_piece: Option<std::sync::Arc<std::sync::atomic::AtomicUsize>>,
}

/// Which parameters the rows of one solver give (a cell that is not empty),
/// for the checks once every row is read ([`Parser::check_given`]).
#[derive(Debug, Clone)]
struct Gives {
    /// Lines of the solver's first and last row, and how many rows it has.
    first_row: u64,
    last_row: u64,
    rows: u64,
    /// Per parameter: the first line whose row gives it.
    first: Vec<Option<u64>>,
}

impl Gives {
    fn new(params: usize) -> Gives {
        Gives {
            first_row: u64::MAX,
            last_row: 0,
            rows: 0,
            first: vec![None; params],
        }
    }

    /// Add the rows of `other` (of the same solver).
    fn join(&mut self, other: &Gives) {
        self.first_row = self.first_row.min(other.first_row);
        self.last_row = self.last_row.max(other.last_row);
        self.rows += other.rows;
        for (a, b) in self.first.iter_mut().zip(&other.first) {
            *a = match (*a, *b) {
                (Some(x), Some(y)) => Some(x.min(y)),
                (x, y) => x.or(y),
            };
        }
    }
}

/// Column positions of `case` and `solver`.
#[derive(Clone, Copy)]
struct Reserved {
    case: usize,
    solver: usize,
}

impl<'a> Parser<'a> {
    fn new(
        path: &'a Path,
        source: Source<'a>,
        dialect: Dialect,
        limits: &'a Limits,
        registry: &'a Catalogue,
    ) -> Self {
        Parser {
            path,
            source,
            dialect,
            limits,
            registry,
            directives: Directives::default(),
            warnings: Vec::new(),
            solvers: Vec::new(),
            bindings: Vec::new(),
            header: Vec::new(),
            cases: Cases::default(),
            sample_groups: Vec::new(),
            ids: HashMap::new(),
            id_collisions: Vec::new(),
            given: Vec::new(),
            gives: Vec::new(),
            values: Vec::new(),
            header_line_no: 1,
            correlation: None,
            piece_bytes: chunks::PIECE_BYTES,
            pieces: 0,
            in_piece: None,
        }
    }

    fn into_matrix(
        self,
        name: String,
        sha256: String,
        columns: Vec<InputColumn>,
        origin: Origin,
    ) -> Result<Matrix, FileError> {
        let (path, source) = (self.path, self.source);
        // A problem at a place in a directive, as a file error: at the
        // line and column of CSV text, or at the directive's cell.
        let located = |l: formulas::Located| {
            let e = match source {
                Source::Sheet(grid) => grid.cell_error(path, l.line, 0, l.message),
                Source::Text { text, .. } => FileError::new(path, l.message).at(Location {
                    line: l.line,
                    column: l.column,
                    source_line: source_line_of(text, l.line).to_string(),
                    width: l.width,
                }),
            };
            match l.help {
                Some(h) => e.help(h),
                None => e,
            }
        };
        let mut directives = self.directives;
        let formulas = formulas::compile(
            &mut directives,
            &self.solvers,
            !self.sample_groups.is_empty(),
        )
        .map_err(located)?;
        let mut warnings = self.warnings;
        let mut unknown_directives = Vec::new();
        for u in &directives.unknown {
            let message = match u.suggestion {
                Some(s) => format!(
                    "`# {}:` is not a directive (did you mean `# {s}:`?); the line is read as a comment",
                    u.word
                ),
                None => format!(
                    "`# {}:` is not a directive; the line is read as a comment",
                    u.word
                ),
            };
            let help = format!(
                "directives: {}; to keep a comment with a colon, start it with `##`",
                directives::KEYS.join(", ")
            );
            warnings.push(format!("line {}: {message}", u.line));
            unknown_directives.push(
                located(formulas::Located {
                    line: u.line,
                    column: u.column,
                    width: u.word.chars().count().max(1),
                    message,
                    help: None,
                })
                .help(help),
            );
        }
        let mut cases = self.cases;
        cases.shrink_to_fit();
        let matrix = Matrix {
            name,
            path: path.to_path_buf(),
            sha256,
            directives,
            warnings,
            solvers: self.solvers,
            columns,
            cases,
            origin,
            sample_groups: self.sample_groups,
            formulas,
            unknown_directives,
        };
        // Names in directives (charts, `# units:`, `# columns:`) must exist.
        if let Err(p) = references::check(&matrix) {
            return Err(located(formulas::Located {
                line: p.at.line,
                column: p.at.column,
                width: p.at.name.chars().count().max(1),
                message: p.message,
                help: Some(p.help),
            }));
        }
        Ok(matrix)
    }

    /// The CSV text (empty for a worksheet).
    fn text(&self) -> &'a str {
        match self.source {
            Source::Text { text, .. } => text,
            Source::Sheet(_) => "",
        }
    }

    /// Byte offset where 1-based line `line` starts.
    fn line_start(&self, line: u64) -> usize {
        if line <= 1 {
            return 0;
        }
        let mut seen = 1;
        for (i, b) in self.text().bytes().enumerate() {
            if b == b'\n' {
                seen += 1;
                if seen == line {
                    return i + 1;
                }
            }
        }
        self.text().len()
    }

    fn source_line(&self, line: u64) -> &'a str {
        let text: &'a str = self.text();
        let rest = &text[self.line_start(line)..];
        let end = rest.find('\n').unwrap_or(rest.len());
        rest[..end].trim_end_matches('\r')
    }

    /// An error pointing at field `field` (0-based) of the record that starts
    /// on line `line`. The field is found quote-aware, so a quoted line break
    /// in an earlier field moves it to its real line.
    fn cell_error(&self, line: u64, field: usize, message: String) -> FileError {
        let delimiter = match self.source {
            Source::Text { delimiter, .. } => char::from(delimiter),
            Source::Sheet(grid) => return grid.cell_error(self.path, line, field, message),
        };
        let start = self.line_start(line);
        let text = &self.text()[start..];
        // Phase 1: where the field starts.
        let mut found = (field == 0).then_some((0usize, line, 1usize));
        let (mut l, mut col, mut idx, mut in_quotes) = (line, 0usize, 0usize, false);
        for (off, c) in text.char_indices() {
            if found.is_some() {
                break;
            }
            col += 1;
            match c {
                '"' => in_quotes = !in_quotes,
                c if c == delimiter && !in_quotes => {
                    idx += 1;
                    if idx == field {
                        found = Some((off + 1, l, col + 1));
                    }
                }
                '\n' if !in_quotes => break,
                '\n' => {
                    l += 1;
                    col = 0;
                }
                _ => {}
            }
        }
        let Some((off, field_line, column)) = found else {
            return self.line_error(line, message);
        };
        // Phase 2: its width on that line.
        let mut width = 0;
        let mut in_quotes = false;
        for c in text[off..].chars() {
            match c {
                '"' => in_quotes = !in_quotes,
                c if c == delimiter && !in_quotes => break,
                '\n' | '\r' => break,
                _ => {}
            }
            width += 1;
        }
        FileError::new(self.path, message).at(Location {
            line: field_line,
            column,
            source_line: self.source_line(field_line).to_string(),
            width: width.max(1),
        })
    }

    /// An error at a name written in a directive: 1-based character
    /// `column` of line `line` (a worksheet shows the directive's row).
    fn name_error(&self, line: u64, column: usize, name: &str, message: String) -> FileError {
        if let Source::Sheet(grid) = self.source {
            return grid.row_error(self.path, line, message);
        }
        FileError::new(self.path, message).at(Location {
            line,
            column,
            source_line: self.source_line(line).to_string(),
            width: name.chars().count().max(1),
        })
    }

    fn line_error(&self, line: u64, message: String) -> FileError {
        if let Source::Sheet(grid) = self.source {
            return grid.row_error(self.path, line, message);
        }
        FileError::new(self.path, message).at(Location {
            line,
            column: 0,
            source_line: self.source_line(line).to_string(),
            width: 0,
        })
    }

    /// Where field `col` of line `line` is, for case-error messages:
    /// `line 3, column 4`, or in a worksheet `cell D3` (`row 3` for the
    /// whole row, `col` = `usize::MAX`).
    fn place(&self, line: u64, col: usize) -> String {
        match (&self.source, col) {
            (Source::Sheet(_), usize::MAX) => format!("row {line}"),
            (Source::Sheet(grid), _) => format!("cell {}", grid.cell_name(line, col)),
            (Source::Text { .. }, usize::MAX) => format!("line {line}"),
            (Source::Text { .. }, _) => format!("line {line}, column {}", col + 1),
        }
    }
}
