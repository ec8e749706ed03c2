//! An `[[array]]` edited as one: its arrangement (rows, columns, count, rectangle, height …)
//! re-expanded into members, its light keys set on every member, its distribution swapped for
//! all of them, and one member detached into a light of its own (the array keeping a hole, its
//! `exclude`).
//!
//! The members stay in the light list, where the renderer, the grids and the interreflections
//! take them as any light; the array's own description ([`ArrayState`]) says how they stand and
//! is what Ctrl+S writes into the `[[array]]` table. Each array's members stay together and in
//! order; a detached member joins the lights of their own at the end of the `[[light]]` tables
//! (where a reload puts it).

use std::sync::Arc;

use gonio_render::scene::{ArrayDesc, ArrayKind, ArrayMember, Height, placed_members};
use gonio_render::{LightSource, MAX_LIGHTS, Mesh};

use super::light_edit::apply_light_edit;
use super::{Dirty, LightEdit, LightState, ViewState};
use crate::error::Error;

/// One array as the user has it: its description as the scene file would say it now, and
/// where its members' distribution is on the GPU (every member shares it).
#[derive(Debug, Clone, PartialEq)]
pub struct ArrayState {
    /// The `[[array]]` as it would be written now (its `light` is what every member is).
    pub desc: ArrayDesc,
    /// The texture-array layer of the members' distribution.
    pub layer: usize,
    /// The candela of an LDT value of 1.0 the members were loaded with (the file's, or the
    /// scale `lumens` asked for).
    pub ldt_candela: f64,
    /// The members' luminous opening: their file's, or a point with `size = "point"`.
    pub opening: gonio_render::Opening,
}

/// A change to one array.
#[derive(Debug, Clone, PartialEq)]
pub enum ArrayEdit {
    /// Stand the members so (the same kind, other counts, rectangle, ends, height …).
    Arrange(ArrayKind),
    /// A light key set on the array and every member (not the position, not the name).
    Light(LightEdit),
    /// Member `index` (from 0) becomes a light of its own; the array leaves a hole there.
    Detach(usize),
}

/// Everything undo and redo bring back: the lights and the arrays they came from.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Snapshot {
    /// The light list, members included.
    pub lights: Vec<LightState>,
    /// The arrays.
    pub arrays: Vec<ArrayState>,
}

/// The scene's triangles, for lifting a `height = "ceiling"` array's re-expanded members (shared,
/// and compared by identity: the state's equality is about the lights).
#[derive(Clone, Default)]
pub(super) struct Ceilings(pub(super) Option<Arc<Mesh>>);

impl std::fmt::Debug for Ceilings {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(if self.0.is_some() {
            "Ceilings(mesh)"
        } else {
            "Ceilings(none)"
        })
    }
}

impl PartialEq for Ceilings {
    fn eq(&self, other: &Self) -> bool {
        match (&self.0, &other.0) {
            (Some(a), Some(b)) => Arc::ptr_eq(a, b),
            (None, None) => true,
            _ => false,
        }
    }
}

/// The file name used in the errors of lifting members (the viewer's scene is the user's file;
/// the message names the array and the member).
const FILE: &str = "the scene";

impl ViewState {
    /// The arrays as edited.
    pub fn arrays(&self) -> &[ArrayState] {
        &self.arrays
    }

    /// The arrays as last loaded or saved.
    pub fn saved_arrays(&self) -> &[ArrayState] {
        &self.saved_arrays
    }

    /// The lights and arrays now, for the history.
    pub fn snapshot(&self) -> Snapshot {
        Snapshot {
            lights: self.lights.clone(),
            arrays: self.arrays.clone(),
        }
    }

    /// Gives array-holding scenes the triangles a `height = "ceiling"` array is lifted onto.
    pub fn set_mesh(&mut self, mesh: Arc<Mesh>) {
        self.ceilings = Ceilings(Some(mesh));
    }

    /// The indices in the light list of array `a`'s members, in order.
    pub fn members_of(&self, a: usize) -> Vec<usize> {
        (0..self.lights.len())
            .filter(|&i| self.lights[i].desc.member.is_some_and(|m| m.array == a))
            .collect()
    }

    /// Where a detached member goes, as a reload puts it: after the last light that is no
    /// member.
    pub(super) fn end_of_tables(&self) -> usize {
        self.lights
            .iter()
            .rposition(|l| l.desc.member.is_none())
            .map_or(0, |k| k + 1)
    }

    fn array_at(&self, a: usize) -> Result<&ArrayState, Error> {
        let n = self.arrays.len();
        self.arrays
            .get(a)
            .ok_or_else(|| Error::Edit(format!("there is no array {a}; the scene has {n}")))
    }

    /// Validates and applies an edit of array `a`.
    pub(super) fn apply_array(&mut self, a: usize, e: ArrayEdit) -> Result<(), Error> {
        self.array_at(a)?;
        match e {
            ArrayEdit::Arrange(kind) => self.arrange(a, kind),
            ArrayEdit::Light(le) => self.array_light_edit(a, le),
            ArrayEdit::Detach(index) => self.detach(a, index),
        }
    }

    fn array_light_edit(&mut self, a: usize, le: LightEdit) -> Result<(), Error> {
        if matches!(le, LightEdit::Position(_) | LightEdit::Name(_)) {
            return Err(Error::Edit(format!(
                "array `{}`: its members stand and are named as the array says; detach a member \
                 to move or rename it alone",
                self.arrays[a].desc.name
            )));
        }
        let mut template = self.arrays[a].desc.light.clone();
        apply_light_edit(&mut template, le.clone())?;
        if template == self.arrays[a].desc.light {
            return Ok(());
        }
        self.arrays[a].desc.light = template;
        for i in self.members_of(a) {
            apply_light_edit(&mut self.lights[i].desc, le.clone())?;
        }
        self.dirty.lights = true;
        Ok(())
    }

    /// Array `a`'s members now stand as `kind` says (the same kind as before).
    fn arrange(&mut self, a: usize, kind: ArrayKind) -> Result<(), Error> {
        let old = &self.arrays[a].desc;
        if std::mem::discriminant(&old.kind) != std::mem::discriminant(&kind) {
            return Err(Error::Edit(format!(
                "array `{}` keeps its kind (field, line or circle)",
                old.name
            )));
        }
        check_kind(&kind)?;
        if kind == old.kind {
            return Ok(());
        }
        let mut desc = old.clone();
        desc.kind = kind;
        let len = desc.len();
        desc.exclude.retain(|&k| k < len);
        if desc.exclude.len() >= len {
            desc.exclude.clear();
        }
        let members = self.members_of(a);
        let others = self.lights.len() - members.len();
        let count = len - desc.exclude.len();
        if others + count > MAX_LIGHTS {
            return Err(Error::Edit(format!(
                "{count} members would make {} lights, more than the {MAX_LIGHTS} a scene may hold",
                others + count
            )));
        }
        let lifted = match (&self.ceilings.0, desc.height()) {
            (Some(mesh), _) => placed_members(&desc, a, mesh, FILE),
            (None, Some(Height::Ceiling { .. })) => {
                return Err(Error::Edit(
                    "this view has no triangles to lift the members onto the ceiling".into(),
                ));
            }
            (None, _) => Ok(desc.members(a)),
        }
        .map_err(|e| Error::Edit(e.to_string()))?;
        // A member that stays keeps its id (the selection and the history follow it).
        let ids: Vec<(usize, u64)> = members
            .iter()
            .filter_map(|&i| {
                let l = &self.lights[i];
                l.desc.member.map(|m| (m.index, l.id))
            })
            .collect();
        let (layer, ldt_candela, opening) = (
            self.arrays[a].layer,
            self.arrays[a].ldt_candela,
            self.arrays[a].opening,
        );
        let fresh: Vec<LightState> = lifted
            .into_iter()
            .map(|d| {
                let index = d.member.map_or(usize::MAX, |m| m.index);
                let id = match ids.iter().find(|(k, _)| *k == index) {
                    Some(&(_, id)) => id,
                    None => {
                        self.next_id += 1;
                        self.next_id - 1
                    }
                };
                LightState {
                    desc: d,
                    layer,
                    ldt_candela,
                    opening,
                    id,
                }
            })
            .collect();
        let at = members.first().copied().unwrap_or(self.lights.len());
        self.lights
            .retain(|l| l.desc.member.is_none_or(|m| m.array != a));
        let at = at.min(self.lights.len());
        self.lights.splice(at..at, fresh);
        self.arrays[a].desc = desc;
        self.fix_solo();
        self.dirty = Dirty {
            lights: true,
            list: true,
        };
        Ok(())
    }

    /// Member `index` of array `a` becomes a light of its own, named and standing as it was, at
    /// the end of the lights that are no members; the array excludes it.
    fn detach(&mut self, a: usize, index: usize) -> Result<(), Error> {
        let want = ArrayMember { array: a, index };
        let name = &self.arrays[a].desc.name;
        let Some(i) = self.lights.iter().position(|l| l.desc.member == Some(want)) else {
            return Err(Error::Edit(format!(
                "array `{name}` has no member {}",
                index + 1
            )));
        };
        if self.members_of(a).len() == 1 {
            return Err(Error::Edit(format!(
                "`{}` is the last member of array `{name}`; an array keeps one",
                self.lights[i].desc.name
            )));
        }
        let solo = self.solo.map(|s| self.lights[s].id);
        let mut light = self.lights.remove(i);
        light.desc.member = None;
        let at = self.end_of_tables();
        self.lights.insert(at, light);
        let ex = &mut self.arrays[a].desc.exclude;
        ex.push(index);
        ex.sort_unstable();
        self.solo = solo.and_then(|id| self.index_of(id));
        self.dirty = Dirty {
            lights: true,
            list: true,
        };
        Ok(())
    }

    /// Deleting members leaves holes in their arrays (refused when an array would have none
    /// left); returns the error, or nothing when `indices` may go.
    pub(super) fn exclude_deleted(&mut self, indices: &[usize]) -> Result<(), Error> {
        let mut arrays = self.arrays.clone();
        for &i in indices {
            if let Some(m) = self.lights[i].desc.member {
                arrays[m.array].desc.exclude.push(m.index);
            }
        }
        for (a, s) in arrays.iter_mut().enumerate() {
            s.desc.exclude.sort_unstable();
            s.desc.exclude.dedup();
            if s.desc.exclude.len() >= s.desc.len() && !self.members_of(a).is_empty() {
                return Err(Error::Edit(format!(
                    "array `{}` would have no member left; an array keeps one",
                    s.desc.name
                )));
            }
        }
        self.arrays = arrays;
        Ok(())
    }

    /// Points every member of array `a` at another distribution already uploaded in `layer`
    /// (its own candela scale `ldt_candela`), the array's `photometry` with them.
    pub fn set_array_source(
        &mut self,
        a: usize,
        source: LightSource,
        layer: usize,
        ldt_candela: f64,
    ) -> Result<(), Error> {
        self.array_at(a)?;
        let opening = self.opening_of(layer, self.arrays[a].desc.light.size);
        let s = &mut self.arrays[a];
        s.desc.light.source = source.clone();
        (s.layer, s.ldt_candela, s.opening) = (layer, ldt_candela, opening);
        for i in self.members_of(a) {
            let l = &mut self.lights[i];
            l.desc.source = source.clone();
            (l.layer, l.ldt_candela, l.opening) = (layer, ldt_candela, opening);
        }
        self.dirty.lights = true;
        Ok(())
    }

    fn fix_solo(&mut self) {
        if self.solo.is_some_and(|s| s >= self.lights.len()) {
            self.solo = None;
        }
    }
}

/// The rules the scene parser gives an arrangement: counts 1 to [`MAX_LIGHTS`], a rectangle
/// with area, a radius > 0, a line's ends apart when it has more than one member, finite
/// numbers.
fn check_kind(kind: &ArrayKind) -> Result<(), Error> {
    let count = |n: usize, what: &str| {
        if (1..=MAX_LIGHTS).contains(&n) {
            Ok(())
        } else {
            Err(Error::Edit(format!(
                "{what} {n} is out of range; expected 1..={MAX_LIGHTS}"
            )))
        }
    };
    let finite = |v: &[f64]| {
        if v.iter().all(|x| x.is_finite()) {
            Ok(())
        } else {
            Err(Error::Edit(format!("{v:?} is not finite")))
        }
    };
    let height = |h: &Height| match h {
        Height::At(y) => finite(&[*y]),
        Height::Ceiling { .. } => Ok(()),
    };
    match kind {
        ArrayKind::Field(f) => {
            count(f.rows, "rows")?;
            count(f.columns, "columns")?;
            finite(&f.min)?;
            finite(&f.max)?;
            height(&f.height)?;
            if let Some(why) = f.empty_rectangle() {
                return Err(Error::Edit(why));
            }
        }
        ArrayKind::Line { from, to, count: n } => {
            count(*n, "count")?;
            finite(from)?;
            finite(to)?;
            if *n > 1 && from == to {
                return Err(Error::Edit(
                    "from and to are the same point: the members would stand in one place".into(),
                ));
            }
        }
        ArrayKind::Circle(c) => {
            count(c.count, "count")?;
            finite(&c.centre)?;
            height(&c.height)?;
            if !c.radius.is_finite() || c.radius <= 0.0 {
                return Err(Error::Edit(format!(
                    "radius {} is out of range; expected metres > 0",
                    c.radius
                )));
            }
        }
    }
    Ok(())
}
