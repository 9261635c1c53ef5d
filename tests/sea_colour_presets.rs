//! §3 sea colour on the GPU, tier: the GPU against the CPU reference and other renders. The
//! figure presets against exact single and brute-force second-order scattering, EGL against
//! OSMesa, and a height-map floor against the slope it samples.
mod common;

use waterlight::gl::BackendChoice;
use waterlight::scene::{Method, Scene};
use waterlight::sea_colour::{Scattering, SeaColour};

/// The two headless backends render fig3c alike: relative RMSE under 1e-6.
#[test]
fn egl_and_osmesa_agree_on_sea_colour() {
    let mut s = Scene::load("fig3c").unwrap();
    s.set_size(48, 36).unwrap();
    let run = |b| {
        let ctx = common::ctx_on(b);
        SeaColour::new(&ctx, &s)
            .unwrap()
            .render(&ctx, Scattering::Double, None)
            .unwrap()
            .image
    };
    let (egl, osmesa) = (run(BackendChoice::Egl), run(BackendChoice::Osmesa));
    common::check_images("egl_and_osmesa_agree_on_sea_colour", &egl, &osmesa, |d| {
        d.relative_rmse < 1e-6
    });
}

/// The figure presets against the CPU reference (GPU: scattering maps; reference: exact single
/// scattering and brute-force second order, no planes or maps), at 40 × 30: the relative RMSE
/// of the whole image and of the light scattered in the water alone. The corrected method:
/// under 1% and 3% (fig3a), 1% and 5% (fig3c); measured 0.09% and 0.46%, 0.43% and 1.29%. The
/// thesis method at its own measured levels, each limit a tenth above: fig3a 1.65% and 9.1%,
/// fig3c 0.47% and 2.6%.
#[test]
fn presets_match_the_reference() {
    use waterlight::kit::spectral_to_image;
    use waterlight::reference::sea_colour::{render as reference, ReferenceOptions};
    for (name, limits) in [
        (
            "fig3a",
            [(Method::Corrected, 0.01, 0.03), (Method::Thesis, 0.0182, 0.100)],
        ),
        (
            "fig3c",
            [(Method::Corrected, 0.01, 0.05), (Method::Thesis, 0.0052, 0.029)],
        ),
    ] {
        let mut s = Scene::load(name).unwrap();
        s.set_size(40, 30).unwrap();
        let r = reference(&s, &ReferenceOptions::default()).unwrap();
        let (w, h) = (r.width, r.height);
        let reference_image = spectral_to_image(w, h, &s.bands, &r.total(true, true));
        let ref_scattered: Vec<f32> = r.single.iter().zip(&r.double).map(|(a, b)| a + b).collect();
        for (method, image_limit, scattered_limit) in limits {
            s.method = method;
            let ctx = common::ctx_on(BackendChoice::Auto);
            let p = SeaColour::new(&ctx, &s).unwrap();
            let full = p.render(&ctx, Scattering::Double, None).unwrap();
            let none = p.render(&ctx, Scattering::None, None).unwrap();
            let gpu_scattered: Vec<f32> = full.spectral.iter().zip(&none.spectral).map(|(a, b)| a - b).collect();
            let test = format!("presets_match_the_reference/{name}_{method}");
            let d = common::check_images(&format!("{test}_image"), &full.image, &reference_image, |d| {
                d.relative_rmse < image_limit
            });
            let ds = common::check_images(
                &format!("{test}_scattered_light"),
                &spectral_to_image(w, h, &s.bands, &gpu_scattered),
                &spectral_to_image(w, h, &s.bands, &ref_scattered),
                |d| d.relative_rmse < scattered_limit,
            );
            eprintln!("{name} ({method}): image {d}; scattered light {ds}");
            assert!(
                ds.mean_b.iter().all(|&v| v > 0.0),
                "{name}: the reference scatters light"
            );
        }
    }
}

/// A height-map floor that samples fig3c's slope renders like the slope itself (relative RMSE
/// under 1%), and a missing height map is a scene error naming the key and the file.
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
    let ctx = common::ctx_on(BackendChoice::Auto);
    let a = SeaColour::new(&ctx, &slope)
        .unwrap()
        .render(&ctx, Scattering::Double, None)
        .unwrap();
    let b = SeaColour::new(&ctx, &hmap)
        .unwrap()
        .render(&ctx, Scattering::Double, None)
        .unwrap();
    common::check_images(
        "height_map_floor_matches_the_equivalent_slope",
        &b.image,
        &a.image,
        |d| d.relative_rmse < 0.01,
    );
    // A missing height map is a scene error naming the key and the file.
    let bad = hmap_text.replace(&png.display().to_string(), "/no/such/shore.png");
    let e = Scene::from_toml(&bad, "hmap.toml").unwrap_err().to_string();
    assert!(e.contains("bottom.file") && e.contains("/no/such/shore.png"), "{e}");
}
