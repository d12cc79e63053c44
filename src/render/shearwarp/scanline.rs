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
/// samples lazily into `data`, a block of [`LANES`] slots at a time, for the blocks the
/// pixels that are not opaque need ([`Row::ensure`]).
pub(super) struct Row {
    /// Which scanline it holds: `(slice position, scanline)`; `None` when none.
    pub tag: Option<(usize, usize)>,
    /// Its runs `[start, end)` of voxel indices.
    pub runs: Vec<(u32, u32)>,
    /// Per slot, `1 +` its voxel's classification ([`EncodedVoxel::class`]) with a table of
    /// them ([`Encoding::tabled`]), else 1; 0 for a transparent voxel. (Padded with 0s to
    /// whole blocks of [`LANES`] slots.)
    pub slot: Vec<u32>,
    /// Per slot, its voxel's classification where `slot` is not 0 (without a table; stale
    /// elsewhere).
    class: Vec<Class>,
    /// Per block of [`LANES`] slots, the `epoch` in which `data` was filled for it (no
    /// table).
    shaded: Vec<u32>,
    /// Per slot, the premultiplied sample of its voxel (valid where its block's `shaded ==
    /// epoch`; no table). Padded as `slot`.
    data: Vec<[f32; 4]>,
    /// Slots of the scanline, padding included: `n_a + 2`.
    len: usize,
    /// Changes with every scanline held, so that stale samples are computed again.
    epoch: u32,
}

impl Row {
    /// A row for scanlines of `na` voxels, holding none.
    pub fn new(na: usize) -> Self {
        let padded = (na + 2).next_multiple_of(LANES);
        Row {
            tag: None,
            runs: Vec::new(),
            slot: vec![0; padded],
            class: vec![Class::default(); padded],
            shaded: vec![0; padded / LANES],
            data: vec![[0.0; 4]; padded],
            len: na + 2,
            epoch: 0,
        }
    }

    /// The samples of the slots (`n_a + 2` of them), valid where [`Row::ensure`] computed
    /// them in this scanline.
    #[inline(always)]
    pub fn samples(&self) -> &[[f32; 4]] {
        &self.data[..self.len]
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
                    for (o, c) in self.class[slots].iter_mut().zip(&c[at..at + n]) {
                        *o = *c;
                    }
                }
            }
            at += n;
            self.runs.push((s0 as u32, (s0 + n) as u32));
        }
        at as u64
    }

    /// Computes the samples of the blocks of [`LANES`] slots that hold slots `lo ..= hi`
    /// and were not computed yet (no table); returns how many stored voxels it shaded.
    /// With `wide` (only where the processor has the x86-64-v3 instructions), a block at
    /// a time where the shader can. A transparent slot's sample is all zeros.
    #[inline(always)]
    pub fn ensure(&mut self, shader: &Shader, lo: usize, hi: usize, wide: bool) -> u64 {
        let epoch = self.epoch;
        let Row {
            slot,
            shaded,
            data,
            class,
            ..
        } = self;
        let mut n = 0;
        let (b0, b1) = (lo / LANES, hi / LANES);
        for (b, done) in (b0..).zip(&mut shaded[b0..=b1]) {
            if *done == epoch {
                continue;
            }
            *done = epoch;
            let at = b * LANES;
            let slots: &[u32; LANES] = slot[at..at + LANES].try_into().expect("LANES");
            let out: &mut [[f32; 4]; LANES] =
                (&mut data[at..at + LANES]).try_into().expect("LANES");
            n += slots.iter().filter(|&&s| s != 0).count() as u64;
            #[cfg(target_arch = "x86_64")]
            if wide && shader.lanes() {
                let classes: &[Class; LANES] = class[at..at + LANES].try_into().expect("LANES");
                // SAFETY: the caller runs where the processor has the instructions (`wide`),
                // and the shader can (`lanes`).
                unsafe { shader.shade_lanes_where(classes, slots, out) };
                continue;
            }
            #[cfg(not(target_arch = "x86_64"))]
            let _ = wide;
            for ((o, &s), c) in out.iter_mut().zip(slots).zip(&class[at..at + LANES]) {
                *o = if s == 0 { [0.0; 4] } else { shader.shade(c) };
            }
        }
        n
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::light::Light;
    use crate::render::shearwarp::shade::Lighting;

    /// Samples computed lazily, a block of slots at a time, are the shader's sample of
    /// each stored voxel of the scanline held and all zeros elsewhere, bit for bit,
    /// whichever slots are asked for first, with the wide instructions or without, and
    /// each stored voxel is counted once.
    #[test]
    fn ensured_slots_hold_each_voxels_sample_and_zeros_elsewhere() {
        let sv = crate::sample::tests::sparse_demo([19, 12, 23]);
        let enc = Encoding::new(&sv, 0, 20).unwrap();
        assert!(!enc.tabled(), "classifications held inline");
        let light = Light::for_model(&glam::Mat3::from_rotation_y(0.5));
        let shader = Shader::new(
            Lighting::FastPerGradient(light),
            false,
            glam::Vec3::Z,
            0.37,
            None,
        );
        let na = enc.n[0];
        #[cfg(target_arch = "x86_64")]
        let wide_too = crate::render::raycaster::has_x86_64_v3();
        #[cfg(not(target_arch = "x86_64"))]
        let wide_too = false;
        let mut checked = 0;
        for wide in [false, true] {
            if wide && !wide_too {
                eprintln!("wide lanes skipped: this processor lacks the x86-64-v3 instructions");
                continue;
            }
            let mut row = Row::new(na);
            for k in 0..enc.n[2] {
                for j in 0..enc.n[1] {
                    row.hold(&enc, k, j, (k, j));
                    let mut want = vec![[0.0f32; 4]; na + 2];
                    let (spans, voxels) = enc.scanline(k, j);
                    let Voxels::Inline(classes) = voxels else {
                        unreachable!("inline")
                    };
                    let mut at = 0;
                    for s in spans {
                        for i in s.start as usize..(s.start + s.len) as usize {
                            want[i + 1] = shader.shade(&classes[at]);
                            at += 1;
                        }
                    }
                    let mid = (k + j) % (na + 2);
                    let n = row.ensure(&shader, mid, (mid + 2).min(na + 1), wide)
                        + row.ensure(&shader, 0, na + 1, wide);
                    assert_eq!(n, at as u64, "slice {k}, scanline {j}");
                    let got: Vec<_> = row.samples().iter().map(|p| p.map(f32::to_bits)).collect();
                    let want: Vec<_> = want.iter().map(|p| p.map(f32::to_bits)).collect();
                    assert_eq!(got, want, "slice {k}, scanline {j}, wide {wide}");
                    checked += at;
                }
            }
        }
        assert!(checked > 100, "{checked} voxels checked");
    }
}
