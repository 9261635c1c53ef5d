//! Validation of the `[bottom]` table: the floor's kind, depth or bathymetry map, albedo and
//! pattern (see `build.rs` for the rest).
use super::check::Ctx;
use super::raw::*;
use super::*;
use glam::Vec2;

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
    // Keys that belong to one kind only: an error naming the first one given with another.
    let only_with = |own: &str, keys: [(&str, bool); 5]| match keys.iter().find(|(_, present)| *present) {
        Some((k, _)) if kind != own => {
            Err(c.err(&format!("bottom.{k}"), format!("only with bottom.kind = \"{own}\""), k))
        }
        _ => Ok(()),
    };
    only_with(
        "heightmap",
        [
            ("file", b.file.is_some()),
            ("min", b.min.is_some()),
            ("max", b.max.is_some()),
            ("depth_black", b.depth_black.is_some()),
            ("depth_white", b.depth_white.is_some()),
        ],
    )?;
    if kind == "heightmap" && b.depth.is_some() {
        return Err(c.err(
            "bottom.depth",
            "no `depth` for a height map (use depth_black, depth_white)",
            "depth",
        ));
    }
    only_with(
        "slope",
        [
            ("slope_deg", b.slope_deg.is_some()),
            ("direction_deg", b.direction_deg.is_some()),
            ("origin", b.origin.is_some()),
            ("min_depth", b.min_depth.is_some()),
            ("max_depth", b.max_depth.is_some()),
        ],
    )?;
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
            // A height map's depths are its image's: it has no `depth`.
            let depth = match kind {
                "heightmap" => 0.0,
                _ => c.num("bottom.depth", b.depth, 5.0, 0.0, 1e4, true)?,
            };
            let albedo = albedo(c, &b)?;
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
            slope(c, &b, depth, albedo, pattern)
        }
    }
}

/// `bottom.albedo` (one value) or `bottom.albedo_spectrum` ([nm, albedo] pairs, increasing).
fn albedo(c: &Ctx, b: &RawBottom) -> Result<Albedo, SceneError> {
    Ok(match (b.albedo, &b.albedo_spectrum) {
        (Some(_), Some(_)) => return Err(c.err("bottom.albedo", "either albedo or albedo_spectrum, not both", "both")),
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
    })
}

/// `bottom.kind = "slope"`: `depth` at `origin`, growing at `slope_deg` along `direction_deg`,
/// clamped to [min_depth, max_depth].
fn slope(c: &Ctx, b: &RawBottom, depth: f32, albedo: Albedo, pattern: BottomPattern) -> Result<Bottom, SceneError> {
    let origin = b.origin.unwrap_or([0.0, 0.0]);
    if origin.iter().any(|v| !v.is_finite() || v.abs() > 1e6) {
        return Err(c.err("bottom.origin", "two finite numbers (metres)", format!("{origin:?}")));
    }
    c.record("bottom.origin", origin.to_vec());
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
    c.record_path("bottom.file", &path);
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
        c.record(&format!("bottom.{k}"), v.to_vec());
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
