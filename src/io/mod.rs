//! Files in and out, every format and every access: the via-point and normals CSV, the
//! robot file, the moni log (reader and writer), the trajectory and joint CSV, the part's
//! surface mesh (STL, OBJ), capped reading, atomic writes and the checks on output paths,
//! and the embedded hood.
//!
//! The layer sits above the pure core (`planner`, `frames`, `robot`) and below what uses
//! files (`export`, `recorded`, the command line and the window); `tests/layers.rs` holds it
//! there.

pub mod atomic_write;
pub mod hood;
pub mod input_file;
pub mod joint_csv;
pub mod mesh;
pub mod moni;
pub mod output_paths;
pub mod part_frames;
pub mod points_csv;
pub mod program;
pub mod robot_file;
pub mod trajectory_csv;
