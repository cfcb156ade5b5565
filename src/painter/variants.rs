//! Which impasto brush preset paints a Painter variant.
//!
//! A recording names its brushes as Painter variants (`"Artists' Oils" "Blender Bristle"`).
//! Replay needs an impasto preset for each. The rules, first match wins (names compare
//! case-insensitively, with typographic apostrophes read as `'`):
//!
//! 1. the user's brush map, `[variants."Category"]` `"Variant" = "preset"`;
//! 2. the user's brush map, `[categories]` `"Category" = "preset"`;
//! 3. a preset in the library whose own `[[painter]]` list names this exact variant
//!    (this is what makes exported scripts replay with the presets they came from);
//! 4. the built-in keyword rules on the variant name ([`KEYWORD_RULES`]);
//! 5. the built-in category table ([`CATEGORY_TABLE`]);
//! 6. the user's `default`, else [`DEFAULT_PRESET`].
//!
//! If the chosen preset is not in the library, the user's `missing` preset stands in for
//! it when given; otherwise replay stops with an error naming the variant, the preset and
//! the rule. This module only chooses names; it never paints.

use std::collections::BTreeMap;
use std::path::Path;

use serde::Deserialize;

use super::PainterError;
use crate::brush::PresetLibrary;

/// The preset for variants no rule maps, unless the brush map sets `default`.
pub const DEFAULT_PRESET: &str = "round-oil";

/// Built-in category → preset table (rule 5).
pub const CATEGORY_TABLE: &[(&str, &str)] = &[
    ("Oils", "round-oil"),
    ("Artists' Oils", "round-oil"),
    ("Real Bristle Brushes", "round-oil"),
    ("Thick Paint", "impasto"),
    ("Impasto", "impasto"),
    ("Palette Knives", "impasto"),
    ("F-X", "impasto"),
    ("Acrylics", "flat-oil"),
    ("Gouache", "flat-oil"),
    ("Chalk", "dry-brush"),
    ("Chalk & Crayons", "dry-brush"),
    ("Pastels", "dry-brush"),
    ("Oil Pastels", "dry-brush"),
    ("Dry Media", "dry-brush"),
    ("Blenders", "blender"),
    ("Watercolor", "sumi"),
    ("Digital Watercolor", "sumi"),
    ("Real Watercolor", "sumi"),
    ("Sumi-e", "sumi"),
    ("Pencils", "stamp"),
    ("Pens", "stamp"),
    ("Markers", "stamp"),
    ("Felt Pens", "stamp"),
    ("Airbrushes", "stamp"),
];

/// Built-in rules on words in the variant name (rule 4): `(word, preset)`, checked in
/// order against the lower-cased variant name.
pub const KEYWORD_RULES: &[(&str, &str)] = &[
    ("blend", "blender"),
    ("impasto", "impasto"),
    ("knife", "impasto"),
    ("thick", "impasto"),
    ("dry", "dry-brush"),
    ("sumi", "sumi"),
    ("flat", "flat-oil"),
];

/// A user's brush map, read from TOML. Unknown keys are errors.
///
/// ```toml
/// default = "round-oil"      # rule 6
/// missing = "stamp"          # stands in for presets the library lacks
/// [categories]
/// "F-X" = "impasto"
/// [variants."Artists' Oils"]
/// "Blender Bristle" = "blender"
/// ```
#[derive(Clone, Debug, Default, PartialEq, Eq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BrushMap {
    /// Preset for variants no other rule maps. Default: none ([`DEFAULT_PRESET`]).
    #[serde(default)]
    pub default: Option<String>,
    /// Preset used in place of a mapped preset the library does not hold. Default: none
    /// (a missing preset is an error).
    #[serde(default)]
    pub missing: Option<String>,
    /// Category → preset. Default: empty.
    #[serde(default)]
    pub categories: BTreeMap<String, String>,
    /// Category → variant → preset. Default: empty.
    #[serde(default)]
    pub variants: BTreeMap<String, BTreeMap<String, String>>,
}

/// A mapping decision.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Resolved {
    /// The preset name, present in the library.
    pub preset: String,
    /// Which rule chose it, for reports.
    pub rule: String,
}

fn norm(s: &str) -> String {
    s.trim()
        .replace(['\u{2019}', '\u{2018}'], "'")
        .to_lowercase()
}

fn lookup<'m, V>(map: &'m BTreeMap<String, V>, key: &str) -> Option<&'m V> {
    let k = norm(key);
    map.iter().find(|(n, _)| norm(n) == k).map(|(_, v)| v)
}

impl BrushMap {
    /// Parses a brush map; `path` names the file in errors.
    pub fn from_toml(text: &str, path: &str) -> Result<BrushMap, PainterError> {
        toml::from_str(text).map_err(|e| PainterError::BrushMap {
            path: path.to_string(),
            message: e.to_string().trim_end().to_string(),
        })
    }

    /// Reads a brush-map file.
    pub fn from_file(path: &Path) -> Result<BrushMap, PainterError> {
        let text = std::fs::read_to_string(path).map_err(|e| PainterError::BrushMap {
            path: path.display().to_string(),
            message: format!("cannot read: {e}"),
        })?;
        BrushMap::from_toml(&text, &path.display().to_string())
    }

    /// The preset name and rule for `category`/`variant`, before checking the library.
    fn choose(&self, lib: &PresetLibrary, category: &str, variant: &str) -> (String, String) {
        if let Some(p) = lookup(&self.variants, category).and_then(|m| lookup(m, variant)) {
            return (p.clone(), "brush map [variants]".into());
        }
        if let Some(p) = lookup(&self.categories, category) {
            return (p.clone(), "brush map [categories]".into());
        }
        let (c, v) = (norm(category), norm(variant));
        if let Some(p) = lib.iter().find(|p| {
            p.painter
                .iter()
                .any(|pv| norm(&pv.category) == c && norm(&pv.variant) == v)
        }) {
            return (p.name.clone(), "the preset's own [[painter]] list".into());
        }
        if let Some((w, p)) = KEYWORD_RULES.iter().find(|(w, _)| v.contains(w)) {
            return (
                p.to_string(),
                format!("built-in rule: variant name contains \"{w}\""),
            );
        }
        if let Some((_, p)) = CATEGORY_TABLE.iter().find(|(n, _)| norm(n) == c) {
            return (
                p.to_string(),
                format!("built-in table: category \"{category}\""),
            );
        }
        match &self.default {
            Some(d) => (d.clone(), "brush map default".into()),
            None => (DEFAULT_PRESET.to_string(), "built-in default".into()),
        }
    }

    /// Resolves a variant to a preset the library holds. `line` is where the variant was
    /// first needed, for the error.
    pub fn resolve(
        &self,
        lib: &PresetLibrary,
        category: &str,
        variant: &str,
        line: u32,
    ) -> Result<Resolved, PainterError> {
        let (preset, rule) = self.choose(lib, category, variant);
        if lib.get(&preset).is_ok() {
            return Ok(Resolved { preset, rule });
        }
        if let Some(m) = self.missing.as_ref().filter(|m| lib.get(m).is_ok()) {
            return Ok(Resolved {
                preset: m.clone(),
                rule: format!("{rule} chose `{preset}`, which is missing; brush map `missing`"),
            });
        }
        Err(PainterError::MissingPreset(Box::new(
            super::MissingPreset {
                category: category.to_string(),
                variant: variant.to_string(),
                line,
                preset,
                rule,
                available: lib.names().join(", "),
            },
        )))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn required_categories_are_covered() {
        for c in [
            "Oils",
            "Artists' Oils",
            "Acrylics",
            "F-X",
            "Chalk",
            "Pencils",
            "Pens",
            "Airbrushes",
            "Watercolor",
        ] {
            assert!(CATEGORY_TABLE.iter().any(|(n, _)| *n == c), "{c}");
        }
    }

    #[test]
    fn rules_in_order() {
        let lib = PresetLibrary::builtin();
        let m = BrushMap::default();
        // The built-in stamp preset claims Pens / Smooth Round Pen itself.
        let r = m.choose(&lib, "pens", "Smooth Round Pen");
        assert_eq!(r.0, "stamp");
        assert!(r.1.contains("[[painter]]"));
        assert_eq!(
            m.choose(&lib, "Artists\u{2019} Oils", "Blender Bristle").0,
            "oil-blender"
        );
        assert_eq!(
            m.choose(&lib, "Blenders", "Soft Blender Stump").0,
            "blender"
        );
        assert_eq!(m.choose(&lib, "F-X", "Big Wet Luscious").0, "impasto");
        assert_eq!(m.choose(&lib, "Nowhere", "Nothing").0, DEFAULT_PRESET);
        let user = BrushMap::from_toml(
            "default = \"stamp\"\n[categories]\n\"f-x\" = \"a\"\n[variants.\"F-X\"]\n\"Big Wet Luscious\" = \"b\"\n",
            "m.toml",
        )
        .unwrap();
        assert_eq!(user.choose(&lib, "F-X", "Big Wet Luscious").0, "b");
        assert_eq!(user.choose(&lib, "F-X", "Other").0, "a");
        assert_eq!(user.choose(&lib, "Nowhere", "Nothing").0, "stamp");
    }
}
