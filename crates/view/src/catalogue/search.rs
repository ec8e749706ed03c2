//! The search and the thread it runs on: [`CatalogueWorker`] searches the catalogue for the
//! newest request of a burst and hands back the hits with their polar diagrams, made from the
//! files themselves.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use gonio_catalogue::{Catalogue, SearchOptions, query_shape, read_source};

use super::{NEAREST, Suggestion};
use crate::error::Error;
use crate::polar::{PolarCurves, polar_curves_fn};
use crate::worker::{Latest, Publish};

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
