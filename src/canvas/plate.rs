//! The background plate: what lies under the paint instead of a flat ground.
//!
//! A [`Plate`] is a colour per canvas position: an image laid on the canvas (filled,
//! fitted or stretched), or a vertical gradient, or both (the gradient shows where a
//! fitted image leaves bands), over the canvas ground. It is a pure function of the
//! absolute pixel position and the full canvas size, so every tile of a frame agrees.
//! It knows nothing of files or strokes: the renderer decodes the image, and painted
//! background strokes sample [`Plate::color_at`] like the canvas does.

use crate::scene::PlateFit;

/// An image (linear RGB, row-major, top row first) laid on the canvas by `fit`.
#[derive(Clone, Debug, PartialEq)]
pub struct PlateImage {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Linear RGB per pixel, `width × height`.
    pub rgb: Vec<[f32; 3]>,
    /// How it is laid on the canvas.
    pub fit: PlateFit,
}

/// The colour under the paint at every canvas position.
#[derive(Clone, Debug, PartialEq)]
pub struct Plate {
    /// The image, if any.
    pub image: Option<PlateImage>,
    /// Linear `(top, bottom)` gradient colours, if any.
    pub gradient: Option<([f32; 3], [f32; 3])>,
    /// Linear colour where neither covers (the canvas ground).
    pub ground: [f32; 3],
}

impl Plate {
    /// The colour at canvas position `(x, y)` in pixels (pixel centres at half-integers)
    /// of a `w × h` canvas.
    pub fn color_at(&self, x: f32, y: f32, w: u32, h: u32) -> [f32; 3] {
        let (w, h) = (w.max(1) as f32, h.max(1) as f32);
        if let Some(img) = &self.image {
            if let Some(c) = img.sample(x / w, y / h, w / h) {
                return c;
            }
        }
        match self.gradient {
            Some((top, bottom)) => {
                let t = (y / h).clamp(0.0, 1.0);
                std::array::from_fn(|k| top[k] + (bottom[k] - top[k]) * t)
            }
            None => self.ground,
        }
    }
}

impl PlateImage {
    /// Bilinear sample at canvas fraction `(u, v)` of a canvas of aspect `aspect`
    /// (width / height); `None` outside a fitted image.
    fn sample(&self, u: f32, v: f32, aspect: f32) -> Option<[f32; 3]> {
        let (iw, ih) = (self.width.max(1) as f32, self.height.max(1) as f32);
        let image_aspect = iw / ih;
        // The image's extent in canvas fractions, centred.
        let (sx, sy) = match self.fit {
            PlateFit::Stretch => (1.0, 1.0),
            PlateFit::Fill if image_aspect > aspect => (image_aspect / aspect, 1.0),
            PlateFit::Fill => (1.0, aspect / image_aspect),
            PlateFit::Fit if image_aspect > aspect => (1.0, aspect / image_aspect),
            PlateFit::Fit => (image_aspect / aspect, 1.0),
        };
        let iu = (u - 0.5) / sx + 0.5;
        let iv = (v - 0.5) / sy + 0.5;
        if !(0.0..=1.0).contains(&iu) || !(0.0..=1.0).contains(&iv) {
            return None;
        }
        let fx = (iu * iw - 0.5).clamp(0.0, iw - 1.0);
        let fy = (iv * ih - 0.5).clamp(0.0, ih - 1.0);
        let (x0, y0) = (fx.floor() as usize, fy.floor() as usize);
        let (x1, y1) = (
            (x0 + 1).min(self.width as usize - 1),
            (y0 + 1).min(self.height as usize - 1),
        );
        let (tx, ty) = (fx - x0 as f32, fy - y0 as f32);
        let at = |x: usize, y: usize| self.rgb[y * self.width as usize + x];
        let (a, b, c, d) = (at(x0, y0), at(x1, y0), at(x0, y1), at(x1, y1));
        Some(std::array::from_fn(|k| {
            let top = a[k] + (b[k] - a[k]) * tx;
            let bottom = c[k] + (d[k] - c[k]) * tx;
            top + (bottom - top) * ty
        }))
    }
}
