//! The light lists of every cluster: which lights each cluster keeps so that those it leaves
//! out add less than the threshold together, or, with a relative tolerance, the cut through
//! the light tree each cluster shades; made on all CPU threads.

use super::grid::{Grid, distance2};
use super::reach::Reach;
use super::tree::LightTree;
use super::{ALL_LIGHTS, CLUSTER_COUNT, CLUSTER_DIMS};

/// The light lists of every cluster.
#[derive(Debug, Clone, Default, PartialEq)]
pub(crate) struct Assignment {
    /// Per cluster (index (slice · tiles up + tile y) · tiles across + tile x): the offset of
    /// its list in `indices`, its length (or [`ALL_LIGHTS`]), the bits of the f32 error bound
    /// of its merged entries (0 for exact lists) and a word of padding.
    pub ranges: Vec<[u32; 4]>,
    /// The lists, one after another: each in ascending light order, or, with a relative
    /// tolerance, cut entries in ascending order of their representative, each light index
    /// followed by the bits of its f32 scale (two words per entry).
    pub indices: Vec<u32>,
    /// Clusters that shade every light because their list did not fit.
    pub overflowed: usize,
    /// Clusters that shade every light because they would list at least 7/8 of them.
    pub dense: usize,
    /// Clusters whose box meets the scene's (those a fragment can be in).
    pub occupied: usize,
    /// With a relative tolerance: clusters that shade a cut with merged entries (the others
    /// took their exact list, see [`CUT_SHARE`]).
    pub cuts: usize,
}

/// With a relative tolerance, a cluster shades its cut only where the cut as planned (before
/// its faintest entries are left out) holds at most this share of the entries of its exact
/// list (or of every light, where that list would be every light), else the exact list itself
/// (ε = 0: its fragments never fail the check). A cut costs more than its entries: where a
/// fragment's check fails it shades every light after the cut, and on lavapipe one failing
/// lane makes its whole SIMD group do so. On the office bench's grids of 512 and 2,048
/// downlights (lavapipe, 2026-12-24) every cut taken made the frame 1.14 and 1.20 × the exact
/// lists', a share of 1 as much, 0.75 about half that, and 0.5 the same as the lists within
/// the noise; even the office's own view, whose cuts halve its lists, was 1.2 × slower with every
/// cut.
pub const CUT_SHARE: f64 = 0.5;

/// How the lists are made.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Mode<'a> {
    /// Exact to the threshold: lights kept or left out.
    Exact,
    /// Cuts through `tree` at relative tolerance `.1` (see [`LightTree::cut`]), each taken
    /// where it holds at most share `.2` of the entries of the cluster's exact list.
    Tree(&'a LightTree, f64, f64),
}

/// A cluster's list (its words) and the bits of its merged entries' error bound, or `None`
/// for every light.
type List = Option<(Vec<u32>, u32)>;

/// The light lists of `grid`'s clusters for `lights`, leaving out of each cluster lights whose
/// bounds add up to less than `cull_lux` (> 0), in at most `capacity` words; with
/// [`Mode::Tree`], cuts whose dropped nodes add less than half `cull_lux` and whose merged
/// nodes err by at most the tolerance's share plus the other half (see the module doc). The
/// depth slices are shared among the CPU's threads; their lists are joined in cluster order.
pub(crate) fn assign(
    grid: &Grid,
    lights: &[Reach],
    cull_lux: f64,
    mode: Mode<'_>,
    capacity: usize,
) -> Assignment {
    let [nx, ny, nz] = CLUSTER_DIMS;
    let per_slice = (nx * ny) as usize;
    // Below this, a light's bound is taken from its peak without finding its angle: all such
    // lights together stay below a quarter of the threshold.
    let faint = cull_lux / (4.0 * lights.len().max(1) as f64);
    let slice_lists = |iz: u32| -> Vec<List> {
        let (mut keep, mut left_out) = (Vec::new(), Vec::new());
        let mut lists = Vec::with_capacity(per_slice);
        for iy in 0..ny {
            for ix in 0..nx {
                let c = [ix, iy, iz];
                lists.push(match mode {
                    Mode::Exact => {
                        cluster_list(grid, lights, cull_lux, faint, c, &mut keep, &mut left_out)
                            .map(|l| (l, 0))
                    }
                    Mode::Tree(tree, tolerance, share) => {
                        let exact = cluster_list(
                            grid,
                            lights,
                            cull_lux,
                            faint,
                            c,
                            &mut keep,
                            &mut left_out,
                        );
                        // The cut may hold this share of the list's entries (of every
                        // light where the list is every light).
                        let n = lights.len();
                        let longest = exact.as_ref().map_or(n, Vec::len) as f64 * share;
                        let most = longest.min(n as f64) as usize;
                        cluster_cut(grid, tree, (tolerance, cull_lux), n, c, most)
                            .or_else(|| exact.map(|l| entries_of(&l)))
                    }
                });
            }
        }
        lists
    };
    let threads = std::thread::available_parallelism()
        .map_or(1, |n| n.get())
        .clamp(1, nz as usize);
    let mut slices: Vec<Vec<List>> = vec![Vec::new(); nz as usize];
    if threads == 1 {
        for (iz, slice) in slices.iter_mut().enumerate() {
            *slice = slice_lists(iz as u32);
        }
    } else {
        let slice_lists = &slice_lists;
        std::thread::scope(|scope| {
            let workers: Vec<_> = (0..threads)
                .map(|t| {
                    scope.spawn(move || {
                        (t..nz as usize)
                            .step_by(threads)
                            .map(|iz| (iz, slice_lists(iz as u32)))
                            .collect::<Vec<_>>()
                    })
                })
                .collect();
            for worker in workers {
                // A worker that failed leaves its slices empty: they shade every light below.
                for (iz, lists) in worker.join().unwrap_or_default() {
                    slices[iz] = lists;
                }
            }
        });
    }
    let mut out = Assignment {
        ranges: Vec::with_capacity(CLUSTER_COUNT),
        ..Default::default()
    };
    let stride = match mode {
        Mode::Exact => 1,
        Mode::Tree(..) => 2,
    };
    out.occupied = (0..CLUSTER_COUNT as u32)
        .filter(|&k| {
            let (ix, iy, iz) = (k % nx, (k / nx) % ny, k / (nx * ny));
            grid.occupied_box(ix, iy, iz).is_some()
        })
        .count();
    for slice in slices {
        let slice = if slice.len() == per_slice {
            slice
        } else {
            vec![None; per_slice]
        };
        for list in slice {
            let offset = out.indices.len();
            match list {
                None => {
                    out.ranges.push([0, ALL_LIGHTS, 0, 0]);
                    out.dense += 1;
                }
                Some((keep, _)) if offset + keep.len() > capacity => {
                    out.ranges.push([0, ALL_LIGHTS, 0, 0]);
                    out.overflowed += 1;
                }
                Some((keep, err)) => {
                    out.cuts += usize::from(err != 0);
                    out.ranges
                        .push([offset as u32, (keep.len() / stride) as u32, err, 0]);
                    out.indices.extend_from_slice(&keep);
                }
            }
        }
    }
    out
}

/// The exact list `list` as cut entries: scales of 1, no error bound.
fn entries_of(list: &[u32]) -> (Vec<u32>, u32) {
    (list.iter().flat_map(|&i| [i, 1f32.to_bits()]).collect(), 0)
}

/// The cut of cluster `[ix, iy, iz]` of `grid` through `tree` at relative `tolerance` over
/// `n` lights (empty where the cluster holds no geometry): its entries in ascending order of
/// their representative, each the light's index and its scale's bits, with the bits of the
/// merged entries' summed bound rounded up; the faintest entries left out while they add less
/// than half `cull_lux`. `None` when the cut as planned (before those are left out) would
/// hold more than `most` entries or at least 7/8 of the lights.
fn cluster_cut(
    grid: &Grid,
    tree: &LightTree,
    (tolerance, cull_lux): (f64, f64),
    n: usize,
    [ix, iy, iz]: [u32; 3],
    most: usize,
) -> List {
    let Some(aabb) = grid.occupied_box(ix, iy, iz) else {
        return Some((Vec::new(), 0));
    };
    // 7/8 of the lights, less one: a cut that long is no cheaper than every light.
    let most = most.min((n * 7).div_ceil(8).saturating_sub(1));
    let mut cut = tree.cut(aabb, (tolerance, cull_lux * 0.5), most)?;
    let entries = &mut cut.entries;
    entries.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)));
    let mut dropped = 0.0;
    let skip = entries
        .iter()
        .take_while(|e| {
            dropped += e.1;
            dropped < cull_lux * 0.5 * (1.0 - 1e-9)
        })
        .count();
    let keep = &mut entries[skip..];
    let node = |n: u32| &tree.nodes[n as usize];
    keep.sort_unstable_by_key(|e| node(e.0).rep);
    let err: f64 = keep
        .iter()
        .filter(|e| node(e.0).children.is_some())
        .map(|e| e.1)
        .sum();
    // Rounded up, so the f32 never says less than the f64 sum.
    let e = err as f32;
    let e = if f64::from(e) < err { e.next_up() } else { e };
    let words = keep
        .iter()
        .flat_map(|e| [node(e.0).rep, node(e.0).scale.to_bits()])
        .collect();
    Some((words, e.to_bits()))
}

/// The list of cluster `[ix, iy, iz]` of `grid` in ascending light order (empty where it holds
/// no geometry), or `None` when it would hold at least 7/8 of the lights: shading the few
/// others too (they add what they add, exactly as unculled) is cheaper than reading an index
/// per light. `keep` and `left_out` are scratch space.
fn cluster_list(
    grid: &Grid,
    lights: &[Reach],
    cull_lux: f64,
    faint: f64,
    [ix, iy, iz]: [u32; 3],
    keep: &mut Vec<(f64, u32)>,
    left_out: &mut Vec<(f64, u32)>,
) -> Option<Vec<u32>> {
    let Some(aabb) = grid.occupied_box(ix, iy, iz) else {
        return Some(Vec::new());
    };
    let centre = (aabb.0 + aabb.1) * 0.5;
    let radius = (aabb.1 - aabb.0).length() * 0.5;
    keep.clear();
    left_out.clear();
    let mut sum = 0.0;
    for (i, l) in lights.iter().enumerate() {
        let peak = l.peak();
        if peak.is_nan() || peak <= 0.0 {
            continue;
        }
        let d2 = distance2(l.position, aabb);
        let near = l.nearest_d2(d2);
        let mut bound = if near > 0.0 {
            peak / near
        } else {
            f64::INFINITY
        };
        if bound >= faint {
            bound = l.bound(d2, centre, radius);
        }
        if bound >= cull_lux {
            keep.push((bound, i as u32));
        } else if bound > 0.0 {
            left_out.push((bound, i as u32));
            sum += bound;
        }
    }
    if sum >= cull_lux {
        // Many faint lights together: keep the brightest of them until what is left out adds
        // up to less than the threshold.
        left_out.sort_by(|a, b| b.0.total_cmp(&a.0));
        for &(b, i) in left_out.iter() {
            if sum < cull_lux * (1.0 - 1e-9) {
                break;
            }
            keep.push((b, i));
            sum -= b;
        }
    }
    if !keep.is_empty() && keep.len() * 8 >= lights.len() * 7 {
        return None;
    }
    keep.sort_unstable_by_key(|&(_, i)| i);
    Some(keep.iter().map(|&(_, i)| i).collect())
}

#[cfg(test)]
mod tests;
