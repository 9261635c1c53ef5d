//! §3 sea colour on the GPU, tier: closed forms and exact properties. Single and second-order
//! scattering under a flat sea against closed forms, the second order's effect on colour, and
//! `--dump-maps`.
mod common;

use waterlight::gl::BackendChoice;
use waterlight::optics::interface::fresnel_reflectance;
use waterlight::optics::sky::sun_irradiance;
use waterlight::scene::{Method, Scene};
use waterlight::sea_colour::{Scattering, SeaColour};

/// `tests/scenes/sea_colour_flat.toml` with custom water (`water`: its a, b and phase lines),
/// the sun `sun_zenith` degrees from the zenith, and the tables `extra`.
fn scene(water: &str, sun_zenith: f32, extra: &str) -> Scene {
    let tables = format!("[water]\ntype = \"custom\"\nindex = 1.34\n{water}\n{extra}");
    let mut s = common::scene_with("sea_colour_flat", &tables);
    s.sun.zenith = sun_zenith.to_radians();
    s
}

fn render(s: &Scene, orders: Scattering) -> Vec<f32> {
    let ctx = common::ctx_on(BackendChoice::Auto);
    SeaColour::new(&ctx, s)
        .unwrap()
        .render(&ctx, orders, None)
        .unwrap()
        .spectral
}

/// Looking straight down (μ_v = 1) into deep water lit by the sun alone:
/// L1 = T(0)/n² β(−μ_s) E′ / (c (1 + 1/μ_s)),  E′ = E T(θs) cos θs / μ_s.
#[test]
fn single_scattering_matches_closed_form() {
    for (zenith, phase) in [(30.0f32, "phase = \"isotropic\""), (55.0, "phase = \"hg\"\ng = 0.7")] {
        let s = scene(&format!("a = 0.06\nb = 0.09\n{phase}"), zenith, "");
        let got = render(&s, Scattering::Single);
        let n = 1.34f32;
        let th = zenith.to_radians();
        let mu_s = (1.0 - (th.sin() / n).powi(2)).sqrt();
        let iop = s.water.model.iop(500.0);
        let c = iop.c();
        for (b, &l) in s.bands.centres.iter().enumerate() {
            let e = sun_irradiance(1.5, l) * (1.0 - fresnel_reflectance(th.cos(), 1.0, n)) * th.cos() / mu_s;
            let expect =
                (1.0 - fresnel_reflectance(1.0, 1.0, n)) / (n * n) * iop.vsf(-mu_s) * e / (c * (1.0 + 1.0 / mu_s));
            for px in [0, 100, 24 * 16 - 1] {
                let g = got[px * 3 + b];
                assert!(
                    (g - expect).abs() < 2e-3 * expect,
                    "θs {zenith}, band {l}: GPU {g} vs closed form {expect}"
                );
            }
        }
    }
}

/// Second order for isotropic scattering in deep water under the sun, looking straight down
/// (the corrected method):
///   L2 = T/n² ∫_0^∞ J2(z) e^{−c z} dz,  J2(z) = (b/4π)² E′ 2π ∫_{−1}^{1} F(z, w) dw
/// with F the closed-form path integral (model::l1_path_integral), evaluated here by a fine
/// independent quadrature.
#[test]
fn second_order_matches_quadrature_for_isotropic_scattering() {
    let mut s = scene(
        "a = 0.05\nb = 0.15\nphase = \"isotropic\"",
        35.0,
        "[sea_colour]\nplanes = 48\nspacing = 1.0\n",
    );
    s.method = Method::Corrected;
    let got = render(&s, Scattering::Second);
    let n = 1.34f32;
    let th = 35f32.to_radians();
    let mu_s = (1.0 - (th.sin() / n).powi(2)).sqrt() as f64;
    let (b, c) = (0.15f64, 0.2f64);
    let beta = b / (4.0 * std::f64::consts::PI);
    let f = |z: f64, w: f64| -> f64 {
        // ∫_0^L e^{−c (z + l w)/μ} e^{−c l} dl, L = z/(−w) for w < 0 (up to the surface), ∞ else.
        let kappa = c * (1.0 + w / mu_s);
        let len = if w < 0.0 { z / -w } else { f64::INFINITY };
        let head = (-c * z / mu_s).exp();
        if kappa.abs() < 1e-12 {
            head * len
        } else {
            head * (1.0 - (-kappa * len).exp()) / kappa
        }
    };
    let j2 = |z: f64| -> f64 {
        let nw = 4000;
        (0..nw)
            .map(|i| f(z, -1.0 + (i as f64 + 0.5) * 2.0 / nw as f64) * 2.0 / nw as f64)
            .sum::<f64>()
            * 2.0
            * std::f64::consts::PI
            * beta
            * beta
    };
    let (nz, zmax) = (3000, 150.0);
    let view: f64 = (0..nz)
        .map(|i| {
            let z = (i as f64 + 0.5) * zmax / nz as f64;
            j2(z) * (-c * z).exp() * zmax / nz as f64
        })
        .sum();
    for (bi, &l) in s.bands.centres.iter().enumerate() {
        let e = sun_irradiance(1.5, l) as f64 * (1.0 - fresnel_reflectance(th.cos(), 1.0, n)) as f64 * th.cos() as f64
            / mu_s;
        let expect = (1.0 - fresnel_reflectance(1.0, 1.0, n)) as f64 / (n as f64 * n as f64) * e * view;
        let g = got[100 * 3 + bi] as f64;
        assert!(
            (g - expect).abs() < 0.03 * expect,
            "band {l}: GPU second order {g} vs quadrature {expect}"
        );
    }
}

/// The thesis's claim: adding second-order scattering makes the open sea bluer.
#[test]
fn second_order_makes_the_open_sea_bluer() {
    let mut s = Scene::load("fig3a").unwrap();
    s.set_size(64, 48).unwrap();
    let ctx = common::ctx_on(BackendChoice::Auto);
    let p = SeaColour::new(&ctx, &s).unwrap();
    let water = |o| {
        let none = p.render(&ctx, Scattering::None, None).unwrap().image.mean();
        let with = p.render(&ctx, o, None).unwrap().image.mean();
        [with[0] - none[0], with[1] - none[1], with[2] - none[2]]
    };
    let single = water(Scattering::Single);
    let double = water(Scattering::Double);
    let blue = |c: [f32; 3]| c[2] / (c[0] + c[1] + c[2]);
    assert!(
        single.iter().all(|&v| v > 0.0),
        "single scattering adds light: {single:?}"
    );
    assert!(blue(double) > blue(single), "double {double:?} vs single {single:?}");
}

/// `--dump-maps` writes every map (attenuation, single, scattering, their accumulations, each
/// plane's luminance and phase function) as EXR, none empty.
#[test]
fn dump_maps_writes_every_map() {
    let mut s = scene(
        "a = 0.06\nb = 0.09\nphase = \"petzold-clear\"",
        30.0,
        "[sea_colour]\nplanes = 3\nn_theta = 2\nn_phi = 3\n",
    );
    s.set_size(8, 8).unwrap();
    let dir = std::env::temp_dir().join(format!("waterlight-dump-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let ctx = common::ctx_on(BackendChoice::Auto);
    SeaColour::new(&ctx, &s)
        .unwrap()
        .render(&ctx, Scattering::Double, Some(&dir))
        .unwrap();
    for f in [
        "attenuation",
        "single",
        "scattering",
        "single_accumulated",
        "scattering_accumulated",
        "plane_000_luminance",
        "plane_002_vsf",
    ] {
        let img = waterlight::output::read_exr(&dir.join(format!("{f}.exr"))).unwrap_or_else(|e| panic!("{f}: {e}"));
        assert!(img.pixels.iter().any(|p| p[0] > 0.0), "{f} is empty");
    }
}
