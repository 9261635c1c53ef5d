//! The foundation view's two passes of one program, `glsl/above_water/shade.{vert,frag}`, per
//! group of four bands ([`super::physics`] has the equations):
//!
//! 1. `sea beyond the mesh + sky`: a full-screen pass shading the plane z = 0 beyond the
//!    surface grid (or the sky where the ray goes up);
//! 2. `surface mesh`: the grid mesh of the height field, depth-tested, overwriting pass 1
//!    where it covers the image, with the vertex normals interpolated.
//!
//! Both shade L = R (L_sky(r) + L_sun(r)) + (1 − R)/n² L_bottom e^{−c s} (R Fresnel at the
//! normal, r the reflected ray, s the refracted path to the bottom; W m⁻² sr⁻¹ nm⁻¹).
use glam::Mat4;

use crate::gl::{Clear, Context, FloatTarget, Geometry, GlError, Pass, PassDesc, Program, RenderState};
use crate::kit::{Camera, SurfaceLightUniforms};

crate::uniforms! {
    /// The uniforms of `glsl/above_water/shade.vert` + `shade.frag`.
    pub(super) struct ShadeUniforms<'a> {
        /// The eye (`glsl/common/camera.glsl`).
        pub(super) camera: Camera,
        /// The light at the surface (`glsl/common/surface_light.glsl`).
        pub(super) light: SurfaceLightUniforms<'a>,
        /// World → clip, column-major (the mesh pass).
        pub(super) view_projection: Mat4,
        /// 1 for the mesh pass, 0 for the full-screen pass (set by the pass).
        pub(super) from_mesh: i32,
        /// The band-mean index, for the refracted ray's direction.
        pub(super) n_path: f32,
        /// Beam attenuation c = a + b per band, m⁻¹.
        pub(super) attenuation: [f32; 4],
        /// Lambertian bottom radiance per band (ρ/π E), W m⁻² sr⁻¹ nm⁻¹.
        pub(super) bottom_radiance: [f32; 4],
        /// Depth of the flat bottom, metres (≤ 0: infinitely deep).
        pub(super) bottom_depth: f32,
        /// 1 where sand ripples modulate the bottom's albedo.
        pub(super) bottom_pattern: i32,
    }
}

/// Pass 1's name and thesis step.
const BEYOND: (&str, &str) = (
    "sea beyond the mesh + sky",
    "foundation: Fresnel reflection of sun and sky, refracted bottom view (plane z = 0 beyond the surface grid)",
);

/// Pass 2's name and thesis step.
const MESH: (&str, &str) = (
    "surface mesh",
    "foundation: the water surface as a grid triangle mesh (thesis §4.1), Fresnel reflection and refraction per fragment",
);

/// The program of both passes, and the full-screen quad of pass 1.
pub(super) struct Shade {
    program: Program<ShadeUniforms<'static>>,
    quad: Geometry,
}

impl Shade {
    /// Compiles the pass's program(s).
    pub(super) fn new(ctx: &Context) -> Result<Shade, GlError> {
        Ok(Shade {
            program: Program::new(
                ctx,
                crate::glsl!("above_water/shade.vert"),
                crate::glsl!("above_water/shade.frag").with_libraries(&[
                    crate::glsl!("common/camera.glsl"),
                    crate::glsl!("common/surface_light.glsl"),
                ]),
            )?,
            quad: Geometry::fullscreen_quad(ctx)?,
        })
    }

    /// Pass 1, `sea beyond the mesh + sky`, into `target` (cleared, overwritten).
    pub(super) fn beyond_mesh(
        &self,
        ctx: &Context,
        target: &FloatTarget,
        u: &mut ShadeUniforms,
    ) -> Result<(), GlError> {
        u.from_mesh = 0;
        self.run(ctx, BEYOND, target, (Clear::ALL, RenderState::OVERWRITE), &self.quad, u)
    }

    /// Pass 2, `surface mesh`: `mesh` depth-tested over pass 1 in `target`.
    pub(super) fn mesh(
        &self,
        ctx: &Context,
        target: &FloatTarget,
        mesh: &Geometry,
        u: &mut ShadeUniforms,
    ) -> Result<(), GlError> {
        u.from_mesh = 1;
        self.run(ctx, MESH, target, (Clear::NONE, RenderState::OPAQUE_DEPTH), mesh, u)
    }

    fn run(
        &self,
        ctx: &Context,
        (name, thesis): (&str, &str),
        target: &FloatTarget,
        (clear, state): (Clear, RenderState),
        geometry: &Geometry,
        u: &ShadeUniforms,
    ) -> Result<(), GlError> {
        let desc = PassDesc {
            name,
            thesis,
            target,
            clear,
            state,
        };
        let mut pass = Pass::begin(ctx, desc)?;
        pass.draw(&self.program, geometry, u, 1)?;
        pass.end()
    }
}
