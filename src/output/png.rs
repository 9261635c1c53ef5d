//! Display mapping (exposure, tone map, sRGB encoding) and 8-bit PNG files.
//!
//! The display mapping of a linear radiance pixel `L` (linear sRGB primaries) is
//!
//! ```text
//! pixel = quantise8(srgb_oetf(tonemap(exposure · L)))
//! ```
//!
//! * `tonemap` is [`ToneMap::Clamp`] (clamp each channel to [0, 1]) or
//!   [`ToneMap::Reinhard`] (extended Reinhard on luminance, hue preserving, then clamp);
//! * `srgb_oetf` is the exact piecewise IEC 61966-2-1 curve ([`srgb_oetf`]);
//! * `quantise8(v) = round(255 · v)` (half rounds up).
//!
//! Pixels with any non-finite channel (NaN, +inf or −inf) are written as
//! magenta `(255, 0, 255)` so that numerical failures are visible.

use std::fs::File;
use std::io::BufReader;
use std::path::Path;

use ::image::ImageEncoder;

use super::image::{luminance, Image};
#[cfg(doc)]
use super::write_atomic;
use super::{Batch, OutputError};

/// Tone-mapping operator, applied after exposure and before sRGB encoding.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ToneMap {
    /// Clamp each channel to [0, 1].
    Clamp,
    /// Extended Reinhard on luminance `Y` (Rec. 709 weights):
    /// `L' = L · (1 + Y/w²) / (1 + Y)` with white point `w` ([`Display::white`]),
    /// then clamp each channel to [0, 1]. The same factor scales all three
    /// channels, so chromaticity is preserved wherever no channel clips.
    /// A luminance of `w` maps to 1. Pixels with `Y ≤ 0` are only clamped.
    /// A non-positive or NaN `w` is treated as `w = ∞` (plain `L/(1+Y)`).
    Reinhard,
}

/// How linear radiance is turned into display pixels; see the module docs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Display {
    /// Multiplier applied to radiance before tone mapping.
    pub exposure: f32,
    /// The tone map after exposure.
    pub tonemap: ToneMap,
    /// Reinhard white point `w` (luminance after exposure that maps to 1).
    /// Unused by [`ToneMap::Clamp`].
    pub white: f32,
}

impl Default for Display {
    /// Exposure 1, clamp, white 1: linear values in [0, 1] are only sRGB-encoded.
    fn default() -> Self {
        Display {
            exposure: 1.0,
            tonemap: ToneMap::Clamp,
            white: 1.0,
        }
    }
}

/// sRGB opto-electronic transfer function (IEC 61966-2-1), linear → encoded:
/// `12.92 v` for `v ≤ 0.0031308`, else `1.055 v^(1/2.4) − 0.055`.
/// Not clamped; negative inputs follow the linear segment.
#[inline]
pub fn srgb_oetf(v: f32) -> f32 {
    if v <= 0.003_130_8 {
        12.92 * v
    } else {
        1.055 * v.powf(1.0 / 2.4) - 0.055
    }
}

/// Inverse of [`srgb_oetf`] (encoded → linear):
/// `v / 12.92` for `v ≤ 0.04045`, else `((v + 0.055) / 1.055)^2.4`.
#[inline]
pub fn srgb_eotf(v: f32) -> f32 {
    if v <= 0.040_45 {
        v / 12.92
    } else {
        ((v + 0.055) / 1.055).powf(2.4)
    }
}

/// Exposure and tone map of one linear pixel: the result is linear, in [0, 1]
/// for finite input (before sRGB encoding). Non-finite input gives
/// unspecified output; [`to_srgb8`] handles that case separately.
pub fn tonemap(rgb: [f32; 3], display: &Display) -> [f32; 3] {
    let l = [
        rgb[0] * display.exposure,
        rgb[1] * display.exposure,
        rgb[2] * display.exposure,
    ];
    let scaled = match display.tonemap {
        ToneMap::Clamp => l,
        ToneMap::Reinhard => {
            let y = luminance(l);
            if y > 0.0 && y.is_finite() {
                let w = display.white;
                let inv_w2 = if w > 0.0 { 1.0 / (w * w) } else { 0.0 };
                let k = (1.0 + y * inv_w2) / (1.0 + y);
                [l[0] * k, l[1] * k, l[2] * k]
            } else {
                l
            }
        }
    };
    scaled.map(|v| v.clamp(0.0, 1.0))
}

/// Converts an image to 8-bit sRGB, row 0 at the top, 3 bytes per pixel
/// (`width · height · 3` bytes), using the display mapping in the module docs.
/// Pixels with any non-finite channel become magenta `(255, 0, 255)`.
pub fn to_srgb8(image: &Image, display: &Display) -> Vec<u8> {
    let mut out = Vec::with_capacity(image.pixels.len() * 3);
    for p in &image.pixels {
        if !p.iter().all(|v| v.is_finite()) {
            out.extend_from_slice(&[255, 0, 255]);
            continue;
        }
        let t = tonemap(*p, display);
        for v in t {
            let e = srgb_oetf(v);
            // NaN (e.g. from a NaN exposure) saturates to 0 with `as u8`.
            out.push((e * 255.0 + 0.5).clamp(0.0, 255.0) as u8);
        }
    }
    out
}

/// Writes `image` as an 8-bit sRGB PNG through the display mapping
/// ([`to_srgb8`]). Atomic: see [`write_atomic`].
pub fn write_png(path: &Path, image: &Image, display: &Display) -> Result<(), OutputError> {
    let mut batch = Batch::new();
    batch.png(path, image, display)?;
    batch.commit()
}

/// Writes already-encoded RGB8 data (row 0 at the top, `width · height · 3`
/// bytes) as a PNG. Atomic: see [`write_atomic`].
pub fn write_png_rgb8(path: &Path, width: usize, height: usize, rgb: &[u8]) -> Result<(), OutputError> {
    let mut batch = Batch::new();
    batch.png_rgb8(path, width, height, rgb)?;
    batch.commit()
}

impl Batch {
    /// [`write_png`] into the batch.
    pub fn png(&mut self, path: &Path, image: &Image, display: &Display) -> Result<(), OutputError> {
        let rgb = to_srgb8(image, display);
        self.png_rgb8(path, image.width, image.height, &rgb)
    }

    /// [`write_png_rgb8`] into the batch.
    pub fn png_rgb8(&mut self, path: &Path, width: usize, height: usize, rgb: &[u8]) -> Result<(), OutputError> {
        let expected = width * height * 3;
        if rgb.len() != expected {
            return Err(OutputError::BufferLength {
                path: path.to_path_buf(),
                width,
                height,
                expected,
                found: rgb.len(),
            });
        }
        let png_err = |source| OutputError::Png {
            path: path.to_path_buf(),
            source,
        };
        let (w, h) = match (u32::try_from(width), u32::try_from(height)) {
            (Ok(w), Ok(h)) => (w, h),
            _ => {
                return Err(png_err(::image::ImageError::Limits(
                    ::image::error::LimitError::from_kind(::image::error::LimitErrorKind::DimensionError),
                )))
            }
        };
        self.file(path, |writer| {
            ::image::codecs::png::PngEncoder::new(writer)
                .write_image(rgb, w, h, ::image::ExtendedColorType::Rgb8)
                .map_err(png_err)
        })
    }
}

/// Reads a PNG as 8-bit RGB (converting other colour types; alpha dropped).
/// Returns `(width, height, bytes)`, row 0 at the top.
pub fn read_png_rgb8(path: &Path) -> Result<(usize, usize, Vec<u8>), OutputError> {
    let file = File::open(path).map_err(|source| OutputError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let mut reader = ::image::ImageReader::new(BufReader::new(file));
    reader.set_format(::image::ImageFormat::Png);
    let decoded = reader.decode().map_err(|source| OutputError::Png {
        path: path.to_path_buf(),
        source,
    })?;
    let rgb = decoded.into_rgb8();
    Ok((rgb.width() as usize, rgb.height() as usize, rgb.into_raw()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::atomic::tests::scratch_dir;

    #[test]
    fn srgb_oetf_known_values() {
        assert!((srgb_oetf(0.5) - 0.735_357).abs() < 1e-5);
        assert_eq!(srgb_oetf(0.0), 0.0);
        assert!((srgb_oetf(1.0) - 1.0).abs() < 1e-6);
        // knee: both branches meet at 0.0031308 → 0.040450 (continuous)
        let below = srgb_oetf(0.003_130_8);
        let above = srgb_oetf(0.003_130_9);
        assert!((below - 0.040_449_936).abs() < 1e-7, "{below}");
        assert!((above - below).abs() < 1e-5, "{below} {above}");
        assert!((srgb_oetf(0.001) - 0.012_92).abs() < 1e-7);
        for i in 0..=100 {
            let v = i as f32 / 100.0;
            assert!((srgb_eotf(srgb_oetf(v)) - v).abs() < 1e-5);
        }
    }

    #[test]
    fn clamp_display_mapping() {
        let img = Image {
            width: 4,
            height: 1,
            pixels: vec![
                [0.0, 0.5, 1.0],
                [2.0, -1.0, 0.218_6],
                [0.25, 0.25, 0.25],
                [1e-4, 0.0, 0.0],
            ],
        };
        let b = to_srgb8(&img, &Display::default());
        // 0.5 → 0.7354 → 187.5 → 188; 0.2186 → 0.5049 → 128.75 → 129; 0.25 → 0.5371 → 137
        assert_eq!(b, vec![0, 188, 255, 255, 0, 129, 137, 137, 137, 0, 0, 0]);
        // exposure doubles
        let d = Display {
            exposure: 2.0,
            ..Display::default()
        };
        assert_eq!(&to_srgb8(&img, &d)[6..9], &[188, 188, 188]);
    }

    #[test]
    fn non_finite_pixels_are_magenta() {
        let img = Image {
            width: 3,
            height: 1,
            pixels: vec![[f32::NAN, 0.0, 0.0], [0.1, f32::INFINITY, 0.0], [0.0, 0.0, 0.0]],
        };
        for tm in [ToneMap::Clamp, ToneMap::Reinhard] {
            let d = Display {
                tonemap: tm,
                ..Display::default()
            };
            assert_eq!(to_srgb8(&img, &d), vec![255, 0, 255, 255, 0, 255, 0, 0, 0]);
        }
    }

    #[test]
    fn reinhard_preserves_chromaticity_and_maps_white_to_one() {
        let d = Display {
            exposure: 1.0,
            tonemap: ToneMap::Reinhard,
            white: 4.0,
        };
        for rgb in [[0.8f32, 0.4, 0.1], [0.05, 0.2, 0.9], [0.3, 0.3, 0.3], [1.5, 1.0, 0.8]] {
            let t = tonemap(rgb, &d);
            let s: f32 = rgb.iter().sum();
            let ts: f32 = t.iter().sum();
            for c in 0..3 {
                assert!((t[c] / ts - rgb[c] / s).abs() < 1e-6, "{rgb:?} -> {t:?}");
            }
            // compresses: luminance does not increase
            assert!(luminance(t) <= luminance(rgb) + 1e-6);
        }
        // a grey of luminance w maps to exactly 1
        let t = tonemap([4.0; 3], &d);
        for v in t {
            assert!((v - 1.0).abs() < 1e-5, "{t:?}");
        }
        // plain formula check: Y = 1, w = 4: k = (1 + 1/16)/2
        let t = tonemap([1.0; 3], &d);
        assert!((t[0] - 0.531_25).abs() < 1e-6);
        // bright saturated colours clip but stay finite and in range
        let t = tonemap([100.0, 0.0, 0.0], &d);
        assert!(t.iter().all(|v| (0.0..=1.0).contains(v)));
    }

    #[test]
    fn tonemap_serde_lowercase() {
        assert_eq!(serde_json::to_string(&ToneMap::Reinhard).unwrap(), "\"reinhard\"");
        let t: ToneMap = serde_json::from_str("\"clamp\"").unwrap();
        assert_eq!(t, ToneMap::Clamp);
    }

    #[test]
    fn png_round_trip() {
        let dir = scratch_dir("png");
        let path = dir.join("gradient.png");
        let img = Image::from_fn(7, 5, |x, y| {
            [x as f32 / 6.0, y as f32 / 4.0, ((x * y) as f32 / 24.0) * 3.0]
        });
        let display = Display {
            exposure: 1.5,
            tonemap: ToneMap::Reinhard,
            white: 2.0,
        };
        write_png(&path, &img, &display).unwrap();
        let decoded = ::image::open(&path).unwrap().into_rgb8();
        assert_eq!((decoded.width(), decoded.height()), (7, 5));
        assert_eq!(decoded.into_raw(), to_srgb8(&img, &display));
        // row 0 at the top: pixel (0, 0) is the darkest
        let (w, h, bytes) = read_png_rgb8(&path).unwrap();
        assert_eq!((w, h), (7, 5));
        assert_eq!(&bytes[0..3], &[0, 0, 0]);
        let leftovers: Vec<_> = std::fs::read_dir(&dir).unwrap().collect();
        assert_eq!(leftovers.len(), 1);
        std::fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn png_rgb8_wrong_length_is_an_error() {
        let dir = scratch_dir("png-len");
        let path = dir.join("bad.png");
        let err = write_png_rgb8(&path, 2, 2, &[0; 11]).unwrap_err();
        assert!(err.to_string().contains("bad.png"), "{err}");
        assert!(!path.exists());
        std::fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn read_png_missing_file_names_path() {
        let err = read_png_rgb8(Path::new("/nonexistent/waterlight/missing.png")).unwrap_err();
        assert!(err.to_string().contains("missing.png"), "{err}");
    }
}
