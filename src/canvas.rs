//! The canvas: per-pixel paint state.
//!
//! A [`Canvas`] is a rectangle of the full frame canvas: the whole frame for the
//! single-threaded reference path, or one tile for the parallel compositor. Every field
//! is an `ndarray` indexed `[row, column]` in the rectangle's local coordinates; brushes
//! address pixels by absolute canvas coordinates through [`Canvas::index`], so a brush
//! paints the same values whichever tile it lands in.
//!
//! The canvas does not know about strokes or brushes. It stores paint and mixes it; it
//! must never read a pixel outside its own rectangle.

use ndarray::{Array2, Array3};

use crate::pigment::Pigment;

/// Canvas appearance before any paint lands.
#[derive(Clone, Debug, PartialEq)]
pub struct CanvasConfig {
    /// Ground colour as linear RGB reflectance. Default: a warm off-white primer.
    pub ground: [f32; 3],
}

impl Default for CanvasConfig {
    fn default() -> Self {
        CanvasConfig {
            ground: [0.80, 0.76, 0.68],
        }
    }
}

/// One paint deposit at one pixel, as a brush model hands it to the canvas.
#[derive(Clone, Copy, Debug)]
pub struct Deposit {
    /// Paint colour.
    pub pigment: Pigment,
    /// Opacity of the deposited film at this pixel, `[0, 1]`.
    pub coverage: f32,
    /// Paint volume added, in height units (1.0 is a thick impasto ridge).
    pub volume: f32,
    /// Camera depth of the stroke, for the Z pass.
    pub depth: f32,
}

/// A rectangle of paint state.
#[derive(Clone, Debug)]
pub struct Canvas {
    /// Absolute x of the rectangle's left column.
    pub x0: i32,
    /// Absolute y of the rectangle's top row.
    pub y0: i32,
    /// Full frame canvas width in pixels (not the rectangle's).
    pub full_width: u32,
    /// Full frame canvas height in pixels.
    pub full_height: u32,
    /// Wet paint colour per pixel, linear RGB reflectance, shape `[h, w, 3]`.
    pub pigment: Array3<f32>,
    /// Paint volume per pixel (height units).
    pub volume: Array2<f32>,
    /// Workable fraction of the paint, `[0, 1]`.
    pub wetness: Array2<f32>,
    /// Paint height, for impasto lighting (height units).
    pub height: Array2<f32>,
    /// Canvas grain height in `[0, 1]`.
    pub grain: Array2<f32>,
    /// Paint coverage (alpha), `[0, 1]`.
    pub coverage: Array2<f32>,
    /// Camera depth of the last paint laid at each pixel; `f32::INFINITY` where bare.
    pub depth: Array2<f32>,
}

impl Canvas {
    /// A fresh rectangle `(x0, y0, w, h)` of a `full_width × full_height` canvas.
    pub fn new_region(
        config: &CanvasConfig,
        (x0, y0, w, h): (i32, i32, usize, usize),
        full_width: u32,
        full_height: u32,
    ) -> Canvas {
        let ground = Pigment::from_linear_rgb(config.ground).to_linear_rgb();
        let mut pigment = Array3::zeros((h, w, 3));
        for mut px in pigment.rows_mut() {
            px[0] = ground[0];
            px[1] = ground[1];
            px[2] = ground[2];
        }
        Canvas {
            x0,
            y0,
            full_width,
            full_height,
            pigment,
            volume: Array2::zeros((h, w)),
            wetness: Array2::zeros((h, w)),
            height: Array2::zeros((h, w)),
            grain: Array2::zeros((h, w)),
            coverage: Array2::zeros((h, w)),
            depth: Array2::from_elem((h, w), f32::INFINITY),
        }
    }

    /// The whole frame canvas.
    pub fn new(config: &CanvasConfig, width: u32, height: u32) -> Canvas {
        Canvas::new_region(
            config,
            (0, 0, width as usize, height as usize),
            width,
            height,
        )
    }

    /// Rectangle width in pixels.
    pub fn width(&self) -> usize {
        self.volume.ncols()
    }

    /// Rectangle height in pixels.
    pub fn height_px(&self) -> usize {
        self.volume.nrows()
    }

    /// Absolute pixel bounds `(x0, y0, x1, y1)`, exclusive at the high end.
    pub fn bounds(&self) -> (i32, i32, i32, i32) {
        (
            self.x0,
            self.y0,
            self.x0 + self.width() as i32,
            self.y0 + self.height_px() as i32,
        )
    }

    /// Local `[row, col]` of absolute pixel `(x, y)`, or `None` outside the rectangle.
    #[inline]
    pub fn index(&self, x: i32, y: i32) -> Option<(usize, usize)> {
        let (lx, ly) = (x - self.x0, y - self.y0);
        if lx < 0 || ly < 0 || lx as usize >= self.width() || ly as usize >= self.height_px() {
            None
        } else {
            Some((ly as usize, lx as usize))
        }
    }

    /// The paint colour at local `(row, col)`.
    pub fn pigment_at(&self, r: usize, c: usize) -> Pigment {
        Pigment([
            self.pigment[[r, c, 0]],
            self.pigment[[r, c, 1]],
            self.pigment[[r, c, 2]],
        ])
    }

    /// Lays `d` onto absolute pixel `(x, y)`; ignored outside the rectangle.
    pub fn deposit(&mut self, x: i32, y: i32, d: &Deposit) {
        let Some((r, c)) = self.index(x, y) else {
            return;
        };
        let cov = d.coverage.clamp(0.0, 1.0);
        if !(cov > 0.0) {
            return;
        }
        let mixed = self.pigment_at(r, c).mix(d.pigment, cov).to_linear_rgb();
        for (k, v) in mixed.iter().enumerate() {
            self.pigment[[r, c, k]] = *v;
        }
        self.volume[[r, c]] += d.volume.max(0.0);
        self.height[[r, c]] += d.volume.max(0.0);
        self.wetness[[r, c]] = self.wetness[[r, c]].max(cov);
        let a = self.coverage[[r, c]];
        self.coverage[[r, c]] = a + (1.0 - a) * cov;
        if cov >= 0.5 {
            self.depth[[r, c]] = d.depth;
        }
    }

    /// Copies `tile`'s pixels into this canvas at the tile's position.
    pub fn blit(&mut self, tile: &Canvas) {
        let (tx0, ty0, tx1, ty1) = tile.bounds();
        for y in ty0..ty1 {
            for x in tx0..tx1 {
                let (Some((r, c)), Some((tr, tc))) = (self.index(x, y), tile.index(x, y)) else {
                    continue;
                };
                for k in 0..3 {
                    self.pigment[[r, c, k]] = tile.pigment[[tr, tc, k]];
                }
                self.volume[[r, c]] = tile.volume[[tr, tc]];
                self.wetness[[r, c]] = tile.wetness[[tr, tc]];
                self.height[[r, c]] = tile.height[[tr, tc]];
                self.grain[[r, c]] = tile.grain[[tr, tc]];
                self.coverage[[r, c]] = tile.coverage[[tr, tc]];
                self.depth[[r, c]] = tile.depth[[tr, tc]];
            }
        }
    }
}
