//! The root's picture of a frame, put together from the tiles that come back: each
//! tile's rays are turned into pixels and cleared for the next frame's tiles on the
//! tree's thread pool, not on the actor thread, which only copies the finished rows in.
//!
//! Done on the actor thread, a 64-row tile of a 512² view (2.4 MB of ray states, cold
//! in that core's cache) held the thread 0.15–0.37 ms, and every compositor and leaf
//! mailbox of the process waited behind it: timed per event in `tree_bench` at `-n 8`,
//! the pool's two threads sometimes both sat idle through such a write, waiting for the
//! message that would hand the next tile on.

use super::Compositor;
use actix::{Handler, Message, WeakAddr};
use std::sync::Arc;
use vfleet::image::Image;
use vfleet::render::RayStates;

/// The image being assembled and the tiles still being turned into pixels.
pub(super) struct Assembly {
    /// The picture, the view's width × height pixels, row 0 at the top.
    image: Image,
    /// Tiles handed to the pool whose pixels have not come back yet.
    pending: usize,
    /// The tree's pool, and the compositor a tile's pixels and cleared states go back to
    /// ([`TileWritten`]); `None`: tiles are written on the actor thread, at once.
    pool: Option<(Arc<rayon::ThreadPool>, WeakAddr<Compositor>)>,
}

/// A tile's rays turned into pixels: the pixels for the root's image, and the states,
/// cleared, for the next frame's tiles.
#[derive(Message)]
#[rtype(result = "()")]
pub(super) struct TileWritten {
    /// The frame whose image the tile belongs to.
    pub(super) frame: u64,
    /// The tile's first image row (row 0 at the top of the view).
    pub(super) y0: usize,
    /// The tile's pixels: the view's width × the tile's rows.
    pub(super) pixels: Image,
    /// The tile's states, every ray clear again.
    pub(super) rays: RayStates,
}

impl Assembly {
    /// An image of `width` × `height` transparent black pixels (the clear state's pixel,
    /// which a ray that meets nothing keeps), whose tiles are turned into pixels on the
    /// pool of `pool` and sent back to the compositor beside it (`None`: on the actor
    /// thread).
    pub(super) fn new(
        width: usize,
        height: usize,
        pool: Option<(Arc<rayon::ThreadPool>, WeakAddr<Compositor>)>,
    ) -> Self {
        Assembly {
            image: Image::new(width, height),
            pending: 0,
            pool,
        }
    }

    /// Writes the finished rays `rays`, a band of the view whose top row is `y0`, into
    /// the image, and clears them. On the pool the pixels and states come back to the
    /// compositor ([`TileWritten`], [`Assembly::written`]) and `None` is returned;
    /// without a pool they are written here and the states returned at once.
    pub(super) fn add(&mut self, frame: u64, y0: usize, mut rays: RayStates) -> Option<RayStates> {
        let Some((pool, back)) = &self.pool else {
            rays.write_rows_and_clear(&mut self.image, y0);
            return Some(rays);
        };
        self.pending += 1;
        let back = back.clone();
        pool.spawn(move || {
            let mut pixels = Image::new(rays.width, rays.height);
            rays.write_rows_and_clear(&mut pixels, 0);
            if let Some(addr) = back.upgrade() {
                addr.do_send(TileWritten {
                    frame,
                    y0,
                    pixels,
                    rays,
                });
            }
        });
        None
    }

    /// A tile handed to the pool is back: its `pixels`, the band of the view whose top
    /// row is `y0`, go into the image (clipped to it).
    pub(super) fn written(&mut self, y0: usize, pixels: &Image) {
        self.pending = self.pending.saturating_sub(1);
        if pixels.width != self.image.width {
            return;
        }
        let at = (y0 * self.image.width).min(self.image.pixels.len());
        let rest = &mut self.image.pixels[at..];
        let n = rest.len().min(pixels.pixels.len());
        rest[..n].copy_from_slice(&pixels.pixels[..n]);
    }

    /// Whether every tile handed to the pool is back.
    pub(super) fn done(&self) -> bool {
        self.pending == 0
    }

    /// The assembled image (once [`Assembly::done`]).
    pub(super) fn into_image(self) -> Image {
        self.image
    }
}

impl Handler<TileWritten> for Compositor {
    type Result = ();
    fn handle(&mut self, msg: TileWritten, _: &mut actix::Context<Self>) {
        self.spare.push(msg.rays);
        let Some(f) = self.current.as_mut() else {
            return; // a frame given up after a failure
        };
        if f.frame != msg.frame {
            return;
        }
        if let Some(a) = f.image.as_mut() {
            a.written(msg.y0, &msg.pixels);
        }
        self.finish_if_done();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use vfleet::render::{RayState, WalkPhase};

    /// Tiles written on the actor thread give the image `RayStates::to_image` gives for
    /// the whole view, and their states come back clear; tiles that came back from the
    /// pool are copied into the same rows, also a last tile shorter than the others.
    #[test]
    fn tiles_assemble_the_whole_view() {
        let (w, h, rows) = (5, 7, 3);
        let mut whole = RayStates::new(w, h);
        for (k, s) in whole.states.iter_mut().enumerate() {
            s.rgba = [0.01 * k as f32, 0.5, 0.02 * k as f32, 0.6];
            s.terminated = k % 3 == 0;
            s.walk.phase = WalkPhase::Ended;
        }
        let want = whole.to_image();
        let tiles: Vec<(usize, RayStates)> = (0..h)
            .step_by(rows)
            .map(|y0| {
                let n = rows.min(h - y0);
                let states = whole.states[y0 * w..(y0 + n) * w].to_vec();
                (
                    y0,
                    RayStates {
                        width: w,
                        height: n,
                        states,
                    },
                )
            })
            .collect();
        let mut here = Assembly::new(w, h, None);
        let mut back = Assembly::new(w, h, None);
        for (y0, rays) in tiles {
            let mut pixels = Image::new(w, rays.height);
            let mut copy = rays.clone();
            copy.write_rows_and_clear(&mut pixels, 0);
            back.pending += 1;
            back.written(y0, &pixels);
            let kept = here.add(1, y0, rays).expect("written at once");
            assert!(kept.states.iter().all(|s| *s == RayState::CLEAR));
        }
        assert!(here.done() && back.done());
        assert_eq!(here.into_image(), want);
        assert_eq!(back.into_image(), want);
    }
}
