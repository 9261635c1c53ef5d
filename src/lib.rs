//! # waterlight
//!
//! Headless GPU rendering of the optical effects of water, after Kei Iwasaki's thesis "Fast
//! Calculation of Optical Effects from Water" (University of Tokyo), on OpenGL 3.3+ core
//! through EGL or OSMesa, with a CPU reference for every effect.
//!
//! | thesis | module | glsl | presets | tests |
//! |---|---|---|---|---|
//! | foundation: Fresnel reflection, refracted bottom view | [`above_water`] | `glsl/above_water/` | `surface` | `tests/above_water.rs` |
//! | accumulation buffer, blending, stencil (§2) | [`gl`] | `glsl/common/` | — | `tests/gl_layer.rs` |
//! | §3 sea colour, scattering maps, Eq. (1) | [`sea_colour`] | `glsl/sea_colour/` | `fig3a`, `fig3b`, `fig3c` | `tests/sea_colour.rs`, `tests/sea_colour_reference.rs` |
//! | §4 shafts and caustics under water | [`underwater`], [`illumination`] | `glsl/underwater/` | `fig8a`, `fig8b` | `tests/underwater.rs`, `tests/underwater_presets.rs`, `tests/illumination.rs` |
//! | §5 caustics seen from above | `surface_caustics` (+ `surface::ripples`, `reference::surface_caustics`) | `glsl/surface_caustics/` | `fig12a`, `fig12b` | `tests/surface_caustics.rs` |
//!
//! Shared physics: [`optics`] (Snell, Fresnel, water IOPs, phase functions, spectra → colour,
//! sun and sky) and [`surface`] (height fields and the grid mesh). Scenes: [`scene`]. Output:
//! [`output`] (PNG display-referred, EXR scene-referred, JSON stats). Ground truth:
//! [`reference`](mod@reference). CPU work split over the cores: [`parallel`].
//!
//! Coordinates: z up, the mean water surface is z = 0, water below. Units: metres, m⁻¹,
//! nanometres, W m⁻² nm⁻¹ (irradiance) and W m⁻² sr⁻¹ nm⁻¹ (spectral radiance).
#![deny(unsafe_code)]

pub mod above_water;
pub mod bench;
pub mod cli;
pub mod gl;
pub mod illumination;
pub mod kit;
pub mod memory;
pub mod optics;
pub mod output;
pub mod parallel;
pub mod pipeline;
pub mod reference;
pub mod scene;
pub mod sea_colour;
pub mod surface;
pub mod surface_caustics;
pub mod underwater;
pub mod water_light;

/// Every error the library returns, by layer.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    #[error(transparent)]
    Gl(#[from] gl::GlError),
    #[error(transparent)]
    Scene(#[from] scene::SceneError),
    #[error(transparent)]
    Surface(#[from] surface::SurfaceError),
    #[error(transparent)]
    Output(#[from] output::OutputError),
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
        what: &'static str,
        scene: String,
        count: usize,
        total: usize,
    },
    #[error("{0}")]
    Usage(String),
}
