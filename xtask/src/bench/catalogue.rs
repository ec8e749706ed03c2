//! The catalogue rows of the bench (`--only catalogue`): `gonio catalogue` at the scale of a
//! manufacturer's catalogue, on a synthetic one made from the real fixture files.
//!
//! - **Index build.** Each real file (the IES corpus and the EULUMDAT fixtures) is turned about
//!   its axis, scaled, blurred and mixed with another into variants, each written as an IES file
//!   (type C, 2.5° × 10° grid, about 20 KB, as catalogue files are); the folder is then indexed
//!   the way `gonio catalogue index` does it (read, hash, parse, distribution, summary,
//!   descriptor on rayon in chunks of 256, rows written to SQLite in one transaction) and timed
//!   in files per second.
//! - **Search.** The index is grown to 10⁵ rows (2·10⁴ with `--quick`) with shapes made from
//!   the indexed ones by the operations the descriptor represents exactly (rotation about the
//!   axis, mixing of unit-flux shapes), then queried with painted variants of real files (turned,
//!   scaled, blurred, noised, through an 8-bit PNG) with and without filters; each search is
//!   timed from the SQL query to the finished list, and the peak memory (VmHWM after resetting
//!   it) and the rows compared exactly are reported.

use std::f64::consts::PI;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result};
use gonio_catalogue::{
    Catalogue, Entry, Filters, IndexWriter, SearchOptions, Shape, content_hash, describe,
    query_shape,
};
use gonio_ldt::{BakeOptions, Ldt, luminance};
use rayon::prelude::*;

/// The real files the variants are made from.
fn real_files(root: &Path) -> Result<Vec<PathBuf>> {
    let mut out = Vec::new();
    for (dir, ext) in [
        ("fixtures/ies/valid/corpus", "ies"),
        ("fixtures/eulumdat/valid", "ldt"),
    ] {
        let mut stack = vec![root.join(dir)];
        while let Some(d) = stack.pop() {
            for e in std::fs::read_dir(&d).with_context(|| d.display().to_string())? {
                let p = e?.path();
                if p.is_dir() {
                    stack.push(p);
                } else if gonio_files::extension(&p).as_deref() == Some(ext) {
                    out.push(p);
                }
            }
        }
    }
    out.sort();
    Ok(out)
}

/// One variant as IES text: `a` turned by `alpha`, blurred by `blur` radians, mixed with `b`
/// (share `mix` of the flux), times `scale`.
fn variant_ies(
    a: &gonio_photometry::Distribution,
    b: &gonio_photometry::Distribution,
    alpha: f64,
    blur: f64,
    mix: f64,
    scale: f64,
    name: &str,
) -> String {
    let (fa, fb) = (a.flux().max(1e-9), b.flux().max(1e-9));
    let at = |t: f64, p: f64| {
        let one = |t: f64, p: f64| {
            let t = t.clamp(0.0, PI);
            (1.0 - mix) * a.intensity(t, p - alpha) / fa + mix * b.intensity(t, p) / fb
        };
        let d = blur / t.sin().max(0.2);
        (2.0 * one(t, p) + one(t - blur, p) + one(t + blur, p) + one(t, p - d) + one(t, p + d))
            / 6.0
    };
    let k = scale * fa;
    let v: Vec<f64> = (0..=72).map(|i| f64::from(i) * 2.5).collect();
    let h: Vec<f64> = (0..=36).map(|i| f64::from(i) * 10.0).collect();
    let mut s = String::with_capacity(24_000);
    let _ = writeln!(
        s,
        "IESNA:LM-63-2002\n[MANUFAC] Synthetic\n[LUMINAIRE] {name}"
    );
    let _ = writeln!(
        s,
        "TILT=NONE\n1 -1 1 {} {} 1 2 0 0 0\n1 1 {:.1}",
        v.len(),
        h.len(),
        5.0 + 40.0 * scale
    );
    let join = |x: &[f64]| {
        x.iter()
            .map(|a| format!("{a}"))
            .collect::<Vec<_>>()
            .join(" ")
    };
    let _ = writeln!(s, "{}\n{}", join(&v), join(&h));
    for &p in &h {
        let row: Vec<String> = v
            .iter()
            .map(|&t| format!("{:.2}", k * at(t.to_radians(), p.to_radians()).max(0.0)))
            .collect();
        let _ = writeln!(s, "{}", row.join(" "));
    }
    s
}

/// A painted query: `dist` turned, baked at 128², blurred, noised, through an 8-bit PNG.
fn painted(
    dist: &gonio_photometry::Distribution,
    alpha: f64,
    rng: &mut fastrand::Rng,
) -> Result<Vec<u8>> {
    let opts = BakeOptions {
        size: 128,
        samples: 2,
        source: None,
    };
    let ldt = Ldt::bake_fn(|t, p| dist.intensity(t, p - alpha), &opts);
    let n = ldt.size() as usize;
    let y: Vec<f64> = ldt
        .texels()
        .iter()
        .map(|&t| f64::from(luminance(t)))
        .collect();
    let mut px = vec![0u8; n * n];
    for j in 0..n {
        for i in 0..n {
            let get = |di: isize, dj: isize| {
                let x = (i as isize + di).clamp(0, n as isize - 1) as usize;
                let yy = (j as isize + dj).clamp(0, n as isize - 1) as usize;
                y[yy * n + x]
            };
            let v = (4.0 * get(0, 0) + get(-1, 0) + get(1, 0) + get(0, -1) + get(0, 1)) / 8.0;
            let v = (v * (1.0 + 0.05 * (2.0 * rng.f64() - 1.0)) * 0.8).clamp(0.0, 1.0);
            let srgb = if v <= 0.003_130_8 {
                v * 12.92
            } else {
                1.055 * v.powf(1.0 / 2.4) - 0.055
            };
            px[j * n + i] = (srgb * 255.0).round() as u8;
        }
    }
    let mut png = Vec::new();
    image::ImageEncoder::write_image(
        image::codecs::png::PngEncoder::new(&mut png),
        &px,
        n as u32,
        n as u32,
        image::ExtendedColorType::L8,
    )?;
    Ok(png)
}

/// Resets the peak resident memory (Linux: `clear_refs` 5) and returns the current one, KiB.
fn reset_peak() -> Option<u64> {
    std::fs::write("/proc/self/clear_refs", "5").ok()?;
    status_kib("VmRSS")
}

fn status_kib(key: &str) -> Option<u64> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    s.lines()
        .find(|l| l.starts_with(key))?
        .split_whitespace()
        .nth(1)?
        .parse()
        .ok()
}

/// Runs the catalogue bench and returns its Markdown section.
pub fn run(quick: bool) -> Result<String> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let reals = real_files(&root)?;
    let dists: Vec<gonio_photometry::Distribution> = reals
        .iter()
        .map(|p| Ok(gonio_photometry::read(&std::fs::read(p)?)?.distribution()))
        .collect::<Result<_>>()?;
    let (files, rows) = if quick {
        (300, 20_000)
    } else {
        (2_000, 100_000)
    };
    let scratch = tempfile::tempdir()?;
    let folder = scratch.path().join("catalogue");
    std::fs::create_dir(&folder)?;
    // The variants, written as IES files (generation is not timed).
    let mut rng = fastrand::Rng::with_seed(22);
    let params: Vec<(usize, usize, f64, f64, f64, f64)> = (0..files)
        .map(|_| {
            (
                rng.usize(..dists.len()),
                rng.usize(..dists.len()),
                rng.f64() * 2.0 * PI,
                rng.f64() * 3f64.to_radians(),
                rng.f64() * 0.3,
                0.2 + 3.0 * rng.f64(),
            )
        })
        .collect();
    params.par_iter().enumerate().try_for_each(
        |(k, &(a, b, alpha, blur, mix, scale))| -> Result<()> {
            let name = format!("variant-{k:05}");
            let text = variant_ies(&dists[a], &dists[b], alpha, blur, mix, scale, &name);
            std::fs::write(folder.join(format!("{name}.ies")), text)?;
            Ok(())
        },
    )?;
    let bytes_on_disk: u64 = std::fs::read_dir(&folder)?
        .filter_map(|e| e.ok()?.metadata().ok())
        .map(|m| m.len())
        .sum();

    // Index build, as `gonio catalogue index` does it.
    let index = scratch.path().join("lights.sqlite");
    let mut paths: Vec<PathBuf> = std::fs::read_dir(&folder)?
        .map(|e| e.map(|e| e.path()))
        .collect::<std::io::Result<_>>()?;
    paths.sort();
    let t0 = Instant::now();
    let mut w = IndexWriter::create(&index)?;
    let mut entries_kept: Vec<Entry> = Vec::new();
    for chunk in paths.chunks(256) {
        let results: Vec<(String, String, Vec<Entry>)> = chunk
            .par_iter()
            .map(|p| -> Result<_> {
                let b = std::fs::read(p)?;
                Ok((p.display().to_string(), content_hash(&b), describe(&b)?))
            })
            .collect::<Result<_>>()?;
        for (name, hash, entries) in results {
            w.add(&name, &hash, &entries)?;
            if entries_kept.len() < 4096 {
                entries_kept.extend(entries);
            }
        }
    }
    w.finish()?;
    let build_s = t0.elapsed().as_secs_f64();
    let files_per_s = files as f64 / build_s;

    // Grow to `rows` rows: turned and mixed shapes of the indexed ones (exact in the descriptor).
    let t1 = Instant::now();
    let mut grow = IndexWriter::create(&scratch.path().join("big.sqlite"))?;
    let mut added = 0usize;
    let mut k = 0usize;
    while added < rows {
        let mut batch = Vec::with_capacity(1000);
        for _ in 0..1000.min(rows - added) {
            let a = &entries_kept[rng.usize(..entries_kept.len())];
            let b = &entries_kept[rng.usize(..entries_kept.len())];
            let t = 0.3 * rng.f64();
            let ra = a.shape.rotated(rng.f64() * 2.0 * PI);
            let coefficients = ra
                .coefficients
                .iter()
                .zip(&b.shape.coefficients)
                .map(|(x, y)| ((1.0 - t) as f32) * x + (t as f32) * y)
                .collect();
            let s = 0.2 + 3.0 * rng.f64();
            let mut e = a.clone();
            e.shape = Shape {
                flux: a.shape.flux * s,
                coefficients,
            };
            e.lumens *= s;
            e.watts = e.watts.map(|w| w * s);
            batch.push(e);
        }
        for e in batch {
            // Each synthetic row its own content: rows of one hash are one file's copies.
            grow.add(
                &format!("synthetic/{k:06}.ies"),
                &format!("{k:016x}"),
                std::slice::from_ref(&e),
            )?;
            k += 1;
            added += 1;
        }
    }
    grow.finish()?;
    let grow_s = t1.elapsed().as_secs_f64();
    let big = scratch.path().join("big.sqlite");
    let db_mb = std::fs::metadata(&big)?.len() as f64 / 1e6;

    // Search: painted queries of real files, no filters and with filters.
    let cat = Catalogue::open(&big)?;
    let n_rows = cat.len()?;
    let queries = if quick { 5 } else { 20 };
    let mut shapes = Vec::new();
    for q in 0..queries {
        let d = &dists[(q * 7) % dists.len()];
        shapes.push(query_shape(&painted(d, rng.f64() * 2.0 * PI, &mut rng)?)?);
    }
    let filtered = Filters {
        lumens: Some("800..1500".parse()?),
        beam: Some("..40".parse()?),
        ..Filters::default()
    };
    let rss_before = reset_peak();
    let mut rows_md = String::new();
    for (label, filters) in [
        ("no filter", Filters::default()),
        ("--lumens 800..1500 --beam ..40", filtered),
    ] {
        let opts = SearchOptions {
            n: 10,
            mirror: false,
            filters,
        };
        let mut times = Vec::new();
        let (mut passed, mut compared) = (0usize, 0usize);
        for (i, q) in shapes.iter().enumerate() {
            let t = Instant::now();
            let (_, stats) = cat.search(q, &opts)?;
            let ms = t.elapsed().as_secs_f64() * 1e3;
            // The first search of each kind warms the page cache; it is reported apart.
            if i > 0 {
                times.push(ms);
            }
            passed = stats.rows;
            compared = compared.max(stats.compared);
        }
        times.sort_by(f64::total_cmp);
        let median = times.get(times.len() / 2).copied().unwrap_or(f64::NAN);
        let max = times.last().copied().unwrap_or(f64::NAN);
        let _ = writeln!(
            rows_md,
            "| {label} | {n_rows} | {passed} | {median:.1} | {max:.1} | {compared} |"
        );
    }
    let peak = status_kib("VmHWM");
    let memory = match (rss_before, peak) {
        (Some(b), Some(p)) => format!(
            "peak resident memory during the searches {:.1} MiB (from {:.1} MiB before them: {:.1} MiB more)",
            p as f64 / 1024.0,
            b as f64 / 1024.0,
            p.saturating_sub(b) as f64 / 1024.0
        ),
        _ => "peak memory not available on this system".to_owned(),
    };
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let mut md = String::new();
    let _ = writeln!(md, "## Catalogue (`gonio catalogue`)\n");
    let _ = writeln!(
        md,
        "Synthetic catalogue from {} real fixture files (turned, scaled, blurred, mixed), {cores} cores{}.\n",
        reals.len(),
        if quick { ", `--quick`" } else { "" }
    );
    let _ = writeln!(
        md,
        "| index build | files | MB of IES | seconds | files/s |"
    );
    let _ = writeln!(md, "|---|---:|---:|---:|---:|");
    let _ = writeln!(
        md,
        "| read, hash, parse, summary, descriptor, SQLite | {files} | {:.1} | {build_s:.2} | {files_per_s:.0} |\n",
        bytes_on_disk as f64 / 1e6
    );
    let _ = writeln!(
        md,
        "Grown to {n_rows} rows ({db_mb:.0} MB of SQLite, written in {grow_s:.1} s). Searches of \
         painted 8-bit PNG queries, n = 10, median and max of {} after a first (cold) one:\n",
        queries - 1
    );
    let _ = writeln!(
        md,
        "| filters | rows | rows passing | median ms | max ms | most compared exactly |"
    );
    let _ = writeln!(md, "|---|---:|---:|---:|---:|---:|");
    md.push_str(&rows_md);
    let _ = writeln!(md, "\n{memory}.");
    Ok(md)
}
