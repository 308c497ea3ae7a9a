//! The geometry of drawing a line: what of it lies inside the plot, and what of a dense
//! line a plot's pixel columns can show.

use std::ops::Range;

/// The part of the segment `a`–`b` inside the rectangle `xr` × `yr`, if any
/// (Liang–Barsky: the segment's parameter range narrowed by each of the four borders).
pub(super) fn clip_segment(
    a: (f64, f64),
    b: (f64, f64),
    xr: &Range<f64>,
    yr: &Range<f64>,
) -> Option<((f64, f64), (f64, f64))> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0_f64, 1.0_f64);
    let borders = [
        (-dx, a.0 - xr.start),
        (dx, xr.end - a.0),
        (-dy, a.1 - yr.start),
        (dy, yr.end - a.1),
    ];
    for (p, q) in borders {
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
    let at = |t: f64| {
        if t == 0.0 {
            a
        } else if t == 1.0 {
            b
        } else {
            (a.0 + t * dx, a.1 + t * dy)
        }
    };
    Some((at(t0), at(t1)))
}

/// The runs of the polyline `p` inside `xr` × `yr`: a segment that crosses a border is cut
/// there, and a run ends where the line leaves the rectangle.
pub(super) fn clip_line(
    p: &[(f64, f64)],
    xr: &Range<f64>,
    yr: &Range<f64>,
) -> Vec<Vec<(f64, f64)>> {
    let mut runs: Vec<Vec<(f64, f64)>> = Vec::new();
    if let [only] = p {
        if clip_segment(*only, *only, xr, yr).is_some() {
            runs.push(vec![*only]);
        }
        return runs;
    }
    let mut open = false;
    for w in p.windows(2) {
        match clip_segment(w[0], w[1], xr, yr) {
            None => open = false,
            Some((a, b)) => {
                match runs.last_mut() {
                    Some(run) if open => run.push(b),
                    _ => runs.push(vec![a, b]),
                }
                // a segment cut short has left the rectangle
                open = b == w[1];
            }
        }
    }
    runs
}

/// The points of a line that a plot `columns` pixels wide shows. With more than four points
/// a column, each column keeps its first, lowest, highest and last point, in their order
/// (the M4 reduction of Jugel, Jerzak, Hackenbroich & Markl, 2014), so the line drawn covers
/// the pixels the full one would, and a dense history (a full crossing at 1 ms) is drawn
/// as its solid band instead of a thicket of crossing segments. Lines whose `x` is not
/// non-decreasing (a deflected shape drawn back) are kept whole.
pub(super) fn decimate(x: &[f64], y: &[f64], xr: &Range<f64>, columns: u32) -> Vec<(f64, f64)> {
    let columns = columns.max(1) as usize;
    let sorted = x.windows(2).all(|w| w[0] <= w[1]);
    if x.len() <= 4 * columns || !sorted {
        return x.iter().copied().zip(y.iter().copied()).collect();
    }
    let scale = columns as f64 / (xr.end - xr.start);
    let column = |v: f64| ((v - xr.start) * scale).floor() as i64;
    let mut out = Vec::with_capacity(4 * columns + 4);
    let mut first = 0;
    while first < x.len() {
        let c = column(x[first]);
        let (mut last, mut lo, mut hi) = (first, first, first);
        while last + 1 < x.len() && column(x[last + 1]) == c {
            last += 1;
            if y[last] < y[lo] {
                lo = last;
            }
            if y[last] > y[hi] {
                hi = last;
            }
        }
        let mut keep = [first, lo, hi, last];
        keep.sort_unstable();
        for (n, &k) in keep.iter().enumerate() {
            if n == 0 || k != keep[n - 1] {
                out.push((x[k], y[k]));
            }
        }
        first = last + 1;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Requirement (§3): a segment is cut where it crosses the plot's border (the cut point
    /// on the segment's line), kept whole inside, dropped outside; a polyline that leaves
    /// and re-enters is two runs.
    #[test]
    fn lines_are_cut_at_the_axes() {
        let (xr, yr) = (0.0..10.0, 0.0..1.0);
        assert_eq!(
            clip_segment((1.0, 0.5), (2.0, 0.25), &xr, &yr),
            Some(((1.0, 0.5), (2.0, 0.25)))
        );
        // from (5, 0.5) to (15, 1.5) leaves at x = 10 (y = 1.0 there as well)
        let (a, b) = clip_segment((5.0, 0.5), (15.0, 1.5), &xr, &yr).unwrap();
        assert_eq!(a, (5.0, 0.5));
        assert!((b.0 - 10.0).abs() < 1e-12 && (b.1 - 1.0).abs() < 1e-12);
        // from (-2, 0.2) to (2, 0.6) enters at x = 0, y = 0.4
        let (a, _) = clip_segment((-2.0, 0.2), (2.0, 0.6), &xr, &yr).unwrap();
        assert!(a.0.abs() < 1e-12 && (a.1 - 0.4).abs() < 1e-12);
        assert_eq!(clip_segment((11.0, 0.5), (12.0, 0.5), &xr, &yr), None);
        let zigzag = [(1.0, 0.5), (3.0, 2.0), (5.0, 0.5), (6.0, 0.5)];
        let runs = clip_line(&zigzag, &xr, &yr);
        assert_eq!(runs.len(), 2, "{runs:?}");
        assert_eq!(runs[0][0], (1.0, 0.5));
        assert_eq!(runs[1][runs[1].len() - 1], (6.0, 0.5));
        assert_eq!(runs[1].len(), 3);
    }

    /// Requirement (§3): a line denser than the plot's columns keeps, in every column, the
    /// same first, lowest, highest and last point as the full line, in order, and no more
    /// than four points a column; short lines and lines drawn back are kept whole.
    #[test]
    fn dense_lines_keep_what_each_column_shows() {
        let n = 100_000;
        let x: Vec<f64> = (0..n).map(|i| i as f64 * 1e-3).collect();
        let mut y: Vec<f64> = x
            .iter()
            .map(|t| (1.0 + t) * (2.0 * std::f64::consts::PI * 7.3 * t).sin())
            .collect();
        y[54_321] = 500.0;
        let xr = super::super::padded_range(x.iter().copied());
        let columns = 1000;
        let kept = decimate(&x, &y, &xr, columns);
        assert!(kept.len() <= 4 * columns as usize, "{} points", kept.len());
        assert_eq!(kept[0], (x[0], y[0]));
        assert_eq!(kept[kept.len() - 1], (x[n - 1], y[n - 1]));
        assert!(kept.contains(&(x[54_321], 500.0)));
        assert!(kept.windows(2).all(|w| w[0].0 <= w[1].0));
        // each column's extremes and ends, from the full line and from the kept points
        let column = |v: f64| ((v - xr.start) / (xr.end - xr.start) * f64::from(columns)) as usize;
        let summary = |pts: &mut dyn Iterator<Item = (f64, f64)>| {
            let mut s = std::collections::BTreeMap::new();
            for (a, b) in pts {
                let e = s.entry(column(a)).or_insert((b, b, b, b));
                *e = (e.0, e.1.min(b), e.2.max(b), b);
            }
            s
        };
        assert_eq!(
            summary(&mut x.iter().copied().zip(y.iter().copied())),
            summary(&mut kept.iter().copied())
        );
        assert_eq!(decimate(&x[..10], &y[..10], &xr, columns).len(), 10);
        let back: Vec<f64> = x.iter().rev().copied().collect();
        assert_eq!(decimate(&back, &y, &xr, columns).len(), n);
    }
}
