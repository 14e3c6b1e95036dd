//! pathtune: plan and tune, by eye, the path and tool orientation of an industrial robot
//! doing a continuous process (sealing, welding, painting). It implements, and goes beyond,
//! the off-line planner of the master's thesis *An Off-line Optimized Planner for the
//! Generation of Path and Orientation of Industrial Robots* (Politecnico di Torino, Master's
//! Degree in Mechatronic Engineering; `docs/README.md` says what is known of it). "The
//! thesis" in these docs is that work; (3.28) and A.6 are its equations and listings.
//!
//! # Layers
//!
//! Lowest first; each uses only those below it (`tests/layers.rs` checks the `use` lines,
//! `docs/layout.md` draws them):
//!
//! - [`planner`] and [`frames`]: pure maths, no files, clocks, UI or GPU. [`planner::plan`]
//!   turns via-points and [`planner::Params`] into a [`planner::Plan`].
//! - [`robot`]: the arm (OPW kinematics), the joint path of a plan, the zone search, the
//!   zones shaped by the joints, the time-optimal bound and the placement; pure too.
//! - [`sweep`]: many plans over a grid of parameters and their Pareto front; pure.
//! - [`io`]: every file format and file access (via-point CSV, robot file, moni log,
//!   trajectory and joint CSV, atomic writes), and the embedded hood.
//! - [`export`] (the C5G moni log and PDL2 program), [`recorded`] (a controller's log
//!   against the plan), [`report`] (the tables and JSON).
//! - `render`, `app` and `headless` (the window, with the `gui` feature), and [`cli`].
//!
//! # As a library
//!
//! Without the window's stack (`default-features = false`, or `--no-default-features`),
//! the planner, frames, robot, io, export and report build alone. Planning the embedded
//! hood at 150 mm/s and checking it on the default arm (`examples/plan_hood.rs`):
//!
//! ```
//! use pathtune::io::{hood, robot_file};
//! use pathtune::planner::{self, Params};
//! use pathtune::robot::joint_path;
//!
//! let part = hood::hood()?;
//! let params = Params { speed_mm_s: Some(150.0), ..Params::default() };
//! let plan = planner::plan(&part.via, &params)?;
//! let joints = joint_path::solve(&plan, &robot_file::nj130()?);
//! assert!((plan.metrics().cruise_velocity_m_s - 0.150).abs() < 0.001);
//! assert_eq!(joints.q.len(), plan.samples().len());
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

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
pub mod sweep;
pub mod words;
