//! The OSMesa backend (legacy): Mesa's off-screen rendering library, loaded at run time.
//!
//! `libOSMesa.so.8` (Debian: `libosmesa6`) is opened with libloading, a core-profile context is
//! made with `OSMesaCreateContextAttribs`, and GL entry points come from
//! `OSMesaGetProcAddress`. OSMesa needs a client colour buffer to make a context current; a
//! small one is kept alive here, but waterlight renders into FBOs only. Mesa removed OSMesa in
//! 25.1: where it is missing, use `--backend egl`.
use std::ffi::{c_void, CStr};

use super::GlError;

// Constants from Mesa's GL/osmesa.h.
const OSMESA_FORMAT: i32 = 0x22;
const OSMESA_RGBA: i32 = 0x1908; // GL_RGBA
const OSMESA_DEPTH_BITS: i32 = 0x30;
const OSMESA_STENCIL_BITS: i32 = 0x31;
const OSMESA_ACCUM_BITS: i32 = 0x32;
const OSMESA_PROFILE: i32 = 0x33;
const OSMESA_CORE_PROFILE: i32 = 0x34;
const OSMESA_CONTEXT_MAJOR_VERSION: i32 = 0x36;
const OSMESA_CONTEXT_MINOR_VERSION: i32 = 0x37;
const GL_UNSIGNED_BYTE: u32 = 0x1401;

type CreateContextAttribs = unsafe extern "C" fn(*const i32, *mut c_void) -> *mut c_void;
type MakeCurrent = unsafe extern "C" fn(*mut c_void, *mut c_void, u32, i32, i32) -> u8;
type DestroyContext = unsafe extern "C" fn(*mut c_void);
type GetProcAddress = unsafe extern "C" fn(*const i8) -> *const c_void;

const BUFFER_SIDE: i32 = 16;

/// An owning OSMesa context, current on the creating thread.
pub struct OsMesaContext {
    ctx: *mut c_void,
    make_current: MakeCurrent,
    destroy: DestroyContext,
    get_proc: GetProcAddress,
    /// The client colour buffer OSMesa requires; unused, as every pass renders into an FBO.
    buffer: Vec<u8>,
    /// Keeps the library loaded while the function pointers above live.
    _lib: libloading::Library,
    /// "OSMesa (the library opened)", for `waterlight info`.
    pub description: String,
}

impl OsMesaContext {
    /// Loads `libOSMesa.so.8` (or `libOSMesa.so`) and makes a core 4.5 (else 3.3) context current.
    pub fn new() -> Result<OsMesaContext, GlError> {
        let names = ["libOSMesa.so.8", "libOSMesa.so"];
        let mut errs = Vec::new();
        let mut lib = None;
        for n in names {
            // SAFETY: loading the system's libOSMesa runs its initialisers; nothing else.
            match unsafe { libloading::Library::new(n) } {
                Ok(l) => {
                    lib = Some((n, l));
                    break;
                }
                Err(e) => errs.push(format!("{n}: {e}")),
            }
        }
        let Some((name, lib)) = lib else {
            return Err(GlError::OsMesa(format!(
                "cannot load OSMesa ({}); install Debian's libosmesa6, or use --backend egl \
                 (Mesa removed OSMesa in 25.1)",
                errs.join("; ")
            )));
        };
        // SAFETY: symbol types match the prototypes in GL/osmesa.h.
        let (create, make_current, destroy, get_proc) = unsafe {
            let sym = |s: &[u8]| {
                lib.get::<*const c_void>(s)
                    .map(|p| *p)
                    .map_err(|e| GlError::OsMesa(format!("{name}: {e}")))
            };
            let c = sym(b"OSMesaCreateContextAttribs\0")?;
            let m = sym(b"OSMesaMakeCurrent\0")?;
            let d = sym(b"OSMesaDestroyContext\0")?;
            let g = sym(b"OSMesaGetProcAddress\0")?;
            (
                std::mem::transmute::<*const c_void, CreateContextAttribs>(c),
                std::mem::transmute::<*const c_void, MakeCurrent>(m),
                std::mem::transmute::<*const c_void, DestroyContext>(d),
                std::mem::transmute::<*const c_void, GetProcAddress>(g),
            )
        };
        let mut last = String::new();
        for (major, minor) in [(4, 5), (3, 3)] {
            let attribs = [
                OSMESA_FORMAT,
                OSMESA_RGBA,
                OSMESA_DEPTH_BITS,
                24,
                OSMESA_STENCIL_BITS,
                8,
                OSMESA_ACCUM_BITS,
                0,
                OSMESA_PROFILE,
                OSMESA_CORE_PROFILE,
                OSMESA_CONTEXT_MAJOR_VERSION,
                major,
                OSMESA_CONTEXT_MINOR_VERSION,
                minor,
                0,
            ];
            // SAFETY: the attribute list is zero-terminated; no share context.
            let ctx = unsafe { create(attribs.as_ptr(), std::ptr::null_mut()) };
            if ctx.is_null() {
                last = format!("OSMesaCreateContextAttribs({major}.{minor} core) failed");
                continue;
            }
            let mut me = OsMesaContext {
                ctx,
                make_current,
                destroy,
                get_proc,
                buffer: vec![0u8; (BUFFER_SIDE * BUFFER_SIDE * 4) as usize],
                _lib: lib,
                description: format!("OSMesa ({name})"),
            };
            me.make_current()?;
            return Ok(me);
        }
        Err(GlError::OsMesa(last))
    }

    /// Makes the context current on this thread.
    pub fn make_current(&mut self) -> Result<(), GlError> {
        // SAFETY: ctx is live; the buffer outlives the context (both owned by self) and holds
        // BUFFER_SIDE² RGBA8 pixels.
        let ok = unsafe {
            (self.make_current)(
                self.ctx,
                self.buffer.as_mut_ptr() as *mut c_void,
                GL_UNSIGNED_BYTE,
                BUFFER_SIDE,
                BUFFER_SIDE,
            )
        };
        if ok == 0 {
            return Err(GlError::OsMesa("OSMesaMakeCurrent failed".into()));
        }
        Ok(())
    }

    /// The address of the GL function `name`, null when unknown.
    pub fn get_proc_address(&self, name: &CStr) -> *const c_void {
        // SAFETY: name is NUL-terminated; OSMesaGetProcAddress returns null when unknown.
        unsafe { (self.get_proc)(name.as_ptr()) }
    }
}

impl Drop for OsMesaContext {
    fn drop(&mut self) {
        // SAFETY: releasing the current context (null ctx and buffer) then destroying ours.
        unsafe {
            (self.make_current)(std::ptr::null_mut(), std::ptr::null_mut(), 0, 0, 0);
            (self.destroy)(self.ctx);
        }
    }
}
