//! Bounded fuzz campaigns of the file parsers (issue 15): random mutations (byte flips,
//! overwrites with hostile values, truncation, insertion) of a valid EXR, PNG, `.npy` and OBJ
//! go through the reader the command line uses (`DiffImage::load` for `snell diff`, the `.npy`
//! reader of `snell intersect`, the OBJ loader of scenes and `intersect`). Each must return
//! `Ok` or `Err`: never panic. (Scene JSON is fuzzed by tests/hostile_scenes.rs.)
//!
//! 64 cases per parser by default, a few seconds in all; a campaign by hand:
//! `PROPTEST_CASES=20000 cargo test --release --test fuzz_parsers`.

use proptest::prelude::*;
use snell_check::diff::DiffImage;
use snell_core::output::npy;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};

fn config() -> ProptestConfig {
    let cases = std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(64);
    ProptestConfig {
        cases,
        failure_persistence: None,
        ..ProptestConfig::with_cases(cases)
    }
}

/// One edit of a byte string.
#[derive(Debug, Clone)]
enum Edit {
    Flip(usize, u8),
    /// Overwrite 4 bytes with a hostile little-endian value.
    Word(usize, u32),
    Truncate(usize),
    Insert(usize, Vec<u8>),
}

fn edit() -> impl Strategy<Value = Edit> {
    let hostile = prop_oneof![
        Just(0u32),
        Just(u32::MAX),
        Just(0x7fff_ffff),
        Just(0x8000_0000),
        Just(200_000),
        any::<u32>()
    ];
    prop_oneof![
        (any::<usize>(), 1u8..=255).prop_map(|(i, b)| Edit::Flip(i, b)),
        (any::<usize>(), hostile).prop_map(|(i, v)| Edit::Word(i, v)),
        any::<usize>().prop_map(Edit::Truncate),
        (any::<usize>(), prop::collection::vec(any::<u8>(), 1..16))
            .prop_map(|(i, v)| Edit::Insert(i, v)),
    ]
}

/// Apply edits; positions are taken modulo the length, biased to the first 512 bytes
/// (the headers) half of the time.
fn mutate(base: &[u8], edits: &[Edit]) -> Vec<u8> {
    let mut v = base.to_vec();
    for e in edits {
        if v.is_empty() {
            break;
        }
        let at = |i: usize, len: usize| {
            if i.is_multiple_of(2) {
                (i / 2) % len.min(512)
            } else {
                (i / 2) % len
            }
        };
        match e {
            Edit::Flip(i, b) => {
                let k = at(*i, v.len());
                v[k] ^= b;
            }
            Edit::Word(i, w) => {
                let k = at(*i, v.len());
                for (j, b) in w.to_le_bytes().iter().enumerate() {
                    if let Some(x) = v.get_mut(k + j) {
                        *x = *b;
                    }
                }
            }
            Edit::Truncate(i) => {
                let k = at(*i, v.len());
                v.truncate(k);
            }
            Edit::Insert(i, bytes) => {
                let k = at(*i, v.len());
                v.splice(k..k, bytes.iter().copied());
            }
        }
    }
    v
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("snell-fuzz-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

fn no_panic<T>(what: &str, f: impl FnOnce() -> T) -> Result<(), TestCaseError> {
    catch_unwind(AssertUnwindSafe(f))
        .map(|_| ())
        .map_err(|_| TestCaseError::fail(format!("{what}: panicked")))
}

fn load_image(bytes: &[u8], name: &str) -> Result<(), TestCaseError> {
    let path = scratch(name);
    std::fs::write(&path, bytes).unwrap();
    no_panic(name, || DiffImage::load(Path::new(&path)).map(|_| ()))
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn mutated_exr_is_read_or_refused_never_a_panic(edits in prop::collection::vec(edit(), 1..6)) {
        let base = std::fs::read(root().join("tests/hostile/exr/ok.exr")).unwrap();
        load_image(&mutate(&base, &edits), "m.exr")?;
    }

    #[test]
    fn mutated_png_is_read_or_refused_never_a_panic(edits in prop::collection::vec(edit(), 1..6)) {
        let base = std::fs::read(root().join("tests/hostile/png/ok4.png")).unwrap();
        load_image(&mutate(&base, &edits), "m.png")?;
    }

    #[test]
    fn mutated_npy_is_read_or_refused_never_a_panic(edits in prop::collection::vec(edit(), 1..6)) {
        let base = std::fs::read(root().join("tests/hostile/npy/one_ray.npy")).unwrap();
        let bytes = mutate(&base, &edits);
        no_panic("npy", || npy::read_f32_2d(&bytes, 8).map(|_| ()))?;
    }

    #[test]
    fn mutated_obj_is_read_or_refused_never_a_panic(edits in prop::collection::vec(edit(), 1..6)) {
        let base = b"# cube corner\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nvn 0 0 1\nvt 0 0\n\
f 1 2 3\nf 1/1/1 3/1/1 4/1/1\nf -1 -2 -3\nf 1 2 3 4\n";
        let path = scratch("m.obj");
        std::fs::write(&path, mutate(base, &edits)).unwrap();
        no_panic("obj", || snell_core::scene::mesh::load_obj(&path, "mesh").map(|_| ()))?;
    }
}
