//! What `impasto render` tells the person or the farm log while it works.
//!
//! On a terminal: an indicatif bar with ETA. Otherwise (a farm log, a pipe): one plain
//! line per frame with frame number, strokes, seconds and output path, so a log shows
//! exactly which frames finished. Before the first frame, a long step of preflight
//! (scattering, checking every frame's mesh) is shown the same way once it has taken a
//! while ([`Step`]). `--quiet` silences all of it. Errors are not printed here;
//! they go through the exit path in `cli::main`.

use std::io::IsTerminal;
use std::path::Path;
use std::sync::{mpsc, Arc, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use super::record::FrameRecord;

/// Per-frame reporting.
pub struct Progress {
    bar: Option<indicatif::ProgressBar>,
    quiet: bool,
}

impl Progress {
    /// Reporting for `n` frames.
    pub fn new(n: usize, quiet: bool) -> Progress {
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

/// How long a step before the first frame runs before a terminal shows it.
const SHOW_AFTER: Duration = Duration::from_secs(1);
/// How long such a step runs before a log (stderr not a terminal) is told, and how
/// often after that.
const LOG_AFTER: Duration = Duration::from_secs(10);
const LOG_EVERY: Duration = Duration::from_secs(60);

/// A long step before the first frame (reading meshes, scattering particles, checking
/// every frame's mesh), so that a big job never looks hung: on a terminal, a spinner
/// with the step and the time taken, shown only once the step has taken a second; in
/// a log, a line `preflight: … still working after N s` once it has taken ten seconds,
/// and every minute after that. Nothing for quick steps, and
/// nothing with `--quiet`. Cleared when dropped.
pub struct Step {
    state: Option<Watcher>,
}

/// A running [`Step`]'s message, the sender whose drop ends it, and its thread.
type Watcher = (Arc<Mutex<String>>, mpsc::Sender<()>, JoinHandle<()>);

impl Step {
    /// Starts reporting; `message` says what is being done.
    pub fn start(message: &str, quiet: bool) -> Step {
        if quiet {
            return Step { state: None };
        }
        let msg = Arc::new(Mutex::new(message.to_string()));
        let (tx, rx) = mpsc::channel::<()>();
        let shared = msg.clone();
        let terminal = std::io::stderr().is_terminal();
        let handle = std::thread::spawn(move || watch(&shared, &rx, terminal));
        Step {
            state: Some((msg, tx, handle)),
        }
    }

    /// Says what is being done now.
    pub fn set(&self, message: String) {
        if let Some((m, _, _)) = &self.state {
            if let Ok(mut m) = m.lock() {
                *m = message;
            }
        }
    }
}

impl Drop for Step {
    fn drop(&mut self) {
        if let Some((_, tx, handle)) = self.state.take() {
            drop(tx);
            let _ = handle.join();
        }
    }
}

/// The reporting thread of a [`Step`]: waits for the step to end (the sender dropped),
/// showing it when it takes long.
fn watch(msg: &Mutex<String>, rx: &mpsc::Receiver<()>, terminal: bool) {
    let text = || msg.lock().map(|m| m.clone()).unwrap_or_default();
    let start = Instant::now();
    if terminal {
        if rx.recv_timeout(SHOW_AFTER) != Err(mpsc::RecvTimeoutError::Timeout) {
            return;
        }
        // The time shown is the step's, not the spinner's.
        let bar = indicatif::ProgressBar::new_spinner().with_elapsed(start.elapsed());
        bar.set_message(text());
        bar.set_style(
            indicatif::ProgressStyle::with_template("{spinner} preflight: {msg} ({elapsed})")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_spinner()),
        );
        bar.enable_steady_tick(Duration::from_millis(120));
        while rx.recv_timeout(Duration::from_millis(120)) == Err(mpsc::RecvTimeoutError::Timeout) {
            bar.set_message(text());
        }
        bar.finish_and_clear();
    } else {
        let mut wait = LOG_AFTER;
        while rx.recv_timeout(wait) == Err(mpsc::RecvTimeoutError::Timeout) {
            eprintln!(
                "preflight: {}: still working after {} s",
                text(),
                start.elapsed().as_secs()
            );
            wait = LOG_EVERY;
        }
    }
}
