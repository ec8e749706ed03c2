//! Writing edited lights back into the scene file (Ctrl+S) without disturbing the rest of it.
//!
//! The scene text is edited in place with `toml_edit`: only the keys of lights whose values
//! changed since the last save are rewritten, each keeping its comments and spacing, and nothing
//! else in the file is touched, so a user's comments, key order and number formatting survive.
//! Saving with nothing changed gives the file back byte for byte. A key that is new to a light
//! (e.g. `cct_k` set in the viewer) is appended to that light's table; a key that goes back to
//! its default meaning (`cct_k` cleared) is removed.
//!
//! The text is re-read from disk just before saving and the changes are applied to that text, so
//! edits made meanwhile in a text editor are kept, as long as the lights are still the same ones
//! (same count and names); otherwise saving stops with an error instead of guessing.

use toml_edit::{Array, DocumentMut, Item, Table, Value};

use crate::error::Error;
use gonio_render::LightDesc;

use crate::state::LightState;

/// Values are written rounded to this many decimals (micrometres for positions): enough for any
/// luminaire, and it keeps `0.30000000000000004` out of a file people read.
const DECIMALS: i32 = 6;

fn round(x: f64) -> f64 {
    let k = 10f64.powi(DECIMALS);
    let r = (x * k).round() / k;
    if r == 0.0 { 0.0 } else { r }
}

fn float(x: f64) -> Value {
    Value::from(round(x))
}

fn vector(v: [f64; 3]) -> Value {
    let mut a = Array::new();
    for c in v {
        a.push(round(c));
    }
    Value::Array(a)
}

/// Sets `key` in `table` to `value`, keeping the old value's surrounding whitespace and comment.
fn set(table: &mut Table, key: &str, mut value: Value) {
    if let Some(Item::Value(old)) = table.get(key) {
        *value.decor_mut() = old.decor().clone();
    }
    table.insert(key, Item::Value(value));
}

/// Applies the differences between `saved` and `current` (the same lights, in file order) to the
/// scene `text` (named `file` in errors) and returns the new text.
pub fn write_lights(
    text: &str,
    file: &str,
    saved: &[LightState],
    current: &[LightState],
) -> Result<String, Error> {
    let mut doc: DocumentMut = text
        .parse()
        .map_err(|e: toml_edit::TomlError| Error::Save {
            file: file.to_string(),
            message: format!("the scene file is no longer valid TOML: {}", e.message()),
            source: Some(Box::new(e)),
        })?;
    let changed = |m: &str| Error::Save {
        file: file.to_string(),
        message: format!(
            "{m}; save refused so no edit is lost (reload the scene, or undo the change in the editor)"
        ),
        source: None,
    };
    if saved.len() != current.len() {
        return Err(changed("the number of lights changed"));
    }
    if current.is_empty() {
        return Ok(text.to_string());
    }
    let lights = doc
        .get_mut("light")
        .and_then(Item::as_array_of_tables_mut)
        .ok_or_else(|| changed("the file has no [[light]] tables any more"))?;
    if lights.len() != current.len() {
        return Err(changed(&format!(
            "the file now has {} [[light]] tables, the viewer {}",
            lights.len(),
            current.len()
        )));
    }
    for (i, (table, (old, new))) in lights.iter_mut().zip(saved.iter().zip(current)).enumerate() {
        let name = match table.get("name").and_then(Item::as_str) {
            Some(n) => n.to_string(),
            None => format!("light-{}", i + 1),
        };
        if name != new.desc.name {
            return Err(changed(&format!(
                "light {} is now called \"{name}\", not \"{}\"",
                i + 1,
                new.desc.name
            )));
        }
        write_light(table, &old.desc, &new.desc);
    }
    Ok(doc.to_string())
}

fn write_light(t: &mut Table, old: &LightDesc, new: &LightDesc) {
    if new.source != old.source {
        // One source key per light: drop the others (`photometry` is read like `ies`).
        for other in ["ldt", "ies", "photometry"] {
            if other != new.source.key() {
                t.remove(other);
            }
        }
        set(t, new.source.key(), Value::from(new.source.path()));
    }
    if new.position != old.position {
        set(t, "position", vector(new.position));
    }
    if new.aim != old.aim {
        set(t, "aim", vector(new.aim));
    }
    // O depends on S (it is re-orthogonalised when S turns), so write it whenever either moved.
    if new.orient != old.orient || new.aim != old.aim {
        set(t, "orient", vector(new.orient));
    }
    if new.intensity != old.intensity {
        set(t, "intensity", float(new.intensity));
    }
    if new.candela != old.candela {
        match new.candela {
            Some(c) => set(t, "candela", float(c)),
            None => {
                t.remove("candela");
            }
        }
    }
    if new.cct_k != old.cct_k {
        match new.cct_k {
            // Whole kelvins are written as integers, the way people write them.
            Some(k) if k.fract() == 0.0 => set(t, "cct_k", Value::from(k as i64)),
            Some(k) => set(t, "cct_k", float(k)),
            None => {
                t.remove("cct_k");
            }
        }
    }
    if new.enabled != old.enabled {
        set(t, "enabled", Value::from(new.enabled));
    }
    if new.shadows != old.shadows {
        set(t, "shadows", Value::from(new.shadows));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::state::tests::light;
    use gonio_render::LightSource;

    const SCENE: &str = r#"# My living room.
[camera]
position = [0.0, 1.7, 2.4]   # eye height
look_at = [0.2, 0.8, -1.2]

[[model]]
path = "room.obj"

[[light]]
name = "a"
ies = "downlight.ies"
position = [0.0, 2.6, 0.0]   # on the ceiling
aim = [0.0, -1.0, 0.0]
intensity = 1.0 # full
cct_k = 3000
enabled = true

# The second one.
[[light]]
name = "b"
ies = "downlight.ies"
aim = [0, -1, 0]
position = [0.0, 2.6, 0.0]
"#;

    fn lights() -> Vec<LightState> {
        let mut b = light("b", 0);
        b.desc.cct_k = None;
        vec![light("a", 0), b]
    }

    #[test]
    fn saving_without_changes_returns_the_file_unchanged() {
        let l = lights();
        assert_eq!(write_lights(SCENE, "s.toml", &l, &l).unwrap(), SCENE);
    }

    #[test]
    fn changed_keys_are_rewritten_in_place_keeping_comments_and_order() {
        let old = lights();
        let mut new = old.clone();
        new[0].desc.position = [0.5, 2.6, 0.1 + 0.2];
        new[0].desc.intensity = 0.25;
        new[0].desc.enabled = false;
        let out = write_lights(SCENE, "s.toml", &old, &new).unwrap();
        let want = SCENE
            .replace(
                "position = [0.0, 2.6, 0.0]   # on the ceiling",
                "position = [0.5, 2.6, 0.3]   # on the ceiling",
            )
            .replace("intensity = 1.0 # full", "intensity = 0.25 # full")
            .replace(
                "cct_k = 3000\nenabled = true",
                "cct_k = 3000\nenabled = false",
            );
        assert_eq!(out, want);
    }

    #[test]
    fn new_keys_are_appended_and_cleared_ones_removed() {
        let old = lights();
        let mut new = old.clone();
        new[0].desc.cct_k = None;
        new[1].desc.cct_k = Some(2700.0);
        new[1].desc.source = LightSource::Ldt("painted.exr".into());
        let out = write_lights(SCENE, "s.toml", &old, &new).unwrap();
        assert!(!out.contains("cct_k = 3000"), "{out}");
        let b = out.split("# The second one.").nth(1).unwrap();
        assert!(!b.contains("ies ="), "{b}");
        assert!(b.contains("ldt = \"painted.exr\""), "{b}");
        assert!(b.contains("cct_k = 2700\n"), "{b}");
        // Unchanged keys of b keep their own spelling.
        assert!(b.contains("aim = [0, -1, 0]"), "{b}");
        // The result is still a valid scene the toml parser reads back with the new values.
        let doc: DocumentMut = out.parse().unwrap();
        assert_eq!(doc["light"][1]["cct_k"].as_integer(), Some(2700));
        assert!(doc["light"][0].get("cct_k").is_none());
    }

    #[test]
    // The literal is the point: 1/√2 written with six decimals.
    #[allow(clippy::approx_constant)]
    fn aiming_rewrites_aim_and_orient() {
        let old = lights();
        let mut new = old.clone();
        let h = std::f64::consts::FRAC_1_SQRT_2;
        new[1].desc.aim = [h, -h, 0.0];
        new[1].desc.orient = [h, h, 0.0];
        let out = write_lights(SCENE, "s.toml", &old, &new).unwrap();
        let doc: DocumentMut = out.parse().unwrap();
        let aim: Vec<f64> = doc["light"][1]["aim"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_float().unwrap())
            .collect();
        assert_eq!(aim, [0.707107, -0.707107, 0.0]);
        assert!(doc["light"][1].get("orient").is_some());
        assert!(
            doc["light"][0].get("orient").is_none(),
            "light a did not change"
        );
    }

    #[test]
    fn a_file_whose_lights_changed_meanwhile_is_not_overwritten() {
        let old = lights();
        let mut new = old.clone();
        new[0].desc.intensity = 0.5;
        let renamed = SCENE.replace("name = \"b\"", "name = \"z\"");
        let err = write_lights(&renamed, "s.toml", &old, &new)
            .unwrap_err()
            .to_string();
        assert!(err.contains("s.toml") && err.contains("\"z\""), "{err}");
        let fewer = SCENE.split("# The second one.").next().unwrap();
        assert!(write_lights(fewer, "s.toml", &old, &new).is_err());
        assert!(
            write_lights("[[light]\n", "s.toml", &old, &new)
                .unwrap_err()
                .to_string()
                .contains("TOML")
        );
    }

    #[test]
    fn unnamed_lights_match_by_their_default_name() {
        let text = "[camera]\nposition = [0, 1, 4]\nlook_at = [0, 1, 0]\n[[light]]\nies = \"x.ies\"\nposition = [0, 2, 0]\naim = [0, -1, 0]\n";
        let old = vec![light("light-1", 0)];
        let mut new = old.clone();
        new[0].desc.enabled = false;
        let out = write_lights(text, "s.toml", &old, &new).unwrap();
        assert!(out.ends_with("enabled = false\n"), "{out}");
        // A light that stops casting shadows gets the key; the scene parser reads it back.
        new[0].desc.shadows = false;
        let out = write_lights(text, "s.toml", &old, &new).unwrap();
        assert!(out.ends_with("shadows = false\n"), "{out}");
        let desc = gonio_render::parse_scene(&out, "s.toml").unwrap();
        assert!(!desc.lights[0].shadows && !desc.lights[0].enabled);
    }
}
