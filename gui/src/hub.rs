//! The Hub: what the interpreter's thread publishes for the pages, and the event stream
//! that pushes it to every open page.
//!
//! The interpreter's thread is the only writer: after each command (from a page, the
//! REPL or a script) it publishes the session's state as JSON, the last image as PNG and
//! the [`Scene`] (data volumes and transfer function, for slice views). The server only
//! reads, so a page can fetch the image or a slice while the interpreter is busy.

use serde_json::{json, Value};
use std::collections::VecDeque;
use std::sync::{Arc, Mutex, MutexGuard};
use tokio::sync::broadcast;
use vfleet::tfun::TransferFunction;
use vfleet::volume::DataVolume;

/// How many log lines and command echoes a page that opens late is sent.
pub const HISTORY: usize = 500;

/// One server-sent event: its name (`state`, `command`, `busy`, `log`) and JSON data.
#[derive(Clone, Debug, PartialEq)]
pub struct Event {
    /// The event's name.
    pub name: &'static str,
    /// Its data, JSON text on one line.
    pub data: String,
}

/// What slice views are computed from: the session's data volumes and transfer function
/// as of the last published state.
#[derive(Clone, Default)]
pub struct Scene {
    /// The data volumes, in list order.
    pub volumes: Vec<Arc<DataVolume>>,
    /// The transfer function, if any.
    pub tfun: Option<TransferFunction>,
}

#[derive(Default)]
struct Published {
    state: Value,
    state_text: String,
    serial: u64,
    image: Option<Arc<Vec<u8>>>,
    scene: Scene,
    history: VecDeque<Event>,
}

/// The shared board between the interpreter's thread and the server.
pub struct Hub {
    inner: Mutex<Published>,
    events: broadcast::Sender<Event>,
}

impl Default for Hub {
    fn default() -> Self {
        Hub::new()
    }
}

impl Hub {
    /// An empty hub: state `{}` until the first publication.
    pub fn new() -> Self {
        let (events, _) = broadcast::channel(1024);
        Hub {
            inner: Mutex::new(Published {
                state: json!({}),
                state_text: "{}".into(),
                ..Default::default()
            }),
            events,
        }
    }

    fn lock(&self) -> MutexGuard<'_, Published> {
        // A panic while holding the lock cannot leave the data half-written (every
        // update is a whole-field assignment), so a poisoned lock is still usable.
        self.inner.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// Publishes the session's state. `state` is a JSON object; the hub adds `serial`,
    /// which grows by one each time the state differs from the last one published. Pushes
    /// a `state` event only when something changed; returns whether it did.
    pub fn publish_state(&self, mut state: Value) -> bool {
        let mut p = self.lock();
        let text = state.to_string();
        if text == p.state_text {
            return false;
        }
        p.serial += 1;
        p.state_text = text;
        if let Some(obj) = state.as_object_mut() {
            obj.insert("serial".into(), json!(p.serial));
        }
        let data = state.to_string();
        p.state = state;
        drop(p);
        let _ = self.events.send(Event {
            name: "state",
            data,
        });
        true
    }

    /// The last published state (with its `serial`).
    pub fn state(&self) -> Value {
        self.lock().state.clone()
    }

    /// Publishes the last image, PNG-encoded.
    pub fn publish_image(&self, png: Vec<u8>) {
        self.lock().image = Some(Arc::new(png));
    }

    /// The last image as PNG, if there is one.
    pub fn image(&self) -> Option<Arc<Vec<u8>>> {
        self.lock().image.clone()
    }

    /// Publishes the data volumes and transfer function for slice views.
    pub fn publish_scene(&self, scene: Scene) {
        self.lock().scene = scene;
    }

    /// The scene as last published.
    pub fn scene(&self) -> Scene {
        self.lock().scene.clone()
    }

    fn push(&self, name: &'static str, data: Value, keep: bool) {
        let ev = Event {
            name,
            data: data.to_string(),
        };
        if keep {
            let mut p = self.lock();
            if p.history.len() == HISTORY {
                p.history.pop_front();
            }
            p.history.push_back(ev.clone());
        }
        let _ = self.events.send(ev);
    }

    /// A Logger line (`[raycaster 1/1] render complete: …`).
    pub fn log(&self, line: &str) {
        self.push("log", json!({ "line": line }), true);
    }

    /// A command that ran, from any client, with its outcome.
    pub fn command(&self, source: crate::Source, command: &str, ok: bool, result: &str) {
        self.push(
            "command",
            json!({ "source": source, "command": command, "ok": ok, "result": result }),
            true,
        );
    }

    /// The interpreter started running `command` (`Some`) or became idle (`None`).
    pub fn busy(&self, running: Option<(crate::Source, &str)>) {
        let data = match running {
            Some((source, command)) => {
                json!({ "busy": true, "source": source, "command": command })
            }
            None => json!({ "busy": false }),
        };
        self.push("busy", data, false);
    }

    /// A new listener, with what it should be sent first: the state, then the recent log
    /// lines and commands.
    pub fn subscribe(&self) -> (Vec<Event>, broadcast::Receiver<Event>) {
        let p = self.lock();
        let rx = self.events.subscribe();
        let mut first = vec![Event {
            name: "state",
            data: p.state.to_string(),
        }];
        first.extend(p.history.iter().cloned());
        (first, rx)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn state_serial_grows_only_on_change() {
        let hub = Hub::new();
        let (_, mut rx) = hub.subscribe();
        assert!(hub.publish_state(json!({"a": 1})));
        assert!(!hub.publish_state(json!({"a": 1})));
        assert!(hub.publish_state(json!({"a": 2})));
        assert_eq!(hub.state()["serial"], 2);
        assert_eq!(rx.try_recv().unwrap().name, "state");
        let second = rx.try_recv().unwrap();
        assert!(second.data.contains("\"serial\":2"));
        assert!(rx.try_recv().is_err());
    }

    #[test]
    fn a_late_listener_gets_state_and_history() {
        let hub = Hub::new();
        hub.publish_state(json!({"x": true}));
        hub.log("[raycaster 1/1] render complete");
        hub.command(crate::Source::Repl, "render", true, "");
        let (first, _) = hub.subscribe();
        let names: Vec<_> = first.iter().map(|e| e.name).collect();
        assert_eq!(names, ["state", "log", "command"]);
        assert!(first[2].data.contains("\"source\":\"repl\""));
    }

    #[test]
    fn history_is_bounded() {
        let hub = Hub::new();
        for i in 0..HISTORY + 10 {
            hub.log(&format!("line {i}"));
        }
        let (first, _) = hub.subscribe();
        assert_eq!(first.len(), HISTORY + 1);
        assert!(first[1].data.contains("line 10"));
    }
}
