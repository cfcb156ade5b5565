//! Keyframed values.
//!
//! [`Keyed`] evaluates a track of `(frame, value)` keys at any (fractional) frame with
//! step, linear or Catmull–Rom interpolation. Before the first key and after the last the
//! track holds the end value; a track without keys is its static value. Evaluation is a
//! pure function of the frame, which keeps frames independent of each other.

use serde::{Deserialize, Serialize};

/// How values between keys are computed.
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema,
)]
#[serde(rename_all = "lowercase")]
pub enum Interpolation {
    /// Hold each key's value until the next key.
    Step,
    /// Straight-line interpolation.
    Linear,
    /// Catmull–Rom spline through the keys (uniform parameterisation).
    #[default]
    Smooth,
}

/// Values that can be interpolated.
pub trait Key: Copy {
    /// `a·wa + b·wb + c·wc + d·wd`.
    fn combine(v: [Self; 4], w: [f32; 4]) -> Self;
}

impl Key for f32 {
    fn combine(v: [f32; 4], w: [f32; 4]) -> f32 {
        v[0] * w[0] + v[1] * w[1] + v[2] * w[2] + v[3] * w[3]
    }
}

impl Key for [f32; 3] {
    fn combine(v: [[f32; 3]; 4], w: [f32; 4]) -> [f32; 3] {
        std::array::from_fn(|i| v[0][i] * w[0] + v[1][i] * w[1] + v[2][i] * w[2] + v[3][i] * w[3])
    }
}

/// A keyframed track.
#[derive(Clone, Debug, PartialEq)]
pub struct Keyed<T> {
    keys: Vec<(f32, T)>,
    fallback: T,
    interpolation: Interpolation,
}

impl<T: Key> Keyed<T> {
    /// A track from keys sorted by frame (the scene validator checks the order).
    pub fn new(keys: Vec<(f32, T)>, fallback: T, interpolation: Interpolation) -> Keyed<T> {
        Keyed {
            keys,
            fallback,
            interpolation,
        }
    }

    /// The value at `frame`.
    pub fn at(&self, frame: f32) -> T {
        let k = &self.keys;
        match k.len() {
            0 => return self.fallback,
            1 => return k[0].1,
            _ => {}
        }
        if frame <= k[0].0 {
            return k[0].1;
        }
        if frame >= k[k.len() - 1].0 {
            return k[k.len() - 1].1;
        }
        let i = k.partition_point(|(f, _)| *f <= frame) - 1;
        let (f0, v1) = k[i];
        let (f1, v2) = k[i + 1];
        let t = (frame - f0) / (f1 - f0);
        match self.interpolation {
            Interpolation::Step => v1,
            Interpolation::Linear => T::combine([v1, v2, v1, v1], [1.0 - t, t, 0.0, 0.0]),
            Interpolation::Smooth => {
                let v0 = if i > 0 { k[i - 1].1 } else { v1 };
                let v3 = if i + 2 < k.len() { k[i + 2].1 } else { v2 };
                let (t2, t3) = (t * t, t * t * t);
                let w = [
                    -0.5 * t3 + t2 - 0.5 * t,
                    1.5 * t3 - 2.5 * t2 + 1.0,
                    -1.5 * t3 + 2.0 * t2 + 0.5 * t,
                    0.5 * t3 - 0.5 * t2,
                ];
                T::combine([v0, v1, v2, v3], w)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolates_and_holds_ends() {
        let keys = vec![(0.0, 0.0f32), (10.0, 10.0), (20.0, 0.0)];
        let lin = Keyed::new(keys.clone(), 0.0, Interpolation::Linear);
        assert_eq!(lin.at(-5.0), 0.0);
        assert_eq!(lin.at(5.0), 5.0);
        assert_eq!(lin.at(15.0), 5.0);
        assert_eq!(lin.at(30.0), 0.0);
        let smooth = Keyed::new(keys.clone(), 0.0, Interpolation::Smooth);
        assert_eq!(smooth.at(10.0), 10.0);
        assert!(
            smooth.at(9.0) > 9.0,
            "Catmull-Rom overshoots linear near a peak"
        );
        let step = Keyed::new(keys, 0.0, Interpolation::Step);
        assert_eq!(step.at(9.99), 0.0);
        assert_eq!(
            Keyed::new(vec![], 3.0f32, Interpolation::Linear).at(1.0),
            3.0
        );
    }
}
