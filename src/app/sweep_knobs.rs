//! The Trade-offs tab's table of knobs: each a parameter the planner takes, switched on or
//! off, with the range it is swept over (from, to, steps), filled around the current
//! settings; the grid it makes ([`crate::sweep::grid`]) and what that grid would cost.

use crate::planner::Params;
use crate::sweep::{self, Axis, Knob};

/// One row of the table.
#[derive(Clone, Debug, PartialEq)]
pub struct KnobRow {
    pub knob: Knob,
    pub on: bool,
    pub from: f64,
    pub to: f64,
    pub steps: usize,
}

impl KnobRow {
    /// Its values: `steps` evenly from `from` to `to`, or `from` alone for one step.
    pub fn values(&self) -> Vec<f64> {
        match self.steps {
            0 | 1 => vec![self.from],
            n => sweep::evenly(self.from, self.to, n),
        }
    }
}

/// The most steps a row offers in the window (the command line takes [`sweep::MAX_STEPS`]).
pub const MAX_STEPS: usize = 20;

/// The knobs of a part with `zones` re-orientation zones, around `p`: Acc_pos and Acc_or
/// from 0.4 to 1 in four steps and, with zones, every zone's frequency from 10 Hz to F
/// tech in six, switched on (the sweep the tab always made); the process speed (or the
/// Velocity, without one), F tech, each zone alone (with two or more), the tolerance, the
/// tool's acceleration and the corner blend switched off, each from half to one and a half
/// times its current value in three steps.
pub fn around(p: &Params, zones: usize) -> Vec<KnobRow> {
    let mut knobs = vec![if p.speed_mm_s.is_some() {
        Knob::Speed
    } else {
        Knob::Velocity
    }];
    knobs.extend([Knob::FreqTech]);
    if zones > 0 {
        knobs.push(Knob::FreqZone);
    }
    if zones > 1 {
        knobs.extend((0..zones).map(Knob::FreqOneZone));
    }
    knobs.extend([
        Knob::AccPos,
        Knob::AccOr,
        Knob::Tolerance,
        Knob::MaxToolAccel,
        Knob::BlendFine,
    ]);
    knobs.into_iter().map(|k| row_around(k, p)).collect()
}

/// `knob`'s row around its value in `p`.
fn row_around(knob: Knob, p: &Params) -> KnobRow {
    let (lo, hi) = knob.range();
    let v = knob.get(p);
    let (on, from, to, steps) = match knob {
        Knob::AccPos | Knob::AccOr => (true, v.min(0.4), 1.0, 4),
        Knob::FreqZone => (true, 10f64.min(p.freq_hz), p.freq_hz, 6),
        // A corner blend of 0 (the default) has no half: 0 to 2 mm.
        Knob::BlendFine if v == 0.0 => (false, 0.0, 2.0, 3),
        _ => (false, (0.5 * v).max(lo), (1.5 * v).min(hi), 3),
    };
    KnobRow {
        knob,
        on,
        from: round3(from),
        to: round3(to),
        steps,
    }
}

/// Three significant digits: 0.6 of 1.2 m/s^2 is 0.6, not 0.6000000000000001.
fn round3(v: f64) -> f64 {
    format!("{v:.2e}").parse().unwrap_or(v)
}

/// The most plans a sweep in the window makes: the plot redraws every plan and its front
/// each frame (`pathtune sweep` takes up to [`sweep::MAX_PLANS`]).
pub const MAX_WINDOW_PLANS: usize = 5000;

/// The grid's axes from the rows switched on, every value checked against its parameter's
/// range over `base`; an error names the knob and the range, or says the grid is larger
/// than the window takes ([`MAX_WINDOW_PLANS`]).
pub fn axes(rows: &[KnobRow], base: &Params) -> Result<Vec<Axis>, String> {
    let n = plans(rows);
    if n > MAX_WINDOW_PLANS {
        return Err(format!(
            "{n} plans: the window sweeps at most {MAX_WINDOW_PLANS} (fewer steps, or \
             `pathtune sweep`, which takes up to {})",
            sweep::MAX_PLANS
        ));
    }
    let mut out = Vec::new();
    for r in rows.iter().filter(|r| r.on) {
        if r.steps > 1 && r.to < r.from {
            return Err(format!("{}: \"to\" is below \"from\"", r.knob.label()));
        }
        let axis = Axis::checked(r.knob, r.values(), base).map_err(|(v, e)| {
            let (lo, hi) = r.knob.range();
            format!("{}: {v} is outside {lo}..{hi} ({e})", r.knob.label())
        })?;
        out.push(axis);
    }
    Ok(out)
}

/// How many plans the rows switched on make (saturating: twenty knobs of twenty steps are
/// more than a `usize` counts).
pub fn plans(rows: &[KnobRow]) -> usize {
    rows.iter()
        .filter(|r| r.on)
        .fold(1usize, |n, r| n.saturating_mul(r.steps.max(1)))
}

/// The table: a row a knob, its switch, from, to and steps.
pub fn table_ui(ui: &mut egui::Ui, rows: &mut [KnobRow]) {
    egui::Grid::new("sweep knobs")
        .num_columns(4)
        .spacing([6.0, 2.0])
        .striped(true)
        .show(ui, |ui| {
            ui.weak("knob");
            ui.weak("from");
            ui.weak("to");
            ui.weak("steps");
            ui.end_row();
            for r in rows.iter_mut() {
                let name = ui.checkbox(&mut r.on, r.knob.label());
                let (lo, hi) = r.knob.range();
                let speed = (hi - lo) / 500.0;
                let (on, ranged) = (r.on, r.on && r.steps > 1);
                let value = |v| egui::DragValue::new(v).range(lo..=hi).speed(speed);
                ui.add_enabled(on, value(&mut r.from)).labelled_by(name.id);
                ui.add_enabled(ranged, value(&mut r.to))
                    .labelled_by(name.id);
                ui.add_enabled(on, egui::DragValue::new(&mut r.steps).range(1..=MAX_STEPS))
                    .labelled_by(name.id);
                ui.end_row();
            }
        });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_around_the_defaults_makes_the_tabs_old_sweep() {
        let p = Params::default();
        let rows = around(&p, 1);
        assert_eq!(plans(&rows), 96);
        let axes = axes(&rows, &p).unwrap();
        let knobs: Vec<Knob> = axes.iter().map(|a| a.knob).collect();
        assert_eq!(knobs, vec![Knob::FreqZone, Knob::AccPos, Knob::AccOr]);
        assert_eq!(axes[1].values, vec![0.4, 0.6, 0.8, 1.0]);
        // Without zones, no zone row; with three, each zone alone too.
        assert_eq!(plans(&around(&p, 0)), 16);
        let three = around(&p, 3);
        assert!(three.iter().any(|r| r.knob == Knob::FreqOneZone(2)));
    }

    #[test]
    fn every_row_switched_on_around_the_defaults_is_valid() {
        for speed in [None, Some(100.0), Some(4000.0)] {
            let p = Params {
                speed_mm_s: speed,
                ..Params::default()
            };
            let mut rows = around(&p, 2);
            for r in &mut rows {
                r.on = true;
                r.steps = 2;
            }
            axes(&rows, &p).unwrap_or_else(|e| panic!("{speed:?}: {e}"));
        }
    }

    #[test]
    fn a_value_out_of_range_names_its_knob_and_the_range() {
        let p = Params::default();
        let mut rows = around(&p, 0);
        let tol = rows.iter_mut().find(|r| r.knob == Knob::Tolerance).unwrap();
        tol.on = true;
        tol.from = 0.001;
        let e = axes(&rows, &p).unwrap_err();
        assert!(
            e.contains("Tolerance [mm]: 0.001 is outside 0.01..100"),
            "{e}"
        );
        let tol = rows.iter_mut().find(|r| r.knob == Knob::Tolerance).unwrap();
        (tol.from, tol.to) = (5.0, 1.0);
        let e = axes(&rows, &p).unwrap_err();
        assert!(e.contains("below"), "{e}");
    }

    #[test]
    fn a_grid_larger_than_the_window_takes_is_refused_with_its_size() {
        let p = Params::default();
        // Twenty zones, each alone: 30 knobs of 20 steps.
        let mut rows = around(&p, 20);
        for r in &mut rows {
            (r.on, r.steps) = (true, MAX_STEPS);
        }
        assert_eq!(plans(&rows), usize::MAX);
        let e = axes(&rows, &p).unwrap_err();
        assert!(e.contains("the window sweeps at most 5000"), "{e}");
        for r in &mut rows {
            r.on = matches!(r.knob, Knob::AccPos | Knob::AccOr | Knob::Tolerance);
        }
        assert_eq!(plans(&rows), 8000);
        assert!(axes(&rows, &p).is_err());
        rows.iter_mut()
            .find(|r| r.knob == Knob::Tolerance)
            .unwrap()
            .steps = 12;
        assert_eq!(axes(&rows, &p).map(|a| a.len()), Ok(3));
    }
}
