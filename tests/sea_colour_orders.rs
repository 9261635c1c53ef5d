//! §3 beyond the thesis: the corrected method's orders beyond the second (`--scattering all`,
//! `sea_colour/higher.rs`) against the reference's Monte Carlo of all orders, and the
//! scattering orders each method allows.
mod common;

use waterlight::gl::BackendChoice;
use waterlight::reference::sea_colour::{mc, shade_ray, ReferenceOptions, Setup};
use waterlight::scene::{Method, Scene};
use waterlight::sea_colour::{Scattering, SeaColour};

/// `tests/scenes/sea_colour_flat.toml` (a flat deep sea seen straight down, the sun 30° from
/// the zenith, no sky) with spectrally flat custom water `water` (its a, b and phase lines), at
/// 8 × 6, in `method`.
fn scene(water: &str, method: Method) -> Scene {
    let tables = format!("[water]\ntype = \"custom\"\nindex = 1.34\n{water}\n");
    let mut s = common::scene_with("sea_colour_flat", &tables);
    s.set_size(8, 6).unwrap();
    s.method = method;
    s
}

/// Per band, the image mean of the reference's Monte Carlo of all orders in the water (in air,
/// no surface reflection) and its standard error, `paths` a pixel.
fn monte_carlo_mean(s: &Scene, paths: usize) -> (Vec<f64>, Vec<f64>) {
    let setup = Setup::new(s, &ReferenceOptions::default()).unwrap();
    let (w, h, nb) = (s.image.width, s.image.height, s.bands.len());
    let (mut mean, mut var) = (vec![0f64; nb], vec![0f64; nb]);
    for y in 0..h {
        for x in 0..w {
            let (o, d) = s.camera.ray(x as f32, y as f32, w, h);
            let t = shade_ray(&setup, o, d);
            let m = mc::trace(
                &setup,
                t.view.as_ref().unwrap(),
                paths,
                mc::pixel_seed(11, (y * w + x) as u64),
            );
            for b in 0..nb {
                let f = f64::from(t.to_air[b]);
                mean[b] += f * (0..3).map(|k| f64::from(m.mean[k][b])).sum::<f64>();
                var[b] += (f * f64::from(m.stderr_total[b])).powi(2);
            }
        }
    }
    let n = (w * h) as f64;
    (
        mean.iter().map(|m| m / n).collect(),
        var.iter().map(|v| v.sqrt() / n).collect(),
    )
}

/// Per band, the image mean of the GPU's light from the water (the image less its render
/// without scattering: the surface reflection and nothing else).
fn gpu_mean(s: &Scene, orders: Scattering) -> Vec<f64> {
    let ctx = common::ctx_on(BackendChoice::Auto);
    let p = SeaColour::with_orders_tally(&ctx, s, waterlight::reference::sea_colour::orders_beyond_the_second).unwrap();
    let with = p.render(&ctx, orders, None).unwrap().spectral;
    let without = p.render(&ctx, Scattering::None, None).unwrap().spectral;
    let nb = s.bands.len();
    let n = (with.len() / nb) as f64;
    (0..nb)
        .map(|b| {
            (0..with.len() / nb)
                .map(|i| f64::from(with[i * nb + b] - without[i * nb + b]))
                .sum::<f64>()
                / n
        })
        .collect()
}

/// The two waters of issue #22 (single-scattering albedo 0.8 and 0.83, where all orders carry
/// 3–4× the first two): the corrected method's all orders within 5% of the Monte Carlo's, and
/// the orders beyond the second most of the light.
#[test]
fn corrected_all_orders_match_monte_carlo() {
    let waters = [
        "a = 0.1\nb = 0.4\nphase = \"hg\"\ng = 0.8",
        "a = 0.05\nb = 0.25\nphase = \"hg\"\ng = 0.5",
    ];
    for water in waters {
        let s = scene(water, Method::Corrected);
        let (mc, se) = monte_carlo_mean(&s, 8000);
        let all = gpu_mean(&s, Scattering::All);
        let two = gpu_mean(&s, Scattering::Double);
        for b in 0..s.bands.len() {
            let err = all[b] / mc[b] - 1.0;
            let share = 1.0 - two[b] / all[b];
            println!(
                "{water:?} band {b}: GPU all {:.5e}, MC {:.5e} ± {:.1e} ({:+.2}%), orders ≥ 3 {:.0}% of the GPU's",
                all[b],
                mc[b],
                se[b],
                100.0 * err,
                100.0 * share
            );
            assert!(se[b] < 0.01 * mc[b], "MC too noisy to check: {} vs {}", se[b], mc[b]);
            assert!(
                err.abs() < 0.05,
                "{water:?} band {b}: GPU all orders {:+.2}% off the MC",
                100.0 * err
            );
            assert!(
                share > 0.5,
                "{water:?} band {b}: the orders ≥ 3 carry {:.0}%",
                100.0 * share
            );
        }
    }
}

/// `all` is the corrected method's: the thesis method refuses it with a message, and
/// its default orders are the thesis's; the corrected method's default is `all`.
#[test]
fn all_orders_are_the_corrected_methods() {
    let s = scene("a = 0.1\nb = 0.4\nphase = \"hg\"\ng = 0.8", Method::Thesis);
    let ctx = common::ctx_on(BackendChoice::Auto);
    let p = SeaColour::new(&ctx, &s).unwrap();
    let err = match p.render(&ctx, Scattering::All, None) {
        Ok(_) => panic!("the thesis method rendered --scattering all"),
        Err(e) => e.to_string(),
    };
    assert!(err.contains("corrected"), "{err}");
    // A corrected section made without the Monte Carlo its table is fitted to says so.
    let mut corrected = s.clone();
    corrected.method = Method::Corrected;
    let p = SeaColour::new(&ctx, &corrected).unwrap();
    let err = match p.render(&ctx, Scattering::All, None) {
        Ok(_) => panic!("a section without its Monte Carlo rendered --scattering all"),
        Err(e) => e.to_string(),
    };
    assert!(err.contains("with_orders_tally"), "{err}");
    let err = Scattering::for_method(Some(Scattering::All), Method::Thesis)
        .unwrap_err()
        .to_string();
    assert!(err.contains("thesis stops at the second order"), "{err}");
    assert_eq!(
        Scattering::for_method(None, Method::Thesis).unwrap(),
        Scattering::Double
    );
    assert_eq!(
        Scattering::for_method(None, Method::Corrected).unwrap(),
        Scattering::All
    );
    assert_eq!(
        Scattering::for_method(Some(Scattering::Single), Method::Corrected).unwrap(),
        Scattering::Single
    );
}
