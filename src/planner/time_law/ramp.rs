//! The time law's building blocks: a smoothstep speed ramp, and a dip (a stretch the speed
//! may not exceed, entered and left by ramps outside it).

/// Fraction of the acceleration limit the ramps are designed for: the sampled law's second
/// differences (Hermite inversion, base chords, the base's cubic slightly off unit speed
/// next to rest) exceeded the continuous peak by up to 0.11 % on program-like parts, and
/// the limit is a promise.
pub const ACCEL_MARGIN: f64 = 0.995;

/// A smoothstep speed ramp from `v1` to `v2` (mm/s, both >= 0) lasting `t` s:
/// v(tau) = v1 + (v2 - v1)(3 tau^2 - 2 tau^3), tau = t / T. Speed and acceleration are
/// continuous, the peak acceleration is 1.5 |v2 - v1| / T and the jerk at most
/// 6 |v2 - v1| / T^2.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Ramp {
    pub v1: f64,
    pub v2: f64,
    pub t: f64,
}

impl Ramp {
    /// The ramp whose peak acceleration is `a_max` (times [`ACCEL_MARGIN`]), lasting at
    /// least `t_min`.
    pub fn new(v1: f64, v2: f64, a_max: f64, t_min: f64) -> Self {
        Self {
            v1,
            v2,
            t: (1.5 * (v2 - v1).abs() / (a_max * ACCEL_MARGIN)).max(t_min),
        }
    }

    /// Distance covered by the whole ramp, mm.
    pub fn length(&self) -> f64 {
        0.5 * self.t * (self.v1 + self.v2)
    }

    fn speed(&self, tau: f64) -> f64 {
        self.v1 + (self.v2 - self.v1) * tau * tau * (3.0 - 2.0 * tau)
    }

    /// Distance at fraction `tau` of the ramp: T (v1 tau + dv (tau^3 - tau^4 / 2)).
    pub fn distance(&self, tau: f64) -> f64 {
        let t3 = tau * tau * tau;
        self.t * (self.v1 * tau + (self.v2 - self.v1) * (t3 - 0.5 * t3 * tau))
    }

    /// The fraction tau at which the ramp has covered `d` mm (0 <= d <= length): Newton's
    /// method on the monotone distance, kept inside a bisection bracket where v is near 0.
    pub fn tau_at(&self, d: f64) -> f64 {
        self.tau_from(d, d / self.length())
    }

    /// [`Ramp::tau_at`] from a first guess (the fraction of a nearby distance: a walk along
    /// the ramp converges in a step or two).
    pub fn tau_from(&self, d: f64, guess: f64) -> f64 {
        let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
        let mut tau = guess.clamp(0.0, 1.0);
        for _ in 0..60 {
            let f = self.distance(tau) - d;
            if f.abs() <= 1e-13 * self.length().max(1.0) {
                break;
            }
            if f > 0.0 {
                hi = tau;
            } else {
                lo = tau;
            }
            let slope = self.t * self.speed(tau);
            let next = tau - f / slope;
            tau = if slope > 0.0 && next > lo && next < hi {
                next
            } else {
                0.5 * (lo + hi)
            };
        }
        tau
    }

    /// Speed after `d` mm of the ramp: v1 before it, v2 after it.
    pub fn speed_after(&self, d: f64) -> f64 {
        self.speed_near(d, &mut (d / self.length()))
    }

    /// [`Ramp::speed_after`], its fraction found from `tau` (a nearby distance's), which it
    /// then holds.
    pub fn speed_near(&self, d: f64, tau: &mut f64) -> f64 {
        if d <= 0.0 {
            self.v1
        } else if d >= self.length() {
            self.v2
        } else {
            *tau = self.tau_from(d, *tau);
            self.speed(*tau)
        }
    }

    /// Time the ramp takes to cover `d` mm, s.
    pub fn time_at(&self, d: f64) -> f64 {
        self.t * self.tau_at(d.clamp(0.0, self.length()))
    }
}

/// A stretch `from_mm..=to_mm` of the path where the speed may not exceed `speed_mm_s` (a
/// corner, a slower process speed), with a ramp down to it before and one back up after
/// it, both outside the stretch, so that the whole stretch runs at most at its speed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Dip {
    pub from_mm: f64,
    pub to_mm: f64,
    pub speed_mm_s: f64,
    /// From `speed_mm_s` up to the speed before the stretch, walked backwards from it.
    pub before: Option<Ramp>,
    /// From `speed_mm_s` up to the speed after the stretch.
    pub after: Option<Ramp>,
}

impl Dip {
    /// Where the dip bounds the speed, mm: its stretch and its ramps.
    pub fn reach(&self) -> (f64, f64) {
        (
            self.from_mm - self.before.map_or(0.0, |r| r.length()),
            self.to_mm + self.after.map_or(0.0, |r| r.length()),
        )
    }

    /// Its bound on the speed at arc `s` (infinite outside its reach), with the fractions
    /// of its two ramps found from `taus` (a nearby arc's), which it then holds: a walk
    /// along the dip.
    pub fn speed_near(&self, s: f64, taus: &mut (f64, f64)) -> f64 {
        let ramp = |r: Option<Ramp>, d: f64, tau: &mut f64| match r {
            Some(r) if d < r.length() => r.speed_near(d, tau),
            _ => f64::INFINITY,
        };
        if s < self.from_mm {
            ramp(self.before, self.from_mm - s, &mut taus.0)
        } else if s > self.to_mm {
            ramp(self.after, s - self.to_mm, &mut taus.1)
        } else {
            self.speed_mm_s
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ramp_distance_inverts() {
        let r = Ramp::new(0.0, 136.6, 2000.0, 0.01);
        for d in [0.0, 1e-6, 0.3, 3.0, r.length() * 0.999] {
            let tau = r.tau_at(d);
            assert!((r.distance(tau) - d).abs() < 1e-9, "{d}");
        }
        approx::assert_abs_diff_eq!(r.t, 1.5 * 136.6 / (2000.0 * ACCEL_MARGIN), epsilon = 1e-12);
        approx::assert_abs_diff_eq!(r.length(), 0.5 * r.t * 136.6, epsilon = 1e-12);
    }

    #[test]
    fn a_dip_holds_its_stretch_and_ramps_outside_it() {
        let up = Ramp::new(20.0, 100.0, 2000.0, 0.01);
        let dip = Dip {
            from_mm: 50.0,
            to_mm: 60.0,
            speed_mm_s: 20.0,
            before: Some(up),
            after: None,
        };
        let at = |s: f64| dip.speed_near(s, &mut (0.5, 0.5));
        assert_eq!(at(55.0), 20.0);
        assert_eq!(at(61.0), f64::INFINITY);
        assert_eq!(at(50.0 - up.length() - 1e-9), f64::INFINITY);
        let mid = at(50.0 - 0.5 * up.length());
        approx::assert_abs_diff_eq!(mid, up.speed_after(0.5 * up.length()), epsilon = 1e-9);
        assert!(mid > 20.0 && mid < 100.0, "{mid}");
        assert_eq!(dip.reach(), (50.0 - up.length(), 60.0));
    }
}
