//! Joint space (thesis chapter 4): a 6-axis arm with a spherical wrist in the OPW form, its
//! inverse kinematics along a plan, joint speeds against their limits, and the search for the
//! fastest safe re-orientation frequency.

// Axis loops `for a in 0..6` mirror the equations' indices; iterator forms obscure them.
#![allow(clippy::needless_range_loop)]

pub mod auto_reorient;
pub mod bound;
pub mod chain;
pub mod joint_path;
pub mod lanes;
pub mod opw;
pub mod placement;
pub mod shaping;
pub mod spin;

use serde::{Deserialize, Serialize};

use crate::frames::Pos;
pub use joint_path::{JointMetrics, JointPath};
pub use opw::Opw;

/// One axis: range, speed, acceleration and jerk limits (degrees).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JointLimits {
    pub min_deg: f64,
    pub max_deg: f64,
    pub max_speed_deg_s: f64,
    pub max_accel_deg_s2: f64,
    /// Reported against, not enforced: finite differences of jerk at 2 ms are noisy.
    pub max_jerk_deg_s3: f64,
}

/// A robot description file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Robot {
    pub name: String,
    pub kinematics: Opw,
    /// Preferred joint values for the first sample, degrees.
    pub home_deg: [f64; 6],
    pub joints: Vec<JointLimits>,
    /// The part's frame in the world (Comau $UFRAME).
    pub uframe: Pos,
    /// The tool centre point in the flange frame (Comau $TOOL).
    pub tool: Pos,
    /// The robot's base in the world (Comau $BASE); none given: the world is the base.
    #[serde(default, skip_serializing_if = "Pos::is_zero")]
    pub base: Pos,
    /// Meshes to draw the links with; none given: solids made from the kinematics.
    #[serde(default, skip_serializing_if = "LinkMeshes::is_empty")]
    pub meshes: LinkMeshes,
    /// The links as a chain of frames with their meshes ([`chain`]): an arm whose links
    /// do not each follow one axis (a parallelogram), drawn as its own meshes.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub chain: Option<chain::Chain>,
}

/// The `[meshes]` table of a robot file: a triangle mesh (STL or OBJ) for the base and for
/// each link, drawn instead of the solids made from the kinematics. Each is in the base
/// frame, mm, with the arm at its model's zero pose (every link straight up: the joint
/// values `-offsets_deg`), so a CAD model exported in that pose needs no frames of its own;
/// link i moves with axes 1..i ([`Opw::link_poses`]). Paths are relative to the robot file
/// (the loader joins them to its folder).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinkMeshes {
    pub base: Option<String>,
    pub link1: Option<String>,
    pub link2: Option<String>,
    pub link3: Option<String>,
    pub link4: Option<String>,
    pub link5: Option<String>,
    pub link6: Option<String>,
}

impl LinkMeshes {
    /// The base's and the six links' files, with their keys.
    pub fn files(&self) -> [(&'static str, Option<&str>); 7] {
        [
            ("base", self.base.as_deref()),
            ("link1", self.link1.as_deref()),
            ("link2", self.link2.as_deref()),
            ("link3", self.link3.as_deref()),
            ("link4", self.link4.as_deref()),
            ("link5", self.link5.as_deref()),
            ("link6", self.link6.as_deref()),
        ]
    }

    /// The same with each file replaced by `f` of it.
    pub fn map(&self, f: impl Fn(&str) -> String) -> Self {
        let m = |v: &Option<String>| v.as_deref().map(&f);
        Self {
            base: m(&self.base),
            link1: m(&self.link1),
            link2: m(&self.link2),
            link3: m(&self.link3),
            link4: m(&self.link4),
            link5: m(&self.link5),
            link6: m(&self.link6),
        }
    }

    pub fn is_empty(&self) -> bool {
        self.files().iter().all(|(_, f)| f.is_none())
    }
}

/// The longest link an arm description may give, mm (100 m: no arm; beyond it a unit
/// mistake, and 1e300 printed joint angles of 0.000000).
pub const MAX_LINK_MM: f64 = 100_000.0;
/// The widest joint range, degrees (ten turns: axis 6 of some arms turns +-2700).
pub const MAX_RANGE_DEG: f64 = crate::frames::JOINT_LIMIT_DEG;
/// The valid range of a joint's speed, acceleration and jerk limits (deg/s, deg/s^2,
/// deg/s^3): below it a limit no axis moves within (5e-324 printed "inf%").
pub const MIN_LIMIT: f64 = 1e-3;
pub const MAX_LIMIT: f64 = 1e9;

impl Robot {
    /// Checks the description's values, each error naming its field: the ranges and
    /// limits sane, six axes, the frames finite.
    pub fn validate(&self) -> Result<(), String> {
        let k = &self.kinematics;
        for (i, v) in k.offsets_deg.iter().enumerate() {
            if !(v.is_finite() && v.abs() <= 360.0) {
                return Err(format!(
                    "kinematics.offsets_deg[{}]: {} is outside -360..360 deg",
                    i + 1,
                    crate::words::bounded(*v)
                ));
            }
        }
        for (name, v) in [
            ("a1", k.a1),
            ("a2", k.a2),
            ("b", k.b),
            ("c1", k.c1),
            ("c2", k.c2),
            ("c3", k.c3),
            ("c4", k.c4),
        ] {
            if !v.is_finite() {
                return Err(format!("kinematics.{name}: not a finite number"));
            }
            if v.abs() > MAX_LINK_MM {
                return Err(format!(
                    "kinematics.{name}: {} mm is outside -{MAX_LINK_MM}..{MAX_LINK_MM} mm",
                    crate::words::bounded(v)
                ));
            }
        }
        if k.c2 <= 0.0 || k.c3 <= 0.0 {
            return Err("kinematics.c2 and kinematics.c3: link lengths must be > 0 mm".into());
        }
        if k.signs.iter().any(|s| *s != 1 && *s != -1) {
            return Err("kinematics.signs: each must be 1 or -1".into());
        }
        if self.joints.len() != 6 {
            return Err(format!(
                "joints: {} axes given, a 6-axis arm needs 6 [[joints]] tables",
                self.joints.len()
            ));
        }
        for (i, j) in self.joints.iter().enumerate() {
            let at = |f: &str| format!("joints[{}].{f}", i + 1);
            if !(j.min_deg.is_finite() && j.max_deg.is_finite() && j.min_deg < j.max_deg) {
                return Err(format!(
                    "{}: must be a finite range with min < max",
                    at("min_deg/max_deg")
                ));
            }
            if j.min_deg.abs() > MAX_RANGE_DEG || j.max_deg.abs() > MAX_RANGE_DEG {
                return Err(format!(
                    "{}: outside -{MAX_RANGE_DEG}..{MAX_RANGE_DEG} deg",
                    at("min_deg/max_deg")
                ));
            }
            for (name, v) in [
                ("max_speed_deg_s", j.max_speed_deg_s),
                ("max_accel_deg_s2", j.max_accel_deg_s2),
                ("max_jerk_deg_s3", j.max_jerk_deg_s3),
            ] {
                if !(v.is_finite() && v > 0.0) {
                    return Err(format!("{}: must be > 0", at(name)));
                }
                if !(MIN_LIMIT..=MAX_LIMIT).contains(&v) {
                    return Err(format!(
                        "{}: {} is outside its valid range {MIN_LIMIT}..{MAX_LIMIT}",
                        at(name),
                        crate::words::bounded(v)
                    ));
                }
            }
        }
        if let Some(c) = &self.chain {
            let ranges: Vec<(f64, f64)> =
                self.joints.iter().map(|j| (j.min_deg, j.max_deg)).collect();
            c.check(k, &ranges)?;
        }
        self.uframe.check().map_err(|e| format!("uframe: {e}"))?;
        self.tool.check().map_err(|e| format!("tool: {e}"))?;
        self.base.check().map_err(|e| format!("base: {e}"))?;
        if self
            .home_deg
            .iter()
            .any(|v| !(v.is_finite() && v.abs() <= MAX_RANGE_DEG))
        {
            return Err(format!(
                "home_deg: values must be finite, within -{MAX_RANGE_DEG}..{MAX_RANGE_DEG} deg"
            ));
        }
        Ok(())
    }

    /// The part's frame in the robot's base frame: $BASE^-1 $UFRAME, what the inverse
    /// kinematics takes a sample into.
    pub fn base_from_part(&self) -> crate::frames::pose::Pose {
        use crate::frames::pose::from_pos;
        if self.base.is_zero() {
            // No product with an identity: its rounding would move the figures' last bits.
            return from_pos(&self.uframe);
        }
        from_pos(&self.base).inverse() * from_pos(&self.uframe)
    }

    /// Refuses a joint pose outside the axes' ranges, naming the axis.
    pub fn check_pose(&self, what: &str, deg: &[f64; 6]) -> Result<(), String> {
        for (a, (v, l)) in deg.iter().zip(&self.joints).enumerate() {
            if !(*v >= l.min_deg && *v <= l.max_deg) {
                return Err(format!(
                    "{what}: j{} = {v} deg is outside axis {}'s range {}..{} deg on {}",
                    a + 1,
                    a + 1,
                    l.min_deg,
                    l.max_deg,
                    self.name
                ));
            }
        }
        Ok(())
    }
}
