//! The state as the renderer takes it and gives it: a loaded scene's lights into the state,
//! and the state into the renderer's lights and the GPU light buffer.

use super::{ArrayState, LightState, ViewState};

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
                    opening: l.opening,
                    id: 0,
                }
            })
            .collect::<Vec<LightState>>();
        let arrays = scene
            .desc
            .arrays
            .iter()
            .enumerate()
            .map(|(a, desc)| {
                let first = scene
                    .desc
                    .lights
                    .iter()
                    .position(|l| l.member.is_some_and(|m| m.array == a));
                let (layer, ldt_candela, opening) =
                    first.map_or((0, 1.0, gonio_render::Opening::Point), |i| {
                        (
                            scene.lights[i].ldt.unwrap_or(0),
                            scene.lights[i].candela_scale,
                            scene.lights[i].opening,
                        )
                    });
                ArrayState {
                    desc: desc.clone(),
                    layer,
                    ldt_candela,
                    opening,
                }
            })
            .collect::<Vec<_>>();
        let ceiling = arrays.iter().any(|a| {
            matches!(
                a.desc.height(),
                Some(gonio_render::scene::Height::Ceiling { .. })
            )
        });
        let mut state = ViewState::with_arrays(lights, arrays);
        // Each file's own opening, from a light that keeps it (not `size = "point"`).
        for (d, l) in scene.desc.lights.iter().zip(&scene.lights) {
            if let (Some(k), gonio_render::LightSize::File) = (l.ldt, d.size) {
                state.set_layer_opening(k, l.opening);
            }
        }
        if ceiling {
            state.set_mesh(std::sync::Arc::new(scene.mesh.clone()));
        }
        state
    }

    /// The lights as the renderer sees them: solo and the master switch folded into `enabled`.
    pub fn render_lights(&self) -> Vec<gonio_render::Light> {
        self.lights
            .iter()
            .enumerate()
            .map(|(i, l)| gonio_render::Light {
                enabled: self.is_lit(i),
                opening: l.opening,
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
