//! Dispersion ellipses and the landing-point scatter.
//!
//! An ellipse of centre `c`, semi-axes `a ≥ 0` (along the orientation) and `b ≥ 0`, and
//! orientation `φ` (angle of the `a` axis from +x towards +y, radians) is the curve
//! `p(t) = c + a cos t (cos φ, sin φ) + b sin t (−sin φ, cos φ)`, `t ∈ [0, 2π]`.
//!
//! [`Ellipse::from_covariance`] builds the `k`-sigma ellipse of a 2×2 covariance matrix
//! `[[σxx, σxy], [σxy, σyy]]`: its semi-axes are `k √λ` for the eigenvalues
//! `λ = (σxx + σyy)/2 ± √(((σxx − σyy)/2)² + σxy²)` and `φ = ½ atan2(2σxy, σxx − σyy)`.
//! (For a bivariate normal, `k = 2.4477` encloses 95 % of the probability: `k² = −2 ln 0.05`.)

use crate::PlotError;
use crate::chart::{Chart, Series, SeriesStyle};
use crate::palette::Colour;

/// An ellipse in data units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ellipse {
    /// Centre (x, y).
    pub centre: (f64, f64),
    /// Semi-axis along the orientation direction (data units, ≥ 0).
    pub semi_axis_a: f64,
    /// Semi-axis perpendicular to it (data units, ≥ 0).
    pub semi_axis_b: f64,
    /// Angle of the `a` semi-axis from +x towards +y, radians.
    pub orientation_rad: f64,
}

impl Ellipse {
    /// A validated ellipse: finite values, non-negative semi-axes.
    pub fn new(
        centre: (f64, f64),
        semi_axis_a: f64,
        semi_axis_b: f64,
        orientation_rad: f64,
    ) -> Result<Ellipse, PlotError> {
        let finite = [
            centre.0,
            centre.1,
            semi_axis_a,
            semi_axis_b,
            orientation_rad,
        ]
        .iter()
        .all(|v| v.is_finite());
        if !finite {
            return Err(PlotError::InvalidEllipse(
                "every value must be finite".into(),
            ));
        }
        if semi_axis_a < 0.0 || semi_axis_b < 0.0 {
            return Err(PlotError::InvalidEllipse(format!(
                "semi-axes must be non-negative, got {semi_axis_a} and {semi_axis_b}"
            )));
        }
        Ok(Ellipse {
            centre,
            semi_axis_a,
            semi_axis_b,
            orientation_rad,
        })
    }

    /// The `k_sigma` ellipse of a covariance matrix `[[xx, xy], [xy, yy]]` around `mean`.
    /// Errors when the matrix is not symmetric positive semi-definite (to rounding) or a value
    /// is not finite.
    pub fn from_covariance(
        mean: (f64, f64),
        covariance: [[f64; 2]; 2],
        k_sigma: f64,
    ) -> Result<Ellipse, PlotError> {
        let [[xx, xy], [yx, yy]] = covariance;
        let scale = xx.abs().max(yy.abs()).max(xy.abs());
        if ![xx, xy, yx, yy, k_sigma].iter().all(|v| v.is_finite()) || k_sigma < 0.0 {
            return Err(PlotError::InvalidEllipse(
                "covariance and k_sigma must be finite, k_sigma non-negative".into(),
            ));
        }
        if (xy - yx).abs() > 1e-9 * scale {
            return Err(PlotError::InvalidEllipse(
                "covariance is not symmetric".into(),
            ));
        }
        let mid = 0.5 * (xx + yy);
        let radius = (0.25 * (xx - yy).powi(2) + xy * xy).sqrt();
        let (l1, l2) = (mid + radius, mid - radius);
        if l2 < -1e-12 * scale {
            return Err(PlotError::InvalidEllipse(
                "covariance is not positive semi-definite".into(),
            ));
        }
        let orientation = 0.5 * (2.0 * xy).atan2(xx - yy);
        Ellipse::new(
            mean,
            k_sigma * l1.max(0.0).sqrt(),
            k_sigma * l2.max(0.0).sqrt(),
            orientation,
        )
    }

    /// `segments + 1` points around the ellipse, the last equal to the first (closed).
    /// At least 8 segments are used.
    pub fn polyline(&self, segments: usize) -> Vec<(f64, f64)> {
        let n = segments.max(8);
        let (s, c) = self.orientation_rad.sin_cos();
        (0..=n)
            .map(|i| {
                let t = std::f64::consts::TAU * (i % n) as f64 / n as f64;
                let (u, v) = (self.semi_axis_a * t.cos(), self.semi_axis_b * t.sin());
                (self.centre.0 + u * c - v * s, self.centre.1 + u * s + v * c)
            })
            .collect()
    }
}

/// A scatter of `points` (e.g. landing points) with a dispersion ellipse and its centre, on
/// equal-aspect axes.
///
/// ```
/// use sarasim_plot::{scatter_with_ellipse, Ellipse};
/// let landing = vec![(1.0, 0.5), (-0.5, 0.2), (0.3, -0.8)];
/// let e = Ellipse::new((0.0, 0.0), 2.0, 1.0, 0.3).unwrap();
/// let chart = scatter_with_ellipse("Landing points", "east (km)", "north (km)",
///     "runs", landing, &e, "3σ ellipse");
/// assert_eq!(chart.series.len(), 3);
/// ```
pub fn scatter_with_ellipse(
    title: impl Into<String>,
    x_label: impl Into<String>,
    y_label: impl Into<String>,
    points_name: impl Into<String>,
    points: Vec<(f64, f64)>,
    ellipse: &Ellipse,
    ellipse_name: impl Into<String>,
) -> Chart {
    Chart::new(title, x_label, y_label)
        .series(Series::styled(points_name, points, SeriesStyle::Markers).with_colour(Colour::Blue))
        .series(Series::line(ellipse_name, ellipse.polyline(180)).with_colour(Colour::Vermillion))
        .series(
            Series::styled("centre", vec![ellipse.centre], SeriesStyle::Markers)
                .with_colour(Colour::Vermillion),
        )
        .equal_aspect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn polyline_points_satisfy_the_ellipse_equation() {
        let e = Ellipse::new((3.0, -2.0), 5.0, 2.0, 0.7).unwrap();
        let pts = e.polyline(64);
        assert_eq!(pts.len(), 65);
        assert_eq!(pts.first(), pts.last());
        let (s, c) = 0.7f64.sin_cos();
        for (x, y) in pts {
            let (dx, dy) = (x - 3.0, y + 2.0);
            let (u, v) = (dx * c + dy * s, -dx * s + dy * c);
            assert!(((u / 5.0).powi(2) + (v / 2.0).powi(2) - 1.0).abs() < 1e-12);
        }
    }

    #[test]
    fn covariance_ellipse_recovers_axes_and_orientation() {
        // Covariance of a distribution with σ = 3 along 30° and σ = 1 across it.
        let phi = 30f64.to_radians();
        let (s, c) = phi.sin_cos();
        let (l1, l2) = (9.0, 1.0);
        let cov = [
            [l1 * c * c + l2 * s * s, (l1 - l2) * s * c],
            [(l1 - l2) * s * c, l1 * s * s + l2 * c * c],
        ];
        let e = Ellipse::from_covariance((1.0, 2.0), cov, 2.0).unwrap();
        assert!((e.semi_axis_a - 6.0).abs() < 1e-12);
        assert!((e.semi_axis_b - 2.0).abs() < 1e-12);
        assert!((e.orientation_rad - phi).abs() < 1e-12);
    }

    #[test]
    fn invalid_ellipses_are_errors() {
        assert!(Ellipse::new((0.0, 0.0), -1.0, 1.0, 0.0).is_err());
        assert!(Ellipse::new((f64::NAN, 0.0), 1.0, 1.0, 0.0).is_err());
        assert!(Ellipse::from_covariance((0.0, 0.0), [[1.0, 2.0], [2.0, 1.0]], 1.0).is_err());
        assert!(Ellipse::from_covariance((0.0, 0.0), [[1.0, 0.5], [0.0, 1.0]], 1.0).is_err());
        // A degenerate (zero) covariance is a point, not an error.
        let point = Ellipse::from_covariance((1.0, 1.0), [[0.0, 0.0], [0.0, 0.0]], 3.0).unwrap();
        assert!(point.polyline(8).iter().all(|&p| p == (1.0, 1.0)));
    }
}
