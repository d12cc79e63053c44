//! Large packets in pieces: MPI counts a message's elements in a C `int`, so one message
//! holds at most 2³¹ − 1 bytes. A packet longer than the chunk limit leaves as several
//! MPI messages: every piece but the last carries the tag [`TAG_MORE`], the last (or the
//! only one) [`TAG_LAST`]; the receiver joins the pieces of each sender in order (MPI keeps
//! the order of the messages of one sender to one receiver).

use std::collections::HashMap;

/// The tag of the last (or only) piece of a packet.
pub(crate) const TAG_LAST: i32 = 0;
/// The tag of a piece that more pieces of the same packet follow.
pub(crate) const TAG_MORE: i32 = 1;

/// The default most bytes in one MPI message: 1 GiB, well inside MPI's `int` count.
pub const DEFAULT_CHUNK_BYTES: usize = 1 << 30;

/// The most bytes in one MPI message: `VFLEET_MPI_CHUNK_BYTES` if set to a positive number
/// (tests use small values to exercise the pieces), else [`DEFAULT_CHUNK_BYTES`]; at most
/// `i32::MAX`.
pub fn chunk_limit() -> usize {
    std::env::var("VFLEET_MPI_CHUNK_BYTES")
        .ok()
        .and_then(|s| s.parse::<usize>().ok())
        .filter(|&n| n > 0)
        .unwrap_or(DEFAULT_CHUNK_BYTES)
        .min(i32::MAX as usize)
}

/// The pieces of `data` of at most `limit` bytes each, with their tags (one piece, tagged
/// [`TAG_LAST`], when it fits; an empty packet is one empty piece).
pub(crate) fn split(data: Vec<u8>, limit: usize) -> Vec<(Vec<u8>, i32)> {
    let limit = limit.max(1);
    if data.len() <= limit {
        return vec![(data, TAG_LAST)];
    }
    let n = data.len().div_ceil(limit);
    data.chunks(limit)
        .enumerate()
        .map(|(i, c)| (c.to_vec(), if i + 1 == n { TAG_LAST } else { TAG_MORE }))
        .collect()
}

/// Joins the pieces of each sender's packets.
#[derive(Default)]
pub(crate) struct Reassembly {
    partial: HashMap<i32, Vec<u8>>,
}

impl Reassembly {
    /// Takes a piece from `from` tagged `tag`: the whole packet when this was its last
    /// piece, else `None`.
    pub(crate) fn push(&mut self, from: i32, tag: i32, piece: Vec<u8>) -> Option<Vec<u8>> {
        match (tag == TAG_MORE, self.partial.remove(&from)) {
            (true, Some(mut p)) => {
                p.extend_from_slice(&piece);
                self.partial.insert(from, p);
                None
            }
            (true, None) => {
                self.partial.insert(from, piece);
                None
            }
            (false, Some(mut p)) => {
                p.extend_from_slice(&piece);
                Some(p)
            }
            (false, None) => Some(piece),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pieces_join_per_sender_in_order() {
        let a: Vec<u8> = (0..=250).collect();
        let b: Vec<u8> = (0..40).map(|v| v * 3).collect();
        let pa = split(a.clone(), 16);
        let pb = split(b.clone(), 16);
        assert_eq!(pa.len(), 16);
        assert!(pa.iter().all(|(p, _)| p.len() <= 16));
        assert_eq!(pa.iter().filter(|(_, t)| *t == TAG_LAST).count(), 1);
        assert_eq!(pa.last().unwrap().1, TAG_LAST);
        // Two senders interleaved, then a small packet that fits in one piece.
        let mut r = Reassembly::default();
        let mut got = Vec::new();
        let (mut ia, mut ib) = (pa.into_iter(), pb.into_iter());
        loop {
            let mut any = false;
            if let Some((p, t)) = ia.next() {
                any = true;
                got.extend(r.push(1, t, p).map(|w| (1, w)));
            }
            if let Some((p, t)) = ib.next() {
                any = true;
                got.extend(r.push(2, t, p).map(|w| (2, w)));
            }
            if !any {
                break;
            }
        }
        assert_eq!(got, vec![(2, b), (1, a)]);
        assert_eq!(split(vec![7; 16], 16), vec![(vec![7; 16], TAG_LAST)]);
        assert_eq!(r.push(1, TAG_LAST, vec![9]), Some(vec![9]));
        assert_eq!(split(Vec::new(), 4), vec![(Vec::new(), TAG_LAST)]);
    }

    #[test]
    fn an_encoded_packet_survives_small_pieces() {
        use super::super::wire::{decode, encode, Packet};
        let line = "x".repeat(10_000);
        let bytes = encode(&Packet::Log {
            rank: 3,
            line: line.clone(),
        });
        let mut r = Reassembly::default();
        let mut whole = None;
        for (p, t) in split(bytes, 100) {
            assert!(whole.is_none());
            whole = r.push(5, t, p);
        }
        match decode(&whole.unwrap()).unwrap() {
            Packet::Log { rank: 3, line: l } => assert_eq!(l, line),
            other => panic!("{other:?}"),
        }
    }
}
