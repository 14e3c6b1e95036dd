//! The planner of the thesis's chapter 3, one stage a module, pure: no UI, GPU, files or
//! clocks. One entry point, [`plan`]; the [`Plan`] it returns is queried by everyone else.

// Channel loops `for c in 0..D` mirror the equations' indices; iterator forms obscure them.
#![allow(clippy::needless_range_loop)]

pub mod abscissa_lowpass;
pub mod arc;
pub mod bounds;
pub mod curvature;
pub mod filters;
pub mod fir_cascade;
pub mod halves;
pub mod hemisphere;
pub mod knots;
pub mod metrics;
pub mod nurbs;
pub mod orientation_smoothing;
mod output;
pub mod params;
pub mod path_limits;
pub mod program;
pub mod redistribution;
pub mod reshaping;
mod rounding;
mod sampling;
pub mod solver;
pub mod thinning;
pub mod time_law;
pub mod via_points;

pub use metrics::Metrics;
pub use output::{Plan, PlannedVia, Resampled, Sample, ZoneInfo};
pub use params::{Params, samples_per_knot};
pub use path_limits::PathLimits;
pub use program::{Geometry, Move};
pub use time_law::{Departure, DepartureKind};
pub use via_points::{Region, ViaPoint, ViaPoints, Zone};

use hemisphere::{normalised, same_hemisphere};

/// Most samples a plan may have before per-region timing (memory: about 150 bytes each).
pub const MAX_SAMPLES: usize = 3_000_000;

/// The most samples a knot the base cascade is run at outside `raw` (the thesis's 10 Hz at
/// 2 ms). The cascade of a held sequence is
/// the uniform cubic B-spline of the control points whatever N, so N only sets how densely
/// the base samples that one geometry; a region slower than this is sampled between base
/// samples by the sampling stage's interpolation ([`sampling`]), and its cost stays that of
/// the base.
pub const BASE_SAMPLES_PER_KNOT: usize = 50;

/// Why a plan could not be made. Via-point indices are 0-based; messages count from 1.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlanError {
    #[error("parameter {field}: {message}")]
    Param {
        field: &'static str,
        message: String,
    },
    #[error("too few via-points: {got}, the planner needs at least {need}")]
    TooFewPoints { got: usize, need: usize },
    #[error("via-point {}: {message}", index + 1)]
    ViaPoint { index: usize, message: String },
    /// About the segment from via-point `index` to the next.
    #[error("via-points {}-{}: {message}", index + 1, index + 2)]
    Segment { index: usize, message: String },
    #[error(
        "the plan would need {resampled} resampled points (more than {max}): the via-points \
         are too close together for their length; raise velocity or thin the points"
    )]
    TooManySamples { resampled: usize, max: usize },
    #[error(
        "the plan would last {:.1} minutes ({samples} samples at Ts = {ts_s} s, more than the \
         {max} a plan may have): raise the frequency or Velocity, or thin the via-points",
        *samples as f64 * ts_s / 60.0
    )]
    TooLong {
        samples: usize,
        max: usize,
        ts_s: f64,
    },
    #[error("the plan produced a non-finite value at sample {sample}")]
    NotFinite { sample: usize },
}

/// Runs every stage: pre-pass, reshaping, redistribution, orientation smoothing, solver,
/// sequencer, cascade, time law, metrics. `--raw` skips the pre-elaboration and the time law.
pub fn plan(via: &ViaPoints, params: &Params) -> Result<Plan, PlanError> {
    plan_limited(via, params, None)
}

/// [`plan`] with limits along the path that a model outside the planner sets (the robot's
/// joints, [`path_limits`]): the time law holds them as it holds the bends, on the same
/// geometry (the corners are rounded for the speed the path asks, not for the limits).
pub fn plan_limited(
    via: &ViaPoints,
    params: &Params,
    limits: Option<&PathLimits>,
) -> Result<Plan, PlanError> {
    if let Some(l) = limits {
        l.validate()?;
    }
    let (input, pre, mut lawful) = up_to_the_law(via, params, limits)?;
    let (mut samples, max_quat_norm_error) = sampling::samples(
        &sampling::Base {
            values: &lawful.base,
            arc: &lawful.arc,
            index: lawful.index.as_deref(),
            zone: &lawful.base_zone,
        },
        lawful.timing.as_ref(),
        params.ts_s,
    )?;
    // The base is not read again: freed here, its memory takes the stages' after (a
    // one-shot plan pays the first touch of every page it uses).
    let (end_ramp_s, departures, sections) = match lawful.timing.take() {
        Some(t) => (t.end_ramp_s, t.departures, t.sections),
        None => (0.0, Vec::new(), Vec::new()),
    };
    drop(lawful);
    let ts = params.ts_s;
    if params.abscissa_smoothing_s > 0.0 && !params.raw {
        let arc = metrics::arc_of(&samples, ts);
        samples = abscissa_lowpass::smooth(&samples, &arc, params.abscissa_smoothing_s, ts);
    }
    let derived = metrics::derive(&mut samples, ts, &input.pos, &pre.via_arc_mm);
    let mut metrics = metrics::compute(
        &samples,
        &derived,
        &metrics::Context {
            ts,
            via_regions: &input.regions,
            tolerance_mm: params.tolerance_mm,
            via_blends: &program::blend_allowances(&input.blends, params.blend_fine_mm),
            max_quat_norm_error,
            n_samp: input.n_samp,
            resampled_points: pre.points.len(),
        },
    );
    let (program_deviation_mm, off_program) = against_program(&samples, &pre, &input, params);
    metrics.max_program_deviation_mm = program_deviation_mm
        .iter()
        .fold(0.0_f64, |m, d| m.max(f64::from(*d)));
    metrics.samples_off_program = off_program.iter().map(|o| o.last + 1 - o.first).sum();
    metrics.process_speed_m_s = sections.first().map_or(0.0, |(_, v)| v / 1000.0);
    let corners = departures
        .iter()
        .filter(|d| d.kind == DepartureKind::Corner);
    metrics.corner_slowdown_count = corners.clone().count();
    metrics.corner_time_lost_s = corners.fold(0.0, |t, d| t + d.lost_s);
    let via = (0..input.pos.len())
        .map(|i| PlannedVia {
            pos_mm: input.pos[i],
            region: input.regions[i],
            arc_mm: pre.via_arc_mm[i],
            error_mm: derived.via_error_mm[i],
            curvature_per_mm: pre.curvature[i].0,
            curvature_dir: pre.curvature[i].1,
        })
        .collect();
    let resampled = (0..pre.arc_mm.len())
        .map(|k| Resampled {
            arc_mm: pre.arc_mm[k],
            quat_taught: pre.quat_taught[k],
            quat: pre.quat[k],
        })
        .collect();
    Ok(Plan {
        params: params.clone(),
        samples,
        via,
        resampled,
        zones: input.zones,
        end_ramp_s,
        departures,
        sections,
        metrics,
        program_deviation_mm,
        off_program,
    })
}

/// Each sample's distance from the program ([`program::deviations`], as `f32`: 4 bytes a
/// sample) and the stretches beyond what the program allows ([`program::off_program`]).
fn against_program(
    samples: &[Sample],
    pre: &PreElaborated,
    input: &Input,
    params: &Params,
) -> (Vec<f32>, Vec<program::OffProgram>) {
    let line_arc = arc::polygonal_arc(&pre.program);
    let (line_mm, path_mm) = (
        line_arc.last().copied().unwrap_or(0.0),
        samples.last().map_or(0.0, |s| s.arc_mm),
    );
    let scale = if path_mm > 0.0 {
        line_mm / path_mm
    } else {
        0.0
    };
    let points = samples.iter().map(|s| (s.pos_mm, s.arc_mm * scale));
    let dev: Vec<f32> = program::deviations(points, &pre.program, &line_arc)
        .map(|d| d as f32)
        .collect();
    let via_arc = pre.via_arc_on(samples.last().map_or(0.0, |s| s.arc_mm));
    let blends = program::blend_allowances(&input.blends, params.blend_fine_mm);
    let allow = program::allowance(
        samples.iter().map(|s| s.arc_mm),
        &via_arc,
        &blends,
        params.tolerance_mm,
    );
    let off = program::off_program(&dev, allow);
    (dev, off)
}

/// The plan's total time, s, as `plan(via, params)?.metrics.total_time_s`, from the time
/// law alone: no output samples, no metrics (a search that compares cycle times). With
/// `raw` or the abscissa low-pass, which re-time the samples, the whole plan.
pub fn duration_s(via: &ViaPoints, params: &Params) -> Result<f64, PlanError> {
    if params.raw || params.abscissa_smoothing_s > 0.0 {
        return Ok(plan(via, params)?.metrics.total_time_s);
    }
    let (_, _, lawful) = up_to_the_law(via, params, None)?;
    let n = lawful.timing.map_or(lawful.base.len(), |t| t.s_mm.len());
    Ok(n.saturating_sub(1) as f64 * params.ts_s)
}

/// Every stage up to the time law: the parameters and the part's cost checked
/// ([`bounds::check`]) before any of them, then the pre-elaboration, the zones, the
/// filtered base and the time law along it.
fn up_to_the_law(
    via: &ViaPoints,
    params: &Params,
    limits: Option<&PathLimits>,
) -> Result<(Input, PreElaborated, Lawful), PlanError> {
    params.validate()?;
    let input = Input::of(via, params);
    bounds::check(&input.pos, (!params.raw).then_some(params.velocity))?;
    let pre = pre_elaborate(&input, params)?;
    let point_zone = zone_of_points(&pre.u, &input.zones);
    let lawful = base_and_law(&pre, &point_zone, &input, (params, limits))?;
    Ok((input, pre, lawful))
}

/// The via-points as the stages read them: positions, quaternions on one hemisphere
/// (2.5.4), regions, zones with their frequencies, polygonal arc (A.2) and n_samp (A.3).
struct Input {
    pos: Vec<[f64; 3]>,
    /// The process speed set from each via-point on, mm/s (empty: none set).
    speeds: Vec<Option<f64>>,
    quats: Vec<[f64; 4]>,
    regions: Vec<Region>,
    zones: Vec<ZoneInfo>,
    poly_arc: Vec<f64>,
    n_samp: usize,
    /// The program's lines and arcs between the via-points ([`program`]).
    geometry: Geometry,
    /// The blend at each via-point, mm (empty: none given).
    blends: Vec<Option<f64>>,
}

impl Input {
    fn of(via: &ViaPoints, params: &Params) -> Self {
        let pts = via.points();
        let pos: Vec<[f64; 3]> = pts.iter().map(|p| p.pos_mm).collect();
        let zones = via
            .zones()
            .iter()
            .enumerate()
            .map(|(z, Zone { first, last })| ZoneInfo {
                first: *first,
                last: *last,
                freq_hz: if params.raw {
                    params.freq_hz
                } else {
                    params.zone_freq_hz(z)
                },
            })
            .collect();
        let poly_arc = arc::polygonal_arc(&pos);
        Self {
            quats: same_hemisphere(&pts.iter().map(|p| p.quat).collect::<Vec<_>>()),
            regions: pts.iter().map(|p| p.region).collect(),
            n_samp: redistribution::n_samp(&poly_arc),
            poly_arc,
            pos,
            speeds: via.speeds().to_vec(),
            zones,
            geometry: via.geometry(),
            blends: via.blends().to_vec(),
        }
    }
}

/// The points fed to the solver, with their curve parameter u and what led to them.
struct PreElaborated {
    points: Vec<[f64; 3]>,
    quat: Vec<[f64; 4]>,
    quat_taught: Vec<[f64; 4]>,
    /// Arc length of each point along the curve, mm.
    arc_mm: Vec<f64>,
    /// Curve parameter of each point (u = i at via-point i).
    u: Vec<f64>,
    via_arc_mm: Vec<f64>,
    /// Curvature at each via-point (1/mm) and the unit vector towards its centre.
    curvature: Vec<(f64, [f64; 3])>,
    /// The spacing (3.28) gives the thesis's cruise speed: the curve's length over
    /// round(n_samp / Velocity) points, mm (the points themselves may be denser,
    /// [`MAX_RESAMPLED_SPACING_MM`]).
    cruise_spacing_mm: f64,
    /// The program's geometry as a dense polyline ([`redistribution::dense_polyline`] of
    /// its lines, arcs and unit-weight spline): what the deviation is measured against.
    program: Vec<[f64; 3]>,
}

impl PreElaborated {
    /// Each via-point's arc scaled to a path of `length_mm` (the base's or the samples':
    /// the cascade shortens the curve by a few parts in a thousand).
    fn via_arc_on(&self, length_mm: f64) -> Vec<f64> {
        let curve = self.arc_mm.last().copied().unwrap_or(0.0);
        let scale = if curve > 0.0 { length_mm / curve } else { 0.0 };
        self.via_arc_mm.iter().map(|a| a * scale).collect()
    }
}

/// The widest spacing of the resampled points, mm, unless that would need more than
/// [`DENSE_RESAMPLED_CAP`] points. round(n_samp / Velocity) points (3.28) follow the
/// closest pair of via-points: on a part whose via-points are all far apart (a raster 60 mm
/// apart) they are fewer than the via-points, and the solver's spline through them cuts
/// the corners by centimetres. The thesis's cruise speed keeps its own count (3.28).
pub const MAX_RESAMPLED_SPACING_MM: f64 = 2.0;

/// The most points [`MAX_RESAMPLED_SPACING_MM`] may ask for (a 200 m path at 2 mm).
pub const DENSE_RESAMPLED_CAP: usize = 100_000;

/// Reshaping (Acc_pos), redistribution (Velocity) and orientation smoothing (Acc_or); with
/// `raw`, the via-points themselves.
fn pre_elaborate(input: &Input, params: &Params) -> Result<PreElaborated, PlanError> {
    let Input {
        pos,
        quats,
        poly_arc,
        n_samp,
        ..
    } = input;
    if params.raw {
        return Ok(PreElaborated {
            points: pos.clone(),
            quat: quats.clone(),
            quat_taught: quats.clone(),
            arc_mm: poly_arc.clone(),
            u: (0..pos.len()).map(|i| i as f64).collect(),
            via_arc_mm: poly_arc.clone(),
            // The raw path is the solver's spline through the via-points: the curvature the
            // window shows is the circle through each via-point and its neighbours.
            curvature: (0..pos.len())
                .map(|i| match (i.checked_sub(1), pos.get(i + 1)) {
                    (Some(a), Some(c)) => curvature::circumcircle(pos[a], pos[i], *c),
                    _ => (0.0, [0.0; 3]),
                })
                .collect(),
            cruise_spacing_mm: 0.0,
            program: pos.clone(),
        });
    }
    let shaped = reshaping::reshape_on(
        pos,
        &input.geometry,
        params.acc_pos,
        params.curvature_oversampling,
    );
    let count = (*n_samp as f64 / params.velocity).round() as usize;
    let length = poly_arc[poly_arc.len() - 1];
    let dense = ((length / MAX_RESAMPLED_SPACING_MM).ceil() as usize + 1).min(DENSE_RESAMPLED_CAP);
    let r = redistribution::resample(
        &shaped.curve(),
        &shaped.knots,
        &input.geometry,
        count.max(dense),
    )?;
    let weights = shaped.unit_weights();
    let program_curve = nurbs::Nurbs::new(&shaped.ctrl, &weights);
    let program: Vec<[f64; 3]> =
        redistribution::dense_polyline(&program_curve, &shaped.knots, &input.geometry)
            .0
            .into_iter()
            .map(|(p, _)| p)
            .collect();
    let arc_mm = r.arc_mm;
    let knot_quats = shaped.knots.quaternions(quats);
    let orient = orientation_smoothing::smooth(
        quats,
        &knot_quats,
        poly_arc,
        &r.via_arc_mm,
        &r.u_knot,
        &arc_mm,
        params.acc_or,
    );
    Ok(PreElaborated {
        points: r.points,
        quat: orient.smoothed,
        quat_taught: orient.taught,
        arc_mm,
        u: r.u,
        via_arc_mm: r.via_arc_mm,
        curvature: shaped
            .curvature_per_mm
            .iter()
            .copied()
            .zip(shaped.curvature_dir.iter().copied())
            .collect(),
        cruise_spacing_mm: r.length_mm / (count.max(2) - 1) as f64,
        program,
    })
}

/// Zone of each resampled point: inside [first, last] of a zone in curve parameter. u grows
/// along the points and the zones are in path order, so one pointer walks both.
fn zone_of_points(u: &[f64], zones: &[ZoneInfo]) -> Vec<Option<usize>> {
    let mut zi = 0;
    u.iter()
        .map(|u| {
            while zi < zones.len() && *u > zones[zi].last as f64 {
                zi += 1;
            }
            zones.get(zi).filter(|z| *u >= z.first as f64).map(|_| zi)
        })
        .collect()
}

/// The filtered geometry and the time law along it (module doc of [`time_law`]).
struct Lawful {
    /// The cascade's output at `n_base` samples a knot: the base geometry, thinned away from
    /// slow zones ([`thinning`]).
    base: Vec<[f64; 7]>,
    /// Where the base was thinned, the cascade's sample index of each base sample.
    index: Option<Vec<f64>>,
    /// Arc along the base, mm.
    arc: Vec<f64>,
    /// Zone of each base sample.
    base_zone: Vec<Option<usize>>,
    /// None with `raw`: the base is the trajectory itself.
    timing: Option<time_law::Timing>,
}

/// Solver (3.23), sequencer (3.17) and cascade (3.16) on all seven channels at once: the
/// base geometry at the slowest frequency of the plan (capped at [`BASE_SAMPLES_PER_KNOT`]
/// samples a knot unless `raw`), its zones widened to the turn, and the time law along it.
fn base_and_law(
    pre: &PreElaborated,
    point_zone: &[Option<usize>],
    input: &Input,
    (params, limits): (&Params, Option<&PathLimits>),
) -> Result<Lawful, PlanError> {
    let ctrl = solver::control_points(&with_orientation(pre));
    let (n_base, n_tech) = base_samples_per_knot(&input.zones, params);
    let zone_knots: Vec<bool> = point_zone.iter().map(Option::is_some).collect();
    let at = |n_base: usize, dense: &[bool]| {
        cascade(
            &ctrl,
            (n_base, n_tech),
            dense,
            point_zone,
            params.raw,
            params.ts_s,
        )
    };
    let (base, base_zone, index) = at(n_base, &zone_knots)?;
    if params.raw {
        return Ok(Lawful {
            base,
            index,
            arc: Vec::new(),
            base_zone,
            timing: None,
        });
    }
    let spacing = pre.arc_mm.get(1).copied().unwrap_or(0.0);
    let Based {
        mut base,
        mut base_zone,
        index,
        mut arc,
        curvature,
        n_base,
    } = denser_where_bent(
        Based::of((base, base_zone, index), n_base),
        |n, bends| {
            let dense: Vec<bool> = zone_knots
                .iter()
                .zip(bends)
                .map(|(z, b)| *z || *b)
                .collect();
            at(n, &dense)
        },
        (n_tech, spacing, zone_knots.len()),
    )?;
    widen_zones_to_the_turn(&base, &arc, &mut base_zone, TURN_TAIL_KNOTS * n_base);
    let timing = timing_along(
        (&mut base, &mut arc, curvature),
        &base_zone,
        pre,
        input,
        (params, limits),
    )?;
    Ok(Lawful {
        base,
        index,
        arc,
        base_zone,
        timing: Some(timing),
    })
}

/// The pre-elaborated points with their quaternions, one 7-vector a point: what the
/// interpolation solver (3.22)-(3.23) takes.
fn with_orientation(pre: &PreElaborated) -> Vec<[f64; 7]> {
    pre.points
        .iter()
        .zip(&pre.quat)
        .map(|(p, q)| [p[0], p[1], p[2], q[0], q[1], q[2], q[3]])
        .collect()
}

/// The base's samples a knot and the technological path's, N = 1 / (F Ts): the slowest
/// zone's N, at most [`BASE_SAMPLES_PER_KNOT`] unless the plan is raw.
fn base_samples_per_knot(zones: &[ZoneInfo], params: &Params) -> (usize, usize) {
    let n_tech = samples_per_knot(params.freq_hz, params.ts_s);
    let n_slowest = zones
        .iter()
        .map(|z| samples_per_knot(z.freq_hz, params.ts_s))
        .fold(n_tech, usize::max);
    let n_base = if params.raw {
        n_slowest
    } else {
        n_slowest.min(BASE_SAMPLES_PER_KNOT)
    };
    (n_base, n_tech)
}

/// A base with its arc and curvature per segment, at `n_base` samples a knot.
struct Based {
    base: Vec<[f64; 7]>,
    base_zone: Vec<Option<usize>>,
    index: Option<Vec<f64>>,
    arc: Vec<f64>,
    curvature: Vec<f64>,
    n_base: usize,
}

impl Based {
    fn of((base, base_zone, index): Cascaded, n_base: usize) -> Self {
        let arc = arc_of_base(&base);
        let curvature = sampling::segment_curvature(&base, &arc);
        Self {
            base,
            base_zone,
            index,
            arc,
            curvature,
            n_base,
        }
    }
}

/// `based`, or the base made again by `remake(n, bent_knots)` at `n` samples a knot, denser
/// on the knots where it bends hard ([`bends`]); `(n_tech, spacing, knots)`: the
/// technological path's samples a knot, the via-points' first spacing and the knots.
fn denser_where_bent(
    based: Based,
    remake: impl Fn(usize, &[bool]) -> Result<Cascaded, PlanError>,
    (n_tech, spacing, knots): (usize, f64, usize),
) -> Result<Based, PlanError> {
    let bent = bends(
        &based.curvature,
        (based.n_base, n_tech),
        (spacing, knots),
        based.index.as_deref(),
    );
    match bent {
        Some((n_dense, bend_knots)) => Ok(Based::of(remake(n_dense, &bend_knots)?, n_dense)),
        None => Ok(based),
    }
}

/// The base of the control points `ctrl`: the cascade at `n.0` samples a knot (`n.1` on
/// the technological path), thinned away from the knots `dense` marks ([`thinning`]), with
/// each sample's zone and, where thinned, its cascade index.
type Cascaded = (Vec<[f64; 7]>, Vec<Option<usize>>, Option<Vec<f64>>);

fn cascade(
    ctrl: &[[f64; 7]],
    (n_base, n_tech): (usize, usize),
    dense: &[bool],
    point_zone: &[Option<usize>],
    raw: bool,
    ts: f64,
) -> Result<Cascaded, PlanError> {
    let expected = (ctrl.len() + 3) * n_base;
    if expected > MAX_SAMPLES {
        return Err(PlanError::TooLong {
            samples: expected,
            max: MAX_SAMPLES,
            ts_s: ts,
        });
    }
    // The sequencer's hold (3.17) feeds the cascade directly. Its first N - 1 samples
    // repeat the first point at rest; one of them is kept.
    // Away from slow zones only the samples the later stages read ([`thinning`]).
    let skip = n_base - 1;
    let len = fir_cascade::output_len(ctrl.len(), n_base, skip);
    let keep = (!raw)
        .then(|| thinning::kept(len, dense, n_base, n_tech))
        .flatten();
    Ok(match keep {
        None => (
            fir_cascade::held_cascade_from(ctrl, n_base, skip),
            zone_of_base(len, n_base, point_zone),
            None,
        ),
        Some(keep) => (
            fir_cascade::held_cascade_at(ctrl, n_base, skip, &keep),
            zone_of_base_at(keep.iter().copied(), n_base, point_zone),
            Some(keep.iter().map(|&j| j as f64).collect()),
        ),
    })
}

/// Arc along the base's positions, mm.
fn arc_of_base(base: &[[f64; 7]]) -> Vec<f64> {
    arc::polygonal_arc_of(base.iter().map(|v| [v[0], v[1], v[2]]))
}

/// The time law along the base ([`time_law`]): its process speed section by section, its
/// zones at their filters' speeds, its bends' curvature, the tool's accelerations. Bends
/// the process speed cannot take within the tool's acceleration are first rounded within
/// the tolerance ([`rounding`]), which moves the base (and its arc `arc`).
fn timing_along(
    (base, arc, mut curvature): (&mut [[f64; 7]], &mut Vec<f64>, Vec<f64>),
    base_zone: &[Option<usize>],
    pre: &PreElaborated,
    input: &Input,
    (params, limits): (&Params, Option<&PathLimits>),
) -> Result<time_law::Timing, PlanError> {
    let (sections, zones) = law_parts(arc, base_zone, pre, input, params);
    let a_max = params.max_tool_accel_m_s2 * 1000.0;
    // Only a bend too tight for the fastest speed asked can be a corner to round.
    let top = sections
        .iter()
        .map(|x| x.speed_mm_s)
        .chain(zones.iter().map(|z| z.speed_mm_s))
        .fold(0.0, f64::max);
    let tightest = curvature.iter().copied().fold(0.0, f64::max);
    if params.round_corners && time_law::bend_bound(tightest, a_max) < top {
        let (asked, allowed) =
            time_law::asked_and_allowed(&law(params, arc, &sections, &zones, &curvature));
        let bends: Vec<bool> = (0..allowed.len())
            .map(|j| j + 1 < asked.len() && allowed[j] < asked[j].max(asked[j + 1]))
            .collect();
        let shift = round_shifts(base, arc, (pre, input), params);
        let judge = rounding::Judge {
            accel: 0.5 * a_max,
            curvature: &sampling::segment_curvature,
            allowed: &|k| time_law::bend_bound(k, a_max),
            asked: &asked,
        };
        if rounding::round(base, arc, &bends, &shift, &judge) {
            *arc = arc_of_base(base);
            curvature = sampling::segment_curvature(base, arc);
        }
    }
    stop_at_folds(&mut curvature, &folds(base), a_max, params.ts_s);
    let (sections, zones) = law_parts(arc, base_zone, pre, input, params);
    let on_segments = limits.map(|l| l.on_segments(arc));
    let law = time_law::Law {
        limits: on_segments.as_ref(),
        ..law(params, arc, &sections, &zones, &curvature)
    };
    time_law::solve(&law).map_err(|samples| PlanError::TooLong {
        samples,
        max: MAX_SAMPLES,
        ts_s: params.ts_s,
    })
}

/// How far the rounding may move each base segment (sample j to j + 1), mm: the blend of
/// the via-point nearest it in arc ([`ViaPoints::blends`]; `fine`, 0, by
/// [`Params::blend_fine_mm`]), else [`rounding::ROUNDING_SHARE_OF_TOLERANCE`] of the
/// tolerance; nothing within that shift of a reversal ([`folds`]), which is a stop.
fn round_shifts(
    base: &[[f64; 7]],
    arc: &[f64],
    (pre, input): (&PreElaborated, &Input),
    params: &Params,
) -> Vec<f64> {
    let default = rounding::ROUNDING_SHARE_OF_TOLERANCE * params.tolerance_mm;
    let mid: Vec<f64> = arc.windows(2).map(|w| 0.5 * (w[0] + w[1])).collect();
    let mut shifts = vec![default; mid.len()];
    if !input.blends.is_empty() {
        let via_arc = pre.via_arc_on(arc[arc.len() - 1]);
        for (shift, (near, _)) in shifts
            .iter_mut()
            .zip(program::nearest_via(mid.iter().copied(), &via_arc))
        {
            *shift = match input.blends.get(near).copied().flatten() {
                None => default,
                Some(b) if b > 0.0 => b,
                Some(_) => params.blend_fine_mm,
            };
        }
    }
    for f in folds(base) {
        let reach = 2.0 * shifts[f];
        let from = arc.partition_point(|a| *a < arc[f] - reach);
        let to = arc.partition_point(|a| *a <= arc[f + 1] + reach);
        for s in &mut shifts[from.min(mid.len())..to.min(mid.len())] {
            *s = 0.0;
        }
    }
    shifts
}

/// A base segment that turns from the one before it by more than this (its cosine) turns
/// back on itself: a reversal, an out-and-back seam's end, which the circle through three
/// samples sees as straight (they lie on one line).
pub const FOLD_COS: f64 = -0.5;

/// The base segments (sample j to j + 1) where the path turns back on itself ([`FOLD_COS`]
/// against the last segment of non-zero length before it).
fn folds(base: &[[f64; 7]]) -> Vec<usize> {
    let mut out = Vec::new();
    let mut before: Option<[f64; 3]> = None;
    for (j, w) in base.windows(2).enumerate() {
        let d: [f64; 3] = std::array::from_fn(|c| w[1][c] - w[0][c]);
        let len = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        if len <= 1e-12 {
            continue;
        }
        if let Some(b) = before
            && (b[0] * d[0] + b[1] * d[1] + b[2] * d[2]) < FOLD_COS * len
        {
            out.push(j);
        }
        before = Some(d.map(|x| x / len));
    }
    out
}

/// A reversal is a stop: the segments of `folds`, the one before each, and the cusp around
/// them take one curvature, kappa_stop = a_max / v_stop^2 with v_stop = a_max Ts / 4, whose
/// bend speed ([`time_law::bend_bound`]) is below v_stop. The cusp is the run of segments
/// on either side whose own curvature passes kappa_stop (a spline turning back bends
/// without bound over a fraction of a millimetre): it is held at kappa_stop, not above, so
/// the tool crawls through it at v_stop instead of the 0.1 mm/s floor, and turns back
/// within the tool's acceleration `a_max` (mm/s^2): at v_stop it moves a_max Ts^2 / 4 a
/// sample of `ts` s, so reversing within one sample changes its velocity by a_max Ts / 2.
fn stop_at_folds(curvature: &mut [f64], folds: &[usize], a_max: f64, ts: f64) {
    let v = 0.25 * a_max * ts;
    let kappa = a_max / (v * v);
    let n = curvature.len();
    for &j in folds {
        let mut lo = j.saturating_sub(1);
        while lo > 0 && curvature[lo - 1] > kappa {
            lo -= 1;
        }
        let mut hi = j.min(n.saturating_sub(1));
        while hi + 1 < n && curvature[hi + 1] > kappa {
            hi += 1;
        }
        for c in &mut curvature[lo..=hi.min(n - 1)] {
            *c = kappa;
        }
    }
}

/// The law of `params` along `arc`, with its sections, zones and curvature.
fn law<'a>(
    params: &Params,
    arc: &'a [f64],
    sections: &'a [time_law::Section],
    zones: &'a [time_law::ZoneSpan],
    curvature: &'a [f64],
) -> time_law::Law<'a> {
    let ts = params.ts_s;
    let n_tech = samples_per_knot(params.freq_hz, ts);
    time_law::Law {
        max_samples: MAX_SAMPLES,
        arc_mm: arc,
        sections,
        zones,
        curvature_per_mm: curvature,
        limits: None,
        max_accel_mm_s2: params.max_tool_accel_m_s2 * 1000.0,
        end_accel_mm_s2: params.end_ramp_accel() * 1000.0,
        min_end_ramp_s: (fir_cascade::DEGREE * n_tech) as f64 * ts,
        min_ramp_s: n_tech as f64 * ts,
        ts_s: ts,
    }
}

/// The process speed's sections and the zones' spans and speeds along `arc`.
fn law_parts(
    arc: &[f64],
    base_zone: &[Option<usize>],
    pre: &PreElaborated,
    input: &Input,
    params: &Params,
) -> (Vec<time_law::Section>, Vec<time_law::ZoneSpan>) {
    let ts = params.ts_s;
    let zones = &input.zones;
    let n_tech = samples_per_knot(params.freq_hz, ts);
    let sections = sections(pre, input, params, arc[arc.len() - 1]);
    let spans = zone_spans(arc, base_zone, zones.len());
    let zone_speeds: Vec<f64> = zones
        .iter()
        .zip(&spans)
        .map(|(z, span)| {
            let entry = span.map_or(0.0, |(from, _)| from);
            let at = sections
                .partition_point(|x| x.from_mm <= entry)
                .saturating_sub(1);
            let n_zone = samples_per_knot(z.freq_hz, ts);
            sections[at].speed_mm_s * n_tech as f64 / n_zone as f64
        })
        .collect();
    let spacing = pre.arc_mm.get(1).copied().unwrap_or(0.0);
    let zone_spans = law_zones(
        &spans,
        &zone_speeds,
        n_tech as f64 * ts,
        TURN_HOLD_KNOTS as f64 * spacing,
        arc[arc.len() - 1],
    );
    (sections, zone_spans)
}

/// The process speed along the base (of length `length_mm`): the speed asked
/// ([`Params::speed_mm_s`]) or the thesis's cruise, d / Ts of (3.28) with d the spacing of
/// round(n_samp / Velocity) points over N_tech samples; then each via-point's own speed
/// from its arc on (the curve's arc scaled to the base's, which the cascade shortens by a
/// few parts in a thousand).
fn sections(
    pre: &PreElaborated,
    input: &Input,
    params: &Params,
    length_mm: f64,
) -> Vec<time_law::Section> {
    let n_tech = samples_per_knot(params.freq_hz, params.ts_s);
    let first = params
        .speed_mm_s
        .unwrap_or(pre.cruise_spacing_mm / (n_tech as f64 * params.ts_s));
    let mut out = vec![time_law::Section {
        from_mm: 0.0,
        speed_mm_s: first,
    }];
    let via_arc = pre.via_arc_on(length_mm);
    for (i, v) in input.speeds.iter().enumerate() {
        let Some(v) = v else { continue };
        let from_mm = via_arc[i].clamp(0.0, length_mm);
        match out.last_mut() {
            Some(last) if last.from_mm >= from_mm => last.speed_mm_s = *v,
            Some(last) if last.speed_mm_s == *v => {}
            _ => out.push(time_law::Section {
                from_mm,
                speed_mm_s: *v,
            }),
        }
    }
    out
}

/// The base's turn per sample at most, rad: the cubic in arc length through the base's
/// samples ([`sampling`]) is off unit speed by about (kappa h)^2 / 24, so the speed between
/// two output samples by (0.35)^2 / 24, half a per cent, at this turn a sample.
pub const BEND_STEP_RAD: f64 = 0.35;

/// Whether the base's bends want it denser, and how: the samples a knot the tightest
/// wants ([`BEND_STEP_RAD`] a sample at most: kappa times the knots' spacing `spacing` over
/// the step) and which of the `knots` want more than `n.1` (the technological density a
/// thinned base keeps); None where the base at `n.0` samples a knot is dense enough. A
/// hatch's step-over of half a millimetre turns 90 degrees within a knot, and at 5 samples
/// a knot the speed was 1.3 % off. `index`: the cascade index of each base sample, where
/// thinned.
fn bends(
    curvature: &[f64],
    (n_base, n_tech): (usize, usize),
    (spacing, knots): (f64, usize),
    index: Option<&[f64]>,
) -> Option<(usize, Vec<bool>)> {
    let want = |k: f64| (k * spacing / BEND_STEP_RAD).ceil();
    let most = curvature.iter().copied().fold(0.0, f64::max);
    let most = want(most);
    if !(most.is_finite() && most > n_base as f64) {
        return None;
    }
    // No denser than a whole cascade at it can hold.
    let n_dense = (most as usize)
        .min(BASE_SAMPLES_PER_KNOT)
        .min(MAX_SAMPLES / (knots + 3))
        .max(n_base);
    if n_dense == n_base {
        return None;
    }
    // Each base sample's knot, counted as the zones are ([`zone_of_base_at`]).
    let samples = curvature.len();
    let knot_ids: Vec<Option<usize>> = (0..knots).map(Some).collect();
    let knot_of = match index {
        None => zone_of_base_at(0..samples, n_base, &knot_ids),
        Some(ix) => zone_of_base_at(ix.iter().map(|&j| j as usize), n_base, &knot_ids),
    };
    let mut dense = vec![false; knots];
    for (k, m) in curvature.iter().zip(&knot_of) {
        if let Some(m) = m
            && want(*k) > n_tech as f64
        {
            dense[*m] = true;
        }
    }
    Some((n_dense, dense))
}

/// Zone of each of `len` base samples of a cascade at `n_base` samples a knot: that of its
/// resampled point (knot) m = round(max(0, j - (N - 1)) / N), clamped to the points: knot
/// m >= 1 starts at j - (N - 1) = N m - floor(N / 2). Counted, not divided, a sample.
fn zone_of_base(len: usize, n_base: usize, point_zone: &[Option<usize>]) -> Vec<Option<usize>> {
    zone_of_base_at(0..len, n_base, point_zone)
}

/// [`zone_of_base`] of the base samples at `indices` (increasing).
fn zone_of_base_at(
    indices: impl ExactSizeIterator<Item = usize>,
    n_base: usize,
    point_zone: &[Option<usize>],
) -> Vec<Option<usize>> {
    let mut out = Vec::with_capacity(indices.len());
    let (mut knot, mut next) = (0, (n_base - 1) + n_base - n_base / 2);
    for j in indices {
        while j >= next {
            knot += 1;
            next += n_base;
        }
        out.push(point_zone[knot.min(point_zone.len() - 1)]);
    }
    out
}

/// A zone's turn ends where the base turns slower than this fraction of the zone's peak
/// rate (rad/mm).
pub const TURN_TAIL_FRACTION: f64 = 0.01;
/// The most knots a zone is widened by on either side: the reach of the quaternion spline's
/// and the cascade's smoothing past the zone's last via-point.
pub const TURN_TAIL_KNOTS: usize = 4;

/// Technological knots on either side of a slow zone over which the orientation's progress
/// comes to a stop before it and resumes after it ([`time_law::ZoneSpan::turn_from_mm`]):
/// the interpolating spline's ringing after a sharp turn falls by 2 - sqrt(3) a knot, to
/// 3e-5 of the turn's rate after eight, where it no longer shakes the arm at cruise speed
/// (four knots left seal parts at 170 % of axis 2's acceleration limit).
pub const TURN_HOLD_KNOTS: usize = 8;

/// Widens each zone over the base samples next to it where the tool still turns (rate above
/// [`TURN_TAIL_FRACTION`] of the zone's peak), at most `max_samples` on either side. The
/// interpolating quaternion spline and the cascade carry a zone's turn past its last
/// via-point; at cruise speed that tail turns the tool ten times faster than inside the
/// zone (the arm's accelerations after a zone, on crowded parts), so it belongs to the zone.
fn widen_zones_to_the_turn(
    base: &[[f64; 7]],
    arc: &[f64],
    zone: &mut [Option<usize>],
    max_samples: usize,
) {
    // Each zone's ends found at once: widening a zone claims only samples in no zone, so
    // the others' ends stay where they are.
    let zones = zone.iter().flatten().max().map_or(0, |z| z + 1);
    for (z, span) in zone_ends(zone, zones).into_iter().enumerate() {
        if let Some(span) = span {
            widen_zone(base, arc, zone, z, span, max_samples);
        }
    }
}

/// Widens zone `z`, from base sample `a` to `b`, as [`widen_zones_to_the_turn`] says.
fn widen_zone(
    base: &[[f64; 7]],
    arc: &[f64],
    zone: &mut [Option<usize>],
    z: usize,
    (mut a, mut b): (usize, usize),
    max_samples: usize,
) {
    let n = base.len();
    let unit = |v: &[f64; 7]| normalised([v[3], v[4], v[5], v[6]]);
    // Turning rate of step j -> j + 1: the chord of unit quaternions, 2|dq|, over the arc.
    // Only needed within `max_samples` of a zone: computed there alone.
    let rate = |j: usize| -> f64 {
        let ds = if j + 1 < n { arc[j + 1] - arc[j] } else { 0.0 };
        if ds <= 0.0 {
            return 0.0;
        }
        let (a, b) = (unit(&base[j]), unit(&base[j + 1]));
        let sign = if hemisphere::dot(a, b) < 0.0 {
            -1.0
        } else {
            1.0
        };
        let d2: f64 = (0..4).map(|c| (b[c] - sign * a[c]).powi(2)).sum();
        2.0 * d2.sqrt() / ds
    };
    let limit = TURN_TAIL_FRACTION * (a..=b).map(rate).fold(0.0, f64::max);
    let (a0, b0) = (a, b);
    while b + 1 < n && b + 1 - b0 <= max_samples && zone[b + 1].is_none() && rate(b) > limit {
        b += 1;
        zone[b] = Some(z);
    }
    while a > 0 && a0 - (a - 1) <= max_samples && zone[a - 1].is_none() && rate(a - 1) > limit {
        a -= 1;
        zone[a] = Some(z);
    }
}

/// The time law's zones from their arc spans along the base: each at its own speed, with
/// its ramps at least `min_ramp_s` long and its turn held `hold_mm` on either side (within
/// the part's `length_mm`); neighbouring zones share the technological stretch between
/// them, split at its middle.
fn law_zones(
    spans: &[Option<(f64, f64)>],
    speed_mm_s: &[f64],
    min_ramp_s: f64,
    hold_mm: f64,
    length_mm: f64,
) -> Vec<time_law::ZoneSpan> {
    let mut out: Vec<time_law::ZoneSpan> = spans
        .iter()
        .enumerate()
        .filter_map(|(z, span)| {
            let (from_mm, to_mm) = (*span)?;
            Some(time_law::ZoneSpan {
                from_mm,
                to_mm,
                speed_mm_s: speed_mm_s[z],
                min_ramp_s,
                turn_from_mm: (from_mm - hold_mm).max(0.0),
                turn_to_mm: (to_mm + hold_mm).min(length_mm),
            })
        })
        .collect();
    for z in 1..out.len() {
        let (before, after) = out.split_at_mut(z);
        let (a, b) = (&mut before[z - 1], &mut after[0]);
        if a.turn_to_mm > b.turn_from_mm {
            let mid = (0.5 * (a.to_mm + b.from_mm)).clamp(a.to_mm, b.from_mm);
            (a.turn_to_mm, b.turn_from_mm) = (mid, mid);
        }
    }
    out
}

/// The first and last base sample of each of `zones` zones, in one pass.
fn zone_ends(base_zone: &[Option<usize>], zones: usize) -> Vec<Option<(usize, usize)>> {
    let mut ends: Vec<Option<(usize, usize)>> = vec![None; zones];
    for (j, z) in base_zone.iter().enumerate() {
        if let Some(z) = z {
            ends[*z].get_or_insert((j, j)).1 = j;
        }
    }
    ends
}

/// Arc span (mm) of each zone along the base: from its first base sample to its last.
fn zone_spans(arc: &[f64], base_zone: &[Option<usize>], zones: usize) -> Vec<Option<(f64, f64)>> {
    zone_ends(base_zone, zones)
        .into_iter()
        .map(|e| e.map(|(a, b)| (arc[a], arc[b])))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_counted_zones_of_the_base_are_those_of_the_rounded_knot() {
        for n in 1..=60 {
            let points = 7;
            let zone: Vec<Option<usize>> = (0..points).map(Some).collect();
            let len = (points + 3) * n;
            let counted = zone_of_base(len, n, &zone);
            for (j, z) in counted.iter().enumerate() {
                let x = (j as f64 - (n - 1) as f64).max(0.0) / n as f64;
                let knot = ((x + 0.5).floor() as usize).min(points - 1);
                assert_eq!(*z, Some(knot), "N = {n}, base sample {j}");
            }
        }
    }

    #[test]
    fn the_cascade_from_a_sample_is_the_whole_cascade_without_its_head() {
        let ctrl: Vec<[f64; 2]> = (0..9).map(|i| [i as f64, (i * i) as f64]).collect();
        for n in [1, 2, 5, 7] {
            let whole = fir_cascade::held_cascade(&ctrl, n);
            for skip in [0, 1, n - 1, n, 3 * n + 1] {
                assert_eq!(
                    fir_cascade::held_cascade_from(&ctrl, n, skip),
                    whole[skip..]
                );
            }
        }
    }

    #[test]
    fn zones_widen_as_when_each_zone_was_found_by_a_scan() {
        // A base turning fast in patches, several zones, some touching.
        let n = 4000;
        let base: Vec<[f64; 7]> = (0..n)
            .map(|j| {
                let x = j as f64;
                let a = 0.002 * x + 0.3 * (x / 90.0).sin().powi(9);
                [
                    x * 0.1,
                    0.0,
                    0.0,
                    (a / 2.0).cos(),
                    0.0,
                    0.0,
                    (a / 2.0).sin(),
                ]
            })
            .collect();
        let arc: Vec<f64> = (0..n).map(|j| j as f64 * 0.1).collect();
        let mut zone: Vec<Option<usize>> = vec![None; n];
        for (z, (a, b)) in [(100, 180), (181, 300), (1000, 1010), (2500, 2900)]
            .into_iter()
            .enumerate()
        {
            zone[a..=b].fill(Some(z));
        }
        // The reference: each zone's ends found by a scan of the whole base, zone after
        // zone, each widened before the next is looked for.
        let mut reference = zone.clone();
        for z in 0..4 {
            let first = reference.iter().position(|x| *x == Some(z)).unwrap();
            let last = reference.iter().rposition(|x| *x == Some(z)).unwrap();
            widen_zone(&base, &arc, &mut reference, z, (first, last), 40);
        }
        let mut fast = zone.clone();
        widen_zones_to_the_turn(&base, &arc, &mut fast, 40);
        assert_eq!(fast, reference);
        let before = zone.iter().filter(|x| x.is_some()).count();
        assert!(
            fast.iter().filter(|x| x.is_some()).count() > before,
            "nothing widened"
        );
    }
}
