//! Validation of the water, surface and bottom tables (see `build.rs` for the rest).
use super::build::Ctx;
use super::raw::*;
use super::*;
use crate::optics::phase::{PetzoldStation, PhaseFunction};
use crate::optics::water::JerlovType;
use crate::surface::{FftOcean, FftParams, Wave};
use glam::Vec2;

pub(super) fn build_water(c: &Ctx, w: Option<RawWater>) -> Result<Water, SceneError> {
    let w = w.unwrap_or(RawWater {
        kind: None,
        jerlov: None,
        a: None,
        b: None,
        phase: None,
        g: None,
        index: None,
    });
    let index = match w.index {
        None => None,
        Some(n) => Some(c.num("water.index", Some(n), 1.333, 1.0, 2.0, false)?),
    };
    let phase = |c: &Ctx| -> Result<PhaseFunction, SceneError> {
        let allowed = [
            "petzold-clear",
            "petzold-coastal",
            "petzold-harbour",
            "hg",
            "isotropic",
            "molecular",
            "fournier-forand",
        ];
        Ok(
            match c.choice("water.phase", w.phase.as_deref(), "petzold-clear", &allowed)? {
                "petzold-clear" => PhaseFunction::Petzold(PetzoldStation::ClearOcean),
                "petzold-coastal" => PhaseFunction::Petzold(PetzoldStation::Coastal),
                "petzold-harbour" => PhaseFunction::Petzold(PetzoldStation::TurbidHarbour),
                "hg" => PhaseFunction::HenyeyGreenstein {
                    g: c.num("water.g", w.g, 0.9, -1.0, 1.0, true)?,
                },
                "isotropic" => PhaseFunction::Isotropic,
                "molecular" => PhaseFunction::Molecular,
                // Mobley et al. (2002): n = 1.10, μ = 3.5835 fit Petzold's average particle VSF.
                _ => PhaseFunction::FournierForand { n: 1.10, mu: 3.5835 },
            },
        )
    };
    let kind = c.choice("water.type", w.kind.as_deref(), "jerlov", &["jerlov", "pure", "custom"])?;
    let only = |keys: &[(&str, bool)]| -> Result<(), SceneError> {
        for (k, present) in keys {
            if *present {
                return Err(c.err(
                    &format!("water.{k}"),
                    format!("no `{k}` for water.type = \"{kind}\""),
                    k,
                ));
            }
        }
        Ok(())
    };
    let model = match kind {
        "pure" => {
            only(&[
                ("jerlov", w.jerlov.is_some()),
                ("a", w.a.is_some()),
                ("b", w.b.is_some()),
                ("phase", w.phase.is_some()),
            ])?;
            WaterModel::PureSea
        }
        "custom" => {
            only(&[("jerlov", w.jerlov.is_some())])?;
            WaterModel::Custom {
                a: c.num("water.a", w.a, 0.05, 0.0, 100.0, false)?,
                b: c.num("water.b", w.b, 0.02, 0.0, 100.0, false)?,
                phase: phase(c)?,
            }
        }
        _ => {
            only(&[("a", w.a.is_some()), ("b", w.b.is_some()), ("phase", w.phase.is_some())])?;
            let name = w.jerlov.as_deref().unwrap_or("IB");
            let t: JerlovType = name.parse().map_err(|_| {
                c.err(
                    "water.jerlov",
                    "a Jerlov water type: \"IB\", \"II\", \"III\", \"1C\", \"3C\" or \"5C\"",
                    format!("\"{name}\""),
                )
            })?;
            WaterModel::Jerlov(t)
        }
    };
    Ok(Water { model, index })
}

pub(super) fn build_surface(c: &Ctx, s: Option<RawSurface>) -> Result<SurfaceSpec, SceneError> {
    let s = s.unwrap_or(RawSurface {
        kind: None,
        min: None,
        max: None,
        cells: None,
        time: None,
        slope_variance: None,
        waves: None,
        fft: None,
        ripples: None,
    });
    let min = s.min.unwrap_or([-50.0, -50.0]);
    let max = s.max.unwrap_or([50.0, 50.0]);
    for (k, v) in [("surface.min", min), ("surface.max", max)] {
        if v.iter().any(|x| !x.is_finite() || x.abs() > 1e6) {
            return Err(c.err(k, "two finite numbers (metres)", format!("{v:?}")));
        }
    }
    if !(max[0] > min[0] && max[1] > min[1]) {
        return Err(c.err(
            "surface.max",
            "a corner greater than surface.min on both axes",
            format!("{max:?}"),
        ));
    }
    let cells = s.cells.unwrap_or([128, 128]);
    let cells = [
        c.int("surface.cells[0]", Some(cells[0]), 128, 1, 4096)?,
        c.int("surface.cells[1]", Some(cells[1]), 128, 1, 4096)?,
    ];
    let time = c.num("surface.time", s.time, 0.0, -1e6, 1e6, false)?;
    let slope_variance = c.num("surface.slope_variance", s.slope_variance, 0.0, 0.0, 1.0, false)?;
    let kind = c.choice(
        "surface.kind",
        s.kind.as_deref(),
        "flat",
        &["flat", "waves", "fft", "ripples"],
    )?;
    let ripples = match (kind, &s.ripples) {
        ("ripples", r) => {
            let r = r.as_ref();
            Some(RippleSpec {
                wave_speed: c.num(
                    "surface.ripples.wave_speed",
                    r.and_then(|r| r.wave_speed),
                    0.3,
                    0.0,
                    100.0,
                    true,
                )?,
                damping: c.num(
                    "surface.ripples.damping",
                    r.and_then(|r| r.damping),
                    0.5,
                    0.0,
                    1e3,
                    false,
                )?,
            })
        }
        (_, Some(_)) => {
            return Err(c.err(
                "surface.ripples",
                format!("no [surface.ripples] for kind = \"{kind}\""),
                "ripples",
            ))
        }
        _ => None,
    };
    let field = match kind {
        // Ripples start still; the simulation (`surface::ripples`) sets each frame's field.
        "flat" | "ripples" => HeightField::Flat,
        "waves" => {
            let ws = s.waves.as_ref().filter(|w| !w.is_empty()).ok_or_else(|| {
                c.err(
                    "surface.waves",
                    "at least one [[surface.waves]] table for kind = \"waves\"",
                    "none",
                )
            })?;
            let mut out = Vec::new();
            for (i, w) in ws.iter().enumerate() {
                let k = |f: &str| format!("surface.waves[{i}].{f}");
                out.push(Wave {
                    amplitude: c.num(&k("amplitude"), Some(w.amplitude), 0.0, 0.0, 100.0, false)?,
                    wavelength: c.num(&k("wavelength"), Some(w.wavelength), 1.0, 0.0, 1e5, true)?,
                    direction: c
                        .num(&k("direction_deg"), w.direction_deg, 0.0, -360.0, 360.0, false)?
                        .to_radians(),
                    phase: c
                        .num(&k("phase_deg"), w.phase_deg, 0.0, -360.0, 360.0, false)?
                        .to_radians(),
                });
            }
            HeightField::Waves(out)
        }
        _ => {
            let f = s
                .fft
                .as_ref()
                .ok_or_else(|| c.err("surface.fft", "a [surface.fft] table for kind = \"fft\"", "none"))?;
            let res = c.int("surface.fft.resolution", f.resolution, 128, 2, 1024)?;
            if !res.is_power_of_two() {
                return Err(c.err("surface.fft.resolution", "a power of two in 2..=1024", res));
            }
            let params = FftParams {
                tile_size: c.num("surface.fft.tile_size", f.tile_size, 100.0, 0.0, 1e5, true)?,
                resolution: res,
                wind_speed: c.num("surface.fft.wind_speed", f.wind_speed, 8.0, 0.0, 60.0, true)?,
                wind_direction: c
                    .num(
                        "surface.fft.wind_direction_deg",
                        f.wind_direction_deg,
                        0.0,
                        -360.0,
                        360.0,
                        false,
                    )?
                    .to_radians(),
                amplitude: c.num("surface.fft.amplitude", f.amplitude, 2e-4, 0.0, 1e3, false)?,
                small_wave_cutoff: c.num(
                    "surface.fft.small_wave_cutoff",
                    f.small_wave_cutoff,
                    0.05,
                    0.0,
                    1e3,
                    false,
                )?,
                seed: c.int("surface.fft.seed", f.seed, 1, 0, i64::MAX)? as u64,
            };
            HeightField::Fft(FftOcean::new(params).map_err(|e| c.err("surface.fft", "valid FFT ocean parameters", e))?)
        }
    };
    if kind != "waves" && s.waves.is_some() {
        return Err(c.err(
            "surface.waves",
            format!("no [[surface.waves]] for kind = \"{kind}\""),
            "waves",
        ));
    }
    if kind != "fft" && s.fft.is_some() {
        return Err(c.err("surface.fft", format!("no [surface.fft] for kind = \"{kind}\""), "fft"));
    }
    Ok(SurfaceSpec {
        field,
        min: Vec2::new(min[0] as f32, min[1] as f32),
        max: Vec2::new(max[0] as f32, max[1] as f32),
        cells,
        time,
        slope_variance,
        ripples,
    })
}

pub(super) fn build_bottom(
    c: &Ctx,
    b: Option<RawBottom>,
    base_dir: Option<&std::path::Path>,
) -> Result<Bottom, SceneError> {
    let b = b.unwrap_or_default();
    let kind = c.choice(
        "bottom.kind",
        b.kind.as_deref(),
        "infinite",
        &["infinite", "constant", "slope", "heightmap"],
    )?;
    if kind != "heightmap" {
        for (k, present) in [
            ("file", b.file.is_some()),
            ("min", b.min.is_some()),
            ("max", b.max.is_some()),
            ("depth_black", b.depth_black.is_some()),
            ("depth_white", b.depth_white.is_some()),
        ] {
            if present {
                return Err(c.err(&format!("bottom.{k}"), "only with bottom.kind = \"heightmap\"", k));
            }
        }
    } else if b.depth.is_some() {
        return Err(c.err(
            "bottom.depth",
            "no `depth` for a height map (use depth_black, depth_white)",
            "depth",
        ));
    }
    if kind != "slope" {
        for (k, present) in [
            ("slope_deg", b.slope_deg.is_some()),
            ("direction_deg", b.direction_deg.is_some()),
            ("origin", b.origin.is_some()),
            ("min_depth", b.min_depth.is_some()),
            ("max_depth", b.max_depth.is_some()),
        ] {
            if present {
                return Err(c.err(&format!("bottom.{k}"), "only with bottom.kind = \"slope\"", k));
            }
        }
    }
    match kind {
        "infinite" => {
            if b.depth.is_some() || b.albedo.is_some() || b.albedo_spectrum.is_some() || b.pattern.is_some() {
                return Err(c.err(
                    "bottom.kind",
                    "\"constant\" when depth, albedo or pattern is given",
                    "\"infinite\"",
                ));
            }
            Ok(Bottom::Infinite)
        }
        _ => {
            let depth = c.num("bottom.depth", b.depth, 5.0, 0.0, 1e4, true)?;
            let albedo = match (b.albedo, &b.albedo_spectrum) {
                (Some(_), Some(_)) => {
                    return Err(c.err("bottom.albedo", "either albedo or albedo_spectrum, not both", "both"))
                }
                (_, Some(points)) => {
                    if points.is_empty() {
                        return Err(c.err(
                            "bottom.albedo_spectrum",
                            "at least one [wavelength_nm, albedo] pair",
                            "[]",
                        ));
                    }
                    let mut out: Vec<(f32, f32)> = Vec::new();
                    for (i, p) in points.iter().enumerate() {
                        let l = c.num(
                            &format!("bottom.albedo_spectrum[{i}][0]"),
                            Some(p[0]),
                            0.0,
                            300.0,
                            900.0,
                            false,
                        )?;
                        let a = c.num(
                            &format!("bottom.albedo_spectrum[{i}][1]"),
                            Some(p[1]),
                            0.0,
                            0.0,
                            1.0,
                            false,
                        )?;
                        if out.last().is_some_and(|q| q.0 >= l) {
                            return Err(c.err(
                                &format!("bottom.albedo_spectrum[{i}][0]"),
                                "wavelengths in increasing order",
                                l,
                            ));
                        }
                        out.push((l, a));
                    }
                    Albedo(out)
                }
                (a, None) => Albedo(vec![(550.0, c.num("bottom.albedo", a, 0.3, 0.0, 1.0, false)?)]),
            };
            let pattern = match c.choice("bottom.pattern", b.pattern.as_deref(), "none", &["none", "ripples"])? {
                "ripples" => BottomPattern::Ripples,
                _ => BottomPattern::Uniform,
            };
            if kind == "constant" {
                return Ok(Bottom::Constant { depth, albedo, pattern });
            }
            if kind == "heightmap" {
                let grid = height_map(c, &b, base_dir)?;
                return Ok(Bottom::HeightMap {
                    grid: std::sync::Arc::new(grid),
                    albedo,
                    pattern,
                });
            }
            let origin = b.origin.unwrap_or([0.0, 0.0]);
            if origin.iter().any(|v| !v.is_finite() || v.abs() > 1e6) {
                return Err(c.err("bottom.origin", "two finite numbers (metres)", format!("{origin:?}")));
            }
            let min_depth = c.num("bottom.min_depth", b.min_depth, 0.5, 0.0, 1e4, true)?;
            let max_depth = c.num("bottom.max_depth", b.max_depth, 30.0, min_depth as f64, 1e4, false)?;
            Ok(Bottom::Slope {
                depth,
                origin: Vec2::new(origin[0] as f32, origin[1] as f32),
                slope: c
                    .num("bottom.slope_deg", b.slope_deg, 5.0, 0.0, 80.0, false)?
                    .to_radians(),
                direction: c
                    .num("bottom.direction_deg", b.direction_deg, 90.0, -360.0, 360.0, false)?
                    .to_radians(),
                min_depth,
                max_depth,
                albedo,
                pattern,
            })
        }
    }
}

/// `bottom.kind = "heightmap"`: a grey-scale PNG (8 or 16 bit) over [min, max] — image x along
/// +x, image up along +y — with depth_black at value 0 and depth_white at full scale.
fn height_map(c: &Ctx, b: &RawBottom, base_dir: Option<&std::path::Path>) -> Result<DepthGrid, SceneError> {
    let file = b
        .file
        .as_deref()
        .ok_or_else(|| c.err("bottom.file", "a PNG file for kind = \"heightmap\"", "none"))?;
    let path = match base_dir {
        Some(d) => d.join(file),
        None => std::path::PathBuf::from(file),
    };
    let img = image::open(&path)
        .map_err(|e| {
            c.err(
                "bottom.file",
                "a readable grey-scale PNG",
                format!("{}: {e}", path.display()),
            )
        })?
        .to_luma16();
    let (nx, ny) = (img.width() as usize, img.height() as usize);
    if nx < 2 || ny < 2 || nx > 4096 || ny > 4096 {
        return Err(c.err(
            "bottom.file",
            "an image of 2..=4096 pixels a side",
            format!("{nx}x{ny}"),
        ));
    }
    let corner = |k: &str, v: Option<[f64; 2]>| -> Result<Vec2, SceneError> {
        let v = v.ok_or_else(|| {
            c.err(
                &format!("bottom.{k}"),
                "the height map's corner [x, y] (metres)",
                "none",
            )
        })?;
        if v.iter().any(|x| !x.is_finite() || x.abs() > 1e6) {
            return Err(c.err(&format!("bottom.{k}"), "two finite numbers (metres)", format!("{v:?}")));
        }
        Ok(Vec2::new(v[0] as f32, v[1] as f32))
    };
    let (min, max) = (corner("min", b.min)?, corner("max", b.max)?);
    if !(max.x > min.x && max.y > min.y) {
        return Err(c.err(
            "bottom.max",
            "a corner greater than bottom.min on both axes",
            format!("{max:?}"),
        ));
    }
    let black = c.num("bottom.depth_black", b.depth_black, 20.0, 0.0, 1e4, true)?;
    let white = c.num("bottom.depth_white", b.depth_white, 1.0, 0.0, 1e4, true)?;
    let mut depths = vec![0f32; nx * ny];
    for j in 0..ny {
        for i in 0..nx {
            // Image row 0 is the top, i.e. the largest y.
            let v = img.get_pixel(i as u32, (ny - 1 - j) as u32)[0] as f32 / 65535.0;
            depths[j * nx + i] = black + (white - black) * v;
        }
    }
    Ok(DepthGrid {
        nx,
        ny,
        min,
        max,
        depths,
    })
}
