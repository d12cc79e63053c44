//! The straddling-cell exchange that comes before the first frame after a change of data
//! or transfer function (see the compositor module's docs): every leaf reports the cells
//! at its faces, and the root sends back the coarse cells that straddle the split faces.

use super::Compositor;
use crate::messages::*;
use actix::{Context, Handler};
use std::sync::Arc;

/// A straddling-cell exchange in progress (`vfleet::sample::Straddling`): every leaf makes
/// its sample volume current and sends its border up ([`Prepare`] / [`Prepared`]); the
/// root computes every straddling cell from all borders and sends them down
/// ([`Straddle`]), then starts the frame that waited. Without it a split tree's picture is
/// close to, not equal to, local mode's.
pub(super) struct Exchange {
    /// The frame that waits for the exchange.
    pub(super) frame: u64,
    /// Whether this compositor is the root (it computes the cells and then renders).
    root: bool,
    /// The borders from each child (low half, high half), once answered.
    borders: [Option<Vec<vfleet::sample::Border>>; 2],
}

impl Compositor {
    /// Starts an exchange for `frame` ([`Exchange`]): asks both children to prepare.
    pub(super) fn begin_exchange(&mut self, frame: u64, root: bool) {
        self.exchange = Some(Exchange {
            frame,
            root,
            borders: [None, None],
        });
        for c in &self.children {
            c.prepare.do_send(Prepare { frame });
        }
    }
}

impl Handler<Prepare> for Compositor {
    type Result = ();
    fn handle(&mut self, msg: Prepare, _: &mut Context<Self>) {
        self.begin_exchange(msg.frame, false);
    }
}

impl Handler<Prepared> for Compositor {
    type Result = ();
    fn handle(&mut self, msg: Prepared, _: &mut Context<Self>) {
        let Some(x) = self.exchange.as_mut() else {
            return;
        };
        let Some(i) = self.children.iter().position(|c| c.id == msg.from) else {
            return;
        };
        if x.frame != msg.frame {
            return;
        }
        x.borders[i] = Some(msg.borders);
        if x.borders.iter().any(Option::is_none) {
            return;
        }
        let x = self.exchange.take().expect("an exchange");
        let borders: Vec<vfleet::sample::Border> =
            x.borders.into_iter().flatten().flatten().collect();
        if !x.root {
            self.out.prepared.do_send(Prepared {
                frame: x.frame,
                from: self.id.clone(),
                borders,
            });
            return;
        }
        match vfleet::sample::Straddling::resolve(&borders) {
            Ok(cells) => {
                let cells = Arc::new(cells);
                for c in &self.children {
                    c.straddle.do_send(Straddle {
                        frame: x.frame,
                        cells: cells.clone(),
                    });
                }
                self.dirty = false;
            }
            // The frame still renders, as the pieces know their cells (close, not exact).
            Err(e) => self.log(format!("straddling cells not shared: {e}")),
        }
        self.start_root(x.frame);
    }
}

impl Handler<Straddle> for Compositor {
    type Result = ();
    fn handle(&mut self, msg: Straddle, _: &mut Context<Self>) {
        for c in &self.children {
            c.straddle.do_send(msg.clone());
        }
    }
}
