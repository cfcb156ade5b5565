//! What a parsed Painter script holds.
//!
//! A [`Script`] is the recording's meaning for impasto: the canvas from `new_3`, and each
//! stroke with its points and the brush state (`variant`, sizes, colour, opacity, seed)
//! that was in force at its `stroke_start`. It keeps positions for messages, lists the
//! commands that were skipped, and carries no paint: [`replay`](super::replay) turns it
//! into a stroke stream.

/// A Painter brush variant as a `variant` command names it.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct VariantName {
    /// Brush library (`"Painter Brushes"`); empty when the command named only two strings.
    pub library: String,
    /// Category, e.g. `Artists' Oils`.
    pub category: String,
    /// Variant, e.g. `Blender Bristle`.
    pub variant: String,
}

/// The canvas of a `new_3` command.
#[derive(Clone, Debug, PartialEq)]
pub struct New3 {
    /// Document name.
    pub name: String,
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Resolution in pixels per inch (72 when absent).
    pub resolution: f32,
    /// Paper colour as 8-bit sRGB (white when absent).
    pub paper: [u8; 3],
    /// Line of the command.
    pub line: u32,
}

/// One `pnt` sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pnt {
    /// x in canvas pixels from the left.
    pub x: f32,
    /// y in canvas pixels from the top.
    pub y: f32,
    /// Time in 1/60 s ticks (the previous point's time when absent, else 0).
    pub time: i64,
    /// Pressure in `[0, 1]` (1 when absent; values outside are clamped).
    pub prs: f32,
    /// Tilt magnitude in `[0, 1]`, 0 upright (0 when absent; clamped).
    pub tlt: f32,
    /// Bearing of the tilt as a fraction of a full turn, `[0, 1)` (0 when absent).
    pub brg: f32,
    /// Airbrush wheel `[0, 1]` (1 when absent). Read, not simulated.
    pub whl: f32,
    /// Barrel rotation (0 when absent). Read, not simulated.
    pub rot: f32,
}

/// The brush state in force when a stroke started.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct BrushState {
    /// The last `variant`, with the line it came from.
    pub variant: Option<(VariantName, u32)>,
    /// The last `max_size_slider`, in pixels (brush diameter).
    pub max_size: Option<f32>,
    /// The last `min_radius_fraction_slider`, in `[0, 1]`.
    pub min_radius_fraction: Option<f32>,
    /// The last `stroke_opacity`, in `[0, 1]`.
    pub opacity: Option<f32>,
    /// The primary colour from the last `color`, 8-bit sRGB (black before any `color`).
    pub color: [u8; 3],
}

/// One stroke of the recording.
#[derive(Clone, Debug, PartialEq)]
pub struct ScriptStroke {
    /// Line of its `stroke_start`.
    pub line: u32,
    /// Brush state at `stroke_start`.
    pub state: BrushState,
    /// Random seed for the stroke: the last `start_random` value plus the number of strokes
    /// started since that command (0 for the first).
    pub seed: u64,
    /// The samples, possibly none, possibly repeated.
    pub points: Vec<Pnt>,
}

/// A command the reader skipped because impasto does not simulate it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Skipped {
    /// The opcode (or `pnt.<key>` for an unknown `pnt` field).
    pub name: String,
    /// 1-based line.
    pub line: u32,
    /// 1-based column.
    pub col: u32,
    /// Whether the name is a Painter command documented or seen in real recordings (as
    /// opposed to one impasto has never heard of).
    pub documented: bool,
}

/// A problem a lenient parse stepped over (each would be an error in a strict parse).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Warning {
    /// 1-based line.
    pub line: u32,
    /// 1-based column.
    pub col: u32,
    /// What was wrong.
    pub message: String,
}

/// A parsed recording.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Script {
    /// `script_version_number version N`.
    pub version: Option<u32>,
    /// `artist_name`.
    pub artist: Option<String>,
    /// The text after `start_time`.
    pub start_time: Option<String>,
    /// The text after `end_time`.
    pub end_time: Option<String>,
    /// The first `start_random`, as `(a << 32) | b`.
    pub start_random: Option<u64>,
    /// The first `new_3`.
    pub canvas: Option<New3>,
    /// Strokes in file order.
    pub strokes: Vec<ScriptStroke>,
    /// Commands skipped, in file order.
    pub skipped: Vec<Skipped>,
    /// Problems stepped over by a lenient parse, in file order.
    pub warnings: Vec<Warning>,
}

impl Script {
    /// Total number of `pnt` samples in all strokes.
    pub fn point_count(&self) -> usize {
        self.strokes.iter().map(|s| s.points.len()).sum()
    }

    /// The skipped commands grouped by name: `(name, count, lines)` sorted by name.
    pub fn skipped_summary(&self) -> Vec<(String, usize, Vec<u32>)> {
        let mut map: std::collections::BTreeMap<&str, Vec<u32>> = Default::default();
        for s in &self.skipped {
            map.entry(&s.name).or_default().push(s.line);
        }
        map.into_iter()
            .map(|(k, v)| (k.to_string(), v.len(), v))
            .collect()
    }
}
