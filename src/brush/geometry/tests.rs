//! The footprint engine against its definitions: the row passes agree with
//! [`PathFrame::locate`], the eight-lane clipping with the scalar capsule chord it
//! replaced, the eight-row foot pass with the one-row one, the taper's lanes with
//! [`Taper::at`], and every token with the portable one, bit for bit.

use glam::Vec2;
use proptest::prelude::*;

use super::{FootBlock, FootRow, Near, PathFrame, RowNearest, RowSpan, Taper, ROW_BLOCK};
use crate::simd::Portable;
use crate::simd::{F32x8, Simd};
use crate::strokes::StrokePoint;

/// Evaluates `$e` with `$s` bound to the AVX2 token where the CPU has it, else to the
/// portable one (and says so).
macro_rules! other_token {
    (|$s:ident| $e:expr) => {{
        #[cfg(target_arch = "x86_64")]
        if let Some($s) = crate::simd::Avx2::try_new() {
            $e
        } else {
            eprintln!("note: no AVX2 on this CPU; comparing the portable token with itself");
            let $s = Portable;
            $e
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            let $s = Portable;
            $e
        }
    }};
}

/// The scalar, one-segment-at-a-time row clipping the eight-lane pass replaced, as the
/// oracle: segments built as [`PathFrame::new`] builds them.
fn reference_spans(points: &[Vec2], yc: f32, reach: f32) -> Vec<RowSpan> {
    let mut out = Vec::new();
    if !(reach >= 0.0) {
        return out;
    }
    let inv_or_zero = |v: Vec2| {
        let f = |c: f32| if c.abs() < 1e-12 { 0.0 } else { 1.0 / c };
        Vec2::new(f(v.x), f(v.y))
    };
    let mut segs = Vec::new();
    for w in points.windows(2) {
        let d = w[1] - w[0];
        let len = d.length();
        if len.is_nan() || len <= 1e-4 || !len.is_finite() {
            continue;
        }
        segs.push((w[0], w[1], d / len, inv_or_zero(d / len), len));
    }
    if segs.is_empty() {
        let p = points.first().copied().unwrap_or(Vec2::ZERO);
        segs.push((p, p, Vec2::X, Vec2::new(1.0, 0.0), 0.0));
    }
    for (i, &(a, b, dir, inv_dir, len)) in segs.iter().enumerate() {
        let (ylo, yhi) = if b.y < a.y { (b.y, a.y) } else { (a.y, b.y) };
        if yc < ylo - reach || yc > yhi + reach {
            continue;
        }
        let (lo, hi, meets) = capsule_chord::<false>(a, b, dir, inv_dir, len, yc, reach);
        if meets {
            out.push(RowSpan::padded(lo, hi, reach, i));
        }
    }
    out
}

/// The chord of the row `y = yc` through the `reach`-capsule of the segment from `a` to
/// `b` (direction `dir`, its per-component inverse `inv_dir` as [`Segment`] keeps it,
/// length `len`): `(lo, hi, meets)`, before the rounding pad. A capsule is convex, so its
/// chord is one interval: the hull of the chords of its two end disks and of its body
/// (the points whose foot lies on the segment and whose lateral distance is at most
/// `reach`). With `LANES` it is branch-free, so that a loop over an [`Octet`]'s lanes
/// vectorises; without, it takes the cheaper branch for an axis-parallel body and
/// leaves the test that the row is within the segment's reach to the caller, which is
/// faster one segment at a time. Both give the same values.
fn capsule_chord<const LANES: bool>(
    a: Vec2,
    b: Vec2,
    dir: Vec2,
    inv_dir: Vec2,
    len: f32,
    yc: f32,
    reach: f32,
) -> (f32, f32, bool) {
    // Every value below is finite or infinite, never NaN, for a real segment: the path's
    // points are finite, `reach` is not NaN, and no `∞ - ∞` or `0 · ∞` arises (an
    // axis-parallel direction takes the `k ≈ 0` side of `clip`). So plain comparisons
    // stand in for `f32::min`/`max`, without their NaN handling, for the same values.
    let min = |a: f32, b: f32| if b < a { b } else { a };
    let max = |a: f32, b: f32| if b > a { b } else { a };
    let in_rows = !LANES || !(yc < min(a.y, b.y) - reach || yc > max(a.y, b.y) + reach);
    let r2 = reach * reach;
    let (mut lo, mut hi) = (f32::INFINITY, f32::NEG_INFINITY);
    for end in [a, b] {
        let dy = yc - end.y;
        let q = r2 - dy * dy;
        // `q` is `+0` or more where the row meets the disk.
        let w = max(q, 0.0).sqrt();
        let meets = q >= 0.0;
        lo = if meets { min(lo, end.x - w) } else { lo };
        hi = if meets { max(hi, end.x + w) } else { hi };
    }
    // The body, in X = x - a.x: 0 <= X·dx + ry·dy <= len and |dx·ry - dy·X| <= reach.
    let (dx, dy) = (dir.x, dir.y);
    let ry = yc - a.y;
    let (mut x0, mut x1) = (f32::NEG_INFINITY, f32::INFINITY);
    let mut empty = false;
    let mut clip = |k: f32, inv_k: f32, c: f32, lo_v: f32, hi_v: f32| {
        // lo_v <= k·X + c <= hi_v
        let flat = k.abs() < 1e-12;
        if LANES {
            let (p, q) = ((lo_v - c) * inv_k, (hi_v - c) * inv_k);
            empty |= flat & (c < lo_v || c > hi_v);
            x0 = if flat { x0 } else { max(x0, min(p, q)) };
            x1 = if flat { x1 } else { min(x1, max(p, q)) };
        } else if flat {
            empty |= c < lo_v || c > hi_v;
        } else {
            let (p, q) = ((lo_v - c) * inv_k, (hi_v - c) * inv_k);
            x0 = max(x0, min(p, q));
            x1 = min(x1, max(p, q));
        }
    };
    clip(dx, inv_dir.x, ry * dy, 0.0, len);
    clip(-dy, -inv_dir.y, dx * ry, -reach, reach);
    let body = !empty & (x0 <= x1) & x0.is_finite() & x1.is_finite();
    lo = if body { min(lo, a.x + x0) } else { lo };
    hi = if body { max(hi, a.x + x1) } else { hi };
    let meets = in_rows & !(lo > hi || lo.is_nan() || hi.is_nan());
    (lo, hi, meets)
}

fn frame(pts: &[(f32, f32)]) -> PathFrame {
    let points: Vec<StrokePoint> = pts
        .iter()
        .map(|&(x, y)| StrokePoint {
            pos: Vec2::new(x, y),
            pressure: 1.0,
            tilt: 0.0,
        })
        .collect();
    PathFrame::new(&points)
}

/// A path through `pts` with a pressure per point, for the foot passes.
fn pressed_frame(pts: &[(f32, f32, f32)]) -> PathFrame {
    let points: Vec<StrokePoint> = pts
        .iter()
        .map(|&(x, y, p)| StrokePoint {
            pos: Vec2::new(x, y),
            pressure: p,
            tilt: 0.0,
        })
        .collect();
    PathFrame::new(&points)
}

/// The lanes of `n` as bits, `(d2, s, pressure)` per pixel.
fn near_bits<S: Simd>(n: &Near<S::F>) -> Vec<[u32; 3]> {
    let (d, s, p) = (n.d2.to_array(), n.s.to_array(), n.pressure.to_array());
    (0..8)
        .map(|l| [d[l].to_bits(), s[l].to_bits(), p[l].to_bits()])
        .collect()
}

/// Checks, on token `s`, that every row of the block at `y0` keeps the spans, bit for
/// bit, that `foot_row` keeps of that row's `row_spans` for the columns `x0..x1`, and
/// that its nearest segment is the row's wherever that lies within the reach.
fn check_block<S: Simd>(s: S, f: &PathFrame, y0: i32, reach: f32, x0: i32, x1: i32) {
    let mut block = FootBlock::default();
    f.foot_block(s, y0, reach, &mut block);
    let (mut spans, mut row) = (Vec::new(), FootRow::default());
    for j in 0..ROW_BLOCK {
        let yc = (y0 + j as i32) as f32 + 0.5;
        f.row_spans(Portable, yc, reach, &mut spans);
        // The block's range is the hull of the row's spans, clamped to the columns: the
        // first to the last pixel the spans hold within them, or wider.
        let hull = f.foot_row(Portable, yc, &spans, -(1 << 24), 1 << 24, &mut row);
        let clamped = hull.and_then(|(a, b)| {
            let (a, b) = (a.max(x0), b.min(x1));
            (a < b).then_some((a, b))
        });
        let want = f.foot_row(Portable, yc, &spans, x0, x1, &mut row);
        assert_eq!(block.row(j, x0, x1), clamped, "row {j}: pixel range");
        if let Some((a, b)) = want {
            let (ca, cb) = clamped.expect("the hull holds the row's pixels");
            assert!(
                ca <= a && b <= cb,
                "row {j}: {clamped:?} does not hold {want:?}"
            );
        }
        assert_eq!(block.row_lanes(j, x0, x1), row.lanes, "row {j}: spans");
        // Within the reach (less the rounding of the distance), the same nearest; the
        // columns' pixels only (the block is not cut to them).
        let cut = (reach - 1e-3).max(0.0).powi(2);
        for xa in (x0..x1).step_by(16) {
            let got = block.nearest::<S, 2>(s, j, xa);
            let exact = row.nearest::<Portable, 2>(Portable, xa);
            for (h, (g, e)) in got.iter().zip(&exact).enumerate() {
                let (g, e) = (near_bits::<S>(g), near_bits::<Portable>(e));
                for l in (0..8).filter(|&l| xa + ((8 * h + l) as i32) < x1) {
                    let x = xa + (8 * h + l) as i32;
                    if f32::from_bits(e[l][0]) < cut {
                        assert_eq!(g[l], e[l], "row {j}, pixel {x}");
                    } else {
                        assert!(f32::from_bits(g[l][0]) >= cut, "row {j}, pixel {x}");
                    }
                }
            }
        }
    }
}

proptest! {
    /// The row pass gives every pixel the stroke-space position on a nearest segment
    /// that `locate` defines (up to rounding), wherever the row and its pixel range
    /// start.
    #[test]
    fn row_pass_agrees_with_locate(
        pts in proptest::collection::vec((-30.0f32..30.0, -30.0f32..30.0), 2..6),
        yc in -35.0f32..35.0, start in -40i32..-30, reach in 1.0f32..12.0,
    ) {
        let f = frame(&pts);
        let mut spans = Vec::new();
        f.row_spans(Portable, yc, reach, &mut spans);
        let mut row = RowNearest::default();
        f.nearest_row(Portable, yc, &spans, start, 40, &mut row);
        let mut rounded = RowNearest::default();
        other_token!(|s| f.nearest_row(s, yc, &spans, start, 40, &mut rounded));
        let bits = |r: &RowNearest, k: usize| {
            [r.d2[k], r.s[k], r.t[k], r.beyond[k]].map(f32::to_bits)
        };
        prop_assert!(
            row.seg[..row.len] == rounded.seg[..row.len]
                && (0..row.len).all(|k| {
                    row.seg[k] == RowNearest::NONE || bits(&row, k) == bits(&rounded, k)
                }),
            "the portable and the other token's pass chose differently"
        );
        for k in 0..row.len {
            if row.seg[k] == RowNearest::NONE || row.d2[k] > reach * reach {
                continue;
            }
            let q = Vec2::new((start + k as i32) as f32 + 0.5, yc);
            let tol = 2e-3;
            // The position on the segment the row pass chose is that segment's own.
            let on = f
                .locate_among(q, [row.seg[k] as usize])
                .expect("the row names a segment");
            prop_assert!((on.s - row.s[k]).abs() < tol, "s {} vs {} at {q}", on.s, row.s[k]);
            prop_assert!((on.beyond - row.beyond[k]).abs() < tol, "beyond at {q}");
            prop_assert!((on.t - row.t[k]).abs() < tol, "t at {q}");
            // And that segment is a nearest one: its distance is the path's. (Where two
            // segments are within rounding of a tie, either may be chosen; their `s`
            // can then differ, as `s` jumps there.)
            let p = f.locate(q);
            let (d_row, d_loc) = (row.t[k].hypot(row.beyond[k]), p.t.hypot(p.beyond));
            prop_assert!((d_row - d_loc).abs() < tol, "distance {d_row} vs {d_loc} at {q}");
        }
    }

    /// `rows_near_columns` is conservative: every row whose spans meet the columns
    /// `[x0, x1]` lies in its range, on paths with many segments, far coordinates
    /// and repeated points.
    #[test]
    fn rows_near_columns_hold_every_meeting_row(
        pts in proptest::collection::vec((-60.0f32..60.0, -60.0f32..60.0), 1..9),
        far in prop_oneof![Just(0.0f32), Just(3000.0f32)],
        x0 in -70.0f32..70.0, w in 0.0f32..40.0, reach in 0.0f32..20.0,
    ) {
        let pts: Vec<(f32, f32)> = pts.iter().map(|&(x, y)| (x + far, y + far)).collect();
        let f = frame(&pts);
        let (x0, x1) = (x0 + far, x0 + far + w);
        let range = f.rows_near_columns(x0, x1, reach);
        let mut spans = Vec::new();
        for i in 0..=640 {
            let yc = far - 90.0 + i as f32 * 0.28125;
            f.row_spans(Portable, yc, reach, &mut spans);
            if spans.iter().any(|s| s.lo <= x1 && s.hi >= x0) {
                let (lo, hi) = range.expect("a row meets the columns, so a range");
                prop_assert!(lo <= yc && yc <= hi, "row {yc} outside {lo}..{hi}");
            }
        }
    }

    /// The segments clipped eight at a time, on every token, give the spans, bit for
    /// bit, of the scalar one-at-a-time clipping, on paths of up to three octets,
    /// axis-parallel segments and a zero or infinite reach included.
    #[test]
    fn octets_clip_as_single_segments(
        pts in proptest::collection::vec(
            (-60i32..60, -60i32..60, 0u8..4)
                .prop_map(|(x, y, k)| (x as f32 * 0.5, y as f32 * if k == 0 { 0.0 } else { 0.37 })),
            2..26,
        ),
        yc in -30.0f32..30.0,
        reach in prop_oneof![Just(0.0f32), Just(f32::INFINITY), 0.0f32..25.0],
    ) {
        let f = frame(&pts);
        let (mut spans, mut other) = (Vec::new(), Vec::new());
        f.row_spans(Portable, yc, reach, &mut spans);
        other_token!(|s| f.row_spans(s, yc, reach, &mut other));
        let points: Vec<Vec2> = pts.iter().map(|&(x, y)| Vec2::new(x, y)).collect();
        let want = reference_spans(&points, yc, reach);
        let bits = |v: &[RowSpan]| {
            v.iter().map(|s| (s.lo.to_bits(), s.hi.to_bits(), s.seg)).collect::<Vec<_>>()
        };
        prop_assert_eq!(bits(&spans), bits(&want));
        prop_assert_eq!(bits(&other), bits(&want));
    }

    /// Every point of a row within `reach` of a segment lies in that segment's span,
    /// and every span end is within `reach` (plus the rounding margin) of it: the
    /// spans are the capsules' chords, neither short nor loose.
    #[test]
    fn row_spans_are_the_capsule_chords(
        ax in -40.0f32..40.0, ay in -40.0f32..40.0,
        bx in -40.0f32..40.0, by in -40.0f32..40.0,
        yc in -60.0f32..60.0, reach in 0.0f32..20.0,
    ) {
        let f = frame(&[(ax, ay), (bx, by)]);
        let mut spans = Vec::new();
        f.row_spans(Portable, yc, reach, &mut spans);
        let (a, b) = (Vec2::new(ax, ay), Vec2::new(bx, by));
        let dist = |x: f32| {
            let q = Vec2::new(x, yc);
            let d = b - a;
            let l2 = d.length_squared();
            let u = if l2 > 0.0 { ((q - a).dot(d) / l2).clamp(0.0, 1.0) } else { 0.0 };
            (a + d * u).distance(q)
        };
        let inside: Vec<f32> = (0..=800)
            .map(|i| -100.0 + i as f32 * 0.25)
            .filter(|&x| dist(x) < reach - 1e-3)
            .collect();
        if inside.is_empty() {
            return Ok(());
        }
        prop_assert_eq!(spans.len(), 1, "row crosses the capsule: {:?}", inside.first());
        let sp = spans[0];
        for &x in &inside {
            prop_assert!(sp.lo <= x && x <= sp.hi, "{x} outside {sp:?}");
        }
        prop_assert!(dist(sp.lo) <= reach + 0.02, "lo {} at {}", sp.lo, dist(sp.lo));
        prop_assert!(dist(sp.hi) <= reach + 0.02, "hi {} at {}", sp.hi, dist(sp.hi));
    }

    /// The foot pass eight rows at a time keeps, on every token, the spans the one-row
    /// pass keeps of each row's clipping, bit for bit, and gives its nearest segment
    /// wherever that lies within the reach, from any block and column start, on paths
    /// with repeated points, axis-parallel segments and far coordinates.
    #[test]
    fn foot_blocks_are_the_rows_foot_passes(
        pts in proptest::collection::vec(
            (-40i32..40, -40i32..40, 0u8..4, 0.0f32..=1.0)
                .prop_map(|(x, y, k, p)| (x as f32 * 0.75, y as f32 * if k == 0 { 0.0 } else { 0.61 }, p)),
            1..12,
        ),
        far in prop_oneof![Just(0.0f32), Just(3000.5f32), Just(900_000.25f32)],
        y0 in -45i32..40, x0 in -50i32..0, w in 1i32..90, reach in 0.0f32..14.0,
    ) {
        let pts: Vec<(f32, f32, f32)> = pts.iter().map(|&(x, y, p)| (x + far, y + far, p)).collect();
        let f = pressed_frame(&pts);
        let (y0, x0) = (y0 + far as i32, x0 + far as i32);
        check_block(Portable, &f, y0, reach, x0, x0 + w);
        other_token!(|s| check_block(s, &f, y0, reach, x0, x0 + w));
    }

    /// The taper's lanes are [`Taper::at`], bit for bit, on every token: inside and
    /// outside the stroke, with and without a taper.
    #[test]
    fn taper_lanes_are_taper_at(
        len in prop_oneof![Just(0.0f32), 0.0f32..300.0],
        share in prop_oneof![Just(0.0f32), 0.0f32..0.5],
        at in proptest::collection::vec(-20.0f32..320.0, 8),
    ) {
        let taper = Taper::new(len, share);
        let lanes: [f32; 8] = at.clone().try_into().expect("eight");
        let want: Vec<u32> = lanes.iter().map(|&s| taper.at(s).to_bits()).collect();
        let got = taper.at_lanes(Portable, Portable.lanes(lanes)).to_array().map(f32::to_bits);
        prop_assert_eq!(&got[..], &want[..]);
        let other = other_token!(|s| taper.at_lanes(s, s.lanes(lanes)).to_array().map(f32::to_bits));
        prop_assert_eq!(&other[..], &want[..]);
    }
}
