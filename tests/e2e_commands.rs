//! The commands that script the original's dialogs: reading settings back, quality,
//! camera queries and moves, camera lists, data-volume info, freeing data, saving the
//! transfer function.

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
fn settings_read_back() {
    let dir = tempfile::tempdir().unwrap();
    let out = stdout_of(
        dir.path(),
        "puts [get_control use_lighting]\nset_control specular on\nputs [get_control specular]\n\
         set_control opacity 2.5\nputs [get_control opacity]\n\
         puts [get_quality opacity_limit]\nputs [get_quality color_comp_error]\nputs [get_quality opacity_minimum]\n\
         set_quality opacity_limit 0.5\nset_quality opacity_minimum 10\n\
         puts [get_quality opacity_limit]\nputs [get_quality opacity_minimum]\n\
         puts [catch {set_quality opacity_limit 2} m]:$m\nputs [catch {set_quality bogus 1} m]:$m\n",
    );
    assert_eq!(
        out,
        "1\n1\n2.5\n0.9\n0.05\n3\n0.5\n10\n1:bad opacity_limit \"2\": must be a number from 0 to 1\n\
         1:bad key \"bogus\": must be opacity_limit, color_comp_error, or opacity_minimum\n"
    );
}

#[test]
fn camera_queries_moves_and_lists() {
    let dir = tempfile::tempdir().unwrap();
    let vol = dir.path().join("v.h5");
    vfleet::demo::write(
        &vfleet::demo::DemoSpec::cube(8, vfleet::demo::Kind::Mixed),
        &vol,
    )
    .unwrap();
    let script = format!(
        "puts [camera get]\nload_data {}\nputs [dict get [camera get] from]\n\
         camera dolly 1\nputs [dict get [camera get] from]\n\
         camera twist 90\nputs [dict get [camera get] up]\n\
         camera add_cam_to_list\ncamera parallel\ncamera set_fovea 20.7\ncamera add_cam_to_list\n\
         puts [camera list_size]\ncamera save_list cams.tcl\nputs [dict get [camera get] fovea]\n",
        vol.display()
    );
    let out = stdout_of(dir.path(), &script);
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(
        lines[0],
        "from {0.0 0.0 10.0} at {0.0 0.0 0.0} up {0.0 1.0 0.0} fovea 15.0 hither 5.0 yon 15.0 projection perspective"
    );
    assert_eq!(lines[1], "0.0 0.0 5.0");
    assert_eq!(lines[2], "0.0 0.0 4.0");
    assert_eq!(lines[3], "1.0 0.0 0.0");
    assert_eq!(lines[4], "2");
    assert_eq!(lines[5], "20.0");
    let saved = std::fs::read_to_string(dir.path().join("cams.tcl")).unwrap();
    assert!(saved.starts_with(
        "camera set_from 0.000000 0.000000 4.000000\ncamera set_at 0.000000 0.000000 0.000000\n\
         camera set_up 1.000000 0.000000 0.000000\ncamera set_fovea 15.000000\n\
         camera set_hither_yon 0.050000 7.500000\ncamera perspective\ncamera add_cam_to_list\n"
    ), "{saved}");
    assert!(saved.contains(
        "camera set_fovea 20.000000\ncamera set_hither_yon 0.050000 7.500000\ncamera parallel\n"
    ));
    // The saved list is a script that rebuilds the list.
    let again = stdout_of(
        dir.path(),
        "source cams.tcl\nputs [camera list_size]\nputs [dict get [camera get] projection]\n",
    );
    assert_eq!(again, "2\nparallel\n");
}

#[test]
fn data_info_free_data_and_save_tfun() {
    let dir = tempfile::tempdir().unwrap();
    let vol = dir.path().join("v.hdf");
    vfleet::demo::write(
        &vfleet::demo::DemoSpec::cube(12, vfleet::demo::Kind::Mixed),
        &vol,
    )
    .unwrap();
    let tfn = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/data/vortex.tfn");
    let script = format!(
        "load_data {v}\nload_data {v}\nload_tfun {t}\nset d [data_info 2]\n\
         puts [dict get $d name]\nputs [dict get $d dims]\nputs [dict get $d type]\nputs [dict get $d range]\n\
         puts [dict get $d box]\nsave_tfun copy.tfn\nfree_data 1\nputs [catch {{data_info 2}} m]:$m\n\
         free_data 1\nputs [catch {{render}} m]:$m\nputs [catch {{save_tfun x.tfn}} m]:$m\n",
        v = vol.display(),
        t = tfn.display()
    );
    let out = stdout_of(dir.path(), &script);
    assert_eq!(
        out,
        "v.hdf\n12 12 12\nfloat32\n0.0 1.0\n-0.5 -0.5 -0.5 0.5 0.5 0.5\n\
         1:data_info: no data volume 2 (1 loaded)\n1:cannot render: no data volume loaded\n\
         1:save_tfun: no transfer function loaded\n"
    );
    assert_eq!(
        std::fs::read(dir.path().join("copy.tfn")).unwrap(),
        std::fs::read(&tfn).unwrap()
    );
    assert!(!dir.path().join("x.tfn").exists());
}

/// `set_control light_cache NAME` picks the fast-lighting cache; `get_control` reads it
/// back; a wrong name is a Tcl error listing the right ones. The original's first-come
/// bins give another picture than the default per-gradient cache, the same one each time.
#[test]
fn light_cache_is_chosen_by_name() {
    let dir = tempfile::tempdir().unwrap();
    let vol = dir.path().join("v.h5");
    vfleet::demo::write(
        &vfleet::demo::DemoSpec::cube(40, vfleet::demo::Kind::Mixed),
        &vol,
    )
    .unwrap();
    let tfn = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/data/vortex.tfn");
    let script = format!(
        "puts [get_control light_cache]\nload_data {}\nload_tfun {}\nresize_image 64 64\n\
         render\nsave_image gradient.png\n\
         set_control light_cache first\nputs [get_control light_cache]\n\
         render\nsave_image first.png\nrender\nsave_image first2.png\n\
         puts [catch {{set_control light_cache best}} m]:$m\nputs [get_control light_cache]\n",
        vol.display(),
        tfn.display()
    );
    let out = stdout_of(dir.path(), &script);
    assert_eq!(
        out,
        "gradient\nfirst\n1:bad light cache \"best\": must be gradient, first, or centre\nfirst\n"
    );
    let read = |n: &str| std::fs::read(dir.path().join(n)).unwrap();
    assert_ne!(read("gradient.png"), read("first.png"));
    assert_eq!(read("first.png"), read("first2.png"));
}
