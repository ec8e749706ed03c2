//! The interreflection cache on disk: `Indirect::prepare` handed a crafted file as the cached
//! transfer of a fixed small scene (`gonio_fuzz::cache`): taken only when exactly right,
//! otherwise refused with a reason and recomputed to the fresh result.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    gonio_fuzz::cache::check_cache(&gonio_fuzz::cache::file_of(data));
});
