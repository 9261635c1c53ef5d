//! The GL layer: the only module with `unsafe`.
//!
//! - [`context`]: one owning [`Context`] over a headless OpenGL 3.3+ core context, made by
//!   [`egl`] (the default: `EGL_EXT_platform_device`, then `EGL_MESA_platform_surfaceless`) or by
//!   [`osmesa`] (the legacy backend, `libOSMesa.so.8`, removed from Mesa in 25.1).
//! - [`objects`]: owning wrappers that delete their GL object on `Drop`.
//! - [`program`]: shaders from `glsl/`, compiled at pipeline creation, with uniforms checked
//!   against the linked program once.
//! - [`state`]: the full render state a pass states (blend, depth, stencil, colour mask, cull).
//! - [`target`]: the float accumulation target (RGBA32F + DEPTH24_STENCIL8), the thesis's
//!   accumulation buffer.
//! - [`pass`]: runs a pass — binds its target, applies its whole state, records its draws for
//!   `--trace-passes`, and checks `glGetError`/`KHR_debug` afterwards.
#![allow(unsafe_code)]

pub mod accum;
#[allow(missing_docs)] // #17: documented by the helper who owns context.rs, who drops this
pub mod context;
pub mod egl;
mod error;
pub mod objects;
pub mod osmesa;
pub mod pass;
pub mod program;
pub mod state;
pub mod target;

pub use accum::Accumulator;
pub use context::{BackendChoice, BackendKind, Context, GlInfo, PipelineCounts};
pub use error::GlError;
pub use objects::{Geometry, Primitive, Texture2d, TextureFormat};
pub use pass::{run, run_range, Clear, Draw, Pass, PassDesc};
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
