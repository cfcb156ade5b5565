//! Reference maps, loaded: the images a layer's particles sample at their UV.
//!
//! [`LayerMaps::load`] reads a layer's maps (linear data, see
//! [`crate::mesh::Texture::load_linear`]) once, at scatter time, and checks that the mesh
//! has texture coordinates; its errors name the key path and the file. The scatterer
//! samples each map once per particle at its UV, so a map's effect is fixed per particle
//! over the shot, and the samples draw no random numbers but the density map's own keyed
//! one. Nothing here decides how a stroke is oriented on a frame (that is
//! [`crate::strokes`]) and nothing paints.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use glam::Vec2;

use crate::mesh::{Mesh, Texture};
use crate::scene::{MapSpec, Maps};

/// A map read from its file, with its factor range.
#[derive(Clone, Debug)]
pub struct LoadedMap {
    /// The image, linear.
    pub texture: Arc<Texture>,
    /// `range` of a width or length map (`[lo, hi]`); unused by the others.
    pub range: [f32; 2],
}

/// A layer's maps, loaded. All optional; the default has none.
#[derive(Clone, Debug, Default)]
pub struct LayerMaps {
    /// `orientation_map`.
    pub orientation: Option<LoadedMap>,
    /// `width_map`.
    pub width: Option<LoadedMap>,
    /// `length_map`.
    pub length: Option<LoadedMap>,
    /// `density_map`.
    pub density: Option<LoadedMap>,
    /// `mask_map`.
    pub mask: Option<LoadedMap>,
    /// Fade band of the mask around 0.5 (mask units); 0 removes particles below 0.5.
    pub mask_fade: f32,
}

impl LayerMaps {
    /// Loads `maps` (paths relative to `dir`) for a layer on `mesh`, with the mask's
    /// fade band `mask_fade`. `key` is the layer's key path (`objects[0] (spot)` or
    /// `objects[0] (spot).layers[1] (body)`), for errors; `cache` shares images between
    /// layers.
    pub fn load(
        key: &str,
        maps: &Maps,
        mask_fade: f32,
        mesh: &Mesh,
        dir: &Path,
        cache: &mut HashMap<PathBuf, Arc<Texture>>,
    ) -> Result<LayerMaps, String> {
        let mut out = LayerMaps {
            mask_fade,
            ..Default::default()
        };
        for (name, spec) in maps.named() {
            let path = dir.join(&spec.file);
            if mesh.uvs.is_none() {
                return Err(format!(
                    "{key}.{name}: `{}` is sampled at the particles' UVs, but {} has no texture coordinates (vt)",
                    spec.file,
                    mesh.source.display()
                ));
            }
            let texture = match cache.get(&path) {
                Some(t) => t.clone(),
                None => {
                    let t = Arc::new(Texture::load_linear(&path).map_err(|e| {
                        format!("{key}.{name}: cannot read the map `{}`: {e}", spec.file)
                    })?);
                    cache.insert(path, t.clone());
                    t
                }
            };
            let loaded = Some(LoadedMap {
                texture,
                range: MapSpec::factor_range(spec),
            });
            match name {
                "orientation_map" => out.orientation = loaded,
                "width_map" => out.width = loaded,
                "length_map" => out.length = loaded,
                "density_map" => out.density = loaded,
                _ => out.mask = loaded,
            }
        }
        Ok(out)
    }

    /// Whether any map is loaded.
    pub fn any(&self) -> bool {
        self.orientation.is_some()
            || self.width.is_some()
            || self.length.is_some()
            || self.density.is_some()
            || self.mask.is_some()
    }
}

/// The point's UV on face `t` of `mesh` at barycentric `bary` (the mesh has UVs).
pub(crate) fn uv_at(mesh: &Mesh, t: usize, bary: [f32; 3]) -> Option<Vec2> {
    let uvs = mesh.uvs.as_ref()?;
    let [a, b, c] = mesh.triangles[t];
    Some(uvs[a as usize] * bary[0] + uvs[b as usize] * bary[1] + uvs[c as usize] * bary[2])
}

impl LoadedMap {
    /// The red channel at `uv`.
    pub(crate) fn red(&self, uv: Vec2) -> f32 {
        self.texture.sample(uv)[0]
    }

    /// The size factor at `uv`: `lo + (hi − lo) · red`.
    pub(crate) fn factor(&self, uv: Vec2) -> f32 {
        let [lo, hi] = self.range;
        (lo + (hi - lo) * self.red(uv)).max(0.0)
    }

    /// The flow direction at `uv` in (U, V): `(2R − 1, 2G − 1)`, or zero where it is
    /// within 1/16 of no direction.
    pub(crate) fn flow(&self, uv: Vec2) -> [f32; 2] {
        let c = self.texture.sample(uv);
        let d = Vec2::new(2.0 * c[0] - 1.0, 2.0 * c[1] - 1.0);
        if d.length() < 1.0 / 16.0 {
            [0.0, 0.0]
        } else {
            d.into()
        }
    }
}
