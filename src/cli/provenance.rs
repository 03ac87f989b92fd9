//! Provenance of a reference render (`fixtures/ref/NAME.json`): what was rendered, how, by
//! which snell, and the hash that tells whether the reference is still current.

use super::CliError;
use crate::diff::ExposureRange;
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};
use std::path::{Path, PathBuf};

/// Written beside every reference EXR.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Provenance {
    /// Scene path relative to the fixtures directory, e.g. `scenes/spheres.json`.
    pub scene: String,
    /// SHA-256 of the scene file's bytes.
    pub scene_sha256: String,
    /// SHA-256 over the scene file and every mesh file it names (`"obj"` fields), in order.
    /// A change to either makes the reference stale.
    pub inputs_sha256: String,
    pub width: u32,
    pub height: u32,
    pub spp: u32,
    pub sampler: String,
    pub seed: u64,
    pub max_depth: u32,
    pub snell_version: String,
    /// When it was generated (UTC, RFC 3339) and how long the render took.
    pub generated_utc: String,
    pub render_time_s: f64,
    /// HDR-FLIP exposure range pinned for this fixture (from the reference's luminance).
    pub exposure: ExposureRange,
    /// Settings `fixtures check` uses against this reference.
    pub check_spp: u32,
    pub check_seed: u64,
}

impl Provenance {
    pub fn load(path: &Path) -> Result<Provenance, CliError> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| CliError::Input(format!("{}: cannot read: {e}", path.display())))?;
        serde_json::from_str(&text)
            .map_err(|e| CliError::Input(format!("{}: bad provenance: {e}", path.display())))
    }
}

/// Lower-case hex SHA-256 of some bytes.
pub fn sha256_hex(bytes: &[u8]) -> String {
    hex(&Sha256::digest(bytes))
}

fn hex(d: &[u8]) -> String {
    d.iter().map(|b| format!("{b:02x}")).collect()
}

/// Mesh files a scene names: every string value of an `"obj"` key anywhere in the JSON,
/// resolved against the scene's directory.
pub fn referenced_files(scene: &Path, text: &str) -> Vec<PathBuf> {
    fn walk(v: &serde_json::Value, out: &mut Vec<String>) {
        match v {
            serde_json::Value::Object(m) => {
                for (k, x) in m {
                    match (k.as_str(), x) {
                        ("obj", serde_json::Value::String(s)) => out.push(s.clone()),
                        _ => walk(x, out),
                    }
                }
            }
            serde_json::Value::Array(a) => a.iter().for_each(|x| walk(x, out)),
            _ => {}
        }
    }
    let mut names = Vec::new();
    if let Ok(v) = serde_json::from_str::<serde_json::Value>(text) {
        walk(&v, &mut names);
    }
    let base = scene.parent().unwrap_or(Path::new("."));
    names.into_iter().map(|n| base.join(n)).collect()
}

/// (scene hash, inputs hash) of a scene file as it is now.
pub fn hashes(scene: &Path) -> Result<(String, String), CliError> {
    let bytes = std::fs::read(scene)
        .map_err(|e| CliError::Input(format!("{}: cannot read: {e}", scene.display())))?;
    let mut all = Sha256::new();
    all.update(&bytes);
    for f in referenced_files(scene, &String::from_utf8_lossy(&bytes)) {
        // A missing mesh hashes as its absence; loading the scene reports it properly.
        let data = std::fs::read(&f).unwrap_or_default();
        all.update(f.file_name().map_or(&[][..], |n| n.as_encoded_bytes()));
        all.update((data.len() as u64).to_le_bytes());
        all.update(&data);
    }
    Ok((sha256_hex(&bytes), hex(&all.finalize())))
}

/// Now, as RFC 3339 UTC (civil-from-days, Howard Hinnant's algorithm).
pub fn utc_now() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs()) as i64;
    let (days, rem) = (secs.div_euclid(86_400), secs.rem_euclid(86_400));
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + (m <= 2) as i64;
    format!(
        "{y:04}-{m:02}-{d:02}T{:02}:{:02}:{:02}Z",
        rem / 3600,
        rem / 60 % 60,
        rem % 60
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sha256_of_abc_is_the_standard_one() {
        assert_eq!(
            sha256_hex(b"abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
        );
    }

    #[test]
    fn obj_references_are_found_at_any_depth() {
        let text = r#"{"objects":[{"type":"mesh","obj":"a.obj"},
            {"type":"csg","left":{"type":"mesh","obj":"../b.obj"}}]}"#;
        let f = referenced_files(Path::new("dir/s.json"), text);
        assert_eq!(
            f,
            vec![PathBuf::from("dir/a.obj"), PathBuf::from("dir/../b.obj")]
        );
    }

    #[test]
    fn utc_now_is_well_formed() {
        let s = utc_now();
        assert_eq!(s.len(), 20, "{s}");
        assert!(s.starts_with("20") && s.ends_with('Z'));
    }
}
