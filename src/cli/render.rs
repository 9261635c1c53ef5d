//! `waterlight render`: one image of a scene (or, with `--frames`, an animation's frames,
//! [`super::frames::render_frames`]), with its EXR, statistics, pass trace and dumps.
use std::time::Instant;

use super::{check_formats, check_outputs, json_file, ImageFormat, JsonOut, RenderArgs, Stats};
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
        json,
        backend,
        profile,
        trace_passes,
        scattering,
        dump_maps,
        dump_caustics,
        dump_area,
        dump_texel,
        frames,
        shard,
    } = args;
    if output.is_none() && exr.is_none() {
        return Err(Error::Usage(
            "render needs an image to write: -o/--output out.png|out.exr, or --exr out.exr".into(),
        ));
    }
    let scene = scene.load()?;
    // -o's format is its extension's; --exr is always EXR.
    let output_format = output
        .as_deref()
        .map(|p| ImageFormat::of(p, "-o/--output"))
        .transpose()?;
    check_formats(&[
        (exr.as_ref(), "exr", "--exr"),
        (stats.as_ref(), "json", "--stats"),
        (json_file(json.as_ref()), "json", "--json"),
        (trace_passes.as_ref(), "txt", "--trace-passes"),
    ])?;
    if let Some(range) = frames {
        // What a still writes beside its image is not written for every frame: refused, not
        // ignored.
        for (given, flag) in [
            (trace_passes.is_some(), "--trace-passes"),
            (dump_maps.is_some(), "--dump-maps"),
            (dump_caustics.is_some(), "--dump-caustics"),
        ] {
            if given {
                return Err(Error::Usage(format!(
                    "{flag} is for a still: with --frames, render the frame alone (its scene at that time) to get it"
                )));
            }
        }
        check_outputs(&[stats.as_ref(), json_file(json.as_ref())])?;
        return super::frames::render_frames(
            &scene,
            (backend, profile),
            (range, shard.unwrap_or((0, 1))),
            (output.as_deref().zip(output_format), exr.as_deref()),
            (stats.as_deref(), json.as_ref()),
        );
    }
    check_outputs(&[
        output.as_ref(),
        exr.as_ref(),
        stats.as_ref(),
        json_file(json.as_ref()),
        trace_passes.as_ref(),
    ])?;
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
    let scattering = crate::kit::Scattering::for_method(scattering, scene.method)?;
    let opts = RenderOptions { scattering, dump_maps };
    let t0 = Instant::now();
    let ctx = Context::new_with(backend, profile)?;
    if trace_passes.is_some() {
        ctx.enable_trace();
    }
    // The statistics' per-pass times need each pass timed to its end.
    ctx.set_profiling(stats.is_some() || json.is_some());
    let pipeline = Pipeline::new(&ctx, &scene)?;
    let setup_ms = t0.elapsed().as_secs_f64() * 1e3;
    let t1 = Instant::now();
    let r = pipeline.render(&ctx, &opts)?;
    let render_ms = t1.elapsed().as_secs_f64() * 1e3;
    if let (Some(d), Pipeline::Underwater(p)) = (&dump_caustics, &pipeline) {
        p.dump_caustics(&ctx, d)?;
        if dump_area {
            p.dump_area_average(d, dump_texel)?;
        }
    }
    // Every output appears at the end, together, or none does.
    let mut batch = output::Batch::new();
    if let (Some(p), Some(f)) = (&output, output_format) {
        f.stage(&mut batch, p, &r.image, &scene.image.display())?;
    }
    if let Some(p) = &exr {
        batch.exr(p, &r.image)?;
    }
    if let Some(p) = &trace_passes {
        batch.text(p, &trace_text(&ctx, &scene))?;
    }
    let i = ctx.info();
    let figures = Stats::new(
        &scene,
        i,
        None,
        (&r.timings, r.image.mean()),
        (setup_ms, render_ms, t0.elapsed().as_secs_f64() * 1e3),
    );
    if let Some(p) = &stats {
        batch.json(p, &figures)?;
    }
    if let Some(JsonOut::File(p)) = &json {
        batch.json(p, &figures)?;
    }
    batch.commit()?;
    if json.as_ref().is_some_and(JsonOut::is_stdout) {
        output::print_json(&figures)?;
    }
    eprintln!(
        "rendered `{}` {}x{} on {} in {:.1} ms (setup {:.1} ms) → {}",
        scene.name,
        scene.image.width,
        scene.image.height,
        i.renderer,
        render_ms,
        setup_ms,
        output
            .as_ref()
            .or(exr.as_ref())
            .map(|p| p.display().to_string())
            .unwrap_or_default()
    );
    Ok(())
}

/// `--trace-passes`: the trace of every pass the context recorded, as plain text.
fn trace_text(ctx: &Context, scene: &crate::scene::Scene) -> String {
    format!(
        "# waterlight pass trace: scene `{}`, method {}, {}x{}, profile {}, {} ({})\n\n{}",
        scene.name,
        scene.method,
        scene.image.width,
        scene.image.height,
        ctx.profile().name(),
        ctx.info().renderer,
        ctx.info().version,
        ctx.take_trace().join("\n")
    )
}
