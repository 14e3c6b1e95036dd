//! Counts and numbers in words, one rule for every message: the reports, the command line,
//! the window's status and the robot's searches.

/// A number as a person reads it: up to six significant digits, never 300 (the planner's
/// own rule for its parameter errors, [`crate::planner::params::shown`]).
pub fn bounded(v: f64) -> String {
    crate::planner::params::shown(v)
}

/// `n` and its noun, plural but for one: "1 re-orientation zone", "70 via-points",
/// "2 stretches" (English's regular plural: "-es" after a sibilant).
pub fn counted(n: usize, noun: &str) -> String {
    if n == 1 {
        return format!("1 {noun}");
    }
    let sibilant = ["s", "x", "z", "ch", "sh"]
        .iter()
        .any(|e| noun.ends_with(e));
    format!("{n} {noun}{}", if sibilant { "es" } else { "s" })
}

/// A duration in the largest unit that keeps it readable: `42 s`, `7.5 min`, `20.3 h`.
pub fn duration(seconds: f64) -> String {
    if seconds < 0.95 {
        "under a second".into()
    } else if seconds < 120.0 {
        format!("{seconds:.0} s")
    } else if seconds < 7200.0 {
        format!("{:.1} min", seconds / 60.0)
    } else {
        format!("{:.1} h", seconds / 3600.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn durations_read_in_their_unit() {
        assert_eq!(duration(42.4), "42 s");
        assert_eq!(duration(0.3), "under a second");
        assert_eq!(duration(0.96), "1 s");
        assert_eq!(duration(450.0), "7.5 min");
        assert_eq!(duration(73_080.0), "20.3 h");
    }

    #[test]
    fn a_count_is_singular_for_one_alone() {
        assert_eq!(counted(0, "via-point"), "0 via-points");
        assert_eq!(counted(1, "re-orientation zone"), "1 re-orientation zone");
        assert_eq!(counted(70, "via-point"), "70 via-points");
        assert_eq!(counted(1, "stretch"), "1 stretch");
        assert_eq!(counted(9, "stretch"), "9 stretches");
    }
}
