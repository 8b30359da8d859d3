//! Data to drawable geometry, in axis space: a series split into runs at skipped points, its
//! extent, clipping to the plot rectangle (Liang–Barsky) and thinning to one vertex per
//! quarter pixel, so plotters only ever sees finite, in-range coordinates.

use crate::axis::{Extent, to_axis};
use crate::chart::Scale;

/// One series mapped to axis space: runs of drawable points.
pub(super) struct Prepared {
    pub(super) runs: Vec<Vec<(f64, f64)>>,
}

pub(super) fn prepare(
    points: &[(f64, f64)],
    xs: Scale,
    ys: Scale,
    extent: &mut (Extent, Extent),
) -> Prepared {
    let mut runs = Vec::new();
    let mut run = Vec::new();
    for &(x, y) in points {
        match (to_axis(xs, x), to_axis(ys, y)) {
            (Some(ax), Some(ay)) => {
                extent.0.add(ax);
                extent.1.add(ay);
                run.push((ax, ay));
            }
            _ => {
                if !run.is_empty() {
                    runs.push(std::mem::take(&mut run));
                }
            }
        }
    }
    if !run.is_empty() {
        runs.push(run);
    }
    Prepared { runs }
}

/// Clips the segment a–b to the rectangle (Liang–Barsky); `None` when it lies outside.
pub(super) fn clip_segment(
    a: (f64, f64),
    b: (f64, f64),
    x: (f64, f64),
    y: (f64, f64),
) -> Option<((f64, f64), (f64, f64))> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [
        (-dx, a.0 - x.0),
        (dx, x.1 - a.0),
        (-dy, a.1 - y.0),
        (dy, y.1 - a.1),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
            if t0 > t1 {
                return None;
            }
        }
    }
    // Unclipped ends are returned exactly, so consecutive segments still join.
    let start = if t0 > 0.0 {
        (a.0 + t0 * dx, a.1 + t0 * dy)
    } else {
        a
    };
    let end = if t1 < 1.0 {
        (a.0 + t1 * dx, a.1 + t1 * dy)
    } else {
        b
    };
    Some((start, end))
}

/// Clips a polyline to the rectangle, splitting it where it leaves and re-enters.
pub(crate) fn clip_polyline(
    run: &[(f64, f64)],
    x: (f64, f64),
    y: (f64, f64),
) -> Vec<Vec<(f64, f64)>> {
    let inside = |p: (f64, f64)| p.0 >= x.0 && p.0 <= x.1 && p.1 >= y.0 && p.1 <= y.1;
    let mut out = Vec::new();
    if run.len() == 1 {
        if inside(run[0]) {
            out.push(vec![run[0]]);
        }
        return out;
    }
    let mut current: Vec<(f64, f64)> = Vec::new();
    for pair in run.windows(2) {
        match clip_segment(pair[0], pair[1], x, y) {
            Some((a, b)) => {
                if current.last() != Some(&a) {
                    if !current.is_empty() {
                        out.push(std::mem::take(&mut current));
                    }
                    current.push(a);
                }
                current.push(b);
            }
            None => {
                if !current.is_empty() {
                    out.push(std::mem::take(&mut current));
                }
            }
        }
    }
    if !current.is_empty() {
        out.push(current);
    }
    out
}

/// Drops vertices closer than `min_step` (axis space per axis, from a quarter pixel) to the
/// last kept one, keeping the last vertex: invisible detail, not shape, is removed.
pub(super) fn thin(run: Vec<(f64, f64)>, min_step: (f64, f64)) -> Vec<(f64, f64)> {
    if run.len() < 3 {
        return run;
    }
    let mut out = Vec::with_capacity(run.len());
    let last = run[run.len() - 1];
    for p in run {
        match out.last() {
            Some(&(qx, qy)) => {
                let (dx, dy): (f64, f64) = ((p.0 - qx) / min_step.0, (p.1 - qy) / min_step.1);
                if dx.abs() >= 1.0 || dy.abs() >= 1.0 {
                    out.push(p);
                }
            }
            None => out.push(p),
        }
    }
    if out.last() != Some(&last) {
        out.push(last);
    }
    out
}
