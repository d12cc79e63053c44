//! Images: premultiplied RGBA pixels, row 0 at the top, x fastest, and their file formats
//! (semantics §9.1, §9.2).
//!
//! One file per format:
//!
//! * `tiff` — the original's uncompressed RGBA TIFF with associated alpha, byte for byte;
//! * `ps` — the original's colour PostScript (hex `colorimage`), byte for byte;
//! * `png` — 8-bit RGBA PNG with *straight* (un-premultiplied) colour (an extension);
//! * `ppm` — binary `P6` PPM of the image composited over black (an extension);
//! * `jpeg` — baseline JPEG of the image composited over black, quality
//!   [`JPEG_QUALITY`] (an extension).
//!
//! # Colour in the formats
//!
//! The pixels are premultiplied: a pixel of straight colour `C` and opacity `a` holds
//! `C·a`. TIFF keeps them as they are, flagged as associated alpha, exactly as the
//! original did.
//!
//! PNG defines its alpha as unassociated, so PNG files hold straight colour `C = c/a`
//! (rounded, clamped to 255) with the alpha unchanged; any viewer then composites them
//! over its own background correctly.
//!
//! PPM, JPEG and PostScript have no alpha channel. They hold the straight colour
//! composited over black, `C·a + 0·(1 − a)`, which is the premultiplied colour itself: the
//! bytes are written unchanged (no division and re-multiplication, so nothing is lost to
//! rounding). This is also what the original's X display and PostScript writer showed
//! (semantics §9.1, §9.2).
//!
//! Every file is written through [`write_atomically`]: a temporary file beside the target
//! and a rename, so a failed write never leaves a half-written file.

use crate::color::Rgba8;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

mod jpeg;
mod png;
mod ppm;
mod ps;
mod tiff;

pub use crate::atomic::write_atomically;
pub use jpeg::JPEG_QUALITY;
pub use ps::PsPlacement;

/// A rendered image: `width × height` premultiplied RGBA bytes, row 0 at the top.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Image {
    /// Width in pixels.
    pub width: usize,
    /// Height in pixels.
    pub height: usize,
    /// Pixels, row-major from the top row; premultiplied colour.
    pub pixels: Vec<Rgba8>,
}

impl Image {
    /// How far `other` (an image of the same size) is from this one: per pixel the largest
    /// absolute difference of its four channels (levels, 0–255), summarised as the mean
    /// and the 99th percentile of those over all pixels; `(0.0, 0)` for an empty image.
    pub fn difference_mean_p99(&self, other: &Image) -> (f64, u8) {
        let mut d: Vec<u8> = self
            .pixels
            .iter()
            .zip(&other.pixels)
            .map(|(p, q)| (0..4).map(|c| p.0[c].abs_diff(q.0[c])).max().unwrap_or(0))
            .collect();
        if d.is_empty() {
            return (0.0, 0);
        }
        let mean = d.iter().map(|&x| x as f64).sum::<f64>() / d.len() as f64;
        d.sort_unstable();
        (mean, d[d.len() * 99 / 100])
    }

    /// A `width × height` image cleared to transparent black.
    pub fn new(width: usize, height: usize) -> Self {
        Image {
            width,
            height,
            pixels: vec![Rgba8::CLEAR; width * height],
        }
    }
    /// The pixel in column `x` of row `y` (row 0 = top).
    #[inline]
    pub fn get(&self, x: usize, y: usize) -> Rgba8 {
        self.pixels[y * self.width + x]
    }
    /// Sets the pixel in column `x` of row `y` (row 0 = top).
    #[inline]
    pub fn set(&mut self, x: usize, y: usize, c: Rgba8) {
        self.pixels[y * self.width + x] = c;
    }

    /// The premultiplied R, G, B bytes of every pixel with alpha dropped (row 0 first):
    /// the image composited over black, as the original's display showed it.
    pub fn rgb_over_black(&self) -> Vec<u8> {
        let mut out = Vec::with_capacity(self.pixels.len() * 3);
        for p in &self.pixels {
            out.extend_from_slice(&p.0[..3]);
        }
        out
    }
}

/// The file formats `save_image` and `save_slice` can write.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum ImageFormat {
    /// Uncompressed big-endian RGBA TIFF with associated (premultiplied) alpha, byte for byte
    /// as the original wrote it (semantics §9.2). The default.
    Tiff,
    /// The original's colour PostScript: a fixed header, the premultiplied RGB as hex (alpha
    /// dropped, i.e. over black), fitted into a 7.5 × 10 inch area (semantics §9.2).
    Ps,
    /// 8-bit RGBA PNG holding *straight* (un-premultiplied) colour, so that viewers that
    /// composite over their own background show the right colours.
    Png,
    /// Binary PPM (`P6`, maxval 255) of the image composited over black (the premultiplied
    /// RGB, alpha dropped).
    Ppm,
    /// Baseline JPEG (4:4:4, quality [`JPEG_QUALITY`]) of the image composited over black
    /// (the premultiplied RGB, alpha dropped).
    Jpeg,
}

impl ImageFormat {
    /// Every format, in the order the Tcl commands list them.
    pub const ALL: [ImageFormat; 5] = [
        ImageFormat::Tiff,
        ImageFormat::Ps,
        ImageFormat::Png,
        ImageFormat::Ppm,
        ImageFormat::Jpeg,
    ];

    /// The format's short name as the Tcl commands spell it: `tiff`, `ps`, `png`, `ppm` or
    /// `jpeg` (the first two are the original's Save Image type names).
    pub fn name(self) -> &'static str {
        match self {
            ImageFormat::Tiff => "tiff",
            ImageFormat::Ps => "ps",
            ImageFormat::Png => "png",
            ImageFormat::Ppm => "ppm",
            ImageFormat::Jpeg => "jpeg",
        }
    }

    /// The format whose [`name`](ImageFormat::name) is `name` (exact, lower case).
    pub fn from_name(name: &str) -> Option<ImageFormat> {
        ImageFormat::ALL.into_iter().find(|f| f.name() == name)
    }

    /// The format implied by a file name's extension, compared without regard to case:
    /// `.tif`/`.tiff`, `.ps`/`.eps`, `.png`, `.ppm`, `.jpg`/`.jpeg`. `None` for any other
    /// extension or none (callers then use TIFF, the original's default).
    pub fn from_extension(path: &Path) -> Option<ImageFormat> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        match ext.as_str() {
            "tif" | "tiff" => Some(ImageFormat::Tiff),
            "ps" | "eps" => Some(ImageFormat::Ps),
            "png" => Some(ImageFormat::Png),
            "ppm" => Some(ImageFormat::Ppm),
            "jpg" | "jpeg" => Some(ImageFormat::Jpeg),
            _ => None,
        }
    }
}

impl std::fmt::Display for ImageFormat {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Why an image could not be encoded in memory.
#[derive(Debug, thiserror::Error, PartialEq, Eq)]
#[error("{format} encoder: {reason}")]
pub struct EncodeError {
    /// The format being encoded.
    pub format: ImageFormat,
    /// What went wrong.
    pub reason: String,
}

/// Why an image could not be written.
#[derive(Debug, thiserror::Error)]
pub enum ImageError {
    /// The file system refused.
    #[error("cannot write image {path}: {source}")]
    Io {
        /// The file being written.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// The encoder failed (nothing was written).
    #[error("cannot encode image {path}: {source}")]
    Encode {
        /// The file being written.
        path: PathBuf,
        /// What the encoder said.
        source: EncodeError,
    },
}

impl Image {
    /// The image encoded as a whole file in `format`. A zero width or height is refused
    /// for every format (no encoder or viewer handles it).
    pub fn encode(&self, format: ImageFormat) -> Result<Vec<u8>, EncodeError> {
        if self.width == 0 || self.height == 0 {
            return Err(EncodeError {
                format,
                reason: format!("empty image ({} × {})", self.width, self.height),
            });
        }
        match format {
            ImageFormat::Tiff => self.to_tiff_bytes(),
            ImageFormat::Ps => Ok(self.to_ps_bytes()),
            ImageFormat::Png => self.to_png_bytes(),
            ImageFormat::Ppm => Ok(self.to_ppm_bytes()),
            ImageFormat::Jpeg => self.to_jpeg_bytes(),
        }
    }

    /// Writes the image to `path` in `format` (the extension is not consulted). The bytes
    /// are encoded first and then go to a temporary file beside the target, which is
    /// renamed over it, so a failed encode or write never leaves a half-written file.
    pub fn save(&self, path: &Path, format: ImageFormat) -> Result<(), ImageError> {
        let bytes = self.encode(format).map_err(|source| ImageError::Encode {
            path: path.to_path_buf(),
            source,
        })?;
        write_atomically(path, &bytes).map_err(|source| ImageError::Io {
            path: path.to_path_buf(),
            source,
        })
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    #[test]
    fn the_difference_is_the_largest_channel_per_pixel_summarised() {
        let a = Image::new(10, 10);
        let mut b = Image::new(10, 10);
        b.set(0, 0, Rgba8::new(3, 9, 1, 0));
        b.set(1, 0, Rgba8::new(0, 0, 0, 200));
        let (mean, p99) = a.difference_mean_p99(&b);
        assert!((mean - 209.0 / 100.0).abs() < 1e-12, "{mean}");
        // 99 of the 100 sorted differences are ≤ 9: the 99th percentile is the 100th value.
        assert_eq!(p99, 200);
        assert_eq!(
            Image::new(0, 0).difference_mean_p99(&Image::new(0, 0)),
            (0.0, 0)
        );
    }

    /// A 3 × 2 test image with two coloured pixels.
    pub(crate) fn sample() -> Image {
        let mut im = Image::new(3, 2);
        im.set(0, 0, Rgba8::new(10, 20, 30, 40));
        im.set(2, 1, Rgba8::new(100, 50, 0, 200));
        im
    }

    use crate::atomic::tests::names_in;

    #[test]
    fn failed_save_leaves_nothing() {
        let dir = tempfile::tempdir().unwrap();
        let bad = dir.path().join("no/such/dir/x.tiff");
        assert!(sample().save(&bad, ImageFormat::Tiff).is_err());
        let ok = dir.path().join("x.tiff");
        sample().save(&ok, ImageFormat::Tiff).unwrap();
        assert_eq!(names_in(dir.path()).len(), 1, "{:?}", names_in(dir.path()));
    }

    #[test]
    fn failed_encode_leaves_the_old_file() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("x.jpg");
        std::fs::write(&p, b"old").unwrap();
        for f in ImageFormat::ALL {
            let e = Image::new(0, 5).save(&p, f).unwrap_err();
            assert!(matches!(e, ImageError::Encode { .. }), "{e}");
        }
        assert_eq!(std::fs::read(&p).unwrap(), b"old");
        assert_eq!(names_in(dir.path()).len(), 1);
    }

    #[test]
    fn formats_from_extensions_and_names() {
        let f = |s: &str| ImageFormat::from_extension(Path::new(s));
        assert_eq!(f("a.tif"), Some(ImageFormat::Tiff));
        assert_eq!(f("a.TIFF"), Some(ImageFormat::Tiff));
        assert_eq!(f("dir.x/a.ps"), Some(ImageFormat::Ps));
        assert_eq!(f("a.eps"), Some(ImageFormat::Ps));
        assert_eq!(f("a.png"), Some(ImageFormat::Png));
        assert_eq!(f("a.ppm"), Some(ImageFormat::Ppm));
        assert_eq!(f("a.jpg"), Some(ImageFormat::Jpeg));
        assert_eq!(f("a.JPEG"), Some(ImageFormat::Jpeg));
        assert_eq!(f("a.gif"), None);
        assert_eq!(f("dir.png/a"), None);
        assert_eq!(f("a"), None);
        for fmt in ImageFormat::ALL {
            assert_eq!(ImageFormat::from_name(fmt.name()), Some(fmt));
        }
        assert_eq!(ImageFormat::from_name("gif"), None);
        assert_eq!(ImageFormat::from_name("TIFF"), None);
    }

    #[test]
    fn every_format_saves_and_decodes() {
        let dir = tempfile::tempdir().unwrap();
        for f in ImageFormat::ALL {
            let p = dir.path().join(format!("x.{}", f.name()));
            sample().save(&p, f).unwrap();
            let bytes = std::fs::read(&p).unwrap();
            assert_eq!(bytes, sample().encode(f).unwrap(), "{f}");
            if f != ImageFormat::Ps {
                let dec = ::image::load_from_memory(&bytes).unwrap();
                assert_eq!((dec.width(), dec.height()), (3, 2), "{f}");
            }
        }
        assert_eq!(names_in(dir.path()).len(), ImageFormat::ALL.len());
    }

    #[test]
    fn rgb_over_black_drops_alpha() {
        assert_eq!(
            sample().rgb_over_black(),
            vec![10, 20, 30, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 100, 50, 0]
        );
    }
}
