//! CPU linear-blend skinning, and the rigid transform of unskinned meshes.
//!
//! A skinned vertex moves by the weighted sum of up to four joint matrices, each the
//! joint's world matrix times its inverse bind matrix; its normal by the inverse
//! transpose of that blended matrix. As the glTF specification requires, the skinned
//! mesh node's own transform and its parents' are ignored: the joints alone place the
//! mesh in the world. Weights that do not sum to one are normalised; a vertex with no
//! weight stays at its bind position.
//!
//! This file transforms vertices; it must not sample animation (it is given the pose).

use glam::{Affine3A, Mat4, Vec3, Vec3A};
use gltf::accessor::{DataType, Dimensions};
use rayon::prelude::*;

use super::access::{check, collect};
use super::GltfError;

/// A skin: its joint nodes and their inverse bind matrices.
#[derive(Clone, Debug)]
pub struct SkinData {
    /// Joint node indices.
    pub joints: Vec<usize>,
    /// Inverse bind matrix per joint (identity when the file gives none).
    pub inverse_bind: Vec<Mat4>,
}

/// Reads every skin.
pub fn read_skins(
    file: &str,
    doc: &gltf::Document,
    buffers: &[gltf::buffer::Data],
) -> Result<Vec<SkinData>, GltfError> {
    doc.skins()
        .map(|s| {
            let joints: Vec<usize> = s.joints().map(|j| j.index()).collect();
            let at = format!("skins[{}].inverseBindMatrices", s.index());
            let inverse_bind = match s.inverse_bind_matrices() {
                Some(acc) => {
                    check(file, &at, &acc, Dimensions::Mat4, &[DataType::F32], buffers)?;
                    let r = s.reader(|b| buffers.get(b.index()).map(|d| &d[..]));
                    let m = collect(file, &at, joints.len(), r.read_inverse_bind_matrices())?;
                    m.iter().map(Mat4::from_cols_array_2d).collect::<Vec<_>>()
                }
                None => vec![Mat4::IDENTITY; joints.len()],
            };
            if let Some(i) = inverse_bind.iter().position(|m| !m.is_finite()) {
                return Err(GltfError::Invalid(format!(
                    "{file}: {at}: matrix {i} holds a non-finite value"
                )));
            }
            Ok(SkinData {
                joints,
                inverse_bind,
            })
        })
        .collect()
}

/// The skinning matrix of each joint under the world matrices `world`.
pub fn joint_matrices(skin: &SkinData, world: &[Mat4]) -> Vec<Affine3A> {
    skin.joints
        .iter()
        .zip(&skin.inverse_bind)
        .map(|(&j, ibm)| Affine3A::from_mat4(world[j] * *ibm))
        .collect()
}

/// Skins `pos` and `nrm` in place by `joints`/`weights` and the joint matrices `mats`.
/// Joint indices were checked against the skin when the asset was read.
pub fn skin(
    pos: &mut [Vec3],
    nrm: &mut [Vec3],
    joints: &[[u16; 4]],
    weights: &[[f32; 4]],
    mats: &[Affine3A],
) {
    pos.par_iter_mut()
        .zip(nrm.par_iter_mut())
        .zip(joints.par_iter().zip(weights.par_iter()))
        .with_min_len(1024)
        .for_each(|((p, n), (j, w))| {
            let sum: f32 = w.iter().sum();
            if !(sum > 0.0) {
                return;
            }
            let mut m = Affine3A::ZERO;
            for k in 0..4 {
                if w[k] != 0.0 {
                    let a = &mats[j[k] as usize];
                    let s = w[k] / sum;
                    m.matrix3 += a.matrix3 * s;
                    m.translation += a.translation * s;
                }
            }
            *p = m.transform_point3(*p);
            *n = normal_by(&m, *n);
        });
}

/// Moves `pos` and `nrm` rigidly by `m` (an unskinned mesh's world matrix).
pub fn rigid(pos: &mut [Vec3], nrm: &mut [Vec3], m: &Mat4) {
    let m = Affine3A::from_mat4(*m);
    pos.par_iter_mut()
        .zip(nrm.par_iter_mut())
        .with_min_len(1024)
        .for_each(|(p, n)| {
            *p = m.transform_point3(*p);
            *n = normal_by(&m, *n);
        });
}

/// `n` transformed by the inverse transpose of `m`'s linear part, normalised (the
/// cofactor matrix, signed by the determinant, needs no division).
#[inline]
fn normal_by(m: &Affine3A, n: Vec3) -> Vec3 {
    let (a, b, c) = (m.matrix3.x_axis, m.matrix3.y_axis, m.matrix3.z_axis);
    let (bc, ca, ab) = (b.cross(c), c.cross(a), a.cross(b));
    let det = a.dot(bc);
    let v: Vec3A = bc * n.x + ca * n.y + ab * n.z;
    let v = if det < 0.0 { -v } else { v };
    Vec3::from(v).normalize_or(n)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normals_follow_the_inverse_transpose() {
        let m = Affine3A::from_scale(Vec3::new(2.0, 1.0, 1.0));
        // A 45° normal in x-y; stretching x by 2 tilts the surface, so the normal leans to y.
        let n = normal_by(&m, Vec3::new(1.0, 1.0, 0.0).normalize());
        assert!(
            (n - Vec3::new(1.0, 2.0, 0.0).normalize()).length() < 1e-6,
            "{n}"
        );
        let flip = Affine3A::from_scale(Vec3::new(-1.0, 1.0, 1.0));
        assert!((normal_by(&flip, Vec3::X) + Vec3::X).length() < 1e-6);
    }

    #[test]
    fn two_joints_blend() {
        let mats = [
            Affine3A::IDENTITY,
            Affine3A::from_translation(Vec3::new(0.0, 2.0, 0.0)),
        ];
        let mut p = [Vec3::X];
        let mut n = [Vec3::Y];
        skin(
            &mut p,
            &mut n,
            &[[0, 1, 0, 0]],
            &[[1.0, 1.0, 0.0, 0.0]],
            &mats,
        );
        assert_eq!(p[0], Vec3::new(1.0, 1.0, 0.0));
        assert_eq!(n[0], Vec3::Y);
    }
}
