//! Unit tests of the walk.

use super::*;
use crate::color::Rgba8;
use crate::grid::{BBox, Grid};
use crate::sample::{Level, SampleVolume};

fn pyramid_of(dims: [usize; 3]) -> SampleVolume {
    let (_, widths) = SampleVolume::level_dims(dims);
    let levels = widths.iter().map(|&w| Level::new(w)).collect();
    SampleVolume::from_levels(Grid::new(dims, BBox::UNIT), levels)
}

/// Walks always descending to the leaves; returns (leaf index, length) pairs.
fn leaves_along(sv: &SampleVolume, o: [f32; 3], d: [f32; 3]) -> Vec<([i32; 3], f32)> {
    let pyr = Pyramid::new(sv);
    let mut stack = WalkStack::new();
    let mut w = Walker::new(&pyr, o, d, &mut stack);
    let mut out = Vec::new();
    while let Some((_, len, leaf, _)) = w.current() {
        if leaf {
            out.push((w.idx, len));
            w.advance();
        } else {
            w.descend();
        }
    }
    out
}

/// A ray with a NaN or infinite start or direction ends at once (a NaN direction
/// component has no sign to step by, so such a walk once stayed in its first cell
/// for ever); checked on a thread with a deadline, so that a regression fails.
#[test]
fn non_finite_rays_end_at_once() {
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let sv = pyramid_of([8, 8, 8]);
        let (n, i) = (f32::NAN, f32::INFINITY);
        let mut counts = Vec::new();
        for (o, d) in [
            ([4.0, 4.0, 4.0], [n, n, n]),
            ([4.0, 4.0, 4.0], [n, 0.5, 0.5]),
            ([4.0, 4.0, 4.0], [i, 0.0, 0.0]),
            ([n, 4.0, 4.0], [0.5, 0.5, 0.5]),
            ([-i, 4.0, 4.0], [1.0, 0.0, 0.0]),
        ] {
            counts.push(leaves_along(&sv, o, d).len());
        }
        tx.send(counts).unwrap();
    });
    let counts = rx
        .recv_timeout(std::time::Duration::from_secs(30))
        .expect("a walk along a non-finite ray did not end");
    assert_eq!(counts, vec![0; 5]);
}

#[test]
fn axis_ray_visits_every_leaf_in_order() {
    let sv = pyramid_of([8, 8, 8]);
    let v = leaves_along(&sv, [2.5, 3.5, 0.0], [0.0, 0.0, 1.0]);
    assert_eq!(v.len(), 8);
    for (k, (idx, len)) in v.iter().enumerate() {
        assert_eq!(*idx, [2, 3, k as i32]);
        assert!((len - 1.0).abs() < 1e-6);
    }
    let back = leaves_along(&sv, [2.5, 3.5, 8.0], [0.0, 0.0, -1.0]);
    assert_eq!(
        back.iter().map(|(i, _)| i[2]).collect::<Vec<_>>(),
        (0..8).rev().collect::<Vec<_>>()
    );
}

#[test]
fn diagonal_ray_lengths_sum_to_the_chord() {
    let sv = pyramid_of([16, 16, 16]);
    let d = [0.3f32, 0.5, 0.8];
    let n = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
    let d = d.map(|x| x / n);
    let v = leaves_along(&sv, [0.2, 0.1, 0.0], d);
    let total: f32 = v.iter().map(|x| x.1).sum();
    // Leaves z at 16: t = 16/dz; or y at 16, x at 16, whichever first.
    let t_exit = [(16.0 - 0.2) / d[0], (16.0 - 0.1) / d[1], 16.0 / d[2]]
        .into_iter()
        .fold(f32::INFINITY, f32::min);
    assert!((total - t_exit).abs() < 1e-3, "{total} {t_exit}");
    // Consecutive leaves are face neighbours.
    for w in v.windows(2) {
        let diff: i32 = (0..3).map(|a| (w[1].0[a] - w[0].0[a]).abs()).sum();
        assert!(diff <= 1, "{w:?}");
    }
}

#[test]
fn padding_is_skipped_and_coarse_cells_straddle() {
    // 6 voxels: L = 3, N = 8; level 1 has 1 cell of 4... widths [1,1,2,3]→ per axis.
    let sv = pyramid_of([6, 6, 6]);
    let v = leaves_along(&sv, [0.5, 0.5, 0.0], [0.0, 0.0, 1.0]);
    assert_eq!(v.len(), 6);
    // Accepting at level 1: the cell spanning [4, 8) exists (width 2 at level 2 is
    // ceil(3/2)) and is integrated over its whole length, padding included.
    let pyr = Pyramid::new(&sv);
    let mut stack = WalkStack::new();
    let mut w = Walker::new(&pyr, [0.5, 0.5, 0.0], [0.0, 0.0, 1.0], &mut stack);
    let mut lens = Vec::new();
    while let Some((_, len, _, _)) = w.current() {
        assert_eq!(w.level(), 1);
        lens.push(len);
        w.advance();
    }
    assert_eq!(lens, vec![4.0, 4.0]);
    let _ = Rgba8::CLEAR;
}

#[test]
fn mid_cell_start_gives_partial_length() {
    let sv = pyramid_of([4, 4, 4]);
    let v = leaves_along(&sv, [1.5, 1.5, 2.25], [0.0, 0.0, 1.0]);
    assert_eq!(v.len(), 2);
    assert_eq!(v[0].0, [1, 1, 2]);
    assert!((v[0].1 - 0.75).abs() < 1e-6);
}

#[test]
fn axis_tables_are_kept_while_the_levels_keep_their_shapes() {
    let a = pyramid_of([6, 6, 6]);
    let b = pyramid_of([6, 6, 6]);
    let c = pyramid_of([9, 5, 6]);
    let mut cache = None;
    let first = Pyramid::with_tables(&a, &mut cache, &mut None, (255, 1))
        ._axis
        .clone();
    // The same shapes (another volume of them): the kept tables.
    let again = Pyramid::with_tables(&b, &mut cache, &mut None, (255, 1))
        ._axis
        .clone();
    assert!(std::sync::Arc::ptr_eq(&first, &again));
    // Other shapes: made afresh and kept instead, and the same as a pyramid's own.
    let other = Pyramid::with_tables(&c, &mut cache, &mut None, (255, 1))
        ._axis
        .clone();
    assert!(!std::sync::Arc::ptr_eq(&first, &other));
    assert!(std::sync::Arc::ptr_eq(
        &other,
        cache.as_ref().expect("kept")
    ));
    assert_eq!(other.tables, Pyramid::new(&c)._axis.tables);
    assert_ne!(other.tables, first.tables);
    // A walk through the kept tables is the walk through fresh ones.
    let pyr = Pyramid::with_tables(&c, &mut cache, &mut None, (255, 1));
    let mut stack = WalkStack::new();
    let mut w = Walker::new(&pyr, [0.5, 4.5, 0.0], [0.6, -0.3, 0.74], &mut stack);
    let mut kept = Vec::new();
    while let Some((_, len, leaf, _)) = w.current() {
        if leaf {
            kept.push((w.idx, len));
            w.advance();
        } else {
            w.descend();
        }
    }
    assert!(!kept.is_empty());
    assert_eq!(kept, leaves_along(&c, [0.5, 4.5, 0.0], [0.6, -0.3, 0.74]));
}

/// A walk paused at a point and taken up on its own stack ([`Walker::resume_on_stack`])
/// goes on exactly as one taken up afresh ([`Walker::resume`]) and as the walk that
/// never paused: the same cells, levels and exit parameters, for rays in several
/// directions paused at several points.
#[test]
fn a_walk_resumed_on_its_stack_goes_on_as_the_unpaused_walk() {
    let sv = pyramid_of([16, 12, 10]);
    let pyr = Pyramid::new(&sv);
    // Every cell visited (level, index, entry t, length), descending to the leaves.
    let rest = |w: &mut Walker| {
        let mut out = Vec::new();
        while let Some((_, len, leaf, _)) = w.current() {
            out.push((w.level, w.idx, w.t.to_bits(), len.to_bits()));
            if leaf {
                w.advance();
            } else {
                w.descend();
            }
        }
        out
    };
    let rays = [
        ([0.0, 3.3, 2.1], [0.9, 0.3, 0.2]),
        ([15.9, 0.2, 9.7], [-0.5, 0.6, -0.4]),
        ([7.1, 11.9, 0.0], [0.1, -0.8, 0.55]),
    ];
    let mut paused = 0;
    for (o, d) in rays {
        let mut stack = WalkStack::new();
        let whole = rest(&mut Walker::new(&pyr, o, d, &mut stack));
        for stop in [1.5f32, 4.0, 7.25] {
            let mut stack = WalkStack::new();
            let mut w = Walker::new(&pyr, o, d, &mut stack);
            w.stop_at(stop);
            let front = rest(&mut w);
            if !w.paused() {
                continue;
            }
            paused += 1;
            let (t, level, idx) = (w.t(), w.level(), w.index());
            let mut fresh_stack = WalkStack::new();
            let mut fresh =
                Walker::resume(&pyr, o, d, (t, level, idx), &mut fresh_stack).expect("resumed");
            let fresh = rest(&mut fresh);
            let mut again =
                Walker::resume_on_stack(&pyr, (t, level, idx), &mut stack).expect("resumed");
            let again = rest(&mut again);
            assert_eq!(again, fresh, "ray {o:?} {d:?} paused at {stop}");
            let joined: Vec<_> = front.iter().chain(&again).copied().collect();
            assert_eq!(joined, whole, "ray {o:?} {d:?} paused at {stop}");
        }
    }
    assert_eq!(paused, 9, "every walk pauses");
}

/// Ray casters of one process whose pieces hold the same coarse summary share one class
/// table per setting (`CoarseClasses::shared`), a table for other settings is another,
/// and a table no caster keeps any more is made again.
#[test]
fn coarse_class_tables_are_shared_by_summary_and_settings() {
    use crate::sample::CoarseSummary;
    use std::sync::Arc;
    let cells = vec![[0u8, 0, 0], [100, 20, 200], [10, 200, 255], [30, 5, 40]];
    let summary = Arc::new(CoarseSummary {
        levels: vec![([2, 1, 2], cells)],
    });
    let a = pyramid::CoarseClasses::shared(&summary, 8, 1);
    let b = pyramid::CoarseClasses::shared(&summary, 8, 1);
    assert!(Arc::ptr_eq(&a, &b));
    let c = pyramid::CoarseClasses::shared(&summary, 30, 1);
    assert!(!Arc::ptr_eq(&a, &c));
    assert_ne!(a.levels, c.levels, "the settings change the classes");
    // Another summary with the same cells is another table.
    let other = Arc::new((*summary).clone());
    let d = pyramid::CoarseClasses::shared(&other, 8, 1);
    assert!(!Arc::ptr_eq(&a, &d));
    assert_eq!(a.levels, d.levels);
    let weak = Arc::downgrade(&a);
    drop((a, b));
    assert!(
        weak.upgrade().is_none(),
        "the registry keeps no table alive"
    );
    let e = pyramid::CoarseClasses::shared(&summary, 8, 1);
    assert_eq!(e.levels, d.levels);
}
