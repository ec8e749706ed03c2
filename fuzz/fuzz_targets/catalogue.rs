//! A luminaire catalogue (an SQLite database): `Catalogue::open`, then the count, the files, a
//! search and the hits' rows (`gonio_fuzz::catalogue`).
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    gonio_fuzz::catalogue::check_catalogue(&gonio_fuzz::catalogue::database_of(data));
});
