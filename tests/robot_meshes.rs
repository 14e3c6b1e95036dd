//! The NJ130-2.6's meshes where its own description puts them: the robot file's `[chain]`
//! (assets/nj130/chain.toml) against the URDF it transcribes (assets/nj130/
//! nj_130_2_6_arm.urdf.xacro, read here with its own joints, origins, axes and mimic
//! joints), every link's frame and every mesh's at seeded joint poses, the parallelogram's
//! rods and the motors included; and the chain's flange on the kinematics' own.

use nalgebra::{Point3, Rotation3, Translation3, Unit, Vector3};
use pathtune::frames::Pose;
use pathtune::io::robot_file;
use rand::{RngExt, SeedableRng};
use std::collections::HashMap;

const URDF: &str = include_str!("../assets/nj130/nj_130_2_6_arm.urdf.xacro");

/// A xacro value: a number, or `${...}` with + - * /, unary minus, `pi` and `radians(x)`.
fn value(text: &str) -> f64 {
    let t = text.trim();
    let Some(inner) = t.strip_prefix("${").and_then(|r| r.strip_suffix('}')) else {
        return t.parse().unwrap_or_else(|_| panic!("not a number: {t}"));
    };
    let tokens: Vec<char> = inner.chars().filter(|c| !c.is_whitespace()).collect();
    let mut at = 0;
    let v = sum(&tokens, &mut at);
    assert_eq!(at, tokens.len(), "left over in {t}");
    v
}

fn sum(t: &[char], at: &mut usize) -> f64 {
    let mut v = product(t, at);
    while *at < t.len() && (t[*at] == '+' || t[*at] == '-') {
        let plus = t[*at] == '+';
        *at += 1;
        let w = product(t, at);
        v = if plus { v + w } else { v - w };
    }
    v
}

fn product(t: &[char], at: &mut usize) -> f64 {
    let mut v = atom(t, at);
    while *at < t.len() && (t[*at] == '*' || t[*at] == '/') {
        let times = t[*at] == '*';
        *at += 1;
        let w = atom(t, at);
        v = if times { v * w } else { v / w };
    }
    v
}

fn atom(t: &[char], at: &mut usize) -> f64 {
    if t[*at] == '-' {
        *at += 1;
        return -atom(t, at);
    }
    if t[*at] == '(' {
        *at += 1;
        let v = sum(t, at);
        *at += 1;
        return v;
    }
    let start = *at;
    while *at < t.len() && (t[*at].is_alphanumeric() || t[*at] == '.' || t[*at] == '_') {
        *at += 1;
    }
    let word: String = t[start..*at].iter().collect();
    match word.as_str() {
        "pi" => std::f64::consts::PI,
        "radians" => atom(t, at).to_radians(),
        w => w.parse().unwrap_or_else(|_| panic!("not a number: {w}")),
    }
}

/// The attribute `name` of the first element `tag` in `text`.
fn attr(text: &str, tag: &str, name: &str) -> Option<String> {
    let start = text.find(&format!("<{tag} "))?;
    let element = &text[start..start + text[start..].find('>')?];
    let key = format!("{name}=\"");
    let from = element.find(&key)? + key.len();
    Some(element[from..from + element[from..].find('"')?].to_string())
}

/// Three values split at the spaces outside `${...}` (`0 ${pi} ${radians(-5 - 90)}`).
fn triple(s: &str) -> [f64; 3] {
    let (mut parts, mut word, mut depth) = (Vec::new(), String::new(), 0);
    for c in s.chars() {
        match c {
            '{' => depth += 1,
            '}' => depth -= 1,
            _ => {}
        }
        if c.is_whitespace() && depth == 0 {
            if !word.is_empty() {
                parts.push(value(&word));
                word.clear();
            }
        } else {
            word.push(c);
        }
    }
    if !word.is_empty() {
        parts.push(value(&word));
    }
    assert_eq!(parts.len(), 3, "{s}");
    [parts[0], parts[1], parts[2]]
}

/// An origin of the URDF: metres and roll, pitch, yaw in radians, as a pose in mm.
fn origin(xyz_m: [f64; 3], rpy: [f64; 3]) -> Pose {
    Pose::from_parts(
        Translation3::from(xyz_m.map(|v| 1000.0 * v)),
        Rotation3::from_euler_angles(rpy[0], rpy[1], rpy[2]),
    )
}

/// One joint of the URDF: its links, origin, axis, and the joint it mimics, if any.
struct Joint {
    name: String,
    parent: String,
    child: String,
    origin: Pose,
    axis: Vector3<f64>,
    mimic: Option<(String, f64, f64)>,
}

fn joints() -> Vec<Joint> {
    URDF.split("<joint ")
        .skip(1)
        .map(|body| {
            let body = format!("<joint {}", &body[..body.find("</joint>").unwrap()]);
            let mimic = attr(&body, "mimic", "joint").map(|j| {
                let k = attr(&body, "mimic", "multiplier").map_or(1.0, |v| value(&v));
                let o = attr(&body, "mimic", "offset").map_or(0.0, |v| value(&v));
                (j, k, o)
            });
            Joint {
                name: attr(&body, "joint", "name").unwrap(),
                parent: attr(&body, "parent", "link").unwrap(),
                child: attr(&body, "child", "link").unwrap(),
                origin: origin(
                    triple(&attr(&body, "origin", "xyz").unwrap()),
                    triple(&attr(&body, "origin", "rpy").unwrap()),
                ),
                axis: Vector3::from(triple(&attr(&body, "axis", "xyz").unwrap())),
                mimic,
            }
        })
        .collect()
}

/// Each URDF link's frame in the base frame, mm, at the controller's joint values `q`
/// (rad): the six actuated joints in chain order are axes 1-6.
fn urdf_frames(joints: &[Joint], q: [f64; 6]) -> HashMap<String, Pose> {
    const AXES: [&str; 6] = [
        "waist",
        "shoulder",
        "elbow_active",
        "forearm_roll",
        "wrist_angle",
        "wrist_rotate",
    ];
    let angle = |j: &Joint| match &j.mimic {
        Some((of, k, o)) => k * q[AXES.iter().position(|a| a == of).unwrap()] + o,
        None => {
            q[AXES
                .iter()
                .position(|a| *a == j.name)
                .expect("an actuated joint")]
        }
    };
    let mut frames = HashMap::from([("base_link".to_string(), Pose::identity())]);
    while frames.len() <= joints.len() {
        for j in joints {
            if frames.contains_key(&j.child) {
                continue;
            }
            if let Some(p) = frames.get(&j.parent).copied() {
                let turn = Rotation3::from_axis_angle(&Unit::new_normalize(j.axis), angle(j));
                frames.insert(j.child.clone(), p * j.origin * turn);
            }
        }
    }
    frames
}

/// Each mesh the URDF hangs on a link, with its origin: (mesh name, link, origin).
fn urdf_meshes() -> Vec<(String, String, Pose)> {
    let mut out = Vec::new();
    for body in URDF.split("<link name=\"").skip(1) {
        let link = body[..body.find('"').unwrap()].to_string();
        let body = &body[..body.find("</link>").unwrap_or(body.len())];
        for call in body.split("<xacro:add_visual_and_collision ").skip(1) {
            let call = format!("<m {}>", &call[..call.find("/>").unwrap()]);
            let mesh = attr(&call, "m", "link_name").unwrap();
            let at = origin(
                triple(&attr(&call, "m", "xyz").unwrap()),
                triple(&attr(&call, "m", "rpy").unwrap()),
            );
            out.push((mesh, link.clone(), at));
        }
    }
    out
}

fn close(a: &Pose, b: &Pose) -> (f64, f64) {
    (
        (a.translation.vector - b.translation.vector).norm(),
        pathtune::robot::chain::angle_between(a, b),
    )
}

#[test]
fn every_mesh_of_the_nj130_sits_where_its_urdf_puts_it() {
    let robot = robot_file::nj130().unwrap();
    let chain = robot
        .chain
        .as_ref()
        .expect("the embedded NJ130 has its chain");
    let joints = joints();
    assert_eq!(
        joints.len(),
        10,
        "the URDF's joints, the four mimic ones included"
    );
    let meshes = urdf_meshes();
    assert_eq!(meshes.len(), 15, "links 0-9 and five motors");
    let mut rng = rand::rngs::StdRng::seed_from_u64(44);
    for trial in 0..200 {
        let q: [f64; 6] = std::array::from_fn(|a| {
            let j = &robot.joints[a];
            // Axis 6's range is ten turns: a turn either way is enough.
            let (lo, hi) = (j.min_deg.max(-400.0), j.max_deg.min(400.0));
            if trial == 0 {
                0.0
            } else {
                rng.random_range(lo..hi)
            }
            .to_radians()
        });
        let want = urdf_frames(&joints, q);
        let got = chain.poses(q);
        for (name, pose) in &want {
            if name == "base_link" {
                continue;
            }
            let i = chain
                .index(name)
                .unwrap_or_else(|| panic!("{name} is not in the chain"));
            let (mm, deg) = close(&got[i], pose);
            assert!(
                mm < 1e-6 && deg < 1e-6,
                "{name} at {q:?}: {mm} mm, {deg} deg off"
            );
        }
        // Each mesh's frame: its link's frame times its origin in the URDF; in the chain,
        // the frame of the link that carries that mesh times the mesh's own origin.
        for (mesh, link, at) in &meshes {
            let file = format!("{mesh}.stl");
            let l = chain
                .links
                .iter()
                .position(|l| l.mesh.as_deref().is_some_and(|m| m.ends_with(&file)))
                .unwrap_or_else(|| panic!("no link of the chain carries {file}"));
            let c = &chain.links[l];
            let ours = got[l] * pathtune::robot::chain::origin(c.mesh_xyz_mm, c.mesh_rpy_deg);
            let (mm, deg) = close(&ours, &(want[link] * at));
            assert!(
                mm < 1e-6 && deg < 1e-6,
                "{file} at {q:?}: {mm} mm, {deg} deg off"
            );
        }
        // The flange: the chain's and the kinematics'.
        let (mm, deg) = close(&chain.flange_pose(q), &robot.kinematics.forward(q));
        assert!(
            mm < 1e-6 && deg < 1e-6,
            "flange at {q:?}: {mm} mm, {deg} deg off"
        );
    }
}

/// The meshes as drawn: every one loaded, in mm (the arm's size, not a thousandth of it),
/// each link's mesh moving with the axes that move it and with no other.
#[test]
fn the_nj130s_meshes_load_in_mm_and_move_with_their_axes() {
    let robot = robot_file::nj130().unwrap();
    let chain = robot.chain.as_ref().unwrap();
    let meshes = robot_file::link_meshes(&robot).unwrap();
    assert_eq!(meshes.chained.len(), 15);
    let triangles: usize = meshes.chained.iter().map(|(_, m)| m.triangles.len()).sum();
    assert_eq!(triangles, 5816);
    // At the zero pose every link stands straight up: 0.83 + 1.16 + 1.11 + 0.17 m to the
    // flange, the base and the first link reaching forward 0.35 m past axis 1 and more.
    let q0 = [0.0; 6];
    let frames = chain.poses(q0);
    let corners = meshes.chained.iter().flat_map(|(i, m)| {
        let f = frames[*i];
        m.triangles
            .iter()
            .flatten()
            .map(move |c| f * Point3::new(c[0] as f64, c[1] as f64, c[2] as f64))
    });
    let top = corners.clone().map(|p| p.z).fold(f64::MIN, f64::max);
    let reach = corners.map(|p| p.x).fold(f64::MIN, f64::max);
    assert!((3260.0..3600.0).contains(&top), "top {top} mm");
    assert!((350.0..1200.0).contains(&reach), "reach {reach} mm");
    let moved_by = chain.moved_by();
    for axis in 0..6 {
        let mut q = q0;
        q[axis] = 0.3;
        let turned = chain.poses(q);
        for (i, _) in &meshes.chained {
            let (mm, deg) = close(&frames[*i], &turned[*i]);
            let moved = mm > 1e-9 || deg > 1e-9;
            assert_eq!(
                moved,
                chain_moves(chain, *i, axis),
                "{} and axis {}",
                chain.links[*i].name,
                axis + 1
            );
        }
    }
    // The tint: the highest axis that moves the link.
    for (i, l) in chain.links.iter().enumerate() {
        let highest = (0..6)
            .filter(|a| chain_moves(chain, i, *a))
            .map(|a| a + 1)
            .max();
        assert_eq!(moved_by[i], highest.unwrap_or(0), "{}", l.name);
    }
}

/// Whether `axis` turns link `i` or one of its parents.
fn chain_moves(chain: &pathtune::robot::chain::Chain, i: usize, axis: usize) -> bool {
    let l = &chain.links[i];
    l.turn[axis] != 0.0
        || chain
            .index(&l.parent)
            .is_some_and(|p| chain_moves(chain, p, axis))
}

/// A chain whose flange is not the kinematics' is refused, naming how far and where; one
/// whose parent comes after it, too.
#[test]
fn a_chain_off_the_kinematics_is_refused_with_its_distance() {
    let text = format!(
        "{}\n{}",
        robot_file::NJ130_TOML,
        robot_file::NJ130_CHAIN_TOML
            .replace("xyz_mm = [0.0, 1160.0, 0.0]", "xyz_mm = [0.0, 1170.0, 0.0]")
    );
    let e = robot_file::parse("r.toml", &text).unwrap_err().to_string();
    assert!(
        e.contains("r.toml: chain: its flange (link_7) lies") && e.contains("mm"),
        "{e}"
    );
    let swapped =
        robot_file::NJ130_CHAIN_TOML.replace("parent = \"base_link\"", "parent = \"link_2\"");
    let e = robot_file::parse("r.toml", &format!("{}\n{swapped}", robot_file::NJ130_TOML))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("chain.links[2] (link_1_and_motors).parent"),
        "{e}"
    );
    let long = robot_file::NJ130_CHAIN_TOML.replace(
        "turn = [1.0, 0.0, 0.0, 0.0, 0.0, 0.0]",
        "turn = [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]",
    );
    let e = robot_file::parse("r.toml", &format!("{}\n{long}", robot_file::NJ130_TOML))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("turn") && e.contains("7 values given, it takes 6"),
        "{e}"
    );
}
