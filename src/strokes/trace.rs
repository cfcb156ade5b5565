//! Stroke paths traced over the surface (`follow_surface`).
//!
//! [`trace`] walks from a particle's surface point (face and barycentric coordinates on
//! the current frame's mesh) across the mesh's triangles and returns the 3D points of
//! the stroke's path, every one of them on the mesh. Within a triangle the walk is a
//! straight line in its plane; at an edge it steps into the face across (from the
//! object's [`Adjacency`]), turning its direction about the edge so that the path is
//! unfolded over the edge rather than bent: with no steering the walk is a geodesic.
//! At each path point it steers towards the goal direction projected into the current
//! triangle (turned by the particle's jitter and bend), by at most a fixed angle per
//! step: the curvature limit.
//!
//! The walk is a pure function of the mesh, the adjacency and the particle, so the same
//! inputs give the same path on every run and thread. It stops early, deterministically,
//! at a boundary or non-manifold edge and at a degenerate (zero-area) face; the rest of
//! its points then coincide with the last. It must not project or cull: that is
//! `build`'s job.

use glam::{Quat, Vec3};

use super::direction::surface_direction;
use crate::mesh::{Adjacency, Mesh, NO_FACE};

/// Most edge crossings in one path before the walk gives up (a guard against cycling
/// around a vertex of many sliver faces).
const MAX_CROSSINGS: usize = 4096;

/// What one traced stroke needs besides the mesh.
#[derive(Clone, Copy, Debug)]
pub struct TraceSpec {
    /// The goal direction, scene space.
    pub goal: Vec3,
    /// Rotation of the direction about the surface normal, radians.
    pub jitter: f32,
    /// Total turning of the goal along the stroke, radians.
    pub bend: f32,
    /// Path length, scene units.
    pub length: f32,
    /// Where the particle sits along the path, 0–1.
    pub anchor: f32,
    /// Points on the path, ≥ 2.
    pub points: usize,
    /// Most turning over the whole path towards the goal, radians.
    pub max_turn: f32,
}

/// A position on the mesh: a face and barycentric coordinates on it.
#[derive(Clone, Copy, Debug)]
struct At {
    face: usize,
    bary: [f32; 3],
}

/// One face's geometry on this frame.
struct Face {
    p: [Vec3; 3],
    /// Gradients of the barycentric coordinates (in the face plane).
    grad: [Vec3; 3],
    /// Unit normal, oriented to the vertex normals' side.
    n: Vec3,
    /// The corners' vertex normals.
    vn: [Vec3; 3],
}

fn face(mesh: &Mesh, t: usize) -> Option<Face> {
    let tri = mesh.triangles[t].map(|i| i as usize);
    let p = tri.map(|i| mesh.positions[i]);
    let raw = (p[1] - p[0]).cross(p[2] - p[0]);
    let n2 = raw.length_squared();
    let scale = (p[1] - p[0])
        .length_squared()
        .max((p[2] - p[1]).length_squared())
        .max((p[0] - p[2]).length_squared());
    if !(n2 > 1e-12 * scale * scale) || !n2.is_finite() {
        return None; // degenerate on this frame
    }
    let grad = std::array::from_fn(|k| raw.cross(p[(k + 2) % 3] - p[(k + 1) % 3]) / n2);
    let vn = tri.map(|i| mesh.normals[i]);
    let n = raw / n2.sqrt();
    let n = if n.dot(vn[0] + vn[1] + vn[2]) < 0.0 {
        -n
    } else {
        n
    };
    Some(Face { p, grad, n, vn })
}

impl Face {
    fn point(&self, b: [f32; 3]) -> Vec3 {
        self.p[0] * b[0] + self.p[1] * b[1] + self.p[2] * b[2]
    }

    /// The interpolated (shading) normal at `b`, or the face normal.
    fn shading_normal(&self, b: [f32; 3]) -> Vec3 {
        (self.vn[0] * b[0] + self.vn[1] * b[1] + self.vn[2] * b[2]).normalize_or(self.n)
    }

    /// `v` in this face's plane, unit length (or zero).
    fn flatten(&self, v: Vec3) -> Vec3 {
        (v - self.n * v.dot(self.n)).normalize_or_zero()
    }
}

/// Clamps barycentric coordinates to the triangle and renormalises them.
fn tidy(b: [f32; 3]) -> [f32; 3] {
    let b = b.map(|x| x.max(0.0));
    let s = b[0] + b[1] + b[2];
    if s > 0.0 {
        b.map(|x| x / s)
    } else {
        [1.0 / 3.0; 3]
    }
}

/// A walk in progress.
struct Walker<'a> {
    mesh: &'a Mesh,
    adj: &'a Adjacency,
    at: At,
    f: Face,
    /// Unit direction in the current face's plane.
    v: Vec3,
    crossings: usize,
    stopped: bool,
}

impl Walker<'_> {
    /// Moves `d` scene units along the surface (less if the walk stops).
    fn advance(&mut self, mut d: f32) {
        while d > 0.0 && !self.stopped {
            let b = self.at.bary;
            let r: [f32; 3] = std::array::from_fn(|k| self.f.grad[k].dot(self.v));
            // Distance to the first edge the line leaves through (the lowest corner
            // index on ties, so vertices are passed the same way every run).
            let mut exit = (f32::INFINITY, 3);
            for k in 0..3 {
                if r[k] < 0.0 {
                    let s = b[k].max(0.0) / -r[k];
                    if s < exit.0 {
                        exit = (s, k);
                    }
                }
            }
            if exit.0 >= d {
                self.at.bary = tidy(std::array::from_fn(|k| b[k] + r[k] * d));
                return;
            }
            let (s, k) = exit;
            let mut nb: [f32; 3] = std::array::from_fn(|i| b[i] + r[i] * s);
            nb[k] = 0.0;
            self.at.bary = tidy(nb);
            d -= s;
            self.cross(k);
        }
    }

    /// Steps over the edge opposite corner `k` into the face across, or stops.
    fn cross(&mut self, k: usize) {
        self.crossings += 1;
        let t = self.at.face;
        let u = self.adj.across[t][k];
        if u == NO_FACE || self.crossings > MAX_CROSSINGS {
            self.stopped = true;
            return;
        }
        let u = u as usize;
        let Some(g) = face(self.mesh, u) else {
            self.stopped = true;
            return;
        };
        let (ka, kb) = ((k + 1) % 3, (k + 2) % 3);
        let tri = self.mesh.triangles[t];
        let wa = self.adj.weld[tri[ka] as usize];
        let wb = self.adj.weld[tri[kb] as usize];
        let (Some(ca), Some(cb)) = (
            self.adj.corner_of(self.mesh, u, wa),
            self.adj.corner_of(self.mesh, u, wb),
        ) else {
            self.stopped = true;
            return;
        };
        if ca == cb {
            self.stopped = true;
            return;
        }
        let third = 3 - ca - cb;
        let mut b = [0.0; 3];
        b[ca] = self.at.bary[ka];
        b[cb] = self.at.bary[kb];
        // Unfold the direction over the edge: keep its component along the edge, and
        // turn the rest to point from the edge into the new face, in its plane.
        let e = (self.f.p[kb] - self.f.p[ka]).normalize_or_zero();
        let along = self.v.dot(e);
        let off = (self.v - e * along).length();
        let e2 = (g.p[cb] - g.p[ca]).normalize_or_zero();
        let to_third = g.p[third] - g.p[ca];
        let inward = (to_third - e2 * to_third.dot(e2)).normalize_or_zero();
        let v = (e2 * along + inward * off).normalize_or_zero();
        if v == Vec3::ZERO {
            self.stopped = true;
            return;
        }
        self.at = At {
            face: u,
            bary: tidy(b),
        };
        self.f = g;
        self.v = g_flatten_or(&self.f, v);
    }

    fn pos(&self) -> Vec3 {
        self.f.point(self.at.bary)
    }

    /// Turns the direction towards `target` (in the face plane) by at most `limit` rad.
    fn steer(&mut self, target: Vec3, limit: f32) {
        let t = self.f.flatten(target);
        if t == Vec3::ZERO {
            return;
        }
        let angle = self.v.cross(t).dot(self.f.n).atan2(self.v.dot(t));
        let turn = angle.clamp(-limit, limit);
        let v = self
            .f
            .flatten(Quat::from_axis_angle(self.f.n, turn) * self.v);
        if v != Vec3::ZERO {
            self.v = v;
        }
    }
}

fn g_flatten_or(f: &Face, v: Vec3) -> Vec3 {
    let w = f.flatten(v);
    if w == Vec3::ZERO {
        v
    } else {
        w
    }
}

/// The goal direction at fraction `frac` (0–1) along the stroke, at barycentric `b` of
/// face `f`: made in the tangent plane of the interpolated normal there (as a straight
/// stroke's is, so that directions vary smoothly from face to face), then laid into the
/// face's plane.
fn goal_at(f: &Face, b: [f32; 3], s: &TraceSpec, frac: f32) -> Vec3 {
    let n = f.shading_normal(b);
    let angle = s.jitter + s.bend * (frac - 0.5);
    let d = Quat::from_axis_angle(n, angle) * surface_direction(s.goal, n);
    let flat = f.flatten(d);
    if flat == Vec3::ZERO {
        surface_direction(s.goal, f.n)
    } else {
        flat
    }
}

/// The path of the stroke whose particle sits on face `face` at `bary`: `spec.points`
/// points on `mesh`, in order along the stroke, with the particle at `spec.anchor` of
/// its length. Also returns the direction at the particle (unit, in its face's plane).
pub fn trace(
    mesh: &Mesh,
    adj: &Adjacency,
    face_index: usize,
    bary: [f32; 3],
    spec: &TraceSpec,
) -> (Vec<Vec3>, Vec3) {
    let k = spec.points.max(2);
    let Some(f) = face(mesh, face_index) else {
        // Degenerate start face: a point stroke where the particle is.
        let [a, b, c] = mesh.corners(face_index);
        let p = a * bary[0] + b * bary[1] + c * bary[2];
        return (vec![p; k], Vec3::ZERO);
    };
    let length = spec.length.max(0.0);
    let h = length / (k - 1) as f32;
    let back = length * spec.anchor.clamp(0.0, 1.0);
    // Points j with j·h < back lie behind the particle.
    let behind = (0..k).filter(|&j| (j as f32) * h < back).count();
    let limit = spec.max_turn.max(0.0) / (k - 1) as f32;
    let start_dir = goal_at(&f, tidy(bary), spec, spec.anchor);
    let start = At {
        face: face_index,
        bary: tidy(bary),
    };
    let mut pts = vec![Vec3::ZERO; k];
    // Forward: points `behind..k`, at distances j·h − back from the particle.
    let mut w = Walker {
        mesh,
        adj,
        at: start,
        f: face(mesh, face_index).expect("checked above"),
        v: start_dir,
        crossings: 0,
        stopped: false,
    };
    let mut travelled = 0.0;
    for (j, pt) in pts.iter_mut().enumerate().skip(behind) {
        let dist = (j as f32) * h - back;
        w.advance(dist - travelled);
        travelled = dist;
        *pt = w.pos();
        if length > 0.0 {
            let frac = (dist + back) / length;
            w.steer(goal_at(&w.f, w.at.bary, spec, frac), limit);
        }
    }
    // Backward: points `behind − 1` down to 0, walking against the direction.
    let mut w = Walker {
        mesh,
        adj,
        at: start,
        f,
        v: -start_dir,
        crossings: 0,
        stopped: false,
    };
    let mut travelled = 0.0;
    for j in (0..behind).rev() {
        let dist = back - (j as f32) * h;
        w.advance(dist - travelled);
        travelled = dist;
        pts[j] = w.pos();
        let frac = (j as f32) * h / length.max(f32::MIN_POSITIVE);
        w.steer(-goal_at(&w.f, w.at.bary, spec, frac), limit);
    }
    (pts, start_dir)
}
