//! Where the renderers of a tree run when there are several MPI ranks (semantics §7.3, as
//! the original's service manager placed `vrenserver` processes): at each split the
//! low-half child — the original's remote child — goes to a rank of its own while ranks
//! remain, the high half stays with its parent, and the ranks still free are shared
//! between the two halves in proportion to how many more each could use. With no ranks
//! everything nests in-process.

/// How the ranks free below a split of `low` + `high` ray casters are used: the rank of
/// the low half's own (if any ranks are free) and the ranks each half may still place its
/// own children on.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Share {
    /// The low half's rank and the ranks below it; `None`: it stays in-process.
    pub low: Option<(i32, Vec<i32>)>,
    /// The ranks the high half may use below itself.
    pub high: Vec<i32>,
}

/// Shares `free` ranks at a split into `low` and `high` ray casters (see the module docs).
pub fn share(free: &[i32], low: usize, high: usize) -> Share {
    let Some((&own, rest)) = free.split_first() else {
        return Share {
            low: None,
            high: Vec::new(),
        };
    };
    // A subtree of p ray casters can use p − 1 ranks besides its own.
    let (cap_lo, cap_hi) = (low.saturating_sub(1), high.saturating_sub(1));
    let cap = cap_lo + cap_hi;
    let mut n_lo = (rest.len() * cap_lo + cap / 2)
        .checked_div(cap)
        .unwrap_or(0)
        .min(cap_lo);
    let n_hi = (rest.len() - n_lo).min(cap_hi);
    n_lo = (rest.len() - n_hi).min(cap_lo);
    Share {
        low: Some((own, rest[..n_lo].to_vec())),
        high: rest[n_lo..n_lo + n_hi].to_vec(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The rank of every ray caster of a tree of `procs` built on rank `here` with `free`.
    fn leaves(procs: usize, here: i32, free: &[i32], out: &mut Vec<i32>) {
        if procs <= 1 {
            out.push(here);
            return;
        }
        let (lo, hi) = (procs / 2, procs - procs / 2);
        let s = share(free, lo, hi);
        match s.low {
            Some((r, below)) => leaves(lo, r, &below, out),
            None => leaves(lo, here, &[], out),
        }
        leaves(hi, here, &s.high, out);
    }

    fn placed(procs: usize, k: i32) -> Vec<i32> {
        let mut out = Vec::new();
        let free: Vec<i32> = (2..k).collect();
        leaves(procs, 1, &free, &mut out);
        out
    }

    #[test]
    fn ranks_go_to_the_low_halves_and_are_never_shared() {
        assert_eq!(placed(4, 2), [1, 1, 1, 1]);
        assert_eq!(placed(4, 3), [2, 2, 1, 1]);
        assert_eq!(placed(4, 5), [3, 2, 4, 1]);
        assert_eq!(placed(8, 3), [2, 2, 2, 2, 1, 1, 1, 1]);
        for (n, k) in [(8, 5), (8, 9), (5, 4), (16, 17), (3, 9)] {
            let p = placed(n, k);
            let mut used: Vec<i32> = p.clone();
            used.sort();
            used.dedup();
            let want = (n as i32).min(k - 1) as usize;
            assert_eq!(used.len(), want, "-n {n} on {k} ranks: {p:?}");
        }
    }

    #[test]
    fn no_free_ranks_nests_in_process() {
        assert_eq!(share(&[], 2, 2).low, None);
    }
}
