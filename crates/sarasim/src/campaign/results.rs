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

use std::collections::HashSet;
use std::fmt::Write as _;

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

/// One run's results.
#[derive(Clone, Debug, PartialEq)]
pub struct RunRow {
    /// The run index.
    pub index: u64,
    /// The drawn inputs, one per input column (NaN when the draw failed).
    pub inputs: Vec<f64>,
    /// Output columns and values, in the run's own order.
    pub outputs: Vec<(String, f64)>,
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
    pub fn from_rows(inputs: &[String], mut rows: Vec<RunRow>) -> Self {
        rows.sort_by_key(|r| r.index);
        let outputs = union_columns(
            rows.iter()
                .map(|r| r.outputs.iter().map(|(k, _)| k.as_str())),
        );
        let position: std::collections::HashMap<&str, usize> = outputs
            .iter()
            .enumerate()
            .map(|(i, c)| (c.as_str(), i))
            .collect();
        let rows = rows
            .into_iter()
            .map(|r| {
                let mut values = vec![f64::NAN; outputs.len()];
                for (k, v) in &r.outputs {
                    if let Some(&j) = position.get(k.as_str()) {
                        values[j] = *v;
                    }
                }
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
        let mut s = String::with_capacity(64 + self.rows.len() * 16 * (self.outputs.len() + 4));
        s.push_str("index");
        for c in self.inputs.iter().chain(&self.outputs) {
            s.push(',');
            push_field(&mut s, c);
        }
        s.push_str(",status,error\n");
        for r in &self.rows {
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
        }
        s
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

/// One [`RunRow`] as one line of a partial file, without the line end: 16 hex digits of
/// [`line_checksum`] of the rest, a space, and the row as JSON (numbers as shortest
/// round-trip strings so that they parse back bit for bit).
pub fn row_to_line(row: &RunRow) -> String {
    let body = row_json(row);
    format!("{:016x} {body}", line_checksum(body.as_bytes()))
}

fn row_json(row: &RunRow) -> String {
    let num = |v: f64| {
        let mut s = String::new();
        push_number(&mut s, v);
        s
    };
    let value = serde_json::json!({
        "index": row.index,
        "inputs": row.inputs.iter().map(|v| num(*v)).collect::<Vec<_>>(),
        "outputs": row.outputs.iter().map(|(k, v)| (k.as_str(), num(*v))).collect::<Vec<_>>(),
        "status": row.status.as_str(),
        "error": row.status.message(),
    });
    value.to_string()
}

/// Parses a line written by [`row_to_line`]; `None` when it is not one (cut short, or changed
/// since: its check sum does not match).
pub fn row_from_line(line: &str) -> Option<RunRow> {
    let (sum, body) = line.split_once(' ')?;
    if sum.len() != 16 || u64::from_str_radix(sum, 16).ok()? != line_checksum(body.as_bytes()) {
        return None;
    }
    let v: serde_json::Value = serde_json::from_str(body).ok()?;
    let index = v.get("index")?.as_u64()?;
    let inputs = v
        .get("inputs")?
        .as_array()?
        .iter()
        .map(|x| parse_number(x.as_str()?))
        .collect::<Option<Vec<f64>>>()?;
    let outputs = v
        .get("outputs")?
        .as_array()?
        .iter()
        .map(|pair| {
            let pair = pair.as_array()?;
            let key = pair.first()?.as_str()?.to_owned();
            let value = parse_number(pair.get(1)?.as_str()?)?;
            Some((key, value))
        })
        .collect::<Option<Vec<_>>>()?;
    let status = RunStatus::parse(v.get("status")?.as_str()?, v.get("error")?.as_str()?)?;
    Some(RunRow {
        index,
        inputs,
        outputs,
        status,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(index: u64, outputs: &[(&str, f64)]) -> RunRow {
        RunRow {
            index,
            inputs: vec![index as f64 * 0.1],
            outputs: outputs.iter().map(|(k, v)| ((*k).to_owned(), *v)).collect(),
            status: RunStatus::Ok,
        }
    }

    fn rows() -> Vec<RunRow> {
        vec![
            row(0, &[("coast.a", 1.0), ("separation.b", 2.0)]),
            RunRow {
                index: 1,
                inputs: vec![f64::NAN],
                outputs: vec![],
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

    #[test]
    fn partial_lines_round_trip_and_reject_truncation() {
        for r in rows() {
            let line = row_to_line(&r);
            let back = row_from_line(&line).unwrap();
            assert_eq!(back.index, r.index);
            assert_eq!(back.status, r.status);
            assert_eq!(back.outputs.len(), r.outputs.len());
            for ((k1, v1), (k2, v2)) in back.outputs.iter().zip(&r.outputs) {
                assert_eq!(k1, k2);
                assert_eq!(v1.to_bits(), v2.to_bits());
            }
            assert!(row_from_line(&line[..line.len() - 1]).is_none());
        }
    }

    #[test]
    fn a_changed_digit_in_a_partial_line_is_detected() {
        let r = row(3, &[("coast.apogee_m", 123_456.789), ("separation.b", 2.0)]);
        let line = row_to_line(&r);
        assert!(row_from_line(&line).is_some());
        // Every digit of the row, changed to each other digit, in turn.
        let body_start = line.find(' ').unwrap() + 1;
        let mut tried = 0;
        for (i, c) in line.char_indices().skip(body_start) {
            let Some(d) = c.to_digit(10) else { continue };
            for e in (0..10).filter(|e| *e != d) {
                let mut changed = line.clone();
                changed.replace_range(i..i + 1, &e.to_string());
                assert!(row_from_line(&changed).is_none(), "{changed}");
                tried += 1;
            }
        }
        assert!(tried > 100, "{tried}");
        // A line without its sum (an older partial file) is not taken either.
        assert!(row_from_line(&line[body_start..]).is_none());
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
