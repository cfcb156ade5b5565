//! Frame numbers in paths: output and sequence patterns.
//!
//! Patterns mark the frame number either with a run of `#` (padded to the run's length,
//! `shot.####.png` → `shot.0012.png`) or with `{frame}` / `{frame:04}` (padded to the
//! given width). Exactly one frame field is substituted; everything else is literal.

/// Whether `pattern` contains a frame field.
pub fn has_frame_field(pattern: &str) -> bool {
    pattern.contains('#') || pattern.contains("{frame")
}

/// `pattern` with its frame field replaced by `frame`. A pattern without a field is
/// returned unchanged. Negative frames keep their sign before the padding (`-003`).
pub fn expand_pattern(pattern: &str, frame: i64) -> String {
    let pad = |w: usize| {
        if frame < 0 {
            format!("-{:0w$}", -frame, w = w.saturating_sub(1))
        } else {
            format!("{frame:0w$}")
        }
    };
    if let Some(start) = pattern.find("{frame") {
        if let Some(len) = pattern[start..].find('}') {
            let inner = &pattern[start + 6..start + len];
            let width = inner
                .strip_prefix(':')
                .and_then(|w| w.parse::<usize>().ok())
                .unwrap_or(0);
            return format!(
                "{}{}{}",
                &pattern[..start],
                pad(width),
                &pattern[start + len + 1..]
            );
        }
    }
    if let Some(start) = pattern.find('#') {
        let n = pattern[start..].chars().take_while(|c| *c == '#').count();
        return format!("{}{}{}", &pattern[..start], pad(n), &pattern[start + n..]);
    }
    pattern.to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn patterns() {
        assert_eq!(expand_pattern("out/shot.####.png", 12), "out/shot.0012.png");
        assert_eq!(expand_pattern("a_{frame:03}.obj", 7), "a_007.obj");
        assert_eq!(expand_pattern("a_{frame}.obj", 7), "a_7.obj");
        assert_eq!(expand_pattern("f#.png", 123), "f123.png");
        assert_eq!(expand_pattern("plain.png", 3), "plain.png");
        assert_eq!(expand_pattern("x.####.exr", -3), "x.-003.exr");
        assert!(has_frame_field("x_{frame:02}.obj") && !has_frame_field("x.obj"));
    }
}

/// Parses a frame list as render-farm managers pass it: comma-separated items, each a
/// frame (`12`), a range (`1-240`) or a stepped range (`7-20:2`). Negative frames are
/// written with a leading minus (`-5--1`). The result is sorted and deduplicated.
pub fn parse_frame_spec(spec: &str) -> Result<Vec<i64>, String> {
    let bad = |item: &str, why: &str| format!("invalid frame spec `{spec}`: `{item}` {why}");
    let num = |item: &str, s: &str| {
        s.trim()
            .parse::<i64>()
            .map_err(|_| bad(item, &format!("has `{s}`, which is not an integer")))
    };
    let mut frames = Vec::new();
    if spec.trim().is_empty() {
        return Err(
            "invalid frame spec: it is empty; expected e.g. `1-48`, `12` or `1-3,5,7-20:2`".into(),
        );
    }
    for item in spec.split(',') {
        let item = item.trim();
        if item.is_empty() {
            return Err(bad(item, "is empty (two commas in a row?)"));
        }
        let (range, step) = match item.split_once(':') {
            Some((r, s)) => (r, num(item, s)?),
            None => (item, 1),
        };
        if step <= 0 {
            return Err(bad(item, "has a step that is not a positive integer"));
        }
        // Split at a '-' that is not a leading sign.
        let dash = range
            .char_indices()
            .skip(1)
            .find(|&(i, c)| c == '-' && !range[..i].ends_with('-'))
            .map(|(i, _)| i);
        let (a, b) = match dash {
            Some(i) => (num(item, &range[..i])?, num(item, &range[i + 1..])?),
            None => {
                let f = num(item, range)?;
                (f, f)
            }
        };
        if b < a {
            return Err(bad(item, "ends before it starts"));
        }
        if (b - a) / step > 1_000_000 {
            return Err(bad(item, "has more than a million frames"));
        }
        frames.extend((a..=b).step_by(step as usize));
    }
    frames.sort_unstable();
    frames.dedup();
    Ok(frames)
}

#[cfg(test)]
mod spec_tests {
    use super::parse_frame_spec as p;

    #[test]
    fn farm_specs() {
        assert_eq!(p("1-5").unwrap(), vec![1, 2, 3, 4, 5]);
        assert_eq!(p("12").unwrap(), vec![12]);
        assert_eq!(p("1-3,5,7-12:2").unwrap(), vec![1, 2, 3, 5, 7, 9, 11]);
        assert_eq!(p("3,1,2,3").unwrap(), vec![1, 2, 3]);
        assert_eq!(p("-2-1").unwrap(), vec![-2, -1, 0, 1]);
        for bad in ["", "1-", "a", "5-1", "1-10:0", "1,,2", "1-10:x", "1.5"] {
            let e = p(bad).unwrap_err();
            assert!(e.contains("frame spec"), "{bad}: {e}");
        }
    }
}
