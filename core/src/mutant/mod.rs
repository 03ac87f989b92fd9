//! The mutant catalogue: classic chapter-13 bugs that `snell validate --mutant NAME` injects,
//! one at a time, into the tracer's real code path, to prove that the validation suite has the
//! power to catch them (a suite that passes a known-wrong tracer is worth nothing).
//!
//! Mechanism: one process-global selection ([`select`]) read with a relaxed atomic load at each
//! injection point, `if mutant::active(Mutant::X) { … }`. With no mutant selected (every
//! `snell render`, every test that does not ask for one) each check is one load and one compare
//! of a byte that never changes, so the branch is perfectly predicted; `CHANGELOG.md` gives the
//! measured cost. Only `snell validate` (and tests) ever select a mutant.

#[cfg(feature = "mutants")]
pub(crate) mod bodies;

use std::sync::atomic::{AtomicU8, Ordering};

/// One injected bug. Each names the exact place it is injected and what it breaks.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u8)]
pub enum Mutant {
    /// Schlick's approximation with the cosine on the inside of the solid when leaving it
    /// (FCG 13.1 wants the air-side cosine). `integrator::whitted` dielectric.
    SchlickInsideCosine = 1,
    /// No total internal reflection: `refract` takes `√|radicand|` instead of reporting TIR.
    NoTir,
    /// Beer's law applied on the segment entering the solid instead of the one inside it.
    BeerEntering,
    /// Instance normals transformed by `M` instead of `(M⁻¹)ᵀ`.
    NormalByM,
    /// Instance rays normalised in object space while keeping the world t.
    InstanceNormalizedDir,
    /// Per-dimension sample sets (light, lens, time, glossy) left unshuffled against the pixel
    /// set, so sample k of every dimension comes from the same cell.
    Unshuffled,
    /// Lens samples taken from the pixel samples (perfectly correlated).
    LensCorrelated,
    /// Glossy rays perturbed below the surface are traced instead of being black.
    GlossyBelowKept,
    /// A moving sphere's BVH bounds cover its position at the shutter's start only.
    MotionBoundsT0,
    /// CSG without its thin-interval tolerance (slivers of rounding width survive).
    NoCsgTolerance,
    /// The right operand of a CSG difference keeps its outward normals (not flipped).
    CsgNoFlip,
    /// A fixed self-intersection epsilon (1e-4 along the normal) instead of error bounds.
    FixedEpsilon,
    /// The light-side cosine `cosθ'` missing from the area-light estimator.
    NoLightCosine,
    /// The light's area not multiplied into the area-light estimator (pdf forgotten).
    NoLightArea,
    /// The stochastic reflect/refract split chooses with probability ½ and does not weight.
    SplitCoinFlip,
    /// The regular sampler puts its samples at cell corners instead of cell centres.
    RegularCorner,
    /// The naive f32 sphere quadratic `(−b ± √(b² − 4ac))/2a` instead of the stable f64 one.
    SphereNaive,
    /// The exact Fresnel equations with the incident cosine used for the transmitted one too
    /// (cos θt never computed). (Swapping the two cosines, or the two indices, would be an
    /// *equivalent* mutant: the unpolarised reflectance is symmetric under either swap.)
    FresnelSameCosine,
    /// The camera's time sample used as the time itself, ignoring the shutter `[t0, t1]`.
    ShutterUnscaled,
    /// Area-light samples taken on the rectangle `c + ξ1 a + ξ2 (b − (b·â)â)`, as if the edges
    /// were perpendicular (a sheared parallelogram is sampled in the wrong place).
    /// `integrator::whitted` direct lighting.
    LightEdgesPerpendicular,
    /// The area light's area taken as `|a||b|` instead of `|a × b|` (right only for rectangles).
    LightAreaRectangle,
    /// The disk lens mapped with `r = (size/2)·ξ1` instead of `(size/2)·√ξ1` (not uniform in
    /// area: samples crowd the centre). `camera::lens_offset`.
    LensDiskLinear,
    /// A mirror's reflectance applied twice (`ρ²`). `integrator::whitted` mirror.
    MirrorReflectanceTwice,
    /// A mirror's reflectance not applied at all (a perfect mirror).
    MirrorReflectanceIgnored,
    /// Recursion stops one level early: a spawned ray is black from depth `max_depth − 1` on.
    /// `integrator::whitted` spawn.
    DepthOneShort,
    /// Shadow rays cast at time 0 instead of the camera ray's time (a moving occluder's shadow
    /// stays where the occluder was when the shutter opened). `integrator::whitted` blocked.
    ShadowTimeZero,
    /// Every area light emits from both sides (the `two_sided` flag read as always true).
    /// `light::AreaLight::emits_toward`.
    LightAlwaysTwoSided,
    /// The `two_sided` flag ignored: every area light emits from the side of `a × b` only.
    LightNeverTwoSided,
    /// The diffuse BRDF without its `1/π` (`albedo` instead of `albedo/π`).
    /// `integrator::whitted` diffuse.
    DiffuseNoInvPi,
    /// A point light's receiver cosine `cos θ` forgotten (`I / d²`).
    PointLightNoCosine,
    /// A point light falling off as `1/d` instead of `1/d²`.
    PointLightInverseDistance,
    /// The glossy perturbation square's side halved along the frame's second tangent `v` only
    /// (a rectangle `blur × blur/2`). `integrator::whitted::glossy_direction`.
    GlossyHalfV,
    /// The disk lens's `size` (a diameter) used as its radius. `camera::lens_offset`.
    LensDiskSizeAsRadius,
    /// The glossy perturbation basis built around the surface normal instead of the mirror
    /// direction `r` (`Frame::from_w(n)`). `integrator::whitted::glossy_direction`.
    GlossyFrameNormal,
    /// The glossy perturbation not centred on `r`: `r + ξ1·blur·u + ξ2·blur·v` (the `−½` of
    /// FCG's `−a/2 + ξa` forgotten).
    GlossyUncentred,
    /// A perspective camera's image-plane half-height `tan(vfov)` instead of `tan(vfov/2)`
    /// (the field of view read as a half angle). `camera::Camera::new`.
    VfovFullAngle,
    /// An orthographic camera's image-plane half-height `height` instead of `height/2`.
    /// `camera::Camera::new`.
    OrthoHeightFull,
    /// The camera basis left-handed: `right = up × forward`, `up = forward × right` (the image
    /// mirrored left to right).
    /// `camera::Camera::new`.
    CameraRightFlipped,
    /// An area light's `radiance` read as its exitance and divided by π in the direct-lighting
    /// estimator. `integrator::whitted` direct lighting.
    LightRadianceOverPi,
    /// Schlick's `R0 = (n − 1)/(n + 1)`, the square forgotten. `integrator::optics::schlick`.
    SchlickR0Unsquared,
    /// The background seen by camera rays only: a secondary ray that escapes is black.
    /// `integrator::whitted` li.
    BackgroundPrimaryOnly,
    /// Every per-dimension set of a pixel shuffled with one permutation (the shuffle's generator
    /// seeded by pixel, not by dimension): lens, time, light and glossy sample k all come from
    /// the same cell. `sampling::PixelSampler::dimension_set`.
    SharedShuffle,
    /// The random sampler's two coordinates from one draw (`Vec2::splat(ξ)`): every pixel
    /// sample on the pixel's diagonal. `sampling::pattern`.
    RandomDiagonal,
    /// The jittered sampler's cell offset forgotten (`(ξ, ξ')` over the whole pixel): unbiased,
    /// but no longer stratified, so its error falls as `spp^−1/2`. `sampling::pattern`.
    JitteredUnstratified,
    /// The thin lens's focus point computed after the origin is moved onto the lens, along the
    /// pinhole direction: every lens ray stays parallel to the pinhole ray, nothing defocuses.
    /// `camera::Camera::ray`.
    LensFocusAfterOffset,
}

/// Every mutant, in catalogue order.
pub const ALL: [Mutant; 45] = [
    Mutant::SchlickInsideCosine,
    Mutant::NoTir,
    Mutant::BeerEntering,
    Mutant::NormalByM,
    Mutant::InstanceNormalizedDir,
    Mutant::Unshuffled,
    Mutant::LensCorrelated,
    Mutant::GlossyBelowKept,
    Mutant::MotionBoundsT0,
    Mutant::NoCsgTolerance,
    Mutant::CsgNoFlip,
    Mutant::FixedEpsilon,
    Mutant::NoLightCosine,
    Mutant::NoLightArea,
    Mutant::SplitCoinFlip,
    Mutant::RegularCorner,
    Mutant::SphereNaive,
    Mutant::FresnelSameCosine,
    Mutant::ShutterUnscaled,
    Mutant::LightEdgesPerpendicular,
    Mutant::LightAreaRectangle,
    Mutant::LensDiskLinear,
    Mutant::MirrorReflectanceTwice,
    Mutant::MirrorReflectanceIgnored,
    Mutant::DepthOneShort,
    Mutant::ShadowTimeZero,
    Mutant::LightAlwaysTwoSided,
    Mutant::LightNeverTwoSided,
    Mutant::DiffuseNoInvPi,
    Mutant::PointLightNoCosine,
    Mutant::PointLightInverseDistance,
    Mutant::GlossyHalfV,
    Mutant::LensDiskSizeAsRadius,
    Mutant::GlossyFrameNormal,
    Mutant::GlossyUncentred,
    Mutant::VfovFullAngle,
    Mutant::OrthoHeightFull,
    Mutant::CameraRightFlipped,
    Mutant::LightRadianceOverPi,
    Mutant::SchlickR0Unsquared,
    Mutant::BackgroundPrimaryOnly,
    Mutant::SharedShuffle,
    Mutant::RandomDiagonal,
    Mutant::JitteredUnstratified,
    Mutant::LensFocusAfterOffset,
];

impl Mutant {
    /// The command-line name (kebab case).
    pub fn name(self) -> &'static str {
        match self {
            Mutant::SchlickInsideCosine => "schlick-inside-cosine",
            Mutant::NoTir => "no-tir",
            Mutant::BeerEntering => "beer-entering",
            Mutant::NormalByM => "normal-by-m",
            Mutant::InstanceNormalizedDir => "instance-normalized-dir",
            Mutant::Unshuffled => "unshuffled",
            Mutant::LensCorrelated => "lens-correlated",
            Mutant::GlossyBelowKept => "glossy-below-kept",
            Mutant::MotionBoundsT0 => "motion-bounds-t0",
            Mutant::NoCsgTolerance => "no-csg-tolerance",
            Mutant::CsgNoFlip => "csg-no-flip",
            Mutant::FixedEpsilon => "fixed-epsilon",
            Mutant::NoLightCosine => "no-light-cosine",
            Mutant::NoLightArea => "no-light-area",
            Mutant::SplitCoinFlip => "split-coin-flip",
            Mutant::RegularCorner => "regular-corner",
            Mutant::SphereNaive => "sphere-naive",
            Mutant::FresnelSameCosine => "fresnel-same-cosine",
            Mutant::ShutterUnscaled => "shutter-unscaled",
            Mutant::LightEdgesPerpendicular => "light-edges-perpendicular",
            Mutant::LightAreaRectangle => "light-area-rectangle",
            Mutant::LensDiskLinear => "lens-disk-linear",
            Mutant::MirrorReflectanceTwice => "mirror-reflectance-twice",
            Mutant::MirrorReflectanceIgnored => "mirror-reflectance-ignored",
            Mutant::DepthOneShort => "depth-one-short",
            Mutant::ShadowTimeZero => "shadow-time-zero",
            Mutant::LightAlwaysTwoSided => "light-always-two-sided",
            Mutant::LightNeverTwoSided => "light-never-two-sided",
            Mutant::DiffuseNoInvPi => "diffuse-no-inv-pi",
            Mutant::PointLightNoCosine => "point-light-no-cosine",
            Mutant::PointLightInverseDistance => "point-light-inverse-distance",
            Mutant::GlossyHalfV => "glossy-half-v",
            Mutant::LensDiskSizeAsRadius => "lens-disk-size-as-radius",
            Mutant::GlossyFrameNormal => "glossy-frame-normal",
            Mutant::GlossyUncentred => "glossy-uncentred",
            Mutant::VfovFullAngle => "vfov-full-angle",
            Mutant::OrthoHeightFull => "ortho-height-full",
            Mutant::CameraRightFlipped => "camera-right-flipped",
            Mutant::LightRadianceOverPi => "light-radiance-over-pi",
            Mutant::SchlickR0Unsquared => "schlick-r0-unsquared",
            Mutant::BackgroundPrimaryOnly => "background-primary-only",
            Mutant::SharedShuffle => "shared-shuffle",
            Mutant::RandomDiagonal => "random-diagonal",
            Mutant::JitteredUnstratified => "jittered-unstratified",
            Mutant::LensFocusAfterOffset => "lens-focus-after-offset",
        }
    }

    /// Parse a command-line name.
    pub fn parse(s: &str) -> Option<Mutant> {
        ALL.into_iter().find(|m| m.name() == s)
    }
}

/// The selected mutant (0 = none).
static ACTIVE: AtomicU8 = AtomicU8::new(0);

/// Whether mutant `m` is injected. With the cargo feature `mutants` (which `snell-check`, and
/// so the `snell` binary, turns on) it is one relaxed load, the hook's whole cost; without it
/// (the tracer built alone) it is the constant `false` and the hooks compile away.
#[inline(always)]
pub(crate) fn active(m: Mutant) -> bool {
    cfg!(feature = "mutants") && ACTIVE.load(Ordering::Relaxed) == m as u8
}

/// Select `m` (or none) for the whole process. Scenes built before the call keep what their
/// build-time hooks (BVH bounds, CSG tolerance) decided.
pub fn select(m: Option<Mutant>) {
    ACTIVE.store(m.map_or(0, |m| m as u8), Ordering::Relaxed);
}

/// A selection that lasts while this guard lives: [`scoped`] selects a mutant, and dropping the
/// guard (at the end of the scope, on an early return or an unwinding panic) restores what was
/// selected before. Prefer it to a `select(m)` … `select(None)` pair.
#[must_use = "the selection ends when the guard is dropped"]
pub struct Scoped {
    previous: Option<Mutant>,
}

/// Select `m` (or none) until the returned guard is dropped.
pub fn scoped(m: Option<Mutant>) -> Scoped {
    let previous = selected();
    select(m);
    Scoped { previous }
}

impl Drop for Scoped {
    fn drop(&mut self) {
        select(self.previous);
    }
}

/// The selected mutant, if any.
pub fn selected() -> Option<Mutant> {
    let v = ACTIVE.load(Ordering::Relaxed);
    ALL.into_iter().find(|m| *m as u8 == v)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_are_unique() {
        for m in ALL {
            assert_eq!(Mutant::parse(m.name()), Some(m));
        }
        let mut names: Vec<_> = ALL.iter().map(|m| m.name()).collect();
        names.sort();
        names.dedup();
        assert_eq!(names.len(), ALL.len());
        assert_eq!(Mutant::parse("nope"), None);
        // Discriminants are 1..=N in catalogue order, so `selected` can find them.
        for (k, m) in ALL.iter().enumerate() {
            assert_eq!(*m as u8 as usize, k + 1);
        }
    }

    #[test]
    fn nothing_is_selected_by_default() {
        // Unit tests never select a mutant (that is the integration tests' job, in their own
        // process), so the default state is observable here.
        assert_eq!(selected(), None);
        assert!(ALL.iter().all(|m| !active(*m)));
    }
}
