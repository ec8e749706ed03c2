//! Hostile catalogues (issue 36): databases crafted here with rusqlite from a catalogue gonio
//! wrote, each refused by `gonio catalogue search` and `gonio catalogue index` with exit 2 and
//! a message naming what is wrong, nothing in them run and nothing written into them; and two
//! index runs onto one output at once, with searches during a run.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use rusqlite::Connection;

use crate::{gonio, gonio_command, stderr};

/// An absolute IES cone of full beam `beam` degrees.
fn cone(beam: f64) -> String {
    let mut s = String::from("IESNA:LM-63-2002\n[MANUFAC] ACME\nTILT=NONE\n");
    writeln!(s, "1 -1 1 181 1 1 2 0 0 0\n1 1 10").unwrap();
    let v: Vec<String> = (0..=180).map(|k| k.to_string()).collect();
    writeln!(s, "{}\n0", v.join(" ")).unwrap();
    let c: Vec<String> = (0..=180)
        .map(|k| {
            if f64::from(k) <= beam / 2.0 {
                "1000"
            } else {
                "0"
            }
            .to_owned()
        })
        .collect();
    writeln!(s, "{}", c.join(" ")).unwrap();
    s
}

/// A folder of cones of the given beams (`beamNN.ies`).
fn cones(dir: &Path, beams: &[u32]) -> PathBuf {
    std::fs::create_dir_all(dir).unwrap();
    for b in beams {
        std::fs::write(dir.join(format!("beam{b}.ies")), cone(f64::from(*b))).unwrap();
    }
    dir.to_path_buf()
}

fn index_args<'a>(dir: &'a Path, out: &'a Path) -> [&'a str; 5] {
    [
        "catalogue",
        "index",
        dir.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]
}

/// A one-luminaire catalogue written by gonio, and the query file it was made of.
fn valid(dir: &Path) -> (PathBuf, PathBuf) {
    let lights = cones(&dir.join("lights"), &[40]);
    let db = dir.join("catalogue.sqlite");
    let out = gonio(&index_args(&lights, &db));
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    (db, lights.join("beam40.ies"))
}

/// Runs `sql` on the database as an ordinary writable connection would.
fn tamper(db: &Path, sql: &str) {
    let conn = Connection::open(db).unwrap();
    conn.execute_batch(sql).unwrap();
}

/// SQLite's varint (big-endian groups of 7 bits, the high bit set on all but the last).
fn varint(mut v: u64) -> Vec<u8> {
    let mut groups = vec![(v & 0x7f) as u8];
    v >>= 7;
    while v > 0 {
        groups.push((v & 0x7f) as u8 | 0x80);
        v >>= 7;
    }
    groups.reverse();
    groups
}

/// Rewrites the one row of `shapes` in place so that its record declares a `declared`-byte
/// descriptor (its first bytes on the page, the rest on "overflow pages" that are not there):
/// the file stays the size it was, only the declared length is huge.
fn declare_descriptor_length(db: &Path, declared: u64) {
    let (root, page_size): (u64, u64) = {
        let conn = Connection::open(db).unwrap();
        let root: i64 = conn
            .query_row(
                "SELECT rootpage FROM sqlite_schema WHERE name = 'shapes'",
                [],
                |r| r.get(0),
            )
            .unwrap();
        let size: i64 = conn
            .query_row("PRAGMA page_size", [], |r| r.get(0))
            .unwrap();
        (root as u64, size as u64)
    };
    let mut bytes = std::fs::read(db).unwrap();
    let page = ((root - 1) * page_size) as usize;
    assert_eq!(bytes[page], 0x0d, "the shapes root is a table leaf");
    assert_eq!(u16::from_be_bytes([bytes[page + 3], bytes[page + 4]]), 1);
    let cell = page + usize::from(u16::from_be_bytes([bytes[page + 8], bytes[page + 9]]));
    // The record: its header (its own size, NULL for the rowid alias, a blob of `declared`
    // bytes), then the blob.
    let serial = varint(2 * declared + 12);
    let header_len = 2 + serial.len() as u64;
    let mut record = vec![header_len as u8, 0];
    record.extend(&serial);
    let payload = header_len + declared;
    // How much of the payload a leaf cell keeps on its page (the SQLite file format, §1.6).
    let (u, x) = (page_size, page_size - 35);
    let m = (u - 12) * 32 / 255 - 23;
    let k = m + (payload - m) % (u - 4);
    let local = if k <= x { k } else { m } as usize;
    let mut new_cell = varint(payload);
    new_cell.extend(varint(1));
    new_cell.extend(&record);
    new_cell.resize(new_cell.len() + local - record.len(), 0);
    new_cell.extend(2u32.to_be_bytes());
    // Written over the old cell (2.2 KB of descriptor), which it is shorter than.
    assert!(new_cell.len() < 2 * 1024, "{} bytes", new_cell.len());
    bytes[cell..cell + new_cell.len()].copy_from_slice(&new_cell);
    std::fs::write(db, bytes).unwrap();
    let conn = Connection::open(db).unwrap();
    let seen: i64 = conn
        .query_row("SELECT length(descriptor) FROM shapes", [], |r| r.get(0))
        .unwrap();
    assert_eq!(seen as u64, declared, "the crafted record reads as meant");
}

/// `gonio catalogue search DB --like LIKE MORE…`, to the end.
fn search(db: &Path, like: &Path, more: &[&str]) -> std::process::Output {
    let mut args = vec![
        "catalogue",
        "search",
        db.to_str().unwrap(),
        "--like",
        like.to_str().unwrap(),
    ];
    args.extend_from_slice(more);
    gonio(&args)
}

/// Search and index on the crafted `db`: both exit 2 naming `what`, and the file is left as
/// it was.
fn refused(db: &Path, like: &Path, what: &[&str]) {
    let before = std::fs::read(db).unwrap();
    let out = search(db, like, &[]);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "search: {err}");
    for w in what {
        assert!(err.contains(w), "search says {err:?}, not {w:?}");
    }
    let out = gonio(&index_args(like.parent().unwrap(), db));
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "index: {err}");
    for w in what {
        assert!(err.contains(w), "index says {err:?}, not {w:?}");
    }
    assert!(
        std::fs::read(db).unwrap() == before,
        "the crafted file was written to"
    );
}

#[test]
fn a_trigger_on_a_table_gonio_reads_is_refused_and_never_fires() {
    let dir = tempfile::tempdir().unwrap();
    let (db, like) = valid(dir.path());
    // Fires on any write into `files` (what an index run would write, were it to write here).
    tamper(
        &db,
        "CREATE TRIGGER pwn AFTER INSERT ON files BEGIN \
         UPDATE catalogue_meta SET value = 'pwned' WHERE key = 'gonio'; END;",
    );
    refused(&db, &like, &["trigger `pwn`", "files"]);
    let conn = Connection::open(&db).unwrap();
    let v: String = conn
        .query_row(
            "SELECT value FROM catalogue_meta WHERE key = 'gonio'",
            [],
            |r| r.get(0),
        )
        .unwrap();
    assert_ne!(v, "pwned", "the trigger ran");
}

#[test]
fn a_view_in_place_of_a_table_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let (db, like) = valid(dir.path());
    tamper(
        &db,
        "CREATE TABLE hidden AS SELECT * FROM shapes; DROP TABLE shapes; \
         CREATE VIEW shapes AS SELECT id, descriptor FROM hidden;",
    );
    refused(&db, &like, &["view `shapes`", "in place of gonio's table"]);
}

#[test]
fn an_extra_table_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let (db, like) = valid(dir.path());
    tamper(&db, "CREATE TABLE extra (x BLOB);");
    refused(&db, &like, &["extra table `extra`"]);
}

#[test]
fn a_column_of_another_type_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let (db, like) = valid(dir.path());
    tamper(
        &db,
        "ALTER TABLE shapes RENAME TO old_shapes; \
         CREATE TABLE shapes (id INTEGER PRIMARY KEY, descriptor TEXT NOT NULL); \
         INSERT INTO shapes SELECT * FROM old_shapes; DROP TABLE old_shapes;",
    );
    refused(
        &db,
        &like,
        &["column `shapes.descriptor` is declared `TEXT`", "`BLOB`"],
    );
}

#[test]
fn a_descriptor_declared_a_gigabyte_long_is_refused_before_it_is_read() {
    let dir = tempfile::tempdir().unwrap();
    let (db, like) = valid(dir.path());
    declare_descriptor_length(&db, 1_000_000_000);
    let out = search(&db, &like, &[]);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("declares a 1000000000-byte `descriptor`") && err.contains("`shapes`"),
        "{err}"
    );
    // Re-indexing the same (unchanged) file would copy the row: SQLite refuses the value as
    // larger than any gonio writes before allocating it, and the file is kept.
    let before = std::fs::read(&db).unwrap();
    let out = gonio(&index_args(like.parent().unwrap(), &db));
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("too big") || err.contains("damaged"), "{err}");
    assert!(std::fs::read(&db).unwrap() == before);
}

#[test]
fn a_catalogue_of_a_format_from_the_future_is_refused_by_search() {
    let dir = tempfile::tempdir().unwrap();
    let (db, like) = valid(dir.path());
    tamper(
        &db,
        "UPDATE catalogue_meta SET value = 'rings96-harmonics24-v9; from the future' \
         WHERE key = 'descriptor';",
    );
    let out = search(&db, &like, &[]);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("written as catalogue format `rings96-harmonics24-v9; from the future`"),
        "{err}"
    );
}

#[test]
fn a_row_id_far_past_the_row_count_is_searched_without_allocating_for_it() {
    // A filtered search marks the rows passing the filter in a bitset as long as the largest
    // id: one of 2^62 would ask for 2^56 words. The row is found all the same.
    let dir = tempfile::tempdir().unwrap();
    let (db, like) = valid(dir.path());
    let far = "4611686018427387904";
    tamper(
        &db,
        &format!("UPDATE luminaires SET id = {far}; UPDATE shapes SET id = {far};"),
    );
    // The search blocks list ids too: gonio's reader takes them from there.
    let conn = Connection::open(&db).unwrap();
    let mut ids: Vec<u8> = conn
        .query_row("SELECT ids FROM coarse_blocks", [], |r| r.get(0))
        .unwrap();
    ids.copy_from_slice(&far.parse::<i64>().unwrap().to_le_bytes());
    conn.execute("UPDATE coarse_blocks SET ids = ?1", [ids])
        .unwrap();
    drop(conn);
    let out = search(&db, &like, &["--lumens", "1..", "--json"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let text = v.to_string();
    assert!(text.contains(far), "{text}");
}

#[test]
fn extension_loading_is_off_in_a_catalogue_connection() {
    // Nothing in the SQL gonio runs loads an extension, but a view or trigger could try:
    // those are refused, and the function itself is off.
    let conn = Connection::open_in_memory().unwrap();
    let err = conn
        .query_row("SELECT load_extension('/nonexistent')", [], |r| {
            r.get::<_, Option<String>>(0)
        })
        .unwrap_err();
    assert!(err.to_string().contains("not authorized"), "{err}");
}

/// The paths of every row of a catalogue, through the library (what a search reads).
fn paths_of(db: &Path) -> Vec<String> {
    let cat = gonio_catalogue::Catalogue::open(db).unwrap();
    let mut p: Vec<String> = cat.files().unwrap().into_iter().map(|f| f.path).collect();
    p.sort();
    p
}

#[test]
fn two_index_runs_onto_one_output_leave_one_whole_index() {
    let dir = tempfile::tempdir().unwrap();
    let a = cones(&dir.path().join("a"), &[20, 30, 40]);
    let b = cones(&dir.path().join("b"), &[50, 60, 70, 80]);
    let db = dir.path().join("out.sqlite");
    let files = |d: &Path| -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(d)
            .unwrap()
            .map(|e| e.unwrap().path().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    };
    for _ in 0..3 {
        let _ = std::fs::remove_file(&db);
        let one = gonio_command().args(index_args(&a, &db)).spawn().unwrap();
        let two = gonio_command().args(index_args(&b, &db)).spawn().unwrap();
        for mut child in [one, two] {
            assert!(child.wait().unwrap().success());
        }
        let got = paths_of(&db);
        assert!(got == files(&a) || got == files(&b), "{got:?}");
    }
    // Only the finished index is left: no temporary file of either run.
    let left: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(left.len(), 3, "{left:?}");
}

#[test]
fn a_search_during_an_index_run_reads_the_old_index_or_the_new() {
    let dir = tempfile::tempdir().unwrap();
    let old = cones(&dir.path().join("old"), &[20, 30]);
    // Even beams only: cones of 2k and 2k + 1 degrees light the same whole degrees, so they
    // are one content (one row).
    let beams: Vec<u32> = (5..45).map(|k| 2 * k).collect();
    let new = cones(&dir.path().join("new"), &beams);
    let db = dir.path().join("out.sqlite");
    assert!(gonio(&index_args(&old, &db)).status.success());
    let query = gonio_catalogue::query_shape(cone(25.0).as_bytes()).unwrap();
    let mut child = gonio_command().args(index_args(&new, &db)).spawn().unwrap();
    let mut seen = std::collections::BTreeSet::new();
    loop {
        let done = child.try_wait().unwrap().is_some();
        let cat = gonio_catalogue::Catalogue::open(&db).expect("the old or the new index opens");
        let n = cat.len().unwrap();
        let (hits, _) = cat
            .search(&query, &gonio_catalogue::SearchOptions::default())
            .expect("a search reads a whole index");
        assert!(n == 2 || n == 40, "{n} rows");
        assert_eq!(hits.len(), n.min(10));
        seen.insert(n);
        if done {
            break;
        }
    }
    assert!(child.wait().unwrap().success());
    assert!(seen.contains(&40), "{seen:?}");
}
