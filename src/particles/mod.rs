//! Stroke particles.
//!
//! Particles are created once per object, on its init frame, and never again. Each one
//! stores a face index and barycentric coordinates, so on any frame its position and
//! normal are interpolated from that frame's vertices: the strokes stick to the animated
//! surface (Meier 1996). Its other attributes (width, length, colour, pressure, jitter,
//! bend, brush seed) are drawn once from clamped Gaussians.
//!
//! Randomness is keyed, never shared: the count on each triangle comes from a generator
//! seeded by `(scene seed, object key, triangle)`, and every particle's attributes from one
//! seeded by `(scene seed, object key, particle index)`. The object key is a hash of the
//! object's name, so adding, removing or editing another object never changes this
//! object's strokes, and no result depends on thread scheduling.
//!
//! A paint layer (`[[objects.layers]]`) is scattered the same way with a key of its own,
//! [`layer_key`] of the object's and the layer's names, so layers are independent of
//! each other too. Reference maps ([`maps`]) are sampled once per particle, at scatter
//! time; they consume none of the particle's random numbers (the density map's keep
//! draw has its own keyed stream), and a particle a map removes still uses up its index,
//! so the others keep theirs.

pub mod maps;

pub use maps::{LayerMaps, LoadedMap};

use glam::{Vec2, Vec3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;

use crate::color::srgb8_to_linear;
use crate::mesh::Mesh;
use crate::scene::{ColorSource, Distribution, ObjectSpec};

/// A brush-stroke particle attached to a mesh face.
#[derive(Clone, Debug, PartialEq)]
pub struct Particle {
    /// Index within its object (the low half of the stroke id).
    pub index: u32,
    /// Face it sits on.
    pub face: u32,
    /// Barycentric coordinates on that face (sum to 1).
    pub bary: [f32; 3],
    /// Stroke width, scene units.
    pub width: f32,
    /// Stroke length, scene units.
    pub length: f32,
    /// Base colour before lighting, linear RGB.
    pub color: [f32; 3],
    /// Brush pressure, 0–1.
    pub pressure: f32,
    /// Rotation of the stroke direction within the tangent plane, radians.
    pub jitter: f32,
    /// Total turning of the stroke along its length, radians.
    pub bend: f32,
    /// Seed for the brush's variation on this stroke (constant over frames).
    pub seed: u64,
    /// Stroke direction from the `orientation_map`, in the face's (U, V) frame; `[0, 0]`
    /// for none (the orientation goal applies).
    pub flow: [f32; 2],
    /// Opacity factor from a layer's `mask_map` fade band, 0–1; 1 without a mask.
    pub fade: f32,
}

/// SplitMix64 finaliser: a well-mixed 64-bit hash step.
pub fn mix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// The key that seeds an object's particles: an FNV-1a hash of its name.
pub fn object_key(name: &str) -> u64 {
    name.bytes().fold(0xcbf2_9ce4_8422_2325u64, |h, b| {
        (h ^ b as u64).wrapping_mul(0x0100_0000_01b3)
    })
}

/// The key that seeds a paint layer's particles: the object's key for an object without
/// layers (`layer = None`), else a mix of the object's and the layer's name hashes.
pub fn layer_key(object: &str, layer: Option<&str>) -> u64 {
    match layer {
        None => object_key(object),
        Some(l) => mix64(object_key(object) ^ mix64(object_key(l))),
    }
}

/// A generator for stream `(seed, key, kind, index)`.
pub fn stream(seed: u64, key: u64, kind: u64, index: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(mix64(
        mix64(mix64(seed) ^ key) ^ kind.wrapping_mul(0x51) ^ mix64(index),
    ))
}

const KIND_COUNT: u64 = 1;
/// The stream of the k-th particle on triangle t, at index `t << 32 | k`.
const KIND_PARTICLE: u64 = 2;
const KIND_DENSITY: u64 = 3;

fn gauss(rng: &mut ChaCha8Rng, d: &Distribution) -> f32 {
    let z: f32 = rng.sample(StandardNormal);
    d.clamp(d.mean + d.std * z)
}

/// Uniform barycentric coordinates from two uniform numbers in `[0, 1)`.
pub fn uniform_barycentric(r1: f32, r2: f32) -> [f32; 3] {
    let s = r1.sqrt();
    let (b, c) = (s * (1.0 - r2), s * r2);
    [1.0 - b - c, b, c]
}

/// How many particles triangle `t` of area `area` gets: `area × density`, rounded up or
/// down at random with the probability of its fraction.
pub fn count_for_triangle(seed: u64, key: u64, t: u32, area: f32, density: f32) -> u32 {
    let expected = (area as f64) * (density as f64);
    if !(expected > 0.0) || !expected.is_finite() {
        return 0;
    }
    let whole = expected.floor();
    let frac = expected - whole;
    let mut rng = stream(seed, key, KIND_COUNT, t as u64);
    whole as u32 + (rng.random::<f64>() < frac) as u32
}

/// Scatters particles over `mesh` (the object's init-frame mesh, in scene space), for an
/// object without layers or maps. `spec` must be resolved ([`crate::sizing::resolve`]):
/// its `density` and sizes in scene units.
pub fn scatter(mesh: &Mesh, spec: &ObjectSpec, seed: u64) -> Result<Vec<Particle>, String> {
    scatter_layer(
        mesh,
        spec,
        object_key(&spec.name),
        &LayerMaps::default(),
        seed,
    )
}

/// Scatters one paint layer's particles over `mesh`: `spec` is the layer's resolved
/// settings (density and sizes in scene units, [`crate::sizing::resolve`]), `key` its
/// [`layer_key`], `maps` its loaded reference maps.
pub fn scatter_layer(
    mesh: &Mesh,
    spec: &ObjectSpec,
    key: u64,
    maps: &LayerMaps,
    seed: u64,
) -> Result<Vec<Particle>, String> {
    if spec.density.is_none() || spec.size_units != crate::scene::SizeUnits::Scene {
        return Err(format!(
            "object `{}`: its density and stroke sizes must be resolved to scene units before scattering",
            spec.name
        ));
    }
    let density = spec.density.unwrap_or(0.0) * spec.density_scale;
    if spec.color_source == ColorSource::Texture {
        if mesh.uvs.is_none() {
            return Err(format!(
                "object `{}`: color_source = \"texture\" but {} has no texture coordinates",
                spec.name,
                mesh.source.display()
            ));
        }
        if !mesh.materials.iter().any(|m| m.texture.is_some()) {
            return Err(format!("object `{}`: color_source = \"texture\" but {} has no material with a map_Kd texture", spec.name, mesh.source.display()));
        }
    }
    if spec.color_source == ColorSource::Material && mesh.materials.is_empty() {
        return Err(format!(
            "object `{}`: color_source = \"material\" but {} has no materials (no MTL file, or no usemtl)",
            spec.name,
            mesh.source.display()
        ));
    }
    let width = Distribution {
        min: spec.width.min.max(1e-6),
        ..spec.width
    };
    let length = Distribution {
        min: spec.length.min.max(0.0),
        ..spec.length
    };
    let pressure = Distribution {
        min: spec.pressure.min.max(0.0),
        max: spec.pressure.max.min(1.0),
        ..spec.pressure
    };
    let max_jitter = spec.orientation.max_jitter.to_radians();
    let emissive = emissive_materials(mesh, spec);

    // Reserve up front and fallibly (an upper bound of what the loop below makes), so a
    // density the machine cannot hold is an error, not an abort.
    let bound: f64 = (0..mesh.triangles.len())
        .map(|t| mesh.area(t) as f64)
        .filter(|a| *a > 0.0)
        .map(|a| (a * density as f64).ceil())
        .sum();
    let mut out = Vec::new();
    if !(bound.is_finite() && bound < u32::MAX as f64)
        || crate::memory::fallibly(|| out.try_reserve(bound as usize)).is_err()
    {
        return Err(format!(
            "object `{}`: cannot allocate memory for about {bound:.3e} particles; lower its density",
            spec.name
        ));
    }
    let mut next = 0u32;
    for t in 0..mesh.triangles.len() {
        let area = mesh.area(t);
        if !(area > 0.0) {
            continue; // degenerate face: no particles, no division by zero
        }
        let n = count_for_triangle(seed, key, t as u32, area, density);
        for _ in 0..n {
            let index = next;
            next += 1;
            let mut rng = stream(seed, key, KIND_PARTICLE, index as u64);
            let bary = uniform_barycentric(rng.random(), rng.random());
            let base = match spec.color_source {
                ColorSource::Constant => srgb8_to_linear(spec.color.mean),
                ColorSource::Texture | ColorSource::Material => texture_color(mesh, t, bary),
            };
            let base = match face_material(mesh, t) {
                Some(m) if emissive.get(m).copied().unwrap_or(false) => {
                    emission_color(mesh, spec, m).unwrap_or(base)
                }
                _ => base,
            };
            // Colour jitter is in sRGB 0–255 units around the base.
            let srgb = base.map(|c| crate::color::linear_to_srgb(c) * 255.0);
            let c = &spec.color;
            let jittered: [f32; 3] = std::array::from_fn(|k| {
                let z: f32 = rng.sample(StandardNormal);
                (srgb[k] + c.std[k] * z).clamp(c.min[k], c.max[k])
            });
            let jz: f32 = rng.sample(StandardNormal);
            let mut p = Particle {
                index,
                face: t as u32,
                bary,
                width: gauss(&mut rng, &width),
                length: gauss(&mut rng, &length),
                color: srgb8_to_linear(jittered),
                pressure: gauss(&mut rng, &pressure),
                jitter: (spec.orientation.jitter.to_radians() * jz).clamp(-max_jitter, max_jitter),
                bend: gauss(&mut rng, &spec.bend).to_radians(),
                seed: rng.random(),
                flow: [0.0, 0.0],
                fade: 1.0,
            };
            if !maps.any() || apply_maps(mesh, maps, &mut p, seed, key, width.min) {
                out.push(p);
            }
        }
    }
    Ok(out)
}

/// Samples `maps` at particle `p`'s UV into its attributes; `false` when a density or
/// mask map removes it. `min_width` keeps a width-mapped stroke above zero.
fn apply_maps(
    mesh: &Mesh,
    maps: &LayerMaps,
    p: &mut Particle,
    seed: u64,
    key: u64,
    min_width: f32,
) -> bool {
    let Some(uv) = maps::uv_at(mesh, p.face as usize, p.bary) else {
        return true; // LayerMaps::load refuses maps on a mesh without UVs
    };
    if let Some(m) = &maps.density {
        let u: f32 = stream(seed, key, KIND_DENSITY, p.index as u64).random();
        if u >= m.red(uv) {
            return false;
        }
    }
    if let Some(m) = &maps.mask {
        let v = m.red(uv);
        if maps.mask_fade > 0.0 {
            let h = 0.5 * maps.mask_fade;
            p.fade = crate::math::smoothstep(0.5 - h, 0.5 + h, v);
            if p.fade < 1.0 / 512.0 {
                return false;
            }
        } else if v < 0.5 {
            return false;
        }
    }
    if let Some(m) = &maps.width {
        p.width = (p.width * m.factor(uv)).max(min_width);
    }
    if let Some(m) = &maps.length {
        p.length *= m.factor(uv);
    }
    if let Some(m) = &maps.orientation {
        p.flow = m.flow(uv);
    }
    true
}

/// Per material of `mesh`, whether its faces emit under `spec.emission` (all false
/// without that key): the materials it names, or else those with a non-black emission
/// colour.
pub fn emissive_materials(mesh: &Mesh, spec: &ObjectSpec) -> Vec<bool> {
    let Some(e) = &spec.emission else {
        return vec![false; mesh.materials.len()];
    };
    mesh.materials
        .iter()
        .map(|m| match &e.materials {
            Some(names) => names.iter().any(|n| n.trim() == m.name),
            None => m.emission.iter().any(|c| *c > 0.0),
        })
        .collect()
}

/// The material index of face `t`, if it has one.
pub fn face_material(mesh: &Mesh, t: usize) -> Option<usize> {
    mesh.tri_material
        .get(t)
        .map(|&m| m as usize)
        .filter(|&m| m < mesh.materials.len())
}

/// The linear colour an emissive face of material `m` paints: `emission.color`, or the
/// material's emission scaled to a brightest channel of at most 1; `None` (the base
/// colour) for a material that emits black.
fn emission_color(mesh: &Mesh, spec: &ObjectSpec, m: usize) -> Option<[f32; 3]> {
    if let Some(c) = spec.emission.as_ref().and_then(|e| e.color) {
        return Some(srgb8_to_linear(c));
    }
    let e = mesh.materials[m].emission;
    let peak = e[0].max(e[1]).max(e[2]);
    (peak > 0.0).then(|| e.map(|c| c / peak.max(1.0)))
}

/// The colour of face `t`'s material at barycentric `bary`: its texture at the point's
/// UV where it has one and the mesh has UVs, else its diffuse colour; the first
/// material's (or grey 0.8) for a face without one.
fn texture_color(mesh: &Mesh, t: usize, bary: [f32; 3]) -> [f32; 3] {
    let mat = mesh
        .tri_material
        .get(t)
        .and_then(|&m| mesh.materials.get(m as usize));
    let Some(mat) = mat else {
        return mesh.materials.first().map_or([0.8; 3], |m| m.kd);
    };
    let (Some(uvs), Some(tex)) = (&mesh.uvs, &mat.texture) else {
        return mat.kd;
    };
    let [a, b, c] = mesh.triangles[t];
    let uv: Vec2 =
        uvs[a as usize] * bary[0] + uvs[b as usize] * bary[1] + uvs[c as usize] * bary[2];
    tex.sample(uv)
}

/// A particle's position, interpolated normal and geometric face normal on `mesh`.
pub fn locate(mesh: &Mesh, p: &Particle) -> (Vec3, Vec3, Vec3) {
    let t = p.face as usize;
    let [ia, ib, ic] = mesh.triangles[t].map(|i| i as usize);
    let [a, b, c] = [mesh.positions[ia], mesh.positions[ib], mesh.positions[ic]];
    let [u, v, w] = p.bary;
    let pos = a * u + b * v + c * w;
    let face = (b - a).cross(c - a).normalize_or_zero();
    let n = (mesh.normals[ia] * u + mesh.normals[ib] * v + mesh.normals[ic] * w).normalize_or(face);
    // OBJ winding is not always consistent with its normals: orient the face normal to
    // the shading normal's side.
    let face = if face.dot(n) < 0.0 { -face } else { face };
    (pos, n, face)
}
