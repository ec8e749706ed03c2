//! What a front end reads from a path's name before it opens the file.

use std::path::Path;

/// The extension of `path`, lowercased (`"x/Lum.LDT"` → `"ldt"`): what output format, input
/// kind or source key a file name asks for. `None` without one, or when it is not UTF-8.
pub fn extension(path: &Path) -> Option<String> {
    path.extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_extension_is_lowercased_and_may_be_missing() {
        assert_eq!(extension(Path::new("x/Lum.LDT")).as_deref(), Some("ldt"));
        assert_eq!(extension(Path::new("a.b.Exr")).as_deref(), Some("exr"));
        assert_eq!(extension(Path::new("README")), None);
        assert_eq!(extension(Path::new(".hidden")), None);
    }
}
