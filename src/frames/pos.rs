//! Comau POS values: x, y, z in mm and three ZYZ Euler angles in degrees (thesis 4.2).

use std::fmt;
use std::str::FromStr;

/// A Comau POS: position in mm, ZYZ Euler angles (Rz Ry Rz) in degrees.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Pos {
    pub xyz_mm: [f64; 3],
    pub zyz_deg: [f64; 3],
}

impl Pos {
    pub fn is_zero(&self) -> bool {
        self.xyz_mm.iter().chain(&self.zyz_deg).all(|v| *v == 0.0)
    }

    pub fn values(&self) -> [f64; 6] {
        let [x, y, z] = self.xyz_mm;
        let [a, e, r] = self.zyz_deg;
        [x, y, z, a, e, r]
    }

    /// Refuses what no cell holds: a position beyond [`POS_LIMIT_MM`] or an angle beyond
    /// [`ANGLE_LIMIT_DEG`] (the controller would print a 309-digit number into the PDL).
    pub fn check(&self) -> Result<(), String> {
        for (i, v) in self.values().iter().enumerate() {
            let (limit, unit) = if i < 3 {
                (POS_LIMIT_MM, "mm")
            } else {
                (ANGLE_LIMIT_DEG, "deg")
            };
            if !v.is_finite() || v.abs() > limit {
                return Err(format!(
                    "value {}: {} is outside its valid range -{limit}..{limit} {unit}",
                    i + 1,
                    short(*v)
                ));
            }
        }
        Ok(())
    }
}

/// `v` for a message: in scientific notation when it is huge (1e308 has 309 digits).
pub fn short(v: f64) -> String {
    if v.abs() >= 1e9 {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// The largest |x|, |y| or |z| of a POS, mm (100 m: any robot cell).
pub const POS_LIMIT_MM: f64 = 100_000.0;
/// The largest |angle| of a POS, degrees.
pub const ANGLE_LIMIT_DEG: f64 = 360.0;
/// The largest |angle| of a joint pose, degrees (ten turns: some arms' axis 6 turns
/// +-2700); each axis is then held to its robot's own range.
pub const JOINT_LIMIT_DEG: f64 = 3600.0;

impl fmt::Display for Pos {
    /// `x,y,z,a,e,r`, as the command line takes it.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let v = self.values();
        write!(f, "{},{},{},{},{},{}", v[0], v[1], v[2], v[3], v[4], v[5])
    }
}

/// Parses six comma-separated numbers, naming what is wrong.
pub fn parse_six(s: &str) -> Result<[f64; 6], String> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    if parts.len() != 6 {
        return Err(format!(
            "expected 6 comma-separated numbers, got {}",
            parts.len()
        ));
    }
    let mut v = [0.0; 6];
    for (i, p) in parts.iter().enumerate() {
        v[i] = p
            .parse::<f64>()
            .ok()
            .filter(|x| x.is_finite())
            .ok_or_else(|| format!("value {}: `{p}` is not a finite number", i + 1))?;
    }
    Ok(v)
}

impl FromStr for Pos {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let v = parse_six(s)?;
        let pos = Pos {
            xyz_mm: [v[0], v[1], v[2]],
            zyz_deg: [v[3], v[4], v[5]],
        };
        pos.check()?;
        Ok(pos)
    }
}

/// Six joint angles in degrees (a `MOVE TO {j1, .., j6}` target).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct JointPose(pub [f64; 6]);

impl FromStr for JointPose {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let v = parse_six(s)?;
        if let Some(i) = v.iter().position(|a| a.abs() > JOINT_LIMIT_DEG) {
            return Err(format!(
                "j{}: {} deg is outside its valid range -{JOINT_LIMIT_DEG}..{JOINT_LIMIT_DEG} deg",
                i + 1,
                short(v[i])
            ));
        }
        Ok(JointPose(v))
    }
}

impl fmt::Display for JointPose {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let v = self.0;
        write!(f, "{},{},{},{},{},{}", v[0], v[1], v[2], v[3], v[4], v[5])
    }
}
