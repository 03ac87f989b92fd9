//! `snell conformance export DIR`: scene files per replicate, the exact expected image with its
//! mask, and the manifest.

use super::cases::{COMMON, Mask, ctx, plan};
use super::manifest::{
    CaseEntry, Format, Manifest, ProfileTest, Replicate, SlopeTest, Unsupported, VERSION,
};
use super::profile::PROFILE_BINS;
use super::translate_mitsuba::{self, Mistranslation, mitsuba_seed, to_mitsuba};
use crate::Error;
use crate::validate::budget::{FAMILY_ALPHA, sidak};
use crate::validate::scenes::{as_file, partly_covered, penumbra_pixels};
use crate::validate::suite::Profile;
use snell_core::output::{ExrImage, write_atomically, write_exr};
use std::path::Path;

/// What to export.
#[derive(Debug, Clone)]
pub struct ExportOptions {
    pub format: Format,
    pub profile: Profile,
    /// The suite seed (`snell validate --seed`): the same seed poses the same scenes.
    pub seed: u64,
    /// Mitsuba only: a deliberate mistranslation (power checks).
    pub mistranslate: Option<Mistranslation>,
}

/// The expected image's channels: `expected` (the exact value) and `mask` (1 where tested).
pub(crate) const EXPECTED: &str = "expected";
pub(crate) const MASK: &str = "mask";

fn io_err(path: &Path, e: impl std::fmt::Display) -> Error {
    Error::Input(format!("{}: cannot write: {e}", path.display()))
}

fn write_text(path: &Path, text: &str) -> Result<(), Error> {
    write_atomically(path, |w| std::io::Write::write_all(w, text.as_bytes()))
        .map_err(|e| io_err(path, e))
}

fn mkdir(path: &Path) -> Result<(), Error> {
    std::fs::create_dir_all(path).map_err(|e| io_err(path, e))
}

/// Export into `dir` (created; an existing directory must be empty or a previous export) and
/// return the manifest. `progress(i, n, id)` is called before case `i` of `n`.
pub fn export(
    dir: &Path,
    opts: &ExportOptions,
    progress: &dyn Fn(usize, usize, &str),
) -> Result<Manifest, Error> {
    if opts.mistranslate.is_some() && opts.format != Format::Mitsuba {
        return Err(Error::Input(
            "--mistranslate applies to --format mitsuba only".into(),
        ));
    }
    if let Ok(mut entries) = std::fs::read_dir(dir)
        && entries.next().is_some()
        && !dir.join("manifest.json").is_file()
    {
        return Err(Error::Input(format!(
            "{}: exists and is neither empty nor a conformance export; refusing to write into it",
            dir.display()
        )));
    }
    let (cases, not) = plan(opts.profile, opts.format);
    // One family α over every test of the export: each case's own test, plus its profile test.
    let tests = cases.iter().map(|e| 1 + usize::from(e.profile)).sum();
    let alpha = sidak(FAMILY_ALPHA, tests);
    let mut entries = Vec::new();
    for (i, e) in cases.iter().enumerate() {
        progress(i, cases.len(), e.id);
        let pose = (e.pose)(&ctx(opts.profile, opts.seed, e.id, alpha));
        let case_dir = dir.join("scenes").join(e.id);
        mkdir(&case_dir)?;
        let mut replicates = Vec::new();
        for (r, v) in pose.scenes.iter().enumerate() {
            let name = format!("scenes/{}/r{r}.{}", e.id, opts.format.extension());
            let text = match opts.format {
                Format::Snell => serde_json::to_string_pretty(&as_file(v)).expect("JSON value"),
                Format::Mitsuba => to_mitsuba(
                    v,
                    &translate_mitsuba::Options {
                        wrong: opts.mistranslate,
                        normal_incidence: e.normal_incidence,
                    },
                )
                .unwrap_or_else(|m| panic!("{}: exportable case untranslatable: {m}", e.id)),
            };
            write_text(&dir.join(&name), &text)?;
            let seed = v["render"]["seed"].as_u64().expect("scene seed");
            let spp = v["render"]["spp"].as_u64().expect("scene spp") as u32;
            replicates.push(Replicate {
                scene: name,
                render: format!("{}/r{r}.exr", e.id),
                seed: match opts.format {
                    Format::Snell => seed,
                    Format::Mitsuba => mitsuba_seed(seed),
                },
                spp: (spp != pose.spp).then_some(spp),
            });
        }
        let expected = format!("expected/{}.exr", e.id);
        mkdir(&dir.join("expected"))?;
        let size = pose.size as usize;
        let penumbra = (e.mask == Mask::Penumbra).then(|| penumbra_pixels(&pose));
        let img = ExrImage {
            width: size,
            height: size,
            channels: vec![
                (
                    EXPECTED.into(),
                    pose.want.iter().map(|&w| w as f32).collect(),
                ),
                (
                    MASK.into(),
                    pose.want
                        .iter()
                        .enumerate()
                        .map(|(k, &w)| {
                            let tested = match e.mask {
                                Mask::PartlyCovered => partly_covered(w),
                                Mask::All => true,
                                Mask::Penumbra => penumbra.as_ref().expect("penumbra mask")[k],
                                Mask::Given => pose.tested.as_ref().expect("tested pixels")[k],
                            };
                            f32::from(u8::from(tested))
                        })
                        .collect(),
                ),
            ],
            variance_dof: None,
        };
        let path = dir.join(&expected);
        write_exr(&path, &img).map_err(|e| io_err(&path, e))?;
        entries.push(CaseEntry {
            id: e.id.into(),
            area: e.id.split('.').next().unwrap_or(e.id).into(),
            test: e.test.name().into(),
            spp: pose.spp,
            width: pose.size,
            height: pose.size,
            channel: e.channel.into(),
            expected,
            alpha,
            profile: e.profile.then_some(ProfileTest {
                bins: PROFILE_BINS as u32,
                alpha,
            }),
            slope: e.slope.map(|[theory, rival]| SlopeTest { theory, rival }),
            replicates,
            conventions: COMMON
                .iter()
                .chain(&e.conventions)
                .map(|s| s.to_string())
                .collect(),
        });
    }
    let manifest = Manifest {
        version: VERSION,
        snell_version: env!("CARGO_PKG_VERSION").into(),
        format: opts.format,
        profile: opts.profile.name().into(),
        seed: opts.seed,
        family_alpha: FAMILY_ALPHA,
        cases: entries,
        unsupported: not
            .into_iter()
            .map(|(id, reason)| Unsupported { id, reason })
            .collect(),
    };
    let text = serde_json::to_string_pretty(&manifest).expect("manifest serialises");
    write_text(&dir.join("manifest.json"), &text)?;
    Ok(manifest)
}
