//! The passes `objects and floor` (§4) and the shafts added (§4.1): a full-screen pass of
//! `glsl/underwater/composite.frag` over the objects and floor of the G-buffer,
//!     L = ρ/π (E_caustic + E_a0 e^{−K |z|}) e^{−c t} + L_w (1 − e^{−c t}),
//! (ρ the albedo, t the distance along the viewing ray, z the point's height; W m⁻² sr⁻¹ nm⁻¹)
//! over what `surface from below` left, then the shafts' radiance added to the image
//! (`gl::Accumulator`, blend ONE, ONE).
use crate::gl::{
    Accumulator, Clear, Context, FloatTarget, Geometry, GlError, Pass, PassDesc, Program, RenderState, Texture2d,
};
use crate::kit::Camera;

crate::uniforms! {
    /// The uniforms of `glsl/underwater/composite.frag`.
    pub(super) struct CompositeUniforms<'a> {
        /// The eye.
        pub(super) camera: Camera,
        /// The G-buffer: normal (xyz) and distance t (w, metres; 0: no object or floor).
        pub(super) gbuffer: &'a Texture2d,
        /// The albedo per band.
        pub(super) albedo_map: &'a Texture2d,
        /// The caustic irradiance per band, W m⁻² nm⁻¹.
        pub(super) irradiance_map: &'a Texture2d,
        /// Beam attenuation c per band, m⁻¹.
        pub(super) attenuation: [f32; 4],
        /// The water colour L_w per band, W m⁻² sr⁻¹ nm⁻¹.
        pub(super) water_colour: [f32; 4],
        /// Ambient irradiance just below the surface E_a0 per band, W m⁻² nm⁻¹.
        pub(super) ambient0: [f32; 4],
        /// Diffuse attenuation K per band, m⁻¹.
        pub(super) k_d: [f32; 4],
    }
}

/// The pass's name and thesis step.
const NAMES: (&str, &str) = (
    "objects and floor",
    "§4: rho/pi (E_caustic + E_ambient) exp(-c t) + water colour (1 - exp(-c t))",
);

/// The objects and floor, then the shafts added.
pub(super) struct Composite {
    program: Program<CompositeUniforms<'static>>,
    quad: Geometry,
    accum: Accumulator,
}

impl Composite {
    /// Compiles the pass's program(s).
    pub(super) fn new(ctx: &Context) -> Result<Composite, GlError> {
        Ok(Composite {
            program: Program::new(
                ctx,
                crate::glsl!("common/fullscreen.vert"),
                crate::glsl!("underwater/composite.frag").with_libraries(&[crate::glsl!("common/camera.glsl")]),
            )?,
            quad: Geometry::fullscreen_quad(ctx)?,
            accum: Accumulator::new(ctx)?,
        })
    }

    /// `objects and floor` into `target` (overwriting where an object or the floor is seen),
    /// then `shafts` added to it.
    pub(super) fn run(
        &self,
        ctx: &Context,
        target: &FloatTarget,
        u: &CompositeUniforms,
        shafts: &Texture2d,
    ) -> Result<(), GlError> {
        let (name, thesis) = NAMES;
        let desc = PassDesc {
            name,
            thesis,
            target,
            clear: Clear::NONE,
            state: RenderState::OVERWRITE,
        };
        let mut pass = Pass::begin(ctx, desc)?;
        pass.draw(&self.program, &self.quad, u, 1)?;
        pass.end()?;
        self.accum.add(
            ctx,
            target,
            shafts,
            [1.0; 4],
            "§4.1: the light shafts added to the image",
        )
    }
}
