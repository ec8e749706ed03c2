//! `gonio render SCENE.toml -o out.png`: renders a scene file offscreen.
//!
//! Reads the scene and everything it refers to (paths relative to the scene file), renders with
//! `gonio-render` on any wgpu adapter, and writes the tone-mapped PNG plus, on request, the
//! linear luminance (cd/m²) and illuminance (lux) as OpenEXR. Every file is written atomically
//! (a temporary file in the same folder, then a rename) and an input is never overwritten.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use gonio_files::FsAssets;
use gonio_render::{
    BakeCache, FalseColour, FrameSettings, GpuOptions, LoadStep, OutputSettings, Renderer, Scene,
};

use crate::options::{LookArgs, check_extension, refuse_overwriting_inputs};

/// Arguments of `gonio render`.
#[derive(Debug, Clone, clap::Args)]
pub struct Args {
    /// The scene file (TOML).
    pub scene: PathBuf,
    /// The tone-mapped image to write (.png).
    #[arg(short, long, value_name = "OUT.png")]
    pub output: PathBuf,
    /// Also write the linear luminance in cd/m² (.exr).
    #[arg(long, value_name = "OUT.exr")]
    pub hdr: Option<PathBuf>,
    /// Also write the illuminance at the visible surfaces in lux (.exr): direct plus
    /// interreflections, or direct only with `--no-indirect`.
    #[arg(long, value_name = "LUX.exr")]
    pub illuminance: Option<PathBuf>,
    /// How the scene is shown (shared with `gonio view`).
    #[command(flatten)]
    pub look: LookArgs,
    /// Top of the false-colour scale in lux (default: the brightest pixel, rounded up).
    #[arg(long, value_name = "LUX")]
    pub max_lux: Option<f64>,
    /// Switch a light on or off by name; repeatable.
    #[arg(long = "light", value_name = "NAME=on|off")]
    pub lights: Vec<String>,
    /// Print the adapter, timings and exposure.
    #[arg(short, long)]
    pub verbose: bool,
}

pub use crate::Failure;

impl From<gonio_render::Error> for Failure {
    fn from(e: gonio_render::Error) -> Failure {
        Failure::of(e.is_bad_input(), &e)
    }
}

impl From<gonio_scene::Error> for Failure {
    fn from(e: gonio_scene::Error) -> Failure {
        Failure::of(e.is_bad_input(), &e)
    }
}

/// What was rendered and written.
#[derive(Debug, Clone)]
pub struct Outcome {
    /// The files written.
    pub written: Vec<PathBuf>,
    /// The exposure used (EV100).
    pub ev100: f64,
}

/// Renders as `args` say. `log` receives warnings and, with `--verbose`, progress lines.
pub fn run(args: &Args, log: &mut dyn FnMut(String)) -> Result<Outcome, Failure> {
    check_extension(&args.output, "png", "-o")?;
    if let Some(p) = &args.hdr {
        check_extension(p, "exr", "--hdr")?;
    }
    if let Some(p) = &args.illuminance {
        check_extension(p, "exr", "--illuminance")?;
    }
    let look = &args.look;
    let (exposure, ldt_size) = (look.exposure()?, look.ldt_size()?);
    if let Some(m) = args.max_lux
        && !(m.is_finite() && m > 0.0)
    {
        return Err(Failure::BadInput(format!(
            "--max-lux {m}: expected lux > 0"
        )));
    }
    let started = Instant::now();
    let (text, file_name) = crate::options::read_scene(&args.scene)?;
    let assets = FsAssets::beside(&args.scene);
    let mut desc = gonio_render::parse_scene(&text, &file_name)?;
    if let Some(n) = ldt_size {
        desc.render.ldt_size = n;
    }
    // A load that has taken over a second says which file it is at, at most once a second
    // (many IES files baked at a large ldt_size, a large OBJ), whether or not --verbose.
    let mut shown: Option<Instant> = None;
    let mut progress = |step: LoadStep<'_>| {
        let now = Instant::now();
        let second = Duration::from_secs(1);
        if now - started > second && shown.is_none_or(|t| now - t >= second) {
            shown = Some(now);
            log(format!(
                "loading {} {} of {}: {}",
                step.what,
                step.index + 1,
                step.of,
                step.path.display()
            ));
        }
    };
    let mut scene = Scene::from_desc_observed(
        desc,
        &file_name,
        &assets,
        &mut BakeCache::new(),
        &mut progress,
    )?;
    for w in &scene.warnings {
        log(format!("warning: {w}"));
    }
    let (width, height) = scene.desc.render.size_for(look.width, look.height)?;
    for spec in &args.lights {
        let (name, state) = spec.split_once('=').ok_or_else(|| {
            Failure::BadInput(format!("--light {spec}: expected NAME=on or NAME=off"))
        })?;
        let on = match state {
            "on" => true,
            "off" => false,
            _ => {
                return Err(Failure::BadInput(format!(
                    "--light {spec}: expected NAME=on or NAME=off"
                )));
            }
        };
        let k = scene.light_index(name).ok_or_else(|| {
            let names: Vec<&str> = scene.lights.iter().map(|l| l.name.as_str()).collect();
            Failure::BadInput(format!(
                "--light {spec}: no light named \"{name}\"; the scene has: {}",
                names.join(", ")
            ))
        })?;
        scene.lights[k].enabled = on;
    }
    if look.no_shadows {
        scene.desc.render.shadows = false;
    }
    if look.no_indirect {
        scene.desc.render.indirect = false;
    }
    let mut frame = FrameSettings::from_desc(&scene.desc);
    if let Some(s) = look.shading() {
        frame.shading = s;
    }
    let mut output = OutputSettings::from_render(&scene.desc.render);
    output.width = width;
    output.height = height;
    if let Some(e) = exposure {
        output.exposure = e;
    }
    if let Some(t) = look.tone() {
        output.tone_curve = t;
    }
    if look.false_colour {
        output.false_colour = Some(FalseColour {
            max_lux: args.max_lux,
            ..Default::default()
        });
    }
    // Refuse to overwrite an input before doing the work.
    let outputs: Vec<&PathBuf> = std::iter::once(&args.output)
        .chain(&args.hdr)
        .chain(&args.illuminance)
        .collect();
    let mut inputs = assets.files_read();
    inputs.push(args.scene.clone());
    for out in outputs {
        refuse_overwriting_inputs(out, &inputs)?;
    }
    // Interreflections: the solution is computed on the CPU; the renderer draws the scene's
    // triangles unshared and adds the indirect irradiance interpolated over the patch grid.
    let indirect = if scene.desc.render.indirect {
        let ind = crate::indirect::prepare(&scene, None, args.verbose, log)?;
        if let Some(ind) = &ind {
            scene.mesh = ind.mesh().clone();
        }
        ind
    } else {
        None
    };
    let loaded = started.elapsed();

    let renderer = Renderer::new(&GpuOptions::default())?;
    if args.verbose {
        log(format!("adapter: {}", renderer.adapter_summary()));
        log(format!(
            "scene: {} triangles, {} lights ({} on), {} LDTs at {}², loaded in {:.2} s",
            scene.mesh.triangle_count(),
            scene.lights.len(),
            scene.lights.iter().filter(|l| l.enabled).count(),
            scene.ldts.len(),
            scene.desc.render.ldt_size,
            loaded.as_secs_f64()
        ));
    }
    let t = Instant::now();
    let mut gpu = renderer.upload(&scene, scene.desc.render.ldt_size)?;
    if let Some(ind) = &indirect {
        gpu.set_indirect_map(&renderer, &ind.map())?;
        gpu.set_indirect(&renderer, &ind.vertex_irradiance(&scene.lights))?;
    }
    // E.g. the shadow budget left lights unshadowed: named, with the key that raises it.
    for w in gpu.warnings() {
        log(format!("warning: {w}"));
    }
    if args.verbose && frame.shadows {
        log(shadow_summary(&gpu, &scene));
    }
    let image = renderer.render_image(&gpu, &frame, &output)?;
    if args.verbose {
        log(cluster_summary(&gpu, scene.lights.len()));
        log(format!(
            "rendered {width}×{height} ({} shading) in {:.2} s, exposure EV100 {:.2}",
            frame.shading.name(),
            t.elapsed().as_secs_f64(),
            image.ev100
        ));
    }
    let mut written = Vec::new();
    let mut write =
        |path: &Path, bytes: Result<Vec<u8>, gonio_scene::Error>| -> Result<(), Failure> {
            gonio_files::write_atomic(path, &bytes?).map_err(|e| Failure::Failed(e.to_string()))?;
            written.push(path.to_path_buf());
            Ok(())
        };
    write(
        &args.output,
        gonio_render::encode_png(width, height, &image.rgba8),
    )?;
    if let Some(p) = &args.hdr {
        write(p, gonio_render::encode_exr(&image.luminance))?;
    }
    if let Some(p) = &args.illuminance {
        write(p, gonio_render::encode_exr(&image.illuminance))?;
    }
    if args.verbose {
        for p in &written {
            log(format!("wrote {}", p.display()));
        }
    }
    Ok(Outcome {
        written,
        ev100: image.ev100,
    })
}

/// The `--verbose` line on the clustered light lists of the frame just rendered: whether they
/// were used, their tolerance, the cut (or list) sizes on average and at most, how many
/// clusters shade every light (and why), and the time to make them.
fn cluster_summary(gpu: &gonio_render::GpuScene, lights: usize) -> String {
    let s = gpu.cluster_stats();
    if !s.enabled {
        return format!(
            "clusters: off (cull_lux = {} lx{}): every pixel shades all {lights} lights",
            s.cull_lux,
            if s.cull_lux > 0.0 {
                ", but no perspective view or no lit geometry"
            } else {
                ""
            }
        );
    }
    let every = s.dense + s.overflowed;
    let count = gonio_render::gpu::clusters::CLUSTER_COUNT;
    let mean = (s.indices + lights * every) as f64 / count as f64;
    let made = if s.tolerance > 0.0 {
        format!(
            "light-tree cuts within {} lx + {} % of each pixel's lux in {} clusters (the others \
             shade their exact list: a cut must hold at most {} of its entries to pay): {:.1} \
             entries per cut or list on average, at most {}",
            s.cull_lux,
            s.tolerance * 100.0,
            s.cuts,
            gonio_render::gpu::clusters::CUT_SHARE,
            s.mean_lights,
            s.max_lights
        )
    } else {
        format!(
            "lists exact to {} lx: {:.1} lights per list on average, at most {}",
            s.cull_lux, s.mean_lights, s.max_lights
        )
    };
    let drawn = if s.every_light {
        "; the lists save next to nothing here, so the frame reads none and shades every light"
    } else {
        ""
    };
    format!(
        "clusters: {count} per view, {made}; {mean:.1} of {lights} lights shaded per cluster; \
         {every} clusters shade every light ({} dense, {} over the list buffer); made in \
         {:.1} ms{drawn}",
        s.dense, s.overflowed, s.assign_ms
    )
}

/// The `--verbose` line on the shadow atlas: how many lights have maps, at which sizes, how
/// much memory, and whether the budget stepped sizes down from the one asked for.
fn shadow_summary(gpu: &gonio_render::GpuScene, scene: &Scene) -> String {
    let sizes = gpu.shadow_map_sizes();
    let mut by_size: Vec<(u32, usize)> = Vec::new();
    for &s in sizes.iter().filter(|&&s| s > 0) {
        match by_size.iter_mut().find(|(t, _)| *t == s) {
            Some((_, n)) => *n += 1,
            None => by_size.push((s, 1)),
        }
    }
    by_size.sort_by_key(|&(s, _)| std::cmp::Reverse(s));
    let listed: Vec<String> = by_size
        .iter()
        .map(|(s, n)| format!("{n} at {s}²"))
        .collect();
    let asked = gpu.requested_shadow_map_size();
    format!(
        "shadows: {} of {} lights mapped ({}), atlas {} MiB{}",
        sizes.iter().filter(|&&s| s > 0).count(),
        scene.lights.len(),
        if listed.is_empty() {
            "none".to_string()
        } else {
            listed.join(", ")
        },
        gpu.shadow_atlas_bytes() >> 20,
        if gpu.shadow_map_size() < asked {
            format!(
                "; stepped down from {asked}² to fit shadow_budget_mb = {} (raise it, or set \
                 shadows = false on some lights, for sharper shadows)",
                scene.desc.render.shadow_budget_mb
            )
        } else {
            String::new()
        }
    )
}
