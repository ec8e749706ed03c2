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
//! shadow_map_size = 1024        # texels per cube face of the strongest lights (a power of two)
//! shadow_budget_mb = 512        # the shadow atlas; the weakest lights' faces halve to fit, to 64²
//! cull_lux = 0.1                # clustered lights: what they may leave out, lux (0 = off)
//! tolerance = 0.02              # and a fraction of each pixel's lux on top: far lights merged (0 = exact)
//! indirect = true               # interreflections (front ends compute them; see [indirect])
//!
//! [indirect]                    # optional, every key optional
//! patch_size = 0.2              # metres; default: a round 1/40 of the scene's diagonal
//! max_patches = 60000           # the patch budget
//! rays_per_patch = 256          # form-factor rays from each side of each patch
//! gather_rays = 1024            # final-gather rays per `gonio calc` point
//! max_lights = 256              # most solutions (one per light group)
//! smoothing = 4                 # passes of edge-respecting smoothing of the indirect light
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
//! lumens = 1500.0               # optional, instead of candela: the light's total flux
//! cct_k = 3000                  # optional
//! enabled = true
//! shadows = true                # optional: false = this light is not occluded
//! size = "point"                # optional: a point source whatever opening the file states
//!
//! [[array]]                     # many lights as one: see the `array` module
//! name = "downlights"           # members downlights-1 … downlights-12, row by row
//! photometry = "downlight.ies"
//! kind = "field"                # or "line" (from, to, count), "circle" (centre, radius, count)
//! rows = 3                      # along z
//! columns = 4                   # along x
//! min = [-3.0, -2.0]            # x, z
//! max = [3.0, 2.0]
//! height = 2.8                  # or "ceiling" (search_from, ceiling_offset)
//! ```

mod array;
mod check;
mod keys;
mod observer;
mod parse;
#[cfg(test)]
mod tests;

pub use array::{
    ArrayDesc, ArrayKind, ArrayMember, CircleLayout, FieldLayout, Height, lift_to_ceilings,
    placed_members,
};
pub use check::{MakeError, SpanCheck};
pub use observer::{MAX_SIGHT_ELEVATION_SIN, MAX_UGR_LIMIT, ObserverDesc, parse_observers};
pub use parse::parse_scene;

use crate::camera::Camera;
use crate::error::{Error, Location};

/// The most lights a scene may hold, its `[[light]]` tables and every `[[array]]`'s members
/// together. The GPU would take far more (48 bytes a light; 2.7 million fit the 128 MiB storage
/// binding every adapter offers), but every light costs each calculation point a ray and each
/// interreflection solve a pass: ten thousand, twenty-five times the office floor gonio is
/// measured on, is a building's storey, and a typo such as `rows = 1000` is caught before it
/// becomes a million lights.
pub const MAX_LIGHTS: usize = 10_000;

/// Largest image side we accept, in pixels (the common GPU texture limit).
pub const MAX_IMAGE_SIDE: u32 = 8192;
/// Default side of the LDT texture array.
pub const DEFAULT_LDT_SIZE: u32 = 512;
/// Default side of a shadow cube-map face: at room scale (a light 2.5 m above the floor) a texel
/// covers about 5 mm of floor, so contact shadows start within a centimetre.
pub const DEFAULT_SHADOW_MAP_SIZE: u32 = 1024;
/// Default memory budget of the shadow atlas, MiB: 21 lights at 1024² (24 MiB each), 5,461 at
/// 64², the smallest.
pub const DEFAULT_SHADOW_BUDGET_MB: u32 = 512;
/// Default threshold of the clustered light lists, lux: at any visible point, the lights a
/// fragment leaves out add less than this together (a thousandth of a 100 lx corridor), so the
/// picture and the lux equal the unculled ones within it. 0 turns clustering off.
pub const DEFAULT_CULL_LUX: f64 = 0.1;
/// Default relative tolerance of the picture: each pixel's illuminance may differ from the
/// exact sum of all lights by at most this fraction of itself plus [`DEFAULT_CULL_LUX`] (2 %,
/// below the eye's contrast threshold, the one Lightcuts uses). Far lights are then merged in
/// a light tree, a group shaded as one of its lights carrying the group's intensity, where
/// that promise allows. 0 = exact to `cull_lux`. `gonio calc` and the
/// viewer's grids never use it.
pub const DEFAULT_TOLERANCE: f64 = 0.02;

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
    /// Texels per side of one shadow cube face, before the budget (rounded down to a power of
    /// two; the most important lights keep it).
    pub shadow_map_size: u32,
    /// Most memory the shadow atlas may take, MiB: the least important lights' faces halve to
    /// fit (down to 64²), then the least important go unshadowed, with a warning.
    pub shadow_budget_mb: u32,
    /// The clustered light lists' threshold, lux: the lights a fragment leaves out add less
    /// than this at it (see [`DEFAULT_CULL_LUX`]); 0 = every fragment shades every light.
    pub cull_lux: f64,
    /// The relative part of the picture's tolerance (see [`DEFAULT_TOLERANCE`]): a pixel's
    /// illuminance is within `cull_lux` + this × itself of the exact sum; 0 = exact to
    /// `cull_lux`.
    pub tolerance: f64,
    /// Whether front ends add interreflections (computed by gonio-radiosity, handed to the
    /// renderer as data); the renderer itself draws direct light only unless given them.
    pub indirect: bool,
}

/// The `[indirect]` table: how interreflections are computed (every key optional; gonio-radiosity
/// chooses the defaults from the scene).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct IndirectDesc {
    /// No patch edge is longer than this, metres.
    pub patch_size: Option<f64>,
    /// Most patches the scene may be cut into.
    pub max_patches: Option<usize>,
    /// Rays from each side of each patch for the form factors.
    pub rays_per_patch: Option<u32>,
    /// Rays per calculation point for the final gather of `gonio calc`.
    pub gather_rays: Option<u32>,
    /// Most solutions (one per light group, one per light without one; more is left to direct
    /// light).
    pub max_lights: Option<usize>,
    /// Passes of the edge-respecting smoothing of the indirect light (0: none).
    pub smoothing: Option<usize>,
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
            cull_lux: DEFAULT_CULL_LUX,
            tolerance: DEFAULT_TOLERANCE,
            indirect: true,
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

    /// The scene-file key it is written under: `ldt`, `ies` or `photometry`.
    pub fn key(&self) -> &'static str {
        match self {
            LightSource::Ldt(_) => "ldt",
            LightSource::Ies(_) => "ies",
            LightSource::Photometry(_) => "photometry",
        }
    }

    /// The source a chosen file becomes, by its extension: `.ies` under `ies`, EULUMDAT's
    /// `.ldt` under `photometry`, anything else an LDT image. Only the key depends on it: the
    /// file itself is decoded by content.
    pub fn from_path(path: &str) -> LightSource {
        let ext = std::path::Path::new(path)
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        match ext.as_deref() {
            Some("ies") => LightSource::Ies(path.to_string()),
            Some("ldt") => LightSource::Photometry(path.to_string()),
            _ => LightSource::Ldt(path.to_string()),
        }
    }
}

/// How large a light is in calculations (`size`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LightSize {
    /// The luminous opening its photometric file states (a point when it states none).
    #[default]
    File,
    /// A point, whatever the file states (`size = "point"`).
    Point,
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
    /// The light's total flux at `intensity` 1, lumens: scales the distribution to it (as
    /// [`gonio_ldt::Ldt::scale_for_lumens`]), instead of `candela`.
    pub lumens: Option<f64>,
    /// Colour temperature, kelvin; `None` keeps the LDT's own colour.
    pub cct_k: Option<f64>,
    /// Whether the light is on.
    pub enabled: bool,
    /// Whether the scene occludes this light (with `[render] shadows` on).
    pub shadows: bool,
    /// Its size in calculations: the file's luminous opening or a point.
    pub size: LightSize,
    /// Where the source path is written, for errors found when the file is read.
    pub location: Option<Location>,
    /// The `[[array]]` this light is a member of, `None` for a `[[light]]` table.
    pub member: Option<ArrayMember>,
    /// The control group the light is switched and dimmed with, whose interreflections are
    /// solved together (`group = "…"`; an array's members the array's name by default); `None`
    /// for a light of its own.
    pub group: Option<String>,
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
    /// Lights: the `[[light]]` tables in file order, then every `[[array]]`'s members (arrays
    /// in file order, each's members in order).
    pub lights: Vec<LightDesc>,
    /// The `[[array]]` tables, in file order (their members are in `lights`).
    pub arrays: Vec<ArrayDesc>,
    /// How interreflections are computed.
    pub indirect: IndirectDesc,
}

impl SceneDesc {
    /// The table light `i` is written in, for error keys: `light[i]`, or `array[a]` for a
    /// member of array a.
    pub fn light_table(&self, i: usize) -> String {
        match self.lights.get(i).and_then(|l| l.member) {
            Some(m) => format!("array[{}]", m.array),
            None => format!("light[{i}]"),
        }
    }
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
