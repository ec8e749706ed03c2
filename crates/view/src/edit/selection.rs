//! Which lights are selected, and how an edit of one of them goes to all of them.
//!
//! The selection holds light ids ([`crate::state::LightState::id`]), not indices, so it stays
//! right when lights before it are deleted, or an undo brings others back. An edit made in the
//! panel on a selected light fans out to every selected light: a move moves them all by the same
//! amount (their arrangement is kept), switching, dimming, colour and aim set the same value on
//! all; a rename stays with its light.

use std::collections::BTreeSet;

use crate::state::{Edit, LightEdit, ViewState};

/// The selected lights.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Selection {
    ids: BTreeSet<u64>,
}

impl Selection {
    /// A click on light `id`: it alone, or with shift, toggled in or out of the selection.
    pub fn click(&mut self, id: u64, shift: bool) {
        if !shift {
            self.ids.clear();
            self.ids.insert(id);
        } else if !self.ids.remove(&id) {
            self.ids.insert(id);
        }
    }

    /// The lights inside a rectangle: they alone, or with shift, added.
    pub fn rectangle(&mut self, ids: impl IntoIterator<Item = u64>, shift: bool) {
        if !shift {
            self.ids.clear();
        }
        self.ids.extend(ids);
    }

    /// Exactly these lights.
    pub fn set(&mut self, ids: impl IntoIterator<Item = u64>) {
        self.ids = ids.into_iter().collect();
    }

    /// Nothing selected.
    pub fn clear(&mut self) {
        self.ids.clear();
    }

    /// Whether light `id` is selected.
    pub fn contains(&self, id: u64) -> bool {
        self.ids.contains(&id)
    }

    /// How many lights are selected (of those still there).
    pub fn len(&self, state: &ViewState) -> usize {
        self.indices(state).len()
    }

    /// Whether no light still there is selected.
    pub fn is_empty(&self, state: &ViewState) -> bool {
        self.len(state) == 0
    }

    /// The selected lights still in `state`, as indices in list order.
    pub fn indices(&self, state: &ViewState) -> Vec<usize> {
        state
            .lights()
            .iter()
            .enumerate()
            .filter(|(_, l)| self.ids.contains(&l.id))
            .map(|(i, _)| i)
            .collect()
    }

    /// The edit `e` made on light `i`, for every light it goes to: only `i` unless `i` is one of
    /// several selected lights.
    pub fn fan_out(&self, state: &ViewState, i: usize, e: LightEdit) -> Vec<Edit> {
        let Some(light) = state.lights().get(i) else {
            return vec![Edit::Light(i, e)];
        };
        let targets = self.indices(state);
        if !self.ids.contains(&light.id) || targets.len() < 2 || matches!(e, LightEdit::Name(_)) {
            return vec![Edit::Light(i, e)];
        }
        let from = light.desc.position;
        targets
            .into_iter()
            .map(|j| {
                let e = match &e {
                    LightEdit::Position(p) => {
                        let q = state.lights()[j].desc.position;
                        LightEdit::Position([0, 1, 2].map(|c| q[c] + p[c] - from[c]))
                    }
                    other => other.clone(),
                };
                Edit::Light(j, e)
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::state::tests::light;

    fn state() -> ViewState {
        let mut lights = vec![light("a", 0), light("b", 0), light("c", 0)];
        for (k, l) in lights.iter_mut().enumerate() {
            l.desc.position = [k as f64, 2.5, 0.0];
        }
        ViewState::new(lights)
    }

    #[test]
    fn clicks_shift_clicks_and_rectangles_pick_the_lights() {
        let s = state();
        let mut sel = Selection::default();
        sel.click(1, false);
        assert_eq!(sel.indices(&s), [1]);
        sel.click(2, true);
        assert_eq!(sel.indices(&s), [1, 2]);
        sel.click(1, true);
        assert_eq!(
            sel.indices(&s),
            [2],
            "shift-click takes a selected light out"
        );
        sel.click(0, false);
        assert_eq!(sel.indices(&s), [0]);
        sel.rectangle([1, 2], true);
        assert_eq!(sel.indices(&s), [0, 1, 2]);
        sel.rectangle([2], false);
        assert_eq!(sel.indices(&s), [2]);
    }

    #[test]
    fn the_selection_follows_its_lights_through_a_delete() {
        let mut s = state();
        let mut sel = Selection::default();
        sel.set([2]);
        s.remove(&[0]).unwrap();
        assert_eq!(sel.indices(&s), [1], "c is now second");
        s.remove(&[1]).unwrap();
        assert!(sel.is_empty(&s));
    }

    #[test]
    fn an_edit_of_a_selected_light_goes_to_all_selected_lights() {
        let mut s = state();
        let mut sel = Selection::default();
        sel.set([0, 2]);
        // Light 2 dragged from x = 2 to x = 2.5, y = 2.5 to 2.0: light 0 moves by the same.
        for e in sel.fan_out(&s, 2, LightEdit::Position([2.5, 2.0, 0.0])) {
            s.apply(e).unwrap();
        }
        let pos: Vec<[f64; 3]> = s.lights().iter().map(|l| l.desc.position).collect();
        assert_eq!(pos, [[0.5, 2.0, 0.0], [1.0, 2.5, 0.0], [2.5, 2.0, 0.0]]);
        for e in sel.fan_out(&s, 0, LightEdit::Intensity(0.3)) {
            s.apply(e).unwrap();
        }
        for e in sel.fan_out(&s, 0, LightEdit::Cct(Some(4000.0))) {
            s.apply(e).unwrap();
        }
        for e in sel.fan_out(&s, 2, LightEdit::Enabled(false)) {
            s.apply(e).unwrap();
        }
        let l = s.lights();
        assert_eq!(
            [0, 1, 2].map(|k| (l[k].desc.intensity, l[k].desc.cct_k, l[k].desc.enabled)),
            [
                (0.3, Some(4000.0), false),
                (1.0, Some(3000.0), true),
                (0.3, Some(4000.0), false)
            ]
        );
        // A light outside the selection is edited alone; a rename never fans out.
        assert_eq!(sel.fan_out(&s, 1, LightEdit::Intensity(2.0)).len(), 1);
        assert_eq!(sel.fan_out(&s, 0, LightEdit::Name("z".into())).len(), 1);
    }
}
