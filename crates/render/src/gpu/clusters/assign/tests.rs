//! The assignment's tests: lists and cuts against brute force on a 64-light floor.

use super::*;
use crate::gpu::clusters::tree::LightTree;
use crate::gpu::ldt_reach::{PROFILE_BINS, Profile};
use glam::{DVec3, Mat4};
use gonio_scene::Camera;

/// A camera 1.7 m up at the edge of a 20 m floor, looking across it, and its grid.
fn camera() -> (Camera, u32, u32) {
    let c = Camera {
        position: [0.0, 1.7, 12.0],
        look_at: [0.0, 0.0, 0.0],
        up: [0.0, 1.0, 0.0],
        fov_y: 60f64.to_radians(),
    };
    (c, 160, 90)
}

fn floor_box() -> (DVec3, DVec3) {
    (DVec3::new(-10.0, 0.0, -10.0), DVec3::new(10.0, 3.0, 10.0))
}

/// The candela of test light `k` at polar angle θ per candela of its peak: every third a
/// 40° spot, every third a Lambertian downlight (cos θ, nothing upwards), the rest the same
/// in every direction.
fn shape(k: usize, cos_theta: f64) -> f64 {
    match k % 3 {
        0 => f64::from(u8::from(cos_theta >= 40f64.to_radians().cos())),
        1 => cos_theta.max(0.0),
        _ => 1.0,
    }
}

/// The exact profile of `shape(k, ·)`: its largest value at any θ ≥ θ_j (every shape is
/// largest on the axis and never grows with θ, so that is its value at θ_j).
fn exact_profile(k: usize, peak: f64) -> Profile {
    std::array::from_fn(|j| {
        let cos_j = 1.0 - 2.0 * j as f64 / PROFILE_BINS as f64;
        (peak * shape(k, cos_j)) as f32
    })
}

/// 64 lights 3 m up on an 8 × 8 grid over the floor, of 0.5 to 5 cd (reaching 0.1 lx at
/// 2.2 to 7 m), every fifth off, and one outside the floor and the view (behind the camera,
/// 3 cd in every direction).
fn lights() -> Vec<(Reach, f64)> {
    let mut v: Vec<(Reach, f64)> = (0..64)
        .map(|k| {
            let (i, j) = ((k % 8) as f64, (k / 8) as f64);
            let peak = if k % 5 == 4 {
                0.0
            } else {
                0.5 + (k % 7) as f64 * 0.75
            };
            let reach = Reach {
                position: DVec3::new(-8.75 + 2.5 * i, 3.0, -8.75 + 2.5 * j),
                aim: DVec3::NEG_Y,
                candela: exact_profile(k, peak),
                spread: 0.0,
            };
            (reach, peak)
        })
        .collect();
    v.push((
        Reach {
            position: DVec3::new(0.0, 2.0, 13.0),
            aim: DVec3::NEG_Y,
            candela: [3.0; PROFILE_BINS],
            spread: 0.0,
        },
        3.0,
    ));
    v
}

/// A small deterministic generator in [0, 1).
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// The world point at normalised device coordinates (x, y) and depth `w` along the view
/// direction, from the camera model itself (its basis and field of view), not the matrix.
fn camera_point(c: &Camera, w_px: u32, h_px: u32, x: f64, y: f64, w: f64) -> DVec3 {
    let b = c.basis();
    let t = (c.fov_y * 0.5).tan();
    let aspect = f64::from(w_px) / f64::from(h_px);
    DVec3::from(c.position)
        + w * (DVec3::from(b.forward)
            + DVec3::from(b.right) * (x * t * aspect)
            + DVec3::from(b.up) * (y * t))
}

/// The most test light `k` (peak `peak`) can add at `p`: its candela towards `p` over d².
fn most_lux(k: usize, l: &Reach, peak: f64, p: DVec3) -> f64 {
    let d = p - l.position;
    let cos_theta = d.normalize().dot(l.aim);
    let shape = if k == 64 { 1.0 } else { shape(k, cos_theta) };
    peak * shape / d.length_squared()
}

#[test]
fn lists_hold_every_light_whose_sphere_meets_the_cluster_and_leave_out_less_than_the_threshold() {
    let (cam, w, h) = camera();
    let grid = Grid::new(cam.view_proj(w, h), floor_box()).expect("a perspective");
    let with_peaks = lights();
    let lights: Vec<Reach> = with_peaks.iter().map(|l| l.0).collect();
    let cull = 0.1;
    let a = assign(&grid, &lights, cull, Mode::Exact, usize::MAX);
    assert_eq!(a.ranges.len(), CLUSTER_COUNT);
    assert_eq!(a.overflowed, 0);
    let [nx, ny, nz] = CLUSTER_DIMS;
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    let mut listed_total = 0usize;
    for iz in 0..nz {
        for iy in 0..ny {
            for ix in 0..nx {
                let k = ((iz * ny + iy) * nx + ix) as usize;
                let [off, n, err, _] = a.ranges[k];
                assert_eq!(err, 0, "exact lists err by nothing");
                if n == ALL_LIGHTS {
                    // Every light: nothing left out.
                    listed_total += lights.len();
                    continue;
                }
                let list = &a.indices[off as usize..(off + n) as usize];
                listed_total += list.len();
                assert!(
                    list.windows(2).all(|p| p[0] < p[1]),
                    "ascending, no repeats"
                );
                // The cluster's piece of frustum from the camera model: its box from
                // its eight corners, and points inside it.
                let x = |i: u32| -1.0 + 2.0 * f64::from(i) / f64::from(nx);
                let y = |i: u32| -1.0 + 2.0 * f64::from(i) / f64::from(ny);
                let (w0, w1) = (grid.slice_start(iz), grid.slice_start(iz + 1));
                let (mut lo, mut hi) = (DVec3::splat(f64::MAX), DVec3::splat(f64::MIN));
                for (cx, cy, cw) in [
                    (x(ix), y(iy), w0),
                    (x(ix + 1), y(iy), w0),
                    (x(ix), y(iy + 1), w0),
                    (x(ix + 1), y(iy + 1), w0),
                    (x(ix), y(iy), w1),
                    (x(ix + 1), y(iy), w1),
                    (x(ix), y(iy + 1), w1),
                    (x(ix + 1), y(iy + 1), w1),
                ] {
                    let p = camera_point(&cam, w, h, cx, cy, cw);
                    lo = lo.min(p);
                    hi = hi.max(p);
                }
                // Fragments lie on the scene's geometry, so within its box: the part of
                // the cluster there.
                let (scene_lo, scene_hi) = floor_box();
                let (lo, hi) = (lo.max(scene_lo), hi.min(scene_hi));
                if !lo.cmple(hi).all() {
                    continue;
                }
                // Brute force: every lit light whose reach sphere, radius √(I/E) for its
                // peak I, meets that box, and that shines the same in every direction, is
                // listed.
                for (i, (l, peak)) in with_peaks.iter().enumerate() {
                    let nearest = l.position.clamp(lo, hi);
                    let uniform = i == 64 || i % 3 == 2;
                    if *peak > 0.0
                        && uniform
                        && (nearest - l.position).length_squared() <= peak / cull
                    {
                        assert!(
                            list.contains(&(i as u32)),
                            "cluster {ix},{iy},{iz}: light {i} meets it but is not listed"
                        );
                    }
                }
                // At points inside the piece, what the unlisted lights can add together
                // is below the threshold.
                for _ in 0..12 {
                    let px = x(ix) + (x(ix + 1) - x(ix)) * rng.next();
                    let py = y(iy) + (y(iy + 1) - y(iy)) * rng.next();
                    let pw = w0 + (w1 - w0) * rng.next();
                    let p = camera_point(&cam, w, h, px, py, pw.max(1e-3));
                    let (blo, bhi) = grid.cluster_box(ix, iy, iz);
                    assert!(
                        p.cmpge(blo).all() && p.cmple(bhi).all(),
                        "{p} outside the box of cluster {ix},{iy},{iz}"
                    );
                    if !(p.cmpge(scene_lo).all() && p.cmple(scene_hi).all()) {
                        continue;
                    }
                    let left_out: f64 = with_peaks
                        .iter()
                        .enumerate()
                        .filter(|(i, _)| !list.contains(&(*i as u32)))
                        .map(|(i, (l, peak))| most_lux(i, l, *peak, p))
                        .sum();
                    assert!(
                        left_out < cull,
                        "cluster {ix},{iy},{iz}: {left_out} lx left out at {p}"
                    );
                }
            }
        }
    }
    // And it culls: on average a cluster lists under a quarter of the lights.
    let mean = listed_total as f64 / CLUSTER_COUNT as f64;
    assert!(
        mean < 0.25 * lights.len() as f64,
        "{mean} lights per cluster"
    );
    // The light behind the camera reaches the near floor: it is listed somewhere.
    assert!(
        a.indices.contains(&64),
        "the light outside the view is culled"
    );
    // The lights that are off are listed nowhere.
    assert!(!a.indices.contains(&4) && !a.indices.contains(&9));
}

/// The lights of node `n` of `tree`.
fn members(tree: &LightTree, n: u32, out: &mut Vec<u32>) {
    match tree.nodes[n as usize].children {
        None => out.push(tree.nodes[n as usize].rep),
        Some([a, b]) => {
            members(tree, a, out);
            members(tree, b, out);
        }
    }
}

/// The test floor under a light tree: its grid, the lights with their peaks, their reaches,
/// their shapes (`k % 3`; 2 for the light behind the camera), their peaks as colours, and the
/// tree of them (one chromaticity).
struct TreeFloor {
    grid: Grid,
    with_peaks: Vec<(Reach, f64)>,
    reach: Vec<Reach>,
    shape: Vec<i32>,
    c: Vec<f64>,
    tree: LightTree,
}

fn tree_floor() -> TreeFloor {
    let (cam, w, h) = camera();
    let grid = Grid::new(cam.view_proj(w, h), floor_box()).unwrap();
    let with_peaks = lights();
    let reach: Vec<Reach> = with_peaks.iter().map(|l| l.0).collect();
    let shape: Vec<i32> = (0..reach.len())
        .map(|k| if k == 64 { 2 } else { (k % 3) as i32 })
        .collect();
    let c: Vec<f64> = with_peaks.iter().map(|l| l.1).collect();
    let tree = LightTree::new(&reach, &shape, &vec![[1.0; 3]; reach.len()], &c);
    TreeFloor {
        grid,
        with_peaks,
        reach,
        shape,
        c,
        tree,
    }
}

#[test]
fn cuts_bound_at_sampled_points_what_their_merged_nodes_and_left_out_lights_can_add() {
    let TreeFloor {
        grid,
        with_peaks,
        reach,
        shape,
        c,
        tree,
    } = tree_floor();
    // The tree: three kinds, each lit light in one leaf; a node's scale times its
    // representative's candela is its lights' together, and they are of one kind.
    assert_eq!(tree.roots.len(), 3);
    let mut all = Vec::new();
    for &r in &tree.roots {
        members(&tree, r, &mut all);
    }
    all.sort_unstable();
    let lit: Vec<u32> = (0..65u32).filter(|&i| c[i as usize] > 0.0).collect();
    assert_eq!(all, lit);
    let mut by_entry = std::collections::HashMap::new();
    for (n, node) in tree.nodes.iter().enumerate() {
        let mut m = Vec::new();
        members(&tree, n as u32, &mut m);
        let sum: f64 = m.iter().map(|&i| c[i as usize]).sum();
        let rep = f64::from(node.scale) * c[node.rep as usize];
        assert!((rep - sum).abs() <= 1e-6 * sum, "node {n}: {rep} vs {sum}");
        assert!(m.contains(&node.rep));
        assert!(
            m.iter()
                .all(|&i| shape[i as usize] == shape[node.rep as usize])
        );
        by_entry.insert((node.rep, node.scale.to_bits()), m);
    }
    let (tol, cull) = (0.02, 0.1);
    let a = assign(
        &grid,
        &reach,
        cull,
        Mode::Tree(&tree, tol, f64::INFINITY),
        usize::MAX,
    );
    let mut rng = Rng(0x2545_F491_4F6C_DD1D);
    let (mut checked, mut merged_clusters, mut entries) = (0, 0, 0);
    for (k, &[off, n, err, _]) in a.ranges.iter().enumerate() {
        if n == ALL_LIGHTS {
            continue;
        }
        let words = &a.indices[off as usize..(off + 2 * n) as usize];
        let err = f64::from(f32::from_bits(err));
        entries += n as usize;
        // Each entry one node, no light in two.
        let nodes: Vec<(&Vec<u32>, u32, f64)> = words
            .chunks_exact(2)
            .map(|e| {
                (
                    &by_entry[&(e[0], e[1])],
                    e[0],
                    f64::from(f32::from_bits(e[1])),
                )
            })
            .collect();
        let mut covered: Vec<u32> = nodes.iter().flat_map(|e| e.0.iter().copied()).collect();
        covered.sort_unstable();
        assert!(covered.windows(2).all(|p| p[0] < p[1]), "cluster {k}");
        if nodes.iter().any(|e| e.0.len() > 1) {
            merged_clusters += 1;
        }
        let (iz, rest) = (k as u32 / (CLUSTER_DIMS[0] * CLUSTER_DIMS[1]), k as u32);
        let (iy, ix) = (
            (rest / CLUSTER_DIMS[0]) % CLUSTER_DIMS[1],
            rest % CLUSTER_DIMS[0],
        );
        let Some((lo, hi)) = grid.occupied_box(ix, iy, iz) else {
            assert_eq!(n, 0, "cluster {k} holds no geometry");
            continue;
        };
        for _ in 0..6 {
            let t = DVec3::new(rng.next(), rng.next(), rng.next());
            let p = lo + (hi - lo) * t;
            let most = |i: u32| {
                let (l, peak) = &with_peaks[i as usize];
                most_lux(i as usize, l, *peak, p)
            };
            // Left out: less than half the threshold together.
            let left_out: f64 = (0..65u32)
                .filter(|i| covered.binary_search(i).is_err())
                .map(most)
                .sum();
            assert!(
                left_out < 0.5 * cull,
                "cluster {k}: {left_out} lx left out at {p}"
            );
            // Merged: the node's lights and its scaled representative each add between 0
            // and their most, so they differ by at most the larger; together within ε.
            let worst: f64 = nodes
                .iter()
                .filter(|e| e.0.len() > 1)
                .map(|&(m, rep, scale)| {
                    let exact: f64 = m.iter().map(|&i| most(i)).sum();
                    exact.max(scale * most(rep))
                })
                .sum();
            assert!(
                worst <= err * (1.0 + 1e-6),
                "cluster {k}: {worst} > ε {err} at {p}"
            );
            checked += 1;
        }
    }
    assert!(checked > 100, "{checked} points checked");
    // And it merges: many clusters shade merged nodes, and a cut holds under a quarter of
    // the lights on average.
    assert!(merged_clusters > 100, "{merged_clusters} clusters merge");
    let mean = entries as f64 / CLUSTER_COUNT as f64;
    assert!(mean < 65.0 / 4.0, "{mean} entries per cut");
}

#[test]
fn a_cluster_takes_its_cut_only_where_it_holds_at_most_the_share_of_its_exact_list() {
    let TreeFloor {
        grid, reach, tree, ..
    } = tree_floor();
    let (tol, cull, n) = (0.02, 0.1, reach.len());
    // The same clusters three ways: exact lists, every cut taken, and the rule.
    let exact = assign(&grid, &reach, cull, Mode::Exact, usize::MAX);
    let every = Mode::Tree(&tree, tol, f64::INFINITY);
    let every = assign(&grid, &reach, cull, every, usize::MAX);
    let words = |a: &Assignment, k: usize, stride: u32| {
        let [off, len, err, _] = a.ranges[k];
        (len != ALL_LIGHTS).then(|| {
            let list = a.indices[off as usize..(off + stride * len) as usize].to_vec();
            (list, err)
        })
    };
    // Here the cuts hold 1.07 to 1.54 × the exact lists' entries (they leave out only half
    // the threshold, and keep the merged nodes of faint lights): at the default share every
    // cluster takes its list; at 1.3 a few take their cut, at 2 many.
    let mut taken = Vec::new();
    for share in [CUT_SHARE, 1.3, 2.0] {
        let mode = Mode::Tree(&tree, tol, share);
        let chosen = assign(&grid, &reach, cull, mode, usize::MAX);
        let (mut cuts, mut lists_for_cuts) = (0, 0);
        for k in 0..CLUSTER_COUNT {
            let list = words(&exact, k, 1).map(|(l, _)| l);
            let longest = list.as_ref().map_or(n, Vec::len) as f64 * share;
            // The exact list as two words an entry, scales 1, no error bound.
            let as_entries = list
                .as_ref()
                .map(|l| (l.iter().flat_map(|&i| [i, 1f32.to_bits()]).collect(), 0));
            let got = words(&chosen, k, 2);
            let cut = words(&every, k, 2);
            let merged = cut.as_ref().is_some_and(|c| c.1 != 0);
            if merged && got == cut {
                // A cut taken: within the share.
                let entries = &got.as_ref().unwrap().0;
                assert!((entries.len() / 2) as f64 <= longest, "cluster {k}");
                cuts += 1;
            } else {
                // Else its exact list (`None` where that is every light).
                assert_eq!(got, as_entries, "cluster {k}: its exact list");
                lists_for_cuts += usize::from(merged);
                // A cut that holds more than the share even without its faintest entries (the
                // rule counts them) is always refused; one within it may be refused for them.
            }
            if let Some((c, err)) = &cut
                && *err != 0
                && (c.len() / 2) as f64 > longest
            {
                assert_eq!(got, as_entries, "cluster {k}: over the share");
            }
        }
        assert_eq!(chosen.cuts, cuts, "share {share}");
        assert!(lists_for_cuts > 50, "share {share}: {lists_for_cuts} lists");
        if share > 1.0 {
            assert!(cuts > 0, "share {share}: no cut");
        }
        taken.push(cuts);
    }
    // A larger share takes at least the cuts a smaller one takes.
    assert!(taken.windows(2).all(|p| p[0] <= p[1]), "{taken:?}");
    assert!(taken[2] > 200, "{taken:?}");
}

#[test]
fn a_zero_or_overflowing_budget_and_odd_matrices_fall_back_to_every_light() {
    let (cam, w, h) = camera();
    let grid = Grid::new(cam.view_proj(w, h), floor_box()).unwrap();
    let lights: Vec<Reach> = lights().iter().map(|l| l.0).collect();
    // Room for 100 indices: the clusters past it shade every light.
    let a = assign(&grid, &lights, 0.1, Mode::Exact, 100);
    assert!(a.indices.len() <= 100);
    assert!(a.overflowed > 0);
    let all = a.ranges.iter().filter(|r| r[1] == ALL_LIGHTS).count();
    assert_eq!(all, a.overflowed + a.dense);
    // An orthographic view has no depth to slice; a box behind the eye has nothing to cut.
    let ortho = Mat4::orthographic_rh(-5.0, 5.0, -3.0, 3.0, 0.1, 50.0);
    assert!(Grid::new(ortho, floor_box()).is_none());
    let behind = (DVec3::new(-1.0, 0.0, 20.0), DVec3::new(1.0, 1.0, 30.0));
    assert!(Grid::new(cam.view_proj(w, h), behind).is_none());
    // The slices run from the eye to the far corner of the box, contiguous and growing.
    assert_eq!(grid.slice_start(0), 0.0);
    let far_corner = DVec3::new(10.0, 0.0, -10.0) - DVec3::from(cam.position);
    let depth = far_corner.dot(DVec3::from(cam.basis().forward));
    let end = grid.slice_start(CLUSTER_DIMS[2]);
    assert!(end >= depth && end < depth * 1.01, "{end} vs {depth}");
    for k in 1..CLUSTER_DIMS[2] {
        let (a, b) = (grid.slice_start(k), grid.slice_start(k + 1));
        // What the shader computes for a depth inside slice k.
        let mid = (a * b).sqrt();
        let s = 1.0 + ((mid / grid.z1).ln() * grid.log_scale()).floor();
        assert_eq!(s as u32, k, "depth {mid}");
    }
}
