//! One frame, end to end.
//!
//! [`Renderer::new`] reads a scene's init-frame meshes and scatters each object's
//! particles once. [`Renderer::stroke_stream`] then turns any frame into its stroke stream:
//! it loads that frame's meshes, moves the particles with them, lights, orients and
//! projects each particle, culls those outside the view, facing away or hidden, and sorts
//! the rest far to near. [`Renderer::render`] paints the stream into a canvas.
//!
//! A frame's result depends only on the scene, its seed and the frame number: no state is
//! carried from frame to frame, so frames can be rendered alone, in any order, on any
//! machine (a render farm shards by frame).

use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::Arc;
use std::time::Instant;

use glam::{Quat, Vec3};
use rayon::prelude::*;

use crate::camera::Camera;
use crate::canvas::{Canvas, CanvasConfig};
use crate::color::srgb8_to_linear;
use crate::error::{Error, Result};
use crate::math::smoothstep;
use crate::mesh::{check_topology, load_obj, Mesh, Texture};
use crate::particles::{locate, scatter, Particle};
use crate::scene::{LightKind, ObjectSpec, Scene};
use crate::stream::StrokeStream;
use crate::strokes::{sort_in_layers, stroke_id, Stroke, StrokePoint};
use crate::visibility::DepthBuffer;

/// Per-frame counts and timings.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct FrameStats {
    /// Frame number.
    pub frame: i64,
    /// Particles considered (all objects).
    pub generated: usize,
    /// Culled by the view: behind the near plane or outside the canvas (with margin).
    pub culled_view: usize,
    /// Culled because the surface faces away from the camera.
    pub culled_backface: usize,
    /// Culled by the depth test (hidden behind other geometry).
    pub culled_hidden: usize,
    /// Strokes painted.
    pub painted: usize,
    /// Seconds spent loading and transforming meshes.
    pub t_meshes: f64,
    /// Seconds spent rasterising the depth buffer.
    pub t_visibility: f64,
    /// Seconds spent building, culling and sorting strokes.
    pub t_strokes: f64,
    /// Seconds spent painting.
    pub t_paint: f64,
}

/// Deliberately incoherent renders, as baselines for the temporal-coherence metric.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum Baseline {
    /// The normal, coherent render.
    #[default]
    None,
    /// New random particles every frame: the flicker of painting each frame by hand.
    Reseed,
    /// Strokes fixed in screen space at their first-frame positions and colours, shown
    /// where the surface now is: the "shower door" effect.
    ShowerDoor,
}

/// Render-time choices that are not part of the scene.
#[derive(Clone, Debug, Default)]
pub struct RenderOptions {
    /// A deliberately incoherent baseline instead of the normal render.
    pub baseline: Baseline,
    /// Paint every stroke with this brush model instead of its preset's (previews).
    pub brush_model: Option<String>,
    /// Tiled compositor settings.
    pub composite: crate::composite::CompositeOptions,
}

struct ObjectState {
    spec: ObjectSpec,
    /// The init-frame mesh in object space (topology reference).
    reference: Arc<Mesh>,
    particles: Vec<Particle>,
    brush: usize,
}

/// A scene ready to render any of its frames.
pub struct Renderer {
    /// The scene.
    pub scene: Scene,
    objects: Vec<ObjectState>,
    brushes: Vec<crate::brush::BrushPreset>,
    scene_diagonal: f32,
    /// The compositor, with the canvas memory handed back by [`Renderer::recycle`].
    compositor: std::sync::Mutex<crate::composite::Compositor>,
}

impl Renderer {
    /// Loads every object's init-frame mesh and scatters its particles.
    pub fn new(scene: Scene) -> Result<Renderer> {
        let mut cache = HashMap::new();
        let mut brushes: Vec<crate::brush::BrushPreset> = Vec::new();
        let mut objects = Vec::new();
        let (mut lo, mut hi) = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
        let start = scene.file.frames.start;
        for spec in &scene.file.objects {
            let init = spec.init_frame(start);
            let path = mesh_path(&scene, spec, init);
            let mesh = Arc::new(
                load_obj(&path, true, &mut cache)
                    .map_err(|e| Error::Invalid(format!("object `{}`: {e}", spec.name)))?,
            );
            let world = mesh.transformed(&spec.matrix(init));
            let (a, b) = world.bounds();
            lo = lo.min(a);
            hi = hi.max(b);
            let particles = scatter(&world, spec, scene.file.seed).map_err(Error::Invalid)?;
            let preset = scene.presets.get(&spec.brush)?.clone();
            let brush = match brushes.iter().position(|b| b.name == preset.name) {
                Some(i) => i,
                None => {
                    brushes.push(preset);
                    brushes.len() - 1
                }
            };
            objects.push(ObjectState {
                spec: spec.clone(),
                reference: mesh,
                particles,
                brush,
            });
        }
        let scene_diagonal = (hi - lo).length().max(1e-6);
        Ok(Renderer {
            scene,
            objects,
            brushes,
            scene_diagonal,
            compositor: Default::default(),
        })
    }

    /// The particles of object `i` (scene order).
    pub fn particles(&self, i: usize) -> &[Particle] {
        &self.objects[i].particles
    }

    /// Object `i`'s mesh at `frame`, in scene space, topology-checked.
    pub fn mesh_at(
        &self,
        i: usize,
        frame: i64,
        cache: &mut HashMap<PathBuf, Arc<Texture>>,
    ) -> Result<Mesh> {
        let o = &self.objects[i];
        let init = o.spec.init_frame(self.scene.file.frames.start);
        let local = if o.spec.sequence.is_some() && frame != init {
            let m =
                load_obj(&mesh_path(&self.scene, &o.spec, frame), false, cache).map_err(|e| {
                    Error::Invalid(format!("object `{}`, frame {frame}: {e}", o.spec.name))
                })?;
            check_topology(&o.spec.name, frame, &o.reference, &m)
                .map_err(|e| Error::Invalid(e.to_string()))?;
            // Same topology: the init frame's UVs and materials apply unchanged.
            Mesh {
                uvs: o.reference.uvs.clone(),
                tri_material: o.reference.tri_material.clone(),
                materials: o.reference.materials.clone(),
                ..m
            }
        } else {
            (*o.reference).clone()
        };
        Ok(local.transformed(&o.spec.matrix(frame)))
    }

    /// Loads every object's mesh on every frame in `frames` and checks its topology,
    /// returning every problem found (not just the first). Renders nothing.
    pub fn validate_frames(&self, frames: &[i64]) -> Vec<String> {
        let mut errs = Vec::new();
        let mut cache = HashMap::new();
        for (i, o) in self.objects.iter().enumerate() {
            if o.spec.sequence.is_none() {
                continue;
            }
            for &f in frames {
                if let Err(e) = self.mesh_at(i, f, &mut cache) {
                    errs.push(e.to_string());
                }
            }
        }
        errs
    }

    /// The camera at `frame`.
    pub fn camera(&self, frame: i64) -> Camera {
        let f = &self.scene.file;
        Camera::for_frame(
            &f.camera,
            frame as f32,
            f.frames.start as f32,
            f.canvas.width,
            f.canvas.height,
        )
    }

    /// The frame's strokes in painting order, with per-frame statistics.
    pub fn stroke_stream(
        &self,
        frame: i64,
        opts: &RenderOptions,
    ) -> Result<(StrokeStream, FrameStats)> {
        self.stroke_stream_with_camera(frame, opts, &self.camera(frame))
    }

    /// [`Renderer::stroke_stream`] seen through `cam` instead of the scene camera (the
    /// preview's user-moved camera). The stream's canvas size is `cam`'s.
    pub fn stroke_stream_with_camera(
        &self,
        frame: i64,
        opts: &RenderOptions,
        cam: &Camera,
    ) -> Result<(StrokeStream, FrameStats)> {
        let mut stats = FrameStats {
            frame,
            ..Default::default()
        };
        let t0 = Instant::now();
        let mut cache = HashMap::new();
        let meshes = (0..self.objects.len())
            .map(|i| self.mesh_at(i, frame, &mut cache))
            .collect::<Result<Vec<_>>>()?;
        stats.t_meshes = t0.elapsed().as_secs_f64();

        let t1 = Instant::now();
        let refs: Vec<&Mesh> = meshes.iter().collect();
        // Stroke building asks only for depth.
        let zbuf = DepthBuffer::render_depth(cam, &refs);
        stats.t_visibility = t1.elapsed().as_secs_f64();

        let t2 = Instant::now();
        let lights = self.lights();
        let file = &self.scene.file;
        let mut strokes = Vec::new();
        for (oi, (o, mesh)) in self.objects.iter().zip(&meshes).enumerate() {
            let ctx = StrokeContext {
                cam,
                zbuf: &zbuf,
                mesh,
                spec: &o.spec,
                lights: &lights,
                ambient: file.render.ambient,
                slack: file.render.depth_tolerance * self.scene_diagonal,
                points: file.render.stroke_points.clamp(2, 64) as usize,
                anchor: file.render.stroke_anchor,
                facing_fade: file.render.facing_fade,
                width_follows_surface: file.render.width_follows_surface,
                goal: o
                    .spec
                    .matrix(frame)
                    .transform_vector3(Vec3::from(o.spec.orientation.goal)),
                object: oi as u32,
                brush: o.brush,
            };
            let reseeded;
            let particles = if opts.baseline == Baseline::Reseed {
                let seed =
                    crate::particles::mix64(file.seed ^ crate::particles::mix64(frame as u64));
                reseeded = scatter(mesh, &o.spec, seed).map_err(Error::Invalid)?;
                &reseeded
            } else {
                &o.particles
            };
            let built: Vec<std::result::Result<Stroke, Cull>> =
                particles.par_iter().map(|p| ctx.build(p)).collect();
            stats.generated += built.len();
            for b in built {
                match b {
                    Ok(s) => strokes.push(s),
                    Err(Cull::View) => stats.culled_view += 1,
                    Err(Cull::Backface) => stats.culled_backface += 1,
                    Err(Cull::Hidden) => stats.culled_hidden += 1,
                }
            }
        }
        if opts.baseline == Baseline::ShowerDoor && frame != file.frames.start {
            let first = RenderOptions {
                baseline: Baseline::None,
                ..opts.clone()
            };
            let (s0, _) = self.stroke_stream(file.frames.start, &first)?;
            strokes = s0
                .strokes
                .into_iter()
                .filter(|s| {
                    let mid = s.points[s.points.len() / 2].pos;
                    zbuf.at_point(mid).is_some_and(f32::is_finite)
                })
                .collect();
        }
        sort_in_layers(
            &mut strokes,
            file.render.order_tolerance * self.scene_diagonal,
        );
        stats.painted = strokes.len();
        stats.t_strokes = t2.elapsed().as_secs_f64();

        let mut brushes = self.brushes.clone();
        if let Some(model) = &opts.brush_model {
            if crate::brush::model_by_name(model).is_none() {
                return Err(Error::Invalid(format!(
                    "unknown brush model `{model}`; expected one of: {}",
                    crate::brush::model_names().join(", ")
                )));
            }
            for b in &mut brushes {
                b.model = model.clone();
            }
        }
        let stream = StrokeStream {
            frame,
            width: cam.width,
            height: cam.height,
            seed: file.seed,
            canvas: self.canvas_config(),
            brushes,
            strokes,
        };
        Ok((stream, stats))
    }

    /// The canvas settings from the scene.
    pub fn canvas_config(&self) -> CanvasConfig {
        CanvasConfig {
            ground: srgb8_to_linear(self.scene.file.canvas.ground),
            grain: self.scene.file.canvas.grain,
        }
    }

    /// Renders `frame` to a painted canvas.
    pub fn render(
        &self,
        frame: i64,
        opts: &RenderOptions,
    ) -> Result<(Canvas, StrokeStream, FrameStats)> {
        let (stream, mut stats) = self.stroke_stream(frame, opts)?;
        let t = Instant::now();
        let canvas = {
            // A poisoned lock only means another frame panicked mid-paint; the compositor
            // holds no state a frame's bytes depend on, so carry on with it.
            let mut c = self
                .compositor
                .lock()
                .unwrap_or_else(std::sync::PoisonError::into_inner);
            c.opts = opts.composite;
            c.paint(&stream)?
        };
        stats.t_paint = t.elapsed().as_secs_f64();
        Ok((canvas, stream, stats))
    }

    /// Hands a canvas from [`Renderer::render`] back once it is written, so that the next
    /// frame reuses its memory (and the grain) instead of mapping a fresh canvas. The
    /// output does not depend on whether or when this is called.
    pub fn recycle(&self, canvas: Canvas) {
        self.compositor
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
            .recycle(canvas);
    }

    /// The depth buffer of `frame`'s meshes (the painted objects' silhouettes).
    pub fn depth_buffer(&self, frame: i64) -> Result<DepthBuffer> {
        let mut cache = HashMap::new();
        let meshes = (0..self.objects.len())
            .map(|i| self.mesh_at(i, frame, &mut cache))
            .collect::<Result<Vec<_>>>()?;
        let refs: Vec<&Mesh> = meshes.iter().collect();
        Ok(DepthBuffer::render(&self.camera(frame), &refs))
    }

    /// Screen-space motion of every pixel's surface point from `frame` to `frame + 1`, in
    /// pixels (x right, y down), shape `[h, w, 2]`.
    ///
    /// It is exact: each pixel's surface point (object, face, barycentrics) is looked up
    /// in the frame's visibility buffer, moved to the next frame's vertices and projected
    /// with the next frame's camera. Pixels off every surface (paint that overhangs a
    /// silhouette) take the motion of the nearest surface pixel, found by growing the
    /// field outwards a few pixels at a time. An object whose next-frame mesh does not
    /// exist (the end of a sequence) is treated as still.
    pub fn motion(&self, frame: i64) -> Result<ndarray::Array3<f32>> {
        let zbuf = self.depth_buffer(frame)?;
        let mut cache = HashMap::new();
        let next: Vec<Mesh> = (0..self.objects.len())
            .map(|i| {
                self.mesh_at(i, frame + 1, &mut cache)
                    .or_else(|_| self.mesh_at(i, frame, &mut cache))
            })
            .collect::<Result<_>>()?;
        let cam = self.camera(frame + 1);
        let (w, h) = (zbuf.width as usize, zbuf.height as usize);
        let mut m = ndarray::Array3::<f32>::zeros((h, w, 2));
        let mut known = ndarray::Array2::<bool>::from_elem((h, w), false);
        // Surface pixels, rows in parallel: each pixel is its own.
        if let (Some(ms), Some(ks)) = (m.as_slice_mut(), known.as_slice_mut()) {
            ms.par_chunks_mut(2 * w.max(1))
                .zip(ks.par_chunks_mut(w.max(1)))
                .enumerate()
                .for_each(|(y, (mrow, krow))| {
                    for x in 0..w {
                        let Some(hit) = zbuf.hit(x as u32, y as u32) else {
                            continue;
                        };
                        let mesh = &next[hit.object as usize];
                        let [a, b, c] = mesh.corners(hit.face as usize);
                        let p = a * hit.bary[0] + b * hit.bary[1] + c * hit.bary[2];
                        if let Some(pr) = cam.project(p) {
                            mrow[2 * x] = pr.pixel.x - (x as f32 + 0.5);
                            mrow[2 * x + 1] = pr.pixel.y - (y as f32 + 0.5);
                            krow[x] = true;
                        }
                    }
                });
        }
        // Grow into uncovered pixels: a breadth-first search from every surface pixel (in
        // row-major order, neighbours left, right, up, down), at most 16 pixels out. Each
        // grown pixel copies the pixel it was reached from; the order is fixed, so the
        // result is too.
        const RINGS: u8 = 16;
        let mut ring = ndarray::Array2::<u8>::zeros((h, w));
        // A surface pixel whose four neighbours are all known does nothing when its turn
        // comes, so only the edge of the known region is queued (in the same row-major
        // order, which leaves the result unchanged).
        let edge = |y: usize, x: usize| {
            (x > 0 && !known[[y, x - 1]])
                || (x + 1 < w && !known[[y, x + 1]])
                || (y > 0 && !known[[y - 1, x]])
                || (y + 1 < h && !known[[y + 1, x]])
        };
        let mut queue: std::collections::VecDeque<(usize, usize)> = known
            .indexed_iter()
            .filter(|&((y, x), k)| *k && edge(y, x))
            .map(|((y, x), _)| (y, x))
            .collect();
        while let Some((y, x)) = queue.pop_front() {
            if ring[[y, x]] >= RINGS {
                continue;
            }
            let nbrs = [
                (x.wrapping_sub(1), y),
                (x + 1, y),
                (x, y.wrapping_sub(1)),
                (x, y + 1),
            ];
            for (nx, ny) in nbrs {
                if nx < w && ny < h && !known[[ny, nx]] {
                    known[[ny, nx]] = true;
                    ring[[ny, nx]] = ring[[y, x]] + 1;
                    m[[ny, nx, 0]] = m[[y, x, 0]];
                    m[[ny, nx, 1]] = m[[y, x, 1]];
                    queue.push_back((ny, nx));
                }
            }
        }
        Ok(m)
    }

    fn lights(&self) -> Vec<Light> {
        self.scene
            .file
            .lights
            .iter()
            .map(|l| Light {
                kind: l.kind,
                dir: -Vec3::from(l.direction).normalize_or(Vec3::NEG_Y),
                pos: Vec3::from(l.position),
                color: srgb8_to_linear(l.color).map(|c| c * l.intensity),
            })
            .collect()
    }
}

/// The path of object `spec`'s mesh at `frame`.
pub fn mesh_path(scene: &Scene, spec: &ObjectSpec, frame: i64) -> PathBuf {
    match (&spec.mesh, &spec.sequence) {
        (Some(m), _) => scene.resolve(m),
        (None, Some(p)) => {
            scene.resolve(&crate::frames::expand_pattern(p, frame + spec.frame_offset))
        }
        (None, None) => PathBuf::new(),
    }
}

struct Light {
    kind: LightKind,
    /// Towards the light (directional).
    dir: Vec3,
    pos: Vec3,
    color: [f32; 3],
}

enum Cull {
    View,
    Backface,
    Hidden,
}

struct StrokeContext<'a> {
    cam: &'a Camera,
    zbuf: &'a DepthBuffer,
    mesh: &'a Mesh,
    spec: &'a ObjectSpec,
    lights: &'a [Light],
    ambient: f32,
    slack: f32,
    points: usize,
    anchor: f32,
    /// `render.width_follows_surface`.
    width_follows_surface: bool,
    facing_fade: f32,
    goal: Vec3,
    object: u32,
    brush: usize,
}

/// The thesis's construction: O' = N × (O × N), the goal projected onto the tangent
/// plane on O's side; a stable tangent when O is (nearly) parallel to N.
pub fn surface_direction(goal: Vec3, n: Vec3) -> Vec3 {
    let v = goal.cross(n);
    if v.length_squared() > 1e-8 * goal.length_squared().max(1e-12) {
        return n.cross(v).normalize();
    }
    let axis = if n.x.abs() < 0.9 { Vec3::X } else { Vec3::Z };
    (axis - n * axis.dot(n)).normalize()
}

impl StrokeContext<'_> {
    fn build(&self, p: &Particle) -> std::result::Result<Stroke, Cull> {
        let (pos, n, face) = locate(self.mesh, p);
        let to_eye = (self.cam.eye - pos).normalize_or_zero();
        if face.dot(to_eye) <= 0.0 || n.dot(to_eye) <= 0.0 {
            return Err(Cull::Backface);
        }
        let anchor = self.cam.project(pos).ok_or(Cull::View)?;
        // Fade rather than cut (decided before the path is built, which a culled stroke
        // never needs): towards silhouettes by the facing ratio, and behind other
        // surfaces over one more depth slack, so strokes do not pop in and out.
        let facing = n.dot(to_eye);
        let px_size = anchor.depth / self.cam.focal_px();
        let slack = self.slack + px_size / facing.max(0.2);
        let behind = self
            .zbuf
            .at_point(anchor.pixel)
            .map_or(0.0, |z| anchor.depth - z);
        let hidden_fade = 1.0 - smoothstep(slack, 2.0 * slack, behind);
        if hidden_fade <= 0.0 {
            return Err(Cull::Hidden);
        }
        let facing_fade = if self.facing_fade > 0.0 {
            smoothstep(0.0, self.facing_fade, facing)
        } else {
            1.0
        };
        if facing_fade * hidden_fade < 1.0 / 512.0 {
            return Err(if facing_fade < hidden_fade {
                Cull::Backface
            } else {
                Cull::Hidden
            });
        }
        let dir = Quat::from_axis_angle(n, p.jitter) * surface_direction(self.goal, n);
        // The path bends by `bend` in total within the tangent plane.
        let k = self.points;
        let step = p.length / (k - 1) as f32;
        let mut pts = Vec::with_capacity(k);
        let mut q = pos - dir * (p.length * self.anchor);
        for i in 0..k {
            let pr = self.cam.project(q).ok_or(Cull::View)?;
            pts.push(StrokePoint {
                pos: pr.pixel,
                pressure: p.pressure,
                tilt: 0.0,
            });
            if i + 1 < k {
                let u = (i as f32 + 0.5) / (k - 1) as f32 - 0.5;
                q += Quat::from_axis_angle(n, p.bend * u) * dir * step;
            }
        }
        let flat_width = self.cam.pixels_at(p.width, anchor.depth);
        let width = if self.width_follows_surface {
            // The world-space width laid across the surface, perpendicular to the
            // stroke, projected; at least a fifth of the flat width, so that strokes
            // seen edge-on keep a trace while they fade.
            let across = n.cross(dir).normalize_or_zero() * (0.5 * p.width);
            match (
                self.cam.project(pos - across),
                self.cam.project(pos + across),
            ) {
                (Some(a), Some(b)) => a.pixel.distance(b.pixel).max(0.2 * flat_width),
                _ => flat_width,
            }
        } else {
            flat_width
        };
        let margin = width;
        let (w, h) = (self.cam.width as f32, self.cam.height as f32);
        let outside = pts.iter().all(|s| s.pos.x < -margin)
            || pts.iter().all(|s| s.pos.y < -margin)
            || pts.iter().all(|s| s.pos.x > w + margin)
            || pts.iter().all(|s| s.pos.y > h + margin);
        if outside || !width.is_finite() {
            return Err(Cull::View);
        }
        Ok(Stroke {
            id: stroke_id(self.object, p.index),
            points: pts,
            width,
            color: quantize(self.light(p.color, pos, n, to_eye)),
            opacity: facing_fade * hidden_fade,
            depth: anchor.depth,
            brush: self.brush,
            seed: p.seed,
        })
    }

    /// Ambient + Lambert + Blinn–Phong on the particle's base colour.
    fn light(&self, base: [f32; 3], pos: Vec3, n: Vec3, to_eye: Vec3) -> [f32; 3] {
        let mut diffuse = [self.ambient; 3];
        let mut spec = [0.0f32; 3];
        for l in self.lights {
            let (to_light, atten) = match l.kind {
                LightKind::Directional => (l.dir, 1.0),
                LightKind::Point => {
                    let d = l.pos - pos;
                    (d.normalize_or_zero(), 1.0 / d.length_squared().max(1e-6))
                }
            };
            let ndl = n.dot(to_light).max(0.0);
            let h = (to_light + to_eye).normalize_or_zero();
            let s = if ndl > 0.0 {
                n.dot(h).max(0.0).powf(self.spec.shininess)
            } else {
                0.0
            };
            for c in 0..3 {
                diffuse[c] += self.spec.diffuse * ndl * l.color[c] * atten;
                spec[c] += self.spec.specular * s * l.color[c] * atten;
            }
        }
        std::array::from_fn(|c| (base[c] * diffuse[c] + spec[c]).clamp(0.0, 1.0))
    }
}

/// Rounds a linear colour to the nearest 8-bit sRGB value, as a Painter script stores it,
/// so the raster path and the script path see exactly the same colour.
/// (Through [`crate::color::Srgb8`]: the same values as
/// `srgb8_to_linear(c.map(|v| linear_to_srgb8(v) as f32))`, without `powf`.)
pub fn quantize(c: [f32; 3]) -> [f32; 3] {
    let lut = crate::color::Srgb8::get();
    c.map(|v| lut.decode(lut.encode(v)))
}

/// Loads a scene file and prepares it (convenience for the CLI and tools).
pub fn load(path: &std::path::Path) -> Result<Renderer> {
    Renderer::new(Scene::load(path)?)
}

/// The frame's stroke stream, in painting order (convenience wrapper).
pub fn stroke_stream(renderer: &Renderer, frame: i64) -> Result<StrokeStream> {
    Ok(renderer.stroke_stream(frame, &RenderOptions::default())?.0)
}
