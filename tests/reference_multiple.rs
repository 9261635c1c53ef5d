//! `reference --multiple`, §3's Monte Carlo of all orders: its seed, its layers by order, and
//! its run without the deterministic reference.
mod common;

use std::path::PathBuf;
use std::process::Command;

use waterlight::kit::spectral_to_image;
use waterlight::output::{read_exr, read_exr_layer};
use waterlight::reference::sea_colour::{
    mc, multiple_layers, render, shade_ray, ReferenceOptions, Setup, MULTIPLE_LAYERS,
};
use waterlight::scene::Scene;

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("waterlight-refmc-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The flat sea of `tests/scenes/sea_colour_reference_flat.toml` with HG g 0.5 water, a 0.1,
/// b 0.3 (single-scattering albedo 0.75), the sun alone, deep.
fn scene(size: (usize, usize)) -> Scene {
    let water = "[water]\ntype = \"custom\"\na = 0.1\nb = 0.3\nphase = \"hg\"\ng = 0.5\nindex = 1.34\n";
    let mut s = common::scene_with("sea_colour_reference_flat", water);
    s.set_size(size.0, size.1).unwrap();
    s
}

/// `reference --multiple FILE --paths 200 --seed SEED` on `tests/scenes/sea_colour_flat.toml`
/// (a flat deep sea seen straight down, isotropic water of albedo 0.6, the sun) at 4×3, no
/// `--exr`.
fn run_cli(d: &std::path::Path, name: &str, seed: &str) -> Vec<u8> {
    let path = d.join(name);
    let out = Command::new(env!("CARGO_BIN_EXE_waterlight"))
        .arg("reference")
        .arg(common::scene_path("sea_colour_flat"))
        .args(["--size", "4x3", "--paths", "200", "--seed", seed, "--multiple"])
        .arg(&path)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    std::fs::read(path).unwrap()
}

/// The same seed gives the same bytes, another seed other bytes; the file's layers sum to its
/// RGB; and the layers are `multiple_layers`' images of the same seed.
#[test]
fn multiple_seed_and_layers() {
    let d = tmp("seed");
    let (a, b, c) = (
        run_cli(&d, "a.exr", "5"),
        run_cli(&d, "b.exr", "5"),
        run_cli(&d, "c.exr", "6"),
    );
    assert_eq!(a, b, "same seed, same bytes");
    assert_ne!(a, c, "another seed, other bytes");
    let total = read_exr(&d.join("a.exr")).unwrap();
    let layers: Vec<_> = MULTIPLE_LAYERS
        .iter()
        .map(|n| read_exr_layer(&d.join("a.exr"), n).unwrap())
        .collect();
    let mut s = common::scene_file("sea_colour_flat");
    s.set_size(4, 3).unwrap();
    let expect = multiple_layers(&s, 200, 5, false).unwrap();
    for (i, p) in total.pixels.iter().enumerate() {
        for (ch, &v) in p.iter().enumerate() {
            let sum: f32 = layers.iter().map(|l| l.pixels[i][ch]).sum();
            assert!(
                (sum - v).abs() <= 1e-6 * v.abs(),
                "pixel {i} channel {ch}: {sum} vs {v}"
            );
            assert_eq!(v.to_bits(), expect.total.pixels[i][ch].to_bits());
        }
    }
    for (layer, (name, img)) in layers.iter().zip(&expect.parts) {
        assert_eq!(layer.pixels, img.pixels, "layer {name}");
    }
    // Every order carries light in this water: none is empty (the reflection is: no sky, no glint).
    for (l, n) in layers.iter().zip(MULTIPLE_LAYERS).skip(1) {
        assert!(l.mean().iter().all(|&v| v > 0.0), "layer {n}: {:?}", l.mean());
    }
    assert!(
        read_exr_layer(&d.join("a.exr"), "third").is_err(),
        "a missing layer is an error"
    );
    std::fs::remove_dir_all(d).unwrap();
}

/// Without the deterministic terms the Monte Carlo is the same, bit for bit, and the terms are
/// 0; the single and second layers are the MC's orders 1 and 2 (spectra → RGB), which agree
/// with the deterministic single and double terms within 4 standard errors (+ 0.5% for the
/// quadrature).
#[test]
fn multiple_orders_match_the_deterministic_reference() {
    let s = scene((3, 2));
    let paths = 100_000;
    let with = render(
        &s,
        &ReferenceOptions {
            mc_paths: paths,
            seed: 9,
            ..Default::default()
        },
    )
    .unwrap();
    let without = render(
        &s,
        &ReferenceOptions {
            mc_paths: paths,
            seed: 9,
            deterministic: false,
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(with.multiple_by_order, without.multiple_by_order);
    assert_eq!(with.reflected, without.reflected);
    assert!(without.single.iter().chain(&without.double).all(|&v| v == 0.0));
    let layers = multiple_layers(&s, paths, 9, false).unwrap();
    let orders = with.multiple_by_order.as_ref().unwrap();
    for k in 0..3 {
        let img = spectral_to_image(3, 2, &s.bands, &orders[k]);
        assert_eq!(
            layers.parts[k + 1].1.pixels,
            img.pixels,
            "layer {}",
            MULTIPLE_LAYERS[k + 1]
        );
    }
    let setup = Setup::new(&s, &ReferenceOptions::default()).unwrap();
    let nb = s.bands.len();
    for y in 0..2 {
        for x in 0..3 {
            let (o, d) = s.camera.ray(x as f32, y as f32, 3, 2);
            let t = shade_ray(&setup, o, d);
            let m = mc::trace(
                &setup,
                t.view.as_ref().unwrap(),
                paths,
                mc::pixel_seed(9, (y * 3 + x) as u64),
            );
            for b in 0..nb {
                let i = (y * 3 + x) * nb + b;
                let f = t.to_air[b];
                assert_eq!(
                    orders[0][i],
                    m.mean[0][b] * f,
                    "the image's order 1 is the pixel's tally"
                );
                for (what, got, se, expect) in [
                    ("single", orders[0][i], m.stderr[0][b] * f, with.single[i]),
                    ("second", orders[1][i], m.stderr[1][b] * f, with.double[i]),
                ] {
                    assert!(se < 0.02 * expect, "MC too noisy to check: {se} vs {expect}");
                    assert!(
                        (got - expect).abs() < 4.0 * se + 5e-3 * expect,
                        "pixel ({x}, {y}) band {b} {what}: MC {got} ± {se} vs {expect}"
                    );
                }
            }
        }
    }
}
