//! Which cases of the suite are posed as images, how, and what each format can express.

use crate::validate::areas::convergence::{SLOPE_JITTERED, SLOPE_RANDOM};
use crate::validate::areas::{
    antialiasing, beer, convergence, csg, depth_of_field, fresnel, glossy, instancing, motion_blur,
    refraction, soft_shadows,
};
use crate::validate::case::test;
use crate::validate::scenes::Posed;
use crate::validate::suite::{Ctx, Kind, Profile, case_seed, in_profile};

use super::manifest::Format;

/// Conventions every exported case relies on.
pub(crate) const COMMON: &[&str] = &[
    "pixel (i, j) covers raster [i, i+1] x [j, j+1], row 0 at the top; a pixel's value is the \
     plain mean of its samples (box filter of radius 1/2 pixel: a sample counts in its own \
     pixel only)",
    "linear radiance, no tone mapping, float EXR with channels R, G, B",
    "orthographic camera: the view is `height` world units tall and width/height times that \
     wide, centred on the eye, looking from eye to look_at with `up` (default +y) up \
     (perspective: `vfov` is the full vertical angle, the image plane at unit distance spans \
     ±tan(vfov/2) vertically and width/height times that horizontally)",
];

/// Conventions of the silhouette (coverage) cases.
const SILHOUETTE: &str = "the background is a constant environment of radiance 1 seen by \
     rays that miss; the black shape reflects nothing (a mirror of reflectance 0), so a \
     pixel's expected value is exactly 1 minus the fraction of it the silhouette covers";

// Conventions of the lit dielectric cases.
const LIGHTS: &str = "lights are parallelograms of constant radiance that block nothing and are seen only by \
     reflected and refracted rays (never by the camera here); a two-sided light emits from \
     both faces, and here only the face towards the dielectric matters";
const VACUUM: &str = "outside the dielectric is vacuum: exterior index of refraction exactly 1";
const DEPTH: &str = "max_depth counts interactions: the camera ray's first hit is level 0, and a ray spawned \
     at level max_depth contributes nothing; no Russian roulette";
const BLACK: &str = "the background is black";
/// Conventions of the defocused-edge case.
const DOF_EDGE: &[&str] = &[
    "perspective thin-lens camera: a ray starts at a uniformly distributed point of a disk \
     aperture of diameter `size` (radius size/2) centred on the eye, in the plane through the \
     eye perpendicular to the view direction, and passes through the point where the pinhole \
     ray of its image point meets the focus PLANE at `focus_distance` along the view direction \
     (not a sphere of that radius)",
    "the black parallelogram lies in the plane z = 0, perpendicular to the view direction, at \
     depth 5 (the circle of confusion there is 0.18 image-plane units, 15.8 pixels across); \
     its straight edge leans 4.4° from the image's vertical and its black side runs off the left \
     border",
    "jittered (stratified) pixel and lens samples, spp a perfect square (any unbiased sampling \
     of pixel and lens, independent of each other, has the same expected image)",
];
/// Conventions of the unoccluded case (after the penumbra case's first two).
const UNOCCLUDED: &[&str] = &[
    "the camera looks straight down at the diffuse floor (albedo 0.8) and sees nothing else; \
     nothing occludes the light",
    "jittered (stratified) pixel samples, spp a perfect square",
    "the test reads every pixel",
];
/// Conventions of the penumbra case.
const PENUMBRA: &[&str] = &[
    "a diffuse surface reflects albedo/π of the irradiance and is lit directly only (light \
     reaching it from a light, not reflected by another surface); with max_depth 1 the camera \
     ray's hit is the only lit point",
    "a one-sided parallelogram light of radiance 3 emitting from the side of edge_a × edge_b \
     (straight down here), its edges not perpendicular (edge_b leans towards edge_a); the \
     camera never sees it",
    "the camera sits below the occluder (a parallelogram in a plane parallel to the light) \
     and sees only the diffuse floor (albedo 0.8) in its shadow; the occluder only blocks \
     light (it is seen by no camera ray and nothing reflected from it reaches the floor)",
    "jittered (stratified) pixel samples, spp a perfect square",
    "the test reads the penumbra: pixels whose expected value differs by more than 1e-5 from \
     both 0 (the umbra) and the same pixel's value without the occluder (the mask channel)",
];
/// Conventions of the furnace sphere.
const FURNACE: &[&str] = &[
    "the background is a constant environment of radiance 1 seen by rays that miss, the only \
     light",
    "a dielectric sphere of radius 1, ior 1.5, exact (unpolarised) Fresnel reflectance at \
     every interaction, from outside and from inside alike",
    "Beer's law inside: radiance is scaled by 0.9^s after a distance s inside the sphere (an \
     absorbing, non-scattering interior medium, sigma_t = -ln 0.9 per unit distance)",
    "max_depth 2: the ray reflected at the first hit and the ray refracted out at the first \
     inner hit see the environment; a ray reflected at an inner hit (level 3) contributes \
     nothing",
    "the dielectric picks reflection with probability R or refraction with 1 − R (either \
     split is unbiased)",
    "jittered (stratified) pixel samples, spp a perfect square",
    "the test reads every pixel the sphere's silhouette touches (the mask channel)",
];

/// Conventions of the convergence ladders.
const STRIPS: &str = "seven parallel strips, one-sided parallelogram lights of radiance 1 \
     facing the camera, seen directly by camera rays (max_depth 0) against a black background; \
     a pixel's expected value is the fraction of it the strips cover; each case is one render \
     per spp of a ladder (every replicate has its own spp); the test fits the log–log slope of \
     the RMSE over the pixels an edge crosses against spp";

/// Conventions of the glossy cases.
const GLOSSY: &[&str] = &[
    "glossy reflection (FCG 13.4.4): the unit mirror direction r of the camera ray is \
     perturbed to r' = r + (ξ1 − ½)·blur·u + (ξ2 − ½)·blur·v, (ξ1, ξ2) uniform on [0, 1]² \
     (jittered over a pixel's samples, shuffled against the pixel positions), with (u, v) Duff \
     et al.'s branchless orthonormal basis around r: σ = sign(r_z) (+1 for r_z = +0), \
     a = −1/(σ + r_z), b = r_x r_y a, u = (1 + σ r_x² a, σ b, −σ r_x), v = (b, σ + r_y² a, \
     −r_y) (JCGT 6(1), 2017); an r' below the surface contributes 0 (it is not traced), one \
     above it sees the background; the result is times the reflectance",
    "a glossy plane y = 0 of reflectance 0.9 fills the orthographic view, which looks at the \
     origin from a direction θ from the normal, in the x–y plane, with up +z; background \
     radiance 2; max_depth 1: the perturbed ray sees only the background",
    "jittered pixel samples, 16 spp, one render: every pixel has the same expected value and \
     the pixels are independent",
];

/// The statistical test a case's renders get (the test of the `snell validate` case).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Test {
    /// Mean of `render − expected` over the masked pixels, standard error from their spread.
    PooledZ,
    /// The same over pixels of one constant expected value (`snell validate`'s `z`).
    Z,
    /// One-sample pixels that are 0 or 1: the count of ones is Binomial(n, expected).
    Binomial,
    /// An spp ladder (one render per count): the log–log slope of the RMSE over the masked
    /// pixels against spp, whose t confidence interval must contain the theory's slope and
    /// exclude the rival sampler's ([`Exportable::slope`]).
    Slope,
}

impl Test {
    pub(crate) fn name(self) -> &'static str {
        match self {
            Test::PooledZ => test::POOLED_Z,
            Test::Z => test::Z,
            Test::Binomial => test::BINOMIAL,
            Test::Slope => test::SLOPE_CI,
        }
    }

    pub(crate) fn parse(s: &str) -> Option<Test> {
        [Test::PooledZ, Test::Z, Test::Binomial, Test::Slope]
            .into_iter()
            .find(|t| t.name() == s)
    }
}

/// Which pixels a case tests.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Mask {
    /// Pixels whose expected value is strictly inside (0, 1) (a silhouette's edge).
    PartlyCovered,
    /// Every pixel.
    All,
    /// Pixels whose expected value is strictly between the umbra's (0) and their fully lit
    /// value (a shadow's penumbra: `scenes::in_penumbra`).
    Penumbra,
    /// The pixels the pose names (`Posed::tested`).
    Given,
}

/// The channel a case's test reads: `R`, or `grey` = (R + G + B) / 3.
pub(crate) const RED: &str = "R";
pub(crate) const GREY: &str = "grey";

/// A case the exporter poses as images.
#[derive(Clone)]
pub(crate) struct Exportable {
    pub(crate) id: &'static str,
    pub(crate) pose: fn(&Ctx) -> Posed,
    pub(crate) test: Test,
    pub(crate) mask: Mask,
    /// [`RED`] or [`GREY`].
    pub(crate) channel: &'static str,
    /// Whether the edge-profile test ([`super::profile`]) also runs (cases whose expected
    /// values vary across the tested pixels).
    pub(crate) profile: bool,
    /// Every ray meets the case's dielectrics at normal incidence (Schlick is exact there).
    pub(crate) normal_incidence: bool,
    /// Conventions beyond [`COMMON`].
    pub(crate) conventions: Vec<&'static str>,
    /// `None` when Mitsuba 3 can express the case, else why not.
    pub(crate) mitsuba_cannot: Option<&'static str>,
    /// For [`Test::Slope`]: the theory's slope and the rival's.
    pub(crate) slope: Option<[f64; 2]>,
}

/// Every exportable case, in report order.
pub(crate) fn exportable() -> Vec<Exportable> {
    let silhouette = |id, pose, conventions: &[&'static str], mitsuba_cannot| Exportable {
        id,
        pose,
        test: Test::PooledZ,
        mask: Mask::PartlyCovered,
        channel: RED,
        profile: true,
        normal_incidence: false,
        conventions: [&[SILHOUETTE][..], conventions].concat(),
        mitsuba_cannot,
        slope: None,
    };
    // One-sample pixels of the dielectric plane, each 1 with probability R.
    let plane = |id, pose, what, mitsuba_cannot| Exportable {
        id,
        pose,
        test: Test::Binomial,
        mask: Mask::All,
        channel: RED,
        profile: false,
        normal_incidence: false,
        conventions: vec![LIGHTS, VACUUM, DEPTH, BLACK, FRESNEL_PLANE, what],
        mitsuba_cannot,
        slope: None,
    };
    // The glossy plane: every pixel's expected value is the same.
    let glossy_plane = |id, pose| Exportable {
        id,
        pose,
        test: Test::PooledZ,
        mask: Mask::All,
        channel: RED,
        profile: false,
        normal_incidence: false,
        conventions: GLOSSY.to_vec(),
        mitsuba_cannot: Some(GLOSSY_CANNOT),
        slope: None,
    };
    // The spp ladder of the light strips.
    let ladder = |id, pose, sampler: &'static str, slope| Exportable {
        id,
        pose,
        test: Test::Slope,
        mask: Mask::PartlyCovered,
        channel: RED,
        profile: false,
        normal_incidence: false,
        conventions: vec![STRIPS, sampler],
        mitsuba_cannot: None,
        slope: Some(slope),
    };
    let schlick = Some(
        "Schlick's approximation: Mitsuba 3's dielectric BSDF uses the exact Fresnel equations",
    );
    let edge = "a black parallelogram facing the camera, its corner inside the view left of \
                its centre and two edges leaving it 56.3° above and 61.4° below the image's \
                +x axis (its far corners far outside the view)";
    vec![
        silhouette(
            "antialiasing.edge.image",
            |c| antialiasing::edge_image_pose(c, "jittered"),
            &[
                edge,
                "jittered (stratified) pixel samples, spp a perfect square",
            ],
            None,
        ),
        silhouette(
            "antialiasing.edge.image_random",
            |c| antialiasing::edge_image_pose(c, "random"),
            &[edge, "independent uniform pixel samples"],
            None,
        ),
        silhouette(
            "antialiasing.disk.jittered",
            |c| antialiasing::disk_pose(c, "jittered"),
            &["jittered (stratified) pixel samples, spp a perfect square"],
            None,
        ),
        silhouette(
            "antialiasing.disk.random",
            |c| antialiasing::disk_pose(c, "random"),
            &["independent uniform pixel samples"],
            None,
        ),
        Exportable {
            id: "beer.slab.stochastic",
            pose: beer::stochastic_pose,
            test: Test::Z,
            mask: Mask::All,
            channel: GREY,
            profile: false,
            normal_incidence: true,
            conventions: vec![
                LIGHTS,
                VACUUM,
                DEPTH,
                BLACK,
                "a glass box 1.3 thick (ior 1.5) seen face-on; its interior absorbs by Beer's \
                 law, the fraction left after one unit of distance being (0.5, 0.8, 0.95) per \
                 channel (an absorbing, non-scattering interior medium); a light of radiance 1 \
                 behind it and one of 0.5 in front, behind the camera",
                "the dielectric picks reflection with probability R or refraction with 1 − R \
                 (either split is unbiased); max_depth 8",
                "every ray meets the faces at normal incidence, where Schlick's reflectance \
                 the scene names equals the exact Fresnel reflectance ((n − 1)/(n + 1))²",
                "one independent sample per pixel; the test reads the mean of R, G and B",
            ],
            mitsuba_cannot: None,
            slope: None,
        },
        plane(
            "fresnel.exact.stochastic",
            |c| fresnel::stochastic_pose(c, "exact", 2.42, 75.0),
            "exact (unpolarised) Fresnel reflectance, ior 2.42, every camera ray at 75° \
                 from the normal",
            None,
        ),
        plane(
            "fresnel.exact.stochastic_normal",
            |c| fresnel::stochastic_pose(c, "exact", 2.42, 0.0),
            "exact (unpolarised) Fresnel reflectance, ior 2.42, every camera ray along the \
                 normal (the camera looks straight down; the light is above the camera)",
            None,
        ),
        plane(
            "fresnel.schlick.stochastic",
            |c| fresnel::stochastic_pose(c, "schlick", 1.5, 60.0),
            "Schlick's reflectance R0 + (1 − R0)(1 − cos)^5 with the air-side cosine, ior \
                 1.5, every camera ray at 60° from the normal",
            schlick,
        ),
        plane(
            "fresnel.schlick.stochastic_grazing",
            |c| fresnel::stochastic_pose(c, "schlick", 1.33, 85.0),
            "Schlick's reflectance with the air-side cosine, ior 1.33, every camera ray at \
                 85° from the normal",
            schlick,
        ),
        ladder(
            "convergence.strips.random",
            |c| convergence::strips_pose(c, "random"),
            "independent uniform pixel samples: the RMSE falls as spp^(-1/2)",
            [SLOPE_RANDOM, SLOPE_JITTERED],
        ),
        ladder(
            "convergence.strips.jittered",
            |c| convergence::strips_pose(c, "jittered"),
            "jittered (stratified) pixel samples, one stratum per sample (spp a perfect \
             square, all of a pixel's samples one stratified set): on pixels a straight edge \
             crosses the RMSE falls as spp^(-3/4) (Mitchell 1996)",
            [SLOPE_JITTERED, SLOPE_RANDOM],
        ),
        glossy_plane("glossy.background.blur0_8", |c| {
            glossy::glossy_pose(c, 0.8, 80.0)
        }),
        glossy_plane("glossy.background.blur1_2", |c| {
            glossy::glossy_pose(c, 1.2, 55.0)
        }),
        silhouette(
            "csg.lens_bite.mask_image",
            csg::mask_pose,
            &[
                "CSG (the interval sets along each ray combined): the intersection of two \
                 spheres whose centres share one z (silhouette: the lens of their disks) and a \
                 sphere minus a box whose z extent covers the sphere's (silhouette: the disk \
                 with the box's rectangle bitten out)",
                "jittered (stratified) pixel samples, spp a perfect square",
            ],
            Some("CSG: Mitsuba 3 has no constructive solid geometry"),
        ),
        silhouette(
            "depth_of_field.disk.edge_image",
            depth_of_field::edge_image_pose,
            DOF_EDGE,
            None,
        ),
        silhouette(
            "instancing.ellipse.silhouette",
            instancing::silhouette_pose,
            &[
                "a unit sphere drawn through an instance scaled by (ax, ay, 0.5) then \
                 translated: an ellipsoid whose orthographic silhouette is an ellipse",
                "jittered (stratified) pixel samples, spp a perfect square",
            ],
            None,
        ),
        Exportable {
            id: "refraction.sphere.furnace",
            pose: refraction::furnace_pose,
            test: Test::PooledZ,
            mask: Mask::Given,
            channel: RED,
            profile: false,
            normal_incidence: false,
            conventions: [&[VACUUM, DEPTH][..], FURNACE].concat(),
            mitsuba_cannot: None,
            slope: None,
        },
        Exportable {
            id: "soft_shadows.unoccluded.image",
            pose: soft_shadows::unoccluded_pose,
            test: Test::PooledZ,
            mask: Mask::All,
            channel: RED,
            profile: false,
            normal_incidence: false,
            conventions: [&[DEPTH, BLACK][..], &PENUMBRA[..2], UNOCCLUDED].concat(),
            mitsuba_cannot: None,
            slope: None,
        },
        Exportable {
            id: "soft_shadows.penumbra.image",
            pose: soft_shadows::penumbra_pose,
            test: Test::PooledZ,
            mask: Mask::Penumbra,
            channel: RED,
            profile: false,
            normal_incidence: false,
            conventions: [&[DEPTH, BLACK][..], PENUMBRA].concat(),
            mitsuba_cannot: None,
            slope: None,
        },
        silhouette(
            "motion_blur.sphere.coverage",
            motion_blur::coverage_pose,
            &[
                "a sphere moving linearly from center0 at time 0 to center1 at time 1, \
                 shutter [0, 1], each sample's time uniform in the shutter",
                "jittered (stratified) pixel samples, spp a perfect square",
            ],
            Some("moving shapes: Mitsuba 3 has no moving sphere and no motion blur of shapes"),
        ),
    ]
}

/// Why Mitsuba 3 cannot express the glossy cases.
const GLOSSY_CANNOT: &str = "FCG's glossy perturbation (the mirror direction offset uniformly \
     over a square in a fixed basis) is no Mitsuba 3 BSDF: its rough BSDFs are microfacet \
     models";

/// The Fresnel cases' scene.
const FRESNEL_PLANE: &str = "a dielectric half-space below the plane y = 0 (nothing else \
     below it), a light of radiance 1 far above it, seen by reflected rays only; one \
     independent sample per pixel, max_depth 1: a pixel is 1 when its sample reflects (with \
     probability R) and 0 when it refracts";

/// Why a case of the suite that is not in [`exportable`] is not exported.
pub(crate) fn not_posed_reason(id: &str, kind: Kind) -> &'static str {
    if kind == Kind::Deterministic {
        return "a deterministic check of values computed inside the tracer (formula, hit or \
                sample-set values), not an image a renderer produces";
    }
    match id.split('.').next().unwrap_or(id) {
        "soft_shadows" => {
            "not posed as an image (soft_shadows.penumbra.image and .unoccluded.image are): the \
             case estimates a light's visibility along fixed rays from chosen receiver points (the integrator \
             along a ray)"
        }
        "antialiasing" => {
            "not posed as an image (antialiasing.edge.image is): the case renders chosen edge \
             pixels of a 1024² view through the tracer's own API (render_pixel)"
        }
        "depth_of_field" => {
            "not posed as an image (depth_of_field.disk.edge_image is): the case reads chosen \
             columns of a perspective thin-lens view through the tracer's API; a square lens \
             could not be posed to Mitsuba 3 at all (its `thinlens` aperture is a disk)"
        }
        "glossy" => {
            "not posed as an image (glossy.background.* are): the case follows fixed rays from \
             one shaded point under an area light through the integrator"
        }
        "convergence" => {
            "not posed as an image (convergence.strips.* are): the case renders chosen edge \
             pixels of a 1024² view through the tracer"
        }
        "csg" => {
            "CSG: Mitsuba 3 has none; only csg.lens_bite.mask_image is posed as an image (snell \
             format)"
        }
        _ => {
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
                _ => yes.push(e.clone()),
            },
            None => no.push((d.id.to_string(), not_posed_reason(d.id, d.kind).to_string())),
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
