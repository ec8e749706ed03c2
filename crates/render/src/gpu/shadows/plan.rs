//! The atlas plan: how large each light's faces are within the budget, and where each face's
//! tile lies (largest first, Morton order within a page, page after page).

use super::{MIN_FACE_SIZE, NAMES_LISTED, PAGE_SIZE, ShadowSettings};

/// Where a light's six faces lie: tiles of `size²` texels, face f at texel `offset + f·size²`
/// of the atlas counted page after page, in Morton order within a page.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Placement {
    /// Side of each face, texels.
    pub size: u32,
    /// The first face's first texel in the atlas's order.
    pub offset: u64,
}

/// One face's tile: the page (array layer) and its top-left texel.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Tile {
    /// Array layer.
    pub page: u32,
    /// Left column, texels.
    pub x: u32,
    /// Top row, texels.
    pub y: u32,
    /// Side, texels.
    pub size: u32,
}

/// The atlas for a set of lights: its page size and count, each light's tiles, and the lights
/// the budget left unshadowed.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    /// Side of a page, texels.
    pub page: u32,
    /// Pages used (at least one, so the binding always exists).
    pub pages: u32,
    /// Per light: its faces' place, `None` for a light without a shadow.
    pub placements: Vec<Option<Placement>>,
    /// Shadowed lights the budget could not hold, least important last.
    pub dropped: Vec<usize>,
    /// The budget, MiB, that would hold every shadowed light at [`MIN_FACE_SIZE`] (or the
    /// smallest size asked for); 0 when nothing was dropped.
    pub budget_mb_for_all: u64,
    /// Lights that asked for a shadow.
    pub shadowed: usize,
    /// The face size asked for, after rounding to a power of two and to the page.
    pub top: u32,
}

/// Texels of the six faces of one light at `size`.
fn cube_texels(size: u32) -> u64 {
    6 * u64::from(size) * u64::from(size)
}

/// The largest power of two ≤ `n` (1 for 0).
fn floor_pow2(n: u32) -> u32 {
    if n == 0 {
        1
    } else {
        1 << (31 - n.leading_zeros())
    }
}

/// Page side and the most pages a budget of `budget_bytes` allows on an adapter whose textures
/// are at most `max_dim` wide and `max_layers` deep, for faces of at most `top` texels.
fn pages_for(top: u32, budget_bytes: u64, max_dim: u32, max_layers: u32) -> (u32, u64) {
    let mut page = PAGE_SIZE.max(top).min(floor_pow2(max_dim));
    // A budget below one page: a smaller page (faces larger than it are then halved).
    while page > 16 && u64::from(page) * u64::from(page) * 4 > budget_bytes {
        page /= 2;
    }
    let pages = (budget_bytes / (u64::from(page) * u64::from(page) * 4)).min(u64::from(max_layers));
    (page, pages)
}

/// The atlas for lights `shadowed[i]` (casts a shadow) of importance `importance[i]` (peak
/// candela; larger is more important, ties go to the earlier light), within `settings`, on an
/// adapter whose 2D textures are at most `max_dim` texels wide and `max_layers` layers deep.
pub fn plan(
    settings: ShadowSettings,
    shadowed: &[bool],
    importance: &[f64],
    max_dim: u32,
    max_layers: u32,
) -> Plan {
    let asked = floor_pow2(settings.size.clamp(16, 8192));
    let (page, pages_max) = pages_for(asked, settings.budget_bytes, max_dim, max_layers);
    let top = asked.min(page);
    let floor = MIN_FACE_SIZE.min(top);
    let capacity = pages_max * u64::from(page) * u64::from(page);
    let weight = |i: usize| {
        let w = importance.get(i).copied().unwrap_or(0.0);
        if w.is_nan() { 0.0 } else { w }
    };
    let mut order: Vec<usize> = (0..shadowed.len()).filter(|&i| shadowed[i]).collect();
    order.sort_by(|&a, &b| weight(b).total_cmp(&weight(a)).then(a.cmp(&b)));
    let kept = order
        .len()
        .min(usize::try_from(capacity / cube_texels(floor)).unwrap_or(usize::MAX));
    let dropped = order.split_off(kept);
    // Everyone at the top size, then halve from the least important up, pass after pass, until
    // the maps fit: the sizes never grow with rank, and two neighbouring sizes at most remain.
    let mut sizes = vec![top; order.len()];
    let mut total = order.len() as u64 * cube_texels(top);
    let mut i = order.len();
    while total > capacity {
        if i == 0 {
            i = order.len();
        }
        i -= 1;
        if sizes[i] > floor {
            total -= cube_texels(sizes[i]) - cube_texels(sizes[i] / 2);
            sizes[i] /= 2;
        }
    }
    // Largest first, one after the other: every offset is then a multiple of the tile's area, so
    // no tile straddles a page and powers of two leave no gap. Among equal sizes in the lights'
    // order, not their rank: a light added at the end of the list then leaves every other
    // light's tiles, and the faces rendered into them, where they were.
    let mut placed: Vec<(usize, u32)> = order.iter().copied().zip(sizes.iter().copied()).collect();
    placed.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(&b.0)));
    let mut placements = vec![None; shadowed.len()];
    let mut offset = 0;
    for &(light, size) in &placed {
        placements[light] = Some(Placement { size, offset });
        offset += cube_texels(size);
    }
    let page_texels = u64::from(page) * u64::from(page);
    let budget_mb_for_all = if dropped.is_empty() {
        0
    } else {
        let need = (order.len() + dropped.len()) as u64 * cube_texels(floor);
        let mut mb = (need * 4).div_ceil(1 << 20);
        // The page rounding: the first budget whose pages hold them all.
        loop {
            let (p, n) = pages_for(asked, mb << 20, max_dim, max_layers);
            if n * u64::from(p) * u64::from(p) >= need || n == u64::from(max_layers) {
                break mb;
            }
            mb += 1;
        }
    };
    Plan {
        page,
        pages: u32::try_from(offset.div_ceil(page_texels).max(1)).unwrap_or(u32::MAX),
        placements,
        dropped,
        budget_mb_for_all,
        shadowed: shadowed.iter().filter(|&&s| s).count(),
        top,
    }
}

/// The x (even bits) and y (odd bits) of Morton index `m`.
fn morton(m: u64) -> (u32, u32) {
    let compact = |mut v: u64| {
        v &= 0x5555_5555_5555_5555;
        v = (v | (v >> 1)) & 0x3333_3333_3333_3333;
        v = (v | (v >> 2)) & 0x0F0F_0F0F_0F0F_0F0F;
        v = (v | (v >> 4)) & 0x00FF_00FF_00FF_00FF;
        v = (v | (v >> 8)) & 0x0000_FFFF_0000_FFFF;
        v = (v | (v >> 16)) & 0x0000_0000_FFFF_FFFF;
        v as u32
    };
    (compact(m), compact(m >> 1))
}

impl Plan {
    /// The tile of face `face` of a light placed at `p`.
    pub fn tile(&self, p: Placement, face: usize) -> Tile {
        let page_texels = u64::from(self.page) * u64::from(self.page);
        let area = u64::from(p.size) * u64::from(p.size);
        let at = p.offset + face as u64 * area;
        let (x, y) = morton((at % page_texels) / area);
        Tile {
            page: (at / page_texels) as u32,
            x: x * p.size,
            y: y * p.size,
            size: p.size,
        }
    }

    /// Each light's face size, 0 for a light without a shadow.
    pub fn sizes(&self) -> Vec<u32> {
        self.placements
            .iter()
            .map(|p| p.map_or(0, |p| p.size))
            .collect()
    }

    /// The largest face of any light (the size asked for when no light has one).
    pub fn largest(&self) -> u32 {
        self.placements
            .iter()
            .flatten()
            .map(|p| p.size)
            .max()
            .unwrap_or(self.top)
    }

    /// Bytes the atlas takes.
    pub fn bytes(&self) -> u64 {
        u64::from(self.pages) * u64::from(self.page) * u64::from(self.page) * 4
    }

    /// What the user should know when the budget left lights unshadowed: how many, which ones
    /// (`name(i)` for light i; the first [`NAMES_LISTED`]), and the key that raises it.
    pub fn warning(&self, budget_mb: u64, name: impl Fn(usize) -> String) -> Option<String> {
        if self.dropped.is_empty() {
            return None;
        }
        let mut names: Vec<String> = self
            .dropped
            .iter()
            .take(NAMES_LISTED)
            .map(|&i| format!("\"{}\"", name(i)))
            .collect();
        if self.dropped.len() > NAMES_LISTED {
            names.push(format!("and {} more", self.dropped.len() - NAMES_LISTED));
        }
        let floor = MIN_FACE_SIZE.min(self.top);
        Some(format!(
            "{} of {} shadowed lights cast no shadow: shadow_budget_mb = {budget_mb} holds {} \
             at {floor}² faces, the smallest (the least important by peak intensity go \
             unshadowed: {}); raise `[render] shadow_budget_mb` to {} for all of them, or set \
             `shadows = false` on lights that need none",
            self.dropped.len(),
            self.shadowed,
            self.shadowed - self.dropped.len(),
            names.join(", "),
            self.budget_mb_for_all
        ))
    }

    /// The cube records the shader reads (`shadow_cubes` in `shadow_atlas.wgsl`): one per
    /// slot, slot k for light `slots[k]`: log2 of its face size in the top 4 bits and the index
    /// of its first face among tiles of that size (offset / size²) in the low 28, from which
    /// [`Plan::tile`]'s arithmetic finds each face; one zero record when there are none.
    pub(super) fn records(&self, slots: &[usize]) -> Vec<u32> {
        let mut records: Vec<u32> = slots
            .iter()
            .filter_map(|&l| self.placements[l])
            .map(|p| {
                let index = p.offset / (u64::from(p.size) * u64::from(p.size));
                // Faces are 16…8192 texels wide, and the largest budget (64 GiB, 2^34 texels)
                // holds 2^26 tiles of the smallest, 16².
                debug_assert!(p.size.is_power_of_two() && index < 1 << 28);
                (p.size.trailing_zeros() << 28) | index as u32
            })
            .collect();
        if records.is_empty() {
            records.push(0);
        }
        records
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// lavapipe's limits: 16384² textures, 2048 layers.
    fn plan_of(size: u32, mb: u64, importance: &[f64]) -> Plan {
        let settings = ShadowSettings {
            size,
            budget_bytes: mb << 20,
        };
        plan(
            settings,
            &vec![true; importance.len()],
            importance,
            16384,
            2048,
        )
    }

    #[test]
    fn the_budget_halves_the_least_important_lights_first() {
        // 8 cubes at 1024² take 8 · 6 · 4 MiB = 192 MiB: all fit at the size asked for.
        let p = plan_of(1024, 192, &[1.0; 8]);
        assert_eq!(p.sizes(), vec![1024; 8]);
        assert_eq!(p.bytes(), 192 << 20);
        // 256 equal lights in 512 MiB (32 pages of 2048², 2^27 texels): at 512² they would take
        // 256 · 1.5 Mi texels = 384 Mi; halving the last x to 256² saves 1.125 Mi each, and
        // 384 − 1.125·x ≤ 128 first holds at x = 228. Ties go to the earlier light.
        let p = plan_of(1024, 512, &[1.0; 256]);
        let want: Vec<u32> = (0..256).map(|i| if i < 28 { 512 } else { 256 }).collect();
        assert_eq!(p.sizes(), want);
        assert!(p.dropped.is_empty() && p.pages == 32, "{} pages", p.pages);
        // Importance decides, not the order: the brightest light keeps the largest map.
        let p = plan_of(1024, 16, &[100.0, 3000.0, 200.0]);
        // One 2048² page (4 Mi texels): all at 512² is 4.5 Mi, the weakest (light 0) at 256²
        // makes it 3.375 Mi.
        assert_eq!(p.sizes(), vec![256, 512, 512]);
        let p = plan_of(1024, 16, &[100.0, 3000.0, 50.0, 200.0]);
        // 6 Mi at 512²; then the weakest two halve (lights 2, 0): 6 − 2 · 1.125 = 3.75 Mi.
        assert_eq!(p.sizes(), vec![256, 512, 256, 512]);
        // A size that is not a power of two is rounded down to one.
        assert_eq!(plan_of(1000, 512, &[1.0]).sizes(), vec![512]);
    }

    #[test]
    fn a_light_added_at_the_end_leaves_every_other_lights_tiles_where_they_were() {
        // Room for all at 1024²: the new light, the brightest, does not push the others along.
        let before = plan_of(1024, 192, &[1.0, 3.0, 2.0]);
        let after = plan_of(1024, 192, &[1.0, 3.0, 2.0, 5.0]);
        assert_eq!(&after.placements[..3], &before.placements[..]);
        // Offsets 0, 1, 2 cubes of 6 · 1024² texels in the lights' order, the new one fourth.
        let cube = 6 * 1024 * 1024;
        let offsets: Vec<u64> = after.placements.iter().map(|p| p.unwrap().offset).collect();
        assert_eq!(offsets, [0, cube, 2 * cube, 3 * cube]);
    }

    #[test]
    fn faces_pack_page_after_page_in_morton_order() {
        // 12 MiB: pages of 1024² (4 MiB, as 2048² would not fit), three of them (3 Mi texels).
        // Sizes 512, 256, 256 (4.5 Mi at 512²; halving the last two gives 2.25 Mi).
        let p = plan_of(1024, 12, &[3.0, 2.0, 1.0]);
        assert_eq!((p.page, p.sizes()), (1024, vec![512, 256, 256]));
        assert_eq!(p.pages, 3, "2.25 Mi texels on 1 Mi pages");
        let t = |l: usize, f: usize| {
            let t = p.tile(p.placements[l].unwrap(), f);
            (t.page, t.x, t.y, t.size)
        };
        // Light 0: four 512² tiles fill page 0 in Z order, faces 4 and 5 start page 1.
        assert_eq!(t(0, 0), (0, 0, 0, 512));
        assert_eq!(t(0, 1), (0, 512, 0, 512));
        assert_eq!(t(0, 2), (0, 0, 512, 512));
        assert_eq!(t(0, 3), (0, 512, 512, 512));
        assert_eq!(t(0, 4), (1, 0, 0, 512));
        assert_eq!(t(0, 5), (1, 512, 0, 512));
        // Light 1 at 1.5 Mi: page 1, 256² tile 8 (binary 1000: x = 0, y = 2).
        assert_eq!(t(1, 0), (1, 0, 512, 256));
        assert_eq!(t(1, 1), (1, 256, 512, 256));
        // Light 2 at 1.875 Mi: tile 14 (1110: x = 2, y = 3), its third face opens page 2.
        assert_eq!(t(2, 0), (1, 512, 768, 256));
        assert_eq!(t(2, 1), (1, 768, 768, 256));
        assert_eq!(t(2, 2), (2, 0, 0, 256));
    }

    #[test]
    fn no_two_tiles_overlap_and_every_tile_is_inside_its_page() {
        // A mix of sizes over several pages: 300 lights of varied importance in 40 MiB.
        let importance: Vec<f64> = (0..300).map(|i| ((i * 37) % 101) as f64).collect();
        let p = plan_of(1024, 40, &importance);
        let sizes = p.sizes();
        assert!(sizes.iter().any(|&s| s != sizes[0]), "{sizes:?}");
        let tiles: Vec<Tile> = p
            .placements
            .iter()
            .flatten()
            .flat_map(|&pl| (0..6).map(move |f| (pl, f)))
            .map(|(pl, f)| p.tile(pl, f))
            .collect();
        assert_eq!(tiles.len(), 6 * 300);
        for (a, t) in tiles.iter().enumerate() {
            assert!(t.page < p.pages && t.x + t.size <= p.page && t.y + t.size <= p.page);
            for u in &tiles[a + 1..] {
                let apart = t.page != u.page
                    || t.x + t.size <= u.x
                    || u.x + u.size <= t.x
                    || t.y + t.size <= u.y
                    || u.y + u.size <= t.y;
                assert!(apart, "{t:?} overlaps {u:?}");
            }
        }
        assert!(p.bytes() <= 40 << 20);
    }

    #[test]
    fn a_budget_too_small_for_all_drops_the_least_important_and_says_which() {
        // 1 MiB: one 512² page, 262,144 texels; a light at 64² takes 24,576: ten fit.
        let importance: Vec<f64> = (0..16).map(|i| 100.0 + i as f64).collect();
        let p = plan_of(1024, 1, &importance);
        assert_eq!(p.sizes().iter().filter(|&&s| s == 64).count(), 10);
        // The six weakest (lights 0..5) go, weakest last.
        assert_eq!(p.dropped, vec![5, 4, 3, 2, 1, 0]);
        // 16 · 24,576 texels = 1.5 MiB, on two 512² pages: 2 MiB.
        assert_eq!(p.budget_mb_for_all, 2);
        let w = p.warning(1, |i| format!("l{i}")).unwrap();
        assert!(
            w.starts_with("6 of 16 shadowed lights cast no shadow"),
            "{w}"
        );
        assert!(
            w.contains("\"l5\", \"l4\", \"l3\", \"l2\", \"l1\", \"l0\""),
            "{w}"
        );
        assert!(w.contains("`[render] shadow_budget_mb` to 2"), "{w}");
        assert!(!w.contains("l6"), "{w}");
        // A long list is cut after eight names.
        let p = plan_of(1024, 1, &[1.0; 30]);
        let w = p.warning(1, |i| format!("l{i}")).unwrap();
        assert!(w.contains("\"l10\"") && w.contains("and 12 more"), "{w}");
        assert!(!w.contains("\"l18\""), "{w}");
        // Enough budget: no warning.
        assert!(
            plan_of(1024, 2, &[1.0; 16])
                .warning(2, |i| i.to_string())
                .is_none()
        );
    }
}
