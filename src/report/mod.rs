//! The report folder: results → files. See the "Report folder" contract in
//! DESIGN.md. Results writing ([`results`]), charts ([`charts`]) and pages
//! ([`pages`]) are kept apart; this module only orchestrates them and makes the
//! write atomic: everything goes to a temporary sibling folder that replaces
//! the old report only when complete.

pub mod artifacts;
pub mod charts;
pub mod dispersion;
pub mod dispersion_charts;
pub mod dispersion_figures;
pub mod dispersion_tables;
pub mod display;
pub mod escape;
/// Page numbers live with the other number formats ([`crate::format::number`]).
pub mod pages;
pub mod parquet;
pub mod results;
pub use crate::stats;
pub mod table;
pub mod xlsx;

use crate::format;
use crate::format::folder_name;
use crate::run::Run;
use std::fs;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

/// How to write a report.
#[derive(Debug, Clone, Default)]
pub struct ReportOptions {
    /// Override the built-in templates with files from this folder.
    pub templates: Option<PathBuf>,
    /// Replace an existing output folder even if it is not a casebook report.
    pub force: bool,
    /// Also write `results.xlsx`.
    pub xlsx: bool,
    /// Also write each matrix's `results.json`.
    pub json: bool,
    /// Also write each matrix's `results.parquet`.
    pub parquet: bool,
    /// The dialect of `junit.xml`.
    pub junit: artifacts::JunitStyle,
}

/// Why a report could not be written.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    #[error("cannot write {path}: {source}")]
    Io { path: PathBuf, source: io::Error },
    #[error("{0}")]
    Template(String),
    #[error("interrupted; the previous report is unchanged")]
    Interrupted,
    #[error("writing results.xlsx: {0}")]
    Xlsx(String),
    #[error(
        "{0} exists and is not a casebook report (no manifest.json); refusing to replace it (use --force, or choose another -o folder)"
    )]
    NotAReport(PathBuf),
}

pub(crate) fn io_err(path: &Path) -> impl FnOnce(io::Error) -> ReportError + '_ {
    move |source| ReportError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// `SOURCE_DATE_EPOCH` as a UTC date-time, when set (reproducible builds).
pub fn generated_time() -> Option<String> {
    let secs: i64 = std::env::var("SOURCE_DATE_EPOCH")
        .ok()?
        .trim()
        .parse()
        .ok()?;
    let days = secs.div_euclid(86_400);
    let rem = secs.rem_euclid(86_400);
    // Civil-from-days (H. Hinnant's algorithm).
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    Some(format!(
        "{y:04}-{m:02}-{d:02}T{:02}:{:02}:{:02}Z",
        rem / 3600,
        rem % 3600 / 60,
        rem % 60
    ))
}

pub(crate) fn write_file(path: &Path, bytes: &[u8]) -> Result<(), ReportError> {
    fs::write(path, bytes).map_err(io_err(path))
}

/// Write items `0..n` in order, formatted in parallel pieces of `piece`
/// items by `format(range)`: a window of pieces per thread is formatted at a
/// time and written before the next, so memory stays a few pieces per core
/// and the bytes are those of one sequential writer (each piece's text
/// depends on its items alone).
pub(crate) fn write_pieces_in_order(
    w: &mut impl Write,
    n: usize,
    piece: usize,
    format: impl Fn(std::ops::Range<usize>) -> Vec<u8> + Sync,
) -> io::Result<()> {
    use rayon::prelude::*;
    let piece = piece.max(1);
    let window = piece * 4 * rayon::current_num_threads().max(1);
    for start in (0..n).step_by(window) {
        let end = (start + window).min(n);
        let pieces: Vec<Vec<u8>> = (start..end)
            .step_by(piece)
            .collect::<Vec<_>>()
            .into_par_iter()
            .map(|from| format(from..(from + piece).min(end)))
            .collect();
        for bytes in &pieces {
            w.write_all(bytes)?;
        }
    }
    Ok(())
}

pub(crate) fn write_with(
    path: &Path,
    f: impl FnOnce(&mut BufWriter<fs::File>) -> io::Result<()>,
) -> Result<(), ReportError> {
    let file = fs::File::create(path).map_err(io_err(path))?;
    let mut w = BufWriter::with_capacity(1 << 20, file);
    f(&mut w).and_then(|()| w.flush()).map_err(io_err(path))
}

/// The charts of one matrix, written into `sub`: its `# chart:` lines, or
/// without any its automatic figures ([`charts::automatic`]).
fn write_charts(
    r: &crate::batch::MatrixResults,
    sub: &Path,
    units: &display::DisplayUnits,
) -> Result<pages::Figures, ReportError> {
    let mut figures = pages::Figures::default();
    let declared = &r.matrix.directives.charts;
    for (k, spec) in declared.iter().enumerate() {
        match charts::prepare(r, spec, units) {
            Ok(data) => write_chart(&mut figures, sub, &data, spec, k, None)?,
            Err(e) => figures.errors.push(e),
        }
    }
    match charts::automatic::automatic(r) {
        charts::automatic::Automatic::None => {}
        charts::automatic::Automatic::Charts { specs, .. } => {
            for (j, spec) in specs.iter().enumerate() {
                match charts::prepare(r, spec, units) {
                    Ok(data) => {
                        let line = Some(spec.directive());
                        write_chart(&mut figures, sub, &data, spec, declared.len() + j, line)?;
                    }
                    Err(e) => {
                        figures.automatic = Some(pages::AutomaticNote::NotDrawn(format!(
                            "The automatic figure {} was not drawn: {}",
                            spec.title,
                            e.split_once(": ").map_or(e.as_str(), |(_, why)| why)
                        )));
                    }
                }
            }
        }
        charts::automatic::Automatic::Suggest { swept, line } => {
            figures.automatic = Some(pages::AutomaticNote::Suggest { swept, line });
        }
    }
    Ok(figures)
}

/// Render one prepared chart as `chart-N.svg` (and its data as
/// `chart-N.json`), N counting the figures of the page.
fn write_chart(
    figures: &mut pages::Figures,
    sub: &Path,
    data: &charts::ChartData,
    spec: &crate::matrix::directives::ChartSpec,
    k: usize,
    automatic: Option<String>,
) -> Result<(), ReportError> {
    let svg = charts::render(data).map_err(ReportError::Template)?;
    let n = k + 1;
    let file = format!("chart-{n}.svg");
    write_file(&sub.join(&file), svg.as_bytes())?;
    let json = serde_json::to_string(data).unwrap_or_default();
    write_file(&sub.join(format!("chart-{n}.json")), json.as_bytes())?;
    figures.charts.push(pages::ChartRef {
        file,
        title: spec.title.clone(),
        spec: k,
        automatic,
    });
    Ok(())
}

/// The charts and the HTML page of matrix `mi`.
fn write_page(
    env: &minijinja::Environment<'_>,
    run: &Run,
    mi: usize,
    groups: &[dispersion::GroupStats],
    sub: &Path,
    generated: Option<&str>,
) -> Result<pages::Figures, ReportError> {
    let r = &run.matrices[mi];
    let units = display::DisplayUnits::resolve(r, run.options.units);
    let mut figures = write_charts(r, sub, &units)?;
    let section = dispersion_charts::write_section(r, groups, &units, sub)?.map(|s| {
        figures.dispersion = s.files;
        s.context
    });
    let page = pages::matrix_page(env, run, mi, &figures, &units, section, generated)
        .map_err(ReportError::Template)?;
    write_file(&sub.join("index.html"), page.as_bytes())?;
    Ok(figures)
}

/// Write the whole report of `run` into `out`, atomically.
pub fn write(run: &Run, out: &Path, opts: &ReportOptions) -> Result<(), ReportError> {
    write_atomically(out, opts.force, |tmp| write_into(run, tmp, opts))
}

/// Fill a temporary sibling folder of `out` with `fill`, then move it into
/// place; on any error the temporary folder is removed and `out` is untouched.
/// An existing `out` that is neither empty nor holds a `manifest.json` is
/// refused unless `force`.
pub fn write_atomically(
    out: &Path,
    force: bool,
    fill: impl FnOnce(&Path) -> Result<(), ReportError>,
) -> Result<(), ReportError> {
    if out.exists() && !force {
        let is_report = out.join(format::MANIFEST).is_file();
        let empty = fs::read_dir(out)
            .map(|mut d| d.next().is_none())
            .unwrap_or(false);
        if !is_report && !empty {
            return Err(ReportError::NotAReport(out.to_path_buf()));
        }
    }
    let parent = match out.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    fs::create_dir_all(&parent).map_err(io_err(&parent))?;
    let base = out
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "reports".into());
    remove_stale_temporaries(&parent, &base);
    let tmp = parent.join(format!(".{base}.tmp-{}", std::process::id()));
    if tmp.exists() {
        fs::remove_dir_all(&tmp).map_err(io_err(&tmp))?;
    }
    fs::create_dir(&tmp).map_err(io_err(&tmp))?;
    let filled = fill(&tmp).and_then(|()| {
        if crate::interrupt::requested() {
            Err(ReportError::Interrupted)
        } else {
            Ok(())
        }
    });
    if let Err(e) = filled {
        let _ = fs::remove_dir_all(&tmp);
        return Err(e);
    }
    swap_into_place(&tmp, out, &parent, &base)
}

/// Remove `.BASE.tmp-PID` / `.BASE.old-PID` folders left by a run that was
/// killed (its process no longer exists).
fn remove_stale_temporaries(parent: &Path, base: &str) {
    let Ok(entries) = fs::read_dir(parent) else {
        return;
    };
    for e in entries.flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        let pid = [format!(".{base}.tmp-"), format!(".{base}.old-")]
            .iter()
            .find_map(|p| {
                name.strip_prefix(p.as_str())
                    .and_then(|rest| rest.parse::<u32>().ok())
            });
        if let Some(pid) = pid
            && pid != std::process::id()
            && !process_alive(pid)
        {
            let _ = fs::remove_dir_all(e.path());
        }
    }
}

#[cfg(unix)]
fn process_alive(pid: u32) -> bool {
    let Ok(pid) = libc::pid_t::try_from(pid) else {
        return false;
    };
    // SAFETY: kill with signal 0 sends nothing; it only checks for the process.
    unsafe {
        libc::kill(pid, 0) == 0
            || std::io::Error::last_os_error().raw_os_error() == Some(libc::EPERM)
    }
}

#[cfg(not(unix))]
fn process_alive(_pid: u32) -> bool {
    true
}

/// Replace `out` by `tmp`. On Linux the two folders are exchanged in one
/// atomic `renameat2(RENAME_EXCHANGE)`, so `out` is at every instant either the
/// complete old report or the complete new one, even under SIGKILL; the old
/// report, now at `tmp`, is then removed. Elsewhere the old report is moved
/// aside first and removed only after the new one is in place.
fn swap_into_place(tmp: &Path, out: &Path, parent: &Path, base: &str) -> Result<(), ReportError> {
    if !out.exists() {
        return fs::rename(tmp, out).map_err(io_err(out));
    }
    #[cfg(target_os = "linux")]
    if exchange(tmp, out).is_ok() {
        return fs::remove_dir_all(tmp).map_err(io_err(tmp));
    }
    let old = parent.join(format!(".{base}.old-{}", std::process::id()));
    if old.exists() {
        fs::remove_dir_all(&old).map_err(io_err(&old))?;
    }
    fs::rename(out, &old).map_err(io_err(out))?;
    if let Err(e) = fs::rename(tmp, out) {
        let _ = fs::rename(&old, out);
        return Err(io_err(out)(e));
    }
    fs::remove_dir_all(&old).map_err(io_err(&old))
}

/// Atomically exchange two paths (Linux ≥ 3.15; falls back when unsupported).
#[cfg(target_os = "linux")]
fn exchange(a: &Path, b: &Path) -> std::io::Result<()> {
    use std::ffi::CString;
    use std::os::unix::ffi::OsStrExt;
    let a = CString::new(a.as_os_str().as_bytes())?;
    let b = CString::new(b.as_os_str().as_bytes())?;
    // SAFETY: both are valid NUL-terminated paths; AT_FDCWD resolves them
    // relative to the working directory like every other path here.
    let r = unsafe {
        libc::renameat2(
            libc::AT_FDCWD,
            a.as_ptr(),
            libc::AT_FDCWD,
            b.as_ptr(),
            libc::RENAME_EXCHANGE,
        )
    };
    if r == 0 {
        Ok(())
    } else {
        Err(std::io::Error::last_os_error())
    }
}

fn write_into(run: &Run, dir: &Path, opts: &ReportOptions) -> Result<(), ReportError> {
    let generated = generated_time();
    let generated = generated.as_deref();
    let env = pages::environment(opts.templates.as_deref()).map_err(ReportError::Template)?;
    let mut figures = Vec::with_capacity(run.matrices.len());
    for (mi, r) in run.matrices.iter().enumerate() {
        if crate::interrupt::requested() {
            return Err(ReportError::Interrupted);
        }
        let sub = dir.join(folder_name(&r.matrix.name));
        fs::create_dir(&sub).map_err(io_err(&sub))?;
        // The data files and the page are independent: write them on
        // separate cores (formatting a million rows of floats dominates).
        let groups = dispersion::analyse(r);
        let ((csv, (json, parquet)), page) = rayon::join(
            || {
                rayon::join(
                    || write_with(&sub.join(format::RESULTS_CSV), |w| results::write_csv(r, w)),
                    || {
                        let json = if opts.json {
                            write_with(&sub.join(format::RESULTS_JSON), |w| {
                                results::write_json(r, w)
                            })
                        } else {
                            Ok(())
                        };
                        let parquet = if opts.parquet {
                            write_with(&sub.join(format::RESULTS_PARQUET), |w| {
                                parquet::write_parquet(r, w)
                            })
                        } else {
                            Ok(())
                        };
                        (json, parquet)
                    },
                )
            },
            || write_page(&env, run, mi, &groups, &sub, generated),
        );
        csv?;
        json?;
        parquet?;
        figures.push(page?);
        write_with(&sub.join(format::RESULTS_SCHEMA), |w| {
            results::write_schema(r, w)
        })?;
        // A user solver's workers' stderr (not part of the deterministic
        // report: `diff` reads results, not logs).
        for (solver, log) in &r.solver_logs {
            let path = sub.join(format!("{}.stderr.log", folder_name(solver)));
            fs::write(&path, log).map_err(io_err(&path))?;
        }
        if !groups.is_empty() {
            write_with(&sub.join("stats.csv"), |w| {
                dispersion::write_stats_csv(&groups, w)
            })?;
            write_with(&sub.join("sensitivity.csv"), |w| {
                dispersion::write_sensitivity_csv(&groups, w)
            })?;
            write_with(&sub.join("inputs.csv"), |w| {
                dispersion::write_inputs_csv(&groups, w)
            })?;
            if groups.iter().any(|g| !g.sobol.is_empty()) {
                write_with(&sub.join("sobol.csv"), |w| {
                    dispersion::write_sobol_csv(&groups, w)
                })?;
            }
            if groups.iter().any(|g| g.correlation.is_some()) {
                write_with(&sub.join("correlation.csv"), |w| {
                    dispersion::write_correlation_csv(&groups, w)
                })?;
            }
            if groups.iter().any(|g| !g.convergence.is_empty()) {
                write_with(&sub.join("convergence.csv"), |w| {
                    dispersion::write_convergence_csv(&groups, w)
                })?;
            }
        }
    }
    let index = pages::index(&env, run, &figures, generated).map_err(ReportError::Template)?;
    write_file(&dir.join("index.html"), index.as_bytes())?;
    if opts.xlsx {
        let bytes = xlsx::workbook(run).map_err(|e| ReportError::Xlsx(e.to_string()))?;
        write_file(&dir.join("results.xlsx"), &bytes)?;
    }
    let css = pages::stylesheet(&env).map_err(ReportError::Template)?;
    write_file(&dir.join("style.css"), css.as_bytes())?;
    write_file(
        &dir.join(format::MANIFEST),
        artifacts::manifest(run, generated).as_bytes(),
    )?;
    write_file(
        &dir.join("junit.xml"),
        artifacts::junit(run, generated, opts.junit).as_bytes(),
    )?;
    write_file(&dir.join("summary.md"), artifacts::summary(run).as_bytes())?;
    Ok(())
}

/// The charts of `matrices` that cannot be drawn (see
/// [`crate::run::Run::figure_errors`]); the run's [`crate::run::FigureCheck`].
pub fn figure_errors(
    matrices: &[crate::batch::MatrixResults],
    units: crate::units::UnitSystem,
) -> Vec<(usize, String)> {
    let mut out = Vec::new();
    for (k, m) in matrices.iter().enumerate() {
        if m.matrix.directives.charts.is_empty() {
            continue;
        }
        let units = display::DisplayUnits::resolve(m, units);
        for spec in &m.matrix.directives.charts {
            if let Err(e) = charts::prepare(m, spec, &units) {
                out.push((k, e));
            }
        }
    }
    out
}
