//! The arm in the 3-D view: its links as shaded solids made from the kinematics alone
//! (so any robot file draws), posed by the plan's own joint angles (the exported ones) at
//! one sample, in the part's frame; each link tinted when its axis nears a limit; and the
//! small table of the six joint values over the view.
//!
//! The solids' sizes are shares of the upper arm's length c2 (a 1160 mm NJ130 gets a
//! 350 mm base and a 100 mm upper arm): a drawing of the reach, not of the casting.

use egui::{Align2, Color32, FontId, Pos2, Rect, Stroke, Vec2};
use nalgebra::{Point3, Vector3};

use crate::frames::pose::{Pose, from_pos};
use crate::render::SolidVertex;
use crate::render::solids::triangle;
use crate::robot::{JointPath, Robot};

/// An axis is near its range within this share of the range, or near its speed at this
/// share of the limit.
pub const NEAR_SHARE: f64 = 0.05;
pub const NEAR_SPEED: f64 = 0.9;
/// The links' colour, the joints' housings', and the tints of an axis near and over a limit.
pub const LINK_COLOUR: Color32 = Color32::from_rgb(214, 218, 224);
pub const HOUSING_COLOUR: Color32 = Color32::from_rgb(150, 156, 166);
pub const NEAR_COLOUR: Color32 = Color32::from_rgb(255, 170, 40);
pub const OVER_COLOUR: Color32 = Color32::from_rgb(255, 60, 50);
pub const TOOL_COLOUR: Color32 = Color32::from_rgb(250, 220, 90);
/// Sides of a cylinder; rings of a sphere.
const SIDES: usize = 20;
const RINGS: usize = 8;

/// How an axis stands against its limits at the sample shown.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Standing {
    Fine,
    Near,
    Over,
}

/// The arm at one sample: joint values (deg), speeds against their limits, and how each
/// axis stands.
#[derive(Clone, Debug, PartialEq)]
pub struct ArmPose {
    pub sample: usize,
    pub q_rad: [f64; 6],
    pub speed_ratio: [f64; 6],
    pub standing: [Standing; 6],
}

impl ArmPose {
    /// The pose at sample `k` of `joints`; None where the sample has no solution.
    pub fn at(robot: &Robot, joints: &JointPath, k: usize) -> Option<Self> {
        if !*joints.reachable.get(k)? {
            return None;
        }
        let q_rad = joints.q[k];
        let speed_ratio =
            std::array::from_fn(|a| joints.speed[k][a].abs() / joints.limits_rad_s[a]);
        let standing = std::array::from_fn(|a| {
            let l = &robot.joints[a];
            let deg = q_rad[a].to_degrees();
            let margin = NEAR_SHARE * (l.max_deg - l.min_deg);
            if deg < l.min_deg || deg > l.max_deg || speed_ratio[a] > 1.0 {
                Standing::Over
            } else if deg < l.min_deg + margin
                || deg > l.max_deg - margin
                || speed_ratio[a] > NEAR_SPEED
            {
                Standing::Near
            } else {
                Standing::Fine
            }
        });
        Some(Self {
            sample: k,
            q_rad,
            speed_ratio,
            standing,
        })
    }
}

fn tint(s: Standing, base: Color32) -> Color32 {
    match s {
        Standing::Fine => base,
        Standing::Near => NEAR_COLOUR,
        Standing::Over => OVER_COLOUR,
    }
}

/// The robot's base frame in the part's (the view's) frame: ($BASE^-1 $UFRAME)^-1.
pub fn part_from_base(robot: &Robot) -> Pose {
    robot.base_from_part().inverse()
}

/// Triangles in the part's frame, from primitives given in the base frame.
struct Solids {
    to_part: Pose,
    out: Vec<SolidVertex>,
}

impl Solids {
    fn p(&self, v: Vector3<f64>) -> [f32; 3] {
        let p = self.to_part * Point3::from(v);
        [p.x as f32, p.y as f32, p.z as f32]
    }

    fn tri(&mut self, a: Vector3<f64>, b: Vector3<f64>, c: Vector3<f64>, colour: Color32) {
        let t = [self.p(a), self.p(b), self.p(c)];
        self.out.extend(triangle(t, colour));
    }

    /// A closed cylinder from `a` to `b` of radius `r`; a cone where `r_b` is 0.
    fn cylinder(&mut self, a: Vector3<f64>, b: Vector3<f64>, r: f64, r_b: f64, colour: Color32) {
        let axis = b - a;
        let Some(dir) = axis.try_normalize(1e-9) else {
            return;
        };
        let (u, v) = across(dir);
        let ring = |k: usize, rr: f64, c: Vector3<f64>| {
            let t = std::f64::consts::TAU * k as f64 / SIDES as f64;
            c + (u * t.cos() + v * t.sin()) * rr
        };
        for k in 0..SIDES {
            let (a0, a1) = (ring(k, r, a), ring(k + 1, r, a));
            let (b0, b1) = (ring(k, r_b, b), ring(k + 1, r_b, b));
            self.tri(a0, a1, b1, colour);
            if r_b > 0.0 {
                self.tri(a0, b1, b0, colour);
                self.tri(b, b0, b1, colour);
            }
            self.tri(a, a1, a0, colour);
        }
    }

    fn sphere(&mut self, c: Vector3<f64>, r: f64, colour: Color32) {
        let at = |i: usize, k: usize| {
            let lat = std::f64::consts::PI * (i as f64 / RINGS as f64 - 0.5);
            let lon = std::f64::consts::TAU * k as f64 / SIDES as f64;
            c + Vector3::new(lat.cos() * lon.cos(), lat.cos() * lon.sin(), lat.sin()) * r
        };
        for i in 0..RINGS {
            for k in 0..SIDES {
                let (p00, p01, p10, p11) = (at(i, k), at(i, k + 1), at(i + 1, k), at(i + 1, k + 1));
                self.tri(p00, p01, p11, colour);
                self.tri(p00, p11, p10, colour);
            }
        }
    }

    /// A link from `a` to `b`: a cylinder with round ends.
    fn capsule(&mut self, a: Vector3<f64>, b: Vector3<f64>, r: f64, colour: Color32) {
        self.cylinder(a, b, r, r, colour);
        self.sphere(a, r, colour);
        self.sphere(b, r, colour);
    }

    /// A joint's housing: a short cylinder of `width` about `axis` at `c`.
    fn housing(
        &mut self,
        c: Vector3<f64>,
        axis: Vector3<f64>,
        r: f64,
        width: f64,
        colour: Color32,
    ) {
        let h = axis.normalize() * (0.5 * width);
        self.cylinder(c - h, c + h, r, r, colour);
    }
}

/// Two unit vectors across `dir` (unit), and each other.
fn across(dir: Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let helper = if dir.z.abs() < 0.9 {
        Vector3::z()
    } else {
        Vector3::x()
    };
    let u = dir.cross(&helper).normalize();
    (u, dir.cross(&u))
}

/// The arm's meshes from the robot file: `[meshes]` and `[chain]`.
pub type LinkMeshes = crate::io::robot_file::ArmMeshes;

/// The arm at `pose` as triangles in the part's frame: the base and axis 1's column, the
/// shoulder and elbow housings about axis 2, the upper arm, the forearm (axis 3's part to
/// the offset a2, axis 4's beyond), the wrist about axis 5, the flange and the tool as a
/// cone along its z to the tool centre point. Each link takes its axis's tint. A link the
/// robot file gives a mesh for is drawn with it instead, moved from the zero pose by
/// [`crate::robot::Opw::link_poses`]; a robot file with a chain of meshes is drawn with
/// them alone ([`chain_solids`]), and the tool.
pub fn solids(robot: &Robot, pose: &ArmPose, meshes: &LinkMeshes) -> Vec<SolidVertex> {
    if let Some(chain) = robot.chain.as_ref().filter(|_| !meshes.chained.is_empty()) {
        let mut s = Solids {
            to_part: part_from_base(robot),
            out: Vec::with_capacity(40_000),
        };
        chain_solids(&mut s, chain, pose, meshes);
        tool_solid(&mut s, robot, pose);
        return s.out;
    }
    let k = &robot.kinematics;
    let (p, _) = k.skeleton(pose.q_rad);
    let links = k.link_poses(pose.q_rad);
    let v = |i: usize| Vector3::from(p[i]);
    let size = k.c2;
    let link = |a: usize| tint(pose.standing[a], LINK_COLOUR);
    let housing = |a: usize| tint(pose.standing[a], HOUSING_COLOUR);
    let mut s = Solids {
        to_part: part_from_base(robot),
        out: Vec::with_capacity(40_000),
    };
    // Link i's mesh, if given, drawn where axes 1..i have moved it (the base: fixed).
    let mesh = |s: &mut Solids, i: usize| -> bool {
        let Some(m) = &meshes.fixed[i] else {
            return false;
        };
        let moved = if i == 0 {
            Pose::identity()
        } else {
            links[i - 1]
        };
        let colour = if i == 0 { HOUSING_COLOUR } else { link(i - 1) };
        for t in &m.triangles {
            let [a, b, c] = t.map(|c| moved * Point3::new(c[0] as f64, c[1] as f64, c[2] as f64));
            s.tri(a.coords, b.coords, c.coords, colour);
        }
        true
    };
    // Axis 2's direction (y turned by axis 1) and axis 5's (y turned by axes 1-4).
    let column_top = v(1);
    let axis2 = links[0].rotation * Vector3::y();
    let axis5 = links[3].rotation * Vector3::y();
    // The base, fixed: no axis tints it.
    let base_top = Vector3::new(0.0, 0.0, 0.3 * k.c1);
    if !mesh(&mut s, 0) {
        s.cylinder(
            Vector3::zeros(),
            base_top,
            0.3 * size,
            0.3 * size,
            HOUSING_COLOUR,
        );
    }
    // Axis 1: the column up to the shoulder's height, and out to the shoulder.
    if !mesh(&mut s, 1) {
        s.cylinder(base_top, column_top, 0.2 * size, 0.2 * size, link(0));
        s.capsule(column_top, v(2), 0.12 * size, link(0));
    }
    // Axis 2: the shoulder's housing and the upper arm.
    if !mesh(&mut s, 2) {
        s.housing(v(2), axis2, 0.15 * size, 0.42 * size, housing(1));
        s.capsule(v(2), v(3), 0.085 * size, link(1));
    }
    // Axis 3: the elbow and the forearm to its offset.
    let split = v(4) + (v(5) - v(4)) * 0.3;
    if !mesh(&mut s, 3) {
        s.housing(v(3), axis2, 0.11 * size, 0.32 * size, housing(2));
        s.capsule(v(3), v(4), 0.08 * size, link(2));
        s.capsule(v(4), split, 0.075 * size, link(2));
    }
    // Axis 4: the forearm on to the wrist; axis 5: the wrist's housing; axis 6: the flange.
    if !mesh(&mut s, 4) {
        s.capsule(split, v(5), 0.055 * size, link(3));
    }
    if !mesh(&mut s, 5) {
        s.housing(v(5), axis5, 0.06 * size, 0.17 * size, housing(4));
    }
    if !mesh(&mut s, 6) {
        s.cylinder(v(5), v(6), 0.04 * size, 0.04 * size, link(5));
    }
    tool_solid(&mut s, robot, pose);
    s.out
}

/// The chain's meshes, each moved by its link's frame at the pose and tinted by the
/// highest axis that moves it (the base's: the housing's colour).
fn chain_solids(
    s: &mut Solids,
    chain: &crate::robot::chain::Chain,
    pose: &ArmPose,
    meshes: &LinkMeshes,
) {
    let frames = chain.poses(pose.q_rad);
    let moved_by = chain.moved_by();
    for (i, m) in &meshes.chained {
        let colour = match moved_by[*i] {
            0 => HOUSING_COLOUR,
            a => tint(pose.standing[a - 1], LINK_COLOUR),
        };
        let at = frames[*i];
        for t in &m.triangles {
            let [a, b, c] = t.map(|c| at * Point3::new(c[0] as f64, c[1] as f64, c[2] as f64));
            s.tri(a.coords, b.coords, c.coords, colour);
        }
    }
}

/// The tool: a cone along its z to the tool centre point, as long as the tool reaches
/// along z; a rod from the flange to the cone where the tool is bent (a torch's neck).
fn tool_solid(s: &mut Solids, robot: &Robot, pose: &ArmPose) {
    let k = &robot.kinematics;
    let size = k.c2;
    let flange = k.forward(pose.q_rad).translation.vector;
    let tcp = tool_in_base(robot, pose.q_rad);
    let tip = tcp.translation.vector;
    let tool_z = tcp.rotation * Vector3::z();
    let along = (tip - flange).dot(&tool_z).max(0.1 * size);
    let cone_base = tip - tool_z * along;
    if (cone_base - flange).norm() > 1.0 {
        s.capsule(flange, cone_base, 0.015 * size, TOOL_COLOUR);
    }
    s.cylinder(cone_base, tip, 0.03 * size, 0.0, TOOL_COLOUR);
}

/// The tool centre point's frame in the base frame at joint values `q` (rad): the flange's
/// pose times $TOOL.
pub fn tool_in_base(robot: &Robot, q_rad: [f64; 6]) -> Pose {
    robot.kinematics.forward(q_rad) * from_pos(&robot.tool)
}

/// The base's frame drawn at its foot (x red, y green, z blue), over the view.
pub fn base_frame(
    painter: &egui::Painter,
    project: &dyn Fn([f64; 3]) -> Option<Pos2>,
    robot: &Robot,
) {
    let to_part = part_from_base(robot);
    let length = 0.45 * robot.kinematics.c2;
    let at = |v: Vector3<f64>| {
        let p = to_part * Point3::from(v);
        project([p.x, p.y, p.z])
    };
    let Some(o) = at(Vector3::zeros()) else {
        return;
    };
    for (axis, colour) in super::scene::AXIS_COLOURS.iter().enumerate() {
        let mut e = Vector3::zeros();
        e[axis] = length;
        if let Some(t) = at(e) {
            painter.line_segment([o, t], Stroke::new(2.5, *colour));
        }
    }
}

/// The six joint values at the pose shown, over the view's upper left: value, where it
/// lies in the axis's range, and speed against its limit, tinted as the links are.
pub fn joint_table(
    painter: &egui::Painter,
    rect: Rect,
    robot: &Robot,
    pose: Option<&ArmPose>,
    t_s: f64,
) {
    let font = FontId::monospace(12.0);
    let row = 16.0;
    let origin = rect.left_top() + Vec2::new(10.0, 10.0);
    let panel = Rect::from_min_size(
        origin - Vec2::splat(6.0),
        Vec2::new(246.0, 20.0 + 7.0 * row),
    );
    painter.rect_filled(panel, 4.0, Color32::from_black_alpha(150));
    let text = Color32::from_gray(225);
    let Some(pose) = pose else {
        painter.text(
            origin,
            Align2::LEFT_TOP,
            format!("t {t_s:.2} s: no joint solution"),
            font,
            OVER_COLOUR,
        );
        return;
    };
    painter.text(
        origin,
        Align2::LEFT_TOP,
        format!("t {t_s:6.2} s     angle   range   speed"),
        font.clone(),
        text,
    );
    for a in 0..6 {
        let y = origin.y + row * (a as f32 + 1.2);
        let l = &robot.joints[a];
        let deg = pose.q_rad[a].to_degrees();
        let colour = match pose.standing[a] {
            Standing::Fine => text,
            s => tint(s, text),
        };
        painter.text(
            Pos2::new(origin.x, y),
            Align2::LEFT_TOP,
            format!("A{}  {deg:8.1}°", a + 1),
            font.clone(),
            colour,
        );
        // Where the value lies in the range: a bar with a mark.
        let bar = Rect::from_min_size(Pos2::new(origin.x + 134.0, y + 5.0), Vec2::new(52.0, 5.0));
        painter.rect_filled(bar, 1.0, Color32::from_gray(70));
        let f = ((deg - l.min_deg) / (l.max_deg - l.min_deg)).clamp(0.0, 1.0) as f32;
        let x = bar.left() + f * bar.width();
        painter.line_segment(
            [
                Pos2::new(x, bar.top() - 2.0),
                Pos2::new(x, bar.bottom() + 2.0),
            ],
            Stroke::new(2.0, colour),
        );
        painter.text(
            Pos2::new(origin.x + 234.0, y),
            Align2::RIGHT_TOP,
            format!("{:3.0}%", 100.0 * pose.speed_ratio[a]),
            font.clone(),
            colour,
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The arm drawn is the plan's: at every sampled instant its tool tip, in the part's
    /// frame, is the plan's position, and its cone ends there.
    #[test]
    fn the_arm_s_tool_tip_is_on_the_plan() {
        let robot = crate::io::robot_file::nj130().unwrap();
        let hood = crate::io::hood::hood().unwrap();
        let plan = crate::planner::plan(&hood.via, &Default::default()).unwrap();
        let joints = crate::robot::joint_path::solve(&plan, &robot);
        let to_part = part_from_base(&robot);
        for k in (0..plan.samples().len()).step_by(997) {
            let pose = ArmPose::at(&robot, &joints, k).expect("the hood is in reach");
            let tip = to_part * tool_in_base(&robot, pose.q_rad);
            let want = Vector3::from(plan.samples()[k].pos_mm);
            assert!((tip.translation.vector - want).norm() < 0.01, "sample {k}");
            let solids = solids(&robot, &pose, &Default::default());
            let apex = solids
                .iter()
                .filter(|v| v.color == TOOL_COLOUR.to_array())
                .map(|v| (Vector3::new(v.pos[0], v.pos[1], v.pos[2]).cast::<f64>() - want).norm());
            let nearest = apex.fold(f64::INFINITY, f64::min);
            assert!(
                nearest < 0.05,
                "sample {k}: the cone's apex is {nearest} mm off"
            );
        }
    }

    /// A link's mesh, given at the zero pose, is drawn where the link has moved: a triangle
    /// at the zero pose's flange lands on the flange, in the part's frame.
    #[test]
    fn a_link_s_mesh_moves_with_its_link() {
        let robot = crate::io::robot_file::nj130().unwrap();
        let k = &robot.kinematics;
        let f0 = [
            (k.a1 + k.a2) as f32,
            k.b as f32,
            (k.c1 + k.c2 + k.c3 + k.c4) as f32,
        ];
        let tri = [
            f0,
            [f0[0] + 10.0, f0[1], f0[2]],
            [f0[0], f0[1] + 10.0, f0[2]],
        ];
        let mut meshes: LinkMeshes = Default::default();
        meshes.fixed[6] = Some(crate::io::mesh::TriMesh {
            name: "flange".into(),
            triangles: vec![tri],
        });
        let q = [0.3, 0.2, -1.7, 0.8, 1.1, -0.4];
        let pose = ArmPose {
            sample: 0,
            q_rad: q,
            speed_ratio: [0.0; 6],
            standing: [Standing::Fine; 6],
        };
        let plain = solids(&robot, &pose, &Default::default());
        let with = solids(&robot, &pose, &meshes);
        // The flange's cylinder (20 sides of 2 triangles, and 2 caps) gives way to one triangle.
        assert_eq!(plain.len() - with.len(), 3 * (4 * 20 - 1));
        // Each of the mesh's corners where link 6 has taken it, in the part's frame; the
        // first is then the flange itself.
        let moved = part_from_base(&robot) * k.link_poses(q)[5];
        let has = |v: &[SolidVertex], p: Point3<f64>| {
            v.iter().any(|v| {
                (Point3::new(v.pos[0], v.pos[1], v.pos[2]).cast::<f64>() - p).norm() < 0.01
            })
        };
        for c in tri {
            let p = moved * Point3::new(c[0] as f64, c[1] as f64, c[2] as f64);
            assert!(has(&with, p), "no corner at {p:?}");
        }
        let corner = moved * Point3::new(tri[1][0] as f64, tri[1][1] as f64, tri[1][2] as f64);
        assert!(
            !has(&plain, corner),
            "the solids alone have the mesh's corner"
        );
        let flange = part_from_base(&robot) * k.forward(q);
        let f = moved * Point3::new(f0[0] as f64, f0[1] as f64, f0[2] as f64);
        approx::assert_abs_diff_eq!(
            (f.coords - flange.translation.vector).norm(),
            0.0,
            epsilon = 1e-3
        );
    }

    #[test]
    fn an_axis_near_or_over_a_limit_is_marked() {
        let robot = crate::io::robot_file::nj130().unwrap();
        let mut joints = crate::robot::JointPath {
            q: vec![[0.0, 0.0, -1.5, 0.0, 1.0, 0.0]],
            speed: vec![[0.0, 0.0, 0.0, 0.0, 0.0, 0.0]],
            accel: vec![[0.0; 6]],
            speed_ratio: vec![0.0],
            violation: vec![false],
            reachable: vec![true],
            limits_rad_s: [1.0; 6],
            metrics: Default::default(),
            bound_speed: Vec::new(),
        };
        let p = ArmPose::at(&robot, &joints, 0).unwrap();
        assert_eq!(p.standing, [Standing::Fine; 6]);
        // Axis 2 within 5 % of its 60 deg end, axis 6 at 95 % of its speed, axis 1 past it.
        joints.q[0][1] = 55.0f64.to_radians();
        joints.speed[0][5] = 0.95;
        joints.speed[0][0] = -1.2;
        let p = ArmPose::at(&robot, &joints, 0).unwrap();
        use Standing::*;
        assert_eq!(p.standing, [Over, Near, Fine, Fine, Fine, Near]);
        joints.reachable[0] = false;
        assert!(ArmPose::at(&robot, &joints, 0).is_none());
    }
}
