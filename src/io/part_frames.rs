//! The frames a part file gives (a robot program's tool, work object and base), with
//! where each was read: what the plan's joint check and export use, and what the table
//! says.

use crate::frames::Pos;

/// A frame the program sets, with where it was read.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    pub pos: Pos,
    /// `FILE:LINE (name)`.
    pub from: String,
}

/// The frames a program gives: the tool in the flange, the work object (user frame) in
/// the world, the robot's base in the world.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Frames {
    pub tool: Option<Frame>,
    pub uframe: Option<Frame>,
    pub base: Option<Frame>,
    /// What the program names and does not give (`UTOOL_NUM=2`: its value is in the
    /// controller), for the table.
    pub unknown: Vec<String>,
}

impl Frames {
    pub fn is_empty(&self) -> bool {
        *self == Frames::default()
    }

    /// The frames given set on `robot` (the joint check's and the export's).
    pub fn apply(&self, robot: &mut crate::robot::Robot) {
        for (f, slot) in [
            (&self.tool, &mut robot.tool),
            (&self.uframe, &mut robot.uframe),
            (&self.base, &mut robot.base),
        ] {
            if let Some(f) = f {
                *slot = f.pos;
            }
        }
    }

    /// Whence each of the three frames comes, for the table: the program where it gives
    /// it, else `otherwise(name)` (the robot file, a flag); then what it names and lacks.
    pub fn lines(&self, otherwise: &dyn Fn(&str) -> Option<String>) -> Vec<String> {
        let mut out = Vec::new();
        for (name, f) in [
            ("$TOOL", &self.tool),
            ("$UFRAME", &self.uframe),
            ("$BASE", &self.base),
        ] {
            let whence = otherwise(name).or_else(|| f.as_ref().map(|f| f.from.clone()));
            out.push(format!(
                "{name:<8} from {}",
                whence.unwrap_or_else(|| "the robot file".into())
            ));
        }
        out.extend(self.unknown.iter().map(|u| format!("note: {u}")));
        out
    }
}
