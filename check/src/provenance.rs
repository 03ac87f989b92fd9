//! What a report says about the run that made it: which snell (version and git commit), the
//! command line, the settings that decide the figures (profile, seed, `--only`, an injected
//! mutant, shard), the thread count and the host. Every JSON, HTML and JUnit report carries one,
//! so a report read later (or a `--mutant` run's report) cannot be mistaken for another run's.

use serde::{Deserialize, Serialize};

/// The provenance of one run. `profile`, `seed`, `only`, `mutant` and `shard` are `None` where
/// the command has no such setting.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Provenance {
    pub snell_version: String,
    /// `git rev-parse HEAD` of the build, `unknown` when built outside a git checkout.
    pub git_commit: String,
    /// The process arguments, the program name first.
    pub command_line: Vec<String>,
    pub profile: Option<String>,
    pub seed: Option<u64>,
    pub only: Option<String>,
    /// The mutant injected into the tracer (`--mutant NAME`): the report is of a broken tracer.
    pub mutant: Option<String>,
    /// `I/N` when the run was one shard of N.
    pub shard: Option<String>,
    pub threads: usize,
    pub host: String,
}

impl Provenance {
    /// The provenance of this process, built by snell `version` at `git_commit`, with rayon's
    /// current thread count and the host name; the run settings are left `None`.
    pub fn of_this_process(version: &str, git_commit: &str) -> Provenance {
        Provenance {
            snell_version: version.to_string(),
            git_commit: git_commit.to_string(),
            command_line: std::env::args().collect(),
            profile: None,
            seed: None,
            only: None,
            mutant: None,
            shard: None,
            threads: rayon::current_num_threads(),
            host: host_name(),
        }
    }

    /// `key: value` pairs of every field that is set, in a fixed order (for the HTML header and
    /// JUnit's `<properties>`).
    pub(crate) fn pairs(&self) -> Vec<(&'static str, String)> {
        let mut v = vec![
            ("snell_version", self.snell_version.clone()),
            ("git_commit", self.git_commit.clone()),
            ("command_line", self.command_line.join(" ")),
        ];
        let opt = [
            ("profile", self.profile.clone()),
            ("seed", self.seed.map(|s| s.to_string())),
            ("only", self.only.clone()),
            ("mutant", self.mutant.clone()),
            ("shard", self.shard.clone()),
        ];
        v.extend(opt.into_iter().filter_map(|(k, x)| Some((k, x?))));
        v.push(("threads", self.threads.to_string()));
        v.push(("host", self.host.clone()));
        v
    }
}

/// The host name: `$HOSTNAME`, else the kernel's (`/proc/sys/kernel/hostname`, `/etc/hostname`),
/// else `unknown`.
fn host_name() -> String {
    std::env::var("HOSTNAME")
        .ok()
        .or_else(|| std::fs::read_to_string("/proc/sys/kernel/hostname").ok())
        .or_else(|| std::fs::read_to_string("/etc/hostname").ok())
        .map(|s| s.trim().to_string())
        .filter(|s| !s.is_empty())
        .unwrap_or_else(|| "unknown".to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pairs_name_the_mutant_and_skip_unset_settings() {
        let mut p = Provenance::of_this_process("0.1.0", "abc123");
        p.mutant = Some("no-tir".into());
        p.seed = Some(7);
        let keys: Vec<_> = p.pairs().into_iter().map(|(k, _)| k).collect();
        assert_eq!(
            keys,
            [
                "snell_version",
                "git_commit",
                "command_line",
                "seed",
                "mutant",
                "threads",
                "host"
            ]
        );
        assert!(p.pairs().contains(&("mutant", "no-tir".to_string())));
        assert!(!p.host.is_empty() && p.threads >= 1);
    }
}
