//! A small radix-2 complex FFT (1D and 2D, power-of-two sizes).
//!
//! Iterative Cooley–Tukey with bit-reversal permutation. The forward transform
//! is X\[m\] = Σₙ x\[n\] e^{−2πi m n / N}; the inverse is the same sum with e^{+2πi m n / N}
//! and is *not* normalised (no 1/N): this is exactly the synthesis sum
//! h(x) = Σ_k h̃(k) e^{i k·x} of Tessendorf 2001 ("Simulating Ocean Water", FFT
//! evaluation of the height field). Twiddle factors are computed in f64.

use super::super::SurfaceError;
use std::ops::{Add, AddAssign, Mul, Neg, Sub};

/// A complex number in f32.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Complex {
    pub(crate) re: f32,
    pub(crate) im: f32,
}

impl Complex {
    pub(crate) const ZERO: Complex = Complex { re: 0.0, im: 0.0 };
    pub(crate) const I: Complex = Complex { re: 0.0, im: 1.0 };

    pub(crate) const fn new(re: f32, im: f32) -> Self {
        Complex { re, im }
    }

    /// e^{iθ} = cos θ + i sin θ.
    pub(crate) fn from_angle(theta: f32) -> Self {
        let (s, c) = theta.sin_cos();
        Complex::new(c, s)
    }

    pub(crate) fn conj(self) -> Self {
        Complex::new(self.re, -self.im)
    }

    /// |z|² (for the tests' tolerances).
    #[cfg(test)]
    pub(crate) fn norm_sqr(self) -> f32 {
        self.re * self.re + self.im * self.im
    }

    pub(crate) fn scale(self, s: f32) -> Self {
        Complex::new(self.re * s, self.im * s)
    }
}

impl Add for Complex {
    type Output = Complex;
    fn add(self, o: Complex) -> Complex {
        Complex::new(self.re + o.re, self.im + o.im)
    }
}

impl AddAssign for Complex {
    fn add_assign(&mut self, o: Complex) {
        *self = *self + o;
    }
}

impl Sub for Complex {
    type Output = Complex;
    fn sub(self, o: Complex) -> Complex {
        Complex::new(self.re - o.re, self.im - o.im)
    }
}

impl Mul for Complex {
    type Output = Complex;
    fn mul(self, o: Complex) -> Complex {
        Complex::new(self.re * o.re - self.im * o.im, self.re * o.im + self.im * o.re)
    }
}

impl Neg for Complex {
    type Output = Complex;
    fn neg(self) -> Complex {
        Complex::new(-self.re, -self.im)
    }
}

fn check_len(n: usize) -> Result<(), SurfaceError> {
    if n == 0 || !n.is_power_of_two() {
        return Err(SurfaceError::NotPowerOfTwo {
            name: "fft length",
            value: n,
        });
    }
    Ok(())
}

/// In-place 1D FFT of a power-of-two length slice. `inverse` selects the
/// e^{+2πi m n/N} kernel (unnormalised).
pub(crate) fn fft_1d(data: &mut [Complex], inverse: bool) -> Result<(), SurfaceError> {
    let n = data.len();
    check_len(n)?;
    let bits = n.trailing_zeros();
    if bits == 0 {
        return Ok(());
    }
    // Bit-reversal permutation.
    for i in 0..n {
        let j = i.reverse_bits() >> (usize::BITS - bits);
        if j > i {
            data.swap(i, j);
        }
    }
    let sign = if inverse { 1.0 } else { -1.0 };
    let mut len = 2;
    while len <= n {
        let half = len / 2;
        let step = sign * std::f64::consts::TAU / len as f64;
        for start in (0..n).step_by(len) {
            for k in 0..half {
                let a = step * k as f64;
                let w = Complex::new(a.cos() as f32, a.sin() as f32);
                let u = data[start + k];
                let v = data[start + k + half] * w;
                data[start + k] = u + v;
                data[start + k + half] = u - v;
            }
        }
        len *= 2;
    }
    Ok(())
}

/// In-place 2D FFT of an `n × n` row-major grid (index `j * n + i`, i along x).
pub(crate) fn fft_2d(data: &mut [Complex], n: usize, inverse: bool) -> Result<(), SurfaceError> {
    check_len(n)?;
    if data.len() != n * n {
        return Err(SurfaceError::GridLength {
            expected: n * n,
            got: data.len(),
        });
    }
    for row in data.chunks_exact_mut(n) {
        fft_1d(row, inverse)?;
    }
    let mut column = vec![Complex::ZERO; n];
    for i in 0..n {
        for j in 0..n {
            column[j] = data[j * n + i];
        }
        fft_1d(&mut column, inverse)?;
        for j in 0..n {
            data[j * n + i] = column[j];
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::super::SplitMix64;
    use super::*;

    fn naive_dft(x: &[Complex], inverse: bool) -> Vec<Complex> {
        let n = x.len();
        let sign = if inverse { 1.0 } else { -1.0 };
        (0..n)
            .map(|m| {
                let mut acc = (0.0f64, 0.0f64);
                for (k, v) in x.iter().enumerate() {
                    let a = sign * std::f64::consts::TAU * ((m * k) % n) as f64 / n as f64;
                    let (s, c) = a.sin_cos();
                    acc.0 += v.re as f64 * c - v.im as f64 * s;
                    acc.1 += v.re as f64 * s + v.im as f64 * c;
                }
                Complex::new(acc.0 as f32, acc.1 as f32)
            })
            .collect()
    }

    fn random_signal(n: usize, seed: u64) -> Vec<Complex> {
        let mut rng = SplitMix64::new(seed);
        (0..n).map(|_| Complex::new(rng.gaussian(), rng.gaussian())).collect()
    }

    #[test]
    fn fft_1d_matches_naive_dft() {
        for &n in &[1usize, 2, 4, 8, 16, 64, 256] {
            for &inverse in &[false, true] {
                let x = random_signal(n, n as u64 + inverse as u64);
                let want = naive_dft(&x, inverse);
                let mut got = x.clone();
                fft_1d(&mut got, inverse).unwrap();
                let tol = 1e-4 * (n as f32).sqrt() * 4.0;
                for (a, b) in got.iter().zip(&want) {
                    assert!((*a - *b).norm_sqr().sqrt() < tol, "n={n}: {a:?} vs {b:?}");
                }
            }
        }
    }

    #[test]
    fn fft_2d_matches_naive_separable_dft() {
        let n = 8;
        let x = random_signal(n * n, 7);
        let mut got = x.clone();
        fft_2d(&mut got, n, true).unwrap();
        // Direct 2D sum.
        for my in 0..n {
            for mx in 0..n {
                let mut acc = (0.0f64, 0.0f64);
                for j in 0..n {
                    for i in 0..n {
                        let a = std::f64::consts::TAU * ((mx * i + my * j) % n) as f64 / n as f64;
                        let v = x[j * n + i];
                        let (s, c) = a.sin_cos();
                        acc.0 += v.re as f64 * c - v.im as f64 * s;
                        acc.1 += v.re as f64 * s + v.im as f64 * c;
                    }
                }
                let g = got[my * n + mx];
                assert!((g.re as f64 - acc.0).abs() < 1e-3);
                assert!((g.im as f64 - acc.1).abs() < 1e-3);
            }
        }
    }

    #[test]
    fn forward_then_inverse_is_n_times_identity() {
        let n = 16;
        let x = random_signal(n * n, 99);
        let mut y = x.clone();
        fft_2d(&mut y, n, false).unwrap();
        fft_2d(&mut y, n, true).unwrap();
        let s = 1.0 / (n * n) as f32;
        for (a, b) in y.iter().zip(&x) {
            assert!((a.scale(s) - *b).norm_sqr().sqrt() < 1e-5);
        }
    }

    #[test]
    fn rejects_non_power_of_two() {
        let mut x = vec![Complex::ZERO; 6];
        assert!(fft_1d(&mut x, false).is_err());
        assert!(fft_1d(&mut [], false).is_err());
        let mut g = vec![Complex::ZERO; 9];
        assert!(fft_2d(&mut g, 3, false).is_err());
        let mut g = vec![Complex::ZERO; 15];
        assert!(fft_2d(&mut g, 4, false).is_err());
    }
}
