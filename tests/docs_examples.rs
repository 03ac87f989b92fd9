//! The documents cannot rot: every ```json example of docs/scene-format.md loads through the
//! real loader and builds, the examples between them show every kind of object, material,
//! light and choice, and docs/cli.md names every flag that `--help` shows for each command.

mod common;

use common::json_blocks;
use snell_core::scene::parse_and_build;
use std::collections::BTreeSet;
use std::path::Path;
use std::process::Command;

fn read_doc(name: &str) -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("docs")
        .join(name);
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Every `"key": "string"` pair anywhere in a JSON value, as `key=value`.
fn string_fields(v: &serde_json::Value, out: &mut BTreeSet<String>) {
    match v {
        serde_json::Value::Object(m) => {
            for (k, x) in m {
                if let serde_json::Value::String(s) = x {
                    out.insert(format!("{k}={s}"));
                }
                string_fields(x, out);
            }
        }
        serde_json::Value::Array(a) => a.iter().for_each(|x| string_fields(x, out)),
        _ => {}
    }
}

#[test]
fn every_scene_format_example_loads_validates_and_builds() {
    let doc = read_doc("scene-format.md");
    let blocks = json_blocks(&doc);
    assert!(blocks.len() >= 10, "only {} examples found", blocks.len());
    // OBJ paths in the examples are relative to a scene in fixtures/scenes/.
    let base = Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures/scenes");
    for (line, text) in &blocks {
        // Loading checks by building (scene::build), with the OBJ paths resolved from `base`.
        parse_and_build(text, &base)
            .unwrap_or_else(|e| panic!("docs/scene-format.md:{line}: example does not load: {e}"));
    }
}

#[test]
fn scene_format_examples_show_every_kind_and_choice() {
    let doc = read_doc("scene-format.md");
    let mut seen = BTreeSet::new();
    let mut keys = String::new();
    for (_, text) in json_blocks(&doc) {
        string_fields(&serde_json::from_str(&text).unwrap(), &mut seen);
        keys.push_str(&text);
    }
    let wanted = [
        // objects
        "type=sphere",
        "type=box",
        "type=plane",
        "type=parallelogram",
        "type=mesh",
        "type=moving_sphere",
        "type=instance",
        "type=csg",
        "op=union",
        "op=intersection",
        "op=difference",
        // materials and their choices
        "type=diffuse",
        "type=mirror",
        "type=glossy",
        "type=dielectric",
        "fresnel=schlick",
        "fresnel=exact",
        "split=stochastic",
        // lights
        "type=point",
        "shadow=grid",
        // camera and render
        "projection=perspective",
        "projection=orthographic",
        "shape=disk",
        "sampler=random",
        "sampler=jittered",
    ];
    let missing: Vec<&str> = wanted
        .iter()
        .copied()
        .filter(|w| !seen.contains(*w))
        .collect();
    assert!(missing.is_empty(), "no example shows {missing:?}");
    for key in [
        "\"scale\"",
        "\"rotate\"",
        "\"translate\"",
        "\"matrix\"",
        "\"shutter\"",
        "\"lens\"",
        "\"two_sided\"",
        "\"positions\"",
        "\"obj\"",
        "\"attenuation\"",
        "\"background\"",
    ] {
        assert!(keys.contains(key), "no example uses {key}");
    }
}

/// The `--flag` names in the Options section of a `--help` text, and its subcommand names.
fn parse_help(help: &str) -> (Vec<String>, Vec<String>) {
    let (mut flags, mut commands) = (Vec::new(), Vec::new());
    let mut section = "";
    for line in help.lines() {
        if !line.starts_with(' ') && line.ends_with(':') {
            section = line;
            continue;
        }
        let t = line.trim_start();
        match section {
            "Options:" => {
                let t = t.strip_prefix("-h, ").unwrap_or(t);
                let t = t.split_once(", ").map_or(
                    t,
                    |(short, long)| {
                        if short.len() == 2 { long } else { t }
                    },
                );
                if let Some(rest) = t.strip_prefix("--") {
                    let name: String = rest
                        .chars()
                        .take_while(|c| c.is_ascii_alphanumeric() || *c == '-')
                        .collect();
                    flags.push(format!("--{name}"));
                }
            }
            "Commands:" => {
                if let Some(name) = t.split_whitespace().next()
                    && name != "help"
                    && line.starts_with("  ")
                    && !line.starts_with("      ")
                {
                    commands.push(name.to_owned());
                }
            }
            _ => {}
        }
    }
    (flags, commands)
}

fn help_of(words: &[String]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_snell"))
        .args(words)
        .arg("--help")
        .output()
        .unwrap();
    assert!(out.status.success(), "snell {words:?} --help failed");
    String::from_utf8(out.stdout).unwrap()
}

/// The part of cli.md under the heading that names `snell WORDS` (up to the next heading of the
/// same or a higher level).
fn section<'a>(doc: &'a str, words: &[String]) -> Option<&'a str> {
    let title = format!("`snell {}", words.join(" "));
    let mut start = None;
    let mut level = 0;
    let mut offset = 0;
    for line in doc.split_inclusive('\n') {
        let hashes = line.chars().take_while(|c| *c == '#').count();
        if hashes > 0 {
            if let Some(s) = start {
                if hashes <= level {
                    return Some(&doc[s..offset]);
                }
            } else if line.contains(&format!("{title}`")) || line.contains(&format!("{title} ")) {
                start = Some(offset);
                level = hashes;
            }
        }
        offset += line.len();
    }
    start.map(|s| &doc[s..])
}

#[test]
fn cli_md_documents_every_command_and_every_flag_of_its_help() {
    let doc = read_doc("cli.md");
    let mut missing = Vec::new();
    let mut todo: Vec<Vec<String>> = vec![vec![]];
    let mut commands = 0;
    while let Some(words) = todo.pop() {
        let (flags, subcommands) = parse_help(&help_of(&words));
        for s in subcommands {
            let mut w = words.clone();
            w.push(s);
            todo.push(w);
        }
        if words.is_empty() {
            continue;
        }
        commands += 1;
        if section(&doc, &words).is_none() {
            missing.push(format!("a section for `snell {}`", words.join(" ")));
            continue;
        }
        // A flag is documented in the command's own section or, for flags a parent declares
        // for all its subcommands (clap's `global`), in a parent's section.
        let sections: Vec<&str> = (1..=words.len())
            .filter_map(|k| section(&doc, &words[..k]))
            .collect();
        for f in flags {
            let documented = sections.iter().any(|text| {
                text.match_indices(&f).any(|(i, _)| {
                    let next = text[i + f.len()..].chars().next();
                    !next.is_some_and(|c| c.is_ascii_alphanumeric() || c == '-')
                })
            });
            if !documented && f != "--help" {
                missing.push(format!("{f} of `snell {}`", words.join(" ")));
            }
        }
    }
    assert!(commands >= 10, "only {commands} commands found in --help");
    assert!(missing.is_empty(), "docs/cli.md lacks {missing:?}");
}

#[test]
fn help_parser_finds_flags_and_commands() {
    let help = "Usage: x\n\nCommands:\n  render  Render\n  help    Print\n\nOptions:\n  -o, --output <OUTPUT>  Out\n      --spp <SPP>  N\n  -q, --quiet\n  -h, --help  Print help\n";
    let (flags, commands) = parse_help(help);
    assert_eq!(flags, ["--output", "--spp", "--quiet", "--help"]);
    assert_eq!(commands, ["render"]);
}
