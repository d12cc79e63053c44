//! The original's TIFF writer, byte for byte (semantics §9.2): big-endian, uncompressed,
//! one strip, RGBA with associated (premultiplied) alpha, a fixed 194-byte header.

use super::{EncodeError, Image, ImageFormat};

/// Offset of the pixel data: the 8-byte header, the 13-entry directory (2 + 13·12 + 4
/// bytes), the BitsPerSample table (8 bytes) and two RATIONALs (16 bytes).
pub(super) const TIFF_HEADER_LEN: usize = 194;

impl Image {
    /// The image as the original's TIFF file: a 194-byte header (13 directory entries) and
    /// the premultiplied RGBA bytes, row 0 (top) first.
    ///
    /// The header's fields bound the size: RowsPerStrip is a 16-bit SHORT holding the
    /// height, so the height must be at most 65535, and the strip byte count `4·W·H` is a
    /// 32-bit LONG; larger images are refused rather than written with wrapped fields.
    pub fn to_tiff_bytes(&self) -> Result<Vec<u8>, EncodeError> {
        let strip = (self.width as u64) * (self.height as u64) * 4;
        if self.height > u16::MAX as usize || strip > u32::MAX as u64 {
            return Err(EncodeError {
                format: ImageFormat::Tiff,
                reason: format!(
                    "{} × {} pixels: the original's TIFF layout holds at most 65535 rows and 2³² bytes of pixels",
                    self.width, self.height
                ),
            });
        }
        let (w, h) = (self.width as u32, self.height as u32);
        let mut out = Vec::with_capacity(TIFF_HEADER_LEN + self.pixels.len() * 4);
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
        entry(273, LONG, 1, TIFF_HEADER_LEN as u32);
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
        debug_assert_eq!(out.len(), TIFF_HEADER_LEN);
        for p in &self.pixels {
            out.extend_from_slice(&p.0);
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::super::tests::sample;

    #[test]
    fn tiff_header_is_the_originals() {
        let b = sample().to_tiff_bytes().unwrap();
        assert_eq!(b.len(), 194 + 24);
        assert_eq!(&b[0..10], &[0x4D, 0x4D, 0, 0x2A, 0, 0, 0, 8, 0, 13]);
        // ExtraSamples entry is the last one: tag 338, SHORT, 1, value 1.
        assert_eq!(&b[154..166], &[0x01, 0x52, 0, 3, 0, 0, 0, 1, 0, 1, 0, 0]);
        assert_eq!(&b[194..198], &[10, 20, 30, 40]);
    }

    #[test]
    fn tiff_refuses_sizes_its_fields_cannot_hold() {
        use super::super::Image;
        let e = Image::new(1, 65536).to_tiff_bytes().unwrap_err();
        assert!(e.reason.contains("65535 rows"), "{e}");
        assert_eq!(
            Image::new(1, 65535).to_tiff_bytes().unwrap().len(),
            194 + 4 * 65535
        );
    }

    #[test]
    fn tiff_decodes_with_an_independent_reader() {
        let im = sample();
        let dec = ::image::load_from_memory(&im.to_tiff_bytes().unwrap())
            .unwrap()
            .to_rgba8();
        assert_eq!(dec.dimensions(), (3, 2));
        assert_eq!(dec.get_pixel(0, 0).0, [10, 20, 30, 40]);
        assert_eq!(dec.get_pixel(2, 1).0, [100, 50, 0, 200]);
    }
}
