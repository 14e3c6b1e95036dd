//! Meshes for the tests: a binary and an OBJ writer, and the height of a triangle over a
//! point.

/// A binary STL of `triangles` (mm), its stored normals each triangle's own.
pub fn binary_stl(header: &str, triangles: &[[[f64; 3]; 3]]) -> Vec<u8> {
    let mut b = vec![0u8; 80];
    let h = header.as_bytes();
    b[..h.len().min(80)].copy_from_slice(&h[..h.len().min(80)]);
    b.extend((triangles.len() as u32).to_le_bytes());
    for t in triangles {
        let e1 = [0, 1, 2].map(|c| t[1][c] - t[0][c]);
        let e2 = [0, 1, 2].map(|c| t[2][c] - t[0][c]);
        let n = [
            e1[1] * e2[2] - e1[2] * e2[1],
            e1[2] * e2[0] - e1[0] * e2[2],
            e1[0] * e2[1] - e1[1] * e2[0],
        ];
        let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt().max(1e-30);
        for v in n.iter().map(|v| v / len).chain(t.iter().flatten().copied()) {
            b.extend((v as f32).to_le_bytes());
        }
        b.extend([0u8; 2]);
    }
    b
}

/// The same triangles as an OBJ text: every corner a `v`, every triangle an `f`.
pub fn obj(triangles: &[[[f64; 3]; 3]]) -> String {
    let mut out = String::from("# made by pathtune's tests\no part\n");
    for t in triangles {
        for p in t {
            out += &format!("v {} {} {}\n", p[0], p[1], p[2]);
        }
    }
    for k in 0..triangles.len() {
        out += &format!("f {} {} {}\n", 3 * k + 1, 3 * k + 2, 3 * k + 3);
    }
    out
}

/// The height of triangle `t`'s plane over (x, y), where (x, y) lies within its shadow.
pub fn height_over(t: &[[f32; 3]; 3], x: f32, y: f32) -> Option<f32> {
    let [a, b, c] = *t;
    let d = (b[1] - c[1]) * (a[0] - c[0]) + (c[0] - b[0]) * (a[1] - c[1]);
    if d.abs() < 1e-12 {
        return None;
    }
    let l1 = ((b[1] - c[1]) * (x - c[0]) + (c[0] - b[0]) * (y - c[1])) / d;
    let l2 = ((c[1] - a[1]) * (x - c[0]) + (a[0] - c[0]) * (y - c[1])) / d;
    let l3 = 1.0 - l1 - l2;
    let eps = -1e-5;
    (l1 >= eps && l2 >= eps && l3 >= eps).then_some(l1 * a[2] + l2 * b[2] + l3 * c[2])
}
