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
//! The last line is [`ExitOnOom`], the `impasto` binary's global allocator: an
//! allocation the system refuses anywhere else (one this module does not guard) ends
//! the process with exit code 2 and a message, instead of Rust's abort. Allocations made
//! through [`fallibly`] (as [`reserve`]'s are) are left to fail as errors.
//!
//! It must not hold memory: a reservation is released before it returns.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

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
    fallibly(|| probe.try_reserve_exact(count)).map_err(|_| MemoryError {
        what,
        bytes: bytes.min(u64::MAX as u128) as u64,
    })
}

thread_local! {
    /// Whether this thread is inside [`fallibly`].
    static FALLIBLE: Cell<bool> = const { Cell::new(false) };
}

/// Runs `f`, whose allocations (`try_reserve` and the like) may fail as errors: under
/// [`ExitOnOom`], a refused allocation outside of this ends the process.
pub fn fallibly<R>(f: impl FnOnce() -> R) -> R {
    let was = FALLIBLE.with(|c| c.replace(true));
    let r = f();
    FALLIBLE.with(|c| c.set(was));
    r
}

/// The system allocator, except that an allocation it refuses outside of [`fallibly`]
/// prints `error: out of memory …` and exits with code 2 (bad input: a size the user
/// asked for) instead of aborting. The `impasto` binary installs it with
/// `#[global_allocator]`.
pub struct ExitOnOom;

impl ExitOnOom {
    #[cold]
    fn refused(&self, layout: Layout) -> *mut u8 {
        if FALLIBLE.try_with(Cell::get).unwrap_or(false) {
            return std::ptr::null_mut();
        }
        // No allocation from here on: the size is written into a buffer on the stack.
        let mut digits = [0u8; 20];
        let mut n = layout.size();
        let mut i = digits.len();
        loop {
            i -= 1;
            digits[i] = b'0' + (n % 10) as u8;
            n /= 10;
            if n == 0 {
                break;
            }
        }
        use std::io::Write as _;
        let mut err = std::io::stderr().lock();
        let _ = err.write_all(b"error: out of memory: could not allocate ");
        let _ = err.write_all(&digits[i..]);
        let _ = err.write_all(
            b" bytes; lower the canvas size or the density, or give the process more memory \
              (the budget's estimate did not foresee this: see docs/farm.md)\n",
        );
        std::process::exit(2)
    }
}

// SAFETY: every call is passed to `System` unchanged; only a null result is acted on.
unsafe impl GlobalAlloc for ExitOnOom {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let p = unsafe { System.alloc(layout) };
        if p.is_null() {
            return self.refused(layout);
        }
        p
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        let p = unsafe { System.alloc_zeroed(layout) };
        if p.is_null() {
            return self.refused(layout);
        }
        p
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let p = unsafe { System.realloc(ptr, layout, new_size) };
        if p.is_null() {
            // SAFETY: `realloc`'s contract guarantees the new layout is valid.
            return self
                .refused(unsafe { Layout::from_size_align_unchecked(new_size, layout.align()) });
        }
        p
    }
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
