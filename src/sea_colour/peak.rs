//! Step 3, the forward peak of Eq. (1) (`glsl/sea_colour/atlas.vert` + `peak.frag`, one
//! instance per plane, added (ONE, ONE) into the accumulation atlas of `second.rs`): within the
//! cone of `tables::PEAK_CONE` (12°) about the direction to the eye v = −t, where β peaks, the arriving light
//! is taken at v itself,
//!
//!   J2_peak(P_k) = B_cone · L1(P_k, v),   B_cone = ∫_cone β dω  (m⁻¹),
//!   L1(P_k, v) = Σ_j β(ω_j · v) E_j F(z_k, μ_j, v.z, L)       (`model::l1_path_integral`)
//!
//! with L the path back along −v to the floor (`floor.glsl`). The VSF map's cells integrate the
//! rest of β for the sky's light; for the sun's, this pass adds the rest too, from the table of
//! `tables::sun_plane_table` (the sun's light integrated with β over each direction cell and
//! summed over the cells), by the direction to the eye and the floor's height above P_k.
use super::data::{Group, SceneData, VsfTables, CELL_VSF_GRID};
use super::floor::FloorUniforms;
use super::kept::Kept;
use super::maps::{self, AtlasUniforms, BeamUniforms, SampleUniforms, VsfUniforms};
use super::samples::SamplePoints;
use super::tables::V_RADIUS;
use crate::gl::{Clear, Context, FloatTarget, Geometry, GlError, Pass, PassDesc, Program, RenderState, Texture2d};

crate::uniforms! {
    /// The uniforms of `glsl/sea_colour/peak.frag` (with `maps.glsl`, `floor.glsl`) and `atlas.vert`.
    pub(super) struct PeakUniforms<'a> {
        /// One instance per plane's tile.
        pub(super) atlas: AtlasUniforms,
        /// The sample points.
        pub(super) samples: SampleUniforms<'a>,
        /// β by angle.
        pub(super) vsf: VsfUniforms<'a>,
        /// The sun's and the sky's beams in the water.
        pub(super) beams: BeamUniforms<'a>,
        /// The floor, for L.
        pub(super) floor: FloorUniforms<'a>,
        /// c per band, m⁻¹.
        pub(super) attenuation: [f32; 4],
        /// B_cone per band, m⁻¹.
        pub(super) peak_b: [f32; 4],
        /// J2_sun per band: row k·nv + j, column level·nv + i.
        pub(super) sun_plane: &'a Texture2d,
        /// (nv, the view grid's half extent in v.xy, floor levels, length scale in metres).
        pub(super) sun_plane_size: [f32; 4],
    }
}

const NAME: &str = "forward peak of the second scattering";
const THESIS: &str =
    "§3.1 Eq. (1): the part of the integral within 12° of the way to the eye, where β peaks, added (ONE, ONE)";

/// Added to Eq. (1)'s sum in the accumulation atlas.
const STATE: RenderState = RenderState::ADDITIVE;

/// The forward peak's program.
pub(super) struct ForwardPeak {
    program: Kept<(), Program<PeakUniforms<'static>>>,
    quad: Kept<(), Geometry>,
}

impl ForwardPeak {
    /// The pass, keeping what `old` has.
    pub(super) fn new(ctx: &Context, old: Option<&ForwardPeak>) -> Result<ForwardPeak, GlError> {
        let libraries = [
            crate::glsl!("sea_colour/maps.glsl"),
            crate::glsl!("sea_colour/floor.glsl"),
        ];
        Ok(ForwardPeak {
            program: Kept::reuse(old.map(|o| &o.program), (), |_| {
                Program::new(
                    ctx,
                    crate::glsl!("sea_colour/atlas.vert"),
                    crate::glsl!("sea_colour/peak.frag").with_libraries(&libraries),
                )
            })?,
            quad: Kept::reuse(old.map(|o| &o.quad), (), |_| maps::tile_quad(ctx))?,
        })
    }

    /// The peak of every plane for band group `g`, added into `atlas` (Eq. (1)'s, after step 3).
    pub(super) fn run(
        &self,
        ctx: &Context,
        atlas: &FloatTarget,
        data: &SceneData,
        g: &Group,
        samples: &SamplePoints,
    ) -> Result<(), GlError> {
        let layout = &data.model.layout;
        let VsfTables::Cells {
            sun_plane, sun_levels, ..
        } = &g.vsf_tables
        else {
            return Err(GlError::Uniform {
                program: "sea_colour/peak.frag".into(),
                name: "sun_plane".into(),
                problem: "the forward peak is the corrected method's: no table in the thesis method".into(),
            });
        };
        let uniforms = PeakUniforms {
            atlas: layout.atlas(1),
            samples: samples.uniforms(),
            vsf: g.vsf_uniforms(),
            beams: g.beam_uniforms(),
            floor: data.floor.uniforms(),
            attenuation: g.c,
            peak_b: g.peak_b,
            sun_plane,
            sun_plane_size: [CELL_VSF_GRID as f32, V_RADIUS, *sun_levels as f32, data.model.l1_scale],
        };
        let mut pass = Pass::begin(
            ctx,
            PassDesc {
                name: NAME,
                thesis: THESIS,
                target: atlas,
                clear: Clear::NONE,
                state: STATE,
            },
        )?;
        pass.draw(&self.program, &self.quad, &uniforms, layout.planes)?;
        pass.end()
    }
}
