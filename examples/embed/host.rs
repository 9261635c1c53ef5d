//! The host's side of the `embed` example (and of `tests/embedding.rs`): its own EGL context,
//! its own GL objects and its own drawing, through its own `glow`. Nothing here is waterlight's.
//!
//! The context has no window system: EGL's Mesa surfaceless platform, else the first device of
//! `EGL_EXT_platform_device` (a GPU's driver), an OpenGL 3.3 core context made current with no
//! surface (`EGL_KHR_surfaceless_context`). So there is no default framebuffer: the host draws
//! into framebuffers of its own.
#![allow(dead_code)] // the test uses parts the example does not, and the other way round
use std::ffi::c_void;

use glow::HasContext;
use khronos_egl as egl;

const PLATFORM_DEVICE_EXT: egl::Enum = 0x313F;
const PLATFORM_SURFACELESS_MESA: egl::Enum = 0x31DD;

type QueryDevices = unsafe extern "system" fn(egl::Int, *mut *mut c_void, *mut egl::Int) -> u32;

/// The host's GL context and its own glow over it.
pub struct HostGl {
    egl: egl::DynamicInstance<egl::EGL1_5>,
    display: egl::Display,
    context: egl::Context,
    /// The host's GL functions.
    pub gl: glow::Context,
    /// How the display was found.
    pub platform: &'static str,
}

/// A framebuffer of the host's with one RGBA32F colour texture.
pub struct HostFramebuffer {
    pub texture: glow::Texture,
    pub fbo: glow::Framebuffer,
    pub width: usize,
    pub height: usize,
}

impl HostGl {
    /// Makes the context current on this thread; `debug` asks for a debug context.
    pub fn new(debug: bool) -> Result<HostGl, String> {
        // SAFETY: loading the system's libEGL runs its initialisers.
        let egl = unsafe { egl::DynamicInstance::<egl::EGL1_5>::load_required() }
            .map_err(|e| format!("cannot load libEGL.so.1: {e}"))?;
        let client = egl
            .query_string(None, egl::EXTENSIONS)
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        let (platform, native, name) = if client.contains("EGL_MESA_platform_surfaceless") {
            (
                PLATFORM_SURFACELESS_MESA,
                std::ptr::null_mut(),
                "EGL surfaceless platform (Mesa)",
            )
        } else if client.contains("EGL_EXT_platform_device") {
            (
                PLATFORM_DEVICE_EXT,
                first_device(&egl)?,
                "EGL device platform, device 0",
            )
        } else {
            return Err("EGL has neither the surfaceless nor the device platform".into());
        };
        // SAFETY: `native` is EGL_DEFAULT_DISPLAY for the surfaceless platform or an
        // EGLDeviceEXT from eglQueryDevicesEXT for the device platform.
        let display = unsafe { egl.get_platform_display(platform, native, &[egl::ATTRIB_NONE]) }
            .map_err(|e| format!("eglGetPlatformDisplay: {e}"))?;
        egl.initialize(display).map_err(|e| format!("eglInitialize: {e}"))?;
        egl.bind_api(egl::OPENGL_API).map_err(|e| format!("eglBindAPI: {e}"))?;
        // Any config that renders OpenGL (pbuffer: the surfaceless platform has no window
        // configs); it only fixes the context's formats, the host draws into FBOs.
        let wanted = [
            egl::SURFACE_TYPE,
            egl::PBUFFER_BIT,
            egl::RENDERABLE_TYPE,
            egl::OPENGL_BIT,
            egl::NONE,
        ];
        let config = egl
            .choose_first_config(display, &wanted)
            .map_err(|e| format!("eglChooseConfig: {e}"))?
            .ok_or("no OpenGL pbuffer config")?;
        let mut attributes = vec![
            egl::CONTEXT_MAJOR_VERSION,
            3,
            egl::CONTEXT_MINOR_VERSION,
            3,
            egl::CONTEXT_OPENGL_PROFILE_MASK,
            egl::CONTEXT_OPENGL_CORE_PROFILE_BIT,
        ];
        if debug {
            attributes.extend([egl::CONTEXT_OPENGL_DEBUG, egl::TRUE as egl::Int]);
        }
        attributes.push(egl::NONE);
        let context = egl
            .create_context(display, config, None, &attributes)
            .map_err(|e| format!("eglCreateContext (OpenGL 3.3 core): {e}"))?;
        egl.make_current(display, None, None, Some(context))
            .map_err(|e| format!("eglMakeCurrent (no surface): {e}"))?;
        // SAFETY: the context was just made current on this thread; eglGetProcAddress returns
        // its entry points.
        let gl = unsafe {
            glow::Context::from_loader_function(|n| {
                egl.get_proc_address(n).map_or(std::ptr::null(), |f| f as *const c_void)
            })
        };
        Ok(HostGl {
            egl,
            display,
            context,
            gl,
            platform: name,
        })
    }

    /// The host's GL loader: entry point name → address (null when missing), for
    /// `waterlight::gl::Context::from_loader`.
    pub fn get_proc_address(&self, name: &str) -> *const c_void {
        self.egl
            .get_proc_address(name)
            .map_or(std::ptr::null(), |f| f as *const c_void)
    }

    /// A framebuffer with a `width` × `height` RGBA32F texture, cleared to 0 and left bound.
    pub fn rgba32f_framebuffer(&self, width: usize, height: usize) -> Result<HostFramebuffer, String> {
        let gl = &self.gl;
        // SAFETY: the host's own objects on its current context.
        unsafe {
            let texture = gl.create_texture()?;
            gl.bind_texture(glow::TEXTURE_2D, Some(texture));
            gl.tex_image_2d(
                glow::TEXTURE_2D,
                0,
                glow::RGBA32F as i32,
                width as i32,
                height as i32,
                0,
                glow::RGBA,
                glow::FLOAT,
                glow::PixelUnpackData::Slice(None),
            );
            gl.tex_parameter_i32(glow::TEXTURE_2D, glow::TEXTURE_MIN_FILTER, glow::NEAREST as i32);
            let fbo = gl.create_framebuffer()?;
            gl.bind_framebuffer(glow::FRAMEBUFFER, Some(fbo));
            gl.framebuffer_texture_2d(
                glow::FRAMEBUFFER,
                glow::COLOR_ATTACHMENT0,
                glow::TEXTURE_2D,
                Some(texture),
                0,
            );
            if gl.check_framebuffer_status(glow::FRAMEBUFFER) != glow::FRAMEBUFFER_COMPLETE {
                return Err("the host's framebuffer is incomplete".into());
            }
            gl.viewport(0, 0, width as i32, height as i32);
            gl.clear_color(0.0, 0.0, 0.0, 0.0);
            gl.clear(glow::COLOR_BUFFER_BIT);
            self.check("making the host's framebuffer")?;
            Ok(HostFramebuffer {
                texture,
                fbo,
                width,
                height,
            })
        }
    }

    /// Draws an opaque quad of `colour` (RGBA, linear) filling `rect` = [x, y, width, height]
    /// (pixels from the lower left) of `target`, with a program and vertex array of the
    /// host's own. It sets what it needs and relies on the rest being GL's initial state,
    /// which is what waterlight leaves.
    pub fn draw_quad(&self, target: &HostFramebuffer, rect: [i32; 4], colour: [f32; 4]) -> Result<(), String> {
        const VERTEX: &str = "#version 330 core
            // The quad is the viewport: corners from the vertex index, a triangle strip.
            void main() {
                vec2 corner = vec2(float(gl_VertexID & 1), float(gl_VertexID >> 1));
                gl_Position = vec4(corner * 2.0 - 1.0, 0.0, 1.0);
            }";
        const FRAGMENT: &str = "#version 330 core
            uniform vec4 colour;
            out vec4 fragment;
            void main() { fragment = colour; }";
        let gl = &self.gl;
        // SAFETY: the host's own objects on its current context.
        unsafe {
            let program = gl.create_program()?;
            for (kind, text) in [(glow::VERTEX_SHADER, VERTEX), (glow::FRAGMENT_SHADER, FRAGMENT)] {
                let shader = gl.create_shader(kind)?;
                gl.shader_source(shader, text);
                gl.compile_shader(shader);
                if !gl.get_shader_compile_status(shader) {
                    return Err(gl.get_shader_info_log(shader));
                }
                gl.attach_shader(program, shader);
                gl.delete_shader(shader);
            }
            gl.link_program(program);
            if !gl.get_program_link_status(program) {
                return Err(gl.get_program_info_log(program));
            }
            let vao = gl.create_vertex_array()?;
            gl.bind_framebuffer(glow::FRAMEBUFFER, Some(target.fbo));
            let [x, y, w, h] = rect;
            gl.viewport(x, y, w, h);
            gl.use_program(Some(program));
            gl.uniform_4_f32_slice(gl.get_uniform_location(program, "colour").as_ref(), &colour);
            gl.bind_vertex_array(Some(vao));
            gl.draw_arrays(glow::TRIANGLE_STRIP, 0, 4);
            gl.bind_vertex_array(None);
            gl.use_program(None);
            gl.delete_vertex_array(vao);
            gl.delete_program(program);
            self.check("drawing the host's quad")
        }
    }

    /// Reads `target`'s texture back, RGBA f32, row 0 at the bottom.
    pub fn read_rgba(&self, target: &HostFramebuffer) -> Result<Vec<f32>, String> {
        let mut out = vec![0f32; target.width * target.height * 4];
        let gl = &self.gl;
        // SAFETY: `out` holds width × height RGBA floats; PACK_ALIGNMENT 4 fits f32 rows.
        unsafe {
            gl.bind_framebuffer(glow::READ_FRAMEBUFFER, Some(target.fbo));
            gl.read_buffer(glow::COLOR_ATTACHMENT0);
            gl.pixel_store_i32(glow::PACK_ALIGNMENT, 4);
            let bytes = std::slice::from_raw_parts_mut(out.as_mut_ptr() as *mut u8, out.len() * 4);
            gl.read_pixels(
                0,
                0,
                target.width as i32,
                target.height as i32,
                glow::RGBA,
                glow::FLOAT,
                glow::PixelPackData::Slice(Some(bytes)),
            );
        }
        self.check("reading the host's texture")?;
        Ok(out)
    }

    /// The host's own error check.
    pub fn check(&self, what: &str) -> Result<(), String> {
        // SAFETY: glGetError has no preconditions.
        match unsafe { self.gl.get_error() } {
            glow::NO_ERROR => Ok(()),
            e => Err(format!("{what}: glGetError 0x{e:04x}")),
        }
    }
}

impl Drop for HostGl {
    /// Destroys the context. EGL displays are per process: the display stays initialised for
    /// other threads' contexts (the process's exit ends it).
    fn drop(&mut self) {
        let _ = self.egl.make_current(self.display, None, None, None);
        let _ = self.egl.destroy_context(self.display, self.context);
        let _ = self.egl.release_thread();
    }
}

/// The first EGL device (`EGL_EXT_device_enumeration`).
fn first_device(egl: &egl::DynamicInstance<egl::EGL1_5>) -> Result<*mut c_void, String> {
    let f = egl
        .get_proc_address("eglQueryDevicesEXT")
        .ok_or("eglQueryDevicesEXT missing")?;
    // SAFETY: the address of eglQueryDevicesEXT, whose signature the extension fixes.
    let query = unsafe { std::mem::transmute::<extern "system" fn(), QueryDevices>(f) };
    let mut device = std::ptr::null_mut();
    let mut n = 0;
    // SAFETY: room for one device handle.
    if unsafe { query(1, &mut device, &mut n) } == 0 || n < 1 {
        return Err("eglQueryDevicesEXT found no device".into());
    }
    Ok(device)
}
