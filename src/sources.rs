//! Where a scene's geometry and camera come from at a frame: an OBJ, an OBJ sequence, or
//! a node of a glTF file.
//!
//! The scene file only names files; this module opens them. A glTF file is read once
//! per [`Sources`] (a cache keyed by path), so rendering a hundred frames parses it once
//! and evaluates it a hundred times. It owns one rule: scene frame N of a glTF object or
//! camera shows file time `first key + (N − frames.start) / frames.fps + time_offset`,
//! where `first key` is the selected animation's earliest key (0 without animation).
//!
//! It must not render, scatter or cull; it returns meshes and cameras, and errors that
//! name the object and the file.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use glam::Vec3;

use crate::camera::Camera;
use crate::mesh::gltf::{GltfAsset, GltfError, NodeKind, Projection};
use crate::mesh::{load_obj, Mesh, Texture};
use crate::scene::{LightSpec, ObjectSpec, Scene};

/// A cache of glTF files read so far.
#[derive(Default)]
pub struct Sources {
    assets: HashMap<PathBuf, Arc<GltfAsset>>,
}

impl Sources {
    /// The asset at `path`, read on first use.
    pub fn asset(&mut self, path: &Path) -> Result<Arc<GltfAsset>, GltfError> {
        if let Some(a) = self.assets.get(path) {
            return Ok(a.clone());
        }
        let a = Arc::new(GltfAsset::load(path)?);
        self.assets.insert(path.to_path_buf(), a.clone());
        Ok(a)
    }
}

/// A resolved glTF node with the animation it plays and the scene's clock.
#[derive(Clone, Debug)]
pub struct GltfNode {
    /// The file.
    pub asset: Arc<GltfAsset>,
    /// The node.
    pub node: usize,
    /// The animation played, if the file has one.
    pub animation: Option<usize>,
    /// `frames.start`.
    pub start: i64,
    /// `frames.fps`.
    pub fps: f32,
    /// Seconds added to the animation time.
    pub time_offset: f32,
}

impl GltfNode {
    /// Resolves `file` (relative to the scene), `node` and `animation` through `sources`.
    pub fn resolve(
        scene: &Scene,
        sources: &mut Sources,
        (file, node, animation, time_offset): (&str, Option<&str>, Option<&str>, f32),
        kind: NodeKind,
    ) -> Result<GltfNode, GltfError> {
        let asset = sources.asset(&scene.resolve(file))?;
        let node = asset.find_node(node, kind)?;
        let animation = asset.find_animation(animation)?;
        Ok(GltfNode {
            asset,
            node,
            animation,
            start: scene.file.frames.start,
            fps: scene.file.frames.fps,
            time_offset,
        })
    }

    /// The file time scene frame `frame` shows.
    pub fn time(&self, frame: i64) -> f32 {
        let first = self
            .animation
            .and_then(|a| self.asset.animations().get(a))
            .map_or(0.0, |a| a.start);
        let t = ((frame - self.start) as f64 / self.fps as f64) as f32 + self.time_offset;
        first + t
    }

    /// The node's mesh at scene frame `frame`, in world space.
    pub fn mesh(&self, frame: i64) -> Result<Mesh, GltfError> {
        self.asset
            .mesh_at(self.node, self.animation, self.time(frame))
    }
}

/// The glTF node of a `gltf` object, if it is one.
pub fn gltf_object(
    scene: &Scene,
    spec: &ObjectSpec,
    sources: &mut Sources,
) -> Result<Option<GltfNode>, String> {
    let Some(file) = &spec.gltf else {
        return Ok(None);
    };
    let keys = (
        file.as_str(),
        spec.node.as_deref(),
        spec.animation.as_deref(),
        spec.time_offset,
    );
    GltfNode::resolve(scene, sources, keys, NodeKind::Mesh)
        .map(Some)
        .map_err(|e| format!("object `{}`: {e}", spec.name))
}

/// Object `spec`'s mesh at `frame` (object space, before its `transform`), whatever its
/// source; the error names the object. OBJ textures go through `textures`.
pub fn object_mesh(
    scene: &Scene,
    spec: &ObjectSpec,
    frame: i64,
    with_materials: bool,
    textures: &mut HashMap<PathBuf, Arc<Texture>>,
    sources: &mut Sources,
) -> Result<Mesh, String> {
    match gltf_object(scene, spec, sources)? {
        Some(g) => g
            .mesh(frame)
            .map_err(|e| format!("object `{}`: {e}", spec.name)),
        None => load_obj(&mesh_path(scene, spec, frame), with_materials, textures)
            .map_err(|e| format!("object `{}`: {e}", spec.name)),
    }
}

/// The file object `spec` reads at `frame`: its OBJ, its sequence's file for the frame,
/// or its glTF file.
pub fn mesh_path(scene: &Scene, spec: &ObjectSpec, frame: i64) -> PathBuf {
    match (&spec.mesh, &spec.sequence, &spec.gltf) {
        (Some(m), _, _) => scene.resolve(m),
        (None, Some(p), _) => {
            scene.resolve(&crate::frames::expand_pattern(p, frame + spec.frame_offset))
        }
        (None, None, Some(g)) => scene.resolve(g),
        (None, None, None) => PathBuf::new(),
    }
}

/// A camera taken from a glTF file: its projection and its node.
#[derive(Clone, Debug)]
pub struct GltfCamera {
    /// The node and clock.
    pub node: GltfNode,
    /// The projection.
    pub projection: Projection,
}

/// The scene's camera at `frame` on its canvas: `gltf` (the camera [`GltfCamera::of_scene`]
/// found) when there is one, else the `[camera]` table's.
pub fn scene_camera(scene: &Scene, gltf: Option<&GltfCamera>, frame: i64) -> Camera {
    let f = &scene.file;
    if let Some(c) = gltf {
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

impl GltfCamera {
    /// The scene's `[camera] gltf = …`, if it has one.
    pub fn of_scene(scene: &Scene, sources: &mut Sources) -> Result<Option<GltfCamera>, String> {
        let c = &scene.file.camera;
        let Some(file) = &c.gltf else {
            return Ok(None);
        };
        let keys = (
            file.as_str(),
            c.node.as_deref(),
            c.animation.as_deref(),
            c.time_offset,
        );
        let at = |e: GltfError| format!("camera: {e}");
        let node = GltfNode::resolve(scene, sources, keys, NodeKind::Camera).map_err(at)?;
        let projection = node.asset.camera(node.node).map_err(at)?;
        Ok(Some(GltfCamera { node, projection }))
    }

    /// The camera at scene frame `frame` on a `width`×`height` canvas. The canvas sets the
    /// aspect ratio; the file's vertical field of view (or, orthographic, its view height
    /// `2 × ymag`) and near plane are kept.
    pub fn at(&self, frame: i64, width: u32, height: u32) -> Camera {
        let n = &self.node;
        let pose = n.asset.pose(n.animation, n.time(frame));
        let p = n.asset.camera_pose(n.node, &pose);
        let (fov, near) = match &self.projection {
            Projection::Perspective(c) => (c.yfov.to_degrees(), c.znear),
            Projection::Orthographic(c) => (40.0, c.znear),
        };
        let cam = Camera::look_at(
            p.eye,
            p.eye + p.forward,
            if p.up.is_finite() { p.up } else { Vec3::Y },
            fov,
            near,
            width,
            height,
        );
        match &self.projection {
            Projection::Orthographic(c) => cam.orthographic(2.0 * c.ymag),
            Projection::Perspective(_) => cam,
        }
    }
}

/// A `[[lights]]` entry taken from a glTF file: its light and its node.
#[derive(Clone, Debug)]
pub struct GltfLight {
    /// The node and clock.
    pub node: GltfNode,
    /// The light as the file gives it.
    pub light: crate::mesh::gltf::Light,
}

impl GltfLight {
    /// Every `[[lights]]` entry's glTF light (`None` for a light written in the scene).
    pub fn of_scene(
        scene: &Scene,
        sources: &mut Sources,
    ) -> Result<Vec<Option<GltfLight>>, String> {
        let f = &scene.file;
        let mut out = Vec::with_capacity(f.lights.len());
        for (i, l) in f.lights.iter().enumerate() {
            let Some(file) = &l.gltf else {
                out.push(None);
                continue;
            };
            let keys = (
                file.as_str(),
                l.node.as_deref(),
                l.animation.as_deref(),
                l.time_offset,
            );
            let at = |e: GltfError| format!("lights[{i}]: {e}");
            let node = GltfNode::resolve(scene, sources, keys, NodeKind::Light).map_err(at)?;
            let light = node
                .asset
                .light(node.node)
                .cloned()
                .ok_or_else(|| format!("lights[{i}]: nodes[{}] has no light", node.node))?;
            out.push(Some(GltfLight { node, light }));
        }
        Ok(out)
    }

    /// `spec` (the scene's entry) with this light's kind, colour, position and direction
    /// at scene frame `frame`. A spot light becomes a point light; the colour is the
    /// file's linear RGB as sRGB 0–255; `intensity` stays the scene's.
    pub fn at(&self, spec: &LightSpec, frame: i64) -> LightSpec {
        use crate::mesh::gltf::LightKind as FileKind;
        let n = &self.node;
        let pose = n.asset.pose(n.animation, n.time(frame));
        let (pos, dir) = n.asset.light_pose(n.node, &pose);
        LightSpec {
            kind: Some(match self.light.kind {
                FileKind::Directional => crate::scene::LightKind::Directional,
                FileKind::Point | FileKind::Spot { .. } => crate::scene::LightKind::Point,
            }),
            position: pos.to_array(),
            direction: dir.to_array(),
            color: self
                .light
                .color
                .map(|c| crate::color::linear_to_srgb(c.clamp(0.0, 1.0)) * 255.0),
            ..spec.clone()
        }
    }
}
