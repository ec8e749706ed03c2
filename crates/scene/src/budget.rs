//! What a scene's light distributions may cost the GPU, judged from the scene file alone.
//!
//! The renderer holds every distinct distribution as a layer of one texture array; a scene
//! whose array could not fit is refused here, while loading, before any file is read or baked
//! (a bake at 8192² takes seconds per file), and again at upload (`gonio-render`'s LDT array)
//! with the storage the texels and the adapter choose.

/// GPU memory the LDT array may take, bytes. A larger array is refused before anything is
/// allocated: a software adapter would take it from the machine's memory, and a driver may
/// lose the device over it rather than fail the allocation.
pub const LDT_BUDGET_BYTES: u64 = 2 << 30;

/// Bytes per texel of the most compact storage an array can get (one half float) and of the
/// widest the shipped shader reads (four half floats).
const TEXEL_BYTES: (u64, u64) = (2, 8);

/// GPU memory of an array of `ldts` distributions, plus the layer of ones, at `side`² texels of
/// `texel_bytes` each.
pub fn array_bytes(ldts: usize, side: u32, texel_bytes: u64) -> u64 {
    (ldts as u64 + 1)
        .saturating_mul(u64::from(side) * u64::from(side))
        .saturating_mul(texel_bytes)
}

/// Judges an array of `ldts` distinct distributions at `size` against [`LDT_BUDGET_BYTES`]
/// before any is read or baked (the storage is only known from the texels and the adapter, at upload):
/// `Err` with what to write instead when even the most compact storage would be over budget.
/// What passes here can still be refused at upload, in a storage that turns out wider.
pub fn check_ldt_budget(ldts: usize, size: u32) -> Result<(), String> {
    let least = array_bytes(ldts, size, TEXEL_BYTES.0);
    if least <= LDT_BUDGET_BYTES {
        return Ok(());
    }
    // The largest side whose array fits in a storage of `texel_bytes`.
    let fits = |texel_bytes: u64| (LDT_BUDGET_BYTES / ((ldts as u64 + 1) * texel_bytes)).isqrt();
    let (any, mono) = (fits(TEXEL_BYTES.1), fits(TEXEL_BYTES.0));
    let instead = if any >= 2 {
        format!(
            "set `[render] ldt_size` (or --ldt-size) to {any} or less ({mono} if every \
             distribution is monochrome), or let lights share files"
        )
    } else {
        "let lights share files".to_string()
    };
    Err(format!(
        "{ldts} distinct light distributions at ldt_size = {size} need at least {} MiB of GPU \
         memory for the LDT texture array, over its budget of {} MiB: {instead}",
        least >> 20,
        LDT_BUDGET_BYTES >> 20
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_budget_is_judged_with_the_most_compact_storage() {
        // 8192² texels × 2 bytes = 128 MiB a layer, so 16 layers (15 LDTs and the layer of
        // ones) are exactly the 2048 MiB budget, and 17 are over it.
        assert_eq!(check_ldt_budget(15, 8192), Ok(()));
        let err = check_ldt_budget(16, 8192).unwrap_err();
        // 17 layers: 2176 MiB; √(2³¹ / (17 · 8)) = 3973.7 and √(2³¹ / (17 · 2)) = 7947.4.
        assert!(err.contains("at least 2176 MiB"), "{err}");
        assert!(err.contains("to 3973 or less (7947 if"), "{err}");
        // So many distributions that not even 2² texels fit: only sharing files helps.
        let err = check_ldt_budget(1_000_000_000, 2).unwrap_err();
        assert!(err.ends_with(": let lights share files"), "{err}");
    }
}
