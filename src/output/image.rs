//! The linear-light RGB image type.

/// Rec. 709 / linear-sRGB luminance weights (Y of CIE XYZ for linear sRGB primaries).
pub const LUMINANCE_WEIGHTS: [f32; 3] = [0.2126, 0.7152, 0.0722];

/// Relative luminance `Y = 0.2126 R + 0.7152 G + 0.0722 B` of a linear sRGB colour.
#[inline]
pub fn luminance(rgb: [f32; 3]) -> f32 {
    LUMINANCE_WEIGHTS[0] * rgb[0] + LUMINANCE_WEIGHTS[1] * rgb[1] + LUMINANCE_WEIGHTS[2] * rgb[2]
}

/// A linear-light RGB image, row 0 at the top, pixels stored row-major
/// (`pixels[y * width + x]`).
///
/// For renders: linear sRGB (Rec. 709) primaries, radiance in the document's
/// units "W m⁻² sr⁻¹, luminous-weighted".
#[derive(Clone, Debug, PartialEq)]
pub struct Image {
    /// Pixels across.
    pub width: usize,
    /// Pixels down.
    pub height: usize,
    /// Linear RGB per pixel, `pixels[y * width + x]`, row 0 at the top.
    pub pixels: Vec<[f32; 3]>,
}

impl Image {
    /// A black (all-zero) image.
    pub fn new(width: usize, height: usize) -> Image {
        Image {
            width,
            height,
            pixels: vec![[0.0; 3]; width * height],
        }
    }

    /// An image whose pixel `(x, y)` (row 0 at the top) is `f(x, y)`.
    pub fn from_fn(width: usize, height: usize, mut f: impl FnMut(usize, usize) -> [f32; 3]) -> Image {
        let mut pixels = Vec::with_capacity(width * height);
        for y in 0..height {
            for x in 0..width {
                pixels.push(f(x, y));
            }
        }
        Image { width, height, pixels }
    }

    /// Converts an OpenGL read-back buffer (`glReadPixels(…, RGBA, FLOAT, …)`:
    /// row 0 at the **bottom**, 4 floats per pixel) into an [`Image`]: alpha
    /// is dropped and rows are flipped so that row 0 is at the top.
    ///
    /// # Panics
    /// If `data.len() != width * height * 4`.
    pub fn from_rgba_f32_bottom_up(width: usize, height: usize, data: &[f32]) -> Image {
        assert_eq!(
            data.len(),
            width * height * 4,
            "RGBA read-back buffer has {} floats, expected {}x{}x4 = {}",
            data.len(),
            width,
            height,
            width * height * 4
        );
        let mut pixels = Vec::with_capacity(width * height);
        if width > 0 {
            for row in data.chunks_exact(width * 4).rev() {
                pixels.extend(row.chunks_exact(4).map(|p| [p[0], p[1], p[2]]));
            }
        }
        Image { width, height, pixels }
    }

    /// The inverse of [`Image::from_rgba_f32_bottom_up`]: RGBA floats, row 0
    /// at the bottom (OpenGL texture upload order), alpha set to 1.
    pub fn to_rgba_f32_bottom_up(&self) -> Vec<f32> {
        let mut out = Vec::with_capacity(self.width * self.height * 4);
        if self.width > 0 {
            for row in self.pixels.chunks_exact(self.width).rev() {
                for p in row {
                    out.extend_from_slice(&[p[0], p[1], p[2], 1.0]);
                }
            }
        }
        out
    }

    #[inline]
    fn index(&self, x: usize, y: usize) -> usize {
        assert!(
            x < self.width && y < self.height,
            "pixel ({x}, {y}) outside {}x{} image",
            self.width,
            self.height
        );
        y * self.width + x
    }

    /// Pixel at column `x`, row `y` (row 0 at the top).
    ///
    /// # Panics
    /// If `(x, y)` is outside the image.
    #[inline]
    pub fn get(&self, x: usize, y: usize) -> [f32; 3] {
        self.pixels[self.index(x, y)]
    }

    /// Sets the pixel at column `x`, row `y` (row 0 at the top).
    ///
    /// # Panics
    /// If `(x, y)` is outside the image.
    #[inline]
    pub fn set(&mut self, x: usize, y: usize, rgb: [f32; 3]) {
        let i = self.index(x, y);
        self.pixels[i] = rgb;
    }

    /// How many pixels have a NaN or infinite channel.
    pub fn non_finite_pixels(&self) -> usize {
        self.pixels.iter().filter(|p| !p.iter().all(|v| v.is_finite())).count()
    }

    /// Per-channel mean (accumulated in f64). `[0, 0, 0]` for an empty image.
    pub fn mean(&self) -> [f32; 3] {
        if self.pixels.is_empty() {
            return [0.0; 3];
        }
        let mut sum = [0.0f64; 3];
        for p in &self.pixels {
            for c in 0..3 {
                sum[c] += f64::from(p[c]);
            }
        }
        let n = self.pixels.len() as f64;
        [(sum[0] / n) as f32, (sum[1] / n) as f32, (sum[2] / n) as f32]
    }

    /// Concatenates images left to right. The result is as tall as the tallest
    /// input; shorter images are top-aligned and padded with black below.
    /// An empty slice gives a 0×0 image.
    pub fn side_by_side(images: &[&Image]) -> Image {
        let width = images.iter().map(|i| i.width).sum();
        let height = images.iter().map(|i| i.height).max().unwrap_or(0);
        let mut out = Image::new(width, height);
        let mut x0 = 0;
        for img in images {
            for y in 0..img.height {
                let src = &img.pixels[y * img.width..(y + 1) * img.width];
                let dst = y * width + x0;
                out.pixels[dst..dst + img.width].copy_from_slice(src);
            }
            x0 += img.width;
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn new_is_black() {
        let img = Image::new(3, 2);
        assert_eq!(img.pixels.len(), 6);
        assert!(img.pixels.iter().all(|p| *p == [0.0; 3]));
    }

    #[test]
    fn from_rgba_bottom_up_flips_rows_and_drops_alpha() {
        // 2x3 image; GL row 0 (bottom) holds value 0.., row 2 (top) holds 20..
        let (w, h) = (2, 3);
        let mut data = Vec::new();
        for gl_row in 0..h {
            for x in 0..w {
                let v = (gl_row * 10 + x) as f32;
                data.extend_from_slice(&[v, v + 0.25, v + 0.5, 99.0]);
            }
        }
        let img = Image::from_rgba_f32_bottom_up(w, h, &data);
        assert_eq!((img.width, img.height), (2, 3));
        assert_eq!(img.get(0, 0), [20.0, 20.25, 20.5]); // top row = last GL row
        assert_eq!(img.get(1, 0), [21.0, 21.25, 21.5]);
        assert_eq!(img.get(0, 2), [0.0, 0.25, 0.5]); // bottom row = first GL row
        assert_eq!(img.get(1, 1), [11.0, 11.25, 11.5]);
        assert_eq!(img.to_rgba_f32_bottom_up().len(), data.len());
        let back = Image::from_rgba_f32_bottom_up(w, h, &img.to_rgba_f32_bottom_up());
        assert_eq!(back, img);
    }

    #[test]
    #[should_panic]
    fn from_rgba_bottom_up_wrong_length_panics() {
        let _ = Image::from_rgba_f32_bottom_up(2, 2, &[0.0; 15]);
    }

    #[test]
    fn get_set_mean() {
        let mut img = Image::new(2, 2);
        img.set(1, 0, [4.0, 8.0, 12.0]);
        assert_eq!(img.get(1, 0), [4.0, 8.0, 12.0]);
        assert_eq!(img.pixels[1], [4.0, 8.0, 12.0]);
        assert_eq!(img.mean(), [1.0, 2.0, 3.0]);
        assert_eq!(Image::new(0, 0).mean(), [0.0; 3]);
    }

    #[test]
    fn side_by_side_pads_shorter_images() {
        let a = Image::from_fn(2, 2, |x, y| [x as f32, y as f32, 1.0]);
        let b = Image::from_fn(1, 3, |_, y| [5.0, y as f32, 2.0]);
        let s = Image::side_by_side(&[&a, &b]);
        assert_eq!((s.width, s.height), (3, 3));
        assert_eq!(s.get(1, 1), [1.0, 1.0, 1.0]);
        assert_eq!(s.get(2, 2), [5.0, 2.0, 2.0]);
        assert_eq!(s.get(0, 2), [0.0; 3]); // padding
        assert_eq!(Image::side_by_side(&[]), Image::new(0, 0));
    }

    #[test]
    fn luminance_of_white_is_one() {
        assert!((luminance([1.0; 3]) - 1.0).abs() < 1e-6);
    }
}
