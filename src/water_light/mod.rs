//! What §4 (under water) and §5 (caustics from above) share: the scene model of §4 per band
//! ([`BandOptics`], used by the GPU passes as uniforms and vertex data and by the CPU
//! reference `reference::underwater` directly), the shadow map's frame ([`ShadowFrame`]),
//! figure 7's stencil caustics ([`caustics`], with its pass unit [`caustics::StencilCaustics`])
//! and the culling and batching of the sub-volumes ([`cull`]). Shaders in `glsl/water_light/`.
//!
//! **Direct sunlight** under the waves is the illumination volumes' flux-conserving irradiance
//! (`illumination`): E_⊥ at the volume vertices, so a surface with unit normal n facing the
//! light receives E = E_⊥ max(0, −r·n) (r the refracted ray direction), and a Lambertian
//! surface of albedo ρ returns ρ/π E (the caustic). Only the surface mesh's extent is lit.
//!
//! **Ambient light (choice; the thesis's scenes are lit by the sun only).** The sky enters
//! through the mean surface with irradiance E_a0 = ∫ L_sky T(θ) cos θ dω on a horizontal plane
//! just below it, and is treated as an isotropic radiance field L_a(z) = E_a0 e^{−K z}/π at
//! depth z, with the diffuse attenuation K = a + b_b (Kirk 1994's first-order estimate; no
//! multiple scattering beyond that). A surface point gets ρ/π E_a0 e^{−K z}.
//!
//! **Along a viewing ray** of length d from the eye: L_eye = L_end e^{−c d} + L_w (1 − e^{−c d})
//! where L_w = (2 b_b / c) L_a(z_eye) is the in-scattered ambient — distant things fade to the
//! water colour L_w. (An isotropic field would give b L_a per metre, but the phase functions of
//! sea water are strongly forward-peaked, so a downwelling field scatters little toward a
//! horizontal or upward-looking ray: the scattering past 90°, b_b, doubled for the side lobes,
//! is the share used — a deliberately crude closure, the same in the GPU and the reference.)
//! The sun's in-scattering is the light shafts (§4.1), added separately.
//!
//! **The surface from below.** A viewing ray meeting the surface (normal n, up) at cos θ_w =
//! d·n refracts into air when sin θ_w < 1/n (Snell's window, a cone of half-angle
//! asin(1/n) ≈ 48.6° about the normal) and carries L_air T n² (radiance gains n² entering the
//! denser medium, Nicodemus 1963) plus R L_w; outside it is totally reflected: L_w.
use glam::Vec3;

use crate::optics::interface::{fresnel_reflectance, refract};
use crate::optics::water::Iop;
use crate::scene::lighting::Lighting;
use crate::scene::Scene;

mod batch;
pub mod caustics;
pub mod cull;
mod hull;
mod shadow;
mod stencil;

pub use shadow::ShadowFrame;

/// Everything the under-water view needs at one wavelength.
#[derive(Clone, Debug)]
pub struct BandOptics {
    /// Wavelength, nm.
    pub lambda: f32,
    /// Refractive index of the water.
    pub n: f32,
    /// The water's inherent optical properties (absorption, scattering, phase function).
    pub iop: Iop,
    /// Beam attenuation c = a + b, m⁻¹.
    pub c: f32,
    /// Diffuse attenuation of the ambient light K = a + b_b, m⁻¹.
    pub k_d: f32,
    /// Sun irradiance perpendicular to its rays, above the water, W m⁻² nm⁻¹.
    pub e_sun: f32,
    /// Ambient (sky) irradiance just below the mean surface, E_a0, W m⁻² nm⁻¹.
    pub e_amb0: f32,
    /// Floor albedo (0 without a floor).
    pub floor_albedo: f32,
}

impl BandOptics {
    /// The optics of every band of `scene` under `light`.
    pub fn all(scene: &Scene, light: &Lighting) -> Vec<BandOptics> {
        scene
            .bands
            .centres
            .iter()
            .map(|&lambda| {
                let n = scene.water.index(lambda);
                let iop = scene.water.model.iop(lambda);
                let e_amb0 = light.sky_integral(lambda, |t| 1.0 - fresnel_reflectance(t.cos(), 1.0, n));
                BandOptics {
                    lambda,
                    n,
                    c: iop.c(),
                    k_d: iop.a + iop.backscattering(),
                    e_sun: light.sun_irradiance(lambda),
                    e_amb0,
                    floor_albedo: scene.bottom.material().map_or(0.0, |(a, _)| a.at(lambda)),
                    iop,
                }
            })
            .collect()
    }

    /// Ambient irradiance on a surface at height z (< 0, metres): E_a0 e^{−K |z|}, W m⁻² nm⁻¹.
    pub fn ambient(&self, z: f32) -> f32 {
        self.e_amb0 * (-self.k_d * z.min(0.0).abs()).exp()
    }

    /// The water colour seen from the eye at height z (metres): L_w = (2 b_b / c) E_a(z)/π,
    /// W m⁻² sr⁻¹ nm⁻¹.
    pub fn water_colour(&self, z_eye: f32) -> f32 {
        if self.c > 0.0 {
            2.0 * self.iop.backscattering() / self.c * self.ambient(z_eye) / std::f32::consts::PI
        } else {
            0.0
        }
    }

    /// Radiance just below the surface toward the eye, for a viewing ray `dir` (going up) at a
    /// surface point with unit normal `n` (z > 0); `sky(ω)` is the radiance above the water.
    /// The refracted direction uses `n_path` (see [`path_index`]), Fresnel this band's index.
    /// Mirrored in `glsl/underwater/surface.frag`.
    pub fn from_below(&self, dir: Vec3, n: Vec3, n_path: f32, water_colour: f32, sky: impl Fn(Vec3) -> f32) -> f32 {
        let cos_w = dir.dot(n).abs();
        let r = fresnel_reflectance(cos_w, self.n, 1.0);
        if r >= 1.0 {
            return water_colour; // total internal reflection
        }
        let n_facing = if dir.dot(n) > 0.0 { -n } else { n };
        match refract(dir, n_facing, n_path) {
            Some(t) if t.z > 0.0 => (1.0 - r) * self.n * self.n * sky(t) + r * water_colour,
            _ => water_colour,
        }
    }
}

/// The band-mean index, for ray directions (dispersion bends rays by < 0.3° over 400–700 nm).
pub fn path_index(bands: &[BandOptics]) -> f32 {
    bands.iter().map(|b| b.n).sum::<f32>() / bands.len().max(1) as f32
}
