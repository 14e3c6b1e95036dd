//! Frames shared by the robot and the export: Comau POS values (mm and ZYZ degrees),
//! joint poses, rigid poses, the ZYZ Euler angles (the thesis's (2.43)-(2.47)) and the tool
//! frame from a surface normal.

pub mod euler;
pub mod normal;
mod pos;
pub mod pose;

pub use pos::{ANGLE_LIMIT_DEG, JOINT_LIMIT_DEG, JointPose, POS_LIMIT_MM, Pos, parse_six, short};
pub use pose::Pose;
