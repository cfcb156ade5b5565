//! The block of candidate pixels the bristle kernel's phases share, and the per-thread
//! scratch memory that holds it.

use crate::brush::geometry::{RowNearest, RowSpan};

/// Pixels of a row the gather takes at once.
pub(super) const GATHER: usize = 8;

/// Pixels evaluated together (see [`Block`]).
pub(super) const BLOCK: usize = 64;

/// Up to [`BLOCK`] candidate pixels (of one or more rows), structure-of-arrays,
/// evaluated in phases (the prologue, the hair sums, the epilogue) so that the per-pixel scalar work vectorises across
/// pixels while the bristle sums vectorise across hairs. Every pixel's arithmetic is its
/// own; which pixels share a block changes nothing. Every array is a multiple of 64
/// bytes and laid out in order from a 64-byte boundary (`n` comes last), so the eight-lane
/// loads and stores at multiples of eight pixels never span two cache lines.
#[repr(C, align(64))]
pub(super) struct Block {
    pub(super) idx: [u32; BLOCK],
    pub(super) s: [f32; BLOCK],
    pub(super) t: [f32; BLOCK],
    pub(super) beyond: [f32; BLOCK],
    pub(super) grain: [f32; BLOCK],
    pub(super) p: [f32; BLOCK],
    pub(super) h: [f32; BLOCK],
    pub(super) sp: [f32; BLOCK],
    pub(super) off: [f32; BLOCK],
    pub(super) toff: [f32; BLOCK],
    pub(super) tilt: [f32; BLOCK],
    pub(super) cum: [f32; BLOCK],
    pub(super) pile: [f32; BLOCK],
    pub(super) ok: [bool; BLOCK],
    pub(super) lo: [f32; BLOCK],
    pub(super) hi: [f32; BLOCK],
    /// First hair group of the window.
    pub(super) g0: [u32; BLOCK],
    /// One past the last hair group of the window.
    pub(super) g1: [u32; BLOCK],
    /// The pixels with a non-empty window, by index.
    pub(super) act: [u8; BLOCK],
    pub(super) scale: [f32; BLOCK],
    pub(super) common: [f32; BLOCK],
    /// Hair sums `[a, vsum, lw, pw]` per pixel, as the hair pass stores them (then
    /// transposed into `a`, `vsum`, `lw` and `pw`).
    pub(super) sums: [[f32; 4]; BLOCK],
    pub(super) a: [f32; BLOCK],
    pub(super) vsum: [f32; BLOCK],
    pub(super) lw: [f32; BLOCK],
    pub(super) pw: [f32; BLOCK],
    pub(super) alpha: [f32; BLOCK],
    pub(super) volume: [f32; BLOCK],
    /// The paint's reflectance factor from the bristle streaks (1 without).
    pub(super) tone: [f32; BLOCK],
    /// The laid films' `K/S` before and after mixing, coverage and pixel index, in
    /// order, for the optical blend eight at a time.
    pub(super) under: [[f32; 8]; BLOCK],
    pub(super) over: [[f32; 8]; BLOCK],
    pub(super) cover: [f32; BLOCK],
    pub(super) cell: [u32; BLOCK],
    pub(super) n: usize,
}

impl Block {
    /// The pixels the vectorised phases run over: `n` rounded up to a multiple of 8
    /// (the lanes past `n` hold stale values that are computed and never used).
    pub(super) fn lanes(&self) -> usize {
        (self.n + 7) & !7
    }

    fn new() -> Block {
        let z = [0.0; BLOCK];
        Block {
            n: 0,
            idx: [0; BLOCK],
            s: z,
            t: z,
            beyond: z,
            grain: z,
            p: z,
            h: z,
            sp: z,
            off: z,
            toff: z,
            tilt: z,
            cum: z,
            pile: z,
            ok: [false; BLOCK],
            lo: z,
            hi: z,
            g0: [0; BLOCK],
            g1: [0; BLOCK],
            act: [0; BLOCK],
            scale: z,
            common: z,
            sums: [[0.0; 4]; BLOCK],
            a: z,
            vsum: z,
            lw: z,
            pw: z,
            alpha: z,
            volume: z,
            tone: z,
            under: [[0.0; 8]; BLOCK],
            over: [[0.0; 8]; BLOCK],
            cover: z,
            cell: [0; BLOCK],
        }
    }
}

/// Per-thread working memory of the paint kernel: a stroke is painted once per
/// tile it touches, and allocating (and zeroing) these each time costs more than a
/// small stroke's paint. Nothing carries over from one call to the next: `block` starts
/// empty, and the row buffers are overwritten before they are read.
pub(super) struct Scratch {
    pub(super) spans: Vec<RowSpan>,
    pub(super) row: RowNearest,
    pub(super) block: Block,
}

impl Scratch {
    pub(super) fn new() -> Box<Scratch> {
        Box::new(Scratch {
            spans: Vec::new(),
            row: RowNearest::default(),
            block: Block::new(),
        })
    }
}

thread_local! {
    pub(super) static SCRATCH: std::cell::Cell<Option<Box<Scratch>>> = const { std::cell::Cell::new(None) };
}
