//! What the integration tests share: one GL context helper, the scene files of `tests/scenes/`,
//! the image metrics of `waterlight::output::diff`, and image comparisons that leave the
//! actual, expected and difference images under `target/test-failures/<test>/` when they
//! fail.
//!
//! The tests come in tiers, one per file group: closed forms (`*_closed_forms.rs`,
//! `gl_layer.rs`, `illumination.rs`, `scene_files.rs`), the GPU against the CPU reference
//! (`*_reference.rs`, `*_presets.rs`, `sea_colour_range.rs`), animation (`*_animation.rs`) and
//! the command line (`cli.rs`, `fuzz_*.rs`).
#![allow(dead_code)]
use std::path::PathBuf;

use waterlight::gl::{BackendChoice, Context};
use waterlight::output::{compare, heatmap, write_exr, write_png, DiffStats, Display, Image};
use waterlight::scene::Scene;
use waterlight::underwater::Parts;

/// §4 with only the caustics (direct sunlight on objects and floor).
pub const CAUSTICS: Parts = Parts {
    ambient: false,
    caustics: true,
    shafts: false,
};

/// §4 with only the light shafts.
pub const SHAFTS: Parts = Parts {
    ambient: false,
    caustics: false,
    shafts: true,
};

/// A headless context on EGL (the default backend).
pub fn ctx() -> Context {
    ctx_on(BackendChoice::Egl)
}

/// A headless context on `backend`.
pub fn ctx_on(backend: BackendChoice) -> Context {
    Context::new(backend).unwrap_or_else(|e| panic!("headless GL ({backend:?}): {e}"))
}

/// The scene file `tests/scenes/<name>.toml`.
pub fn scene_file(name: &str) -> Scene {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/scenes")
        .join(format!("{name}.toml"));
    Scene::load(&path.to_string_lossy()).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Relative RMSE of two equally long value lists: √(Σ (a − b)²) / √(Σ b²).
pub fn rel_rmse(a: &[f32], b: &[f32]) -> f32 {
    assert_eq!(a.len(), b.len(), "rel_rmse of lists of different lengths");
    let num: f32 = a.iter().zip(b).map(|(g, r)| (g - r).powi(2)).sum();
    let den: f32 = b.iter().map(|r| r * r).sum();
    (num / den).sqrt()
}

/// Where a failing comparison named `test` leaves its images.
pub fn failure_dir(test: &str) -> PathBuf {
    // CARGO_TARGET_TMPDIR is <target>/tmp for integration tests.
    let tmp = PathBuf::from(env!("CARGO_TARGET_TMPDIR"));
    tmp.parent().unwrap_or(&tmp).join("test-failures").join(test)
}

/// Writes `actual`, `expected` (EXR, linear; PNG, tone-mapped for viewing) and their relative
/// difference (PNG heat map) under [`failure_dir`]; returns the folder.
pub fn write_failure_images(test: &str, actual: &Image, expected: &Image) -> PathBuf {
    let dir = failure_dir(test);
    std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
    let peak = expected
        .pixels
        .iter()
        .flatten()
        .copied()
        .fold(0f32, f32::max)
        .max(1e-30);
    let display = Display {
        exposure: 1.0 / peak,
        ..Display::default()
    };
    for (name, im) in [("actual", actual), ("expected", expected)] {
        let _ = write_exr(&dir.join(format!("{name}.exr")), im);
        let _ = write_png(&dir.join(format!("{name}.png")), im, &display);
    }
    if let Ok(h) = heatmap(actual, expected) {
        let _ = write_png(&dir.join("difference.png"), &h, &Display::default());
    }
    dir
}

/// `output::diff::compare` of `actual` against `expected`; when `ok` rejects the figures, the
/// three images are written ([`write_failure_images`]) and the test fails with the figures and
/// the folder.
pub fn check_images(test: &str, actual: &Image, expected: &Image, ok: impl Fn(&DiffStats) -> bool) -> DiffStats {
    let d = compare(actual, expected).unwrap_or_else(|e| panic!("{test}: {e}"));
    if !ok(&d) {
        let dir = write_failure_images(test, actual, expected);
        panic!(
            "{test}: relative RMSE {:.3e}, max relative error {:.3e}, PSNR {:.1} dB, means {:?} vs {:?}; \
             images in {}",
            d.relative_rmse,
            d.max_relative_error,
            d.psnr_db,
            d.mean_a,
            d.mean_b,
            dir.display()
        );
    }
    d
}

/// [`check_images`] with a limit on the relative RMSE alone.
pub fn assert_rel_rmse(test: &str, actual: &Image, expected: &Image, limit: f64) -> DiffStats {
    check_images(test, actual, expected, |d| d.relative_rmse <= limit)
}
