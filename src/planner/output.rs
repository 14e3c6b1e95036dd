//! What a plan gives: its samples every Ts, what became of each via-point, the resampled
//! points fed to the solver, the zones. Three index spaces, one `Vec` of structs each, so
//! their lengths cannot disagree; [`Plan`] is read through its accessors, in the way
//! ruckig's `Trajectory` is queried.

use super::{Departure, DepartureKind, Metrics, Params, Region};

/// One output sample, every Ts.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Sample {
    pub t_s: f64,
    pub pos_mm: [f64; 3],
    /// Unit quaternion `[w, x, y, z]`, on the hemisphere of the previous sample.
    pub quat: [f64; 4],
    /// |p_k - p_{k-1}| / Ts, m/s (0 at the first sample).
    pub speed_m_s: f64,
    pub region: Region,
    /// Re-orientation zone index, if the sample is in one.
    pub zone: Option<usize>,
    /// Arc length along the samples up to this one, mm.
    pub arc_mm: f64,
    /// |second difference of the position| / Ts^2, m/s^2 (0 at both ends).
    pub accel_m_s2: f64,
    /// Rotation from the previous sample over Ts, deg/s (0 at the first).
    pub angular_velocity_deg_s: f64,
}

/// What the plan says of one via-point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlannedVia {
    pub pos_mm: [f64; 3],
    pub region: Region,
    /// Arc length of the via-point along the planned curve, mm.
    pub arc_mm: f64,
    /// Distance of the via-point from the trajectory, mm.
    pub error_mm: f64,
    /// Curvature at the via-point (1/mm), and the unit vector towards its centre.
    pub curvature_per_mm: f64,
    pub curvature_dir: [f64; 3],
}

/// A point of the reshaped, redistributed sequence fed to the solver.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Resampled {
    /// Arc length, mm.
    pub arc_mm: f64,
    /// Orientation before and after smoothing (figure 3.14).
    pub quat_taught: [f64; 4],
    pub quat: [f64; 4],
}

/// A re-orientation zone with the frequency the plan gave it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ZoneInfo {
    pub first: usize,
    pub last: usize,
    pub freq_hz: f64,
}

/// What [`super::plan`] makes of via-points and [`Params`]: the trajectory sampled every
/// Ts ([`Plan::samples`]: time, position, unit quaternion, speed, region and zone of each),
/// each via-point's nearest sample and error ([`Plan::via`]), the resampled points the
/// geometry was built on, the re-orientation zones, where the tool leaves the process
/// speed ([`Plan::departures`]: ramps, corners, speed changes) and the figures of tables
/// 3.5 and 3.7 ([`Plan::metrics`]). Immutable once made: the window, the reports, the
/// joint path and the exporters all read the same plan; queries by time or arc
/// ([`Plan::sample_at_time`], [`Plan::sample_at_arc`]) find its samples.
#[derive(Clone, Debug)]
pub struct Plan {
    pub(super) params: Params,
    pub(super) samples: Vec<Sample>,
    pub(super) via: Vec<PlannedVia>,
    pub(super) resampled: Vec<Resampled>,
    pub(super) zones: Vec<ZoneInfo>,
    pub(super) end_ramp_s: f64,
    pub(super) departures: Vec<Departure>,
    /// When each process speed starts, s, and the speed, mm/s.
    pub(super) sections: Vec<(f64, f64)>,
    pub(super) metrics: Metrics,
    /// Each sample's distance from the program's geometry, mm ([`super::program`]).
    pub(super) program_deviation_mm: Vec<f32>,
    pub(super) off_program: Vec<super::program::OffProgram>,
}

impl Plan {
    /// The parameters it was planned with.
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// The samples, one every Ts, from rest to rest.
    pub fn samples(&self) -> &[Sample] {
        &self.samples
    }

    /// One entry a via-point of the part, in order.
    pub fn via(&self) -> &[PlannedVia] {
        &self.via
    }

    /// The points fed to the solver, in order.
    pub fn resampled(&self) -> &[Resampled] {
        &self.resampled
    }

    pub fn zones(&self) -> &[ZoneInfo] {
        &self.zones
    }

    /// Duration of the start ramp, and of the stop ramp, s (0 with `raw`).
    pub fn end_ramp_s(&self) -> f64 {
        self.end_ramp_s
    }

    /// Each sample's distance from the program's lines, arcs and spline, mm.
    pub fn program_deviation_mm(&self) -> &[f32] {
        &self.program_deviation_mm
    }

    /// The stretches where the samples pass farther from the program than its tolerance
    /// (or a via-point's larger blend) allows.
    pub fn off_program(&self) -> &[super::program::OffProgram] {
        &self.off_program
    }

    pub fn metrics(&self) -> &Metrics {
        &self.metrics
    }

    /// Where the speed leaves the process speed (the end ramps, corners, speed changes),
    /// in time and arc, with the lowest speed and the time each costs; empty with `raw`.
    pub fn departures(&self) -> &[Departure] {
        &self.departures
    }

    /// The corners slowed for within the tool's acceleration, in path order.
    pub fn corner_slowdowns(&self) -> impl Iterator<Item = &Departure> {
        self.departures
            .iter()
            .filter(|d| d.kind == DepartureKind::Corner)
    }

    /// The process speed asked at time `t_s`, m/s (the one the plan holds away from its
    /// departures and zones); 0 with `raw`.
    pub fn process_speed_m_s(&self, t_s: f64) -> f64 {
        let i = self
            .sections
            .partition_point(|(from, _)| *from <= t_s)
            .saturating_sub(1);
        self.sections.get(i).map_or(0.0, |(_, v)| v / 1000.0)
    }

    /// When each process speed starts, s, and the speed, m/s, in order (one for a part
    /// that sets no speeds of its own; none with `raw`).
    pub fn process_speeds(&self) -> Vec<(f64, f64)> {
        self.sections
            .iter()
            .map(|(t, v)| (*t, v / 1000.0))
            .collect()
    }

    /// Whether the sample at time `t_s` lies in a departure from the process speed: its
    /// speed is its chord's from the sample before, so a departure holds it up to one
    /// sampling time after its end.
    pub fn departs_at(&self, t_s: f64) -> bool {
        let ts = self.params.ts_s;
        self.departures
            .iter()
            .any(|d| t_s >= d.from_s && t_s <= d.to_s + ts)
    }

    /// Records how long planning took (the planner has no clock; its caller times it).
    pub fn set_plan_ms(&mut self, ms: f64) {
        self.metrics.plan_ms = ms;
    }

    /// The sample at (or just before) time `t_s`, clamped to the plan.
    pub fn sample_at_time(&self, t_s: f64) -> usize {
        let k = (t_s / self.params.ts_s).round().max(0.0) as usize;
        k.min(self.samples.len().saturating_sub(1))
    }

    /// The first sample at or after arc length `s_mm`, clamped to the plan.
    pub fn sample_at_arc(&self, s_mm: f64) -> usize {
        self.samples
            .partition_point(|s| s.arc_mm < s_mm)
            .min(self.samples.len().saturating_sub(1))
    }

    /// The via-points (0-based, first and last) around samples `first..=last`: the last
    /// via-point at or before the first sample's arc and the first at or after the last's.
    pub fn via_span(&self, first: usize, last: usize) -> (usize, usize) {
        let n = self.via.len();
        if n == 0 || self.samples.is_empty() {
            return (0, 0);
        }
        let arc = |k: usize| self.samples[k.min(self.samples.len() - 1)].arc_mm;
        let (a, b) = (arc(first), arc(last));
        let before = self
            .via
            .partition_point(|v| v.arc_mm <= a)
            .saturating_sub(1);
        let after = self.via.partition_point(|v| v.arc_mm < b).min(n - 1);
        (before, after.max(before))
    }
}
