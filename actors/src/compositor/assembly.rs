//! The root's assembly of the frame's image from the tiles that come back: a few rows at
//! a time, each step a message of its own on the actor thread ([`Assembly`],
//! [`WriteRows`]).

use std::collections::VecDeque;
use vfleet::image::Image;
use vfleet::render::RayStates;

/// Image rows a step of the root's assembly writes ([`Assembly::step`]): at 512² 4 096
/// ray states, 0.03–0.1 ms of work on this 2-core VM.
pub(super) const WRITE_ROWS: usize = 8;

/// The tiles back at the root whose pixels are still to be written into the frame's
/// image, oldest first, each with the rows of it written so far.
///
/// The root writes a returned tile's pixels on the actor thread, the thread that also
/// passes every tile from part to part in one process. Written whole, a 64-row tile at
/// 512² held that thread 0.15–1.5 ms (its states were last written by another core), and
/// every tile waiting to be passed on waited with it: in a timeline of every row traced
/// at `tree_bench -n 8`, both pool threads sat idle behind such writes for 1.75 ms of a
/// 92 ms frame. Written [`WRITE_ROWS`] rows a step, each step a message the actor sends
/// itself, the tiles waiting go on between two steps.
#[derive(Default)]
pub(super) struct Assembly {
    pending: VecDeque<(RayStates, usize, usize)>,
    /// Both children have answered the frame's end: the frame is complete once the
    /// writes pending are done.
    pub(super) ended: bool,
}

impl Assembly {
    /// Queues the returned tile `rays`, whose first row is image row `y0`; true when no
    /// write was pending (the caller then starts the steps: [`WriteRows`]).
    pub(super) fn push(&mut self, rays: RayStates, y0: usize) -> bool {
        self.pending.push_back((rays, y0, 0));
        self.pending.len() == 1
    }

    /// Whether no write is pending.
    pub(super) fn is_empty(&self) -> bool {
        self.pending.is_empty()
    }

    /// Writes the next [`WRITE_ROWS`] rows of the oldest pending tile into `img` and
    /// clears their states (no image: only clears them). Returns the tile's states once
    /// all its rows are done (cleared, for the next frame's tiles), and whether writes
    /// are still pending.
    pub(super) fn step(&mut self, img: Option<&mut Image>) -> (Option<RayStates>, bool) {
        let Some((rays, y0, done)) = self.pending.front_mut() else {
            return (None, false);
        };
        let rows = rays.states.len().div_ceil(rays.width.max(1));
        let next = (*done + WRITE_ROWS).min(rows);
        match img {
            Some(img) => rays.write_rows_and_clear_part(img, *y0, *done..next),
            None => rays.clear_rows(*done..next),
        }
        *done = next;
        let finished = (next >= rows).then(|| self.pending.pop_front().map(|p| p.0));
        (finished.flatten(), !self.pending.is_empty())
    }
}

/// A step of the root's assembly of frame `frame` ([`Assembly::step`]), sent by the root
/// to itself.
#[derive(actix::Message)]
#[rtype(result = "()")]
pub(super) struct WriteRows {
    pub(super) frame: u64,
}

#[cfg(test)]
mod tests {
    use super::*;
    use vfleet::render::RayState;

    /// Tiles queued and written step by step give the image one pass per tile gives, and
    /// every tile's states come back cleared, in order.
    #[test]
    fn steps_give_the_whole_tiles_pixels() {
        let tile = |y0: usize, rows: usize| {
            let mut r = RayStates::new(4, rows);
            for (k, s) in r.states.iter_mut().enumerate() {
                s.rgba = [0.01 * (k + y0) as f32, 0.3, 0.2, 0.5];
            }
            r
        };
        let (mut want, mut got) = (Image::new(4, 30), Image::new(4, 30));
        let mut asm = Assembly::default();
        let mut back = Vec::new();
        for (y0, rows) in [(0, 20), (20, 10)] {
            tile(y0, rows).write_rows_and_clear(&mut want, y0);
            let first = asm.push(tile(y0, rows), y0);
            assert_eq!(first, y0 == 0);
        }
        loop {
            let (done, more) = asm.step(Some(&mut got));
            back.extend(done);
            if !more {
                break;
            }
        }
        assert!(asm.is_empty());
        assert_eq!(want, got);
        assert_eq!(back.len(), 2);
        assert_eq!(back[0].states.len(), 4 * 20);
        assert!(back
            .iter()
            .all(|r| r.states.iter().all(|s| *s == RayState::CLEAR)));
    }
}
