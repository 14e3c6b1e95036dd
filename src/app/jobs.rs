//! The searches the window runs on worker threads: the zones' fastest frequencies and
//! the part's placement, started from the controls and applied when they come back.

use std::sync::Arc;

use super::App;
use crate::robot::{self, Robot};

impl App {
    /// Starts the search for each zone's fastest frequency at which the robot keeps its
    /// limits, on a worker thread ([`App::poll_background`] applies it).
    pub fn auto_reorient(&mut self) {
        let Some(robot) = self.robot.clone() else {
            self.error = Some("no robot loaded: open a robot description first".into());
            return;
        };
        let (via, params) = (self.via.clone(), self.settings.params.clone());
        let started = self.auto_job.start("the re-orientation search", move || {
            robot::auto_reorient::search(&via, &params, &robot)
        });
        if let Err(e) = started {
            self.error = Some(e);
        }
    }

    /// Whether the automatic re-orientation search is still running.
    pub fn auto_reorient_pending(&self) -> bool {
        self.auto_job.pending()
    }

    /// Starts the search for a placement of the part (its `[uframe]`) where the whole
    /// current plan is reachable, on a worker thread ([`App::poll_background`] applies it
    /// to the loaded robot and shows the block to paste into its file).
    pub fn place_part(&mut self) {
        let (Some(robot), Some(plan)) = (self.robot.clone(), self.plan.clone()) else {
            self.error =
                Some("placing needs a robot and a plan: open a robot description first".into());
            return;
        };
        let started = self.place_job.start("the placement search", move || {
            robot::placement::search(&plan, &robot)
        });
        if let Err(e) = started {
            self.error = Some(e);
        }
    }

    /// Whether any background work (a slow plan, a search) is still running.
    pub fn busy(&self) -> bool {
        self.planning()
            || self.auto_job.pending()
            || self.place_job.pending()
            || self.tradeoffs.progress().is_some()
    }

    /// The last placement found, as a `[uframe]` block.
    pub fn placement_toml(&self) -> Option<&str> {
        self.placement_toml.as_deref()
    }

    /// Applies the searches' results once they are there.
    pub(super) fn poll_background(&mut self) {
        self.poll_sweep();
        match self.auto_job.poll() {
            Some(Ok(Ok(a))) => {
                let lines = &self.part.lines;
                let text =
                    crate::report::zones::zone_search(&a, &|i| lines.get(i).copied().unwrap_or(0));
                self.notice = Some(text.replace('\n', " ").replace("  ", " "));
                self.settings.params = a.params;
            }
            Some(Ok(Err(e))) => self.error = Some(self.part.describe(&e)),
            Some(Err(e)) => self.error = Some(format!("the re-orientation search: {e}")),
            None => {}
        }
        match self.place_job.poll() {
            Some(Ok(Some(placed))) => {
                if let Some(r) = &self.robot {
                    self.robot = Some(Arc::new(Robot {
                        uframe: placed.uframe,
                        ..(**r).clone()
                    }));
                    self.planned = None;
                }
                self.notice = Some(placed.describe());
                self.placement_toml = Some(placed.toml());
            }
            Some(Ok(None)) => {
                self.error = Some(
                    "no placement within the robot's reach makes the whole path reachable".into(),
                )
            }
            Some(Err(e)) => self.error = Some(format!("the placement search: {e}")),
            None => {}
        }
    }
}
