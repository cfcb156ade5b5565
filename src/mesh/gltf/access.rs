//! Checks an accessor before the `gltf` crate's reader touches it.
//!
//! The crate's readers trust the file: an accessor with zero elements, a stride shorter
//! than its element or a type other than the one asked for can make them panic or read
//! garbage. Every accessor impasto reads is checked here first (element type, count, and
//! that its bytes lie inside the buffer view and the buffer), so bad input is an error
//! naming the JSON path instead. This file only checks; it must not read values.

use gltf::accessor::{Accessor, DataType, Dimensions};

use super::GltfError;

/// Whether `acc` can be read as `dims` elements of one of `types`; `at` names the part
/// that uses it (`meshes[0].primitives[1].attributes.POSITION`).
pub fn check(
    file: &str,
    at: &str,
    acc: &Accessor,
    dims: Dimensions,
    types: &[DataType],
    buffers: &[gltf::buffer::Data],
) -> Result<(), GltfError> {
    let bad = |what: String| {
        Err(GltfError::Invalid(format!(
            "{file}: {at} (accessors[{}]): {what}",
            acc.index()
        )))
    };
    if acc.dimensions() != dims || !types.contains(&acc.data_type()) {
        return bad(format!(
            "is {:?} of {:?}, expected {dims:?} of {}",
            acc.dimensions(),
            acc.data_type(),
            types
                .iter()
                .map(|t| format!("{t:?}"))
                .collect::<Vec<_>>()
                .join(" or ")
        ));
    }
    if acc.count() == 0 {
        return bad("has no elements".into());
    }
    let size = acc.size();
    if let Some(view) = acc.view() {
        in_view(&view, acc.offset(), acc.count(), size, buffers).or_else(bad)?;
    }
    if let Some(sparse) = acc.sparse() {
        let idx = sparse.indices();
        let n = sparse.count();
        if n == 0 {
            return bad("has a sparse part with no elements".into());
        }
        in_view(
            &idx.view(),
            idx.offset(),
            n,
            idx.index_type().size(),
            buffers,
        )
        .map_err(|w| format!("sparse indices: {w}"))
        .or_else(bad)?;
        let val = sparse.values();
        in_view(&val.view(), val.offset(), n, size, buffers)
            .map_err(|w| format!("sparse values: {w}"))
            .or_else(bad)?;
    } else if acc.view().is_none() {
        return bad("has neither a bufferView nor sparse values".into());
    }
    Ok(())
}

/// Whether `count` elements of `size` bytes from `offset` fit in `view` and its buffer.
fn in_view(
    view: &gltf::buffer::View,
    offset: usize,
    count: usize,
    size: usize,
    buffers: &[gltf::buffer::Data],
) -> Result<(), String> {
    let stride = view.stride().unwrap_or(size);
    if stride < size {
        return Err(format!(
            "bufferViews[{}] has byteStride {stride}, shorter than its {size}-byte elements",
            view.index()
        ));
    }
    let end = stride
        .checked_mul(count - 1)
        .and_then(|b| b.checked_add(size))
        .and_then(|b| b.checked_add(offset));
    if end.is_none_or(|e| e > view.length()) {
        return Err(format!(
            "{count} elements from byte {offset} do not fit in bufferViews[{}] ({} bytes)",
            view.index(),
            view.length()
        ));
    }
    let buf_len = buffers.get(view.buffer().index()).map_or(0, |b| b.len());
    if view
        .offset()
        .checked_add(view.length())
        .is_none_or(|e| e > buf_len)
    {
        return Err(format!(
            "bufferViews[{}] runs past the end of buffers[{}]",
            view.index(),
            view.buffer().index()
        ));
    }
    Ok(())
}

/// Collects a reader's items, checking that it yields exactly `count` of them.
pub fn collect<T>(
    file: &str,
    at: &str,
    count: usize,
    items: Option<impl Iterator<Item = T>>,
) -> Result<Vec<T>, GltfError> {
    let v: Vec<T> = items
        .ok_or_else(|| GltfError::Invalid(format!("{file}: {at}: cannot be read")))?
        .collect();
    if v.len() != count {
        return Err(GltfError::Invalid(format!(
            "{file}: {at}: read {} elements, expected {count}",
            v.len()
        )));
    }
    Ok(v)
}
