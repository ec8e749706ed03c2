//! A 1.2 m linear pendant over a desk as a point and with its luminous opening: the picture,
//! the desk's lux in false colour and the penumbra of the desk's edge on the floor.

use anyhow::{Context, Result};
use gonio_render::{Camera, Exposure, FalseColour, FrameSettings, MemoryAssets, Scene, Shading};
use gonio_testkit::{lambertian_ies, quad_obj};

use super::{Demo, Figure};
use crate::canvas::{grid, labelled};
use crate::gallery::Entry;

/// The desk's top: 1.6 m × 0.8 m at 0.75 m, its long side along x.
const DESK: ([f64; 3], [f64; 3], [f64; 3]) = ([-0.8, 0.75, 0.4], [1.6, 0.0, 0.0], [0.0, 0.0, -0.8]);
/// The pendant's photometric centre, 0.8 m over the desk, its length along x.
const PENDANT: [f64; 3] = [0.0, 1.55, 0.0];

/// The scene: a floor, the desk top and the pendant, a Lambertian 1.2 m × 0.05 m strip
/// (`size` "file" or "point").
fn scene(size: &str) -> Result<Scene> {
    let mut assets = MemoryAssets::new();
    assets
        .insert(
            "floor.obj",
            quad_obj([-4.0, 0.0, 4.0], [8.0, 0.0, 0.0], [0.0, 0.0, -8.0]),
        )
        .insert("desk.obj", quad_obj(DESK.0, DESK.1, DESK.2))
        .insert("pendant.ies", lambertian_ies(0.05, 1.2, 0.0));
    let [x, y, z] = PENDANT;
    let toml = format!(
        "[camera]\nposition = [2.0, 1.35, 2.2]\nlook_at = [0.0, 0.85, 0.0]\nfov_y_deg = 50\n\n\
         [render]\nwidth = 640\nheight = 480\nshadows = true\nambient_cd_m2 = 0.5\n\n\
         [[model]]\npath = \"floor.obj\"\n\n[[model]]\npath = \"desk.obj\"\n\n\
         [[light]]\nname = \"pendant\"\nies = \"pendant.ies\"\nposition = [{x}, {y}, {z}]\n\
         aim = [0.0, -1.0, 0.0]\norient = [1.0, 0.0, 0.0]\nsize = \"{size}\"\n"
    );
    Scene::load(&toml, "fig-area.toml", &assets).context("the fig-area scene does not load")
}

/// A camera straight down on `at` from `height` over it, image top towards −z.
fn top_down(at: [f64; 3], height: f64, fov_deg: f64) -> Camera {
    Camera {
        position: [at[0], at[1] + height, at[2]],
        look_at: at,
        up: [0.0, 0.0, -1.0],
        fov_y: fov_deg.to_radians(),
    }
}

impl Demo {
    pub(super) fn fig_area(&self) -> Result<Figure> {
        let mut panels = Vec::new();
        let mut shots = Vec::new();
        let mut facts = Vec::new();
        // Half stops from 1600 lx down to 50 lx: the desk's 100–1600 lx in ten bands.
        let fc = FalseColour {
            max_lux: Some(1600.0),
            bands: 10,
            log2_step: 0.5,
        };
        // One fixed exposure for every panel, the desk's 1000 lx or so near white and the floor
        // past its end (about 100 lx) mid-grey: a meter's log-average would follow the dark
        // floor far off and burn the desk out.
        let ev = 8.0;
        // The desk from above (seen from 0.7 m over its top, under the pendant), and the floor
        // past the desk's end, where the end's shadow falls: from the strip's centre through
        // the end (0.8 m, 0.75 m) it reaches the floor at 0.8 · 1.55 / 0.8 = 1.55 m, its
        // penumbra L · h / (H − h) = 1.2 · 0.75 / 0.8 = 1.125 m wide (the camera is under the
        // desk top's height but past its end).
        let desk = top_down([0.0, 0.75, 0.0], 0.7, 100.0);
        let edge = top_down([1.55, 0.0, 0.0], 0.6, 100.0);
        for (size, label) in [("point", "as a point"), ("file", "with its opening")] {
            let s = scene(size)?;
            let gpu = self.upload(&s, s.desc.render.ldt_size)?;
            let frame = Self::frame(&s, Shading::Physical);
            let views: [(&str, FrameSettings, Option<&FalseColour>, Exposure); 3] = [
                ("picture", frame, None, Exposure::Ev100(ev)),
                (
                    "desk, lux",
                    FrameSettings {
                        camera: desk,
                        ..frame
                    },
                    Some(&fc),
                    Exposure::Ev100(ev),
                ),
                (
                    "penumbra past the desk's end",
                    FrameSettings {
                        camera: edge,
                        ..frame
                    },
                    None,
                    Exposure::Ev100(ev),
                ),
            ];
            for (what, f, colour, exposure) in views {
                let shot = self.shot_frame(&s, &gpu, &f, exposure, colour)?;
                panels.push(labelled(&shot.image, &format!("{label}: {what}")));
                facts.push((format!("{label}: {what}"), format!("{:.0} ms", shot.ms)));
                shots.push(shot);
            }
        }
        let image = grid(
            &panels,
            3,
            8,
            "A 1.2 m linear pendant 0.8 m over a desk: as a point (top) and with its luminous opening (bottom)",
        );
        facts.push((
            "luminaire".into(),
            "Lambertian strip 1.2 m × 0.05 m, 1000 cd down, 0.8 m over the desk (within five sizes)"
                .into(),
        ));
        facts.push((
            "exposure".into(),
            format!("EV100 {ev:.2}, metered on the opening"),
        ));
        Ok(Figure {
            image,
            panels: shots.iter().map(|s| s.image.clone()).collect(),
            gallery: Entry {
                file: "fig-area.png".into(),
                title: "Luminaires with size — a linear pendant over a desk".into(),
                caption: "A 1.2 m linear pendant 0.8 m over a desk, drawn as a point (top row) and \
                          with the luminous opening its file states (bottom row): the picture, the \
                          desk's illuminance in false colour (half-stop bands from 1600 lx) seen from above, and the \
                          floor beside the desk's front edge. As a point all the light leaves the \
                          centre: the desk is too bright under it and too dark past the ends, and \
                          the edge throws a hard shadow. With its opening the light leaves the whole \
                          strip (the same near field as gonio calc), the strip's face is drawn \
                          with its luminance, and the edge's shadow has the penumbra similar \
                          triangles give."
                    .into(),
                facts,
            },
        })
    }
}

#[cfg(test)]
mod tests {
    use gonio_testkit::srgb_by_hand;
    use image::RgbImage;

    use super::super::shots::small_demo;

    /// The largest step in green (linear light, each column's mean over the middle 9 rows)
    /// between neighbouring columns, as a fraction of the brightest column.
    fn steepest(img: &RgbImage) -> f64 {
        let y = img.height() / 2;
        let row: Vec<f64> = (0..img.width())
            .map(|x| {
                (y - 4..=y + 4)
                    .map(|y| srgb_by_hand(img.get_pixel(x, y)[1]))
                    .sum::<f64>()
                    / 9.0
            })
            .collect();
        let max = row.iter().copied().fold(0.0, f64::max);
        let step = row
            .windows(2)
            .map(|w| (w[1] - w[0]).abs())
            .fold(0.0, f64::max);
        step / max
    }

    /// Past the desk's end the point source's shadow edge is one step from dark to lit
    /// across a pixel; the strip's penumbra (1.125 m over 1.43 m of floor) rises over most of
    /// the panel, by small steps.
    #[test]
    fn the_strips_penumbra_is_wide_where_the_points_edge_is_hard() {
        let (_, demo) = small_demo();
        let fig = demo.figure("fig-area").unwrap();
        assert_eq!(fig.panels.len(), 6);
        let (point, area) = (steepest(&fig.panels[2]), steepest(&fig.panels[5]));
        assert!(
            point > 0.3,
            "the point's shadow edge: largest step {point:.3}"
        );
        assert!(area < 0.1, "the strip's penumbra: largest step {area:.3}");
    }
}
