//! Running the commands parsed into [`Cli`]: one function per command.
use crate::gl::{BackendChoice, Context, Profile};
use crate::output::{self, Display, Image};
use crate::pipeline::{Pipeline, RenderOptions};
use crate::scene::{presets, PipelineKind, Scene};
use crate::sea_colour::Scattering;
use crate::Error;
use std::path::{Path, PathBuf};
use std::time::Instant;

use super::{check_formats, check_outputs, json_file, json_on_stdout, Cli, Command, ImageFormat, JsonOut, SceneArgs};

/// Runs the command `cli` holds.
pub fn run(cli: Cli) -> Result<(), Error> {
    if let Some(scene) = cli.command.scene_args().filter(|s| s.print_scene) {
        return scene.print();
    }
    match cli.command {
        Command::List { json } => list(json.as_ref()),
        Command::Info { backend, profile, json } => info(backend, profile, json.as_ref()),
        Command::Render(args) => super::render::render(args),
        Command::Reference {
            scene,
            exr,
            output,
            scattering,
            multiple,
            paths,
            seed,
        } => match (exr, multiple.as_ref().zip(paths)) {
            _ if !scene.method.is_empty() => Err(Error::Usage(
                "reference: --method chooses the GPU's method; the reference has one, the physics".into(),
            )),
            (None, None) => Err(Error::Usage("reference: --exr (or --multiple) is required".into())),
            (exr, multiple) => reference(
                &scene,
                scattering,
                (exr.as_ref(), output.as_ref()),
                multiple.map(|(m, n)| (m, n, seed)),
            ),
        },
        Command::Validate {
            scene,
            output,
            backend,
            profile,
            scattering,
            threshold,
            json,
        } => validate(
            &scene,
            scattering,
            (output.as_ref(), json.as_ref()),
            (backend, profile),
            threshold,
        ),
        Command::Bench {
            backend,
            profile,
            json,
            limits: true,
            ..
        } => bench_limits((backend, profile), json.as_ref()),
        Command::Bench {
            presets: names,
            runs,
            reference_size,
            gpu_only,
            backend,
            profile,
            json,
            defines,
            method,
            limits: false,
        } => bench(
            names,
            runs,
            (!gpu_only).then_some(reference_size),
            (backend, profile),
            json.as_ref(),
            (&defines, &method),
        ),
        Command::Converge {
            scene,
            backend,
            profile,
            json,
        } => converge(&scene, (backend, profile), json.as_ref()),
        Command::Diff {
            a,
            b,
            heatmap,
            threshold,
            json,
        } => diff(&a, &b, (heatmap.as_ref(), json.as_ref()), threshold),
    }
}

/// A preset as `list --json` gives it.
#[derive(serde::Serialize)]
struct PresetRow {
    name: &'static str,
    description: String,
    pipeline: PipelineKind,
    /// The image's width and height, pixels.
    size: [usize; 2],
}

/// `waterlight list`: the presets, a line each or (`--json`) an array.
fn list(json: Option<&JsonOut>) -> Result<(), Error> {
    check_formats(&[(json_file(json), "json", "--json")])?;
    check_outputs(&[json_file(json)])?;
    if let Some(j) = json {
        let rows = presets::PRESETS
            .iter()
            .map(|p| {
                let scene = Scene::load(p.name)?;
                Ok(PresetRow {
                    name: p.name,
                    description: presets::description(p),
                    pipeline: scene.pipeline,
                    size: [scene.image.width, scene.image.height],
                })
            })
            .collect::<Result<Vec<_>, Error>>()?;
        j.write(&rows)?;
        if j.is_stdout() {
            return Ok(());
        }
    }
    for p in presets::PRESETS {
        println!("{:<10} {}", p.name, presets::description(p));
    }
    Ok(())
}

/// `waterlight info`: the backend, renderer, version and limits, as aligned `key: value` lines
/// or (`--json`) the whole [`crate::gl::GlInfo`].
fn info(backend: BackendChoice, profile: Profile, json: Option<&JsonOut>) -> Result<(), Error> {
    check_formats(&[(json_file(json), "json", "--json")])?;
    check_outputs(&[json_file(json)])?;
    let ctx = Context::new_with(backend, profile)?;
    let i = ctx.info();
    if let Some(j) = json {
        j.write(i)?;
        if j.is_stdout() {
            return Ok(());
        }
    }
    // The backend as `--backend` spells it.
    let backend = serde_json::to_value(i.backend)
        .ok()
        .and_then(|v| v.as_str().map(str::to_string))
        .unwrap_or_else(|| format!("{:?}", i.backend));
    let mut rows: Vec<(&str, String)> = vec![
        ("backend", format!("{backend} — {}", i.display)),
        ("profile", i.profile.name().to_string()),
        ("vendor", i.vendor.clone()),
        ("renderer", i.renderer.clone()),
        ("version", i.version.clone()),
        ("GLSL", i.glsl_version.clone()),
        ("max texture", i.max_texture_size.to_string()),
        ("max renderbuffer", i.max_renderbuffer_size.to_string()),
        ("max viewport", format!("{}x{}", i.max_viewport[0], i.max_viewport[1])),
        ("colour attachments", i.max_color_attachments.to_string()),
        ("draw buffers", i.max_draw_buffers.to_string()),
        ("KHR_debug", i.khr_debug.to_string()),
        ("pipeline statistics", i.pipeline_statistics.to_string()),
    ];
    // The extensions the passes need (all present: the context checked them), a line each
    // under the first one's key.
    let needed = i.profile.required_extensions();
    let ext_width = needed.iter().map(|(e, _)| e.chars().count()).max().unwrap_or(0);
    for (k, (ext, why)) in needed.iter().enumerate() {
        let key = if k == 0 { "extensions needed" } else { "" };
        rows.push((key, format!("{ext:<ext_width$}  {why}")));
    }
    // The values start one column past the longest key and its colon.
    let width = rows.iter().map(|(k, _)| k.chars().count()).max().unwrap_or(0) + 2;
    for (key, value) in &rows {
        let key = if key.is_empty() {
            String::new()
        } else {
            format!("{key}:")
        };
        println!("{key:<width$}{value}");
    }
    Ok(())
}

/// `waterlight reference`: the CPU reference to `exr` (and `output`), and with `multiple`
/// (EXR, paths a pixel, seed) §3's Monte Carlo of all orders, each order its own layer. The
/// Monte Carlo run computes the reflection and the paths only, not the deterministic terms.
fn reference(
    scene: &SceneArgs,
    scattering: Scattering,
    (exr, output): (Option<&PathBuf>, Option<&PathBuf>),
    multiple: Option<(&PathBuf, usize, u64)>,
) -> Result<(), Error> {
    let scene = scene.load()?;
    let output_format = output.map(|p| ImageFormat::of(p, "-o/--output")).transpose()?;
    let mc_path = multiple.map(|(m, _, _)| m);
    check_formats(&[(exr, "exr", "--exr"), (mc_path, "exr", "--multiple")])?;
    check_outputs(&[exr, output, mc_path])?;
    if scattering.higher() {
        return Err(Error::Usage(
            "reference: --scattering all: the deterministic reference computes the single and second orders; all orders are --multiple's Monte Carlo".into(),
        ));
    }
    if let Some((_, n, _)) = multiple {
        // Refused before the reference renders (it can take minutes), not after.
        if scene.pipeline != PipelineKind::SeaColour {
            return Err(Error::Usage(format!(
                "--multiple is for sea-colour (§3) scenes (pipeline = \"sea_colour\"); `{}` has pipeline = {}",
                scene.name,
                serde_json::to_string(&scene.pipeline).unwrap_or_default()
            )));
        }
        if n == 0 {
            return Err(Error::Usage(
                "--paths: expected at least 1 path a pixel, found 0".into(),
            ));
        }
    }
    // Every output appears at the end, together, or none does.
    let mut batch = output::Batch::new();
    let mut summary = Vec::new();
    if let Some(exr) = exr {
        let t0 = Instant::now();
        let (image, _) = crate::reference::render(&scene, scattering, true)?;
        batch.exr(exr, &image)?;
        if let (Some(p), Some(f)) = (output, output_format) {
            f.stage(&mut batch, p, &image, &scene.image.display())?;
        }
        summary.push(format!(
            "reference `{}` in {:.1} s",
            scene.name,
            t0.elapsed().as_secs_f64()
        ));
    }
    if let Some((m, n, seed)) = multiple {
        let t1 = Instant::now();
        let layers = crate::reference::sea_colour::multiple_layers(&scene, n, seed, true)?;
        let named: Vec<(&str, &Image)> = layers.parts.iter().map(|(k, i)| (*k, i)).collect();
        batch.exr_with_layers(m, &layers.total, &named)?;
        let means: Vec<String> = layers
            .parts
            .iter()
            .map(|(k, i)| {
                let m = i.mean();
                format!("{k} [{:.4e}, {:.4e}, {:.4e}]", m[0], m[1], m[2])
            })
            .collect();
        summary.push(format!(
            "`{}` multiple scattering (Monte Carlo, {n} paths a pixel, seed {seed}) in {:.1} s (layer means, linear RGB: {})",
            scene.name,
            t1.elapsed().as_secs_f64(),
            means.join(", ")
        ));
    }
    batch.commit()?;
    let written: Vec<String> = [exr, output, mc_path]
        .into_iter()
        .flatten()
        .map(|p| p.display().to_string())
        .collect();
    eprintln!("{} → {}", summary.join(", "), written.join(", "));
    Ok(())
}

/// What `validate --json` gives: the run and the difference's figures.
#[derive(serde::Serialize)]
struct ValidateJson<'a> {
    scene: &'a str,
    method: crate::scene::Method,
    width: usize,
    height: usize,
    backend: crate::gl::BackendKind,
    profile: Profile,
    renderer: &'a str,
    gpu_ms: f64,
    reference_ms: f64,
    #[serde(flatten)]
    difference: output::DiffStats,
}

/// `waterlight validate`: GPU and reference, their difference, and GPU | reference | heat map;
/// with several `--method`s, a row (and a JSON object) each against the one reference.
fn validate(
    args: &SceneArgs,
    scattering: Scattering,
    (output, json): (Option<&PathBuf>, Option<&JsonOut>),
    (backend, profile): (BackendChoice, Profile),
    threshold: Option<f64>,
) -> Result<(), Error> {
    let scenes = args.load_each()?;
    if scattering.higher() {
        return Err(Error::Usage(
            "validate: --scattering all: the reference validate compares with has orders 1 and 2; compare all orders with `reference --multiple` and `diff`".into(),
        ));
    }
    check_formats(&[(output, "png", "-o/--output"), (json_file(json), "json", "--json")])?;
    check_outputs(&[output, json_file(json)])?;
    if output.is_some() && scenes.len() > 1 {
        return Err(Error::Usage(
            "validate -o: one --method (the image shows one GPU render)".into(),
        ));
    }
    let ctx = Context::new_with(backend, profile)?;
    let opts = RenderOptions {
        scattering,
        dump_maps: None,
    };
    // The reference has no method: the first scene's serves every method's.
    let t1 = Instant::now();
    let (reference, _) = crate::reference::render(&scenes[0], scattering, true)?;
    let ref_ms = t1.elapsed().as_secs_f64() * 1e3;
    let i = ctx.info();
    let mut rows = Vec::new();
    for scene in &scenes {
        let pipeline = Pipeline::new(&ctx, scene)?;
        let t0 = Instant::now();
        let gpu = pipeline.render(&ctx, &opts)?;
        let gpu_ms = t0.elapsed().as_secs_f64() * 1e3;
        let d = output::compare_displayed(&gpu.image, &reference, &scene.image.display())?;
        super::human(
            json,
            &format!(
                "{} ({} method): GPU {:.1} ms, reference {:.1} ms ({:.0}×): {d}",
                scene.name,
                scene.method,
                gpu_ms,
                ref_ms,
                ref_ms / gpu_ms
            ),
        );
        if let Some(p) = output {
            write_side_by_side(p, &gpu.image, &reference, &scene.image.display())?;
        }
        rows.push(ValidateJson {
            scene: &scene.name,
            method: scene.method,
            width: scene.image.width,
            height: scene.image.height,
            backend: i.backend,
            profile: i.profile,
            renderer: &i.renderer,
            gpu_ms,
            reference_ms: ref_ms,
            difference: d,
        });
    }
    if let Some(j) = json {
        match &rows[..] {
            [one] => j.write(one)?,
            all => j.write(&all)?,
        }
    }
    for row in &rows {
        super::check_threshold(
            &format!(
                "`{}` ({} method): the GPU image against the reference",
                row.scene, row.method
            ),
            row.difference.relative_rmse,
            threshold,
        )?;
    }
    Ok(())
}

/// `waterlight bench`: a row per preset (every thesis figure's when `names` is empty).
fn bench(
    names: Vec<String>,
    runs: usize,
    reference_size: Option<(usize, usize)>,
    (backend, profile): (BackendChoice, Profile),
    json: Option<&JsonOut>,
    (defines, methods): (&[crate::scene::Override], &[crate::scene::Method]),
) -> Result<(), Error> {
    check_formats(&[(json_file(json), "json", "--json")])?;
    check_outputs(&[json_file(json)])?;
    let names: Vec<String> = if names.is_empty() {
        presets::names()
            .into_iter()
            .filter(|n| crate::bench::thesis_time(n).is_some())
            .map(String::from)
            .collect()
    } else {
        names
    };
    // Every preset is loaded (its overrides checked) before the first is timed.
    let scenes = names
        .iter()
        .map(|n| {
            SceneArgs {
                scene: n.clone(),
                size: None,
                defines: defines.to_vec(),
                method: methods.to_vec(),
                print_scene: false,
            }
            .load_each()
        })
        .collect::<Result<Vec<Vec<Scene>>, Error>>()?
        .into_iter()
        .flatten()
        .collect::<Vec<Scene>>();
    let ctx = Context::new_with(backend, profile)?;
    let mut rows = Vec::new();
    let bar = crate::kit::progress::Phase::start(scenes.len(), "bench", "presets");
    for scene in &scenes {
        bar.set_what(&format!("bench {}", scene.name));
        let row = crate::bench::bench(&ctx, scene, runs, reference_size)?;
        super::human(json, &row.to_string());
        rows.push(row);
        bar.inc(1);
    }
    drop(bar);
    if let Some(j) = json {
        j.write(&rows)?;
    }
    Ok(())
}

/// `waterlight bench --limits`: the machine's limits alone.
fn bench_limits((backend, profile): (BackendChoice, Profile), json: Option<&JsonOut>) -> Result<(), Error> {
    check_formats(&[(json_file(json), "json", "--json")])?;
    check_outputs(&[json_file(json)])?;
    let ctx = Context::new_with(backend, profile)?;
    let limits = crate::bench::machine_limits(&ctx)?;
    super::human(json, &format!("machine limits: {limits}"));
    if let Some(j) = json {
        j.write(&limits)?;
    }
    Ok(())
}

/// `waterlight converge`: §3's GPU against its reference as planes, directions and the map
/// grid are refined.
fn converge(
    scene: &SceneArgs,
    (backend, profile): (BackendChoice, Profile),
    json: Option<&JsonOut>,
) -> Result<(), Error> {
    let scene = scene.load()?;
    check_formats(&[(json_file(json), "json", "--json")])?;
    check_outputs(&[json_file(json)])?;
    if scene.pipeline != PipelineKind::SeaColour {
        return Err(Error::Usage("converge is for sea-colour (§3) scenes".into()));
    }
    let ctx = Context::new_with(backend, profile)?;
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
    let mut table = format!(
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
        table += &format!(
            "\n{:>6} {:>8.2} {:>9} {:>6} {:>10.1} {:>11.2}% {:>15.2}%",
            r.planes,
            r.spacing,
            format!("{}x{}", r.n_theta, r.n_phi),
            r.map_stride,
            r.gpu_ms,
            r.relative_rmse * 100.0,
            r.scattered_relative_rmse * 100.0
        );
    }
    super::human(json, &table);
    if let Some(j) = json {
        j.write(&rows)?;
    }
    Ok(())
}

/// An image to compare: an EXR as it is (linear), a PNG decoded from sRGB to linear values
/// (display-referred: after its exposure and tone map).
fn read_image(path: &Path) -> Result<Image, Error> {
    let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("");
    if ext.eq_ignore_ascii_case("png") {
        let (w, h, rgb) = output::read_png_rgb8(path)?;
        let mut im = Image::new(w, h);
        for (i, p) in im.pixels.iter_mut().enumerate() {
            *p = [0, 1, 2].map(|c| output::srgb_eotf(rgb[i * 3 + c] as f32 / 255.0));
        }
        Ok(im)
    } else {
        Ok(output::read_exr(path)?)
    }
}

/// What `diff --json` gives: the images compared and the figures.
#[derive(serde::Serialize)]
struct DiffJson<'a> {
    a: &'a Path,
    b: &'a Path,
    #[serde(flatten)]
    difference: output::DiffStats,
}

/// `waterlight diff`: the error statistics of image `a` against image `b` (EXR or PNG), a heat
/// map, and a failure past `threshold`.
fn diff(
    a: &Path,
    b: &Path,
    (heatmap, json): (Option<&PathBuf>, Option<&JsonOut>),
    threshold: Option<f64>,
) -> Result<(), Error> {
    check_formats(&[(heatmap, "png", "--heatmap"), (json_file(json), "json", "--json")])?;
    check_outputs(&[heatmap, json_file(json)])?;
    let ia = read_image(a)?;
    let ib = read_image(b)?;
    let d = output::compare(&ia, &ib)?;
    if let Some(j) = json {
        j.write(&DiffJson { a, b, difference: d })?;
    }
    if !json_on_stdout(json) {
        println!("{d}");
    }
    if let Some(p) = heatmap {
        let hm = output::heatmap(&ia, &ib)?;
        output::write_png(p, &hm, &Display::default())?;
    }
    super::check_threshold(
        &format!("{} against {}", a.display(), b.display()),
        d.relative_rmse,
        threshold,
    )
}

/// GPU | reference | heat map, each display-mapped (the heat map as is).
fn write_side_by_side(path: &Path, gpu: &Image, reference: &Image, display: &Display) -> Result<(), Error> {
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
