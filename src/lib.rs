//! pathtune: plan and tune, by eye, the path and tool orientation of an industrial robot
//! doing a continuous process. The planner is pure ([`planner`]); files, the command line,
//! the window and the exporters sit around it.

#[cfg(feature = "gui")]
pub mod app;
pub mod cli;
pub mod export;
pub mod frames;
#[cfg(feature = "gui")]
pub mod headless;
pub mod io;
pub mod planner;
pub mod process;
pub mod recorded;
#[cfg(feature = "gui")]
pub mod render;
pub mod report;
pub mod robot;
pub mod words;
