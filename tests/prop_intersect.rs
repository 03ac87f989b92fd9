//! Property tests of every intersection routine against f64 answers: spheres and instanced
//! ellipsoids against `snell_oracle::instancing`; planes, boxes, triangles and parallelograms
//! against the textbook f64 formulas written here with the oracle's `V3`. The f64 answers use
//! the f32 inputs the tracer received, and configurations whose answer is ill-conditioned
//! (tangent, near an edge, nearly parallel) are skipped, so any disagreement is a bug.
//!
//! 256 cases per property by default; `PROPTEST_CASES=N` overrides.

use glam::{DVec3, Vec3A};
use proptest::prelude::*;
use snell_core::geometry::{AaBox, Parallelogram, Plane, Sphere, Triangle, WatertightRay};
use snell_core::math::{Interval, Ray};
use snell_oracle::instancing::Ellipsoid;
use snell_oracle::quadrature::V3;

fn config() -> ProptestConfig {
    let cases = std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(256);
    ProptestConfig::with_cases(cases)
}

fn v3() -> impl Strategy<Value = Vec3A> {
    (-5.0f32..5.0, -5.0f32..5.0, -5.0f32..5.0).prop_map(|(x, y, z)| Vec3A::new(x, y, z))
}

/// Non-zero directions of lengths 1e-2 … 1e2 (rays are never assumed unit length).
fn dir() -> impl Strategy<Value = Vec3A> {
    (v3(), -2.0f32..2.0)
        .prop_filter("non-zero", |(d, _)| d.length() > 0.1)
        .prop_map(|(d, e)| d.normalize() * 10f32.powf(e))
}

fn o64(v: Vec3A) -> V3 {
    V3::new(v.x as f64, v.y as f64, v.z as f64)
}

/// `t` agrees, or both miss. The tolerance is in distance along the ray: f32 hit points carry
/// an error of a few ulps of the coordinates involved (up to ~10 here), so `|Δt|·|d|` must be
/// within `1e-5 · max(1, |o|, |t d|)`.
fn agree_d(got: Option<f32>, want: Option<f64>, o: Vec3A, d: Vec3A) -> Result<(), TestCaseError> {
    match (got, want) {
        (None, None) => Ok(()),
        (Some(g), Some(w)) => {
            let len = d.length() as f64;
            let scale = 1f64.max(o.length() as f64).max(w.abs() * len);
            prop_assert!(
                (g as f64 - w).abs() * len <= 1e-5 * scale,
                "t {g} vs exact {w} (|d| = {len})"
            );
            Ok(())
        }
        _ => Err(TestCaseError::fail(format!(
            "hit/miss: got {got:?}, exact {want:?}"
        ))),
    }
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn sphere_matches_the_oracle_quadric(o in v3(), d in dir(), c in v3(), r in 0.1f64..3.0) {
        let s = Sphere::new(DVec3::new(c.x as f64, c.y as f64, c.z as f64), r);
        let q = Ellipsoid::ellipsoid([r; 3], None, o64(c).to_array()).unwrap();
        let (a, b) = (o64(o), o64(d));
        // Skip near-tangent rays and origins on the surface.
        let f = a - o64(c);
        let bh = b.normalized().unwrap();
        let miss_dist = (f - bh * f.dot(bh)).length();
        prop_assume!((miss_dist - r).abs() > 1e-4 * r);
        prop_assume!((f.length() - r).abs() > 1e-4 * r);
        let want = q.hit(a.to_array(), b.to_array(), 0.0, f64::INFINITY).map(|h| h.t);
        agree_d(s.intersect(&Ray::new(o, d), Interval::forward()), want, o, d)?;
    }

    #[test]
    fn plane_matches_f64(o in v3(), d in dir(), p in v3(), n in v3()) {
        prop_assume!(n.length() > 0.1);
        let nd = DVec3::new(n.x as f64, n.y as f64, n.z as f64);
        let pl = Plane::new(DVec3::new(p.x as f64, p.y as f64, p.z as f64), nd);
        let (a, b, pp) = (o64(o), o64(d), o64(p));
        let nn = V3::new(nd.x, nd.y, nd.z).normalized().unwrap();
        let cos = b.normalized().unwrap().dot(nn);
        prop_assume!(cos.abs() > 1e-3);
        let t = (pp - a).dot(nn) / b.dot(nn);
        prop_assume!((t * b.length()).abs() > 1e-4);
        agree_d(pl.intersect(&Ray::new(o, d), Interval::forward()), (t > 0.0).then_some(t), o, d)?;
    }

    #[test]
    fn box_matches_the_f64_slab_test(o in v3(), d in dir(), lo in v3(), ext in v3()) {
        let hi = lo + ext.abs() + Vec3A::splat(0.1);
        let bx = AaBox::new(lo.as_dvec3(), hi.as_dvec3());
        let (a, b) = (o64(o).to_array(), o64(d).to_array());
        let (l, h) = (o64(lo).to_array(), o64(hi).to_array());
        let (mut t0, mut t1) = (f64::NEG_INFINITY, f64::INFINITY);
        for k in 0..3 {
            if b[k] == 0.0 {
                prop_assume!(a[k] < l[k] - 1e-4 || a[k] > h[k] + 1e-4 || (a[k] > l[k] + 1e-4 && a[k] < h[k] - 1e-4));
                if a[k] < l[k] || a[k] > h[k] { t0 = f64::INFINITY; }
                continue;
            }
            let (u, v) = ((l[k] - a[k]) / b[k], (h[k] - a[k]) / b[k]);
            t0 = t0.max(u.min(v));
            t1 = t1.min(u.max(v));
        }
        let len = o64(d).length();
        // Skip rays through an edge or corner (entry and exit nearly equal) and origins on a face.
        prop_assume!(!t0.is_finite() || !t1.is_finite() || ((t1 - t0) * len).abs() > 1e-4);
        prop_assume!(!t0.is_finite() || (t0 * len).abs() > 1e-4);
        prop_assume!(!t1.is_finite() || (t1 * len).abs() > 1e-4);
        let want = if t0 <= t1 {
            if t0 > 0.0 { Some(t0) } else if t1 > 0.0 { Some(t1) } else { None }
        } else {
            None
        };
        agree_d(bx.intersect(&Ray::new(o, d), Interval::forward()), want, o, d)?;
    }

    #[test]
    fn triangle_matches_f64_moller_trumbore(o in v3(), d in dir(), p0 in v3(), p1 in v3(), p2 in v3()) {
        let (v0, v1, v2) = (o64(p0), o64(p1), o64(p2));
        let (e1, e2) = (v1 - v0, v2 - v0);
        let area2 = e1.cross(e2).length();
        prop_assume!(area2 > 0.05);
        let (a, b) = (o64(o), o64(d));
        let pv = b.cross(e2);
        let det = e1.dot(pv);
        prop_assume!(det.abs() > 1e-3 * b.length() * area2);
        let tv = a - v0;
        let u = tv.dot(pv) / det;
        let qv = tv.cross(e1);
        let v = b.dot(qv) / det;
        let t = e2.dot(qv) / det;
        // Skip hits near an edge and hits at the origin.
        let margin = 1e-4;
        prop_assume!(u.abs() > margin && v.abs() > margin && (1.0 - u - v).abs() > margin);
        prop_assume!((t * b.length()).abs() > 1e-4);
        let inside = u > 0.0 && v > 0.0 && u + v < 1.0 && t > 0.0;
        let tri = Triangle::new(p0, p1, p2);
        let got = tri.intersect(&WatertightRay::new(&Ray::new(o, d)), f32::INFINITY).map(|h| h.t);
        agree_d(got, inside.then_some(t), o, d)?;
    }

    #[test]
    fn parallelogram_matches_f64(o in v3(), d in dir(), c in v3(), ea in v3(), eb in v3()) {
        let (cc, a_, b_) = (o64(c), o64(ea), o64(eb));
        let nrm = a_.cross(b_);
        prop_assume!(nrm.length() > 0.05);
        let pg = Parallelogram::new(c.as_dvec3(), ea.as_dvec3(), eb.as_dvec3());
        let (a, b) = (o64(o), o64(d));
        let nn = nrm.normalized().unwrap();
        prop_assume!(b.normalized().unwrap().dot(nn).abs() > 1e-3);
        let t = (cc - a).dot(nn) / b.dot(nn);
        let q = a + b * t - cc;
        // Coordinates of q in the (a, b) basis: solve with the dual basis.
        let (aa, ab, bb) = (a_.dot(a_), a_.dot(b_), b_.dot(b_));
        let det = aa * bb - ab * ab;
        let (qa, qb) = (q.dot(a_), q.dot(b_));
        let (s1, s2) = ((bb * qa - ab * qb) / det, (aa * qb - ab * qa) / det);
        let margin = 1e-4;
        prop_assume!([s1, s2, 1.0 - s1, 1.0 - s2].iter().all(|x| x.abs() > margin));
        prop_assume!((t * b.length()).abs() > 1e-4);
        let inside = (0.0..1.0).contains(&s1) && (0.0..1.0).contains(&s2) && t > 0.0;
        agree_d(pg.intersect(&Ray::new(o, d), Interval::forward()), inside.then_some(t), o, d)?;
    }

    #[test]
    fn instanced_sphere_matches_the_oracle_ellipsoid(
        o in v3(), d in dir(),
        s in (0.2f64..3.0, 0.2f64..3.0, 0.2f64..3.0),
        axis in v3(), deg in -180.0f64..180.0, c in v3(),
    ) {
        prop_assume!(axis.length() > 0.1);
        let ax = [axis.x as f64, axis.y as f64, axis.z as f64];
        let cc = [c.x as f64, c.y as f64, c.z as f64];
        let json = serde_json::json!({
            "render": {"width": 1, "height": 1, "spp": 1, "sampler": "regular"},
            "camera": {"eye": [0, 0, 9], "look_at": [0, 0, 0]},
            "materials": {"m": {"type": "diffuse", "albedo": [0.5, 0.5, 0.5]}},
            "shapes": {"u": {"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "m"}},
            "objects": [{"type": "instance", "of": "u", "transform": [
                {"scale": [s.0, s.1, s.2]}, {"rotate": {"axis": ax, "degrees": deg}},
                {"translate": cc}]}]
        });
        let desc = snell_core::scene::parse_and_validate(&json.to_string()).unwrap();
        let scene = snell_core::scene::Scene::build(&desc, std::path::Path::new(".")).unwrap();
        let e = Ellipsoid::ellipsoid([s.0, s.1, s.2], Some((ax, deg)), cc).unwrap();
        let (a, b) = (o64(o).to_array(), o64(d).to_array());
        // Skip rays near the silhouette and origins near the surface.
        prop_assume!(e.value(a).abs() > 1e-3);
        let near = e.hit(a, b, f64::NEG_INFINITY, f64::INFINITY);
        if let Some(h) = near {
            let nb = o64(d).normalized().unwrap();
            prop_assume!(V3::from_array(h.normal).dot(nb).abs() > 1e-2);
        }
        let want = e.hit(a, b, 0.0, f64::INFINITY).map(|h| h.t);
        let got = scene.accel.intersect(&Ray::new(o, d), Interval::forward()).map(|h| h.t);
        agree_d(got, want, o, d)?;
    }
}
