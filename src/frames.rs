//! Frame specs and output-path patterns, as render farm managers pass them.
//!
//! A frame spec is what `--frames` takes: a comma-separated list of items, each a single
//! frame (`12`), an inclusive range (`1-240`) or a stepped range (`7-20:2`, i.e. 7, 9, …,
//! 19). Frame numbers may be negative (`-5--1`). The result is the sorted set of frames:
//! overlapping items are merged, so `1-3,2` is frames 1, 2, 3.
//!
//! An output pattern names one file per frame: each run of `#` is replaced by the frame
//! number zero-padded to the run's length (`shot.####.exr` → `shot.0012.exr`), and
//! `{frame}` / `{frame:0N}` by the unpadded / N-wide zero-padded number.
//!
//! This module only parses and formats. It must not touch the file system or decide
//! which frames exist; callers do that.

use thiserror::Error;

/// The most frames one spec may expand to; guards against `1-999999999999` exhausting
/// memory.
pub const MAX_FRAMES: usize = 1_000_000;

/// A malformed frame spec. Every message quotes the offending item.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum FrameSpecError {
    /// The spec was empty or only whitespace.
    #[error("empty frame spec: expected e.g. `1-48`, `12` or `1-3,5,7-20:2`")]
    Empty,
    /// An item between commas was empty (`1,,3` or a trailing comma).
    #[error("frame spec `{spec}`: empty item at position {position} (expected a frame, `A-B` or `A-B:STEP`)")]
    EmptyItem {
        /// The whole spec.
        spec: String,
        /// 1-based item index.
        position: usize,
    },
    /// A part of an item was not an integer.
    #[error("frame spec item `{item}`: `{text}` is not an integer frame number (expected `N`, `A-B` or `A-B:STEP`)")]
    NotANumber {
        /// The item.
        item: String,
        /// The part that failed to parse.
        text: String,
    },
    /// A range whose end lies before its start.
    #[error("frame spec item `{item}`: range end {end} is before its start {start}")]
    Reversed {
        /// The item.
        item: String,
        /// The range start.
        start: i64,
        /// The range end.
        end: i64,
    },
    /// A step that is zero or negative.
    #[error("frame spec item `{item}`: step must be a positive integer, got {step}")]
    BadStep {
        /// The item.
        item: String,
        /// The step given.
        step: i64,
    },
    /// A step on a single frame (`5:2`).
    #[error("frame spec item `{item}`: a step (`:N`) needs a range `A-B:N`")]
    StepWithoutRange {
        /// The item.
        item: String,
    },
    /// The spec expands to more than [`MAX_FRAMES`] frames.
    #[error("frame spec `{spec}` expands to more than {max} frames")]
    TooMany {
        /// The whole spec.
        spec: String,
        /// [`MAX_FRAMES`].
        max: usize,
    },
}

/// The frame-spec grammar. [`FrameSpec::parse`] turns a spec into its frames.
#[derive(Debug, Clone, Copy)]
pub struct FrameSpec;

impl FrameSpec {
    /// Parses a spec such as `1-48` or `1-3,5,7-20:2` into sorted, de-duplicated frames.
    pub fn parse(spec: &str) -> Result<Vec<i64>, FrameSpecError> {
        let trimmed = spec.trim();
        if trimmed.is_empty() {
            return Err(FrameSpecError::Empty);
        }
        let mut frames = Vec::new();
        for (i, raw) in trimmed.split(',').enumerate() {
            let item = raw.trim();
            if item.is_empty() {
                return Err(FrameSpecError::EmptyItem {
                    spec: spec.to_string(),
                    position: i + 1,
                });
            }
            let (start, end, step) = parse_item(item)?;
            // Count before allocating so absurd ranges fail fast.
            let count = ((end as i128 - start as i128) / step as i128 + 1) as u128;
            if count + frames.len() as u128 > MAX_FRAMES as u128 {
                return Err(FrameSpecError::TooMany {
                    spec: spec.to_string(),
                    max: MAX_FRAMES,
                });
            }
            let mut f = start;
            loop {
                frames.push(f);
                match f.checked_add(step) {
                    Some(n) if n <= end => f = n,
                    _ => break,
                }
            }
        }
        frames.sort_unstable();
        frames.dedup();
        Ok(frames)
    }
}

/// Parses one item into `(start, end, step)`.
fn parse_item(item: &str) -> Result<(i64, i64, i64), FrameSpecError> {
    let (range, step) = match item.split_once(':') {
        Some((r, s)) => (r, Some(s)),
        None => (item, None),
    };
    let number = |text: &str| -> Result<i64, FrameSpecError> {
        let t = text.trim();
        let ok = !t.is_empty()
            && t.strip_prefix('-')
                .unwrap_or(t)
                .chars()
                .all(|c| c.is_ascii_digit())
            && t != "-";
        match (ok, t.parse::<i64>()) {
            (true, Ok(v)) => Ok(v),
            _ => Err(FrameSpecError::NotANumber {
                item: item.to_string(),
                text: t.to_string(),
            }),
        }
    };
    // The range separator is the first `-` that is not a sign, i.e. not at the start.
    let sep = range
        .char_indices()
        .skip(1)
        .find(|&(_, c)| c == '-')
        .map(|(i, _)| i);
    let (start, end) = match sep {
        Some(i) => (number(&range[..i])?, number(&range[i + 1..])?),
        None => {
            let v = number(range)?;
            if step.is_some() {
                return Err(FrameSpecError::StepWithoutRange {
                    item: item.to_string(),
                });
            }
            (v, v)
        }
    };
    if end < start {
        return Err(FrameSpecError::Reversed {
            item: item.to_string(),
            start,
            end,
        });
    }
    let step = match step {
        Some(s) => number(s)?,
        None => 1,
    };
    if step <= 0 {
        return Err(FrameSpecError::BadStep {
            item: item.to_string(),
            step,
        });
    }
    Ok((start, end, step))
}

/// Substitutes `frame` into an output pattern: each run of `#` becomes the frame
/// zero-padded to the run's length, `{frame}` the plain number and `{frame:0N}` the
/// number zero-padded to width N. Negative frames keep their sign inside the width
/// (`-7` in `####` is `-007`, as printf's `%04d`). Any other text is copied unchanged.
pub fn expand_pattern(pattern: &str, frame: i64) -> String {
    let mut out = String::with_capacity(pattern.len() + 8);
    let mut rest = pattern;
    while let Some(c) = rest.chars().next() {
        if c == '#' {
            let run = rest.chars().take_while(|&c| c == '#').count();
            out.push_str(&format!("{frame:0run$}"));
            rest = &rest[run..];
        } else if let Some((width, len)) = brace_placeholder(rest) {
            out.push_str(&format!("{frame:0width$}"));
            rest = &rest[len..];
        } else {
            out.push(c);
            rest = &rest[c.len_utf8()..];
        }
    }
    out
}

/// True when `pattern` contains a frame placeholder, so different frames get different
/// paths.
pub fn pattern_has_frame(pattern: &str) -> bool {
    pattern.contains('#')
        || pattern
            .char_indices()
            .any(|(i, _)| brace_placeholder(&pattern[i..]).is_some())
}

/// Recognises `{frame}` or `{frame:0N}` at the start of `s`: returns (width, byte length).
fn brace_placeholder(s: &str) -> Option<(usize, usize)> {
    let body = s.strip_prefix("{frame")?;
    if body.starts_with('}') {
        return Some((0, "{frame}".len()));
    }
    let spec = body.strip_prefix(":0")?;
    let close = spec.find('}')?;
    let digits = &spec[..close];
    if digits.is_empty() || !digits.chars().all(|c| c.is_ascii_digit()) || digits.len() > 2 {
        return None;
    }
    let width: usize = digits.parse().ok()?;
    Some((width, "{frame:0".len() + close + 1))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(s: &str) -> Vec<i64> {
        FrameSpec::parse(s).unwrap()
    }

    /// Found by the scene fuzzer: a pattern with a multi-byte character and no `#` was
    /// sliced inside the character.
    #[test]
    fn patterns_with_non_ascii_characters() {
        assert!(!pattern_has_frame("out/é.png"));
        assert!(pattern_has_frame("out/é{frame:04}.png"));
        assert!(pattern_has_frame("ü.####.exr"));
        assert_eq!(expand_pattern("é{frame:03}ß.png", 7), "é007ß.png");
    }

    #[test]
    fn well_formed_specs() {
        assert_eq!(p("12"), vec![12]);
        assert_eq!(p("1-5"), vec![1, 2, 3, 4, 5]);
        assert_eq!(
            p("1-3,5,7-20:2"),
            vec![1, 2, 3, 5, 7, 9, 11, 13, 15, 17, 19]
        );
        assert_eq!(p(" 1-3 , 5 "), vec![1, 2, 3, 5]);
        assert_eq!(p("5-5"), vec![5]);
        assert_eq!(p("3,1,2-3"), vec![1, 2, 3]);
        assert_eq!(p("-3--1"), vec![-3, -2, -1]);
        assert_eq!(p("-2-1"), vec![-2, -1, 0, 1]);
        assert_eq!(p("1-10:4"), vec![1, 5, 9]);
        assert_eq!(p("0"), vec![0]);
        assert_eq!(p("1-240").len(), 240);
    }

    #[test]
    fn malformed_specs_name_the_problem() {
        let e = |s: &str| FrameSpec::parse(s).unwrap_err().to_string();
        assert!(e("").contains("empty frame spec"));
        assert!(e("   ").contains("empty frame spec"));
        assert!(e("1,,3").contains("empty item at position 2"));
        assert!(e("1-3,").contains("empty item at position 2"));
        assert!(e(",1").contains("empty item at position 1"));
        assert!(e("a").contains("`a` is not an integer"));
        assert!(e("1-b").contains("`b` is not an integer"));
        assert!(e("1-").contains("`` is not an integer"));
        assert!(e("1-3:x").contains("`x` is not an integer"));
        assert!(e("1.5").contains("`1.5` is not an integer"));
        assert!(e("+3").contains("`+3` is not an integer"));
        assert!(e("1-2-3").contains("`2-3` is not an integer"));
        assert!(e("-").contains("is not an integer"));
        assert!(e("99999999999999999999").contains("is not an integer"));
        assert!(e("10-1").contains("range end 1 is before its start 10"));
        assert!(e("1-10:0").contains("step must be a positive integer, got 0"));
        assert!(e("1-10:-2").contains("got -2"));
        assert!(e("5:2").contains("needs a range"));
        assert!(e("1-9999999999").contains("more than 1000000 frames"));
        assert!(e("1-3:1:2").contains("not an integer"));
    }

    #[test]
    fn extreme_ranges_do_not_overflow() {
        let max = i64::MAX;
        assert_eq!(p(&format!("{}-{}", max - 1, max)), vec![max - 1, max]);
        assert_eq!(p(&format!("{}-{}:5", max - 6, max)), vec![max - 6, max - 1]);
    }

    #[test]
    fn patterns() {
        assert_eq!(expand_pattern("out/shot.####.exr", 12), "out/shot.0012.exr");
        assert_eq!(expand_pattern("f#.png", 12), "f12.png");
        assert_eq!(expand_pattern("f##.png", 123), "f123.png");
        assert_eq!(expand_pattern("s.{frame:04}.exr", 7), "s.0007.exr");
        assert_eq!(expand_pattern("s.{frame}.exr", 7), "s.7.exr");
        assert_eq!(expand_pattern("####", -7), "-007");
        assert_eq!(expand_pattern("a#b##", 3), "a3b03");
        assert_eq!(expand_pattern("{frame:4}.{x}", 3), "{frame:4}.{x}");
        assert_eq!(expand_pattern("é{frame:03}", 3), "é003");
        assert!(pattern_has_frame("x.####.exr"));
        assert!(pattern_has_frame("x.{frame:04}.exr"));
        assert!(pattern_has_frame("x.{frame}.exr"));
        assert!(!pattern_has_frame("x.exr"));
        assert!(!pattern_has_frame("x.{frame:4}.exr"));
    }
}
