//! The CPU ground truth: brute-force integrators for every effect, sharing `optics`,
//! `surface` and `scene` with the GPU pipelines but none of their discretisations (no
//! rasterisation, no textures, no sample planes).
//!
//! [`render`] gives the reference of any scene for the method its `pipeline` names; each
//! method's module ([`above_water`], [`sea_colour`], [`underwater`], [`surface_caustics`])
//! also has its settings and its terms separately, and [`light_trace`] the caustic irradiance
//! on a plane for the closed-form tests.
pub mod above_water;
pub mod light_trace;
pub mod sea_colour;
pub mod surface_caustics;
pub mod underwater;

use crate::kit::spectral_to_image;
use crate::output::Image;
use crate::scene::{PipelineKind, Scene};
use crate::sea_colour::Scattering;

/// The CPU reference of `scene` for the method its `pipeline` names, with each reference's
/// default settings: the linear sRGB image (W m⁻² sr⁻¹, luminous-weighted, row 0 at the top)
/// and the spectral radiance it was made from (W m⁻² sr⁻¹ nm⁻¹, the scene's bands per pixel,
/// row 0 at the top). `scattering` picks §3's orders (single, second, both; ignored by the
/// other methods); `progress` shows a progress bar on a terminal. The scene is checked as
/// [`crate::Pipeline::check`] checks it, and an image with any NaN or infinite pixel is an
/// error ([`crate::Error::NonFinite`]), never returned.
pub fn render(scene: &Scene, scattering: Scattering, progress: bool) -> Result<(Image, Vec<f32>), crate::Error> {
    let (image, spectral) = render_unchecked(scene, scattering, progress)?;
    crate::kit::check_finite("the reference image", &scene.name, &image)?;
    Ok((image, spectral))
}

fn render_unchecked(scene: &Scene, scattering: Scattering, progress: bool) -> Result<(Image, Vec<f32>), crate::Error> {
    crate::pipeline::Pipeline::check(scene)?;
    match scene.pipeline {
        PipelineKind::Surface => above_water::render(scene, progress),
        PipelineKind::SeaColour => {
            let opts = sea_colour::ReferenceOptions {
                progress,
                ..Default::default()
            };
            let r = sea_colour::render(scene, &opts)?;
            let [s1, s2] = scattering.weights().map(|w| w > 0.0);
            let total = r.total(s1, s2);
            Ok((spectral_to_image(r.width, r.height, &scene.bands, &total), total))
        }
        PipelineKind::Underwater => underwater::render(scene, progress),
        PipelineKind::SurfaceCaustics => {
            let mut scene = scene.clone();
            crate::surface_caustics::animate::at_time(&mut scene)?;
            surface_caustics::render(&scene, progress)
        }
    }
}

/// A phase of `len` `unit`s on the command's one progress bar ([`crate::kit::progress`]),
/// or none.
pub(crate) fn progress_bar(show: bool, len: usize, what: &str, unit: &str) -> Option<crate::kit::progress::Phase> {
    show.then(|| crate::kit::progress::Phase::start(len, what, unit))
}

/// Runs `row(y, out_row)` for every image row on all cores (rayon's pool, a row a task: rows
/// cost unevenly), with an optional progress bar.
pub(crate) fn parallel_rows(
    width: usize,
    height: usize,
    per_pixel: usize,
    progress: bool,
    row: impl Fn(usize, &mut [f32]) + Sync,
) -> Vec<f32> {
    use rayon::prelude::*;
    let mut out = vec![0f32; width * height * per_pixel];
    let bar = progress_bar(progress, height, "reference", "rows");
    out.par_chunks_mut((width * per_pixel).max(1))
        .enumerate()
        .with_max_len(1)
        .for_each(|(y, r)| {
            row(y, r);
            if let Some(b) = &bar {
                b.inc(1);
            }
        });
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    out
}
