//! End-to-end test of the GUI (issue 13): `vfleet --gui` driven in a real headless
//! Chromium through chromedriver (WebDriver over plain HTTP on the loopback), by clicks,
//! drags and keys in the page, and compared pixel for pixel with scripts run by
//! `vfleet script.tcl` in the same state.
//!
//! Needs Debian's `chromium` and `chromium-driver` (scripts/browser_setup.sh installs
//! them; `VFLEET_CHROMIUM` / `VFLEET_CHROMEDRIVER` name other binaries) and the legacy
//! files of ../shared. Without them it skips with a note, unless
//! `VFLEET_REQUIRE_BROWSER=1` / `VFLEET_REQUIRE_SHARED=1`. With `VFLEET_SCREENSHOTS=DIR`
//! the screenshots of every window are also written to DIR.

mod common;

use serde_json::{json, Value};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

mod gui_harness;

use gui_harness::*;

// ------------------------------------------------------------------ pictures

/// RGBA bytes and size of a PNG.
fn decode(png: &[u8]) -> (Vec<u8>, u32, u32) {
    let img = image::load_from_memory(png)
        .expect("not a picture")
        .to_rgba8();
    let (w, h) = img.dimensions();
    (img.into_raw(), w, h)
}

fn assert_same_picture(what: &str, got: &[u8], want_file: &Path) {
    let (g, gw, gh) = decode(got);
    let (w, ww, wh) = common::read_rgba(want_file);
    assert_eq!((gw, gh), (ww, wh), "{what}: size");
    let differing = g.chunks(4).zip(w.chunks(4)).filter(|(a, b)| a != b).count();
    assert_eq!(
        differing,
        0,
        "{what}: {differing} of {} pixels differ from {}",
        gw * gh,
        want_file.display()
    );
}

/// The picture the page shows in the main image, once it shows image `serial`.
fn shown_image(page: &Browser, serial: u64) -> Vec<u8> {
    page.wait_js(
        &format!("the page to show image {serial}"),
        Duration::from_secs(30),
        &format!("const i = document.getElementById('main-image'); return !i.hidden && i.complete && i.dataset.serial === '{serial}';"),
    );
    let src = page
        .js(
            "return document.getElementById('main-image').src;",
            json!([]),
        )
        .as_str()
        .unwrap()
        .to_string();
    assert!(src.contains(&format!("serial={serial}")), "{src}");
    let r = http_get(&src);
    assert_eq!(r.status(), 200, "{src}");
    assert_eq!(r.header("Content-Type"), Some("image/png"));
    let mut bytes = Vec::new();
    std::io::Read::read_to_end(&mut r.into_reader(), &mut bytes).unwrap();
    bytes
}

/// Clicks Go! and waits for the image after `before` to be shown; returns its serial.
fn go(page: &Browser, before: u64) -> u64 {
    page.click("#btn-go");
    wait_for("a new image", Duration::from_secs(60), || {
        let n = page.state()["image"]["serial"].as_u64()?;
        (n > before).then_some(n)
    })
}

fn image_serial(page: &Browser) -> u64 {
    page.state()["image"]["serial"].as_u64().unwrap_or(0)
}

/// A Tcl word for a number the state gave (f32 values printed to round-trip).
fn num(v: &Value) -> String {
    v.as_f64().map(|x| x.to_string()).unwrap()
}

// ------------------------------------------------------------------ the trackball rule (§6.4)

fn tb_vector(x: f64, y: f64) -> [f64; 3] {
    let (hw, hh) = (95.0, 95.0);
    let (mut px, mut py) = ((x - hw) / hw, (hh - y) / hh);
    let len = (px * px + py * py).sqrt();
    if len > 0.8 {
        px *= 0.8 / len;
        py *= 0.8 / len;
        [px, py, 0.0]
    } else {
        [px, py, (0.64 - len * len).sqrt()]
    }
}

/// R(axis, angle) taking `s` onto `e`, row-major.
fn rotation_between(s: [f64; 3], e: [f64; 3]) -> [f64; 9] {
    let a = [
        s[1] * e[2] - s[2] * e[1],
        s[2] * e[0] - s[0] * e[2],
        s[0] * e[1] - s[1] * e[0],
    ];
    let ns = (s[0] * s[0] + s[1] * s[1] + s[2] * s[2]).sqrt();
    let ne = (e[0] * e[0] + e[1] * e[1] + e[2] * e[2]).sqrt();
    let c = (s[0] * e[0] + s[1] * e[1] + s[2] * e[2]) / (ns * ne);
    let n = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
    let (x, y, z) = (a[0] / n, a[1] / n, a[2] / n);
    let sn = (1.0 - c * c).sqrt();
    let k = 1.0 - c;
    [
        c + x * x * k,
        x * y * k - z * sn,
        x * z * k + y * sn,
        y * x * k + z * sn,
        c + y * y * k,
        y * z * k - x * sn,
        z * x * k - y * sn,
        z * y * k + x * sn,
        c + z * z * k,
    ]
}

// ------------------------------------------------------------------ the test

struct Shots {
    dirs: Vec<PathBuf>,
}

impl Shots {
    fn save(&self, name: &str, png: &[u8]) {
        assert!(decode(png).1 > 0, "screenshot {name}");
        for d in &self.dirs {
            std::fs::write(d.join(format!("{name}.png")), png).unwrap();
        }
    }
}

fn window_shot(page: &Browser, shots: &Shots, name: &str, win: &str) {
    page.click(&format!("#{win} .win-title .win-caption"));
    shots.save(name, &page.element_screenshot(&format!("#{win}")));
}

#[test]
fn the_page_drives_the_session_like_a_script() {
    let t0 = Instant::now();
    let (Some(vortices), Some(sample)) = (
        vfleet::shared::shared_file("legacy/vortices.hdf"),
        vfleet::shared::shared_file("legacy/sample.tfn"),
    ) else {
        return;
    };
    let Some((chromium, chromedriver)) = browser_binaries() else {
        return;
    };
    let tmp = tempfile::tempdir().unwrap();
    let root = tmp.path().join("root");
    std::fs::create_dir_all(root.join("sub")).unwrap();
    std::fs::copy(&vortices, root.join("vortices.hdf")).unwrap();
    std::fs::copy(&sample, root.join("sample.tfn")).unwrap();
    let shot_dir = tmp.path().join("screenshots");
    std::fs::create_dir_all(&shot_dir).unwrap();
    let mut dirs = vec![shot_dir.clone()];
    if let Some(d) = std::env::var_os("VFLEET_SCREENSHOTS") {
        std::fs::create_dir_all(&d).unwrap();
        dirs.push(PathBuf::from(d));
    }
    let shots = Shots { dirs };

    let server = Server::start(&root, &[]);
    let url = server.url.clone();
    assert!(url.starts_with("http://127.0.0.1:"), "{url}");

    // ---- security: no token, another origin, paths outside --root
    let no_token = http_get(&format!("{}/api/state", server.base));
    assert_eq!(no_token.status(), 403);
    let wrong_token = http_get(&format!(
        "{}/api/state?token=00{}",
        server.base,
        &server.token[2..]
    ));
    assert_eq!(wrong_token.status(), 403);
    let page_no_token = http_get(&format!("{}/", server.base));
    assert_eq!(page_no_token.status(), 403);
    let cross = ureq::get(&format!("{}/api/state?token={}", server.base, server.token))
        .set("Origin", "http://evil.example")
        .call();
    match cross {
        Err(ureq::Error::Status(403, _)) => {}
        other => panic!("a cross-origin request was not refused: {other:?}"),
    }
    let cross_post = ureq::post(&format!("{}/api/tcl?token={}", server.base, server.token))
        .set("Origin", "http://evil.example")
        .set("Content-Type", "application/json")
        .send_string(r#"{"words":["resize_image","10","10"]}"#);
    assert!(
        matches!(cross_post, Err(ureq::Error::Status(403, _))),
        "a cross-origin POST was not refused"
    );
    assert_eq!(server.get("/api/files?dir=..").status(), 400);
    assert_eq!(server.get("/api/files?dir=/etc").status(), 400);
    for bad in ["../vortices.hdf", "/etc/passwd", "sub/../../x.hdf"] {
        let r = ureq::post(&format!("{}/api/tcl?token={}", server.base, server.token))
            .set("Content-Type", "application/json")
            .send_string(&json!({"words": ["load_data", {"path": bad}]}).to_string());
        match r {
            Err(ureq::Error::Status(400, r)) => {
                let v: Value = serde_json::from_str(&r.into_string().unwrap()).unwrap();
                assert_eq!(v["ok"], false, "{v}");
            }
            other => panic!("the path {bad} was not refused with 400: {other:?}"),
        }
    }
    #[cfg(unix)]
    {
        std::os::unix::fs::symlink("/etc", root.join("escape")).unwrap();
        assert_eq!(server.get("/api/files?dir=escape").status(), 400);
    }
    let s = server.state();
    assert_eq!(s["volumes"], json!([]), "a refused request changed nothing");
    assert_eq!(s["size"], json!([300, 300]));

    // ---- the page
    let driver = Driver::start(chromium, &chromedriver);
    let page = driver.browser(&tmp.path().join("profile1"));
    page.goto(&url);
    page.wait_js(
        "the page to connect",
        Duration::from_secs(20),
        "return !!window.vfleet && !!window.vfleet.state && document.getElementById('conn-status').textContent === 'connected';",
    );

    // ---- File → Open Data File, File → Open Transfer Function, Go!
    page.menu("menu-file", "mi-open-data");
    // A file that is no data: the Tcl error shows in the dialog and in the messages.
    page.type_into("#file-name", "sample.tfn");
    page.click("#file-ok");
    page.wait_js(
        "the dialog's error",
        Duration::from_secs(10),
        "return document.getElementById('file-error').textContent.includes('sample.tfn') && !document.getElementById('win-file').hidden;",
    );
    page.wait_js(
        "the error in the messages",
        Duration::from_secs(10),
        "return Array.from(document.querySelectorAll('#messages .msg.error')).some(e => e.textContent.includes('sample.tfn'));",
    );
    assert_eq!(page.state()["volumes"], json!([]));
    page.click("#file-list li[data-name='vortices.hdf']");
    page.click("#file-ok");
    wait_for("the data volume", Duration::from_secs(30), || {
        (page.state()["volumes"].as_array()?.len() == 1).then_some(())
    });
    page.wait_js(
        "the file dialog to close",
        Duration::from_secs(5),
        "return document.getElementById('win-file').hidden;",
    );
    assert!(page.text("#volume-list").contains("vortices.hdf"));
    page.menu("menu-file", "mi-open-tfun");
    page.click("#file-list li[data-name='sample.tfn']");
    page.click("#file-ok");
    wait_for("the transfer function", Duration::from_secs(30), || {
        page.state()["tfun"].is_object().then_some(())
    });
    let serial_a = go(&page, 0);
    let png_a = shown_image(&page, serial_a);
    let mut reference = String::from(
        "load_data vortices.hdf\nload_tfun sample.tfn\nrender\nsave_image ref_a.png\n",
    );

    // ---- a trackball drag (render on release off), then Go!
    page.click("#render-on-release");
    assert_eq!(
        page.js(
            "return document.getElementById('render-on-release').checked;",
            json!([])
        ),
        false
    );
    let moves = [
        (-30, 10),
        (-25, 8),
        (-18, 5),
        (-10, 0),
        (0, -5),
        (10, -10),
        (20, -15),
        (30, -20),
        (40, -25),
    ];
    page.drag("#trackball", 0, &moves);
    let orientation = wait_for("the rotation", Duration::from_secs(30), || {
        let s = page.state();
        let m = s["orientation"].as_array()?.clone();
        (m.len() == 9 && m[0].as_f64()? < 0.99999 && s["busy"] != true).then_some(m)
    });
    assert_eq!(
        image_serial(&page),
        serial_a,
        "no render on release when it is off"
    );
    // The rotation follows §6.4 from the drag's first to last point (95,95 = centre).
    let want = rotation_between(
        tb_vector(95.0 + moves[0].0 as f64, 95.0 + moves[0].1 as f64),
        tb_vector(95.0 + moves[8].0 as f64, 95.0 + moves[8].1 as f64),
    );
    for (i, w) in want.iter().enumerate() {
        let got = orientation[i].as_f64().unwrap();
        assert!(
            (got - w).abs() < 0.02,
            "orientation[{i}] = {got}, the trackball rule gives {w}"
        );
    }
    let frames = page.js("return window.vfleet.previewFrames();", json!([]));
    assert!(
        frames.as_u64().unwrap_or(0) >= 1,
        "no drag preview was shown ({frames})"
    );
    let serial_b = go(&page, serial_a);
    let png_b = shown_image(&page, serial_b);
    let words: Vec<String> = orientation.iter().map(num).collect();
    reference.push_str(&format!(
        "set_orientation {}\nrender\nsave_image ref_b.png\n",
        words.join(" ")
    ));

    // ---- the editor: draw entries 40..60 of the table's alpha, Set, Go!
    page.menu("menu-tfun", "mi-tfun-editor");
    let table = ".tf-panel[data-path='0']";
    page.click(&format!("{table} .tf-ch[data-ch='a']"));
    // The graph is 256 × 101 shown at 512 × 202 (+1 px border): entry e at x = 2e + 1
    // from the left, level y at 2y + 1 from the top; the centre is (257, 102).
    let at = |entry: i64, level: i64| (2 * entry + 2 - 257, 2 * level + 2 - 102);
    page.drag(
        &format!("{table} .tf-canvas"),
        0,
        &[at(40, 50), at(45, 50), at(52, 50), at(60, 50)],
    );
    page.wait_js(
        "the edit to be pending",
        Duration::from_secs(5),
        "return !document.getElementById('tfun-pending').hidden;",
    );
    let pending = page.js("return window.vfleet.pendingCommands('0');", json!([]));
    assert_eq!(pending.as_array().map(|a| a.len()), Some(1), "{pending}");
    assert_eq!(pending[0][1], "set_entries");
    assert_eq!(pending[0][3], "a");
    let before_set = page.state()["serial"].as_u64().unwrap();
    page.click(&format!("{table} > .tf-head .tf-set"));
    let echoed = wait_for("the echoed set_entries", Duration::from_secs(30), || {
        let v = page.js(
            "return Array.from(document.querySelectorAll('#messages .msg.cmd .text')).map(e => e.textContent).filter(t => t.startsWith('tfun set_entries'));",
            json!([]),
        );
        let v = v.as_array()?.clone();
        (!v.is_empty() && page.state()["serial"].as_u64()? > before_set).then(|| {
            v.iter()
                .map(|x| x.as_str().unwrap().to_string())
                .collect::<Vec<_>>()
        })
    });
    assert_eq!(echoed.len(), 1, "{echoed:?}");
    let cmd = &echoed[0];
    assert!(cmd.starts_with("tfun set_entries 0 a 40 "), "{cmd}");
    // §10.3: level 50 is written back as ⌊256·50/100⌋ = 128.
    let values: Vec<&str> = cmd.split_whitespace().skip(5).collect();
    assert_eq!(values.len(), 21, "{cmd}");
    assert!(values.iter().all(|v| *v == "128"), "{cmd}");
    let a = &page.state()["tfun"]["children"][0]["tfun"]["a"];
    assert_eq!(a[40], 128);
    assert_eq!(a[60], 128);
    assert!(
        page.js(
            "return document.getElementById('tfun-pending').hidden;",
            json!([])
        ) == true,
        "Set leaves no pending edit"
    );
    window_shot(&page, &shots, "editor", "win-tfun");
    page.click("#win-tfun .win-close");
    let serial_c = go(&page, serial_b);
    let png_c = shown_image(&page, serial_c);
    assert_ne!(
        decode(&png_b).0,
        decode(&png_c).0,
        "the edit changes the picture"
    );
    reference.push_str(&format!("{cmd}\nrender\nsave_image ref_c.png\n"));

    // ---- a slice view at X = 20, then alpha scaled
    page.menu("menu-slices", "mi-slice-x");
    let slice = "#win-slice-1";
    page.wait_js(
        "the slice view",
        Duration::from_secs(20),
        "const i = document.querySelector('#win-slice-1 .slice-img'); return !!i && i.dataset.index === '25' && !i.hidden;",
    );
    page.type_into(&format!("{slice} .slice-index"), "20\u{E004}");
    page.wait_js(
        "slice 20",
        Duration::from_secs(20),
        "const i = document.querySelector('#win-slice-1 .slice-img'); return i.dataset.index === '20' && i.complete;",
    );
    let slice_raw = page.image_bytes(&format!("{slice} .slice-img"));
    page.click(&format!("{slice} .slice-alpha"));
    page.wait_js(
        "the alpha-scaled slice",
        Duration::from_secs(20),
        "const i = document.querySelector('#win-slice-1 .slice-img'); return i.dataset.alpha === '1' && i.complete;",
    );
    let slice_alpha = page.image_bytes(&format!("{slice} .slice-img"));
    window_shot(&page, &shots, "slices", "win-slice-1");
    page.click("#win-slice-1 .win-close");
    reference.push_str(
        "save_slice x 20 ref_slice.png\nsave_slice x 20 ref_slice_alpha.png -alpha_scaled\n",
    );

    // ---- the same state from a script: the same pictures, pixel for pixel
    let out = common::run_script(&root, "reference.tcl", &reference);
    assert!(
        out.status.success(),
        "{reference}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_same_picture(
        "Go! after opening the files",
        &png_a,
        &root.join("ref_a.png"),
    );
    assert_same_picture("Go! after the trackball", &png_b, &root.join("ref_b.png"));
    assert_same_picture(
        "Go! after the editor's Set",
        &png_c,
        &root.join("ref_c.png"),
    );
    assert_same_picture("the X slice view", &slice_raw, &root.join("ref_slice.png"));
    assert_same_picture(
        "the alpha-scaled slice view",
        &slice_alpha,
        &root.join("ref_slice_alpha.png"),
    );

    // ---- the logger
    page.click("#menu-logger .menu-title");
    page.wait_js(
        "a render complete line in the logger",
        Duration::from_secs(10),
        "return document.getElementById('log-lines').textContent.includes('render complete');",
    );
    page.js(
        "const s = document.getElementById('log-filter'); s.value = 'raycaster 1/1'; s.dispatchEvent(new Event('change'));",
        json!([]),
    );
    let filtered = page.js(
        "return Array.from(document.querySelectorAll('#log-lines .log-line')).map(e => e.textContent);",
        json!([]),
    );
    let filtered = filtered.as_array().unwrap();
    assert!(!filtered.is_empty());
    assert!(
        filtered
            .iter()
            .all(|l| l.as_str().unwrap().starts_with("[raycaster 1/1]")),
        "{filtered:?}"
    );

    window_shot(&page, &shots, "logger", "win-logger");
    page.click("#win-logger .win-close");

    // ---- the Tcl console: result, error, history
    page.click("#menu-console .menu-title");
    page.keys("#console-input", "expr {6 * 7}\u{E007}");
    page.wait_js(
        "the console's result",
        Duration::from_secs(10),
        "return Array.from(document.querySelectorAll('#console-output .out')).some(e => e.textContent === '42');",
    );
    page.keys("#console-input", "no_such_command 1\u{E007}");
    page.wait_js(
        "the console's error",
        Duration::from_secs(10),
        "return Array.from(document.querySelectorAll('#console-output .err')).some(e => e.textContent.includes('no_such_command'));",
    );
    page.keys("#console-input", "\u{E013}"); // ArrowUp
    assert_eq!(
        page.js(
            "return document.getElementById('console-input').value;",
            json!([])
        ),
        "no_such_command 1"
    );
    page.js(
        "document.getElementById('console-input').value = '';",
        json!([]),
    );
    // The console's commands are echoed with their source, and its errors reach the messages.
    page.wait_js(
        "the console's echo",
        Duration::from_secs(10),
        "return Array.from(document.querySelectorAll('#messages .msg.error')).some(e => e.querySelector('.src').textContent === '[console]');",
    );

    window_shot(&page, &shots, "console", "win-console");
    page.click("#win-console .win-close");

    // ---- Load Tcl Script runs `source FILE`; Abort Script stops it at its next command
    std::fs::write(root.join("loop.tcl"), "while 1 { get_control opacity }\n").unwrap();
    page.menu("menu-file", "mi-load-script");
    page.click("#file-list li[data-name='loop.tcl']");
    page.click("#file-ok");
    page.wait_js(
        "the script to run",
        Duration::from_secs(10),
        "return document.getElementById('busy-indicator').dataset.busy === '1';",
    );
    page.menu("menu-file", "mi-abort-script");
    page.wait_js(
        "script aborted in the load dialog",
        Duration::from_secs(10),
        "return document.getElementById('file-error').textContent.includes('script aborted');",
    );
    page.wait_js(
        "script aborted in the messages",
        Duration::from_secs(10),
        "return Array.from(document.querySelectorAll('#messages .msg.error')).some(e => e.textContent.includes('script aborted'));",
    );
    page.click("#win-file .win-close");

    // ---- camera controls: fovea 20, Set, add to the list; a middle-drag shift
    page.menu("menu-render", "mi-camera");
    assert_eq!(
        page.js(
            "return document.getElementById('cam-from-z').value;",
            json!([])
        ),
        "5"
    );
    page.type_into("#cam-fovea", "20");
    page.click("#cam-set");
    wait_for("the fovea", Duration::from_secs(10), || {
        (page.state()["camera"]["fovea"].as_f64()? == 20.0).then_some(())
    });
    page.click("#cam-add");
    wait_for("the camera list", Duration::from_secs(10), || {
        (page.state()["camera_list"].as_array()?.len() == 1).then_some(())
    });
    let at_before = page.state()["camera"]["at"].clone();
    page.drag("#image-frame", 1, &[(0, 0), (15, 0), (30, 0)]);
    page.wait_js(
        "the shift",
        Duration::from_secs(10),
        &format!(
            "return JSON.stringify(window.vfleet.state.camera.at) !== {:?};",
            at_before.to_string()
        ),
    );
    assert!(
        page.text("#messages").contains("camera shift 0.1 0 at"),
        "the shift is 30 of 300 pixels, at only: {}",
        page.text("#messages")
    );
    // A Tcl error from a dialog shows in the dialog and in the messages.
    page.type_into("#cam-hither", "abc");
    page.click("#cam-set");
    page.wait_js(
        "the camera dialog's error",
        Duration::from_secs(10),
        "return document.getElementById('cam-error').textContent.includes('abc');",
    );
    page.click("#cam-revert");

    // ---- renderer and quality settings
    page.menu("menu-render", "mi-renderer");
    page.click("#ctl-specular");
    wait_for("specular on", Duration::from_secs(10), || {
        (page.state()["controls"]["specular"] == true).then_some(())
    });
    page.menu("menu-render", "mi-quality");
    page.js(
        "const s = document.getElementById('q-opacity_limit'); s.value = '0.8'; s.dispatchEvent(new Event('input')); s.dispatchEvent(new Event('change'));",
        json!([]),
    );
    wait_for("the opacity limit", Duration::from_secs(10), || {
        let v = page.state()["quality"]["opacity_limit"].as_f64()?;
        ((v - 0.8).abs() < 1e-6).then_some(())
    });

    // ---- Save Session as Script: it replays to the same picture
    let serial_d = go(&page, serial_c);
    let png_d = shown_image(&page, serial_d);
    page.menu("menu-file", "mi-save-session");
    page.type_into("#file-name", "session.tcl");
    page.click("#file-ok");
    wait_for("session.tcl", Duration::from_secs(20), || {
        root.join("session.tcl").exists().then_some(())
    });
    page.wait_js(
        "the save dialog to close",
        Duration::from_secs(10),
        "return document.getElementById('win-file').hidden;",
    );
    let session = std::fs::read_to_string(root.join("session.tcl")).unwrap();
    let replay = format!("{session}\nrender\nsave_image replay.png\n");
    let out = common::run_script(&root, "replay.tcl", &replay);
    assert!(
        out.status.success(),
        "{replay}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_same_picture(
        "the saved session, replayed",
        &png_d,
        &root.join("replay.png"),
    );

    // ---- Save Image with the format chooser: the extension follows the format
    page.menu("menu-file", "mi-save-image");
    page.js(
        "const f = document.getElementById('file-image-format'); f.value = 'png'; f.dispatchEvent(new Event('change'));",
        json!([]),
    );
    assert_eq!(
        page.js(
            "return document.getElementById('file-name').value;",
            json!([])
        ),
        "image.png"
    );
    page.click("#file-ok");
    wait_for("image.png", Duration::from_secs(20), || {
        root.join("image.png").exists().then_some(())
    });
    page.wait_js(
        "the save dialog to close",
        Duration::from_secs(10),
        "return document.getElementById('win-file').hidden;",
    );
    assert_same_picture("Save Image", &png_d, &root.join("image.png"));

    // ---- tear off, image sizes seen by a second page, and back
    page.click("#btn-tearoff");
    page.wait_js(
        "the torn-off copy",
        Duration::from_secs(10),
        "return !!document.querySelector('#tearoffs .tearoff img') && document.querySelector('#tearoffs .tearoff img').complete;",
    );
    let page2 = driver.browser(&tmp.path().join("profile2"));
    page2.goto(&url);
    page2.wait_js(
        "the second page to connect",
        Duration::from_secs(20),
        "return !!window.vfleet && !!window.vfleet.state && document.getElementById('conn-status').textContent === 'connected';",
    );
    page.menu("menu-image", "mi-size-320x240");
    page2.wait_js(
        "the second page to see 320 × 240",
        Duration::from_secs(10),
        "return document.getElementById('size-text').textContent === '320 × 240';",
    );
    page2.wait_js(
        "the second page to see the command",
        Duration::from_secs(10),
        "return document.getElementById('messages').textContent.includes('resize_image 320 240');",
    );
    page2.menu("menu-image", "mi-size-300x300");
    page.wait_js(
        "the first page to see 300 × 300",
        Duration::from_secs(10),
        "return document.getElementById('size-text').textContent === '300 × 300';",
    );

    // ---- screenshots of every window
    window_shot(&page, &shots, "camera", "win-camera");
    window_shot(&page, &shots, "renderer", "win-renderer");
    window_shot(&page, &shots, "quality", "win-quality");
    page.js(
        "const z = document.getElementById('image-zoom'); z.value = '2'; z.dispatchEvent(new Event('change'));",
        json!([]),
    );
    shots.save("desktop", &page.screenshot());
    for w in ["win-camera", "win-renderer", "win-quality"] {
        page.click(&format!("#{w} .win-close"));
    }
    shots.save("main", &page.screenshot());
    for (name, p) in [("first", &page), ("second", &page2)] {
        let severe: Vec<String> = p.severe_logs();
        assert!(
            severe.is_empty(),
            "JavaScript errors on the {name} page: {severe:?}"
        );
    }
    drop(page2);

    // ---- Abort Render: a long render (4000 × 4000, trilinear: tens of seconds here),
    // set up through the Free Size dialog and the Renderer Settings, stops at once.
    page.menu("menu-image", "mi-size-free");
    page.type_into("#size-w", "4000");
    page.type_into("#size-h", "4000");
    page.click("#size-ok");
    wait_for("4000 × 4000", Duration::from_secs(10), || {
        (page.state()["size"] == json!([4000, 4000])).then_some(())
    });
    page.menu("menu-render", "mi-renderer");
    page.click("#ctl-trilin");
    wait_for("trilinear on", Duration::from_secs(10), || {
        (page.state()["controls"]["trilin"] == true).then_some(())
    });
    page.click("#btn-go");
    page.wait_js(
        "the busy indicator",
        Duration::from_secs(10),
        "return document.getElementById('busy-indicator').dataset.busy === '1';",
    );
    let abort_at = Instant::now();
    page.click("#btn-abort");
    page.wait_js(
        "render aborted in the page",
        Duration::from_secs(10),
        "return document.getElementById('messages').textContent.includes('render aborted');",
    );
    assert!(abort_at.elapsed() < Duration::from_secs(10));
    page.wait_js(
        "the busy indicator to stop",
        Duration::from_secs(10),
        "return document.getElementById('busy-indicator').dataset.busy === '0';",
    );
    assert!(page.text("#main-error").contains("render aborted"));
    let severe = page.severe_logs();
    assert!(severe.is_empty(), "JavaScript errors: {severe:?}");
    eprintln!(
        "e2e_gui: done in {:.1} s; screenshots in {}",
        t0.elapsed().as_secs_f64(),
        shot_dir.display()
    );
}
