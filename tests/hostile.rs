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

use std::os::fd::{FromRawFd, OwnedFd};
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
    // `@close-stdout`: the child's stdout is a pipe whose read end is closed before the child
    // starts, so its first write fails (SIGPIPE) on every run. Dropping the read end after the
    // spawn instead raced the child: a fast write into the pipe's buffer ended with exit 0.
    let stdout = if case.close_stdout {
        let mut fds = [0; 2];
        // SAFETY: `pipe` fills `fds` with two new descriptors, which are owned here and closed
        // once: the read end now, the write end by the `OwnedFd`.
        assert_eq!(unsafe { libc::pipe(fds.as_mut_ptr()) }, 0, "pipe");
        unsafe { libc::close(fds[0]) };
        Stdio::from(unsafe { OwnedFd::from_raw_fd(fds[1]) })
    } else {
        Stdio::piped()
    };
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_snell"));
    cmd.args(&case.args)
        .current_dir(root)
        .stdin(Stdio::null())
        .stdout(stdout)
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
    let out_reader = child.stdout.take().map(|stdout| {
        std::thread::spawn(move || std::io::read_to_string(stdout).unwrap_or_default())
    });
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

/// 65 536 identical spheres (issue 15: "did not finish in 20 s"), generated here rather than
/// committed (4 MB of JSON): loaded and built by `snell plan` under the corpus's memory cap and
/// time limit. (2^22 identical triangles exceed both: `identical_triangles_2_22` below.)
#[test]
fn identical_spheres_65536_are_planned_within_memory_and_time() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let base = std::env::temp_dir().join(format!("snell-hostile-gen-{}", std::process::id()));
    let (dir, scratch) = (base.join("case"), base.join("scratch"));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::create_dir_all(&scratch).unwrap();
    let sphere = r#"{"type":"sphere","center":[0,0,0],"radius":1,"material":"m"}"#;
    let objects = vec![sphere; 1 << 16].join(",");
    let scene = format!(
        r#"{{"render":{{"width":32,"height":32,"spp":1,"sampler":"random"}},
        "camera":{{"eye":[0,0,5],"look_at":[0,0,0]}},
        "materials":{{"m":{{"type":"diffuse","albedo":[0.5,0.5,0.5]}}}},"objects":[{objects}]}}"#
    );
    std::fs::write(dir.join("spheres.json"), scene).unwrap();
    let case = dir.join("identical_spheres_65536.case");
    std::fs::write(&case, "plan\n{dir}/spheres.json\n@stdout\n").unwrap();
    let out = run(&case, &root, &scratch);
    let _ = std::fs::remove_dir_all(&base);
    insta::assert_snapshot!(out);
}

/// 2^22 copies of one triangle in an OBJ (32 MiB): `snell plan` took 82 s and peaked at 1.46 GB
/// RSS on the 2-core machine (under load), past the corpus's 1 GiB cap and 30 s limit, so it is
/// not in the corpus; under the cap it still aborts (a 576 MiB infallible `Vec<Prim>` growth in
/// `accel::Accel::with_parts`), an open defect of issue 15. Run by hand (no cap):
/// `cargo test --release --test hostile identical_triangles_2_22 -- --ignored`.
#[test]
#[ignore = "minutes and about 1.5 GB; see the doc comment"]
fn identical_triangles_2_22() {
    let dir = std::env::temp_dir().join(format!("snell-hostile-tri-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut obj = String::from("v -1 -1 0\nv 1 -1 0\nv 0 1 0\n");
    obj.push_str(&"f 1 2 3\n".repeat(1 << 22));
    std::fs::write(dir.join("tri.obj"), obj).unwrap();
    let scene = r#"{"camera":{"eye":[0,0,5],"look_at":[0,0,0]},
        "materials":{"m":{"type":"diffuse","albedo":[0.5,0.5,0.5]}},
        "objects":[{"type":"mesh","obj":"tri.obj","material":"m"}]}"#;
    std::fs::write(dir.join("tri.json"), scene).unwrap();
    let start = Instant::now();
    let out = Command::new(env!("CARGO_BIN_EXE_snell"))
        .arg("plan")
        .arg(dir.join("tri.json"))
        .output()
        .unwrap();
    let seconds = start.elapsed().as_secs_f64();
    let _ = std::fs::remove_dir_all(&dir);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(stdout.contains("4194304"), "{stdout}");
    eprintln!("2^22 identical triangles: plan in {seconds:.1} s");
}
