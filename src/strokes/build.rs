//! From a particle to a stroke: orientation, path, width, culling and fades.
//!
//! [`StrokeContext::build`] places one particle on its frame's mesh, lays its path in
//! the surface's tangent plane along the object's orientation goal, projects it through
//! the camera and decides whether and how strongly it is painted. Strokes are not cut
//! off sharply: near silhouettes they fade by how squarely the surface faces the camera,
//! and behind other surfaces by how far they lie behind the depth buffer, so that strokes
//! do not pop in and out as the camera or the surface moves. The result depends only on
//! the particle and the frame's context, never on the other particles, so particles are
//! built in parallel in any order.

use glam::{Quat, Vec3};

use super::direction::surface_direction;
use super::lighting::Lighting;
use super::trace::{trace, TraceSpec};
use super::{quantize, stroke_id_in_layer, Stroke, StrokePoint};
use crate::camera::Camera;
use crate::math::smoothstep;
use crate::mesh::{Adjacency, Mesh};
use crate::particles::{locate, Particle};
use crate::scene::{FollowSurface, ObjectSpec};
use crate::visibility::DepthBuffer;

/// Why a particle makes no stroke.
pub(crate) enum Cull {
    /// Behind the near plane or outside the canvas (with a margin).
    View,
    /// The surface faces away from the camera (or the stroke faded out at a silhouette).
    Backface,
    /// Hidden behind other geometry.
    Hidden,
    /// Outside its layer: beyond a light threshold's fade band.
    Layer,
}

/// Everything [`StrokeContext::build`] needs about one object on one frame.
pub(crate) struct StrokeContext<'a> {
    pub(crate) cam: &'a Camera,
    pub(crate) zbuf: &'a DepthBuffer,
    /// The object's mesh on this frame, in scene space.
    pub(crate) mesh: &'a Mesh,
    pub(crate) spec: &'a ObjectSpec,
    pub(crate) lighting: &'a Lighting,
    /// Depth slack of the hidden test, scene units.
    pub(crate) slack: f32,
    /// Points per stroke path.
    pub(crate) points: usize,
    /// `render.stroke_anchor`: where along its path the stroke sits on the particle.
    pub(crate) anchor: f32,
    /// `render.width_follows_surface`.
    pub(crate) width_follows_surface: bool,
    /// `render.facing_fade`.
    pub(crate) facing_fade: f32,
    /// The orientation goal in scene space.
    pub(crate) goal: Vec3,
    /// The object's index in the scene (the high half of the stroke id).
    pub(crate) object: u32,
    /// The layer's brush in the frame's brush table.
    pub(crate) brush: usize,
    /// The layer's stroke-id tag (0 for an object without layers).
    pub(crate) layer: u16,
    /// The layer's `(light_min, light_max)` thresholds.
    pub(crate) light: (Option<f32>, Option<f32>),
    /// The layer's fade band at its thresholds.
    pub(crate) fade: f32,
    /// `follow_surface`, with the object's face adjacency: trace paths over the mesh.
    pub(crate) follow: Option<(&'a FollowSurface, &'a Adjacency)>,
    /// Per material, whether its faces emit (`emission`): painted unlit.
    pub(crate) emissive: &'a [bool],
}

/// The weight of a stroke at a threshold `edge` it must be above, fading over a band of
/// width `fade` centred on the edge (a step when `fade` is 0).
fn band(edge: f32, fade: f32, x: f32) -> f32 {
    if fade > 0.0 {
        smoothstep(edge - 0.5 * fade, edge + 0.5 * fade, x)
    } else {
        (x >= edge) as u8 as f32
    }
}

/// The surface direction of a UV-space direction `flow = (du, dv)` on face `t` of
/// `mesh`: `du·∂P/∂u + dv·∂P/∂v` from the face's UV derivatives, or `None` when the mesh
/// has no UVs or the face's UVs are degenerate (zero UV area).
pub(crate) fn flow_direction(mesh: &Mesh, t: usize, flow: [f32; 2]) -> Option<Vec3> {
    let uvs = mesh.uvs.as_ref()?;
    let [a, b, c] = mesh.triangles[t].map(|i| i as usize);
    let (e1, e2) = (
        mesh.positions[b] - mesh.positions[a],
        mesh.positions[c] - mesh.positions[a],
    );
    let (d1, d2) = (uvs[b] - uvs[a], uvs[c] - uvs[a]);
    let det = d1.x * d2.y - d2.x * d1.y;
    let scale = d1.length_squared().max(d2.length_squared());
    if !(det.abs() > 1e-10 * scale) || !det.is_finite() {
        return None;
    }
    let dpdu = (e1 * d2.y - e2 * d1.y) / det;
    let dpdv = (e2 * d1.x - e1 * d2.x) / det;
    let d = dpdu * flow[0] + dpdv * flow[1];
    (d.length_squared() > 0.0 && d.is_finite()).then_some(d)
}

impl StrokeContext<'_> {
    /// The stroke of particle `p`, or why it has none.
    pub(crate) fn build(&self, p: &Particle) -> std::result::Result<Stroke, Cull> {
        let (pos, n, face) = locate(self.mesh, p);
        let to_eye = self.cam.to_eye(pos);
        if face.dot(to_eye) <= 0.0 || n.dot(to_eye) <= 0.0 {
            return Err(Cull::Backface);
        }
        let anchor = self.cam.project(pos).ok_or(Cull::View)?;
        // Fade rather than cut (decided before the path is built, which a culled stroke
        // never needs): towards silhouettes by the facing ratio, and behind other
        // surfaces over one more depth slack, so strokes do not pop in and out.
        let facing = n.dot(to_eye);
        let px_size = self.cam.units_per_pixel(anchor.depth);
        let slack = self.slack + px_size / facing.max(0.2);
        let behind = self
            .zbuf
            .at_point(anchor.pixel)
            .map_or(0.0, |z| anchor.depth - z);
        let hidden_fade = 1.0 - smoothstep(slack, 2.0 * slack, behind);
        if hidden_fade <= 0.0 {
            return Err(Cull::Hidden);
        }
        let facing_fade = if self.facing_fade > 0.0 {
            smoothstep(0.0, self.facing_fade, facing)
        } else {
            1.0
        };
        // A layer's light thresholds and mask fade: smooth, never on/off.
        let mut layer_fade = p.fade;
        if self.light != (None, None) {
            let e = self.lighting.irradiance(pos, n);
            if let Some(lo) = self.light.0 {
                layer_fade *= band(lo, self.fade, e);
            }
            if let Some(hi) = self.light.1 {
                layer_fade *= 1.0 - band(hi, self.fade, e);
            }
        }
        if layer_fade < 1.0 / 512.0 {
            return Err(Cull::Layer);
        }
        if facing_fade * hidden_fade < 1.0 / 512.0 {
            return Err(if facing_fade < hidden_fade {
                Cull::Backface
            } else {
                Cull::Hidden
            });
        }
        let (path, dir) = self.path(p, pos, n);
        let pts = path
            .into_iter()
            .map(|q| {
                self.cam.project(q).map(|pr| StrokePoint {
                    pos: pr.pixel,
                    pressure: p.pressure,
                    tilt: 0.0,
                })
            })
            .collect::<Option<Vec<_>>>()
            .ok_or(Cull::View)?;
        let flat_width = self.cam.pixels_at(p.width, anchor.depth);
        let width = if self.width_follows_surface {
            // The world-space width laid across the surface, perpendicular to the
            // stroke, projected; at least a fifth of the flat width, so that strokes
            // seen edge-on keep a trace while they fade.
            let across = n.cross(dir).normalize_or_zero() * (0.5 * p.width);
            match (
                self.cam.project(pos - across),
                self.cam.project(pos + across),
            ) {
                (Some(a), Some(b)) => a.pixel.distance(b.pixel).max(0.2 * flat_width),
                _ => flat_width,
            }
        } else {
            flat_width
        };
        let margin = width;
        let (w, h) = (self.cam.width as f32, self.cam.height as f32);
        let outside = pts.iter().all(|s| s.pos.x < -margin)
            || pts.iter().all(|s| s.pos.y < -margin)
            || pts.iter().all(|s| s.pos.x > w + margin)
            || pts.iter().all(|s| s.pos.y > h + margin);
        if outside || !width.is_finite() {
            return Err(Cull::View);
        }
        Ok(Stroke {
            id: stroke_id_in_layer(self.object, self.layer, p.index),
            points: pts,
            width,
            color: quantize(if self.unlit(p) {
                p.color
            } else {
                self.lighting.shade(self.spec, p.color, pos, n, to_eye)
            }),
            opacity: facing_fade * hidden_fade * layer_fade,
            depth: anchor.depth,
            brush: self.brush,
            seed: p.seed,
        })
    }

    /// Whether `p` paints its colour without lighting: `unlit`, or an emissive face.
    fn unlit(&self, p: &Particle) -> bool {
        self.spec.unlit
            || crate::particles::face_material(self.mesh, p.face as usize)
                .is_some_and(|m| self.emissive.get(m).copied().unwrap_or(false))
    }

    /// The stroke's path in scene space and its direction at the particle: traced over
    /// the surface with `follow_surface`, else the chord bent by `bend` in the tangent
    /// plane at `pos` (normal `n`).
    fn path(&self, p: &Particle, pos: Vec3, n: Vec3) -> (Vec<Vec3>, Vec3) {
        // An orientation map's direction on this face, else the object's goal.
        let goal = match p.flow {
            [0.0, 0.0] => self.goal,
            f => flow_direction(self.mesh, p.face as usize, f).unwrap_or(self.goal),
        };
        if let Some((f, adj)) = self.follow {
            let spec = TraceSpec {
                goal,
                jitter: p.jitter,
                bend: p.bend,
                length: p.length,
                anchor: self.anchor,
                points: f.points.clamp(2, 64) as usize,
                max_turn: f.max_turn.to_radians(),
            };
            let (path, dir) = trace(self.mesh, adj, p.face as usize, p.bary, &spec);
            let dir = if dir == Vec3::ZERO {
                surface_direction(goal, n)
            } else {
                dir
            };
            return (path, dir);
        }
        let dir = Quat::from_axis_angle(n, p.jitter) * surface_direction(goal, n);
        // The path bends by `bend` in total within the tangent plane.
        let k = self.points;
        let step = p.length / (k - 1) as f32;
        let mut pts = Vec::with_capacity(k);
        let mut q = pos - dir * (p.length * self.anchor);
        for i in 0..k {
            pts.push(q);
            if i + 1 < k {
                let u = (i as f32 + 0.5) / (k - 1) as f32 - 0.5;
                q += Quat::from_axis_angle(n, p.bend * u) * dir * step;
            }
        }
        (pts, dir)
    }
}
