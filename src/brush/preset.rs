//! Brush presets: named, data-driven brushes stored as TOML in `brushes/`.
//!
//! A preset picks a brush model, sets parameters from the [`PARAMS`](super::params::PARAMS)
//! table and names the Corel Painter variants it stands in for. The presets shipped in
//! `brushes/` are compiled into the binary, so a fresh clone renders without knowing where
//! its data lives; a scene may add its own preset files on top.
//!
//! This module parses and validates; it never paints.

use std::collections::BTreeMap;
use std::path::Path;

use serde::{Deserialize, Serialize};

use super::params::BrushParams;

/// Errors from reading a preset.
#[derive(Debug, thiserror::Error)]
pub enum PresetError {
    /// The file could not be read.
    #[error("{path}: cannot read brush preset: {source}")]
    Io {
        /// The preset file.
        path: String,
        /// The cause.
        source: std::io::Error,
    },
    /// The TOML is malformed, has an unknown key, or a value is out of range.
    #[error("{path}: invalid brush preset: {message}")]
    Invalid {
        /// The preset file.
        path: String,
        /// What was wrong, with the key or line.
        message: String,
    },
    /// A preset name no library holds.
    #[error("unknown brush preset `{name}`; available presets: {available}")]
    Unknown {
        /// The name asked for.
        name: String,
        /// Comma-separated known names.
        available: String,
    },
}

/// A Corel Painter brush variant: its category and variant name, as Painter's scripts
/// write them (`variant "Artists' Oils" "Blender Bristle"`).
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PainterVariant {
    /// Painter brush category, e.g. `Oils`.
    pub category: String,
    /// Variant within the category, e.g. `Round Camelhair`.
    pub variant: String,
}

/// A named brush.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BrushPreset {
    /// Preset name, as scenes refer to it (`round-oil`).
    pub name: String,
    /// One line on what it looks like.
    #[serde(default)]
    pub description: String,
    /// Brush model name (`stamp`, `bristle`, …).
    pub model: String,
    /// Painter variants this preset stands in for; the first is used when exporting scripts.
    #[serde(default)]
    pub painter: Vec<PainterVariant>,
    /// Parameter values; omitted keys take their table defaults.
    #[serde(default)]
    pub params: BrushParams,
}

impl BrushPreset {
    /// Parses a preset from TOML text; `path` is used in error messages.
    pub fn from_toml(text: &str, path: &str) -> Result<BrushPreset, PresetError> {
        let preset: BrushPreset = toml::from_str(text).map_err(|e| PresetError::Invalid {
            path: path.to_string(),
            message: e.to_string().trim_end().to_string(),
        })?;
        preset.validate(path)?;
        Ok(preset)
    }

    /// Reads and parses a preset file.
    pub fn from_file(path: &Path) -> Result<BrushPreset, PresetError> {
        let text = std::fs::read_to_string(path).map_err(|source| PresetError::Io {
            path: path.display().to_string(),
            source,
        })?;
        BrushPreset::from_toml(&text, &path.display().to_string())
    }

    /// The preset as TOML text.
    pub fn to_toml(&self) -> String {
        toml::to_string(self).expect("a brush preset always serialises")
    }

    /// The preset as TOML with every parameter written out (defaults included) and
    /// annotated with its unit, range and meaning from the parameter table. It parses
    /// back to the same preset.
    pub fn to_documented_toml(&self) -> String {
        use std::fmt::Write;
        let q = |s: &str| toml::Value::String(s.to_string()).to_string();
        let mut out = String::new();
        let _ = writeln!(out, "name = {}", q(&self.name));
        let _ = writeln!(out, "description = {}", q(&self.description));
        let _ = writeln!(out, "model = {}", q(&self.model));
        for v in &self.painter {
            let _ = writeln!(out, "\n[[painter]]");
            let _ = writeln!(out, "category = {}", q(&v.category));
            let _ = writeln!(out, "variant = {}", q(&v.variant));
        }
        let _ = writeln!(out, "\n[params]");
        for ((name, value), spec) in self.params.values().into_iter().zip(super::PARAMS) {
            let _ = writeln!(
                out,
                "# {} [{}, {}], default {}: {}",
                spec.unit,
                spec.min,
                spec.max,
                spec.default,
                spec.doc.trim()
            );
            let _ = writeln!(out, "{name} = {value:?}");
        }
        out
    }

    fn validate(&self, path: &str) -> Result<(), PresetError> {
        let invalid = |message: String| PresetError::Invalid {
            path: path.to_string(),
            message,
        };
        if self.name.trim().is_empty() {
            return Err(invalid("`name` must not be empty".into()));
        }
        if super::model_by_name(&self.model).is_none() {
            return Err(invalid(format!(
                "`model` = \"{}\" is not a brush model; expected one of: {}",
                self.model,
                super::model_names().join(", ")
            )));
        }
        self.params
            .validate()
            .map_err(|m| invalid(format!("[params] {m}")))
    }
}

/// The preset files shipped in `brushes/`, compiled in.
const BUILTIN: &[(&str, &str)] = &[
    (
        "brushes/blender.toml",
        include_str!("../../brushes/blender.toml"),
    ),
    (
        "brushes/dry-brush.toml",
        include_str!("../../brushes/dry-brush.toml"),
    ),
    (
        "brushes/flat-oil.toml",
        include_str!("../../brushes/flat-oil.toml"),
    ),
    (
        "brushes/impasto.toml",
        include_str!("../../brushes/impasto.toml"),
    ),
    (
        "brushes/oil-blender.toml",
        include_str!("../../brushes/oil-blender.toml"),
    ),
    (
        "brushes/round-oil.toml",
        include_str!("../../brushes/round-oil.toml"),
    ),
    (
        "brushes/stamp.toml",
        include_str!("../../brushes/stamp.toml"),
    ),
    ("brushes/sumi.toml", include_str!("../../brushes/sumi.toml")),
];

/// A set of presets by name.
#[derive(Clone, Debug, Default)]
pub struct PresetLibrary {
    presets: BTreeMap<String, BrushPreset>,
}

impl PresetLibrary {
    /// The presets shipped with impasto.
    pub fn builtin() -> PresetLibrary {
        let mut lib = PresetLibrary::default();
        for (path, text) in BUILTIN {
            let p = BrushPreset::from_toml(text, path)
                .unwrap_or_else(|e| panic!("built-in preset is invalid: {e}"));
            lib.insert(p);
        }
        lib
    }

    /// Adds or replaces a preset.
    pub fn insert(&mut self, preset: BrushPreset) {
        self.presets.insert(preset.name.clone(), preset);
    }

    /// Adds every `*.toml` in `dir` (sorted by file name, later files win).
    pub fn load_dir(&mut self, dir: &Path) -> Result<(), PresetError> {
        let io = |source| PresetError::Io {
            path: dir.display().to_string(),
            source,
        };
        let mut files: Vec<_> = std::fs::read_dir(dir)
            .map_err(io)?
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|e| e == "toml"))
            .collect();
        files.sort();
        for f in files {
            self.insert(BrushPreset::from_file(&f)?);
        }
        Ok(())
    }

    /// The preset called `name`.
    pub fn get(&self, name: &str) -> Result<&BrushPreset, PresetError> {
        self.presets.get(name).ok_or_else(|| PresetError::Unknown {
            name: name.to_string(),
            available: self.names().join(", "),
        })
    }

    /// All preset names, sorted.
    pub fn names(&self) -> Vec<String> {
        self.presets.keys().cloned().collect()
    }

    /// All presets, sorted by name.
    pub fn iter(&self) -> impl Iterator<Item = &BrushPreset> {
        self.presets.values()
    }
}
