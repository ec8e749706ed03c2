//! Parse throughput over the real-world corpora (`fixtures/ies/valid/corpus`,
//! `fixtures/eulumdat/valid/corpus`), in bytes/s.
//!
//! `cargo bench -p gonio-photometry --bench parse` reports MB/s for parsing every corpus file
//! once, and separately for parsing plus building the full-sphere distribution and its flux,
//! for IES (group `corpus`) and EULUMDAT (group `eulumdat`) side by side.
#![allow(missing_docs)]

use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};

/// The bytes of every `.EXT` file of `fixtures/KIND/valid/corpus`, in path order.
fn corpus(kind: &str, ext: &str) -> Vec<Vec<u8>> {
    let dir = gonio_testkit::repo()
        .join("fixtures")
        .join(kind)
        .join("valid/corpus");
    gonio_testkit::files_with(&dir, ext)
        .iter()
        .map(|p| std::fs::read(p).unwrap())
        .collect()
}

/// A named job run on each file's bytes.
type Job<'a> = (&'a str, fn(&[u8]));

/// One group: every file of `files` through each job, as bytes per second of the whole corpus.
fn group(c: &mut Criterion, name: &str, files: &[Vec<u8>], jobs: &[Job]) {
    let bytes: usize = files.iter().map(Vec::len).sum();
    let mut g = c.benchmark_group(name);
    g.throughput(Throughput::Bytes(bytes as u64));
    for (job, run) in jobs {
        g.bench_function(*job, |b| {
            b.iter(|| {
                for f in files {
                    run(black_box(f));
                }
            })
        });
    }
    g.finish();
}

fn bench(c: &mut Criterion) {
    use gonio_photometry::{Distribution, eulumdat, parse, read};
    group(
        c,
        "corpus",
        &corpus("ies", "ies"),
        &[
            ("parse", |f| {
                black_box(parse(f).unwrap());
            }),
            ("parse+distribution+flux", |f| {
                black_box(Distribution::from_ies(&parse(f).unwrap()).flux());
            }),
        ],
    );
    group(
        c,
        "eulumdat",
        &corpus("eulumdat", "ldt"),
        &[
            ("parse", |f| {
                black_box(eulumdat::parse(f).unwrap());
            }),
            ("read (sniff+parse)", |f| {
                black_box(read(f).unwrap());
            }),
            ("parse+distribution+flux", |f| {
                let d = Distribution::from_eulumdat(&eulumdat::parse(f).unwrap(), 0).unwrap();
                black_box(d.flux());
            }),
        ],
    );
}

criterion_group!(benches, bench);
criterion_main!(benches);
