//! Reference maps in the scene file: which image drives which stroke attribute.
//!
//! Only the description and its checks; the images are read by
//! [`crate::particles::maps`].

use serde::{Deserialize, Serialize};

/// A reference map: an image sampled at the particle's UV (OBJ convention, `v` = 0 at the
/// bottom of the image, wrapping). Maps are data, not colour: every channel is read
/// linearly, byte / 255, with no sRGB decoding. The mesh must have texture coordinates.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MapSpec {
    /// Image file (PNG, JPEG or TIFF), relative to the scene. Required.
    pub file: String,
    /// For `width_map` and `length_map` only: the multiplier at red = 0 and at red = 1,
    /// linear in between (`factor = lo + (hi − lo) · red`), each ≥ 0. Default `[0, 2]`,
    /// so red 0.5 (byte 128) leaves the size unchanged.
    #[serde(default)]
    pub range: Option<[f32; 2]>,
}

impl MapSpec {
    /// The `range`, or its default.
    pub fn factor_range(&self) -> [f32; 2] {
        self.range.unwrap_or([0.0, 2.0])
    }
}

/// The reference maps of an object or a layer. All optional.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Maps {
    /// `orientation_map`.
    pub orientation: Option<MapSpec>,
    /// `width_map`.
    pub width: Option<MapSpec>,
    /// `length_map`.
    pub length: Option<MapSpec>,
    /// `density_map`.
    pub density: Option<MapSpec>,
    /// `mask_map`.
    pub mask: Option<MapSpec>,
}

impl Maps {
    /// `(key, map)` for every map that is set.
    pub fn named(&self) -> Vec<(&'static str, &MapSpec)> {
        [
            ("orientation_map", &self.orientation),
            ("width_map", &self.width),
            ("length_map", &self.length),
            ("density_map", &self.density),
            ("mask_map", &self.mask),
        ]
        .into_iter()
        .filter_map(|(k, m)| m.as_ref().map(|m| (k, m)))
        .collect()
    }

    /// Whether any map is set.
    pub fn any(&self) -> bool {
        !self.named().is_empty()
    }
}

pub(crate) fn validate_maps(key: &str, maps: &Maps, errs: &mut Vec<String>) {
    for (n, m) in maps.named() {
        if m.file.trim().is_empty() {
            errs.push(format!("{key}.{n}.file: must not be empty"));
        }
        let sized = n == "width_map" || n == "length_map";
        match m.range {
            Some(_) if !sized => {
                errs.push(format!(
                    "{key}.{n}.range: only `width_map` and `length_map` take a range"
                ));
            }
            Some([lo, hi]) if !(lo >= 0.0 && hi >= 0.0 && lo.is_finite() && hi.is_finite()) => errs
                .push(format!(
                    "{key}.{n}.range: [{lo}, {hi}] must be finite numbers ≥ 0"
                )),
            _ => {}
        }
    }
}
