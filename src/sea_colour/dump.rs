//! `--dump-maps DIR`: every map of the first band group as EXR (bands: the group's first three,
//! as R, G, B). Before the attenuation multiply: `attenuation.exr`, `single_accumulated.exr`,
//! `scattering_accumulated.exr`, and for every sample plane k `plane_k_luminance.exr` and
//! `plane_k_vsf.exr` (atlases with one tile per direction m, in the order of
//! `Directions::dirs`; in the corrected method the luminance maps hold the sky's light only,
//! the sun's being integrated with β in the peak pass's table); after it, `single.exr` and `scattering.exr`.
use std::path::Path;

use super::data::{Group, SceneData};
use super::samples::SamplePoints;
use super::second::{Output, ScatteringMaps};
use crate::gl::{Context, FloatTarget};
use crate::output::{write_exr, Image};

/// Writes target `t` to `dir/name`.
fn save(ctx: &Context, dir: &Path, t: &FloatTarget, name: &str) -> Result<(), crate::Error> {
    let img = Image::from_rgba_f32_bottom_up(t.width, t.height, &t.read_rgba(ctx)?);
    write_exr(&dir.join(name), &img)?;
    Ok(())
}

/// The maps before the attenuation multiply: the three atlases (single, second order,
/// attenuation), then each plane's luminance and VSF maps drawn by `second`.
pub(super) fn before_attenuation(
    ctx: &Context,
    dir: &Path,
    [single, double, attenuation]: [&FloatTarget; 3],
    second: &ScatteringMaps,
    (data, g, samples): (&SceneData, &Group, &SamplePoints),
) -> Result<(), crate::Error> {
    save(ctx, dir, attenuation, "attenuation.exr")?;
    save(ctx, dir, single, "single_accumulated.exr")?;
    save(ctx, dir, double, "scattering_accumulated.exr")?;
    let nd = data.model.dirs.len();
    let grid = data.model.layout.grid;
    let tx = (nd as f32).sqrt().ceil() as usize;
    let tiles = [tx, nd.div_ceil(tx)];
    let t = FloatTarget::new(ctx, "dump: maps by direction", tiles[0] * grid[0], tiles[1] * grid[1])?;
    for k in 0..data.model.layout.planes {
        for (output, name) in [(Output::Luminance, "luminance"), (Output::Vsf, "vsf")] {
            second.run_by_direction(ctx, (&t, tiles), (k, output), data, g, samples)?;
            save(ctx, dir, &t, &format!("plane_{k:03}_{name}.exr"))?;
        }
    }
    Ok(())
}

/// The scattering atlases after the attenuation multiply.
pub(super) fn after_attenuation(
    ctx: &Context,
    dir: &Path,
    [single, double]: [&FloatTarget; 2],
) -> Result<(), crate::Error> {
    save(ctx, dir, single, "single.exr")?;
    save(ctx, dir, double, "scattering.exr")
}
