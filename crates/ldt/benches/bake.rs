//! Bake time per texel, reported per texel via criterion's throughput: `Ldt::bake_fn` on an
//! analytic beam (the cost of the layout, supersampling and normalisation with a cheap intensity
//! function) and `Ldt::bake` of a real IES file (BEGA downlight from the corpus), 4×4 samples.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use gonio_ldt::{BakeOptions, Ldt};
use std::hint::black_box;

fn bake(c: &mut Criterion) {
    let mut group = c.benchmark_group("bake_fn");
    group.sample_size(10);
    for &size in &[128u32, 512] {
        let opts = BakeOptions {
            size,
            samples: 4,
            source: None,
        };
        group.throughput(Throughput::Elements(u64::from(size) * u64::from(size)));
        group.bench_function(format!("{size}x{size}, 4x4 samples"), |b| {
            b.iter(|| {
                Ldt::bake_fn(
                    |theta, phi| 1000.0 * theta.cos().max(0.0).powi(8) * (1.2 + phi.cos()),
                    black_box(&opts),
                )
            })
        });
    }
    group.finish();

    let ies = include_bytes!(
        "../../../fixtures/ies/valid/corpus/mrdoob+three.js/06b4cfdc8805709e767b5e2e904be8ad.ies"
    );
    let file = gonio_photometry::parse(ies).expect("the corpus downlight parses");
    let dist = gonio_photometry::Distribution::from_ies(&file);
    let mut group = c.benchmark_group("bake_ies");
    group.sample_size(10);
    let opts = BakeOptions::default();
    group.throughput(Throughput::Elements(512 * 512));
    group.bench_function("512x512, 4x4 samples, BEGA downlight", |b| {
        b.iter(|| Ldt::bake(black_box(&dist), &opts))
    });
    group.finish();
}

criterion_group!(benches, bake);
criterion_main!(benches);
