//! Reading one OBJ file into a [`Mesh`], with diagnostics that name the line at fault.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use glam::{Vec2, Vec3};

use super::{Material, Mesh, Texture};

/// Errors from loading meshes.
#[derive(Debug, thiserror::Error)]
pub enum MeshError {
    /// The file is missing or unreadable.
    #[error("{path}: cannot read mesh: {source}")]
    Io {
        /// The mesh file.
        path: String,
        /// The cause.
        source: std::io::Error,
    },
    /// The file is not a valid OBJ, or holds values impasto cannot use.
    #[error("{0}")]
    Invalid(String),
    /// A sequence changed its topology between frames.
    #[error("{0}")]
    Topology(String),
}

/// Loads an OBJ. With `with_materials`, its MTL files and `map_Kd` textures are read too
/// (textures through `cache`, so a texture shared by many frames decodes once).
pub fn load_obj(
    path: &Path,
    with_materials: bool,
    cache: &mut HashMap<PathBuf, Arc<Texture>>,
) -> Result<Mesh, MeshError> {
    let raw = std::fs::read(path).map_err(|source| MeshError::Io {
        path: path.display().to_string(),
        source,
    })?;
    let invalid = |msg: String| MeshError::Invalid(format!("{}: {msg}", path.display()));
    let text = match sanitize(&raw) {
        Ok((text, warnings)) => {
            for w in warnings {
                warn_once(format!("{}: {w}", path.display()));
            }
            text
        }
        Err((line, what)) => return Err(invalid(format!("line {line}: {what}"))),
    };
    let dir = path.parent().unwrap_or(Path::new("")).to_path_buf();
    let opts = tobj::LoadOptions {
        triangulate: true,
        single_index: true,
        ..Default::default()
    };
    // Face indices are checked before tobj sees them: tobj's relative-index arithmetic
    // overflows (a panic with overflow checks on) on an index below the first vertex.
    if let Some((line, what)) = diagnose_faces(&text) {
        return Err(invalid(format!("line {line}: {what}")));
    }
    let loaded = tobj::load_obj_buf(&mut text.as_slice(), &opts, |p| {
        let mtl = dir.join(p);
        if with_materials && !mtl.is_file() {
            // Exporters often reference a library they did not ship; the mesh still
            // paints (with the default colour unless `color_source` needs a texture).
            warn_once(format!(
                "{}: material library {} not found; rendering without its materials",
                path.display(),
                mtl.display()
            ));
            Ok((Vec::new(), Default::default()))
        } else if with_materials {
            tobj::load_mtl(mtl)
        } else {
            Ok((Vec::new(), Default::default()))
        }
    });
    let (models, materials) = match loaded {
        Ok(x) => x,
        Err(e) => {
            return Err(invalid(match diagnose(&text) {
                Some((line, what)) => format!("line {line}: {what}"),
                None => format!("not a valid OBJ file ({e})"),
            }))
        }
    };
    let mtls = if with_materials {
        materials.map_err(|e| invalid(format!("cannot read its material library (mtllib): {e}")))?
    } else {
        Vec::new()
    };

    let mut mesh = Mesh {
        source: path.to_path_buf(),
        positions: Vec::new(),
        normals: Vec::new(),
        uvs: Some(Vec::new()),
        triangles: Vec::new(),
        tri_material: Vec::new(),
        materials: Vec::new(),
    };
    let all_normals = append_models(&mut mesh, &models).map_err(invalid)?;
    if mesh.triangles.is_empty() {
        return Err(invalid("contains no faces".into()));
    }
    if let Some(i) = mesh.positions.iter().position(|p| !p.is_finite()) {
        let at = diagnose(&text).map_or(String::new(), |(l, _)| format!("line {l}: "));
        return Err(invalid(format!(
            "{at}vertex {} has a non-finite position {:?}",
            i + 1,
            mesh.positions[i]
        )));
    }
    if all_normals
        && mesh
            .normals
            .iter()
            .all(|n| n.is_finite() && n.length_squared() > 1e-12)
    {
        for n in &mut mesh.normals {
            *n = n.normalize();
        }
    } else {
        mesh.compute_normals();
    }
    if mesh
        .uvs
        .as_ref()
        .is_some_and(|u| u.is_empty() || u.iter().any(|v| !v.is_finite()))
    {
        mesh.uvs = None;
    }

    mesh.materials = load_materials(&mtls, &dir, cache).map_err(invalid)?;
    Ok(mesh)
}

/// Appends `models`' vertices and triangles to `mesh`; whether every model had normals.
/// An error is the problem, without the file name.
fn append_models(mesh: &mut Mesh, models: &[tobj::Model]) -> Result<bool, String> {
    let mut all_normals = true;
    for m in models {
        let mm = &m.mesh;
        let base = mesh.positions.len() as u32;
        let n = mm.positions.len() / 3;
        mesh.positions.extend(
            mm.positions
                .chunks_exact(3)
                .map(|c| Vec3::new(c[0], c[1], c[2])),
        );
        if mm.normals.len() == mm.positions.len() {
            mesh.normals.extend(
                mm.normals
                    .chunks_exact(3)
                    .map(|c| Vec3::new(c[0], c[1], c[2])),
            );
        } else {
            all_normals = false;
        }
        match (&mut mesh.uvs, mm.texcoords.len() == 2 * n) {
            (Some(uvs), true) => {
                uvs.extend(mm.texcoords.chunks_exact(2).map(|c| Vec2::new(c[0], c[1])))
            }
            _ => mesh.uvs = None,
        }
        let mat = mm.material_id.unwrap_or(usize::MAX).min(u32::MAX as usize) as u32;
        for t in mm.indices.chunks_exact(3) {
            let tri = [t[0] + base, t[1] + base, t[2] + base];
            if tri.iter().any(|&i| i as usize >= mesh.positions.len()) {
                return Err(format!(
                    "face index {:?} is out of range (only {} vertices)",
                    tri,
                    mesh.positions.len()
                ));
            }
            mesh.triangles.push(tri);
            mesh.tri_material.push(mat);
        }
    }
    Ok(all_normals)
}

/// The materials of `mtls`, with their `map_Kd` textures read from `dir` through
/// `cache`. An error is the problem, without the file name.
fn load_materials(
    mtls: &[tobj::Material],
    dir: &Path,
    cache: &mut HashMap<PathBuf, Arc<Texture>>,
) -> Result<Vec<Material>, String> {
    let mut out = Vec::with_capacity(mtls.len());
    for m in mtls {
        let texture = match &m.diffuse_texture {
            Some(name) if !name.trim().is_empty() => {
                let tpath = dir.join(name.trim());
                if !tpath.is_file() {
                    // Only `color_source = "texture"` reads textures; it reports a mesh
                    // left without any.
                    warn_once(format!(
                        "material `{}`: texture {} not found; its faces use the material colour",
                        m.name,
                        tpath.display()
                    ));
                    None
                } else if let Some(t) = cache.get(&tpath) {
                    Some(t.clone())
                } else {
                    let t = Arc::new(
                        Texture::load(&tpath).map_err(|e| format!("material `{}`: {e}", m.name))?,
                    );
                    cache.insert(tpath, t.clone());
                    Some(t)
                }
            }
            _ => None,
        };
        // `Kd` is a linear reflectance, as glTF's `baseColorFactor` is: the two share
        // one material path (only texture texels are sRGB-decoded).
        let kd = m.diffuse.unwrap_or([0.8; 3]).map(|c| c.clamp(0.0, 1.0));
        let emission =
            m.emissive
                .unwrap_or([0.0; 3])
                .map(|c| if c.is_finite() { c.max(0.0) } else { 0.0 });
        out.push(Material {
            name: m.name.clone(),
            kd,
            texture,
            emission,
        });
    }
    Ok(out)
}

/// Largest accepted vertex coordinate magnitude, scene units: areas and lengths of
/// faces with larger coordinates overflow `f32`.
pub const MAX_COORDINATE: f32 = 1e9;

/// Prints `msg` as a warning on stderr, once per process (preflight and rendering read
/// the same meshes several times).
fn warn_once(msg: String) {
    use std::sync::{Mutex, OnceLock};
    static SEEN: OnceLock<Mutex<std::collections::HashSet<String>>> = OnceLock::new();
    let seen = SEEN.get_or_init(Default::default);
    if seen
        .lock()
        .map(|mut s| s.insert(msg.clone()))
        .unwrap_or(true)
    {
        eprintln!("warning: {msg}");
    }
}

/// The OBJ text as tobj reads it, with the choices for messy files made: CR-only and
/// CRLF line ends become LF; a comment that is not UTF-8 (Latin-1 from old exporters) is
/// emptied; `l` (polyline) and `p` (point) elements and faces of fewer than three
/// vertices are skipped with a warning (they are not surfaces). Line numbers are kept.
/// Errors are `(line, problem)`: other non-UTF-8 text and coordinates beyond
/// [`MAX_COORDINATE`].
#[allow(clippy::type_complexity)]
fn sanitize(raw: &[u8]) -> Result<(Vec<u8>, Vec<String>), (usize, String)> {
    let mut out = Vec::with_capacity(raw.len() + 1);
    let mut warnings = Vec::new();
    let mut rest = raw;
    let mut line_no = 0;
    while !rest.is_empty() {
        line_no += 1;
        let end = rest
            .iter()
            .position(|&b| b == b'\n' || b == b'\r')
            .unwrap_or(rest.len());
        let line = &rest[..end];
        let skip = match rest.get(end..end + 2) {
            Some(b"\r\n") => 2,
            _ if end < rest.len() => 1,
            _ => 0,
        };
        rest = &rest[end + skip..];
        let text = match std::str::from_utf8(line) {
            Ok(t) => t,
            Err(_) if line.trim_ascii_start().starts_with(b"#") => "#",
            Err(e) => {
                return Err((
                    line_no,
                    format!(
                        "byte {} is not UTF-8 text (only comments may hold other encodings)",
                        e.valid_up_to() + 1
                    ),
                ))
            }
        };
        let mut words = text.split_whitespace();
        let kept = match words.next() {
            Some(tag @ ("l" | "p")) => {
                let what = if tag == "l" { "polyline" } else { "point" };
                warnings.push(format!(
                    "line {line_no}: `{tag}` ({what}) element skipped; lines and points are not surfaces"
                ));
                ""
            }
            Some("f") if words.clone().count() < 3 => {
                warnings.push(format!(
                    "line {line_no}: face with {} vertices skipped; a face needs at least 3",
                    words.count()
                ));
                ""
            }
            Some("v") => {
                for (k, w) in words.take(3).enumerate() {
                    if let Ok(v) = w.parse::<f32>() {
                        if v.is_finite() && v.abs() > MAX_COORDINATE {
                            return Err((
                                line_no,
                                format!(
                                    "vertex position component {} is {v:e}, beyond ±{MAX_COORDINATE:e} scene units",
                                    k + 1
                                ),
                            ));
                        }
                    }
                }
                text
            }
            _ => text,
        };
        out.extend_from_slice(kept.as_bytes());
        out.push(b'\n');
    }
    Ok((out, warnings))
}

/// Finds the first line that makes an OBJ invalid: an unparsable or non-finite number,
/// or a face index outside the vertices defined so far. Returns `(line, problem)`.
fn diagnose(text: &[u8]) -> Option<(usize, String)> {
    diagnose_with(text, false)
}

/// The first face with a zero index or a relative (negative) one that reaches before
/// the first element (the face part of [`diagnose`] only; other lines are counted, not
/// checked, and absolute indices are left to tobj).
fn diagnose_faces(text: &[u8]) -> Option<(usize, String)> {
    diagnose_with(text, true)
}

fn diagnose_with(text: &[u8], faces_only: bool) -> Option<(usize, String)> {
    let text = String::from_utf8_lossy(text);
    let (mut nv, mut nt, mut nn) = (0i64, 0i64, 0i64);
    for (i, line) in text.lines().enumerate() {
        let line_no = i + 1;
        let mut it = line.split_whitespace();
        let Some(tag) = it.next() else { continue };
        let rest: Vec<&str> = it.collect();
        let floats = |want: usize, what: &str| -> Option<String> {
            if faces_only {
                return None;
            }
            if rest.len() < want {
                return Some(format!(
                    "`{tag}` needs {want} numbers, found {}",
                    rest.len()
                ));
            }
            for (k, tok) in rest.iter().enumerate().take(want) {
                match tok.parse::<f32>() {
                    Ok(v) if v.is_finite() => {}
                    Ok(v) => {
                        return Some(format!(
                            "{what} component {} is {v}, expected a finite number",
                            k + 1
                        ))
                    }
                    Err(_) => {
                        return Some(format!(
                            "{what} component {} `{tok}` is not a number",
                            k + 1
                        ))
                    }
                }
            }
            None
        };
        match tag {
            "v" => {
                if let Some(e) = floats(3, "vertex position") {
                    return Some((line_no, e));
                }
                nv += 1;
            }
            "vt" => {
                if let Some(e) = floats(1, "texture coordinate") {
                    return Some((line_no, e));
                }
                nt += 1;
            }
            "vn" => {
                if let Some(e) = floats(3, "normal") {
                    return Some((line_no, e));
                }
                nn += 1;
            }
            "f" => {
                if rest.len() < 3 {
                    return Some((
                        line_no,
                        format!("face has {} vertices, expected at least 3", rest.len()),
                    ));
                }
                for tok in &rest {
                    for (k, (part, count, what)) in tok
                        .split('/')
                        .zip([(nv, "vertex"), (nt, "texture coordinate"), (nn, "normal")])
                        .map(|(p, (c, w))| (p, c, w))
                        .enumerate()
                    {
                        if part.is_empty() && k > 0 {
                            continue;
                        }
                        let Ok(idx) = part.parse::<i64>() else {
                            return Some((
                                line_no,
                                format!("face index `{part}` in `{tok}` is not an integer"),
                            ));
                        };
                        if faces_only && idx > 0 {
                            continue; // absolute indices are tobj's to resolve
                        }
                        let resolved = if idx < 0 { count + idx + 1 } else { idx };
                        if idx == 0 || resolved < 1 || resolved > count {
                            return Some((line_no, format!("face refers to {what} {idx}, but only {count} are defined so far")));
                        }
                    }
                }
            }
            _ => {}
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn diagnoses_lines() {
        assert_eq!(diagnose(b"v 0 0 0\nv 1 0 0\nv nan 1 0\n").unwrap().0, 3);
        let (l, m) = diagnose(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n").unwrap();
        assert_eq!(l, 4);
        assert!(m.contains("vertex 4") && m.contains("only 3"), "{m}");
        assert!(diagnose(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -1\n").is_none());
        // Only faces: a short `v` line is tobj's to judge, a relative index below the
        // first normal is ours (tobj's arithmetic would overflow on it).
        assert!(diagnose_faces(b"v 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").is_none());
        let (l, m) =
            diagnose_faces(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//-1 2//-1 3//-13\n").unwrap();
        assert_eq!(l, 5);
        assert!(m.contains("normal -13"), "{m}");
    }

    #[test]
    fn sanitizes_messy_files() {
        let (t, w) =
            sanitize(b"# caf\xe9\rv 0 0 0\r\nv 1 0 0\rv 0 1 0\nl 1 2\nf 1 2\nf 1 2 3").unwrap();
        assert_eq!(t, b"#\nv 0 0 0\nv 1 0 0\nv 0 1 0\n\n\nf 1 2 3\n");
        assert_eq!(w.len(), 2);
        assert!(
            w[0].starts_with("line 5:") && w[1].starts_with("line 6:"),
            "{w:?}"
        );
        assert_eq!(sanitize(b"v 0 0 0\nv 1e30 0 0\n").unwrap_err().0, 2);
        assert_eq!(sanitize(b"v 0 0 0\ng caf\xe9\n").unwrap_err().0, 2);
    }
}
