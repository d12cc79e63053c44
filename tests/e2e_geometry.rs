//! `geometry`: geometric primitives through the `vfleet` binary. The subcommands return
//! ids and lists, refuse bad arguments with Tcl errors, `geometry save` writes a script
//! that recreates the primitives exactly, and a picture with primitives is the same for
//! local mode and `-n 2, 5, 8`.

mod common;

use common::*;

fn stdout_of(dir: &std::path::Path, script: &str) -> String {
    let out = run_script(dir, "t.tcl", script);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

#[test]
fn geometry_subcommands_ids_lists_and_errors() {
    let dir = tempfile::tempdir().unwrap();
    let script = "\
puts [geometry sphere 0.1 -0.2 0.3 0.05 1 0.5 0 0.7]
puts [geometry polygon 0 0 1 0.25 0 0 0 1 0 0 0 1 0]
puts [geometry line 3 1 1 1 1 -0.5 0 0 0.5 0 0]
puts [geometry list]
geometry delete 2
puts [geometry list]
puts [catch {geometry delete 2} m]:$m
puts [catch {geometry sphere 0 0 0 1 1 1 1} m]:$m
puts [catch {geometry polygon 1 1 1 1 0 0 0 1 0 0} m]:$m
puts [catch {geometry polygon 1 1 1 1 0 0 0 1 0 0 0 1 0 5} m]:$m
puts [catch {geometry line 2 1 1 1 1 0 0 0 0 0 x} m]:$m
puts [catch {geometry sphere 0 0 0 0 1 1 1 1} m]:$m
puts [catch {geometry sphere 0 0 0 1 1 2 1 1} m]:$m
puts [catch {geometry sphere 0 0 nan 1 1 1 1 1} m]:$m
puts [catch {geometry polygon 1 1 1 1 0 0 0 1 0 0 2 0 0} m]:$m
puts [catch {geometry line 0 1 1 1 1 0 0 0 1 0 0} m]:$m
puts [catch {geometry cube} m]:$m
puts [catch {geometry} m]:$m
puts [catch {geometry clear x} m]:$m
geometry save g.tcl
geometry clear
puts [list [geometry list]]
source g.tcl
puts [geometry list]
";
    let out = stdout_of(dir.path(), script);
    let want = "\
1
2
3
{1 sphere 0.1 -0.2 0.3 0.05 1 0.5 0 0.7} {2 polygon 0 0 1 0.25 0 0 0 1 0 0 0 1 0} {3 line 3 1 1 1 1 -0.5 0 0 0.5 0 0}
{1 sphere 0.1 -0.2 0.3 0.05 1 0.5 0 0.7} {3 line 3 1 1 1 1 -0.5 0 0 0.5 0 0}
1:geometry delete: no primitive 2 (geometry list shows them)
1:wrong # args: should be \"geometry sphere x y z radius r g b a\"
1:wrong # args: should be \"geometry polygon r g b a x1 y1 z1 x2 y2 z2 x3 y3 z3 ?x4 y4 z4 ...?\"
1:wrong # args: should be \"geometry polygon r g b a x1 y1 z1 x2 y2 z2 x3 y3 z3 ?x4 y4 z4 ...?\"
1:expected floating-point number but got \"x\"
1:geometry sphere: radius 0 must be greater than 0
1:geometry sphere: colour component 2 is outside 0..1
1:expected finite floating-point number but got \"nan\"
1:geometry polygon: the polygon's vertices enclose no area
1:geometry line: width 0 must be greater than 0 pixels
1:bad subcommand \"cube\": must be sphere, polygon, line, delete, clear, list, or save
1:wrong # args: should be \"geometry subcommand ?arg ...?\"
1:wrong # args: should be \"geometry clear\"
{}
{4 sphere 0.1 -0.2 0.3 0.05 1 0.5 0 0.7} {5 line 3 1 1 1 1 -0.5 0 0 0.5 0 0}
";
    assert_eq!(out, want);
    let saved = std::fs::read_to_string(dir.path().join("g.tcl")).unwrap();
    assert!(
        saved.contains("geometry line 3 1 1 1 1 -0.5 0 0 0.5 0 0\n"),
        "{saved}"
    );
    // No temporary file is left beside it.
    let names: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert!(names.iter().all(|n| !n.ends_with(".tmp")), "{names:?}");
}

/// A script that renders the demo volume with primitives of every kind (inside, across,
/// in front of and beside the volume), turned, and saves `geo.png`, then without them
/// (`bare.png`).
fn scene_script(dir: &std::path::Path) -> String {
    let vol = dir.join("v.h5");
    vfleet::demo::write(
        &vfleet::demo::DemoSpec::cube(40, vfleet::demo::Kind::Mixed),
        &vol,
    )
    .unwrap();
    let tfn = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/data/vortex.tfn");
    format!(
        "load_data {}\nload_tfun {}\nresize_image 96 80\nrotate 35 1 2 0.5\n\
         set_control specular 1\n\
         geometry sphere 0.1 0.05 0 0.2 1 0.8 0.2 0.4\n\
         geometry sphere -0.3 -0.25 0.45 0.12 0.2 1 0.3 1\n\
         geometry sphere 0.75 0.6 0 0.1 1 1 1 1\n\
         geometry polygon 0.9 0.1 0.1 0.35 -0.6 -0.4 -0.1 0.5 -0.5 0 0.55 0.5 0.105 -0.55 0.45 -0.01\n\
         geometry line 3 0.1 0.3 1 0.8 -0.7 0.3 -0.4 0.7 -0.3 0.4\n\
         render\nsave_image geo.png\ngeometry clear\nrender\nsave_image bare.png\n",
        vol.display(),
        tfn.display()
    )
}

#[test]
fn pictures_with_geometry_are_the_same_for_every_n() {
    let dir = tempfile::tempdir().unwrap();
    let script = scene_script(dir.path());
    std::fs::write(dir.path().join("s.tcl"), &script).unwrap();
    let mut pictures = Vec::new();
    for n in [None, Some("2"), Some("5"), Some("8")] {
        let mut args = vec!["-q"];
        if let Some(n) = n {
            args.extend(["-n", n]);
        }
        args.push("s.tcl");
        let out = run_vfleet(dir.path(), &args);
        assert!(
            out.status.success(),
            "-n {n:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let geo = read_rgba(&dir.path().join("geo.png")).0;
        let bare = read_rgba(&dir.path().join("bare.png")).0;
        let changed = geo
            .chunks(4)
            .zip(bare.chunks(4))
            .filter(|(a, b)| a != b)
            .count();
        assert!(
            changed > 300,
            "-n {n:?}: the primitives changed {changed} pixels"
        );
        pictures.push((n, geo));
    }
    for (n, p) in &pictures[1..] {
        let differing = p
            .chunks(4)
            .zip(pictures[0].1.chunks(4))
            .filter(|(a, b)| a != b)
            .count();
        assert_eq!(differing, 0, "-n {n:?} against local mode");
    }
}
