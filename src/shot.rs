//! A starting scene for a glTF file: what `impasto scene shot.glb` prints.
//!
//! The scene references the glTF instead of copying it: one `[[objects]]` entry per mesh
//! node with a default look (a stroke size from the node's surface area, its base
//! colour or texture), the file's first camera or an automatic framing of every mesh,
//! its `KHR_lights_punctual` lights or a default key light, and the frame range of the
//! first animation. Paths are absolute, or relative to the folder of the file the scene
//! will be written to, so it renders from any working directory. The text is parsed
//! back as a scene before it is returned, so what is printed always loads.
//!
//! This file writes TOML text; it must not write files or render.

use std::fmt::Write as _;
use std::path::{Component, Path, PathBuf};

use glam::Vec3;

use crate::color::linear_to_srgb;
use crate::error::{Error, Result};
use crate::mesh::gltf::{GltfAsset, LightKind, NodeKind};
use crate::scene::Scene;

/// Frames per second of the generated scene.
const FPS: f32 = 24.0;
/// Strokes the default look aims for on each object.
const STROKES_PER_OBJECT: f32 = 20000.0;

/// Choices for a shot's scene.
#[derive(Clone, Copy, Debug, Default)]
pub struct ShotOptions<'a> {
    /// The file the scene will be written to: its paths are then relative to that
    /// file's folder. Default: absolute paths.
    pub out: Option<&'a Path>,
    /// The camera: a camera node's name or `nodes[i]`, or a camera's name or
    /// `cameras[i]`. Default: the file's first camera, else an automatic
    /// framing.
    pub camera: Option<&'a str>,
}

/// The scene text for `gltf`; with `out`, paths are relative to `out`'s folder.
pub fn scene_for(gltf: &Path, out: Option<&Path>) -> Result<String> {
    scene_text(gltf, &ShotOptions { out, camera: None })
}

/// The scene text for `gltf` with `opts`.
pub fn scene_text(gltf: &Path, opts: &ShotOptions) -> Result<String> {
    Ok(build(gltf, opts)?.0)
}

/// Whether `path` names a glTF 2.0 file: `.gltf` or `.glb`, in any case.
pub fn is_gltf(path: &Path) -> bool {
    path.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("gltf") || e.eq_ignore_ascii_case("glb"))
}

/// The scene `impasto render shot.glb` renders, built in memory: the default look of
/// [`scene_for`] with `camera` picked as in [`ShotOptions::camera`]. Its `output` is
/// `out/<file stem>.####.png` in the working directory.
pub fn shot_scene(gltf: &Path, camera: Option<&str>) -> Result<Scene> {
    let (_, mut scene) = build(gltf, &ShotOptions { out: None, camera })?;
    let stem = gltf
        .file_stem()
        .map_or("shot".into(), |s| s.to_string_lossy().into_owned());
    scene.file.output = absolute(Path::new("out"))?
        .join(format!("{stem}.####.png"))
        .display()
        .to_string();
    scene.path = absolute(gltf)?;
    Ok(scene)
}

/// What `impasto render PATH` renders: a glTF file's [`shot_scene`], or a TOML scene
/// file. With a TOML scene, `camera` names the camera of its `[camera] gltf = …` file
/// (it replaces `node`); a scene whose camera is not from a glTF file is an error.
pub fn load_scene(path: &Path, camera: Option<&str>) -> Result<Scene> {
    if is_gltf(path) {
        return shot_scene(path, camera);
    }
    let mut scene = Scene::load(path)?;
    if let Some(name) = camera {
        if scene.file.camera.gltf.is_none() {
            return Err(Error::Invalid(format!(
                "{}: camera `{name}` was asked for, but the scene's [camera] does not come from a glTF file (`gltf = …`); a camera can only be picked by name from a glTF file",
                path.display()
            )));
        }
        scene.file.camera.node = Some(name.to_string());
    }
    Ok(scene)
}

/// The scene text for `gltf` and the scene it parses to.
fn build(gltf: &Path, opts: &ShotOptions) -> Result<(String, Scene)> {
    let abs = absolute(gltf)?;
    let invalid = |e: crate::mesh::gltf::GltfError| Error::Invalid(e.to_string());
    let asset = GltfAsset::load(&abs).map_err(invalid)?;
    let base = match opts.out {
        Some(o) => Some(
            absolute(o)?
                .parent()
                .map(Path::to_path_buf)
                .unwrap_or_default(),
        ),
        None => None,
    };
    let file_key = quote(&match &base {
        Some(b) => relative(&abs, b).display().to_string(),
        None => abs.display().to_string(),
    });
    let anim = asset.find_animation(None).map_err(invalid)?;
    let span = anim.map_or(0.0, |a| {
        asset.animations()[a].end - asset.animations()[a].start
    });
    let pose = asset.pose(anim, anim.map_or(0.0, |a| asset.animations()[a].start));
    let stem = abs
        .file_stem()
        .map_or("shot".into(), |s| s.to_string_lossy().into_owned());

    let mut s = String::new();
    let _ = writeln!(
        s,
        "# A scene for {}, written by `impasto scene`. Every key is in docs/scene.md;\n# docs/gltf.md says how frames map to the file's animation time.\nseed = 1\noutput = {}\n",
        abs.display(),
        quote(&format!("out/{stem}.####.png"))
    );
    let cam = match opts.camera {
        Some(name) => {
            let at =
                |e: crate::mesh::gltf::GltfError| Error::Invalid(format!("camera `{name}`: {e}"));
            let n = asset.find_node(Some(name), NodeKind::Camera).map_err(at)?;
            asset.camera(n).map_err(at)?;
            Some(n)
        }
        None => asset
            .nodes_with(NodeKind::Camera)
            .into_iter()
            .find(|&n| asset.camera(n).is_ok()),
    };
    let aspect = cam
        .and_then(|n| asset.camera(n).ok()?.aspect())
        .filter(|a| a.is_finite() && (0.2..=5.0).contains(a))
        .unwrap_or(16.0 / 9.0);
    let _ = writeln!(
        s,
        "[canvas]\nwidth = 1280\nheight = {}\n\n[frames]\nstart = 1\nend = {}\nfps = {FPS}\n",
        (1280.0 / aspect).round().max(1.0),
        1 + (span * FPS).round() as i64
    );
    if asset.animations().len() > 1 {
        let names: Vec<&str> = asset.animations().iter().map(|a| a.name.as_str()).collect();
        let _ = writeln!(
            s,
            "# The file's animations: {}. Objects play the first unless they set `animation`.\n",
            names.join(", ")
        );
    }
    let meshes = asset.nodes_with(NodeKind::Mesh);
    if meshes.is_empty() {
        return Err(Error::Invalid(format!(
            "{}: the file has no mesh nodes, so there is nothing to paint",
            abs.display()
        )));
    }
    let world: Vec<crate::mesh::Mesh> = meshes
        .iter()
        .map(|&n| asset.mesh_in_pose(n, &pose))
        .collect::<std::result::Result<_, _>>()
        .map_err(invalid)?;
    camera(&mut s, &asset, cam, &file_key, &world);
    lights(&mut s, &asset, &pose);
    objects(&mut s, &asset, &meshes, &world, &file_key);
    let anchor = opts
        .out
        .map_or_else(|| abs.with_extension("toml"), Path::to_path_buf);
    let scene = Scene::from_toml(&s, &anchor)
        .map_err(|e| Error::Invalid(format!("the generated scene does not load: {e}")))?;
    Ok((s, scene))
}

/// `[camera]`: the file's camera, or a framing of every mesh from +Z.
fn camera(
    s: &mut String,
    asset: &GltfAsset,
    cam: Option<usize>,
    file: &str,
    world: &[crate::mesh::Mesh],
) {
    if let Some(n) = cam {
        let _ = writeln!(
            s,
            "[camera]\ngltf = {file}\nnode = {}\n",
            quote(&node_key(asset, n))
        );
        return;
    }
    let (lo, hi) = world.iter().map(|m| m.bounds()).fold(
        (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
        |(a, b), (c, d)| (a.min(c), b.max(d)),
    );
    let (c, r) = ((lo + hi) * 0.5, ((hi - lo).length() * 0.5).max(1e-3));
    let d = r / 20f32.to_radians().sin() * 1.1;
    let eye = c + Vec3::new(0.0, 0.3 * r, d);
    let _ = writeln!(
        s,
        "# The file has no camera impasto can use: a view of every mesh from +Z.\n[camera]\nposition = {}\nlook_at = {}\nfov = 40\nnear = {}\n",
        vec3(eye),
        vec3(c),
        num(d * 1e-3)
    );
}

/// `[[lights]]`: the file's lights (intensities left at 1: the file's photometric units
/// are not the scene's), or a key light.
fn lights(s: &mut String, asset: &GltfAsset, pose: &crate::mesh::gltf::pose::Pose) {
    let lights = asset.lights_in_pose(pose);
    if lights.is_empty() {
        let _ = writeln!(
            s,
            "[[lights]]\nkind = \"directional\"\ndirection = [-1, -1, -1]\n"
        );
    }
    for (l, pos, dir) in lights {
        let color = l
            .color
            .map(|c| (linear_to_srgb(c.clamp(0.0, 1.0)) * 255.0).round());
        let _ = writeln!(
            s,
            "# Light `{}`: {:?}, intensity {} in the file's units.",
            l.name.replace('\n', " "),
            l.kind,
            l.intensity
        );
        match l.kind {
            LightKind::Directional => {
                let _ = writeln!(
                    s,
                    "[[lights]]\nkind = \"directional\"\ndirection = {}",
                    vec3(dir)
                );
            }
            LightKind::Point | LightKind::Spot { .. } => {
                if matches!(l.kind, LightKind::Spot { .. }) {
                    let _ = writeln!(s, "# impasto has no spot lights: written as a point light.");
                }
                let _ = writeln!(s, "[[lights]]\nkind = \"point\"\nposition = {}", vec3(pos));
            }
        }
        let _ = writeln!(s, "color = {}\nintensity = 1\n", rgb(color));
    }
}

/// One `[[objects]]` per mesh node, with a stroke size from its area.
fn objects(
    s: &mut String,
    asset: &GltfAsset,
    meshes: &[usize],
    world: &[crate::mesh::Mesh],
    file: &str,
) {
    let mut names = std::collections::BTreeSet::new();
    for (&n, m) in meshes.iter().zip(world) {
        let mut name = asset.node_name(n);
        while !names.insert(name.clone()) {
            name.push('_');
        }
        let area: f32 = (0..m.triangles.len())
            .map(|t| m.area(t))
            .filter(|a| a.is_finite())
            .sum();
        let density = STROKES_PER_OBJECT / area.max(1e-12);
        let spacing = density.sqrt().recip();
        let mat = m
            .tri_material
            .first()
            .and_then(|&i| m.materials.get(i as usize));
        let textured = m.uvs.is_some() && mat.is_some_and(|m| m.texture.is_some());
        let _ = writeln!(
            s,
            "[[objects]]\nname = {}\ngltf = {file}\nnode = {}\nbrush = \"round-oil\"\ndensity = {}\nwidth = {{ mean = {}, std = {} }}\nlength = {{ mean = {}, std = {} }}",
            quote(&name),
            quote(&node_key(asset, n)),
            num(density),
            num(1.5 * spacing),
            num(0.2 * spacing),
            num(3.0 * spacing),
            num(0.6 * spacing),
        );
        if textured {
            let _ = writeln!(
                s,
                "color_source = \"texture\"\ncolor = {{ std = [5, 5, 5] }}\n"
            );
        } else {
            let kd = mat.map_or([0.8; 3], |m| m.kd);
            let srgb = kd.map(|c| (linear_to_srgb(c) * 255.0).round());
            let _ = writeln!(s, "color = {{ mean = {}, std = [5, 5, 5] }}\n", rgb(srgb));
        }
    }
}

/// The `node = …` value of node `n`: its name, or `nodes[n]` when it has none or shares it.
fn node_key(asset: &GltfAsset, n: usize) -> String {
    let name = asset.node_name(n);
    let unique = (0..n).all(|i| asset.node_name(i) != name);
    if unique {
        name
    } else {
        format!("nodes[{n}]")
    }
}

/// A TOML string.
fn quote(s: &str) -> String {
    toml::Value::String(s.to_string()).to_string()
}

/// A number with 6 significant digits, as TOML.
fn num(v: f32) -> String {
    let v = if v.is_finite() { v } else { 0.0 };
    let t = format!("{:.*e}", 5, v);
    let f: f64 = t.parse().unwrap_or(0.0);
    let out = format!("{f}");
    if out.contains('.') || out.contains('e') {
        out
    } else {
        format!("{out}.0")
    }
}

/// An sRGB 0–255 colour as whole numbers.
fn rgb(c: [f32; 3]) -> String {
    format!("[{:.0}, {:.0}, {:.0}]", c[0], c[1], c[2])
}

fn vec3(v: Vec3) -> String {
    format!("[{}, {}, {}]", num(v.x), num(v.y), num(v.z))
}

/// `p` made absolute against the working directory, with `.` and `..` folded.
fn absolute(p: &Path) -> Result<PathBuf> {
    let abs = if p.is_absolute() {
        p.to_path_buf()
    } else {
        std::env::current_dir()
            .map_err(|source| Error::Io {
                path: ".".into(),
                source,
            })?
            .join(p)
    };
    let mut out = PathBuf::new();
    for c in abs.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir => {
                out.pop();
            }
            c => out.push(c),
        }
    }
    Ok(out)
}

/// `path` relative to the folder `base` (both absolute and folded).
fn relative(path: &Path, base: &Path) -> PathBuf {
    let (p, b): (Vec<_>, Vec<_>) = (path.components().collect(), base.components().collect());
    let common = p.iter().zip(&b).take_while(|(x, y)| x == y).count();
    let mut out = PathBuf::new();
    for _ in common..b.len() {
        out.push("..");
    }
    for c in &p[common..] {
        out.push(c);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn relative_paths_and_numbers() {
        let r = relative(Path::new("/a/b/c/shot.glb"), Path::new("/a/x/y"));
        assert_eq!(r, PathBuf::from("../../b/c/shot.glb"));
        assert_eq!(
            relative(Path::new("/a/s.glb"), Path::new("/a")),
            PathBuf::from("s.glb")
        );
        assert_eq!(num(2.0), "2.0");
        for (p, yes) in [
            ("a/s.glb", true),
            ("S.GLTF", true),
            ("s.toml", false),
            ("glb", false),
        ] {
            assert_eq!(is_gltf(Path::new(p)), yes, "{p}");
        }
        assert_eq!(num(0.1234567), "0.123457");
        for tricky in ["a\"b", "c:\\x\\y.glb", "it's"] {
            let v: toml::Table = toml::from_str(&format!("k = {}", quote(tricky))).unwrap();
            assert_eq!(v["k"].as_str(), Some(tricky));
        }
    }
}
