//! `snell conformance run DIR --renderer R`: render every scene of an export, then check.

use super::manifest::{Format, Manifest};
use crate::Error;
use crate::progress::progress_bar;
use crate::shard::Shard;
use snell_core::mutant::{self, Mutant};
use snell_core::output::write_film;
use snell_core::render::render;
use snell_core::scene::load_with_overrides;
use std::io::IsTerminal;
use std::path::Path;
use std::process::Command;
use std::time::{Duration, Instant};

/// Who renders.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Renderer {
    /// snell itself, in this process (optionally with a mutant of the catalogue injected).
    Snell { mutant: Option<Mutant> },
    /// Mitsuba 3 through `tools/mitsuba_conformance.py` with this variant.
    Mitsuba {
        variant: String,
        python: String,
        script: String,
    },
    /// A shell command template with `{scene} {out} {spp} {seed}`.
    Template(String),
}

/// Parse `--renderer`: `snell`, `mitsuba[:VARIANT]` (default `scalar_rgb`) or a template
/// (anything containing `{scene}` and `{out}`).
pub fn parse_renderer(s: &str, python: &str, script: &str) -> Result<Renderer, String> {
    if s == "snell" {
        return Ok(Renderer::Snell { mutant: None });
    }
    if let Some(rest) = s.strip_prefix("mitsuba") {
        let variant = match rest.strip_prefix(':') {
            Some(v) if !v.is_empty() => v,
            None if rest.is_empty() => "scalar_rgb",
            _ => {
                return Err(format!(
                    "renderer {s:?}: expected mitsuba or mitsuba:VARIANT"
                ));
            }
        };
        return Ok(Renderer::Mitsuba {
            variant: variant.to_string(),
            python: python.to_string(),
            script: script.to_string(),
        });
    }
    if s.contains("{scene}") && s.contains("{out}") {
        return Ok(Renderer::Template(s.to_string()));
    }
    Err(format!(
        "renderer {s:?}: expected snell, mitsuba[:VARIANT] or a command template containing \
         {{scene}} and {{out}} (and optionally {{spp}} {{seed}})"
    ))
}

impl Renderer {
    /// The renderer as a report names it: `snell`, `mitsuba:VARIANT` or the template (an
    /// injected mutant is the report's `provenance.mutant`, not part of the name).
    pub fn name(&self) -> String {
        match self {
            Renderer::Snell { .. } => "snell".into(),
            Renderer::Mitsuba { variant, .. } => format!("mitsuba:{variant}"),
            Renderer::Template(t) => t.clone(),
        }
    }
}

/// A single-quoted shell word.
fn quote(s: &str) -> String {
    format!("'{}'", s.replace('\'', r"'\''"))
}

/// The command line for one scene.
pub(crate) fn expand(template: &str, scene: &Path, out: &Path, spp: u32, seed: u64) -> String {
    template
        .replace("{scene}", &quote(&scene.to_string_lossy()))
        .replace("{out}", &quote(&out.to_string_lossy()))
        .replace("{spp}", &spp.to_string())
        .replace("{seed}", &seed.to_string())
}

fn render_one(
    r: &Renderer,
    format: Format,
    scene: &Path,
    out: &Path,
    spp: u32,
    seed: u64,
) -> Result<(), Error> {
    let template = match r {
        Renderer::Snell { .. } => {
            if format != Format::Snell {
                return Err(Error::Input(
                    "renderer snell renders --format snell exports only".into(),
                ));
            }
            let sc = load_with_overrides(scene, None, None, None).map_err(Error::Input)?;
            let film = render(&sc, &|| {});
            return write_film(out, &film, false, 0.0)
                .map_err(|e| Error::Input(format!("{}: cannot write: {e}", out.display())));
        }
        Renderer::Mitsuba {
            variant,
            python,
            script,
        } => {
            if format != Format::Mitsuba {
                return Err(Error::Input(
                    "renderer mitsuba renders --format mitsuba exports only".into(),
                ));
            }
            format!(
                "{} {} --variant {} {{scene}} {{out}} {{spp}} {{seed}}",
                quote(python),
                quote(script),
                quote(variant)
            )
        }
        Renderer::Template(t) => t.clone(),
    };
    let line = expand(&template, scene, out, spp, seed);
    let st = Command::new("sh")
        .arg("-c")
        .arg(&line)
        .status()
        .map_err(|e| Error::Input(format!("cannot run `{line}`: {e}")))?;
    if !st.success() {
        return Err(Error::Input(format!("renderer failed ({st}): `{line}`")));
    }
    if !out.is_file() {
        return Err(Error::Input(format!(
            "renderer wrote no {}: `{line}`",
            out.display()
        )));
    }
    Ok(())
}

/// Render every replicate of the export in `dir` (of `shard`'s cases only, if given) into
/// `renders`.
pub fn render_all(
    dir: &Path,
    renders: &Path,
    r: &Renderer,
    shard: Option<Shard>,
    quiet: bool,
) -> Result<(), Error> {
    let m = Manifest::read(dir).map_err(Error::Input)?;
    let cases = match shard {
        Some(s) => s.slice(m.cases.iter().collect()),
        None => m.cases.iter().collect(),
    };
    let total: usize = cases.iter().map(|c| c.replicates.len()).sum();
    let pb = progress_bar(total as u64, quiet, "conformance render");
    let lines = !quiet && !std::io::stderr().is_terminal();
    let (start, mut last) = (Instant::now(), Instant::now());
    let _selected = match r {
        Renderer::Snell { mutant } => Some(mutant::scoped(*mutant)),
        _ => None,
    };
    let mut result = Ok(());
    let mut done = 0usize;
    'all: for c in cases {
        for rep in &c.replicates {
            let out = renders.join(&rep.render);
            if let Some(parent) = out.parent()
                && let Err(e) = std::fs::create_dir_all(parent)
            {
                result = Err(Error::Input(format!("{}: {e}", parent.display())));
                break 'all;
            }
            pb.set_message(c.id.clone());
            if let Err(e) = render_one(
                r,
                m.format,
                &dir.join(&rep.scene),
                &out,
                rep.spp(c),
                rep.seed,
            ) {
                result = Err(e);
                break 'all;
            }
            done += 1;
            pb.inc(1);
            if lines && last.elapsed() >= Duration::from_secs(5) {
                last = Instant::now();
                eprintln!(
                    "conformance render: {done}/{total} ({}, {:.0} s)",
                    c.id,
                    start.elapsed().as_secs_f64()
                );
            }
        }
    }
    pb.finish_and_clear();
    result
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn renderers_parse_and_templates_quote_their_paths() {
        assert_eq!(
            parse_renderer("snell", "p", "s"),
            Ok(Renderer::Snell { mutant: None })
        );
        let Ok(Renderer::Mitsuba { variant, .. }) = parse_renderer("mitsuba", "p", "s") else {
            panic!()
        };
        assert_eq!(variant, "scalar_rgb");
        for name in ["snell", "mitsuba:llvm_ad_rgb", "r {scene} {out}"] {
            assert_eq!(parse_renderer(name, "p", "s").unwrap().name(), name);
        }
        assert_eq!(
            parse_renderer("mitsuba", "p", "s").unwrap().name(),
            "mitsuba:scalar_rgb"
        );
        assert!(parse_renderer("mitsuba:", "p", "s").is_err());
        assert!(parse_renderer("myrenderer", "p", "s").is_err());
        let line = expand(
            "r {scene} -o {out} -s {spp} --seed {seed}",
            Path::new("a b/it's.json"),
            Path::new("o.exr"),
            16,
            7,
        );
        assert_eq!(line, r"r 'a b/it'\''s.json' -o 'o.exr' -s 16 --seed 7");
    }
}
