//! Libraries never panic on input: the three decoders get random bytes, and valid files with
//! bytes flipped, inserted or cut off; each must return `Ok` or `Err`, and what it returns as `Ok`
//! must satisfy `Ldt::new`'s checks (square, in range, finite non-negative texels).

use gonio_ldt::{BakeOptions, Format, Ldt};
use proptest::prelude::*;

fn valid(format: Format) -> Vec<u8> {
    let ldt = Ldt::bake_fn(
        |t, p| 100.0 * t.cos().max(0.0) * (1.0 + 0.5 * p.sin()),
        &BakeOptions {
            size: 32,
            samples: 1,
            source: Some("fuzz".into()),
        },
    );
    ldt.encode(format).unwrap()
}

fn check(bytes: &[u8], format: Format) {
    if let Ok(ldt) = Ldt::decode(bytes, format) {
        let n = ldt.size() as usize;
        assert_eq!(ldt.texels().len(), n * n);
        assert!(
            ldt.texels()
                .iter()
                .flatten()
                .all(|v| v.is_finite() && *v >= 0.0)
        );
        assert!(ldt.meta.candela_scale.is_finite() && ldt.meta.candela_scale > 0.0);
    }
}

fn format_strategy() -> impl Strategy<Value = Format> {
    prop_oneof![Just(Format::Hdr), Just(Format::Exr), Just(Format::Png)]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    #[test]
    fn random_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..2048), f in format_strategy()) {
        check(&bytes, f);
    }

    #[test]
    fn mutated_files_never_panic(
        f in format_strategy(),
        edits in proptest::collection::vec((any::<prop::sample::Index>(), any::<u8>(), 0u8..3), 1..8),
        cut in any::<prop::sample::Index>(),
        do_cut in any::<bool>(),
    ) {
        let mut bytes = valid(f);
        for (at, value, kind) in edits {
            let i = at.index(bytes.len());
            match kind {
                0 => bytes[i] = value,
                1 => bytes.insert(i, value),
                _ => { bytes.remove(i); }
            }
        }
        if do_cut {
            let c = cut.index(bytes.len());
            bytes.truncate(c);
        }
        check(&bytes, f);
    }
}
