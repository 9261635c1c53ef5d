//! The scene model of §5, shared by the GPU passes (as uniforms, vertex data and textures) and
//! the CPU reference (`reference::surface_caustics`, directly). Everything here is the
//! *physics* both implement; the sliced approximations of the thesis are only on the GPU.
//!
//! **Under the water** the light model is §4's (`water_light` and `scene::geometry`): the sun's refracted,
//! attenuated, focused irradiance E_⊥ from the illumination volumes (Fresnel T, e^{−c l}), an
//! ambient field E_a0 e^{−K |z|} from the sky, and along a path of length l in water
//! L = L_end e^{−c l} + L_w (1 − e^{−c l}) with L_w = `BandOptics::water_colour(0)`, the
//! colour of deep water just under the surface. A Lambertian point of albedo ρ and normal n
//! lit by refracted rays of direction r returns ρ/π (E_⊥ max(0, −r·n) V + E_a(z)), V = 0 where
//! an object shadows it along r.
//!
//! **Above the water** a Lambertian point returns ρ/π (E_sun max(0, n·s) V_s + E_refl + E_air):
//! direct sun (V_s: shadowed by an object along s), the reflective caustics E_refl (sunlight
//! reflected by the waves, Fresnel R, no attenuation in air; §5.2), and an ambient sky term
//! E_air = ½ ∫ L_sky cos θ dω (choice: half the sky's horizontal irradiance for every normal —
//! a vertical wall sees half the sky; no occlusion by the objects).
//!
//! **At the surface** (seen from above, normal n toward the eye, view ray d): the eye gets
//! R L_reflected + (1 − R)/n² L_water (radiance leaves the denser medium divided by n²,
//! Nicodemus 1963), with R = Fresnel(−d·n) per band. L_reflected is the object the reflected
//! ray meets above the water, else the sky at the mirrored ray — with the sun's disc in a
//! mirror, or the glitter of sub-grid facets (`above_water::physics::glitter`) when the
//! surface has a slope variance (the glitter is added whether or not an object is in the
//! mirror). L_water is the refracted ray's: the first object or the floor it meets, through
//! the water, else deep water L_w.
//!
//! **Sunlight reaching the surface** is blocked by the objects above it: a surface vertex
//! whose ray toward the sun meets an object lets no light in (its transmittance is 0), so the
//! illumination volumes under an object's shadow are dark.
use glam::Vec3;

use crate::optics::interface::fresnel_reflectance;
use crate::scene::lighting::Lighting;
use crate::scene::{Scene, SurfaceCausticsParams};

pub use crate::water_light::{path_index, BandOptics};

/// What §5 adds to §4's per-band optics.
#[derive(Clone, Debug)]
pub struct Band {
    /// §4's optics of the band: the water, the sun and the ambient light under the surface.
    pub under: BandOptics,
    /// E_air = ½ ∫ L_sky cos θ dω: ambient irradiance on objects above the water.
    pub e_air: f32,
    /// Deep-water radiance just under the surface, L_w (`BandOptics::water_colour(0)`).
    pub water_colour: f32,
}

impl Band {
    /// Every band of `scene` under the light `light`.
    pub fn all(scene: &Scene, light: &Lighting) -> Vec<Band> {
        BandOptics::all(scene, light)
            .into_iter()
            .map(|b| Band {
                e_air: 0.5 * light.sky_integral(b.lambda, |_| 1.0),
                water_colour: b.water_colour(0.0),
                under: b,
            })
            .collect()
    }

    /// Radiance of a Lambertian point under the water at height z (< 0): ρ/π (E + E_a(z)),
    /// E the sun's irradiance on it (E_⊥ max(0, −r·n) V).
    pub fn under_water(&self, albedo: f32, e_sun: f32, z: f32) -> f32 {
        albedo / std::f32::consts::PI * (e_sun + self.under.ambient(z))
    }

    /// Radiance of a Lambertian point above the water: ρ/π (E_sun cos V + E_refl + E_air);
    /// `e_direct` is E_sun max(0, n·s) V_s.
    pub fn above_water(&self, albedo: f32, e_direct: f32, e_reflected: f32) -> f32 {
        albedo / std::f32::consts::PI * (e_direct + e_reflected + self.e_air)
    }

    /// Radiance after a path of `l` metres through the water from a point of radiance `end`.
    pub fn through_water(&self, end: f32, l: f32) -> f32 {
        let t = (-self.under.c * l).exp();
        end * t + self.water_colour * (1.0 - t)
    }

    /// Radiance toward the eye at the surface: R L_reflected + (1 − R)/n² L_water, with
    /// R = Fresnel(cos_i) from air into this band's water.
    pub fn at_surface(&self, cos_i: f32, reflected: f32, water: f32) -> f32 {
        let r = fresnel_reflectance(cos_i, 1.0, self.under.n);
        r * reflected + (1.0 - r) / (self.under.n * self.under.n) * water
    }

    /// Reflectance R(cos_i) from air into this band's water.
    pub fn reflectance(&self, cos_i: f32) -> f32 {
        fresnel_reflectance(cos_i, 1.0, self.under.n)
    }
}

/// Depths closer than this are one plane (metres): a floor this near a sample plane is cut
/// there (at most 0.1 mm off; `planes × spacing` rounded, e.g. 12 × 0.033333 for 0.4 m).
const SAME_PLANE: f32 = 1e-4;

/// The depths at which the illumination volumes are cut, increasing: the sample planes kΔ,
/// k = 1 … planes (the slabs' lower boundaries; the upper boundary of the first slab, depth 0,
/// is the surface itself, the volumes' level 0), and the floor's depth unless a sample plane
/// lies within [`SAME_PLANE`] of it — below the last plane, or between two when the planes reach
/// below the floor. Level i ≥ 1 of the volumes is `depths[i − 1]`.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct IlluminationPlanes {
    /// The depths, metres, increasing.
    pub depths: Vec<f32>,
    /// The level of each slab boundary j = 0 … planes (0: the surface).
    pub stack: Vec<usize>,
    /// The level the floor's image takes its cross-sections from (None: no floor).
    pub floor: Option<usize>,
}

/// The planes of the sample-plane parameters `p` and a floor `floor` metres deep (None: none).
pub(super) fn illumination_planes(p: &SurfaceCausticsParams, floor: Option<f32>) -> IlluminationPlanes {
    let stack: Vec<f32> = (1..=p.planes).map(|k| k as f32 * p.spacing).collect();
    let mut depths = stack.clone();
    let floor = floor.filter(|&d| d > 0.0);
    if let Some(d) = floor {
        if !depths.iter().any(|&q| (q - d).abs() <= SAME_PLANE) {
            depths.push(d);
            depths.sort_by(f32::total_cmp);
        }
    }
    // The level of the plane nearest depth d (d itself, or within SAME_PLANE of it).
    let level = |d: f32| {
        depths
            .iter()
            .enumerate()
            .min_by(|a, b| (a.1 - d).abs().total_cmp(&(b.1 - d).abs()))
            .map(|(i, _)| i + 1)
    };
    IlluminationPlanes {
        stack: std::iter::once(0)
            .chain(stack.iter().filter_map(|&q| level(q)))
            .collect(),
        floor: floor.and_then(level),
        depths,
    }
}

/// Heights of the reflected illumination volumes' planes above the mean surface, metres:
/// (k + 1) δ.
pub(super) fn reflected_heights(p: &SurfaceCausticsParams) -> Vec<f32> {
    (0..p.reflected_planes)
        .map(|k| (k + 1) as f32 * p.reflected_spacing)
        .collect()
}

/// The flat-water refracted sun direction (unit, z < 0), for index `n`.
pub(crate) fn refracted_sun(sun_dir: Vec3, n: f32) -> Vec3 {
    crate::optics::interface::refract(-sun_dir, Vec3::Z, 1.0 / n).unwrap_or(Vec3::NEG_Z)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params(planes: usize, spacing: f32) -> SurfaceCausticsParams {
        SurfaceCausticsParams {
            planes,
            spacing,
            slice_size: 64,
            floor_size: 64,
            reflection_planes: 1,
            reflected_planes: 1,
            reflected_spacing: 0.1,
            shadow_map: 64,
        }
    }

    /// The floor gets its own level below the planes, shares a plane within 0.1 mm (the planes'
    /// depth rounded: 12 × 0.033333 for a 0.4 m floor), and is cut
    /// between two planes when they reach below it; the slabs' boundaries keep their depths.
    #[test]
    fn the_floor_always_has_a_level() {
        let below = illumination_planes(&params(4, 0.05), Some(0.4));
        assert_eq!(below.depths, vec![0.05, 0.1, 0.15, 0.2, 0.4]);
        assert_eq!((below.stack, below.floor), (vec![0, 1, 2, 3, 4], Some(5)));
        let rounded = illumination_planes(&params(12, 0.033333), Some(0.4));
        assert_eq!(rounded.depths.len(), 12, "no second plane 4 µm under the last");
        assert_eq!(rounded.floor, Some(12));
        let between = illumination_planes(&params(7, 0.06), Some(0.4));
        assert_eq!(between.depths.len(), 8);
        assert_eq!(between.depths[6], 0.4);
        assert_eq!(
            (between.stack.clone(), between.floor),
            (vec![0, 1, 2, 3, 4, 5, 6, 8], Some(7))
        );
        for (j, &l) in between.stack.iter().enumerate().skip(1) {
            assert!((between.depths[l - 1] - j as f32 * 0.06).abs() < 1e-6);
        }
        let none = illumination_planes(&params(3, 0.1), None);
        assert_eq!((none.depths.len(), none.floor), (3, None));
    }
}
