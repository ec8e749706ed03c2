//! Live reload: a file watched with notify, debounced, that keeps the last good value when a save
//! is half written or invalid.
//!
//! Editors save in two ways, and both must work: writing the file in place (truncate, then write,
//! often in several chunks) and writing a temporary file and renaming it over the original. The
//! second replaces the file's inode, so the watcher watches the *folder* and picks out events for
//! the file's name. Every burst of events restarts a short quiet period ([`DEBOUNCE`]); the file is
//! read once the burst has been quiet that long, so a chunked write is read once, whole. A read or
//! decode that fails leaves the previous value in place and records the error for the UI; the next
//! good save clears it. Identical bytes are not decoded again (editors and `touch` send events
//! without changing anything).
//!
//! The pieces are separable for testing: [`Debounce`] is pure timing, [`Reloader`] is the
//! keep-the-last-good-value rule, and [`WatchedFile`] ties them to notify and the file system.

use std::collections::hash_map::DefaultHasher;
use std::hash::{Hash, Hasher};
use std::path::{Path, PathBuf};
use std::sync::mpsc::{Receiver, channel};
use std::time::{Duration, Instant};

use notify::Watcher;

use crate::error::Error;

/// Quiet time after the last change before the file is read. Short enough that a save shows within
/// half a second, long enough to merge the chunks of one write.
pub const DEBOUNCE: Duration = Duration::from_millis(120);
/// Poll interval of the fallback watcher used where the system's notification API is unavailable.
pub const POLL_INTERVAL: Duration = Duration::from_millis(200);

/// Waits for a burst of events to go quiet.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Debounce {
    quiet: Duration,
    last: Option<Instant>,
}

impl Debounce {
    /// A debouncer that fires `quiet` after the last event.
    pub fn new(quiet: Duration) -> Debounce {
        Debounce { quiet, last: None }
    }
    /// Records an event at `at`.
    pub fn event(&mut self, at: Instant) {
        self.last = Some(self.last.map_or(at, |l| l.max(at)));
    }
    /// When the pending burst will be quiet long enough, if one is pending.
    pub fn deadline(&self) -> Option<Instant> {
        self.last.map(|l| l + self.quiet)
    }
    /// True (and the burst is consumed) if a burst is pending and has been quiet long enough.
    pub fn fire(&mut self, now: Instant) -> bool {
        match self.deadline() {
            Some(d) if now >= d => {
                self.last = None;
                true
            }
            _ => false,
        }
    }
}

/// The result of offering new file contents to a [`Reloader`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Outcome {
    /// Nothing new (no event, or the bytes are the ones already loaded).
    Unchanged,
    /// The new contents decoded and replaced the value.
    Reloaded,
    /// The new contents could not be read or decoded; the previous value stays.
    Failed(String),
}

fn digest(bytes: &[u8]) -> u64 {
    let mut h = DefaultHasher::new();
    bytes.hash(&mut h);
    h.finish()
}

/// Holds the last value that decoded, and the error of the latest attempt if it failed.
#[derive(Debug, Clone)]
pub struct Reloader<T> {
    value: T,
    error: Option<String>,
    loaded: u64,
    generation: u64,
}

impl<T> Reloader<T> {
    /// Starts with `value`, decoded from `bytes`.
    pub fn new(value: T, bytes: &[u8]) -> Reloader<T> {
        Reloader {
            value,
            error: None,
            loaded: digest(bytes),
            generation: 0,
        }
    }
    /// The last good value.
    pub fn value(&self) -> &T {
        &self.value
    }
    /// The error of the latest read, if it failed.
    pub fn error(&self) -> Option<&str> {
        self.error.as_deref()
    }
    /// How many times the value has been replaced.
    pub fn generation(&self) -> u64 {
        self.generation
    }
    /// Offers the result of reading the file again. The bytes are decoded only if they differ
    /// from the last good ones (returning to the good bytes after a failure clears the error).
    pub fn offer(
        &mut self,
        read: Result<Vec<u8>, String>,
        decode: impl FnOnce(&[u8]) -> Result<T, String>,
    ) -> Outcome {
        let bytes = match read {
            Ok(b) => b,
            Err(e) => {
                self.error = Some(e.clone());
                return Outcome::Failed(e);
            }
        };
        let d = digest(&bytes);
        if d == self.loaded {
            return if self.error.take().is_some() {
                Outcome::Reloaded
            } else {
                Outcome::Unchanged
            };
        }
        match decode(&bytes) {
            Ok(v) => {
                self.value = v;
                self.loaded = d;
                self.error = None;
                self.generation += 1;
                Outcome::Reloaded
            }
            Err(e) => {
                self.error = Some(e.clone());
                Outcome::Failed(e)
            }
        }
    }
}

type Decoder<T> = Box<dyn Fn(&[u8]) -> Result<T, Error> + Send>;

/// A file decoded into a `T`, reloaded when it changes on disk.
pub struct WatchedFile<T> {
    path: PathBuf,
    decode: Decoder<T>,
    reloader: Reloader<T>,
    debounce: Debounce,
    events: Receiver<Instant>,
    // Dropping the watcher stops it, so it lives as long as this.
    _watcher: Box<dyn Watcher + Send>,
    polling: bool,
}

fn read(path: &Path) -> Result<Vec<u8>, Error> {
    std::fs::read(path).map_err(|source| Error::Read {
        path: path.to_path_buf(),
        what: "the watched file",
        source,
    })
}

impl<T> WatchedFile<T> {
    /// Reads and decodes `path` (an error if that fails: there is no good value yet) and starts
    /// watching it. `wake` is called from the watcher's thread on every change, e.g. to wake an
    /// event loop, which should then call [`WatchedFile::poll`]. `decode`'s errors should name
    /// the file (they are shown as they are).
    pub fn open(
        path: &Path,
        decode: impl Fn(&[u8]) -> Result<T, Error> + Send + 'static,
        wake: impl Fn() + Send + Sync + 'static,
    ) -> Result<WatchedFile<T>, Error> {
        let bytes = read(path)?;
        let value = decode(&bytes)?;
        let (tx, events) = channel();
        let name = path.file_name().map(|n| n.to_os_string());
        let handler = move |res: notify::Result<notify::Event>| {
            let Ok(ev) = res else { return };
            if ev.kind.is_access() {
                return;
            }
            if ev
                .paths
                .iter()
                .any(|p| p.file_name().map(|n| n.to_os_string()) == name)
            {
                let _ = tx.send(Instant::now());
                wake();
            }
        };
        // Watch the folder: an atomic save renames a new file over the old one.
        let dir = gonio_files::folder_of(path).to_path_buf();
        let handler = std::sync::Arc::new(std::sync::Mutex::new(handler));
        let h1 = handler.clone();
        let native =
            notify::recommended_watcher(move |r| (h1.lock().unwrap_or_else(|p| p.into_inner()))(r))
                .and_then(|mut w| {
                    w.watch(&dir, notify::RecursiveMode::NonRecursive)
                        .map(|_| w)
                });
        let (watcher, polling): (Box<dyn Watcher + Send>, bool) = match native {
            Ok(w) => (Box::new(w), false),
            Err(_) => {
                // No inotify (or out of watches): poll, comparing contents.
                let config = notify::Config::default()
                    .with_poll_interval(POLL_INTERVAL)
                    .with_compare_contents(true);
                let mut w = notify::PollWatcher::new(
                    move |r| (handler.lock().unwrap_or_else(|p| p.into_inner()))(r),
                    config,
                )
                .map_err(|source| Error::Watch {
                    path: path.to_path_buf(),
                    source,
                })?;
                w.watch(&dir, notify::RecursiveMode::NonRecursive)
                    .map_err(|source| Error::Watch {
                        path: path.to_path_buf(),
                        source,
                    })?;
                (Box::new(w), true)
            }
        };
        Ok(WatchedFile {
            path: path.to_path_buf(),
            decode: Box::new(decode),
            reloader: Reloader::new(value, &bytes),
            debounce: Debounce::new(DEBOUNCE),
            events,
            _watcher: watcher,
            polling,
        })
    }

    /// Takes in pending change events and, once they have been quiet for [`DEBOUNCE`], reads the
    /// file again. Call it when woken and at [`WatchedFile::deadline`].
    pub fn poll(&mut self, now: Instant) -> Outcome {
        for at in self.events.try_iter() {
            self.debounce.event(at);
        }
        if !self.debounce.fire(now) {
            return Outcome::Unchanged;
        }
        // The reloader keeps messages for the panel; the errors already name the file.
        let decode = &self.decode;
        self.reloader
            .offer(read(&self.path).map_err(|e| e.to_string()), |b| {
                decode(b).map_err(|e| e.to_string())
            })
    }

    /// When [`WatchedFile::poll`] should next be called, if a change is pending.
    pub fn deadline(&self) -> Option<Instant> {
        self.debounce.deadline()
    }
    /// The last good value.
    pub fn value(&self) -> &T {
        self.reloader.value()
    }
    /// The error of the latest reload, if it failed (shown until the next good save).
    pub fn error(&self) -> Option<&str> {
        self.reloader.error()
    }
    /// How many times the value has been reloaded.
    pub fn generation(&self) -> u64 {
        self.reloader.generation()
    }
    /// The watched path.
    pub fn path(&self) -> &Path {
        &self.path
    }
    /// True if the system's notifications were unavailable and the file is polled instead.
    pub fn is_polling(&self) -> bool {
        self.polling
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn number(b: &[u8]) -> Result<i64, String> {
        std::str::from_utf8(b)
            .map_err(|e| e.to_string())?
            .trim()
            .parse::<i64>()
            .map_err(|e| format!("not a number: {e}"))
    }

    /// [`number`] as a watched file's decoder.
    fn watched_number(b: &[u8]) -> Result<i64, Error> {
        number(b).map_err(Error::Edit)
    }

    #[test]
    fn debounce_fires_once_after_the_last_event_of_a_burst() {
        let t0 = Instant::now();
        let ms = |n| t0 + Duration::from_millis(n);
        let mut d = Debounce::new(Duration::from_millis(100));
        assert!(!d.fire(ms(1000)), "nothing pending");
        d.event(ms(0));
        d.event(ms(60));
        assert_eq!(d.deadline(), Some(ms(160)));
        assert!(!d.fire(ms(150)), "the burst is not yet quiet");
        // An event arriving late (sent before a later one was seen) does not move the deadline back.
        d.event(ms(30));
        assert!(d.fire(ms(160)));
        assert!(!d.fire(ms(400)), "fired once");
    }

    #[test]
    fn reloader_keeps_the_last_good_value_until_the_next_good_one() {
        let mut r = Reloader::new(1, b"1");
        assert_eq!(r.offer(Ok(b"1".to_vec()), number), Outcome::Unchanged);
        assert_eq!(r.offer(Ok(b"2".to_vec()), number), Outcome::Reloaded);
        assert_eq!((*r.value(), r.generation()), (2, 1));
        assert!(
            matches!(r.offer(Ok(b"2x".to_vec()), number), Outcome::Failed(e) if e.contains("not a number"))
        );
        assert_eq!(*r.value(), 2);
        assert!(r.error().is_some());
        assert!(matches!(
            r.offer(Err("gone".into()), number),
            Outcome::Failed(_)
        ));
        assert_eq!(*r.value(), 2);
        // Going back to the good bytes clears the error without decoding.
        assert_eq!(
            r.offer(Ok(b"2".to_vec()), |_| panic!("must not decode")),
            Outcome::Reloaded
        );
        assert_eq!(r.error(), None);
        assert_eq!(r.offer(Ok(b"3".to_vec()), number), Outcome::Reloaded);
        assert_eq!((*r.value(), r.generation()), (3, 2));
    }

    /// Polls until the watched value satisfies `done` or 10 s pass (a generous bound for a slow
    /// machine; the test checks the outcome, not the speed).
    fn wait_for<T>(w: &mut WatchedFile<T>, done: impl Fn(&WatchedFile<T>) -> bool) -> bool {
        let end = Instant::now() + Duration::from_secs(10);
        while Instant::now() < end {
            w.poll(Instant::now());
            if done(w) {
                return true;
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        false
    }

    #[test]
    fn a_watched_file_reloads_on_atomic_and_in_place_saves_and_survives_garbage() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("value.txt");
        std::fs::write(&path, "1").unwrap();
        // Another file in the folder must not count as a change of ours.
        let woken = std::sync::Arc::new(std::sync::atomic::AtomicUsize::new(0));
        let w2 = woken.clone();
        let mut w = WatchedFile::open(&path, watched_number, move || {
            w2.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
        })
        .unwrap();
        assert_eq!(*w.value(), 1);

        // Atomic save: temp file + rename, as editors do.
        let tmp = dir.path().join(".value.txt.tmp");
        std::fs::write(&tmp, "2").unwrap();
        std::fs::rename(&tmp, &path).unwrap();
        assert!(
            wait_for(&mut w, |w| *w.value() == 2),
            "atomic save not seen"
        );
        assert!(woken.load(std::sync::atomic::Ordering::SeqCst) > 0);

        // In place.
        std::fs::write(&path, "3").unwrap();
        assert!(
            wait_for(&mut w, |w| *w.value() == 3),
            "in-place save not seen"
        );

        // Garbage: the last good value stays and the error is there to show.
        std::fs::write(&path, "garbage").unwrap();
        assert!(
            wait_for(&mut w, |w| w.error().is_some()),
            "bad save not seen"
        );
        assert_eq!(*w.value(), 3);

        // The next good save clears it.
        std::fs::write(&path, "4").unwrap();
        assert!(wait_for(&mut w, |w| *w.value() == 4 && w.error().is_none()));
        assert_eq!(w.generation(), 3);
    }

    #[test]
    fn opening_a_bad_or_missing_file_is_an_error_naming_it() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("bad.txt");
        let e = WatchedFile::open(&path, watched_number, || {})
            .err()
            .unwrap();
        assert!(matches!(&e, Error::Read { .. }), "{e}");
        assert!(e.to_string().contains("bad.txt"), "{e}");
        std::fs::write(&path, "x").unwrap();
        let e = WatchedFile::open(&path, watched_number, || {})
            .err()
            .unwrap();
        assert!(e.to_string().contains("not a number"), "{e}");
    }
}
