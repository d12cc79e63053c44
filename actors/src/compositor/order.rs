//! The order the root sends a frame's tiles in (see the compositor module's docs).

/// The order the root sends the `n` tiles of a frame in (tile `i` holds rows `i·rows ..`
/// from the top): bit-reversed tile numbers (0, n/2, n/4, 3n/4, …), so that every stretch
/// of the sequence draws on the whole image. A split seen edge-on gives each part one
/// band of the image (the rays of the top half meet only the top part): sent top to
/// bottom, the part behind would find work only once the front one had passed its whole
/// band, and the parts would again trace one after the other (measured: −n 2 over two
/// ranks no faster than on one). Spread like this, both parts get work from the start
/// whatever band each owns, and a part that owns no rays of a tile passes it on at once.
pub(super) fn tile_order(n: usize) -> impl Iterator<Item = usize> {
    let bits = n.next_power_of_two().trailing_zeros();
    (0..n.next_power_of_two())
        .map(move |k| {
            if bits == 0 {
                k
            } else {
                k.reverse_bits() >> (usize::BITS - bits)
            }
        })
        .filter(move |&i| i < n)
}

/// The order the root sends the tiles of a `height`-row view in, `rows` rows a tile, when
/// its two children can change the image rows `child_rows` (`None`: any row): first the
/// tiles both children can change, then the others, each group in [`tile_order`].
///
/// The tiles both halves change are the pipeline's longest paths: their rays need the
/// front half's part before the back half's. Sent in plain [`tile_order`], the last of
/// them left the front half only once it had done all its other tiles, while the back
/// half, done with its own, waited idle for them: measured at `-n 2` over three ranks
/// (`bench/mpi_bench.sh 2 9`, 256³ demo volume at 512², the split seen edge-on, four
/// such tiles), the back half sat idle for the last quarter of the frame, and the frame
/// took 1.22–1.26× its busier half's tracing time; sent first, 1.12–1.16×.
pub(super) fn root_order(
    height: usize,
    rows: usize,
    child_rows: [Option<(usize, usize)>; 2],
) -> Vec<usize> {
    let rows = rows.max(1);
    let both = |index: usize| {
        let (y0, y1) = (index * rows, ((index + 1) * rows).min(height));
        child_rows
            .iter()
            .all(|r| r.is_none_or(|(r0, r1)| y1 > r0 && y0 < r1))
    };
    let (mut order, rest): (Vec<usize>, Vec<usize>) =
        tile_order(height.div_ceil(rows)).partition(|&i| both(i));
    order.extend(rest);
    order
}

#[cfg(test)]
mod tests {
    use super::{root_order, tile_order};

    /// The tiles both children can change lead, each group in the spread order, every
    /// tile once; with no bound on a child's rows every tile is one both can change.
    #[test]
    fn the_root_sends_the_tiles_both_halves_change_first() {
        // 8 tiles of 8 rows; child 0 changes rows 0..36, child 1 rows 28..64: tiles 3
        // (rows 24..32) and 4 (32..40) meet both.
        let order = root_order(64, 8, [Some((0, 36)), Some((28, 64))]);
        assert_eq!(order, [4, 3, 0, 2, 6, 1, 5, 7]);
        assert_eq!(
            root_order(64, 8, [None, Some((0, 64))]),
            tile_order(8).collect::<Vec<_>>()
        );
        let mut all = root_order(61, 8, [Some((10, 20)), None]);
        all.sort();
        assert_eq!(all, (0..8).collect::<Vec<_>>());
    }

    #[test]
    fn tiles_go_in_bit_reversed_order_each_once() {
        assert_eq!(tile_order(8).collect::<Vec<_>>(), [0, 4, 2, 6, 1, 5, 3, 7]);
        for n in [0, 1, 2, 5, 32, 33] {
            let mut got: Vec<usize> = tile_order(n).collect();
            got.sort();
            assert_eq!(got, (0..n).collect::<Vec<_>>());
        }
    }
}
