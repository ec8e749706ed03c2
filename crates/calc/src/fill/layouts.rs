//! The field layouts `--fill` chooses from, and the search through them.
//!
//! For each number of columns c the row count that makes the cells most nearly square,
//! r = round(c · depth / width) (at least 1), and the same for each row count; of layouts with
//! the same count the squarest. Sorted by count, they are the candidates. The search evaluates
//! the candidate at the lumen-method estimate, walks down while layouts pass (or gallops up,
//! doubling its step, until one does, then bisects), and finally makes sure the layout found
//! cannot lose a row or a column and still pass (moving to the one that can): so the answer
//! passes, and one row fewer and one column fewer both fail.

use std::collections::HashMap;

/// A field's counts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Layout {
    /// Along z.
    pub rows: usize,
    /// Along x.
    pub columns: usize,
}

impl Layout {
    /// How many luminaires.
    pub fn count(&self) -> usize {
        self.rows * self.columns
    }

    /// |ln(cell width / cell depth)|: 0 for square cells.
    fn skew(&self, width: f64, depth: f64) -> f64 {
        ((width / self.columns as f64) / (depth / self.rows as f64))
            .ln()
            .abs()
    }
}

/// The candidates for a field `width` (x) × `depth` (z) metres, up to `max` luminaires, by
/// count.
pub fn candidates(width: f64, depth: f64, max: usize) -> Vec<Layout> {
    let mut by_count: HashMap<usize, Layout> = HashMap::new();
    let mut keep = |l: Layout| {
        if l.count() > max {
            return false;
        }
        let e = by_count.entry(l.count()).or_insert(l);
        if l.skew(width, depth) < e.skew(width, depth) {
            *e = l;
        }
        true
    };
    let rounded = |x: f64| (x.round() as usize).max(1);
    for columns in 1..=max {
        let rows = rounded(columns as f64 * depth / width);
        if !keep(Layout { rows, columns }) {
            break;
        }
    }
    for rows in 1..=max {
        let columns = rounded(rows as f64 * width / depth);
        if !keep(Layout { rows, columns }) {
            break;
        }
    }
    let mut out: Vec<Layout> = by_count.into_values().collect();
    out.sort_by_key(Layout::count);
    out
}

/// Finds the fewest-luminaire passing layout among `candidates` (sorted by count, not empty),
/// starting at the first with at least `start` luminaires; `passes` evaluates a layout (each is
/// evaluated at most once). `None` when not even the last candidate passes.
pub fn search<E>(
    candidates: &[Layout],
    start: usize,
    max: usize,
    passes: &mut dyn FnMut(Layout) -> Result<bool, E>,
) -> Result<Option<Layout>, E> {
    let mut seen: HashMap<Layout, bool> = HashMap::new();
    let mut eval = |l: Layout| -> Result<bool, E> {
        if let Some(&p) = seen.get(&l) {
            return Ok(p);
        }
        let p = passes(l)?;
        seen.insert(l, p);
        Ok(p)
    };
    let Some(last) = candidates.len().checked_sub(1) else {
        return Ok(None);
    };
    let mut i = candidates
        .iter()
        .position(|l| l.count() >= start)
        .unwrap_or(last);
    let mut found = if eval(candidates[i])? {
        // Down while the smaller ones pass.
        while i > 0 && eval(candidates[i - 1])? {
            i -= 1;
        }
        candidates[i]
    } else {
        // Up, doubling the step, to the first that passes; then bisect (fail, pass].
        let (mut low, mut step) = (i, 1);
        let high = loop {
            if low == last {
                return Ok(None);
            }
            let next = (low + step).min(last);
            if eval(candidates[next])? {
                break next;
            }
            low = next;
            step *= 2;
        };
        let mut high = high;
        while high - low > 1 {
            let mid = (low + high) / 2;
            if eval(candidates[mid])? {
                high = mid;
            } else {
                low = mid;
            }
        }
        candidates[high]
    };
    // One row fewer or one column fewer must fail; where one passes, take it (the squarer of
    // the two when both do) and look again.
    loop {
        let fewer = [
            Layout {
                rows: found.rows.saturating_sub(1),
                columns: found.columns,
            },
            Layout {
                rows: found.rows,
                columns: found.columns.saturating_sub(1),
            },
        ];
        let mut next = None;
        for l in fewer {
            if l.count() == 0 || l.count() > max {
                continue;
            }
            if eval(l)? && next.is_none_or(|n: Layout| l.count() < n.count()) {
                next = Some(l);
            }
        }
        match next {
            Some(l) => found = l,
            None => return Ok(Some(found)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn candidates_of_a_6_by_4_room_are_square_cells_by_count() {
        let c = candidates(6.0, 4.0, 100);
        let counts: Vec<usize> = c.iter().map(Layout::count).collect();
        assert!(counts.windows(2).all(|w| w[0] < w[1]), "{counts:?}");
        // By hand: 3 columns → rows round(2) = 2; 6 columns → 4 rows.
        assert!(c.contains(&Layout {
            rows: 2,
            columns: 3
        }));
        assert!(c.contains(&Layout {
            rows: 4,
            columns: 6
        }));
        assert!(c.iter().all(|l| l.count() <= 100));
    }

    /// Passing is "at least `n` luminaires and at least `r` rows": the search finds the fewest,
    /// from above and from below the start, and one row or column fewer fails.
    #[test]
    fn the_search_finds_the_fewest_that_pass_from_either_side() {
        let c = candidates(6.0, 4.0, 400);
        for start in [1, 10, 30, 200] {
            let mut tried = 0;
            let found = search::<()>(&c, start, 400, &mut |l| {
                tried += 1;
                Ok(l.count() >= 24 && l.rows >= 3)
            })
            .unwrap()
            .unwrap();
            assert!(found.count() >= 24 && found.rows >= 3, "{found:?}");
            let fewer_row = Layout {
                rows: found.rows - 1,
                ..found
            };
            let fewer_column = Layout {
                columns: found.columns - 1,
                ..found
            };
            assert!(!(fewer_row.count() >= 24 && fewer_row.rows >= 3));
            assert!(!(fewer_column.count() >= 24 && fewer_column.rows >= 3));
            assert!(tried < 20, "{tried} evaluations from {start}");
        }
    }

    #[test]
    fn nothing_passing_is_none() {
        let c = candidates(6.0, 4.0, 50);
        assert_eq!(search::<()>(&c, 5, 50, &mut |_| Ok(false)), Ok(None));
    }
}
