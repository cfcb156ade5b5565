//! Animation channels, read once and sampled at any time.
//!
//! A channel animates one node's translation, rotation, scale or morph weights with one
//! of glTF's three interpolations: `STEP` holds a key until the next, `LINEAR` lerps
//! (rotations: slerp by the shortest arc, negating the second key when the two are in
//! opposite hemispheres, then normalised), and `CUBICSPLINE` evaluates the Hermite
//! spline through the keys' in-tangents, values and out-tangents (rotations normalised
//! afterwards). Before the first key a channel holds the first value, after the last
//! key the last value. Times are the file's seconds.
//!
//! This file samples channels; it must not know about nodes, meshes or scene frames
//! (the hierarchy is `pose`'s, the frame-to-time rule is the scene's).

use glam::Quat;
use gltf::accessor::{DataType, Dimensions};
use gltf::animation::{Interpolation, Property};

use super::access::{check, collect};
use super::GltfError;

/// What a channel animates.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Path {
    /// `translation`.
    Translation,
    /// `rotation` (a unit quaternion, x y z w).
    Rotation,
    /// `scale`.
    Scale,
    /// `weights` (one per morph target).
    Weights,
}

/// How values between keys are found.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Interp {
    /// Hold the earlier key.
    Step,
    /// Linear (rotations: shortest-arc slerp).
    Linear,
    /// Cubic Hermite spline with per-key tangents.
    CubicSpline,
}

/// One channel with its keys.
#[derive(Clone, Debug)]
pub struct Channel {
    /// The animated node.
    pub node: usize,
    /// The animated property.
    pub path: Path,
    /// The interpolation.
    pub interp: Interp,
    /// Key times, seconds, strictly increasing.
    pub times: Vec<f32>,
    /// Values, `width` floats per element; cubic splines store (in-tangent, value,
    /// out-tangent) per key.
    pub values: Vec<f32>,
    /// Floats per element: 3, 4, or the number of morph targets.
    pub width: usize,
}

/// A named animation: its channels and time span.
#[derive(Clone, Debug)]
pub struct Animation {
    /// Its name, or `animations[i]`.
    pub name: String,
    /// Its channels.
    pub channels: Vec<Channel>,
    /// The earliest key of any channel, seconds.
    pub start: f32,
    /// The latest key of any channel, seconds.
    pub end: f32,
}

impl Channel {
    /// The channel's value at time `t`, `width` floats (rotations as x y z w).
    pub fn sample(&self, t: f32, out: &mut Vec<f32>) {
        out.clear();
        let w = self.width;
        let n = self.times.len();
        let cubic = self.interp == Interp::CubicSpline;
        // Element `e` of key `k`: cubic keys hold (in-tangent, value, out-tangent).
        let elem = |k: usize, e: usize| -> &[f32] {
            let i = if cubic { 3 * k + e } else { k };
            &self.values[i * w..(i + 1) * w]
        };
        let value = |k: usize| elem(k, if cubic { 1 } else { 0 });
        let k = self.times.partition_point(|&x| x <= t);
        if k == 0 || n == 1 || !t.is_finite() {
            out.extend_from_slice(value(if t.is_nan() || k == 0 { 0 } else { n - 1 }));
            return self.finish(out);
        }
        if k >= n {
            out.extend_from_slice(value(n - 1));
            return self.finish(out);
        }
        let (k0, k1) = (k - 1, k);
        let (t0, t1) = (self.times[k0], self.times[k1]);
        let s = ((t - t0) / (t1 - t0)).clamp(0.0, 1.0);
        match self.interp {
            Interp::Step => out.extend_from_slice(value(k0)),
            Interp::Linear if self.path == Path::Rotation => {
                // Keys written with few digits (0.707) are not quite unit; slerp needs unit.
                let (a, b) = (quat(value(k0)).normalize(), quat(value(k1)).normalize());
                let b = if a.dot(b) < 0.0 { -b } else { b };
                out.extend_from_slice(&a.slerp(b, s).normalize().to_array());
            }
            Interp::Linear => {
                let (a, b) = (value(k0), value(k1));
                out.extend(a.iter().zip(b).map(|(a, b)| a + (b - a) * s));
            }
            Interp::CubicSpline => {
                let td = t1 - t0;
                let (s2, s3) = (s * s, s * s * s);
                let h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
                let h10 = s3 - 2.0 * s2 + s;
                let h01 = -2.0 * s3 + 3.0 * s2;
                let h11 = s3 - s2;
                let (v0, b0) = (elem(k0, 1), elem(k0, 2));
                let (v1, a1) = (elem(k1, 1), elem(k1, 0));
                out.extend(
                    (0..w).map(|i| h00 * v0[i] + h10 * td * b0[i] + h01 * v1[i] + h11 * td * a1[i]),
                );
            }
        }
        self.finish(out)
    }

    /// Normalises rotations.
    fn finish(&self, out: &mut [f32]) {
        if self.path == Path::Rotation {
            let q = quat(out).normalize();
            let q = if q.is_finite() { q } else { Quat::IDENTITY };
            out.copy_from_slice(&q.to_array());
        }
    }
}

fn quat(v: &[f32]) -> Quat {
    Quat::from_xyzw(v[0], v[1], v[2], v[3])
}

/// Reads every animation of the document.
pub fn read_all(
    file: &str,
    doc: &gltf::Document,
    buffers: &[gltf::buffer::Data],
) -> Result<Vec<Animation>, GltfError> {
    check_targets(file, doc)?;
    doc.animations()
        .map(|a| {
            let channels = a
                .channels()
                .map(|c| read_channel(file, &a, &c, buffers))
                .collect::<Result<Vec<_>, _>>()?;
            let start = channels
                .iter()
                .map(|c| c.times[0])
                .fold(f32::INFINITY, f32::min);
            let end = channels
                .iter()
                .map(|c| c.times[c.times.len() - 1])
                .fold(f32::NEG_INFINITY, f32::max);
            Ok(Animation {
                name: a
                    .name()
                    .map_or_else(|| format!("animations[{}]", a.index()), String::from),
                start: if start.is_finite() { start } else { 0.0 },
                end: if end.is_finite() { end } else { 0.0 },
                channels,
            })
        })
        .collect()
}

/// The crate validates animation samplers but not channel targets: a target node out of
/// range or an unknown `path` would panic when read, so they are checked on the JSON.
fn check_targets(file: &str, doc: &gltf::Document) -> Result<(), GltfError> {
    use gltf::json::validation::Checked;
    let json = doc.as_json();
    for (a, anim) in json.animations.iter().enumerate() {
        for (c, ch) in anim.channels.iter().enumerate() {
            let at = format!("animations[{a}].channels[{c}].target");
            if ch.target.node.value() >= json.nodes.len() {
                return Err(GltfError::Invalid(format!(
                    "{file}: {at}.node: nodes[{}] does not exist",
                    ch.target.node.value()
                )));
            }
            if !matches!(ch.target.path, Checked::Valid(_)) {
                return Err(GltfError::Invalid(format!(
                    "{file}: {at}.path: expected translation, rotation, scale or weights"
                )));
            }
        }
    }
    Ok(())
}

fn read_channel(
    file: &str,
    a: &gltf::Animation,
    c: &gltf::animation::Channel,
    buffers: &[gltf::buffer::Data],
) -> Result<Channel, GltfError> {
    let sampler = c.sampler();
    let at = format!("animations[{}].samplers[{}]", a.index(), sampler.index());
    let bad = |what: String| GltfError::Invalid(format!("{file}: {at}: {what}"));
    let input = sampler.input();
    check(
        file,
        &format!("{at}.input"),
        &input,
        Dimensions::Scalar,
        &[DataType::F32],
        buffers,
    )?;
    let reader = c.reader(|b| buffers.get(b.index()).map(|d| &d[..]));
    let times = collect(
        file,
        &format!("{at}.input"),
        input.count(),
        reader.read_inputs(),
    )?;
    if times.iter().any(|t| !t.is_finite()) || times.windows(2).any(|w| w[1] <= w[0]) {
        return Err(bad(
            "key times must be finite and strictly increasing".into()
        ));
    }
    let path = match c.target().property() {
        Property::Translation => Path::Translation,
        Property::Rotation => Path::Rotation,
        Property::Scale => Path::Scale,
        Property::MorphTargetWeights => Path::Weights,
    };
    let output = sampler.output();
    let ok = format!("{at}.output");
    let (dims, types): (Dimensions, &[DataType]) = match path {
        Path::Translation | Path::Scale => (Dimensions::Vec3, &[DataType::F32]),
        Path::Rotation => (
            Dimensions::Vec4,
            &[
                DataType::F32,
                DataType::I8,
                DataType::U8,
                DataType::I16,
                DataType::U16,
            ],
        ),
        Path::Weights => (
            Dimensions::Scalar,
            &[
                DataType::F32,
                DataType::I8,
                DataType::U8,
                DataType::I16,
                DataType::U16,
            ],
        ),
    };
    check(file, &ok, &output, dims, types, buffers)?;
    use gltf::animation::util::ReadOutputs;
    let n = output.count();
    let values: Vec<f32> = match reader.read_outputs() {
        Some(ReadOutputs::Translations(i)) | Some(ReadOutputs::Scales(i)) => {
            collect(file, &ok, n, Some(i))?
                .into_iter()
                .flatten()
                .collect()
        }
        Some(ReadOutputs::Rotations(r)) => collect(file, &ok, n, Some(r.into_f32()))?
            .into_iter()
            .flatten()
            .collect(),
        Some(ReadOutputs::MorphTargetWeights(w)) => collect(file, &ok, n, Some(w.into_f32()))?,
        None => return Err(bad("its output cannot be read".into())),
    };
    if values.iter().any(|v| !v.is_finite()) {
        return Err(bad(
            "its output holds a non-finite value (NaN or infinity)".into()
        ));
    }
    let interp = match sampler.interpolation() {
        Interpolation::Step => Interp::Step,
        Interpolation::Linear => Interp::Linear,
        Interpolation::CubicSpline => Interp::CubicSpline,
    };
    let per_key = if interp == Interp::CubicSpline { 3 } else { 1 };
    let floats = values.len();
    let width = match path {
        Path::Translation | Path::Scale => 3,
        Path::Rotation => 4,
        Path::Weights => floats / (times.len() * per_key).max(1),
    };
    if width == 0 || floats != times.len() * per_key * width {
        return Err(bad(format!(
            "{} output values do not match {} keys ({interp:?}, {width} per element)",
            floats,
            times.len()
        )));
    }
    Ok(Channel {
        node: c.target().node().index(),
        path,
        interp,
        times,
        values,
        width,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ch(path: Path, interp: Interp, times: &[f32], values: &[f32], width: usize) -> Channel {
        Channel {
            node: 0,
            path,
            interp,
            times: times.to_vec(),
            values: values.to_vec(),
            width,
        }
    }

    fn at(c: &Channel, t: f32) -> Vec<f32> {
        let mut v = Vec::new();
        c.sample(t, &mut v);
        v
    }

    #[test]
    fn step_linear_and_clamping() {
        let v = [0.0, 0.0, 0.0, 2.0, 4.0, 6.0];
        let lin = ch(Path::Translation, Interp::Linear, &[1.0, 2.0], &v, 3);
        assert_eq!(at(&lin, 1.5), vec![1.0, 2.0, 3.0]);
        assert_eq!(at(&lin, 0.0), vec![0.0; 3]);
        assert_eq!(at(&lin, 9.0), vec![2.0, 4.0, 6.0]);
        assert_eq!(at(&lin, f32::NAN), vec![0.0; 3]);
        let step = ch(Path::Translation, Interp::Step, &[1.0, 2.0], &v, 3);
        assert_eq!(at(&step, 1.99), vec![0.0; 3]);
        assert_eq!(at(&step, 2.0), vec![2.0, 4.0, 6.0]);
    }

    #[test]
    fn cubic_hits_keys_and_follows_tangents() {
        // Scalar weights: keys (in, value, out) = (0, 0, 1) at t=0 and (0, 1, 0) at t=1.
        let c = ch(
            Path::Weights,
            Interp::CubicSpline,
            &[0.0, 1.0],
            &[0.0, 0.0, 1.0, 0.0, 1.0, 0.0],
            1,
        );
        assert_eq!(at(&c, 0.0), vec![0.0]);
        assert_eq!(at(&c, 1.0), vec![1.0]);
        // h10(0.5)·1 + h01(0.5)·1 = 0.125 + 0.5.
        assert!((at(&c, 0.5)[0] - 0.625).abs() < 1e-6);
    }

    #[test]
    fn rotations_take_the_short_way() {
        let a = Quat::from_rotation_z(170f32.to_radians());
        let b = Quat::from_rotation_z(-170f32.to_radians()); // = 190°, other hemisphere
        let v: Vec<f32> = a.to_array().into_iter().chain(b.to_array()).collect();
        let c = ch(Path::Rotation, Interp::Linear, &[0.0, 1.0], &v, 4);
        let q = quat(&at(&c, 0.5));
        let angle = q.angle_between(Quat::from_rotation_z(std::f32::consts::PI));
        assert!(
            angle < 1e-3,
            "halfway between 170° and 190° is 180°, got {angle}"
        );
    }
}
