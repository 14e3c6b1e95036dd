//! The robot description file (TOML): its loading, its parsing, and the NJ130-2.6 the
//! binary embeds. The description's own checks are [`Robot::validate`]'s; this module adds
//! what only the text shows (arrays of another length, a line to name).

use std::path::Path;

use crate::robot::Robot;

/// The default robot description, compiled in.
pub const NJ130_TOML: &str = include_str!("../../assets/nj130-2.6.toml");

/// The default NJ130-2.6.
pub fn nj130() -> Result<Robot, RobotError> {
    parse("nj130-2.6 (embedded)", NJ130_TOML)
}

/// Reads a robot file.
pub fn load(path: &Path) -> Result<Robot, RobotError> {
    let file = path.display().to_string();
    let err = |message| RobotError {
        file: file.clone(),
        message,
    };
    let bytes = super::input_file::read_capped(path, super::input_file::ROBOT_CAP).map_err(err)?;
    let text =
        String::from_utf8(bytes).map_err(|_| err("not a text file (invalid UTF-8)".into()))?;
    let mut robot = parse(&file, &text)?;
    // The links' meshes, relative to the robot file, checked now so a bad one is named
    // with the robot file.
    let dir = path.parent().unwrap_or(Path::new("."));
    robot.meshes = robot.meshes.map(|f| dir.join(f).display().to_string());
    link_meshes(&robot).map_err(err)?;
    Ok(robot)
}

/// The base's and the links' meshes the robot file names (`[meshes]`), each None where it
/// names none; an error names the key and the mesh file's own error.
pub fn link_meshes(robot: &Robot) -> Result<[Option<super::mesh::TriMesh>; 7], String> {
    let mut out: [Option<super::mesh::TriMesh>; 7] = Default::default();
    let mut total = 0;
    let over = |total: usize, key: &str| {
        format!(
            "meshes.{key}: {total} triangles in the arm's meshes so far, more than the \
             {MAX_ARM_TRIANGLES} an arm may have (the frame redraws it at every pose): \
             decimate them"
        )
    };
    // A binary STL's header alone says its count: the meshes refused before any is read.
    let mut told = 0;
    for (key, file) in robot.meshes.files() {
        told += file.map_or(0, |f| {
            super::mesh::binary_stl_count(Path::new(f)).unwrap_or(0)
        });
        if told > MAX_ARM_TRIANGLES {
            return Err(over(told, key));
        }
    }
    for (o, (key, file)) in out.iter_mut().zip(robot.meshes.files()) {
        if let Some(f) = file {
            let mesh = super::mesh::load(Path::new(f)).map_err(|e| format!("meshes.{key}: {e}"))?;
            total += mesh.triangles.len();
            if total > MAX_ARM_TRIANGLES {
                return Err(over(total, key));
            }
            *o = Some(mesh);
        }
    }
    Ok(out)
}

/// The most triangles a robot's meshes may have in all (docs/files.md, "Meshes").
pub const MAX_ARM_TRIANGLES: usize = 1_000_000;

/// Parses and checks a robot description; errors name the file and the field.
pub fn parse(file: &str, text: &str) -> Result<Robot, RobotError> {
    let err = |message: String| RobotError {
        file: file.into(),
        message,
    };
    let robot: Robot =
        toml::from_str(text).map_err(|e| err(e.to_string().trim_end().replace('\n', " ")))?;
    array_lengths(text).map_err(err)?;
    robot.validate().map_err(err)?;
    Ok(robot)
}

/// The arrays of a robot file and their lengths: serde's fixed arrays take the first six
/// of seven elements and drop the rest without a word.
const ARRAYS: [(&str, &str, usize); 9] = [
    ("", "home_deg", 6),
    ("kinematics", "offsets_deg", 6),
    ("kinematics", "signs", 6),
    ("uframe", "xyz_mm", 3),
    ("uframe", "zyz_deg", 3),
    ("tool", "xyz_mm", 3),
    ("tool", "zyz_deg", 3),
    ("base", "xyz_mm", 3),
    ("base", "zyz_deg", 3),
];

/// Refuses an array of a robot file with another length than its own, naming it and its
/// line.
fn array_lengths(text: &str) -> Result<(), String> {
    let value: toml::Table = text.parse().map_err(|e: toml::de::Error| e.to_string())?;
    for (table, key, len) in ARRAYS {
        let holder = if table.is_empty() {
            Some(&value)
        } else {
            value.get(table).and_then(|t| t.as_table())
        };
        let Some(toml::Value::Array(items)) = holder.and_then(|t| t.get(key)) else {
            continue;
        };
        if items.len() != len {
            let name = if table.is_empty() {
                key.to_string()
            } else {
                format!("{table}.{key}")
            };
            let line = key_line(text, table, key).map_or(String::new(), |i| format!("line {i}: "));
            return Err(format!(
                "{line}{name}: {} values given, it takes {len}",
                items.len()
            ));
        }
    }
    Ok(())
}

/// The line (1-based) of `key` in `table` of a TOML text (`table` empty: before any
/// table header); the same key in another table is not it.
fn key_line(text: &str, table: &str, key: &str) -> Option<usize> {
    let mut current = String::new();
    for (i, l) in text.lines().enumerate() {
        let l = l.trim();
        if let Some(name) = l.strip_prefix('[').and_then(|r| r.split(']').next()) {
            current = name.trim().to_string();
            continue;
        }
        let named = l
            .strip_prefix(key)
            .is_some_and(|rest| rest.trim_start().starts_with('='));
        if current == table && named {
            return Some(i + 1);
        }
    }
    None
}

/// A bad robot file.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{file}: {message}")]
pub struct RobotError {
    pub file: String,
    pub message: String,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn link_meshes_are_found_beside_the_robot_file_and_a_bad_one_is_named() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(
            dir.path().join("arm.obj"),
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
        )
        .unwrap();
        let text = format!("{NJ130_TOML}\n[meshes]\nlink2 = \"arm.obj\"\n");
        let p = dir.path().join("r.toml");
        std::fs::write(&p, &text).unwrap();
        let r = load(&p).unwrap();
        let meshes = link_meshes(&r).unwrap();
        assert_eq!(meshes[2].as_ref().unwrap().triangles.len(), 1);
        assert!(
            meshes
                .iter()
                .enumerate()
                .all(|(i, m)| i == 2 || m.is_none())
        );
        std::fs::write(dir.path().join("arm.obj"), "v 0 0 0\nf 1 2 3\n").unwrap();
        let e = load(&p).unwrap_err().to_string();
        assert!(
            e.contains("r.toml: meshes.link2:") && e.contains("arm.obj: line 2: face index 2"),
            "{e}"
        );
        let bad = format!("{NJ130_TOML}\n[meshes]\nlink7 = \"arm.obj\"\n");
        assert!(
            parse("r.toml", &bad)
                .unwrap_err()
                .to_string()
                .contains("link7")
        );
    }

    #[test]
    fn the_default_robot_parses() {
        let r = nj130().unwrap();
        assert_eq!(r.joints.len(), 6);
        assert_eq!(r.kinematics.c3, 1105.58);
    }

    #[test]
    fn bad_files_name_the_field() {
        let bad = NJ130_TOML.replace("max_speed_deg_s = 230.0", "max_speed_deg_s = -1.0");
        let e = parse("r.toml", &bad).unwrap_err().to_string();
        assert!(
            e.contains("r.toml: joints[6].max_speed_deg_s: must be > 0"),
            "{e}"
        );
        let bad = NJ130_TOML.replace("c2 = 1160.0", "c2 = \"long\"");
        let e = parse("r.toml", &bad).unwrap_err().to_string();
        assert!(e.contains("c2") && e.contains("r.toml"), "{e}");
        let bad = NJ130_TOML.replace("c4 = 165.0", "c4 = 165.0\nc5 = 3.0");
        assert!(
            parse("r.toml", &bad)
                .unwrap_err()
                .to_string()
                .contains("c5")
        );
        let five = NJ130_TOML
            .rsplitn(2, "[[joints]]  # axis 6")
            .last()
            .unwrap()
            .to_string()
            + "\n[uframe]\nxyz_mm = [1550.0, 0.0, 0.0]\nzyz_deg = [0.0, 0.0, 0.0]\n[tool]\nxyz_mm = [0.0, 0.0, 250.0]\nzyz_deg = [0.0, 0.0, 0.0]\n";
        let e = parse("r.toml", &five).unwrap_err().to_string();
        assert!(e.contains("joints: 5 axes"), "{e}");
    }

    #[test]
    fn an_over_long_array_is_named_at_its_own_table_s_line() {
        for table in ["tool", "base", "uframe"] {
            let text = NJ130_TOML.replace(
                &format!("[{table}]\nxyz_mm = ["),
                &format!("[{table}]\nxyz_mm = [1.0, "),
            );
            let text = if text.contains(&format!("[{table}]")) {
                text
            } else {
                format!(
                    "{NJ130_TOML}\n[{table}]\nxyz_mm = [1.0, 0.0, 0.0, 0.0]\nzyz_deg = [0.0, 0.0, 0.0]\n"
                )
            };
            let e = parse("r.toml", &text).unwrap_err().to_string();
            let want = key_line(&text, table, "xyz_mm").unwrap();
            let header = text
                .lines()
                .position(|l| l.trim() == format!("[{table}]"))
                .unwrap()
                + 1;
            assert_eq!(want, header + 1, "{table}");
            assert!(
                e.contains(&format!("line {want}: {table}.xyz_mm: 4 values given")),
                "{table}: {e}"
            );
        }
    }
}
