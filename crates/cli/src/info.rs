//! `gonio info FILE [--json]`: what a lighting designer checks in an IES file (EULUMDAT files
//! go to [`crate::eulumdat_info`], LDT images to [`crate::ldt_info`]).
//!
//! Reads the file (and a `TILT=<file>` next to it), parses it with `gonio-photometry` and
//! renders the [`Summary`] as a table or one JSON object. Rendering is separate from printing so
//! the binary stays a thin shell and the output can be tested without a terminal.

use std::path::{Path, PathBuf};

use gonio_photometry::{Distribution, IesFile, Summary, Tilt, TiltData};
use serde_json::{Map, Value, json};

/// Arguments of `gonio info`.
#[derive(Debug, Clone, clap::Args)]
pub struct Args {
    /// The photometric file (IES LM-63 or EULUMDAT, told apart by content) or LDT image (.hdr,
    /// .exr, .png) to read.
    pub file: PathBuf,
    /// For EULUMDAT files with several lamp sets: the set the numbers are for (from 1).
    #[arg(long, default_value_t = 1)]
    pub lamp_set: usize,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    pub json: bool,
}

pub use crate::Failure;

/// Everything `info` reports about one file.
pub struct Report {
    /// The path as given.
    pub path: PathBuf,
    /// The parsed file.
    pub file: IesFile,
    /// Tilt data read from a separate tilt file, if the IES file names one.
    pub tilt_file: Option<(PathBuf, TiltData)>,
    /// The summary numbers.
    pub summary: Summary,
}

fn read(path: &Path, what: &str) -> Result<Vec<u8>, Failure> {
    std::fs::read(path).map_err(|e| {
        let msg = format!("{}: cannot read {what}: {e}", path.display());
        if matches!(
            e.kind(),
            std::io::ErrorKind::NotFound | std::io::ErrorKind::IsADirectory
        ) {
            Failure::BadInput(msg)
        } else {
            Failure::Failed(msg)
        }
    })
}

/// Read, parse and summarise `path`.
pub fn report(path: &Path) -> Result<Report, Failure> {
    let bytes = read(path, "the IES file")?;
    let file = gonio_photometry::parse(&bytes)
        .map_err(|e| Failure::BadInput(format!("{}: {e}", path.display())))?;
    let tilt_file =
        match &file.tilt {
            Tilt::File(name) => {
                // LM-63: the tilt file sits next to the photometric file.
                let tilt_path = path.parent().unwrap_or(Path::new(".")).join(name);
                let bytes = read(&tilt_path, &format!("the tilt file named by TILT={name}"))
                    .map_err(|f| match f {
                        Failure::Failed(m) | Failure::BadInput(m) => {
                            Failure::BadInput(format!("{}: {m}", path.display()))
                        }
                    })?;
                let data = gonio_photometry::parse_tilt(&bytes)
                    .map_err(|e| Failure::BadInput(format!("{}: {e}", tilt_path.display())))?;
                Some((tilt_path, data))
            }
            _ => None,
        };
    let summary = Summary::with_distribution(&file, &Distribution::from_ies(&file));
    Ok(Report {
        path: path.to_path_buf(),
        file,
        tilt_file,
        summary,
    })
}

/// Run `gonio info`: the text to print on stdout, or the failure.
pub fn run(args: &Args) -> Result<String, Failure> {
    // An LDT image (.hdr/.exr/.png) gets its own report.
    if let Some(ldt) = crate::ldt_info::run(&args.file, args.json) {
        return ldt;
    }
    // EULUMDAT, told from IES by content (its usual extension, .ldt, names our textures too).
    let bytes = read(&args.file, "the photometric file")?;
    if gonio_photometry::sniff(&bytes) == Ok(gonio_photometry::Format::Eulumdat) {
        let file = gonio_photometry::eulumdat::parse(&bytes)
            .map_err(|e| Failure::BadInput(format!("{}: {e}", args.file.display())))?;
        return crate::eulumdat_info::run(&args.file, file, args.lamp_set, args.json);
    }
    if args.lamp_set != 1 {
        return Err(Failure::BadInput(format!(
            "{}: --lamp-set {}: an IES file has one lamp set",
            args.file.display(),
            args.lamp_set
        )));
    }
    let r = report(&args.file)?;
    Ok(if args.json {
        let mut s = serde_json::to_string_pretty(&to_json(&r))
            .map_err(|e| Failure::Failed(e.to_string()))?;
        s.push('\n');
        s
    } else {
        to_table(&r)
    })
}

fn tilt_json(r: &Report) -> Value {
    let data =
        |t: &TiltData| json!({ "geometry": t.geometry, "angles": t.angles, "factors": t.factors });
    match (&r.file.tilt, &r.tilt_file) {
        (Tilt::None, _) => json!({ "kind": "none" }),
        (Tilt::Include(t), _) => json!({ "kind": "include", "data": data(t) }),
        (Tilt::File(name), Some((_, t))) => {
            json!({ "kind": "file", "file": name, "data": data(t) })
        }
        (Tilt::File(name), None) => json!({ "kind": "file", "file": name }),
    }
}

/// The JSON object `--json` prints.
pub fn to_json(r: &Report) -> Value {
    let f = &r.file;
    let s = &r.summary;
    let mut keywords = Map::new();
    for k in &f.keywords {
        // The first value of a repeated keyword is the one that counts.
        keywords
            .entry(k.key.clone())
            .or_insert_with(|| Value::String(k.value.clone()));
    }
    let range = |a: &[f64]| json!([a.first(), a.last()]);
    json!({
        "file": r.path.display().to_string(),
        "format": "IES",
        "version": f.version.as_str(),
        "photometric_type": f.photometric_type.letter().to_string(),
        "vertical_angles": f.vertical_angles.len(),
        "horizontal_angles": f.horizontal_angles.len(),
        "vertical_range_deg": range(&f.vertical_angles),
        "horizontal_range_deg": range(&f.horizontal_angles),
        "max_candela": s.max_candela,
        "max_candela_direction_deg": { "theta": s.max_direction_deg.0, "phi": s.max_direction_deg.1 },
        "nadir_candela": s.nadir_candela,
        "total_flux_lm": s.total_flux_lm,
        "downward_flux_fraction": s.downward_flux_fraction,
        "lamps": f.lamp_count,
        "lumens_per_lamp": (!f.is_absolute()).then_some(f.lumens_per_lamp),
        "lamp_lumens": s.lamp_lumens,
        "absolute_photometry": f.is_absolute(),
        "lor": s.lor,
        "candela_multiplier": f.candela_multiplier,
        "ballast_factor": f.ballast_factor,
        "ballast_lamp_factor": f.ballast_lamp_factor(),
        "file_generation_type": f.file_generation_type(),
        "beam_angle_deg": { "c0_c180": s.beam_angle_deg.c0_c180, "c90_c270": s.beam_angle_deg.c90_c270 },
        "field_angle_deg": { "c0_c180": s.field_angle_deg.c0_c180, "c90_c270": s.field_angle_deg.c90_c270 },
        "input_watts": s.input_watts,
        "efficacy_lm_per_w": s.efficacy_lm_per_w,
        "luminous_opening_m": { "width": f.width_m, "length": f.length_m, "height": f.height_m },
        "tilt": tilt_json(r),
        "keywords": keywords,
        "warnings": f.warnings.iter().map(|w| w.to_string()).collect::<Vec<_>>(),
    })
}

fn opt(v: Option<f64>, f: impl Fn(f64) -> String) -> String {
    v.map(f).unwrap_or_else(|| "—".to_owned())
}

/// The readable table printed without `--json`.
pub fn to_table(r: &Report) -> String {
    use std::fmt::Write;
    let f = &r.file;
    let s = &r.summary;
    let mut out = String::new();
    let mut row = |k: &str, v: String| {
        let _ = writeln!(out, "{k:<22}{v}");
    };
    let range = |a: &[f64]| match (a.first(), a.last()) {
        (Some(x), Some(y)) => format!("{x}°–{y}°"),
        _ => String::new(),
    };
    row("file", r.path.display().to_string());
    row("format", "IES".to_owned());
    row("version", f.version.as_str().to_owned());
    row("photometric type", f.photometric_type.letter().to_string());
    row(
        "angles",
        format!(
            "{} vertical ({}) × {} horizontal ({})",
            f.vertical_angles.len(),
            range(&f.vertical_angles),
            f.horizontal_angles.len(),
            range(&f.horizontal_angles)
        ),
    );
    row(
        "tilt",
        match (&f.tilt, &r.tilt_file) {
            (Tilt::None, _) => "none".to_owned(),
            (Tilt::Include(t), _) => format!("included, {} angles", t.angles.len()),
            (Tilt::File(n), Some((_, t))) => format!("file {n}, {} angles", t.angles.len()),
            (Tilt::File(n), None) => format!("file {n}"),
        },
    );
    row(
        "lamps",
        if f.is_absolute() {
            format!("{} (absolute photometry)", f.lamp_count)
        } else {
            format!(
                "{} × {} lm = {} lm",
                f.lamp_count,
                f.lumens_per_lamp,
                s.lamp_lumens.unwrap_or(0.0)
            )
        },
    );
    row(
        "factors",
        format!(
            "candela multiplier {}, ballast factor {}{}",
            f.candela_multiplier,
            f.ballast_factor,
            f.ballast_lamp_factor()
                .map(|b| format!(", ballast-lamp factor {b}"))
                .unwrap_or_default()
        ),
    );
    row("total flux", format!("{:.1} lm", s.total_flux_lm));
    row(
        "max candela",
        format!(
            "{:.1} cd at θ {:.1}°, φ {:.1}°",
            s.max_candela, s.max_direction_deg.0, s.max_direction_deg.1
        ),
    );
    // For a floodlight (types A/B) θ = 0 is the beam axis, not the nadir.
    let axis = if f.photometric_type == gonio_photometry::PhotometricType::C {
        "nadir candela"
    } else {
        "axis candela"
    };
    row(axis, format!("{:.1} cd", s.nadir_candela));
    row(
        "downward flux",
        opt(s.downward_flux_fraction, |d| format!("{:.1} %", 100.0 * d)),
    );
    row("LOR", opt(s.lor, |l| format!("{:.1} %", 100.0 * l)));
    row(
        "beam angle (50 %)",
        format!(
            "C0–C180 {:.1}°, C90–C270 {:.1}°",
            s.beam_angle_deg.c0_c180, s.beam_angle_deg.c90_c270
        ),
    );
    row(
        "field angle (10 %)",
        format!(
            "C0–C180 {:.1}°, C90–C270 {:.1}°",
            s.field_angle_deg.c0_c180, s.field_angle_deg.c90_c270
        ),
    );
    row("input watts", opt(s.input_watts, |w| format!("{w} W")));
    row(
        "efficacy",
        opt(s.efficacy_lm_per_w, |e| format!("{e:.1} lm/W")),
    );
    row(
        "luminous opening",
        format!(
            "{:.3} × {:.3} × {:.3} m (width × length × height)",
            f.width_m, f.length_m, f.height_m
        ),
    );
    if !f.keywords.is_empty() {
        out.push_str("keywords\n");
        for k in &f.keywords {
            let value = k.value.replace('\n', "\n                      ");
            let _ = writeln!(
                out,
                "  [{}]{}{value}",
                k.key,
                " ".repeat(18usize.saturating_sub(k.key.len() + 2))
            );
        }
    }
    if !f.warnings.is_empty() {
        out.push_str("warnings\n");
        for w in &f.warnings {
            let _ = writeln!(out, "  {w}");
        }
    }
    out
}
