//! The zone search's result in words ([`crate::robot::auto_reorient`]): the command line's
//! table and the window's status.

use crate::planner::{self, DepartureKind};
use crate::robot::auto_reorient::{AutoReorient, TECH_FLOOR_HZ};
use crate::robot::shaping::Shaped;
use crate::words::counted;

/// What the search chose, in words (the command line's table, the window's status);
/// `line_of` turns a via-point index into its line in the part's file.
pub fn zone_search(a: &AutoReorient, line_of: &dyn Fn(usize) -> usize) -> String {
    let mut out = String::from("Automatic re-orientation frequency:\n");
    out += &zone_lines(a);
    out += &lowered_lines(a);
    out += &cycle_line(a);
    if let Some(f) = a.sample_cap_floor_hz {
        out += &format!(
            "  no zone went slower than {f:.2} Hz: slower zones would pass the {} samples a plan may have\n",
            planner::MAX_SAMPLES
        );
    }
    out += &format!(
        "  samples over a joint limit: {} before, {} after\n",
        a.violations_before, a.violations
    );
    if a.violations_outside_zones > 0 {
        out += &outside_lines(a, line_of);
        out += &what_would_pass(a);
    }
    out
}

/// One line a zone: its frequency, and why it is still over a limit if it is.
fn zone_lines(a: &AutoReorient) -> String {
    let mut out = String::new();
    for z in &a.zones {
        out += &format!(
            "  zone {}: {:.1} Hz{}\n",
            z.zone + 1,
            z.freq_hz,
            match (z.safe, z.out_of_reach) {
                (true, _) => "",
                (false, true) => {
                    " (out of reach or outside a joint range: no frequency changes that; the part must move, --place auto)"
                }
                (false, false) => " (still over a limit: no frequency tried clears it)",
            }
        );
    }
    out
}

/// The accelerations the search lowered: the tool's for the zones' ramps, the end ramps'.
fn lowered_lines(a: &AutoReorient) -> String {
    let mut out = String::new();
    if let Some(l) = &a.tool_accel_lowered {
        let zones: Vec<String> = l.zones.iter().map(|z| (z + 1).to_string()).collect();
        let (noun, its) = if zones.len() == 1 {
            ("zone", "its")
        } else {
            ("zones", "their")
        };
        out += &format!(
            "  tool acceleration lowered to {:.2} m/s^2: at {:.2} no frequency cleared {noun} {} ({its} speed ramps)\n",
            a.params.max_tool_accel_m_s2,
            l.from_m_s2,
            zones.join(", ")
        );
    }
    if let Some(l) = &a.end_ramp_accel_lowered {
        out += &format!(
            "  start and stop ramps' acceleration lowered to {:.2} m/s^2: at {:.2} they left {} over a limit ({} now)\n",
            a.params.end_ramp_accel(),
            l.from_m_s2,
            counted(l.violations, "sample"),
            a.violations_on_end_ramps
        );
    }
    out
}

/// The cycle time, against every zone at the technological floor where that is known.
fn cycle_line(a: &AutoReorient) -> String {
    let saved = a.thesis_setting_total_time_s - a.total_time_s;
    if a.zones.is_empty() {
        // Nothing to compare with: the part has no zone to slow.
        format!(
            "  no re-orientation zone: cycle time {:.2} s; {} tried\n",
            a.total_time_s,
            counted(a.plans_evaluated, "plan")
        )
    } else if saved.is_nan() {
        format!(
            "  cycle time {:.2} s (every zone at {} Hz would pass the {} samples a plan may have); {} tried\n",
            a.total_time_s,
            TECH_FLOOR_HZ,
            planner::MAX_SAMPLES,
            counted(a.plans_evaluated, "plan")
        )
    } else {
        format!(
            "  cycle time {:.2} s, {:.2} s {} than with every zone at {} Hz ({:.2} s); {} tried\n",
            a.total_time_s,
            saved.abs(),
            if saved < 0.0 { "longer" } else { "shorter" },
            TECH_FLOOR_HZ,
            a.thesis_setting_total_time_s,
            counted(a.plans_evaluated, "plan")
        )
    }
}

/// The stretches of the technological path still over a limit, with their lines.
fn outside_lines(a: &AutoReorient, line_of: &dyn Fn(usize) -> usize) -> String {
    let (remain, them) = if a.violations_outside_zones == 1 {
        ("remains", "it")
    } else {
        ("remain", "them")
    };
    let mut out = format!(
        "  {} over a joint limit {remain} on the technological path (no zone frequency changes {them}):\n",
        counted(a.violations_outside_zones, "sample"),
    );
    for s in a.outside.iter().take(8) {
        out += &format!(
            "    {:.3}-{:.3} s, via-point lines {}-{}: {}\n",
            s.from_s,
            s.to_s,
            line_of(s.first_via),
            line_of(s.last_via),
            s.limit
        );
    }
    if a.outside.len() > 8 {
        out += &format!(
            "    ... and {}\n",
            counted(a.outside.len() - 8, "more stretch")
        );
    }
    out
}

/// What would clear the technological path: a lower process speed when one was asked,
/// else a lower Velocity or technological frequency.
fn what_would_pass(a: &AutoReorient) -> String {
    if a.params.speed_mm_s.is_some() {
        return match a.passing_speed_mm_s {
            Some(v) => format!("  what would pass: a process speed of {v:.1} mm/s or lower\n"),
            None => "  no process speed in range passes\n".into(),
        };
    }
    let mut out = match a.passing_velocity {
        Some(v) => format!("  what would pass: Velocity {v:.2} or lower\n"),
        None => "  no Velocity in range passes at this frequency\n".into(),
    };
    out += &match a.passing_freq_hz {
        Some(f) => format!("  or: the technological frequency at {f:.1} Hz or lower\n"),
        None => "  no technological frequency down to the floor passes\n".into(),
    };
    out
}

/// Whether the zones shaped by the robot are kept over the search's frequencies: no more
/// samples over a limit (any limit, the unreachable ones too), and no slower.
pub fn shaped_is_kept(a: &AutoReorient, s: &Shaped) -> bool {
    let over = s.joints.violation.iter().filter(|v| **v).count();
    over <= a.violations && s.plan.metrics().total_time_s <= a.total_time_s + 1e-9
}

/// The zones shaped by the robot against the search's frequencies, in words.
pub fn shaped(a: &AutoReorient, s: &Shaped, kept: bool) -> String {
    let total = s.plan.metrics().total_time_s;
    let over = s.joints.violation.iter().filter(|v| **v).count();
    let held = s
        .plan
        .departures()
        .iter()
        .filter(|d| d.kind == DepartureKind::Joints);
    let lost: f64 = held.clone().map(|d| d.lost_s).sum();
    let mut out = format!(
        "Zones shaped by the robot (the fastest safe plan): {total:.2} s against {:.2} s at the \
         frequencies above; every zone at the technological frequency, its speed held under \
         each joint's limits along it over {} ({lost:.2} s below the process speed), {} \
         over a limit, {} made.\n",
        a.total_time_s,
        counted(held.count(), "stretch"),
        counted(over, "sample"),
        counted(s.plans, "plan")
    );
    out += if kept {
        "  Kept: the table, the exports and the joint path are of the shaped plan.\n"
    } else {
        "  Not kept (slower, or more samples over a limit): the frequencies above are planned.\n"
    };
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planner::Params;
    use crate::robot::auto_reorient::{AccelLowered, EndRampsLowered, Stretch, ZoneChoice};

    fn result(total_time_s: f64, thesis_setting_total_time_s: f64) -> AutoReorient {
        AutoReorient {
            zones: vec![ZoneChoice {
                zone: 0,
                freq_hz: 20.0,
                safe: true,
                out_of_reach: false,
            }],
            params: Params {
                max_tool_accel_m_s2: 1.0,
                ..Params::default()
            },
            total_time_s,
            thesis_setting_total_time_s,
            violations: 0,
            violations_before: 3,
            violations_outside_zones: 0,
            violations_on_end_ramps: 0,
            outside: Vec::new(),
            passing_velocity: None,
            passing_freq_hz: None,
            passing_speed_mm_s: None,
            plans_evaluated: 4,
            sample_cap_floor_hz: None,
            tool_accel_lowered: None,
            end_ramp_accel_lowered: None,
        }
    }

    #[test]
    fn the_cycle_is_said_shorter_or_longer_than_the_thesis_setting() {
        let text = zone_search(&result(30.0, 40.0), &|i| i + 2);
        assert!(
            text.contains("cycle time 30.00 s, 10.00 s shorter than"),
            "{text}"
        );
        // A zone at the floor frequency is slower than the thesis's 10 Hz: "-x s shorter" was
        // printed before.
        let text = zone_search(&result(92.5, 46.25), &|i| i + 2);
        assert!(
            text.contains("cycle time 92.50 s, 46.25 s longer than"),
            "{text}"
        );
        assert!(!text.contains("tool acceleration"), "{text}");
        // A part without zones has no zone frequency to compare with.
        let mut none = result(12.0, 13.0);
        none.zones.clear();
        let text = zone_search(&none, &|i| i + 2);
        assert!(
            text.contains("no re-orientation zone: cycle time 12.00 s") && !text.contains("Hz"),
            "{text}"
        );
    }

    #[test]
    fn with_a_speed_asked_what_would_pass_is_a_speed() {
        let mut a = result(30.0, 40.0);
        a.violations_outside_zones = 3;
        a.params.speed_mm_s = Some(150.0);
        a.passing_speed_mm_s = Some(62.5);
        a.passing_velocity = Some(2.0);
        let text = zone_search(&a, &|i| i + 2);
        assert!(
            text.contains("what would pass: a process speed of 62.5 mm/s or lower")
                && !text.contains("Velocity")
                && !text.contains("technological frequency"),
            "{text}"
        );
        a.passing_speed_mm_s = None;
        assert!(zone_search(&a, &|i| i + 2).contains("no process speed in range passes"));
    }

    #[test]
    fn a_lowered_tool_acceleration_names_its_zones() {
        let mut a = result(30.0, 40.0);
        a.tool_accel_lowered = Some(AccelLowered {
            from_m_s2: 2.0,
            zones: vec![0, 2],
        });
        let text = zone_search(&a, &|i| i + 2);
        let lowered = "tool acceleration lowered to 1.00 m/s^2: at 2.00 ";
        assert!(
            text.contains(&format!(
                "{lowered}no frequency cleared zones 1, 3 (their speed ramps)\n"
            )),
            "{text}"
        );
        assert!(!text.contains("start and stop"), "{text}");
    }

    #[test]
    fn one_of_a_kind_is_said_in_the_singular() {
        let mut a = result(30.0, 40.0);
        a.plans_evaluated = 1;
        a.violations_outside_zones = 1;
        let stretch = |k: usize| Stretch {
            first_sample: k,
            last_sample: k,
            from_s: 0.002 * k as f64,
            to_s: 0.002 * k as f64,
            first_via: 3,
            last_via: 4,
            limit: "axis 6 speed".to_string(),
        };
        a.outside = (0..9).map(stretch).collect();
        a.params.end_ramp_accel_m_s2 = Some(0.5);
        a.end_ramp_accel_lowered = Some(EndRampsLowered {
            from_m_s2: 1.0,
            violations: 1,
        });
        let text = zone_search(&a, &|i| i + 2);
        for said in [
            "; 1 plan tried\n",
            "  1 sample over a joint limit remains on the technological path (no zone frequency \
             changes it):\n",
            "    ... and 1 more stretch\n",
            "they left 1 sample over a limit (0 now)\n",
        ] {
            assert!(text.contains(said), "{said:?} not in\n{text}");
        }
        a.outside.push(stretch(9));
        let text = zone_search(&a, &|i| i + 2);
        assert!(text.contains("    ... and 2 more stretches\n"), "{text}");
    }

    #[test]
    fn lowered_end_ramps_say_what_they_left() {
        let mut a = result(30.0, 40.0);
        a.params.end_ramp_accel_m_s2 = Some(0.25);
        a.end_ramp_accel_lowered = Some(EndRampsLowered {
            from_m_s2: 2.0,
            violations: 12,
        });
        let text = zone_search(&a, &|i| i + 2);
        let ramps = "start and stop ramps' acceleration lowered to 0.25 m/s^2: at 2.00 they \
                     left 12 samples over a limit (0 now)\n";
        assert!(text.contains(ramps), "{text}");
        assert!(!text.contains("tool acceleration"), "{text}");
    }
}
