//! Screen-space motion of the painted surface from one frame to the next.
//!
//! The motion pass says, for every pixel, where the surface point under it goes on the
//! next frame, in pixels (x right, y down). It is exact on the surface: the frame's
//! depth buffer names each pixel's surface point (object, face, barycentrics), which is
//! moved to the next frame's vertices and projected with the next frame's camera, the
//! same projection strokes are built with. Paint overhangs silhouettes, so pixels off
//! every surface take the motion of the nearest surface pixel, grown outwards a ring at
//! a time in a fixed order, so the field does not depend on threads.

use ndarray::{Array2, Array3};
use rayon::prelude::*;

use crate::camera::Camera;
use crate::mesh::Mesh;
use crate::visibility::DepthBuffer;

/// How many pixels the motion of the surface is grown past its silhouettes.
const RINGS: u8 = 16;

/// The motion field, shape `[h, w, 2]`, of the surface seen in `zbuf` (one frame's
/// depth buffer), given every object's mesh on the next frame (`next`, in the buffer's
/// object order) and the next frame's camera.
pub(crate) fn motion_field(zbuf: &DepthBuffer, next: &[Mesh], cam: &Camera) -> Array3<f32> {
    let (mut m, mut known) = surface_motion(zbuf, next, cam);
    grow_motion(&mut m, &mut known);
    m
}

/// The motion of every surface pixel, and which pixels have one. Rows in parallel: each
/// pixel is its own.
fn surface_motion(zbuf: &DepthBuffer, next: &[Mesh], cam: &Camera) -> (Array3<f32>, Array2<bool>) {
    let (w, h) = (zbuf.width as usize, zbuf.height as usize);
    let mut m = Array3::<f32>::zeros((h, w, 2));
    let mut known = Array2::<bool>::from_elem((h, w), false);
    if let (Some(ms), Some(ks)) = (m.as_slice_mut(), known.as_slice_mut()) {
        ms.par_chunks_mut(2 * w.max(1))
            .zip(ks.par_chunks_mut(w.max(1)))
            .enumerate()
            .for_each(|(y, (mrow, krow))| {
                for x in 0..w {
                    let Some(hit) = zbuf.hit(x as u32, y as u32) else {
                        continue;
                    };
                    let mesh = &next[hit.object as usize];
                    let [a, b, c] = mesh.corners(hit.face as usize);
                    let p = a * hit.bary[0] + b * hit.bary[1] + c * hit.bary[2];
                    if let Some(pr) = cam.project(p) {
                        mrow[2 * x] = pr.pixel.x - (x as f32 + 0.5);
                        mrow[2 * x + 1] = pr.pixel.y - (y as f32 + 0.5);
                        krow[x] = true;
                    }
                }
            });
    }
    (m, known)
}

/// Grows the motion into uncovered pixels: a breadth-first search from every surface
/// pixel (in row-major order, neighbours left, right, up, down), at most [`RINGS`]
/// pixels out. Each grown pixel copies the pixel it was reached from; the order is fixed,
/// so the result is too.
fn grow_motion(m: &mut Array3<f32>, known: &mut Array2<bool>) {
    let (h, w) = known.dim();
    let mut ring = Array2::<u8>::zeros((h, w));
    // A surface pixel whose four neighbours are all known does nothing when its turn
    // comes, so only the edge of the known region is queued, in the same row-major
    // order: the same result as queueing every surface pixel.
    let edge = |y: usize, x: usize| {
        (x > 0 && !known[[y, x - 1]])
            || (x + 1 < w && !known[[y, x + 1]])
            || (y > 0 && !known[[y - 1, x]])
            || (y + 1 < h && !known[[y + 1, x]])
    };
    let mut queue: std::collections::VecDeque<(usize, usize)> = known
        .indexed_iter()
        .filter(|&((y, x), k)| *k && edge(y, x))
        .map(|((y, x), _)| (y, x))
        .collect();
    while let Some((y, x)) = queue.pop_front() {
        if ring[[y, x]] >= RINGS {
            continue;
        }
        let nbrs = [
            (x.wrapping_sub(1), y),
            (x + 1, y),
            (x, y.wrapping_sub(1)),
            (x, y + 1),
        ];
        for (nx, ny) in nbrs {
            if nx < w && ny < h && !known[[ny, nx]] {
                known[[ny, nx]] = true;
                ring[[ny, nx]] = ring[[y, x]] + 1;
                m[[ny, nx, 0]] = m[[y, x, 0]];
                m[[ny, nx, 1]] = m[[y, x, 1]];
                queue.push_back((ny, nx));
            }
        }
    }
}
