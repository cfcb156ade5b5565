//! The per-frame record `--stats stats.json` writes, and the process's memory figures.
//!
//! A record is the renderer's [`FrameStats`] (stroke counts and the seconds of the
//! mesh, visibility, stroke and paint stages) plus what only the command line sees:
//! the seconds spent shading, computing motion vectors and writing files, the files
//! written, and the resident memory after the frame (Linux `/proc/self/status`). The
//! file is a JSON array of records in rendering order, written atomically when the run
//! ends, successfully or not. Frames skipped by `--resume` have no record.
//!
//! This file formats figures; it does not render or time anything itself.

use std::io::Write;
use std::path::Path;

use crate::render::FrameStats;

/// One rendered frame's figures.
#[derive(Clone, Debug, Default, serde::Serialize)]
pub struct FrameRecord {
    /// Counts and stage timings from the renderer (flattened into the record).
    #[serde(flatten)]
    pub stats: FrameStats,
    /// Culled by visibility: `culled_backface + culled_hidden`.
    pub culled_visibility: usize,
    /// Seconds spent lighting the canvas into output passes.
    pub t_shade: f64,
    /// Seconds spent computing the motion-vector pass (EXR output only; 0 otherwise).
    pub t_motion: f64,
    /// Seconds spent encoding and writing the output file(s).
    pub t_write: f64,
    /// Wall-clock seconds for the whole frame.
    pub seconds: f64,
    /// The files written.
    pub output: Vec<String>,
    /// Resident set size after the frame, in KiB (`VmRSS`; absent off Linux).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rss_kb: Option<u64>,
    /// Peak resident set size of the process so far, in KiB (`VmHWM`; absent off Linux).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub peak_rss_kb: Option<u64>,
}

/// `(VmRSS, VmHWM)` of this process in KiB, from `/proc/self/status`.
pub fn memory_kb() -> (Option<u64>, Option<u64>) {
    let Ok(text) = std::fs::read_to_string("/proc/self/status") else {
        return (None, None);
    };
    let field = |key: &str| {
        text.lines()
            .find_map(|l| l.strip_prefix(key))
            .and_then(|rest| rest.trim().trim_end_matches("kB").trim().parse().ok())
    };
    (field("VmRSS:"), field("VmHWM:"))
}

/// Writes `records` as pretty JSON to `path`, through a temporary sibling and a rename
/// so a reader never sees half a file.
pub fn write_stats(path: &Path, records: &[FrameRecord]) -> std::io::Result<()> {
    let json = serde_json::to_vec_pretty(records).map_err(std::io::Error::other)?;
    let tmp = crate::output::atomic::temp_path(path);
    let result = (|| {
        let mut f = std::fs::File::create_new(&tmp)?;
        f.write_all(&json)?;
        f.write_all(b"\n")?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_own_memory_on_linux() {
        let (rss, peak) = memory_kb();
        if cfg!(target_os = "linux") {
            let (rss, peak) = (rss.unwrap(), peak.unwrap());
            assert!(rss > 0 && peak >= rss, "rss {rss} peak {peak}");
        }
    }

    #[test]
    fn record_flattens_stats() {
        let r = FrameRecord {
            stats: FrameStats {
                frame: 12,
                painted: 3,
                ..Default::default()
            },
            ..Default::default()
        };
        let v: serde_json::Value = serde_json::to_value(&r).unwrap();
        assert_eq!(v["frame"], 12);
        assert_eq!(v["painted"], 3);
        assert!(v.get("rss_kb").is_none());
    }
}
