//! The pass `dump: sample-plane irradiance` (§4.2, `--dump-caustics`): every volume's
//! cross-section triangle on one sample plane, seen orthographically from above with its
//! corners' horizontal irradiance E_h = Φ T_v e^{−c l_v} / A_h (W m⁻² nm⁻¹) interpolated, added
//! up (`glsl/underwater/plane.{vert,frag}`; overlapping volumes after a focus sum).
use glam::Mat4;

use crate::gl::{Clear, Context, FloatTarget, Geometry, GlError, Pass, PassDesc, Program, RenderState};

crate::uniforms! {
    /// The uniforms of `glsl/underwater/plane.vert`.
    pub(super) struct PlaneUniforms {
        /// World (x, y) → the map's NDC, z → 0.
        pub(super) projection: Mat4,
    }
}

/// The pass's name and thesis step.
const NAMES: (&str, &str) = (
    "dump: sample-plane irradiance",
    "§4.2: the volumes' cross-sections on sample plane k, E_h interpolated, added (orthographic from above)",
);

/// The cross-sections' program.
pub(super) struct PlanePass {
    program: Program<PlaneUniforms>,
}

impl PlanePass {
    /// Compiles the pass's program(s).
    pub(super) fn new(ctx: &Context) -> Result<PlanePass, GlError> {
        Ok(PlanePass {
            program: Program::new(
                ctx,
                crate::glsl!("underwater/plane.vert"),
                crate::glsl!("underwater/plane.frag"),
            )?,
        })
    }

    /// `dump: sample-plane irradiance` into `target` (cleared to 0): the triangles of
    /// `cross_sections` (position, E_h of 4 bands) added.
    pub(super) fn run(
        &self,
        ctx: &Context,
        target: &FloatTarget,
        cross_sections: &Geometry,
        projection: Mat4,
    ) -> Result<(), GlError> {
        let (name, thesis) = NAMES;
        let desc = PassDesc {
            name,
            thesis,
            target,
            clear: Clear {
                color: Some([0.0; 4]),
                ..Clear::NONE
            },
            state: RenderState::ADDITIVE,
        };
        let mut pass = Pass::begin(ctx, desc)?;
        pass.draw(&self.program, cross_sections, &PlaneUniforms { projection }, 1)?;
        pass.end()
    }
}
