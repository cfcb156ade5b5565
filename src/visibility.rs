//! Visibility: a depth buffer of the frame's meshes.
//!
//! Every object's triangles are rasterised (clipped at the near plane, perspective-correct
//! depth) into a buffer at canvas resolution that keeps the nearest view depth per pixel.
//! A particle is painted only if its depth is within a tolerance of the buffer at its
//! pixel, so strokes on hidden surfaces are culled. Rows are rasterised in parallel
//! bands; each pixel keeps a minimum, so the result does not depend on the thread count.
//!
//! This module answers "is this point visible?"; it does not decide how strokes look.

use glam::{Vec2, Vec3};
use rayon::prelude::*;

use crate::camera::Camera;
use crate::mesh::Mesh;

/// Nearest view depth per canvas pixel; `f32::INFINITY` where no surface is.
#[derive(Clone, Debug)]
pub struct DepthBuffer {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Row-major depths.
    pub depth: Vec<f32>,
}

const BAND: usize = 32;

impl DepthBuffer {
    /// Rasterises `meshes` (scene space) as seen by `camera`.
    pub fn render(camera: &Camera, meshes: &[&Mesh]) -> DepthBuffer {
        let (w, h) = (camera.width as usize, camera.height as usize);
        // Screen-space triangles: (pixel xy, 1/depth) per corner, after near clipping.
        let mut tris: Vec<[(Vec2, f32); 3]> = Vec::new();
        for mesh in meshes {
            let view: Vec<Vec3> = mesh.positions.iter().map(|p| camera.to_view(*p)).collect();
            for t in &mesh.triangles {
                let v = t.map(|i| view[i as usize]);
                clip_near(v, camera.near, &mut |poly| {
                    let s = poly.map(|p| {
                        let pr = camera.project_view(p);
                        (pr.pixel, 1.0 / pr.depth)
                    });
                    tris.push(s);
                });
            }
        }
        let mut depth = vec![f32::INFINITY; w * h];
        depth
            .par_chunks_mut(BAND * w.max(1))
            .enumerate()
            .for_each(|(band, rows)| {
                let y0 = band * BAND;
                let y1 = y0 + rows.len() / w.max(1);
                for tri in &tris {
                    raster_tri(tri, w, y0, y1, rows);
                }
            });
        DepthBuffer {
            width: camera.width,
            height: camera.height,
            depth,
        }
    }

    /// Depth at pixel `(x, y)`; `None` outside the canvas.
    pub fn at(&self, x: i32, y: i32) -> Option<f32> {
        if x < 0 || y < 0 || x as u32 >= self.width || y as u32 >= self.height {
            return None;
        }
        Some(self.depth[y as usize * self.width as usize + x as usize])
    }

    /// Depth under the canvas point `p` (pixels); `None` outside the canvas.
    pub fn at_point(&self, p: Vec2) -> Option<f32> {
        self.at(p.x.floor() as i32, p.y.floor() as i32)
    }

    /// Whether the canvas point `p` at view depth `depth` is visible, allowing `slack`
    /// scene units of depth error. Points outside the canvas are not visible.
    pub fn visible(&self, p: Vec2, depth: f32, slack: f32) -> bool {
        self.at_point(p).is_some_and(|z| depth <= z + slack)
    }

    /// Whether a surface covers pixel `(x, y)`.
    pub fn covered(&self, x: u32, y: u32) -> bool {
        self.depth[y as usize * self.width as usize + x as usize].is_finite()
    }
}

/// Clips a view-space triangle against `z = -near`, emitting 0, 1 or 2 triangles.
fn clip_near(v: [Vec3; 3], near: f32, emit: &mut impl FnMut([Vec3; 3])) {
    let inside = |p: Vec3| -p.z >= near;
    let n_in = v.iter().filter(|p| inside(**p)).count();
    if n_in == 3 {
        emit(v);
        return;
    }
    if n_in == 0 {
        return;
    }
    let mut poly: Vec<Vec3> = Vec::with_capacity(4);
    for i in 0..3 {
        let (a, b) = (v[i], v[(i + 1) % 3]);
        if inside(a) {
            poly.push(a);
        }
        if inside(a) != inside(b) {
            let t = (-near - a.z) / (b.z - a.z);
            poly.push(a + (b - a) * t);
        }
    }
    for i in 1..poly.len().saturating_sub(1) {
        emit([poly[0], poly[i], poly[i + 1]]);
    }
}

/// Rasterises one screen triangle into rows `y0..y1` (`rows` holds exactly those rows),
/// sampling pixel centres and keeping the minimum depth.
fn raster_tri(tri: &[(Vec2, f32); 3], w: usize, y0: usize, y1: usize, rows: &mut [f32]) {
    let [(a, za), (b, zb), (c, zc)] = *tri;
    let area = (b - a).perp_dot(c - a);
    if !(area.abs() > 1e-12) || !area.is_finite() {
        return; // degenerate or edge-on
    }
    let lo = a.min(b).min(c);
    let hi = a.max(b).max(c);
    let xs = (lo.x - 0.5).ceil().max(0.0) as usize;
    let xe = ((hi.x - 0.5).floor() + 1.0).min(w as f32).max(0.0) as usize;
    let ys = ((lo.y - 0.5).ceil().max(y0 as f32)) as usize;
    let ye = ((hi.y - 0.5).floor() + 1.0).min(y1 as f32).max(0.0) as usize;
    let inv = 1.0 / area;
    for y in ys..ye {
        let row = &mut rows[(y - y0) * w..(y - y0 + 1) * w];
        for (x, out) in row.iter_mut().enumerate().take(xe).skip(xs) {
            let p = Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
            let w0 = (b - p).perp_dot(c - p) * inv;
            let w1 = (c - p).perp_dot(a - p) * inv;
            let w2 = 1.0 - w0 - w1;
            if w0 < 0.0 || w1 < 0.0 || w2 < 0.0 {
                continue;
            }
            let inv_z = w0 * za + w1 * zb + w2 * zc;
            if inv_z > 0.0 {
                let z = 1.0 / inv_z;
                if z < *out {
                    *out = z;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn near_clipping_keeps_the_visible_part() {
        let mut n = 0;
        clip_near(
            [
                Vec3::new(0.0, 0.0, -1.0),
                Vec3::new(1.0, 0.0, 1.0),
                Vec3::new(0.0, 1.0, -1.0),
            ],
            0.1,
            &mut |t| {
                n += 1;
                assert!(t.iter().all(|p| -p.z >= 0.1 - 1e-6));
            },
        );
        assert_eq!(n, 2);
    }
}
