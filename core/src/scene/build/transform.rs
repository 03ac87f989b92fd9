//! Instance transforms: composing the steps of a `transform` list into one 4×4 matrix.
//!
//! Matrices are row-major and act on column vectors: a point `p` maps to `M p`. Steps apply
//! first to last, so `compose([S1, ..., Sn]) = Sn ⋯ S1`.

use crate::scene::format::{Scale, TransformStep};

/// A 4×4 matrix, row-major (`m[row][col]`), acting on column vectors.
pub(crate) type Mat4 = [[f64; 4]; 4];

/// The identity matrix.
pub(crate) const IDENTITY: Mat4 = [
    [1.0, 0.0, 0.0, 0.0],
    [0.0, 1.0, 0.0, 0.0],
    [0.0, 0.0, 1.0, 0.0],
    [0.0, 0.0, 0.0, 1.0],
];

/// The composite of `steps`, applied first to last: `M = S_n ⋯ S_1`.
///
/// `rotate` turns by the right-hand rule about its axis (normalised here; positive degrees turn
/// x toward y about +z), with Rodrigues' formula; multiples of 90° are exact. A zero rotation
/// axis gives non-finite entries — `validate` rejects such steps before anything composes them.
pub(crate) fn compose(steps: &[TransformStep]) -> Mat4 {
    steps
        .iter()
        .fold(IDENTITY, |m, step| mul(&step_matrix(step), &m))
}

/// The matrix of one step.
pub(crate) fn step_matrix(step: &TransformStep) -> Mat4 {
    match step {
        TransformStep::Scale(Scale::Uniform(s)) => diagonal([*s; 3]),
        TransformStep::Scale(Scale::PerAxis(s)) => diagonal(*s),
        TransformStep::Translate(t) => {
            let mut m = IDENTITY;
            for (row, t) in m.iter_mut().zip(t) {
                row[3] = *t;
            }
            m
        }
        TransformStep::Rotate(r) => rotation(r.axis, r.degrees),
        TransformStep::Matrix(m) => *m,
    }
}

/// Rotation by `degrees` about `axis` (right-hand rule), by Rodrigues' formula.
pub(crate) fn rotation(axis: [f64; 3], degrees: f64) -> Mat4 {
    // Scale before normalising so huge or tiny axes neither overflow nor underflow.
    let big = axis.iter().fold(0.0_f64, |a, x| a.max(x.abs()));
    let a = axis.map(|x| x / big);
    let len = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
    let [x, y, z] = a.map(|v| v / len);
    let (s, c) = sin_cos_degrees(degrees);
    let t = 1.0 - c;
    [
        [c + x * x * t, x * y * t - z * s, x * z * t + y * s, 0.0],
        [y * x * t + z * s, c + y * y * t, y * z * t - x * s, 0.0],
        [z * x * t - y * s, z * y * t + x * s, c + z * z * t, 0.0],
        [0.0, 0.0, 0.0, 1.0],
    ]
}

/// `(sin, cos)` of an angle in degrees, exact at multiples of 90°.
fn sin_cos_degrees(degrees: f64) -> (f64, f64) {
    let r = degrees.rem_euclid(360.0);
    let exact = [
        (0.0, (0.0, 1.0)),
        (90.0, (1.0, 0.0)),
        (180.0, (0.0, -1.0)),
        (270.0, (-1.0, 0.0)),
    ];
    match exact.iter().find(|(at, _)| *at == r) {
        Some((_, sc)) => *sc,
        None => r.to_radians().sin_cos(),
    }
}

fn diagonal(d: [f64; 3]) -> Mat4 {
    let mut m = IDENTITY;
    for (i, d) in d.into_iter().enumerate() {
        m[i][i] = d;
    }
    m
}

/// The matrix product `a b` (apply `b`, then `a`).
pub(crate) fn mul(a: &Mat4, b: &Mat4) -> Mat4 {
    let mut m = [[0.0; 4]; 4];
    for (i, row) in m.iter_mut().enumerate() {
        for (j, out) in row.iter_mut().enumerate() {
            *out = (0..4).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    m
}

/// Applies `m` to the point `p` (w = 1), ignoring the bottom row (affine matrices only).
#[cfg(test)]
pub(crate) fn apply_point(m: &Mat4, p: [f64; 3]) -> [f64; 3] {
    std::array::from_fn(|i| m[i][0] * p[0] + m[i][1] * p[1] + m[i][2] * p[2] + m[i][3])
}

/// How far the linear (upper-left 3×3) part of `m` is from singular, scale-free:
/// `|det| / (|c0| |c1| |c2|)` over its columns `c_k`, in `[0, 1]` (Hadamard's inequality).
/// It is 1 for any rotation or axis-aligned scale, and 0 when a column is zero or the columns are
/// linearly dependent. Non-finite entries give NaN.
pub(crate) fn hadamard_ratio(m: &Mat4) -> f64 {
    let mut cols = [[0.0; 3]; 3];
    for (k, col) in cols.iter_mut().enumerate() {
        let c = [m[0][k], m[1][k], m[2][k]];
        if c.iter().any(|x| !x.is_finite()) {
            return f64::NAN;
        }
        let big = c.iter().fold(0.0_f64, |a, x| a.max(x.abs()));
        if big == 0.0 {
            return 0.0;
        }
        let c = c.map(|x| x / big);
        let len = (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt();
        *col = c.map(|x| x / len);
    }
    let [a, b, c] = cols;
    let cross = [
        b[1] * c[2] - b[2] * c[1],
        b[2] * c[0] - b[0] * c[2],
        b[0] * c[1] - b[1] * c[0],
    ];
    (a[0] * cross[0] + a[1] * cross[1] + a[2] * cross[2]).abs()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::format::Rotation;

    fn rot(axis: [f64; 3], degrees: f64) -> TransformStep {
        TransformStep::Rotate(Rotation { axis, degrees })
    }

    fn close(a: [f64; 3], b: [f64; 3]) -> bool {
        a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-12)
    }

    #[test]
    fn empty_is_identity() {
        assert_eq!(compose(&[]), IDENTITY);
    }

    #[test]
    fn right_hand_rule_about_z() {
        let m = compose(&[rot([0.0, 0.0, 1.0], 90.0)]);
        assert_eq!(apply_point(&m, [1.0, 0.0, 0.0]), [0.0, 1.0, 0.0]);
        assert_eq!(apply_point(&m, [0.0, 1.0, 0.0]), [-1.0, 0.0, 0.0]);
        let m = compose(&[rot([0.0, 0.0, 1.0], -90.0)]);
        assert_eq!(apply_point(&m, [1.0, 0.0, 0.0]), [0.0, -1.0, 0.0]);
    }

    #[test]
    fn right_hand_rule_about_x_and_y() {
        // +x turns y toward z; +y turns z toward x.
        let m = compose(&[rot([1.0, 0.0, 0.0], 90.0)]);
        assert_eq!(apply_point(&m, [0.0, 1.0, 0.0]), [0.0, 0.0, 1.0]);
        let m = compose(&[rot([0.0, 5.0, 0.0], 90.0)]);
        assert_eq!(apply_point(&m, [0.0, 0.0, 1.0]), [1.0, 0.0, 0.0]);
    }

    #[test]
    fn rodrigues_about_diagonal_cycles_axes() {
        let m = compose(&[rot([1.0, 1.0, 1.0], 120.0)]);
        assert!(close(apply_point(&m, [1.0, 0.0, 0.0]), [0.0, 1.0, 0.0]));
        assert!(close(apply_point(&m, [0.0, 1.0, 0.0]), [0.0, 0.0, 1.0]));
        let m45 = compose(&[rot([0.0, 0.0, 1.0], 45.0)]);
        let h = 0.5_f64.sqrt();
        assert!(close(apply_point(&m45, [1.0, 0.0, 0.0]), [h, h, 0.0]));
    }

    #[test]
    fn steps_apply_first_to_last() {
        let steps = [
            TransformStep::Scale(Scale::PerAxis([2.0, 1.0, 1.0])),
            rot([0.0, 0.0, 1.0], 90.0),
            TransformStep::Translate([1.0, 0.0, 0.0]),
        ];
        // (1,0,0) → scale (2,0,0) → rotate (0,2,0) → translate (1,2,0).
        assert_eq!(
            apply_point(&compose(&steps), [1.0, 0.0, 0.0]),
            [1.0, 2.0, 0.0]
        );
        let m = compose(&[
            TransformStep::Translate([1.0, 0.0, 0.0]),
            TransformStep::Scale(Scale::Uniform(3.0)),
        ]);
        assert_eq!(apply_point(&m, [0.0, 0.0, 0.0]), [3.0, 0.0, 0.0]);
    }

    #[test]
    fn matrix_step_is_row_major() {
        let mut t = IDENTITY;
        t[0][3] = 5.0;
        let m = compose(&[TransformStep::Matrix(t)]);
        assert_eq!(apply_point(&m, [0.0, 0.0, 0.0]), [5.0, 0.0, 0.0]);
    }

    #[test]
    fn hadamard_ratio_is_scale_free() {
        assert_eq!(hadamard_ratio(&IDENTITY), 1.0);
        let squash = compose(&[TransformStep::Scale(Scale::PerAxis([1e-3, 1e3, 1.0]))]);
        assert!((hadamard_ratio(&squash) - 1.0).abs() < 1e-12);
        let r = compose(&[rot([1.0, 2.0, 3.0], 33.0)]);
        assert!((hadamard_ratio(&r) - 1.0).abs() < 1e-12);
        let mut flat = IDENTITY;
        flat[0][2] = 1.0;
        flat[2][2] = 0.0; // column 2 equals column 0
        assert_eq!(hadamard_ratio(&flat), 0.0);
        let tiny = compose(&[TransformStep::Scale(Scale::Uniform(1e-300))]);
        assert_eq!(hadamard_ratio(&tiny), 1.0);
        let mut nan = IDENTITY;
        nan[1][1] = f64::NAN;
        assert!(hadamard_ratio(&nan).is_nan());
    }
}
