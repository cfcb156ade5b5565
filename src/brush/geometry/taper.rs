//! The pressure taper of a stroke's ends: how the brush lands and lifts. One definition
//! for every footprint: the bristle model's tables and the stamp take [`Taper::at`],
//! the preview ribbon its lanes, [`Taper::at_lanes`], the same arithmetic per lane.

use crate::simd::{F32x8, Simd};

/// The pressure taper of one stroke: 0.25 at the tips, rising by a smoothstep to 1 on
/// the body, over `taper × len` of arc length at each end (never fully zero, so that
/// short strokes still leave a mark); 1 everywhere with no taper.
#[derive(Clone, Copy, Debug)]
pub struct Taper {
    len: f32,
    inv_span: f32,
    on: bool,
}

impl Taper {
    /// The taper of a stroke of length `len` with taper share `taper`.
    pub fn new(len: f32, taper: f32) -> Taper {
        let on = taper > 0.0 && len > 0.0;
        Taper {
            len,
            inv_span: if on { 1.0 / (taper * len) } else { 0.0 },
            on,
        }
    }

    /// The taper at arc length `s`, pixels.
    #[inline]
    pub fn at(&self, s: f32) -> f32 {
        if !self.on {
            return 1.0;
        }
        let a = (s * self.inv_span).min(1.0);
        let b = ((self.len - s) * self.inv_span).min(1.0);
        let x = a.min(b).clamp(0.0, 1.0);
        (0.25 + 0.75 * x * x * (3.0 - 2.0 * x)).min(1.0)
    }

    /// [`Taper::at`] of every lane of `sl`, branch-free, with lanes of `s`: each lane is
    /// bit for bit what [`Taper::at`] gives for it. The lanes' `min` returns its second
    /// operand for a NaN, as `f32::min` returns the number, and with no taper the curve
    /// (then at most 1) is raised to exactly 1 instead of skipped.
    #[inline(always)]
    pub fn at_lanes<S: Simd>(&self, s: S, sl: S::F) -> S::F {
        let (zero, one) = (s.splat(0.0), s.splat(1.0));
        let inv_span = s.splat(self.inv_span);
        let a = (sl * inv_span).min(one);
        let b = ((s.splat(self.len) - sl) * inv_span).min(one);
        let x = one.min(zero.max(a.min(b)));
        let curve = s.splat(0.25) + s.splat(0.75) * x * x * (s.splat(3.0) - s.splat(2.0) * x);
        curve.min(one).max(s.mask(!self.on) & one)
    }
}
