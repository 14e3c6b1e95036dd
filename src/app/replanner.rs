//! Replanning for the window (the plan and its joint path): synchronous while plans are quick
//! (judged by the last one), on a worker thread once one took longer than [`UI_BUDGET`]. The
//! worker plans the newest parameters it has been sent, skipping any older ones still
//! queued; `poll` hands over the newest result that came in, which may be of an older
//! request than the last (the window shows it and keeps the spinner until the newest
//! arrives).

use std::sync::Arc;
use std::sync::mpsc::{Receiver, Sender, channel};
use std::time::{Duration, Instant};

use crate::planner::{self, Params, Plan, PlanError, ViaPoints};
use crate::robot::{JointPath, Robot, joint_path, shaping};

/// A plan (with its joint path) that took longer than this moves later plans off the UI
/// thread. It is the window's budget for replanning within a frame: past it, a moving
/// slider costs the UI thread only the layout and taking the new plan in, and the plan
/// shows a frame later (`benches/window.rs` measures the frames). A part that plans within
/// it is still planned in the frame that asked.
pub const UI_BUDGET: Duration = Duration::from_millis(2);

/// A finished plan or its error, with the request it answers and how long it took.
pub struct Outcome {
    pub generation: u64,
    pub params: Params,
    /// Whether the zones were shaped by the robot ([`shaping`]).
    pub shaped: bool,
    pub result: Result<Plan, PlanError>,
    /// The plan's joint path, when a robot was given.
    pub joints: Option<JointPath>,
    /// Wall time of the plan and its joint path.
    pub elapsed: Duration,
}

struct Job {
    generation: u64,
    via: Arc<ViaPoints>,
    params: Params,
    shaped: bool,
    robot: Option<Arc<Robot>>,
}

/// The window's planner: [`Replanner::request`] plans on the UI thread while plans are
/// quick, and on a worker thread once one took longer than its budget ([`UI_BUDGET`]),
/// where only the newest request is planned (older ones are dropped unplanned) and
/// [`Replanner::poll`] hands back each result with the request it answers.
pub struct Replanner {
    generation: u64,
    /// A plan slower than this moves later plans off the UI thread.
    budget: Duration,
    slow: bool,
    jobs: Option<Sender<Job>>,
    results: Option<Receiver<Outcome>>,
    /// When the newest background request was sent, while it has not come back.
    pending_since: Option<Instant>,
}

impl Default for Replanner {
    fn default() -> Self {
        Self::new()
    }
}

fn run(job: Job) -> Outcome {
    let start = Instant::now();
    let (mut result, joints) = match &job.robot {
        Some(r) if job.shaped => match shaping::shaped(&job.via, &job.params, r) {
            Ok(s) => {
                let joints = joint_path::with_bound(&s.plan, s.joints, r);
                (Ok(s.plan), Some(joints))
            }
            Err(e) => (Err(e), None),
        },
        _ => (planner::plan(&job.via, &job.params), None),
    };
    if let Ok(p) = &mut result {
        p.set_plan_ms(start.elapsed().as_secs_f64() * 1e3);
    }
    let joints = match (&result, &job.robot, joints) {
        (_, _, Some(j)) => Some(j),
        (Ok(p), Some(r), None) => Some(joint_path::solve_bounded(p, r)),
        _ => None,
    };
    Outcome {
        generation: job.generation,
        params: job.params,
        shaped: job.shaped,
        result,
        joints,
        elapsed: start.elapsed(),
    }
}

impl Replanner {
    pub fn new() -> Self {
        Self::with_budget(UI_BUDGET)
    }

    /// A replanner that moves plans off the UI thread once one took longer than `budget`.
    pub fn with_budget(budget: Duration) -> Self {
        Self {
            generation: 0,
            budget,
            slow: false,
            jobs: None,
            results: None,
            pending_since: None,
        }
    }

    /// Whether a background plan is under way.
    pub fn pending(&self) -> bool {
        self.pending_since.is_some()
    }

    /// How long the background plan under way has been waited for.
    pub fn waited(&self) -> Option<Duration> {
        self.pending_since.map(|t| t.elapsed())
    }

    /// Asks for a plan (and its joint path, with a robot); returns it at once while plans are
    /// quick, else later from [`poll`].
    pub fn request(
        &mut self,
        via: Arc<ViaPoints>,
        params: Params,
        robot: Option<Arc<Robot>>,
    ) -> Option<Outcome> {
        self.request_shaped(via, params, robot, false)
    }

    /// [`Replanner::request`], the zones shaped by the robot where `shaped` and a robot is
    /// given (the fastest safe plan, [`shaping`]).
    pub fn request_shaped(
        &mut self,
        via: Arc<ViaPoints>,
        params: Params,
        robot: Option<Arc<Robot>>,
        shaped: bool,
    ) -> Option<Outcome> {
        self.generation += 1;
        let job = Job {
            generation: self.generation,
            via,
            params,
            shaped,
            robot,
        };
        if !self.slow {
            let start = Instant::now();
            let out = run(job);
            self.slow = start.elapsed() > self.budget;
            return Some(out);
        }
        if self.jobs.is_none() {
            let (tx_jobs, rx_jobs) = channel::<Job>();
            let (tx_out, rx_out) = channel::<Outcome>();
            let spawned = std::thread::Builder::new()
                .name("pathtune-replan".into())
                .spawn(move || {
                    while let Ok(mut job) = rx_jobs.recv() {
                        // Only the newest request matters.
                        while let Ok(newer) = rx_jobs.try_recv() {
                            job = newer;
                        }
                        if tx_out.send(run(job)).is_err() {
                            break;
                        }
                    }
                });
            if spawned.is_err() {
                // No thread: plan here rather than not at all.
                self.slow = false;
                return Some(run(job));
            }
            self.jobs = Some(tx_jobs);
            self.results = Some(rx_out);
        }
        if let Some(tx) = &self.jobs
            && tx.send(job).is_ok()
        {
            // A newer request keeps the wait's start: the window waits on the worker.
            self.pending_since.get_or_insert_with(Instant::now);
        }
        None
    }

    /// The newest finished background plan, if one came in; older ones are dropped.
    pub fn poll(&mut self) -> Option<Outcome> {
        let rx = self.results.as_ref()?;
        let mut newest = None;
        while let Ok(out) = rx.try_recv() {
            newest = Some(out);
        }
        let out = newest?;
        if out.generation == self.generation {
            self.pending_since = None;
            // Plans got quick again (a smaller part, or the first plan's cold start was the
            // slow one): back to planning within the frame.
            self.slow = out.elapsed > self.budget;
        }
        Some(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planner::{Region, ViaPoint};

    fn big_part() -> Arc<ViaPoints> {
        let pts = (0..80_000)
            .map(|i| ViaPoint {
                pos_mm: [i as f64, (i as f64 * 0.01).sin() * 50.0, 0.0],
                quat: [1.0, 0.0, 0.0, 0.0],
                region: Region::Tech,
            })
            .collect();
        Arc::new(ViaPoints::new(pts).unwrap())
    }

    #[test]
    fn slow_plans_move_off_the_ui_thread_and_the_newest_wins() {
        let via = big_part();
        let hood = Arc::new(crate::io::hood::hood().unwrap().via);
        // A budget between the two plans' own times on this machine now (their geometric
        // mean), so that a loaded machine cannot make the hood "slow".
        let time = |v: &ViaPoints| {
            let t = Instant::now();
            planner::plan(v, &Params::default()).unwrap();
            t.elapsed()
        };
        // The hood's warm time (its first plan may pay the process's cold start).
        let t_hood = (0..5).map(|_| time(&hood)).min().expect("five plans");
        let t_big = time(&via);
        assert!(t_big > 16 * t_hood, "{t_big:?} vs {t_hood:?}");
        let mean = (t_hood.as_secs_f64() * t_big.as_secs_f64()).sqrt();
        let mut r = Replanner::with_budget(Duration::from_secs_f64(mean));
        let first = r.request(via.clone(), Params::default(), None);
        assert!(first.is_some(), "the first plan runs at once");
        assert!(r.slow, "an 80 000-point part takes longer than the budget");
        let mut last = Params::default();
        for v in [1.5, 2.0, 2.5] {
            last = Params {
                velocity: v,
                ..Params::default()
            };
            assert!(r.request(via.clone(), last.clone(), None).is_none());
        }
        assert!(r.pending());
        // The wait is timed from the first request the worker has not answered.
        let waited = r.waited().expect("a plan waited for");
        std::thread::sleep(Duration::from_millis(2));
        assert!(r.waited().expect("still waited for") > waited);
        let deadline = Instant::now() + Duration::from_secs(60);
        let mut newest = None;
        while r.pending() && Instant::now() < deadline {
            if let Some(o) = r.poll() {
                newest = Some(o);
            }
            std::thread::sleep(Duration::from_millis(5));
        }
        let o = newest.expect("a background result");
        assert_eq!(o.params, last);
        assert_eq!(
            r.waited(),
            None,
            "nothing is waited for once the newest came in"
        );
        assert!(o.result.is_ok());
        // A quick part brings planning back within the frame once a quick result comes in.
        let mut quick = r.request(hood.clone(), Params::default(), None);
        while quick.is_none() && Instant::now() < deadline {
            std::thread::sleep(Duration::from_millis(5));
            quick = r.poll().filter(|o| o.params == Params::default());
        }
        assert!(quick.is_some());
        assert!(!r.slow, "the hood plans within the budget");
        assert!(
            r.request(
                hood,
                Params {
                    velocity: 2.0,
                    ..Params::default()
                },
                None
            )
            .is_some()
        );
    }
}
