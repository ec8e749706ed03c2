//! The scene file: TOML describing a camera, render settings, OBJ models and luminaires.
//!
//! [`parse_scene`] turns the text into a validated [`SceneDesc`]. Nothing here touches the file
//! system: paths stay as written (relative to the scene file) and are resolved by the
//! [`crate::AssetReader`] when the scene is loaded. Unknown keys are rejected, and every error names
//! the file, line, column and key, because a typo in a scene must never silently render something
//! else.
//!
//! ```toml
//! [camera]
//! position = [0.0, 1.6, 4.0]    # metres; right-handed, +Y up
//! look_at  = [0.0, 1.0, 0.0]
//! up       = [0.0, 1.0, 0.0]    # optional
//! fov_y_deg = 60.0              # vertical field of view
//!
//! [render]                      # optional, every key optional
//! width = 1280
//! height = 720
//! exposure_ev = "auto"          # or a number (EV100)
//! ambient_cd_m2 = 0.0
//! shading = "physical"          # "physical" | "paper" | "point"
//! tone_curve = "aces"           # "aces" | "agx"
//! ldt_size = 512                # side of the LDT texture array
//! shadows = true                # every light casts shadows (a light can opt out)
//! shadow_map_size = 1024        # texels per cube-map face, before the memory budget
//! shadow_budget_mb = 512        # all shadow maps together; the size steps down to fit
//!
//! [[model]]
//! path = "room.obj"
//! transform = { translate = [0, 0, 0], rotate_y_deg = 0, scale = 1 }
//!
//! [[light]]
//! name = "table-1"
//! ldt = "downlight.hdr"         # or: photometry = "x.ldt" (EULUMDAT or IES, by content)
//! position = [0.5, 2.6, 0.0]
//! aim = [0.0, -1.0, 0.0]
//! orient = [1.0, 0.0, 0.0]
//! intensity = 1.0
//! candela = 1200.0              # optional
//! cct_k = 3000                  # optional
//! enabled = true
//! shadows = true                # optional: false = this light is not occluded
//! ```

use serde::Deserialize;
use toml::Spanned;

use crate::camera::Camera;
use crate::colour::{CCT_MAX_K, CCT_MIN_K};
use crate::error::{Error, Location};

/// Largest image side we accept, in pixels (the common GPU texture limit).
pub const MAX_IMAGE_SIDE: u32 = 8192;
/// Default side of the LDT texture array.
pub const DEFAULT_LDT_SIZE: u32 = 512;
/// Default side of a shadow cube-map face: at room scale (a light 2.5 m above the floor) a texel
/// covers about 5 mm of floor, so contact shadows start within a centimetre.
pub const DEFAULT_SHADOW_MAP_SIZE: u32 = 1024;
/// Default memory budget of all shadow maps, MiB: 21 lights at 1024² (24 MiB each), more at
/// smaller sizes.
pub const DEFAULT_SHADOW_BUDGET_MB: u32 = 512;

/// How the exposure of the tone-mapped image is chosen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Exposure {
    /// The log-average luminance of the frame maps to middle grey (0.18).
    Auto,
    /// A fixed exposure value at ISO 100: a surface of luminance `2^EV · 12.5 / 100` cd/m² (what a
    /// reflected-light meter with K = 12.5 reads as EV) maps to middle grey.
    Ev100(f64),
}

/// The shading model, for comparing the goniometric model with its simplifications.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Shading {
    /// Lambertian diffuse plus normalised Blinn–Phong specular; the framebuffer holds cd/m².
    #[default]
    Physical,
    /// The paper's Eq. (1): Phong terms multiplied by the LDT sample, divided by d².
    Paper,
    /// Physical shading with the LDT ignored: every light an isotropic point source.
    Point,
}

impl Shading {
    /// Parses `physical`, `paper` or `point`.
    pub fn from_name(name: &str) -> Option<Shading> {
        match name {
            "physical" => Some(Shading::Physical),
            "paper" => Some(Shading::Paper),
            "point" => Some(Shading::Point),
            _ => None,
        }
    }
    /// The name used in scene files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Shading::Physical => "physical",
            Shading::Paper => "paper",
            Shading::Point => "point",
        }
    }
}

/// The filmic curve applied after exposure.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ToneCurve {
    /// Stephen Hill's fit of the ACES RRT + sRGB ODT.
    #[default]
    Aces,
    /// Troy Sobotka's AgX, in the common polynomial approximation.
    Agx,
}

impl ToneCurve {
    /// Parses `aces` or `agx`.
    pub fn from_name(name: &str) -> Option<ToneCurve> {
        match name {
            "aces" => Some(ToneCurve::Aces),
            "agx" => Some(ToneCurve::Agx),
            _ => None,
        }
    }
    /// The name used in scene files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            ToneCurve::Aces => "aces",
            ToneCurve::Agx => "agx",
        }
    }
}

/// The `[render]` table.
#[derive(Debug, Clone, PartialEq)]
pub struct RenderSettings {
    /// Image width in pixels.
    pub width: u32,
    /// Image height in pixels.
    pub height: u32,
    /// Exposure of the tone-mapped output.
    pub exposure: Exposure,
    /// Constant ambient luminance, cd/m², that a white (ρ = 1) surface receives; a surface of
    /// reflectance ρ gets ρ times it.
    pub ambient_cd_m2: f64,
    /// Shading model.
    pub shading: Shading,
    /// Tone curve.
    pub tone_curve: ToneCurve,
    /// Side of the square LDT texture array every LDT is resampled to.
    pub ldt_size: u32,
    /// Whether lights cast shadows (each light can opt out).
    pub shadows: bool,
    /// Texels per side of one shadow cube-map face, before the budget.
    pub shadow_map_size: u32,
    /// Most memory all shadow maps together may take, MiB; the face size steps down to fit.
    pub shadow_budget_mb: u32,
}

impl Default for RenderSettings {
    fn default() -> Self {
        RenderSettings {
            width: 1280,
            height: 720,
            exposure: Exposure::Auto,
            ambient_cd_m2: 0.0,
            shading: Shading::Physical,
            tone_curve: ToneCurve::Aces,
            ldt_size: DEFAULT_LDT_SIZE,
            shadows: true,
            shadow_map_size: DEFAULT_SHADOW_MAP_SIZE,
            shadow_budget_mb: DEFAULT_SHADOW_BUDGET_MB,
        }
    }
}

impl RenderSettings {
    /// The picture size for optional `width`/`height` overrides (the CLI's `--width`/`--height`):
    /// both given, or one with the other following this scene's aspect ratio (rounded, at least
    /// 1), or the scene's own size; [`Error::Invalid`] outside 1..=[`MAX_IMAGE_SIDE`] per side.
    pub fn size_for(&self, width: Option<u32>, height: Option<u32>) -> Result<(u32, u32), Error> {
        let (sw, sh) = (u64::from(self.width), u64::from(self.height));
        let follow = |a: u32, num: u64, den: u64| ((u64::from(a) * num + den / 2) / den).max(1);
        let (w, h) = match (width, height) {
            (Some(w), Some(h)) => (u64::from(w), u64::from(h)),
            (Some(w), None) => (u64::from(w), follow(w, sh, sw)),
            (None, Some(h)) => (follow(h, sw, sh), u64::from(h)),
            (None, None) => (sw, sh),
        };
        let side = 1..=u64::from(MAX_IMAGE_SIDE);
        if !side.contains(&w) || !side.contains(&h) {
            return Err(Error::Invalid {
                what: "picture size".into(),
                message: format!("{w}×{h}: expected 1..={MAX_IMAGE_SIDE} per side"),
            });
        }
        Ok((w as u32, h as u32))
    }
}

/// A model's placement: scale, then rotation about +Y, then translation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Transform {
    /// Translation, metres.
    pub translate: [f64; 3],
    /// Rotation about +Y, radians, counter-clockwise seen from above.
    pub rotate_y: f64,
    /// Uniform scale factor (> 0).
    pub scale: f64,
}

impl Default for Transform {
    fn default() -> Self {
        Transform {
            translate: [0.0; 3],
            rotate_y: 0.0,
            scale: 1.0,
        }
    }
}

impl Transform {
    /// Applies the transform to a point.
    pub fn point(&self, p: [f64; 3]) -> [f64; 3] {
        let (s, c) = self.rotate_y.sin_cos();
        let [x, y, z] = p.map(|v| v * self.scale);
        [
            c * x + s * z + self.translate[0],
            y + self.translate[1],
            -s * x + c * z + self.translate[2],
        ]
    }
    /// Applies the transform to a normal (rotation only; the scale is uniform).
    pub fn normal(&self, n: [f64; 3]) -> [f64; 3] {
        let (s, c) = self.rotate_y.sin_cos();
        [c * n[0] + s * n[2], n[1], -s * n[0] + c * n[2]]
    }
}

/// One `[[model]]`.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelDesc {
    /// OBJ path, relative to the scene file.
    pub path: String,
    /// Placement.
    pub transform: Transform,
    /// Where `path` is written, for errors found when the file is read.
    pub location: Option<Location>,
}

/// Where a light's distribution comes from.
#[derive(Debug, Clone, PartialEq)]
pub enum LightSource {
    /// An LDT image (`.hdr`, `.exr` or `.png`), relative to the scene file.
    Ldt(String),
    /// A photometric file under the key `ies`, baked into an LDT when the scene is loaded; IES
    /// or EULUMDAT, told apart by content.
    Ies(String),
    /// A photometric file under the key `photometry`: the same as [`LightSource::Ies`].
    Photometry(String),
}

impl LightSource {
    /// The path as written.
    pub fn path(&self) -> &str {
        match self {
            LightSource::Ldt(p) | LightSource::Ies(p) | LightSource::Photometry(p) => p,
        }
    }
}

/// One `[[light]]`: a luminaire.
#[derive(Debug, Clone, PartialEq)]
pub struct LightDesc {
    /// Unique name (default `light-N`, N from 1).
    pub name: String,
    /// The distribution.
    pub source: LightSource,
    /// Photometric centre, metres.
    pub position: [f64; 3],
    /// S, the main axis (θ = 0), unit length.
    pub aim: [f64; 3],
    /// O, where φ = 0 points: unit length and orthogonal to `aim` (made so on parsing).
    pub orient: [f64; 3],
    /// Multiplies the LDT's candela scale (dimming), ≥ 0.
    pub intensity: f64,
    /// Candela of an LDT value of 1.0, overriding the LDT's own metadata.
    pub candela: Option<f64>,
    /// Colour temperature, kelvin; `None` keeps the LDT's own colour.
    pub cct_k: Option<f64>,
    /// Whether the light is on.
    pub enabled: bool,
    /// Whether the scene occludes this light (with `[render] shadows` on).
    pub shadows: bool,
    /// Where the source path is written, for errors found when the file is read.
    pub location: Option<Location>,
}

/// A parsed and validated scene file.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneDesc {
    /// The camera.
    pub camera: Camera,
    /// Output settings.
    pub render: RenderSettings,
    /// Models, in file order.
    pub models: Vec<ModelDesc>,
    /// Lights, in file order.
    pub lights: Vec<LightDesc>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawScene {
    camera: RawCamera,
    render: Option<RawRender>,
    #[serde(default)]
    model: Vec<RawModel>,
    #[serde(default)]
    light: Vec<RawLight>,
    #[serde(rename = "grid")] // [[grid]] calculation surfaces: read and checked by gonio-calc
    _grid: Option<serde::de::IgnoredAny>,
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
    cct_k: Option<Spanned<f64>>,
    enabled: Option<bool>,
    shadows: Option<bool>,
}

/// Builds errors that point into the scene text.
struct Ctx<'a> {
    file: &'a str,
    text: &'a str,
}

impl Ctx<'_> {
    fn err(&self, offset: usize, key: impl Into<String>, message: impl Into<String>) -> Error {
        Error::Scene {
            file: self.file.to_string(),
            location: Location::from_offset(self.text, offset),
            key: key.into(),
            message: message.into(),
        }
    }

    fn vector(&self, v: &Spanned<[f64; 3]>, key: &str) -> Result<[f64; 3], Error> {
        let a = *v.get_ref();
        if a.iter().any(|c| !c.is_finite()) {
            return Err(self.err(v.span().start, key, format!("{a:?} is not a finite vector")));
        }
        Ok(a)
    }

    fn direction(&self, v: &Spanned<[f64; 3]>, key: &str) -> Result<[f64; 3], Error> {
        let a = self.vector(v, key)?;
        let len = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
        if len < 1e-9 {
            return Err(self.err(
                v.span().start,
                key,
                "zero-length vector; expected a direction",
            ));
        }
        Ok(a.map(|c| c / len))
    }

    fn number(
        &self,
        v: &Spanned<f64>,
        key: &str,
        ok: impl Fn(f64) -> bool,
        expected: &str,
    ) -> Result<f64, Error> {
        let x = *v.get_ref();
        if !x.is_finite() || !ok(x) {
            return Err(self.err(
                v.span().start,
                key,
                format!("{x} is out of range; expected {expected}"),
            ));
        }
        Ok(x)
    }

    fn integer(&self, v: &Spanned<i64>, key: &str, lo: i64, hi: i64) -> Result<u32, Error> {
        let x = *v.get_ref();
        if x < lo || x > hi {
            return Err(self.err(
                v.span().start,
                key,
                format!("{x} is out of range; expected {lo}..={hi}"),
            ));
        }
        Ok(x as u32)
    }

    /// The `[table]` or `[[array]]` (with its index) that contains byte `offset`, for naming the key
    /// of errors that toml reports without one.
    fn table_at(&self, offset: usize) -> String {
        let mut current = String::new();
        let mut counts: Vec<(String, usize)> = Vec::new();
        let mut pos = 0;
        for line in self.text.split_inclusive('\n') {
            if pos > offset {
                break;
            }
            let t = line.trim();
            if let Some(name) = t.strip_prefix("[[").and_then(|r| r.split("]]").next()) {
                let name = name.trim().to_string();
                let n = match counts.iter_mut().find(|(k, _)| *k == name) {
                    Some((_, n)) => {
                        *n += 1;
                        *n
                    }
                    None => {
                        counts.push((name.clone(), 0));
                        0
                    }
                };
                current = format!("{name}[{n}]");
            } else if let Some(name) = t.strip_prefix('[').and_then(|r| r.split(']').next()) {
                current = name.trim().to_string();
            }
            pos += line.len();
        }
        current
    }
}

/// Parses and validates a scene file. `file` is only used in error messages.
pub fn parse_scene(text: &str, file: &str) -> Result<SceneDesc, Error> {
    let cx = Ctx { file, text };
    let raw: RawScene = toml::from_str(text).map_err(|e| {
        let offset = e.span().map_or(0, |s| s.start);
        let message = e.message().trim().to_string();
        let table = cx.table_at(offset);
        // toml names an unknown or missing field in backticks; make it part of the key.
        let field = message
            .split('`')
            .nth(1)
            .filter(|_| message.contains("field"));
        let key = match (table.is_empty(), field) {
            (false, Some(f)) if message.starts_with("unknown") => format!("{table}.{f}"),
            (true, Some(f)) if message.starts_with("unknown") => f.to_string(),
            (false, _) => table,
            (true, _) => "(top level)".to_string(),
        };
        cx.err(offset, key, message)
    })?;

    let camera = {
        let c = &raw.camera;
        let position = cx.vector(&c.position, "camera.position")?;
        let look_at = cx.vector(&c.look_at, "camera.look_at")?;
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
    }

    let mut models = Vec::new();
    for (i, m) in raw.model.iter().enumerate() {
        let key = |k: &str| format!("model[{i}].{k}");
        let mut transform = Transform::default();
        if let Some(t) = &m.transform {
            if let Some(v) = &t.translate {
                transform.translate = cx.vector(v, &key("transform.translate"))?;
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
        let given: Vec<(&str, &Spanned<String>)> = [
            ("ldt", &l.ldt),
            ("ies", &l.ies),
            ("photometry", &l.photometry),
        ]
        .into_iter()
        .filter_map(|(k, v)| v.as_ref().map(|v| (k, v)))
        .collect();
        let (source, src_span) = match given.as_slice() {
            [("ldt", p)] => (LightSource::Ldt(p.get_ref().clone()), p.span()),
            [("ies", p)] => (LightSource::Ies(p.get_ref().clone()), p.span()),
            [(_, p)] => (LightSource::Photometry(p.get_ref().clone()), p.span()),
            [] => {
                return Err(cx.err(
                    l.position.span().start,
                    format!("light[{i}]"),
                    "missing key: ldt = \"….hdr\" (an LDT image) or photometry = \"….ies\" / \"….ldt\" (IES or EULUMDAT)",
                ));
            }
            [_, (k, p), ..] => {
                return Err(cx.err(
                    p.span().start,
                    key(k),
                    "give one of ldt, ies and photometry, not several",
                ));
            }
        };
        let position = cx.vector(&l.position, &key("position"))?;
        let aim = cx.direction(&l.aim, &key("aim"))?;
        let orient = match &l.orient {
            Some(o) => {
                let o_unit = cx.direction(o, &key("orient"))?;
                orthogonalise(aim, o_unit).ok_or_else(|| {
                    cx.err(
                        o.span().start,
                        key("orient"),
                        "orient is parallel to aim; φ = 0 is undefined",
                    )
                })?
            }
            None => default_orient(aim),
        };
        let intensity = match &l.intensity {
            Some(v) => cx.number(v, &key("intensity"), |x| x >= 0.0, "a factor ≥ 0")?,
            None => 1.0,
        };
        let candela = match &l.candela {
            Some(v) => Some(cx.number(v, &key("candela"), |x| x > 0.0, "candela > 0")?),
            None => None,
        };
        let cct_k = match &l.cct_k {
            Some(v) => Some(cx.number(
                v,
                &key("cct_k"),
                |x| (CCT_MIN_K..=CCT_MAX_K).contains(&x),
                "a colour temperature from 1000 to 25000 K",
            )?),
            None => None,
        };
        lights.push(LightDesc {
            name,
            source,
            position,
            aim,
            orient,
            intensity,
            candela,
            cct_k,
            enabled: l.enabled.unwrap_or(true),
            shadows: l.shadows.unwrap_or(true),
            location: Some(Location::from_offset(text, src_span.start)),
        });
    }

    Ok(SceneDesc {
        camera,
        render,
        models,
        lights,
    })
}

/// `o` made orthogonal to the unit vector `aim` and normalised, or `None` if they are parallel.
pub fn orthogonalise(aim: [f64; 3], o: [f64; 3]) -> Option<[f64; 3]> {
    let s = glam::DVec3::from(aim);
    let o = glam::DVec3::from(o);
    let p = o - s * o.dot(s);
    if p.length() < 1e-6 * o.length().max(1e-300) {
        return None;
    }
    Some(p.normalize().into())
}

/// The orientation used when a light gives none: +X made orthogonal to the aim, or +Z for a light
/// aimed along X. For a downlight this is the guide's convention (S = −Z or −Y, O = +X).
pub fn default_orient(aim: [f64; 3]) -> [f64; 3] {
    orthogonalise(aim, [1.0, 0.0, 0.0])
        .filter(|_| aim[0].abs() < 0.999)
        .or_else(|| orthogonalise(aim, [0.0, 0.0, 1.0]))
        .unwrap_or([0.0, 0.0, 1.0])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn size_overrides_keep_the_aspect_ratio_and_stay_in_range() {
        let r = RenderSettings {
            width: 1280,
            height: 720,
            ..Default::default()
        };
        assert_eq!(r.size_for(None, None).unwrap(), (1280, 720));
        assert_eq!(r.size_for(Some(320), None).unwrap(), (320, 180));
        // 100 · 16/9 = 177.8 → 178.
        assert_eq!(r.size_for(None, Some(100)).unwrap(), (178, 100));
        assert_eq!(r.size_for(Some(3), Some(5)).unwrap(), (3, 5));
        assert_eq!(r.size_for(Some(1), None).unwrap(), (1, 1));
        let e = r.size_for(Some(0), Some(3)).unwrap_err();
        assert!(e.is_bad_input() && e.to_string().contains("0×3"), "{e}");
        assert!(r.size_for(Some(8193), None).is_err());
    }

    const GOOD: &str = r#"
[camera]
position = [0.0, 1.6, 4.0]
look_at  = [0.0, 1.0, 0.0]
fov_y_deg = 50

[render]
width = 320
height = 200
exposure_ev = 3
ambient_cd_m2 = 0.5
shading = "point"
tone_curve = "agx"

[[model]]
path = "room.obj"
transform = { translate = [1, 0, 0], rotate_y_deg = 90, scale = 2 }

[[light]]
name = "a"
ldt = "down.hdr"
position = [0.5, 2.6, 0.0]
aim = [0.0, -2.0, 0.0]
orient = [1.0, 1.0, 0.0]
cct_k = 3000

[[light]]
ies = "x.ies"
position = [0, 2, 0]
aim = [0, -1, 0]
enabled = false
"#;

    #[test]
    fn a_full_scene_parses_with_normalised_frames() {
        let s = parse_scene(GOOD, "good.toml").unwrap();
        assert_eq!(s.render.width, 320);
        assert_eq!(s.render.exposure, Exposure::Ev100(3.0));
        assert_eq!(s.render.shading, Shading::Point);
        assert_eq!(s.render.tone_curve, ToneCurve::Agx);
        assert!((s.camera.fov_y - 50f64.to_radians()).abs() < 1e-12);
        assert_eq!(s.models[0].transform.scale, 2.0);
        let a = &s.lights[0];
        assert_eq!(a.aim, [0.0, -1.0, 0.0]);
        // orient (1, 1, 0) loses its component along the aim: +X.
        assert!((a.orient[0] - 1.0).abs() < 1e-12 && a.orient[1].abs() < 1e-12);
        assert_eq!(a.cct_k, Some(3000.0));
        assert_eq!(
            a.location,
            Some(Location {
                line: 21,
                column: 7
            })
        );
        let b = &s.lights[1];
        assert_eq!(b.name, "light-2");
        assert_eq!(b.source, LightSource::Ies("x.ies".into()));
        assert!(!b.enabled);
        assert_eq!(b.orient, [1.0, 0.0, 0.0]);
    }

    #[test]
    fn transform_is_scale_then_rotate_then_translate() {
        let t = Transform {
            translate: [1.0, 0.0, 0.0],
            rotate_y: 90f64.to_radians(),
            scale: 2.0,
        };
        // +X rotated 90° counter-clockwise seen from above (+Y) goes to −Z.
        let p = t.point([1.0, 1.0, 0.0]);
        assert!(
            (p[0] - 1.0).abs() < 1e-12 && (p[1] - 2.0).abs() < 1e-12 && (p[2] + 2.0).abs() < 1e-12,
            "{p:?}"
        );
    }

    fn scene_error(text: &str) -> (usize, String, String) {
        match parse_scene(text, "bad.toml") {
            Err(Error::Scene {
                file,
                location,
                key,
                message,
            }) => {
                assert_eq!(file, "bad.toml");
                (location.line, key, message)
            }
            other => panic!("expected a scene error, got {other:?}"),
        }
    }

    const CAM: &str = "[camera]\nposition = [0, 1, 4]\nlook_at = [0, 1, 0]\n";

    #[test]
    fn unknown_keys_are_named_with_their_line() {
        let (line, key, msg) = scene_error(&format!(
            "{CAM}[[light]]\nldt = \"a.hdr\"\nposition = [0,2,0]\naim = [0,-1,0]\ncolour = 3\n"
        ));
        assert_eq!((line, key.as_str()), (8, "light[0].colour"));
        assert!(msg.contains("unknown field"), "{msg}");
        let (line, key, _) = scene_error(&format!("{CAM}fov = 3\n"));
        assert_eq!((line, key.as_str()), (4, "camera.fov"));
    }

    #[test]
    fn bad_vectors_are_rejected() {
        let light = |aim: &str, orient: &str| {
            format!(
                "{CAM}[[light]]\nldt = \"a.hdr\"\nposition = [0,2,0]\naim = {aim}\norient = {orient}\n"
            )
        };
        let (line, key, msg) = scene_error(&light("[0, 0, 0]", "[1, 0, 0]"));
        assert_eq!((line, key.as_str()), (7, "light[0].aim"));
        assert!(msg.contains("zero-length"));
        let (line, key, msg) = scene_error(&light("[0, -1, 0]", "[0, 3, 0]"));
        assert_eq!((line, key.as_str()), (8, "light[0].orient"));
        assert!(msg.contains("parallel"));
        let (line, key, msg) = scene_error(&light("[0, nan, 0]", "[1, 0, 0]"));
        assert_eq!((line, key.as_str()), (7, "light[0].aim"));
        assert!(msg.contains("finite"));
    }

    #[test]
    fn out_of_range_values_are_rejected() {
        let base = format!("{CAM}[[light]]\nldt = \"a.hdr\"\nposition = [0,2,0]\naim = [0,-1,0]\n");
        let (line, key, msg) = scene_error(&format!("{base}cct_k = 800\n"));
        assert_eq!((line, key.as_str()), (8, "light[0].cct_k"));
        assert!(msg.contains("1000 to 25000"));
        let (_, key, _) = scene_error(&format!("{base}cct_k = 30000\n"));
        assert_eq!(key, "light[0].cct_k");
        let (_, key, _) = scene_error(&format!("{CAM}[render]\nshading = \"glossy\"\n"));
        assert_eq!(key, "render.shading");
        let (_, key, _) = scene_error(&format!("{CAM}[render]\nwidth = 0\n"));
        assert_eq!(key, "render.width");
        let (_, key, _) = scene_error(&format!("{CAM}[render]\nexposure_ev = \"bright\"\n"));
        assert_eq!(key, "render.exposure_ev");
        let (_, key, _) = scene_error("[camera]\nposition = [0, 1, 4]\nlook_at = [0, 1, 4]\n");
        assert_eq!(key, "camera.look_at");
        let (_, key, _) = scene_error("[camera]\nposition = [0, 1, 4]\nlook_at = [0, 0, 4]\n");
        assert_eq!(key, "camera.up");
    }

    #[test]
    fn missing_keys_and_type_errors_name_the_table() {
        let (line, key, msg) = scene_error(&format!(
            "{CAM}[[light]]\nldt = \"a.hdr\"\naim = [0,-1,0]\n"
        ));
        assert_eq!(key, "light[0]");
        assert!(msg.contains("position"), "{msg}");
        assert!(line >= 4);
        let (line, key, _) = scene_error(&format!(
            "{CAM}[[light]]\nldt = 3\nposition = [0,2,0]\naim = [0,-1,0]\n"
        ));
        assert_eq!((line, key.as_str()), (5, "light[0]"));
        let (_, key, msg) = scene_error("[render]\nwidth = 3\n");
        assert!(msg.contains("camera"), "{key}: {msg}");
        let (line, _, _) = scene_error(&format!("{CAM}[[light]\n"));
        assert_eq!(line, 4);
    }

    #[test]
    fn duplicate_names_and_double_sources_are_rejected() {
        let l = "[[light]]\nname = \"x\"\nldt = \"a.hdr\"\nposition = [0,2,0]\naim = [0,-1,0]\n";
        let (line, key, _) = scene_error(&format!("{CAM}{l}{l}"));
        assert_eq!((line, key.as_str()), (10, "light[1].name"));
        let (_, key, _) = scene_error(&format!(
            "{CAM}[[light]]\nldt = \"a.hdr\"\nies = \"a.ies\"\nposition = [0,2,0]\naim = [0,-1,0]\n"
        ));
        assert_eq!(key, "light[0].ies");
        let (line, key, msg) = scene_error(&format!(
            "{CAM}[[light]]\nies = \"a.ies\"\nphotometry = \"a.ldt\"\nposition = [0,2,0]\naim = [0,-1,0]\n"
        ));
        assert_eq!((line, key.as_str()), (6, "light[0].photometry"), "{msg}");
    }

    #[test]
    fn photometry_takes_either_format_beside_ies() {
        let s = parse_scene(
            &format!(
                "{CAM}[[light]]\nphotometry = \"lum.ldt\"\nposition = [0,2,0]\naim = [0,-1,0]\n"
            ),
            "s.toml",
        )
        .unwrap();
        assert_eq!(
            s.lights[0].source,
            LightSource::Photometry("lum.ldt".into())
        );
        assert_eq!(s.lights[0].source.path(), "lum.ldt");
    }

    #[test]
    fn default_orient_is_orthogonal_to_any_aim() {
        for aim in [
            [0.0, -1.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 0.0, -1.0],
            [0.577, 0.577, 0.577],
        ] {
            let n = glam::DVec3::from(aim).normalize();
            let o = glam::DVec3::from(default_orient(n.into()));
            assert!(
                o.dot(n).abs() < 1e-9 && (o.length() - 1.0).abs() < 1e-9,
                "{aim:?}"
            );
        }
    }
}
