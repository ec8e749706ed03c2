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
//!
//! This file holds the command line and the runs; [`seeds`] seeds the corpora, [`stats`] reads
//! libFuzzer's output, [`log`] keeps and totals `fuzz/log.tsv`.

mod log;
mod seeds;
mod stats;

use std::path::Path;
use std::process::Command;
use std::time::Instant;

use anyhow::{Context, Result, bail};

use log::{LogRow, append_log, read_log, summary};
use seeds::seed;
use stats::parse_stats;

/// The targets in `fuzz/Cargo.toml`, in the order they run.
pub const TARGETS: [&str; 10] = [
    "ies",
    "eulumdat",
    "tilt",
    "ldt_hdr",
    "ldt_exr",
    "ldt_png",
    "scene",
    "radiosity_cache",
    "catalogue",
    "gltf",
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

targets: ies eulumdat tilt ldt_hdr ldt_exr ldt_png scene radiosity_cache catalogue gltf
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
}
