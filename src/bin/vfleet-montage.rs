//! `vfleet-montage`: turns a sequence of rendered frames (the TIFF files `save_image`
//! writes, such as `scripts/demo.sh`'s `out/demo/rotate*.tiff`) into pictures a person can
//! open anywhere: a looping animated PNG (APNG) of every frame, and a contact sheet PNG
//! with the frames in a grid.
//!
//! Frames are composited over black, as the original's display showed them: a TIFF frame
//! holds premultiplied colour (associated alpha), so its colour bytes are that picture
//! already; any other format (a PNG) holds straight colour, which is multiplied by its
//! alpha. Both outputs are opaque RGB and are written atomically.

use anyhow::{bail, Context};
use clap::Parser;
use image::{imageops::FilterType, RgbImage};
use std::path::{Path, PathBuf};

/// Widest and tallest contact sheet, in pixels: frames are skipped (every k-th kept) to
/// stay within it.
const SHEET_MAX: u32 = 2000;

/// Gap around and between the contact sheet's thumbnails, in pixels.
const GAP: u32 = 4;

/// Colour of the gaps: a dark grey, so that frames over black keep their edges.
const GAP_GREY: u8 = 48;

/// Makes an animated PNG and a contact sheet of rendered frames (composited over black).
#[derive(Parser, Debug)]
#[command(name = "vfleet-montage", version)]
struct Args {
    /// Write the frames as a looping animated PNG (APNG) here.
    #[arg(long, value_name = "PNG")]
    animation: Option<PathBuf>,
    /// Write a contact sheet PNG (the frames in a grid) here.
    #[arg(long, value_name = "PNG")]
    sheet: Option<PathBuf>,
    /// Frames per second of the animation (1 … 100).
    #[arg(long, default_value_t = 12, value_parser = clap::value_parser!(u16).range(1..=100))]
    fps: u16,
    /// Longest edge of a thumbnail on the contact sheet, in pixels (16 … 1000; frames are
    /// never enlarged).
    #[arg(long, default_value_t = 160, value_parser = clap::value_parser!(u32).range(16..=1000))]
    thumb: u32,
    /// The frames, in order (TIFF with premultiplied alpha as `save_image` writes, or PNG);
    /// all of one size.
    #[arg(required = true, value_name = "FRAME")]
    frames: Vec<PathBuf>,
}

fn main() {
    let args = Args::parse();
    if let Err(e) = run(&args) {
        eprintln!("vfleet-montage: {e:#}");
        std::process::exit(1);
    }
}

fn run(a: &Args) -> anyhow::Result<()> {
    if a.animation.is_none() && a.sheet.is_none() {
        bail!("nothing to write: give --animation PNG, --sheet PNG or both");
    }
    let mut frames: Vec<RgbImage> = Vec::with_capacity(a.frames.len());
    for p in &a.frames {
        let f = read_frame(p)?;
        if let Some(first) = frames.first() {
            if f.dimensions() != first.dimensions() {
                bail!(
                    "{}: {}×{} pixels, but the first frame {} is {}×{}",
                    p.display(),
                    f.width(),
                    f.height(),
                    a.frames[0].display(),
                    first.width(),
                    first.height()
                );
            }
        }
        frames.push(f);
    }
    if let Some(out) = &a.animation {
        let bytes = apng(&frames, a.fps).context("encoding the animated PNG")?;
        write(out, &bytes)?;
        println!(
            "animation: {} ({} frames, {} frames/s, looping)",
            out.display(),
            frames.len(),
            a.fps
        );
    }
    if let Some(out) = &a.sheet {
        let (sheet, every) = contact_sheet(&frames, a.thumb);
        let mut bytes = Vec::new();
        sheet
            .write_to(
                &mut std::io::Cursor::new(&mut bytes),
                image::ImageFormat::Png,
            )
            .context("encoding the contact sheet")?;
        write(out, &bytes)?;
        let which = if every == 1 {
            "every frame".to_string()
        } else {
            format!("one frame in {every}")
        };
        println!(
            "contact sheet: {} ({}×{}, {which})",
            out.display(),
            sheet.width(),
            sheet.height()
        );
    }
    Ok(())
}

/// The frame at `path` composited over black.
fn read_frame(path: &Path) -> anyhow::Result<RgbImage> {
    let reader = image::ImageReader::open(path)
        .and_then(|r| r.with_guessed_format())
        .with_context(|| format!("cannot read frame {}", path.display()))?;
    let premultiplied = reader.format() == Some(image::ImageFormat::Tiff);
    let rgba = reader
        .decode()
        .with_context(|| format!("cannot read frame {}", path.display()))?
        .to_rgba8();
    let (w, h) = rgba.dimensions();
    let mut rgb = Vec::with_capacity(w as usize * h as usize * 3);
    for p in rgba.pixels() {
        let [r, g, b, a] = p.0;
        if premultiplied {
            rgb.extend_from_slice(&[r, g, b]);
        } else {
            let over = |c: u8| ((c as u32 * a as u32 + 127) / 255) as u8;
            rgb.extend_from_slice(&[over(r), over(g), over(b)]);
        }
    }
    Ok(RgbImage::from_raw(w, h, rgb).expect("w·h·3 bytes"))
}

/// `frames` as a looping APNG, each shown for 1/`fps` s.
fn apng(frames: &[RgbImage], fps: u16) -> Result<Vec<u8>, png::EncodingError> {
    let (w, h) = frames[0].dimensions();
    let mut bytes = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut bytes, w, h);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        enc.set_animated(frames.len() as u32, 0)?;
        enc.set_frame_delay(1, fps)?;
        let mut writer = enc.write_header()?;
        for f in frames {
            writer.write_image_data(f.as_raw())?;
        }
        writer.finish()?;
    }
    Ok(bytes)
}

/// The contact sheet of `frames`, thumbnails at most `thumb` pixels on their longest edge,
/// and the step k of the frames it shows (every k-th, so that it fits in [`SHEET_MAX`]).
fn contact_sheet(frames: &[RgbImage], thumb: u32) -> (RgbImage, usize) {
    let (w, h) = frames[0].dimensions();
    let edge = w.max(h);
    let thumb = thumb.min(edge).min(SHEET_MAX - 2 * GAP);
    let tw = (w as u64 * thumb as u64 / edge as u64).max(1) as u32;
    let th = (h as u64 * thumb as u64 / edge as u64).max(1) as u32;
    let max_cols = ((SHEET_MAX - GAP) / (tw + GAP)).max(1) as usize;
    let max_rows = ((SHEET_MAX - GAP) / (th + GAP)).max(1) as usize;
    let every = frames.len().div_ceil(max_cols * max_rows);
    let shown: Vec<&RgbImage> = frames.iter().step_by(every).collect();
    let n = shown.len();
    // Near square, but no wider than allowed and no taller than needed.
    let mut cols = ((n as f64).sqrt().ceil() as usize).clamp(1, max_cols);
    while n.div_ceil(cols) > max_rows {
        cols += 1;
    }
    let rows = n.div_ceil(cols);
    let sw = cols as u32 * (tw + GAP) + GAP;
    let sh = rows as u32 * (th + GAP) + GAP;
    let mut sheet = RgbImage::from_pixel(sw, sh, image::Rgb([GAP_GREY; 3]));
    for (i, f) in shown.into_iter().enumerate() {
        let small = if (tw, th) == (w, h) {
            f.clone()
        } else {
            image::imageops::resize(f, tw, th, FilterType::Triangle)
        };
        let x = GAP + (i % cols) as u32 * (tw + GAP);
        let y = GAP + (i / cols) as u32 * (th + GAP);
        image::imageops::replace(&mut sheet, &small, x as i64, y as i64);
    }
    (sheet, every)
}

/// Writes `bytes` to `path` atomically, naming the file in any error.
fn write(path: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    vfleet::atomic::write_atomically(path, bytes)
        .with_context(|| format!("cannot write {}", path.display()))
}
