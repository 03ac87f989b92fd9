//! Hostile scene and OBJ inputs, one file per case in `tests/hostile/scene/`: each is given to
//! `snell plan` (which loads and builds the scene as `render` does), and its exit status and
//! message are snapshots. Refusals are exit 2 with the file, line:column and JSON path.

use std::process::Command;

/// `snell plan tests/hostile/scene/NAME.json`: exit status, stderr and whether stdout has any.
fn plan(name: &str) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_snell"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(["plan", &format!("tests/hostile/scene/{name}.json")])
        .output()
        .expect("snell runs");
    let code = out.status.code().expect("exits, not killed by a signal");
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    (code, err, String::from_utf8_lossy(&out.stdout).into_owned())
}

/// Each case is refused with exit status 2; the message is the snapshot.
macro_rules! refused {
    ($($name:ident),* $(,)?) => {$(
        #[test]
        fn $name() {
            let (code, err, _) = plan(stringify!($name));
            assert_eq!(code, 2, "{err}");
            insta::assert_snapshot!(err);
        }
    )*};
}

refused!(
    mesh_obj_dev_zero,
    mesh_obj_missing,
    mesh_obj_bad_vertex,
    mesh_obj_face_out_of_range,
    mixed_instance_csg_nesting,
    nan_literal,
    transform_step_two_keys,
    inline_face_four_indices,
    top_level_array,
);

#[test]
fn mesh_obj_latin1_comment_is_accepted() {
    let (code, err, out) = plan("mesh_obj_latin1_comment");
    assert_eq!((code, err.as_str()), (0, ""));
    assert!(
        out.contains("triangles: 1") || out.contains("1 triangles"),
        "{out}"
    );
}
