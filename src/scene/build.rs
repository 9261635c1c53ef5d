//! Validation: raw TOML values → a typed [`Scene`], with an error naming file, key and the
//! expected value for anything out of range.
use glam::Vec3;

use super::build_bottom::build_bottom;
use super::build_parts::{build_surface, build_water};
use super::check::{short, Ctx};
use super::raw::*;
use super::*;

/// Validates a raw scene table by table, in this order (the first error is the one reported).
/// With the scene, the TOML of every value it was made from, as given or defaulted.
pub(super) fn build(
    raw: RawScene,
    file: &str,
    base_dir: Option<&std::path::Path>,
) -> Result<(Scene, toml::Table), SceneError> {
    let c = Ctx::new(file);
    c.record("name", raw.name.as_deref().unwrap_or("unnamed"));
    c.record("description", raw.description.as_deref().unwrap_or_default());
    let pipeline = build_pipeline(&c, raw.pipeline.as_deref())?;
    let method = build_method(&c, raw.method.as_deref())?;
    let used = TablesGiven::of(&raw);
    let image = build_image(&c, raw.image)?;
    let camera = build_camera(&c, raw.camera)?;
    let sun = build_sun(&c, raw.sun)?;
    let sky = build_sky(&c, raw.sky)?;
    let water = build_water(&c, raw.water)?;
    let surface = build_surface(&c, raw.surface)?;
    let bottom = build_bottom(&c, raw.bottom, base_dir)?;
    let underwater = build_underwater(&c, raw.underwater.unwrap_or_default(), method)?;
    let surface_caustics = build_surface_caustics(&c, raw.surface_caustics.unwrap_or_default())?;
    let n_objects = raw.objects.as_ref().map_or(0, |o| o.len());
    let animation = build_animation(&c, raw.animation, n_objects)?;
    check_ripple_time(&c, &surface, animation.as_ref())?;
    let objects = build_objects(&c, &raw.objects.unwrap_or_default(), base_dir)?;
    let sea_colour = build_sea_colour(&c, raw.sea_colour.unwrap_or_default())?;
    let bands = build_bands(&c, raw.spectrum)?;
    check_tables_used(&c, pipeline, used)?;
    check_camera_above_floor(&c, &camera, &bottom)?;
    // Each method's table is validated (and defaulted) in every scene; only the scene's own
    // method's belongs in the scene as read.
    for (table, users) in PIPELINE_TABLES {
        if !users.contains(&pipeline) {
            c.forget(table);
        }
    }
    let scene = Scene {
        // Printed in messages: control characters escaped (`\n`, `\u{1b}`).
        name: raw.name.map_or_else(|| "unnamed".into(), |n| escape_controls(&n)),
        description: raw.description.unwrap_or_default(),
        pipeline,
        method,
        image,
        camera,
        sun,
        sky,
        water,
        surface,
        bottom,
        bands,
        sea_colour,
        underwater,
        surface_caustics,
        animation,
        objects,
    };
    Ok((scene, c.into_read()))
}

/// `pipeline = …`.
fn build_pipeline(c: &Ctx, pipeline: Option<&str>) -> Result<PipelineKind, SceneError> {
    Ok(
        match c.choice(
            "pipeline",
            pipeline,
            "surface",
            &["surface", "sea_colour", "underwater", "surface_caustics"],
        )? {
            "sea_colour" => PipelineKind::SeaColour,
            "underwater" => PipelineKind::Underwater,
            "surface_caustics" => PipelineKind::SurfaceCaustics,
            _ => PipelineKind::Surface,
        },
    )
}

/// `method = …`.
fn build_method(c: &Ctx, method: Option<&str>) -> Result<Method, SceneError> {
    Ok(match c.choice("method", method, "thesis", &["thesis", "corrected"])? {
        "corrected" => Method::Corrected,
        _ => Method::Thesis,
    })
}

/// A finer switch set against the scene's method: the render is then neither method, which a
/// warning says (the value is used).
fn warn_against_method(c: &Ctx, key: &str, given: Option<&str>, method: Method, methods_value: &str) {
    if let Some(v) = given.filter(|&v| v != methods_value) {
        log::warn!(
            "{}: `{key} = \"{v}\"` departs from method = \"{method}\" (which takes \"{methods_value}\"): \
             the image is neither the thesis's method nor the corrected one",
            c.file()
        );
    }
}

/// `text` with its control characters escaped (`\n`, `\u{1b}`), the rest as it is.
fn escape_controls(text: &str) -> String {
    text.chars()
        .map(|ch| {
            if ch.is_control() {
                ch.escape_debug().to_string()
            } else {
                ch.to_string()
            }
        })
        .collect()
}

/// A camera under the floor sees nothing the methods model: refused, naming the floor's depth
/// under the camera (metres).
fn check_camera_above_floor(c: &Ctx, camera: &Camera, bottom: &Bottom) -> Result<(), SceneError> {
    let p = camera.position;
    match super::geometry::floor_depth(bottom, p.truncate()) {
        Some(depth) if p.z < -depth => Err(c.err(
            "camera.position",
            format!(
                "a camera above the floor, which lies {} m deep under it (z > {})",
                short(depth as f64),
                short(-depth as f64)
            ),
            format!("z = {}", short(p.z as f64)),
        )),
        _ => Ok(()),
    }
}

/// Which of the tables that only some methods use a scene file gives.
#[derive(Clone, Copy)]
struct TablesGiven {
    sea_colour: bool,
    underwater: bool,
    surface_caustics: bool,
    objects: bool,
}

impl TablesGiven {
    fn of(raw: &RawScene) -> TablesGiven {
        TablesGiven {
            sea_colour: raw.sea_colour.is_some(),
            underwater: raw.underwater.is_some(),
            surface_caustics: raw.surface_caustics.is_some(),
            objects: raw.objects.as_ref().is_some_and(|o| !o.is_empty()),
        }
    }
}

/// The tables (and `[[objects]]`) that only some methods use, with those methods.
const PIPELINE_TABLES: [(&str, &[PipelineKind]); 4] = [
    ("sea_colour", &[PipelineKind::SeaColour]),
    ("underwater", &[PipelineKind::Underwater]),
    ("surface_caustics", &[PipelineKind::SurfaceCaustics]),
    ("objects", &[PipelineKind::Underwater, PipelineKind::SurfaceCaustics]),
];

/// Tables and objects only one method uses are refused in a scene of another, naming the
/// table and the scene's pipeline: nothing in a scene file is silently ignored. Checked after
/// every table's values (an out-of-range value is reported as that first).
fn check_tables_used(c: &Ctx, pipeline: PipelineKind, given: TablesGiven) -> Result<(), SceneError> {
    use PipelineKind::*;
    let name = |p: PipelineKind| match p {
        Surface => "surface",
        SeaColour => "sea_colour",
        Underwater => "underwater",
        SurfaceCaustics => "surface_caustics",
    };
    for (table, users) in PIPELINE_TABLES {
        let present = match table {
            "sea_colour" => given.sea_colour,
            "underwater" => given.underwater,
            "surface_caustics" => given.surface_caustics,
            _ => given.objects,
        };
        if present && !users.contains(&pipeline) {
            let users: Vec<String> = users.iter().map(|&p| format!("pipeline = \"{}\"", name(p))).collect();
            let shown = if table == "objects" {
                "[[objects]]".to_string()
            } else {
                format!("[{table}]")
            };
            return Err(c.err(
                table,
                format!("no {shown} in this scene: only {} uses it", users.join(" or ")),
                format!("{shown} with pipeline = \"{}\"", name(pipeline)),
            ));
        }
    }
    Ok(())
}

/// `[image]`.
fn build_image(c: &Ctx, img: Option<RawImage>) -> Result<ImageSettings, SceneError> {
    let img = img.unwrap_or(RawImage {
        width: None,
        height: None,
        exposure: None,
        tonemap: None,
        white: None,
    });
    Ok(ImageSettings {
        width: c.int("image.width", img.width, 640, 1, MAX_IMAGE_SIDE as i64)?,
        height: c.int("image.height", img.height, 480, 1, MAX_IMAGE_SIDE as i64)?,
        exposure: c.num("image.exposure", img.exposure, 1.0, 0.0, 1e9, true)?,
        tonemap: match c.choice(
            "image.tonemap",
            img.tonemap.as_deref(),
            "reinhard",
            &["clamp", "reinhard"],
        )? {
            "clamp" => ToneMap::Clamp,
            _ => ToneMap::Reinhard,
        },
        white: c.num("image.white", img.white, 4.0, 0.0, 1e9, true)?,
    })
}

/// `[camera]`: its position, target and up direction, then its projection and clip planes.
fn build_camera(c: &Ctx, cam: RawCamera) -> Result<Camera, SceneError> {
    let position = c.vec3("camera.position", cam.position)?;
    let look_at = c.vec3("camera.look_at", cam.look_at)?;
    let up = c.vec3("camera.up", cam.up.unwrap_or([0.0, 0.0, 1.0]))?;
    if (look_at - position).length() < 1e-6 {
        return Err(c.err(
            "camera.look_at",
            "a point different from camera.position",
            format!("{:?}", cam.look_at),
        ));
    }
    if (look_at - position).normalize().cross(up.normalize_or_zero()).length() < 1e-4 {
        return Err(c.err(
            "camera.up",
            "a direction not parallel to the view direction",
            format!("{:?}", cam.up),
        ));
    }
    let projection = match c.choice(
        "camera.projection",
        cam.projection.as_deref(),
        "perspective",
        &["perspective", "orthographic"],
    )? {
        "perspective" => {
            if cam.height.is_some() {
                return Err(c.err(
                    "camera.height",
                    "no `height` for a perspective camera (use fov_deg)",
                    "height",
                ));
            }
            Projection::Perspective {
                fov_y: c
                    .num("camera.fov_deg", cam.fov_deg, 45.0, 0.0, 180.0, true)?
                    .to_radians(),
            }
        }
        _ => {
            if cam.fov_deg.is_some() {
                return Err(c.err(
                    "camera.fov_deg",
                    "no `fov_deg` for an orthographic camera (use height)",
                    "fov_deg",
                ));
            }
            Projection::Orthographic {
                height: c.num("camera.height", cam.height, 10.0, 0.0, 1e6, true)?,
            }
        }
    };
    let near = c.num("camera.near", cam.near, 0.05, 0.0, 1e6, true)?;
    let far = c.num("camera.far", cam.far, 5000.0, near as f64, 1e7, true)?;
    Ok(Camera {
        projection,
        position,
        look_at,
        up: up.normalize(),
        near,
        far,
    })
}

/// `[sun]`: degrees in the file, radians in the scene.
fn build_sun(c: &Ctx, sun: Option<RawSun>) -> Result<Sun, SceneError> {
    let sun = sun.unwrap_or(RawSun {
        zenith_deg: None,
        azimuth_deg: None,
        irradiance: None,
    });
    Ok(Sun {
        zenith: c
            .num("sun.zenith_deg", sun.zenith_deg, 30.0, 0.0, 90.0, false)?
            .to_radians(),
        azimuth: c
            .num("sun.azimuth_deg", sun.azimuth_deg, 0.0, -360.0, 360.0, false)?
            .to_radians(),
        irradiance: c.num("sun.irradiance", sun.irradiance, 1.8, 0.0, 1e6, false)?,
    })
}

/// `[sky]`.
fn build_sky(c: &Ctx, sky: Option<RawSky>) -> Result<Sky, SceneError> {
    let sky = sky.unwrap_or(RawSky {
        model: None,
        turbidity: None,
        scale: None,
        radiance: None,
    });
    Ok(
        match c.choice(
            "sky.model",
            sky.model.as_deref(),
            "preetham",
            &["preetham", "none", "uniform"],
        )? {
            "none" => Sky::None,
            "uniform" => Sky::Uniform {
                radiance: c.num("sky.radiance", sky.radiance, 0.05, 0.0, 1e6, false)?,
            },
            _ => Sky::Preetham {
                turbidity: c.num("sky.turbidity", sky.turbidity, 2.5, 1.7, 10.0, false)?,
                scale: c.num("sky.scale", sky.scale, 1.0, 0.0, 1e6, false)?,
            },
        },
    )
}

/// `[underwater]` (§4).
fn build_underwater(c: &Ctx, uw: RawUnderwater, method: Method) -> Result<UnderwaterParams, SceneError> {
    let phase_at = match method {
        Method::Thesis => "vertex",
        Method::Corrected => "fragment",
    };
    warn_against_method(c, "underwater.phase_at", uw.phase_at.as_deref(), method, phase_at);
    Ok(UnderwaterParams {
        planes: c.int("underwater.planes", uw.planes, 24, 1, 256)?,
        spacing: c.num("underwater.spacing", uw.spacing, 0.5, 0.0, 1e3, true)?,
        shadow_map: c.int("underwater.shadow_map", uw.shadow_map, 1024, 16, 8192)?,
        phase_at: match c.choice(
            "underwater.phase_at",
            uw.phase_at.as_deref(),
            phase_at,
            &["fragment", "vertex"],
        )? {
            "vertex" => PhaseAt::Vertex,
            _ => PhaseAt::Fragment,
        },
    })
}

/// `[surface_caustics]` (§5).
fn build_surface_caustics(c: &Ctx, sc5: RawSurfaceCaustics) -> Result<SurfaceCausticsParams, SceneError> {
    Ok(SurfaceCausticsParams {
        planes: c.int("surface_caustics.planes", sc5.planes, 12, 1, 128)?,
        spacing: c.num("surface_caustics.spacing", sc5.spacing, 0.05, 0.0, 100.0, true)?,
        slice_size: c.int("surface_caustics.slice_size", sc5.slice_size, 256, 8, 4096)?,
        floor_size: c.int("surface_caustics.floor_size", sc5.floor_size, 1024, 8, 8192)?,
        reflection_planes: c.int("surface_caustics.reflection_planes", sc5.reflection_planes, 16, 1, 128)?,
        reflected_planes: c.int("surface_caustics.reflected_planes", sc5.reflected_planes, 8, 1, 128)?,
        reflected_spacing: c.num(
            "surface_caustics.reflected_spacing",
            sc5.reflected_spacing,
            0.1,
            0.0,
            100.0,
            true,
        )?,
        shadow_map: c.int("surface_caustics.shadow_map", sc5.shadow_map, 1024, 16, 8192)?,
    })
}

/// `[animation]` and its `[animation.drop]`, which needs one of the scene's `n_objects`.
fn build_animation(c: &Ctx, a: Option<RawAnimation>, n_objects: usize) -> Result<Option<AnimationSpec>, SceneError> {
    let Some(a) = a else { return Ok(None) };
    Ok(Some(AnimationSpec {
        fps: c.num("animation.fps", a.fps, 30.0, 0.0, 1e4, true)?,
        frames: c.int("animation.frames", a.frames, 120, 1, 1_000_000)?,
        drop: match a.drop {
            None => None,
            Some(d) => {
                if n_objects == 0 {
                    return Err(c.err("animation.drop", "an [[objects]] entry to drop", "no objects"));
                }
                Some(DropSpec {
                    object: c.int("animation.drop.object", d.object, 0, 0, n_objects as i64 - 1)?,
                    height: c.num("animation.drop.height", d.height, 0.5, 0.0, 1e3, true)?,
                    water_drag: c.num("animation.drop.water_drag", d.water_drag, 6.0, 0.0, 1e4, true)?,
                })
            }
        },
    }))
}

/// The most grid-sample updates (samples × substeps of the damped wave equation) that the
/// simulation up to a still frame may take: about 2.5 s at the 0.8e9 updates a second measured
/// on one core of the project's 2-core machine (fig12a's 129² grid). `time = 1e6` on the default
/// grid would be 5e11 updates, ten minutes.
pub const MAX_RIPPLE_UPDATES: f64 = 2e9;

/// A ripple surface is simulated from rest to `surface.time`: the time is held to the
/// animation's length (frames / fps), and to what the simulation does in a few seconds
/// ([`MAX_RIPPLE_UPDATES`]: its cost grows with the time, the grid and the wave speed).
fn check_ripple_time(c: &Ctx, surface: &SurfaceSpec, animation: Option<&AnimationSpec>) -> Result<(), SceneError> {
    let Some(r) = surface.ripples else {
        return Ok(());
    };
    let len = animation.map_or(0.0, |a| a.frames as f64 / f64::from(a.fps));
    let t = f64::from(surface.time);
    if !(0.0..=len).contains(&t) {
        return Err(c.err(
            "surface.time",
            format!(
                "a time in [0, {}] s for kind = \"ripples\": the animation's length, animation.frames / animation.fps (without an [animation] the water stays still)",
                short(len)
            ),
            short(t),
        ));
    }
    let params = crate::surface::RippleParams {
        min: surface.min,
        max: surface.max,
        cells: surface.cells,
        wave_speed: r.wave_speed,
        damping: r.damping,
    };
    // The still frame is frame round(t · fps), reached frame by frame from t = 0.
    let fps = f64::from(animation.map_or(30.0, |a| a.fps));
    let per_frame = params.frame_updates(fps);
    let last = (MAX_RIPPLE_UPDATES / per_frame).floor();
    if (t * fps).round() > last {
        return Err(c.err(
            "surface.time",
            format!(
                "a time of at most {} s for kind = \"ripples\" on this grid: the water is simulated from t = 0 at {} sample updates a simulated second ({}x{} samples, wave speed {} m/s, {} fps), and over {} updates would take more than a few seconds",
                short((last / fps * 1e3).floor() / 1e3),
                short((per_frame * fps).round()),
                surface.cells[0] + 1,
                surface.cells[1] + 1,
                r.wave_speed,
                animation.map_or(30.0, |a| a.fps),
                short(MAX_RIPPLE_UPDATES)
            ),
            short(t),
        ));
    }
    Ok(())
}

/// `[[objects]]`: degrees in the file, radians in the scene; OBJ paths joined to `base_dir`.
fn build_objects(
    c: &Ctx,
    raw: &[RawObject],
    base_dir: Option<&std::path::Path>,
) -> Result<Vec<ObjectSpec>, SceneError> {
    let mut objects = Vec::new();
    for (i, o) in raw.iter().enumerate() {
        let k = |f: &str| format!("objects[{i}].{f}");
        if o.model.trim().is_empty() {
            return Err(c.err(&k("model"), "a model name (teapot, lion) or an OBJ file path", "\"\""));
        }
        let rot = o.rotation_deg.unwrap_or([0.0; 3]);
        // Models other than the shipped ones are OBJ files, relative to the scene file's folder.
        let model = match (o.model.as_str(), base_dir) {
            ("teapot" | "lion", _) | (_, None) => o.model.clone(),
            (path, Some(dir)) => dir.join(path).display().to_string(),
        };
        match model.as_str() {
            "teapot" | "lion" => c.record(&k("model"), model.as_str()),
            path => c.record_path(&k("model"), std::path::Path::new(path)),
        }
        objects.push(ObjectSpec {
            model,
            position: c.vec3(&k("position"), o.position.unwrap_or([0.0; 3]))?,
            scale: c.num(&k("scale"), o.scale, 1.0, 0.0, 1e6, true)?,
            rotation: Vec3::new(
                c.num(&k("rotation_deg[0]"), Some(rot[0]), 0.0, -360.0, 360.0, false)?
                    .to_radians(),
                c.num(&k("rotation_deg[1]"), Some(rot[1]), 0.0, -360.0, 360.0, false)?
                    .to_radians(),
                c.num(&k("rotation_deg[2]"), Some(rot[2]), 0.0, -360.0, 360.0, false)?
                    .to_radians(),
            ),
            albedo: c.num(&k("albedo"), o.albedo, 0.5, 0.0, 1.0, false)?,
            albedo_below_water: match o.albedo_below_water {
                Some(a) => Some(c.num(&k("albedo_below_water"), Some(a), 0.5, 0.0, 1.0, false)?),
                None => None,
            },
        });
    }
    Ok(objects)
}

/// `[sea_colour]` (§3).
fn build_sea_colour(c: &Ctx, sc: RawSeaColour) -> Result<SeaColourParams, SceneError> {
    Ok(SeaColourParams {
        planes: c.int("sea_colour.planes", sc.planes, 32, 1, 256)?,
        spacing: c.num("sea_colour.spacing", sc.spacing, 0.5, 0.0, 1e3, true)?,
        n_theta: c.int("sea_colour.n_theta", sc.n_theta, 8, 1, 128)?,
        n_phi: c.int("sea_colour.n_phi", sc.n_phi, 16, 1, 256)?,
        sky_theta: c.int("sea_colour.sky_theta", sc.sky_theta, 4, 1, 32)?,
        sky_phi: c.int("sea_colour.sky_phi", sc.sky_phi, 8, 1, 64)?,
        table_grid: c.int("sea_colour.table_grid", sc.table_grid, 32, 2, 256)?,
        table_lengths: c.int("sea_colour.table_lengths", sc.table_lengths, 32, 2, 1024)?,
        map_stride: c.int("sea_colour.map_stride", sc.map_stride, 1, 1, 64)?,
    })
}

/// `[spectrum]`: equal bands over the range, nm.
fn build_bands(c: &Ctx, spec: Option<RawSpectrum>) -> Result<Bands, SceneError> {
    let spec = spec.unwrap_or(RawSpectrum {
        bands: None,
        range_nm: None,
    });
    let n = c.int("spectrum.bands", spec.bands, 3, 1, 16)?;
    let range = spec.range_nm.unwrap_or([400.0, 700.0]);
    let lo = c.num("spectrum.range_nm[0]", Some(range[0]), 400.0, 380.0, 780.0, false)?;
    let hi = c.num(
        "spectrum.range_nm[1]",
        Some(range[1]),
        700.0,
        lo as f64 + 1.0,
        780.0,
        false,
    )?;
    Ok(Bands::uniform(n, lo, hi))
}
