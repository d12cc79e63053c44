//! Image output from scripts: `save_image` in every format (by extension, or by the type
//! `set_image_type` chose), `save_slice`, `save_tfun`, their Tcl errors, and bad paths
//! that fail naming the file and leave nothing behind.

mod common;

use common::*;
use std::path::{Path, PathBuf};
use vfleet::volume::write::{write_array, DataStrings};

/// Runs `script` in `dir` (`vfleet -q`), asserting success; returns stdout.
fn stdout_of(dir: &Path, script: &str) -> String {
    let out = run_script(dir, "t.tcl", script);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

fn vortex_tfn() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/data/vortex.tfn")
}

/// A demo volume `v.hdf` in `dir`, and the script lines that load it with the example
/// transfer function and render a 16 × 12 image.
fn rendered(dir: &Path) -> String {
    let vol = dir.join("v.hdf");
    vfleet::demo::write(
        &vfleet::demo::DemoSpec::cube(8, vfleet::demo::Kind::Mixed),
        &vol,
    )
    .unwrap();
    format!(
        "load_data {}\nload_tfun {}\nresize_image 16 12\nrender\n",
        vol.display(),
        vortex_tfn().display()
    )
}

/// A 3 × 4 × 5 uint8 volume `s.hdf` whose voxel `(i, j, k)` holds `100i + 10j + k`, and
/// `id.tfn`: a Table mapping byte `b` to `(b, b, b, 128)`. Returns the script lines that
/// load both.
fn slice_data(dir: &Path) -> String {
    let dims = [3, 4, 5];
    let mut vals = Vec::new();
    for i in 0..3u8 {
        for j in 0..4u8 {
            for k in 0..5u8 {
                vals.push(100 * i + 10 * j + k);
            }
        }
    }
    write_array(
        &dir.join("s.hdf"),
        dims,
        &DataStrings::default(),
        None,
        &vals,
    )
    .unwrap();
    let mut tfn = String::from("3 1 TableTransferFunction\n0 \n");
    for b in 0..256 {
        tfn.push_str(&format!("{b}: {b} {b} {b} 128 \n"));
    }
    std::fs::write(dir.join("id.tfn"), tfn).unwrap();
    "load_data s.hdf\nload_tfun id.tfn\n".to_string()
}

fn decode(path: &Path, format: image::ImageFormat) -> image::DynamicImage {
    image::load_from_memory_with_format(&std::fs::read(path).unwrap(), format)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The names in `dir`, sorted.
fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

#[test]
fn save_image_writes_every_format_by_extension() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let script = rendered(d)
        + "foreach f {out.tif out.ps out.png out.ppm out.jpg out.JPEG out.dat out} {save_image $f}\n";
    stdout_of(d, &script);
    use image::ImageFormat as F;
    let tiff = decode(&d.join("out.tif"), F::Tiff).to_rgba8();
    assert_eq!(tiff.dimensions(), (16, 12));
    assert!(
        tiff.pixels().any(|p| p.0[3] > 0),
        "the render shows something"
    );
    // Unknown or no extension: TIFF, the original's default.
    let tif_bytes = std::fs::read(d.join("out.tif")).unwrap();
    assert_eq!(std::fs::read(d.join("out.dat")).unwrap(), tif_bytes);
    assert_eq!(std::fs::read(d.join("out")).unwrap(), tif_bytes);
    assert_eq!(tif_bytes.len(), 194 + 4 * 16 * 12);
    // PPM: the TIFF's premultiplied colour, alpha dropped (over black).
    let ppm = decode(&d.join("out.ppm"), F::Pnm).to_rgb8();
    let over_black: Vec<u8> = tiff
        .pixels()
        .flat_map(|p| [p.0[0], p.0[1], p.0[2]])
        .collect();
    assert_eq!(ppm.as_raw(), &over_black);
    // PNG: straight colour; multiplied by alpha again it is the TIFF's bytes.
    let png = decode(&d.join("out.png"), F::Png).to_rgba8();
    for (s, p) in png.pixels().zip(tiff.pixels()) {
        let a = s.0[3] as u32;
        assert_eq!(a, p.0[3] as u32);
        for c in 0..3 {
            assert_eq!(
                ((s.0[c] as u32 * a + 127) / 255) as u8,
                p.0[c],
                "{s:?} {p:?}"
            );
        }
    }
    // JPEG: close to the image over black.
    for name in ["out.jpg", "out.JPEG"] {
        let jpg = decode(&d.join(name), F::Jpeg).to_rgb8();
        assert_eq!(jpg.dimensions(), (16, 12));
        let err: u32 = jpg
            .as_raw()
            .iter()
            .zip(&over_black)
            .map(|(&a, &b)| a.abs_diff(b) as u32)
            .sum();
        assert!(err as f64 / over_black.len() as f64 <= 6.0, "{name}: {err}");
    }
    // PostScript: the header, then 6 hex digits per pixel.
    let ps = std::fs::read_to_string(d.join("out.ps")).unwrap();
    assert!(ps.starts_with("%!PS-Adobe-1.0 \n%%Creator: VFleet \n"));
    let (head, data) = ps.split_once("false 3 colorimage \n").unwrap();
    assert!(head.ends_with("/str 48 string def \n36 193 translate \n540 405 scale \n16 12 8 [16 0 0 -12 0 12 ] \n{currentfile str readhexstring pop} "), "{head}");
    let hex = data.strip_suffix("grestore restore showpage\n").unwrap();
    let digits: String = hex.split('\n').collect();
    assert_eq!(digits.len(), 6 * 16 * 12);
    let want: String = over_black.iter().map(|b| format!("{b:02x}")).collect();
    assert_eq!(digits, want);
}

#[test]
fn set_image_type_wins_over_the_extension_until_auto() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let script = rendered(d)
        + "set_image_type ps\nsave_image typed.png\nset_image_type ppm\nsave_image plain\n\
           save_image same.ppm\nset_image_type auto\nsave_image back.png\nsave_image back\n";
    // Not quiet: the log (stderr) reports the mismatch.
    std::fs::write(d.join("t.tcl"), script).unwrap();
    let out = run_vfleet(d, &["t.tcl"]);
    let log = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{log}");
    assert!(
        log.contains("Writing typed.png as ps (set_image_type), not png as its extension says"),
        "{log}"
    );
    assert!(!log.contains("Writing same.ppm"), "{log}");
    assert!(!log.contains("Writing plain"), "{log}");
    assert!(log.contains("Saved image to typed.png"), "{log}");
    let read = |n: &str| std::fs::read(d.join(n)).unwrap();
    assert!(read("typed.png").starts_with(b"%!PS-Adobe-1.0 \n"));
    assert!(read("plain").starts_with(b"P6\n16 12\n255\n"));
    assert_eq!(read("plain"), read("same.ppm"));
    assert!(read("back.png").starts_with(b"\x89PNG\r\n\x1a\n"));
    assert!(read("back").starts_with(b"MM\0*"));
}

#[test]
fn save_slice_layout_modes_and_formats() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let script = slice_data(d)
        + "save_slice x 2 x.tif\nsave_slice y 4 y.ppm\nsave_slice z 5 z.tif -alpha_scaled\n\
           save_slice z 5 z.png -alpha_scaled\nset_image_type jpeg\nsave_slice x 1 j.tiff\n";
    stdout_of(d, &script);
    use image::ImageFormat as F;
    // x plane 2 (0-based 1): ny × nz = 4 × 5, pixel (u, v) = voxel (1, u, v); opaque.
    let x = decode(&d.join("x.tif"), F::Tiff).to_rgba8();
    assert_eq!(x.dimensions(), (4, 5));
    for (u, v, p) in x.enumerate_pixels() {
        let b = (100 + 10 * u + v) as u8;
        assert_eq!(p.0, [b, b, b, 255], "({u}, {v})");
    }
    // y plane 4 (0-based 3): nz × nx = 5 × 3, pixel (u, v) = voxel (v, 3, u).
    let y = decode(&d.join("y.ppm"), F::Pnm).to_rgb8();
    assert_eq!(y.dimensions(), (5, 3));
    for (u, v, p) in y.enumerate_pixels() {
        let b = (100 * v + 30 + u) as u8;
        assert_eq!(p.0, [b, b, b], "({u}, {v})");
    }
    // z plane 5 (0-based 4), alpha scaled: nx × ny = 3 × 4, pixel (u, v) = voxel
    // (u, v, 4), colour b·128 >> 8 with alpha 128.
    let z = decode(&d.join("z.tif"), F::Tiff).to_rgba8();
    assert_eq!(z.dimensions(), (3, 4));
    for (u, v, p) in z.enumerate_pixels() {
        let b = (((100 * u + 10 * v + 4) * 128) >> 8) as u8;
        assert_eq!(p.0, [b, b, b, 128], "({u}, {v})");
    }
    // The PNG holds the straight colour: about twice the premultiplied value.
    let zp = decode(&d.join("z.png"), F::Png).to_rgba8();
    for (p, q) in zp.pixels().zip(z.pixels()) {
        assert_eq!(p.0[3], 128);
        assert!(
            (p.0[0] as i32 - 2 * q.0[0] as i32).abs() <= 2,
            "{p:?} {q:?}"
        );
    }
    // The chosen type applies to slices too.
    let j = std::fs::read(d.join("j.tiff")).unwrap();
    assert!(j.starts_with(&[0xFF, 0xD8]));
    assert_eq!(
        decode(&d.join("j.tiff"), F::Jpeg).to_rgb8().dimensions(),
        (4, 5)
    );
}

#[test]
fn errors_follow_tcl_conventions() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let tries = [
        "set_image_type",
        "set_image_type tiff png",
        "set_image_type gif",
        "set_image_type TIFF",
        "save_slice x 1",
        "save_slice x 1 f.tif -alpha_scaled extra",
        "save_slice w 1 f.tif",
        "save_slice x one f.tif",
        "save_slice x 1 f.tif -alpha",
        "save_slice x 1 f.tif",
        "load_data s.hdf",
        "save_slice x 1 f.tif",
        "load_tfun id.tfn",
        "save_slice x 0 f.tif",
        "save_slice y 5 f.tif",
        "save_slice z -1 f.tif",
        "save_image f.tif",
        "save_tfun",
    ];
    slice_data(d);
    let script: String = tries
        .iter()
        .map(|t| format!("puts [catch {{{t}}} m]:$m\n"))
        .collect();
    let out = stdout_of(d, &script);
    let want = [
        "1:wrong # args: should be \"set_image_type type\"",
        "1:wrong # args: should be \"set_image_type type\"",
        "1:bad image type \"gif\": must be tiff, ps, png, ppm, jpeg, or auto",
        "1:bad image type \"TIFF\": must be tiff, ps, png, ppm, jpeg, or auto",
        "1:wrong # args: should be \"save_slice axis index filename ?-alpha_scaled?\"",
        "1:wrong # args: should be \"save_slice axis index filename ?-alpha_scaled?\"",
        "1:bad axis \"w\": must be x, y, or z",
        "1:expected integer but got \"one\"",
        "1:bad option \"-alpha\": must be -alpha_scaled",
        "1:cannot make slice: no data volume loaded",
        "0:",
        "1:cannot make slice: no transfer function loaded",
        "0:",
        "1:bad x index \"0\": must be 1 to 3",
        "1:bad y index \"5\": must be 1 to 4",
        "1:bad z index \"-1\": must be 1 to 5",
        "1:No image to save!",
        "1:wrong # args: should be \"save_tfun filename\"",
    ];
    assert_eq!(out.lines().collect::<Vec<_>>(), want);
    assert!(!d.join("f.tif").exists());
}

#[test]
fn bad_paths_fail_naming_the_file_and_leave_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::create_dir(d.join("taken.png")).unwrap();
    let script = rendered(d)
        + "foreach c {{save_image nodir/x.png} {save_image taken.png} {save_slice z 1 nodir/s.ppm} \
           {save_tfun nodir/t.tfn} {save_tfun taken.png}} {puts [catch $c m]:$m}\n";
    let out = stdout_of(d, &script);
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines.len(), 5, "{out}");
    for (line, file) in lines.iter().zip([
        "nodir/x.png",
        "taken.png",
        "nodir/s.ppm",
        "nodir/t.tfn",
        "taken.png",
    ]) {
        assert!(line.starts_with("1:"), "{line}");
        assert!(line.contains(file), "{line} should name {file}");
    }
    assert!(
        lines[0].starts_with("1:cannot write image nodir/x.png: "),
        "{}",
        lines[0]
    );
    assert!(
        lines[3].starts_with("1:save_tfun: nodir/t.tfn: "),
        "{}",
        lines[3]
    );
    // Nothing new but the inputs: no output, no temporary file.
    assert_eq!(names(d), ["t.tcl", "taken.png", "v.hdf"]);
    assert_eq!(std::fs::read_dir(d.join("taken.png")).unwrap().count(), 0);
}

#[test]
fn save_tfun_round_trips_through_the_parser() {
    use vfleet::color::Rgba8;
    use vfleet::tfun::{
        parse_tfn, read_tfn, write_tfn, Block, Mask, Table, TransferFunction, Weighted,
    };
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // Every loadable kind of node, nested.
    let mut table = Table::new(0);
    for (i, e) in table.entries.iter_mut().enumerate() {
        *e = Rgba8::new(i as u8, 255 - i as u8, (i / 2) as u8, (i % 7 * 30) as u8);
    }
    let block = Block {
        min: [0.0, 0.25, 24.0 / 47.0],
        max: [0.5, 1.0, 0.75],
        color: Rgba8::new(234, 25, 37, 50),
        inside: false,
    };
    let w = |weight: f32, tfun| Weighted { weight, tfun };
    let tree = TransferFunction::Sum(vec![
        w(1.0, TransferFunction::Table(table.clone())),
        w(
            0.5,
            TransferFunction::SSum(vec![
                w(0.3, TransferFunction::GradTable(table.clone())),
                w(1.0, TransferFunction::Block(block)),
            ]),
        ),
        w(
            2.0,
            TransferFunction::Mask(Mask {
                mask_weight: 0.75,
                input_weight: 1.0,
                mask: Some(Box::new(TransferFunction::Table(table))),
                input: Some(Box::new(TransferFunction::BoundBox)),
            }),
        ),
    ]);
    let text = write_tfn(&tree).unwrap();
    std::fs::write(d.join("in.tfn"), &text).unwrap();
    let data = slice_data(d);
    let script = format!(
        "{data}load_tfun in.tfn\nsave_tfun out.tfn\nload_tfun out.tfn\nsave_tfun again.tfn\n\
         load_tfun {v}\nsave_tfun vortex.tfn\n",
        v = vortex_tfn().display()
    );
    stdout_of(d, &script);
    let out = std::fs::read_to_string(d.join("out.tfn")).unwrap();
    assert_eq!(out, text, "the writer of semantics §1.5, byte for byte");
    // The parser reads back the tree (reals as the six decimals `%f` wrote: 24/47 comes
    // back as 0.510638, everything else exactly).
    let back = read_tfn(&d.join("out.tfn")).unwrap();
    assert!(back == parse_tfn(&text).unwrap(), "parsed tree differs");
    let mut want = tree.clone();
    if let TransferFunction::Sum(c) = &mut want {
        if let TransferFunction::SSum(cc) = &mut c[1].tfun {
            if let TransferFunction::Block(b) = &mut cc[1].tfun {
                b.min[2] = 0.510638;
            }
        }
    }
    assert!(back == want, "parsed tree differs from the one written");
    assert_eq!(std::fs::read_to_string(d.join("again.tfn")).unwrap(), text);
    assert_eq!(
        std::fs::read(d.join("vortex.tfn")).unwrap(),
        std::fs::read(vortex_tfn()).unwrap()
    );
    // A Mask without children loads (the GUI loader accepts it) but cannot be written:
    // an error, and no truncated file (quirk C-14 fixed).
    std::fs::write(d.join("mask.tfn"), "9 0 MaskTransferFunction\n0 1.0 0 1.0").unwrap();
    let out = stdout_of(
        d,
        "load_data s.hdf\nload_tfun mask.tfn\nputs [catch {save_tfun m.tfn} m]:$m\n",
    );
    assert!(
        out.starts_with("1:save_tfun: cannot write transfer function: top-level Mask: "),
        "{out}"
    );
    assert!(!d.join("m.tfn").exists());
}

/// `save_image` (and `save_tfun`, through the same writer) respects what the name points
/// at: a symbolic link is followed and its target written (the link stays), an existing
/// file keeps its mode, `/dev/stdout` is written as a stream (here a pipe), and a socket
/// is refused by name.
#[test]
fn save_image_writes_through_links_keeps_modes_and_streams() {
    use std::os::unix::fs::{MetadataExt, PermissionsExt};
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::create_dir(d.join("out")).unwrap();
    std::fs::write(d.join("out/real.png"), b"old").unwrap();
    std::os::unix::fs::symlink("out/real.png", d.join("link.png")).unwrap();
    std::fs::write(d.join("kept.png"), b"old").unwrap();
    std::fs::set_permissions(d.join("kept.png"), std::fs::Permissions::from_mode(0o640)).unwrap();
    std::fs::write(d.join("kept.tfn"), b"old").unwrap();
    std::fs::set_permissions(d.join("kept.tfn"), std::fs::Permissions::from_mode(0o600)).unwrap();
    let _sock = std::os::unix::net::UnixListener::bind(d.join("sock.png")).unwrap();
    let script = rendered(d)
        + "save_image link.png\nsave_image kept.png\nsave_tfun kept.tfn\n\
           puts stderr [catch {save_image sock.png} m]:$m\n\
           set_image_type ppm\nsave_image /dev/stdout\n";
    let out = run_script(d, "t.tcl", &script);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    // The link's target holds the picture; the link is still a link.
    assert!(std::fs::symlink_metadata(d.join("link.png"))
        .unwrap()
        .file_type()
        .is_symlink());
    let png = std::fs::read(d.join("out/real.png")).unwrap();
    assert!(
        png.starts_with(b"\x89PNG"),
        "the link's target was not written"
    );
    assert_eq!(names(&d.join("out")), ["real.png"]);
    // Modes kept.
    for (f, mode) in [("kept.png", 0o640), ("kept.tfn", 0o600)] {
        let m = std::fs::metadata(d.join(f)).unwrap();
        assert_eq!(m.mode() & 0o7777, mode, "{f}: {:o}", m.mode());
        assert_ne!(std::fs::read(d.join(f)).unwrap(), b"old");
    }
    // The socket refused, by name, and left as it was.
    assert!(
        err.contains("1:cannot write image sock.png: is a socket, not a file to write to"),
        "{err}"
    );
    // /dev/stdout: the PPM on the pipe.
    assert!(
        out.stdout.starts_with(b"P6"),
        "{:?}",
        &out.stdout[..out.stdout.len().min(20)]
    );
    assert_eq!(out.stdout.len(), b"P6\n16 12\n255\n".len() + 16 * 12 * 3);
}
