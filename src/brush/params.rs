//! The brush parameter table.
//!
//! Every brush parameter is declared exactly once, in the `brush_params!` invocation
//! below, with its name, unit, range, default and meaning (the libmypaint approach). The
//! [`BrushParams`] struct, its `Default`, the TOML field names, range validation and the
//! generated documentation all come from that one declaration. No brush model may keep
//! a tunable in a private constant: if it changes the look, it belongs in this table.

use serde::{Deserialize, Serialize};

/// The static description of one brush parameter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParamSpec {
    /// The TOML key.
    pub name: &'static str,
    /// Unit, for docs.
    pub unit: &'static str,
    /// Smallest allowed value (inclusive).
    pub min: f32,
    /// Largest allowed value (inclusive).
    pub max: f32,
    /// Value used when a preset omits the key.
    pub default: f32,
    /// What the parameter does.
    pub doc: &'static str,
}

macro_rules! brush_params {
    ($( $(#[doc = $doc:literal])+ $name:ident : $unit:literal, [$min:expr, $max:expr], $default:expr; )+) => {
        /// All tunable brush parameters; see [`PARAMS`] for units and ranges.
        #[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
        #[serde(deny_unknown_fields, default)]
        pub struct BrushParams {
            $( $(#[doc = $doc])+ pub $name: f32, )+
        }

        impl Default for BrushParams {
            fn default() -> Self {
                BrushParams { $( $name: $default, )+ }
            }
        }

        /// The parameter table: one row per field of [`BrushParams`], in declaration order.
        pub const PARAMS: &[ParamSpec] = &[
            $( ParamSpec {
                name: stringify!($name),
                unit: $unit,
                min: $min,
                max: $max,
                default: $default,
                doc: concat!($($doc),+),
            }, )+
        ];

        impl BrushParams {
            /// `(name, value)` for every parameter, in table order.
            pub fn values(&self) -> Vec<(&'static str, f32)> {
                vec![ $( (stringify!($name), self.$name), )+ ]
            }
        }
    };
}

brush_params! {
    /// How round the stroke's ends are: the footprint narrows along a circle over the last half-width of the path at each end, so 1 gives a round brush's tip and 0 a flat's square end (the bristle model).
    tip: "fraction", [0.0, 1.0], 1.0;
    /// Multiplies the stroke's projected width.
    width_scale: "factor", [0.05, 10.0], 1.0;
    /// Peak opacity of the paint film a full-pressure pass lays down.
    opacity: "fraction", [0.0, 1.0], 0.9;
    /// Edge hardness: 0 is a soft, feathered edge, 1 a crisp one.
    hardness: "fraction", [0.0, 1.0], 0.6;
    /// Share of the stroke length over which pressure tapers in at the start and out at the end.
    taper: "fraction of length", [0.0, 0.5], 0.15;
    /// Paint volume laid by a full-coverage pass, in height units (1 is a thick ridge).
    thickness: "height units", [0.0, 4.0], 0.3;
    /// Number of bristles across a 24 px brush (bristle model). The count scales with the square root of the width (a 96 px brush has twice as many, a 6 px one half), so bristles grow with the brush but more slowly: small strokes still show streaks and large ones get more, finer hairs instead of a magnified grid. At least 3, at most 256.
    bristles: "count at 24 px", [1.0, 256.0], 24.0;
    /// Bristle contact radius as a fraction of the spacing between neighbouring bristles (above 1 they overlap).
    bristle_radius: "fraction of spacing", [0.1, 4.0], 1.1;
    /// Mean paint load per bristle at the start of a stroke.
    load: "fraction", [0.0, 1.0], 0.8;
    /// Standard deviation of the per-bristle load (striations).
    load_jitter: "fraction", [0.0, 1.0], 0.2;
    /// Paint a bristle loses per pixel of travel at full contact, as a share of a full load.
    depletion: "1/px", [0.0, 1.0], 0.004;
    /// Share of its initial load a bristle keeps however far it travels: depletion slows as the bristle empties and stops at this share (0 is Strassmann's linear depletion, which runs dry).
    reserve: "fraction of load", [0.0, 1.0], 0.5;
    /// How far the footprint spreads under pressure: width at pressure p is `1 - spread + spread * p` of the full width.
    pressure_spread: "fraction", [0.0, 1.0], 0.5;
    /// Bristle stiffness: 1 moves as a rigid stamp, 0 lags and splays freely through curves.
    stiffness: "fraction", [0.0, 1.0], 0.6;
    /// How strongly bristles fan out sideways at the stroke's start and in curves.
    splay: "fraction of width", [0.0, 1.0], 0.15;
    /// How much the canvas grain breaks up light, dry passes (0 ignores the grain).
    grain_response: "fraction", [0.0, 1.0], 0.5;
    /// Share of the wet paint under a bristle that it picks up and drags (smear).
    pickup: "fraction", [0.0, 1.0], 0.2;
    /// Wetness of freshly laid paint.
    wetness: "fraction", [0.0, 1.0], 0.8;
    /// Extra paint piled where the brush lifts, as a share of `thickness` (Painter's plow).
    plow: "fraction", [0.0, 2.0], 0.3;
    /// How strongly the deposited volume follows the individual bristles (ridges and grooves along the stroke): 0 is a flat film, 1 follows each bristle's profile.
    ridges: "fraction", [0.0, 1.0], 0.4;
    /// Value streaks: each bristle carries paint a little lighter or darker than the stroke's colour (unevenly mixed on the palette), its reflectance scaled by up to `1 ± streaks`, constant along the stroke and blended smoothly between neighbouring bristles.
    streaks: "fraction of reflectance", [0.0, 0.5], 0.0;
    /// Random lateral offset of each bristle from its even spacing, as a share of the spacing.
    bristle_jitter: "fraction of spacing", [0.0, 0.45], 0.3;
    /// Random variation of bristle radius, as a share of `bristle_radius`.
    radius_jitter: "fraction", [0.0, 0.9], 0.3;
    /// Random variation of each bristle's depletion rate, as a share of `depletion` (bristles run dry at different points: broken ends).
    depletion_jitter: "fraction", [0.0, 1.0], 0.4;
    /// How far a fully limp bristle trails behind the handle, as a share of the brush width; scaled by `1 - stiffness`. Lagging bristles cut in on the inside of curves.
    lag: "fraction of width", [0.0, 2.0], 0.5;
    /// How far full tilt shifts the contact sideways, as a share of the half-width; tilted bristles on the low side also press harder.
    tilt_shift: "fraction of half-width", [0.0, 1.0], 0.4;
    /// How deep into the grain a fully loaded bristle reaches at full pressure, in grain height units (the deepest valley of a strength-s grain is s deep). Lower pressure and load reach less deep, so only the peaks take paint.
    grain_fill: "grain height", [0.0, 2.0], 1.0;
    /// How quickly a bristle's coverage saturates with its load: coverage is `min(1, flow × load)`.
    flow: "1/load", [0.5, 50.0], 5.0;
    /// Share of the wet paint picked up under the brush that is lifted off the canvas (flattens wet paint; smear).
    lift: "fraction", [0.0, 1.0], 0.3;
    /// Share of the brush's own colour in the paint it lays; the rest is the paint already at the pixel, wet or dry, so a blender (low `tint`) tints bare ground only faintly and mostly works the paint that is there. 1 lays the loaded colour as it is.
    tint: "fraction", [0.0, 1.0], 1.0;
    /// Extra coverage near the stroke's edges where wet paint or ink pools (Lee's wet edge), as a share of the coverage.
    wet_edge: "fraction", [0.0, 1.0], 0.0;
}

impl BrushParams {
    /// These parameters for a canvas whose pixels are `k` times finer than the look's
    /// reference resolution (see `[canvas] reference_resolution`): the two parameters
    /// given per pixel, `bristles` (its count is quoted at a 24 px brush, so a brush
    /// `k` times wider on the canvas gets the bristles of one 24 px wide at the
    /// reference) and `depletion` (per pixel of travel), are rescaled so that the same
    /// stroke at any resolution has the same bristles and runs dry at the same point.
    /// `k = 1` returns the parameters unchanged.
    pub fn at_resolution(&self, k: f32) -> BrushParams {
        let mut p = self.clone();
        if k != 1.0 && k.is_finite() && k > 0.0 {
            p.bristles /= k.sqrt();
            p.depletion /= k;
        }
        p
    }

    /// Checks every value against its row of [`PARAMS`]; the error names the key.
    pub fn validate(&self) -> Result<(), String> {
        for ((name, v), spec) in self.values().into_iter().zip(PARAMS) {
            debug_assert_eq!(name, spec.name);
            if !v.is_finite() {
                return Err(format!(
                    "parameter `{name}` is {v}, expected a finite number"
                ));
            }
            if v < spec.min || v > spec.max {
                return Err(format!(
                    "parameter `{name}` = {v} is out of range [{}, {}] ({})",
                    spec.min, spec.max, spec.unit
                ));
            }
        }
        Ok(())
    }
}

/// The parameter table as a Markdown table (for `docs/brushes.md`).
pub fn markdown_table() -> String {
    let mut out =
        String::from("| parameter | unit | range | default | meaning |\n|---|---|---|---|---|\n");
    for p in PARAMS {
        out.push_str(&format!(
            "| `{}` | {} | [{}, {}] | {} | {} |\n",
            p.name,
            p.unit,
            p.min,
            p.max,
            p.default,
            p.doc.trim()
        ));
    }
    out
}

/// Parameters placed at `shares` (each in `[0, 1]`) of their ranges, in [`PARAMS`]
/// order, read through their TOML form as a preset file would be: for property tests
/// that sweep every parameter.
#[cfg(test)]
pub(crate) fn params_at_shares(shares: &[f32]) -> BrushParams {
    let toml: String = PARAMS
        .iter()
        .zip(shares)
        .map(|(p, u)| format!("{} = {}\n", p.name, p.min + u * (p.max - p.min)))
        .collect();
    toml::from_str(&toml).expect("in-range parameters")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_in_range() {
        BrushParams::default().validate().unwrap();
        for spec in PARAMS {
            assert!(
                spec.min <= spec.default && spec.default <= spec.max,
                "{}",
                spec.name
            );
            assert!(!spec.doc.is_empty());
        }
    }

    #[test]
    fn resolution_scales_only_the_per_pixel_parameters() {
        let p = BrushParams::default();
        assert_eq!(p.at_resolution(1.0).values(), p.values());
        let q = p.at_resolution(4.0);
        for ((name, a), (_, b)) in p.values().into_iter().zip(q.values()) {
            match name {
                "bristles" => assert_eq!(b, a / 2.0),
                "depletion" => assert_eq!(b, a / 4.0),
                _ => assert_eq!(a.to_bits(), b.to_bits(), "{name}"),
            }
        }
    }

    #[test]
    fn out_of_range_names_the_key() {
        let p = BrushParams {
            opacity: 1.5,
            ..Default::default()
        };
        let e = p.validate().unwrap_err();
        assert!(e.contains("`opacity`") && e.contains("[0, 1]"), "{e}");
    }
}
