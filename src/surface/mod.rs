//! The water surface: height fields (flat, sum of sine waves, Tessendorf FFT ocean,
//! simulated ripples) and their triangulation into the regular-grid mesh that the thesis renders.
//!
//! Conventions: z up, the mean water surface is the plane z = 0 and water lies
//! below it (z < 0). Lengths are metres, times seconds, angles radians. Waves
//! obey the deep-water dispersion relation ω² = g k with g = [`GRAVITY`]
//! (Tessendorf 2001, "Simulating Ocean Water", deep-water dispersion).
//!
//! * [`waves`]: individual sine waves ([`Wave`]).
//! * [`fft`]: the statistical FFT ocean ([`FftOcean`], [`FftFrame`]), its 2D
//!   FFT on `rustfft` and a seeded random number generator.
//! * [`ripples`]: the damped wave equation h_tt = c² ∇²h − γ h_t on a grid
//!   ([`RippleSim`]), excited by a body dropped into the water ([`DropParams`],
//!   [`RippleAnimation`]; the thesis's figure 12(a)), one [`RippleFrame`] per frame.
//! * [`mesh`]: [`SurfaceMesh`], the grid triangulation with exact ray casting.
//!
//! [`HeightField`] ties the models together behind one `height` /
//! `gradient` / `normal` interface. For [`HeightField::Fft`] the ocean keeps a
//! cache of the last frame it computed (see [`FftOcean::frame`]), so calling
//! `height(x, y, t)` for many points at the same `t` costs one FFT plus a
//! bilinear lookup per point.

pub mod fft;
pub mod mesh;
pub mod ripples;
pub mod waves;

pub use fft::{FftFrame, FftOcean, FftParams, SplitMix64};
pub use mesh::{SurfaceHit, SurfaceMesh};
pub use ripples::{DropParams, RippleAnimation, RippleFrame, RippleParams, RippleSim};
pub use waves::Wave;

use glam::{Vec2, Vec3};

/// Gravitational acceleration g (m/s²) of the deep-water dispersion relation
/// ω² = g k (Tessendorf 2001, deep-water dispersion).
pub const GRAVITY: f32 = 9.81;

/// Errors of the surface module.
#[derive(Debug, thiserror::Error)]
pub enum SurfaceError {
    /// A size that must be a non-zero power of two is not.
    #[error("{name} must be a non-zero power of two, got {value}")]
    NotPowerOfTwo {
        /// The parameter.
        name: &'static str,
        /// Its value.
        value: usize,
    },
    /// A parameter that must be finite (and possibly positive) is not.
    #[error("invalid parameter {name} = {value}: {reason}")]
    InvalidParameter {
        /// The parameter.
        name: &'static str,
        /// Its value.
        value: f64,
        /// What it must be.
        reason: &'static str,
    },
    /// Mesh dimensions are zero or too large for 32-bit indices.
    #[error("invalid mesh size {cells_x} x {cells_y} cells: {reason}")]
    InvalidMeshSize {
        /// Cells along x.
        cells_x: usize,
        /// Cells along y.
        cells_y: usize,
        /// What is wrong.
        reason: &'static str,
    },
    /// A grid buffer does not have the expected number of samples.
    #[error("grid has {got} samples, expected {expected}")]
    GridLength {
        /// Samples the grid's size needs.
        expected: usize,
        /// Samples given.
        got: usize,
    },
    /// The mesh extent is empty or not finite.
    #[error("invalid mesh extent min = {min:?}, max = {max:?}")]
    InvalidExtent {
        /// Corner of least x and y, metres.
        min: Vec2,
        /// Corner of greatest x and y, metres.
        max: Vec2,
    },
}

/// Check that `value` is finite (and, if `positive`, strictly positive).
pub(crate) fn check_param(name: &'static str, value: f32, positive: bool) -> Result<(), SurfaceError> {
    if !value.is_finite() {
        return Err(SurfaceError::InvalidParameter {
            name,
            value: value as f64,
            reason: "must be finite",
        });
    }
    if positive && value <= 0.0 {
        return Err(SurfaceError::InvalidParameter {
            name,
            value: value as f64,
            reason: "must be positive",
        });
    }
    Ok(())
}

/// The height of the water surface above the mean plane z = 0 as a function of
/// horizontal position (x, y) and time t.
#[derive(Clone, Debug, PartialEq)]
pub enum HeightField {
    /// Still water: h = 0 everywhere.
    Flat,
    /// A sum of sine waves, h = Σ A sin(k·x − ω t + φ) (see [`Wave`]).
    Waves(Vec<Wave>),
    /// Tessendorf's FFT ocean, periodic over its tile. Heights and slopes are
    /// bilinearly interpolated from the periodic grid of the frame at `t`
    /// (the last frame is cached inside the ocean; see [`FftOcean::frame`]).
    Fft(FftOcean),
    /// One frame of the ripple simulation ([`RippleAnimation::frame`]): bilinear heights
    /// and interpolated central-difference slopes on its grid, clamped to the edge
    /// values outside (slope 0). The frame is a snapshot, so `t` is ignored.
    Ripples(std::sync::Arc<RippleFrame>),
}

impl HeightField {
    /// Surface height h(x, y, t) in metres.
    pub fn height(&self, x: f32, y: f32, t: f32) -> f32 {
        match self {
            HeightField::Flat => 0.0,
            HeightField::Waves(waves) => waves.iter().map(|w| w.height(x, y, t)).sum(),
            HeightField::Fft(ocean) => ocean.frame(t).height(x, y),
            HeightField::Ripples(frame) => frame.height(x, y),
        }
    }

    /// Surface gradient (∂h/∂x, ∂h/∂y). Analytic for [`HeightField::Waves`];
    /// for [`HeightField::Fft`] the spectrally exact slopes i k h̃ of the grid,
    /// bilinearly interpolated (Tessendorf 2001, slope vector by FFT).
    pub fn gradient(&self, x: f32, y: f32, t: f32) -> Vec2 {
        match self {
            HeightField::Flat => Vec2::ZERO,
            HeightField::Waves(waves) => waves.iter().map(|w| w.gradient(x, y, t)).sum(),
            HeightField::Fft(ocean) => ocean.frame(t).gradient(x, y),
            HeightField::Ripples(frame) => frame.gradient(x, y),
        }
    }

    /// Unit surface normal with z > 0: normalize(−∂h/∂x, −∂h/∂y, 1).
    pub fn normal(&self, x: f32, y: f32, t: f32) -> Vec3 {
        normal_from_gradient(self.gradient(x, y, t))
    }

    /// Check that every parameter of the field is usable (finite amplitudes,
    /// positive wavelengths, ...). [`SurfaceMesh::build`] calls this.
    pub fn validate(&self) -> Result<(), SurfaceError> {
        match self {
            HeightField::Flat | HeightField::Fft(_) => Ok(()),
            HeightField::Waves(waves) => waves.iter().try_for_each(Wave::validate),
            HeightField::Ripples(frame) => frame.validate(),
        }
    }
}

/// The unit normal of a height field with gradient `g`: normalize(−g.x, −g.y, 1).
pub fn normal_from_gradient(g: Vec2) -> Vec3 {
    Vec3::new(-g.x, -g.y, 1.0).normalize()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flat_is_zero_with_up_normal() {
        let f = HeightField::Flat;
        for &(x, y, t) in &[(0.0, 0.0, 0.0), (3.5, -2.0, 7.0), (-100.0, 50.0, 1.5)] {
            assert_eq!(f.height(x, y, t), 0.0);
            assert_eq!(f.gradient(x, y, t), Vec2::ZERO);
            assert_eq!(f.normal(x, y, t), Vec3::Z);
        }
    }

    #[test]
    fn waves_field_sums_waves_and_normal_is_unit_up() {
        let w1 = Wave {
            amplitude: 0.3,
            wavelength: 4.0,
            direction: 0.2,
            phase: 0.1,
        };
        let w2 = Wave {
            amplitude: 0.1,
            wavelength: 1.5,
            direction: 2.0,
            phase: -1.0,
        };
        let f = HeightField::Waves(vec![w1.clone(), w2.clone()]);
        let (x, y, t) = (1.3, -0.7, 2.2);
        let h = w1.height(x, y, t) + w2.height(x, y, t);
        assert!((f.height(x, y, t) - h).abs() < 1e-6);
        let g = f.gradient(x, y, t);
        let n = f.normal(x, y, t);
        assert!((n.length() - 1.0).abs() < 1e-6);
        assert!(n.z > 0.0);
        // n is parallel to (−hx, −hy, 1).
        assert!((n.x / n.z + g.x).abs() < 1e-5 && (n.y / n.z + g.y).abs() < 1e-5);
    }

    #[test]
    fn validate_rejects_bad_waves() {
        let bad = HeightField::Waves(vec![Wave {
            amplitude: 1.0,
            wavelength: 0.0,
            direction: 0.0,
            phase: 0.0,
        }]);
        assert!(bad.validate().is_err());
        assert!(HeightField::Flat.validate().is_ok());
    }

    #[test]
    fn fft_field_matches_frame() {
        let ocean = FftOcean::new(FftParams {
            resolution: 16,
            ..FftParams::default()
        })
        .unwrap();
        let frame = ocean.at_time(1.25);
        let f = HeightField::Fft(ocean);
        for &(x, y) in &[(0.0, 0.0), (3.3, 7.1), (-5.0, 100.0)] {
            assert_eq!(f.height(x, y, 1.25), frame.height(x, y));
            assert_eq!(f.gradient(x, y, 1.25), frame.gradient(x, y));
        }
    }
}
