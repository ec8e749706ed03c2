//! Checking values read from a TOML file against their spans, for every parser of the scene
//! file (the scene's own tables here, gonio-calc's `[[grid]]` tables): each error names the
//! file, line, column and dotted key, worded alike whoever reports it.

use toml::Spanned;

use crate::error::Location;

/// Builds the caller's error type from file, location, key and message.
pub type MakeError<E> = fn(file: String, location: Location, key: String, message: String) -> E;

/// Turns byte offsets into the scene text into errors of type `E`, and checks numbers.
pub struct SpanCheck<'a, E> {
    /// The file, as the caller named it.
    pub file: &'a str,
    /// The whole text the spans point into.
    pub text: &'a str,
    make: MakeError<E>,
}

impl<'a, E> SpanCheck<'a, E> {
    /// Checks values of `text` (named `file` in errors), making errors with `make`.
    pub fn new(file: &'a str, text: &'a str, make: MakeError<E>) -> Self {
        SpanCheck { file, text, make }
    }

    /// An error about `key` at byte `offset`.
    pub fn err(&self, offset: usize, key: impl Into<String>, message: impl Into<String>) -> E {
        (self.make)(
            self.file.to_string(),
            Location::from_offset(self.text, offset),
            key.into(),
            message.into(),
        )
    }

    /// A finite number for which `ok` holds; otherwise an error saying what was `expected`.
    pub fn number(
        &self,
        v: &Spanned<f64>,
        key: &str,
        ok: impl Fn(f64) -> bool,
        expected: &str,
    ) -> Result<f64, E> {
        let x = *v.get_ref();
        if !x.is_finite() || !ok(x) {
            return Err(self.err(
                v.span().start,
                key,
                format!("{x} is out of range; expected {expected}"),
            ));
        }
        Ok(x)
    }

    /// A vector (an array of coordinates) whose every component is finite.
    pub fn finite<const N: usize>(&self, v: &Spanned<[f64; N]>, key: &str) -> Result<[f64; N], E> {
        let a = *v.get_ref();
        if a.iter().any(|c| !c.is_finite()) {
            return Err(self.err(v.span().start, key, format!("{a:?} is not a finite vector")));
        }
        Ok(a)
    }

    /// The `[table]` or `[[array]]` (with its index, `light[2]`) that contains byte `offset`,
    /// for naming the key of errors that toml reports without one; empty at the top level.
    pub fn table_at(&self, offset: usize) -> String {
        let mut current = String::new();
        let mut counts: Vec<(String, usize)> = Vec::new();
        let mut pos = 0;
        for line in self.text.split_inclusive('\n') {
            if pos > offset {
                break;
            }
            let t = line.trim();
            if let Some(name) = t.strip_prefix("[[").and_then(|r| r.split("]]").next()) {
                let name = name.trim().to_string();
                let n = match counts.iter_mut().find(|(k, _)| *k == name) {
                    Some((_, n)) => {
                        *n += 1;
                        *n
                    }
                    None => {
                        counts.push((name.clone(), 0));
                        0
                    }
                };
                current = format!("{name}[{n}]");
            } else if let Some(name) = t.strip_prefix('[').and_then(|r| r.split(']').next()) {
                current = name.trim().to_string();
            }
            pos += line.len();
        }
        current
    }

    /// The key a toml error is about: the table holding its offset, with the field where toml
    /// names an unknown one in backticks.
    pub fn toml_key(&self, offset: usize, message: &str) -> String {
        let table = self.table_at(offset);
        let field = message
            .split('`')
            .nth(1)
            .filter(|_| message.contains("field"));
        match (table.is_empty(), field) {
            (false, Some(f)) if message.starts_with("unknown") => format!("{table}.{f}"),
            (true, Some(f)) if message.starts_with("unknown") => f.to_string(),
            (false, _) => table,
            (true, _) => "(top level)".to_string(),
        }
    }
}
