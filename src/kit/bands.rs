//! Band groups: four wavelengths per RGBA32F target, and their read-backs combined into
//! spectral values and a linear sRGB image.
use crate::optics::spectrum::{Bands, SpectralToRgb};
use crate::output::Image;

/// Wavelengths in groups of four (one per RGBA channel); the last group is padded by
/// repeating its last wavelength (padded channels are ignored).
pub fn band_groups(bands: &Bands) -> Vec<[f32; 4]> {
    bands
        .centres
        .chunks(4)
        .map(|c| {
            let mut g = [c[c.len() - 1]; 4];
            g[..c.len()].copy_from_slice(c);
            g
        })
        .collect()
}

/// Combines per-group RGBA read-backs (row 0 at the bottom) into spectral values and a
/// linear sRGB image (row 0 at the top); rows on the machine's cores.
pub fn assemble(width: usize, height: usize, bands: &Bands, groups: &[Vec<f32>]) -> (Image, Vec<f32>) {
    let nb = bands.len();
    let conv = SpectralToRgb::new(bands);
    let parts = crate::parallel::map_ranges(height, 64, |rows| {
        let mut spectral = vec![0f32; rows.len() * width * nb];
        let mut pixels = Vec::with_capacity(rows.len() * width);
        for (k, y) in rows.enumerate() {
            let gl_row = height - 1 - y;
            for x in 0..width {
                let vals = &mut spectral[(k * width + x) * nb..(k * width + x + 1) * nb];
                for (b, v) in vals.iter_mut().enumerate() {
                    *v = groups[b / 4][(gl_row * width + x) * 4 + b % 4];
                }
                pixels.push(conv.to_linear_srgb(vals));
            }
        }
        (spectral, pixels)
    });
    let mut spectral = Vec::with_capacity(width * height * nb);
    let mut pixels = Vec::with_capacity(width * height);
    for (s, p) in parts {
        spectral.extend_from_slice(&s);
        pixels.extend_from_slice(&p);
    }
    (Image { width, height, pixels }, spectral)
}

/// Converts spectral values (row 0 at the top) to a linear sRGB image.
pub fn spectral_to_image(width: usize, height: usize, bands: &Bands, spectral: &[f32]) -> Image {
    let nb = bands.len();
    let conv = SpectralToRgb::new(bands);
    let mut image = Image::new(width, height);
    for y in 0..height {
        for x in 0..width {
            let i = y * width + x;
            image.set(x, y, conv.to_linear_srgb(&spectral[i * nb..(i + 1) * nb]));
        }
    }
    image
}

/// One value per band of group `g` (four bands; the padding of the last group is 0):
/// `f` of each band's parameters, as a `vec4` uniform.
pub fn pack<T>(bands: &[T], g: usize, f: impl Fn(&T) -> f32) -> [f32; 4] {
    std::array::from_fn(|k| bands.get(g * 4 + k).map_or(0.0, &f))
}
