//! The scene file's text to a validated [`SceneDesc`]: the raw serde tables with their spans,
//! then every value checked and converted, errors naming file, line, column and key.

use serde::Deserialize;
use toml::Spanned;

use super::keys::{Ctx, LightKeys, scene_error};
use super::*;
use crate::camera::Camera;
use crate::error::{Error, Location};

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawScene {
    camera: RawCamera,
    render: Option<RawRender>,
    #[serde(default)]
    model: Vec<RawModel>,
    #[serde(default)]
    light: Vec<RawLight>,
    #[serde(default)]
    array: Vec<super::array::RawArray>,
    #[serde(rename = "grid")] // [[grid]] calculation surfaces: read and checked by gonio-calc
    _grid: Option<serde::de::IgnoredAny>,
    #[serde(rename = "observer")] // [[observer]] eyes for the glare rating: see `observer.rs`
    _observer: Option<serde::de::IgnoredAny>,
    indirect: Option<RawIndirect>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawIndirect {
    patch_size: Option<Spanned<f64>>,
    max_patches: Option<Spanned<i64>>,
    rays_per_patch: Option<Spanned<i64>>,
    gather_rays: Option<Spanned<i64>>,
    max_lights: Option<Spanned<i64>>,
    smoothing: Option<Spanned<i64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCamera {
    position: Spanned<[f64; 3]>,
    look_at: Spanned<[f64; 3]>,
    up: Option<Spanned<[f64; 3]>>,
    fov_y_deg: Option<Spanned<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRender {
    width: Option<Spanned<i64>>,
    height: Option<Spanned<i64>>,
    exposure_ev: Option<Spanned<toml::Value>>,
    ambient_cd_m2: Option<Spanned<f64>>,
    shading: Option<Spanned<String>>,
    tone_curve: Option<Spanned<String>>,
    ldt_size: Option<Spanned<i64>>,
    shadows: Option<bool>,
    shadow_map_size: Option<Spanned<i64>>,
    shadow_budget_mb: Option<Spanned<i64>>,
    cull_lux: Option<Spanned<f64>>,
    /// Folded into `tolerance`: refused with a message naming it.
    cull_relative: Option<Spanned<toml::Value>>,
    tolerance: Option<Spanned<f64>>,
    indirect: Option<bool>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawModel {
    path: Spanned<String>,
    transform: Option<RawTransform>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawTransform {
    translate: Option<Spanned<[f64; 3]>>,
    rotate_y_deg: Option<Spanned<f64>>,
    scale: Option<Spanned<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawLight {
    name: Option<Spanned<String>>,
    ldt: Option<Spanned<String>>,
    ies: Option<Spanned<String>>,
    photometry: Option<Spanned<String>>,
    position: Spanned<[f64; 3]>,
    aim: Spanned<[f64; 3]>,
    orient: Option<Spanned<[f64; 3]>>,
    intensity: Option<Spanned<f64>>,
    candela: Option<Spanned<f64>>,
    lumens: Option<Spanned<f64>>,
    cct_k: Option<Spanned<f64>>,
    enabled: Option<bool>,
    shadows: Option<bool>,
    group: Option<Spanned<String>>,
    size: Option<Spanned<String>>,
}

/// Checks values and builds errors that point into the scene text.
/// Parses and validates a scene file. `file` is only used in error messages.
pub fn parse_scene(text: &str, file: &str) -> Result<SceneDesc, Error> {
    let cx = Ctx::new(file, text, scene_error);
    let raw: RawScene = toml::from_str(text).map_err(|e| {
        let offset = e.span().map_or(0, |s| s.start);
        let message = e.message().trim().to_string();
        cx.err(offset, cx.toml_key(offset, &message), message)
    })?;

    let camera = {
        let c = &raw.camera;
        let position = cx.finite(&c.position, "camera.position")?;
        let look_at = cx.finite(&c.look_at, "camera.look_at")?;
        let up = match &c.up {
            Some(u) => cx.direction(u, "camera.up")?,
            None => [0.0, 1.0, 0.0],
        };
        let fov_y_deg = match &c.fov_y_deg {
            Some(f) => cx.number(
                f,
                "camera.fov_y_deg",
                |x| x > 0.0 && x < 180.0,
                "0 < degrees < 180",
            )?,
            None => 60.0,
        };
        let f = glam::DVec3::from(look_at) - glam::DVec3::from(position);
        if f.length() < 1e-9 {
            return Err(cx.err(
                c.look_at.span().start,
                "camera.look_at",
                "the camera looks at its own position",
            ));
        }
        if f.normalize().cross(glam::DVec3::from(up)).length() < 1e-6 {
            let at =
                c.up.as_ref()
                    .map_or(c.look_at.span().start, |u| u.span().start);
            return Err(cx.err(
                at,
                "camera.up",
                "up is parallel to the view direction; the roll is undefined",
            ));
        }
        Camera {
            position,
            look_at,
            up,
            fov_y: fov_y_deg.to_radians(),
        }
    };

    let mut render = RenderSettings::default();
    if let Some(r) = &raw.render {
        if let Some(w) = &r.width {
            render.width = cx.integer(w, "render.width", 1, MAX_IMAGE_SIDE as i64)?;
        }
        if let Some(h) = &r.height {
            render.height = cx.integer(h, "render.height", 1, MAX_IMAGE_SIDE as i64)?;
        }
        if let Some(e) = &r.exposure_ev {
            render.exposure = match e.get_ref() {
                toml::Value::String(s) if s == "auto" => Exposure::Auto,
                toml::Value::Float(x) if x.is_finite() => Exposure::Ev100(*x),
                toml::Value::Integer(x) => Exposure::Ev100(*x as f64),
                other => {
                    return Err(cx.err(
                        e.span().start,
                        "render.exposure_ev",
                        format!("{other} is not valid; expected \"auto\" or a number (EV100)"),
                    ));
                }
            };
        }
        if let Some(a) = &r.ambient_cd_m2 {
            render.ambient_cd_m2 =
                cx.number(a, "render.ambient_cd_m2", |x| x >= 0.0, "a luminance ≥ 0")?;
        }
        if let Some(s) = &r.shading {
            render.shading = Shading::from_name(s.get_ref()).ok_or_else(|| {
                cx.err(
                    s.span().start,
                    "render.shading",
                    format!("\"{}\" is not a shading mode; expected \"physical\", \"paper\" or \"point\"", s.get_ref()),
                )
            })?;
        }
        if let Some(s) = &r.tone_curve {
            render.tone_curve = ToneCurve::from_name(s.get_ref()).ok_or_else(|| {
                cx.err(
                    s.span().start,
                    "render.tone_curve",
                    format!(
                        "\"{}\" is not a tone curve; expected \"aces\" or \"agx\"",
                        s.get_ref()
                    ),
                )
            })?;
        }
        if let Some(n) = &r.ldt_size {
            render.ldt_size = cx.integer(n, "render.ldt_size", 2, 8192)?;
        }
        if let Some(on) = r.shadows {
            render.shadows = on;
        }
        if let Some(n) = &r.shadow_map_size {
            render.shadow_map_size = cx.integer(n, "render.shadow_map_size", 16, 8192)?;
        }
        if let Some(n) = &r.shadow_budget_mb {
            render.shadow_budget_mb = cx.integer(n, "render.shadow_budget_mb", 1, 65536)?;
        }
        if let Some(e) = &r.cull_lux {
            render.cull_lux = cx.number(
                e,
                "render.cull_lux",
                |x| (0.0..=1e6).contains(&x),
                "an illuminance in lux, 0..=1000000 (0 = every light everywhere)",
            )?;
        }
        if let Some(old) = &r.cull_relative {
            return Err(cx.err(
                old.span().start,
                "render.cull_relative",
                "is now `tolerance` (a fraction of each pixel's illuminance, 0 ≤ f < 0.5; \
                 the light tree merges far lights rather than skipping them)",
            ));
        }
        if let Some(f) = &r.tolerance {
            render.tolerance = cx.number(
                f,
                "render.tolerance",
                |x| (0.0..0.5).contains(&x),
                "a fraction of each pixel's illuminance, 0 ≤ f < 0.5 (0 = exact to cull_lux)",
            )?;
        }
        if let Some(on) = r.indirect {
            render.indirect = on;
        }
    }

    let mut indirect = IndirectDesc::default();
    if let Some(i) = &raw.indirect {
        if let Some(p) = &i.patch_size {
            indirect.patch_size = Some(cx.number(
                p,
                "indirect.patch_size",
                |x| (1e-3..=1e3).contains(&x),
                "metres, 0.001..=1000",
            )?);
        }
        if let Some(n) = &i.max_patches {
            indirect.max_patches =
                Some(cx.integer(n, "indirect.max_patches", 1, 10_000_000)? as usize);
        }
        if let Some(n) = &i.rays_per_patch {
            indirect.rays_per_patch = Some(cx.integer(n, "indirect.rays_per_patch", 1, 65_536)?);
        }
        if let Some(n) = &i.max_lights {
            indirect.max_lights =
                Some(cx.integer(n, "indirect.max_lights", 1, 1_000_000)? as usize);
        }
        if let Some(n) = &i.smoothing {
            indirect.smoothing = Some(cx.integer(n, "indirect.smoothing", 0, 64)? as usize);
        }
        if let Some(n) = &i.gather_rays {
            indirect.gather_rays = Some(cx.integer(n, "indirect.gather_rays", 1, 65_536)?);
        }
    }

    let mut models = Vec::new();
    for (i, m) in raw.model.iter().enumerate() {
        let key = |k: &str| format!("model[{i}].{k}");
        let mut transform = Transform::default();
        if let Some(t) = &m.transform {
            if let Some(v) = &t.translate {
                transform.translate = cx.finite(v, &key("transform.translate"))?;
            }
            if let Some(r) = &t.rotate_y_deg {
                transform.rotate_y = cx
                    .number(r, &key("transform.rotate_y_deg"), |_| true, "degrees")?
                    .to_radians();
            }
            if let Some(s) = &t.scale {
                transform.scale =
                    cx.number(s, &key("transform.scale"), |x| x > 0.0, "a scale > 0")?;
            }
        }
        if m.path.get_ref().trim().is_empty() {
            return Err(cx.err(
                m.path.span().start,
                key("path"),
                "empty path; expected an OBJ file",
            ));
        }
        models.push(ModelDesc {
            path: m.path.get_ref().clone(),
            transform,
            location: Some(Location::from_offset(text, m.path.span().start)),
        });
    }

    let mut lights: Vec<LightDesc> = Vec::new();
    for (i, l) in raw.light.iter().enumerate() {
        let key = |k: &str| format!("light[{i}].{k}");
        let name = match &l.name {
            Some(n) if n.get_ref().trim().is_empty() => {
                return Err(cx.err(n.span().start, key("name"), "empty name"));
            }
            Some(n) => {
                if lights.iter().any(|o| o.name == *n.get_ref()) {
                    return Err(cx.err(
                        n.span().start,
                        key("name"),
                        format!("duplicate light name \"{}\"", n.get_ref()),
                    ));
                }
                n.get_ref().clone()
            }
            None => format!("light-{}", i + 1),
        };
        if i >= MAX_LIGHTS {
            return Err(cx.err(
                l.position.span().start,
                format!("light[{i}]"),
                format!("more than {MAX_LIGHTS} lights, the most a scene may hold"),
            ));
        }
        let keys = LightKeys {
            ldt: &l.ldt,
            ies: &l.ies,
            photometry: &l.photometry,
            aim: Some(&l.aim),
            orient: &l.orient,
            intensity: &l.intensity,
            candela: &l.candela,
            lumens: &l.lumens,
            cct_k: &l.cct_k,
            enabled: l.enabled,
            shadows: l.shadows,
            group: &l.group,
            size: &l.size,
        };
        let position = cx.finite(&l.position, &key("position"))?;
        let at = l.position.span().start;
        lights.push(keys.light(&cx, &format!("light[{i}]"), at, name, position)?);
    }
    let arrays = super::array::parse_arrays(&cx, &raw.array, &mut lights)?;

    Ok(SceneDesc {
        indirect,
        camera,
        render,
        models,
        lights,
        arrays,
    })
}
