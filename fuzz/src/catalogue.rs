//! The catalogue target's harness: an input becomes a database file, which
//! `Catalogue::open` must refuse or open; one opened is searched and its rows read.
//!
//! SQLite reads files, not bytes, so each input is written to one file per process (in
//! `/dev/shm` where there is one). The first byte picks how the rest becomes the file:
//! - `0`: the rest as it is;
//! - anything else: a valid catalogue of three fixture IES files, edited by the rest taken as
//!   (24-bit offset, xor) quadruples and a final 24-bit length, so the fuzzer starts inside a
//!   real database (schema, b-tree pages, records) rather than having to find SQLite's
//!   header.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use gonio_catalogue::{
    Catalogue, Filters, IndexWriter, Range, SearchOptions, Shape, content_hash, describe,
};

const FILES: [(&str, &[u8]); 3] = [
    (
        "quadrant.ies",
        include_bytes!("../../fixtures/ies/valid/sweep-quadrant.ies"),
    ),
    (
        "bilateral.ies",
        include_bytes!("../../fixtures/ies/valid/sweep-bilateral.ies"),
    ),
    (
        "full.ies",
        include_bytes!("../../fixtures/ies/valid/sweep-full.ies"),
    ),
];

/// The file this process writes each input to.
fn scratch() -> &'static Path {
    static PATH: OnceLock<PathBuf> = OnceLock::new();
    PATH.get_or_init(|| {
        let shm = Path::new("/dev/shm");
        let dir = if shm.is_dir() {
            shm.to_path_buf()
        } else {
            std::env::temp_dir()
        };
        dir.join(format!(
            "gonio-fuzz-catalogue-{}.sqlite",
            std::process::id()
        ))
    })
}

/// The valid catalogue's bytes and the query searched for, made once per process.
fn fixed() -> &'static (Vec<u8>, Shape) {
    static FIXED: OnceLock<(Vec<u8>, Shape)> = OnceLock::new();
    FIXED.get_or_init(|| {
        let path = scratch().with_extension("valid.sqlite");
        let _ = std::fs::remove_file(&path);
        let mut w = IndexWriter::create(&path).expect("an index starts");
        for (name, bytes) in FILES {
            let entries = describe(bytes).expect("the fixtures describe");
            w.add(name, &content_hash(bytes), &entries)
                .expect("a row adds");
        }
        w.add_bad("bad.ies", "0000000000000000", "not a photometric file")
            .expect("a bad file adds");
        w.finish().expect("the index finishes");
        let bytes = std::fs::read(&path).expect("the index reads back");
        let _ = std::fs::remove_file(&path);
        let query = gonio_catalogue::query_shape(FILES[0].1).expect("the query describes");
        (bytes, query)
    })
}

/// The valid catalogue's bytes (seeds, and the base of the edits).
pub fn valid_catalogue() -> &'static [u8] {
    &fixed().0
}

/// The database an input stands for (see the module doc).
pub fn database_of(data: &[u8]) -> Vec<u8> {
    let Some((&mode, rest)) = data.split_first() else {
        return Vec::new();
    };
    if mode == 0 {
        return rest.to_vec();
    }
    let mut out = fixed().0.clone();
    let mut quads = rest.chunks_exact(4);
    for q in &mut quads {
        let at = u32::from_le_bytes([q[0], q[1], q[2], 0]) as usize;
        let n = out.len();
        out[at % n] ^= q[3];
    }
    if let [a, b, c] = quads.remainder() {
        out.truncate(u32::from_le_bytes([*a, *b, *c, 0]) as usize);
    }
    out
}

/// Writes `db` to the scratch file, opens it as a catalogue and, if it opens, reads everything
/// a front end reads: the count, the files, a search with and without a filter, each hit's shape and summary. Errors are
/// fine; a panic, a hang or an allocation without bound is a finding. A search that succeeds
/// returns at most the hits asked for, best first.
pub fn check_catalogue(db: &[u8]) {
    let path = scratch();
    if std::fs::write(path, db).is_err() {
        return;
    }
    let Ok(cat) = Catalogue::open(path) else {
        return;
    };
    let _ = cat.len();
    let _ = cat.files();
    let opts = SearchOptions {
        n: 3,
        mirror: true,
        ..SearchOptions::default()
    };
    let filtered = SearchOptions {
        filters: Filters {
            lumens: Some(Range {
                min: Some(1.0),
                max: None,
            }),
            ..Filters::default()
        },
        ..opts.clone()
    };
    let _ = cat.search(&fixed().1, &filtered);
    if let Ok((hits, stats)) = cat.search(&fixed().1, &opts) {
        assert!(hits.len() <= 3, "{} hits for 3 asked", hits.len());
        assert!(stats.compared <= stats.rows, "{stats:?}");
        assert!(
            hits.windows(2)
                .all(|w| w[0].distance.total_cmp(&w[1].distance).is_le()),
            "hits out of order"
        );
        for h in &hits {
            let _ = cat.shape(h.id);
            let _ = cat.coarse(h.id);
        }
    }
}
