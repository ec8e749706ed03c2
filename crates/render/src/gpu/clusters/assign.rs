//! The light lists of every cluster: which lights each cluster keeps so that those it leaves
//! out add less than the threshold together, made on all CPU threads.

use super::grid::{Grid, distance2};
use super::reach::Reach;
use super::{ALL_LIGHTS, CLUSTER_COUNT, CLUSTER_DIMS};

/// The light lists of every cluster.
#[derive(Debug, Clone, Default, PartialEq)]
pub(crate) struct Assignment {
    /// Per cluster (index (slice · tiles up + tile y) · tiles across + tile x): the offset of
    /// its list in `indices` and its length, or [`ALL_LIGHTS`].
    pub ranges: Vec<[u32; 2]>,
    /// The lists, one after another: each in ascending light order, or, with a relative
    /// tolerance, brightest bound first with each light index followed by the bits of the f32
    /// sum of the bounds from it to the end of its list (two words per light).
    pub indices: Vec<u32>,
    /// Clusters that shade every light because their list did not fit.
    pub overflowed: usize,
    /// Clusters that shade every light because they would list at least 7/8 of them.
    pub dense: usize,
}

/// The light lists of `grid`'s clusters for `lights`, leaving out of each cluster lights whose
/// bounds add up to less than `cull_lux` (> 0), in at most `capacity` words; `relative`: the
/// lists of a relative tolerance (brightest first, with their sums; see the module doc). The
/// depth slices are shared among the CPU's threads; their lists are joined in cluster order.
pub(crate) fn assign(
    grid: &Grid,
    lights: &[Reach],
    cull_lux: f64,
    relative: bool,
    capacity: usize,
) -> Assignment {
    let [nx, ny, nz] = CLUSTER_DIMS;
    let per_slice = (nx * ny) as usize;
    // Below this, a light's bound is taken from its peak without finding its angle: all such
    // lights together stay below a quarter of the threshold.
    let faint = cull_lux / (4.0 * lights.len().max(1) as f64);
    let slice_lists = |iz: u32| -> Vec<Option<Vec<u32>>> {
        let (mut keep, mut left_out) = (Vec::new(), Vec::new());
        let mut lists = Vec::with_capacity(per_slice);
        for iy in 0..ny {
            for ix in 0..nx {
                let c = [ix, iy, iz];
                lists.push(cluster_list(
                    grid,
                    lights,
                    (cull_lux, relative),
                    faint,
                    c,
                    &mut keep,
                    &mut left_out,
                ));
            }
        }
        lists
    };
    let threads = std::thread::available_parallelism()
        .map_or(1, |n| n.get())
        .clamp(1, nz as usize);
    let mut slices: Vec<Vec<Option<Vec<u32>>>> = vec![Vec::new(); nz as usize];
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
    let stride = if relative { 2 } else { 1 };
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
                    out.ranges.push([0, ALL_LIGHTS]);
                    out.dense += 1;
                }
                Some(keep) if offset + keep.len() > capacity => {
                    out.ranges.push([0, ALL_LIGHTS]);
                    out.overflowed += 1;
                }
                Some(keep) => {
                    out.ranges
                        .push([offset as u32, (keep.len() / stride) as u32]);
                    out.indices.extend_from_slice(&keep);
                }
            }
        }
    }
    out
}

/// The list of cluster `[ix, iy, iz]` of `grid` in ascending light order (empty where it holds
/// no geometry), or `None` when it would hold at least 7/8 of the lights: shading the few
/// others too (they add what they add, exactly as unculled) is cheaper than reading an index
/// per light. With `relative`, the list of a relative tolerance instead: brightest bound
/// first, each index followed by its sum's bits, never `None`. `keep` and `left_out` are
/// scratch space.
fn cluster_list(
    grid: &Grid,
    lights: &[Reach],
    (cull_lux, relative): (f64, bool),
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
        let mut bound = if d2 > 0.0 { peak / d2 } else { f64::INFINITY };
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
    if relative {
        keep.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
        let mut words = vec![0; 2 * keep.len()];
        let mut rest = 0.0f64;
        for (k, &(b, i)) in keep.iter().enumerate().rev() {
            rest += b;
            words[2 * k] = i;
            // Rounded up, so the f32 never says less than the f64 sum.
            let r = rest as f32;
            let r = if f64::from(r) < rest { r.next_up() } else { r };
            words[2 * k + 1] = r.to_bits();
        }
        return Some(words);
    }
    if !keep.is_empty() && keep.len() * 8 >= lights.len() * 7 {
        return None;
    }
    keep.sort_unstable_by_key(|&(_, i)| i);
    Some(keep.iter().map(|&(_, i)| i).collect())
}

#[cfg(test)]
mod tests {
    use super::*;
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
                };
                (reach, peak)
            })
            .collect();
        v.push((
            Reach {
                position: DVec3::new(0.0, 2.0, 13.0),
                aim: DVec3::NEG_Y,
                candela: [3.0; PROFILE_BINS],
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
    fn lists_hold_every_light_whose_sphere_meets_the_cluster_and_leave_out_less_than_the_threshold()
    {
        let (cam, w, h) = camera();
        let grid = Grid::new(cam.view_proj(w, h), floor_box()).expect("a perspective");
        let with_peaks = lights();
        let lights: Vec<Reach> = with_peaks.iter().map(|l| l.0).collect();
        let cull = 0.1;
        let a = assign(&grid, &lights, cull, false, usize::MAX);
        assert_eq!(a.ranges.len(), CLUSTER_COUNT);
        assert_eq!(a.overflowed, 0);
        let [nx, ny, nz] = CLUSTER_DIMS;
        let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
        let mut listed_total = 0usize;
        for iz in 0..nz {
            for iy in 0..ny {
                for ix in 0..nx {
                    let k = ((iz * ny + iy) * nx + ix) as usize;
                    let [off, n] = a.ranges[k];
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

    #[test]
    fn relative_lists_hold_the_same_lights_brightest_first_with_sums_that_bound_their_rest() {
        let (cam, w, h) = camera();
        let grid = Grid::new(cam.view_proj(w, h), floor_box()).unwrap();
        let with_peaks = lights();
        let lights: Vec<Reach> = with_peaks.iter().map(|l| l.0).collect();
        let exact = assign(&grid, &lights, 0.1, false, usize::MAX);
        let rel = assign(&grid, &lights, 0.1, true, usize::MAX);
        assert_eq!(rel.dense, 0, "never the every-light path for being dense");
        let (scene_lo, scene_hi) = floor_box();
        let mut rng = Rng(0x2545_F491_4F6C_DD1D);
        let mut checked = 0;
        for (k, (&[off, n], &[eoff, en])) in rel.ranges.iter().zip(&exact.ranges).enumerate() {
            assert_ne!(n, ALL_LIGHTS);
            let words = &rel.indices[off as usize..(off + 2 * n) as usize];
            let listed: Vec<u32> = words.iter().step_by(2).copied().collect();
            let sums: Vec<f64> = words
                .iter()
                .skip(1)
                .step_by(2)
                .map(|b| f64::from(f32::from_bits(*b)))
                .collect();
            // The same lights as the exact list (all of them where that one is dense).
            let mut sorted = listed.clone();
            sorted.sort_unstable();
            if en == ALL_LIGHTS {
                assert!(8 * sorted.len() >= 7 * lights.len(), "cluster {k}");
            } else {
                let e = &exact.indices[eoff as usize..(eoff + en) as usize];
                assert_eq!(sorted, e, "cluster {k}");
            }
            // Sums never grow along the list, and each is at least what the lights from there
            // on can add at points of the cluster (the hand bound `most_lux`).
            assert!(
                sums.windows(2).all(|p| p[0] >= p[1]),
                "cluster {k}: {sums:?}"
            );
            let (iz, rest) = (k as u32 / (CLUSTER_DIMS[0] * CLUSTER_DIMS[1]), k as u32);
            let (iy, ix) = (
                (rest / CLUSTER_DIMS[0]) % CLUSTER_DIMS[1],
                rest % CLUSTER_DIMS[0],
            );
            let (lo, hi) = grid.cluster_box(ix, iy, iz);
            let (lo, hi) = (lo.max(scene_lo), hi.min(scene_hi));
            if listed.is_empty() || !lo.cmple(hi).all() {
                continue;
            }
            for _ in 0..4 {
                let t = DVec3::new(rng.next(), rng.next(), rng.next());
                let p = lo + (hi - lo) * t;
                for (j, &sum) in sums.iter().enumerate() {
                    let most: f64 = listed[j..]
                        .iter()
                        .map(|&i| {
                            let (l, peak) = &with_peaks[i as usize];
                            most_lux(i as usize, l, *peak, p)
                        })
                        .sum();
                    assert!(
                        most <= sum * (1.0 + 1e-6),
                        "cluster {k} at {j}: {most} > {sum}"
                    );
                }
                checked += 1;
            }
        }
        assert!(checked > 100, "{checked} points checked");
    }

    #[test]
    fn a_zero_or_overflowing_budget_and_odd_matrices_fall_back_to_every_light() {
        let (cam, w, h) = camera();
        let grid = Grid::new(cam.view_proj(w, h), floor_box()).unwrap();
        let lights: Vec<Reach> = lights().iter().map(|l| l.0).collect();
        // Room for 100 indices: the clusters past it shade every light.
        let a = assign(&grid, &lights, 0.1, false, 100);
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
}
