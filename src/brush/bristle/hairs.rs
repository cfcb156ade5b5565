//! Phase 3 of the bristle kernel: the bristles in each accepted pixel's window, four at
//! a time, branch-free, for two pixels at once (one in each half of an eight-lane
//! vector); their contact, volume, load-weighted profile and profile sums.

use super::block::Block;
use super::{PreparedBristle, LANES, PIXEL_R2};
use crate::simd::{F32x8, Simd};

impl PreparedBristle {
    /// First each pixel's window becomes a range of whole hair groups (pixels whose
    /// window is empty get zero sums, which the epilogue rejects); then the sums run for
    /// pairs of pixels ([`PreparedBristle::hair_pair`]), an odd last pixel paired with
    /// itself; then the per-pixel sums are transposed into the block's fields.
    #[inline(always)]
    pub(super) fn hairs<S: Simd>(&self, s: S, b: &mut Block) {
        let mut act = 0;
        for n in 0..b.n {
            if !b.ok[n] {
                continue;
            }
            // The hairs with an index in `[lo_f, hi_f]`; both are finite or `±∞` here, and
            // non-negative after the clamp, so truncation is the floor.
            let lo = s.ceil(b.lo[n].clamp(0.0, 1.0e6)) as i32 as usize;
            let hi = (b.hi[n].min(1.0e6) as i32 as usize).min(self.n_hairs - 1);
            // Unit tests can widen the window to every hair, to check it misses none.
            #[cfg(test)]
            let (lo, hi) = if super::tests::FULL_WINDOW.with(|f| f.get()) {
                (0, self.n_hairs - 1)
            } else {
                (lo, hi)
            };
            if lo > hi {
                // No hair can reach: zero sums, which the epilogue rejects (`a <= 0`).
                // Written as sums rather than to `ok`, whose bytes the epilogue reads as
                // a vector: a byte store there would stall that load.
                b.sums[n] = [0.0; 4];
                continue;
            }
            // Whole groups of hairs around the window; padding hairs never touch.
            b.g0[n] = (lo / LANES) as u32;
            b.g1[n] = (hi / LANES + 1) as u32;
            b.act[act] = n as u8;
            act += 1;
        }
        let mut k = 0;
        while k < act {
            let na = b.act[k] as usize;
            let nb = b.act[(k + 1).min(act - 1)] as usize;
            self.hair_pair(s, b, na, nb);
            k += 2;
        }
        Self::sums_to_fields(s, b);
    }

    /// The per-pixel values the hair sums of pixel `n` use, in the order
    /// `[h², h·sp, h, off, toff, cum, tilt, t, beyond², contact]`.
    #[inline(always)]
    fn hair_inputs(b: &Block, n: usize) -> [f32; 10] {
        let (h, sp) = (b.h[n], b.sp[n]);
        let c = 0.15 + 0.85 * b.p[n];
        let b2 = b.beyond[n] * b.beyond[n];
        [
            h * h,
            h * sp,
            h,
            b.off[n],
            b.toff[n],
            b.cum[n],
            b.tilt[n],
            b.t[n],
            b2,
            c,
        ]
    }

    /// The hair sums `[a, vsum, lw, pw]` of pixels `na` and `nb` (which may be the same),
    /// over their groups `g0..g1`: `na` in the low four lanes, `nb` in the high four.
    /// The shorter window is padded with the null group, whose terms are exact zeros
    /// added to non-negative sums, so each pixel gets the bits its own window gives.
    #[inline(always)]
    fn hair_pair<S: Simd>(&self, s: S, b: &mut Block, na: usize, nb: usize) {
        let (pa, pb) = (Self::hair_inputs(b, na), Self::hair_inputs(b, nb));
        let pair = |i: usize| s.join([pa[i]; 4], [pb[i]; 4]);
        let (hh, hsp, hv, off, toff) = (pair(0), pair(1), pair(2), pair(3), pair(4));
        let (cum, tilt, t, b2, cv) = (pair(5), pair(6), pair(7), pair(8), pair(9));
        let (zero, one) = (s.splat(0.0), s.splat(1.0));
        let (r2px, flow) = (s.splat(PIXEL_R2), s.splat(self.flow));
        let (a0, a1) = (b.g0[na] as usize, b.g1[na] as usize);
        let (b0, b1) = (b.g0[nb] as usize, b.g1[nb] as usize);
        let null = self.lanes.len() - 1;
        let (mut a8, mut v8, mut lw8, mut pw8) = (zero, zero, zero, zero);
        for k in 0..(a1 - a0).max(b1 - b0) {
            let ga = &self.lanes[if a0 + k < a1 { a0 + k } else { null }];
            let gb = &self.lanes[if b0 + k < b1 { b0 + k } else { null }];
            let (u, u2) = (s.join(ga.u, gb.u), s.join(ga.u2, gb.u2));
            let (limp, r2) = (s.join(ga.limp, gb.limp), s.join(ga.r2, gb.r2));
            let (gload, dep) = (s.join(ga.load, gb.load), s.join(ga.dep, gb.dep));
            let (weight, gside) = (s.join(ga.weight, gb.weight), s.join(ga.side, gb.side));
            let ti = hv * u + hsp * u2 + off * limp + toff;
            let dt = t - ti;
            let rho_sq = r2 * hh;
            let rho2 = rho_sq + r2px;
            let d2 = dt * dt + b2;
            let load = gload - dep * cum;
            let touch = d2.lt(rho2) & load.gt(zero);
            let inv = one / rho2;
            // Prefiltered bump: widened by the pixel, amplitude kept to the bristle's
            // share of the widened area.
            let qd = one - d2 * inv;
            let prof = touch & (qd * qd * (rho_sq * inv).sqrt());
            let load = touch & load;
            let side = (one + tilt * gside).max(zero);
            let kk = prof * cv * weight * side;
            a8 = a8 + kk * (flow * load).min(one);
            v8 = v8 + kk * load;
            lw8 = lw8 + prof * load;
            pw8 = pw8 + prof;
        }
        // The 4×4 transpose within each half, then the adds in lane order.
        let [c0, c1, c2, c3] = S::F::transpose_halves([a8, v8, lw8, pw8]);
        let (lo, hi) = (((c0 + c1) + c2) + c3).halves();
        b.sums[nb] = hi;
        b.sums[na] = lo;
    }

    /// The block's `sums` rows, eight pixels at a time, transposed into `a`, `vsum`,
    /// `lw` and `pw` with whole-vector stores (per-pixel stores read back as vectors
    /// could not be forwarded). Moves bits only.
    #[inline(always)]
    fn sums_to_fields<S: Simd>(s: S, b: &mut Block) {
        for n0 in (0..b.lanes()).step_by(8) {
            let m = |l: usize| s.join(b.sums[n0 + l], b.sums[n0 + l + 4]);
            // Pixels 0-3 in the low halves, 4-7 in the high halves.
            let [a, vsum, lw, pw] = S::F::transpose_halves([m(0), m(1), m(2), m(3)]);
            a.store(&mut b.a[n0..]);
            vsum.store(&mut b.vsum[n0..]);
            lw.store(&mut b.lw[n0..]);
            pw.store(&mut b.pw[n0..]);
        }
    }
}
