//! Step 5b, corrected method only: the orders of scattering beyond the second
//! (`glsl/sea_colour/atlas.vert` + `higher.frag`, added (ONE, ONE) into the integrated map of
//! `integrate.rs`). The thesis stops at the second order (§3.1); in water that scatters more
//! than it absorbs most of the light has scattered three times or more.
//!
//! **The table.** The water is homogeneous and the light enters through the flat mean surface
//! as the scene's beams (`model::water_lights`), so below a flat surface over deep water the
//! radiance of orders ≥ 3 leaving upward depends on its direction alone:
//!
//!   L₃₊(θ, φ) per band (W m⁻² sr⁻¹ nm⁻¹, in the water, before T/n²)
//!
//! with θ the angle of the way to the eye −t from the zenith and φ its azimuth. It already
//! holds the attenuation along the view ray (it is the integral of the ≥ 3 source along it).
//! Per scene it is tallied by the CPU reference's own Monte Carlo (`reference::sea_colour::mc`,
//! the full RTE, orders by interaction count) from the surface at `THETA_NODES` θ from 0 to
//! `THETA_MAX` × `PHI_BINS` φ, `PATHS` paths per node and band, at the GPU's sky split
//! (`sea_colour.sky_theta × sky_phi` beams: the higher orders of a diffuse sky do not resolve
//! a finer split). It is kept across `set_scene` while the water, the light and the bands are
//! the same (an animation reuses it). Cost: see [`PATHS`].
//!
//! **Applied** per map texel with its refracted viewing ray t (`samples.rs`): the table read
//! bilinearly at −t (azimuth wrapping), times 1 (the attenuation is in it). Over a floor the
//! half-space table does not hold (the floor cuts the paths short and reflects some back):
//! it is applied as for deep water and the error is measured (`notes/orders.md`).
use std::time::Instant;

use rayon::prelude::*;

use super::kept::Kept;
use super::maps::{self, AtlasUniforms, Layout};
use super::samples::SamplePoints;
use crate::gl::objects::Sampling;
use crate::gl::{
    Clear, Context, FloatTarget, Geometry, GlError, Pass, PassDesc, Program, RenderState, Texture2d, TextureFormat,
};
use crate::kit::pack;
use crate::reference::sea_colour::{mc, ReferenceOptions, Setup, ViewRay};
use crate::scene::{Method, Scene};
use crate::sea_colour::model::Bathymetry;

/// θ nodes of the table, from the zenith to [`THETA_MAX`].
pub(super) const THETA_NODES: usize = 9;
/// The last θ node, radians (60°: refracted rays reach 48.6° from the vertical under a flat
/// surface, more under a tilted facet; beyond 60° the last row is used).
pub(super) const THETA_MAX: f32 = std::f32::consts::FRAC_PI_3;
/// φ bins of the table over 2π, centred at (j + ½) 2π / `PHI_BINS`.
pub(super) const PHI_BINS: usize = 16;
/// Monte Carlo paths per node and band. 144 nodes × 4096 paths: about 0.4 s a band on one
/// core for albedo 0.8 with the sun alone (measured in `notes/orders.md`); the relative
/// standard error of a node's L₃₊ about 1.5%, of the bilinear read less.
pub(super) const PATHS: usize = 4096;
/// Seed of the table's Monte Carlo streams (node i: `mc::pixel_seed(SEED, i)`).
const SEED: u64 = 0x5EA_C0_10E;

crate::uniforms! {
    /// The uniforms of `glsl/sea_colour/higher.frag` and `atlas.vert`.
    pub(super) struct HigherUniforms<'a> {
        /// One tile (the whole target), one instance.
        pub(super) atlas: AtlasUniforms,
        /// Per map texel: t (xyz) and whether there is one (w) (`samples.rs`).
        pub(super) sample_dir: &'a Texture2d,
        /// L₃₊ per band of the group: column φ (repeating), row θ.
        pub(super) higher_table: &'a Texture2d,
        /// (THETA_MAX radians, THETA_NODES).
        pub(super) higher_grid: [f32; 2],
    }
}

const NAME: &str = "orders beyond the second (corrected method)";
const THESIS: &str = "not in the thesis (it stops at the second order, §3.1): the half-space's orders ≥ 3 from the water's Monte Carlo, added (ONE, ONE) into the integrated map";

/// Added to the integrated map of orders 1 and 2.
const STATE: RenderState = RenderState::ADDITIVE;

/// What the table is built from: the water, the bands, the sun, the sky and its split.
#[derive(Clone, Debug, PartialEq)]
struct TableInputs {
    water: crate::scene::Water,
    bands: crate::optics::spectrum::Bands,
    sun: crate::scene::Sun,
    sky: crate::scene::Sky,
    sky_split: (usize, usize),
}

/// The table as one texture per band group.
pub(super) struct HigherTable {
    /// Per band group: RGBA32F, PHI_BINS × THETA_NODES.
    textures: Vec<Texture2d>,
}

/// The up direction (toward the eye) of table node (i θ, j φ).
pub(super) fn node_direction(i: usize, j: usize) -> glam::Vec3 {
    let th = i as f32 * THETA_MAX / (THETA_NODES - 1) as f32;
    let ph = (j as f32 + 0.5) * std::f32::consts::TAU / PHI_BINS as f32;
    glam::Vec3::new(th.sin() * ph.cos(), th.sin() * ph.sin(), th.cos())
}

/// L₃₊ of `scene`'s water under a flat surface over deep water at every node, per band: node
/// (i θ, j φ) at `(i · PHI_BINS + j) · bands + b`, W m⁻² sr⁻¹ nm⁻¹ in the water.
pub(super) fn table_values(scene: &Scene) -> Result<Vec<f32>, crate::Error> {
    let p = &scene.sea_colour;
    let opts = ReferenceOptions {
        sky_theta: p.sky_theta,
        sky_phi: p.sky_phi,
        ..Default::default()
    };
    let mut setup = Setup::new(scene, &opts)?;
    setup.bathy = Bathymetry::Infinite;
    let nodes = THETA_NODES * PHI_BINS;
    let per_node: Vec<Vec<f32>> = (0..nodes)
        .into_par_iter()
        .map(|k| {
            let ray = ViewRay {
                origin: glam::Vec3::ZERO,
                dir: -node_direction(k / PHI_BINS, k % PHI_BINS),
                end: f32::INFINITY,
                floor: None,
            };
            mc::trace(&setup, &ray, PATHS, mc::pixel_seed(SEED, k as u64)).mean[2].clone()
        })
        .collect();
    Ok(per_node.concat())
}

impl HigherTable {
    fn new(ctx: &Context, scene: &Scene) -> Result<HigherTable, crate::Error> {
        let t0 = Instant::now();
        let values = table_values(scene)?;
        log::info!(
            "§3 corrected: orders ≥ 3 table of `{}` ({THETA_NODES} × {PHI_BINS} directions × {PATHS} paths × {} bands) in {:.0} ms",
            scene.name,
            scene.bands.len(),
            t0.elapsed().as_secs_f64() * 1e3
        );
        let nb = scene.bands.len();
        let sampling = Sampling {
            linear: true,
            repeat_s: true,
        };
        let textures = (0..nb.div_ceil(4))
            .map(|g| {
                let data: Vec<f32> = values.chunks(nb).flat_map(|node| pack(node, g, |v| *v)).collect();
                Texture2d::new(
                    ctx,
                    PHI_BINS,
                    THETA_NODES,
                    TextureFormat::Rgba32f,
                    sampling,
                    Some(&data),
                )
            })
            .collect::<Result<_, _>>()?;
        Ok(HigherTable { textures })
    }
}

/// Step 5b: its program and, in the corrected method, the scene's table.
pub(super) struct HigherOrders {
    program: Kept<(), Program<HigherUniforms<'static>>>,
    quad: Kept<(), Geometry>,
    table: Option<Kept<TableInputs, HigherTable>>,
}

impl HigherOrders {
    /// The pass for `scene`, keeping what `old` has; the table is built (or kept) in the
    /// corrected method only.
    pub(super) fn new(ctx: &Context, scene: &Scene, old: Option<&HigherOrders>) -> Result<HigherOrders, crate::Error> {
        let inputs = TableInputs {
            water: scene.water.clone(),
            bands: scene.bands.clone(),
            sun: scene.sun.clone(),
            sky: scene.sky.clone(),
            sky_split: (scene.sea_colour.sky_theta, scene.sea_colour.sky_phi),
        };
        let table = match scene.method {
            Method::Corrected => Some(Kept::reuse(old.and_then(|o| o.table.as_ref()), inputs, |_| {
                HigherTable::new(ctx, scene)
            })?),
            Method::Thesis => None,
        };
        Ok(HigherOrders {
            program: Kept::reuse(old.map(|o| &o.program), (), |_| {
                Program::new(
                    ctx,
                    crate::glsl!("sea_colour/atlas.vert"),
                    crate::glsl!("sea_colour/higher.frag"),
                )
            })?,
            quad: Kept::reuse(old.map(|o| &o.quad), (), |_| maps::tile_quad(ctx))?,
            table,
        })
    }

    /// The table: in the corrected method; in the thesis method an error (`--scattering all`
    /// is the corrected method's).
    pub(super) fn table(&self) -> Result<&HigherTable, crate::Error> {
        self.table.as_deref().ok_or_else(|| {
            crate::Error::Usage(
                "--scattering all: the orders beyond the second are the corrected method's (method = \"corrected\"); the thesis stops at the second".into(),
            )
        })
    }

    /// Adds band group `g`'s orders ≥ 3 from `table` into `integrated` (the map of `layout`'s
    /// grid).
    pub(super) fn run(
        &self,
        ctx: &Context,
        (table, g): (&HigherTable, usize),
        layout: &Layout,
        samples: &SamplePoints,
        integrated: &FloatTarget,
    ) -> Result<(), GlError> {
        let uniforms = HigherUniforms {
            atlas: layout.atlas_of([1, 1], 1),
            sample_dir: samples.uniforms().sample_dir,
            higher_table: &table.textures[g],
            higher_grid: [THETA_MAX, THETA_NODES as f32],
        };
        let mut pass = Pass::begin(
            ctx,
            PassDesc {
                name: NAME,
                thesis: THESIS,
                target: integrated,
                clear: Clear::NONE,
                state: STATE,
            },
        )?;
        pass.draw(&self.program, &self.quad, &uniforms, 1)?;
        pass.end()
    }
}
