//! The foundation scene: closed forms on a flat sea, GPU vs CPU reference on the `surface`
//! preset, and EGL vs OSMesa agreement.
use waterlight::above_water::AboveWater;
use waterlight::gl::{BackendChoice, Context};
use waterlight::optics::interface::fresnel_reflectance;
use waterlight::optics::sky::sun_irradiance;
use waterlight::optics::spectrum::d65;
use waterlight::output::compare;
use waterlight::scene::Scene;

fn gpu(scene: &Scene, backend: BackendChoice) -> waterlight::kit::Rendered {
    let ctx = Context::new(backend).expect("headless GL");
    AboveWater::new(&ctx, scene).unwrap().render(&ctx).unwrap()
}

fn flat_scene(extra: &str) -> Scene {
    let text = format!(
        r#"
name = "analytic"
[image]
width = 32
height = 24
[camera]
projection = "orthographic"
position = [0.0, 0.0, 5.0]
look_at = [0.0, 0.0, 0.0]
up = [0.0, 1.0, 0.0]
height = 4.0
[surface]
kind = "flat"
min = [-10.0, -10.0]
max = [10.0, 10.0]
cells = [8, 8]
[water]
type = "custom"
a = 0.08
b = 0.04
index = 1.34
phase = "isotropic"
[spectrum]
bands = 5
{extra}
"#
    );
    Scene::from_toml(&text, "analytic.toml").unwrap()
}

/// Sun only, flat sea, orthographic camera looking straight down at a Lambertian bottom:
/// L = (1 − R(0))/n² · ρ/π · E_sun cos θs T(θs) exp(−c D / cos θs′) · exp(−c D).
#[test]
fn flat_sea_over_bottom_matches_closed_form() {
    let scene = flat_scene(
        "[sky]\nmodel = \"none\"\n[sun]\nzenith_deg = 40.0\nirradiance = 1.5\n[bottom]\nkind = \"constant\"\ndepth = 3.0\nalbedo = 0.3\n",
    );
    let r = gpu(&scene, BackendChoice::Auto);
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

/// Uniform sky, no sun, deep water: a flat mirror reflects R(0) L_sky, R(0) = ((n−1)/(n+1))².
#[test]
fn flat_sea_reflects_uniform_sky_by_normal_fresnel() {
    let scene = flat_scene("[sky]\nmodel = \"uniform\"\nradiance = 0.2\n[sun]\nirradiance = 0.0\n");
    let r = gpu(&scene, BackendChoice::Auto);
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

fn small_surface() -> Scene {
    let mut s = Scene::load("surface").unwrap();
    s.set_size(160, 120).unwrap();
    s
}

/// GPU (rasterised mesh, sky texture) against the CPU reference (exact ray–mesh intersection,
/// analytic sky) on the `surface` preset.
#[test]
fn surface_preset_matches_reference() {
    let scene = small_surface();
    let g = gpu(&scene, BackendChoice::Auto);
    let (reference, _) = waterlight::reference::above_water::render(&scene, false).unwrap();
    let d = compare(&g.image, &reference).unwrap();
    let m = g.image.mean();
    assert!(m.iter().all(|&v| v > 0.1), "image is dark: mean {m:?}");
    assert!(d.relative_rmse < 0.03, "GPU vs reference: {d}");
    // Not trivially equal: the methods differ in discretisation.
    assert!(d.relative_rmse > 0.0, "{d}");
}

#[test]
fn egl_and_osmesa_agree() {
    let scene = small_surface();
    let a = gpu(&scene, BackendChoice::Egl);
    let b = gpu(&scene, BackendChoice::Osmesa);
    let d = compare(&a.image, &b.image).unwrap();
    assert!(
        d.max_abs_error <= 1e-6 * d.mean_b.iter().cloned().fold(0.0, f64::max),
        "EGL vs OSMesa: {d}"
    );
}

/// `Section::set_scene` keeps the compiled program and leaves the image a fresh pipeline on the
/// new scene draws, bit for bit: the `surface` preset at 64×48, then another surface time,
/// another sun and another image size.
#[test]
fn set_scene_keeps_the_program_and_matches_a_new_pipeline() {
    use waterlight::kit::Section;
    let ctx = Context::new(BackendChoice::Auto).expect("headless GL");
    let mut scene = Scene::load("surface").unwrap();
    scene.set_size(64, 48).unwrap();
    let mut p = AboveWater::new(&ctx, &scene).unwrap();
    let mut last = p.render(&ctx).unwrap().spectral;
    let mut later = scene.clone();
    later.surface.time += 0.5;
    let mut sun = later.clone();
    sun.sun.zenith = 50f32.to_radians();
    let mut resized = sun.clone();
    resized.set_size(48, 40).unwrap();
    let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    for (what, next) in [("surface.time", later), ("sun", sun), ("image size", resized)] {
        let linked = ctx.programs_linked();
        p.set_scene(&ctx, &next).unwrap();
        let kept = p.render(&ctx).unwrap().spectral;
        assert_eq!(ctx.programs_linked(), linked, "{what}: set_scene linked programs");
        let fresh = AboveWater::new(&ctx, &next).unwrap().render(&ctx).unwrap().spectral;
        assert!(
            bits(&kept) == bits(&fresh),
            "{what}: the image differs from a new pipeline's"
        );
        assert!(bits(&kept) != bits(&last), "{what}: the new scene changed nothing");
        last = kept;
    }
}
