//! Running the commands parsed into [`Cli`].
use crate::gl::Context;
use crate::kit::spectral_to_image;
use crate::output::{self, Display, Image};
use crate::pipeline::{Pipeline, RenderOptions};
use crate::scene::{presets, PipelineKind, Scene};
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
        Command::Render(args) => super::render::render(args),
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
            let (image, _) = crate::reference::render(&scene, scattering, true)?;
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
                crate::kit::check_finite("the Monte Carlo reference image", &scene.name, &img)?;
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
            let (reference, _) = crate::reference::render(&scene, scattering, true)?;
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
pub(super) fn check_formats(outputs: &[(Option<&PathBuf>, &str, &str)]) -> Result<(), Error> {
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

pub(super) fn check_outputs(paths: &[Option<&PathBuf>]) -> Result<(), Error> {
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
