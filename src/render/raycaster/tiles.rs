//! The loops over a view's pixels: tiles of rows in parallel, bands for the first-come
//! lighting cache, the original's order, one band of rows of a split tree's pipeline.

use super::*;

impl<'a> Tracer<'a> {
    /// Runs `per_pixel(tracer, column, row-from-bottom, output)` for every pixel of the
    /// view over tiles of [`TILE_ROWS`] rows in parallel; returns the summed counters, the
    /// rectangle of the rays that met the box and whether the abort flag stopped it.
    pub(super) fn render_tiles<T: TracedPixel>(
        &self,
        out: &mut [T],
        abort: &AtomicBool,
    ) -> (RenderStats, Option<ScreenRect>, bool) {
        let (w, h) = (self.rays.width, self.rays.height);
        if w == 0 || h == 0 {
            return (RenderStats::default(), None, false);
        }
        if let Lighting::FastFirstCome(_, _, table) = &self.lighting {
            if self.specular || !T::RESTARTABLE {
                return self.render_in_original_order(out, abort);
            }
            return self.render_bands_first_come(table, out, abort);
        }
        self.bands_in_parallel(0, TILE_ROWS, out, abort)
    }

    /// Rows `y0 ..` of the view, whose outputs are `out`, in bands of `rows` rows in
    /// parallel; the summed counters, the rectangle of the rays that met the box and
    /// whether the abort flag stopped it.
    fn bands_in_parallel<T: TracedPixel>(
        &self,
        y0: usize,
        rows: usize,
        out: &mut [T],
        abort: &AtomicBool,
    ) -> (RenderStats, Option<ScreenRect>, bool) {
        let w = self.rays.width;
        let v3 = cpu::has_x86_64_v3();
        #[cfg(not(target_arch = "x86_64"))]
        let _ = v3; // always false there

        // Every band is a task of its own (`with_max_len(1)`). Rayon's splitting cuts a
        // range into about twice as many pieces as there are threads and runs each piece
        // as one loop unless another thread steals half of it first, and a loop already
        // running cannot be stolen from: at the end of a split tree's tile visit (a
        // 64-row tile, pieces of 16 rows) one thread ran the last rows of its piece alone
        // while the other, finding nothing to steal, waited. A timeline of every row in
        // `tree_bench` at `-n 8` showed a visit's last 11 rows on one thread and the other
        // idle for those 4 ms (the host slow); the pool's threads spent 93.0 / 94.5 % of
        // the frame inside rows with the default splitting and 96.1 / 95.4 % with this, in
        // pairs of runs (local mode 99 % either way). A task costs a push and a pop of
        // rayon's queue, against tens of microseconds a row.
        let results: Vec<(RenderStats, Option<ScreenRect>, bool)> = out
            .par_chunks_mut(w * rows)
            .enumerate()
            .with_max_len(1)
            .map(|(k, px)| {
                if abort.load(Ordering::Relaxed) {
                    return (RenderStats::default(), None, true);
                }
                let y = y0 + k * rows;
                #[cfg(target_arch = "x86_64")]
                if v3 {
                    // SAFETY: the processor has the instructions `rows_v3` is compiled for.
                    let (stats, rect) = unsafe { cpu::rows_v3(self, y, px) };
                    return (stats, rect, false);
                }
                let (stats, rect) = self.rows(y, px);
                (stats, rect, false)
            })
            .collect();
        summed(&results)
    }

    /// [`RayCaster::render_continue_rows`]: rows `y0 ..` of the view, whose states are
    /// `out`, row by row in parallel ([`Tracer::bands_in_parallel`]). The whole view goes to
    /// [`Tracer::render_tiles`] itself.
    pub(super) fn render_rows(
        &self,
        y0: usize,
        out: &mut [RayState],
        abort: &AtomicBool,
    ) -> (RenderStats, Option<ScreenRect>, bool) {
        let w = self.rays.width;
        if y0 == 0 && out.len() == w * self.rays.height {
            return self.render_tiles(out, abort);
        }
        if matches!(self.lighting, Lighting::FastFirstCome(..)) {
            first_come::set_band(0);
            let (mut stats, mut rect) = (RenderStats::default(), None);
            for (r, row) in out.chunks_mut(w).enumerate().rev() {
                if abort.load(Ordering::Relaxed) {
                    return (stats, rect, true);
                }
                let (s, rr) = self.tile_row(y0 + r, row);
                stats.add(&s);
                rect = ScreenRect::union(rect, rr);
            }
            return (stats, rect, false);
        }
        // One row a parallel item: a split tree's tile is a band of rows that one piece
        // continues while the pieces behind wait for it, so the threads should finish it
        // together (with items of `TILE_ROWS` rows, the thread done first could wait for
        // the other's last item at the end of every visit).
        self.bands_in_parallel(y0, 1, out, abort)
    }

    /// [`FastLightCache::FirstCome`] without specular: bands of [`TILE_ROWS`] rows in
    /// parallel, each in the original's order, then the bands that read a replaced value
    /// again (see [`FirstComeTable`]).
    fn render_bands_first_come<T: TracedPixel>(
        &self,
        table: &FirstComeTable,
        out: &mut [T],
        abort: &AtomicBool,
    ) -> (RenderStats, Option<ScreenRect>, bool) {
        let (w, h) = (self.rays.width, self.rays.height);
        let bands = h.div_ceil(TILE_ROWS);
        // Band `b` (0 = the bottom rows, first in the original's order) is tile
        // `bands − 1 − b`; its rows are traced from the bottom.
        let pass = |tile: usize, px: &mut [T]| -> (RenderStats, Option<ScreenRect>) {
            first_come::set_band(bands - 1 - tile);
            let (mut stats, mut rect) = (RenderStats::default(), None);
            for (r, row) in px.chunks_mut(w).enumerate().rev() {
                let (s, rr) = self.tile_row(tile * TILE_ROWS + r, row);
                stats.add(&s);
                rect = ScreenRect::union(rect, rr);
            }
            (stats, rect)
        };
        // Bands are handed out strictly in the original's order (bottom first), so the
        // bands running at one time are neighbours and seldom fill a bin first that an
        // earlier band then needs.
        let tiles: Vec<std::sync::Mutex<&mut [T]>> = out
            .chunks_mut(w * TILE_ROWS)
            .map(std::sync::Mutex::new)
            .collect();
        let next = std::sync::atomic::AtomicUsize::new(0);
        let done: Vec<std::sync::Mutex<(RenderStats, Option<ScreenRect>, bool)>> = (0..bands)
            .map(|_| std::sync::Mutex::new((RenderStats::default(), None, false)))
            .collect();
        let workers = rayon::current_num_threads().clamp(1, bands);
        (0..workers).into_par_iter().for_each(|_| loop {
            let band = next.fetch_add(1, Ordering::Relaxed);
            if band >= bands {
                break;
            }
            let tile = bands - 1 - band;
            let result = if abort.load(Ordering::Relaxed) {
                (RenderStats::default(), None, true)
            } else {
                let mut px = tiles[tile].lock().unwrap_or_else(|e| e.into_inner());
                let (s, r) = pass(tile, &mut px);
                (s, r, false)
            };
            *done[band].lock().unwrap_or_else(|e| e.into_inner()) = result;
        });
        drop(tiles);
        let results: Vec<(RenderStats, Option<ScreenRect>, bool)> = done
            .into_iter()
            .map(|m| m.into_inner().unwrap_or_else(|e| e.into_inner()))
            .collect();
        let aborted = results.iter().any(|r| r.2);
        if !aborted {
            // Every bin now holds its first gradient's value: the stale bands again. Their
            // counters replace the first pass's.
            let again: Vec<(usize, RenderStats)> = out
                .par_chunks_mut(w * TILE_ROWS)
                .enumerate()
                .filter(|(tile, _)| table.is_stale(bands - 1 - tile))
                .map(|(tile, px)| (tile, pass(tile, px).0))
                .collect();
            let mut results = results;
            let n = results.len();
            for (tile, s) in again {
                // `results` is in band order.
                results[n - 1 - tile].0 = s;
            }
            return summed(&results);
        }
        summed(&results)
    }

    /// Traces every pixel one at a time in the original's order (rows from the bottom,
    /// each left to right), for [`FastLightCache::FirstCome`], whose bins depend on it.
    /// `abort` is checked before each row.
    pub(super) fn render_in_original_order<T: TracedPixel>(
        &self,
        out: &mut [T],
        abort: &AtomicBool,
    ) -> (RenderStats, Option<ScreenRect>, bool) {
        let (w, h) = (self.rays.width, self.rays.height);
        let (mut stats, mut rect) = (RenderStats::default(), None);
        // One band: every bin is first come, first served.
        first_come::set_band(0);
        for j in 0..h {
            if abort.load(Ordering::Relaxed) {
                return (stats, rect, true);
            }
            let y = h - 1 - j;
            let (s, r) = self.tile_row(y, &mut out[y * w..(y + 1) * w]);
            stats.add(&s);
            rect = ScreenRect::union(rect, r);
        }
        (stats, rect, false)
    }

    /// Traces the pixels of image rows `y0 ..` (whose outputs are `px`) that lie in the
    /// screen window; returns their counters and the rectangle of the rays that met the
    /// box.
    #[inline(always)]
    pub(super) fn rows<T: TracedPixel>(
        &self,
        y0: usize,
        px: &mut [T],
    ) -> (RenderStats, Option<ScreenRect>) {
        let w = self.rays.width;
        let mut stats = RenderStats::default();
        let mut rect: Option<ScreenRect> = None;
        for (r, row) in px.chunks_mut(w).enumerate() {
            let (s, rr) = self.tile_row(y0 + r, row);
            stats.add(&s);
            rect = ScreenRect::union(rect, rr);
        }
        (stats, rect)
    }

    /// Traces the pixels of image row `y` (row 0 at the top; outputs `row`) that lie in
    /// the screen window.
    #[inline(always)]
    pub(super) fn tile_row<T: TracedPixel>(
        &self,
        y: usize,
        row: &mut [T],
    ) -> (RenderStats, Option<ScreenRect>) {
        let (w, h) = (self.rays.width, self.rays.height);
        let mut stats = RenderStats::default();
        let [i0, i1, j0, j1] = self.window.unwrap_or([0, w, 0, h]);
        let j = h - 1 - y;
        if j < j0 || j >= j1 {
            return (stats, None);
        }
        let mut xs: Option<(usize, usize)> = None;
        let mut stack = WalkStack::new();
        for (i, p) in row.iter_mut().enumerate().take(i1).skip(i0) {
            let res = T::trace_into(self, i, j, p, &mut stack);
            if res.hit {
                stats.rays_traced += 1;
                stats.rays_terminated += res.terminated as u64;
                stats.cells_visited += res.visited as u64;
                stats.cells_integrated += res.integrated as u64;
            }
            if res.hit || res.drawn {
                xs = Some(match xs {
                    Some((a, _)) => (a, i + 1),
                    None => (i, i + 1),
                });
            }
        }
        let rect = xs.map(|(x0, x1)| ScreenRect {
            x0,
            x1,
            y0: y,
            y1: y + 1,
        });
        (stats, rect)
    }
}

/// The counters summed, the rectangles united and the abort marks or-ed of per-unit
/// results.
fn summed(
    results: &[(RenderStats, Option<ScreenRect>, bool)],
) -> (RenderStats, Option<ScreenRect>, bool) {
    let mut stats = RenderStats::default();
    let mut rect = None;
    let mut aborted = false;
    for (s, r, a) in results {
        stats.add(s);
        rect = ScreenRect::union(rect, *r);
        aborted |= *a;
    }
    (stats, rect, aborted)
}
