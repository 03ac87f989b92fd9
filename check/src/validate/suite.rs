//! The registry of cases, the `--only` filter, profiles and seeds, and the run loop.

use super::areas::AREAS;
use super::budget::{FAMILY_ALPHA, sidak};
use super::case::Case;
use super::report::{Report, Summary};
use crate::provenance::Provenance;
use snell_core::sampling::splitmix64 as mix;
use std::time::Instant;

/// How much work each case does. `quick` is the default and CI's profile (under 60 s on two
/// cores); `full` uses more samples and adds cases (under 15 minutes).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Profile {
    Quick,
    Full,
}

impl Profile {
    pub fn name(self) -> &'static str {
        match self {
            Profile::Quick => "quick",
            Profile::Full => "full",
        }
    }

    pub fn parse(s: &str) -> Option<Profile> {
        match s {
            "quick" => Some(Profile::Quick),
            "full" => Some(Profile::Full),
            _ => None,
        }
    }
}

/// What a case's verdict means for the false-alarm budget.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// A test of a null hypothesis the correct tracer satisfies: can raise a false alarm with
    /// probability `alpha`, which is its share of the family budget.
    Null,
    /// Deterministic (tolerance): cannot raise a false alarm; `alpha` is 0.
    Deterministic,
    /// A known-wrong estimator must be rejected at the case's `alpha` (power, not budgeted).
    Power,
}

/// What a case function gets: the profile, its own seed and its α.
#[derive(Debug, Clone, Copy)]
pub struct Ctx {
    pub profile: Profile,
    /// This case's seed: the suite seed mixed with the case id, so cases are independent.
    pub seed: u64,
    pub alpha: f64,
}

impl Ctx {
    /// `quick` in the quick profile, `full` otherwise.
    pub(crate) fn pick<T>(&self, quick: T, full: T) -> T {
        match self.profile {
            Profile::Quick => quick,
            Profile::Full => full,
        }
    }

    /// The quick profile's context at case seed `seed` and α 0.01, for the areas' unit tests.
    #[cfg(test)]
    pub(crate) fn quick(seed: u64) -> Ctx {
        Ctx {
            profile: Profile::Quick,
            seed,
            alpha: 0.01,
        }
    }

    /// A seed derived from this case's seed for sub-render `k` (replicates, sample counts).
    pub(crate) fn sub_seed(&self, k: u64) -> u64 {
        mix(self.seed ^ mix(k.wrapping_add(0x51ed_270b_2736_97d5)))
    }
}

/// A registered case.
#[derive(Clone, Copy)]
pub struct CaseDef {
    pub id: &'static str,
    pub kind: Kind,
    /// Run only in the full profile.
    pub full_only: bool,
    pub(crate) run: fn(&Ctx) -> Case,
}

impl CaseDef {
    pub(crate) const fn new(id: &'static str, kind: Kind, run: fn(&Ctx) -> Case) -> Self {
        CaseDef {
            id,
            kind,
            full_only: false,
            run,
        }
    }

    /// The case's area: the first component of its id.
    pub fn area(&self) -> &'static str {
        self.id.split('.').next().unwrap_or(self.id)
    }

    pub(crate) const fn full_only(mut self) -> Self {
        self.full_only = true;
        self
    }
}

/// Every case, in report order: the areas of [`AREAS`] in turn.
pub fn registry() -> Vec<CaseDef> {
    AREAS.iter().flat_map(|(_, cases)| cases()).collect()
}

/// The cases a run executes: those of the profile, filtered by `only` — a glob (`*`, `?`,
/// `[…]`, `{a,b}`) when it contains one of those, else a substring of the id. A malformed glob
/// is an error naming it.
pub(crate) fn select(profile: Profile, only: Option<&str>) -> Result<Vec<CaseDef>, String> {
    let filter = only.map(Filter::new).transpose()?;
    Ok(in_profile(profile)
        .into_iter()
        .filter(|c| filter.as_ref().is_none_or(|f| f.matches(c.id)))
        .collect())
}

/// Every case of the profile, unfiltered.
pub(crate) fn in_profile(profile: Profile) -> Vec<CaseDef> {
    registry()
        .into_iter()
        .filter(|c| profile == Profile::Full || !c.full_only)
        .collect()
}

/// The `--only` filter: a glob (with `globset`'s syntax; `*` crosses the dots of an id) if the
/// pattern has a glob metacharacter, otherwise a substring.
#[derive(Debug, Clone)]
pub(crate) enum Filter {
    Glob(globset::GlobMatcher),
    Substring(String),
}

impl Filter {
    pub(crate) fn new(pattern: &str) -> Result<Filter, String> {
        if pattern.contains(['*', '?', '[', '{']) {
            let g = globset::Glob::new(pattern)
                .map_err(|e| format!("--only {pattern:?}: not a valid glob: {e}"))?;
            Ok(Filter::Glob(g.compile_matcher()))
        } else {
            Ok(Filter::Substring(pattern.to_string()))
        }
    }

    pub(crate) fn matches(&self, id: &str) -> bool {
        match self {
            Filter::Glob(g) => g.is_match(id),
            Filter::Substring(s) => id.contains(s.as_str()),
        }
    }
}

/// Over which cases the family α is shared.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Budget {
    /// Over every budgeted case of the profile, whatever `--only` selects: a case's α, and so
    /// its verdict, is the same in a filtered run as in the whole suite (the default).
    #[default]
    Profile,
    /// Over the selected cases only (`--budget selected`): a filtered run is a family of its
    /// own, with larger α per case.
    Selected,
}

impl Budget {
    pub(crate) fn name(self) -> &'static str {
        match self {
            Budget::Profile => "profile",
            Budget::Selected => "selected",
        }
    }

    pub fn parse(s: &str) -> Option<Budget> {
        match s {
            "profile" => Some(Budget::Profile),
            "selected" => Some(Budget::Selected),
            _ => None,
        }
    }
}

/// Options of one suite run.
#[derive(Debug, Clone)]
pub struct Options {
    pub profile: Profile,
    pub seed: u64,
    pub only: Option<String>,
    pub budget: Budget,
}

impl Options {
    /// The whole profile at `seed`, budget shared over the profile.
    pub fn new(profile: Profile, seed: u64) -> Options {
        Options {
            profile,
            seed,
            only: None,
            budget: Budget::Profile,
        }
    }

    /// The selected cases (an invalid `only` glob is an error).
    pub fn cases(&self) -> Result<Vec<CaseDef>, String> {
        select(self.profile, self.only.as_deref())
    }

    /// The α of each budgeted case: Šidák's share of [`FAMILY_ALPHA`] over the budgeted
    /// (non-deterministic) cases of the profile, or of the selection with [`Budget::Selected`].
    pub fn case_alpha(&self) -> Result<f64, String> {
        let over = match self.budget {
            Budget::Profile => in_profile(self.profile),
            Budget::Selected => self.cases()?,
        };
        let budgeted = over
            .iter()
            .filter(|d| d.kind != Kind::Deterministic)
            .count();
        Ok(sidak(FAMILY_ALPHA, budgeted))
    }
}

/// Run the selected cases in order; `progress(i, id)` is called before case `i` starts. The
/// report's provenance names the settings; its build fields are this crate's version and an
/// `unknown` commit until the caller (the binary, which knows its commit) fills them in.
pub fn run(opts: &Options, progress: &dyn Fn(usize, &str)) -> Result<Report, String> {
    let start = Instant::now();
    let defs = opts.cases()?;
    let alpha = opts.case_alpha()?;
    let mut cases = Vec::with_capacity(defs.len());
    for (i, d) in defs.iter().enumerate() {
        progress(i, d.id);
        cases.push(run_one(d, opts, alpha));
    }
    let passed = cases.iter().filter(|c| c.pass).count();
    let mut provenance = Provenance::of_this_process(env!("CARGO_PKG_VERSION"), "unknown");
    provenance.profile = Some(opts.profile.name().to_string());
    provenance.seed = Some(opts.seed);
    provenance.only = opts.only.clone();
    provenance.mutant = snell_core::mutant::selected().map(|m| m.name().to_string());
    Ok(Report {
        snell_version: env!("CARGO_PKG_VERSION").to_string(),
        profile: opts.profile.name().to_string(),
        seed: opts.seed,
        duration_s: start.elapsed().as_secs_f64(),
        provenance,
        summary: Summary {
            total: cases.len(),
            passed,
            failed: cases.len() - passed,
            family_alpha: FAMILY_ALPHA,
            budget: opts.budget.name().to_string(),
        },
        cases,
        conformance: None,
    })
}

/// Run one case with its seed and α, and stamp id, area and time on the result.
pub fn run_one(d: &CaseDef, opts: &Options, alpha: f64) -> Case {
    let ctx = Ctx {
        profile: opts.profile,
        seed: case_seed(opts.seed, d.id),
        alpha: if d.kind == Kind::Deterministic {
            0.0
        } else {
            alpha
        },
    };
    let t = Instant::now();
    let non_finite = super::scenes::non_finite_count();
    let mut c = (d.run)(&ctx);
    c.time_s = t.elapsed().as_secs_f64();
    // No NaN or Inf sample, ever: a case whose renders produced one fails.
    let non_finite = super::scenes::non_finite_count() - non_finite;
    if non_finite > 0 {
        c.pass = false;
        c.note = format!("{non_finite} NaN/Inf samples; {}", c.note);
    }
    c.id = d.id.to_string();
    c.area = d.area().to_string();
    c.alpha = ctx.alpha;
    c
}

/// The seed a case gets in a suite run with seed `suite_seed` (so `snell conformance export`
/// poses the very scenes `snell validate` renders).
pub(crate) fn case_seed(suite_seed: u64, id: &str) -> u64 {
    mix(suite_seed ^ fnv1a(id))
}

/// FNV-1a of a string (stable across Rust versions, unlike `DefaultHasher`).
fn fnv1a(s: &str) -> u64 {
    s.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ b as u64).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_is_a_glob_with_wildcards_and_a_substring_without() {
        let m = |p: &str, id: &str| Filter::new(p).unwrap().matches(id);
        assert!(m("fresnel.*", "fresnel.schlick.deterministic"));
        assert!(!m("fresnel.*", "beer.slab"));
        assert!(m("*.jittered", "antialiasing.edge.jittered"));
        assert!(m("schlick", "fresnel.schlick.stochastic"));
        assert!(m("f?esnel*", "fresnel.x"));
        assert!(m("{beer,fresnel}.*", "beer.slab"));
        assert!(!m("fresnel", "Fresnel.x"));
        assert!(Filter::new("fresnel.[").unwrap_err().contains("fresnel.["));
    }

    #[test]
    fn only_keeps_each_cases_suite_alpha_unless_the_budget_is_the_selection() {
        let suite = Options::new(Profile::Quick, 0);
        let only = Options {
            only: Some("fresnel.*".into()),
            ..suite.clone()
        };
        assert_eq!(only.case_alpha(), suite.case_alpha());
        let selected = Options {
            budget: Budget::Selected,
            ..only.clone()
        };
        assert!(selected.case_alpha().unwrap() > suite.case_alpha().unwrap());
    }

    #[test]
    fn case_ids_are_unique_and_each_case_is_in_the_area_its_id_names() {
        let r = registry();
        let mut ids: Vec<_> = r.iter().map(|c| c.id).collect();
        ids.sort();
        ids.dedup();
        assert_eq!(ids.len(), r.len());
        for (area, cases) in AREAS {
            for c in cases() {
                assert_eq!(c.area(), area, "{} is registered in {area}", c.id);
            }
        }
        let mut names: Vec<_> = AREAS.iter().map(|(a, _)| *a).collect();
        names.sort();
        names.dedup();
        assert_eq!(names.len(), AREAS.len(), "an area is listed twice");
    }
}
