//! LDT decoding of `.hdr` bytes (see `gonio_fuzz::decode_and_check`).
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| gonio_fuzz::decode_and_check(data, gonio_ldt::Format::Hdr));
