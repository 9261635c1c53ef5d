//! The foundation's surface view, tier: closed forms. A flat sea over a Lambertian bottom lit
//! by the sun, and a flat sea mirroring a uniform sky.
mod common;

use waterlight::above_water::AboveWater;
use waterlight::gl::BackendChoice;
use waterlight::optics::interface::fresnel_reflectance;
use waterlight::optics::sky::sun_irradiance;
use waterlight::optics::spectrum::d65;

/// `tests/scenes/above_water_flat.toml` with `tables` (sky, sun, bottom), rendered.
fn flat_sea(tables: &str) -> (waterlight::scene::Scene, waterlight::kit::Rendered) {
    let scene = common::scene_with("above_water_flat", tables);
    let ctx = common::ctx_on(BackendChoice::Auto);
    let r = AboveWater::new(&ctx, &scene).unwrap().render(&ctx).unwrap();
    (scene, r)
}

/// Sun only, flat sea, orthographic camera looking straight down at a Lambertian bottom:
/// L = (1 − R(0))/n² · ρ/π · E_sun cos θs T(θs) exp(−c D / cos θs′) · exp(−c D), every pixel
/// within 2e-5.
#[test]
fn flat_sea_over_bottom_matches_closed_form() {
    let (scene, r) = flat_sea(
        "[sky]\nmodel = \"none\"\n[sun]\nzenith_deg = 40.0\nirradiance = 1.5\n[bottom]\nkind = \"constant\"\ndepth = 3.0\nalbedo = 0.3\n",
    );
    let (n, c, d, th) = (1.34f32, 0.12f32, 3.0f32, 40f32.to_radians());
    let cos_t = (1.0 - (th.sin() / n).powi(2)).sqrt();
    let nb = scene.bands.len();
    for (b, &l) in scene.bands.centres.iter().enumerate() {
        let e =
            sun_irradiance(1.5, l) * th.cos() * (1.0 - fresnel_reflectance(th.cos(), 1.0, n)) * (-c * d / cos_t).exp();
        let expect =
            (1.0 - fresnel_reflectance(1.0, 1.0, n)) / (n * n) * 0.3 / std::f32::consts::PI * e * (-c * d).exp();
        for px in 0..32 * 24 {
            let got = r.spectral[px * nb + b];
            assert!(
                (got - expect).abs() <= 2e-5 * expect,
                "band {l} nm pixel {px}: {got} vs closed form {expect}"
            );
        }
    }
}

/// Uniform sky, no sun, deep water: a flat mirror reflects R(0) L_sky, R(0) = ((n−1)/(n+1))²,
/// every pixel within 2e-4.
#[test]
fn flat_sea_reflects_uniform_sky_by_normal_fresnel() {
    let (scene, r) = flat_sea("[sky]\nmodel = \"uniform\"\nradiance = 0.2\n[sun]\nirradiance = 0.0\n");
    let r0 = ((1.34f32 - 1.0) / 2.34).powi(2);
    let nb = scene.bands.len();
    for (b, &l) in scene.bands.centres.iter().enumerate() {
        let expect = r0 * 0.2 * d65(l);
        for px in 0..32 * 24 {
            let got = r.spectral[px * nb + b];
            assert!((got - expect).abs() <= 2e-4 * expect, "band {l}: {got} vs {expect}");
        }
    }
}
