//! The node hierarchy, and every node's world matrix and morph weights at a time.
//!
//! Nodes are read once: parent, rest transform (a matrix, or translation, rotation and
//! scale) and an order in which parents come before children. A [`Pose`] is the rest
//! transforms with one animation's channels applied at time `t`, composed down the
//! hierarchy, so animation on parents and on children both count.
//!
//! This file must not read meshes or decide what a time means; a pose is a pure
//! function of (animation, t).

use glam::{Mat4, Quat, Vec3};

use super::anim::{Animation, Path};
use super::GltfError;

/// A node's rest state.
#[derive(Clone, Debug)]
pub struct NodeData {
    /// Its name, if it has one.
    pub name: Option<String>,
    /// Its parent node.
    pub parent: Option<usize>,
    /// Rest translation, rotation and scale (decomposed from `matrix` if the file gives one).
    pub trs: (Vec3, Quat, Vec3),
    /// The file's matrix, used as-is while no channel animates the node.
    pub matrix: Option<Mat4>,
    /// The node's mesh, skin, camera and light.
    pub mesh: Option<usize>,
    /// Its skin.
    pub skin: Option<usize>,
    /// Its camera.
    pub camera: Option<usize>,
    /// Its `KHR_lights_punctual` light.
    pub light: Option<usize>,
    /// Its own morph weights (`node.weights`), overriding the mesh's defaults.
    pub weights: Option<Vec<f32>>,
}

impl NodeData {
    /// `name` or `nodes[i]`, for messages and listings.
    pub fn label(&self, i: usize) -> String {
        match &self.name {
            Some(n) => format!("`{n}`"),
            None => format!("nodes[{i}]"),
        }
    }
}

/// Reads the nodes and an order with parents first; a cycle or a node with two parents
/// is an error.
pub fn read_nodes(
    file: &str,
    doc: &gltf::Document,
) -> Result<(Vec<NodeData>, Vec<usize>), GltfError> {
    let mut nodes: Vec<NodeData> = doc
        .nodes()
        .map(|n| {
            let (t, r, s) = n.transform().decomposed();
            let matrix = match n.transform() {
                gltf::scene::Transform::Matrix { matrix } => {
                    Some(Mat4::from_cols_array_2d(&matrix))
                }
                _ => None,
            };
            NodeData {
                name: n.name().map(String::from),
                parent: None,
                trs: (Vec3::from(t), Quat::from_array(r), Vec3::from(s)),
                matrix,
                mesh: n.mesh().map(|m| m.index()),
                skin: n.skin().map(|s| s.index()),
                camera: n.camera().map(|c| c.index()),
                light: n.light().map(|l| l.index()),
                weights: n.weights().map(<[f32]>::to_vec),
            }
        })
        .collect();
    let children: Vec<Vec<usize>> = doc
        .nodes()
        .map(|n| n.children().map(|c| c.index()).collect())
        .collect();
    for (i, kids) in children.iter().enumerate() {
        let nd = &nodes[i];
        let finite = nd.trs.0.is_finite()
            && nd.trs.1.is_finite()
            && nd.trs.2.is_finite()
            && nd.matrix.is_none_or(|m| m.is_finite())
            && nd.weights.iter().flatten().all(|w| w.is_finite());
        if !finite {
            return Err(GltfError::Invalid(format!(
                "{file}: nodes[{i}]: its transform or weights hold a non-finite value"
            )));
        }
        for &c in kids {
            if nodes[c].parent.is_some() || c == i {
                return Err(GltfError::Invalid(format!(
                    "{file}: nodes[{i}].children: nodes[{c}] has more than one parent or is its own child"
                )));
            }
            nodes[c].parent = Some(i);
        }
    }
    // Parents first: walk down from the roots; a node never reached is in a cycle.
    let mut order: Vec<usize> = (0..nodes.len())
        .filter(|&i| nodes[i].parent.is_none())
        .collect();
    let mut k = 0;
    while k < order.len() {
        let p = order[k];
        order.extend_from_slice(&children[p]);
        k += 1;
    }
    if order.len() != nodes.len() {
        return Err(GltfError::Invalid(format!(
            "{file}: nodes: the hierarchy has a cycle"
        )));
    }
    Ok((nodes, order))
}

/// Every node's world matrix and animated morph weights at one time.
#[derive(Clone, Debug)]
pub struct Pose {
    /// World (scene-root) matrix per node.
    pub world: Vec<Mat4>,
    /// Animated morph weights per node, where a channel sets them.
    pub weights: Vec<Option<Vec<f32>>>,
}

/// The pose of `anim` at file time `t` (the rest pose without an animation).
pub fn pose(nodes: &[NodeData], order: &[usize], anim: Option<&Animation>, t: f32) -> Pose {
    let mut trs: Vec<(Vec3, Quat, Vec3)> = nodes.iter().map(|n| n.trs).collect();
    let mut animated = vec![false; nodes.len()];
    let mut weights = vec![None; nodes.len()];
    let mut v = Vec::new();
    for c in anim.iter().flat_map(|a| &a.channels) {
        let Some(x) = trs.get_mut(c.node) else {
            continue;
        };
        c.sample(t, &mut v);
        match c.path {
            Path::Translation => x.0 = Vec3::from_slice(&v),
            Path::Rotation => x.1 = Quat::from_slice(&v),
            Path::Scale => x.2 = Vec3::from_slice(&v),
            Path::Weights => {
                weights[c.node] = Some(v.clone());
                continue;
            }
        }
        animated[c.node] = true;
    }
    let mut world = vec![Mat4::IDENTITY; nodes.len()];
    for &i in order {
        let local = match (nodes[i].matrix, animated[i]) {
            (Some(m), false) => m,
            _ => Mat4::from_scale_rotation_translation(trs[i].2, trs[i].1, trs[i].0),
        };
        world[i] = match nodes[i].parent {
            Some(p) => world[p] * local,
            None => local,
        };
    }
    Pose { world, weights }
}
