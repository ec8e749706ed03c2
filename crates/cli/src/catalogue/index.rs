//! `gonio catalogue index`: walk the folders, hash every file, read the new and changed ones in
//! parallel and write the catalogue atomically, keeping the rows of the unchanged.

use std::collections::HashMap;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::Instant;

use gonio_catalogue::{
    Catalogue, Entry, Error as CatalogueError, IndexWriter, content_hash, describe,
};
use rayon::prelude::*;
use serde_json::json;

use super::{IndexArgs, bad};
use crate::Failure;

/// What an existing catalogue says of each file it holds: content hash and indexing error.
type Previous = HashMap<String, (String, Option<String>)>;

/// What became of one file.
enum Outcome {
    /// Read now.
    New(Vec<Entry>),
    /// A photometric or LDT file that does not read.
    Bad(String),
    /// Not a light distribution at all (a README, a PDF).
    Ignored(String),
}

/// Every file under `roots` (recursively, sorted, names starting with `.` skipped, symbolic
/// links to folders not followed), as absolute paths.
fn walk(roots: &[PathBuf], output: &Path) -> Result<Vec<PathBuf>, Failure> {
    let mut out = Vec::new();
    for root in roots {
        let meta = std::fs::metadata(root)
            .map_err(|e| Failure::BadInput(format!("{}: cannot read: {e}", root.display())))?;
        let root = std::fs::canonicalize(root)
            .map_err(|e| Failure::BadInput(format!("{}: cannot read: {e}", root.display())))?;
        if meta.is_file() {
            out.push(root);
            continue;
        }
        let mut stack = vec![root];
        while let Some(dir) = stack.pop() {
            let entries = std::fs::read_dir(&dir).map_err(|e| {
                Failure::BadInput(format!("{}: cannot read the folder: {e}", dir.display()))
            })?;
            for entry in entries.flatten() {
                let path = entry.path();
                if entry.file_name().to_string_lossy().starts_with('.') {
                    continue;
                }
                match entry.file_type() {
                    Ok(t) if t.is_dir() => stack.push(path),
                    Ok(t) if t.is_file() || t.is_symlink() && path.is_file() => out.push(path),
                    _ => {}
                }
            }
        }
    }
    out.retain(|p| !gonio_files::same_file(p, output));
    out.sort();
    out.dedup();
    Ok(out)
}

pub(super) fn index(args: &IndexArgs, say: &mut dyn FnMut(String)) -> Result<String, Failure> {
    let start = Instant::now();
    let old = previous(&args.output)?;
    let reusable = args.output.exists() && !old.is_empty();
    let files = walk(&args.dirs, &args.output)?;
    let bar = progress_bar(files.len());
    // Pass 1: hash every file, so unchanged ones are known before anything is written.
    let hashed: Vec<(String, Option<String>)> = files
        .par_iter()
        .map(|p| {
            let name = p.to_string_lossy().into_owned();
            let hash = std::fs::read(p).ok().map(|b| content_hash(&b));
            (name, hash)
        })
        .collect();
    let (mut kept, mut changed) = (Vec::new(), Vec::new());
    for (k, (name, hash)) in hashed.iter().enumerate() {
        match (old.get(name), hash) {
            (Some((h, _)), Some(hash)) if h == hash && reusable => kept.push(name.clone()),
            _ => changed.push(&files[k]),
        }
    }
    if let Some(bar) = &bar {
        bar.inc(kept.len() as u64);
    }
    let read_one = |path: &&PathBuf| read_one(path, bar.as_ref());
    let mut bad_files: Vec<(String, String)> = kept
        .iter()
        .filter_map(|p| match old.get(p) {
            Some((_, Some(e))) => Some((p.clone(), e.clone())),
            _ => None,
        })
        .collect();
    let mut ignored: Vec<(String, String)> = Vec::new();
    let (mut new_files, mut luminaires) = (0usize, 0usize);
    let mut kept_rows = 0usize;
    let mut failure: Option<Failure> = None;
    let written = gonio_files::write_via_path(&args.output, |tmp| {
        let io = |e: CatalogueError| std::io::Error::other(e);
        let mut w = IndexWriter::create(tmp).map_err(io)?;
        // Copied rows keep their ids, so they go in before any new row takes one.
        kept_rows = w.keep_from(&args.output, &kept).map_err(io)?;
        // Pass 2: the changed files in parallel chunks, each written before the next is read,
        // so the entries waiting to be written stay few whatever the catalogue's size.
        for chunk in changed.chunks(256) {
            let results: Vec<(String, String, Outcome)> = chunk.par_iter().map(read_one).collect();
            for (name, hash, outcome) in results {
                match outcome {
                    Outcome::New(entries) => {
                        new_files += 1;
                        // A copy of a file already indexed adds its path, no rows.
                        luminaires += w.add(&name, &hash, &entries).map_err(io)?;
                    }
                    Outcome::Bad(e) => {
                        if !hash.is_empty() {
                            w.add_bad(&name, &hash, &e).map_err(io)?;
                        }
                        bad_files.push((name, e));
                    }
                    Outcome::Ignored(e) => ignored.push((name, e)),
                }
            }
        }
        if kept_rows + luminaires == 0 {
            failure = Some(Failure::BadInput(no_distribution(
                &args.dirs, &bad_files, &ignored,
            )));
            return Err(std::io::Error::other("no light distribution"));
        }
        w.finish().map_err(io)
    });
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
    if let Some(f) = failure {
        return Err(f);
    }
    written.map_err(|e| Failure::Failed(e.to_string()))?;
    bad_files.sort();
    for (path, e) in &bad_files {
        say(format!("skipped {path}: {e}"));
    }
    let seen: std::collections::HashSet<&str> = files.iter().filter_map(|p| p.to_str()).collect();
    let dropped = old.keys().filter(|p| !seen.contains(p.as_str())).count();
    let tally = Tally {
        files: files.len(),
        luminaires: kept_rows + luminaires,
        new_files,
        unchanged: kept.len(),
        dropped,
        bad: bad_files,
        ignored,
        seconds: start.elapsed().as_secs_f64(),
    };
    Ok(tally.report(&args.output, args.json))
}

/// What one `gonio catalogue index` did.
struct Tally {
    /// Files found under the folders.
    files: usize,
    /// Rows of the catalogue written.
    luminaires: usize,
    /// Files read now.
    new_files: usize,
    /// Files whose rows were kept.
    unchanged: usize,
    /// Files of the old catalogue no longer there.
    dropped: usize,
    /// Files that do not read, with why.
    bad: Vec<(String, String)>,
    /// Files that are no light distribution, with why.
    ignored: Vec<(String, String)>,
    /// The time it took.
    seconds: f64,
}

impl Tally {
    /// The summary for stdout: one line, or a JSON object with `json`.
    fn report(&self, output: &Path, json: bool) -> String {
        let Tally {
            files,
            luminaires,
            new_files,
            unchanged,
            dropped,
            seconds,
            ..
        } = *self;
        if json {
            let list = |v: &[(String, String)]| {
                v.iter()
                    .map(|(p, e)| json!({"path": p, "error": e}))
                    .collect::<Vec<_>>()
            };
            let out = json!({
                "output": output.display().to_string(),
                "files": files,
                "luminaires": luminaires,
                "new_files": new_files,
                "unchanged_files": unchanged,
                "dropped_files": dropped,
                "bad": list(&self.bad),
                "ignored": list(&self.ignored),
                "seconds": seconds,
                "files_per_second": files as f64 / seconds.max(1e-9),
            });
            return format!("{out:#}\n");
        }
        format!(
            "{}: {luminaires} luminaires from {files} files ({new_files} read, {unchanged} \
             unchanged, {dropped} dropped, {} bad, {} not light distributions) in {seconds:.1} s\n",
            output.display(),
            self.bad.len(),
            self.ignored.len()
        )
    }
}

/// The files an existing catalogue at `output` holds (path → content hash and the error it
/// was indexed with), empty when there is none or it was made by another descriptor.
fn previous(output: &Path) -> Result<Previous, Failure> {
    // An existing output must be a catalogue: it is read for re-indexing and then replaced,
    // and anything else there is somebody's file, not ours to replace.
    Ok(if output.exists() {
        match Catalogue::open(output) {
            Ok(cat) => cat
                .files()
                .map_err(|e| bad(&e))?
                .into_iter()
                .map(|f| (f.path, (f.hash, f.error)))
                .collect(),
            // Made by another descriptor: everything is read again.
            Err(CatalogueError::Version { .. }) => HashMap::new(),
            Err(e) => {
                return Err(Failure::BadInput(format!(
                    "{e}; refusing to replace it with a catalogue"
                )));
            }
        }
    } else {
        HashMap::new()
    })
}

/// A progress bar of `len` files on a terminal; none when stderr is not one.
fn progress_bar(len: usize) -> Option<indicatif::ProgressBar> {
    std::io::stderr().is_terminal().then(|| {
        let bar = indicatif::ProgressBar::new(len as u64);
        bar.set_style(
            indicatif::ProgressStyle::with_template(
                "{spinner} [{elapsed_precise}] {bar:40} {pos}/{len} {per_sec} {wide_msg}",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        bar
    })
}

/// Reads one changed file: its name, content hash (empty when it does not read) and entries.
fn read_one(path: &Path, bar: Option<&indicatif::ProgressBar>) -> (String, String, Outcome) {
    let name = path.to_string_lossy().into_owned();
    let outcome = match std::fs::read(path) {
        Ok(bytes) => {
            let hash = content_hash(&bytes);
            let outcome = match describe(&bytes) {
                Ok(entries) => Outcome::New(entries),
                Err(e @ CatalogueError::NotADistribution { .. }) => Outcome::Ignored(e.to_string()),
                Err(e) => Outcome::Bad(e.to_string()),
            };
            (name, hash, outcome)
        }
        Err(e) => (
            name,
            String::new(),
            Outcome::Bad(format!("cannot read: {e}")),
        ),
    };
    if let Some(bar) = bar {
        bar.inc(1);
    }
    outcome
}

fn no_distribution(
    dirs: &[PathBuf],
    bad: &[(String, String)],
    ignored: &[(String, String)],
) -> String {
    let names: Vec<String> = dirs.iter().map(|d| d.display().to_string()).collect();
    let mut text = format!(
        "no light distribution in {} ({} bad files, {} others); nothing written",
        names.join(", "),
        bad.len(),
        ignored.len()
    );
    for (p, e) in bad.iter().take(20) {
        text.push_str(&format!("\n  {p}: {e}"));
    }
    text
}
