//! Multi-panel figures: several charts in a grid in one image (e.g. a 2 × 2 mission
//! overview). Panels fill the grid row by row; each panel is laid out like a stand-alone chart
//! of the panel's size.

use crate::chart::Chart;

/// Several charts in a grid, with an optional overall title.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Figure {
    /// Title above the grid (may be empty).
    pub title: String,
    /// Panels per row (at least 1 is used).
    pub columns: usize,
    /// The panels, row by row.
    pub charts: Vec<Chart>,
}

impl Figure {
    /// An empty figure with `columns` panels per row.
    pub fn new(title: impl Into<String>, columns: usize) -> Self {
        Self {
            title: title.into(),
            columns,
            charts: Vec::new(),
        }
    }

    /// Adds a panel.
    pub fn chart(mut self, chart: Chart) -> Self {
        self.charts.push(chart);
        self
    }

    /// Grid shape (rows, columns) for the panels.
    pub fn grid(&self) -> (usize, usize) {
        let columns = self.columns.max(1).min(self.charts.len().max(1));
        (self.charts.len().div_ceil(columns), columns)
    }
}
