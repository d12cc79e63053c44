//! The GUI's two figures, measured through the server as the page uses it:
//!
//! * **Drag preview rate**: while the trackball is dragged the page asks for one
//!   `POST /api/preview` at a time (128×128, the page's preview size) with the rotation so
//!   far; frames per second = 1 / the median round trip, PNG included.
//! * **Go! to picture**: `POST /api/tcl render`, then `GET /api/image.png` (what the page
//!   does on the `state` event that follows), from the click's request to the last byte of
//!   the picture, at the default 300×300 and at 512×512.
//!
//! For the 96³ demo volume (the one `scripts/demo.sh` renders) and, when `../shared` is
//! there, the legacy `vortices.hdf` with `sample.tfn`. The page's own decode and paint are
//! not included (a few milliseconds for these sizes in Chromium).
//!
//! Run with `cargo build --release --workspace --bins && cargo run -p vfleet-bench
//! --release --bin gui_bench [-- frames]`.

use std::io::{BufRead, BufReader, Read};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};
use vfleet_bench::median;

struct Gui {
    child: std::process::Child,
    base: String,
    token: String,
    agent: ureq::Agent,
}

impl Drop for Gui {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

impl Gui {
    fn start(vfleet: &Path, root: &Path) -> anyhow::Result<Gui> {
        let mut child = Command::new(vfleet)
            .args(["--gui", "--port", "0", "-q", "--root"])
            .arg(root)
            .current_dir(root)
            .stdout(Stdio::piped())
            .stdin(Stdio::null())
            .spawn()?;
        let mut line = String::new();
        BufReader::new(child.stdout.take().expect("piped")).read_line(&mut line)?;
        let (base, token) = line
            .trim()
            .split_once("/?token=")
            .ok_or_else(|| anyhow::anyhow!("no URL printed: {line:?}"))?;
        Ok(Gui {
            base: base.into(),
            token: token.into(),
            agent: ureq::AgentBuilder::new()
                .timeout(Duration::from_secs(600))
                .build(),
            child,
        })
    }

    fn post(&self, path: &str, body: &str) -> anyhow::Result<Vec<u8>> {
        let r = self
            .agent
            .post(&format!("{}{path}", self.base))
            .set("X-VFleet-Token", &self.token)
            .send_string(body)?;
        let mut out = Vec::new();
        r.into_reader().read_to_end(&mut out)?;
        Ok(out)
    }

    fn get(&self, path: &str) -> anyhow::Result<Vec<u8>> {
        let r = self
            .agent
            .get(&format!("{}{path}", self.base))
            .set("X-VFleet-Token", &self.token)
            .call()?;
        let mut out = Vec::new();
        r.into_reader().read_to_end(&mut out)?;
        Ok(out)
    }

    fn tcl(&self, script: &str) -> anyhow::Result<()> {
        let body = serde_json::json!({ "script": script }).to_string();
        let v: serde_json::Value = serde_json::from_slice(&self.post("/api/tcl", &body)?)?;
        anyhow::ensure!(v["ok"] == true, "{script}: {}", v["error"]);
        Ok(())
    }
}

/// A PNG's pixels as a VFleet image (for timing its encoders; the colours are taken as
/// they are).
fn image_from_png(png: &[u8]) -> anyhow::Result<vfleet::image::Image> {
    let dec = image::load_from_memory(png)?.to_rgba8();
    let mut img = vfleet::image::Image::new(dec.width() as usize, dec.height() as usize);
    for (x, y, p) in dec.enumerate_pixels() {
        img.set(x as usize, y as usize, vfleet::color::Rgba8(p.0));
    }
    Ok(img)
}

fn case(
    vfleet: &Path,
    root: &Path,
    name: &str,
    data: &str,
    tfn: &str,
    frames: usize,
) -> anyhow::Result<()> {
    let gui = Gui::start(vfleet, root)?;
    gui.tcl(&format!("load_data {data}; load_tfun {tfn}; render"))?;
    let mut preview = Vec::new();
    for i in 0..frames * 4 {
        let body = format!(
            r#"{{"width":128,"height":128,"angle":{},"axis":[0.3,1,0.1]}}"#,
            i as f64 * 2.0
        );
        let t = Instant::now();
        let png = gui.post("/api/preview", &body)?;
        preview.push(t.elapsed().as_secs_f64() * 1e3);
        anyhow::ensure!(png.starts_with(b"\x89PNG"), "the preview is not a PNG");
    }
    let p = median(preview);
    println!(
        "{name:<14} drag preview 128²: median {p:6.2} ms per frame = {:6.1} frames/s",
        1e3 / p
    );
    for size in [300, 512] {
        gui.tcl(&format!("resize_image {size} {size}; render"))?;
        let mut go = Vec::new();
        for i in 0..frames {
            gui.tcl(&format!("rotate {} 0 1 0", 1 + i % 3))?;
            let t = Instant::now();
            gui.tcl("render")?;
            let png = gui.get(&format!("/api/image.png?serial={i}"))?;
            go.push(t.elapsed().as_secs_f64() * 1e3);
            anyhow::ensure!(png.starts_with(b"\x89PNG"), "the image is not a PNG");
        }
        println!(
            "{name:<14} Go! to picture {size}²: median {:6.2} ms",
            median(go)
        );
    }
    // What the PNG costs of that: the last 512² picture encoded again.
    let png = gui.get("/api/image.png")?;
    let rgba = image_from_png(&png)?;
    let mut encode = Vec::new();
    for _ in 0..frames {
        let t = Instant::now();
        let _ = rgba.to_png_bytes()?;
        encode.push(t.elapsed().as_secs_f64() * 1e3);
    }
    println!(
        "{name:<14} of which PNG encoding 512²: median {:6.2} ms ({} kB)",
        median(encode),
        png.len() / 1000
    );
    Ok(())
}

fn main() -> anyhow::Result<()> {
    let frames: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(11);
    let repo = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    let vfleet = repo.join("target/release/vfleet");
    anyhow::ensure!(
        vfleet.exists(),
        "build it first: cargo build --release --workspace --bins"
    );
    let dir = std::env::temp_dir().join(format!("vfleet-gui-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir)?;
    let demo = dir.join("demo.hdf");
    vfleet::demo::write(
        &vfleet::demo::DemoSpec::cube(96, vfleet::demo::Kind::Mixed),
        &demo,
    )?;
    std::fs::copy(
        repo.join("examples/data/vortex.tfn"),
        dir.join("vortex.tfn"),
    )?;
    println!(
        "gui_bench: {frames} frames a figure, medians; one vfleet --gui per case, default threads"
    );
    case(&vfleet, &dir, "demo 96³", "demo.hdf", "vortex.tfn", frames)?;
    let shared = std::env::var_os("VFLEET_SHARED")
        .map(PathBuf::from)
        .unwrap_or_else(|| repo.join("../shared"));
    let legacy = shared.join("legacy");
    if legacy.join("vortices.hdf").exists() {
        std::fs::copy(legacy.join("vortices.hdf"), dir.join("vortices.hdf"))?;
        std::fs::copy(legacy.join("sample.tfn"), dir.join("sample.tfn"))?;
        case(
            &vfleet,
            &dir,
            "vortices 48³",
            "vortices.hdf",
            "sample.tfn",
            frames,
        )?;
    } else {
        println!("(no {}: vortices skipped)", legacy.display());
    }
    let _ = std::fs::remove_dir_all(&dir);
    Ok(())
}
