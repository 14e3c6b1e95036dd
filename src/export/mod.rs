//! What the robot replays: the C5G moni log, its PDL2 program, the trajectory CSV and the
//! joint CSV, written together, whole or not at all.

pub mod info;
pub mod pdl;

use crate::frames::{JointPose, Pos};
use std::path::{Path, PathBuf};

use crate::io::atomic_write::{self, WriteError, Writer};
use crate::io::moni;
pub use crate::io::moni::{AngleUnit, MoniLog, Stamp};
use crate::planner::Plan;
use crate::robot::JointPath;
use std::io::Write;

/// Default replay directory of listing 4.1.
pub const DEFAULT_RPL_DIR: &str = "UD:\\\\usr\\\\Prova_1";
/// Default program name of listing 4.1.
pub const DEFAULT_PROGRAM: &str = "Test_2";
/// Default safe joint pose of listing 4.1, degrees.
pub const DEFAULT_SAFE_POSE: [f64; 6] = [0.0, 0.0, -90.0, 0.0, 90.0, 0.0];

/// The export's options; defaults are the thesis's listing 4.1.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default)]
pub struct ExportOptions {
    pub base: Pos,
    pub tool: Pos,
    pub uframe: Pos,
    /// `$RPL_DIR_PATH`: where the controller finds the log.
    pub rpl_dir: String,
    /// `$RPL_SPD_OVR`, percent.
    pub speed_override: u32,
    pub program: String,
    pub safe_pose: JointPose,
    pub record_angles: AngleUnit,
    pub robot_name: String,
}

impl Default for ExportOptions {
    fn default() -> Self {
        Self {
            base: Pos::default(),
            tool: Pos::default(),
            uframe: Pos::default(),
            rpl_dir: DEFAULT_RPL_DIR.into(),
            speed_override: 100,
            program: DEFAULT_PROGRAM.into(),
            safe_pose: JointPose(DEFAULT_SAFE_POSE),
            record_angles: AngleUnit::Rad,
            robot_name: moni::DEFAULT_ROBOT_NAME.into(),
        }
    }
}

/// Why an export failed.
#[derive(Debug, thiserror::Error)]
pub enum ExportError {
    #[error("{0}")]
    Options(String),
    #[error(transparent)]
    Write(#[from] WriteError),
}

impl ExportOptions {
    /// These options with the frames the joint-space figures were checked with: the
    /// robot's $BASE, $UFRAME (the part's placement) and $TOOL, so that the program
    /// replays the motion that was checked.
    pub fn with_frames(&self, robot: &crate::robot::Robot) -> ExportOptions {
        ExportOptions {
            base: robot.base,
            tool: robot.tool,
            uframe: robot.uframe,
            ..self.clone()
        }
    }

    /// Checks what would make a program the controller refuses.
    pub fn validate(&self) -> Result<(), ExportError> {
        let ok_ident = self
            .program
            .chars()
            .next()
            .is_some_and(|c| c.is_ascii_alphabetic())
            && self
                .program
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_')
            && self.program.len() <= 32;
        if !ok_ident {
            let shown: String = self.program.chars().take(40).collect();
            let more = if self.program.chars().count() > 40 {
                format!("... ({} bytes)", self.program.len())
            } else {
                String::new()
            };
            return Err(ExportError::Options(format!(
                "program name `{}{more}`: a PDL2 name starts with a letter and has at most 32 letters, digits or '_'",
                shown.escape_debug()
            )));
        }
        if self.rpl_dir.contains('\'') || self.rpl_dir.contains('\n') {
            return Err(ExportError::Options(
                "replay directory: no quote or line break allowed".into(),
            ));
        }
        if self.speed_override == 0 || self.speed_override > 100 {
            return Err(ExportError::Options(format!(
                "speed override {}: valid range 1..100 %",
                self.speed_override
            )));
        }
        if self.robot_name.len() > moni::NAME_LEN {
            return Err(ExportError::Options(format!(
                "robot name: at most {} bytes",
                moni::NAME_LEN
            )));
        }
        Ok(())
    }
}

/// The pose of sample `k` as a POS with its angles `zyz_deg`, wrapped into (-180, 180]
/// (the records keep them unwrapped; a single pose reads better wrapped).
fn pose_at(plan: &Plan, zyz_deg: [f64; 3], k: usize) -> Pos {
    let wrap = |a: f64| {
        let w = a - 360.0 * (a / 360.0).round();
        if w <= -180.0 { w + 360.0 } else { w }
    };
    Pos {
        xyz_mm: plan.samples()[k].pos_mm,
        zyz_deg: zyz_deg.map(wrap),
    }
}

/// The moni log of a plan.
pub fn moni_log(plan: &Plan, opts: &ExportOptions, stamp: Stamp) -> MoniLog {
    MoniLog {
        records: moni_records(plan, opts).collect(),
        ..moni_header(plan, opts, stamp)
    }
}

/// A plan's moni records as they are made: each sample's position, its continuous ZYZ
/// angles in the unit the options ask, and its speed.
pub fn moni_records<'a>(plan: &'a Plan, opts: &ExportOptions) -> moni::Records<'a> {
    let unit = opts.record_angles;
    Box::new(
        plan.samples()
            .iter()
            .zip(angles_deg(plan))
            .map(move |(s, a)| moni::Record {
                xyz_mm: s.pos_mm.map(|v| v as f32),
                // From the degrees, as the poses are (a record is an f32 either way).
                angles: match unit {
                    AngleUnit::Rad => a.map(|d| d.to_radians() as f32),
                    AngleUnit::Deg => a.map(|d| d as f32),
                },
                config: 0,
                digital_inputs: [0; 4],
                general_override: 1.0,
                speed_m_s: s.speed_m_s as f32,
            }),
    )
}

/// The moni log of a plan without its records: the header, its first and last poses found
/// in one pass over the angles.
fn moni_header(plan: &Plan, opts: &ExportOptions, stamp: Stamp) -> MoniLog {
    let n = plan.samples().len();
    let mut degrees = angles_deg(plan);
    let first = degrees.next().unwrap_or_default();
    let last = degrees.last().unwrap_or(first);
    // Exports check the period first ([`moni::period_ms`]); a log made straight from a plan
    // with another sampling time carries the nearest.
    let period_ms = moni::period_ms(plan.params().ts_s)
        .unwrap_or_else(|_| (plan.params().ts_s * 1000.0).round().clamp(1.0, 127.0) as i8);
    // Stop time: the start plus the duration.
    let [h, m, sec, hs] = stamp.time.map(u64::from);
    let stop_hs = (h * 360_000
        + m * 6000
        + sec * 100
        + hs
        + (plan.metrics().total_time_s * 100.0).round() as u64)
        % 8_640_000;
    let stop = [
        (stop_hs / 360_000) as u8,
        (stop_hs / 6000 % 60) as u8,
        (stop_hs / 100 % 60) as u8,
        (stop_hs % 100) as u8,
    ];
    MoniLog {
        period_ms,
        axis_mask: 63,
        mode: 32,
        decimation: 1,
        version: 25,
        versions: [1, 1, 3, 1, 1, 0],
        date: [stamp.date[0], stamp.date[1], stamp.date[2], 0],
        start_time: stamp.time,
        stop_time: stop,
        positions: [
            (opts.base, 0),
            (opts.uframe, 0),
            (opts.tool, 0),
            (pose_at(plan, first, 0), 0),
            (pose_at(plan, last, n - 1), 0),
        ],
        start_speed_m_s: plan.samples()[0].speed_m_s as f32,
        max_speed_m_s: plan.metrics().max_velocity_m_s as f32,
        end_speed_m_s: plan.samples()[n - 1].speed_m_s as f32,
        checksum: 0,
        robot_name: opts.robot_name.clone(),
        records: Vec::new(),
    }
}

/// Each sample's continuous ZYZ angles, degrees, as they are made.
fn angles_deg(plan: &Plan) -> impl Iterator<Item = [f64; 3]> + '_ {
    crate::frames::euler::zyz_continuous(plan.samples().iter().map(|s| s.quat))
        .map(|a| a.map(f64::to_degrees))
}

/// Files to write; the PDL program names the moni log by its file name.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Targets {
    pub moni: Option<PathBuf>,
    pub pdl: Option<PathBuf>,
    pub csv: Option<PathBuf>,
    /// The joint CSV (needs the plan's joint path).
    pub joints: Option<PathBuf>,
}

/// A writer of every target ([`atomic_write::Writer`]: each file made as it is written);
/// `joints` is the plan's joint path, needed for the joint CSV. Every option is checked
/// here, before anything is written.
pub fn file_writers<'a>(
    plan: &'a Plan,
    joints: Option<&'a JointPath>,
    opts: &'a ExportOptions,
    stamp: Stamp,
    targets: &Targets,
) -> Result<Vec<(PathBuf, Writer<'a>)>, ExportError> {
    opts.validate()?;
    let mut files = Vec::new();
    if targets.moni.is_some() {
        moni::period_ms(plan.params().ts_s).map_err(ExportError::Options)?;
    }
    if let Some(p) = &targets.moni {
        let write = move |w: &mut dyn Write| {
            let records = || moni_records(plan, opts);
            let count = plan.samples().len();
            moni::encode_streamed(&moni_header(plan, opts, stamp), count, &records, w)
        };
        files.push((p.clone(), Box::new(write) as Writer));
    }
    if let Some(p) = &targets.pdl {
        let Some(log) = &targets.moni else {
            return Err(ExportError::Options(
                "the PDL program replays a moni log: give its file too (--moni)".into(),
            ));
        };
        let log_name = log
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        // A PDL2 string literal cannot hold a quote, a line break or other control
        // characters: the name goes into `REPLAY '...'` as it is.
        if log_name.is_empty()
            || log_name
                .chars()
                .any(|c| c == '\'' || c.is_control() || c == '\u{fffd}')
        {
            return Err(ExportError::Options(format!(
                "--moni file name {:?}: the PDL program replays it by name, and a PDL2 string cannot hold quotes, line breaks or control characters",
                log_name
            )));
        }
        // The first sample's angles start the continuous sequence: no need for the rest.
        let first_deg = angles_deg(plan).next().unwrap_or_default();
        let first = pose_at(plan, first_deg, 0);
        let text = pdl::program(opts, &first, &log_name);
        let write = move |w: &mut dyn Write| w.write_all(text.as_bytes());
        files.push((p.clone(), Box::new(write) as Writer));
    }
    if let Some(p) = &targets.csv {
        let write = move |w: &mut dyn Write| {
            crate::io::trajectory_csv::write_to(plan, w).map_err(std::io::Error::other)
        };
        files.push((p.clone(), Box::new(write) as Writer));
    }
    if let Some(p) = &targets.joints {
        let jp = joints.ok_or_else(|| {
            ExportError::Options("the joint CSV needs the plan's joint path (a robot)".into())
        })?;
        let write = move |w: &mut dyn Write| {
            crate::io::joint_csv::write_to(plan, jp, w).map_err(std::io::Error::other)
        };
        files.push((p.clone(), Box::new(write) as Writer));
    }
    Ok(files)
}

/// Writes every target whole or not at all; an existing file is replaced only if
/// `overwrite`. Returns each file with its size in bytes.
pub fn export(
    plan: &Plan,
    joints: Option<&JointPath>,
    opts: &ExportOptions,
    stamp: Stamp,
    targets: &Targets,
    overwrite: bool,
) -> Result<Vec<(PathBuf, u64)>, ExportError> {
    let files = file_writers(plan, joints, opts, stamp, targets)?;
    let sizes = atomic_write::write_streams(&files, overwrite)?;
    Ok(files.into_iter().map(|(p, _)| p).zip(sizes).collect())
}

/// The stamp of now, UTC.
pub fn now() -> Stamp {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0.0, |d| d.as_secs_f64());
    Stamp::from_unix(secs)
}

/// The target paths in `dir` for a base name: BASE.log, BASE.pdl, BASE.csv and, with
/// `joints`, BASE_joints.csv.
pub fn targets_in(dir: &Path, base: &str, joints: bool) -> Targets {
    Targets {
        moni: Some(dir.join(format!("{base}.log"))),
        pdl: Some(dir.join(format!("{base}.pdl"))),
        csv: Some(dir.join(format!("{base}.csv"))),
        joints: joints.then(|| dir.join(format!("{base}_joints.csv"))),
    }
}
