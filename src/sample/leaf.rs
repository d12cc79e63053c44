//! Leaf opacity gradients and leaf errors (semantics §4.3 steps 2–4), computed in place
//! from the leaves' colours.
//!
//! Work is split into chunks of at least two x-planes. A chunk writes the gradient and
//! error fields of its own planes and reads the colours of up to two planes on either side.
//! Chunks are processed in two sweeps (even chunks, then odd chunks), so that the planes a
//! chunk reads outside itself belong to chunks that are not being written at the time.
//! Within a chunk, per-plane intermediate results (the unsmoothed x-gradient and the 3×3
//! box maximum/minimum of the colours) are kept in a three-plane ring, so each is computed
//! once per plane (plus one plane of warm-up per chunk).
//!
//! Empty space is skipped: rows are cut into z-segments of [`SEG`] leaves, and a segment
//! whose colours are all zero ([`EmptySegments`]) gives zero intermediates without being
//! read. A leaf's gradient and error depend only on the colours within two planes, two
//! rows and one segment of it, so where all of those are empty its gradient and error are
//! zero (`quantize(0) = 0`, `smooth(0, 0, 0) = 0`) and are not computed at all. Mostly
//! transparent volumes (the usual case under a transfer function) are processed in a
//! fraction of the time, and every value computed is the one the full computation gives.

use super::Cell;
use rayon::prelude::*;

/// The `d` of semantics §4.3 step 2 along one axis, as coefficients on three lines:
/// `d = (c₀·v[l₀] + c₁·v[l₁] + c₂·v[l₂]) / 2` (C division, truncating toward zero).
#[inline]
fn stencil(n: usize, q: usize) -> ([usize; 3], [i32; 3]) {
    if q == 0 {
        ([0, 1, 2], [-3, 4, -1])
    } else if q == n - 1 {
        ([n - 1, n - 2, n - 3], [3, -4, 1])
    } else {
        ([q - 1, q, q + 1], [-1, 0, 1])
    }
}

/// Stored gradient component `trunc(ρ·d + 0.5)` in `f32`, clamped to −128..=127 (quirk C-7
/// fixed: the original wrapped modulo 256).
#[inline]
pub fn quantize(d: i32, rho: f32) -> i8 {
    // `as i32` truncates toward zero (and saturates), exactly `trunc`, without the libm
    // call `f32::trunc` compiles to on baseline x86-64.
    ((rho * d as f32 + 0.5) as i32).clamp(-128, 127) as i8
}

/// One smoothing step at an interior position, from the unsmoothed neighbours:
/// `(1 + v + (v₋ >> 1) + (v₊ >> 1)) >> 1` with arithmetic shifts.
#[inline]
pub fn smooth(prev: i8, v: i8, next: i8) -> i8 {
    ((1 + v as i32 + ((prev as i32) >> 1) + ((next as i32) >> 1)) >> 1) as i8
}

/// [`quantize`] for every `d` a stencil can give (|d| ≤ 510), at index `d + 512`.
type Lut = [i8; 1025];

fn lut(rho: f32) -> Lut {
    std::array::from_fn(|x| quantize(x as i32 - 512, rho))
}

#[inline]
fn qz(d: i32, lut: &Lut) -> i8 {
    lut[(d + 512) as usize]
}

#[inline]
fn alpha(c: &Cell) -> i32 {
    c.rgba.0[3] as i32
}

/// Leaves per z-segment of the empty-space flags ([`EmptySegments`]).
pub const SEG: usize = 8;

/// z-segments of [`SEG`] leaves per row of `nz` leaves (the last may be shorter).
#[inline]
pub fn segments(nz: usize) -> usize {
    nz.div_ceil(SEG)
}

/// Which z-segments of whole x-planes have every colour channel zero.
#[derive(Clone, Copy, Debug)]
pub struct EmptySegments<'a> {
    /// The first x-plane described.
    pub first: usize,
    /// Rows per plane.
    pub ny: usize,
    /// Segments per row ([`segments`]).
    pub nseg: usize,
    /// `flags[((q − first)·ny + j)·nseg + s]`: whether segment `s` of row `j` of x-plane
    /// `q` is all zero.
    pub flags: &'a [bool],
}

impl EmptySegments<'_> {
    /// The flags of row `j` of x-plane `q`.
    #[inline]
    pub fn row(&self, q: usize, j: usize) -> &[bool] {
        &self.flags[((q - self.first) * self.ny + j) * self.nseg..][..self.nseg]
    }
}

/// Writes the [`EmptySegments`] flags of `cells` (whole rows of `nz` leaves) into `out`
/// (`segments(nz)` per row).
pub fn empty_segment_flags(cells: &[Cell], nz: usize, out: &mut [bool]) {
    let nseg = segments(nz);
    for (row, flags) in cells.chunks_exact(nz).zip(out.chunks_exact_mut(nseg)) {
        for (seg, f) in row.chunks(SEG).zip(flags.iter_mut()) {
            *f = seg.iter().all(|c| c.rgba.0 == [0; 4]);
        }
    }
}

/// `need[s]` = some row of `rows` has a non-empty segment within `dilate` of `s`.
#[inline]
fn need_mask<'r>(rows: impl Iterator<Item = &'r [bool]>, dilate: usize, need: &mut [bool]) {
    let n = need.len();
    need.fill(false);
    for r in rows {
        for (s, &empty) in r.iter().enumerate() {
            if !empty {
                need[s.saturating_sub(dilate)..(s + dilate + 1).min(n)].fill(true);
            }
        }
    }
}

/// The maximal ranges of leaves `[k0, k1)` of a row of `nz` whose segments are all
/// needed (`on`) or all not needed, in order.
#[inline]
fn runs(need: &[bool], nz: usize) -> impl Iterator<Item = (usize, usize, bool)> + '_ {
    let mut s = 0;
    std::iter::from_fn(move || {
        if s >= need.len() {
            return None;
        }
        let on = need[s];
        let mut e = s + 1;
        while e < need.len() && need[e] == on {
            e += 1;
        }
        let r = (s * SEG, (e * SEG).min(nz), on);
        s = e;
        Some(r)
    })
}

/// Computes `grad` (with smoothing) and `err` of the leaves of x-planes
/// `[first, first + m)` of a `dims` volume, held in `cells` (`m` whole planes, x slowest,
/// z fastest) with their colours already set and their `grad` and `err` zero; `rho` is
/// the per-axis gradient scale. `before` holds the colours of the planes just before
/// `first` (the two before it, or all of them when `first < 2`), `after` those of the
/// planes just after (two, or all that exist). `empty` describes every plane of
/// `before`, `cells` and `after`. Every plane's result is the same whatever the range:
/// the whole volume at once, or slab by slab.
pub fn gradients_and_errors_planes(
    cells: &mut [Cell],
    first: usize,
    before: &[Cell],
    after: &[Cell],
    dims: [usize; 3],
    rho: [f32; 3],
    empty: &EmptySegments<'_>,
) {
    let [_, ny, nz] = dims;
    debug_assert!(dims.iter().all(|&n| n >= 3));
    let p = ny * nz;
    let planes = cells.len() / p;
    let outer = [(first - before.len() / p, before), (first + planes, after)];
    debug_assert!(empty.first <= outer[0].0);
    debug_assert!(
        empty.flags.len() >= (first + planes + after.len() / p - empty.first) * ny * empty.nseg
    );
    let luts = rho.map(lut);
    let threads = rayon::current_num_threads().max(1);
    // At least two planes per chunk, so that a chunk's two-plane halo lies in its
    // neighbours (or in `before` / `after`); a few chunks per thread and sweep for balance.
    let cp = planes.div_ceil(4 * threads).max(2);
    let mut chunks: Vec<&mut [Cell]> = cells.chunks_mut(cp * p).collect();
    let n = chunks.len();
    for parity in 0..2 {
        let mut mine: Vec<(usize, &mut [Cell])> = Vec::new();
        let mut others: Vec<Option<&[Cell]>> = vec![None; n];
        for (t, c) in chunks.iter_mut().enumerate() {
            if t % 2 == parity {
                mine.push((t, &mut **c));
            } else {
                others[t] = Some(&**c);
            }
        }
        let others = &others;
        mine.into_par_iter().for_each_init(
            || Scratch::new(dims),
            |s, (t, own)| {
                let halo = Halo {
                    prev: if t > 0 {
                        others[t - 1].map(|c| (first + (t - 1) * cp, c))
                    } else {
                        None
                    },
                    next: others
                        .get(t + 1)
                        .copied()
                        .flatten()
                        .map(|c| (first + (t + 1) * cp, c)),
                    outer,
                };
                process_chunk(own, first + t * cp, &halo, dims, &luts, empty, s);
            },
        );
    }
}

/// Read-only neighbour chunks: `(first plane, cells)`.
struct Halo<'a> {
    prev: Option<(usize, &'a [Cell])>,
    next: Option<(usize, &'a [Cell])>,
    /// The planes before and after the whole range being computed.
    outer: [(usize, &'a [Cell]); 2],
}

/// Per-thread buffers, all a few planes in size.
struct Scratch {
    /// Unsmoothed x-gradient of plane `q` in slot `q % 3`.
    xg: [Vec<i8>; 3],
    xg_tag: [usize; 3],
    /// Packed colours (4 bytes per voxel) of plane `q` in slot `q % 3`.
    packed: [Vec<u8>; 3],
    /// Per-byte maximum / minimum over the clipped 3×3 (j, k) box, slot `q % 3`.
    bmax: [Vec<u8>; 3],
    bmin: [Vec<u8>; 3],
    box_tag: [usize; 3],
    /// Box passes along k.
    kmax: Vec<u8>,
    kmin: Vec<u8>,
    /// Unsmoothed y-gradient of the current plane.
    yg: Vec<i8>,
    /// Unsmoothed z-gradient of the current row.
    zg: Vec<i8>,
    /// Output of the current plane (written where `active`).
    out_grad: Vec<[i8; 3]>,
    out_err: Vec<u8>,
    /// Per row of the current plane, per segment: whether its output can be non-zero.
    active: Vec<bool>,
    /// Per row and segment: all empty over the planes of the current plane's reach.
    planes_empty: Vec<bool>,
    /// One row's needed segments.
    need: Vec<bool>,
}

impl Scratch {
    fn new(dims: [usize; 3]) -> Self {
        let p = dims[1] * dims[2];
        let nseg = segments(dims[2]);
        let b = || vec![0u8; 4 * p];
        Scratch {
            xg: [vec![0; p], vec![0; p], vec![0; p]],
            xg_tag: [usize::MAX; 3],
            packed: [b(), b(), b()],
            bmax: [b(), b(), b()],
            bmin: [b(), b(), b()],
            box_tag: [usize::MAX; 3],
            kmax: b(),
            kmin: b(),
            yg: vec![0; p],
            zg: vec![0; dims[2]],
            out_grad: vec![[0; 3]; p],
            out_err: vec![0; p],
            active: vec![false; dims[1] * nseg],
            planes_empty: vec![false; dims[1] * nseg],
            need: vec![false; nseg],
        }
    }
}

/// The cells of x-plane `q`, from the chunk itself (planes from `a`) or its halo.
fn plane<'a>(q: usize, own: &'a [Cell], a: usize, halo: &Halo<'a>, p: usize) -> &'a [Cell] {
    let within = |start: usize, cells: &'a [Cell]| {
        (q >= start && (q - start + 1) * p <= cells.len()).then(|| &cells[(q - start) * p..][..p])
    };
    within(a, own)
        .or_else(|| halo.prev.and_then(|(s, c)| within(s, c)))
        .or_else(|| halo.next.and_then(|(s, c)| within(s, c)))
        .or_else(|| halo.outer.iter().find_map(|&(s, c)| within(s, c)))
        .expect("x-plane outside the chunk and its halo")
}

fn process_chunk(
    own: &mut [Cell],
    a: usize,
    halo: &Halo<'_>,
    dims: [usize; 3],
    luts: &[Lut; 3],
    empty: &EmptySegments<'_>,
    s: &mut Scratch,
) {
    let [nx, ny, nz] = dims;
    let p = ny * nz;
    let nseg = segments(nz);
    let b = a + own.len() / p;
    s.xg_tag = [usize::MAX; 3];
    s.box_tag = [usize::MAX; 3];
    for i in a..b {
        if !active_segments(i, dims, empty, s) {
            continue; // all empty around this plane: its gradients and errors stay zero
        }
        {
            let ro: &[Cell] = own;
            let lo = i.saturating_sub(1);
            let hi = (i + 1).min(nx - 1);
            for q in lo..=hi {
                if s.xg_tag[q % 3] != q {
                    let (ls, cs) = stencil(nx, q);
                    let planes = ls.map(|l| plane(l, ro, a, halo, p));
                    x_gradient(
                        planes,
                        ls,
                        cs,
                        &luts[0],
                        empty,
                        nz,
                        &mut s.need,
                        &mut s.xg[q % 3],
                    );
                    s.xg_tag[q % 3] = q;
                }
                if s.box_tag[q % 3] != q {
                    let slot = q % 3;
                    let cur = plane(q, ro, a, halo, p);
                    pack(cur, q, empty, nz, &mut s.need, &mut s.packed[slot]);
                    box_jk(
                        &s.packed[slot],
                        q,
                        empty,
                        ny,
                        nz,
                        &mut s.need,
                        [
                            &mut s.kmax,
                            &mut s.kmin,
                            &mut s.bmax[slot],
                            &mut s.bmin[slot],
                        ],
                    );
                    s.box_tag[q % 3] = q;
                }
            }
            let cur = plane(i, ro, a, halo, p);
            y_gradient(cur, i, empty, ny, nz, &luts[1], &mut s.need, &mut s.yg);
            let smooth_x = nx > 3 && i >= 1 && i + 1 < nx;
            let xc = &s.xg[i % 3];
            let (xm, xp) = if smooth_x {
                (&s.xg[(i - 1) % 3], &s.xg[(i + 1) % 3])
            } else {
                (xc, xc)
            };
            let (zg, yg) = (&mut s.zg, &s.yg);
            let (out_grad, out_err) = (&mut s.out_grad, &mut s.out_err);
            let (packed, bmax, bmin) = (&s.packed, &s.bmax, &s.bmin);
            // The k-pass buffers are free again: scratch for the error's box.
            let (tmax, tmin) = (&mut s.kmax, &mut s.kmin);
            for j in 0..ny {
                let active = &s.active[j * nseg..][..nseg];
                let smooth_y = ny > 3 && j >= 1 && j + 1 < ny;
                let row = &cur[j * nz..][..nz];
                for (k0, k1, on) in runs(active, nz) {
                    if !on {
                        continue;
                    }

                    let base = j * nz;
                    let r = base + k0..base + k1;
                    let og = &mut out_grad[r.clone()];
                    // x component, smoothed along x.
                    if smooth_x {
                        for (((g, &m), &c), &n) in og
                            .iter_mut()
                            .zip(&xm[r.clone()])
                            .zip(&xc[r.clone()])
                            .zip(&xp[r.clone()])
                        {
                            g[0] = smooth(m, c, n);
                        }
                    } else {
                        for (g, &c) in og.iter_mut().zip(&xc[r.clone()]) {
                            g[0] = c;
                        }
                    }
                    // y component, smoothed along y.
                    if smooth_y {
                        for (((g, &m), &c), &n) in og
                            .iter_mut()
                            .zip(&yg[r.start - nz..r.end - nz])
                            .zip(&yg[r.clone()])
                            .zip(&yg[r.start + nz..r.end + nz])
                        {
                            g[1] = smooth(m, c, n);
                        }
                    } else {
                        for (g, &c) in og.iter_mut().zip(&yg[r.clone()]) {
                            g[1] = c;
                        }
                    }
                    // z component, smoothed along z (not at the row's ends, nor at all
                    // for three leaves).
                    z_gradient(row, k0.saturating_sub(1), (k1 + 1).min(nz), &luts[2], zg);
                    let (s0, s1) = if nz > 3 {
                        (k0.max(1), k1.min(nz - 1))
                    } else {
                        (k1, k1)
                    };
                    for k in (k0..k1).filter(|&k| k < s0 || k >= s1) {
                        og[k - k0][2] = zg[k];
                    }
                    if s0 < s1 {
                        for (((g, &l), &c), &n) in og[s0 - k0..s1 - k0]
                            .iter_mut()
                            .zip(&zg[s0 - 1..s1 - 1])
                            .zip(&zg[s0..s1])
                            .zip(&zg[s0 + 1..s1 + 1])
                        {
                            g[2] = smooth(l, c, n);
                        }
                    }
                    // Error: per channel, max(|box max − c|, |c − box min|) over the
                    // clipped 3×3×3 box equals the largest |Δ| to a neighbour; then
                    // the largest channel.
                    let br = 4 * r.start..4 * r.end;
                    let (mx, mn) = (&mut tmax[br.clone()], &mut tmin[br.clone()]);
                    mx.copy_from_slice(&bmax[lo % 3][br.clone()]);
                    mn.copy_from_slice(&bmin[lo % 3][br.clone()]);
                    for q in lo + 1..=hi {
                        for (o, &v) in mx.iter_mut().zip(&bmax[q % 3][br.clone()]) {
                            *o = (*o).max(v);
                        }
                        for (o, &v) in mn.iter_mut().zip(&bmin[q % 3][br.clone()]) {
                            *o = (*o).min(v);
                        }
                    }
                    for ((o, &c), &m) in mx.iter_mut().zip(&packed[i % 3][br]).zip(mn.iter()) {
                        *o = (*o - c).max(c - m);
                    }
                    for (e, d) in out_err[r].iter_mut().zip(mx.chunks_exact(4)) {
                        *e = d[0].max(d[1]).max(d[2]).max(d[3]);
                    }
                }
            }
        }
        let dst = &mut own[(i - a) * p..][..p];
        for j in 0..ny {
            let active = &s.active[j * nseg..][..nseg];
            let base = j * nz;
            for (k0, k1, on) in runs(active, nz) {
                if !on {
                    continue;
                }

                for k in k0..k1 {
                    let cell = &mut dst[base + k];
                    cell.grad = s.out_grad[base + k];
                    cell.err = s.out_err[base + k];
                }
            }
        }
    }
}

/// Fills `s.active` for x-plane `i`: segment `(j, s)` is active unless every segment
/// within two planes, two rows and one segment of it is empty. Returns whether any is.
fn active_segments(i: usize, dims: [usize; 3], empty: &EmptySegments<'_>, s: &mut Scratch) -> bool {
    let [nx, ny, nz] = dims;
    let nseg = segments(nz);
    let (q0, q1) = (i.saturating_sub(2), (i + 2).min(nx - 1));
    for j in 0..ny {
        let out = &mut s.planes_empty[j * nseg..][..nseg];
        out.fill(true);
        for q in q0..=q1 {
            for (o, &e) in out.iter_mut().zip(empty.row(q, j)) {
                *o &= e;
            }
        }
    }
    let mut any = false;
    for j in 0..ny {
        let (j0, j1) = (j.saturating_sub(2), (j + 2).min(ny - 1));
        let rows = (j0..=j1).map(|r| &s.planes_empty[r * nseg..][..nseg]);
        let mut need = std::mem::take(&mut s.need);
        need_mask(rows, 1, &mut need);
        s.active[j * nseg..][..nseg].copy_from_slice(&need);
        any |= need.iter().any(|&x| x);
        s.need = need;
    }
    any
}

/// Unsmoothed x-gradient of one plane from the three planes `ls` of its stencil.
#[allow(clippy::too_many_arguments)]
fn x_gradient(
    planes: [&[Cell]; 3],
    ls: [usize; 3],
    cs: [i32; 3],
    lut: &Lut,
    empty: &EmptySegments<'_>,
    nz: usize,
    need: &mut [bool],
    out: &mut [i8],
) {
    let [p0, p1, p2] = planes;
    let ny = out.len() / nz;
    for j in 0..ny {
        need_mask(ls.iter().map(|&l| empty.row(l, j)), 0, need);
        let base = j * nz;
        for (k0, k1, on) in runs(need, nz) {
            if on {
                let r = base + k0..base + k1;
                for (((o, c0), c1), c2) in out[r.clone()]
                    .iter_mut()
                    .zip(&p0[r.clone()])
                    .zip(&p1[r.clone()])
                    .zip(&p2[r])
                {
                    let d = cs[0] * alpha(c0) + cs[1] * alpha(c1) + cs[2] * alpha(c2);
                    *o = qz(d / 2, lut);
                }
            } else {
                out[base + k0..base + k1].fill(0);
            }
        }
    }
}

/// Unsmoothed y-gradient of every voxel of x-plane `i`.
#[allow(clippy::too_many_arguments)]
fn y_gradient(
    cur: &[Cell],
    i: usize,
    empty: &EmptySegments<'_>,
    ny: usize,
    nz: usize,
    lut: &Lut,
    need: &mut [bool],
    out: &mut [i8],
) {
    for j in 0..ny {
        let (ls, cs) = stencil(ny, j);
        need_mask(ls.iter().map(|&l| empty.row(i, l)), 0, need);
        let [r0, r1, r2] = ls.map(|l| &cur[l * nz..][..nz]);
        let o = &mut out[j * nz..][..nz];
        for (k0, k1, on) in runs(need, nz) {
            if on {
                for (((o, c0), c1), c2) in o[k0..k1]
                    .iter_mut()
                    .zip(&r0[k0..k1])
                    .zip(&r1[k0..k1])
                    .zip(&r2[k0..k1])
                {
                    let d = cs[0] * alpha(c0) + cs[1] * alpha(c1) + cs[2] * alpha(c2);
                    *o = qz(d / 2, lut);
                }
            } else {
                o[k0..k1].fill(0);
            }
        }
    }
}

/// Unsmoothed z-gradient of leaves `[k0, k1)` of one row, into `out[k0..k1]`.
fn z_gradient(row: &[Cell], k0: usize, k1: usize, lut: &Lut, out: &mut [i8]) {
    let n = row.len();
    let a = |k: usize| alpha(&row[k]);
    if k0 == 0 {
        out[0] = qz((-3 * a(0) + 4 * a(1) - a(2)) / 2, lut);
    }
    if k1 == n {
        out[n - 1] = qz((3 * a(n - 1) - 4 * a(n - 2) + a(n - 3)) / 2, lut);
    }
    let (i0, i1) = (k0.max(1), k1.min(n - 1));
    if i0 < i1 {
        for ((o, l), r) in out[i0..i1]
            .iter_mut()
            .zip(&row[i0 - 1..i1 - 1])
            .zip(&row[i0 + 1..i1 + 1])
        {
            *o = qz((alpha(r) - alpha(l)) / 2, lut);
        }
    }
}

/// The colours of x-plane `q` as 4 bytes per voxel (zero in empty segments, unread).
fn pack(
    cells: &[Cell],
    q: usize,
    empty: &EmptySegments<'_>,
    nz: usize,
    need: &mut [bool],
    out: &mut [u8],
) {
    for (j, (row, o)) in cells
        .chunks_exact(nz)
        .zip(out.chunks_exact_mut(4 * nz))
        .enumerate()
    {
        need_mask(std::iter::once(empty.row(q, j)), 0, need);
        for (k0, k1, on) in runs(need, nz) {
            let o = &mut o[4 * k0..4 * k1];
            if on {
                for (o, c) in o.chunks_exact_mut(4).zip(&row[k0..k1]) {
                    o.copy_from_slice(&c.rgba.0);
                }
            } else {
                o.fill(0);
            }
        }
    }
}

/// Per-byte maximum and minimum over the 3×3 (j, k) box of each voxel of a packed plane
/// (x-plane `q`), clipped at the plane's edges (needs `nz ≥ 2`, `ny ≥ 2`). `bufs` are the
/// k-pass maximum and minimum, then the box maximum and minimum.
fn box_jk(
    src: &[u8],
    q: usize,
    empty: &EmptySegments<'_>,
    ny: usize,
    nz: usize,
    need: &mut [bool],
    bufs: [&mut Vec<u8>; 4],
) {
    let [kmax, kmin, bmax, bmin] = bufs;
    let w = 4 * nz;
    // Along k: neighbours are 4 bytes apart within a row.
    for j in 0..ny {
        need_mask(std::iter::once(empty.row(q, j)), 1, need);
        let s = &src[j * w..][..w];
        let (mx, mn) = (&mut kmax[j * w..][..w], &mut kmin[j * w..][..w]);
        for (k0, k1, on) in runs(need, nz) {
            if on {
                // The row's ends have one neighbour along k, the rest two.
                let edge = |k: usize, other: usize, mx: &mut [u8], mn: &mut [u8]| {
                    for x in 0..4 {
                        mx[4 * k + x] = s[4 * k + x].max(s[4 * other + x]);
                        mn[4 * k + x] = s[4 * k + x].min(s[4 * other + x]);
                    }
                };
                if k0 == 0 {
                    edge(0, 1, mx, mn);
                }
                if k1 == nz {
                    edge(nz - 1, nz - 2, mx, mn);
                }
                let (i0, i1) = (4 * k0.max(1), 4 * k1.min(nz - 1));
                if i0 < i1 {
                    let (l, c, r) = (&s[i0 - 4..i1 - 4], &s[i0..i1], &s[i0 + 4..i1 + 4]);
                    for (((o, &l), &c), &r) in mx[i0..i1].iter_mut().zip(l).zip(c).zip(r) {
                        *o = l.max(c).max(r);
                    }
                    for (((o, &l), &c), &r) in mn[i0..i1].iter_mut().zip(l).zip(c).zip(r) {
                        *o = l.min(c).min(r);
                    }
                }
            } else {
                mx[4 * k0..4 * k1].fill(0);
                mn[4 * k0..4 * k1].fill(0);
            }
        }
    }
    // Along j: neighbours are whole rows apart.
    for j in 0..ny {
        let lo = j.saturating_sub(1);
        let hi = (j + 1).min(ny - 1);
        need_mask((lo..=hi).map(|r| empty.row(q, r)), 1, need);
        let (omx, omn) = (&mut bmax[j * w..][..w], &mut bmin[j * w..][..w]);
        for (k0, k1, on) in runs(need, nz) {
            if on {
                let r = 4 * k0..4 * k1;
                omx[r.clone()].copy_from_slice(&kmax[lo * w..][r.clone()]);
                omn[r.clone()].copy_from_slice(&kmin[lo * w..][r.clone()]);
                for row in lo + 1..=hi {
                    for (o, &v) in omx[r.clone()].iter_mut().zip(&kmax[row * w..][r.clone()]) {
                        *o = (*o).max(v);
                    }
                    for (o, &v) in omn[r.clone()].iter_mut().zip(&kmin[row * w..][r.clone()]) {
                        *o = (*o).min(v);
                    }
                }
            } else {
                omx[4 * k0..4 * k1].fill(0);
                omn[4 * k0..4 * k1].fill(0);
            }
        }
    }
}
