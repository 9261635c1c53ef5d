//! # waterlight
//!
//! Headless GPU rendering of the optical effects of water, after Kei Iwasaki's thesis "Fast
//! Calculation of Optical Effects from Water" (University of Tokyo), on OpenGL 3.3+ core
//! through EGL or OSMesa, with a CPU reference for every effect.
//!
//! Rendering a preset to PNG (and its scene-referred EXR):
//!
//! ```no_run
//! use std::path::Path;
//! use waterlight::{BackendChoice, Context, Pipeline, RenderOptions, Scene};
//!
//! let scene = Scene::load("fig3a")?; // a preset name or a scene file
//! let ctx = Context::new(BackendChoice::Auto)?;
//! let pipeline = Pipeline::new(&ctx, &scene)?;
//! let opts = RenderOptions::default(); // §3: single and second-order scattering
//! let rendered = pipeline.render(&ctx, &opts)?;
//! waterlight::write_png(Path::new("fig3a.png"), &rendered.image, &scene.image.display())?;
//! waterlight::write_exr(Path::new("fig3a.exr"), &rendered.image)?;
//! // The CPU ground truth of the same scene, and the GPU image's error against it.
//! let (reference, _) = waterlight::reference::render(&scene, opts.scattering, false)?;
//! println!("{}", waterlight::compare(&rendered.image, &reference)?);
//! # Ok::<(), waterlight::Error>(())
//! ```
//!
//! The crate root holds that path: [`Scene`] (from a file, [`Scene::from_file`]; from TOML
//! text, [`Scene::from_toml`]; by preset name or path, [`Scene::load`]; the presets,
//! [`PRESETS`]), the GL [`Context`], the [`Pipeline`] a scene asks for and its
//! [`RenderOptions`], the [`Section`] interface every method implements with the
//! [`GroupSink`] it draws into ([`ReadBack`] to memory, or [`kit::IntoHost`] into a texture
//! or framebuffer of a host program whose own GL context [`Context::from_loader`] adopts), the
//! [`Image`] with its writers and readers, [`compare`] against a reference, and
//! [`reference::render`], the CPU reference of any scene.
//!
//! | thesis | module | glsl | presets | tests |
//! |---|---|---|---|---|
//! | foundation: Fresnel reflection, refracted bottom view | [`above_water`] | `glsl/above_water/` | `surface` | `tests/above_water_*.rs` |
//! | accumulation buffer, blending, stencil (§2); the profiles (desktop GL 3.3 core, OpenGL ES 3.0) | [`gl`] | `glsl/common/` | every preset on both profiles | `tests/gl_layer.rs`, `tests/profiles.rs` |
//! | §3 sea colour, scattering maps, Eq. (1) | [`sea_colour`] | `glsl/sea_colour/` | `fig3a`, `fig3b`, `fig3c` | `tests/sea_colour_*.rs` |
//! | §4 shafts and caustics under water | [`underwater`], [`illumination`] | `glsl/underwater/` | `fig8a`, `fig8b` | `tests/underwater_*.rs`, `tests/illumination.rs` |
//! | §4 and §5 shared: band optics, shadow frame, figure 7's stencil caustics, culling, batching | [`water_light`] | `glsl/water_light/` | `fig8a`, `fig8b`, `fig12a`, `fig12b` | `tests/underwater_*.rs`, `tests/surface_caustics_*.rs` |
//! | §5 caustics seen from above | [`surface_caustics`] (+ [`surface::ripples`], [`reference::surface_caustics`]) | `glsl/surface_caustics/` | `fig12a`, `fig12b` | `tests/surface_caustics_*.rs` |
//! | below every section: timing, band groups, shared uniforms, the [`Section`] interface | [`kit`] | `glsl/common/` | every preset | unit tests in `src/kit/`, `tests/embedding.rs`, `tests/examples.rs` |
//! | above every section: the dispatcher | [`pipeline`] | — | every preset | `tests/cli.rs`, `tests/fuzz_scenes.rs`, `tests/fuzz_corpus.rs`, `tests/layout.rs` |
//! | scenes: files, presets, objects cut at the waterline, floor depth | [`scene`], [`scene::geometry`] | — | every preset | `tests/scene_files.rs`, unit tests in `src/scene/` |
//!
//! Shared physics: [`optics`] (Snell, Fresnel, water IOPs, phase functions, spectra → colour,
//! sun and sky) and [`surface`] (height fields and the grid mesh). Output: [`output`] (PNG
//! display-referred, EXR scene-referred, JSON stats). Ground truth:
//! [`reference`](mod@reference).
//!
//! Coordinates: z up, the mean water surface is z = 0, water below. Units: metres, m⁻¹,
//! nanometres, W m⁻² nm⁻¹ (irradiance) and W m⁻² sr⁻¹ nm⁻¹ (spectral radiance).
#![deny(unsafe_code)]
#![warn(missing_docs)]

pub mod above_water;
#[doc(hidden)]
pub mod bench;
#[doc(hidden)]
pub mod cli;
pub mod gl;
pub mod illumination;
pub mod kit;
pub(crate) mod memory;
pub mod optics;
pub mod output;
pub(crate) mod parallel;
pub mod pipeline;
pub mod reference;
pub mod scene;
pub mod sea_colour;
pub mod surface;
pub mod surface_caustics;
pub mod underwater;
pub mod water_light;

pub use gl::{BackendChoice, Context};
pub use kit::{Discard, GroupSink, ReadBack, Rendered, Section, Timer};
pub use output::{
    compare, compare_displayed, heatmap, read_exr, read_png_rgb8, write_exr, write_png, DiffStats, Display, Image,
    ToneMap,
};
pub use pipeline::{Pipeline, RenderOptions};
pub use scene::presets::{Preset, PRESETS};
pub use scene::{Scene, SceneError};

/// Every error the library returns, by layer.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The GL layer: no context, a shader that does not compile, a GL error after a pass.
    #[error(transparent)]
    Gl(#[from] gl::GlError),
    /// A scene file or text that does not parse or is out of range.
    #[error(transparent)]
    Scene(#[from] scene::SceneError),
    /// A water surface that cannot be built or simulated (see [`surface::SurfaceError`]).
    #[error(transparent)]
    Surface(#[from] surface::SurfaceError),
    /// Reading or writing an image or JSON file.
    #[error(transparent)]
    Output(#[from] output::OutputError),
    /// A scene the method cannot render (the message says what and why).
    #[error("{0}")]
    Unsupported(String),
    /// The last line of defence: a render that produced NaN or infinite pixels is refused,
    /// never written. Reaching it is a defect (a scene the method cannot represent should
    /// have been refused when it was loaded).
    #[error(
        "{what} of scene `{scene}` has {count} of {total} pixels NaN or infinite; nothing written \
         (a defect: please report the scene)"
    )]
    NonFinite {
        /// Which image: "the GPU image", "the reference image", …
        what: &'static str,
        /// The scene's name.
        scene: String,
        /// Pixels with a NaN or infinite channel.
        count: usize,
        /// Pixels in the image.
        total: usize,
    },
    /// A request the command line cannot satisfy (an output folder that does not exist, an
    /// option for another method).
    #[error("{0}")]
    Usage(String),
    /// An image's relative RMSE against its reference over the limit the command was given
    /// (`--threshold`): the comparison ran, and failed.
    #[error("{what}: relative RMSE {relative_rmse:.4e} exceeds --threshold {threshold:.4e}")]
    Threshold {
        /// What was compared.
        what: String,
        /// The relative RMSE measured ([`output::DiffStats::relative_rmse`]).
        relative_rmse: f64,
        /// The limit given.
        threshold: f64,
    },
}
