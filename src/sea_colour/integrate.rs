//! Step 5a, integration along the view ray (`glsl/sea_colour/atlas.vert` + `integrate.frag`):
//! each instance adds one sample plane's maps (attenuation and slab quadrature multiplied in)
//! into one map on the surface grid with (ONE, ONE),
//!
//!   S(i, j) = Σ_k w_1 S1_k(i, j) + w_2 S2_k(i, j)      (W m⁻² sr⁻¹ nm⁻¹, before T/n²)
//!
//! with the orders' weights w of [`Scattering::weights`].
use super::kept::Kept;
use super::maps::{self, AtlasUniforms, Layout};
use crate::gl::{Clear, Context, FloatTarget, Geometry, GlError, Pass, PassDesc, Program, RenderState, Texture2d};
use crate::kit::Scattering;

crate::uniforms! {
    /// The uniforms of `glsl/sea_colour/integrate.frag` and `atlas.vert`.
    pub(super) struct IntegrateUniforms<'a> {
        /// One tile (the whole target), K instances on it.
        pub(super) atlas: AtlasUniforms,
        /// Tiles of the plane atlases across and down.
        pub(super) atlas_tiles: [i32; 2],
        /// The single-scattering atlas, attenuation applied.
        pub(super) single_maps: &'a Texture2d,
        /// The second-order atlas, attenuation applied.
        pub(super) double_maps: &'a Texture2d,
        /// (single, second-order) weights.
        pub(super) order_weights: [f32; 2],
    }
}

const NAME: &str = "integrate the scattering maps along the view ray";
const THESIS: &str =
    "§3.1: the scattering maps of the sample planes accumulated (ONE, ONE) into the light along each viewing ray";

/// Every plane's map added into the one map.
const STATE: RenderState = RenderState::ADDITIVE;

/// Step 5a: its program and the integrated map (one texel per map grid vertex).
pub(super) struct Integration {
    program: Kept<(), Program<IntegrateUniforms<'static>>>,
    quad: Kept<(), Geometry>,
    integrated: Kept<[usize; 2], FloatTarget>,
}

impl Integration {
    /// The pass for maps of `grid` texels, keeping what `old` has.
    pub(super) fn new(ctx: &Context, grid: [usize; 2], old: Option<&Integration>) -> Result<Integration, GlError> {
        Ok(Integration {
            program: Kept::reuse(old.map(|o| &o.program), (), |_| {
                Program::new(
                    ctx,
                    crate::glsl!("sea_colour/atlas.vert"),
                    crate::glsl!("sea_colour/integrate.frag"),
                )
            })?,
            quad: Kept::reuse(old.map(|o| &o.quad), (), |_| maps::tile_quad(ctx))?,
            integrated: Kept::reuse(old.map(|o| &o.integrated), grid, |&g| {
                maps::target(ctx, "integrated scattering map (surface grid)", g)
            })?,
        })
    }

    /// The integrated map S.
    pub(super) fn map(&self) -> &Texture2d {
        self.integrated.color()
    }

    /// The target holding S (`higher.rs` adds the orders beyond the second into it).
    pub(super) fn target(&self) -> &FloatTarget {
        &self.integrated
    }

    /// Step 5a: S from the two plane atlases (of `layout`), the target cleared first.
    pub(super) fn run(
        &self,
        ctx: &Context,
        layout: &Layout,
        (single, double): (&FloatTarget, &FloatTarget),
        scattering: Scattering,
    ) -> Result<(), GlError> {
        let uniforms = IntegrateUniforms {
            atlas: layout.atlas_of([1, 1], layout.planes),
            atlas_tiles: layout.tiles.map(|t| t as i32),
            single_maps: single.color(),
            double_maps: double.color(),
            order_weights: scattering.weights(),
        };
        let mut pass = Pass::begin(
            ctx,
            PassDesc {
                name: NAME,
                thesis: THESIS,
                target: &*self.integrated,
                clear: Clear::ALL,
                state: STATE,
            },
        )?;
        pass.draw(&self.program, &self.quad, &uniforms, layout.planes)?;
        pass.end()
    }
}
