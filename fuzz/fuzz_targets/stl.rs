//! The STL reader on arbitrary bytes.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    trimetric_fuzz::parse_and_validate(data, trimetric::io::Format::Stl);
});
