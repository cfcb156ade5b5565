//! Which face lies across each triangle edge, for walks over the surface.
//!
//! [`Adjacency::new`] is built once per object from its init-frame mesh, whose topology
//! every later frame shares (see [`super::check_topology`]). Vertices are welded by
//! exact position first, because an OBJ or glTF mesh splits a vertex wherever its UVs
//! or normals are discontinuous, and a walk must cross those seams as if they were not
//! there. An edge with exactly two faces links them; an edge with one face is a
//! boundary and an edge with more than two is non-manifold: both have no neighbour, so
//! a walk stops there, the same way on every run.

use std::collections::HashMap;

use super::Mesh;

/// No face across this edge (a boundary or a non-manifold edge).
pub const NO_FACE: u32 = u32::MAX;

/// Per face, the face across each of its edges.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Adjacency {
    /// Per vertex, its welded id: vertices at exactly the same position share one.
    pub weld: Vec<u32>,
    /// Per face `t`, `across[t][k]` is the face across the edge opposite corner `k`
    /// (between corners `k + 1` and `k + 2`, mod 3), or [`NO_FACE`].
    pub across: Vec<[u32; 3]>,
}

impl Adjacency {
    /// The adjacency of `mesh`'s triangles (positions welded exactly).
    pub fn new(mesh: &Mesh) -> Adjacency {
        let mut ids: HashMap<[u32; 3], u32> = HashMap::with_capacity(mesh.positions.len());
        let weld: Vec<u32> = mesh
            .positions
            .iter()
            .map(|p| {
                // +0.0 and −0.0 are one position.
                let key = p.to_array().map(|c| (c + 0.0).to_bits());
                let next = ids.len() as u32;
                *ids.entry(key).or_insert(next)
            })
            .collect();
        let mut edges: HashMap<(u32, u32), Vec<(u32, u8)>> =
            HashMap::with_capacity(mesh.triangles.len() * 3 / 2);
        for (t, tri) in mesh.triangles.iter().enumerate() {
            for k in 0..3 {
                let a = weld[tri[(k + 1) % 3] as usize];
                let b = weld[tri[(k + 2) % 3] as usize];
                if a == b {
                    continue; // a collapsed edge joins nothing
                }
                edges
                    .entry((a.min(b), a.max(b)))
                    .or_default()
                    .push((t as u32, k as u8));
            }
        }
        let mut across = vec![[NO_FACE; 3]; mesh.triangles.len()];
        for faces in edges.values() {
            if let [(t0, k0), (t1, k1)] = faces.as_slice() {
                if t0 != t1 {
                    across[*t0 as usize][*k0 as usize] = *t1;
                    across[*t1 as usize][*k1 as usize] = *t0;
                }
            }
        }
        Adjacency { weld, across }
    }

    /// The corner of face `t` (0–2) whose welded vertex is `w`, if any.
    pub fn corner_of(&self, mesh: &Mesh, t: usize, w: u32) -> Option<usize> {
        mesh.triangles[t]
            .iter()
            .position(|&v| self.weld[v as usize] == w)
    }
}
