//! Histograms of sampled outputs (Monte Carlo campaigns).
//!
//! Bins are uniform. [`Bins::Auto`] uses the Freedman–Diaconis width
//! `h = 2 · IQR · n^(-1/3)` (Freedman & Diaconis 1981), robust to outliers, falling back to
//! Sturges' rule `k = ⌈log2 n⌉ + 1` when the interquartile range is zero; the count is kept
//! within 1..=[`MAX_BINS`]. Non-finite samples are skipped and counted in
//! [`Histogram::skipped`].

use crate::PlotError;
use crate::chart::{Chart, LegendPosition, Series, SeriesStyle};

/// Largest number of bins a histogram may have.
pub const MAX_BINS: usize = 1000;

/// How to choose the bins.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Bins {
    /// Freedman–Diaconis width (Sturges when the IQR is zero), at most 200 bins.
    Auto,
    /// This many equal bins spanning the data (1..=[`MAX_BINS`]).
    Count(usize),
    /// Bins of this width (data units), aligned on multiples of the width.
    Width(f64),
}

/// Counts of samples in uniform bins.
#[derive(Debug, Clone, PartialEq)]
pub struct Histogram {
    /// Bin edges, ascending, one more than the bins.
    pub edges: Vec<f64>,
    /// Samples per bin (a sample on an inner edge goes to the bin above it; the top edge is
    /// included in the last bin).
    pub counts: Vec<u64>,
    /// Non-finite samples that were skipped.
    pub skipped: usize,
}

impl Histogram {
    /// Bins the finite values of `values`.
    ///
    /// Errors: [`PlotError::NoData`] when no value is finite, [`PlotError::InvalidBins`] for a
    /// zero or too large bin count or a non-positive or non-finite width.
    pub fn from_data(values: &[f64], bins: Bins) -> Result<Histogram, PlotError> {
        let mut finite: Vec<f64> = values.iter().copied().filter(|v| v.is_finite()).collect();
        let skipped = values.len() - finite.len();
        if finite.is_empty() {
            return Err(PlotError::NoData("histogram of no finite value".into()));
        }
        finite.sort_by(f64::total_cmp);
        let (min, max) = (finite[0], finite[finite.len() - 1]);
        let n = finite.len();

        let (lo, width, count) = if max - min <= f64::EPSILON * min.abs().max(max.abs()) {
            // All samples equal: one bin centred on the value.
            let width = match bins {
                Bins::Width(w) => checked_width(w)?,
                Bins::Count(c) => {
                    checked_count(c)?;
                    if min.abs() > 0.0 {
                        0.1 * min.abs()
                    } else {
                        1.0
                    }
                }
                Bins::Auto => {
                    if min.abs() > 0.0 {
                        0.1 * min.abs()
                    } else {
                        1.0
                    }
                }
            };
            (min - 0.5 * width, width, 1)
        } else {
            match bins {
                Bins::Count(c) => {
                    checked_count(c)?;
                    (min, (max - min) / c as f64, c)
                }
                Bins::Width(w) => {
                    let w = checked_width(w)?;
                    let lo = (min / w).floor() * w;
                    let count = (((max - lo) / w).floor() as usize + 1).min(MAX_BINS + 1);
                    if count > MAX_BINS {
                        return Err(PlotError::InvalidBins(format!(
                            "width {w} gives more than {MAX_BINS} bins"
                        )));
                    }
                    (lo, w, count)
                }
                Bins::Auto => {
                    // Quantiles by linear interpolation between order statistics.
                    let q = |p: f64| {
                        let pos = (n - 1) as f64 * p;
                        let (i, frac) = (pos.floor() as usize, pos.fract());
                        let next = finite[(i + 1).min(n - 1)];
                        finite[i] + frac * (next - finite[i])
                    };
                    let iqr = q(0.75) - q(0.25);
                    let count = if iqr > 0.0 {
                        let h = 2.0 * iqr / (n as f64).cbrt();
                        ((max - min) / h).ceil() as usize
                    } else {
                        (n as f64).log2().ceil() as usize + 1
                    };
                    let count = count.clamp(1, 200);
                    (min, (max - min) / count as f64, count)
                }
            }
        };
        let edges: Vec<f64> = (0..=count).map(|i| lo + i as f64 * width).collect();
        let mut counts = vec![0u64; count];
        for v in &finite {
            let i = (((v - lo) / width).floor().max(0.0) as usize).min(count - 1);
            counts[i] += 1;
        }
        Ok(Histogram {
            edges,
            counts,
            skipped,
        })
    }

    /// Bin centres.
    pub fn centres(&self) -> Vec<f64> {
        self.edges.windows(2).map(|e| 0.5 * (e[0] + e[1])).collect()
    }

    /// Total number of samples binned.
    pub fn total(&self) -> u64 {
        self.counts.iter().sum()
    }

    /// The histogram as a bar series, heights = counts.
    pub fn series(&self, name: impl Into<String>) -> Series {
        let points = self
            .centres()
            .into_iter()
            .zip(&self.counts)
            .map(|(c, &n)| (c, n as f64))
            .collect();
        Series::styled(name, points, SeriesStyle::Bars)
    }

    /// A chart of this histogram, y axis "runs", no legend.
    pub fn chart(&self, title: impl Into<String>, x_label: impl Into<String>) -> Chart {
        Chart::new(title, x_label, "runs")
            .series(self.series(""))
            .legend(LegendPosition::Hidden)
    }
}

/// Bins `values` and returns the chart (see [`Histogram::from_data`] for the errors).
///
/// ```
/// use sarasim_plot::{histogram, Bins};
/// let g_m = [1.1e-5, 1.3e-5, 0.9e-5, 1.2e-5, 1.0e-5];
/// let chart = histogram("Residual acceleration", "G_m (g)", &g_m, Bins::Auto).unwrap();
/// assert_eq!(chart.series.len(), 1);
/// ```
pub fn histogram(
    title: impl Into<String>,
    x_label: impl Into<String>,
    values: &[f64],
    bins: Bins,
) -> Result<Chart, PlotError> {
    Ok(Histogram::from_data(values, bins)?.chart(title, x_label))
}

fn checked_count(c: usize) -> Result<usize, PlotError> {
    if (1..=MAX_BINS).contains(&c) {
        Ok(c)
    } else {
        Err(PlotError::InvalidBins(format!(
            "bin count {c} is not in 1..={MAX_BINS}"
        )))
    }
}

fn checked_width(w: f64) -> Result<f64, PlotError> {
    if w.is_finite() && w > 0.0 {
        Ok(w)
    } else {
        Err(PlotError::InvalidBins(format!(
            "bin width {w} must be positive and finite"
        )))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_add_up_and_respect_edges() {
        let h = Histogram::from_data(&[0.0, 0.5, 1.0, 1.5, 2.0, f64::NAN], Bins::Count(2)).unwrap();
        assert_eq!(h.edges, vec![0.0, 1.0, 2.0]);
        assert_eq!(
            h.counts,
            vec![2, 3],
            "1.0 goes up, the top edge 2.0 is in the last bin"
        );
        assert_eq!(h.skipped, 1);
        assert_eq!(h.total(), 5);
    }

    #[test]
    fn freedman_diaconis_bins_a_uniform_sample_sensibly() {
        // 1000 evenly spread samples on [0, 1) and two at 1.43: IQR ≈ 0.5 (the outliers barely
        // move it), h = 2 · 0.5 / 1000^(1/3) ≈ 0.1, range 1.43 -> ⌈14.3⌉ = 15 bins of 0.0953,
        // each of the first ten holding about 95 samples.
        let mut values: Vec<f64> = (0..1000).map(|i| i as f64 / 1000.0).collect();
        values.extend([1.43, 1.43]);
        let h = Histogram::from_data(&values, Bins::Auto).unwrap();
        assert_eq!(h.counts.len(), 15);
        assert!(
            h.counts[..10].iter().all(|&c| (94..=97).contains(&c)),
            "{:?}",
            h.counts
        );
        assert_eq!(h.counts[14], 2);
    }

    #[test]
    fn width_bins_align_on_multiples() {
        let h = Histogram::from_data(&[0.3, 1.7, 2.2], Bins::Width(1.0)).unwrap();
        assert_eq!(h.edges, vec![0.0, 1.0, 2.0, 3.0]);
        assert_eq!(h.counts, vec![1, 1, 1]);
    }

    #[test]
    fn degenerate_samples_give_one_bin_or_an_error() {
        let h = Histogram::from_data(&[4.0; 10], Bins::Auto).unwrap();
        assert_eq!(h.counts, vec![10]);
        assert!(h.edges[0] < 4.0 && h.edges[1] > 4.0);
        assert!(matches!(
            Histogram::from_data(&[], Bins::Auto),
            Err(PlotError::NoData(_))
        ));
        assert!(Histogram::from_data(&[f64::NAN, f64::INFINITY], Bins::Auto).is_err());
        assert!(Histogram::from_data(&[1.0, 2.0], Bins::Count(0)).is_err());
        assert!(Histogram::from_data(&[1.0, 2.0], Bins::Width(-1.0)).is_err());
        assert!(Histogram::from_data(&[0.0, 1e9], Bins::Width(1.0)).is_err());
    }
}
