//! Comau POS values: x, y, z in mm and three ZYZ Euler angles in degrees (seed 4.2).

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
}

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
        Ok(Pos {
            xyz_mm: [v[0], v[1], v[2]],
            zyz_deg: [v[3], v[4], v[5]],
        })
    }
}

/// Six joint angles in degrees (a `MOVE TO {j1, .., j6}` target).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct JointPose(pub [f64; 6]);

impl FromStr for JointPose {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        parse_six(s).map(JointPose)
    }
}

impl fmt::Display for JointPose {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let v = self.0;
        write!(f, "{},{},{},{},{},{}", v[0], v[1], v[2], v[3], v[4], v[5])
    }
}
