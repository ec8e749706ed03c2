//! Undo and redo (Ctrl+Z, Ctrl+Shift+Z) of every edit of the lights, back to the scene as loaded.
//!
//! The history holds whole states of the light list and the arrays ([`Snapshot`]): lights are
//! small (a few hundred bytes each), so a copy per step is simpler and safer than inverting each
//! kind of edit, and it covers additions, deletions, source swaps and arrays rearranged alike. A drag of a slider or a field sends one edit per
//! frame; the frame loop gives such edits a [`MergeKey`] (the same gesture on the same lights)
//! and consecutive steps with the same key become one, so one undo takes back the whole drag.

use crate::state::{ArrayEdit, Edit, LightEdit, Snapshot};

/// Most steps kept; the oldest go first.
pub const LIMIT: usize = 1000;

/// Says which consecutive steps are one gesture: the pointer press they belong to, the kind of
/// edit and the lights it went to.
pub type MergeKey = (u64, &'static str, Vec<usize>);

struct Step {
    before: Snapshot,
    key: Option<MergeKey>,
}

/// The undo and redo stacks.
#[derive(Default)]
pub struct History {
    undo: Vec<Step>,
    redo: Vec<Snapshot>,
}

impl History {
    /// Records that the lights went from `before` to `after`. Nothing when they are equal; merged
    /// into the last step when both carry the same `key`. A new step clears the redo stack.
    pub fn record(&mut self, before: Snapshot, after: &Snapshot, key: Option<MergeKey>) {
        if before == *after {
            return;
        }
        self.redo.clear();
        if key.is_some()
            && let Some(last) = self.undo.last()
            && last.key == key
        {
            return;
        }
        self.undo.push(Step { before, key });
        if self.undo.len() > LIMIT {
            self.undo.remove(0);
        }
    }

    /// The state before the last step, given the `current` one (which redo then brings back).
    pub fn undo(&mut self, current: &Snapshot) -> Option<Snapshot> {
        let step = self.undo.pop()?;
        self.redo.push(current.clone());
        Some(step.before)
    }

    /// The state the last undo left, given the `current` one (which undo then brings back).
    pub fn redo(&mut self, current: &Snapshot) -> Option<Snapshot> {
        let next = self.redo.pop()?;
        self.undo.push(Step {
            before: current.clone(),
            key: None,
        });
        Some(next)
    }

    /// Whether there is a step to undo.
    pub fn can_undo(&self) -> bool {
        !self.undo.is_empty()
    }

    /// Whether there is a step to redo.
    pub fn can_redo(&self) -> bool {
        !self.redo.is_empty()
    }

    /// Whether any state kept holds a light drawn from texture-array layer `layer` (so the layer
    /// must not be overwritten: an undo would bring that light back).
    pub fn uses_layer(&self, layer: usize) -> bool {
        self.undo
            .iter()
            .map(|s| &s.before)
            .chain(&self.redo)
            .any(|s| {
                s.lights.iter().any(|l| l.layer == layer)
                    || s.arrays.iter().any(|a| a.layer == layer)
            })
    }
}

/// The merge key of one frame's edits: `Some` when they are all edits of one kind to lights (a
/// drag changes one value of the same lights each frame), `None` otherwise.
pub fn merge_key(press: u64, edits: &[Edit]) -> Option<MergeKey> {
    let mut kind = None;
    let mut lights = Vec::new();
    for e in edits {
        let (i, le) = match e {
            Edit::Light(i, le) => (i, le),
            // An array's drag (its rectangle, its height, its dimmer) is one step too.
            Edit::Array(a, ArrayEdit::Arrange(_)) => {
                if kind.is_some_and(|x| x != "arrange") {
                    return None;
                }
                kind = Some("arrange");
                lights.push(*a);
                continue;
            }
            Edit::Array(a, ArrayEdit::Light(le)) => (a, le),
            _ => return None,
        };
        let k = match le {
            LightEdit::Enabled(_) => "enabled",
            LightEdit::Shadows(_) => "shadows",
            LightEdit::Intensity(_) => "intensity",
            LightEdit::Cct(_) => "cct",
            LightEdit::Position(_) => "position",
            LightEdit::Aim(_) => "aim",
            LightEdit::Orient(_) => "orient",
            LightEdit::Candela(_) => "candela",
            LightEdit::Name(_) => "name",
        };
        if kind.is_some_and(|x| x != k) {
            return None;
        }
        kind = Some(k);
        lights.push(*i);
    }
    lights.sort_unstable();
    lights.dedup();
    kind.map(|k| (press, k, lights))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::state::ViewState;
    use crate::state::tests::light;

    fn intensities(s: &ViewState) -> Vec<f64> {
        s.lights().iter().map(|l| l.desc.intensity).collect()
    }

    /// Applies `edits` to `s` as the frame loop does: state before, edits, record.
    fn frame(s: &mut ViewState, h: &mut History, edits: Vec<Edit>, key: Option<MergeKey>) {
        let before = s.snapshot();
        for e in edits {
            s.apply(e).unwrap();
        }
        h.record(before, &s.snapshot(), key);
    }

    #[test]
    fn undo_walks_back_to_the_loaded_state_and_redo_forward_again() {
        let mut s = ViewState::new(vec![light("a", 0), light("b", 0)]);
        let loaded = s.snapshot();
        let mut h = History::default();
        assert!(!h.can_undo() && h.undo(&s.snapshot()).is_none());
        frame(
            &mut s,
            &mut h,
            vec![Edit::Light(0, LightEdit::Intensity(0.5))],
            None,
        );
        let before = s.snapshot();
        s.copy(&[0, 1]).unwrap();
        h.record(before, &s.snapshot(), None);
        let before = s.snapshot();
        s.remove(&[1]).unwrap();
        h.record(before, &s.snapshot(), None);
        // a, a-2, b-2: the names show which light is which.
        let names: Vec<&str> = s.lights().iter().map(|l| l.desc.name.as_str()).collect();
        assert_eq!(names, ["a", "a-2", "b-2"]);
        let end = s.snapshot();
        // Undo: before the delete (4 lights), before the copy (2), before the dimming (2).
        for want in [4, 2, 2] {
            let back = h.undo(&s.snapshot()).unwrap();
            s.restore(back);
            assert_eq!(s.lights().len(), want);
        }
        assert_eq!(s.snapshot(), loaded, "back to the scene as loaded");
        assert!(!s.is_modified());
        assert!(h.undo(&s.snapshot()).is_none(), "nothing before the load");
        for _ in 0..3 {
            let fwd = h.redo(&s.snapshot()).unwrap();
            s.restore(fwd);
        }
        assert_eq!(s.snapshot(), end);
        assert!(!h.can_redo());
        // A new edit after an undo drops what could have been redone.
        let back = h.undo(&s.snapshot()).unwrap();
        s.restore(back);
        frame(
            &mut s,
            &mut h,
            vec![Edit::Light(0, LightEdit::Enabled(false))],
            None,
        );
        assert!(!h.can_redo());
    }

    #[test]
    fn a_drag_is_one_step_and_a_new_press_another() {
        let mut s = ViewState::new(vec![light("a", 0), light("b", 0)]);
        let mut h = History::default();
        // Press 1: the intensity of both lights dragged over five frames.
        for k in 1..=5 {
            let x = 1.0 - 0.1 * f64::from(k);
            let edits = vec![
                Edit::Light(0, LightEdit::Intensity(x)),
                Edit::Light(1, LightEdit::Intensity(x)),
            ];
            let key = merge_key(1, &edits);
            assert_eq!(key, Some((1, "intensity", vec![0, 1])));
            frame(&mut s, &mut h, edits, key);
        }
        // Press 2: the same slider again, one frame.
        let edits = vec![Edit::Light(0, LightEdit::Intensity(0.2))];
        let key = merge_key(2, &edits);
        frame(&mut s, &mut h, edits, key);
        assert_eq!(intensities(&s), [0.2, 0.5]);
        s.restore(h.undo(&s.snapshot()).unwrap());
        assert_eq!(intensities(&s), [0.5, 0.5]);
        s.restore(h.undo(&s.snapshot()).unwrap());
        assert_eq!(intensities(&s), [1.0, 1.0], "the whole first drag at once");
        assert!(!h.can_undo());
        // Mixed kinds never merge; an unchanged state records nothing.
        assert_eq!(
            merge_key(
                3,
                &[
                    Edit::Light(0, LightEdit::Intensity(0.1)),
                    Edit::Light(0, LightEdit::Enabled(true))
                ]
            ),
            None
        );
        assert_eq!(merge_key(3, &[Edit::Solo(Some(0))]), None);
        h.record(s.snapshot(), &s.snapshot(), None);
        assert!(!h.can_undo());
    }

    #[test]
    fn layers_kept_for_undo_are_known() {
        let mut s = ViewState::new(vec![light("a", 3)]);
        let mut h = History::default();
        let before = s.snapshot();
        s.set_source(0, gonio_render::LightSource::Ldt("x.exr".into()), 4, 1.0)
            .unwrap();
        h.record(before, &s.snapshot(), None);
        assert!(h.uses_layer(3), "undo brings layer 3 back");
        assert!(!h.uses_layer(4), "only the current state uses layer 4");
    }
}
