//! An `[[array]]` computes exactly what the same lights written out as `[[light]]` tables do:
//! identical lux at every point of a grid, in the test room (floor and back wall) lit by its
//! downlight distribution.

use gonio_scene::MemoryAssets;
use gonio_testkit::fixture;

use crate::run;

const HEAD: &str = "[camera]\nposition = [0.0, 1.6, 3.2]\nlook_at = [0.0, 0.9, -1.0]\n\n\
                    [[model]]\npath = \"test-room.obj\"\n\n\
                    [[grid]]\nname = \"floor\"\nheight = 0.0\nmin = [-2.5, -1.4]\nmax = [3.5, 1.9]\n\
                    spacing = 0.25\n\n\
                    [[grid]]\nname = \"wall\"\norigin = [-2.5, 0.1, -1.45]\nu = [6.0, 0.0, 0.0]\n\
                    v = [0.0, 2.5, 0.0]\nspacing = 0.25\n\n";

fn assets() -> MemoryAssets {
    let mut a = MemoryAssets::new();
    for f in ["test-room.obj", "test-room.mtl", "downlight.ies"] {
        a.insert(f, fixture(&format!("fixtures/scenes/test-room/{f}")));
    }
    a
}

/// A 2 × 3 field over x −1.5…3, z −1…1 at 2.4 m (cells 1.5 m × 1 m), dimmed and warm, and a
/// line of three along the wall, tilted toward it.
const ARRAYS: &str = r#"
[[array]]
name = "field"
photometry = "downlight.ies"
kind = "field"
rows = 2
columns = 3
min = [-1.5, -1.0]
max = [3.0, 1.0]
height = 2.4
intensity = 0.75
cct_k = 3000

[[array]]
name = "wash"
photometry = "downlight.ies"
kind = "line"
from = [-2.0, 2.5, -1.0]
to = [2.0, 2.5, -1.0]
count = 3
aim = [0.0, -1.0, -0.5]
"#;

/// The same nine lights, their positions worked out by hand: field x = −1.5 + 0.75 + 1.5c
/// = −0.75, 0.75, 2.25, z = −1 + 0.5 + r = −0.5, 0.5; the line's ends and midpoint.
fn written_out() -> String {
    let mut s = String::new();
    let field = [
        [-0.75, -0.5],
        [0.75, -0.5],
        [2.25, -0.5],
        [-0.75, 0.5],
        [0.75, 0.5],
        [2.25, 0.5],
    ];
    for (k, [x, z]) in field.iter().enumerate() {
        s += &format!(
            "\n[[light]]\nname = \"field-{}\"\nphotometry = \"downlight.ies\"\nposition = [{x}, 2.4, {z}]\n\
             aim = [0.0, -1.0, 0.0]\nintensity = 0.75\ncct_k = 3000\n",
            k + 1
        );
    }
    for (k, x) in [-2.0, 0.0, 2.0].iter().enumerate() {
        s += &format!(
            "\n[[light]]\nname = \"wash-{}\"\nphotometry = \"downlight.ies\"\nposition = [{x}, 2.5, -1.0]\n\
             aim = [0.0, -1.0, -0.5]\n",
            k + 1
        );
    }
    s
}

#[test]
fn an_array_computes_the_same_lux_as_its_lights_written_out() {
    let assets = assets();
    let (a_scene, grids, arrays) = run(&format!("{HEAD}{ARRAYS}"), &assets);
    let (l_scene, _, lights) = run(&format!("{HEAD}{}", written_out()), &assets);
    assert_eq!(a_scene.lights.len(), 9);
    assert_eq!(a_scene.lights, l_scene.lights);
    for ((g, a), l) in grids.iter().zip(&arrays).zip(&lights) {
        assert!(a.stats.e_avg > 10.0, "{}: {} lx", g.name, a.stats.e_avg);
        assert_eq!(a.lux, l.lux, "{}", g.name);
    }
}
