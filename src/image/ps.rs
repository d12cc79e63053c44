//! The original's PostScript writer, byte for byte (semantics §9.2).
//!
//! A fixed header (every line ends with a space before the newline), one `colorimage`
//! operator reading hex RGB from the file, and a trailer. Only colour is written: the
//! premultiplied RGB bytes with alpha dropped, i.e. the image over black. The image is
//! fitted into a 7.5 × 10 inch area (PostScript units: points, 72 per inch) starting half an
//! inch from the page's lower-left corner, centred along the axis it does not fill.

use super::Image;
use std::fmt::Write as _;

/// Pixels per hex line: 12 pixels of `rrggbb`, 72 characters.
const PIXELS_PER_LINE: usize = 12;

/// The trailer written directly after the last hex digits (or after the newline that
/// follows them when the pixel count is a multiple of 12).
pub(super) const PS_TRAILER: &str = "grestore restore showpage\n";

/// Where the original's PostScript places an image, in points (1/72 inch) from the page's
/// lower-left corner: `translate` to the image's lower-left corner, then `scale` to its
/// size. The image's row 0 (top) lands at the top, through the `colorimage` matrix.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub struct PsPlacement {
    /// x of the image's lower-left corner.
    pub x_shift: i32,
    /// y of the image's lower-left corner.
    pub y_shift: i32,
    /// Width of the image on the page.
    pub x_scale: i32,
    /// Height of the image on the page.
    pub y_scale: i32,
}

impl PsPlacement {
    /// The placement of a `width × height` image, computed as the original did (32-bit
    /// floats, each value truncated to an integer at the end): an image wider than 3:4
    /// spans 540 pt (7.5 in) from x = 36 and is centred on y = 396; otherwise it spans
    /// 720 pt (10 in) from y = 36 and is centred on x = 306. Both sides must be non-zero.
    pub fn for_size(width: usize, height: usize) -> Self {
        let (w, h) = (width as f32, height as f32);
        let (xsc, ysc, xs, ys);
        if width as f64 * 10.0 > height as f64 * 7.5 {
            xsc = 7.5f32 * 72.0;
            xs = 0.5f32 * 72.0;
            ysc = (xsc * h) / w;
            ys = 5.5f32 * 72.0 - 0.5 * ysc;
        } else {
            ysc = 10.0f32 * 72.0;
            ys = 0.5f32 * 72.0;
            xsc = (ysc * w) / h;
            xs = 4.25f32 * 72.0 - 0.5 * xsc;
        }
        PsPlacement {
            x_shift: xs as i32,
            y_shift: ys as i32,
            x_scale: xsc as i32,
            y_scale: ysc as i32,
        }
    }
}

impl Image {
    /// The image as the original's PostScript file: header, `W·H` pixels as lowercase hex
    /// `rrggbb` (premultiplied colour, alpha dropped), top row first, a newline after every
    /// 12 pixels, then `grestore restore showpage` and a newline. The image must not be
    /// empty ([`Image::encode`] checks). As in the original, the row buffer `str` holds
    /// `3·W` bytes; PostScript interpreters limit strings to 65535 bytes, so images wider
    /// than 21845 pixels are written but will not print.
    pub fn to_ps_bytes(&self) -> Vec<u8> {
        let (w, h) = (self.width, self.height);
        let p = PsPlacement::for_size(w, h);
        let n = self.pixels.len();
        let mut out = String::with_capacity(400 + 6 * n + n / PIXELS_PER_LINE);
        out.push_str("%!PS-Adobe-1.0 \n");
        out.push_str("%%Creator: VFleet \n");
        out.push_str("%%BoundingBox 0. 0. 432. 576. \n");
        out.push_str("%%EndComments \n");
        out.push_str("save gsave \n");
        let _ = writeln!(out, "/str {} string def ", 3 * w);
        let _ = writeln!(out, "{} {} translate ", p.x_shift, p.y_shift);
        let _ = writeln!(out, "{} {} scale ", p.x_scale, p.y_scale);
        let _ = writeln!(out, "{w} {h} 8 [{w} 0 0 -{h} 0 {h} ] ");
        out.push_str("{currentfile str readhexstring pop} false 3 colorimage \n");
        for (i, px) in self.pixels.iter().enumerate() {
            let _ = write!(out, "{:02x}{:02x}{:02x}", px.r(), px.g(), px.b());
            if (i + 1) % PIXELS_PER_LINE == 0 {
                out.push('\n');
            }
        }
        out.push_str(PS_TRAILER);
        out.into_bytes()
    }
}

#[cfg(test)]
mod tests {
    use super::super::tests::sample;
    use super::*;
    use crate::color::Rgba8;

    #[test]
    fn ps_is_the_originals_byte_for_byte() {
        let got = String::from_utf8(sample().to_ps_bytes()).unwrap();
        let want = "%!PS-Adobe-1.0 \n%%Creator: VFleet \n%%BoundingBox 0. 0. 432. 576. \n\
                    %%EndComments \nsave gsave \n/str 9 string def \n36 216 translate \n\
                    540 360 scale \n3 2 8 [3 0 0 -2 0 2 ] \n\
                    {currentfile str readhexstring pop} false 3 colorimage \n\
                    0a141e000000000000000000000000643200grestore restore showpage\n";
        assert_eq!(got, want);
    }

    #[test]
    fn placement_fits_the_page() {
        // Wide: spans 7.5 in, centred vertically.
        assert_eq!(
            PsPlacement::for_size(300, 200),
            PsPlacement {
                x_shift: 36,
                y_shift: 216,
                x_scale: 540,
                y_scale: 360
            }
        );
        // Square is wider than 3:4: 540 × 540, y = 396 − 270.
        assert_eq!(
            PsPlacement::for_size(300, 300),
            PsPlacement {
                x_shift: 36,
                y_shift: 126,
                x_scale: 540,
                y_scale: 540
            }
        );
        // Tall: spans 10 in, centred horizontally; 720·2/3 = 480, x = 306 − 240.
        assert_eq!(
            PsPlacement::for_size(2, 3),
            PsPlacement {
                x_shift: 66,
                y_shift: 36,
                x_scale: 480,
                y_scale: 720
            }
        );
        // Exactly 3:4 counts as tall (10·3 > 7.5·4 is false): 720 × 540.
        assert_eq!(PsPlacement::for_size(3, 4).x_scale, 540);
        // Each value is truncated from the unrounded product. Tall, 299 × 400:
        // 720·299/400 = 538.2 → 538; 306 − 269.1 = 36.9 → 36.
        let p = PsPlacement::for_size(299, 400);
        assert_eq!(
            (p.x_scale, p.x_shift, p.y_scale, p.y_shift),
            (538, 36, 720, 36)
        );
        // Wide, 300 × 301: 540·301/300 = 541.8 → 541; 396 − 270.9 = 125.1 → 125.
        let p = PsPlacement::for_size(300, 301);
        assert_eq!(
            (p.x_scale, p.x_shift, p.y_scale, p.y_shift),
            (540, 36, 541, 125)
        );
        // 301 × 400 is just wider than 3:4 (3010 > 3000).
        assert_eq!(PsPlacement::for_size(301, 400).x_scale, 540);
    }

    #[test]
    fn hex_lines_hold_twelve_pixels() {
        let mut im = Image::new(12, 2);
        im.set(11, 1, Rgba8::new(0xab, 0xcd, 0xef, 0x10));
        let s = String::from_utf8(im.to_ps_bytes()).unwrap();
        let body = s.split("colorimage \n").nth(1).unwrap();
        let lines: Vec<&str> = body.split('\n').collect();
        assert_eq!(lines.len(), 4, "{lines:?}");
        assert_eq!(lines[0].len(), 72);
        assert!(lines[1].ends_with("abcdef"));
        assert_eq!(lines[2], "grestore restore showpage");
        assert_eq!(lines[3], "");
        // 13 pixels: the 13th is followed directly by the trailer.
        let s = String::from_utf8(Image::new(13, 1).to_ps_bytes()).unwrap();
        assert!(s.ends_with(&format!(
            "{}\n000000grestore restore showpage\n",
            "0".repeat(72)
        )));
    }
}
