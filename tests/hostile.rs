//! The hostile-input corpus (`tests/hostile/`, issue 15): every `*.case` file under it is one
//! command line of `snell`, run under a 1 GiB address-space cap (RLIMIT_AS) and a time limit,
//! so that an abort, an allocation blow-up or a hang fails this test instead of the machine.
//! Its exit status, its stderr, and the files it left behind are an insta snapshot
//! (`tests/snapshots/hostile__<dir>__<name>.snap`).
//!
//! A case file holds one argument per line; blank lines and `#` comments are skipped.
//! Placeholders: `{dir}` the case's directory, `{tmp}` a fresh scratch directory,
//! `{fixtures}` the repository's fixtures/. Directives (lines starting with `@`):
//! - `@copy SRC DST`: copy a file before the run (DST's directories are created);
//! - `@fsize BYTES`: cap the size of any file the command writes (RLIMIT_FSIZE, SIGXFSZ
//!   ignored), so a write past it fails with EFBIG: a full disk any machine can make without
//!   privileges;
//! - `@close-stdout`: the reader of stdout is gone before the command starts
//!   (`snell … | head -c0`);
//! - `@stdout`: the snapshot holds stdout too, each decimal number (timings) shown as `N`.
//!
//! Add a case: write the file, run `cargo insta test --test hostile` (or
//! `INSTA_UPDATE=always cargo test --test hostile`) and review the new snapshot.

use std::os::unix::process::{CommandExt, ExitStatusExt};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Address space of each run: a valid input the machine cannot hold must be refused with a
/// message, not abort; 1 GiB leaves room for the binary, its threads and a 2^24-pixel film.
const MEMORY_CAP: u64 = 1 << 30;
/// Wall time of each run: every case refuses (or finishes) in well under a second alone; the
/// margin is for a 2-core machine shared with other builds.
const TIME_LIMIT: Duration = Duration::from_secs(30);

struct Case {
    args: Vec<String>,
    copies: Vec<(String, String)>,
    fsize: Option<u64>,
    close_stdout: bool,
    stdout: bool,
}

fn parse(text: &str, subst: &dyn Fn(&str) -> String) -> Case {
    let mut c = Case {
        args: Vec::new(),
        copies: Vec::new(),
        fsize: None,
        close_stdout: false,
        stdout: false,
    };
    for line in text.lines() {
        let line = line.trim_end();
        if line.trim().is_empty() || line.starts_with('#') {
            continue;
        }
        let words: Vec<&str> = line.split_whitespace().collect();
        match words[0] {
            "@copy" => c.copies.push((subst(words[1]), subst(words[2]))),
            "@fsize" => c.fsize = Some(words[1].parse().expect("@fsize BYTES")),
            "@close-stdout" => c.close_stdout = true,
            "@stdout" => c.stdout = true,
            d if d.starts_with('@') => panic!("unknown directive {d}"),
            _ => c.args.push(subst(line)),
        }
    }
    c
}

fn cases(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            cases(&p, out);
        } else if p.extension().is_some_and(|x| x == "case") {
            out.push(p);
        }
    }
}

/// Files left in `dir`, recursively, relative, sorted.
fn files(dir: &Path, root: &Path, out: &mut Vec<String>) {
    for e in std::fs::read_dir(dir).into_iter().flatten().flatten() {
        let p = e.path();
        if p.is_dir() {
            files(&p, root, out);
        } else {
            out.push(p.strip_prefix(root).unwrap().display().to_string());
        }
    }
    out.sort();
}

fn run(case_path: &Path, root: &Path, scratch: &Path) -> String {
    let dir = case_path.parent().unwrap().to_path_buf();
    let fixtures = root.join("fixtures");
    let subst = |s: &str| {
        s.replace("{dir}", dir.to_str().unwrap())
            .replace("{tmp}", scratch.to_str().unwrap())
            .replace("{fixtures}", fixtures.to_str().unwrap())
    };
    let case = parse(&std::fs::read_to_string(case_path).unwrap(), &subst);
    for (src, dst) in &case.copies {
        std::fs::create_dir_all(Path::new(dst).parent().unwrap()).unwrap();
        std::fs::copy(src, dst).unwrap_or_else(|e| panic!("@copy {src}: {e}"));
    }
    let before: Vec<String> = {
        let mut v = Vec::new();
        files(scratch, scratch, &mut v);
        v
    };
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_snell"));
    cmd.args(&case.args)
        .current_dir(root)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    let fsize = case.fsize;
    // SAFETY: between fork and exec only async-signal-safe calls (setrlimit, signal).
    unsafe {
        cmd.pre_exec(move || {
            let cap = libc::rlimit {
                rlim_cur: MEMORY_CAP,
                rlim_max: MEMORY_CAP,
            };
            if libc::setrlimit(libc::RLIMIT_AS, &cap) != 0 {
                return Err(std::io::Error::last_os_error());
            }
            if let Some(n) = fsize {
                let lim = libc::rlimit {
                    rlim_cur: n,
                    rlim_max: n,
                };
                libc::signal(libc::SIGXFSZ, libc::SIG_IGN);
                if libc::setrlimit(libc::RLIMIT_FSIZE, &lim) != 0 {
                    return Err(std::io::Error::last_os_error());
                }
            }
            Ok(())
        });
    }
    let mut child = cmd.spawn().expect("spawn snell");
    let stdout = child.stdout.take().unwrap();
    let out_reader = (!case.close_stdout)
        .then(|| std::thread::spawn(move || std::io::read_to_string(stdout).unwrap_or_default()));
    let stderr = child.stderr.take().unwrap();
    let err_reader =
        std::thread::spawn(move || std::io::read_to_string(stderr).unwrap_or_default());
    let start = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        if start.elapsed() > TIME_LIMIT {
            let _ = child.kill();
            let _ = child.wait();
            panic!(
                "{}: still running after {TIME_LIMIT:?}",
                case_path.display()
            );
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    let stderr = err_reader.join().unwrap();
    let stdout = out_reader.map(|r| r.join().unwrap()).unwrap_or_default();
    let code = match (status.code(), status.signal()) {
        (Some(c), _) => format!("exit {c}"),
        (None, Some(libc::SIGPIPE)) => "killed by SIGPIPE (quietly, as Unix tools end)".into(),
        (None, Some(s)) => panic!("{}: killed by signal {s}\n{stderr}", case_path.display()),
        (None, None) => unreachable!(),
    };
    assert!(
        !stderr.contains("panicked") && !stderr.contains("memory allocation of"),
        "{}: {stderr}",
        case_path.display()
    );
    let mut after = Vec::new();
    files(scratch, scratch, &mut after);
    let new: Vec<&String> = after.iter().filter(|f| !before.contains(f)).collect();
    let scrub = |s: &str| {
        s.replace(scratch.to_str().unwrap(), "{tmp}")
            .replace(dir.to_str().unwrap(), "{dir}")
            .replace(fixtures.to_str().unwrap(), "{fixtures}")
    };
    let mut text = format!(
        "{code}\nnew files: {new:?}\nstderr:\n{}",
        scrub(&stderr).trim_end()
    );
    if case.stdout {
        let numbers = decimals_as_n(&scrub(&stdout));
        text += &format!("\nstdout:\n{}", numbers.trim_end());
    }
    text
}

/// Every decimal number (`12.34`) as `N`: timings vary from run to run.
fn decimals_as_n(s: &str) -> String {
    let c: Vec<char> = s.chars().collect();
    let mut out = String::with_capacity(s.len());
    let mut i = 0;
    while i < c.len() {
        let start = i;
        while i < c.len() && c[i].is_ascii_digit() {
            i += 1;
        }
        if i > start && i + 1 < c.len() && c[i] == '.' && c[i + 1].is_ascii_digit() {
            i += 1;
            while i < c.len() && c[i].is_ascii_digit() {
                i += 1;
            }
            out.push('N');
        } else if i > start {
            out.extend(&c[start..i]);
        } else {
            out.push(c[i]);
            i += 1;
        }
    }
    out
}

#[test]
fn hostile_corpus_every_input_succeeds_or_is_refused_within_memory_and_time() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let corpus = root.join("tests/hostile");
    let mut list = Vec::new();
    cases(&corpus, &mut list);
    list.sort();
    assert!(list.len() >= 30, "corpus has {} cases", list.len());
    let scratch_root = std::env::temp_dir().join(format!("snell-hostile-{}", std::process::id()));
    let mut failures = Vec::new();
    for (k, path) in list.iter().enumerate() {
        let scratch = scratch_root.join(k.to_string());
        std::fs::create_dir_all(&scratch).unwrap();
        let rel = path.strip_prefix(&corpus).unwrap().with_extension("");
        let name = rel.display().to_string().replace('/', "__");
        let out = run(path, &root, &scratch);
        let r = std::panic::catch_unwind(|| {
            insta::with_settings!({snapshot_path => "snapshots", prepend_module_to_snapshot => true, omit_expression => true}, {
                insta::assert_snapshot!(name.clone(), out);
            });
        });
        if r.is_err() {
            failures.push(name);
        }
    }
    let _ = std::fs::remove_dir_all(&scratch_root);
    assert!(failures.is_empty(), "snapshots differ: {failures:?}");
}
