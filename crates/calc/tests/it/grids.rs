//! Parsing `[[grid]]` tables: geometry, the EN 12464-1 spacing rule, and errors that name
//! file, line, column and key.

use gonio_calc::{Error, Grid, auto_spacing, parse_grids};

const CAMERA: &str = "[camera]\nposition = [0.0, 1.0, 3.0]\nlook_at = [0.0, 0.0, 0.0]\n";

fn grids(body: &str) -> Vec<Grid> {
    parse_grids(&format!("{CAMERA}{body}"), "scene.toml").expect("grids parse")
}

/// The message of the error for `body`, which starts on line 4 of the scene file.
fn error(body: &str) -> String {
    let e = parse_grids(&format!("{CAMERA}{body}"), "scene.toml").expect_err("an error");
    assert!(matches!(e, Error::Grid { .. } | Error::Toml { .. }));
    e.to_string()
}

#[test]
fn the_en_12464_spacing_rule_at_hand_computed_sizes() {
    // p = 0.2 · 5^log10(d): 5^0 = 1, 5^0.69897 = 3.0801, 5^1 = 5, 5^1.39794 = 9.4868, 5^2 = 25.
    for (d, p) in [
        (1.0, 0.2),
        (5.0, 0.61601),
        (10.0, 1.0),
        (25.0, 1.89735),
        (100.0, 5.0),
    ] {
        assert!(
            (auto_spacing(d) - p).abs() < 1e-4,
            "d = {d}: {}",
            auto_spacing(d)
        );
        // Through a grid whose longer side is d (the shorter one half of it).
        let g = &grids(&format!(
            "[[grid]]\nheight = 0.8\nmin = [0.0, 0.0]\nmax = [{d}, {}]\nspacing = \"auto\"\n",
            d / 2.0
        ))[0];
        assert!((g.spacing - p).abs() < 1e-4, "d = {d}: {}", g.spacing);
    }
    // 0.2 · 5^3 = 25 m is capped at 10 m.
    assert_eq!(auto_spacing(1000.0), 10.0);
}

#[test]
fn a_horizontal_plane_has_points_at_cell_centres_facing_up() {
    // 5 m × 3 m with auto spacing 0.616 m: ceil(8.12) = 9 by ceil(4.87) = 5 cells.
    let g =
        &grids("[[grid]]\nname = \"desk\"\nheight = 0.75\nmin = [0.0, -1.0]\nmax = [5.0, 2.0]\n")
            [0];
    assert_eq!(g.name, "desk");
    assert_eq!((g.nx, g.ny), (9, 5));
    assert_eq!(g.normal, [0.0, 1.0, 0.0]);
    assert_eq!(g.maintenance_factor, 1.0);
    assert_eq!((g.required_lux, g.required_u0), (None, None));
    let points = g.points();
    assert_eq!(points.len(), 45);
    let close = |a: [f64; 3], b: [f64; 3]| (0..3).all(|k| (a[k] - b[k]).abs() < 1e-12);
    // First cell: x from 0 to 5/9, z from 2 down to 2 − 3/5.
    assert!(close(points[0], [2.5 / 9.0, 0.75, 1.7]), "{:?}", points[0]);
    assert!(
        close(points[44], [5.0 - 2.5 / 9.0, 0.75, -0.7]),
        "{:?}",
        points[44]
    );
    assert!(
        points
            .iter()
            .all(|p| p[0] > 0.0 && p[0] < 5.0 && p[2] > -1.0 && p[2] < 2.0)
    );
}

#[test]
fn the_border_is_left_out_and_the_rule_uses_what_remains() {
    // 7 m × 5 m less 0.5 m each side: 6 m × 4 m, p = 0.2 · 5^0.77815 = 0.6997 m → 9 × 6.
    let g = &grids(
        "[[grid]]\nheight = 0.8\nmin = [-3.5, -2.5]\nmax = [3.5, 2.5]\nborder = 0.5\n\
         maintenance_factor = 0.8\nrequired_lux = 500\nrequired_u0 = 0.6\n",
    )[0];
    assert_eq!(g.name, "grid-1");
    assert!((g.spacing - 0.69974).abs() < 1e-4, "{}", g.spacing);
    assert_eq!((g.nx, g.ny), (9, 6));
    assert_eq!(g.origin, [-3.0, 0.8, 2.0]);
    assert_eq!((g.u, g.v), ([6.0, 0.0, 0.0], [0.0, 0.0, -4.0]));
    assert_eq!(g.maintenance_factor, 0.8);
    assert_eq!((g.required_lux, g.required_u0), (Some(500.0), Some(0.6)));
}

#[test]
fn a_wall_rectangle_faces_u_cross_v_unless_flipped() {
    let gs = grids(
        "[[grid]]\nname = \"back wall\"\norigin = [-3.5, 0.0, -2.49]\nu = [7.0, 0.0, 0.0]\n\
         v = [0.0, 2.7, 0.0]\nspacing = 0.25\n\n\
         [[grid]]\nname = \"other side\"\norigin = [-3.5, 0.0, -2.49]\nu = [7.0, 0.0, 0.0]\n\
         v = [0.0, 2.7, 0.0]\nspacing = 1\nflip = true\n",
    );
    assert_eq!(gs[0].normal, [0.0, 0.0, 1.0]);
    assert_eq!((gs[0].nx, gs[0].ny), (28, 11));
    assert_eq!(gs[1].normal, [0.0, 0.0, -1.0]);
    assert_eq!((gs[1].nx, gs[1].ny), (7, 3));
}

#[test]
fn a_scene_without_grids_has_none() {
    assert!(grids("").is_empty());
}

#[test]
fn errors_name_file_line_column_and_key() {
    // Line 4 is `[[grid]]`; the values below are on lines 5 onwards.
    let plane = "[[grid]]\nheight = 0.8\nmin = [0.0, 0.0]\n";
    let cases = [
        (
            "[[grid]]\norigin = [0.0, 0.0, 0.0]\nu = [1.0, 0.0, 0.0]\nv = [2.0, 0.0, 0.0]\n",
            "scene.toml:7:5: grid[0].v: ",
            "no area",
        ),
        (
            "[[grid]]\norigin = [0.0, 0.0, 0.0]\nu = [1.0, 0.0, 0.0]\nv = [0.0, 0.0, 0.0]\n",
            "scene.toml:7:5: grid[0].v: ",
            "no area",
        ),
        (
            &format!("{plane}max = [0.0, 4.0]\n"),
            "scene.toml:7:7: grid[0].max: ",
            "no area",
        ),
        (
            &format!("{plane}max = [4.0, 4.0]\nspacing = 0\n"),
            "scene.toml:8:11: grid[0].spacing: ",
            "expected \"auto\" or a spacing > 0",
        ),
        (
            &format!("{plane}max = [4.0, 4.0]\nspacing = -0.5\n"),
            "scene.toml:8:11: grid[0].spacing: ",
            "expected \"auto\" or a spacing > 0",
        ),
        (
            &format!("{plane}max = [4.0, 4.0]\nmaintenance_factor = 0\n"),
            "scene.toml:8:22: grid[0].maintenance_factor: ",
            "0 < MF ≤ 1",
        ),
        (
            &format!("{plane}max = [4.0, 4.0]\nmaintenance_factor = 1.2\n"),
            "scene.toml:8:22: grid[0].maintenance_factor: ",
            "0 < MF ≤ 1",
        ),
        (
            &format!("{plane}max = [4.0, 4.0]\nborder = 2.0\n"),
            "scene.toml:8:10: grid[0].border: ",
            "leaves nothing",
        ),
        (
            &format!("{plane}max = [4.0, 4.0]\nspacing = 0.001\n"),
            "scene.toml:8:11: grid[0].spacing: ",
            "at most 1000000",
        ),
        (
            &format!("{plane}max = [4.0, 4.0]\nspcing = 1.0\n"),
            "scene.toml:8:1: grid[0].spcing: ",
            "unknown field",
        ),
        (
            "[[grid]]\nheight = 1.0\nmin = [0.0, 0.0]\n",
            "grid[0]: ",
            "missing key max",
        ),
        (
            "[[grid]]\nheight = 1.0\norigin = [0.0, 0.0, 0.0]\n",
            "scene.toml:6:10: grid[0].origin: ",
            "not both",
        ),
    ];
    for (body, start, words) in cases {
        let m = error(body);
        assert!(m.contains(start), "{body:?}: {m}");
        assert!(m.contains(words), "{body:?}: {m}");
    }
    // Duplicate names point at the second one, in the second table.
    let m = error(&format!(
        "{plane}max = [1.0, 1.0]\nname = \"a\"\n\n{plane}max = [1.0, 1.0]\nname = \"a\"\n"
    ));
    assert!(
        m.contains("scene.toml:14:8: grid[1].name: duplicate"),
        "{m}"
    );
}
