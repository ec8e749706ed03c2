//! The viewer's model: the luminaires as the user is editing them, the global light switches, and
//! what has to be sent to the GPU.
//!
//! The UI never writes to a light directly: it turns every widget change into an [`Edit`] and
//! hands it to [`ViewState::apply`], which validates it (the same rules the scene file obeys, so a
//! saved scene always loads again), updates the state and marks what changed. The frame loop then
//! asks [`ViewState::render_lights`] for the lights as the renderer sees them (solo and the
//! master switch applied) and rewrites the GPU light buffer only when [`ViewState::take_dirty`]
//! says so. All of this is plain data and is unit-tested without a window or a GPU.

mod arrays;
mod light_edit;
mod renderer;

pub use self::arrays::{ArrayEdit, ArrayState, Snapshot};

use gonio_render::{LightDesc, LightSource};

use self::light_edit::apply_light_edit;
use crate::error::Error;

/// The colour-temperature range offered by the slider, kelvin (the range of real lamps).
pub const CCT_SLIDER_K: std::ops::RangeInclusive<f64> = 1800.0..=12000.0;

/// One luminaire as the user currently has it: the scene file's description of it, edited (what
/// Ctrl+S writes back), and where its distribution is on the GPU.
#[derive(Debug, Clone, PartialEq)]
pub struct LightState {
    /// The light as the scene file would say it now: name, source as written (relative to the
    /// scene file), pose, dimming, candela override, colour and switches.
    pub desc: LightDesc,
    /// Layer of the GPU LDT texture array that holds the distribution.
    pub layer: usize,
    /// The LDT's own candela scale (its metadata; 1.0 when absent).
    pub ldt_candela: f64,
    /// The luminous opening the calculations spread it over: its file's, or a point with
    /// `size = "point"` (a file given in the viewer too: [`ViewState::set_layer_opening`]).
    pub opening: gonio_render::Opening,
    /// Which light this is across edits (not in the file): the n loaded lights are 0..n, each
    /// added or copied one gets the next number. Undo, the selection and Ctrl+S follow a light
    /// by it, so a deleted and restored light is the same light again.
    pub id: u64,
}

impl LightState {
    /// Candela of an LDT value of 1.0: the scene's override, else the LDT's metadata.
    pub fn candela_scale(&self) -> f64 {
        self.desc.candela.unwrap_or(self.ldt_candela)
    }
}

/// A change to one light.
#[derive(Debug, Clone, PartialEq)]
pub enum LightEdit {
    /// Switch on or off.
    Enabled(bool),
    /// Cast shadows or pass through the scene.
    Shadows(bool),
    /// Dimming factor (≥ 0).
    Intensity(f64),
    /// Colour temperature in kelvin, or `None` for the LDT's own colour.
    Cct(Option<f64>),
    /// Photometric centre.
    Position([f64; 3]),
    /// Main axis S (any non-zero length); O is kept as close as possible and made orthogonal.
    Aim([f64; 3]),
    /// Orientation O (any length, not parallel to S); made orthogonal to S.
    Orient([f64; 3]),
    /// Candela override, or `None` for the LDT's own scale.
    Candela(Option<f64>),
    /// Another name (not empty, not another light's).
    Name(String),
}

/// A change made in the UI.
#[derive(Debug, Clone, PartialEq)]
pub enum Edit {
    /// A change to light `index`.
    Light(usize, LightEdit),
    /// Show only this light (`None` ends solo).
    Solo(Option<usize>),
    /// Switch every light on or off (their own switches).
    AllEnabled(bool),
    /// A change to array `index` (every member with it).
    Array(usize, ArrayEdit),
}

/// What the frame loop must send to the GPU.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Dirty {
    /// The light buffer must be rewritten.
    pub lights: bool,
    /// Lights were added, removed, renamed or restored: the panel's per-light lists follow.
    pub list: bool,
}

/// All lights and the switches over them.
#[derive(Debug, Clone, PartialEq)]
pub struct ViewState {
    lights: Vec<LightState>,
    /// The state as last loaded or saved, for writing back only what changed.
    saved: Vec<LightState>,
    solo: Option<usize>,
    dirty: Dirty,
    /// The id the next added light gets.
    next_id: u64,
    /// The scene's `[[array]]`s as edited, and as last loaded or saved.
    arrays: Vec<ArrayState>,
    saved_arrays: Vec<ArrayState>,
    /// What a `height = "ceiling"` array's members are lifted onto.
    ceilings: arrays::Ceilings,
    /// The luminous opening each LDT layer's file states, where known (else a point): what a
    /// light given that layer's file spreads its light over.
    layer_openings: Vec<gonio_render::Opening>,
}

impl ViewState {
    /// A state holding `lights` as loaded (they count as saved).
    pub fn new(mut lights: Vec<LightState>) -> ViewState {
        for (k, l) in lights.iter_mut().enumerate() {
            l.id = k as u64;
        }
        ViewState {
            saved: lights.clone(),
            next_id: lights.len() as u64,
            lights,
            solo: None,
            dirty: Dirty {
                lights: true,
                list: true,
            },
            arrays: Vec::new(),
            saved_arrays: Vec::new(),
            ceilings: arrays::Ceilings::default(),
            layer_openings: Vec::new(),
        }
    }

    /// Says that LDT layer `layer` holds a file stating `opening` (a point for an LDT image):
    /// lights given that layer from now on spread their light over it.
    pub fn set_layer_opening(&mut self, layer: usize, opening: gonio_render::Opening) {
        if self.layer_openings.len() <= layer {
            self.layer_openings
                .resize(layer + 1, gonio_render::Opening::Point);
        }
        self.layer_openings[layer] = opening;
    }

    /// The opening of a light of `size` showing layer `layer`'s file: the file's, unless the
    /// light says `size = "point"`, as a loaded scene's lights have it.
    pub fn opening_of(&self, layer: usize, size: gonio_render::LightSize) -> gonio_render::Opening {
        match size {
            gonio_render::LightSize::Point => gonio_render::Opening::Point,
            gonio_render::LightSize::File => self
                .layer_openings
                .get(layer)
                .copied()
                .unwrap_or(gonio_render::Opening::Point),
        }
    }

    /// A state holding `lights` and the `arrays` their members come from, as loaded.
    pub fn with_arrays(lights: Vec<LightState>, arrays: Vec<ArrayState>) -> ViewState {
        let mut s = ViewState::new(lights);
        s.saved_arrays = arrays.clone();
        s.arrays = arrays;
        s
    }

    /// The index of the light with this id, if it is there.
    pub fn index_of(&self, id: u64) -> Option<usize> {
        self.lights.iter().position(|l| l.id == id)
    }

    /// `base` if no light is called so, else `base-2`, `base-3`, … (the first one free).
    pub fn unique_name(&self, base: &str) -> String {
        let taken = |n: &str| self.lights.iter().any(|l| l.desc.name == n);
        if !taken(base) {
            return base.to_string();
        }
        (2..)
            .map(|k| format!("{base}-{k}"))
            .find(|n| !taken(n))
            .unwrap_or_default()
    }

    /// Adds `light` at the end of the list, with a fresh id, and a name made unique; returns its
    /// index. A copy of a member is a light of its own. (At the end, after any array's
    /// members, although a reload lists it before them: the other lights keep their indices,
    /// so their shadow maps stay where they are and only the new one is rendered.)
    pub fn add(&mut self, mut light: LightState) -> Result<usize, Error> {
        if light.desc.name.is_empty() {
            return Err(Error::Edit("a light needs a name".into()));
        }
        light.desc.name = self.unique_name(&light.desc.name);
        light.desc.member = None;
        light.id = self.next_id;
        self.next_id += 1;
        self.lights.push(light);
        self.dirty = Dirty {
            lights: true,
            list: true,
        };
        Ok(self.lights.len() - 1)
    }

    /// Copies the lights at `indices` (same pose and settings, `NAME-2`-style names) to the end
    /// of the list; returns the copies' ids.
    pub fn copy(&mut self, indices: &[usize]) -> Result<Vec<u64>, Error> {
        let copies: Vec<LightState> = indices
            .iter()
            .map(|&i| self.light_at(i).cloned())
            .collect::<Result<_, _>>()?;
        copies
            .into_iter()
            .map(|l| self.add(l).map(|k| self.lights[k].id))
            .collect()
    }

    /// Deletes the lights at `indices` (solo ends when its light goes); a deleted array member
    /// leaves a hole in its array (refused if it would leave it no member).
    pub fn remove(&mut self, indices: &[usize]) -> Result<(), Error> {
        for &i in indices {
            self.light_at(i)?;
        }
        self.exclude_deleted(indices)?;
        let gone: Vec<u64> = indices.iter().map(|&i| self.lights[i].id).collect();
        let solo = self.solo.map(|s| self.lights[s].id);
        self.lights.retain(|l| !gone.contains(&l.id));
        self.solo = solo.and_then(|id| self.index_of(id));
        self.dirty = Dirty {
            lights: true,
            list: true,
        };
        Ok(())
    }

    /// Puts back the lights and arrays as they were (undo, redo): solo follows its light if it
    /// is there.
    pub fn restore(&mut self, snapshot: Snapshot) {
        let Snapshot { lights, arrays } = snapshot;
        self.arrays = arrays;
        let solo = self.solo.map(|s| self.lights[s].id);
        self.next_id = self
            .next_id
            .max(lights.iter().map(|l| l.id + 1).max().unwrap_or(0));
        self.lights = lights;
        self.solo = solo.and_then(|id| self.index_of(id));
        self.dirty = Dirty {
            lights: true,
            list: true,
        };
    }

    fn light_at(&self, i: usize) -> Result<&LightState, Error> {
        let n = self.lights.len();
        self.lights
            .get(i)
            .ok_or_else(|| Error::Edit(format!("there is no light {i}; the scene has {n}")))
    }

    /// The lights as edited.
    pub fn lights(&self) -> &[LightState] {
        &self.lights
    }

    /// The lights as last loaded or saved.
    pub fn saved(&self) -> &[LightState] {
        &self.saved
    }

    /// True when the lights or arrays differ from the saved scene.
    pub fn is_modified(&self) -> bool {
        self.lights != self.saved || self.arrays != self.saved_arrays
    }

    /// Records that the current lights and arrays have been written to the scene file.
    pub fn mark_saved(&mut self) {
        self.saved = self.lights.clone();
        self.saved_arrays = self.arrays.clone();
    }

    /// The soloed light, if any.
    pub fn solo(&self) -> Option<usize> {
        self.solo
    }

    /// Whether light `i` contributes to the picture: its own switch, and solo.
    pub fn is_lit(&self, i: usize) -> bool {
        self.lights.get(i).is_some_and(|l| l.desc.enabled) && self.solo.is_none_or(|s| s == i)
    }

    /// Returns what changed since the last call and clears it.
    pub fn take_dirty(&mut self) -> Dirty {
        std::mem::take(&mut self.dirty)
    }

    /// Validates and applies an edit. An invalid edit changes nothing and says why.
    pub fn apply(&mut self, edit: Edit) -> Result<(), Error> {
        let n = self.lights.len();
        let light = |i: usize| -> Result<(), Error> {
            if i < n {
                Ok(())
            } else {
                Err(Error::Edit(format!(
                    "there is no light {i}; the scene has {n}"
                )))
            }
        };
        match edit {
            Edit::Solo(s) => {
                if let Some(i) = s {
                    light(i)?;
                }
                if self.solo != s {
                    self.solo = s;
                    self.dirty.lights = true;
                }
            }
            Edit::Array(a, e) => return self.apply_array(a, e),
            Edit::AllEnabled(on) => {
                for l in &mut self.lights {
                    l.desc.enabled = on;
                }
                for a in &mut self.arrays {
                    a.desc.light.enabled = on;
                }
                self.solo = None;
                self.dirty.lights = true;
            }
            Edit::Light(i, e) => {
                light(i)?;
                // A member is edited with its array, as one.
                if let Some(m) = self.lights[i].desc.member {
                    return self.apply_array(m.array, ArrayEdit::Light(e));
                }
                if let LightEdit::Name(name) = &e {
                    let name = name.trim();
                    if name.is_empty() {
                        return Err(Error::Edit("a light needs a name".into()));
                    }
                    if self
                        .lights
                        .iter()
                        .enumerate()
                        .any(|(j, l)| j != i && l.desc.name == name)
                    {
                        return Err(Error::Edit(format!(
                            "another light is called \"{name}\" already"
                        )));
                    }
                    if self.lights[i].desc.name != name {
                        self.lights[i].desc.name = name.to_string();
                        self.dirty.list = true;
                    }
                    return Ok(());
                }
                let mut l = self.lights[i].clone();
                apply_light_edit(&mut l.desc, e)?;
                if l != self.lights[i] {
                    self.lights[i] = l;
                    self.dirty.lights = true;
                }
            }
        }
        Ok(())
    }

    /// Points light `i` (its array, for a member) at another distribution already uploaded in
    /// `layer`, whose own candela scale is `ldt_candela`.
    pub fn set_source(
        &mut self,
        i: usize,
        source: LightSource,
        layer: usize,
        ldt_candela: f64,
    ) -> Result<(), Error> {
        let n = self.lights.len();
        // A member's distribution is its array's: every member takes it (a file picked, a
        // catalogue hit swapped in or put back).
        if let Some(m) = self.lights.get(i).and_then(|l| l.desc.member) {
            return self.set_array_source(m.array, source, layer, ldt_candela);
        }
        let size = self.lights.get(i).map(|l| l.desc.size).unwrap_or_default();
        let opening = self.opening_of(layer, size);
        let l = self
            .lights
            .get_mut(i)
            .ok_or_else(|| Error::Edit(format!("there is no light {i}; the scene has {n}")))?;
        l.desc.source = source;
        l.layer = layer;
        l.ldt_candela = ldt_candela;
        l.opening = opening;
        self.dirty.lights = true;
        Ok(())
    }

    /// Where a new distribution for light `i` should go in the texture array: the layer of another
    /// light already using `source`, else its own layer if no other light shares it (overwritten
    /// in place), else a new layer at the end.
    pub fn plan_layer(&self, i: usize, source: &LightSource, layer_count: usize) -> LayerPlan {
        if let Some(other) = self
            .lights
            .iter()
            .find(|l| l.desc.source.path() == source.path())
        {
            return LayerPlan::Reuse(other.layer);
        }
        let own = self.lights.get(i).map(|l| l.layer);
        match own {
            Some(k)
                if self
                    .lights
                    .iter()
                    .enumerate()
                    .all(|(j, l)| j == i || l.layer != k) =>
            {
                LayerPlan::Replace(k)
            }
            _ => LayerPlan::Append(layer_count),
        }
    }

    /// The lights whose distribution is in `layer`.
    pub fn users_of_layer(&self, layer: usize) -> Vec<usize> {
        (0..self.lights.len())
            .filter(|&i| self.lights[i].layer == layer)
            .collect()
    }
}

/// Where to put a distribution in the texture array (see [`ViewState::plan_layer`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LayerPlan {
    /// Already uploaded in this layer.
    Reuse(usize),
    /// Overwrite this layer (nobody else uses it).
    Replace(usize),
    /// Add this new layer (the texture array grows).
    Append(usize),
}

#[cfg(test)]
pub(crate) mod array_tests;
#[cfg(test)]
pub(crate) mod tests;
