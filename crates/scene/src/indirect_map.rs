//! Where interreflected light lies on the scene's triangles: an [`IndirectMap`].
//!
//! Interreflections are computed on a grid finer than the scene's triangles (each triangle cut
//! into n² similar pieces by the points P(i, j) = a + (i/n)(b − a) + (j/n)(c − a)), while the
//! renderer draws the scene's own triangles and interpolates the grid points around each
//! fragment. The map says, per triangle, its n and which value record each grid point reads.
//! It is plain data: `gonio-radiosity` makes it, `gonio-render` lays it out as a light map.

/// The grid points of triangle with `n` cuts per edge: (n + 1)(n + 2)/2.
pub fn grid_points(n: u32) -> u64 {
    let n = u64::from(n);
    (n + 1) * (n + 2) / 2
}

/// How the indirect values lie on the triangles of the uploaded mesh.
///
/// The mesh must be drawn unshared: vertex 3t + k is corner k of triangle t, and the index
/// buffer is 0, 1, 2, …, so the vertex stage knows each corner's triangle and barycentrics
/// from its index alone (`gonio-radiosity`'s `Indirect::mesh` is such a mesh).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct IndirectMap {
    /// Per triangle: its first entry in `points`, and its cuts per edge n (≥ 1). Grid point
    /// (i, j), i + j ≤ n, is entry first + j(n + 1) − j(j − 1)/2 + i.
    pub triangles: Vec<[u32; 2]>,
    /// Per grid point: the record pair (front, back) of the values it reads.
    pub points: Vec<u32>,
    /// How many record pairs the values hold.
    pub pairs: u32,
}

/// Grid point (i, j)'s index among its triangle's points.
pub fn grid_point(n: u32, i: u32, j: u32) -> u32 {
    j * (n + 1) - j * j.saturating_sub(1) / 2 + i
}
