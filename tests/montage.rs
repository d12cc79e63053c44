//! `vfleet-montage` (issue 17 item 10): the frames `save_image` writes become a looping
//! animated PNG and a contact sheet PNG, composited over black; bad input gives a clear
//! error naming the file, and nothing is written.

use std::path::{Path, PathBuf};
use std::process::Command;
use vfleet::color::Rgba8;
use vfleet::image::{Image, ImageFormat};

const BIN: &str = env!("CARGO_BIN_EXE_vfleet-montage");

/// Frame `i` of `n`: 40 × 30, the left half opaque in a colour of its own, the right half
/// half-transparent (premultiplied: the colour bytes are already halved).
fn frame(i: usize) -> Image {
    let mut im = Image::new(40, 30);
    let c = (20 + 40 * i) as u8;
    for y in 0..30 {
        for x in 0..40 {
            let p = if x < 20 {
                Rgba8([c, 255 - c, 100, 255])
            } else {
                Rgba8([c / 2, (255 - c) / 2, 50, 128])
            };
            im.set(x, y, p);
        }
    }
    im
}

fn write_frames(dir: &Path, n: usize) -> Vec<PathBuf> {
    (0..n)
        .map(|i| {
            let p = dir.join(format!("rotate{i:03}.tiff"));
            frame(i).save(&p, ImageFormat::Tiff).unwrap();
            p
        })
        .collect()
}

fn run(args: &[&std::ffi::OsStr]) -> (i32, String, String) {
    let out = Command::new(BIN).args(args).output().expect("run");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn args<'a>(
    anim: &'a Path,
    sheet: &'a Path,
    extra: &'a [&'a str],
    frames: &'a [PathBuf],
) -> Vec<&'a std::ffi::OsStr> {
    let mut v: Vec<&std::ffi::OsStr> = vec![
        "--animation".as_ref(),
        anim.as_os_str(),
        "--sheet".as_ref(),
        sheet.as_os_str(),
    ];
    v.extend(extra.iter().map(|s| std::ffi::OsStr::new(*s)));
    v.extend(frames.iter().map(|p| p.as_os_str()));
    v
}

fn near(a: [u8; 3], b: [u8; 3]) -> bool {
    a.iter().zip(b).all(|(x, y)| x.abs_diff(y) <= 1)
}

#[test]
fn frames_become_a_looping_apng_and_a_contact_sheet() {
    let dir = tempfile::tempdir().unwrap();
    let n = 5;
    let frames = write_frames(dir.path(), n);
    let anim = dir.path().join("rotate.png");
    let sheet = dir.path().join("rotate_sheet.png");
    let (code, out, err) = run(&args(&anim, &sheet, &["--thumb", "20"], &frames));
    assert_eq!(code, 0, "{err}");
    assert!(out.contains(&anim.display().to_string()), "{out}");
    assert!(out.contains(&sheet.display().to_string()), "{out}");

    // The animation: n frames of 40 × 30 RGB, looping forever, 1/12 s each.
    let dec = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(&anim).unwrap()));
    let mut r = dec.read_info().unwrap();
    let actl = *r.info().animation_control().expect("an animated PNG");
    assert_eq!(actl.num_frames, n as u32);
    assert_eq!(actl.num_plays, 0, "loops forever");
    assert_eq!((r.info().width, r.info().height), (40, 30));
    let mut buf = vec![0; r.output_buffer_size().unwrap()];
    for i in 0..n {
        let info = r.next_frame(&mut buf).unwrap();
        assert_eq!(info.color_type, png::ColorType::Rgb);
        let fc = r.info().frame_control().unwrap();
        assert_eq!((fc.delay_num, fc.delay_den), (1, 12));
        assert_eq!((fc.width, fc.height), (40, 30));
        // Over black: the premultiplied colour bytes, opaque or not.
        let c = (20 + 40 * i) as u8;
        let px = |x: usize, y: usize| {
            let o = (y * 40 + x) * 3;
            [buf[o], buf[o + 1], buf[o + 2]]
        };
        assert_eq!(px(5, 5), [c, 255 - c, 100], "frame {i}");
        assert_eq!(px(30, 20), [c / 2, (255 - c) / 2, 50], "frame {i}");
    }
    assert!(r.next_frame(&mut buf).is_err(), "no more than {n} frames");

    // The sheet: 20 × 15 thumbnails, 3 columns and 2 rows, 4-pixel grey gaps.
    let s = image::open(&sheet).unwrap().to_rgb8();
    assert_eq!(s.dimensions(), (3 * 24 + 4, 2 * 19 + 4));
    assert_eq!(s.get_pixel(0, 0).0, [48, 48, 48]);
    for i in 0..n {
        let (x0, y0) = (4 + (i as u32 % 3) * 24, 4 + (i as u32 / 3) * 19);
        let c = (20 + 40 * i) as u8;
        let left = s.get_pixel(x0 + 3, y0 + 7).0;
        let right = s.get_pixel(x0 + 17, y0 + 7).0;
        assert!(near(left, [c, 255 - c, 100]), "thumb {i}: {left:?}");
        assert!(
            near(right, [c / 2, (255 - c) / 2, 50]),
            "thumb {i}: {right:?}"
        );
    }
    // The sixth cell is empty: gap grey.
    assert_eq!(s.get_pixel(4 + 2 * 24 + 10, 4 + 19 + 7).0, [48, 48, 48]);
}

#[test]
fn a_long_sequence_keeps_the_sheet_under_2000_pixels() {
    let dir = tempfile::tempdir().unwrap();
    let frames = write_frames(dir.path(), 1);
    // 40 × 30 thumbnails (--thumb 40: the frame's own size) fit 45 × 58 cells in 2000
    // pixels, so 3000 frames are shown one in 2.
    let many: Vec<PathBuf> = std::iter::repeat_n(frames[0].clone(), 3000).collect();
    let sheet = dir.path().join("sheet.png");
    let (code, out, err) = run(&[
        "--sheet".as_ref(),
        sheet.as_os_str(),
        "--thumb".as_ref(),
        "40".as_ref(),
    ]
    .into_iter()
    .chain(many.iter().map(|p| p.as_os_str()))
    .collect::<Vec<_>>());
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("one frame in 2"), "{out}");
    let (w, h) = image::image_dimensions(&sheet).unwrap();
    assert!(w <= 2000 && h <= 2000, "{w}×{h}");
}

#[test]
fn bad_frames_are_named_and_nothing_is_written() {
    let dir = tempfile::tempdir().unwrap();
    let mut frames = write_frames(dir.path(), 2);
    let anim = dir.path().join("a.png");
    let sheet = dir.path().join("s.png");

    let missing = dir.path().join("rotate099.tiff");
    frames.push(missing.clone());
    let (code, _, err) = run(&args(&anim, &sheet, &[], &frames));
    assert_eq!(code, 1, "{err}");
    assert!(err.contains(&missing.display().to_string()), "{err}");
    assert!(!err.contains("panicked"), "{err}");

    let junk = dir.path().join("rotate002.tiff");
    std::fs::write(&junk, b"not a picture").unwrap();
    *frames.last_mut().unwrap() = junk.clone();
    let (code, _, err) = run(&args(&anim, &sheet, &[], &frames));
    assert_eq!(code, 1, "{err}");
    assert!(err.contains(&junk.display().to_string()), "{err}");

    let other = dir.path().join("rotate003.tiff");
    Image::new(7, 9).save(&other, ImageFormat::Tiff).unwrap();
    *frames.last_mut().unwrap() = other.clone();
    let (code, _, err) = run(&args(&anim, &sheet, &[], &frames));
    assert_eq!(code, 1, "{err}");
    assert!(err.contains(&other.display().to_string()), "{err}");
    assert!(err.contains("7×9"), "{err}");

    let (code, _, err) = run(&[frames[0].as_os_str()]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("--animation"), "{err}");

    assert!(!anim.exists() && !sheet.exists());
    let left: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .filter(|n| !n.to_string_lossy().starts_with("rotate"))
        .collect();
    assert!(left.is_empty(), "{left:?}");

    // An output that cannot be written is named too.
    let bad = dir.path().join("no/such/dir/a.png");
    let (code, _, err) = run(&[
        "--animation".as_ref(),
        bad.as_os_str(),
        frames[0].as_os_str(),
    ]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains(&bad.display().to_string()), "{err}");
}

#[test]
fn help_and_version() {
    let (code, out, _) = run(&["--version".as_ref()]);
    assert_eq!(code, 0);
    assert_eq!(
        out,
        format!("vfleet-montage {}\n", env!("CARGO_PKG_VERSION"))
    );
    let (code, out, _) = run(&["--help".as_ref()]);
    assert_eq!(code, 0);
    assert!(out.contains("Usage: vfleet-montage"), "{out}");
    assert!(
        out.contains("--animation") && out.contains("--sheet"),
        "{out}"
    );
}
