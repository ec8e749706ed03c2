//! The guide's runnable examples: each `sh,run` fence run line by line in a fresh folder with
//! the fixtures, its output matched against the transcript (`…` for any lines or text).

use std::path::{Path, PathBuf};
use std::process::Command;

use super::{ELLIPSIS, Fence, guide, parse_markdown};
use crate::repo;

/// Whether `actual` matches the expected `pattern` line (`…` inside it: any text).
fn line_matches(pattern: &str, actual: &str) -> bool {
    let parts: Vec<&str> = pattern.split(ELLIPSIS).collect();
    if parts.len() == 1 {
        return pattern == actual;
    }
    let (first, last) = (parts[0], parts[parts.len() - 1]);
    if !actual.starts_with(first) || actual.len() < first.len() + last.len() {
        return false;
    }
    let mut rest = &actual[first.len()..];
    for middle in &parts[1..parts.len() - 1] {
        match rest.find(middle) {
            Some(k) => rest = &rest[k + middle.len()..],
            None => return false,
        }
    }
    rest.ends_with(last)
}

/// Whether `actual` lines match the `expected` ones (a line that is only `…`: any number of
/// lines).
fn output_matches(expected: &[&str], actual: &[&str]) -> bool {
    match expected.split_first() {
        None => actual.is_empty(),
        Some((&e, rest)) if e.trim() == ELLIPSIS => {
            (0..=actual.len()).any(|k| output_matches(rest, &actual[k..]))
        }
        Some((&e, rest)) => {
            matches!(actual.split_first(), Some((&a, more)) if line_matches(e, a) && output_matches(rest, more))
        }
    }
}

/// Lines without trailing white space or trailing empty lines (editors strip both).
fn normalised(text: &str) -> Vec<&str> {
    let mut lines: Vec<&str> = text.lines().map(str::trim_end).collect();
    while lines.last() == Some(&"") {
        lines.pop();
    }
    lines
}

/// The steps of a runnable fence: each command with its expected output, if it shows one.
fn steps(f: &Fence) -> Vec<(String, Option<Vec<String>>)> {
    if !f.is_transcript() {
        return f.commands().into_iter().map(|c| (c, None)).collect();
    }
    let mut steps: Vec<(String, Option<Vec<String>>)> = Vec::new();
    for line in &f.body {
        if let Some(cmd) = line.strip_prefix("$ ") {
            steps.push((cmd.to_owned(), Some(Vec::new())));
        } else if let Some((_, Some(out))) = steps.last_mut() {
            out.push(line.clone());
        }
    }
    steps
}

/// Copies `from` into `to`, recursively.
fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap() {
        let e = e.unwrap();
        let target = to.join(e.file_name());
        if e.file_type().unwrap().is_dir() {
            copy_dir(&e.path(), &target);
        } else {
            std::fs::copy(e.path(), &target).unwrap();
        }
    }
}

/// Runs a fence's steps in a fresh folder with `fixtures/`; the problems found.
fn run_fence(f: &Fence, bin_dir: &Path) -> Vec<String> {
    run_fences(&[f], bin_dir)
}

/// Runs fences one after the other in one fresh folder with `fixtures/` (a fence and the
/// `continue` fences after it); the problems found. A fence that fails stops the rest.
fn run_fences(fences: &[&Fence], bin_dir: &Path) -> Vec<String> {
    let dir = tempfile::tempdir().unwrap();
    copy_dir(&repo().join("fixtures"), &dir.path().join("fixtures"));
    let path = std::env::join_paths(std::iter::once(bin_dir.to_path_buf()).chain(
        std::env::split_paths(&std::env::var_os("PATH").unwrap_or_default()),
    ))
    .unwrap();
    for f in fences {
        let problems = run_fence_in(f, dir.path(), &path);
        if !problems.is_empty() {
            return problems;
        }
    }
    Vec::new()
}

/// The runnable fences in groups that share a folder: each fence with the `continue` fences of
/// the same file right after it.
fn groups(fences: &[Fence]) -> Vec<Vec<&Fence>> {
    let file = |f: &Fence| {
        f.at.rsplit_once(':')
            .map_or(f.at.clone(), |(a, _)| a.to_owned())
    };
    let mut out: Vec<Vec<&Fence>> = Vec::new();
    for f in fences {
        match out.last_mut() {
            Some(g) if f.continues() && g.last().is_some_and(|p| file(p) == file(f)) => g.push(f),
            _ => out.push(vec![f]),
        }
    }
    out
}

/// Runs a fence's steps in `dir` with `PATH` = `path`; the problems found.
fn run_fence_in(f: &Fence, dir: &Path, path: &std::ffi::OsStr) -> Vec<String> {
    let mut problems = Vec::new();
    for (cmd, expected) in steps(f) {
        let out = bash_command(dir, path, &cmd).output().expect("run bash");
        let stdout = String::from_utf8_lossy(&out.stdout);
        if !out.status.success() {
            problems.push(format!(
                "{}: `{cmd}` exited with {:?}\n{}{}",
                f.at,
                out.status.code(),
                stdout,
                String::from_utf8_lossy(&out.stderr)
            ));
            break;
        }
        if let Some(expected) = expected {
            let want: Vec<&str> = expected.iter().map(|l| l.trim_end()).collect();
            let want = normalised_slice(&want);
            if !output_matches(want, &normalised(&stdout)) {
                problems.push(format!(
                    "{}: the output of `{cmd}` is stale; the guide shows\n{}\nbut it prints\n{stdout}",
                    f.at,
                    want.join("\n")
                ));
            }
        }
    }
    problems
}

/// `lines` without trailing empty lines.
fn normalised_slice<'a>(lines: &'a [&'a str]) -> &'a [&'a str] {
    let mut n = lines.len();
    while n > 0 && lines[n - 1].is_empty() {
        n -= 1;
    }
    &lines[..n]
}

/// `bash -c LINE` in `dir` with `PATH` = `path`, in the environment [`crate::gonio_command`]
/// gives `gonio` (the CI adapter).
fn bash_command(dir: &Path, path: &std::ffi::OsStr, line: &str) -> Command {
    let template = crate::gonio_command();
    let mut bash = Command::new("bash");
    bash.envs(template.get_envs().filter_map(|(k, v)| Some((k, v?))))
        .env("PATH", path)
        .current_dir(dir)
        .arg("-c")
        .arg(format!("set -o pipefail; {line}"));
    bash
}

#[test]
fn every_runnable_example_in_the_guide_runs_and_shows_its_output() {
    let gonio = Path::new(env!("CARGO_BIN_EXE_gonio"));
    let bin_dir: PathBuf = gonio.parent().unwrap().to_path_buf();
    let ies2ldt = Path::new(env!("CARGO_BIN_EXE_ies2ldt"));
    assert_eq!(
        ies2ldt.parent(),
        Some(bin_dir.as_path()),
        "both tools in one folder"
    );
    let mut fences = Vec::new();
    for (name, text) in guide() {
        fences.extend(
            parse_markdown(&name, &text)
                .fences
                .into_iter()
                .filter(Fence::runnable),
        );
    }
    assert!(fences.len() >= 10, "only {} runnable fences", fences.len());
    let groups = groups(&fences);
    // Two at a time: most of the time is the renders' adapter start-up.
    let half = groups.len().div_ceil(2);
    let problems: Vec<String> = std::thread::scope(|s| {
        let runs: Vec<_> = groups
            .chunks(half)
            .map(|chunk| {
                let bin_dir = &bin_dir;
                s.spawn(move || {
                    chunk
                        .iter()
                        .flat_map(|g| run_fences(g, bin_dir))
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        runs.into_iter().flat_map(|r| r.join().unwrap()).collect()
    });
    assert!(problems.is_empty(), "{}", problems.join("\n\n"));
}

// The checks themselves, on made-up text: each must catch what it is for.

#[test]
fn a_continue_fence_runs_where_the_one_before_left_and_others_start_afresh() {
    let text = "```sh,run\necho hi > note\n```\n\n```sh,run,continue\n$ cat note\nhi\n```\n\n\
                ```sh,run\ncat note\n```\n";
    let fences = parse_markdown("t.md", text).fences;
    let groups = groups(&fences);
    assert_eq!(groups.iter().map(Vec::len).collect::<Vec<_>>(), [2, 1]);
    let bin_dir = Path::new(env!("CARGO_BIN_EXE_gonio")).parent().unwrap();
    assert!(run_fences(&groups[0], bin_dir).is_empty());
    let fresh = run_fences(&groups[1], bin_dir);
    assert!(fresh.len() == 1 && fresh[0].contains("exited"), "{fresh:?}");
}

#[test]
fn stale_output_is_caught_and_an_ellipsis_stands_for_lines_or_text() {
    let actual = [
        "file  a.ies",
        "version  LM-63-2002",
        "flux  100.0 lm",
        "done in 0.3 s",
    ];
    assert!(output_matches(&["file  a.ies", "…"], &actual));
    assert!(output_matches(
        &["…", "flux  100.0 lm", "done in … s"],
        &actual
    ));
    assert!(output_matches(
        &[
            "file  a.ies",
            "version  LM-63-2002",
            "flux  100.0 lm",
            "done in 0.3 s"
        ],
        &actual
    ));
    // Stale: a changed number, a missing line, a line too many.
    assert!(!output_matches(
        &["file  a.ies", "version  LM-63-2002", "flux  99.0 lm", "…"],
        &actual
    ));
    assert!(!output_matches(
        &["file  a.ies", "version  LM-63-2002"],
        &actual
    ));
    assert!(!output_matches(&["…", "done in 0.3 s", "more"], &actual));
    assert!(!line_matches("done in … ms", "done in 0.3 s"));
}

#[test]
fn a_failing_or_stale_runnable_fence_is_reported() {
    let text = "```sh,run\n$ echo one\ntwo\n```\n\n```sh,run\nfalse\n```\n\n```sh\nfalse\n```\n";
    let fences = parse_markdown("t.md", text).fences;
    let runnable: Vec<&Fence> = fences.iter().filter(|f| f.runnable()).collect();
    assert_eq!(runnable.len(), 2);
    let bin_dir = Path::new(env!("CARGO_BIN_EXE_gonio")).parent().unwrap();
    let stale = run_fence(runnable[0], bin_dir);
    assert!(stale.len() == 1 && stale[0].contains("stale"), "{stale:?}");
    let failed = run_fence(runnable[1], bin_dir);
    assert!(
        failed.len() == 1 && failed[0].contains("exited with Some(1)"),
        "{failed:?}"
    );
}
