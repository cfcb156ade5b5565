//! The object passes of a frame: per-pixel object and stroke ids and per-object mattes.
//!
//! Both come from the painted canvas, which carries them exactly like depth (see
//! [`Canvas::stroke`] and [`Canvas::mattes`]), so they do not depend on tiles or
//! threads. The ids are those of the stroke whose depth the `Z` pass holds: the last
//! stroke to cover the pixel at least half, or the first to touch a bare pixel. They are
//! 0 where no stroke painted. The object id is the 1-based scene index
//! ([`pass_object_id`]); the stroke id a stable hash of (object, layer, particle)
//! ([`pass_stroke_id`]). The object names go into the EXR header as one table
//! ([`object_table`]). Nothing here encodes; see [`super::exr`].

use ndarray::{Array2, Array3};
use rayon::prelude::*;

use crate::canvas::{Canvas, NO_STROKE};
use crate::memory::MemoryError;
use crate::strokes::StrokeId;

/// The EXR header attribute (a string) holding [`object_table`].
pub const OBJECTS_ATTRIBUTE: &str = "impasto/objects";

/// The 1-based object index of stroke `id` (the EXR `id.object` value): object `k` of
/// the scene (0-based, scene order) is `k + 1`; 0 stays free for "no stroke".
pub fn pass_object_id(id: StrokeId) -> u32 {
    crate::strokes::id_object(id).saturating_add(1)
}

/// The EXR `id.stroke` value of stroke `id` painted in layer `layer`: a stable 32-bit
/// hash of (object, layer, particle), never 0, so the same particle's stroke has the same
/// value on every frame, machine and thread count.
///
/// `h = mix64(mix64(id) ^ mix64(layer))` with `id = layer << 48 | object << 32 |
/// particle` (see [`crate::strokes::stroke_id_in_layer`]) and `mix64` the SplitMix64
/// finaliser ([`crate::particles::mix64`]); the value is `1 + h mod (2³² − 1)`, in
/// `1..=u32::MAX`. `layer` is the stroke's layer tag ([`crate::strokes::id_layer`]), 0 for
/// an object without layers, so those keep the values they had before layers existed. Two strokes of a frame share a value
/// with probability about `n² / 2³³` for `n` strokes (≈ 1 % at 10 000 strokes), so
/// a compositor should match on `id.object` and `id.stroke` together.
pub fn pass_stroke_id(id: StrokeId, layer: u32) -> u32 {
    use crate::particles::mix64;
    let h = mix64(mix64(id) ^ mix64(layer as u64));
    (1 + h % (u32::MAX as u64)) as u32
}

/// Object ids, stroke ids and mattes of one frame, each present only when asked for.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ObjectPasses {
    /// Object names in scene order: object id `k + 1` is `names[k]`. Written to the EXR
    /// header ([`OBJECTS_ATTRIBUTE`]) whenever ids or mattes are. Default: empty.
    pub names: Vec<String>,
    /// `id.object`: the 1-based object index of the pixel's stroke, 0 where no stroke
    /// painted, `[h, w]`. Default: `None` (not written).
    pub object_id: Option<Array2<u32>>,
    /// `id.stroke`: the pixel's stroke's [`pass_stroke_id`], 0 where no stroke painted,
    /// `[h, w]`. Default: `None` (not written).
    pub stroke_id: Option<Array2<u32>>,
    /// `matte.<name>`: each object's share of the pixel's alpha, `[h, w, names.len()]`
    /// (the objects' values add up to `A`). Default: `None` (not written).
    pub mattes: Option<Array3<f32>>,
}

impl ObjectPasses {
    /// Sets `object_id` and `stroke_id` from `canvas`'s stroke field, reusing the
    /// arrays' memory when their shape fits.
    pub fn set_ids(&mut self, canvas: &Canvas) -> Result<(), MemoryError> {
        let dim = canvas.stroke.dim();
        for a in [&mut self.object_id, &mut self.stroke_id] {
            if a.as_ref().is_none_or(|a| a.dim() != dim) {
                *a = None;
                crate::memory::reserve::<u32>("id pass", dim.0 * dim.1)?;
                *a = Some(Array2::zeros(dim));
            }
        }
        let ids = canvas.stroke.as_standard_layout();
        let (Some(obj), Some(st), Some(ids)) = (
            self.object_id.as_mut().and_then(|a| a.as_slice_mut()),
            self.stroke_id.as_mut().and_then(|a| a.as_slice_mut()),
            ids.as_slice(),
        ) else {
            return Ok(());
        };
        obj.par_iter_mut()
            .zip(st.par_iter_mut())
            .zip(ids.par_iter())
            .with_min_len(4096)
            .for_each(|((o, s), &id)| {
                (*o, *s) = if id == NO_STROKE {
                    (0, 0)
                } else {
                    (
                        pass_object_id(id),
                        pass_stroke_id(id, crate::strokes::id_layer(id) as u32),
                    )
                };
            });
        Ok(())
    }

    /// Sets `mattes` from `canvas`'s mattes (painted with as many as there are `names`,
    /// or at least with [`crate::canvas::CanvasConfig::mattes`] set), reusing the
    /// array's memory when its shape fits.
    pub fn set_mattes(&mut self, canvas: &Canvas) -> Result<(), MemoryError> {
        let dim = canvas.mattes.dim();
        match &mut self.mattes {
            Some(m) if m.dim() == dim => m.assign(&canvas.mattes),
            _ => {
                self.mattes = None;
                crate::memory::reserve::<f32>("matte passes", dim.0 * dim.1 * dim.2)?;
                self.mattes = Some(canvas.mattes.to_owned());
            }
        }
        Ok(())
    }

    /// Whether any pass is present (and so the name table is written).
    pub fn any(&self) -> bool {
        self.object_id.is_some() || self.stroke_id.is_some() || self.mattes.is_some()
    }

    /// Clears every pass, keeping nothing.
    pub fn clear(&mut self) {
        *self = ObjectPasses::default();
    }
}

/// The object name table of the EXR header: `1=apple;2=table`, one `id=name` entry per
/// object in id order, joined by `;`. In a name, `\` is written `\\` and `;` is written
/// `\;` (an `=` needs no escape: the first one ends the id).
pub fn object_table(names: &[String]) -> String {
    let mut out = String::new();
    for (k, name) in names.iter().enumerate() {
        if k > 0 {
            out.push(';');
        }
        out.push_str(&format!("{}=", k + 1));
        for ch in name.chars() {
            if ch == '\\' || ch == ';' {
                out.push('\\');
            }
            out.push(ch);
        }
    }
    out
}

/// The EXR channel names of the mattes of `names`, in the same order: `matte.<name>`,
/// with every character other than ASCII letters, digits, `_` and `-` replaced by `_`
/// (so the name is one layer, `matte`, with one channel per object); a name that would
/// then repeat an earlier one gets `_<id>` appended.
pub fn matte_channels(names: &[String]) -> Vec<String> {
    let mut out: Vec<String> = Vec::with_capacity(names.len());
    for (k, name) in names.iter().enumerate() {
        let clean: String = name
            .chars()
            .map(|c| {
                if c.is_ascii_alphanumeric() || c == '_' || c == '-' {
                    c
                } else {
                    '_'
                }
            })
            .collect();
        let mut ch = format!("matte.{clean}");
        if clean.is_empty() || out.contains(&ch) {
            ch = format!("matte.{clean}_{}", k + 1);
        }
        out.push(ch);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_escapes_separators() {
        let names = ["apple".to_string(), "a;b\\c=d".to_string()];
        assert_eq!(object_table(&names), "1=apple;2=a\\;b\\\\c=d");
    }

    #[test]
    fn matte_names_are_one_layer_and_distinct() {
        let names = [
            "apple pie".to_string(),
            "apple.pie".to_string(),
            "é".to_string(),
        ];
        assert_eq!(
            matte_channels(&names),
            ["matte.apple_pie", "matte.apple_pie_2", "matte._"]
        );
    }
}
