//! The viewer's model: the luminaires as the user is editing them, the global light switches, and
//! what has to be sent to the GPU.
//!
//! The UI never writes to a light directly: it turns every widget change into an [`Edit`] and
//! hands it to [`ViewState::apply`], which validates it (the same rules the scene file obeys, so a
//! saved scene always loads again), updates the state and marks what changed. The frame loop then
//! asks [`ViewState::render_lights`] for the lights as the renderer sees them (solo and the
//! master switch applied) and rewrites the GPU light buffer only when [`ViewState::take_dirty`]
//! says so. All of this is plain data and is unit-tested without a window or a GPU.

use glam::DVec3;
use gonio_render::{CCT_MAX_K, CCT_MIN_K, LightDesc, LightSource, default_orient, orthogonalise};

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
}

fn check_vector(v: [f64; 3], what: &str) -> Result<DVec3, Error> {
    if v.iter().any(|c| !c.is_finite()) {
        return Err(Error::Edit(format!("{what} {v:?} is not a finite vector")));
    }
    Ok(DVec3::from(v))
}

fn check_direction(v: [f64; 3], what: &str) -> Result<DVec3, Error> {
    let d = check_vector(v, what)?;
    if d.length() < 1e-9 {
        return Err(Error::Edit(format!(
            "{what} has zero length; expected a direction"
        )));
    }
    Ok(d.normalize())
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
        }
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
    /// index.
    pub fn add(&mut self, mut light: LightState) -> Result<usize, Error> {
        if light.desc.name.is_empty() {
            return Err(Error::Edit("a light needs a name".into()));
        }
        light.desc.name = self.unique_name(&light.desc.name);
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

    /// Deletes the lights at `indices` (solo ends when its light goes).
    pub fn remove(&mut self, indices: &[usize]) -> Result<(), Error> {
        for &i in indices {
            self.light_at(i)?;
        }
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

    /// Puts back a list of lights as it was (undo, redo): solo follows its light if it is there.
    pub fn restore(&mut self, lights: Vec<LightState>) {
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

    /// True when the lights differ from the saved scene.
    pub fn is_modified(&self) -> bool {
        self.lights != self.saved
    }

    /// Records that the current lights have been written to the scene file.
    pub fn mark_saved(&mut self) {
        self.saved = self.lights.clone();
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
            Edit::AllEnabled(on) => {
                for l in &mut self.lights {
                    l.desc.enabled = on;
                }
                self.solo = None;
                self.dirty.lights = true;
            }
            Edit::Light(i, e) => {
                light(i)?;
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

    /// Points light `i` at another distribution already uploaded in `layer`, whose own candela
    /// scale is `ldt_candela`.
    pub fn set_source(
        &mut self,
        i: usize,
        source: LightSource,
        layer: usize,
        ldt_candela: f64,
    ) -> Result<(), Error> {
        let n = self.lights.len();
        let l = self
            .lights
            .get_mut(i)
            .ok_or_else(|| Error::Edit(format!("there is no light {i}; the scene has {n}")))?;
        l.desc.source = source;
        l.layer = layer;
        l.ldt_candela = ldt_candela;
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

impl ViewState {
    /// The state of a loaded scene: its lights as the file describes them, and the LDT layers
    /// the loader assigned.
    pub fn from_scene(scene: &gonio_render::Scene) -> ViewState {
        let lights = scene
            .desc
            .lights
            .iter()
            .zip(&scene.lights)
            .map(|(d, l)| {
                let layer = l.ldt.unwrap_or(0);
                LightState {
                    desc: d.clone(),
                    layer,
                    // The loaded scale: the LDT's own, or the one `lumens` asked for.
                    ldt_candela: l.candela_scale,
                    id: 0,
                }
            })
            .collect();
        ViewState::new(lights)
    }

    /// The lights as the renderer sees them: solo and the master switch folded into `enabled`.
    pub fn render_lights(&self) -> Vec<gonio_render::Light> {
        self.lights
            .iter()
            .enumerate()
            .map(|(i, l)| gonio_render::Light {
                enabled: self.is_lit(i),
                ..gonio_render::Light::from_desc(&l.desc, l.layer, l.ldt_candela)
            })
            .collect()
    }

    /// The contents of the GPU light buffer for the current state.
    pub fn gpu_lights(&self) -> Vec<gonio_render::ResolvedLight> {
        self.render_lights()
            .iter()
            .map(gonio_render::ResolvedLight::from_light)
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

fn apply_light_edit(l: &mut LightDesc, e: LightEdit) -> Result<(), Error> {
    match e {
        LightEdit::Enabled(on) => l.enabled = on,
        LightEdit::Shadows(on) => l.shadows = on,
        LightEdit::Intensity(x) => {
            if !x.is_finite() || x < 0.0 {
                return Err(Error::Edit(format!(
                    "intensity {x} is out of range; expected a factor ≥ 0"
                )));
            }
            l.intensity = x;
        }
        LightEdit::Cct(c) => {
            if let Some(k) = c
                && (!k.is_finite() || !(CCT_MIN_K..=CCT_MAX_K).contains(&k))
            {
                return Err(Error::Edit(format!(
                    "colour temperature {k} K is out of range; expected {CCT_MIN_K}–{CCT_MAX_K} K"
                )));
            }
            l.cct_k = c;
        }
        LightEdit::Position(p) => {
            check_vector(p, "position")?;
            l.position = p;
        }
        LightEdit::Aim(a) => {
            let s = check_direction(a, "aim")?;
            // Keep O as close to what it was as the new S allows.
            let s: [f64; 3] = s.into();
            l.orient = orthogonalise(s, l.orient).unwrap_or_else(|| default_orient(s));
            l.aim = s;
        }
        LightEdit::Orient(o) => {
            let o = check_direction(o, "orient")?;
            l.orient = orthogonalise(l.aim, o.into()).ok_or_else(|| {
                Error::Edit("orient is parallel to aim; φ = 0 would be undefined".into())
            })?;
        }
        // Names are checked against the other lights by `ViewState::apply`.
        LightEdit::Name(n) => l.name = n,
        LightEdit::Candela(c) => {
            if let Some(x) = c
                && (!x.is_finite() || x <= 0.0)
            {
                return Err(Error::Edit(format!(
                    "candela {x} is out of range; expected a value > 0"
                )));
            }
            l.candela = c;
        }
    }
    Ok(())
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    pub(crate) fn light(name: &str, layer: usize) -> LightState {
        LightState {
            desc: LightDesc {
                name: name.into(),
                source: LightSource::Ies("downlight.ies".into()),
                position: [0.0, 2.6, 0.0],
                aim: [0.0, -1.0, 0.0],
                orient: [1.0, 0.0, 0.0],
                intensity: 1.0,
                candela: None,
                lumens: None,
                cct_k: Some(3000.0),
                enabled: true,
                shadows: true,
                location: None,
                member: None,
            },
            layer,
            ldt_candela: 900.0,
            id: 0,
        }
    }

    fn state() -> ViewState {
        ViewState::new(vec![light("a", 0), light("b", 0), light("c", 0)])
    }

    #[test]
    fn edits_change_the_light_and_mark_the_buffer_dirty() {
        let mut s = state();
        assert!(s.take_dirty().lights, "a new state must be uploaded once");
        assert!(!s.take_dirty().lights);
        s.apply(Edit::Light(1, LightEdit::Intensity(0.25))).unwrap();
        assert_eq!(s.lights()[1].desc.intensity, 0.25);
        assert!(s.take_dirty().lights);
        assert!(s.is_modified());
        // The same value again changes nothing.
        s.apply(Edit::Light(1, LightEdit::Intensity(0.25))).unwrap();
        assert!(!s.take_dirty().lights);
        s.mark_saved();
        assert!(!s.is_modified());
    }

    #[test]
    fn invalid_edits_are_refused_and_change_nothing() {
        let mut s = state();
        s.take_dirty();
        let before = s.clone();
        for e in [
            LightEdit::Intensity(-1.0),
            LightEdit::Intensity(f64::NAN),
            LightEdit::Cct(Some(900.0)),
            LightEdit::Cct(Some(30000.0)),
            LightEdit::Aim([0.0, 0.0, 0.0]),
            LightEdit::Position([0.0, f64::INFINITY, 0.0]),
            LightEdit::Orient([0.0, 5.0, 0.0]),
            LightEdit::Candela(Some(0.0)),
        ] {
            assert!(
                s.apply(Edit::Light(0, e.clone())).is_err(),
                "{e:?} must be refused"
            );
        }
        assert!(s.apply(Edit::Light(7, LightEdit::Enabled(false))).is_err());
        assert!(s.apply(Edit::Solo(Some(3))).is_err());
        assert_eq!(s, before);
    }

    #[test]
    fn aiming_keeps_the_frame_orthonormal() {
        let mut s = state();
        // Tilt 45° towards +X: O = +X loses its part along S.
        s.apply(Edit::Light(0, LightEdit::Aim([1.0, -1.0, 0.0])))
            .unwrap();
        let l = &s.lights()[0].desc;
        let h = std::f64::consts::FRAC_1_SQRT_2;
        assert!((DVec3::from(l.aim) - DVec3::new(h, -h, 0.0)).length() < 1e-12);
        assert!((DVec3::from(l.orient) - DVec3::new(h, h, 0.0)).length() < 1e-12);
        // Aim along +X, parallel to nothing left of O: it falls back to the default (+Z).
        s.apply(Edit::Light(1, LightEdit::Aim([2.0, 0.0, 0.0])))
            .unwrap();
        let l = &s.lights()[1].desc;
        assert_eq!(l.aim, [1.0, 0.0, 0.0]);
        assert!(DVec3::from(l.orient).dot(DVec3::X).abs() < 1e-12);
        assert!((DVec3::from(l.orient).length() - 1.0).abs() < 1e-12);
    }

    #[test]
    fn solo_and_master_switch_decide_which_lights_are_lit() {
        let mut s = state();
        s.apply(Edit::Light(2, LightEdit::Enabled(false))).unwrap();
        assert_eq!(
            (0..3).map(|i| s.is_lit(i)).collect::<Vec<_>>(),
            [true, true, false]
        );
        s.apply(Edit::Solo(Some(1))).unwrap();
        assert_eq!(
            (0..3).map(|i| s.is_lit(i)).collect::<Vec<_>>(),
            [false, true, false]
        );
        // Soloing a light that is off shows nothing.
        s.apply(Edit::Solo(Some(2))).unwrap();
        assert_eq!(
            (0..3).map(|i| s.is_lit(i)).collect::<Vec<_>>(),
            [false, false, false]
        );
        s.apply(Edit::AllEnabled(true)).unwrap();
        assert_eq!(s.solo(), None);
        assert_eq!(
            (0..3).map(|i| s.is_lit(i)).collect::<Vec<_>>(),
            [true, true, true]
        );
        s.apply(Edit::AllEnabled(false)).unwrap();
        assert!((0..3).all(|i| !s.is_lit(i)));
    }

    #[test]
    fn layers_are_shared_replaced_or_appended() {
        let mut s = state();
        let other = LightSource::Ldt("painted.exr".into());
        // Three lights share layer 0: a new file for one of them needs a new layer.
        assert_eq!(s.plan_layer(0, &other, 1), LayerPlan::Append(1));
        s.set_source(0, other.clone(), 1, 1.0).unwrap();
        // Now light 1 asks for the same file: reuse.
        assert_eq!(s.plan_layer(1, &other, 2), LayerPlan::Reuse(1));
        // Light 0 alone uses layer 1: another file for it overwrites that layer.
        assert_eq!(
            s.plan_layer(0, &LightSource::Ldt("x.hdr".into()), 2),
            LayerPlan::Replace(1)
        );
        assert_eq!(s.users_of_layer(0), [1, 2]);
        assert_eq!(s.lights()[0].candela_scale(), 1.0);
    }

    fn rec709_y(c: [f32; 3]) -> f64 {
        0.2126 * c[0] as f64 + 0.7152 * c[1] as f64 + 0.0722 * c[2] as f64
    }

    #[test]
    fn a_light_can_stop_casting_shadows_and_the_renderer_sees_it() {
        let mut s = state();
        assert!(s.render_lights().iter().all(|l| l.shadows));
        s.apply(Edit::Light(1, LightEdit::Shadows(false))).unwrap();
        let shadows: Vec<bool> = s.render_lights().iter().map(|l| l.shadows).collect();
        assert_eq!(shadows, [true, false, true]);
    }

    #[test]
    fn edits_reach_the_gpu_light_buffer() {
        let mut s = state();
        let g = s.gpu_lights();
        assert_eq!(g.len(), 3);
        // 900 cd LDT scale at full intensity; white(cct) keeps Y = 1, so the buffer's colour has
        // luminance 900 cd whatever the colour temperature.
        assert!(
            (rec709_y(g[0].colour) - 900.0).abs() < 0.5,
            "{:?}",
            g[0].colour
        );
        assert!(g[0].colour[0] > g[0].colour[2], "3000 K is warm");
        assert_eq!(g.iter().map(|l| l.enabled).collect::<Vec<_>>(), [1, 1, 1]);

        s.apply(Edit::Light(0, LightEdit::Intensity(0.5))).unwrap();
        s.apply(Edit::Light(0, LightEdit::Cct(None))).unwrap();
        s.apply(Edit::Light(1, LightEdit::Position([1.0, 2.0, 3.0])))
            .unwrap();
        s.apply(Edit::Light(1, LightEdit::Candela(Some(2000.0))))
            .unwrap();
        s.apply(Edit::Light(2, LightEdit::Aim([0.0, 0.0, -1.0])))
            .unwrap();
        let g = s.gpu_lights();
        // No CCT: the LDT's own (white) colour, 900 · 0.5 in every channel.
        assert_eq!(g[0].colour, [450.0; 3]);
        assert_eq!(g[1].position, [1.0, 2.0, 3.0]);
        assert!((rec709_y(g[1].colour) - 2000.0).abs() < 1.0);
        // Aimed at −Z with O = +X kept: the side vector O × S = X × (−Z) = +Y.
        assert_eq!(g[2].aim, [0.0, 0.0, -1.0]);
        assert_eq!(g[2].orient, [1.0, 0.0, 0.0]);
        assert_eq!(g[2].side, [0.0, 1.0, 0.0]);

        s.apply(Edit::Solo(Some(1))).unwrap();
        assert_eq!(
            s.gpu_lights().iter().map(|l| l.enabled).collect::<Vec<_>>(),
            [0, 1, 0]
        );
        s.apply(Edit::Solo(None)).unwrap();
        s.apply(Edit::Light(2, LightEdit::Enabled(false))).unwrap();
        assert_eq!(
            s.gpu_lights().iter().map(|l| l.enabled).collect::<Vec<_>>(),
            [1, 1, 0]
        );
        // A dimmed-to-zero light is off on the GPU too.
        s.apply(Edit::Light(0, LightEdit::Intensity(0.0))).unwrap();
        assert_eq!(s.gpu_lights()[0].enabled, 0);
        // The layer follows a source swap.
        s.set_source(1, LightSource::Ldt("x.exr".into()), 1, 50.0)
            .unwrap();
        assert_eq!(s.gpu_lights()[1].layer, 1);
    }

    #[test]
    fn a_loaded_scene_becomes_the_state_and_back_into_the_same_lights() {
        let text = "[camera]\nposition = [0, 1, 4]\nlook_at = [0, 1, 0]\n\
                    [[light]]\nname = \"a\"\nldt = \"a.hdr\"\nposition = [0, 2, 0]\naim = [0, -2, 0]\ncct_k = 2700\n\
                    [[light]]\nldt = \"a.hdr\"\nposition = [1, 2, 0]\naim = [1, 0, 0]\ncandela = 50\nenabled = false\n";
        let ldt = gonio_ldt::Ldt::new(
            16,
            vec![[1.0; 3]; 256],
            gonio_ldt::Metadata {
                candela_scale: 700.0,
                ..Default::default()
            },
        )
        .unwrap();
        let mut assets = gonio_render::MemoryAssets::new();
        assets.insert("a.hdr", ldt.encode(gonio_ldt::Format::Hdr).unwrap());
        let scene = gonio_render::Scene::load(text, "s.toml", &assets).unwrap();
        let s = ViewState::from_scene(&scene);
        assert_eq!(s.lights()[1].desc.name, "light-2");
        assert_eq!(s.lights()[0].desc.aim, [0.0, -1.0, 0.0]);
        assert_eq!(s.lights()[0].desc.source, LightSource::Ldt("a.hdr".into()));
        assert_eq!(
            (s.lights()[0].candela_scale(), s.lights()[1].candela_scale()),
            (700.0, 50.0)
        );
        assert_eq!(s.render_lights(), scene.lights);
    }

    #[test]
    fn added_and_copied_lights_get_new_ids_and_free_names_and_renames_are_checked() {
        let mut s = state();
        assert_eq!(
            s.lights().iter().map(|l| l.id).collect::<Vec<_>>(),
            [0, 1, 2]
        );
        let k = s.add(light("a", 0)).unwrap();
        assert_eq!(
            (k, s.lights()[k].id, s.lights()[k].desc.name.as_str()),
            (3, 3, "a-2")
        );
        let ids = s.copy(&[0, 3]).unwrap();
        assert_eq!(ids, [4, 5]);
        let names: Vec<&str> = s.lights().iter().map(|l| l.desc.name.as_str()).collect();
        assert_eq!(names, ["a", "b", "c", "a-2", "a-3", "a-2-2"]);
        assert!(s.take_dirty().list);
        // Renames: to a free name, not to another light's, not to nothing.
        s.apply(Edit::Light(1, LightEdit::Name(" sofa ".into())))
            .unwrap();
        assert_eq!(s.lights()[1].desc.name, "sofa");
        assert!(
            s.apply(Edit::Light(1, LightEdit::Name("c".into())))
                .is_err()
        );
        assert!(
            s.apply(Edit::Light(1, LightEdit::Name("  ".into())))
                .is_err()
        );
        // Deleting keeps solo on its light, or ends it with it.
        s.apply(Edit::Solo(Some(2))).unwrap();
        s.remove(&[0]).unwrap();
        assert_eq!(s.solo(), Some(1), "c moved up");
        s.remove(&[1]).unwrap();
        assert_eq!(s.solo(), None);
        assert!(s.remove(&[9]).is_err());
    }
}
