//! The pass `surface from below` (§4): the water surface mesh seen from under it,
//! `glsl/underwater/surface.{vert,frag}` (mirroring `water_light::BandOptics::from_below`). A
//! viewing ray meeting the surface (unit normal n) at cos θ_w = |d·n| inside Snell's window
//! refracts into the sky and carries (1 − R) n² L_sky(t) + R L_w; outside it is totally
//! reflected, L_w; either attenuated toward the eye over the distance t,
//!     L = L_surface e^{−c t} + L_w (1 − e^{−c t}).
//! Where the mesh is not seen the target keeps its clear, the water colour L_w. The pass also
//! clears the depth that the mesh is drawn against.
use glam::Mat4;

use crate::gl::{Clear, Context, FloatTarget, Geometry, GlError, Pass, PassDesc, Program, RenderState, Texture2d};
use crate::kit::Camera;

crate::uniforms! {
    /// The uniforms of `glsl/underwater/surface.vert` + `surface.frag`. Of
    /// `glsl/common/surface_light.glsl` only the sky's and the sun's (the glitter's are unused
    /// from below, and the linker drops them).
    pub(super) struct SurfaceUniforms<'a> {
        /// The eye.
        pub(super) camera: Camera,
        /// World → clip, column-major.
        pub(super) view_projection: Mat4,
        /// The band-mean index, for the refracted ray's direction.
        pub(super) n_path: f32,
        /// Beam attenuation c per band, m⁻¹.
        pub(super) attenuation: [f32; 4],
        /// The water colour L_w per band, W m⁻² sr⁻¹ nm⁻¹.
        pub(super) water_colour: [f32; 4],
        /// Refractive index per band (Fresnel).
        pub(super) n_water: [f32; 4],
        /// Unit direction toward the sun.
        pub(super) sun_dir: [f32; 3],
        /// Radiance inside the sun's disc per band, W m⁻² sr⁻¹ nm⁻¹.
        pub(super) sun_radiance: [f32; 4],
        /// Cosine of the sun's angular radius.
        pub(super) sun_cos_radius: f32,
        /// The group's lat-long sky texture (`kit::sky_texture`).
        pub(super) sky: &'a Texture2d,
    }
}

/// The pass's name and thesis step.
const NAMES: (&str, &str) = (
    "surface from below",
    "§4: Snell's window (sky x T x n^2) and total internal reflection, attenuated toward the eye",
);

/// The surface seen from below.
pub(super) struct SurfaceFromBelow {
    program: Program<SurfaceUniforms<'static>>,
}

impl SurfaceFromBelow {
    /// Compiles the pass's program(s).
    pub(super) fn new(ctx: &Context) -> Result<SurfaceFromBelow, GlError> {
        Ok(SurfaceFromBelow {
            program: Program::new(
                ctx,
                crate::glsl!("underwater/surface.vert"),
                crate::glsl!("underwater/surface.frag").with_libraries(&[
                    crate::glsl!("common/camera.glsl"),
                    crate::glsl!("common/surface_light.glsl"),
                ]),
            )?,
        })
    }

    /// `surface from below` into `target`, cleared to `u.water_colour`: the mesh `surface`
    /// (None: the clear alone, for an image without the ambient light).
    pub(super) fn run(
        &self,
        ctx: &Context,
        target: &FloatTarget,
        surface: Option<&Geometry>,
        u: &SurfaceUniforms,
    ) -> Result<(), GlError> {
        let clear = Clear {
            color: Some(u.water_colour),
            depth: Some(1.0),
            stencil: Some(0),
        };
        let (name, thesis) = NAMES;
        let desc = PassDesc {
            name,
            thesis,
            target,
            clear,
            state: RenderState::OPAQUE_DEPTH,
        };
        let mut pass = Pass::begin(ctx, desc)?;
        if let Some(g) = surface {
            pass.draw(&self.program, g, u, 1)?;
        }
        pass.end()
    }
}
