//! The harness of the GUI's browser test (`tests/e2e_gui.rs`): the processes it starts
//! (`vfleet --gui`, chromedriver), a small WebDriver client over plain HTTP on the
//! loopback, and a browser window showing the page.

use serde_json::{json, Value};
use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// The W3C name of an element reference in WebDriver JSON.
pub const ELEMENT: &str = "element-6066-11e4-a52e-4f735466cecf";

// ------------------------------------------------------------------ processes

/// A child process killed (and reaped) when dropped.
pub struct Proc(pub Child);

impl Drop for Proc {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

pub fn free_port() -> u16 {
    std::net::TcpListener::bind("127.0.0.1:0")
        .and_then(|l| l.local_addr())
        .map(|a| a.port())
        .expect("no free loopback port")
}

/// Polls `f` every 40 ms until it gives `Some`, for at most `timeout`.
pub fn wait_for<T>(what: &str, timeout: Duration, mut f: impl FnMut() -> Option<T>) -> T {
    let start = Instant::now();
    loop {
        if let Some(v) = f() {
            return v;
        }
        if start.elapsed() > timeout {
            panic!("timed out after {timeout:?} waiting for {what}");
        }
        std::thread::sleep(Duration::from_millis(40));
    }
}

pub fn browser_binaries() -> Option<(PathBuf, PathBuf)> {
    let from_env = |var: &str, default: &str| {
        std::env::var_os(var)
            .map(PathBuf::from)
            .unwrap_or_else(|| PathBuf::from(default))
    };
    let chromium = from_env("VFLEET_CHROMIUM", "/usr/bin/chromium");
    let driver = from_env("VFLEET_CHROMEDRIVER", "/usr/bin/chromedriver");
    if chromium.exists() && driver.exists() {
        return Some((chromium, driver));
    }
    let missing = format!(
        "{} or {} not found (run scripts/browser_setup.sh)",
        chromium.display(),
        driver.display()
    );
    if std::env::var("VFLEET_REQUIRE_BROWSER").is_ok_and(|v| v == "1") {
        panic!("VFLEET_REQUIRE_BROWSER=1 but {missing}");
    }
    eprintln!("note: skipping the GUI test: {missing}");
    None
}

/// `vfleet --gui` on a free port, serving `root`; `url` is the printed URL with its token.
pub struct Server {
    pub _proc: Proc,
    pub url: String,
    pub base: String,
    pub token: String,
}

impl Server {
    pub fn start(root: &Path, env: &[(&str, &str)]) -> Server {
        let mut cmd = Command::new(crate::common::vfleet_bin());
        cmd.args(["--gui", "--port", "0", "--root"])
            .arg(root)
            .current_dir(root)
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(Stdio::from(
                std::fs::File::create(root.join("vfleet-gui.log")).unwrap(),
            ));
        for (k, v) in env {
            cmd.env(k, v);
        }
        let mut child = cmd.spawn().expect("cannot start vfleet --gui");
        let stdout = child.stdout.take().unwrap();
        let proc = Proc(child);
        let (tx, rx) = std::sync::mpsc::channel();
        std::thread::spawn(move || {
            for line in BufReader::new(stdout).lines().map_while(Result::ok) {
                if line.starts_with("http://") {
                    let _ = tx.send(line);
                }
            }
        });
        let url = rx
            .recv_timeout(Duration::from_secs(30))
            .expect("vfleet --gui printed no URL");
        let base = url.split("/?").next().unwrap().to_string();
        let token = url.split("token=").nth(1).expect("no token in the URL");
        assert_eq!(token.len(), 32, "the token is 128 bits in hex: {url}");
        Server {
            _proc: proc,
            base,
            token: token.to_string(),
            url,
        }
    }

    pub fn get(&self, path_and_query: &str) -> ureq::Response {
        let sep = if path_and_query.contains('?') {
            '&'
        } else {
            '?'
        };
        http_get(&format!(
            "{}{path_and_query}{sep}token={}",
            self.base, self.token
        ))
    }

    pub fn state(&self) -> Value {
        serde_json::from_str(&self.get("/api/state").into_string().unwrap()).unwrap()
    }
}

/// A GET whose status is returned, not turned into an error.
pub fn http_get(url: &str) -> ureq::Response {
    match ureq::get(url).timeout(Duration::from_secs(30)).call() {
        Ok(r) => r,
        Err(ureq::Error::Status(_, r)) => r,
        Err(e) => panic!("GET {url}: {e}"),
    }
}

// ------------------------------------------------------------------ WebDriver

/// chromedriver on a free loopback port.
pub struct Driver {
    pub _proc: Proc,
    pub base: String,
    pub chromium: PathBuf,
}

impl Driver {
    pub fn start(chromium: PathBuf, chromedriver: &Path) -> Driver {
        let port = free_port();
        let proc = Proc(
            Command::new(chromedriver)
                .arg(format!("--port={port}"))
                .stdin(Stdio::null())
                .stdout(Stdio::null())
                .stderr(Stdio::null())
                .spawn()
                .expect("cannot start chromedriver"),
        );
        let base = format!("http://127.0.0.1:{port}");
        wait_for("chromedriver to be ready", Duration::from_secs(20), || {
            let r = ureq::get(&format!("{base}/status"))
                .timeout(Duration::from_secs(2))
                .call()
                .ok()?;
            let v: Value = serde_json::from_str(&r.into_string().ok()?).ok()?;
            (v["value"]["ready"] == true).then_some(())
        });
        Driver {
            _proc: proc,
            base,
            chromium,
        }
    }

    /// A new browser (its own profile in `profile`) with one window.
    pub fn browser(&self, profile: &Path) -> Browser {
        let caps = json!({"capabilities": {"alwaysMatch": {
            "browserName": "chrome",
            "goog:loggingPrefs": {"browser": "ALL"},
            "goog:chromeOptions": {
                "binary": self.chromium,
                "args": ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
                         "--no-first-run", "--disable-background-networking",
                         "--disable-component-update", "--disable-sync",
                         "--disable-dev-shm-usage",
                         format!("--user-data-dir={}", profile.display()),
                         "--window-size=1400,1000"]
            }
        }}});
        let v = wd(&self.base, "POST", "/session", Some(caps)).expect("cannot start Chromium");
        Browser {
            base: format!("{}/session/{}", self.base, v["sessionId"].as_str().unwrap()),
        }
    }
}

/// One WebDriver command: the `value` of the answer, or the driver's error.
pub fn wd(base: &str, method: &str, path: &str, body: Option<Value>) -> Result<Value, String> {
    let url = format!("{base}{path}");
    let req = ureq::request(method, &url).timeout(Duration::from_secs(90));
    let res = match body {
        Some(b) => req
            .set("Content-Type", "application/json")
            .send_string(&b.to_string()),
        None if method == "POST" => req
            .set("Content-Type", "application/json")
            .send_string("{}"),
        None => req.call(),
    };
    let text = match res {
        Ok(r) => r.into_string().map_err(|e| e.to_string())?,
        Err(ureq::Error::Status(code, r)) => {
            let t = r.into_string().unwrap_or_default();
            return Err(format!("{method} {path}: HTTP {code}: {t}"));
        }
        Err(e) => return Err(format!("{method} {path}: {e}")),
    };
    let v: Value = serde_json::from_str(&text).map_err(|e| format!("{e}: {text}"))?;
    Ok(v["value"].clone())
}

/// A WebDriver session: one browser window showing the page.
pub struct Browser {
    pub base: String,
}

impl Drop for Browser {
    fn drop(&mut self) {
        let _ = wd(&self.base, "DELETE", "", None);
    }
}

impl Browser {
    pub fn cmd(&self, method: &str, path: &str, body: Option<Value>) -> Value {
        wd(&self.base, method, path, body).unwrap_or_else(|e| panic!("{e}"))
    }

    pub fn goto(&self, url: &str) {
        self.cmd("POST", "/url", Some(json!({ "url": url })));
    }

    /// Runs JavaScript in the page (`return …` gives the value).
    pub fn js(&self, script: &str, args: Value) -> Value {
        self.cmd(
            "POST",
            "/execute/sync",
            Some(json!({"script": script, "args": args})),
        )
    }

    /// Runs asynchronous JavaScript: the script calls `done(value)`.
    pub fn js_async(&self, script: &str) -> Value {
        let body = format!("const done = arguments[arguments.length - 1]; {script}");
        self.cmd(
            "POST",
            "/execute/async",
            Some(json!({"script": body, "args": []})),
        )
    }

    pub fn find(&self, css: &str) -> Value {
        let v = self
            .cmd(
                "POST",
                "/elements",
                Some(json!({"using": "css selector", "value": css})),
            )
            .as_array()
            .cloned()
            .unwrap_or_default();
        v.into_iter()
            .next()
            .unwrap_or_else(|| panic!("no element {css}"))
    }

    pub fn eid(&self, css: &str) -> String {
        self.find(css)[ELEMENT].as_str().unwrap().to_string()
    }

    pub fn click(&self, css: &str) {
        // Waits for the element to be there and shown (dialogs open asynchronously).
        let id = wait_for(
            &format!("{css} to be shown"),
            Duration::from_secs(10),
            || {
                let shown = self.js(
                "const e = document.querySelector(arguments[0]); return !!e && e.offsetParent !== null && !e.disabled;",
                json!([css]),
            );
                (shown == true).then(|| self.eid(css))
            },
        );
        self.cmd("POST", &format!("/element/{id}/click"), None);
    }

    /// Opens a menu and clicks one of its items.
    pub fn menu(&self, menu: &str, item: &str) {
        self.click(&format!("#{menu} .menu-title"));
        self.click(&format!("#{item}"));
    }

    pub fn type_into(&self, css: &str, text: &str) {
        let id = self.eid(css);
        self.cmd("POST", &format!("/element/{id}/clear"), None);
        self.cmd(
            "POST",
            &format!("/element/{id}/value"),
            Some(json!({ "text": text })),
        );
    }

    pub fn keys(&self, css: &str, text: &str) {
        let id = self.eid(css);
        self.cmd(
            "POST",
            &format!("/element/{id}/value"),
            Some(json!({ "text": text })),
        );
    }

    pub fn text(&self, css: &str) -> String {
        self.js(
            "const e = document.querySelector(arguments[0]); return e ? e.textContent : null;",
            json!([css]),
        )
        .as_str()
        .unwrap_or("")
        .to_string()
    }

    /// The state as the page last received it.
    pub fn state(&self) -> Value {
        self.js(
            "return window.vfleet ? window.vfleet.state : null;",
            json!([]),
        )
    }

    /// Waits for a JavaScript condition to be true in the page.
    pub fn wait_js(&self, what: &str, timeout: Duration, script: &str) {
        let start = Instant::now();
        while self.js(script, json!([])) != true {
            if start.elapsed() > timeout {
                panic!(
                    "timed out after {timeout:?} waiting for {what}\n{}",
                    self.diagnose()
                );
            }
            std::thread::sleep(Duration::from_millis(40));
        }
    }

    /// What the page shows, for a failure's message: the last messages, open windows'
    /// error lines, the slice views.
    pub fn diagnose(&self) -> String {
        let v = self.js(
            "const m = document.getElementById('messages'); \
             const errs = Array.from(document.querySelectorAll('.window:not([hidden]) .win-error')).map(e => e.textContent).filter(t => t); \
             const slices = Array.from(document.querySelectorAll('.slice-img')).map(i => JSON.stringify(i.dataset) + ' hidden=' + i.hidden + ' complete=' + i.complete); \
             return 'messages: ' + (m ? m.innerText.slice(-1500) : '') + '\\nerrors: ' + JSON.stringify(errs) + '\\nslices: ' + slices.join('; ');",
            json!([]),
        );
        v.as_str().unwrap_or("").to_string()
    }

    /// Pointer actions: `moves` are (x, y) offsets from the element's centre, the button
    /// pressed at the first and released at the last.
    pub fn drag(&self, css: &str, button: u32, moves: &[(i64, i64)]) {
        let id = self.eid(css);
        let origin = json!({ ELEMENT: id });
        let mut actions = vec![
            json!({"type": "pointerMove", "duration": 0, "origin": origin,
            "x": moves[0].0, "y": moves[0].1}),
        ];
        actions.push(json!({"type": "pointerDown", "button": button}));
        for &(x, y) in &moves[1..] {
            actions.push(
                json!({"type": "pointerMove", "duration": 60, "origin": origin,
                "x": x, "y": y}),
            );
        }
        actions.push(json!({"type": "pointerUp", "button": button}));
        self.cmd(
            "POST",
            "/actions",
            Some(json!({"actions": [{"type": "pointer", "id": "mouse",
                "parameters": {"pointerType": "mouse"}, "actions": actions}]})),
        );
        self.cmd("DELETE", "/actions", None);
    }

    pub fn screenshot(&self) -> Vec<u8> {
        b64(self.cmd("GET", "/screenshot", None).as_str().unwrap())
    }

    pub fn element_screenshot(&self, css: &str) -> Vec<u8> {
        let id = self.eid(css);
        b64(self
            .cmd("GET", &format!("/element/{id}/screenshot"), None)
            .as_str()
            .unwrap())
    }

    /// The bytes of an image element's picture, as the page holds them (blob or URL).
    pub fn image_bytes(&self, css: &str) -> Vec<u8> {
        let v = self.js_async(&format!(
            "const img = document.querySelector({css:?});
             fetch(img.src).then(r => r.arrayBuffer()).then(b => {{
               const u = new Uint8Array(b); let s = '';
               for (let i = 0; i < u.length; i += 8192) s += String.fromCharCode.apply(null, u.subarray(i, i + 8192));
               done(btoa(s));
             }}).catch(e => done('ERROR ' + e));"
        ));
        let s = v.as_str().unwrap();
        assert!(!s.starts_with("ERROR"), "{css}: {s}");
        b64(s)
    }

    /// Severe console messages (JavaScript errors, failed loads).
    pub fn severe_logs(&self) -> Vec<String> {
        let logs = wd(
            &self.base,
            "POST",
            "/se/log",
            Some(json!({"type": "browser"})),
        )
        .unwrap_or(Value::Null);
        logs.as_array()
            .map(|a| {
                a.iter()
                    .filter(|l| l["level"] == "SEVERE")
                    .map(|l| l["message"].as_str().unwrap_or("").to_string())
                    .collect()
            })
            .unwrap_or_default()
    }
}

pub fn b64(s: &str) -> Vec<u8> {
    let val = |c: u8| -> u32 {
        match c {
            b'A'..=b'Z' => (c - b'A') as u32,
            b'a'..=b'z' => (c - b'a' + 26) as u32,
            b'0'..=b'9' => (c - b'0' + 52) as u32,
            b'+' => 62,
            b'/' => 63,
            _ => panic!("bad base64 byte {c}"),
        }
    };
    let bytes: Vec<u8> = s
        .bytes()
        .filter(|c| !c.is_ascii_whitespace() && *c != b'=')
        .collect();
    let mut out = Vec::with_capacity(bytes.len() * 3 / 4);
    for chunk in bytes.chunks(4) {
        let mut n = 0u32;
        for (i, &c) in chunk.iter().enumerate() {
            n |= val(c) << (18 - 6 * i);
        }
        out.push((n >> 16) as u8);
        if chunk.len() > 2 {
            out.push((n >> 8) as u8);
        }
        if chunk.len() > 3 {
            out.push(n as u8);
        }
    }
    out
}
