//! The resource budget a job is checked against before anything large is allocated
//! (`impasto render`, `preview`, `export-painter` and `replay`).
//!
//! Two estimates are made from the scene alone: the number of particles (every
//! object's init-mesh area × density, summed per triangle without allocating) and the
//! bytes the job holds at its peak ([`Estimate`]): the particles, each with its stroke,
//! its points and the brush's prepared tables at the stroke's size on screen (the
//! brush model says what those cost: [`crate::brush::BrushModel::prepared_bytes`]); the
//! meshes, a few copies each, with their textures; and per frame the canvas with all of
//! its fields, the compositor's tiles, the visibility buffer, the shading passes and
//! the encoders' copies of the output passes asked for ([`Work`]). A job over either
//! limit is refused with exit 2 and a message giving the estimate, the limit and the
//! flag that changes it (`--max-particles`, `--max-memory`).
//!
//! The estimate is checked against measured peak memory (`tests/budget_estimate.rs`): it
//! must not be below it. The default memory limit is the smallest of
//! [`DEFAULT_MAX_MEMORY`], the room left under the process's address-space limit
//! (RLIMIT_AS, `ulimit -v`), the room left under its cgroup memory limit (a Slurm
//! `--mem`, a container) and the available RAM.
//!
//! This file reads `/proc` and `/sys` and loads meshes; it renders and writes nothing.

use std::collections::HashMap;

use crate::scene::{ObjectSpec, Scene};
use crate::sources::{object_mesh, GltfCamera, Sources};

/// Fixed upper bound of the default memory limit, in bytes (16 GiB).
pub const DEFAULT_MAX_MEMORY: u64 = 16 << 30;
/// Default particle limit (all objects together).
pub const DEFAULT_MAX_PARTICLES: u64 = 100_000_000;

/// Bytes of the process before any job: the binary, the runtime, the thread stacks.
const BASE_BYTES: f64 = (32 << 20) as f64;
/// Bytes a painted stroke costs besides its particle, its stroke and the brush's
/// prepared tables: the allocator's bookkeeping of those blocks, the bins, the
/// per-stroke vectors of culling and ordering (measured: see `tests/budget_estimate.rs`).
const STROKE_OVERHEAD: usize = 1536;
/// Copies of a mesh alive at once in a frame (the reference, the frame's, its
/// transformed copy, the next frame's for motion).
const MESH_COPIES: f64 = 4.0;
/// Bytes of script text per stroke point in an exported Painter script (a `pnt` line),
/// and per stroke (its header lines).
const SCRIPT_BYTES: (usize, usize) = (64, 256);

/// What a command does with each frame, for the byte estimate.
#[derive(Clone, Debug)]
pub enum Work {
    /// `impasto render` (and `replay`): each frame painted into a tiled canvas and
    /// written.
    Render(RenderWork),
    /// `impasto preview`: the stamp raster at `scale` times the canvas size.
    Preview {
        /// Raster size relative to the canvas.
        scale: f32,
    },
    /// `impasto export-painter`: the strokes and the script's text, no canvas.
    Export,
}

/// How `impasto render` paints and writes a frame.
#[derive(Clone, Debug)]
pub struct RenderWork {
    /// Worker threads (tiles painted at once). Default: the rayon pool's.
    pub threads: usize,
    /// Compositor tile side, pixels. Default 64.
    pub tile_size: u32,
    /// A PNG is written. Default true.
    pub png: bool,
    /// The PNG has straight alpha (`--alpha`). Default false.
    pub alpha: bool,
    /// An EXR is written (with its motion pass). Default false.
    pub exr: bool,
    /// The EXR has id passes. Default false.
    pub ids: bool,
    /// The EXR has a matte per object. Default false.
    pub mattes: bool,
    /// Every stroke is painted with this brush model (`--brush-model`). Default none.
    pub brush_model: Option<String>,
}

impl Default for RenderWork {
    fn default() -> Self {
        RenderWork {
            threads: rayon::current_num_threads(),
            tile_size: 64,
            png: true,
            alpha: false,
            exr: false,
            ids: false,
            mattes: false,
            brush_model: None,
        }
    }
}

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

/// One object's share of an [`Estimate`].
#[derive(Clone, Debug)]
pub struct ObjectEstimate {
    /// The object's name.
    pub name: String,
    /// Particles it scatters.
    pub particles: f64,
    /// Bytes each of its particles costs in a frame, with its stroke.
    pub per_particle: f64,
    /// Bytes of its meshes and textures.
    pub meshes: f64,
}

/// What a job is estimated to need.
#[derive(Clone, Debug)]
pub struct Estimate {
    /// Per object, scene order. Objects whose mesh does not load count 0 (preflight
    /// reports them).
    pub objects: Vec<ObjectEstimate>,
    /// Bytes of the frame buffers (canvas, tiles, passes, encoders).
    pub frame: f64,
}

impl Estimate {
    /// Particles of all objects together.
    pub fn particles(&self) -> f64 {
        self.objects.iter().map(|o| o.particles).sum()
    }

    /// Peak bytes of the job.
    pub fn bytes(&self) -> f64 {
        BASE_BYTES
            + self.frame
            + self
                .objects
                .iter()
                .map(|o| o.particles * o.per_particle + o.meshes)
                .sum::<f64>()
    }

    /// The object with the most particles, and that count.
    fn largest(&self) -> (String, f64) {
        self.objects
            .iter()
            .max_by(|a, b| a.particles.total_cmp(&b.particles))
            .map(|o| (o.name.clone(), o.particles))
            .unwrap_or_default()
    }
}

/// The estimate of `work` on `scene`. Loads every object's init mesh (no textures of
/// OBJ files; a glTF file's are part of it) but scatters and paints nothing.
pub fn estimate(scene: &Scene, work: &Work) -> Estimate {
    let mut cache = HashMap::new();
    let mut sources = Sources::default();
    let f = &scene.file;
    let start = f.frames.start;
    let gltf_camera = GltfCamera::of_scene(scene, &mut sources).ok().flatten();
    let camera = crate::sources::scene_camera(scene, gltf_camera.as_ref(), start);
    let objects = f
        .objects
        .iter()
        .map(|spec| {
            let init = spec.init_frame(start);
            let mesh = object_mesh(scene, spec, init, false, &mut cache, &mut sources);
            let Ok(mesh) = mesh else {
                return ObjectEstimate {
                    name: spec.name.clone(),
                    particles: 0.0,
                    per_particle: 0.0,
                    meshes: 0.0,
                };
            };
            let world = mesh.transformed(&spec.matrix(init));
            // Every paint layer, its `strokes`/`coverage` target and pixel sizes resolved
            // as the renderer resolves them (one that cannot be resolved counts 0 and
            // keeps its own sizes; preflight reports it when the renderer is built).
            let init_cam = crate::sources::scene_camera(scene, gltf_camera.as_ref(), init);
            let view = crate::sizing::InitView::new(&world, &init_cam);
            let layers: Vec<ObjectSpec> = spec
                .paint_layers()
                .into_iter()
                .map(|l| {
                    crate::sizing::resolve_in_scene(scene, &l.spec, &view).unwrap_or(ObjectSpec {
                        density: Some(0.0),
                        ..l.spec
                    })
                })
                .collect();
            let particles: f64 = layers
                .iter()
                .map(|l| {
                    let density = l.density.unwrap_or(0.0) as f64 * l.density_scale as f64;
                    (0..world.triangles.len())
                        .map(|t| world.area(t) as f64)
                        .filter(|a| *a > 0.0)
                        .map(|a| (a * density).ceil())
                        .sum::<f64>()
                })
                .sum();
            // The stroke's size on screen at the object's nearest point, for the brush's
            // tables (a camera inside the bounds gives the largest strokes).
            let (lo, hi) = world.bounds();
            let d = (camera.eye.clamp(lo, hi) - camera.eye)
                .length()
                .max(camera.near);
            let px = |v: &crate::scene::Distribution| {
                let v = (v.mean + 3.0 * v.std).min(v.max).max(v.mean);
                let p = camera.pixels_at(v, d);
                if p.is_finite() {
                    p.min(1e6)
                } else {
                    1e6
                }
            };
            let textures: usize = mesh
                .materials
                .iter()
                .filter_map(|m| m.texture.as_ref())
                .map(|t| t.bytes())
                .sum();
            ObjectEstimate {
                name: spec.name.clone(),
                particles,
                per_particle: layers
                    .iter()
                    .map(|l| per_particle(scene, l, work, px(&l.width), px(&l.length)))
                    .max()
                    .unwrap_or(0) as f64,
                meshes: mesh.bytes() as f64 * MESH_COPIES + textures as f64,
            }
        })
        .collect();
    Estimate {
        objects,
        frame: frame_bytes(scene, work),
    }
}

/// Bytes one particle of `spec` costs in a frame: the particle, its stroke with its
/// points, and what the work makes of the stroke (the brush's tables, or script text).
fn per_particle(scene: &Scene, spec: &ObjectSpec, work: &Work, width: f32, length: f32) -> usize {
    let points = scene.file.render.stroke_points as usize;
    let base = std::mem::size_of::<crate::particles::Particle>()
        + std::mem::size_of::<crate::strokes::Stroke>()
        + points * std::mem::size_of::<crate::strokes::StrokePoint>()
        + STROKE_OVERHEAD;
    let model = match work {
        Work::Render(r) => r.brush_model.clone(),
        Work::Preview { .. } => Some("stamp".to_string()),
        Work::Export => return base + points * SCRIPT_BYTES.0 + SCRIPT_BYTES.1,
    };
    let preset = scene.presets.get(&spec.brush).ok();
    let model = model
        .or_else(|| preset.map(|p| p.model.clone()))
        .and_then(|m| crate::brush::model_by_name(&m));
    let params = preset.map(|p| p.params.clone()).unwrap_or_default();
    // An unknown model or preset is reported by preflight; count the costliest model.
    let prepared = match model {
        Some(m) => m.prepared_bytes(&params, points, width, length),
        None => crate::brush::MODELS
            .iter()
            .map(|m| m.prepared_bytes(&params, points, width, length))
            .max()
            .unwrap_or(0),
    };
    base + prepared
}

/// Bytes of the frame buffers `work` holds at once on `scene`'s canvas.
pub fn frame_bytes(scene: &Scene, work: &Work) -> f64 {
    let (w, h) = (scene.file.canvas.width, scene.file.canvas.height);
    match work {
        Work::Render(r) => {
            let k = if r.mattes {
                scene.file.objects.len()
            } else {
                0
            };
            render_frame_bytes(w, h, k, r)
        }
        Work::Preview { scale } => {
            let px = (w as f64 * *scale as f64).ceil() * (h as f64 * *scale as f64).ceil();
            // The raster's five fields and window pixels, its output passes, the PNG
            // encoder's copies.
            px * (4.0 * 8.0 + 4.0 * 12.0 + 8.0)
        }
        Work::Export => 0.0,
    }
}

/// Bytes of the frame buffers of a `w`×`h` render with `k` mattes.
fn render_frame_bytes(w: u32, h: u32, k: usize, r: &RenderWork) -> f64 {
    let px = w as f64 * h as f64;
    let ts = r.tile_size.max(1) as f64;
    let tiles = (w as f64 / ts).ceil() * (h as f64 / ts).ceil();
    let tile_canvas = crate::canvas::bytes_per_pixel(k) as f64;
    // Canvas and the compositor's grain; the culling depth buffer; the shading passes
    // (colour, alpha, depth, height, normals) and their temporaries.
    let mut per_px = tile_canvas + 4.0 + 4.0 + 36.0 + 24.0;
    if r.png {
        per_px += 2.0 * 8.0 + if r.alpha { 12.0 } else { 0.0 };
    }
    if r.exr {
        // The encoder's channel copies, the motion field with its surface buffer.
        per_px += 4.0 * (13 + k) as f64 + 8.0 + 24.0 + 1.0 + 16.0;
    }
    if r.ids {
        per_px += 8.0 + 8.0;
    }
    per_px += 4.0 * k as f64;
    let alive = (r.threads.max(1) as f64).min(tiles);
    px * per_px + alive * (ts * ts).min(px) * tile_canvas + tiles * 24.0
}

/// Estimated bytes of a `width`×`height` canvas painted and written as a PNG (`replay`).
pub fn canvas_bytes(width: u32, height: u32) -> f64 {
    BASE_BYTES + render_frame_bytes(width, height, 0, &RenderWork::default())
}

/// Every budget problem of `scene` under `work`, as messages naming the estimate, the
/// limit and the flag that raises it.
pub fn check(scene: &Scene, budget: &Budget, work: &Work) -> Vec<String> {
    let est = estimate(scene, work);
    let mut out = Vec::new();
    let total = est.particles();
    if total > budget.max_particles as f64 {
        let (name, n) = est.largest();
        out.push(format!(
            "budget: the scene would scatter about {} particles (object `{name}`: {}), over the limit of {}; lower the objects' density or raise --max-particles",
            si(total),
            si(n),
            si(budget.max_particles as f64)
        ));
        // Past the particle limit the memory estimate says nothing new.
        return out;
    }
    let bytes = est.bytes();
    if bytes > budget.max_memory as f64 {
        let canvas = match work {
            Work::Export => String::new(),
            _ => format!(
                ", a {}×{} canvas",
                scene.file.canvas.width, scene.file.canvas.height
            ),
        };
        out.push(format!(
            "budget: {} needs about {} ({} particles{canvas}), over the memory limit of {} ({}); lower the density or the canvas size, or set --max-memory",
            match work {
                Work::Render(_) => "a frame",
                Work::Preview { .. } => "the preview",
                Work::Export => "exporting a frame",
            },
            bytes_text(bytes),
            si(total),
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
