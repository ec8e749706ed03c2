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

use std::path::{Path, PathBuf};
use std::sync::{Arc, OnceLock};
use std::time::{Duration, Instant};

use gonio_render::ldt::Ldt;
use gonio_render::{
    Display, Exposure, FalseColour, FrameSettings, GpuScene, LightSource, RenderTarget, Renderer,
    Scene,
};
use winit::application::ApplicationHandler;
use winit::event::WindowEvent;
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop, EventLoopProxy};
use winit::window::{Window, WindowId};

use crate::camera::CameraController;
use crate::error::Error;
use crate::grid_view::GridsPanel;
use crate::grids::GridWorker;
use crate::polar::polar_curves;
use crate::session;
use crate::state::{LayerPlan, ViewState};
use crate::ui::{self, Action, Look, Model, PreviewPanel};
use crate::watch::{Outcome, WatchedFile};
use gonio_files::{folder_of, write_atomic};

/// The 8-bit format of the viewport texture egui shows (egui expects gamma-encoded `Unorm`).
const VIEW_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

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
    /// Where messages go.
    pub log: Option<Logger>,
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
}

/// Events from other threads.
#[derive(Debug, Clone, Copy)]
enum UserEvent {
    /// The watched file changed.
    FileChanged,
    /// The grid worker finished a computation.
    GridsComputed,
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
    /// The global shadow switch the GPU's lights were last written with.
    gpu_shadows: bool,
}

/// Opens the window and runs until it is closed (or `--frames` are drawn).
pub fn run(launch: Launch, options: Options) -> Result<Report, Error> {
    // Load everything before the window opens, so bad input fails fast and clearly (and without
    // needing a display).
    let waker: Arc<OnceLock<EventLoopProxy<UserEvent>>> = Arc::new(OnceLock::new());
    let mut grids = Vec::new();
    let (scene, watched, title, can_save) = match &launch {
        Launch::Scene(path) => {
            let (scene, text) = session::load_scene(path, options.ldt_size)?;
            grids = gonio_calc::parse_grids(&text, &path.display().to_string())?;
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
            let scene = session::preview_scene(watched.value().clone(), options.ldt_size)?;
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
            scene.ldts[0].meta.candela_scale,
        )?;
        state.mark_saved();
    }
    let r = &scene.desc.render;
    let size = r.size_for(options.width, options.height)?;
    let camera = CameraController::new(scene.desc.camera);
    let files = match &launch {
        Launch::Scene(p) => session::distribution_files(folder_of(p)),
        Launch::Preview(_) => Vec::new(),
    };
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
        },
        ev100: 0.0,
        scale: None,
        adapter: String::new(),
        frame_ms: 0.0,
        render_ms: 0.0,
        shadow_faces: 0,
        status: None,
        no_ui: options.no_ui,
        preview: watched.as_ref().map(|w| PreviewPanel {
            path: w.path().display().to_string(),
            error: None,
            generation: 0,
            image: None,
        }),
        polar: scene.ldts.iter().map(polar_curves).collect(),
        files,
        fly_speed: 1.5,
        title,
        can_save,
        viewport: None,
        aspect: size.0 as f32 / size.1 as f32,
        grids: GridsPanel {
            grids: grids.clone(),
            show: true,
            ..Default::default()
        },
    };
    // The grids are computed off the UI thread from the start; each result wakes the loop.
    let grid_worker = (!grids.is_empty()).then(|| {
        let wake = proxy.clone();
        let mut w = GridWorker::start(&scene, grids, move || {
            let _ = wake.send_event(UserEvent::GridsComputed);
        });
        w.request(model.state.render_lights(), None);
        w
    });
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
        gpu_shadows: false,
    };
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
    Ok(app.report)
}

fn pick_format(caps: &wgpu::SurfaceCapabilities) -> Option<wgpu::TextureFormat> {
    // egui writes gamma-encoded values: prefer a non-sRGB 8-bit format.
    let preferred = [
        wgpu::TextureFormat::Bgra8Unorm,
        wgpu::TextureFormat::Rgba8Unorm,
    ];
    preferred
        .into_iter()
        .find(|f| caps.formats.contains(f))
        .or_else(|| caps.formats.iter().copied().find(|f| !f.is_srgb()))
        .or_else(|| caps.formats.first().copied())
}

impl App {
    fn init(&mut self, event_loop: &ActiveEventLoop) -> Result<(), Error> {
        // Without the panel the window is exactly the render size (the headless tests rely on
        // it); with it, the panel sits beside a viewport of that size, and the window is tall
        // enough for the panel.
        let (w, h) = if self.options.no_ui {
            self.size
        } else {
            // The panel is laid out in points; on a HiDPI screen it takes more pixels.
            let scale = event_loop
                .primary_monitor()
                .map_or(1.0, |m| m.scale_factor());
            let panel = (f64::from(ui::PANEL_WIDTH) * scale).round() as u32;
            (self.size.0 + panel, self.size.1.max((640.0 * scale) as u32))
        };
        let attrs = Window::default_attributes()
            .with_title(format!("gonio — {}", self.model.title))
            .with_inner_size(winit::dpi::PhysicalSize::new(w, h));
        let window = Arc::new(event_loop.create_window(attrs).map_err(|e| Error::Window {
            what: "cannot create the window",
            source: e.into(),
        })?);
        let backends = gonio_render::gpu::backends_from_env();
        let mut desc = wgpu::InstanceDescriptor::new_with_display_handle_from_env(Box::new(
            event_loop.owned_display_handle(),
        ));
        desc.backends = backends;
        let instance = wgpu::Instance::new(desc);
        let surface = instance
            .create_surface(window.clone())
            .map_err(|e| Error::Window {
                what: "cannot create a surface",
                source: e.into(),
            })?;
        let renderer = pollster::block_on(Renderer::with_instance(
            instance,
            Some(&surface),
            wgpu::PowerPreference::HighPerformance,
        ))?;
        let caps = surface.get_capabilities(renderer.adapter());
        let format =
            pick_format(&caps).ok_or(Error::NotReady("window: the surface supports no format"))?;
        let inner = window.inner_size();
        let config = wgpu::SurfaceConfiguration {
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
            format,
            width: inner.width.max(1),
            height: inner.height.max(1),
            present_mode: wgpu::PresentMode::AutoVsync,
            desired_maximum_frame_latency: 2,
            alpha_mode: caps
                .alpha_modes
                .first()
                .copied()
                .unwrap_or(wgpu::CompositeAlphaMode::Auto),
            view_formats: vec![],
            color_space: wgpu::SurfaceColorSpace::Auto,
        };
        surface.configure(renderer.device(), &config);
        let scene = self
            .scene
            .take()
            .ok_or(Error::NotReady("the scene was already uploaded"))?;
        let mut gpu = renderer.upload(&scene, self.ldt_size)?;
        gpu.set_lights(&renderer, &gpu_lights(&self.model))?;
        self.gpu_shadows = self.model.look.shadows;
        self.model.state.take_dirty();
        self.model.adapter = renderer.adapter_summary();
        self.report.adapter = self.model.adapter.clone();
        let ctx = egui::Context::default();
        ctx.set_fonts(fonts());
        let max_side = renderer.device().limits().max_texture_dimension_2d as usize;
        let egui_state = egui_winit::State::new(
            ctx.clone(),
            egui::ViewportId::ROOT,
            event_loop,
            Some(window.scale_factor() as f32),
            None,
            Some(max_side),
        );
        // No dithering: the 3D view must reach the window (and the screenshot) unchanged.
        let options = egui_wgpu::RendererOptions {
            dithering: false,
            ..Default::default()
        };
        let egui = egui_wgpu::Renderer::new(renderer.device(), format, options);
        if let Some(p) = &mut self.model.preview {
            p.image = Some(ldt_image(&ctx, &self.ldts[0]));
        }
        self.gfx = Some(Gfx {
            window,
            surface,
            config,
            renderer,
            gpu,
            target: None,
            view: None,
            egui,
            egui_state,
            ctx,
        });
        Ok(())
    }

    fn fail(&mut self, event_loop: &ActiveEventLoop, e: Error) {
        self.error = Some(e);
        event_loop.exit();
    }

    fn status(&mut self, msg: impl Into<String>, is_err: bool) {
        let msg = msg.into();
        self.log(&msg);
        self.model.status = Some((msg, is_err));
    }

    fn log(&self, msg: &str) {
        if let Some(l) = &self.options.log {
            (l.0)(msg);
        }
    }

    /// Takes in a change of the watched file.
    fn poll_watch(&mut self) {
        let Some(w) = &mut self.watched else { return };
        match w.poll(Instant::now()) {
            Outcome::Unchanged => {}
            Outcome::Failed(e) => {
                let msg = format!("{e} (keeping the last good LDT)");
                if let Some(p) = &mut self.model.preview {
                    p.error = Some(e);
                }
                self.log(&msg);
                self.need_3d = true;
            }
            Outcome::Reloaded => {
                let ldt = w.value().clone();
                let generation = w.generation();
                let msg = format!("reloaded {}", w.path().display());
                if let Some(p) = &mut self.model.preview {
                    p.error = None;
                    p.generation = generation;
                }
                self.install_ldt(0, ldt);
                let src = self.model.state.lights()[0].desc.source.clone();
                let cd = self.ldts[0].meta.candela_scale;
                let _ = self.model.state.set_source(0, src, 0, cd);
                self.log(&msg);
                self.need_3d = true;
            }
        }
    }

    /// Takes in the grid worker's newest results for the panel and the overlay (the 3D frame
    /// does not change: the overlay is drawn by egui).
    fn take_grids(&mut self) {
        let Some(w) = &mut self.grids else { return };
        if w.poll()
            && let Some(c) = w.latest()
        {
            let p = &mut self.model.grids;
            p.results = Some(c.results.clone());
            p.compute_ms = c.compute_time.as_secs_f64() * 1e3;
            p.latency_ms = c.latency.as_secs_f64() * 1e3;
        }
        self.model.grids.pending = w.pending();
    }

    /// Puts `ldt` into texture-array layer `layer` (growing the array for a new layer).
    fn install_ldt(&mut self, layer: usize, ldt: Ldt) {
        self.model
            .polar
            .resize_with(layer + 1, || polar_curves(&ldt));
        self.model.polar[layer] = polar_curves(&ldt);
        let grow = layer >= self.ldts.len();
        self.grid_ldts_stale = true;
        if grow {
            self.ldts.push(ldt);
        } else {
            self.ldts[layer] = ldt;
        }
        if let Some(g) = &mut self.gfx {
            let r = if grow {
                g.gpu.set_ldts(&g.renderer, &self.ldts, self.ldt_size)
            } else {
                g.gpu.set_ldt(&g.renderer, layer, &self.ldts[layer])
            };
            if let Err(e) = r {
                self.model.status = Some((e.to_string(), true));
            }
            if let Some(p) = &mut self.model.preview
                && layer == 0
            {
                p.image = Some(ldt_image(&g.ctx, &self.ldts[0]));
            }
        }
    }

    fn load_source(&mut self, i: usize, path: String) {
        let Launch::Scene(scene_path) = &self.launch else {
            return;
        };
        let full = folder_of(scene_path).join(&path);
        let src = LightSource::from_path(&path);
        let plan = self.model.state.plan_layer(i, &src, self.ldts.len());
        let layer = match plan {
            LayerPlan::Reuse(k) => k,
            LayerPlan::Replace(k) | LayerPlan::Append(k) => {
                match session::read_distribution(&full, self.ldt_size) {
                    Ok(ldt) => {
                        self.install_ldt(k, ldt);
                        k
                    }
                    Err(e) => {
                        self.status(e.to_string(), true);
                        return;
                    }
                }
            }
        };
        let cd = self.ldts[layer].meta.candela_scale;
        match self.model.state.set_source(i, src, layer, cd) {
            Ok(()) => self.status(
                format!("{}: now {path}", self.model.state.lights()[i].desc.name),
                false,
            ),
            Err(e) => self.status(e.to_string(), true),
        }
    }

    fn save(&mut self) {
        let Launch::Scene(path) = self.launch.clone() else {
            self.status("preview has no scene file to save", true);
            return;
        };
        let file = path.display().to_string();
        let result = session::save_scene(
            &path,
            self.model.state.saved(),
            self.model.state.lights(),
            !self.backup_written,
        );
        if result.as_ref().is_ok_and(|changed| *changed) {
            self.backup_written = true;
        }
        match result {
            Ok(changed) => {
                self.model.state.mark_saved();
                if changed {
                    self.report.written.push(path.clone());
                    self.status(format!("saved {file}"), false);
                } else {
                    self.status("nothing changed since the last save", false);
                }
            }
            Err(e) => self.status(e.to_string(), true),
        }
    }

    /// Writes the viewport as a PNG (legend included in false colour) and, if `hdr` is given, the
    /// luminance as an EXR.
    fn screenshot(&mut self, png: &Path, hdr: Option<&Path>) -> Result<(), Error> {
        let g = self.gfx.as_ref().ok_or(Error::NotReady("no window"))?;
        let (Some(target), Some((tex, _))) = (&g.target, &g.view) else {
            return Err(Error::NotReady("nothing has been rendered yet"));
        };
        let mut rgba = g.renderer.read_texture(tex, 4)?;
        if let (true, Some(scale)) = (self.model.look.false_colour, &self.model.scale) {
            gonio_render::false_colour::draw_legend(&mut rgba, tex.width(), tex.height(), scale);
        }
        write_atomic(
            png,
            &gonio_render::encode_png(tex.width(), tex.height(), &rgba)?,
        )?;
        self.report.written.push(png.to_path_buf());
        if let Some(h) = hdr {
            let lum = g.renderer.read_luminance(target)?;
            write_atomic(h, &gonio_render::encode_exr(&lum)?)?;
            self.report.written.push(h.to_path_buf());
        }
        Ok(())
    }

    fn f12(&mut self) {
        let stem = match &self.launch {
            Launch::Scene(p) | Launch::Preview(p) => p
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_default(),
        };
        let secs = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_secs());
        let png = PathBuf::from(format!("{stem}-{secs}.png"));
        let exr = PathBuf::from(format!("{stem}-{secs}.exr"));
        match self.screenshot(&png, Some(&exr)) {
            Ok(()) => self.status(
                format!("wrote {} and {}", png.display(), exr.display()),
                false,
            ),
            Err(e) => self.status(e.to_string(), true),
        }
    }

    fn redraw(&mut self, event_loop: &ActiveEventLoop) -> Result<(), Error> {
        let now = Instant::now();
        if let Some(t) = self.last_frame {
            self.model.frame_ms = (now - t).as_secs_f64() * 1000.0;
        }
        self.last_frame = Some(now);
        let Some(g) = &mut self.gfx else {
            return Ok(());
        };
        let input = g.egui_state.take_egui_input(&g.window);
        let mut out = ui::UiOutput::default();
        let model = &mut self.model;
        let mut full = g.ctx.run_ui(input, |ui| out = ui::draw(ui, model));
        g.egui_state
            .handle_platform_output(&g.window, full.platform_output);
        let ppp = full.pixels_per_point;

        for e in out.edits {
            if let Err(err) = self.model.state.apply(e) {
                self.model.status = Some((err.to_string(), true));
            }
        }
        self.animating = out.animating;
        self.need_3d |= out.camera_moved || out.look_changed;
        for a in out.actions {
            match a {
                Action::Save => self.save(),
                Action::Screenshot => self.f12(),
                Action::LoadSource(i, p) => self.load_source(i, p),
            }
        }

        let g = self.gfx.as_mut().ok_or(Error::NotReady("no window"))?;
        let rect = out.viewport.unwrap_or(egui::Rect::from_min_size(
            egui::Pos2::ZERO,
            egui::vec2(1.0, 1.0),
        ));
        let vw = ((rect.width() * ppp).round() as u32).max(1);
        let vh = ((rect.height() * ppp).round() as u32).max(1);
        if g.target
            .as_ref()
            .is_none_or(|t| t.width() != vw || t.height() != vh)
        {
            g.target = Some(g.renderer.create_target(vw, vh)?);
            let tex = g
                .renderer
                .device()
                .create_texture(&wgpu::TextureDescriptor {
                    label: Some("viewport"),
                    size: wgpu::Extent3d {
                        width: vw,
                        height: vh,
                        depth_or_array_layers: 1,
                    },
                    mip_level_count: 1,
                    sample_count: 1,
                    dimension: wgpu::TextureDimension::D2,
                    format: VIEW_FORMAT,
                    usage: wgpu::TextureUsages::RENDER_ATTACHMENT
                        | wgpu::TextureUsages::TEXTURE_BINDING
                        | wgpu::TextureUsages::COPY_SRC,
                    view_formats: &[],
                });
            let view = tex.create_view(&Default::default());
            match self.model.viewport {
                Some(id) => g.egui.update_egui_texture_from_wgpu_texture(
                    g.renderer.device(),
                    &view,
                    wgpu::FilterMode::Nearest,
                    id,
                ),
                None => {
                    self.model.viewport = Some(g.egui.register_native_texture(
                        g.renderer.device(),
                        &view,
                        wgpu::FilterMode::Nearest,
                    ))
                }
            }
            g.view = Some((tex, view));
            self.need_3d = true;
        }
        let lights_changed = self.model.state.take_dirty().lights;
        if lights_changed || self.gpu_shadows != self.model.look.shadows {
            g.gpu.set_lights(&g.renderer, &gpu_lights(&self.model))?;
            self.gpu_shadows = self.model.look.shadows;
            self.need_3d = true;
        }
        if let Some(w) = &mut self.grids
            && (lights_changed || self.grid_ldts_stale)
        {
            let ldts = std::mem::take(&mut self.grid_ldts_stale).then(|| self.ldts.clone());
            w.request(self.model.state.render_lights(), ldts);
            self.model.grids.pending = true;
        }
        if self.options.frames.is_some() {
            self.need_3d = true;
        }
        if self.need_3d {
            let t0 = Instant::now();
            self.frame = FrameSettings {
                camera: self.model.camera.camera(),
                shading: self.model.look.shading,
                ambient_cd_m2: self.ambient,
                shadows: self.model.look.shadows,
            };
            let (Some(target), Some((_, view))) = (&g.target, &g.view) else {
                unreachable!("created above")
            };
            g.renderer.render(&g.gpu, &self.frame, target);
            let display = if self.model.look.false_colour {
                let lux = g.renderer.read_illuminance(target)?;
                let scale = FalseColour::default().scale_for(&lux);
                self.model.scale = Some(scale.clone());
                Display::FalseColour(scale)
            } else {
                let ev100 = g.renderer.meter(target, self.model.look.exposure)?;
                self.model.ev100 = ev100;
                Display::Tone {
                    ev100,
                    curve: self.model.look.tone_curve,
                }
            };
            g.renderer.display(target, &display, view, VIEW_FORMAT);
            // Wait for the GPU so the time shown is the frame's, shadow faces included, not
            // just the time to submit it.
            g.renderer.wait_idle()?;
            self.model.render_ms = t0.elapsed().as_secs_f64() * 1000.0;
            self.model.shadow_faces = g.gpu.shadow_faces_rendered();
            self.need_3d = false;
            if let (None, Some(p)) = (self.options.frames, self.options.screenshot.clone()) {
                self.screenshot(&p, None)?;
            }
        }
        let g = self.gfx.as_mut().ok_or(Error::NotReady("no window"))?;

        // egui on top, into the surface. Texture updates go first: they must not be lost even
        // when the surface is not ready this time (egui sends the font atlas only once).
        let mut deltas = std::mem::take(&mut full.textures_delta);
        for (id, set) in &deltas.set {
            for delta in set {
                g.egui
                    .update_texture(g.renderer.device(), g.renderer.queue(), *id, delta);
            }
        }
        let frees = std::mem::take(&mut deltas.free);
        deltas.clear();
        let frame = match g.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(f)
            | wgpu::CurrentSurfaceTexture::Suboptimal(f) => f,
            _ => {
                for id in &frees {
                    g.egui.free_texture(id);
                }
                g.surface.configure(g.renderer.device(), &g.config);
                g.window.request_redraw();
                return Ok(());
            }
        };
        let surface_view = frame.texture.create_view(&Default::default());
        let device = g.renderer.device();
        let queue = g.renderer.queue();
        let jobs = g.ctx.tessellate(full.shapes, ppp);
        let screen = egui_wgpu::ScreenDescriptor {
            size_in_pixels: [g.config.width, g.config.height],
            pixels_per_point: ppp,
        };
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("egui"),
        });
        let extra = g
            .egui
            .update_buffers(device, queue, &mut encoder, &jobs, &screen);
        {
            let mut pass = gonio_render::gpu::clear_pass(&mut encoder, &surface_view, "egui")
                .forget_lifetime();
            g.egui.render(&mut pass, &jobs, &screen);
        }
        queue.submit(extra.into_iter().chain([encoder.finish()]));
        for id in &frees {
            g.egui.free_texture(id);
        }
        g.window.pre_present_notify();
        queue.present(frame);
        self.frames_drawn += 1;

        let repaint = full
            .viewport_output
            .get(&egui::ViewportId::ROOT)
            .map(|v| v.repaint_delay);
        if repaint == Some(Duration::ZERO) || self.animating {
            g.window.request_redraw();
        }

        if let Some(n) = self.options.frames {
            if self.frames_drawn >= n {
                if let Some(p) = self.options.screenshot.clone() {
                    self.screenshot(&p, None)?;
                }
                // A scripted run reports the figures of the lights it ends on.
                if let Some(w) = &mut self.grids {
                    w.wait(Duration::from_secs(120));
                }
                self.take_grids();
                event_loop.exit();
            } else if let Some(g) = &self.gfx {
                g.window.request_redraw();
            }
        }
        Ok(())
    }
}

impl ApplicationHandler<UserEvent> for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.gfx.is_some() || self.error.is_some() {
            return;
        }
        if let Err(e) = self.init(event_loop) {
            self.fail(event_loop, e);
            return;
        }
        if let Some(g) = &self.gfx {
            g.window.request_redraw();
        }
    }

    fn user_event(&mut self, _event_loop: &ActiveEventLoop, event: UserEvent) {
        match event {
            UserEvent::FileChanged => self.poll_watch(),
            UserEvent::GridsComputed => self.take_grids(),
        }
        if let Some(g) = &self.gfx {
            g.window.request_redraw();
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        let Some(g) = &mut self.gfx else { return };
        let response = g.egui_state.on_window_event(&g.window, &event);
        // egui asks for a repaint after every event, RedrawRequested included: honouring that
        // one would redraw forever.
        if response.repaint && !matches!(event, WindowEvent::RedrawRequested) {
            g.window.request_redraw();
        }
        match event {
            WindowEvent::CloseRequested => {
                // Closing with unsaved edits asks once; a second close discards them.
                if self.model.can_save && self.model.state.is_modified() && !self.close_warned {
                    self.close_warned = true;
                    g.window.request_redraw();
                    self.status(
                        "unsaved light edits: Ctrl+S saves them; close again to discard",
                        true,
                    );
                } else {
                    event_loop.exit();
                }
            }
            WindowEvent::Resized(size) => {
                g.config.width = size.width.max(1);
                g.config.height = size.height.max(1);
                g.surface.configure(g.renderer.device(), &g.config);
                self.need_3d = true;
                g.window.request_redraw();
            }
            WindowEvent::RedrawRequested => {
                if let Err(e) = self.redraw(event_loop) {
                    self.fail(event_loop, e);
                }
            }
            _ => {}
        }
    }

    fn about_to_wait(&mut self, event_loop: &ActiveEventLoop) {
        // A change of the watched file may still be in its quiet period: come back for it.
        if let Some(d) = self.watched.as_ref().and_then(|w| w.deadline()) {
            if Instant::now() >= d {
                self.poll_watch();
                if let Some(g) = &self.gfx {
                    g.window.request_redraw();
                }
            } else {
                event_loop.set_control_flow(ControlFlow::WaitUntil(d));
                return;
            }
        }
        event_loop.set_control_flow(ControlFlow::Wait);
    }
}

/// egui's usual faces: Ubuntu Light for text, Hack for monospace, egui's icon font for its symbols.
fn fonts() -> egui::FontDefinitions {
    use egui::{FontData, FontFamily};
    let mut f = egui::FontDefinitions::empty();
    for (name, bytes) in [
        ("ubuntu", epaint_default_fonts::UBUNTU_LIGHT),
        ("hack", epaint_default_fonts::HACK_REGULAR),
        ("icons", epaint_default_fonts::EGUI_ICONS),
    ] {
        f.font_data
            .insert(name.to_string(), Arc::new(FontData::from_static(bytes)));
    }
    f.families.insert(
        FontFamily::Proportional,
        vec!["ubuntu".into(), "icons".into()],
    );
    f.families.insert(
        FontFamily::Monospace,
        vec!["hack".into(), "ubuntu".into(), "icons".into()],
    );
    f
}

/// The LDT as a small image for the panel: luminance normalised to its peak, sRGB-encoded.
fn ldt_image(ctx: &egui::Context, ldt: &Ldt) -> egui::TextureHandle {
    let n = ldt.size() as usize;
    let step = n.div_ceil(256).max(1);
    let m = n / step;
    let peak = ldt
        .texels()
        .iter()
        .map(|t| t[0].max(t[1]).max(t[2]))
        .fold(0.0f32, f32::max)
        .max(1e-12);
    let mut pixels = Vec::with_capacity(m * m);
    for y in 0..m {
        for x in 0..m {
            let t = ldt.texels()[(y * step) * n + x * step];
            let c = t.map(|v| (v / peak).clamp(0.0, 1.0));
            pixels.push(egui::Color32::from(egui::Rgba::from_rgb(c[0], c[1], c[2])));
        }
    }
    let image = egui::ColorImage::new([m, m], pixels);
    ctx.load_texture("ldt", image, egui::TextureOptions::LINEAR)
}

/// The lights as the GPU gets them: with shadows switched off for the whole view no light
/// needs a shadow map (so a scene of thousands of lights fits), and switching them on writes
/// the lights again, which renders each shadowed light's map once.
fn gpu_lights(model: &Model) -> Vec<gonio_render::Light> {
    let mut lights = model.state.render_lights();
    for l in &mut lights {
        l.shadows &= model.look.shadows;
    }
    lights
}
