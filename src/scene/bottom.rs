//! The water's bottom: none, flat, a bathymetry grid, or a slope; its albedo by wavelength and
//! its pattern.
use glam::Vec2;

/// The water's bottom (`[bottom]`): depths in metres under the mean surface z = 0 (positive
/// down), albedo by wavelength.
#[derive(Clone, Debug, PartialEq)]
pub enum Bottom {
    /// Infinitely deep water.
    Infinite,
    /// A flat Lambertian bottom at `depth` metres under the mean surface.
    Constant {
        /// Metres under the mean surface.
        depth: f32,
        /// Lambertian albedo by wavelength.
        albedo: Albedo,
        /// Spatial variation of the albedo.
        pattern: BottomPattern,
    },
    /// A Lambertian floor whose depth comes from a grey-scale PNG (a bathymetry map).
    HeightMap {
        /// The depths, metres, on a regular grid.
        grid: std::sync::Arc<DepthGrid>,
        /// Lambertian albedo by wavelength.
        albedo: Albedo,
        /// Spatial variation of the albedo.
        pattern: BottomPattern,
    },
    /// A Lambertian floor whose depth is `depth` at `origin` and grows at `slope` (radians)
    /// along `direction` (radians from +x), clamped to [min_depth, max_depth]: a shore or reef.
    Slope {
        /// Depth at `origin`, metres.
        depth: f32,
        /// Where the depth is `depth`, metres (x, y).
        origin: Vec2,
        /// Angle of the floor to the horizontal, radians.
        slope: f32,
        /// Direction in which the depth grows, radians from +x toward +y.
        direction: f32,
        /// Shallowest depth, metres.
        min_depth: f32,
        /// Deepest depth, metres.
        max_depth: f32,
        /// Lambertian albedo by wavelength.
        albedo: Albedo,
        /// Spatial variation of the albedo.
        pattern: BottomPattern,
    },
}

impl Bottom {
    /// The floor's albedo and pattern, None for infinitely deep water.
    pub fn material(&self) -> Option<(&Albedo, BottomPattern)> {
        match self {
            Bottom::Infinite => None,
            Bottom::Constant { albedo, pattern, .. }
            | Bottom::Slope { albedo, pattern, .. }
            | Bottom::HeightMap { albedo, pattern, .. } => Some((albedo, *pattern)),
        }
    }
}

/// Depths (metres, positive down) on a regular nx × ny grid of samples spanning [min, max]
/// (sample (0, 0) at min, (nx−1, ny−1) at max), bilinear between samples, clamped outside.
#[derive(Clone, Debug, PartialEq)]
pub struct DepthGrid {
    /// Samples along x (at least 2).
    pub nx: usize,
    /// Samples along y (at least 2).
    pub ny: usize,
    /// Position of sample (0, 0), metres.
    pub min: Vec2,
    /// Position of sample (nx − 1, ny − 1), metres.
    pub max: Vec2,
    /// Depths, metres, row by row (x fastest), nx × ny of them.
    pub depths: Vec<f32>,
}

impl DepthGrid {
    /// Depth at (x, y), metres: bilinear between samples, the edge samples' outside.
    pub fn depth(&self, x: f32, y: f32) -> f32 {
        let f = (Vec2::new(x, y) - self.min) / (self.max - self.min)
            * Vec2::new((self.nx - 1) as f32, (self.ny - 1) as f32);
        let f = f.clamp(Vec2::ZERO, Vec2::new((self.nx - 1) as f32, (self.ny - 1) as f32));
        let (i, j) = ((f.x as usize).min(self.nx - 2), (f.y as usize).min(self.ny - 2));
        let (u, v) = (f.x - i as f32, f.y - j as f32);
        let d = |a: usize, b: usize| self.depths[b * self.nx + a];
        let top = d(i, j) + (d(i + 1, j) - d(i, j)) * u;
        let bottom = d(i, j + 1) + (d(i + 1, j + 1) - d(i, j + 1)) * u;
        top + (bottom - top) * v
    }

    /// The deepest sample.
    pub fn max_depth(&self) -> f32 {
        self.depths.iter().cloned().fold(0.0, f32::max)
    }

    /// Sample spacing in x and y, metres.
    pub fn cell(&self) -> Vec2 {
        (self.max - self.min) / Vec2::new((self.nx - 1) as f32, (self.ny - 1) as f32)
    }
}

/// Spatial variation of the bottom's albedo.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BottomPattern {
    /// The same albedo everywhere.
    Uniform,
    /// Sand ripple marks: albedo × (0.85 + 0.15 sin(2π x/0.7 m + 0.8 sin(2π y/3.1 m))).
    Ripples,
}

impl BottomPattern {
    /// The albedo factor at bottom point (x, y); mirrored in `glsl/above_water/shade.frag`.
    pub fn factor(self, x: f32, y: f32) -> f32 {
        use std::f32::consts::TAU;
        match self {
            BottomPattern::Uniform => 1.0,
            BottomPattern::Ripples => 0.85 + 0.15 * (TAU * x / 0.7 + 0.8 * (TAU * y / 3.1).sin()).sin(),
        }
    }
}

/// A Lambertian albedo by wavelength: piecewise linear through (nm, albedo) points, constant
/// beyond the ends.
#[derive(Clone, Debug, PartialEq)]
pub struct Albedo(pub Vec<(f32, f32)>);

impl Albedo {
    /// Albedo at `lambda_nm` (nm), dimensionless.
    pub fn at(&self, lambda_nm: f32) -> f32 {
        let p = &self.0;
        if lambda_nm <= p[0].0 {
            return p[0].1;
        }
        for w in p.windows(2) {
            if lambda_nm <= w[1].0 {
                let t = (lambda_nm - w[0].0) / (w[1].0 - w[0].0);
                return w[0].1 + t * (w[1].1 - w[0].1);
            }
        }
        p[p.len() - 1].1
    }
}
