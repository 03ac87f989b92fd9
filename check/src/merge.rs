//! `snell merge PART.json… -o ALL.json`: join the shards of a calibration (`validate
//! --calibrate --shard I/N --json PART.json`) into exactly the report one unsharded run gives.
//! Every shard 1..N must be given once, all with the same settings; the findings are then
//! computed from the union of the per-seed results (sorted by seed), so p-values, KS statistics
//! and verdicts are bit for bit those of one run.

use crate::Error;
use crate::validate::calibrate::{CalibrationReport, Runs};
use std::path::{Path, PathBuf};

/// Read the parts and join them. `provenance` is the merging process's; the parts'
/// provenances must agree on the build (version and commit).
pub fn merge(
    parts: &[PathBuf],
    provenance: crate::provenance::Provenance,
) -> Result<CalibrationReport, Error> {
    let mut read = Vec::new();
    for p in parts {
        let text = std::fs::read_to_string(p)
            .map_err(|e| Error::Input(format!("{}: {e}", p.display())))?;
        let r: CalibrationReport = serde_json::from_str(&text).map_err(|e| {
            Error::Input(format!(
                "{}: not a calibration report (`validate --calibrate --json`): {e}",
                p.display()
            ))
        })?;
        read.push((p.as_path(), r));
    }
    let runs = join(&read)?;
    let calibration = Some(runs.findings());
    let mut provenance = provenance;
    let first = &read[0].1.provenance;
    provenance.profile = first.profile.clone();
    provenance.seed = first.seed;
    provenance.only = first.only.clone();
    provenance.mutant = first.mutant.clone();
    Ok(CalibrationReport {
        provenance,
        runs,
        calibration,
    })
}

/// Check the parts are the N shards of one calibration, each once, and join their runs.
fn join(parts: &[(&Path, CalibrationReport)]) -> Result<Runs, Error> {
    let Some((p0, r0)) = parts.first() else {
        return Err(Error::Input("merge: no parts given".into()));
    };
    let key = |r: &Runs| {
        (
            r.profile.clone(),
            r.first_seed,
            r.seeds,
            r.only.clone(),
            r.budget.clone(),
            r.null_cases.clone(),
        )
    };
    let n = r0.runs.shard.map_or(1, |s| s.count);
    let mut by_index: Vec<Option<&Path>> = vec![None; n as usize];
    let mut all = Vec::new();
    for (p, r) in parts {
        let what = |m: &str| {
            Error::Input(format!(
                "{}: {m} (first part {})",
                p.display(),
                p0.display()
            ))
        };
        if key(&r.runs) != key(&r0.runs) {
            return Err(what(
                "a different calibration: profile, seeds, --only or budget differ",
            ));
        }
        let b = (&r.provenance.snell_version, &r.provenance.git_commit);
        if b != (&r0.provenance.snell_version, &r0.provenance.git_commit)
            || r.provenance.mutant != r0.provenance.mutant
        {
            return Err(what("made by a different build or mutant"));
        }
        let s = r.runs.shard.map_or((1, 1), |s| (s.index, s.count));
        if s.1 != n {
            return Err(what(&format!("shard {}/{} of a split into {n}", s.0, s.1)));
        }
        let slot = &mut by_index[(s.0 - 1) as usize];
        if let Some(prev) = slot {
            return Err(Error::Input(format!(
                "shard {}/{n} given twice: {} and {}",
                s.0,
                prev.display(),
                p.display()
            )));
        }
        *slot = Some(p);
        let expected: Vec<u64> = (0..r.runs.seeds)
            .filter(|k| r.runs.shard.is_none_or(|sh| sh.includes(*k)))
            .map(|k| r.runs.first_seed + k)
            .collect();
        let got: Vec<u64> = r.runs.runs.iter().map(|x| x.seed).collect();
        if got != expected {
            return Err(what(
                "its seeds are not those of its shard (an unfinished or edited part)",
            ));
        }
        all.extend(r.runs.runs.iter().cloned());
    }
    let missing: Vec<String> = by_index
        .iter()
        .enumerate()
        .filter(|(_, p)| p.is_none())
        .map(|(i, _)| format!("{}/{n}", i + 1))
        .collect();
    if !missing.is_empty() {
        return Err(Error::Input(format!(
            "merge: shard{} {} missing",
            if missing.len() > 1 { "s" } else { "" },
            missing.join(", ")
        )));
    }
    all.sort_by_key(|r| r.seed);
    Ok(Runs {
        shard: None,
        runs: all,
        ..r0.runs.clone()
    })
}

/// A self-contained HTML page of a (merged) calibration: provenance and the table.
pub fn calibration_html(r: &CalibrationReport) -> String {
    use crate::junit::esc;
    let mut s = String::from(
        "<!DOCTYPE html><html><head><meta charset=\"utf-8\"><title>snell calibration</title></head><body><h1>snell validate --calibrate</h1><table>",
    );
    for (k, v) in r.provenance.pairs() {
        s.push_str(&format!(
            "<tr><th align=left>{}</th><td>{}</td></tr>",
            esc(k),
            esc(&v)
        ));
    }
    s.push_str("</table><pre>");
    if let Some(c) = &r.calibration {
        s.push_str(&esc(&c.table()));
    }
    s.push_str("</pre></body></html>\n");
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::provenance::Provenance;
    use crate::shard::Shard;
    use crate::validate::calibrate::calibrate_runs;
    use crate::validate::suite::{Options, Profile};

    /// A cheap calibration: two fast budgeted cases over 6 seeds.
    fn opts() -> Options {
        Options {
            only: Some("{fresnel.schlick.stochastic,glossy.*}".into()),
            ..Options::new(Profile::Quick, 3)
        }
    }

    fn part(dir: &Path, runs: Runs, name: &str) -> PathBuf {
        let p = dir.join(name);
        let r = CalibrationReport {
            provenance: Provenance::of_this_process("0.1.0", "c0ffee"),
            calibration: None,
            runs,
        };
        std::fs::write(&p, serde_json::to_string_pretty(&r).unwrap()).unwrap();
        p
    }

    #[test]
    fn n_merged_shards_equal_one_run_bit_for_bit_and_bad_sets_are_named() {
        const K: u64 = 6;
        let o = opts();
        let whole = calibrate_runs(&o, K, None, &|_| {}).unwrap();
        assert!(!whole.null_cases.is_empty());
        let one = serde_json::to_string(&whole.findings()).unwrap();
        let dir = std::env::temp_dir().join(format!("snell-merge-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let prov = || Provenance::of_this_process("0.1.0", "c0ffee");
        for n in [1u64, 2, 4] {
            let mut parts = Vec::new();
            for i in 1..=n {
                let sh = Shard { index: i, count: n };
                let r = calibrate_runs(&o, K, Some(sh), &|_| {}).unwrap();
                parts.push(part(&dir, r, &format!("p{i}of{n}.json")));
            }
            parts.reverse();
            let m = merge(&parts, prov()).unwrap();
            assert_eq!(m.runs.runs, whole.runs, "{n} shards");
            assert_eq!(serde_json::to_string(&m.calibration.unwrap()).unwrap(), one);
            if n > 1 {
                let e = merge(&parts[1..], prov()).unwrap_err().to_string();
                assert!(e.contains(&format!("shard {n}/{n} missing")), "{e}");
                let mut dup = parts.clone();
                dup.push(parts[0].clone());
                let e = merge(&dup, prov()).unwrap_err().to_string();
                assert!(e.contains(&format!("shard {n}/{n} given twice")), "{e}");
            }
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
}
