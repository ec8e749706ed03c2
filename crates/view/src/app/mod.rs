//! The window: winit event loop, wgpu surface, gonio-render's pipeline for the 3D view and egui
//! for the panel.
//!
//! Each frame the 3D view is rendered by `gonio_render::Renderer` into its HDR target at the
//! viewport's size, metered by the renderer's one policy (`Renderer::meter`, as `gonio render`
//! meters), and shown through the renderer's own display pass into an 8-bit texture
//! (`Rgba8Unorm`, sRGB-encoded by the shader). egui draws that texture into the window, with the
//! panel beside it; screenshots read the same texture back, so they are what the user sees. The
//! 3D view is redrawn only when something changed (an edit, the camera, a reload, a resize), so an
//! idle viewer costs nothing; `--frames N` draws N frames regardless and exits.
//!
//! One job per file: this module holds the public options, the viewer's state and [`run`] (load
//! before the window opens, run the loop, report); `window` opens the window, surface, renderer
//! and egui; `event_loop` answers winit's events; `frame` draws one frame (the panel, the 3D view
//! when something changed, egui into the window); `panel` carries out the panel's actions (save,
//! screenshots, the grids' results); `catalogue` keeps the catalogue's list and swaps its
//! hits in; `ldts` takes in changed light distributions (the previewed
//! file's reloads, a source picked in the panel, a catalogue hit picked or put back); `edits`
//! carries out the light list's edits (add, aim at, copy, delete, undo, redo); `fill` runs the
//! Fill button's search and applies its answer.

mod catalogue;
mod edits;
mod event_loop;
mod fill;
mod frame;
mod ldts;
mod panel;
mod window;

use std::path::PathBuf;
use std::sync::{Arc, OnceLock};
use std::time::Instant;

use gonio_render::ldt::Ldt;
use gonio_render::{Exposure, FrameSettings, GpuScene, LightSource, RenderTarget, Renderer, Scene};
use winit::event_loop::{EventLoop, EventLoopProxy};
use winit::window::Window;

use crate::camera::CameraController;
use crate::catalogue::{CataloguePanel, CatalogueWorker};
use crate::error::Error;
use crate::grid_view::GridsPanel;
use crate::grids::GridWorker;
use crate::polar::polar_curves;
use crate::session;
use crate::state::ViewState;
use crate::ui::{Look, Model, PreviewPanel};
use crate::watch::WatchedFile;
use gonio_files::folder_of;

/// What to open.
#[derive(Debug, Clone)]
pub enum Launch {
    /// `gonio view SCENE.toml`.
    Scene(PathBuf),
    /// `gonio preview FILE`: the test room lit by this LDT or IES file, reloaded on save.
    Preview(PathBuf),
}

/// Receives one-line messages about what the viewer did (reloads, failed reloads, saves), for the
/// caller to print; the library itself never prints.
#[derive(Clone)]
pub struct Logger(pub Arc<dyn Fn(&str) + Send + Sync>);

impl std::fmt::Debug for Logger {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Logger")
    }
}

/// Command-line options shared by `view` and `preview`.
#[derive(Debug, Clone, Default)]
pub struct Options {
    /// Draw this many frames, then exit.
    pub frames: Option<u64>,
    /// Write the 3D view to this PNG: after the last of `frames`, or, without `frames`, every
    /// time the 3D view is redrawn (so a script can watch a running viewer).
    pub screenshot: Option<PathBuf>,
    /// Hide the panel: the window is the 3D view alone.
    pub no_ui: bool,
    /// Viewport width override (default: the scene's render width).
    pub width: Option<u32>,
    /// Viewport height override.
    pub height: Option<u32>,
    /// Side of the LDT texture array (default: the scene's).
    pub ldt_size: Option<u32>,
    /// Start with this exposure instead of the scene's.
    pub exposure: Option<Exposure>,
    /// Start with this shading model instead of the scene's.
    pub shading: Option<gonio_render::Shading>,
    /// Start with this tone curve instead of the scene's.
    pub tone_curve: Option<gonio_render::ToneCurve>,
    /// Start in the false-colour illuminance view.
    pub false_colour: bool,
    /// Start with shadows off (whatever the scene's `[render] shadows` says).
    pub no_shadows: bool,
    /// Start with interreflections off (whatever the scene's `[render] indirect` says).
    pub no_indirect: bool,
    /// A catalogue made by `gonio catalogue index`: the panel lists its luminaires nearest the
    /// light's distribution and swaps one in on a click.
    pub catalogue: Option<PathBuf>,
    /// Where messages go.
    pub log: Option<Logger>,
    /// `gonio preview --guide`: the layout's guide over the LDT image in the panel.
    pub guide: bool,
    /// `gonio preview --lumens`: the previewed distribution scaled to this total flux.
    pub lumens: Option<f64>,
}

/// What a finished session did.
#[derive(Debug, Clone, Default)]
pub struct Report {
    /// The adapter used.
    pub adapter: String,
    /// Frames drawn.
    pub frames: u64,
    /// Files written (screenshots, saved scene).
    pub written: Vec<PathBuf>,
    /// The calculation grids' figures when the viewer closed, one line per grid (the newest
    /// results; with `--frames`, the viewer waits for the computation of the lights it ends on).
    pub grids: Vec<String>,
    /// With `--catalogue`, the newest list of nearest luminaires when the viewer closed, one
    /// line per hit (with `--frames`, the viewer waits for the search of the light it ends on).
    pub catalogue: Vec<String>,
}

/// Events from other threads.
#[derive(Debug, Clone, Copy)]
enum UserEvent {
    /// The watched file changed.
    FileChanged,
    /// The grid worker finished a computation.
    GridsComputed,
    /// The catalogue worker finished a search.
    CatalogueSearched,
    /// The fill's thread told a step.
    FillStep,
}

struct Gfx {
    window: Arc<Window>,
    surface: wgpu::Surface<'static>,
    config: wgpu::SurfaceConfiguration,
    renderer: Renderer,
    gpu: GpuScene,
    target: Option<RenderTarget>,
    view: Option<(wgpu::Texture, wgpu::TextureView)>,
    egui: egui_wgpu::Renderer,
    egui_state: egui_winit::State,
    ctx: egui::Context,
}

struct App {
    launch: Launch,
    options: Options,
    scene: Option<Scene>,
    ldts: Vec<Ldt>,
    size: (u32, u32),
    model: Model,
    frame: FrameSettings,
    ambient: f64,
    ldt_size: u32,
    watched: Option<WatchedFile<Ldt>>,
    proxy: EventLoopProxy<UserEvent>,
    gfx: Option<Gfx>,
    error: Option<Error>,
    report: Report,
    last_frame: Option<Instant>,
    need_3d: bool,
    frames_drawn: u64,
    close_warned: bool,
    backup_written: bool,
    animating: bool,
    /// The calculation grids' worker (scenes with `[[grid]]` tables only).
    grids: Option<GridWorker>,
    /// An LDT changed since the grids were last asked for.
    grid_ldts_stale: bool,
    /// Per LDT layer, the luminous area its file states (for the observers' glare).
    layer_areas: Vec<Option<gonio_calc::LuminousArea>>,
    /// The global shadow switch the GPU's lights were last written with.
    gpu_shadows: bool,
    /// The shadow budget's warning last shown (lights it left unshadowed), if any.
    shadow_warning: Option<String>,
    /// The newest indirect irradiance per grid point (kept while the view's switch is off).
    indirect_values: Option<Vec<[f32; 4]>>,
    /// Where those values lie on the uploaded mesh's triangles.
    indirect_map: Option<gonio_render::IndirectMap>,
    /// Whether the GPU holds `indirect_values` (else zeros).
    gpu_indirect: bool,
    /// Whether the GPU's lists are cuts at the switch's tolerance (else exact to cull_lux).
    gpu_fast: bool,
    /// The catalogue's search thread (`--catalogue` only).
    catalogue: Option<CatalogueWorker>,
    /// Undo and redo of the lights.
    history: crate::edit::history::History,
    /// Ctrl+S's writer, which remembers the tables of deleted lights and loaded arrays.
    writeback: crate::writeback_arrays::SceneWriter,
    /// The scene's triangles for the view's clicks (scenes only).
    picker: Option<crate::edit::picking::Picker>,
    /// The ids of the lights when the list last changed.
    list_ids: Vec<u64>,
    /// The Fill button's thread, started at its first press.
    fill_worker: Option<crate::fill::FillWorker>,
    /// The scene as loaded (its triangles not subdivided for the interreflections), for the
    /// Fill button's search (scenes with a field array only; the window takes `scene`).
    fill_base: Option<Box<Scene>>,
}

/// Opens the window and runs until it is closed (or `--frames` are drawn).
pub fn run(launch: Launch, options: Options) -> Result<Report, Error> {
    // Load everything before the window opens, so bad input fails fast and clearly (and without
    // needing a display).
    let waker: Arc<OnceLock<EventLoopProxy<UserEvent>>> = Arc::new(OnceLock::new());
    let mut grids = Vec::new();
    let mut observers = Vec::new();
    // The luminous area each distribution's file states, by LDT layer (the observers' glare).
    let mut layer_areas = Vec::new();
    // A bad catalogue is bad input, said before anything else is loaded.
    let catalogue = options
        .catalogue
        .as_deref()
        .map(gonio_catalogue::Catalogue::open)
        .transpose()?;
    let mut writeback = crate::writeback_arrays::SceneWriter::default();
    let (mut scene, watched, title, can_save) = match &launch {
        Launch::Scene(path) => {
            let (scene, text) = session::load_scene(path, options.ldt_size)?;
            grids = gonio_calc::parse_grids(&text, &path.display().to_string())?;
            observers = gonio_scene::desc::parse_observers(&text, &path.display().to_string())?;
            if !observers.is_empty() {
                layer_areas = gonio_calc::observers::layer_areas(
                    &scene,
                    &gonio_files::FsAssets::beside(path),
                );
            }
            writeback = crate::writeback_arrays::SceneWriter::new(&text);
            (scene, None, path.display().to_string(), true)
        }
        Launch::Preview(path) => {
            let size = options
                .ldt_size
                .unwrap_or(gonio_render::scene::DEFAULT_LDT_SIZE);
            let p = path.display().to_string();
            let wake = waker.clone();
            let watched = WatchedFile::open(
                path,
                move |b| Ok(gonio_render::distribution_from_bytes(b, &p, size)?),
                move || {
                    if let Some(proxy) = wake.get() {
                        let _ = proxy.send_event(UserEvent::FileChanged);
                    }
                },
            )?;
            let mut scene = session::preview_scene(watched.value().clone(), options.ldt_size)?;
            // `--lumens`: the light scaled so its flux is that, on this load and every reload.
            scene.desc.lights[0].lumens = options.lumens;
            scene.lights[0].candela_scale =
                gonio_scene::ldt_scale(&scene.desc.lights[0], &scene.ldts[0])
                    .unwrap_or(scene.ldts[0].meta.candela_scale);
            (
                scene,
                Some(watched),
                format!("preview {}", path.display()),
                false,
            )
        }
    };
    let event_loop = EventLoop::<UserEvent>::with_user_event()
        .build()
        .map_err(|e| Error::Window {
            what: "cannot open a window (is DISPLAY or WAYLAND_DISPLAY set?)",
            source: e.into(),
        })?;
    let proxy = event_loop.create_proxy();
    let _ = waker.set(proxy.clone());
    let mut state = ViewState::from_scene(&scene);
    if let Launch::Preview(path) = &launch {
        state.set_source(
            0,
            LightSource::from_path(&path.display().to_string()),
            0,
            scene.lights[0].candela_scale,
        )?;
        state.mark_saved();
    }
    let picker = can_save.then(|| crate::edit::picking::Picker::new(&scene.mesh));
    // Interreflections are prepared before the window opens (the transfer from the disk cache
    // when it was made before); the renderer then draws the scene's triangles unshared.
    let indirect = if scene.desc.render.indirect {
        let occluder = gonio_raycast::Occluder::new(&scene.mesh);
        let say = |line: &str| {
            if let Some(l) = &options.log {
                (l.0)(line);
            }
        };
        match gonio_files::indirect::prepare(&scene, &occluder, true, &|_| {}) {
            Ok(ind) => {
                say(&gonio_files::indirect::summary(&ind));
                for w in &ind.report().warnings {
                    say(&format!("warning: {w}"));
                }
                Some(ind)
            }
            // Over the budget with the default settings: direct light only, said so.
            Err(
                e @ (gonio_radiosity::Error::TooManyPatches { .. }
                | gonio_radiosity::Error::TooManyLights { .. }),
            ) if scene.desc.indirect == gonio_render::IndirectDesc::default() => {
                say(&format!("warning: direct light only: {e}"));
                None
            }
            Err(e) => return Err(e.into()),
        }
    } else {
        None
    };
    let indirect_values = indirect
        .as_ref()
        .map(|i| i.vertex_irradiance(&scene.lights));
    let indirect_map = indirect.as_ref().map(|i| i.map());
    let r = &scene.desc.render;
    let size = r.size_for(options.width, options.height)?;
    let camera = CameraController::new(scene.desc.camera);
    let files = match &launch {
        Launch::Scene(p) => session::distribution_files(folder_of(p)),
        Launch::Preview(_) => Vec::new(),
    };
    // The preview's figures tell the light as it shines: at its scale (`--lumens` included).
    let shown = watched.as_ref().and_then(|_| {
        let mut ldt = scene.ldts.first()?.clone();
        ldt.meta.candela_scale = scene.lights.first()?.candela_scale;
        Some(ldt)
    });
    let model = Model {
        source_text: state
            .lights()
            .iter()
            .map(|l| l.desc.source.path().to_string())
            .collect(),
        state,
        camera,
        look: Look {
            exposure: options.exposure.unwrap_or(r.exposure),
            shading: options.shading.unwrap_or(r.shading),
            tone_curve: options.tone_curve.unwrap_or(r.tone_curve),
            false_colour: options.false_colour,
            shadows: r.shadows && !options.no_shadows,
            indirect: indirect.is_some() && !options.no_indirect,
            fast: r.tolerance > 0.0,
        },
        fast_fraction: crate::ui::fast_fraction(r.tolerance),
        ev100: 0.0,
        scale: None,
        adapter: String::new(),
        frame_ms: 0.0,
        render_ms: 0.0,
        shadow_faces: 0,
        indirect_available: indirect.is_some(),
        indirect_note: String::new(),
        status: None,
        no_ui: options.no_ui,
        preview: watched.as_ref().map(|w| PreviewPanel {
            path: w.path().display().to_string(),
            error: None,
            generation: 0,
            image: None,
            figures: shown
                .as_ref()
                .map(crate::preview_figures::PanelFigures::new),
            ldt: shown.clone(),
            show_guide: options.guide,
            guide: None,
        }),
        // Layer 0 of a preview in candela as the light shines (`--lumens` included).
        polar: scene
            .ldts
            .iter()
            .enumerate()
            .map(|(k, l)| match (k, &shown) {
                (0, Some(s)) => polar_curves(s),
                _ => polar_curves(l),
            })
            .collect(),
        layer_flux: scene
            .ldts
            .iter()
            .map(crate::lumens::flux_per_candela)
            .collect(),
        files,
        fly_speed: 1.5,
        title,
        can_save,
        viewport: None,
        aspect: size.0 as f32 / size.1 as f32,
        grids: GridsPanel {
            grids: grids.clone(),
            observers: observers.clone(),
            show: true,
            ..Default::default()
        },
        catalogue: options
            .catalogue
            .as_ref()
            .map(|p| CataloguePanel::new(p.display().to_string())),
        edit: crate::ui::edit::EditTools::default(),
        fill: crate::ui::FillPanel::default(),
    };
    let list_ids = model.state.lights().iter().map(|l| l.id).collect();
    // The catalogue is searched off the UI thread from the start, for the first light.
    let catalogue = catalogue
        .map(|c| {
            let wake = proxy.clone();
            CatalogueWorker::start(c, move || {
                let _ = wake.send_event(UserEvent::CatalogueSearched);
            })
        })
        .transpose()?;
    // The grids are computed off the UI thread from the start; each result wakes the loop.
    // It keeps the interreflections up to date too, from the scene's own mesh.
    let grid_worker = (!grids.is_empty() || !observers.is_empty() || indirect.is_some())
        .then(|| {
            let wake = proxy.clone();
            let areas = layer_areas.clone();
            let mut w = GridWorker::start(
                &scene,
                grids,
                observers,
                areas,
                indirect.clone(),
                move || {
                    let _ = wake.send_event(UserEvent::GridsComputed);
                },
            )?;
            w.request(model.state.render_lights(), None, model.look.indirect);
            Ok::<_, Error>(w)
        })
        .transpose()?;
    let has_field = scene
        .desc
        .arrays
        .iter()
        .any(|a| matches!(a.kind, gonio_render::scene::ArrayKind::Field(_)));
    let fill_base = (has_field && can_save).then(|| Box::new(scene.clone()));
    if let Some(ind) = &indirect {
        scene.mesh = ind.mesh().clone();
    }
    let frame = FrameSettings::from_desc(&scene.desc);
    let mut app = App {
        ldt_size: scene.desc.render.ldt_size,
        ambient: scene.desc.render.ambient_cd_m2,
        launch,
        options,
        ldts: scene.ldts.clone(),
        scene: Some(scene),
        size,
        model,
        frame,
        watched,
        proxy,
        gfx: None,
        error: None,
        report: Report::default(),
        last_frame: None,
        need_3d: true,
        frames_drawn: 0,
        close_warned: false,
        backup_written: false,
        animating: false,
        grids: grid_worker,
        grid_ldts_stale: false,
        layer_areas,
        gpu_shadows: false,
        shadow_warning: None,
        indirect_values,
        indirect_map,
        gpu_indirect: false,
        gpu_fast: false,
        catalogue,
        history: crate::edit::history::History::default(),
        writeback,
        picker,
        list_ids,
        fill_worker: None,
        fill_base,
    };
    app.search_catalogue();
    event_loop.run_app(&mut app).map_err(|e| Error::Window {
        what: "the event loop failed",
        source: e.into(),
    })?;
    let _ = &app.proxy;
    if let Some(e) = app.error.take() {
        return Err(e);
    }
    app.report.frames = app.frames_drawn;
    let p = &app.model.grids;
    if let Some(results) = &p.results {
        app.report.grids = p
            .grids
            .iter()
            .zip(results)
            .map(|(g, r)| {
                let verdict = match r.pass {
                    Some(true) => " PASS",
                    Some(false) => " FAIL",
                    None => "",
                };
                format!(
                    "grid {}: {}{verdict}",
                    g.name,
                    crate::grid_view::summary(g, r)
                )
            })
            .collect();
    }
    app.report.catalogue = app.model.catalogue.as_ref().map_or_else(Vec::new, |c| {
        if let Some(e) = &c.error {
            return vec![format!("catalogue: {e}")];
        }
        c.suggestions
            .iter()
            .enumerate()
            .map(|(k, s)| format!("catalogue {}", s.line(k + 1)))
            .collect()
    });
    Ok(app.report)
}
