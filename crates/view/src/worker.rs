//! The viewer's one background worker: requests in, the newest wins, results out.
//!
//! The grids, the interreflections and the catalogue search all take longer than a frame, and
//! while one is computed the user keeps dragging a slider: only the newest request matters. A
//! [`Latest`] holds at most one waiting request (a newer one replaces it, [`Latest::request`]
//! merging what the replaced one carried that the newer one does not) and a queue of results
//! that the worker publishes as they are ready, several per request if it likes (the
//! interreflections first, the grids after them).
//!
//! One mutex and one condition variable: the worker sleeps on it until a request or the end
//! comes, and [`Latest::wait`] sleeps on it until the newest request is served, so nothing
//! polls with `sleep`. A panic in the worker is caught and reported as [`Failure`] rather than
//! poisoning the lock (which is recovered anyway: the state is plain data, valid at every
//! step), and a thread that cannot be started is an error of [`Latest::start`], not a worker
//! that silently never answers.

use std::collections::VecDeque;
use std::panic::AssertUnwindSafe;
use std::sync::{Arc, Condvar, Mutex, MutexGuard, PoisonError};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// The worker stopped because serving a request panicked: what the panic said.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Failure(pub String);

/// What the two sides share.
struct State<Req, Out> {
    /// The newest request not yet taken by the worker, and its generation.
    next: Option<(u64, Req)>,
    /// Results published and not yet taken, oldest first.
    outputs: VecDeque<Out>,
    /// The generation of the last request the worker finished serving.
    served: u64,
    /// Set when the owner is dropped: the worker ends after its current request.
    stop: bool,
    /// Set when serving panicked: the worker has ended.
    failed: Option<Failure>,
}

struct Shared<Req, Out> {
    state: Mutex<State<Req, Out>>,
    changed: Condvar,
}

impl<Req, Out> Shared<Req, Out> {
    fn lock(&self) -> MutexGuard<'_, State<Req, Out>> {
        // The state is plain data, consistent between any two statements: a panic elsewhere
        // while holding the lock leaves nothing half-written to guard against.
        self.state.lock().unwrap_or_else(PoisonError::into_inner)
    }
}

/// What a request's server hands its results to.
pub struct Publish<'a, Req, Out> {
    shared: &'a Shared<Req, Out>,
    wake: &'a (dyn Fn() + Send),
}

impl<Req, Out> Publish<'_, Req, Out> {
    /// Publishes one result and wakes the owner's frame loop.
    pub fn send(&self, out: Out) {
        self.shared.lock().outputs.push_back(out);
        self.shared.changed.notify_all();
        (self.wake)();
    }
}

/// A worker thread that serves the newest request (see the module doc).
pub struct Latest<Req, Out> {
    shared: Arc<Shared<Req, Out>>,
    thread: Option<JoinHandle<()>>,
    /// Generation of the newest request made.
    generation: u64,
    merge: fn(Req, Req) -> Req,
}

impl<Req: Send + 'static, Out: Send + 'static> Latest<Req, Out> {
    /// Starts a thread called `name` that calls `serve` for each request it takes (the newest
    /// one waiting), with a [`Publish`] for its results; `wake` is called after each result
    /// (to make a frame loop look). `merge(replaced, newer)` is the request that stands for
    /// both when a newer one replaces one not yet taken. The system's error when no thread can
    /// be started.
    pub fn start(
        name: &str,
        mut serve: impl FnMut(Req, &Publish<'_, Req, Out>) + Send + 'static,
        merge: fn(Req, Req) -> Req,
        wake: impl Fn() + Send + 'static,
    ) -> std::io::Result<Latest<Req, Out>> {
        let shared = Arc::new(Shared {
            state: Mutex::new(State {
                next: None,
                outputs: VecDeque::new(),
                served: 0,
                stop: false,
                failed: None,
            }),
            changed: Condvar::new(),
        });
        let own = shared.clone();
        let thread = std::thread::Builder::new()
            .name(name.to_string())
            .spawn(move || {
                let publish = Publish {
                    shared: &own,
                    wake: &wake,
                };
                loop {
                    let (generation, req) = {
                        let mut s = own.lock();
                        loop {
                            if s.stop {
                                return;
                            }
                            if let Some(next) = s.next.take() {
                                break next;
                            }
                            s = own.changed.wait(s).unwrap_or_else(PoisonError::into_inner);
                        }
                    };
                    let served =
                        std::panic::catch_unwind(AssertUnwindSafe(|| serve(req, &publish)));
                    let mut s = own.lock();
                    if let Err(panic) = served {
                        let what = panic
                            .downcast_ref::<&str>()
                            .map(|s| s.to_string())
                            .or_else(|| panic.downcast_ref::<String>().cloned())
                            .unwrap_or_else(|| "a panic".into());
                        s.failed = Some(Failure(what));
                        drop(s);
                        own.changed.notify_all();
                        wake();
                        return;
                    }
                    s.served = generation;
                    drop(s);
                    own.changed.notify_all();
                }
            })?;
        Ok(Latest {
            shared,
            thread: Some(thread),
            generation: 0,
            merge,
        })
    }

    /// Asks for `req`, replacing (and merged with) a request still waiting; returns its
    /// generation (1, 2, …). Returns at once.
    pub fn request(&mut self, req: Req) -> u64 {
        self.generation += 1;
        let mut s = self.shared.lock();
        let req = match s.next.take() {
            Some((_, replaced)) => (self.merge)(replaced, req),
            None => req,
        };
        s.next = Some((self.generation, req));
        drop(s);
        self.shared.changed.notify_all();
        self.generation
    }

    /// The results published since the last call, oldest first.
    pub fn take(&self) -> Vec<Out> {
        self.shared.lock().outputs.drain(..).collect()
    }

    /// The generation of the newest request made.
    pub fn generation(&self) -> u64 {
        self.generation
    }

    /// Whether the newest request is not yet served (false once the worker failed).
    pub fn pending(&self) -> bool {
        let s = self.shared.lock();
        s.failed.is_none() && s.served < self.generation
    }

    /// Why the worker stopped, if it did.
    pub fn failure(&self) -> Option<Failure> {
        self.shared.lock().failed.clone()
    }

    /// Blocks until the newest request is served (or the worker failed, or `timeout` passes);
    /// true when it was served. For tests and scripted runs: the frame loop looks at
    /// [`Latest::take`] when woken instead.
    pub fn wait(&self, timeout: Duration) -> bool {
        let end = Instant::now() + timeout;
        let mut s = self.shared.lock();
        loop {
            if s.served >= self.generation {
                return true;
            }
            let left = end.saturating_duration_since(Instant::now());
            if s.failed.is_some() || left.is_zero() {
                return false;
            }
            s = self
                .shared
                .changed
                .wait_timeout(s, left)
                .unwrap_or_else(PoisonError::into_inner)
                .0;
        }
    }
}

impl<Req, Out> Drop for Latest<Req, Out> {
    fn drop(&mut self) {
        self.shared.lock().stop = true;
        self.shared.changed.notify_all();
        if let Some(t) = self.thread.take() {
            // The worker ends after its current request; a panic was already caught.
            let _ = t.join();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicUsize, Ordering};
    use std::sync::mpsc;

    #[test]
    fn a_burst_of_requests_is_served_as_its_newest_with_the_replaced_merged_in() {
        // The worker is held on its first request until the test has queued three more, so
        // which ones it sees next does not depend on timing.
        let (hold_tx, hold_rx) = mpsc::channel::<()>();
        let hold = Mutex::new(hold_rx);
        let mut w = Latest::start(
            "test",
            move |req: Vec<u32>, out: &Publish<'_, Vec<u32>, Vec<u32>>| {
                if req == [1] {
                    hold.lock().unwrap().recv().unwrap();
                }
                out.send(req);
            },
            |mut replaced, newer| {
                replaced.extend(newer);
                replaced
            },
            || {},
        )
        .unwrap();
        assert_eq!(w.request(vec![1]), 1);
        // Wait until the worker has taken request 1 (it is then no longer waiting).
        let taken = Instant::now() + Duration::from_secs(10);
        while w.shared.lock().next.is_some() && Instant::now() < taken {
            std::thread::yield_now();
        }
        w.request(vec![2]);
        w.request(vec![3]);
        assert_eq!(w.request(vec![4]), 4);
        assert!(w.pending());
        hold_tx.send(()).unwrap();
        assert!(w.wait(Duration::from_secs(10)));
        assert!(!w.pending());
        // Request 1, then 2, 3 and 4 as one: 2 and 3 were replaced before the worker took them.
        assert_eq!(w.take(), vec![vec![1], vec![2, 3, 4]]);
        assert!(w.take().is_empty());
    }

    #[test]
    fn a_panic_is_reported_and_wait_returns() {
        let calls = Arc::new(AtomicUsize::new(0));
        let c = calls.clone();
        let mut w = Latest::start(
            "test",
            move |req: u32, _: &Publish<'_, u32, ()>| {
                c.fetch_add(1, Ordering::SeqCst);
                assert!(req != 2, "request two is bad");
            },
            |_, newer| newer,
            || {},
        )
        .unwrap();
        w.request(1);
        assert!(w.wait(Duration::from_secs(10)));
        w.request(2);
        assert!(
            !w.wait(Duration::from_secs(10)),
            "a failed request is not served"
        );
        assert_eq!(w.failure(), Some(Failure("request two is bad".to_string())));
        assert!(!w.pending(), "nothing will come");
        w.request(3);
        assert!(!w.wait(Duration::from_millis(50)));
        assert_eq!(calls.load(Ordering::SeqCst), 2);
    }

    #[test]
    fn dropping_ends_the_worker_and_wait_times_out_without_a_request_served() {
        let (tx, rx) = mpsc::channel::<()>();
        let rx = Mutex::new(rx);
        let mut w = Latest::start(
            "test",
            move |_: (), _: &Publish<'_, (), ()>| {
                rx.lock()
                    .unwrap()
                    .recv_timeout(Duration::from_secs(10))
                    .ok();
            },
            |_, newer| newer,
            || {},
        )
        .unwrap();
        w.request(());
        assert!(!w.wait(Duration::from_millis(20)));
        tx.send(()).unwrap();
        drop(w);
    }
}
