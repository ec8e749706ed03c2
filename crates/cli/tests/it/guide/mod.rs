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

mod examples;
mod flags;
mod links;

use crate::repo;

pub(crate) use self::links::check_links;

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
