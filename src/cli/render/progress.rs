//! What `impasto render` tells the person or the farm log while it works.
//!
//! On a terminal: an indicatif bar with ETA. Otherwise (a farm log, a pipe): one plain
//! line per frame with frame number, strokes, seconds and output path, so a log shows
//! exactly which frames finished. `--quiet` silences both. Errors are not printed here;
//! they go through the exit path in `cli::main`.

use std::path::Path;

use super::record::FrameRecord;

/// Per-frame reporting.
pub struct Progress {
    bar: Option<indicatif::ProgressBar>,
    quiet: bool,
}

impl Progress {
    /// Reporting for `n` frames.
    pub fn new(n: usize, quiet: bool) -> Progress {
        use std::io::IsTerminal;
        let bar = (!quiet && std::io::stderr().is_terminal()).then(|| {
            let b = indicatif::ProgressBar::new(n as u64);
            b.set_style(
                indicatif::ProgressStyle::with_template(
                    "{bar:40} {pos}/{len} frames  {elapsed} elapsed, ETA {eta}  {msg}",
                )
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
            );
            b
        });
        Progress { bar, quiet }
    }

    fn line(&self, msg: String) {
        match &self.bar {
            Some(b) => {
                b.set_message(msg);
                b.inc(1);
            }
            None if !self.quiet => eprintln!("{msg}"),
            None => {}
        }
    }

    /// A frame was skipped by `--resume`.
    pub fn skipped(&self, frame: i64, path: &Path) {
        self.line(format!(
            "frame {frame}: exists, skipped -> {}",
            path.display()
        ));
    }

    /// A frame was written.
    pub fn done(&self, r: &FrameRecord) {
        let s = &r.stats;
        self.line(format!(
            "frame {}: {} strokes ({} culled: {} view, {} back-facing, {} hidden{}) in {:.2} s -> {}",
            s.frame,
            s.painted,
            s.generated - s.painted,
            s.culled_view,
            s.culled_backface,
            s.culled_hidden,
            if s.culled_layer > 0 {
                format!(", {} outside their layer's light", s.culled_layer)
            } else {
                String::new()
            },
            r.seconds,
            r.output.join(", ")
        ));
    }

    /// All frames are done.
    pub fn finish(&self) {
        if let Some(b) = &self.bar {
            b.finish();
        }
    }
}
