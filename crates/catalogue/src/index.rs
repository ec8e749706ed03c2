//! The index: one SQLite database, readable with `sqlite3` too.
//!
//! Tables:
//! - `catalogue_meta(key, value)`: `descriptor` (the [`FORMAT_VERSION`]: the
//!   [`DESCRIPTOR_VERSION`](crate::descriptor::DESCRIPTOR_VERSION) its shapes were made with, and the row layout) and `gonio` (the
//!   version that wrote it);
//! - `files(path, hash, error)`: every file indexed, with its content hash; `error` is the
//!   reason a bad file was skipped (NULL for a good one), so a re-index skips it too while its
//!   bytes are unchanged;
//! - `luminaires`: one row per luminaire (per lamp set of an EULUMDAT file) **per content**:
//!   identical files (the same hash, copies of one file in several folders) share their rows,
//!   whose `path` is the first of them indexed; every path of a row is in `files` under its
//!   `hash`. A row holds the data-sheet figures (columns below), `shape_flux` and `coarse`, the
//!   rotation-invariant summary that search streams;
//! - `shapes(id, descriptor)`: the full descriptor of each row, read only for the few rows whose
//!   bound can still make a search's list (kept apart so streaming reads small rows);
//! - `coarse_blocks(block, ids, fluxes, coarse)`: the ids, shape fluxes and coarse summaries of
//!   [`BLOCK`] rows at a time, in id order: what search streams (SQLite's cost per row, about
//!   half a microsecond, is then paid per block). One index led by each filtered column (`lumens`,
//!   `beam_c0`, `watts`, `cct`) and holding all of them answers the filters without reading
//!   the table.
//!
//! Writing goes to a new database file (the caller's temporary file beside the destination, then
//! renamed), in one transaction; rows of unchanged files are copied from the old index.

use std::path::{Path, PathBuf};

use rusqlite::{Connection, OptionalExtension, params};

use crate::descriptor::{Coarse, Shape};

/// What an index stores as `descriptor`: the shapes'
/// [`DESCRIPTOR_VERSION`](crate::descriptor::DESCRIPTOR_VERSION) and the row layout
/// (one row per content): an index of another format is refused (and re-indexed whole).
pub const FORMAT_VERSION: &str = "rings48-harmonics12-sub3-phi48-v1; rows per content";

use crate::{Entry, Error};

/// Rows per `coarse_blocks` row.
pub const BLOCK: usize = 256;

/// Columns of `luminaires` in table order, for copying rows between databases.
const LUMINAIRE_COLUMNS: &str = "id, path, lamp_set, hash, format, manufacturer, luminaire, number, \
     lumens, max_candela, beam_c0, beam_c90, field_c0, field_c90, downward, watts, efficacy, cct, \
     symmetry, shape_flux, coarse";

/// The content hash stored per file: 64-bit FNV-1a of the bytes, as 16 hex digits. It notices a
/// changed file between two index runs and tells identical files apart from different ones
/// (two different files of a catalogue share a hash with odds of about n²/2⁶⁵, n the number of
/// files); it does not resist an adversary.
pub fn content_hash(bytes: &[u8]) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("{h:016x}")
}

/// Writes a new index into a database file.
pub struct IndexWriter {
    conn: Connection,
}

impl IndexWriter {
    /// Starts an index in `path`, which must not exist or be an empty file (a temporary file
    /// the caller made beside the destination).
    pub fn create(path: &Path) -> Result<IndexWriter, Error> {
        let conn = Connection::open(path).map_err(|source| Error::Open {
            path: path.to_path_buf(),
            source,
        })?;
        // A fresh file renamed into place afterwards: no journal needed for atomicity.
        // 16 KiB pages hold seven 2.2 KB descriptors (4 KiB pages one each, wasting half);
        // a fresh file renamed into place afterwards needs no journal for atomicity.
        // Fenced like a reader: `keep_from` attaches the old index, which may not be ours.
        crate::fence::fence(&conn)?;
        conn.execute_batch(
            "PRAGMA page_size = 16384; PRAGMA journal_mode = OFF; PRAGMA synchronous = OFF;",
        )?;
        conn.execute_batch(crate::fence::SCHEMA)?;
        conn.execute_batch("BEGIN")?;
        conn.execute(
            "INSERT INTO catalogue_meta VALUES ('descriptor', ?1), ('gonio', ?2)",
            params![FORMAT_VERSION, env!("CARGO_PKG_VERSION")],
        )?;
        Ok(IndexWriter { conn })
    }

    /// Copies the rows of `paths` (files, luminaires, shapes) unchanged from the index at `old`
    /// (opened read-only); call before [`IndexWriter::add`], so the copied ids stay free.
    /// A kept file's luminaires are copied by its hash, whichever path they were stored under
    /// (the first copy indexed may be gone or changed). Returns the number of luminaire rows
    /// copied.
    pub fn keep_from(&mut self, old: &Path, paths: &[String]) -> Result<usize, Error> {
        if paths.is_empty() {
            return Ok(0);
        }
        // Checked as a search would check it (no trigger, view or extra table; gonio's
        // schema and format), so the copy below reads only what gonio wrote.
        drop(Catalogue::open(old)?);
        let uri = format!("file:{}?mode=ro&immutable=1", crate::fence::uri_path(old));
        self.conn
            .execute("CREATE TEMP TABLE keep (path TEXT PRIMARY KEY)", [])?;
        {
            let mut insert = self
                .conn
                .prepare("INSERT OR IGNORE INTO keep VALUES (?1)")?;
            for p in paths {
                insert.execute([p])?;
            }
        }
        // ATTACH cannot run inside a transaction.
        self.conn.execute_batch("COMMIT")?;
        self.conn.execute("ATTACH DATABASE ?1 AS old", [uri])?;
        let copied = self.conn.execute_batch(&format!(
            "BEGIN;
             INSERT INTO files SELECT path, hash, error FROM old.files WHERE path IN keep;
             INSERT INTO luminaires ({LUMINAIRE_COLUMNS})
                 SELECT {LUMINAIRE_COLUMNS} FROM old.luminaires WHERE hash IN
                     (SELECT hash FROM old.files WHERE path IN keep AND error IS NULL);
             INSERT INTO shapes SELECT s.id, s.descriptor FROM old.shapes s
                 WHERE s.id IN (SELECT id FROM luminaires);
             COMMIT;"
        ));
        copied?;
        self.conn
            .execute_batch("DETACH DATABASE old; DROP TABLE keep; BEGIN")?;
        let n: i64 = self
            .conn
            .query_row("SELECT count(*) FROM luminaires", [], |r| r.get(0))?;
        Ok(n as usize)
    }

    /// Adds a file and its entries; a copy of a file already added (or kept), the same hash,
    /// adds only its path. Returns the number of luminaire rows added.
    pub fn add(&mut self, path: &str, hash: &str, entries: &[Entry]) -> Result<usize, Error> {
        self.conn
            .prepare_cached("INSERT INTO files VALUES (?1, ?2, NULL)")?
            .execute(params![path, hash])?;
        let known: Option<i64> = self
            .conn
            .prepare_cached("SELECT 1 FROM luminaires WHERE hash = ?1 LIMIT 1")?
            .query_row([hash], |r| r.get(0))
            .optional()?;
        if known.is_some() {
            return Ok(0);
        }
        for e in entries {
            self.conn
                .prepare_cached(&format!(
                    "INSERT INTO luminaires ({LUMINAIRE_COLUMNS}) VALUES \
                     (NULL, ?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, \
                      ?16, ?17, ?18, ?19, ?20)"
                ))?
                .execute(params![
                    path,
                    e.lamp_set.map(|s| s as i64),
                    hash,
                    e.format,
                    e.manufacturer,
                    e.luminaire,
                    e.number,
                    e.lumens,
                    e.max_candela,
                    e.beam_deg.0,
                    e.beam_deg.1,
                    e.field_deg.0,
                    e.field_deg.1,
                    e.downward,
                    e.watts,
                    e.efficacy,
                    e.cct_k,
                    e.symmetry,
                    e.shape.flux,
                    e.shape.coarse().to_blob(),
                ])?;
            let id = self.conn.last_insert_rowid();
            self.conn
                .prepare_cached("INSERT INTO shapes VALUES (?1, ?2)")?
                .execute(params![id, e.shape.to_blob()])?;
        }
        Ok(entries.len())
    }

    /// Records a bad file (skipped) with its error, so a re-index skips it while unchanged.
    pub fn add_bad(&mut self, path: &str, hash: &str, error: &str) -> Result<(), Error> {
        self.conn
            .prepare_cached("INSERT INTO files VALUES (?1, ?2, ?3)")?
            .execute(params![path, hash, error])?;
        Ok(())
    }

    /// Packs the search blocks, builds the filter indexes, commits and closes the database.
    pub fn finish(self) -> Result<(), Error> {
        {
            let mut read = self
                .conn
                .prepare("SELECT id, shape_flux, coarse FROM luminaires ORDER BY id")?;
            let mut insert = self
                .conn
                .prepare("INSERT INTO coarse_blocks VALUES (NULL, ?1, ?2, ?3)")?;
            let mut rows = read.query([])?;
            let (mut ids, mut fluxes, mut coarse) = (Vec::new(), Vec::new(), Vec::new());
            let mut count = 0;
            loop {
                let row = rows.next()?;
                if let Some(r) = row {
                    let id: i64 = r.get(0)?;
                    let flux: f64 = r.get(1)?;
                    ids.extend_from_slice(&id.to_le_bytes());
                    fluxes.extend_from_slice(&flux.to_le_bytes());
                    coarse.extend_from_slice(r.get_ref(2)?.as_blob().unwrap_or_default());
                    count += 1;
                }
                if count == BLOCK || (row.is_none() && count > 0) {
                    insert.execute(params![ids, fluxes, coarse])?;
                    (ids, fluxes, coarse) = (Vec::new(), Vec::new(), Vec::new());
                    count = 0;
                }
                if row.is_none() {
                    break;
                }
            }
        }
        self.conn.execute_batch(crate::fence::INDEXES)?;
        self.conn.execute_batch("COMMIT")?;
        self.conn.close().map_err(|(_, e)| Error::from(e))
    }
}

/// What an existing index knows about one file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct KnownFile {
    /// The path as indexed.
    pub path: String,
    /// Its content hash then.
    pub hash: String,
    /// Why it was skipped, for a bad file.
    pub error: Option<String>,
}

/// An index opened read-only.
pub struct Catalogue {
    pub(crate) conn: Connection,
    pub(crate) path: PathBuf,
}

impl Catalogue {
    /// Opens the index at `path` read-only, checking that it is a gonio catalogue made with
    /// this descriptor.
    pub fn open(path: &Path) -> Result<Catalogue, Error> {
        if !path.is_file() {
            return Err(Error::Open {
                path: path.to_path_buf(),
                source: rusqlite::Error::SqliteFailure(
                    rusqlite::ffi::Error::new(rusqlite::ffi::SQLITE_CANTOPEN),
                    Some("no such file".into()),
                ),
            });
        }
        let conn = crate::fence::open_read_only(path).map_err(|source| Error::Open {
            path: path.to_path_buf(),
            source,
        })?;
        // No trigger or view anywhere, `catalogue_meta` as gonio writes it; then its format
        // row (another format has other tables: that is a re-index, not an attack); then the
        // rest of the schema, before any other row is read.
        crate::fence::check_schema(&conn, path, true)?;
        let malformed = |e| crate::fence::malformed(path, "table `catalogue_meta`", e);
        let found: Option<String> = conn
            .query_row(
                "SELECT value FROM catalogue_meta WHERE key = 'descriptor'",
                [],
                |r| r.get(0),
            )
            .optional()
            .map_err(malformed)?;
        match found {
            Some(v) if v == FORMAT_VERSION => {}
            other => {
                return Err(Error::Version {
                    path: path.to_path_buf(),
                    found: other.unwrap_or_default(),
                    expected: FORMAT_VERSION,
                });
            }
        }
        crate::fence::check_schema(&conn, path, false)?;
        // SQLite's own page cache (8 MiB) rather than a memory map: a search streams the blocks
        // once, so memory stays bounded whatever the catalogue's size.
        conn.execute_batch("PRAGMA cache_size = -8192;")
            .map_err(malformed)?;
        Ok(Catalogue {
            conn,
            path: path.to_path_buf(),
        })
    }

    /// The number of luminaire rows (identical files count once).
    pub fn len(&self) -> Result<usize, Error> {
        let n: i64 = self
            .conn
            .query_row("SELECT count(*) FROM luminaires", [], |r| r.get(0))?;
        Ok(n as usize)
    }

    /// Whether the catalogue holds no luminaire.
    pub fn is_empty(&self) -> Result<bool, Error> {
        self.len().map(|n| n == 0)
    }

    /// Every file the index has seen, with its hash (and error, for bad ones).
    pub fn files(&self) -> Result<Vec<KnownFile>, Error> {
        let mut stmt = self
            .conn
            .prepare("SELECT path, hash, error FROM files ORDER BY path")?;
        let rows = stmt.query_map([], |r| {
            Ok(KnownFile {
                path: r.get(0)?,
                hash: r.get(1)?,
                error: r.get(2)?,
            })
        })?;
        rows.collect::<Result<_, _>>().map_err(Error::from)
    }

    /// The stored shape of row `id`.
    pub fn shape(&self, id: i64) -> Result<Shape, Error> {
        crate::fence::check_length(&self.conn, &self.path, "shapes", "descriptor", id)?;
        let (blob, flux): (Vec<u8>, f64) = self.conn.query_row(
            "SELECT s.descriptor, l.shape_flux FROM shapes s JOIN luminaires l ON l.id = s.id \
             WHERE s.id = ?1",
            [id],
            |r| Ok((r.get(0)?, r.get(1)?)),
        )?;
        Shape::from_blob(&blob, flux).ok_or(Error::Damaged {
            path: self.path.clone(),
            id,
        })
    }

    /// The stored coarse summary of row `id`.
    pub fn coarse(&self, id: i64) -> Result<Coarse, Error> {
        crate::fence::check_length(&self.conn, &self.path, "luminaires", "coarse", id)?;
        let blob: Vec<u8> =
            self.conn
                .query_row("SELECT coarse FROM luminaires WHERE id = ?1", [id], |r| {
                    r.get(0)
                })?;
        Coarse::from_blob(&blob).ok_or(Error::Damaged {
            path: self.path.clone(),
            id,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::descriptor::DESCRIPTOR_VERSION;

    #[test]
    fn the_format_names_the_descriptor_it_was_made_with() {
        assert!(FORMAT_VERSION.starts_with(DESCRIPTOR_VERSION));
        assert_ne!(FORMAT_VERSION, DESCRIPTOR_VERSION);
    }
}
