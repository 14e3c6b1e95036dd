//! The command line (docs/command-line.md, docs/cli.md): parses into plain structs and calls the library.
//! Exit status: 0 done, 2 bad input or parameter, 1 any other failure.

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use clap::{Args, Parser, Subcommand};

mod import;
mod interrupt;
pub mod reference;
mod sweep;
#[cfg(feature = "gui")]
mod window;

use crate::export::{self, AngleUnit, ExportOptions};
use crate::frames::{JointPose, Pos, normal};
use crate::io::points_csv::{self, LoadedPoints};
use crate::io::{atomic_write, hood, output_paths, program};
use crate::planner::{self, Params, Plan};
use crate::robot::{self, Robot};
use crate::words::counted;
use crate::{recorded, report};

#[derive(Parser, Debug)]
#[command(
    name = "pathtune",
    version,
    about = "Plan and tune a robot's continuous-process path (sealing, welding, painting)"
)]
#[command(args_conflicts_with_subcommands = true)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Option<Command>,
    /// Options of the window (no subcommand).
    #[command(flatten)]
    pub plan: PlanArgs,
    #[cfg(feature = "gui")]
    #[command(flatten)]
    pub view: window::ViewArgs,
}

#[derive(Subcommand, Debug)]
// Parsed once per run: boxing the large variant would buy nothing.
#[allow(clippy::large_enum_variant)]
pub enum Command {
    /// Plan and print the metrics table.
    Plan(PlanCmd),
    /// Render the window off-screen to a PNG (no display needed).
    #[cfg(feature = "gui")]
    Render(window::RenderCmd),
    /// Plan the part over a grid of parameters (ranges LO..HI:N): every plan's figures as
    /// CSV and JSON, and the Pareto front of cycle time, path error and the joints' use.
    Sweep(sweep::SweepCmd),
    /// Read a robot program (PDL2, RAPID, KRL, Fanuc TP, G-code) and write what pathtune
    /// understood as a via-point CSV: its moves, speeds, blends and frames.
    Import(import::ImportCmd),
    /// Decode and check a moni log; print its header and a summary of its records.
    MoniInfo {
        /// The moni log.
        file: PathBuf,
    },
}

/// The plan options shared by every command.
#[derive(Args, Debug, Clone, Default)]
pub struct PlanArgs {
    /// Via-point CSV or robot program: .pdl, .mod/.prg/.modx/.sys, .src, .ls,
    /// .nc/.gcode/.ngc/.tap (default: the embedded hood).
    #[arg(long, value_name = "FILE")]
    pub points: Option<PathBuf>,
    /// The thesis's unitless Velocity, 1..5 (default 1.2): the cruise of equation (3.28),
    /// which follows the closest pair of via-points. Used when no --speed is given.
    #[arg(long, allow_negative_numbers = true, conflicts_with = "speed")]
    pub velocity: Option<f64>,
    /// The process speed of the technological path, mm/s (0.1..5000): held whatever the
    /// via-points' spacing. A via-point CSV's speed_mm_s column changes it from a via-point on.
    #[arg(long, value_name = "MM_S", allow_negative_numbers = true)]
    pub speed: Option<f64>,
    /// Geometric accuracy Acc_pos, 0.1..1 (1 = no reshaping).
    #[arg(long, allow_negative_numbers = true, default_value_t = 1.0)]
    pub acc_pos: f64,
    /// Orientation accuracy Acc_or, 0.1..1 (1 = no smoothing).
    #[arg(long, allow_negative_numbers = true, default_value_t = 1.0)]
    pub acc_or: f64,
    /// FIR frequency on the technological path, Hz (1..250).
    #[arg(long, value_name = "HZ", allow_negative_numbers = true,
          default_value_t = planner::params::DEFAULT_FREQ_HZ)]
    pub freq: f64,
    /// FIR frequency in re-orientation zones, Hz; a comma list gives one a zone, in path
    /// order (default: --freq).
    #[arg(
        long,
        value_name = "HZ",
        value_delimiter = ',',
        allow_negative_numbers = true
    )]
    pub reorient_freq: Vec<f64>,
    /// Sampling time, s.
    #[arg(long, value_name = "S", allow_negative_numbers = true,
          default_value_t = planner::params::DEFAULT_TS_S)]
    pub ts: f64,
    /// The core alone: via-points straight into the solver and the FIR cascade (no
    /// process speed and no tool limits: the cascade's own timing, so --speed,
    /// --max-tool-accel and --end-ramp-accel are refused with it).
    #[arg(long, conflicts_with_all = ["speed", "max_tool_accel", "end_ramp_accel"])]
    pub raw: bool,
    /// Optional zero-phase low-pass of the arc-length abscissa, span in s (0..2, 0 = off).
    #[arg(
        long,
        value_name = "S",
        allow_negative_numbers = true,
        default_value_t = 0.0
    )]
    pub abscissa_smoothing: f64,
    /// Path tolerance, mm (0.01..100): via-points farther than this from the path are
    /// reported; corners are rounded within half of it.
    #[arg(long, value_name = "MM", allow_negative_numbers = true,
          default_value_t = planner::params::DEFAULT_TOLERANCE_MM)]
    pub tolerance: f64,
    /// Keep the geometry at corners: slow for them only, rounding none.
    #[arg(long)]
    pub keep_corners: bool,
    /// Tool acceleration limit, tangential and centripetal together, m/s^2 (0.05..50).
    #[arg(long, value_name = "M_S2", allow_negative_numbers = true,
          default_value_t = planner::params::DEFAULT_MAX_TOOL_ACCEL_M_S2)]
    pub max_tool_accel: f64,
    /// A gentler acceleration for the start and stop ramps alone, m/s^2 (0.05..50; the lower
    /// of it and --max-tool-accel; default: --max-tool-accel).
    #[arg(long, value_name = "M_S2", allow_negative_numbers = true)]
    pub end_ramp_accel: Option<f64>,
    /// Robot description (TOML) for the joint-space figures (default: the NJ130-2.6).
    #[arg(long, value_name = "FILE")]
    pub robot: Option<PathBuf>,
    #[command(flatten)]
    pub tip: TipArgs,
    /// How far the path may round a fine corner (blend_mm 0), mm (0..100; default 0:
    /// through the point, slowing for it).
    #[arg(
        long,
        value_name = "MM",
        allow_negative_numbers = true,
        default_value_t = 0.0
    )]
    pub blend_fine: f64,
    /// A moni log recorded on the controller while it replayed this plan: compared with the
    /// plan after the best time alignment (lag, deviation, speed error).
    #[arg(long, value_name = "FILE.log")]
    pub recorded: Option<PathBuf>,
    #[command(flatten)]
    pub read: ReadArgs,
}

/// How the tool is set where the part does not fix it all, and how a part without move
/// types is reached.
#[derive(Args, Debug, Clone, Default)]
pub struct TipArgs {
    /// Lead of a tool set from surface normals: degrees about its y axis, z towards the
    /// travel (-80..80).
    #[arg(
        long,
        value_name = "DEG",
        allow_negative_numbers = true,
        default_value_t = 0.0
    )]
    pub lead_deg: f64,
    /// Tilt of a tool set from surface normals: degrees about its x axis (-80..80).
    #[arg(
        long,
        value_name = "DEG",
        allow_negative_numbers = true,
        default_value_t = 0.0
    )]
    pub tilt_deg: f64,
    /// How the tool spins about its z axis where the part fixes only that axis (normals, or
    /// --free-spin): steady (a round torch or nozzle: x turns as little as z allows) or
    /// tangent (x along the path: a fan nozzle, a knife).
    #[arg(long, value_enum, value_name = "SPIN", default_value_t = normal::Spin::Steady)]
    pub spin: normal::Spin,
    /// A quaternion part's spin is free too: each given z axis kept, the spin chosen by
    /// --spin.
    #[arg(long)]
    pub free_spin: bool,
    /// How a part without a move column is reached: S, the spline through the points (the
    /// default), or L, straight lines from point to point.
    #[arg(long, value_enum, value_name = "S|L", ignore_case = true)]
    pub moves: Option<MovesArg>,
}

/// How a part file is read: its language, a program's routine, a G-code tool's axis.
#[derive(Args, Debug, Clone, Default)]
pub struct ReadArgs {
    /// The part file's language (default: from its extension; a via-point CSV otherwise).
    #[arg(long, value_enum, value_name = "FORMAT")]
    pub format: Option<program::Format>,
    /// The routine of a robot program to plan (default: main, else the first with
    /// Cartesian moves).
    #[arg(long, value_name = "NAME")]
    pub routine: Option<String>,
    /// A G-code program's outward surface normal nx,ny,nz: the tool points along minus it
    /// (default 0,0,1: pointing down).
    #[arg(long, value_name = "NX,NY,NZ", allow_hyphen_values = true, value_parser = parse_normal)]
    pub normal: Option<[f64; 3]>,
}

impl ReadArgs {
    pub fn options(&self) -> program::ReadOptions {
        program::ReadOptions {
            format: self.format,
            routine: self.routine.clone(),
            normal: self.normal,
        }
    }

    /// The part at `path`, read in its language.
    pub fn load(
        &self,
        path: &std::path::Path,
        tip: points_csv::ToolTip,
    ) -> Result<LoadedPoints, Failure> {
        let format = self.format.or_else(|| program::Format::of_path(path));
        if self.normal.is_some() && format != Some(program::Format::Gcode) {
            return Err(Failure::Input(format!(
                "--normal sets the tool of a G-code program, and {} is read as {}",
                path.display(),
                format.unwrap_or(program::Format::Csv).name()
            )));
        }
        program::load(path, tip, &self.options()).map_err(|e| Failure::Input(e.to_string()))
    }
}

/// `part` without its speed column, where it has one, and a warning that `flag` replaces it.
fn without_speed_column(mut part: LoadedPoints, flag: &str) -> LoadedPoints {
    if part.via.speeds().is_empty() {
        return part;
    }
    part.via = part
        .via
        .clone()
        .with_speeds(Vec::new())
        .expect("no speeds are valid");
    part.warnings.push(format!(
        "{}: {flag} replaces the part's {} column (leave it out to run the column's speeds)",
        part.name,
        points_csv::SPEED_COLUMN
    ));
    part
}

/// `--normal`: three numbers, not all zero, made unit.
fn parse_normal(s: &str) -> Result<[f64; 3], String> {
    let v: Vec<f64> = s
        .split(',')
        .map(|p| {
            p.trim()
                .parse::<f64>()
                .map_err(|_| format!("`{p}` is not a number"))
        })
        .collect::<Result<_, _>>()?;
    let [x, y, z] = v[..] else {
        return Err(format!("expected nx,ny,nz (3 numbers), got {}", v.len()));
    };
    let n = (x * x + y * y + z * z).sqrt();
    if !(n.is_finite() && n > 1e-9) {
        return Err("the normal must be a finite, non-zero vector".into());
    }
    Ok([x / n, y / n, z / n])
}

impl clap::ValueEnum for program::Format {
    fn value_variants<'a>() -> &'a [Self] {
        &program::Format::ALL
    }

    fn to_possible_value(&self) -> Option<clap::builder::PossibleValue> {
        let help = match self {
            program::Format::Csv => "the via-point CSV",
            program::Format::Pdl2 => "Comau PDL2 (.pdl, its .var beside it)",
            program::Format::Rapid => "ABB RAPID (.mod, .prg, .modx, .sys)",
            program::Format::Krl => "KUKA KRL (.src, its .dat beside it)",
            program::Format::Tp => "Fanuc TP text (.ls)",
            program::Format::Gcode => "G-code (.nc, .gcode, .ngc, .tap)",
        };
        Some(clap::builder::PossibleValue::new(self.name()).help(help))
    }
}

impl PlanArgs {
    /// The robot: the file given, or the embedded NJ130-2.6.
    pub fn load_robot(&self) -> Result<Robot, Failure> {
        match &self.robot {
            Some(p) => crate::io::robot_file::load(p).map_err(|e| Failure::Input(e.to_string())),
            None => crate::io::robot_file::nj130()
                .map_err(|e| Failure::Other(format!("the embedded robot is broken: {e}"))),
        }
    }

    pub fn params(&self) -> Params {
        Params {
            velocity: self.velocity.unwrap_or(planner::params::DEFAULT_VELOCITY),
            speed_mm_s: self.speed,
            acc_pos: self.acc_pos,
            acc_or: self.acc_or,
            freq_hz: self.freq,
            reorient_freq_hz: self.reorient_freq.clone(),
            ts_s: self.ts,
            raw: self.raw,
            abscissa_smoothing_s: self.abscissa_smoothing,
            max_tool_accel_m_s2: self.max_tool_accel,
            end_ramp_accel_m_s2: self.end_ramp_accel,
            tolerance_mm: self.tolerance,
            round_corners: !self.keep_corners,
            blend_fine_mm: self.blend_fine,
            ..Params::default()
        }
    }

    /// The recorded log, if one is given.
    pub fn load_recorded(&self) -> Result<Option<recorded::Recorded>, Failure> {
        let log = self.recorded.as_deref().map(recorded::read);
        log.transpose().map_err(Failure::Input)
    }

    /// The lead and tilt of a tool set from normals.
    pub fn tip(&self) -> points_csv::ToolTip {
        points_csv::ToolTip {
            lead_deg: self.tip.lead_deg,
            tilt_deg: self.tip.tilt_deg,
            spin: self.tip.spin,
        }
    }

    /// The part: the file given, or the embedded hood. A lead or tilt needs a file with
    /// normals.
    pub fn load(&self) -> Result<LoadedPoints, Failure> {
        let tip = self.tip();
        tip.check().map_err(Failure::Input)?;
        let part = match &self.points {
            Some(p) => self.read.load(p, tip)?,
            None => hood::hood()
                .map_err(|e| Failure::Other(format!("the embedded hood is broken: {e}")))?,
        };
        if part.normals.is_none() && (tip.lead_deg, tip.tilt_deg) != (0.0, 0.0) {
            return Err(Failure::Input(format!(
                "{}: --lead-deg and --tilt-deg tip a tool set from surface normals, and this \
                 part gives quaternions (header x,y,z,nx,ny,nz for normals)",
                part.name
            )));
        }
        let part = self.over_the_column(self.with_moves(part)?);
        Ok(if self.tip.free_spin && part.normals.is_none() {
            part.free_spin(self.tip.spin)
        } else {
            part
        })
    }

    /// The command line wins over the part's `speed_mm_s` column, as it does over a
    /// file's other settings: `--speed` (or `--velocity`, the thesis's law) replaces it,
    /// with a warning that says so.
    fn over_the_column(&self, part: LoadedPoints) -> LoadedPoints {
        let flag = match (self.speed, self.velocity) {
            (Some(v), _) => format!("--speed {v}"),
            (None, Some(v)) => format!("--velocity {v}"),
            (None, None) => return part,
        };
        without_speed_column(part, &flag)
    }

    /// The part with `--moves` for every via-point, where it gives no `move` column.
    fn with_moves(&self, part: LoadedPoints) -> Result<LoadedPoints, Failure> {
        let Some(m) = self.tip.moves else {
            return Ok(part);
        };
        if !part.via.moves().is_empty() {
            return Err(Failure::Input(format!(
                "{}: --moves sets the move of a part without a move column, and this one has \
                 one: leave --moves out, or the column",
                part.name
            )));
        }
        part.with_moves(vec![m.into(); part.via.len()])
            .map_err(|e| Failure::Input(e.to_string()))
    }
}

/// `--moves`: how a whole part without a `move` column is reached.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum MovesArg {
    /// The spline through the points (the thesis's path).
    #[value(name = "S")]
    S,
    /// Straight lines from point to point.
    #[value(name = "L")]
    L,
}

impl From<MovesArg> for planner::Move {
    fn from(m: MovesArg) -> Self {
        match m {
            MovesArg::S => planner::Move::Smooth,
            MovesArg::L => planner::Move::Line,
        }
    }
}

#[derive(Args, Debug)]
pub struct PlanCmd {
    #[command(flatten)]
    pub plan: PlanArgs,
    /// Write the metrics as JSON ('-' for standard output).
    #[arg(long, value_name = "FILE")]
    pub json: Option<PathBuf>,
    /// Write the trajectory, one row a sample.
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    /// Write the joint path, one row a sample: t_s,a1_deg..a6_deg (the controller's axes).
    #[arg(long, value_name = "FILE.csv")]
    pub joints: Option<PathBuf>,
    /// The plan alone, without its joint path (the robot file's frames still go to the
    /// export).
    #[arg(long, conflicts_with_all = ["joints", "place", "auto_reorient"])]
    pub no_robot: bool,
    /// Write the C5G moni log the controller replays.
    #[arg(long, value_name = "FILE.log")]
    pub moni: Option<PathBuf>,
    /// Write the PDL2 program that replays the moni log (needs --moni).
    #[arg(long, value_name = "FILE.pdl")]
    pub pdl: Option<PathBuf>,
    /// Replace existing --moni, --pdl, --csv and --joints files.
    #[arg(long)]
    pub force: bool,
    /// The fastest safe plan: each re-orientation zone's frequency, the highest at which no
    /// joint exceeds its speed or acceleration limit in the zone; then the zones shaped by
    /// the robot (at the technological frequency, their speed held under each joint's
    /// limits along them), kept where no slower and no more samples over a limit.
    #[arg(long)]
    pub auto_reorient: bool,
    /// `auto`: search a placement of the part (its [uframe]) where the whole path is
    /// reachable, away from the wrist singularity and the ends of the joint ranges, with the
    /// most joint-speed margin; print it as a TOML block and plan with it.
    #[arg(long, value_enum, value_name = "MODE")]
    pub place: Option<PlaceMode>,
    #[command(flatten)]
    pub export: ExportArgs,
}

/// How `--place` chooses the part's placement.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum PlaceMode {
    /// Search it (robot::placement).
    Auto,
}

/// The export's options (thesis listing 4.1 values by default; the frames the robot's).
#[derive(Args, Debug, Clone)]
pub struct ExportArgs {
    #[command(flatten)]
    pub frames: FrameArgs,
    /// $RPL_DIR_PATH, where the controller finds the log.
    #[arg(long, value_name = "DIR", default_value = export::DEFAULT_RPL_DIR)]
    pub rpl_dir: String,
    /// The PDL2 program's name.
    #[arg(long, value_name = "NAME", default_value = export::DEFAULT_PROGRAM)]
    pub program: String,
    /// The safe joint pose of the first MOVE TO, j1..j6 in degrees.
    #[arg(
        long,
        value_name = "J1,..,J6",
        default_value = "0,0,-90,0,90,0",
        allow_hyphen_values = true
    )]
    pub safe_pose: JointPose,
    /// Unit of the Euler angles in the moni records (the published tooling: radians).
    #[arg(long, value_enum, default_value_t = AngleUnit::Rad)]
    pub record_angles: AngleUnit,
    /// The robot's file name in the moni header.
    #[arg(long, value_name = "NAME", default_value = crate::io::moni::DEFAULT_ROBOT_NAME)]
    pub robot_name: String,
}

impl ExportArgs {
    /// The options, with the frames of `robot` (the joint-space check's).
    pub fn options(&self, robot: &Robot) -> ExportOptions {
        ExportOptions {
            rpl_dir: self.rpl_dir.clone(),
            program: self.program.clone(),
            safe_pose: self.safe_pose,
            record_angles: self.record_angles,
            robot_name: self.robot_name.clone(),
            ..ExportOptions::default()
        }
        .with_frames(robot)
    }

    /// `robot` with the frames given on the command line in place of its file's.
    pub fn frame(&self, robot: &mut Robot) {
        self.frames.frame(robot);
    }
}

/// The frames given on the command line in place of the robot file's.
#[derive(Args, Debug, Clone, Default)]
pub struct FrameArgs {
    /// $TOOL as x,y,z,a,e,r (mm, ZYZ degrees): replaces the robot file's [tool] in the
    /// joint-space check and in the export alike.
    #[arg(long, value_name = "POS", allow_hyphen_values = true)]
    pub tool: Option<Pos>,
    /// $UFRAME as x,y,z,a,e,r (mm, ZYZ degrees): replaces the robot file's [uframe], in
    /// the check and the export.
    #[arg(long, value_name = "POS", allow_hyphen_values = true)]
    pub uframe: Option<Pos>,
    /// $BASE as x,y,z,a,e,r (mm, ZYZ degrees): the robot's base in the world (default
    /// the robot file's [base], or none), in the check and the export.
    #[arg(long, value_name = "POS", allow_hyphen_values = true)]
    pub base: Option<Pos>,
}

impl FrameArgs {
    /// `robot` with these frames in place of its file's.
    pub fn frame(&self, robot: &mut Robot) {
        if let Some(t) = self.tool {
            robot.tool = t;
        }
        if let Some(u) = self.uframe {
            robot.uframe = u;
        }
        if let Some(b) = self.base {
            robot.base = b;
        }
    }
}

impl clap::ValueEnum for AngleUnit {
    fn value_variants<'a>() -> &'a [Self] {
        &[AngleUnit::Rad, AngleUnit::Deg]
    }

    fn to_possible_value(&self) -> Option<clap::builder::PossibleValue> {
        Some(match self {
            AngleUnit::Rad => clap::builder::PossibleValue::new("rad")
                .help("Radians: the published tooling's reading"),
            AngleUnit::Deg => clap::builder::PossibleValue::new("deg"),
        })
    }
}

impl clap::ValueEnum for normal::Spin {
    fn value_variants<'a>() -> &'a [Self] {
        &[
            normal::Spin::Steady,
            normal::Spin::Tangent,
            normal::Spin::Robot,
        ]
    }

    fn to_possible_value(&self) -> Option<clap::builder::PossibleValue> {
        Some(match self {
            normal::Spin::Steady => clap::builder::PossibleValue::new("steady")
                .help("x kept as still as the z axes allow: a round torch or nozzle"),
            normal::Spin::Tangent => clap::builder::PossibleValue::new("tangent")
                .help("x along the path: a fan nozzle, a knife, a laser line"),
            normal::Spin::Robot => clap::builder::PossibleValue::new("robot").help(
                "steady, turned about z by the one angle that keeps the joints furthest \
                 within their limits (after --place)",
            ),
        })
    }
}

/// A failure with its exit status: bad input (2) or anything else (1).
#[derive(Debug)]
pub enum Failure {
    Input(String),
    Other(String),
    /// Standard output was closed (`pathtune plan | head`): end without a word.
    ClosedStdout,
    /// Stopped by Ctrl-C with what was done written (exit 130, as a shell reports SIGINT).
    Interrupted(String),
}

impl Failure {
    fn exit(&self) -> ExitCode {
        match self {
            Failure::Input(m) | Failure::Other(m) | Failure::Interrupted(m) => {
                // A closed stderr leaves nothing to tell.
                let _ = writeln!(std::io::stderr(), "pathtune: {m}");
            }
            Failure::ClosedStdout => {}
        }
        ExitCode::from(match self {
            Failure::Input(_) => 2,
            Failure::Other(_) => 1,
            Failure::ClosedStdout => 0,
            Failure::Interrupted(_) => 130,
        })
    }
}

impl From<atomic_write::WriteError> for Failure {
    fn from(e: atomic_write::WriteError) -> Self {
        match e {
            atomic_write::WriteError::Io { .. } => Failure::Other(e.to_string()),
            _ => Failure::Input(e.to_string()),
        }
    }
}

/// A warning on standard error: the run goes on.
pub(crate) fn warn(text: &str) {
    // A closed stderr leaves nothing to tell.
    let _ = writeln!(std::io::stderr(), "pathtune: warning: {text}");
}

/// Writes `text` to standard output: a closed pipe ends the run quietly, any other failure
/// (a full disk) is exit 1 with a message.
pub(crate) fn to_stdout(text: &[u8]) -> Result<(), Failure> {
    let mut out = std::io::stdout().lock();
    match out.write_all(text).and_then(|_| out.flush()) {
        Ok(()) => Ok(()),
        Err(e) if closed_pipe(&e) => Err(Failure::ClosedStdout),
        Err(e) => Err(Failure::Other(format!(
            "cannot write to standard output: {e}"
        ))),
    }
}

/// Plans `part` with `params`, timing it; a bad parameter or part is an input failure.
pub fn plan_part(part: &LoadedPoints, params: &Params) -> Result<Plan, Failure> {
    let start = Instant::now();
    let mut plan = planner::plan(&part.via, params).map_err(|e| match e {
        planner::PlanError::NotFinite { .. } => Failure::Other(part.describe(&e)),
        _ => Failure::Input(part.describe(&e)),
    })?;
    plan.set_plan_ms(start.elapsed().as_secs_f64() * 1e3);
    Ok(plan)
}

/// `--place auto`: searches a placement, applies it to `robot`, and says what it found.
fn place(part: &LoadedPoints, params: &Params, robot: &mut Robot) -> Result<String, Failure> {
    let first = plan_part(part, params)?;
    let placed = robot::placement::search(&first, robot).ok_or_else(|| {
        Failure::Input(format!(
            "{}: no placement within the robot's reach makes the whole path reachable",
            part.name
        ))
    })?;
    robot.uframe = placed.uframe;
    Ok(format!(
        "{}. Paste into the robot file (the export sets it as $UFRAME):\n{}",
        placed.describe(),
        placed.toml()
    ))
}

/// Writes every output the command names, files whole or not at all, then the one that
/// goes to standard output ("-"), if any, streamed in place of the table (a trajectory of
/// a million samples was held whole first, 190 MB); whether one did.
fn write_outputs(
    cmd: &PlanCmd,
    plan: &Plan,
    (robot, joints): (&Robot, Option<&robot::JointPath>),
    json: Option<Vec<u8>>,
) -> Result<bool, Failure> {
    let targets = export::Targets {
        moni: cmd.moni.clone(),
        pdl: cmd.pdl.clone(),
        csv: cmd.csv.clone(),
        joints: cmd.joints.clone(),
    };
    let options = cmd.export.options(robot);
    let files = export::file_writers(plan, joints, &options, export::now(), &targets).map_err(
        |e| match e {
            export::ExportError::Options(m) => Failure::Input(m),
            other => Failure::Other(other.to_string()),
        },
    )?;
    // At most one output is "-" (checked up front): it goes to standard output instead of
    // the table.
    let (mut stdout, mut files): (Vec<_>, Vec<_>) = files
        .into_iter()
        .partition(|(p, _)| output_paths::is_stdout(p));
    for (p, _) in &files {
        atomic_write::check(p, cmd.force)?;
    }
    if let (Some(path), Some(json)) = (&cmd.json, json) {
        let write: atomic_write::Writer<'_> =
            Box::new(move |w: &mut dyn std::io::Write| w.write_all(&json));
        if output_paths::is_stdout(path) {
            stdout.push((path.clone(), write));
        } else {
            files.push((path.clone(), write));
        }
    }
    interrupt::while_writing(|| atomic_write::write_streams(&files, true))?;
    let Some((_, write)) = stdout.first() else {
        return Ok(false);
    };
    let mut out = std::io::BufWriter::with_capacity(1 << 16, std::io::stdout().lock());
    match write(&mut out).and_then(|_| out.flush()) {
        Ok(()) => Ok(true),
        Err(e) if closed_pipe(&e) => Err(Failure::ClosedStdout),
        Err(e) => Err(Failure::Other(format!(
            "cannot write to standard output: {e}"
        ))),
    }
}

/// Whether `e`, or an error it wraps (the CSV writers' carry the pipe's inside theirs), is
/// a closed pipe.
fn closed_pipe(e: &std::io::Error) -> bool {
    use std::io::ErrorKind::BrokenPipe;
    if e.kind() == BrokenPipe {
        return true;
    }
    let mut cause = e.get_ref().map(|c| c as &(dyn std::error::Error + 'static));
    while let Some(c) = cause {
        let io = c.downcast_ref::<std::io::Error>().or_else(|| {
            match c.downcast_ref::<csv::Error>().map(|e| e.kind()) {
                Some(csv::ErrorKind::Io(io)) => Some(io),
                _ => None,
            }
        });
        if io.is_some_and(|io| io.kind() == BrokenPipe) {
            return true;
        }
        cause = c.source();
    }
    false
}

/// `--auto-reorient`: the zone search, then the zones shaped by the robot
/// ([`robot::shaping`]) from the parameters it chose; the shaped plan is kept where it
/// leaves no more samples over a limit and is no slower. The report in words, the
/// search's parameters, and the shaped plan if kept (else those parameters are planned).
fn auto_reorient(
    part: &LoadedPoints,
    params: &Params,
    robot: &Robot,
) -> Result<(String, Params, Option<robot::shaping::Shaped>), Failure> {
    let start = Instant::now();
    let describe = |e: planner::PlanError| Failure::Input(part.describe(&e));
    let auto = robot::auto_reorient::search(&part.via, params, robot).map_err(describe)?;
    let line = |i: usize| part.lines.get(i).copied().unwrap_or(0);
    let mut text = report::zones::zone_search(&auto, &line);
    let mut shaped = robot::shaping::shaped(&part.via, &auto.params, robot).map_err(describe)?;
    let kept = report::zones::shaped_is_kept(&auto, &shaped);
    text += &report::zones::shaped(&auto, &shaped, kept);
    if !kept {
        return Ok((text, auto.params, None));
    }
    shaped.plan.set_plan_ms(start.elapsed().as_secs_f64() * 1e3);
    Ok((text, auto.params, Some(shaped)))
}

fn run_plan(cmd: &PlanCmd) -> Result<(), Failure> {
    interrupt::exit_on_interrupt();
    check_outputs(cmd)?;
    let part = cmd.plan.load()?;
    let mut robot = cmd.plan.load_robot()?;
    part.frames.apply(&mut robot);
    cmd.export.frame(&mut robot);
    robot
        .check_pose("--safe-pose", &cmd.export.safe_pose.0)
        .map_err(Failure::Input)?;
    if cmd.moni.is_some() {
        crate::io::moni::period_ms(cmd.plan.ts).map_err(Failure::Input)?;
    }
    if cmd.no_robot && cmd.plan.tip.spin == normal::Spin::Robot {
        return Err(Failure::Input(
            "--spin robot turns the tool for the robot's joints, and --no-robot leaves them \
             out: give one or the other"
                .into(),
        ));
    }
    let mut params = check_plan_args(&cmd.plan, &part)?;
    let recorded = cmd.plan.load_recorded()?;
    let place_note = match cmd.place {
        Some(PlaceMode::Auto) => Some(place(&part, &params, &mut robot)?),
        None => None,
    };
    let (part, spin_note) = robot_spin(part, &cmd.plan, &params, &robot)?;
    let (auto_note, shaped) = if cmd.auto_reorient {
        let (note, chosen, shaped) = auto_reorient(&part, &params, &robot)?;
        params = chosen;
        (Some(note), shaped)
    } else {
        (None, None)
    };
    let (plan, joints) = match shaped {
        Some(s) => {
            let joints = robot::joint_path::with_bound(&s.plan, s.joints, &robot);
            (s.plan, Some(joints))
        }
        None => {
            let plan = plan_part(&part, &params)?;
            let joints = (!cmd.no_robot).then(|| robot::joint_path::solve_bounded(&plan, &robot));
            (plan, joints)
        }
    };
    let joints = joints.as_ref();
    let comparison = recorded
        .as_ref()
        .map(|r| {
            recorded::compare(&plan, &r.log).map_err(|e| Failure::Input(format!("{}: {e}", r.name)))
        })
        .transpose()?;
    for w in part
        .warnings
        .iter()
        .cloned()
        .chain(report::unreached_speeds(
            &plan,
            !part.via.speeds().is_empty(),
        ))
    {
        warn(&w);
    }
    let line = |i: usize| part.lines.get(i).copied().unwrap_or(0);
    let corners = report::corner_rows(&plan, &line);
    let json = cmd.json.as_ref().map(|_| {
        report::json(
            plan.metrics(),
            &corners,
            joints.map(|j| &j.metrics),
            comparison.as_ref(),
        )
        .into_bytes()
    });
    if write_outputs(cmd, &plan, (&robot, joints), json)? {
        return Ok(());
    }
    let mut text = report::table(&part.name, plan.params(), plan.metrics());
    text += &report::corner_lines(&corners, 8);
    text += &report::off_program_lines(&plan, &line, 8);
    if let Some(joints) = joints {
        text += &report::joint_table(&robot.name, &joints.metrics, plan.params().ts_s);
        text += &report::range_lines(&joints.metrics, &plan, &line);
    }
    text += &frames_note(&part, &cmd.export, cmd.place.is_some());
    if let (Some(r), Some(c)) = (&recorded, &comparison) {
        text += &report::recorded_table(r, c);
    }
    for note in [spin_note, auto_note, place_note].into_iter().flatten() {
        text += &note;
    }
    if let Some(joints) = joints.filter(|j| j.metrics.unreachable_samples > 0) {
        text += &unreachable_note(&part, &plan, joints);
    }
    to_stdout(text.as_bytes())
}

/// Which frames a robot program's plan used and whence (nothing for a via-point CSV):
/// the program's, the command line's flags over them, the robot file's where neither.
fn frames_note(part: &LoadedPoints, flags: &ExportArgs, placed: bool) -> String {
    if part.frames.is_empty() {
        return String::new();
    }
    let otherwise = |name: &str| match name {
        "$TOOL" => flags.frames.tool.map(|_| "--tool".to_string()),
        "$UFRAME" if placed => Some("--place auto".into()),
        "$UFRAME" => flags.frames.uframe.map(|_| "--uframe".to_string()),
        _ => flags.frames.base.map(|_| "--base".to_string()),
    };
    let mut text = String::from("\nFrames (the joint check's and the export's):\n");
    for l in part.frames.lines(&otherwise) {
        text += &format!("  {l}\n");
    }
    text
}

/// `--spin robot` on a part whose spin is free (normals, or `--free-spin`): its steady
/// frame turned by the angle [`robot::spin::choose`] finds for `robot` as placed; the part
/// as it is otherwise.
pub(super) fn robot_spin(
    part: LoadedPoints,
    args: &PlanArgs,
    params: &Params,
    robot: &Robot,
) -> Result<(LoadedPoints, Option<String>), Failure> {
    let free = part.normals.is_some() || args.tip.free_spin;
    if args.tip.spin != normal::Spin::Robot || !free {
        return Ok((part, None));
    }
    let (best, steady) = robot::spin::choose(&part.via, params, robot)
        .map_err(|e| Failure::Input(part.describe(&e)))?;
    let via = robot::spin::spun(&part.via, best.spin_deg)
        .map_err(|e| Failure::Input(part.describe(&e)))?;
    let note = best.describe(&steady);
    Ok((LoadedPoints { via, ..part }, Some(note)))
}

/// `--reorient-freq`: one value for every zone, or one a zone; anything else would be
/// ignored in part, silently.
fn check_zone_count(freqs: &[f64], part: &LoadedPoints) -> Result<(), Failure> {
    let zones = part.via.zones().len();
    let ok = freqs.is_empty() || (zones > 0 && (freqs.len() == 1 || freqs.len() == zones));
    if ok {
        return Ok(());
    }
    if zones == 0 {
        return Err(Failure::Input(format!(
            "--reorient-freq: {} has no re-orientation zone, so there is nothing to set \
             (a zone is a run of via-points whose region column says reorient)",
            part.name
        )));
    }
    Err(Failure::Input(format!(
        "--reorient-freq: {} values, but {} has {}: give one value for all of them{}",
        freqs.len(),
        part.name,
        counted(zones, "re-orientation zone"),
        if zones > 1 {
            format!(" or {zones}, one a zone in path order")
        } else {
            String::new()
        }
    )))
}

/// The outputs against each other and the inputs, before any work ([`output_paths`]).
fn check_outputs(cmd: &PlanCmd) -> Result<(), Failure> {
    let named = |list: Vec<(&'static str, &Option<PathBuf>)>| -> Vec<(&'static str, PathBuf)> {
        list.into_iter()
            .filter_map(|(f, p)| p.clone().map(|p| (f, p)))
            .collect()
    };
    let outputs = named(vec![
        ("--json", &cmd.json),
        ("--csv", &cmd.csv),
        ("--joints", &cmd.joints),
        ("--moni", &cmd.moni),
        ("--pdl", &cmd.pdl),
    ]);
    let companions = |ext: &str| cmd.plan.points.as_ref().map(|p| p.with_extension(ext));
    let (dat, var) = (companions("dat"), companions("var"));
    let mut inputs = named(vec![
        ("--points", &cmd.plan.points),
        ("the program's .dat", &dat),
        ("the program's .var", &var),
        ("--robot", &cmd.plan.robot),
        ("--recorded", &cmd.plan.recorded),
    ]);
    inputs.extend(robot_meshes(&cmd.plan.robot));
    output_paths::check(&as_refs(&outputs), &as_refs(&inputs), &["--moni"]).map_err(Failure::Input)
}

/// The meshes a robot file's `[meshes]` names, as inputs no output may replace (a bad
/// robot file gives none here: its own load says what is wrong with it).
pub(super) fn robot_meshes(robot: &Option<PathBuf>) -> Vec<(&'static str, PathBuf)> {
    const LABELS: [&str; 7] = [
        "--robot's [meshes] base",
        "--robot's [meshes] link1",
        "--robot's [meshes] link2",
        "--robot's [meshes] link3",
        "--robot's [meshes] link4",
        "--robot's [meshes] link5",
        "--robot's [meshes] link6",
    ];
    let Some(Ok(r)) = robot.as_deref().map(crate::io::robot_file::load) else {
        return Vec::new();
    };
    r.meshes
        .files()
        .iter()
        .zip(LABELS)
        .filter_map(|((_, f), label)| f.map(|f| (label, PathBuf::from(f))))
        .collect()
}

pub(super) fn as_refs<'a>(
    v: &'a [(&'static str, PathBuf)],
) -> Vec<(&'static str, &'a std::path::Path)> {
    v.iter().map(|(f, p)| (*f, p.as_path())).collect()
}

/// Which via-point lines the unreachable samples lie between, and what to do.
fn unreachable_note(part: &LoadedPoints, plan: &Plan, joints: &robot::JointPath) -> String {
    let line = |i: usize| part.lines.get(i).copied().unwrap_or(0);
    let runs: Vec<String> =
        robot::joint_path::runs(joints.reachable.len(), |k| !joints.reachable[k])
            .into_iter()
            .map(|(first, last)| {
                let (a, b) = plan.via_span(first, last);
                format!(
                    "{:.3}-{:.3} s (via-point lines {}-{})",
                    plan.samples()[first].t_s,
                    plan.samples()[last].t_s,
                    line(a),
                    line(b)
                )
            })
            .collect();
    let shown = runs.len().min(8);
    let n = joints.metrics.unreachable_samples;
    format!(
        "{} {} out of the robot's reach: {}{}. The part must move: try --place auto.\n",
        counted(n, "sample"),
        if n == 1 { "is" } else { "are" },
        runs[..shown].join(", "),
        if runs.len() > shown { ", ..." } else { "" }
    )
}

/// Checks the parameters before a window or render starts, so a bad one is exit 2.
/// The plan options' checks every entry point makes before any work: the parameters'
/// ranges and the zone frequencies' count against the part.
pub(crate) fn check_plan_args(args: &PlanArgs, part: &LoadedPoints) -> Result<Params, Failure> {
    let mut params = args.params();
    if let Some(note) = default_speed(args, part, &mut params) {
        warn(&note);
    }
    params
        .validate()
        .map_err(|e| Failure::Input(e.to_string()))?;
    check_zone_count(&args.reorient_freq, part)?;
    Ok(params)
}

/// A part read from a file that gives no speed (no `--speed`, no `--velocity`, no
/// `speed_mm_s` column, or one whose first cell is empty, up to its first speed) runs at [`planner::params::DEFAULT_PROCESS_SPEED_MM_S`]: the thesis's
/// cruise follows the closest pair of via-points, which a program's spacing does not mean.
/// The embedded hood keeps the thesis's Test 1. Returns the notice that says so.
pub(crate) fn default_speed(
    args: &PlanArgs,
    part: &LoadedPoints,
    params: &mut Params,
) -> Option<String> {
    // A speed column whose first cells are empty leaves the stretch before its first speed
    // to the default as well.
    let first = part.via.speeds().first().is_some_and(Option::is_some);
    let given = args.speed.is_some() || args.velocity.is_some() || first;
    if given || args.points.is_none() || args.raw {
        return None;
    }
    let v = planner::params::DEFAULT_PROCESS_SPEED_MM_S;
    params.speed_mm_s = Some(v);
    let what = if part.via.speeds().is_empty() {
        "the part gives no speed: it runs"
    } else {
        "the part's speed_mm_s column is empty at its start: it runs there"
    };
    Some(format!(
        "{}: {what} at the default process speed of {v} mm/s (--speed MM_S to set one, \
         --velocity for the thesis's cruise of (3.28))",
        part.name
    ))
}

fn run_moni_info(file: &std::path::Path) -> Result<(), Failure> {
    let bytes = crate::io::input_file::read_moni(file, crate::io::input_file::MONI_CAP)
        .map_err(|e| Failure::Input(format!("{}: {e}", file.display())))?;
    let log = crate::io::moni::decode(&bytes)
        .map_err(|e| Failure::Input(format!("{}: {e}", file.display())))?;
    to_stdout(export::info::describe(&file.display().to_string(), &bytes, &log).as_bytes())
}

/// Parses the command line and runs it.
pub fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    let result = match &cli.command {
        Some(Command::Plan(cmd)) => run_plan(cmd),
        #[cfg(feature = "gui")]
        Some(Command::Render(cmd)) => window::run_render(cmd),
        Some(Command::MoniInfo { file }) => run_moni_info(file),
        Some(Command::Import(cmd)) => import::run_import(cmd),
        Some(Command::Sweep(cmd)) => sweep::run_sweep(cmd),
        #[cfg(feature = "gui")]
        None => window::run_window(&cli.plan, &cli.view),
        #[cfg(not(feature = "gui"))]
        None => Err(Failure::Input(
            "this pathtune was built without its window (the `gui` feature): run `pathtune plan`, or build with the default features".into(),
        )),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(f) => f.exit(),
    }
}
