//! Pigment mixing.
//!
//! Paint mixes subtractively: blue into yellow gives green, not grey. This module holds
//! the mixing space and the conversion from and to linear RGB. Canvas pixels keep their
//! colour in [`Pigment`] form; RGB appears only at output.
//!
//! (Placeholder implementation: a weighted geometric mean over RGB reflectance. The
//! paint-simulator work replaces it with a spectral Kubelka–Munk model.)

/// A paint colour in the mixing space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pigment(pub [f32; 3]);

const MIN_REFLECTANCE: f32 = 1e-4;

impl Pigment {
    /// From linear RGB reflectance in `[0, 1]`.
    pub fn from_linear_rgb(rgb: [f32; 3]) -> Pigment {
        Pigment(rgb.map(|c| c.clamp(MIN_REFLECTANCE, 1.0)))
    }

    /// Back to linear RGB reflectance.
    pub fn to_linear_rgb(self) -> [f32; 3] {
        self.0
    }

    /// Mixes `self` with `other`, `t` being `other`'s share in `[0, 1]`.
    pub fn mix(self, other: Pigment, t: f32) -> Pigment {
        let t = t.clamp(0.0, 1.0);
        let mut out = [0.0; 3];
        for (i, o) in out.iter_mut().enumerate() {
            *o = (self.0[i].ln() * (1.0 - t) + other.0[i].ln() * t).exp();
        }
        Pigment(out)
    }
}
