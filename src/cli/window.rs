//! The window and its off-screen render from the command line (the `gui` feature):
//! `pathtune` with no subcommand and `pathtune render`.

use std::path::PathBuf;

use clap::Args;

use super::{Failure, PlanArgs, check_plan_args, to_stdout, warn};
use crate::app::settings::PlotTab;
use crate::app::{self, StartOptions};
use crate::headless;
use crate::io::{atomic_write, output_paths};
use crate::planner::Params;

/// What the window and its render show besides the plan.
#[derive(Args, Debug, Clone, Default)]
pub struct ViewArgs {
    /// The part's surface: a triangle mesh (STL, binary or ASCII, or OBJ) in the
    /// via-points' frame and unit (mm), drawn under the path.
    #[arg(long = "part", value_name = "FILE")]
    pub surface: Option<PathBuf>,
}

impl ViewArgs {
    fn load_surface(&self) -> Result<Option<crate::io::mesh::TriMesh>, Failure> {
        let mesh = self.surface.as_deref().map(crate::io::mesh::load);
        mesh.transpose().map_err(|e| Failure::Input(e.to_string()))
    }
}

#[derive(Args, Debug)]
pub struct RenderCmd {
    #[command(flatten)]
    pub plan: PlanArgs,
    #[command(flatten)]
    pub view: ViewArgs,
    /// The instant shown, s from the plan's start: the arm posed there, the plots' cursor
    /// on it (default 0).
    #[arg(long, value_name = "S", allow_negative_numbers = true)]
    pub at: Option<f64>,
    /// The PNG to write.
    #[arg(long, value_name = "FILE.png")]
    pub out: PathBuf,
    /// Replace the PNG if it exists, as plan and sweep replace their outputs.
    #[arg(long)]
    pub force: bool,
    /// Width in pixels.
    #[arg(long, default_value_t = 1280, value_parser = clap::value_parser!(u32).range(320..=7680))]
    pub width: u32,
    /// Height in pixels.
    #[arg(long, default_value_t = 800, value_parser = clap::value_parser!(u32).range(240..=4320))]
    pub height: u32,
    /// The plot shown in the bottom panel.
    #[arg(long, value_enum, default_value_t = PlotTab::Speed)]
    pub plot: PlotTab,
    /// Leave out the curvature arrows (they scale with the part by default).
    #[arg(long)]
    pub no_arrows: bool,
    /// Leave out the tool frames along the path.
    #[arg(long)]
    pub no_frames: bool,
    /// Leave out the arm.
    #[arg(long)]
    pub no_robot: bool,
}

// clap stays in the command line: the window's enums get their command-line spellings here
// (kebab-case, as clap's derive would give them).
impl clap::ValueEnum for PlotTab {
    fn value_variants<'a>() -> &'a [Self] {
        &PlotTab::ALL
    }

    fn to_possible_value(&self) -> Option<clap::builder::PossibleValue> {
        Some(clap::builder::PossibleValue::new(match self {
            PlotTab::Speed => "speed",
            PlotTab::Error => "error",
            PlotTab::Quaternions => "quaternions",
            PlotTab::QuaternionVelocity => "quaternion-velocity",
            PlotTab::Euler => "euler",
            PlotTab::Acceleration => "acceleration",
            PlotTab::JointSpeed => "joint-speed",
            PlotTab::Deviation => "deviation",
            PlotTab::TradeOffs => "trade-offs",
        }))
    }
}

fn start_options(
    args: &PlanArgs,
    view: &ViewArgs,
    ephemeral: bool,
) -> Result<StartOptions, Failure> {
    let part = args.load()?;
    for w in &part.warnings {
        warn(w);
    }
    let params = check_plan_args(args, &part)?;
    let mut robot = args.load_robot()?;
    part.frames.apply(&mut robot);
    let (part, spin_note) = super::robot_spin(part, args, &params, &robot)?;
    if let Some(note) = spin_note {
        eprint!("{note}");
    }
    // The window keeps the remembered parameters unless the command line changed one.
    let params = (ephemeral || params != Params::default()).then_some(params);
    let robot = Some(robot);
    Ok(StartOptions {
        part,
        params,
        ephemeral,
        plot_tab: None,
        show_arrows: None,
        show_frames: None,
        show_robot: None,
        robot,
        recorded: args.load_recorded()?,
        surface: view.load_surface()?,
        at_s: None,
        plan_seconds: None,
    })
}

/// Refuses an instant outside the plan of `start`: `--at` must lie within 0 and its end.
fn check_at(at: f64, start: &StartOptions) -> Result<(), Failure> {
    let bad = |why: String| Failure::Input(format!("--at {}: {why}", crate::words::bounded(at)));
    if !(at.is_finite() && at >= 0.0) {
        return Err(bad(
            "the instant must be a time >= 0 s from the plan's start".into(),
        ));
    }
    let params = start.params.clone().unwrap_or_default();
    // A plan that fails is shown as the window shows it, with its error.
    if let Ok(plan) = crate::planner::plan(&start.part.via, &params) {
        let end = plan.samples().last().map_or(0.0, |s| s.t_s);
        if at > end {
            return Err(bad(format!("past the plan's end: valid 0..{end:.3} s")));
        }
    }
    Ok(())
}

pub(super) fn run_render(cmd: &RenderCmd) -> Result<(), Failure> {
    super::interrupt::exit_on_interrupt();
    // Mesa's Vulkan driver prints "XDG_RUNTIME_DIR is invalid or not set" twice when it
    // probes for a Wayland display it will not use; any value quiets it.
    if std::env::var_os("XDG_RUNTIME_DIR").is_none() {
        // SAFETY: the command line runs on one thread until the renderer starts below.
        unsafe { std::env::set_var("XDG_RUNTIME_DIR", std::env::temp_dir()) };
    }
    let inputs: Vec<(&str, &std::path::Path)> = [
        ("--points", &cmd.plan.points),
        ("--robot", &cmd.plan.robot),
        ("--recorded", &cmd.plan.recorded),
        ("--part", &cmd.view.surface),
    ]
    .into_iter()
    .filter_map(|(f, p)| p.as_deref().map(|p| (f, p)))
    .collect();
    let meshes = super::robot_meshes(&cmd.plan.robot);
    let inputs: Vec<(&str, &std::path::Path)> = inputs
        .into_iter()
        .chain(meshes.iter().map(|(f, p)| (*f, p.as_path())))
        .collect();
    output_paths::check(&[("--out", cmd.out.as_path())], &inputs, &["--out"])
        .map_err(Failure::Input)?;
    // A folder (or a file that cannot be) refused before the render's work.
    atomic_write::check(&cmd.out, cmd.force)?;
    let start = StartOptions {
        plot_tab: Some(cmd.plot),
        show_arrows: Some(!cmd.no_arrows),
        show_frames: Some(!cmd.no_frames),
        show_robot: Some(!cmd.no_robot),
        at_s: cmd.at,
        ..start_options(&cmd.plan, &cmd.view, true)?
    };
    if let Some(at) = cmd.at {
        check_at(at, &start)?;
    }
    let png = headless::render_png(start, cmd.width, cmd.height)
        .map_err(|e| Failure::Other(e.to_string()))?;
    super::interrupt::while_writing(|| atomic_write::write(&cmd.out, &png, true))?;
    to_stdout(format!("wrote {}\n", cmd.out.display()).as_bytes())
}

pub(super) fn run_window(args: &PlanArgs, view: &ViewArgs) -> Result<(), Failure> {
    let start = start_options(args, view, false)?;
    app::run_window(start).map_err(|e| Failure::Other(format!("cannot open the window: {e}")))
}
