//! The window's rendering. The 3-D view: a camera, a list of segments, and one wgpu
//! pipeline drawn through an egui_wgpu paint callback; it knows nothing of plans: the app
//! turns a plan into [`Segment`]s ([`crate::app::scene`]) and hands them over with a camera.
//! The panels: egui's meshes through our own pipeline ([`ui_meshes`]).

pub mod camera;
mod gpu;
pub mod lines;
pub mod ui_meshes;

pub use camera::OrbitCamera;
pub use lines::{LineRenderer, Segment, ViewCallback};
