//! OpenEXR encoding of every render pass, in scene-linear values.
//!
//! One scan-line part, no layer name, channels (sorted as OpenEXR stores them):
//! `A, B, G, N.x, N.y, N.z, R, Z, height`; when the frame has motion,
//! `motion.x, motion.y`; when it has object passes ([`super::ids`]), the `uint`
//! channels `id.object, id.stroke` and the mattes `matte.<name>`. Each float pass is
//! half or float as [`ExrPrecision`] says (mattes as `A`). The data window is the canvas
//! rectangle at its absolute position; the display window is the full frame. The header
//! always carries `chromaticities` (Rec. 709 primaries, D65 white: impasto's linear RGB)
//! and, with object passes, the object name table ([`super::ids::OBJECTS_ATTRIBUTE`]).
//! The channel table and conventions are in `docs/output.md`. This file encodes into a
//! writer; it does not pick names or write atomically.

use std::io::{Seek, Write};
use std::path::Path;

use exr::block::writer::ChunksWriter;
use exr::prelude::*;
use rayon::prelude::*;

use super::error::OutputError;
use super::ids::{matte_channels, object_table, OBJECTS_ATTRIBUTE};
use super::options::{ExrColor, ExrCompression, ExrPrecision, OutputOptions, Precision};
use super::passes::FramePasses;

/// Every fixed channel name impasto can write, in the order [`channels`] lists them
/// (the mattes, `matte.<name>`, come last, one per object).
pub const CHANNEL_NAMES: [&str; 13] = [
    "R",
    "G",
    "B",
    "A",
    "Z",
    "height",
    "N.x",
    "N.y",
    "N.z",
    "motion.x",
    "motion.y",
    "id.object",
    "id.stroke",
];

/// The CIE xy chromaticities of impasto's linear RGB: the Rec. 709 / sRGB primaries and
/// the D65 white point.
pub fn rec709_chromaticities() -> exr::meta::attribute::Chromaticities {
    exr::meta::attribute::Chromaticities {
        red: Vec2(0.64, 0.33),
        green: Vec2(0.30, 0.60),
        blue: Vec2(0.15, 0.06),
        white: Vec2(0.3127, 0.3290),
    }
}

/// Channel `k` of an interleaved `stride`-channel buffer, mapped by `f(pixel, value)`
/// and stored at precision `p`. Parallel, order-preserving (deterministic).
fn gather(
    src: &[f32],
    stride: usize,
    k: usize,
    p: Precision,
    f: impl Fn(usize, f32) -> f32 + Sync,
) -> FlatSamples {
    let n = src.len() / stride;
    let value = |i: usize| f(i, src[i * stride + k]);
    match p {
        Precision::Half => FlatSamples::F16(
            (0..n)
                .into_par_iter()
                .map(|i| f16::from_f32(value(i)))
                .collect(),
        ),
        Precision::Float => FlatSamples::F32((0..n).into_par_iter().map(value).collect()),
    }
}

/// The named channel values of `passes` (row-major, x fastest) with their precision,
/// before OpenEXR sorting. `R,G,B` are premultiplied when `opts.exr_color` says so; bare
/// pixels (non-finite depth) get `opts.bare_depth` in `Z`.
pub fn channels(passes: &FramePasses, opts: &OutputOptions) -> Vec<(String, FlatSamples)> {
    let pr: ExrPrecision = opts.exr_precision;
    let premul = opts.exr_color == ExrColor::Premultiplied;
    let rgb = passes.rgb.as_standard_layout();
    let alpha = passes.alpha.as_standard_layout();
    let depth = passes.depth.as_standard_layout();
    let height = passes.height.as_standard_layout();
    let normal = passes.normal.as_standard_layout();
    let (rgb, alpha, depth, height, normal) = (
        rgb.as_slice().unwrap_or(&[]),
        alpha.as_slice().unwrap_or(&[]),
        depth.as_slice().unwrap_or(&[]),
        height.as_slice().unwrap_or(&[]),
        normal.as_slice().unwrap_or(&[]),
    );
    let mut out = Vec::with_capacity(11);
    for (k, name) in ["R", "G", "B"].into_iter().enumerate() {
        let c = gather(
            rgb,
            3,
            k,
            pr.color,
            |i, v| if premul { v * alpha[i] } else { v },
        );
        out.push((name.into(), c));
    }
    out.push(("A".into(), gather(alpha, 1, 0, pr.alpha, |_, v| v)));
    let bare = opts.bare_depth;
    out.push((
        "Z".into(),
        gather(
            depth,
            1,
            0,
            pr.depth,
            |_, d| if d.is_finite() { d } else { bare },
        ),
    ));
    out.push(("height".into(), gather(height, 1, 0, pr.height, |_, v| v)));
    for (k, name) in ["N.x", "N.y", "N.z"].into_iter().enumerate() {
        out.push((name.into(), gather(normal, 3, k, pr.normal, |_, v| v)));
    }
    if let Some(m) = &passes.motion {
        let m = m.as_standard_layout();
        let m = m.as_slice().unwrap_or(&[]);
        for (k, name) in ["motion.x", "motion.y"].into_iter().enumerate() {
            out.push((name.into(), gather(m, 2, k, pr.motion, |_, v| v)));
        }
    }
    object_channels(passes, pr.alpha, &mut out);
    out
}

/// Appends the object passes of `passes` (ids as `uint`, mattes at `matte`) to `out`.
fn object_channels(passes: &FramePasses, matte: Precision, out: &mut Vec<(String, FlatSamples)>) {
    let o = &passes.objects;
    for (name, id) in [("id.object", &o.object_id), ("id.stroke", &o.stroke_id)] {
        if let Some(a) = id {
            let a = a.as_standard_layout();
            out.push((name.into(), FlatSamples::U32(a.iter().copied().collect())));
        }
    }
    if let Some(m) = &o.mattes {
        let m = m.as_standard_layout();
        let m = m.as_slice().unwrap_or(&[]);
        let n = o.names.len();
        for (k, name) in matte_channels(&o.names).into_iter().enumerate() {
            out.push((name, gather(m, n, k, matte, |_, v| v)));
        }
    }
}

fn exr_err(path: &Path, e: exr::error::Error) -> OutputError {
    match e {
        exr::error::Error::Io(io) => OutputError::io(path, io),
        exr::error::Error::NotSupported(m) => {
            OutputError::unsupported(path, format!("OpenEXR: {m}"))
        }
        other => OutputError::invalid(path, format!("OpenEXR encoding failed: {other}")),
    }
}

/// Encodes `passes` as an OpenEXR file into `sink`; `path` names the file in errors.
pub fn encode_exr<W: Write + Seek>(
    passes: &FramePasses,
    opts: &OutputOptions,
    sink: W,
    path: &Path,
) -> std::result::Result<(), OutputError> {
    passes.check(path)?;
    let (h, w) = passes.alpha.dim();
    // The channels' copies (at most thirteen of 32 bits and the mattes) before they are
    // made.
    let mattes = passes
        .objects
        .mattes
        .as_ref()
        .map_or(0, |_| passes.objects.names.len());
    crate::memory::reserve::<f32>("EXR encoder's channel copies", (13 + mattes) * w * h)?;
    let list: SmallVec<[AnyChannel<FlatSamples>; 4]> = channels(passes, opts)
        .into_iter()
        .map(|(name, s)| AnyChannel::new(name.as_str(), s))
        .collect();
    let compression = match opts.exr_compression {
        ExrCompression::None => Compression::Uncompressed,
        ExrCompression::Rle => Compression::RLE,
        ExrCompression::Zip => Compression::ZIP16,
        ExrCompression::Piz => Compression::PIZ,
    };
    let encoding = Encoding {
        compression,
        blocks: Blocks::ScanLines,
        line_order: LineOrder::Increasing,
    };
    let mut attrs = LayerAttributes {
        layer_position: Vec2(passes.x0, passes.y0),
        ..LayerAttributes::default()
    };
    attrs.software_name = Some(Text::from("impasto"));
    if passes.objects.any() {
        // One attribute only: the crate writes custom attributes in hash-map order,
        // which would make the bytes of a file with several vary from run to run.
        let table = object_table(&passes.objects.names);
        attrs.other.insert(
            Text::from(OBJECTS_ATTRIBUTE),
            exr::meta::attribute::AttributeValue::Text(Text::from_slice_unchecked(
                table.as_bytes(),
            )),
        );
    }
    let layer = Layer::new((w, h), attrs, encoding, AnyChannels::sort(list));
    let mut image = Image::from_layer(layer);
    image.attributes.chromaticities = Some(rec709_chromaticities());
    let full = Vec2(passes.full_width as usize, passes.full_height as usize);
    if full.0 > 0 && full.1 > 0 {
        image.attributes.display_window = IntegerBounds::new(Vec2(0, 0), full);
    }
    let headers = image.write().infer_meta_data();
    let chunks = compress_blocks(&image.layer_data.channel_data.list, w, &headers)
        .map_err(|e| exr_err(path, e))?;
    exr::block::write(sink, headers, true, |_, writer| {
        for (index, chunk) in chunks {
            writer.write_chunk(index, chunk)?;
        }
        Ok(())
    })
    .map_err(|e| exr_err(path, e))
}

/// Every block of the (single, scan-line) layer, laid out and compressed in parallel,
/// as `(index in increasing y, chunk)` in file order.
///
/// This bypasses the `exr` crate's own writer, which gathers each block's bytes sample
/// by sample through generic per-channel writers on one thread: here each block copies
/// its rows straight out of the channel arrays (OpenEXR block layout: for each line, for
/// each channel in sorted order, the line's samples, native endian; the crate converts
/// to little endian while compressing).
fn compress_blocks(
    channels: &[AnyChannel<FlatSamples>],
    width: usize,
    headers: &[exr::meta::header::Header],
) -> exr::error::Result<Vec<(usize, exr::block::chunk::Chunk)>> {
    let blocks: Vec<(usize, exr::block::BlockIndex)> =
        exr::block::enumerate_ordered_header_block_indices(headers).collect();
    let bytes_per_pixel: usize = headers[0].channels.bytes_per_pixel;
    blocks
        .into_par_iter()
        .map(|(i, index)| {
            let (x0, y0) = (index.pixel_position.0, index.pixel_position.1);
            let (bw, bh) = (index.pixel_size.0, index.pixel_size.1);
            let mut data = Vec::with_capacity(bytes_per_pixel * bw * bh);
            for y in y0..y0 + bh {
                let row = y * width + x0..y * width + x0 + bw;
                for ch in channels {
                    match &ch.sample_data {
                        FlatSamples::F16(v) => {
                            for s in &v[row.clone()] {
                                data.extend_from_slice(&s.to_bits().to_ne_bytes());
                            }
                        }
                        FlatSamples::F32(v) => {
                            for s in &v[row.clone()] {
                                data.extend_from_slice(&s.to_ne_bytes());
                            }
                        }
                        FlatSamples::U32(v) => {
                            for s in &v[row.clone()] {
                                data.extend_from_slice(&s.to_ne_bytes());
                            }
                        }
                    }
                }
            }
            exr::block::UncompressedBlock { index, data }
                .compress_to_chunk(headers)
                .map(|c| (i, c))
        })
        .collect()
}
