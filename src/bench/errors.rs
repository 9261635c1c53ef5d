//! What `bench` prints of the error: the whole-image error split by part (§4) and the
//! matched comparison at several frames (§5).
use crate::gl::Context;
use crate::scene::{PipelineKind, Scene};

/// What the whole-image error is made of, for the pipelines where it mixes parts of very
/// different accuracy (`scene` at the reference's size, `reference` its whole reference image,
/// spectral; §5 at 160 pixels across):
///
/// - §4: GPU vs reference part by part (ambient + Snell's window, shafts, caustics), each as a
///   share of the whole reference image's norm (the shares' squares add up to the whole
///   image's) and relative to the part itself; and the caustics again with the GPU
///   supersampled 8× and box-filtered (the reference averages each pixel's footprint).
/// - §5: [`crate::reference::surface_caustics::matched_error`]: the caustic irradiance on the
///   submerged objects and the radiance without sun glints, both box-filtered from 8×8 finer
///   renders, for an animation at three of its frames ([`comparison_times`]).
pub fn error_breakdown(ctx: &Context, scene: &Scene, reference: &[f32]) -> Result<Vec<String>, crate::Error> {
    match scene.pipeline {
        PipelineKind::Underwater => underwater_breakdown(ctx, scene, reference),
        PipelineKind::SurfaceCaustics => surface_caustics_breakdown(ctx, scene),
        _ => Ok(Vec::new()),
    }
}

/// The frames of an animated §5 scene the matched comparison is made at: the still's time and
/// 1 s and 2 s after it, within the animation (fig12a: 1.5 s, ripples at their strongest half a
/// second after the drop; 2.5 s; 3.5 s, the teapot at rest and the ripples calmer). A still
/// scene: its own time.
pub fn comparison_times(scene: &Scene) -> Vec<f32> {
    let t0 = scene.surface.time;
    match &scene.animation {
        Some(a) => {
            let end = a.frames.saturating_sub(1) as f32 / a.fps.max(1e-3);
            [t0, t0 + 1.0, t0 + 2.0]
                .into_iter()
                .filter(|&t| t <= end + 1e-3)
                .collect()
        }
        None => vec![t0],
    }
}

/// §5's lines: [`crate::reference::surface_caustics::matched_error`] at 160 pixels across
/// (rendered 8×8 finer: enough pixels on the submerged objects), at each of
/// [`comparison_times`].
fn surface_caustics_breakdown(ctx: &Context, scene: &Scene) -> Result<Vec<String>, crate::Error> {
    use crate::reference::surface_caustics::{matched_error, MatchedSettings};
    let set = MatchedSettings::default();
    let ss = set.supersample;
    let times = comparison_times(scene);
    let mut lines = Vec::new();
    for &t in &times {
        let mut s = scene.clone();
        s.set_size(160, 160 * scene.image.height / scene.image.width.max(1))?;
        s.surface.time = t;
        crate::surface_caustics::animate::at_time(&mut s)?;
        let m = matched_error(&s, set, &mut |sc: &Scene| {
            Ok(crate::surface_caustics::SurfaceCaustics::new(ctx, sc)?
                .render(ctx)?
                .spectral)
        })?;
        let at = if times.len() > 1 {
            format!("t = {t:.1} s: ")
        } else {
            String::new()
        };
        let c = &m.caustic;
        lines.push(if c.pixels > 0 {
            format!(
                "{at}caustic irradiance on the submerged objects: nRMSE {:.1}%, bias {:+.1}% ({} px, {ss}×{ss} box-filtered both)",
                100.0 * c.nrmse,
                100.0 * c.bias,
                c.pixels
            )
        } else {
            format!("{at}caustic irradiance on the submerged objects: no pixel sees them through the water alone")
        });
        lines.push(format!(
            "{at}radiance: whole image {:.2}%, without the {} sun-glint pixels {:.1}% (nRMSE, {ss}×{ss} box-filtered)",
            100.0 * m.image_nrmse,
            m.glint_pixels,
            100.0 * m.image_nrmse_no_glints
        ));
        if !m.image_by_kind.is_empty() {
            let parts: Vec<String> = m
                .image_by_kind
                .iter()
                .map(|(kind, e, n)| format!("{kind:?} {:.1}% ({n} px)", 100.0 * e))
                .collect();
            lines.push(format!(
                "{at}radiance without the glints, by what every sub-pixel of an output pixel sees: {}",
                parts.join(", ")
            ));
        }
    }
    Ok(lines)
}

fn underwater_breakdown(ctx: &Context, scene: &Scene, whole: &[f32]) -> Result<Vec<String>, crate::Error> {
    use crate::reference::underwater::{render_with, Settings};
    use crate::underwater::{Parts, Underwater};
    let norm = |v: &[f32]| v.iter().map(|x| (*x as f64).powi(2)).sum::<f64>().sqrt();
    let diff = |a: &[f32], b: &[f32]| norm(&a.iter().zip(b).map(|(x, y)| x - y).collect::<Vec<_>>());
    let set = Settings::default();
    let whole_norm = norm(whole).max(1e-30);
    let p = Underwater::new(ctx, scene)?;
    let only = |ambient, shafts, caustics| Parts {
        ambient,
        shafts,
        caustics,
    };
    let mut lines = Vec::new();
    let mut smooth = vec![0.0f32; whole.len()]; // the GPU's ambient + shafts, point-sampled
    for (name, parts) in [
        ("ambient + Snell's window", only(true, false, false)),
        ("shafts", only(false, true, false)),
        ("caustics (point-sampled)", only(false, false, true)),
    ] {
        let (g, _) = p.render_parts(ctx, parts)?;
        let (r, _) = render_with(scene, set, false, parts)?;
        let d = diff(&g.spectral, &r);
        lines.push(format!(
            "{name}: {:.2}% of the whole image ({:.1}% of the part)",
            100.0 * d / whole_norm,
            100.0 * d / norm(&r).max(1e-30)
        ));
        if !parts.caustics {
            for (s, v) in smooth.iter_mut().zip(&g.spectral) {
                *s += v;
            }
        }
    }
    // The caustics with the GPU's pixel footprint matched to the reference's (which averages
    // the caustic radiance over each pixel exactly): SS × SS samples a pixel, box-filtered.
    // Caustic lines are far finer than these pixels: 8 × 8 samples still alias them.
    const SS: usize = crate::underwater::CAUSTIC_SUPERSAMPLING;
    let (w, h) = (scene.image.width, scene.image.height);
    let mut fine = scene.clone();
    fine.set_size(w * SS, h * SS)?;
    let (g, _) = Underwater::new(ctx, &fine)?.render_parts(ctx, only(false, false, true))?;
    let nb = scene.bands.len();
    let mut boxed = vec![0.0f32; w * h * nb];
    for (i, v) in g.spectral.iter().enumerate() {
        let (px, b) = (i / nb, i % nb);
        let (x, y) = (px % (w * SS) / SS, px / (w * SS) / SS);
        boxed[(y * w + x) * nb + b] += v / (SS * SS) as f32;
    }
    let (r, _) = render_with(scene, set, false, only(false, false, true))?;
    let d = diff(&boxed, &r);
    lines.push(format!(
        "caustics, GPU {SS}×{SS} samples a pixel, box-filtered: {:.2}% of the whole image ({:.1}% of the part)",
        100.0 * d / whole_norm,
        100.0 * d / norm(&r).max(1e-30)
    ));
    let matched: Vec<f32> = smooth.iter().zip(&boxed).map(|(a, b)| a + b).collect();
    lines.push(format!(
        "whole image, footprints matched (caustics as above, the rest point-sampled as the reference's): {:.2}%",
        100.0 * diff(&matched, whole) / whole_norm
    ));
    Ok(lines)
}
