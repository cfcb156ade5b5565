//! Reading OpenEXR channels by name.
//!
//! impasto's EXR frames carry `R,G,B,A,Z,motion.x,motion.y` (and optionally `motion.z`),
//! stored as half or float. This reader loads every flat channel of every layer (part)
//! of the largest resolution level as `f32`, keyed by its full name: a channel `x` in a
//! part whose layer name is `motion` is found as `motion.x`. It does not interpret the
//! values (no colour transform, no premultiplication) and does not handle deep data.

use std::path::Path;

/// The flat channels of one EXR file, all of one size.
#[derive(Debug, Clone)]
pub struct ExrChannels {
    /// Width in pixels (of the data window).
    pub width: usize,
    /// Height in pixels (of the data window).
    pub height: usize,
    /// `(full name, samples in row-major order from the top left)`.
    pub channels: Vec<(String, Vec<f32>)>,
}

impl ExrChannels {
    /// Reads all channels of `path`. The error string says what went wrong, without the
    /// path (callers add it).
    pub fn read(path: &Path) -> Result<ExrChannels, String> {
        let image = exr::prelude::read_all_flat_layers_from_file(path).map_err(|e| match e {
            exr::error::Error::Io(io) => io.to_string(),
            other => format!(
                "cannot decode OpenEXR: {}",
                super::text::printable(&other.to_string())
            ),
        })?;
        let mut size: Option<(usize, usize)> = None;
        let mut channels = Vec::new();
        for layer in &image.layer_data {
            let (w, h) = (layer.size.x(), layer.size.y());
            match size {
                None => size = Some((w, h)),
                Some(s) if s != (w, h) => {
                    return Err(format!(
                        "OpenEXR parts differ in size ({}×{} and {w}×{h}); expected one size",
                        s.0, s.1
                    ))
                }
                Some(_) => {}
            }
            let prefix = layer
                .attributes
                .layer_name
                .as_ref()
                .map(|n| format!("{n}."))
                .unwrap_or_default();
            for ch in &layer.channel_data.list {
                if ch.sampling != exr::math::Vec2(1, 1) {
                    return Err(format!(
                        "channel `{}` is subsampled; expected full resolution",
                        ch.name
                    ));
                }
                let values: Vec<f32> = ch.sample_data.values_as_f32().collect();
                channels.push((format!("{prefix}{}", ch.name), values));
            }
        }
        let (width, height) = size.ok_or_else(|| "OpenEXR file has no layers".to_string())?;
        Ok(ExrChannels {
            width,
            height,
            channels,
        })
    }

    /// The samples of channel `name`, if present.
    pub fn get(&self, name: &str) -> Option<&[f32]> {
        self.channels
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v.as_slice())
    }

    /// The names of all channels, comma-separated, for error messages.
    pub fn names(&self) -> String {
        self.channels
            .iter()
            .map(|(n, _)| n.as_str())
            .collect::<Vec<_>>()
            .join(",")
    }
}

/// True when the file at `path` starts with the OpenEXR magic number.
pub fn is_exr(path: &Path) -> std::io::Result<bool> {
    use std::io::Read;
    let mut magic = [0u8; 4];
    let mut f = std::fs::File::open(path)?;
    let n = f.read(&mut magic)?;
    Ok(n == 4 && magic == [0x76, 0x2f, 0x31, 0x01])
}
