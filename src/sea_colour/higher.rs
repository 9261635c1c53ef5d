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
//! Per scene it is tallied by the CPU reference's own Monte Carlo (the full RTE, orders by
//! interaction count: `reference::sea_colour::orders_beyond_the_second`, handed to the section
//! as an [`OrdersTally`] by the dispatcher, since no section names the references) from the surface at `THETA_NODES` θ from 0 to
//! `THETA_MAX` × `PHI_BINS` φ, `PATHS` paths per node and band, the sky split into at most
//! `SKY_SPLIT` beams (the GPU's `sea_colour.sky_theta × sky_phi` where coarser). It is kept across `set_scene` while the water, the light and the bands are
//! the same (an animation reuses it).
//!
//! **Applied** per map texel with its refracted viewing ray t (`samples.rs`): the table read
//! bilinearly at −t (azimuth wrapping), times 1 (the attenuation is in it). Over a floor the
//! half-space table does not hold (the floor cuts the paths short and reflects some back):
//! it is applied as for deep water and the error is measured (README, "The thesis and the corrected method").
use std::time::Instant;

use super::kept::Kept;
use super::maps::{self, AtlasUniforms, Layout};
use super::samples::SamplePoints;
use crate::gl::objects::Sampling;
use crate::gl::{
    Clear, Context, FloatTarget, Geometry, GlError, Pass, PassDesc, Program, RenderState, Texture2d, TextureFormat,
};
use crate::kit::pack;
use crate::scene::{Method, Scene};

/// θ nodes of the table, from the zenith to [`THETA_MAX`] (7.5° apart).
pub(super) const THETA_NODES: usize = 9;
/// The last θ node, radians (60°: refracted rays reach 48.6° from the vertical under a flat
/// surface, more under a tilted facet; beyond 60° the last row is used).
pub(super) const THETA_MAX: f32 = std::f32::consts::FRAC_PI_3;
/// φ bins of the table over 2π (22.5° apart), centred at (j + ½) 2π / `PHI_BINS`.
pub(super) const PHI_BINS: usize = 16;
/// Monte Carlo paths per node and band (the cost: README, "The thesis and the corrected method").
pub(super) const PATHS: usize = 2048;
/// The table's sky split at most (θ × φ beams): the orders ≥ 3 of a diffuse sky do not
/// resolve a finer one, and the Monte Carlo's cost is proportional to the beams.
pub(super) const SKY_SPLIT: (usize, usize) = (3, 8);
/// Seed of the table's Monte Carlo streams (node i: the reference's pixel seed of i).
const SEED: u64 = 0x5EAC_010E;

/// The Monte Carlo of the orders ≥ 3 that the corrected method's table is fitted to: for
/// `scene`'s water under a flat surface over deep water, the sky split into at most `sky_split`
/// beams, per way up in `ups` (unit, toward the eye) the radiance of orders ≥ 3 arriving at the
/// surface from below and its standard error, per band, node-major (W m⁻² sr⁻¹ nm⁻¹), from
/// `paths` paths a node, streams seeded by `seed`. The CPU reference's
/// (`reference::sea_colour::orders_beyond_the_second`); `Pipeline::new` hands it over.
pub type OrdersTally = fn(
    scene: &Scene,
    ups: &[glam::Vec3],
    sky_split: (usize, usize),
    paths: usize,
    seed: u64,
) -> Result<(Vec<f32>, Vec<f32>), crate::Error>;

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
/// (i θ, j φ) at `(i · PHI_BINS + j) · bands + b`, W m⁻² sr⁻¹ nm⁻¹ in the water — the
/// least-squares fit ([`fit`]) of the nodes' Monte Carlo tallies, and the tallies' relative
/// standard error and the fit's relative RMS residual (over the nodes and bands).
pub(super) fn table_values(scene: &Scene, tally: OrdersTally) -> Result<(Vec<f32>, f64, f64), crate::Error> {
    let p = &scene.sea_colour;
    let nodes = THETA_NODES * PHI_BINS;
    let nb = scene.bands.len();
    let ups: Vec<glam::Vec3> = (0..nodes).map(|k| node_direction(k / PHI_BINS, k % PHI_BINS)).collect();
    let sky_split = (p.sky_theta.min(SKY_SPLIT.0), p.sky_phi.min(SKY_SPLIT.1));
    let (mean, stderr) = tally(scene, &ups, sky_split, PATHS, SEED)?;
    let basis: Vec<[f64; BASIS]> = (0..nodes)
        .map(|k| basis_at(node_direction(k / PHI_BINS, k % PHI_BINS), scene.sun.azimuth))
        .collect();
    let mut out = vec![0f32; nodes * nb];
    let (mut se2, mut res2, mut m2) = (0f64, 0f64, 0f64);
    for b in 0..nb {
        let y: Vec<f64> = (0..nodes).map(|k| f64::from(mean[k * nb + b])).collect();
        let coef = fit(&basis, &y);
        for k in 0..nodes {
            let v: f64 = basis[k].iter().zip(&coef).map(|(a, c)| a * c).sum();
            out[k * nb + b] = v.max(0.0) as f32;
            res2 += (v - y[k]).powi(2);
            se2 += f64::from(stderr[k * nb + b]).powi(2);
            m2 += y[k].powi(2);
        }
    }
    Ok((out, (se2 / m2.max(1e-30)).sqrt(), (res2 / m2.max(1e-30)).sqrt()))
}

/// Terms of the fit: 1, μ, μ², x, xμ, x², y of the way up (x toward the sun's azimuth, y
/// across, μ up; y² = 1 − μ² − x² is in their span).
const BASIS: usize = 7;

fn basis_at(up: glam::Vec3, sun_azimuth: f32) -> [f64; BASIS] {
    let (s, c) = sun_azimuth.sin_cos();
    let x = f64::from(up.x * c + up.y * s);
    let y = f64::from(-up.x * s + up.y * c);
    let m = f64::from(up.z);
    [1.0, m, m * m, x, x * m, x * x, y]
}

/// The least-squares coefficients of `y` on `basis` (the normal equations by Gaussian
/// elimination with partial pivoting). The Monte Carlo's tallies of orders ≥ 3 with
/// forward-peaked water are heavy-tailed (a path that meets a beam along the peak of β), and
/// the field is smooth in direction: the fit pools every node's paths into each value.
fn fit(basis: &[[f64; BASIS]], y: &[f64]) -> [f64; BASIS] {
    let mut a = [[0f64; BASIS + 1]; BASIS];
    for (row, &v) in basis.iter().zip(y) {
        for i in 0..BASIS {
            for j in 0..BASIS {
                a[i][j] += row[i] * row[j];
            }
            a[i][BASIS] += row[i] * v;
        }
    }
    for col in 0..BASIS {
        let piv = (col..BASIS)
            .max_by(|&p, &q| a[p][col].abs().total_cmp(&a[q][col].abs()))
            .unwrap_or(col);
        a.swap(col, piv);
        let d = a[col][col];
        if d.abs() < 1e-300 {
            continue;
        }
        let pivot = a[col];
        for (r, row) in a.iter_mut().enumerate() {
            if r != col {
                let f = row[col] / d;
                for (v, p) in row.iter_mut().zip(&pivot).skip(col) {
                    *v -= f * p;
                }
            }
        }
    }
    std::array::from_fn(|i| {
        if a[i][i].abs() < 1e-300 {
            0.0
        } else {
            a[i][BASIS] / a[i][i]
        }
    })
}

impl HigherTable {
    fn new(ctx: &Context, scene: &Scene, tally: OrdersTally) -> Result<HigherTable, crate::Error> {
        let t0 = Instant::now();
        let (values, se, residual) = table_values(scene, tally)?;
        log::info!(
            "§3 corrected: orders ≥ 3 table of `{}` ({THETA_NODES} × {PHI_BINS} directions × {PATHS} paths × {} bands) in {:.0} ms; the nodes' relative standard error {:.1}%, the fit's residual {:.1}%",
            scene.name,
            scene.bands.len(),
            t0.elapsed().as_secs_f64() * 1e3,
            100.0 * se,
            100.0 * residual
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
    /// CPU time [`HigherOrders::new`] spent on the table, ms (0 where it was kept).
    pub(super) table_ms: f64,
}

impl HigherOrders {
    /// The pass for `scene`, keeping what `old` has; the table is built (or kept) from `tally`
    /// in the corrected method only.
    pub(super) fn new(
        ctx: &Context,
        scene: &Scene,
        old: Option<&HigherOrders>,
        tally: Option<OrdersTally>,
    ) -> Result<HigherOrders, crate::Error> {
        let inputs = TableInputs {
            water: scene.water.clone(),
            bands: scene.bands.clone(),
            sun: scene.sun.clone(),
            sky: scene.sky.clone(),
            sky_split: (scene.sea_colour.sky_theta, scene.sea_colour.sky_phi),
        };
        let t0 = Instant::now();
        let table = match (scene.method, tally) {
            (Method::Corrected, Some(tally)) => Some(Kept::reuse(old.and_then(|o| o.table.as_ref()), inputs, |_| {
                HigherTable::new(ctx, scene, tally)
            })?),
            _ => None,
        };
        let table_ms = t0.elapsed().as_secs_f64() * 1e3;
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
            table_ms,
        })
    }

    /// The table: in the corrected method; in the thesis method an error (`--scattering all`
    /// is the corrected method's).
    pub(super) fn table(&self, method: Method) -> Result<&HigherTable, crate::Error> {
        self.table.as_deref().ok_or_else(|| match method {
            Method::Thesis => crate::Error::Usage(
                "--scattering all: the orders beyond the second are the corrected method's (method = \"corrected\"); the thesis stops at the second".into(),
            ),
            Method::Corrected => crate::Error::Unsupported(
                "--scattering all: this §3 section was made without the Monte Carlo its table of the orders beyond the second is fitted to: make it with `SeaColour::with_orders_tally` (as `Pipeline::new` does)".into(),
            ),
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The fit recovers a field of its own terms exactly from the table's nodes.
    #[test]
    fn fit_recovers_its_terms() {
        let coef = [0.7, -0.2, 0.05, 0.3, -0.1, 0.02, 0.04];
        let basis: Vec<[f64; BASIS]> = (0..THETA_NODES * PHI_BINS)
            .map(|k| basis_at(node_direction(k / PHI_BINS, k % PHI_BINS), 1.1))
            .collect();
        let y: Vec<f64> = basis
            .iter()
            .map(|b| b.iter().zip(&coef).map(|(a, c)| a * c).sum())
            .collect();
        let got = fit(&basis, &y);
        for (g, c) in got.iter().zip(&coef) {
            assert!((g - c).abs() < 1e-9, "{got:?} vs {coef:?}");
        }
    }
}
