//! Helpers shared by the end-to-end tests: running the `vfleet` binary and comparing
//! images with the original's reference renders.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The `vfleet` binary under test.
pub fn vfleet_bin() -> PathBuf {
    PathBuf::from(env!("CARGO_BIN_EXE_vfleet"))
}

/// Runs `vfleet ARGS` in `dir` and returns its output.
pub fn run_vfleet(dir: &Path, args: &[&str]) -> Output {
    Command::new(vfleet_bin())
        .args(args)
        .current_dir(dir)
        .output()
        .expect("cannot run vfleet")
}

/// Writes `script` to `dir/name` and runs it with `vfleet -q`.
pub fn run_script(dir: &Path, name: &str, script: &str) -> Output {
    std::fs::write(dir.join(name), script).unwrap();
    run_vfleet(dir, &["-q", name])
}

/// Statistics of an image comparison.
#[derive(Debug)]
pub struct Match {
    /// Pixels compared.
    pub total: usize,
    /// Pixels whose every channel is within the tolerance.
    pub within: usize,
    /// The largest channel difference seen.
    pub max_diff: u8,
}

impl Match {
    /// Fraction of pixels within the tolerance.
    pub fn fraction(&self) -> f64 {
        self.within as f64 / self.total as f64
    }
}

/// Compares RGBA bytes `got` (premultiplied, row 0 top) with a reference pair of PNGs
/// (`<name>.png` RGB, `<name>_alpha.png` alpha) within `tol` levels per channel.
pub fn compare_with_reference(
    got: &[u8],
    width: u32,
    height: u32,
    rgb: &Path,
    alpha: &Path,
    tol: u8,
) -> Match {
    let rgb = image::open(rgb).expect("reference rgb").to_rgb8();
    let alpha = image::open(alpha).expect("reference alpha").to_luma8();
    assert_eq!(rgb.dimensions(), (width, height));
    assert_eq!(alpha.dimensions(), (width, height));
    let mut within = 0;
    let mut max_diff = 0u8;
    for y in 0..height {
        for x in 0..width {
            let i = ((y * width + x) * 4) as usize;
            let want = [
                rgb.get_pixel(x, y).0[0],
                rgb.get_pixel(x, y).0[1],
                rgb.get_pixel(x, y).0[2],
                alpha.get_pixel(x, y).0[0],
            ];
            let d = (0..4).map(|c| got[i + c].abs_diff(want[c])).max().unwrap();
            max_diff = max_diff.max(d);
            if d <= tol {
                within += 1;
            }
        }
    }
    Match {
        total: (width * height) as usize,
        within,
        max_diff,
    }
}

/// Decodes an image file into RGBA bytes (TIFF keeps the premultiplied bytes as stored).
pub fn read_rgba(path: &Path) -> (Vec<u8>, u32, u32) {
    let img = image::open(path)
        .unwrap_or_else(|e| panic!("cannot decode {}: {e}", path.display()))
        .to_rgba8();
    let (w, h) = img.dimensions();
    (img.into_raw(), w, h)
}
