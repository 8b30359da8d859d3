//! Axis fitting, tick placement and tick labels.
//!
//! Drawing happens in *axis space*: the value itself on a linear axis, `log10(value)` on a
//! log axis, so both kinds of axis share one linear plotting coordinate. This module maps
//! values into axis space ([`to_axis`]), fits a range to the data, and places ticks:
//! - linear: a "nice" step of 1, 2, 2.5 or 5 × 10^k giving about the requested number of
//!   ticks (the classic Heckbert "nice numbers" rule), with 4-5 minor ticks per step;
//! - log10: one major tick per decade (every k-th decade when there are many), minor ticks at
//!   2..9 × 10^k.
//!
//! Labels use the typographic minus sign and `×10ⁿ` with superscript exponents.

use crate::PlotError;
use crate::chart::Scale;

/// Maps a value to axis space; `None` when it cannot be drawn (non-finite, or non-positive on
/// a log axis).
pub(crate) fn to_axis(scale: Scale, value: f64) -> Option<f64> {
    match scale {
        Scale::Linear if value.is_finite() => Some(value),
        Scale::Log10 if value.is_finite() && value > 0.0 => Some(value.log10()),
        _ => None,
    }
}

/// A fitted axis, in axis space.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Axis {
    /// Scale of the axis.
    pub scale: Scale,
    /// Lower limit, axis space.
    pub lo: f64,
    /// Upper limit, axis space.
    pub hi: f64,
    /// Labelled ticks, axis space.
    pub major: Vec<f64>,
    /// Unlabelled ticks (light grid lines), axis space.
    pub minor: Vec<f64>,
    /// Linear tick step (unused on a log axis).
    step: f64,
    /// Common power of ten of linear labels written in scientific notation.
    exponent: Option<i32>,
}

/// Extent of data in axis space, accumulated point by point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Extent {
    /// Smallest value seen.
    pub min: f64,
    /// Largest value seen.
    pub max: f64,
}

impl Extent {
    /// No values yet.
    pub fn empty() -> Self {
        Self {
            min: f64::INFINITY,
            max: f64::NEG_INFINITY,
        }
    }

    /// Includes an axis-space value (ignores non-finite ones).
    pub fn add(&mut self, v: f64) {
        if v.is_finite() {
            self.min = self.min.min(v);
            self.max = self.max.max(v);
        }
    }

    /// True when no value was added.
    pub fn is_empty(&self) -> bool {
        self.min > self.max
    }
}

impl Axis {
    /// Fits an axis to data (axis-space extent) or to fixed limits given in value units.
    ///
    /// `pad` widens a fitted linear range by 5 % of its span on each side (never across zero
    /// when the data do not cross it); `target_ticks` is the approximate number of labelled
    /// ticks wanted.
    pub fn fit(
        name: &'static str,
        scale: Scale,
        data: Extent,
        fixed: Option<(f64, f64)>,
        pad: bool,
        target_ticks: usize,
    ) -> Result<Axis, PlotError> {
        let (lo, hi) = match fixed {
            Some((min, max)) => {
                let invalid = |reason| PlotError::InvalidRange {
                    axis: name,
                    min,
                    max,
                    reason,
                };
                if !(min.is_finite() && max.is_finite()) {
                    return Err(invalid("limits must be finite"));
                }
                if min >= max {
                    return Err(invalid("min must be below max"));
                }
                match (to_axis(scale, min), to_axis(scale, max)) {
                    (Some(lo), Some(hi)) => (lo, hi),
                    _ => return Err(invalid("a log axis needs positive limits")),
                }
            }
            None => fit_range(scale, data, pad),
        };
        Ok(Self::with_limits(scale, lo, hi, target_ticks))
    }

    /// An axis over fixed axis-space limits (`lo < hi`), with ticks.
    pub fn with_limits(scale: Scale, lo: f64, hi: f64, target_ticks: usize) -> Axis {
        let target = target_ticks.max(2);
        match scale {
            Scale::Linear => {
                let step = nice_step((hi - lo) / target as f64);
                let major = multiples(lo, hi, step);
                let minor_div = minor_divisions(step);
                let minor = multiples(lo, hi, step / minor_div)
                    .into_iter()
                    .filter(|v| !major.iter().any(|m| (m - v).abs() < step * 1e-6))
                    .collect();
                let largest = lo.abs().max(hi.abs());
                // Plain labels while they stay short: large values with a fine step (a 3.5 m
                // spread at 250 km, in m) read as 250135.5, not as a seven-digit mantissa.
                let plain_chars = {
                    let digits = decimals(step);
                    let integer = if largest >= 1.0 {
                        largest.log10().floor() as usize + 1
                    } else {
                        1
                    };
                    integer + digits + usize::from(digits > 0)
                };
                let plain = (1e-3..1e5).contains(&largest)
                    || (largest >= 1e5 && plain_chars <= MAX_PLAIN_LABEL_CHARS);
                let exponent = if plain {
                    None
                } else {
                    Some(largest.log10().floor() as i32)
                };
                Axis {
                    scale,
                    lo,
                    hi,
                    major,
                    minor,
                    step,
                    exponent,
                }
            }
            Scale::Log10 => {
                let first = lo.ceil() as i64;
                let last = hi.floor() as i64;
                let decades = (last - first + 1).max(1) as usize;
                let every = decades.div_ceil(target).max(1) as i64;
                let major: Vec<f64> = (first..=last)
                    .filter(|k| k.rem_euclid(every) == 0)
                    .map(|k| k as f64)
                    .collect();
                let mut minor = Vec::new();
                if every == 1 && decades <= 8 {
                    for k in (lo.floor() as i64)..=(hi.floor() as i64) {
                        for m in 2..=9 {
                            let v = k as f64 + f64::from(m).log10();
                            if v > lo && v < hi {
                                minor.push(v);
                            }
                        }
                    }
                } else {
                    minor = (first..=last)
                        .filter(|k| k.rem_euclid(every) != 0)
                        .map(|k| k as f64)
                        .collect();
                }
                Axis {
                    scale,
                    lo,
                    hi,
                    major,
                    minor,
                    step: 1.0,
                    exponent: None,
                }
            }
        }
    }

    /// Span of the axis in axis space.
    pub fn span(&self) -> f64 {
        self.hi - self.lo
    }

    /// The common factor of a linear axis whose labels are written as mantissas
    /// (`"×10⁻⁵"`), to be shown once at the end of the axis.
    pub fn multiplier(&self) -> Option<String> {
        match (self.scale, self.exponent) {
            (Scale::Linear, Some(e)) => Some(format!("×10{}", superscript(i64::from(e)))),
            _ => None,
        }
    }

    /// The label of a major tick (axis-space value); on a linear axis with a
    /// [`multiplier`](Self::multiplier), the mantissa.
    pub fn label(&self, v: f64) -> String {
        match self.scale {
            Scale::Log10 => format!("10{}", superscript(v.round() as i64)),
            Scale::Linear => match self.exponent {
                Some(e) => {
                    let unit = 10f64.powi(e);
                    let scaled = v / unit;
                    if scaled.abs() < self.step / unit * 1e-6 {
                        return "0".to_string();
                    }
                    let digits = decimals(self.step / unit);
                    minus(&format!("{scaled:.digits$}"))
                }
                None => {
                    let digits = decimals(self.step);
                    let v = if v.abs() < self.step * 1e-6 { 0.0 } else { v };
                    minus(&format!("{v:.digits$}"))
                }
            },
        }
    }
}

/// Longest plain (not ×10ⁿ) tick label of a linear axis over values ≥ 1e5, characters
/// without the sign.
pub const MAX_PLAIN_LABEL_CHARS: usize = 9;

/// Range in axis space fitted to data.
fn fit_range(scale: Scale, data: Extent, pad: bool) -> (f64, f64) {
    match scale {
        Scale::Linear => {
            if data.is_empty() {
                return (0.0, 1.0);
            }
            let (min, max) = (data.min, data.max);
            if max - min <= f64::EPSILON * min.abs().max(max.abs()) {
                // All equal: a window of ±10 % around the value (±1 around zero).
                let half = if min.abs() > 0.0 {
                    0.1 * min.abs()
                } else {
                    1.0
                };
                return (min - half, max + half);
            }
            if !pad {
                return (min, max);
            }
            let margin = 0.05 * (max - min);
            let lo = if min >= 0.0 {
                (min - margin).max(0.0)
            } else {
                min - margin
            };
            let hi = if max <= 0.0 {
                (max + margin).min(0.0)
            } else {
                max + margin
            };
            (lo, hi)
        }
        Scale::Log10 => {
            if data.is_empty() {
                return (0.0, 1.0);
            }
            // Whole decades, at least one.
            let lo = (data.min + 1e-9).floor();
            let mut hi = (data.max - 1e-9).ceil();
            if hi <= lo {
                hi = lo + 1.0;
            }
            (lo, hi)
        }
    }
}

/// The nice step (1, 2, 2.5 or 5 × 10^k) nearest above `raw`.
pub(crate) fn nice_step(raw: f64) -> f64 {
    if !(raw.is_finite() && raw > 0.0) {
        return 1.0;
    }
    let magnitude = 10f64.powf(raw.log10().floor());
    let normalised = raw / magnitude;
    let nice = if normalised <= 1.0 {
        1.0
    } else if normalised <= 2.0 {
        2.0
    } else if normalised <= 2.5 {
        2.5
    } else if normalised <= 5.0 {
        5.0
    } else {
        10.0
    };
    nice * magnitude
}

/// Minor divisions per major step: 0.2-spaced for steps of 1 and 5, 0.5 for 2 and 2.5.
fn minor_divisions(step: f64) -> f64 {
    let mantissa = step / 10f64.powf(step.log10().floor());
    if (mantissa - 2.0).abs() < 1e-6 {
        4.0
    } else {
        5.0
    }
}

/// Multiples of `step` within `[lo, hi]` (with a relative tolerance at the ends).
fn multiples(lo: f64, hi: f64, step: f64) -> Vec<f64> {
    let tolerance = step * 1e-9;
    let first = ((lo - tolerance) / step).ceil() as i64;
    let last = ((hi + tolerance) / step).floor() as i64;
    if last < first || last - first > 10_000 {
        return Vec::new();
    }
    (first..=last).map(|k| k as f64 * step).collect()
}

/// Decimals needed to print multiples of `step` exactly.
fn decimals(step: f64) -> usize {
    (0..10)
        .find(|&d| {
            let scaled = step * 10f64.powi(d as i32);
            (scaled - scaled.round()).abs() < 1e-6 * scaled.abs().max(1.0)
        })
        .unwrap_or(10)
}

/// Replaces a leading ASCII hyphen with the typographic minus sign.
fn minus(s: &str) -> String {
    match s.strip_prefix('-') {
        Some(rest) => format!("\u{2212}{rest}"),
        None => s.to_string(),
    }
}

/// An integer written in Unicode superscript digits.
fn superscript(n: i64) -> String {
    const DIGITS: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    let mut out = String::new();
    if n < 0 {
        out.push('⁻');
    }
    for c in n.unsigned_abs().to_string().chars() {
        let d = c.to_digit(10).unwrap_or(0) as usize;
        out.push(DIGITS[d]);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn extent(min: f64, max: f64) -> Extent {
        let mut e = Extent::empty();
        e.add(min);
        e.add(max);
        e
    }

    #[test]
    fn nice_steps_follow_the_1_2_2p5_5_sequence() {
        for (raw, step) in [
            (0.13, 0.2),
            (0.9, 1.0),
            (2.2, 2.5),
            (3.0, 5.0),
            (7.0, 10.0),
            (180.0, 200.0),
        ] {
            assert!((nice_step(raw) - step).abs() < 1e-12, "{raw} -> {step}");
        }
        assert!((nice_step(f64::NAN) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn linear_ticks_are_multiples_of_the_step_inside_the_range() {
        let axis = Axis::fit("y", Scale::Linear, extent(0.0, 97.0), None, true, 6).unwrap();
        assert!(
            axis.lo.abs() < 1e-12,
            "no padding below zero for data from 0"
        );
        assert!(axis.hi > 97.0);
        assert_eq!(axis.major.first().copied(), Some(0.0));
        for pair in axis.major.windows(2) {
            assert!((pair[1] - pair[0] - 20.0).abs() < 1e-9);
        }
        let labels: Vec<_> = axis.major.iter().map(|&v| axis.label(v)).collect();
        assert_eq!(labels, ["0", "20", "40", "60", "80", "100"]);
    }

    #[test]
    fn labels_carry_enough_decimals_and_a_true_minus() {
        let axis = Axis::with_limits(Scale::Linear, -1.0, 1.0, 8);
        let labels: Vec<_> = axis.major.iter().map(|&v| axis.label(v)).collect();
        assert_eq!(labels.first().map(String::as_str), Some("\u{2212}1.00"));
        assert!(labels.contains(&"0.00".to_string()) || labels.contains(&"0.0".to_string()));
    }

    #[test]
    fn tiny_values_use_a_common_power_of_ten() {
        let axis = Axis::with_limits(Scale::Linear, 0.0, 4e-4, 4);
        let last = axis.major.last().copied().unwrap_or(0.0);
        assert_eq!(axis.label(last), "4");
        assert_eq!(axis.multiplier().as_deref(), Some("×10⁻⁴"));
        assert_eq!(axis.label(0.0), "0");
    }

    #[test]
    fn log_axis_spans_whole_decades_with_one_tick_each() {
        let data = extent(3e-7f64.log10(), 5e-3f64.log10());
        let axis = Axis::fit("y", Scale::Log10, data, None, true, 8).unwrap();
        assert!((axis.lo + 7.0).abs() < 1e-12 && (axis.hi + 2.0).abs() < 1e-12);
        let labels: Vec<_> = axis.major.iter().map(|&v| axis.label(v)).collect();
        assert_eq!(labels, ["10⁻⁷", "10⁻⁶", "10⁻⁵", "10⁻⁴", "10⁻³", "10⁻²"]);
        assert_eq!(axis.minor.len(), 5 * 8);
    }

    #[test]
    fn degenerate_data_gives_a_usable_range() {
        let equal = Axis::fit("y", Scale::Linear, extent(5.0, 5.0), None, true, 5).unwrap();
        assert!(equal.lo < 5.0 && equal.hi > 5.0 && !equal.major.is_empty());
        let zero = Axis::fit("y", Scale::Linear, extent(0.0, 0.0), None, true, 5).unwrap();
        assert!(zero.lo < 0.0 && zero.hi > 0.0);
        let empty = Axis::fit("y", Scale::Log10, Extent::empty(), None, true, 5).unwrap();
        assert!(empty.hi > empty.lo);
        let single = Axis::fit("y", Scale::Log10, extent(-4.0, -4.0), None, true, 5).unwrap();
        assert!(single.hi > single.lo);
    }

    #[test]
    fn bad_fixed_ranges_are_errors() {
        let e = Extent::empty();
        assert!(Axis::fit("x", Scale::Linear, e, Some((1.0, 1.0)), false, 5).is_err());
        assert!(Axis::fit("x", Scale::Linear, e, Some((0.0, f64::NAN)), false, 5).is_err());
        assert!(Axis::fit("y", Scale::Log10, e, Some((0.0, 1.0)), false, 5).is_err());
        assert!(Axis::fit("y", Scale::Log10, e, Some((1e-7, 1e-2)), false, 5).is_ok());
    }

    #[test]
    fn values_that_cannot_be_drawn_are_rejected() {
        assert_eq!(to_axis(Scale::Log10, 0.0), None);
        assert_eq!(to_axis(Scale::Log10, -1.0), None);
        assert_eq!(to_axis(Scale::Linear, f64::INFINITY), None);
        assert_eq!(to_axis(Scale::Log10, 100.0), Some(2.0));
    }

    #[test]
    fn a_fine_step_on_large_values_keeps_plain_labels() {
        // a 3.5 m spread of landing downranges near 250 km, in metres
        let axis = Axis::with_limits(Scale::Linear, 250_134.0, 250_137.5, 6);
        assert_eq!(axis.multiplier(), None);
        let labels: Vec<_> = axis.major.iter().map(|&v| axis.label(v)).collect();
        assert_eq!(labels, ["250134", "250135", "250136", "250137"]);
        let axis = Axis::with_limits(Scale::Linear, 250_135.0, 250_135.4, 4);
        assert_eq!(axis.multiplier(), None);
        assert_eq!(axis.label(axis.major[1]), "250135.1");
        // values too long for plain labels keep the common power of ten
        let axis = Axis::with_limits(Scale::Linear, 1.0e9, 1.0e9 + 5.0, 5);
        assert_eq!(axis.multiplier().as_deref(), Some("×10⁹"));
        let axis = Axis::with_limits(Scale::Linear, 0.0, 4e5, 4);
        assert_eq!(axis.multiplier(), None);
        assert_eq!(axis.label(4e5), "400000");
    }
}
