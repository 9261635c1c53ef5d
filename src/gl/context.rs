//! The GL context: backend selection or adoption of the host's, GL info, the pass trace and
//! error checks.
use std::cell::RefCell;
use std::ffi::c_void;
use std::rc::Rc;
use std::sync::{Arc, Mutex};

use glow::HasContext;
use serde::Serialize;

use super::egl::EglContext;
use super::osmesa::OsMesaContext;
use super::GlError;

/// Which backend the user asked for (`--backend`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, clap::ValueEnum, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum BackendChoice {
    /// EGL, then OSMesa.
    #[default]
    Auto,
    /// EGL only (`EGL_EXT_platform_device`, then `EGL_MESA_platform_surfaceless`).
    Egl,
    /// OSMesa only (`libOSMesa.so.8`, the legacy backend).
    Osmesa,
}

/// Which OpenGL profile the passes run on (`--profile`): the same GLSL sources on both, with
/// the version line and precision qualifiers added where shaders are compiled
/// ([`Profile::adapt`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, clap::ValueEnum, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Profile {
    /// Desktop OpenGL 3.3 or newer, core profile (EGL or OSMesa): `#version 330 core`.
    #[default]
    Core33,
    /// OpenGL ES 3.0 or newer through EGL (`EGL_OPENGL_ES_API`): `#version 300 es`, with
    /// `EXT_color_buffer_float`, `EXT_float_blend` and `OES_texture_float_linear` required
    /// ([`Profile::required_extensions`]).
    Es30,
}

impl Profile {
    /// Its name on the command line and in the pass trace (`core33`, `es30`).
    pub fn name(self) -> &'static str {
        match self {
            Profile::Core33 => "core33",
            Profile::Es30 => "es30",
        }
    }

    /// The GL extensions the passes need on this profile, each with what needs it. Desktop
    /// GL 3.3 has all of them in core; ES 3.0 needs `EXT_color_buffer_float` (rendering to
    /// RGBA32F/R32F and reading them back as floats), `EXT_float_blend` (additive and
    /// multiplicative blending into them: the accumulation) and `OES_texture_float_linear`
    /// (the sky texture and §4's phase-function table are RGBA32F sampled bilinearly).
    pub fn required_extensions(self) -> &'static [(&'static str, &'static str)] {
        match self {
            Profile::Core33 => &[],
            Profile::Es30 => &[
                (
                    "GL_EXT_color_buffer_float",
                    "float render targets (RGBA32F, R32F) and their read-back",
                ),
                ("GL_EXT_float_blend", "blending into float targets (accumulation)"),
                (
                    "GL_OES_texture_float_linear",
                    "bilinear filtering of RGBA32F tables (sky, light under water)",
                ),
            ],
        }
    }

    /// A shader's text for this profile: core33 keeps it as written (`#version 330 core`);
    /// es30 replaces that first line with `#version 300 es` and the precision qualifiers ES
    /// needs (`highp` float, int and sampler2D: desktop GL computes at 32-bit float, and so do
    /// the passes on ES).
    pub fn adapt(self, text: &str) -> String {
        match self {
            Profile::Core33 => text.to_string(),
            Profile::Es30 => {
                let (first, rest) = text.split_once('\n').unwrap_or((text, ""));
                if first.trim() == "#version 330 core" {
                    format!("#version 300 es\n{ES_PRECISION}\n{rest}")
                } else {
                    text.to_string()
                }
            }
        }
    }
}

/// The default precisions every shader gets on ES (GLSL ES 3.00 §4.5.4: fragment shaders have
/// no default float precision, and sampler2D defaults to lowp).
const ES_PRECISION: &str = "precision highp float; precision highp int; precision highp sampler2D;";

/// Which backend is in use.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum BackendKind {
    /// A headless EGL context of waterlight's own.
    Egl,
    /// An OSMesa context of waterlight's own.
    Osmesa,
    /// A context the host made, adopted with [`Context::from_loader`].
    Host,
}

enum Platform {
    Egl(Box<EglContext>),
    OsMesa(OsMesaContext),
    /// The host's context ([`Context::from_loader`]): nothing of it is destroyed here.
    Host(HostContext),
}

/// What waterlight keeps of an adopted context.
struct HostContext {
    /// `glClipControl` (GL 4.5), to put the clip control at its initial values on entry.
    clip_control: Option<super::guest::ClipControl>,
    /// With KHR_debug: whether `DEBUG_OUTPUT` and `DEBUG_OUTPUT_SYNCHRONOUS` were enabled
    /// before waterlight, restored when the `Context` drops.
    debug_before: Option<[(u32, bool); 2]>,
}

/// Debug builds, and any build with WATERLIGHT_GL_DEBUG set (ci/test.sh sets it for the
/// release-mode tests), ask for a debug context and check KHR_debug after every pass.
fn wants_debug() -> bool {
    cfg!(debug_assertions) || std::env::var_os("WATERLIGHT_GL_DEBUG").is_some()
}

/// Turns on synchronous KHR_debug output into a vector that [`Context::check_errors`] drains.
fn debug_output(gl: &mut glow::Context) -> Arc<Mutex<Vec<String>>> {
    let sink = Arc::new(Mutex::new(Vec::new()));
    let s2 = Arc::clone(&sink);
    // SAFETY: synchronous debug output calls back on this thread during GL calls; the closure
    // only pushes to a mutex-guarded vector.
    unsafe {
        gl.enable(glow::DEBUG_OUTPUT);
        gl.enable(glow::DEBUG_OUTPUT_SYNCHRONOUS);
        gl.debug_message_control(glow::DONT_CARE, glow::DONT_CARE, glow::DONT_CARE, &[], true);
        gl.debug_message_callback(move |source, kind, id, severity, msg| {
            // Keep errors and performance/portability warnings; drop notifications.
            if severity != glow::DEBUG_SEVERITY_NOTIFICATION {
                if let Ok(mut v) = s2.lock() {
                    v.push(format!(
                        "[source 0x{source:x} type 0x{kind:x} id {id} severity 0x{severity:x}] {msg}"
                    ));
                }
            }
        });
    }
    sink
}

/// What the context is: backend, renderer, version and limits (`waterlight info`).
#[derive(Clone, Debug, Serialize)]
pub struct GlInfo {
    /// The backend in use.
    pub backend: BackendKind,
    /// The profile the passes run on.
    pub profile: Profile,
    /// The extensions the passes need on this profile (all present: checked at creation).
    pub extensions_needed: Vec<String>,
    /// The EGL display or OSMesa library it runs on, in words.
    pub display: String,
    /// GL_VENDOR.
    pub vendor: String,
    /// GL_RENDERER (`llvmpipe …` on Mesa's software rasteriser).
    pub renderer: String,
    /// GL_VERSION.
    pub version: String,
    /// GL_SHADING_LANGUAGE_VERSION.
    pub glsl_version: String,
    /// GL_MAX_TEXTURE_SIZE, texels.
    pub max_texture_size: i32,
    /// GL_MAX_RENDERBUFFER_SIZE, pixels.
    pub max_renderbuffer_size: i32,
    /// GL_MAX_VIEWPORT_DIMS, pixels.
    pub max_viewport: [i32; 2],
    /// GL_MAX_COLOR_ATTACHMENTS.
    pub max_color_attachments: i32,
    /// GL_MAX_DRAW_BUFFERS.
    pub max_draw_buffers: i32,
    /// Whether the context reports through KHR_debug (a debug context).
    pub khr_debug: bool,
    /// Pipeline-statistics queries (GL 4.6 or ARB_pipeline_statistics_query): the benchmark's
    /// per-pass counts.
    pub pipeline_statistics: bool,
}

/// One OpenGL context, current on the thread that made it: a headless one of waterlight's
/// ([`Context::new`]), which owns the display/library (dropped last, after every GL object
/// holding the `Rc<glow::Context>` is gone), or the host's ([`Context::from_loader`]).
pub struct Context {
    gl: Rc<glow::Context>,
    info: GlInfo,
    trace: RefCell<Option<Vec<String>>>,
    pass_count: RefCell<usize>,
    programs_linked: std::cell::Cell<usize>,
    counting: std::cell::Cell<bool>,
    profiling: std::cell::Cell<bool>,
    /// Inside [`Context::as_guest`].
    guest: std::cell::Cell<bool>,
    debug_messages: Option<Arc<Mutex<Vec<String>>>>,
    // Declared last: dropped after `gl`.
    _platform: Platform,
}

impl Context {
    /// Opens a headless desktop GL 3.3+ core context ([`Profile::Core33`]). `Auto` tries EGL,
    /// then OSMesa; with neither, the error names the Debian packages to install. Debug builds
    /// (or WATERLIGHT_GL_DEBUG=1) ask for a KHR_debug context.
    pub fn new(choice: BackendChoice) -> Result<Context, GlError> {
        Context::new_with(choice, Profile::Core33)
    }

    /// Opens a headless context of `profile`. [`Profile::Es30`] is EGL only (`Auto` means
    /// EGL there; OSMesa makes desktop GL contexts only and is refused), and is refused with
    /// the name of the first missing extension of [`Profile::required_extensions`]: nothing
    /// falls back to RGBA16F.
    pub fn new_with(choice: BackendChoice, profile: Profile) -> Result<Context, GlError> {
        let debug = wants_debug();
        let es = profile == Profile::Es30;
        let platform = match choice {
            BackendChoice::Osmesa if es => {
                return Err(GlError::OsMesa(
                    "OSMesa makes desktop OpenGL contexts only; --profile es30 (OpenGL ES 3.0) needs the EGL \
                     backend (--backend egl)"
                        .into(),
                ))
            }
            BackendChoice::Egl => Platform::Egl(Box::new(EglContext::new(debug, es)?)),
            BackendChoice::Auto if es => Platform::Egl(Box::new(EglContext::new(debug, es)?)),
            BackendChoice::Osmesa => Platform::OsMesa(OsMesaContext::new()?),
            BackendChoice::Auto => match EglContext::new(debug, es) {
                Ok(e) => Platform::Egl(Box::new(e)),
                Err(egl_err) => match OsMesaContext::new() {
                    Ok(o) => {
                        log::warn!("EGL unavailable ({egl_err}); using OSMesa");
                        Platform::OsMesa(o)
                    }
                    Err(os_err) => {
                        return Err(GlError::NoBackend {
                            egl: egl_err.to_string(),
                            osmesa: os_err.to_string(),
                        })
                    }
                },
            },
        };
        // SAFETY: the platform context was just made current on this thread; the loader
        // returns entry points of that context.
        let (gl, backend, display) = unsafe {
            match &platform {
                Platform::Egl(e) => (
                    glow::Context::from_loader_function_cstr(|n| e.get_proc_address(n)),
                    BackendKind::Egl,
                    e.description.clone(),
                ),
                Platform::OsMesa(o) => (
                    glow::Context::from_loader_function_cstr(|n| o.get_proc_address(n)),
                    BackendKind::Osmesa,
                    o.description.clone(),
                ),
                Platform::Host(_) => unreachable!("Context::new makes a context of its own"),
            }
        };
        Context::over(gl, platform, (backend, display, profile), debug)
    }

    /// Adopts the OpenGL context the host made and made current on this thread, through the
    /// host's loader (`eglGetProcAddress`, `glfwGetProcAddress`, `SDL_GL_GetProcAddress`, …:
    /// GL entry point name → address, null when missing). The host keeps its context, surface
    /// and objects; dropping the `Context` (and waterlight's pipelines, sinks and objects,
    /// which each delete only their own GL objects) leaves them alone.
    ///
    /// Requires desktop OpenGL 3.3 or newer, core or compatibility profile (refused otherwise,
    /// with the `GL_VERSION` found). Debug builds (or WATERLIGHT_GL_DEBUG=1), on a context with
    /// KHR_debug, check the debug messages after every pass as [`Context::new`] does: that
    /// enables `DEBUG_OUTPUT(_SYNCHRONOUS)` and installs waterlight's message callback in place
    /// of the host's (dropping the `Context` disables what it enabled; the host reinstalls its
    /// own callback). Every pipeline call leaves the state described in [`super::guest`]
    /// ([`Context::as_guest`]).
    ///
    /// # Safety
    /// `loader` returns entry points of the context current on this thread; that context stays
    /// current on this thread whenever waterlight is used with this `Context` (building,
    /// drawing, and dropping any of its objects).
    pub unsafe fn from_loader(mut loader: impl FnMut(&str) -> *const c_void) -> Result<Context, GlError> {
        // SAFETY: the caller's promise: the loader's entry points are the current context's.
        let version = unsafe { super::guest::check_version(&mut loader)? };
        let clip_control = if version >= (4, 5) {
            let f = loader("glClipControl");
            // SAFETY: glClipControl of the current context (GL 4.5), whose signature GL fixes.
            (!f.is_null()).then(|| unsafe { std::mem::transmute::<*const c_void, super::guest::ClipControl>(f) })
        } else {
            None
        };
        // SAFETY: as above; GL_VERSION was checked to be readable.
        let gl = unsafe { glow::Context::from_loader_function(loader) };
        // SAFETY: plain queries on the current context (KHR_debug's enables exist with it).
        let debug_before = unsafe {
            let khr = gl.supported_extensions().contains("GL_KHR_debug") || version >= (4, 3);
            khr.then(|| [glow::DEBUG_OUTPUT, glow::DEBUG_OUTPUT_SYNCHRONOUS].map(|cap| (cap, gl.is_enabled(cap))))
        };
        let platform = Platform::Host(HostContext {
            clip_control,
            debug_before,
        });
        let display = "the host's context (adopted through its loader)".to_string();
        Context::over(
            gl,
            platform,
            (BackendKind::Host, display, Profile::Core33),
            wants_debug(),
        )
    }

    /// The context over `gl`: its info, and KHR_debug checking when `debug` and the context has it.
    fn over(
        gl: glow::Context,
        platform: Platform,
        (backend, display, profile): (BackendKind, String, Profile),
        debug: bool,
    ) -> Result<Context, GlError> {
        let mut gl = gl;
        if profile == Profile::Es30 {
            if !gl.version().is_embedded || gl.version().major < 3 {
                return Err(GlError::Invalid(format!(
                    "--profile es30: the context is not OpenGL ES 3.0 or newer (GL_VERSION {:?})",
                    gl.version()
                )));
            }
            for (ext, why) in profile.required_extensions() {
                if !gl.supported_extensions().contains(*ext) {
                    return Err(GlError::Invalid(format!(
                        "--profile es30: the OpenGL ES context lacks {ext} (needed for {why}); RGBA16F is never \
                         substituted (its accumulation drifts)"
                    )));
                }
            }
        }
        let khr_debug = gl.supported_extensions().contains("GL_KHR_debug")
            || gl.version().major > 4
            || (gl.version().major == 4 && gl.version().minor >= 3);
        let pipeline_statistics = gl.supported_extensions().contains("GL_ARB_pipeline_statistics_query")
            || gl.version().major > 4
            || (gl.version().major == 4 && gl.version().minor >= 6);
        // SAFETY: plain queries on the current context.
        let info = unsafe {
            let mut vp = [0i32; 2];
            gl.get_parameter_i32_slice(glow::MAX_VIEWPORT_DIMS, &mut vp);
            GlInfo {
                backend,
                profile,
                extensions_needed: profile
                    .required_extensions()
                    .iter()
                    .map(|(e, _)| e.to_string())
                    .collect(),
                display,
                vendor: gl.get_parameter_string(glow::VENDOR),
                renderer: gl.get_parameter_string(glow::RENDERER),
                version: gl.get_parameter_string(glow::VERSION),
                glsl_version: gl.get_parameter_string(glow::SHADING_LANGUAGE_VERSION),
                max_texture_size: gl.get_parameter_i32(glow::MAX_TEXTURE_SIZE),
                max_renderbuffer_size: gl.get_parameter_i32(glow::MAX_RENDERBUFFER_SIZE),
                max_viewport: vp,
                max_color_attachments: gl.get_parameter_i32(glow::MAX_COLOR_ATTACHMENTS),
                max_draw_buffers: gl.get_parameter_i32(glow::MAX_DRAW_BUFFERS),
                khr_debug,
                pipeline_statistics,
            }
        };
        let debug_messages = (debug && khr_debug).then(|| debug_output(&mut gl));
        log::info!(
            "GL: {} | {} | {} | {} ({})",
            info.renderer,
            info.version,
            profile.name(),
            info.display,
            match backend {
                BackendKind::Egl => "egl",
                BackendKind::Osmesa => "osmesa",
                BackendKind::Host => "host",
            }
        );
        let ctx = Context {
            gl: Rc::new(gl),
            info,
            trace: RefCell::new(None),
            pass_count: RefCell::new(0),
            programs_linked: std::cell::Cell::new(0),
            counting: std::cell::Cell::new(false),
            profiling: std::cell::Cell::new(false),
            guest: std::cell::Cell::new(false),
            debug_messages,
            _platform: platform,
        };
        ctx.check_errors("context creation")?;
        Ok(ctx)
    }

    /// Runs `f` (waterlight's GL work: building, drawing, reading back) as a guest in the
    /// context, and leaves the state [`super::guest`] describes: on entry the host's draw and
    /// read framebuffers, viewport and scissor box are saved and the state waterlight relies
    /// on is set; on return (also when `f` failed or panicked) those are restored and the rest
    /// of what waterlight touches is at GL's initial values. [`crate::pipeline::Pipeline`]'s
    /// methods run in it; a host calling lower layers (a section, a pass) wraps them itself.
    /// Nested calls run `f` alone. GL errors the host left pending on entry are an error
    /// (they would otherwise be blamed on waterlight's first pass).
    pub fn as_guest<T, E: From<GlError>>(&self, f: impl FnOnce() -> Result<T, E>) -> Result<T, E> {
        if self.guest.get() {
            return f();
        }
        self.check_errors("entering waterlight (GL errors the host left pending)")?;
        struct Leave<'a>(&'a Context, super::guest::Saved);
        impl Drop for Leave<'_> {
            fn drop(&mut self) {
                super::guest::leave(&self.0.gl, &self.1);
                self.0.guest.set(false);
            }
        }
        let clip_control = match &self._platform {
            Platform::Host(h) => h.clip_control,
            _ => None,
        };
        let leave = Leave(self, super::guest::enter(&self.gl, clip_control));
        self.guest.set(true);
        let r = f();
        drop(leave);
        let left = self.check_errors("leaving the host's state");
        let v = r?;
        left?;
        Ok(v)
    }

    /// Whether KHR_debug messages are collected and checked after every pass.
    pub fn debug_output(&self) -> bool {
        self.debug_messages.is_some()
    }

    /// How many programs this context has linked so far (a pipeline that takes a new scene
    /// without recompiling leaves it unchanged).
    pub fn programs_linked(&self) -> usize {
        self.programs_linked.get()
    }

    pub(crate) fn count_program(&self) {
        self.programs_linked.set(self.programs_linked.get() + 1);
    }

    /// Backend, renderer, version and limits.
    pub fn info(&self) -> &GlInfo {
        &self.info
    }

    /// The profile the passes run on.
    pub fn profile(&self) -> Profile {
        self.info.profile
    }

    pub(crate) fn gl(&self) -> &Rc<glow::Context> {
        &self.gl
    }

    /// Starts recording every pass (for `--trace-passes`).
    pub fn enable_trace(&self) {
        *self.trace.borrow_mut() = Some(Vec::new());
    }

    /// The recorded pass trace (empty when tracing is off).
    pub fn take_trace(&self) -> Vec<String> {
        self.trace.borrow_mut().as_mut().map(std::mem::take).unwrap_or_default()
    }

    /// Whether passes are being recorded.
    pub(crate) fn tracing(&self) -> bool {
        self.trace.borrow().is_some()
    }

    pub(crate) fn record_trace(&self, make: impl FnOnce(usize) -> String) {
        let n = {
            let mut c = self.pass_count.borrow_mut();
            *c += 1;
            *c
        };
        if let Some(t) = self.trace.borrow_mut().as_mut() {
            t.push(make(n));
        }
    }

    /// Checks `glGetError` (always) and KHR_debug messages (debug/test builds).
    pub fn check_errors(&self, what: &str) -> Result<(), GlError> {
        let mut errors = Vec::new();
        for _ in 0..16 {
            // SAFETY: glGetError has no preconditions.
            let e = unsafe { self.gl.get_error() };
            if e == glow::NO_ERROR {
                break;
            }
            errors.push(format!("glGetError 0x{e:04x}"));
        }
        if let Some(sink) = &self.debug_messages {
            if let Ok(mut v) = sink.lock() {
                for m in v.drain(..) {
                    // DEBUG_TYPE_ERROR (0x824c) or DEBUG_SEVERITY_HIGH (0x9146) fail the pass;
                    // the rest (performance, portability) are logged.
                    if m.contains("type 0x824c") || m.contains("severity 0x9146") {
                        errors.push(m);
                    } else {
                        log::debug!("{what}: GL debug: {m}");
                    }
                }
            }
        }
        if errors.is_empty() {
            Ok(())
        } else {
            Err(GlError::Pass {
                pass: what.to_string(),
                errors: errors.join("; "),
            })
        }
    }

    /// Waits for all GL work (for timing passes).
    pub fn finish(&self) {
        // SAFETY: glFinish has no preconditions.
        unsafe { self.gl.finish() }
    }
}

impl Drop for Context {
    /// An adopted context gets back its `DEBUG_OUTPUT` enables (waterlight's callback goes
    /// with the last of its objects).
    fn drop(&mut self) {
        if let (Platform::Host(h), Some(_)) = (&self._platform, &self.debug_messages) {
            for (cap, on) in h.debug_before.into_iter().flatten() {
                // SAFETY: KHR_debug's enables, present (checked at adoption), on the host's
                // context, current by the caller's promise.
                unsafe {
                    if on {
                        self.gl.enable(cap);
                    } else {
                        self.gl.disable(cap);
                    }
                }
            }
        }
    }
}

/// What the GL pipeline did for some work (`ARB_pipeline_statistics_query`, core in GL 4.6,
/// an extension on llvmpipe's 4.5), for reading a pass's time against the rasteriser's
/// throughput (README, "Speed").
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct PipelineCounts {
    /// Vertex-shader invocations.
    pub vertices: u64,
    /// Primitives entering the clipper (before face culling).
    pub primitives: u64,
    /// Fragment-shader invocations: llvmpipe shades whole 4 × 4 pixel blocks, so a block a
    /// triangle touches counts 16 (tests/gl_layer.rs measures it).
    pub fragments: u64,
}

impl std::ops::Add for PipelineCounts {
    type Output = PipelineCounts;
    fn add(self, o: PipelineCounts) -> PipelineCounts {
        PipelineCounts {
            vertices: self.vertices + o.vertices,
            primitives: self.primitives + o.primitives,
            fragments: self.fragments + o.fragments,
        }
    }
}

impl Context {
    /// Whether [`Context::pipeline_counts`] counts (off by default: llvmpipe runs ~10% slower
    /// with the queries active, so the benchmark counts in its warm-up frame and times the
    /// others without them).
    pub fn set_counting(&self, on: bool) {
        self.counting.set(on);
    }

    /// Whether [`Context::pipeline_counts`] counts ([`Context::set_counting`]).
    pub fn counting(&self) -> bool {
        self.counting.get()
    }

    /// Whether frames are profiled pass by pass (off by default): each pass timed to its end
    /// (glFinish after it) and CPU work run in line between the GL passes, so that the times
    /// add up to the frame. Off, a frame waits for the GL only where it reads a result back,
    /// and a pipeline may run its CPU work on another core while the GL renders (the frame is
    /// faster, its passes overlap and are not timed). The images are the same either way.
    pub fn set_profiling(&self, on: bool) {
        self.profiling.set(on);
    }

    /// Whether the context profiles ([`Context::set_profiling`]).
    pub fn profiling(&self) -> bool {
        self.profiling.get()
    }

    /// Runs `f` inside pipeline-statistics queries (waiting for their results, as glFinish
    /// would) when counting is on ([`Context::set_counting`]); None when it is off or the
    /// driver does not support them.
    pub fn pipeline_counts<T, E>(&self, f: impl FnOnce() -> Result<T, E>) -> Result<(T, Option<PipelineCounts>), E> {
        // GL_VERTEX_SHADER_INVOCATIONS, GL_CLIPPING_INPUT_PRIMITIVES, GL_FRAGMENT_SHADER_INVOCATIONS.
        const TARGETS: [u32; 3] = [0x82F0, 0x82F6, 0x82F4];
        let gl = &self.gl;
        if !self.info.pipeline_statistics || !self.counting.get() {
            return Ok((f()?, None));
        }
        // SAFETY: one query a target, created, begun and (below) ended on this context, with
        // the targets supported (checked at creation).
        let qs: Vec<glow::Query> = unsafe {
            TARGETS
                .iter()
                .filter_map(|&t| {
                    let q = gl.create_query().ok()?;
                    gl.begin_query(t, q);
                    Some(q)
                })
                .collect()
        };
        let r = f();
        // SAFETY: the queries begun above, ended once (also when `f` failed, so the targets
        // are free for the next pass) and deleted after their results.
        let all = qs.len() == TARGETS.len();
        let counts = unsafe {
            for (&t, _) in TARGETS.iter().zip(&qs) {
                gl.end_query(t);
            }
            let c: Vec<u64> = qs
                .iter()
                .map(|&q| {
                    let mut n = 0u64;
                    if r.is_ok() && all {
                        // 64-bit results (a pass can shade over 2³² lanes): with no buffer
                        // bound to GL_QUERY_BUFFER (none is, ever, here) glGetQueryObjectui64v
                        // takes a client pointer, which glow passes as its `offset`.
                        gl.get_query_parameter_u64_with_offset(q, glow::QUERY_RESULT, &mut n as *mut u64 as usize);
                    }
                    gl.delete_query(q);
                    n
                })
                .collect();
            (r.is_ok() && all).then(|| PipelineCounts {
                vertices: c[0],
                primitives: c[1],
                fragments: c[2],
            })
        };
        Ok((r?, counts))
    }
}
