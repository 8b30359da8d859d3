//! Unit tests of `render`.

use super::*;

#[test]
fn clipping_keeps_inside_segments_and_splits_at_exits() {
    let run = [(-1.0, 0.5), (0.5, 0.5), (2.0, 0.5), (2.0, 0.6), (0.5, 0.6)];
    let pieces = clip_polyline(&run, (0.0, 1.0), (0.0, 1.0));
    assert_eq!(pieces.len(), 2);
    assert_eq!(pieces[0], vec![(0.0, 0.5), (0.5, 0.5), (1.0, 0.5)]);
    assert_eq!(pieces[1], vec![(1.0, 0.6), (0.5, 0.6)]);
    assert!(clip_polyline(&[(2.0, 2.0), (3.0, 3.0)], (0.0, 1.0), (0.0, 1.0)).is_empty());
    // Ends that are not clipped are kept exactly, so an inside polyline stays whole even
    // where a + (b - a) != b in floating point.
    let wiggle: Vec<_> = (0..500)
        .map(|i| (i as f64 * 0.01, (i as f64 * 0.37).sin() * 0.3 + 0.5))
        .collect();
    assert_eq!(
        clip_polyline(&wiggle, (0.0, 5.0), (0.0, 1.0)),
        vec![wiggle.clone()]
    );
}

#[test]
fn thinning_removes_only_subpixel_vertices() {
    let dense: Vec<_> = (0..=1000).map(|i| (i as f64 * 1e-3, 0.0)).collect();
    let thinned = thin(dense, (0.01, 0.01));
    assert!(thinned.len() <= 102, "{}", thinned.len());
    assert_eq!(thinned.first(), Some(&(0.0, 0.0)));
    assert_eq!(thinned.last(), Some(&(1.0, 0.0)));
    // A spike taller than the threshold survives.
    let spike = vec![(0.0, 0.0), (0.001, 1.0), (0.002, 0.0), (1.0, 0.0)];
    assert_eq!(thin(spike.clone(), (0.01, 0.01)).len(), 4);
}

#[test]
fn bars_span_the_bin_spacing_from_zero() {
    let runs = vec![vec![(0.5, 3.0), (1.5, 1.0)]];
    let bars = bar_rects(&runs, (0.0, 2.0), (0.0, 4.0));
    assert_eq!(
        bars,
        vec![((0.0, 0.0), (1.0, 3.0)), ((1.0, 0.0), (2.0, 1.0))]
    );
}
