//! Every `gonio SUB …` and `ies2ldt …` the guide names: the tools' uses read from a command
//! line, their flags read from clap's `--help`, and the check that each names a real one.

use std::collections::{BTreeMap, BTreeSet};
use std::process::Command;

use super::{Markdown, guide, parse_markdown};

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
