//! Small scalar helpers shared by stages that otherwise have nothing in common (the
//! stroke fades in `strokes`, the brush models' edges). Pure functions of their
//! arguments; nothing here may depend on a stage's types.

/// Hermite smoothstep of `x` between `e0` and `e1`: 0 at or below `e0`, 1 at or above
/// `e1`, `3t² - 2t³` between.
#[inline]
pub fn smoothstep(e0: f32, e1: f32, x: f32) -> f32 {
    let t = ((x - e0) / (e1 - e0)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn smoothstep_known_values() {
        assert_eq!(smoothstep(0.0, 1.0, -1.0), 0.0);
        assert_eq!(smoothstep(0.0, 1.0, 0.5), 0.5);
        assert_eq!(smoothstep(0.0, 1.0, 2.0), 1.0);
        assert_eq!(smoothstep(1.0, 3.0, 1.5), 0.15625);
    }
}
