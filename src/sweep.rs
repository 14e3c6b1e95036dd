//! The trade-off sweep: many plans of one part over a grid of parameters, each measured
//! (cycle time, path error, the joints' use of their limits), and the Pareto-optimal set:
//! the plans no other plan is at least as good as on every objective and better on one.
//!
//! Pure: no files, no clocks, no terminal. The plans run on rayon's pool; a caller's
//! `stop` flag ends the sweep between plans with the rows done so far, and `done` is told
//! each finished plan (a progress bar).

use std::sync::atomic::{AtomicBool, Ordering};

use rayon::prelude::*;
use serde::Serialize;

use crate::planner::{self, Params, Plan, ViaPoints};
use crate::robot::joint_path::JointMetrics;
use crate::robot::{Robot, joint_path};

/// A swept parameter.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Knob {
    AccPos,
    AccOr,
    /// The thesis's Velocity (no process speed asked).
    Velocity,
    /// The process speed, mm/s.
    Speed,
    /// The technological frequency, Hz.
    FreqTech,
    /// Every zone's frequency, Hz (at most the technological one).
    FreqZone,
    /// One zone's frequency (0-based), Hz, the others as they are.
    FreqOneZone(usize),
    /// The path tolerance, mm.
    Tolerance,
    /// The tool's acceleration limit, m/s^2.
    MaxToolAccel,
    /// The start and stop ramps' acceleration, m/s^2.
    EndRampAccel,
    /// The sampling time, s.
    Ts,
    /// The abscissa's low-pass span, s.
    AbscissaSmoothing,
    /// How far a fine corner may be rounded, mm.
    BlendFine,
}

impl Knob {
    /// Its option on the command line and its column in the results.
    pub fn name(self) -> String {
        match self {
            Knob::AccPos => "acc_pos".into(),
            Knob::AccOr => "acc_or".into(),
            Knob::Velocity => "velocity".into(),
            Knob::Speed => "speed_mm_s".into(),
            Knob::FreqTech => "freq_hz".into(),
            Knob::FreqZone => "zone_freq_hz".into(),
            Knob::FreqOneZone(z) => format!("zone{}_freq_hz", z + 1),
            Knob::Tolerance => "tolerance_mm".into(),
            Knob::MaxToolAccel => "max_tool_accel_m_s2".into(),
            Knob::EndRampAccel => "end_ramp_accel_m_s2".into(),
            Knob::Ts => "ts_s".into(),
            Knob::AbscissaSmoothing => "abscissa_smoothing_s".into(),
            Knob::BlendFine => "blend_fine_mm".into(),
        }
    }

    /// Its name in the window's table of knobs, with the unit.
    pub fn label(self) -> String {
        match self {
            Knob::AccPos => "Acc_pos".into(),
            Knob::AccOr => "Acc_or".into(),
            Knob::Velocity => "Velocity".into(),
            Knob::Speed => "Process speed [mm/s]".into(),
            Knob::FreqTech => "F tech [Hz]".into(),
            Knob::FreqZone => "Every zone [Hz]".into(),
            Knob::FreqOneZone(z) => format!("Zone {} [Hz]", z + 1),
            Knob::Tolerance => "Tolerance [mm]".into(),
            Knob::MaxToolAccel => "Tool accel. [m/s^2]".into(),
            Knob::EndRampAccel => "End ramps [m/s^2]".into(),
            Knob::Ts => "Ts [s]".into(),
            Knob::AbscissaSmoothing => "Abscissa low-pass [s]".into(),
            Knob::BlendFine => "Corner blend [mm]".into(),
        }
    }

    /// The values [`Params::validate`] takes for it.
    pub fn range(self) -> (f64, f64) {
        use crate::planner::params as r;
        match self {
            Knob::AccPos | Knob::AccOr => r::ACCURACY_RANGE,
            Knob::Velocity => r::VELOCITY_RANGE,
            Knob::Speed => r::SPEED_RANGE_MM_S,
            Knob::FreqTech | Knob::FreqZone | Knob::FreqOneZone(_) => r::FREQ_RANGE_HZ,
            Knob::Tolerance => r::TOLERANCE_RANGE_MM,
            Knob::MaxToolAccel | Knob::EndRampAccel => r::TOOL_ACCEL_RANGE_M_S2,
            Knob::Ts => r::TS_RANGE_S,
            Knob::AbscissaSmoothing => r::ABSCISSA_SMOOTHING_RANGE_S,
            Knob::BlendFine => r::BLEND_FINE_RANGE_MM,
        }
    }

    /// This parameter's value in `p`.
    pub fn get(self, p: &Params) -> f64 {
        match self {
            Knob::AccPos => p.acc_pos,
            Knob::AccOr => p.acc_or,
            Knob::Velocity => p.velocity,
            Knob::Speed => p.speed_mm_s.unwrap_or(f64::NAN),
            Knob::FreqTech => p.freq_hz,
            Knob::FreqZone => p.zone_freq_hz(0),
            Knob::FreqOneZone(z) => p.zone_freq_hz(z),
            Knob::Tolerance => p.tolerance_mm,
            Knob::MaxToolAccel => p.max_tool_accel_m_s2,
            Knob::EndRampAccel => p.end_ramp_accel_m_s2.unwrap_or(f64::NAN),
            Knob::Ts => p.ts_s,
            Knob::AbscissaSmoothing => p.abscissa_smoothing_s,
            Knob::BlendFine => p.blend_fine_mm,
        }
    }

    /// `p` with this parameter at `v`.
    pub fn set(self, p: &mut Params, v: f64) {
        match self {
            Knob::AccPos => p.acc_pos = v,
            Knob::AccOr => p.acc_or = v,
            Knob::Velocity => p.velocity = v,
            Knob::Speed => p.speed_mm_s = Some(v),
            Knob::FreqTech => p.freq_hz = v,
            Knob::FreqZone => p.reorient_freq_hz = vec![v],
            // Zones past the end of the list take its last entry: the zone after this one
            // gets its own entry, so that it and those after it keep their frequency.
            Knob::FreqOneZone(z) => {
                let mut f: Vec<f64> = (0..=(z + 1).max(p.reorient_freq_hz.len().saturating_sub(1)))
                    .map(|i| p.zone_freq_hz(i))
                    .collect();
                f[z] = v;
                p.reorient_freq_hz = f;
            }
            Knob::Tolerance => p.tolerance_mm = v,
            Knob::MaxToolAccel => p.max_tool_accel_m_s2 = v,
            Knob::EndRampAccel => p.end_ramp_accel_m_s2 = Some(v),
            Knob::Ts => p.ts_s = v,
            Knob::AbscissaSmoothing => p.abscissa_smoothing_s = v,
            Knob::BlendFine => p.blend_fine_mm = v,
        }
    }
}

/// One swept parameter and its values.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Axis {
    pub knob: Knob,
    pub values: Vec<f64>,
}

impl Axis {
    /// `values` of `knob`, each checked as `base` with it set ([`Params::validate`]); else
    /// the first value refused and why.
    pub fn checked(
        knob: Knob,
        values: Vec<f64>,
        base: &Params,
    ) -> Result<Axis, (f64, planner::PlanError)> {
        for v in &values {
            let mut p = base.clone();
            knob.set(&mut p, *v);
            p.validate().map_err(|e| (*v, e))?;
        }
        Ok(Axis { knob, values })
    }
}

/// Why a range could not be read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct RangeError(pub String);

/// The most values one axis may have.
pub const MAX_STEPS: usize = 1000;

/// A range as the command line writes it: `LO..HI:N` (N values evenly from LO to HI, N at
/// least 2), or one value.
pub fn parse_range(text: &str) -> Result<Vec<f64>, RangeError> {
    let bad = |why: &str| RangeError(format!("{text:?}: {why} (write LO..HI:N, or one value)"));
    let number = |s: &str| -> Result<f64, RangeError> {
        let v: f64 = s.trim().parse().map_err(|_| bad("not a number"))?;
        if v.is_finite() {
            Ok(v)
        } else {
            Err(bad("not finite"))
        }
    };
    let Some((span, steps)) = text.split_once(':') else {
        return if text.contains("..") {
            Err(bad("no :N"))
        } else {
            Ok(vec![number(text)?])
        };
    };
    let (lo, hi) = span.split_once("..").ok_or_else(|| bad("no .."))?;
    let (lo, hi) = (number(lo)?, number(hi)?);
    let n: usize = steps.trim().parse().map_err(|_| bad("N is not a count"))?;
    if !(2..=MAX_STEPS).contains(&n) {
        return Err(bad(&format!("N must be 2..{MAX_STEPS}")));
    }
    if hi < lo {
        return Err(bad("HI is below LO"));
    }
    Ok(evenly(lo, hi, n))
}

/// `n` values (at least 2) evenly from `lo` to `hi`: both ends exactly, each value between
/// rounded to 12 significant digits, so that 0.1..1:10 gives 0.3 and not
/// 0.30000000000000004, and the last is 1 and not 1.0000000000000002 (which a range check
/// refuses).
pub fn evenly(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| match i {
            0 => lo,
            i if i + 1 == n => hi,
            i => {
                // (hi - lo) * i overflowed to infinity for 0.1..1e308:10.
                let f = i as f64 / (n - 1) as f64;
                let v = if (hi - lo).is_finite() {
                    lo + (hi - lo) * f
                } else {
                    lo * (1.0 - f) + hi * f
                };
                // Rounded, kept within the ends (a 13-digit end could round past).
                let short: f64 = format!("{v:.11e}").parse().unwrap_or(v);
                short.clamp(lo, hi)
            }
        })
        .collect()
}

/// The most plans one sweep may make.
pub const MAX_PLANS: usize = 100_000;

/// Every combination of the axes' values, the first axis slowest, each as `base` with its
/// values set; an error past [`MAX_PLANS`].
pub fn grid(base: &Params, axes: &[Axis]) -> Result<Vec<Params>, RangeError> {
    let count = axes
        .iter()
        .try_fold(1usize, |n, a| n.checked_mul(a.values.len()))
        .filter(|n| *n <= MAX_PLANS)
        .ok_or_else(|| RangeError(format!("the grid has more than {MAX_PLANS} plans")))?;
    Ok((0..count)
        .map(|mut k| {
            let mut p = base.clone();
            for a in axes.iter().rev() {
                let n = a.values.len();
                a.knob.set(&mut p, a.values[k % n]);
                k /= n;
            }
            p
        })
        .collect())
}

/// What one plan of a sweep measured.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Row {
    /// Its place in the grid.
    pub index: usize,
    pub params: Params,
    /// None: the plan failed, and why.
    pub error: Option<String>,
    pub total_time_s: f64,
    /// Its samples (0 where it failed).
    pub samples: usize,
    pub max_path_error_mm: f64,
    pub via_points_out_of_tolerance: usize,
    /// The largest distance of a sample from the program's own geometry, mm.
    pub max_program_deviation_mm: f64,
    pub corner_slowdowns: usize,
    pub corner_time_lost_s: f64,
    /// The tool's largest jerk, m/s^3 (the third difference of its positions).
    pub max_jerk_m_s3: f64,
    /// The largest joint speed, acceleration and jerk over their limits (0 without a robot).
    pub max_joint_speed_ratio: f64,
    pub max_joint_accel_ratio: f64,
    pub max_joint_jerk_ratio: f64,
    /// Samples over a joint limit, out of reach and near the wrist singularity (0 without a
    /// robot).
    pub joint_limit_violations: usize,
    pub unreachable_samples: usize,
    pub wrist_singular_samples: usize,
    /// The joints' time-optimal bound and the cycle time over it, s (NaN where not asked:
    /// [`Measures::bound`]).
    pub time_optimal_bound_s: f64,
    pub time_over_bound_s: f64,
    /// On the Pareto front ([`pareto`]).
    pub pareto: bool,
}

/// A figure of a plan, each the lower the better: what a sweep's front is taken over, and
/// what the window's plot shows on its axes and in its colour.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Figure {
    /// Cycle time, s.
    Time,
    /// The cycle time over the joints' time-optimal bound, s (measured only where asked:
    /// [`Measures::bound`]).
    OverBound,
    /// The largest path error at the via-points, mm.
    Error,
    /// The largest distance of a sample from the program's own geometry, mm.
    Deviation,
    /// The tool's largest jerk, m/s^3.
    Jerk,
    /// The joints' use of their limits: the larger of the speed and acceleration ratios.
    JointUse,
    /// The largest joint jerk over its limit.
    JointJerk,
    /// Samples over a joint limit.
    OverLimit,
    /// Time lost to corner slow-downs, s.
    CornerLost,
}

/// The front's figures unless others are asked: cycle time, path error and the joints' use.
pub const DEFAULT_OBJECTIVES: [Figure; 3] = [Figure::Time, Figure::Error, Figure::JointUse];

impl Figure {
    pub const ALL: [Figure; 9] = [
        Figure::Time,
        Figure::OverBound,
        Figure::Error,
        Figure::Deviation,
        Figure::Jerk,
        Figure::JointUse,
        Figure::JointJerk,
        Figure::OverLimit,
        Figure::CornerLost,
    ];

    /// Its name in `--objectives` and the front's table.
    pub fn name(self) -> &'static str {
        match self {
            Figure::Time => "time",
            Figure::OverBound => "over_bound",
            Figure::Error => "error",
            Figure::Deviation => "deviation",
            Figure::Jerk => "jerk",
            Figure::JointUse => "joint_use",
            Figure::JointJerk => "joint_jerk",
            Figure::OverLimit => "over_limit",
            Figure::CornerLost => "corner_lost",
        }
    }

    /// Its label on a plot's axis, with the unit.
    pub fn label(self) -> &'static str {
        match self {
            Figure::Time => "cycle time [s]",
            Figure::OverBound => "time over the time-optimal bound [s]",
            Figure::Error => "max path error at the via-points [mm]",
            Figure::Deviation => "deviation from the program [mm]",
            Figure::Jerk => "max tool jerk [m/s^3]",
            Figure::JointUse => "joints' use of their speed and accel. limits",
            Figure::JointJerk => "max joint jerk / limit",
            Figure::OverLimit => "samples over a joint limit",
            Figure::CornerLost => "time lost at corners [s]",
        }
    }

    /// This figure of `r` (NaN where it was not measured or the plan failed).
    pub fn of(self, r: &Row) -> f64 {
        match self {
            Figure::Time => r.total_time_s,
            Figure::OverBound => r.time_over_bound_s,
            Figure::Error => r.max_path_error_mm,
            Figure::Deviation => r.max_program_deviation_mm,
            Figure::Jerk => r.max_jerk_m_s3,
            Figure::JointUse => r.max_joint_speed_ratio.max(r.max_joint_accel_ratio),
            Figure::JointJerk => r.max_joint_jerk_ratio,
            Figure::OverLimit => r.joint_limit_violations as f64,
            Figure::CornerLost => r.corner_time_lost_s,
        }
    }

    /// Its name in a short list (the window's pickers).
    pub fn short(self) -> &'static str {
        match self {
            Figure::Time => "cycle time",
            Figure::OverBound => "time over bound",
            Figure::Error => "via-point error",
            Figure::Deviation => "deviation",
            Figure::Jerk => "tool jerk",
            Figure::JointUse => "joints' use",
            Figure::JointJerk => "joint jerk",
            Figure::OverLimit => "over a limit",
            Figure::CornerLost => "corner time",
        }
    }

    /// `v`, a value of this figure, to the digits that matter.
    pub fn show(self, v: f64) -> String {
        match self {
            Figure::Time | Figure::OverBound | Figure::CornerLost => format!("{v:.3}"),
            Figure::Error | Figure::Deviation => format!("{v:.4}"),
            Figure::Jerk => format!("{v:.1}"),
            Figure::JointUse | Figure::JointJerk => format!("{v:.3}"),
            Figure::OverLimit => format!("{v:.0}"),
        }
    }

    /// A comma-separated list of names, each once: `time,deviation`.
    pub fn parse_list(text: &str) -> Result<Vec<Figure>, RangeError> {
        let names = Figure::ALL.map(Figure::name).join(", ");
        let mut out = Vec::new();
        for word in text.split(',').map(str::trim) {
            let f = Figure::ALL
                .into_iter()
                .find(|f| f.name() == word)
                .ok_or_else(|| RangeError(format!("{word:?} is not a figure (one of {names})")))?;
            if out.contains(&f) {
                return Err(RangeError(format!("{word:?} is named twice")));
            }
            out.push(f);
        }
        Ok(out)
    }
}

/// What a sweep measures of each plan beyond the planner's and the joints' own figures, and
/// over which figures its front is.
#[derive(Clone, Debug, PartialEq)]
pub struct Measures {
    /// The front's figures ([`DEFAULT_OBJECTIVES`] unless asked).
    pub objectives: Vec<Figure>,
    /// Each plan's time-optimal bound on the robot ([`crate::robot::bound`]): a second pass
    /// over the joint path, so only where asked.
    pub bound: bool,
}

impl Default for Measures {
    fn default() -> Self {
        Measures::over(&DEFAULT_OBJECTIVES)
    }
}

impl Measures {
    /// Over `objectives`, with the bound measured where one of them is the time over it.
    pub fn over(objectives: &[Figure]) -> Self {
        Measures {
            objectives: objectives.to_vec(),
            bound: objectives.contains(&Figure::OverBound),
        }
    }
}

/// Whether each of `rows` is on the front of `figures` among them ([`pareto`]).
pub fn front(rows: &[&Row], figures: &[Figure]) -> Vec<bool> {
    let values: Vec<Vec<f64>> = rows
        .iter()
        .map(|r| figures.iter().map(|f| f.of(r)).collect())
        .collect();
    pareto(&values)
}

/// A sweep whose first plan has more samples than this plans one at a time: two plans of
/// 3 million samples with their joint paths held at once took 1.14 GB on two threads (one,
/// 0.86 GB). The grid's first plan is its largest where the plans' length is swept (the
/// lowest speed, Velocity, frequency or Ts comes first).
pub const ONE_AT_A_TIME_SAMPLES: usize = 1_000_000;

/// Plans `via` at every parameter set of `grid` (with its joint path on `robot`, if
/// given), on rayon's pool (one at a time after a first plan of more than
/// [`ONE_AT_A_TIME_SAMPLES`] samples), and marks the Pareto front among the plans that succeeded.
/// Once `stop` is set, no further plan starts and the rows done so far are returned in
/// grid order. `done` is given each row as it is made (from the pool's threads, in the
/// order they finish: a progress bar, or a plot drawn as the rows come).
pub fn run(
    via: &ViaPoints,
    grid: &[Params],
    robot: Option<&Robot>,
    measures: &Measures,
    stop: &AtomicBool,
    done: &(dyn Fn(&Row) + Sync),
) -> Vec<Row> {
    let one = |(index, p): (usize, &Params)| {
        if stop.load(Ordering::Relaxed) {
            return None;
        }
        let row = measure(via, p, robot, measures.bound, index);
        done(&row);
        Some(row)
    };
    // The first plan alone: where it is large, the others follow one at a time.
    let mut rows: Vec<Row> = grid.iter().enumerate().take(1).filter_map(one).collect();
    if rows
        .first()
        .is_some_and(|r| r.samples > ONE_AT_A_TIME_SAMPLES)
    {
        rows.extend(grid.iter().enumerate().skip(1).filter_map(one));
    } else {
        rows.par_extend(grid.par_iter().enumerate().skip(1).filter_map(one));
    }
    let ok: Vec<usize> = (0..rows.len())
        .filter(|&i| rows[i].error.is_none())
        .collect();
    let on = front(
        &ok.iter().map(|&i| &rows[i]).collect::<Vec<_>>(),
        &measures.objectives,
    );
    for (i, on) in ok.iter().zip(on) {
        rows[*i].pareto = on;
    }
    rows
}

/// One plan of the sweep, measured (with its time-optimal bound if `bound` and a robot); a
/// plan that fails is a row with its error.
pub fn measure(
    via: &ViaPoints,
    p: &Params,
    robot: Option<&Robot>,
    bound: bool,
    index: usize,
) -> Row {
    match planner::plan(via, p) {
        Ok(plan) => {
            let joints = robot.map(|r| {
                let jp = joint_path::solve(&plan, r);
                if bound {
                    joint_path::with_bound(&plan, jp, r).metrics
                } else {
                    jp.metrics
                }
            });
            Row::of_plan(index, p, &plan, joints.as_ref())
        }
        Err(e) => Row {
            error: Some(e.to_string()),
            ..Row::empty(index, p)
        },
    }
}

impl Row {
    /// The figures of `plan` (made with `p`) and of its joint path's `joints`, if any; the
    /// time over the bound where the joints have one.
    pub fn of_plan(index: usize, p: &Params, plan: &Plan, joints: Option<&JointMetrics>) -> Row {
        let m = plan.metrics();
        let mut row = Row {
            total_time_s: m.total_time_s,
            samples: plan.samples().len(),
            max_path_error_mm: m.max_path_error_mm,
            via_points_out_of_tolerance: m.via_points_out_of_tolerance,
            max_program_deviation_mm: m.max_program_deviation_mm,
            corner_slowdowns: m.corner_slowdown_count,
            corner_time_lost_s: m.corner_time_lost_s,
            max_jerk_m_s3: m.max_jerk_m_s3,
            ..Row::empty(index, p)
        };
        if let Some(j) = joints {
            row.max_joint_speed_ratio = j.max_joint_speed_ratio;
            row.max_joint_accel_ratio = j.max_joint_accel_ratio;
            row.max_joint_jerk_ratio = j.max_joint_jerk_ratio;
            row.joint_limit_violations = j.joint_limit_violations;
            row.unreachable_samples = j.unreachable_samples;
            row.wrist_singular_samples = j.wrist_singular_samples;
            if let Some(b) = j.time_optimal_bound_s {
                row.time_optimal_bound_s = b;
                row.time_over_bound_s = m.total_time_s - b;
            }
        }
        row
    }

    /// A row of no figures yet (NaN, or 0 for the counts and the joints' ratios).
    pub fn empty(index: usize, p: &Params) -> Row {
        Row {
            index,
            params: p.clone(),
            error: None,
            total_time_s: f64::NAN,
            samples: 0,
            max_path_error_mm: f64::NAN,
            via_points_out_of_tolerance: 0,
            max_program_deviation_mm: f64::NAN,
            corner_slowdowns: 0,
            corner_time_lost_s: f64::NAN,
            max_jerk_m_s3: f64::NAN,
            max_joint_speed_ratio: 0.0,
            max_joint_accel_ratio: 0.0,
            max_joint_jerk_ratio: 0.0,
            joint_limit_violations: 0,
            unreachable_samples: 0,
            wrist_singular_samples: 0,
            time_optimal_bound_s: f64::NAN,
            time_over_bound_s: f64::NAN,
            pareto: false,
        }
    }
}

/// Whether each figure set is Pareto-optimal: no other is at most it on every objective
/// and below it on one (the lower the better). Equal sets are all on the front. NaN never
/// dominates and is dominated by any number. By sorting on the first objective, each set
/// is compared with those before it only: O(n^2) at worst, which a sweep's few thousand
/// plans afford (written here: a dozen lines, no crate for it).
pub fn pareto<F: AsRef<[f64]>>(figures: &[F]) -> Vec<bool> {
    let key = |f: &F| -> Vec<f64> {
        f.as_ref()
            .iter()
            .map(|x| if x.is_nan() { f64::INFINITY } else { *x })
            .collect()
    };
    let keyed: Vec<Vec<f64>> = figures.iter().map(key).collect();
    let mut order: Vec<usize> = (0..keyed.len()).collect();
    order.sort_by(|&a, &b| {
        keyed[a]
            .partial_cmp(&keyed[b])
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    let dominates = |a: &[f64], b: &[f64]| {
        a.iter().zip(b).all(|(x, y)| x <= y) && a.iter().zip(b).any(|(x, y)| x < y)
    };
    let mut on = vec![false; keyed.len()];
    let mut front: Vec<usize> = Vec::new();
    for &i in &order {
        // Only a set sorted before i can dominate it (it is no larger lexicographically).
        if !front.iter().any(|&f| dominates(&keyed[f], &keyed[i])) {
            on[i] = true;
            front.push(i);
        }
    }
    on
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_are_read_or_refused_with_the_text() {
        assert_eq!(
            parse_range("0.2..1:5").unwrap(),
            vec![0.2, 0.4, 0.6, 0.8, 1.0]
        );
        assert_eq!(parse_range("3").unwrap(), vec![3.0]);
        for bad in [
            "1..0:3",
            "0..1",
            "0..1:1",
            "a..1:3",
            "0..1:x",
            "nan",
            "0..1:5000",
        ] {
            let e = parse_range(bad).unwrap_err().0;
            assert!(e.contains(bad), "{e}");
        }
    }

    #[test]
    fn one_zone_swept_sets_that_zone_alone() {
        // Three zones at the defaults (F tech), then two given: each later zone keeps its own.
        for start in [vec![], vec![40.0], vec![40.0, 60.0, 70.0]] {
            let mut p = Params {
                reorient_freq_hz: start.clone(),
                ..Params::default()
            };
            let before: Vec<f64> = (0..3).map(|z| p.zone_freq_hz(z)).collect();
            Knob::FreqOneZone(1).set(&mut p, 10.0);
            let after: Vec<f64> = (0..3).map(|z| p.zone_freq_hz(z)).collect();
            assert_eq!(after, vec![before[0], 10.0, before[2]], "from {start:?}");
        }
    }

    #[test]
    fn evenly_spaced_values_end_exactly_and_print_short() {
        for n in 2..=MAX_STEPS {
            let v = evenly(0.1, 1.0, n);
            assert_eq!((v[0], v[n - 1]), (0.1, 1.0), "{n}");
            assert!(v.iter().all(|x| (0.1..=1.0).contains(x)), "{n}");
            assert!(v.windows(2).all(|w| w[1] > w[0]), "{n}");
        }
        assert_eq!(evenly(0.1, 1.0, 10)[2].to_string(), "0.3");
        assert_eq!(parse_range("0.1..1:4").unwrap(), vec![0.1, 0.4, 0.7, 1.0]);
    }

    #[test]
    fn the_grid_runs_the_last_axis_fastest_and_keeps_zones_as_plan_takes_them() {
        let axes = [
            Axis {
                knob: Knob::FreqTech,
                values: vec![50.0, 100.0],
            },
            Axis {
                knob: Knob::FreqZone,
                values: vec![20.0, 80.0],
            },
        ];
        let g = grid(&Params::default(), &axes).unwrap();
        let pairs: Vec<(f64, f64)> = g
            .iter()
            .map(|p| (p.freq_hz, p.reorient_freq_hz[0]))
            .collect();
        assert_eq!(
            pairs,
            vec![(50.0, 20.0), (50.0, 80.0), (100.0, 20.0), (100.0, 80.0)]
        );
        let huge = vec![
            Axis {
                knob: Knob::AccPos,
                values: vec![0.5; 1000]
            };
            2
        ];
        assert!(grid(&Params::default(), &huge).is_err());
    }
}
