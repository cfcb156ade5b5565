//! Watching the files a preview depends on.
//!
//! A scene's picture depends on the scene file, each object's mesh (for a sequence: the
//! init frame's and the previewed frame's files) and the brush preset files in its
//! `brush_dirs`. [`WatchSet::of`] lists them; [`FileWatcher`] watches their folders with
//! the `notify` crate (folders, not files, because editors save by writing a new file and
//! renaming it over the old one) and reports, debounced, which of them changed. Events on
//! other files in the same folders, such as the preview's own output, are ignored, and so
//! are mere accesses (the preview's own reads of the files it renders would otherwise
//! trigger it again).
//!
//! [`run`] is `impasto preview --watch`: render, then re-render on every change, printing
//! what changed and how long the render took. A broken edit prints its error and the loop
//! keeps watching, with the last good set of files plus the scene file itself; it only
//! ends if the watcher itself fails.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::sync::mpsc::{channel, Receiver, RecvTimeoutError};
use std::time::{Duration, Instant};

use notify::{Event, EventKind, RecommendedWatcher, RecursiveMode, Watcher};

use super::{Preview, PreviewError, PreviewOptions};
use crate::render::mesh_path;
use crate::scene::Scene;

/// The files a preview of one frame depends on.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct WatchSet {
    /// Individual files (absolute, parent folder canonicalised).
    pub files: BTreeSet<PathBuf>,
    /// Folders whose `*.toml` files are brush presets.
    pub preset_dirs: BTreeSet<PathBuf>,
}

impl WatchSet {
    /// Only the scene file (what is left to watch when the scene does not load).
    pub fn scene_only(scene_path: &Path) -> WatchSet {
        let mut s = WatchSet::default();
        s.files.insert(normalize(scene_path));
        s
    }

    /// The scene file, its meshes (OBJ or glTF) at `frame` and at their init frames, a
    /// glTF camera's and glTF lights' files, and its preset folders.
    pub fn of(scene: &Scene, frame: i64) -> WatchSet {
        let mut s = WatchSet::scene_only(&scene.path);
        let start = scene.file.frames.start;
        for o in &scene.file.objects {
            for f in [o.init_frame(start), frame] {
                let p = mesh_path(scene, o, f);
                if !p.as_os_str().is_empty() {
                    s.files.insert(normalize(&p));
                }
            }
        }
        if let Some(g) = &scene.file.camera.gltf {
            s.files.insert(normalize(&scene.resolve(g)));
        }
        for g in scene.file.lights.iter().filter_map(|l| l.gltf.as_ref()) {
            s.files.insert(normalize(&scene.resolve(g)));
        }
        for d in &scene.file.brush_dirs {
            s.preset_dirs.insert(normalize_dir(&scene.resolve(d)));
        }
        s
    }

    /// Whether a change to `path` concerns this set.
    pub fn concerns(&self, path: &Path) -> bool {
        let p = normalize(path);
        self.files.contains(&p)
            || (p.extension().is_some_and(|e| e == "toml")
                && p.parent().is_some_and(|d| self.preset_dirs.contains(d)))
    }

    /// The set of folders to watch.
    fn folders(&self) -> BTreeSet<PathBuf> {
        let mut d: BTreeSet<PathBuf> = self
            .files
            .iter()
            .filter_map(|f| f.parent().map(Path::to_path_buf))
            .collect();
        d.extend(self.preset_dirs.iter().cloned());
        d.into_iter().filter(|p| p.is_dir()).collect()
    }
}

/// Absolute path with its folder canonicalised (the file itself may not exist).
fn normalize(p: &Path) -> PathBuf {
    let abs = std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf());
    match (abs.parent(), abs.file_name()) {
        (Some(dir), Some(name)) => normalize_dir(dir).join(name),
        _ => abs,
    }
}

fn normalize_dir(d: &Path) -> PathBuf {
    std::fs::canonicalize(d)
        .unwrap_or_else(|_| std::path::absolute(d).unwrap_or_else(|_| d.to_path_buf()))
}

/// A debounced watcher over a [`WatchSet`]'s folders.
pub struct FileWatcher {
    watcher: RecommendedWatcher,
    rx: Receiver<notify::Result<Event>>,
    debounce: Duration,
    set: WatchSet,
    watching: BTreeSet<PathBuf>,
}

impl FileWatcher {
    /// A watcher that reports changes once `debounce` has passed without a new one.
    pub fn new(debounce: Duration) -> Result<FileWatcher, PreviewError> {
        let (tx, rx) = channel();
        let watcher =
            notify::recommended_watcher(tx).map_err(|e| PreviewError::Watch(e.to_string()))?;
        Ok(FileWatcher {
            watcher,
            rx,
            debounce,
            set: WatchSet::default(),
            watching: BTreeSet::new(),
        })
    }

    /// Watches `set` from now on.
    pub fn set(&mut self, set: WatchSet) -> Result<(), PreviewError> {
        let want = set.folders();
        for d in self.watching.difference(&want) {
            let _ = self.watcher.unwatch(d);
        }
        for d in want.difference(&self.watching) {
            self.watcher
                .watch(d, RecursiveMode::NonRecursive)
                .map_err(|e| PreviewError::Watch(format!("{}: {e}", d.display())))?;
        }
        self.watching = want;
        self.set = set;
        Ok(())
    }

    /// The watched files an event changed (none for accesses and unrelated files).
    fn relevant(
        &self,
        r: notify::Result<Event>,
        out: &mut BTreeSet<PathBuf>,
    ) -> Result<(), PreviewError> {
        let e = r.map_err(|e| PreviewError::Watch(e.to_string()))?;
        if matches!(e.kind, EventKind::Access(_)) {
            return Ok(());
        }
        for p in &e.paths {
            if self.set.concerns(p) {
                out.insert(normalize(p));
            }
        }
        Ok(())
    }

    /// Waits up to `timeout` for a change to a watched file, then until the files have
    /// been quiet for the debounce time; returns the changed files, sorted (empty if
    /// nothing changed within `timeout`).
    pub fn poll(&self, timeout: Duration) -> Result<Vec<PathBuf>, PreviewError> {
        let mut changed = BTreeSet::new();
        let deadline = Instant::now() + timeout;
        while changed.is_empty() {
            let left = deadline.saturating_duration_since(Instant::now());
            let r = match self.rx.recv_timeout(left) {
                Ok(r) => r,
                Err(RecvTimeoutError::Timeout) => return Ok(Vec::new()),
                Err(RecvTimeoutError::Disconnected) => return Err(stopped()),
            };
            self.relevant(r, &mut changed)?;
        }
        loop {
            match self.rx.recv_timeout(self.debounce) {
                Ok(r) => self.relevant(r, &mut changed)?,
                Err(RecvTimeoutError::Timeout) => break,
                Err(RecvTimeoutError::Disconnected) => return Err(stopped()),
            }
        }
        Ok(changed.into_iter().collect())
    }
}

fn stopped() -> PreviewError {
    PreviewError::Watch("the file watcher stopped".into())
}

/// What `impasto preview --watch` needs.
#[derive(Clone, Debug)]
pub struct WatchOptions {
    /// The scene file.
    pub scene: PathBuf,
    /// Frame to preview.
    pub frame: i64,
    /// Output image path (written atomically on every successful render).
    pub out: PathBuf,
    /// Preview settings.
    pub preview: PreviewOptions,
    /// Quiet time after the last file event before re-rendering. Default 150 ms.
    pub debounce: Duration,
}

/// Loads the scene, renders one preview frame and writes it; returns the files it read.
pub fn render_to_file(
    scene_path: &Path,
    frame: i64,
    out: &Path,
    opts: &PreviewOptions,
) -> Result<(WatchSet, String), PreviewError> {
    let t = Instant::now();
    let scene = super::load_scene(scene_path, opts)?;
    let set = WatchSet::of(&scene, frame);
    if !scene.frame_range().contains(&frame) {
        return Err(crate::Error::Invalid(format!(
            "{}: frame {frame} is outside the scene's frames {}-{}",
            scene_path.display(),
            scene.file.frames.start,
            scene.file.frames.end
        ))
        .into());
    }
    let mut preview = Preview::new(scene, opts.clone())?;
    let stats = preview.render(frame, None)?;
    let passes = preview.passes()?;
    crate::output::write_passes(&passes, out, &crate::output::OutputOptions::default())
        .map_err(crate::Error::from)?;
    let (w, h) = preview.size();
    let msg = format!(
        "frame {frame}: {} strokes, {w}×{h}, in {:.0} ms (strokes {:.0} ms, paint {:.0} ms) -> {}",
        stats.frame.painted,
        t.elapsed().as_secs_f64() * 1e3,
        stats.t_stream * 1e3,
        stats.t_paint * 1e3,
        out.display()
    );
    Ok((set, msg))
}

/// Renders, then re-renders on every change until the watcher fails. Progress and
/// errors go to `log`, one message per call.
pub fn run(opts: &WatchOptions, mut log: impl FnMut(&str)) -> Result<(), PreviewError> {
    let mut watcher = FileWatcher::new(opts.debounce)?;
    let mut last_good = WatchSet::scene_only(&opts.scene);
    let set = attempt(opts, "", &mut last_good, &mut log);
    watcher.set(set)?;
    log(&format!(
        "watching {} file(s) and {} preset folder(s); Ctrl-C to stop",
        watcher.set.files.len(),
        watcher.set.preset_dirs.len()
    ));
    loop {
        let changed = watcher.poll(Duration::from_secs(3600))?;
        if changed.is_empty() {
            continue;
        }
        let names: Vec<String> = changed.iter().map(|p| p.display().to_string()).collect();
        let why = format!("changed: {}\n", names.join(", "));
        let set = attempt(opts, &why, &mut last_good, &mut log);
        watcher.set(set)?;
    }
}

/// One render for the loop: on success the new file set, on failure the last good set
/// plus the scene file.
fn attempt(
    opts: &WatchOptions,
    why: &str,
    last_good: &mut WatchSet,
    log: &mut impl FnMut(&str),
) -> WatchSet {
    match render_to_file(&opts.scene, opts.frame, &opts.out, &opts.preview) {
        Ok((set, msg)) => {
            log(&format!("{why}rendered {msg}"));
            *last_good = set.clone();
            set
        }
        Err(e) => {
            log(&format!("{why}error: {e}"));
            log("still watching; fix the file and save again");
            let mut set = last_good.clone();
            set.files.insert(normalize(&opts.scene));
            set
        }
    }
}
