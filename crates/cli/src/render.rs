//! `gonio render SCENE.toml -o out.png`: renders a scene file offscreen.
//!
//! Reads the scene and everything it refers to (paths relative to the scene file), renders with
//! `gonio-render` on any wgpu adapter, and writes the tone-mapped PNG plus, on request, the
//! linear luminance (cd/m²) and illuminance (lux) as OpenEXR. Every file is written atomically
//! (a temporary file in the same folder, then a rename) and an input is never overwritten.

use std::cell::RefCell;
use std::path::{Path, PathBuf};
use std::time::Instant;

use gonio_render::{
    AssetReader, Exposure, FalseColour, FrameSettings, GpuOptions, OutputSettings, Renderer, Scene,
    Shading, ToneCurve,
};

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
    /// Also write the direct illuminance at the visible surfaces in lux (.exr).
    #[arg(long, value_name = "LUX.exr")]
    pub illuminance: Option<PathBuf>,
    /// Image width in pixels (default: the scene's; alone, the height keeps the aspect ratio).
    #[arg(long)]
    pub width: Option<u32>,
    /// Image height in pixels (default: the scene's; alone, the width keeps the aspect ratio).
    #[arg(long)]
    pub height: Option<u32>,
    /// Exposure: an EV100 number or `auto` (default: the scene's).
    #[arg(long, value_name = "EV|auto", allow_hyphen_values = true)]
    pub exposure: Option<String>,
    /// Shading model (default: the scene's).
    #[arg(long, value_parser = ["physical", "paper", "point"])]
    pub shading: Option<String>,
    /// Tone curve (default: the scene's, else ACES).
    #[arg(long, value_parser = ["aces", "agx"])]
    pub tone: Option<String>,
    /// Write illuminance as labelled false-colour bands (lux) instead of the picture.
    #[arg(long, alias = "false-color")]
    pub false_colour: bool,
    /// Top of the false-colour scale in lux (default: the brightest pixel, rounded up).
    #[arg(long, value_name = "LUX")]
    pub max_lux: Option<f64>,
    /// Switch a light on or off by name; repeatable.
    #[arg(long = "light", value_name = "NAME=on|off")]
    pub lights: Vec<String>,
    /// Side of the LDT texture array (default: the scene's, else 512).
    #[arg(long, value_name = "N")]
    pub ldt_size: Option<u32>,
    /// Print the adapter, timings and exposure.
    #[arg(short, long)]
    pub verbose: bool,
}

pub use crate::Failure;

impl From<gonio_render::Error> for Failure {
    fn from(e: gonio_render::Error) -> Failure {
        if e.is_bad_input() {
            Failure::BadInput(e.to_string())
        } else {
            Failure::Failed(e.to_string())
        }
    }
}

/// Reads scene assets from the folder of the scene file, remembering what it read so that no
/// output can overwrite an input.
pub struct FsAssets {
    root: PathBuf,
    read: RefCell<Vec<PathBuf>>,
}

impl FsAssets {
    /// Assets relative to `root` (the scene file's folder).
    pub fn new(root: impl Into<PathBuf>) -> FsAssets {
        FsAssets {
            root: root.into(),
            read: RefCell::new(Vec::new()),
        }
    }
    /// The files read so far, as resolved paths.
    pub fn files_read(&self) -> Vec<PathBuf> {
        self.read.borrow().clone()
    }
}

impl AssetReader for FsAssets {
    fn read(&self, path: &Path) -> std::io::Result<Vec<u8>> {
        let full = self.root.join(path);
        let bytes = std::fs::read(&full)?;
        self.read.borrow_mut().push(full);
        Ok(bytes)
    }
    fn display(&self, path: &Path) -> String {
        self.root.join(path).display().to_string()
    }
}

/// Writes `bytes` to `path` atomically: a temporary file in the same folder, then a rename.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = dir.join(format!(".{name}.{}.tmp", std::process::id()));
    let result = std::fs::write(&tmp, bytes).and_then(|_| std::fs::rename(&tmp, path));
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

fn same_file(a: &Path, b: &Path) -> bool {
    match (std::fs::canonicalize(a), std::fs::canonicalize(b)) {
        (Ok(x), Ok(y)) => x == y,
        _ => false,
    }
}

fn check_extension(path: &Path, ext: &str, flag: &str) -> Result<(), Failure> {
    let ok = path
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case(ext));
    if ok {
        Ok(())
    } else {
        Err(Failure::BadInput(format!(
            "{flag} {}: expected a .{ext} file name",
            path.display()
        )))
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
    let started = Instant::now();
    let text = std::fs::read_to_string(&args.scene).map_err(|e| {
        Failure::BadInput(format!(
            "{}: cannot read the scene file: {e}",
            args.scene.display()
        ))
    })?;
    let root = args
        .scene
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_default();
    let assets = FsAssets::new(root);
    let file_name = args.scene.display().to_string();
    let mut desc = gonio_render::parse_scene(&text, &file_name)?;
    if let Some(n) = args.ldt_size {
        if !(2..=8192).contains(&n) {
            return Err(Failure::BadInput(format!(
                "--ldt-size {n}: expected 2..=8192"
            )));
        }
        desc.render.ldt_size = n;
    }
    let mut scene = Scene::from_desc(desc, &file_name, &assets)?;
    for w in &scene.warnings {
        log(format!("warning: {w}"));
    }
    let (scene_w, scene_h) = (scene.desc.render.width, scene.desc.render.height);
    let (width, height) = match (args.width, args.height) {
        (Some(w), Some(h)) => (w, h),
        (Some(w), None) => (
            w,
            ((w as u64 * scene_h as u64 + scene_w as u64 / 2) / scene_w as u64).max(1) as u32,
        ),
        (None, Some(h)) => (
            ((h as u64 * scene_w as u64 + scene_h as u64 / 2) / scene_h as u64).max(1) as u32,
            h,
        ),
        (None, None) => (scene_w, scene_h),
    };
    if width == 0 || height == 0 || width > 8192 || height > 8192 {
        return Err(Failure::BadInput(format!(
            "image size {width}×{height}: expected 1..=8192 per side"
        )));
    }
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
    let mut frame = FrameSettings::from_desc(&scene.desc);
    if let Some(s) = &args.shading {
        frame.shading = Shading::from_name(s).unwrap_or_default();
    }
    let mut output = OutputSettings::from_render(&scene.desc.render);
    output.width = width;
    output.height = height;
    if let Some(e) = &args.exposure {
        output.exposure = match e.as_str() {
            "auto" => Exposure::Auto,
            v => match v.parse::<f64>() {
                Ok(x) if x.is_finite() => Exposure::Ev100(x),
                _ => {
                    return Err(Failure::BadInput(format!(
                        "--exposure {v}: expected a number (EV100) or auto"
                    )));
                }
            },
        };
    }
    if let Some(t) = &args.tone {
        output.tone_curve = ToneCurve::from_name(t).unwrap_or_default();
    }
    if let Some(m) = args.max_lux
        && !(m.is_finite() && m > 0.0)
    {
        return Err(Failure::BadInput(format!(
            "--max-lux {m}: expected lux > 0"
        )));
    }
    if args.false_colour {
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
    for out in &outputs {
        for input in std::iter::once(args.scene.clone()).chain(assets.files_read()) {
            if same_file(out, &input) {
                return Err(Failure::BadInput(format!(
                    "{}: refusing to overwrite an input file",
                    out.display()
                )));
            }
        }
    }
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
    let gpu = renderer.upload(&scene, scene.desc.render.ldt_size)?;
    let image = renderer.render_image(&gpu, &frame, &output)?;
    if args.verbose {
        log(format!(
            "rendered {width}×{height} ({} shading) in {:.2} s, exposure EV100 {:.2}",
            frame.shading.name(),
            t.elapsed().as_secs_f64(),
            image.ev100
        ));
    }
    let mut written = Vec::new();
    let mut write =
        |path: &Path, bytes: Result<Vec<u8>, gonio_render::Error>| -> Result<(), Failure> {
            let bytes = bytes?;
            write_atomic(path, &bytes)
                .map_err(|e| Failure::Failed(format!("{}: cannot write: {e}", path.display())))?;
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn atomic_writes_replace_the_file_and_leave_no_temporary() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("a.png");
        std::fs::write(&p, b"old").unwrap();
        write_atomic(&p, b"new").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"new");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }

    #[test]
    fn extensions_are_checked() {
        assert!(check_extension(Path::new("x.PNG"), "png", "-o").is_ok());
        assert_eq!(
            check_extension(Path::new("x.jpg"), "png", "-o")
                .unwrap_err()
                .exit_code(),
            2
        );
    }
}
