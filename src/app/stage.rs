//! The 3-D view's panel: the path's view with the arm and the part's surface under it, the
//! joint table and the base's frame over it, and the playback's timeline beneath.

use std::path::Path;
use std::sync::Arc;

use super::arm::{self, ArmPose};
use super::settings::PathColour;
use super::{App, playback, scene, view3d};
use crate::io::mesh::TriMesh;
use crate::render::solids::triangle;
use crate::render::{SolidVertex, SolidsFrame};

/// The part's surface colour: a steel grey, darker than the arm.
pub const SURFACE_COLOUR: egui::Color32 = egui::Color32::from_rgb(118, 128, 142);

/// A loaded part surface and its triangles as drawn.
pub(super) struct Surface {
    mesh: Arc<TriMesh>,
    vertices: Arc<Vec<SolidVertex>>,
    generation: u64,
}

/// The arm's meshes, loaded once for what its robot file names, `[meshes]` and `[chain]`
/// (a placement found makes a new robot with the same files: they are not read again).
pub(super) type LoadedLinks = (
    (crate::robot::LinkMeshes, Option<crate::robot::chain::Chain>),
    Arc<arm::LinkMeshes>,
);

/// The arm as drawn: the pose, the robot it is of, its triangles.
pub(super) struct ArmSolids {
    pose: ArmPose,
    robot: Arc<crate::robot::Robot>,
    vertices: Arc<Vec<SolidVertex>>,
    generation: u64,
}

impl App {
    /// Shows `mesh` as the part's surface.
    pub(super) fn set_surface(&mut self, mesh: TriMesh) {
        let vertices: Vec<SolidVertex> = mesh
            .triangles
            .iter()
            .flat_map(|t| triangle(*t, SURFACE_COLOUR))
            .collect();
        self.solids_generation += 1;
        self.surface = Some(Surface {
            mesh: Arc::new(mesh),
            vertices: Arc::new(vertices),
            generation: self.solids_generation,
        });
        self.settings.show_surface = true;
    }

    /// Loads a part's surface mesh; a bad file keeps the last one and shows why. A mesh
    /// whose size is far from the via-points' is said to be so (a CAD export in metres or
    /// inches), and drawn as it is.
    pub fn load_surface(&mut self, path: &Path) {
        match crate::io::mesh::load(path) {
            Ok(mesh) => {
                let mut notice = format!(
                    "part surface {} ({})",
                    mesh.name,
                    crate::words::counted(mesh.triangles.len(), "triangle")
                );
                if let Some(ratio) = self.surface_size_ratio(&mesh) {
                    notice += &format!(
                        "; it is {} times the via-points' size: is it in mm, in their frame?",
                        crate::words::bounded(ratio)
                    );
                }
                self.notice = Some(notice);
                self.error = None;
                self.set_surface(mesh);
            }
            Err(e) => self.error = Some(e.to_string()),
        }
    }

    /// The mesh's size over the via-points' (the diagonals of their boxes), where it is
    /// under a twentieth or over twenty.
    fn surface_size_ratio(&self, mesh: &TriMesh) -> Option<f64> {
        let (lo, hi) = mesh.bounds()?;
        let (a, b) = scene::bounds(self.plan.as_ref()?);
        let diag = |lo: [f32; 3], hi: [f32; 3]| {
            (0..3)
                .map(|c| f64::from(hi[c] - lo[c]).powi(2))
                .sum::<f64>()
                .sqrt()
        };
        let ratio = diag(lo, hi) / diag(a, b).max(1e-9);
        (!(0.05..=20.0).contains(&ratio)).then_some(ratio)
    }

    /// Where the 3-D view was drawn last frame.
    pub fn view_rect(&self) -> Option<egui::Rect> {
        self.view_rect
    }

    /// The part's surface mesh, if one is loaded.
    pub fn surface(&self) -> Option<&TriMesh> {
        self.surface.as_ref().map(|s| &*s.mesh)
    }

    /// The playback: its time and whether it runs.
    pub fn playback(&self) -> playback::Playback {
        self.playback
    }

    /// Moves the playback to `t_s` (within the plan), as the timeline does.
    pub fn seek(&mut self, t_s: f64) {
        let end = self.plan_end_s();
        self.playback.seek(t_s, end);
    }

    /// The plan's duration, s (0 without a plan).
    pub(super) fn plan_end_s(&self) -> f64 {
        self.plan
            .as_ref()
            .and_then(|p| p.samples().last())
            .map_or(0.0, |s| s.t_s)
    }

    /// The playback's sample of the plan shown.
    pub(super) fn playback_sample(&self) -> Option<usize> {
        let plan = self.plan.as_ref()?;
        Some(
            self.playback
                .sample(plan.params().ts_s, plan.samples().len()),
        )
    }

    /// The sample the arm shows: the one hovered in a plot, else the playback's.
    fn posed_sample(&self) -> Option<usize> {
        self.hover.or_else(|| self.playback_sample())
    }

    /// The arm's pose drawn (None: no robot or joint path, the arm hidden, or no solution
    /// at the sample).
    pub fn arm_pose(&self) -> Option<&ArmPose> {
        self.arm.as_ref().map(|a| &a.pose)
    }

    /// The arm's joints at the playback's pose, in the part's frame, mm (for framing the
    /// camera); empty when the arm is not shown.
    pub(super) fn arm_outline(&self) -> Vec<[f32; 3]> {
        let (Some(robot), Some(joints), Some(k)) =
            (&self.robot, &self.joints, self.playback_sample())
        else {
            return Vec::new();
        };
        if !self.settings.show_robot {
            return Vec::new();
        }
        let Some(pose) = ArmPose::at(robot, joints, k) else {
            return Vec::new();
        };
        let to_part = arm::part_from_base(robot);
        let (points, _) = robot.kinematics.skeleton(pose.q_rad);
        points
            .iter()
            .map(|p| {
                let q = to_part * nalgebra::Point3::from(*p);
                [q.x as f32, q.y as f32, q.z as f32]
            })
            .collect()
    }

    /// The arm at the sample shown, rebuilt when the pose or the robot changed. Not drawn
    /// where the joint path is not this robot's yet (a robot just loaded or placed, its
    /// plan under way): its tool would stand off the path.
    fn refresh_arm(&mut self) {
        let pose = match (&self.robot, &self.joints, self.posed_sample()) {
            (Some(r), Some(j), Some(k)) if self.settings.show_robot => ArmPose::at(r, j, k),
            _ => None,
        };
        let (Some(pose), Some(robot)) = (pose, self.robot.clone()) else {
            self.arm = None;
            return;
        };
        if self
            .arm
            .as_ref()
            .is_some_and(|a| a.pose == pose && Arc::ptr_eq(&a.robot, &robot))
        {
            return;
        }
        if !self.on_the_path(&robot, &pose) {
            self.arm = None;
            return;
        }
        if self
            .link_meshes
            .as_ref()
            .is_none_or(|((files, chain), _)| *files != robot.meshes || *chain != robot.chain)
        {
            // Checked when the robot file was read; one gone since is said, and the arm
            // drawn from the kinematics.
            let meshes = crate::io::robot_file::link_meshes(&robot).unwrap_or_else(|e| {
                self.error = Some(format!("{}: {e}", robot.name));
                Default::default()
            });
            self.link_meshes = Some((
                (robot.meshes.clone(), robot.chain.clone()),
                Arc::new(meshes),
            ));
        }
        let meshes = self
            .link_meshes
            .as_ref()
            .map(|(_, m)| m.clone())
            .unwrap_or_default();
        self.solids_generation += 1;
        self.arm = Some(ArmSolids {
            vertices: Arc::new(arm::solids(&robot, &pose, &meshes)),
            pose,
            robot,
            generation: self.solids_generation,
        });
    }

    /// Whether the arm at `pose` puts its tool on the plan's sample (within 1 mm): the joint
    /// path is of `robot` and of this plan.
    fn on_the_path(&self, robot: &crate::robot::Robot, pose: &ArmPose) -> bool {
        let Some(s) = self
            .plan
            .as_ref()
            .and_then(|p| p.samples().get(pose.sample))
        else {
            return false;
        };
        let tip = arm::part_from_base(robot) * arm::tool_in_base(robot, pose.q_rad);
        (tip.translation.vector - nalgebra::Vector3::from(s.pos_mm)).norm() < 1.0
    }

    /// The arm's triangles as drawn, in the part's frame (None: no arm shown).
    pub fn arm_vertices(&self) -> Option<&[SolidVertex]> {
        self.arm.as_ref().map(|a| a.vertices.as_slice())
    }

    /// The playback keys, and the playback run on by the frame's time.
    pub(super) fn playback_keys(&mut self, ctx: &egui::Context) {
        if self.plan.is_none() {
            return;
        }
        let end = self.plan_end_s();
        let actions = playback::keys(
            ctx,
            self.playback.t_s,
            end,
            &mut self.settings.playback_rate,
        );
        self.actions.extend(actions);
        let dt = ctx.input(|i| i.stable_dt) as f64;
        self.playback.advance(dt, self.settings.playback_rate, end);
    }

    /// The 3-D view of the path, coloured by speed or joint use, with the hovered sample,
    /// the arm and the part's surface; the timeline beneath.
    pub(super) fn view_ui(&mut self, ui: &mut egui::Ui) {
        if self.plan.is_some() {
            let end = self.plan_end_s();
            egui::Panel::bottom("timeline").show(ui, |ui| {
                playback::timeline_ui(
                    ui,
                    &self.playback,
                    end,
                    &mut self.settings.playback_rate,
                    &mut self.actions,
                );
            });
        }
        self.refresh_arm();
        let points = self.part.via.points();
        let selected: Vec<[f64; 3]> = self.selection.iter().map(|i| points[i].pos_mm).collect();
        let eye = self.camera.eye() - nalgebra::Point3::from(self.camera.target_mm);
        let towards_eye = eye.try_normalize(1e-9).unwrap_or(nalgebra::Vector3::z());
        let solids = SolidsFrame {
            mesh: self
                .surface
                .as_ref()
                .filter(|_| self.settings.show_surface)
                .map(|s| (s.vertices.clone(), s.generation)),
            arm: self
                .arm
                .as_ref()
                .map(|a| (a.vertices.clone(), a.generation)),
            towards_eye: towards_eye.into(),
        };
        let input = view3d::ViewInput {
            segments: &self.segments,
            generation: self.scene_generation,
            gpu: self.gpu,
            solids: Some(solids),
            legend: match (&self.joints, &self.comparison, self.settings.path_colour) {
                (Some(j), _, PathColour::JointUse) => {
                    Some(("joint use [%]", 0.0, 100.0 * scene::joint_range(j)))
                }
                (_, Some(c), PathColour::Deviation) => {
                    Some(("deviation [mm]", 0.0, scene::deviation_range(c)))
                }
                _ => self.plan.as_deref().map(|p| {
                    let (a, b) = scene::speed_range(p);
                    ("speed [m/s]", a, b)
                }),
            },
            marker: self
                .hover
                .and_then(|k| self.plan.as_ref()?.samples().get(k))
                .map(|s| (s.pos_mm, s.quat)),
            selected: &selected,
        };
        let out = view3d::view_ui(ui, &mut self.camera, &mut self.box_from, &input);
        self.view_rect = Some(out.rect);
        self.robot_overlay(ui, out.rect);
        if let Some(pick) = out.pick {
            self.pick(pick, out.rect);
        }
    }

    /// The base's frame and the joint table, over the view, when the arm is shown.
    fn robot_overlay(&self, ui: &egui::Ui, rect: egui::Rect) {
        let (Some(robot), Some(_), Some(k)) = (&self.robot, &self.joints, self.posed_sample())
        else {
            return;
        };
        if !self.settings.show_robot {
            return;
        }
        let painter = ui.painter_at(rect);
        let camera = self.camera;
        arm::base_frame(&painter, &|p| view3d::project(&camera, rect, p), robot);
        let t = self
            .plan
            .as_ref()
            .and_then(|p| p.samples().get(k))
            .map_or(0.0, |s| s.t_s);
        arm::joint_table(&painter, rect, robot, self.arm_pose(), t);
    }
}
