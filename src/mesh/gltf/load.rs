//! Reading a glTF file: the JSON document, its buffers and its base-colour images.
//!
//! `.gltf` (JSON with external or data-URI buffers) and `.glb` (JSON plus a BIN chunk)
//! both go through the `gltf` crate: it parses and validates the document, and decodes
//! data URIs and the GLB chunk. This file resolves external URIs itself, relative to the
//! glTF's folder, so that a missing file is reported with the JSON path that names it
//! (`buffers[0]`), and it refuses a file whose required extensions impasto cannot honour.
//! Images are decoded with the `image` crate, as sRGB, like an OBJ's `map_Kd`.
//!
//! It reads bytes and materials only; it must not interpret geometry or animation.

use std::path::Path;
use std::sync::Arc;

use gltf::Document;

use super::GltfError;
use crate::mesh::{Material, Texture};

/// Required extensions impasto honours.
pub const SUPPORTED_REQUIRED: &[&str] = &["KHR_lights_punctual"];

/// A parsed document with its buffers' bytes.
pub struct Loaded {
    /// The validated document.
    pub doc: Document,
    /// Each buffer's bytes, in `buffers` order.
    pub buffers: Vec<gltf::buffer::Data>,
}

/// `path` for messages.
pub fn name(path: &Path) -> String {
    path.display().to_string()
}

/// Reads and validates `path` and every buffer it refers to.
pub fn read(path: &Path) -> Result<Loaded, GltfError> {
    let file = name(path);
    let bytes = std::fs::read(path).map_err(|source| GltfError::Io {
        file: file.clone(),
        at: "file".into(),
        path: file.clone(),
        source,
    })?;
    let gltf::Gltf { document, blob } = gltf::Gltf::from_slice_without_validation(&bytes)
        .map_err(|e| GltfError::Invalid(format!("{file}: not a valid glTF 2.0 file: {e}")))?;
    let json = document.into_json();
    for (i, ext) in json.extensions_required.iter().enumerate() {
        if !SUPPORTED_REQUIRED.contains(&ext.as_str()) {
            return Err(GltfError::Unsupported(format!(
                "{file}: extensionsRequired[{i}]: the file requires extension `{ext}`, which impasto does not support (supported: {})",
                SUPPORTED_REQUIRED.join(", ")
            )));
        }
    }
    check_position_indices(&file, &json)?;
    let doc = Document::from_json(json).map_err(|e| invalid_document(&file, e))?;
    let dir = path.parent().unwrap_or(Path::new(""));
    let mut blob = blob;
    let mut buffers = Vec::new();
    for b in doc.buffers() {
        let at = format!("buffers[{}]", b.index());
        let data = match b.source() {
            gltf::buffer::Source::Bin => blob.take().map(gltf::buffer::Data).ok_or_else(|| {
                GltfError::Invalid(format!(
                    "{file}: {at}: refers to the GLB binary chunk, but the file has none"
                ))
            })?,
            gltf::buffer::Source::Uri(uri) => gltf::buffer::Data(uri_bytes(&file, &at, dir, uri)?),
        };
        if data.len() < b.length() {
            return Err(GltfError::Invalid(format!(
                "{file}: {at}: holds {} bytes, but byteLength says {}",
                data.len(),
                b.length()
            )));
        }
        buffers.push(data);
    }
    Ok(Loaded { doc, buffers })
}

/// The crate's validation indexes `accessors` with each primitive's POSITION before it
/// checks the index, so an index out of range would panic there; it is checked first.
fn check_position_indices(file: &str, json: &gltf::json::Root) -> Result<(), GltfError> {
    use gltf::json::validation::Checked;
    for (m, mesh) in json.meshes.iter().enumerate() {
        for (p, prim) in mesh.primitives.iter().enumerate() {
            for (sem, acc) in &prim.attributes {
                if acc.value() >= json.accessors.len() {
                    let name = match sem {
                        Checked::Valid(s) => s.to_string(),
                        Checked::Invalid => "?".into(),
                    };
                    return Err(GltfError::Invalid(format!(
                        "{file}: meshes[{m}].primitives[{p}].attributes.{name}: accessors[{}] does not exist",
                        acc.value()
                    )));
                }
            }
        }
    }
    Ok(())
}

/// The validation report of an invalid document, as one message with JSON paths.
fn invalid_document(file: &str, e: gltf::Error) -> GltfError {
    match e {
        gltf::Error::Validation(list) => GltfError::Invalid(format!(
            "{file}: not valid glTF 2.0: {}",
            list.iter()
                .take(8)
                .map(|(p, e)| format!("{p}: {e}"))
                .collect::<Vec<_>>()
                .join("; ")
        )),
        e => GltfError::Invalid(format!("{file}: not valid glTF 2.0: {e}")),
    }
}

/// The bytes a buffer or image URI names: a base64 data URI, or a file relative to `dir`.
fn uri_bytes(file: &str, at: &str, dir: &Path, uri: &str) -> Result<Vec<u8>, GltfError> {
    if uri.starts_with("data:") {
        // The crate decodes data URIs; with no base folder it reads no file.
        return gltf::buffer::Data::from_source(gltf::buffer::Source::Uri(uri), None)
            .map(|d| d.0)
            .map_err(|e| GltfError::Invalid(format!("{file}: {at}: bad data URI: {e}")));
    }
    if uri.contains(':') {
        return Err(GltfError::Unsupported(format!(
            "{file}: {at}: URI `{}` is not a relative file or a data URI",
            short(uri)
        )));
    }
    let rel = percent_decode(uri).ok_or_else(|| {
        GltfError::Invalid(format!(
            "{file}: {at}: URI `{}` has a bad percent-encoding",
            short(uri)
        ))
    })?;
    let p = dir.join(rel);
    std::fs::read(&p).map_err(|source| GltfError::Io {
        file: file.into(),
        at: at.into(),
        path: p.display().to_string(),
        source,
    })
}

/// At most 60 characters of `s`, for messages.
fn short(s: &str) -> String {
    match s.char_indices().nth(60) {
        Some((i, _)) => format!("{}…", &s[..i]),
        None => s.into(),
    }
}

/// `%XX` escapes decoded; `None` for a bad escape or a result that is not UTF-8.
fn percent_decode(s: &str) -> Option<String> {
    let b = s.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'%' {
            let hex = std::str::from_utf8(b.get(i + 1..i + 3)?).ok()?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(b[i]);
            i += 1;
        }
    }
    String::from_utf8(out).ok()
}

/// The document's materials (base-colour factor and texture), plus a last one, the glTF
/// default material (white), for primitives that name none.
pub fn materials(path: &Path, l: &Loaded) -> Result<Vec<Material>, GltfError> {
    let file = name(path);
    let dir = path.parent().unwrap_or(Path::new(""));
    let mut images: Vec<Option<Arc<Texture>>> = vec![None; l.doc.images().len()];
    let mut out = Vec::new();
    for m in l.doc.materials() {
        let at = format!("materials[{}]", m.index().unwrap_or(0));
        let pbr = m.pbr_metallic_roughness();
        let f = pbr.base_color_factor();
        if f.iter().any(|c| !c.is_finite()) {
            return Err(GltfError::Invalid(format!(
                "{file}: {at}: baseColorFactor {f:?} is not finite"
            )));
        }
        let kd = [f[0], f[1], f[2]].map(|c| c.clamp(0.0, 1.0));
        let texture = match pbr.base_color_texture() {
            Some(info) => {
                let img = info.texture().source();
                let i = img.index();
                if images[i].is_none() {
                    images[i] = Some(Arc::new(image(&file, dir, l, &img)?));
                }
                let t = images[i].clone();
                if kd == [1.0; 3] {
                    t
                } else {
                    t.map(|t| Arc::new(t.tinted(kd)))
                }
            }
            None => None,
        };
        let emission = m
            .emissive_factor()
            .map(|c| if c.is_finite() { c.max(0.0) } else { 0.0 });
        out.push(Material {
            name: m.name().map_or_else(|| at.clone(), String::from),
            kd,
            texture,
            emission,
        });
    }
    out.push(Material {
        name: "glTF default material".into(),
        kd: [1.0; 3],
        texture: None,
        emission: [0.0; 3],
    });
    Ok(out)
}

/// Decodes image `img` (sRGB) from a buffer view, a data URI or a file.
fn image(file: &str, dir: &Path, l: &Loaded, img: &gltf::Image) -> Result<Texture, GltfError> {
    let at = format!("images[{}]", img.index());
    let bytes: Vec<u8> = match img.source() {
        gltf::image::Source::View { view, .. } => {
            let buf = &l.buffers[view.buffer().index()];
            let range = view.offset()..view.offset().saturating_add(view.length());
            buf.get(range).map(<[u8]>::to_vec).ok_or_else(|| {
                GltfError::Invalid(format!(
                    "{file}: {at}: bufferViews[{}] lies outside its buffer",
                    view.index()
                ))
            })?
        }
        gltf::image::Source::Uri { uri, .. } => uri_bytes(file, &at, dir, uri)?,
    };
    Texture::decode(&bytes).map_err(|e| GltfError::Invalid(format!("{file}: {at}: {e}")))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percent_decoding() {
        assert_eq!(percent_decode("a%20b.bin").as_deref(), Some("a b.bin"));
        assert_eq!(percent_decode("a%2"), None);
        assert_eq!(percent_decode("%FF"), None);
        assert_eq!(short(&"x".repeat(70)).chars().count(), 61);
    }
}
