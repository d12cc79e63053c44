//! A voxel scanline held for compositing ([`Row`]), and where a pixel's taps come from:
//! samples computed into the scanline or looked up in the shader's table ([`Taps`]),
//! blended from one or two scanlines ([`Scan`]).

#[cfg(doc)]
use super::encode::EncodedVoxel;
use super::encode::{Class, Encoding, Voxels};
use super::shade::{Shader, LANES};
use glam::Vec4;

/// One voxel scanline of a slice: slot `1 + i` holds voxel `i` (slots 0 and `n_a + 1` are
/// padding, always transparent). With a table of samples ([`Shader::table`]) a slot's
/// value is `1 +` its voxel's classification number (0 for a transparent voxel), all a
/// pixel needs: its taps are looked up in the table as it is composited, so the voxels
/// hidden behind opaque pixels cost only their slot value. Without one, the row holds the
/// voxels' classifications (slot value 1, 0 for a transparent voxel) and computes their
/// samples lazily into `data`, for the slots the pixels that are not opaque need
/// ([`Row::ensure`]).
pub(super) struct Row {
    /// Which scanline it holds: `(slice position, scanline)`; `None` when none.
    pub tag: Option<(usize, usize)>,
    /// Its runs `[start, end)` of voxel indices.
    pub runs: Vec<(u32, u32)>,
    /// Per slot, `1 +` its voxel's classification ([`EncodedVoxel::class`]) with a table of
    /// them ([`Encoding::tabled`]), else 1; 0 for a transparent voxel.
    pub slot: Vec<u32>,
    /// Per slot, its voxel's classification where `slot` is not 0 (without a table).
    class: Vec<Class>,
    /// Per slot, the `epoch` in which `data` was filled for it (no table).
    shaded: Vec<u32>,
    /// Per slot, the premultiplied sample of its voxel (valid where `shaded == epoch`; no
    /// table).
    pub data: Vec<[f32; 4]>,
    /// Changes with every scanline held, so that stale samples are looked up again.
    epoch: u32,
    /// The slots [`Row::ensure`] is shading, and their classifications (room for padding
    /// to a multiple of [`LANES`] with transparent ones).
    pending: Vec<u32>,
    pending_classes: Vec<Class>,
}

impl Row {
    /// A row for scanlines of `na` voxels, holding none.
    pub fn new(na: usize) -> Self {
        Row {
            tag: None,
            runs: Vec::new(),
            slot: vec![0; na + 2],
            class: vec![Class::default(); na + 2],
            shaded: vec![0; na + 2],
            data: vec![[0.0; 4]; na + 2],
            epoch: 0,
            pending: vec![0; na + 2],
            pending_classes: vec![Class::default(); na + 2 + LANES],
        }
    }

    /// Makes the row hold scanline `j` of slice `k`; returns how many stored voxels it
    /// holds.
    pub fn hold(&mut self, enc: &Encoding, k: usize, j: usize, tag: (usize, usize)) -> u64 {
        for &(s, e) in &self.runs {
            self.slot[s as usize + 1..e as usize + 1].fill(0);
        }
        self.runs.clear();
        self.tag = Some(tag);
        self.epoch += 1;
        let (spans, voxels) = enc.scanline(k, j);
        let mut at = 0usize;
        for s in spans {
            let (s0, n) = (s.start as usize, s.len as usize);
            let slots = s0 + 1..s0 + 1 + n;
            match voxels {
                Voxels::Numbered(v) => {
                    for (o, v) in self.slot[slots].iter_mut().zip(&v[at..at + n]) {
                        *o = v.class + 1;
                    }
                }
                Voxels::Inline(c) => {
                    self.slot[slots.clone()].fill(1);
                    self.class[slots].copy_from_slice(&c[at..at + n]);
                }
            }
            at += n;
            self.runs.push((s0 as u32, (s0 + n) as u32));
        }
        at as u64
    }

    /// Computes the samples of slots `lo ..= hi` not computed yet (no table); returns how
    /// many stored voxels it shaded. With `wide` (only where the processor has the
    /// x86-64-v3 instructions), [`LANES`] voxels at a time where the shader can.
    #[inline(always)]
    pub fn ensure(&mut self, shader: &Shader, lo: usize, hi: usize, wide: bool) -> u64 {
        let epoch = self.epoch;
        let Row {
            slot,
            shaded,
            data,
            pending,
            pending_classes,
            class,
            ..
        } = self;
        // First the slots to shade and their classifications, then their shading.
        let mut n = 0;
        for s in lo..=hi {
            if shaded[s] != epoch {
                shaded[s] = epoch;
                if slot[s] == 0 {
                    data[s] = [0.0; 4];
                } else {
                    pending[n] = s as u32;
                    pending_classes[n] = class[s];
                    n += 1;
                }
            }
        }
        let pending = &pending[..n];
        #[cfg(target_arch = "x86_64")]
        if wide && shader.lanes() {
            let padded = n.next_multiple_of(LANES);
            pending_classes[n..padded].fill(Class::default());
            let mut out = [[0.0f32; 4]; LANES];
            for (slots, classes) in pending
                .chunks(LANES)
                .zip(pending_classes[..padded].chunks_exact(LANES))
            {
                // SAFETY: the caller runs where the processor has the instructions (`wide`),
                // and the shader can (`lanes`).
                unsafe { shader.shade_lanes(classes.try_into().expect("LANES"), &mut out) };
                for (s, smp) in slots.iter().zip(out) {
                    data[*s as usize] = smp;
                }
            }
            return n as u64;
        }
        #[cfg(not(target_arch = "x86_64"))]
        let _ = wide;
        for (s, c) in pending.iter().zip(pending_classes.iter()) {
            data[*s as usize] = shader.shade(c);
        }
        n as u64
    }
}

/// Where the samples of a voxel scanline's slots come from while a segment is composited.
pub(super) trait Taps: Copy {
    /// The slots `i0 .. i0 + n` alone (slot `i0` becomes slot 0).
    fn window(self, i0: usize, n: usize) -> Self;
    /// The premultiplied sample of slot `i`.
    fn at(self, i: usize) -> Vec4;
    /// Slots held (`at` takes `i < len()`).
    fn len(self) -> usize;
    /// [`Taps::at`] without its bounds tests.
    ///
    /// # Safety
    /// `i < self.len()`; for slots looked up in a table ([`Looked`]), every slot value
    /// indexes the table.
    unsafe fn at_unchecked(self, i: usize) -> Vec4;
}

/// Samples computed into the scanline ([`Row::data`]).
#[derive(Copy, Clone)]
pub(super) struct Computed<'a>(pub &'a [[f32; 4]]);

impl Taps for Computed<'_> {
    #[inline(always)]
    fn window(self, i0: usize, n: usize) -> Self {
        Computed(&self.0[i0..i0 + n])
    }
    #[inline(always)]
    fn at(self, i: usize) -> Vec4 {
        Vec4::from_array(self.0[i])
    }
    #[inline(always)]
    fn len(self) -> usize {
        self.0.len()
    }
    #[inline(always)]
    unsafe fn at_unchecked(self, i: usize) -> Vec4 {
        debug_assert!(i < self.0.len());
        // SAFETY: `i < len()` (the caller's promise).
        Vec4::from_array(unsafe { *self.0.get_unchecked(i) })
    }
}

/// Slot values looked up in the shader's table of samples ([`Shader::table`]).
#[derive(Copy, Clone)]
pub(super) struct Looked<'a> {
    /// The scanline's slot values ([`Row::slot`]).
    pub slot: &'a [u32],
    /// The shader's table of samples ([`Shader::table`]).
    pub table: &'a [[f32; 4]],
}

impl Taps for Looked<'_> {
    #[inline(always)]
    fn window(self, i0: usize, n: usize) -> Self {
        Looked {
            slot: &self.slot[i0..i0 + n],
            table: self.table,
        }
    }
    #[inline(always)]
    fn at(self, i: usize) -> Vec4 {
        Vec4::from_array(self.table[self.slot[i] as usize])
    }
    #[inline(always)]
    fn len(self) -> usize {
        self.slot.len()
    }
    #[inline(always)]
    unsafe fn at_unchecked(self, i: usize) -> Vec4 {
        debug_assert!(i < self.slot.len());
        // SAFETY: `i < len()`, and the slot's value indexes the table (the caller's
        // promise).
        unsafe {
            let s = *self.slot.get_unchecked(i) as usize;
            debug_assert!(s < self.table.len());
            Vec4::from_array(*self.table.get_unchecked(s))
        }
    }
}

/// The voxel scanlines a scanline's samples blend: two (`1 − wy`, `wy`), or one where the
/// scanline lies on a voxel scanline (`wy` 0: its weight is 1 and the other's 0, and the
/// blend of one gives the same bits as that of two with those weights, the samples being
/// finite and not negative).
pub(super) trait Scan: Copy {
    /// The taps of one slot in every scanline blended.
    type At: Copy;
    /// The slots `i0 .. i0 + n` alone.
    fn window(self, i0: usize, n: usize) -> Self;
    /// The taps of slot `i`.
    fn load(self, i: usize) -> Self::At;
    /// Slots held by every scanline blended.
    fn len(self) -> usize;
    /// [`Scan::load`] without its bounds tests.
    ///
    /// # Safety
    /// As [`Taps::at_unchecked`]: `i < self.len()`, and looked-up slot values index
    /// their table.
    unsafe fn load_unchecked(self, i: usize) -> Self::At;
    /// The sample between taps `t0` (left) and `t1` (right) with horizontal weights `ux`
    /// (left) and `vx` (right) and the scanlines' weights `w` (`1 − wy`, `wy`).
    fn blend(w: (Vec4, Vec4), t0: Self::At, t1: Self::At, ux: Vec4, vx: Vec4) -> Vec4;
}

/// One voxel scanline (`wy` 0).
#[derive(Copy, Clone)]
pub(super) struct One<T>(pub T);

impl<T: Taps> Scan for One<T> {
    type At = Vec4;
    #[inline(always)]
    fn window(self, i0: usize, n: usize) -> Self {
        One(self.0.window(i0, n))
    }
    #[inline(always)]
    fn load(self, i: usize) -> Vec4 {
        self.0.at(i)
    }
    #[inline(always)]
    fn len(self) -> usize {
        self.0.len()
    }
    #[inline(always)]
    unsafe fn load_unchecked(self, i: usize) -> Vec4 {
        // SAFETY: the caller's promise.
        unsafe { self.0.at_unchecked(i) }
    }
    #[inline(always)]
    fn blend(_: (Vec4, Vec4), t0: Vec4, t1: Vec4, ux: Vec4, vx: Vec4) -> Vec4 {
        ux * t0 + vx * t1
    }
}

/// Two voxel scanlines.
#[derive(Copy, Clone)]
pub(super) struct Two<T>(pub T, pub T);

impl<T: Taps> Scan for Two<T> {
    type At = (Vec4, Vec4);
    #[inline(always)]
    fn window(self, i0: usize, n: usize) -> Self {
        Two(self.0.window(i0, n), self.1.window(i0, n))
    }
    #[inline(always)]
    fn load(self, i: usize) -> (Vec4, Vec4) {
        (self.0.at(i), self.1.at(i))
    }
    #[inline(always)]
    fn len(self) -> usize {
        self.0.len().min(self.1.len())
    }
    #[inline(always)]
    unsafe fn load_unchecked(self, i: usize) -> (Vec4, Vec4) {
        // SAFETY: the caller's promise.
        unsafe { (self.0.at_unchecked(i), self.1.at_unchecked(i)) }
    }
    #[inline(always)]
    fn blend(w: (Vec4, Vec4), t0: (Vec4, Vec4), t1: (Vec4, Vec4), ux: Vec4, vx: Vec4) -> Vec4 {
        // Four channels at once, each the same arithmetic as one at a time.
        w.0 * (ux * t0.0 + vx * t1.0) + w.1 * (ux * t0.1 + vx * t1.1)
    }
}
