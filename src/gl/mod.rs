//! The GL layer: the only module with `unsafe`.
//!
//! - [`context`]: one [`Context`] over a headless OpenGL 3.3+ core context (or, with
//!   [`Profile::Es30`], an OpenGL ES 3.0 context through EGL), made by [`egl`]
//!   (the default: `EGL_EXT_platform_device`, then `EGL_MESA_platform_surfaceless`) or by
//!   [`osmesa`] (the legacy backend, `libOSMesa.so.8`, removed from Mesa in 25.1), or adopted
//!   from the host ([`Context::from_loader`]).
//! - [`objects`]: owning wrappers that delete their GL object on `Drop`.
//! - [`program`]: shaders from `glsl/`, compiled at pipeline creation, with uniforms checked
//!   against the linked program once.
//! - [`state`]: the full render state a pass states (blend, depth, stencil, colour mask, cull).
//! - [`target`]: the float accumulation target (RGBA32F + DEPTH24_STENCIL8), the thesis's
//!   accumulation buffer.
//! - [`guest`]: waterlight in a context the host made ([`Context::from_loader`]): the state it
//!   leaves behind ([`Context::as_guest`]); the host's textures and framebuffers as targets:
//!   [`HostTarget`].
//! - [`pass`]: runs a pass — binds its target, applies its whole state, records its draws for
//!   `--trace-passes`, and checks `glGetError`/`KHR_debug` afterwards.
#![allow(unsafe_code)]

pub mod accum;
pub mod context;
pub mod egl;
mod error;
pub mod guest;
mod host;
pub mod objects;
pub mod osmesa;
pub mod pass;
pub mod program;
pub mod state;
pub mod target;

pub use accum::Accumulator;
pub use context::{BackendChoice, BackendKind, Context, GlInfo, PipelineCounts, Profile};
pub use error::GlError;
pub use host::HostTarget;
pub use objects::{Geometry, Primitive, Texture2d, TextureFormat};
pub use pass::{Clear, Pass, PassDesc, RenderTarget};
pub use program::{
    Program, RawProgram, ShaderSource, ShaderText, Uniform, UniformField, UniformKind, UniformSet, Uniforms,
};
pub use state::{Blend, BlendFactor, CompareFunc, CullFace, DepthState, RenderState, StencilOp, StencilState};
pub use target::FloatTarget;

/// Embeds a shader from `glsl/` with its path, so errors can name the file.
#[macro_export]
macro_rules! glsl {
    ($path:literal) => {
        $crate::gl::ShaderSource {
            name: concat!("glsl/", $path),
            text: include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/glsl/", $path)),
        }
    };
}
