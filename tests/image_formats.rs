//! Every image format read back by a reader that is not ours: the `image` crate's decoders
//! for TIFF, PNG, PPM and JPEG, the `tiff` crate for the TIFF tags, and for PostScript a
//! check of the header and of the byte count of the `colorimage` data.

use std::path::Path;
use vfleet::color::Rgba8;
use vfleet::image::{Image, ImageError, ImageFormat};

/// A 37 × 23 premultiplied image (851 pixels: not a multiple of the 12 pixels of a
/// PostScript hex line) with every alpha level from 0 to 255 and colour ≤ alpha.
fn picture() -> Image {
    let (w, h) = (37, 23);
    let mut im = Image::new(w, h);
    for y in 0..h {
        for x in 0..w {
            let a = ((x * 7 + y * 11) % 256) as u32;
            let c = |m: u32| (a * ((x as u32 * m + y as u32 * 3) % 256) / 255) as u8;
            im.set(x, y, Rgba8::new(c(5), c(9), c(13), a as u8));
        }
    }
    im
}

fn premultiplied_rgb(im: &Image) -> Vec<u8> {
    im.pixels
        .iter()
        .flat_map(|p| [p.r(), p.g(), p.b()])
        .collect()
}

fn premultiplied_rgba(im: &Image) -> Vec<u8> {
    im.pixels.iter().flat_map(|p| p.0).collect()
}

fn saved(dir: &Path, im: &Image, format: ImageFormat) -> Vec<u8> {
    let p = dir.join(format!("x.{}", format.name()));
    im.save(&p, format).unwrap();
    std::fs::read(p).unwrap()
}

#[test]
fn tiff_reads_back_as_premultiplied_rgba_with_associated_alpha() {
    let dir = tempfile::tempdir().unwrap();
    let im = picture();
    let bytes = saved(dir.path(), &im, ImageFormat::Tiff);
    assert_eq!(bytes.len(), 194 + 4 * 37 * 23);
    let dec = image::load_from_memory_with_format(&bytes, image::ImageFormat::Tiff)
        .unwrap()
        .to_rgba8();
    assert_eq!(dec.dimensions(), (37, 23));
    assert_eq!(dec.into_raw(), premultiplied_rgba(&im));

    use tiff::tags::Tag;
    let mut d = tiff::decoder::Decoder::new(std::io::Cursor::new(&bytes)).unwrap();
    assert_eq!(d.dimensions().unwrap(), (37, 23));
    assert_eq!(
        d.get_tag_u32(Tag::ExtraSamples).unwrap(),
        1,
        "associated alpha"
    );
    assert_eq!(d.get_tag_u32(Tag::PhotometricInterpretation).unwrap(), 2);
    assert_eq!(d.get_tag_u32(Tag::RowsPerStrip).unwrap(), 23);
    assert_eq!(d.get_tag_u32(Tag::StripOffsets).unwrap(), 194);
    match d.read_image().unwrap() {
        tiff::decoder::DecodingResult::U8(px) => assert_eq!(px, premultiplied_rgba(&im)),
        _ => panic!("not 8-bit"),
    }
}

#[test]
fn png_reads_back_as_straight_colour() {
    let dir = tempfile::tempdir().unwrap();
    let im = picture();
    let bytes = saved(dir.path(), &im, ImageFormat::Png);
    let dec = image::load_from_memory_with_format(&bytes, image::ImageFormat::Png).unwrap();
    assert_eq!(dec.color(), image::ColorType::Rgba8);
    let dec = dec.to_rgba8();
    assert_eq!(dec.dimensions(), (37, 23));
    for (p, q) in im.pixels.iter().zip(dec.pixels()) {
        let [r, g, b, a] = q.0;
        assert_eq!(a, p.a());
        if a == 0 {
            assert_eq!([r, g, b], [0, 0, 0]);
            continue;
        }
        // Multiplying the straight colour by alpha again gives back the exact bytes.
        let pre = |c: u8| ((c as u32 * a as u32 + 127) / 255) as u8;
        assert_eq!(
            [pre(r), pre(g), pre(b)],
            [p.r(), p.g(), p.b()],
            "{p:?} {q:?}"
        );
    }
}

#[test]
fn ppm_reads_back_as_the_image_over_black() {
    let dir = tempfile::tempdir().unwrap();
    let im = picture();
    let bytes = saved(dir.path(), &im, ImageFormat::Ppm);
    assert!(bytes.starts_with(b"P6\n37 23\n255\n"));
    let dec = image::load_from_memory_with_format(&bytes, image::ImageFormat::Pnm)
        .unwrap()
        .to_rgb8();
    assert_eq!(dec.dimensions(), (37, 23));
    assert_eq!(dec.into_raw(), premultiplied_rgb(&im));
}

#[test]
fn jpeg_reads_back_close_to_the_image_over_black() {
    let dir = tempfile::tempdir().unwrap();
    let im = picture();
    let bytes = saved(dir.path(), &im, ImageFormat::Jpeg);
    assert!(bytes.starts_with(&[0xFF, 0xD8]));
    let dec = image::load_from_memory_with_format(&bytes, image::ImageFormat::Jpeg).unwrap();
    assert_eq!(dec.color(), image::ColorType::Rgb8);
    let dec = dec.to_rgb8();
    assert_eq!(dec.dimensions(), (37, 23));
    let want = premultiplied_rgb(&im);
    let err: u64 = dec
        .into_raw()
        .iter()
        .zip(&want)
        .map(|(&a, &b)| a.abs_diff(b) as u64)
        .sum();
    let mean = err as f64 / want.len() as f64;
    assert!(mean < 4.0, "mean error {mean}");
}

#[test]
fn postscript_header_and_colorimage_data() {
    let dir = tempfile::tempdir().unwrap();
    let im = picture();
    let bytes = saved(dir.path(), &im, ImageFormat::Ps);
    let text = String::from_utf8(bytes).unwrap();
    let lines: Vec<&str> = text.split_inclusive('\n').collect();
    // 37·10 > 7.5·23: 540 wide from x = 36; height 540·23/37 = 335.67 → 335,
    // y = 396 − 167.84 = 228.16 → 228.
    let header = [
        "%!PS-Adobe-1.0 \n",
        "%%Creator: VFleet \n",
        "%%BoundingBox 0. 0. 432. 576. \n",
        "%%EndComments \n",
        "save gsave \n",
        "/str 111 string def \n",
        "36 228 translate \n",
        "540 335 scale \n",
        "37 23 8 [37 0 0 -23 0 23 ] \n",
        "{currentfile str readhexstring pop} false 3 colorimage \n",
    ];
    assert_eq!(&lines[..10], &header);
    // The data: lines of 72 lowercase hex digits, the last one short and followed
    // directly by the trailer.
    let body = &text[header.concat().len()..];
    let (hex, trailer) = body.split_at(body.find('g').unwrap());
    assert_eq!(trailer, "grestore restore showpage\n");
    let rows: Vec<&str> = hex.split('\n').collect();
    assert_eq!(rows.len(), 851 / 12 + 1);
    assert!(rows[..rows.len() - 1].iter().all(|r| r.len() == 72));
    assert_eq!(rows.last().unwrap().len(), 6 * (851 % 12));
    let digits: String = rows.concat();
    assert_eq!(
        digits.len(),
        2 * 3 * 37 * 23,
        "hex digits of the image operator"
    );
    assert!(digits
        .bytes()
        .all(|c| c.is_ascii_digit() || (b'a'..=b'f').contains(&c)));
    let data: Vec<u8> = (0..digits.len() / 2)
        .map(|i| u8::from_str_radix(&digits[2 * i..2 * i + 2], 16).unwrap())
        .collect();
    assert_eq!(data, premultiplied_rgb(&im));
}

#[test]
fn names_and_extensions_cover_every_format() {
    for f in ImageFormat::ALL {
        assert_eq!(ImageFormat::from_name(f.name()), Some(f));
        assert_eq!(
            ImageFormat::from_extension(Path::new(&format!("a/b.{}", f.name()))),
            Some(f)
        );
    }
    let ext = |s: &str| ImageFormat::from_extension(Path::new(s));
    assert_eq!(ext("x.TIF"), Some(ImageFormat::Tiff));
    assert_eq!(ext("x.Eps"), Some(ImageFormat::Ps));
    assert_eq!(ext("x.jpg"), Some(ImageFormat::Jpeg));
    assert_eq!(ext("x.rgb"), None);
}

#[test]
fn a_bad_path_is_an_error_naming_the_file_and_leaves_nothing() {
    let dir = tempfile::tempdir().unwrap();
    for f in ImageFormat::ALL {
        let p = dir.path().join("missing").join(format!("x.{}", f.name()));
        let e = picture().save(&p, f).unwrap_err();
        assert!(matches!(e, ImageError::Io { .. }));
        assert!(e.to_string().contains(&p.display().to_string()), "{e}");
    }
    // The target is a directory: the temporary file is written, the rename fails.
    let sub = dir.path().join("sub.png");
    std::fs::create_dir(&sub).unwrap();
    assert!(picture().save(&sub, ImageFormat::Png).is_err());
    let names: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names, vec![std::ffi::OsString::from("sub.png")]);
    assert_eq!(std::fs::read_dir(&sub).unwrap().count(), 0);
}
