//! The catalogue in the viewer (`--catalogue lights.sqlite`): the [`NEAREST`] catalogue
//! luminaires closest to the previewed LDT or to a scene light's distribution, and swapping one
//! of them in.
//!
//! The search (gonio-catalogue's, the one `gonio catalogue search` runs) happens on a thread of
//! its own, [`CatalogueWorker`], because at 10⁵ rows it takes tens of milliseconds: on start,
//! when the panel's light changes, when a light gets another file from the panel and after each
//! save of the previewed file. As with the grids, only the newest request of a burst is searched
//! and a finished search wakes the event loop. Each result carries the polar diagrams of the
//! query and of every hit (the hit's turned by its matching rotation, so the two compare in one
//! frame), made on the worker from the files themselves.
//!
//! The query is the distribution a light had before anything was picked from the list (its
//! [`Original`]), so clicking through the hits keeps the list still. Picking a hit is a
//! [`Swap`]: the hit's file, the source key it is written under (`photometry` for IES and
//! EULUMDAT files, `ldt` for LDT images; its path relative to the scene file where the two share
//! a folder above the root) and the orientation turned by the hit's rotation, so that the swapped
//! luminaire throws its light where the query did. [`apply_swap`] puts it into the
//! [`ViewState`], whose Ctrl+S then writes it like any other edit. Going back restores the
//! original source and orientation. All of this is plain data, tested without a window; the
//! frame loop (`app/`) only reads the files and fills the texture array.

use std::collections::BTreeMap;
use std::path::{Component, Path, PathBuf};
use std::time::{Duration, Instant};

use glam::DVec3;
use gonio_catalogue::{Catalogue, Hit, SearchOptions, query_shape, read_source};
use gonio_render::LightSource;

use crate::error::Error;
use crate::polar::{PolarCurves, polar_curves_fn};
use crate::state::{Edit, LightEdit, ViewState};
use crate::worker::{Latest, Publish};

/// How many hits the panel lists.
pub const NEAREST: usize = 5;

/// One hit as the panel shows it.
#[derive(Debug, Clone)]
pub struct Suggestion {
    /// The catalogue's row, as `gonio catalogue search` reports it.
    pub hit: Hit,
    /// Its polar diagram turned by the hit's rotation; `None` when its file no longer reads.
    pub polar: Option<PolarCurves>,
}

impl Suggestion {
    /// The line the panel's tooltip (and `-v`) shows: rank, name, manufacturer, the figures
    /// `gonio catalogue search` prints and the file (every file, for copies of one file).
    pub fn line(&self, rank: usize) -> String {
        let h = &self.hit;
        let rotation = h
            .rotation_deg
            .map_or_else(|| "—".to_owned(), |r| format!("{r:.1}°"));
        format!(
            "{rank}. {} · {} · distance {:.4} · {:.1}% · rotate {rotation} · scale {:.3} · {:.0} lm · {}",
            name_of(h),
            h.manufacturer.as_deref().unwrap_or("—"),
            h.distance,
            h.similarity_percent,
            h.scale,
            h.lumens,
            h.paths.join(", ")
        )
    }
}

/// A hit's name: its luminaire name and number where the file states them, else the file's name
/// (with its lamp set).
pub fn name_of(h: &Hit) -> String {
    let named: Vec<&str> = [h.luminaire.as_deref(), h.number.as_deref()]
        .into_iter()
        .flatten()
        .filter(|s| !s.trim().is_empty())
        .collect();
    let base = if named.is_empty() {
        Path::new(&h.path)
            .file_name()
            .map_or_else(|| h.path.clone(), |n| n.to_string_lossy().into_owned())
    } else {
        named.join(" ")
    };
    match h.lamp_set {
        Some(s) if s > 1 => format!("{base} (lamp set {s})"),
        _ => base,
    }
}

/// What one search found.
#[derive(Debug, Clone)]
pub struct Found {
    /// The hits, best first.
    pub suggestions: Vec<Suggestion>,
    /// The query's polar diagram.
    pub query_polar: PolarCurves,
    /// Rows searched.
    pub rows: usize,
}

/// One finished search.
#[derive(Debug, Clone)]
pub struct Searched {
    /// The request's generation.
    pub generation: u64,
    /// The light it was for.
    pub light: usize,
    /// The hits, or why there are none (the query does not read, the catalogue failed).
    pub outcome: Result<Found, String>,
    /// From the request to the result.
    pub latency: Duration,
}

struct Request {
    generation: u64,
    light: usize,
    query: PathBuf,
    sent: Instant,
}

/// The catalogue, opened once, and the thread that searches it.
pub struct CatalogueWorker {
    worker: Latest<Request, Searched>,
    /// The newest search taken in by [`CatalogueWorker::poll`] (or its generation).
    taken: u64,
    /// The light of the newest request: a failed worker's answer is for it.
    last_light: usize,
    /// Whether a failure of the worker was handed out already.
    failure_told: bool,
}

impl CatalogueWorker {
    /// Starts searching `catalogue` (opened by the caller, so a bad file fails before any
    /// window); `wake` is called from the worker after each search. The system's error when no
    /// thread can be started.
    pub fn start(
        catalogue: Catalogue,
        wake: impl Fn() + Send + 'static,
    ) -> Result<CatalogueWorker, Error> {
        let serve = move |r: Request, out: &Publish<'_, Request, Searched>| {
            let outcome = search(&catalogue, &r.query);
            out.send(Searched {
                generation: r.generation,
                light: r.light,
                outcome,
                latency: r.sent.elapsed(),
            });
        };
        // Only the newest of a burst matters.
        let worker =
            Latest::start("gonio-catalogue", serve, |_, newer| newer, wake).map_err(|source| {
                Error::Thread {
                    what: "catalogue search",
                    source,
                }
            })?;
        Ok(CatalogueWorker {
            worker,
            taken: 0,
            last_light: 0,
            failure_told: false,
        })
    }

    /// Asks for the hits nearest the distribution in the file `query`, for light `light`;
    /// returns the request's generation.
    pub fn request(&mut self, light: usize, query: PathBuf) -> u64 {
        self.last_light = light;
        let generation = self.worker.generation() + 1;
        self.worker.request(Request {
            generation,
            light,
            query,
            sent: Instant::now(),
        })
    }

    /// The newest finished search, if one finished since the last call; a search that
    /// panicked is answered once, as an error for the newest request's light.
    pub fn poll(&mut self) -> Option<Searched> {
        let newest = self.worker.take().into_iter().max_by_key(|s| s.generation);
        if let Some(s) = newest.filter(|s| s.generation > self.taken) {
            self.taken = s.generation;
            return Some(s);
        }
        let failure = self.worker.failure().filter(|_| !self.failure_told)?;
        self.failure_told = true;
        self.taken = self.worker.generation();
        Some(Searched {
            generation: self.taken,
            light: self.last_light,
            outcome: Err(format!("the catalogue search failed: {}", failure.0)),
            latency: Duration::ZERO,
        })
    }

    /// Whether the newest request has not been answered yet.
    pub fn pending(&self) -> bool {
        self.taken < self.worker.generation() && !self.failure_told
    }

    /// Waits up to `timeout` until the newest request is answered (scripted runs end on its
    /// list), leaving the answer for [`CatalogueWorker::poll`]; whether it was.
    pub fn wait(&self, timeout: Duration) -> bool {
        self.worker.wait(timeout)
    }
}

/// The polar diagram of a distribution file turned by `rotation_deg` about its axis
/// (`I(θ, φ − α)`); `None` when the bytes do not read.
fn polar_of(bytes: &[u8], rotation_deg: f64) -> Option<PolarCurves> {
    let f = read_source(bytes).ok()?.into_intensity();
    let a = rotation_deg.to_radians();
    let tau = std::f64::consts::TAU;
    Some(polar_curves_fn(|t, p| f(t, (p - a).rem_euclid(tau)), 2.0))
}

/// The search itself: the query's shape, the [`NEAREST`] hits and the polar diagrams.
pub fn search(catalogue: &Catalogue, query: &Path) -> Result<Found, String> {
    let name = query.display();
    let bytes = std::fs::read(query).map_err(|e| format!("{name}: cannot read: {e}"))?;
    let shape = query_shape(&bytes).map_err(|e| format!("{name}: {e}"))?;
    let opts = SearchOptions {
        n: NEAREST,
        ..SearchOptions::default()
    };
    let (hits, stats) = catalogue.search(&shape, &opts).map_err(|e| e.to_string())?;
    let query_polar = polar_of(&bytes, 0.0).ok_or_else(|| format!("{name}: does not read"))?;
    let suggestions = hits
        .into_iter()
        .map(|hit| {
            let polar = std::fs::read(&hit.path)
                .ok()
                .and_then(|b| polar_of(&b, hit.rotation_deg.unwrap_or(0.0)));
            Suggestion { hit, polar }
        })
        .collect();
    Ok(Found {
        suggestions,
        query_polar,
        rows: stats.rows,
    })
}

/// What a light was before the first pick from the list: what "back" restores, and the query.
#[derive(Debug, Clone, PartialEq)]
pub struct Original {
    /// Its distribution.
    pub source: LightSource,
    /// Its orientation O.
    pub orient: [f64; 3],
}

/// A hit put into a light.
#[derive(Debug, Clone, PartialEq)]
pub struct Swap {
    /// The light.
    pub light: usize,
    /// The file to read, as the catalogue stores it.
    pub file: PathBuf,
    /// The source as the scene file will name it.
    pub source: LightSource,
    /// O turned by the hit's rotation from the original's.
    pub orient: [f64; 3],
}

/// The catalogue's part of the panel: the list, what was picked and what it replaced.
#[derive(Debug, Clone, Default)]
pub struct CataloguePanel {
    /// The catalogue file, for the heading.
    pub file: String,
    /// The light the list is for (a scene's; the previewed light is 0).
    pub light: usize,
    /// The newest hits (for `light`).
    pub suggestions: Vec<Suggestion>,
    /// The query's polar diagram.
    pub query_polar: Option<PolarCurves>,
    /// Rows searched by the newest search.
    pub rows: usize,
    /// Why the newest search found nothing.
    pub error: Option<String>,
    /// A newer search is running.
    pub pending: bool,
    /// The newest search's latency, ms.
    pub latency_ms: f64,
    /// The hit swapped into `light`, as an index into `suggestions`.
    pub chosen: Option<usize>,
    /// Per light, what it was before its first pick.
    originals: BTreeMap<usize, Original>,
}

impl CataloguePanel {
    /// An empty panel for the catalogue `file`.
    pub fn new(file: impl Into<String>) -> CataloguePanel {
        CataloguePanel {
            file: file.into(),
            pending: true,
            ..CataloguePanel::default()
        }
    }

    /// What light `i` was before its first pick, if one was picked.
    pub fn original(&self, i: usize) -> Option<&Original> {
        self.originals.get(&i)
    }

    /// The source the list of light `i` is searched for: its original, else its current one.
    pub fn query_source<'a>(&'a self, state: &'a ViewState, i: usize) -> Option<&'a LightSource> {
        self.originals
            .get(&i)
            .map(|o| &o.source)
            .or_else(|| state.lights().get(i).map(|l| &l.desc.source))
    }

    /// Takes in a finished search (one for another light than the panel's now is dropped).
    pub fn take(&mut self, s: Searched) {
        if s.light != self.light {
            return;
        }
        self.latency_ms = s.latency.as_secs_f64() * 1e3;
        self.chosen = None;
        match s.outcome {
            Ok(found) => {
                self.suggestions = found.suggestions;
                self.query_polar = Some(found.query_polar);
                self.rows = found.rows;
                self.error = None;
            }
            Err(e) => {
                self.suggestions.clear();
                self.query_polar = None;
                self.error = Some(e);
            }
        }
    }

    /// Shows the list of light `i` from now on (a search for it is to be requested).
    pub fn select(&mut self, i: usize) {
        if i != self.light {
            self.light = i;
            self.suggestions.clear();
            self.query_polar = None;
            self.error = None;
            self.chosen = None;
        }
        self.pending = true;
    }

    /// Light `i` got a distribution from elsewhere (a file picked in the panel, the previewed
    /// file saved): it is the new original, and nothing of the list is in it.
    pub fn forget(&mut self, i: usize) {
        self.originals.remove(&i);
        if i == self.light {
            self.chosen = None;
        }
    }

    /// The swap that puts hit `k` of the list into the panel's light, remembering what the light
    /// was before its first pick. `scene` is the scene file (`None` in preview: the path stays
    /// as the catalogue stores it). `None` when there is no such hit or light.
    pub fn plan_pick(&mut self, k: usize, state: &ViewState, scene: Option<&Path>) -> Option<Swap> {
        let hit = &self.suggestions.get(k)?.hit;
        let light = state.lights().get(self.light)?;
        let original = self
            .originals
            .entry(self.light)
            .or_insert_with(|| Original {
                source: light.desc.source.clone(),
                orient: light.desc.orient,
            })
            .clone();
        let orient = turned(
            light.desc.aim,
            original.orient,
            hit.rotation_deg.unwrap_or(0.0),
        );
        Some(Swap {
            light: self.light,
            file: PathBuf::from(&hit.path),
            source: source_for(hit, scene),
            orient,
        })
    }

    /// Marks hit `k` as the one in the light (after its swap was applied).
    pub fn picked(&mut self, k: usize) {
        self.chosen = Some(k);
    }

    /// Ends the panel light's pick: its original, to be restored (`None` when nothing was
    /// picked).
    pub fn back(&mut self) -> Option<(usize, Original)> {
        self.chosen = None;
        let o = self.originals.remove(&self.light)?;
        Some((self.light, o))
    }
}

/// O turned about S by `degrees` the way φ runs (from O towards P = O × S), so a distribution
/// turned by α in its own frame (`I(θ, φ − α)`, the catalogue's rotation) is what the light
/// throws with its own distribution in the turned frame.
pub fn turned(aim: [f64; 3], orient: [f64; 3], degrees: f64) -> [f64; 3] {
    let s = DVec3::from(aim).normalize();
    let o = DVec3::from(orient).normalize();
    let p = o.cross(s);
    let (sin, cos) = degrees.to_radians().sin_cos();
    (o * cos + p * sin).into()
}

/// How a hit is named in the scene: `photometry` for IES and EULUMDAT files (read by content),
/// `ldt` for LDT images; the path relative to the scene file's folder where possible.
pub fn source_for(hit: &Hit, scene: Option<&Path>) -> LightSource {
    let file = Path::new(&hit.path);
    let written = scene
        .and_then(|s| relative_to(gonio_files::folder_of(s), file))
        .unwrap_or_else(|| file.to_path_buf())
        .to_string_lossy()
        .into_owned();
    if hit.format == "LDT" {
        LightSource::Ldt(written)
    } else {
        LightSource::Photometry(written)
    }
}

/// `target` relative to the folder `base` (with `..` where it lies beside it), when the two
/// share more than the root; `None` otherwise (then the absolute path is written).
pub fn relative_to(base: &Path, target: &Path) -> Option<PathBuf> {
    let absolute = |p: &Path| {
        std::fs::canonicalize(p).unwrap_or_else(|_| {
            std::env::current_dir()
                .map(|d| d.join(p))
                .unwrap_or_else(|_| p.to_path_buf())
        })
    };
    let (base, target) = (absolute(base), absolute(target));
    let b: Vec<Component> = base.components().collect();
    let t: Vec<Component> = target.components().collect();
    let common = b.iter().zip(&t).take_while(|(x, y)| x == y).count();
    let shared = b[..common]
        .iter()
        .filter(|c| matches!(c, Component::Normal(_)))
        .count();
    if shared == 0 || common == t.len() {
        return None;
    }
    let mut out = PathBuf::new();
    for _ in common..b.len() {
        out.push("..");
    }
    for c in &t[common..] {
        out.push(c.as_os_str());
    }
    Some(out)
}

/// Puts a swap into the lights: the light's source (its LDT already in `layer`, candela
/// `ldt_candela` at LDT 1.0) and its turned orientation.
pub fn apply_swap(
    state: &mut ViewState,
    swap: &Swap,
    layer: usize,
    ldt_candela: f64,
) -> Result<(), Error> {
    state.set_source(swap.light, swap.source.clone(), layer, ldt_candela)?;
    state.apply(Edit::Light(swap.light, LightEdit::Orient(swap.orient)))
}

/// Restores what a light was before its first pick (its LDT already back in `layer`).
pub fn restore(
    state: &mut ViewState,
    light: usize,
    original: &Original,
    layer: usize,
    ldt_candela: f64,
) -> Result<(), Error> {
    state.set_source(light, original.source.clone(), layer, ldt_candela)?;
    state.apply(Edit::Light(light, LightEdit::Orient(original.orient)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use gonio_catalogue::{IndexWriter, content_hash, describe};
    use gonio_ldt::{BakeOptions, Frame, Ldt};

    const FIXTURES: [&str; 3] = [
        // A real asymmetric luminaire (Isym 0, 72 C-planes), a rotational one and a quadrant one.
        "eulumdat/valid/corpus/123VincentB+eulumdat-py/sample8.ldt",
        "eulumdat/valid/corpus/123VincentB+eulumdat-py/sample5.ldt",
        "eulumdat/valid/corpus/123VincentB+eulumdat-py/sample9.ldt",
    ];

    fn fixtures() -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures")
    }

    /// The three fixtures copied into `dir/cat/` and indexed, as `gonio catalogue index` would
    /// (absolute paths), into `dir/lights.sqlite`; returns the copies.
    fn small_catalogue(dir: &Path) -> (PathBuf, Vec<PathBuf>) {
        let cat = dir.join("cat");
        std::fs::create_dir_all(&cat).unwrap();
        let db = dir.join("lights.sqlite");
        let mut w = IndexWriter::create(&db).unwrap();
        let mut copies = Vec::new();
        for f in FIXTURES {
            let to = cat.join(Path::new(f).file_name().unwrap());
            std::fs::copy(fixtures().join(f), &to).unwrap();
            let to = std::fs::canonicalize(&to).unwrap();
            let bytes = std::fs::read(&to).unwrap();
            let entries = describe(&bytes).unwrap();
            w.add(&to.to_string_lossy(), &content_hash(&bytes), &entries)
                .unwrap();
            copies.push(to);
        }
        w.finish().unwrap();
        (db, copies)
    }

    /// The test room copied into `dir/room/`, its luminaire lit by `ldt = "query.exr"`.
    fn room_with(dir: &Path, query: &Ldt) -> PathBuf {
        let room = dir.join("room");
        std::fs::create_dir_all(&room).unwrap();
        let src = fixtures().join("scenes/test-room");
        for f in ["test-room.obj", "test-room.mtl"] {
            std::fs::copy(src.join(f), room.join(f)).unwrap();
        }
        let toml = std::fs::read_to_string(src.join("test-room.toml"))
            .unwrap()
            .replace("ies = \"downlight.ies\"", "ldt = \"query.exr\"");
        std::fs::write(room.join("test-room.toml"), toml).unwrap();
        std::fs::write(
            room.join("query.exr"),
            query.encode(gonio_ldt::Format::Exr).unwrap(),
        )
        .unwrap();
        room.join("test-room.toml")
    }

    fn intensity(file: &Path) -> Box<dyn Fn(f64, f64) -> f64 + Send + Sync> {
        read_source(&std::fs::read(file).unwrap())
            .unwrap()
            .into_intensity()
    }

    /// Relative RMS difference of two luminaires seen from the world, over the lower
    /// hemisphere every 5°, after the least-squares scale of `b` onto `a`: how differently they
    /// light the room, whatever their lumens.
    fn world_difference(a: &dyn Fn([f64; 3]) -> f64, b: &dyn Fn([f64; 3]) -> f64) -> f64 {
        let mut pairs = Vec::new();
        for i in 1..18 {
            for j in 0..72 {
                let (t, p) = ((5.0 * i as f64).to_radians(), (5.0 * j as f64).to_radians());
                let d = [t.sin() * p.cos(), -t.cos(), t.sin() * p.sin()];
                pairs.push((a(d), b(d)));
            }
        }
        let ab: f64 = pairs.iter().map(|(x, y)| x * y).sum();
        let bb: f64 = pairs.iter().map(|(_, y)| y * y).sum();
        let aa: f64 = pairs.iter().map(|(x, _)| x * x).sum();
        let k = ab / bb;
        let err: f64 = pairs.iter().map(|(x, y)| (x - k * y).powi(2)).sum();
        (err / aa).sqrt()
    }

    #[test]
    fn each_file_of_a_small_catalogue_finds_itself_first() {
        let dir = tempfile::tempdir().unwrap();
        let (db, copies) = small_catalogue(dir.path());
        let cat = Catalogue::open(&db).unwrap();
        for f in &copies {
            let found = search(&cat, f).unwrap();
            assert_eq!(found.rows, 3);
            assert_eq!(found.suggestions.len(), 3, "fewer rows than NEAREST: all");
            let first = &found.suggestions[0];
            assert_eq!(Path::new(&first.hit.path), f);
            assert!(first.hit.distance < 1e-3, "{}", first.hit.distance);
            assert!((first.hit.scale - 1.0).abs() < 0.01, "{}", first.hit.scale);
            assert!(first.polar.is_some());
            // The others are farther, in order.
            let d: Vec<f64> = found.suggestions.iter().map(|s| s.hit.distance).collect();
            assert!(
                d.windows(2).all(|w| w[0] <= w[1]) && d[1] > 10.0 * d[0],
                "{d:?}"
            );
        }
        let e = search(&cat, &dir.path().join("gone.exr")).unwrap_err();
        assert!(e.contains("gone.exr: cannot read"), "{e}");
        std::fs::write(dir.path().join("junk.exr"), b"not a distribution").unwrap();
        let e = search(&cat, &dir.path().join("junk.exr")).unwrap_err();
        assert!(
            e.starts_with(&format!("{}:", dir.path().join("junk.exr").display())),
            "{e}"
        );
    }

    #[test]
    fn the_worker_answers_the_newest_request_off_the_calling_thread() {
        let dir = tempfile::tempdir().unwrap();
        let (db, copies) = small_catalogue(dir.path());
        let woken = std::sync::Arc::new(std::sync::atomic::AtomicUsize::new(0));
        let w2 = woken.clone();
        let mut w = CatalogueWorker::start(Catalogue::open(&db).unwrap(), move || {
            w2.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
        })
        .unwrap();
        assert!(!w.pending() && w.poll().is_none());
        w.request(0, copies[0].clone());
        let newest = w.request(2, copies[2].clone());
        assert!(w.pending());
        assert!(w.wait(Duration::from_secs(60)), "no answer");
        let s = w.poll().unwrap();
        assert_eq!((s.generation, s.light), (newest, 2));
        let found = s.outcome.unwrap();
        assert_eq!(Path::new(&found.suggestions[0].hit.path), copies[2]);
        assert!(!w.pending() && w.poll().is_none(), "taken once");
        assert!(woken.load(std::sync::atomic::Ordering::SeqCst) >= 1);
    }

    #[test]
    fn a_picked_hit_is_turned_to_light_the_room_as_the_query_and_saved_as_photometry() {
        let dir = tempfile::tempdir().unwrap();
        let (db, copies) = small_catalogue(dir.path());
        let asym = &copies[0];
        // The query: the asymmetric luminaire turned by 40° about its axis, I(θ, φ − 40°),
        // baked into an LDT image (as a designer's painted file would be).
        let f = intensity(asym);
        let alpha = 40f64.to_radians();
        let tau = std::f64::consts::TAU;
        let query = Ldt::bake_fn(
            |t, p| f(t, (p - alpha).rem_euclid(tau)),
            &BakeOptions {
                size: 128,
                samples: 2,
                source: None,
            },
        );
        let scene = room_with(dir.path(), &query);
        let (loaded, _) = crate::session::load_scene(&scene, Some(32)).unwrap();
        let mut state = ViewState::from_scene(&loaded);
        state.take_dirty();
        let before = state.lights()[0].desc.clone();

        let mut panel = CataloguePanel::new(db.display().to_string());
        let cat = Catalogue::open(&db).unwrap();
        let q = scene
            .parent()
            .unwrap()
            .join(panel.query_source(&state, 0).unwrap().path());
        panel.take(Searched {
            generation: 1,
            light: 0,
            outcome: search(&cat, &q),
            latency: Duration::ZERO,
        });
        let first = &panel.suggestions[0].hit;
        assert_eq!(Path::new(&first.path), asym.as_path());
        let rot = first.rotation_deg.unwrap();
        assert!((rot - 40.0).abs() < 2.0, "rotation {rot}°");

        let swap = panel.plan_pick(0, &state, Some(&scene)).unwrap();
        assert_eq!(
            swap.source,
            LightSource::Photometry("../cat/sample8.ldt".into())
        );
        assert_eq!(swap.file, *asym);
        apply_swap(&mut state, &swap, 0, 1.0).unwrap();
        panel.picked(0);
        let after = state.lights()[0].desc.clone();
        assert!(state.take_dirty().lights && state.is_modified());
        assert_eq!(after.source, swap.source);
        assert_eq!(after.aim, before.aim);

        // Seen from the room, the swapped luminaire in its turned frame throws the query's
        // light; in the original frame it would not.
        let frame = |o: [f64; 3]| Frame::new(before.aim, o).unwrap();
        let (fq, fs, f0) = (
            frame(before.orient),
            frame(after.orient),
            frame(before.orient),
        );
        let seen_query = |d: [f64; 3]| {
            let (t, p) = fq.angles(d).unwrap();
            query.intensity_angles(t, p)
        };
        let seen_swapped = |d: [f64; 3]| {
            let (t, p) = fs.angles(d).unwrap();
            f(t, p)
        };
        let seen_unturned = |d: [f64; 3]| {
            let (t, p) = f0.angles(d).unwrap();
            f(t, p)
        };
        let turned_err = world_difference(&seen_query, &seen_swapped);
        let unturned_err = world_difference(&seen_query, &seen_unturned);
        assert!(turned_err < 0.05, "turned: {turned_err}");
        assert!(
            unturned_err > 4.0 * turned_err,
            "{unturned_err} vs {turned_err}"
        );

        // Ctrl+S writes the path relative to the scene under `photometry`, and the scene loads
        // again with the catalogue's file.
        assert!(crate::session::save_scene(&scene, state.saved(), state.lights(), true).unwrap());
        let text = std::fs::read_to_string(&scene).unwrap();
        assert!(
            text.contains("photometry = \"../cat/sample8.ldt\""),
            "{text}"
        );
        assert!(!text.contains("ldt = \"query.exr\""), "{text}");
        let (again, _) = crate::session::load_scene(&scene, Some(32)).unwrap();
        assert_eq!(again.desc.lights[0].source, swap.source);
        let o = again.desc.lights[0].orient;
        assert!(
            (DVec3::from(o) - DVec3::from(after.orient)).length() < 1e-5,
            "{o:?} vs {:?}",
            after.orient
        );
    }

    #[test]
    fn back_restores_the_original_and_the_query_stays_the_original() {
        let dir = tempfile::tempdir().unwrap();
        let (db, copies) = small_catalogue(dir.path());
        let cat = Catalogue::open(&db).unwrap();
        let mut state = ViewState::new(vec![crate::state::tests::light("a", 0)]);
        let original = state.lights()[0].desc.clone();
        let mut panel = CataloguePanel::new("lights.sqlite");
        assert!(panel.back().is_none(), "nothing picked");
        panel.take(Searched {
            generation: 1,
            light: 0,
            outcome: search(&cat, &copies[0]),
            latency: Duration::ZERO,
        });
        // Two picks in a row: the second turns from the original, not from the first pick.
        for k in [1, 0] {
            let swap = panel.plan_pick(k, &state, None).unwrap();
            let rot = panel.suggestions[k].hit.rotation_deg.unwrap_or(0.0);
            let want = turned(original.aim, original.orient, rot);
            assert!((DVec3::from(swap.orient) - DVec3::from(want)).length() < 1e-12);
            // No scene file: the catalogue's absolute path.
            assert_eq!(swap.source.path(), panel.suggestions[k].hit.path);
            apply_swap(&mut state, &swap, 1, 2.0).unwrap();
            panel.picked(k);
            assert_eq!(panel.query_source(&state, 0), Some(&original.source));
        }
        let (i, o) = panel.back().unwrap();
        assert_eq!(i, 0);
        restore(&mut state, i, &o, 0, 900.0).unwrap();
        let l = &state.lights()[0];
        assert_eq!(
            (l.desc.source.clone(), l.layer),
            (original.source.clone(), 0)
        );
        assert!((DVec3::from(l.desc.orient) - DVec3::from(original.orient)).length() < 1e-12);
        assert_eq!(panel.chosen, None);
        assert!(panel.back().is_none());
        // Another light: the list goes, and a result for the old light is dropped.
        panel.select(3);
        assert!(panel.suggestions.is_empty() && panel.pending);
        panel.take(Searched {
            generation: 2,
            light: 0,
            outcome: search(&cat, &copies[0]),
            latency: Duration::ZERO,
        });
        assert!(panel.suggestions.is_empty());
    }

    #[test]
    fn turning_follows_phi_and_paths_are_made_relative_where_they_can() {
        // S = −Y, O = +X: φ = 90° is P = O × S = −Z.
        let o = turned([0.0, -1.0, 0.0], [1.0, 0.0, 0.0], 90.0);
        assert!((DVec3::from(o) - DVec3::NEG_Z).length() < 1e-12, "{o:?}");
        let rel = |b: &str, t: &str| relative_to(Path::new(b), Path::new(t));
        assert_eq!(
            rel("/nowhere/a/b", "/nowhere/a/c/d.ies"),
            Some(PathBuf::from("../c/d.ies"))
        );
        assert_eq!(
            rel("/nowhere/a", "/nowhere/a/x.ldt"),
            Some(PathBuf::from("x.ldt"))
        );
        assert_eq!(
            rel("/nowhere/a", "/elsewhere/x.ldt"),
            None,
            "only the root shared"
        );
    }
}
