//! Compositing of premultiplied RGBA images: the over operator and the back-to-front order
//! of two halves of a split volume (semantics §7.5).
//!
//! The original composited bytes with a wrapping sum; here the over operator is exact
//! rational arithmetic rounded to nearest and clamped, so compositing never wraps.

use crate::color::Rgba8;
use crate::image::Image;
use crate::render::{ScreenRect, View};
use glam::Vec3;

/// `front` over `back`, both premultiplied: `F + (1 − F.a/255)·B` per channel, rounded to
/// nearest and clamped to 255. A fully opaque front or a transparent back gives `front`;
/// a transparent front gives `back`.
#[inline]
pub fn over(front: Rgba8, back: Rgba8) -> Rgba8 {
    let fa = front.a() as u32;
    if fa == 255 || back.a() == 0 {
        return front;
    }
    if fa == 0 && front == Rgba8::CLEAR {
        return back;
    }
    let k = 255 - fa;
    let ch = |f: u8, b: u8| -> u8 { (f as u32 + (k * b as u32 + 127) / 255).min(255) as u8 };
    Rgba8::new(
        ch(front.r(), back.r()),
        ch(front.g(), back.g()),
        ch(front.b(), back.b()),
        ch(front.a(), back.a()),
    )
}

/// Composites `front` over `back` in place (the result is left in `back`), touching only
/// the pixels of `rect` (the union of what the two renderers drew; everything outside it is
/// transparent in both). The images must have the same size.
pub fn over_in_place(front: &Image, back: &mut Image, rect: Option<ScreenRect>) {
    assert_eq!(
        (front.width, front.height),
        (back.width, back.height),
        "image sizes differ"
    );
    let Some(r) = rect else { return };
    let w = back.width;
    for y in r.y0..r.y1.min(back.height) {
        let row = y * w;
        for x in r.x0..r.x1.min(w) {
            let i = row + x;
            back.pixels[i] = over(front.pixels[i], back.pixels[i]);
        }
    }
}

/// Whether the *high* half of a split (centre `c_high`) is in front of the low half
/// (centre `c_low`) for an eye at `eye` (object space): the high half is in front when the
/// low half's centre is strictly farther from the eye; ties put the low half in front.
pub fn high_half_in_front(eye: Vec3, c_low: Vec3, c_high: Vec3) -> bool {
    (c_low - eye).length_squared() > (c_high - eye).length_squared()
}

/// Whether the rays of `view` meet the *low* half of a split along `axis` (0 = x, 1 = y,
/// 2 = z) at object-space coordinate `plane` before the high half: the exact order in
/// which a split volume's pieces must be traversed front to back (a ray crosses the plane
/// at most once). In perspective the half holding the eye comes first; in parallel
/// projection the half the viewing direction leaves. An eye on the plane, or a direction
/// along it, puts the low half first (no ray then meets both).
pub fn low_half_first(view: &View, axis: usize, plane: f32) -> bool {
    let to_object = view.model.transpose();
    if view.camera.parallel {
        let d = to_object * (view.camera.at - view.camera.from);
        d[axis] >= 0.0
    } else {
        let eye = to_object * view.camera.from;
        eye[axis] <= plane
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn over_follows_the_rule() {
        let f = Rgba8::new(100, 0, 0, 128);
        let b = Rgba8::new(0, 200, 0, 255);
        // 127/255 of the back shows through: 200·127/255 = 99.6 → 100.
        assert_eq!(over(f, b), Rgba8::new(100, 100, 0, 255));
        assert_eq!(over(Rgba8::CLEAR, b), b);
        assert_eq!(over(b, f), b);
        assert_eq!(over(f, Rgba8::CLEAR), f);
        // Never wraps: saturates.
        assert_eq!(
            over(Rgba8::new(250, 0, 0, 10), Rgba8::new(255, 0, 0, 255)).r(),
            255
        );
    }

    #[test]
    fn order_by_distance() {
        let eye = Vec3::new(0.0, 0.0, 5.0);
        assert!(high_half_in_front(
            eye,
            Vec3::new(0.0, 0.0, -0.25),
            Vec3::new(0.0, 0.0, 0.25)
        ));
        assert!(!high_half_in_front(
            eye,
            Vec3::new(0.0, -0.25, 0.0),
            Vec3::new(0.0, 0.25, 0.0)
        ));
    }

    #[test]
    fn in_place_touches_only_the_rect() {
        let mut back = Image::new(4, 4);
        let mut front = Image::new(4, 4);
        front.pixels.fill(Rgba8::new(10, 10, 10, 255));
        over_in_place(
            &front,
            &mut back,
            Some(ScreenRect {
                x0: 1,
                y0: 1,
                x1: 3,
                y1: 2,
            }),
        );
        assert_eq!(back.get(1, 1), Rgba8::new(10, 10, 10, 255));
        assert_eq!(back.get(0, 0), Rgba8::CLEAR);
        assert_eq!(back.get(1, 2), Rgba8::CLEAR);
    }
}
