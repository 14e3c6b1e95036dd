//! The planner's parameters: one plain struct, each field with its unit, range and default.

use serde::{Deserialize, Serialize};

use super::PlanError;

/// Default `Velocity` (the thesis's Test 1, table 3.4).
pub const DEFAULT_VELOCITY: f64 = 1.2;
/// The process speed of a part that gives none, mm/s (a program read from a file; the
/// thesis's hood keeps its Test 1 cruise).
pub const DEFAULT_PROCESS_SPEED_MM_S: f64 = 100.0;
/// Default FIR frequency on the technological path, Hz (thesis 3.4: F = 100 Hz).
pub const DEFAULT_FREQ_HZ: f64 = 100.0;
/// Default controller sampling time, s (Comau C5G: 2 ms).
pub const DEFAULT_TS_S: f64 = 0.002;
/// Default oversampling of the NURBS for the curvature estimate (listing A.10: `multi = 10`).
pub const DEFAULT_CURVATURE_OVERSAMPLING: usize = 10;
/// Default path tolerance, mm (the thesis's own 5 mm, section 3.4).
pub const DEFAULT_TOLERANCE_MM: f64 = 5.0;

/// Valid range of `velocity`.
pub const VELOCITY_RANGE: (f64, f64) = (1.0, 5.0);
/// Valid range of `acc_pos` and `acc_or`.
pub const ACCURACY_RANGE: (f64, f64) = (0.1, 1.0);
/// Valid range of every filter frequency, Hz.
pub const FREQ_RANGE_HZ: (f64, f64) = (1.0, 250.0);
/// Valid range of the sampling time, s.
pub const TS_RANGE_S: (f64, f64) = (0.0005, 0.02);
/// Valid range of the curvature oversampling factor.
pub const OVERSAMPLING_RANGE: (usize, usize) = (2, 100);
/// Valid range of the abscissa smoothing span, s.
pub const ABSCISSA_SMOOTHING_RANGE_S: (f64, f64) = (0.0, 2.0);
/// Default tool acceleration limit of the start, stop and zone ramps, m/s^2.
pub const DEFAULT_MAX_TOOL_ACCEL_M_S2: f64 = 2.0;
/// Valid range of the tool acceleration limit, m/s^2.
pub const TOOL_ACCEL_RANGE_M_S2: (f64, f64) = (0.05, 50.0);
/// Valid range of `blend_fine_mm`, mm.
pub const BLEND_FINE_RANGE_MM: (f64, f64) = (0.0, 100.0);
/// Valid range of the tolerance, mm.
pub const TOLERANCE_RANGE_MM: (f64, f64) = (0.01, 100.0);
/// Valid range of the process speed, mm/s: from a slow weld (a few mm/s) to the fastest
/// painting strokes an industrial arm's tool runs (a few m/s).
pub const SPEED_RANGE_MM_S: (f64, f64) = (0.1, 5000.0);

/// Everything the user tunes. `Params::default()` is the thesis's Test 1.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Params {
    /// The thesis's `Velocity` (3.28): the path is resampled to `round(n_samp / velocity)`
    /// points, so a higher value is faster. Range 1..5, default 1.2. Without a
    /// [`Params::speed_mm_s`] it sets the cruise speed, d / Ts of (3.28), which follows
    /// the closest pair of via-points; with one it only sets the resampling.
    pub velocity: f64,
    /// The process speed of the technological path, mm/s: the tool runs at it whatever the
    /// via-points' spacing (None: the thesis's (3.28) cruise from `velocity` and `freq_hz`).
    /// A via-point's own speed ([`super::ViaPoints::speeds`]) overrides it from that
    /// via-point on. Range 0.1..5000.
    pub speed_mm_s: Option<f64>,
    /// The thesis's `Acc_pos` (3.3.3): 1 leaves the geometry as given; lower values lower the
    /// NURBS weights where the curvature is high, smoothing the path there. Range 0.1..1.
    pub acc_pos: f64,
    /// The thesis's `Acc_or` (3.3.5): 1 leaves the orientation as given; lower values smooth
    /// the quaternions where their channels bend sharply. Range 0.1..1.
    pub acc_or: f64,
    /// FIR cascade frequency on the technological path, Hz (T = 1/F, N = round(T/Ts), 3.24).
    /// Range 1..250, default 100.
    pub freq_hz: f64,
    /// FIR frequency of each re-orientation zone in path order, Hz. Zones past the end of the
    /// list use its last entry; an empty list means every zone runs at `freq_hz`.
    pub reorient_freq_hz: Vec<f64>,
    /// Controller sampling time, s. Range 0.0005..0.02, default 0.002.
    pub ts_s: f64,
    /// `--raw`: the via-points go straight into the solver, the sequencer and the cascade at
    /// `freq_hz`, without reshaping, redistribution or per-region timing.
    pub raw: bool,
    /// Dense NURBS points per via-point span for the curvature estimate (A.10 `multi`).
    /// Range 2..100, default 10.
    pub curvature_oversampling: usize,
    /// Path tolerance, mm: via-points farther than this from the trajectory are violations.
    /// Range 0.01..100, default 5.
    pub tolerance_mm: f64,
    /// Round the bends the process speed cannot take within the tool's acceleration,
    /// moving the path by at most half the tolerance, before slowing for what is left
    /// (default). Off: the geometry is kept and such bends are only slowed for.
    pub round_corners: bool,
    /// Optional zero-phase low-pass of the arc-length abscissa (the thesis's A.12 `filtfilt`),
    /// as the span of its smoothing kernel, s. 0 turns it off (the default); range 0..2.
    pub abscissa_smoothing_s: f64,
    /// Tool acceleration limit along the path, m/s^2: the start and stop ramps and the
    /// speed changes into and out of re-orientation zones never exceed it. Range 0.05..50,
    /// default 2.
    pub max_tool_accel_m_s2: f64,
    /// A gentler tool acceleration for the start and stop ramps alone, m/s^2: they take
    /// the lower of this and `max_tool_accel_m_s2`. None (the default): the same as the
    /// zones'. Near a singular pose the ramp from rest alone can break an axis's limit
    /// where the zones' ramps do not. Range 0.05..50.
    pub end_ramp_accel_m_s2: Option<f64>,
    /// How far the path may round a `fine` corner (a via-point's `blend_mm` of 0), mm: 0
    /// (the default) passes through the point, slowing for it. Range 0..100.
    pub blend_fine_mm: f64,
}

impl Default for Params {
    fn default() -> Self {
        Self {
            velocity: DEFAULT_VELOCITY,
            speed_mm_s: None,
            acc_pos: 1.0,
            acc_or: 1.0,
            freq_hz: DEFAULT_FREQ_HZ,
            reorient_freq_hz: Vec::new(),
            ts_s: DEFAULT_TS_S,
            raw: false,
            curvature_oversampling: DEFAULT_CURVATURE_OVERSAMPLING,
            tolerance_mm: DEFAULT_TOLERANCE_MM,
            round_corners: true,
            abscissa_smoothing_s: 0.0,
            max_tool_accel_m_s2: DEFAULT_MAX_TOOL_ACCEL_M_S2,
            end_ramp_accel_m_s2: None,
            blend_fine_mm: 0.0,
        }
    }
}

/// A number as a person reads it in a message: up to six significant digits, in
/// scientific notation beyond a million or below 1e-4 (a `--velocity 1e308` was printed
/// with its 309 digits).
pub fn shown(v: f64) -> String {
    if v != 0.0 && v.is_finite() && (v.abs() >= 1e6 || v.abs() < 1e-4) {
        format!("{v:.3e}")
    } else if v.is_finite() {
        let s = format!("{v:.6}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        format!("{v}")
    }
}

fn check_range(field: &'static str, value: f64, (lo, hi): (f64, f64)) -> Result<(), PlanError> {
    if value.is_finite() && value >= lo && value <= hi {
        Ok(())
    } else {
        Err(PlanError::Param {
            field,
            message: format!("{} is outside its valid range {lo}..{hi}", shown(value)),
        })
    }
}

impl Params {
    /// Checks every field against its range; the error names the field and the range.
    pub fn validate(&self) -> Result<(), PlanError> {
        let Params {
            velocity,
            speed_mm_s,
            acc_pos,
            acc_or,
            freq_hz,
            reorient_freq_hz,
            ts_s,
            raw: _,
            curvature_oversampling,
            tolerance_mm,
            round_corners: _,
            abscissa_smoothing_s,
            max_tool_accel_m_s2,
            end_ramp_accel_m_s2,
            blend_fine_mm,
        } = self;
        check_range("blend_fine_mm", *blend_fine_mm, BLEND_FINE_RANGE_MM)?;
        check_range("velocity", *velocity, VELOCITY_RANGE)?;
        if let Some(v) = speed_mm_s {
            check_range("speed_mm_s", *v, SPEED_RANGE_MM_S)?;
        }
        check_range("acc_pos", *acc_pos, ACCURACY_RANGE)?;
        check_range("acc_or", *acc_or, ACCURACY_RANGE)?;
        check_range("freq_hz", *freq_hz, FREQ_RANGE_HZ)?;
        for f in reorient_freq_hz {
            check_range("reorient_freq_hz", *f, FREQ_RANGE_HZ)?;
        }
        check_range("ts_s", *ts_s, TS_RANGE_S)?;
        check_range("tolerance_mm", *tolerance_mm, TOLERANCE_RANGE_MM)?;
        check_range(
            "abscissa_smoothing_s",
            *abscissa_smoothing_s,
            ABSCISSA_SMOOTHING_RANGE_S,
        )?;
        check_range(
            "max_tool_accel_m_s2",
            *max_tool_accel_m_s2,
            TOOL_ACCEL_RANGE_M_S2,
        )?;
        if let Some(a) = end_ramp_accel_m_s2 {
            check_range("end_ramp_accel_m_s2", *a, TOOL_ACCEL_RANGE_M_S2)?;
        }
        let (lo, hi) = OVERSAMPLING_RANGE;
        if !(lo..=hi).contains(curvature_oversampling) {
            return Err(PlanError::Param {
                field: "curvature_oversampling",
                message: format!("{curvature_oversampling} is outside its valid range {lo}..{hi}"),
            });
        }
        for f in std::iter::once(freq_hz).chain(reorient_freq_hz) {
            if samples_per_knot(*f, *ts_s) < 1 {
                return Err(PlanError::Param {
                    field: "freq_hz",
                    message: format!(
                        "{f} Hz with ts {ts_s} s gives N = round(1/(F*Ts)) = 0 samples; \
                         the frequency must be at most {} Hz",
                        1.0 / (2.0 * ts_s)
                    ),
                });
            }
        }
        Ok(())
    }

    /// Tool acceleration of the start and stop ramps, m/s^2: `end_ramp_accel_m_s2` where it
    /// is lower than `max_tool_accel_m_s2`.
    pub fn end_ramp_accel(&self) -> f64 {
        self.end_ramp_accel_m_s2
            .map_or(self.max_tool_accel_m_s2, |a| {
                a.min(self.max_tool_accel_m_s2)
            })
    }

    /// Filter frequency of re-orientation zone `zone` (0-based, in path order), Hz.
    pub fn zone_freq_hz(&self, zone: usize) -> f64 {
        match self.reorient_freq_hz.get(zone) {
            Some(f) => *f,
            None => self
                .reorient_freq_hz
                .last()
                .copied()
                .unwrap_or(self.freq_hz),
        }
    }
}

/// N = round(T / Ts) with T = 1/F (3.24): samples each control point is held.
pub fn samples_per_knot(freq_hz: f64, ts_s: f64) -> usize {
    let n = (1.0 / (freq_hz * ts_s)).round();
    if n.is_finite() && n >= 0.0 {
        n as usize
    } else {
        0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_the_seed_test_1() {
        let p = Params::default();
        p.validate().unwrap();
        assert_eq!(samples_per_knot(p.freq_hz, p.ts_s), 5);
    }

    #[test]
    fn out_of_range_names_field_and_range() {
        let p = Params {
            velocity: 7.0,
            ..Params::default()
        };
        let msg = p.validate().unwrap_err().to_string();
        assert!(msg.contains("velocity") && msg.contains("1..5"), "{msg}");
        let p = Params {
            acc_or: f64::NAN,
            ..Params::default()
        };
        assert!(p.validate().unwrap_err().to_string().contains("acc_or"));
        let p = Params {
            reorient_freq_hz: vec![10.0, 0.5],
            ..Params::default()
        };
        assert!(
            p.validate()
                .unwrap_err()
                .to_string()
                .contains("reorient_freq_hz")
        );
    }

    #[test]
    fn numbers_in_messages_stay_short() {
        let p = Params {
            velocity: 1e308,
            ..Params::default()
        };
        let msg = p.validate().unwrap_err().to_string();
        assert!(
            msg.contains("1.000e308 is outside") && msg.len() < 80,
            "{msg}"
        );
        assert_eq!(shown(1.2), "1.2");
        assert_eq!(shown(-0.0005), "-0.0005");
        assert_eq!(shown(5e-324), "4.941e-324");
        assert_eq!(shown(f64::NAN), "NaN");
    }

    #[test]
    fn the_end_ramps_take_the_lower_acceleration() {
        let mut p = Params::default();
        assert_eq!(p.end_ramp_accel(), 2.0);
        p.end_ramp_accel_m_s2 = Some(0.5);
        assert_eq!(p.end_ramp_accel(), 0.5);
        p.max_tool_accel_m_s2 = 0.25;
        assert_eq!(p.end_ramp_accel(), 0.25);
        p.end_ramp_accel_m_s2 = Some(0.01);
        let msg = p.validate().unwrap_err().to_string();
        assert!(
            msg.contains("end_ramp_accel_m_s2") && msg.contains("0.05..50"),
            "{msg}"
        );
    }

    #[test]
    fn zone_frequencies_extend_the_last_entry() {
        let mut p = Params::default();
        assert_eq!(p.zone_freq_hz(3), 100.0);
        p.reorient_freq_hz = vec![10.0, 20.0];
        assert_eq!(p.zone_freq_hz(0), 10.0);
        assert_eq!(p.zone_freq_hz(5), 20.0);
    }
}
