//! The guide's relative links: each points at a file of the repository, and an anchor at one
//! of its headings, slugged as GitHub does.

use std::collections::BTreeSet;
use std::path::Path;

use super::{guide, parse_markdown};
use crate::repo;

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
