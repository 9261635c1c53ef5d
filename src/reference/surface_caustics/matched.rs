//! A like-for-like measure of the §5 GPU's caustic irradiance on the objects under the water.
//!
//! The GPU gives only radiance, and a per-pixel comparison of radiance mixes every part of the
//! pipeline (sky, reflections, sun glints, the water's colour) with the caustic light, while a
//! per-pixel comparison of a sharp caustic network is dominated by sub-millimetre shifts of its
//! fold lines. Here:
//!
//! - **The GPU's caustic irradiance, as it shows it at each pixel**, comes from two GPU renders
//!   that differ only in the albedo of the objects' parts under the water (ρ and a ρ, a =
//!   [`MatchedSettings::albedo_ratio`]; [`dimmed_below_water`], the mesh cut at z = 0):
//!   through the surface a pixel seeing an object has L = A + g ρ/ρ₀ (E + E_a), g = (1 − R)/n²
//!   e^{−c l} ρ₀/π, with everything else (reflection, glints, the water's colour, the floor) in
//!   A. So E_gpu = (L_ρ − L_aρ) / ((1 − a) g) − E_a, with g, E_a (the ambient at the point's
//!   depth) and the pixel's classification from the reference's exact viewing ray
//!   ([`CausticView`]). A pixel where the GPU's slices put the floor or another part of the
//!   object has L_ρ − L_aρ of that point instead: the refraction mapping's errors (steep faces
//!   between the planes) show as caustic-irradiance errors, as they show in the image.
//!   A pixel whose mirrored ray meets an object counts too: what it reflects lies above the
//!   water, where the albedo is the same in both renders (fig12b's submerged legs are seen only
//!   through their reflection: with every albedo dimmed no pixel counted).
//! - **The same filter on both**: the images are rendered `supersample`² times finer and both
//!   irradiances box-filtered over each output pixel (object space: about the pixel's
//!   footprint, ~1–2 cm in the tests); only output pixels whose sub-pixels all see an object
//!   under the water (in the reference) count. The reference should use a density-estimation
//!   radius well under that footprint, so its own blur matters little: a small radius with
//!   enough rays, which [`caustic_view`] makes affordable by launching rays only where light
//!   can reach the objects.
//! - **The measure**: normalised RMSE sqrt(Σ (E_gpu − E_ref)² / Σ E_ref²) of the band sums over
//!   the counted pixels (not per pixel relative: shadowed pixels have E → 0), and the mean bias
//!   Σ E_gpu / Σ E_ref − 1.
//!
//! - **The slicing alone**: [`CausticView::sliced`] is the reference's irradiance at the point the
//!   refraction mapping's lookup picks on exact geometry ([`Lookup`]: as the GPU has it,
//!   `Lookup::ObliqueBridged`, or variants), so GPU vs `sliced` is what the GPU does besides the
//!   lookup and `sliced` vs exact is the slicing's error.
//!
//! [`matched_error`] also gives the radiance error with the sun's glints masked (the pixels
//! whose exact mirrored ray falls within 0.5° of the sun's disc, or where the sub-grid glitter
//! is over a quarter of the radiance, grown by one output pixel): a few glint pixels hold most of
//! Σ L² and make the whole-image relative RMSE meaningless for these scenes.
use super::view::{caustic_view, CausticView};
use super::{PixelKind, Settings, KINDS};
use crate::scene::Scene;

/// Error of `a` against `b` (per pixel and band, band sums compared).
#[derive(Clone, Debug, Default)]
pub struct Compared {
    /// sqrt(Σ (a − b)² / Σ b²) over the counted pixels.
    pub nrmse: f32,
    /// Σ a / Σ b − 1.
    pub bias: f32,
    /// Per-pixel relative RMSE sqrt(mean ((a − b)/b)²) over the counted pixels with b > 0.
    pub rel_rmse: f32,
    /// Counted (output) pixels.
    pub pixels: usize,
    /// Per output pixel (row 0 at the top): (a − b) / mean b, NaN where not counted.
    pub error: Vec<f32>,
    /// Output pixels across.
    pub width: usize,
    /// Output pixels down.
    pub height: usize,
}

/// Box-filters `a` and `b` (`view`'s resolution, `bands` values a pixel) over `ss`×`ss` blocks
/// and compares the band sums over the blocks whose pixels are all `keep`.
pub fn box_compare(view: &CausticView, a: &[f32], b: &[f32], ss: usize, keep: &dyn Fn(usize) -> bool) -> Compared {
    let (w, h, nb) = (view.width / ss, view.height / ss, view.bands);
    let mut pairs = Vec::new();
    let mut idx = Vec::new();
    for y in 0..h {
        'px: for x in 0..w {
            let (mut sa, mut sb) = (0.0f64, 0.0f64);
            for yy in y * ss..(y + 1) * ss {
                for xx in x * ss..(x + 1) * ss {
                    let i = yy * view.width + xx;
                    if !keep(i) {
                        continue 'px;
                    }
                    sa += a[i * nb..(i + 1) * nb].iter().map(|&v| v as f64).sum::<f64>();
                    sb += b[i * nb..(i + 1) * nb].iter().map(|&v| v as f64).sum::<f64>();
                }
            }
            let k = (ss * ss) as f64;
            pairs.push((sa / k, sb / k));
            idx.push(y * w + x);
        }
    }
    let (mut se, mut sb2, mut sa, mut sb, mut rel, mut nrel) = (0.0, 0.0, 0.0, 0.0, 0.0, 0usize);
    for &(x, y) in &pairs {
        se += (x - y) * (x - y);
        sb2 += y * y;
        sa += x;
        sb += y;
        if y > 0.0 {
            rel += ((x - y) / y).powi(2);
            nrel += 1;
        }
    }
    let mean = sb / pairs.len().max(1) as f64;
    let mut error = vec![f32::NAN; w * h];
    for (&(x, y), &i) in pairs.iter().zip(&idx) {
        error[i] = ((x - y) / mean.max(1e-30)) as f32;
    }
    Compared {
        nrmse: (se / sb2.max(1e-30)).sqrt() as f32,
        bias: (sa / sb.max(1e-30) - 1.0) as f32,
        rel_rmse: (rel / nrel.max(1) as f64).sqrt() as f32,
        pixels: pairs.len(),
        error,
        width: w,
        height: h,
    }
}

/// Settings of [`matched_error`].
#[derive(Clone, Copy, Debug)]
pub struct MatchedSettings {
    /// Sub-pixels per output pixel along each axis (the box filter's width). Each sub-pixel
    /// point-samples the GPU's caustic network, whose lines are finer than a sub-pixel, so too
    /// few alias.
    pub supersample: usize,
    /// The reference's sampling (rays launched only where light reaches the objects under the
    /// water, see [`caustic_view`]); a radius well under the output pixels' footprint (a
    /// larger kernel leaves the surface at rims and edges and reads low).
    pub reference: Settings,
    /// The second GPU render's albedo, as a fraction of the objects' (0 < a < 1).
    pub albedo_ratio: f32,
    /// The reference for the radiance comparison (rays over the whole mesh: the floor's and
    /// the reflected caustics need them).
    pub image_reference: Settings,
}

impl Default for MatchedSettings {
    /// 8×8 sub-pixels, 1.6·10⁷ rays per m² near the objects with r = 2.5 mm (400 deposits a
    /// disc), a = 0.5; the image reference with 10⁶ rays per m² (r = 5.6 mm).
    fn default() -> MatchedSettings {
        MatchedSettings {
            supersample: 8,
            reference: Settings {
                rays_per_m2: 1.6e7,
                radius: Some(0.0025),
                seed: 1,
            },
            albedo_ratio: 0.5,
            image_reference: Settings {
                rays_per_m2: 1e6,
                radius: None,
                seed: 1,
            },
        }
    }
}

/// `scene` with the albedo of the objects' parts under the water (only those) times `ratio`:
/// the second render of the matched comparison. Light the objects reflect above the water, and
/// their reflection in the surface, do not change with it.
pub fn dimmed_below_water(scene: &Scene, ratio: f32) -> Scene {
    let mut dim = scene.clone();
    for o in &mut dim.objects {
        o.albedo_below_water = Some(o.albedo_below_water.unwrap_or(o.albedo) * ratio);
    }
    dim
}

/// The matched comparison of the GPU against the reference (see the module's docs).
#[derive(Clone, Debug)]
pub struct Matched {
    /// The caustic irradiance on the objects under the water, box-filtered on both sides.
    pub caustic: Compared,
    /// Radiance (band sums), box-filtered, every output pixel: sqrt(Σ d² / Σ L_ref²).
    pub image_nrmse: f32,
    /// The same without the glint pixels (grown by one output pixel).
    pub image_nrmse_no_glints: f32,
    /// Output pixels masked as glints.
    pub glint_pixels: usize,
    /// The radiance error without glints by what the output pixels' sub-pixels all see (in the
    /// reference): (kind, nRMSE, pixels), for the kinds present.
    pub image_by_kind: Vec<(PixelKind, f32, usize)>,
    /// The reference's density-estimation radius, metres.
    pub radius: f32,
}

/// Renders `scene` `supersample`² times finer with `gpu` (spectral radiance per pixel, row 0 at
/// the top) twice — the objects' albedo as given and scaled by `albedo_ratio` — traces the
/// reference at the same resolution, and compares (see the module's docs). `gpu` is given the
/// scene to render; with a §5 pipeline: `SurfaceCaustics::new(ctx, s)?.render(ctx)?.spectral`.
pub fn matched_error(
    scene: &Scene,
    set: MatchedSettings,
    gpu: &mut dyn FnMut(&Scene) -> Result<Vec<f32>, crate::Error>,
) -> Result<Matched, crate::Error> {
    let ss = set.supersample.max(1);
    let mut fine = scene.clone();
    fine.set_size(scene.image.width * ss, scene.image.height * ss)?;
    let view = caustic_view(&fine, set.reference, None)?;
    let full = gpu(&fine)?;
    let dim = dimmed_below_water(&fine, set.albedo_ratio);
    let scaled = gpu(&dim)?;
    let e_gpu = view.gpu_irradiance(&full, &scaled, set.albedo_ratio);
    let caustic = box_compare(&view, &e_gpu, &view.irradiance, ss, &|i| view.valid(i));
    let image = super::render_with(&fine, set.image_reference, false)?;
    let image_nrmse = box_compare(&view, &full, &image.spectral, ss, &|_| true).nrmse;
    // Glints, grown by one output pixel.
    let (w, h) = (scene.image.width, scene.image.height);
    let mut g = vec![false; w * h];
    for (i, &gl) in view.glint.iter().enumerate() {
        if gl {
            let (x, y) = ((i % fine.image.width) / ss, (i / fine.image.width) / ss);
            if x < w && y < h {
                g[y * w + x] = true;
            }
        }
    }
    let grown: Vec<bool> = (0..w * h)
        .map(|i| {
            let (x, y) = ((i % w) as i64, (i / w) as i64);
            (-1..=1).any(|dy| {
                (-1..=1).any(|dx| {
                    let (xx, yy) = (x + dx, y + dy);
                    xx >= 0 && yy >= 0 && xx < w as i64 && yy < h as i64 && g[yy as usize * w + xx as usize]
                })
            })
        })
        .collect();
    let fw = fine.image.width;
    let masked = box_compare(&view, &full, &image.spectral, ss, &|i| {
        let (x, y) = ((i % fw) / ss, (i / fw) / ss);
        !grown[y * w + x]
    });
    let mut image_by_kind = Vec::new();
    for k in KINDS {
        let c = box_compare(&view, &full, &image.spectral, ss, &|i| {
            let (x, y) = ((i % fw) / ss, (i / fw) / ss);
            !grown[y * w + x] && image.kind[i] == k
        });
        if c.pixels > 0 {
            image_by_kind.push((k, c.nrmse, c.pixels));
        }
    }
    Ok(Matched {
        image_by_kind,
        caustic,
        image_nrmse,
        image_nrmse_no_glints: masked.nrmse,
        glint_pixels: grown.iter().filter(|&&b| b).count(),
        radius: view.radius,
    })
}
