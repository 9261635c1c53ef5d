//! What the integration tests share: one GL context helper, the scene files of `tests/scenes/`,
//! the image metrics of `waterlight::output::diff`, and image comparisons that leave the
//! actual, expected and difference images under `target/test-failures/<test>/` when they
//! fail.
//!
//! The tests come in tiers, one per file group, each file's doc naming its tier:
//! - closed forms and exact properties (`*_closed_forms.rs`, `gl_layer.rs`,
//!   `illumination.rs`, `scene_files.rs`);
//! - the GPU against the CPU reference or another render (`*_reference.rs`, `*_presets.rs`,
//!   `sea_colour_range.rs`);
//! - animation: frames and `set_scene` (`*_animation.rs`);
//! - the command line (`cli.rs`, `fuzz_*.rs`).
#![allow(dead_code)]
use std::path::PathBuf;

use waterlight::gl::{BackendChoice, Context, Profile};
use waterlight::kit::spectral_to_image;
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

/// The profile the GL tests run on: `WATERLIGHT_TEST_PROFILE=es30` runs every test that takes
/// its context here on OpenGL ES 3.0 through EGL (OSMesa contexts stay desktop GL: OSMesa has
/// no ES); unset, or `core33`, desktop GL 3.3+ core.
pub fn profile() -> Profile {
    match std::env::var("WATERLIGHT_TEST_PROFILE").as_deref() {
        Ok("es30") => Profile::Es30,
        Ok("core33") | Err(_) => Profile::Core33,
        Ok(other) => panic!("WATERLIGHT_TEST_PROFILE={other}: expected core33 or es30"),
    }
}

/// A headless context on `backend`, of [`profile`] (core33 on OSMesa).
pub fn ctx_on(backend: BackendChoice) -> Context {
    let profile = if backend == BackendChoice::Osmesa {
        Profile::Core33
    } else {
        profile()
    };
    Context::new_with(backend, profile).unwrap_or_else(|e| panic!("headless GL ({backend:?}, {profile:?}): {e}"))
}

/// The path of the scene file `tests/scenes/<name>.toml`.
pub fn scene_path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/scenes")
        .join(format!("{name}.toml"))
}

/// The scene file `tests/scenes/<name>.toml`.
pub fn scene_file(name: &str) -> Scene {
    let path = scene_path(name);
    Scene::load(&path.to_string_lossy()).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The scene file `tests/scenes/<name>.toml` with `tables` (TOML) in place of its own: each
/// top-level table or key of `tables` replaces the file's of that name whole (or is added).
/// OBJ paths are taken as written (absolute, or a built-in model such as `teapot`).
pub fn scene_with(name: &str, tables: &str) -> Scene {
    let path = scene_path(name);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut file: toml::Table = text.parse().unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let edits: toml::Table = tables
        .parse()
        .unwrap_or_else(|e| panic!("{name}'s edits: {e}\n{tables}"));
    file.extend(edits);
    let merged = toml::to_string(&file).unwrap_or_else(|e| panic!("{name}: {e}"));
    let label = format!("{} with the test's tables", path.display());
    Scene::from_toml(&merged, &label).unwrap_or_else(|e| panic!("{e}\n{merged}"))
}

/// Spectral values per pixel of `scene`'s image (its bands, row 0 at the top) as a linear
/// sRGB image, for the failure images of comparisons of spectra.
pub fn spectral_image(scene: &Scene, spectral: &[f32]) -> Image {
    spectral_to_image(scene.image.width, scene.image.height, &scene.bands, spectral)
}

/// (`actual`, `expected`) spectra of `scene`'s image as images ([`spectral_image`]).
pub fn spectra(scene: &Scene, actual: &[f32], expected: &[f32]) -> (Image, Image) {
    (spectral_image(scene, actual), spectral_image(scene, expected))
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

/// `assert!(cond, message…)` for a comparison of images under its own metric:
/// `assert_images!(test, images, cond, message…)`. When `cond` is false, `images` (evaluated only
/// then: an `(actual, expected)` pair of [`Image`]s) are written ([`write_failure_images`]) and
/// the test fails with the message and the folder.
#[allow(unused_macros)]
macro_rules! assert_images {
    ($test:expr, $images:expr, $cond:expr, $($msg:tt)+) => {{
        let ok: bool = $cond;
        if !ok {
            let test: &str = &$test;
            let (actual, expected) = $images;
            let dir = $crate::common::write_failure_images(test, &actual, &expected);
            panic!("{test}: {}; images in {}", format_args!($($msg)+), dir.display());
        }
    }};
}
#[allow(unused_imports)]
pub(crate) use assert_images;

/// The flux the surface mesh transmits per unit horizontal area: Σ E0 max(0, ω·n) T(θ) A over
/// its facets (ω toward the sun, n the facet's unit normal, cos θ = ω·n, A its area), over the
/// mesh's horizontal area; one band.
pub fn transmitted_flux_per_area(scene: &Scene) -> f64 {
    let light = waterlight::scene::lighting::Lighting::new(scene);
    let bands = waterlight::water_light::BandOptics::all(scene, &light);
    let (mesh, _) = waterlight::underwater::volumes(scene, &bands, &light).unwrap();
    let mut flux = 0.0f64;
    for t in mesh.indices.chunks_exact(3) {
        let [a, b, c] = [0, 1, 2].map(|i| mesh.positions[t[i] as usize]);
        let an = 0.5 * (b - a).cross(c - a);
        let cos = (an / an.length()).dot(light.sun_dir);
        if cos > 0.0 {
            let tr = 1.0 - waterlight::optics::interface::fresnel_reflectance(cos, 1.0, bands[0].n);
            flux += (bands[0].e_sun * cos * tr * an.length()) as f64;
        }
    }
    let extent = mesh.max - mesh.min;
    flux / (extent.x * extent.y) as f64
}
