//! The header row: column names and units, the reserved `case` and
//! `solver` columns, each solver bound to the columns on first use, and the
//! matrix's input columns once every row is read.

use super::*;

impl<'a> Parser<'a> {
    pub(super) fn header<R: Record>(
        &mut self,
        record: &R,
        line: u64,
    ) -> Result<Reserved, FileError> {
        self.header_line_no = line;
        let mut seen: HashMap<String, usize> = HashMap::new();
        for field in 0..record.len() {
            let raw = match record.field(field) {
                Field::Text(t) => Cow::Borrowed(t),
                Field::Number(v) => Cow::Owned(fmt_num(v)),
                other => {
                    return Err(self
                        .cell_error(
                            line,
                            field,
                            format!("a header cell holds {}", other.describe()),
                        )
                        .help("header cells hold column names as text, e.g. `altitude [ft]`"));
                }
            };
            let raw = raw.trim();
            let (name, unit) = match raw.find('[') {
                Some(open) if raw.ends_with(']') => (
                    raw[..open].trim().to_string(),
                    Some(raw[open + 1..raw.len() - 1].trim().to_string()),
                ),
                _ if raw.contains('[') || raw.contains(']') => {
                    return Err(self
                        .cell_error(
                            line,
                            field,
                            format!("cannot read column header {}", error::quote(raw)),
                        )
                        .help("write a unit in brackets after the name, e.g. `altitude [ft]`"));
                }
                _ => (raw.to_string(), None),
            };
            if name.is_empty() {
                return Err(self
                    .cell_error(line, field, format!("column {} has no name", field + 1))
                    .help("every header cell needs a column name"));
            }
            if let Some(first) = seen.insert(name.clone(), field) {
                return Err(self
                    .cell_error(
                        line,
                        field,
                        format!(
                            "column `{name}` appears twice (columns {} and {})",
                            first + 1,
                            field + 1
                        ),
                    )
                    .help("each column name may appear once"));
            }
            self.header.push(HeaderColumn { name, unit, field });
        }
        let find = |n: &str| self.header.iter().position(|h| h.name == n);
        let (Some(case), Some(solver)) = (find("case"), find("solver")) else {
            let missing: Vec<&str> = ["case", "solver"]
                .into_iter()
                .filter(|n| find(n).is_none())
                .collect();
            return Err(self
                .line_error(
                    line,
                    format!("the header has no `{}` column", missing.join("` or `")),
                )
                .help("the header row must name a `case` column (unique id) and a `solver` column, e.g. `case,solver,n,tf_T`"));
        };
        for r in [case, solver] {
            if self.header[r].unit.is_some() {
                return Err(self
                    .cell_error(
                        line,
                        r,
                        format!("column `{}` takes no unit", self.header[r].name),
                    )
                    .help("remove the brackets"));
            }
        }
        Ok(Reserved { case, solver })
    }

    /// The solver index for a solver name, binding the header on first use.
    pub(super) fn solver_index(
        &mut self,
        name: &str,
        line: u64,
        field: usize,
    ) -> Result<usize, FileError> {
        if let Some(i) = self.solvers.iter().position(|s| s.name() == name) {
            return Ok(i);
        }
        let found = if name == crate::solvers::formula::NAME {
            Some(self.formula_solver()?)
        } else {
            self.registry.find(name)
        };
        let Some(solver) = found else {
            let known = self.registry.names();
            let hint = crate::suggest::did_you_mean(name, known.iter().map(String::as_str));
            return Err(self
                .cell_error(
                    line,
                    field,
                    format!("unknown solver {}", error::quote(name)),
                )
                .help(format!(
                    "{hint}known solvers: {} (`casebook solvers` lists them)",
                    known.join(", ")
                )));
        };
        let header_line = self.header_line();
        let mut binding = Vec::with_capacity(self.header.len());
        for h in &self.header {
            if h.name == "case" || h.name == "solver" {
                binding.push(Binding::Reserved);
                continue;
            }
            let Some(index) = solver.params().iter().position(|p| p.name == h.name) else {
                binding.push(Binding::Foreign);
                continue;
            };
            let conversion = match solver.params()[index].kind {
                ParamKind::Number(dim) => units::conversion(h.unit.as_deref().unwrap_or(""), dim)
                    .map_err(|e| {
                    self.cell_error(header_line, h.field, format!("column `{}`: {e}", h.name))
                        .help(format!(
                            "{}`{}` of {} is a {}; write e.g. `{} [{}]`",
                            e.did_you_mean(),
                            h.name,
                            solver.name(),
                            dim.name,
                            h.name,
                            dim.common_units.first().copied().unwrap_or(dim.si_unit)
                        ))
                })?,
                _ => {
                    if let Some(u) = h.unit.as_deref().filter(|u| !u.is_empty() && *u != "-") {
                        return Err(self
                            .cell_error(
                                header_line,
                                h.field,
                                format!("column `{}` takes no unit, got `[{u}]`", h.name),
                            )
                            .help("remove the brackets"));
                    }
                    Conversion::IDENTITY
                }
            };
            binding.push(Binding::Param { index, conversion });
        }
        self.solvers.push(solver);
        self.bindings.push(binding);
        Ok(self.solvers.len() - 1)
    }

    /// The `formula` solver of this header: every column but `case` and
    /// `solver` is one of its inputs.
    fn formula_solver(&self) -> Result<SolverRef, FileError> {
        let inputs: Vec<&HeaderColumn> = self
            .header
            .iter()
            .filter(|h| h.name != "case" && h.name != "solver")
            .collect();
        let columns: Vec<(&str, Option<&str>)> = inputs
            .iter()
            .map(|h| (h.name.as_str(), h.unit.as_deref()))
            .collect();
        crate::solvers::formula::for_columns(&columns).map_err(|(k, message)| {
            let h = inputs[k];
            self.cell_error(
                self.header_line(),
                h.field,
                format!("column `{}`: {message}", h.name),
            )
            .help("a formula row's column takes a unit such as `[lbf]`, `[ft]`, `[m^2/s]`, or `[-]` (or none) for a plain number")
        })
    }

    pub(super) fn header_line(&self) -> u64 {
        self.header_line_no
    }

    /// The text of a `case` or `solver` cell; a worksheet number (`1`) is
    /// read as its shortest text.
    pub(super) fn reserved_text<'r, R: Record>(
        &self,
        record: &'r R,
        line: u64,
        col: usize,
    ) -> Result<Cow<'r, str>, FileError> {
        match record.field(col) {
            Field::Text(t) => Ok(Cow::Borrowed(t)),
            Field::Number(v) => Ok(Cow::Owned(fmt_num(v))),
            other => Err(self
                .cell_error(
                    line,
                    col,
                    format!("`{}` holds {}", self.header[col].name, other.describe()),
                )
                .help(if self.header[col].name == "case" {
                    "a case id is text or a number, e.g. `fig3`"
                } else {
                    "a solver name is text, e.g. `parachute.linear`"
                })),
        }
    }

    /// The resolved input columns: union of the solvers' parameters, checked
    /// for consistency, and no header column left unused.
    pub(super) fn columns(&self) -> Result<Vec<InputColumn>, FileError> {
        let mut cols: Vec<InputColumn> = Vec::new();
        for solver in &self.solvers {
            for p in solver.params() {
                if let Some(c) = cols.iter().find(|c| c.name == p.name) {
                    if !same_kind(&c.kind, &p.kind) {
                        return Err(FileError::new(
                            self.path,
                            format!(
                                "column `{}` means different things to the solvers in this matrix",
                                p.name
                            ),
                        )
                        .help("put rows of these solvers in separate matrix files"));
                    }
                    continue;
                }
                let (unit, conversion) = match &p.kind {
                    ParamKind::Number(dim) => (
                        Text::Borrowed(dim.default_unit),
                        units::conversion(dim.default_unit, dim).unwrap_or(Conversion::IDENTITY),
                    ),
                    ParamKind::Integer => (Text::Borrowed("-"), Conversion::IDENTITY),
                    _ => (Text::Borrowed(""), Conversion::IDENTITY),
                };
                let header_unit = match &p.kind {
                    ParamKind::Number(_) => self
                        .header
                        .iter()
                        .find(|h| h.name == p.name)
                        .and_then(|h| h.unit.as_deref())
                        .map(|u| Text::from(u.to_string())),
                    _ => None,
                };
                cols.push(InputColumn {
                    name: p.name.clone(),
                    kind: p.kind.clone(),
                    unit,
                    conversion,
                    header_unit,
                });
            }
        }
        let header_line = self.header_line();
        for (col, h) in self.header.iter().enumerate() {
            let used = self
                .bindings
                .iter()
                .any(|b| !matches!(b[col], Binding::Foreign));
            if !used {
                let mut accepted: Vec<&str> = Vec::new();
                for s in &self.solvers {
                    for p in s.params() {
                        if !accepted.contains(&&*p.name) {
                            accepted.push(&p.name);
                        }
                    }
                }
                let hint = crate::suggest::did_you_mean(&h.name, accepted.iter().copied());
                return Err(self
                    .cell_error(header_line, h.field, format!("unknown column `{}`", h.name))
                    .help(format!(
                        "{hint}columns accepted here: case, solver, {}",
                        accepted.join(", ")
                    )));
            }
        }
        self.check_given()?;
        Ok(cols)
    }

    /// What `run` would refuse for every row of a solver is a file error:
    /// a required parameter that no row of the solver gives, a group
    /// needing one of its members of which no row gives any, and a member
    /// of an all-or-none group that no row gives while a row gives another
    /// member. A value missing from some rows only stays their case error.
    fn check_given(&self) -> Result<(), FileError> {
        for (solver, gives) in self.solvers.iter().zip(&self.gives) {
            let params = solver.params();
            let index = |n: &str| params.iter().position(|p| p.name == n);
            let given = |n: &str| index(n).and_then(|i| gives.first.get(i).copied().flatten());
            for (i, p) in params.iter().enumerate() {
                if matches!(p.presence, Presence::Required) && gives.first.get(i) == Some(&None) {
                    return Err(self.not_given(
                        solver.name(),
                        gives,
                        &[&p.name],
                        format!(", a required parameter of {}", solver.name()),
                        None,
                    ));
                }
            }
            for g in solver.groups() {
                let names = g.names();
                match g {
                    Group::ExactlyOne(_) | Group::AtLeastOne(_) => {
                        if names.iter().all(|n| given(n).is_none()) {
                            return Err(self.not_given(
                                solver.name(),
                                gives,
                                names,
                                format!("; {} needs {}", solver.name(), g.describe()),
                                None,
                            ));
                        }
                    }
                    Group::AllOrNone(_) => {
                        let some = names.iter().find_map(|n| given(n).map(|l| (*n, l)));
                        let missing = names.iter().find(|n| given(n).is_none());
                        if let (Some((n, line)), Some(m)) = (some, missing) {
                            return Err(self.not_given(
                                solver.name(),
                                gives,
                                &[m],
                                format!(
                                    "; the row on line {line} gives `{n}`, and {} needs {}",
                                    solver.name(),
                                    g.describe()
                                ),
                                Some(format!(
                                    "the rows that give `{n}` (the first on line {line}), or leave `{n}` empty"
                                )),
                            ));
                        }
                    }
                }
            }
        }
        Ok(())
    }

    /// The file error for parameters `names` of solver `solver` that no row
    /// of it gives (`why`, from its leading `,` or `;`, says why one is
    /// needed): at the header cell of
    /// the first of them the header has, else at the header row, with
    /// where to add or fill it: in `rows`, or else every row of the solver.
    fn not_given(
        &self,
        solver: &str,
        gives: &Gives,
        names: &[&str],
        why: String,
        rows: Option<String>,
    ) -> FileError {
        let rows = if let Some(rows) = rows {
            rows
        } else if gives.rows == 1 {
            format!("its row on line {}", gives.first_row)
        } else {
            format!(
                "its {} rows (lines {} to {})",
                gives.rows, gives.first_row, gives.last_row
            )
        };
        let list = names
            .iter()
            .map(|n| format!("`{n}`"))
            .collect::<Vec<_>>()
            .join(", ");
        let (one_of, these) = if names.len() == 1 {
            ("", "it")
        } else {
            ("any of ", "one of them")
        };
        let in_header = names
            .iter()
            .find_map(|n| self.header.iter().find(|h| h.name == *n));
        let message = format!("no {solver} row gives {one_of}{list}{why}");
        match in_header {
            Some(h) => self
                .cell_error(self.header_line(), h.field, message)
                .help(format!(
                    "fill the `{}` cells of {rows}; an empty cell gives no value",
                    h.name
                )),
            None => {
                let spec = self
                    .solvers
                    .iter()
                    .find(|s| s.name() == solver)
                    .and_then(|s| s.params().iter().find(|p| p.name == names[0]));
                let column = match spec.map(|p| &p.kind) {
                    Some(ParamKind::Number(d)) => format!("{} [{}]", names[0], d.default_unit),
                    _ => names[0].to_string(),
                };
                self.line_error(self.header_line(), message).help(format!(
                    "add {} to the header (e.g. `{column}`) and give {these} a value in {rows}; `casebook solvers {solver}` lists its parameters",
                    if names.len() == 1 {
                        format!("a column `{}`", names[0])
                    } else {
                        format!("a column for {one_of}{list}")
                    }
                ))
            }
        }
    }
}

pub(super) fn same_kind(a: &ParamKind, b: &ParamKind) -> bool {
    match (a, b) {
        (ParamKind::Number(x), ParamKind::Number(y)) => x.exps == y.exps,
        (ParamKind::Integer, ParamKind::Integer) | (ParamKind::Bool, ParamKind::Bool) => true,
        (ParamKind::Choice(x), ParamKind::Choice(y)) => x == y,
        _ => false,
    }
}

pub(super) fn param_names(specs: &[ParamSpec]) -> String {
    specs
        .iter()
        .map(|p| &*p.name)
        .collect::<Vec<_>>()
        .join(", ")
}
