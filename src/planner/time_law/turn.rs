//! Where the output samples take their orientation in a zone slower than the speed around
//! it: the turn moved off the zone's speed ramps onto its slow plateau.

use super::profile::Profile;

/// Where the samples take their orientation: sigma(s) = s outside the zones slower than
/// cruise. For zone [a, b] of plateau speed v_z, with A <= a and B >= b a few knots before
/// and after it, sigma' is
///
///   1 - smoothstep((s - A) / (a - A)) on [A, a),   mirrored on (b, B],
///   g w(s) on [a, b],   w = clamp((v_c - v) / (v_c - v_z), 0, 1)^2,
///
/// with g such that sigma(B) = B. The taught turn of a zone starts before its first
/// via-point (the interpolating spline and the cascade carry it a few knots out), where the
/// tool runs at cruise and then brakes: there the joints would turn the wrist at the cruise
/// speed squared times the turn's curvature (10x their acceleration limits on crowded seal
/// corners). With sigma the orientation's progress slows to a stop over the technological
/// knots before the zone, stays while the tool brakes, turns where it is slow, and has
/// finished the turn before the tool speeds up again. sigma' is continuous (1 at A and B,
/// 0 where the ramps start), so the angular velocity has no step. Positions keep their own
/// arc: the path is untouched. A zone too short for a plateau turns around its slowest
/// point.
pub(super) fn turn_arc(profile: &Profile<'_>, s: &[f64], v: &[f64], s_mm: &[f64]) -> Vec<f64> {
    let mut turn = s_mm.to_vec();
    // W on the nodes, trapezoidal, restarted at each zone's start.
    let mut big_w = vec![0.0; s.len()];
    let (mut i, mut k) = (0, 0);
    for (z, (r_in, r_out)) in profile.law.zones.iter().zip(&profile.zone_ramps) {
        // The zone's weight runs from the slower of the speeds on either side of it.
        let vc = r_in.v1.min(r_out.v1);
        if !(z.speed_mm_s < vc && z.to_mm > z.from_mm) {
            continue;
        }
        let weight = |x: f64| ((vc - x) / (vc - z.speed_mm_s)).clamp(0.0, 1.0).powi(2);
        while i + 1 < s.len() && s[i + 1] <= z.from_mm {
            i += 1;
        }
        let first = i;
        big_w[first] = 0.0;
        while i + 1 < s.len() && s[i] < z.to_mm {
            big_w[i + 1] = big_w[i] + 0.5 * (weight(v[i]) + weight(v[i + 1])) * (s[i + 1] - s[i]);
            i += 1;
        }
        let nodes = first..i + 1;
        if nodes.len() < 2 {
            continue;
        }
        let (s_z, w_z) = (&s[nodes.clone()], &big_w[nodes]);
        let w_a = lerp_at(s_z, w_z, z.from_mm, &mut 0);
        let w_b = lerp_at(s_z, w_z, z.to_mm, &mut 0);
        if w_b <= w_a || w_b.is_nan() {
            continue;
        }
        while k < s_mm.len() && s_mm[k] < z.turn_from_mm {
            k += 1;
        }
        let (a, b) = (z.turn_from_mm, z.turn_to_mm);
        let (l_in, l_out) = (z.from_mm - a, b - z.to_mm);
        let gain = ((b - a) - 0.5 * (l_in + l_out)) / (w_b - w_a);
        let mut j = 0;
        while k < s_mm.len() && s_mm[k] <= b {
            let x = s_mm[k];
            turn[k] = if x < z.from_mm {
                a + l_in * slowing((x - a) / l_in)
            } else if x > z.to_mm {
                b - l_out * slowing((b - x) / l_out)
            } else {
                a + 0.5 * l_in + gain * (lerp_at(s_z, w_z, x, &mut j) - w_a)
            };
            k += 1;
        }
    }
    turn
}

/// G(u) = integral_0^u (1 - smoothstep): the arc the orientation covers over a fraction u
/// of a hold while its rate falls smoothly from 1 to 0; G(1) = 1/2.
fn slowing(u: f64) -> f64 {
    let u = u.clamp(0.0, 1.0);
    u - u * u * u + 0.5 * u * u * u * u
}

/// y(x) by linear interpolation on increasing nodes `xs` (at least two), clamped at both
/// ends; `j` is the node pointer of a forward walk.
fn lerp_at(xs: &[f64], ys: &[f64], x: f64, j: &mut usize) -> f64 {
    while *j + 2 < xs.len() && xs[*j + 1] <= x {
        *j += 1;
    }
    let h = xs[*j + 1] - xs[*j];
    let f = if h > 0.0 {
        ((x - xs[*j]) / h).clamp(0.0, 1.0)
    } else {
        0.0
    };
    ys[*j] + f * (ys[*j + 1] - ys[*j])
}
