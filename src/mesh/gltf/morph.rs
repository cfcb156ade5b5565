//! Morph targets: a mesh's rest positions and normals plus its targets' offsets, each
//! scaled by its weight.
//!
//! The weights come from the node's animation channel at that time, else the node's
//! `weights`, else the mesh's. Normals are blended the same way and renormalised by the
//! caller after skinning. This file blends; it must not pick weights or skin.

use glam::Vec3;

use super::geometry::MeshData;

/// `base`'s positions and normals with `weights` of its targets added.
pub fn blend(base: &MeshData, weights: &[f32]) -> (Vec<Vec3>, Option<Vec<Vec3>>) {
    let mut pos = base.positions.clone();
    let mut nrm = base.normals.clone();
    for (t, &w) in base.targets.iter().zip(weights) {
        if w == 0.0 {
            continue;
        }
        if let Some(d) = &t.positions {
            for (p, d) in pos.iter_mut().zip(d) {
                *p += *d * w;
            }
        }
        if let (Some(n), Some(d)) = (nrm.as_mut(), &t.normals) {
            for (n, d) in n.iter_mut().zip(d) {
                *n += *d * w;
            }
        }
    }
    (pos, nrm)
}
