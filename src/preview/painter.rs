//! The preview's compositor: the production tiled compositor's algorithm on tiles that
//! are kept and cleared between frames instead of allocated anew.
//!
//! It paints with [`crate::composite::prepare`] and
//! [`PreparedStroke::paint`](crate::brush::PreparedStroke::paint), binning strokes into
//! tiles in painting order exactly as [`crate::composite::paint`] does, so its canvas
//! equals that function's bit for bit (a test checks it). What it saves is per-frame work that does not change between frames:
//! the tile canvases and their procedural grain are made once per raster size, and the
//! picture is read out straight from the tiles, in parallel, without assembling a frame
//! canvas. It does not shade: impasto lighting belongs to the final render.

use rayon::prelude::*;

use crate::canvas::{Canvas, CanvasConfig};
use crate::pigment::{rgb_of_ks, Pigment, BANDS};
use crate::stream::StrokeStream;

use super::PreviewError;

/// Reusable tiles of one raster size.
pub struct TilePainter {
    tile: u32,
    width: u32,
    height: u32,
    config: Option<CanvasConfig>,
    tiles: Vec<Canvas>,
    tiles_x: usize,
    ground_ks: [f32; BANDS],
    ground_rgb: [f32; 3],
}

impl TilePainter {
    /// A painter with square tiles of side `tile` pixels (1–4096).
    pub fn new(tile: u32) -> TilePainter {
        TilePainter {
            tile: tile.clamp(1, 4096),
            width: 0,
            height: 0,
            config: None,
            tiles: Vec::new(),
            tiles_x: 0,
            ground_ks: [0.0; BANDS],
            ground_rgb: [0.0; 3],
        }
    }

    /// Raster width, pixels (0 before the first frame).
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Raster height, pixels (0 before the first frame).
    pub fn height(&self) -> u32 {
        self.height
    }

    /// Makes fresh tiles if the raster size or canvas settings changed; otherwise clears
    /// the paint off the kept tiles (the grain stays: it depends only on position).
    fn prepare_tiles(&mut self, stream: &StrokeStream) {
        let same = self.width == stream.width
            && self.height == stream.height
            && self.config.as_ref() == Some(&stream.canvas);
        let ground_ks = *Pigment::from_linear_rgb(stream.canvas.ground).ks();
        if !same {
            let (w, h, ts) = (stream.width as i32, stream.height as i32, self.tile as i32);
            let (tx, ty) = ((w + ts - 1) / ts, (h + ts - 1) / ts);
            self.tiles = (0..tx * ty)
                .into_par_iter()
                .map(|t| {
                    let (x0, y0) = ((t % tx) * ts, (t / tx) * ts);
                    let rect = (x0, y0, ts.min(w - x0) as usize, ts.min(h - y0) as usize);
                    Canvas::new_region(&stream.canvas, rect, stream.width, stream.height)
                })
                .collect();
            self.tiles_x = tx as usize;
            self.width = stream.width;
            self.height = stream.height;
            self.config = Some(stream.canvas.clone());
            self.ground_ks = ground_ks;
            self.ground_rgb = rgb_of_ks(&ground_ks);
            return;
        }
        self.tiles.par_iter_mut().for_each(|t| clear(t, &ground_ks));
    }

    /// Paints `stream` (in its order) onto cleared tiles.
    pub fn paint(&mut self, stream: &StrokeStream) -> Result<(), PreviewError> {
        self.prepare_tiles(stream);
        let prepared = crate::composite::prepare(stream)?;
        let bins = crate::composite::bin_strokes(
            prepared.iter().map(|p| p.bounds()),
            self.width,
            self.height,
            self.tile,
        );
        self.tiles
            .par_iter_mut()
            .zip(bins.par_iter())
            .for_each(|(tile, bin)| {
                for &i in bin {
                    prepared[i as usize].paint(tile);
                }
            });
        Ok(())
    }

    /// The tiles, row-major.
    pub fn tiles(&self) -> &[Canvas] {
        &self.tiles
    }

    /// The painted frame as one canvas (for writing files).
    pub fn to_canvas(&self) -> Canvas {
        let cfg = self.config.clone().unwrap_or_default();
        let mut c = Canvas::new(&cfg, self.width.max(1), self.height.max(1));
        for t in &self.tiles {
            c.blit(t);
        }
        c
    }

    /// Writes the unshaded paint colour as `0x00RRGGBB` sRGB words (row-major,
    /// `width × height`), the format of a window's frame buffer.
    pub fn write_rgb32(&self, out: &mut Vec<u32>) {
        let (w, h) = (self.width as usize, self.height as usize);
        out.resize(w * h, 0);
        if w == 0 {
            return;
        }
        let ts = self.tile as usize;
        let ground = pack(self.ground_rgb);
        out.par_chunks_mut(w * ts)
            .enumerate()
            .for_each(|(j, band)| {
                let row = &self.tiles[j * self.tiles_x..(j + 1) * self.tiles_x];
                for tile in row {
                    let (tw, th) = (tile.width(), tile.height_px());
                    let x0 = tile.x0 as usize;
                    let cov = tile.coverage.as_slice().expect("standard layout");
                    for r in 0..th {
                        let dst = &mut band[r * w + x0..r * w + x0 + tw];
                        for (c, px) in dst.iter_mut().enumerate() {
                            *px = if cov[r * tw + c] > 0.0 {
                                pack(tile.rgb_at(r, c))
                            } else {
                                ground
                            };
                        }
                    }
                }
            });
    }

    /// The unshaded paint colour as an 8-bit sRGB image.
    pub fn to_rgb8(&self) -> image::RgbImage {
        let mut buf = Vec::new();
        self.write_rgb32(&mut buf);
        super::srgb::image_of_words(self.width, self.height, &buf)
    }
}

fn pack(rgb: [f32; 3]) -> u32 {
    let [r, g, b] = rgb.map(|v| crate::color::linear_to_srgb8(v) as u32);
    (r << 16) | (g << 8) | b
}

/// Resets a tile to bare ground, as [`Canvas::new_region`] makes it (grain kept).
fn clear(t: &mut Canvas, ground: &[f32; BANDS]) {
    if let Some(px) = t.pigment.as_slice_mut() {
        for cell in px.chunks_exact_mut(BANDS) {
            cell.copy_from_slice(ground);
        }
    }
    t.volume.fill(0.0);
    t.wetness.fill(0.0);
    t.height.fill(0.0);
    t.coverage.fill(0.0);
    t.depth.fill(f32::INFINITY);
    t.stroke.fill(crate::canvas::NO_STROKE);
    t.mattes.fill(0.0);
}
