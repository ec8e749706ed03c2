//! The guide's examples are tested: `README.md` and every `docs/**/*.md`.
//!
//! - Every fence tagged `sh,run` runs, line by line, in `bash` in a fresh folder holding a copy of
//!   the repository's `fixtures/`, with the `gonio` and `ies2ldt` built for this test first on
//!   `PATH`. A command that exits with anything but 0 fails the test.
//! - Where such a fence shows output (lines starting `$ ` are commands, the lines after each up
//!   to the next `$ ` its expected stdout), the output must match: a line that is only `…` stands
//!   for any number of lines, a `…` inside a line for any text.
//! - Every `gonio SUB …` and `ies2ldt …` in any fence (runnable or not) and in any inline code
//!   span that starts with one must name a subcommand that exists and only flags its `--help`
//!   lists.
//!
//! - Every relative link (`[text](path#anchor)`) points at a file of the repository, and an
//!   anchor at one of its headings (slugged as GitHub does).
//!
//! `docs/contributing.md` documents these rules for the guide's writers.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::process::Command;

use crate::repo;

/// The character that stands for "anything here" in expected output.
const ELLIPSIS: &str = "…";

/// A fenced code block of a Markdown file.
#[derive(Debug)]
struct Fence {
    /// Where it starts, `FILE:LINE` (of the opening fence).
    at: String,
    /// The info string after the opening backticks, e.g. `sh,run`.
    info: String,
    /// Its lines, without the fences.
    body: Vec<String>,
}

impl Fence {
    /// Tagged `run` (`sh,run`): the test runs it.
    fn runnable(&self) -> bool {
        let mut words = self.info.split([',', ' ']).map(str::trim);
        words.next() == Some("sh") && words.any(|w| w == "run")
    }

    /// Tagged `continue` (`sh,run,continue`): runs in the folder the runnable fence before it,
    /// in the same file, left, so a page can walk through steps with prose between them.
    fn continues(&self) -> bool {
        self.info
            .split([',', ' '])
            .map(str::trim)
            .any(|w| w == "continue")
    }

    /// Shows commands as `$ ` lines (with their output after them).
    fn is_transcript(&self) -> bool {
        self.body.iter().any(|l| l.starts_with("$ "))
    }

    /// The command lines: the `$ ` lines of a transcript, else every line that is not empty or
    /// a comment.
    fn commands(&self) -> Vec<String> {
        if self.is_transcript() {
            self.body
                .iter()
                .filter_map(|l| l.strip_prefix("$ "))
                .map(str::to_owned)
                .collect()
        } else {
            self.body
                .iter()
                .map(|l| l.trim())
                .filter(|l| !l.is_empty() && !l.starts_with('#'))
                .map(str::to_owned)
                .collect()
        }
    }
}

/// A Markdown text taken apart.
pub(crate) struct Markdown {
    /// Its fenced code blocks.
    fences: Vec<Fence>,
    /// The inline code spans outside them: `FILE:LINE`, code.
    spans: Vec<(String, String)>,
    /// The lines outside fences: line number (from 1), line.
    pub(crate) prose: Vec<(usize, String)>,
}

/// Takes a Markdown text apart into fences, inline code and prose.
pub(crate) fn parse_markdown(name: &str, text: &str) -> Markdown {
    let mut fences = Vec::new();
    let mut spans = Vec::new();
    let mut prose = Vec::new();
    let mut open: Option<(String, Fence)> = None;
    for (i, line) in text.lines().enumerate() {
        let trimmed = line.trim_start();
        let marker: String = trimmed
            .chars()
            .take_while(|&c| c == '`' || c == '~')
            .collect();
        match &mut open {
            Some((opened_with, fence)) => {
                if marker.len() >= opened_with.len()
                    && marker.starts_with(&opened_with[..1])
                    && trimmed[marker.len()..].trim().is_empty()
                {
                    let (_, fence) = open.take().expect("open fence");
                    fences.push(fence);
                } else {
                    fence.body.push(line.to_owned());
                }
            }
            None if marker.len() >= 3
                && marker.chars().all(|c| c == marker.as_bytes()[0] as char) =>
            {
                open = Some((
                    marker.clone(),
                    Fence {
                        at: format!("{name}:{}", i + 1),
                        info: trimmed[marker.len()..].trim().to_owned(),
                        body: Vec::new(),
                    },
                ));
            }
            None => {
                prose.push((i + 1, line.to_owned()));
                // Inline code: the odd pieces between single backticks.
                for (k, piece) in line.split('`').enumerate() {
                    if k % 2 == 1 && !piece.is_empty() {
                        spans.push((format!("{name}:{}", i + 1), piece.to_owned()));
                    }
                }
            }
        }
    }
    if let Some((_, fence)) = open {
        fences.push(fence); // an unclosed fence runs to the end of the file, as Markdown has it
    }
    Markdown {
        fences,
        spans,
        prose,
    }
}

/// One use of a tool in a command line: `gonio SUB FLAGS…` or `ies2ldt FLAGS…`.
#[derive(Debug, PartialEq)]
struct Use {
    /// `gonio SUB` or `ies2ldt`.
    tool: String,
    /// The word after `gonio SUB`, which may name a nested subcommand (`gonio catalogue index`).
    nested: Option<String>,
    /// The flags given, without `=value` (`--out-dir`, `-o`).
    flags: Vec<String>,
}

/// Every use of `gonio` or `ies2ldt` in a line of shell (or a comment mentioning one).
fn uses(line: &str) -> Vec<Use> {
    let tokens: Vec<&str> = line
        .split_whitespace()
        .map(|t| t.trim_matches(|c| "()[]{},.;:\"'`".contains(c)))
        .collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < tokens.len() {
        let tool = match tokens[i] {
            "gonio" => match tokens.get(i + 1) {
                Some(sub) if is_word(sub) => {
                    i += 1;
                    format!("gonio {sub}")
                }
                _ => {
                    i += 1;
                    continue;
                }
            },
            "ies2ldt" => "ies2ldt".to_owned(),
            _ => {
                i += 1;
                continue;
            }
        };
        let mut flags = Vec::new();
        i += 1;
        let nested = tokens
            .get(i)
            .filter(|t| tool != "ies2ldt" && is_word(t))
            .map(|t| (*t).to_owned());
        while let Some(&t) = tokens.get(i) {
            if ["|", "||", "&&", ";", ">", "2>&1"].contains(&t) || t.starts_with('#') {
                break;
            }
            if let Some(flag) = flag_of(t) {
                flags.push(flag);
            }
            i += 1;
        }
        out.push(Use {
            tool,
            nested,
            flags,
        });
    }
    out
}

/// A subcommand-like word: lower case letters, digits and dashes.
fn is_word(t: &str) -> bool {
    t.starts_with(|c: char| c.is_ascii_lowercase())
        && t.chars()
            .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '-')
}

/// `--flag` or `-f` of an argument (`--x=1` gives `--x`); not a negative number or `--`.
fn flag_of(t: &str) -> Option<String> {
    let name = t.split('=').next().unwrap_or(t);
    let body = name.strip_prefix('-')?;
    let ok = match body.strip_prefix('-') {
        Some(long) => long.starts_with(|c: char| c.is_ascii_alphabetic()),
        None => body.len() == 1 && body.starts_with(|c: char| c.is_ascii_alphabetic()),
    };
    ok.then(|| name.to_owned())
}

/// The flags a `--help` text lists (`-o, --output <OUT>` gives `-o` and `--output`).
fn help_flags(help: &str) -> BTreeSet<String> {
    let mut flags = BTreeSet::new();
    for line in help.lines() {
        let line = line.trim_start();
        if !line.starts_with('-') {
            continue;
        }
        // `-o, --output <OUT>  description`: the names, then their value; a line of
        // possible values (`- aces: …`) names none.
        for t in line.split([' ', ',']).filter(|t| !t.is_empty()) {
            match flag_of(t) {
                Some(flag) => flags.insert(flag),
                None if t.starts_with(['<', '[']) => continue,
                None => break,
            };
        }
    }
    flags
}

/// The subcommands `gonio --help` lists.
fn help_subcommands(help: &str) -> BTreeSet<String> {
    help.lines()
        .skip_while(|l| !l.starts_with("Commands:"))
        .skip(1)
        .take_while(|l| l.starts_with("  "))
        .filter_map(|l| l.split_whitespace().next())
        .map(str::to_owned)
        .collect()
}

/// What `BIN ARGS… --help` prints.
fn help(bin: &str, args: &[&str]) -> String {
    let out = Command::new(bin)
        .args(args)
        .arg("--help")
        .output()
        .expect("run --help");
    assert_eq!(out.status.code(), Some(0), "{bin} {args:?} --help");
    String::from_utf8(out.stdout).expect("UTF-8 help")
}

/// The tools' flags, from their `--help`: `gonio SUB` and `ies2ldt` → flags.
fn known_flags() -> BTreeMap<String, BTreeSet<String>> {
    let gonio = env!("CARGO_BIN_EXE_gonio");
    let mut known = BTreeMap::new();
    for sub in help_subcommands(&help(gonio, &[])) {
        if sub != "help" {
            let text = help(gonio, &[&sub]);
            for nested in help_subcommands(&text) {
                if nested != "help" {
                    let flags = help_flags(&help(gonio, &[&sub, &nested]));
                    known.insert(format!("gonio {sub} {nested}"), flags);
                }
            }
            known.insert(format!("gonio {sub}"), help_flags(&text));
        }
    }
    known.insert(
        "ies2ldt".to_owned(),
        help_flags(&help(env!("CARGO_BIN_EXE_ies2ldt"), &[])),
    );
    known
}

/// The problems with the uses in `lines` (each `(FILE:LINE, line)`): unknown subcommands and
/// flags.
fn check_flags(
    lines: &[(String, String)],
    known: &BTreeMap<String, BTreeSet<String>>,
) -> Vec<String> {
    let mut problems = Vec::new();
    for (at, line) in lines {
        for mut u in uses(line) {
            // `gonio catalogue index …`: the nested subcommand's own flags.
            if let Some(n) = &u.nested
                && known.contains_key(&format!("{} {n}", u.tool))
            {
                u.tool = format!("{} {n}", u.tool);
            }
            match known.get(&u.tool) {
                None => problems.push(format!("{at}: `{}` is no command: {line}", u.tool)),
                Some(flags) => {
                    for f in u.flags.iter().filter(|f| !flags.contains(*f)) {
                        problems.push(format!("{at}: `{} {f}` is no flag: {line}", u.tool));
                    }
                }
            }
        }
    }
    problems
}

/// The guide's files: `README.md` and `docs/**/*.md`, with their text.
pub(crate) fn guide() -> Vec<(String, String)> {
    let root = repo();
    let mut files = vec![root.join("README.md")];
    files.extend(gonio_testkit::files_with(&root.join("docs"), "md"));
    files
        .into_iter()
        .map(|p| {
            let text =
                std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
            let name = p.strip_prefix(&root).unwrap_or(&p).display().to_string();
            (name, text)
        })
        .collect()
}

/// Every command line of every fence and every inline span that starts with a tool, with where
/// it is. Output lines of transcripts are left out (they are not commands).
fn command_lines(files: &[(String, String)]) -> Vec<(String, String)> {
    let mut lines = Vec::new();
    for (name, text) in files {
        let Markdown { fences, spans, .. } = parse_markdown(name, text);
        for f in &fences {
            if f.is_transcript() {
                lines.extend(f.commands().into_iter().map(|c| (f.at.clone(), c)));
            } else {
                // Every line, comments included: a comment that names a flag names a real one.
                lines.extend(f.body.iter().map(|l| (f.at.clone(), l.clone())));
            }
        }
        lines.extend(
            spans
                .into_iter()
                .filter(|(_, s)| s.starts_with("gonio ") || s.starts_with("ies2ldt")),
        );
    }
    lines
}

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

/// The anchor GitHub gives a heading: lower case, letters, digits, `-` and `_` kept, spaces to
/// `-`, everything else dropped.
fn slug(heading: &str) -> String {
    heading
        .trim()
        .to_lowercase()
        .chars()
        .filter_map(|c| match c {
            ' ' => Some('-'),
            c if c.is_alphanumeric() || c == '-' || c == '_' => Some(c),
            _ => None,
        })
        .collect()
}

/// The anchors of a Markdown text's headings (outside fences).
fn anchors(text: &str) -> BTreeSet<String> {
    parse_markdown("", text)
        .prose
        .iter()
        .filter(|(_, l)| l.starts_with('#'))
        .map(|(_, l)| slug(l.trim_start_matches('#')))
        .collect()
}

/// The targets of the inline links `[text](target)` in a line.
fn link_targets(line: &str) -> Vec<&str> {
    line.match_indices("](")
        .filter_map(|(k, _)| {
            let rest = &line[k + 2..];
            rest.find(')').map(|end| &rest[..end])
        })
        .collect()
}

/// The problems with the relative links of `files` (each `(path from the repository root,
/// text)`): missing files and anchors.
pub(crate) fn check_links(root: &Path, files: &[(String, String)]) -> Vec<String> {
    let mut problems = Vec::new();
    for (name, text) in files {
        let dir = Path::new(name).parent().unwrap_or(Path::new(""));
        for (n, line) in parse_markdown(name, text).prose {
            for target in link_targets(&line) {
                if target.contains("://") || target.starts_with("mailto:") {
                    continue;
                }
                let (file, anchor) = target.split_once('#').unwrap_or((target, ""));
                let at = format!("{name}:{n}");
                let target_text = if file.is_empty() {
                    Some(text.clone())
                } else {
                    std::fs::read(root.join(dir).join(file))
                        .ok()
                        .map(|b| String::from_utf8_lossy(&b).into_owned())
                };
                let folder = !file.is_empty() && root.join(dir).join(file).is_dir();
                match target_text {
                    None if folder && anchor.is_empty() => {}
                    None => problems.push(format!("{at}: {target}: no such file")),
                    Some(t) if !anchor.is_empty() && !anchors(&t).contains(anchor) => {
                        problems.push(format!("{at}: {target}: no such heading"))
                    }
                    Some(_) => {}
                }
            }
        }
    }
    problems
}

#[test]
fn every_link_in_the_guide_points_at_a_file_and_heading() {
    let files = guide();
    let links: usize = files
        .iter()
        .map(|(_, t)| t.lines().map(|l| link_targets(l).len()).sum::<usize>())
        .sum();
    assert!(links > 30, "only {links} links found");
    let problems = check_links(&repo(), &files);
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn a_missing_file_or_heading_is_caught_and_headings_slug_as_on_github() {
    assert_eq!(
        slug(" `gonio convert IN -o OUT`: IES ⇄ EULUMDAT"),
        "gonio-convert-in--o-out-ies--eulumdat"
    );
    assert_eq!(
        slug(" A word on names: LDT and `.ldt`"),
        "a-word-on-names-ldt-and-ldt"
    );
    let files = [(
        "README.md".to_owned(),
        "# Top\n[a](docs/nowhere.md) [b](#top) [c](#missing) [d](https://x.org/y) [e](docs/)\n"
            .to_owned(),
    )];
    let problems = check_links(&repo(), &files);
    assert_eq!(problems.len(), 2, "{problems:?}");
    assert!(
        problems[0].contains("docs/nowhere.md: no such file"),
        "{problems:?}"
    );
    assert!(
        problems[1].contains("#missing: no such heading"),
        "{problems:?}"
    );
}

#[test]
fn every_gonio_and_ies2ldt_flag_in_the_guide_exists() {
    let known = known_flags();
    // The help parse found what it should, or the check below would pass on nothing.
    assert!(known["gonio render"].contains("--width"), "{known:?}");
    assert!(known["gonio render"].contains("-o"), "{known:?}");
    assert!(known["ies2ldt"].contains("--out-dir"), "{known:?}");
    let lines = command_lines(&guide());
    let checked: usize = lines.iter().map(|(_, l)| uses(l).len()).sum();
    assert!(checked > 30, "only {checked} uses of gonio/ies2ldt found");
    let problems = check_flags(&lines, &known);
    assert!(problems.is_empty(), "{}", problems.join("\n"));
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
fn an_unknown_flag_or_subcommand_is_caught_in_any_fence_and_inline_code() {
    let known = BTreeMap::from([(
        "gonio info".to_owned(),
        BTreeSet::from(["--json".to_owned(), "-h".to_owned()]),
    )]);
    let text = "See `gonio info --jsn`.\n\n```sh\ngonio info x.ies --json # fine\n\
                gonio inf x.ies\n```\n\n```toml\nkey = 1 # (gonio info --lamp-set 2)\n```\n";
    let fences = parse_markdown("t.md", text).fences;
    assert_eq!(fences.len(), 2);
    let problems = check_flags(&command_lines(&[("t.md".into(), text.into())]), &known);
    assert_eq!(problems.len(), 3, "{problems:?}");
    assert!(
        problems[0].contains("gonio inf` is no command"),
        "{problems:?}"
    );
    assert!(problems[1].contains("--lamp-set"), "{problems:?}");
    assert!(
        problems[2].contains("t.md:1: `gonio info --jsn`"),
        "{problems:?}"
    );
}

#[test]
fn flags_are_read_from_clap_help() {
    let help = "Usage: gonio render [OPTIONS] <SCENE>\n\nOptions:\n  -o, --output <OUT>  the picture\n      \
                --hdr <HDR>     linear\n          - aces: a tone curve --not-a-flag\n  -h, --help  Print help\n";
    let flags: Vec<String> = help_flags(help).into_iter().collect();
    assert_eq!(flags, ["--hdr", "--help", "--output", "-h", "-o"]);
    let subs = help_subcommands(
        "Usage: gonio <COMMAND>\n\nCommands:\n  info  Print\n  help  Print this\n\nOptions:\n",
    );
    assert_eq!(subs, BTreeSet::from(["help".to_owned(), "info".to_owned()]));
}

#[test]
fn uses_stop_at_pipes_and_comments_and_skip_negative_numbers() {
    let u = uses("gonio render a.toml -o x.png --exposure -1.5 | jq . # --not-this");
    assert_eq!(
        u,
        [Use {
            tool: "gonio render".into(),
            nested: None,
            flags: vec!["-o".into(), "--exposure".into()]
        }]
    );
    // The word after the subcommand may be a nested subcommand.
    let u = uses("gonio catalogue search x.sqlite --like a.exr");
    assert_eq!(u[0].nested.as_deref(), Some("search"));
    assert!(uses("cargo run --release --bin gonio -- info FILE").is_empty());
    assert_eq!(
        uses("xvfb-run -a gonio view r.toml --frames=3")[0].flags,
        ["--frames"]
    );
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
