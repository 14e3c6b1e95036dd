//! The recorded log back: a moni log the controller recorded while replaying a plan,
//! compared with the plan (the thesis's chapter 4 compared the recorded speed with the
//! planned one).
//!
//! The log has the layout of the one pathtune writes ([`crate::io::moni`]). Its
//! checksum is the controller's, whose algorithm is not public: a foreign checksum is
//! reported, never a reason to refuse the file.
//!
//! **Alignment.** The controller starts recording when it likes, so the record times
//! `t_k = k·T` and the plan's `t` differ by an unknown lag τ: record `k` is compared with the
//! plan at `t_k - τ` (τ > 0: the robot is late). The lag minimises the spread of the
//! position differences about their mean,
//!
//! `J(τ) = Σ_k |d_k(τ) - d̄(τ)|²`, `d_k(τ) = r_k - p(t_k - τ)`,
//!
//! so a constant offset (a tool or frame calibrated a little off) does not pull the lag.
//! `p` is the plan's positions interpolated linearly between samples and held at rest
//! before the start and after the end. `J` is searched on a 10 ms grid over every lag at
//! which the log and the plan overlap, with at most [`COARSE_RECORDS`] records, and then
//! refined on up to 4000 records by golden-section search over two grid steps.
//!
//! **Metrics** (over the records that fall within the plan once aligned): the deviation
//! `|d_k(τ)|` (the offset included: it is where the robot was), its mean vector (the
//! offset), and the speed error: the recorded speed, from central differences of the
//! recorded positions, against the plan's speed at the same instant.

use std::path::Path;

use nalgebra::Vector3;

use crate::io::moni::{self, MoniLog};
use crate::planner::Plan;

/// The coarse search uses at most this many records (every k-th).
pub const COARSE_RECORDS: usize = 400;
/// The coarse search's grid step, s.
pub const COARSE_STEP_S: f64 = 0.01;
/// With a lag found before (the window, replanning the same part), the coarse search spans
/// this much on either side of it, s.
pub const NEAR_S: f64 = 1.0;
/// The log must cover at least this share of the plan once aligned.
pub const MIN_COVERAGE: f64 = 0.5;

/// A recorded log as read.
#[derive(Clone, Debug, PartialEq)]
pub struct Recorded {
    pub name: String,
    pub log: MoniLog,
    /// The checksum is not pathtune's: the controller's own (not checked, see module doc).
    pub foreign_checksum: bool,
}

/// Reads a recorded moni log; errors name the file.
pub fn read(path: &Path) -> Result<Recorded, String> {
    let name = path.display().to_string();
    let bytes = crate::io::input_file::read_moni(path, crate::io::input_file::MONI_CAP)
        .map_err(|e| format!("{name}: {e}"))?;
    let log = moni::decode(&bytes).map_err(|e| format!("{name}: {e}"))?;
    Ok(Recorded {
        foreign_checksum: !moni::has_pathtune_checksum(&bytes, &log),
        name,
        log,
    })
}

/// The log against the plan (module doc).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Comparison {
    /// τ: the robot's lag behind the plan, s.
    pub recorded_time_lag_s: f64,
    pub recorded_max_deviation_mm: f64,
    pub recorded_rms_deviation_mm: f64,
    pub recorded_max_speed_error_m_s: f64,
    /// The mean of the position differences, mm.
    pub recorded_offset_mm: [f64; 3],
    /// Records compared (within the plan once aligned).
    pub recorded_samples: usize,
    /// (plan time s, recorded speed m/s) of each record compared: the speed plot's overlay.
    #[serde(skip)]
    pub speed: Vec<[f64; 2]>,
    /// (plan arc length mm, deviation mm) of each record compared.
    #[serde(skip)]
    pub deviation_by_arc: Vec<[f64; 2]>,
    /// The deviation at each plan sample, where the log covers it (the path's colours).
    #[serde(skip)]
    pub sample_deviation_mm: Vec<Option<f64>>,
}

/// Positions on a uniform time grid, interpolated linearly and held at both ends.
struct Track<'a> {
    dt: f64,
    pos: &'a [Vector3<f64>],
}

impl Track<'_> {
    fn at(&self, t: f64) -> Vector3<f64> {
        let last = self.pos.len() - 1;
        let x = (t / self.dt).clamp(0.0, last as f64);
        // x >= 0: truncation is the floor, without a libm call in the hot loop.
        let j = (x as usize).min(last.saturating_sub(1));
        let f = x - j as f64;
        self.pos[j] * (1.0 - f) + self.pos[(j + 1).min(last)] * f
    }

    fn duration(&self) -> f64 {
        (self.pos.len() - 1) as f64 * self.dt
    }
}

/// `J(τ)` of the module doc over every `step`-th record.
fn spread(plan: &Track, rec: &Track, lag: f64, step: usize) -> f64 {
    let (mut sum, mut sq, mut n) = (Vector3::zeros(), 0.0, 0.0);
    for (k, r) in rec.pos.iter().enumerate().step_by(step) {
        let d = r - plan.at(k as f64 * rec.dt - lag);
        sum += d;
        sq += d.norm_squared();
        n += 1.0;
    }
    sq - sum.norm_squared() / n
}

/// The lag minimising `J` (module doc).
fn best_lag(plan: &Track, rec: &Track, near: Option<f64>) -> f64 {
    let step = rec.pos.len().div_ceil(COARSE_RECORDS).max(1);
    let (lo, hi) = match near {
        Some(lag) => (lag - NEAR_S, lag + NEAR_S),
        None => (-plan.duration(), rec.duration()),
    };
    let cells = ((hi - lo) / COARSE_STEP_S).ceil() as usize;
    let coarse = (0..=cells)
        .map(|i| lo + i as f64 * COARSE_STEP_S)
        .map(|lag| (lag, spread(plan, rec, lag, step)))
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map_or(0.0, |(lag, _)| lag);
    // Golden-section search over the two grid cells about the best.
    let golden = (5f64.sqrt() - 1.0) / 2.0;
    let (mut a, mut b) = (coarse - COARSE_STEP_S, coarse + COARSE_STEP_S);
    // Every record up to 4000 of them (every k-th beyond): the lag to a few microseconds.
    let fine = rec.pos.len().div_ceil(4000).max(1);
    let j = |lag| spread(plan, rec, lag, fine);
    let (mut c, mut d) = (b - golden * (b - a), a + golden * (b - a));
    let (mut jc, mut jd) = (j(c), j(d));
    while b - a > 1e-5 {
        if jc < jd {
            (b, d, jd) = (d, c, jc);
            c = b - golden * (b - a);
            jc = j(c);
        } else {
            (a, c, jc) = (c, d, jd);
            d = a + golden * (b - a);
            jd = j(d);
        }
    }
    (a + b) / 2.0
}

/// The longest step between two records a log may have, s.
pub const MAX_RECORD_STEP_S: f64 = 0.1;
/// A log lasts at most this many times the plan (and a minute): the approach and the
/// return of one replay, not a day of production.
pub const MAX_LOG_OVER_PLAN: f64 = 10.0;
/// The fewest records a comparison takes.
pub const MIN_RECORDS: usize = 20;
/// The largest deviation from the plan a log of its part may show, mm: beyond it the
/// log is of another part (743 mm on the hood against another seam's log), or corrupt (a
/// record at 3e38 mm).
pub const MAX_DEVIATION_MM: f64 = 100.0;

/// Compares a recorded log with the plan it replayed (module doc).
pub fn compare(plan: &Plan, log: &MoniLog) -> Result<Comparison, String> {
    compare_near(plan, log, None)
}

/// [`compare`], the lag searched within [`NEAR_S`] of `near` when given: the window
/// compares each new plan of a part with its log, a few milliseconds instead of a
/// search over every lag (hundreds of milliseconds at the hood's length).
pub fn compare_near(plan: &Plan, log: &MoniLog, near: Option<f64>) -> Result<Comparison, String> {
    let rec_dt = f64::from(log.period_ms) * f64::from(log.decimation.max(1)) * 1e-3;
    if log.records.len() < 3 {
        return Err(format!(
            "{} records: a recorded log needs at least 3 to compare",
            log.records.len()
        ));
    }
    let ts = plan.params().ts_s;
    let plan_s = plan.metrics().total_time_s.max(ts);
    // The header's decimation and period are the log's word for its own time: a record
    // every 65 s (period 2 ms, decimation 32767) was searched for minutes and "compared"
    // on one record.
    if !(rec_dt > 0.0 && rec_dt <= MAX_RECORD_STEP_S) {
        return Err(format!(
            "a record every {rec_dt} s (period {} ms x decimation {}): a recorded log has \
             one every {MAX_RECORD_STEP_S} s at most",
            log.period_ms, log.decimation
        ));
    }
    let log_s = log.records.len() as f64 * rec_dt;
    if log_s > MAX_LOG_OVER_PLAN * plan_s + 60.0 {
        return Err(format!(
            "the log lasts {log_s:.0} s, the plan {plan_s:.1} s: is it the log of this part?"
        ));
    }
    let plan_pos: Vec<Vector3<f64>> = plan.samples().iter().map(|s| s.pos_mm.into()).collect();
    let rec_pos: Vec<Vector3<f64>> = log
        .records
        .iter()
        .map(|r| r.xyz_mm.map(f64::from).into())
        .collect();
    let track = Track {
        dt: ts,
        pos: &plan_pos,
    };
    let rec = Track {
        dt: rec_dt,
        pos: &rec_pos,
    };
    let lag = best_lag(&track, &rec, near);
    let mut out = against_the_plan(plan, &track, &rec, lag);
    let covered = out.recorded_samples as f64 * rec_dt / track.duration().max(ts);
    if covered < MIN_COVERAGE || out.recorded_samples < MIN_RECORDS {
        return Err(format!(
            "the log covers {:.0} % of the plan once aligned, {} (at least {:.0} % and {} \
             needed): is it the log of this part?",
            100.0 * covered.min(1.0),
            crate::words::counted(out.recorded_samples, "record"),
            100.0 * MIN_COVERAGE,
            MIN_RECORDS
        ));
    }
    let start_off = (rec.at(lag.max(0.0)) - plan_pos[0]).norm();
    let strays = out.recorded_max_deviation_mm;
    if strays.is_nan() || strays > MAX_DEVIATION_MM {
        return Err(format!(
            "the log does not follow this plan: once aligned it starts {} mm from it and \
             strays {} mm at most, over {:.0} % of the plan (a log of this part strays \
             millimetres; at most {MAX_DEVIATION_MM} mm is compared): is it the log of this \
             part?",
            crate::words::bounded((start_off * 10.0).round() / 10.0),
            crate::words::bounded((out.recorded_max_deviation_mm * 10.0).round() / 10.0),
            100.0 * covered.min(1.0)
        ));
    }
    out.sample_deviation_mm = plan_pos
        .iter()
        .enumerate()
        .map(|(j, p)| {
            let t = j as f64 * ts + lag;
            (t >= 0.0 && t <= rec.duration()).then(|| (rec.at(t) - p).norm())
        })
        .collect();
    Ok(out)
}

/// The figures over the records that fall within the plan at `lag`: deviation, offset,
/// speed error, and the plots' points.
fn against_the_plan(plan: &Plan, track: &Track, rec: &Track, lag: f64) -> Comparison {
    let ts = track.dt;
    let lerp = |t: f64, v: &dyn Fn(usize) -> f64| {
        let n = plan.samples().len();
        let x = (t / ts).clamp(0.0, (n - 1) as f64);
        let j = (x.floor() as usize).min(n - 2);
        v(j) + (v(j + 1) - v(j)) * (x - j as f64)
    };
    let arc = |j: usize| plan.samples()[j].arc_mm;
    let speed = |j: usize| plan.samples()[j].speed_m_s;
    let mut out = Comparison {
        recorded_time_lag_s: lag,
        recorded_max_deviation_mm: 0.0,
        recorded_rms_deviation_mm: 0.0,
        recorded_max_speed_error_m_s: 0.0,
        recorded_offset_mm: [0.0; 3],
        recorded_samples: 0,
        speed: Vec::new(),
        deviation_by_arc: Vec::new(),
        sample_deviation_mm: Vec::new(),
    };
    let (mut sum, mut sq) = (Vector3::zeros(), 0.0);
    let n = rec.pos.len();
    for (k, r) in rec.pos.iter().enumerate() {
        let t = k as f64 * rec.dt - lag;
        if !(0.0..=track.duration()).contains(&t) {
            continue;
        }
        let d = r - track.at(t);
        sum += d;
        sq += d.norm_squared();
        out.recorded_samples += 1;
        out.recorded_max_deviation_mm = out.recorded_max_deviation_mm.max(d.norm());
        out.deviation_by_arc.push([lerp(t, &arc), d.norm()]);
        if k > 0 && k + 1 < n {
            let v = (rec.pos[k + 1] - rec.pos[k - 1]).norm() / (2.0 * rec.dt) * 1e-3;
            let error = (v - lerp(t, &speed)).abs();
            out.recorded_max_speed_error_m_s = out.recorded_max_speed_error_m_s.max(error);
            out.speed.push([t, v]);
        }
    }
    let count = out.recorded_samples.max(1) as f64;
    out.recorded_rms_deviation_mm = (sq / count).sqrt();
    out.recorded_offset_mm = (sum / count).into();
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::export::{ExportOptions, moni_log};

    /// The plan's log, as if recorded `delay_s` late (held at the start meanwhile, linear
    /// interpolation between samples) and `offset_mm` off.
    fn delayed(plan: &Plan, delay_s: f64, offset_mm: [f32; 3]) -> MoniLog {
        let mut log = moni_log(plan, &ExportOptions::default(), Default::default());
        let ts = plan.params().ts_s;
        let n = plan.samples().len();
        let pos = |t: f64| -> [f64; 3] {
            let x = (t / ts).clamp(0.0, (n - 1) as f64);
            let j = (x as usize).min(n - 2);
            let f = x - j as f64;
            let (a, b) = (plan.samples()[j].pos_mm, plan.samples()[j + 1].pos_mm);
            std::array::from_fn(|i| a[i] + (b[i] - a[i]) * f)
        };
        let extra = (delay_s / ts).ceil() as usize + 25;
        let template = log.records[0];
        log.records = (0..n + extra)
            .map(|k| {
                let p = pos(k as f64 * ts - delay_s);
                moni::Record {
                    xyz_mm: std::array::from_fn(|i| p[i] as f32 + offset_mm[i]),
                    ..template
                }
            })
            .collect();
        log
    }

    #[test]
    fn the_lag_and_offset_applied_to_a_log_are_recovered() {
        let part = crate::io::hood::hood().unwrap();
        let plan = crate::planner::plan(&part.via, &Default::default()).unwrap();
        let offset = [0.4f32, -0.3, 0.2];
        let norm = Vector3::new(0.4f64, -0.3, 0.2).norm();
        for delay in [0.0, 0.0731, 1.5, -0.25] {
            let c = compare(&plan, &delayed(&plan, delay, offset)).unwrap();
            assert!(
                (c.recorded_time_lag_s - delay).abs() < 2e-4,
                "delay {delay}: {}",
                c.recorded_time_lag_s
            );
            for (got, applied) in c.recorded_offset_mm.iter().zip(offset) {
                approx::assert_abs_diff_eq!(*got, f64::from(applied), epsilon = 1e-3);
            }
            assert!((c.recorded_rms_deviation_mm - norm).abs() < 2e-3, "{c:?}");
            assert!((c.recorded_max_deviation_mm - norm).abs() < 0.05, "{c:?}");
            assert!(c.recorded_max_speed_error_m_s < 0.01, "{c:?}");
        }
    }

    #[test]
    fn a_log_of_another_part_is_refused() {
        let part = crate::io::hood::hood().unwrap();
        let plan = crate::planner::plan(&part.via, &Default::default()).unwrap();
        let mut log = delayed(&plan, 0.0, [0.0; 3]);
        log.records.truncate(log.records.len() / 4);
        let e = compare(&plan, &log).unwrap_err();
        assert!(e.contains("covers"), "{e}");
    }
}
