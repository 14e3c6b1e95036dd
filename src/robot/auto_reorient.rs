//! The fastest safe re-orientation: for each zone, the highest filter frequency at which no
//! joint exceeds its speed, acceleration or range limit inside that zone, found over
//! N = round(1 / (F Ts)) (fewer samples a knot is faster) by galloping (N doubles from the
//! technological N until the zone is safe) and then bisection; a slow zone has many
//! samples, so the slowest setting is only planned for a zone that needs it.
//!
//! The time law ([`crate::planner::time_law`]) keeps every speed change of a zone inside the
//! zone, on one geometry, so the samples of zone r depend on zone r's frequency alone. The
//! zones are therefore searched all at once: each round plans the part once with every
//! undecided zone at its own next trial and narrows each bracket by its own violations. The
//! cost is about 2 log2(N_safe / N_tech) + 3 plans whatever the number of zones, linear in
//! the part (not yet local to each zone). A last plan checks every sample; violations on the
//! technological path, which no zone frequency changes, are reported with their time and
//! via-points, together with the highest Velocity and technological frequency that pass.

use super::{Robot, joint_path};
use crate::planner::params::VELOCITY_RANGE;
use crate::planner::{self, Params, Plan, PlanError, ViaPoints};

/// The slowest zone frequency considered, Hz: the bottom of the parameter's range. Below the
/// technological frequency a zone runs slower than cruise by F_tech / F_zone, and its joint
/// accelerations fall with the square of that; a tight seal corner can need 10x.
pub const FLOOR_HZ: f64 = 1.0;

/// The most rounds of slowing a zone that the joint bisection left a sample over a limit.
const REPAIR_ROUNDS: usize = 6;

/// The slowest technological frequency suggested when the technological path itself breaks
/// a limit, Hz (the seed's own re-orientation setting): below it the bead would be laid at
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
    /// Total time with every zone at [`TECH_FLOOR_HZ`] (the seed's re-orientation
    /// setting; the technological frequency if that is lower), s.
    pub seed_setting_total_time_s: f64,
    /// Samples over a limit in the final plan, anywhere.
    pub violations: usize,
    /// Samples over a limit with every zone at the technological frequency (before).
    pub violations_before: usize,
    /// Violations left outside the zones (the zone frequency cannot remove them).
    pub violations_outside_zones: usize,
    pub outside: Vec<Stretch>,
    /// The highest Velocity at which the technological path passes, at the chosen
    /// frequencies (None: even the lowest does not, or nothing to fix).
    pub passing_velocity: Option<f64>,
    /// The highest technological frequency that passes at the given Velocity, Hz.
    pub passing_freq_hz: Option<f64>,
    pub plans_evaluated: usize,
}

impl AutoReorient {
    /// What the search chose, in words (the command line's table, the window's status);
    /// `line_of` turns a via-point index into its line in the part's file.
    pub fn describe(&self, line_of: &dyn Fn(usize) -> usize) -> String {
        let a = self;
        let mut out = String::from("Automatic re-orientation frequency:\n");
        for z in &a.zones {
            out += &format!(
                "  zone {}: {:.1} Hz{}\n",
                z.zone + 1,
                z.freq_hz,
                match (z.safe, z.out_of_reach) {
                    (true, _) => "",
                    (false, true) => {
                        " (out of reach or outside a joint range: no frequency changes that; the part must move, --place auto)"
                    }
                    (false, false) => " (still over a limit: no frequency tried clears it)",
                }
            );
        }
        out += &format!(
            "  cycle time {:.2} s, {:.2} s shorter than with every zone at {} Hz ({:.2} s); {} plans tried\n",
            a.total_time_s,
            a.seed_setting_total_time_s - a.total_time_s,
            TECH_FLOOR_HZ,
            a.seed_setting_total_time_s,
            a.plans_evaluated
        );
        out += &format!(
            "  samples over a joint limit: {} before, {} after\n",
            a.violations_before, a.violations
        );
        if a.violations_outside_zones > 0 {
            out += &format!(
                "  {} samples over a joint limit remain on the technological path (no zone frequency changes them):\n",
                a.violations_outside_zones
            );
            for s in a.outside.iter().take(8) {
                out += &format!(
                    "    {:.3}-{:.3} s, via-point lines {}-{}: {}\n",
                    s.from_s,
                    s.to_s,
                    line_of(s.first_via),
                    line_of(s.last_via),
                    s.limit
                );
            }
            if a.outside.len() > 8 {
                out += &format!("    ... and {} more stretches\n", a.outside.len() - 8);
            }
            match a.passing_velocity {
                Some(v) => out += &format!("  what would pass: Velocity {v:.2} or lower\n"),
                None => out += "  no Velocity in range passes at this frequency\n",
            }
            match a.passing_freq_hz {
                Some(f) => {
                    out += &format!("  or: the technological frequency at {f:.1} Hz or lower\n")
                }
                None => out += "  no technological frequency down to the floor passes\n",
            }
        }
        out
    }
}

fn freq_of(n: usize, ts: f64) -> f64 {
    1.0 / (n as f64 * ts)
}

/// Violating samples per zone (index zones.len(): outside every zone).
pub fn violations_by_zone(plan: &Plan, jp: &joint_path::JointPath) -> Vec<usize> {
    let mut by = vec![0; plan.zones.len() + 1];
    for (s, v) in plan.samples.iter().zip(&jp.violation) {
        if *v {
            by[s.zone.unwrap_or(plan.zones.len())] += 1;
        }
    }
    by
}

/// Per zone: whether a sample in it is unreachable or outside a joint range. Slowing the
/// zone does not move its path, so such a zone is not searched: it only gets longer.
fn out_of_reach_by_zone(plan: &Plan, jp: &joint_path::JointPath, robot: &Robot) -> Vec<bool> {
    let mut out = vec![false; plan.zones.len()];
    for (k, s) in plan.samples.iter().enumerate() {
        let Some(z) = s.zone else { continue };
        if out[z] || !jp.violation[k] {
            continue;
        }
        out[z] = !jp.reachable[k]
            || jp.q[k].iter().zip(&robot.joints).any(|(a, l)| {
                let d = a.to_degrees();
                d < l.min_deg || d > l.max_deg
            });
    }
    out
}

/// Plans and solves the joint path; the violations per zone.
fn evaluate(via: &ViaPoints, p: &Params, robot: &Robot) -> Result<Vec<usize>, PlanError> {
    let plan = planner::plan(via, p)?;
    Ok(violations_by_zone(&plan, &joint_path::solve(&plan, robot)))
}

/// Searches every zone's frequency, starting from `params` (its technological frequency is
/// the ceiling).
pub fn search(via: &ViaPoints, params: &Params, robot: &Robot) -> Result<AutoReorient, PlanError> {
    let mut p = params.clone();
    let zones = via.zones().len();
    let ts = p.ts_s;
    let n_fast = planner::samples_per_knot(p.freq_hz, ts).max(1);
    let n_floor = planner::samples_per_knot(FLOOR_HZ.min(p.freq_hz), ts).max(n_fast);
    let mut evaluated = 0;
    let mut eval = |n: &[usize], p: &mut Params| -> Result<Vec<usize>, PlanError> {
        p.reorient_freq_hz = n.iter().map(|n| freq_of(*n, ts)).collect();
        evaluated += 1;
        evaluate(via, p, robot)
    };
    // Brackets: lo violates (or is the fastest), hi is safe (or the floor). Each open zone
    // first gallops (N doubles) until it is safe, then bisects; a slow plan has many
    // samples, so the floor is only tried by a zone that needs it.
    let mut lo = vec![n_fast; zones];
    let mut hi = vec![n_floor; zones];
    p.reorient_freq_hz = lo.iter().map(|n| freq_of(*n, ts)).collect();
    let fast_plan = planner::plan(via, &p)?;
    let fast_jp = joint_path::solve(&fast_plan, robot);
    let fast = violations_by_zone(&fast_plan, &fast_jp);
    let out_of_reach = out_of_reach_by_zone(&fast_plan, &fast_jp, robot);
    drop((fast_plan, fast_jp));
    let violations_before = fast.iter().sum();
    let mut open: Vec<bool> = (0..zones)
        .map(|z| fast[z] > 0 && !out_of_reach[z])
        .collect();
    let mut galloping = open.clone();
    let mut safe: Vec<bool> = (0..zones).map(|z| !out_of_reach[z]).collect();
    for z in 0..zones {
        if !open[z] {
            hi[z] = n_fast;
        }
    }
    while (0..zones).any(|z| open[z] && hi[z] - lo[z] > 1) {
        let try_n: Vec<usize> = (0..zones)
            .map(|z| match (open[z] && hi[z] - lo[z] > 1, galloping[z]) {
                (true, true) => (2 * lo[z]).min(n_floor),
                (true, false) => (lo[z] + hi[z]) / 2,
                (false, _) => hi[z],
            })
            .collect();
        let v = eval(&try_n, &mut p)?;
        for z in 0..zones {
            if !(open[z] && hi[z] - lo[z] > 1) {
                continue;
            }
            if v[z] == 0 {
                hi[z] = try_n[z];
                galloping[z] = false;
            } else if try_n[z] == n_floor {
                // No frequency clears it (a joint range or reach, which slowing only
                // prolongs): keep whichever end leaves fewer samples over a limit.
                open[z] = false;
                safe[z] = false;
                hi[z] = if fast[z] <= v[z] { n_fast } else { n_floor };
            } else {
                lo[z] = try_n[z];
            }
        }
    }
    // The zones were bisected together; a neighbour's choice can still tip a sample at a
    // zone's edge over a limit. Slow such a zone down by a tenth until it holds.
    let mut repairs = 0;
    let (plan, jp, by) = loop {
        p.reorient_freq_hz = hi.iter().map(|n| freq_of(*n, ts)).collect();
        let plan = planner::plan(via, &p)?;
        let jp = joint_path::solve(&plan, robot);
        let by = violations_by_zone(&plan, &jp);
        let tipped: Vec<usize> = (0..zones)
            .filter(|z| safe[*z] && by[*z] > 0 && hi[*z] < n_floor)
            .collect();
        if tipped.is_empty() || repairs == REPAIR_ROUNDS {
            break (plan, jp, by);
        }
        repairs += 1;
        for z in tipped {
            hi[z] = (hi[z] + hi[z].div_ceil(10)).min(n_floor);
        }
    };
    let outside = stretches(&plan, &jp, robot);
    let n_tech_floor = planner::samples_per_knot(TECH_FLOOR_HZ.min(p.freq_hz), ts);
    let seed_setting = Params {
        reorient_freq_hz: vec![freq_of(n_tech_floor, ts); zones],
        ..p.clone()
    };
    let seed_setting_total_time_s = planner::plan(via, &seed_setting)?.metrics.total_time_s;
    let mut plans = evaluated + 3 + repairs;
    let (passing_velocity, passing_freq_hz) = if by[zones] > 0 {
        let (v, f, n) = what_passes(via, &p, robot, n_tech_floor)?;
        plans += n;
        (v, f)
    } else {
        (None, None)
    };
    Ok(AutoReorient {
        zones: (0..zones)
            .map(|z| ZoneChoice {
                zone: z,
                freq_hz: p.reorient_freq_hz[z],
                safe: safe[z] && by[z] == 0,
                out_of_reach: out_of_reach[z],
            })
            .collect(),
        total_time_s: plan.metrics.total_time_s,
        params: p,
        seed_setting_total_time_s,
        violations: by.iter().sum(),
        violations_before,
        violations_outside_zones: by[zones],
        outside,
        passing_velocity,
        passing_freq_hz,
        plans_evaluated: plans,
    })
}

/// Runs of violating samples outside the zones, with their via-points and first limit.
fn stretches(plan: &Plan, jp: &joint_path::JointPath, robot: &Robot) -> Vec<Stretch> {
    let outside = |k: usize| jp.violation[k] && plan.samples[k].zone.is_none();
    joint_path::runs(plan.samples.len(), outside)
        .into_iter()
        .map(|(first, last)| {
            let (first_via, last_via) = plan.via_span(first, last);
            Stretch {
                first_sample: first,
                last_sample: last,
                from_s: plan.samples[first].t_s,
                to_s: plan.samples[last].t_s,
                first_via,
                last_via,
                limit: (first..=last)
                    .find_map(|i| jp.broken_limit(robot, i))
                    .unwrap_or_else(|| "unreachable".into()),
            }
        })
        .collect()
}

/// The highest Velocity (at the chosen frequencies) and the highest technological frequency
/// (at the given Velocity, zones no faster than it) with no violation outside the zones;
/// bisection, with the number of plans it took.
fn what_passes(
    via: &ViaPoints,
    p: &Params,
    robot: &Robot,
    n_tech_floor: usize,
) -> Result<(Option<f64>, Option<f64>, usize), PlanError> {
    let mut plans = 0;
    let mut outside = |q: &Params| -> Result<bool, PlanError> {
        plans += 1;
        let v = evaluate(via, q, robot)?;
        Ok(v[v.len() - 1] == 0)
    };
    let velocity = {
        let (mut bad, mut good) = (p.velocity, VELOCITY_RANGE.0);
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
