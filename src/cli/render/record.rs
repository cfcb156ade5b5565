//! The per-frame record `--stats stats.json` writes, and the process's memory figures.
//!
//! A record is the renderer's [`FrameStats`] (stroke counts and the seconds of the
//! mesh, visibility, stroke and paint stages) plus what only the command line sees:
//! the seconds spent shading, computing motion vectors and writing files, the files
//! written, and the resident memory after the frame (Linux `/proc/self/status`). The
//! file is a JSON array of records in rendering order, streamed to a temporary file as
//! frames finish and renamed into place when the run ends, successfully or not. Frames skipped by `--resume` have no record.
//!
//! This file formats figures; it does not render or time anything itself.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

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

/// Streams records into the `--stats` file as a JSON array, one record at a time, so a
/// batch of any length holds no per-frame state in memory. The array goes to a temporary
/// sibling and is renamed into place by [`StatsWriter::finish`], so a reader never sees
/// half a file; a writer dropped unfinished removes its temporary file.
pub struct StatsWriter {
    path: PathBuf,
    tmp: PathBuf,
    out: Option<BufWriter<File>>,
    count: usize,
}

impl StatsWriter {
    /// Starts the stats file `path` (removing temporaries a killed run left behind).
    pub fn create(path: &Path) -> std::io::Result<StatsWriter> {
        super::remove_stale_temps(path);
        let tmp = crate::output::atomic::temp_path(path);
        let file = File::create_new(&tmp)?;
        let mut out = BufWriter::new(file);
        out.write_all(b"[")?;
        Ok(StatsWriter {
            path: path.to_path_buf(),
            tmp,
            out: Some(out),
            count: 0,
        })
    }

    /// Appends one record.
    pub fn push(&mut self, r: &FrameRecord) -> std::io::Result<()> {
        let Some(out) = self.out.as_mut() else {
            return Err(std::io::Error::other("stats file already finished"));
        };
        out.write_all(if self.count == 0 { b"\n" } else { b",\n" })?;
        serde_json::to_writer_pretty(&mut *out, r).map_err(std::io::Error::other)?;
        self.count += 1;
        Ok(())
    }

    /// Closes the array, syncs and renames the file into place.
    pub fn finish(mut self) -> std::io::Result<()> {
        let mut out = self
            .out
            .take()
            .ok_or_else(|| std::io::Error::other("stats file already finished"))?;
        out.write_all(b"\n]\n")?;
        let file = out.into_inner().map_err(|e| e.into_error())?;
        file.sync_all()?;
        drop(file);
        std::fs::rename(&self.tmp, &self.path)
    }
}

impl Drop for StatsWriter {
    fn drop(&mut self) {
        if self.out.is_some() || self.tmp.exists() {
            let _ = std::fs::remove_file(&self.tmp);
        }
    }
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

#[cfg(test)]
mod writer_tests {
    use super::*;

    #[test]
    fn streams_a_json_array_and_renames_on_finish() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("s.json");
        let mut w = StatsWriter::create(&p).unwrap();
        assert!(!p.exists());
        for f in [3, 1] {
            let mut r = FrameRecord::default();
            r.stats.frame = f;
            w.push(&r).unwrap();
        }
        w.finish().unwrap();
        let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&p).unwrap()).unwrap();
        let frames: Vec<i64> = v
            .as_array()
            .unwrap()
            .iter()
            .map(|r| r["frame"].as_i64().unwrap())
            .collect();
        assert_eq!(frames, vec![3, 1]);
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }

    #[test]
    fn empty_run_gives_an_empty_array_and_drop_leaves_nothing() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("s.json");
        StatsWriter::create(&p).unwrap().finish().unwrap();
        let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&p).unwrap()).unwrap();
        assert_eq!(v, serde_json::json!([]));
        let q = dir.path().join("t.json");
        drop(StatsWriter::create(&q).unwrap());
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }
}
