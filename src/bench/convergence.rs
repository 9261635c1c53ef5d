//! `waterlight convergence`: §3's error against one reference render as the sample planes,
//! directions and map grid are refined.
use std::time::Instant;

use serde::Serialize;

use crate::gl::Context;
use crate::output::compare;
use crate::scene::Scene;

/// One row of the §3 convergence table.
#[derive(Clone, Debug, Serialize)]
pub struct ConvergenceRow {
    pub planes: usize,
    pub spacing: f32,
    pub n_theta: usize,
    pub n_phi: usize,
    pub map_stride: usize,
    pub gpu_ms: f64,
    /// Whole image (reflection + scattering + floor) vs the reference.
    pub relative_rmse: f64,
    /// The light scattered in the water alone (GPU: image − image without scattering;
    /// reference: single + double) vs the reference.
    pub scattered_relative_rmse: f64,
}

/// §3: the GPU result against one reference render as sample planes, directions and the map
/// grid are refined. `settings`: (planes, n_theta, n_phi, map_stride); the planes span the
/// scene's depth range planes × spacing.
pub fn convergence(
    ctx: &Context,
    scene: &Scene,
    settings: &[(usize, usize, usize, usize)],
) -> Result<(Vec<ConvergenceRow>, f64), crate::Error> {
    use crate::kit::spectral_to_image;
    use crate::reference::sea_colour::{render, ReferenceOptions};
    use crate::sea_colour::{Scattering, SeaColour};
    let t0 = Instant::now();
    let r = render(
        scene,
        &ReferenceOptions {
            progress: true,
            ..Default::default()
        },
    )?;
    let ref_ms = t0.elapsed().as_secs_f64() * 1e3;
    let (w, h) = (r.width, r.height);
    let reference = spectral_to_image(w, h, &scene.bands, &r.total(true, true));
    let scattered: Vec<f32> = r.single.iter().zip(&r.double).map(|(a, b)| a + b).collect();
    let reference_scattered = spectral_to_image(w, h, &scene.bands, &scattered);
    let depth = scene.sea_colour.planes as f32 * scene.sea_colour.spacing;
    let mut rows = Vec::new();
    for &(planes, n_theta, n_phi, stride) in settings {
        let mut s = scene.clone();
        s.sea_colour.planes = planes;
        s.sea_colour.spacing = depth / planes as f32;
        s.sea_colour.n_theta = n_theta;
        s.sea_colour.n_phi = n_phi;
        s.sea_colour.map_stride = stride;
        let p = SeaColour::new(ctx, &s)?;
        let _warm = p.render(ctx, Scattering::Double, None)?;
        let t = Instant::now();
        let full = p.render(ctx, Scattering::Double, None)?;
        let gpu_ms = t.elapsed().as_secs_f64() * 1e3;
        let none = p.render(ctx, Scattering::None, None)?;
        let diff: Vec<f32> = full.spectral.iter().zip(&none.spectral).map(|(a, b)| a - b).collect();
        rows.push(ConvergenceRow {
            planes,
            spacing: s.sea_colour.spacing,
            n_theta,
            n_phi,
            map_stride: stride,
            gpu_ms,
            relative_rmse: compare(&full.image, &reference)?.relative_rmse,
            scattered_relative_rmse: compare(&spectral_to_image(w, h, &s.bands, &diff), &reference_scattered)?
                .relative_rmse,
        });
    }
    Ok((rows, ref_ms))
}
