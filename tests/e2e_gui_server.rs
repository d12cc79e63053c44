//! The GUI's server without a browser: `vfleet --gui` started as a user starts it, and
//! spoken to over HTTP as the page speaks to it. The guards (token, origin, root), a Tcl
//! error leaving the session as it was, the pushed events reaching every listener, the
//! drag preview, Abort Render, slices, Save session as script, and one session driven by
//! a script, the page and the REPL together. (`tests/e2e_gui.rs` drives the page itself
//! in Chromium.)

mod common;

use serde_json::{json, Value};
use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdin, Command, Stdio};
use std::time::{Duration, Instant};

/// A running `vfleet --gui`, killed when dropped.
struct Gui {
    child: Child,
    base: String,
    token: String,
    stdin: Option<ChildStdin>,
}

impl Drop for Gui {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn start(dir: &Path, extra: &[&str], env: &[(&str, &str)]) -> Gui {
    let mut cmd = Command::new(common::vfleet_bin());
    cmd.current_dir(dir)
        .args(["--gui", "--port", "0", "--root", "."])
        .args(extra)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::null());
    for (k, v) in env {
        cmd.env(k, v);
    }
    let mut child = cmd.spawn().expect("start vfleet --gui");
    let stdout = child.stdout.take().unwrap();
    let mut line = String::new();
    BufReader::new(stdout).read_line(&mut line).unwrap();
    let url = line.trim().to_string();
    let (base, token) = url
        .split_once("/?token=")
        .unwrap_or_else(|| panic!("no URL printed: {url:?}"));
    assert!(base.starts_with("http://127.0.0.1:"), "{url}");
    assert_eq!(token.len(), 32);
    Gui {
        base: base.to_string(),
        token: token.to_string(),
        stdin: child.stdin.take(),
        child,
    }
}

fn agent() -> ureq::Agent {
    ureq::AgentBuilder::new()
        .timeout(Duration::from_secs(120))
        .build()
}

impl Gui {
    fn url(&self, path: &str) -> String {
        format!("{}{path}", self.base)
    }

    /// A GET with the token: (status, body).
    fn get(&self, path: &str) -> (u16, Vec<u8>) {
        let r = agent()
            .get(&self.url(path))
            .set("X-VFleet-Token", &self.token)
            .call();
        let resp = match r {
            Ok(r) => r,
            Err(ureq::Error::Status(_, r)) => r,
            Err(e) => panic!("GET {path}: {e}"),
        };
        let status = resp.status();
        let mut body = Vec::new();
        std::io::Read::read_to_end(&mut resp.into_reader(), &mut body).unwrap();
        (status, body)
    }

    fn post_raw(&self, path: &str, body: &str, headers: &[(&str, &str)]) -> (u16, String) {
        let mut req = agent().post(&self.url(path));
        for (k, v) in headers {
            req = req.set(k, v);
        }
        match req.send_string(body) {
            Ok(r) => (r.status(), r.into_string().unwrap()),
            Err(ureq::Error::Status(code, r)) => (code, r.into_string().unwrap()),
            Err(e) => panic!("POST {path}: {e}"),
        }
    }

    /// Runs Tcl words as the page's dialogs do; panics unless HTTP 200.
    fn words(&self, words: Value) -> Value {
        let (code, body) = self.post_raw(
            "/api/tcl",
            &json!({ "words": words }).to_string(),
            &[("X-VFleet-Token", &self.token)],
        );
        assert_eq!(code, 200, "{body}");
        serde_json::from_str(&body).unwrap()
    }

    fn tcl(&self, script: &str) -> Value {
        let (code, body) = self.post_raw(
            "/api/tcl",
            &json!({ "script": script, "source": "console" }).to_string(),
            &[("X-VFleet-Token", &self.token)],
        );
        assert_eq!(code, 200, "{body}");
        serde_json::from_str(&body).unwrap()
    }

    fn state(&self) -> Value {
        let (code, body) = self.get("/api/state");
        assert_eq!(code, 200);
        serde_json::from_slice(&body).unwrap()
    }

    /// The event stream, read on a thread: (name, data) pairs.
    fn events(&self) -> crossbeam_channel::Receiver<(String, Value)> {
        let (tx, rx) = crossbeam_channel::unbounded();
        let resp = agent()
            .get(&self.url(&format!("/api/events?token={}", self.token)))
            .call()
            .expect("event stream");
        std::thread::spawn(move || {
            let mut name = String::new();
            for line in BufReader::new(resp.into_reader()).lines() {
                let Ok(line) = line else { return };
                if let Some(n) = line.strip_prefix("event: ") {
                    name = n.to_string();
                } else if let Some(d) = line.strip_prefix("data: ") {
                    let v: Value = serde_json::from_str(d).unwrap();
                    if tx.send((name.clone(), v)).is_err() {
                        return;
                    }
                }
            }
        });
        rx
    }
}

/// Waits (bounded) for an event satisfying `want`.
fn wait_for(
    rx: &crossbeam_channel::Receiver<(String, Value)>,
    what: &str,
    mut want: impl FnMut(&str, &Value) -> bool,
) -> Value {
    let deadline = Instant::now() + Duration::from_secs(60);
    while let Some(left) = deadline.checked_duration_since(Instant::now()) {
        match rx.recv_timeout(left) {
            Ok((n, v)) if want(&n, &v) => return v,
            Ok(_) => {}
            Err(_) => break,
        }
    }
    panic!("no event: {what}");
}

/// A folder with the demo volume (96³ is the size the preview rate is quoted for; the
/// tests use 32³ to stay quick) and the project's demo transfer function.
fn demo_root(n: usize) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let root = dir.path().join("root");
    std::fs::create_dir_all(root.join("out")).unwrap();
    vfleet::demo::write(
        &vfleet::demo::DemoSpec::cube(n, vfleet::demo::Kind::Mixed),
        &root.join("demo.h5"),
    )
    .unwrap();
    let tfn = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/data/vortex.tfn");
    std::fs::copy(tfn, root.join("vortex.tfn")).unwrap();
    (dir, root)
}

fn load_demo(gui: &Gui) {
    let r = gui.words(json!(["load_data", {"path": "demo.h5"}]));
    assert_eq!(r["ok"], true, "{r}");
    let r = gui.words(json!(["load_tfun", {"path": "vortex.tfn"}]));
    assert_eq!(r["ok"], true, "{r}");
}

#[test]
fn the_guards_refuse_and_change_nothing() {
    let (_d, root) = demo_root(16);
    std::os::unix::fs::symlink("/etc", root.join("etc_link")).unwrap();
    let gui = start(&root, &[], &[]);
    let plain = |path: &str| match agent().get(&gui.url(path)).call() {
        Ok(r) => r.status(),
        Err(ureq::Error::Status(c, _)) => c,
        Err(e) => panic!("{e}"),
    };
    // No token, a wrong token: 403 everywhere, even for a path that does not exist.
    for path in [
        "/",
        "/app.js",
        "/api/state",
        "/api/events",
        "/api/image.png",
        "/nothing",
    ] {
        assert_eq!(plain(path), 403, "{path}");
    }
    assert_eq!(
        plain("/api/state?token=00000000000000000000000000000000"),
        403
    );
    assert_eq!(plain(&format!("/api/state?token={}", gui.token)), 200);
    assert_eq!(plain(&format!("/nothing?token={}", gui.token)), 404);
    let (code, _) = gui.post_raw("/api/tcl", r#"{"script":"resize_image 10 10"}"#, &[]);
    assert_eq!(code, 403);
    // The page gets the token written in.
    let (code, page) = gui.get("/");
    assert_eq!(code, 200);
    assert!(String::from_utf8_lossy(&page).contains(&gui.token));
    let before = gui.state();
    // Another origin, even with the token: refused.
    let tok = gui.token.clone();
    for headers in [
        vec![
            ("X-VFleet-Token", tok.as_str()),
            ("Origin", "http://evil.example"),
        ],
        vec![
            ("X-VFleet-Token", tok.as_str()),
            ("Sec-Fetch-Site", "cross-site"),
        ],
    ] {
        let (code, body) = gui.post_raw("/api/tcl", r#"{"script":"resize_image 10 10"}"#, &headers);
        assert_eq!(code, 403, "{body}");
        assert!(body.contains("cross-origin"), "{body}");
    }
    // The page's own origin passes.
    let own = gui.base.clone();
    let (code, _) = gui.post_raw(
        "/api/tcl",
        r#"{"script":"get_control opacity"}"#,
        &[("X-VFleet-Token", &tok), ("Origin", &own)],
    );
    assert_eq!(code, 200);
    // Paths outside the root.
    for bad in ["../demo.h5", "/etc/passwd", "etc_link/passwd", "etc_link"] {
        let (code, body) = gui.post_raw(
            "/api/tcl",
            &json!({"words": ["load_data", {"path": bad}]}).to_string(),
            &[("X-VFleet-Token", &tok)],
        );
        assert_eq!(code, 400, "{bad}: {body}");
        assert!(body.contains("refused"), "{body}");
        let (code, _) = gui.get(&format!("/api/files?dir={bad}"));
        assert_eq!(code, 400, "{bad}");
    }
    // Malformed requests.
    for body in [
        "{",
        "[]",
        r#"{"words": []}"#,
        r#"{"words": [{"file": "x"}]}"#,
        r#"{"script": "x", "source": "evil"}"#,
    ] {
        let (code, text) = gui.post_raw("/api/tcl", body, &[("X-VFleet-Token", &tok)]);
        assert_eq!(code, 400, "{body}: {text}");
        assert!(text.contains("\"ok\":false"), "{text}");
    }
    for body in [
        r#"{"width": 0, "height": 10, "angle": 0, "axis": [0,1,0]}"#,
        r#"{"width": 10.5, "height": 10, "angle": 0, "axis": [0,1,0]}"#,
        r#"{"width": 10, "height": 10, "angle": 0, "axis": [0,1]}"#,
    ] {
        let (code, _) = gui.post_raw("/api/preview", body, &[("X-VFleet-Token", &tok)]);
        assert_eq!(code, 400, "{body}");
    }
    for q in ["axis=w&index=1", "axis=x&index=0", "axis=x&index=1&alpha=2"] {
        assert_eq!(gui.get(&format!("/api/slice.png?{q}")).0, 400, "{q}");
    }
    // A Tcl error is reported, and the session is as it was.
    let r = gui.tcl("rotate 30 x 0 0");
    assert_eq!(r["ok"], false);
    assert_eq!(r["error"], "expected floating-point number but got \"x\"");
    let r = gui.words(json!(["resize_image", "64"]));
    assert_eq!(
        r["error"],
        "wrong # args: should be \"resize_image width height\""
    );
    let after = gui.state();
    assert_eq!(before["serial"], after["serial"]);
    // The file browser lists the root, folders first, links inside the root followed.
    let (code, body) = gui.get("/api/files?dir=.");
    assert_eq!(code, 200);
    let v: Value = serde_json::from_slice(&body).unwrap();
    let names: Vec<&str> = v["entries"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e["name"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["out", "demo.h5", "vortex.tfn"]);
}

#[test]
fn pictures_slices_preview_and_session_script() {
    let (_d, root) = demo_root(32);
    let gui = start(&root, &[], &[]);
    assert_eq!(gui.get("/api/image.png").0, 404);
    load_demo(&gui);
    let r = gui.tcl(
        "rotate 25 0 1 0; rotate -10 1 0 0; set_control opacity 1.5; resize_image 96 80; render",
    );
    assert_eq!(r["ok"], true, "{r}");
    let st = gui.state();
    assert_eq!(st["size"], json!([96, 80]));
    assert_eq!(st["image"]["width"], 96);
    assert_eq!(st["volumes"][0]["dims"], json!([32, 32, 32]));
    assert!(st["tfun"]["kind"].as_str().is_some());
    // The served picture is what save_image writes.
    let (code, png) = gui.get("/api/image.png");
    assert_eq!(code, 200);
    let r = gui.words(json!(["save_image", {"path": "out/gui.png"}]));
    assert_eq!(r["ok"], true, "{r}");
    assert_eq!(png, std::fs::read(root.join("out/gui.png")).unwrap());
    // A slice view is save_slice's picture.
    let (code, slice) = gui.get("/api/slice.png?axis=y&index=7&alpha=1");
    assert_eq!(code, 200);
    let r = gui.words(json!(["save_slice", "y", "7", {"path": "out/s.png"}, "-alpha_scaled"]));
    assert_eq!(r["ok"], true, "{r}");
    assert_eq!(slice, std::fs::read(root.join("out/s.png")).unwrap());
    // The preview is a picture of the asked size; it changes neither the orientation nor
    // the last image, and its frames leave no renderer lines in the log.
    let rx = gui.events();
    let req = agent()
        .post(&gui.url("/api/preview"))
        .set("X-VFleet-Token", &gui.token)
        .send_string(r#"{"width": 40, "height": 30, "angle": 15, "axis": [0, 1, 0]}"#)
        .unwrap();
    let mut bytes = Vec::new();
    std::io::Read::read_to_end(&mut req.into_reader(), &mut bytes).unwrap();
    let img = image::load_from_memory(&bytes).unwrap();
    assert_eq!((img.width(), img.height()), (40, 30));
    let st2 = gui.state();
    assert_eq!(st["orientation"], st2["orientation"]);
    assert_eq!(st["image"], st2["image"]);
    let r = gui.tcl("resize_image 97 81; render; resize_image 96 80");
    assert_eq!(r["ok"], true, "{r}");
    wait_for(&rx, "the next render's log", |n, v| {
        let line = v["line"].as_str().unwrap_or("");
        assert!(
            !(n == "log" && line.contains("  40   30")),
            "a preview frame was logged: {line}"
        );
        n == "log" && line.contains("render started:   97   81")
    });
    // The preview is the picture `rotate` then `render` gives at that size.
    let r = gui.tcl("set keep [get_orientation]; rotate 15 0 1 0; resize_image 40 30; render");
    assert_eq!(r["ok"], true, "{r}");
    let (_, rotated) = gui.get("/api/image.png");
    assert_eq!(
        image::load_from_memory(&rotated).unwrap().to_rgba8(),
        img.to_rgba8()
    );
    let r = gui.tcl("set_orientation {*}$keep; resize_image 96 80; render");
    assert_eq!(r["ok"], true, "{r}");
    // Save session as script replays to the same picture.
    let r = gui.words(json!(["save_session", {"path": "out/session.tcl"}]));
    assert_eq!(r["ok"], true, "{r}");
    let out = Command::new(common::vfleet_bin())
        .current_dir(root.join("out"))
        .args(["-q", "session.tcl", "replay.png"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(
        std::fs::read(root.join("out/replay.png")).unwrap(),
        std::fs::read(root.join("out/gui.png")).unwrap()
    );
}

#[test]
fn every_listener_sees_every_client() {
    let (_d, root) = demo_root(16);
    std::fs::write(root.join("setup.tcl"), "resize_image 50 40\n").unwrap();
    let mut gui = start(&root, &["-i", "setup.tcl"], &[]);
    let a = gui.events();
    let b = gui.events();
    // The script's command shows in the state (the URL is printed before the script
    // runs, so a listener may see the state before it too).
    for rx in [&a, &b] {
        wait_for(rx, "the script's state", |n, v| {
            n == "state" && v["size"] == json!([50, 40])
        });
    }
    // A page's command reaches both listeners, as a command and as state.
    load_demo(&gui);
    for rx in [&a, &b] {
        wait_for(rx, "the load echoed", |n, v| {
            n == "command" && v["command"].as_str().unwrap().starts_with("load_tfun ")
        });
        wait_for(rx, "the volume in the state", |n, v| {
            n == "state" && v["volumes"].as_array().is_some_and(|l| l.len() == 1)
        });
    }
    // The REPL on the terminal drives the same session.
    let stdin = gui.stdin.as_mut().unwrap();
    writeln!(stdin, "resize_image 33 22").unwrap();
    writeln!(stdin, "render").unwrap();
    stdin.flush().unwrap();
    for rx in [&a, &b] {
        // The three come in any order (log lines travel on their own thread).
        let mut seen = [false; 3];
        wait_for(rx, "the REPL's command, its image and the log", |n, v| {
            seen[0] |=
                n == "command" && v["source"] == "repl" && v["command"] == "resize_image 33 22";
            seen[1] |= n == "log" && v["line"].as_str().unwrap().contains("render complete");
            seen[2] |= n == "state" && v["image"]["width"] == 33;
            seen.iter().all(|s| *s)
        });
    }
    // Load Tcl Script: an animation's frames reach the pages as they are made, before
    // the `source` command ends.
    std::fs::write(
        root.join("anim.tcl"),
        "foreach a {10 20 30} { rotate $a 0 1 0; render }\n",
    )
    .unwrap();
    let serial = gui.state()["image"]["serial"].as_u64().unwrap();
    let r = gui.words(json!(["source", {"path": "anim.tcl"}]));
    assert_eq!(r["ok"], true, "{r}");
    let mut frames = Vec::new();
    wait_for(&a, "the source command's end", |n, v| {
        match v["image"]["serial"].as_u64() {
            Some(f) if n == "state" && f > serial => frames.push(f),
            _ => {}
        }
        n == "command" && v["command"].as_str().unwrap().starts_with("source ")
    });
    frames.dedup();
    assert_eq!(frames, [serial + 1, serial + 2, serial + 3]);
    // End of the REPL's input ends the program, with status 0.
    drop(gui.stdin.take());
    let deadline = Instant::now() + Duration::from_secs(30);
    loop {
        if let Some(status) = gui.child.try_wait().unwrap() {
            assert!(status.success());
            break;
        }
        assert!(
            Instant::now() < deadline,
            "vfleet did not end with its REPL"
        );
        std::thread::sleep(Duration::from_millis(50));
    }
}

#[test]
fn abort_render_stops_a_long_render() {
    let (_d, root) = demo_root(32);
    let gui = start(&root, &["-T", "1"], &[]);
    load_demo(&gui);
    let rx = gui.events();
    let base = gui.base.clone();
    let token = gui.token.clone();
    let r = gui.tcl("set_control trilin 1; resize_image 5000 5000");
    assert_eq!(r["ok"], true, "{r}");
    let started = Instant::now();
    let render = std::thread::spawn(move || {
        agent()
            .post(&format!("{base}/api/tcl"))
            .set("X-VFleet-Token", &token)
            .send_string(r#"{"script": "render"}"#)
            .unwrap()
            .into_string()
            .unwrap()
    });
    wait_for(&rx, "the render running", |n, v| {
        n == "busy" && v["busy"] == true && v["command"] == "render"
    });
    let (code, _) = gui.post_raw("/api/abort", "{}", &[("X-VFleet-Token", &gui.token)]);
    assert_eq!(code, 200);
    let reply: Value = serde_json::from_str(&render.join().unwrap()).unwrap();
    assert_eq!(reply["ok"], false);
    // Caught in the render, or (had the abort come first) by the command itself.
    assert!(
        reply["error"] == "render aborted" || reply["error"] == "script aborted",
        "{reply}"
    );
    assert!(
        started.elapsed() < Duration::from_secs(20),
        "{:?}",
        started.elapsed()
    );
    // The session goes on.
    let r = gui.tcl("set_control trilin 0; resize_image 64 64; render");
    assert_eq!(r["ok"], true, "{r}");
}

#[test]
fn the_renderer_tree_under_the_gui() {
    let (_d, root) = demo_root(32);
    let gui = start(&root, &["-n", "4"], &[]);
    let rx = gui.events();
    load_demo(&gui);
    let r = gui.tcl("resize_image 64 64; render");
    assert_eq!(r["ok"], true, "{r}");
    assert_eq!(gui.state()["mode"]["renderers"], 4);
    let mut seen = std::collections::BTreeSet::new();
    while seen.len() < 4 {
        let v = wait_for(&rx, "four ray casters' render complete", |n, v| {
            n == "log" && v["line"].as_str().unwrap().contains("render complete")
        });
        let line = v["line"].as_str().unwrap().to_string();
        seen.insert(line.split(']').next().unwrap().to_string());
    }
    // The tree's picture is local mode's.
    let (_, tree_png) = gui.get("/api/image.png");
    let script = "load_data demo.h5\nload_tfun vortex.tfn\nresize_image 64 64\nrender\nsave_image out/local.png\n";
    let out = common::run_script(&root, "local.tcl", script);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(tree_png, std::fs::read(root.join("out/local.png")).unwrap());
}

#[test]
fn open_data_file_options() {
    // The Open Data File dialog's choices, as `load_data` options.
    let (_d, root) = demo_root(8);
    let raw: Vec<u8> = (0..16 * 16 * 16u32).map(|i| (i % 251) as u8).collect();
    std::fs::write(root.join("cube.raw"), &raw).unwrap();
    let script = "\
puts [catch {load_data -format raw cube.raw} m]:$m
puts [catch {load_data -format hdf4 demo.h5} m]:$m
puts [catch {load_data -format gif demo.h5} m]:$m
puts [catch {load_data -size 1 2 demo.h5} m]:$m
puts [catch {load_data -size 1 0 1 demo.h5} m]:$m
puts [catch {load_data -dims 16 16 16 cube.raw} m]:$m
load_data -format raw -dims 16 16 16 -type u8 -size 2 1 1 cube.raw
puts [dict get [data_info 1] box]
puts [catch {load_data -format raw -dims 16 16 16 -type u8 -size 1 1 1 cube.raw} m]:$m
load_data -format raw -dims 16 16 16 -type u8 cube.raw
puts [dict get [data_info 2] box]
";
    let out = common::run_script(&root, "open.tcl", script);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout);
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(
        lines[0],
        "1:a raw file needs -dims nx ny nz and -type u8|u16|f32"
    );
    assert_eq!(
        lines[1],
        "1:Data load failed on demo.h5: not an HDF4 file (it is HDF5)"
    );
    assert_eq!(
        lines[2],
        "1:bad format \"gif\": must be auto, hdf4, hdf5, or raw"
    );
    assert_eq!(lines[3], "1:option \"-size\" needs x y z");
    assert_eq!(
        lines[4],
        "1:bad size \"1 0 1\": must be three positive lengths"
    );
    assert_eq!(lines[5], "1:-dims and -type go with -format raw");
    assert_eq!(lines[6], "-1.0 -0.5 -0.5 1.0 0.5 0.5");
    assert!(lines[7].contains("incommensurate"), "{}", lines[7]);
    assert_eq!(lines[8], "-1.0 -0.5 -0.5 1.0 0.5 0.5");
}

#[test]
fn a_prelude_and_a_script_with_arguments_run_before_serving() {
    let (_d, root) = demo_root(8);
    std::fs::write(root.join("pre.tcl"), "set height 13\n").unwrap();
    // A Latin-1 byte in a comment, as legacy scripts have.
    std::fs::write(
        root.join("main.tcl"),
        b"# turn 360\xb0\nresize_image [lindex $argv 0] $height\n",
    )
    .unwrap();
    let gui = start(&root, &["-s", "pre.tcl", "main.tcl", "21"], &[]);
    let rx = gui.events();
    wait_for(&rx, "the script's size", |n, v| {
        n == "state" && v["size"] == json!([21, 13])
    });
    let r = gui.tcl("list $argv0 $argv");
    assert_eq!(r["result"], "main.tcl 21");
}
