//! Errors of the GL layer.
use thiserror::Error;

/// The Debian packages that provide everything waterlight needs at run time.
pub const DEBIAN_PACKAGES: &str = "libegl1 libegl-mesa0 libgl1-mesa-dri libosmesa6";

/// What went wrong in the GL layer; a missing backend says which packages to install.
#[derive(Debug, Error)]
pub enum GlError {
    /// Neither backend gave a context: why each failed.
    #[error(
        "no headless OpenGL available.\n  EGL: {egl}\n  OSMesa: {osmesa}\n\
         On Debian/Ubuntu install: apt-get install --no-install-recommends {packages}"
    , packages = DEBIAN_PACKAGES)]
    NoBackend {
        /// Why EGL failed.
        egl: String,
        /// Why OSMesa failed.
        osmesa: String,
    },
    /// The EGL backend failed (no library, no display, no context).
    #[error("EGL backend: {0}")]
    Egl(String),
    /// The OSMesa backend failed.
    #[error("OSMesa backend: {0}")]
    OsMesa(String),
    /// A shader did not compile.
    #[error("compiling {file}:\n{log}\n--- source ---\n{source_listing}")]
    Compile {
        /// The shader's file under `glsl/` (and its libraries).
        file: String,
        /// The compiler's log.
        log: String,
        /// The source as compiled, with line numbers.
        source_listing: String,
    },
    /// A program did not link.
    #[error("linking {files}:\n{log}")]
    Link {
        /// Its shaders' files.
        files: String,
        /// The linker's log.
        log: String,
    },
    /// A uniform the program declares and the values do not set, or set with the wrong kind.
    #[error("program {program}: uniform `{name}`: {problem}")]
    Uniform {
        /// The program's name (its shaders' files).
        program: String,
        /// The uniform's GLSL name.
        name: String,
        /// What is wrong.
        problem: String,
    },
    /// glGetError or a high-severity KHR_debug message after a pass.
    #[error("pass `{pass}`: GL reported errors: {errors}")]
    Pass {
        /// The pass's name.
        pass: String,
        /// The errors and messages.
        errors: String,
    },
    /// A framebuffer that is not complete.
    #[error("framebuffer `{name}` incomplete: status 0x{status:x}")]
    Framebuffer {
        /// The target's name.
        name: String,
        /// glCheckFramebufferStatus's value.
        status: u32,
    },
    /// A texture, target or viewport larger than the driver allows (or empty).
    #[error(
        "{what} of {width}x{height} is out of range: the driver's GL_MAX_TEXTURE_SIZE, \
         GL_MAX_RENDERBUFFER_SIZE and GL_MAX_VIEWPORT_DIMS allow 1..={max} per side"
    )]
    Size {
        /// What was asked for.
        what: String,
        /// Width asked for, pixels.
        width: usize,
        /// Height asked for, pixels.
        height: usize,
        /// The driver's limit per side, pixels.
        max: usize,
    },
    /// A render target of the image's size that the driver would not make, although its size
    /// is within the GL limits (a driver's limit on one texture's bytes, or its memory).
    #[error(
        "a {width}x{height} RGBA32F render target ({gib:.1} GiB, and its depth-stencil buffer) \
         cannot be made by {renderer}: {why}; GL_MAX_TEXTURE_SIZE ({max}) allows the size, the \
         driver does not — lower image.width × image.height"
    )]
    TargetTooLarge {
        /// Width, pixels.
        width: usize,
        /// Height, pixels.
        height: usize,
        /// The colour texture's bytes, GiB.
        gib: f64,
        /// GL_RENDERER.
        renderer: String,
        /// GL_MAX_TEXTURE_SIZE.
        max: usize,
        /// What the driver reported.
        why: String,
    },
    /// A request the GL layer refuses (a data length that does not match the object), or a GL
    /// object the driver could not create; the message says what.
    #[error("{0}")]
    Invalid(String),
}
