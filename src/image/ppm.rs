//! PPM output: binary `P6` with maxval 255.
//!
//! PPM has no alpha channel; the file holds the premultiplied RGB bytes unchanged, which is
//! the image composited over black (what the original's display showed). Not in the
//! original (an extension).

use super::Image;

impl Image {
    /// The image as a binary PPM: the header `P6\n<W> <H>\n255\n` and then the
    /// premultiplied R, G, B bytes (alpha dropped), row 0 (top) first.
    pub fn to_ppm_bytes(&self) -> Vec<u8> {
        let mut out = format!("P6\n{} {}\n255\n", self.width, self.height).into_bytes();
        out.extend_from_slice(&self.rgb_over_black());
        out
    }
}

#[cfg(test)]
mod tests {
    use super::super::tests::sample;

    #[test]
    fn ppm_is_p6_over_black() {
        let b = sample().to_ppm_bytes();
        assert!(b.starts_with(b"P6\n3 2\n255\n"));
        assert_eq!(b.len(), 11 + 18);
        let dec = ::image::load_from_memory(&b).unwrap().to_rgb8();
        assert_eq!(dec.dimensions(), (3, 2));
        assert_eq!(dec.get_pixel(0, 0).0, [10, 20, 30]);
        assert_eq!(dec.get_pixel(2, 1).0, [100, 50, 0]);
        assert_eq!(dec.get_pixel(1, 1).0, [0, 0, 0]);
    }
}
