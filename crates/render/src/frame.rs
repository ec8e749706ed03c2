//! What to draw and how to show it: the settings of one frame and of one offscreen image.

use gonio_scene::Camera;
use gonio_scene::desc::{Exposure, RenderSettings, SceneDesc, Shading, ToneCurve};
use gonio_scene::false_colour::FalseColour;

/// What to draw for one frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrameSettings {
    /// The camera.
    pub camera: Camera,
    /// Shading model.
    pub shading: Shading,
    /// Ambient luminance of a white surface, cd/m².
    pub ambient_cd_m2: f64,
    /// Whether lights that cast shadows are occluded by the scene in this frame.
    pub shadows: bool,
}

/// How a rendered frame becomes a displayable image.
#[derive(Debug, Clone, PartialEq)]
pub enum Display {
    /// Exposure then a tone curve, for a picture.
    Tone {
        /// Exposure value, EV100 (see [`Exposure::Ev100`]).
        ev100: f64,
        /// The tone curve.
        curve: ToneCurve,
    },
    /// Illuminance mapped to false colour bands.
    FalseColour(gonio_scene::false_colour::Scale),
}

/// The size and look of an offscreen image.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OutputSettings {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Exposure (metered or fixed).
    pub exposure: Exposure,
    /// Tone curve.
    pub tone_curve: ToneCurve,
    /// Show illuminance in false colour (with a legend) instead of the tone-mapped picture.
    pub false_colour: Option<FalseColour>,
}

impl OutputSettings {
    /// The settings of a scene's `[render]` table.
    pub fn from_render(r: &RenderSettings) -> OutputSettings {
        OutputSettings {
            width: r.width,
            height: r.height,
            exposure: r.exposure,
            tone_curve: r.tone_curve,
            false_colour: None,
        }
    }
}

impl FrameSettings {
    /// The camera and shading of a scene file.
    pub fn from_desc(desc: &SceneDesc) -> FrameSettings {
        FrameSettings {
            camera: desc.camera,
            shading: desc.render.shading,
            ambient_cd_m2: desc.render.ambient_cd_m2,
            shadows: desc.render.shadows,
        }
    }
}
