//! `gonio view SCENE.toml` and `gonio preview FILE`: the interactive viewer (crate `gonio-view`).
//!
//! These are thin: parse the options, run the window, map errors to exit codes (2 for bad input
//! such as a broken scene or an unreadable LDT, 1 for the machine: no display, no adapter).

use std::path::PathBuf;

use std::sync::Arc;

use gonio_view::{Launch, Logger, Options};

/// Options shared by `view` and `preview`.
#[derive(Debug, Clone, clap::Args)]
pub struct Common {
    /// Draw N frames, then exit (for tests and scripts).
    #[arg(long, value_name = "N")]
    pub frames: Option<u64>,
    /// Write the 3D view to this PNG after the last of --frames; without --frames, every time
    /// the view is redrawn (a script can watch a running viewer).
    #[arg(long, value_name = "OUT.png")]
    pub screenshot: Option<PathBuf>,
    /// Hide the panel: the window shows the 3D view alone (F1 toggles it).
    #[arg(long)]
    pub no_ui: bool,
    /// Viewport width in pixels (default: the scene's; alone, the height keeps the aspect ratio).
    #[arg(long)]
    pub width: Option<u32>,
    /// Viewport height in pixels (default: the scene's; alone, the width keeps the aspect ratio).
    #[arg(long)]
    pub height: Option<u32>,
    /// Side of the LDT texture array (default: the scene's, else 512).
    #[arg(long, value_name = "N")]
    pub ldt_size: Option<u32>,
    /// Start with this exposure: an EV100 number or `auto` (default: the scene's).
    #[arg(long, value_name = "EV|auto", allow_hyphen_values = true)]
    pub exposure: Option<String>,
    /// Start with this shading model (default: the scene's).
    #[arg(long, value_parser = ["physical", "paper", "point"])]
    pub shading: Option<String>,
    /// Start with this tone curve (default: the scene's).
    #[arg(long, value_parser = ["aces", "agx"])]
    pub tone: Option<String>,
    /// Start in the false-colour illuminance view (lux bands and legend).
    #[arg(long, alias = "false-color")]
    pub false_colour: bool,
    /// Print the adapter and what was written.
    #[arg(short, long)]
    pub verbose: bool,
}

/// Arguments of `gonio view`.
#[derive(Debug, Clone, clap::Args)]
pub struct ViewArgs {
    /// The scene file (TOML).
    pub scene: PathBuf,
    /// The options shared with `preview`.
    #[command(flatten)]
    pub common: Common,
}

/// Arguments of `gonio preview`.
#[derive(Debug, Clone, clap::Args)]
pub struct PreviewArgs {
    /// The distribution to preview: an LDT image (.hdr, .exr, .png) or an IES file. It is
    /// watched and reloaded on every save.
    pub file: PathBuf,
    /// The options shared with `view`.
    #[command(flatten)]
    pub common: Common,
}

/// Why the viewer failed: the message and the exit code (2 bad input, 1 other failures).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Failure {
    /// For stderr.
    pub message: String,
    /// The process exit code.
    pub code: u8,
}

fn check(common: &Common) -> Result<Options, Failure> {
    let bad = |message: String| Failure { message, code: 2 };
    if let Some(p) = &common.screenshot {
        let ok = p
            .extension()
            .and_then(|e| e.to_str())
            .is_some_and(|e| e.eq_ignore_ascii_case("png"));
        if !ok {
            return Err(bad(format!(
                "--screenshot {}: expected a .png file name",
                p.display()
            )));
        }
    }
    if common.frames == Some(0) {
        return Err(bad("--frames 0: expected at least 1 frame".into()));
    }
    if let Some(n) = common.ldt_size
        && !(2..=8192).contains(&n)
    {
        return Err(bad(format!("--ldt-size {n}: expected 2..=8192")));
    }
    let exposure = match common.exposure.as_deref() {
        None => None,
        Some("auto") => Some(gonio_render::Exposure::Auto),
        Some(v) => match v.parse::<f64>() {
            Ok(x) if x.is_finite() => Some(gonio_render::Exposure::Ev100(x)),
            _ => {
                return Err(bad(format!(
                    "--exposure {v}: expected a number (EV100) or auto"
                )));
            }
        },
    };
    Ok(Options {
        exposure,
        shading: common
            .shading
            .as_deref()
            .and_then(gonio_render::Shading::from_name),
        tone_curve: common
            .tone
            .as_deref()
            .and_then(gonio_render::ToneCurve::from_name),
        false_colour: common.false_colour,
        frames: common.frames,
        screenshot: common.screenshot.clone(),
        no_ui: common.no_ui,
        width: common.width,
        height: common.height,
        ldt_size: common.ldt_size,
        log: None,
    })
}

fn run(launch: Launch, common: &Common, log: &mut dyn FnMut(String)) -> Result<(), Failure> {
    let mut options = check(common)?;
    // Reloads, failed reloads and saves are reported on stderr as they happen.
    let name = match &launch {
        Launch::Scene(_) => "view",
        Launch::Preview(_) => "preview",
    };
    options.log = Some(Logger(Arc::new(move |line: &str| {
        #[allow(clippy::print_stderr)]
        {
            eprintln!("gonio {name}: {line}");
        }
    })));
    // Refuse to overwrite an input with the screenshot before opening anything.
    let input = match &launch {
        Launch::Scene(p) | Launch::Preview(p) => p.clone(),
    };
    if let Some(s) = &options.screenshot
        && let (Ok(a), Ok(b)) = (std::fs::canonicalize(s), std::fs::canonicalize(&input))
        && a == b
    {
        return Err(Failure {
            message: format!("{}: refusing to overwrite an input file", s.display()),
            code: 2,
        });
    }
    let report = gonio_view::run(launch, options).map_err(|e| Failure {
        code: if e.is_bad_input() { 2 } else { 1 },
        message: e.to_string(),
    })?;
    if common.verbose {
        log(format!("adapter: {}", report.adapter));
        log(format!("{} frames", report.frames));
        for p in &report.written {
            log(format!("wrote {}", p.display()));
        }
    }
    Ok(())
}

/// Runs `gonio view`.
pub fn view(args: &ViewArgs, log: &mut dyn FnMut(String)) -> Result<(), Failure> {
    run(Launch::Scene(args.scene.clone()), &args.common, log)
}

/// Runs `gonio preview`.
pub fn preview(args: &PreviewArgs, log: &mut dyn FnMut(String)) -> Result<(), Failure> {
    run(Launch::Preview(args.file.clone()), &args.common, log)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn common() -> Common {
        Common {
            frames: None,
            screenshot: None,
            no_ui: false,
            width: None,
            height: None,
            ldt_size: None,
            exposure: None,
            shading: None,
            tone: None,
            false_colour: false,
            verbose: false,
        }
    }

    #[test]
    fn bad_options_are_bad_input() {
        let mut c = common();
        c.screenshot = Some("x.jpg".into());
        assert_eq!(check(&c).unwrap_err().code, 2);
        let mut c = common();
        c.frames = Some(0);
        assert_eq!(check(&c).unwrap_err().code, 2);
        let mut c = common();
        c.ldt_size = Some(1);
        assert_eq!(check(&c).unwrap_err().code, 2);
        let mut c = common();
        c.exposure = Some("bright".into());
        assert_eq!(check(&c).unwrap_err().code, 2);
        c.exposure = Some("-2.5".into());
        assert_eq!(
            check(&c).unwrap().exposure,
            Some(gonio_render::Exposure::Ev100(-2.5))
        );
        assert!(check(&common()).is_ok());
    }

    #[test]
    fn bad_files_fail_before_any_window_with_exit_code_2() {
        // Loading comes first, so this needs no display.
        let args = ViewArgs {
            scene: "/nonexistent/scene.toml".into(),
            common: common(),
        };
        let f = view(&args, &mut |_| {}).unwrap_err();
        assert_eq!(f.code, 2, "{}", f.message);
        assert!(
            f.message.contains("/nonexistent/scene.toml"),
            "{}",
            f.message
        );
        let dir = tempfile::tempdir().unwrap();
        let ldt = dir.path().join("broken.exr");
        std::fs::write(&ldt, b"not an exr").unwrap();
        let f = preview(
            &PreviewArgs {
                file: ldt,
                common: common(),
            },
            &mut |_| {},
        )
        .unwrap_err();
        assert_eq!(f.code, 2, "{}", f.message);
        assert!(f.message.contains("broken.exr"), "{}", f.message);
    }
}
