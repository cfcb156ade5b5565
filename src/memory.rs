//! Fallible reservation of the large per-frame fields.
//!
//! The render's budget check (`impasto render`'s preflight) refuses a frame whose
//! estimated bytes exceed the memory limit before anything is allocated. This module is
//! the second line: just before a frame-sized field is allocated, [`reserve`] asks the
//! allocator for the same number of bytes, fallibly, and gives the space back. Where
//! that fails (an address-space or RAM limit the estimate did not foresee, or
//! `--max-memory` set above what the machine has) the caller gets
//! a [`MemoryError`], which names the field and its size, instead of the abort
//! an infallible allocation gives. The fields themselves are then allocated as zeroed
//! (lazily mapped) memory as before, so a fresh frame costs no page it does not touch.
//!
//! It must not hold memory: a reservation is released before it returns.

/// A frame-sized field that could not be allocated.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error(
    "cannot allocate the {what} ({}): out of memory; lower the canvas size, or (for \
     `render`) the memory budget `--max-memory`, so that such a frame is refused before \
     rendering",
    bytes_text(*bytes as f64)
)]
pub struct MemoryError {
    /// The field.
    pub what: &'static str,
    /// Its size in bytes.
    pub bytes: u64,
}

/// Checks that `count` values of `T` for `what` can be allocated now; the space is
/// released again before this returns.
pub fn reserve<T>(what: &'static str, count: usize) -> Result<(), MemoryError> {
    let bytes = (count as u128) * std::mem::size_of::<T>() as u128;
    let mut probe: Vec<T> = Vec::new();
    probe.try_reserve_exact(count).map_err(|_| MemoryError {
        what,
        bytes: bytes.min(u64::MAX as u128) as u64,
    })
}

/// Bytes as KiB, MiB or GiB, for messages ("unbounded memory" when infinite).
pub fn bytes_text(v: f64) -> String {
    if !v.is_finite() {
        return "unbounded memory".into();
    }
    let gib = v / (1u64 << 30) as f64;
    if gib >= 1.0 {
        format!("{gib:.1} GiB")
    } else if v >= (1u64 << 20) as f64 {
        format!("{:.0} MiB", v / (1u64 << 20) as f64)
    } else {
        format!("{:.0} KiB", v / 1024.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn small_reservations_pass_and_impossible_ones_are_errors() {
        reserve::<f32>("a test field", 1 << 20).unwrap();
        let e = reserve::<f32>("an impossible field", usize::MAX / 2).unwrap_err();
        let msg = e.to_string();
        assert!(msg.contains("an impossible field"), "{msg}");
        assert!(msg.contains("out of memory"), "{msg}");
    }

    #[test]
    fn sizes_read_as_people_write_them() {
        assert_eq!(bytes_text((512 * 1024) as f64), "512 KiB");
        assert_eq!(bytes_text((3 * 1024 * 1024) as f64), "3 MiB");
        assert_eq!(bytes_text(3_872_000_000.0), "3.6 GiB");
    }
}
