//! One light edit checked and applied: finite positions, unit directions, O kept orthogonal to
//! S, intensities and colour temperatures in range (the rules the scene file obeys).

use glam::DVec3;
use gonio_render::{CCT_MAX_K, CCT_MIN_K, LightDesc, default_orient, orthogonalise};

use super::LightEdit;
use crate::error::Error;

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

pub(super) fn apply_light_edit(l: &mut LightDesc, e: LightEdit) -> Result<(), Error> {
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
