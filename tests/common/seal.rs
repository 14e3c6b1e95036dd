//! Seeded parts that look like real seals, in the robot's base frame: straight legs joined by
//! corners, 1-3 of the sharp corners re-orientation zones where the tool turns with the seam,
//! via-points crowded down to 0.3 mm inside and around the zones, unevenly spaced
//! technological stretches between (the nozzle held at a constant angle there, as a seal
//! program holds it), and quaternions given as q or -q at random.

use pathtune::planner::{Region, ViaPoint, ViaPoints};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

/// Closest spacing of the crowded points, mm (the 0.3 mm).
pub const CROWD_MIN_MM: f64 = 0.3;

/// Quaternion `[w, x, y, z]` of a tool pointing down (tool z = -base z) with its x axis at
/// `yaw` about the base z, tilted by `tilt` about its own x axis.
fn tool_quat(yaw: f64, tilt: f64) -> [f64; 4] {
    // q = Rz(yaw) * Rx(pi) * Rx(tilt) = Rz(yaw) * Rx(pi + tilt)
    let (cz, sz) = ((yaw / 2.0).cos(), (yaw / 2.0).sin());
    let a = (std::f64::consts::PI + tilt) / 2.0;
    let (cx, sx) = (a.cos(), a.sin());
    [cz * cx, cz * sx, sz * sx, sz * cx]
}

struct Builder<'a> {
    rng: &'a mut StdRng,
    pos: [f64; 3],
    heading: f64,
    /// Slope of the seam against the base's xy plane, rad.
    slope: f64,
    yaw: f64,
    /// The range of a zone's whole turn of the tool about its axis, rad, when it is set
    /// apart from the seam's corner (a wrist turn); None: the tool turns with the seam.
    spin: Option<std::ops::Range<f64>>,
    points: Vec<ViaPoint>,
}

impl Builder<'_> {
    fn push(&mut self, region: Region, tilt: f64) {
        let q = tool_quat(self.yaw, tilt);
        let sign = if self.rng.random_range(0.0..1.0) < 0.3 {
            -1.0
        } else {
            1.0
        };
        let scale = self.rng.random_range(0.8..1.25);
        self.points.push(ViaPoint {
            pos_mm: self.pos,
            quat: q.map(|v| v * sign * scale),
            region,
        });
    }

    fn step(&mut self, ds: f64) {
        self.pos[0] += ds * self.heading.cos() * self.slope.cos();
        self.pos[1] += ds * self.heading.sin() * self.slope.cos();
        self.pos[2] += ds * self.slope.sin();
    }

    /// A straight leg of `length` mm, points `lo..hi` mm apart; crowded at its ends when
    /// `crowd_in` / `crowd_out` (next to a zone).
    fn leg(&mut self, length: f64, (lo, hi): (f64, f64), crowd_in: bool, crowd_out: bool) {
        let mut s = 0.0;
        while s < length {
            let near_in = crowd_in && s < 6.0;
            let near_out = crowd_out && length - s < 6.0;
            let mut ds = if near_in || near_out {
                self.rng.random_range(CROWD_MIN_MM..1.2)
            } else {
                self.rng.random_range(lo..hi)
            };
            if length - s - ds < CROWD_MIN_MM {
                ds = (length - s).max(CROWD_MIN_MM);
            }
            s += ds;
            self.step(ds);
            let tilt = 0.0;
            self.push(Region::Tech, tilt);
        }
    }

    /// A corner of `turn` rad at radius `radius` mm. A zone corner re-orients the tool with
    /// the seam (yaw += turn, plus an extra tilt in the middle) on crowded points from
    /// `lead` mm before to `lead` mm after the arc.
    fn corner(&mut self, turn: f64, radius: f64, zone: bool) {
        let arc = turn.abs() * radius;
        if !zone {
            let pieces = (arc / self.rng.random_range(2.0..8.0)).ceil().max(1.0) as usize;
            for _ in 0..pieces {
                self.heading += turn / pieces as f64;
                self.step(arc / pieces as f64);
                let tilt = 0.0;
                self.push(Region::Tech, tilt);
            }
            return;
        }
        let lead = self.rng.random_range(1.0..6.0);
        let total = lead + arc + lead;
        let yaw0 = self.yaw;
        let spin = match self.spin.clone() {
            Some(r) => turn.signum() * self.rng.random_range(r),
            None => turn,
        };
        let extra_tilt = self.rng.random_range(-0.5..0.5);
        let mut s = 0.0;
        while s < total - 1e-9 {
            let mut ds = self.rng.random_range(CROWD_MIN_MM..1.0);
            if total - s - ds < CROWD_MIN_MM {
                ds = total - s;
            }
            // Walk ds along the lead-in, the arc or the lead-out.
            let (a0, a1) = (s.clamp(lead, lead + arc), (s + ds).clamp(lead, lead + arc));
            let on_arc = a1 - a0;
            self.step(ds - on_arc);
            if on_arc > 0.0 {
                let sub = ((on_arc / 0.1).ceil() as usize).max(1);
                for _ in 0..sub {
                    self.heading += turn * (on_arc / sub as f64) / arc;
                    self.step(on_arc / sub as f64);
                }
            }
            s += ds;
            let x = (s / total).clamp(0.0, 1.0);
            let smooth = x * x * (3.0 - 2.0 * x);
            self.yaw = yaw0 + spin * smooth;
            let tilt = extra_tilt * (std::f64::consts::PI * x).sin();
            self.push(Region::Reorient, tilt);
        }
        self.yaw = yaw0 + spin;
    }
}

/// What a seal part is made of, for the messages of the tests that use it.
pub struct Seal {
    pub via: ViaPoints,
    #[allow(dead_code)]
    pub zones: usize,
}

/// A seal part from `seed`: 4-8 legs of 60-400 mm in a plane tilted up to 15 deg, at
/// x 1300-1900 mm, z 200-700 mm of the base frame; 1-3 zone corners (radius 2-12 mm, 45-120
/// deg) and gentle technological corners (radius 40-150 mm, up to 40 deg).
#[allow(dead_code)]
pub fn seal_part(seed: u64) -> Seal {
    let mut rng = StdRng::seed_from_u64(seed);
    let legs = rng.random_range(4..=8);
    let zones = rng.random_range(1..=3).min(legs - 1);
    build(rng, legs, zones, 60.0..400.0, None)
}

/// A seal part as [`seal_part`] whose zones turn the tool by 90-180 deg about its axis
/// whatever their corner's own turn (a door seal's wrist turn).
#[allow(dead_code)]
pub fn wrist_turn_part(seed: u64) -> Seal {
    let mut rng = StdRng::seed_from_u64(seed);
    let legs = rng.random_range(3..=6);
    let zones = rng.random_range(1..=2).min(legs - 1);
    let spin = 90f64.to_radians()..180f64.to_radians();
    build(rng, legs, zones, 60.0..400.0, Some(spin))
}

/// A long seal from `seed` whose every corner is one of `zones` zones, on legs of 4-10 mm
/// (a part for the cost of the zone search). Its corners turn left and right in turn, so
/// the seam zig-zags along a band and 100 zones stay within the robot's reach.
#[allow(dead_code)]
pub fn seal_chain(seed: u64, zones: usize) -> Seal {
    build(
        StdRng::seed_from_u64(seed),
        zones + 1,
        zones,
        4.0..10.0,
        None,
    )
}

fn build(
    mut rng: StdRng,
    legs: usize,
    zones: usize,
    leg_mm: std::ops::Range<f64>,
    spin: Option<std::ops::Range<f64>>,
) -> Seal {
    // A chain (every corner a zone) alternates its turns; a part turns either way at random.
    let chain = zones + 1 == legs && zones > 3;
    // Which corners (between legs) are zones.
    let mut corner_is_zone = vec![false; legs - 1];
    let mut placed = 0;
    while placed < zones {
        let c = rng.random_range(0..legs - 1);
        if !corner_is_zone[c] {
            corner_is_zone[c] = true;
            placed += 1;
        }
    }
    let start = [
        rng.random_range(1300.0..1900.0),
        rng.random_range(-500.0..500.0),
        rng.random_range(200.0..700.0),
    ];
    let heading = rng.random_range(-3.1..3.1);
    let slope = rng.random_range(-0.25..0.25);
    let mut b = Builder {
        rng: &mut rng,
        pos: start,
        heading,
        slope,
        yaw: heading,
        spin,
        points: Vec::new(),
    };
    b.push(Region::Tech, 0.0);
    for leg in 0..legs {
        let length = b.rng.random_range(leg_mm.clone());
        let lo = b.rng.random_range(1.0..10.0);
        let hi = lo + b.rng.random_range(1.0..30.0);
        let crowd_in = leg > 0 && corner_is_zone[leg - 1];
        let crowd_out = leg + 1 < legs && corner_is_zone[leg];
        b.leg(length, (lo, hi), crowd_in, crowd_out);
        if leg + 1 < legs {
            let left = if chain {
                leg % 2 == 0
            } else {
                b.rng.random_range(0.0..1.0) < 0.5
            };
            let sign = if left { 1.0 } else { -1.0 };
            if corner_is_zone[leg] {
                let turn = sign * b.rng.random_range(0.8..2.1);
                let radius = b.rng.random_range(2.0..12.0);
                b.corner(turn, radius, true);
            } else {
                let turn = sign * b.rng.random_range(0.1..0.7);
                let radius = b.rng.random_range(40.0..150.0);
                b.corner(turn, radius, false);
            }
        }
    }
    let points = std::mem::take(&mut b.points);
    Seal {
        via: ViaPoints::new(points).expect("a seal part is valid"),
        zones,
    }
}
