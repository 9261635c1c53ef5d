//! `waterlight bench --limits`: what this machine's GL can do at most, measured by a
//! microbenchmark of a few seconds, so that a pass's rate reads as a share of it
//! ([`super::BenchPass::fill_share`], [`super::BenchPass::triangle_share`]).
//!
//! - blended fill: full-screen quads added (ONE, ONE) into an RGBA32F target, the rate of
//!   fragment-shader invocations as the pipeline statistics count them (the unit of a pass's
//!   `fragments`);
//! - small triangles: triangles of about two pixels scattered over the target, blended the same
//!   way, primitives a second (the unit of a pass's `primitives`);
//! - a draw call: one tiny triangle drawn many times in one pass, each draw binding its program
//!   and uniforms as the passes' draws do;
//! - read-back: the RGBA32F target read into memory (`FloatTarget::read_rgba`).
//!
//! Each is the median of a few repetitions, each timed from `glFinish` to `glFinish`. The
//! numbers are measured once a process for each GL renderer and kept ([`machine_limits`]).
use std::sync::Mutex;
use std::time::Instant;

use glam::Mat4;
use serde::Serialize;

use crate::gl::{Clear, Context, FloatTarget, Geometry, GlError, Pass, PassDesc, Primitive, Program, RenderState};

crate::uniforms! {
    /// The uniforms of `glsl/common/flat.vert` + `flat.frag`.
    struct FlatUniforms {
        transform: Mat4,
        colour: [f32; 4],
    }
}

/// The target's side, pixels (a multiple of llvmpipe's 4 × 4 blocks).
const SIDE: usize = 512;
/// Full-screen quads a fill repetition draws (instances of one draw).
const FILL_LAYERS: usize = 48;
/// Triangles a small-triangle repetition draws.
const SMALL_TRIANGLES: usize = 120_000;
/// Small triangles' legs, pixels.
const SMALL_LEG_PX: f32 = 2.0;
/// Draws a draw-call repetition issues.
const DRAWS: usize = 2000;
/// Repetitions of each measurement (the median is kept).
const REPEATS: usize = 5;

/// This machine's limits ([`machine_limits`]), measured on the GL renderer named.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MachineLimits {
    /// GL_RENDERER of the context measured.
    pub renderer: String,
    /// Blended RGBA32F fill: fragment-shader invocations a second (full-screen quads, blend
    /// ONE, ONE).
    pub fill_fragments_per_s: f64,
    /// Small triangles (about 2 px, blended into RGBA32F): primitives a second.
    pub triangles_per_s: f64,
    /// One draw call of a one-pixel triangle, program and uniforms bound: microseconds.
    pub draw_call_us: f64,
    /// RGBA32F read-back into memory: bytes a second.
    pub readback_bytes_per_s: f64,
    /// The same as the time of one 640 × 480 RGBA32F image, milliseconds.
    pub readback_ms_640x480: f64,
    /// How long the microbenchmark took, milliseconds.
    pub measured_in_ms: f64,
}

impl std::fmt::Display for MachineLimits {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "blended RGBA32F fill {:.0} M fragments/s, small triangles {:.2} M/s, a draw call {:.1} µs, RGBA32F read-back {:.2} GB/s ({:.1} ms a 640×480 image) — {}, measured in {:.1} s",
            self.fill_fragments_per_s / 1e6,
            self.triangles_per_s / 1e6,
            self.draw_call_us,
            self.readback_bytes_per_s / 1e9,
            self.readback_ms_640x480,
            self.renderer,
            self.measured_in_ms / 1e3
        )
    }
}

/// The limits measured so far in this process, by renderer.
static MEASURED: Mutex<Vec<MachineLimits>> = Mutex::new(Vec::new());

/// This machine's limits on `ctx`'s renderer: measured on the first call (a few seconds),
/// the same numbers after.
pub fn machine_limits(ctx: &Context) -> Result<MachineLimits, GlError> {
    let renderer = &ctx.info().renderer;
    if let Some(l) = MEASURED
        .lock()
        .ok()
        .and_then(|m| m.iter().find(|l| &l.renderer == renderer).cloned())
    {
        return Ok(l);
    }
    let l = measure(ctx)?;
    if let Ok(mut m) = MEASURED.lock() {
        m.push(l.clone());
    }
    Ok(l)
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    v[v.len() / 2]
}

/// Seconds `f` takes, from `glFinish` to `glFinish`, the median of [`REPEATS`].
fn timed(ctx: &Context, mut f: impl FnMut() -> Result<(), GlError>) -> Result<f64, GlError> {
    f()?; // warm-up: shader variants compiled, memory touched
    let mut t = Vec::new();
    for _ in 0..REPEATS {
        ctx.finish();
        let t0 = Instant::now();
        f()?;
        ctx.finish();
        t.push(t0.elapsed().as_secs_f64());
    }
    Ok(median(t))
}

/// Triangles of `leg` pixels (NDC over a `side`-pixel target), scattered by a fixed hash.
fn small_triangles(n: usize, side: usize, leg: f32) -> Vec<f32> {
    let px = 2.0 / side as f32;
    let mut v = Vec::with_capacity(n * 9);
    let mut h = 0x9e37_79b9u32;
    let mut next = || {
        h ^= h << 13;
        h ^= h >> 17;
        h ^= h << 5;
        (h >> 8) as f32 / (1u32 << 24) as f32
    };
    for _ in 0..n {
        let x = -1.0 + next() * (2.0 - leg * px);
        let y = -1.0 + next() * (2.0 - leg * px);
        v.extend_from_slice(&[x, y, 0.0, x + leg * px, y, 0.0, x, y + leg * px, 0.0]);
    }
    v
}

fn measure(ctx: &Context) -> Result<MachineLimits, GlError> {
    let start = Instant::now();
    let program: Program<FlatUniforms> =
        Program::new(ctx, crate::glsl!("common/flat.vert"), crate::glsl!("common/flat.frag"))?;
    let target = FloatTarget::new(ctx, "bench: limits", SIDE, SIDE)?;
    let quad = [
        -1.0f32, -1.0, 0.0, 1.0, -1.0, 0.0, 1.0, 1.0, 0.0, -1.0, -1.0, 0.0, 1.0, 1.0, 0.0, -1.0, 1.0, 0.0,
    ];
    let quad = Geometry::new(
        ctx,
        "limits: full-screen quad",
        Primitive::Triangles,
        &[(0, 3, &quad)],
        None,
    )?;
    let small = small_triangles(SMALL_TRIANGLES, SIDE, SMALL_LEG_PX);
    let small = Geometry::new(
        ctx,
        "limits: small triangles",
        Primitive::Triangles,
        &[(0, 3, &small)],
        None,
    )?;
    let dot = small_triangles(1, SIDE, 1.0);
    let dot = Geometry::new(
        ctx,
        "limits: one-pixel triangle",
        Primitive::Triangles,
        &[(0, 3, &dot)],
        None,
    )?;
    let u = FlatUniforms {
        transform: Mat4::IDENTITY,
        colour: [1e-3; 4],
    };
    // One blended pass drawing `geo` `instances` times, or `draws` separate draws.
    let pass = |geo: &Geometry, instances: usize, draws: usize| -> Result<(), GlError> {
        let mut p = Pass::begin(
            ctx,
            PassDesc {
                name: "bench: limits",
                thesis: "-",
                target: &target,
                clear: Clear::ALL,
                state: RenderState::ADDITIVE,
            },
        )?;
        for _ in 0..draws {
            p.draw(&program, geo, &u, instances)?;
        }
        p.end()
    };
    // The pipeline's own counts of what a repetition does (counting is off while timing: the
    // queries slow llvmpipe); where the driver has none, the geometric counts.
    let was_counting = ctx.counting();
    ctx.set_counting(true);
    let (_, fill_counts) = ctx.pipeline_counts(|| pass(&quad, FILL_LAYERS, 1))?;
    let (_, small_counts) = ctx.pipeline_counts(|| pass(&small, 1, 1))?;
    ctx.set_counting(was_counting);
    let fill_fragments = fill_counts.map_or((FILL_LAYERS * SIDE * SIDE) as f64, |c| c.fragments as f64);
    let triangles = small_counts.map_or(SMALL_TRIANGLES as f64, |c| c.primitives as f64);
    // The clear of each pass is in every time: a small part of the fill (one write of the
    // target against FILL_LAYERS blended ones), kept as every pass of the pipelines pays it.
    let fill_s = timed(ctx, || pass(&quad, FILL_LAYERS, 1))?;
    let small_s = timed(ctx, || pass(&small, 1, 1))?;
    let empty_s = timed(ctx, || pass(&dot, 1, 0))?;
    let draws_s = timed(ctx, || pass(&dot, 1, DRAWS))?;
    pass(&quad, 1, 1)?;
    let read_s = timed(ctx, || target.read_rgba(ctx).map(|_| ()))?;
    let bytes = (SIDE * SIDE * 16) as f64;
    let readback_bytes_per_s = bytes / read_s;
    Ok(MachineLimits {
        renderer: ctx.info().renderer.clone(),
        fill_fragments_per_s: fill_fragments / fill_s,
        triangles_per_s: triangles / small_s,
        draw_call_us: ((draws_s - empty_s).max(0.0) / DRAWS as f64) * 1e6,
        readback_bytes_per_s,
        readback_ms_640x480: (640.0 * 480.0 * 16.0) / readback_bytes_per_s * 1e3,
        measured_in_ms: start.elapsed().as_secs_f64() * 1e3,
    })
}
