//! The pass `shafts: tetrahedra` (§4.1): every drawn tetrahedron's faces, back faces adding
//! +F(t) and front faces −F(t) (`super`'s module docs), into the shafts' target cleared to 0,
//! by two programs: `glsl/underwater/shafts.*` for the faces of one tetrahedron and
//! `shafts_pair.*` for a face between two sub-volumes drawn once (both with
//! `shafts_common.glsl`).
use glam::Mat4;

use super::TetraGeometry;
use crate::gl::{Clear, Context, FloatTarget, GlError, Pass, PassDesc, Program, RenderState, Texture2d};
use crate::kit::Camera;

crate::uniforms! {
    /// The uniforms of both programs.
    pub(in crate::underwater) struct ShaftsUniforms<'a> {
        /// The eye (the fragment's viewing ray).
        pub(in crate::underwater) camera: Camera,
        /// World → clip, column-major.
        pub(in crate::underwater) view_projection: Mat4,
        /// The G-buffer: the scene's distance t_s along each pixel's ray in w (metres; 0: none).
        pub(in crate::underwater) gbuffer: &'a Texture2d,
        /// β(α) of the group's bands (`phase_table`), m⁻¹ sr⁻¹.
        pub(in crate::underwater) phase_table: &'a Texture2d,
        /// 1: β at the vertices (already in Q); 0: β per fragment from the table.
        pub(in crate::underwater) phase_at: i32,
    }
}

/// Additive blending, no depth test, no culling: the faces' ±F sum per pixel.
const STATE: RenderState = RenderState::ADDITIVE;

/// The pass's name and thesis step.
const NAMES: (&str, &str) = (
    "shafts: tetrahedra",
    "§4.1: tetrahedra of the sub-volumes, vertex radiance interpolated; back faces +F(t), front faces -F(t) give the integral over each chord (additive)",
);

/// The shafts' two programs.
pub(in crate::underwater) struct ShaftPasses {
    /// Faces of one tetrahedron.
    single: Program<ShaftsUniforms<'static>>,
    /// Faces between two neighbouring sub-volumes, with both tetrahedra's attributes.
    pairs: Program<ShaftsUniforms<'static>>,
}

impl ShaftPasses {
    /// Compiles the pass's program(s).
    pub(in crate::underwater) fn new(ctx: &Context) -> Result<ShaftPasses, GlError> {
        let cam = crate::glsl!("common/camera.glsl");
        let common = crate::glsl!("underwater/shafts_common.glsl");
        Ok(ShaftPasses {
            single: Program::new(
                ctx,
                crate::glsl!("underwater/shafts.vert"),
                crate::glsl!("underwater/shafts.frag").with_libraries(&[cam, common]),
            )?,
            pairs: Program::new(
                ctx,
                crate::glsl!("underwater/shafts_pair.vert"),
                crate::glsl!("underwater/shafts_pair.frag").with_libraries(&[cam, common]),
            )?,
        })
    }

    /// `shafts: tetrahedra` into `target` (cleared to 0): ∫ L dt per pixel, W m⁻² sr⁻¹ nm⁻¹.
    pub(in crate::underwater) fn run(
        &self,
        ctx: &Context,
        target: &FloatTarget,
        tets: &TetraGeometry,
        u: &ShaftsUniforms,
    ) -> Result<(), GlError> {
        let clear = Clear {
            color: Some([0.0; 4]),
            ..Clear::NONE
        };
        let (name, thesis) = NAMES;
        let desc = PassDesc {
            name,
            thesis,
            target,
            clear,
            state: STATE,
        };
        let mut pass = Pass::begin(ctx, desc)?;
        for g in &tets.single {
            pass.draw(&self.single, g, u, 1)?;
        }
        for g in &tets.pairs {
            pass.draw(&self.pairs, g, u, 1)?;
        }
        pass.end()
    }
}
