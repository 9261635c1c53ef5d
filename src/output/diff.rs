//! Error statistics and heat maps of an image against a reference.
//!
//! Three figures, each covering what the others miss: the norm ratio over the whole image
//! (ruled by the brightest pixels, the sun's glints and the sky), the RMSE over the mean with
//! the glints clamped (ruled by the water's own pixels), and the perceptual ꟻLIP error of the
//! display images (what a viewer sees, after exposure and tone map).

use super::image::{luminance, Image};
use super::png::{srgb_eotf, to_srgb8, Display};
use super::OutputError;

/// Floor of the denominator of relative errors, as a fraction of the
/// reference's peak value: relative errors are `|a − b| / max(|b|, eps)` with
/// `eps = RELATIVE_ERROR_FLOOR · max(reference)` (or `f64::MIN_POSITIVE` if the
/// reference is all ≤ 0). This keeps near-black reference pixels from
/// producing meaningless huge relative errors.
pub const RELATIVE_ERROR_FLOOR: f64 = 1e-3;

/// The clamp that takes the sun's glints out of [`DiffStats::glint_clamped_rmse_over_mean`],
/// in multiples of the reference's median luminance.
pub const GLINT_CLAMP: f64 = 10.0;

/// Relative error shown as full-scale red by [`heatmap`]: 10 %.
pub const HEATMAP_FULL_SCALE: f64 = 0.10;

/// Error statistics of an image `a` against a reference `b`, over all pixels
/// and all three channels (computed in f64).
///
/// Non-finite values are not hidden: a NaN anywhere makes the affected
/// statistics NaN (the max errors too). When serialised to JSON, non-finite
/// numbers (e.g. the infinite PSNR of identical images) become `null`.
#[derive(Clone, Copy, Debug, serde::Serialize)]
pub struct DiffStats {
    /// `sqrt(Σ|a−b|²) / sqrt(Σ|b|²)`; 0 if both sums are 0, ∞ if only the reference is 0.
    pub relative_rmse: f64,
    /// `max |a − b|`.
    pub max_abs_error: f64,
    /// `max |a − b| / max(|b|, eps)`, eps see [`RELATIVE_ERROR_FLOOR`].
    pub max_relative_error: f64,
    /// `10 · log10(peak² / MSE)` with `peak = max(reference)` and MSE the mean
    /// of `|a − b|²` over all channel samples; `f64::INFINITY` if MSE = 0.
    pub psnr_db: f64,
    /// Per-channel mean of `a`.
    pub mean_a: [f64; 3],
    /// Per-channel mean of the reference.
    pub mean_b: [f64; 3],
    /// `sqrt(mean |a' − b'|²) / mean(b')` over every channel sample, where `x'` is `x` with
    /// each channel clamped at [`DiffStats::glint_clamp`]: the error of the water, sky and
    /// floor with the sun's glints (and anything as bright) taken out of both images.
    pub glint_clamped_rmse_over_mean: f64,
    /// The clamp: [`GLINT_CLAMP`] × the reference's median luminance.
    pub glint_clamp: f64,
    /// The share of the reference's pixels whose luminance exceeds the clamp.
    pub glint_share: f64,
    /// The mean ꟻLIP error (NVIDIA's LDR-ꟻLIP, 0 = identical, 1 = most different, at 67
    /// pixels a degree) of the two images after the display mapping, as the PNGs show them.
    pub flip_mean: f64,
}

fn check_sizes(a: &Image, reference: &Image) -> Result<(), OutputError> {
    if (a.width, a.height) != (reference.width, reference.height) || a.pixels.len() != reference.pixels.len() {
        return Err(OutputError::SizeMismatch {
            expected: (reference.width, reference.height),
            found: (a.width, a.height),
        });
    }
    Ok(())
}

/// Peak (max channel value) of the reference, ignoring NaN; and the
/// relative-error floor derived from it.
fn peak_and_floor(reference: &Image) -> (f64, f64) {
    let peak = reference
        .pixels
        .iter()
        .flatten()
        .map(|&v| f64::from(v))
        .fold(f64::NEG_INFINITY, f64::max);
    let floor = if peak > 0.0 {
        (RELATIVE_ERROR_FLOOR * peak).max(f64::MIN_POSITIVE)
    } else {
        f64::MIN_POSITIVE
    };
    (peak, floor)
}

/// [`compare_displayed`] with the identity display ([`Display::default`]: linear values in
/// [0, 1] only sRGB-encoded, so a PNG decoded to linear is compared as it is shown).
pub fn compare(a: &Image, reference: &Image) -> Result<DiffStats, OutputError> {
    compare_displayed(a, reference, &Display::default())
}

/// Compares `a` with `reference`; see [`DiffStats`] for the definitions. `display` maps both
/// to the display images whose ꟻLIP error is taken (a scene's exposure and tone map).
/// Identical images give `relative_rmse = 0` and `psnr_db = ∞`.
/// Errors with [`OutputError::SizeMismatch`] when the sizes differ.
pub fn compare_displayed(a: &Image, reference: &Image, display: &Display) -> Result<DiffStats, OutputError> {
    check_sizes(a, reference)?;
    let (peak, floor) = peak_and_floor(reference);
    let mut sum_d2 = 0.0f64;
    let mut sum_b2 = 0.0f64;
    let mut max_abs = 0.0f64;
    let mut max_rel = 0.0f64;
    let mut nan = false;
    let mut sum_a = [0.0f64; 3];
    let mut sum_b = [0.0f64; 3];
    for (pa, pb) in a.pixels.iter().zip(&reference.pixels) {
        for c in 0..3 {
            let (va, vb) = (f64::from(pa[c]), f64::from(pb[c]));
            let d = (va - vb).abs();
            nan |= d.is_nan();
            sum_d2 += d * d;
            sum_b2 += vb * vb;
            max_abs = max_abs.max(d);
            max_rel = max_rel.max(d / vb.abs().max(floor));
            sum_a[c] += va;
            sum_b[c] += vb;
        }
    }
    if nan {
        max_abs = f64::NAN;
        max_rel = f64::NAN;
    }
    let relative_rmse = if sum_d2 == 0.0 {
        0.0
    } else {
        sum_d2.sqrt() / sum_b2.sqrt()
    };
    let n = a.pixels.len() as f64;
    let mse = if a.pixels.is_empty() { 0.0 } else { sum_d2 / (3.0 * n) };
    let psnr_db = if mse == 0.0 {
        f64::INFINITY
    } else {
        10.0 * (peak * peak / mse).log10()
    };
    let mean = |s: [f64; 3]| {
        if n > 0.0 {
            s.map(|v| v / n)
        } else {
            [0.0; 3]
        }
    };
    let (glint_clamped_rmse_over_mean, glint_clamp, glint_share) = glint_clamped(a, reference);
    Ok(DiffStats {
        relative_rmse,
        max_abs_error: max_abs,
        max_relative_error: max_rel,
        psnr_db,
        mean_a: mean(sum_a),
        mean_b: mean(sum_b),
        glint_clamped_rmse_over_mean,
        glint_clamp,
        glint_share,
        flip_mean: flip_mean(a, reference, display),
    })
}

/// [`DiffStats::glint_clamped_rmse_over_mean`], the clamp and the share of pixels above it.
fn glint_clamped(a: &Image, reference: &Image) -> (f64, f64, f64) {
    let mut lum: Vec<f64> = reference
        .pixels
        .iter()
        .map(|&p| f64::from(luminance(p)))
        .filter(|v| v.is_finite())
        .collect();
    if lum.is_empty() {
        return (f64::NAN, f64::NAN, f64::NAN);
    }
    let mid = lum.len() / 2;
    let median = *lum.select_nth_unstable_by(mid, f64::total_cmp).1;
    let clamp = GLINT_CLAMP * median;
    let above = reference
        .pixels
        .iter()
        .filter(|&&p| f64::from(luminance(p)) > clamp)
        .count();
    let (mut sum_d2, mut sum_b) = (0.0f64, 0.0f64);
    for (pa, pb) in a.pixels.iter().zip(&reference.pixels) {
        for c in 0..3 {
            let (va, vb) = (f64::from(pa[c]).min(clamp), f64::from(pb[c]).min(clamp));
            sum_d2 += (va - vb) * (va - vb);
            sum_b += vb;
        }
    }
    let n = 3.0 * reference.pixels.len() as f64;
    let rmse = (sum_d2 / n).sqrt();
    let ratio = if rmse == 0.0 { 0.0 } else { rmse / (sum_b / n) };
    (ratio, clamp, above as f64 / reference.pixels.len() as f64)
}

/// [`DiffStats::flip_mean`].
fn flip_mean(a: &Image, reference: &Image, display: &Display) -> f64 {
    let (Ok(w), Ok(h)) = (u32::try_from(a.width), u32::try_from(a.height)) else {
        return f64::NAN;
    };
    if w == 0 || h == 0 {
        return f64::NAN;
    }
    let test = nv_flip::FlipImageRgb8::with_data(w, h, &to_srgb8(a, display));
    let refr = nv_flip::FlipImageRgb8::with_data(w, h, &to_srgb8(reference, display));
    let map = nv_flip::flip(refr, test, nv_flip::DEFAULT_PIXELS_PER_DEGREE).to_vec();
    map.iter().map(|&v| f64::from(v)).sum::<f64>() / map.len() as f64
}

/// Colour ramp black → blue → yellow → red over `t ∈ [0, 1]` (knots at 0,
/// 1/3, 2/3, 1), piecewise linear in *sRGB-encoded* values. The returned
/// colour is linear (sRGB-decoded), so that writing the heat map with
/// `Display::default()` reproduces the ramp exactly.
fn ramp(t: f64) -> [f32; 3] {
    const KNOTS: [[f64; 3]; 4] = [[0.0, 0.0, 0.0], [0.0, 0.0, 1.0], [1.0, 1.0, 0.0], [1.0, 0.0, 0.0]];
    let s = t.clamp(0.0, 1.0) * 3.0;
    let i = (s.floor() as usize).min(2);
    let f = s - i as f64;
    let (k0, k1) = (KNOTS[i], KNOTS[i + 1]);
    [0, 1, 2].map(|c| srgb_eotf((k0[c] + (k1[c] - k0[c]) * f) as f32))
}

/// Per-pixel relative error heat map with full scale [`HEATMAP_FULL_SCALE`]
/// (10 %); see [`heatmap_with_scale`].
pub fn heatmap(a: &Image, reference: &Image) -> Result<Image, OutputError> {
    heatmap_with_scale(a, reference, HEATMAP_FULL_SCALE)
}

/// Per-pixel relative error `e = max_c |a_c − b_c| / max(max_c |b_c|, eps)`
/// (eps see [`RELATIVE_ERROR_FLOOR`]) mapped linearly from `0 ..= full_scale`
/// onto the ramp black (0) → blue (⅓) → yellow (⅔) → red (≥ full scale).
/// Pixels whose error is NaN are magenta. The result is a linear image meant
/// to be written with `Display::default()` (exposure 1, clamp).
pub fn heatmap_with_scale(a: &Image, reference: &Image, full_scale: f64) -> Result<Image, OutputError> {
    check_sizes(a, reference)?;
    let (_, floor) = peak_and_floor(reference);
    let pixels = a
        .pixels
        .iter()
        .zip(&reference.pixels)
        .map(|(pa, pb)| {
            let mut num = 0.0f64;
            let mut den = floor;
            let mut nan = false;
            for c in 0..3 {
                let d = (f64::from(pa[c]) - f64::from(pb[c])).abs();
                nan |= d.is_nan();
                num = num.max(d);
                den = den.max(f64::from(pb[c]).abs());
            }
            if nan {
                [1.0, 0.0, 1.0]
            } else {
                ramp(num / den / full_scale)
            }
        })
        .collect();
    Ok(Image {
        width: a.width,
        height: a.height,
        pixels,
    })
}

/// Formats a number compactly: fixed point normally, scientific when tiny or huge.
fn num(v: f64) -> String {
    if v != 0.0 && v.is_finite() && !(1e-3..1e6).contains(&v.abs()) {
        format!("{v:.3e}")
    } else {
        format!("{v:.4}")
    }
}

impl std::fmt::Display for DiffStats {
    /// One line, e.g.
    /// `relative RMSE 0.0123 (1.23%), max abs error 0.0456, max rel error 0.1000 (10.00%), PSNR 38.21 dB`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "relative RMSE {} ({:.2}%), RMSE/mean with glints clamped {:.2}% (clamp {} = {}× median luminance, {:.2}% of pixels above), ꟻLIP {:.4}, max abs error {}, max rel error {} ({:.2}%), PSNR {:.2} dB",
            num(self.relative_rmse),
            self.relative_rmse * 100.0,
            self.glint_clamped_rmse_over_mean * 100.0,
            num(self.glint_clamp),
            GLINT_CLAMP,
            self.glint_share * 100.0,
            self.flip_mean,
            num(self.max_abs_error),
            num(self.max_relative_error),
            self.max_relative_error * 100.0,
            self.psnr_db
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grey(w: usize, h: usize, v: f32) -> Image {
        Image::from_fn(w, h, |_, _| [v; 3])
    }

    /// A sea of 0.2 with one glint of 1000 that the GPU image misses by 10%, and the water off
    /// by 5% everywhere: the norm ratio sees the glint, the clamped figure the water.
    #[test]
    fn the_glint_rules_the_norm_ratio_and_not_the_clamped_figure() {
        let (w, h) = (32, 32);
        let reference = Image::from_fn(w, h, |x, y| if (x, y) == (3, 3) { [1000.0; 3] } else { [0.2; 3] });
        let gpu = Image::from_fn(w, h, |x, y| if (x, y) == (3, 3) { [900.0; 3] } else { [0.21; 3] });
        let s = compare(&gpu, &reference).unwrap();
        assert!((s.relative_rmse - 0.1).abs() < 1e-4, "{}", s.relative_rmse);
        assert!(
            (s.glint_clamp - 2.0).abs() < 1e-6,
            "10 × the median luminance 0.2: {}",
            s.glint_clamp
        );
        assert!((s.glint_share - 1.0 / 1024.0).abs() < 1e-12);
        // Clamped at 2, the glint is 2 in both: only the water's 0.01 remains, over a mean of
        // (1023 · 0.2 + 2) / 1024.
        let mean = (1023.0 * 0.2 + 2.0) / 1024.0;
        let expected = (0.01f64.powi(2) * 1023.0 / 1024.0).sqrt() / mean;
        assert!(
            (s.glint_clamped_rmse_over_mean - expected).abs() < 1e-6,
            "{} vs {expected}",
            s.glint_clamped_rmse_over_mean
        );
        // The display images differ (0.2 vs 0.21 after sRGB encoding): ꟻLIP sees it, a little.
        assert!(s.flip_mean > 0.0 && s.flip_mean < 0.1, "{}", s.flip_mean);
    }

    /// ꟻLIP grows with what a viewer sees: nothing for identical images, more for a larger
    /// difference, and a display mapping that saturates both images hides it.
    #[test]
    fn flip_follows_the_display_images() {
        let reference = Image::from_fn(48, 48, |x, y| [0.1 + 0.01 * (x % 8) as f32, 0.3, 0.05 * (y % 4) as f32]);
        let near = Image::from_fn(48, 48, |x, y| reference.get(x, y).map(|v| v * 1.05));
        let far = Image::from_fn(48, 48, |x, y| reference.get(x, y).map(|v| v * 1.5));
        let f = |a: &Image, d: &Display| compare_displayed(a, &reference, d).unwrap().flip_mean;
        let id = Display::default();
        assert_eq!(f(&reference, &id), 0.0);
        assert!(
            0.0 < f(&near, &id) && f(&near, &id) < f(&far, &id),
            "{} {}",
            f(&near, &id),
            f(&far, &id)
        );
        let blinding = Display {
            exposure: 1000.0,
            ..Display::default()
        };
        assert!(
            f(&far, &blinding) < 0.01 * f(&far, &id),
            "both clamp to white: {}",
            f(&far, &blinding)
        );
    }

    #[test]
    fn identical_images() {
        let img = Image::from_fn(5, 4, |x, y| [x as f32, y as f32, 0.5]);
        let s = compare(&img, &img).unwrap();
        assert_eq!(s.relative_rmse, 0.0);
        assert_eq!(s.max_abs_error, 0.0);
        assert_eq!(s.max_relative_error, 0.0);
        assert_eq!(s.psnr_db, f64::INFINITY);
        assert_eq!(s.mean_a, s.mean_b);
        assert!((s.mean_a[0] - 2.0).abs() < 1e-12);
        let line = s.to_string();
        assert!(line.starts_with("relative RMSE 0.0000 (0.00%)"), "{line}");
        assert!(line.contains("PSNR inf dB"), "{line}");
        let json = serde_json::to_string(&s).unwrap();
        assert!(json.contains("\"psnr_db\":null"), "{json}");
    }

    #[test]
    fn known_perturbation() {
        let b = grey(2, 2, 1.0);
        let mut a = b.clone();
        a.pixels[3][1] = 1.25; // |d| = 0.25, exactly representable
        let s = compare(&a, &b).unwrap();
        // Σd² = 0.0625, Σb² = 12 → rmse = 0.25 / sqrt(12)
        assert!((s.relative_rmse - 0.25 / 12f64.sqrt()).abs() < 1e-12);
        assert!((s.relative_rmse - 0.072_168_783_6).abs() < 1e-9);
        assert_eq!(s.max_abs_error, 0.25);
        assert_eq!(s.max_relative_error, 0.25);
        // MSE = 0.0625 / 12, peak 1 → 10·log10(192)
        assert!((s.psnr_db - 10.0 * 192f64.log10()).abs() < 1e-9);
        assert!((s.psnr_db - 22.833_012).abs() < 1e-5);
        assert!((s.mean_a[1] - 1.0625).abs() < 1e-12);
        assert_eq!(s.mean_b, [1.0; 3]);
        let line = s.to_string();
        assert!(line.contains("(7.22%)") && line.contains("22.83 dB"), "{line}");
    }

    #[test]
    fn relative_error_floor_near_black() {
        let mut b = grey(2, 1, 0.0);
        b.pixels[0] = [10.0; 3];
        let mut a = b.clone();
        a.pixels[1] = [0.001, 0.0, 0.0];
        let s = compare(&a, &b).unwrap();
        // eps = 1e-3 · 10 = 0.01 → 0.001 / 0.01
        assert!((s.max_relative_error - 0.1).abs() < 1e-6);
    }

    #[test]
    fn nan_is_not_hidden() {
        let b = grey(2, 1, 1.0);
        let mut a = b.clone();
        a.pixels[0][0] = f32::NAN;
        let s = compare(&a, &b).unwrap();
        assert!(s.relative_rmse.is_nan() && s.max_abs_error.is_nan() && s.psnr_db.is_nan());
        let h = heatmap(&a, &b).unwrap();
        assert_eq!(h.pixels[0], [1.0, 0.0, 1.0]);
        assert_eq!(h.pixels[1], [0.0; 3]);
    }

    #[test]
    fn size_mismatch_errors() {
        let a = grey(2, 3, 1.0);
        let b = grey(3, 2, 1.0);
        let err = compare(&a, &b).unwrap_err();
        assert!(matches!(
            err,
            OutputError::SizeMismatch {
                expected: (3, 2),
                found: (2, 3)
            }
        ));
        assert!(err.to_string().contains("2x3") && err.to_string().contains("3x2"));
        assert!(heatmap(&a, &b).is_err());
    }

    #[test]
    fn heatmap_scale() {
        let b = grey(5, 1, 1.0);
        let a = Image::from_fn(5, 1, |x, _| [1.0 + [0.0, 0.1 / 3.0, 0.2 / 3.0, 0.1, 0.5][x]; 3]);
        let h = heatmap(&a, &b).unwrap();
        let close = |p: [f32; 3], q: [f32; 3]| (0..3).all(|c| (p[c] - q[c]).abs() < 1e-4);
        assert!(close(h.pixels[0], [0.0, 0.0, 0.0]), "{:?}", h.pixels[0]);
        assert!(close(h.pixels[1], [0.0, 0.0, 1.0]), "{:?}", h.pixels[1]);
        assert!(close(h.pixels[2], [1.0, 1.0, 0.0]), "{:?}", h.pixels[2]);
        assert!(close(h.pixels[3], [1.0, 0.0, 0.0]), "{:?}", h.pixels[3]);
        assert!(close(h.pixels[4], [1.0, 0.0, 0.0]), "{:?}", h.pixels[4]);
        // midway black→blue is encoded 0.5 blue
        let mid = ramp(1.0 / 6.0);
        assert!((crate::output::srgb_oetf(mid[2]) - 0.5).abs() < 1e-5);
    }
}
