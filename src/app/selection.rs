//! Via-points picked in the 3-D view: a click picks the nearest one on screen (within
//! [`PICK_RADIUS_PT`]) and clears the rest, a shift-click adds or removes one, a ctrl-drag
//! picks every via-point in its box (with shift: adds them).

use std::collections::BTreeSet;

use egui::{Pos2, Rect};

/// How far from a via-point (points on screen) a click still picks it.
pub const PICK_RADIUS_PT: f32 = 8.0;

/// What the pointer asked for in the 3-D view.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Pick {
    Click { at: Pos2, add: bool },
    Box { rect: Rect, add: bool },
}

/// The picked via-points, by index.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Selection {
    picked: BTreeSet<usize>,
}

impl Selection {
    /// Applies `pick`, given each via-point's place on screen (None: behind the camera).
    pub fn apply(&mut self, pick: Pick, screen: &[Option<Pos2>]) {
        match pick {
            Pick::Click { at, add } => {
                let hit = nearest(screen, at);
                match (hit, add) {
                    (Some(i), true) => {
                        if !self.picked.remove(&i) {
                            self.picked.insert(i);
                        }
                    }
                    (Some(i), false) => self.picked = BTreeSet::from([i]),
                    (None, true) => {}
                    (None, false) => self.picked.clear(),
                }
            }
            Pick::Box { rect, add } => {
                if !add {
                    self.picked.clear();
                }
                let inside = screen
                    .iter()
                    .enumerate()
                    .filter(|(_, p)| p.is_some_and(|p| rect.contains(p)));
                self.picked.extend(inside.map(|(i, _)| i));
            }
        }
    }

    pub fn clear(&mut self) {
        self.picked.clear();
    }

    pub fn len(&self) -> usize {
        self.picked.len()
    }

    pub fn is_empty(&self) -> bool {
        self.picked.is_empty()
    }

    pub fn contains(&self, i: usize) -> bool {
        self.picked.contains(&i)
    }

    /// The picked indices, in path order.
    pub fn iter(&self) -> impl Iterator<Item = usize> + '_ {
        self.picked.iter().copied()
    }

    /// Drops indices beyond `n` via-points (after a new part is loaded).
    pub fn keep_below(&mut self, n: usize) {
        self.picked.retain(|i| *i < n);
    }
}

/// The via-point nearest to `at` on screen, if one is within [`PICK_RADIUS_PT`].
pub fn nearest(screen: &[Option<Pos2>], at: Pos2) -> Option<usize> {
    screen
        .iter()
        .enumerate()
        .filter_map(|(i, p)| p.map(|p| (i, p.distance(at))))
        .filter(|(_, d)| *d <= PICK_RADIUS_PT)
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(i, _)| i)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn click_shift_click_and_box() {
        let screen: Vec<Option<Pos2>> = (0..10)
            .map(|i| (i != 5).then(|| Pos2::new(10.0 * i as f32, 0.0)))
            .collect();
        let mut s = Selection::default();
        let click = |x: f32, add| Pick::Click {
            at: Pos2::new(x, 3.0),
            add,
        };
        s.apply(click(21.0, false), &screen);
        assert_eq!(s.iter().collect::<Vec<_>>(), [2]);
        s.apply(click(39.0, true), &screen);
        s.apply(click(61.0, true), &screen);
        assert_eq!(s.iter().collect::<Vec<_>>(), [2, 4, 6]);
        // Shift-click on a picked one drops it; a click on nothing keeps a shift selection.
        s.apply(click(41.0, true), &screen);
        s.apply(click(200.0, true), &screen);
        assert_eq!(s.iter().collect::<Vec<_>>(), [2, 6]);
        // A box over 3..=7 (5 is behind the camera), then a box that adds 0.
        let boxed = |x0: f32, x1: f32, add| Pick::Box {
            rect: Rect::from_min_max(Pos2::new(x0, -5.0), Pos2::new(x1, 5.0)),
            add,
        };
        s.apply(boxed(25.0, 75.0, false), &screen);
        assert_eq!(s.iter().collect::<Vec<_>>(), [3, 4, 6, 7]);
        s.apply(boxed(-5.0, 5.0, true), &screen);
        assert_eq!(s.len(), 5);
        s.apply(click(500.0, false), &screen);
        assert!(s.is_empty());
    }
}
