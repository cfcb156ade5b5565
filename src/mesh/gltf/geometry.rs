//! A glTF mesh's rest geometry, read once: positions, normals, UVs, triangles, skin
//! attributes and morph-target offsets, with every primitive appended in file order.
//!
//! Appending in file order, once, is what keeps the vertex order stable: every frame
//! deforms these same vertices, so a particle's (face, barycentric) names the same
//! surface point on every frame. Only `TRIANGLES` primitives are accepted; strips, fans,
//! lines and points are errors, since their faces would not be the file's faces.
//!
//! This file reads and checks; it must not deform (see `morph` and `skin`).

use glam::{Vec2, Vec3};
use gltf::accessor::{DataType, Dimensions};
use gltf::mesh::Mode;

use super::access::{check, collect};
use super::GltfError;
use crate::mesh::obj::MAX_COORDINATE;

/// One morph target's per-vertex offsets (zero where a primitive has none).
#[derive(Clone, Debug, Default)]
pub struct Target {
    /// Position offsets, if any primitive has them.
    pub positions: Option<Vec<Vec3>>,
    /// Normal offsets, if any primitive has them.
    pub normals: Option<Vec<Vec3>>,
}

/// A mesh's rest geometry, all primitives appended.
#[derive(Clone, Debug, Default)]
pub struct MeshData {
    /// Rest positions.
    pub positions: Vec<Vec3>,
    /// Rest normals, if every primitive has them.
    pub normals: Option<Vec<Vec3>>,
    /// UVs with `v` flipped to the OBJ convention (0 at the bottom), if every primitive has them.
    pub uvs: Option<Vec<Vec2>>,
    /// Triangles, as indices into the appended vertices.
    pub triangles: Vec<[u32; 3]>,
    /// Material per triangle (the default material is the last one).
    pub tri_material: Vec<u32>,
    /// `JOINTS_0`, if every primitive has it and `WEIGHTS_0`.
    pub joints: Option<Vec<[u16; 4]>>,
    /// `WEIGHTS_0`, if every primitive has it and `JOINTS_0`.
    pub weights: Option<Vec<[f32; 4]>>,
    /// Morph targets (the same count in every primitive).
    pub targets: Vec<Target>,
    /// The mesh's default morph weights (`mesh.weights`, else zeros).
    pub default_weights: Vec<f32>,
}

/// Reads mesh `mesh`; `default_material` is the index used by primitives naming none.
pub fn read_mesh(
    file: &str,
    mesh: &gltf::Mesh,
    buffers: &[gltf::buffer::Data],
    default_material: u32,
) -> Result<MeshData, GltfError> {
    let mut out = MeshData {
        normals: Some(Vec::new()),
        uvs: Some(Vec::new()),
        joints: Some(Vec::new()),
        weights: Some(Vec::new()),
        ..Default::default()
    };
    let mut n_targets = None;
    for prim in mesh.primitives() {
        let at = format!("meshes[{}].primitives[{}]", mesh.index(), prim.index());
        if prim.mode() != Mode::Triangles {
            return Err(GltfError::Unsupported(format!(
                "{file}: {at}: mode is {:?}; impasto paints triangles only (mode TRIANGLES)",
                prim.mode()
            )));
        }
        let targets = prim.morph_targets().len();
        match n_targets {
            Some(n) if n != targets => {
                return Err(GltfError::Invalid(format!(
                "{file}: {at}: has {targets} morph targets, but the mesh's first primitive has {n}"
            )))
            }
            _ => n_targets = Some(targets),
        }
        let mat = prim
            .material()
            .index()
            .map_or(default_material, |i| i as u32);
        append_primitive(file, &at, &prim, buffers, mat, &mut out)?;
    }
    if out.triangles.is_empty() {
        return Err(GltfError::Invalid(format!(
            "{file}: meshes[{}]: has no triangles",
            mesh.index()
        )));
    }
    let n = n_targets.unwrap_or(0);
    out.default_weights = mesh.weights().map_or(vec![0.0; n], <[f32]>::to_vec);
    if out.default_weights.len() != n || out.default_weights.iter().any(|w| !w.is_finite()) {
        return Err(GltfError::Invalid(format!(
            "{file}: meshes[{}].weights: {:?} should be {n} finite numbers, one per morph target",
            mesh.index(),
            out.default_weights
        )));
    }
    Ok(out)
}

/// Appends one triangle primitive's vertices, faces and targets to `out`.
fn append_primitive(
    file: &str,
    at: &str,
    prim: &gltf::Primitive,
    buffers: &[gltf::buffer::Data],
    mat: u32,
    out: &mut MeshData,
) -> Result<(), GltfError> {
    let reader = prim.reader(|b| buffers.get(b.index()).map(|d| &d[..]));
    let f32s = [DataType::F32];
    let attr = |name: &str| format!("{at}.attributes.{name}");
    let pos_acc = prim
        .get(&gltf::Semantic::Positions)
        .ok_or_else(|| GltfError::Invalid(format!("{file}: {at}: has no POSITION attribute")))?;
    check(
        file,
        &attr("POSITION"),
        &pos_acc,
        Dimensions::Vec3,
        &f32s,
        buffers,
    )?;
    let n = pos_acc.count();
    let base = out.positions.len();
    if base + n > u32::MAX as usize {
        return Err(GltfError::Unsupported(format!(
            "{file}: {at}: too many vertices"
        )));
    }
    let positions = collect(file, &attr("POSITION"), n, reader.read_positions())?;
    finite_vec3(file, &attr("POSITION"), &positions, MAX_COORDINATE)?;
    out.positions
        .extend(positions.iter().map(|p| Vec3::from(*p)));

    let normals = match prim.get(&gltf::Semantic::Normals) {
        Some(acc) => {
            check(
                file,
                &attr("NORMAL"),
                &acc,
                Dimensions::Vec3,
                &f32s,
                buffers,
            )?;
            let v = collect(file, &attr("NORMAL"), n, reader.read_normals())?;
            finite_vec3(file, &attr("NORMAL"), &v, f32::MAX)?;
            Some(v)
        }
        None => None,
    };
    extend_or_drop(
        &mut out.normals,
        normals.map(|v| v.into_iter().map(Vec3::from)),
    );

    let uvs = match prim.get(&gltf::Semantic::TexCoords(0)) {
        Some(acc) => {
            let types = [DataType::F32, DataType::U8, DataType::U16];
            check(
                file,
                &attr("TEXCOORD_0"),
                &acc,
                Dimensions::Vec2,
                &types,
                buffers,
            )?;
            let v = collect(
                file,
                &attr("TEXCOORD_0"),
                n,
                reader.read_tex_coords(0).map(|t| t.into_f32()),
            )?;
            if v.iter().flatten().any(|c| !c.is_finite()) {
                return Err(GltfError::Invalid(format!(
                    "{file}: {}: has a non-finite texture coordinate",
                    attr("TEXCOORD_0")
                )));
            }
            Some(v)
        }
        None => None,
    };
    extend_or_drop(
        &mut out.uvs,
        uvs.map(|v| v.into_iter().map(|[u, v]| Vec2::new(u, 1.0 - v))),
    );

    let (joints, weights) = read_skin_attributes(file, at, prim, &reader, buffers, n)?;
    extend_or_drop(&mut out.joints, joints.map(Vec::into_iter));
    extend_or_drop(&mut out.weights, weights.map(Vec::into_iter));

    append_faces(file, at, prim, &reader, buffers, n, base as u32, mat, out)?;
    append_targets(file, at, prim, buffers, base, n, out)
}

/// Extends `dst` with `src`, or drops `dst` (to `None`) when this primitive lacks it.
fn extend_or_drop<T>(dst: &mut Option<Vec<T>>, src: Option<impl Iterator<Item = T>>) {
    match (dst.as_mut(), src) {
        (Some(d), Some(s)) => d.extend(s),
        _ => *dst = None,
    }
}

/// `JOINTS_0` and `WEIGHTS_0`, both or neither.
#[allow(clippy::type_complexity)]
fn read_skin_attributes<'a, 's, F>(
    file: &str,
    at: &str,
    prim: &gltf::Primitive,
    reader: &gltf::mesh::Reader<'a, 's, F>,
    buffers: &[gltf::buffer::Data],
    n: usize,
) -> Result<(Option<Vec<[u16; 4]>>, Option<Vec<[f32; 4]>>), GltfError>
where
    F: Clone + Fn(gltf::Buffer<'a>) -> Option<&'s [u8]>,
{
    let (Some(ja), Some(wa)) = (
        prim.get(&gltf::Semantic::Joints(0)),
        prim.get(&gltf::Semantic::Weights(0)),
    ) else {
        return Ok((None, None));
    };
    let (jk, wk) = (
        format!("{at}.attributes.JOINTS_0"),
        format!("{at}.attributes.WEIGHTS_0"),
    );
    check(
        file,
        &jk,
        &ja,
        Dimensions::Vec4,
        &[DataType::U8, DataType::U16],
        buffers,
    )?;
    let wt = [DataType::F32, DataType::U8, DataType::U16];
    check(file, &wk, &wa, Dimensions::Vec4, &wt, buffers)?;
    let j = collect(file, &jk, n, reader.read_joints(0).map(|j| j.into_u16()))?;
    let w = collect(file, &wk, n, reader.read_weights(0).map(|w| w.into_f32()))?;
    if let Some(i) = w
        .iter()
        .position(|w| w.iter().any(|c| !(c.is_finite() && *c >= 0.0)))
    {
        return Err(GltfError::Invalid(format!(
            "{file}: {wk}: vertex {i} has weights {:?}; weights must be finite and ≥ 0",
            w[i]
        )));
    }
    Ok((Some(j), Some(w)))
}

/// Appends the primitive's triangles (its indices, or its vertices in order).
#[allow(clippy::too_many_arguments)]
fn append_faces<'a, 's, F>(
    file: &str,
    at: &str,
    prim: &gltf::Primitive,
    reader: &gltf::mesh::Reader<'a, 's, F>,
    buffers: &[gltf::buffer::Data],
    n: usize,
    base: u32,
    mat: u32,
    out: &mut MeshData,
) -> Result<(), GltfError>
where
    F: Clone + Fn(gltf::Buffer<'a>) -> Option<&'s [u8]>,
{
    let ik = format!("{at}.indices");
    let idx: Vec<u32> = match prim.indices() {
        Some(acc) => {
            let types = [DataType::U8, DataType::U16, DataType::U32];
            check(file, &ik, &acc, Dimensions::Scalar, &types, buffers)?;
            collect(
                file,
                &ik,
                acc.count(),
                reader.read_indices().map(|i| i.into_u32()),
            )?
        }
        None => (0..n as u32).collect(),
    };
    if !idx.len().is_multiple_of(3) {
        return Err(GltfError::Invalid(format!(
            "{file}: {ik}: {} indices is not a whole number of triangles",
            idx.len()
        )));
    }
    if let Some(i) = idx.iter().position(|&i| i as usize >= n) {
        return Err(GltfError::Invalid(format!(
            "{file}: {ik}: index {i} is {}, but the primitive has {n} vertices",
            idx[i]
        )));
    }
    for t in idx.chunks_exact(3) {
        out.triangles.push([t[0] + base, t[1] + base, t[2] + base]);
        out.tri_material.push(mat);
    }
    Ok(())
}

/// Appends the primitive's morph-target offsets (zeros where a target lacks one).
fn append_targets(
    file: &str,
    at: &str,
    prim: &gltf::Primitive,
    buffers: &[gltf::buffer::Data],
    base: usize,
    n: usize,
    out: &mut MeshData,
) -> Result<(), GltfError> {
    let get = |b: gltf::Buffer| buffers.get(b.index()).map(|d| &d[..]);
    for (k, t) in prim.morph_targets().enumerate() {
        if out.targets.len() <= k {
            out.targets.push(Target::default());
        }
        for (name, acc) in [("POSITION", t.positions()), ("NORMAL", t.normals())] {
            let Some(acc) = acc else { continue };
            let key = format!("{at}.targets[{k}].{name}");
            check(
                file,
                &key,
                &acc,
                Dimensions::Vec3,
                &[DataType::F32],
                buffers,
            )?;
            let iter = gltf::accessor::Iter::<[f32; 3]>::new(acc, get);
            let v = collect(file, &key, n, iter)?;
            finite_vec3(file, &key, &v, MAX_COORDINATE)?;
            let tgt = &mut out.targets[k];
            let dst = if name == "POSITION" {
                &mut tgt.positions
            } else {
                &mut tgt.normals
            };
            let d = dst.get_or_insert_with(Vec::new);
            d.resize(base, Vec3::ZERO);
            d.extend(v.into_iter().map(Vec3::from));
        }
    }
    // Pad every target to the vertices appended so far.
    for t in &mut out.targets {
        for d in [&mut t.positions, &mut t.normals].into_iter().flatten() {
            d.resize(base + n, Vec3::ZERO);
        }
    }
    Ok(())
}

/// Errors on a non-finite component or one larger than `limit` in magnitude.
fn finite_vec3(file: &str, at: &str, v: &[[f32; 3]], limit: f32) -> Result<(), GltfError> {
    match v.iter().position(|p| p.iter().any(|c| !(c.abs() <= limit))) {
        Some(i) => Err(GltfError::Invalid(format!(
            "{file}: {at}: element {i} is {:?}; values must be finite{}",
            v[i],
            if limit < f32::MAX {
                format!(" and within ±{limit:e}")
            } else {
                String::new()
            }
        ))),
        None => Ok(()),
    }
}
