//! Validation of the water and surface tables (the bottom's: `build_bottom.rs`; the rest:
//! `build.rs`).
use super::check::{short, Ctx};

/// The steepest a water wave can stand, height over wavelength (Stokes, 1880; Michell 1893:
/// 0.142).
const STOKES_STEEPNESS: f32 = 0.142;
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
            c.record("water.jerlov", name);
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
    let (min, max, cells) = surface_grid(c, &s)?;
    let time = c.num("surface.time", s.time, 0.0, -1e6, 1e6, false)?;
    let slope_variance = c.num("surface.slope_variance", s.slope_variance, 0.0, 0.0, 1.0, false)?;
    let kind = c.choice(
        "surface.kind",
        s.kind.as_deref(),
        "flat",
        &["flat", "waves", "fft", "ripples"],
    )?;
    let ripples = ripple_spec(c, kind, s.ripples.as_ref())?;
    let field = match kind {
        // Ripples start still; the simulation (`surface::ripples`) sets each frame's field.
        "flat" | "ripples" => HeightField::Flat,
        "waves" => HeightField::Waves(waves(c, s.waves.as_deref())?),
        _ => HeightField::Fft(fft_ocean(c, s.fft.as_ref())?),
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
        min,
        max,
        cells,
        time,
        slope_variance,
        ripples,
    })
}

/// `surface.min`, `surface.max` and `surface.cells`: the grid's corners (metres, as the 32-bit
/// floats they are used as) and cells, each cell at least [`MIN_SURFACE_CELL`] wide.
fn surface_grid(c: &Ctx, s: &RawSurface) -> Result<(Vec2, Vec2, [usize; 2]), SceneError> {
    let min = s.min.unwrap_or([-50.0, -50.0]);
    let max = s.max.unwrap_or([50.0, 50.0]);
    for (k, v) in [("surface.min", min), ("surface.max", max)] {
        if v.iter().any(|x| !x.is_finite() || x.abs() > 1e6) {
            return Err(c.err(k, "two finite numbers (metres)", format!("{v:?}")));
        }
        c.record(k, v.to_vec());
    }
    let cells = s.cells.unwrap_or([128, 128]);
    let cells = [
        c.int("surface.cells[0]", Some(cells[0]), 128, 1, 4096)?,
        c.int("surface.cells[1]", Some(cells[1]), 128, 1, 4096)?,
    ];
    // Compared as used (32-bit floats); a cell narrower than a millimetre is a degenerate mesh
    // (its facets' areas, the illumination volumes' sizes, vanish in f32).
    let (min32, max32) = (min.map(|v| v as f32), max.map(|v| v as f32));
    if !(max32[0] > min32[0] && max32[1] > min32[1]) {
        return Err(c.err(
            "surface.max",
            "a corner greater than surface.min on both axes (as 32-bit floats)",
            format!("{max:?}"),
        ));
    }
    for axis in 0..2 {
        let cell = (max32[axis] - min32[axis]) / cells[axis] as f32;
        if cell < MIN_SURFACE_CELL {
            return Err(c.err(
                "surface.max",
                format!(
                    "an extent of at least {MIN_SURFACE_CELL} m a cell on each axis (surface.cells[{axis}] = {})",
                    cells[axis]
                ),
                format!("{max:?} with surface.min = {min:?}"),
            ));
        }
    }
    Ok((Vec2::from(min32), Vec2::from(max32), cells))
}

/// `[surface.ripples]`: the damped wave equation's parameters for kind = "ripples" (refused for
/// the other kinds).
fn ripple_spec(c: &Ctx, kind: &str, r: Option<&RawRipples>) -> Result<Option<RippleSpec>, SceneError> {
    Ok(match (kind, r) {
        ("ripples", r) => Some(RippleSpec {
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
        }),
        (_, Some(_)) => {
            return Err(c.err(
                "surface.ripples",
                format!("no [surface.ripples] for kind = \"{kind}\""),
                "ripples",
            ))
        }
        _ => None,
    })
}

/// `[[surface.waves]]` for kind = "waves": at least one, each below Stokes's steepness.
fn waves(c: &Ctx, ws: Option<&[RawWave]>) -> Result<Vec<Wave>, SceneError> {
    let ws = ws.filter(|w| !w.is_empty()).ok_or_else(|| {
        c.err(
            "surface.waves",
            "at least one [[surface.waves]] table for kind = \"waves\"",
            "none",
        )
    })?;
    let mut out = Vec::new();
    for (i, w) in ws.iter().enumerate() {
        let k = |f: &str| format!("surface.waves[{i}].{f}");
        let amplitude = c.num(&k("amplitude"), Some(w.amplitude), 0.0, 0.0, 100.0, false)?;
        let wavelength = c.num(&k("wavelength"), Some(w.wavelength), 1.0, 0.0, 1e5, true)?;
        // A wave steeper than Stokes's limit, height 2A / λ ≤ 0.142, breaks: the
        // height field folds over its own facets (flipped normals, NaN in the views).
        if 2.0 * amplitude > STOKES_STEEPNESS * wavelength {
            return Err(c.err(
                &k("amplitude"),
                format!(
                    "at most {} m for wavelength {} m (a wave's height 2A / λ ≤ {STOKES_STEEPNESS}, Stokes's limit)",
                    short(f64::from(0.5 * STOKES_STEEPNESS * wavelength)),
                    short(f64::from(wavelength))
                ),
                short(f64::from(amplitude)),
            ));
        }
        out.push(Wave {
            amplitude,
            wavelength,
            direction: c
                .num(&k("direction_deg"), w.direction_deg, 0.0, -360.0, 360.0, false)?
                .to_radians(),
            phase: c
                .num(&k("phase_deg"), w.phase_deg, 0.0, -360.0, 360.0, false)?
                .to_radians(),
        });
    }
    Ok(out)
}

/// `[surface.fft]` for kind = "fft": Tessendorf's ocean, its resolution a power of two.
fn fft_ocean(c: &Ctx, f: Option<&RawFft>) -> Result<FftOcean, SceneError> {
    let f = f.ok_or_else(|| c.err("surface.fft", "a [surface.fft] table for kind = \"fft\"", "none"))?;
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
    FftOcean::new(params).map_err(|e| c.err("surface.fft", "valid FFT ocean parameters", e))
}
