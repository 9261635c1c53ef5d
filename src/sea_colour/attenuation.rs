//! Step 4, the attenuation maps (`glsl/sea_colour/atlas.vert` + `attenuation.frag`, one
//! instance per plane) and the scattering maps multiplied by them with blending (DST_COLOR,
//! ZERO; `gl::Accumulator`). Eq. (1)'s G(z_k) = e^{−c z_k sec θ_ji} is integrated over the
//! slab of the view ray that plane k stands for, so that the maps' sum over k is the view-ray
//! integral (metres × the dimensionless attenuation); 0 below the floor.
use super::data::{Group, SceneData};
use super::kept::Kept;
use super::maps::{self, AtlasUniforms, SampleUniforms};
use super::samples::SamplePoints;
use crate::gl::{Accumulator, Clear, Context, FloatTarget, Geometry, GlError, Pass, PassDesc, Program, RenderState};

crate::uniforms! {
    /// The uniforms of `glsl/sea_colour/attenuation.frag` (with `maps.glsl`) and `atlas.vert`.
    pub(super) struct AttenuationUniforms<'a> {
        /// One instance per plane's tile.
        pub(super) atlas: AtlasUniforms,
        /// The sample points.
        pub(super) samples: SampleUniforms<'a>,
        /// K: the last plane's slab runs on to the floor or to infinity.
        pub(super) plane_count: i32,
        /// c per band, m⁻¹.
        pub(super) attenuation: [f32; 4],
        /// 1/μ_s of the sun's beam (0 without a sun): how the source falls off inside a slab.
        pub(super) source_decay: f32,
    }
}

const NAME: &str = "attenuation maps";
const THESIS: &str = "§3.1: G(z_k) = exp(−c z_k sec θ_ji), integrated over the view-ray slab of each sample plane";
const MULTIPLY_THESIS: &str =
    "§3.1: the accumulated maps multiplied by the attenuation map with blending (DST_COLOR, ZERO)";

/// Opaque: each plane's tile is written once.
const STATE: RenderState = RenderState::OVERWRITE;

/// Step 4: the attenuation maps' program and atlas, and the multiplication by blending.
pub(super) struct AttenuationMaps {
    program: Kept<(), Program<AttenuationUniforms<'static>>>,
    quad: Kept<(), Geometry>,
    atlas: Kept<[usize; 2], FloatTarget>,
    multiply: Kept<(), Accumulator>,
}

impl AttenuationMaps {
    /// The pass for atlases of `size` texels, keeping what `old` has.
    pub(super) fn new(
        ctx: &Context,
        size: [usize; 2],
        old: Option<&AttenuationMaps>,
    ) -> Result<AttenuationMaps, GlError> {
        Ok(AttenuationMaps {
            program: Kept::reuse(old.map(|o| &o.program), (), |_| {
                Program::new(
                    ctx,
                    crate::glsl!("sea_colour/atlas.vert"),
                    crate::glsl!("sea_colour/attenuation.frag").with_libraries(&[crate::glsl!("sea_colour/maps.glsl")]),
                )
            })?,
            quad: Kept::reuse(old.map(|o| &o.quad), (), |_| maps::tile_quad(ctx))?,
            atlas: Kept::reuse(old.map(|o| &o.atlas), size, |&s| {
                maps::target(ctx, "attenuation maps (atlas)", s)
            })?,
            multiply: Kept::reuse(old.map(|o| &o.multiply), (), |_| Accumulator::new(ctx))?,
        })
    }

    /// The atlas of attenuation maps.
    pub(super) fn atlas(&self) -> &FloatTarget {
        &self.atlas
    }

    /// Step 4a for band group `g`: every plane's attenuation map, the atlas cleared first.
    pub(super) fn run(
        &self,
        ctx: &Context,
        data: &SceneData,
        g: &Group,
        samples: &SamplePoints,
    ) -> Result<(), GlError> {
        let m = &data.model;
        let sun = m.beams.iter().find(|b| b.is_sun);
        let uniforms = AttenuationUniforms {
            atlas: m.layout.atlas(1),
            samples: samples.uniforms(),
            plane_count: m.layout.planes as i32,
            attenuation: g.c,
            source_decay: sun.map_or(0.0, |b| 1.0 / b.mu),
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

    /// Step 4b: `maps` (an atlas of the same layout) *= the attenuation maps, by blending.
    pub(super) fn multiply(&self, ctx: &Context, maps: &FloatTarget) -> Result<(), GlError> {
        self.multiply
            .multiply(ctx, maps, self.atlas.color(), [1.0; 4], MULTIPLY_THESIS)
    }
}
