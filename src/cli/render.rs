//! `waterlight render`: one image of a scene (or, with `--frames`, an animation's frames,
//! [`super::frames::render_frames`]), with its EXR, statistics, pass trace and dumps.
use std::time::Instant;

use super::{check_formats, check_outputs, RenderArgs, Stats};
use crate::gl::Context;
use crate::output;
use crate::pipeline::{Pipeline, RenderOptions};
use crate::scene::PipelineKind;
use crate::Error;

pub(super) fn render(args: RenderArgs) -> Result<(), Error> {
    let RenderArgs {
        scene,
        output,
        exr,
        stats,
        backend,
        profile,
        trace_passes,
        scattering,
        dump_maps,
        dump_caustics,
        frames,
        shard,
    } = args;
    let Some(output) = output else {
        return Err(Error::Usage("render: -o/--output is required".into()));
    };
    let scene = scene.load()?;
    check_formats(&[
        (Some(&output), "png", "-o/--output"),
        (exr.as_ref(), "exr", "--exr"),
        (stats.as_ref(), "json", "--stats"),
        (trace_passes.as_ref(), "txt", "--trace-passes"),
    ])?;
    if let Some(range) = frames {
        return super::frames::render_frames(
            &scene,
            (backend, profile),
            range,
            shard.unwrap_or((0, 1)),
            &output,
            exr.as_deref(),
        );
    }
    check_outputs(&[Some(&output), exr.as_ref(), stats.as_ref(), trace_passes.as_ref()])?;
    if let Some(d) = &dump_maps {
        if !d.is_dir() {
            return Err(Error::Usage(format!("--dump-maps {}: not a directory", d.display())));
        }
    }
    if let Some(d) = &dump_caustics {
        if scene.pipeline != PipelineKind::Underwater {
            return Err(Error::Usage("--dump-caustics is for under-water (§4) scenes".into()));
        }
        if !d.is_dir() {
            return Err(Error::Usage(format!(
                "--dump-caustics {}: not a directory",
                d.display()
            )));
        }
    }
    let opts = RenderOptions { scattering, dump_maps };
    let t0 = Instant::now();
    let ctx = Context::new_with(backend, profile)?;
    if trace_passes.is_some() {
        ctx.enable_trace();
    }
    // The statistics' per-pass times need each pass timed to its end.
    ctx.set_profiling(stats.is_some());
    let pipeline = Pipeline::new(&ctx, &scene)?;
    let setup_ms = t0.elapsed().as_secs_f64() * 1e3;
    let t1 = Instant::now();
    let r = pipeline.render(&ctx, &opts)?;
    let render_ms = t1.elapsed().as_secs_f64() * 1e3;
    if let (Some(d), Pipeline::Underwater(p)) = (&dump_caustics, &pipeline) {
        p.dump_caustics(&ctx, d)?;
    }
    output::write_png(&output, &r.image, &scene.image.display())?;
    if let Some(p) = &exr {
        output::write_exr(p, &r.image)?;
    }
    if let Some(p) = &trace_passes {
        write_trace(&ctx, &scene, p)?;
    }
    let i = ctx.info();
    if let Some(p) = &stats {
        output::write_json(
            p,
            &Stats {
                scene: &scene.name,
                width: scene.image.width,
                height: scene.image.height,
                bands: &scene.bands.centres,
                backend: i.backend,
                profile: i.profile,
                display: &i.display,
                renderer: &i.renderer,
                gl_version: &i.version,
                passes: &r.timings,
                mean_rgb: r.image.mean(),
                setup_ms,
                render_ms,
                total_ms: t0.elapsed().as_secs_f64() * 1e3,
            },
        )?;
    }
    eprintln!(
        "rendered `{}` {}x{} on {} in {:.1} ms (setup {:.1} ms) → {}",
        scene.name,
        scene.image.width,
        scene.image.height,
        i.renderer,
        render_ms,
        setup_ms,
        output.display()
    );
    Ok(())
}

/// `--trace-passes`: the trace of every pass the context recorded, as plain text.
fn write_trace(ctx: &Context, scene: &crate::scene::Scene, p: &std::path::Path) -> Result<(), Error> {
    let text = format!(
        "# waterlight pass trace: scene `{}`, {}x{}, profile {}, {} ({})\n\n{}",
        scene.name,
        scene.image.width,
        scene.image.height,
        ctx.profile().name(),
        ctx.info().renderer,
        ctx.info().version,
        ctx.take_trace().join("\n")
    );
    output::write_atomic(p, |f| {
        use std::io::Write;
        f.write_all(text.as_bytes()).map_err(|source| output::OutputError::Io {
            path: p.to_path_buf(),
            source,
        })
    })?;
    Ok(())
}
