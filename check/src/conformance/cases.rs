//! Which cases of the suite are posed as images, how, and what each format can express.

use crate::validate::areas::{antialiasing, instancing, motion_blur};
use crate::validate::scenes::Posed;
use crate::validate::suite::{Ctx, Kind, Profile, case_seed, in_profile};

use super::manifest::Format;

/// Conventions every exported case relies on.
pub(crate) const COMMON: &[&str] = &[
    "pixel (i, j) covers raster [i, i+1] x [j, j+1], row 0 at the top; a pixel's value is the \
     plain mean of its samples (box filter of radius 1/2 pixel: a sample counts in its own \
     pixel only)",
    "linear radiance, no tone mapping, float EXR; the test reads channel R",
    "orthographic camera: the view is `height` world units tall and width/height times that \
     wide, centred on the eye, looking from eye to look_at with +y up",
    "the background is a constant environment of radiance 1 seen by rays that miss; the \
     black sphere reflects nothing (a mirror of reflectance 0), so a pixel's expected value \
     is exactly 1 minus the fraction of it the silhouette covers",
];

/// A case the exporter poses as images.
#[derive(Clone, Copy)]
pub(crate) struct Exportable {
    pub(crate) id: &'static str,
    pub(crate) pose: fn(&Ctx) -> Posed,
    /// Conventions beyond [`COMMON`].
    pub(crate) conventions: &'static [&'static str],
    /// `None` when Mitsuba 3 can express the case, else why not.
    pub(crate) mitsuba_cannot: Option<&'static str>,
}

/// Every exportable case, in report order.
pub(crate) fn exportable() -> Vec<Exportable> {
    vec![
        Exportable {
            id: "antialiasing.disk.jittered",
            pose: |c| antialiasing::disk_pose(c, "jittered"),
            conventions: &["jittered (stratified) pixel samples, spp a perfect square"],
            mitsuba_cannot: None,
        },
        Exportable {
            id: "antialiasing.disk.random",
            pose: |c| antialiasing::disk_pose(c, "random"),
            conventions: &["independent uniform pixel samples"],
            mitsuba_cannot: None,
        },
        Exportable {
            id: "instancing.ellipse.silhouette",
            pose: instancing::silhouette_pose,
            conventions: &[
                "a unit sphere drawn through an instance scaled by (ax, ay, 0.5) then \
                 translated: an ellipsoid whose orthographic silhouette is an ellipse",
                "jittered (stratified) pixel samples, spp a perfect square",
            ],
            mitsuba_cannot: None,
        },
        Exportable {
            id: "motion_blur.sphere.coverage",
            pose: motion_blur::coverage_pose,
            conventions: &[
                "a sphere moving linearly from center0 at time 0 to center1 at time 1, \
                 shutter [0, 1], each sample's time uniform in the shutter",
                "jittered (stratified) pixel samples, spp a perfect square",
            ],
            mitsuba_cannot: Some(
                "moving shapes: Mitsuba 3 has no moving sphere and no motion blur of shapes",
            ),
        },
    ]
}

/// Why a case of the suite that is not in [`exportable`] is not exported.
pub(crate) fn not_posed_reason(kind: Kind) -> &'static str {
    match kind {
        Kind::Deterministic => {
            "a deterministic check of values computed inside the tracer (formula, hit or \
             sample-set values), not an image a renderer produces"
        }
        Kind::Null | Kind::Power => {
            "not posed as an image yet: the case samples chosen pixels or fixed rays through \
             the tracer's own API (render_pixel, the integrator along a ray)"
        }
    }
}

/// The context `snell validate` gives case `id` at suite seed `seed`.
pub(crate) fn ctx(profile: Profile, seed: u64, id: &str, alpha: f64) -> Ctx {
    Ctx {
        profile,
        seed: case_seed(seed, id),
        alpha,
    }
}

/// The exportable cases of `profile` that `format` can express, and every other case of the
/// profile with the reason it is not exported.
pub(crate) fn plan(profile: Profile, format: Format) -> (Vec<Exportable>, Vec<(String, String)>) {
    let all = exportable();
    let (mut yes, mut no) = (Vec::new(), Vec::new());
    for d in in_profile(profile) {
        match all.iter().find(|e| e.id == d.id) {
            Some(e) => match (format, e.mitsuba_cannot) {
                (Format::Mitsuba, Some(why)) => no.push((d.id.to_string(), why.to_string())),
                _ => yes.push(*e),
            },
            None => no.push((d.id.to_string(), not_posed_reason(d.kind).to_string())),
        }
    }
    (yes, no)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::validate::suite::registry;

    #[test]
    fn every_exportable_case_is_a_registered_statistical_case() {
        let r = registry();
        for e in exportable() {
            let d = r.iter().find(|d| d.id == e.id).expect("registered");
            assert_eq!(d.kind, Kind::Null, "{}", e.id);
        }
    }

    #[test]
    fn every_case_of_the_profile_is_exported_or_listed_with_a_reason() {
        for profile in [Profile::Quick, Profile::Full] {
            for format in [Format::Snell, Format::Mitsuba] {
                let (yes, no) = plan(profile, format);
                assert_eq!(yes.len() + no.len(), in_profile(profile).len());
                assert!(no.iter().all(|(_, why)| !why.is_empty()));
            }
        }
        let (_, no) = plan(Profile::Quick, Format::Mitsuba);
        assert!(no.iter().any(|(id, _)| id == "motion_blur.sphere.coverage"));
    }
}
