//! The newcomer's setup is CI's: one list of Debian packages (`.ci/packages.txt`) that `.ci/run`
//! installs and the README's install line names, and the README's test command is the one
//! `.ci/run` runs. A test that needs a program says which package to install in its message
//! (`apt-get install PACKAGE`); every package so named is on the list.

use std::collections::BTreeSet;
use std::path::Path;

use crate::repo;

/// The install line of the README: `apt-get update && apt-get install -y
/// --no-install-recommends PACKAGES…`, the same flags `.ci/run` installs with.
const INSTALL: &str = "apt-get update && apt-get install -y --no-install-recommends ";

/// The packages of a `.ci/packages.txt` text: one a line, `#` starts a comment.
fn listed(text: &str) -> Vec<String> {
    text.lines()
        .map(|l| l.split('#').next().unwrap_or("").trim())
        .filter(|l| !l.is_empty())
        .map(str::to_owned)
        .collect()
}

/// The lines of the README's ```sh fences (outside them, a line is prose).
fn sh_lines(readme: &str) -> Vec<&str> {
    let (mut inside, mut out) = (false, Vec::new());
    for line in readme.lines() {
        if line.starts_with("```") {
            inside = line.trim_start_matches('`').starts_with("sh") && !inside;
            continue;
        }
        if inside {
            out.push(line);
        }
    }
    out
}

/// The packages of the README's install line, or why there is none.
fn readme_packages(readme: &str) -> Result<Vec<String>, String> {
    let lines: Vec<&str> = sh_lines(readme)
        .into_iter()
        .filter(|l| l.contains("apt-get install"))
        .collect();
    match lines.as_slice() {
        [line] => line
            .strip_prefix(INSTALL)
            .map(|rest| rest.split_whitespace().map(str::to_owned).collect())
            .ok_or_else(|| format!("the README's install line is not `{INSTALL}…`: {line:?}")),
        _ => Err(format!(
            "the README should have one install line in its sh fences, it has {lines:?}"
        )),
    }
}

/// The README's test command: its `cargo test` line, without the comment.
fn readme_test_command(readme: &str) -> Option<String> {
    sh_lines(readme)
        .into_iter()
        .find(|l| l.trim_start().starts_with("cargo test"))
        .map(|l| l.split('#').next().unwrap_or("").trim().to_owned())
}

/// The packages named after `apt-get install` (and its flags) in `text`: the words up to the
/// first that is no package name, or the one closing with punctuation (`xvfb)`).
fn named_in_messages(text: &str) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    for (at, _) in text.match_indices("apt-get install") {
        for word in text[at + "apt-get install".len()..].split_whitespace() {
            if word.starts_with('-') {
                continue;
            }
            let name = word.trim_end_matches(|c: char| !c.is_ascii_alphanumeric());
            let is_package = !name.is_empty()
                && name.starts_with(|c: char| c.is_ascii_lowercase() || c.is_ascii_digit())
                && name
                    .chars()
                    .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || "+-.".contains(c));
            if !is_package {
                break;
            }
            out.insert(name.to_owned());
            if name.len() < word.len() {
                break;
            }
        }
    }
    out
}

/// Every `.rs` file under `dir`, recursively.
fn rust_files(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display())) {
        let p = entry.unwrap().path();
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|e| e == "rs") {
            out.push(p);
        }
    }
}

#[test]
fn the_readme_installs_the_packages_ci_installs_and_runs_its_test_command() {
    let root = repo();
    let read =
        |p: &str| std::fs::read_to_string(root.join(p)).unwrap_or_else(|e| panic!("{p}: {e}"));
    let (readme, run, list) = (read("README.md"), read(".ci/run"), read(".ci/packages.txt"));
    let packages = listed(&list);
    assert!(!packages.is_empty(), ".ci/packages.txt names no package");
    assert_eq!(
        readme_packages(&readme).unwrap(),
        packages,
        "the README's install line and .ci/packages.txt differ"
    );
    // .ci/run installs the list (with the README's flags) and names no package of its own.
    assert!(
        run.contains(".ci/packages.txt"),
        ".ci/run does not read the list"
    );
    let installs: Vec<&str> = run
        .lines()
        .filter(|l| l.contains("apt-get install"))
        .collect();
    assert_eq!(
        installs,
        [r#"  apt-get install -y -qq --no-install-recommends "${need[@]}""#],
        ".ci/run should install only the list, as the README does"
    );
    let test = readme_test_command(&readme).expect("the README shows the test command");
    let ran: Vec<&str> = run
        .lines()
        .map(str::trim)
        .filter(|l| l.starts_with("cargo test"))
        .collect();
    assert_eq!(ran, [test.as_str()], ".ci/run runs another test command");
}

#[test]
fn every_package_a_test_asks_for_is_on_the_list() {
    let root = repo();
    let packages: BTreeSet<String> =
        listed(&std::fs::read_to_string(root.join(".ci/packages.txt")).unwrap())
            .into_iter()
            .collect();
    let mut files = Vec::new();
    for dir in ["crates", "tests", "xtask"] {
        rust_files(&root.join(dir), &mut files);
    }
    let mut asked = BTreeSet::new();
    // (This file's own examples of the checker are no requests.)
    files.retain(|f| !f.ends_with("crates/cli/tests/it/setup.rs"));
    for f in &files {
        let text = std::fs::read_to_string(f).unwrap();
        for p in named_in_messages(&text) {
            asked.insert((p, f.strip_prefix(&root).unwrap().display().to_string()));
        }
    }
    let missing: Vec<_> = asked
        .iter()
        .filter(|(p, _)| !packages.contains(p))
        .collect();
    assert!(
        missing.is_empty(),
        "asked for but not on .ci/packages.txt: {missing:?}"
    );
    // The messages of the tests that run a program name it: Chromium, Xvfb, xdotool,
    // ImageMagick, and the renderer's lavapipe.
    for p in [
        "chromium-headless-shell",
        "xvfb",
        "xdotool",
        "imagemagick",
        "mesa-vulkan-drivers",
    ] {
        assert!(
            asked.iter().any(|(a, _)| a == p),
            "no test message names {p}"
        );
    }
}

#[test]
fn the_checks_read_lists_lines_and_messages_as_meant() {
    assert_eq!(
        listed("# c\nxvfb  # the display\n\n imagemagick\n"),
        ["xvfb", "imagemagick"]
    );
    let readme = "```sh\ncargo test --workspace   # all\n```\ntext apt-get install no\n\
                  ```sh\napt-get update && apt-get install -y --no-install-recommends a b-1\n```\n";
    assert_eq!(readme_packages(readme).unwrap(), ["a", "b-1"]);
    assert_eq!(
        readme_test_command(readme).unwrap(),
        "cargo test --workspace"
    );
    // Other flags than CI's, or two install lines, are caught.
    assert!(readme_packages("```sh\napt-get install -y a\n```\n").is_err());
    assert!(readme_packages(&format!("{readme}```sh\napt-get install b\n```\n")).is_err());
    let named = |t: &str| named_in_messages(t).into_iter().collect::<Vec<_>>();
    assert_eq!(
        named("install it (apt-get install xvfb) or set DISPLAY"),
        ["xvfb"]
    );
    assert_eq!(
        named("needed: apt-get install -y imagemagick libmagickcore-6.q16-6-extra (as CI does)"),
        ["imagemagick", "libmagickcore-6.q16-6-extra"]
    );
    assert_eq!(
        named("`apt-get install mesa-vulkan-drivers`, which"),
        ["mesa-vulkan-drivers"]
    );
}
