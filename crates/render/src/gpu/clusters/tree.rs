//! The light tree of a relative tolerance (after Walter et al., "Lightcuts", SIGGRAPH 2005):
//! lights grouped into nodes, each shaded as one of its lights (its representative) carrying
//! the node's intensity, and [`LightTree::cut`], the nodes one cluster of the view shades.
//!
//! **Nodes.** A node holds lights of one kind only: one LDT layer (or none), one aim and one
//! chromaticity (colour over its largest channel), so the lights' candela profiles are the
//! representative's times a number, and the node's profile, the sum of theirs, is the
//! representative's times its scale s = Σ cᵢ / c_rep (c the colour's largest channel, dimmer
//! included). So the node shaded as s × its representative sends the node's total intensity
//! from the representative's place in every channel. The orientation cone of a node is a
//! single direction (one aim); lights aimed apart are in trees of their own. Lights that are
//! off or send nothing are in no tree. Each group's tree is built top-down, halving the lights
//! at the median of the longest side of their box (ties by index), so it depends on the lights
//! alone and a view never changes it.
//!
//! **Representatives** are chosen bottom-up, deterministically, so the picture never flickers
//! between frames: of the two children's representatives the brighter, then the one nearer the
//! node's intensity-weighted centre, then the lower index.
//!
//! **Error bound.** Over a cluster's box B, the node's exact sum Σ cᵢ Iᵢ(θᵢ) Vᵢ cos εᵢ / dᵢ² and
//! its representative's s × c_rep I(θ_rep) V cos ε / d² both lie in [0, U], with U the node's
//! profile beyond the least polar angle from its box into B (a ball around both boxes' centres
//! of their two radii) over the least squared distance between the boxes (cos ε ≤ 1,
//! visibility ≤ 1): the difference is at most U. A leaf is exact (its error is 0).
//!
//! **The cut** starts at the roots and opens the merged node of the largest bound until the
//! merged nodes' bounds add up to at most `tolerance` × an estimate of the cluster's
//! illuminance (the cut's own, at the box's centre, with cos ε = 1 and no shadow, times
//! [`ESTIMATE_SHARE`]) plus the absolute share of the error the merging may spend. The estimate is only a guide: the fragment checks the cut against what
//! it actually gathers (see the module doc of `clusters`) and shades every light where the cut
//! was not fine enough for it.

use std::cmp::Ordering;
use std::collections::{BinaryHeap, HashMap};

use glam::DVec3;

use super::super::ldt_reach::{PROFILE_BINS, bin};
use super::grid::distance2;
use super::reach::Reach;

/// The share of the estimated illuminance the cut plans for. The estimate takes cos ε = 1 and
/// no shadow, several times what a floor under a grid of downlights gets; a cut planned for
/// too much light fails the fragment's check and costs every light there, one planned for too
/// little is longer than it need be. On the office floor's grids (lavapipe, an idle machine,
/// 2026-12-24; the cut frame ÷ the exact lists' in the same run) 0.05 gave 1.11 at 512 lights
/// and 1.19 at 2,048, against 1.36 and 1.43 for 0.2, which a shared machine's noise had made
/// look fastest before.
pub(crate) const ESTIMATE_SHARE: f64 = 0.05;

/// One node of the tree.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Node {
    /// The box of its lights' positions (lo, hi).
    pub lo: DVec3,
    pub hi: DVec3,
    /// Its lights' summed profile from the box's centre along their common aim.
    pub reach: Reach,
    /// Half the box's diagonal.
    pub radius: f64,
    /// The light it is shaded as.
    pub rep: u32,
    /// The factor on the representative's light: Σ cᵢ / c_rep (1 for a leaf).
    pub scale: f32,
    /// Its two children, `None` for a leaf (one light).
    pub children: Option<[u32; 2]>,
}

/// The light trees of one set of lights, one per kind of light.
#[derive(Debug, Clone, Default, PartialEq)]
pub(crate) struct LightTree {
    pub nodes: Vec<Node>,
    pub roots: Vec<u32>,
}

/// What makes two lights of one kind: their profile's shape (the LDT layer, −1 for the same in
/// every direction), the bits of their aim and of their chromaticity; or, for a light whose
/// bound is not finite (a layer without a profile), its own index, alone in a tree.
type Kind = (i64, [u32; 3], [u32; 3]);

/// A cut entry's bound in a max-heap, ties by node (deterministic).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Open(f64, u32);
impl Eq for Open {}
impl PartialOrd for Open {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Open {
    fn cmp(&self, other: &Self) -> Ordering {
        self.0.total_cmp(&other.0).then(other.1.cmp(&self.1))
    }
}

/// The cut of one cluster.
#[derive(Debug, Clone, Default, PartialEq)]
pub(crate) struct Cut {
    /// (node, its bound over the cluster), leaves first, then merged nodes by falling bound.
    pub entries: Vec<(u32, f64)>,
}

impl LightTree {
    /// The trees of `lights`: their [`Reach`] and, per light, its profile's `shape` (the LDT
    /// layer, −1 for the same in every direction), the colour's chromaticity `chroma` (colour
    /// over its largest channel) and that largest channel `c`.
    pub fn new(lights: &[Reach], shape: &[i32], chroma: &[[f32; 3]], c: &[f64]) -> LightTree {
        let mut kinds: HashMap<Kind, Vec<u32>> = HashMap::new();
        let mut order: Vec<Kind> = Vec::new();
        for (i, l) in lights.iter().enumerate() {
            let (peak, ci) = (l.peak(), c[i]);
            if peak.is_nan() || peak <= 0.0 {
                continue;
            }
            let key = if peak.is_finite() && ci > 0.0 && ci.is_finite() {
                (
                    i64::from(shape[i]),
                    l.aim.as_vec3().to_array().map(f32::to_bits),
                    chroma[i].map(f32::to_bits),
                )
            } else {
                (-2 - i as i64, [0; 3], [0; 3])
            };
            kinds
                .entry(key)
                .or_insert_with(|| {
                    order.push(key);
                    Vec::new()
                })
                .push(i as u32);
        }
        let mut tree = LightTree::default();
        for key in order {
            let mut members = kinds.remove(&key).unwrap_or_default();
            let root = tree.build(lights, c, &mut members);
            tree.roots.push(root);
        }
        tree
    }

    /// Builds the node of `members` (not empty) and its subtree; returns its index.
    fn build(&mut self, lights: &[Reach], c: &[f64], members: &mut [u32]) -> u32 {
        let pos = |i: u32| lights[i as usize].position;
        if let [i] = *members {
            let l = lights[i as usize];
            self.nodes.push(Node {
                lo: l.position,
                hi: l.position,
                reach: l,
                radius: 0.0,
                rep: i,
                scale: 1.0,
                children: None,
            });
            return (self.nodes.len() - 1) as u32;
        }
        let (lo, hi) = members.iter().fold(
            (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
            |(lo, hi), &i| (lo.min(pos(i)), hi.max(pos(i))),
        );
        let ext = hi - lo;
        let axis = if ext.x >= ext.y && ext.x >= ext.z {
            0
        } else if ext.y >= ext.z {
            1
        } else {
            2
        };
        members.sort_by(|&a, &b| pos(a)[axis].total_cmp(&pos(b)[axis]).then(a.cmp(&b)));
        let half = members.len() / 2;
        let (left, right) = members.split_at_mut(half);
        let a = self.build(lights, c, left);
        let b = self.build(lights, c, right);
        let total: f64 = members.iter().map(|&i| c[i as usize]).sum();
        let centroid = members
            .iter()
            .map(|&i| pos(i) * c[i as usize])
            .sum::<DVec3>()
            / total;
        let (ra, rb) = (self.nodes[a as usize].rep, self.nodes[b as usize].rep);
        let key = |r: u32| {
            (
                std::cmp::Reverse(OrdF(c[r as usize])),
                OrdF(pos(r).distance_squared(centroid)),
                r,
            )
        };
        let rep = if key(ra) <= key(rb) { ra } else { rb };
        let mut candela = [0.0f32; PROFILE_BINS];
        for (j, v) in candela.iter_mut().enumerate() {
            // Summed in f64 and rounded up, so the node's profile never says less than its
            // lights' together.
            let s: f64 = members
                .iter()
                .map(|&i| f64::from(lights[i as usize].candela[j]))
                .sum();
            let r = s as f32;
            *v = if f64::from(r) < s { r.next_up() } else { r };
        }
        let centre = (lo + hi) * 0.5;
        self.nodes.push(Node {
            lo,
            hi,
            reach: Reach {
                position: centre,
                aim: lights[rep as usize].aim,
                candela,
                spread: members
                    .iter()
                    .map(|&i| lights[i as usize].spread)
                    .fold(0.0, f64::max),
            },
            radius: ext.length() * 0.5,
            rep,
            scale: (total / c[rep as usize]) as f32,
            children: Some([a, b]),
        });
        (self.nodes.len() - 1) as u32
    }

    /// The most node `n` (and its representative, scaled) can add anywhere in `aabb`, whose
    /// centre and half diagonal are `centre` and `radius`.
    pub fn bound(&self, n: u32, aabb: (DVec3, DVec3), centre: DVec3, radius: f64) -> f64 {
        let node = &self.nodes[n as usize];
        let d2 = if node.children.is_none() {
            distance2(node.lo, aabb)
        } else {
            box_distance2((node.lo, node.hi), aabb)
        };
        node.reach.bound(d2, centre, radius + node.radius)
    }

    /// The estimated illuminance of node `n` at `centre`: its profile towards it over the
    /// squared distance, cos ε = 1, no shadow (0 where the centre is inside its box).
    fn estimate(&self, n: u32, centre: DVec3) -> f64 {
        let node = &self.nodes[n as usize];
        let v = centre - node.reach.position;
        let d2 = v.length_squared().max(node.radius * node.radius);
        if d2 <= 0.0 {
            return 0.0;
        }
        let cos = v.dot(node.reach.aim) / v.length().max(1e-12);
        f64::from(node.reach.candela[bin(cos)]) / d2
    }

    /// The cut for the cluster of box `aabb` at relative `tolerance`: every node with a
    /// bound above zero, merged nodes opened largest bound first until their bounds add up to
    /// at most `tolerance` × the estimate + `lux`; `None` once it would hold more than `most`
    /// entries.
    pub fn cut(
        &self,
        aabb: (DVec3, DVec3),
        (tolerance, lux): (f64, f64),
        most: usize,
    ) -> Option<Cut> {
        let centre = (aabb.0 + aabb.1) * 0.5;
        let radius = (aabb.1 - aabb.0).length() * 0.5;
        let mut cut = Cut::default();
        let mut open: BinaryHeap<Open> = BinaryHeap::new();
        // The merged nodes' finite bounds summed, and how many are infinite (a box that meets
        // the cluster's): kept apart so that opening one never leaves ∞ − ∞.
        let (mut err, mut infinite, mut estimate) = (0.0f64, 0usize, 0.0f64);
        let add =
            |n: u32, cut: &mut Cut, open: &mut BinaryHeap<Open>, sums: (&mut f64, &mut usize)| {
                let b = self.bound(n, aabb, centre, radius);
                if b.is_nan() || b <= 0.0 {
                    return 0.0;
                }
                let node = &self.nodes[n as usize];
                if node.children.is_some() {
                    open.push(Open(b, n));
                    if b.is_finite() {
                        *sums.0 += b;
                    } else {
                        *sums.1 += 1;
                    }
                } else {
                    cut.entries.push((n, b));
                }
                self.estimate(n, centre)
            };
        for &r in &self.roots {
            estimate += add(r, &mut cut, &mut open, (&mut err, &mut infinite));
        }
        while let Some(&Open(b, n)) = open.peek() {
            if infinite == 0 && err <= tolerance * ESTIMATE_SHARE * estimate + lux {
                break;
            }
            open.pop();
            if b.is_finite() {
                err -= b;
            } else {
                infinite -= 1;
            }
            estimate -= self.estimate(n, centre);
            if let Some(children) = self.nodes[n as usize].children {
                for ch in children {
                    estimate += add(ch, &mut cut, &mut open, (&mut err, &mut infinite));
                }
            }
            if cut.entries.len() + open.len() > most {
                return None;
            }
            // The running sums lose nothing that matters, but keep them from drifting below 0.
            err = err.max(0.0);
            estimate = estimate.max(0.0);
        }
        cut.entries.extend(
            open.into_sorted_vec()
                .into_iter()
                .rev()
                .map(|Open(b, n)| (n, b)),
        );
        Some(cut)
    }
}

/// An f64 ordered by `total_cmp`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct OrdF(f64);
impl Eq for OrdF {}
impl PartialOrd for OrdF {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for OrdF {
    fn cmp(&self, other: &Self) -> Ordering {
        self.0.total_cmp(&other.0)
    }
}

/// Squared distance between the boxes `a` and `b` (0 where they meet).
fn box_distance2(a: (DVec3, DVec3), b: (DVec3, DVec3)) -> f64 {
    let d = (b.0 - a.1).max(a.0 - b.1).max(DVec3::ZERO);
    d.length_squared()
}
