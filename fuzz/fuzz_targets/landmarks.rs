//! The landmark file reader (JSON) on arbitrary text: what loads is written and read back with
//! the same names and (up to JSON's float rounding) the same positions.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(set) = trimetric::face::LandmarkSet::from_json(text) else {
        return;
    };
    let again = trimetric::face::LandmarkSet::from_json(&set.to_json()).expect("reads back");
    assert_eq!(again.missing, set.missing);
    assert_eq!(again.landmarks.len(), set.landmarks.len());
    for (name, l) in &set.landmarks {
        let back = &again.landmarks[name];
        assert!(back.position.distance(l.position) <= 1e-12 * l.position.norm().max(1.0));
    }
});
