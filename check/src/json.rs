//! Reports written as JSON.

use crate::Error;
use snell_core::output::write_atomically;
use std::io::Write as _;
use std::path::Path;

/// Write a serialisable value as pretty JSON, atomically.
pub fn write_json(path: &Path, value: &impl serde::Serialize) -> Result<(), Error> {
    let text = serde_json::to_string_pretty(value)
        .map_err(|e| Error::Input(format!("cannot encode JSON: {e}")))?;
    write_atomically(path, |w| w.write_all(text.as_bytes()))
        .map_err(|e| Error::Input(e.to_string()))
}

/// Read a JSON number that may be `null` (serde_json writes every non-finite `f64` as `null`)
/// as NaN: a report read back keeps every finite figure bit for bit, and its non-finite ones
/// stay non-finite. Which infinity a `null` was is not in the JSON; a reader that needs it
/// records it beside (as a conformance report's `conformance.infinite` does).
pub(crate) fn f64_or_nan<'de, D: serde::Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    use serde::Deserialize;
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
}

#[cfg(test)]
mod tests {
    #[derive(serde::Deserialize)]
    struct X {
        #[serde(deserialize_with = "super::f64_or_nan")]
        x: f64,
    }

    #[test]
    fn null_reads_as_nan_and_finite_numbers_round_trip_exactly() {
        let x: X = serde_json::from_str(r#"{"x": null}"#).unwrap();
        assert!(x.x.is_nan());
        for v in [0.1 + 0.2, -1e-300, 5e-324, 1.0 / 3.0, f64::MAX] {
            let t = format!(r#"{{"x": {}}}"#, serde_json::to_string(&v).unwrap());
            let x: X = serde_json::from_str(&t).unwrap();
            assert_eq!(x.x.to_bits(), v.to_bits(), "{v}");
        }
        assert!(serde_json::from_str::<X>(r#"{"x": "1"}"#).is_err());
    }
}
