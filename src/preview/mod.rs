//! Look-development preview: the final frame's strokes, painted fast.
//!
//! An artist tunes a painting in a loop of small edits and quick looks. The preview keeps
//! that loop honest: it paints exactly the strokes the final render will paint for a frame
//! (the same particles, the same visibility culling, the same far-to-near order, from
//! [`Renderer::stroke_stream_with_camera`]) but with a cheap brush model (`stamp` by
//! default), into a canvas that is reused from frame to frame, and without impasto
//! lighting on screen.
//!
//! `--scale` only shrinks the raster: strokes are always built and culled at the scene's
//! own resolution and then scaled geometrically ([`scale::scale_stream`]), so a half-size
//! preview shows the same stroke set as a full-size one. The camera can be replaced (the
//! interactive window's orbiting camera, [`orbit`]); the file watcher ([`watch`]) and the
//! window ([`window`]) are thin loops around [`Preview`].
//!
//! This module must not change what the final render paints: it only reads the renderer
//! and the compositor's public contracts, and it never writes into the scene.

pub mod error;
pub mod orbit;
pub mod painter;
pub mod raster;
pub mod ribbon;
pub mod scale;
pub mod srgb;
pub mod watch;
pub mod window;

use std::time::Instant;

pub use error::PreviewError;
pub use orbit::ViewControl;
pub use painter::TilePainter;
pub use raster::StampRaster;

use crate::camera::Camera;
use crate::output::FramePasses;
use crate::render::{FrameStats, RenderOptions, Renderer};
use crate::scene::Scene;
use crate::stream::StrokeStream;

/// Settings of a preview.
#[derive(Clone, Debug, PartialEq)]
pub struct PreviewOptions {
    /// Raster size relative to the scene's canvas, in (0, 4]. Default 1.
    pub scale: f32,
    /// Brush model every stroke is painted with. Default `"stamp"`.
    pub brush_model: String,
    /// Compositor tile side, pixels, 1–4096. Default 128. The picture does not depend on it.
    pub tile_size: u32,
    /// Paint the `stamp` model with the production canvas (the stamp's exact footprint,
    /// Kubelka–Munk bands, height) instead of the fast raster (approximate footprint,
    /// per-channel `K/S`; see [`raster`]). Default false.
    pub exact_stamp: bool,
    /// The glTF camera to look through (as `impasto render --camera`): by node or camera
    /// name, for a glTF file or a scene whose `[camera]` comes from one. Default none
    /// (the file's first camera, or the scene's `node`).
    pub camera: Option<String>,
}

/// The scene `path` names: a glTF file's default shot (as `impasto render shot.glb`
/// builds it) or a TOML scene, with `opts.camera` applied.
pub fn load_scene(path: &std::path::Path, opts: &PreviewOptions) -> crate::Result<Scene> {
    crate::shot::load_scene(path, opts.camera.as_deref())
}

impl Default for PreviewOptions {
    fn default() -> Self {
        PreviewOptions {
            scale: 1.0,
            brush_model: "stamp".into(),
            tile_size: 128,
            exact_stamp: false,
            camera: None,
        }
    }
}

/// Timings of one preview frame.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PreviewStats {
    /// The renderer's own per-stage counts and timings (its `t_paint` stays 0).
    pub frame: FrameStats,
    /// Seconds spent building the stroke stream (meshes, visibility, strokes, sort).
    pub t_stream: f64,
    /// Seconds spent painting it.
    pub t_paint: f64,
}

/// A scene ready to preview, with a reusable canvas.
pub struct Preview {
    /// The prepared scene (particles scattered once).
    pub renderer: Renderer,
    /// The preview settings.
    pub opts: PreviewOptions,
    painter: TilePainter,
    raster: StampRaster,
    /// Whether the last frame went to the fast raster (else to the painter).
    fast: bool,
}

impl Preview {
    /// Prepares `scene` for previewing; checks the options first.
    pub fn new(scene: Scene, opts: PreviewOptions) -> Result<Preview, PreviewError> {
        if !(opts.scale > 0.0 && opts.scale <= 4.0) {
            return Err(PreviewError::Scale(opts.scale));
        }
        if crate::brush::model_by_name(&opts.brush_model).is_none() {
            return Err(PreviewError::Model {
                name: opts.brush_model.clone(),
                available: crate::brush::model_names().join(", "),
            });
        }
        if !(1..=4096).contains(&opts.tile_size) {
            return Err(PreviewError::TileSize(opts.tile_size));
        }
        let painter = TilePainter::new(opts.tile_size);
        let raster = StampRaster::new(opts.tile_size);
        Ok(Preview {
            renderer: Renderer::new(scene)?,
            opts,
            painter,
            raster,
            fast: false,
        })
    }

    /// The preview raster's size in pixels (the scene canvas times the scale).
    pub fn size(&self) -> (u32, u32) {
        let c = &self.renderer.scene.file.canvas;
        scale::scaled_size(c.width, c.height, self.opts.scale)
    }

    /// The scene camera at `frame`, at the scene's canvas size.
    pub fn scene_camera(&self, frame: i64) -> Camera {
        self.renderer.camera(frame)
    }

    /// The frame's stroke stream through `cam` (the scene camera if `None`; a camera at
    /// the scene's canvas size), painted with `model` (the preview model if `None`, the
    /// presets' own models with `Some("")`), scaled to the preview raster.
    pub fn stream(
        &self,
        frame: i64,
        cam: Option<&Camera>,
        model: Option<&str>,
    ) -> Result<(StrokeStream, FrameStats), PreviewError> {
        let cam = cam.copied().unwrap_or_else(|| self.scene_camera(frame));
        let brush_model = match model {
            Some("") => None,
            Some(m) => Some(m.to_string()),
            None => Some(self.opts.brush_model.clone()),
        };
        let opts = RenderOptions {
            brush_model,
            ..Default::default()
        };
        let (mut stream, stats) = self
            .renderer
            .stroke_stream_with_camera(frame, &opts, &cam)?;
        scale::scale_stream(&mut stream, self.opts.scale);
        Ok((stream, stats))
    }

    /// Builds and paints one preview frame; the result stays in [`Preview::painter`].
    pub fn render(
        &mut self,
        frame: i64,
        cam: Option<&Camera>,
    ) -> Result<PreviewStats, PreviewError> {
        self.render_with(frame, cam, None)
    }

    /// [`Preview::render`] with a model override (see [`Preview::stream`]).
    pub fn render_with(
        &mut self,
        frame: i64,
        cam: Option<&Camera>,
        model: Option<&str>,
    ) -> Result<PreviewStats, PreviewError> {
        let t0 = Instant::now();
        let (stream, stats) = self.stream(frame, cam, model)?;
        let t_stream = t0.elapsed().as_secs_f64();
        let t1 = Instant::now();
        let model = model.unwrap_or(&self.opts.brush_model);
        self.fast = model == "stamp" && !self.opts.exact_stamp;
        if self.fast {
            self.raster.paint(&stream)?;
        } else {
            self.painter.paint(&stream)?;
        }
        Ok(PreviewStats {
            frame: stats,
            t_stream,
            t_paint: t1.elapsed().as_secs_f64(),
        })
    }

    /// The production-path canvas (the last frame painted with a model other than the
    /// fast stamp).
    pub fn painter(&self) -> &TilePainter {
        &self.painter
    }

    /// The fast stamp raster (the last frame painted with it).
    pub fn raster(&self) -> &StampRaster {
        &self.raster
    }

    /// Size in pixels of the last painted frame.
    pub fn painted_size(&self) -> (u32, u32) {
        if self.fast {
            (self.raster.width(), self.raster.height())
        } else {
            (self.painter.width(), self.painter.height())
        }
    }

    /// The last painted frame as `0x00RRGGBB` sRGB words (see
    /// [`StampRaster::write_rgb32`]).
    pub fn write_rgb32(&self, out: &mut Vec<u32>) {
        if self.fast {
            self.raster.write_rgb32(out)
        } else {
            self.painter.write_rgb32(out)
        }
    }

    /// The last painted frame as output passes: the fast raster's flat picture, or the
    /// production canvas shaded with the scene's impasto settings.
    pub fn passes(&self) -> Result<FramePasses, PreviewError> {
        if self.fast {
            return self.raster.passes();
        }
        let canvas = self.painter.to_canvas();
        let shade = self.renderer.scene.shade_config();
        Ok(FramePasses::from_canvas(&canvas, &shade).map_err(crate::Error::from)?)
    }
}
