//! Images: premultiplied RGBA pixels, row 0 at the top, x fastest, and their file formats.

use crate::color::Rgba8;
use serde::{Deserialize, Serialize};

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
}

/// The file formats `save_image` can write.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum ImageFormat {
    /// Uncompressed big-endian RGBA TIFF with associated (premultiplied) alpha, byte for byte
    /// as the original wrote it (semantics §9.2).
    Tiff,
    /// 8-bit RGBA PNG holding *straight* (un-premultiplied) colour, so that viewers that
    /// composite over their own background show the right colours.
    Png,
}

impl ImageFormat {
    /// The format implied by a file name's extension (`.tif`/`.tiff`, `.png`), if any.
    pub fn from_path(path: &std::path::Path) -> Option<ImageFormat> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        match ext.as_str() {
            "tif" | "tiff" => Some(ImageFormat::Tiff),
            "png" => Some(ImageFormat::Png),
            _ => None,
        }
    }
}

/// Why an image could not be written.
#[derive(Debug, thiserror::Error)]
pub enum ImageError {
    /// The file system refused.
    #[error("cannot write image {path}: {source}")]
    Io {
        /// The file being written.
        path: std::path::PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// The encoder failed.
    #[error("cannot encode image {path}: {reason}")]
    Encode {
        /// The file being written.
        path: std::path::PathBuf,
        /// What the encoder said.
        reason: String,
    },
}

impl Image {
    /// The image as the original's TIFF file: a 194-byte header (13 directory entries) and
    /// the RGBA bytes, row 0 first.
    pub fn to_tiff_bytes(&self) -> Vec<u8> {
        let (w, h) = (self.width as u32, self.height as u32);
        let mut out = Vec::with_capacity(194 + self.pixels.len() * 4);
        out.extend_from_slice(&[0x4D, 0x4D, 0x00, 0x2A, 0, 0, 0, 8]);
        out.extend_from_slice(&13u16.to_be_bytes());
        const SHORT: u16 = 3;
        const LONG: u16 = 4;
        const RATIONAL: u16 = 5;
        let mut entry = |tag: u16, typ: u16, count: u32, value: u32| {
            out.extend_from_slice(&tag.to_be_bytes());
            out.extend_from_slice(&typ.to_be_bytes());
            out.extend_from_slice(&count.to_be_bytes());
            if typ == SHORT && count == 1 {
                out.extend_from_slice(&(value as u16).to_be_bytes());
                out.extend_from_slice(&[0, 0]);
            } else {
                out.extend_from_slice(&value.to_be_bytes());
            }
        };
        entry(256, LONG, 1, w);
        entry(257, LONG, 1, h);
        entry(258, SHORT, 4, 170);
        entry(259, SHORT, 1, 1);
        entry(262, SHORT, 1, 2);
        entry(273, LONG, 1, 194);
        entry(277, SHORT, 1, 4);
        entry(278, SHORT, 1, h);
        entry(279, LONG, 1, 4 * w * h);
        entry(282, RATIONAL, 1, 178);
        entry(283, RATIONAL, 1, 186);
        entry(296, SHORT, 1, 1);
        entry(338, SHORT, 1, 1);
        out.extend_from_slice(&[0, 0, 0, 0]);
        for _ in 0..4 {
            out.extend_from_slice(&8u16.to_be_bytes());
        }
        for _ in 0..2 {
            out.extend_from_slice(&1u32.to_be_bytes());
            out.extend_from_slice(&1u32.to_be_bytes());
        }
        debug_assert_eq!(out.len(), 194);
        for p in &self.pixels {
            out.extend_from_slice(&p.0);
        }
        out
    }

    /// Straight (un-premultiplied) RGBA bytes: colour divided by alpha, rounded and
    /// clamped; fully transparent pixels become (0, 0, 0, 0).
    pub fn straight_rgba(&self) -> Vec<u8> {
        let mut out = Vec::with_capacity(self.pixels.len() * 4);
        for p in &self.pixels {
            let [r, g, b, a] = p.0;
            if a == 0 {
                out.extend_from_slice(&[0, 0, 0, 0]);
            } else {
                let un = |c: u8| ((c as u32 * 255 + a as u32 / 2) / a as u32).min(255) as u8;
                out.extend_from_slice(&[un(r), un(g), un(b), a]);
            }
        }
        out
    }

    /// The image encoded as a PNG file (straight RGBA).
    pub fn to_png_bytes(&self) -> Result<Vec<u8>, String> {
        use ::image::ImageEncoder;
        let mut buf = Vec::new();
        ::image::codecs::png::PngEncoder::new(&mut buf)
            .write_image(
                &self.straight_rgba(),
                self.width as u32,
                self.height as u32,
                ::image::ExtendedColorType::Rgba8,
            )
            .map_err(|e| e.to_string())?;
        Ok(buf)
    }

    /// Writes the image to `path` in `format`. The bytes go to a temporary file beside the
    /// target, which is then renamed over it, so a failed write never leaves a half-written
    /// file.
    pub fn save(&self, path: &std::path::Path, format: ImageFormat) -> Result<(), ImageError> {
        let bytes = match format {
            ImageFormat::Tiff => self.to_tiff_bytes(),
            ImageFormat::Png => self.to_png_bytes().map_err(|reason| ImageError::Encode {
                path: path.to_path_buf(),
                reason,
            })?,
        };
        write_atomically(path, &bytes).map_err(|source| ImageError::Io {
            path: path.to_path_buf(),
            source,
        })
    }
}

/// Writes `bytes` to `path` through a temporary file in the same directory and a rename.
pub fn write_atomically(path: &std::path::Path, bytes: &[u8]) -> std::io::Result<()> {
    use std::io::Write;
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => std::path::PathBuf::from("."),
    };
    let name = path
        .file_name()
        .ok_or_else(|| std::io::Error::other("not a file name"))?;
    let tmp = dir.join(format!(
        ".{}.tmp{}",
        name.to_string_lossy(),
        std::process::id()
    ));
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Image {
        let mut im = Image::new(3, 2);
        im.set(0, 0, Rgba8::new(10, 20, 30, 40));
        im.set(2, 1, Rgba8::new(100, 50, 0, 200));
        im
    }

    #[test]
    fn tiff_header_is_the_originals() {
        let b = sample().to_tiff_bytes();
        assert_eq!(b.len(), 194 + 24);
        assert_eq!(&b[0..10], &[0x4D, 0x4D, 0, 0x2A, 0, 0, 0, 8, 0, 13]);
        // ExtraSamples entry is the last one: tag 338, SHORT, 1, value 1.
        assert_eq!(&b[154..166], &[0x01, 0x52, 0, 3, 0, 0, 0, 1, 0, 1, 0, 0]);
        assert_eq!(&b[194..198], &[10, 20, 30, 40]);
    }

    #[test]
    fn tiff_decodes_with_an_independent_reader() {
        let im = sample();
        let dec = ::image::load_from_memory(&im.to_tiff_bytes())
            .unwrap()
            .to_rgba8();
        assert_eq!(dec.dimensions(), (3, 2));
        assert_eq!(dec.get_pixel(0, 0).0, [10, 20, 30, 40]);
        assert_eq!(dec.get_pixel(2, 1).0, [100, 50, 0, 200]);
    }

    #[test]
    fn png_holds_straight_colour() {
        let dec = ::image::load_from_memory(&sample().to_png_bytes().unwrap())
            .unwrap()
            .to_rgba8();
        assert_eq!(dec.get_pixel(2, 1).0, [128, 64, 0, 200]);
        assert_eq!(dec.get_pixel(1, 0).0, [0, 0, 0, 0]);
    }

    #[test]
    fn failed_save_leaves_nothing() {
        let dir = tempfile::tempdir().unwrap();
        let bad = dir.path().join("no/such/dir/x.tiff");
        assert!(sample().save(&bad, ImageFormat::Tiff).is_err());
        let ok = dir.path().join("x.tiff");
        sample().save(&ok, ImageFormat::Tiff).unwrap();
        let names: Vec<_> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names.len(), 1, "{names:?}");
    }
}
