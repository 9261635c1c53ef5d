//! One frame of ripple heights and its bilinear interpolant (heights, gradients).

use super::*;

/// One frame of ripple heights on the sample grid, for [`crate::surface::HeightField::Ripples`].
#[derive(Clone, Debug, PartialEq)]
pub struct RippleFrame {
    /// Samples along x (cells + 1, ≥ 2).
    pub nx: usize,
    /// Samples along y (cells + 1, ≥ 2).
    pub ny: usize,
    /// Position of sample (0, 0), metres.
    pub min: Vec2,
    /// Position of sample (nx − 1, ny − 1), metres.
    pub max: Vec2,
    /// Heights in metres, index j·nx + i, sample (i, j) at
    /// min + (max − min) · (i / (nx − 1), j / (ny − 1)).
    pub heights: Vec<f32>,
}

impl RippleFrame {
    /// A flat frame (h = 0) of `params`'s grid.
    pub fn flat(params: &RippleParams) -> Result<RippleFrame, SurfaceError> {
        Ok(RippleSim::new(params)?.frame())
    }

    /// Check the sizes (≥ 2 samples per axis, `heights` of nx·ny), the extent and that
    /// every height is finite.
    pub fn validate(&self) -> Result<(), SurfaceError> {
        if self.nx < 2 || self.ny < 2 {
            return Err(SurfaceError::InvalidMeshSize {
                cells_x: self.nx.saturating_sub(1),
                cells_y: self.ny.saturating_sub(1),
                reason: "a ripple frame needs at least 2 samples along each axis",
            });
        }
        let expected = self.nx.saturating_mul(self.ny);
        if self.heights.len() != expected {
            return Err(SurfaceError::GridLength {
                expected,
                got: self.heights.len(),
            });
        }
        let (min, max) = (self.min, self.max);
        if !(min.is_finite() && max.is_finite() && min.x < max.x && min.y < max.y) {
            return Err(SurfaceError::InvalidExtent { min, max });
        }
        match self.heights.iter().find(|h| !h.is_finite()) {
            Some(&h) => Err(SurfaceError::InvalidParameter {
                name: "ripple height",
                value: h as f64,
                reason: "must be finite",
            }),
            None => Ok(()),
        }
    }

    /// Cell of (x, y), clamped to the grid: lower-left sample (i, j), fractions (fx, fy).
    fn cell(&self, x: f32, y: f32) -> (usize, usize, f32, f32) {
        let axis = |v: f32, lo: f32, hi: f32, n: usize| {
            let u = ((v - lo) / (hi - lo) * (n - 1) as f32).clamp(0.0, (n - 1) as f32);
            let i = (u.floor() as usize).min(n - 2);
            (i, u - i as f32)
        };
        let (i, fx) = axis(x, self.min.x, self.max.x, self.nx);
        let (j, fy) = axis(y, self.min.y, self.max.y, self.ny);
        (i, j, fx, fy)
    }

    fn at(&self, i: usize, j: usize) -> f32 {
        self.heights[j * self.nx + i]
    }

    fn bilinear<T>(&self, x: f32, y: f32, f: impl Fn(usize, usize) -> T) -> T
    where
        T: std::ops::Add<Output = T> + std::ops::Sub<Output = T> + std::ops::Mul<f32, Output = T> + Copy,
    {
        let (i, j, fx, fy) = self.cell(x, y);
        let (a, b, c, d) = (f(i, j), f(i + 1, j), f(i, j + 1), f(i + 1, j + 1));
        let bottom = a + (b - a) * fx;
        let top = c + (d - c) * fx;
        bottom + (top - bottom) * fy
    }

    /// Height at (x, y), metres: bilinear in the samples, clamped to the edge values
    /// outside the grid.
    pub fn height(&self, x: f32, y: f32) -> f32 {
        self.bilinear(x, y, |i, j| self.at(i, j))
    }

    /// Gradient (∂h/∂x, ∂h/∂y) at (x, y): the central differences
    /// ((h_{i+1,j} − h_{i−1,j}) / 2Δx, (h_{i,j+1} − h_{i,j−1}) / 2Δy) at the samples, with
    /// the mirror walls of the simulation (so the normal component is 0 on a wall),
    /// bilinearly interpolated — continuous, and equal to the slope of the bilinear
    /// height as the grid is refined. Zero outside the grid, where the height is
    /// clamped to a constant.
    pub fn gradient(&self, x: f32, y: f32) -> Vec2 {
        let outside = |v: f32, lo: f32, hi: f32| v < lo || v > hi;
        if outside(x, self.min.x, self.max.x) || outside(y, self.min.y, self.max.y) {
            return Vec2::ZERO;
        }
        let d = (self.max - self.min) / Vec2::new((self.nx - 1) as f32, (self.ny - 1) as f32);
        self.bilinear(x, y, |i, j| {
            let (il, ir) = neighbours(i, self.nx);
            let (jd, ju) = neighbours(j, self.ny);
            Vec2::new(
                (self.at(ir, j) - self.at(il, j)) / (2.0 * d.x),
                (self.at(i, ju) - self.at(i, jd)) / (2.0 * d.y),
            )
        })
    }
}
