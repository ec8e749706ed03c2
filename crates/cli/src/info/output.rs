//! What every `gonio info` report shares: reading the input with the exit code its failure
//! deserves, an aligned two-column table, and pretty JSON ending in a newline.

use std::path::Path;

use serde_json::Value;

use crate::Failure;

/// Reads `path` (`what` names it in the message). A missing file or a folder is bad input
/// (exit 2); any other failure to read is the machine's (exit 1).
pub fn read(path: &Path, what: &str) -> Result<Vec<u8>, Failure> {
    std::fs::read(path).map_err(|e| {
        let msg = format!("{}: cannot read {what}: {e}", path.display());
        if matches!(
            e.kind(),
            std::io::ErrorKind::NotFound | std::io::ErrorKind::IsADirectory
        ) {
            Failure::BadInput(msg)
        } else {
            Failure::Failed(msg)
        }
    })
}

/// `v` as pretty-printed JSON and a final newline.
pub fn json_text(v: &Value) -> Result<String, Failure> {
    let mut s = serde_json::to_string_pretty(v).map_err(|e| Failure::Failed(e.to_string()))?;
    s.push('\n');
    Ok(s)
}

/// A table of `key value` rows, the values starting in one column.
pub struct Table {
    width: usize,
    text: String,
}

impl Table {
    /// A table whose values start at column `width` (keys are padded to it).
    pub fn new(width: usize) -> Table {
        Table {
            width,
            text: String::new(),
        }
    }

    /// Appends one row. A key as long as the column still gets one space after it.
    pub fn row(&mut self, key: &str, value: impl AsRef<str>) {
        let w = self.width.max(key.chars().count() + 1);
        self.text
            .push_str(&format!("{key:<w$}{}\n", value.as_ref()));
    }

    /// Appends text as it is (a section heading, indented lines).
    pub fn push(&mut self, text: &str) {
        self.text.push_str(text);
    }

    /// The column values start in.
    pub fn width(&self) -> usize {
        self.width
    }

    /// The finished text.
    pub fn into_string(self) -> String {
        self.text
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_line_up_and_json_ends_in_a_newline() {
        let mut t = Table::new(8);
        t.row("file", "a.ies");
        t.row("version", "LM-63-2002");
        t.row("a long key", "x");
        assert_eq!(
            t.into_string(),
            "file    a.ies\nversion LM-63-2002\na long key x\n"
        );
        assert_eq!(
            json_text(&serde_json::json!({"a": 1})).unwrap(),
            "{\n  \"a\": 1\n}\n"
        );
    }

    #[test]
    fn a_missing_file_is_bad_input_and_names_the_file() {
        let f = read(Path::new("/nonexistent/x.ies"), "the file").unwrap_err();
        assert_eq!(f.exit_code(), 2);
        assert!(
            f.message()
                .starts_with("/nonexistent/x.ies: cannot read the file")
        );
    }
}
