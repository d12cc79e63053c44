//! The renderer tree over MPI (`mpirun -np K vfleet -n N`, cargo feature `mpi`): the same
//! pictures as local mode, bit for bit; `load_remote_data` against
//! `load_data`; a failing or stuck rank giving a clear error and leaving no process
//! behind; a clean shutdown. Without the feature (or without `mpirun` on the PATH, unless
//! `VFLEET_REQUIRE_MPI=1`) only the local-mode check runs.

mod common;

use common::*;
use vfleet::shared::shared_file;

/// The script every picture test renders: vortices with sample.tfn, turned a little so
/// that no split plane faces the camera squarely.
#[cfg(feature = "mpi")]
fn picture_script(load: &str, hdf: &str, tfn: &str, out: &str) -> String {
    format!(
        "{load} {hdf}\nload_tfun {tfn}\nresize_image 160 140\nrotate 25 1 1 0\nrender\nsave_image {out}\n"
    )
}

#[test]
fn remote_loads_fail_in_local_mode_with_the_original_message() {
    let Some(hdf) = shared_file("legacy/vortices.hdf") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let hdf = hdf.display().to_string();
    for (cmd, want) in [
        (
            format!("load_remote_data {hdf}"),
            format!("Remote data load failed on {hdf}"),
        ),
        (
            format!("replace_remote_data 0 {hdf}"),
            format!("Remote data replace failed on {hdf}"),
        ),
    ] {
        let out = run_script(dir.path(), "s.tcl", &format!("{cmd}\n"));
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{cmd} succeeded in local mode");
        assert!(
            err.lines().any(|l| l == format!("Tcl error: {want}")),
            "{cmd}: {err}"
        );
    }
}

#[cfg(feature = "mpi")]
mod over_mpi {
    use super::*;
    use std::path::Path;
    use std::process::{Command, Output};
    use std::time::{Duration, Instant};

    /// `mpirun` with the options this machine needs, or `None` (skip) when there is none.
    fn mpirun() -> Option<Command> {
        let found = Command::new("mpirun")
            .arg("--version")
            .output()
            .is_ok_and(|o| o.status.success());
        if !found {
            if std::env::var_os("VFLEET_REQUIRE_MPI").is_some_and(|v| v == "1") {
                panic!("mpirun not found (VFLEET_REQUIRE_MPI=1)");
            }
            eprintln!("skipped: mpirun not found");
            return None;
        }
        let mut c = Command::new("mpirun");
        c.arg("--oversubscribe").args(["--bind-to", "none"]);
        // SAFETY: geteuid has no preconditions.
        if unsafe { libc::geteuid() } == 0 {
            c.arg("--allow-run-as-root");
        }
        Some(c)
    }

    /// Runs `mpirun -np k vfleet ARGS` in `dir` with `env`.
    fn run_mpi(dir: &Path, k: usize, args: &[&str], env: &[(&str, &str)]) -> Option<Output> {
        let mut c = mpirun()?;
        c.args(["-np", &k.to_string()]);
        for (name, value) in env {
            c.env(name, value).args(["-x", name]);
        }
        c.arg(vfleet_bin()).args(args).current_dir(dir);
        Some(c.output().expect("cannot run mpirun"))
    }

    /// As [`run_mpi`], also counting the most processes seen working in `dir` meanwhile
    /// (so that the check for processes left behind is known to see them).
    fn run_mpi_watched(
        dir: &Path,
        k: usize,
        args: &[&str],
        env: &[(&str, &str)],
    ) -> Option<(Output, usize)> {
        let mut c = mpirun()?;
        c.args(["-np", &k.to_string()]);
        for (name, value) in env {
            c.env(name, value).args(["-x", name]);
        }
        c.arg(vfleet_bin()).args(args).current_dir(dir);
        c.stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped());
        let child = c.spawn().expect("cannot run mpirun");
        let dir2 = dir.to_path_buf();
        let done = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
        let done2 = done.clone();
        let watcher = std::thread::spawn(move || {
            let mut most = 0;
            while !done2.load(std::sync::atomic::Ordering::SeqCst) {
                most = most.max(left_behind(&dir2).len());
                std::thread::sleep(Duration::from_millis(100));
            }
            most
        });
        let out = child.wait_with_output().expect("mpirun");
        done.store(true, std::sync::atomic::Ordering::SeqCst);
        Some((out, watcher.join().unwrap()))
    }

    fn ok(what: &str, out: &Output) {
        assert!(
            out.status.success(),
            "{what} failed ({:?}): {}",
            out.status,
            String::from_utf8_lossy(&out.stderr)
        );
    }

    /// The processes working in `dir` (every rank of a run does; none should outlive it).
    fn left_behind(dir: &Path) -> Vec<String> {
        let dir = dir.canonicalize().unwrap();
        let mut left = Vec::new();
        for entry in std::fs::read_dir("/proc").into_iter().flatten().flatten() {
            if std::fs::read_link(entry.path().join("cwd")).is_ok_and(|c| c == dir) {
                let cmd = std::fs::read(entry.path().join("cmdline")).unwrap_or_default();
                left.push(String::from_utf8_lossy(&cmd).replace('\0', " "));
            }
        }
        left
    }

    fn no_process_left(dir: &Path) {
        let until = Instant::now() + Duration::from_secs(10);
        loop {
            let left = left_behind(dir);
            if left.is_empty() {
                return;
            }
            assert!(Instant::now() < until, "processes left behind: {left:?}");
            std::thread::sleep(Duration::from_millis(200));
        }
    }

    fn files() -> Option<(String, String)> {
        Some((
            shared_file("legacy/vortices.hdf")?.display().to_string(),
            shared_file("legacy/sample.tfn")?.display().to_string(),
        ))
    }

    /// What every case here needs: the legacy files (`vortices.hdf`, `sample.tfn`), an
    /// `mpirun`, and a fresh folder holding `s.tcl`, the picture script (`load_data`, saving
    /// `out.tiff`) followed by `extra`. `None` when the files or `mpirun` are missing (the
    /// case then skips, with the note `files`/`mpirun` print).
    fn case(extra: &str) -> Option<(String, String, tempfile::TempDir)> {
        let (hdf, tfn) = files()?;
        mpirun()?;
        let dir = tempfile::tempdir().unwrap();
        let script = picture_script("load_data", &hdf, &tfn, "out.tiff") + extra;
        std::fs::write(dir.path().join("s.tcl"), script).unwrap();
        Some((hdf, tfn, dir))
    }

    /// After the picture script: five more views (another rotation, the rotation of the
    /// issue's bounding-box case, parallel, trilinear, from inside), `v1.tiff` … `v5.tiff`.
    const MORE_VIEWS: &str = "rotate 40 1 2 0.5\nrender\nsave_image v1.tiff\n\
        orient 0 0 1 0\nrotate 30 0 1 0\nrender\nsave_image v2.tiff\n\
        camera parallel\nrender\nsave_image v3.tiff\ncamera perspective\n\
        set_control trilin 1\nrender\nsave_image v4.tiff\nset_control trilin 0\n\
        camera set_from 0.55 0.45 0.6\ncamera set_at 0.1 0.2 -0.5\n\
        camera set_hither_yon 0 10\nrender\nsave_image v5.tiff\n";

    /// The six pictures the script of [`MORE_VIEWS`] saved in `d` (then removed).
    fn six_views(d: &Path) -> Vec<Vec<u8>> {
        [
            "out.tiff", "v1.tiff", "v2.tiff", "v3.tiff", "v4.tiff", "v5.tiff",
        ]
        .iter()
        .map(|f| {
            let px = read_rgba(&d.join(f)).0;
            std::fs::remove_file(d.join(f)).unwrap();
            px
        })
        .collect()
    }

    /// Every N and K gives local mode's pictures bit for bit, at six views.
    #[test]
    fn k_ranks_give_the_local_pictures_exactly() {
        let Some((_, _, dir)) = case(MORE_VIEWS) else {
            return;
        };
        let d = dir.path();
        let out = run_vfleet(d, &["-q", "s.tcl"]);
        ok("local mode", &out);
        let want = six_views(d);
        assert!(
            want.iter().all(|v| v.chunks(4).any(|p| p[3] > 0)),
            "empty pictures"
        );
        for n in [1, 2, 3, 5, 8, 16] {
            let n_arg = n.to_string();
            for k in [2, 3, 5] {
                // With 5 ranks the log is kept, to check every rank's lines arrive.
                let mut args = vec!["-q", "-n", &n_arg, "s.tcl"];
                if k == 5 {
                    args.remove(0);
                }
                let out = run_mpi(d, k, &args, &[]).unwrap();
                ok(&format!("mpirun -np {k} -n {n}"), &out);
                for (v, (got, want)) in six_views(d).iter().zip(&want).enumerate() {
                    let off = got.iter().zip(want).filter(|(a, b)| a != b).count();
                    assert_eq!(
                        off, 0,
                        "-np {k} -n {n} view {v}: {off} channel values differ"
                    );
                }
                if k == 5 && n >= 4 {
                    // Logged on every rank, shown on rank 0 tagged with rank and renderer.
                    let err = String::from_utf8_lossy(&out.stderr);
                    for r in 1..k {
                        assert!(
                            err.contains(&format!("[rank {r}] [")),
                            "no log line of rank {r}: {err}"
                        );
                    }
                    assert!(err.contains("] [raycaster 1/"), "{err}");
                    // Below the top renderer's rank each rank receives only its part.
                    for r in 2..k {
                        let line = err
                            .lines()
                            .find(|l| l.starts_with(&format!("[rank {r}] volume 1 received: ")))
                            .unwrap_or_else(|| panic!("rank {r} got no volume: {err}"));
                        let n: Vec<usize> =
                            line.split(' ').filter_map(|w| w.parse().ok()).collect();
                        assert!(n.len() == 3 && n[1] < n[2], "{line}");
                    }
                }
                no_process_left(d);
            }
        }
    }

    /// The pipelined tree (tiles passed part to part, across ranks) with its parts spread
    /// over K = 2 and 3 ranks gives the in-process picture exactly, and every compositor
    /// reports its tiles.
    #[test]
    fn pipelined_tiles_across_ranks_give_the_in_process_picture() {
        let Some((_, _, dir)) = case("") else { return };
        let d = dir.path();
        for n in [2, 3] {
            let n_arg = n.to_string();
            let out = run_vfleet(d, &["-q", "-n", &n_arg, "s.tcl"]);
            ok(&format!("in-process -n {n}"), &out);
            let (want, _, _) = read_rgba(&d.join("out.tiff"));
            for k in [2, 3] {
                std::fs::remove_file(d.join("out.tiff")).unwrap();
                let out = run_mpi(d, k, &["-n", &n_arg, "s.tcl"], &[]).unwrap();
                ok(&format!("mpirun -np {k} -n {n}"), &out);
                let (got, _, _) = read_rgba(&d.join("out.tiff"));
                let off = got.iter().zip(&want).filter(|(a, b)| a != b).count();
                eprintln!("-np {k} -n {n}: {off} channel values differ from in-process");
                assert_eq!(off, 0, "-np {k} -n {n}: the picture differs");
                let err = String::from_utf8_lossy(&out.stderr);
                for c in 1..n {
                    let tag = format!("[compositor {c}/{}] pipeline: ", n - 1);
                    assert!(err.contains(&tag), "{tag}: {err}");
                }
                no_process_left(d);
            }
        }
    }

    #[test]
    fn load_remote_data_renders_what_load_data_renders() {
        let Some((hdf, tfn, dir)) = case("") else {
            return;
        };
        let d = dir.path();
        std::fs::write(
            d.join("local.tcl"),
            picture_script("load_data", &hdf, &tfn, "local.tiff"),
        )
        .unwrap();
        let remote = format!(
            "{}replace_remote_data 1 {hdf}\nrender\nsave_image replaced.tiff\nputs [data_info 1]\n",
            picture_script("load_remote_data", &hdf, &tfn, "remote.tiff")
        );
        std::fs::write(d.join("remote.tcl"), remote).unwrap();
        let out = run_vfleet(d, &["-q", "-n", "4", "local.tcl"]);
        ok("load_data", &out);
        let out = run_mpi(d, 3, &["-n", "4", "remote.tcl"], &[]).unwrap();
        ok("load_remote_data", &out);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(&format!("Loading {hdf} remotely...")), "{err}");
        assert!(
            err.contains(&format!("[rank 1] read the description of {hdf} here")),
            "{err}"
        );
        // No rank sent voxels: every ray caster read its own part.
        assert!(!err.contains("volume 1 received: "), "{err}");
        let stdout = String::from_utf8_lossy(&out.stdout);
        assert!(stdout.contains("dims {"), "{stdout}");
        let (want, ..) = read_rgba(&d.join("local.tiff"));
        for f in ["remote.tiff", "replaced.tiff"] {
            let (got, ..) = read_rgba(&d.join(f));
            assert!(got == want, "{f} differs from the load_data picture");
        }
        // Unreadable: the original's log line and message, and the run goes on.
        let bad = d.join("missing.hdf").display().to_string();
        std::fs::write(
            d.join("bad.tcl"),
            format!("if {{[catch {{load_remote_data {bad}}} m]}} {{ puts \"caught: $m\" }}\n"),
        )
        .unwrap();
        let out = run_mpi(d, 2, &["-n", "2", "bad.tcl"], &[]).unwrap();
        ok("unreadable remote file", &out);
        let stdout = String::from_utf8_lossy(&out.stdout);
        assert!(
            stdout.contains(&format!("caught: Remote data load failed on {bad}")),
            "{stdout}"
        );
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains("File does not exist or is not readable."),
            "{err}"
        );
        // Local mode (no -n) fails under mpirun too, with the original's message.
        let out = run_mpi(d, 2, &["bad.tcl"], &[]).unwrap();
        ok("local mode under mpirun", &out);
        let stdout = String::from_utf8_lossy(&out.stdout);
        assert!(
            stdout.contains(&format!("caught: Remote data load failed on {bad}\n")),
            "{stdout}"
        );
        no_process_left(d);
    }

    /// The `[rank R] [raycaster I/N] volume 1 read: A of the full volume's B voxels` lines:
    /// `(rank, leaf index, A, B)`.
    fn part_reads(err: &str) -> Vec<(usize, usize, usize, usize)> {
        err.lines()
            .filter_map(|l| {
                let rest = l.strip_prefix("[rank ")?;
                let (rank, rest) = rest.split_once("] [raycaster ")?;
                let (leaf, rest) = rest.split_once('/')?;
                let rest = rest.split_once("] volume 1 read: ")?.1;
                let n: Vec<usize> = rest.split(' ').filter_map(|w| w.parse().ok()).collect();
                Some((rank.parse().ok()?, leaf.parse().ok()?, n[0], n[1]))
            })
            .collect()
    }

    #[test]
    fn each_rank_reads_only_its_own_part() {
        use vfleet::partition::{leaf_bricks, Brick, GHOST};
        let Some((_, tfn)) = files() else { return };
        if mpirun().is_none() {
            return;
        }
        let dir = tempfile::tempdir().unwrap();
        let d = dir.path();
        let dims = [40, 64, 48];
        let spec = vfleet::demo::DemoSpec {
            dims,
            kind: vfleet::demo::Kind::Mixed,
            frame: 0,
        };
        let h5 = d.join("demo.h5").display().to_string();
        vfleet::demo::write(&spec, Path::new(&h5)).unwrap();
        let whole: usize = dims.iter().product();
        // A second picture with a GradTable, which divides by the whole volume's G_max
        // (each ray caster first knows only its own part's).
        let Some(grad) = shared_file("legacy/default_grad_tfun.tfn") else {
            return;
        };
        for (name, load) in [("local", "load_data"), ("remote", "load_remote_data")] {
            std::fs::write(
                d.join(format!("{name}.tcl")),
                format!(
                    "{}load_tfun {}\nrender\nsave_image {name}-grad.tiff\n",
                    picture_script(load, &h5, &tfn, &format!("{name}.tiff")),
                    grad.display()
                ),
            )
            .unwrap();
        }
        let out = run_vfleet(d, &["-q", "-n", "6", "local.tcl"]);
        ok("load_data", &out);
        // Small MPI messages: every large packet (rays, images) travels in pieces.
        let out = run_mpi(
            d,
            4,
            &["-n", "6", "remote.tcl"],
            &[("VFLEET_MPI_CHUNK_BYTES", "4096")],
        )
        .unwrap();
        ok("load_remote_data", &out);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            !err.contains("volume 1 received: "),
            "voxels were sent: {err}"
        );
        let leaves = leaf_bricks(Brick::whole(dims), 6).unwrap();
        let reads = part_reads(&err);
        assert_eq!(reads.len(), 6, "{err}");
        let mut per_rank = std::collections::BTreeMap::new();
        for &(rank, leaf, held, full) in &reads {
            assert_eq!(full, whole);
            assert_eq!(
                held,
                leaves[leaf - 1].grow(GHOST, dims).len(),
                "leaf {leaf}"
            );
            assert!(
                held * 2 < whole,
                "raycaster {leaf} holds {held} of {whole} voxels"
            );
            *per_rank.entry(rank).or_insert(0) += held;
        }
        assert!(per_rank.len() >= 3, "{per_rank:?}");
        for (rank, held) in &per_rank {
            eprintln!("rank {rank}: {held} of {whole} voxels");
            let line = format!(
                "rank {rank} read {held} bytes of demo.h5 for {} ray caster(s); the whole volume is {whole} bytes",
                reads.iter().filter(|r| r.0 == *rank).count()
            );
            assert!(err.contains(&line), "no `{line}`: {err}");
            assert!(held * 10 < whole * 9, "rank {rank} holds {held} of {whole}");
        }
        let (want, ..) = read_rgba(&d.join("local.tiff"));
        assert!(want.chunks(4).any(|p| p[3] > 0), "empty picture");
        for f in ["", "-grad"] {
            let (want, ..) = read_rgba(&d.join(format!("local{f}.tiff")));
            let (got, ..) = read_rgba(&d.join(format!("remote{f}.tiff")));
            let off = got.iter().zip(&want).filter(|(a, b)| a != b).count();
            assert_eq!(off, 0, "remote{f}.tiff differs from load_data's picture");
        }
        no_process_left(d);
    }

    #[test]
    fn a_rank_that_cannot_read_the_file_is_named_and_the_run_goes_on() {
        let Some((hdf, tfn, dir)) = case("") else {
            return;
        };
        let d = dir.path();
        let out = run_vfleet(d, &["-q", "-n", "4", "s.tcl"]);
        ok("in-process", &out);
        let (want, ..) = read_rgba(&d.join("out.tiff"));
        // Ranks 0 and 1 work in `d`, which holds v.hdf; rank 2 works in `other`, which
        // does not: the file is on some machines only.
        std::fs::copy(&hdf, d.join("v.hdf")).unwrap();
        let other = tempfile::tempdir().unwrap();
        let script = d.join("part.tcl");
        std::fs::write(
            &script,
            format!(
                "if {{[catch {{load_remote_data v.hdf}} m]}} {{ puts \"caught: $m\" }}\n{}",
                picture_script("load_data", &hdf, &tfn, "after.tiff")
            ),
        )
        .unwrap();
        let script = script.display().to_string();
        let mut c = mpirun().unwrap();
        c.args(["-np", "2", "--wdir"])
            .arg(d)
            .arg(vfleet_bin())
            .args(["-n", "4", &script])
            .args([":", "-np", "1", "--wdir"])
            .arg(other.path())
            .arg(vfleet_bin())
            .args(["-n", "4", &script])
            .current_dir(d);
        let out = c.output().expect("mpirun");
        ok("a rank without the file", &out);
        let stdout = String::from_utf8_lossy(&out.stdout);
        assert!(
            stdout.contains(
                "caught: Remote data load failed on v.hdf: rank 2: v.hdf does not exist or is not readable"
            ),
            "{stdout}"
        );
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.lines().any(|l| l.starts_with("[rank 2] [raycaster ")
                && l.ends_with("File does not exist or is not readable.")),
            "{err}"
        );
        // The next commands work, on a tree put back as it was.
        let (got, ..) = read_rgba(&d.join("after.tiff"));
        assert!(got == want, "the picture after the failed load differs");
        no_process_left(d);
        no_process_left(other.path());
    }

    #[test]
    fn a_failing_rank_gives_the_error_and_leaves_no_process() {
        let Some((hdf, tfn, dir)) = case("") else {
            return;
        };
        let d = dir.path();
        // Ray caster 1 of 4 runs on rank 2 of 3 (the low half of the low half).
        let t = Instant::now();
        let out = run_mpi(
            d,
            3,
            &["-q", "-n", "4", "s.tcl"],
            &[("VFLEET_FAULT", "panic:1:1")],
        )
        .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "a crashed ray caster went unnoticed");
        assert!(
            err.contains(
                "Tcl error: render failed: raycaster 1/4: [rank 2] the ray caster crashed"
            ),
            "{err}"
        );
        no_process_left(d);
        // The next render rebuilds the tree on the ranks and gives the right picture.
        let again = format!(
            "{}if {{[catch render m]}} {{ puts \"first: $m\" }}\nrender\nsave_image again.tiff\n",
            picture_script("load_data", &hdf, &tfn, "unused.tiff")
                .replace("render\nsave_image unused.tiff\n", "")
        );
        std::fs::write(d.join("again.tcl"), again).unwrap();
        let out = run_mpi(
            d,
            3,
            &["-q", "-n", "4", "again.tcl"],
            &[("VFLEET_FAULT", "panic:1:1")],
        )
        .unwrap();
        ok("render after a failure", &out);
        let stdout = String::from_utf8_lossy(&out.stdout);
        assert!(
            stdout.contains("first: render failed: raycaster 1/4"),
            "{stdout}"
        );
        let out = run_vfleet(d, &["-q", "-n", "4", "s.tcl"]);
        ok("in-process -n 4", &out);
        assert!(
            read_rgba(&d.join("again.tiff")).0 == read_rgba(&d.join("out.tiff")).0,
            "the rebuilt tree's picture differs"
        );
        no_process_left(d);
        // A stuck rank: rank 0 gives up after its bound and shuts every rank down.
        let (out, seen) = run_mpi_watched(
            d,
            3,
            &["-q", "-n", "4", "s.tcl"],
            &[
                ("VFLEET_FAULT", "hang:3:1:60000"),
                ("VFLEET_RENDER_TIMEOUT", "5"),
            ],
        )
        .unwrap();
        assert!(seen >= 3, "saw only {seen} processes of the run");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success());
        assert!(
            err.contains("no answer from the renderer within 5s"),
            "{err}"
        );
        no_process_left(d);
        assert!(t.elapsed() < Duration::from_secs(90), "{:?}", t.elapsed());
    }

    /// The pid of the `vfleet` process of rank `rank` working in `dir`, if running.
    fn rank_pid(dir: &Path, rank: usize) -> Option<u32> {
        let dir = dir.canonicalize().unwrap();
        let want = format!("OMPI_COMM_WORLD_RANK={rank}");
        std::fs::read_dir("/proc").ok()?.flatten().find_map(|e| {
            let pid: u32 = e.file_name().to_str()?.parse().ok()?;
            let cwd = std::fs::read_link(e.path().join("cwd")).ok()?;
            let env = std::fs::read(e.path().join("environ")).ok()?;
            let env = String::from_utf8_lossy(&env);
            (cwd == dir && env.split('\0').any(|v| v == want)).then_some(pid)
        })
    }

    #[test]
    fn a_killed_rank_ends_the_job_naming_it() {
        let Some((_, _, dir)) = case("") else { return };
        let d = dir.path().to_path_buf();
        // Ray caster 1 (rank 2) stalls the frame; meanwhile rank 2 is killed outright.
        let d2 = d.clone();
        let killer = std::thread::spawn(move || {
            let until = Instant::now() + Duration::from_secs(30);
            while Instant::now() < until {
                if let Some(pid) = rank_pid(&d2, 2) {
                    std::thread::sleep(Duration::from_secs(2));
                    // SAFETY: kill has no memory-safety preconditions.
                    unsafe { libc::kill(pid as i32, libc::SIGKILL) };
                    return true;
                }
                std::thread::sleep(Duration::from_millis(50));
            }
            false
        });
        let t = Instant::now();
        let out = run_mpi(
            &d,
            3,
            &["-q", "-n", "4", "s.tcl"],
            &[("VFLEET_FAULT", "hang:1:1:60000")],
        )
        .unwrap();
        assert!(killer.join().unwrap(), "rank 2 never started");
        assert!(!out.status.success());
        let all = format!(
            "{}{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(all.contains("rank 2"), "{all}");
        assert!(t.elapsed() < Duration::from_secs(50), "{:?}", t.elapsed());
        no_process_left(&d);
    }

    #[test]
    fn quit_vfleet_ends_every_rank_with_status_0() {
        let Some((_, _, dir)) = case("quit_vfleet\nputs unreachable\n") else {
            return;
        };
        let d = dir.path();
        let out = run_mpi(d, 3, &["-q", "-n", "2", "s.tcl"], &[]).unwrap();
        ok("quit_vfleet", &out);
        assert!(!String::from_utf8_lossy(&out.stdout).contains("unreachable"));
        assert!(d.join("out.tiff").exists());
        no_process_left(d);
    }

    /// `vfleet --gui` under mpirun: the page's commands render on the other ranks, the
    /// picture is the in-process one, remote loads are offered and work, and Quit ends
    /// every rank with status 0.
    #[test]
    fn the_gui_drives_renderers_on_other_ranks() {
        use std::io::{BufRead, BufReader, Read};
        let Some((hdf, tfn, dir)) = case("") else {
            return;
        };
        let d = dir.path();
        std::fs::copy(&hdf, d.join("v.hdf")).unwrap();
        std::fs::copy(&tfn, d.join("s.tfn")).unwrap();
        std::fs::write(
            d.join("s.tcl"),
            picture_script("load_data", "v.hdf", "s.tfn", "want.png"),
        )
        .unwrap();
        ok(
            "in-process -n 2",
            &run_vfleet(d, &["-q", "-n", "2", "s.tcl"]),
        );
        let mut c = mpirun().unwrap();
        c.args(["-np", "3"])
            .arg(vfleet_bin())
            .args(["--gui", "--port", "0", "-q", "-n", "2", "--root", "."])
            .current_dir(d)
            .stdin(std::process::Stdio::null())
            .stdout(std::process::Stdio::piped());
        /// mpirun, killed if the test fails before Quit ends it.
        struct Job(std::process::Child);
        impl Drop for Job {
            fn drop(&mut self) {
                let _ = self.0.kill();
                let _ = self.0.wait();
            }
        }
        let mut job = Job(c.spawn().expect("mpirun"));
        let child = &mut job.0;
        let mut reader = BufReader::new(child.stdout.take().unwrap());
        let mut url = String::new();
        reader.read_line(&mut url).unwrap();
        let (base, token) = url.trim().split_once("/?token=").expect("a URL");
        let agent = ureq::AgentBuilder::new()
            .timeout(Duration::from_secs(120))
            .build();
        let tcl = |words: serde_json::Value| -> serde_json::Value {
            let body = serde_json::json!({ "words": words }).to_string();
            let r = agent
                .post(&format!("{base}/api/tcl"))
                .set("X-VFleet-Token", token)
                .send_string(&body)
                .unwrap();
            serde_json::from_str(&r.into_string().unwrap()).unwrap()
        };
        let get = |path: &str| -> Vec<u8> {
            let r = agent
                .get(&format!("{base}{path}"))
                .set("X-VFleet-Token", token)
                .call()
                .unwrap();
            let mut out = Vec::new();
            r.into_reader().read_to_end(&mut out).unwrap();
            out
        };
        let state: serde_json::Value = serde_json::from_slice(&get("/api/state")).unwrap();
        assert_eq!(state["mode"]["remote"], true, "{state}");
        for words in [
            serde_json::json!(["load_data", {"path": "v.hdf"}]),
            serde_json::json!(["load_tfun", {"path": "s.tfn"}]),
            serde_json::json!(["resize_image", "160", "140"]),
            serde_json::json!(["rotate", "25", "1", "1", "0"]),
            serde_json::json!(["render"]),
        ] {
            let r = tcl(words.clone());
            assert_eq!(r["ok"], true, "{words}: {r}");
        }
        let png = get("/api/image.png");
        let got = image::load_from_memory(&png).unwrap().to_rgba8();
        let want = image::open(d.join("want.png")).unwrap().to_rgba8();
        assert!(
            got == want,
            "the GUI's picture over MPI differs from in-process -n 2"
        );
        // Open Remote Data File: the volume is read on rank 1.
        let r = tcl(serde_json::json!(["replace_remote_data", "1", {"path": "v.hdf"}]));
        assert_eq!(r["ok"], true, "{r}");
        let r = tcl(serde_json::json!(["render"]));
        assert_eq!(r["ok"], true, "{r}");
        let again = image::load_from_memory(&get("/api/image.png"))
            .unwrap()
            .to_rgba8();
        assert!(
            again == want,
            "the remotely read volume renders differently"
        );
        // Quit ends every rank.
        let _ = agent
            .post(&format!("{base}/api/tcl"))
            .set("X-VFleet-Token", token)
            .send_string(r#"{"script": "quit_vfleet"}"#);
        let until = Instant::now() + Duration::from_secs(30);
        let status = loop {
            if let Some(s) = child.try_wait().unwrap() {
                break s;
            }
            assert!(
                Instant::now() < until,
                "mpirun did not end after quit_vfleet"
            );
            std::thread::sleep(Duration::from_millis(100));
        };
        assert!(status.success(), "{status:?}");
        no_process_left(d);
    }
}
