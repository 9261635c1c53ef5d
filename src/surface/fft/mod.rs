//! Tessendorf's statistical FFT ocean (Tessendorf 2001, "Simulating Ocean Water").
//!
//! The tile of side `L` (= [`FftParams::tile_size`]) is sampled on an `N × N`
//! periodic grid, x_{ij} = (i, j) L / N. Wave vectors are k = 2π (m, n) / L with
//! m, n ∈ [−N/2, N/2), stored at grid index (m mod N, n mod N), row-major
//! `j * N + i` with i along x.
//!
//! * Phillips spectrum P(k) = A e^{−1/(k L_w)²} / k⁴ · |k̂·ŵ|² · e^{−k² l²},
//!   L_w = V²/g (Tessendorf 2001, Phillips spectrum and its small-wave
//!   suppression factor e^{−k² l²}).
//! * h̃₀(k) = (ξ_r + i ξ_i) sqrt(P(k)) / √2 with ξ standard Gaussians from the
//!   seeded [`SplitMix64`], drawn two per grid point in row-major order
//!   (Tessendorf 2001, Fourier amplitudes of a realisation).
//! * h̃(k, t) = h̃₀(k) e^{iω t} + conj(h̃₀(−k)) e^{−iω t}, ω = sqrt(g k)
//!   (Tessendorf 2001, time evolution with the deep-water dispersion relation).
//!   Under this convention the h̃₀(k) component travels toward −k; since P is
//!   even in k the statistics are the same either way.
//! * h(x, t) = Σ_k h̃(k, t) e^{ik·x} and ∇h(x, t) = Σ_k i k h̃(k, t) e^{ik·x}
//!   (Tessendorf 2001, height field and slope vector by FFT), evaluated with the
//!   unnormalised inverse FFT of `transform`. As in Tessendorf's notes the
//!   sum carries no 1/N² or Δk factor: the constant `A` absorbs the grid
//!   normalisation, so the same `A` gives taller waves on a larger tile.
//!
//! The k = 0 (mean) and the Nyquist row and column (m or n = −N/2, whose −k is
//! not on the grid) are set to zero, which makes h̃(k, t) exactly Hermitian: the
//! inverse FFT is real (zero mean height) up to rounding.
//!
//! Frame caching: [`FftOcean::at_time`] always computes a fresh [`FftFrame`];
//! [`FftOcean::frame`] returns the last frame if it was for the same `t` (bit
//! for bit) and otherwise computes and caches a new one behind a `Mutex`, so
//! [`super::HeightField`] lookups at one time are cheap. Threads asking for
//! different times take turns and recompute; give them their own `FftFrame`s.

mod rng;
mod transform;

pub use rng::SplitMix64;
use transform::{Complex, Fft2d};

use super::{check_param, SurfaceError, GRAVITY};
use glam::Vec2;
use std::f32::consts::TAU;
use std::sync::{Arc, Mutex};

/// Largest accepted [`FftParams::resolution`].
pub const MAX_RESOLUTION: usize = 4096;

/// Parameters of an [`FftOcean`].
#[derive(Clone, Debug, PartialEq)]
pub struct FftParams {
    /// Side of the square periodic tile in metres.
    pub tile_size: f32,
    /// Grid points per side, a power of two in [2, [`MAX_RESOLUTION`]].
    pub resolution: usize,
    /// Wind speed V in m/s (> 0); the largest waves have L_w = V²/g.
    pub wind_speed: f32,
    /// Wind direction in radians from +x toward +y.
    pub wind_direction: f32,
    /// Phillips constant A (≥ 0).
    pub amplitude: f32,
    /// Small-wave cutoff l in metres (≥ 0), Tessendorf's factor e^{−k² l²}.
    pub small_wave_cutoff: f32,
    /// Seed of the Gaussian random numbers.
    pub seed: u64,
}

impl Default for FftParams {
    /// A 64 m tile on a 64² grid in a 10 m/s wind along +x; A gives an rms
    /// height of roughly 0.15 m.
    fn default() -> Self {
        FftParams {
            tile_size: 64.0,
            resolution: 64,
            wind_speed: 10.0,
            wind_direction: 0.0,
            amplitude: 7e-7,
            small_wave_cutoff: 0.1,
            seed: 1,
        }
    }
}

impl FftParams {
    /// Reject sizes that are not powers of two and non-finite or
    /// out-of-range values.
    pub fn validate(&self) -> Result<(), SurfaceError> {
        let n = self.resolution;
        if n < 2 || !n.is_power_of_two() || n > MAX_RESOLUTION {
            return Err(SurfaceError::NotPowerOfTwo {
                name: "resolution (2..=4096)",
                value: n,
            });
        }
        check_param("tile_size", self.tile_size, true)?;
        check_param("wind_speed", self.wind_speed, true)?;
        check_param("wind_direction", self.wind_direction, false)?;
        check_param("amplitude", self.amplitude, false)?;
        check_param("small_wave_cutoff", self.small_wave_cutoff, false)?;
        if self.amplitude < 0.0 || self.small_wave_cutoff < 0.0 {
            return Err(SurfaceError::InvalidParameter {
                name: "amplitude / small_wave_cutoff",
                value: self.amplitude.min(self.small_wave_cutoff) as f64,
                reason: "must not be negative",
            });
        }
        Ok(())
    }

    /// Phillips spectrum P(k) = A e^{−1/(k L_w)²}/k⁴ |k̂·ŵ|² e^{−k² l²},
    /// L_w = V²/g (Tessendorf 2001, Phillips spectrum); P(0) = 0.
    pub fn phillips(&self, k: Vec2) -> f32 {
        let k2 = k.length_squared();
        if k2 <= 0.0 {
            return 0.0;
        }
        let lw = self.wind_speed * self.wind_speed / GRAVITY;
        let wind = Vec2::new(self.wind_direction.cos(), self.wind_direction.sin());
        let cos_kw = k.dot(wind);
        let cos2 = cos_kw * cos_kw / k2; // |k̂·ŵ|²
        let l = self.small_wave_cutoff;
        self.amplitude * (-1.0 / (k2 * lw * lw)).exp() / (k2 * k2) * cos2 * (-k2 * l * l).exp()
    }
}

/// The wave vector stored at grid index `i` (0..n) of a tile of side `tile`.
fn wave_number(i: usize, n: usize, tile: f32) -> f32 {
    let m = if i < n / 2 { i as f32 } else { i as f32 - n as f32 };
    TAU * m / tile
}

/// A realisation of Tessendorf's ocean: h̃₀ and ω on the grid, plus the cache
/// of the last frame (see the module documentation).
pub struct FftOcean {
    params: FftParams,
    h0: Vec<Complex>,
    h0_neg_conj: Vec<Complex>,
    k: Vec<Vec2>,
    omega: Vec<f32>,
    /// The inverse 2D FFT of the grid, planned once.
    synthesis: Fft2d,
    cache: Mutex<Option<Arc<FftFrame>>>,
}

/// Two oceans are equal when their parameters are: the realisation (h̃₀, k, ω) is a function of
/// them, the seed included; the cache of the last frame is not compared.
impl PartialEq for FftOcean {
    fn eq(&self, other: &Self) -> bool {
        self.params == other.params
    }
}

impl Clone for FftOcean {
    fn clone(&self) -> Self {
        FftOcean {
            params: self.params.clone(),
            h0: self.h0.clone(),
            h0_neg_conj: self.h0_neg_conj.clone(),
            k: self.k.clone(),
            omega: self.omega.clone(),
            synthesis: self.synthesis.clone(),
            cache: Mutex::new(self.cached()),
        }
    }
}

impl std::fmt::Debug for FftOcean {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("FftOcean")
            .field("params", &self.params)
            .field("cached_time", &self.cached().map(|c| c.time))
            .finish_non_exhaustive()
    }
}

impl FftOcean {
    /// Draw the initial amplitudes h̃₀(k) for `params` (deterministic per seed).
    pub fn new(params: FftParams) -> Result<FftOcean, SurfaceError> {
        params.validate()?;
        let n = params.resolution;
        let mut rng = SplitMix64::new(params.seed);
        let mut h0 = vec![Complex::ZERO; n * n];
        let mut k = vec![Vec2::ZERO; n * n];
        let mut omega = vec![0.0; n * n];
        for j in 0..n {
            for i in 0..n {
                let idx = j * n + i;
                let kv = Vec2::new(wave_number(i, n, params.tile_size), wave_number(j, n, params.tile_size));
                k[idx] = kv;
                omega[idx] = (GRAVITY * kv.length()).sqrt(); // ω = sqrt(g k)
                let (xr, xi) = (rng.gaussian(), rng.gaussian());
                if i == n / 2 || j == n / 2 {
                    continue; // Nyquist: −k is not on the grid.
                }
                // h̃₀(k) = (ξ_r + i ξ_i) sqrt(P(k)) / √2 (Tessendorf 2001).
                let amp = (params.phillips(kv) * 0.5).sqrt();
                h0[idx] = Complex::new(xr * amp, xi * amp);
            }
        }
        let h0_neg_conj = (0..n * n)
            .map(|idx| {
                let (i, j) = (idx % n, idx / n);
                h0[((n - j) % n) * n + (n - i) % n].conj()
            })
            .collect();
        Ok(FftOcean {
            params,
            h0,
            h0_neg_conj,
            k,
            omega,
            synthesis: Fft2d::new(n, true)?,
            cache: Mutex::new(None),
        })
    }

    /// The parameters it was drawn from.
    pub fn params(&self) -> &FftParams {
        &self.params
    }

    /// h̃(k, t) = h̃₀(k) e^{iωt} + conj(h̃₀(−k)) e^{−iωt} on the grid
    /// (Tessendorf 2001, time-dependent amplitudes).
    pub(crate) fn spectrum(&self, t: f32) -> Vec<Complex> {
        (0..self.h0.len())
            .map(|idx| {
                let e = Complex::cis(self.omega[idx] * t);
                self.h0[idx] * e + self.h0_neg_conj[idx] * e.conj()
            })
            .collect()
    }

    /// Heights and slopes at time `t`, freshly computed (two inverse FFTs:
    /// h + i ∂h/∂x packed into one, ∂h/∂y in the other).
    pub fn at_time(&self, t: f32) -> FftFrame {
        let n = self.params.resolution;
        let spec = self.spectrum(t);
        // Slope spectra i k h̃ (Tessendorf 2001, slope vector ε = Σ i k h̃ e^{ik·x}).
        let mut a: Vec<Complex> = Vec::with_capacity(n * n);
        let mut b: Vec<Complex> = Vec::with_capacity(n * n);
        for (h, k) in spec.iter().zip(&self.k) {
            let sx = Complex::I * h.scale(k.x);
            let sy = Complex::I * h.scale(k.y);
            a.push(*h + Complex::I * sx); // both h and ∂h/∂x are real fields
            b.push(sy);
        }
        // Both grids are n × n, the size `synthesis` was planned for in new().
        self.synthesis.process(&mut a).expect("an n × n grid");
        self.synthesis.process(&mut b).expect("an n × n grid");
        FftFrame {
            time: t,
            tile_size: self.params.tile_size,
            resolution: n,
            heights: a.iter().map(|c| c.re).collect(),
            slopes: a.iter().zip(&b).map(|(a, b)| Vec2::new(a.im, b.re)).collect(),
        }
    }

    /// The frame at `t`, from the cache when the last frame was for the same
    /// `t` (compared bit for bit), else computed and cached.
    pub fn frame(&self, t: f32) -> Arc<FftFrame> {
        let mut guard = self.cache.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(f) = guard.as_ref() {
            if f.time.to_bits() == t.to_bits() {
                return Arc::clone(f);
            }
        }
        let f = Arc::new(self.at_time(t));
        *guard = Some(Arc::clone(&f));
        f
    }

    fn cached(&self) -> Option<Arc<FftFrame>> {
        self.cache.lock().unwrap_or_else(|e| e.into_inner()).clone()
    }
}

/// Heights and slopes of the ocean tile at one time, on the periodic grid.
#[derive(Clone)]
pub struct FftFrame {
    /// The time of this frame in seconds.
    pub time: f32,
    /// Side of the periodic tile in metres.
    pub tile_size: f32,
    /// Grid points per side.
    pub resolution: usize,
    /// Heights at grid point (i, j), index `j * resolution + i`, position
    /// (i, j) · tile_size / resolution.
    pub heights: Vec<f32>,
    /// Slopes (∂h/∂x, ∂h/∂y) at the grid points, spectrally exact.
    pub slopes: Vec<Vec2>,
}

impl std::fmt::Debug for FftFrame {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("FftFrame")
            .field("time", &self.time)
            .field("tile_size", &self.tile_size)
            .field("resolution", &self.resolution)
            .finish_non_exhaustive()
    }
}

impl FftFrame {
    /// Grid cell containing (x, y) with periodic wrap: corner indices and
    /// bilinear weights.
    fn cell(&self, x: f32, y: f32) -> ([usize; 4], f32, f32) {
        let n = self.resolution;
        let scale = n as f32 / self.tile_size;
        let wrap = |v: f32| -> (usize, f32) {
            let u = (v * scale).rem_euclid(n as f32);
            let i = (u.floor() as usize).min(n - 1);
            (i, (u - i as f32).clamp(0.0, 1.0))
        };
        let (i0, fx) = wrap(x);
        let (j0, fy) = wrap(y);
        let (i1, j1) = ((i0 + 1) % n, (j0 + 1) % n);
        ([j0 * n + i0, j0 * n + i1, j1 * n + i0, j1 * n + i1], fx, fy)
    }

    /// Height at any (x, y): bilinear interpolation of the periodic grid.
    pub fn height(&self, x: f32, y: f32) -> f32 {
        let (c, fx, fy) = self.cell(x, y);
        let h = |i: usize| self.heights[i];
        let bottom = h(c[0]) + (h(c[1]) - h(c[0])) * fx;
        let top = h(c[2]) + (h(c[3]) - h(c[2])) * fx;
        bottom + (top - bottom) * fy
    }

    /// Gradient at any (x, y): bilinear interpolation of the spectral slopes
    /// (not the derivative of the bilinear height; they agree at grid points
    /// and as the grid is refined).
    pub fn gradient(&self, x: f32, y: f32) -> Vec2 {
        let (c, fx, fy) = self.cell(x, y);
        let s = |i: usize| self.slopes[i];
        let bottom = s(c[0]).lerp(s(c[1]), fx);
        let top = s(c[2]).lerp(s(c[3]), fx);
        bottom.lerp(top, fy)
    }

    /// Mean of the grid heights (0 up to rounding, the k = 0 term is zero).
    pub fn mean_height(&self) -> f32 {
        self.heights.iter().map(|&h| h as f64).sum::<f64>() as f32 / self.heights.len() as f32
    }

    /// Root-mean-square grid height.
    pub fn rms_height(&self) -> f32 {
        let s: f64 = self.heights.iter().map(|&h| (h as f64).powi(2)).sum();
        (s / self.heights.len() as f64).sqrt() as f32
    }
}

#[cfg(test)]
mod tests;
