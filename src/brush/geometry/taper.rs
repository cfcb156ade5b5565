//! The pressure taper of a stroke's ends: how the brush lands and lifts. One definition
//! for every footprint (the bristle model's tables, the stamp, the preview ribbon).

use crate::math::smoothstep;

/// The pressure taper at arc length `s` of a stroke of length `len`: 0 at the tips,
/// 1 on the body, over `taper × len` at each end.
#[inline]
pub fn taper(s: f32, len: f32, taper: f32) -> f32 {
    if taper <= 0.0 || len <= 0.0 {
        return 1.0;
    }
    let span = taper * len;
    let a = (s / span).min(1.0);
    let b = ((len - s) / span).min(1.0);
    // Never fully zero so that short strokes still leave a mark.
    (0.25 + 0.75 * smoothstep(0.0, 1.0, a.min(b))).min(1.0)
}

/// [`taper`] for one stroke, with its divisions done once.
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

    /// The taper at arc length `s` (see [`taper`]).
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
}
