//! The vector transfer functions through the `vfleet` binary: the three velocity files
//! of `vfleet-demo-data --velocity` (written here by the same library call), `.tfn` files
//! of the new kinds with automatic ranges, rendered locally and by the renderer tree
//! (`-n 1, 2, 5, 8`): the pictures must be identical, and a slice must show the kinds too.

mod common;

use common::*;
use vfleet::color::Rgba8;
use vfleet::tfun::{write_tfn, Block, Mask, RgbDirect, TransferFunction, VectorTable, Weighted};

/// The colour ramp of the magnitude tables: clear below 30, then `(v, 255 − v, 90, v/2)`.
fn ramp() -> Vec<Rgba8> {
    (0..=255u8)
        .map(|v| {
            if v < 30 {
                Rgba8::CLEAR
            } else {
                Rgba8::new(v, 255 - v, 90, v / 2)
            }
        })
        .collect()
}

fn auto(dvols: [i32; 3]) -> VectorTable {
    VectorTable {
        dvols,
        range: [0.0, 0.0],
        entries: ramp(),
    }
}

/// Sum(CurlMagnitude, BoundBox).
fn curl_tfn() -> TransferFunction {
    TransferFunction::sum_of([
        TransferFunction::CurlMagnitude(auto([0, 1, 2])),
        TransferFunction::BoundBox,
    ])
}

/// SSum(0.8·CurlMagnitude, 0.6·Mask(Block, VectorMagnitude), 0.3·RgbDirect).
fn mixed_tfn() -> TransferFunction {
    let mut rgb = RgbDirect::new([0, 1, 2]);
    for (b, a) in rgb.alpha.iter_mut().enumerate() {
        *a = if b < 150 { 0 } else { (b / 8) as u8 };
    }
    TransferFunction::SSum(vec![
        Weighted {
            weight: 0.8,
            tfun: TransferFunction::CurlMagnitude(auto([0, 1, 2])),
        },
        Weighted {
            weight: 0.6,
            tfun: TransferFunction::Mask(Mask {
                mask_weight: 1.0,
                input_weight: 1.0,
                mask: Some(Box::new(TransferFunction::Block(Block {
                    min: [0.0, 0.0, 0.0],
                    max: [0.6, 1.0, 0.5],
                    color: Rgba8::new(0, 0, 0, 255),
                    inside: true,
                }))),
                input: Some(Box::new(TransferFunction::VectorMagnitude(auto([0, 1, 2])))),
            }),
        },
        Weighted {
            weight: 0.3,
            tfun: TransferFunction::RgbDirect(rgb),
        },
    ])
}

/// Writes the velocity files and the two `.tfn` files into `dir`; the script renders
/// both (two views) and saves a slice.
fn setup(dir: &std::path::Path) -> String {
    let paths = vfleet::demo::velocity::write_velocity([48, 48, 48], &dir.join("vel.h5")).unwrap();
    std::fs::write(dir.join("curl.tfn"), write_tfn(&curl_tfn()).unwrap()).unwrap();
    std::fs::write(dir.join("mixed.tfn"), write_tfn(&mixed_tfn()).unwrap()).unwrap();
    let mut s = String::new();
    for p in &paths {
        s.push_str(&format!(
            "load_data {}\n",
            p.file_name().unwrap().to_str().unwrap()
        ));
    }
    s.push_str(
        "resize_image 120 120\nload_tfun curl.tfn\nrender\nsave_image curl.tiff\n\
         rotate 35 1 1 0\nload_tfun mixed.tfn\nrender\nsave_image mixed.tiff\n\
         save_slice z 20 slice.png\n",
    );
    s
}

fn run(args: &[&str]) -> Vec<Vec<u8>> {
    let dir = tempfile::tempdir().unwrap();
    let script = setup(dir.path());
    std::fs::write(dir.path().join("s.tcl"), script).unwrap();
    let mut all: Vec<&str> = args.to_vec();
    all.extend(["-q", "-s", "s.tcl"]);
    let out = run_vfleet(dir.path(), &all);
    assert!(
        out.status.success(),
        "vfleet {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    ["curl.tiff", "mixed.tiff", "slice.png"]
        .iter()
        .map(|f| read_rgba(&dir.path().join(f)).0)
        .collect()
}

#[test]
fn the_tree_renders_the_new_kinds_as_local_mode_does() {
    let local = run(&[]);
    // The pictures show something: the vortex core in the curl render, more in the mix.
    for (name, px) in ["curl", "mixed", "slice"].iter().zip(&local) {
        let lit = px
            .chunks(4)
            .filter(|p| p[..3].iter().any(|&c| c > 20))
            .count();
        assert!(lit > 500, "{name}: only {lit} pixels lit");
    }
    for n in ["1", "2", "5", "8"] {
        let tree = run(&["-n", n]);
        for ((name, a), b) in ["curl", "mixed", "slice"].iter().zip(&local).zip(&tree) {
            assert!(a == b, "-n {n}: {name} differs from local mode");
        }
    }
}
