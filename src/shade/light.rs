//! The gallery light: one directional light, Blinn–Phong, view straight at the canvas.
//!
//! [`Light`] turns a validated [`ShadeConfig`] into the vectors and factors the per-pixel
//! loop needs, so that loop does no trigonometry. It must stay a pure function of its
//! inputs: the same normal, albedo and coverage always give the same colour.

use super::config::ShadeConfig;

/// `x^e` for `e >= 0` by repeated squaring, inlined (the libm `powi` call is slow).
#[inline]
fn powi(mut x: f32, mut e: i32) -> f32 {
    let mut acc = 1.0;
    while e > 0 {
        if e & 1 == 1 {
            acc *= x;
        }
        x *= x;
        e >>= 1;
    }
    acc
}

/// Precomputed lighting terms (same axes as the normals: x right, y up, z to viewer).
#[derive(Clone, Copy, Debug)]
pub struct Light {
    /// Unit vector towards the light.
    pub l: [f32; 3],
    /// Unit Blinn half vector between `l` and the view `(0, 0, 1)`.
    pub h: [f32; 3],
    colour: [f32; 3],
    ambient: f32,
    diffuse: f32,
    specular: f32,
    gloss: f32,
    gloss_int: Option<i32>,
    /// The specular lobe's value on a flat surface, `h_z^gloss`, subtracted so that flat
    /// paint keeps its colour.
    flat_spec: f32,
    /// Whether the diffuse term is divided by `N_z` (see [`ShadeConfig::normalize_flat`]).
    linear: bool,
}

impl Light {
    /// The light described by `cfg` (assumed valid, see [`ShadeConfig::validate`]).
    pub fn new(cfg: &ShadeConfig) -> Light {
        let az = cfg.azimuth_deg.to_radians();
        let el = cfg.elevation_deg.to_radians();
        let l = [el.cos() * az.cos(), el.cos() * az.sin(), el.sin()];
        let hv = [l[0], l[1], l[2] + 1.0];
        let hn = (hv[0] * hv[0] + hv[1] * hv[1] + hv[2] * hv[2]).sqrt();
        let h = hv.map(|v| v / hn);
        let flat = if cfg.normalize_flat {
            l[2].max(1e-6)
        } else {
            1.0
        };
        let gloss_int =
            (cfg.gloss.fract() == 0.0 && cfg.gloss <= 4096.0).then_some(cfg.gloss as i32);
        let flat_spec = if cfg.normalize_flat {
            match gloss_int {
                Some(e) => powi(h[2], e),
                None => h[2].powf(cfg.gloss),
            }
        } else {
            0.0
        };
        Light {
            l,
            h,
            colour: cfg.light_color,
            ambient: cfg.ambient,
            diffuse: cfg.diffuse / flat,
            specular: cfg.specular,
            gloss: cfg.gloss,
            gloss_int,
            flat_spec,
            linear: cfg.normalize_flat,
        }
    }

    /// The diffuse factor of a pixel whose unit normal has `N·L = ndl` and z component
    /// `nz`: `max(N·L, 0)`, or, with `normalize_flat`, `max(N·L / N_z, 0)`, which is
    /// `L_z − ∇h·L_xy` (the slope enters linearly, so a ridge's lit and unlit flanks
    /// cancel and a stroke keeps its mean colour).
    #[inline(always)]
    fn lambert(&self, ndl: f32, nz: f32) -> f32 {
        if self.linear {
            (ndl / nz.max(1e-6)).max(0.0)
        } else {
            ndl.max(0.0)
        }
    }

    /// The diffuse factor `k` limited so that brightening does not push the albedo's
    /// largest channel past 1: a clipped channel would shift the hue (a lit yellow
    /// turning green). A factor at or below 1 is kept as it is.
    #[inline(always)]
    fn keep_hue(k: f32, albedo: [f32; 3]) -> f32 {
        let top = albedo[0].max(albedo[1]).max(albedo[2]);
        if k > 1.0 && top * k > 1.0 {
            (1.0 / top).max(1.0)
        } else {
            k
        }
    }

    /// Shades one row: `n` and `albedo` interleaved (3 values a pixel), `cov` one a
    /// pixel, into `out` (3 a pixel). `k`, `s` and `acc` are scratch rows of `cov.len()`
    /// values.
    /// Gives bit for bit what [`Light::shade`] gives per pixel; it is only laid out
    /// so the compiler can vectorise it.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn shade_row(
        &self,
        n: &[f32],
        albedo: &[f32],
        cov: &[f32],
        out: &mut [f32],
        k: &mut [f32],
        s: &mut [f32],
        acc: &mut [f32],
    ) {
        let [l0, l1, l2] = self.l;
        let [h0, h1, h2] = self.h;
        for ((n, k), s) in n.chunks_exact(3).zip(k.iter_mut()).zip(s.iter_mut()) {
            *s = (n[0] * h0 + n[1] * h1 + n[2] * h2).max(0.0);
            *k =
                self.ambient + self.diffuse * self.lambert(n[0] * l0 + n[1] * l1 + n[2] * l2, n[2]);
        }
        match self.gloss_int {
            Some(mut e) => {
                // Repeated squaring across the row: the same products as `powi`.
                acc.fill(1.0);
                while e > 0 {
                    if e & 1 == 1 {
                        acc.iter_mut().zip(s.iter()).for_each(|(a, x)| *a *= x);
                    }
                    s.iter_mut().for_each(|x| *x *= *x);
                    e >>= 1;
                }
                s.copy_from_slice(acc);
            }
            None => s.iter_mut().for_each(|x| *x = x.powf(self.gloss)),
        }
        for (s, c) in s.iter_mut().zip(cov) {
            *s = (*s - self.flat_spec).max(0.0) * (self.specular * c.clamp(0.0, 1.0));
        }
        let [c0, c1, c2] = self.colour;
        for (((o, a), k), s) in out
            .chunks_exact_mut(3)
            .zip(albedo.chunks_exact(3))
            .zip(k.iter())
            .zip(s.iter())
        {
            let k = Self::keep_hue(*k, [a[0], a[1], a[2]]);
            o[0] = c0 * (a[0] * k + s);
            o[1] = c1 * (a[1] * k + s);
            o[2] = c2 * (a[2] * k + s);
        }
    }

    /// Shaded linear RGB of a pixel with unit normal `n`, albedo `rgb` and paint
    /// coverage `cov` (which weights the specular term).
    #[inline]
    pub fn shade(&self, n: [f32; 3], rgb: [f32; 3], cov: f32) -> [f32; 3] {
        let ndl = n[0] * self.l[0] + n[1] * self.l[1] + n[2] * self.l[2];
        let ndh = (n[0] * self.h[0] + n[1] * self.h[1] + n[2] * self.h[2]).max(0.0);
        let k = self.ambient + self.diffuse * self.lambert(ndl, n[2]);
        let p = match self.gloss_int {
            Some(e) => powi(ndh, e),
            None => ndh.powf(self.gloss),
        };
        let s = (p - self.flat_spec).max(0.0) * (self.specular * cov.clamp(0.0, 1.0));
        let k = Self::keep_hue(k, rgb);
        [
            self.colour[0] * (rgb[0] * k + s),
            self.colour[1] * (rgb[1] * k + s),
            self.colour[2] * (rgb[2] * k + s),
        ]
    }
}
