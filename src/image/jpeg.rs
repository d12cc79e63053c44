//! JPEG output through the `image` crate's baseline encoder (4:4:4, no subsampling).
//!
//! JPEG has no alpha channel; the encoded colour is the premultiplied RGB, i.e. the image
//! composited over black (what the original's display showed). Not in the original (an
//! extension).

use super::{EncodeError, Image, ImageFormat};

/// The JPEG quality (1–100) `save_image` and `save_slice` use: a high setting, so that the
/// decoded colours stay within a few levels of the image over black.
pub const JPEG_QUALITY: u8 = 95;

/// The largest width or height a baseline JPEG frame header can hold.
const JPEG_MAX_SIDE: usize = 65535;

impl Image {
    /// The image encoded as a JPEG file of its premultiplied RGB (over black), quality
    /// [`JPEG_QUALITY`]. Sides beyond 65535 pixels are refused (the format's limit).
    pub fn to_jpeg_bytes(&self) -> Result<Vec<u8>, EncodeError> {
        use ::image::ImageEncoder;
        let fail = |reason: String| EncodeError {
            format: ImageFormat::Jpeg,
            reason,
        };
        if self.width > JPEG_MAX_SIDE || self.height > JPEG_MAX_SIDE {
            return Err(fail(format!(
                "{} × {} pixels: JPEG sides must be at most {JPEG_MAX_SIDE}",
                self.width, self.height
            )));
        }
        let mut buf = Vec::new();
        ::image::codecs::jpeg::JpegEncoder::new_with_quality(&mut buf, JPEG_QUALITY)
            .write_image(
                &self.rgb_over_black(),
                self.width as u32,
                self.height as u32,
                ::image::ExtendedColorType::Rgb8,
            )
            .map_err(|e| fail(e.to_string()))?;
        Ok(buf)
    }
}

#[cfg(test)]
mod tests {
    use super::super::Image;
    use crate::color::Rgba8;

    #[test]
    fn jpeg_decodes_close_to_the_colours_over_black() {
        // Flat 8×8 blocks, so the lossy encoder has nothing to smear.
        let mut im = Image::new(16, 8);
        for y in 0..8 {
            for x in 0..16 {
                let c = if x < 8 {
                    Rgba8::new(200, 100, 50, 255)
                } else {
                    Rgba8::new(60, 30, 90, 128)
                };
                im.set(x, y, c);
            }
        }
        let dec = ::image::load_from_memory(&im.to_jpeg_bytes().unwrap())
            .unwrap()
            .to_rgb8();
        assert_eq!(dec.dimensions(), (16, 8));
        let close = |a: [u8; 3], b: [u8; 3]| a.iter().zip(b).all(|(x, y)| x.abs_diff(y) <= 4);
        assert!(
            close(dec.get_pixel(3, 3).0, [200, 100, 50]),
            "{:?}",
            dec.get_pixel(3, 3)
        );
        assert!(
            close(dec.get_pixel(12, 4).0, [60, 30, 90]),
            "{:?}",
            dec.get_pixel(12, 4)
        );
    }
}
