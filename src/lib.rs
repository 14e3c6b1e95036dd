//! pathtune: plan and tune, by eye, the path and tool orientation of an industrial robot
//! doing a continuous process. The planner is pure ([`planner`]); files, the command line,
//! the window and the exporters sit around it.

pub mod app;
pub mod atomic_write;
pub mod cli;
pub mod export;
pub mod frames;
pub mod headless;
pub mod hood;
pub mod input_file;
pub mod joint_csv;
pub mod output_paths;
pub mod planner;
pub mod points_csv;
pub mod process;
pub mod recorded;
pub mod render;
pub mod report;
pub mod robot;
pub mod trajectory_csv;
pub mod words;
