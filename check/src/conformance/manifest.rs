//! The manifest of an exported suite (`manifest.json`): what to render, where to put the
//! images, and how they are judged.

use super::cases::{GREY, RED, Test};
use super::profile::PROFILE_BINS;
use serde::{Deserialize, Serialize};
use snell_core::scene::build::MAX_SPP;
use std::path::Path;

/// The manifest's own format version: `check` refuses any other.
pub(crate) const VERSION: u32 = 2;
/// Largest image side a manifest may name (bounds every allocation `check` makes).
pub const MAX_SIDE: u32 = 8192;
/// Largest number of replicates a case may name.
pub(crate) const MAX_REPLICATES: usize = 1024;
/// Distinct spp a `slope_ci` case needs: a line through fewer points has no residual spread
/// (n − 2 degrees of freedom) to give its slope a confidence interval.
pub(crate) const MIN_LADDER: usize = 3;

/// The scene format of an export.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Format {
    /// snell's scene JSON (DESIGN.md's scene format).
    Snell,
    /// Mitsuba 3 scene XML (`<scene version="3.0.0">`).
    Mitsuba,
}

impl Format {
    pub fn parse(s: &str) -> Option<Format> {
        match s {
            "snell" => Some(Format::Snell),
            "mitsuba" => Some(Format::Mitsuba),
            _ => None,
        }
    }

    pub(crate) fn extension(self) -> &'static str {
        match self {
            Format::Snell => "json",
            Format::Mitsuba => "xml",
        }
    }
}

/// One replicate render: the scene to render and the EXR the renderer must write (both
/// relative: the scene to the export directory, the render to the renders directory).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Replicate {
    pub(crate) scene: String,
    pub(crate) render: String,
    pub(crate) seed: u64,
    /// This replicate's spp where it differs from the case's (an spp ladder).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(crate) spp: Option<u32>,
}

impl Replicate {
    /// The samples per pixel to render this replicate with.
    pub(crate) fn spp(&self, case: &CaseEntry) -> u32 {
        self.spp.unwrap_or(case.spp)
    }
}

/// An exported case.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct CaseEntry {
    pub(crate) id: String,
    pub(crate) area: String,
    /// The report's test name (`pooled_z`, `z` or `binomial`).
    pub(crate) test: String,
    pub(crate) spp: u32,
    pub(crate) width: u32,
    pub(crate) height: u32,
    /// The channel of the render the test reads: `R`, or `grey` = (R + G + B) / 3.
    pub(crate) channel: String,
    /// The exact expected image: an EXR with channels `expected` and `mask` (1 = tested).
    pub(crate) expected: String,
    pub(crate) alpha: f64,
    /// The edge-profile test (`profile_chi2`) over the same pixels, when the case has one.
    pub(crate) profile: Option<ProfileTest>,
    /// For the `slope_ci` test: the slope the theory predicts and the rival sampler's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(crate) slope: Option<SlopeTest>,
    pub replicates: Vec<Replicate>,
    /// The conventions the scene relies on, each one sentence.
    pub(crate) conventions: Vec<String>,
}

/// The slopes of a `slope_ci` case (log RMSE against log spp).
#[derive(Debug, Clone, Copy, Serialize, Deserialize)]
pub(crate) struct SlopeTest {
    pub(crate) theory: f64,
    pub(crate) rival: f64,
}

/// The edge-profile test of a case: residuals binned by expected value (`bins` equal-count
/// bins), each bin's mean tested, combined by χ² at `alpha`.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub(crate) struct ProfileTest {
    pub(crate) bins: u32,
    pub(crate) alpha: f64,
}

/// A case of the suite that this export does not pose, and why.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Unsupported {
    pub id: String,
    pub reason: String,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Manifest {
    pub(crate) version: u32,
    pub(crate) snell_version: String,
    pub format: Format,
    pub profile: String,
    pub seed: u64,
    pub(crate) family_alpha: f64,
    pub cases: Vec<CaseEntry>,
    pub unsupported: Vec<Unsupported>,
}

impl Manifest {
    /// Read and validate `DIR/manifest.json`; every error names the file and the place.
    pub(crate) fn read(dir: &Path) -> Result<Manifest, String> {
        Ok(Manifest::read_hashed(dir)?.0)
    }

    /// [`Manifest::read`], with the SHA-256 (lower-case hex) of the bytes read: the export's
    /// identity in a report, so that `snell merge` joins only shards of one export.
    pub(crate) fn read_hashed(dir: &Path) -> Result<(Manifest, String), String> {
        let path = dir.join("manifest.json");
        let text = std::fs::read_to_string(&path)
            .map_err(|e| format!("{}: cannot read: {e}", path.display()))?;
        let hash = crate::fixtures::provenance::sha256_hex(text.as_bytes());
        let m: Manifest = serde_json::from_str(&text)
            .map_err(|e| format!("{}: not a conformance manifest: {e}", path.display()))?;
        if m.version != VERSION {
            return Err(format!(
                "{}: manifest version {} (this snell reads version {VERSION})",
                path.display(),
                m.version
            ));
        }
        for c in &m.cases {
            let at = format!("{}: case {}", path.display(), c.id);
            if c.width == 0 || c.height == 0 || c.width > MAX_SIDE || c.height > MAX_SIDE {
                return Err(format!("{at}: image {}x{} out of range", c.width, c.height));
            }
            if c.replicates.is_empty() || c.replicates.len() > MAX_REPLICATES {
                return Err(format!("{at}: {} replicates", c.replicates.len()));
            }
            let alphas = std::iter::once(c.alpha).chain(c.profile.as_ref().map(|p| p.alpha));
            for a in alphas {
                if !(a > 0.0 && a < 1.0) {
                    return Err(format!("{at}: alpha {a} not in (0, 1)"));
                }
            }
            let Some(test) = Test::parse(&c.test) else {
                return Err(format!(
                    "{at}: test {:?} (expected pooled_z, z, binomial or slope_ci)",
                    c.test
                ));
            };
            for spp in std::iter::once(c.spp).chain(c.replicates.iter().filter_map(|r| r.spp)) {
                if !(1..=MAX_SPP).contains(&spp) {
                    return Err(format!("{at}: spp {spp} not in 1..={MAX_SPP}"));
                }
            }
            match (test, &c.slope) {
                (Test::Slope, None) => {
                    return Err(format!("{at}: a slope_ci case needs its \"slope\""));
                }
                (Test::Slope, Some(s)) if !(s.theory.is_finite() && s.rival.is_finite()) => {
                    return Err(format!(
                        "{at}: slopes {} and {} not finite",
                        s.theory, s.rival
                    ));
                }
                (Test::Slope, Some(_)) => {
                    let mut counts: Vec<u32> = c.replicates.iter().map(|r| r.spp(c)).collect();
                    counts.sort_unstable();
                    counts.dedup();
                    if counts.len() < MIN_LADDER {
                        return Err(format!(
                            "{at}: a slope_ci case needs at least {MIN_LADDER} distinct spp \
                             (has {})",
                            counts.len()
                        ));
                    }
                }
                _ => {}
            }
            if c.channel != RED && c.channel != GREY {
                return Err(format!(
                    "{at}: channel {:?} (expected R or grey)",
                    c.channel
                ));
            }
            if let Some(p) = &c.profile
                && p.bins as usize != PROFILE_BINS
            {
                return Err(format!(
                    "{at}: profile bins {} (this snell bins by {PROFILE_BINS})",
                    p.bins
                ));
            }
            for name in std::iter::once(&c.expected)
                .chain(c.replicates.iter().flat_map(|r| [&r.scene, &r.render]))
            {
                if !relative_inside(name) {
                    return Err(format!("{at}: path {name:?} leaves its directory"));
                }
            }
        }
        Ok((m, hash))
    }

    /// The report ids each case yields, in manifest order: its own and, when it has a profile
    /// test, `ID.profile`. `--shard` slices this list by case.
    pub(crate) fn tests(&self) -> Vec<Vec<String>> {
        self.cases
            .iter()
            .map(|c| {
                std::iter::once(c.id.clone())
                    .chain(c.profile.as_ref().map(|_| format!("{}.profile", c.id)))
                    .collect()
            })
            .collect()
    }
}

/// A relative path with no `..`, root or prefix component.
pub(crate) fn relative_inside(p: &str) -> bool {
    use std::path::Component;
    !p.is_empty()
        && Path::new(p)
            .components()
            .all(|c| matches!(c, Component::Normal(_)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_must_stay_inside_their_directory() {
        assert!(relative_inside("scenes/a/r0.json"));
        assert!(!relative_inside("../x.exr"));
        assert!(!relative_inside("/etc/passwd"));
        assert!(!relative_inside(""));
    }
}
