//! Where the indirect irradiance lies on the scene's triangles: an [`IndirectMap`].
//!
//! Interreflections are computed on a grid finer than the scene's triangles (each triangle
//! cut into n² similar pieces by the points P(i, j) = a + (i/n)(b − a) + (j/n)(c − a)), but
//! the renderer draws the scene's own triangles: drawing the fine grid costs more on the GPU
//! than the light it carries (on lavapipe, 36,000 patches drew 1.4 × slower than their 1,432
//! triangles). So the fragment shader finds its grid cell from its barycentric coordinates
//! and interpolates the three grid points around it, exactly what drawing the fine grid
//! would have interpolated: a light map whose texels are the grid points.
//!
//! The light map ([`LightMap`]) gives each triangle a square of (n + 1)² texels, grid point
//! (i, j) at texel (x + i, y + j), front on layer 0 and back on layer 1: three texel loads per
//! fragment, and the triangle's square and n reach the fragment as flat varyings, so nothing
//! else is read per pixel (storage-buffer reads are what costs most per pixel on lavapipe).
//!
//! The values themselves ([`GpuScene::set_indirect`](super::GpuScene::set_indirect)) are one
//! front/back record pair per *welded* grid point (points of neighbouring triangles that share
//! position, material and plane share a value); the map says which pair each grid point reads.
//! Both are plain data: how they were computed is not the renderer's business.

use crate::error::Error;
use gonio_scene::indirect_map::{IndirectMap, grid_point, grid_points};

/// The light map's width in texels: within every adapter's limit (WebGPU guarantees 8,192).
pub(crate) const LIGHT_MAP_WIDTH: u32 = 2048;

/// An [`IndirectMap`] laid out as a texture: each triangle's square, and per texel the record
/// pair it shows.
#[derive(Debug, Clone)]
pub(crate) struct LightMap {
    pub(crate) width: u32,
    pub(crate) height: u32,
    /// Per triangle, for the vertex stage: x | y << 16, and n.
    pub(crate) headers: Vec<[u32; 2]>,
    /// Per texel (row-major), the record pair it shows; `u32::MAX` for none.
    texel_pair: Vec<u32>,
    pairs: u32,
}

impl LightMap {
    /// Lays `map` out for a mesh of `triangles` triangles, at most `max_height` rows; checks
    /// that it fits the mesh and its values.
    pub(crate) fn new(
        map: &IndirectMap,
        triangles: usize,
        max_height: u32,
    ) -> Result<LightMap, Error> {
        let invalid = |message: String| Error::Invalid {
            what: "indirect map".into(),
            message,
        };
        if map.triangles.len() != triangles {
            return Err(invalid(format!(
                "{} triangles mapped; the uploaded mesh has {triangles}",
                map.triangles.len()
            )));
        }
        for (t, &[first, n]) in map.triangles.iter().enumerate() {
            let end = u64::from(first) + grid_points(n);
            if n == 0 || end > map.points.len() as u64 {
                return Err(invalid(format!(
                    "triangle {t}: {n} cuts from point {first} reach past the {} points",
                    map.points.len()
                )));
            }
            if n + 1 > LIGHT_MAP_WIDTH {
                return Err(invalid(format!(
                    "triangle {t} is cut {n} times per edge; the light map holds at most {}",
                    LIGHT_MAP_WIDTH - 1
                )));
            }
        }
        if let Some(p) = map.points.iter().find(|&&p| p >= map.pairs) {
            return Err(invalid(format!(
                "a point reads record pair {p} of {}",
                map.pairs
            )));
        }
        // Shelves of squares, largest first, so that few texels are left empty.
        let mut order: Vec<usize> = (0..triangles).collect();
        order.sort_by_key(|&t| std::cmp::Reverse(map.triangles[t][1]));
        let mut origin = vec![(0u32, 0u32); triangles];
        let (mut x, mut y, mut row) = (0u32, 0u32, 0u32);
        for &t in &order {
            let side = map.triangles[t][1] + 1;
            if x + side > LIGHT_MAP_WIDTH {
                (x, y, row) = (0, y + row, 0);
            }
            origin[t] = (x, y);
            x += side;
            row = row.max(side);
        }
        let height = (y + row).max(1);
        if height > max_height || height >= 1 << 16 {
            return Err(invalid(format!(
                "the light map needs {height} rows of {LIGHT_MAP_WIDTH} texels; this adapter \
                 holds {max_height} (a larger [indirect] patch_size makes fewer)"
            )));
        }
        let mut texel_pair = vec![u32::MAX; (LIGHT_MAP_WIDTH * height) as usize];
        let mut headers = Vec::with_capacity(triangles);
        for (&[first, n], &(ox, oy)) in map.triangles.iter().zip(&origin) {
            headers.push([ox | oy << 16, n]);
            for j in 0..=n {
                for i in 0..=n - j {
                    let texel = (oy + j) * LIGHT_MAP_WIDTH + ox + i;
                    texel_pair[texel as usize] = map.points[(first + grid_point(n, i, j)) as usize];
                }
            }
        }
        Ok(LightMap {
            width: LIGHT_MAP_WIDTH,
            height,
            headers,
            texel_pair,
            pairs: map.pairs,
        })
    }

    /// Record pairs the values must hold.
    pub(crate) fn pairs(&self) -> u32 {
        self.pairs
    }

    /// The texels of both layers (front, then back) for `per_pair` (two records per pair,
    /// as many as [`LightMap::pairs`] says; the caller checked).
    pub(crate) fn texels(&self, per_pair: &[[f32; 4]]) -> Vec<[f32; 4]> {
        // A plain indexed loop: the renderer is built unoptimised in the dev profile, where
        // iterator adaptors cost several times more, and this runs on every dimmer change.
        let layer = self.texel_pair.len();
        let mut out = vec![[0.0f32; 4]; 2 * layer];
        if per_pair.len() < 2 * self.pairs as usize {
            return out;
        }
        for k in 0..layer {
            let p = self.texel_pair[k] as usize;
            if p != u32::MAX as usize {
                out[k] = per_pair[2 * p];
                out[layer + k] = per_pair[2 * p + 1];
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_grid_point_lands_on_its_texel_and_squares_do_not_overlap() {
        assert_eq!(grid_points(1), 3);
        assert_eq!(grid_points(2), 6);
        // Triangle 0 whole (3 points), triangle 1 cut twice (6 points), one welded pair
        // shared between them (pair 2 = triangle 0's corner c = triangle 1's point (0, 0)).
        let map = IndirectMap {
            triangles: vec![[0, 1], [3, 2]],
            points: vec![0, 1, 2, 2, 3, 4, 5, 6, 7],
            pairs: 8,
        };
        let lm = LightMap::new(&map, 2, 8192).unwrap();
        // Largest first: triangle 1's 3×3 square at x 0, triangle 0's 2×2 beside it.
        assert_eq!(lm.headers, vec![[3, 1], [0, 2]]);
        assert_eq!(lm.height, 3);
        let values: Vec<[f32; 4]> = (0..16).map(|k| [k as f32, 0.0, 0.0, 0.0]).collect();
        let texels = lm.texels(&values);
        let w = LIGHT_MAP_WIDTH as usize;
        let front = |x: usize, y: usize| texels[y * w + x][0];
        let back = |x: usize, y: usize| texels[3 * w + y * w + x][0];
        // Triangle 1: (i, j) = (0, 0) → pair 2, (1, 0) → 3, (2, 0) → 4, (0, 1) → 5,
        // (1, 1) → 6, (0, 2) → 7; records 2p (front) and 2p + 1 (back).
        for (x, y, p) in [
            (0, 0, 2),
            (1, 0, 3),
            (2, 0, 4),
            (0, 1, 5),
            (1, 1, 6),
            (0, 2, 7),
        ] {
            assert_eq!(front(x, y), 2.0 * p as f32, "({x}, {y})");
            assert_eq!(back(x, y), 2.0 * p as f32 + 1.0, "({x}, {y})");
        }
        // Triangle 0 at x 3: (0, 0) → 0, (1, 0) → 1, (0, 1) → 2; (1, 1) is off the grid.
        assert_eq!([front(3, 0), front(4, 0), front(3, 1)], [0.0, 2.0, 4.0]);
        assert_eq!(front(4, 1), 0.0);
    }

    #[test]
    fn a_map_that_does_not_fit_the_mesh_or_its_values_is_refused() {
        let map = IndirectMap {
            triangles: vec![[0, 2]],
            points: vec![0; 5],
            pairs: 1,
        };
        // Six points needed, five given.
        assert!(LightMap::new(&map, 1, 8192).is_err());
        let map = IndirectMap {
            triangles: vec![[0, 1]],
            points: vec![0, 1, 2],
            pairs: 2,
        };
        assert!(LightMap::new(&map, 1, 8192).is_err(), "pair 2 of 2");
        assert!(
            LightMap::new(&map, 2, 8192).is_err(),
            "two triangles, one mapped"
        );
        // 300 triangles cut 99 times need 300 squares of 100², 20 to a row: 15 rows of 100
        // texels.
        let map = IndirectMap {
            triangles: (0..300).map(|_| [0, 99]).collect(),
            points: vec![0; grid_points(99) as usize],
            pairs: 1,
        };
        assert!(LightMap::new(&map, 300, 1499).is_err());
        assert_eq!(LightMap::new(&map, 300, 1500).unwrap().height, 1500);
    }
}
