//! Phases 2 and 4 of the bristle kernel and the loop around them: the rows a stroke
//! reaches, the gather of their candidate pixels into blocks, each pixel's table
//! lookup and bristle window (the prologue), the grain gate, wet edge and film volume
//! (the epilogue), and laying the paint. Every pixel's arithmetic is its own; the
//! blocking changes no value. Written once on [`crate::simd`] lanes.

use super::block::{Block, Scratch, BLOCK, GATHER, SCRATCH};
use super::{hair_reach, PreparedBristle};
use crate::brush::geometry::{span_columns, RowNearest};
use crate::canvas::{Canvas, CanvasFields, Lay};
use crate::math::smoothstep;
use crate::pigment::{blend_optical_lanes, BANDS};
use crate::simd::{F32x8, I32x8, Kernel, Simd};

/// Paints one prepared stroke into a canvas, through [`crate::simd::dispatch`].
pub(super) struct Paint<'a> {
    pub(super) stroke: &'a PreparedBristle,
    pub(super) canvas: &'a mut Canvas,
}

impl Kernel for Paint<'_> {
    type Output = ();

    #[inline(always)]
    fn run<S: Simd>(self, s: S) {
        self.stroke.paint_body(s, self.canvas)
    }
}

impl PreparedBristle {
    #[inline(always)]
    fn paint_body<S: Simd>(&self, s: S, canvas: &mut Canvas) {
        if self.opacity <= 0.0 {
            return;
        }
        let (bx0, by0, bx1, by1) = self.bounds;
        let (cx0, cy0, cx1, cy1) = canvas.bounds();
        let (x0, y0, x1, y1) = (bx0.max(cx0), by0.max(cy0), bx1.min(cx1), by1.min(cy1));
        if x0 >= x1 || y0 >= y1 {
            return;
        }
        // Only the rows where the path comes near these columns can hold a span that
        // meets them (a stroke's bounds are a box; a tile often holds only its corner).
        let Some((ry0, ry1)) =
            self.frame
                .rows_near_columns(x0 as f32 + 0.5, x1 as f32 - 0.5, self.span_reach)
        else {
            return;
        };
        // Rows whose centre `y + 0.5` lies in `[ry0, ry1]`, widened by a row.
        let y0 = y0.max(s.floor(ry0.max(-1.0e9) - 0.5) as i32);
        let y1 = y1.min(s.ceil(ry1.min(1.0e9) - 0.5) as i32 + 1);
        if y0 >= y1 {
            return;
        }
        let (canvas_x0, canvas_y0) = (canvas.x0, canvas.y0);
        let mut px = canvas.fields();
        let lay = Lay {
            ks: &self.ks,
            coverage: 0.0,
            volume: 0.0,
            pickup: self.pickup,
            lift: self.lift,
            wetness: self.wetness,
            tint: self.tint,
            depth: self.depth,
            stroke: self.stroke,
        };
        // Taken out of the thread-local rather than borrowed in a closure: a closure would
        // be compiled for the baseline CPU, not the kernel's instruction set.
        let mut scratch = SCRATCH.take().unwrap_or_else(Scratch::new);
        {
            let Scratch { spans, row, block } = &mut *scratch;
            block.n = 0;
            let reach2 = 2.0 * self.reach * self.reach;
            for y in y0..y1 {
                let yc = y as f32 + 0.5;
                self.frame.row_spans(s, yc, self.span_reach, spans);
                if spans.is_empty() {
                    continue;
                }
                let Some((rx0, rx1)) = span_columns(s, spans, x0, x1) else {
                    continue;
                };
                self.frame.nearest_row(s, yc, spans, rx0, rx1, row);
                let base = (y - canvas_y0) as usize * px.width + (rx0 - canvas_x0) as usize;
                let mut k = 0;
                while k < row.len {
                    if block.n > BLOCK - GATHER {
                        self.flush(s, block, &mut px, &lay);
                    }
                    self.gather(s, row, k, base, px.grain, reach2, block);
                    k += GATHER;
                }
            }
            self.flush(s, block, &mut px, &lay);
        }
        SCRATCH.set(Some(scratch));
    }

    /// The [`GATHER`] pixels of `row` from `k`: the kept ones (within reach of their
    /// nearest segment, and in the row) are packed, in order, to the block's next
    /// slots, with their stroke-space position, grain and index. The block must have
    /// [`GATHER`] free slots.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn gather<S: Simd>(
        &self,
        s: S,
        row: &RowNearest,
        k: usize,
        base: usize,
        grain: &[f32],
        reach2: f32,
        block: &mut Block,
    ) {
        let valid = (row.len - k).min(GATHER);
        let n = block.n;
        let in_row = s.splat_i(valid as i32).gt(s.iota());
        // Kept: `!(d2 > reach²) & !(d2 >= cut)` (a NaN distance is kept, and the brush
        // rejects it later); a pixel no span holds has an infinite distance and the
        // `-∞` cut.
        let d2 = s.load(&row.d2[k..]);
        let cut = s.gather(&self.seg_cut2, s.load_u32(&row.seg[k..]));
        let kept = d2.not_gt(s.splat(reach2)) & d2.not_ge(cut) & in_row;
        let keep = kept.movemask();
        let perm = s.pack_order(keep);
        let pack = |src: &[f32], dst: &mut [f32]| s.load(src).permute(perm).store(dst);
        pack(&row.s[k..], &mut block.s[n..]);
        pack(&row.t[k..], &mut block.t[n..]);
        pack(&row.beyond[k..], &mut block.beyond[n..]);
        let g = s.load_first(&grain[base + k..], valid);
        g.permute(perm).store(&mut block.grain[n..]);
        let idx = s.iota() + s.splat_i((base + k) as i32);
        idx.permute(perm).store_u32(&mut block.idx[n..]);
        block.n = n + keep.count_ones() as usize;
    }

    /// Phase 2: the tables at each pixel's `s`, the quick rejections and the bristle
    /// index window, for every pixel of the block. Branch-free over fixed-size arrays;
    /// a rejected pixel gets `ok = false` and its other values are never used.
    #[inline(always)]
    fn prologue<S: Simd>(&self, s: S, b: &mut Block) {
        if self.samples.len() > 1 {
            self.tables(s, b);
        } else {
            let [p, h, sp, off, toff, tilt, cum, pile] = self.samples[0].0;
            b.p.fill(p);
            b.h.fill(h);
            b.sp.fill(sp);
            b.off.fill(off);
            b.toff.fill(toff);
            b.tilt.fill(tilt);
            b.cum.fill(cum);
            b.pile.fill(pile);
        }
        let n_max = (self.n_hairs - 1) as f32;
        for n in 0..b.lanes() {
            let (t, beyond) = (b.t[n], b.beyond[n]);
            let (h, sp, off, toff) = (b.h[n], b.sp[n], b.off[n], b.toff[n]);
            let near = !(t.abs() > self.reach || beyond > self.reach);
            let scale = h * (1.0 + sp);
            let common = off * self.mean_limp + toff;
            // No bristle reaches beyond this lateral distance here.
            let rho_max = hair_reach(self.r_max, h);
            let local = h * (1.0 + sp * (1.0 + self.spacing))
                + off.abs() * (self.mean_limp + self.limp_var)
                + toff.abs()
                + rho_max;
            let inside = !(t.abs() >= local || beyond >= rho_max);
            // Nominal hair coordinate and the index window that can reach it.
            let inv_scale = 1.0 / scale;
            let ub = (t - common) * inv_scale;
            // Hair `i` sits at `scale · u_i + h · sp · ζ_i · spacing + off · limp_i + toff`
            // with `|ζ_i| ≤ 1` and `u_i` within `jitter_max` spacings of its nominal
            // place, so it can touch only if its index is within `slack` of `fi`; the
            // last term covers rounding.
            let slack = (rho_max + (h * sp * self.spacing).abs() + off.abs() * self.limp_var)
                * inv_scale
                * self.inv_spacing
                + self.jitter_max
                + 0.01;
            let fi = (ub + 1.0) * self.inv_spacing - 0.5;
            let (lo_f, hi_f) = (fi - slack, fi + slack);
            let window = !(hi_f.is_nan() || hi_f < 0.0 || lo_f > n_max);
            b.ok[n] = near & inside & window;
            b.lo[n] = lo_f;
            b.hi[n] = hi_f;
            b.scale[n] = scale;
            b.common[n] = common;
        }
    }

    /// The tables at each pixel's `s`, eight pixels at a time: each pixel's two samples
    /// are loaded as vectors and interpolated field by field as `a + (b - a) · f`,
    /// and an 8×8 transpose turns the eight pixels' samples into the block's per-field
    /// arrays. The path must have at least two samples.
    #[inline(always)]
    fn tables<S: Simd>(&self, s: S, b: &mut Block) {
        let last = self.samples.len() - 1;
        for n0 in (0..b.lanes()).step_by(8) {
            // Each lane's table position: `f` (a NaN becomes 0, as with `f32::max`), the
            // sample `j = min(⌊f⌋, last - 1)` (clamping `f` first gives the same `j` and
            // keeps the conversion in range), and `fr = f - j` clamped to `[0, 1]` by
            // comparisons, as `f32::clamp` does. Lanes past `n` hold stale positions
            // from earlier pixels (or zeros), which index the table like any other;
            // their values are never used.
            let f = (s.load(&b.s[n0..]) * s.splat(self.inv_ds)).max(s.splat(0.0));
            let j = f.min(s.splat((last - 1) as f32)).trunc();
            let x = f - j.to_f32();
            let (zero, one) = (s.splat(0.0), s.splat(1.0));
            let x = x.lt(zero).select(zero, x);
            let fr = x.gt(one).select(one, x).to_array();
            let js = j.to_array();
            let mut r = [s.splat(0.0); 8];
            for l in 0..8 {
                let j = js[l] as usize;
                let (a, c) = (s.load(&self.samples[j].0), s.load(&self.samples[j + 1].0));
                r[l] = a + (c - a) * s.splat(fr[l]);
            }
            let fields: [&mut [f32; BLOCK]; 8] = [
                &mut b.p,
                &mut b.h,
                &mut b.sp,
                &mut b.off,
                &mut b.toff,
                &mut b.tilt,
                &mut b.cum,
                &mut b.pile,
            ];
            for (dst, col) in fields.into_iter().zip(S::F::transpose(r)) {
                col.store(&mut dst[n0..]);
            }
        }
    }

    /// Phase 4: grain gating, wet edge and the film volume, branch-free over the block;
    /// pixels the brush leaves bare get `ok = false`.
    #[inline(always)]
    fn epilogue(&self, b: &mut Block) {
        for n in 0..b.lanes() {
            let (a, vsum, lw, pw) = (b.a[n], b.vsum[n], b.lw[n], b.pw[n]);
            let p = b.p[n];
            let c = 0.15 + 0.85 * p;
            let lmean = lw / pw;
            // How deep into the tooth the brush reaches, and how deep this pixel lies.
            let reach_depth =
                self.grain_fill * (0.2 + 0.8 * p) * (0.25 + 0.75 * (1.5 * lmean).min(1.0));
            let valley = (1.0 - b.grain[n]) * self.grain_response;
            let e = ((valley - reach_depth + 0.04) * 12.5).clamp(0.0, 1.0);
            let gf = 1.0 - e * e * (3.0 - 2.0 * e);
            b.ok[n] &= !(a.is_nan() || a <= 0.0) & (gf > 0.0);
            b.alpha[n] = a.min(1.0) * gf * self.opacity;
            let flat = pw.min(1.0) * c * lmean;
            let film = flat + (vsum - flat) * self.ridges;
            b.volume[n] = self.thickness
                * gf
                * self.opacity
                * (film + b.pile[n] * lmean.min(1.0) * pw.min(1.0));
        }
        // The streak factor between the two bristles nearest the pixel's nominal hair
        // position (the middle of its window), smoothly blended.
        let last = (self.tones.len() - 2) as f32;
        for n in 0..b.lanes() {
            let fi = (0.5 * (b.lo[n] + b.hi[n])).clamp(0.0, last);
            let (j, f) = (fi.floor(), fi - fi.floor());
            let (t0, t1) = (self.tones[j as usize], self.tones[j as usize + 1]);
            b.tone[n] = t0 + (t1 - t0) * (f * f * (3.0 - 2.0 * f));
        }
        if self.wet_edge > 0.0 {
            for n in 0..b.lanes() {
                let e = ((b.t[n] - b.common[n]).abs().max(b.beyond[n])) / b.scale[n];
                let edge = smoothstep(0.55, 0.9, e) * (1.0 - smoothstep(0.9, 1.15, e));
                b.alpha[n] = (b.alpha[n] * (1.0 + self.wet_edge * edge)).min(1.0);
            }
        }
    }

    /// The optical blend of the block's first `m` laid films, eight at a time
    /// ([`blend_optical_lanes`]), where their coverage is below 1 (elsewhere the mixed
    /// paint), stored into their pixels. Lanes past `m` hold stale films, computed and
    /// never stored.
    #[inline(always)]
    fn blend_films<S: Simd>(s: S, b: &Block, m: usize, px: &mut CanvasFields) {
        for c0 in (0..m).step_by(8) {
            let mut under = [s.splat(0.0); 8];
            let mut over = [s.splat(0.0); 8];
            for l in 0..8 {
                under[l] = s.load(&b.under[c0 + l]);
                over[l] = s.load(&b.over[c0 + l]);
            }
            let (under, over) = (S::F::transpose(under), S::F::transpose(over));
            let a = s.load(&b.cover[c0..]);
            let blended = blend_optical_lanes(s, under, over, a);
            let thin = a.lt(s.splat(1.0));
            let mut out = [s.splat(0.0); 8];
            for i in 0..8 {
                out[i] = thin.select(blended[i], over[i]);
            }
            let out = S::F::transpose(out);
            for (l, v) in out.iter().enumerate().take((m - c0).min(8)) {
                let i = b.cell[c0 + l] as usize;
                v.store(&mut px.pigment[i * 8..i * 8 + 8]);
            }
        }
    }

    /// The `K/S` of the stroke's colour at the streak level nearest factor `tone`.
    #[inline(always)]
    fn streaked(&self, tone: f32) -> &[f32; BANDS] {
        let last = self.tone_ks.len() - 1;
        let l = ((tone - self.tone_lo) * self.tone_inv_step + 0.5).max(0.0) as usize;
        &self.tone_ks[l.min(last)]
    }

    /// Evaluates the block's pixels and lays their paint; empties the block.
    #[inline(always)]
    fn flush<S: Simd>(&self, s: S, b: &mut Block, px: &mut CanvasFields, lay: &Lay) {
        if b.n == 0 {
            return;
        }
        self.prologue(s, b);
        self.hairs(s, b);
        self.epilogue(b);
        let mut m = 0;
        for n in 0..b.n {
            if b.ok[n] {
                let lay = Lay {
                    ks: self.streaked(b.tone[n]),
                    coverage: b.alpha[n],
                    volume: b.volume[n],
                    ..*lay
                };
                if let Some(film) = px.lay_film(b.idx[n] as usize, &lay) {
                    (b.under[m], b.over[m]) = (film.under, film.mixed);
                    (b.cover[m], b.cell[m]) = (film.coverage, b.idx[n]);
                    m += 1;
                }
            }
        }
        Self::blend_films(s, b, m, px);
        b.n = 0;
    }
}
