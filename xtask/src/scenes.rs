//! `cargo xtask scenes`: generates the demo scenes under `fixtures/scenes/`.
//!
//! The geometry is built from boxes in code so that it can be regenerated, reviewed as a diff and
//! changed in one place; the output (OBJ + MTL + scene TOML) is committed beside this generator, so
//! tests and demos never need to run it. Units are metres, right-handed, +Y up, as the scene format
//! requires. Room shells face inwards and furniture outwards, so back-face culling keeps working.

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

/// A ceiling luminaire of the living room: name and position of the light centre.
struct Luminaire {
    name: &'static str,
    position: [f32; 3],
}

const CEILING: f32 = 2.7;
/// Light centres sit just below the ceiling, under the housings.
const LIGHT_Y: f32 = 2.62;

/// The four luminaires over the sofa (left to right as the camera sees them) and the four over
/// the dining table. Fig. 7 switches these groups, so their names are part of the demo's contract.
const LIVING_ROOM_LIGHTS: [Luminaire; 8] = [
    Luminaire {
        name: "sofa-1",
        position: [-2.9, LIGHT_Y, -1.7],
    },
    Luminaire {
        name: "sofa-2",
        position: [-2.3, LIGHT_Y, -1.7],
    },
    Luminaire {
        name: "sofa-3",
        position: [-1.7, LIGHT_Y, -1.7],
    },
    Luminaire {
        name: "sofa-4",
        position: [-1.1, LIGHT_Y, -1.7],
    },
    Luminaire {
        name: "table-1",
        position: [1.7, LIGHT_Y, -0.3],
    },
    Luminaire {
        name: "table-2",
        position: [2.3, LIGHT_Y, -0.3],
    },
    Luminaire {
        name: "table-3",
        position: [1.7, LIGHT_Y, 0.3],
    },
    Luminaire {
        name: "table-4",
        position: [2.3, LIGHT_Y, 0.3],
    },
];

fn living_room() -> (Mesh, Vec<Material>) {
    let materials = vec![
        Material {
            name: "floor_oak",
            kd: [0.46, 0.33, 0.22],
            ks: 0.04,
            ns: 60.0,
        },
        Material {
            name: "wall_paint",
            kd: [0.78, 0.77, 0.74],
            ks: 0.0,
            ns: 1.0,
        },
        Material {
            name: "ceiling_paint",
            kd: [0.85, 0.85, 0.85],
            ks: 0.0,
            ns: 1.0,
        },
        Material {
            name: "rug_wool",
            kd: [0.55, 0.5, 0.42],
            ks: 0.0,
            ns: 1.0,
        },
        Material {
            name: "sofa_fabric",
            kd: [0.18, 0.28, 0.45],
            ks: 0.01,
            ns: 8.0,
        },
        Material {
            name: "cushion_fabric",
            kd: [0.72, 0.55, 0.25],
            ks: 0.01,
            ns: 8.0,
        },
        Material {
            name: "walnut",
            kd: [0.3, 0.18, 0.1],
            ks: 0.06,
            ns: 80.0,
        },
        Material {
            name: "chair_ash",
            kd: [0.58, 0.45, 0.3],
            ks: 0.04,
            ns: 40.0,
        },
        Material {
            name: "shelf_white",
            kd: [0.82, 0.82, 0.8],
            ks: 0.03,
            ns: 30.0,
        },
        Material {
            name: "book_red",
            kd: [0.55, 0.1, 0.08],
            ks: 0.02,
            ns: 20.0,
        },
        Material {
            name: "book_green",
            kd: [0.12, 0.38, 0.2],
            ks: 0.02,
            ns: 20.0,
        },
        Material {
            name: "book_cream",
            kd: [0.8, 0.74, 0.58],
            ks: 0.02,
            ns: 20.0,
        },
        Material {
            name: "luminaire_white",
            kd: [0.9, 0.9, 0.9],
            ks: 0.2,
            ns: 200.0,
        },
    ];
    let mut m = Mesh::default();

    // The shell: 8 m × 5 m, 2.7 m high, faces inwards. Split into named parts so that a
    // renderer's per-object statistics and a person reading the OBJ both see what is what.
    let (x0, x1, z0, z1) = (-4.0, 4.0, -2.5, 2.5);
    m.object("floor", "floor_oak");
    m.quad([[x0, 0.0, z1], [x1, 0.0, z1], [x1, 0.0, z0], [x0, 0.0, z0]]);
    m.object("ceiling", "ceiling_paint");
    m.quad([
        [x0, CEILING, z0],
        [x1, CEILING, z0],
        [x1, CEILING, z1],
        [x0, CEILING, z1],
    ]);
    m.object("walls", "wall_paint");
    m.quad([
        [x0, 0.0, z0],
        [x1, 0.0, z0],
        [x1, CEILING, z0],
        [x0, CEILING, z0],
    ]); // back, faces +Z
    m.quad([
        [x1, 0.0, z1],
        [x0, 0.0, z1],
        [x0, CEILING, z1],
        [x1, CEILING, z1],
    ]); // front, faces -Z
    m.quad([
        [x0, 0.0, z1],
        [x0, 0.0, z0],
        [x0, CEILING, z0],
        [x0, CEILING, z1],
    ]); // left, faces +X
    m.quad([
        [x1, 0.0, z0],
        [x1, 0.0, z1],
        [x1, CEILING, z1],
        [x1, CEILING, z0],
    ]); // right, faces -X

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
    for (x, z) in [
        (-2.46, -1.11),
        (-1.58, -1.11),
        (-2.46, -0.63),
        (-1.58, -0.63),
    ] {
        m.block([x, 0.0, z], [x + 0.04, 0.36, z + 0.04]);
    }

    // Dining table with six chairs, on the right.
    m.object("dining_table", "walnut");
    m.block([1.2, 0.72, -0.5], [2.8, 0.76, 0.5]);
    for (x, z) in [(1.26, -0.44), (2.68, -0.44), (1.26, 0.38), (2.68, 0.38)] {
        m.block([x, 0.0, z], [x + 0.06, 0.72, z + 0.06]);
    }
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
    (m, materials)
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

fn test_room() -> (Mesh, Vec<Material>) {
    let materials = vec![
        Material {
            name: "floor_grey",
            kd: [0.5, 0.5, 0.5],
            ks: 0.0,
            ns: 1.0,
        },
        Material {
            name: "wall_white",
            kd: [0.8, 0.8, 0.8],
            ks: 0.0,
            ns: 1.0,
        },
    ];
    let mut m = Mesh::default();
    m.object("floor", "floor_grey");
    m.quad([
        [-3.0, 0.0, 2.0],
        [3.0, 0.0, 2.0],
        [3.0, 0.0, -1.5],
        [-3.0, 0.0, -1.5],
    ]);
    m.object("back_wall", "wall_white");
    m.quad([
        [-3.0, 0.0, -1.5],
        [3.0, 0.0, -1.5],
        [3.0, 3.0, -1.5],
        [-3.0, 3.0, -1.5],
    ]);
    (m, materials)
}

fn showroom_floor() -> (Mesh, Vec<Material>) {
    let materials = vec![
        Material {
            name: "showroom_floor",
            kd: [0.35, 0.35, 0.37],
            ks: 0.25,
            ns: 300.0,
        },
        Material {
            name: "showroom_wall",
            kd: [0.7, 0.7, 0.72],
            ks: 0.0,
            ns: 1.0,
        },
    ];
    let mut m = Mesh::default();
    m.object("floor", "showroom_floor");
    m.quad([
        [-6.0, 0.0, 6.0],
        [6.0, 0.0, 6.0],
        [6.0, 0.0, -4.0],
        [-6.0, 0.0, -4.0],
    ]);
    m.object("back_wall", "showroom_wall");
    m.quad([
        [-6.0, 0.0, -4.0],
        [6.0, 0.0, -4.0],
        [6.0, 4.0, -4.0],
        [-6.0, 4.0, -4.0],
    ]);
    (m, materials)
}

const LIVING_ROOM_TOML_HEAD: &str = r#"# The living room of the paper's Fig. 4, 6 and 7: eight ceiling luminaires, four over the sofa
# (sofa-1 … sofa-4, left to right as the camera sees them) and four over the dining table.
# Generated by `cargo xtask scenes`; edit the generator, not this file.

[camera]
position = [0.0, 1.7, 2.4]
look_at = [0.2, 0.8, -1.2]
up = [0.0, 1.0, 0.0]
fov_y_deg = 60.0

[render]
width = 1280
height = 720
exposure_ev = "auto"
ambient_cd_m2 = 0.5
shading = "physical"

[[model]]
path = "living-room.obj"
"#;

fn living_room_toml() -> String {
    let mut out = String::from(LIVING_ROOM_TOML_HEAD);
    for l in &LIVING_ROOM_LIGHTS {
        let [x, y, z] = l.position;
        let _ = write!(
            out,
            "\n[[light]]\nname = \"{}\"\nies = \"downlight.ies\"\nposition = [{}, {}, {}]\n\
             aim = [0.0, -1.0, 0.0]\norient = [1.0, 0.0, 0.0]\nintensity = 1.0\ncct_k = 3000\n\
             enabled = true\n",
            l.name,
            fmt(x),
            fmt(y),
            fmt(z),
        );
    }
    out.push_str(LIVING_ROOM_GRIDS);
    out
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

const TEST_ROOM_TOML: &str = r#"# The preview room: a floor, one back wall and one luminaire aimed down near the wall, so
# both the floor pattern and the wall scallop of a distribution are visible.
# Generated by `cargo xtask scenes`; edit the generator, not this file.

[camera]
position = [0.0, 1.6, 3.2]
look_at = [0.0, 0.9, -1.0]
up = [0.0, 1.0, 0.0]
fov_y_deg = 55.0

[render]
width = 960
height = 720
exposure_ev = "auto"
ambient_cd_m2 = 0.2
shading = "physical"

[[model]]
path = "test-room.obj"

[[light]]
name = "luminaire"
ies = "downlight.ies"
position = [0.0, 2.4, -1.1]
aim = [0.0, -1.0, 0.0]
orient = [1.0, 0.0, 0.0]
intensity = 1.0
enabled = true
"#;

const SHOWROOM_TOML: &str = r#"# The car showroom of the paper: the Kenney sedan (CC0, see License.txt) on a glossy floor
# under four luminaires.
# Generated by `cargo xtask scenes`; edit the generator, not this file.

[camera]
position = [6.0, 3.0, 6.6]
look_at = [0.0, 0.7, 0.0]
up = [0.0, 1.0, 0.0]
fov_y_deg = 45.0

[render]
width = 1280
height = 720
exposure_ev = "auto"
ambient_cd_m2 = 0.3
shading = "physical"

[[model]]
path = "showroom.obj"

[[model]]
path = "sedan.obj"
transform = { translate = [0.0, 0.0, 0.0], rotate_y_deg = 30.0, scale = 1.6 }

[[light]]
name = "front-left"
ies = "downlight.ies"
position = [-3.0, 4.5, 2.5]
aim = [0.6, -1.0, -0.5]
orient = [1.0, 0.0, 0.0]
intensity = 1.0
cct_k = 4000
enabled = true

[[light]]
name = "front-right"
ies = "downlight.ies"
position = [3.0, 4.5, 2.5]
aim = [-0.6, -1.0, -0.5]
orient = [1.0, 0.0, 0.0]
intensity = 1.0
cct_k = 4000
enabled = true

[[light]]
name = "back-left"
ies = "downlight.ies"
position = [-3.0, 4.5, -2.5]
aim = [0.6, -1.0, 0.5]
orient = [1.0, 0.0, 0.0]
intensity = 1.0
cct_k = 4000
enabled = true

[[light]]
name = "back-right"
ies = "downlight.ies"
position = [3.0, 4.5, -2.5]
aim = [-0.6, -1.0, 0.5]
orient = [1.0, 0.0, 0.0]
intensity = 1.0
cct_k = 4000
enabled = true
"#;

/// The luminaire every demo scene uses by default: BEGA 50899.2K3, an LED downlight of 1221 lm
/// (copied byte for byte from the corpus; see fixtures/scenes/SOURCES.md).
const DOWNLIGHT: &str = "ies/mrdoob+three.js/06b4cfdc8805709e767b5e2e904be8ad.ies";

/// Writes every scene into `fixtures/scenes/`. Files are rewritten only when their content
/// changes, so running the task twice leaves the tree (and file times) untouched.
pub fn run(root: &Path, args: &[String]) -> Result<()> {
    if let Some(arg) = args.first() {
        bail!("`cargo xtask scenes` takes no arguments, got `{arg}`");
    }
    for line in generate(
        &root.join("../shared/corpus"),
        &root.join("fixtures/scenes"),
    )? {
        println!("{line}");
    }
    Ok(())
}

/// Writes every scene into `out` (one folder per scene), copying the downlight and the Kenney
/// sedan from the shared `corpus`; returns one summary line per scene.
pub fn generate(corpus: &Path, out: &Path) -> Result<Vec<String>> {
    let downlight = fs::read(corpus.join(DOWNLIGHT)).with_context(|| {
        format!(
            "cannot read the corpus file {} (the shared corpus must sit beside the checkout)",
            corpus.join(DOWNLIGHT).display()
        )
    })?;
    let folder = |name: &str| -> Result<std::path::PathBuf> {
        let dir = out.join(name);
        fs::create_dir_all(&dir).with_context(|| format!("cannot create {}", dir.display()))?;
        Ok(dir)
    };
    let mut summary = Vec::new();

    let (mesh, materials) = living_room();
    let dir = folder("living-room")?;
    let header = "The living room of the paper's figures, generated by `cargo xtask scenes`.";
    write(
        &dir.join("living-room.obj"),
        mesh.to_obj("living-room.mtl", header).as_bytes(),
    )?;
    write(&dir.join("living-room.mtl"), to_mtl(&materials).as_bytes())?;
    write(&dir.join("living-room.toml"), living_room_toml().as_bytes())?;
    write(&dir.join("downlight.ies"), &downlight)?;
    summary.push(format!(
        "living-room: {} triangles, 8 lights",
        mesh.triangle_count()
    ));

    let (mesh, materials) = test_room();
    let dir = folder("test-room")?;
    let header = "The preview test room, generated by `cargo xtask scenes`.";
    write(
        &dir.join("test-room.obj"),
        mesh.to_obj("test-room.mtl", header).as_bytes(),
    )?;
    write(&dir.join("test-room.mtl"), to_mtl(&materials).as_bytes())?;
    write(&dir.join("test-room.toml"), TEST_ROOM_TOML.as_bytes())?;
    write(&dir.join("downlight.ies"), &downlight)?;
    summary.push(format!(
        "test-room: {} triangles, 1 light",
        mesh.triangle_count()
    ));

    let (mesh, materials) = showroom_floor();
    let dir = folder("showroom")?;
    let header = "The showroom floor and wall, generated by `cargo xtask scenes`.";
    write(
        &dir.join("showroom.obj"),
        mesh.to_obj("showroom.mtl", header).as_bytes(),
    )?;
    write(&dir.join("showroom.mtl"), to_mtl(&materials).as_bytes())?;
    write(&dir.join("showroom.toml"), SHOWROOM_TOML.as_bytes())?;
    write(&dir.join("downlight.ies"), &downlight)?;
    let kenney = corpus.join("obj/kenney_car_kit_sedan");
    for name in ["sedan.obj", "sedan.mtl", "License.txt"] {
        let bytes = fs::read(kenney.join(name))
            .with_context(|| format!("cannot read {}", kenney.join(name).display()))?;
        write(&dir.join(name), &bytes)?;
    }
    summary.push(format!(
        "showroom: {} triangles + the Kenney sedan, 4 lights",
        mesh.triangle_count()
    ));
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
        generate(&root.join("../shared/corpus"), fresh).unwrap();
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
        let (mesh, _) = living_room();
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
        let (mesh, _) = living_room();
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
            assert!(y < CEILING && y > 2.0, "{}", l.name);
            assert!(x.abs() < 4.0 && z.abs() < 2.5, "{}", l.name);
        }
        let toml = living_room_toml();
        assert_eq!(toml.matches("[[light]]").count(), 8);
    }
}
