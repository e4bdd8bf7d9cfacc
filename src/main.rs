//! The `casebook` command line: options → library calls, nothing else.

use casebook::exit;
use casebook::matrix::Limits;
use casebook::report::{self, ReportOptions};
use casebook::run::{self, RunOptions};
use clap::{Args, CommandFactory, FromArgMatches, Parser, Subcommand, ValueEnum};
use std::io::{IsTerminal, Write as _};
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

/// Batch engineering reports from CSV test matrices.
///
/// Without a subcommand, `casebook` runs `inputs/` and writes `reports/`.
#[derive(Parser)]
#[command(name = "casebook", version)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
    #[command(flatten)]
    run: RunArgs,
    #[command(flatten)]
    global: GlobalArgs,
}

/// Options that work before or after the subcommand.
#[derive(Args, Clone, Copy)]
struct GlobalArgs {
    /// A failed claim makes the run fail (exit 1).
    #[arg(long, global = true)]
    strict: bool,
    /// Print nothing but errors.
    #[arg(short, long, global = true)]
    quiet: bool,
}

#[derive(Subcommand)]
enum Command {
    /// Run matrices and write the report (the default).
    Run(RunArgs),
    /// Parse and validate matrices without solving.
    Check {
        /// Matrix CSV files or folders of them (and `*.solver.toml` declarations).
        #[arg(default_value = "inputs")]
        paths: Vec<PathBuf>,
        #[command(flatten)]
        limits: LimitArgs,
        /// A folder of `*.solver.toml` user-solver declarations, or one such
        /// file (repeatable). `check` reads them and starts no worker.
        #[arg(long = "solvers", value_name = "PATH")]
        solvers: Vec<PathBuf>,
    },
    /// Merge the folders of `run --shard K/N` into one report, identical to
    /// the report of an unsharded run.
    Merge {
        /// Shard folders (all N of them).
        #[arg(required = true)]
        dirs: Vec<PathBuf>,
        #[command(flatten)]
        report: ReportArgs,
    },
    /// Compare two report folders: exit 0 equal within tolerance, 1 different, 2 error.
    Diff(DiffArgs),
    /// List solvers, or show one solver's parameters and outputs.
    Solvers {
        name: Option<String>,
        /// `md` prints the Markdown reference used in the README.
        #[arg(long, value_enum, default_value_t = Format::Text)]
        format: Format,
        /// A folder of `*.solver.toml` user-solver declarations, or one such
        /// file (repeatable): they are listed after the built-ins.
        #[arg(long = "solvers", value_name = "PATH")]
        solvers: Vec<PathBuf>,
    },
}

/// Where and how a report is written (`run` and `merge`).
#[derive(Args, Clone)]
struct ReportArgs {
    /// Output folder (replaced atomically when the run completes).
    #[arg(short, long, default_value = "reports")]
    output: PathBuf,
    /// Override the built-in templates with files from this folder.
    #[arg(long)]
    templates: Option<PathBuf>,
    /// Replace the output folder even if it is not a casebook report.
    #[arg(long)]
    force: bool,
    /// Also write results.xlsx (one sheet per matrix).
    #[arg(long)]
    xlsx: bool,
    /// Also write each matrix's results.json (the results.csv table as JSON).
    #[arg(long)]
    json: bool,
    /// Also write each matrix's results.parquet (the results.csv table as
    /// Apache Parquet, for pandas, polars and DuckDB).
    #[arg(long)]
    parquet: bool,
    /// The dialect of junit.xml: `jenkins` validates against the Jenkins
    /// xUnit plugin's junit-10.xsd (read as well by Jenkins JUnit, Azure
    /// DevOps, CircleCI); `gitlab` adds `file` and `line` to each case, which
    /// GitLab's unit test report shows.
    #[arg(long, value_enum, default_value_t = JunitStyleArg::Jenkins)]
    junit_style: JunitStyleArg,
}

#[derive(Clone, Copy, ValueEnum)]
enum JunitStyleArg {
    Jenkins,
    Gitlab,
}

impl From<JunitStyleArg> for casebook::report::artifacts::JunitStyle {
    fn from(s: JunitStyleArg) -> Self {
        match s {
            JunitStyleArg::Jenkins => Self::Jenkins,
            JunitStyleArg::Gitlab => Self::Gitlab,
        }
    }
}

impl ReportArgs {
    fn options(&self) -> ReportOptions {
        ReportOptions {
            templates: self.templates.clone(),
            force: self.force,
            xlsx: self.xlsx,
            json: self.json,
            parquet: self.parquet,
            junit: self.junit_style.into(),
        }
    }
}

/// Input limits: anything larger is refused before it can exhaust memory.
#[derive(Args, Clone)]
struct LimitArgs {
    /// Largest matrix file read, in bytes.
    #[arg(long, value_name = "BYTES", default_value_t = Limits::default().max_file_bytes)]
    max_file_bytes: u64,
    /// Largest single cell, in bytes.
    #[arg(long, value_name = "BYTES", default_value_t = Limits::default().max_cell_bytes)]
    max_cell_bytes: usize,
    /// Most cases one matrix may expand to.
    #[arg(long, value_name = "N", default_value_t = Limits::default().max_cases)]
    max_cases: usize,
    /// Largest inflated part (zip entry) of an .xlsx/.xlsm/.ods workbook, in bytes.
    #[arg(long, value_name = "BYTES", default_value_t = Limits::default().max_part_bytes)]
    max_part_bytes: u64,
    /// Largest inflated .xlsx/.xlsm/.ods workbook (all its parts), in bytes.
    #[arg(long, value_name = "BYTES", default_value_t = Limits::default().max_inflated_bytes)]
    max_inflated_bytes: u64,
    /// Most used cells of one worksheet.
    #[arg(long, value_name = "N", default_value_t = Limits::default().max_sheet_cells)]
    max_sheet_cells: u64,
    /// Most cells of the grid of an .xls or .ods sheet (read whole): first to last used row, column A to the last used column.
    #[arg(long, value_name = "N", default_value_t = Limits::default().max_grid_cells)]
    max_grid_cells: u64,
}

impl LimitArgs {
    fn limits(&self) -> Limits {
        Limits {
            max_file_bytes: self.max_file_bytes,
            max_cell_bytes: self.max_cell_bytes,
            max_cases: self.max_cases,
            max_part_bytes: self.max_part_bytes,
            max_inflated_bytes: self.max_inflated_bytes,
            max_sheet_cells: self.max_sheet_cells,
            max_grid_cells: self.max_grid_cells,
        }
    }
}

#[derive(Args)]
struct DiffArgs {
    /// The baseline report folder.
    old: PathBuf,
    /// The report folder to check against it.
    new: PathBuf,
    /// Relative tolerance for every number.
    #[arg(long, default_value_t = casebook::diff::DEFAULT_RTOL)]
    rtol: f64,
    /// Absolute tolerance for every number.
    #[arg(long, default_value_t = casebook::diff::DEFAULT_ATOL)]
    atol: f64,
    /// Per-column tolerance, COLUMN=RTOL or COLUMN=RTOL,ATOL (repeatable).
    #[arg(long = "tol", value_name = "COLUMN=RTOL[,ATOL]")]
    tol: Vec<String>,
    /// A file of per-column tolerances: one `COLUMN RTOL [ATOL]` per line.
    #[arg(long, value_name = "FILE")]
    tol_file: Option<PathBuf>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = DiffFormat::Text)]
    format: DiffFormat,
    /// Also write an HTML diff page (summary, examples, old and new curves
    /// overlaid) and the full list of differences (differences.csv) into DIR.
    #[arg(long, value_name = "DIR")]
    html: Option<PathBuf>,
    /// Write the full list of differences as CSV (matrix, case, kind,
    /// column, old, new, abs, rel, message).
    #[arg(long, value_name = "FILE")]
    csv: Option<PathBuf>,
    /// Example rows per column (largest first) and groups per list.
    #[arg(long, visible_alias = "limit", value_name = "N", default_value_t = casebook::diff::DEFAULT_EXAMPLES)]
    rows: usize,
    /// List every difference after the summary (text, md, json).
    #[arg(long)]
    all: bool,
    /// How cases are matched: by id, or by row and input values (numbers
    /// equal within a relative 1e-12), for a sweep whose grid changed.
    #[arg(long, value_enum, default_value_t = DiffAlign::Id)]
    align: DiffAlign,
}

#[derive(Clone, Copy, ValueEnum)]
enum DiffAlign {
    Id,
    Inputs,
}

#[derive(Clone, Copy, ValueEnum)]
enum DiffFormat {
    Text,
    Md,
    Json,
}

#[derive(Clone, Copy, ValueEnum)]
enum Format {
    Text,
    Md,
}

#[derive(Args, Clone)]
struct RunArgs {
    /// Matrix CSV files or folders of them (and `*.solver.toml` declarations).
    #[arg(default_value = "inputs")]
    paths: Vec<PathBuf>,
    /// A folder of `*.solver.toml` user-solver declarations, or one such
    /// file (repeatable; declarations among the paths are read too).
    #[arg(long = "solvers", value_name = "PATH")]
    solvers: Vec<PathBuf>,
    #[command(flatten)]
    report: ReportArgs,
    /// Worker threads (default: one per core).
    #[arg(short, long)]
    jobs: Option<usize>,
    /// Also run the readable matrices when some files cannot be read (exit 2
    /// at the end; case errors never stop a run).
    #[arg(long)]
    keep_going: bool,
    #[command(flatten)]
    limits: LimitArgs,
    /// Compute only shard K of N (cases chosen by a stable hash of their id)
    /// and write partial results for `casebook merge`; `auto` takes K and N
    /// from GitLab (CI_NODE_INDEX/CI_NODE_TOTAL), Slurm job arrays
    /// (SLURM_ARRAY_TASK_*) or Kubernetes Indexed Jobs (JOB_COMPLETION_INDEX
    /// with --shards N).
    #[arg(long, value_name = "K/N|auto")]
    shard: Option<casebook::shard::ShardSpec>,
    /// The shard count N for `--shard auto` where the scheduler does not say
    /// it (Kubernetes Indexed Jobs: the Job's `completions`).
    #[arg(long, value_name = "N", requires = "shard")]
    shards: Option<u64>,
    /// Units the pages and charts show where no `# units:` directive chooses:
    /// `auto` (inputs in their header's unit; outputs in US customary when
    /// every unit the header writes is, else SI), `si`, or `us` (US
    /// customary: ft, ft/s, lbf, slug, lbf/ft², °F, Btu/(hr ft²) …).
    /// results.csv and results.json stay in SI.
    #[arg(long, value_enum, default_value_t = UnitsArg::Auto)]
    units: UnitsArg,
}

#[derive(Clone, Copy, ValueEnum)]
enum UnitsArg {
    Auto,
    Si,
    Us,
}

impl From<UnitsArg> for casebook::units::UnitSystem {
    fn from(u: UnitsArg) -> Self {
        match u {
            UnitsArg::Auto => Self::Auto,
            UnitsArg::Si => Self::Si,
            UnitsArg::Us => Self::Us,
        }
    }
}

fn main() -> ExitCode {
    let matches = Cli::command().get_matches();
    let cli = Cli::from_arg_matches(&matches).unwrap_or_else(|e| e.exit());
    if cli.command.is_some()
        && let Some(stray) = stray_run_option(&matches)
    {
        eprintln!(
            "error: `{stray}` is an option of `run`; put it after the subcommand (only --strict and --quiet go anywhere)"
        );
        return ExitCode::from(exit::USAGE);
    }
    casebook::interrupt::install();
    let g = cli.global;
    let code = match cli.command {
        Some(Command::Run(args)) => run_command(args, g),
        None => run_command(cli.run, g),
        Some(Command::Check {
            paths,
            limits,
            solvers,
        }) => check_command(&paths, &solvers, &limits.limits(), g.strict),
        Some(Command::Solvers {
            name,
            format,
            solvers,
        }) => solvers_command(name.as_deref(), format, &solvers),
        Some(Command::Diff(args)) => diff_command(&args),
        Some(Command::Merge { dirs, report }) => merge_command(&dirs, &report, g),
    };
    // No worker of a user solver outlives the run.
    casebook::solvers::user::shutdown_all();
    ExitCode::from(code)
}

/// An option of the default `run` given before a subcommand, where it would
/// be silently ignored (`casebook -o out diff A B`).
fn stray_run_option(matches: &clap::ArgMatches) -> Option<String> {
    Cli::command()
        .get_arguments()
        .filter(|a| !a.is_global_set())
        .find(|a| {
            matches.value_source(a.get_id().as_str())
                == Some(clap::parser::ValueSource::CommandLine)
        })
        .map(|a| match a.get_long() {
            Some(l) => format!("--{l}"),
            None => a.get_id().to_string(),
        })
}

/// A message of ours for the terminal: control characters in the names and
/// values it quotes are shown as escapes (`\x1b`), its line breaks kept.
fn shown(message: impl std::fmt::Display) -> String {
    casebook::report::escape::terminal_lines(&message.to_string())
}

/// A name or value from the input (a file or sheet name, a case id), for the
/// terminal: every control character escaped, line breaks too.
fn from_input(text: &str) -> String {
    casebook::report::escape::terminal(text)
}

fn print_file_errors(errors: &[casebook::matrix::FileError]) {
    for e in errors {
        eprintln!("{}\n", shown(e));
    }
}

/// Find and parse the matrices, printing every file error. `None` when the
/// paths themselves are unusable.
/// Discover and read the matrices of `paths`, printing file errors and
/// warnings. With `strict`, a warning about the file itself (a `# word:`
/// line that is no directive) is a file error.
fn load_inputs(
    paths: &[PathBuf],
    solver_paths: &[PathBuf],
    limits: &Limits,
    strict: bool,
) -> Option<(
    Vec<casebook::matrix::Matrix>,
    Vec<casebook::matrix::FileError>,
)> {
    let (catalogue, mut errors) = match user_solvers(paths, solver_paths) {
        Ok(c) => c,
        Err(e) => {
            print_file_errors(&[e]);
            return None;
        }
    };
    let files = match run::discover(paths) {
        Ok(f) => f,
        Err(e) => {
            print_file_errors(&[e]);
            return None;
        }
    };
    let (mut matrices, matrix_errors) = run::load_all_with(&files, limits, &catalogue);
    errors.extend(matrix_errors);
    if casebook::interrupt::requested() {
        eprintln!("interrupted: nothing was written");
        std::process::exit(i32::from(exit::INTERRUPTED));
    }
    if strict {
        let (bad, good): (Vec<_>, Vec<_>) = matrices
            .into_iter()
            .partition(|m| !m.unknown_directives.is_empty());
        matrices = good;
        for m in bad {
            errors.extend(m.unknown_directives);
        }
    }
    print_file_errors(&errors);
    for m in &matrices {
        for w in &m.warnings {
            eprintln!(
                "warning: {}: {}",
                from_input(&m.source_name()),
                from_input(w)
            );
        }
    }
    Some((matrices, errors))
}

/// The solvers of the run: the built-ins and the user solvers declared
/// among `paths` and in `solver_paths` (each with as many workers as
/// worker threads, unless it says), and the declarations' file errors.
fn user_solvers(
    paths: &[PathBuf],
    solver_paths: &[PathBuf],
) -> Result<
    (
        casebook::solvers::Catalogue,
        Vec<casebook::matrix::FileError>,
    ),
    casebook::matrix::FileError,
> {
    use casebook::solvers::{Catalogue, user};
    let files = user::discover(paths, solver_paths)?;
    let (solvers, errors) = user::load(&files, rayon::current_num_threads());
    Ok((Catalogue::with_declared(user::refs(&solvers)), errors))
}

fn progress_bar(total: u64) -> Option<indicatif::ProgressBar> {
    let interactive = std::io::stderr().is_terminal() && std::env::var_os("CI").is_none();
    if !interactive || total < 2_000 {
        return None;
    }
    let bar = indicatif::ProgressBar::new(total);
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "{spinner} solving {pos}/{len} cases [{bar:40}] {eta}",
        )
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
        .progress_chars("=> "),
    );
    Some(bar)
}

fn run_command(args: RunArgs, g: GlobalArgs) -> u8 {
    let start = Instant::now();
    if let Some(j) = args.jobs {
        if j == 0 {
            eprintln!("error: --jobs must be at least 1");
            return exit::USAGE;
        }
        if let Err(e) = rayon::ThreadPoolBuilder::new()
            .num_threads(j)
            .build_global()
        {
            eprintln!("error: cannot start {j} worker threads: {e}");
            return exit::USAGE;
        }
    }
    let Some((matrices, errors)) =
        load_inputs(&args.paths, &args.solvers, &args.limits.limits(), g.strict)
    else {
        return exit::USAGE;
    };
    if !errors.is_empty() && !args.keep_going {
        eprintln!(
            "error: {} matrix file(s) could not be read; nothing was solved and no report was written",
            errors.len()
        );
        return exit::USAGE;
    }
    if let Some(spec) = args.shard {
        let shard = match spec.resolve(args.shards, |k| std::env::var(k).ok()) {
            Ok(s) => s,
            Err(e) => {
                eprintln!("error: {}", shown(e));
                return exit::USAGE;
            }
        };
        return shard_command(matrices, &files_of(&args.paths), &args, g, shard);
    }
    let total: u64 = matrices.iter().map(|m| m.cases.len() as u64).sum();
    let bar = progress_bar(total);
    let tick = |n: u64| {
        if let Some(b) = &bar {
            b.inc(n);
        }
    };
    let options = RunOptions {
        strict: g.strict,
        keep_going: args.keep_going,
        units: args.units.into(),
    };
    let result = run::solve_all(matrices, errors, options, &tick, report::figure_errors);
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    if casebook::interrupt::requested() {
        eprintln!(
            "interrupted: nothing was written; {} is unchanged",
            from_input(&args.report.output.display().to_string())
        );
        return exit::INTERRUPTED;
    }
    if let Err(e) = report::write(&result, &args.report.output, &args.report.options()) {
        eprintln!("error: {}", shown(&e));
        return if matches!(e, report::ReportError::Interrupted) {
            exit::INTERRUPTED
        } else {
            exit::USAGE
        };
    }
    let code = result.exit_code();
    if let Some(path) = std::env::var_os("GITHUB_STEP_SUMMARY").filter(|p| !p.is_empty())
        && let Err(e) = casebook::ci::append_step_summary(
            std::path::Path::new(&path),
            &casebook::report::artifacts::summary(&result),
        )
    {
        eprintln!(
            "warning: cannot append to GITHUB_STEP_SUMMARY: {}",
            shown(e)
        );
    }
    if std::env::var_os("GITHUB_ACTIONS").is_some() {
        print!("{}", casebook::ci::github_annotations(&result));
    }
    if !g.quiet || code != exit::OK {
        use casebook::claims::Status;
        let pass = result.notes_with(Status::Pass);
        let checks = if result.claims.iter().any(|c| c.user.is_some()) {
            format!(
                "; checks: {} pass, {} fail",
                result.checks_with(Status::Pass),
                result.failed_checks()
            )
        } else {
            String::new()
        };
        let differ = result.notes_with(Status::Differs);
        // The Notes' claims only when a matrix opted in to some.
        let claims = if result.claims.iter().any(|c| c.user.is_none()) {
            format!(
                "; claims: {pass} pass, {} fail, {differ} differ",
                result.notes_with(Status::Fail)
            )
        } else {
            String::new()
        };
        eprintln!(
            "wrote {}: {} cases, {} ok, {} failed{claims}{checks} ({:.2} s)",
            from_input(&args.report.output.join("index.html").display().to_string()),
            result.case_count(),
            result.case_count() - result.error_count(),
            result.error_count(),
            start.elapsed().as_secs_f64()
        );
        for c in result
            .claims
            .iter()
            .filter(|c| c.status == casebook::claims::Status::Fail)
        {
            let what = match &c.user {
                Some(_) => format!("check failed: {} ({})", c.id, c.source),
                None => "claim failed".to_string(),
            };
            eprintln!(
                "{what}: {} — {}",
                from_input(c.statement),
                from_input(&c.detail)
            );
        }
    }
    // The results of a big run take a noticeable time to free; the process
    // is about to exit, so let the OS reclaim them.
    std::mem::forget(result);
    code
}

/// The matrix files of the run, as `run` discovers them (for the shard manifest).
fn files_of(paths: &[PathBuf]) -> Vec<PathBuf> {
    run::discover(paths).unwrap_or_default()
}

fn shard_command(
    matrices: Vec<casebook::matrix::Matrix>,
    files: &[PathBuf],
    args: &RunArgs,
    g: GlobalArgs,
    shard: casebook::shard::Shard,
) -> u8 {
    let options = RunOptions {
        strict: g.strict,
        keep_going: args.keep_going,
        units: args.units.into(),
    };
    let parts = casebook::shard::solve_shard(matrices, shard, &|_| {});
    if let Err(e) = casebook::shard::write_shard(
        &parts,
        files,
        &options,
        shard,
        &args.report.output,
        args.report.force,
    ) {
        eprintln!("error: {}", shown(e));
        return exit::USAGE;
    }
    let (n, failed) = parts
        .iter()
        .fold((0, 0), |(n, f), p| (n + p.len(), f + p.failed()));
    if !g.quiet || failed > 0 {
        eprintln!(
            "wrote shard {shard} to {}: {n} cases, {failed} failed (merge the shards with `casebook merge`)",
            from_input(&args.report.output.display().to_string())
        );
    }
    if failed > 0 { exit::FAILED } else { exit::OK }
}

fn merge_command(dirs: &[PathBuf], args: &ReportArgs, g: GlobalArgs) -> u8 {
    let mut result = match casebook::shard::merge(dirs, &Limits::default()) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("error: {}", shown(e));
            return exit::USAGE;
        }
    };
    result.options.strict = g.strict;
    let output = &args.output;
    if let Err(e) = report::write(&result, output, &args.options()) {
        eprintln!("error: {}", shown(&e));
        return exit::USAGE;
    }
    let code = result.exit_code();
    if !g.quiet || code != exit::OK {
        eprintln!(
            "merged {} shards into {}: {} cases, {} failed",
            dirs.len(),
            from_input(&output.join("index.html").display().to_string()),
            result.case_count(),
            result.error_count()
        );
    }
    code
}

fn check_command(paths: &[PathBuf], solvers: &[PathBuf], limits: &Limits, strict: bool) -> u8 {
    let Some((matrices, errors)) = load_inputs(paths, solvers, limits, strict) else {
        return exit::USAGE;
    };
    let mut case_errors = 0;
    for m in &matrices {
        let bad = m.cases.errors().count();
        case_errors += bad;
        println!(
            "{}: {} cases{}",
            from_input(&m.source_name()),
            m.cases.len(),
            if bad > 0 {
                format!(", {bad} with invalid values")
            } else {
                String::new()
            }
        );
        for (i, error) in m.cases.errors().take(20) {
            println!("  {}: {}", from_input(m.cases.id(i)), from_input(error));
        }
    }
    if !errors.is_empty() {
        exit::USAGE
    } else if case_errors > 0 {
        exit::FAILED
    } else {
        exit::OK
    }
}

fn diff_command(a: &DiffArgs) -> u8 {
    use casebook::diff;
    let mut tol = diff::Tolerances {
        rtol: a.rtol,
        atol: a.atol,
        ..diff::Tolerances::default()
    };
    if !(a.rtol >= 0.0 && a.atol >= 0.0 && a.rtol.is_finite() && a.atol.is_finite()) {
        eprintln!("error: --rtol and --atol must be finite and ≥ 0");
        return exit::USAGE;
    }
    if let Some(f) = &a.tol_file {
        let text = match std::fs::read_to_string(f) {
            Ok(t) => t,
            Err(e) => {
                eprintln!(
                    "error: cannot read {}: {}",
                    from_input(&f.display().to_string()),
                    shown(e)
                );
                return exit::USAGE;
            }
        };
        if let Err(e) = tol.add_file(&text) {
            eprintln!(
                "error: {}: {}",
                from_input(&f.display().to_string()),
                shown(e)
            );
            return exit::USAGE;
        }
    }
    for t in &a.tol {
        if let Err(e) = tol.add_override(t) {
            eprintln!("error: {}", shown(&e));
            return exit::USAGE;
        }
    }
    let (old, new) = match (diff::read::read(&a.old), diff::read::read(&a.new)) {
        (Ok(o), Ok(n)) => (o, n),
        (Err(e), _) | (_, Err(e)) => {
            eprintln!("error: {}", shown(&e));
            return exit::USAGE;
        }
    };
    let opts = diff::Options {
        tol,
        align: match a.align {
            DiffAlign::Id => diff::Align::Id,
            DiffAlign::Inputs => diff::Align::Inputs,
        },
        examples: a.rows,
    };
    match diff_outputs(a, &old, &new, &opts) {
        Ok(true) => exit::OK,
        Ok(false) => exit::FAILED,
        Err(e) => {
            eprintln!("error: {}", shown(&e));
            exit::USAGE
        }
    }
}

/// Compare, write the full list where asked (`--csv`, `--html`, or a
/// temporary file for `--all`) and print the chosen format; `true` when
/// the reports are equal within tolerance.
fn diff_outputs(
    a: &DiffArgs,
    old: &casebook::diff::read::ReportData,
    new: &casebook::diff::read::ReportData,
    opts: &casebook::diff::Options,
) -> Result<bool, String> {
    use casebook::diff;
    if let Some(dir) = &a.html {
        std::fs::create_dir_all(dir).map_err(|e| {
            format!(
                "cannot create {}: {e}",
                from_input(&dir.display().to_string())
            )
        })?;
    }
    let html_list = a.html.as_ref().map(|d| d.join("differences.csv"));
    // `--all` reads the list back: a temporary one when no other is asked for.
    let scratch = if a.all && a.csv.is_none() && html_list.is_none() {
        Some(tempfile::NamedTempFile::new().map_err(|e| format!("a temporary file: {e}"))?)
    } else {
        None
    };
    let path = a
        .csv
        .clone()
        .or_else(|| html_list.clone())
        .or_else(|| scratch.as_ref().map(|f| f.path().to_path_buf()));
    let mut list = path
        .as_deref()
        .map(diff::list::FullList::create)
        .transpose()
        .map_err(|e| e.to_string())?;
    let d = diff::compare(old, new, opts, list.as_mut()).map_err(|e| e.to_string())?;
    if let Some(list) = list {
        list.finish().map_err(|e| e.to_string())?;
    }
    let same = |x: &PathBuf, y: &PathBuf| matches!((x.canonicalize(), y.canonicalize()), (Ok(p), Ok(q)) if p == q);
    if let (Some(from), Some(to)) = (&a.csv, &html_list)
        && !same(from, to)
    {
        std::fs::copy(from, to).map_err(|e| format!("cannot write {}: {e}", to.display()))?;
    }
    let all = if a.all { path.as_deref() } else { None };
    let stdout = std::io::stdout();
    let mut out = std::io::BufWriter::new(stdout.lock());
    match a.format {
        DiffFormat::Text => {
            let colour = std::io::stdout().is_terminal() && std::env::var_os("NO_COLOR").is_none();
            diff::render::text(&d, colour, a.rows, all, &mut out)?
        }
        DiffFormat::Md => {
            let md = diff::render::markdown(&d, a.rows, all)?;
            out.write_all(md.as_bytes())
                .map_err(|e| format!("writing the diff: {e}"))?
        }
        DiffFormat::Json => diff::render::json(&d, all, &mut out)?,
    }
    out.flush().map_err(|e| format!("writing the diff: {e}"))?;
    if let Some(dir) = &a.html {
        diff::render::html(&d, dir, a.rows)?;
    }
    Ok(d.is_empty())
}

fn solvers_command(name: Option<&str>, format: Format, solver_paths: &[PathBuf]) -> u8 {
    let (catalogue, errors) = match user_solvers(&[], solver_paths) {
        Ok(c) => c,
        Err(e) => {
            print_file_errors(&[e]);
            return exit::USAGE;
        }
    };
    if !errors.is_empty() {
        print_file_errors(&errors);
        return exit::USAGE;
    }
    let declared = catalogue.declared();
    match (name, format) {
        (None, Format::Text) => print!("{}", casebook::reference::list_with(declared)),
        (None, Format::Md) => print!("{}", casebook::reference::markdown_all()),
        (Some(n), f) => match catalogue.find(n) {
            Some(s) => match f {
                Format::Text => print!("{}", casebook::reference::text(&*s)),
                Format::Md => print!("{}", casebook::reference::markdown(&*s)),
            },
            None => {
                let known = catalogue.names();
                let hint = casebook::suggest::did_you_mean(n, known.iter().map(String::as_str));
                eprintln!(
                    "error: unknown solver `{}`; {hint}known solvers: {}",
                    from_input(n),
                    known.join(", ")
                );
                return exit::USAGE;
            }
        },
    }
    exit::OK
}
