//! Waterlight as a guest in a GL context the host made ([`Context::from_loader`](crate::gl::Context::from_loader)): the state
//! contract of every call into a pipeline ([`Context::as_guest`](crate::gl::Context::as_guest)), and the check of the host's
//! GL version.
//!
//! **On entry** waterlight saves the host's draw and read framebuffer bindings, viewport and
//! scissor box, and sets to GL's initial values the state it relies on but does not set pass by
//! pass: no buffer bound to `PIXEL_PACK_BUFFER` / `PIXEL_UNPACK_BUFFER`, every pack and unpack
//! pixel-store parameter, polygon mode `FILL`, depth range [0, 1], clip control (GL 4.5)
//! `LOWER_LEFT` / `NEGATIVE_ONE_TO_ONE`, no sampler object on texture units 0–15, and
//! `RASTERIZER_DISCARD`, `POLYGON_OFFSET_*`, `POLYGON_SMOOTH`, `LINE_SMOOTH`, `COLOR_LOGIC_OP`,
//! `PRIMITIVE_RESTART`, `DEPTH_CLAMP`, `SAMPLE_ALPHA_TO_*`, `SAMPLE_COVERAGE`, `SAMPLE_MASK`,
//! `PROGRAM_POINT_SIZE` and `CLIP_DISTANCE0`–`7` disabled.
//!
//! **On return** (also when the call failed) the host's draw and read framebuffers, viewport and
//! scissor box are bound and set again, and everything else waterlight touches is at GL's
//! initial value: program 0, vertex array 0, `ARRAY_BUFFER` 0, renderbuffer 0, no 2D texture on
//! units 0–15 and `TEXTURE0` active; `BLEND`, `DEPTH_TEST`, `STENCIL_TEST`, `CULL_FACE` and
//! `SCISSOR_TEST` disabled; blend equation `FUNC_ADD`, blend function (`ONE`, `ZERO`), depth
//! function `LESS`, stencil function `ALWAYS` 0 ~0, stencil operations `KEEP`, front face `CCW`,
//! cull face `BACK`; colour mask all on, depth mask on, stencil write mask ~0; clear colour
//! (0, 0, 0, 0), clear depth 1, clear stencil 0; pack and unpack alignment 4.
//!
//! What the host restores itself: whatever of its own it had bound or enabled besides the
//! framebuffers, viewport and scissor box (its program, vertex array, textures, samplers,
//! enables, masks). What waterlight leaves untouched and needs: no transform feedback or
//! conditional render active, no pipeline-statistics query active while it counts
//! ([`Context::set_counting`](crate::gl::Context::set_counting)), and no GL error pending (refused on entry: it would be blamed
//! on waterlight's first pass). `FRAMEBUFFER_SRGB` stays as the host set it: it applies to the
//! host's own sRGB framebuffers; waterlight's targets are float, which it does not affect.
use glow::HasContext;

use super::GlError;

/// Texture units whose 2D binding and sampler object waterlight resets (its programs use
/// fewer; GL 3.3 guarantees 16 per stage).
pub(crate) const UNITS: u32 = 16;

/// `glClipControl` (GL 4.5 or ARB_clip_control), resolved through the host's loader.
pub(crate) type ClipControl = unsafe extern "system" fn(u32, u32);

const CLIP_ORIGIN: u32 = 0x935C;
const CLIP_DEPTH_MODE: u32 = 0x935D;
const LOWER_LEFT: u32 = 0x8CA1;
const NEGATIVE_ONE_TO_ONE: u32 = 0x935E;

/// The host's bindings, saved on entry and restored on return.
pub(crate) struct Saved {
    draw_framebuffer: Option<glow::Framebuffer>,
    read_framebuffer: Option<glow::Framebuffer>,
    viewport: [i32; 4],
    scissor: [i32; 4],
}

/// Saves the host's bindings and sets what waterlight relies on (the module docs, "On entry").
/// On an OpenGL ES context of waterlight's own (`--profile es30`) only what ES 3.0 has is set:
/// the pack/unpack parameters ES has, the depth range, the sampler objects, and
/// `RASTERIZER_DISCARD`, `POLYGON_OFFSET_FILL`, `SAMPLE_ALPHA_TO_COVERAGE` and
/// `SAMPLE_COVERAGE` disabled (polygon mode, depth clamp, logic op, smoothing, clip distances
/// and byte swapping are desktop GL only; ES has none of them to leave set).
pub(crate) fn enter(gl: &glow::Context, clip_control: Option<ClipControl>) -> Saved {
    let es = gl.version().is_embedded;
    // SAFETY: queries and state setters with valid GL 3.3 core enums on the current context;
    // `clip_control` is glClipControl of this context, called with its initial values.
    unsafe {
        let mut viewport = [0; 4];
        let mut scissor = [0; 4];
        gl.get_parameter_i32_slice(glow::VIEWPORT, &mut viewport);
        gl.get_parameter_i32_slice(glow::SCISSOR_BOX, &mut scissor);
        let saved = Saved {
            draw_framebuffer: gl.get_parameter_framebuffer(glow::DRAW_FRAMEBUFFER_BINDING),
            read_framebuffer: gl.get_parameter_framebuffer(glow::READ_FRAMEBUFFER_BINDING),
            viewport,
            scissor,
        };
        gl.bind_buffer(glow::PIXEL_PACK_BUFFER, None);
        gl.bind_buffer(glow::PIXEL_UNPACK_BUFFER, None);
        for p in [
            glow::PACK_ROW_LENGTH,
            glow::PACK_SKIP_ROWS,
            glow::PACK_SKIP_PIXELS,
            glow::UNPACK_ROW_LENGTH,
            glow::UNPACK_SKIP_ROWS,
            glow::UNPACK_SKIP_PIXELS,
            glow::UNPACK_IMAGE_HEIGHT,
            glow::UNPACK_SKIP_IMAGES,
        ] {
            gl.pixel_store_i32(p, 0);
        }
        if !es {
            for p in [glow::PACK_IMAGE_HEIGHT, glow::PACK_SKIP_IMAGES] {
                gl.pixel_store_i32(p, 0);
            }
            for p in [
                glow::PACK_SWAP_BYTES,
                glow::PACK_LSB_FIRST,
                glow::UNPACK_SWAP_BYTES,
                glow::UNPACK_LSB_FIRST,
            ] {
                gl.pixel_store_bool(p, false);
            }
        }
        gl.pixel_store_i32(glow::PACK_ALIGNMENT, 4);
        gl.pixel_store_i32(glow::UNPACK_ALIGNMENT, 4);
        if !es {
            gl.polygon_mode(glow::FRONT_AND_BACK, glow::FILL);
        }
        // glDepthRange on desktop GL, glDepthRangef on ES (glow picks).
        gl.depth_range(0.0, 1.0);
        if let Some(clip_control) = clip_control {
            if gl.get_parameter_i32(CLIP_ORIGIN) as u32 != LOWER_LEFT
                || gl.get_parameter_i32(CLIP_DEPTH_MODE) as u32 != NEGATIVE_ONE_TO_ONE
            {
                clip_control(LOWER_LEFT, NEGATIVE_ONE_TO_ONE);
            }
        }
        for unit in 0..UNITS {
            gl.bind_sampler(unit, None);
        }
        for cap in [
            glow::RASTERIZER_DISCARD,
            glow::POLYGON_OFFSET_FILL,
            glow::SAMPLE_ALPHA_TO_COVERAGE,
            glow::SAMPLE_COVERAGE,
        ] {
            gl.disable(cap);
        }
        if es {
            return saved;
        }
        for cap in [
            glow::POLYGON_OFFSET_LINE,
            glow::POLYGON_OFFSET_POINT,
            glow::POLYGON_SMOOTH,
            glow::LINE_SMOOTH,
            glow::COLOR_LOGIC_OP,
            glow::PRIMITIVE_RESTART,
            glow::DEPTH_CLAMP,
            glow::SAMPLE_ALPHA_TO_ONE,
            glow::SAMPLE_MASK,
            glow::PROGRAM_POINT_SIZE,
        ]
        .into_iter()
        .chain((0..8).map(|i| glow::CLIP_DISTANCE0 + i))
        {
            gl.disable(cap);
        }
        saved
    }
}

/// Restores the host's bindings and leaves the rest at GL's initial values (the module docs,
/// "On return").
pub(crate) fn leave(gl: &glow::Context, saved: &Saved) {
    // SAFETY: binding the host's own framebuffers again and setting state to GL's initial
    // values with valid enums on the current context.
    unsafe {
        gl.bind_framebuffer(glow::DRAW_FRAMEBUFFER, saved.draw_framebuffer);
        gl.bind_framebuffer(glow::READ_FRAMEBUFFER, saved.read_framebuffer);
        let [x, y, w, h] = saved.viewport;
        gl.viewport(x, y, w, h);
        let [x, y, w, h] = saved.scissor;
        gl.scissor(x, y, w, h);
        gl.use_program(None);
        gl.bind_vertex_array(None);
        gl.bind_buffer(glow::ARRAY_BUFFER, None);
        gl.bind_renderbuffer(glow::RENDERBUFFER, None);
        for unit in (0..UNITS).rev() {
            gl.active_texture(glow::TEXTURE0 + unit);
            gl.bind_texture(glow::TEXTURE_2D, None);
        }
        for cap in [
            glow::BLEND,
            glow::DEPTH_TEST,
            glow::STENCIL_TEST,
            glow::CULL_FACE,
            glow::SCISSOR_TEST,
        ] {
            gl.disable(cap);
        }
        gl.blend_equation(glow::FUNC_ADD);
        gl.blend_func(glow::ONE, glow::ZERO);
        gl.depth_func(glow::LESS);
        gl.stencil_func(glow::ALWAYS, 0, !0);
        gl.stencil_op(glow::KEEP, glow::KEEP, glow::KEEP);
        gl.front_face(glow::CCW);
        gl.cull_face(glow::BACK);
        gl.color_mask(true, true, true, true);
        gl.depth_mask(true);
        gl.stencil_mask(!0);
        gl.clear_color(0.0, 0.0, 0.0, 0.0);
        gl.clear_depth(1.0);
        gl.clear_stencil(0);
        gl.pixel_store_i32(glow::PACK_ALIGNMENT, 4);
        gl.pixel_store_i32(glow::UNPACK_ALIGNMENT, 4);
    }
}

/// The host's GL version from `glGetString(GL_VERSION)` through its loader, checked before
/// glow reads it (glow panics on a null string): OpenGL (not ES) 3.3 or newer.
///
/// # Safety
/// `loader` returns entry points of the context current on this thread (or null).
pub(crate) unsafe fn check_version(
    loader: &mut dyn FnMut(&str) -> *const std::ffi::c_void,
) -> Result<(u32, u32), GlError> {
    type GetString = unsafe extern "system" fn(u32) -> *const std::ffi::c_char;
    let f = loader("glGetString");
    if f.is_null() {
        return Err(GlError::Invalid(
            "adopting the host's GL context: its loader has no glGetString".into(),
        ));
    }
    // SAFETY: `f` is glGetString of the current context (the caller's promise), whose
    // signature GL fixes.
    let get_string = unsafe { std::mem::transmute::<*const std::ffi::c_void, GetString>(f) };
    // SAFETY: GL_VERSION is a valid name; the result is null or a static NUL-terminated string.
    let p = unsafe { get_string(glow::VERSION) };
    if p.is_null() {
        return Err(GlError::Invalid(
            "adopting the host's GL context: glGetString(GL_VERSION) is null (no context current on this thread?)"
                .into(),
        ));
    }
    // SAFETY: non-null, NUL-terminated, owned by GL.
    let version = unsafe { std::ffi::CStr::from_ptr(p) }.to_string_lossy().into_owned();
    parse_version(&version)
}

/// OpenGL 3.3 or newer from a `GL_VERSION` string ("4.5 (Core Profile) Mesa 24.2.8",
/// "3.3.0 NVIDIA 550.54"); OpenGL ES and older versions are refused.
fn parse_version(version: &str) -> Result<(u32, u32), GlError> {
    let refuse = |why: &str| {
        Err(GlError::Invalid(format!(
            "adopting the host's GL context: GL_VERSION \"{version}\": {why}; waterlight needs \
             desktop OpenGL 3.3 or newer (core or compatibility profile)"
        )))
    };
    if version.starts_with("OpenGL ES") {
        return refuse("OpenGL ES");
    }
    let number = version.split_whitespace().next().unwrap_or("");
    let mut parts = number.split('.').map(|p| p.parse::<u32>());
    let (Some(Ok(major)), Some(Ok(minor))) = (parts.next(), parts.next()) else {
        return refuse("no version number");
    };
    if (major, minor) < (3, 3) {
        return refuse(&format!("version {major}.{minor}"));
    }
    Ok((major, minor))
}

#[cfg(test)]
mod tests {
    use super::parse_version;

    #[test]
    fn versions_below_3_3_and_opengl_es_are_refused() {
        assert_eq!(parse_version("4.5 (Core Profile) Mesa 24.2.8").unwrap(), (4, 5));
        assert_eq!(parse_version("3.3.0 NVIDIA 550.54.15").unwrap(), (3, 3));
        assert_eq!(parse_version("4.6.0 NVIDIA 550.54.15").unwrap(), (4, 6));
        for bad in ["3.2.0 Mesa", "2.1 Mesa 24.2.8", "OpenGL ES 3.2 Mesa 24.2.8", "", "x.y"] {
            let e = parse_version(bad).unwrap_err().to_string();
            assert!(e.contains("needs desktop OpenGL 3.3"), "{bad}: {e}");
        }
    }
}
