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

#[derive(Args, Debug)]
pub struct RenderCmd {
    #[command(flatten)]
    pub plan: PlanArgs,
    /// The PNG to write.
    #[arg(long, value_name = "FILE.png")]
    pub out: PathBuf,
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

fn start_options(args: &PlanArgs, ephemeral: bool) -> Result<StartOptions, Failure> {
    let part = args.load()?;
    for w in &part.warnings {
        warn(w);
    }
    let params = check_plan_args(args, &part)?;
    // The window keeps the remembered parameters unless the command line changed one.
    let params = (ephemeral || params != Params::default()).then_some(params);
    let robot = Some(args.load_robot()?);
    Ok(StartOptions {
        part,
        params,
        ephemeral,
        plot_tab: None,
        show_arrows: None,
        show_frames: None,
        robot,
        recorded: args.load_recorded()?,
    })
}

pub(super) fn run_render(cmd: &RenderCmd) -> Result<(), Failure> {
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
    ]
    .into_iter()
    .filter_map(|(f, p)| p.as_deref().map(|p| (f, p)))
    .collect();
    output_paths::check(&[("--out", cmd.out.as_path())], &inputs, &["--out"])
        .map_err(Failure::Input)?;
    // A folder (or a file that cannot be) refused before the render's work.
    atomic_write::check(&cmd.out, true)?;
    let start = StartOptions {
        plot_tab: Some(cmd.plot),
        show_arrows: Some(!cmd.no_arrows),
        show_frames: Some(!cmd.no_frames),
        ..start_options(&cmd.plan, true)?
    };
    headless::render_to_file(start, cmd.width, cmd.height, &cmd.out)
        .map_err(|e| Failure::Other(e.to_string()))?;
    to_stdout(format!("wrote {}\n", cmd.out.display()).as_bytes())
}

pub(super) fn run_window(args: &PlanArgs) -> Result<(), Failure> {
    let start = start_options(args, false)?;
    app::run_window(start).map_err(|e| Failure::Other(format!("cannot open the window: {e}")))
}
