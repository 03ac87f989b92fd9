//! A conformance report's identity (`conformance` in its JSON: the export, the renderer, the
//! shard) and `snell merge` of the `--shard I/N` parts of one `conformance run|check` into the
//! report one unsharded run gives.
//!
//! A shard judges every N-th case of the manifest (`crate::shard`), each at the α the manifest
//! gives it — its share of the family α over the *whole* export — so a case's statistic,
//! p-value and verdict do not depend on the split. Merging reorders the parts' cases into
//! manifest order and recounts the summary; nothing is recomputed, so every figure is the
//! part's, bit for bit (finite numbers round-trip through serde_json exactly; which infinity a
//! JSON `null` was is kept in [`ConformanceRun::infinite`]).

use super::manifest::Format;
use crate::Error;
use crate::merge::{Given, read_parts};
use crate::provenance::Provenance;
use crate::shard::Shard;
use crate::validate::case::Case;
use crate::validate::report::{Report, Summary};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// What a conformance report is of: the settings that must agree for shards to be merged.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ConformanceRun {
    /// SHA-256 of the export's `manifest.json`, as read.
    pub(crate) manifest_sha256: String,
    pub(crate) format: Format,
    /// Who rendered (`snell`, `mitsuba:VARIANT` or the command template); `null` for
    /// `conformance check`, which judges renders it did not make.
    pub(crate) renderer: Option<String>,
    /// The report ids of every case of the export (its own and `ID.profile`), by manifest
    /// case, in manifest order: what `--shard` slices.
    pub(crate) tests: Vec<Vec<String>>,
    /// This part's shard, or `null` for a whole run (and a merged one).
    pub(crate) shard: Option<Shard>,
    /// The infinite figures of the report's cases, which its JSON writes as `null` like NaN.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub(crate) infinite: Vec<Infinite>,
}

/// One infinite figure of a case: `value` is `inf` or `-inf`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(crate) struct Infinite {
    pub(crate) case: String,
    pub(crate) field: String,
    pub(crate) value: String,
}

/// The number fields of a case, by their JSON names.
fn figures(c: &mut Case) -> [(&'static str, &mut f64); 7] {
    [
        ("oracle", &mut c.oracle),
        ("estimate", &mut c.estimate),
        ("stderr", &mut c.stderr),
        ("statistic", &mut c.statistic),
        ("p_value", &mut c.p_value),
        ("alpha", &mut c.alpha),
        ("time_s", &mut c.time_s),
    ]
}

/// Every infinite figure of `cases`, in case then field order.
pub(crate) fn infinities(cases: &[Case]) -> Vec<Infinite> {
    let mut out = Vec::new();
    for c in cases {
        let mut c = c.clone();
        let id = c.id.clone();
        for (field, v) in figures(&mut c) {
            if v.is_infinite() {
                out.push(Infinite {
                    case: id.clone(),
                    field: field.into(),
                    value: if *v > 0.0 { "inf" } else { "-inf" }.into(),
                });
            }
        }
    }
    out
}

/// Put back the infinities a report's JSON wrote as `null` (and [`f64_or_nan`] read as NaN).
///
/// [`f64_or_nan`]: crate::json::f64_or_nan
fn restore(cases: &mut [Case], list: &[Infinite], p: &Path) -> Result<(), Error> {
    for inf in list {
        let bad = |m: &str| Error::Input(format!("{}: conformance.infinite: {m}", p.display()));
        let c = cases
            .iter_mut()
            .find(|c| c.id == inf.case)
            .ok_or_else(|| bad(&format!("no case {:?}", inf.case)))?;
        let v = match inf.value.as_str() {
            "inf" => f64::INFINITY,
            "-inf" => f64::NEG_INFINITY,
            other => return Err(bad(&format!("value {other:?} (expected inf or -inf)"))),
        };
        let (_, slot) = figures(c)
            .into_iter()
            .find(|(f, _)| *f == inf.field)
            .ok_or_else(|| bad(&format!("no number field {:?}", inf.field)))?;
        if !slot.is_nan() {
            return Err(bad(&format!(
                "{}.{} is {} in the JSON, not null",
                inf.case, inf.field, slot
            )));
        }
        *slot = v;
    }
    Ok(())
}

/// A report's summary, counted from its cases.
pub(crate) fn summary(cases: &[Case], family_alpha: f64) -> Summary {
    let passed = cases.iter().filter(|c| c.pass).count();
    Summary {
        total: cases.len(),
        passed,
        failed: cases.len() - passed,
        family_alpha,
        // Šidák over the exported tests of the manifest (cases and their profile tests).
        budget: "exported".to_string(),
    }
}

/// Read the `--json` reports of the N shards of one `conformance run|check` and join them into
/// the report one unsharded run gives: cases in manifest order, the summary recounted,
/// `duration_s` the parts' sum. `provenance` is the merging process's (the parts' profile,
/// seed and mutant are kept). Every shard must be given once, all of one export, renderer,
/// build and mutant.
pub fn merge(parts: &[PathBuf], provenance: Provenance) -> Result<Report, Error> {
    let mut read: Vec<(&Path, Report)> = read_parts(
        parts,
        "a conformance report (`conformance run|check --json`)",
    )?;
    for (p, r) in &mut read {
        let Some(run) = r.conformance.clone() else {
            return Err(Error::Input(format!(
                "{}: not a conformance report (no `conformance` field: a `snell validate` \
                 report, or one of a snell older than `--shard`)",
                p.display()
            )));
        };
        restore(&mut r.cases, &run.infinite, p)?;
    }
    let Some((p0, r0)) = read.first() else {
        return Err(Error::Input("merge: no parts given".into()));
    };
    let run0 = r0.conformance.as_ref().expect("checked above");
    let key = |r: &Report| {
        let c = r.conformance.as_ref().expect("checked above");
        (
            c.manifest_sha256.clone(),
            c.format,
            c.tests.clone(),
            r.profile.clone(),
            r.seed,
            r.summary.family_alpha.to_bits(),
        )
    };
    let n = run0.shard.map_or(1, |s| s.count);
    let mut given = Given::new(n);
    let mut cases = Vec::new();
    let mut duration = 0.0;
    for (p, r) in &read {
        let run = r.conformance.as_ref().expect("checked above");
        let what = |m: &str| {
            Error::Input(format!(
                "{}: {m} (first part {})",
                p.display(),
                p0.display()
            ))
        };
        if key(r) != key(r0) {
            return Err(what("of a different export: its manifest differs"));
        }
        if run.renderer != run0.renderer {
            let by = |r: &ConformanceRun| {
                r.renderer
                    .clone()
                    .unwrap_or_else(|| "a renderer it does not name (`conformance check`)".into())
            };
            return Err(what(&format!(
                "rendered by {}, but the first part by {}",
                by(run),
                by(run0)
            )));
        }
        let b = (&r.provenance.snell_version, &r.provenance.git_commit);
        if b != (&r0.provenance.snell_version, &r0.provenance.git_commit)
            || r.provenance.mutant != r0.provenance.mutant
        {
            return Err(what("made by a different build or mutant"));
        }
        let s = run.shard.unwrap_or(Shard { index: 1, count: 1 });
        if s.count != n {
            return Err(what(&format!("shard {s} of a split into {n}")));
        }
        given.claim(s.index, p)?;
        let want: Vec<&String> = s
            .slice(run.tests.iter().collect())
            .into_iter()
            .flatten()
            .collect();
        let got: Vec<&String> = r.cases.iter().map(|c| &c.id).collect();
        if got != want {
            return Err(what(
                "its cases are not its shard's (an unfinished or edited part)",
            ));
        }
        duration += r.duration_s;
        cases.extend(r.cases.iter().cloned());
    }
    given.all_there()?;
    let order: Vec<&String> = run0.tests.iter().flatten().collect();
    cases.sort_by_key(|c| order.iter().position(|id| **id == c.id));
    let mut provenance = provenance;
    provenance.profile = r0.provenance.profile.clone();
    provenance.seed = r0.provenance.seed;
    provenance.mutant = r0.provenance.mutant.clone();
    Ok(Report {
        snell_version: r0.snell_version.clone(),
        profile: r0.profile.clone(),
        seed: r0.seed,
        duration_s: duration,
        provenance,
        summary: summary(&cases, r0.summary.family_alpha),
        conformance: Some(ConformanceRun {
            shard: None,
            infinite: infinities(&cases),
            ..run0.clone()
        }),
        cases,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn case(id: &str, statistic: f64, p_value: f64) -> Case {
        let mut c = Case::z("z", 0.5, 0.5, 0.0, 0.01);
        c.id = id.into();
        c.statistic = statistic;
        c.p_value = p_value;
        c
    }

    #[test]
    fn infinities_survive_the_json_round_trip_and_nan_stays_nan() {
        let cases = vec![
            case("a", f64::INFINITY, 0.0),
            case("b", f64::NAN, 1.0),
            case("c", f64::NEG_INFINITY, 0.0),
        ];
        let list = infinities(&cases);
        assert_eq!(list.len(), 2, "{list:?}");
        let text = serde_json::to_string(&cases).unwrap();
        let mut back: Vec<Case> = serde_json::from_str(&text).unwrap();
        assert!(back[0].statistic.is_nan());
        restore(&mut back, &list, Path::new("p.json")).unwrap();
        assert_eq!(back[0].statistic, f64::INFINITY);
        assert!(back[1].statistic.is_nan());
        assert_eq!(back[2].statistic, f64::NEG_INFINITY);
        assert_eq!(infinities(&back), list);
        // A list naming a finite figure is an edited part.
        let mut edited = list.clone();
        edited[0].field = "oracle".into();
        let e = restore(&mut back, &edited, Path::new("p.json")).unwrap_err();
        assert!(e.to_string().contains("p.json") && e.to_string().contains("a.oracle"));
    }
}
