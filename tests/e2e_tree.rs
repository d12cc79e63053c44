//! `vfleet -n N`: the renderer tree in one process, through the binary. The pictures must
//! be local mode's, the logger must hear every renderer, and `-q` silences it.

mod common;

use common::*;
use vfleet::shared::shared_file;

/// Runs `script` (in a fresh folder) with `args`, returning the images it saved as
/// `images` and stderr.
fn run_saving(script: &str, args: &[&str], images: &[&str]) -> (Vec<Vec<u8>>, String) {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("s.tcl"), script).unwrap();
    let mut all: Vec<&str> = args.to_vec();
    all.extend(["-s", "s.tcl"]);
    let out = run_vfleet(dir.path(), &all);
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(out.status.success(), "vfleet {args:?} failed: {err}");
    let px = images
        .iter()
        .map(|f| read_rgba(&dir.path().join(f)).0)
        .collect();
    (px, err)
}

/// The largest channel difference and the pixels off by more than one level, of two RGBA
/// byte buffers.
fn max_diff(a: &[u8], b: &[u8]) -> (u8, usize) {
    let mut worst = 0;
    let mut off = 0;
    for (p, q) in a.chunks(4).zip(b.chunks(4)) {
        let d = (0..4).map(|c| p[c].abs_diff(q[c])).max().unwrap();
        worst = worst.max(d);
        off += (d > 1) as usize;
    }
    (worst, off)
}

/// A script that renders vortices.hdf with sample.tfn after `extra` and saves
/// `out.tiff`; `None` (after the skip note) without the shared files.
fn vortices_script(extra: &str) -> Option<String> {
    let hdf = shared_file("legacy/vortices.hdf")?;
    let tfn = shared_file("legacy/sample.tfn")?;
    Some(format!(
        "load_data {}\nload_tfun {}\n{extra}\nrender\nsave_image out.tiff\n",
        hdf.display(),
        tfn.display()
    ))
}

/// Renders vortices.hdf at six views (default, two rotations, parallel, trilinear, from
/// inside), saving `v0.tiff` … `v5.tiff`.
fn six_views_script() -> Option<String> {
    let hdf = shared_file("legacy/vortices.hdf")?;
    let tfn = shared_file("legacy/sample.tfn")?;
    Some(format!(
        "load_data {}\nload_tfun {}\nresize_image 200 200\n\
         render\nsave_image v0.tiff\n\
         rotate 40 1 2 0.5\nrender\nsave_image v1.tiff\n\
         orient 0 0 1 0\nrotate 30 0 1 0\nrender\nsave_image v2.tiff\n\
         camera parallel\nrender\nsave_image v3.tiff\ncamera perspective\n\
         set_control trilin 1\nrender\nsave_image v4.tiff\nset_control trilin 0\n\
         camera set_from 0.55 0.45 0.6\ncamera set_at 0.1 0.2 -0.5\n\
         camera set_hither_yon 0 10\nrender\nsave_image v5.tiff\n",
        hdf.display(),
        tfn.display()
    ))
}

/// Runs `script` with `args` in a fresh folder; returns the six saved images.
fn run_views(script: &str, args: &[&str]) -> Vec<Vec<u8>> {
    let names = [
        "v0.tiff", "v1.tiff", "v2.tiff", "v3.tiff", "v4.tiff", "v5.tiff",
    ];
    run_saving(script, args, &names).0
}

/// The tree's pictures are local mode's bit for bit, for every N and view: each leaf
/// takes up the walk of every ray where the leaf in front paused it, and the root
/// compositor shares the cells that straddle the split faces before the first frame.
#[test]
fn tree_pictures_are_local_modes() {
    let Some(script) = six_views_script() else {
        return;
    };
    let local = run_views(&script, &["-q"]);
    assert!(
        local.iter().all(|v| v.chunks(4).any(|p| p[3] > 0)),
        "blank views"
    );
    for n in ["1", "2", "3", "5", "8", "16"] {
        let imgs = run_views(&script, &["-q", "-n", n]);
        for (v, (img, want)) in imgs.iter().zip(&local).enumerate() {
            let (worst, off) = max_diff(img, want);
            let differing = img.iter().zip(want).filter(|(a, b)| a != b).count();
            assert_eq!(
                differing, 0,
                "-n {n} view {v}: {differing} channel values differ (worst {worst}, {off} pixels by more than 1)"
            );
        }
    }
}

#[test]
fn the_logger_names_every_renderer_and_q_silences_it() {
    let Some(script) = vortices_script("") else {
        return;
    };
    let (_, err) = run_saving(&script, &["-n", "3"], &[]);
    for id in ["raycaster 1/3", "raycaster 2/3", "raycaster 3/3"] {
        let tag = format!("[{id}] render complete: ");
        assert_eq!(err.matches(&tag).count(), 1, "{tag}\n{err}");
    }
    for id in ["compositor 1/2", "compositor 2/2"] {
        let tag = format!("[{id}] Compositing done; ");
        assert_eq!(err.matches(&tag).count(), 1, "{tag}\n{err}");
    }
    let (_, quiet) = run_saving(&script, &["-q", "-n", "3"], &[]);
    assert!(!quiet.contains("render complete"), "{quiet}");
}

/// `-n` past what the machine can run is refused before any ray caster starts, with the
/// largest count it can run and the limit that sets it, and status 2 (a thread the kernel
/// refused once panicked in the actor system, status 134).
#[test]
fn a_tree_too_large_for_the_machine_is_refused() {
    use std::os::unix::process::CommandExt;
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("s.tcl"), "puts ran\n").unwrap();
    let refused = |out: &std::process::Output| -> usize {
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!err.contains("panicked"), "{err}");
        assert_eq!(out.status.code(), Some(2), "{err}");
        assert!(out.stdout.is_empty());
        let at_most = err
            .split("can run at most ")
            .nth(1)
            .unwrap_or_else(|| panic!("no limit given: {err}"));
        at_most.split(' ').next().unwrap().parse().unwrap()
    };
    // Far past any machine.
    let max = refused(&run_vfleet(dir.path(), &["-q", "-n", "10000000", "s.tcl"]));
    assert!((1..=65536).contains(&max));
    // 20000: refused where it does not fit (as on a default vm.max_map_count), and never
    // a panic.
    let out = run_vfleet(dir.path(), &["-q", "-T", "1", "-n", "20000", "s.tcl"]);
    if !out.status.success() {
        assert!(refused(&out) < 20000);
    }
    // Under a process limit of 4096 (ulimit -u), 5000 ray casters cannot start.
    let mut cmd = std::process::Command::new(vfleet_bin());
    cmd.args(["-q", "-T", "1", "-n", "5000", "s.tcl"])
        .current_dir(dir.path());
    // SAFETY: setrlimit(2) only, between fork and exec.
    unsafe {
        cmd.pre_exec(|| {
            let r = libc::rlimit {
                rlim_cur: 4096,
                rlim_max: 4096,
            };
            if libc::setrlimit(libc::RLIMIT_NPROC, &r) != 0 {
                return Err(std::io::Error::last_os_error());
            }
            Ok(())
        });
    }
    let out = cmd.output().unwrap();
    let max = refused(&out);
    assert!(max < 4096, "{max}");
    assert!(String::from_utf8_lossy(&out.stderr).contains("ulimit -u"));
}
