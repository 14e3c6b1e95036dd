//! Forward and inverse kinematics of an ortho-parallel arm with a spherical wrist, after
//! Brandstoetter, Angerer and Hofbaur, "An analytical solution of the inverse kinematics
//! problem of industrial serial manipulators with an ortho-parallel basis and a spherical
//! wrist" (2014).
//!
//! Written here rather than taken from the `rs-opw-kinematics` crate: that crate pins an
//! older nalgebra (0.33, beside our 0.35) and brings a path planner with its own random and
//! collision stacks, and along a trajectory we want one closed-form branch per sample, not
//! eight solutions sorted each time.
//!
//! Model (all joints zero: every link straight up): wrist centre
//! c = Rz(t1) [c2 sin t2 + k sin(t2 + t3 + psi3) + a1, b, c2 cos t2 + k cos(t2 + t3 + psi3)] + [0, 0, c1],
//! k = sqrt(a2^2 + c3^2), psi3 = atan2(a2, c3); orientation R = Rz(t1) Ry(t2 + t3) Rz(t4) Ry(t5) Rz(t6);
//! flange p = c + c4 R e_z. Joint values of the robot: q = sign * t - offset, except that a
//! parallelogram-driven axis 3 ([`Opw::forearm_absolute`]) reads q3 = sign3 (t2 + t3) - offset3.

use serde::{Deserialize, Serialize};

use super::lanes::{LANES, Lanes, Num};
use crate::frames::Pose;
use crate::frames::pose;

/// OPW parameters (mm) and the map to the robot's joint conventions.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Opw {
    pub a1: f64,
    pub a2: f64,
    pub b: f64,
    pub c1: f64,
    pub c2: f64,
    pub c3: f64,
    pub c4: f64,
    pub offsets_deg: [f64; 6],
    pub signs: [i8; 6],
    /// Axis 3 is driven through a parallelogram, so the controller reads the forearm's own
    /// angle: q3 = sign3 (t2 + t3) - offset3 instead of sign3 t3 - offset3.
    #[serde(default)]
    pub forearm_absolute: bool,
}

fn rz(t: f64) -> [[f64; 3]; 3] {
    let (s, c) = t.sin_cos();
    [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]
}

fn ry(t: f64) -> [[f64; 3]; 3] {
    let (s, c) = t.sin_cos();
    [[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]]
}

fn rot(r: [[f64; 3]; 3]) -> Pose {
    pose::pose(r, [0.0; 3])
}

/// An angle as a vector (r cos t, r sin t), r > 0: sums and differences by complex
/// multiplication, with no trigonometric call. Only the angle counts, so a turn is scaled
/// to unit length ([`Turn::unit`]) only where its cosine and sine are used as such. `F` is
/// one sample's number or one a lane ([`Lanes`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Turn<F = f64> {
    pub c: F,
    pub s: F,
}

impl<F: Num> Turn<F> {
    /// The angle atan2(y, x) of (x, y); (1, 0) for the zero vector, as atan2(0, 0) = 0.
    fn of(x: F, y: F) -> Self {
        let zero = F::both_zero(x, y);
        Self {
            c: F::select(zero, F::splat(1.0), x),
            s: F::select(zero, F::splat(0.0), y),
        }
    }

    /// The same angle at unit length: (cos t, sin t).
    fn unit(self) -> Self {
        let inv = F::splat(1.0) / (self.c * self.c + self.s * self.s).sqrt();
        Self {
            c: self.c * inv,
            s: self.s * inv,
        }
    }

    /// acos(x) for x within rounding of [-1, 1].
    fn of_cos(x: F) -> Self {
        let c = x.clamp(-1.0, 1.0);
        Self {
            c,
            s: (F::splat(1.0) - c * c).max(F::splat(0.0)).sqrt(),
        }
    }

    fn plus(self, o: Self) -> Self {
        Self {
            c: self.c * o.c - self.s * o.s,
            s: self.s * o.c + self.c * o.s,
        }
    }

    fn minus(self, o: Self) -> Self {
        self.plus(o.conj())
    }

    /// The negated angle.
    fn conj(self) -> Self {
        Self {
            c: self.c,
            s: -self.s,
        }
    }

    /// The angle plus pi.
    fn opposite(self) -> Self {
        Self {
            c: -self.c,
            s: -self.s,
        }
    }
}

impl Turn {
    /// The angle in (-pi, pi].
    fn angle(self) -> f64 {
        self.s.atan2(self.c)
    }
}

impl Turn<Lanes> {
    /// Lane `l`'s turn.
    fn lane(self, l: usize) -> Turn {
        Turn {
            c: self.c.0[l],
            s: self.s.0[l],
        }
    }
}

/// The angle of a turn known to be small, rad: for |tan| < 0.02 the series of atan to the
/// 9th power (the first term left out is below 2e-20), else atan2.
fn small_angle(d: Turn) -> f64 {
    if is_small(d) {
        atan_series(d.s / d.c)
    } else {
        d.angle()
    }
}

/// [`small_angle`] lane by lane: the series on every lane at once, atan2 where it is not
/// small.
#[inline(always)]
fn small_angles(d: Turn<Lanes>) -> Lanes {
    let series = atan_series(d.s / d.c);
    Lanes(std::array::from_fn(|l| {
        let dl = d.lane(l);
        if is_small(dl) {
            series.0[l]
        } else {
            dl.angle()
        }
    }))
}

/// Whether [`atan_series`] of the turn's tangent is exact.
fn is_small(d: Turn) -> bool {
    d.c > 0.0 && d.s.abs() < 0.02 * d.c
}

/// atan(x) for |x| < 0.02: x (1 - x^2/3 + x^4/5 - x^6/7 + x^8/9).
#[inline(always)]
fn atan_series<F: Num>(x: F) -> F {
    let x2 = x * x;
    const C: [f64; 4] = [1.0 / 3.0, 1.0 / 5.0, 1.0 / 7.0, 1.0 / 9.0];
    let s = |c: f64| F::splat(c);
    x * (s(1.0) - x2 * (s(C[0]) - x2 * (s(C[1]) - x2 * (s(C[2]) - x2 * s(C[3])))))
}

/// A model solution carried from one sample to the next: the model angles (rad, unwrapped
/// along the path) and their turns.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tracked {
    t: [f64; 6],
    z: [Turn; 6],
}

impl Tracked {
    /// |sin t5|: 0 at the wrist singularity. (t5's turn is of unit length by construction:
    /// (m, sqrt(1 - m^2)) with m = cos t5 read from the rotation.)
    pub fn wrist_sin(&self) -> f64 {
        self.z[4].s.abs()
    }

    /// The solution with turns `z` a step on: each model angle is this one's plus the small
    /// angle between their turns.
    fn continued(&self, z: [Turn; 6]) -> Self {
        let t = std::array::from_fn(|i| self.t[i] + small_angle(z[i].minus(self.z[i])));
        Self { t, z }
    }
}

/// The model angles of one solution as turns.
enum Turns {
    Regular([Turn; 6]),
    /// The wrist singular (t5 = 0, or pi): t1..t3, t5, and the rotation t4 and t6 leave.
    Singular {
        arm: [Turn; 3],
        t5: Turn,
        sum: Turn,
    },
}

/// Below this |sin t5| the wrist counts as singular: only t4 + t6 is defined.
const SINGULAR_SIN: f64 = 1e-9;

/// What [`Opw::closed_form`] finds of one solution.
struct ClosedForm<F: Num> {
    arm: [Turn<F>; 3],
    /// t4, t5, t6 of the solution's wrist (flipped on odd branches).
    wrist: [Turn<F>; 3],
    /// t5 of the unflipped wrist, of unit length: (cos t5, |sin t5|).
    t5: Turn<F>,
    /// t4 + t6 of the unflipped wrist, all that is defined at the singularity.
    sum: Turn<F>,
    /// Whether the wrist centre is within the arm's reach.
    reach: F::Mask,
}

impl<F: Num> ClosedForm<F> {
    /// The six model angles as turns.
    fn model(&self) -> [Turn<F>; 6] {
        let (a, w) = (self.arm, self.wrist);
        [a[0], a[1], a[2], w[0], w[1], w[2]]
    }
}

impl Opw {
    /// Robot joint values (rad) from model angles.
    fn joints_of(&self, t: [f64; 6]) -> [f64; 6] {
        let mut m = t;
        if self.forearm_absolute {
            m[2] += t[1];
        }
        std::array::from_fn(|i| f64::from(self.signs[i]) * m[i] - self.offsets_deg[i].to_radians())
    }

    /// Model angles from robot joint values (rad).
    fn model_of(&self, q: [f64; 6]) -> [f64; 6] {
        let mut t: [f64; 6] = std::array::from_fn(|i| {
            f64::from(self.signs[i]) * (q[i] + self.offsets_deg[i].to_radians())
        });
        if self.forearm_absolute {
            t[2] -= t[1];
        }
        t
    }

    /// Flange pose for robot joint values `q` (rad).
    pub fn forward(&self, q: [f64; 6]) -> Pose {
        let t = self.model_of(q);
        let psi3 = self.a2.atan2(self.c3);
        let k = (self.a2 * self.a2 + self.c3 * self.c3).sqrt();
        let cx1 = self.c2 * t[1].sin() + k * (t[1] + t[2] + psi3).sin() + self.a1;
        let cy1 = self.b;
        let cz1 = self.c2 * t[1].cos() + k * (t[1] + t[2] + psi3).cos();
        let (s1, c1) = t[0].sin_cos();
        let c = [cx1 * c1 - cy1 * s1, cx1 * s1 + cy1 * c1, cz1 + self.c1];
        let r = pose::rows(
            &(rot(rz(t[0])) * rot(ry(t[1] + t[2])) * rot(rz(t[3])) * rot(ry(t[4])) * rot(rz(t[5]))),
        );
        let p = [
            c[0] + self.c4 * r[0][2],
            c[1] + self.c4 * r[1][2],
            c[2] + self.c4 * r[2][2],
        ];
        pose::pose(r, p)
    }

    /// How each link has moved from the model's zero pose (every link straight up) at
    /// robot joint values `q` (rad): link i turned by axes 1..i, each about its axis at
    /// the zero pose: z through the foot, y through the shoulder (a1, b, c1) and the elbow
    /// (a1, b, c1 + c2), z along the forearm (x = a1 + a2, y = b), y through the wrist
    /// centre (a1 + a2, b, c1 + c2 + c3), z along the flange. Their product is the model
    /// of [`Opw::forward`]: the last link takes the zero pose's flange to the flange.
    pub fn link_poses(&self, q: [f64; 6]) -> [Pose; 6] {
        let t = self.model_of(q);
        let (x, y) = (self.a1 + self.a2, self.b);
        let about = |axis: nalgebra::Unit<nalgebra::Vector3<f64>>, at: [f64; 3], angle: f64| {
            let r = nalgebra::Rotation3::from_axis_angle(&axis, angle);
            let p = nalgebra::Vector3::from(at);
            Pose::from_parts((p - r * p).into(), r)
        };
        let (z_axis, y_axis) = (nalgebra::Vector3::z_axis(), nalgebra::Vector3::y_axis());
        let turns = [
            about(z_axis, [0.0; 3], t[0]),
            about(y_axis, [self.a1, self.b, self.c1], t[1]),
            about(y_axis, [self.a1, self.b, self.c1 + self.c2], t[2]),
            about(z_axis, [x, y, 0.0], t[3]),
            about(y_axis, [x, y, self.c1 + self.c2 + self.c3], t[4]),
            about(z_axis, [x, y, 0.0], t[5]),
        ];
        let mut out = [Pose::identity(); 6];
        let mut acc = Pose::identity();
        for (o, turn) in out.iter_mut().zip(turns) {
            acc *= turn;
            *o = acc;
        }
        out
    }

    /// The arm's joints in the base frame (mm) for robot joint values `q` (rad), to draw
    /// its links: the foot (0), axis 1 at the shoulder's height (1, on axis 1; the link
    /// from it to the shoulder carries the offsets a1 and b), the shoulder (2), the
    /// elbow (3), the forearm's offset a2 (4), the wrist centre (5) and the flange (6); and
    /// the flange's rotation (rows). The model of [`Opw::forward`]: shoulder
    /// Rz(t1) [a1, b, c1], elbow the shoulder + Rz(t1) [c2 sin t2, 0, c2 cos t2], then
    /// Rz(t1) Ry(t2 + t3) [a2, 0, 0] and [0, 0, c3] to the wrist centre, c4 along the
    /// flange's z.
    pub fn skeleton(&self, q: [f64; 6]) -> ([[f64; 3]; 7], [[f64; 3]; 3]) {
        let t = self.model_of(q);
        let (s1, c1) = t[0].sin_cos();
        // Rz(t1) of a point in the arm's plane, lifted to the shoulder's height.
        let turn = |x: f64, y: f64, z: f64| [x * c1 - y * s1, x * s1 + y * c1, z + self.c1];
        let (s2, c2) = t[1].sin_cos();
        let (s23, c23) = (t[1] + t[2]).sin_cos();
        let (ex, ez) = (self.a1 + self.c2 * s2, self.c2 * c2);
        let (ax, az) = (ex + self.a2 * c23, ez - self.a2 * s23);
        let (wx, wz) = (ax + self.c3 * s23, az + self.c3 * c23);
        let flange = self.forward(q);
        let r = pose::rows(&flange);
        let f = flange.translation.vector;
        (
            [
                [0.0; 3],
                turn(0.0, 0.0, 0.0),
                turn(self.a1, self.b, 0.0),
                turn(ex, self.b, ez),
                turn(ax, self.b, az),
                turn(wx, self.b, wz),
                [f.x, f.y, f.z],
            ],
            r,
        )
    }

    /// Arm angles (t1, t2, t3) of branch `arm` (0..4) for wrist centre `c` as turns, and
    /// whether `c` is within reach.
    #[inline(always)]
    fn arm<F: Num>(&self, c: [F; 3], arm: usize) -> ([Turn<F>; 3], F::Mask) {
        let (a1, a2, b, c1, c2, c3) = (self.a1, self.a2, self.b, self.c1, self.c2, self.c3);
        let nx1 = (c[0] * c[0] + c[1] * c[1] - F::splat(b * b))
            .max(F::splat(0.0))
            .sqrt()
            - F::splat(a1);
        // tmp1 = atan2(c_y, c_x), tmp2 = atan2(b, nx1 + a1) (0 without a lateral offset).
        let tmp1 = Turn::of(c[0], c[1]);
        let tmp2 = Turn::of(nx1 + F::splat(a1), F::splat(b));
        let dz = c[2] - F::splat(c1);
        let k2 = a2 * a2 + c3 * c3;
        let far = arm >= 2;
        // The shoulder's reach in the arm's plane, in front of axis 1 or behind it.
        let nx = if far { nx1 + F::splat(2.0 * a1) } else { nx1 };
        let s_2 = nx * nx + dz * dz;
        let s = s_2.sqrt();
        // acos(x) as a turn: (x, sqrt(1 - x^2)), x within rounding of [-1, 1].
        let cos_u = (s_2 + F::splat(c2 * c2) - F::splat(k2)) / (F::splat(2.0) * s * F::splat(c2));
        let cos_v = (s_2 - F::splat(c2 * c2) - F::splat(k2)) / F::splat(2.0 * c2 * k2.sqrt());
        let (lo, hi) = (-1.0 - 1e-12, 1.0 + 1e-12);
        let reach = F::and(cos_u.within(lo, hi), cos_v.within(lo, hi));
        let (u, v) = (Turn::of_cos(cos_u), Turn::of_cos(cos_v));
        // base = atan2(nx, dz); psi = psi3.
        let base = Turn::of(dz, nx);
        let psi = Turn::of(F::splat(c3), F::splat(a2));
        let turns = match arm {
            0 => [tmp1.minus(tmp2), base.minus(u), v.minus(psi)],
            1 => [tmp1.minus(tmp2), base.plus(u), v.conj().minus(psi)],
            2 => [
                tmp1.plus(tmp2).opposite(),
                u.plus(base).conj(),
                v.minus(psi),
            ],
            _ => [
                tmp1.plus(tmp2).opposite(),
                u.minus(base),
                v.conj().minus(psi),
            ],
        };
        (turns, reach)
    }

    /// The closed form of solution `branch` (0..8: arm branch * 2 + wrist flip) for the
    /// flange rotation `r` (rows) and position `p`: no trigonometric call, square roots
    /// only.
    #[inline(always)]
    fn closed_form<F: Num>(&self, r: [[F; 3]; 3], p: [F; 3], branch: usize) -> ClosedForm<F> {
        let c4 = F::splat(self.c4);
        let c = [
            p[0] - c4 * r[0][2],
            p[1] - c4 * r[1][2],
            p[2] - c4 * r[2][2],
        ];
        let (arm, reach) = self.arm(c, branch / 2);
        let (t1, t23) = (arm[0].unit(), arm[1].plus(arm[2]).unit());
        let (Turn { c: c1, s: s1 }, Turn { c: c23, s: s23 }) = (t1, t23);
        let m = r[0][2] * s23 * c1 + r[1][2] * s23 * s1 + r[2][2] * c23;
        let s5 = (F::splat(1.0) - m * m).max(F::splat(0.0)).sqrt();
        // t5 = atan2(s5, m); t4 and t6 from the wrist's rotation.
        let t4 = Turn::of(
            r[0][2] * c23 * c1 + r[1][2] * c23 * s1 - r[2][2] * s23,
            r[1][2] * c1 - r[0][2] * s1,
        );
        let t6 = Turn::of(
            -r[0][0] * s23 * c1 - r[1][0] * s23 * s1 - r[2][0] * c23,
            r[0][1] * s23 * c1 + r[1][1] * s23 * s1 + r[2][1] * c23,
        );
        // At the singularity only t4 + t6 is defined: the rotation Ry(t23)^T Rz(t1)^T R
        // about z.
        let w10 = -s1 * r[0][0] + c1 * r[1][0];
        let w00 = c23 * (c1 * r[0][0] + s1 * r[1][0]) - s23 * r[2][0];
        let t5 = Turn { c: m, s: s5 };
        let flip = branch % 2 == 1;
        ClosedForm {
            arm,
            // The flipped wrist: t5 negated, t4 + pi, t6 - pi.
            wrist: if flip {
                [t4.opposite(), t5.conj(), t6.opposite()]
            } else {
                [t4, t5, t6]
            },
            t5,
            sum: Turn::of(w00, w10),
            reach,
        }
    }

    /// The model angles of solution `branch` (0..8: arm branch * 2 + wrist flip) for the
    /// flange pose as turns, if reachable.
    fn turns(&self, pose: &Pose, branch: usize) -> Option<Turns> {
        let p = pose.translation.vector;
        let x = self.closed_form(pose::rows(pose), [p[0], p[1], p[2]], branch);
        if !x.reach {
            return None;
        }
        Some(if x.t5.s < SINGULAR_SIN {
            Turns::Singular {
                arm: x.arm,
                t5: x.t5,
                sum: x.sum,
            }
        } else {
            Turns::Regular(x.model())
        })
    }

    /// Robot joints (rad) of solution `branch` (0..8: arm branch * 2 + wrist flip) for the
    /// flange pose, if reachable, each model angle in (-pi, pi]. At the wrist singularity
    /// (t5 = 0) t4 is kept at `t4_hint` (model angle) and t6 takes the rest of the rotation.
    pub fn inverse_branch(&self, pose: &Pose, branch: usize, t4_hint: f64) -> Option<[f64; 6]> {
        let t = match self.turns(pose, branch)? {
            Turns::Regular(z) => z.map(Turn::angle),
            Turns::Singular { arm, t5, sum } => {
                let [t1, t2, t3] = arm.map(Turn::angle);
                [t1, t2, t3, t4_hint, t5.angle(), sum.angle() - t4_hint]
            }
        };
        Some(self.joints_of(t))
    }

    /// The solution of `branch` for the flange pose nearest `prev`, a solution of a pose a
    /// step away on the same branch: each model angle is prev's plus the angle between
    /// their turns, so no angle wraps and no arc tangent is evaluated while steps stay
    /// below 0.02 rad ([`small_angle`]). None where the branch has no solution or the wrist
    /// is singular (then [`Opw::inverse_branch`] with its hint).
    pub fn inverse_near(&self, pose: &Pose, branch: usize, prev: &Tracked) -> Option<Tracked> {
        let Turns::Regular(z) = self.turns(pose, branch)? else {
            return None;
        };
        Some(prev.continued(z))
    }

    /// [`Opw::inverse_near`] for [`LANES`] consecutive poses at once, each lane continuing
    /// the one before it (lane 0 continues `prev`): `take` is given, in order, what
    /// `inverse_near` gives for pose l after poses 0..l, bit for bit, until it answers
    /// false or a lane has no regular solution on `branch`.
    pub fn inverse_near_lanes(
        &self,
        poses: &[Pose; LANES],
        branch: usize,
        prev: &Tracked,
        mut take: impl FnMut(&Tracked) -> bool,
    ) {
        let r = std::array::from_fn(|i| {
            std::array::from_fn(|j| Lanes::gather(poses, |p| p.rotation.matrix()[(i, j)]))
        });
        let p = std::array::from_fn(|i| Lanes::gather(poses, |q| q.translation.vector[i]));
        let x = self.closed_form(r, p, branch);
        let z = x.model();
        // Each lane's step from the lane before it (lane 0's from `prev`), axis by axis.
        let mut steps = [Lanes::splat(0.0); 6];
        for i in 0..6 {
            let before = Turn {
                c: z[i].c.after(prev.z[i].c),
                s: z[i].s.after(prev.z[i].s),
            };
            steps[i] = small_angles(z[i].minus(before));
        }
        let mut last = *prev;
        for l in 0..LANES {
            if !x.reach[l] || x.t5.s.0[l] < SINGULAR_SIN {
                return;
            }
            last = Tracked {
                t: std::array::from_fn(|i| last.t[i] + steps[i].0[l]),
                z: z.map(|t| t.lane(l)),
            };
            if !take(&last) {
                return;
            }
        }
    }

    /// Robot joints (rad) from a tracked solution.
    pub fn joints(&self, tracked: &Tracked) -> [f64; 6] {
        self.joints_of(tracked.t)
    }

    /// A tracked solution from robot joint values (rad).
    pub fn track(&self, q: [f64; 6]) -> Tracked {
        let t = self.model_of(q);
        Tracked {
            t,
            z: t.map(|a| {
                let (s, c) = a.sin_cos();
                Turn { c, s }
            }),
        }
    }

    /// Model angle t4 of robot joint values (for the singularity hint).
    pub fn model_t4(&self, q: [f64; 6]) -> f64 {
        self.model_of(q)[3]
    }

    /// Model angle t5 of robot joint values (0 at the wrist singularity).
    pub fn model_t5(&self, q: [f64; 6]) -> f64 {
        self.model_of(q)[4]
    }

    /// Every reachable solution, with its branch.
    pub fn inverse(&self, pose: &Pose) -> Vec<(usize, [f64; 6])> {
        (0..8)
            .filter_map(|b| self.inverse_branch(pose, b, 0.0).map(|q| (b, q)))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn robot() -> Opw {
        crate::io::robot_file::nj130().unwrap().kinematics
    }

    #[test]
    fn at_the_wrist_singularity_axis_4_keeps_its_hint_and_the_pose_is_met() {
        let r = robot();
        // Every link straight up: the wrist's axes 4 and 6 line up exactly (t5 = 0), so
        // only t4 + t6 is defined.
        let q = [0.0; 6];
        let pose = r.forward(q);
        let hint = 1.1;
        let (mut met, mut singular) = (0, Vec::new());
        for branch in 0..8 {
            let Some(sol) = r.inverse_branch(&pose, branch, hint) else {
                continue;
            };
            let back = r.forward(sol);
            // Near the singularity t5 itself is only known to about sqrt(eps).
            approx::assert_abs_diff_eq!(
                (back.translation.vector - pose.translation.vector).amax(),
                0.0,
                epsilon = 1e-5
            );
            approx::assert_abs_diff_eq!(
                (back.rotation.matrix() - pose.rotation.matrix()).amax(),
                0.0,
                epsilon = 1e-8
            );
            if r.model_t5(sol).abs() < 1e-9 {
                assert_eq!(r.model_t4(sol), hint, "branch {branch}");
                singular.push(branch);
            }
            met += 1;
        }
        assert!(
            met >= 4 && !singular.is_empty(),
            "{met} branches, singular {singular:?}"
        );
        // The tracked step refuses the singular pose, so the walk falls back to the hint.
        for branch in singular {
            assert!(r.inverse_near(&pose, branch, &r.track(q)).is_none());
        }
    }

    /// The NJ130 has no lateral offset and no joint offsets: an arm with both, and signs
    /// turned, for the drawing's tests.
    fn offset_robot() -> Opw {
        Opw {
            b: 120.0,
            offsets_deg: [10.0, -20.0, 30.0, 5.0, -15.0, 40.0],
            signs: [1, -1, 1, 1, -1, 1],
            forearm_absolute: false,
            ..robot()
        }
    }

    #[test]
    fn the_skeleton_joins_its_links_and_ends_at_the_flange() {
        for r in [robot(), offset_robot()] {
            skeleton_of(&r);
        }
        let r = robot();
        let d =
            |a: [f64; 3], b: [f64; 3]| (0..3).map(|c| (a[c] - b[c]).powi(2)).sum::<f64>().sqrt();
        // The NJ130's forearm horizontal: the wrist centre at (1455.58, 0, 2240) mm.
        let (p, _) = r.skeleton([0.0, 0.0, (-90.0f64).to_radians(), 0.0, 0.0, 0.0]);
        approx::assert_abs_diff_eq!(d(p[5], [1455.58, 0.0, 2240.0]), 0.0, epsilon = 1e-6);
    }

    fn skeleton_of(r: &Opw) {
        let d =
            |a: [f64; 3], b: [f64; 3]| (0..3).map(|c| (a[c] - b[c]).powi(2)).sum::<f64>().sqrt();
        for q in [
            [0.0; 6],
            [0.4, 0.3, -1.9, 1.0, 1.2, -0.5],
            [-2.0, -0.6, -0.7, -3.0, -0.4, 2.0],
        ] {
            let (p, rows) = r.skeleton(q);
            let f = r.forward(q);
            let t = f.translation.vector;
            approx::assert_abs_diff_eq!(d(p[6], [t.x, t.y, t.z]), 0.0, epsilon = 1e-9);
            assert_eq!(rows, pose::rows(&f));
            // Each link as long as the description says.
            approx::assert_abs_diff_eq!(d(p[0], p[1]), r.c1, epsilon = 1e-9);
            approx::assert_abs_diff_eq!(d(p[1], p[2]), r.a1.hypot(r.b), epsilon = 1e-9);
            approx::assert_abs_diff_eq!(d(p[2], p[3]), r.c2, epsilon = 1e-9);
            approx::assert_abs_diff_eq!(d(p[3], p[4]), r.a2.abs(), epsilon = 1e-9);
            approx::assert_abs_diff_eq!(d(p[4], p[5]), r.c3, epsilon = 1e-9);
            approx::assert_abs_diff_eq!(d(p[5], p[6]), r.c4, epsilon = 1e-9);
            // Point 1 is on axis 1.
            approx::assert_abs_diff_eq!(p[1][0].hypot(p[1][1]), 0.0, epsilon = 1e-9);
        }
    }

    #[test]
    fn the_links_moved_from_the_zero_pose_end_at_the_flange() {
        for r in [robot(), offset_robot()] {
            links_of(&r);
        }
    }

    fn links_of(r: &Opw) {
        let zero = r.forward(std::array::from_fn(|i| -r.offsets_deg[i].to_radians()));
        for q in [
            [0.4, 0.3, -1.9, 1.0, 1.2, -0.5],
            [-2.0, -0.6, -0.7, -3.0, -0.4, 2.0],
        ] {
            let links = r.link_poses(q);
            let moved = links[5] * zero;
            let f = r.forward(q);
            approx::assert_abs_diff_eq!(
                (moved.translation.vector - f.translation.vector).amax(),
                0.0,
                epsilon = 1e-9
            );
            approx::assert_abs_diff_eq!(
                (moved.rotation.matrix() - f.rotation.matrix()).amax(),
                0.0,
                epsilon = 1e-12
            );
            // The elbow moves with link 2: the zero pose's elbow goes to the skeleton's.
            let (p, _) = r.skeleton(q);
            let elbow = links[1] * nalgebra::Point3::new(r.a1, r.b, r.c1 + r.c2);
            approx::assert_abs_diff_eq!(
                (elbow.coords - nalgebra::Vector3::from(p[3])).amax(),
                0.0,
                epsilon = 1e-9
            );
        }
    }

    #[test]
    fn zero_pose_is_straight_up() {
        let r = robot();
        let p = r.forward([0.0; 6]);
        let t = p.translation.vector;
        approx::assert_abs_diff_eq!(t[0], r.a1 + r.a2, epsilon = 1e-9);
        approx::assert_abs_diff_eq!(t[2], r.c1 + r.c2 + r.c3 + r.c4, epsilon = 1e-9);
    }

    #[test]
    fn a_tracked_solution_follows_a_joint_path_across_turns_without_wrapping() {
        let r = robot();
        // Axes 1, 4 and 6 turn past +-pi; steps from 1e-4 rad to 0.05 rad (above the
        // series' 0.02, where atan2 takes over).
        let path: Vec<[f64; 6]> = (0..2000)
            .scan(0.0f64, |a, k| {
                let step = 1e-4 + 0.05 * (0.5 + 0.5 * (0.01 * k as f64).sin());
                *a += step;
                let a = *a;
                Some([
                    2.9 + 0.3 * a,
                    0.2 + 0.1 * (0.3 * a).sin(),
                    -0.4,
                    3.0 + a,
                    0.7 + 0.2 * (0.2 * a).cos(),
                    -3.0 - 1.3 * a,
                ])
            })
            .collect();
        let q_at = |k: usize| path[k];
        let q0 = q_at(0);
        let pose0 = r.forward(q0);
        let branch = (0..8)
            .find(|b| {
                r.inverse_branch(&pose0, *b, 0.0).is_some_and(|x| {
                    (0..6).all(|i| {
                        ((x[i] - q0[i]).rem_euclid(std::f64::consts::TAU) + 1e-9)
                            % std::f64::consts::TAU
                            < 2e-9
                    })
                })
            })
            .expect("q0 is one of the eight solutions");
        let mut tracked = r.track(q0);
        let (mut worst, mut largest_step) = (0.0f64, 0.0f64);
        let mut last = q0;
        for k in 1..path.len() {
            let pose = r.forward(q_at(k));
            tracked = r
                .inverse_near(&pose, branch, &tracked)
                .expect("reachable on its branch");
            let got = r.joints(&tracked);
            // The closed form's solution of the branch, a whole number of turns away.
            let closed = r.inverse_branch(&pose, branch, 0.0).expect("reachable");
            for i in 0..6 {
                let turns = ((got[i] - closed[i]) / std::f64::consts::TAU).round();
                worst = worst.max((got[i] - closed[i] - turns * std::f64::consts::TAU).abs());
                largest_step = largest_step.max((got[i] - last[i]).abs());
            }
            last = got;
        }
        assert!(
            largest_step < 0.2,
            "a tracked axis jumped by {largest_step} rad"
        );
        assert!(
            last[3] > q0[3] + 2.0 * std::f64::consts::TAU,
            "axis 4 turned on past two turns: {} -> {}",
            q0[3],
            last[3]
        );
        assert!(
            worst < 1e-9,
            "the tracked joints differ from the closed form by {worst} rad"
        );
    }
}
