//! Visibility: a depth buffer of the frame's meshes.
//!
//! Every object's triangles are rasterised (clipped at the near plane, perspective-correct
//! depth; linear depth for an orthographic camera) into a buffer at canvas resolution that keeps the nearest view depth per pixel.
//! A particle is painted only if its depth is within a tolerance of the buffer at its
//! pixel, so strokes on hidden surfaces are culled. Rows are rasterised in parallel
//! bands; each pixel keeps a minimum, so the result does not depend on the thread count.
//! A band is one [`crate::simd`] kernel: the depth-only raster (what stroke building
//! asks for) tests eight pixels of a row at a time in its lanes, the same bits as the
//! pixel-by-pixel test of the full raster.
//!
//! This module answers "is this point visible?"; it does not decide how strokes look.

use glam::{Vec2, Vec3};
use rayon::prelude::*;

use crate::camera::Camera;
use crate::mesh::Mesh;
use crate::simd::{self, F32x8, I32x8, Kernel, Simd};

/// The surface point seen at a pixel: which object and face, and where on the face.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfaceHit {
    /// Object index (scene order).
    pub object: u32,
    /// Face index within the object's mesh.
    pub face: u32,
    /// Barycentric coordinates on that face.
    pub bary: [f32; 3],
}

const NO_OBJECT: u32 = u32::MAX;

/// Nearest view depth per canvas pixel, and the surface point there; `f32::INFINITY`
/// where no surface is.
#[derive(Clone, Debug)]
pub struct DepthBuffer {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Row-major depths.
    pub depth: Vec<f32>,
    /// Row-major surface points (object `u32::MAX` where bare).
    hits: Vec<SurfaceHit>,
}

const BAND: usize = 32;

/// A screen-space triangle ready to rasterise.
struct ScreenTri {
    px: [Vec2; 3],
    /// `1 / depth` at the corners; the depth itself when `linear`.
    inv_z: [f32; 3],
    /// Depth is linear in screen space (an orthographic camera), so it is interpolated
    /// directly rather than through its reciprocal.
    linear: bool,
    /// Barycentric coordinates of each corner on the original face (corners move when
    /// the face is clipped at the near plane).
    bary: [Vec3; 3],
    object: u32,
    face: u32,
}

impl DepthBuffer {
    /// Rasterises `meshes` (scene space) as seen by `camera`.
    pub fn render(camera: &Camera, meshes: &[&Mesh]) -> DepthBuffer {
        Self::render_with(camera, meshes, true)
    }

    /// [`DepthBuffer::render`] without the surface points: the same depths, for callers
    /// that only ask for depth (stroke building). [`DepthBuffer::hit`] then finds none.
    pub fn render_depth(camera: &Camera, meshes: &[&Mesh]) -> DepthBuffer {
        Self::render_with(camera, meshes, false)
    }

    fn render_with(camera: &Camera, meshes: &[&Mesh], with_hits: bool) -> DepthBuffer {
        let (w, h) = (camera.width as usize, camera.height as usize);
        let mut tris: Vec<ScreenTri> = Vec::new();
        let linear = camera.is_orthographic();
        for (oi, mesh) in meshes.iter().enumerate() {
            let view: Vec<Vec3> = mesh.positions.iter().map(|p| camera.to_view(*p)).collect();
            for (fi, t) in mesh.triangles.iter().enumerate() {
                let v = t.map(|i| view[i as usize]);
                clip_near(v, camera.near, &mut |poly, bary| {
                    let pr = poly.map(|p| camera.project_view(p));
                    tris.push(ScreenTri {
                        px: pr.map(|p| p.pixel),
                        inv_z: pr.map(|p| if linear { p.depth } else { 1.0 / p.depth }),
                        linear,
                        bary,
                        object: oi as u32,
                        face: fi as u32,
                    });
                });
            }
        }
        let bare = SurfaceHit {
            object: NO_OBJECT,
            face: 0,
            bary: [0.0; 3],
        };
        let mut depth = vec![f32::INFINITY; w * h];
        let mut hits = if with_hits {
            vec![bare; w * h]
        } else {
            Vec::new()
        };
        let band_len = BAND * w.max(1);
        // Which bands each triangle's pixel rows can touch (as `raster_tri` clips them),
        // so a band visits only its own triangles, still in order.
        let n_bands = h.div_ceil(BAND);
        let mut bins: Vec<Vec<u32>> = vec![Vec::new(); n_bands];
        for (i, tri) in tris.iter().enumerate() {
            let lo = tri.px[0].y.min(tri.px[1].y).min(tri.px[2].y);
            let hi = tri.px[0].y.max(tri.px[1].y).max(tri.px[2].y);
            if !(lo.is_finite() && hi.is_finite()) {
                // Let every band decide (raster_tri rejects what it cannot draw).
                bins.iter_mut().for_each(|b| b.push(i as u32));
                continue;
            }
            let ys = (lo - 0.5).ceil().max(0.0);
            let ye = ((hi - 0.5).floor() + 1.0).min(h as f32);
            if ys >= ye {
                continue;
            }
            let (b0, b1) = (ys as usize / BAND, (ye as usize - 1) / BAND);
            for b in &mut bins[b0..=b1.min(n_bands - 1)] {
                b.push(i as u32);
            }
        }
        let rows_of = |band: usize, rows: &mut [f32], hit_rows: &mut [SurfaceHit]| {
            let y0 = band * BAND;
            let y1 = y0 + rows.len() / w.max(1);
            let bin = &bins[band];
            raster_band(
                Band {
                    tris: &tris,
                    bin,
                    w,
                    y0,
                    y1,
                },
                rows,
                hit_rows,
            );
        };
        if with_hits {
            depth
                .par_chunks_mut(band_len)
                .zip(hits.par_chunks_mut(band_len))
                .enumerate()
                .for_each(|(band, (rows, hit_rows))| rows_of(band, rows, hit_rows));
        } else {
            depth
                .par_chunks_mut(band_len)
                .enumerate()
                .for_each(|(band, rows)| rows_of(band, rows, &mut []));
        }
        DepthBuffer {
            width: camera.width,
            height: camera.height,
            depth,
            hits,
        }
    }

    /// Depth at pixel `(x, y)`; `None` outside the canvas.
    pub fn at(&self, x: i32, y: i32) -> Option<f32> {
        if x < 0 || y < 0 || x as u32 >= self.width || y as u32 >= self.height {
            return None;
        }
        Some(self.depth[y as usize * self.width as usize + x as usize])
    }

    /// The surface point seen at pixel `(x, y)`, if any.
    pub fn hit(&self, x: u32, y: u32) -> Option<SurfaceHit> {
        let h = *self
            .hits
            .get(y as usize * self.width as usize + x as usize)?;
        (h.object != NO_OBJECT).then_some(h)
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

/// Clips a view-space triangle against `z = -near`, emitting 0, 1 or 2 triangles with
/// the barycentric coordinates of their corners on the original triangle.
fn clip_near(v: [Vec3; 3], near: f32, emit: &mut impl FnMut([Vec3; 3], [Vec3; 3])) {
    let inside = |p: Vec3| -p.z >= near;
    let n_in = v.iter().filter(|p| inside(**p)).count();
    if n_in == 3 {
        emit(v, [Vec3::X, Vec3::Y, Vec3::Z]);
        return;
    }
    if n_in == 0 {
        return;
    }
    let corners = [Vec3::X, Vec3::Y, Vec3::Z];
    let mut poly: Vec<(Vec3, Vec3)> = Vec::with_capacity(4);
    for i in 0..3 {
        let j = (i + 1) % 3;
        let (a, b) = (v[i], v[j]);
        if inside(a) {
            poly.push((a, corners[i]));
        }
        if inside(a) != inside(b) {
            let t = (-near - a.z) / (b.z - a.z);
            poly.push((a + (b - a) * t, corners[i].lerp(corners[j], t)));
        }
    }
    for i in 1..poly.len().saturating_sub(1) {
        emit(
            [poly[0].0, poly[i].0, poly[i + 1].0],
            [poly[0].1, poly[i].1, poly[i + 1].1],
        );
    }
}

/// One band of the raster: the triangles `bin` of `tris`, in order, into rows `y0..y1`
/// of a buffer `w` pixels wide.
#[derive(Clone, Copy)]
struct Band<'a> {
    tris: &'a [ScreenTri],
    bin: &'a [u32],
    w: usize,
    y0: usize,
    y1: usize,
}

/// Rasterises `band` into `rows` (and `hits`, unless empty), with the process's
/// [`crate::simd`] lanes.
fn raster_band(band: Band, rows: &mut [f32], hits: &mut [SurfaceHit]) {
    simd::dispatch(RasterBand { band, rows, hits })
}

/// The kernel of [`raster_band`].
struct RasterBand<'a> {
    band: Band<'a>,
    rows: &'a mut [f32],
    hits: &'a mut [SurfaceHit],
}

impl Kernel for RasterBand<'_> {
    type Output = ();

    #[inline(always)]
    fn run<S: Simd>(self, s: S) {
        let Band {
            tris,
            bin,
            w,
            y0,
            y1,
        } = self.band;
        for &i in bin {
            raster_tri(s, &tris[i as usize], w, y0, y1, self.rows, self.hits);
        }
    }
}

/// The depth-only inner loop of [`raster_tri`] over columns `xa..xb` of row `y`, eight
/// pixels to a vector: per pixel exactly the scalar test and update of the full raster
/// (its weights, inside all three, `1/z` positive, nearer than what the row holds). The
/// last pixels run in a vector of their own, the missing lanes unused.
#[inline(always)]
fn depth_row<S: Simd>(
    s: S,
    tri: &ScreenTri,
    inv: f32,
    y: usize,
    xa: usize,
    xb: usize,
    row: &mut [f32],
) {
    if xa >= xb {
        return;
    }
    let t = TriLanes {
        s,
        px: tri.px,
        inv_z: [
            s.splat(tri.inv_z[0]),
            s.splat(tri.inv_z[1]),
            s.splat(tri.inv_z[2]),
        ],
        inv: s.splat(inv),
        py: s.splat(y as f32 + 0.5),
        linear: tri.linear,
    };
    let row = &mut row[xa..xb];
    let mut x = 0;
    while x + 8 <= row.len() {
        t.depth(xa + x, s.load(&row[x..])).store(&mut row[x..]);
        x += 8;
    }
    if x < row.len() {
        let m = row.len() - x;
        let v = t.depth(xa + x, s.load_first(&row[x..], m)).to_array();
        row[x..].copy_from_slice(&v[..m]);
    }
}

/// One row of a triangle in lanes, for [`depth_row`].
struct TriLanes<S: Simd> {
    s: S,
    px: [Vec2; 3],
    inv_z: [S::F; 3],
    /// `1 / area`.
    inv: S::F,
    /// The row's pixel centre.
    py: S::F,
    /// [`ScreenTri::linear`].
    linear: bool,
}

impl<S: Simd> TriLanes<S> {
    /// `(u − p).perp_dot(v − p)` (glam's `x·y' − y·x'`) at the pixel centres `p` of
    /// columns `px`.
    #[inline(always)]
    fn perp(&self, u: Vec2, v: Vec2, px: S::F) -> S::F {
        let (s, py) = (self.s, self.py);
        (s.splat(u.x) - px) * (s.splat(v.y) - py) - (s.splat(u.y) - py) * (s.splat(v.x) - px)
    }

    /// The depths of columns `x, x+1, …, x+7` after this triangle, `old` before it.
    #[inline(always)]
    fn depth(&self, x: usize, old: S::F) -> S::F {
        let s = self.s;
        let (zero, one) = (s.splat(0.0), s.splat(1.0));
        let [a, b, c] = self.px;
        let [za, zb, zc] = self.inv_z;
        let px = (s.splat_i(x as i32) + s.iota()).to_f32() + s.splat(0.5);
        let w0 = self.perp(b, c, px) * self.inv;
        let w1 = self.perp(c, a, px) * self.inv;
        let w2 = one - w0 - w1;
        let outside = w0.lt(zero) | w1.lt(zero) | w2.lt(zero);
        let inv_z = w0 * za + w1 * zb + w2 * zc;
        let z = if self.linear { inv_z } else { one / inv_z };
        outside.and_not(inv_z.gt(zero) & z.lt(old)).select(z, old)
    }
}

/// The columns of `xs..xe` worth testing on one row of a triangle, from its barycentric
/// weights at the first and the last column (`wa`, `wb`). Each weight is linear along the
/// row, so the pixels inside lie between its roots; the range returned is that, widened by
/// a pixel on each side, so the exact per-pixel test inside it decides exactly as it
/// would over the whole row. A weight whose change along the row is lost in rounding
/// does not narrow the range; `None` when one weight is clearly negative at both ends.
#[inline(always)]
fn row_columns(xs: usize, xe: usize, wa: [f32; 3], wb: [f32; 3]) -> Option<(usize, usize)> {
    if xs >= xe {
        return None;
    }
    let span = (xe - 1 - xs) as f32;
    let (mut lo, mut hi) = (xs as f32, (xe - 1) as f32);
    for (a, b) in wa.into_iter().zip(wb) {
        let tol = 1.0e-4 * (a.abs() + b.abs()) + 1.0e-6;
        if !(a.is_finite() && b.is_finite()) {
            continue;
        }
        if a < -tol && b < -tol {
            return None;
        }
        if (b - a).abs() <= tol || span == 0.0 {
            continue;
        }
        // Where the weight crosses zero, in columns from `xs`.
        let root = xs as f32 + span * (-a / (b - a));
        if b > a {
            lo = lo.max(root - 1.0);
        } else {
            hi = hi.min(root + 1.0);
        }
    }
    let xa = lo.max(xs as f32).floor() as usize;
    let xb = ((hi.min((xe - 1) as f32)).ceil() as usize + 1).min(xe);
    (xa < xb).then_some((xa, xb))
}

/// Rasterises one screen triangle into rows `y0..y1` (`rows` and `hits` hold exactly
/// those rows), sampling pixel centres and keeping the nearest surface.
#[inline(always)]
fn raster_tri<S: Simd>(
    s: S,
    tri: &ScreenTri,
    w: usize,
    y0: usize,
    y1: usize,
    rows: &mut [f32],
    hits: &mut [SurfaceHit],
) {
    let [a, b, c] = tri.px;
    let [za, zb, zc] = tri.inv_z;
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
    if xs >= xe {
        return; // no column of the canvas
    }
    let inv = 1.0 / area;
    let weights = |x: usize, y: usize| {
        let p = Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
        let w0 = (b - p).perp_dot(c - p) * inv;
        let w1 = (c - p).perp_dot(a - p) * inv;
        [w0, w1, 1.0 - w0 - w1]
    };
    for y in ys..ye {
        let base = (y - y0) * w;
        // Narrowing pays only on wide rows; a small triangle's rows are tested whole.
        let (xa, xb) = if xe > xs + 16 {
            match row_columns(xs, xe, weights(xs, y), weights(xe - 1, y)) {
                Some(r) => r,
                None => continue,
            }
        } else {
            (xs, xe)
        };
        if hits.is_empty() {
            depth_row(s, tri, inv, y, xa, xb, &mut rows[base..base + w]);
            continue;
        }
        for x in xa..xb {
            let [w0, w1, w2] = weights(x, y);
            if w0 < 0.0 || w1 < 0.0 || w2 < 0.0 {
                continue;
            }
            let inv_z = w0 * za + w1 * zb + w2 * zc;
            if inv_z > 0.0 {
                let z = if tri.linear { inv_z } else { 1.0 / inv_z };
                if z < rows[base + x] {
                    rows[base + x] = z;
                    if hits.is_empty() {
                        continue; // depth only
                    }
                    // Perspective-correct weights of the corners (screen weights for an
                    // orthographic camera), then of the face.
                    let (p0, p1, p2) = if tri.linear {
                        (w0, w1, w2)
                    } else {
                        (w0 * za * z, w1 * zb * z, w2 * zc * z)
                    };
                    let bary = tri.bary[0] * p0 + tri.bary[1] * p1 + tri.bary[2] * p2;
                    hits[base + x] = SurfaceHit {
                        object: tri.object,
                        face: tri.face,
                        bary: bary.to_array(),
                    };
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::simd::Portable;
    use proptest::prelude::*;

    proptest! {
        /// The depth-only raster (row narrowing, rows in lanes, with the process's token
        /// and the portable one) writes exactly the depths of the full scalar raster, for
        /// triangles anywhere: on the canvas, partly or wholly off it, huge, thin.
        #[test]
        fn depth_only_raster_matches_the_full_one(
            tris in proptest::collection::vec(
                (proptest::array::uniform6(-80.0f32..140.0), proptest::array::uniform3(0.05f32..2.0)),
                1..12,
            ),
        ) {
            let (w, h) = (61usize, 45usize);
            let tris: Vec<ScreenTri> = tris
                .iter()
                .enumerate()
                .map(|(i, (p, z))| ScreenTri {
                    px: [Vec2::new(p[0], p[1]), Vec2::new(p[2], p[3]), Vec2::new(p[4], p[5])],
                    inv_z: *z,
                    linear: i % 2 == 1,
                    bary: [Vec3::X, Vec3::Y, Vec3::Z],
                    object: 0,
                    face: i as u32,
                })
                .collect();
            let bin: Vec<u32> = (0..tris.len() as u32).collect();
            let bare = SurfaceHit { object: NO_OBJECT, face: 0, bary: [0.0; 3] };
            let mut full = vec![f32::INFINITY; w * h];
            let mut hits = vec![bare; w * h];
            for t in &tris {
                raster_tri(Portable, t, w, 0, h, &mut full, &mut hits);
            }
            let mut depth = vec![f32::INFINITY; w * h];
            let band = Band { tris: &tris, bin: &bin, w, y0: 0, y1: h };
            raster_band(band, &mut depth, &mut []);
            let mut portable = vec![f32::INFINITY; w * h];
            RasterBand { band, rows: &mut portable, hits: &mut [] }.run(Portable);
            let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            prop_assert_eq!(bits(&depth), bits(&full));
            prop_assert_eq!(bits(&portable), bits(&full));
        }
    }

    #[test]
    fn near_clipping_keeps_the_visible_part() {
        let mut n = 0;
        let v = [
            Vec3::new(0.0, 0.0, -1.0),
            Vec3::new(1.0, 0.0, 1.0),
            Vec3::new(0.0, 1.0, -1.0),
        ];
        clip_near(v, 0.1, &mut |t, bary| {
            n += 1;
            assert!(t.iter().all(|p| -p.z >= 0.1 - 1e-6));
            for (p, b) in t.iter().zip(bary) {
                let back = v[0] * b.x + v[1] * b.y + v[2] * b.z;
                assert!(
                    (back - *p).length() < 1e-5,
                    "barycentrics map back to the corner"
                );
            }
        });
        assert_eq!(n, 2);
    }
}
