//! `[[objects.layers]]`, resolved: how an object is painted in several passes.
//!
//! A layer is Meier's "layered particle system": its own particles, brush and stroke
//! attributes on the object's surface, painted in a global pass given by its `order`. A
//! layer's keys override the object's; a key it leaves out is the object's. That
//! resolution happens in one place, [`ObjectSpec::paint_layers`], which every consumer
//! (scatterer, stroke builder, budget estimate) goes through. An object without layers
//! is one implicit layer that is exactly the object, so its particles, strokes and ids
//! are what they were before layers existed.
//!
//! This module only describes and validates; it loads no image and makes no particle.

use super::maps::{validate_maps, MapSpec, Maps};
use super::object::{LayerSpec, ObjectSpec};

/// One paint layer of an object, resolved: the settings the scatterer and the stroke
/// builder use.
#[derive(Clone, Debug)]
pub struct PaintLayer {
    /// The layer's name; `None` for the implicit layer of an object without layers.
    pub name: Option<String>,
    /// Global painting pass.
    pub order: i64,
    /// The object's spec with the layer's keys applied (its `layers` emptied).
    pub spec: ObjectSpec,
    /// The maps in effect (the layer's, else the object's).
    pub maps: Maps,
    /// `(light_min, light_max)`, each `None` when unset; both `None` for no threshold.
    pub light: (Option<f32>, Option<f32>),
    /// Fade band width at thresholds and masks; 0 for the implicit layer (an object-level
    /// mask removes strokes outright).
    pub fade: f32,
}

impl PaintLayer {
    /// The key path of this layer for messages: `objects[i] (name)` or
    /// `objects[i] (name).layers[j] (layer)`.
    pub fn key(&self, object_key: &str, object: &ObjectSpec) -> String {
        match &self.name {
            None => object_key.to_string(),
            Some(n) => {
                let j = object.layers.iter().position(|l| &l.name == n).unwrap_or(0);
                format!("{object_key}.layers[{j}] ({n})")
            }
        }
    }
}

/// The stroke-id tag of layer `name` (see [`crate::strokes::stroke_id_in_layer`]): a
/// hash of the name in `1..=0xfffe`; 0 is the implicit layer of an object without layers.
pub fn layer_tag(name: &str) -> u16 {
    (1 + crate::particles::object_key(name) % 0xfffe) as u16
}

impl ObjectSpec {
    /// The object's maps.
    pub fn maps(&self) -> Maps {
        Maps {
            orientation: self.orientation_map.clone(),
            width: self.width_map.clone(),
            length: self.length_map.clone(),
            density: self.density_map.clone(),
            mask: self.mask_map.clone(),
        }
    }

    /// The object's paint layers, resolved, in declaration order: its `layers` with every
    /// absent key taken from the object, or, without layers, the object itself as one
    /// layer of order 0. The one place a layer's settings are resolved.
    pub fn paint_layers(&self) -> Vec<PaintLayer> {
        if self.layers.is_empty() {
            return vec![PaintLayer {
                name: None,
                order: 0,
                spec: self.clone(),
                maps: self.maps(),
                light: (None, None),
                fade: 0.0,
            }];
        }
        let base = ObjectSpec {
            layers: Vec::new(),
            ..self.clone()
        };
        let om = self.maps();
        self.layers
            .iter()
            .map(|l| {
                let b = base.clone();
                // The density target is one choice: a layer's own replaces the object's.
                let own = l.density.is_some() || l.strokes.is_some() || l.coverage.is_some();
                let spec = ObjectSpec {
                    brush: l.brush.clone().unwrap_or(b.brush.clone()),
                    density: if own { l.density } else { b.density },
                    strokes: if own { l.strokes } else { b.strokes },
                    coverage: if own { l.coverage } else { b.coverage },
                    size_units: l.size_units.unwrap_or(b.size_units),
                    density_scale: l.density_scale.unwrap_or(b.density_scale),
                    width: l.width.unwrap_or(b.width),
                    length: l.length.unwrap_or(b.length),
                    color: l.color.unwrap_or(b.color),
                    color_source: l.color_source.unwrap_or(b.color_source),
                    orientation: l.orientation.unwrap_or(b.orientation),
                    pressure: l.pressure.unwrap_or(b.pressure),
                    bend: l.bend.unwrap_or(b.bend),
                    diffuse: l.diffuse.unwrap_or(b.diffuse),
                    specular: l.specular.unwrap_or(b.specular),
                    shininess: l.shininess.unwrap_or(b.shininess),
                    ..b
                };
                let pick = |lm: &Option<MapSpec>, o: &Option<MapSpec>| lm.clone().or(o.clone());
                let maps = Maps {
                    orientation: pick(&l.orientation_map, &om.orientation),
                    width: pick(&l.width_map, &om.width),
                    length: pick(&l.length_map, &om.length),
                    density: pick(&l.density_map, &om.density),
                    mask: pick(&l.mask_map, &om.mask),
                };
                let spec = ObjectSpec {
                    orientation_map: maps.orientation.clone(),
                    width_map: maps.width.clone(),
                    length_map: maps.length.clone(),
                    density_map: maps.density.clone(),
                    mask_map: maps.mask.clone(),
                    ..spec
                };
                PaintLayer {
                    name: Some(l.name.clone()),
                    order: l.order,
                    spec,
                    maps,
                    light: (l.light_min, l.light_max),
                    fade: l.fade,
                }
            })
            .collect()
    }

    /// Problems of the object's maps and layers (called by [`ObjectSpec::validate`]).
    pub(crate) fn validate_layers(&self, key: &str, errs: &mut Vec<String>) {
        validate_maps(key, &self.maps(), errs);
        let mut tags: Vec<(u16, &str)> = Vec::new();
        for (j, l) in self.layers.iter().enumerate() {
            let lk = format!("{key}.layers[{j}] ({})", l.name);
            if l.name.trim().is_empty() {
                errs.push(format!("{key}.layers[{j}].name: must not be empty"));
            }
            if let Some((_, other)) = tags.iter().find(|(_, n)| *n == l.name) {
                errs.push(format!("{lk}.name: duplicate layer name `{other}`"));
            } else if let Some((_, other)) = tags.iter().find(|(t, _)| *t == layer_tag(&l.name)) {
                errs.push(format!(
                    "{lk}.name: `{}` and `{other}` hash to the same stroke-id tag; rename one",
                    l.name
                ));
            }
            tags.push((layer_tag(&l.name), &l.name));
            l.validate(&lk, errs);
        }
    }
}

impl LayerSpec {
    fn validate(&self, key: &str, errs: &mut Vec<String>) {
        for (n, v) in [
            ("density", self.density),
            ("density_scale", self.density_scale),
        ] {
            if let Some(v) = v {
                if !(v >= 0.0 && v.is_finite()) {
                    errs.push(format!("{key}.{n}: {v} must be a finite number ≥ 0"));
                }
            }
        }
        for (n, v) in [("strokes", self.strokes), ("coverage", self.coverage)] {
            if let Some(v) = v {
                if !(v > 0.0 && v.is_finite()) {
                    errs.push(format!("{key}.{n}: {v} must be a finite number > 0"));
                }
            }
        }
        let given: Vec<&str> = [
            ("density", self.density),
            ("strokes", self.strokes),
            ("coverage", self.coverage),
        ]
        .iter()
        .filter(|(_, v)| v.is_some())
        .map(|(k, _)| *k)
        .collect();
        if given.len() > 1 {
            errs.push(format!(
                "{key}: `{}` are alternatives; give only one",
                given.join("` and `")
            ));
        }
        for (n, d) in [
            ("width", &self.width),
            ("length", &self.length),
            ("pressure", &self.pressure),
            ("bend", &self.bend),
        ] {
            if let Some(d) = d {
                d.validate(&format!("{key}.{n}"), errs);
            }
        }
        if let Some(c) = &self.color {
            c.validate(&format!("{key}.color"), errs);
        }
        if let Some(o) = &self.orientation {
            o.validate(&format!("{key}.orientation"), errs);
        }
        for (n, v, lo, hi) in [
            ("diffuse", self.diffuse, 0.0, 4.0),
            ("specular", self.specular, 0.0, 4.0),
            ("shininess", self.shininess, 1.0, 10000.0),
        ] {
            if let Some(v) = v {
                if !(lo..=hi).contains(&v) {
                    errs.push(format!("{key}.{n}: {v} is outside {lo}–{hi}"));
                }
            }
        }
        for (n, v) in [("light_min", self.light_min), ("light_max", self.light_max)] {
            if let Some(v) = v {
                if !v.is_finite() {
                    errs.push(format!("{key}.{n}: {v} must be finite"));
                }
            }
        }
        if let (Some(a), Some(b)) = (self.light_min, self.light_max) {
            if a > b {
                errs.push(format!(
                    "{key}: light_min {a} > light_max {b}; the layer would paint nowhere"
                ));
            }
        }
        if !(self.fade >= 0.0 && self.fade.is_finite()) {
            errs.push(format!(
                "{key}.fade: {} must be a finite number ≥ 0",
                self.fade
            ));
        }
        validate_maps(
            key,
            &Maps {
                orientation: self.orientation_map.clone(),
                width: self.width_map.clone(),
                length: self.length_map.clone(),
                density: self.density_map.clone(),
                mask: self.mask_map.clone(),
            },
            errs,
        );
    }
}
