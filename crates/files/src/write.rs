//! Atomic writes. The bytes go to a temporary file created in the destination's own folder (so the
//! rename stays on one file system and is atomic), are flushed to disk, get the permissions a plain
//! write would give (the replaced file's, else rw-r--r--), and only then is the file renamed onto
//! the destination. Whatever fails before the rename leaves the destination as it was and removes
//! the temporary file.

use std::fs;
use std::io::{self, Write};
use std::path::Path;

use crate::Error;

/// What a write does when the destination already exists.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Overwrite {
    /// Replace it (atomically: readers see the old file or the new one).
    Replace,
    /// Keep it and fail with [`Error::Exists`]. The check is the rename itself (no-clobber), so
    /// a file another process creates meanwhile is kept too.
    Refuse,
}

/// The folder of a file path (`.` for a bare file name).
pub fn folder_of(path: &Path) -> &Path {
    match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    }
}

/// Whether `a` and `b` name the same existing file (by any path: links, `..`, relative), so a
/// front end can refuse to write over one of its inputs.
pub fn same_file(a: &Path, b: &Path) -> bool {
    match (fs::canonicalize(a), fs::canonicalize(b)) {
        (Ok(x), Ok(y)) => x == y,
        _ => false,
    }
}

/// Writes `bytes` to `path` atomically, replacing what is there.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), Error> {
    write_with(path, Overwrite::Replace, |w| w.write_all(bytes))
}

/// Writes `bytes` to a new file at `path` atomically; an existing file is kept
/// ([`Error::Exists`]).
pub fn write_new(path: &Path, bytes: &[u8]) -> Result<(), Error> {
    write_with(path, Overwrite::Refuse, |w| w.write_all(bytes))
}

/// [`write_atomic`], but only when `path` does not already hold exactly `bytes`, so a generator
/// run twice leaves the tree and its file times alone. Returns whether it wrote.
pub fn write_if_changed(path: &Path, bytes: &[u8]) -> Result<bool, Error> {
    if fs::read(path).ok().as_deref() == Some(bytes) {
        return Ok(false);
    }
    write_atomic(path, bytes).map(|()| true)
}

/// Writes whatever `fill` writes to `path` atomically. If `fill` fails (an encoder giving up half
/// way, say), the destination is untouched and the error is [`Error::Io`] with `fill`'s error as
/// its cause.
pub fn write_with(
    path: &Path,
    overwrite: Overwrite,
    fill: impl FnOnce(&mut dyn Write) -> io::Result<()>,
) -> Result<(), Error> {
    let fail = |what| io_error(path, what);
    if overwrite == Overwrite::Refuse && path.exists() {
        // Checked early too, so nothing is written in vain; the rename below re-checks.
        return Err(Error::Exists {
            path: path.to_path_buf(),
        });
    }
    // Dropping `tmp` before `persist` (any `?` below) deletes the temporary file.
    let mut tmp = temp_beside(path)?;
    {
        let mut w = io::BufWriter::new(tmp.as_file_mut());
        fill(&mut w).map_err(fail("cannot write"))?;
        w.flush().map_err(fail("cannot write"))?;
    }
    tmp.as_file().sync_all().map_err(fail("cannot write"))?;
    plain_permissions(path, tmp.path())?;
    match overwrite {
        Overwrite::Replace => tmp
            .persist(path)
            .map(drop)
            .map_err(|e| fail("cannot rename into place")(e.error)),
        Overwrite::Refuse => tmp.persist_noclobber(path).map(drop).map_err(|e| {
            if e.error.kind() == io::ErrorKind::AlreadyExists {
                Error::Exists {
                    path: path.to_path_buf(),
                }
            } else {
                fail("cannot rename into place")(e.error)
            }
        }),
    }
}

/// Creates or replaces the file at `path` atomically for a writer that opens files by name itself
/// (SQLite): `fill` gets the path of an empty temporary file beside the destination, writes it
/// however it likes and closes it; the file is then flushed to disk, given the permissions a
/// plain write would give it and renamed onto `path`. If `fill` fails, the destination is
/// untouched, the temporary file is removed and the error is [`Error::Io`] with `fill`'s error
/// as its cause.
pub fn write_via_path(
    path: &Path,
    fill: impl FnOnce(&Path) -> io::Result<()>,
) -> Result<(), Error> {
    let fail = |what| io_error(path, what);
    let tmp = temp_beside(path)?;
    fill(tmp.path()).map_err(fail("cannot write"))?;
    // The writer closed its own handle; sync what it left through ours.
    fs::File::open(tmp.path())
        .and_then(|f| f.sync_all())
        .map_err(fail("cannot write"))?;
    plain_permissions(path, tmp.path())?;
    tmp.persist(path)
        .map(drop)
        .map_err(|e| fail("cannot rename into place")(e.error))
}

/// The [`Error::Io`] of step `what` of writing `path`.
fn io_error<'a>(path: &'a Path, what: &'static str) -> impl Fn(io::Error) -> Error + 'a {
    move |source| Error::Io {
        path: path.to_path_buf(),
        what,
        source,
    }
}

/// An empty temporary file in `path`'s folder, named `.NAME.XXXXXX.tmp` after it; deleted when
/// dropped, so a write that fails before the rename leaves nothing behind.
fn temp_beside(path: &Path) -> Result<tempfile::NamedTempFile, Error> {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    tempfile::Builder::new()
        .prefix(&format!(".{name}."))
        .suffix(".tmp")
        .tempfile_in(folder_of(path))
        .map_err(io_error(path, "cannot create a temporary file beside it"))
}

/// Gives the temporary file `tmp` what a plain write of `path` would: the replaced file's
/// permissions, else rw-r--r-- (temporary files are created private, 0600).
#[cfg(unix)]
fn plain_permissions(path: &Path, tmp: &Path) -> Result<(), Error> {
    use std::os::unix::fs::PermissionsExt;
    let perms = fs::metadata(path)
        .map(|m| m.permissions())
        .unwrap_or_else(|_| fs::Permissions::from_mode(0o644));
    fs::set_permissions(tmp, perms).map_err(io_error(
        path,
        "cannot set the permissions of the temporary file",
    ))
}

/// Elsewhere the temporary file already has the folder's default permissions.
#[cfg(not(unix))]
fn plain_permissions(_path: &Path, _tmp: &Path) -> Result<(), Error> {
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use gonio_testkit::file_names;

    #[test]
    fn an_atomic_replace_leaves_the_new_bytes_and_no_temporary() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("a.toml");
        fs::write(&p, "old").unwrap();
        write_atomic(&p, b"new").unwrap();
        assert_eq!(fs::read_to_string(&p).unwrap(), "new");
        write_atomic(&dir.path().join("b.png"), b"png").unwrap();
        assert_eq!(file_names(dir.path()), ["a.toml", "b.png"]);
    }

    #[test]
    fn two_writers_of_one_file_at_once_leave_one_whole_file() {
        // As two processes caching the same interreflection transfer do: different lengths, so
        // a mix of the two would show.
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("transfer.bin");
        let (a, b) = (vec![0xaa_u8; 300_000], vec![0x55_u8; 200_000]);
        std::thread::scope(|s| {
            for bytes in [&a, &b] {
                let p = &p;
                s.spawn(move || {
                    for _ in 0..20 {
                        write_atomic(p, bytes).unwrap();
                    }
                });
            }
            s.spawn(|| {
                for _ in 0..200 {
                    if let Ok(seen) = fs::read(&p) {
                        assert!(seen == a || seen == b, "a mixed file: {} bytes", seen.len());
                    }
                }
            });
        });
        let last = fs::read(&p).unwrap();
        assert!(last == a || last == b);
        assert_eq!(file_names(dir.path()), ["transfer.bin"]);
    }

    #[cfg(unix)]
    #[test]
    fn a_new_file_is_readable_by_others_and_a_replaced_one_keeps_its_permissions() {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().unwrap();
        let mode = |p: &Path| fs::metadata(p).unwrap().permissions().mode() & 0o777;
        let fresh = dir.path().join("fresh");
        write_atomic(&fresh, b"x").unwrap();
        assert_eq!(mode(&fresh), 0o644);
        let private = dir.path().join("private");
        fs::write(&private, "old").unwrap();
        fs::set_permissions(&private, fs::Permissions::from_mode(0o600)).unwrap();
        write_atomic(&private, b"new").unwrap();
        assert_eq!(mode(&private), 0o600);
    }

    #[test]
    fn no_clobber_refuses_an_existing_file_and_keeps_it() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("out.hdr");
        write_new(&p, b"first").unwrap();
        let e = write_new(&p, b"second").unwrap_err();
        assert!(matches!(&e, Error::Exists { path } if path == &p), "{e:?}");
        assert_eq!(e.to_string(), format!("{}: already exists", p.display()));
        assert_eq!(fs::read(&p).unwrap(), b"first");
        assert_eq!(file_names(dir.path()), ["out.hdr"]);
    }

    #[test]
    fn an_interrupted_write_leaves_the_target_intact_and_no_temporary() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("scene.toml");
        fs::write(&p, "the good scene").unwrap();
        let e = write_with(&p, Overwrite::Replace, |w| {
            w.write_all(b"half a sc")?;
            Err(io::Error::other("encoder gave up"))
        })
        .unwrap_err();
        assert_eq!(fs::read_to_string(&p).unwrap(), "the good scene");
        assert_eq!(file_names(dir.path()), ["scene.toml"]);
        // The message names the file first, and the cause is kept.
        let text = e.to_string();
        assert!(
            text.starts_with(&p.display().to_string()) && text.contains("cannot write"),
            "{text}"
        );
        let cause = std::error::Error::source(&e).unwrap();
        assert_eq!(cause.to_string(), "encoder gave up");
    }

    #[test]
    fn a_missing_folder_is_an_error_naming_the_file() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("no/such/folder/out.png");
        let e = write_atomic(&p, b"x").unwrap_err();
        let Error::Io { source, .. } = &e else {
            panic!("{e:?}")
        };
        assert_eq!(source.kind(), io::ErrorKind::NotFound);
        assert!(e.to_string().starts_with(&p.display().to_string()), "{e}");
    }

    #[test]
    fn write_if_changed_leaves_identical_files_alone() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("a.txt");
        assert!(write_if_changed(&p, b"one").unwrap());
        let before = fs::metadata(&p).unwrap().modified().unwrap();
        std::thread::sleep(std::time::Duration::from_millis(20));
        assert!(!write_if_changed(&p, b"one").unwrap());
        assert_eq!(fs::metadata(&p).unwrap().modified().unwrap(), before);
        assert!(write_if_changed(&p, b"two").unwrap());
        assert_eq!(fs::read(&p).unwrap(), b"two");
    }

    #[test]
    fn the_same_file_is_recognised_by_another_path_and_a_missing_one_is_not() {
        let dir = tempfile::tempdir().unwrap();
        let a = dir.path().join("a.toml");
        fs::write(&a, "x").unwrap();
        fs::create_dir(dir.path().join("sub")).unwrap();
        assert!(same_file(&a, &dir.path().join("sub/../a.toml")));
        assert!(!same_file(&a, &dir.path().join("b.toml")));
        fs::write(dir.path().join("b.toml"), "x").unwrap();
        assert!(
            !same_file(&a, &dir.path().join("b.toml")),
            "same bytes, other file"
        );
    }

    #[test]
    fn a_bare_file_name_lives_in_the_current_folder() {
        assert_eq!(folder_of(Path::new("out.png")), Path::new("."));
        assert_eq!(folder_of(Path::new("a/b.png")), Path::new("a"));
    }

    #[test]
    fn a_write_by_path_lands_whole_or_not_at_all() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("index.sqlite");
        fs::write(&p, "old").unwrap();
        write_via_path(&p, |tmp| fs::write(tmp, "new")).unwrap();
        assert_eq!(fs::read_to_string(&p).unwrap(), "new");
        let e = write_via_path(&p, |tmp| {
            fs::write(tmp, "half")?;
            Err(io::Error::other("gave up"))
        })
        .unwrap_err();
        assert!(e.to_string().contains("cannot write"), "{e}");
        assert_eq!(fs::read_to_string(&p).unwrap(), "new");
        assert_eq!(file_names(dir.path()), ["index.sqlite"]);
    }
}
