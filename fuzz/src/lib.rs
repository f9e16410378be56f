//! What every fuzz target checks: parsing arbitrary bytes and validating whatever loads
//! never panics.

use trimetric::io::{parse, Format};

/// Parses `data` as `format` and validates the result.
pub fn parse_and_validate(data: &[u8], format: Format) {
    if let Ok((mesh, _)) = parse(data, format) {
        let _ = trimetric::validate::validate(&mesh);
    }
}
