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

/// Computes `grad` (with smoothing) and `err` of the leaves of x-planes
/// `[first, first + m)` of a `dims` volume, held in `cells` (`m` whole planes, x slowest,
/// z fastest) with their colours already set; `rho` is the per-axis gradient scale. `before` holds the colours of the planes just before
/// `first` (the two before it, or all of them when `first < 2`), `after` those of the
/// planes just after (two, or all that exist). Every plane's result is the same whatever
/// the range: the whole volume at once, or slab by slab.
pub fn gradients_and_errors_planes(
    cells: &mut [Cell],
    first: usize,
    before: &[Cell],
    after: &[Cell],
    dims: [usize; 3],
    rho: [f32; 3],
) {
    let [_, ny, nz] = dims;
    debug_assert!(dims.iter().all(|&n| n >= 3));
    let p = ny * nz;
    let planes = cells.len() / p;
    let outer = [(first - before.len() / p, before), (first + planes, after)];
    let luts = rho.map(lut);
    let threads = rayon::current_num_threads().max(1);
    // At least two planes per chunk, so that a chunk's two-plane halo lies in its
    // neighbours (or in `before` / `after`); a few chunks per thread and sweep for balance.
    let cp = planes.div_ceil(8 * threads).max(2);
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
                process_chunk(own, first + t * cp, &halo, dims, &luts, s);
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
    /// Output of the current plane.
    out_grad: Vec<[i8; 3]>,
    out_err: Vec<u8>,
}

impl Scratch {
    fn new(dims: [usize; 3]) -> Self {
        let p = dims[1] * dims[2];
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
    s: &mut Scratch,
) {
    let [nx, ny, nz] = dims;
    let p = ny * nz;
    let b = a + own.len() / p;
    s.xg_tag = [usize::MAX; 3];
    s.box_tag = [usize::MAX; 3];
    for i in a..b {
        {
            let ro: &[Cell] = own;
            let lo = i.saturating_sub(1);
            let hi = (i + 1).min(nx - 1);
            for q in lo..=hi {
                if s.xg_tag[q % 3] != q {
                    let (ls, cs) = stencil(nx, q);
                    let planes = ls.map(|l| plane(l, ro, a, halo, p));
                    x_gradient(planes, cs, &luts[0], &mut s.xg[q % 3]);
                    s.xg_tag[q % 3] = q;
                }
                if s.box_tag[q % 3] != q {
                    let slot = q % 3;
                    pack(plane(q, ro, a, halo, p), &mut s.packed[slot]);
                    box_jk(
                        &s.packed[slot],
                        ny,
                        nz,
                        &mut s.kmax,
                        &mut s.kmin,
                        &mut s.bmax[slot],
                        &mut s.bmin[slot],
                    );
                    s.box_tag[q % 3] = q;
                }
            }
            let cur = plane(i, ro, a, halo, p);
            // x component, smoothed along x.
            let xc = &s.xg[i % 3];
            if nx > 3 && i >= 1 && i + 1 < nx {
                let (xm, xp) = (&s.xg[(i - 1) % 3], &s.xg[(i + 1) % 3]);
                for (v, g) in s.out_grad.iter_mut().enumerate() {
                    g[0] = smooth(xm[v], xc[v], xp[v]);
                }
            } else {
                for (g, &x) in s.out_grad.iter_mut().zip(xc) {
                    g[0] = x;
                }
            }
            // y component, smoothed along y.
            y_gradient(cur, ny, nz, &luts[1], &mut s.yg);
            for j in 0..ny {
                let out = &mut s.out_grad[j * nz..][..nz];
                let yc = &s.yg[j * nz..][..nz];
                if ny > 3 && j >= 1 && j + 1 < ny {
                    let ym = &s.yg[(j - 1) * nz..][..nz];
                    let yp = &s.yg[(j + 1) * nz..][..nz];
                    for k in 0..nz {
                        out[k][1] = smooth(ym[k], yc[k], yp[k]);
                    }
                } else {
                    for k in 0..nz {
                        out[k][1] = yc[k];
                    }
                }
            }
            // z component, smoothed along z.
            for j in 0..ny {
                let row = &cur[j * nz..][..nz];
                z_gradient(row, &luts[2], &mut s.zg);
                let out = &mut s.out_grad[j * nz..][..nz];
                out[0][2] = s.zg[0];
                out[nz - 1][2] = s.zg[nz - 1];
                if nz > 3 {
                    let (l, c, r) = (&s.zg[..nz - 2], &s.zg[1..nz - 1], &s.zg[2..]);
                    for (((o, &l), &c), &r) in out[1..nz - 1].iter_mut().zip(l).zip(c).zip(r) {
                        o[2] = smooth(l, c, r);
                    }
                } else {
                    out[1][2] = s.zg[1];
                }
            }
            // Error: per channel, max(|box max − c|, |c − box min|) over the clipped 3×3×3
            // box equals the largest |Δ| to a neighbour; then the largest channel.
            let c = &s.packed[i % 3];
            let (mx, mn) = (&mut s.kmax, &mut s.kmin);
            mx.copy_from_slice(&s.bmax[lo % 3]);
            mn.copy_from_slice(&s.bmin[lo % 3]);
            for q in lo + 1..=hi {
                for (o, &v) in mx.iter_mut().zip(&s.bmax[q % 3]) {
                    *o = (*o).max(v);
                }
                for (o, &v) in mn.iter_mut().zip(&s.bmin[q % 3]) {
                    *o = (*o).min(v);
                }
            }
            for ((o, &c), &m) in mx.iter_mut().zip(c.iter()).zip(mn.iter()) {
                *o = (*o - c).max(c - m);
            }
            for (e, d) in s.out_err.iter_mut().zip(mx.chunks_exact(4)) {
                *e = d[0].max(d[1]).max(d[2]).max(d[3]);
            }
        }
        let dst = &mut own[(i - a) * p..][..p];
        for ((cell, g), &e) in dst.iter_mut().zip(&s.out_grad).zip(&s.out_err) {
            cell.grad = *g;
            cell.err = e;
        }
    }
}

/// Unsmoothed x-gradient of one plane from the three planes of its stencil.
fn x_gradient(planes: [&[Cell]; 3], cs: [i32; 3], lut: &Lut, out: &mut [i8]) {
    let [p0, p1, p2] = planes;
    for (((o, c0), c1), c2) in out.iter_mut().zip(p0).zip(p1).zip(p2) {
        let d = cs[0] * alpha(c0) + cs[1] * alpha(c1) + cs[2] * alpha(c2);
        *o = qz(d / 2, lut);
    }
}

/// Unsmoothed y-gradient of every voxel of one plane.
fn y_gradient(cur: &[Cell], ny: usize, nz: usize, lut: &Lut, out: &mut [i8]) {
    for j in 0..ny {
        let (ls, cs) = stencil(ny, j);
        let [r0, r1, r2] = ls.map(|l| &cur[l * nz..][..nz]);
        for (((o, c0), c1), c2) in out[j * nz..][..nz].iter_mut().zip(r0).zip(r1).zip(r2) {
            let d = cs[0] * alpha(c0) + cs[1] * alpha(c1) + cs[2] * alpha(c2);
            *o = qz(d / 2, lut);
        }
    }
}

/// Unsmoothed z-gradient of one row.
fn z_gradient(row: &[Cell], lut: &Lut, out: &mut [i8]) {
    let n = row.len();
    let a = |k: usize| alpha(&row[k]);
    out[0] = qz((-3 * a(0) + 4 * a(1) - a(2)) / 2, lut);
    out[n - 1] = qz((3 * a(n - 1) - 4 * a(n - 2) + a(n - 3)) / 2, lut);
    for ((o, l), r) in out[1..n - 1].iter_mut().zip(&row[..n - 2]).zip(&row[2..]) {
        *o = qz((alpha(r) - alpha(l)) / 2, lut);
    }
}

/// The colours of a plane as 4 bytes per voxel.
fn pack(cells: &[Cell], out: &mut [u8]) {
    for (o, c) in out.chunks_exact_mut(4).zip(cells) {
        o.copy_from_slice(&c.rgba.0);
    }
}

/// Per-byte maximum and minimum over the 3×3 (j, k) box of each voxel of a packed plane,
/// clipped at the plane's edges (needs `nz ≥ 2`, `ny ≥ 2`).
fn box_jk(
    src: &[u8],
    ny: usize,
    nz: usize,
    kmax: &mut [u8],
    kmin: &mut [u8],
    bmax: &mut [u8],
    bmin: &mut [u8],
) {
    let w = 4 * nz;
    // Along k: neighbours are 4 bytes apart within a row.
    for ((s, mx), mn) in src
        .chunks_exact(w)
        .zip(kmax.chunks_exact_mut(w))
        .zip(kmin.chunks_exact_mut(w))
    {
        for x in 0..4 {
            mx[x] = s[x].max(s[x + 4]);
            mn[x] = s[x].min(s[x + 4]);
            mx[w - 4 + x] = s[w - 4 + x].max(s[w - 8 + x]);
            mn[w - 4 + x] = s[w - 4 + x].min(s[w - 8 + x]);
        }
        let (l, c, r) = (&s[..w - 8], &s[4..w - 4], &s[8..]);
        for (((o, &l), &c), &r) in mx[4..w - 4].iter_mut().zip(l).zip(c).zip(r) {
            *o = l.max(c).max(r);
        }
        for (((o, &l), &c), &r) in mn[4..w - 4].iter_mut().zip(l).zip(c).zip(r) {
            *o = l.min(c).min(r);
        }
    }
    // Along j: neighbours are whole rows apart.
    for j in 0..ny {
        let lo = j.saturating_sub(1);
        let hi = (j + 1).min(ny - 1);
        let o = &mut bmax[j * w..][..w];
        o.copy_from_slice(&kmax[lo * w..][..w]);
        for r in lo + 1..=hi {
            for (o, &v) in o.iter_mut().zip(&kmax[r * w..][..w]) {
                *o = (*o).max(v);
            }
        }
        let o = &mut bmin[j * w..][..w];
        o.copy_from_slice(&kmin[lo * w..][..w]);
        for r in lo + 1..=hi {
            for (o, &v) in o.iter_mut().zip(&kmin[r * w..][..w]) {
                *o = (*o).min(v);
            }
        }
    }
}
