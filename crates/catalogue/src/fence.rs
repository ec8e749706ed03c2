//! The fence around a catalogue that someone else may have made: an SQLite file is a program
//! as much as data (triggers, views, schema expressions), and a crafted one can make a careless
//! reader run them or allocate without bound.
//!
//! - [`open_read_only`]: `mode=ro` and `immutable=1` (SQLite takes no lock, reads no journal or
//!   WAL and creates no side file: gonio only ever replaces a catalogue by renaming a new one
//!   onto it, so an open file never changes), then [`fence`];
//! - [`fence`]: the defensive flag on, the schema untrusted (`trusted_schema = OFF`), triggers and
//!   views off, no extension loading (rusqlite is built without it, and SQLite's default is
//!   off), and no string or blob over [`MAX_VALUE_BYTES`]: SQLite refuses a larger value
//!   (`SQLITE_TOOBIG`) before allocating it, and one longer than the file is corrupt to it;
//! - [`check_schema`]: before any row is read, every object of the schema compared with what
//!   gonio writes (tables, columns with their types, indexes, the `CREATE` text): a trigger, a
//!   view, an extra table or index, a missing or changed one is refused with its name; the
//!   format row is checked by the caller once `catalogue_meta` is known to be gonio's.

use std::path::Path;

use rusqlite::OptionalExtension as _;
use rusqlite::config::DbConfig;
use rusqlite::limits::Limit;
use rusqlite::{Connection, OpenFlags};

use crate::Error;

/// The longest string or blob a catalogue connection reads or writes: gonio's largest is a
/// search block (256 rows × 384 bytes of coarse summary, 96 KiB).
pub const MAX_VALUE_BYTES: i32 = 1 << 20;

/// The schema objects gonio writes besides the tables: the indexes of [`crate::index`].
pub(crate) const INDEXES: &str = "
CREATE INDEX luminaires_path ON luminaires(path);
CREATE INDEX files_hash ON files(hash);
CREATE INDEX luminaires_lumens ON luminaires(lumens, beam_c0, beam_c90, watts, cct);
CREATE INDEX luminaires_beam ON luminaires(beam_c0, beam_c90, lumens, watts, cct);
CREATE INDEX luminaires_watts ON luminaires(watts, lumens, beam_c0, beam_c90, cct);
CREATE INDEX luminaires_cct ON luminaires(cct, lumens, beam_c0, beam_c90, watts);
";

/// The tables gonio reads, in the order they are checked (`catalogue_meta` first: it says
/// which format the rest is in).
const TABLES: [&str; 5] = [
    "catalogue_meta",
    "files",
    "luminaires",
    "shapes",
    "coarse_blocks",
];

/// Turns off everything in SQLite that a database's own content could make run, and bounds
/// every value's size.
pub(crate) fn fence(conn: &Connection) -> rusqlite::Result<()> {
    conn.set_db_config(DbConfig::SQLITE_DBCONFIG_DEFENSIVE, true)?;
    conn.set_db_config(DbConfig::SQLITE_DBCONFIG_TRUSTED_SCHEMA, false)?;
    conn.set_db_config(DbConfig::SQLITE_DBCONFIG_ENABLE_TRIGGER, false)?;
    conn.set_db_config(DbConfig::SQLITE_DBCONFIG_ENABLE_VIEW, false)?;
    conn.set_db_config(DbConfig::SQLITE_DBCONFIG_WRITABLE_SCHEMA, false)?;
    conn.set_limit(Limit::SQLITE_LIMIT_LENGTH, MAX_VALUE_BYTES)?;
    conn.set_limit(Limit::SQLITE_LIMIT_ATTACHED, 1)?;
    Ok(())
}

/// Opens `path` read-only and immutable, fenced.
pub(crate) fn open_read_only(path: &Path) -> rusqlite::Result<Connection> {
    let uri = format!("file:{}?mode=ro&immutable=1", uri_path(path));
    let conn = Connection::open_with_flags(
        uri,
        OpenFlags::SQLITE_OPEN_READ_ONLY
            | OpenFlags::SQLITE_OPEN_URI
            | OpenFlags::SQLITE_OPEN_NO_MUTEX,
    )?;
    fence(&conn)?;
    Ok(conn)
}

/// One object of a schema: type, name, the table it belongs to, its `CREATE` text.
type Object = (String, String, String, Option<String>);

/// Every object of `conn`'s main schema, by name.
fn objects(conn: &Connection) -> rusqlite::Result<Vec<Object>> {
    let mut stmt =
        conn.prepare("SELECT type, name, tbl_name, sql FROM main.sqlite_schema ORDER BY name")?;
    let rows = stmt.query_map([], |r| Ok((r.get(0)?, r.get(1)?, r.get(2)?, r.get(3)?)))?;
    rows.collect()
}

/// A table's columns: name, declared type, NOT NULL, primary-key position.
fn columns(conn: &Connection, table: &str) -> rusqlite::Result<Vec<(String, String, bool, i64)>> {
    let mut stmt = conn.prepare(
        "SELECT name, type, \"notnull\", pk FROM pragma_table_xinfo(?1, 'main') ORDER BY cid",
    )?;
    let rows = stmt.query_map([table], |r| {
        Ok((r.get(0)?, r.get(1)?, r.get(2)?, r.get(3)?))
    })?;
    rows.collect()
}

/// The schema gonio writes, read from a fresh in-memory database made with it.
fn expected() -> Result<Connection, Error> {
    let conn = Connection::open_in_memory()?;
    conn.execute_batch(SCHEMA)?;
    conn.execute_batch(INDEXES)?;
    Ok(conn)
}

/// What SQLite said while the schema was read: a file that is no database, or one whose schema
/// or pages do not hold together.
pub(crate) fn malformed(path: &Path, what: &str, e: rusqlite::Error) -> Error {
    match e.sqlite_error_code() {
        Some(rusqlite::ErrorCode::NotADatabase) => Error::NotSqlite {
            path: path.to_path_buf(),
        },
        Some(
            rusqlite::ErrorCode::DatabaseCorrupt
            | rusqlite::ErrorCode::TooBig
            | rusqlite::ErrorCode::SchemaChanged
            | rusqlite::ErrorCode::Unknown,
        ) => Error::Malformed {
            path: path.to_path_buf(),
            what: what.to_owned(),
            source: e,
        },
        _ => Error::Open {
            path: path.to_path_buf(),
            source: e,
        },
    }
}

/// The first difference of `conn`'s schema from gonio's, in words, or `None`. `meta_only`
/// compares only what decides the format (no trigger, no view, `catalogue_meta` as gonio
/// writes it), so that a catalogue of another format is told apart from a hostile file.
pub(crate) fn check_schema(conn: &Connection, path: &Path, meta_only: bool) -> Result<(), Error> {
    let refuse = |what: String| Error::Refused {
        path: path.to_path_buf(),
        what,
    };
    let found = objects(conn).map_err(|e| malformed(path, "its schema", e))?;
    let want_conn = expected()?;
    let want = objects(&want_conn)?;
    // Anything that could run is refused first, whatever else is there.
    for (kind, name, table, _) in &found {
        match kind.as_str() {
            "trigger" => {
                return Err(refuse(format!(
                    "it holds a trigger `{name}` on table `{table}`, which gonio never writes"
                )));
            }
            "view" => {
                let instead = if TABLES.contains(&name.as_str()) {
                    " in place of gonio's table"
                } else {
                    ""
                };
                return Err(refuse(format!(
                    "it holds a view `{name}`{instead}, which gonio never writes"
                )));
            }
            _ => {}
        }
    }
    if !found
        .iter()
        .any(|o| o.0 == "table" && o.1 == "catalogue_meta")
    {
        return Err(Error::NotACatalogue {
            path: path.to_path_buf(),
        });
    }
    let tables: &[&str] = if meta_only { &TABLES[..1] } else { &TABLES };
    for table in tables {
        let Some(f) = found.iter().find(|o| o.0 == "table" && o.1 == *table) else {
            return Err(refuse(format!("it has no table `{table}`")));
        };
        let have = columns(conn, table).map_err(|e| malformed(path, "its schema", e))?;
        let should = columns(&want_conn, table)?;
        for (k, col) in should.iter().enumerate() {
            match have.iter().find(|c| c.0 == col.0) {
                None => {
                    return Err(refuse(format!("table `{table}` has no column `{}`", col.0)));
                }
                Some(c) if c.1 != col.1 => {
                    return Err(refuse(format!(
                        "column `{table}.{}` is declared `{}`; gonio writes `{}`",
                        col.0, c.1, col.1
                    )));
                }
                Some(c) if c != col || have.get(k) != Some(col) => {
                    return Err(refuse(format!(
                        "column `{table}.{}` is not declared as gonio declares it",
                        col.0
                    )));
                }
                Some(_) => {}
            }
        }
        if let Some(extra) = have.iter().find(|c| !should.iter().any(|s| s.0 == c.0)) {
            return Err(refuse(format!(
                "table `{table}` has a column `{}` gonio never writes",
                extra.0
            )));
        }
        let w = want.iter().find(|o| o.0 == "table" && o.1 == *table);
        if w.map(|o| &o.3) != Some(&f.3) {
            return Err(refuse(format!(
                "table `{table}` is not declared as gonio declares it (constraints or defaults differ)"
            )));
        }
    }
    if meta_only {
        return Ok(());
    }
    for o in &found {
        if !want.contains(o) {
            let what = match want.iter().find(|w| w.1 == o.1) {
                Some(_) => format!("{} `{}` is not declared as gonio declares it", o.0, o.1),
                None => format!(
                    "it holds an extra {} `{}`, which gonio never writes",
                    o.0, o.1
                ),
            };
            return Err(refuse(what));
        }
    }
    if let Some(missing) = want.iter().find(|w| !found.contains(w)) {
        return Err(refuse(format!("it has no {} `{}`", missing.0, missing.1)));
    }
    Ok(())
}

pub(crate) const SCHEMA: &str = "
CREATE TABLE catalogue_meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE files (path TEXT PRIMARY KEY, hash TEXT NOT NULL, error TEXT);
CREATE TABLE luminaires (
    id INTEGER PRIMARY KEY,
    path TEXT NOT NULL,
    lamp_set INTEGER,
    hash TEXT NOT NULL,
    format TEXT NOT NULL,
    manufacturer TEXT,
    luminaire TEXT,
    number TEXT,
    lumens REAL NOT NULL,
    max_candela REAL NOT NULL,
    beam_c0 REAL NOT NULL,
    beam_c90 REAL NOT NULL,
    field_c0 REAL NOT NULL,
    field_c90 REAL NOT NULL,
    downward REAL,
    watts REAL,
    efficacy REAL,
    cct REAL,
    symmetry TEXT NOT NULL,
    shape_flux REAL NOT NULL,
    coarse BLOB NOT NULL
);
CREATE TABLE shapes (id INTEGER PRIMARY KEY, descriptor BLOB NOT NULL);
CREATE TABLE coarse_blocks (
    block INTEGER PRIMARY KEY,
    ids BLOB NOT NULL,
    fluxes BLOB NOT NULL,
    coarse BLOB NOT NULL
);
";

/// A path as the body of a `file:` URI (`?` and `#` escaped, so any file name works).
pub(crate) fn uri_path(path: &Path) -> String {
    let s = path.to_string_lossy();
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '?' => out.push_str("%3f"),
            '#' => out.push_str("%23"),
            '%' => out.push_str("%25"),
            c => out.push(c),
        }
    }
    out
}

/// Checks the declared length of `column` in row `id` of `table` (without reading the value)
/// against what gonio writes there.
pub(crate) fn check_length(
    conn: &rusqlite::Connection,
    path: &std::path::Path,
    table: &'static str,
    column: &'static str,
    id: i64,
) -> Result<(), Error> {
    let expected = match column {
        "descriptor" => 2 * crate::descriptor::coefficient_count(),
        _ => 8 * crate::descriptor::RINGS,
    };
    let bytes: Option<i64> = conn
        .prepare_cached(&format!(
            "SELECT length({column}) FROM {table} WHERE id = ?1"
        ))?
        .query_row([id], |r| r.get(0))
        .optional()?;
    match bytes {
        Some(b) if b != expected as i64 => Err(Error::BadLength {
            path: path.to_path_buf(),
            table,
            column,
            id,
            bytes: b,
            expected: format!("{expected} bytes"),
        }),
        _ => Ok(()),
    }
}
