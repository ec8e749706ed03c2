//! `cargo xtask scenes`: generates the demo scenes under `fixtures/scenes/`.
//!
//! The geometry is built from boxes in code so that it can be regenerated, reviewed as a diff and
//! changed in one place; the output (OBJ + MTL + scene TOML) is committed beside this generator, so
//! tests and demos never need to run it. Units are metres, right-handed, +Y up, as the scene format
//! requires. Room shells face inwards and furniture outwards; nothing culls back faces (the renderer
//! draws two-sided, the ray cast is double-sided), so the facing only decides which of a
//! surface's two sides the radiosity calls its front.

mod office;

use std::borrow::Cow;
use std::fmt::Write as _;
use std::fs;
use std::path::Path;

use anyhow::{Context, Result, bail};
use gonio_files::write_if_changed as write;

/// A material as written to the MTL file: `Kd` diffuse reflectance, `Ks`/`Ns` Blinn–Phong specular.
struct Material {
    name: &'static str,
    kd: [f32; 3],
    ks: f32,
    ns: f32,
}

/// A material with a specular lobe, as the tables below list them.
const fn glossy(name: &'static str, kd: [f32; 3], ks: f32, ns: f32) -> Material {
    Material { name, kd, ks, ns }
}

/// A purely diffuse material (paint, wool): no specular lobe.
const fn matte(name: &'static str, kd: [f32; 3]) -> Material {
    glossy(name, kd, 0.0, 1.0)
}

/// A triangle mesh being assembled: flat-shaded quads grouped by object and material.
#[derive(Default)]
struct Mesh {
    positions: Vec<[f32; 3]>,
    normals: Vec<[f32; 3]>,
    /// Objects in order: name, material and the quads `(normal index, [position indices])`.
    objects: Vec<Object>,
}

struct Object {
    name: String,
    material: &'static str,
    quads: Vec<(usize, [usize; 4])>,
}

impl Mesh {
    fn object(&mut self, name: impl Into<String>, material: &'static str) -> &mut Self {
        self.objects.push(Object {
            name: name.into(),
            material,
            quads: Vec::new(),
        });
        self
    }

    /// Adds a quad with corners in counter-clockwise order seen from the side its normal faces.
    fn quad(&mut self, corners: [[f32; 3]; 4]) {
        let normal = quad_normal(&corners);
        let base = self.positions.len();
        self.positions.extend_from_slice(&corners);
        self.normals.push(normal);
        let n = self.normals.len() - 1;
        let object = self
            .objects
            .last_mut()
            .expect("an object is started before any quad is added");
        object.quads.push((n, [base, base + 1, base + 2, base + 3]));
    }

    /// An axis-aligned box from `min` to `max`; `inward` flips the faces for a room shell.
    /// Faces listed in `skip` (indices into [-X, +X, -Y, +Y, -Z, +Z]) are left out, e.g. the
    /// bottom of furniture that stands on the floor and is never seen.
    fn cuboid(&mut self, min: [f32; 3], max: [f32; 3], inward: bool, skip: &[usize]) {
        let [x0, y0, z0] = min;
        let [x1, y1, z1] = max;
        // Each face counter-clockwise seen from outside the box.
        let faces = [
            [[x0, y0, z0], [x0, y0, z1], [x0, y1, z1], [x0, y1, z0]], // -X
            [[x1, y0, z1], [x1, y0, z0], [x1, y1, z0], [x1, y1, z1]], // +X
            [[x0, y0, z0], [x1, y0, z0], [x1, y0, z1], [x0, y0, z1]], // -Y
            [[x0, y1, z1], [x1, y1, z1], [x1, y1, z0], [x0, y1, z0]], // +Y
            [[x1, y0, z0], [x0, y0, z0], [x0, y1, z0], [x1, y1, z0]], // -Z
            [[x0, y0, z1], [x1, y0, z1], [x1, y1, z1], [x0, y1, z1]], // +Z
        ];
        for (i, mut face) in faces.into_iter().enumerate() {
            if skip.contains(&i) {
                continue;
            }
            if inward {
                face.reverse();
            }
            self.quad(face);
        }
    }

    /// A horizontal rectangle at height `y` over `x` × `z` (each low to high), facing up (a
    /// floor) or down (a ceiling).
    fn horizontal(&mut self, y: f32, [x0, x1]: [f32; 2], [z0, z1]: [f32; 2], up: bool) {
        if up {
            self.quad([[x0, y, z1], [x1, y, z1], [x1, y, z0], [x0, y, z0]]);
        } else {
            self.quad([[x0, y, z0], [x1, y, z0], [x1, y, z1], [x0, y, z1]]);
        }
    }

    /// A wall standing on y = 0, `height` high, along the floor line from `from` to `to` (x, z).
    /// It faces the right-hand side of that walk seen from above (normal (−dz, 0, dx)), so a room
    /// walked round clockwise on the plan (north, −Z, up) gets inward-facing walls.
    fn wall(&mut self, from: [f32; 2], to: [f32; 2], height: f32) {
        let ([xa, za], [xb, zb]) = (from, to);
        self.quad([
            [xa, 0.0, za],
            [xb, 0.0, zb],
            [xb, height, zb],
            [xa, height, za],
        ]);
    }

    /// Four legs from the floor to `height`, each `side` square, with their −X/−Z corners at
    /// `corners` (x, z).
    fn legs(&mut self, corners: [(f32, f32); 4], side: f32, height: f32) {
        for (x, z) in corners {
            self.block([x, 0.0, z], [x + side, height, z + side]);
        }
    }

    /// A box standing on its lower face (that face is never visible, so it is skipped).
    fn block(&mut self, min: [f32; 3], max: [f32; 3]) {
        self.cuboid(min, max, false, &[2]);
    }

    fn triangle_count(&self) -> usize {
        self.objects.iter().map(|o| o.quads.len() * 2).sum()
    }

    fn to_obj(&self, mtl_name: &str, header: &str) -> String {
        let mut out = String::new();
        for line in header.lines() {
            let _ = writeln!(out, "# {line}");
        }
        let _ = writeln!(out, "# {} triangles", self.triangle_count());
        let _ = writeln!(out, "mtllib {mtl_name}");
        for p in &self.positions {
            let _ = writeln!(out, "v {} {} {}", fmt(p[0]), fmt(p[1]), fmt(p[2]));
        }
        for n in &self.normals {
            let _ = writeln!(out, "vn {} {} {}", fmt(n[0]), fmt(n[1]), fmt(n[2]));
        }
        for object in &self.objects {
            let _ = writeln!(out, "o {}", object.name);
            let _ = writeln!(out, "usemtl {}", object.material);
            for (n, q) in &object.quads {
                // OBJ indices are 1-based; each quad is written as two triangles.
                let v = |i: usize| format!("{}//{}", q[i] + 1, n + 1);
                let _ = writeln!(out, "f {} {} {}", v(0), v(1), v(2));
                let _ = writeln!(out, "f {} {} {}", v(0), v(2), v(3));
            }
        }
        out
    }
}

/// Writes a float without trailing noise, so generated files diff cleanly.
fn fmt(x: f32) -> String {
    let s = format!("{:.4}", x);
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.into() }
}

fn quad_normal(c: &[[f32; 3]; 4]) -> [f32; 3] {
    let a = sub(c[1], c[0]);
    let b = sub(c[2], c[0]);
    let n = [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ];
    let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
    [n[0] / len, n[1] / len, n[2] / len]
}

fn sub(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn to_mtl(materials: &[Material]) -> String {
    let mut out = String::from("# Generated by `cargo xtask scenes`.\n");
    for m in materials {
        let _ = writeln!(out, "\nnewmtl {}", m.name);
        let _ = writeln!(out, "Kd {} {} {}", fmt(m.kd[0]), fmt(m.kd[1]), fmt(m.kd[2]));
        let _ = writeln!(out, "Ks {0} {0} {0}", fmt(m.ks));
        let _ = writeln!(out, "Ns {}", fmt(m.ns));
    }
    out
}

/// A light of a demo scene, as its `[[light]]` table says (always enabled).
#[derive(Clone)]
struct Light {
    name: Cow<'static, str>,
    /// The photometric file beside the scene (`ies = "…"`).
    ies: &'static str,
    position: [f32; 3],
    aim: [f32; 3],
    /// O, where φ = 0 points.
    orient: [f32; 3],
    /// The dimmer.
    intensity: f32,
    cct_k: Option<u32>,
}

/// A light of the downlight, O = +X, at full output: what every scene but the office uses.
const fn downlight(
    name: &'static str,
    position: [f32; 3],
    aim: [f32; 3],
    cct_k: Option<u32>,
) -> Light {
    Light {
        name: Cow::Borrowed(name),
        ies: "downlight.ies",
        position,
        aim,
        orient: [1.0, 0.0, 0.0],
        intensity: 1.0,
        cct_k,
    }
}

const CEILING: f32 = 2.7;
/// Light centres sit just below the ceiling, under the housings.
const LIGHT_Y: f32 = 2.62;

/// A warm-white downlight of the living room under the ceiling at (x, z), aimed straight down.
const fn ceiling_light(name: &'static str, x: f32, z: f32) -> Light {
    downlight(name, [x, LIGHT_Y, z], [0.0, -1.0, 0.0], Some(3000))
}

/// A neutral-white spot of the showroom, aimed at the car.
const fn showroom_light(name: &'static str, position: [f32; 3], aim: [f32; 3]) -> Light {
    downlight(name, position, aim, Some(4000))
}

/// The four luminaires over the sofa (left to right as the camera sees them) and the four over
/// the dining table. Fig. 7 switches these groups, so their names are part of the demo's contract.
const LIVING_ROOM_LIGHTS: [Light; 8] = [
    ceiling_light("sofa-1", -2.9, -1.7),
    ceiling_light("sofa-2", -2.3, -1.7),
    ceiling_light("sofa-3", -1.7, -1.7),
    ceiling_light("sofa-4", -1.1, -1.7),
    ceiling_light("table-1", 1.7, -0.3),
    ceiling_light("table-2", 2.3, -0.3),
    ceiling_light("table-3", 1.7, 0.3),
    ceiling_light("table-4", 2.3, 0.3),
];

const TEST_ROOM_LIGHTS: [Light; 1] = [downlight(
    "luminaire",
    [0.0, 2.4, -1.1],
    [0.0, -1.0, 0.0],
    None,
)];

const SHOWROOM_LIGHTS: [Light; 4] = [
    showroom_light("front-left", [-3.0, 4.5, 2.5], [0.6, -1.0, -0.5]),
    showroom_light("front-right", [3.0, 4.5, 2.5], [-0.6, -1.0, -0.5]),
    showroom_light("back-left", [-3.0, 4.5, -2.5], [0.6, -1.0, 0.5]),
    showroom_light("back-right", [3.0, 4.5, -2.5], [-0.6, -1.0, 0.5]),
];

const LIVING_ROOM_MATERIALS: [Material; 13] = [
    glossy("floor_oak", [0.46, 0.33, 0.22], 0.04, 60.0),
    matte("wall_paint", [0.78, 0.77, 0.74]),
    matte("ceiling_paint", [0.85, 0.85, 0.85]),
    matte("rug_wool", [0.55, 0.5, 0.42]),
    glossy("sofa_fabric", [0.18, 0.28, 0.45], 0.01, 8.0),
    glossy("cushion_fabric", [0.72, 0.55, 0.25], 0.01, 8.0),
    glossy("walnut", [0.3, 0.18, 0.1], 0.06, 80.0),
    glossy("chair_ash", [0.58, 0.45, 0.3], 0.04, 40.0),
    glossy("shelf_white", [0.82, 0.82, 0.8], 0.03, 30.0),
    glossy("book_red", [0.55, 0.1, 0.08], 0.02, 20.0),
    glossy("book_green", [0.12, 0.38, 0.2], 0.02, 20.0),
    glossy("book_cream", [0.8, 0.74, 0.58], 0.02, 20.0),
    glossy("luminaire_white", [0.9, 0.9, 0.9], 0.2, 200.0),
];

const TEST_ROOM_MATERIALS: [Material; 2] = [
    matte("floor_grey", [0.5, 0.5, 0.5]),
    matte("wall_white", [0.8, 0.8, 0.8]),
];

const SHOWROOM_MATERIALS: [Material; 2] = [
    glossy("showroom_floor", [0.35, 0.35, 0.37], 0.25, 300.0),
    matte("showroom_wall", [0.7, 0.7, 0.72]),
];

fn living_room() -> Mesh {
    let mut m = Mesh::default();

    // The shell: 8 m × 5 m, 2.7 m high, faces inwards. Split into named parts so that a
    // renderer's per-object statistics and a person reading the OBJ both see what is what.
    let (x0, x1, z0, z1) = (-4.0, 4.0, -2.5, 2.5);
    m.object("floor", "floor_oak");
    m.horizontal(0.0, [x0, x1], [z0, z1], true);
    m.object("ceiling", "ceiling_paint");
    m.horizontal(CEILING, [x0, x1], [z0, z1], false);
    m.object("walls", "wall_paint");
    m.wall([x0, z0], [x1, z0], CEILING); // back, faces +Z
    m.wall([x1, z1], [x0, z1], CEILING); // front, faces -Z
    m.wall([x0, z1], [x0, z0], CEILING); // left, faces +X
    m.wall([x1, z0], [x1, z1], CEILING); // right, faces -X

    m.object("rug", "rug_wool");
    m.block([-3.4, 0.0, -2.1], [-0.6, 0.02, 0.1]);

    // Sofa against the back wall, on the left.
    m.object("sofa", "sofa_fabric");
    m.block([-3.2, 0.0, -2.45], [-0.8, 0.42, -1.5]); // base and seat
    m.block([-3.2, 0.42, -2.45], [-0.8, 0.88, -2.2]); // backrest
    m.block([-3.2, 0.42, -2.2], [-3.0, 0.64, -1.5]); // left arm
    m.block([-1.0, 0.42, -2.2], [-0.8, 0.64, -1.5]); // right arm
    m.object("sofa_cushions", "cushion_fabric");
    for i in 0..3 {
        let x = -3.0 + 2.0 / 3.0 * i as f32;
        m.block([x + 0.02, 0.42, -2.18], [x + 2.0 / 3.0 - 0.02, 0.54, -1.55]);
    }

    // Coffee table in front of the sofa.
    m.object("coffee_table", "walnut");
    m.block([-2.5, 0.36, -1.15], [-1.5, 0.41, -0.55]);
    let coffee_legs = [
        (-2.46, -1.11),
        (-1.58, -1.11),
        (-2.46, -0.63),
        (-1.58, -0.63),
    ];
    m.legs(coffee_legs, 0.04, 0.36);

    // Dining table with six chairs, on the right.
    m.object("dining_table", "walnut");
    m.block([1.2, 0.72, -0.5], [2.8, 0.76, 0.5]);
    let dining_legs = [(1.26, -0.44), (2.68, -0.44), (1.26, 0.38), (2.68, 0.38)];
    m.legs(dining_legs, 0.06, 0.72);
    m.object("chairs", "chair_ash");
    // (centre x, centre z, direction the sitter faces as (dx, dz)).
    let chairs = [
        (1.6, -0.8, (0.0, 1.0)),
        (2.4, -0.8, (0.0, 1.0)),
        (1.6, 0.8, (0.0, -1.0)),
        (2.4, 0.8, (0.0, -1.0)),
        (0.85, 0.0, (1.0, 0.0)),
        (3.15, 0.0, (-1.0, 0.0)),
    ];
    for (cx, cz, (dx, dz)) in chairs {
        chair(&mut m, cx, cz, dx, dz);
    }

    // A shelf against the back wall, on the right, with books.
    m.object("shelf", "shelf_white");
    let (sx0, sx1, sz0, sz1) = (2.5, 3.8, -2.5, -2.16);
    m.block([sx0, 0.0, sz0], [sx0 + 0.03, 1.9, sz1]);
    m.block([sx1 - 0.03, 0.0, sz0], [sx1, 1.9, sz1]);
    let boards = [0.05, 0.5, 0.95, 1.4, 1.87];
    for y in boards {
        m.block([sx0 + 0.03, y - 0.03, sz0], [sx1 - 0.03, y, sz1]);
    }
    let colours = ["book_red", "book_green", "book_cream"];
    for (row, y) in boards[..4].iter().enumerate() {
        let mut x = sx0 + 0.06;
        let mut k = row;
        while x < sx1 - 0.2 {
            let width = 0.03 + 0.015 * ((k * 7) % 4) as f32;
            let height = 0.22 + 0.04 * ((k * 5) % 4) as f32;
            m.object(format!("books_{row}_{k}"), colours[k % 3]);
            m.block([x, *y, sz0 + 0.04], [x + width, y + height, sz1 - 0.03]);
            x += width + 0.006;
            k += 1;
        }
    }

    // Housings of the ceiling luminaires, just above the light centres.
    m.object("luminaires", "luminaire_white");
    for l in &LIVING_ROOM_LIGHTS {
        let [x, _, z] = l.position;
        m.cuboid(
            [x - 0.08, CEILING - 0.05, z - 0.08],
            [x + 0.08, CEILING, z + 0.08],
            false,
            &[3],
        );
    }
    m
}

/// A chair centred at (cx, cz) whose sitter faces (dx, dz): seat, four legs and a backrest.
fn chair(m: &mut Mesh, cx: f32, cz: f32, dx: f32, dz: f32) {
    let h = 0.21;
    m.block([cx - h, 0.43, cz - h], [cx + h, 0.47, cz + h]);
    for (lx, lz) in [(-1.0, -1.0), (1.0, -1.0), (-1.0, 1.0), (1.0, 1.0)] {
        let (x, z) = (cx + lx * (h - 0.03), cz + lz * (h - 0.03));
        m.block([x - 0.02, 0.0, z - 0.02], [x + 0.02, 0.43, z + 0.02]);
    }
    // The backrest is on the side away from the table.
    let (bx, bz) = (cx - dx * (h - 0.02), cz - dz * (h - 0.02));
    let (ex, ez) = (
        if dx != 0.0 { 0.02 } else { h },
        if dz != 0.0 { 0.02 } else { h },
    );
    m.block([bx - ex, 0.47, bz - ez], [bx + ex, 0.92, bz + ez]);
}

/// A floor facing up over `x` × `z` and a wall `height` high along its back (−Z) edge, facing
/// the floor: the stage of the test room and the showroom.
fn floor_and_back_wall(
    x: [f32; 2],
    z: [f32; 2],
    height: f32,
    floor: &'static str,
    wall: &'static str,
) -> Mesh {
    let mut m = Mesh::default();
    m.object("floor", floor);
    m.horizontal(0.0, x, z, true);
    m.object("back_wall", wall);
    m.wall([x[0], z[0]], [x[1], z[0]], height);
    m
}

fn test_room() -> Mesh {
    floor_and_back_wall([-3.0, 3.0], [-1.5, 2.0], 3.0, "floor_grey", "wall_white")
}

fn showroom_floor() -> Mesh {
    floor_and_back_wall(
        [-6.0, 6.0],
        [-4.0, 6.0],
        4.0,
        "showroom_floor",
        "showroom_wall",
    )
}

/// A scene file's camera, as `[camera]` says it (up is always +Y).
struct CameraToml {
    position: [f32; 3],
    look_at: [f32; 3],
    fov_y_deg: f32,
}

/// One demo scene: the folder `fixtures/scenes/NAME` with `NAME.obj`, `NAME.mtl`, the scene file
/// `NAME.toml` (written by [`DemoScene::toml`] in the one layout they share), the downlight, and
/// any files copied from `fixtures/`.
struct DemoScene {
    name: &'static str,
    /// The OBJ's first comment line.
    obj_header: &'static str,
    mesh: fn() -> Mesh,
    materials: &'static [Material],
    /// The scene file's comment lines at the top, before the generator's own note.
    about: &'static str,
    camera: CameraToml,
    /// `[render]` width and height in pixels (exposure is always auto, shading physical).
    size: [u32; 2],
    ambient_cd_m2: f32,
    /// `[[model]]`s after `NAME.obj`: a path and its `transform` inline table.
    more_models: &'static [(&'static str, &'static str)],
    lights: fn() -> Vec<Light>,
    /// Tables written after the lights as they are (the calculation grids).
    tail: fn() -> String,
    /// The photometric files copied beside the scene: the name its lights use and the file
    /// under `fixtures/`.
    photometry: &'static [(&'static str, &'static str)],
    /// A folder under `fixtures/` whose files are copied beside the scene, and what the summary
    /// calls them.
    copies: Option<(&'static str, &'static [&'static str], &'static str)>,
}

/// A TOML float as the scene files write it: always with a point (`1.0`, `-0.6`).
fn toml_f(x: f32) -> String {
    format!("{x:?}")
}

fn toml_vec(v: [f32; 3]) -> String {
    format!("[{}, {}, {}]", toml_f(v[0]), toml_f(v[1]), toml_f(v[2]))
}

impl DemoScene {
    /// The scene file's text.
    fn toml(&self) -> String {
        let mut out = String::new();
        for line in self.about.lines() {
            let _ = writeln!(out, "# {line}");
        }
        out.push_str("# Generated by `cargo xtask scenes`; edit the generator, not this file.\n");
        let c = &self.camera;
        let _ = write!(
            out,
            "\n[camera]\nposition = {}\nlook_at = {}\nup = [0.0, 1.0, 0.0]\nfov_y_deg = {}\n",
            toml_vec(c.position),
            toml_vec(c.look_at),
            toml_f(c.fov_y_deg)
        );
        let _ = write!(
            out,
            "\n[render]\nwidth = {}\nheight = {}\nexposure_ev = \"auto\"\nambient_cd_m2 = {}\n\
             shading = \"physical\"\n",
            self.size[0],
            self.size[1],
            toml_f(self.ambient_cd_m2)
        );
        let _ = write!(out, "\n[[model]]\npath = \"{}.obj\"\n", self.name);
        for (path, transform) in self.more_models {
            let _ = write!(
                out,
                "\n[[model]]\npath = \"{path}\"\ntransform = {transform}\n"
            );
        }
        for l in (self.lights)() {
            let _ = write!(
                out,
                "\n[[light]]\nname = \"{}\"\nies = \"{}\"\nposition = {}\naim = {}\n\
                 orient = {}\nintensity = {}\n",
                l.name,
                l.ies,
                toml_vec(l.position),
                toml_vec(l.aim),
                toml_vec(l.orient),
                toml_f(l.intensity)
            );
            if let Some(k) = l.cct_k {
                let _ = writeln!(out, "cct_k = {k}");
            }
            out.push_str("enabled = true\n");
        }
        out + &(self.tail)()
    }
}

/// The calculation surfaces `gonio calc` reports on (the README's example): the dining table's
/// top and the back wall behind the sofa.
const LIVING_ROOM_GRIDS: &str = r#"
[[grid]]
name = "dining table"
height = 0.76
min = [1.2, -0.5]
max = [2.8, 0.5]
spacing = "auto"
maintenance_factor = 0.8
required_lux = 300
required_u0 = 0.4

[[grid]]
name = "back wall"
origin = [-4.0, 0.0, -2.49]
u = [8.0, 0.0, 0.0]
v = [0.0, 2.7, 0.0]
spacing = 0.25
border = 0.1
maintenance_factor = 0.8
"#;

fn living_room_lights() -> Vec<Light> {
    LIVING_ROOM_LIGHTS.to_vec()
}

fn living_room_grids() -> String {
    LIVING_ROOM_GRIDS.to_string()
}

fn test_room_lights() -> Vec<Light> {
    TEST_ROOM_LIGHTS.to_vec()
}

fn showroom_lights() -> Vec<Light> {
    SHOWROOM_LIGHTS.to_vec()
}

fn no_grids() -> String {
    String::new()
}

/// The downlight, as every scene but the office alone has it.
const JUST_THE_DOWNLIGHT: &[(&str, &str)] = &[("downlight.ies", DOWNLIGHT)];

const SCENES: [DemoScene; 4] = [
    DemoScene {
        name: "living-room",
        obj_header: "The living room of the paper's figures, generated by `cargo xtask scenes`.",
        mesh: living_room,
        materials: &LIVING_ROOM_MATERIALS,
        about: "The living room of the paper's Fig. 4, 6 and 7: eight ceiling luminaires, four over \
                the sofa\n(sofa-1 … sofa-4, left to right as the camera sees them) and four over \
                the dining table.",
        camera: CameraToml {
            position: [0.0, 1.7, 2.4],
            look_at: [0.2, 0.8, -1.2],
            fov_y_deg: 60.0,
        },
        size: [1280, 720],
        ambient_cd_m2: 0.5,
        more_models: &[],
        lights: living_room_lights,
        tail: living_room_grids,
        photometry: JUST_THE_DOWNLIGHT,
        copies: None,
    },
    DemoScene {
        name: "test-room",
        obj_header: "The preview test room, generated by `cargo xtask scenes`.",
        mesh: test_room,
        materials: &TEST_ROOM_MATERIALS,
        about: "The preview room: a floor, one back wall and one luminaire aimed down near the \
                wall, so\nboth the floor pattern and the wall scallop of a distribution are visible.",
        camera: CameraToml {
            position: [0.0, 1.6, 3.2],
            look_at: [0.0, 0.9, -1.0],
            fov_y_deg: 55.0,
        },
        size: [960, 720],
        ambient_cd_m2: 0.2,
        more_models: &[],
        lights: test_room_lights,
        tail: no_grids,
        photometry: JUST_THE_DOWNLIGHT,
        copies: None,
    },
    DemoScene {
        name: "showroom",
        obj_header: "The showroom floor and wall, generated by `cargo xtask scenes`.",
        mesh: showroom_floor,
        materials: &SHOWROOM_MATERIALS,
        about: "The car showroom of the paper: the Kenney sedan (CC0, see License.txt) on a \
                glossy floor\nunder four luminaires.",
        camera: CameraToml {
            position: [6.0, 3.0, 6.6],
            look_at: [0.0, 0.7, 0.0],
            fov_y_deg: 45.0,
        },
        size: [1280, 720],
        ambient_cd_m2: 0.3,
        more_models: &[(
            "sedan.obj",
            "{ translate = [0.0, 0.0, 0.0], rotate_y_deg = 30.0, scale = 1.6 }",
        )],
        lights: showroom_lights,
        tail: no_grids,
        photometry: JUST_THE_DOWNLIGHT,
        copies: Some((
            "golden/car",
            &["sedan.obj", "sedan.mtl", "License.txt"],
            " + the Kenney sedan",
        )),
    },
    office::SCENE,
];

/// The luminaire every demo scene uses by default: BEGA 50899.2K3, an LED downlight of 1221 lm
/// (the corpus file as `fixtures/` holds it, byte for byte; see fixtures/scenes/SOURCES.md).
const DOWNLIGHT: &str = "ies/valid/corpus/mrdoob+three.js/06b4cfdc8805709e767b5e2e904be8ad.ies";

/// Writes every scene into `fixtures/scenes/`. Files are rewritten only when their content
/// changes, so running the task twice leaves the tree (and file times) untouched.
pub fn run(root: &Path, args: &[String]) -> Result<()> {
    if let Some(arg) = args.first() {
        bail!("`cargo xtask scenes` takes no arguments, got `{arg}`");
    }
    for line in generate(&root.join("fixtures"), &root.join("fixtures/scenes"))? {
        println!("{line}");
    }
    Ok(())
}

/// Writes every scene into `out` (one folder per scene), copying the downlight and the Kenney
/// sedan from the repository's `fixtures` folder (so a bare clone can regenerate and test them);
/// returns one summary line per scene.
pub fn generate(fixtures: &Path, out: &Path) -> Result<Vec<String>> {
    let read = |path: &Path| {
        fs::read(path).with_context(|| format!("cannot read the fixture {}", path.display()))
    };
    let mut summary = Vec::new();
    for scene in &SCENES {
        let name = scene.name;
        let dir = out.join(name);
        fs::create_dir_all(&dir).with_context(|| format!("cannot create {}", dir.display()))?;
        let mesh = (scene.mesh)();
        let obj = mesh.to_obj(&format!("{name}.mtl"), scene.obj_header);
        write(&dir.join(format!("{name}.obj")), obj.as_bytes())?;
        write(
            &dir.join(format!("{name}.mtl")),
            to_mtl(scene.materials).as_bytes(),
        )?;
        write(&dir.join(format!("{name}.toml")), scene.toml().as_bytes())?;
        for (file, fixture) in scene.photometry {
            write(&dir.join(file), &read(&fixtures.join(fixture))?)?;
        }
        let mut also = "";
        if let Some((folder, files, what)) = scene.copies {
            for file in files {
                write(&dir.join(file), &read(&fixtures.join(folder).join(file))?)?;
            }
            also = what;
        }
        let lights = (scene.lights)().len();
        summary.push(format!(
            "{name}: {} triangles{also}, {lights} light{}",
            mesh.triangle_count(),
            if lights == 1 { "" } else { "s" }
        ));
    }
    Ok(summary)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every file under `dir`, as paths relative to it, sorted.
    fn tree(dir: &Path) -> Vec<std::path::PathBuf> {
        let mut out = Vec::new();
        let mut todo = vec![dir.to_path_buf()];
        while let Some(d) = todo.pop() {
            for e in fs::read_dir(&d).unwrap() {
                let p = e.unwrap().path();
                if p.is_dir() {
                    todo.push(p);
                } else {
                    out.push(p.strip_prefix(dir).unwrap().to_path_buf());
                }
            }
        }
        out.sort();
        out
    }

    /// The committed scenes are exactly what `cargo xtask scenes` generates: regenerated into a
    /// temporary folder, every file matches byte for byte, and no committed file is one the
    /// generator no longer makes.
    #[test]
    fn committed_scenes_are_what_the_generator_makes() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        let committed = root.join("fixtures/scenes");
        let tmp = tempfile::tempdir().unwrap();
        let fresh = tmp.path();
        generate(&root.join("fixtures"), fresh).unwrap();
        let made = tree(fresh);
        assert!(made.len() >= 15, "{made:?}");
        for rel in &made {
            let want = fs::read(fresh.join(rel)).unwrap();
            let have = fs::read(committed.join(rel)).unwrap_or_default();
            assert!(
                want == have,
                "fixtures/scenes/{} differs from what the generator makes (or is missing): \
                 run `cargo xtask scenes` and commit the result",
                rel.display()
            );
        }
        for rel in tree(&committed) {
            assert!(
                made.contains(&rel) || rel == Path::new("SOURCES.md"),
                "fixtures/scenes/{} is not made by `cargo xtask scenes`: remove it or add it \
                 to the generator",
                rel.display()
            );
        }
    }

    /// Every quad's stored normal must agree with its winding, or lighting and culling break.
    #[test]
    fn normals_follow_winding_and_are_unit() {
        let mesh = living_room();
        for object in &mesh.objects {
            for (n, q) in &object.quads {
                let normal = mesh.normals[*n];
                let len = (normal[0].powi(2) + normal[1].powi(2) + normal[2].powi(2)).sqrt();
                assert!(
                    (len - 1.0).abs() < 1e-5,
                    "{}: normal length {len}",
                    object.name
                );
                let c = [
                    mesh.positions[q[0]],
                    mesh.positions[q[1]],
                    mesh.positions[q[2]],
                    mesh.positions[q[3]],
                ];
                // The other triangle of the quad must face the same way.
                let other = quad_normal(&[c[0], c[2], c[3], c[0]]);
                let dot: f32 = (0..3).map(|i| other[i] * normal[i]).sum();
                assert!(dot > 0.999, "{}: quad is not planar or flips", object.name);
            }
        }
    }

    /// The room shell must face inwards: the floor up, the ceiling down.
    #[test]
    fn shell_faces_inwards() {
        let mesh = living_room();
        let find = |name: &str| mesh.objects.iter().find(|o| o.name == name).unwrap();
        let floor = mesh.normals[find("floor").quads[0].0];
        let ceiling = mesh.normals[find("ceiling").quads[0].0];
        assert_eq!(floor, [0.0, 1.0, 0.0]);
        assert_eq!(ceiling, [0.0, -1.0, 0.0]);
        // Every wall's normal points towards the room's centre (0, y, 0).
        for (n, q) in &find("walls").quads {
            let p = mesh.positions[q[0]];
            let normal = mesh.normals[*n];
            assert!(normal[0] * -p[0] + normal[2] * -p[2] > 0.0);
        }
    }

    #[test]
    fn float_formatting_is_clean() {
        assert_eq!(fmt(1.0), "1");
        assert_eq!(fmt(-0.0), "0");
        assert_eq!(fmt(2.5), "2.5");
        assert_eq!(fmt(0.012), "0.012");
    }

    #[test]
    fn lights_sit_below_the_ceiling_and_inside_the_room() {
        for l in &LIVING_ROOM_LIGHTS {
            let [x, y, z] = l.position;
            let name = &l.name;
            assert!(y < CEILING && y > 2.0, "{name}");
            assert!(x.abs() < 4.0 && z.abs() < 2.5, "{name}");
        }
        let toml = SCENES
            .iter()
            .find(|s| s.name == "living-room")
            .unwrap()
            .toml();
        assert_eq!(toml.matches("[[light]]").count(), 8);
    }
}
