//! `waterlight bench`: per preset, the GPU method's median time over several runs with the
//! per-pass breakdown, the precomputation, the CPU reference's time measured in the same run
//! (at a reduced size, scaled to the full size by pixel count; §5's at the full size), their
//! ratio, the error against
//! the reference, and the thesis's reported time with the ratio to it.
use std::time::Instant;

use serde::Serialize;

use crate::gl::Context;
use crate::output::compare_displayed;
use crate::pipeline::{Pipeline, RenderOptions};
use crate::scene::{PipelineKind, Scene};

mod convergence;
mod errors;
mod limits;

pub use convergence::{convergence, ConvergenceRow};
pub use errors::{comparison_times, error_breakdown, ErrorFigure, KindError};
pub use limits::{machine_limits, MachineLimits};

/// The thesis's reported time for a figure, seconds, and the machine it ran on.
pub fn thesis_time(name: &str) -> Option<(f64, &'static str)> {
    const P3: &str = "Pentium III 1 GHz + 3Dlabs Wildcat 4110";
    const P4: &str = "Pentium 4 2.8 GHz + NVIDIA Quadro4 900 XGL";
    Some(match name {
        "fig3a" | "fig3b" => (0.5, P3),
        "fig3c" => (2.0, P3),
        "fig8a" => (1.9, P4),
        "fig8b" => (2.7, P4),
        "fig12a" => (0.13, P4),
        "fig12b" => (0.23, P4),
        _ => return None,
    })
}

#[derive(Clone, Debug, Serialize)]
pub struct BenchRow {
    pub preset: String,
    /// The thesis's method as published, or the corrected one.
    pub method: crate::scene::Method,
    pub width: usize,
    pub height: usize,
    pub parameters: String,
    pub runs: usize,
    pub precompute_ms: f64,
    /// Frames as `render` runs them (passes not waited for one by one).
    pub gpu_median_ms: f64,
    /// Profiled frames: each pass timed to its end, no CPU work overlapped.
    pub profiled_median_ms: f64,
    pub gpu_min_ms: f64,
    pub gpu_max_ms: f64,
    /// Per pass its median time, what the GL pipeline did in it and the share of the
    /// machine's limits that is.
    pub passes: Vec<BenchPass>,
    /// The machine's limits, measured in this run ([`machine_limits`]).
    pub limits: MachineLimits,
    /// The CPU reference's run (none with `--gpu-only`).
    pub reference: Option<ReferenceRun>,
    pub thesis_s: Option<f64>,
    pub thesis_machine: Option<&'static str>,
    pub ratio_to_thesis: Option<f64>,
}

/// The row of a profiled frame's time outside its timed passes.
const REST: &str = "the rest of the frame (CPU: uniforms, the image's assembly)";

/// One pass of a [`BenchRow`]: its median time over the profiled runs, and its pipeline counts
/// (of the warm-up run; none for CPU work).
#[derive(Clone, Debug, Serialize)]
pub struct BenchPass {
    pub name: String,
    pub ms: f64,
    pub counts: Option<crate::gl::PipelineCounts>,
    /// Its fragments a second over the machine's blended-fill limit
    /// ([`MachineLimits::fill_fragments_per_s`]): 1 is a pass bound by the blending alone.
    pub fill_share: Option<f64>,
    /// Its primitives a second over the machine's small-triangle limit
    /// ([`MachineLimits::triangles_per_s`]). The limit's triangles are all drawn; a pass's
    /// primitives count before clipping and culling, so a share above 1 says most of them
    /// never reach the rasteriser.
    pub triangle_share: Option<f64>,
}

impl BenchPass {
    /// A pass's row: its shares of `limits` from its counts and time.
    fn new(name: String, ms: f64, counts: Option<crate::gl::PipelineCounts>, limits: &MachineLimits) -> BenchPass {
        let rate = |n: u64| n as f64 / (ms / 1e3);
        let share = |n: u64, limit: f64| (ms > 0.0).then(|| rate(n) / limit);
        BenchPass {
            fill_share: counts.and_then(|c| share(c.fragments, limits.fill_fragments_per_s)),
            triangle_share: counts.and_then(|c| share(c.primitives, limits.triangles_per_s)),
            name,
            ms,
            counts,
        }
    }
}

/// The reference's time and the GPU's error against it, in a [`BenchRow`].
#[derive(Clone, Debug, Serialize)]
pub struct ReferenceRun {
    pub size: [usize; 2],
    pub ms_measured: f64,
    /// Measured reference time scaled by pixel count to the full size.
    pub ms_full: f64,
    pub speedup: f64,
    /// GPU vs reference at the reference's size: the norm ratio over the whole image.
    pub relative_rmse: f64,
    /// The same with the sun's glints clamped, RMSE over the reference's mean
    /// ([`crate::output::DiffStats::glint_clamped_rmse_over_mean`]).
    pub glint_clamped_rmse_over_mean: f64,
    /// The mean ꟻLIP error of the display images ([`crate::output::DiffStats::flip_mean`]).
    pub flip_mean: f64,
    /// The error by part and against the matched comparisons ([`error_breakdown`]), a figure
    /// each.
    pub errors: Vec<ErrorFigure>,
    /// §5: the reference at the matched comparison's settings, timed (none for the others).
    pub comparison_reference: Option<ComparisonReferenceTime>,
}

/// §5's reference at the settings the matched comparison validates against, timed at the full
/// size ([`ReferenceRun::comparison_reference`]).
#[derive(Clone, Debug, Serialize)]
pub struct ComparisonReferenceTime {
    /// The image's width, pixels.
    pub width: usize,
    /// The image's height, pixels.
    pub height: usize,
    /// The whole reference, seconds.
    pub seconds: f64,
    /// Of which the objects' caustics, seconds.
    pub objects_seconds: f64,
    /// The objects' caustics' rays a square metre.
    pub rays_per_m2: f32,
    /// Their density-estimation radius, millimetres.
    pub radius_mm: f32,
    /// The image's rays a square metre.
    pub image_rays_per_m2: f32,
    /// Its time over the GPU's median.
    pub speedup: f64,
}

impl std::fmt::Display for ComparisonReferenceTime {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "reference at the comparison's settings, {}×{}: {:.1} s ({:.1} s the objects' caustics at {:.1e} rays/m², r = {} mm; the image at {:.0e} rays/m²): GPU is {:.0}× faster",
            self.width,
            self.height,
            self.seconds,
            self.objects_seconds,
            self.rays_per_m2,
            self.radius_mm,
            self.image_rays_per_m2,
            self.speedup
        )
    }
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    v[v.len() / 2]
}

fn parameters(s: &Scene) -> String {
    let p = &s.sea_colour;
    let grid = format!("surface grid {}×{}", s.surface.cells[0] + 1, s.surface.cells[1] + 1);
    match s.pipeline {
        PipelineKind::SeaColour => format!(
            "{} bands, {grid}, {} planes × {} m, n_d = {}×{}, sky {}×{} beams",
            s.bands.len(),
            p.planes,
            p.spacing,
            p.n_theta,
            p.n_phi,
            p.sky_theta,
            p.sky_phi
        ),
        PipelineKind::Underwater => format!(
            "{} bands, {grid}, {} planes × {} m, shadow map {}²",
            s.bands.len(),
            s.underwater.planes,
            s.underwater.spacing,
            s.underwater.shadow_map
        ),
        PipelineKind::SurfaceCaustics => {
            let q = &s.surface_caustics;
            format!(
                "{} bands, {grid}, {} slabs × {} m ({}² texels), floor {}², {} reflection slabs, {} reflected planes × {} m, shadow maps {}²",
                s.bands.len(),
                q.planes,
                q.spacing,
                q.slice_size,
                q.floor_size,
                q.reflection_planes,
                q.reflected_planes,
                q.reflected_spacing,
                q.shadow_map
            )
        }
        PipelineKind::Surface => format!("{} bands, {grid}", s.bands.len()),
    }
}

/// Benchmarks one scene: `runs` GPU renders and, unless `reference_size` is `None`, one
/// reference render at that size (§5: at the full size) with the error breakdown.
pub fn bench(
    ctx: &Context,
    scene: &Scene,
    runs: usize,
    reference_size: Option<(usize, usize)>,
) -> Result<BenchRow, crate::Error> {
    let opts = RenderOptions::for_method(scene.method);
    let limits = machine_limits(ctx)?;
    let pipeline = Pipeline::new(ctx, scene)?;
    // The warm-up frame counts what the GL pipeline does per pass; the others run without
    // the queries (llvmpipe is slower with them active). The frame times are of frames
    // as `render` runs them (no wait between passes, CPU work beside the GL where a pipeline
    // overlaps them); the per-pass times come from as many profiled frames (each pass timed to
    // its end, nothing overlapped), with what no pass timed as one more row.
    ctx.set_profiling(true);
    ctx.set_counting(true);
    let warm = pipeline.render(ctx, &opts);
    ctx.set_counting(false);
    let counted = warm?.timings;
    let mut per_pass: Vec<(String, Vec<f64>)> = Vec::new();
    let mut profiled = Vec::new();
    for _ in 0..runs.max(1) {
        let t0 = Instant::now();
        let mut r = pipeline.render(ctx, &opts)?;
        let wall = t0.elapsed().as_secs_f64() * 1e3;
        profiled.push(wall);
        let timed: f64 = r.timings.iter().map(|p| p.ms).sum();
        r.timings.push(crate::kit::PassTime {
            name: REST.into(),
            ms: (wall - timed).max(0.0),
            counts: None,
        });
        for p in r.timings {
            match per_pass.iter_mut().find(|(n, _)| *n == p.name) {
                Some((_, v)) => v.push(p.ms),
                None => per_pass.push((p.name, vec![p.ms])),
            }
        }
    }
    ctx.set_profiling(false);
    let mut times = Vec::new();
    for _ in 0..runs.max(1) {
        let t0 = Instant::now();
        pipeline.render(ctx, &opts)?;
        times.push(t0.elapsed().as_secs_f64() * 1e3);
    }
    let gpu_median_ms = median(&mut times.clone());
    let reference = match reference_size {
        Some(size) => Some(reference_run(ctx, scene, size, gpu_median_ms)?),
        None => None,
    };
    let thesis = thesis_time(&scene.name);
    Ok(BenchRow {
        preset: scene.name.clone(),
        method: scene.method,
        width: scene.image.width,
        height: scene.image.height,
        parameters: parameters(scene),
        runs: times.len(),
        precompute_ms: pipeline.precompute_ms(),
        gpu_median_ms,
        profiled_median_ms: median(&mut profiled),
        gpu_min_ms: times.iter().cloned().fold(f64::INFINITY, f64::min),
        gpu_max_ms: times.iter().cloned().fold(0.0, f64::max),
        passes: per_pass
            .into_iter()
            .map(|(name, mut v)| {
                let counts = counted.iter().find(|p| p.name == name).and_then(|p| p.counts);
                BenchPass::new(name, median(&mut v), counts, &limits)
            })
            .collect(),
        limits,
        reference,
        thesis_s: thesis.map(|t| t.0),
        thesis_machine: thesis.map(|t| t.1),
        ratio_to_thesis: thesis.map(|t| gpu_median_ms / 1e3 / t.0),
    })
}

/// The reference at `reference_size`, its time scaled to the full size, and the GPU's error
/// against it there.
fn reference_run(
    ctx: &Context,
    scene: &Scene,
    reference_size: (usize, usize),
    gpu_median_ms: f64,
) -> Result<ReferenceRun, crate::Error> {
    // Orders 1 and 2, as the reference it is compared with.
    let opts = RenderOptions::default();
    // Scaling by pixel count estimates the reference at the full size with the noise a pixel it
    // has at the reduced size: §3's cost is all per pixel; §4's is mostly its light tracing
    // (40 000 rays/m², the same time at any size), whose rays must grow with the pixel count
    // to keep a pixel's caustic noise. §5's reference estimates the caustic density over a fixed radius (10⁵
    // rays/m²), not per pixel, and costs little per pixel, so scaling a small render's time would
    // overstate it: it runs at the full size.
    let reference_size = match scene.pipeline {
        PipelineKind::SurfaceCaustics => (scene.image.width, scene.image.height),
        _ => reference_size,
    };
    let mut small = scene.clone();
    small.set_size(reference_size.0, reference_size.1)?;
    let gpu_small = Pipeline::new(ctx, &small)?.render(ctx, &opts)?;
    let t0 = Instant::now();
    let (reference, reference_spectral) =
        crate::reference::render(&small, crate::sea_colour::Scattering::Double, false)?;
    let ms_measured = t0.elapsed().as_secs_f64() * 1e3;
    let d = compare_displayed(&gpu_small.image, &reference, &scene.image.display())?;
    let scale = (scene.image.width * scene.image.height) as f64 / (reference_size.0 * reference_size.1) as f64;
    let errors = error_breakdown(ctx, &small, &reference_spectral)?;
    let comparison_reference = match scene.pipeline {
        PipelineKind::SurfaceCaustics => Some(validation_reference_time(scene, gpu_median_ms)?),
        _ => None,
    };
    Ok(ReferenceRun {
        size: [reference_size.0, reference_size.1],
        ms_measured,
        ms_full: ms_measured * scale,
        speedup: ms_measured * scale / gpu_median_ms,
        relative_rmse: d.relative_rmse,
        glint_clamped_rmse_over_mean: d.glint_clamped_rmse_over_mean,
        flip_mean: d.flip_mean,
        errors,
        comparison_reference,
    })
}

/// §5: the reference at the settings the matched comparison validates against
/// ([`crate::reference::surface_caustics::MatchedSettings`]), timed at the full size — what a
/// reference good to the 3% the GPU is held to costs, against the default reference's blur of
/// 1.8 cm.
fn validation_reference_time(scene: &Scene, gpu_median_ms: f64) -> Result<ComparisonReferenceTime, crate::Error> {
    use crate::reference::surface_caustics::{caustic_view, render_with, MatchedSettings};
    let set = MatchedSettings::default();
    let mut s = scene.clone();
    crate::surface_caustics::animate::at_time(&mut s)?;
    let t0 = Instant::now();
    caustic_view(&s, set.reference, None)?;
    let objects = t0.elapsed().as_secs_f64();
    render_with(&s, set.image_reference, false)?;
    let all = t0.elapsed().as_secs_f64();
    Ok(ComparisonReferenceTime {
        width: s.image.width,
        height: s.image.height,
        seconds: all,
        objects_seconds: objects,
        rays_per_m2: set.reference.rays_per_m2,
        radius_mm: set.reference.radius() * 1e3,
        image_rays_per_m2: set.image_reference.rays_per_m2,
        speedup: all * 1e3 / gpu_median_ms,
    })
}

impl std::fmt::Display for BenchRow {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        writeln!(
            f,
            "{} ({} method) — {}×{}: {}",
            self.preset, self.method, self.width, self.height, self.parameters
        )?;
        writeln!(
            f,
            "  precomputation (tables, CPU, once per scene): {:.0} ms",
            self.precompute_ms
        )?;
        writeln!(
            f,
            "  GPU method: median {:.1} ms over {} runs (min {:.1}, max {:.1}), {:.1} frames/s",
            self.gpu_median_ms,
            self.runs,
            self.gpu_min_ms,
            self.gpu_max_ms,
            1e3 / self.gpu_median_ms
        )?;
        writeln!(
            f,
            "  profiled (each pass waited for, CPU work in line): median {:.1} ms, by pass:",
            self.profiled_median_ms
        )?;
        // The pass table: each column as wide as its widest cell (the header's included);
        // the shares in per cent of the machine's limits (the figures alone, no sign).
        let percent = |s: Option<f64>| s.map_or(String::new(), |s| format!("{:.1}", s * 100.0));
        let rows: Vec<[String; 6]> = self
            .passes
            .iter()
            .map(|p| {
                let (prims, lanes) = match p.counts {
                    Some(c) => (c.primitives.to_string(), c.fragments.to_string()),
                    None => (String::new(), String::new()),
                };
                [
                    p.name.clone(),
                    format!("{:.1} ms", p.ms),
                    prims,
                    lanes,
                    percent(p.fill_share),
                    percent(p.triangle_share),
                ]
            })
            .collect();
        let header = [
            "pass",
            "median",
            "primitives",
            "FS lanes",
            "% of fill",
            "% of triangles",
        ]
        .map(String::from);
        let counted = self.passes.iter().any(|p| p.counts.is_some());
        let shown: Vec<&[String; 6]> = counted.then_some(&header).into_iter().chain(&rows).collect();
        let width = |c: usize| shown.iter().map(|r| r[c].chars().count()).max().unwrap_or(0);
        let w: [usize; 6] = std::array::from_fn(width);
        for r in &shown {
            let mut line = format!("    {:<w0$}", r[0], w0 = w[0]);
            for c in 1..6 {
                line += &format!("  {:>w$}", r[c], w = w[c]);
            }
            writeln!(f, "{}", line.trim_end())?;
        }
        writeln!(f, "  machine limits (measured in this run): {}", self.limits)?;
        if let Some(r) = &self.reference {
            if r.size == [self.width, self.height] {
                writeln!(
                    f,
                    "  CPU reference: {:.1} s at {}×{}; GPU is {:.0}× faster",
                    r.ms_measured / 1e3,
                    self.width,
                    self.height,
                    r.speedup
                )?;
            } else {
                writeln!(
                    f,
                    "  CPU reference: {:.1} s at {}×{} → {:.1} s at {}×{} (by pixel count: at equal noise a pixel); GPU is {:.0}× faster",
                    r.ms_measured / 1e3,
                    r.size[0],
                    r.size[1],
                    r.ms_full / 1e3,
                    self.width,
                    self.height,
                    r.speedup
                )?;
            }
            writeln!(
                f,
                "  GPU vs reference at {}×{}: relative RMSE {:.2}%, RMSE/mean with glints clamped {:.2}%, ꟻLIP {:.4}",
                r.size[0],
                r.size[1],
                r.relative_rmse * 100.0,
                r.glint_clamped_rmse_over_mean * 100.0,
                r.flip_mean
            )?;
            // §5's figures at several times say which.
            let mut times: Vec<f32> = r.errors.iter().filter_map(ErrorFigure::time_s).collect();
            times.dedup();
            for e in &r.errors {
                match e.time_s() {
                    Some(t) if times.len() > 1 => writeln!(f, "    t = {t:.1} s: {e}")?,
                    _ => writeln!(f, "    {e}")?,
                }
            }
            if let Some(c) = &r.comparison_reference {
                writeln!(f, "    {c}")?;
            }
        }
        if let (Some(t), Some(m), Some(r)) = (self.thesis_s, self.thesis_machine, self.ratio_to_thesis) {
            writeln!(f, "  thesis: {t} s ({m}); this run takes {r:.2}× the thesis's time")?;
        }
        Ok(())
    }
}
