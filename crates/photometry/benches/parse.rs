//! Parse throughput over the real-world corpus (`fixtures/ies/valid/corpus`), in bytes/s.
//!
//! `cargo bench -p gonio-photometry --bench parse` reports MB/s for parsing every corpus file
//! once, and separately for parsing plus building the full-sphere distribution and its flux.
#![allow(missing_docs)]

use std::hint::black_box;
use std::path::{Path, PathBuf};

use criterion::{Criterion, Throughput, criterion_group, criterion_main};

fn files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).expect("fixtures/ies/valid/corpus") {
        let p = e.unwrap().path();
        if p.is_dir() {
            files(&p, out);
        } else if p.extension().is_some_and(|x| x == "ies") {
            out.push(p);
        }
    }
}

fn corpus() -> Vec<Vec<u8>> {
    let mut paths = Vec::new();
    files(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/ies/valid/corpus"),
        &mut paths,
    );
    paths.sort();
    paths.iter().map(|p| std::fs::read(p).unwrap()).collect()
}

fn bench(c: &mut Criterion) {
    let corpus = corpus();
    let bytes: usize = corpus.iter().map(Vec::len).sum();
    let mut g = c.benchmark_group("corpus");
    g.throughput(Throughput::Bytes(bytes as u64));
    g.bench_function("parse", |b| {
        b.iter(|| {
            for f in &corpus {
                black_box(gonio_photometry::parse(black_box(f)).unwrap());
            }
        })
    });
    g.bench_function("parse+distribution+flux", |b| {
        b.iter(|| {
            for f in &corpus {
                let file = gonio_photometry::parse(black_box(f)).unwrap();
                black_box(gonio_photometry::Distribution::from_ies(&file).flux());
            }
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
