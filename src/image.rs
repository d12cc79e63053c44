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
        Image { width, height, pixels: vec![Rgba8::CLEAR; width * height] }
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
