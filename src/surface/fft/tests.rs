//! Tests of the FFT ocean: determinism, realness, zero mean, periodicity,
//! agreement with the direct Fourier sum and wind anisotropy.

use super::*;

fn params(n: usize, seed: u64) -> FftParams {
    FftParams {
        tile_size: 40.0,
        resolution: n,
        wind_speed: 8.0,
        wind_direction: 0.0,
        amplitude: 1e-4,
        small_wave_cutoff: 0.05,
        seed,
    }
}

/// Direct evaluation of Σ_k h̃(k) e^{ik·x} (real part; f64 accumulation).
fn direct_sum(spec: &[Complex], ks: &[Vec2], x: f32, y: f32) -> (f64, f64) {
    let mut re = 0.0f64;
    let mut im = 0.0f64;
    for (h, k) in spec.iter().zip(ks) {
        let a = k.x as f64 * x as f64 + k.y as f64 * y as f64;
        let (s, c) = a.sin_cos();
        re += h.re as f64 * c - h.im as f64 * s;
        im += h.re as f64 * s + h.im as f64 * c;
    }
    (re, im)
}

#[test]
fn deterministic_for_seed() {
    let a = FftOcean::new(params(32, 7)).unwrap().at_time(1.5);
    let b = FftOcean::new(params(32, 7)).unwrap().at_time(1.5);
    let c = FftOcean::new(params(32, 8)).unwrap().at_time(1.5);
    assert_eq!(a.heights, b.heights);
    assert_eq!(a.slopes, b.slopes);
    assert_ne!(a.heights, c.heights);
}

#[test]
fn rejects_bad_parameters() {
    for n in [0usize, 1, 3, 12, 100, 8192] {
        assert!(FftOcean::new(params(n, 1)).is_err(), "resolution {n}");
    }
    let bad: Vec<FftParams> = vec![
        FftParams {
            tile_size: 0.0,
            ..params(16, 1)
        },
        FftParams {
            tile_size: f32::NAN,
            ..params(16, 1)
        },
        FftParams {
            wind_speed: 0.0,
            ..params(16, 1)
        },
        FftParams {
            wind_direction: f32::INFINITY,
            ..params(16, 1)
        },
        FftParams {
            amplitude: -1.0,
            ..params(16, 1)
        },
        FftParams {
            small_wave_cutoff: f32::NAN,
            ..params(16, 1)
        },
    ];
    for p in bad {
        assert!(FftOcean::new(p.clone()).is_err(), "{p:?}");
    }
    assert!(FftOcean::new(params(16, 1)).is_ok());
}

#[test]
fn spectrum_is_hermitian_and_inverse_fft_is_real() {
    let n = 32;
    let ocean = FftOcean::new(params(n, 3)).unwrap();
    let spec = ocean.spectrum(2.7);
    for j in 0..n {
        for i in 0..n {
            let a = spec[j * n + i];
            let b = spec[((n - j) % n) * n + (n - i) % n].conj();
            assert!((a - b).norm_sqr() <= 1e-12 * (1.0 + a.norm_sqr()));
        }
    }
    // Heights and both slope fields come out real.
    let fields: Vec<Vec<Complex>> = vec![
        spec.clone(),
        spec.iter()
            .zip(&ocean.k)
            .map(|(h, k)| Complex::I * h.scale(k.x))
            .collect(),
        spec.iter()
            .zip(&ocean.k)
            .map(|(h, k)| Complex::I * h.scale(k.y))
            .collect(),
    ];
    for mut f in fields {
        ocean.synthesis.process(&mut f).unwrap();
        let rms_re = (f.iter().map(|c| c.re * c.re).sum::<f32>() / f.len() as f32).sqrt();
        let max_im = f.iter().map(|c| c.im.abs()).fold(0.0, f32::max);
        assert!(rms_re > 0.0);
        assert!(max_im < 1e-4 * rms_re, "imag {max_im} vs rms {rms_re}");
    }
}

#[test]
fn zero_mean_height() {
    for seed in 0..4 {
        let f = FftOcean::new(params(64, seed)).unwrap().at_time(seed as f32);
        assert!(f.rms_height() > 0.0);
        assert!(f.mean_height().abs() < 1e-4 * f.rms_height(), "{}", f.mean_height());
    }
}

#[test]
fn grid_matches_direct_fourier_sum_and_slopes_are_derivatives() {
    let n = 16;
    let ocean = FftOcean::new(params(n, 11)).unwrap();
    let t = 0.9;
    let frame = ocean.at_time(t);
    let spec = ocean.spectrum(t);
    let dx = ocean.params.tile_size / n as f32;
    let scale = frame.rms_height() as f64;
    let slope_scale =
        (frame.slopes.iter().map(|s| s.length_squared()).sum::<f32>() / frame.slopes.len() as f32).sqrt() as f64;
    let e = 1e-3;
    for &(i, j) in &[(0usize, 0usize), (3, 5), (15, 1), (8, 8), (7, 12)] {
        let (x, y) = (i as f32 * dx, j as f32 * dx);
        let (re, im) = direct_sum(&spec, &ocean.k, x, y);
        assert!((frame.heights[j * n + i] as f64 - re).abs() < 1e-4 * scale);
        assert!(im.abs() < 1e-4 * scale);
        let fx = (direct_sum(&spec, &ocean.k, x + e, y).0 - direct_sum(&spec, &ocean.k, x - e, y).0) / (2.0 * e as f64);
        let fy = (direct_sum(&spec, &ocean.k, x, y + e).0 - direct_sum(&spec, &ocean.k, x, y - e).0) / (2.0 * e as f64);
        let s = frame.slopes[j * n + i];
        assert!((s.x as f64 - fx).abs() < 1e-2 * slope_scale, "{} vs {fx}", s.x);
        assert!((s.y as f64 - fy).abs() < 1e-2 * slope_scale, "{} vs {fy}", s.y);
        // Interpolation reproduces the grid at grid points.
        assert!((frame.height(x, y) - frame.heights[j * n + i]).abs() < 1e-5 * scale as f32);
    }
}

#[test]
fn periodic_over_the_tile() {
    let ocean = FftOcean::new(params(32, 5)).unwrap();
    let f = ocean.at_time(0.4);
    let l = f.tile_size;
    let tol = 1e-3 * f.rms_height().max(1e-6);
    for i in 0..40 {
        let x = 0.731 * i as f32 - 3.0;
        let y = 0.417 * i as f32 + 1.0;
        let h = f.height(x, y);
        for (ox, oy) in [(l, 0.0), (0.0, l), (-l, 2.0 * l), (3.0 * l, -l)] {
            assert!((f.height(x + ox, y + oy) - h).abs() < tol);
            assert!((f.gradient(x + ox, y + oy) - f.gradient(x, y)).length() < 1e-2);
        }
    }
}

#[test]
fn interpolation_is_continuous_across_the_tile_edge() {
    let f = FftOcean::new(params(32, 5)).unwrap().at_time(0.0);
    let l = f.tile_size;
    let a = f.height(l - 1e-4, 3.0);
    let b = f.height(1e-4, 3.0);
    assert!((a - b).abs() < 1e-3 * f.rms_height() + 1e-6);
}

#[test]
fn wind_suppresses_perpendicular_waves() {
    let slope_var = |dir: f32| {
        let mut p = params(64, 21);
        p.wind_direction = dir;
        let f = FftOcean::new(p).unwrap().at_time(0.0);
        let n = f.slopes.len() as f32;
        let vx = f.slopes.iter().map(|s| s.x * s.x).sum::<f32>() / n;
        let vy = f.slopes.iter().map(|s| s.y * s.y).sum::<f32>() / n;
        (vx, vy)
    };
    let (vx, vy) = slope_var(0.0);
    assert!(vx > 2.0 * vy, "wind along x: {vx} vs {vy}");
    let (vx, vy) = slope_var(std::f32::consts::FRAC_PI_2);
    assert!(vy > 2.0 * vx, "wind along y: {vy} vs {vx}");
    // The spectrum itself vanishes perpendicular to the wind and at k = 0.
    let p = params(64, 0);
    assert_eq!(p.phillips(Vec2::new(0.0, 0.5)), 0.0);
    assert_eq!(p.phillips(Vec2::ZERO), 0.0);
    assert!(p.phillips(Vec2::new(0.5, 0.0)) > 0.0);
    // The small-wave factor e^{−k² l²} damps short waves.
    let mut q = p.clone();
    q.small_wave_cutoff = 1.0;
    let k = Vec2::new(3.0, 0.0);
    assert!(q.phillips(k) < 1e-3 * p.phillips(k));
}

#[test]
fn modes_follow_dispersion_relation() {
    let n = 16;
    let ocean = FftOcean::new(params(n, 2)).unwrap();
    let idx = 2 * n + 3;
    let omega = ocean.omega[idx];
    assert!((omega * omega - GRAVITY * ocean.k[idx].length()).abs() < 1e-4);
    let period = TAU / omega;
    let a = ocean.spectrum(0.3)[idx];
    let b = ocean.spectrum(0.3 + period)[idx];
    let c = ocean.spectrum(0.3 + 0.5 * period)[idx];
    assert!((a - b).norm_sqr().sqrt() < 1e-3 * a.norm_sqr().sqrt());
    // Half a period flips the sign of both terms.
    assert!((a + c).norm_sqr().sqrt() < 1e-3 * a.norm_sqr().sqrt());
}

#[test]
fn frame_cache_reuses_same_time() {
    let ocean = FftOcean::new(params(16, 4)).unwrap();
    let a = ocean.frame(1.0);
    let b = ocean.frame(1.0);
    assert!(Arc::ptr_eq(&a, &b));
    let c = ocean.frame(2.0);
    assert!(!Arc::ptr_eq(&a, &c));
    assert_ne!(a.heights, c.heights);
    assert_eq!(c.heights, ocean.at_time(2.0).heights);
    let cloned = ocean.clone();
    assert!(Arc::ptr_eq(&cloned.frame(2.0), &c));
    assert!(format!("{ocean:?}").contains("FftOcean"));
}

#[test]
fn default_parameters_give_moderate_waves() {
    let f = FftOcean::new(FftParams::default()).unwrap().at_time(0.0);
    let rms = f.rms_height();
    assert!(rms > 0.05 && rms < 0.5, "rms height {rms}");
}
