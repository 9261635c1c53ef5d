//! The foundation's surface view, tier: the GPU against the CPU reference. The `surface`
//! preset against exact ray–mesh intersection, and EGL against OSMesa.
mod common;

use waterlight::above_water::AboveWater;
use waterlight::gl::BackendChoice;
use waterlight::scene::Scene;

fn gpu(scene: &Scene, backend: BackendChoice) -> waterlight::kit::Rendered {
    let ctx = common::ctx_on(backend);
    AboveWater::new(&ctx, scene).unwrap().render(&ctx).unwrap()
}

/// The `surface` preset at 160 × 120.
fn small_surface() -> Scene {
    let mut s = Scene::load("surface").unwrap();
    s.set_size(160, 120).unwrap();
    s
}

/// GPU (rasterised mesh, sky texture) against the CPU reference (exact ray–mesh intersection,
/// analytic sky) on the `surface` preset: relative RMSE under 3%, and not 0 (the methods
/// differ in discretisation).
#[test]
fn surface_preset_matches_reference() {
    let scene = small_surface();
    let g = gpu(&scene, BackendChoice::Auto);
    let (reference, _) = waterlight::reference::above_water::render(&scene, false).unwrap();
    let m = g.image.mean();
    assert!(m.iter().all(|&v| v > 0.1), "image is dark: mean {m:?}");
    let d = common::check_images("surface_preset_matches_reference", &g.image, &reference, |d| {
        d.relative_rmse < 0.03
    });
    // Not trivially equal: the methods differ in discretisation.
    assert!(d.relative_rmse > 0.0, "{d}");
}

/// The two headless backends render the same image, to 1e-6 of its brightest channel mean.
#[test]
fn egl_and_osmesa_agree() {
    let scene = small_surface();
    let a = gpu(&scene, BackendChoice::Egl);
    let b = gpu(&scene, BackendChoice::Osmesa);
    common::check_images("egl_and_osmesa_agree", &a.image, &b.image, |d| {
        d.max_abs_error <= 1e-6 * d.mean_b.iter().cloned().fold(0.0, f64::max)
    });
}
