//! Map arithmetic on the float accumulation target by blending, as the thesis does it:
//! `add` draws a texture (times a scale) onto the target with blend (ONE, ONE); `multiply`
//! draws it with (DST_COLOR, ZERO). Both are full-screen passes of `glsl/common/map.frag`.
use super::objects::{Geometry, Texture2d};
use super::pass::{Clear, Pass, PassDesc};
use super::program::Program;
use super::state::{Blend, RenderState};
use super::target::FloatTarget;
use super::{Context, GlError};

crate::uniforms! {
    /// The uniforms of `glsl/common/map.frag`.
    pub struct MapUniforms<'a> {
        /// The map drawn onto the target.
        pub map: &'a Texture2d,
        /// Per-channel factor applied to the map.
        pub scale: [f32; 4],
    }
}

/// The map arithmetic's program and full-screen quad (see the module doc).
pub struct Accumulator {
    program: Program<MapUniforms<'static>>,
    quad: Geometry,
}

impl Accumulator {
    /// Compiles `glsl/common/map.frag`.
    pub fn new(ctx: &Context) -> Result<Accumulator, GlError> {
        let program = Program::new(
            ctx,
            crate::glsl!("common/fullscreen.vert"),
            crate::glsl!("common/map.frag"),
        )?;
        Ok(Accumulator {
            program,
            quad: Geometry::fullscreen_quad(ctx)?,
        })
    }

    fn run(
        &self,
        ctx: &Context,
        target: &FloatTarget,
        map: &Texture2d,
        scale: [f32; 4],
        blend: Option<Blend>,
        (name, thesis): (&str, &str),
    ) -> Result<(), GlError> {
        let mut pass = Pass::begin(
            ctx,
            PassDesc {
                name,
                thesis,
                target,
                clear: Clear::NONE,
                state: RenderState {
                    blend,
                    ..RenderState::OVERWRITE
                },
            },
        )?;
        pass.draw(&self.program, &self.quad, &MapUniforms { map, scale }, 1)?;
        pass.end()
    }

    /// target += scale · map
    pub fn add(
        &self,
        ctx: &Context,
        target: &FloatTarget,
        map: &Texture2d,
        scale: [f32; 4],
        thesis: &str,
    ) -> Result<(), GlError> {
        self.run(
            ctx,
            target,
            map,
            scale,
            Some(Blend::ADD),
            ("accumulate (add map)", thesis),
        )
    }

    /// target *= scale · map
    pub fn multiply(
        &self,
        ctx: &Context,
        target: &FloatTarget,
        map: &Texture2d,
        scale: [f32; 4],
        thesis: &str,
    ) -> Result<(), GlError> {
        self.run(
            ctx,
            target,
            map,
            scale,
            Some(Blend::MULTIPLY),
            ("multiply (map by blending)", thesis),
        )
    }

    /// target = scale · map
    pub fn copy(
        &self,
        ctx: &Context,
        target: &FloatTarget,
        map: &Texture2d,
        scale: [f32; 4],
        thesis: &str,
    ) -> Result<(), GlError> {
        self.run(ctx, target, map, scale, None, ("copy map", thesis))
    }
}
