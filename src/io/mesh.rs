//! A part's surface as a triangle mesh: STL (binary and ASCII) and Wavefront OBJ, in the
//! via-points' frame and unit (mm). Only the triangles are read; colours, materials,
//! texture coordinates and the files' own normals are not (the view shades each triangle by
//! its own geometry, since STL writers often leave the stored normal zero or wrong).
//!
//! Written here rather than with `stl_io` or `tobj`: their errors name no line or byte
//! (`tobj::LoadError::PositionParseError`, an `io::Error` "invalid data"), and a user with a
//! bad 40 MB export needs to know where it broke. Both formats are a few lines of grammar.

use std::path::Path;

/// A triangle mesh: corners in mm, three a triangle.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TriMesh {
    /// The file's name as given, for messages.
    pub name: String,
    pub triangles: Vec<[[f32; 3]; 3]>,
}

impl TriMesh {
    /// The box of the corners, mm (lo, hi); `None` for no triangles.
    pub fn bounds(&self) -> Option<([f32; 3], [f32; 3])> {
        let mut corners = self.triangles.iter().flatten();
        let first = *corners.next()?;
        Some(corners.fold((first, first), |(lo, hi), p| {
            (
                std::array::from_fn(|c| lo[c].min(p[c])),
                std::array::from_fn(|c| hi[c].max(p[c])),
            )
        }))
    }
}

/// A triangle's three corners, mm.
pub type Triangle = [[f32; 3]; 3];

/// A bad mesh file: the file, where in it (line or byte), and what.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{file}: {message}")]
pub struct MeshError {
    pub file: String,
    pub message: String,
}

/// Reads a mesh, STL or OBJ by its extension (`.stl`, `.obj`, any case).
pub fn load(path: &Path) -> Result<TriMesh, MeshError> {
    let file = path.display().to_string();
    let err = |message: String| MeshError {
        file: file.clone(),
        message,
    };
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let parse: fn(&[u8]) -> Result<Vec<Triangle>, String> = match ext.as_deref() {
        Some("stl") => parse_stl,
        Some("obj") => parse_obj,
        _ => {
            return Err(err(
                "not a mesh this reads: give an .stl (binary or ASCII) or .obj file".into(),
            ));
        }
    };
    if ext.as_deref() == Some("stl")
        && let Some(n) = binary_stl_count(path).filter(|n| *n > MAX_TRIANGLES)
    {
        // Refused by its header before the file is read.
        return Err(err(format!(
            "its header (bytes 80-83) gives {n} triangles, more than the {MAX_TRIANGLES} \
             the view draws: decimate the mesh"
        )));
    }
    let bytes =
        super::input_file::read_binary_capped(path, super::input_file::MESH_CAP).map_err(err)?;
    let triangles = parse(&bytes).map_err(err)?;
    Ok(TriMesh {
        name: path
            .file_name()
            .map_or(file.clone(), |n| n.to_string_lossy().into_owned()),
        triangles,
    })
}

/// The triangle count of a binary STL file from its header, read alone (84 bytes), where
/// the file's length is what that count says; None for any other file.
pub fn binary_stl_count(path: &Path) -> Option<usize> {
    use std::io::Read;
    // A regular file only: opening a named pipe would wait for its writer.
    let meta = std::fs::metadata(path).ok().filter(|m| m.is_file())?;
    let mut file = std::fs::File::open(path).ok()?;
    let len = meta.len();
    let mut head = [0u8; STL_HEAD];
    file.read_exact(&mut head).ok()?;
    let n = u32::from_le_bytes(head[80..84].try_into().expect("4 bytes")) as u64;
    (len == STL_HEAD as u64 + STL_RECORD as u64 * n).then_some(n as usize)
}

/// The most triangles a mesh may have: 3 million, whose vertices (84 bytes a triangle as
/// the view draws them) fit the 256 MiB a GPU buffer may hold at wgpu's default limits.
pub const MAX_TRIANGLES: usize = 3_000_000;

/// Bytes of a binary STL's header and triangle count, and of one triangle record.
const STL_HEAD: usize = 84;
const STL_RECORD: usize = 50;

/// An STL file, binary or ASCII. A binary file is one whose length is what its count says
/// (some binary writers begin the header with "solid" too); otherwise a file beginning
/// with "solid" is read as ASCII.
pub fn parse_stl(bytes: &[u8]) -> Result<Vec<[[f32; 3]; 3]>, String> {
    let count = (bytes.len() >= STL_HEAD)
        .then(|| u32::from_le_bytes(bytes[80..84].try_into().expect("4 bytes")) as usize);
    let binary_len = count.map(|n| STL_HEAD as u64 + STL_RECORD as u64 * n as u64);
    if binary_len == Some(bytes.len() as u64) {
        if let Some(n) = count.filter(|n| *n > MAX_TRIANGLES) {
            // Refused by its count, before the triangles are held.
            return Err(format!(
                "its header (bytes 80-83) gives {n} triangles, more than the {MAX_TRIANGLES} \
                 the view draws: decimate the mesh"
            ));
        }
        return nonempty(parse_stl_binary(&bytes[STL_HEAD..])?);
    }
    // Editors on Windows start a UTF-8 text with a byte-order mark.
    let body = bytes.strip_prefix(b"\xef\xbb\xbf").unwrap_or(bytes);
    let text_start = body.iter().position(|b| !b.is_ascii_whitespace());
    let solid = text_start.is_some_and(|i| body[i..].starts_with(b"solid"));
    // A binary file cut short may begin with "solid" too: text decides.
    let not_text = text(bytes).err();
    if solid && (not_text.is_none() || count.is_none()) {
        return parse_stl_ascii(bytes);
    }
    // Begins with "solid" but is not text: where it stops being text, for either reading.
    let not_ascii = match (solid, not_text) {
        (true, Some((line, at))) => {
            format!("not an ASCII STL (line {line}: not text at byte {at})")
        }
        _ => "not an ASCII STL (it does not begin with \"solid\")".to_string(),
    };
    Err(match (count, binary_len) {
        (Some(n), Some(len)) => format!(
            "{not_ascii}, and not a binary one: its header (bytes 80-83) gives {n} \
             triangles, which take {len} bytes, and the file has {}",
            bytes.len()
        ),
        _ => format!(
            "{} bytes: too short for a binary STL's 84-byte header, and {not_ascii}",
            bytes.len()
        ),
    })
}

fn parse_stl_binary(records: &[u8]) -> Result<Vec<[[f32; 3]; 3]>, String> {
    let f = |r: &[u8], k: usize| f32::from_le_bytes(r[4 * k..4 * k + 4].try_into().expect("4"));
    records
        .chunks_exact(STL_RECORD)
        .enumerate()
        .map(|(t, r)| {
            // 12 bytes of normal (not read), then three corners.
            let tri: [[f32; 3]; 3] =
                std::array::from_fn(|v| std::array::from_fn(|c| f(r, 3 + 3 * v + c)));
            match tri.iter().flatten().position(|x| !x.is_finite()) {
                None => Ok(tri),
                Some(k) => Err(format!(
                    "triangle {} (byte {}): corner {} is not a finite number",
                    t + 1,
                    STL_HEAD + t * STL_RECORD + 12 + 4 * k,
                    k / 3 + 1
                )),
            }
        })
        .collect()
}

/// Three numbers after a keyword, or why not.
fn three(words: &mut std::str::SplitAsciiWhitespace<'_>, what: &str) -> Result<[f32; 3], String> {
    let mut out = [0.0; 3];
    for (i, o) in out.iter_mut().enumerate() {
        let w = words
            .next()
            .ok_or_else(|| format!("{what} needs three numbers, {i} given"))?;
        *o = w
            .parse::<f32>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| format!("{what}: \"{w}\" is not a finite number"))?;
    }
    Ok(out)
}

/// `bytes` as text, or where it stops being text: its line and byte.
fn text(bytes: &[u8]) -> Result<&str, (usize, usize)> {
    let line_of = |at: usize| 1 + bytes[..at].iter().filter(|&&b| b == b'\n').count();
    let text = std::str::from_utf8(bytes).map_err(|e| {
        let at = e.valid_up_to();
        (line_of(at), at)
    })?;
    // A NUL byte is no text either (a binary file that happens to be valid UTF-8).
    if let Some(at) = text.find('\0') {
        return Err((line_of(at), at));
    }
    // Editors on Windows begin UTF-8 text with a byte-order mark: not the first word.
    Ok(text.strip_prefix('\u{feff}').unwrap_or(text))
}

fn parse_stl_ascii(bytes: &[u8]) -> Result<Vec<[[f32; 3]; 3]>, String> {
    let text = text(bytes).map_err(|(line, at)| {
        format!(
            "line {line}: not text at byte {at} (invalid UTF-8, or a NUL byte); an ASCII STL is text, a \
             binary one's length is 84 + 50 bytes a triangle"
        )
    })?;
    let mut triangles = Vec::new();
    let mut corners: Vec<[f32; 3]> = Vec::with_capacity(3);
    let mut in_facet = false;
    for (i, line) in text.lines().enumerate() {
        let at = |m: String| format!("line {}: {m}", i + 1);
        let mut words = line.split_ascii_whitespace();
        let Some(key) = words.next() else { continue };
        match key.to_ascii_lowercase().as_str() {
            "solid" | "endsolid" | "outer" | "endloop" => {}
            "facet" => {
                if in_facet {
                    return Err(at("\"facet\" before the last facet's \"endfacet\"".into()));
                }
                in_facet = true;
                corners.clear();
            }
            "vertex" => {
                if !in_facet {
                    return Err(at("\"vertex\" outside a facet".into()));
                }
                if corners.len() == 3 {
                    return Err(at(
                        "a facet of more than 3 vertices; STL facets are triangles".into(),
                    ));
                }
                corners.push(three(&mut words, "vertex").map_err(at)?);
            }
            "endfacet" => {
                if corners.len() != 3 {
                    return Err(at(format!(
                        "a facet of {} vertices; STL facets are triangles",
                        corners.len()
                    )));
                }
                triangles.push([corners[0], corners[1], corners[2]]);
                too_many(triangles.len()).map_err(at)?;
                in_facet = false;
            }
            other => {
                return Err(at(format!(
                    "\"{}\" is not an ASCII STL keyword (solid, facet, outer loop, vertex, \
                     endloop, endfacet, endsolid)",
                    clip(other)
                )));
            }
        }
    }
    if in_facet {
        return Err("the file ends inside a facet (no \"endfacet\")".into());
    }
    nonempty(triangles)
}

/// A word cut to a readable length for a message.
fn clip(w: &str) -> String {
    match w.char_indices().nth(40) {
        Some((i, _)) => format!("{}...", &w[..i]),
        None => w.to_string(),
    }
}

/// Refuses a text mesh as soon as it has read more than [`MAX_TRIANGLES`], so a file of
/// tiny faces (`f 1 1 1`, 8 bytes a triangle) never holds gigabytes first.
fn too_many(count: usize) -> Result<(), String> {
    match count > MAX_TRIANGLES {
        true => Err(format!(
            "more than the {MAX_TRIANGLES} triangles the view draws: decimate the mesh"
        )),
        false => Ok(()),
    }
}

/// The triangles read, refused when there are none or more than [`MAX_TRIANGLES`].
fn nonempty(triangles: Vec<[[f32; 3]; 3]>) -> Result<Vec<[[f32; 3]; 3]>, String> {
    if triangles.is_empty() {
        return Err("no triangles in the file".into());
    }
    let most = crate::planner::via_points::MAX_COORDINATE_MM as f32;
    if let Some((k, v)) = triangles
        .iter()
        .enumerate()
        .find_map(|(k, t)| t.iter().flatten().find(|v| v.abs() > most).map(|v| (k, *v)))
    {
        return Err(format!(
            "triangle {}: a coordinate of {v:e} mm is beyond any robot cell (at most {most} \
             mm: is the mesh in mm?)",
            k + 1
        ));
    }
    let area2 = |t: &[[f32; 3]; 3]| {
        let (a, b, c) = (t[0], t[1], t[2]);
        let u = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
        let w = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
        let x = [
            u[1] * w[2] - u[2] * w[1],
            u[2] * w[0] - u[0] * w[2],
            u[0] * w[1] - u[1] * w[0],
        ];
        x[0] * x[0] + x[1] * x[1] + x[2] * x[2]
    };
    if triangles.iter().all(|t| area2(t) == 0.0) {
        return Err(format!(
            "all {} triangles have zero area: the mesh draws nothing",
            triangles.len()
        ));
    }
    if triangles.len() > MAX_TRIANGLES {
        return Err(format!(
            "{} triangles, more than the {MAX_TRIANGLES} the view draws: decimate the mesh",
            triangles.len()
        ));
    }
    Ok(triangles)
}

/// A Wavefront OBJ: its `v` and `f` lines (a face of n corners as a fan of n - 2
/// triangles; indices from 1, negative ones counted back from the last vertex, `v/vt/vn`
/// read for `v`). Other statements (normals, texture coordinates, groups, materials, lines)
/// are passed over.
pub fn parse_obj(bytes: &[u8]) -> Result<Vec<[[f32; 3]; 3]>, String> {
    let text = text(bytes).map_err(|(line, at)| {
        format!(
            "line {line}: not text at byte {at} (invalid UTF-8, or a NUL byte): an OBJ file is text"
        )
    })?;
    let mut vertices: Vec<[f32; 3]> = Vec::new();
    let mut triangles = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let at = |m: String| format!("line {}: {m}", i + 1);
        let mut words = line.split_ascii_whitespace();
        match words.next() {
            Some("v") => {
                vertices.push(three(&mut words, "v").map_err(at)?);
                if vertices.len() > 3 * MAX_TRIANGLES {
                    return Err(at(format!(
                        "more than {} vertices, more than {MAX_TRIANGLES} triangles need: \
                         decimate the mesh",
                        3 * MAX_TRIANGLES
                    )));
                }
            }
            Some("f") => {
                let corners = words
                    .map(|w| obj_index(w, vertices.len()))
                    .collect::<Result<Vec<usize>, String>>()
                    .map_err(at)?;
                if corners.len() < 3 {
                    return Err(at(format!(
                        "a face needs at least 3 corners, {} given",
                        corners.len()
                    )));
                }
                for k in 1..corners.len() - 1 {
                    let c = [corners[0], corners[k], corners[k + 1]];
                    triangles.push(c.map(|j| vertices[j]));
                }
                too_many(triangles.len()).map_err(at)?;
            }
            _ => {}
        }
    }
    nonempty(triangles)
}

/// A face corner's vertex index (0-based) among the `count` read so far: `v`, `v/vt`,
/// `v/vt/vn` or `v//vn`, each index an integer (a trailing `/` or a word is refused).
fn obj_index(word: &str, count: usize) -> Result<usize, String> {
    let parts: Vec<&str> = word.split('/').collect();
    let int = |p: &str| p.parse::<i64>().is_ok();
    let well_formed = match parts.as_slice() {
        [_] => true,
        [_, vt] => int(vt),
        [_, vt, vn] => (vt.is_empty() || int(vt)) && int(vn),
        _ => false,
    };
    if !well_formed {
        return Err(format!(
            "face corner \"{}\" is not v, v/vt, v/vt/vn or v//vn",
            clip(word)
        ));
    }
    let v = parts[0];
    let k: i64 = v
        .parse()
        .map_err(|_| format!("face corner \"{}\" is not a vertex index", clip(word)))?;
    let index = match k {
        1.. => k - 1,
        0 => return Err("face index 0: OBJ indices start at 1".into()),
        _ => count as i64 + k,
    };
    if !(0..count as i64).contains(&index) {
        return Err(format!(
            "face index {k} refers to no vertex ({count} read before this line)"
        ));
    }
    Ok(index as usize)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn binary(tris: &[[[f32; 3]; 3]]) -> Vec<u8> {
        let mut b = vec![0u8; 80];
        b[..5].copy_from_slice(b"solid"); // as some binary writers do
        b.extend((tris.len() as u32).to_le_bytes());
        for t in tris {
            b.extend([0u8; 12]);
            for c in t.iter().flatten() {
                b.extend(c.to_le_bytes());
            }
            b.extend([0u8; 2]);
        }
        b
    }

    const TRI: [[f32; 3]; 3] = [[0.0, 0.0, 0.0], [10.0, 0.0, 0.0], [0.0, 10.0, 1.5]];

    #[test]
    fn binary_stl_is_read_and_a_short_or_bad_one_names_the_byte() {
        let b = binary(&[TRI, TRI]);
        assert_eq!(parse_stl(&b).unwrap(), vec![TRI, TRI]);
        let e = parse_stl(&b[..b.len() - 7]).unwrap_err();
        assert!(
            e.contains("gives 2 triangles, which take 184 bytes, and the file has 177"),
            "{e}"
        );
        let mut nan = b.clone();
        let at = 84 + 50 + 12 + 4 * 4; // triangle 2, corner 2's y
        nan[at..at + 4].copy_from_slice(&f32::NAN.to_le_bytes());
        let e = parse_stl(&nan).unwrap_err();
        assert_eq!(
            e,
            format!("triangle 2 (byte {at}): corner 2 is not a finite number")
        );
        assert!(parse_stl(b"abc").unwrap_err().contains("3 bytes"));
        // A count over the cap is refused by the header alone (the records are not read).
        let mut huge = vec![0u8; 84];
        huge[80..84].copy_from_slice(&(MAX_TRIANGLES as u32 + 1).to_le_bytes());
        huge.resize(84 + 50 * (MAX_TRIANGLES + 1), 0);
        assert!(
            parse_stl(&huge)
                .unwrap_err()
                .contains("more than the 3000000")
        );
        assert_eq!(
            parse_stl(&binary(&[])).unwrap_err(),
            "no triangles in the file"
        );
    }

    #[test]
    fn ascii_stl_is_read_and_errors_name_the_line() {
        let text = "solid part\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   \
                    vertex 10 0 0\n   vertex 0 10 1.5\n  endloop\n endfacet\nendsolid part\n";
        assert_eq!(parse_stl(text.as_bytes()).unwrap(), vec![TRI]);
        // A byte-order mark before "solid" (a Windows editor's) is not a binary file.
        let bom = format!("\u{feff}{text}");
        assert_eq!(parse_stl(bom.as_bytes()).unwrap(), vec![TRI]);
        let bad = text.replace("vertex 10 0 0", "vertex 10 zero 0");
        assert_eq!(
            parse_stl(bad.as_bytes()).unwrap_err(),
            "line 5: vertex: \"zero\" is not a finite number"
        );
        let bad = text.replace("   vertex 0 10 1.5\n", "");
        assert!(
            parse_stl(bad.as_bytes())
                .unwrap_err()
                .starts_with("line 7: a facet of 2")
        );
        let bad = text.replace("endfacet\nendsolid part\n", "");
        assert!(
            parse_stl(bad.as_bytes())
                .unwrap_err()
                .contains("ends inside a facet")
        );
        assert_eq!(
            parse_stl(b"solid empty\nendsolid empty\n").unwrap_err(),
            "no triangles in the file"
        );
        let bad = text.replace("outer loop", "outr loop");
        assert!(
            parse_stl(bad.as_bytes())
                .unwrap_err()
                .starts_with("line 3: \"outr\"")
        );
    }

    #[test]
    fn obj_faces_are_fans_and_indices_are_checked() {
        let text = "# a quad\nv 0 0 0\nv 10 0 0\nv 10 10 0\nv 0 10 0\nvn 0 0 1\n\
                    f 1/1/1 2/2/1 3/3/1 4/4/1\nf -4 -3 -2\n";
        let t = parse_obj(text.as_bytes()).unwrap();
        assert_eq!(t.len(), 3);
        assert_eq!(t[1], [[0.0, 0.0, 0.0], [10.0, 10.0, 0.0], [0.0, 10.0, 0.0]]);
        assert_eq!(t[2], [[0.0, 0.0, 0.0], [10.0, 0.0, 0.0], [10.0, 10.0, 0.0]]);
        let e = parse_obj(b"v 0 0 0\nv 1 0 0\nf 1 2 3\n").unwrap_err();
        assert_eq!(
            e,
            "line 3: face index 3 refers to no vertex (2 read before this line)"
        );
        let e = parse_obj(b"v 0 0\n").unwrap_err();
        assert_eq!(e, "line 1: v needs three numbers, 2 given");
        let e = parse_obj(b"v 0 0 0\nf 1 1\n").unwrap_err();
        assert!(e.starts_with("line 2: a face needs at least 3"), "{e}");
        assert!(
            parse_obj(b"v 0 0 0\n")
                .unwrap_err()
                .contains("no triangles")
        );
    }

    #[test]
    fn load_names_the_file_and_refuses_other_extensions() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("part.STL");
        std::fs::write(&p, binary(&[TRI])).unwrap();
        let m = load(&p).unwrap();
        assert_eq!((m.name.as_str(), m.triangles.len()), ("part.STL", 1));
        assert_eq!(m.bounds(), Some(([0.0, 0.0, 0.0], [10.0, 10.0, 1.5])));
        let q = dir.path().join("part.ply");
        std::fs::write(&q, b"ply").unwrap();
        let e = load(&q).unwrap_err().to_string();
        assert!(e.contains("part.ply: not a mesh this reads"), "{e}");
        let e = load(&dir.path().join("none.obj")).unwrap_err().to_string();
        assert!(e.contains("none.obj: cannot read"), "{e}");
    }

    #[test]
    fn the_obj_reader_is_as_strict_as_the_others() {
        let tri = "v 0 0 0\nv 10 0 0\nv 0 10 0\nf 1 2 3\n";
        // A byte-order mark is not the first word: the first vertex is kept.
        let bom = format!("\u{feff}{tri}");
        assert_eq!(
            parse_obj(bom.as_bytes()).unwrap(),
            parse_obj(tri.as_bytes()).unwrap()
        );
        for (text, want) in [
            (
                "v 0 0 0\nv 10 0 0\nv 0 10 0\nf 1/ 2/x 3//\n",
                "line 4: face corner \"1/\"",
            ),
            (
                "v 0 0 0\nv 10 0 0\nv 0 10 0\nf 1 2 3//\n",
                "face corner \"3//\"",
            ),
            (
                "v 0 0 0\nv 1\u{0}0 0 0\nv 0 10 0\nf 1 2 3\n",
                "line 2: not text",
            ),
            ("v 0 0 0\nv 0 0 0\nv 0 0 0\nf 1 2 3\n", "zero area"),
            (
                "v 0 0 0\nv 3e38 0 0\nv 0 10 0\nf 1 2 3\n",
                "beyond any robot cell",
            ),
        ] {
            let e = parse_obj(text.as_bytes()).unwrap_err();
            assert!(e.contains(want), "{text:?}: {e}");
        }
        for ok in [
            "f 1/1 2/2 3/3\n",
            "f 1/1/1 2/2/2 3/3/3\n",
            "f 1//1 2//2 3//3\n",
        ] {
            let text = format!("v 0 0 0\nv 10 0 0\nv 0 10 0\nvt 0 0\nvn 0 0 1\n{ok}");
            assert!(parse_obj(text.as_bytes()).is_ok(), "{ok}");
        }
    }
}
