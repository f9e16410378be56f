//! The kriging data table reader (CSV with a header) on arbitrary text.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        if let Ok(table) = trimetric::kriging::Table::parse(text) {
            assert!(table.rows.iter().all(|r| r.len() == table.names.len()));
        }
    }
});
