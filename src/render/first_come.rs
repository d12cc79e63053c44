//! The original's fast-lighting table, filled in its order
//! ([`FastLightCache::FirstCome`](super::FastLightCache::FirstCome)): 32768 bins of
//! gradients (see [`super::light::fast_bin`]), each holding the light of the first gradient
//! shaded into it, filled by bands of rows traced in parallel (see [`FirstComeTable`]).

use std::sync::atomic::{AtomicBool, AtomicU32, AtomicU64, Ordering};

/// The bins of [`FastLightCache::FirstCome`](crate::render::FastLightCache::FirstCome), filled in the original's order.
///
/// The original traced one ray at a time, rows from the bottom, and each bin kept the
/// light of the first gradient shaded into it. Without specular lighting, which cells a
/// ray shades does not depend on the light (diffuse light changes colour, never opacity),
/// so the sequence of gradients meeting each bin is fixed by the view alone, and the
/// render can run in parallel by *bands* of `TILE_ROWS` rows, each traced in the
/// original's order, speculatively:
///
/// * a bin holds its value and the band that filled it, the earliest band (in the
///   original's order) that has used it so far: a band that meets a bin filled by a later
///   band replaces the value with its own;
/// * every band notes which bins it read (a bit per bin, set before reading); a band that
///   read a value later replaced is marked for a second pass;
/// * after the pass every bin holds the value of its first gradient in the original's
///   order, and the marked bands are traced again with those final values.
///
/// The picture is the one a serial render in the original's order gives. With specular
/// lighting, which adds to opacity (quirk C-6), the cells shaded depend on the table
/// itself, and the render runs serially in that order.
pub(super) struct FirstComeTable {
    /// Per bin: 0 while empty, else `(band + 1) << 16 | 0x100 | byte` of the diffuse
    /// factor.
    pub(super) diffuse: Vec<AtomicU32>,
    /// Per bin, the specular term: the same layout (a zero result is not kept).
    pub(super) specular: Vec<AtomicU32>,
    /// Per band, a bit per bin: the band read that bin.
    read: Vec<Vec<AtomicU64>>,
    /// Per band: it read a value that was later replaced (traced again).
    stale: Vec<AtomicBool>,
}

thread_local! {
    /// The band (in the original's order) the current thread is tracing.
    static BAND: std::cell::Cell<usize> = const { std::cell::Cell::new(0) };
}

/// Sets the band (0 = first in the original's order) the calling thread traces next.
pub(super) fn set_band(band: usize) {
    BAND.with(|b| b.set(band));
}

impl FirstComeTable {
    /// An empty table for a render of `bands` bands.
    pub(super) fn new(bands: usize) -> Self {
        let empty = || {
            (0..super::light::FAST_BINS)
                .map(|_| AtomicU32::new(0))
                .collect()
        };
        FirstComeTable {
            diffuse: empty(),
            specular: empty(),
            read: (0..bands)
                .map(|_| {
                    (0..super::light::FAST_BINS / 64)
                        .map(|_| AtomicU64::new(0))
                        .collect()
                })
                .collect(),
            stale: (0..bands).map(|_| AtomicBool::new(false)).collect(),
        }
    }

    /// Whether band `band` read a value that was later replaced (it must be traced again).
    pub(super) fn is_stale(&self, band: usize) -> bool {
        self.stale[band].load(Ordering::SeqCst)
    }

    /// The byte of `bins[bin]` for the current band: the value of the earliest band that
    /// used the bin, or `compute()` when this band is the earliest so far (kept when
    /// `keep` allows; bands that read a value it replaces are marked stale).
    #[inline]
    pub(super) fn get(
        &self,
        bins: &[AtomicU32],
        bin: usize,
        compute: impl Fn() -> u8,
        keep: impl Fn(u8) -> bool,
    ) -> u8 {
        let band = BAND.with(|b| b.get());
        let word = &self.read[band][bin / 64];
        let bit = 1u64 << (bin % 64);
        if word.load(Ordering::Relaxed) & bit == 0 {
            word.fetch_or(bit, Ordering::SeqCst);
        }
        loop {
            let v = bins[bin].load(Ordering::SeqCst);
            if v != 0 && (v >> 16) as usize <= band + 1 {
                return v as u8;
            }
            let b = compute();
            if !keep(b) {
                return b;
            }
            let new = ((band as u32 + 1) << 16) | 0x100 | b as u32;
            if bins[bin]
                .compare_exchange(v, new, Ordering::SeqCst, Ordering::SeqCst)
                .is_ok()
            {
                if v != 0 && v as u8 != b {
                    // A later band's different value replaced: every later band that read
                    // this bin may have used it.
                    for (q, read) in self.read.iter().enumerate().skip(band + 1) {
                        if read[bin / 64].load(Ordering::SeqCst) & bit != 0 {
                            self.stale[q].store(true, Ordering::SeqCst);
                        }
                    }
                }
                return b;
            }
        }
    }
}
