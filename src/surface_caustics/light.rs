//! The light of a §5 scene as the programs take it, per group of four bands
//! ([`crate::kit::band_groups`]): the sky's lat-long texture and the per-band values packed
//! as `vec4`s.
use super::model::{path_index, Band};
use crate::gl::{Context, GlError, Texture2d};
use crate::kit::{band_groups, pack, sky_texture, SurfaceLight, SurfaceLightUniforms};
use crate::scene::lighting::Lighting;
use crate::scene::Scene;

/// What the light of a scene depends on: rebuilt when one of these changes.
pub(super) fn same_light(a: &Scene, b: &Scene) -> bool {
    a.sun == b.sun && a.sky == b.sky && a.water == b.water && a.bottom == b.bottom && a.bands == b.bands
}

/// The sun, sky and water of a scene, per band and per band group.
pub(super) struct SceneLight {
    pub lighting: Lighting,
    /// Per band its optics ([`Band::all`]).
    pub bands: Vec<Band>,
    /// The band-mean index of refraction the paths are traced with ([`path_index`]).
    pub n_path: f32,
    pub groups: Vec<BandGroup>,
}

impl SceneLight {
    /// The light of `scene`, its sky textures uploaded.
    pub(super) fn new(ctx: &Context, scene: &Scene) -> Result<SceneLight, GlError> {
        let lighting = Lighting::new(scene);
        let bands = Band::all(scene, &lighting);
        let under: Vec<_> = bands.iter().map(|b| b.under.clone()).collect();
        let groups = band_groups(&scene.bands)
            .iter()
            .enumerate()
            .map(|(g, lambdas)| BandGroup::new(ctx, &lighting, &bands, g, lambdas))
            .collect::<Result<_, _>>()?;
        Ok(SceneLight {
            n_path: path_index(&under),
            lighting,
            bands,
            groups,
        })
    }
}

/// One band group's light: per band (the four channels of each `vec4`) the values the
/// programs take, and the group's sky texture.
pub(super) struct BandGroup {
    /// The sky's lat-long texture of the group ([`sky_texture`]).
    pub sky: Texture2d,
    /// Refractive index of the water.
    pub n: [f32; 4],
    /// Beam attenuation c, m⁻¹.
    pub c: [f32; 4],
    /// Diffuse attenuation K of the ambient light, m⁻¹.
    pub k_d: [f32; 4],
    /// Solar irradiance perpendicular to the rays, W m⁻² nm⁻¹.
    pub e_sun: [f32; 4],
    /// Ambient irradiance on objects above the water, W m⁻² nm⁻¹ ([`Band::e_air`]).
    pub e_air: [f32; 4],
    /// Radiance inside the sun's disc, W m⁻² sr⁻¹ nm⁻¹.
    pub sun_radiance: [f32; 4],
    /// Ambient irradiance just under the surface E_a0, W m⁻² nm⁻¹.
    pub ambient0: [f32; 4],
    /// Deep-water radiance just under the surface L_w, W m⁻² sr⁻¹ nm⁻¹.
    pub water_colour: [f32; 4],
    /// The floor's albedo.
    pub floor_albedo: [f32; 4],
}

impl BandGroup {
    /// Group `g` (wavelengths `lambdas`, nm) of `bands`.
    fn new(ctx: &Context, light: &Lighting, bands: &[Band], g: usize, lambdas: &[f32]) -> Result<BandGroup, GlError> {
        Ok(BandGroup {
            sky: sky_texture(ctx, light, lambdas)?,
            n: pack(bands, g, |b| b.under.n),
            c: pack(bands, g, |b| b.under.c),
            k_d: pack(bands, g, |b| b.under.k_d),
            e_sun: pack(bands, g, |b| b.under.e_sun),
            e_air: pack(bands, g, |b| b.e_air),
            sun_radiance: pack(bands, g, |b| light.sun_radiance(b.under.lambda)),
            ambient0: pack(bands, g, |b| b.under.e_amb0),
            water_colour: pack(bands, g, |b| b.water_colour),
            floor_albedo: pack(bands, g, |b| b.under.floor_albedo),
        })
    }

    /// The group's light at the surface (`glsl/common/surface_light.glsl`), with the
    /// surface's sub-grid slope variance.
    pub(super) fn surface_light<'a>(&'a self, light: &Lighting, slope_variance: f32) -> SurfaceLightUniforms<'a> {
        SurfaceLight {
            n: self.n,
            sun_radiance: self.sun_radiance,
            sun_irradiance: self.e_sun,
            sky: &self.sky,
        }
        .typed(light, slope_variance)
    }
}
