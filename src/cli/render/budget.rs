//! The resource budget `impasto render` checks before it allocates anything large.
//!
//! Two estimates are made in preflight, from the scene alone: the number of particles
//! (every object's init-mesh area × density, summed per triangle without allocating) and
//! the bytes one frame needs (the particles and their strokes, the canvas with all of its
//! fields, and the output passes). A job over either limit is refused with exit 2 and a
//! message giving the estimate, the limit and the flag that changes it
//! (`--max-particles`, `--max-memory`).
//!
//! The default memory limit is the smallest of [`DEFAULT_MAX_MEMORY`], the room left
//! under the process's address-space limit (RLIMIT_AS, `ulimit -v`), the room left
//! under its cgroup memory limit (a Slurm `--mem`, a container) and the available RAM.
//! This file reads `/proc` and `/sys` only; it renders and writes nothing.

use std::collections::HashMap;

use crate::scene::Scene;
use crate::sources::{object_mesh, Sources};

/// Fixed upper bound of the default memory limit, in bytes (16 GiB).
pub const DEFAULT_MAX_MEMORY: u64 = 16 << 30;
/// Default particle limit (all objects together).
pub const DEFAULT_MAX_PARTICLES: u64 = 100_000_000;

/// Bytes the canvas holds per pixel: the pigment bands and six scalar fields (volume,
/// wetness, height, grain, coverage, depth), `f32` each, and the `u64` stroke id.
const CANVAS_BYTES_PER_PIXEL: u64 = 4 * (crate::pigment::BANDS as u64 + 6) + 8;
/// Bytes per pixel of the shaded and output passes written from a frame (colour,
/// normals, depth and motion, `f32`, with the encoder's copy), an upper estimate.
const PASS_BYTES_PER_PIXEL: u64 = 4 * 16;

/// The limits a job is checked against.
#[derive(Clone, Copy, Debug)]
pub struct Budget {
    /// Particles, all objects together.
    pub max_particles: u64,
    /// Bytes one frame may need.
    pub max_memory: u64,
    /// Where `max_memory` comes from, for messages.
    pub memory_source: &'static str,
}

impl Budget {
    /// The budget from the flags, the rest from the defaults and the process's limits.
    pub fn new(max_particles: Option<u64>, max_memory: Option<u64>) -> Budget {
        let (max_memory, memory_source) = match max_memory {
            Some(m) => (m, "--max-memory"),
            None => default_memory(),
        };
        Budget {
            max_particles: max_particles.unwrap_or(DEFAULT_MAX_PARTICLES),
            max_memory,
            memory_source,
        }
    }
}

/// The default memory limit and the name of the bound that set it.
pub fn default_memory() -> (u64, &'static str) {
    let mut best = (DEFAULT_MAX_MEMORY, "the default of 16 GiB");
    let mut take = |v: Option<u64>, name: &'static str| {
        if let Some(v) = v {
            if v < best.0 {
                best = (v, name);
            }
        }
    };
    let status = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    let kb = |text: &str, key: &str| -> Option<u64> {
        text.lines()
            .find_map(|l| l.strip_prefix(key))
            .and_then(|r| r.trim().trim_end_matches("kB").trim().parse::<u64>().ok())
            .map(|v| v * 1024)
    };
    // RLIMIT_AS bounds the address space, which is more than what is resident: keep a
    // quarter of the room left for thread stacks, the allocator and the binary.
    if let Some(limit) = address_space_limit() {
        let used = kb(&status, "VmSize:").unwrap_or(0);
        take(
            Some(limit.saturating_sub(used) / 4 * 3),
            "the address-space limit (ulimit -v)",
        );
    }
    take(cgroup_room(), "the cgroup memory limit");
    let meminfo = std::fs::read_to_string("/proc/meminfo").unwrap_or_default();
    take(kb(&meminfo, "MemAvailable:"), "the available RAM");
    best
}

/// The soft RLIMIT_AS in bytes, if one is set.
fn address_space_limit() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/self/limits").ok()?;
    let line = text.lines().find(|l| l.starts_with("Max address space"))?;
    let soft = line.split_whitespace().nth(3)?;
    soft.parse().ok()
}

/// The room left under the process's cgroup memory limit (v2 `memory.max`, or v1
/// `memory.limit_in_bytes`), if one is set.
fn cgroup_room() -> Option<u64> {
    let cg = std::fs::read_to_string("/proc/self/cgroup").ok()?;
    for line in cg.lines() {
        let mut parts = line.splitn(3, ':');
        let (_, controllers, path) = (parts.next()?, parts.next()?, parts.next()?);
        let (limit, usage) = if controllers.is_empty() {
            let dir = format!("/sys/fs/cgroup{path}");
            (format!("{dir}/memory.max"), format!("{dir}/memory.current"))
        } else if controllers.split(',').any(|c| c == "memory") {
            let dir = format!("/sys/fs/cgroup/memory{path}");
            (
                format!("{dir}/memory.limit_in_bytes"),
                format!("{dir}/memory.usage_in_bytes"),
            )
        } else {
            continue;
        };
        let read =
            |p: &str| -> Option<u64> { std::fs::read_to_string(p).ok()?.trim().parse().ok() };
        if let Some(l) = read(&limit).filter(|&l| l < 1 << 60) {
            return Some(l.saturating_sub(read(&usage).unwrap_or(0)));
        }
    }
    None
}

/// Estimated particles per object, scene order: the init mesh's area in scene space
/// times the object's density (every layer's, for an object with layers), summed per triangle as the scatterer counts them (no
/// particle is made). Objects whose mesh does not load count 0; preflight reports them.
pub fn particle_estimate(scene: &Scene) -> Vec<(String, f64)> {
    let mut cache = HashMap::new();
    let mut sources = Sources::default();
    let start = scene.file.frames.start;
    let camera = crate::sources::GltfCamera::of_scene(scene, &mut sources)
        .ok()
        .flatten();
    scene
        .file
        .objects
        .iter()
        .map(|spec| {
            let init = spec.init_frame(start);
            let n = match object_mesh(scene, spec, init, false, &mut cache, &mut sources) {
                Ok(mesh) => {
                    let world = mesh.transformed(&spec.matrix(init));
                    // A `strokes` or `coverage` target becomes a density as the renderer
                    // resolves it; one that cannot be resolved counts 0 (preflight
                    // reports it when the renderer is built).
                    let cam = crate::sources::scene_camera(scene, camera.as_ref(), init);
                    spec.paint_layers()
                        .iter()
                        .map(|l| {
                            let density =
                                crate::sizing::resolve_in_scene(scene, &l.spec, &world, &cam)
                                    .ok()
                                    .and_then(|s| s.density)
                                    .unwrap_or(0.0) as f64
                                    * l.spec.density_scale as f64;
                            (0..world.triangles.len())
                                .map(|t| world.area(t) as f64)
                                .filter(|a| *a > 0.0)
                                .map(|a| (a * density).ceil())
                                .sum::<f64>()
                        })
                        .sum()
                }
                Err(_) => 0.0,
            };
            (spec.name.clone(), n)
        })
        .collect()
}

/// Bytes one particle costs in a frame: the particle and its stroke with its points.
fn bytes_per_particle(scene: &Scene) -> u64 {
    (std::mem::size_of::<crate::particles::Particle>()
        + std::mem::size_of::<crate::strokes::Stroke>()
        + scene.file.render.stroke_points as usize
            * std::mem::size_of::<crate::strokes::StrokePoint>()) as u64
}

/// Estimated bytes of a `width`×`height` canvas with all its fields and output passes.
pub fn canvas_bytes(width: u32, height: u32) -> f64 {
    width as f64 * height as f64 * (CANVAS_BYTES_PER_PIXEL + PASS_BYTES_PER_PIXEL) as f64
}

/// Estimated bytes one frame needs: particles and strokes, canvas and passes.
pub fn frame_bytes(scene: &Scene, particles: f64) -> f64 {
    particles * bytes_per_particle(scene) as f64
        + canvas_bytes(scene.file.canvas.width, scene.file.canvas.height)
}

/// Every budget problem of `scene`, as messages naming the estimate, the limit and the
/// flag that raises it.
pub fn check(scene: &Scene, budget: &Budget) -> Vec<String> {
    let mut out = Vec::new();
    let per_object = particle_estimate(scene);
    let total: f64 = per_object.iter().map(|(_, n)| n).sum();
    if total > budget.max_particles as f64 {
        let (name, n) = per_object
            .iter()
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .cloned()
            .unwrap_or_default();
        out.push(format!(
            "budget: the scene would scatter about {} particles (object `{name}`: {}), over the limit of {}; lower the objects' density or raise --max-particles",
            si(total),
            si(n),
            si(budget.max_particles as f64)
        ));
        // Past the particle limit the memory estimate says nothing new.
        return out;
    }
    let bytes = frame_bytes(scene, total);
    if bytes > budget.max_memory as f64 {
        out.push(format!(
            "budget: a frame needs about {} ({} particles, a {}×{} canvas), over the memory limit of {} ({}); lower the density or the canvas size, or set --max-memory",
            bytes_text(bytes),
            si(total),
            scene.file.canvas.width,
            scene.file.canvas.height,
            bytes_text(budget.max_memory as f64),
            budget.memory_source
        ));
    }
    out
}

/// `1.2e9` as `1.2 G`, for counts.
fn si(v: f64) -> String {
    if !v.is_finite() {
        return "infinitely many".into();
    }
    let (d, u) = if v >= 1e12 {
        (1e12, " T")
    } else if v >= 1e9 {
        (1e9, " G")
    } else if v >= 1e6 {
        (1e6, " M")
    } else if v >= 1e3 {
        (1e3, " k")
    } else {
        return format!("{v:.0}");
    };
    format!("{:.1}{u}", v / d)
}

pub use crate::memory::bytes_text;

/// Parses a byte count with an optional `K`, `M`, `G` or `T` suffix (binary units,
/// an optional `iB`/`B`), for `--max-memory`.
pub fn parse_bytes(s: &str) -> Result<u64, String> {
    let t = s.trim();
    let t = t
        .strip_suffix("iB")
        .or_else(|| t.strip_suffix('B'))
        .unwrap_or(t);
    let (num, mul) = match t.char_indices().last() {
        Some((i, c)) if c.is_ascii_alphabetic() => {
            let m: u64 = match c.to_ascii_uppercase() {
                'K' => 1 << 10,
                'M' => 1 << 20,
                'G' => 1 << 30,
                'T' => 1 << 40,
                _ => return Err(format!("`{s}`: unknown unit `{c}`; use K, M, G or T")),
            };
            (&t[..i], m)
        }
        _ => (t, 1),
    };
    let v: f64 = num
        .trim()
        .parse()
        .map_err(|_| format!("`{s}` is not a size such as 4G or 512M"))?;
    if !(v.is_finite() && v > 0.0) {
        return Err(format!("`{s}` must be a positive size such as 4G or 512M"));
    }
    Ok((v * mul as f64).min(u64::MAX as f64) as u64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_parse() {
        assert_eq!(parse_bytes("512M"), Ok(512 << 20));
        assert_eq!(parse_bytes("4GiB"), Ok(4 << 30));
        assert_eq!(parse_bytes("1000"), Ok(1000));
        assert!(parse_bytes("-1G").is_err());
        assert!(parse_bytes("4X").is_err());
        assert!(parse_bytes("").is_err());
    }
}
