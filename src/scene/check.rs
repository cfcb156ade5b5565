//! Value checks shared by the scene tables.
//!
//! Serde checks types; these check the values serde cannot (colour ranges, finite
//! vectors). Each appends a message naming the key to `errs` and never stops at the
//! first problem, so one validation pass reports everything wrong with a scene. Both the
//! top-level tables ([`super::spec`]) and `[[objects]]` ([`super::object`]) use them, so
//! they live apart from either.

/// Reports `key` unless each of `c`'s components is an 8-bit colour value in 0–255.
pub(super) fn check_rgb(key: &str, c: [f32; 3], errs: &mut Vec<String>) {
    if c.iter().any(|v| !(0.0..=255.0).contains(v)) {
        errs.push(format!("{key}: {c:?} must be three numbers in 0–255"));
    }
}

/// Reports `key` unless every component of `v` is finite.
pub(super) fn check_vec(key: &str, v: [f32; 3], errs: &mut Vec<String>) {
    if v.iter().any(|x| !x.is_finite()) {
        errs.push(format!("{key}: {v:?} must be finite"));
    }
}
