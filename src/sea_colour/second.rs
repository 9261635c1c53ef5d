//! Step 3, the scattering maps of Eq. (1) (`glsl/sea_colour/second.vert` + `second.frag`, one
//! instance per plane k and direction m, added (ONE, ONE) into the accumulation atlas):
//!
//!   J2(P_k) = Σ_m L1(z_k, ω_m) · B_m(v)       (before G(z_k), step 4)
//!
//! The luminance map L1(z_k, ω_m) (W m⁻² sr⁻¹ nm⁻¹) is looked up in the luminance table by the
//! path length back along −ω_m to the surface, or, for light coming up, to the floor:
//! |P_k Q_P| from the distance table (figure 2). The VSF map B_m(v) is the weight of direction
//! m for the sample point's direction to the eye v = −t, by method (`directions.rs`):
//! - **thesis**: B_m = β(α′(ω_m)) ΔΩ_m, β at the angle between ω_m and v, evaluated at each
//!   sample point (`#define CORRECTED 0`), ΔΩ_m = sin θ_m Δθ Δφ; L1 at ω_m itself. Nothing is
//!   left out: the sum is all of Eq. (1).
//! - **corrected** (`CORRECTED 1`): B_m = ∫_cell m β(ω · v) dω from a table over v, times the
//!   sky's L1 averaged over the cell, leaving out the forward peak about v. The sun's light,
//!   integrated with β over each cell as one product and summed over the cells
//!   (`tables::sun_plane_table`), and the forward peak are added by `peak.rs`.
use super::data::{Group, SceneData, VsfTables, CELL_VSF_GRID};
use super::kept::Kept;
use super::maps::{self, AtlasUniforms, SampleUniforms, VsfUniforms};
use super::model::Bathymetry;
use super::samples::SamplePoints;
use super::tables::V_RADIUS;
use crate::gl::{Clear, Context, FloatTarget, Geometry, GlError, Pass, PassDesc, Program, RenderState, Texture2d};

crate::uniforms! {
    /// The uniforms both methods' `glsl/sea_colour/second.vert` + `second.frag` (with
    /// `maps.glsl`) have.
    pub(super) struct SecondUniforms<'a> {
        /// Instances per tile: n_d (tiles = planes) or 1 (tiles = directions).
        pub(super) atlas: AtlasUniforms,
        /// The sample points.
        pub(super) samples: SampleUniforms<'a>,
        /// false: tile k = plane k, its n_d instances the directions; true: tile m = direction
        /// m of plane `fixed_plane`.
        pub(super) tile_by_direction: bool,
        /// The plane of the direction tiles.
        pub(super) fixed_plane: i32,
        /// What is written ([`Output`]).
        pub(super) mode: i32,
        /// Per direction m: ω_m (xyz, direction of travel) and its cell's cap radius (w, radians:
        /// ΔΩ_m = 2π (1 − cos w)).
        pub(super) directions: &'a [[f32; 4]],
        /// (1 when the floor is flat or absent, its depth in metres or 1e30).
        pub(super) flat_floor: [f32; 2],
        /// L1 per plane and direction (row k·n_d + m) by path length u = L / (L + L_scale).
        pub(super) l1_table: &'a Texture2d,
        /// (columns, rows, L_scale in metres, n_d).
        pub(super) l1_size: [f32; 4],
        /// |P_k Q_P|, metres: row k·n_d + m, column gy·G + gx.
        pub(super) floor_table: &'a Texture2d,
        /// (G, min x, min y, 0), metres.
        pub(super) floor_grid: [f32; 4],
        /// (max x, max y, 0, 0), metres.
        pub(super) floor_extent: [f32; 4],
    }
}

crate::uniforms! {
    /// The thesis method's program: β(α′) by angle.
    pub(super) struct ThesisUniforms<'a> {
        /// What both methods set.
        pub(super) common: SecondUniforms<'a>,
        /// β by angle.
        pub(super) vsf: VsfUniforms<'a>,
    }
}

crate::uniforms! {
    /// The corrected method's program: the cell table.
    pub(super) struct CorrectedUniforms<'a> {
        /// What both methods set.
        pub(super) common: SecondUniforms<'a>,
        /// ∫_cell β per cell and view direction, m⁻¹: row m·nv + j, column i.
        pub(super) cell_vsf: &'a Texture2d,
        /// (nv, the view grid's half extent in v.xy).
        pub(super) cell_vsf_size: [f32; 2],
    }
}

/// What the Eq. (1) program writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Output {
    /// Luminance map × VSF map: the scattering maps.
    Scattering = 0,
    /// The luminance map alone (`--dump-maps`).
    Luminance = 1,
    /// The VSF map alone (`--dump-maps`).
    Vsf = 2,
}

const NAME: &str = "scattering maps: luminance map × VSF map, accumulated";
const THESIS: &str =
    "§3.1 Eq. (1): for each of n_d directions, L1(z_k, θ_m, φ_m) · β(α′) ΔΩ added into the accumulation buffer";

/// The accumulation buffer's ADD: every direction's product is added (ONE, ONE).
const STATE: RenderState = RenderState::ADDITIVE;

/// The Eq. (1) program of a method.
enum Eq1Program {
    Thesis(Program<ThesisUniforms<'static>>),
    Corrected(Program<CorrectedUniforms<'static>>),
}

/// Step 3: its program (sized by n_d, `N_DIRECTIONS`, and the method, `CORRECTED`) and the
/// accumulation atlas.
pub(super) struct ScatteringMaps {
    program: Kept<(usize, bool), Eq1Program>,
    quad: Kept<(), Geometry>,
    atlas: Kept<[usize; 2], FloatTarget>,
}

impl ScatteringMaps {
    /// The pass for `nd` directions of the thesis's grid (`published`) or the corrected one,
    /// and atlases of `size` texels, keeping what `old` has.
    pub(super) fn new(
        ctx: &Context,
        (nd, published): (usize, bool),
        size: [usize; 2],
        old: Option<&ScatteringMaps>,
    ) -> Result<ScatteringMaps, GlError> {
        Ok(ScatteringMaps {
            program: Kept::reuse(old.map(|o| &o.program), (nd, published), |&(nd, published)| {
                let vert = crate::glsl!("sea_colour/second.vert").define("N_DIRECTIONS", nd);
                let frag = crate::glsl!("sea_colour/second.frag")
                    .with_libraries(&[crate::glsl!("sea_colour/maps.glsl")])
                    .define("CORRECTED", (!published) as i32);
                Ok::<_, GlError>(if published {
                    Eq1Program::Thesis(Program::new(ctx, vert, frag)?)
                } else {
                    Eq1Program::Corrected(Program::new(ctx, vert, frag)?)
                })
            })?,
            quad: Kept::reuse(old.map(|o| &o.quad), (), |_| maps::tile_quad(ctx))?,
            atlas: Kept::reuse(old.map(|o| &o.atlas), size, |&s| {
                maps::target(ctx, "scattering maps, Eq. (1) accumulation (atlas)", s)
            })?,
        })
    }

    /// The accumulation atlas (one tile per plane).
    pub(super) fn atlas(&self) -> &FloatTarget {
        &self.atlas
    }

    /// Step 3 for band group `g`: every plane's scattering map, the atlas cleared first.
    pub(super) fn run(
        &self,
        ctx: &Context,
        data: &SceneData,
        g: &Group,
        samples: &SamplePoints,
    ) -> Result<(), GlError> {
        let layout = &data.model.layout;
        let nd = data.model.dirs.len();
        let u = Self::uniforms(layout.atlas(nd), Output::Scattering, data, g, samples);
        self.draw(ctx, &self.atlas, u, g, layout.planes * nd)
    }

    /// `--dump-maps`: plane `plane`'s luminance or VSF maps into `target`, an atlas of `tiles`
    /// tiles, one per direction (in the order of `Directions::dirs`).
    pub(super) fn run_by_direction(
        &self,
        ctx: &Context,
        (target, tiles): (&FloatTarget, [usize; 2]),
        (plane, output): (usize, Output),
        data: &SceneData,
        g: &Group,
        samples: &SamplePoints,
    ) -> Result<(), GlError> {
        let mut u = Self::uniforms(data.model.layout.atlas_of(tiles, 1), output, data, g, samples);
        u.tile_by_direction = true;
        u.fixed_plane = plane as i32;
        self.draw(ctx, target, u, g, data.model.dirs.len())
    }

    /// The uniforms of plane-by-plane tiles on `atlas`.
    fn uniforms<'a>(
        atlas: AtlasUniforms,
        output: Output,
        data: &'a SceneData,
        g: &'a Group,
        samples: &'a SamplePoints,
    ) -> SecondUniforms<'a> {
        let m = &data.model;
        let d = &data.distances;
        SecondUniforms {
            atlas,
            samples: samples.uniforms(),
            tile_by_direction: false,
            fixed_plane: 0,
            mode: output as i32,
            directions: &m.directions,
            flat_floor: match m.bathy {
                Bathymetry::Infinite => [1.0, 1e30],
                Bathymetry::Constant(depth) => [1.0, depth],
                Bathymetry::Slope { .. } | Bathymetry::Grid(_) => [0.0, 0.0],
            },
            l1_table: &g.l1,
            l1_size: [g.l1.width as f32, g.l1.height as f32, m.l1_scale, m.dirs.len() as f32],
            floor_table: &d.texture,
            floor_grid: d.grid,
            floor_extent: d.extent,
        }
    }

    /// Draws `instances` with the method's program and its uniforms: `common` and `g`'s tables.
    fn draw(
        &self,
        ctx: &Context,
        target: &FloatTarget,
        common: SecondUniforms,
        g: &Group,
        instances: usize,
    ) -> Result<(), GlError> {
        let mut pass = Pass::begin(
            ctx,
            PassDesc {
                name: NAME,
                thesis: THESIS,
                target,
                clear: Clear::ALL,
                state: STATE,
            },
        )?;
        match (&*self.program, &g.vsf_tables) {
            (Eq1Program::Thesis(p), VsfTables::Published) => {
                let u = ThesisUniforms {
                    common,
                    vsf: g.vsf_uniforms(),
                };
                pass.draw(p, &self.quad, &u, instances)?;
            }
            (Eq1Program::Corrected(p), VsfTables::Cells { cell_vsf, .. }) => {
                let u = CorrectedUniforms {
                    common,
                    cell_vsf,
                    cell_vsf_size: [CELL_VSF_GRID as f32, V_RADIUS],
                };
                pass.draw(p, &self.quad, &u, instances)?;
            }
            _ => return Err(mismatch()),
        }
        pass.end()
    }
}

/// The error of a program built for one method drawn with the other's tables (a bug).
fn mismatch() -> GlError {
    GlError::Uniform {
        program: "sea_colour/second.frag".into(),
        name: "cell_vsf".into(),
        problem: "the program and the VSF tables are of different methods".into(),
    }
}
