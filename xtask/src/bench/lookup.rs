//! The optimisation log: the LDT lookup from naive to shipped, one change per row, then the
//! alternatives that were tried, each timed on the paper's scene (`point` against `physical`).
//!
//! Every variant is the composed forward shader with textual edits ([`shader_variant`]): an edit
//! that no longer matches is an error, so the `--quick` test fails before the log can drift from
//! the shader it claims to vary; a test draws every variant and compares it with the shipped
//! picture.

use std::fmt::Write as _;

use anyhow::{Context, Result, bail};
use gonio_render::LdtStorage;
use serde::{Deserialize, Serialize};

use super::harness::markdown::Align::{Left as L, Right as R};
use super::harness::markdown::{Table, f2, f3};
use super::harness::{Bench, Gpu, Row};

/// One lookup variant timed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct VariantRow {
    /// Short name.
    pub variant: String,
    /// What changed from the row before (or what the alternative is).
    pub change: String,
    /// Whether this variant is what the renderer ships.
    pub shipped: bool,
    /// The measurement.
    #[serde(flatten)]
    pub row: Row,
}

/// One edit of the shipped shader's text.
struct Edit {
    find: &'static str,
    replace: &'static str,
}

/// The shipped lookup, by projection: `acos` once for θ, cos φ and sin φ as x/r and y/r.
const SHIPPED_THETA: &str = "let theta = acos(clamp(p.z, -1.0, 1.0));";

/// The naive lookup: θ by `acos`, φ by `atan2`, then `cos φ` and `sin φ` again.
const NAIVE_LDT_ST: &str = "fn ldt_st(p: vec3<f32>) -> vec2<f32> {
    let theta = acos(clamp(p.z, -1.0, 1.0));
    let phi = atan2(-p.y, p.x);
    let k = 0.5 * theta * INV_PI;
    return vec2<f32>(0.5 + k * cos(phi), 0.5 - k * sin(phi));
}";

/// The filter by hand: four `textureLoad`s and two lerps, clamp-to-edge, as the CPU sampler
/// (`Ldt::sample_st`) does it.
const MANUAL_BILINEAR: Edit = Edit {
    find: "let t = textureSampleLevel(ldts, ldt_sampler, st, l.layer, 0.0);",
    replace: "let size = vec2<i32>(textureDimensions(ldts));
            let pt = st * vec2<f32>(size) - 0.5;
            let p0 = floor(pt);
            let w = pt - p0;
            let lo = clamp(vec2<i32>(p0), vec2<i32>(0), size - 1);
            let hi = clamp(vec2<i32>(p0) + 1, vec2<i32>(0), size - 1);
            let t = mix(
                mix(textureLoad(ldts, lo, l.layer, 0), textureLoad(ldts, vec2<i32>(hi.x, lo.y), l.layer, 0), w.x),
                mix(textureLoad(ldts, vec2<i32>(lo.x, hi.y), l.layer, 0), textureLoad(ldts, hi, l.layer, 0), w.x),
                w.y,
            );",
};

/// The filter by hand from one `textureLoad` of an `LdtStorage::Corners` texel, which holds the
/// four texels the bilinear filter blends.
const CORNERS_BILINEAR: Edit = Edit {
    find: "let t = textureSampleLevel(ldts, ldt_sampler, st, l.layer, 0.0);",
    replace: "let dims = vec2<i32>(textureDimensions(ldts));
            let pt = st * vec2<f32>(dims - 1) - 0.5;
            let p0 = floor(pt);
            let w = pt - p0;
            let q = clamp(vec2<i32>(p0) + 1, vec2<i32>(0), dims - 1);
            let c4 = textureLoad(ldts, q, l.layer, 0);
            let t = vec4<f32>(mix(mix(c4.x, c4.y, w.x), mix(c4.z, c4.w, w.x), w.y));",
};

/// Diagnostic, not a lookup: the shipped lookup's arithmetic with the texture fetch replaced by a
/// constant that depends on the coordinates (so the arithmetic is not optimised away), to show
/// how much of the lookup's cost is the filtered fetch.
const NO_FETCH: Edit = Edit {
    find: "let t = textureSampleLevel(ldts, ldt_sampler, st, l.layer, 0.0);",
    replace: "let t = vec4<f32>(st.x + st.y);",
};

const NO_REACH_SKIP: Edit = Edit {
    find: "if p.z < l.cos_reach {",
    replace: "if false {",
};
const NO_FACING_SKIP: [Edit; 2] = [
    Edit {
        find: "let ndl = dot(n, dl);",
        replace: "let ndl = max(dot(n, dl), 0.0);",
    },
    Edit {
        find: "if ndl <= 0.0 {",
        replace: "if false {",
    },
];

/// The shipped shader with `edits` applied; an edit that no longer matches is an error, so the
/// variants cannot silently drift from the shader they claim to vary.
fn shader_variant(edits: &[&Edit], naive_lookup: bool) -> Result<String> {
    let mut wgsl = gonio_render::shaders::forward();
    for e in edits {
        if wgsl.matches(e.find).count() != 1 {
            bail!(
                "the forward shader changed: `{}` is no longer found once; update the lookup variants in xtask/src/bench/lookup.rs",
                e.find
            );
        }
        wgsl = wgsl.replace(e.find, e.replace);
    }
    if naive_lookup {
        let start = wgsl.find("fn ldt_st(").context(
            "the forward shader changed: no `fn ldt_st(`; update xtask/src/bench/lookup.rs",
        )?;
        let end = start
            + wgsl[start..]
                .find("\n}\n")
                .context("the forward shader: end of ldt_st not found")?
            + 2;
        wgsl.replace_range(start..end, NAIVE_LDT_ST);
    }
    // The variant must still be valid WGSL (naga says where if not).
    naga::front::wgsl::parse_str(&wgsl).map_err(|e| {
        anyhow::anyhow!("lookup variant does not parse: {}", e.emit_to_string(&wgsl))
    })?;
    Ok(wgsl)
}

/// θ by `atan2(r, cos θ)` instead of `acos`.
const ATAN2_THETA: Edit = Edit {
    find: SHIPPED_THETA,
    replace: "let theta = atan2(r, p.z);",
};

/// One row of the lookup log: (name, change, edits, naive lookup, storage, shipped).
type Variant = (
    &'static str,
    &'static str,
    Vec<&'static Edit>,
    bool,
    LdtStorage,
    bool,
);

/// The lookup from naive to shipped, one change per row, then alternatives (`alt`).
fn variants() -> Vec<Variant> {
    let [f0, f1] = &NO_FACING_SKIP;
    vec![
        (
            "naive",
            "θ = acos(S·d), φ = atan2(·), then cos φ, sin φ; every light sampled; RGBA16F array",
            vec![&NO_REACH_SKIP, f0, f1],
            true,
            LdtStorage::Rgba,
            false,
        ),
        (
            "projection",
            "cos φ, sin φ as the normalised projection on (O, O×S): no atan2, cos, sin",
            vec![&NO_REACH_SKIP, f0, f1],
            false,
            LdtStorage::Rgba,
            false,
        ),
        (
            "+ facing skip",
            "lights with N·D ≤ 0 skipped before any lookup (both modes)",
            vec![&NO_REACH_SKIP],
            false,
            LdtStorage::Rgba,
            false,
        ),
        (
            "+ reach skip",
            "lights skipped where cos θ is below the LDT's last non-zero texel (exact)",
            vec![],
            false,
            LdtStorage::Rgba,
            false,
        ),
        (
            "+ R16Float",
            "monochrome LDTs in a single-channel half-float array (shipped on GPUs)",
            vec![],
            false,
            LdtStorage::MonoF16,
            false,
        ),
        (
            "+ R32Float on software adapters",
            "the single channel as 32-bit floats where the adapter is a CPU: no half-float conversion per filtered texel (shipped)",
            vec![],
            false,
            LdtStorage::Auto,
            true,
        ),
        (
            "alt: corners",
            "one textureLoad of an RGBA32F texel holding the 2×2 footprint, filtered by hand (8× the memory of R16Float)",
            vec![&CORNERS_BILINEAR],
            false,
            LdtStorage::Corners,
            false,
        ),
        (
            "alt: θ = atan2(r, S·d)",
            "the shipped lookup with atan2(|d×S|, d·S) for θ instead of acos",
            vec![&ATAN2_THETA],
            false,
            LdtStorage::Auto,
            false,
        ),
        (
            "alt: manual bilinear",
            "the shipped lookup filtering by hand: 4 textureLoad + 3 mix instead of the sampler",
            vec![&MANUAL_BILINEAR],
            false,
            LdtStorage::Auto,
            false,
        ),
        (
            "alt: diagnostic, no fetch",
            "not a lookup: the shipped arithmetic with the texture fetch replaced by a constant (wrong \
             picture), to split the cost between the coordinates and the fetch",
            vec![&NO_FETCH],
            false,
            LdtStorage::Auto,
            false,
        ),
    ]
}

/// `scene` with every light a point source: the variants change the point lookup (`shade`),
/// and a luminous opening's area shader reads the distribution its own way (with `Corners`
/// storage it would read the wrong texels), so with openings a variant would time and draw
/// something else.
fn as_points(scene: &gonio_render::Scene) -> gonio_render::Scene {
    let mut points = scene.clone();
    for l in &mut points.lights {
        l.opening = gonio_render::Opening::Point;
    }
    points
}

/// Times the lookup from naive to shipped, one change per row, on the paper's scene at the
/// scaling tables' size, each variant on a renderer of its own.
pub fn run(b: &mut Bench) -> Result<Vec<VariantRow>> {
    let config = b.config;
    let scene = &as_points(b.paper_scene);
    let mut rows = Vec::new();
    for (name, change, edits, naive, storage, shipped) in variants() {
        let wgsl = shader_variant(&edits, naive)?;
        let gpu = Gpu::with_shader(&wgsl)?;
        let uploaded = gpu
            .renderer
            .upload_with(scene, config.fixed_ldt_size, storage)?;
        let row = gpu.measure(
            scene,
            &uploaded,
            config.scaling_size,
            config.warmup,
            config.scaling_frames,
        )?;
        b.say(&row.line(&format!("lookup {name}")));
        rows.push(VariantRow {
            variant: name.into(),
            change: change.into(),
            shipped,
            row,
        });
    }
    Ok(rows)
}

/// The report's section (none when the log was not run).
pub fn markdown(s: &mut String, rows: &[VariantRow]) {
    if rows.is_empty() {
        return;
    }
    let _ = writeln!(
        s,
        "## The lookup, one change at a time
"
    );
    let f = &rows[0].row;
    let _ = writeln!(
        s,
        "The paper's scene ({} triangles, {} lights, LDT {}) at {}×{}, {} timed frames per mode; \
         each row is the shipped shader with the later changes undone (`alt` rows are alternatives \
         to the shipped lookup, not steps).\n",
        f.triangles, f.lights, f.ldt_size, f.width, f.height, f.frames
    );
    let mut t = Table::new(
        s,
        &[
            ("variant", L),
            ("change", L),
            ("point ms", R),
            ("goniometric ms", R),
            ("ratio", R),
            ("paired ratio", R),
            ("goniometric vs previous", R),
        ],
    );
    let mut prev: Option<f64> = None;
    for v in rows {
        let delta = match prev {
            Some(p) if !v.variant.starts_with("alt") => {
                format!("{:+.1} %", 100.0 * (v.row.goniometric_ms / p - 1.0))
            }
            _ => String::new(),
        };
        let shipped = if v.shipped { " (shipped)" } else { "" };
        t.row(&[
            &format!("{}{shipped}", v.variant),
            &v.change,
            &f2(v.row.point_ms),
            &f2(v.row.goniometric_ms),
            &f3(v.row.ratio),
            &f3(v.row.pair_ratio),
            &delta,
        ]);
        if !v.variant.starts_with("alt") {
            prev = Some(v.row.goniometric_ms);
        }
    }
    t.end();
}

#[cfg(test)]
mod tests {
    use gonio_render::{FrameSettings, Shading};

    use super::*;
    use crate::bench::harness::scene::load_base_scene;

    /// Every variant that claims to be a lookup must draw the shipped picture (only how fast
    /// may differ), or the log would compare a wrong lookup; the diagnostic must not.
    #[test]
    fn every_lookup_variant_draws_the_shipped_picture() {
        let scene = as_points(&load_base_scene(&crate::workspace_root().unwrap()).unwrap());
        let frame = FrameSettings {
            camera: scene.desc.camera,
            shading: Shading::Physical,
            ambient_cd_m2: scene.desc.render.ambient_cd_m2,
            shadows: false,
        };
        let output = gonio_render::OutputSettings {
            width: 96,
            height: 54,
            exposure: gonio_render::Exposure::Ev100(0.0),
            tone_curve: gonio_render::ToneCurve::Aces,
            false_colour: None,
        };
        let draw = |wgsl: &str, storage| {
            let gpu = Gpu::with_shader(wgsl).unwrap();
            let uploaded = gpu.renderer.upload_with(&scene, 64, storage).unwrap();
            let image = gpu
                .renderer
                .render_image(&uploaded, &frame, &output)
                .unwrap();
            image.illuminance.pixels
        };
        let shipped = draw(&gonio_render::shaders::forward(), LdtStorage::Auto);
        let max = shipped.iter().map(|p| p[1]).fold(0.0f32, f32::max);
        assert!(max > 1.0, "the room is lit: {max}");
        for (name, _, edits, naive, storage, _) in variants() {
            let wgsl = shader_variant(&edits, naive).unwrap();
            let pixels = draw(&wgsl, storage);
            let worst = pixels
                .iter()
                .zip(&shipped)
                .map(|(p, q)| (p[1] - q[1]).abs() / max)
                .fold(0.0f32, f32::max);
            if name.contains("diagnostic") {
                assert!(worst > 0.05, "{name} should not be a picture: {worst}");
            } else {
                // Half-float texels and attachments, and a different filter arithmetic: a
                // few parts in a thousand of the brightest pixel.
                assert!(
                    worst < 5e-3,
                    "{name}: worst difference {worst} of the maximum"
                );
            }
        }
    }
}
