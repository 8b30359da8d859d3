//! Campaign results: one row per run, the table of all rows with a consistent column set, its
//! CSV text, and merging the tables of shards.
//!
//! Columns of `runs.csv`, in order:
//! 1. `index`: the run index (0-based);
//! 2. the drawn inputs, one column per expanded dispersion key, named by the key path
//!    (`separation.springs[3].force_scale`), in config units;
//! 3. the outputs: every summary scalar as `phase.key` (flight order of the phases, then the
//!    order in which the keys first appear going through the runs in index order), the
//!    mission's end state as `mission.end_*`, the requirement verdicts as `req.<name>`;
//! 4. `status` (`ok`, `sample_error`, `load_error`, `sim_error`) and `error` (the message, one
//!    line; empty when ok).
//!
//! Numbers are written with Rust's shortest round-trip formatting (`{}` of f64: the fewest
//! digits that parse back to the same bits), NaN and missing values as an empty cell. The text
//! therefore depends on the rows alone: not on thread count, scheduling or shard split. The
//! column order is chosen so that merging shards gives the same order as one run over all
//! indices (see [`union_columns`]).

use std::collections::{HashMap, HashSet};
use std::fmt::Write as _;
use std::io::{self, Write};
use std::sync::Arc;

use crate::phase::PhaseName;

/// How a run ended.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum RunStatus {
    /// Every requested phase ran.
    Ok,
    /// The run failed; its row has no outputs.
    Failed {
        /// At which stage.
        kind: FailureKind,
        /// The error, on one line.
        message: String,
    },
}

/// The stage at which a run failed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FailureKind {
    /// Drawing the dispersed values (e.g. a truncated normal that never lands in its bounds).
    Sample,
    /// Loading the scenario with the drawn values (e.g. a drawn mass that is negative).
    Load,
    /// A phase failed (the integrator, or a model).
    Simulation,
}

impl FailureKind {
    /// The `status` cell of a failed run.
    pub fn as_str(self) -> &'static str {
        match self {
            FailureKind::Sample => "sample_error",
            FailureKind::Load => "load_error",
            FailureKind::Simulation => "sim_error",
        }
    }

    fn parse(s: &str) -> Option<Self> {
        match s {
            "sample_error" => Some(FailureKind::Sample),
            "load_error" => Some(FailureKind::Load),
            "sim_error" => Some(FailureKind::Simulation),
            _ => None,
        }
    }
}

impl RunStatus {
    /// The `status` cell.
    pub fn as_str(&self) -> &'static str {
        match self {
            RunStatus::Ok => "ok",
            RunStatus::Failed { kind, .. } => kind.as_str(),
        }
    }

    /// The `error` cell (empty when ok).
    pub fn message(&self) -> &str {
        match self {
            RunStatus::Ok => "",
            RunStatus::Failed { message, .. } => message,
        }
    }

    /// True for [`RunStatus::Ok`].
    pub fn is_ok(&self) -> bool {
        matches!(self, RunStatus::Ok)
    }

    /// From the `status` and `error` cells.
    pub fn parse(status: &str, error: &str) -> Option<Self> {
        if status == "ok" {
            return Some(RunStatus::Ok);
        }
        FailureKind::parse(status).map(|kind| RunStatus::Failed {
            kind,
            message: error.to_owned(),
        })
    }
}

/// The names of a run's output columns, in the run's order. Runs whose outputs have the same
/// names in the same order share one list (a campaign's runs mostly do), so a campaign keeps
/// each name once, not once per run: at a million runs of ~130 outputs the names alone would
/// otherwise take gigabytes.
pub type Columns = Arc<[String]>;

/// A run's outputs: its values, and the (shared) list of their column names.
#[derive(Clone, Debug, PartialEq)]
pub struct RunOutputs {
    columns: Columns,
    values: Vec<f64>,
}

impl Default for RunOutputs {
    fn default() -> Self {
        RunOutputs {
            columns: Arc::from(Vec::new()),
            values: Vec::new(),
        }
    }
}

impl RunOutputs {
    /// The values `values` of the columns `columns`; `None` when the lengths differ.
    pub fn new(columns: Columns, values: Vec<f64>) -> Option<Self> {
        (columns.len() == values.len()).then_some(RunOutputs { columns, values })
    }

    /// The outputs of `(name, value)` pairs, in their order, with a list of names of their own.
    pub fn from_pairs(pairs: impl IntoIterator<Item = (String, f64)>) -> Self {
        let (names, values): (Vec<String>, Vec<f64>) = pairs.into_iter().unzip();
        RunOutputs {
            columns: Arc::from(names),
            values,
        }
    }

    /// The column names.
    pub fn columns(&self) -> &Columns {
        &self.columns
    }

    /// The values, one per column.
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// Number of outputs.
    pub fn len(&self) -> usize {
        self.values.len()
    }

    /// True when the run has no outputs (it failed).
    pub fn is_empty(&self) -> bool {
        self.values.is_empty()
    }

    /// `(name, value)` pairs in the run's order.
    pub fn iter(&self) -> impl Iterator<Item = (&str, f64)> + '_ {
        self.columns
            .iter()
            .map(String::as_str)
            .zip(self.values.iter().copied())
    }

    /// The value of column `name`, if the run has it.
    pub fn get(&self, name: &str) -> Option<f64> {
        self.iter().find(|(k, _)| *k == name).map(|(_, v)| v)
    }
}

/// One run's results.
#[derive(Clone, Debug, PartialEq)]
pub struct RunRow {
    /// The run index.
    pub index: u64,
    /// The drawn inputs, one per input column (NaN when the draw failed).
    pub inputs: Vec<f64>,
    /// Output columns and values, in the run's own order.
    pub outputs: RunOutputs,
    /// How the run ended.
    pub status: RunStatus,
}

/// Rank of an output column in the flight order: its phase, then `mission.*`, `req.*`, others.
fn column_rank(name: &str) -> usize {
    let head = name.split('.').next().unwrap_or("");
    match head.parse::<PhaseName>() {
        Ok(p) => PhaseName::ALL.iter().position(|q| *q == p).unwrap_or(0),
        Err(_) => match head {
            "mission" => PhaseName::ALL.len(),
            "req" => PhaseName::ALL.len() + 1,
            _ => PhaseName::ALL.len() + 2,
        },
    }
}

/// The union of column lists: the first list, then every column of the later lists not seen
/// yet, in order; then stably sorted by phase (flight order, `mission.*`, `req.*`).
///
/// Fed the per-run column lists in index order this is "first appearance"; fed the column lists
/// of contiguous shards in index order it gives the same result, since a column first seen in a
/// later shard is first seen there overall. That is what makes merged shards byte-identical to
/// one run.
pub fn union_columns<'a, I, L>(lists: I) -> Vec<String>
where
    I: IntoIterator<Item = L>,
    L: IntoIterator<Item = &'a str>,
{
    let mut seen: HashSet<&'a str> = HashSet::new();
    let mut out: Vec<&'a str> = Vec::new();
    for list in lists {
        for c in list {
            if seen.insert(c) {
                out.push(c);
            }
        }
    }
    let mut out: Vec<String> = out.into_iter().map(str::to_owned).collect();
    out.sort_by_key(|c| column_rank(c));
    out
}

/// One row of a [`ResultTable`], aligned with its columns.
#[derive(Clone, Debug, PartialEq)]
pub struct TableRow {
    /// The run index.
    pub index: u64,
    /// One value per input column (NaN: empty).
    pub inputs: Vec<f64>,
    /// One value per output column (NaN: missing or undefined).
    pub outputs: Vec<f64>,
    /// How the run ended.
    pub status: RunStatus,
}

/// All rows of a campaign (or a shard of it) with a consistent column set.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct ResultTable {
    /// Input column names (dispersion keys).
    pub inputs: Vec<String>,
    /// Output column names.
    pub outputs: Vec<String>,
    /// The rows, in index order.
    pub rows: Vec<TableRow>,
}

/// A CSV text that is not a campaign table, or tables that cannot be merged.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum TableError {
    /// Unparsable text.
    #[error("line {line}: {message}")]
    Parse {
        /// 1-based line number.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// Tables of different campaigns, duplicate or missing runs.
    #[error("{0}")]
    Merge(String),
}

impl ResultTable {
    /// The table of `rows` (any order; sorted by index here) with input columns `inputs`.
    ///
    /// Each row is converted as it is taken, so the rows and the table are not both held in
    /// full; a row whose column list is the table's gives its values vector as it is.
    pub fn from_rows(inputs: &[String], mut rows: Vec<RunRow>) -> Self {
        rows.sort_by_key(|r| r.index);
        // The distinct column lists in order of first use: their union is the union over
        // every row's list (a list met again adds nothing).
        let key = |c: &Columns| Arc::as_ptr(c).cast::<String>() as usize;
        let mut seen: HashSet<usize> = HashSet::new();
        let lists: Vec<Columns> = rows
            .iter()
            .map(|r| r.outputs.columns())
            .filter(|c| seen.insert(key(c)))
            .cloned()
            .collect();
        let outputs = union_columns(lists.iter().map(|c| c.iter().map(String::as_str)));
        let position: HashMap<&str, usize> = outputs
            .iter()
            .enumerate()
            .map(|(i, c)| (c.as_str(), i))
            .collect();
        // Where each list's columns go in the table's (None: the table's own list).
        let maps: HashMap<usize, Option<Vec<usize>>> = lists
            .iter()
            .map(|c| {
                let same = c.len() == outputs.len() && c.iter().zip(&outputs).all(|(a, b)| a == b);
                let map = (!same).then(|| c.iter().map(|k| position[k.as_str()]).collect());
                (key(c), map)
            })
            .collect();
        drop(lists);
        let rows = rows
            .into_iter()
            .map(|r| {
                let map = &maps[&key(r.outputs.columns())];
                let values = match map {
                    None => r.outputs.values,
                    Some(map) => {
                        let mut values = vec![f64::NAN; outputs.len()];
                        for (&j, v) in map.iter().zip(&r.outputs.values) {
                            values[j] = *v;
                        }
                        values
                    }
                };
                let mut inputs_row = r.inputs;
                inputs_row.resize(inputs.len(), f64::NAN);
                TableRow {
                    index: r.index,
                    inputs: inputs_row,
                    outputs: values,
                    status: r.status,
                }
            })
            .collect();
        ResultTable {
            inputs: inputs.to_vec(),
            outputs,
            rows,
        }
    }

    /// The values of column `name` (input or output) over the rows with status ok.
    pub fn ok_column(&self, name: &str) -> Option<Vec<f64>> {
        let pick: Box<dyn Fn(&TableRow) -> f64> =
            if let Some(j) = self.inputs.iter().position(|c| c == name) {
                Box::new(move |r: &TableRow| r.inputs[j])
            } else {
                let j = self.outputs.iter().position(|c| c == name)?;
                Box::new(move |r: &TableRow| r.outputs[j])
            };
        Some(
            self.rows
                .iter()
                .filter(|r| r.status.is_ok())
                .map(pick)
                .collect(),
        )
    }

    /// The CSV text (header line, one line per row, `\n` line ends).
    pub fn to_csv(&self) -> String {
        let mut bytes = Vec::with_capacity(64 + self.rows.len() * 16 * (self.outputs.len() + 4));
        // writing to a vector cannot fail, and the text is UTF-8 (numbers and the fields)
        let _ = self.write_csv(&mut bytes);
        String::from_utf8(bytes).unwrap_or_default()
    }

    /// Writes [`ResultTable::to_csv`]'s text to `w` row by row, without building it in memory.
    pub fn write_csv<W: Write>(&self, w: &mut W) -> io::Result<()> {
        let mut s = String::with_capacity(64 + 24 * (self.inputs.len() + self.outputs.len()));
        s.push_str("index");
        for c in self.inputs.iter().chain(&self.outputs) {
            s.push(',');
            push_field(&mut s, c);
        }
        s.push_str(",status,error\n");
        w.write_all(s.as_bytes())?;
        for r in &self.rows {
            s.clear();
            let _ = write!(s, "{}", r.index);
            for v in r.inputs.iter().chain(&r.outputs) {
                s.push(',');
                push_number(&mut s, *v);
            }
            s.push(',');
            s.push_str(r.status.as_str());
            s.push(',');
            push_field(&mut s, r.status.message());
            s.push('\n');
            w.write_all(s.as_bytes())?;
        }
        Ok(())
    }

    /// Parses a CSV text written by [`ResultTable::to_csv`]; `n_inputs` says how many columns
    /// after `index` are inputs (the campaign's input keys).
    pub fn from_csv(text: &str, n_inputs: usize) -> Result<Self, TableError> {
        let mut lines = text.lines().enumerate();
        let Some((_, header)) = lines.next() else {
            return Err(TableError::Parse {
                line: 1,
                message: "empty file (no header)".to_owned(),
            });
        };
        let head = split_csv_line(header).map_err(|m| TableError::Parse {
            line: 1,
            message: m,
        })?;
        let n = head.len();
        if n < 3 + n_inputs
            || head[0] != "index"
            || head[n - 2] != "status"
            || head[n - 1] != "error"
        {
            return Err(TableError::Parse {
                line: 1,
                message: format!(
                    "not a campaign table: the header must be index, {n_inputs} input column(s), \
                     outputs, status, error"
                ),
            });
        }
        let inputs = head[1..1 + n_inputs].to_vec();
        let outputs = head[1 + n_inputs..n - 2].to_vec();
        let mut rows = Vec::new();
        for (i, line) in lines {
            let bad = |message: String| TableError::Parse {
                line: i + 1,
                message,
            };
            if line.is_empty() {
                continue;
            }
            let cells = split_csv_line(line).map_err(bad)?;
            if cells.len() != n {
                return Err(bad(format!("{} cells, the header has {n}", cells.len())));
            }
            let index: u64 = cells[0]
                .parse()
                .map_err(|_| bad(format!("bad run index `{}`", cells[0])))?;
            let mut values = Vec::with_capacity(n - 3);
            for (c, name) in cells[1..n - 2].iter().zip(head[1..n - 2].iter()) {
                values.push(
                    parse_number(c)
                        .ok_or_else(|| bad(format!("column `{name}`: `{c}` is not a number")))?,
                );
            }
            let status = RunStatus::parse(&cells[n - 2], &cells[n - 1])
                .ok_or_else(|| bad(format!("unknown status `{}`", cells[n - 2])))?;
            let outputs_row = values.split_off(n_inputs);
            rows.push(TableRow {
                index,
                inputs: values,
                outputs: outputs_row,
                status,
            });
        }
        Ok(ResultTable {
            inputs,
            outputs,
            rows,
        })
    }

    /// Merges the tables of shards of one campaign into the table of the whole: the same
    /// input columns are required, output columns are united as in one run ([`union_columns`],
    /// shards taken in index order), rows are sorted by index and every index must appear
    /// exactly once. `runs` is the campaign size: the indices must be exactly 0..runs.
    pub fn merge(mut tables: Vec<ResultTable>, runs: u64) -> Result<Self, TableError> {
        let Some(first) = tables.first() else {
            return Err(TableError::Merge("nothing to merge".to_owned()));
        };
        let inputs = first.inputs.clone();
        if let Some(t) = tables.iter().find(|t| t.inputs != inputs) {
            return Err(TableError::Merge(format!(
                "the shards disperse different keys ({} vs {})",
                inputs.join(", "),
                t.inputs.join(", ")
            )));
        }
        tables.sort_by_key(|t| t.rows.first().map_or(u64::MAX, |r| r.index));
        let outputs = union_columns(tables.iter().map(|t| t.outputs.iter().map(String::as_str)));
        let mut rows: Vec<TableRow> = Vec::new();
        for t in &tables {
            let map: Vec<Option<usize>> = outputs
                .iter()
                .map(|c| t.outputs.iter().position(|d| d == c))
                .collect();
            for r in &t.rows {
                rows.push(TableRow {
                    index: r.index,
                    inputs: r.inputs.clone(),
                    outputs: map
                        .iter()
                        .map(|j| j.map_or(f64::NAN, |j| r.outputs[j]))
                        .collect(),
                    status: r.status.clone(),
                });
            }
        }
        rows.sort_by_key(|r| r.index);
        check_coverage(rows.iter().map(|r| r.index), runs)?;
        Ok(ResultTable {
            inputs,
            outputs,
            rows,
        })
    }
}

/// Checks that the sorted `indices` are exactly 0..runs.
fn check_coverage(indices: impl Iterator<Item = u64>, runs: u64) -> Result<(), TableError> {
    let mut next = 0u64;
    let mut missing: Vec<String> = Vec::new();
    for i in indices {
        if i < next {
            return Err(TableError::Merge(format!("run {i} appears more than once")));
        }
        if i >= runs {
            return Err(TableError::Merge(format!(
                "run {i} is outside the campaign's 0..{runs}"
            )));
        }
        if i > next {
            missing.push(range_text(next, i));
        }
        next = i + 1;
    }
    if next < runs {
        missing.push(range_text(next, runs));
    }
    if missing.is_empty() {
        Ok(())
    } else {
        Err(TableError::Merge(format!(
            "runs missing: {} (a shard is absent or incomplete)",
            missing.join(", ")
        )))
    }
}

fn range_text(lo: u64, hi: u64) -> String {
    if hi == lo + 1 {
        lo.to_string()
    } else {
        format!("{lo}..{}", hi - 1)
    }
}

/// Writes `v` with the shortest round-trip formatting; NaN as nothing.
pub fn push_number(s: &mut String, v: f64) {
    if !v.is_nan() {
        let _ = write!(s, "{v}");
    }
}

/// Parses a number cell: empty is NaN.
pub fn parse_number(c: &str) -> Option<f64> {
    if c.is_empty() {
        Some(f64::NAN)
    } else {
        c.parse().ok()
    }
}

/// Writes a CSV field, quoted when it holds a comma, quote or line break.
fn push_field(s: &mut String, f: &str) {
    if f.contains([',', '"', '\n', '\r']) {
        s.push('"');
        s.push_str(&f.replace('"', "\"\""));
        s.push('"');
    } else {
        s.push_str(f);
    }
}

/// Splits one CSV line into fields (RFC 4180 quoting; fields do not span lines here).
pub fn split_csv_line(line: &str) -> Result<Vec<String>, String> {
    let mut out = Vec::new();
    let mut field = String::new();
    let mut chars = line.chars().peekable();
    let mut quoted = false;
    let mut at_start = true;
    while let Some(c) = chars.next() {
        if quoted {
            if c == '"' {
                if chars.peek() == Some(&'"') {
                    chars.next();
                    field.push('"');
                } else {
                    quoted = false;
                    if !matches!(chars.peek(), None | Some(',')) {
                        return Err("text after a closing quote".to_owned());
                    }
                }
            } else {
                field.push(c);
            }
        } else if c == ',' {
            out.push(std::mem::take(&mut field));
            at_start = true;
            continue;
        } else if c == '"' && at_start {
            quoted = true;
        } else {
            field.push(c);
        }
        at_start = false;
    }
    if quoted {
        return Err("unterminated quote".to_owned());
    }
    out.push(field);
    Ok(out)
}

/// A message on one line: line breaks and runs of blanks around them become ` | `.
pub fn one_line(message: &str) -> String {
    message
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect::<Vec<_>>()
        .join(" | ")
}

// ---- partial files (resume) ---------------------------------------------------------------

/// FNV-1a, 64 bits, of `bytes`: the check sum of a partial file's line. Every step (xor a
/// byte, multiply by an odd prime modulo 2⁶⁴) is a bijection of the state, so two lines of
/// one length that differ in a single byte (a changed digit) always differ in the sum.
pub fn line_checksum(bytes: &[u8]) -> u64 {
    const OFFSET: u64 = 0xcbf2_9ce4_8422_2325;
    const PRIME: u64 = 0x0000_0100_0000_01b3;
    bytes
        .iter()
        .fold(OFFSET, |h, b| (h ^ u64::from(*b)).wrapping_mul(PRIME))
}

/// The lines of a partial file for a sequence of rows, each line 16 hex digits of
/// [`line_checksum`] of the rest, a space, and a JSON object, numbers as shortest round-trip
/// strings so that they parse back bit for bit. A run's column list is written once, on a line
/// of its own (`{"columns_id": K, "columns": [names]}`), before the first row that uses it;
/// a row line names it by its id (`{"index", "inputs", "columns_id", "outputs": [values],
/// "status", "error"}`), so the file holds each name once, not once per run. An id means the
/// list on the nearest line above that defines it (a resumed campaign appends with ids of its
/// own after the lines it rewrote).
#[derive(Debug, Default)]
pub struct PartialLines {
    /// The id of each column list written so far, by the list's address (the lists are kept
    /// alive in `lists`, so an address is never reused for another list).
    ids: HashMap<usize, u64>,
    lists: Vec<Columns>,
}

impl PartialLines {
    /// Appends `row`'s line (after its column list's, if that is new) to `out`, each line
    /// ending in `\n`.
    pub fn push_row(&mut self, row: &RunRow, out: &mut String) {
        let columns = row.outputs.columns();
        let id = if row.outputs.is_empty() {
            None
        } else {
            let address = Arc::as_ptr(columns).cast::<String>() as usize;
            Some(match self.ids.get(&address) {
                Some(&id) => id,
                None => {
                    let id = self.lists.len() as u64;
                    self.ids.insert(address, id);
                    self.lists.push(Arc::clone(columns));
                    let body = serde_json::json!({ "columns_id": id, "columns": &**columns });
                    push_line(out, &body.to_string());
                    id
                }
            })
        };
        let mut body = String::with_capacity(64 + 24 * (row.inputs.len() + row.outputs.len()));
        let _ = write!(body, "{{\"index\":{},\"inputs\":[", row.index);
        push_numbers(&mut body, &row.inputs);
        body.push_str("],");
        if let Some(id) = id {
            let _ = write!(body, "\"columns_id\":{id},");
        }
        body.push_str("\"outputs\":[");
        push_numbers(&mut body, row.outputs.values());
        let _ = write!(
            body,
            "],\"status\":{},\"error\":{}}}",
            serde_json::Value::from(row.status.as_str()),
            serde_json::Value::from(row.status.message())
        );
        push_line(out, &body);
    }
}

/// The lines of `row` in a partial file of its own (its column list's line, if it has
/// outputs, then its own), without the last line end.
pub fn row_lines(row: &RunRow) -> String {
    let mut text = String::new();
    PartialLines::default().push_row(row, &mut text);
    text.pop();
    text
}

/// `body` with its check sum in front and a line end, appended to `out`.
fn push_line(out: &mut String, body: &str) {
    let _ = writeln!(out, "{:016x} {body}", line_checksum(body.as_bytes()));
}

/// The values as JSON strings (shortest round trip, empty for NaN), comma-separated.
fn push_numbers(s: &mut String, values: &[f64]) {
    for (i, v) in values.iter().enumerate() {
        if i > 0 {
            s.push(',');
        }
        s.push('"');
        push_number(s, *v);
        s.push('"');
    }
}

/// Reads back the lines [`PartialLines`] wrote, in order.
#[derive(Debug, Default)]
pub struct PartialReader {
    lists: HashMap<u64, Columns>,
}

impl PartialReader {
    /// The row on `line`; `None` for a column-list line (which is remembered) and for a line
    /// that is not one of [`PartialLines`]' (cut short, changed since: its check sum does not
    /// match; or a row whose column list was never written).
    pub fn read_line(&mut self, line: &str) -> Option<RunRow> {
        let (sum, body) = line.split_once(' ')?;
        if sum.len() != 16 || u64::from_str_radix(sum, 16).ok()? != line_checksum(body.as_bytes()) {
            return None;
        }
        let v: serde_json::Value = serde_json::from_str(body).ok()?;
        let strings = |key: &str| -> Option<Vec<&str>> {
            v.get(key)?.as_array()?.iter().map(|x| x.as_str()).collect()
        };
        if let Some(names) = strings("columns") {
            let id = v.get("columns_id")?.as_u64()?;
            let list: Columns = names.into_iter().map(str::to_owned).collect();
            self.lists.insert(id, list);
            return None;
        }
        let numbers = |key: &str| -> Option<Vec<f64>> {
            strings(key)?.into_iter().map(parse_number).collect()
        };
        let index = v.get("index")?.as_u64()?;
        let inputs = numbers("inputs")?;
        let values = numbers("outputs")?;
        let outputs = match v.get("columns_id") {
            Some(id) => RunOutputs::new(Arc::clone(self.lists.get(&id.as_u64()?)?), values)?,
            None if values.is_empty() => RunOutputs::default(),
            None => return None,
        };
        let status = RunStatus::parse(v.get("status")?.as_str()?, v.get("error")?.as_str()?)?;
        Some(RunRow {
            index,
            inputs,
            outputs,
            status,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(index: u64, outputs: &[(&str, f64)]) -> RunRow {
        RunRow {
            index,
            inputs: vec![index as f64 * 0.1],
            outputs: RunOutputs::from_pairs(outputs.iter().map(|(k, v)| ((*k).to_owned(), *v))),
            status: RunStatus::Ok,
        }
    }

    fn rows() -> Vec<RunRow> {
        vec![
            row(0, &[("coast.a", 1.0), ("separation.b", 2.0)]),
            RunRow {
                index: 1,
                inputs: vec![f64::NAN],
                outputs: RunOutputs::default(),
                status: RunStatus::Failed {
                    kind: FailureKind::Load,
                    message: "`platform.mass_kg`: must be positive, \"got\" -1".to_owned(),
                },
            },
            row(2, &[("separation.c", 0.1 + 0.2), ("req.x", 1.0)]),
            row(3, &[("mission.end_time_s", -0.0), ("coast.d", 1e-300)]),
            row(4, &[("separation.b", f64::INFINITY), ("coast.a", 5e300)]),
        ]
    }

    #[test]
    fn csv_round_trips_every_value_bit_for_bit() {
        let inputs = vec!["platform.mass_kg".to_owned()];
        let t = ResultTable::from_rows(&inputs, rows());
        assert_eq!(
            t.outputs,
            [
                "separation.b",
                "separation.c",
                "coast.a",
                "coast.d",
                "mission.end_time_s",
                "req.x"
            ]
        );
        let csv = t.to_csv();
        let back = ResultTable::from_csv(&csv, 1).unwrap();
        assert_eq!(back.to_csv(), csv);
        let bits = |t: &ResultTable| -> Vec<u64> {
            t.rows
                .iter()
                .flat_map(|r| r.inputs.iter().chain(&r.outputs).map(|v| v.to_bits()))
                .collect()
        };
        // NaN payloads are not preserved (empty cells), so compare NaN-free bit patterns.
        let canon = |v: Vec<u64>| -> Vec<u64> {
            v.into_iter()
                .map(|b| {
                    if f64::from_bits(b).is_nan() {
                        0x7ff8_0000_0000_0000
                    } else {
                        b
                    }
                })
                .collect()
        };
        assert_eq!(canon(bits(&back)), canon(bits(&t)));
        assert_eq!(back.rows[1].status, t.rows[1].status);
        assert!(csv.contains("\"`platform.mass_kg`: must be positive, \"\"got\"\" -1\""));
    }

    #[test]
    fn merging_contiguous_shards_gives_the_whole_table() {
        let inputs = vec!["k".to_owned()];
        let whole = ResultTable::from_rows(&inputs, rows()).to_csv();
        for split in [1, 2, 3, 4] {
            let mut a = rows();
            let b = a.split_off(split);
            let ta = ResultTable::from_csv(&ResultTable::from_rows(&inputs, a).to_csv(), 1);
            let tb = ResultTable::from_csv(&ResultTable::from_rows(&inputs, b).to_csv(), 1);
            // shard order on the command line does not matter
            let merged = ResultTable::merge(vec![tb.unwrap(), ta.unwrap()], 5).unwrap();
            assert_eq!(merged.to_csv(), whole, "split at {split}");
        }
    }

    #[test]
    fn merge_rejects_missing_and_duplicate_runs() {
        let inputs = vec!["k".to_owned()];
        let all = rows();
        let t = |r: &[RunRow]| ResultTable::from_rows(&inputs, r.to_vec());
        let e = ResultTable::merge(vec![t(&all[..2]), t(&all[3..])], 5).unwrap_err();
        assert!(e.to_string().contains("runs missing: 2"), "{e}");
        let e = ResultTable::merge(vec![t(&all[..3]), t(&all[2..])], 5).unwrap_err();
        assert!(
            e.to_string().contains("run 2 appears more than once"),
            "{e}"
        );
        let e = ResultTable::merge(vec![t(&all)], 4).unwrap_err();
        assert!(e.to_string().contains("outside"), "{e}");
    }

    /// The lines of `rows`, written in order.
    fn partial_text(rows: &[RunRow]) -> String {
        let mut lines = PartialLines::default();
        let mut text = String::new();
        for r in rows {
            lines.push_row(r, &mut text);
        }
        text
    }

    #[test]
    fn partial_lines_round_trip_and_reject_truncation() {
        let text = partial_text(&rows());
        let mut reader = PartialReader::default();
        let back: Vec<RunRow> = text.lines().filter_map(|l| reader.read_line(l)).collect();
        assert_eq!(back.len(), rows().len());
        for (back, r) in back.iter().zip(&rows()) {
            assert_eq!(back.index, r.index);
            assert_eq!(back.status, r.status);
            assert_eq!(back.outputs.len(), r.outputs.len());
            for ((k1, v1), (k2, v2)) in back.outputs.iter().zip(r.outputs.iter()) {
                assert_eq!(k1, k2);
                assert_eq!(v1.to_bits(), v2.to_bits());
            }
        }
        for line in text.lines() {
            let mut reader = PartialReader::default();
            assert!(reader.read_line(&line[..line.len() - 1]).is_none());
        }
        // a row whose column list was never read is not taken
        let row_line = text.lines().nth(1).unwrap();
        assert!(row_line.contains("\"index\":0"), "{row_line}");
        assert!(PartialReader::default().read_line(row_line).is_none());
    }

    #[test]
    fn runs_sharing_a_column_list_write_it_once() {
        let columns: Columns = Arc::from(vec!["coast.apogee_m".to_owned(), "req.x".to_owned()]);
        let shared = |index: u64, a: f64| RunRow {
            index,
            inputs: vec![a],
            outputs: RunOutputs::new(Arc::clone(&columns), vec![a, 1.0]).unwrap(),
            status: RunStatus::Ok,
        };
        let runs: Vec<RunRow> = (0..50).map(|i| shared(i, i as f64 * 0.37)).collect();
        let text = partial_text(&runs);
        assert_eq!(text.matches("coast.apogee_m").count(), 1, "{text}");
        assert_eq!(text.lines().count(), 51);
        let mut reader = PartialReader::default();
        let back: Vec<RunRow> = text.lines().filter_map(|l| reader.read_line(l)).collect();
        assert_eq!(back, runs);
        // read back, the runs share one list again, and the table takes their values as they are
        assert!(
            back.windows(2)
                .all(|w| Arc::ptr_eq(w[0].outputs.columns(), w[1].outputs.columns()))
        );
        let table = ResultTable::from_rows(&["k".to_owned()], back);
        assert_eq!(table.outputs, ["coast.apogee_m", "req.x"]);
        assert_eq!(
            table.rows[7].outputs[0].to_bits(),
            (7.0_f64 * 0.37).to_bits()
        );
        // and the CSV is the one of rows with lists of their own
        let own: Vec<RunRow> = runs
            .iter()
            .map(|r| RunRow {
                outputs: RunOutputs::from_pairs(r.outputs.iter().map(|(k, v)| (k.to_owned(), v))),
                ..r.clone()
            })
            .collect();
        assert_eq!(
            table.to_csv(),
            ResultTable::from_rows(&["k".to_owned()], own).to_csv()
        );
    }

    #[test]
    fn a_changed_digit_in_a_partial_line_is_detected() {
        let r = row(3, &[("coast.apogee_m", 123_456.789), ("separation.b", 2.0)]);
        let text = partial_text(std::slice::from_ref(&r));
        let (columns, line) = text.split_once('\n').unwrap();
        let line = line.trim_end();
        let read = |l: &str| {
            let mut reader = PartialReader::default();
            assert!(reader.read_line(columns).is_none());
            reader.read_line(l)
        };
        assert!(read(line).is_some());
        // Every digit of the row, changed to each other digit, in turn.
        let body_start = line.find(' ').unwrap() + 1;
        let mut tried = 0;
        for (i, c) in line.char_indices().skip(body_start) {
            let Some(d) = c.to_digit(10) else { continue };
            for e in (0..10).filter(|e| *e != d) {
                let mut changed = line.to_owned();
                changed.replace_range(i..i + 1, &e.to_string());
                assert!(read(&changed).is_none(), "{changed}");
                tried += 1;
            }
        }
        assert!(tried > 100, "{tried}");
        // A line without its sum (an older partial file) is not taken either.
        assert!(read(&line[body_start..]).is_none());
    }

    #[test]
    fn line_checksum_is_fnv1a_64() {
        // The FNV-1a test vectors of the algorithm's authors (Fowler, Noll, Vo).
        assert_eq!(line_checksum(b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(line_checksum(b"a"), 0xaf63_dc4c_8601_ec8c);
        assert_eq!(line_checksum(b"foobar"), 0x8594_4171_f739_67e8);
    }

    #[test]
    fn csv_fields_split_with_quotes() {
        assert_eq!(
            split_csv_line("a,\"b,c\",\"d\"\"e\",").unwrap(),
            ["a", "b,c", "d\"e", ""]
        );
        assert!(split_csv_line("a,\"b").is_err());
        assert_eq!(one_line("a\n  b\n\nc"), "a | b | c");
    }
}
