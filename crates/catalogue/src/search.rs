//! Search: the rows that pass the filters (SQL `WHERE`), ranked by distance to a query shape.
//!
//! The filters run first, in SQL. Rows are then streamed, never loaded at once (the summaries
//! come packed in blocks, see [`crate::index`]): each row's
//! [`Coarse`](crate::descriptor::Coarse) summary gives a lower and an upper bound of its
//! distance under every rotation (and reflection); a max-heap keeps the n smallest upper bounds,
//! and only rows whose lower bound is below the n-th upper bound stay candidates (the list is
//! pruned as it grows). The candidates are then compared exactly, in
//! order of their lower bound, each full descriptor read by its id, until the next lower bound
//! exceeds the n-th exact distance: no row that could be in the list is skipped.

use std::collections::BinaryHeap;
use std::str::FromStr;

use rusqlite::params_from_iter;

use crate::Error;
use crate::descriptor::{self, Match, Shape};
use crate::index::Catalogue;

/// A closed range of values, either end open: `800..1500`, `..40`, `30..`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Range {
    /// The smallest value accepted.
    pub min: Option<f64>,
    /// The largest value accepted.
    pub max: Option<f64>,
}

impl FromStr for Range {
    type Err = Error;

    fn from_str(text: &str) -> Result<Range, Error> {
        let bad = || Error::Range {
            text: text.to_owned(),
        };
        let (lo, hi) = text.split_once("..").ok_or_else(bad)?;
        let end = |s: &str| -> Result<Option<f64>, Error> {
            let s = s.trim();
            if s.is_empty() {
                return Ok(None);
            }
            match s.parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(Some(v)),
                _ => Err(bad()),
            }
        };
        let r = Range {
            min: end(lo)?,
            max: end(hi.strip_prefix('=').unwrap_or(hi))?,
        };
        match (r.min, r.max) {
            (None, None) => Err(bad()),
            (Some(a), Some(b)) if a > b => Err(bad()),
            _ => Ok(r),
        }
    }
}

/// What a hit must state to be considered; each is a SQL condition on its columns. A row that
/// does not state a filtered figure (no watts, say) is left out.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Filters {
    /// Total lumens.
    pub lumens: Option<Range>,
    /// Beam angle, degrees: both planes (C0–C180 and C90–C270) must lie in the range.
    pub beam: Option<Range>,
    /// Input watts.
    pub watts: Option<Range>,
    /// Correlated colour temperature, kelvin.
    pub cct: Option<Range>,
}

impl Filters {
    /// The `WHERE` clause (empty without filters) and its parameters.
    fn sql(&self) -> (String, Vec<f64>) {
        let mut terms = Vec::new();
        let mut values = Vec::new();
        let mut add = |range: &Option<Range>, columns: &[&str]| {
            let Some(r) = range else { return };
            for c in columns {
                if let Some(v) = r.min {
                    terms.push(format!("{c} >= ?"));
                    values.push(v);
                }
                if let Some(v) = r.max {
                    terms.push(format!("{c} <= ?"));
                    values.push(v);
                }
            }
        };
        add(&self.lumens, &["lumens"]);
        add(&self.beam, &["beam_c0", "beam_c90"]);
        add(&self.watts, &["watts"]);
        add(&self.cct, &["cct"]);
        if terms.is_empty() {
            (String::new(), values)
        } else {
            (format!(" WHERE {}", terms.join(" AND ")), values)
        }
    }
}

/// How to search.
#[derive(Clone, Debug, PartialEq)]
pub struct SearchOptions {
    /// How many hits to return.
    pub n: usize,
    /// Whether a hit may match mirrored (φ → −φ).
    pub mirror: bool,
    /// Which rows to consider.
    pub filters: Filters,
}

impl Default for SearchOptions {
    fn default() -> Self {
        SearchOptions {
            n: 10,
            mirror: false,
            filters: Filters::default(),
        }
    }
}

/// One hit, best first.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Hit {
    /// Its row in `luminaires`.
    pub id: i64,
    /// The file, as indexed: the first of `paths`.
    pub path: String,
    /// Every file of this content, sorted: identical files (copies in several folders) are one
    /// hit.
    pub paths: Vec<String>,
    /// EULUMDAT lamp set (1-based).
    pub lamp_set: Option<i64>,
    /// `IES`, `EULUMDAT` or `LDT`.
    pub format: String,
    /// Manufacturer.
    pub manufacturer: Option<String>,
    /// Luminaire name.
    pub luminaire: Option<String>,
    /// Catalogue number.
    pub number: Option<String>,
    /// Distance of the unit-flux intensities, cd/lm, at the best rotation.
    pub distance: f64,
    /// The normalised correlation at the best rotation, in percent.
    pub similarity_percent: f64,
    /// Rotation about the main axis to apply to the hit (degrees, 0–360), `None` when the shapes
    /// have no azimuthal structure to align.
    pub rotation_deg: Option<f64>,
    /// Whether the hit matched mirrored (only with `mirror`).
    pub mirrored: bool,
    /// Candela multiplier that makes the hit match the query.
    pub scale: f64,
    /// The hit's total lumens.
    pub lumens: f64,
    /// The hit's lumens after scaling: what it would have to be dimmed or boosted to.
    pub scaled_lumens: f64,
    /// Beam angle in the C0–C180 and C90–C270 planes, degrees.
    pub beam_deg: [f64; 2],
    /// Input watts, when stated.
    pub watts: Option<f64>,
    /// CCT, when stated.
    pub cct_k: Option<f64>,
}

impl Hit {
    /// What the file says of the luminaire on one line: manufacturer, name and number as stated,
    /// joined by " · ", each field's own lines (an IES keyword's `[MORE]` continuations) by a
    /// space; empty when the file states none.
    pub fn description(&self) -> String {
        [&self.manufacturer, &self.luminaire, &self.number]
            .into_iter()
            .flatten()
            .map(|field| {
                field
                    .split(|c: char| c.is_control())
                    .map(str::trim)
                    .filter(|part| !part.is_empty())
                    .collect::<Vec<_>>()
                    .join(" ")
            })
            .filter(|field| !field.is_empty())
            .collect::<Vec<_>>()
            .join(" · ")
    }
}

/// What a search did, for benches and `--json`.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct SearchStats {
    /// Rows that passed the filters (all streamed).
    pub rows: usize,
    /// Rows compared exactly (full descriptor read).
    pub compared: usize,
    /// The most candidates held at once.
    pub peak_candidates: usize,
}

impl Catalogue {
    /// The `opts.n` rows nearest to `query` among those passing the filters, best first.
    pub fn search(
        &self,
        query: &Shape,
        opts: &SearchOptions,
    ) -> Result<(Vec<Hit>, SearchStats), Error> {
        let mut stats = SearchStats::default();
        let n = opts.n.max(1);
        let qc = query.coarse().0;
        let Partial {
            rows,
            peak,
            mut candidates,
        } = scan(&self.conn, &self.path, &qc, n, &opts.filters)?;
        stats.rows = rows;
        stats.peak_candidates = peak;
        candidates.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let mut fetch = self
            .conn
            .prepare_cached("SELECT descriptor FROM shapes WHERE id = ?1")?;
        let mut best: Vec<(Match, i64)> = Vec::with_capacity(n + 1);
        let mut coefficients = Vec::new();
        for &(lo, id, flux) in &candidates {
            if best.len() >= n {
                let worst = best[n - 1].0.distance;
                if lo > worst * worst * (1.0 + 1e-9) + 1e-15 {
                    break;
                }
            }
            crate::fence::check_length(&self.conn, &self.path, "shapes", "descriptor", id)?;
            let blob: Vec<u8> = fetch.query_row([id], |r| r.get(0))?;
            descriptor::decode_into(&blob, &mut coefficients).ok_or(Error::Damaged {
                path: self.path.clone(),
                id,
            })?;
            stats.compared += 1;
            let m = descriptor::compare(
                &query.coefficients,
                query.flux,
                &coefficients,
                flux,
                opts.mirror,
            );
            let at = best
                .iter()
                .position(|(b, bid)| (m.distance, id) < (b.distance, *bid))
                .unwrap_or(best.len());
            if at < n {
                best.insert(at, (m, id));
                best.truncate(n);
            }
        }
        let mut meta = self.conn.prepare_cached(
            "SELECT path, lamp_set, format, manufacturer, luminaire, number, lumens, beam_c0, \
             beam_c90, watts, cct, hash FROM luminaires WHERE id = ?1",
        )?;
        let mut copies = self.conn.prepare_cached(
            "SELECT path FROM files WHERE hash = ?1 AND error IS NULL ORDER BY path",
        )?;
        let mut hits = Vec::with_capacity(best.len());
        for (m, id) in best {
            let (stored, hash): (String, String) =
                meta.query_row([id], |r| Ok((r.get(0)?, r.get(11)?)))?;
            let mut paths = copies
                .query_map([hash], |r| r.get::<_, String>(0))?
                .collect::<Result<Vec<_>, _>>()?;
            if paths.is_empty() {
                paths.push(stored);
            }
            let hit = meta.query_row([id], |r| {
                let lumens: f64 = r.get(6)?;
                Ok(Hit {
                    id,
                    path: paths[0].clone(),
                    paths: paths.clone(),
                    lamp_set: r.get(1)?,
                    format: r.get(2)?,
                    manufacturer: r.get(3)?,
                    luminaire: r.get(4)?,
                    number: r.get(5)?,
                    distance: m.distance,
                    similarity_percent: 100.0 * m.similarity,
                    rotation_deg: m.rotation.map(f64::to_degrees),
                    mirrored: m.mirrored,
                    scale: m.scale,
                    lumens,
                    scaled_lumens: lumens * m.scale,
                    beam_deg: [r.get(7)?, r.get(8)?],
                    watts: r.get(9)?,
                    cct_k: r.get(10)?,
                })
            })?;
            hits.push(hit);
        }
        Ok((hits, stats))
    }
}

/// The ids passing a search's filters.
enum Allowed {
    /// Bit `id` set, for ids up to a few times the row count.
    Bits(Vec<u64>),
    /// Sorted, for ids far past it.
    Sorted(Vec<i64>),
}

/// What the stream of a search kept.
struct Partial {
    rows: usize,
    peak: usize,
    /// (squared lower bound, id, shape flux) of the rows that may make the list.
    candidates: Vec<(f64, i64, f64)>,
}

/// Streams the rows that pass `filters`, keeping those whose lower bound is below the n-th
/// smallest upper bound (see the module doc).
///
/// The filters run first, in SQL (`SELECT id FROM luminaires WHERE …`, through the indexes on
/// the filtered columns), into a bitset of ids; then the `coarse_blocks` table is streamed, a
/// block of [`crate::index::BLOCK`] rows' summaries per SQLite row, so the per-row cost of
/// SQLite is paid once a block rather than once a luminaire.
fn scan(
    conn: &rusqlite::Connection,
    path: &std::path::Path,
    qc: &[f32],
    n: usize,
    filters: &Filters,
) -> Result<Partial, Error> {
    let (clause, values) = filters.sql();
    let allowed: Option<Allowed> = if clause.is_empty() {
        None
    } else {
        let max_id: i64 =
            conn.query_row("SELECT coalesce(max(id), 0) FROM luminaires", [], |r| {
                r.get(0)
            })?;
        let count: i64 = conn.query_row("SELECT count(*) FROM luminaires", [], |r| r.get(0))?;
        let mut stmt = conn.prepare(&format!("SELECT id FROM luminaires{clause}"))?;
        let mut rows = stmt.query(params_from_iter(values.iter()))?;
        // Ids are numbered from 1 as rows are added, so the largest is near the row count and a
        // bitset over them is small; ids far past the count (many files dropped since, or a
        // crafted id of 2^62) are kept as a sorted list instead, as long as the rows.
        if max_id <= 4 * count + 4096 {
            let mut bits = vec![0u64; max_id.max(0) as usize / 64 + 1];
            while let Some(r) = rows.next()? {
                let id: i64 = r.get(0)?;
                if (0..=max_id).contains(&id) {
                    bits[id as usize / 64] |= 1 << (id % 64);
                }
            }
            Some(Allowed::Bits(bits))
        } else {
            let mut ids = Vec::new();
            while let Some(r) = rows.next()? {
                ids.push(r.get::<_, i64>(0)?);
            }
            ids.sort_unstable();
            Some(Allowed::Sorted(ids))
        }
    };
    let passes = |id: i64| match &allowed {
        None => true,
        Some(Allowed::Bits(bits)) => {
            id >= 0
                && bits
                    .get(id as usize / 64)
                    .is_some_and(|w| w >> (id % 64) & 1 == 1)
        }
        Some(Allowed::Sorted(ids)) => ids.binary_search(&id).is_ok(),
    };
    let stride = 4 * qc.len();
    check_blocks(conn, path, stride)?;
    let mut stmt =
        conn.prepare_cached("SELECT block, ids, fluxes, coarse FROM coarse_blocks ORDER BY block")?;
    let mut rows = stmt.query([])?;
    // n smallest squared upper bounds; non-negative f64 order as their bits do.
    let mut upper: BinaryHeap<u64> = BinaryHeap::with_capacity(n + 1);
    let mut out = Partial {
        rows: 0,
        peak: 0,
        candidates: Vec::new(),
    };
    let mut prune_at = 4096;
    while let Some(row) = rows.next()? {
        let block: i64 = row.get(0)?;
        let ids = row.get_ref(1)?.as_blob().unwrap_or_default();
        let fluxes = row.get_ref(2)?.as_blob().unwrap_or_default();
        let coarse = row.get_ref(3)?.as_blob().unwrap_or_default();
        let k = ids.len() / 8;
        if ids.len() != 8 * k || fluxes.len() != 8 * k || coarse.len() != stride * k {
            return Err(Error::Damaged {
                path: path.to_path_buf(),
                id: block,
            });
        }
        for j in 0..k {
            let id = i64::from_le_bytes(ids[8 * j..8 * j + 8].try_into().unwrap_or_default());
            if !passes(id) {
                continue;
            }
            out.rows += 1;
            let flux = f64::from_le_bytes(fluxes[8 * j..8 * j + 8].try_into().unwrap_or_default());
            let (lo, hi) = bounds2(qc, &coarse[stride * j..stride * (j + 1)]);
            if upper.len() < n {
                upper.push(hi.to_bits());
            } else if hi.to_bits() < *upper.peek().unwrap_or(&u64::MAX) {
                upper.pop();
                upper.push(hi.to_bits());
            }
            let threshold = if upper.len() < n {
                f64::INFINITY
            } else {
                f64::from_bits(*upper.peek().unwrap_or(&u64::MAX))
            };
            if lo <= threshold {
                out.candidates.push((lo, id, flux));
                if out.candidates.len() >= prune_at {
                    out.candidates.retain(|c| c.0 <= threshold);
                    prune_at = (2 * out.candidates.len()).max(4096);
                }
                out.peak = out.peak.max(out.candidates.len());
            }
        }
    }
    if upper.len() >= n {
        let threshold = f64::from_bits(*upper.peek().unwrap_or(&u64::MAX));
        out.candidates.retain(|c| c.0 <= threshold);
    }
    Ok(out)
}

/// Checks the declared lengths of every search block before one is read: at most
/// [`crate::index::BLOCK`] rows each, and the three blobs of one block agreeing. `length()` of
/// a blob reads only its row's header, not its pages.
fn check_blocks(
    conn: &rusqlite::Connection,
    path: &std::path::Path,
    stride: usize,
) -> Result<(), Error> {
    let mut stmt = conn.prepare_cached(
        "SELECT block, length(ids), length(fluxes), length(coarse) FROM coarse_blocks",
    )?;
    let mut rows = stmt.query([])?;
    while let Some(r) = rows.next()? {
        let block: i64 = r.get(0)?;
        let lens: [Option<i64>; 3] = [r.get(1)?, r.get(2)?, r.get(3)?];
        let k = lens[0].unwrap_or(-1) / 8;
        let limit = crate::index::BLOCK as i64;
        let want = [8 * k, 8 * k, stride as i64 * k];
        for (j, (have, want)) in lens.iter().zip(want).enumerate() {
            let have = have.unwrap_or(-1);
            if !(0..=limit).contains(&k) || have != want {
                let column = ["ids", "fluxes", "coarse"][j];
                let per_row = [8, 8, stride][j];
                return Err(Error::BadLength {
                    path: path.to_path_buf(),
                    table: "coarse_blocks",
                    column,
                    id: block,
                    bytes: have,
                    expected: format!("{per_row} bytes for each of its rows, at most {limit}"),
                });
            }
        }
    }
    Ok(())
}

/// Squared lower and upper distance bounds between the query's coarse summary and a stored one
/// (little-endian f32 pairs), read straight from the row's bytes.
fn bounds2(q: &[f32], blob: &[u8]) -> (f64, f64) {
    let (mut lo, mut hi) = (0.0f32, 0.0f32);
    for (qa, b) in q.chunks_exact(2).zip(blob.chunks_exact(8)) {
        let mean = f32::from_le_bytes([b[0], b[1], b[2], b[3]]);
        let rest = f32::from_le_bytes([b[4], b[5], b[6], b[7]]);
        let d = qa[0] - mean;
        let (dl, dh) = (qa[1] - rest, qa[1] + rest);
        lo += d * d + dl * dl;
        hi += d * d + dh * dh;
    }
    // f32 sums of 48 terms: widen a little so rounding never prunes a row it should keep.
    (f64::from(lo) * (1.0 - 1e-5), f64::from(hi) * (1.0 + 1e-5))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_description_joins_the_fields_and_their_continuation_lines() {
        let hit = Hit {
            id: 1,
            path: "a.ies".into(),
            paths: vec!["a.ies".into()],
            lamp_set: None,
            format: "IES".into(),
            // BEGA's `[MANUFAC] BEGA` + `[MORE] Copyright LUMCat V`, as the reader joins them.
            manufacturer: Some("BEGA\nCopyright LUMCat V ".into()),
            luminaire: Some("50975.6K3 (Preliminary)".into()),
            number: Some("  \r\n".into()),
            distance: 0.0,
            similarity_percent: 100.0,
            rotation_deg: None,
            mirrored: false,
            scale: 1.0,
            lumens: 321.0,
            scaled_lumens: 321.0,
            beam_deg: [40.0, 40.0],
            watts: None,
            cct_k: None,
        };
        assert_eq!(
            hit.description(),
            "BEGA Copyright LUMCat V · 50975.6K3 (Preliminary)"
        );
        let none = Hit {
            manufacturer: None,
            luminaire: None,
            number: None,
            ..hit
        };
        assert_eq!(none.description(), "");
    }

    #[test]
    fn ranges_parse_with_either_end_open() {
        let r: Range = "800..1500".parse().unwrap();
        assert_eq!((r.min, r.max), (Some(800.0), Some(1500.0)));
        let r: Range = "..40".parse().unwrap();
        assert_eq!((r.min, r.max), (None, Some(40.0)));
        let r: Range = "30..".parse().unwrap();
        assert_eq!((r.min, r.max), (Some(30.0), None));
        for bad in ["..", "40", "a..b", "50..10", "1..inf"] {
            assert!(bad.parse::<Range>().is_err(), "{bad}");
        }
    }

    #[test]
    fn filters_become_a_where_clause_with_parameters() {
        let f = Filters {
            lumens: Some("800..1500".parse().unwrap()),
            beam: Some("..40".parse().unwrap()),
            ..Filters::default()
        };
        let (sql, values) = f.sql();
        assert_eq!(
            sql,
            " WHERE lumens >= ? AND lumens <= ? AND beam_c0 <= ? AND beam_c90 <= ?"
        );
        assert_eq!(values, [800.0, 1500.0, 40.0, 40.0]);
        assert_eq!(Filters::default().sql().0, "");
    }
}
