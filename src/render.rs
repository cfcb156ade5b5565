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
use crate::canvas::{Canvas, CanvasConfig, Plate, PlateImage};
use crate::color::srgb8_to_linear;
use crate::error::{Error, Result};
use crate::mesh::{check_topology, load_obj, Adjacency, Mesh, Texture};
use crate::particles::{emissive_materials, layer_key, scatter_layer, LayerMaps, Particle};
use crate::scene::{layer_tag, BackgroundPaint, ObjectSpec, PaintLayer, Scene};
use crate::sources::{gltf_object, scene_camera, GltfCamera, GltfLight, GltfNode, Sources};
use crate::stream::StrokeStream;
use crate::strokes::{
    background_strokes, id_layer, id_object, motion_field, sort_in_passes, Cull, Lighting, Stroke,
    StrokeContext,
};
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
    /// Culled outside their layer's light thresholds (past the fade band).
    pub culled_layer: usize,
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
    /// Keep each pixel's stroke id while painting ([`Canvas::stroke`], `--passes id`).
    /// Default: `false`.
    pub ids: bool,
}

struct ObjectState {
    spec: ObjectSpec,
    /// The glTF node of a `gltf` object.
    gltf: Option<GltfNode>,
    /// The init-frame mesh in object space (topology reference).
    reference: Arc<Mesh>,
    /// The paint layers (one, the object itself, for an object without layers).
    layers: Vec<LayerState>,
    /// Face adjacency of the init frame's topology, for `follow_surface`.
    adjacency: Option<Arc<Adjacency>>,
    /// Per material, whether it emits (`emission`).
    emissive: Vec<bool>,
}

/// One paint layer of an object, scattered.
struct LayerState {
    /// The resolved settings ([`ObjectSpec::paint_layers`]).
    paint: PaintLayer,
    /// Stroke-id tag: [`layer_tag`] of its name, 0 for the implicit layer.
    tag: u16,
    /// Its reference maps.
    maps: LayerMaps,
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
    /// Each `[[lights]]` entry's glTF light, if it has `gltf = …`.
    gltf_lights: Vec<Option<GltfLight>>,
    /// The compositor, with the canvas memory handed back by [`Renderer::recycle`].
    compositor: std::sync::Mutex<crate::composite::Compositor>,
    /// The `[background]` plate under the paint.
    plate: Option<Arc<Plate>>,
    /// `[background.paint]` and its brush in the brush table.
    background: Option<(BackgroundPaint, usize)>,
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
        let mut maps = HashMap::new();
        let mut sources = Sources::default();
        let mut brushes: Vec<BrushPreset> = Vec::new();
        let mut objects = Vec::new();
        let (mut lo, mut hi) = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
        let start = scene.file.frames.start;
        let gltf_camera = GltfCamera::of_scene(&scene, &mut sources).map_err(Error::Invalid)?;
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
            let cam = scene_camera(&scene, gltf_camera.as_ref(), init);
            let view = crate::sizing::InitView::new(&world, &cam);
            let okey = format!("objects[{}] ({})", objects.len(), spec.name);
            let mut layers = Vec::new();
            for mut paint in spec.paint_layers() {
                let key = paint.key(&okey, spec);
                paint.spec =
                    crate::sizing::resolve_in_scene(&scene, &paint.spec, &view).map_err(|e| {
                        match &paint.name {
                            None => Error::Invalid(e),
                            Some(_) => Error::Invalid(format!("{key}: {e}")),
                        }
                    })?;
                let maps =
                    LayerMaps::load(&key, &paint.maps, paint.fade, &world, &scene.dir, &mut maps)
                        .map_err(Error::Invalid)?;
                report(match &paint.name {
                    None => format!("object `{}`: scattering particles", spec.name),
                    Some(_) => format!("{key}: scattering particles"),
                });
                let seed_key = layer_key(&spec.name, paint.name.as_deref());
                let particles =
                    scatter_layer(&world, &paint.spec, seed_key, &maps, scene.file.seed).map_err(
                        |e| match &paint.name {
                            None => Error::Invalid(e),
                            Some(_) => Error::Invalid(format!("{key}: {e}")),
                        },
                    )?;
                let preset = scene.presets.get(&paint.spec.brush)?.clone();
                let brush = match brushes.iter().position(|b| b.name == preset.name) {
                    Some(i) => i,
                    None => {
                        brushes.push(preset);
                        brushes.len() - 1
                    }
                };
                layers.push(LayerState {
                    tag: paint.name.as_deref().map_or(0, layer_tag),
                    paint,
                    maps,
                    particles,
                    brush,
                });
            }
            let adjacency = spec
                .follow_surface
                .is_some()
                .then(|| Arc::new(Adjacency::new(&mesh)));
            let emissive = emissive_materials(&mesh, spec);
            objects.push(ObjectState {
                spec: spec.clone(),
                gltf,
                reference: mesh,
                layers,
                adjacency,
                emissive,
            });
        }
        let scene_diagonal = (hi - lo).length().max(1e-6);
        let gltf_lights = GltfLight::of_scene(&scene, &mut sources).map_err(Error::Invalid)?;
        let (plate, background) = background_state(&scene, &mut brushes)?;
        Ok(Renderer {
            scene,
            objects,
            brushes,
            scene_diagonal,
            gltf_camera,
            gltf_lights,
            compositor: Default::default(),
            plate,
            background,
        })
    }

    /// The scene's lights on `frame`, with those from glTF files placed for the frame.
    pub fn lights(&self, frame: i64) -> Vec<crate::scene::LightSpec> {
        let file = &self.scene.file;
        file.lights
            .iter()
            .zip(&self.gltf_lights)
            .map(|(l, g)| g.as_ref().map_or_else(|| l.clone(), |g| g.at(l, frame)))
            .collect()
    }

    /// The particles of object `i` (scene order): its first layer's, which for an object
    /// without layers are all of them.
    pub fn particles(&self, i: usize) -> &[Particle] {
        &self.objects[i].layers[0].particles
    }

    /// The particles of layer `name` of object `i`, if it has that layer.
    pub fn layer_particles(&self, i: usize, name: &str) -> Option<&[Particle]> {
        self.objects[i]
            .layers
            .iter()
            .find(|l| l.paint.name.as_deref() == Some(name))
            .map(|l| l.particles.as_slice())
    }

    /// The painting pass (layer `order`) of stroke `id`: 0 for an object without layers.
    pub fn pass_of(&self, id: crate::strokes::StrokeId) -> i64 {
        let tag = id_layer(id);
        if tag == 0 {
            return 0;
        }
        self.objects
            .get(id_object(id) as usize)
            .and_then(|o| o.layers.iter().find(|l| l.tag == tag))
            .map_or(0, |l| l.paint.order)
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
        scene_camera(&self.scene, self.gltf_camera.as_ref(), frame)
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
        sort_in_passes(
            &mut strokes,
            |s| self.pass_of(s.id),
            file.render.order_tolerance * self.scene_diagonal,
        );
        if let (Some((paint, brush)), Some(plate)) = (&self.background, &self.plate) {
            // The plane at infinity is painted first, under every object's strokes.
            let mut all = background_strokes(
                paint,
                plate,
                file.seed,
                (cam.width, cam.height),
                file.render.stroke_points.clamp(2, 64) as usize,
                *brush,
            );
            all.append(&mut strokes);
            strokes = all;
        }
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
                stroke_ids: opts.ids,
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
        let lighting = Lighting::new(&self.lights(frame), file.render.ambient);
        let mut strokes = Vec::new();
        for (oi, (o, mesh)) in self.objects.iter().zip(meshes).enumerate() {
            for l in &o.layers {
                self.build_layer(
                    frame,
                    opts,
                    oi,
                    l,
                    mesh,
                    (cam, zbuf, &lighting),
                    &mut strokes,
                    stats,
                )?;
            }
        }
        Ok(strokes)
    }

    /// Layer `l` of object `oi`'s strokes on `frame`, appended to `strokes`.
    #[allow(clippy::too_many_arguments)]
    fn build_layer(
        &self,
        frame: i64,
        opts: &RenderOptions,
        oi: usize,
        l: &LayerState,
        mesh: &Mesh,
        (cam, zbuf, lighting): (&Camera, &DepthBuffer, &Lighting),
        strokes: &mut Vec<Stroke>,
        stats: &mut FrameStats,
    ) -> Result<()> {
        let file = &self.scene.file;
        let spec = &l.paint.spec;
        let o = &self.objects[oi];
        {
            let ctx = StrokeContext {
                cam,
                zbuf,
                mesh,
                spec,
                lighting,
                slack: file.render.depth_tolerance * self.scene_diagonal,
                points: file.render.stroke_points.clamp(2, 64) as usize,
                anchor: file.render.stroke_anchor,
                facing_fade: file.render.facing_fade,
                width_follows_surface: file.render.width_follows_surface,
                goal: spec
                    .matrix(frame)
                    .transform_vector3(Vec3::from(spec.orientation.goal)),
                object: oi as u32,
                brush: l.brush,
                layer: l.tag,
                light: l.paint.light,
                fade: l.paint.fade,
                follow: spec.follow_surface.as_ref().zip(o.adjacency.as_deref()),
                emissive: &o.emissive,
            };
            let reseeded;
            let particles = if opts.baseline == Baseline::Reseed {
                let seed =
                    crate::particles::mix64(file.seed ^ crate::particles::mix64(frame as u64));
                let key = layer_key(&spec.name, l.paint.name.as_deref());
                reseeded = scatter_layer(mesh, spec, key, &l.maps, seed).map_err(Error::Invalid)?;
                &reseeded
            } else {
                &l.particles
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
                    Err(Cull::Layer) => stats.culled_layer += 1,
                }
            }
        }
        Ok(())
    }

    /// The frame's brush table: the objects' presets, each with its model replaced by
    /// `opts.brush_model` when that is set.
    fn brush_table(&self, opts: &RenderOptions) -> Result<Vec<BrushPreset>> {
        let mut brushes = self.brushes.clone();
        let k = self.scene.file.canvas.resolution_scale();
        for b in &mut brushes {
            b.params = b.params.at_resolution(k);
        }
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

    /// The canvas settings from the scene (no mattes, no stroke ids), the grain scaled
    /// to the canvas's resolution ([`crate::scene::CanvasSpec::resolution_scale`]).
    pub fn canvas_config(&self) -> CanvasConfig {
        let spec = &self.scene.file.canvas;
        let mut grain = spec.grain;
        grain.scale *= spec.resolution_scale();
        CanvasConfig {
            ground: srgb8_to_linear(spec.ground),
            grain,
            plate: self.plate.clone(),
            ..CanvasConfig::default()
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
    /// [`RenderOptions::ids`] and [`RenderOptions::mattes`] for what they need); clears
    /// it when none is asked for.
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
            if canvas.stroke.dim() != canvas.depth.dim() {
                return Err(Error::Invalid(
                    "the id passes need a canvas painted with RenderOptions::ids".into(),
                ));
            }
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

/// The scene's `[background]`: the plate (image decoded to linear RGB, gradient) and
/// the painted background's settings with its brush, added to `brushes` if new.
#[allow(clippy::type_complexity)]
fn background_state(
    scene: &Scene,
    brushes: &mut Vec<BrushPreset>,
) -> Result<(Option<Arc<Plate>>, Option<(BackgroundPaint, usize)>)> {
    let Some(bg) = &scene.file.background else {
        return Ok((None, None));
    };
    let image = match &bg.plate {
        Some(p) => {
            let path = scene.resolve(p);
            let img = image::open(&path)
                .map_err(|e| {
                    Error::Invalid(format!(
                        "background.plate: cannot read {}: {e}",
                        path.display()
                    ))
                })?
                .to_rgb8();
            let lut: Vec<f32> = (0..256)
                .map(|c| crate::color::srgb_to_linear(c as f32 / 255.0))
                .collect();
            Some(PlateImage {
                width: img.width(),
                height: img.height(),
                rgb: img.pixels().map(|p| p.0.map(|c| lut[c as usize])).collect(),
                fit: bg.fit,
            })
        }
        None => None,
    };
    let plate = Plate {
        image,
        gradient: bg
            .gradient()
            .map(|(t, b)| (srgb8_to_linear(t), srgb8_to_linear(b))),
        ground: srgb8_to_linear(scene.file.canvas.ground),
    };
    let paint = match &bg.paint {
        Some(p) => {
            let preset = scene.presets.get(&p.brush)?.clone();
            let i = match brushes.iter().position(|b| b.name == preset.name) {
                Some(i) => i,
                None => {
                    brushes.push(preset);
                    brushes.len() - 1
                }
            };
            Some((p.clone(), i))
        }
        None => None,
    };
    Ok((Some(Arc::new(plate)), paint))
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
