//! The bench's tests of the whole: the `--quick` run end to end, and the report's extension
//! point for experiments that keep their rows under their own name.

use super::*;

/// The shadow section of a quick report: every documented key, positive finite times, and
/// face counts that follow from the scene: its eight lights are one downlight aimed down, so
/// moving all of them renders eight times the faces of moving one, at any map size, and the
/// grid of copies of that downlight renders that many per light on its first frame.
fn check_shadows(sh: &serde_json::Value, config: &Config) {
    let positive = |row: &serde_json::Value, key: &str| {
        let v = row[key]
            .as_f64()
            .unwrap_or_else(|| panic!("{key} missing in {row}"));
        assert!(v.is_finite() && v > 0.0, "{key} = {v} in {row}");
    };
    for key in [
        "unshadowed_ms",
        "shadowed_ms",
        "ratio",
        "pair_ratio",
        "move_one_light_ms",
        "move_one_light_pair_ratio",
        "move_all_lights_ms",
        "move_all_lights_pair_ratio",
    ] {
        positive(sh, key);
    }
    assert_eq!(sh["lights"], 8);
    assert_eq!(sh["map_size"], config.shadow_map_size);
    let one = sh["move_one_light_faces"].as_u64().unwrap();
    assert!((1..=6).contains(&one), "a cube has six faces: {one}");
    assert_eq!(sh["move_all_lights_faces"].as_u64().unwrap(), 8 * one);
    let sizes = sh["sizes"].as_array().unwrap();
    let asked: Vec<u64> = sizes
        .iter()
        .map(|r| r["requested"].as_u64().unwrap())
        .collect();
    let used: Vec<u64> = sizes
        .iter()
        .map(|r| r["map_size"].as_u64().unwrap())
        .collect();
    let want: Vec<u64> = config.shadow_sizes.iter().map(|&n| n.into()).collect();
    assert_eq!(asked, want);
    assert_eq!(used, want, "the budget must hold the size asked for");
    for row in sizes {
        positive(row, "cached_ms");
        positive(row, "move_one_light_ms");
        positive(row, "pair_ratio");
        assert_eq!(row["faces"].as_u64().unwrap(), one);
    }
    let many = &sh["many_lights"];
    assert_eq!(
        many["lights"].as_u64().unwrap(),
        config.shadow_many_lights as u64
    );
    for key in ["unshadowed_ms", "shadowed_ms", "ratio", "first_frame_ms"] {
        positive(many, key);
    }
    assert_eq!(
        many["first_frame_faces"].as_u64().unwrap(),
        config.shadow_many_lights as u64 * one
    );
}

/// The office section of a quick report: a row per light count of the smoke run, each with
/// positive times (or the renderer's refusal), first frames that render six faces per light at
/// most and at least one, a moved light rendering at most six, and the calculation on the
/// office's 400 lights with a lit work plane.
fn check_office(office: &serde_json::Value) {
    let rows = office["rows"].as_array().expect("office rows");
    let lights: Vec<u64> = rows.iter().map(|r| r["lights"].as_u64().unwrap()).collect();
    assert_eq!(lights, [2, 3, 2, 3], "exact, then at a relative tolerance");
    assert_eq!(rows[2]["layout"], "grid, tolerance 0.02");
    // The cut rows' error against the exact frame: within the tolerance.
    for r in &rows[2..] {
        if r["refused"].is_string() {
            continue;
        }
        let share = r["error"]["max_share"].as_f64().unwrap();
        assert!(
            (0.0..=1.0).contains(&share),
            "{share} of the allowance in {r}"
        );
    }
    for r in rows {
        if r["refused"].is_string() {
            continue;
        }
        for key in ["cached_ms", "first_frame_ms", "moved_light_ms"] {
            let v = r[key].as_f64().unwrap();
            assert!(v.is_finite() && v > 0.0, "{key} = {v} in {r}");
        }
        let n = r["lights"].as_u64().unwrap();
        let first = r["first_frame_faces"].as_u64().unwrap();
        assert!((n..=6 * n).contains(&first), "{first} faces for {n} lights");
        let moved = r["moved_light_faces"].as_u64().unwrap();
        assert!((1..=6).contains(&moved), "{moved} faces for one light");
    }
    // The oracle: a row per grid lighting, lit points, and per tolerance a count of lights
    // within 0..=lights, fewer (or as many) for 5 % than for 1 %.
    let oracle = office["oracle"].as_array().expect("office oracle");
    let counted: Vec<u64> = oracle
        .iter()
        .map(|o| o["lights"].as_u64().unwrap())
        .collect();
    assert_eq!(counted, [2, 3]);
    for o in oracle {
        assert!(o["points"].as_u64().unwrap() > 0, "{o}");
        let n = o["lights"].as_f64().unwrap();
        let needed: Vec<f64> = o["needed"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect();
        assert_eq!(needed.len(), 4, "{o}");
        assert!(needed.iter().all(|k| (0.0..=n).contains(k)), "{o}");
        assert!(needed[3] <= needed[1], "{o}");
    }
    // The far-field estimate: one run over lit points, errors ≥ 0 with the 99th percentile no
    // larger than the largest, and the far part a fraction of the light.
    let far = office["far_field"].as_array().expect("office far field");
    assert_eq!(far.len(), 1);
    let f = &far[0];
    assert_eq!(f["lights"], 32);
    assert!(f["points"].as_u64().unwrap() > 0, "{f}");
    let (p99, max) = (
        f["error_p99"].as_f64().unwrap(),
        f["error_max"].as_f64().unwrap(),
    );
    assert!(
        f["error_mean"].as_f64().unwrap() >= 0.0 && p99 <= max,
        "{f}"
    );
    let share = f["far_share"].as_f64().unwrap();
    assert!((0.0..=1.0 + 1e-9).contains(&share), "{f}");
    let calc = &office["calc"];
    assert_eq!(calc["lights"], 400);
    for key in ["median_ms", "e_avg"] {
        let v = calc[key].as_f64().unwrap();
        assert!(v.is_finite() && v > 0.0, "{key} = {v} in {calc}");
    }
}

/// The smoke run the issue asks CI to do: the whole bench on tiny sizes, checking the report's
/// structure and that every time is positive and finite (never their values).
#[test]
fn quick_bench_writes_a_report_of_the_documented_shape() {
    let config = Config::quick();
    let report =
        measure(&crate::workspace_root().unwrap(), &config, &mut |_| {}).expect("quick bench");
    let json: serde_json::Value = serde_json::to_value(&report).unwrap();
    for key in ["adapter", "backend", "timing"] {
        assert!(
            json[key].as_str().is_some_and(|s| !s.is_empty()),
            "{key} in {json}"
        );
    }
    let fields = [
        "triangles",
        "lights",
        "width",
        "height",
        "frames",
        "point_ms",
        "goniometric_ms",
        "ratio",
        "pair_ratio",
    ];
    let check = |row: &serde_json::Value| {
        for f in fields {
            assert!(row[f].is_number(), "{f} missing in {row}");
        }
        for f in ["point_ms", "goniometric_ms", "ratio", "pair_ratio"] {
            let v = row[f].as_f64().unwrap();
            assert!(v.is_finite() && v > 0.0, "{f} = {v} in {row}");
        }
    };
    check(&json["paper"]);
    assert_eq!(json["paper"]["width"], 64);
    // Interreflections: the living room cut into patches, rays cast, lights solved, the calc
    // and the frames timed; the catalogue's section written.
    let indirect = json["indirect"].as_array().expect("indirect rows");
    assert_eq!(indirect.len(), 1);
    for f in [
        "patches",
        "rays",
        "transfer_ms",
        "solve_ms",
        "resolve_ms",
        "calc_ms",
        "frame_ratio",
    ] {
        let v = indirect[0][f]
            .as_f64()
            .unwrap_or_else(|| panic!("{f} in {}", indirect[0]));
        assert!(v.is_finite() && v > 0.0, "indirect {f} = {v}");
    }
    assert_eq!(indirect[0]["lights"], 8);
    check_office(&json["office"]);
    // The office's interreflections by group: the quick run's copies in one group are one
    // solution, and one per light would hold more.
    let groups = json["office-groups"]
        .as_array()
        .expect("office-groups rows");
    assert_eq!(groups.len(), 1, "{groups:?}");
    assert_eq!(groups[0]["solutions"], 1);
    let (one, per_light) = (
        groups[0]["memory_mib"].as_f64().unwrap(),
        groups[0]["per_light_mib"].as_f64().unwrap(),
    );
    assert!(one > 0.0 && per_light > 0.0, "{}", groups[0]);
    // The fill: a layout found in the quick room, after at least the layout estimated.
    let fill = &json["fill"];
    assert!(fill["layouts"].as_u64().unwrap_or(0) >= 1, "{fill}");
    assert!(fill["found"].is_array(), "{fill}");
    let catalogue = json["catalogue"].as_str().expect("the catalogue section");
    assert!(catalogue.contains("files/s"), "{catalogue}");
    assert_eq!(json["paper"]["lights"], 8);
    for (key, want) in [
        ("lights", config.lights.len()),
        ("triangles", config.triangles.len()),
        ("ldt_size", config.ldt_sizes.len()),
    ] {
        let rows = json[key].as_array().unwrap_or_else(|| panic!("{key}"));
        assert_eq!(rows.len(), want, "{key}");
        rows.iter().for_each(check);
    }
    // Each scaling table's own column: the lights and LDT sizes of the quick run.
    let column = |key: &str| -> Vec<u64> {
        json[key]
            .as_array()
            .unwrap()
            .iter()
            .map(|r| r[key].as_u64().unwrap())
            .collect()
    };
    assert_eq!(column("lights"), [1, 3]);
    assert_eq!(column("ldt_size"), [16, 64]);
    // The 10k row really has at least 10,000 triangles; the 0 row is the untouched room.
    let tris = &json["triangles"].as_array().unwrap();
    assert!(tris[1]["triangles"].as_u64().unwrap() >= 10_000);
    assert!(tris[0]["triangles"].as_u64().unwrap() < 10_000);
    let lookup = json["lookup"].as_array().unwrap();
    assert!(lookup.len() >= 5);
    assert_eq!(lookup.iter().filter(|v| v["shipped"] == true).count(), 1);
    for v in lookup {
        assert!(v["variant"].as_str().is_some_and(|s| !s.is_empty()));
        check(v);
    }
    let formats = json["formats"].as_array().unwrap();
    assert!(formats.iter().any(|f| f["format"] == "R16Float"));
    check_shadows(&json["shadows"], &config);
    // The calculation row: the grid asked for, under the lights asked for, lit.
    let calc = json["calc"].as_array().unwrap();
    assert_eq!(calc.len(), 1);
    assert_eq!(calc[0]["points"], 100);
    assert_eq!(calc[0]["lights"], 3);
    assert!(calc[0]["e_avg"].as_f64().unwrap() > 0.0);
    assert!(calc[0]["median_ms"].as_f64().unwrap() > 0.0);
    let md = markdown(&report);
    assert!(md.contains("## Lights") && md.contains("## Triangles") && md.contains("## LDT size"));
    assert!(md.contains("## Shadows") && md.contains("### Shadow-map size"));
    assert!(md.contains("## Calculation grids"));
    // The JSON round-trips into the same report.
    let back: Report = serde_json::from_value(json).unwrap();
    assert_eq!(back, report);
}

/// What an experiment keeps under its own name comes back as it was stored, from the report
/// and from its JSON (where it is the key `name`, beside the others); a section no run made is
/// not written.
#[test]
fn a_section_stored_by_name_round_trips_through_report_json() {
    #[derive(Debug, PartialEq, Serialize, Deserialize)]
    struct Rows {
        bounces: Vec<u32>,
        ms: f64,
    }
    let mut report = Report::empty(
        "a".into(),
        "b".into(),
        "wall-clock".into(),
        true,
        // Measured figures: a row that was not measured (NaN) is written as null, which does
        // not read back as a number.
        Row {
            point_ms: 1.0,
            goniometric_ms: 1.1,
            ratio: 1.1,
            pair_ratio: 1.1,
            point_wall_ms: 1.2,
            goniometric_wall_ms: 1.3,
            ..Row::not_measured(12)
        },
    );
    report.elapsed_s = 1.5;
    let rows = Rows {
        bounces: vec![1, 2],
        ms: 0.25,
    };
    report.store("indirect", &rows).unwrap();
    let json = serde_json::to_value(&report).unwrap();
    assert_eq!(json["indirect"]["bounces"], serde_json::json!([1, 2]));
    assert_eq!(json["elapsed_s"], 1.5);
    let back: Report = serde_json::from_value(json).unwrap();
    let mut seen = None;
    back.section("indirect", |r: Rows| seen = Some(r));
    assert_eq!(seen, Some(rows));
    let mut other = None;
    back.section("catalogue", |r: Rows| other = Some(r));
    assert_eq!(other, None);
}

fn args(s: &[&str]) -> Vec<String> {
    s.iter().map(|a| a.to_string()).collect()
}

/// Which experiments a command line runs: all by default, `--only` and the old `--only-*`
/// flags pick, `--skip` and `--no-shadows` leave out, in any order; unknown names are refused
/// with the list of experiments.
#[test]
fn the_command_line_picks_experiments_by_name_and_by_the_old_flags() {
    let root = Path::new("/r");
    let runs = |a: &[&str]| -> Vec<&str> {
        let config = parse(root, &args(a)).unwrap().unwrap().config;
        EXPERIMENTS
            .iter()
            .map(|e| e.name)
            .filter(|n| config.runs(n))
            .collect()
    };
    let all = [
        "paper",
        "scaling",
        "shadows",
        "calc",
        "lookup",
        "formats",
        "indirect",
        "catalogue",
        "office",
        "office-groups",
        "fill",
        "area",
    ];
    assert_eq!(runs(&[]), all);
    assert_eq!(runs(&["--quick"]), all);
    assert_eq!(runs(&["--only", "formats,paper"]), ["paper", "formats"]);
    assert_eq!(runs(&["--only-lookup"]), ["lookup"]);
    assert_eq!(runs(&["--only-paper", "--only-calc"]), ["paper", "calc"]);
    assert_eq!(runs(&["--only-shadows"]), ["shadows"]);
    assert_eq!(
        runs(&["--only-indirect", "--only-catalogue"]),
        ["indirect", "catalogue"]
    );
    // Every experiment but those left out, in the table's order.
    let all_but =
        |out: &[&str]| -> Vec<&str> { all.iter().copied().filter(|n| !out.contains(n)).collect() };
    assert_eq!(runs(&["--no-shadows"]), all_but(&["shadows"]));
    assert_eq!(
        runs(&["--skip", "lookup,scaling", "--quick"]),
        all_but(&["lookup", "scaling"])
    );
    assert_eq!(runs(&["--only", "office"]), ["office"]);
    let err = parse(root, &args(&["--only", "paper,nope"])).unwrap_err();
    let msg = format!("{err:#}");
    assert!(
        msg.contains("`nope`") && msg.contains("paper, scaling, shadows"),
        "{msg}"
    );
    assert!(parse(root, &args(&["--only"])).is_err());
    assert!(parse(root, &args(&["--frobnicate"])).is_err());
    assert!(parse(root, &args(&["--help"])).unwrap().is_none());
    // --frames applies to every measurement whether it comes before --quick or after.
    let a = parse(root, &args(&["--frames", "3", "--quick", "--out", "/o"]))
        .unwrap()
        .unwrap();
    assert!(a.config.quick && !a.criterion);
    assert_eq!(a.out, PathBuf::from("/o"));
    let c = &a.config;
    assert_eq!(
        [
            c.paper_frames,
            c.scaling_frames,
            c.shadow_frames,
            c.shadow_move_frames
        ],
        [3; 4]
    );
    assert_eq!(c.shadow_many_frames, 3);
    assert_eq!(c.lights, Config::quick().lights);
}
