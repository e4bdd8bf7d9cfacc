//! Rows: directives, then one case per record (a row with sweeps or
//! distributions expands to several), case ids and their duplicates, and the
//! checks that look at a whole record (mixed delimiters, sampling).

use super::*;

impl<'a> Parser<'a> {
    pub(super) fn directives(&mut self) -> Result<(), FileError> {
        for (i, line) in self.text().lines().enumerate() {
            let trimmed = line.trim_start();
            if trimmed.is_empty() {
                continue;
            }
            let Some(rest) = trimmed.strip_prefix('#') else {
                break;
            };
            // Character column of `rest` in the line: the indent and the `#`.
            let base = line.chars().count() - rest.chars().count() + 1;
            self.directive(rest, i as u64 + 1, base)?;
        }
        Ok(())
    }

    /// One directive (the text after `#`) on line or row `n`; `base` is the
    /// 1-based character column where `rest` starts.
    pub(super) fn directive(&mut self, rest: &str, n: u64, base: usize) -> Result<(), FileError> {
        if let Err(msg) = directives::parse_line_at(&mut self.directives, rest, n, base) {
            let e = match self.source {
                Source::Sheet(_) => self.cell_error(n, 0, format!("bad directive: {msg}")),
                Source::Text { .. } => self.line_error(n, format!("bad directive: {msg}")),
            };
            return Err(e);
        }
        if let Some(samples) = self.directives.samples
            && samples > self.limits.max_cases
        {
            return Err(self
                .line_error(
                    n,
                    format!(
                        "bad directive: {samples} samples is over the limit of {} cases",
                        self.limits.max_cases
                    ),
                )
                .help("use fewer samples or split the matrix"));
        }
        Ok(())
    }

    pub(super) fn rows(&mut self) -> Result<(), FileError> {
        if let Some((line, column)) = unclosed_quote(self.text()) {
            return Err(FileError::new(self.path, "a quoted field is never closed")
                .at(Location {
                    line,
                    column,
                    source_line: self.source_line(line).to_string(),
                    width: 1,
                })
                .help("close the field with a double quote; a quote inside a field is written twice (\"\"), and a field holding a quote must be quoted"));
        }
        let bytes: &'a [u8] = self.text().as_bytes();
        let mut reserved = None;
        let body = self.read_records(bytes, 0, 1, Until::Header, &mut reserved)?;
        if let Some(r) = reserved
            && !self.rows_in_parallel(bytes, body, &r)
        {
            self.read_records(bytes, body.next, body.line, Until::End, &mut reserved)?;
        }
        self.finish(reserved.is_some())
    }

    /// Read the records of `bytes` from byte `from` (where a record may
    /// start, on line `line`) until `until`, each through [`Self::record`].
    /// Returns where the first record not read starts.
    pub(super) fn read_records(
        &mut self,
        bytes: &'a [u8],
        from: usize,
        line: u64,
        until: Until,
        reserved: &mut Option<Reserved>,
    ) -> Result<Stopped, FileError> {
        // Line numbers come from byte offsets (the csv crate's own line count
        // is off for CRLF files), counted incrementally: O(bytes read) in all.
        let (mut counted_byte, mut counted_line) = (from, line);
        let mut reader = csv::ReaderBuilder::new()
            .has_headers(false)
            .flexible(true)
            .comment(Some(b'#'))
            .delimiter(self.dialect.delimiter)
            .from_reader(&bytes[from..]);
        let mut record = csv::StringRecord::new();
        loop {
            let more = reader.read_record(&mut record).map_err(|e| {
                let byte = e
                    .position()
                    .map_or(0, |p| from + p.byte() as usize)
                    .min(bytes.len());
                let line = count_newlines(&bytes[..byte]) + 1;
                self.line_error(line, format!("cannot read CSV: {e}"))
                    .help("fields with commas, quotes or line breaks must be enclosed in double quotes; a quote inside is written twice (\"\")")
            })?;
            if !more {
                return Ok(Stopped {
                    next: bytes.len(),
                    line: counted_line + count_newlines(&bytes[counted_byte..]),
                });
            }
            // A big file takes seconds to read: let Ctrl-C stop it promptly.
            if self.cases.len().is_multiple_of(65_536) && crate::interrupt::requested() {
                return Err(FileError::new(self.path, "interrupted"));
            }
            // The reader's position is where it started looking: skip the line
            // ends, blank lines and `#` comment lines it passed over.
            let byte = record_start(
                bytes,
                record
                    .position()
                    .map_or(counted_byte, |p| from + p.byte() as usize)
                    .clamp(counted_byte, bytes.len()),
            );
            counted_line += count_newlines(&bytes[counted_byte..byte]);
            counted_byte = byte;
            if let Until::Before(stop) = until
                && byte >= stop
            {
                return Ok(Stopped {
                    next: byte,
                    line: counted_line,
                });
            }
            self.record(&record, counted_line, reserved)?;
            if matches!(until, Until::Header) && reserved.is_some() {
                let next = (from + reader.position().byte() as usize).min(bytes.len());
                return Ok(Stopped {
                    next,
                    line: counted_line + count_newlines(&bytes[counted_byte..next]),
                });
            }
        }
    }

    /// One record (a CSV record or a worksheet row) on line or row `line`:
    /// the header if none was read yet, else a row of cases.
    pub(super) fn record<R: Record>(
        &mut self,
        record: &R,
        line: u64,
        reserved: &mut Option<Reserved>,
    ) -> Result<(), FileError> {
        let too_big = (0..record.len()).find(|&i| match record.field(i) {
            Field::Text(t) => t.len() > self.limits.max_cell_bytes,
            _ => false,
        });
        if let Some(field) = too_big {
            return Err(self
                .cell_error(
                    line,
                    field,
                    format!(
                        "cell of {} bytes is over the limit of {} bytes",
                        record.field(field).text().len(),
                        self.limits.max_cell_bytes
                    ),
                )
                .help(
                    "a cell holds one value or a sweep; check the file is the matrix you meant",
                ));
        }
        if (0..record.len()).all(|i| record.field(i).is_blank()) {
            return Ok(());
        }
        match reserved {
            None => *reserved = Some(self.header(record, line)?),
            Some(r) => self.row(record, line, r)?,
        }
        Ok(())
    }

    /// After the last record: a header and at least one case were read.
    pub(super) fn finish(&self, has_header: bool) -> Result<(), FileError> {
        if !has_header {
            return Err(FileError::new(self.path, "the file has no header row")
                .help("a matrix needs a header row with `case` and `solver` columns"));
        }
        if self.cases.is_empty() {
            return Err(self
                .line_error(
                    self.header_line_no,
                    "the file has a header but no cases".into(),
                )
                .help("add one row per case below the header"));
        }
        Ok(())
    }

    pub(super) fn row<R: Record>(
        &mut self,
        record: &R,
        line: u64,
        r: &Reserved,
    ) -> Result<(), FileError> {
        if record.len() != self.header.len() {
            if let Some(e) = self.mixed_delimiters(record, line) {
                return Err(e);
            }
            return Err(self
                .line_error(
                    line,
                    format!(
                        "row has {} fields but the header has {}",
                        record.len(),
                        self.header.len()
                    ),
                )
                .help("every row needs one field per header column (empty fields are fine: `a,,c`); quote fields that contain commas"));
        }
        let id = self.reserved_text(record, line, r.case)?;
        let id = id.trim();
        if id.is_empty() {
            return Err(self
                .cell_error(line, r.case, "empty case id".into())
                .help("every row needs a unique `case` id"));
        }
        let solver_name = self.reserved_text(record, line, r.solver)?;
        let solver_name = solver_name.trim();
        if solver_name.is_empty() {
            return Err(self
                .cell_error(line, r.solver, "empty solver name".into())
                .help("name the solver for this row, e.g. `parachute.linear`"));
        }
        let s = self.solver_index(solver_name, line, r.solver)?;
        // Borrow the solver without cloning its `Arc`: parallel readers
        // would otherwise contend for one reference count on every row.
        let solvers = std::mem::take(&mut self.solvers);
        let mut values = std::mem::take(&mut self.values);
        let done = self.row_cases(record, line, r, id, s, &*solvers[s], &mut values);
        self.solvers = solvers;
        self.values = values;
        done
    }

    /// The cases of a row of solver `s` (`solver`), whose id is `id`;
    /// `values` is scratch.
    #[allow(clippy::too_many_arguments)]
    fn row_cases<R: Record>(
        &mut self,
        record: &R,
        line: u64,
        r: &Reserved,
        id: &str,
        s: usize,
        solver: &dyn crate::solver::Solver,
        values: &mut Vec<Option<Value>>,
    ) -> Result<(), FileError> {
        let specs = solver.params();
        values.clear();
        values.resize(specs.len(), None);
        let mut given = std::mem::take(&mut self.given);
        given.clear();
        given.resize(specs.len(), false);
        let mut error: Option<String> = None;
        let mut sweeps: Vec<SweptColumn> = Vec::new();
        let mut dispersed: Vec<RawDispersed> = Vec::new();
        for (col, binding) in self.bindings[s].iter().enumerate() {
            let field = record.field(col);
            match *binding {
                Binding::Reserved => {}
                Binding::Foreign => {
                    if !field.is_blank() {
                        return Err(self
                            .cell_error(
                                line,
                                col,
                                format!(
                                    "`{}` is not a parameter of {}",
                                    self.header[col].name,
                                    solver.name()
                                ),
                            )
                            .help(format!(
                                "{}parameters of {}: {}; leave this cell empty",
                                crate::suggest::did_you_mean(
                                    &self.header[col].name,
                                    specs.iter().map(|p| &*p.name)
                                ),
                                solver.name(),
                                param_names(specs)
                            )));
                    }
                }
                Binding::Param { index, conversion } => {
                    if field.is_blank() {
                        continue;
                    }
                    given[index] = true;
                    let spec = &specs[index];
                    let cell = match field {
                        Field::Text(t) => self.decimal_point(t.trim(), spec, line, col)?,
                        typed => {
                            let (v, e) = self.typed_cell(&typed, spec, conversion, line, col)?;
                            values[index] = v;
                            if error.is_none() {
                                error = e;
                            }
                            continue;
                        }
                    };
                    let cell: &str = &cell;
                    if distribution::is_distribution(cell) {
                        dispersed.push(self.dispersed(cell, spec, index, conversion, line, col)?);
                    } else if sweep::is_sweep(cell) {
                        let items = sweep::expand(cell, self.limits.max_cases).map_err(|e| {
                            self.cell_error(
                                line,
                                col,
                                format!("malformed sweep {}: {}", error::quote(cell), e.message),
                            )
                            .help(e.help)
                        })?;
                        let mut vals = Vec::with_capacity(items.len());
                        let mut errs = Vec::with_capacity(items.len());
                        for item in &items {
                            let (v, e) = self.typed(item.raw(), spec, conversion, line, col)?;
                            vals.push(v);
                            errs.push(e);
                        }
                        sweeps.push((index, vals, errs));
                    } else {
                        let (v, e) = self.typed(Raw::Text(cell), spec, conversion, line, col)?;
                        values[index] = v;
                        if error.is_none() {
                            error = e;
                        }
                    }
                }
            }
        }
        for (i, spec) in specs.iter().enumerate() {
            if given[i] {
                continue;
            }
            match spec.presence {
                Presence::Default(v) => values[i] = Some(v),
                Presence::Required if error.is_none() => {
                    error = Some(format!(
                        "missing required value `{}` ({}): {}",
                        spec.name,
                        self.place(line, usize::MAX),
                        spec.doc
                    ));
                }
                _ => {}
            }
        }
        self.note_given(s, line, &given);
        self.given = given;
        let dispersed = self.draw(dispersed, id, specs, line)?;
        let sobol = !dispersed.is_empty() && self.directives.sensitivity == SensitivityKind::Sobol;
        if sweeps.is_empty() && dispersed.is_empty() {
            self.push_case(id, line, s, values, error, r)?;
            return Ok(());
        }
        let samples = if dispersed.is_empty() {
            1
        } else {
            self.directives.samples.unwrap_or(1)
        };
        // Cases per sweep point: the sample, and Saltelli's B and one block
        // per dispersed input for Sobol' indices.
        let blocks = if sobol { dispersed.len() + 2 } else { 1 };
        let total = sweeps
            .iter()
            .try_fold(samples, |acc, (_, v, _)| acc.checked_mul(v.len()))
            .and_then(|t| t.checked_mul(blocks))
            .filter(|&t| self.within_max_cases(t));
        let Some(total) = total else {
            return Err(self
                .line_error(
                    line,
                    format!(
                        "the sweeps and samples of this row expand to more than {} cases",
                        self.limits.max_cases
                    ),
                )
                .help("reduce the sweep counts or samples, or split the row"));
        };
        let points = total / (samples * blocks);
        let block_width = dispersed.len().to_string().len();
        let widths: Vec<usize> = sweeps
            .iter()
            .map(|(_, v, _)| v.len().to_string().len())
            .collect();
        let sample_width = samples.to_string().len().max(5);
        let mut idx = vec![0usize; sweeps.len()];
        let mut point_id = String::with_capacity(id.len() + 16);
        let mut case_id = String::with_capacity(id.len() + 24);
        // Scratch reused for every point and sample (no allocation per case).
        let mut vals = values.clone();
        let mut sample = values.clone();
        for _ in 0..points {
            let mut err = error.clone();
            point_id.clear();
            point_id.push_str(id);
            for (k, (param, options, errs)) in sweeps.iter().enumerate() {
                vals[*param] = options[idx[k]];
                if err.is_none() {
                    err.clone_from(&errs[idx[k]]);
                }
                use std::fmt::Write;
                let _ = write!(point_id, ".{:0w$}", idx[k] + 1, w = widths[k]);
            }
            if dispersed.is_empty() {
                self.push_case(&point_id, line, s, &vals, err, r)?;
            } else {
                self.sample_groups.push(SampleGroup {
                    row: point_id.clone(),
                    line,
                    solver: s,
                    first: self.cases.len(),
                    count: samples,
                    inputs: dispersed.iter().map(|d| d.index).collect(),
                    declared: dispersed.iter().map(|d| d.declared.clone()).collect(),
                    sobol,
                });
                // The sample A (`.s00001`), then with Sobol' indices B
                // (`.b00001`) and A with input k from B (`.ab<k>.s00001`).
                let saltelli = if sobol { dispersed.len() + 1 } else { 0 };
                for block in 0..=saltelli {
                    for j in 0..samples {
                        sample.copy_from_slice(&vals);
                        let mut sample_err = err.clone();
                        for (k, d) in dispersed.iter().enumerate() {
                            let from_b = block == 1 || (block >= 2 && k == block - 2);
                            let t = if from_b { &d.b } else { &d.a };
                            sample[d.index] = t.values[j];
                            if sample_err.is_none() {
                                sample_err.clone_from(&t.errors[j]);
                            }
                        }
                        case_id.clear();
                        case_id.push_str(&point_id);
                        use std::fmt::Write;
                        let _ = match block {
                            0 => write!(case_id, ".s{:0w$}", j + 1, w = sample_width),
                            1 => write!(case_id, ".b{:0w$}", j + 1, w = sample_width),
                            _ => write!(
                                case_id,
                                ".ab{:0v$}.s{:0w$}",
                                block - 1,
                                j + 1,
                                v = block_width,
                                w = sample_width
                            ),
                        };
                        self.push_case(&case_id, line, s, &sample, sample_err, r)?;
                    }
                }
            }
            for k in (0..idx.len()).rev() {
                idx[k] += 1;
                if idx[k] < sweeps[k].1.len() {
                    break;
                }
                idx[k] = 0;
            }
        }
        Ok(())
    }

    /// Record that the row on `line` of solver `s` gives the parameters
    /// marked in `given`.
    fn note_given(&mut self, s: usize, line: u64, given: &[bool]) {
        if self.gives.len() <= s {
            self.gives.resize_with(s + 1, || Gives::new(0));
        }
        let g = &mut self.gives[s];
        if g.rows == 0 {
            *g = Gives::new(given.len());
        }
        g.first_row = g.first_row.min(line);
        g.last_row = g.last_row.max(line);
        g.rows += 1;
        for (first, &given) in g.first.iter_mut().zip(given) {
            if given && first.is_none() {
                *first = Some(line);
            }
        }
    }

    /// Read a distribution cell and draw its sample (in the column's unit;
    /// [`Self::draw`] correlates and types the row's samples).
    pub(super) fn dispersed(
        &self,
        cell: &str,
        spec: &ParamSpec,
        index: usize,
        conversion: Conversion,
        line: u64,
        col: usize,
    ) -> Result<RawDispersed, FileError> {
        if !matches!(&spec.kind, ParamKind::Number(_)) {
            return Err(self
                .cell_error(
                    line,
                    col,
                    format!("`{}` is not a real-valued parameter and cannot be dispersed", spec.name),
                )
                .help("distributions apply to real-valued parameters; list the values as a sweep instead, e.g. `1;2;3`"));
        }
        let dist = distribution::parse(cell).map_err(|e| {
            self.cell_error(
                line,
                col,
                format!("bad distribution {}: {}", error::quote(cell), e.message),
            )
            .help(e.help)
        })?;
        if self.directives.samples.is_none() {
            return Err(self
                .cell_error(
                    line,
                    col,
                    format!("distribution {} but no `# samples:` directive", error::quote(cell)),
                )
                .help("add a line `# samples: N` (e.g. `# samples: 1000`) above the header; `# seed: S` and `# sampling: random|lhs` are optional"));
        }
        let unit = match (&self.header[col].unit, &spec.kind) {
            (Some(u), _) => u.clone(),
            (None, ParamKind::Number(d)) => d.default_unit.to_string(),
            (None, _) => String::new(),
        };
        Ok(RawDispersed {
            index,
            col,
            conversion,
            declared: Declared {
                distribution: dist,
                unit,
                conversion,
            },
        })
    }

    /// Draw the samples of a row's dispersed cells: the sample, reordered to
    /// the `# correlation:` targets (Iman–Conover), and with `# sensitivity:
    /// sobol` Saltelli's second sample; then typed and converted to SI (a
    /// sample outside the parameter's range is that case's error).
    pub(super) fn draw(
        &mut self,
        raw: Vec<RawDispersed>,
        row: &str,
        specs: &[ParamSpec],
        line: u64,
    ) -> Result<Vec<DispersedColumn>, FileError> {
        if raw.is_empty() {
            return Ok(Vec::new());
        }
        let n = self.directives.samples.unwrap_or(1);
        let seed = self.directives.seed.unwrap_or(distribution::DEFAULT_SEED);
        let sampling = self.directives.sampling;
        let sobol = self.directives.sensitivity == SensitivityKind::Sobol;
        let names: Vec<&str> = raw.iter().map(|d| &*specs[d.index].name).collect();
        let mut a: Vec<Vec<f64>> = raw
            .iter()
            .zip(&names)
            .map(|(d, name)| {
                distribution::samples(&d.declared.distribution, seed, row, name, n, sampling)
            })
            .collect();
        if let Some(target) = self.correlation_target()?
            && let Some((positions, rank)) = target.restricted(&names)
        {
            let mut columns: Vec<Vec<f64>> = positions
                .iter()
                .map(|&p| std::mem::take(&mut a[p]))
                .collect();
            let keyed: Vec<&str> = positions.iter().map(|&p| names[p]).collect();
            correlation::impose(&mut columns, &keyed, &rank, seed, row);
            for (&p, c) in positions.iter().zip(columns) {
                a[p] = c;
            }
        }
        let mut out = Vec::with_capacity(raw.len());
        for ((d, name), draws) in raw.into_iter().zip(&names).zip(a) {
            let spec = &specs[d.index];
            let typed_a = self.typed_samples(&draws, spec, d.conversion, line, d.col)?;
            let typed_b = if sobol {
                let b = distribution::samples_of(
                    distribution::Block::B,
                    &d.declared.distribution,
                    seed,
                    row,
                    name,
                    n,
                    sampling,
                );
                self.typed_samples(&b, spec, d.conversion, line, d.col)?
            } else {
                TypedSamples::default()
            };
            out.push(DispersedColumn {
                index: d.index,
                declared: d.declared,
                a: typed_a,
                b: typed_b,
            });
        }
        Ok(out)
    }

    fn typed_samples(
        &self,
        draws: &[f64],
        spec: &ParamSpec,
        conversion: Conversion,
        line: u64,
        col: usize,
    ) -> Result<TypedSamples, FileError> {
        let mut t = TypedSamples {
            values: Vec::with_capacity(draws.len()),
            errors: Vec::with_capacity(draws.len()),
        };
        for &x in draws {
            let (v, e) = self.typed(Raw::Number(x), spec, conversion, line, col)?;
            t.values.push(v);
            t.errors.push(e);
        }
        Ok(t)
    }

    /// The `# correlation:` target, checked once (a file error at the
    /// directives' lines when it is no correlation matrix), and whether
    /// `# sensitivity: sobol` may be used with it.
    fn correlation_target(&mut self) -> Result<Option<&correlation::Target>, FileError> {
        if self.correlation.is_none() {
            let target = correlation::target(&self.directives.correlations).map_err(|e| {
                self.line_error(e.line, format!("bad directive: {}", e.message))
                    .help(e.help)
            })?;
            if target.is_some() && self.directives.sensitivity == SensitivityKind::Sobol {
                let line = self.directives.sensitivity_line.unwrap_or(1);
                return Err(self
                    .line_error(
                        line,
                        "bad directive: Sobol' indices assume independent inputs, and `# correlation:` makes them dependent".into(),
                    )
                    .help("drop `# sensitivity: sobol` (the rank measures, Spearman and PRCC, remain) or the `# correlation:` lines"));
            }
            self.correlation = Some(target);
        }
        Ok(self.correlation.as_ref().and_then(Option::as_ref))
    }

    /// Checks once all rows are read: `# design:` names an output of a solver
    /// of this matrix; `# samples:` without distribution cells is a warning.
    pub(super) fn check_sampling(&mut self) -> Result<(), FileError> {
        for d in &self.directives.design {
            let known = self.directives.lets.iter().any(|l| l.name == d.output)
                || self.solvers.iter().any(|s| {
                    s.outputs().iter().any(|o| {
                        o.name == d.output
                            || d.output == crate::format::results::qualified(s.name(), &o.name)
                    })
                });
            if !known {
                let outputs: Vec<&str> = self
                    .solvers
                    .iter()
                    .flat_map(|s| s.outputs().iter().map(|o| &*o.name))
                    .collect();
                return Err(self
                    .line_error(
                        d.line,
                        format!(
                            "bad directive: design output `{}` is not an output of this matrix",
                            d.output
                        ),
                    )
                    .help(format!("outputs: {}", outputs.join(", "))));
            }
        }
        self.check_correlations()?;
        if self.directives.sensitivity == SensitivityKind::Sobol && self.sample_groups.is_empty() {
            self.warnings.push(
                "`# sensitivity: sobol` is given but no cell holds a distribution (e.g. `normal:MEAN:SD`)"
                    .into(),
            );
        }
        if self.directives.samples.is_some() && self.sample_groups.is_empty() {
            self.warnings.push(
                "`# samples:` is given but no cell holds a distribution (e.g. `normal:MEAN:SD`)"
                    .into(),
            );
        }
        Ok(())
    }

    /// Every `# correlation:` names header columns that some row disperses
    /// together (the target itself is checked when the first row is drawn).
    fn check_correlations(&mut self) -> Result<(), FileError> {
        self.correlation_target()?;
        let specs = self.directives.correlations.clone();
        for c in &specs {
            for (name, column) in [(&c.a, c.columns.0), (&c.b, c.columns.1)] {
                if !self.header.iter().any(|h| h.name == *name) {
                    let names = self.header.iter().map(|h| h.name.as_str());
                    let hint = crate::suggest::did_you_mean(name, names);
                    return Err(self
                        .name_error(c.line, column, name, format!("bad directive: `# correlation:` names `{name}`, which is not a column of this matrix")) 
                        .help(format!("{hint}a correlation joins two columns whose cells hold distributions")));
                }
            }
            let together = self.sample_groups.iter().any(|g| {
                let solver = &self.solvers[g.solver];
                let named = |n: &str| g.inputs.iter().any(|&p| solver.params()[p].name == n);
                named(&c.a) && named(&c.b)
            });
            if !together {
                return Err(self
                    .name_error(
                        c.line,
                        c.columns.0,
                        &c.a,
                        format!(
                            "bad directive: no row disperses both `{}` and `{}`, so there is nothing to correlate",
                            c.a, c.b
                        ),
                    )
                    .help("give both columns distributions (e.g. `normal:MEAN:SD`) in the rows to correlate"));
            }
        }
        Ok(())
    }

    /// Whether `t` more cases stay within `--max-cases`. The parser of a
    /// piece counts its own cases and every piece's sweeps (its own twice:
    /// an overestimate only sends the file to the sequential reader).
    fn within_max_cases(&self, t: usize) -> bool {
        let others = self.in_piece.as_ref().map_or(0, |shared| {
            shared.fetch_add(t, std::sync::atomic::Ordering::Relaxed)
        });
        self.cases.len().saturating_add(others).saturating_add(t) <= self.limits.max_cases
    }

    pub(super) fn push_case(
        &mut self,
        id: &str,
        line: u64,
        solver: usize,
        values: &[Option<Value>],
        error: Option<String>,
        r: &Reserved,
    ) -> Result<(), FileError> {
        if self.in_piece.is_none()
            && let Some(first) = self.duplicate_of(id)
        {
            let first = self.cases.line(first as usize);
            return Err(self
                .cell_error(
                    line,
                    r.case,
                    format!(
                        "duplicate case id {} (first used on line {first})",
                        error::quote(id)
                    ),
                )
                .help("case ids must be unique within a matrix (sweep rows add `.i.j` suffixes)"));
        }
        self.cases.push(id, line, solver, values, error);
        Ok(())
    }

    /// The index of an earlier case with this id, recording the id otherwise.
    pub(super) fn duplicate_of(&mut self, id: &str) -> Option<u32> {
        let next = self.cases.len() as u32;
        let h = crate::format::fnv1a(id.as_bytes());
        match self.ids.entry(h) {
            std::collections::hash_map::Entry::Vacant(e) => {
                e.insert(next);
                None
            }
            std::collections::hash_map::Entry::Occupied(e) => {
                let first = *e.get();
                if self.cases.id(first as usize) == id {
                    return Some(first);
                }
                let earlier = self
                    .id_collisions
                    .iter()
                    .copied()
                    .find(|&c| self.cases.id(c as usize) == id);
                if earlier.is_none() {
                    self.id_collisions.push(next);
                }
                earlier
            }
        }
    }

    /// A CSV row with a single field where the header has several, because
    /// it separates fields the other way: the first line that disagrees.
    pub(super) fn mixed_delimiters<R: Record>(&self, record: &R, line: u64) -> Option<FileError> {
        let Source::Text { delimiter, .. } = self.source else {
            return None;
        };
        if record.len() != 1 || self.header.len() < 2 {
            return None;
        }
        let (other, ours, theirs) = match delimiter {
            b';' => (',', "`;`-separated", "comma-separated"),
            b',' => (';', "comma-separated", "`;`-separated"),
            _ => return None,
        };
        if !record.field(0).text().contains(other) {
            return None;
        }
        Some(
            self.line_error(
                line,
                format!("line {line} is {theirs}, but the header is {ours}: the file mixes two conventions"),
            )
            .help("save the whole file with one convention; `# delimiter: ;` and `# decimal: ,` declare the European one"),
        )
    }
}
