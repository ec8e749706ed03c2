// Luminaires with size: the luminous opening as an area source near the luminaire, and the
// soft shadow it throws. The same rule as gonio-raycast's area.rs (what `gonio calc` computes):
// nearer a point than five times the opening's size the luminaire is no point, so its opening
// is cut into cells sharing the distribution (each cell a point source with I in its own
// direction to the point, times its share of the area); beyond, the point source, exactly as
// for a light without an opening. The cells are a fixed grid (their centres), as fine as the
// point needs: no cell larger than AREA_CELL_RATIO times the distance to the opening. So the
// pattern is deterministic: nothing moves between frames.
//
// Flat openings (a rectangle, a line when its width is 0, an ellipse or disc) share the light
// by area, on either side. A solid (a box with luminous sides, an ellipsoid or sphere, a
// cylinder along any axis; its shape code in `Light.opening.z`, see gpu/lights.rs) is taken
// closed, as calc takes it: the luminance is uniform over what one sees of it from a direction
// d, L(d) = I(d) / A⊥(d), so a cell of vector area a gives I(d) · max(0, a · d) / A⊥(d) towards
// d and each face radiates from its own side. The soft shadows' taps lie on the cross-section
// across S (a box's rectangle, a cylinder's or sphere's disc), as for a flat opening.
//
// Shadows (percentage-closer soft shadows from the light's cube): a blocker search through the
// cube from the opening's centre finds the mean depth z_b (along S) of what lies between the
// point and the opening; each of a fixed set of taps over the opening then asks whether the segment from
// the tap to the point is blocked where it crosses that depth (the cube seen from the centre in
// that direction holds something nearer than halfway to the receiver's plane). The fraction of
// clear taps dims the cells' sum, so the penumbra is as wide as similar triangles make it; each
// pixel shifts the taps within their cells by its own fixed offset (`frag_xy`), so the taps'
// steps dither into a ramp rather than bands.

// 1: flat openings shaded as area sources; 2: solids too. 0: no area code at all (the forward
// pass draws the triangles near an opening with 1 or 2, every other with 0; pass/forward.rs).
override AREA: u32 = 0u;

// No cell larger than this fraction of its distance to the point shaded: the five-times rule
// itself; its sum stays within 1 % of calc's finer cells (the renderer-vs-calc test).
const AREA_CELL_RATIO: f32 = 0.2;
// Cells along each side, at most (a point touching the opening would ask for any number).
const AREA_MAX_CELLS: f32 = 12.0;
// Beyond this many times the opening's size (the diagonal, as calc measures it) from its
// centre a luminaire is a point.
const AREA_FIVE_TIMES: f32 = 5.0;
// Shadow taps over the opening: about this many in all, spread by its aspect (16 along a
// strip, 4 × 4 over a square panel).
const AREA_SHADOW_TAPS: f32 = 16.0;

// At most this many area sources per fragment: the lights nearer than five sizes of their
// opening, which `gather` (forward.wgsl) lists instead of shading them as points. A fragment
// near more openings than this (a ceiling of panels seen from under it) shades the rest as
// points.
const AREA_MAX_NEAR: u32 = 16u;

// The near lights `gather` listed for this fragment: (light index, scale's bits).
var<private> near_lights: array<vec2<u32>, AREA_MAX_NEAR>;
var<private> near_count: u32;

// The fragment's framebuffer position (fs_main sets it): the soft shadow's taps are shifted
// within their cells by a fixed pattern per pixel (interleaved gradient noise, Jimenez 2014),
// so the taps' steps across a penumbra dither into a smooth ramp. It never moves between
// frames of a still view.
var<private> frag_xy: vec2<f32>;

// Two fixed offsets in [0, 1) for the pixel at `xy`.
fn pixel_pattern(xy: vec2<f32>) -> vec2<f32> {
    let a = fract(52.9829189 * fract(dot(xy, vec2<f32>(0.06711056, 0.00583715))));
    let b = fract(52.9829189 * fract(dot(xy.yx + vec2<f32>(17.0, 5.0), vec2<f32>(0.06711056, 0.00583715))));
    return vec2<f32>(a, b);
}

// What an opening gives at a point: the illuminance (lux per channel, unshadowed cells summed
// and dimmed by the soft shadow) and the mean direction towards the opening (weighted by each
// cell's illuminance) for the BRDF.
struct AreaLit {
    ill: vec3<f32>,
    dir: vec3<f32>,
}

// The direction `d` (local axes O, S × O, S) in world axes: rotated by the frame quaternion.
fn to_world(d: vec3<f32>, q: vec4<f32>) -> vec3<f32> {
    let t = 2.0 * cross(q.xyz, d);
    return d + q.w * t + cross(q.xyz, t);
}

// The cells along O and along W the opening `op` (see `Light.opening`) needs for a point at
// local position `pl` (relative to its centre): none larger than AREA_CELL_RATIO times the
// distance from the point to the box holding the opening. (1, 1) means a point will do.
fn area_cells(op: vec4<f32>, pl: vec3<f32>) -> vec2<u32> {
    let q = max(abs(pl) - opening_half(op), vec3<f32>(0.0));
    let h = max(AREA_CELL_RATIO * length(q), 1e-4);
    return vec2<u32>(clamp(ceil(2.0 * op.xy / h), vec2<f32>(1.0), vec2<f32>(AREA_MAX_CELLS)));
}

// Whether the light `l` is an area source at `world`: it has an opening and the point is
// within five times its size. Only a distance, for every light of a fragment's list: the cells
// (`area_cells`, one cell is the point source) are counted for the lights that pass.
fn area_near(l: Light, world: vec3<f32>) -> bool {
    let v = world - l.position;
    let reach = AREA_FIVE_TIMES * l.opening.w;
    return dot(v, v) < reach * reach;
}

// Whether the opening `op`'s cross-section across S is round (a disc or ellipse; a sphere's,
// an ellipsoid's or a vertical cylinder's), not a rectangle.
fn opening_round(op: vec4<f32>) -> bool {
    return op.z == 1.0 || op.z == 3.0 || op.z == 4.0;
}

// Half the opening's extents along (O, W, S): the half height is what the size (the diagonal)
// leaves beside the other two, 0 for a flat opening.
fn opening_half(op: vec4<f32>) -> vec3<f32> {
    let h2 = op.w * op.w - 4.0 * (op.x * op.x + op.y * op.y);
    return vec3<f32>(op.x, op.y, select(0.0, 0.5 * sqrt(max(h2, 0.0)), op.z >= 2.0));
}

// The point of the opening `op` at square coordinates `uv` ∈ [−1, 1]² (local axes, on the
// plane through its centre ⟂ S). An ellipse maps the square onto the disc by Shirley and
// Chiu's concentric map, which keeps areas: equal cells of the square are equal shares.
fn opening_point(op: vec4<f32>, uv: vec2<f32>) -> vec3<f32> {
    var p = uv;
    if opening_round(op) && any(uv != vec2<f32>(0.0)) {
        if abs(uv.x) > abs(uv.y) {
            let a = 0.25 * PI * uv.y / uv.x;
            p = uv.x * vec2<f32>(cos(a), sin(a));
        } else {
            let a = 0.5 * PI - 0.25 * PI * uv.x / uv.y;
            p = uv.y * vec2<f32>(cos(a), sin(a));
        }
    }
    return vec3<f32>(p * op.xy, 0.0);
}

// The cell after (i, j) in a grid of `rows` cells along j, row by row: the grids' loops are
// single loops over their cells (lavapipe runs a loop's body once more than any lane needs, and
// a nested loop costs that pass twice).
fn next_cell(ij: vec2<u32>, rows: u32) -> vec2<u32> {
    let wrap = ij.y + 1u == rows;
    return vec2<u32>(ij.x + u32(wrap), select(ij.y + 1u, 0u, wrap));
}

// What a cell of light `l` sends towards local direction `p` (from the cell to the point),
// times `w` (its share · cos ε / r²): lux per channel, 0 where `w` is not positive or the
// distribution sends nothing.
fn cell_lux(l: Light, p: vec3<f32>, w: f32) -> vec3<f32> {
    if w <= 0.0 || l.cos_reach > p.z {
        return vec3<f32>(0.0);
    }
    // (Spelled unlike `shade`'s lines: the bench's lookup variants edit those, each found
    // once in the composed shader.)
    let t = textureSampleLevel(ldts, ldt_sampler, ldt_st(p), l.layer, 0.0);
    return l.colour * select(t.rgb, t.rrr, scene.mono != 0u) * w;
}

// The stored depth (distance ÷ range) at (s, t, face) `f` of the tile whose record is `r`,
// unfiltered.
fn shadow_depth_at(f: vec3<f32>, r: vec4<f32>) -> f32 {
    let page = f32(textureDimensions(shadow_atlas).x);
    let texel = clamp(
        vec2<i32>((r.xy + f.xy * r.z) * page),
        vec2<i32>(r.xy * page),
        vec2<i32>((r.xy + vec2<f32>(r.z)) * page) - vec2<i32>(1),
    );
    return textureLoad(shadow_atlas, texel, i32(r.w), 0);
}

// The distance from the light along unit `u` to the plane through `v0` (relative to the light)
// with normal `n`: what the receiver's own surface would store in that direction (the range
// where the direction misses it).
fn receiver_depth(u: vec3<f32>, v0: vec3<f32>, n: vec3<f32>, range: f32) -> f32 {
    let c = dot(u, n);
    let t = dot(v0, n) / c;
    return select(range, min(t, range), c < 0.0 && t > 0.0);
}

// The fraction of the opening of `l` (cube `cube`) that point `world` (unit normal `n`) sees
// past the scene's geometry, `ndl` = n · the unit direction to the light's centre (for the
// bias, as in `visibility`).
fn area_visibility(l: Light, cube: i32, world: vec3<f32>, n: vec3<f32>, ndl: f32) -> f32 {
    let range = 1.0 / scene.shadow_inv_range;
    let d = distance(world, l.position);
    // The centre's face and its record (every face of a cube has one size: its texel).
    let f0 = cube_face(world - l.position);
    // The cube's record, read once: each tap's tile is a few shifts from it (a read per tap
    // would be a loop over the lanes on lavapipe).
    let rec = shadow_cubes[cube];
    let r0 = shadow_tile(rec, u32(f0.z));
    let texel = 2.0 / (r0.z * f32(textureDimensions(shadow_atlas).x)) * d;
    let v0 = world + n * texel - l.position;
    let zr = length(v0);
    let tan_e = min(sqrt(max(1.0 - ndl * ndl, 0.0)) / max(ndl, 0.05), 8.0);
    // Blocker search: the opening's four corners and centre (3 × 1 along a strip), each seen
    // halfway along its segment to the point; something nearer than the receiver's plane
    // there (less its texel bias) is a blocker. The corners reach the penumbra's outer edge
    // of any blocker in the far half of the way.
    let op = l.opening;
    let search = select(vec2<u32>(3u), vec2<u32>(3u, 1u), op.y < 0.25 * op.x);
    let search_t = select(vec2<u32>(3u), vec2<u32>(1u, 3u), op.x < 0.25 * op.y);
    let grid = min(search, search_t);
    // Depths along the light's axis S: a segment from the opening to the point crosses a
    // plane ⟂ S (a desk, a shelf under a ceiling luminaire) at the same fraction of its
    // length whichever point of the opening it leaves from. A point level with the light
    // (a wall beside it) measures by distance instead.
    var axis = to_world(vec3<f32>(0.0, 0.0, 1.0), l.frame);
    if dot(v0, axis) < 0.25 * zr {
        axis = v0 / zr;
    }
    var blockers = 0.0;
    var depth = 0.0;
    var ab = vec2<u32>(0u);
    for (var k = 0u; k < grid.x * grid.y; k++) {
        // Over a panel the edges' middles add little to its corners and centre.
        if !(grid.y == 3u && grid.x == 3u && (ab.x == 1u) != (ab.y == 1u)) {
            let uv = vec2<f32>(ab) - 0.5 * vec2<f32>(grid - 1u);
            let s = to_world(opening_point(op, uv), l.frame);
            let c = mix(s, v0, 0.5);
            let u = normalize(c);
            let r = receiver_depth(u, v0, n, range);
            let fc = cube_face(c);
            let stored = shadow_depth_at(fc, shadow_tile(rec, u32(fc.z))) * range;
            if stored < r * 0.98 - texel * (1.0 + 2.0 * tan_e) {
                blockers += 1.0;
                depth += stored * dot(u, axis);
            }
        }
        ab = next_cell(ab, grid.y);
    }
    if blockers == 0.0 {
        return 1.0;
    }
    // Where each tap's segment crosses the blockers' mean depth.
    let f = clamp(depth / blockers / dot(v0, axis), 0.0, 1.0);
    let aspect = max(op.x, 1e-4) / max(op.y, 1e-4);
    let nx = clamp(round(sqrt(AREA_SHADOW_TAPS * aspect)), 1.0, AREA_SHADOW_TAPS);
    let ny = clamp(round(AREA_SHADOW_TAPS / nx), 1.0, AREA_SHADOW_TAPS);
    let shift = pixel_pattern(frag_xy);
    var lit = 0.0;
    var ta = 0.0;
    var tb = 0.0;
    for (var k = 0.0; k < nx * ny; k += 1.0) {
        let uv = (vec2<f32>(ta, tb) + shift) / vec2<f32>(nx, ny) * 2.0 - 1.0;
        let s = to_world(opening_point(op, uv), l.frame);
        let c = mix(s, v0, f);
        let r = receiver_depth(normalize(c), v0, n, range);
        // Halfway between the crossing and the receiver's plane: a blocker at the crossing
        // is nearer, the receiver's own surface farther.
        let reference = 0.5 * (length(c) + r) * scene.shadow_inv_range;
        let fc = cube_face(c);
        lit += shadow_compare_at(fc, shadow_tile(rec, u32(fc.z)), min(reference, 1.0));
        tb += 1.0;
        let next = tb == ny;
        ta += select(0.0, 1.0, next);
        tb = select(tb, 0.0, next);
    }
    return lit / (nx * ny);
}

// The light `l` (layer unpacked, shadow cube `cube`, −1 for none) at `world` with unit normal
// `n` as an area source of `cells` (from `area_near`).
fn area_light(l: Light, cube: i32, world: vec3<f32>, n: vec3<f32>, cells: vec2<u32>) -> AreaLit {
    var out: AreaLit;
    if AREA == 2u && l.opening.z >= 2.0 {
        out = solid_light(l, world, n);
    } else {
        out = flat_light(l, world, n, cells);
    }
    if SHADOWS != 0u && cube >= 0 && any(out.ill != vec3<f32>(0.0)) {
        let dc = normalize(l.position - world);
        out.ill *= area_visibility(l, cube, world, n, max(dot(n, dc), 0.0));
    }
    return out;
}

// A flat opening of `cells` (from `area_cells`) at `world`: the cells' equal shares, summed,
// and the mean direction towards them (weighted by each cell's illuminance) for the BRDF.
fn flat_light(l: Light, world: vec3<f32>, n: vec3<f32>, cells: vec2<u32>) -> AreaLit {
    var e = vec3<f32>(0.0);
    var dir = vec3<f32>(0.0);
    let nc = vec2<f32>(cells);
    var ij = vec2<u32>(0u);
    for (var c = 0u; c < cells.x * cells.y; c++) {
        let uv = (vec2<f32>(ij) + 0.5) / nc * 2.0 - 1.0;
        let to_cell = l.position + to_world(opening_point(l.opening, uv), l.frame) - world;
        let r2 = dot(to_cell, to_cell);
        let dl = to_cell * inverseSqrt(r2);
        let ek = cell_lux(l, to_local(-dl, l.frame), dot(n, dl) / r2);
        e += ek;
        dir += dl * (ek.r + ek.g + ek.b);
        ij = next_cell(ij, cells.y);
    }
    e /= nc.x * nc.y;
    var out = AreaLit(e, normalize(l.position - world));
    if any(dir != vec3<f32>(0.0)) {
        out.dir = normalize(dir);
    }
    return out;
}

// Unit vector along local axis k (0 O, 1 W, 2 S) and component k of `v`.
fn axis_unit(k: u32) -> vec3<f32> {
    return vec3<f32>(f32(k == 0u), f32(k == 1u), f32(k == 2u));
}
fn axis_of(v: vec3<f32>, k: u32) -> f32 {
    return select(select(v.z, v.y, k == 1u), v.x, k == 0u);
}

// The axis of a cylinder of shape `code` (4 along S, 5 along O, 6 along W).
fn cylinder_axis(code: f32) -> u32 {
    return select(select(1u, 0u, code == 5.0), 2u, code == 4.0);
}

// How many faces the solid of shape `code` has: a box six, an ellipsoid one, a cylinder its
// side and two ends.
fn solid_faces(code: f32) -> u32 {
    return select(select(3u, 1u, code == 3.0), 6u, code == 2.0);
}

// A point of a solid's face and its vector area per unit (s, t) (local axes).
struct SolidAt {
    pos: vec3<f32>,
    area: vec3<f32>,
}

// Face `face` of the solid of shape `code` and half extents `e` at (s, t) ∈ [0, 1]², as calc's
// faces (gonio-raycast's area.rs): a box's faces ±O, ±W, ±S; an ellipsoid's shell (s the height,
// equal areas); a cylinder's side (s along its axis, t the angle) and its two ends (s the
// radius's square, so that equal steps are equal areas).
fn solid_at(code: f32, e: vec3<f32>, face: u32, st: vec2<f32>) -> SolidAt {
    let phi = 2.0 * PI * st.y;
    let cs = vec2<f32>(cos(phi), sin(phi));
    if code == 2.0 {
        let k = face / 2u;
        let sgn = select(-1.0, 1.0, face % 2u == 0u);
        let i = (k + 1u) % 3u;
        let j = (k + 2u) % 3u;
        let ei = axis_of(e, i);
        let ej = axis_of(e, j);
        let pos = sgn * axis_of(e, k) * axis_unit(k) + (2.0 * st.x - 1.0) * ei * axis_unit(i)
            + (2.0 * st.y - 1.0) * ej * axis_unit(j);
        return SolidAt(pos, sgn * axis_unit(k) * (4.0 * ei * ej));
    }
    if code == 3.0 {
        let z = 1.0 - 2.0 * st.x;
        let r = sqrt(max(1.0 - z * z, 0.0));
        let u = vec3<f32>(r * cs.x, r * cs.y, z);
        let area = 4.0 * PI * vec3<f32>(e.y * e.z * u.x, e.x * e.z * u.y, e.x * e.y * u.z);
        return SolidAt(e * u, area);
    }
    let k = cylinder_axis(code);
    let i = (k + 1u) % 3u;
    let j = (k + 2u) % 3u;
    let a = axis_of(e, i);
    let b = axis_of(e, j);
    let hk = axis_of(e, k);
    if face == 0u {
        let pos = (2.0 * st.x - 1.0) * hk * axis_unit(k) + a * cs.x * axis_unit(i)
            + b * cs.y * axis_unit(j);
        let area = 4.0 * PI * hk * (b * cs.x * axis_unit(i) + a * cs.y * axis_unit(j));
        return SolidAt(pos, area);
    }
    let sgn = select(-1.0, 1.0, face == 1u);
    let rr = sqrt(st.x);
    let pos = sgn * hk * axis_unit(k) + rr * (a * cs.x * axis_unit(i) + b * cs.y * axis_unit(j));
    return SolidAt(pos, sgn * axis_unit(k) * (PI * a * b));
}

// The solid's projected area towards unit direction `d` (local), A⊥(d), as calc's.
fn solid_projected(code: f32, e: vec3<f32>, d: vec3<f32>) -> f32 {
    if code == 2.0 {
        return 4.0 * dot(vec3<f32>(e.y * e.z, e.x * e.z, e.x * e.y), abs(d));
    }
    if code == 3.0 {
        return PI * length(vec3<f32>(e.y * e.z * d.x, e.x * e.z * d.y, e.x * e.y * d.z));
    }
    let k = cylinder_axis(code);
    let a = axis_of(e, (k + 1u) % 3u);
    let b = axis_of(e, (k + 2u) % 3u);
    let len = 2.0 * axis_of(e, k);
    let dk = axis_of(d, k);
    let di = axis_of(d, (k + 1u) % 3u);
    let dj = axis_of(d, (k + 2u) % 3u);
    return PI * a * b * abs(dk) + 2.0 * len * length(vec2<f32>(b * di, a * dj));
}

// Cells along s and t on face `face` of the solid `code` (half extents `e`) for cells no
// larger than `h` metres: a curved face has at least 16 round it (an end 8, an ellipsoid 8
// high), as calc's.
fn solid_cells(code: f32, e: vec3<f32>, face: u32, h: f32) -> vec2<u32> {
    var ext = vec2<f32>(0.0);
    var least = vec2<f32>(1.0);
    if code == 2.0 {
        let k = face / 2u;
        ext = 2.0 * vec2<f32>(axis_of(e, (k + 1u) % 3u), axis_of(e, (k + 2u) % 3u));
    } else if code == 3.0 {
        let r = max(e.x, max(e.y, e.z));
        ext = vec2<f32>(2.0 * r, 2.0 * PI * r);
        least = vec2<f32>(8.0, 16.0);
    } else {
        let k = cylinder_axis(code);
        let r = max(axis_of(e, (k + 1u) % 3u), axis_of(e, (k + 2u) % 3u));
        if face == 0u {
            ext = vec2<f32>(2.0 * axis_of(e, k), 2.0 * PI * r);
            least = vec2<f32>(1.0, 16.0);
        } else {
            ext = vec2<f32>(r, 2.0 * PI * r);
            least = vec2<f32>(1.0, 8.0);
        }
    }
    let most = vec2<f32>(AREA_MAX_CELLS, 2.0 * AREA_MAX_CELLS);
    return vec2<u32>(clamp(ceil(ext / max(h, 1e-4)), least, max(least, most)));
}

// What the solid opening of `l` (layer unpacked) gives at `world` (unit normal `n`): each face's
// cells with their shares max(0, a · d) / A⊥(d), summed; the mean direction as `area_light`'s.
fn solid_light(l: Light, world: vec3<f32>, n: vec3<f32>) -> AreaLit {
    let code = l.opening.z;
    let e = opening_half(l.opening);
    let pl = to_local(world - l.position, l.frame);
    let h = max(AREA_CELL_RATIO * length(max(abs(pl) - e, vec3<f32>(0.0))), 1e-4);
    var sum = vec3<f32>(0.0);
    var dir = vec3<f32>(0.0);
    for (var face = 0u; face < solid_faces(code); face++) {
        let cells = solid_cells(code, e, face, h);
        let nc = vec2<f32>(cells);
        var ij = vec2<u32>(0u);
        for (var c = 0u; c < cells.x * cells.y; c++) {
            let at = solid_at(code, e, face, (vec2<f32>(ij) + 0.5) / nc);
            let to_cell = l.position + to_world(at.pos, l.frame) - world;
            let r2 = dot(to_cell, to_cell);
            let dl = to_cell * inverseSqrt(r2);
            // Towards the point, from the cell (local).
            let p = to_local(-dl, l.frame);
            let share = max(dot(at.area, p), 0.0) / (nc.x * nc.y * solid_projected(code, e, p));
            // Both factors positive: a cell behind the point's surface gives nothing either.
            let cos_e = max(dot(n, dl), 0.0);
            let ek = cell_lux(l, p, share * cos_e / r2);
            sum += ek;
            dir += dl * (ek.r + ek.g + ek.b);
            ij = next_cell(ij, cells.y);
        }
    }
    var out = AreaLit(sum, normalize(l.position - world));
    if any(dir != vec3<f32>(0.0)) {
        out.dir = normalize(dir);
    }
    return out;
}
