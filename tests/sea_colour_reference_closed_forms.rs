//! The §3 CPU reference, tier: closed forms. Single scattering, isotropic second order and the
//! floor through absorbing water against closed forms, and its Monte Carlo against its
//! deterministic orders.
mod common;

use std::f64::consts::PI;

use glam::Vec3;
use waterlight::optics::interface::{fresnel_reflectance, refract};
use waterlight::optics::phase::PhaseFunction;
use waterlight::optics::sky::sun_irradiance;
use waterlight::reference::sea_colour::{mc, render, shade_ray, ReferenceOptions, Setup};
use waterlight::scene::Scene;

const N: f32 = 1.34;

/// `tests/scenes/sea_colour_reference_flat.toml` (a flat sea seen by a perspective camera, rays
/// at 0°–25° from the nadir over the image) with `water` (its lines but the index: [`N`]),
/// `sky` and `bottom`, the sun `sun_zenith` degrees from the zenith, at `size`.
fn scene(water: &str, sun_zenith: f32, sky: &str, bottom: &str, size: (usize, usize)) -> Scene {
    let tables = format!("[water]\n{water}\nindex = {N}\n[sky]\n{sky}\n[bottom]\n{bottom}\n");
    let mut s = common::scene_with("sea_colour_reference_flat", &tables);
    s.sun.zenith = sun_zenith.to_radians();
    s.set_size(size.0, size.1).unwrap();
    s
}

const DEEP: &str = "kind = \"infinite\"";
const NO_SKY: &str = "model = \"none\"";

/// Per pixel: (T_v / n², μ_v, cos of the scattering angle sun → eye, μ_s, E_s per band).
struct Geometry {
    to_air: f64,
    mu_v: f64,
    cos_scatter: f32,
    mu_s: f64,
}

fn geometry(s: &Scene, x: usize, y: usize) -> Geometry {
    let (_, d) = s.camera.ray(x as f32, y as f32, s.image.width, s.image.height);
    let t = refract(d, Vec3::Z, 1.0 / N).unwrap();
    let (th, ph) = (s.sun.zenith, s.sun.azimuth);
    let to_sun = Vec3::new(th.sin() * ph.cos(), th.sin() * ph.sin(), th.cos());
    let w_s = refract(-to_sun, Vec3::Z, 1.0 / N).unwrap();
    Geometry {
        to_air: f64::from(1.0 - fresnel_reflectance(-d.z, 1.0, N)) / f64::from(N * N),
        mu_v: f64::from(-t.z),
        cos_scatter: w_s.dot(-t),
        mu_s: f64::from(-w_s.z),
    }
}

/// E_s just below the surface: E cos θ T(θ) / μ_s.
fn e_sun(s: &Scene, lambda: f32, mu_s: f64) -> f64 {
    let th = s.sun.zenith;
    f64::from(sun_irradiance(1.5, lambda) * th.cos() * (1.0 - fresnel_reflectance(th.cos(), 1.0, N))) / mu_s
}

fn cheap() -> ReferenceOptions {
    ReferenceOptions {
        second_order_samples: 32,
        ..Default::default()
    }
}

/// Deep water, sun only: L = T_v/n² · β(ω_s·(−t)) E_s / (c (1 + μ_v/μ_s)).
#[test]
fn single_scattering_matches_closed_form() {
    let phases = [
        ("isotropic", PhaseFunction::Isotropic),
        ("hg\"\ng = 0.8", PhaseFunction::HenyeyGreenstein { g: 0.8 }),
    ];
    for (name, phase) in phases {
        for zenith in [0.0f32, 30.0, 60.0] {
            let water = format!("type = \"custom\"\na = 0.1\nb = 0.2\nphase = \"{name}");
            let water = if name == "isotropic" {
                format!("{water}\"")
            } else {
                water
            };
            let s = scene(&water, zenith, NO_SKY, DEEP, (5, 4));
            let r = render(&s, &cheap()).unwrap();
            for (x, y) in [(0, 0), (2, 1), (4, 3), (1, 3)] {
                let g = geometry(&s, x, y);
                let beta = 0.2 * f64::from(phase.eval(g.cos_scatter));
                for (b, &l) in s.bands.centres.iter().enumerate() {
                    let expect = g.to_air * beta * e_sun(&s, l, g.mu_s) / (0.3 * (1.0 + g.mu_v / g.mu_s));
                    let got = f64::from(r.single[(y * 5 + x) * 3 + b]);
                    assert!(
                        (got - expect).abs() < 1e-3 * expect,
                        "{name} zenith {zenith} pixel ({x}, {y}) band {b}: {got} vs {expect}"
                    );
                    assert_eq!(r.floor[(y * 5 + x) * 3 + b], 0.0);
                }
            }
        }
    }
}

/// Isotropic, deep, sun only: L1 depends on w = ω.z only, and along the view ray (z = μ_v s)
/// L2 = T_v/n² β0² E_s 2π ∫_{−1}^{1} g(w) dw with, a = c (1 + μ_v/μ_s), κ = c (1 + w/μ_s):
/// g = 1/(κ a) for w ≥ 0 (light from below, an infinite path), and
/// g = (1/a − 1/(a + κ μ_v/|w|))/κ for w < 0 (the path back to the surface is z/|w|).
#[test]
fn isotropic_second_order_matches_1d_integral() {
    let (a_abs, b, c) = (0.1f64, 0.3f64, 0.4f64);
    let water = format!("type = \"custom\"\na = {a_abs}\nb = {b}\nphase = \"isotropic\"");
    for zenith in [10.0f32, 50.0] {
        let s = scene(&water, zenith, NO_SKY, DEEP, (3, 2));
        let r = render(&s, &ReferenceOptions::default()).unwrap();
        for (x, y) in [(0, 0), (2, 1)] {
            let geo = geometry(&s, x, y);
            let (mu, mv) = (geo.mu_s, geo.mu_v);
            let a = c * (1.0 + mv / mu);
            let g = |w: f64| {
                let kappa = c * (1.0 + w / mu);
                if w >= 0.0 {
                    1.0 / (kappa * a)
                } else if kappa.abs() < 1e-9 {
                    (mv / -w) / (a * a)
                } else {
                    (1.0 / a - 1.0 / (a + kappa * mv / -w)) / kappa
                }
            };
            let n = 400_000;
            let h = 2.0 / n as f64;
            let simpson = (0..=n)
                .map(|i| {
                    let f = if i == 0 || i == n {
                        1.0
                    } else if i % 2 == 1 {
                        4.0
                    } else {
                        2.0
                    };
                    f * g(-1.0 + i as f64 * h)
                })
                .sum::<f64>()
                * h
                / 3.0;
            let beta0 = b / (4.0 * PI);
            for (band, &l) in s.bands.centres.iter().enumerate() {
                let expect = geo.to_air * beta0 * beta0 * e_sun(&s, l, mu) * 2.0 * PI * simpson;
                let got = f64::from(r.double[(y * 3 + x) * 3 + band]);
                let rel = (got - expect).abs() / expect;
                println!("zenith {zenith} pixel ({x}, {y}) band {band}: {got:.6e} vs {expect:.6e} ({rel:.1e})");
                assert!(
                    rel < 1e-3,
                    "zenith {zenith} pixel ({x}, {y}) band {band}: {got} vs {expect}"
                );
            }
        }
    }
}

/// Constant depth D, b = 0: floor = T_v/n² ρ/π E cos θ T(θ) e^{−c D/μ_s} e^{−c D/μ_v}, and no
/// scattering (tests/above_water_closed_forms.rs's closed form, here at oblique views).
#[test]
fn floor_through_absorbing_water_matches_closed_form() {
    let (c, depth, rho) = (0.12f64, 3.0f64, 0.3f64);
    let s = scene(
        "type = \"custom\"\na = 0.12\nb = 0.0\nphase = \"isotropic\"",
        40.0,
        NO_SKY,
        "kind = \"constant\"\ndepth = 3.0\nalbedo = 0.3",
        (5, 4),
    );
    let r = render(&s, &cheap()).unwrap();
    for y in 0..4 {
        for x in 0..5 {
            let g = geometry(&s, x, y);
            for (b, &l) in s.bands.centres.iter().enumerate() {
                let e = e_sun(&s, l, g.mu_s) * g.mu_s * (-c * depth / g.mu_s).exp();
                let expect = g.to_air * rho / PI * e * (-c * depth / g.mu_v).exp();
                let i = (y * 5 + x) * 3 + b;
                let got = f64::from(r.floor[i]);
                assert!(
                    (got - expect).abs() < 2e-5 * expect,
                    "pixel ({x}, {y}) band {b}: {got} vs {expect}"
                );
                assert_eq!((r.single[i], r.double[i]), (0.0, 0.0));
                let total = r.total(true, true)[i];
                assert!((total - r.reflected[i] - r.floor[i]).abs() <= 1e-6 * total);
            }
        }
    }
}

/// The Monte Carlo's first and second orders agree with the deterministic single and double
/// terms within 4 standard errors (+ 0.5% for the quadrature), for sun and sky, deep water and
/// a floor (where order 1 = single + floor, and the double term is MC order 2 of the paths that
/// never met the floor).
#[test]
fn monte_carlo_orders_match_deterministic_terms() {
    let water = "type = \"custom\"\na = 0.08\nb = 0.32\nphase = \"hg\"\ng = 0.6";
    let sky = "model = \"uniform\"\nradiance = 0.05";
    for bottom in [DEEP, "kind = \"constant\"\ndepth = 2.5\nalbedo = 0.4"] {
        let s = scene(water, 35.0, sky, bottom, (3, 2));
        let opts = ReferenceOptions {
            sky_theta: 2,
            sky_phi: 4,
            ..Default::default()
        };
        let setup = Setup::new(&s, &opts).unwrap();
        for (x, y) in [(0, 0), (2, 1)] {
            let (o, d) = s.camera.ray(x as f32, y as f32, 3, 2);
            let t = shade_ray(&setup, o, d);
            let ray = t.view.unwrap();
            let m = mc::trace(&setup, &ray, 100_000, mc::pixel_seed(7, (y * 3 + x) as u64));
            for b in 0..3 {
                let to_air = t.to_air[b];
                let checks = [
                    (
                        "order 1",
                        m.mean[0][b] * to_air,
                        m.stderr[0][b] * to_air,
                        t.single[b] + t.floor[b],
                    ),
                    (
                        "order 2, volume only",
                        m.volume_double[b] * to_air,
                        m.volume_double_stderr[b] * to_air,
                        t.double[b],
                    ),
                ];
                for (what, got, se, expect) in checks {
                    println!(
                        "{bottom:?} ({x}, {y}) band {b} {what}: MC {got:.5e} ± {se:.1e} vs {expect:.5e} ({:+.2}σ)",
                        (got - expect) / se
                    );
                    assert!(
                        (got - expect).abs() < 4.0 * se + 5e-3 * expect,
                        "{bottom} pixel ({x}, {y}) band {b} {what}"
                    );
                    assert!(se < 0.02 * expect, "MC too noisy to check: {se} vs {expect}");
                }
                assert!(m.mean[2][b] > 0.0, "higher orders present");
                assert!(m.mean[1][b] >= m.volume_double[b]);
                if bottom == DEEP {
                    assert_eq!(m.mean[1][b], m.volume_double[b]);
                }
            }
        }
    }
}

/// The MC image is a function of the seed alone; its orders add up to `multiple`.
#[test]
fn monte_carlo_is_deterministic() {
    let s = scene(
        "type = \"jerlov\"\njerlov = \"II\"",
        30.0,
        "model = \"preetham\"",
        "kind = \"constant\"\ndepth = 4.0\nalbedo = 0.3",
        (4, 3),
    );
    let opts = |seed| ReferenceOptions {
        mc_paths: 300,
        seed,
        second_order_samples: 32,
        sky_theta: 2,
        sky_phi: 4,
        ..Default::default()
    };
    let (a, b, c) = (
        render(&s, &opts(3)).unwrap(),
        render(&s, &opts(3)).unwrap(),
        render(&s, &opts(4)).unwrap(),
    );
    let (ma, mb, mc) = (a.multiple.unwrap(), b.multiple.unwrap(), c.multiple.unwrap());
    assert_eq!(ma, mb);
    assert_ne!(ma, mc);
    let orders = a.multiple_by_order.unwrap();
    for i in 0..ma.len() {
        assert!(ma[i] > 0.0);
        assert!((orders[0][i] + orders[1][i] + orders[2][i] - ma[i]).abs() <= 1e-6 * ma[i]);
    }
    assert_eq!((a.width, a.height, a.single.len()), (4, 3, 4 * 3 * 3));
}
