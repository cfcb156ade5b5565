//! Diffuse textures, decoded once to linear RGB and sampled bilinearly.

use std::path::Path;

use glam::Vec2;

use crate::color::srgb_to_linear;

/// A decoded texture in linear RGB.
#[derive(Clone, Debug)]
pub struct Texture {
    /// Width in texels.
    pub width: u32,
    /// Height in texels.
    pub height: u32,
    texels: Vec<[f32; 3]>,
}

impl Texture {
    /// Reads an image file (PNG, JPEG or TIFF, sRGB-encoded).
    pub fn load(path: &Path) -> Result<Texture, String> {
        // The decoded image, its RGB copy and the linear texels, reserved first so that
        // a texture the memory cannot hold is an error naming it, not an abort.
        if let Ok((w, h)) = image::image_dimensions(path) {
            crate::memory::reserve::<[f32; 4]>("texture", w as usize * h as usize)
                .map_err(|e| format!("{}: {e}", path.display()))?;
        }
        let img = image::open(path)
            .map_err(|e| format!("{}: cannot read texture: {e}", path.display()))?;
        Ok(Texture::from_image(&img))
    }

    /// Decodes an image held in memory (PNG, JPEG or TIFF, sRGB-encoded), such as one
    /// embedded in a GLB file.
    pub fn decode(bytes: &[u8]) -> Result<Texture, String> {
        let img =
            image::load_from_memory(bytes).map_err(|e| format!("cannot decode image: {e}"))?;
        Ok(Texture::from_image(&img))
    }

    /// Reads an image file of data (a reference map: flow, width, mask…), decoding every
    /// channel linearly as byte / 255 (16-bit images as value / 65535), with no sRGB curve.
    pub fn load_linear(path: &Path) -> Result<Texture, String> {
        let img =
            image::open(path).map_err(|e| format!("{}: cannot read image: {e}", path.display()))?;
        let rgb = img.to_rgb32f();
        Ok(Texture {
            width: rgb.width(),
            height: rgb.height(),
            texels: rgb.pixels().map(|p| p.0).collect(),
        })
    }

    fn from_image(img: &image::DynamicImage) -> Texture {
        let rgb = img.to_rgb8();
        let lut: Vec<f32> = (0..256).map(|c| srgb_to_linear(c as f32 / 255.0)).collect();
        Texture {
            width: rgb.width(),
            height: rgb.height(),
            texels: rgb.pixels().map(|p| p.0.map(|c| lut[c as usize])).collect(),
        }
    }

    /// A copy with every texel multiplied by `factor` (a glTF `baseColorFactor`).
    pub fn tinted(&self, factor: [f32; 3]) -> Texture {
        Texture {
            texels: self
                .texels
                .iter()
                .map(|t| std::array::from_fn(|k| t[k] * factor[k]))
                .collect(),
            ..self.clone()
        }
    }

    /// Bytes of its texels.
    pub fn bytes(&self) -> usize {
        std::mem::size_of_val(self.texels.as_slice())
    }

    /// A texture from linear texels, row-major from the top row.
    pub fn from_texels(width: u32, height: u32, texels: Vec<[f32; 3]>) -> Texture {
        assert_eq!(texels.len(), (width * height) as usize);
        Texture {
            width,
            height,
            texels,
        }
    }

    /// Bilinear sample at OBJ texture coordinates (`v` = 0 at the bottom), wrapping.
    pub fn sample(&self, uv: Vec2) -> [f32; 3] {
        let (w, h) = (self.width as i64, self.height as i64);
        let x = uv.x.rem_euclid(1.0) * w as f32 - 0.5;
        let y = (1.0 - uv.y.rem_euclid(1.0)) * h as f32 - 0.5;
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = (x - x0, y - y0);
        let at = |xi: i64, yi: i64| self.texels[(yi.rem_euclid(h) * w + xi.rem_euclid(w)) as usize];
        let (xi, yi) = (x0 as i64, y0 as i64);
        let (a, b, c, d) = (
            at(xi, yi),
            at(xi + 1, yi),
            at(xi, yi + 1),
            at(xi + 1, yi + 1),
        );
        std::array::from_fn(|k| {
            let top = a[k] + (b[k] - a[k]) * fx;
            let bot = c[k] + (d[k] - c[k]) * fx;
            top + (bot - top) * fy
        })
    }
}
