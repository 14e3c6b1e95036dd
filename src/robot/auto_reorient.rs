//! The fastest safe re-orientation: for each zone, the highest filter frequency at which no
//! joint exceeds its speed, acceleration or range limit inside that zone, searched over
//! N = round(1 / (F Ts)) (fewer samples a knot is faster).
//!
//! A zone slowed from N_fast to N samples a knot runs N_fast / N slower, so its joint speeds
//! scale by that factor and its joint accelerations by its square: the zone's use of its
//! limits, u = max over its samples and axes of |speed| / limit and sqrt(|accel| / limit),
//! scales with 1 / N. Each trial therefore aims the next at N * u / 0.99 (where the use
//! would just reach 99 %), inside the bracket of what is known to break a limit and what is
//! known to hold; a zone closes once the bracket is within 2 % (or one sample), or once a
//! trial holds and the model puts the answer within 2 % of it. Most zones take two trials.
//!
//! The time law ([`crate::planner::time_law`]) keeps every speed change of a zone inside the
//! zone, on one geometry, so the samples of zone r depend on zone r's frequency alone
//! (zones close together share the technological stretch between them, and a neighbour's
//! trial can still tip a sample at a zone's edge; the last plan checks, and slows such a
//! zone by a tenth until it holds; then the slowed zones try a sample faster with their
//! neighbours chosen, `Search::tighten`). The zones are therefore searched all at once: each
//! round plans the part once with every open zone at its own trial, and the cost is a few
//! plans of the part whatever the number of zones: linear in the part. The last plan
//! checks every sample; violations on the technological path, which no zone frequency
//! changes, are reported with their time and via-points, together with the highest
//! Velocity and technological frequency that pass. Limits that the speed ramps break
//! whatever the frequencies (a zone cleared by none, the start and stop ramps) are tried
//! at a gentler acceleration: the tool's for a zone, the start and stop ramps' own for
//! those ramps ([`search`]).

use super::{Robot, joint_path};
use crate::planner::params::{TOOL_ACCEL_RANGE_M_S2, VELOCITY_RANGE};
use crate::planner::{self, Params, Plan, PlanError, ViaPoints};

/// The slowest zone frequency considered, Hz: the bottom of the parameter's range. Below the
/// technological frequency a zone runs slower than cruise by F_tech / F_zone, and its joint
/// accelerations fall with the square of that; a tight seal corner can need 10x.
pub const FLOOR_HZ: f64 = 1.0;

/// The most rounds of slowing a zone that the joint bisection left a sample over a limit.
const REPAIR_ROUNDS: usize = 6;

/// The most rounds of trying the slowed zones a sample faster once the others are chosen.
const TIGHTEN_ROUNDS: usize = 8;

/// The most zones that broke in a round together that are tried again one at a time.
const ALONE_AT_MOST: usize = 3;

/// Where a zone stands in `Search::tighten`.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Step {
    /// Tries a sample faster with the other zones trying together.
    Together,
    /// Broke trying together: tries again on its own.
    Alone,
    Done,
}

/// The slowest technological frequency suggested when the technological path itself breaks
/// a limit, Hz (the thesis's own re-orientation setting): below it the bead would be laid at
/// a crawl, and a part must be re-taught instead.
pub const TECH_FLOOR_HZ: f64 = 10.0;

/// What the search chose for one zone.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ZoneChoice {
    pub zone: usize,
    pub freq_hz: f64,
    /// False when even the floor frequency leaves violations in the zone.
    pub safe: bool,
    /// A sample of the zone is unreachable or outside a joint range: not searched.
    pub out_of_reach: bool,
}

/// A run of consecutive samples over a joint limit outside every zone.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Stretch {
    pub first_sample: usize,
    pub last_sample: usize,
    pub from_s: f64,
    pub to_s: f64,
    /// Via-points (0-based) around the stretch.
    pub first_via: usize,
    pub last_via: usize,
    /// The first limit broken there, in words ("axis 5 speed").
    pub limit: String,
}

/// The search's result.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct AutoReorient {
    pub zones: Vec<ZoneChoice>,
    pub params: Params,
    pub total_time_s: f64,
    /// Total time with every zone at [`TECH_FLOOR_HZ`] (the thesis's re-orientation
    /// setting; the technological frequency if that is lower), s, at the tool and the
    /// start and stop ramps' accelerations the search started from.
    pub thesis_setting_total_time_s: f64,
    /// Samples over a limit in the final plan, anywhere.
    pub violations: usize,
    /// Samples over a limit with every zone at the technological frequency (before).
    pub violations_before: usize,
    /// Violations left outside the zones (the zone frequency cannot remove them).
    pub violations_outside_zones: usize,
    /// Samples left over a speed or acceleration limit on the start and stop ramps, in a
    /// zone or not.
    pub violations_on_end_ramps: usize,
    pub outside: Vec<Stretch>,
    /// The highest Velocity at which the technological path passes, at the chosen
    /// frequencies (None: even the lowest does not, or nothing to fix).
    pub passing_velocity: Option<f64>,
    /// The highest technological frequency that passes at the given Velocity, Hz.
    pub passing_freq_hz: Option<f64>,
    /// With a process speed asked (`Params::speed_mm_s`), the highest that passes, mm/s,
    /// in place of a Velocity and a frequency (which no longer set the speed).
    pub passing_speed_mm_s: Option<f64>,
    pub plans_evaluated: usize,
    /// The slowest zone frequency the search could try, Hz, where the sample cap set it
    /// above [`FLOOR_HZ`]: slower zones would make a plan of more than
    /// [`planner::MAX_SAMPLES`] samples.
    pub sample_cap_floor_hz: Option<f64>,
    /// Where the search chose a lower tool acceleration for the zones' ramps
    /// (`params.max_tool_accel_m_s2`).
    pub tool_accel_lowered: Option<AccelLowered>,
    /// Where the search chose a lower acceleration for the start and stop ramps alone
    /// (`params.end_ramp_accel_m_s2`).
    pub end_ramp_accel_lowered: Option<EndRampsLowered>,
}

/// The tool acceleration [`search`] started from, and the zones (0-based) that no
/// frequency cleared at it and the lower acceleration clears (never empty: a halving is
/// kept only where it clears a zone).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct AccelLowered {
    pub from_m_s2: f64,
    pub zones: Vec<usize>,
}

/// The start and stop ramps' acceleration [`search`] started from (after the tool
/// acceleration was chosen), and the samples over a limit on those ramps at it (never 0).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct EndRampsLowered {
    pub from_m_s2: f64,
    pub violations: usize,
}

fn freq_of(n: usize, ts: f64) -> f64 {
    1.0 / (n as f64 * ts)
}

/// Violating samples per zone (index zones.len(): outside every zone).
pub fn violations_by_zone(plan: &Plan, jp: &joint_path::JointPath) -> Vec<usize> {
    let mut by = vec![0; plan.zones().len() + 1];
    for (s, v) in plan.samples().iter().zip(&jp.violation) {
        if *v {
            by[s.zone.unwrap_or(plan.zones().len())] += 1;
        }
    }
    by
}

/// Per zone: whether a sample in it is unreachable or outside a joint range. Slowing the
/// zone does not move its path, so such a zone is not searched: it only gets longer.
fn out_of_reach_by_zone(plan: &Plan, jp: &joint_path::JointPath, robot: &Robot) -> Vec<bool> {
    let mut out = vec![false; plan.zones().len()];
    for (k, s) in plan.samples().iter().enumerate() {
        let Some(z) = s.zone else { continue };
        if out[z] || !jp.violation[k] {
            continue;
        }
        out[z] = out_of_reach(jp, robot, k);
    }
    out
}

/// Whether sample `k` is unreachable or outside a joint range: no speed changes that.
pub(super) fn out_of_reach(jp: &joint_path::JointPath, robot: &Robot, k: usize) -> bool {
    !jp.reachable[k]
        || jp.q[k].iter().zip(&robot.joints).any(|(a, l)| {
            let d = a.to_degrees();
            d < l.min_deg || d > l.max_deg
        })
}

/// Plans and solves the joint path: the plan, its joint path and the violations per zone.
fn evaluate(
    via: &ViaPoints,
    p: &Params,
    robot: &Robot,
) -> Result<(Plan, joint_path::JointPath, Vec<usize>), PlanError> {
    let plan = planner::plan(via, p)?;
    let jp = joint_path::solve(&plan, robot);
    let by = violations_by_zone(&plan, &jp);
    Ok((plan, jp, by))
}

/// The use the search aims a zone at: its largest joint speed or acceleration this close
/// to the limit.
const TARGET_USE: f64 = 0.99;

/// Per zone, the largest use of a joint limit over its samples, scaled to a speed: the
/// largest of |speed| / limit and sqrt(|acceleration| / limit) over the axes. A zone that
/// runs N_fast / N slower scales its joint speeds by that factor and its accelerations by
/// its square, so this use scales with 1 / N.
fn use_by_zone(plan: &Plan, jp: &joint_path::JointPath, robot: &Robot) -> Vec<f64> {
    let mut out = vec![0.0f64; plan.zones().len()];
    for (k, s) in plan.samples().iter().enumerate() {
        let Some(z) = s.zone else { continue };
        for (a, l) in robot.joints.iter().enumerate() {
            let speed = jp.speed[k][a].abs().to_degrees() / l.max_speed_deg_s;
            let accel = (jp.accel[k][a].abs().to_degrees() / l.max_accel_deg_s2).sqrt();
            out[z] = out[z].max(speed).max(accel);
        }
    }
    out
}

/// One zone's search: `lo` is known to break a limit (or is the fastest), `hi` is the
/// slowest known to hold (None: none yet), `trial` is the N to plan next.
#[derive(Clone, Copy, Debug)]
struct Bracket {
    lo: usize,
    /// The plan (its index in [`Search::trials`]) that found `lo` over a limit, if one did.
    lo_plan: Option<usize>,
    hi: Option<usize>,
    trial: usize,
    open: bool,
}

impl Bracket {
    /// A zone's bracket after the plan with every zone at `n_fast` (plan 0): an `open` zone
    /// (over a limit there) aims its first trial by its use `u`; a closed one stays at
    /// `n_fast`.
    fn start(n_fast: usize, open: bool, u: f64, n_floor: usize) -> Self {
        let mut b = Bracket {
            lo: n_fast,
            lo_plan: open.then_some(0),
            hi: (!open).then_some(n_fast),
            trial: n_fast,
            open,
        };
        if open {
            b.update(false, u, n_floor);
        }
        b
    }

    /// Two N closer than this (2 %, at least one sample) are one answer.
    fn settled(&self, hi: usize) -> bool {
        hi - self.lo <= (hi / 50).max(1)
    }

    /// Takes the result of planning at `trial`: `ok` (no violation in the zone) and its use
    /// `u`. The next trial is where the use would reach [`TARGET_USE`] (use scales with
    /// 1 / N), kept inside the bracket. It closes once the bracket is settled (within 2 %,
    /// or one sample) or, at a trial that holds, once the model puts the answer within 2 %
    /// of it: one plan less a zone, for an answer at most a sample or two slow. At the
    /// floor and still over, it closes unsafe.
    fn update(&mut self, ok: bool, u: f64, n_floor: usize) -> Option<bool> {
        let t = self.trial;
        let aim = (t as f64 * u / TARGET_USE).ceil() as usize;
        if ok {
            self.hi = Some(t);
            if self.settled(t) || aim * 50 >= t * 49 {
                self.open = false;
                return Some(true);
            }
            self.trial = aim.clamp(self.lo + 1, t - 1).max((self.lo + t) / 2);
        } else {
            if t >= n_floor {
                self.open = false;
                return Some(false);
            }
            self.lo = t;
            let ahead = aim.max(t + (t / 20).max(1));
            self.trial = match self.hi {
                Some(hi) if self.settled(hi) => {
                    self.open = false;
                    return Some(true);
                }
                Some(hi) if ahead >= hi => (t + hi) / 2,
                Some(_) => ahead,
                None => ahead.min(n_floor),
            };
        }
        None
    }
}

/// A plan, its joint path and its violations per zone, with the zones' N it was made at.
struct Evaluation {
    n: Vec<usize>,
    plan: Plan,
    jp: joint_path::JointPath,
    by: Vec<usize>,
}

/// The search's state: the part, the robot, the parameters being tuned, the N range, the
/// plans made so far and the last of them (the final check reuses it when nothing changed).
struct Search<'a> {
    via: &'a ViaPoints,
    robot: &'a Robot,
    p: Params,
    n_fast: usize,
    n_floor: usize,
    evaluated: usize,
    /// The zones' N of every plan made, in order.
    trials: Vec<Vec<usize>>,
    /// Whether the floor was lowered by the sample cap ([`Search::eval`]).
    capped: bool,
}

impl Search<'_> {
    fn freqs(&self, n: &[usize]) -> Vec<f64> {
        n.iter().map(|n| freq_of(*n, self.p.ts_s)).collect()
    }

    /// Plans with zone z at `n[z]` samples a knot (at most the floor). A trial that would
    /// pass the samples a plan may have ([`planner::MAX_SAMPLES`]: slow zones lengthen the
    /// plan) lowers the floor, by the share of the cap it asked, until the plan fits: the
    /// search then goes no slower, and a zone still over a limit there is reported so.
    fn eval(&mut self, n: Vec<usize>) -> Result<Evaluation, PlanError> {
        loop {
            let n: Vec<usize> = n.iter().map(|v| (*v).min(self.n_floor)).collect();
            self.p.reorient_freq_hz = self.freqs(&n);
            self.evaluated += 1;
            self.trials.push(n.clone());
            let top = n.iter().copied().max().unwrap_or(self.n_fast);
            match evaluate(self.via, &self.p, self.robot) {
                Err(PlanError::TooLong { samples, max, .. }) if top > self.n_fast => {
                    let share = (max as f64 / samples as f64).min(0.9);
                    self.n_floor = ((top as f64 * share) as usize).clamp(self.n_fast, top - 1);
                    self.capped = true;
                }
                result => {
                    let (plan, jp, by) = result?;
                    return Ok(Evaluation { n, plan, jp, by });
                }
            }
        }
    }

    /// Rounds of one plan with every open zone at its trial, until every bracket closes;
    /// `safe[z]` turns false for a zone no N clears. Returns the last plan made.
    fn narrow(
        &mut self,
        brackets: &mut [Bracket],
        fast: &[usize],
        safe: &mut [bool],
        mut last: Evaluation,
    ) -> Result<Evaluation, PlanError> {
        while brackets.iter().any(|b| b.open) {
            let n_fast = self.n_fast;
            let try_n = brackets
                .iter()
                .map(|b| {
                    if b.open {
                        b.trial
                    } else {
                        b.hi.unwrap_or(n_fast)
                    }
                })
                .collect();
            last = self.eval(try_n)?;
            for b in brackets.iter_mut() {
                b.trial = b.trial.min(self.n_floor);
            }
            let this_plan = self.trials.len() - 1;
            let used = use_by_zone(&last.plan, &last.jp, self.robot);
            for (z, b) in brackets.iter_mut().enumerate() {
                if b.open && last.by[z] > 0 {
                    b.lo_plan = Some(this_plan);
                }
                if b.open && b.update(last.by[z] == 0, used[z], self.n_floor) == Some(false) {
                    // No frequency clears it (a joint range or reach, which slowing only
                    // prolongs): keep whichever end leaves fewer samples over a limit.
                    safe[z] = false;
                    b.hi = Some(if fast[z] <= last.by[z] {
                        n_fast
                    } else {
                        self.n_floor
                    });
                }
            }
        }
        Ok(last)
    }

    /// The plan at `hi`, checked: the zones were narrowed together, and a neighbour's
    /// choice can still tip a sample at a zone's edge over a limit. Such a zone is slowed
    /// by a tenth until it holds, at most [`REPAIR_ROUNDS`] times.
    fn repair(
        &mut self,
        mut hi: Vec<usize>,
        safe: &[bool],
        last: Evaluation,
    ) -> Result<Evaluation, PlanError> {
        let mut e = if last.n == hi {
            self.p.reorient_freq_hz = self.freqs(&hi);
            last
        } else {
            self.eval(hi.clone())?
        };
        for _ in 0..REPAIR_ROUNDS {
            let tipped: Vec<usize> = (0..hi.len())
                .filter(|z| safe[*z] && e.by[*z] > 0 && hi[*z] < self.n_floor)
                .collect();
            if tipped.is_empty() {
                break;
            }
            for z in tipped {
                hi[z] = (hi[z] + hi[z].div_ceil(10)).min(self.n_floor);
            }
            e = self.eval(hi.clone())?;
        }
        Ok(e)
    }

    /// The chosen plan `e`, its slowed zones a sample faster where they still hold. Each
    /// zone's bracket was closed, and repaired, with its neighbours at other trials, and
    /// may have closed on the model's word a sample or two slow; with the neighbours
    /// chosen, a zone can often run a sample faster (on about one seeded seal part in 20:
    /// 10-20 % of its time). A zone whose bracket found one sample faster over a limit with
    /// every other zone as chosen is done. A round plans every other slowed zone one
    /// sample faster at once. If nothing new breaks, all of them keep it and go on; else
    /// the zones that broke (all that tried, if only other places broke) are tried again
    /// one at a time, up to [`ALONE_AT_MOST`] of them, or close where they were, and the
    /// rest try again. Every plan kept was checked whole.
    fn tighten(
        &mut self,
        brackets: &[Bracket],
        safe: &[bool],
        mut e: Evaluation,
    ) -> Result<Evaluation, PlanError> {
        let zones = e.n.len();
        // The plan that broke zone z had it one sample faster and every other zone as now.
        let proven = |z: usize| {
            brackets[z].lo_plan.is_some_and(|i| {
                let n = &self.trials[i];
                n[z] + 1 == e.n[z] && (0..zones).all(|j| j == z || n[j] == e.n[j])
            })
        };
        let mut step: Vec<Step> = (0..zones)
            .map(|z| {
                let open = safe[z] && e.by[z] == 0 && e.n[z] > self.n_fast && !proven(z);
                if open { Step::Together } else { Step::Done }
            })
            .collect();
        for _ in 0..TIGHTEN_ROUNDS {
            // A zone queued alone goes first, one a round; else every zone trying together.
            let trying: Vec<usize> = match (0..zones).find(|&z| step[z] == Step::Alone) {
                Some(z) => vec![z],
                None => (0..zones).filter(|&z| step[z] == Step::Together).collect(),
            };
            if trying.is_empty() {
                break;
            }
            let mut trial = e.n.clone();
            for &z in &trying {
                trial[z] -= 1;
            }
            let t = self.eval(trial)?;
            let worse = |z: usize| t.by[z] > e.by[z];
            if !(0..=zones).any(worse) {
                for &z in &trying {
                    step[z] = if t.n[z] > self.n_fast {
                        Step::Together
                    } else {
                        Step::Done
                    };
                }
                e = t;
                continue;
            }
            // Who broke: the zones that tried and got worse, or, if only other places did,
            // all that tried. A few are tried again alone (zones meet through the base and
            // the stretches between them); one alone, or many, close.
            let mut broke: Vec<usize> = trying.iter().copied().filter(|&z| worse(z)).collect();
            if broke.is_empty() {
                broke = trying.clone();
            }
            let again = trying.len() > 1 && broke.len() <= ALONE_AT_MOST;
            for z in broke {
                step[z] = if again { Step::Alone } else { Step::Done };
            }
        }
        // The plan kept is the one the parameters name (a trial may have been planned last).
        self.p.reorient_freq_hz = self.freqs(&e.n);
        Ok(e)
    }
}

/// The most times [`search`] halves the tool acceleration, and, after, the start and stop
/// ramps' own.
pub const ACCEL_HALVINGS: usize = 3;

/// Searches every zone's frequency, starting from `params` (its technological frequency is
/// the ceiling). Some limits are broken by the speed ramps, not by any speed: the ramps
/// accelerate the tool at `max_tool_accel_m_s2`, and the start and stop ramps at
/// [`Params::end_ramp_accel`], whatever the frequencies, and near a singular pose that
/// alone is too much for an axis. On seeded seal parts, a zone that no frequency cleared
/// (part 9020: axis 2 at 134 % of its acceleration as the tool left the zone at 2 m/s^2 and
/// 5-30 mm/s), and the start ramp (part 1002: axis 2 at 278 % in the first 20 ms, where
/// 1 mm of tool travel turned it 1.6 deg). So the search runs again, at most
/// [`ACCEL_HALVINGS`] times each, first with the tool acceleration (every ramp) halved
/// while a zone in reach is left over a limit, then with the start and stop ramps' own
/// halved while they leave samples over a limit, so that the zones keep theirs (part
/// 15049: at 0.25 m/s^2 everywhere its start ramp passed and its short zone, the ramps
/// crossing, turned too fast; with the start and stop ramps alone at 0.25 nothing is
/// left). A step is kept where it leaves fewer samples over a limit, no zone uncleared
/// that was cleared, and clears what it was halved for. The ramps are short at seal speeds
/// (rest to 38 mm/s in 28 ms at 2 m/s^2, 113 ms at 0.5), so this costs the cycle little.
pub fn search(via: &ViaPoints, params: &Params, robot: &Robot) -> Result<AutoReorient, PlanError> {
    let mut best = search_at(via, params, robot)?;
    let mut plans = best.plans_evaluated;
    let before = (best.violations_before, best.thesis_setting_total_time_s);
    let first_stuck = stuck(&best);
    // The zones' ramps: the tool acceleration (a halving may not yet clear a zone: the
    // halvings go on).
    plans += halvings(
        via,
        robot,
        &mut best,
        params.clone(),
        |a| stuck(a).len(),
        |p| {
            p.max_tool_accel_m_s2 *= 0.5;
            p.max_tool_accel_m_s2
        },
    )?;
    if best.params.max_tool_accel_m_s2 < params.max_tool_accel_m_s2 {
        let still = stuck(&best);
        best.tool_accel_lowered = Some(AccelLowered {
            from_m_s2: params.max_tool_accel_m_s2,
            zones: first_stuck
                .into_iter()
                .filter(|z| !still.contains(z))
                .collect(),
        });
    }
    // Then the start and stop ramps alone, at the tool acceleration kept. At 1 m/s^2 part
    // 2047's start ramp still broke axis 2 on as many samples, at 0.5 on none. (The ramps
    // grow longer as their acceleration falls; the count is over each plan's own ramps, and
    // fewer samples over a limit anywhere must come too.)
    let p = Params {
        max_tool_accel_m_s2: best.params.max_tool_accel_m_s2,
        ..params.clone()
    };
    let ramps_before = (p.end_ramp_accel(), best.violations_on_end_ramps);
    plans += halvings(
        via,
        robot,
        &mut best,
        p,
        |a| a.violations_on_end_ramps,
        |p| {
            p.end_ramp_accel_m_s2 = Some(p.end_ramp_accel() * 0.5);
            p.end_ramp_accel()
        },
    )?;
    if best.params.end_ramp_accel_m_s2 != params.end_ramp_accel_m_s2 {
        best.end_ramp_accel_lowered = Some(EndRampsLowered {
            from_m_s2: ramps_before.0,
            violations: ramps_before.1,
        });
    }
    // What the user started from: the samples over a limit, and the reference cycle.
    (best.violations_before, best.thesis_setting_total_time_s) = before;
    if best.violations_outside_zones > 0 {
        let n_tech_floor =
            planner::samples_per_knot(TECH_FLOOR_HZ.min(params.freq_hz), params.ts_s);
        if let Some(speed) = best.params.speed_mm_s {
            let (v, n) = passing_speed(via, &best.params, robot, (speed, best.total_time_s))?;
            best.passing_speed_mm_s = v;
            plans += n;
        } else {
            let (v, f, n) =
                what_passes(via, &best.params, robot, (n_tech_floor, best.total_time_s))?;
            (best.passing_velocity, best.passing_freq_hz) = (v, f);
            plans += n;
        }
    }
    best.plans_evaluated = plans;
    Ok(best)
}

/// Searches again from `p` with the acceleration `halve` halves (it returns the new value),
/// at most [`ACCEL_HALVINGS`] times while `best` leaves something `left` counts and the
/// acceleration stays in range; keeps a result that is [`better`] and leaves less of it.
/// Returns the plans evaluated.
fn halvings(
    via: &ViaPoints,
    robot: &Robot,
    best: &mut AutoReorient,
    mut p: Params,
    left: impl Fn(&AutoReorient) -> usize,
    halve: impl Fn(&mut Params) -> f64,
) -> Result<usize, PlanError> {
    let mut plans = 0;
    for _ in 0..ACCEL_HALVINGS {
        if halve(&mut p) < TOOL_ACCEL_RANGE_M_S2.0 || left(best) == 0 {
            break;
        }
        let next = search_at(via, &p, robot)?;
        plans += next.plans_evaluated;
        if better(&next, best) && left(&next) < left(best) {
            *best = next;
        }
    }
    Ok(plans)
}

/// The zones (0-based) in reach that a search left over a limit.
fn stuck(a: &AutoReorient) -> Vec<usize> {
    let stuck = a.zones.iter().filter(|z| !z.safe && !z.out_of_reach);
    stuck.map(|z| z.zone).collect()
}

/// Whether `next` leaves fewer samples over a limit than `best` and no zone uncleared that
/// `best` cleared.
fn better(next: &AutoReorient, best: &AutoReorient) -> bool {
    let was = stuck(best);
    next.violations < best.violations && stuck(next).iter().all(|z| was.contains(z))
}

/// [`search`] at the tool and the start and stop ramps' accelerations of `params`.
fn search_at(via: &ViaPoints, params: &Params, robot: &Robot) -> Result<AutoReorient, PlanError> {
    let zones = via.zones().len();
    let ts = params.ts_s;
    let n_fast = planner::samples_per_knot(params.freq_hz, ts).max(1);
    let mut s = Search {
        via,
        robot,
        p: params.clone(),
        n_fast,
        n_floor: planner::samples_per_knot(FLOOR_HZ.min(params.freq_hz), ts).max(n_fast),
        evaluated: 0,
        trials: Vec::new(),
        capped: false,
    };
    let first = s.eval(vec![n_fast; zones])?;
    let fast = first.by.clone();
    let out_of_reach = out_of_reach_by_zone(&first.plan, &first.jp, robot);
    let fast_use = use_by_zone(&first.plan, &first.jp, robot);
    let mut safe: Vec<bool> = out_of_reach.iter().map(|o| !o).collect();
    let mut brackets: Vec<Bracket> = (0..zones)
        .map(|z| {
            Bracket::start(
                n_fast,
                fast[z] > 0 && !out_of_reach[z],
                fast_use[z],
                s.n_floor,
            )
        })
        .collect();
    let last = s.narrow(&mut brackets, &fast, &mut safe, first)?;
    let hi = brackets.iter().map(|b| b.hi.unwrap_or(n_fast)).collect();
    let repaired = s.repair(hi, &safe, last)?;
    let Evaluation { plan, jp, by, .. } = s.tighten(&brackets, &safe, repaired)?;
    let p = s.p.clone();
    let n_tech_floor = planner::samples_per_knot(TECH_FLOOR_HZ.min(p.freq_hz), ts);
    let thesis_setting = Params {
        reorient_freq_hz: vec![freq_of(n_tech_floor, ts); zones],
        ..p.clone()
    };
    // Every zone at 10 Hz may itself pass the sample cap (thousands of zones): no figure.
    let thesis_setting_total_time_s = match planner::duration_s(via, &thesis_setting) {
        Err(PlanError::TooLong { .. }) => f64::NAN,
        other => other?,
    };
    let plans = s.evaluated + 1;
    Ok(AutoReorient {
        zones: (0..zones)
            .map(|z| ZoneChoice {
                zone: z,
                freq_hz: p.reorient_freq_hz[z],
                safe: safe[z] && by[z] == 0,
                out_of_reach: out_of_reach[z],
            })
            .collect(),
        total_time_s: plan.metrics().total_time_s,
        outside: stretches(&plan, &jp, robot),
        params: p,
        thesis_setting_total_time_s,
        violations: by.iter().sum(),
        violations_before: fast.iter().sum(),
        violations_outside_zones: by[zones],
        violations_on_end_ramps: on_end_ramps(&plan, &jp, robot),
        passing_velocity: None,
        passing_freq_hz: None,
        passing_speed_mm_s: None,
        plans_evaluated: plans,
        sample_cap_floor_hz: s.capped.then(|| freq_of(s.n_floor, ts)),
        tool_accel_lowered: None,
        end_ramp_accel_lowered: None,
    })
}

/// Samples on the start and stop ramps over a speed or acceleration limit (not the
/// unreachable or out-of-range ones, which no gentler ramp changes).
fn on_end_ramps(plan: &Plan, jp: &joint_path::JointPath, robot: &Robot) -> usize {
    let (ramp, total) = (plan.end_ramp_s(), plan.metrics().total_time_s);
    let on_ramp = |t: f64| t <= ramp || t >= total - ramp;
    let samples = plan.samples().iter().enumerate();
    let over = |k: usize| jp.violation[k] && !out_of_reach(jp, robot, k);
    samples.filter(|(k, s)| over(*k) && on_ramp(s.t_s)).count()
}

/// Runs of violating samples outside the zones, with their via-points and first limit.
fn stretches(plan: &Plan, jp: &joint_path::JointPath, robot: &Robot) -> Vec<Stretch> {
    let outside = |k: usize| jp.violation[k] && plan.samples()[k].zone.is_none();
    joint_path::runs(plan.samples().len(), outside)
        .into_iter()
        .map(|(first, last)| {
            let (first_via, last_via) = plan.via_span(first, last);
            Stretch {
                first_sample: first,
                last_sample: last,
                from_s: plan.samples()[first].t_s,
                to_s: plan.samples()[last].t_s,
                first_via,
                last_via,
                limit: (first..=last)
                    .find_map(|i| jp.broken_limit(robot, i))
                    .unwrap_or_else(|| "unreachable".into()),
            }
        })
        .collect()
}

/// Whether the plan at `q` leaves no violation outside the zones; a plan past the samples
/// a plan may have passes nothing (it cannot be made).
fn passes_outside(via: &ViaPoints, q: &Params, robot: &Robot) -> Result<bool, PlanError> {
    match evaluate(via, q, robot) {
        Ok((_, _, counts)) => Ok(counts[counts.len() - 1] == 0),
        Err(PlanError::TooLong { .. }) => Ok(false),
        Err(e) => Err(e),
    }
}

/// The lowest value worth trying of a parameter the cycle time falls with in proportion
/// (a speed, the Velocity), from the bottom of its range `range_lo`: where a plan that takes
/// `time_s` at `value` keeps within 90 % of [`planner::MAX_SAMPLES`] samples of `ts` s.
/// At 0.1 mm/s the hood's plan would take 5 hours: past the cap, the search failed.
fn lowest_within_cap(range_lo: f64, (value, time_s): (f64, f64), ts: f64) -> f64 {
    let cap_s = 0.9 * planner::MAX_SAMPLES as f64 * ts;
    range_lo.max(value * time_s / cap_s).min(value)
}

/// The highest process speed, from the lowest in range (or that the sample cap allows) up
/// to `asked` (mm/s, with the plan's time there, s), with no violation outside the zones:
/// bisection on a log scale, with the plans it took.
fn passing_speed(
    via: &ViaPoints,
    p: &Params,
    robot: &Robot,
    (asked, time_s): (f64, f64),
) -> Result<(Option<f64>, usize), PlanError> {
    let mut plans = 0;
    let mut outside = |v: f64| -> Result<bool, PlanError> {
        plans += 1;
        let q = Params {
            speed_mm_s: Some(v),
            ..p.clone()
        };
        passes_outside(via, &q, robot)
    };
    let lowest = lowest_within_cap(planner::params::SPEED_RANGE_MM_S.0, (asked, time_s), p.ts_s);
    if !outside(lowest)? {
        return Ok((None, plans));
    }
    let (mut good, mut bad) = (lowest.ln(), asked.ln());
    for _ in 0..12 {
        let mid = 0.5 * (good + bad);
        if outside(mid.exp())? {
            good = mid
        } else {
            bad = mid
        }
    }
    Ok((Some(good.exp()), plans))
}

/// The highest Velocity (at the chosen frequencies) and the highest technological frequency
/// (at the given Velocity, zones no faster than it) with no violation outside the zones;
/// bisection, with the number of plans it took.
fn what_passes(
    via: &ViaPoints,
    p: &Params,
    robot: &Robot,
    (n_tech_floor, time_s): (usize, f64),
) -> Result<(Option<f64>, Option<f64>, usize), PlanError> {
    let mut plans = 0;
    let mut outside = |q: &Params| -> Result<bool, PlanError> {
        plans += 1;
        passes_outside(via, q, robot)
    };
    let velocity = {
        let lowest = lowest_within_cap(VELOCITY_RANGE.0, (p.velocity, time_s), p.ts_s);
        let (mut bad, mut good) = (p.velocity, lowest);
        let at = |v: f64| Params {
            velocity: v,
            ..p.clone()
        };
        if outside(&at(good))? {
            for _ in 0..8 {
                let mid = 0.5 * (bad + good);
                if outside(&at(mid))? {
                    good = mid
                } else {
                    bad = mid
                }
            }
            Some(good)
        } else {
            None
        }
    };
    let ts = p.ts_s;
    let n_tech = planner::samples_per_knot(p.freq_hz, ts);
    let at = |n: usize| Params {
        freq_hz: freq_of(n, ts),
        reorient_freq_hz: p
            .reorient_freq_hz
            .iter()
            .map(|f| f.min(freq_of(n, ts)))
            .collect(),
        ..p.clone()
    };
    let freq = if outside(&at(n_tech_floor))? {
        let (mut bad, mut good) = (n_tech, n_tech_floor);
        while good - bad > 1 {
            let mid = (bad + good) / 2;
            if outside(&at(mid))? {
                good = mid
            } else {
                bad = mid
            }
        }
        Some(freq_of(good, ts))
    } else {
        None
    };
    Ok((velocity, freq, plans))
}
