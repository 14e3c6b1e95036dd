//! The window's rendering. The 3-D view: a camera, a list of segments drawn by the line
//! pipeline over the solids (the arm, the part's surface: shaded triangles with depth,
//! [`solids`]), through one egui_wgpu paint callback; it knows nothing of plans or robots:
//! the app turns them into [`Segment`]s and [`SolidVertex`]es ([`crate::app::scene`],
//! [`crate::app::arm`]) and hands them over with a camera.
//! The panels: egui's meshes through our own pipeline ([`ui_meshes`]).

pub mod camera;
mod gpu;
pub mod lines;
pub mod solids;
pub mod ui_meshes;

pub use camera::OrbitCamera;
pub use lines::{LineRenderer, Segment, ViewCallback};
pub use solids::{SolidVertex, SolidsFrame};
