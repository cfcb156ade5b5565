//! Meshes: OBJ loading, per-frame sequences, glTF nodes and topology checks.
//!
//! glTF files (`.gltf`, `.glb`) are read by [`gltf`] into the same [`Mesh`], one node at
//! one time; see that module for skinning, morphing and animation.
//!
//! Meshes load through `tobj`, with polygons triangulated and positions, normals and UVs
//! unified to one index per vertex. Missing normals are computed (area-weighted). Every
//! value is checked: a NaN, an out-of-range index or an unreadable file is an error that
//! names the file and, where it can be found, the line.
//!
//! A sequence is one OBJ per frame. Particles remember `(face, barycentric)` pairs, so a
//! sequence must keep its topology: the same vertex count, face count and connectivity on
//! every frame. [`check_topology`] enforces that. Zero-area faces stay in the mesh (they
//! are part of its topology) but never receive particles and never rasterise.

mod adjacency;
pub mod gltf;
mod obj;
mod texture;

pub use adjacency::{Adjacency, NO_FACE};
pub use gltf::{GltfAsset, GltfError};
pub use obj::{load_obj, MeshError};
pub use texture::Texture;

use std::path::PathBuf;
use std::sync::Arc;

use glam::{Mat4, Vec2, Vec3};

/// A material's diffuse colour source.
#[derive(Clone, Debug)]
pub struct Material {
    /// Material name from the MTL.
    pub name: String,
    /// `Kd` as linear RGB.
    pub kd: [f32; 3],
    /// The `map_Kd` texture, if any.
    pub texture: Option<Arc<Texture>>,
    /// Emission colour as linear RGB (MTL `Ke`, glTF `emissiveFactor`; may exceed 1);
    /// black when the material does not emit.
    pub emission: [f32; 3],
}

/// A triangle mesh.
#[derive(Clone, Debug)]
pub struct Mesh {
    /// Where it came from (for error messages).
    pub source: PathBuf,
    /// Vertex positions.
    pub positions: Vec<Vec3>,
    /// Unit vertex normals (computed if the file has none).
    pub normals: Vec<Vec3>,
    /// Texture coordinates, if the file has them for every vertex.
    pub uvs: Option<Vec<Vec2>>,
    /// Triangles as vertex indices.
    pub triangles: Vec<[u32; 3]>,
    /// Material index per triangle (into `materials`), if materials were loaded.
    pub tri_material: Vec<u32>,
    /// Materials (empty unless loaded with materials).
    pub materials: Vec<Material>,
}

impl Mesh {
    /// The triangle's three corner positions.
    #[inline]
    pub fn corners(&self, t: usize) -> [Vec3; 3] {
        let [a, b, c] = self.triangles[t];
        [
            self.positions[a as usize],
            self.positions[b as usize],
            self.positions[c as usize],
        ]
    }

    /// Bytes of its vertex and face arrays (not its textures).
    pub fn bytes(&self) -> usize {
        use std::mem::size_of_val;
        size_of_val(self.positions.as_slice())
            + size_of_val(self.normals.as_slice())
            + self.uvs.as_ref().map_or(0, |u| size_of_val(u.as_slice()))
            + size_of_val(self.triangles.as_slice())
            + size_of_val(self.tri_material.as_slice())
    }

    /// Area of triangle `t`.
    pub fn area(&self, t: usize) -> f32 {
        let [a, b, c] = self.corners(t);
        0.5 * (b - a).cross(c - a).length()
    }

    /// A copy transformed by `m` (positions by `m`, normals by its inverse transpose).
    pub fn transformed(&self, m: &Mat4) -> Mesh {
        if *m == Mat4::IDENTITY {
            return self.clone();
        }
        let nm = m.inverse().transpose();
        Mesh {
            positions: self
                .positions
                .iter()
                .map(|p| m.transform_point3(*p))
                .collect(),
            normals: self
                .normals
                .iter()
                .map(|n| nm.transform_vector3(*n).normalize_or_zero())
                .collect(),
            ..self.clone()
        }
    }

    /// Axis-aligned bounds `(min, max)`.
    pub fn bounds(&self) -> (Vec3, Vec3) {
        self.positions.iter().fold(
            (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
            |(lo, hi), p| (lo.min(*p), hi.max(*p)),
        )
    }

    /// Recomputes area-weighted vertex normals from the faces.
    pub fn compute_normals(&mut self) {
        let mut n = vec![Vec3::ZERO; self.positions.len()];
        for t in &self.triangles {
            let [a, b, c] = t.map(|i| self.positions[i as usize]);
            let fnrm = (b - a).cross(c - a); // length = 2 × area: area weighting
            if fnrm.is_finite() {
                for i in t {
                    n[*i as usize] += fnrm;
                }
            }
        }
        self.normals = n.into_iter().map(|v| v.normalize_or(Vec3::Y)).collect();
    }
}

/// Checks that `mesh` (frame `frame` of object `object`) has `reference`'s topology.
pub fn check_topology(
    object: &str,
    frame: i64,
    reference: &Mesh,
    mesh: &Mesh,
) -> Result<(), MeshError> {
    let (rv, rf) = (reference.positions.len(), reference.triangles.len());
    let (v, f) = (mesh.positions.len(), mesh.triangles.len());
    if rv != v || rf != f {
        return Err(MeshError::Topology(format!(
            "object `{object}`: frame {frame} ({}) has {v} vertices and {f} faces, but the init frame ({}) has {rv} vertices and {rf} faces; particles can only follow a mesh whose topology is fixed",
            mesh.source.display(),
            reference.source.display()
        )));
    }
    if let Some(i) = (0..f).find(|&i| reference.triangles[i] != mesh.triangles[i]) {
        return Err(MeshError::Topology(format!(
            "object `{object}`: frame {frame} ({}) connects face {i} to vertices {:?}, the init frame to {:?}; particles can only follow a mesh whose topology is fixed",
            mesh.source.display(),
            mesh.triangles[i],
            reference.triangles[i]
        )));
    }
    Ok(())
}
