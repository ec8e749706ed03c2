//! `gonio new room`: the files it writes, checked against hand computations: the OBJ closed
//! and facing into the room (edges, the divergence theorem, the renderer's own normals), its
//! floor area and volume, the MTL's reflectances, the grid on the work plane inside the border,
//! and `gonio calc` running on the result, with and without a luminaire.

use std::collections::HashMap;
use std::path::Path;

use crate::{gonio, repo, stderr};

type V3 = [f64; 3];

/// A 6 × 4 × 2.8 m office required to reach 500 lx and U0 0.6 (EN 12464-1's office).
pub const OFFICE: [&str; 6] = [
    "--size",
    "6x4x2.8",
    "--required-lux",
    "500",
    "--required-u0",
    "0.6",
];

fn sub(a: V3, b: V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn cross(a: V3, b: V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn dot(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// An OBJ read by hand: vertices, normals, and per triangle its corners' indices, its `vn`
/// and its `usemtl`.
struct Obj {
    v: Vec<V3>,
    vn: Vec<V3>,
    faces: Vec<([usize; 3], usize, String)>,
}

fn read_obj(text: &str) -> Obj {
    let mut obj = Obj {
        v: vec![],
        vn: vec![],
        faces: vec![],
    };
    let mut material = String::new();
    for line in text.lines() {
        let w: Vec<&str> = line.split_whitespace().collect();
        let num = |s: &str| s.parse::<f64>().unwrap();
        match w.first().copied() {
            Some("v") => obj.v.push([num(w[1]), num(w[2]), num(w[3])]),
            Some("vn") => obj.vn.push([num(w[1]), num(w[2]), num(w[3])]),
            Some("usemtl") => material = w[1].to_string(),
            Some("f") => {
                assert_eq!(w.len(), 4, "triangles only: {line}");
                let parts: Vec<(usize, usize)> = w[1..]
                    .iter()
                    .map(|c| {
                        let (v, n) = c.split_once("//").expect("v//vn");
                        (
                            v.parse::<usize>().unwrap() - 1,
                            n.parse::<usize>().unwrap() - 1,
                        )
                    })
                    .collect();
                assert!(parts.iter().all(|p| p.1 == parts[0].1), "flat faces");
                obj.faces.push((
                    [parts[0].0, parts[1].0, parts[2].0],
                    parts[0].1,
                    material.clone(),
                ));
            }
            _ => {}
        }
    }
    obj
}

impl Obj {
    fn corners(&self, f: [usize; 3]) -> [V3; 3] {
        f.map(|i| self.v[i])
    }

    /// Asserts that every edge is shared by exactly two triangles, run once each way (closed and
    /// consistently wound). Edges are keyed by the corners' coordinates, not by index, so two
    /// vertices at one place would not hide a gap.
    fn assert_closed(&self) {
        let key = |p: V3| p.map(|c| (c * 1e6).round() as i64);
        let mut directed: HashMap<([i64; 3], [i64; 3]), usize> = HashMap::new();
        for (f, _, _) in &self.faces {
            let c = self.corners(*f);
            for k in 0..3 {
                *directed
                    .entry((key(c[k]), key(c[(k + 1) % 3])))
                    .or_default() += 1;
            }
        }
        for (&(a, b), &n) in &directed {
            assert_eq!(n, 1, "edge {a:?} → {b:?} is used {n} times the same way");
            assert_eq!(
                directed.get(&(b, a)),
                Some(&1),
                "edge {a:?} → {b:?} has no triangle on its other side"
            );
        }
    }

    /// The signed volume by the divergence theorem, Σ v0 · (v1 × v2) / 6: positive when the
    /// faces point out of the solid, negative when they point into it.
    fn signed_volume(&self) -> f64 {
        self.faces
            .iter()
            .map(|(f, _, _)| {
                let [a, b, c] = self.corners(*f);
                dot(a, cross(b, c)) / 6.0
            })
            .sum()
    }

    /// The area of the triangles of material `m`.
    fn area(&self, m: &str) -> f64 {
        self.faces
            .iter()
            .filter(|(_, _, mm)| mm == m)
            .map(|(f, _, _)| {
                let [a, b, c] = self.corners(*f);
                let n = cross(sub(b, a), sub(c, a));
                dot(n, n).sqrt() / 2.0
            })
            .sum()
    }
}

/// `gonio new room DIR ARGS…`, which must succeed; the three files' text.
fn new_room(dir: &Path, args: &[&str]) -> (String, String, String) {
    let mut all = vec!["new", "room", dir.to_str().unwrap()];
    all.extend_from_slice(args);
    let out = gonio(&all);
    assert_eq!(out.status.code(), Some(0), "{args:?}: {}", stderr(&out));
    let read = |n: &str| std::fs::read_to_string(dir.join(n)).unwrap();
    (read("room.toml"), read("room.obj"), read("room.mtl"))
}

/// Takes the `# ` off the example `[[light]]` of a scene `gonio new room` wrote and copies the
/// test room's downlight beside it, as the file tells a user to.
pub fn with_example_light(scene: &Path) {
    std::fs::copy(
        repo().join("fixtures/scenes/test-room/downlight.ies"),
        scene.with_file_name("downlight.ies"),
    )
    .unwrap();
    let text = std::fs::read_to_string(scene).unwrap();
    let mut in_example = false;
    let lit: Vec<String> = text
        .lines()
        .map(|l| {
            if l == "# [[light]]" {
                in_example = true;
            }
            if in_example && !l.starts_with("# ") {
                in_example = false;
            }
            match l.strip_prefix("# ") {
                Some(rest) if in_example => rest.to_string(),
                _ => l.to_string(),
            }
        })
        .collect();
    assert!(
        lit.iter().any(|l| l == "[[light]]"),
        "no example light in:\n{text}"
    );
    std::fs::write(scene, lit.join("\n") + "\n").unwrap();
}

/// The shoelace area of `"x,z x,z …"`, written out again here.
fn shoelace(floor: &str) -> f64 {
    let p: Vec<[f64; 2]> = floor
        .split_whitespace()
        .map(|w| {
            let (x, z) = w.split_once(',').unwrap();
            [x.parse().unwrap(), z.parse().unwrap()]
        })
        .collect();
    let mut s = 0.0;
    for i in 0..p.len() {
        let (a, b) = (p[i], p[(i + 1) % p.len()]);
        s += a[0] * b[1] - b[0] * a[1];
    }
    (s / 2.0).abs()
}

/// Every triangle of the room as the renderer loads it (its own vertex normals) must face the
/// room's inside: a step of 1 cm along the normal from the triangle's centroid lands inside
/// the solid, which `inside` says.
fn assert_renderer_sees_it_from_inside(scene: &Path, inside: &dyn Fn(V3) -> bool) {
    let text = std::fs::read_to_string(scene).unwrap();
    let assets = gonio_files::FsAssets::beside(scene);
    let loaded = gonio_render::Scene::load(&text, &scene.display().to_string(), &assets).unwrap();
    assert!(loaded.warnings.is_empty(), "{:?}", loaded.warnings);
    assert!(loaded.lights.is_empty());
    let mesh = &loaded.mesh;
    assert!(mesh.triangle_count() > 0);
    for t in mesh.indices.chunks(3) {
        let vs = [0, 1, 2].map(|k| mesh.vertices[t[k] as usize]);
        let p = vs.map(|v| v.position.map(f64::from));
        let geometric = cross(sub(p[1], p[0]), sub(p[2], p[0]));
        let centroid = [0, 1, 2].map(|k| (p[0][k] + p[1][k] + p[2][k]) / 3.0);
        for v in vs {
            let n = v.normal.map(f64::from);
            assert!(dot(n, geometric) > 0.0, "vertex normal against the winding");
            let q = [0, 1, 2].map(|k| centroid[k] + 0.01 * n[k]);
            assert!(
                inside(q),
                "the triangle at {centroid:?} faces out of the room"
            );
        }
    }
}

#[test]
fn a_rectangular_room_is_closed_faces_inwards_and_measures_its_size() {
    let dir = tempfile::tempdir().unwrap();
    let (scene, obj, mtl) = new_room(dir.path(), &OFFICE);
    let o = read_obj(&obj);
    o.assert_closed();
    // 6 × 4 × 2.8 = 67.2 m³, negative: the faces point into the room.
    let v = o.signed_volume();
    assert!((v + 67.2).abs() < 1e-9, "signed volume {v}");
    assert!((o.area("floor") - 24.0).abs() < 1e-9);
    assert!((o.area("ceiling") - 24.0).abs() < 1e-9);
    // The perimeter 2 × (6 + 4) = 20 m, 2.8 m high.
    assert!((o.area("walls") - 56.0).abs() < 1e-9);
    // Centred on the origin, floor at y = 0.
    for p in &o.v {
        assert!(
            p[0].abs() <= 3.0 + 1e-12 && p[2].abs() <= 2.0 + 1e-12,
            "{p:?}"
        );
        assert!(p[1] == 0.0 || p[1] == 2.8, "{p:?}");
    }
    // Each face's vn agrees with its winding; the floor faces up and the ceiling down.
    for (f, n, m) in &o.faces {
        let [a, b, c] = o.corners(*f);
        let g = cross(sub(b, a), sub(c, a));
        let len = dot(g, g).sqrt();
        assert!(
            dot(g, o.vn[*n]) / len > 1.0 - 1e-9,
            "{m}: vn against the winding"
        );
        match m.as_str() {
            "floor" => assert!(g[1] > 0.0),
            "ceiling" => assert!(g[1] < 0.0),
            _ => assert!(g[1].abs() < 1e-12),
        }
    }
    assert_renderer_sees_it_from_inside(&dir.path().join("room.toml"), &|q| {
        q[0].abs() < 3.0 && q[2].abs() < 2.0 && q[1] > 0.0 && q[1] < 2.8
    });

    // The MTL's Kd are the default reflectances, 70 / 50 / 20 %.
    let mut kd: HashMap<String, Vec<f64>> = HashMap::new();
    let mut current = String::new();
    for line in mtl.lines() {
        let w: Vec<&str> = line.split_whitespace().collect();
        match w.first().copied() {
            Some("newmtl") => current = w[1].to_string(),
            Some("Kd") => {
                kd.insert(
                    current.clone(),
                    w[1..].iter().map(|x| x.parse().unwrap()).collect(),
                );
            }
            _ => {}
        }
    }
    assert_eq!(kd["ceiling"], [0.7; 3]);
    assert_eq!(kd["walls"], [0.5; 3]);
    assert_eq!(kd["floor"], [0.2; 3]);

    // One grid on the work plane, 0.5 m in from the walls, with the requirements given.
    let grids = gonio_calc::parse_grids(&scene, "room.toml").unwrap();
    assert_eq!(grids.len(), 1);
    let g = &grids[0];
    assert_eq!((g.required_lux, g.required_u0), (Some(500.0), Some(0.6)));
    assert_eq!(g.normal, [0.0, 1.0, 0.0]);
    // 5 m × 3 m after the border; EN 12464-1: p = 0.2 · 5^log10(5) = 0.6157 m, so
    // ceil(5 / 0.6157) = 9 by ceil(3 / 0.6157) = 5 points.
    assert!((g.spacing - 0.2 * 5f64.powf(5f64.log10())).abs() < 1e-12);
    assert_eq!((g.nx, g.ny), (9, 5));
    for p in g.points() {
        assert!((p[1] - 0.8).abs() < 1e-12, "{p:?}");
        assert!(
            p[0].abs() < 2.5 && p[2].abs() < 1.5,
            "{p:?} is in the border"
        );
    }
    // The camera stands inside the room.
    let desc = gonio_render::scene::parse_scene(&scene, "room.toml").unwrap();
    let eye = desc.camera.position;
    assert!(eye[0].abs() < 3.0 && eye[2].abs() < 2.0 && eye[1] > 0.0 && eye[1] < 2.8);
}

#[test]
fn an_l_shaped_floor_in_either_winding_gives_the_polygon_s_area() {
    let floor = "-3,-2 3,-2 3,0 0,0 0,2 -3,2";
    let reversed = "-3,2 0,2 0,0 3,0 3,-2 -3,-2";
    // By hand: 6 × 4 − 3 × 2 = 18 m², as the shoelace formula says.
    assert!((shoelace(floor) - 18.0).abs() < 1e-12);
    let inside_l = |q: V3| {
        q[1] > 0.0 && q[1] < 2.7 && q[0] > -3.0 && q[2] > -2.0 && {
            (q[0] < 3.0 && q[2] < 0.0) || (q[0] < 0.0 && q[2] < 2.0)
        }
    };
    for f in [floor, reversed] {
        let dir = tempfile::tempdir().unwrap();
        let (scene, obj, _) = new_room(dir.path(), &["--floor", f, "--height", "2.7"]);
        let o = read_obj(&obj);
        o.assert_closed();
        assert!((o.area("floor") - shoelace(f)).abs() < 1e-9);
        assert!((o.area("ceiling") - shoelace(f)).abs() < 1e-9);
        // The perimeter: 6 + 2 + 3 + 2 + 3 + 4 = 20 m.
        assert!((o.area("walls") - 20.0 * 2.7).abs() < 1e-9);
        let v = o.signed_volume();
        assert!((v + shoelace(f) * 2.7).abs() < 1e-9, "signed volume {v}");
        assert_renderer_sees_it_from_inside(&dir.path().join("room.toml"), &inside_l);

        // The work plane: every point 0.8 m up, on the floor and at least 0.5 m from every wall.
        let grids = gonio_calc::parse_grids(&scene, "room.toml").unwrap();
        assert!(!grids.is_empty());
        let walls: Vec<([f64; 2], [f64; 2])> = {
            let p: Vec<[f64; 2]> = [
                [-3., -2.],
                [3., -2.],
                [3., 0.],
                [0., 0.],
                [0., 2.],
                [-3., 2.],
            ]
            .to_vec();
            (0..6).map(|i| (p[i], p[(i + 1) % 6])).collect()
        };
        let distance = |q: [f64; 2], (a, b): ([f64; 2], [f64; 2])| {
            let d = [b[0] - a[0], b[1] - a[1]];
            let t = (((q[0] - a[0]) * d[0] + (q[1] - a[1]) * d[1]) / (d[0] * d[0] + d[1] * d[1]))
                .clamp(0.0, 1.0);
            (q[0] - a[0] - t * d[0]).hypot(q[1] - a[1] - t * d[1])
        };
        let mut points = 0;
        for g in &grids {
            for p in g.points() {
                points += 1;
                assert!((p[1] - 0.8).abs() < 1e-12);
                assert!(inside_l([p[0], 1.0, p[2]]), "{p:?} is off the floor");
                for w in &walls {
                    assert!(
                        distance([p[0], p[2]], *w) >= 0.5 - 1e-9,
                        "{p:?} is in the border"
                    );
                }
            }
        }
        // The part 0.5 m from the walls is 5 × 1 + 2 × 2 = 9 m²; at p = 0.2 · 5^log10(5) =
        // 0.616 m that is at least 9 / 0.616² ≈ 24 cells' worth.
        assert!(points >= 24, "{points} points");
        let covered: f64 = grids
            .iter()
            .map(|g| dot(g.u, g.u).sqrt() * dot(g.v, g.v).sqrt())
            .sum();
        assert!((covered - 9.0).abs() < 1e-9, "the grids cover {covered} m²");
    }
}

#[test]
fn calc_runs_on_the_room_at_once_and_lights_it_once_a_luminaire_is_added() {
    let dir = tempfile::tempdir().unwrap();
    new_room(dir.path(), &["--size", "6x4x2.8", "--required-lux", "100"]);
    let scene = dir.path().join("room.toml");
    let calc = |args: &[&str]| {
        let mut all = vec!["calc", scene.to_str().unwrap(), "--json"];
        all.extend_from_slice(args);
        let out = gonio(&all);
        assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
        serde_json::from_slice::<serde_json::Value>(&out.stdout).unwrap()
    };
    // No luminaires: the scene is valid and every point gets 0 lx, so the requirement fails.
    let dark = calc(&[]);
    assert_eq!(dark["lights"].as_u64(), Some(0), "{dark}");
    assert_eq!(dark["grids"][0]["e_avg"].as_f64(), Some(0.0));
    assert_eq!(dark["pass"].as_bool(), Some(false));

    with_example_light(&scene);
    let one = calc(&["--direct-only"]);
    assert_eq!(one["lights"].as_u64(), Some(1), "{one}");
    // The example hangs 5 cm under the ceiling above the middle of the floor, aimed down: the
    // work plane's middle point (a grid point: 9 × 5 cells centred on the origin) is 2.8 − 0.05
    // − 0.8 = 1.95 m below it and gets the file's nadir candela (its first value, 2160.3 cd)
    // over 1.95², 568.1 lx; a little less, never more, since the bake stores texel means and the
    // candela fall steeply from the nadir (2160.3 to 1896.0 at 5°).
    let points = one["grids"][0]["points"].as_array().unwrap();
    let below = points
        .iter()
        .find(|p| p[0].as_f64().unwrap().abs() < 1e-9 && p[2].as_f64().unwrap().abs() < 1e-9)
        .expect("a point in the middle");
    let e = below[3].as_f64().unwrap();
    let want = 2160.3 / (1.95f64 * 1.95);
    assert!(
        e <= want * 1.0001 && e > want * 0.97,
        "{e} lx below the light, {want} by hand"
    );
}

#[test]
fn bad_rooms_and_existing_files_are_refused_with_exit_code_2() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path().to_str().unwrap();
    let cases: &[(&[&str], &str)] = &[
        (&["--size", "6x0x2.8"], "the depth"),
        (&["--size", "6x4"], "width x depth x height"),
        (
            &["--floor", "0,0 2,2 2,0 0,2", "--height", "2.7"],
            "crosses itself",
        ),
        (&["--floor", "0,0 1,0 2,0", "--height", "2.7"], "no area"),
        (
            &["--floor", "0,0 4,0 4,a", "--height", "2.7"],
            "point 3 `4,a`",
        ),
        (&["--floor", "0,0 4,0 4,4", "--height", "0"], "--height"),
        (
            &["--size", "6x4x2.8", "--reflectances", "70/50/120"],
            "floor's `120`",
        ),
        (
            &["--size", "6x4x2.8", "--reflectances", "70/96/20"],
            "above 95 %",
        ),
        (
            &["--size", "6x4x2.8", "--reflectances", "70/50"],
            "ceiling/walls/floor",
        ),
        (&["--size", "6x4x2.8", "--work-plane", "3"], "--work-plane"),
        (
            &["--size", "6x4x2.8", "--border", "2"],
            "no part of the floor",
        ),
        (
            &["--size", "6x4x2.8", "--required-u0", "1.5"],
            "--required-u0",
        ),
    ];
    for (args, says) in cases {
        let mut all = vec!["new", "room", d];
        all.extend_from_slice(args);
        let out = gonio(&all);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", stderr(&out));
        assert!(stderr(&out).contains(says), "{args:?}: {}", stderr(&out));
        assert!(
            !dir.path().join("room.toml").exists(),
            "{args:?} wrote a file"
        );
    }

    // An existing file of DIR is kept, and nothing is written, unless --force.
    std::fs::write(dir.path().join("room.obj"), "mine").unwrap();
    let out = gonio(&["new", "room", d, "--size", "6x4x2.8"]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(
        stderr(&out).contains("room.obj already exists"),
        "{}",
        stderr(&out)
    );
    assert!(stderr(&out).contains("--force"), "{}", stderr(&out));
    assert_eq!(
        std::fs::read_to_string(dir.path().join("room.obj")).unwrap(),
        "mine"
    );
    assert!(!dir.path().join("room.toml").exists());
    let out = gonio(&["new", "room", d, "--size", "6x4x2.8", "--force"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(
        std::fs::read_to_string(dir.path().join("room.obj"))
            .unwrap()
            .contains("mtllib room.mtl")
    );
}
