//! PNG output: 8-bit RGBA with *straight* (un-premultiplied) colour.
//!
//! PNG's alpha is defined as unassociated, so the premultiplied pixels are divided by
//! their alpha; viewers then composite over their own background correctly. Fully
//! transparent pixels become `(0, 0, 0, 0)`. Not in the original (an extension).

use super::{EncodeError, Image, ImageFormat};

impl Image {
    /// Straight (un-premultiplied) RGBA bytes, row 0 first: each colour byte `c` becomes
    /// `round(255·c / a)` clamped to 255; fully transparent pixels become (0, 0, 0, 0).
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

    /// The image encoded as a PNG file (straight RGBA, 8 bits per channel).
    pub fn to_png_bytes(&self) -> Result<Vec<u8>, EncodeError> {
        use ::image::ImageEncoder;
        let mut buf = Vec::new();
        ::image::codecs::png::PngEncoder::new(&mut buf)
            .write_image(
                &self.straight_rgba(),
                self.width as u32,
                self.height as u32,
                ::image::ExtendedColorType::Rgba8,
            )
            .map_err(|e| EncodeError {
                format: ImageFormat::Png,
                reason: e.to_string(),
            })?;
        Ok(buf)
    }
}

#[cfg(test)]
mod tests {
    use super::super::tests::sample;

    #[test]
    fn png_holds_straight_colour() {
        let dec = ::image::load_from_memory(&sample().to_png_bytes().unwrap())
            .unwrap()
            .to_rgba8();
        assert_eq!(dec.dimensions(), (3, 2));
        assert_eq!(dec.get_pixel(0, 0).0, [64, 128, 191, 40]);
        assert_eq!(dec.get_pixel(2, 1).0, [128, 64, 0, 200]);
        assert_eq!(dec.get_pixel(1, 0).0, [0, 0, 0, 0]);
    }
}
