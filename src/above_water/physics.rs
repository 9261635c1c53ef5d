//! The foundation scene's physics per wavelength band, shared by the GPU pass (as uniforms)
//! and the CPU reference (directly).
//!
//! Down-welling light on a flat bottom at depth D under the *mean* (flat) surface — the
//! focusing of light by waves (caustics) is §4/§5's subject, not this scene's:
//!   E_sun,b = E_sun cos θ_s T(θ_s) exp(−c D / cos θ_s′)                 (θ_s′: refracted sun)
//!   E_sky,b = ∫_sky L_sky(ω) T(θ) exp(−c D / cos θ′) cos θ dω
//! (irradiance is flux per area and flux crosses the interface times T, so no n² here).
//! Lambertian bottom radiance L_b = ρ/π (E_sun,b + E_sky,b). Beer–Lambert uses c = a + b: light
//! scattered out of the beam is lost here; §3 adds the in-scattered light back.
use crate::optics::interface::fresnel_reflectance;
use crate::scene::lighting::Lighting;
use crate::scene::{Bottom, Scene};

/// Everything the shading needs at one wavelength.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BandOptics {
    /// Wavelength, nm.
    pub lambda: f32,
    /// Refractive index of the water.
    pub n: f32,
    /// Attenuation c = a + b, m⁻¹.
    pub c: f32,
    /// Radiance inside the sun's disc, W m⁻² sr⁻¹ nm⁻¹.
    pub sun_radiance: f32,
    /// Solar irradiance perpendicular to the rays (for glitter from sub-grid facets), W m⁻² nm⁻¹.
    pub sun_irradiance: f32,
    /// Lambertian bottom radiance (before the albedo pattern), 0 for infinite depth,
    /// W m⁻² sr⁻¹ nm⁻¹.
    pub bottom_radiance: f32,
}

/// Transmittance into water (air side) at zenith angle θ of the incoming light.
fn transmittance_in(theta: f32, n: f32) -> f32 {
    1.0 - fresnel_reflectance(theta.cos(), 1.0, n)
}

/// cos of the refracted angle for light entering at zenith angle θ.
fn cos_refracted(theta: f32, n: f32) -> f32 {
    let s = theta.sin() / n;
    (1.0 - s * s).max(0.0).sqrt()
}

impl BandOptics {
    /// The optics at wavelength `lambda` (nm) of `scene` under `light`.
    pub fn new(scene: &Scene, light: &Lighting, lambda: f32) -> BandOptics {
        let n = scene.water.index(lambda);
        let c = scene.water.model.iop(lambda).c();
        let bottom_radiance = match &scene.bottom {
            Bottom::Infinite | Bottom::Slope { .. } | Bottom::HeightMap { .. } => 0.0,
            Bottom::Constant { depth, albedo, .. } => {
                let th = scene.sun.zenith;
                let e_sun = light.sun_irradiance(lambda)
                    * th.cos()
                    * transmittance_in(th, n)
                    * (-c * depth / cos_refracted(th, n)).exp();
                let e_sky = light.sky_integral(lambda, |t| {
                    transmittance_in(t, n) * (-c * depth / cos_refracted(t, n)).exp()
                });
                albedo.at(lambda) / std::f32::consts::PI * (e_sun + e_sky)
            }
        };
        BandOptics {
            lambda,
            n,
            c,
            sun_radiance: light.sun_radiance(lambda),
            sun_irradiance: light.sun_irradiance(lambda),
            bottom_radiance,
        }
    }

    /// For every band of the scene.
    pub fn all(scene: &Scene, light: &Lighting) -> Vec<BandOptics> {
        scene
            .bands
            .centres
            .iter()
            .map(|&l| BandOptics::new(scene, light, l))
            .collect()
    }
}

/// Sun glitter from sub-grid facets with a Gaussian (Beckmann) slope distribution of
/// variance σ² about the mesh normal n (Cox & Munk 1954 measured such slopes on the sea):
/// L = E_sun F(v·h) D(h) / (4 n·v), D(h) = exp(−tan²θ_h/σ²) / (π σ² cos⁴θ_h) (∫ D cos θ_h dω = 1;
/// facet shadowing neglected). Mirrored in `glsl/above_water/shade.frag`.
pub fn glitter(v: glam::Vec3, n: glam::Vec3, sun: glam::Vec3, sigma2: f32, e_sun: f32, n_water: f32) -> f32 {
    let (cos_s, cos_v) = (n.dot(sun), n.dot(v));
    if cos_s <= 0.0 || cos_v <= 0.0 {
        return 0.0;
    }
    let h = (v + sun).normalize();
    let ch = h.dot(n);
    if ch <= 0.0 {
        return 0.0;
    }
    let c2 = ch * ch;
    let d = (-(1.0 - c2) / (c2 * sigma2)).exp() / (std::f32::consts::PI * sigma2 * c2 * c2);
    e_sun * fresnel_reflectance(v.dot(h), 1.0, n_water) * d / (4.0 * cos_v)
}

/// The index used for the refracted ray's direction: the mean over the bands (dispersion
/// moves the refracted ray by < 0.3° across 400–700 nm; Fresnel uses each band's own index).
pub fn path_index(bands: &[BandOptics]) -> f32 {
    bands.iter().map(|b| b.n).sum::<f32>() / bands.len().max(1) as f32
}
