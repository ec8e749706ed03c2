//! Parse throughput over the real-world corpora (`fixtures/ies/valid/corpus`,
//! `fixtures/eulumdat/valid/corpus`), in bytes/s.
//!
//! `cargo bench -p gonio-photometry --bench parse` reports MB/s for parsing every corpus file
//! once, and separately for parsing plus building the full-sphere distribution and its flux,
//! for IES (group `corpus`) and EULUMDAT (group `eulumdat`) side by side.
#![allow(missing_docs)]

use std::hint::black_box;
use std::path::{Path, PathBuf};

use criterion::{Criterion, Throughput, criterion_group, criterion_main};

fn files(dir: &Path, ext: &str, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).expect("a fixtures corpus folder") {
        let p = e.unwrap().path();
        if p.is_dir() {
            files(&p, ext, out);
        } else if p.extension().is_some_and(|x| x == ext) {
            out.push(p);
        }
    }
}

fn corpus(kind: &str, ext: &str) -> Vec<Vec<u8>> {
    let mut paths = Vec::new();
    files(
        &Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../fixtures")
            .join(kind)
            .join("valid/corpus"),
        ext,
        &mut paths,
    );
    paths.sort();
    paths.iter().map(|p| std::fs::read(p).unwrap()).collect()
}

fn bench(c: &mut Criterion) {
    let ies = corpus("ies", "ies");
    let bytes: usize = ies.iter().map(Vec::len).sum();
    let mut g = c.benchmark_group("corpus");
    g.throughput(Throughput::Bytes(bytes as u64));
    g.bench_function("parse", |b| {
        b.iter(|| {
            for f in &ies {
                black_box(gonio_photometry::parse(black_box(f)).unwrap());
            }
        })
    });
    g.bench_function("parse+distribution+flux", |b| {
        b.iter(|| {
            for f in &ies {
                let file = gonio_photometry::parse(black_box(f)).unwrap();
                black_box(gonio_photometry::Distribution::from_ies(&file).flux());
            }
        })
    });
    g.finish();

    let ldt = corpus("eulumdat", "ldt");
    let bytes: usize = ldt.iter().map(Vec::len).sum();
    let mut g = c.benchmark_group("eulumdat");
    g.throughput(Throughput::Bytes(bytes as u64));
    g.bench_function("parse", |b| {
        b.iter(|| {
            for f in &ldt {
                black_box(gonio_photometry::eulumdat::parse(black_box(f)).unwrap());
            }
        })
    });
    g.bench_function("read (sniff+parse)", |b| {
        b.iter(|| {
            for f in &ldt {
                black_box(gonio_photometry::read(black_box(f)).unwrap());
            }
        })
    });
    g.bench_function("parse+distribution+flux", |b| {
        b.iter(|| {
            for f in &ldt {
                let file = gonio_photometry::eulumdat::parse(black_box(f)).unwrap();
                let d = gonio_photometry::Distribution::from_eulumdat(&file, 0).unwrap();
                black_box(d.flux());
            }
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
