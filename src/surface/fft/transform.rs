//! The 2D complex FFT of the ocean tile, on `rustfft`.
//!
//! The forward transform is X\[m\] = Σₙ x\[n\] e^{−2πi m n / N}; the inverse is the same sum
//! with e^{+2πi m n / N} and is *not* normalised (no 1/N): this is exactly the synthesis sum
//! h(x) = Σ_k h̃(k) e^{i k·x} of Tessendorf 2001 ("Simulating Ocean Water", FFT evaluation of
//! the height field). A 2D transform is the 1D one over every row, then over every column
//! (the grid transposed, transformed row by row, and transposed back). Sizes are powers of two,
//! as `[surface.fft] resolution` is.

use super::super::SurfaceError;
use rustfft::{Fft, FftDirection, FftPlanner};
use std::sync::Arc;

/// A complex number in f32.
pub(crate) type Complex = rustfft::num_complex::Complex32;

fn check_len(n: usize) -> Result<(), SurfaceError> {
    if n == 0 || !n.is_power_of_two() {
        return Err(SurfaceError::NotPowerOfTwo {
            name: "fft length",
            value: n,
        });
    }
    Ok(())
}

/// A planned 2D FFT of `n × n` row-major grids (index `j * n + i`, i along x), one direction.
#[derive(Clone)]
pub(crate) struct Fft2d {
    n: usize,
    fft: Arc<dyn Fft<f32>>,
}

impl Fft2d {
    /// The transform of `n × n` grids; `inverse` selects the e^{+2πi m n/N} kernel
    /// (unnormalised). `n` must be a power of two.
    pub(crate) fn new(n: usize, inverse: bool) -> Result<Fft2d, SurfaceError> {
        check_len(n)?;
        let direction = if inverse {
            FftDirection::Inverse
        } else {
            FftDirection::Forward
        };
        let fft = FftPlanner::new().plan_fft(n, direction);
        Ok(Fft2d { n, fft })
    }

    /// Transforms `data` (`n × n` values) in place.
    pub(crate) fn process(&self, data: &mut [Complex]) -> Result<(), SurfaceError> {
        let n = self.n;
        if data.len() != n * n {
            return Err(SurfaceError::GridLength {
                expected: n * n,
                got: data.len(),
            });
        }
        let mut scratch = vec![Complex::ZERO; self.fft.get_inplace_scratch_len()];
        let mut columns = vec![Complex::ZERO; n * n];
        self.fft.process_with_scratch(data, &mut scratch);
        transpose::transpose(data, &mut columns, n, n);
        self.fft.process_with_scratch(&mut columns, &mut scratch);
        transpose::transpose(&columns, data, n, n);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::super::SplitMix64;
    use super::*;

    /// Σ_{i,j} x(i, j) e^{±2πi (mx i + my j)/n}, in f64.
    fn naive_dft_2d(x: &[Complex], n: usize, inverse: bool) -> Vec<(f64, f64)> {
        let sign = if inverse { 1.0 } else { -1.0 };
        let mut out = Vec::with_capacity(n * n);
        for my in 0..n {
            for mx in 0..n {
                let mut acc = (0.0f64, 0.0f64);
                for j in 0..n {
                    for i in 0..n {
                        let a = sign * std::f64::consts::TAU * ((mx * i + my * j) % n) as f64 / n as f64;
                        let v = x[j * n + i];
                        let (s, c) = a.sin_cos();
                        acc.0 += v.re as f64 * c - v.im as f64 * s;
                        acc.1 += v.re as f64 * s + v.im as f64 * c;
                    }
                }
                out.push(acc);
            }
        }
        out
    }

    fn random_signal(n: usize, seed: u64) -> Vec<Complex> {
        let mut rng = SplitMix64::new(seed);
        (0..n).map(|_| Complex::new(rng.gaussian(), rng.gaussian())).collect()
    }

    #[test]
    fn fft_2d_matches_naive_separable_dft() {
        let n = 8;
        let x = random_signal(n * n, 7);
        let mut got = x.clone();
        Fft2d::new(n, true).unwrap().process(&mut got).unwrap();
        for (g, want) in got.iter().zip(naive_dft_2d(&x, n, true)) {
            assert!((g.re as f64 - want.0).abs() < 1e-3);
            assert!((g.im as f64 - want.1).abs() < 1e-3);
        }
    }

    #[test]
    fn both_directions_match_the_naive_dft_at_every_size_up_to_32() {
        for &n in &[1usize, 2, 4, 8, 16, 32] {
            for &inverse in &[false, true] {
                let x = random_signal(n * n, n as u64 + inverse as u64);
                let mut got = x.clone();
                Fft2d::new(n, inverse).unwrap().process(&mut got).unwrap();
                // Each output sums n² unit Gaussians: rms n, f32 rounding ~ n · 2⁻²⁴ · log₂ n².
                let tol = 1e-4 * n as f64;
                for (g, want) in got.iter().zip(naive_dft_2d(&x, n, inverse)) {
                    let err = (g.re as f64 - want.0).hypot(g.im as f64 - want.1);
                    assert!(err < tol, "n={n} inverse={inverse}: {g:?} vs {want:?}");
                }
            }
        }
    }

    #[test]
    fn forward_then_inverse_is_n_times_identity() {
        let n = 16;
        let x = random_signal(n * n, 99);
        let mut y = x.clone();
        Fft2d::new(n, false).unwrap().process(&mut y).unwrap();
        Fft2d::new(n, true).unwrap().process(&mut y).unwrap();
        let s = 1.0 / (n * n) as f32;
        for (a, b) in y.iter().zip(&x) {
            assert!((a.scale(s) - *b).norm_sqr().sqrt() < 1e-5);
        }
    }

    #[test]
    fn rejects_non_power_of_two_and_wrong_lengths() {
        for n in [0, 3, 6, 100] {
            assert!(matches!(
                Fft2d::new(n, false),
                Err(SurfaceError::NotPowerOfTwo { value, .. }) if value == n
            ));
        }
        let fft = Fft2d::new(4, false).unwrap();
        let mut g = vec![Complex::ZERO; 15];
        assert!(matches!(
            fft.process(&mut g),
            Err(SurfaceError::GridLength { expected: 16, got: 15 })
        ));
    }
}
