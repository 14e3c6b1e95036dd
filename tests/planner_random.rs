//! Seeded random tests: random via-points and parameters against the plan's invariants.
//! `PATHTUNE_SEED` and `PATHTUNE_CASES` (default 200) choose the cases; a failure prints the
//! seed and case to rerun.

mod common;

use pathtune::planner::hemisphere::{dot, normalised};
use pathtune::planner::{Params, Region, ViaPoint, ViaPoints, plan, samples_per_knot};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

fn random_part(rng: &mut StdRng) -> ViaPoints {
    let n = rng.random_range(3..30);
    let mut pos = [0.0_f64; 3];
    let mut heading: f64 = 0.0;
    let mut q = [1.0, 0.0, 0.0, 0.0];
    let mut points = Vec::with_capacity(n);
    let mut zone_left = 0;
    for i in 0..n {
        if i > 0 {
            heading += rng.random_range(-1.2..1.2);
            let step = rng.random_range(2.0..60.0);
            pos[0] += step * heading.cos();
            pos[1] += step * heading.sin();
            pos[2] += rng.random_range(-5.0..5.0);
        }
        if zone_left == 0 && i > 0 && i + 1 < n && rng.random_range(0.0..1.0) < 0.15 {
            zone_left = rng.random_range(1..6);
        }
        let region = if zone_left > 0 {
            zone_left -= 1;
            Region::Reorient
        } else {
            Region::Tech
        };
        let spin = if region == Region::Reorient {
            0.6
        } else {
            0.05
        };
        let d: [f64; 4] = std::array::from_fn(|c| {
            if c == 0 {
                0.0
            } else {
                rng.random_range(-spin..spin)
            }
        });
        q = normalised([
            q[0] + d[0] - 0.5 * (q[1] * d[1] + q[2] * d[2] + q[3] * d[3]),
            q[1] + d[1],
            q[2] + d[2],
            q[3] + d[3],
        ]);
        // Flip signs at random: the pre-pass must put them back on one hemisphere.
        let sign = if rng.random_range(0.0..1.0) < 0.3 {
            -1.0
        } else {
            1.0
        };
        points.push(ViaPoint {
            pos_mm: pos,
            quat: q.map(|v| v * sign * rng.random_range(0.5..2.0)),
            region,
        });
    }
    ViaPoints::new(points).expect("random part is valid")
}

fn random_params(rng: &mut StdRng) -> Params {
    let freq_hz = rng.random_range(10.0..200.0_f64).round();
    Params {
        velocity: rng.random_range(1.0..5.0),
        acc_pos: rng.random_range(0.1..1.0),
        acc_or: rng.random_range(0.1..1.0),
        freq_hz,
        reorient_freq_hz: if rng.random_range(0.0..1.0) < 0.5 {
            vec![rng.random_range(10.0..freq_hz + 1.0).round()]
        } else {
            Vec::new()
        },
        raw: rng.random_range(0.0..1.0) < 0.15,
        abscissa_smoothing_s: if rng.random_range(0.0..1.0) < 0.25 {
            rng.random_range(0.0..1.0)
        } else {
            0.0
        },
        ..Params::default()
    }
}

#[test]
fn random_plans_keep_their_invariants() {
    let (seed, cases) = common::seed_and_cases(200);
    let mut rng = StdRng::seed_from_u64(seed);
    for case in 0..cases {
        let part = random_part(&mut rng);
        let params = random_params(&mut rng);
        let ctx = format!("PATHTUNE_SEED={seed} case {case}: {params:?}");
        let p = plan(&part, &params).unwrap_or_else(|e| panic!("{ctx}: {e}"));
        let first = part.points()[0];
        let last = part.points()[part.len() - 1];
        let s = p.samples();
        assert!(s.len() >= 2, "{ctx}");
        for x in s {
            assert!(
                x.pos_mm
                    .iter()
                    .chain(&x.quat)
                    .chain([&x.speed_m_s])
                    .all(|v| v.is_finite()),
                "{ctx}"
            );
            assert!(
                (dot(x.quat, x.quat).sqrt() - 1.0).abs() < 1e-9,
                "{ctx}: not unit"
            );
        }
        for w in s.windows(2) {
            assert!(
                dot(w[0].quat, w[1].quat) > 0.0,
                "{ctx}: jump between q and -q"
            );
        }
        let d0 = pathtune::planner::via_points::dist(s[0].pos_mm, first.pos_mm);
        let d1 = pathtune::planner::via_points::dist(s[s.len() - 1].pos_mm, last.pos_mm);
        assert!(d0 < 1e-6 && d1 < 1e-6, "{ctx}: ends {d0} {d1} mm off");
        let q0 = normalised(first.quat);
        let q1 = normalised(last.quat);
        assert!(dot(s[0].quat, q0).abs() > 1.0 - 1e-9, "{ctx}: first pose");
        assert!(
            dot(s[s.len() - 1].quat, q1).abs() > 1.0 - 1e-9,
            "{ctx}: last pose"
        );
        // At rest: the speed ramps up from zero and back down to it, the first and last moves
        // small against the peak (a cubic start over N samples a knot).
        let vmax = p.metrics().max_velocity_m_s;
        let n = s.len();
        if n > 8 {
            // Interpolation between base samples may wobble the first speeds by a part in a
            // million of the peak; beyond that the start must ramp up.
            let up = |a: f64, b: f64| a <= b * 1.0001 + 1e-6 * vmax;
            assert!(
                up(s[1].speed_m_s, s[2].speed_m_s) && up(s[2].speed_m_s, s[3].speed_m_s),
                "{ctx}: start {} {} {}",
                s[1].speed_m_s,
                s[2].speed_m_s,
                s[3].speed_m_s
            );
            assert!(
                s[n - 1].speed_m_s <= s[n - 2].speed_m_s * 1.0001 + 1e-6 * vmax,
                "{ctx}: end {} {}",
                s[n - 2].speed_m_s,
                s[n - 1].speed_m_s
            );
            // The first move of a cubic start is about 1/N^2 of the cruise step (more where the
            // solver's first control point overshoots).
            let fastest = params
                .reorient_freq_hz
                .iter()
                .copied()
                .fold(params.freq_hz, f64::max);
            let nk = samples_per_knot(fastest, params.ts_s) as f64;
            let bound = 2.0 * vmax / (nk * nk);
            assert!(
                s[1].speed_m_s <= bound && s[n - 1].speed_m_s <= bound,
                "{ctx}: not at rest"
            );
        }
        // Per-region continuity against the plans at the single frequencies.
        // (The optional abscissa low-pass re-times along the sample polyline: it is the thesis's
        // baseline, outside this guarantee.)
        if !params.raw
            && params.abscissa_smoothing_s == 0.0
            && !params.reorient_freq_hz.is_empty()
            && !p.zones().is_empty()
        {
            // Corner rounding follows each plan's own speed (a faster plan widens more
            // bends): the three plans compared here keep their geometry.
            let params = Params {
                round_corners: false,
                ..params.clone()
            };
            let p = plan(&part, &params).unwrap();
            let fast = plan(
                &part,
                &Params {
                    reorient_freq_hz: Vec::new(),
                    ..params.clone()
                },
            )
            .unwrap();
            let zone_hz = params.reorient_freq_hz[0];
            let slow = plan(
                &part,
                &Params {
                    freq_hz: zone_hz,
                    reorient_freq_hz: Vec::new(),
                    ..params.clone()
                },
            )
            .unwrap();
            let dv = (fast.metrics().max_velocity_m_s - slow.metrics().max_velocity_m_s).abs();
            // Outside the zones the per-region plan runs the slow plan's geometry at the fast
            // pace, rho = N_slow / N_fast times faster: its geometric speed steps scale by rho^2.
            let rho = samples_per_knot(zone_hz, params.ts_s) as f64
                / samples_per_knot(params.freq_hz, params.ts_s) as f64;
            let geometric = common::max_speed_step(&fast)
                .max(common::max_speed_step(&slow) * rho.max(1.0).powi(2));
            // A zone ramp's smoothstep peaks at 1.5 dv / T, T at least one period of the
            // slower filter, and never above the tool's limit.
            let slower_hz = zone_hz.min(params.freq_hz);
            let ramp = (1.5 * dv * slower_hz).min(params.max_tool_accel_m_s2);
            let bound = geometric + ramp * params.ts_s;
            let step = common::max_speed_step(&p);
            assert!(
                step <= bound * 1.01 + 1e-9,
                "{ctx}: speed step {step} above {bound}"
            );
            // Distances to the densest polyline (the slow plan), so that chords of the sparse
            // fast samples do not count as a change of geometry. The discrete cascade at N
            // samples a knot differs from the B-spline by about |Delta^2 p| / (12 N^2): on
            // sparse, fast parts at N = 3 that alone can pass 0.5 mm, between the two
            // single-frequency plans too. The per-region plan must stay within 0.5 mm of the
            // slow plan, or move no more than that discretisation does.
            let intrinsic = common::max_distance(&slow, &fast);
            let apart = common::max_distance(&slow, &p);
            assert!(
                apart < 0.5 || apart <= intrinsic * 1.05,
                "{ctx}: geometry moved {apart} mm (cascade alone: {intrinsic})"
            );
        }
    }
}
