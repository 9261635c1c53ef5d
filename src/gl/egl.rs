//! The EGL backend: a headless OpenGL core context (or, for `--profile es30`, an OpenGL ES
//! 3.0 context through `EGL_OPENGL_ES_API`) with no window system.
//!
//! Display selection, in order (each tried until one initialises and gives a GL context):
//! 1. `EGL_EXT_platform_device`: every device from `eglQueryDevicesEXT`, hardware devices first
//!    (an NVIDIA GPU through glvnd, a DRM device), then Mesa's software device
//!    (`EGL_MESA_device_software`, llvmpipe);
//! 2. `EGL_MESA_platform_surfaceless`.
//!
//! Plain `eglGetDisplay(EGL_DEFAULT_DISPLAY)` is never used: on Mesa it tries X11 and fails.
//! The context is made current with no surface (`EGL_KHR_surfaceless_context`); everything is
//! rendered into FBOs.
use std::collections::HashMap;
use std::ffi::{c_void, CStr};
use std::sync::Mutex;

use khronos_egl as egl;

use super::GlError;

type Egl = egl::DynamicInstance<egl::EGL1_5>;

const PLATFORM_DEVICE_EXT: egl::Enum = 0x313F;
const PLATFORM_SURFACELESS_MESA: egl::Enum = 0x31DD;
const EXTENSIONS: egl::Int = 0x3055;
const DRM_DEVICE_FILE_EXT: egl::Int = 0x3233;

type QueryDevices = unsafe extern "system" fn(egl::Int, *mut *mut c_void, *mut egl::Int) -> u32;
type QueryDeviceString = unsafe extern "system" fn(*mut c_void, egl::Int) -> *const i8;

/// EGL displays are process-wide and not reference counted: count our users so that dropping
/// one context never terminates a display another thread still renders on.
static DISPLAY_USERS: Mutex<Option<HashMap<usize, usize>>> = Mutex::new(None);

fn display_acquire(d: egl::Display) {
    let mut g = DISPLAY_USERS.lock().unwrap_or_else(|e| e.into_inner());
    *g.get_or_insert_with(HashMap::new)
        .entry(d.as_ptr() as usize)
        .or_insert(0) += 1;
}

/// Returns true when the caller was the last user.
fn display_release(d: egl::Display) -> bool {
    let mut g = DISPLAY_USERS.lock().unwrap_or_else(|e| e.into_inner());
    let map = g.get_or_insert_with(HashMap::new);
    let key = d.as_ptr() as usize;
    match map.get_mut(&key) {
        Some(n) if *n > 1 => {
            *n -= 1;
            false
        }
        _ => {
            map.remove(&key);
            true
        }
    }
}

/// An owning EGL display + context, current on the creating thread.
pub struct EglContext {
    egl: Egl,
    display: egl::Display,
    context: egl::Context,
    /// How the display was found, e.g. "EGL device platform (software: llvmpipe)".
    pub description: String,
}

impl EglContext {
    /// Loads `libEGL.so.1`, picks a display (see the module docs) and creates an OpenGL core
    /// context, 4.5 if offered, else 3.3, or with `es` an OpenGL ES context of version 3.0 or
    /// newer (`EGL_OPENGL_ES_API`, an `EGL_OPENGL_ES3_BIT` config; Mesa gives its newest ES,
    /// 3.2, which runs every ES 3.0 program unchanged); `debug` asks for a debug context
    /// (KHR_debug output).
    pub fn new(debug: bool, es: bool) -> Result<EglContext, GlError> {
        // SAFETY: loading libEGL runs its initialisers; the library is the system's EGL (glvnd).
        let egl = unsafe { Egl::load_required() }
            .map_err(|e| GlError::Egl(format!("cannot load libEGL.so.1 (EGL 1.5): {e}")))?;
        let client_ext = egl
            .query_string(None, egl::EXTENSIONS)
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        let mut tried = Vec::new();
        let mut candidates: Vec<(String, egl::Enum, *mut c_void)> = Vec::new();
        if client_ext.contains("EGL_EXT_platform_device") {
            match enumerate_devices(&egl) {
                Ok(devs) => candidates.extend(devs.into_iter().map(|(name, ptr)| (name, PLATFORM_DEVICE_EXT, ptr))),
                Err(e) => tried.push(e),
            }
        } else {
            tried.push("EGL_EXT_platform_device not offered".into());
        }
        if client_ext.contains("EGL_MESA_platform_surfaceless") {
            candidates.push((
                "EGL surfaceless platform (Mesa)".into(),
                PLATFORM_SURFACELESS_MESA,
                std::ptr::null_mut(),
            ));
        } else {
            tried.push("EGL_MESA_platform_surfaceless not offered".into());
        }
        for (name, platform, native) in candidates {
            match open_display(&egl, platform, native, debug, es) {
                Ok((display, context)) => {
                    return Ok(EglContext {
                        egl,
                        display,
                        context,
                        description: name,
                    })
                }
                Err(e) => tried.push(format!("{name}: {e}")),
            }
        }
        Err(GlError::Egl(format!("no usable EGL display ({})", tried.join("; "))))
    }

    /// Resolves a GL or EGL entry point.
    pub fn get_proc_address(&self, name: &CStr) -> *const c_void {
        match name.to_str().ok().and_then(|n| self.egl.get_proc_address(n)) {
            Some(f) => f as *const c_void,
            None => std::ptr::null(),
        }
    }

    /// Makes this context current on the calling thread again.
    pub fn make_current(&self) -> Result<(), GlError> {
        self.egl
            .make_current(self.display, None, None, Some(self.context))
            .map_err(|e| GlError::Egl(format!("eglMakeCurrent: {e}")))
    }
}

impl Drop for EglContext {
    fn drop(&mut self) {
        let _ = self.egl.make_current(self.display, None, None, None);
        let _ = self.egl.destroy_context(self.display, self.context);
        if display_release(self.display) {
            let _ = self.egl.terminate(self.display);
        }
        let _ = self.egl.release_thread();
    }
}

/// Lists EGL devices, hardware ones first, each with a readable name.
fn enumerate_devices(egl: &Egl) -> Result<Vec<(String, *mut c_void)>, String> {
    let qd = egl
        .get_proc_address("eglQueryDevicesEXT")
        .ok_or("eglQueryDevicesEXT missing")?;
    let qs = egl
        .get_proc_address("eglQueryDeviceStringEXT")
        .ok_or("eglQueryDeviceStringEXT missing")?;
    // SAFETY: the pointers come from eglGetProcAddress for these exact names, whose signatures
    // are fixed by EGL_EXT_device_enumeration and EGL_EXT_device_query.
    let (qd, qs): (QueryDevices, QueryDeviceString) = unsafe {
        (
            std::mem::transmute::<extern "system" fn(), QueryDevices>(qd),
            std::mem::transmute::<extern "system" fn(), QueryDeviceString>(qs),
        )
    };
    let mut n: egl::Int = 0;
    // SAFETY: a null array with max 0 asks only for the count.
    if unsafe { qd(0, std::ptr::null_mut(), &mut n) } == 0 || n <= 0 {
        return Err("eglQueryDevicesEXT found no device".into());
    }
    let mut devs = vec![std::ptr::null_mut(); n as usize];
    // SAFETY: `devs` holds room for `n` device handles.
    if unsafe { qd(n, devs.as_mut_ptr(), &mut n) } == 0 {
        return Err("eglQueryDevicesEXT failed".into());
    }
    devs.truncate(n.max(0) as usize);
    let query = |d: *mut c_void, what: egl::Int| -> String {
        // SAFETY: `d` is a device handle returned above; the result is a static string or null.
        let p = unsafe { qs(d, what) };
        if p.is_null() {
            String::new()
        } else {
            // SAFETY: non-null results are NUL-terminated strings owned by EGL.
            unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
        }
    };
    let mut out: Vec<(bool, String, *mut c_void)> = devs
        .into_iter()
        .enumerate()
        .map(|(i, d)| {
            let ext = query(d, EXTENSIONS);
            let software = ext.contains("EGL_MESA_device_software");
            let file = query(d, DRM_DEVICE_FILE_EXT);
            let kind = if software { "software" } else { "hardware" };
            let name = if file.is_empty() {
                format!("EGL device platform, device {i} ({kind})")
            } else {
                format!("EGL device platform, device {i} ({kind}, {file})")
            };
            (software, name, d)
        })
        .collect();
    out.sort_by_key(|(software, _, _)| *software); // stable: hardware first
    Ok(out.into_iter().map(|(_, n, d)| (n, d)).collect())
}

fn open_display(
    egl: &Egl,
    platform: egl::Enum,
    native: *mut c_void,
    debug: bool,
    es: bool,
) -> Result<(egl::Display, egl::Context), String> {
    // SAFETY: `native` is an EGLDeviceEXT from eglQueryDevicesEXT for the device platform, or
    // EGL_DEFAULT_DISPLAY (null) for the surfaceless platform, as those extensions require.
    let display = unsafe { egl.get_platform_display(platform, native, &[egl::ATTRIB_NONE]) }
        .map_err(|e| format!("eglGetPlatformDisplay: {e}"))?;
    egl.initialize(display).map_err(|e| format!("eglInitialize: {e}"))?;
    display_acquire(display);
    let fail = |msg: String| {
        if display_release(display) {
            let _ = egl.terminate(display);
        }
        Err(msg)
    };
    let (api, api_name, renderable) = if es {
        (egl::OPENGL_ES_API, "OpenGL ES", egl::OPENGL_ES3_BIT)
    } else {
        (egl::OPENGL_API, "OpenGL", egl::OPENGL_BIT)
    };
    if let Err(e) = egl.bind_api(api) {
        return fail(format!("eglBindAPI({api_name}): {e}"));
    }
    let dpy_ext = egl
        .query_string(Some(display), egl::EXTENSIONS)
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    if !dpy_ext.contains("EGL_KHR_surfaceless_context") {
        return fail("EGL_KHR_surfaceless_context not offered".into());
    }
    let wanted = [
        egl::SURFACE_TYPE,
        egl::PBUFFER_BIT,
        egl::RENDERABLE_TYPE,
        renderable,
        egl::NONE,
    ];
    let config = match egl.choose_first_config(display, &wanted) {
        Ok(Some(c)) => c,
        _ if dpy_ext.contains("EGL_KHR_no_config_context") => {
            // SAFETY: EGL_NO_CONFIG_KHR (null) is valid for eglCreateContext under this extension.
            unsafe { egl::Config::from_ptr(std::ptr::null_mut()) }
        }
        _ => return fail(format!("no PBUFFER/{api_name} config and no EGL_KHR_no_config_context")),
    };
    let mut last_err = String::new();
    let versions: &[(egl::Int, egl::Int)] = if es { &[(3, 0)] } else { &[(4, 5), (3, 3)] };
    for &(major, minor) in versions {
        let mut attribs = vec![egl::CONTEXT_MAJOR_VERSION, major, egl::CONTEXT_MINOR_VERSION, minor];
        if !es {
            attribs.extend([egl::CONTEXT_OPENGL_PROFILE_MASK, egl::CONTEXT_OPENGL_CORE_PROFILE_BIT]);
        }
        if debug {
            attribs.extend([egl::CONTEXT_OPENGL_DEBUG, egl::TRUE as egl::Int]);
        }
        attribs.push(egl::NONE);
        match egl.create_context(display, config, None, &attribs) {
            Ok(ctx) => {
                if let Err(e) = egl.make_current(display, None, None, Some(ctx)) {
                    let _ = egl.destroy_context(display, ctx);
                    last_err = format!("eglMakeCurrent: {e}");
                    continue;
                }
                return Ok((display, ctx));
            }
            Err(e) => {
                let kind = if es { "ES" } else { "core" };
                last_err = format!("eglCreateContext {major}.{minor} {kind}: {e}")
            }
        }
    }
    fail(last_err)
}
