//! Uniforms many programs share: the camera of `glsl/common/camera.glsl` and the light at the
//! surface of `glsl/common/surface_light.glsl`, with the sky's lat-long texture.
use crate::gl::{Context, GlError};

/// The light at the surface for one band group (four bands), as `glsl/common/surface_light.glsl`
/// takes it ([`SurfaceLight::typed`]).
pub struct SurfaceLight<'a> {
    /// Refractive index of water per band.
    pub n: [f32; 4],
    /// Radiance inside the sun's disc per band, W m⁻² sr⁻¹ nm⁻¹.
    pub sun_radiance: [f32; 4],
    /// Solar irradiance perpendicular to the rays per band, W m⁻² nm⁻¹.
    pub sun_irradiance: [f32; 4],
    /// The lat-long sky texture of the group.
    pub sky: &'a crate::gl::Texture2d,
}

impl<'a> SurfaceLight<'a> {}

/// Size of the lat-long sky textures (upper hemisphere), texels.
pub const SKY_TEXTURE: [usize; 2] = [512, 128];

/// The sky of four bands as the lat-long texture `glsl/common/surface_light.glsl` samples
/// (`Lighting::sky_texture`; linear filtering, repeating in azimuth).
pub fn sky_texture(
    ctx: &Context,
    light: &crate::scene::lighting::Lighting,
    lambdas: &[f32],
) -> Result<crate::gl::Texture2d, GlError> {
    let data = light.sky_texture(lambdas, SKY_TEXTURE[0], SKY_TEXTURE[1]);
    let sampling = crate::gl::objects::Sampling {
        linear: true,
        repeat_s: true,
    };
    crate::gl::Texture2d::new(
        ctx,
        SKY_TEXTURE[0],
        SKY_TEXTURE[1],
        crate::gl::TextureFormat::Rgba32f,
        sampling,
        Some(&data),
    )
}

crate::uniforms! {
    /// The uniforms of `glsl/common/camera.glsl`: the camera frame (metres, unit vectors) and
    /// the target size in pixels. A field of every program that includes it.
    pub struct Camera {
        /// Target size, pixels.
        pub viewport: [f32; 2],
        /// Eye position, metres.
        pub cam_pos: [f32; 3],
        /// Unit viewing direction.
        pub cam_forward: [f32; 3],
        /// Unit right vector of the image plane.
        pub cam_right: [f32; 3],
        /// Unit up vector of the image plane.
        pub cam_up: [f32; 3],
        /// Half extents of the image plane at unit distance (perspective) or in metres (orthographic).
        pub cam_half: [f32; 2],
        /// 1 for an orthographic camera, 0 for a perspective one.
        pub cam_ortho: i32,
    }
}

impl Camera {
    /// The camera frame `f` on a `w` × `h` pixel target.
    pub fn new(f: &crate::scene::camera::CameraFrame, w: usize, h: usize) -> Camera {
        Camera {
            viewport: [w as f32, h as f32],
            cam_pos: f.position.to_array(),
            cam_forward: f.forward.to_array(),
            cam_right: f.right.to_array(),
            cam_up: f.up.to_array(),
            cam_half: f.half,
            cam_ortho: f.orthographic as i32,
        }
    }
}

crate::uniforms! {
    /// The uniforms of `glsl/common/surface_light.glsl` for one band group (four bands).
    pub struct SurfaceLightUniforms<'a> {
        /// Refractive index of water per band.
        pub n_water: [f32; 4],
        /// Unit direction toward the sun.
        pub sun_dir: [f32; 3],
        /// Radiance inside the sun's disc per band, W m⁻² sr⁻¹ nm⁻¹.
        pub sun_radiance: [f32; 4],
        /// Cosine of the sun's angular radius.
        pub sun_cos_radius: f32,
        /// Solar irradiance perpendicular to the rays per band, W m⁻² nm⁻¹.
        pub sun_irradiance: [f32; 4],
        /// Variance of the surface's sub-grid slopes (Cox–Munk), dimensionless.
        pub slope_variance: f32,
        /// The group's lat-long sky texture ([`sky_texture`]).
        pub sky: &'a crate::gl::Texture2d,
    }
}

impl<'a> SurfaceLight<'a> {
    /// The light as [`SurfaceLightUniforms`], with the surface's sub-grid slope variance.
    pub fn typed(&self, light: &crate::scene::lighting::Lighting, slope_variance: f32) -> SurfaceLightUniforms<'a> {
        SurfaceLightUniforms {
            n_water: self.n,
            sun_dir: light.sun_dir.to_array(),
            sun_radiance: self.sun_radiance,
            sun_cos_radius: light.sun_cos_radius(),
            sun_irradiance: self.sun_irradiance,
            slope_variance,
            sky: self.sky,
        }
    }
}
