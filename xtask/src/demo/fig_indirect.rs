//! Interreflections: the living room with direct light only, with interreflections at the same
//! exposure, and the share of the illuminance that is interreflected, in false colour.

use anyhow::Result;
use gonio_render::{Exposure, HdrImage, Shading};
use image::{Rgb, RgbImage};

use super::{Demo, Figure};
use crate::canvas::{grid, labelled};
use crate::gallery::Entry;

/// The colour of an interreflected share (0..1): ten bands, dark blue (direct light only)
/// through green to yellow (all of it reflected).
fn share_colour(share: f64) -> Rgb<u8> {
    const BANDS: [[u8; 3]; 10] = [
        [48, 18, 59],
        [65, 69, 171],
        [57, 119, 238],
        [27, 170, 222],
        [32, 210, 167],
        [92, 236, 97],
        [165, 251, 52],
        [221, 222, 47],
        [251, 175, 53],
        [244, 114, 30],
    ];
    let k = ((share.clamp(0.0, 1.0) * 10.0) as usize).min(9);
    Rgb(BANDS[k])
}

/// The interreflected share of each pixel's illuminance, in false colour; the background black.
fn share_picture(direct: &HdrImage, total: &HdrImage) -> RgbImage {
    let y = |p: [f32; 4]| {
        0.2126 * f64::from(p[0]) + 0.7152 * f64::from(p[1]) + 0.0722 * f64::from(p[2])
    };
    RgbImage::from_fn(total.width, total.height, |x, yy| {
        let i = (yy * total.width + x) as usize;
        let (d, t) = (direct.pixels[i], total.pixels[i]);
        if t[3] == 0.0 || y(t) <= 0.0 {
            return Rgb([0, 0, 0]);
        }
        share_colour(1.0 - y(d) / y(t))
    })
}

impl Demo {
    pub(super) fn fig_indirect(&self) -> Result<Figure> {
        let scene = self.load_scene("living-room/living-room.toml")?;
        let occluder = gonio_raycast::Occluder::new(&scene.mesh);
        // No disk cache: the figure shows what the precompute costs.
        let ind = gonio_files::indirect::prepare(&scene, &occluder, false, &|_| {})?;
        let report = ind.report().clone();
        // The picture draws the downlights as points (their faces unseen, their 0.6 m near
        // field a point's): the figure is about the interreflections, and its golden reference
        // (fixtures/golden/demo-indirect) was made before luminaires had size in the picture.
        let mut scene = scene;
        for l in &mut scene.lights {
            l.opening = gonio_render::Opening::Point;
        }
        let direct_gpu = self.upload(&scene, scene.desc.render.ldt_size)?;
        let mut with_scene = scene.clone();
        with_scene.mesh = ind.mesh().clone();
        let mut with_gpu = self.upload(&with_scene, scene.desc.render.ldt_size)?;
        with_gpu.set_indirect_map(&self.renderer, &ind.map())?;
        with_gpu.set_indirect(&self.renderer, &ind.vertex_irradiance(&scene.lights))?;
        let frame = Self::frame(&scene, Shading::Physical);
        // One exposure, metered on the picture with interreflections.
        let ev = self.meter_frame(&scene, &with_gpu, &frame)?;
        let direct = self.shot_frame(&scene, &direct_gpu, &frame, Exposure::Ev100(ev), None)?;
        let with = self.shot_frame(&scene, &with_gpu, &frame, Exposure::Ev100(ev), None)?;
        let (w, h) = self.panel_size(&scene);
        let target = self.renderer.create_target(w, h)?;
        self.renderer.render(&direct_gpu, &frame, &target);
        let lux_direct = self.renderer.read_illuminance(&target)?;
        self.renderer.render(&with_gpu, &frame, &target);
        let lux_total = self.renderer.read_illuminance(&target)?;
        let share = share_picture(&lux_direct, &lux_total);
        let panels = vec![
            labelled(&direct.image, "direct only"),
            labelled(&with.image, "interreflections"),
            labelled(&share, "reflected share"),
        ];
        let image = grid(
            &panels,
            3,
            8,
            "Direct only, with interreflections (same exposure), reflected share (blue 0 % … orange 100 %)",
        );
        let facts = vec![
            (
                "patches".into(),
                format!(
                    "{} at most {} m, from {} triangles",
                    report.patches,
                    ind.settings().patch_size,
                    scene.mesh.triangle_count()
                ),
            ),
            (
                "transfer".into(),
                format!(
                    "{} rays in {:.2} s",
                    report.rays,
                    report.transfer_time.as_secs_f64()
                ),
            ),
            (
                "solutions".into(),
                format!(
                    "{} lights in {:.2} s, at most {} bounces, {:.1} MiB with the transfer",
                    scene.lights.len(),
                    report.solve_time.as_secs_f64(),
                    report.bounces,
                    report.memory_bytes as f64 / f64::from(1 << 20)
                ),
            ),
            (
                "frames".into(),
                format!(
                    "EV100 {ev:.2}; {:.0} ms direct ({} triangles), {:.0} ms with ({} triangles)",
                    direct.ms,
                    direct_gpu.triangle_count(),
                    with.ms,
                    with_gpu.triangle_count()
                ),
            ),
            (
                "resolution per panel".into(),
                format!("{} px wide", self.panel_width),
            ),
        ];
        Ok(Figure {
            image,
            panels: vec![direct.image.clone(), with.image.clone(), share],
            gallery: Entry {
                file: "fig-indirect.png".into(),
                title: "Interreflections".into(),
                caption: "The living room with direct light only (left), with interreflections \
                          (middle, same exposure) and the share of each point's illuminance that \
                          reached it by reflection (right). The radiosity solution (gonio-radiosity: \
                          patches, Monte Carlo form factors, one solution per light) lights the \
                          ceiling, the shadows and the walls the downlights miss; the renderer adds \
                          ρ/π × the indirect irradiance interpolated at the vertices."
                    .into(),
                facts,
            },
        })
    }
}

#[cfg(test)]
mod tests {
    use image::RgbImage;

    use super::super::shots::small_demo;

    /// Interreflections brighten the room at the same exposure, most where the direct light
    /// does not reach (the ceiling: the upper fifth of the picture), and the figure matches its
    /// committed golden reference (FLIP, gonio-golden; `UPDATE_GOLDEN=1` writes it).
    #[test]
    fn fig_indirect_brightens_the_ceiling_and_matches_its_golden_image() {
        let (root, demo) = small_demo();
        let fig = demo.figure("fig-indirect").unwrap();
        assert_eq!(fig.panels.len(), 3);
        let mean = |p: &RgbImage, rows: std::ops::Range<u32>| {
            let mut sum = 0.0;
            let mut n = 0.0;
            for y in rows {
                for x in 0..p.width() {
                    sum += f64::from(p.get_pixel(x, y)[1]);
                    n += 1.0;
                }
            }
            sum / n
        };
        let (direct, with) = (&fig.panels[0], &fig.panels[1]);
        let h = direct.height();
        let all = 0..h;
        assert!(
            mean(with, all.clone()) > mean(direct, all),
            "brighter overall"
        );
        let top = 0..h / 5;
        let (d, w) = (mean(direct, top.clone()), mean(with, top));
        assert!(w > d + 20.0, "the ceiling lights up: {d:.1} → {w:.1}");
        let reference = root.join("fixtures/golden/demo-indirect/reference.png");
        match gonio_golden::Golden::new(&reference).check(&fig.image) {
            Ok(gonio_golden::Outcome::Matched { .. }) => {}
            Ok(gonio_golden::Outcome::Written { reference }) => {
                eprintln!("UPDATE_GOLDEN: wrote {}", reference.display())
            }
            Err(e) => panic!("{e}"),
        }
    }
}
