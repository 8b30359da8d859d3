//! Time histories and scalar summaries: the common output of every flight phase.
//!
//! A [`History`] is a table of samples: one column per quantity, its name carrying the unit
//! (`t_s`, `altitude_m`, `pitch_rate_rad_s`, `aoa_deg`, ...). A [`Summary`] is an ordered list of named
//! scalar results (`pitch_rate_end_rad_s`, `velocity_splashdown_m_s`, ...).

/// Most rows [`History::with_capacity`] reserves in advance (a phase's histories are bounded by
/// the scenario's rows-per-phase limit, `scenario::bounds::MAX_ROWS_PER_PHASE`).
pub const MAX_PREALLOCATED_ROWS: usize = 1 << 20;

/// Which rows a phase keeps in its history: one choice for every phase (the scenario's
/// `output_interval_s`, and the descent's `history` key). A phase's summary does not depend on
/// it unless the phase's docs say so.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub enum HistoryMode {
    /// A row at the start, after every accepted step, at every event and at the end.
    #[default]
    EveryStep,
    /// A row every given interval (s) from the phase's (or, in the descent, each segment's)
    /// start, at every event and at the end.
    Interval(f64),
    /// No rows: the summary only (as campaigns run).
    None,
}

impl HistoryMode {
    /// The sampling interval, s, of [`HistoryMode::Interval`].
    pub fn interval_s(self) -> Option<f64> {
        match self {
            Self::Interval(dt) => Some(dt),
            Self::EveryStep | Self::None => None,
        }
    }

    /// Whether any rows are kept.
    pub fn records(self) -> bool {
        self != Self::None
    }

    /// Rows to reserve for a phase expected to last `duration_s`: its grid's rows (0 without
    /// a grid, when the count is not known in advance).
    pub fn expected_rows(self, duration_s: f64) -> usize {
        self.interval_s().map_or(0, |dt| (duration_s / dt) as usize)
    }
}

/// A table of time samples. Column names carry their unit (`t_s`, `altitude_m`).
///
/// Stored row-major in one `Vec<f64>` so that pushing a sample does not allocate once the
/// capacity is reached (reserve with [`History::with_capacity`]).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct History {
    columns: Vec<String>,
    data: Vec<f64>,
}

impl History {
    /// An empty history with the given column names.
    pub fn new<S: AsRef<str>>(columns: &[S]) -> Self {
        Self {
            columns: columns.iter().map(|c| c.as_ref().to_owned()).collect(),
            data: Vec::new(),
        }
    }

    /// An empty history with room for `rows` samples, at most [`MAX_PREALLOCATED_ROWS`] of
    /// them. The reservation is fallible: when the memory cannot be had, the history starts
    /// empty and grows as rows come (the scenario's row bounds keep that growth finite).
    pub fn with_capacity<S: AsRef<str>>(columns: &[S], rows: usize) -> Self {
        let mut h = Self::new(columns);
        let values = rows
            .min(MAX_PREALLOCATED_ROWS)
            .saturating_mul(h.columns.len());
        // a failed reservation leaves the vector empty; rows are still pushed one by one
        let _ = h.data.try_reserve_exact(values);
        h
    }

    /// Column names, in order.
    pub fn columns(&self) -> &[String] {
        &self.columns
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        if self.columns.is_empty() {
            0
        } else {
            self.data.len() / self.columns.len()
        }
    }

    /// True when there are no samples.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Keeps the first `rows` samples and drops the rest (nothing happens when there are not
    /// more than `rows`).
    pub fn truncate(&mut self, rows: usize) {
        self.data.truncate(rows * self.columns.len());
    }

    /// Appends one sample. `row` must have one value per column (checked in debug builds;
    /// a short row is padded with NaN, a long one truncated).
    pub fn push(&mut self, row: &[f64]) {
        let n = self.columns.len();
        debug_assert_eq!(row.len(), n, "history row length");
        if row.len() >= n {
            self.data.extend_from_slice(&row[..n]);
        } else {
            self.data.extend_from_slice(row);
            self.data.resize(self.data.len() + n - row.len(), f64::NAN);
        }
    }

    /// Sample `i` as a slice, one value per column.
    pub fn row(&self, i: usize) -> Option<&[f64]> {
        let n = self.columns.len();
        self.data.get(i * n..(i + 1) * n)
    }

    /// Iterator over all samples.
    pub fn rows(&self) -> impl Iterator<Item = &[f64]> {
        self.data.chunks_exact(self.columns.len().max(1))
    }

    /// Index of the column named `name`.
    pub fn column_index(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c == name)
    }

    /// All values of the column named `name`, in time order.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let j = self.column_index(name)?;
        Some(self.rows().map(|r| r[j]).collect())
    }

    /// The last sample.
    pub fn last(&self) -> Option<&[f64]> {
        self.len().checked_sub(1).and_then(|i| self.row(i))
    }

    /// Appends `K` columns named `names`, each row's values computed by `values` from the
    /// row's existing ones.
    pub fn add_columns<const K: usize>(
        &mut self,
        names: [&str; K],
        mut values: impl FnMut(&[f64]) -> [f64; K],
    ) {
        let n = self.columns.len();
        let mut data = Vec::with_capacity(self.len() * (n + K));
        for row in self.data.chunks_exact(n.max(1)) {
            data.extend_from_slice(row);
            data.extend_from_slice(&values(row));
        }
        self.data = data;
        self.columns.extend(names.iter().map(|c| (*c).to_owned()));
    }

    /// Appends the rows of `other`, whose columns must be the same (returns false, and appends
    /// nothing, when they differ).
    pub fn append(&mut self, other: &History) -> bool {
        if self.columns != other.columns {
            return false;
        }
        self.data.extend_from_slice(&other.data);
        true
    }
}

/// One named scalar result of a phase. The key carries the unit (`relative_velocity_m_s`).
#[derive(Clone, Debug, PartialEq)]
pub struct SummaryEntry {
    /// Key with unit suffix, e.g. `pitch_rate_end_rad_s`.
    pub key: String,
    /// The value in the unit the key names. NaN when the quantity is undefined for this run
    /// (e.g. the time of an event that did not happen); writers print NaN as an empty cell /
    /// JSON `null`.
    pub value: f64,
}

/// Ordered named scalar results of a phase or a mission.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Summary {
    entries: Vec<SummaryEntry>,
}

impl Summary {
    /// An empty summary.
    pub fn new() -> Self {
        Self::default()
    }

    /// Sets `key` to `value`, replacing an earlier value of the same key in place.
    pub fn set(&mut self, key: impl Into<String>, value: f64) {
        let key = key.into();
        if let Some(e) = self.entries.iter_mut().find(|e| e.key == key) {
            e.value = value;
        } else {
            self.entries.push(SummaryEntry { key, value });
        }
    }

    /// The value of `key`.
    pub fn get(&self, key: &str) -> Option<f64> {
        self.entries.iter().find(|e| e.key == key).map(|e| e.value)
    }

    /// Entries in insertion order.
    pub fn entries(&self) -> &[SummaryEntry] {
        &self.entries
    }

    /// Number of entries.
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    /// True when empty.
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn history_rows_and_columns_round_trip() {
        let mut h = History::new(&["t_s", "altitude_m"]);
        h.push(&[0.0, 10.0]);
        h.push(&[1.0, 5.0]);
        assert_eq!(h.len(), 2);
        assert_eq!(h.column("altitude_m"), Some(vec![10.0, 5.0]));
        assert_eq!(h.last(), Some(&[1.0, 5.0][..]));
        assert_eq!(h.column("nope"), None);
    }

    #[test]
    fn summary_set_replaces_in_place() {
        let mut s = Summary::new();
        s.set("a_m", 1.0);
        s.set("b_s", 2.0);
        s.set("a_m", 3.0);
        assert_eq!(s.len(), 2);
        assert_eq!(s.entries()[0].key, "a_m");
        assert_eq!(s.get("a_m"), Some(3.0));
    }
}
