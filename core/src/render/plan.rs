//! What a scene needs, so the renderer can skip the rest (no lens → pinhole rays; no moving
//! objects → no time samples; no area lights → no light sets; …).

use crate::light::Light;
use crate::material::Material;
use crate::scene::Scene;
use std::fmt;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Plan {
    /// Thin-lens rays with a lens sample set.
    pub(crate) lens: bool,
    /// Time samples (a shutter with t1 > t0).
    pub(crate) time: bool,
    /// Light sample sets (area lights with distribution shadows).
    pub(crate) area_light_sets: u32,
    /// Glossy perturbation sets.
    pub(crate) glossy: bool,
    /// Dielectric reflect/refract choices (stochastic split).
    pub(crate) stochastic_split: bool,
}

impl Plan {
    pub fn of(scene: &Scene) -> Self {
        let lens = scene.camera.lens.is_some_and(|l| l.size > 0.0);
        let time = scene.camera.shutter.is_some_and(|[a, b]| b > a);
        let area_light_sets = scene
            .lights
            .iter()
            .filter(|l| matches!(l, Light::Area(a) if a.grid.is_none()))
            .count() as u32;
        let glossy = scene
            .materials
            .iter()
            .any(|m| matches!(m, Material::Glossy { blur, .. } if *blur > 0.0));
        let stochastic_split = scene.materials.iter().any(|m| {
            matches!(
                m,
                Material::Dielectric {
                    split: crate::scene::format::SplitKind::Stochastic,
                    ..
                }
            )
        });
        Plan {
            lens,
            time,
            area_light_sets,
            glossy,
            stochastic_split,
        }
    }
}

impl fmt::Display for Plan {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let yn = |b: bool, y: &str, n: &str| if b { y.to_string() } else { n.to_string() };
        writeln!(
            f,
            "  camera rays:   {}",
            yn(
                self.lens,
                "thin lens (lens sample set)",
                "pinhole (no lens samples)"
            )
        )?;
        writeln!(
            f,
            "  time:          {}",
            yn(
                self.time,
                "shutter interval (time sample set)",
                "static (no time samples)"
            )
        )?;
        writeln!(
            f,
            "  light sets:    {}",
            if self.area_light_sets == 0 {
                "none (no area lights sampled)".to_string()
            } else {
                format!("{} per bounce", self.area_light_sets)
            }
        )?;
        writeln!(
            f,
            "  glossy sets:   {}",
            yn(self.glossy, "one per bounce", "none")
        )?;
        writeln!(
            f,
            "  dielectric:    {}",
            yn(
                self.stochastic_split,
                "stochastic split (one branch per sample)",
                "deterministic split or none"
            )
        )?;
        write!(
            f,
            "  shadow rays:   any-hit (every occluder is opaque to shadow rays; dielectrics cast shadows)"
        )
    }
}
