//! The Painter script reader: tokens to a [`Script`].
//!
//! The reader walks the token list once. A token in command position that names a command
//! impasto uses (see [`KNOWN`]) is parsed strictly: each operand must be there and be of
//! the right kind, and a value out of range is an error at its line and column. Any other
//! command is skipped together with the rest of its line (stopping early at a known
//! command name, so the single-line form of the thesis still reads), and listed in
//! [`Script::skipped`]. With [`ParseOptions::lenient`], a malformed known command becomes
//! a [`Warning`] and the reader resumes at the next line or known command.
//!
//! Every step consumes at least one token, so the reader always ends; nothing is sized
//! from a number in the file.

use super::lexer::{tokenize, Kind, Token};
use super::script::{BrushState, New3, Pnt, Script, ScriptStroke, Skipped, VariantName, Warning};
use super::{PainterError, MAX_BRUSH_SIZE, MAX_CANVAS_PIXELS, MAX_CANVAS_SIDE, MAX_COORDINATE};

/// How to read a script.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct ParseOptions {
    /// Step over malformed known commands (recording a warning) instead of failing.
    /// Default: false.
    pub lenient: bool,
}

/// The commands impasto reads; every other opcode is skipped.
pub const KNOWN: &[&str] = &[
    "script_version_number",
    "artist_name",
    "start_time",
    "end_time",
    "start_random",
    "variant",
    "max_size_slider",
    "min_radius_fraction_slider",
    "stroke_opacity",
    "build",
    "color",
    "background_color",
    "new_3",
    "stroke_start",
    "pnt",
    "stroke_end",
];

/// Painter commands seen in real recordings or documented in Painter's Tech Note #2 that
/// impasto reads past without simulating. Only used to word the skip report.
pub const DOCUMENTED: &[&str] = &[
    "penetration_slider",
    "texture",
    "grain_inverted",
    "directional_grain",
    "random_grain",
    "scale_slider",
    "paper_brightness_slider",
    "paper_contrast_slider",
    "portfolio_change",
    "gradation",
    "weaving",
    "pattern_change",
    "path_library_change",
    "nozzle_change",
    "use_brush_grid",
    "new_tool",
    "gradation_options",
    "pattern_options",
    "preserve_transparency",
    "wind_direction",
    "change_file",
    "new",
    "open",
    "clone_open",
    "clone",
    "close",
    "painter5_open",
    "size_slider",
    "plus_or_minus_size_slider",
    "concentration_slider",
    "hardness",
    "merge_mode",
    "method",
    "advance_slider",
    "min_advance_slider",
    "jitter_slider",
    "resaturation_slider",
    "bleed_slider",
    "base_angle_slider",
    "delta_angle_slider",
    "angle_delta_slider",
    "thinness_slider",
    "brush_tip",
    "new_brush_model",
    "spread_bristles",
    "edge_soften",
    "contact_slider",
    "turn_angle_slider",
    "wet_paint",
    "dry",
    "wet_fringe_slider",
    "post_diffuse_slider",
    "dry_rate_slider",
    "capillary_factor_slider",
    "oil_load_slider",
    "grain_position",
    "stroke_record",
    "stroke_start_playback",
    "stroke_playback",
    "stroke_stop_playback",
    "auto_playback",
    "frisket_start_points",
    "fpnt",
    "frisket_end_points",
    "motion_blur",
    "apply_surface_texture",
    "apply_lighting",
    "light",
    "end_lighting",
    "sharpen",
    "soften",
    "equalize",
    "posterize",
    "negative",
    "color_overlay",
    "adjust_dye_concentration",
    "rectangle_selection",
    "deselect",
    "cut",
    "copy",
    "paste",
    "float_selection",
    "float_move",
    "drop_all",
    "undo",
    "fade",
    "delay",
    "playback_session",
    "clear",
    "save_as",
    "floating_name_and_options",
    "diffuse_water_color_layer",
];

const PNT_KEYS: &[&str] = &["x", "y", "time", "prs", "tlt", "brg", "whl", "rot"];
const NEW3_KEYS: &[&str] = &[
    "width",
    "height",
    "resolution",
    "width_unit",
    "height_unit",
    "resolution_unit",
    "paper_color",
    "movie",
    "frames",
];

/// Reads a script. Errors name the line and column; see the module notes for leniency.
pub fn parse(src: &str, opts: &ParseOptions) -> Result<Script, PainterError> {
    const UNTERMINATED: &str =
        "unterminated string: expected a closing `\"` before the end of the line";
    let (toks, stepped_over) = tokenize(src, opts.lenient).map_err(|e| PainterError::Syntax {
        line: e.line,
        col: e.col,
        message: UNTERMINATED.into(),
    })?;
    let mut p = Parser {
        toks,
        pos: 0,
        lenient: opts.lenient,
        script: Script::default(),
        state: BrushState::default(),
        stroke: None,
        random_base: 0,
        since_random: 0,
        last_time: 0,
    };
    p.script.warnings = stepped_over
        .into_iter()
        .map(|e| Warning {
            line: e.line,
            col: e.col,
            message: UNTERMINATED.into(),
        })
        .collect();
    p.run()?;
    p.script.warnings.sort_by_key(|w| (w.line, w.col));
    Ok(p.script)
}

struct Fail {
    line: u32,
    col: u32,
    message: String,
}

type R<T> = Result<T, Fail>;

/// `what` was expected after `prev`, but its line ended; `t` is the next token, on a
/// later line. Reported at the end of `prev`, where the operand is missing.
fn end_of_line(prev: &Token, t: &Token, what: &str) -> Fail {
    Fail {
        line: prev.line,
        col: prev.end_col(),
        message: format!(
            "expected {what} after `{}`, found the end of the line (next is {} on line {})",
            prev.text,
            t.shown(),
            t.line
        ),
    }
}

fn fail<T>(at: &Token, message: String) -> R<T> {
    Err(Fail {
        line: at.line,
        col: at.col,
        message,
    })
}

fn is_known(t: &Token) -> bool {
    t.kind == Kind::Word && KNOWN.contains(&t.text)
}

struct Parser<'a> {
    toks: Vec<Token<'a>>,
    pos: usize,
    lenient: bool,
    script: Script,
    state: BrushState,
    stroke: Option<ScriptStroke>,
    random_base: u64,
    since_random: u64,
    last_time: i64,
}

impl<'a> Parser<'a> {
    fn run(&mut self) -> Result<(), PainterError> {
        while let Some(&t) = self.toks.get(self.pos) {
            let start = self.pos;
            let r = if t.kind == Kind::Str {
                self.pos += 1;
                fail(&t, format!("expected a command name, found {}", t.shown()))
            } else if is_known(&t) {
                self.pos += 1;
                self.command(t)
            } else {
                self.skip_unknown(t);
                Ok(())
            };
            if let Err(f) = r {
                self.problem(f)?;
                self.recover(start, t.line);
            }
        }
        if let Some(s) = self.stroke.take() {
            let f = Fail {
                line: s.line,
                col: 1,
                message: "this stroke_start has no stroke_end before the end of the file".into(),
            };
            self.problem(f)?;
            self.script.strokes.push(s);
        }
        Ok(())
    }

    /// Turns a failure into an error, or into a warning when lenient.
    fn problem(&mut self, f: Fail) -> Result<(), PainterError> {
        if !self.lenient {
            return Err(PainterError::Syntax {
                line: f.line,
                col: f.col,
                message: f.message,
            });
        }
        self.script.warnings.push(Warning {
            line: f.line,
            col: f.col,
            message: f.message,
        });
        Ok(())
    }

    /// After a failed command: resume at the next line or known command.
    fn recover(&mut self, start: usize, line: u32) {
        self.pos = self.pos.max(start + 1);
        while let Some(t) = self.toks.get(self.pos) {
            if t.line != line || is_known(t) {
                break;
            }
            self.pos += 1;
        }
    }

    fn skip_unknown(&mut self, op: Token<'a>) {
        self.script.skipped.push(Skipped {
            name: op.text.to_string(),
            line: op.line,
            col: op.col,
            documented: DOCUMENTED.contains(&op.text),
        });
        self.recover(self.pos, op.line);
    }

    fn peek(&self) -> Option<Token<'a>> {
        self.toks.get(self.pos).copied()
    }

    /// The next token as an operand of `prev`, or a failure saying `what` was expected.
    /// A token on a later line, or a command name, is reported but not consumed.
    fn operand(&mut self, prev: &Token, what: &str) -> R<Token<'a>> {
        match self.peek() {
            None => Err(Fail {
                line: prev.line,
                col: prev.end_col(),
                message: format!(
                    "expected {what} after `{}`, found the end of the file",
                    prev.text
                ),
            }),
            Some(t) if t.line != prev.line && is_known(&t) => Err(end_of_line(prev, &t, what)),
            Some(t) if is_known(&t) => fail(
                &t,
                format!(
                    "expected {what} after `{}`, found the command {}",
                    prev.text,
                    t.shown()
                ),
            ),
            Some(t) => {
                self.pos += 1;
                Ok(t)
            }
        }
    }

    /// The operand `t` of `prev` is not `what`. A token from a later line is reported at
    /// the end of `prev` (where the operand is missing) and given back for recovery.
    fn mismatch<T>(&mut self, prev: &Token, t: &Token, what: &str) -> R<T> {
        if t.line != prev.line {
            self.pos -= 1;
            return Err(end_of_line(prev, t, what));
        }
        fail(
            t,
            format!("expected {what} after `{}`, found {}", prev.text, t.shown()),
        )
    }

    fn keyword(&mut self, prev: &Token, kw: &str) -> R<Token<'a>> {
        let t = self.operand(prev, &format!("`{kw}`"))?;
        if !t.is_word(kw) {
            return self.mismatch(prev, &t, &format!("`{kw}`"));
        }
        Ok(t)
    }

    fn string(&mut self, prev: &Token) -> R<String> {
        let t = self.operand(prev, "a quoted string")?;
        if t.kind != Kind::Str {
            return self.mismatch(prev, &t, "a quoted string");
        }
        Ok(t.text.to_string())
    }

    /// A finite float operand, with its token.
    fn float(&mut self, prev: &Token) -> R<(f32, Token<'a>)> {
        let t = self.operand(prev, "a number")?;
        match t.text.parse::<f32>() {
            Ok(v) if t.kind == Kind::Word && v.is_finite() => Ok((v, t)),
            _ => self.mismatch(prev, &t, "a number"),
        }
    }

    /// An integer operand in `[lo, hi]`, with its token.
    fn int(&mut self, prev: &Token, lo: i64, hi: i64) -> R<(i64, Token<'a>)> {
        let t = self.operand(prev, "an integer")?;
        let v = match t.text.parse::<i64>() {
            Ok(v) if t.kind == Kind::Word => v,
            _ => return self.mismatch(prev, &t, "an integer"),
        };
        if v < lo || v > hi {
            return fail(
                &t,
                format!("`{}` {v} is out of range: expected {lo} to {hi}", prev.text),
            );
        }
        Ok((v, t))
    }

    /// `red R green G blue B`, each 0..=255.
    fn rgb(&mut self, prev: &Token) -> R<[u8; 3]> {
        let mut out = [0u8; 3];
        let mut last = *prev;
        for (k, name) in ["red", "green", "blue"].iter().enumerate() {
            let kw = self.keyword(&last, name)?;
            let (v, t) = self.int(&kw, 0, 255)?;
            out[k] = v as u8;
            last = t;
        }
        Ok(out)
    }

    fn command(&mut self, op: Token<'a>) -> R<()> {
        match op.text {
            "script_version_number" => {
                let kw = self.keyword(&op, "version")?;
                let (v, _) = self.int(&kw, 0, u32::MAX as i64)?;
                self.script.version.get_or_insert(v as u32);
            }
            "artist_name" => {
                let s = self.string(&op)?;
                self.script.artist.get_or_insert(s);
            }
            "start_time" | "end_time" => {
                let text = self.free_text(&op);
                if op.text == "start_time" {
                    self.script.start_time.get_or_insert(text);
                } else {
                    self.script.end_time = Some(text);
                }
            }
            "start_random" => {
                let (a, ta) = self.int(&op, 0, u32::MAX as i64)?;
                let (b, _) = self.int(&ta, 0, u32::MAX as i64)?;
                let v = ((a as u64) << 32) | b as u64;
                self.script.start_random.get_or_insert(v);
                self.random_base = v;
                self.since_random = 0;
            }
            "variant" => self.variant(op)?,
            "max_size_slider" => {
                let (v, t) = self.float(&op)?;
                if !(v > 0.0 && v <= MAX_BRUSH_SIZE) {
                    return fail(&t, format!("`max_size_slider` {v} is out of range: expected a brush size in pixels above 0 and at most {MAX_BRUSH_SIZE}"));
                }
                self.state.max_size = Some(v);
            }
            "min_radius_fraction_slider" | "stroke_opacity" => {
                let (v, t) = self.float(&op)?;
                if !(0.0..=1.0).contains(&v) {
                    return fail(
                        &t,
                        format!("`{}` {v} is out of range: expected 0 to 1", op.text),
                    );
                }
                if op.text == "stroke_opacity" {
                    self.state.opacity = Some(v);
                } else {
                    self.state.min_radius_fraction = Some(v);
                }
            }
            "build" => {}
            "color" => self.state.color = self.rgb(&op)?,
            "background_color" => {
                self.rgb(&op)?;
            }
            "new_3" => self.new_3(op)?,
            "stroke_start" => self.stroke_start(op)?,
            "pnt" => {
                let p = self.pnt(&op)?;
                match &mut self.stroke {
                    Some(s) => s.points.push(p),
                    None => {
                        return fail(
                            &op,
                            "pnt outside a stroke: expected stroke_start before it".into(),
                        )
                    }
                }
            }
            "stroke_end" => match self.stroke.take() {
                Some(s) => self.script.strokes.push(s),
                None => return fail(&op, "stroke_end without a stroke_start before it".into()),
            },
            _ => unreachable!("every KNOWN command has a branch"),
        }
        Ok(())
    }

    /// `variant "library" "category" "variant"` (or without the library).
    fn variant(&mut self, op: Token<'a>) -> R<()> {
        let mut names = Vec::new();
        while names.len() < 3 {
            match self.peek() {
                Some(t) if t.kind == Kind::Str => {
                    names.push(t.text.to_string());
                    self.pos += 1;
                }
                _ => break,
            }
        }
        let v = match names.len() {
            3 => VariantName {
                library: names[0].clone(),
                category: names[1].clone(),
                variant: names[2].clone(),
            },
            2 => VariantName {
                library: String::new(),
                category: names[0].clone(),
                variant: names[1].clone(),
            },
            _ => {
                let at = self.peek().filter(|t| t.line == op.line).unwrap_or(op);
                return fail(
                    &at,
                    "expected two or three quoted strings after `variant` \
                     (library, category, variant)"
                        .into(),
                );
            }
        };
        self.state.variant = Some((v, op.line));
        Ok(())
    }

    /// `stroke_start`: opens a stroke with the current state (an open one is an error,
    /// or with `lenient` a warning that closes it).
    fn stroke_start(&mut self, op: Token<'a>) -> R<()> {
        if let Some(open) = self.stroke.take() {
            let message = format!(
                "stroke_start inside the stroke begun at line {}: expected stroke_end first",
                open.line
            );
            if !self.lenient {
                return fail(&op, message);
            }
            self.script.warnings.push(Warning {
                line: op.line,
                col: op.col,
                message,
            });
            self.script.strokes.push(open);
        }
        self.stroke = Some(ScriptStroke {
            line: op.line,
            state: self.state.clone(),
            seed: self.random_base.wrapping_add(self.since_random),
            points: Vec::new(),
        });
        self.since_random = self.since_random.wrapping_add(1);
        Ok(())
    }

    /// `date … time H:MM [AM|PM]`: free text to the end of the line, or to the end of the
    /// `time` group (so the single-line form works), or to the next known command.
    fn free_text(&mut self, op: &Token) -> String {
        let mut parts: Vec<&str> = Vec::new();
        while let Some(t) = self.peek() {
            if t.line != op.line || is_known(&t) {
                break;
            }
            self.pos += 1;
            parts.push(t.text);
            if t.is_word("time") {
                if let Some(v) = self.peek().filter(|v| v.line == op.line && !is_known(v)) {
                    self.pos += 1;
                    parts.push(v.text);
                    if let Some(m) = self
                        .peek()
                        .filter(|m| m.line == op.line && (m.is_word("AM") || m.is_word("PM")))
                    {
                        self.pos += 1;
                        parts.push(m.text);
                    }
                }
                break;
            }
        }
        parts.join(" ")
    }

    fn new_3(&mut self, op: Token<'a>) -> R<()> {
        let name = self.string(&op)?;
        let (mut width, mut height) = (None, None);
        let mut c = New3 {
            name,
            width: 0,
            height: 0,
            resolution: 72.0,
            paper: [255, 255, 255],
            line: op.line,
        };
        let mut seen: Vec<&str> = Vec::new();
        while let Some(k) = self.peek() {
            let Some(&key) = NEW3_KEYS.iter().find(|&&n| k.is_word(n)) else {
                break;
            };
            self.pos += 1;
            if seen.contains(&key) {
                return fail(&k, format!("`{key}` given twice in new_3"));
            }
            seen.push(key);
            match key {
                "width" | "height" => {
                    let (v, t) = self.int(&k, i64::MIN, i64::MAX)?;
                    if v < 1 {
                        return fail(&t, format!("new_3 {key} {v} is out of range: expected 1 to {MAX_CANVAS_SIDE} pixels"));
                    }
                    if v > MAX_CANVAS_SIDE as i64 {
                        return fail(&t, format!("new_3 {key} {v} is too large: impasto paints canvases of at most {MAX_CANVAS_SIDE} pixels a side"));
                    }
                    if key == "width" {
                        width = Some(v as u32);
                    } else {
                        height = Some(v as u32);
                    }
                }
                "resolution" => {
                    let (v, t) = self.float(&k)?;
                    if v <= 0.0 {
                        return fail(&t, format!("new_3 resolution {v} must be above 0"));
                    }
                    c.resolution = v;
                }
                "width_unit" | "height_unit" => {
                    let (v, t) = self.int(&k, i64::MIN, i64::MAX)?;
                    if v != 1 {
                        return fail(&t, format!("new_3 {key} {v} is not supported: impasto replays canvases sized in pixels (unit 1)"));
                    }
                }
                "paper_color" => c.paper = self.rgb(&k)?,
                _ => {
                    self.int(&k, i64::MIN, i64::MAX)?;
                }
            }
        }
        let (Some(w), Some(h)) = (width, height) else {
            return fail(&op, "new_3 needs both `width` and `height`".into());
        };
        if w as u64 * h as u64 > MAX_CANVAS_PIXELS {
            return fail(&op, format!("new_3 canvas {w}×{h} is too large: impasto paints at most {MAX_CANVAS_PIXELS} pixels"));
        }
        c.width = w;
        c.height = h;
        if let Some(first) = &self.script.canvas {
            return fail(&op, format!("a second new_3 (the first is at line {}): impasto replays one canvas per recording", first.line));
        }
        self.script.canvas = Some(c);
        Ok(())
    }

    fn pnt(&mut self, op: &Token<'a>) -> R<Pnt> {
        let mut p = Pnt {
            x: f32::NAN,
            y: f32::NAN,
            time: self.last_time,
            prs: 1.0,
            tlt: 0.0,
            brg: 0.0,
            whl: 1.0,
            rot: 0.0,
        };
        let mut seen: Vec<&str> = Vec::new();
        while let Some(k) = self.peek() {
            let Some(&key) = PNT_KEYS.iter().find(|&&n| k.is_word(n)) else {
                if self.unknown_pnt_field(op) {
                    continue;
                }
                break;
            };
            self.pos += 1;
            if seen.contains(&key) {
                return fail(&k, format!("`{key}` given twice in one pnt"));
            }
            seen.push(key);
            if key == "time" {
                p.time = self.int(&k, i64::MIN, i64::MAX)?.0;
                continue;
            }
            let (v, t) = self.float(&k)?;
            match key {
                "x" | "y" => {
                    if v.abs() > MAX_COORDINATE {
                        return fail(&t, format!("pnt {key} {v} is out of range: expected at most {MAX_COORDINATE} pixels from the origin"));
                    }
                    if key == "x" {
                        p.x = v;
                    } else {
                        p.y = v;
                    }
                }
                "prs" => p.prs = v.clamp(0.0, 1.0),
                "tlt" => p.tlt = v.clamp(0.0, 1.0),
                "brg" => p.brg = v.rem_euclid(1.0),
                "whl" => p.whl = v,
                _ => p.rot = v,
            }
        }
        if p.x.is_nan() || p.y.is_nan() {
            return fail(op, "pnt needs both `x` and `y`".into());
        }
        self.last_time = p.time;
        Ok(p)
    }

    /// A `key number` pair on the pnt's own line with a key impasto does not know (a
    /// later Painter's extra field): skipped and listed as `pnt.key`.
    fn unknown_pnt_field(&mut self, op: &Token) -> bool {
        let (Some(k), Some(v)) = (self.toks.get(self.pos), self.toks.get(self.pos + 1)) else {
            return false;
        };
        let numeric = |t: &Token| t.kind == Kind::Word && t.text.parse::<f64>().is_ok();
        if k.kind != Kind::Word
            || k.line != op.line
            || v.line != op.line
            || is_known(k)
            || numeric(k)
            || !numeric(v)
        {
            return false;
        }
        self.script.skipped.push(Skipped {
            name: format!("pnt.{}", k.text),
            line: k.line,
            col: k.col,
            documented: false,
        });
        self.pos += 2;
        true
    }
}
