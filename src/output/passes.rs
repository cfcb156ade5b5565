//! The render passes of one frame, ready to encode.
//!
//! [`FramePasses`] gathers, from a painted canvas and the shade pass, every per-pixel
//! layer a frame file can carry. It holds values only; it neither shades (that is
//! [`crate::shade`]) nor encodes (see [`super::png`] and [`super::exr`]).

use std::path::Path;

use ndarray::{Array2, Array3};

use super::error::OutputError;
use super::ids::ObjectPasses;
use crate::canvas::Canvas;
use crate::shade::{self, ShadeConfig, ShadeError};

/// Every pass of one frame, in the canvas rectangle's local `[row, col]` layout.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FramePasses {
    /// Absolute x of the rectangle's left column (the EXR data window origin).
    pub x0: i32,
    /// Absolute y of the rectangle's top row.
    pub y0: i32,
    /// Full frame width in pixels (the EXR display window).
    pub full_width: u32,
    /// Full frame height in pixels.
    pub full_height: u32,
    /// Shaded linear RGB of the canvas as seen (paint over ground), `[h, w, 3]`.
    pub rgb: Array3<f32>,
    /// Paint coverage in `[0, 1]`, `[h, w]`.
    pub alpha: Array2<f32>,
    /// Camera depth of the painted surface, `f32::INFINITY` where bare, `[h, w]`.
    pub depth: Array2<f32>,
    /// Paint height (height units, grain excluded), `[h, w]`.
    pub height: Array2<f32>,
    /// Unit impasto normals `(N.x, N.y, N.z)`, x right, y up, z to viewer, `[h, w, 3]`.
    pub normal: Array3<f32>,
    /// Optional motion to the next frame in pixels, `[h, w, 2]` holding
    /// `(motion.x, motion.y)` with x to the right and y **down** (image rows, the
    /// convention `impasto coherence` reads).
    pub motion: Option<Array3<f32>>,
    /// Optional object and stroke ids and per-object mattes (see [`ObjectPasses`]);
    /// none by default.
    pub objects: ObjectPasses,
    /// The straight (un-associated) colour an RGBA PNG stores, `[h, w, 3]` (see
    /// [`FramePasses::set_straight`]); when `None`, an RGBA PNG stores `rgb`, the canvas
    /// as seen. Default: `None`.
    pub png_rgb: Option<Array3<f32>>,
}

impl FramePasses {
    /// Shades `canvas` and collects its passes (no motion).
    pub fn from_canvas(canvas: &Canvas, cfg: &ShadeConfig) -> Result<FramePasses, ShadeError> {
        let mut passes = FramePasses::default();
        passes.refill(canvas, cfg)?;
        Ok(passes)
    }

    /// Shades `canvas` and collects its passes (no motion, no object passes) into this
    /// frame's buffers (a finished frame's, in a batch render), reusing each whose shape
    /// fits instead of allocating and page-faulting five full-frame arrays again.
    pub fn refill(&mut self, canvas: &Canvas, cfg: &ShadeConfig) -> Result<(), ShadeError> {
        let mut shaded = shade::Shaded {
            rgb: std::mem::take(&mut self.rgb),
            normal: std::mem::take(&mut self.normal),
        };
        shade::shade_into(canvas, cfg, &mut shaded)?;
        (self.rgb, self.normal) = (shaded.rgb, shaded.normal);
        for (dst, src) in [
            (&mut self.alpha, &canvas.coverage),
            (&mut self.depth, &canvas.depth),
            (&mut self.height, &canvas.height),
        ] {
            if dst.dim() == src.dim() {
                dst.assign(src);
            } else {
                *dst = Array2::zeros((0, 0));
                crate::memory::reserve::<f32>("frame pass", src.len())?;
                *dst = src.clone();
            }
        }
        (self.x0, self.y0) = (canvas.x0, canvas.y0);
        (self.full_width, self.full_height) = (canvas.full_width, canvas.full_height);
        self.motion = None;
        self.objects.clear();
        self.png_rgb = None;
        Ok(())
    }

    /// Sets [`FramePasses::png_rgb`] to the straight colour of `canvas`, the canvas these
    /// passes were shaded from with `cfg`, painted on a ground of linear RGB `ground`
    /// (see [`shade::straight_rgb`]).
    pub fn set_straight(
        &mut self,
        canvas: &Canvas,
        cfg: &ShadeConfig,
        ground: [f32; 3],
    ) -> Result<(), ShadeError> {
        let mut out = self.png_rgb.take().unwrap_or_default();
        shade::straight_rgb(canvas, cfg, ground, (&self.rgb, &self.normal), &mut out)?;
        self.png_rgb = Some(out);
        Ok(())
    }

    /// Width in pixels.
    pub fn width(&self) -> usize {
        self.alpha.ncols()
    }

    /// Height in pixels.
    pub fn height_px(&self) -> usize {
        self.alpha.nrows()
    }

    /// Checks that every pass has the frame's shape; `path` names the output in errors.
    pub fn check(&self, path: &Path) -> Result<(), OutputError> {
        let (h, w) = self.alpha.dim();
        let mut bad = Vec::new();
        if self.rgb.dim() != (h, w, 3) {
            bad.push(format!("rgb is {:?}", self.rgb.dim()));
        }
        if self.depth.dim() != (h, w) {
            bad.push(format!("depth is {:?}", self.depth.dim()));
        }
        if self.height.dim() != (h, w) {
            bad.push(format!("height is {:?}", self.height.dim()));
        }
        if self.normal.dim() != (h, w, 3) {
            bad.push(format!("normal is {:?}", self.normal.dim()));
        }
        if let Some(m) = &self.motion {
            if m.dim() != (h, w, 2) {
                bad.push(format!("motion is {:?}", m.dim()));
            }
        }
        if let Some(p) = &self.png_rgb {
            if p.dim() != (h, w, 3) {
                bad.push(format!("png_rgb is {:?}", p.dim()));
            }
        }
        let o = &self.objects;
        for (name, id) in [("object id", &o.object_id), ("stroke id", &o.stroke_id)] {
            if let Some(a) = id {
                if a.dim() != (h, w) {
                    bad.push(format!("{name} is {:?}", a.dim()));
                }
            }
        }
        if let Some(m) = &o.mattes {
            if m.dim() != (h, w, o.names.len()) {
                bad.push(format!(
                    "mattes are {:?} for {} objects",
                    m.dim(),
                    o.names.len()
                ));
            }
        }
        if !bad.is_empty() {
            return Err(OutputError::invalid(
                path,
                format!(
                    "render passes disagree on size: expected {h}×{w} (rgb/normal ×3, motion ×2), but {}",
                    bad.join(", ")
                ),
            ));
        }
        if w == 0 || h == 0 {
            return Err(OutputError::invalid(
                path,
                format!("empty frame {w}×{h}: expected at least 1×1 pixels"),
            ));
        }
        Ok(())
    }
}
