//! §3 on the GPU: closed forms for single and second-order scattering under a flat sea, the
//! orders' effect on colour, `--dump-maps`, backend agreement, and a new scene without
//! recompiling.
mod common;

use waterlight::gl::{BackendChoice, Context};
use waterlight::kit::Section;
use waterlight::optics::interface::fresnel_reflectance;
use waterlight::optics::sky::sun_irradiance;
use waterlight::scene::Scene;
use waterlight::sea_colour::{Scattering, SeaColour};

fn scene(water: &str, sun_zenith: f32, extra: &str) -> Scene {
    let text = format!(
        r#"
name = "analytic"
pipeline = "sea_colour"
[image]
width = 24
height = 16
[camera]
projection = "orthographic"
position = [0.0, 0.0, 5.0]
look_at = [0.0, 0.0, 0.0]
up = [0.0, 1.0, 0.0]
height = 4.0
[sun]
zenith_deg = {sun_zenith}
azimuth_deg = 20.0
irradiance = 1.5
[sky]
model = "none"
[surface]
kind = "flat"
min = [-6.0, -6.0]
max = [6.0, 6.0]
cells = [12, 12]
[water]
type = "custom"
index = 1.34
{water}
[spectrum]
bands = 3
{extra}
"#
    );
    Scene::from_toml(&text, "analytic.toml").unwrap()
}

fn render(s: &Scene, orders: Scattering) -> Vec<f32> {
    let ctx = Context::new(BackendChoice::Auto).unwrap();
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

/// Second order for isotropic scattering in deep water under the sun, looking straight down:
///   L2 = T/n² ∫_0^∞ J2(z) e^{−c z} dz,  J2(z) = (b/4π)² E′ 2π ∫_{−1}^{1} F(z, w) dw
/// with F the closed-form path integral (model::l1_path_integral), evaluated here by a fine
/// independent quadrature.
#[test]
fn second_order_matches_quadrature_for_isotropic_scattering() {
    let s = scene(
        "a = 0.05\nb = 0.15\nphase = \"isotropic\"",
        35.0,
        "[sea_colour]\nplanes = 48\nspacing = 1.0\n",
    );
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
    let ctx = Context::new(BackendChoice::Auto).unwrap();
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
    let ctx = Context::new(BackendChoice::Auto).unwrap();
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

#[test]
fn egl_and_osmesa_agree_on_sea_colour() {
    let mut s = Scene::load("fig3c").unwrap();
    s.set_size(48, 36).unwrap();
    let run = |b| {
        let ctx = Context::new(b).unwrap();
        SeaColour::new(&ctx, &s)
            .unwrap()
            .render(&ctx, Scattering::Double, None)
            .unwrap()
            .image
    };
    let d = waterlight::output::compare(&run(BackendChoice::Egl), &run(BackendChoice::Osmesa)).unwrap();
    assert!(d.relative_rmse < 1e-6, "{d}");
}

/// The figure presets against the CPU reference (GPU: scattering maps; reference: exact single
/// scattering and brute-force second order, no planes or maps), at a small size. Errors: the
/// whole image, and the light scattered in the water alone.
#[test]
fn presets_match_the_reference() {
    use waterlight::kit::spectral_to_image;
    use waterlight::output::compare;
    use waterlight::reference::sea_colour::{render as reference, ReferenceOptions};
    for (name, image_limit, scattered_limit) in [("fig3a", 0.01, 0.03), ("fig3c", 0.01, 0.05)] {
        let mut s = Scene::load(name).unwrap();
        s.set_size(40, 30).unwrap();
        let ctx = Context::new(BackendChoice::Auto).unwrap();
        let p = SeaColour::new(&ctx, &s).unwrap();
        let full = p.render(&ctx, Scattering::Double, None).unwrap();
        let none = p.render(&ctx, Scattering::None, None).unwrap();
        let r = reference(&s, &ReferenceOptions::default()).unwrap();
        let (w, h) = (r.width, r.height);
        let d = compare(&full.image, &spectral_to_image(w, h, &s.bands, &r.total(true, true))).unwrap();
        let gpu_scattered: Vec<f32> = full.spectral.iter().zip(&none.spectral).map(|(a, b)| a - b).collect();
        let ref_scattered: Vec<f32> = r.single.iter().zip(&r.double).map(|(a, b)| a + b).collect();
        let ds = compare(
            &spectral_to_image(w, h, &s.bands, &gpu_scattered),
            &spectral_to_image(w, h, &s.bands, &ref_scattered),
        )
        .unwrap();
        eprintln!("{name}: image {d}; scattered light {ds}");
        assert!(d.relative_rmse < image_limit, "{name} image: {d}");
        assert!(ds.relative_rmse < scattered_limit, "{name} scattered light: {ds}");
        assert!(
            ds.mean_b.iter().all(|&v| v > 0.0),
            "{name}: the reference scatters light"
        );
    }
}

/// A height-map floor that samples fig3c's slope renders like the slope itself.
#[test]
fn height_map_floor_matches_the_equivalent_slope() {
    let dir = std::env::temp_dir().join(format!("waterlight-hmap-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let png = dir.join("shore.png");
    // fig3c: depth = clamp(0.6 + tan 12° (y + 6), 0.6, 25); samples every metre in y.
    let (nx, ny, y0, y1) = (8u32, 161u32, -40.0f32, 120.0f32);
    let depth = |y: f32| (0.6 + 12f32.to_radians().tan() * (y + 6.0)).clamp(0.6, 25.0);
    let mut img = image::ImageBuffer::<image::Luma<u16>, Vec<u16>>::new(nx, ny);
    for j in 0..ny {
        let y = y1 - (y1 - y0) * j as f32 / (ny - 1) as f32; // image row 0 = largest y
        let v = ((25.0 - depth(y)) / (25.0 - 0.6) * 65535.0).round() as u16;
        for i in 0..nx {
            img.put_pixel(i, j, image::Luma([v]));
        }
    }
    img.save(&png).unwrap();
    let slope = Scene::load("fig3c").unwrap();
    let text = waterlight::scene::presets::find("fig3c").unwrap().toml;
    let i = text.find("[bottom]").unwrap();
    let j = text[i..].find("albedo_spectrum").unwrap() + i;
    let hmap_text = format!(
        "{}[bottom]\nkind = \"heightmap\"\nfile = \"{}\"\nmin = [-100.0, {y0}]\nmax = [100.0, {y1}]\ndepth_black = 25.0\ndepth_white = 0.6\n{}",
        &text[..i],
        png.display(),
        &text[j..]
    );
    let mut hmap = Scene::from_toml(&hmap_text, "hmap.toml").unwrap();
    let mut slope = slope;
    slope.set_size(48, 36).unwrap();
    hmap.set_size(48, 36).unwrap();
    let ctx = Context::new(BackendChoice::Auto).unwrap();
    let a = SeaColour::new(&ctx, &slope)
        .unwrap()
        .render(&ctx, Scattering::Double, None)
        .unwrap();
    let b = SeaColour::new(&ctx, &hmap)
        .unwrap()
        .render(&ctx, Scattering::Double, None)
        .unwrap();
    let d = waterlight::output::compare(&b.image, &a.image).unwrap();
    assert!(d.relative_rmse < 0.01, "height map vs slope: {d}");
    // A missing height map is a scene error naming the key and the file.
    let bad = hmap_text.replace(&png.display().to_string(), "/no/such/shore.png");
    let e = Scene::from_toml(&bad, "hmap.toml").unwrap_err().to_string();
    assert!(e.contains("bottom.file") && e.contains("/no/such/shore.png"), "{e}");
}

/// `set_scene` to a later surface time, then to a moved sun, keeps every compiled program and
/// renders the same bytes as a pipeline built afresh for the new scene.
#[test]
fn set_scene_keeps_the_programs_and_matches_a_fresh_pipeline() {
    let ctx = common::ctx();
    let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    let render = |p: &SeaColour| p.render(&ctx, Scattering::Double, None).unwrap();
    let mut s = Scene::load("fig3a").unwrap();
    s.set_size(64, 48).unwrap();
    let mut p = SeaColour::new(&ctx, &s).unwrap();
    let mut before = bits(&render(&p).spectral);
    let mut later = s.clone();
    later.surface.time += 1.5;
    let mut moved = later.clone();
    moved.sun.zenith += 0.2;
    moved.sun.azimuth += 0.5;
    for (what, next) in [("surface time", later), ("sun direction", moved)] {
        let linked = ctx.programs_linked();
        p.set_scene(&ctx, &next).unwrap();
        let got = render(&p);
        assert_eq!(ctx.programs_linked(), linked, "{what}: set_scene linked programs");
        let fresh = render(&SeaColour::new(&ctx, &next).unwrap());
        let spectral = bits(&got.spectral);
        assert!(spectral == bits(&fresh.spectral), "{what}: spectral radiance differs");
        assert!(
            bits(&got.image.pixels.concat()) == bits(&fresh.image.pixels.concat()),
            "{what}: image differs"
        );
        assert!(spectral != before, "{what}: the image did not change");
        before = spectral;
    }
}
