//! glTF 2.0 input: a node's mesh, in world space, at any time of an animation.
//!
//! A [`GltfAsset`] is a `.gltf` or `.glb` file read once: its nodes, meshes, skins,
//! animations, materials, cameras and lights, every accessor checked and every value
//! read into plain arrays. Evaluating a frame is then arithmetic on those arrays, with no
//! file access: sample the animation ([`anim`]), compose the node hierarchy ([`pose`]),
//! blend morph targets (`morph`) and skin (`skin`). The result is the crate's
//! ordinary [`Mesh`], so particles, strokes and everything after them cannot tell a glTF
//! object from an OBJ. Its vertices and triangles come in the same order on every frame,
//! so particles keep their (face, barycentric) through skinning and morphing.
//!
//! Times are the file's seconds. Which file time a scene frame shows is the scene's rule
//! (see `docs/scene.md`), not this module's. Problems are [`GltfError`]s naming the file
//! and the JSON path; nothing here panics on bad input.

mod access;
pub mod anim;
pub mod camera;
mod error;
mod geometry;
pub mod lights;
mod load;
mod morph;
pub mod pose;
mod skin;

pub use camera::{CameraPose, Orthographic, Perspective, Projection};
pub use error::GltfError;
pub use lights::{Light, LightKind};

use std::path::{Path, PathBuf};

use glam::Vec3;

use super::{Material, Mesh};
use anim::Animation;
use geometry::MeshData;
use pose::{NodeData, Pose};
use skin::SkinData;

/// A glTF file, read and checked, ready to evaluate at any time.
#[derive(Debug)]
pub struct GltfAsset {
    /// The file.
    pub path: PathBuf,
    file: String,
    nodes: Vec<NodeData>,
    order: Vec<usize>,
    meshes: Vec<MeshData>,
    skins: Vec<SkinData>,
    animations: Vec<Animation>,
    materials: Vec<Material>,
    /// Each camera, or its error (`true` when the error is `Unsupported`).
    cameras: Vec<Result<Projection, (bool, String)>>,
    /// Each camera's name, if it has one.
    camera_names: Vec<Option<String>>,
    lights: Vec<Light>,
}

/// What a looked-up node must carry.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NodeKind {
    /// A mesh.
    Mesh,
    /// A camera.
    Camera,
    /// A `KHR_lights_punctual` light.
    Light,
}

impl GltfAsset {
    /// Reads `path` (`.gltf` or `.glb`) with its buffers and base-colour images.
    ///
    /// Every check impasto knows the `gltf` crate to need is made before the crate reads
    /// a value. As a last guard, a panic inside the crate on a file those checks did not
    /// foresee is caught and returned as [`GltfError::Invalid`].
    pub fn load(path: &Path) -> Result<GltfAsset, GltfError> {
        std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            GltfAsset::load_checked(path)
        }))
        .unwrap_or_else(|p| {
            let why = p
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| p.downcast_ref::<String>().cloned())
                .unwrap_or_default();
            Err(GltfError::Invalid(format!(
                "{}: the glTF reader failed on this file ({why}); the file is not valid glTF 2.0",
                load::name(path)
            )))
        })
    }

    fn load_checked(path: &Path) -> Result<GltfAsset, GltfError> {
        let file = load::name(path);
        let l = load::read(path)?;
        let materials = load::materials(path, &l)?;
        let default_material = (materials.len() - 1) as u32;
        let meshes = l
            .doc
            .meshes()
            .map(|m| geometry::read_mesh(&file, &m, &l.buffers, default_material))
            .collect::<Result<Vec<_>, _>>()?;
        let skins = skin::read_skins(&file, &l.doc, &l.buffers)?;
        let animations = anim::read_all(&file, &l.doc, &l.buffers)?;
        let (nodes, order) = pose::read_nodes(&file, &l.doc)?;
        let cameras = (0..l.doc.cameras().len())
            .map(|i| {
                camera::read(&file, &l.doc, i)
                    .map_err(|e| (matches!(e, GltfError::Unsupported(_)), e.to_string()))
            })
            .collect();
        let camera_names = l
            .doc
            .cameras()
            .map(|c| c.name().map(String::from))
            .collect();
        let asset = GltfAsset {
            path: path.to_path_buf(),
            file,
            nodes,
            order,
            meshes,
            skins,
            animations,
            materials,
            cameras,
            camera_names,
            lights: lights::read_all(&l.doc),
        };
        asset.check_nodes()?;
        Ok(asset)
    }

    /// Checks what only nodes tie together: skins against their meshes' joints, weight
    /// channels against their meshes' targets.
    fn check_nodes(&self) -> Result<(), GltfError> {
        let file = &self.file;
        for (i, n) in self.nodes.iter().enumerate() {
            let (Some(m), Some(s)) = (n.mesh, n.skin) else {
                continue;
            };
            let md = &self.meshes[m];
            let joints = self.skins[s].joints.len();
            let (Some(j), Some(_)) = (&md.joints, &md.weights) else {
                return Err(GltfError::Invalid(format!(
                    "{file}: nodes[{i}]: has skins[{s}], but a primitive of meshes[{m}] has no JOINTS_0 and WEIGHTS_0"
                )));
            };
            if let Some(v) = j
                .iter()
                .position(|j| j.iter().any(|&k| k as usize >= joints))
            {
                return Err(GltfError::Invalid(format!(
                    "{file}: meshes[{m}]: vertex {v} names joint {:?}, but skins[{s}] has {joints} joints",
                    j[v]
                )));
            }
        }
        for (a, anim) in self.animations.iter().enumerate() {
            for (c, ch) in anim.channels.iter().enumerate() {
                if ch.path != anim::Path::Weights {
                    continue;
                }
                let targets = self.nodes[ch.node]
                    .mesh
                    .map_or(0, |m| self.meshes[m].targets.len());
                if ch.width != targets {
                    return Err(GltfError::Invalid(format!(
                        "{file}: animations[{a}].channels[{c}]: animates {} morph weights, but nodes[{}] has {targets} morph targets",
                        ch.width, ch.node
                    )));
                }
            }
        }
        Ok(())
    }

    /// The animations, in file order.
    pub fn animations(&self) -> &[Animation] {
        &self.animations
    }

    /// The lights, in file order.
    pub fn lights(&self) -> &[Light] {
        &self.lights
    }

    /// Node `i`'s name, or `nodes[i]`.
    pub fn node_name(&self, i: usize) -> String {
        self.nodes
            .get(i)
            .and_then(|n| n.name.clone())
            .unwrap_or_else(|| format!("nodes[{i}]"))
    }

    /// Nodes carrying `kind`, in file order.
    pub fn nodes_with(&self, kind: NodeKind) -> Vec<usize> {
        (0..self.nodes.len())
            .filter(|&i| match kind {
                NodeKind::Mesh => self.nodes[i].mesh.is_some(),
                NodeKind::Camera => self.nodes[i].camera.is_some(),
                NodeKind::Light => self.nodes[i].light.is_some_and(|l| l < self.lights.len()),
            })
            .collect()
    }

    /// Nodes carrying a `KHR_lights_punctual` light, with the light's index.
    pub fn light_nodes(&self) -> Vec<(usize, usize)> {
        (0..self.nodes.len())
            .filter_map(|i| self.nodes[i].light.map(|l| (i, l)))
            .filter(|&(_, l)| l < self.lights.len())
            .collect()
    }

    /// The node called `name` (or written `nodes[i]`) that carries `kind`; without a
    /// name, the only such node. A camera node may also be named by its camera's name
    /// (or `cameras[i]`): the first node carrying that camera. The error lists the
    /// candidates.
    pub fn find_node(&self, name: Option<&str>, kind: NodeKind) -> Result<usize, GltfError> {
        let cands = self.nodes_with(kind);
        let what = match kind {
            NodeKind::Mesh => "mesh",
            NodeKind::Camera => "camera",
            NodeKind::Light => "light",
        };
        let list = || {
            if cands.is_empty() {
                format!("the file has no {what} nodes")
            } else {
                format!(
                    "its {what} nodes are: {}",
                    cands
                        .iter()
                        .map(|&i| self.candidate_label(i, kind))
                        .collect::<Vec<_>>()
                        .join(", ")
                )
            }
        };
        let file = &self.file;
        let Some(name) = name else {
            return match cands.as_slice() {
                [one] => Ok(*one),
                _ => Err(GltfError::Invalid(format!(
                    "{file}: name the node to use (`node = \"…\"`); {}",
                    list()
                ))),
            };
        };
        let by_index = name
            .strip_prefix("nodes[")
            .and_then(|s| s.strip_suffix(']'))
            .and_then(|s| s.parse::<usize>().ok());
        let found = self
            .nodes
            .iter()
            .position(|n| n.name.as_deref() == Some(name))
            .or(by_index.filter(|&i| i < self.nodes.len()));
        let by_camera = || {
            let cam_index = name
                .strip_prefix("cameras[")
                .and_then(|s| s.strip_suffix(']'))
                .and_then(|s| s.parse::<usize>().ok());
            let cam = self
                .camera_names
                .iter()
                .position(|n| n.as_deref() == Some(name))
                .or(cam_index.filter(|&i| i < self.camera_names.len()))?;
            cands
                .iter()
                .copied()
                .find(|&i| self.nodes[i].camera == Some(cam))
        };
        let found = match (found, kind) {
            (Some(i), NodeKind::Camera) if !cands.contains(&i) => by_camera().or(Some(i)),
            (None, NodeKind::Camera) => by_camera(),
            (f, _) => f,
        };
        match found {
            Some(i) if cands.contains(&i) => Ok(i),
            Some(i) => Err(GltfError::Invalid(format!(
                "{file}: nodes[{i}] ({}) has no {what}; {}",
                self.nodes[i].label(i),
                list()
            ))),
            None => Err(GltfError::Invalid(format!(
                "{file}: no {} is named `{name}`; {}",
                match kind {
                    NodeKind::Mesh | NodeKind::Light => "node",
                    NodeKind::Camera => "node or camera",
                },
                list()
            ))),
        }
    }

    /// How [`GltfAsset::find_node`] lists candidate `i`: its label, and for a camera
    /// node its camera's index, name and projection.
    fn candidate_label(&self, i: usize, kind: NodeKind) -> String {
        let label = self.nodes[i].label(i);
        let Some(c) = self.nodes[i].camera.filter(|_| kind == NodeKind::Camera) else {
            return label;
        };
        let name = self
            .camera_names
            .get(c)
            .cloned()
            .flatten()
            .map_or(String::new(), |n| format!(" `{n}`"));
        let proj = match self.cameras.get(c) {
            Some(Ok(p)) => p.kind(),
            Some(Err((true, _))) => "not supported",
            _ => "invalid",
        };
        format!("{label} (cameras[{c}]{name}, {proj})")
    }

    /// The animation called `which` (a name or an index); without one, the first
    /// animation, or `None` if the file has none.
    pub fn find_animation(&self, which: Option<&str>) -> Result<Option<usize>, GltfError> {
        let Some(w) = which else {
            return Ok((!self.animations.is_empty()).then_some(0));
        };
        let found = self.animations.iter().position(|a| a.name == w).or(w
            .parse::<usize>()
            .ok()
            .filter(|&i| i < self.animations.len()));
        found.map(Some).ok_or_else(|| {
            GltfError::Invalid(format!(
                "{}: no animation `{w}`; {}",
                self.file,
                if self.animations.is_empty() {
                    "the file has none".to_string()
                } else {
                    format!(
                        "its animations are: {}",
                        self.animations
                            .iter()
                            .enumerate()
                            .map(|(i, a)| format!("{i} `{}`", a.name))
                            .collect::<Vec<_>>()
                            .join(", ")
                    )
                }
            ))
        })
    }

    /// Every node's world matrix and morph weights under animation `anim` at file time `t`.
    pub fn pose(&self, anim: Option<usize>, t: f32) -> Pose {
        pose::pose(
            &self.nodes,
            &self.order,
            anim.and_then(|a| self.animations.get(a)),
            t,
        )
    }

    /// Mesh node `node` in world space under animation `anim` at file time `t`.
    pub fn mesh_at(&self, node: usize, anim: Option<usize>, t: f32) -> Result<Mesh, GltfError> {
        self.mesh_in_pose(node, &self.pose(anim, t))
            .map_err(|e| GltfError::Invalid(format!("{e} (at t = {t} s)")))
    }

    /// Mesh node `node` in world space in `pose`.
    pub fn mesh_in_pose(&self, node: usize, pose: &Pose) -> Result<Mesh, GltfError> {
        let file = &self.file;
        let Some(m) = self.nodes.get(node).and_then(|n| n.mesh) else {
            return Err(GltfError::Invalid(format!(
                "{file}: nodes[{node}] has no mesh"
            )));
        };
        let n = &self.nodes[node];
        let md = &self.meshes[m];
        let weights = pose.weights[node]
            .as_deref()
            .or(n.weights.as_deref())
            .unwrap_or(&md.default_weights);
        let (mut pos, nrm) = morph::blend(md, weights);
        let had_normals = nrm.is_some();
        let mut nrm = nrm.unwrap_or_else(|| vec![Vec3::Y; pos.len()]);
        match (n.skin, &md.joints, &md.weights) {
            (Some(s), Some(j), Some(w)) => {
                let mats = skin::joint_matrices(&self.skins[s], &pose.world);
                skin::skin(&mut pos, &mut nrm, j, w, &mats);
            }
            _ => skin::rigid(&mut pos, &mut nrm, &pose.world[node]),
        }
        if let Some(i) = pos.iter().position(|p| !p.is_finite()) {
            return Err(GltfError::Invalid(format!(
                "{file}: nodes[{node}] ({}): vertex {i} is not finite after animation ({})",
                n.label(node),
                pos[i]
            )));
        }
        let mut mesh = Mesh {
            source: self.path.clone(),
            positions: pos,
            normals: nrm,
            uvs: md.uvs.clone(),
            triangles: md.triangles.clone(),
            tri_material: md.tri_material.clone(),
            materials: self.materials.clone(),
        };
        if !had_normals {
            mesh.compute_normals();
        }
        Ok(mesh)
    }

    /// The camera on node `node`.
    pub fn camera(&self, node: usize) -> Result<Projection, GltfError> {
        let file = &self.file;
        let Some(c) = self.nodes.get(node).and_then(|n| n.camera) else {
            return Err(GltfError::Invalid(format!(
                "{file}: nodes[{node}] has no camera"
            )));
        };
        match self.cameras.get(c) {
            Some(Ok(p)) => Ok(p.clone()),
            Some(Err((true, e))) => Err(GltfError::Unsupported(format!(
                "{e} (used by nodes[{node}] {})",
                self.nodes[node].label(node)
            ))),
            Some(Err((false, e))) => Err(GltfError::Invalid(e.clone())),
            None => Err(GltfError::Invalid(format!(
                "{file}: cameras[{c}] does not exist"
            ))),
        }
    }

    /// Where node `node` (a camera's) is and looks in `pose`.
    pub fn camera_pose(&self, node: usize, pose: &Pose) -> CameraPose {
        camera::pose(pose.world.get(node).unwrap_or(&glam::Mat4::IDENTITY))
    }

    /// The light on node `node` (one of [`GltfAsset::nodes_with`]`(NodeKind::Light)`).
    pub fn light(&self, node: usize) -> Option<&Light> {
        self.lights.get(self.nodes.get(node)?.light?)
    }

    /// Where node `node` (a light's) is and shines in `pose`: its position and unit
    /// direction.
    pub fn light_pose(&self, node: usize, pose: &Pose) -> (Vec3, Vec3) {
        lights::place(pose.world.get(node).unwrap_or(&glam::Mat4::IDENTITY))
    }

    /// Every light in `pose`: the light, its position and its unit direction.
    pub fn lights_in_pose(&self, pose: &Pose) -> Vec<(Light, Vec3, Vec3)> {
        self.light_nodes()
            .into_iter()
            .map(|(n, l)| {
                let (p, d) = lights::place(&pose.world[n]);
                (self.lights[l].clone(), p, d)
            })
            .collect()
    }
}
