//! `gonio new room DIR --size 6x4x2.8`: a starting scene in one command. It writes
//! `DIR/room.toml`, `room.obj` and `room.mtl`: a closed room (a rectangle centred on the origin,
//! or any simple floor polygon with `--floor`), its reflectances, a camera inside it and the
//! work-plane grid with the EN 12464-1 border, ready for `gonio view` and `gonio calc`.
//!
//! This module reads the arguments and writes the files (atomically, through gonio-files); the
//! text of the files is made in [`room`], the floor's geometry in [`triangulate`]. Exit codes:
//! 0 ok, 1 a failed write, 2 bad input (a bad size, polygon or reflectance, a file of DIR that
//! exists without `--force`).

pub mod room;
pub mod triangulate;

use std::path::PathBuf;

use gonio_radiosity::MAX_REFLECTANCE;

use crate::Failure;
use room::Room;
use triangulate::Point;

/// Arguments of `gonio new`.
#[derive(Debug, Clone, clap::Args)]
pub struct Args {
    /// What to make.
    #[command(subcommand)]
    pub what: What,
}

/// What `gonio new` makes.
#[derive(Debug, Clone, clap::Subcommand)]
pub enum What {
    /// A closed room with its reflectances, a camera and a work-plane grid: DIR/room.toml,
    /// room.obj, room.mtl
    Room(RoomArgs),
}

/// Arguments of `gonio new room`.
#[derive(Debug, Clone, clap::Args)]
#[command(
    group(clap::ArgGroup::new("shape").required(true).args(["size", "floor"])),
    after_help = "Examples:\n  gonio new room office --size 6x4x2.8\n  \
                  gonio new room office --size 6x4x2.8 --reflectances 80/50/20 --required-lux 500 --required-u0 0.6\n  \
                  gonio new room ell --floor \"-3,-2 3,-2 3,0 0,0 0,2 -3,2\" --height 2.7"
)]
pub struct RoomArgs {
    /// The folder to write room.toml, room.obj and room.mtl into (made if missing).
    pub dir: PathBuf,
    /// Width (x) × depth (z) × height (y) in metres, e.g. 6x4x2.8; the floor's centre is at the
    /// origin.
    #[arg(long, value_name = "WxDxH")]
    pub size: Option<String>,
    /// The floor outline instead of --size: its corners in order, "x,z x,z …" (metres, either
    /// way round; needs --height).
    #[arg(
        long,
        value_name = "X,Z X,Z …",
        allow_hyphen_values = true,
        requires = "height"
    )]
    pub floor: Option<String>,
    /// The ceiling height with --floor, metres.
    #[arg(long, conflicts_with = "size")]
    pub height: Option<f64>,
    /// Reflectances of ceiling / walls / floor, in %, each 0 to 95.
    #[arg(long, value_name = "C/W/F", default_value = "70/50/20")]
    pub reflectances: String,
    /// Height of the work-plane grid, metres.
    #[arg(long, value_name = "M", default_value_t = 0.8)]
    pub work_plane: f64,
    /// The band along the walls left out of the work plane, metres (EN 12464-1: 0.5).
    #[arg(long, value_name = "M", default_value_t = 0.5)]
    pub border: f64,
    /// The maintained average illuminance the work plane must reach, lux (written into the grid).
    #[arg(long, value_name = "LUX")]
    pub required_lux: Option<f64>,
    /// The uniformity Emin / Ē the work plane must reach (written into the grid).
    #[arg(long, value_name = "U0")]
    pub required_u0: Option<f64>,
    /// A luminaire (IES, EULUMDAT or LDT image) to fill the room with: copied into DIR and
    /// named by a field array on the ceiling (`luminaires`, rows × columns at a spacing of about
    /// the mounting height), ready for `gonio calc --fill luminaires`. A rectangular room only.
    #[arg(long, value_name = "FILE")]
    pub luminaire: Option<PathBuf>,
    /// Replace room.toml, room.obj and room.mtl if they exist.
    #[arg(long)]
    pub force: bool,
}

/// Run `gonio new`: the lines to print on success, or the failure.
pub fn run(args: &Args) -> Result<String, Failure> {
    match &args.what {
        What::Room(a) => new_room(a),
    }
}

fn bad(message: impl Into<String>) -> Failure {
    Failure::BadInput(message.into())
}

/// A length in metres from the command line: finite and above zero.
fn length(text: &str, what: &str) -> Result<f64, Failure> {
    match text.trim().parse::<f64>() {
        Ok(x) if x.is_finite() && x > 0.0 => Ok(x),
        Ok(_) => Err(bad(format!(
            "{what} `{text}`: expected a length > 0 metres"
        ))),
        Err(_) => Err(bad(format!("{what} `{text}`: not a number"))),
    }
}

/// `--size WxDxH` → the floor rectangle centred on the origin and the height.
fn parse_size(text: &str) -> Result<(Vec<Point>, f64), Failure> {
    let parts: Vec<&str> = text.split(['x', 'X', '×']).collect();
    let [w, d, h] = parts[..] else {
        return Err(bad(format!(
            "--size `{text}`: expected width x depth x height in metres, e.g. 6x4x2.8"
        )));
    };
    let w = length(w, &format!("--size {text}: the width"))?;
    let d = length(d, &format!("--size {text}: the depth"))?;
    let h = length(h, &format!("--size {text}: the height"))?;
    let (x, z) = (w / 2.0, d / 2.0);
    Ok((vec![[-x, -z], [x, -z], [x, z], [-x, z]], h))
}

/// `--floor "x,z x,z …"` → its points, checked and counter-clockwise.
fn parse_floor(text: &str) -> Result<Vec<Point>, Failure> {
    let mut points = Vec::new();
    for (k, word) in text.split_whitespace().enumerate() {
        let coords: Vec<&str> = word.split(',').collect();
        let parsed: Vec<Option<f64>> = coords
            .iter()
            .map(|c| c.parse::<f64>().ok().filter(|v| v.is_finite()))
            .collect();
        match parsed[..] {
            [Some(x), Some(z)] => points.push([x, z]),
            _ => {
                return Err(bad(format!(
                    "--floor: point {} `{word}`: expected x,z (two numbers in metres, a comma \
                     between them, a space between points)",
                    k + 1
                )));
            }
        }
    }
    triangulate::normalise(&points).map_err(|e| bad(format!("--floor: {e}")))
}

/// `--reflectances C/W/F` in % → fractions; each 0 to 95 %, the most gonio's interreflections
/// use (above it they are turned down with a warning, so a room written above it would not be
/// the room computed).
fn parse_reflectances(text: &str) -> Result<[f64; 3], Failure> {
    let parts: Vec<&str> = text.split('/').collect();
    let [_, _, _] = parts[..] else {
        return Err(bad(format!(
            "--reflectances `{text}`: expected ceiling/walls/floor in %, e.g. 70/50/20"
        )));
    };
    let max = (f64::from(MAX_REFLECTANCE) * 100.0).round();
    let mut out = [0.0; 3];
    for ((part, name), slot) in parts
        .iter()
        .zip(["ceiling", "walls", "floor"])
        .zip(&mut out)
    {
        let r = part.trim().parse::<f64>().ok().filter(|r| r.is_finite());
        match r {
            Some(r) if (0.0..=max).contains(&r) => *slot = r / 100.0,
            Some(r) if r > max && r <= 100.0 => {
                return Err(bad(format!(
                    "--reflectances {text}: the {name}'s {r} % is above {max} %, the most \
                     gonio's interreflections use (a closed room would never converge)"
                )));
            }
            _ => {
                return Err(bad(format!(
                    "--reflectances {text}: the {name}'s `{part}` is not a reflectance from 0 \
                     to {max} %"
                )));
            }
        }
    }
    Ok(out)
}

/// The room the arguments describe, checked.
pub fn room_of(a: &RoomArgs) -> Result<Room, Failure> {
    let (floor, height, given_as) = match (&a.size, &a.floor) {
        (Some(size), _) => {
            let (floor, h) = parse_size(size)?;
            (floor, h, format!("--size {size}"))
        }
        (None, Some(text)) => {
            let h = a
                .height
                .ok_or_else(|| bad("--floor needs --height (the ceiling height, metres)"))?;
            let h = length(&h.to_string(), "--height")?;
            (
                parse_floor(text)?,
                h,
                format!("--floor \"{text}\" --height {h}"),
            )
        }
        (None, None) => return Err(bad("give --size WxDxH or --floor \"x,z …\" --height H")),
    };
    if !(a.work_plane.is_finite() && a.work_plane >= 0.0 && a.work_plane < height) {
        return Err(bad(format!(
            "--work-plane {}: expected a height from 0 to below the ceiling ({height} m)",
            a.work_plane
        )));
    }
    if !(a.border.is_finite() && a.border >= 0.0) {
        return Err(bad(format!("--border {}: expected metres ≥ 0", a.border)));
    }
    if let Some(e) = a.required_lux
        && !(e.is_finite() && e >= 0.0)
    {
        return Err(bad(format!("--required-lux {e}: expected lux ≥ 0")));
    }
    if let Some(u) = a.required_u0
        && !(0.0..=1.0).contains(&u)
    {
        return Err(bad(format!("--required-u0 {u}: expected 0 to 1")));
    }
    Ok(Room {
        floor,
        height,
        reflectances: parse_reflectances(&a.reflectances)?,
        work_plane: a.work_plane,
        border: a.border,
        required_lux: a.required_lux,
        required_u0: a.required_u0,
        given_as,
        luminaire: None,
    })
}

/// The `--luminaire` file: its bytes, the scene key its content calls for, and its name.
fn luminaire_of(path: &std::path::Path) -> Result<(Vec<u8>, &'static str, String), Failure> {
    let bytes = std::fs::read(path).map_err(|e| {
        bad(format!(
            "--luminaire {}: cannot read it: {e}",
            path.display()
        ))
    })?;
    let key = match gonio_ldt::kind_of(&bytes) {
        Ok(gonio_ldt::Kind::Photometry(_)) => "photometry",
        Ok(gonio_ldt::Kind::Image(_)) => "ldt",
        Err(e) => {
            return Err(bad(format!(
                "--luminaire {}: not an IES, EULUMDAT or LDT image file: {e}",
                path.display()
            )));
        }
    };
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .filter(|n| !n.contains('"') && !n.contains('\\'))
        .ok_or_else(|| {
            bad(format!(
                "--luminaire {}: a file name the scene file can hold is needed",
                path.display()
            ))
        })?;
    Ok((bytes, key, name))
}

fn new_room(a: &RoomArgs) -> Result<String, Failure> {
    let mut room = room_of(a)?;
    let luminaire = match &a.luminaire {
        None => None,
        Some(_) if !room.is_rectangle() => {
            return Err(bad(
                "--luminaire fills a rectangle with a field array, so it needs a rectangular \
                 room (--size); add [[light]] tables to this one instead",
            ));
        }
        Some(path) => {
            let (bytes, key, name) = luminaire_of(path)?;
            room.luminaire = Some((key, name.clone()));
            Some((path, bytes, name))
        }
    };
    let files = room.files().map_err(|room::NoWorkPlane| {
        bad(format!(
            "--border {}: no part of the floor is that far from every wall, so there is no \
             work plane; give a smaller --border",
            a.border
        ))
    })?;
    let dir = &a.dir;
    let path = |name: &str| dir.join(name);
    let mut outputs = vec![
        (room::MTL, files.mtl.as_bytes()),
        (room::OBJ, files.obj.as_bytes()),
        (room::SCENE, files.scene.as_bytes()),
    ];
    // The luminaire is copied beside the scene, unless it is there already.
    let same = |p: &std::path::Path, q: &std::path::Path| {
        p.canonicalize()
            .ok()
            .is_some_and(|p| q.canonicalize().ok() == Some(p))
    };
    if let Some((source, bytes, name)) = &luminaire
        && !same(source, &path(name))
    {
        outputs.insert(0, (name.as_str(), bytes.as_slice()));
    }
    let inputs: Vec<PathBuf> = a.luminaire.iter().cloned().collect();
    if !a.force {
        let existing: Vec<String> = outputs
            .iter()
            .map(|(name, _)| path(name))
            .filter(|p| p.exists())
            .map(|p| p.display().to_string())
            .collect();
        if !existing.is_empty() {
            return Err(bad(format!(
                "{} already exists; nothing written (--force replaces it)",
                existing.join(", ")
            )));
        }
    }
    std::fs::create_dir_all(dir)
        .map_err(|e| Failure::Failed(format!("{}: cannot make the folder: {e}", dir.display())))?;
    for (name, bytes) in outputs {
        // No-clobber without --force: a file that appeared since the check above is kept too.
        crate::options::write_output(&path(name), bytes, a.force, &inputs)?;
    }
    let scene = path(room::SCENE);
    let grids = match files.grids {
        1 => "a work-plane grid".to_string(),
        n => format!("a work plane of {n} grids"),
    };
    let next = match &luminaire {
        Some((_, _, name)) => format!(
            "{name} fills it as the array `luminaires`\n\
             next: gonio calc {s} --fill luminaires --write, then gonio view {s}",
            s = scene.display()
        ),
        None => format!(
            "next: add a [[light]] (an example is in the file), then gonio view {s} or gonio calc {s}",
            s = scene.display()
        ),
    };
    Ok(format!(
        "wrote {}, {} and {}: {} m² floor, {} m high, {grids} at {} m\n{next}",
        scene.display(),
        path(room::OBJ).display(),
        path(room::MTL).display(),
        (room.area() * 100.0).round() / 100.0,
        room.height,
        a.work_plane,
    ))
}
