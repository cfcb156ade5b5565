//! # impasto
//!
//! Painterly rendering for animation, after Barbara Meier's "Painterly Rendering for
//! Animation" (SIGGRAPH 1996). Brush-stroke particles are scattered over the surfaces of
//! animated OBJ meshes, stay stuck to the geometry from frame to frame, are projected
//! through a camera and painted far to near with a simulated bristle brush on a canvas
//! that holds pigment and paint height. The height is then lit ("impasto") and written as
//! PNG/EXR frames.
//!
//! The modules follow the pipeline, in order:
//!
//! | stage | module | owns |
//! |---|---|---|
//! | scene | [`scene`] | the TOML scene file, its validation and its paths |
//! | mesh | [`mesh`] | OBJ loading through tobj, per-frame sequences, glTF nodes, topology checks |
//! | sources | [`sources`] | which file and time an object's mesh and the camera come from |
//! | particles | [`particles`] | stroke particles created once on the init frame |
//! | camera | [`camera`] | the animated pinhole camera and projection |
//! | visibility | [`visibility`] | the depth buffer that culls hidden particles |
//! | strokes | [`strokes`] | projected 2D strokes, in painting order |
//! | stream | [`stream`] | one frame's strokes with their brushes and canvas, for every back end |
//! | brush | [`brush`] | brush models (`stamp`, `bristle`, …) and TOML presets |
//! | canvas | [`canvas`] | per-pixel pigment, volume, wetness, height and grain |
//! | composite | [`composite`] | painting the stroke stream into the canvas |
//! | shade | [`shade`] | impasto lighting from the height field |
//! | output | [`output`] | PNG/EXR encoding and atomic frame writes |
//!
//! [`painter`] is a second consumer of the same stroke stream: it writes and replays
//! Corel Painter scripts. [`render`] ties the stages together for one frame. [`preview`]
//! paints the same strokes fast for look development (file watcher, interactive window).
//! [`shot`] writes a starting scene for a glTF file. [`gallery`] paints a swatch row per
//! brush preset through the compositor. [`budget`] estimates a job's particles and bytes
//! before anything large is allocated, and [`memory`] makes large allocations fallible.

pub mod anatomy;
pub mod bench;
pub mod brush;
pub mod budget;
pub mod camera;
pub mod canvas;
pub mod cli;
pub mod coherence;
pub mod color;
pub mod compare;
pub mod composite;
pub mod demo;
pub mod error;
pub mod frames;
pub mod gallery;
pub mod math;
pub mod memory;
pub mod mesh;
pub mod output;
pub mod painter;
pub mod particles;
pub mod pigment;
pub mod preview;
pub mod render;
pub mod scene;
pub mod shade;
pub mod sheet;
pub mod shot;
pub mod simd;
pub mod sizing;
pub mod sources;
pub mod stream;
pub mod strokes;
pub mod visibility;

pub use error::{Error, Result};
