//! The recursive radiance estimate.

use super::{SampleCtx, beer, fresnel_exact, reflect, refract, schlick};
use crate::geometry::SurfacePoint;
use crate::light::{AreaLight, Light};
use crate::material::Material;
use crate::math::{Frame, Interval, Ray, offset_ray_origin};
use crate::mutant::{self, Mutant};
use crate::primitive::Hit;
use crate::scene::Scene;
use crate::scene::format::SplitKind;
use glam::{Vec3, Vec3A};
use std::f32::consts::FRAC_1_PI;

/// Shadow rays stop this fraction short of the light sample (pbrt's ShadowEpsilon): the light
/// point itself is not an occluder.
const SHADOW_EPSILON: f32 = 1e-4;

/// The glossy direction of FCG 13.4.4: the unit mirror direction `r` perturbed over a square of
/// side `blur` perpendicular to it, `r' = r + (ξ1 − ½)·blur·u + (ξ2 − ½)·blur·v` with `(u, v, r)`
/// orthonormal, or `None` when `r'` points below the surface of unit normal `n` (the ray is
/// then black).
pub fn glossy_direction(r: Vec3A, n: Vec3A, blur: f32, xi: glam::Vec2) -> Option<Vec3A> {
    let f = Frame::from_w(if mutant::active(Mutant::GlossyFrameNormal) {
        n
    } else {
        r
    });
    let blur_v = if mutant::active(Mutant::GlossyHalfV) {
        0.5 * blur
    } else {
        blur
    };
    let c = if mutant::active(Mutant::GlossyUncentred) {
        0.0
    } else {
        0.5
    };
    let rp = r + (xi.x - c) * blur * f.u + (xi.y - c) * blur_v * f.v;
    (rp.dot(n) > 0.0 || mutant::active(Mutant::GlossyBelowKept)).then_some(rp)
}

/// Radiance along rays of one scene.
pub struct Integrator<'a> {
    pub(crate) scene: &'a Scene,
}

impl<'a> Integrator<'a> {
    pub fn new(scene: &'a Scene) -> Self {
        Integrator { scene }
    }

    /// Radiance arriving along `ray` (level `depth`). A ray above `max_depth` is black.
    pub fn li(&self, ray: &Ray, depth: u32, ctx: &mut SampleCtx) -> Vec3 {
        let scene = self.scene;
        if depth > scene.settings.max_depth {
            return Vec3::ZERO;
        }
        let hit = scene.accel.intersect(ray, Interval::forward());
        let t_surface = hit.map_or(f32::INFINITY, |h| h.t);
        if let Some(l) = self.visible_light(ray, t_surface) {
            return l;
        }
        let Some(hit) = hit else {
            if depth > 0 && mutant::active(Mutant::BackgroundPrimaryOnly) {
                return Vec3::ZERO;
            }
            return scene.background;
        };
        let (sp, material) = scene.accel.surface(ray, &hit);
        let material = scene.materials[material as usize];
        self.shade(ray, &hit, &sp, material, depth, ctx)
    }

    /// Radiance of the nearest area light whose emitting side the ray meets before `t_max`.
    fn visible_light(&self, ray: &Ray, t_max: f32) -> Option<Vec3> {
        let mut best: Option<(f32, Vec3)> = None;
        for light in &self.scene.lights {
            if let Light::Area(a) = light {
                let limit = best.map_or(t_max, |b| b.0);
                if let Some(t) = a.shape.intersect(ray, Interval::new(0.0, limit))
                    && a.emits_toward(-ray.dir)
                {
                    best = Some((t, a.radiance));
                }
            }
        }
        best.map(|b| b.1)
    }

    fn shade(
        &self,
        ray: &Ray,
        hit: &Hit,
        sp: &SurfacePoint,
        material: Material,
        depth: u32,
        ctx: &mut SampleCtx,
    ) -> Vec3 {
        let entering = ray.dir.dot(sp.n) < 0.0;
        // The normal on the side the ray arrives from.
        let facing = if entering { sp.n } else { -sp.n };
        match material {
            Material::Diffuse { albedo } => {
                let inv_pi = if mutant::active(Mutant::DiffuseNoInvPi) {
                    1.0
                } else {
                    FRAC_1_PI
                };
                albedo * inv_pi * self.direct(ray, sp, facing, depth, ctx)
            }
            Material::Mirror { reflectance } => {
                let r = reflect(ray.dir, facing);
                let reflectance = if mutant::active(Mutant::MirrorReflectanceTwice) {
                    reflectance * reflectance
                } else if mutant::active(Mutant::MirrorReflectanceIgnored) {
                    Vec3::ONE
                } else {
                    reflectance
                };
                reflectance * self.spawn(ray, sp, r, depth, ctx)
            }
            Material::Glossy { reflectance, blur } => {
                let r = reflect(ray.dir.normalize(), facing);
                let xi = ctx.get(ctx.glossy_dim(depth));
                match glossy_direction(r, facing, blur, xi) {
                    Some(rp) => reflectance * self.spawn(ray, sp, rp, depth, ctx),
                    None => Vec3::ZERO,
                }
            }
            Material::Dielectric {
                ior,
                attenuation,
                fresnel,
                split,
            } => {
                // Beer's law on the segment just travelled inside the solid.
                let k = if entering != mutant::active(Mutant::BeerEntering) {
                    Vec3::ONE
                } else {
                    let s = hit.t * ray.dir.length();
                    beer(attenuation, s)
                };
                let d = ray.dir.normalize();
                let (eta, n_i, n_t) = if entering {
                    (1.0 / ior, 1.0, ior)
                } else {
                    (ior, ior, 1.0)
                };
                let cos_i = -d.dot(facing);
                let (reflectance, t_dir) = match refract(d, facing, eta) {
                    None => (1.0, None),
                    Some(t) => {
                        let cos_t = -t.dot(facing);
                        let cos_air = if entering || mutant::active(Mutant::SchlickInsideCosine) {
                            cos_i
                        } else {
                            cos_t
                        };
                        let r = match fresnel {
                            crate::scene::format::FresnelKind::Schlick => schlick(cos_air, ior),
                            crate::scene::format::FresnelKind::Exact => {
                                if mutant::active(Mutant::FresnelSameCosine) {
                                    fresnel_exact(cos_i, cos_i, n_i, n_t)
                                } else {
                                    fresnel_exact(cos_i, cos_t, n_i, n_t)
                                }
                            }
                        };
                        (r, Some(t))
                    }
                };
                let r_dir = reflect(d, facing);
                let l = match (t_dir, split) {
                    (None, _) => self.spawn(ray, sp, r_dir, depth, ctx),
                    (Some(t), SplitKind::Deterministic) => {
                        reflectance * self.spawn(ray, sp, r_dir, depth, ctx)
                            + (1.0 - reflectance) * self.spawn(ray, sp, t, depth, ctx)
                    }
                    (Some(t), SplitKind::Stochastic) => {
                        let p_reflect = if mutant::active(Mutant::SplitCoinFlip) {
                            0.5
                        } else {
                            reflectance
                        };
                        if ctx.get(ctx.split_dim(depth)).x < p_reflect {
                            self.spawn(ray, sp, r_dir, depth, ctx)
                        } else {
                            self.spawn(ray, sp, t, depth, ctx)
                        }
                    }
                };
                k * l
            }
        }
    }

    /// Trace a ray one level deeper from `sp` toward `dir`, at the parent's time.
    fn spawn(
        &self,
        ray: &Ray,
        sp: &SurfacePoint,
        dir: Vec3A,
        depth: u32,
        ctx: &mut SampleCtx,
    ) -> Vec3 {
        let short = u32::from(mutant::active(Mutant::DepthOneShort));
        if depth + 1 + short > self.scene.settings.max_depth {
            return Vec3::ZERO;
        }
        let o = offset_ray_origin(sp.p, sp.err, sp.n, dir);
        self.li(&Ray::new(o, dir).with_time(ray.time), depth + 1, ctx)
    }

    /// Irradiance-like sum `Σ_lights L·cosθ·(…)` at a diffuse point; the caller multiplies by
    /// `albedo/π`.
    fn direct(
        &self,
        ray: &Ray,
        sp: &SurfacePoint,
        n: Vec3A,
        depth: u32,
        ctx: &mut SampleCtx,
    ) -> Vec3 {
        let mut sum = Vec3::ZERO;
        let mut area_index = 0u32;
        for light in &self.scene.lights {
            match light {
                Light::Point {
                    position,
                    intensity,
                } => {
                    sum += *intensity * self.point_term(ray, sp, n, *position);
                }
                Light::Area(a) => {
                    match a.grid {
                        None => {
                            let xi = ctx.get(ctx.light_dim(depth, area_index));
                            let q = if mutant::active(Mutant::LightEdgesPerpendicular) {
                                let (ea, eb) = (a.shape.edge_a, a.shape.edge_b);
                                let ah = ea.normalize();
                                let bp = eb - eb.dot(ah) * ah;
                                (a.shape.corner + xi.x as f64 * ea + xi.y as f64 * bp).as_vec3a()
                            } else {
                                a.shape.point_at(xi.x as f64, xi.y as f64).as_vec3a()
                            };
                            let area = if mutant::active(Mutant::NoLightArea) {
                                1.0
                            } else if mutant::active(Mutant::LightAreaRectangle) {
                                (a.shape.edge_a.length() * a.shape.edge_b.length()) as f32
                            } else {
                                a.area
                            };
                            let radiance = if mutant::active(Mutant::LightRadianceOverPi) {
                                a.radiance * FRAC_1_PI
                            } else {
                                a.radiance
                            };
                            sum += radiance * self.area_term(ray, sp, n, a, q) * area;
                        }
                        Some(g) => {
                            let w = a.area / (g * g) as f32;
                            for jy in 0..g {
                                for jx in 0..g {
                                    let (u, v) = (
                                        (jx as f64 + 0.5) / g as f64,
                                        (jy as f64 + 0.5) / g as f64,
                                    );
                                    let q = a.shape.point_at(u, v).as_vec3a();
                                    sum += a.radiance * self.area_term(ray, sp, n, a, q) * w;
                                }
                            }
                        }
                    }
                    area_index += 1;
                }
            }
        }
        sum
    }

    /// `cosθ / r²` toward a point light, times visibility.
    fn point_term(&self, ray: &Ray, sp: &SurfacePoint, n: Vec3A, lp: Vec3A) -> f32 {
        let wi = lp - sp.p;
        let r2 = wi.length_squared();
        let cos = n.dot(wi) / r2.sqrt();
        if cos <= 0.0 || r2 == 0.0 {
            return 0.0;
        }
        if self.blocked(ray, sp, lp) {
            return 0.0;
        }
        if mutant::active(Mutant::PointLightNoCosine) {
            return 1.0 / r2;
        }
        if mutant::active(Mutant::PointLightInverseDistance) {
            return cos / r2.sqrt();
        }
        cos / r2
    }

    /// `cosθ · cosθ' / r²` toward light point `q`, times visibility.
    fn area_term(&self, ray: &Ray, sp: &SurfacePoint, n: Vec3A, a: &AreaLight, q: Vec3A) -> f32 {
        let wi = q - sp.p;
        let r2 = wi.length_squared();
        if r2 == 0.0 {
            return 0.0;
        }
        let r = r2.sqrt();
        let cos = n.dot(wi) / r;
        if cos <= 0.0 || !a.emits_toward(-wi) {
            return 0.0;
        }
        let cos_l = if mutant::active(Mutant::NoLightCosine) {
            1.0
        } else {
            a.normal.dot(wi).abs() / r
        };
        if self.blocked(ray, sp, q) {
            return 0.0;
        }
        cos * cos_l / r2
    }

    /// Whether the segment from `sp` to `target` is blocked (shadow ray at the camera ray's
    /// time; non-unit direction `target − origin`, so the light sits at t = 1).
    fn blocked(&self, ray: &Ray, sp: &SurfacePoint, target: Vec3A) -> bool {
        let o = offset_ray_origin(sp.p, sp.err, sp.n, target - sp.p);
        let time = if mutant::active(Mutant::ShadowTimeZero) {
            0.0
        } else {
            ray.time
        };
        let shadow = Ray::new(o, target - o).with_time(time);
        self.scene
            .accel
            .occluded(&shadow, Interval::new(0.0, 1.0 - SHADOW_EPSILON))
    }
}
