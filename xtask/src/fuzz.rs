//! `cargo xtask fuzz [--seconds N] [TARGET…]`: runs the coverage-guided fuzz targets of `fuzz/`
//! (cargo-fuzz and libFuzzer, nightly only) one after another and reports, per target, the wall
//! time, executions, final coverage and the crashes found.
//!
//! Before a target runs, its corpus folder `fuzz/corpus/TARGET/` (git-ignored: it grows with
//! every run and is the fuzzer's memory between runs) is seeded from `fixtures/`: every file of
//! the target's kind, small LDT images painted here in all three formats, the tilt data of the IES
//! fixtures, and scene bundles (a scene file with the files it names, see `bundle`). Each run is
//! appended to `fuzz/log.tsv` (committed), so the time spent per target adds up across sessions:
//! `cargo xtask fuzz --summary` totals it as the table in README.md's Reliability section.
//!
//! The fuzzer never runs in CI or in `cargo test`: the crashes it found are fixed and their inputs
//! committed as fixtures, which the ordinary fixture tests replay. Nothing here needs nightly to
//! build; a missing nightly or cargo-fuzz is reported as an error (exit 1).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use anyhow::{Context, Result, bail};
use gonio_ldt::{Format, Ldt, Metadata};

/// The targets in `fuzz/Cargo.toml`, in the order they run.
pub const TARGETS: [&str; 7] = [
    "ies", "eulumdat", "tilt", "ldt_hdr", "ldt_exr", "ldt_png", "scene",
];

/// Seconds per target when `--seconds` is not given.
const DEFAULT_SECONDS: u64 = 60;

/// Largest input libFuzzer may generate per target: the largest seeds are kept, but the fuzzer
/// mostly works on small inputs, where it is fastest.
fn max_len(target: &str) -> usize {
    match target {
        "tilt" => 4096,
        "eulumdat" | "scene" => 32 * 1024,
        _ => 24 * 1024,
    }
}

/// No AddressSanitizer: the libraries are safe Rust (`unsafe_code = "forbid"`), and without it
/// every execution is several times faster on a small CPU budget.
const SANITIZER: [&str; 2] = ["--sanitizer", "none"];

/// Seconds one input may take before libFuzzer calls it a hang and saves it.
const HANG_SECONDS: u64 = 10;

const USAGE: &str = "\
usage: cargo xtask fuzz [--seconds N] [TARGET…]
       cargo xtask fuzz --summary

Runs each TARGET (default: all) for N seconds (default 60) with `cargo +nightly fuzz run`, one
after another, and prints executions, coverage and crashes per target. Needs the nightly
toolchain and cargo-fuzz (`cargo install cargo-fuzz`). Each run is appended to fuzz/log.tsv;
--summary totals that log per target as a Markdown table.

targets: ies eulumdat tilt ldt_hdr ldt_exr ldt_png scene
";

/// What the command line asks for.
#[derive(Debug, PartialEq)]
pub enum Request {
    /// Fuzz these targets for this many seconds each.
    Run {
        /// Seconds per target.
        seconds: u64,
        /// Targets, in run order.
        targets: Vec<&'static str>,
    },
    /// Print the totals of `fuzz/log.tsv`.
    Summary,
    /// Print the usage.
    Help,
}

/// Parses the arguments after `fuzz`.
pub fn parse_args(args: &[String]) -> Result<Request> {
    let mut seconds = DEFAULT_SECONDS;
    let mut targets: Vec<&'static str> = Vec::new();
    let mut it = args.iter();
    while let Some(arg) = it.next() {
        match arg.as_str() {
            "-h" | "--help" => return Ok(Request::Help),
            "--summary" => return Ok(Request::Summary),
            "--seconds" => {
                let value = it.next().context("--seconds needs a number")?;
                seconds = value.parse().ok().filter(|&s| s > 0).with_context(|| {
                    format!("--seconds takes a positive whole number, not `{value}`")
                })?;
            }
            other if other.starts_with('-') => bail!("unknown option `{other}`\n\n{USAGE}"),
            name => {
                let Some(&target) = TARGETS.iter().find(|&&t| t == name) else {
                    bail!(
                        "unknown fuzz target `{name}`; the targets are {}",
                        TARGETS.join(", ")
                    );
                };
                if !targets.contains(&target) {
                    targets.push(target);
                }
            }
        }
    }
    if targets.is_empty() {
        targets = TARGETS.to_vec();
    }
    Ok(Request::Run { seconds, targets })
}

/// The numbers of one libFuzzer run, read from its output.
#[derive(Debug, Default, PartialEq)]
pub struct Stats {
    /// Inputs executed (`stat::number_of_executed_units`, else the last `#N`).
    pub executions: u64,
    /// Code edges covered at the end (`cov:`).
    pub cov: u64,
    /// Features covered at the end (`ft:`).
    pub ft: u64,
    /// Peak resident memory in MB (`stat::peak_rss_mb`), if printed.
    pub peak_rss_mb: Option<u64>,
    /// Whether the run ended normally (`DONE`) rather than on a crash or hang.
    pub done: bool,
}

/// Reads libFuzzer's status lines (`#N  DONE  cov: X ft: Y …`, or the last `#N … cov:` line of a
/// run that stopped on a crash) and the `-print_final_stats=1` lines.
pub fn parse_stats(output: &str) -> Stats {
    let mut stats = Stats::default();
    for line in output.lines() {
        let line = line.trim();
        if let Some(rest) = line.strip_prefix('#') {
            let mut words = rest.split_whitespace();
            let Some(n) = words.next().and_then(|n| n.parse().ok()) else {
                continue;
            };
            let words: Vec<&str> = words.collect();
            let after = |key: &str| {
                let at = words.iter().position(|w| *w == key)?;
                words.get(at + 1)?.parse().ok()
            };
            if let (Some(cov), Some(ft)) = (after("cov:"), after("ft:")) {
                stats.executions = n;
                stats.cov = cov;
                stats.ft = ft;
                stats.done = words.first() == Some(&"DONE");
            }
        } else if let Some(v) = line.strip_prefix("stat::number_of_executed_units:") {
            if let Ok(v) = v.trim().parse() {
                stats.executions = v;
            }
        } else if let Some(v) = line.strip_prefix("stat::peak_rss_mb:") {
            stats.peak_rss_mb = v.trim().parse().ok();
        }
    }
    stats
}

/// Runs the fuzz task.
pub fn run(root: &Path, args: &[String]) -> Result<()> {
    let (seconds, targets) = match parse_args(args)? {
        Request::Help => {
            print!("{USAGE}");
            return Ok(());
        }
        Request::Summary => {
            print!("{}", summary(&read_log(&root.join("fuzz/log.tsv"))?));
            return Ok(());
        }
        Request::Run { seconds, targets } => (seconds, targets),
    };
    check_tools()?;
    let fuzz = root.join("fuzz");
    let mut found = Vec::new();
    println!(
        "{:<10} {:>8} {:>12} {:>7} {:>7} {:>8}",
        "target", "seconds", "executions", "cov", "ft", "crashes"
    );
    for target in targets {
        let corpus = fuzz.join("corpus").join(target);
        let seeded = seed(root, target, &corpus)?;
        let artifacts = fuzz.join("artifacts").join(target);
        std::fs::create_dir_all(&artifacts)?;
        let before = listing(&artifacts)?;
        // Built apart from the run, so that the seconds logged are fuzzing, not compiling.
        let built = Command::new("cargo")
            .current_dir(&fuzz)
            .args(["+nightly", "fuzz", "build"])
            .args(SANITIZER)
            .arg(target)
            .status()
            .with_context(|| format!("cannot start `cargo +nightly fuzz build {target}`"))?;
        if !built.success() {
            bail!("`cargo +nightly fuzz build {target}` failed");
        }
        let started = Instant::now();
        let out = Command::new("cargo")
            .current_dir(&fuzz)
            .args(["+nightly", "fuzz", "run"])
            .args(SANITIZER)
            .args([target, "--"])
            .arg(format!("-max_total_time={seconds}"))
            .arg(format!("-max_len={}", max_len(target)))
            .arg(format!("-timeout={HANG_SECONDS}"))
            .arg("-print_final_stats=1")
            .output()
            .with_context(|| format!("cannot start `cargo +nightly fuzz run {target}`"))?;
        let wall = started.elapsed().as_secs();
        let text = String::from_utf8_lossy(&out.stderr).into_owned()
            + &String::from_utf8_lossy(&out.stdout);
        // The full output, for reading a crash's report and stack.
        std::fs::write(artifacts.join("last-run.log"), &text)?;
        let stats = parse_stats(&text);
        let crashes: Vec<String> = listing(&artifacts)?
            .into_iter()
            .filter(|name| !before.contains(name) && is_finding(name))
            .collect();
        if !out.status.success() && crashes.is_empty() && !stats.done {
            let tail: Vec<&str> = text.lines().rev().take(30).collect();
            let tail: Vec<&str> = tail.into_iter().rev().collect();
            bail!(
                "`cargo +nightly fuzz run {target}` failed before fuzzing:\n{}",
                tail.join("\n")
            );
        }
        println!(
            "{target:<10} {wall:>8} {:>12} {:>7} {:>7} {:>8}   (corpus {} files, {seeded} new seeds)",
            stats.executions,
            stats.cov,
            stats.ft,
            crashes.len(),
            listing(&corpus)?.len()
        );
        for c in &crashes {
            println!(
                "  found: fuzz/artifacts/{target}/{c} (replay: cd fuzz && cargo +nightly fuzz run {target} artifacts/{target}/{c})"
            );
        }
        append_log(
            &fuzz.join("log.tsv"),
            &LogRow {
                target: target.to_owned(),
                seconds: wall,
                executions: stats.executions,
                cov: stats.cov,
                ft: stats.ft,
                crashes: crashes.clone(),
            },
        )?;
        found.extend(crashes.into_iter().map(|c| format!("{target}/{c}")));
    }
    if !found.is_empty() {
        bail!(
            "{} finding(s) under fuzz/artifacts/: {}",
            found.len(),
            found.join(", ")
        );
    }
    Ok(())
}

/// Fails with what to install when nightly or cargo-fuzz is missing.
fn check_tools() -> Result<()> {
    let nightly = Command::new("cargo")
        .args(["+nightly", "--version"])
        .output();
    if !nightly.is_ok_and(|o| o.status.success()) {
        bail!(
            "the fuzz targets need the nightly toolchain, and `cargo +nightly` does not run: \
             install it with `rustup toolchain install nightly`"
        );
    }
    let fuzz = Command::new("cargo")
        .args(["+nightly", "fuzz", "--version"])
        .output();
    if !fuzz.is_ok_and(|o| o.status.success()) {
        bail!(
            "cargo-fuzz is not installed (`cargo +nightly fuzz` does not run): \
             install it with `cargo install cargo-fuzz --locked`"
        );
    }
    Ok(())
}

/// What libFuzzer saves for a crash, a hang, running out of memory or a leak.
fn is_finding(name: &str) -> bool {
    ["crash-", "timeout-", "oom-", "leak-", "slow-unit-"]
        .iter()
        .any(|p| name.starts_with(p))
}

fn listing(dir: &Path) -> Result<Vec<String>> {
    if !dir.exists() {
        return Ok(Vec::new());
    }
    let mut names = Vec::new();
    for entry in std::fs::read_dir(dir).with_context(|| format!("cannot list {}", dir.display()))? {
        names.push(entry?.file_name().to_string_lossy().into_owned());
    }
    names.sort();
    Ok(names)
}

/// Copies the target's seeds into its corpus folder (those not there yet); returns how many.
fn seed(root: &Path, target: &str, corpus: &Path) -> Result<usize> {
    std::fs::create_dir_all(corpus)?;
    let mut added = 0;
    for (name, bytes) in seeds(root, target)? {
        let path = corpus.join(format!("seed-{name}"));
        if !path.exists() {
            std::fs::write(&path, bytes).with_context(|| format!("{}", path.display()))?;
            added += 1;
        }
    }
    Ok(added)
}

/// Every file under `dir` (recursively) whose name ends in one of `exts`, sorted.
fn files_with(dir: &Path, exts: &[&str]) -> Result<Vec<PathBuf>> {
    let mut out = Vec::new();
    let mut todo = vec![dir.to_path_buf()];
    while let Some(d) = todo.pop() {
        for entry in
            std::fs::read_dir(&d).with_context(|| format!("cannot list {}", d.display()))?
        {
            let p = entry?.path();
            if p.is_dir() {
                todo.push(p);
            } else if p
                .extension()
                .and_then(|e| e.to_str())
                .is_some_and(|e| exts.iter().any(|x| e.eq_ignore_ascii_case(x)))
            {
                out.push(p);
            }
        }
    }
    out.sort();
    Ok(out)
}

/// A seed's name: its path under `fixtures/` with the separators flattened.
fn seed_name(root: &Path, path: &Path) -> String {
    let rel = path.strip_prefix(root.join("fixtures")).unwrap_or(path);
    rel.to_string_lossy().replace(['/', '\\'], "_")
}

/// The seeds of one target: (name, bytes).
fn seeds(root: &Path, target: &str) -> Result<Vec<(String, Vec<u8>)>> {
    let fixtures = root.join("fixtures");
    let read_all = |paths: Vec<PathBuf>| -> Result<Vec<(String, Vec<u8>)>> {
        paths
            .into_iter()
            .filter(|p| std::fs::metadata(p).is_ok_and(|m| m.len() as usize <= max_len(target)))
            .map(|p| Ok((seed_name(root, &p), std::fs::read(&p)?)))
            .collect()
    };
    let painted = |format: Format| -> Result<Vec<(String, Vec<u8>)>> {
        small_ldts()?
            .into_iter()
            .map(|(name, ldt)| {
                Ok((
                    format!("{name}.{}", format.extension()),
                    ldt.encode(format)?,
                ))
            })
            .collect()
    };
    Ok(match target {
        "ies" => read_all(files_with(&fixtures, &["ies"])?)?,
        // EULUMDAT files, not LDT images: `.ldt` is only ever EULUMDAT under fixtures/.
        "eulumdat" => read_all(files_with(&fixtures, &["ldt"])?)?,
        "tilt" => {
            let mut out = read_all(files_with(&fixtures, &["tlt"])?)?;
            // The tilt data of every `TILT=INCLUDE` file is a tilt file's contents.
            for p in files_with(&fixtures, &["ies"])? {
                let text = String::from_utf8_lossy(&std::fs::read(&p)?).into_owned();
                if let Some(at) = text.find("TILT=INCLUDE") {
                    let body = text[at + "TILT=INCLUDE".len()..].trim_start();
                    out.push((seed_name(root, &p) + ".tilt", body.as_bytes().to_vec()));
                }
            }
            out
        }
        "ldt_hdr" | "ldt_exr" | "ldt_png" => {
            let (ext, format) = match target {
                "ldt_hdr" => ("hdr", Format::Hdr),
                "ldt_exr" => ("exr", Format::Exr),
                _ => ("png", Format::Png),
            };
            let mut files = files_with(&fixtures.join("ldt"), &[ext])?;
            files.extend(files_with(&fixtures.join("scene-files"), &[ext])?);
            let mut out = read_all(files)?;
            out.extend(painted(format)?);
            out
        }
        "scene" => scene_seeds(root)?,
        other => bail!("no seeds for target `{other}`"),
    })
}

/// Small LDTs with metadata, so each image format's fuzzer starts from valid files of 1–4 KB
/// (the committed ones are up to 200 KB, where every execution is slow).
fn small_ldts() -> Result<Vec<(&'static str, Ldt)>> {
    let disc = |n: u32| -> Vec<[f32; 3]> {
        (0..n * n)
            .map(|k| {
                let (x, y) = ((k % n) as f32 + 0.5, (k / n) as f32 + 0.5);
                let r = ((x / n as f32 - 0.5).powi(2) + (y / n as f32 - 0.5).powi(2)).sqrt();
                let v = (1.0 - 2.0 * r).max(0.0);
                [v, v * 0.8, v * 0.6]
            })
            .collect()
    };
    let meta = Metadata {
        candela_scale: 1234.5,
        source: Some("gonio fuzz seed".into()),
        flux_lm: Some(800.0),
    };
    Ok(vec![
        ("painted-16", Ldt::new(16, disc(16), meta.clone())?),
        ("painted-32", Ldt::new(32, disc(32), Metadata::default())?),
    ])
}

/// The line that starts each file of a scene bundle; the fuzz target splits on it
/// (`gonio_fuzz::split_bundle` in `fuzz/src/lib.rs`).
pub const FILE_MARK: &str = "\n#@file ";

/// A scene bundle: the scene text, then each file as `\n#@file NAME\n` and its bytes.
pub fn bundle(scene: &str, files: &[(String, Vec<u8>)]) -> Vec<u8> {
    let mut out = scene.as_bytes().to_vec();
    for (name, bytes) in files {
        out.extend_from_slice(FILE_MARK.as_bytes());
        out.extend_from_slice(name.as_bytes());
        out.push(b'\n');
        out.extend_from_slice(bytes);
    }
    out
}

/// Files bigger than this are replaced in a bundle by a small file of the same kind.
const BUNDLE_FILE_MAX: usize = 16 * 1024;

/// One bundle per scene file under `fixtures/scene-files/` and `fixtures/scenes/`: the scene and
/// every file of its folder that it names in quotes, plus the MTL libraries its OBJ files name.
/// Large files are swapped for small ones of the same kind (the loader decides by content, so an
/// OpenEXR under a `.hdr` name still loads).
fn scene_seeds(root: &Path) -> Result<Vec<(String, Vec<u8>)>> {
    let fixtures = root.join("fixtures");
    let small_obj = std::fs::read(fixtures.join("scene-files/valid/floor.obj"))?;
    let small_ies = std::fs::read(fixtures.join("ies/valid/sweep-quadrant.ies"))?;
    let small_ldt = small_ldts()?.remove(0).1.encode(Format::Exr)?;
    let mut scenes = files_with(&fixtures.join("scene-files"), &["toml"])?;
    scenes.extend(files_with(&fixtures.join("scenes"), &["toml"])?);
    let mut out = Vec::new();
    for scene in scenes {
        let text = std::fs::read_to_string(&scene)?;
        let dir = scene.parent().context("a scene file has a folder")?;
        let mut files: Vec<(String, Vec<u8>)> = Vec::new();
        let add = |name: String, files: &mut Vec<(String, Vec<u8>)>| -> Result<()> {
            if files.iter().any(|(n, _)| *n == name) {
                return Ok(());
            }
            let path = dir.join(&name);
            let mut bytes = std::fs::read(&path)?;
            if bytes.len() > BUNDLE_FILE_MAX {
                let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("");
                bytes = match ext {
                    "obj" => small_obj.clone(),
                    "ies" | "ldt" => small_ies.clone(),
                    _ => small_ldt.clone(),
                };
            }
            files.push((name, bytes));
            Ok(())
        };
        for entry in std::fs::read_dir(dir)? {
            let p = entry?.path();
            let name = p
                .file_name()
                .unwrap_or_default()
                .to_string_lossy()
                .into_owned();
            if p.is_file() && p != scene && text.contains(&format!("\"{name}\"")) {
                add(name, &mut files)?;
            }
        }
        let mtls: Vec<String> = files
            .iter()
            .filter(|(n, _)| n.ends_with(".obj"))
            .flat_map(|(_, b)| {
                String::from_utf8_lossy(b)
                    .lines()
                    .filter_map(|l| l.trim().strip_prefix("mtllib "))
                    .map(|m| m.trim().to_owned())
                    .collect::<Vec<_>>()
            })
            .collect();
        for m in mtls {
            if dir.join(&m).is_file() {
                add(m, &mut files)?;
            }
        }
        out.push((seed_name(root, &scene), bundle(&text, &files)));
    }
    Ok(out)
}

/// One line of `fuzz/log.tsv`.
#[derive(Debug, Clone, PartialEq)]
pub struct LogRow {
    /// Fuzz target.
    pub target: String,
    /// Wall-clock seconds of the run.
    pub seconds: u64,
    /// Inputs executed.
    pub executions: u64,
    /// Final edge coverage.
    pub cov: u64,
    /// Final feature coverage.
    pub ft: u64,
    /// Artifact names of the crashes and hangs it found.
    pub crashes: Vec<String>,
}

const LOG_HEADER: &str = "target\tseconds\texecutions\tcov\tft\tcrashes\n";

fn append_log(path: &Path, row: &LogRow) -> Result<()> {
    use std::io::Write;
    let fresh = !path.exists();
    let mut f = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(path)
        .with_context(|| format!("cannot open {}", path.display()))?;
    if fresh {
        f.write_all(LOG_HEADER.as_bytes())?;
    }
    writeln!(
        f,
        "{}\t{}\t{}\t{}\t{}\t{}",
        row.target,
        row.seconds,
        row.executions,
        row.cov,
        row.ft,
        row.crashes.join(",")
    )?;
    Ok(())
}

fn read_log(path: &Path) -> Result<Vec<LogRow>> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("cannot read {} (no fuzz run logged yet?)", path.display()))?;
    let mut rows = Vec::new();
    for (i, line) in text.lines().enumerate().skip(1) {
        let f: Vec<&str> = line.split('\t').collect();
        let num = |k: usize| -> Result<u64> {
            f.get(k).and_then(|v| v.parse().ok()).with_context(|| {
                format!(
                    "{}:{}: column {} is no number",
                    path.display(),
                    i + 1,
                    k + 1
                )
            })
        };
        rows.push(LogRow {
            target: f[0].to_owned(),
            seconds: num(1)?,
            executions: num(2)?,
            cov: num(3)?,
            ft: num(4)?,
            crashes: f
                .get(5)
                .filter(|c| !c.is_empty())
                .map(|c| c.split(',').map(str::to_owned).collect())
                .unwrap_or_default(),
        });
    }
    Ok(rows)
}

/// Totals per target as a Markdown table: runs, seconds, executions, the last run's coverage
/// (the corpus carries over, so the last run's is the coverage reached), and findings.
pub fn summary(rows: &[LogRow]) -> String {
    let mut by: BTreeMap<&str, (u64, u64, u64, u64, u64, usize)> = BTreeMap::new();
    for r in rows {
        let e = by.entry(&r.target).or_default();
        e.0 += 1;
        e.1 += r.seconds;
        e.2 += r.executions;
        e.3 = r.cov;
        e.4 = r.ft;
        e.5 += r.crashes.len();
    }
    let mut out = String::from(
        "| target | runs | seconds | executions | final cov | final ft | crashes/hangs found |\n\
         |---|---:|---:|---:|---:|---:|---:|\n",
    );
    for t in TARGETS {
        if let Some((runs, secs, execs, cov, ft, crashes)) = by.get(t) {
            out += &format!("| `{t}` | {runs} | {secs} | {execs} | {cov} | {ft} | {crashes} |\n");
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(s: &str) -> Vec<String> {
        s.split_whitespace().map(str::to_owned).collect()
    }

    #[test]
    fn arguments() {
        assert_eq!(
            parse_args(&[]).unwrap(),
            Request::Run {
                seconds: 60,
                targets: TARGETS.to_vec()
            }
        );
        assert_eq!(
            parse_args(&args("--seconds 300 scene ies scene")).unwrap(),
            Request::Run {
                seconds: 300,
                targets: vec!["scene", "ies"]
            }
        );
        assert_eq!(parse_args(&args("--summary")).unwrap(), Request::Summary);
        assert_eq!(parse_args(&args("-h")).unwrap(), Request::Help);
        for bad in [
            "--seconds",
            "--seconds 0",
            "--seconds ten",
            "nope",
            "--fast",
        ] {
            assert!(parse_args(&args(bad)).is_err(), "{bad}");
        }
        let e = parse_args(&args("ldt")).unwrap_err().to_string();
        assert!(e.contains("ldt_hdr"), "{e}");
    }

    #[test]
    fn libfuzzer_statistics() {
        // The end of a real 60 s run of `ies`, shortened.
        let done = "\
#40048\tREDUCE cov: 2674 ft: 7855 corp: 1124/1560Kb lim: 24337 exec/s: 667 rss: 435Mb L: 69/24337 MS: 4 EraseBytes-
#40100\tDONE   cov: 2674 ft: 7858 corp: 1125/1565Kb lim: 24337 exec/s: 657 rss: 435Mb
Done 40100 runs in 61 second(s)
stat::number_of_executed_units: 40100
stat::average_exec_per_sec:     657
stat::new_units_added:          1673
stat::slowest_unit_time_sec:    0
stat::peak_rss_mb:              435
";
        assert_eq!(
            parse_stats(done),
            Stats {
                executions: 40100,
                cov: 2674,
                ft: 7858,
                peak_rss_mb: Some(435),
                done: true
            }
        );
        // A crash: no DONE line; the executed units are printed after the report.
        let crash = "\
#103\tINITED cov: 2255 ft: 4513 corp: 85/132Kb exec/s: 103 rss: 84Mb
#512\tpulse  cov: 2260 ft: 4600 corp: 90/140Kb lim: 4096 exec/s: 256 rss: 90Mb
==1234== ERROR: libFuzzer: deadly signal
stat::number_of_executed_units: 530
";
        let s = parse_stats(crash);
        assert_eq!(
            (s.executions, s.cov, s.ft, s.done),
            (530, 2260, 4600, false)
        );
    }

    #[test]
    fn log_totals_per_target() {
        let row = |t: &str, s, e, cov, crashes: &[&str]| LogRow {
            target: t.into(),
            seconds: s,
            executions: e,
            cov,
            ft: cov * 3,
            crashes: crashes.iter().map(|c| c.to_string()).collect(),
        };
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("log.tsv");
        for r in [
            row("scene", 60, 1000, 10, &["crash-ab"]),
            row("ies", 600, 50_000, 20, &[]),
            row("scene", 120, 3000, 12, &[]),
        ] {
            append_log(&path, &r).unwrap();
        }
        let rows = read_log(&path).unwrap();
        assert_eq!(rows[0], row("scene", 60, 1000, 10, &["crash-ab"]));
        let table = summary(&rows);
        // Targets in run order; the last run's coverage, summed time and executions.
        let lines: Vec<&str> = table.lines().skip(2).collect();
        assert_eq!(
            lines,
            [
                "| `ies` | 1 | 600 | 50000 | 20 | 60 | 0 |",
                "| `scene` | 2 | 180 | 4000 | 12 | 36 | 1 |"
            ]
        );
    }

    #[test]
    fn scene_seeds_bundle_the_files_a_scene_names() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        let seeds = scene_seeds(&root).unwrap();
        let (_, floor) = seeds
            .iter()
            .find(|(n, _)| n == "scene-files_valid_floor.toml")
            .expect("the floor scene is a seed");
        let text = String::from_utf8_lossy(floor);
        let marks: Vec<&str> = text
            .split(FILE_MARK)
            .skip(1)
            .map(|part| part.lines().next().unwrap())
            .collect();
        // floor.toml names floor.obj and soft-spot.hdr; floor.obj names floor.mtl.
        assert_eq!(marks.len(), 3, "{marks:?}");
        for name in ["floor.obj", "soft-spot.hdr", "floor.mtl"] {
            assert!(marks.contains(&name), "{name} missing from {marks:?}");
        }
        // soft-spot.hdr (200 KB) is swapped for a small LDT.
        assert!(floor.len() < 8 * 1024, "{} bytes", floor.len());
    }
}
