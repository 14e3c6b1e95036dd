//! `pathtune sweep`: a grid of plans of one part ([`crate::sweep`]), its Pareto front on
//! the terminal, every row in CSV and JSON; a progress bar on standard error, and Ctrl-C
//! ending the sweep with what is done written.

use std::path::PathBuf;
use std::time::Instant;

use clap::Args;

use super::{Failure, PlanArgs, as_refs, to_stdout};
use crate::frames::normal;
use crate::io::points_csv::LoadedPoints;
use crate::io::{atomic_write, output_paths};
use crate::planner::Params;
use crate::robot::Robot;
use crate::sweep::{self, Axis, Figure, Knob, Row};
use crate::words::counted;

/// The sweep's options. Each parameter takes a range, LO..HI:N (N values from LO to HI),
/// or one value.
#[derive(Args, Debug, Clone)]
pub struct SweepCmd {
    /// Via-point CSV or robot program: .pdl, .mod/.prg/.modx/.sys, .src, .ls,
    /// .nc/.gcode/.ngc/.tap (default: the embedded hood).
    #[arg(long, value_name = "FILE")]
    pub points: Option<PathBuf>,
    /// Robot description (TOML) for the joints' figures (default: the NJ130-2.6).
    #[arg(long, value_name = "FILE")]
    pub robot: Option<PathBuf>,
    /// The plans alone, without their joint paths.
    #[arg(long, conflicts_with = "robot")]
    pub no_robot: bool,
    /// Acc_pos, 0.1..1.
    #[arg(long, value_name = "RANGE", default_value = "1")]
    pub acc_pos: String,
    /// Acc_or, 0.1..1.
    #[arg(long, value_name = "RANGE", default_value = "1")]
    pub acc_or: String,
    /// The thesis's Velocity, 1..5 (default 1.2; not with --speed).
    #[arg(long, value_name = "RANGE", conflicts_with = "speed")]
    pub velocity: Option<String>,
    /// The process speed, mm/s, 0.1..5000.
    #[arg(long, value_name = "RANGE")]
    pub speed: Option<String>,
    /// The technological frequency F tech, Hz, 1..250.
    #[arg(long, value_name = "RANGE", default_value = "100")]
    pub freq: String,
    /// The re-orientation zones' frequency, Hz, 1..250 (default F tech): RANGE for every
    /// zone, or N=RANGE for zone N alone (1-based); repeat for more zones, each once.
    #[arg(long, value_name = "[N=]RANGE")]
    pub zone_freq: Vec<String>,
    /// The path tolerance, mm, 0.01..100.
    #[arg(long, value_name = "RANGE", default_value = "5")]
    pub tolerance: String,
    /// The tool's acceleration limit, tangential and centripetal together, m/s^2, 0.05..50.
    #[arg(long, value_name = "RANGE", default_value = "2")]
    pub max_tool_accel: String,
    /// The start and stop ramps' acceleration alone, m/s^2, 0.05..50 (default
    /// --max-tool-accel).
    #[arg(long, value_name = "RANGE")]
    pub end_ramp_accel: Option<String>,
    /// The sampling time, s, 0.0005..0.02.
    #[arg(long, value_name = "RANGE", default_value = "0.002")]
    pub ts: String,
    /// The abscissa's zero-phase low-pass span, s, 0..2 (0 = off).
    #[arg(long, value_name = "RANGE", default_value = "0")]
    pub abscissa_smoothing: String,
    /// How far the path may round a fine corner, mm, 0..100.
    #[arg(long, value_name = "RANGE", default_value = "0")]
    pub blend_fine: String,
    /// The options that take one value for every plan, as `plan` takes them.
    #[command(flatten)]
    pub fixed: FixedArgs,
    /// The figures the Pareto front is over, comma-separated, each the lower the better:
    /// time, over_bound (the cycle time over the joints' time-optimal bound), error (at the
    /// via-points), deviation (from the program), jerk (the tool's), joint_use, joint_jerk,
    /// over_limit (samples over a joint limit), corner_lost.
    #[arg(long, value_name = "LIST", default_value = "time,error,joint_use")]
    pub objectives: String,
    /// Measure each plan's time-optimal bound on the robot (as over_bound in --objectives
    /// does): the CSV's time_optimal_bound_s and time_over_bound_s, empty without it.
    #[arg(long, conflicts_with = "no_robot")]
    pub bound: bool,
    /// Every plan's parameters and figures, and whether it is on the Pareto front, as CSV.
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    /// The same as JSON, with the axes swept.
    #[arg(long, value_name = "FILE")]
    pub json: Option<PathBuf>,
    /// Replace output files that exist.
    #[arg(long)]
    pub force: bool,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
}

/// The options of `plan` a sweep holds at one value: how the part is read and the tool
/// set, the core alone or the corners kept, and the frames.
#[derive(Args, Debug, Clone, Default)]
pub struct FixedArgs {
    /// The core alone: via-points straight into the solver and the cascade (not with a
    /// --speed, --max-tool-accel or --end-ramp-accel range).
    #[arg(long)]
    pub raw: bool,
    /// Keep the geometry at corners: slow for them only, rounding none.
    #[arg(long)]
    pub keep_corners: bool,
    /// Lead, tilt and spin of the tool, and the moves of a part without them (`--spin
    /// robot`, which `plan` chooses plan by plan, is refused).
    #[command(flatten)]
    pub tip: super::TipArgs,
    #[command(flatten)]
    pub read: super::ReadArgs,
    #[command(flatten)]
    pub frames: super::FrameArgs,
}

/// Sweeps at least this large are timed by one plan first.
const PROBED_GRID: usize = 50;
/// A sweep estimated to take longer than this, s, is said to, before it starts.
const LONG_SWEEP_S: f64 = 300.0;

/// The sweep's cost estimated from a plan of it (the grid cap counts plans, not what
/// they cost: 100 000 plans of 0.7 s each are some 20 hours), where that is long.
fn cost_warning(
    part: &LoadedPoints,
    grid: &[Params],
    robot: Option<&Robot>,
    bound: bool,
) -> Option<String> {
    if grid.len() < PROBED_GRID {
        return None;
    }
    // Timed the second time: the first pays for the pages and the pool it warms.
    sweep::measure(&part.via, &grid[0], robot, bound, 0);
    let start = Instant::now();
    sweep::measure(&part.via, &grid[0], robot, bound, 0);
    let one = start.elapsed().as_secs_f64();
    let threads = rayon::current_num_threads().max(1);
    let total = one * grid.len() as f64 / threads as f64;
    (total > LONG_SWEEP_S).then(|| {
        format!(
            "{} of {} take about {} here (one takes {one:.3} s, on {}); Ctrl-C \
             stops the sweep and writes the rows done",
            counted(grid.len(), "plan"),
            part.name,
            crate::words::duration(total),
            counted(threads, "thread")
        )
    })
}

impl SweepCmd {
    /// What each plan is measured by and the front's figures.
    fn measures(&self) -> Result<sweep::Measures, Failure> {
        let objectives = sweep::Figure::parse_list(&self.objectives)
            .map_err(|e| Failure::Input(format!("--objectives: {e}")))?;
        if self.no_robot && objectives.contains(&sweep::Figure::OverBound) {
            return Err(Failure::Input(
                "--objectives over_bound: the bound is the robot's; leave out --no-robot".into(),
            ));
        }
        let mut m = sweep::Measures::over(&objectives);
        m.bound |= self.bound;
        Ok(m)
    }

    /// The axes, each value checked against its parameter's range; `zones`: the part's.
    fn axes(&self, zones: usize) -> Result<Vec<Axis>, Failure> {
        let mut out = Vec::new();
        let mut given = vec![
            (Knob::AccPos, Some(self.acc_pos.clone()), "--acc-pos"),
            (Knob::AccOr, Some(self.acc_or.clone()), "--acc-or"),
            (Knob::Velocity, self.velocity.clone(), "--velocity"),
            (Knob::Speed, self.speed.clone(), "--speed"),
            (Knob::FreqTech, Some(self.freq.clone()), "--freq"),
            (Knob::Tolerance, Some(self.tolerance.clone()), "--tolerance"),
            (
                Knob::MaxToolAccel,
                Some(self.max_tool_accel.clone()),
                "--max-tool-accel",
            ),
            (
                Knob::EndRampAccel,
                self.end_ramp_accel.clone(),
                "--end-ramp-accel",
            ),
            (Knob::Ts, Some(self.ts.clone()), "--ts"),
            (
                Knob::AbscissaSmoothing,
                Some(self.abscissa_smoothing.clone()),
                "--abscissa-smoothing",
            ),
            (
                Knob::BlendFine,
                Some(self.blend_fine.clone()),
                "--blend-fine",
            ),
        ];
        for text in &self.zone_freq {
            let (knob, range) = zone_knob(text, zones)?;
            // A zone swept twice would multiply the grid by a range never planned.
            let twice = given.iter().any(|(k, _, _)| match (k, knob) {
                (Knob::FreqZone, Knob::FreqZone | Knob::FreqOneZone(_)) => true,
                (Knob::FreqOneZone(_), Knob::FreqZone) => true,
                (Knob::FreqOneZone(a), Knob::FreqOneZone(b)) => *a == b,
                _ => false,
            });
            if twice {
                return Err(Failure::Input(format!(
                    "--zone-freq {text:?}: that zone is swept already (give each zone once, \
                     and a RANGE for every zone or N=RANGE for some of them, not both)"
                )));
            }
            given.push((knob, Some(range), "--zone-freq"));
        }
        for (knob, text, flag) in given {
            let Some(text) = text else { continue };
            let text = text.as_str();
            let values =
                sweep::parse_range(text).map_err(|e| Failure::Input(format!("{flag}: {e}")))?;
            let axis = Axis::checked(knob, values, &self.base_params())
                .map_err(|(_, e)| Failure::Input(format!("{flag}: {e}")))?;
            out.push(axis);
        }
        Ok(out)
    }
}

/// Runs the sweep: checks every option and output first, then plans on both cores.
impl SweepCmd {
    /// The part and, unless --no-robot, the robot with the frames a program gives.
    fn load(&self) -> Result<(LoadedPoints, Option<Robot>), Failure> {
        if self.fixed.tip.spin == normal::Spin::Robot {
            return Err(Failure::Input(
                "--spin robot: `plan` chooses the spin for each plan's joints, which a sweep \
                 does not; sweep with steady or tangent"
                    .into(),
            ));
        }
        let args = self.plan_args();
        let part = self.over_the_column(args.load()?);
        if self.no_robot {
            return Ok((part, None));
        }
        let mut robot = args.load_robot()?;
        part.frames.apply(&mut robot);
        self.fixed.frames.frame(&mut robot);
        Ok((part, Some(robot)))
    }

    /// A swept --speed or --velocity replaces the part's speed column, as `plan`'s does:
    /// the column would hold every plan at its own speeds whatever the axis says.
    fn over_the_column(&self, part: LoadedPoints) -> LoadedPoints {
        let flag = match (&self.speed, &self.velocity) {
            (Some(r), _) => format!("--speed {r}"),
            (None, Some(r)) => format!("--velocity {r}"),
            (None, None) => return part,
        };
        super::without_speed_column(part, &flag)
    }

    /// The part's and the robot's options as `plan` takes them.
    fn plan_args(&self) -> PlanArgs {
        let f = &self.fixed;
        PlanArgs {
            points: self.points.clone(),
            robot: self.robot.clone(),
            raw: f.raw,
            keep_corners: f.keep_corners,
            tip: f.tip.clone(),
            read: f.read.clone(),
            ..PlanArgs::default()
        }
    }

    /// The parameters every plan starts from, the axes then set over them: `plan`'s
    /// defaults with the fixed options.
    fn base_params(&self) -> Params {
        Params {
            raw: self.fixed.raw,
            round_corners: !self.fixed.keep_corners,
            ..Params::default()
        }
    }
}

/// The outputs named: none of them an input or each other, each one free to write.
fn check_outputs(cmd: &SweepCmd) -> Result<(), Failure> {
    let named: Vec<(&'static str, PathBuf)> = [("--csv", &cmd.csv), ("--json", &cmd.json)]
        .into_iter()
        .filter_map(|(f, p)| p.clone().map(|p| (f, p)))
        .collect();
    let mut inputs: Vec<(&'static str, PathBuf)> =
        [("--points", &cmd.points), ("--robot", &cmd.robot)]
            .into_iter()
            .filter_map(|(f, p)| p.clone().map(|p| (f, p)))
            .collect();
    inputs.extend(super::robot_meshes(&cmd.robot));
    output_paths::check(&as_refs(&named), &as_refs(&inputs), &[]).map_err(Failure::Input)?;
    for (_, p) in &named {
        if !output_paths::is_stdout(p) {
            atomic_write::check(p, cmd.force)?;
        }
    }
    Ok(())
}

pub fn run_sweep(cmd: &SweepCmd) -> Result<(), Failure> {
    let measures = cmd.measures()?;
    check_outputs(cmd)?;
    let (part, robot) = cmd.load()?;
    let zones = part.via.zones().len();
    let axes = cmd.axes(zones)?;
    let grid = sweep::grid(&cmd.base_params(), &axes).map_err(|e| Failure::Input(e.0))?;
    // Ctrl-C is taken before the estimate is said, so that it stops the sweep from the
    // moment the user reads how long it would take (it was taken after, and a Ctrl-C at
    // once killed the process outright on a loaded machine).
    let stop = super::interrupt::stop_flag_on_interrupt();
    for w in &part.warnings {
        super::warn(w);
    }
    if let Some(w) = cost_warning(&part, &grid, robot.as_ref(), measures.bound) {
        super::warn(&w);
    }
    let bar = if cmd.quiet {
        indicatif::ProgressBar::hidden()
    } else {
        indicatif::ProgressBar::new(grid.len() as u64)
    };
    bar.set_style(
        indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} plans, {eta} left")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let start = Instant::now();
    let rows = sweep::run(&part.via, &grid, robot.as_ref(), &measures, &stop, &|_| {
        bar.inc(1)
    });
    bar.finish_and_clear();
    let seconds = start.elapsed().as_secs_f64();
    let stopped = rows.len() < grid.len();
    let mut files = Vec::new();
    if let Some(p) = &cmd.csv {
        files.push((p.clone(), csv_bytes(&rows, zones)?));
    }
    if let Some(p) = &cmd.json {
        files.push((p.clone(), json_bytes(&axes, &rows, stopped)));
    }
    // One output may be "-" (the paths' check refuses two): it goes to standard output in
    // place of the table.
    let (stdout, files): (Vec<_>, Vec<_>) = files
        .into_iter()
        .partition(|(p, _)| output_paths::is_stdout(p));
    atomic_write::write_all(&files, true)?;
    if let Some((_, bytes)) = stdout.into_iter().next() {
        to_stdout(&bytes)?;
        if stopped {
            return Err(Failure::Interrupted(format!(
                "the sweep was stopped after {} of {} plans (Ctrl-C): the rows done are \
                 written",
                rows.len(),
                grid.len()
            )));
        }
        return Ok(());
    }
    let mut text = format!(
        "{}: {} in {seconds:.2} s ({:.1} ms a plan on {} threads){}\n",
        part.name,
        counted(rows.len(), "plan"),
        1e3 * seconds / rows.len().max(1) as f64,
        rayon::current_num_threads(),
        if stopped {
            format!(", stopped after {} of {} (Ctrl-C)", rows.len(), grid.len())
        } else {
            String::new()
        }
    );
    text += &front_table(&axes, &rows, &measures.objectives, cmd.csv.is_some());
    to_stdout(text.as_bytes())?;
    if stopped {
        // Cut short: what was written says so (the JSON's "stopped"), and so does the exit.
        return Err(Failure::Interrupted(format!(
            "the sweep was stopped after {} of {} plans (Ctrl-C): what was done is written",
            rows.len(),
            grid.len()
        )));
    }
    Ok(())
}

/// The front's plans, by its first figure, with their swept values and the front's figures.
fn front_table(axes: &[Axis], rows: &[Row], objectives: &[Figure], csv: bool) -> String {
    let first = objectives.first().copied().unwrap_or(Figure::Time);
    let mut front: Vec<&Row> = rows.iter().filter(|r| r.pareto).collect();
    front.sort_by(|a, b| first.of(a).total_cmp(&first.of(b)));
    let failed = rows.iter().filter(|r| r.error.is_some()).count();
    let over: Vec<&str> = objectives.iter().map(|f| f.name()).collect();
    let mut out = format!(
        "Pareto front ({}): {}{}\n",
        over.join(", "),
        counted(front.len(), "plan"),
        if failed > 0 {
            let see = if csv {
                "see the CSV"
            } else {
                "--csv FILE gives each one's error"
            };
            format!("; {} failed ({see})", counted(failed, "plan"))
        } else {
            String::new()
        }
    );
    // The parameters swept; those held at one value are in the CSV and JSON.
    let axes: Vec<&Axis> = axes.iter().filter(|a| a.values.len() > 1).collect();
    let mut head: Vec<String> = axes.iter().map(|a| a.knob.name()).collect();
    head.extend(over.iter().map(|s| s.to_string()));
    if !objectives.contains(&Figure::OverLimit) {
        head.push(Figure::OverLimit.name().into());
    }
    out += &format!("  {}\n", head.join("  "));
    for r in front {
        let mut cells: Vec<String> = axes
            .iter()
            .map(|a| format!("{:.4}", a.knob.get(&r.params)))
            .collect();
        cells.extend(objectives.iter().map(|f| f.show(f.of(r))));
        if !objectives.contains(&Figure::OverLimit) {
            cells.push(r.joint_limit_violations.to_string());
        }
        out += &format!("  {}\n", cells.join("  "));
    }
    out
}

/// `--zone-freq`'s text: RANGE for every zone, N=RANGE for zone N of the part's `zones`.
fn zone_knob(text: &str, zones: usize) -> Result<(Knob, String), Failure> {
    let Some((n, range)) = text.split_once('=') else {
        return Ok((Knob::FreqZone, text.to_string()));
    };
    match n.trim().parse::<usize>() {
        Ok(n) if (1..=zones).contains(&n) => Ok((Knob::FreqOneZone(n - 1), range.to_string())),
        _ => Err(Failure::Input(format!(
            "--zone-freq {text:?}: zone {n:?} is not one of the part's {}",
            counted(zones, "re-orientation zone")
        ))),
    }
}

/// The CSV's columns: the parameters a sweep sets (the zones' frequencies joined by ";"),
/// every figure of a plan, whether it is on the front, and its error.
const CSV_HEAD: [&str; 31] = [
    "index",
    "acc_pos",
    "acc_or",
    "velocity",
    "speed_mm_s",
    "freq_hz",
    "zone_freq_hz",
    "tolerance_mm",
    "max_tool_accel_m_s2",
    "end_ramp_accel_m_s2",
    "ts_s",
    "abscissa_smoothing_s",
    "blend_fine_mm",
    "total_time_s",
    "samples",
    "max_path_error_mm",
    "via_points_out_of_tolerance",
    "max_program_deviation_mm",
    "corner_slowdowns",
    "corner_time_lost_s",
    "max_jerk_m_s3",
    "max_joint_speed_ratio",
    "max_joint_accel_ratio",
    "max_joint_jerk_ratio",
    "joint_limit_violations",
    "unreachable_samples",
    "wrist_singular_samples",
    "time_optimal_bound_s",
    "time_over_bound_s",
    "pareto",
    "error",
];

/// One row's cells, in [`CSV_HEAD`]'s order; `zones`: the part's.
fn csv_cells(r: &Row, zones: usize) -> [String; 31] {
    let p = &r.params;
    let opt = |v: Option<f64>| v.map_or(String::new(), |v| v.to_string());
    let measured = |v: f64| opt((!v.is_nan()).then_some(v));
    [
        r.index.to_string(),
        p.acc_pos.to_string(),
        p.acc_or.to_string(),
        p.velocity.to_string(),
        opt(p.speed_mm_s),
        p.freq_hz.to_string(),
        (0..zones.max(1))
            .map(|z| p.zone_freq_hz(z).to_string())
            .collect::<Vec<_>>()
            .join(";"),
        p.tolerance_mm.to_string(),
        p.max_tool_accel_m_s2.to_string(),
        opt(p.end_ramp_accel_m_s2),
        p.ts_s.to_string(),
        p.abscissa_smoothing_s.to_string(),
        p.blend_fine_mm.to_string(),
        r.total_time_s.to_string(),
        r.samples.to_string(),
        r.max_path_error_mm.to_string(),
        r.via_points_out_of_tolerance.to_string(),
        r.max_program_deviation_mm.to_string(),
        r.corner_slowdowns.to_string(),
        r.corner_time_lost_s.to_string(),
        r.max_jerk_m_s3.to_string(),
        r.max_joint_speed_ratio.to_string(),
        r.max_joint_accel_ratio.to_string(),
        r.max_joint_jerk_ratio.to_string(),
        r.joint_limit_violations.to_string(),
        r.unreachable_samples.to_string(),
        r.wrist_singular_samples.to_string(),
        measured(r.time_optimal_bound_s),
        measured(r.time_over_bound_s),
        r.pareto.to_string(),
        r.error.clone().unwrap_or_default(),
    ]
}

/// Every row as CSV, [`CSV_HEAD`] first.
fn csv_bytes(rows: &[Row], zones: usize) -> Result<Vec<u8>, Failure> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let fail = |e: csv::Error| Failure::Other(format!("writing the CSV: {e}"));
    w.write_record(CSV_HEAD).map_err(fail)?;
    for r in rows {
        w.write_record(csv_cells(r, zones)).map_err(fail)?;
    }
    w.into_inner()
        .map_err(|e| Failure::Other(format!("writing the CSV: {e}")))
}

/// The axes and every row as JSON.
fn json_bytes(axes: &[Axis], rows: &[Row], stopped: bool) -> Vec<u8> {
    let value = serde_json::json!({ "axes": axes, "stopped": stopped, "rows": rows });
    let mut text =
        serde_json::to_string_pretty(&value).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"));
    text.push('\n');
    text.into_bytes()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn failed_plans_point_to_the_csv_only_when_there_is_one() {
        let row = |error: Option<&str>| Row {
            error: error.map(String::from),
            total_time_s: 1.0,
            max_path_error_mm: 0.1,
            pareto: error.is_none(),
            ..Row::empty(0, &Params::default())
        };
        let rows = [row(None), row(Some("too long"))];
        let o = sweep::DEFAULT_OBJECTIVES;
        let with = front_table(&[], &rows, &o, true);
        let without = front_table(&[], &rows, &o, false);
        assert!(with.contains("1 plan failed (see the CSV)"), "{with}");
        assert!(!without.contains("see the CSV"), "{without}");
        assert!(without.contains("1 plan failed (--csv FILE"), "{without}");
    }
}
