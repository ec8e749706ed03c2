//! `gonio view SCENE.toml` and `gonio preview FILE`: the interactive viewer (crate `gonio-view`).
//!
//! These are thin: parse the options, run the window, map errors to exit codes (2 for bad input
//! such as a broken scene or an unreadable LDT, 1 for the machine: no display, no adapter).

use std::path::PathBuf;
use std::sync::Arc;

use gonio_view::{Launch, Logger, Options};

use crate::Failure;
use crate::options::{LookArgs, check_extension, refuse_overwriting_inputs};

/// Options shared by `view` and `preview`.
#[derive(Debug, Clone, Default, clap::Args)]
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
    /// A luminaire catalogue made by `gonio catalogue index`: the panel lists the five
    /// luminaires nearest the light's distribution; a click swaps one in (Ctrl+S in `view`
    /// writes it as `photometry`).
    #[arg(long, value_name = "lights.sqlite")]
    pub catalogue: Option<PathBuf>,
    /// How the scene is shown at the start (shared with `gonio render`).
    #[command(flatten)]
    pub look: LookArgs,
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
    /// Scale the distribution so its total flux is this many lumens (instead of its candela
    /// scale), on every reload.
    #[arg(long, value_name = "LM")]
    pub lumens: Option<f64>,
    /// Draw the layout's guide (θ rings, φ spokes, the rim) over the LDT image in the panel.
    #[arg(long)]
    pub guide: bool,
    /// The options shared with `view`.
    #[command(flatten)]
    pub common: Common,
}

impl From<gonio_view::Error> for Failure {
    fn from(e: gonio_view::Error) -> Failure {
        Failure::of(e.is_bad_input(), &e)
    }
}

fn check(common: &Common) -> Result<Options, Failure> {
    if let Some(p) = &common.screenshot {
        check_extension(p, "png", "--screenshot")?;
    }
    if common.frames == Some(0) {
        return Err(Failure::BadInput(
            "--frames 0: expected at least 1 frame".into(),
        ));
    }
    let look = &common.look;
    Ok(Options {
        exposure: look.exposure()?,
        shading: look.shading(),
        tone_curve: look.tone(),
        false_colour: look.false_colour,
        no_shadows: look.no_shadows,
        no_indirect: look.no_indirect,
        frames: common.frames,
        screenshot: common.screenshot.clone(),
        no_ui: common.no_ui,
        width: look.width,
        height: look.height,
        ldt_size: look.ldt_size()?,
        catalogue: common.catalogue.clone(),
        log: None,
        guide: false,
        lumens: None,
    })
}

fn run(launch: Launch, common: &Common, log: &mut dyn FnMut(String)) -> Result<(), Failure> {
    run_with(launch, common, log, |_| {})
}

/// [`run`] with options only one of the two commands has set by `extra`.
fn run_with(
    launch: Launch,
    common: &Common,
    log: &mut dyn FnMut(String),
    extra: impl FnOnce(&mut Options),
) -> Result<(), Failure> {
    let mut options = check(common)?;
    extra(&mut options);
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
    if let Some(s) = &options.screenshot {
        let mut inputs = vec![input];
        inputs.extend(options.catalogue.clone());
        refuse_overwriting_inputs(s, &inputs)?;
    }
    let report = gonio_view::run(launch, options)?;
    if common.verbose {
        log(format!("adapter: {}", report.adapter));
        log(format!("{} frames", report.frames));
        for p in &report.written {
            log(format!("wrote {}", p.display()));
        }
        for line in report.grids.iter().chain(&report.catalogue) {
            log(line.clone());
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
    if let Some(lm) = args.lumens.filter(|lm| !(lm.is_finite() && *lm > 0.0)) {
        return Err(Failure::BadInput(format!(
            "--lumens {lm}: expected a finite number of lumens > 0"
        )));
    }
    let extra = |o: &mut Options| {
        o.guide = args.guide;
        o.lumens = args.lumens;
    };
    run_with(Launch::Preview(args.file.clone()), &args.common, log, extra)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_options_are_bad_input() {
        let c = Common {
            screenshot: Some("x.jpg".into()),
            ..Default::default()
        };
        assert_eq!(check(&c).unwrap_err().exit_code(), 2);
        let c = Common {
            frames: Some(0),
            ..Default::default()
        };
        assert_eq!(check(&c).unwrap_err().exit_code(), 2);
        let mut c = Common::default();
        c.look.ldt_size = Some(1);
        assert_eq!(check(&c).unwrap_err().exit_code(), 2);
        c.look.ldt_size = None;
        c.look.exposure = Some("-2.5".into());
        assert_eq!(
            check(&c).unwrap().exposure,
            Some(gonio_render::Exposure::Ev100(-2.5))
        );
        assert!(check(&Common::default()).is_ok());
    }

    #[test]
    fn bad_files_fail_before_any_window_with_exit_code_2() {
        // Loading comes first, so this needs no display.
        let args = ViewArgs {
            scene: "/nonexistent/scene.toml".into(),
            common: Common::default(),
        };
        let f = view(&args, &mut |_| {}).unwrap_err();
        assert_eq!(f.exit_code(), 2, "{f:?}");
        assert!(f.message().contains("/nonexistent/scene.toml"), "{f:?}");
        let dir = tempfile::tempdir().unwrap();
        let ldt = dir.path().join("broken.exr");
        std::fs::write(&ldt, b"not an exr").unwrap();
        let f = preview(
            &PreviewArgs {
                file: ldt,
                lumens: None,
                guide: false,
                common: Common::default(),
            },
            &mut |_| {},
        )
        .unwrap_err();
        assert_eq!(f.exit_code(), 2, "{f:?}");
        assert!(f.message().contains("broken.exr"), "{f:?}");
    }

    #[test]
    fn a_missing_or_corrupt_catalogue_is_bad_input_naming_it() {
        // The catalogue is opened before anything else, so this needs no display either.
        let good = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../fixtures/scenes/test-room/downlight.ies");
        let dir = tempfile::tempdir().unwrap();
        let text = dir.path().join("notes.sqlite");
        std::fs::write(
            &text,
            "these are notes, not a database, written to be long enough",
        )
        .unwrap();
        let gone = dir.path().join("gone.sqlite");
        for (catalogue, says) in [
            (&gone, "cannot open the catalogue"),
            (&text, "not an SQLite database"),
        ] {
            let f = preview(
                &PreviewArgs {
                    file: good.clone(),
                    lumens: None,
                    guide: false,
                    common: Common {
                        catalogue: Some(catalogue.clone()),
                        ..Default::default()
                    },
                },
                &mut |_| {},
            )
            .unwrap_err();
            assert_eq!(f.exit_code(), 2, "{f:?}");
            let m = f.message();
            assert!(
                m.contains(&catalogue.display().to_string()) && m.contains(says),
                "{m}"
            );
        }
        assert_eq!(
            std::fs::read_to_string(&text).unwrap(),
            "these are notes, not a database, written to be long enough",
            "left alone"
        );
    }
}
