//! Progress on stderr.
//!
//! * A render that runs longer than [`SPINNER_DELAY`] shows a one-line spinner (indicatif)
//!   with the image size and the elapsed time, cleared when the render ends — only when
//!   stderr is a terminal and `set_control progress` has not turned progress off.
//! * A script that asks with `set_control progress 1` (or `set_control progress N`, N
//!   frames expected) gets a `frame N` / `frame N/M` line on stderr after every saved
//!   image, wherever stderr goes: the script asked for it.
//! * Log lines printed while a spinner is up go above it instead of through it
//!   ([`print_line`]); [`log_tap`] routes the renderer's log lines there.
//! * Log lines printed while the prompt waits for a line go above the prompt, which is
//!   redrawn with what was typed ([`set_prompt_printer`], [`PromptReading`]).
//!
//! Nothing is written to stdout unless stdout and stderr are both the terminal (the
//! prompt's printer writes to the terminal the prompt is on), so redirected output
//! carries no progress noise.

use crossbeam_channel::{unbounded, Receiver, Sender};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Mutex, OnceLock};
use std::time::{Duration, Instant};

/// How long a render runs before its spinner appears.
pub const SPINNER_DELAY: Duration = Duration::from_secs(1);

/// What `set_control progress` chose.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ProgressMode {
    /// The default: the render spinner on a terminal, no frame reports.
    #[default]
    Auto,
    /// No progress output at all (`set_control progress 0`).
    Off,
    /// The render spinner on a terminal, and a report after every saved image;
    /// `total` is the number of frames the script announced, if it did.
    Frames {
        /// Frames expected (`set_control progress N`, N > 1).
        total: Option<u64>,
    },
}

impl ProgressMode {
    /// The mode a `set_control progress VALUE` word asks for: an integer (0 off, 1 on,
    /// N > 1 on with N frames expected) or a Tcl boolean. `None` for anything else.
    pub fn parse(word: &molt::types::Value) -> Option<Self> {
        if let Ok(n) = crate::args::int(word) {
            return match n {
                0 => Some(ProgressMode::Off),
                1 => Some(ProgressMode::Frames { total: None }),
                n if n > 1 => Some(ProgressMode::Frames {
                    total: Some(n as u64),
                }),
                _ => None,
            };
        }
        match crate::args::boolean(word) {
            Ok(true) => Some(ProgressMode::Frames { total: None }),
            Ok(false) => Some(ProgressMode::Off),
            Err(_) => None,
        }
    }

    /// The value `get_control progress` gives: 0 (off or default), 1 (on) or the
    /// announced number of frames.
    pub fn value(self) -> i64 {
        match self {
            ProgressMode::Auto | ProgressMode::Off => 0,
            ProgressMode::Frames { total: None } => 1,
            ProgressMode::Frames { total: Some(n) } => n as i64,
        }
    }

    /// Whether a long render shows its spinner, given whether stderr is a terminal.
    pub fn spinner(self, stderr_is_terminal: bool) -> bool {
        stderr_is_terminal && self != ProgressMode::Off
    }
}

/// The per-session progress state: the mode and the frame counter.
#[derive(Debug, Default)]
pub struct Progress {
    /// What `set_control progress` chose.
    pub mode: ProgressMode,
    frames: u64,
    first_frame_at: Option<Instant>,
}

impl Progress {
    /// Sets the mode; turning frame reports on (again) restarts the count.
    pub fn set_mode(&mut self, mode: ProgressMode) {
        self.mode = mode;
        self.frames = 0;
        self.first_frame_at = None;
    }

    /// Notes that an image was saved to `file`; returns the report line, if the script
    /// asked for reports, after printing it on stderr.
    pub fn frame_saved(&mut self, file: &str) -> Option<String> {
        let line = self.frame_line(file, Instant::now())?;
        print_line(&line);
        Some(line)
    }

    /// The report for a frame saved at `now` (counts it), or `None` when not asked for.
    fn frame_line(&mut self, file: &str, now: Instant) -> Option<String> {
        let ProgressMode::Frames { total } = self.mode else {
            return None;
        };
        self.frames += 1;
        let n = self.frames;
        let start = *self.first_frame_at.get_or_insert(now);
        Some(match total {
            Some(t) => {
                let mut line = format!("frame {n}/{t}: {file}");
                // Frames after the first give a pace; announce what is left at that pace.
                if n > 1 && n < t {
                    let per = now.duration_since(start).as_secs_f64() / (n - 1) as f64;
                    let left = per * (t - n) as f64;
                    line.push_str(&format!(" (about {} left)", short_duration(left)));
                }
                line
            }
            None => format!("frame {n}: {file}"),
        })
    }
}

/// `12s`, `3m05s`, `1h02m`.
fn short_duration(secs: f64) -> String {
    let s = secs.round() as u64;
    match s {
        0..=59 => format!("{s}s"),
        60..=3599 => format!("{}m{:02}s", s / 60, s % 60),
        _ => format!("{}h{:02}m", s / 3600, (s % 3600) / 60),
    }
}

/// The spinner now on screen, if any (log lines are printed above it).
fn active() -> &'static Mutex<Option<ProgressBar>> {
    static ACTIVE: OnceLock<Mutex<Option<ProgressBar>>> = OnceLock::new();
    ACTIVE.get_or_init(|| Mutex::new(None))
}

/// Prints a line above the prompt and redraws the prompt; `Err` if it could not.
pub type PromptPrinter = Box<dyn FnMut(String) -> Result<(), ()> + Send>;

fn prompt_printer() -> &'static Mutex<Option<PromptPrinter>> {
    static PRINTER: OnceLock<Mutex<Option<PromptPrinter>>> = OnceLock::new();
    PRINTER.get_or_init(|| Mutex::new(None))
}

/// Whether the prompt is waiting for a line now.
static AT_PROMPT: AtomicBool = AtomicBool::new(false);

/// Installs (or with `None` removes) the printer [`print_line`] uses while the prompt
/// waits for a line. The prompt installs one only when stdin, stdout and stderr are all
/// the terminal.
pub fn set_prompt_printer(printer: Option<PromptPrinter>) {
    *prompt_printer().lock().unwrap_or_else(|e| e.into_inner()) = printer;
}

/// Marks the prompt as waiting for a line for as long as it lives.
pub struct PromptReading(());

impl PromptReading {
    /// The prompt starts waiting for a line.
    pub fn start() -> Self {
        AT_PROMPT.store(true, Ordering::SeqCst);
        PromptReading(())
    }
}

impl Drop for PromptReading {
    fn drop(&mut self) {
        AT_PROMPT.store(false, Ordering::SeqCst);
    }
}

/// Prints `line` on stderr: above the render spinner if one is showing, above the prompt
/// (redrawing it) if the prompt is waiting for a line.
pub fn print_line(line: &str) {
    let guard = active().lock().unwrap_or_else(|e| e.into_inner());
    if let Some(bar) = guard.as_ref() {
        bar.println(line);
        return;
    }
    if AT_PROMPT.load(Ordering::SeqCst) {
        let mut printer = prompt_printer().lock().unwrap_or_else(|e| e.into_inner());
        if let Some(print) = printer.as_mut() {
            if print(format!("{line}\n")).is_ok() {
                return;
            }
        }
    }
    eprintln!("{line}");
}

/// The spinner of one render: call [`RenderSpinner::tick`] while waiting; it shows itself
/// once the render has run for [`SPINNER_DELAY`], and disappears when dropped.
pub struct RenderSpinner {
    enabled: bool,
    start: Instant,
    label: String,
    bar: Option<ProgressBar>,
}

impl RenderSpinner {
    /// A spinner for a `width`×`height` render; it will show only if `mode` allows it and
    /// stderr is a terminal.
    pub fn new(mode: ProgressMode, width: usize, height: usize) -> Self {
        RenderSpinner {
            enabled: mode.spinner(std::io::stderr().is_terminal()),
            start: Instant::now(),
            label: format!("rendering {width}x{height}"),
            bar: None,
        }
    }

    /// Advances the spinner (showing it first if the render has run long enough).
    pub fn tick(&mut self) {
        if !self.enabled {
            return;
        }
        if self.bar.is_none() && self.start.elapsed() >= SPINNER_DELAY {
            let bar = ProgressBar::with_draw_target(None, ProgressDrawTarget::stderr())
                .with_elapsed(self.start.elapsed());
            if let Ok(style) = ProgressStyle::with_template("{spinner} {msg} {elapsed}") {
                bar.set_style(style);
            }
            bar.set_message(format!("{} (Ctrl-C aborts)", self.label));
            *active().lock().unwrap_or_else(|e| e.into_inner()) = Some(bar.clone());
            self.bar = Some(bar);
        }
        if let Some(bar) = &self.bar {
            bar.tick();
        }
    }
}

impl Drop for RenderSpinner {
    fn drop(&mut self) {
        if let Some(bar) = self.bar.take() {
            *active().lock().unwrap_or_else(|e| e.into_inner()) = None;
            bar.finish_and_clear();
        }
    }
}

fn log_receiver() -> &'static OnceLock<Receiver<String>> {
    static RX: OnceLock<Receiver<String>> = OnceLock::new();
    &RX
}

fn log_sender() -> &'static OnceLock<Sender<String>> {
    static TX: OnceLock<Sender<String>> = OnceLock::new();
    &TX
}

/// Sent through the tap by [`settle_log`]; the printing thread answers on
/// [`sync_answer`] instead of printing it.
const SYNC_MARK: &str = "\u{0}vfleet-log-sync";

fn sync_answer() -> &'static (Sender<()>, Receiver<()>) {
    static ANSWER: OnceLock<(Sender<()>, Receiver<()>)> = OnceLock::new();
    ANSWER.get_or_init(unbounded)
}

/// Waits for the logger: set by the session to its renderer's log flusher.
type Flusher = Box<dyn Fn(Duration) + Send + Sync>;

fn flusher() -> &'static Mutex<Option<Flusher>> {
    static FLUSHER: OnceLock<Mutex<Option<Flusher>>> = OnceLock::new();
    FLUSHER.get_or_init(|| Mutex::new(None))
}

/// Sets how [`settle_log`] waits for the logger (the session's renderer sets it).
pub fn set_log_flusher(f: Flusher) {
    *flusher().lock().unwrap_or_else(|e| e.into_inner()) = Some(f);
}

/// How long [`settle_log`] waits at most, for the logger and then for the printer.
const SETTLE_LIMIT: Duration = Duration::from_secs(2);

/// Returns once every log line sent before this call has been printed: call it before
/// printing a command's result or error, so that the command's own log lines (`Loading
/// …`, a warning) come first, as they happened.
pub fn settle_log() {
    if let Some(f) = flusher().lock().unwrap_or_else(|e| e.into_inner()).as_ref() {
        f(SETTLE_LIMIT);
    }
    if let Some(tx) = log_sender().get() {
        let answer = sync_answer();
        while answer.1.try_recv().is_ok() {}
        if tx.send(SYNC_MARK.to_string()).is_ok() {
            let _ = answer.1.recv_timeout(SETTLE_LIMIT);
        }
    }
}

/// A channel for the renderer's log lines, printed on stderr by a thread of this module
/// (above the spinner while one shows). Call once; later calls give `None`.
pub fn log_tap() -> Option<Sender<String>> {
    let (tx, rx) = unbounded::<String>();
    log_receiver().set(rx.clone()).ok()?;
    let _ = log_sender().set(tx.clone());
    std::thread::Builder::new()
        .name("vfleet-log".into())
        .spawn(move || {
            for line in rx.iter() {
                if line == SYNC_MARK {
                    let _ = sync_answer().0.send(());
                } else {
                    print_line(&line);
                }
            }
        })
        .ok()?;
    Some(tx)
}

/// Prints the log lines still queued (call once the renderer has stopped, before exit).
pub fn drain_log() {
    if let Some(rx) = log_receiver().get() {
        while let Ok(line) = rx.try_recv() {
            if line == SYNC_MARK {
                let _ = sync_answer().0.send(());
            } else {
                print_line(&line);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use molt::types::Value;

    #[test]
    fn progress_values_parse_as_set_control_takes_them() {
        let p = |s: &str| ProgressMode::parse(&Value::from(s));
        assert_eq!(p("0"), Some(ProgressMode::Off));
        assert_eq!(p("off"), Some(ProgressMode::Off));
        assert_eq!(p("1"), Some(ProgressMode::Frames { total: None }));
        assert_eq!(p("yes"), Some(ProgressMode::Frames { total: None }));
        assert_eq!(p("120"), Some(ProgressMode::Frames { total: Some(120) }));
        assert_eq!(p("-3"), None);
        assert_eq!(p("maybe"), None);
        assert_eq!(p("120").unwrap().value(), 120);
        assert_eq!(ProgressMode::default().value(), 0);
    }

    #[test]
    fn the_spinner_needs_a_terminal_and_progress_not_off() {
        assert!(ProgressMode::Auto.spinner(true));
        assert!(!ProgressMode::Auto.spinner(false));
        assert!(!ProgressMode::Off.spinner(true));
        assert!(ProgressMode::Frames { total: None }.spinner(true));
        assert!(!ProgressMode::Frames { total: Some(3) }.spinner(false));
    }

    #[test]
    fn frame_reports_only_when_asked_and_count_from_the_switch() {
        let mut p = Progress::default();
        let t0 = Instant::now();
        assert_eq!(p.frame_line("a.tif", t0), None);
        p.set_mode(ProgressMode::Frames { total: Some(5) });
        assert_eq!(p.frame_line("f0.tif", t0).unwrap(), "frame 1/5: f0.tif");
        let t1 = t0 + Duration::from_secs(10);
        assert_eq!(
            p.frame_line("f1.tif", t1).unwrap(),
            "frame 2/5: f1.tif (about 30s left)"
        );
        let t4 = t0 + Duration::from_secs(40);
        p.frame_line("f2.tif", t4);
        p.frame_line("f3.tif", t4);
        assert_eq!(p.frame_line("f4.tif", t4).unwrap(), "frame 5/5: f4.tif");
        p.set_mode(ProgressMode::Frames { total: None });
        assert_eq!(p.frame_line("g.tif", t4).unwrap(), "frame 1: g.tif");
        p.set_mode(ProgressMode::Off);
        assert_eq!(p.frame_line("h.tif", t4), None);
    }

    #[test]
    fn durations_are_short() {
        assert_eq!(short_duration(4.4), "4s");
        assert_eq!(short_duration(185.0), "3m05s");
        assert_eq!(short_duration(3720.0), "1h02m");
    }
}
