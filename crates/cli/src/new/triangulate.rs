//! Plan geometry of a room's floor: a simple polygon in the (x, z) plane, checked, put in one
//! winding and cut into triangles by ear clipping, and the rectangles inside it that keep a
//! border from every wall (for the work-plane grids, which are rectangles).
//!
//! Points are `[x, z]`. "Counter-clockwise" here means a positive shoelace area in those
//! coordinates, `½ Σ (xᵢ zᵢ₊₁ − xᵢ₊₁ zᵢ)`; seen from above (+y) on a plan drawn with +x right
//! and −z up (north), that polygon runs clockwise.

/// A point of the plan, `[x, z]`, metres.
pub type Point = [f64; 2];

/// Why a floor polygon cannot be a room.
#[derive(Debug, Clone, PartialEq)]
pub enum PolygonError {
    /// Fewer than three distinct corners.
    TooFew(usize),
    /// Two edges that are not neighbours cross or touch (1-based edge numbers: edge k runs from
    /// point k to point k + 1).
    Crosses(usize, usize),
    /// Two corners in a row at the same place (1-based point numbers).
    Repeated(usize),
    /// All corners on one line.
    NoArea,
}

impl std::fmt::Display for PolygonError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            PolygonError::TooFew(n) => {
                write!(f, "{n} distinct points; a floor needs at least 3")
            }
            PolygonError::Crosses(a, b) => write!(
                f,
                "the polygon crosses itself: edge {a} (point {a} to the next) meets edge {b}; \
                 a floor is a simple polygon, its points in order round its outline"
            ),
            PolygonError::Repeated(k) => {
                write!(f, "points {k} and {} are the same point", k + 1)
            }
            PolygonError::NoArea => write!(f, "all points lie on one line: the floor has no area"),
        }
    }
}

/// Twice the signed area of the polygon (positive counter-clockwise, see the module doc).
pub fn doubled_area(p: &[Point]) -> f64 {
    (0..p.len())
        .map(|i| {
            let (a, b) = (p[i], p[(i + 1) % p.len()]);
            a[0] * b[1] - b[0] * a[1]
        })
        .sum()
}

/// (b − a) × (c − a): positive when a, b, c turn counter-clockwise.
fn cross(a: Point, b: Point, c: Point) -> f64 {
    (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
}

/// The tolerance of "on one line" for points of a polygon whose extent is `scale` metres:
/// a micrometre off the line counts as on it.
fn tolerance(scale: f64) -> f64 {
    1e-6 * scale.max(1e-3)
}

/// The polygon's largest coordinate extent, metres.
fn extent(p: &[Point]) -> f64 {
    let (lo, hi) = bounds(p);
    (hi[0] - lo[0]).max(hi[1] - lo[1])
}

/// The smallest and largest x and z.
pub fn bounds(p: &[Point]) -> (Point, Point) {
    p.iter().fold(
        ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]),
        |(lo, hi), q| {
            (
                [lo[0].min(q[0]), lo[1].min(q[1])],
                [hi[0].max(q[0]), hi[1].max(q[1])],
            )
        },
    )
}

/// Whether closed segments ab and cd share a point.
fn segments_meet(a: Point, b: Point, c: Point, d: Point, eps: f64) -> bool {
    let (d1, d2) = (cross(c, d, a), cross(c, d, b));
    let (d3, d4) = (cross(a, b, c), cross(a, b, d));
    let on = |p: Point, q: Point, r: Point| {
        // r on segment pq, given that the three are collinear.
        r[0] >= p[0].min(q[0]) - eps
            && r[0] <= p[0].max(q[0]) + eps
            && r[1] >= p[1].min(q[1]) - eps
            && r[1] <= p[1].max(q[1]) + eps
    };
    // The cross products are areas (metres²): compare with eps × the segment's length.
    let (lab, lcd) = (dist(a, b), dist(c, d));
    let near = |x: f64, len: f64| x.abs() <= eps * len;
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
        && !near(d1, lcd)
        && !near(d2, lcd)
        && !near(d3, lab)
        && !near(d4, lab)
    {
        return true;
    }
    (near(d1, lcd) && on(c, d, a))
        || (near(d2, lcd) && on(c, d, b))
        || (near(d3, lab) && on(a, b, c))
        || (near(d4, lab) && on(a, b, d))
}

fn dist(a: Point, b: Point) -> f64 {
    (b[0] - a[0]).hypot(b[1] - a[1])
}

/// The floor as a room can use it: repeated points refused, corners on a straight wall
/// (collinear with their neighbours) dropped, since they change nothing of the room, a polygon
/// that crosses or touches itself refused, and the rest put counter-clockwise.
pub fn normalise(points: &[Point]) -> Result<Vec<Point>, PolygonError> {
    let eps = tolerance(extent(points));
    for i in 0..points.len() {
        if points.len() > 1 && dist(points[i], points[(i + 1) % points.len()]) <= eps {
            return Err(PolygonError::Repeated(i + 1));
        }
    }
    if points.len() < 3 {
        return Err(PolygonError::TooFew(points.len()));
    }
    let (a, b) = (points[0], points[1]);
    if points
        .iter()
        .all(|&q| cross(a, b, q).abs() <= eps * dist(a, b))
    {
        return Err(PolygonError::NoArea);
    }
    // Non-neighbouring edges must not meet (neighbours meet at their shared corner only, which a
    // fold-back would break: caught as a collinear overlap below).
    let n = points.len();
    for i in 0..n {
        for j in i + 1..n {
            let neighbours = j == i + 1 || (i == 0 && j == n - 1);
            let (a, b) = (points[i], points[(i + 1) % n]);
            let (c, d) = (points[j], points[(j + 1) % n]);
            if neighbours {
                // A spike: the next edge runs back along this one.
                let (shared, p, q) = if j == i + 1 { (b, a, d) } else { (a, b, c) };
                let back = (p[0] - shared[0]) * (q[0] - shared[0])
                    + (p[1] - shared[1]) * (q[1] - shared[1]);
                if cross(p, shared, q).abs() <= eps * dist(p, shared) && back > 0.0 {
                    return Err(PolygonError::Crosses(i + 1, j + 1));
                }
            } else if segments_meet(a, b, c, d, eps) {
                return Err(PolygonError::Crosses(i + 1, j + 1));
            }
        }
    }
    let mut p: Vec<Point> = points.to_vec();
    // Drop straight-through corners until none is left.
    let mut k = 0;
    while k < p.len() && p.len() > 3 {
        let m = p.len();
        let (a, b, c) = (p[(k + m - 1) % m], p[k], p[(k + 1) % m]);
        if cross(a, b, c).abs() <= eps * dist(a, c) {
            p.remove(k);
            k = k.saturating_sub(1);
        } else {
            k += 1;
        }
    }
    let area = doubled_area(&p);
    if area.abs() <= eps * extent(&p) {
        return Err(PolygonError::NoArea);
    }
    if area < 0.0 {
        p.reverse();
    }
    Ok(p)
}

/// Whether `q` lies strictly inside triangle abc (counter-clockwise), with a margin.
fn strictly_inside(a: Point, b: Point, c: Point, q: Point, eps: f64) -> bool {
    cross(a, b, q) > eps && cross(b, c, q) > eps && cross(c, a, q) > eps
}

/// Ear clipping of a counter-clockwise simple polygon ([`normalise`]'s output): `n − 2`
/// triangles of indices into `p`, each counter-clockwise, using the polygon's own corners only
/// (so every edge of the outline is an edge of exactly one triangle).
pub fn ear_clip(p: &[Point]) -> Vec<[usize; 3]> {
    let eps = tolerance(extent(p)) * extent(p);
    let mut left: Vec<usize> = (0..p.len()).collect();
    let mut out = Vec::with_capacity(p.len().saturating_sub(2));
    while left.len() > 3 {
        let m = left.len();
        let ear = (0..m).find(|&k| {
            let (ia, ib, ic) = (left[(k + m - 1) % m], left[k], left[(k + 1) % m]);
            let (a, b, c) = (p[ia], p[ib], p[ic]);
            cross(a, b, c) > eps
                && left
                    .iter()
                    .filter(|&&i| i != ia && i != ib && i != ic)
                    .all(|&i| !strictly_inside(a, b, c, p[i], -eps) || p[i] == a || p[i] == c)
        });
        // A simple polygon always has an ear (two, in fact); a polygon that slipped through as
        // nearly degenerate takes the flattest corner so that the loop ends.
        let k = ear.unwrap_or_else(|| {
            (0..m)
                .max_by(|&x, &y| {
                    let t = |k: usize| {
                        cross(p[left[(k + m - 1) % m]], p[left[k]], p[left[(k + 1) % m]])
                    };
                    t(x).total_cmp(&t(y))
                })
                .unwrap_or(0)
        });
        out.push([left[(k + m - 1) % m], left[k], left[(k + 1) % m]]);
        left.remove(k);
    }
    if left.len() == 3 {
        out.push([left[0], left[1], left[2]]);
    }
    out
}

/// Whether `q` is inside the polygon (crossing number; a point on the outline may go either way).
pub fn contains(p: &[Point], q: Point) -> bool {
    let mut inside = false;
    for i in 0..p.len() {
        let (a, b) = (p[i], p[(i + 1) % p.len()]);
        if (a[1] > q[1]) != (b[1] > q[1]) {
            let x = a[0] + (q[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0]);
            if q[0] < x {
                inside = !inside;
            }
        }
    }
    inside
}

/// Whether the closed rectangle `lo`..`hi` lies inside the polygon: its centre inside and no edge
/// of the polygon passing through its interior (Liang–Barsky clipping of each edge).
fn rectangle_inside(p: &[Point], lo: Point, hi: Point) -> bool {
    let centre = [(lo[0] + hi[0]) / 2.0, (lo[1] + hi[1]) / 2.0];
    if !contains(p, centre) {
        return false;
    }
    (0..p.len()).all(|i| {
        let (a, b) = (p[i], p[(i + 1) % p.len()]);
        let d = [b[0] - a[0], b[1] - a[1]];
        let (mut t0, mut t1) = (0.0_f64, 1.0_f64);
        for axis in 0..2 {
            if d[axis] == 0.0 {
                if a[axis] <= lo[axis] || a[axis] >= hi[axis] {
                    return true; // parallel and outside the open interval: misses
                }
            } else {
                let (ta, tb) = (
                    (lo[axis] - a[axis]) / d[axis],
                    (hi[axis] - a[axis]) / d[axis],
                );
                t0 = t0.max(ta.min(tb));
                t1 = t1.min(ta.max(tb));
            }
        }
        t0 >= t1 // the edge misses the open rectangle (or only touches its outline)
    })
}

/// The part of the floor at least `border` from every wall, as axis-aligned rectangles
/// `(lo, hi)` that do not overlap, in rows from −z to +z.
///
/// A point counts when the square of half-side `border` around it lies inside the floor (so it
/// is at least `border` from every wall, a little more beside an inner corner). For a floor
/// whose walls all run along x or z this region is exact: its edges lie on the lines
/// `corner ± border`, so the cells between those lines are wholly in or out. Slanted walls add
/// lines every `step` metres, and the region becomes a staircase just inside the true one.
pub fn inset_rectangles(p: &[Point], border: f64, step: f64) -> Vec<(Point, Point)> {
    let (lo, hi) = bounds(p);
    let axis_aligned = (0..p.len()).all(|i| {
        let (a, b) = (p[i], p[(i + 1) % p.len()]);
        a[0] == b[0] || a[1] == b[1]
    });
    let lines = |axis: usize| {
        let mut v: Vec<f64> = p
            .iter()
            .flat_map(|q| [q[axis] - border, q[axis] + border])
            .filter(|&x| x >= lo[axis] + border && x <= hi[axis] - border)
            .collect();
        if !axis_aligned && step > 0.0 {
            let (a, b) = (lo[axis] + border, hi[axis] - border);
            let n = ((b - a) / step).ceil().min(10_000.0) as usize;
            v.extend((0..=n).map(|k| a + (b - a) * k as f64 / n.max(1) as f64));
        }
        v.sort_by(f64::total_cmp);
        let eps = tolerance(hi[axis] - lo[axis]);
        v.dedup_by(|x, y| (*x - *y).abs() <= eps);
        v
    };
    let (xs, zs) = (lines(0), lines(1));
    // Shrunk a hair so that a square touching a wall from inside counts as inside.
    let shrink = tolerance(extent(p));
    let inside = |x0: f64, x1: f64, z0: f64, z1: f64| {
        let b = border - shrink;
        rectangle_inside(p, [x0 - b, z0 - b], [x1 + b, z1 + b])
    };
    // Per row of cells, the runs of cells inside; rows with the same runs merge.
    let mut out: Vec<(Point, Point)> = Vec::new();
    let mut open: Vec<(f64, f64, f64)> = Vec::new(); // x0, x1, z0 of rectangles still growing
    for zw in zs.windows(2) {
        let mut runs: Vec<(f64, f64)> = Vec::new();
        for xw in xs.windows(2) {
            if inside(xw[0], xw[1], zw[0], zw[1]) {
                match runs.last_mut() {
                    Some(r) if r.1 == xw[0] => r.1 = xw[1],
                    _ => runs.push((xw[0], xw[1])),
                }
            }
        }
        let mut still = Vec::new();
        for (x0, x1, z0) in open.drain(..) {
            if runs.contains(&(x0, x1)) {
                still.push((x0, x1, z0));
            } else {
                out.push(([x0, z0], [x1, zw[0]]));
            }
        }
        for &(x0, x1) in &runs {
            if !still.iter().any(|&(a, b, _)| (a, b) == (x0, x1)) {
                still.push((x0, x1, zw[0]));
            }
        }
        open = still;
    }
    let top = zs.last().copied().unwrap_or(0.0);
    out.extend(open.into_iter().map(|(x0, x1, z0)| ([x0, z0], [x1, top])));
    out.sort_by(|a, b| {
        (a.0[1], a.0[0])
            .partial_cmp(&(b.0[1], b.0[0]))
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An L: 6 × 4 with the 3 × 2 corner at +x, +z cut away (area 24 − 6 = 18 m²).
    fn ell() -> Vec<Point> {
        vec![
            [-3.0, -2.0],
            [3.0, -2.0],
            [3.0, 0.0],
            [0.0, 0.0],
            [0.0, 2.0],
            [-3.0, 2.0],
        ]
    }

    fn triangle_area(p: &[Point], t: [usize; 3]) -> f64 {
        cross(p[t[0]], p[t[1]], p[t[2]]) / 2.0
    }

    #[test]
    fn an_ell_in_either_winding_is_cut_into_ccw_triangles_covering_it() {
        for reversed in [false, true] {
            let mut input = ell();
            if reversed {
                input.reverse();
            }
            let p = normalise(&input).unwrap();
            assert!(doubled_area(&p) > 0.0);
            let t = ear_clip(&p);
            assert_eq!(t.len(), 4);
            assert!(t.iter().all(|&t| triangle_area(&p, t) > 0.0));
            // 6 × 4 − 3 × 2 by hand.
            let sum: f64 = t.iter().map(|&t| triangle_area(&p, t)).sum();
            assert!((sum - 18.0).abs() < 1e-12, "{sum}");
        }
    }

    #[test]
    fn a_comb_with_reflex_corners_is_cut_without_leaving_the_outline() {
        // A "U": 3 × 2 with a 1 × 1 notch from the top middle.
        let p = normalise(&[
            [0.0, 0.0],
            [3.0, 0.0],
            [3.0, 2.0],
            [2.0, 2.0],
            [2.0, 1.0],
            [1.0, 1.0],
            [1.0, 2.0],
            [0.0, 2.0],
        ])
        .unwrap();
        let t = ear_clip(&p);
        assert_eq!(t.len(), 6);
        for &tri in &t {
            assert!(triangle_area(&p, tri) > 0.0);
            // Every triangle's centroid is on the floor, none in the notch.
            let c = [0, 1].map(|k| (p[tri[0]][k] + p[tri[1]][k] + p[tri[2]][k]) / 3.0);
            assert!(contains(&p, c), "{c:?}");
        }
        let sum: f64 = t.iter().map(|&tri| triangle_area(&p, tri)).sum();
        assert!((sum - 5.0).abs() < 1e-12);
    }

    #[test]
    fn bad_polygons_are_refused_with_the_reason() {
        // A bow tie crosses itself.
        let bow = [[0.0, 0.0], [2.0, 2.0], [2.0, 0.0], [0.0, 2.0]];
        assert_eq!(normalise(&bow), Err(PolygonError::Crosses(1, 3)));
        assert_eq!(
            normalise(&[[0.0, 0.0], [1.0, 0.0], [1.0, 0.0], [0.0, 1.0]]),
            Err(PolygonError::Repeated(2))
        );
        assert_eq!(
            normalise(&[[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]]),
            Err(PolygonError::NoArea)
        );
        // A spike: the outline runs out along a line and straight back.
        assert!(matches!(
            normalise(&[
                [0.0, 0.0],
                [2.0, 0.0],
                [2.0, 1.0],
                [2.0, 3.0],
                [2.0, 2.0],
                [0.0, 2.0]
            ]),
            Err(PolygonError::Crosses(..))
        ));
        assert_eq!(
            normalise(&[[0.0, 0.0], [1.0, 0.0]]),
            Err(PolygonError::TooFew(2))
        );
        // Two rooms touching at a corner (a figure of eight through one point).
        let eight = [
            [0.0, 0.0],
            [1.0, 0.0],
            [1.0, 1.0],
            [2.0, 1.0],
            [2.0, 2.0],
            [1.0, 2.0],
            [1.0, 1.0],
            [0.0, 1.0],
        ];
        assert!(matches!(normalise(&eight), Err(PolygonError::Crosses(..))));
    }

    #[test]
    fn corners_on_a_straight_wall_are_dropped() {
        let p = normalise(&[[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [2.0, 1.0], [0.0, 1.0]]).unwrap();
        assert_eq!(p.len(), 4);
    }

    #[test]
    fn the_inset_of_an_ell_is_two_rectangles_with_the_border_by_hand() {
        let p = normalise(&ell()).unwrap();
        let r = inset_rectangles(&p, 0.5, 0.25);
        // Far from the walls by 0.5 m: x ∈ [−2.5, 2.5] for z ∈ [−1.5, −0.5], and x ∈ [−2.5, −0.5]
        // for z ∈ [−0.5, 1.5] (the square rule keeps the inner corner's 0.5 × 0.5 out too).
        assert_eq!(
            r,
            vec![([-2.5, -1.5], [2.5, -0.5]), ([-2.5, -0.5], [-0.5, 1.5])]
        );
    }

    #[test]
    fn a_slanted_wall_gives_a_staircase_inside_it() {
        // A right triangle: legs 4 along x and z, hypotenuse x + z = 4.
        let p = normalise(&[[0.0, 0.0], [4.0, 0.0], [0.0, 4.0]]).unwrap();
        let r = inset_rectangles(&p, 0.5, 0.25);
        assert!(!r.is_empty());
        for (lo, hi) in r {
            // Every corner of every rectangle is at least 0.5 from each leg and the hypotenuse.
            for q in [lo, hi, [lo[0], hi[1]], [hi[0], lo[1]]] {
                assert!(q[0] >= 0.5 - 1e-9 && q[1] >= 0.5 - 1e-9, "{q:?}");
                let d = (4.0 - q[0] - q[1]) / 2f64.sqrt();
                assert!(d >= 0.5 - 1e-9, "{q:?} is {d} from the hypotenuse");
            }
        }
    }
}
