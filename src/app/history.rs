//! Undo and redo over what an engineer changes in the window: the planner's parameters, the
//! via-points' regions and the tool's lead and tilt. A slider drag is one step: a state is
//! recorded once the pointer is released.

use crate::io::points_csv::ToolTip;
use crate::planner::{Params, Region};

/// Most steps kept to undo.
pub const MAX_UNDO: usize = 200;

/// What one step changes.
#[derive(Clone, Debug, PartialEq)]
pub struct EditState {
    pub params: Params,
    pub regions: Vec<Region>,
    pub tip: ToolTip,
}

/// The states before and after the current one.
#[derive(Clone, Debug)]
pub struct History {
    undo: Vec<EditState>,
    redo: Vec<EditState>,
    current: EditState,
}

impl History {
    pub fn new(current: EditState) -> Self {
        Self {
            undo: Vec::new(),
            redo: Vec::new(),
            current,
        }
    }

    /// Records `state` as a new step if it differs from the current one; a new step drops
    /// what could be redone.
    pub fn record(&mut self, state: EditState) {
        if state == self.current {
            return;
        }
        self.undo.push(std::mem::replace(&mut self.current, state));
        if self.undo.len() > MAX_UNDO {
            self.undo.remove(0);
        }
        self.redo.clear();
    }

    /// Whether these are the current step's values (checked every frame, so without
    /// building a state to compare).
    pub fn is_current(
        &self,
        params: &Params,
        mut regions: impl ExactSizeIterator<Item = Region>,
        tip: ToolTip,
    ) -> bool {
        let c = &self.current;
        c.params == *params
            && c.tip == tip
            && regions.len() == c.regions.len()
            && c.regions.iter().all(|r| regions.next() == Some(*r))
    }

    /// Steps back; the state to apply, if there was one.
    pub fn undo(&mut self) -> Option<&EditState> {
        let previous = self.undo.pop()?;
        self.redo
            .push(std::mem::replace(&mut self.current, previous));
        Some(&self.current)
    }

    /// Steps forward again; the state to apply, if there was one.
    pub fn redo(&mut self) -> Option<&EditState> {
        let next = self.redo.pop()?;
        self.undo.push(std::mem::replace(&mut self.current, next));
        Some(&self.current)
    }

    pub fn can_undo(&self) -> bool {
        !self.undo.is_empty()
    }

    pub fn can_redo(&self) -> bool {
        !self.redo.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn state(velocity: f64) -> EditState {
        EditState {
            params: Params {
                velocity,
                ..Params::default()
            },
            regions: vec![Region::Tech; 3],
            tip: ToolTip::default(),
        }
    }

    #[test]
    fn undo_redo_and_a_new_step_drops_the_redo() {
        let mut h = History::new(state(1.0));
        assert!(h.undo().is_none());
        h.record(state(1.0));
        assert!(!h.can_undo());
        h.record(state(2.0));
        h.record(state(3.0));
        assert_eq!(h.undo().unwrap().params.velocity, 2.0);
        assert_eq!(h.undo().unwrap().params.velocity, 1.0);
        assert!(h.undo().is_none());
        assert_eq!(h.redo().unwrap().params.velocity, 2.0);
        h.record(state(4.0));
        assert!(!h.can_redo());
        assert_eq!(h.undo().unwrap().params.velocity, 2.0);
        let s2 = state(2.0);
        assert!(h.is_current(&s2.params, s2.regions.iter().copied(), s2.tip));
        let reoriented = [Region::Tech, Region::Reorient, Region::Tech];
        assert!(!h.is_current(&s2.params, reoriented.into_iter(), s2.tip));
        assert!(!h.is_current(&state(4.0).params, s2.regions.iter().copied(), s2.tip));
    }
}
