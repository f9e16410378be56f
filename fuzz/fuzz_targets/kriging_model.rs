//! The kriging model reader (JSON, refitted at the stored parameters) on arbitrary text.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        if let Ok(model) = trimetric::kriging::Kriging::from_json(text) {
            let _ = trimetric::kriging::Kriging::from_json(&model.to_json());
        }
    }
});
