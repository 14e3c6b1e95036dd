//! A robot's links as a chain of frames, URDF-style (`[chain]` of a robot file): what
//! places the meshes of an arm whose links do not each follow one axis, a parallelogram
//! driving axis 3 (the NJ130's rods turn with axes 2 and 3 together) or the motors on a
//! link.
//!
//! Link l's frame in the base frame is its parent's times its joint's origin times a turn
//! about the joint's z:
//!
//!   T_l(q) = T_parent(q) * Trans(xyz) * Rz(yaw) Ry(pitch) Rx(roll) * Rz(theta_l(q)),
//!   theta_l(q) = sum_i turn_l[i] q_i + offset_l,
//!
//! with q the controller's joint values: a URDF's revolute joint is `turn` 1 on its axis,
//! a mimic joint its multiplier on the joint it mimics, and a fixed joint no turn. The
//! chain names the link that carries the flange and the flange's pose in it; the robot
//! file is refused where that flange is not the one the kinematics give ([`Chain::check`]).

use nalgebra::{Rotation3, Translation3, Vector3};
use serde::{Deserialize, Serialize};

use super::Opw;
use crate::frames::Pose;

/// The `[chain]` table: the links in order, each after its parent, and the flange.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Chain {
    /// The link whose frame carries the flange.
    pub flange: String,
    /// The flange in that link's frame.
    #[serde(default)]
    pub flange_xyz_mm: [f64; 3],
    #[serde(default)]
    pub flange_rpy_deg: [f64; 3],
    pub links: Vec<ChainLink>,
}

/// One link of the chain: its joint to its parent, and its mesh.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ChainLink {
    pub name: String,
    /// `base` (the robot's base frame) or an earlier link's name.
    #[serde(default = "base_name")]
    pub parent: String,
    /// The joint's origin in the parent's frame: mm, and roll, pitch, yaw (URDF's rpy).
    #[serde(default)]
    pub xyz_mm: [f64; 3],
    #[serde(default)]
    pub rpy_deg: [f64; 3],
    /// The joint's turn about its z per degree of each axis (all 0: a fixed joint).
    #[serde(default)]
    pub turn: [f64; 6],
    #[serde(default)]
    pub offset_deg: f64,
    /// A mesh (STL or OBJ, relative to the robot file) in the link's frame, placed by its
    /// own origin and scaled by `mesh_scale` mm a unit of the file (1000: metres).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mesh: Option<String>,
    #[serde(default)]
    pub mesh_xyz_mm: [f64; 3],
    #[serde(default)]
    pub mesh_rpy_deg: [f64; 3],
    #[serde(default = "one")]
    pub mesh_scale: f64,
}

fn base_name() -> String {
    "base".into()
}

fn one() -> f64 {
    1.0
}

/// The pose of an origin: mm, and URDF's roll, pitch, yaw in degrees.
pub fn origin(xyz_mm: [f64; 3], rpy_deg: [f64; 3]) -> Pose {
    let [r, p, y] = rpy_deg.map(f64::to_radians);
    Pose::from_parts(
        Translation3::from(xyz_mm),
        Rotation3::from_euler_angles(r, p, y),
    )
}

/// The angle between two poses' rotations, degrees (through the quaternion: the rotation
/// matrix's trace rounds past 1 for equal rotations, and its arc cosine is NaN).
pub fn angle_between(a: &Pose, b: &Pose) -> f64 {
    nalgebra::UnitQuaternion::from_rotation_matrix(&(a.rotation.inverse() * b.rotation))
        .angle()
        .to_degrees()
}

/// The largest link offset a chain may give, mm, and the largest mesh scale.
const MAX_OFFSET_MM: f64 = super::MAX_LINK_MM;
const MAX_SCALE: f64 = 1e6;
/// How far the chain's flange may lie from the kinematics' at the poses checked: mm, deg.
pub const FLANGE_TOLERANCE_MM: f64 = 0.5;
pub const FLANGE_TOLERANCE_DEG: f64 = 0.1;

impl Chain {
    /// Each link's frame in the base frame at controller joint values `q` (rad), in the
    /// links' order.
    pub fn poses(&self, q: [f64; 6]) -> Vec<Pose> {
        let mut out: Vec<Pose> = Vec::with_capacity(self.links.len());
        for l in &self.links {
            let parent = self.index(&l.parent).map_or(Pose::identity(), |i| out[i]);
            let theta =
                l.offset_deg.to_radians() + l.turn.iter().zip(q).map(|(k, q)| k * q).sum::<f64>();
            let turn = Rotation3::from_axis_angle(&Vector3::z_axis(), theta);
            out.push(parent * origin(l.xyz_mm, l.rpy_deg) * turn);
        }
        out
    }

    /// The flange's pose in the base frame at `q` (rad).
    pub fn flange_pose(&self, q: [f64; 6]) -> Pose {
        let at = self
            .index(&self.flange)
            .map_or(Pose::identity(), |i| self.poses(q)[i]);
        at * origin(self.flange_xyz_mm, self.flange_rpy_deg)
    }

    /// Each link's mesh file replaced by `f` of it (joined to the robot file's folder).
    pub fn map_meshes(&mut self, f: impl Fn(&str) -> String) {
        for l in &mut self.links {
            l.mesh = l.mesh.as_deref().map(&f);
        }
    }

    /// The index of the link named `name`; None for `base` or a name not in the chain.
    pub fn index(&self, name: &str) -> Option<usize> {
        self.links.iter().position(|l| l.name == name)
    }

    /// The highest axis (1-6) that moves each link, through its own turn or its parents';
    /// 0 for a link fixed to the base.
    pub fn moved_by(&self) -> Vec<usize> {
        let mut out: Vec<usize> = Vec::with_capacity(self.links.len());
        for l in &self.links {
            let own = l.turn.iter().rposition(|k| *k != 0.0).map_or(0, |a| a + 1);
            let parent = self.index(&l.parent).map_or(0, |i| out[i]);
            out.push(own.max(parent));
        }
        out
    }

    /// The chain's own checks, each naming its field: unique names, each parent before
    /// its child, finite origins and turns, a flange that is a link of the chain, and that
    /// flange on the kinematics' own at a spread of poses within `ranges_deg`.
    pub fn check(&self, kinematics: &Opw, ranges_deg: &[(f64, f64)]) -> Result<(), String> {
        for (i, l) in self.links.iter().enumerate() {
            let at = |f: &str| format!("chain.links[{}] ({}).{f}", i + 1, l.name);
            if l.name == "base" || self.links[..i].iter().any(|o| o.name == l.name) {
                return Err(format!("{}: names a link twice, or the base", at("name")));
            }
            if l.parent != "base" && !self.links[..i].iter().any(|o| o.name == l.parent) {
                return Err(format!(
                    "{}: \"{}\" is not the base nor a link before this one",
                    at("parent"),
                    l.parent
                ));
            }
            let finite =
                |v: &[f64], bound: f64| v.iter().all(|x| x.is_finite() && x.abs() <= bound);
            if !finite(&l.xyz_mm, MAX_OFFSET_MM) || !finite(&l.mesh_xyz_mm, MAX_OFFSET_MM) {
                return Err(format!(
                    "{}: outside -{MAX_OFFSET_MM}..{MAX_OFFSET_MM} mm",
                    at("xyz_mm/mesh_xyz_mm")
                ));
            }
            if !finite(&l.rpy_deg, 360.0) || !finite(&l.mesh_rpy_deg, 360.0) {
                return Err(format!(
                    "{}: outside -360..360 deg",
                    at("rpy_deg/mesh_rpy_deg")
                ));
            }
            if !finite(&l.turn, 10.0) || !finite(&[l.offset_deg], 360.0) {
                return Err(format!(
                    "{}: each turn within -10..10 per degree, the offset within -360..360 deg",
                    at("turn/offset_deg")
                ));
            }
            if !(l.mesh_scale > 0.0 && l.mesh_scale <= MAX_SCALE) {
                return Err(format!(
                    "{}: outside 0..{MAX_SCALE} (exclusive of 0)",
                    at("mesh_scale")
                ));
            }
        }
        if self.index(&self.flange).is_none() {
            return Err(format!(
                "chain.flange: \"{}\" is not a link of the chain",
                self.flange
            ));
        }
        self.check_flange(kinematics, ranges_deg)
    }

    /// The chain's flange against [`Opw::forward`] at the zero pose, the ranges' middles
    /// and a spread of poses between their ends.
    fn check_flange(&self, kinematics: &Opw, ranges_deg: &[(f64, f64)]) -> Result<(), String> {
        for k in 0..9 {
            let q: [f64; 6] = std::array::from_fn(|a| {
                let (lo, hi) = ranges_deg.get(a).copied().unwrap_or((-180.0, 180.0));
                // Share 0.5 first, then fractions that differ from axis to axis.
                let share = if k == 0 {
                    0.5
                } else {
                    ((k * (a + 2) * 37) % 100) as f64 / 100.0
                };
                (lo + share * (hi - lo)).to_radians()
            });
            let chain = self.flange_pose(q);
            let model = kinematics.forward(q);
            let off_mm = (chain.translation.vector - model.translation.vector).norm();
            let off_deg = chain
                .rotation
                .rotation_to(&model.rotation)
                .angle()
                .to_degrees();
            if off_mm > FLANGE_TOLERANCE_MM || off_deg > FLANGE_TOLERANCE_DEG {
                let deg: Vec<String> = q.iter().map(|v| format!("{:.1}", v.to_degrees())).collect();
                return Err(format!(
                    "chain: its flange ({}) lies {off_mm:.1} mm and {off_deg:.1} deg from the \
                     kinematics' flange at joints [{}] deg: the chain's origins, turns or \
                     flange do not match [kinematics]",
                    self.flange,
                    deg.join(", ")
                ));
            }
        }
        Ok(())
    }
}
