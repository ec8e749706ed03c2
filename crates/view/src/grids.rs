//! The scene's calculation grids and interreflections in the viewer: gonio-calc's exact
//! point-by-point illuminance and gonio-radiosity's solution, computed on a worker thread
//! whenever a light changes, so that the panel's Ē / Emin / U0 and PASS/FAIL, the false-colour
//! points and the indirect light in the 3D view follow the user's edits without ever stalling
//! the frame loop.
//!
//! Interreflections: the worker keeps one solution per light. A request re-solves only the
//! lights that moved, turned, got another distribution or were added (switching, dimming and colour
//! temperature re-solve nothing: the solutions are summed with the new weights), publishes the
//! indirect irradiance at the vertices first (the frame loop hands it to the renderer), then
//! computes the grids with the same solution (or direct only, when interreflections are
//! switched off in the view).
//!
//! The worker ([`Latest`], the viewer's one worker type) owns its copy of what the calculation
//! reads (the lights, the LDTs, the occluder built once from the static geometry). Requests
//! carry a generation number; when several arrive while one is being computed, only the newest
//! is computed next (dragging a slider sends one per frame, and only the last position
//! matters). The user sees results that are
//! at most one computation old, and a "computing" mark while newer ones are pending.

use std::sync::Arc;
use std::time::{Duration, Instant};

use gonio_calc::observers::{Rated, per_light, rate};
use gonio_calc::{Grid, GridResult, LuminousArea, Occluder, compute, compute_with_indirect};
use gonio_radiosity::Indirect;
use gonio_render::ldt::Ldt;
use gonio_render::{Light, Mesh, Scene};
use gonio_scene::desc::ObserverDesc;

use crate::error::Error;
use crate::worker::{Latest, Publish};

/// The scene's distributions as the worker needs them: the LDTs and, per LDT, the luminous
/// area its file states (what the glare at the observers is rated over).
#[derive(Debug, Clone, Default)]
pub struct Distributions {
    /// The LDTs, by layer.
    pub ldts: Vec<Ldt>,
    /// Per layer, the file's luminous area (`None`: an LDT image or a file stating none).
    pub areas: Vec<Option<LuminousArea>>,
}

/// What the worker is asked to compute.
struct Request {
    generation: u64,
    lights: Vec<Light>,
    /// The distributions, when they changed since the last request.
    ldts: Option<Distributions>,
    /// Whether interreflections are on in the view.
    indirect: bool,
    sent: Instant,
}

/// One finished update of the interreflections.
#[derive(Debug, Clone)]
pub struct IndirectComputed {
    /// The request's generation.
    pub generation: u64,
    /// Per welded point of the patch grid, front and back (see `GpuScene::set_indirect`).
    pub vertex_irradiance: Vec<[f32; 4]>,
    /// Lights that had to be solved again.
    pub solved: usize,
    /// From the request to this result.
    pub latency: Duration,
}

/// One finished computation of every grid.
#[derive(Debug, Clone)]
pub struct Computed {
    /// The request's generation.
    pub generation: u64,
    /// Per grid, in the scene file's order.
    pub results: Vec<GridResult>,
    /// From the request to the results: what the user waits after an edit.
    pub latency: Duration,
    /// The computation alone.
    pub compute_time: Duration,
    /// Whether the figures include the interreflections (else direct light only).
    pub interreflections: bool,
    /// Per `[[observer]]`, in the scene file's order: its glare rating (not rated without
    /// interreflections, as in `gonio calc`).
    pub observers: Vec<Rated>,
}

/// What the worker publishes: the interreflections of a request first, its grids after them.
enum Output {
    Indirect(IndirectComputed),
    Grids(Computed),
}

/// The grids and the thread that computes them.
pub struct GridWorker {
    grids: Arc<Vec<Grid>>,
    /// Whether the scene has observers (rated with the grids, so computed without grids too).
    has_observers: bool,
    worker: Latest<Request, Output>,
    /// The newest interreflections taken from the worker and not yet handed out.
    fresh_indirect: Option<IndirectComputed>,
    /// Grids taken from the worker by a call other than [`GridWorker::poll`], not yet told.
    unseen_grids: bool,
    indirect_generation: u64,
    latest: Option<Computed>,
}

impl GridWorker {
    /// Starts the worker for `grids` of `scene` (its geometry, LDTs and lights as loaded; the
    /// occluder is built on the worker, not here). `wake` is called from the worker after each
    /// computation, to make the frame loop look at [`GridWorker::poll`]. Nothing is computed
    /// until the first [`GridWorker::request`]. `observers` are rated with every computation of
    /// the grids, over `areas` (the luminous area per LDT layer, as [`Distributions`] has it). With `indirect` (made for `scene`, whose mesh
    /// must be the one it was made from, not its unshared render mesh) the worker keeps the
    /// interreflections up to date too ([`GridWorker::poll_indirect`]). The system's error when
    /// no thread can be started.
    pub fn start(
        scene: &Scene,
        grids: Vec<Grid>,
        observers: Vec<ObserverDesc>,
        areas: Vec<Option<LuminousArea>>,
        indirect: Option<Indirect>,
        wake: impl Fn() + Send + 'static,
    ) -> Result<GridWorker, Error> {
        let grids = Arc::new(grids);
        let has_observers = !observers.is_empty();
        // The worker's scene: no render description is read by the calculation, and the
        // geometry is only needed for the occluder, so the mesh goes there and not into it.
        let mut own = Some((
            Scene {
                desc: scene.desc.clone(),
                mesh: Mesh::new(),
                ldts: scene.ldts.clone(),
                lights: scene.lights.clone(),
                warnings: Vec::new(),
            },
            scene.mesh.clone(),
            indirect,
            observers,
            areas,
        ));
        let mut worker: Option<Worker> = None;
        let g = grids.clone();
        let serve = move |req: Request, out: &Publish<'_, Request, Output>| {
            // The occluder is built on the worker, at its first request.
            if let Some((scene, mesh, indirect, observers, areas)) = own.take() {
                worker = Some(Worker {
                    scene,
                    occluder: Occluder::new(&mesh),
                    indirect,
                    observers,
                    areas,
                });
            }
            if let Some(w) = &mut worker {
                w.serve(req, &g, out);
            }
        };
        // Of a burst of requests only the newest is computed, with the newest LDTs any of the
        // skipped ones carried.
        let merge = |replaced: Request, newer: Request| Request {
            ldts: newer.ldts.or(replaced.ldts),
            ..newer
        };
        let worker =
            Latest::start("gonio-calc", serve, merge, wake).map_err(|source| Error::Thread {
                what: "calculation",
                source,
            })?;
        Ok(GridWorker {
            grids,
            has_observers,
            worker,
            fresh_indirect: None,
            unseen_grids: false,
            indirect_generation: 0,
            latest: None,
        })
    }

    /// The grids, in the scene file's order.
    pub fn grids(&self) -> &[Grid] {
        &self.grids
    }

    /// Asks for the grids and observers under `lights` (and `ldts`, when the distributions
    /// changed), with interreflections or not. Returns at once.
    pub fn request(&mut self, lights: Vec<Light>, ldts: Option<Distributions>, indirect: bool) {
        let generation = self.worker.generation() + 1;
        self.worker.request(Request {
            generation,
            lights,
            ldts,
            indirect,
            sent: Instant::now(),
        });
    }

    /// Sorts what the worker published into the newest interreflections and grids; true when
    /// there were newer grids.
    fn take_in(&mut self) -> bool {
        let mut newer = false;
        for out in self.worker.take() {
            match out {
                Output::Indirect(c) => {
                    let generation = c.generation;
                    keep_newer(&mut self.fresh_indirect, c, generation, |f| f.generation);
                }
                Output::Grids(c) => {
                    let generation = c.generation;
                    newer |= keep_newer(&mut self.latest, c, generation, |l| l.generation);
                }
            }
        }
        newer
    }

    /// Takes a finished update of the interreflections, newer than the last one taken.
    pub fn poll_indirect(&mut self) -> Option<IndirectComputed> {
        self.take_in_keeping_grids();
        let new = self.fresh_indirect.take()?;
        (new.generation > self.indirect_generation).then(|| {
            self.indirect_generation = new.generation;
            new
        })
    }

    /// [`GridWorker::take_in`] for a caller that looks at the grids later: a grid result
    /// taken here still counts as new for the next [`GridWorker::poll`].
    fn take_in_keeping_grids(&mut self) {
        if self.take_in() {
            self.unseen_grids = true;
        }
    }

    /// Whether interreflections asked for are still being computed.
    pub fn indirect_pending(&self) -> bool {
        self.worker.failure().is_none() && self.indirect_generation < self.worker.generation()
    }

    /// Takes in a finished computation; true when there was a new one.
    pub fn poll(&mut self) -> bool {
        let newer = self.take_in();
        std::mem::take(&mut self.unseen_grids) || newer
    }

    /// The newest results taken in by [`GridWorker::poll`].
    pub fn latest(&self) -> Option<&Computed> {
        self.latest.as_ref()
    }

    /// Whether a request newer than [`GridWorker::latest`] is still being computed.
    pub fn pending(&self) -> bool {
        self.worker.failure().is_none()
            && (!self.grids.is_empty() || self.has_observers)
            && self.latest.as_ref().map_or(0, |c| c.generation) < self.worker.generation()
    }

    /// Why the worker stopped, if it did (a computation panicked): for the panel to say.
    pub fn failure(&self) -> Option<String> {
        self.worker.failure().map(|f| f.0)
    }

    /// Blocks until the newest request is computed (or `timeout` passes); true when it was.
    /// For tests and scripted runs; the frame loop polls instead.
    pub fn wait(&mut self, timeout: Duration) -> bool {
        self.worker.wait(timeout);
        self.take_in_keeping_grids();
        !self.pending()
    }
}

/// Puts `c` (of `generation`) in `slot` unless what is there is as new; true when it did.
fn keep_newer<T>(slot: &mut Option<T>, c: T, generation: u64, of: impl Fn(&T) -> u64) -> bool {
    if slot.as_ref().is_none_or(|old| generation > of(old)) {
        *slot = Some(c);
        true
    } else {
        false
    }
}

/// What the worker thread owns.
struct Worker {
    /// The lights and LDTs as last requested (no mesh: the occluder holds the geometry).
    scene: Scene,
    occluder: Occluder,
    indirect: Option<Indirect>,
    /// The scene's `[[observer]]`s, rated with the grids.
    observers: Vec<ObserverDesc>,
    /// The luminous area of each LDT layer, for the observers.
    areas: Vec<Option<LuminousArea>>,
}

impl Worker {
    /// Computes one request and publishes its interreflections, then its grids.
    fn serve(&mut self, mut req: Request, grids: &[Grid], out: &Publish<'_, Request, Output>) {
        let ldts_changed = req.ldts.is_some();
        if let Some(d) = req.ldts.take() {
            self.scene.ldts = d.ldts;
            self.areas = d.areas;
        }
        self.scene.lights = req.lights;
        let with_indirect = req.indirect && self.indirect.is_some();
        if req.indirect
            && let Some(ind) = &mut self.indirect
        {
            let solved = update(ind, &self.scene, &self.occluder, ldts_changed);
            out.send(Output::Indirect(IndirectComputed {
                generation: req.generation,
                vertex_irradiance: ind.vertex_irradiance(&self.scene.lights),
                solved,
                latency: req.sent.elapsed(),
            }));
        }
        if grids.is_empty() && self.observers.is_empty() {
            return;
        }
        let started = Instant::now();
        let scene = &self.scene;
        let results = grids
            .iter()
            .map(|g| match (&self.indirect, with_indirect) {
                (Some(ind), true) => compute_with_indirect(
                    scene,
                    &self.occluder,
                    g,
                    ind,
                    gonio_files::indirect::gather_rays(scene),
                ),
                _ => compute(scene, &self.occluder, g),
            })
            .collect();
        // The glare as `gonio calc` rates it: the background from the same solution, and no
        // rating without one.
        let observers = rate(
            scene,
            &self.occluder,
            self.observers.clone(),
            &per_light(&scene.lights, &self.areas),
            self.indirect.as_ref().filter(|_| with_indirect),
            gonio_files::indirect::gather_rays(scene),
        );
        out.send(Output::Grids(Computed {
            generation: req.generation,
            results,
            latency: req.sent.elapsed(),
            compute_time: started.elapsed(),
            interreflections: with_indirect,
            observers,
        }));
    }
}

/// Re-solves what no longer fits `scene`'s lights (everything when the LDTs changed): a light
/// moved, or dimmed apart from its group, is taken out of its group's solution and solved alone
/// (`Indirect::update`); returns how many solves it took.
fn update(ind: &mut Indirect, scene: &Scene, occluder: &Occluder, all: bool) -> usize {
    ind.update(scene, occluder, all)
}

#[cfg(test)]
mod tests {
    use super::*;
    use gonio_calc::parse_grids;
    use gonio_render::MemoryAssets;

    /// A 4 m square floor at y = 0 and one isotropic 1,000 cd light 2 m above its centre, with
    /// a 3 × 3 grid on the floor.
    const SCENE: &str = r#"
[camera]
position = [0.0, 5.0, 5.0]
look_at = [0.0, 0.0, 0.0]

[[model]]
path = "floor.obj"

[[light]]
name = "bulb"
ies = "iso.ies"
position = [0.0, 2.0, 0.0]
aim = [0.0, -1.0, 0.0]

[[grid]]
name = "floor"
height = 0.0
min = [-1.5, -1.5]
max = [1.5, 1.5]
spacing = 1.0
"#;

    fn scene() -> (Scene, Vec<Grid>) {
        let mut assets = MemoryAssets::new();
        assets
            .insert(
                "floor.obj",
                "v -2 0 2\nv 2 0 2\nv 2 0 -2\nv -2 0 -2\nf 1 2 3 4\n",
            )
            .insert("iso.ies", ISO_IES);
        loaded(SCENE, "s.toml", &assets)
    }

    /// An isotropic 1,000 cd light.
    const ISO_IES: &str = "IESNA:LM-63-2002\nTILT=NONE\n1 -1 1 3 1 1 2 0 0 0\n1 1 0\n0 90 180\n0\n\
                           1000 1000 1000\n";

    /// The scene `text` (named `file`) loaded from `assets`, and its grids.
    fn loaded(text: &str, file: &str, assets: &MemoryAssets) -> (Scene, Vec<Grid>) {
        let scene = Scene::load(text, file, assets).unwrap();
        (scene, parse_grids(text, file).unwrap())
    }

    #[test]
    fn the_worker_computes_what_the_calculation_gives_for_the_lights_it_was_sent() {
        let (scene, grids) = scene();
        let mut w = GridWorker::start(&scene, grids, Vec::new(), Vec::new(), None, || {}).unwrap();
        assert!(
            w.latest().is_none() && !w.pending(),
            "nothing before a request"
        );
        w.request(scene.lights.clone(), None, false);
        assert!(w.wait(Duration::from_secs(30)));
        let c = w.latest().unwrap();
        // No interreflections were asked for (nor made): the panel says direct light only.
        assert!(!c.interreflections);
        // The centre point is under the light: E = 1000 cd / (2 m)² = 250 lx, by hand.
        let r = &c.results[0];
        assert_eq!(r.lux.len(), 9);
        assert!((r.lux[4] - 250.0).abs() < 0.5, "{}", r.lux[4]);
        // A corner point (±1, ±1): d² = 6, cos ε = 2/√6 → E = 1000 · 2 / 6^1.5.
        let corner = 1000.0 * 2.0 / 6f64.powf(1.5);
        assert!((r.lux[0] - corner).abs() < 0.05 * corner, "{}", r.lux[0]);

        // Dimmed to half and moved: the worker computes the lights it was sent, not the scene's.
        let mut lights = scene.lights.clone();
        lights[0].intensity = 0.5;
        lights[0].position = [0.0, 1.0, 0.0];
        w.request(lights.clone(), None, false);
        assert!(w.wait(Duration::from_secs(30)));
        let r = &w.latest().unwrap().results[0];
        assert!(
            (r.lux[4] - 500.0).abs() < 1.0,
            "0.5 · 1000 / 1² = 500 lx: {}",
            r.lux[4]
        );
        // Off: every point dark.
        lights[0].enabled = false;
        w.request(lights, None, false);
        assert!(w.wait(Duration::from_secs(30)));
        assert!(w.latest().unwrap().results[0].lux.iter().all(|&e| e == 0.0));
    }

    /// A closed 4 × 3 × 4 m box (faces inward), a field array of three isotropic lights (one
    /// light group by default) and a grid on the floor.
    const ROOM: &str = r#"
[[array]]
name = "row"
ies = "iso.ies"
kind = "field"
rows = 1
columns = 3
min = [-1.5, -0.5]
max = [1.5, 0.5]
height = 2.8

[[model]]
path = "box.obj"

[camera]
position = [0.0, 1.5, 1.9]
look_at = [0.0, 1.0, 0.0]

[[grid]]
name = "room floor"
origin = [-1.8, 0.0, 1.8]
u = [3.6, 0.0, 0.0]
v = [0.0, 0.0, -3.6]
spacing = 0.6
"#;

    #[test]
    fn a_member_moved_in_the_viewer_gets_the_lux_of_the_scene_solved_afresh() {
        let mut assets = MemoryAssets::new();
        assets
            .insert(
                "box.obj",
                "mtllib box.mtl\nusemtl grey\n\
                 v -2 0 -2\nv 2 0 -2\nv 2 0 2\nv -2 0 2\n\
                 v -2 3 -2\nv 2 3 -2\nv 2 3 2\nv -2 3 2\n\
                 f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n",
            )
            .insert("box.mtl", "newmtl grey\nKd 0.6 0.6 0.6\n")
            .insert("iso.ies", ISO_IES);
        let (scene, grids) = loaded(ROOM, "room.toml", &assets);
        let occluder = Occluder::new(&scene.mesh);
        let settings = |s: &Scene| {
            gonio_radiosity::Settings::for_mesh(&s.mesh, Some(0.5), None, Some(64)).unwrap()
        };
        let prepare =
            |s: &Scene| Indirect::prepare(s, &occluder, settings(s), None, &|_| {}).unwrap();
        let ind = prepare(&scene);
        assert_eq!(ind.solutions().len(), 1, "the array is one group");
        let mut w = GridWorker::start(
            &scene,
            grids.clone(),
            Vec::new(),
            Vec::new(),
            Some(ind),
            || {},
        )
        .unwrap();
        // Member 2 moved toward a corner, as a drag in the viewer leaves it.
        let mut moved = scene.clone();
        moved.lights[1].position = [1.2, 2.5, 1.2];
        w.request(moved.lights.clone(), None, true);
        assert!(w.wait(Duration::from_secs(120)));
        let c = w.latest().unwrap();
        assert!(c.interreflections);
        // The scene as saved and loaded again: its three lights solved afresh.
        let fresh = prepare(&moved);
        let rays = gonio_files::indirect::gather_rays(&moved);
        let want = gonio_calc::compute_with_indirect(&moved, &occluder, &grids[0], &fresh, rays);
        let direct = gonio_calc::compute(&moved, &occluder, &grids[0]);
        for (k, (have, want)) in c.results[0].lux.iter().zip(&want.lux).enumerate() {
            let reflected = want - direct.lux[k];
            assert!(
                reflected > 1.0,
                "point {k}: the box reflects {reflected} lx"
            );
            // The solutions agree to the bounces' tolerance (0.1 % of the total).
            assert!(
                (have - want).abs() <= 2e-3 * want,
                "point {k}: {have} lx in the viewer, {want} lx solved afresh"
            );
        }
    }

    #[test]
    fn the_worker_rates_the_observers_for_the_lights_and_areas_it_was_sent() {
        // The floor and one isotropic 1,000 cd light whose file states a 0.6 m square opening,
        // 2 m up; an observer's eye 1.2 m up, 2 m in front of it, looking level towards it.
        let ies = "IESNA:LM-63-2002\nTILT=NONE\n1 -1 1 3 1 1 2 0.6 0.6 0\n1 1 0\n0 90 180\n0\n\
                   1000 1000 1000\n";
        let text = SCENE.replace("iso.ies", "panel.ies")
            + "[[observer]]\nname = \"desk\"\nposition = [0, 1.2, 2]\ndirection = [0, 0, -1]\n";
        let mut assets = MemoryAssets::new();
        assets
            .insert(
                "floor.obj",
                "v -2 0 2\nv 2 0 2\nv 2 0 -2\nv -2 0 -2\nf 1 2 3 4\n",
            )
            .insert("panel.ies", ies);
        let (scene, grids) = loaded(&text, "s.toml", &assets);
        let observers = gonio_scene::desc::parse_observers(&text, "s.toml").unwrap();
        let areas = gonio_calc::observers::layer_areas(&scene, &assets);
        let mut w = GridWorker::start(&scene, grids, observers, areas, None, || {}).unwrap();
        let rated = |w: &mut GridWorker, lights: Vec<Light>, d: Option<Distributions>| {
            w.request(lights, d, false);
            assert!(w.wait(Duration::from_secs(30)));
            w.latest().unwrap().observers[0].clone()
        };
        let o = rated(&mut w, scene.lights.clone(), None);
        // Without interreflections the background is unknown: listed, not rated, as in calc.
        assert!(!o.rated && o.pass().is_none(), "{}", o.ugr_text());
        // By hand: the light is 0.8 m up and 2 m ahead, so d² = 4.64 and the eye is
        // γ = acos(0.8 / √4.64) from the light's axis; L = I / (A cos γ), ω = A cos γ / d².
        let cos_g = 0.8 / 4.64f64.sqrt();
        let (lum, omega) = (1000.0 / (0.36 * cos_g), 0.36 * cos_g / 4.64);
        let t = &o.result.terms;
        assert_eq!(t.len(), 1, "{:?}", o.result.not_counted);
        assert!(
            (t[0].luminance / lum - 1.0).abs() < 0.01,
            "L {} against {lum}",
            t[0].luminance
        );
        assert!(
            (t[0].solid_angle / omega - 1.0).abs() < 1e-3,
            "ω {}",
            t[0].solid_angle
        );
        // A file stating no area (as an LDT image): the light cannot be rated.
        let none = Distributions {
            ldts: scene.ldts.clone(),
            areas: vec![None],
        };
        let o = rated(&mut w, scene.lights.clone(), Some(none));
        assert_eq!(o.result.not_counted, [(0, gonio_calc::NotCounted::NoArea)]);
        // Its area back, and the light switched off in the viewer: not counted, as off.
        let back = Distributions {
            ldts: scene.ldts.clone(),
            areas: gonio_calc::observers::layer_areas(&scene, &assets),
        };
        let mut off = scene.lights.clone();
        off[0].enabled = false;
        let o = rated(&mut w, off, Some(back));
        assert_eq!(o.result.not_counted, [(0, gonio_calc::NotCounted::Off)]);
    }

    #[test]
    fn a_burst_of_requests_ends_on_the_newest() {
        let (scene, grids) = scene();
        let mut w = GridWorker::start(&scene, grids, Vec::new(), Vec::new(), None, || {}).unwrap();
        let mut lights = scene.lights.clone();
        for k in 1..=50 {
            lights[0].intensity = f64::from(k) / 50.0;
            w.request(lights.clone(), None, false);
        }
        assert!(w.wait(Duration::from_secs(30)));
        let c = w.latest().unwrap();
        assert_eq!(c.generation, 50);
        assert!(
            (c.results[0].lux[4] - 250.0).abs() < 0.5,
            "the last intensity (1.0) counts"
        );
    }
}
