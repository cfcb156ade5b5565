//! Scale-free authoring: stroke sizes in pixels and stroke counts, resolved once.
//!
//! A scene can give an object's stroke `width` and `length` in screen pixels at the
//! reference resolution (`size_units = "pixels"`) and its density as a target instead of
//! strokes per scene unit²: `strokes` (about that many over the whole object) or
//! `coverage` (each pixel the object covers lies under about that many strokes). Then
//! the same scene paints the same picture whether the model was built in millimetres or
//! in kilometres.
//!
//! This module turns those targets into the scene-unit density and sizes the scatterer
//! uses, from the object's init-frame mesh seen through the init-frame camera. It runs
//! once per object, before particles exist, and never again: particle counts and sizes
//! must not change over a shot, so nothing here may look at any other frame. Objects
//! that give `density` and scene-unit sizes pass through unchanged, bit for bit.
//!
//! "Visible" here means a face whose normal points at the camera and whose projected
//! centroid lies inside the frame; occlusion (by the object itself or by others) is not
//! counted, so `coverage` is a slight overestimate of what shows on a folded surface.

use glam::Vec3;

use crate::camera::Camera;
use crate::mesh::Mesh;
use crate::scene::{Distribution, ObjectSpec, Scene, SizeUnits};

/// What the camera sees of a mesh on one frame, for resolving sizes and densities.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Footprint {
    /// Surface area of the whole mesh, scene units².
    pub area: f64,
    /// Surface area of its visible faces, scene units².
    pub visible_area: f64,
    /// Projected area of its visible faces, pixels.
    pub visible_pixels: f64,
    /// `Σ area × s` over the visible faces, where `s` is the pixels one scene unit spans
    /// face-on at the face's centroid ([`Camera::pixels_at`]).
    pub scale_area: f64,
    /// `Σ area × s²` over the visible faces.
    pub scale2_area: f64,
}

impl Footprint {
    /// The footprint of `mesh` (scene space) through `cam`.
    pub fn of(mesh: &Mesh, cam: &Camera) -> Footprint {
        let mut f = Footprint::default();
        let (w, h) = (cam.width as f32, cam.height as f32);
        for (t, tri) in mesh.triangles.iter().enumerate() {
            let area = mesh.area(t);
            if !(area > 0.0 && area.is_finite()) {
                continue;
            }
            f.area += area as f64;
            let [a, b, c] = tri.map(|i| mesh.positions[i as usize]);
            let centroid = (a + b + c) / 3.0;
            let shading = tri
                .iter()
                .filter_map(|&i| mesh.normals.get(i as usize))
                .fold(Vec3::ZERO, |s, n| s + *n);
            let mut n = (b - a).cross(c - a).normalize_or_zero();
            if n.dot(shading) < 0.0 {
                n = -n;
            }
            if n.dot(cam.eye - centroid) <= 0.0 {
                continue;
            }
            let (Some(pa), Some(pb), Some(pc), Some(pm)) = (
                cam.project(a),
                cam.project(b),
                cam.project(c),
                cam.project(centroid),
            ) else {
                continue;
            };
            if !(0.0..w).contains(&pm.pixel.x) || !(0.0..h).contains(&pm.pixel.y) {
                continue;
            }
            let (u, v) = (pb.pixel - pa.pixel, pc.pixel - pa.pixel);
            let pixels = 0.5 * (u.x * v.y - u.y * v.x).abs() as f64;
            let s = cam.pixels_at(1.0, pm.depth) as f64;
            f.visible_area += area as f64;
            f.visible_pixels += pixels;
            f.scale_area += area as f64 * s;
            f.scale2_area += area as f64 * s * s;
        }
        f
    }

    /// Pixels one scene unit spans on the visible surface, area-weighted; `None` when
    /// nothing is visible.
    pub fn pixels_per_unit(&self) -> Option<f64> {
        (self.visible_area > 0.0).then(|| self.scale_area / self.visible_area)
    }
}

/// An object's init-frame mesh (scene space) and camera, with its [`Footprint`] computed
/// on first use: one per object, shared by its paint layers.
pub struct InitView<'a> {
    mesh: &'a Mesh,
    cam: &'a Camera,
    foot: std::cell::OnceCell<Footprint>,
}

impl<'a> InitView<'a> {
    /// `mesh` seen through `cam`.
    pub fn new(mesh: &'a Mesh, cam: &'a Camera) -> InitView<'a> {
        InitView {
            mesh,
            cam,
            foot: std::cell::OnceCell::new(),
        }
    }

    /// The footprint, computed once.
    pub fn footprint(&self) -> &Footprint {
        self.foot.get_or_init(|| Footprint::of(self.mesh, self.cam))
    }
}

/// `spec` with its density and stroke sizes in scene units: pixel sizes (at the
/// reference resolution, `k` being the canvas's
/// [`crate::scene::CanvasSpec::resolution_scale`]) converted at the visible surface's
/// mean scale, and a `strokes` or `coverage` target turned into `density`. `width_scale`
/// is the object's brush's (the painted width is the stroke width times it), `view` the
/// object's init-frame mesh and camera. `frame`
/// names the init frame in errors. A spec that needs none of this is returned as it is.
pub fn resolve(
    spec: &ObjectSpec,
    view: &InitView,
    k: f32,
    width_scale: f32,
    frame: i64,
) -> Result<ObjectSpec, String> {
    let mut out = spec.clone();
    if spec.size_units == SizeUnits::Scene && spec.strokes.is_none() && spec.coverage.is_none() {
        return Ok(out);
    }
    let foot = view.footprint();
    let unseen = |what: &str| {
        format!(
            "object `{}`: {what} needs some of the object in view on its init frame ({frame}), and none of it faces the camera inside the frame",
            spec.name
        )
    };
    if spec.size_units == SizeUnits::Pixels {
        let s = foot
            .pixels_per_unit()
            .ok_or_else(|| unseen("size_units = \"pixels\""))?;
        let f = (k as f64 / s) as f32;
        out.width = scaled(&spec.width, f);
        out.length = scaled(&spec.length, f);
        out.size_units = SizeUnits::Scene;
    }
    if let Some(n) = spec.strokes {
        if !(foot.area > 0.0) {
            return Err(format!(
                "object `{}`: strokes = {n} but its mesh has no surface area",
                spec.name
            ));
        }
        out.density = Some((n as f64 / foot.area) as f32);
    } else if let Some(c) = spec.coverage {
        if !(foot.visible_pixels > 0.0 && foot.scale2_area > 0.0) {
            return Err(unseen("coverage"));
        }
        // A stroke of width w and length l (scene units) at a face whose scale is s
        // pixels a unit covers about (w·ws·s) × (l + w·ws)·s pixels; d strokes a unit²
        // over the visible faces then cover Σ d·area·s²·w·ws·(l + w·ws) pixel-strokes.
        let (w, l) = (
            out.width.mean.max(0.0) as f64 * width_scale as f64,
            out.length.mean.max(0.0) as f64,
        );
        let per_stroke = w * (l + w);
        if !(per_stroke > 0.0) {
            return Err(format!(
                "object `{}`: coverage = {c} needs a stroke width above 0",
                spec.name
            ));
        }
        out.density =
            Some((c as f64 * foot.visible_pixels / (per_stroke * foot.scale2_area)) as f32);
    }
    out.strokes = None;
    out.coverage = None;
    Ok(out)
}

/// [`resolve`] for object (or paint layer) `spec` of `scene`, seen in `view`: the
/// scene's resolution scale, and the
/// width scale of the object's brush preset (1 if it is unknown; preflight reports it).
pub fn resolve_in_scene(
    scene: &Scene,
    spec: &ObjectSpec,
    view: &InitView,
) -> Result<ObjectSpec, String> {
    let width_scale = scene
        .presets
        .get(&spec.brush)
        .map_or(1.0, |p| p.params.width_scale);
    resolve(
        spec,
        view,
        scene.file.canvas.resolution_scale(),
        width_scale,
        spec.init_frame(scene.file.frames.start),
    )
}

/// `d` with every size multiplied by `f` (its mean, spread and limits).
fn scaled(d: &Distribution, f: f32) -> Distribution {
    Distribution {
        mean: d.mean * f,
        std: d.std * f,
        min: d.min * f,
        max: d.max * f,
    }
}
