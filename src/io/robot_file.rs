//! The robot description file (TOML): its loading, its parsing, and the NJ130-2.6 the
//! binary embeds. The description's own checks are [`Robot::validate`]'s; this module adds
//! what only the text shows (arrays of another length, a line to name).

use std::path::Path;

use super::mesh::TriMesh;
use crate::robot::Robot;
use crate::robot::chain::ChainLink;

/// The default robot description, compiled in.
pub const NJ130_TOML: &str = include_str!("../../assets/nj130-2.6.toml");

/// The NJ130-2.6's links as a chain with its meshes (assets/nj130/README.md), apart from
/// [`NJ130_TOML`] so that a copy of that file drawn elsewhere needs no meshes beside it.
pub const NJ130_CHAIN_TOML: &str = include_str!("../../assets/nj130/chain.toml");

/// The default NJ130-2.6, drawn with its own meshes.
pub fn nj130() -> Result<Robot, RobotError> {
    let text = format!("{NJ130_TOML}\n{NJ130_CHAIN_TOML}");
    let mut robot = parse("nj130-2.6 (embedded)", &text)?;
    if let Some(c) = &mut robot.chain {
        c.map_meshes(|f| format!("{EMBEDDED}{f}"));
    }
    Ok(robot)
}

/// The prefix of a mesh the binary embeds: a robot file's own paths are joined to its
/// folder, so none begins with it.
const EMBEDDED: &str = "embedded:";

/// The NJ130-2.6's meshes (assets/nj130/README.md: their source and licence).
const EMBEDDED_MESHES: [(&str, &[u8]); 15] = [
    (
        "link_0.stl",
        include_bytes!("../../assets/nj130/link_0.stl"),
    ),
    (
        "link_1.stl",
        include_bytes!("../../assets/nj130/link_1.stl"),
    ),
    (
        "link_2.stl",
        include_bytes!("../../assets/nj130/link_2.stl"),
    ),
    (
        "link_3.stl",
        include_bytes!("../../assets/nj130/link_3.stl"),
    ),
    (
        "link_4.stl",
        include_bytes!("../../assets/nj130/link_4.stl"),
    ),
    (
        "link_5.stl",
        include_bytes!("../../assets/nj130/link_5.stl"),
    ),
    (
        "link_6.stl",
        include_bytes!("../../assets/nj130/link_6.stl"),
    ),
    (
        "link_7.stl",
        include_bytes!("../../assets/nj130/link_7.stl"),
    ),
    (
        "link_8.stl",
        include_bytes!("../../assets/nj130/link_8.stl"),
    ),
    (
        "link_9.stl",
        include_bytes!("../../assets/nj130/link_9.stl"),
    ),
    (
        "motor_bottom.stl",
        include_bytes!("../../assets/nj130/motor_bottom.stl"),
    ),
    (
        "motor_left.stl",
        include_bytes!("../../assets/nj130/motor_left.stl"),
    ),
    (
        "motor_right.stl",
        include_bytes!("../../assets/nj130/motor_right.stl"),
    ),
    (
        "motor_top.stl",
        include_bytes!("../../assets/nj130/motor_top.stl"),
    ),
    (
        "motor_wrist.stl",
        include_bytes!("../../assets/nj130/motor_wrist.stl"),
    ),
];

/// A mesh file or, for the `embedded:` prefix, one the binary embeds.
fn load_mesh(file: &str) -> Result<TriMesh, String> {
    let Some(name) = file.strip_prefix(EMBEDDED) else {
        return super::mesh::load(Path::new(file)).map_err(|e| e.to_string());
    };
    let bytes = EMBEDDED_MESHES
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, b)| *b)
        .ok_or_else(|| format!("{name}: no such embedded mesh"))?;
    Ok(TriMesh {
        name: name.into(),
        triangles: super::mesh::parse_stl(bytes).map_err(|e| format!("{name}: {e}"))?,
    })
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
    if let Some(c) = &mut robot.chain {
        c.map_meshes(|f| dir.join(f).display().to_string());
    }
    link_meshes(&robot).map_err(err)?;
    Ok(robot)
}

/// The meshes of an arm as drawn: the `[meshes]` table's (the base and links 1-6, each in
/// the base frame at the model's zero pose), and the chain's, each with its link's index
/// and in that link's frame, mm.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ArmMeshes {
    pub fixed: [Option<TriMesh>; 7],
    pub chained: Vec<(usize, TriMesh)>,
}

/// Where a mesh a robot file names goes: a `[meshes]` slot (0 the base, i link i), or the
/// chain link (its index) that carries it.
enum Slot<'a> {
    Fixed(usize),
    Chained(usize, &'a ChainLink),
}

/// The meshes the robot file names (`[meshes]` and `[chain]`); an error names the key or
/// the link, and the mesh file's own error.
pub fn link_meshes(robot: &Robot) -> Result<ArmMeshes, String> {
    let mut out = ArmMeshes::default();
    let mut total = 0;
    let over = |total: usize, key: &str| {
        format!(
            "{key}: {total} triangles in the arm's meshes so far, more than the \
             {MAX_ARM_TRIANGLES} an arm may have (the frame redraws it at every pose): \
             decimate them"
        )
    };
    let fixed = robot
        .meshes
        .files()
        .into_iter()
        .enumerate()
        .filter_map(|(i, (key, f))| f.map(|f| (format!("meshes.{key}"), f, Slot::Fixed(i))));
    let chained = robot.chain.iter().flat_map(|c| {
        c.links.iter().enumerate().filter_map(|(i, l)| {
            l.mesh.as_deref().map(|f| {
                let key = format!("chain.links[{}] ({}).mesh", i + 1, l.name);
                (key, f, Slot::Chained(i, l))
            })
        })
    });
    let named: Vec<(String, &str, Slot)> = fixed.chain(chained).collect();
    // A binary STL's header alone says its count: the meshes refused before any is read.
    let mut told = 0;
    for (key, file, _) in &named {
        told += super::mesh::binary_stl_count(Path::new(file)).unwrap_or(0);
        if told > MAX_ARM_TRIANGLES {
            return Err(over(told, key));
        }
    }
    for (key, file, slot) in named {
        let mut mesh = load_mesh(file).map_err(|e| format!("{key}: {e}"))?;
        total += mesh.triangles.len();
        if total > MAX_ARM_TRIANGLES {
            return Err(over(total, &key));
        }
        match slot {
            Slot::Fixed(i) => out.fixed[i] = Some(mesh),
            Slot::Chained(i, l) => {
                place(&mut mesh, l);
                out.chained.push((i, mesh));
            }
        }
    }
    Ok(out)
}

/// A chain link's mesh moved into its link's frame: scaled to mm, then placed by its
/// origin.
fn place(mesh: &mut TriMesh, l: &ChainLink) {
    let at = crate::robot::chain::origin(l.mesh_xyz_mm, l.mesh_rpy_deg);
    let k = l.mesh_scale;
    for t in &mut mesh.triangles {
        for c in t.iter_mut() {
            let p = at * nalgebra::Point3::new(k * c[0] as f64, k * c[1] as f64, k * c[2] as f64);
            *c = [p.x as f32, p.y as f32, p.z as f32];
        }
    }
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
    chain_array_lengths(&value)
}

/// [`array_lengths`] for the chain: its flange's origin and each link's arrays, named by
/// the link (an array of tables has no single line to give).
fn chain_array_lengths(value: &toml::Table) -> Result<(), String> {
    let Some(chain) = value.get("chain").and_then(|c| c.as_table()) else {
        return Ok(());
    };
    // The length of an array of another length than `len`.
    let wrong = |holder: &toml::Table, key: &str, len: usize| match holder.get(key) {
        Some(toml::Value::Array(a)) if a.len() != len => Some(a.len()),
        _ => None,
    };
    for key in ["flange_xyz_mm", "flange_rpy_deg"] {
        if let Some(n) = wrong(chain, key, 3) {
            return Err(format!("chain.{key}: {n} values given, it takes 3"));
        }
    }
    let links = chain.get("links").and_then(|l| l.as_array());
    for (i, link) in links.into_iter().flatten().enumerate() {
        let Some(link) = link.as_table() else {
            continue;
        };
        for (key, len) in [
            ("xyz_mm", 3),
            ("rpy_deg", 3),
            ("turn", 6),
            ("mesh_xyz_mm", 3),
            ("mesh_rpy_deg", 3),
        ] {
            if let Some(n) = wrong(link, key, len) {
                let name = link.get("name").and_then(|n| n.as_str()).unwrap_or("?");
                return Err(format!(
                    "chain.links[{}] ({name}).{key}: {n} values given, it takes {len}",
                    i + 1
                ));
            }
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
        assert_eq!(meshes.fixed[2].as_ref().unwrap().triangles.len(), 1);
        assert!(meshes.chained.is_empty());
        assert!(
            meshes
                .fixed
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
