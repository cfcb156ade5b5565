//! The interactive preview window (minifb, X11).
//!
//! It shows the preview raster and re-renders it only when something changed: the
//! camera (left drag orbits, right or middle drag pans, the wheel zooms), the frame
//! (Left/Right step, held down they scrub; Page Up/Down jump 10; Home/End go to the
//! first/last frame; Shift + left drag scrubs), the model (B toggles between the preview
//! model and the presets' own models, i.e. the full bristle render of the current view),
//! or, with `--watch`, a watched file. C prints the current camera as a `[camera]` table
//! (and writes it to `--camera-out` if given); R returns to the scene's camera; Q or
//! Escape closes. Until the user moves the camera it follows the scene's animated camera.
//!
//! Every render is also reported on stderr, one line each, so the window can be driven
//! and checked by scripts (the Xvfb test does). The window owns no rendering logic.

use std::path::PathBuf;
use std::time::{Duration, Instant};

use minifb::{Key, KeyRepeat, MouseButton, MouseMode, Window, WindowOptions};

use super::watch::{FileWatcher, WatchSet};
use super::{Preview, PreviewError, ViewControl};

/// Settings of the window.
#[derive(Clone, Debug, Default)]
pub struct WindowConfig {
    /// First frame shown. Default: the scene's first frame.
    pub frame: Option<i64>,
    /// File the C key writes the `[camera]` table to (besides printing it). Default none.
    pub camera_out: Option<PathBuf>,
    /// Reload the scene when its files change. Default false.
    pub watch: bool,
}

/// Pixels of horizontal Shift-drag per frame when scrubbing.
const SCRUB_PX_PER_FRAME: f32 = 8.0;

struct State {
    frame: i64,
    view: Option<ViewControl>,
    full: bool,
    dirty: bool,
}

/// Opens the window and runs until it is closed.
pub fn run(mut preview: Preview, cfg: &WindowConfig) -> Result<(), PreviewError> {
    let (w, h) = preview.size();
    let title = "impasto preview";
    let mut window = Window::new(title, w as usize, h as usize, WindowOptions::default())
        .map_err(|e| PreviewError::Window(e.to_string()))?;
    window.set_target_fps(60);
    let first = cfg
        .frame
        .unwrap_or(preview.renderer.scene.file.frames.start);
    let mut st = State {
        frame: clamp_frame(&preview, first),
        view: None,
        full: false,
        dirty: true,
    };
    let mut watcher = if cfg.watch {
        Some(FileWatcher::new(Duration::from_millis(150))?)
    } else {
        None
    };
    let mut buf: Vec<u32> = Vec::new();
    let mut last_mouse: Option<(f32, f32)> = None;
    let mut scrub_acc = 0.0f32;
    while window.is_open() {
        if let Some(fw) = &mut watcher {
            let changed = fw.poll(Duration::ZERO)?;
            if !changed.is_empty() {
                let names: Vec<String> = changed.iter().map(|p| p.display().to_string()).collect();
                eprintln!("changed: {}", names.join(", "));
                let path = preview.renderer.scene.path.clone();
                match super::load_scene(&path, &preview.opts)
                    .map_err(PreviewError::from)
                    .and_then(|s| Preview::new(s, preview.opts.clone()))
                {
                    Ok(p) => {
                        preview = p;
                        st.frame = clamp_frame(&preview, st.frame);
                        st.dirty = true;
                    }
                    Err(e) => eprintln!("error: {e}\nstill showing the last good scene"),
                }
            }
        }
        if st.dirty {
            st.dirty = false;
            if let Some(fw) = &mut watcher {
                // A sequence's watched mesh is the one of the frame shown.
                fw.set(WatchSet::of(&preview.renderer.scene, st.frame))?;
            }
            render(&mut preview, &st, &mut buf, &mut window);
        }
        if buf.is_empty() {
            window.update();
        } else {
            // The painter's size: a reloaded scene may have a new canvas size, which the
            // window then stretches to its own.
            let (pw, ph) = preview.painted_size();
            window
                .update_with_buffer(&buf, pw as usize, ph as usize)
                .map_err(|e| PreviewError::Window(e.to_string()))?;
        }
        handle_keys(&window, &mut preview, &mut st, cfg)?;
        if window.is_key_down(Key::Escape) || window.is_key_down(Key::Q) {
            break;
        }
        // Mouse: motion since the last update, while a button is held.
        let pos = window.get_mouse_pos(MouseMode::Pass);
        let left = window.get_mouse_down(MouseButton::Left);
        let pan =
            window.get_mouse_down(MouseButton::Right) || window.get_mouse_down(MouseButton::Middle);
        let shift = window.is_key_down(Key::LeftShift) || window.is_key_down(Key::RightShift);
        if let (Some((x, y)), Some((lx, ly))) = (pos, last_mouse) {
            let (dx, dy) = (x - lx, y - ly);
            if (dx != 0.0 || dy != 0.0) && (left || pan) {
                let scale = preview.opts.scale;
                let (_, sh) = scene_size(&preview);
                let v = st.view.get_or_insert_with(|| {
                    ViewControl::from_camera(&preview.scene_camera(st.frame))
                });
                if left && shift {
                    scrub_acc += dx;
                    let steps = (scrub_acc / SCRUB_PX_PER_FRAME).trunc();
                    scrub_acc -= steps * SCRUB_PX_PER_FRAME;
                    st.frame = clamp_frame(&preview, st.frame + steps as i64);
                } else if left {
                    v.orbit(dx, dy);
                } else {
                    v.pan(dx / scale, dy / scale, sh);
                }
                st.dirty = true;
            }
        }
        if !left {
            scrub_acc = 0.0;
        }
        last_mouse = pos;
        if let Some((_, wy)) = window.get_scroll_wheel() {
            if wy != 0.0 {
                let frame = st.frame;
                let v = st
                    .view
                    .get_or_insert_with(|| ViewControl::from_camera(&preview.scene_camera(frame)));
                v.zoom(wy.signum() * wy.abs().clamp(1.0, 10.0));
                st.dirty = true;
            }
        }
    }
    Ok(())
}

fn scene_size(p: &Preview) -> (u32, u32) {
    let c = &p.renderer.scene.file.canvas;
    (c.width, c.height)
}

fn clamp_frame(p: &Preview, f: i64) -> i64 {
    let r = p.renderer.scene.frame_range();
    f.clamp(*r.start(), *r.end())
}

fn handle_keys(
    window: &Window,
    preview: &mut Preview,
    st: &mut State,
    cfg: &WindowConfig,
) -> Result<(), PreviewError> {
    let r = preview.renderer.scene.frame_range();
    for key in window.get_keys_pressed(KeyRepeat::Yes) {
        let before = (st.frame, st.full);
        match key {
            Key::Right => st.frame += 1,
            Key::Left => st.frame -= 1,
            Key::PageUp => st.frame += 10,
            Key::PageDown => st.frame -= 10,
            Key::Home => st.frame = *r.start(),
            Key::End => st.frame = *r.end(),
            Key::B => st.full = !st.full,
            Key::R => {
                st.view = None;
                st.dirty = true;
            }
            Key::C => {
                let v = st
                    .view
                    .unwrap_or_else(|| ViewControl::from_camera(&preview.scene_camera(st.frame)));
                let text = v.to_toml();
                println!(
                    "# camera at frame {} (paste into the scene file)\n{text}",
                    st.frame
                );
                if let Some(p) = &cfg.camera_out {
                    std::fs::write(p, &text).map_err(|e| {
                        PreviewError::Window(format!("{}: cannot write camera: {e}", p.display()))
                    })?;
                    eprintln!("wrote camera to {}", p.display());
                }
            }
            _ => {}
        }
        st.frame = clamp_frame(preview, st.frame);
        if before != (st.frame, st.full) {
            st.dirty = true;
        }
    }
    Ok(())
}

fn render(preview: &mut Preview, st: &State, buf: &mut Vec<u32>, window: &mut Window) {
    let (sw, sh) = scene_size(preview);
    let cam = st.view.map(|v| v.camera(sw, sh));
    let model = if st.full { Some("") } else { None };
    let label = if st.full {
        "full brushes".to_string()
    } else {
        preview.opts.brush_model.clone()
    };
    let t = Instant::now();
    match preview.render_with(st.frame, cam.as_ref(), model) {
        Ok(stats) => {
            preview.write_rgb32(buf);
            let ms = t.elapsed().as_secs_f64() * 1e3;
            let line = format!(
                "frame {} [{label}]: {} strokes in {ms:.0} ms (strokes {:.0} ms, paint {:.0} ms)",
                st.frame,
                stats.frame.painted,
                stats.t_stream * 1e3,
                stats.t_paint * 1e3
            );
            eprintln!("{line}");
            window.set_title(&format!("impasto preview: {line}"));
        }
        Err(e) => eprintln!("error: {e}"),
    }
}
