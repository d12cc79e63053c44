//! The HTTP side: routes, the guards on every request, and the server's start on a
//! thread of its own (an actix-web system beside the renderer's actix system).
//!
//! The routes are those of `docs/gui.md`. Every request passes `AppState::guard` first
//! (token, then same origin), so an unknown path without the token is a 403, not a 404.

use crate::hub::{Event, Hub};
use crate::protocol::{Command, Reply, Request, Source};
use crate::security::{request_token, same_origin, token_matches, Refusal, Root};
use actix_web::http::{header, StatusCode};
use actix_web::{web, App, HttpRequest, HttpResponse, HttpServer, ResponseError};
use crossbeam_channel::{bounded, Sender};
use serde_json::{json, Value};
use std::net::{IpAddr, SocketAddr};
use std::path::PathBuf;
use std::sync::Arc;
use std::time::Duration;
use vfleet::slice::{SliceAxis, SliceMode};

/// How the GUI is served.
#[derive(Clone, Debug)]
pub struct GuiConfig {
    /// The address to listen on (`127.0.0.1` unless told otherwise).
    pub bind: IpAddr,
    /// The port (0: any free one).
    pub port: u16,
    /// The folder the file browser shows and every path the page sends must stay in.
    pub root: PathBuf,
}

/// What the page may ask to be done that is not a Tcl command: stop the running render
/// or script (the interpreter is busy then, so it cannot be asked in Tcl).
pub type AbortFn = Arc<dyn Fn() + Send + Sync>;

/// A served GUI.
pub struct Running {
    /// The address it listens on.
    pub addr: SocketAddr,
    /// The access token.
    pub token: String,
    /// The URL to open: `http://ADDR/?token=TOKEN`.
    pub url: String,
    handle: actix_web::dev::ServerHandle,
    thread: Option<std::thread::JoinHandle<()>>,
}

impl Running {
    /// Stops the server and waits for its thread.
    pub fn stop(mut self) {
        let handle = self.handle.clone();
        let _ = std::thread::spawn(move || {
            actix_web::rt::System::new().block_on(handle.stop(false));
        })
        .join();
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

/// Why a page's request failed: the HTTP status and a JSON body `{"ok":false,"error":…}`
/// (403 refusals are plain text).
#[derive(Debug, thiserror::Error)]
pub enum GuiError {
    /// A refused request (token, origin, path).
    #[error(transparent)]
    Refused(#[from] Refusal),
    /// A malformed request (HTTP 400).
    #[error("{0}")]
    BadRequest(String),
    /// Nothing to show yet (HTTP 404).
    #[error("{0}")]
    NotFound(String),
    /// The session cannot do it now (HTTP 409), e.g. a slice without a transfer function.
    #[error("{0}")]
    Conflict(String),
    /// The interpreter's thread is gone or did not answer (HTTP 503).
    #[error("{0}")]
    Unavailable(String),
}

impl ResponseError for GuiError {
    fn status_code(&self) -> StatusCode {
        match self {
            GuiError::Refused(Refusal::Path(_)) | GuiError::BadRequest(_) => {
                StatusCode::BAD_REQUEST
            }
            GuiError::Refused(_) => StatusCode::FORBIDDEN,
            GuiError::NotFound(_) => StatusCode::NOT_FOUND,
            GuiError::Conflict(_) => StatusCode::CONFLICT,
            GuiError::Unavailable(_) => StatusCode::SERVICE_UNAVAILABLE,
        }
    }
    fn error_response(&self) -> HttpResponse {
        let mut r = HttpResponse::build(self.status_code());
        r.insert_header((header::CACHE_CONTROL, "no-store"));
        match self {
            GuiError::Refused(Refusal::Token) | GuiError::Refused(Refusal::CrossOrigin) => r
                .content_type("text/plain; charset=utf-8")
                .body(self.to_string()),
            _ => r.json(json!({ "ok": false, "error": self.to_string() })),
        }
    }
}

/// How long a page waits for the interpreter before the request fails (a render can be
/// long; `VFLEET_RENDER_TIMEOUT` bounds those on the interpreter's side).
const REPLY_TIMEOUT: Duration = Duration::from_secs(3600);

/// Largest preview side in pixels.
pub const MAX_PREVIEW: usize = 1024;

/// What every handler shares.
pub struct AppState {
    hub: Arc<Hub>,
    requests: Sender<Request>,
    token: String,
    root: Root,
    abort_fn: AbortFn,
}

impl AppState {
    /// The guards every request passes: the token, then the same-origin rule.
    fn guard(&self, req: &HttpRequest) -> Result<(), GuiError> {
        let h = |name: header::HeaderName| req.headers().get(name).and_then(|v| v.to_str().ok());
        let given = request_token(
            req.query_string(),
            req.headers()
                .get("x-vfleet-token")
                .and_then(|v| v.to_str().ok()),
        );
        if !given.is_some_and(|g| token_matches(g, &self.token)) {
            return Err(Refusal::Token.into());
        }
        same_origin(
            h(header::HOST),
            h(header::ORIGIN),
            req.headers()
                .get("sec-fetch-site")
                .and_then(|v| v.to_str().ok()),
        )?;
        Ok(())
    }

    /// Sends `command` to the interpreter's thread and waits (off the server's threads)
    /// for the answer.
    async fn ask(&self, command: Command, source: Source, quiet: bool) -> Result<Reply, GuiError> {
        let (tx, rx) = bounded(1);
        self.requests
            .send(Request {
                command,
                source,
                quiet,
                reply: tx,
            })
            .map_err(|_| GuiError::Unavailable("the Tcl session has ended".into()))?;
        web::block(move || rx.recv_timeout(REPLY_TIMEOUT))
            .await
            .map_err(|e| GuiError::Unavailable(e.to_string()))?
            .map_err(|_| GuiError::Unavailable("no answer from the Tcl session".into()))
    }
}

type Shared = web::Data<AppState>;

fn no_store(mut r: actix_web::HttpResponseBuilder) -> actix_web::HttpResponseBuilder {
    r.insert_header((header::CACHE_CONTROL, "no-store"));
    r
}

async fn index(req: HttpRequest, st: Shared) -> Result<HttpResponse, GuiError> {
    st.guard(&req)?;
    Ok(no_store(HttpResponse::Ok())
        .content_type(crate::assets::INDEX.content_type)
        .body(crate::assets::index_with_token(&st.token)))
}

async fn asset(req: HttpRequest, st: Shared) -> Result<HttpResponse, GuiError> {
    st.guard(&req)?;
    let path = req.path();
    let a = crate::assets::FILES
        .iter()
        .find(|a| a.path == path)
        .ok_or_else(|| GuiError::NotFound(format!("no such page file: {path}")))?;
    Ok(no_store(HttpResponse::Ok())
        .content_type(a.content_type)
        .body(a.body))
}

async fn not_found(req: HttpRequest, st: Shared) -> Result<HttpResponse, GuiError> {
    st.guard(&req)?;
    Err(GuiError::NotFound(format!(
        "no such resource: {}",
        req.path()
    )))
}

async fn state(req: HttpRequest, st: Shared) -> Result<HttpResponse, GuiError> {
    st.guard(&req)?;
    Ok(no_store(HttpResponse::Ok()).json(st.hub.state()))
}

fn sse_frame(ev: &Event) -> web::Bytes {
    web::Bytes::from(format!("event: {}\ndata: {}\n\n", ev.name, ev.data))
}

async fn events(req: HttpRequest, st: Shared) -> Result<HttpResponse, GuiError> {
    st.guard(&req)?;
    let (first, rx) = st.hub.subscribe();
    let hub = st.hub.clone();
    let head = futures_util::stream::iter(
        first
            .into_iter()
            .map(|e| Ok::<_, actix_web::Error>(sse_frame(&e))),
    );
    let tail = futures_util::stream::unfold((rx, hub), |(mut rx, hub)| async move {
        use tokio::sync::broadcast::error::RecvError;
        let frame = match tokio::time::timeout(Duration::from_secs(15), rx.recv()).await {
            Ok(Ok(ev)) => sse_frame(&ev),
            // A listener that fell behind gets the whole state again.
            Ok(Err(RecvError::Lagged(_))) => sse_frame(&Event {
                name: "state",
                data: hub.state().to_string(),
            }),
            Ok(Err(RecvError::Closed)) => return None,
            // A comment now and then keeps proxies and tunnels from closing the stream.
            Err(_) => web::Bytes::from_static(b": keep-alive\n\n"),
        };
        Some((Ok::<_, actix_web::Error>(frame), (rx, hub)))
    });
    use futures_util::StreamExt;
    Ok(no_store(HttpResponse::Ok())
        .content_type("text/event-stream")
        .insert_header(("X-Accel-Buffering", "no"))
        .streaming(head.chain(tail)))
}

fn parse_json(body: &[u8]) -> Result<Value, GuiError> {
    serde_json::from_slice(body).map_err(|e| GuiError::BadRequest(format!("malformed JSON: {e}")))
}

/// The words of a `{"words": [...]}` body: strings as they are, `{"path": REL}` checked
/// against the root and made absolute.
fn words(st: &AppState, list: &[Value]) -> Result<Vec<String>, GuiError> {
    if list.is_empty() {
        return Err(GuiError::BadRequest("\"words\" is empty".into()));
    }
    list.iter()
        .enumerate()
        .map(|(i, w)| match w {
            Value::String(s) => Ok(s.clone()),
            Value::Number(n) => Ok(n.to_string()),
            Value::Object(o) => match o.get("path") {
                Some(Value::String(rel)) if o.len() == 1 => {
                    Ok(st.root.resolve(rel)?.to_string_lossy().into_owned())
                }
                _ => Err(GuiError::BadRequest(format!(
                    "word {i}: an object must be {{\"path\": \"relative/path\"}}"
                ))),
            },
            _ => Err(GuiError::BadRequest(format!(
                "word {i}: must be a string, a number or {{\"path\": …}}"
            ))),
        })
        .collect()
}

async fn tcl(req: HttpRequest, st: Shared, body: web::Bytes) -> Result<HttpResponse, GuiError> {
    st.guard(&req)?;
    let v = parse_json(&body)?;
    let source = match v.get("source").and_then(Value::as_str) {
        None | Some("gui") => Source::Gui,
        Some("console") => Source::Console,
        Some(other) => {
            return Err(GuiError::BadRequest(format!(
                "bad source \"{other}\": must be gui or console"
            )))
        }
    };
    let command = match (v.get("script"), v.get("words")) {
        (Some(Value::String(s)), None) => Command::Script(s.clone()),
        (None, Some(Value::Array(list))) => Command::Words(words(&st, list)?),
        _ => {
            return Err(GuiError::BadRequest(
                "the body must be {\"script\": \"TCL\"} or {\"words\": [...]}".into(),
            ))
        }
    };
    let r = st.ask(command, source, false).await?;
    let body = if r.ok {
        json!({ "ok": true, "result": r.text, "command": r.command })
    } else {
        json!({ "ok": false, "error": r.text, "command": r.command })
    };
    Ok(no_store(HttpResponse::Ok()).json(body))
}

fn number(v: &Value, key: &str) -> Result<f64, GuiError> {
    v.get(key)
        .and_then(Value::as_f64)
        .filter(|x| x.is_finite())
        .ok_or_else(|| GuiError::BadRequest(format!("\"{key}\" must be a finite number")))
}

async fn preview(req: HttpRequest, st: Shared, body: web::Bytes) -> Result<HttpResponse, GuiError> {
    st.guard(&req)?;
    let v = parse_json(&body)?;
    let side = |key: &str| -> Result<usize, GuiError> {
        let x = number(&v, key)?;
        if x.fract() != 0.0 || !(1.0..=MAX_PREVIEW as f64).contains(&x) {
            return Err(GuiError::BadRequest(format!(
                "\"{key}\" must be a whole number from 1 to {MAX_PREVIEW}"
            )));
        }
        Ok(x as usize)
    };
    let (w, h) = (side("width")?, side("height")?);
    let angle = number(&v, "angle")?;
    let axis = v
        .get("axis")
        .and_then(Value::as_array)
        .filter(|a| a.len() == 3 && a.iter().all(|x| x.as_f64().is_some_and(f64::is_finite)))
        .ok_or_else(|| GuiError::BadRequest("\"axis\" must be three finite numbers".into()))?;
    let mut words = vec![
        "render_preview".to_string(),
        w.to_string(),
        h.to_string(),
        angle.to_string(),
    ];
    words.extend(axis.iter().map(|x| x.to_string()));
    let r = st.ask(Command::Words(words), Source::Gui, true).await?;
    match (r.ok, r.png) {
        (true, Some(png)) => Ok(no_store(HttpResponse::Ok())
            .content_type("image/png")
            .body(png)),
        (true, None) => Err(GuiError::Conflict("the preview made no picture".into())),
        (false, _) => Err(GuiError::Conflict(r.text)),
    }
}

async fn abort_route(req: HttpRequest, st: Shared) -> Result<HttpResponse, GuiError> {
    st.guard(&req)?;
    (st.abort_fn)();
    Ok(no_store(HttpResponse::Ok()).json(json!({ "ok": true })))
}

async fn image(req: HttpRequest, st: Shared) -> Result<HttpResponse, GuiError> {
    st.guard(&req)?;
    let png = st
        .hub
        .image()
        .ok_or_else(|| GuiError::NotFound("no image yet: render first".into()))?;
    Ok(no_store(HttpResponse::Ok())
        .content_type("image/png")
        .body(png.as_ref().clone()))
}

type Query = web::Query<std::collections::HashMap<String, String>>;

async fn slice(req: HttpRequest, st: Shared, q: Query) -> Result<HttpResponse, GuiError> {
    st.guard(&req)?;
    let axis_word = q.get("axis").map(String::as_str).unwrap_or("");
    let axis = SliceAxis::from_name(axis_word).ok_or_else(|| {
        GuiError::BadRequest(format!("bad axis \"{axis_word}\": must be x, y or z"))
    })?;
    let index_word = q.get("index").map(String::as_str).unwrap_or("");
    let index: usize = index_word.parse().ok().filter(|&i| i >= 1).ok_or_else(|| {
        GuiError::BadRequest(format!(
            "bad index \"{index_word}\": must be a plane number from 1"
        ))
    })?;
    let mode = match q.get("alpha").map(String::as_str) {
        None | Some("0") => SliceMode::Raw,
        Some("1") => SliceMode::AlphaScaled,
        Some(other) => {
            return Err(GuiError::BadRequest(format!(
                "bad alpha \"{other}\": must be 0 or 1"
            )))
        }
    };
    let scene = st.hub.scene();
    let png = web::block(move || -> Result<Vec<u8>, GuiError> {
        let tf = scene
            .tfun
            .as_ref()
            .ok_or_else(|| GuiError::Conflict("cannot make slice: no transfer function loaded".into()))?;
        if let Some(v) = scene.volumes.iter().find(|v| v.data.is_empty()) {
            return Err(GuiError::Conflict(format!(
                "cannot make slice: {} was loaded remotely: its voxels are on the renderers' rank only",
                v.name
            )));
        }
        let vols: Vec<&vfleet::volume::DataVolume> = scene.volumes.iter().map(|v| &**v).collect();
        let img = vfleet::slice::slice_image(tf, &vols, axis, index - 1, mode)
            .map_err(|e| GuiError::Conflict(format!("cannot make slice: {e}")))?;
        img.to_png_bytes()
            .map_err(|e| GuiError::Conflict(e.to_string()))
    })
    .await
    .map_err(|e| GuiError::Unavailable(e.to_string()))??;
    Ok(no_store(HttpResponse::Ok())
        .content_type("image/png")
        .body(png))
}

async fn files(req: HttpRequest, st: Shared, q: Query) -> Result<HttpResponse, GuiError> {
    st.guard(&req)?;
    let rel = q.get("dir").map(String::as_str).unwrap_or(".");
    let dir = st.root.resolve(rel)?;
    let read = std::fs::read_dir(&dir)
        .map_err(|e| GuiError::BadRequest(format!("cannot list \"{rel}\": {e}")))?;
    let mut entries: Vec<(bool, String, u64)> = Vec::new();
    for e in read.flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        if name.starts_with('.') {
            continue;
        }
        // Follow links, but list only what stays inside the root.
        let Ok(target) = e.path().canonicalize() else {
            continue;
        };
        if !target.starts_with(st.root.path()) {
            continue;
        }
        let Ok(meta) = std::fs::metadata(&target) else {
            continue;
        };
        entries.push((meta.is_dir(), name, meta.len()));
    }
    entries.sort_by(|a, b| b.0.cmp(&a.0).then_with(|| a.1.cmp(&b.1)));
    let list: Vec<Value> = entries
        .into_iter()
        .map(|(is_dir, name, size)| {
            json!({ "name": name, "kind": if is_dir { "dir" } else { "file" }, "size": size })
        })
        .collect();
    Ok(no_store(HttpResponse::Ok()).json(json!({
        "ok": true,
        "dir": st.root.relative(&dir).unwrap_or_else(|| ".".into()),
        "entries": list,
    })))
}

/// Starts the server on a thread of its own. It binds before returning, so the URL it
/// gives can be opened at once; `requests` reaches the interpreter's thread, `abort`
/// stops a running render or script.
pub fn start(
    config: GuiConfig,
    hub: Arc<Hub>,
    requests: Sender<Request>,
    abort: AbortFn,
) -> std::io::Result<Running> {
    let root = Root::new(&config.root).map_err(|e| {
        std::io::Error::new(e.kind(), format!("--root {}: {e}", config.root.display()))
    })?;
    let token = crate::security::new_token()?;
    let data = web::Data::new(AppState {
        hub,
        requests,
        token: token.clone(),
        root,
        abort_fn: abort,
    });
    let (ready_tx, ready_rx) = bounded(1);
    let addr = SocketAddr::new(config.bind, config.port);
    let thread = std::thread::Builder::new()
        .name("vfleet-gui".into())
        .spawn(move || {
            let sys = actix_web::rt::System::new();
            sys.block_on(async move {
                let server = HttpServer::new(move || {
                    // Every built-in file of the page is served by `asset`.
                    let app = crate::assets::FILES.iter().fold(
                        App::new()
                            .app_data(data.clone())
                            .app_data(web::PayloadConfig::new(1 << 20))
                            .route("/", web::get().to(index)),
                        |app, a| app.route(a.path, web::get().to(asset)),
                    );
                    app.route("/api/state", web::get().to(state))
                        .route("/api/events", web::get().to(events))
                        .route("/api/tcl", web::post().to(tcl))
                        .route("/api/preview", web::post().to(preview))
                        .route("/api/abort", web::post().to(abort_route))
                        .route("/api/image.png", web::get().to(image))
                        .route("/api/slice.png", web::get().to(slice))
                        .route("/api/files", web::get().to(files))
                        .default_service(web::to(not_found))
                })
                .workers(2)
                .disable_signals()
                .shutdown_timeout(1);
                let server = match server.bind(addr) {
                    Ok(s) => s,
                    Err(e) => {
                        let _ = ready_tx.send(Err(e));
                        return;
                    }
                };
                let bound = server.addrs().first().copied().unwrap_or(addr);
                let running = server.run();
                let _ = ready_tx.send(Ok((bound, running.handle())));
                let _ = running.await;
            });
        })?;
    let (addr, handle) = ready_rx
        .recv()
        .map_err(|_| std::io::Error::other("the GUI server thread ended at start"))??;
    let url = format!("http://{addr}/?token={token}");
    Ok(Running {
        addr,
        token,
        url,
        handle,
        thread: Some(thread),
    })
}
