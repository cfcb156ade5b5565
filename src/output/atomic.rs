//! Atomic file writes: a frame appears under its final name complete or not at all.
//!
//! A file is first written to a temporary sibling `.<name>.tmp-<pid>-<n>` in the same
//! folder (so the rename cannot cross file systems), flushed and synced, then renamed
//! over the final name. On any error the temporary file is removed. A process killed
//! mid-write may leave a `.…tmp-…` file behind, but never a truncated frame under the
//! final name. [`FailAfter`] simulates such a crash for tests.
//!
//! This file moves bytes only; it does not know image formats.

use std::fs::File;
use std::io::{self, BufWriter, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use super::error::OutputError;

/// A writer that fails with an I/O error once `limit` bytes have gone through it
/// (`None`: never). Seeks pass through.
#[derive(Debug)]
pub struct FailAfter<W> {
    inner: W,
    remaining: Option<u64>,
}

impl<W> FailAfter<W> {
    /// Wraps `inner`, failing after `limit` bytes when `limit` is `Some`.
    pub fn new(inner: W, limit: Option<u64>) -> Self {
        FailAfter {
            inner,
            remaining: limit,
        }
    }

    /// The wrapped writer.
    pub fn into_inner(self) -> W {
        self.inner
    }
}

impl<W: Write> Write for FailAfter<W> {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        let n = match self.remaining {
            None => return self.inner.write(buf),
            Some(0) if !buf.is_empty() => {
                return Err(io::Error::other("injected write failure (simulated crash)"))
            }
            Some(r) => buf.len().min(r.min(usize::MAX as u64) as usize),
        };
        let written = self.inner.write(&buf[..n])?;
        self.remaining = self.remaining.map(|r| r - written as u64);
        Ok(written)
    }

    fn flush(&mut self) -> io::Result<()> {
        self.inner.flush()
    }
}

impl<W: Seek> Seek for FailAfter<W> {
    fn seek(&mut self, pos: SeekFrom) -> io::Result<u64> {
        self.inner.seek(pos)
    }
}

/// The writer encoders receive.
pub type Sink = BufWriter<FailAfter<File>>;

/// A fully written temporary file waiting to be renamed into place. Dropping it
/// without [`Staged::commit`] removes the temporary file.
#[derive(Debug)]
pub struct Staged {
    tmp: PathBuf,
    target: PathBuf,
    done: bool,
}

impl Staged {
    /// Renames the temporary file to its final name.
    pub fn commit(mut self) -> Result<PathBuf, OutputError> {
        std::fs::rename(&self.tmp, &self.target).map_err(|e| OutputError::io(&self.target, e))?;
        self.done = true;
        Ok(self.target.clone())
    }
}

impl Drop for Staged {
    fn drop(&mut self) {
        if !self.done {
            let _ = std::fs::remove_file(&self.tmp);
        }
    }
}

/// The temporary sibling of `target`: `.<name>.tmp-<pid>-<n>`.
pub fn temp_path(target: &Path) -> PathBuf {
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    let name = target
        .file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = format!(".{name}.tmp-{}-{n}", std::process::id());
    match target.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.join(tmp),
        _ => PathBuf::from(tmp),
    }
}

/// Writes `target`'s content with `encode` into a synced temporary file and returns it
/// staged for [`Staged::commit`]. On error nothing is left on disk.
pub fn stage(
    target: &Path,
    fail_after_bytes: Option<u64>,
    encode: impl FnOnce(&mut Sink) -> Result<(), OutputError>,
) -> Result<Staged, OutputError> {
    if target.file_name().is_none() {
        return Err(OutputError::invalid(
            target,
            "expected a file name, found a folder path",
        ));
    }
    let tmp = temp_path(target);
    let file = File::create_new(&tmp).map_err(|e| OutputError::io(target, e))?;
    // From here on `staged` removes the temporary file on every early return.
    let staged = Staged {
        tmp,
        target: target.to_path_buf(),
        done: false,
    };
    let mut sink = BufWriter::new(FailAfter::new(file, fail_after_bytes));
    encode(&mut sink)?;
    let file = sink
        .into_inner()
        .map_err(|e| OutputError::io(target, e.into_error()))?
        .into_inner();
    file.sync_all().map_err(|e| OutputError::io(target, e))?;
    drop(file);
    Ok(staged)
}
