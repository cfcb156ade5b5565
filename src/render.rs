//! One frame, end to end.
//!
//! [`Renderer::new`] reads a scene's init-frame meshes and scatters each object's
//! particles once. [`Renderer::stroke_stream`] then turns any frame into its stroke stream:
//! it loads that frame's meshes, renders their depth buffer, has [`crate::strokes`] light,
//! orient, project and cull each particle (outside the view, facing away or hidden), and
//! sorts the rest far to near. [`Renderer::render`] paints the stream into a canvas.
//! This module sequences those stages and keeps the counts and timings; how a stroke is
//! built is [`crate::strokes`]'s business.
//!
//! A frame's result depends only on the scene, its seed and the frame number: no state is
//! carried from frame to frame, so frames can be rendered alone, in any order, on any
//! machine (a render farm shards by frame).

use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::Arc;
use std::time::Instant;

use glam::Vec3;
use rayon::prelude::*;

use crate::brush::BrushPreset;
use crate::camera::Camera;
use crate::canvas::{Canvas, CanvasConfig};
use crate::color::srgb8_to_linear;
use crate::error::{Error, Result};
use crate::mesh::{check_topology, load_obj, Mesh, Texture};
use crate::particles::{scatter, Particle};
use crate::scene::{ObjectSpec, Scene};
use crate::sources::{gltf_object, GltfCamera, GltfNode, Sources};
use crate::stream::StrokeStream;
use crate::strokes::{motion_field, sort_in_layers, Cull, Lighting, Stroke, StrokeContext};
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
    /// Keep a matte per object while painting ([`Canvas::mattes`], `--passes mattes`).
    /// Default: `false`.
    pub mattes: bool,
}

struct ObjectState {
    spec: ObjectSpec,
    /// The glTF node of a `gltf` object.
    gltf: Option<GltfNode>,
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
    brushes: Vec<BrushPreset>,
    scene_diagonal: f32,
    /// The camera of `[camera] gltf = …`.
    gltf_camera: Option<GltfCamera>,
    /// The compositor, with the canvas memory handed back by [`Renderer::recycle`].
    compositor: std::sync::Mutex<crate::composite::Compositor>,
}

impl Renderer {
    /// Loads every object's init-frame mesh and scatters its particles.
    pub fn new(scene: Scene) -> Result<Renderer> {
        Renderer::new_reporting(scene, &|_| {})
    }

    /// [`Renderer::new`], telling `report` what it is doing (each object's mesh and
    /// scattering), for progress on a long job.
    pub fn new_reporting(scene: Scene, report: &dyn Fn(String)) -> Result<Renderer> {
        let mut cache = HashMap::new();
        let mut sources = Sources::default();
        let mut brushes: Vec<BrushPreset> = Vec::new();
        let mut objects = Vec::new();
        let (mut lo, mut hi) = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
        let start = scene.file.frames.start;
        for spec in &scene.file.objects {
            let init = spec.init_frame(start);
            report(format!("object `{}`: reading its mesh", spec.name));
            let gltf = gltf_object(&scene, spec, &mut sources).map_err(Error::Invalid)?;
            let mesh = Arc::new(match &gltf {
                Some(g) => g
                    .mesh(init)
                    .map_err(|e| Error::Invalid(format!("object `{}`: {e}", spec.name)))?,
                None => load_obj(&mesh_path(&scene, spec, init), true, &mut cache)
                    .map_err(|e| Error::Invalid(format!("object `{}`: {e}", spec.name)))?,
            });
            let world = mesh.transformed(&spec.matrix(init));
            let (a, b) = world.bounds();
            lo = lo.min(a);
            hi = hi.max(b);
            report(format!("object `{}`: scattering particles", spec.name));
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
                gltf,
                reference: mesh,
                particles,
                brush,
            });
        }
        let scene_diagonal = (hi - lo).length().max(1e-6);
        let gltf_camera = GltfCamera::of_scene(&scene, &mut sources).map_err(Error::Invalid)?;
        Ok(Renderer {
            scene,
            objects,
            brushes,
            scene_diagonal,
            gltf_camera,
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
        let local = if let (Some(g), true) = (&o.gltf, frame != init) {
            let m = g.mesh(frame).map_err(|e| {
                Error::Invalid(format!("object `{}`, frame {frame}: {e}", o.spec.name))
            })?;
            check_topology(&o.spec.name, frame, &o.reference, &m)
                .map_err(|e| Error::Invalid(e.to_string()))?;
            m
        } else if o.spec.sequence.is_some() && frame != init {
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
        self.validate_frames_reporting(frames, &|_| {})
    }

    /// [`Renderer::validate_frames`], telling `report` which mesh it checks.
    pub fn validate_frames_reporting(
        &self,
        frames: &[i64],
        report: &dyn Fn(String),
    ) -> Vec<String> {
        let mut errs = Vec::new();
        let mut cache = HashMap::new();
        for (i, o) in self.objects.iter().enumerate() {
            if o.spec.sequence.is_none() && o.gltf.is_none() {
                continue;
            }
            for (k, &f) in frames.iter().enumerate() {
                report(format!(
                    "object `{}`: checking the mesh of frame {f} ({} of {})",
                    o.spec.name,
                    k + 1,
                    frames.len()
                ));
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
        if let Some(c) = &self.gltf_camera {
            return c.at(frame, f.canvas.width, f.canvas.height);
        }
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
        let mut strokes = self.build_strokes(frame, opts, cam, &meshes, &zbuf, &mut stats)?;
        let file = &self.scene.file;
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

        let brushes = self.brush_table(opts)?;
        let stream = StrokeStream {
            frame,
            width: cam.width,
            height: cam.height,
            seed: file.seed,
            canvas: CanvasConfig {
                mattes: if opts.mattes { self.objects.len() } else { 0 },
                ..self.canvas_config()
            },
            brushes,
            strokes,
        };
        Ok((stream, stats))
    }

    /// Every object's strokes on `frame`, in scene and particle order (not yet sorted),
    /// counting the particles considered and culled into `stats`.
    fn build_strokes(
        &self,
        frame: i64,
        opts: &RenderOptions,
        cam: &Camera,
        meshes: &[Mesh],
        zbuf: &DepthBuffer,
        stats: &mut FrameStats,
    ) -> Result<Vec<Stroke>> {
        let file = &self.scene.file;
        let lighting = Lighting::new(&file.lights, file.render.ambient);
        let mut strokes = Vec::new();
        for (oi, (o, mesh)) in self.objects.iter().zip(meshes).enumerate() {
            let ctx = StrokeContext {
                cam,
                zbuf,
                mesh,
                spec: &o.spec,
                lighting: &lighting,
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
        Ok(strokes)
    }

    /// The frame's brush table: the objects' presets, each with its model replaced by
    /// `opts.brush_model` when that is set.
    fn brush_table(&self, opts: &RenderOptions) -> Result<Vec<BrushPreset>> {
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
        Ok(brushes)
    }

    /// The canvas settings from the scene (no mattes).
    pub fn canvas_config(&self) -> CanvasConfig {
        CanvasConfig {
            ground: srgb8_to_linear(self.scene.file.canvas.ground),
            grain: self.scene.file.canvas.grain,
            mattes: 0,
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

    /// The scene's object names in scene order: object id `k + 1` is name `k`.
    pub fn object_names(&self) -> Vec<String> {
        self.objects.iter().map(|o| o.spec.name.clone()).collect()
    }

    /// Fills `out` with the object passes `opts` asks for ([`OutputOptions::ids`],
    /// [`OutputOptions::mattes`]) from `canvas`, painted by [`Renderer::render`] (with
    /// [`RenderOptions::mattes`] for the mattes); clears it when none is asked for.
    ///
    /// [`OutputOptions::ids`]: crate::output::OutputOptions::ids
    /// [`OutputOptions::mattes`]: crate::output::OutputOptions::mattes
    pub fn object_passes(
        &self,
        canvas: &Canvas,
        opts: &crate::output::OutputOptions,
        out: &mut crate::output::ObjectPasses,
    ) -> Result<()> {
        out.clear();
        if opts.ids {
            out.set_ids(canvas)?;
        }
        if opts.mattes {
            out.set_mattes(canvas)?;
        }
        if out.any() {
            out.names = self.object_names();
        }
        Ok(())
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
        Ok(motion_field(&zbuf, &next, &self.camera(frame + 1)))
    }
}

pub use crate::sources::mesh_path;

/// Loads a scene file and prepares it (convenience for the CLI and tools).
pub fn load(path: &std::path::Path) -> Result<Renderer> {
    Renderer::new(Scene::load(path)?)
}

/// The frame's stroke stream, in painting order (convenience wrapper).
pub fn stroke_stream(renderer: &Renderer, frame: i64) -> Result<StrokeStream> {
    Ok(renderer.stroke_stream(frame, &RenderOptions::default())?.0)
}
