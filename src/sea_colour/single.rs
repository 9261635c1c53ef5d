//! Step 2, the single-scattering maps (`glsl/sea_colour/atlas.vert` + `single.frag`, one
//! instance per sample plane): at the sample point P_k, the beams scattered once toward the
//! eye v = −t, before the attenuation up to the surface,
//!
//!   J1(P_k) = Σ_j β(ω_j · v) E_j e^{−c z_k / μ_j}     (W m⁻³ sr⁻¹ nm⁻¹)
//!
//! with E_j the beam's perpendicular irradiance just below the surface and μ_j its cos θ′.
use super::data::{Group, SceneData};
use super::kept::Kept;
use super::maps::{self, AtlasUniforms, BeamUniforms, SampleUniforms, VsfUniforms};
use super::samples::SamplePoints;
use crate::gl::{Clear, Context, FloatTarget, Geometry, GlError, Pass, PassDesc, Program, RenderState};

crate::uniforms! {
    /// The uniforms of `glsl/sea_colour/single.frag` (with `maps.glsl`) and `atlas.vert`.
    pub(super) struct SingleUniforms<'a> {
        /// One instance per plane's tile.
        pub(super) atlas: AtlasUniforms,
        /// The sample points.
        pub(super) samples: SampleUniforms<'a>,
        /// β by angle.
        pub(super) vsf: VsfUniforms<'a>,
        /// The sun's and the sky's beams in the water.
        pub(super) beams: BeamUniforms<'a>,
        /// c per band, m⁻¹.
        pub(super) attenuation: [f32; 4],
    }
}

const NAME: &str = "single-scattering maps";
const THESIS: &str = "§3: single scattering of sun and sky at the sample points of every sample plane";

/// Opaque: each plane's tile is written once.
const STATE: RenderState = RenderState::OVERWRITE;

/// Step 2: its program and the atlas it fills (one tile per plane).
pub(super) struct SingleMaps {
    program: Kept<(), Program<SingleUniforms<'static>>>,
    quad: Kept<(), Geometry>,
    atlas: Kept<[usize; 2], FloatTarget>,
}

impl SingleMaps {
    /// The pass for atlases of `size` texels, keeping what `old` has.
    pub(super) fn new(ctx: &Context, size: [usize; 2], old: Option<&SingleMaps>) -> Result<SingleMaps, GlError> {
        Ok(SingleMaps {
            program: Kept::reuse(old.map(|o| &o.program), (), |_| {
                Program::new(
                    ctx,
                    crate::glsl!("sea_colour/atlas.vert"),
                    crate::glsl!("sea_colour/single.frag").with_libraries(&[crate::glsl!("sea_colour/maps.glsl")]),
                )
            })?,
            quad: Kept::reuse(old.map(|o| &o.quad), (), |_| maps::tile_quad(ctx))?,
            atlas: Kept::reuse(old.map(|o| &o.atlas), size, |&s| {
                maps::target(ctx, "single-scattering maps (atlas of sample planes)", s)
            })?,
        })
    }

    /// The atlas of J1 maps.
    pub(super) fn atlas(&self) -> &FloatTarget {
        &self.atlas
    }

    /// Step 2 for band group `g`: every plane's map, the atlas cleared first.
    pub(super) fn run(
        &self,
        ctx: &Context,
        data: &SceneData,
        g: &Group,
        samples: &SamplePoints,
    ) -> Result<(), GlError> {
        let m = &data.model;
        let uniforms = SingleUniforms {
            atlas: m.layout.atlas(1),
            samples: samples.uniforms(),
            vsf: g.vsf_uniforms(),
            beams: g.beam_uniforms(),
            attenuation: g.c,
        };
        let mut pass = Pass::begin(
            ctx,
            PassDesc {
                name: NAME,
                thesis: THESIS,
                target: &*self.atlas,
                clear: Clear::ALL,
                state: STATE,
            },
        )?;
        pass.draw(&self.program, &self.quad, &uniforms, m.layout.planes)?;
        pass.end()
    }
}
