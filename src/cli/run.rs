//! Running the commands parsed into [`Cli`].
use crate::gl::Context;
use crate::output::{self, Display, Image};
use crate::render::spectral_to_image;
use crate::render::{Pipeline, RenderOptions};
use crate::scene::{presets, PipelineKind, Scene};
use crate::sea_colour::Scattering;
use crate::Error;
use std::path::{Path, PathBuf};
use std::time::Instant;

use super::*;

pub fn run(cli: Cli) -> Result<(), Error> {
    match cli.command {
        Command::List => {
            for p in presets::PRESETS {
                println!("{:<10} {}", p.name, presets::description(p));
            }
            Ok(())
        }
        Command::Info { backend } => {
            let ctx = Context::new(backend)?;
            let i = ctx.info();
            println!("backend:          {:?} — {}", i.backend, i.display);
            println!("vendor:           {}", i.vendor);
            println!("renderer:         {}", i.renderer);
            println!("version:          {}", i.version);
            println!("GLSL:             {}", i.glsl_version);
            println!("max texture:      {}", i.max_texture_size);
            println!("max renderbuffer: {}", i.max_renderbuffer_size);
            println!("max viewport:     {}x{}", i.max_viewport[0], i.max_viewport[1]);
            println!(
                "colour attachments {} / draw buffers {}",
                i.max_color_attachments, i.max_draw_buffers
            );
            println!("KHR_debug:        {}", i.khr_debug);
            Ok(())
        }
        Command::Render {
            scene,
            output,
            exr,
            stats,
            backend,
            trace_passes,
            scattering,
            dump_maps,
            dump_caustics,
            frames,
            shard,
        } => {
            let scene = scene.load()?;
            check_formats(&[(Some(&output), "png", "-o/--output"), (exr.as_ref(), "exr", "--exr")])?;
            if let Some(range) = frames {
                return render_frames(&scene, backend, range, shard.unwrap_or((0, 1)), &output, exr.as_deref());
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
            let ctx = Context::new(backend)?;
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
            output::write_png(&output, &r.image, &display_of(&scene))?;
            if let Some(p) = &exr {
                output::write_exr(p, &r.image)?;
            }
            if let Some(p) = &trace_passes {
                let text = format!(
                    "# waterlight pass trace: scene `{}`, {}x{}, {} ({})\n\n{}",
                    scene.name,
                    scene.image.width,
                    scene.image.height,
                    ctx.info().renderer,
                    ctx.info().version,
                    ctx.take_trace().join("\n")
                );
                output::write_atomic(p, |f| {
                    use std::io::Write;
                    f.write_all(text.as_bytes()).map_err(|source| output::OutputError::Io {
                        path: p.clone(),
                        source,
                    })
                })?;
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
        Command::Reference {
            scene,
            exr,
            output,
            scattering,
            multiple,
            paths,
        } => {
            let scene = scene.load()?;
            check_formats(&[(Some(&exr), "exr", "--exr"), (output.as_ref(), "png", "-o/--output")])?;
            check_outputs(&[Some(&exr), output.as_ref(), multiple.as_ref()])?;
            let t0 = Instant::now();
            let (image, _) = reference_image(&scene, scattering, true)?;
            output::write_exr(&exr, &image)?;
            if let Some(p) = &output {
                output::write_png(p, &image, &display_of(&scene))?;
            }
            eprintln!(
                "reference `{}` in {:.1} s → {}",
                scene.name,
                t0.elapsed().as_secs_f64(),
                exr.display()
            );
            if let (Some(m), Some(n)) = (&multiple, paths) {
                if scene.pipeline != PipelineKind::SeaColour {
                    return Err(Error::Usage("--multiple is for sea-colour (§3) scenes".into()));
                }
                let t1 = Instant::now();
                let opts = crate::reference::sea_colour::ReferenceOptions {
                    mc_paths: n,
                    progress: true,
                    ..Default::default()
                };
                let r = crate::reference::sea_colour::render(&scene, &opts)?;
                let mc = r
                    .multiple
                    .as_ref()
                    .expect("mc_paths > 0 gives the multiple-scattering image");
                let total: Vec<f32> = mc.iter().zip(&r.reflected).map(|(a, b)| a + b).collect();
                let img = spectral_to_image(r.width, r.height, &scene.bands, &total);
                output::write_exr(m, &img)?;
                eprintln!(
                    "multiple scattering (MC, {n} paths a pixel) in {:.1} s → {}",
                    t1.elapsed().as_secs_f64(),
                    m.display()
                );
            }
            Ok(())
        }
        Command::Validate {
            scene,
            output,
            backend,
            scattering,
        } => {
            let scene = scene.load()?;
            check_formats(&[(output.as_ref(), "png", "-o/--output")])?;
            check_outputs(&[output.as_ref()])?;
            let ctx = Context::new(backend)?;
            let opts = RenderOptions {
                scattering,
                dump_maps: None,
            };
            let pipeline = Pipeline::new(&ctx, &scene)?;
            let t0 = Instant::now();
            let gpu = pipeline.render(&ctx, &opts)?;
            let gpu_ms = t0.elapsed().as_secs_f64() * 1e3;
            let t1 = Instant::now();
            let (reference, _) = reference_image(&scene, scattering, true)?;
            let ref_ms = t1.elapsed().as_secs_f64() * 1e3;
            let d = output::compare(&gpu.image, &reference)?;
            println!(
                "{}: GPU {:.1} ms, reference {:.1} ms ({:.0}×): {d}",
                scene.name,
                gpu_ms,
                ref_ms,
                ref_ms / gpu_ms
            );
            if let Some(p) = &output {
                write_side_by_side(p, &gpu.image, &reference, &display_of(&scene))?;
            }
            Ok(())
        }
        Command::Bench {
            presets: names,
            runs,
            reference_size,
            gpu_only,
            backend,
            json,
        } => {
            check_outputs(&[json.as_ref()])?;
            let names: Vec<String> = if names.is_empty() {
                presets::names()
                    .into_iter()
                    .filter(|n| crate::bench::thesis_time(n).is_some())
                    .map(String::from)
                    .collect()
            } else {
                names
            };
            let ctx = Context::new(backend)?;
            let mut rows = Vec::new();
            for n in &names {
                let scene = Scene::load(n)?;
                let row = crate::bench::bench(&ctx, &scene, runs, (!gpu_only).then_some(reference_size))?;
                println!("{row}");
                rows.push(row);
            }
            if let Some(p) = &json {
                output::write_json(p, &rows)?;
            }
            Ok(())
        }
        Command::Converge { scene, backend, json } => {
            let scene = scene.load()?;
            check_outputs(&[json.as_ref()])?;
            if scene.pipeline != PipelineKind::SeaColour {
                return Err(Error::Usage("converge is for sea-colour (§3) scenes".into()));
            }
            let ctx = Context::new(backend)?;
            let settings = [
                (8, 8, 16, 2),
                (16, 8, 16, 2),
                (24, 8, 16, 2),
                (32, 8, 16, 2),
                (64, 8, 16, 2),
                (32, 4, 8, 2),
                (32, 12, 16, 2),
                (32, 8, 16, 4),
                (32, 8, 16, 1),
                (24, 4, 8, 2),
                (24, 4, 8, 4),
            ];
            let (rows, ref_ms) = crate::bench::convergence(&ctx, &scene, &settings)?;
            println!(
                "{} at {}x{}; reference {:.1} s\n{:>6} {:>8} {:>9} {:>6} {:>10} {:>12} {:>16}",
                scene.name,
                scene.image.width,
                scene.image.height,
                ref_ms / 1e3,
                "planes",
                "spacing",
                "n_d",
                "stride",
                "GPU ms",
                "image RMSE",
                "scattered RMSE"
            );
            for r in &rows {
                println!(
                    "{:>6} {:>8.2} {:>9} {:>6} {:>10.1} {:>11.2}% {:>15.2}%",
                    r.planes,
                    r.spacing,
                    format!("{}x{}", r.n_theta, r.n_phi),
                    r.map_stride,
                    r.gpu_ms,
                    r.relative_rmse * 100.0,
                    r.scattered_relative_rmse * 100.0
                );
            }
            if let Some(p) = &json {
                output::write_json(p, &rows)?;
            }
            Ok(())
        }
        Command::Diff { a, b, heatmap } => {
            check_outputs(&[heatmap.as_ref()])?;
            let ia = output::read_exr(&a)?;
            let ib = output::read_exr(&b)?;
            let d = output::compare(&ia, &ib)?;
            println!("{d}");
            if let Some(p) = &heatmap {
                let hm = output::heatmap(&ia, &ib)?;
                output::write_png(p, &hm, &Display::default())?;
            }
            Ok(())
        }
    }
}

/// The CPU reference for the scene's pipeline (linear sRGB image, spectral values).
pub fn reference_image(scene: &Scene, scattering: Scattering, progress: bool) -> Result<(Image, Vec<f32>), Error> {
    match scene.pipeline {
        PipelineKind::Surface => crate::reference::above_water::render(scene, progress),
        PipelineKind::SeaColour => {
            let opts = crate::reference::sea_colour::ReferenceOptions {
                progress,
                ..Default::default()
            };
            let r = crate::reference::sea_colour::render(scene, &opts)?;
            let [s1, s2] = scattering.weights().map(|w| w > 0.0);
            let total = r.total(s1, s2);
            Ok((spectral_to_image(r.width, r.height, &scene.bands, &total), total))
        }
        PipelineKind::Underwater => crate::reference::underwater::render(scene, progress),
        PipelineKind::SurfaceCaustics => {
            let mut scene = scene.clone();
            crate::surface_caustics::animate::at_time(&mut scene)?;
            crate::reference::surface_caustics::render(&scene, progress)
        }
    }
}

/// GPU | reference | heat map, each display-mapped (the heat map as is).
pub fn write_side_by_side(path: &Path, gpu: &Image, reference: &Image, display: &Display) -> Result<(), Error> {
    let hm = output::heatmap(gpu, reference)?;
    let to_linear = |im: &Image, d: &Display| {
        let bytes = output::to_srgb8(im, d);
        let mut out = Image::new(im.width, im.height);
        for (i, p) in out.pixels.iter_mut().enumerate() {
            *p = [0, 1, 2].map(|c| output::srgb_eotf(bytes[i * 3 + c] as f32 / 255.0));
        }
        out
    };
    let a = to_linear(gpu, display);
    let b = to_linear(reference, display);
    let c = to_linear(&hm, &Display::default());
    let joined = Image::side_by_side(&[&a, &b, &c]);
    output::write_png(path, &joined, &Display::default())?;
    Ok(())
}

/// Refuses outputs whose directory does not exist, before any work is done.
/// Each image output's name ends in the format written there (case-insensitive): a PNG is not
/// written under `x.exr`, nor an EXR under `x.png`.
fn check_formats(outputs: &[(Option<&PathBuf>, &str, &str)]) -> Result<(), Error> {
    for (p, ext, flag) in outputs {
        let Some(p) = p else { continue };
        let found = p.extension().and_then(|e| e.to_str()).unwrap_or("");
        if !found.eq_ignore_ascii_case(ext) {
            let other = match *ext {
                "png" => " (an EXR goes to --exr)",
                _ => " (a PNG goes to -o/--output)",
            };
            return Err(Error::Usage(format!(
                "{flag} {}: writes {}; give a name ending in .{ext}{other}",
                p.display(),
                ext.to_uppercase()
            )));
        }
    }
    Ok(())
}

fn check_outputs(paths: &[Option<&PathBuf>]) -> Result<(), Error> {
    for p in paths.iter().flatten() {
        let dir = p
            .parent()
            .filter(|d| !d.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        if !dir.is_dir() {
            return Err(Error::Usage(format!(
                "{}: directory {} does not exist",
                p.display(),
                dir.display()
            )));
        }
    }
    Ok(())
}

/// `render --frames`: the shard's frames of an animated scene (`[animation]`), each written
/// whole: §5's pipeline is kept and given each frame's scene, the others are built per frame.
fn render_frames(
    scene: &Scene,
    backend: crate::gl::BackendChoice,
    range: std::ops::Range<usize>,
    shard: (usize, usize),
    output: &Path,
    exr: Option<&Path>,
) -> Result<(), Error> {
    use super::frames::{frame_path, shard_frames};
    if scene.animation.is_none() {
        return Err(Error::Usage(format!(
            "--frames: scene `{}` is not an animation (it has no [animation] table)",
            scene.name
        )));
    }
    // Check the patterns before any work.
    frame_path(output, 0)?;
    if let Some(e) = exr {
        frame_path(e, 0)?;
    }
    let list = shard_frames(range, shard);
    let mut anim = crate::surface_caustics::animate::Animation::new(scene)?;
    let ctx = Context::new(backend)?;
    let first = anim.scene_at(*list.first().unwrap_or(&0))?;
    let mut section = match scene.pipeline {
        PipelineKind::SurfaceCaustics => Some(crate::surface_caustics::SurfaceCaustics::new(&ctx, &first)?),
        _ => None,
    };
    let bar = indicatif::ProgressBar::new(list.len() as u64);
    bar.set_style(
        indicatif::ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} frames, {eta} left")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    bar.set_message(format!("{} shard {}/{}", scene.name, shard.0, shard.1));
    let display = display_of(scene);
    let t0 = Instant::now();
    for &k in &list {
        let s = anim.scene_at(k)?;
        let image = match &mut section {
            Some(p) => {
                p.set_scene(&s)?;
                p.render(&ctx)?.image
            }
            None => Pipeline::new(&ctx, &s)?.render(&ctx, &RenderOptions::default())?.image,
        };
        output::write_png(&frame_path(output, k)?, &image, &display)?;
        if let Some(e) = exr {
            output::write_exr(&frame_path(e, k)?, &image)?;
        }
        bar.inc(1);
    }
    bar.finish_and_clear();
    println!(
        "rendered {} frames of `{}` (shard {}/{}) on {} in {:.1} s → {}",
        list.len(),
        scene.name,
        shard.0,
        shard.1,
        ctx.info().renderer,
        t0.elapsed().as_secs_f64(),
        output.display()
    );
    Ok(())
}
