//! The run-length encoding of the classified leaf voxels along one principal axis.
//!
//! The volume is read as slices across the principal axis `c`, each slice as scanlines
//! along `a` (see [`super::factor`] for the axis names). In every scanline, the voxels
//! below the Opacity Minimum are *transparent*: they are not stored, only the runs of
//! the others are ([`Span`]s), with their voxels one after another.
//!
//! Where many voxels share each classification — its straight colour, opacity and
//! opacity gradient — a stored voxel names it by an index into the encoding's table of
//! the distinct classifications it holds ([`Encoding::classes`]), so that a render
//! shades each distinct classification once per frame ([`super::shade::Shader`]) and a
//! voxel's sample is one table lookup: the demo volumes hold fewer than 7 000 (512³) and
//! 40 000 (256³) distinct classifications over 5.2 M and 660 k stored voxels. Where few
//! do (fewer than [`TABLE_RATIO`] voxels a classification on average: a smooth float
//! volume such as synth256 holds about 180 000 over 300 000), each stored voxel holds its
//! classification itself, read in order as the scanlines are composited, and voxels are
//! shaded as they are needed ([`Encoding::tabled`]).
//!
//! Cost, for a grid of `N` voxels of which `N'` are not transparent, `S` scanlines
//! holding `R` runs, `G` groups of neighbouring scanlines holding runs and `C` distinct
//! classifications: with a table, `4·N'` bytes of voxels ([`EncodedVoxel`]) and `8·C`
//! bytes of classifications, else `8·N'` bytes of voxels ([`Class`]); and `4·R` bytes of
//! runs, `16·S` of scanline offsets and `8·G` of groups. A dense volume thus costs at
//! most about 10 bytes per voxel per encoding, against its sample volume's 9.2; a mostly
//! transparent one costs far less.

use crate::sample::SampleVolume;
use rayon::prelude::*;

/// The classifications are kept in a table, each stored voxel naming one by its index,
/// when the stored voxels number at least this many times the classifications
/// (`classes · TABLE_RATIO ≤ voxels`): then shading the table costs less than shading
/// each voxel a frame needs (about half of them, measured on the demo volumes and
/// synth256, the others lying behind opaque pixels).
pub(crate) const TABLE_RATIO: usize = 4;

/// One stored (not transparent) voxel: which of the encoding's classifications it has
/// (an index into [`Encoding::classes`]): 4 bytes.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
pub(crate) struct EncodedVoxel {
    /// Index of its classification.
    pub class: u32,
}

/// A voxel's classification as the sample volume holds it: 8 bytes.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq, Hash)]
#[repr(C, align(8))]
pub(crate) struct Class {
    /// Straight RGBA.
    pub rgba: [u8; 4],
    /// Opacity gradient `(x, y, z)` of object space (integer units).
    pub grad: [i8; 3],
    /// Always 0 (so that every byte is initialised, and read 8 voxels at a time).
    pub pad: u8,
}

/// The stored voxels of a scanline, as [`Encoding::scanline`] gives them.
#[derive(Copy, Clone, Debug)]
pub(crate) enum Voxels<'a> {
    /// Indices into [`Encoding::classes`] (with a table).
    Numbered(&'a [EncodedVoxel]),
    /// Their classifications (without a table).
    Inline(&'a [Class]),
}

impl Voxels<'_> {
    /// How many.
    #[cfg(test)]
    pub(crate) fn len(&self) -> usize {
        match self {
            Voxels::Numbered(v) => v.len(),
            Voxels::Inline(v) => v.len(),
        }
    }
}

/// A run of stored voxels in a scanline: `start .. start + len` along `a`.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub(crate) struct Span {
    /// First voxel of the run.
    pub start: u16,
    /// Voxels in the run.
    pub len: u16,
}

/// The leaf voxels run-length encoded for one principal axis.
#[derive(Clone, Debug)]
pub(crate) struct Encoding {
    /// The principal axis (object axis 0, 1 or 2).
    pub axis: usize,
    /// Voxels below this alpha byte are transparent (not stored).
    pub threshold: u8,
    /// Voxel counts along `(a, b, c)`.
    pub n: [usize; 3],
    /// Per scanline `s = k·n_b + j` (slice `k`, scanline `j`), its first span in
    /// `spans`; one more entry at the end.
    span_at: Vec<u32>,
    /// Per scanline, its first voxel in `voxels`; one more entry at the end.
    voxel_at: Vec<u64>,
    /// The runs, scanline after scanline.
    spans: Vec<Span>,
    /// The stored voxels, run after run, as indices into `classes` (with a table; else
    /// empty).
    voxels: Vec<EncodedVoxel>,
    /// The stored voxels, run after run, as their classifications (without a table; else
    /// empty).
    inline: Vec<Class>,
    /// Per slice `k`, its groups of scanlines holding runs are
    /// `groups[group_at[k] .. group_at[k + 1]]` ([`Encoding::line_groups`]).
    group_at: Vec<u32>,
    /// The groups of scanlines holding runs, slice after slice.
    groups: Vec<(u32, u32)>,
    /// The distinct classifications of the stored voxels, in the order of their first
    /// voxel (with a table; else empty).
    pub classes: Vec<Class>,
}

/// Scanlines holding runs with fewer than this many empty ones between them are one group
/// of [`Encoding::line_groups`]: the compositing visits the intermediate scanlines near a
/// group (a scanline's margin each side), so a smaller gap would save no visit.
const GROUP_GAP: u32 = 4;

/// One slice's runs, voxels' classifications and per-scanline `(runs, voxels)` counts.
type SliceRuns = (Vec<Span>, Vec<Class>, Vec<(u32, u32)>);

/// Why a volume cannot be encoded.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct TooLong(pub usize);

impl Encoding {
    /// Encodes the leaves of `sv` along object axis `axis`, treating alpha bytes below
    /// `threshold` (≥ 1) as transparent. Slices are encoded in parallel; the result does
    /// not depend on the thread count.
    pub(crate) fn new(sv: &SampleVolume, axis: usize, threshold: u8) -> Result<Self, TooLong> {
        let perm = super::factor::permutation(axis);
        let leaves = sv.leaves();
        let dims = leaves.dims();
        let n = perm.map(|a| dims[a]);
        if n[0] > u16::MAX as usize {
            return Err(TooLong(n[0]));
        }
        let threshold = threshold.max(1);
        let cells = leaves.cells();
        // One slice: its spans, voxels and per-scanline counts.
        let slices: Vec<SliceRuns> = (0..n[2])
            .into_par_iter()
            .map(|k| {
                let mut spans = Vec::new();
                let mut voxels = Vec::new();
                let mut counts = Vec::with_capacity(n[1]);
                let mut p = [0usize; 3];
                p[perm[2]] = k;
                for j in 0..n[1] {
                    p[perm[1]] = j;
                    let (s0, v0) = (spans.len(), voxels.len());
                    let mut run: Option<usize> = None;
                    for i in 0..n[0] {
                        p[perm[0]] = i;
                        let c = &cells[leaves.index(p[0], p[1], p[2])];
                        if c.rgba.a() >= threshold {
                            voxels.push(Class {
                                rgba: c.rgba.0,
                                grad: c.grad,
                                pad: 0,
                            });
                            run.get_or_insert(i);
                        } else if let Some(s) = run.take() {
                            spans.push(Span {
                                start: s as u16,
                                len: (i - s) as u16,
                            });
                        }
                    }
                    if let Some(s) = run {
                        spans.push(Span {
                            start: s as u16,
                            len: (n[0] - s) as u16,
                        });
                    }
                    counts.push(((spans.len() - s0) as u32, (voxels.len() - v0) as u32));
                }
                (spans, voxels, counts)
            })
            .collect();
        let total_spans: usize = slices.iter().map(|s| s.0.len()).sum();
        let total_voxels: usize = slices.iter().map(|s| s.1.len()).sum();
        let lines = n[1] * n[2];
        let mut enc = Encoding {
            axis,
            threshold,
            n,
            span_at: Vec::with_capacity(lines + 1),
            voxel_at: Vec::with_capacity(lines + 1),
            spans: Vec::with_capacity(total_spans),
            voxels: Vec::with_capacity(total_voxels),
            inline: Vec::new(),
            group_at: Vec::with_capacity(n[2] + 1),
            groups: Vec::new(),
            classes: Vec::new(),
        };
        // Each distinct classification numbered in the order of its first voxel (so the
        // encoding does not depend on the thread count).
        let mut number: std::collections::HashMap<Class, u32, Fnv> =
            std::collections::HashMap::default();
        let (mut s_at, mut v_at) = (0u32, 0u64);
        for (spans, voxels, counts) in slices {
            enc.group_at.push(enc.groups.len() as u32);
            for (j, _) in counts.iter().enumerate().filter(|(_, c)| c.0 > 0) {
                let j = j as u32;
                match enc.groups[*enc.group_at.last().expect("pushed") as usize..].last_mut() {
                    Some(g) if j <= g.1 + GROUP_GAP => g.1 = j,
                    _ => enc.groups.push((j, j)),
                }
            }
            for (ns, nv) in counts {
                enc.span_at.push(s_at);
                enc.voxel_at.push(v_at);
                s_at += ns;
                v_at += nv as u64;
            }
            enc.spans.extend_from_slice(&spans);
            for c in voxels {
                let next = enc.classes.len() as u32;
                let class = *number.entry(c).or_insert(next);
                if class == next {
                    enc.classes.push(c);
                }
                enc.voxels.push(EncodedVoxel { class });
            }
        }
        enc.span_at.push(s_at);
        enc.voxel_at.push(v_at);
        enc.group_at.push(enc.groups.len() as u32);
        if enc.classes.len() * TABLE_RATIO > total_voxels {
            enc.inline = enc
                .voxels
                .iter()
                .map(|v| enc.classes[v.class as usize])
                .collect();
            enc.voxels = Vec::new();
            enc.classes = Vec::new();
        }
        Ok(enc)
    }

    /// Whether the stored voxels name their classifications by index into
    /// [`Encoding::classes`] (many voxels share each: see [`TABLE_RATIO`]) rather than hold
    /// them.
    #[inline]
    pub(crate) fn tabled(&self) -> bool {
        self.inline.is_empty()
    }

    /// The scanlines of slice `k` that hold runs, as groups `(first, last)` (inclusive,
    /// increasing, `last + GROUP_GAP < ` the next group's `first`): every scanline holding
    /// a run lies in one, and each group's first and last do (empty: an empty slice).
    #[inline]
    pub(crate) fn line_groups(&self, k: usize) -> &[(u32, u32)] {
        &self.groups[self.group_at[k] as usize..self.group_at[k + 1] as usize]
    }

    /// The runs of scanline `j` of slice `k`, and its voxels (the runs' voxels one after
    /// another).
    #[inline]
    pub(crate) fn scanline(&self, k: usize, j: usize) -> (&[Span], Voxels<'_>) {
        let s = k * self.n[1] + j;
        let (a, b) = (self.span_at[s] as usize, self.span_at[s + 1] as usize);
        let (c, d) = (self.voxel_at[s] as usize, self.voxel_at[s + 1] as usize);
        let voxels = if self.inline.is_empty() {
            Voxels::Numbered(&self.voxels[c..d])
        } else {
            Voxels::Inline(&self.inline[c..d])
        };
        (&self.spans[a..b], voxels)
    }

    /// Stored voxels in scanlines `j0 .. j1` of slice `k`.
    #[inline]
    pub(crate) fn voxels_between(&self, k: usize, j0: usize, j1: usize) -> u64 {
        let s = k * self.n[1];
        self.voxel_at[s + j1] - self.voxel_at[s + j0]
    }

    /// Whether scanline `j` of slice `k` holds a run.
    #[inline]
    pub(crate) fn holds_runs(&self, k: usize, j: usize) -> bool {
        let s = k * self.n[1] + j;
        self.span_at[s] != self.span_at[s + 1]
    }

    /// Bytes held: voxels, runs, the scanline offsets and the gradients.
    pub(crate) fn bytes(&self) -> usize {
        std::mem::size_of_val(&self.voxels[..])
            + std::mem::size_of_val(&self.inline[..])
            + std::mem::size_of_val(&self.group_at[..])
            + std::mem::size_of_val(&self.groups[..])
            + std::mem::size_of_val(&self.classes[..])
            + std::mem::size_of_val(&self.spans[..])
            + std::mem::size_of_val(&self.span_at[..])
            + std::mem::size_of_val(&self.voxel_at[..])
    }

    /// Stored (not transparent) voxels.
    #[cfg(test)]
    pub(crate) fn stored(&self) -> usize {
        self.voxels.len() + self.inline.len()
    }
}

/// FNV-1a over the bytes hashed: a quick hash for the 8-byte classifications.
#[derive(Default)]
struct FnvHasher(u64);

impl std::hash::Hasher for FnvHasher {
    fn finish(&self) -> u64 {
        self.0
    }

    fn write(&mut self, bytes: &[u8]) {
        let mut h = if self.0 == 0 {
            0xcbf2_9ce4_8422_2325
        } else {
            self.0
        };
        for &b in bytes {
            h = (h ^ b as u64).wrapping_mul(0x100_0000_01b3);
        }
        self.0 = h;
    }
}

/// The hasher of the classification numbering.
type Fnv = std::hash::BuildHasherDefault<FnvHasher>;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_runs_hold_exactly_the_voxels_above_the_threshold() {
        // Smooth data (most voxels a classification of their own: held inline) and
        // blocks of constant value (a table).
        let mut modes = Vec::new();
        for sv in [crate::sample::tests::sparse_demo([19, 12, 23]), blocks()] {
            let leaves = sv.leaves();
            for axis in 0..3 {
                let enc = Encoding::new(&sv, axis, 20).unwrap();
                modes.push(enc.tabled());
                let perm = crate::render::shearwarp::factor::permutation(axis);
                let mut stored = 0;
                for k in 0..enc.n[2] {
                    for j in 0..enc.n[1] {
                        let (spans, voxels) = enc.scanline(k, j);
                        let mut dense = vec![None; enc.n[0]];
                        let mut at = 0;
                        for s in spans {
                            let run = s.start as usize..(s.start + s.len) as usize;
                            for d in &mut dense[run] {
                                *d = Some(match voxels {
                                    Voxels::Numbered(v) => enc.classes[v[at].class as usize],
                                    Voxels::Inline(c) => c[at],
                                });
                                at += 1;
                            }
                        }
                        assert_eq!(at, voxels.len());
                        for (i, d) in dense.iter().enumerate() {
                            let mut p = [0; 3];
                            p[perm[0]] = i;
                            p[perm[1]] = j;
                            p[perm[2]] = k;
                            let c = leaves.get(p[0], p[1], p[2]).unwrap();
                            if c.rgba.a() >= 20 {
                                let class = d.expect("stored");
                                assert_eq!((class.rgba, class.grad), (c.rgba.0, c.grad));
                                stored += 1;
                            } else {
                                assert!(d.is_none());
                            }
                        }
                    }
                }
                assert_eq!(stored, enc.stored());
                for k in 0..enc.n[2] {
                    let held: Vec<usize> = (0..enc.n[1])
                        .filter(|&j| !enc.scanline(k, j).0.is_empty())
                        .collect();
                    let groups = enc.line_groups(k);
                    for &j in &held {
                        assert!(groups
                            .iter()
                            .any(|g| (g.0 as usize..=g.1 as usize).contains(&j)));
                    }
                    for g in groups {
                        assert!(held.contains(&(g.0 as usize)) && held.contains(&(g.1 as usize)));
                    }
                    for w in groups.windows(2) {
                        assert!(w[0].1 + GROUP_GAP < w[1].0, "groups apart: {w:?}");
                    }
                }
                let mut distinct: Vec<_> = enc.classes.iter().map(|c| (c.rgba, c.grad)).collect();
                distinct.sort_unstable();
                distinct.dedup();
                assert_eq!(
                    distinct.len(),
                    enc.classes.len(),
                    "each classification once"
                );
                assert!(stored > 0 && stored < leaves.dims().iter().product::<usize>());
            }
        }
        assert_eq!(modes, [false, false, false, true, true, true]);
    }

    /// A volume of two boxes of constant value in empty space: few classifications.
    fn blocks() -> SampleVolume {
        use crate::tfun::{EvalRegion, TransferFunction};
        let dims = [21, 14, 17];
        let mut data = vec![0u8; dims.iter().product()];
        for i in 0..dims[0] {
            for j in 0..dims[1] {
                for k in 0..dims[2] {
                    let v = if (3..12).contains(&i) && (2..11).contains(&j) && (4..15).contains(&k)
                    {
                        200
                    } else if (14..20).contains(&i) && (1..9).contains(&j) && (2..7).contains(&k) {
                        140
                    } else {
                        0
                    };
                    data[(i * dims[1] + j) * dims[2] + k] = v;
                }
            }
        }
        let vol =
            crate::volume::DataVolume::from_bytes("blocks", dims, crate::grid::BBox::UNIT, data)
                .unwrap();
        let tf = TransferFunction::Table(crate::demo::ramp_table(90, 90, 2));
        SampleVolume::build(&tf, &[&vol], &EvalRegion::whole(vol.dims())).unwrap()
    }
}
