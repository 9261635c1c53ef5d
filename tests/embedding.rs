//! Waterlight in a GL context the host made (`Context::from_loader`): the frame added to the
//! host's texture or framebuffer in linear sRGB (`kit::IntoHost`) equals the library's own
//! image, and every pipeline call leaves the state `gl::guest` documents, whatever the host had
//! set. The host is `examples/embed/host.rs`: its own EGL context and glow.
#[path = "../examples/embed/host.rs"]
mod host;

use glow::HasContext;
use host::{HostFramebuffer, HostGl};
use waterlight::gl::{Context, HostTarget};
use waterlight::kit::{IntoHost, Timer};
use waterlight::pipeline::{Pipeline, RenderOptions};
use waterlight::scene::Scene;

fn host() -> HostGl {
    HostGl::new(std::env::var_os("WATERLIGHT_GL_DEBUG").is_some()).expect("the host's EGL context")
}

fn adopt(host: &HostGl) -> Context {
    // SAFETY: `host`'s context is current on this thread for the whole test and is dropped
    // after every waterlight object.
    unsafe { Context::from_loader(|name| host.get_proc_address(name)) }.expect("adopting the host's context")
}

fn preset(name: &str, width: usize, height: usize) -> Scene {
    let mut scene = Scene::load(name).unwrap();
    scene.set_size(width, height).unwrap();
    scene
}

/// The largest difference between the host's read-back (row 0 at the bottom, `stride` pixels a
/// row, the frame's lower-left corner at `origin`) and the library's image (row 0 at the top),
/// relative to the pixel's largest channel in the library's image (radiance, so > 0 wherever
/// anything is seen).
fn max_relative(host: &[f32], stride: usize, origin: [usize; 2], image: &waterlight::output::Image) -> f64 {
    let mut worst = 0f64;
    for y in 0..image.height {
        for x in 0..image.width {
            let expected = image.get(x, y);
            let at = ((image.height - 1 - y + origin[1]) * stride + x + origin[0]) * 4;
            let got = &host[at..at + 3];
            let scale = expected.iter().fold(0f32, |m, v| m.max(v.abs())).max(1e-30);
            for c in 0..3 {
                worst = worst.max(f64::from((got[c] - expected[c]).abs() / scale));
            }
        }
    }
    worst
}

#[test]
fn the_frame_added_to_the_hosts_texture_or_framebuffer_is_the_librarys_image_in_linear_srgb() {
    let (w, h) = (96, 72);
    let host = host();
    let texture = host.rgba32f_framebuffer(w, h).unwrap();
    // A bigger framebuffer the frame goes into at (5, 3): the rest stays as the host cleared it.
    let framebuffer = host.rgba32f_framebuffer(w + 9, h + 7).unwrap();
    {
        let ctx = adopt(&host);
        let scene = preset("fig8a", w, h);
        let pipeline = Pipeline::new(&ctx, &scene).unwrap();
        let image = pipeline.render(&ctx, &RenderOptions::default()).unwrap().image;
        let targets = [
            HostTarget::texture(&ctx, texture.texture.0.get(), w, h).unwrap(),
            HostTarget::framebuffer(&ctx, framebuffer.fbo.0.get(), [5, 3, w, h]).unwrap(),
        ];
        for target in targets {
            let mut sink = IntoHost::new(&ctx, target, &scene.bands).unwrap();
            pipeline
                .draw(&ctx, &RenderOptions::default(), &mut Timer::new(&ctx), &mut sink)
                .unwrap();
        }

        let got = host.read_rgba(&texture).unwrap();
        let worst = max_relative(&got, w, [0, 0], &image);
        println!("host texture: max relative difference {worst:.3e}");
        assert!(worst <= 1e-6, "host texture: {worst:e}");
        assert!(got.chunks(4).all(|p| p[3] == 1.0), "alpha 1 everywhere");

        let got = host.read_rgba(&framebuffer).unwrap();
        let worst = max_relative(&got, w + 9, [5, 3], &image);
        println!("host framebuffer: max relative difference {worst:.3e}");
        assert!(worst <= 1e-6, "host framebuffer: {worst:e}");
        for (i, p) in got.chunks(4).enumerate() {
            let (x, y) = (i % (w + 9), i / (w + 9));
            let inside = (5..5 + w).contains(&x) && (3..3 + h).contains(&y);
            assert_eq!(p[3], if inside { 1.0 } else { 0.0 }, "alpha at ({x}, {y})");
            if !inside {
                assert_eq!(p, [0.0; 4], "outside the frame at ({x}, {y})");
            }
        }
        let image_mean = image.mean();
        assert!(image_mean.iter().all(|&v| v > 0.0), "{image_mean:?}");
    }
}

/// State the host sets before each call: every piece the contract names, away from GL's
/// initial value, and bindings that would break waterlight's uploads and read-backs (pixel
/// buffers, row lengths), rasterisation (discard, polygon mode, offset) or sampling (a sampler
/// object). `frames` are bound as the draw and the read framebuffer.
fn hostile_state(host: &HostGl, frames: &[HostFramebuffer; 2], objects: &HostObjects) {
    let gl = &host.gl;
    // SAFETY: state of the host's own context, with its own objects.
    unsafe {
        gl.bind_framebuffer(glow::DRAW_FRAMEBUFFER, Some(frames[0].fbo));
        gl.bind_framebuffer(glow::READ_FRAMEBUFFER, Some(frames[1].fbo));
        gl.viewport(3, 5, 17, 19);
        gl.scissor(1, 2, 7, 9);
        gl.use_program(Some(objects.program));
        gl.bind_vertex_array(Some(objects.vao));
        gl.bind_buffer(glow::ARRAY_BUFFER, Some(objects.buffer));
        gl.bind_buffer(glow::PIXEL_PACK_BUFFER, Some(objects.buffer));
        gl.bind_buffer(glow::PIXEL_UNPACK_BUFFER, Some(objects.buffer));
        gl.bind_renderbuffer(glow::RENDERBUFFER, Some(objects.renderbuffer));
        for unit in [0, 3, 15] {
            gl.active_texture(glow::TEXTURE0 + unit);
            gl.bind_texture(glow::TEXTURE_2D, Some(frames[1].texture));
            gl.bind_sampler(unit, Some(objects.sampler));
        }
        gl.active_texture(glow::TEXTURE3);
        for cap in [
            glow::BLEND,
            glow::DEPTH_TEST,
            glow::STENCIL_TEST,
            glow::CULL_FACE,
            glow::SCISSOR_TEST,
            glow::POLYGON_OFFSET_FILL,
            glow::RASTERIZER_DISCARD,
            glow::CLIP_DISTANCE0,
        ] {
            gl.enable(cap);
        }
        gl.blend_equation(glow::FUNC_REVERSE_SUBTRACT);
        gl.blend_func(glow::SRC_ALPHA, glow::ONE_MINUS_SRC_ALPHA);
        gl.depth_func(glow::GREATER);
        gl.stencil_func(glow::NEVER, 3, 0x0f);
        gl.stencil_op(glow::INCR, glow::DECR, glow::INVERT);
        gl.front_face(glow::CW);
        gl.cull_face(glow::FRONT);
        gl.color_mask(false, true, false, true);
        gl.depth_mask(false);
        gl.stencil_mask(0x0f);
        gl.clear_color(0.5, 0.25, 0.125, 1.0);
        gl.clear_depth_f64(0.5);
        gl.clear_stencil(7);
        gl.pixel_store_i32(glow::PACK_ALIGNMENT, 1);
        gl.pixel_store_i32(glow::UNPACK_ALIGNMENT, 8);
        gl.pixel_store_i32(glow::PACK_ROW_LENGTH, 7);
        gl.pixel_store_i32(glow::UNPACK_ROW_LENGTH, 7);
        gl.polygon_mode(glow::FRONT_AND_BACK, glow::LINE);
        gl.depth_range_f64(0.25, 0.75);
    }
    host.check("the host's state").unwrap();
}

/// Objects of the host's own that its state binds.
struct HostObjects {
    program: glow::Program,
    vao: glow::VertexArray,
    buffer: glow::Buffer,
    renderbuffer: glow::Renderbuffer,
    sampler: glow::Sampler,
}

impl HostObjects {
    fn new(gl: &glow::Context) -> HostObjects {
        // SAFETY: the host's own objects on its current context.
        unsafe {
            let program = gl.create_program().unwrap();
            for (kind, text) in [
                (
                    glow::VERTEX_SHADER,
                    "#version 330 core\nvoid main() { gl_Position = vec4(0.0); }",
                ),
                (
                    glow::FRAGMENT_SHADER,
                    "#version 330 core\nout vec4 c;\nvoid main() { c = vec4(1.0); }",
                ),
            ] {
                let s = gl.create_shader(kind).unwrap();
                gl.shader_source(s, text);
                gl.compile_shader(s);
                gl.attach_shader(program, s);
                gl.delete_shader(s);
            }
            gl.link_program(program);
            assert!(gl.get_program_link_status(program));
            let vao = gl.create_vertex_array().unwrap();
            let buffer = gl.create_buffer().unwrap();
            gl.bind_buffer(glow::ARRAY_BUFFER, Some(buffer));
            gl.buffer_data_size(glow::ARRAY_BUFFER, 1 << 16, glow::STREAM_READ);
            let renderbuffer = gl.create_renderbuffer().unwrap();
            let sampler = gl.create_sampler().unwrap();
            gl.sampler_parameter_i32(sampler, glow::TEXTURE_MIN_FILTER, glow::LINEAR as i32);
            gl.sampler_parameter_i32(sampler, glow::TEXTURE_MAG_FILTER, glow::LINEAR as i32);
            gl.sampler_parameter_i32(sampler, glow::TEXTURE_WRAP_S, glow::REPEAT as i32);
            HostObjects {
                program,
                vao,
                buffer,
                renderbuffer,
                sampler,
            }
        }
    }
}

/// Asserts the state `gl::guest` documents after a call: the host's framebuffers, viewport and
/// scissor box; everything else waterlight touches or relies on at GL's initial value.
fn assert_left_as_documented(host: &HostGl, frames: &[HostFramebuffer; 2], after: &str) {
    let gl = &host.gl;
    // SAFETY: queries on the host's own context.
    unsafe {
        let int = |p| gl.get_parameter_i32(p);
        let ints = |p, n| {
            let mut v = vec![0; n];
            gl.get_parameter_i32_slice(p, &mut v);
            v
        };
        let name = |f: Option<glow::Framebuffer>| f.map_or(0, |f| f.0.get());
        assert_eq!(
            name(gl.get_parameter_framebuffer(glow::DRAW_FRAMEBUFFER_BINDING)),
            frames[0].fbo.0.get(),
            "{after}: draw framebuffer"
        );
        assert_eq!(
            name(gl.get_parameter_framebuffer(glow::READ_FRAMEBUFFER_BINDING)),
            frames[1].fbo.0.get(),
            "{after}: read framebuffer"
        );
        assert_eq!(ints(glow::VIEWPORT, 4), [3, 5, 17, 19], "{after}: viewport");
        assert_eq!(ints(glow::SCISSOR_BOX, 4), [1, 2, 7, 9], "{after}: scissor box");
        let zero = [
            (glow::CURRENT_PROGRAM, "program"),
            (glow::VERTEX_ARRAY_BINDING, "vertex array"),
            (glow::ARRAY_BUFFER_BINDING, "ARRAY_BUFFER"),
            (glow::PIXEL_PACK_BUFFER_BINDING, "PIXEL_PACK_BUFFER"),
            (glow::PIXEL_UNPACK_BUFFER_BINDING, "PIXEL_UNPACK_BUFFER"),
            (glow::RENDERBUFFER_BINDING, "renderbuffer"),
            (glow::PACK_ROW_LENGTH, "PACK_ROW_LENGTH"),
            (glow::UNPACK_ROW_LENGTH, "UNPACK_ROW_LENGTH"),
            (glow::STENCIL_REF, "stencil reference"),
            (glow::STENCIL_CLEAR_VALUE, "clear stencil"),
        ];
        for (p, what) in zero {
            assert_eq!(int(p), 0, "{after}: {what}");
        }
        for unit in 0..16 {
            gl.active_texture(glow::TEXTURE0 + unit);
            assert_eq!(int(glow::TEXTURE_BINDING_2D), 0, "{after}: 2D texture on unit {unit}");
            assert_eq!(int(glow::SAMPLER_BINDING), 0, "{after}: sampler on unit {unit}");
        }
        gl.active_texture(glow::TEXTURE0);
        for (cap, what) in [
            (glow::BLEND, "BLEND"),
            (glow::DEPTH_TEST, "DEPTH_TEST"),
            (glow::STENCIL_TEST, "STENCIL_TEST"),
            (glow::CULL_FACE, "CULL_FACE"),
            (glow::SCISSOR_TEST, "SCISSOR_TEST"),
            (glow::POLYGON_OFFSET_FILL, "POLYGON_OFFSET_FILL"),
            (glow::RASTERIZER_DISCARD, "RASTERIZER_DISCARD"),
            (glow::CLIP_DISTANCE0, "CLIP_DISTANCE0"),
        ] {
            assert!(!gl.is_enabled(cap), "{after}: {what} enabled");
        }
        let enums = [
            (glow::BLEND_EQUATION_RGB, glow::FUNC_ADD, "blend equation"),
            (glow::BLEND_EQUATION_ALPHA, glow::FUNC_ADD, "blend equation (alpha)"),
            (glow::BLEND_SRC_RGB, glow::ONE, "blend source"),
            (glow::BLEND_SRC_ALPHA, glow::ONE, "blend source (alpha)"),
            (glow::BLEND_DST_RGB, glow::ZERO, "blend destination"),
            (glow::BLEND_DST_ALPHA, glow::ZERO, "blend destination (alpha)"),
            (glow::DEPTH_FUNC, glow::LESS, "depth function"),
            (glow::STENCIL_FUNC, glow::ALWAYS, "stencil function"),
            (glow::STENCIL_BACK_FUNC, glow::ALWAYS, "stencil function (back)"),
            (glow::STENCIL_FAIL, glow::KEEP, "stencil fail"),
            (glow::STENCIL_PASS_DEPTH_FAIL, glow::KEEP, "stencil depth fail"),
            (glow::STENCIL_PASS_DEPTH_PASS, glow::KEEP, "stencil pass"),
            (glow::FRONT_FACE, glow::CCW, "front face"),
            (glow::CULL_FACE_MODE, glow::BACK, "cull face"),
            (glow::ACTIVE_TEXTURE, glow::TEXTURE0, "active texture"),
        ];
        for (p, value, what) in enums {
            assert_eq!(int(p) as u32, value, "{after}: {what}");
        }
        // All bits set. glGetIntegerv converts the unsigned mask to a signed integer: -1, or
        // clamped to 2³¹ − 1 (Mesa).
        for (p, what) in [
            (glow::STENCIL_WRITEMASK, "stencil write mask"),
            (glow::STENCIL_BACK_WRITEMASK, "stencil write mask (back)"),
            (glow::STENCIL_VALUE_MASK, "stencil value mask"),
        ] {
            assert!([-1, i32::MAX].contains(&int(p)), "{after}: {what} {:#x}", int(p));
        }
        assert_eq!(
            ints(glow::POLYGON_MODE, 2)[0] as u32,
            glow::FILL,
            "{after}: polygon mode"
        );
        assert_eq!(int(glow::PACK_ALIGNMENT), 4, "{after}: PACK_ALIGNMENT");
        assert_eq!(int(glow::UNPACK_ALIGNMENT), 4, "{after}: UNPACK_ALIGNMENT");
        assert_eq!(
            gl.get_parameter_bool_array::<4>(glow::COLOR_WRITEMASK),
            [true; 4],
            "{after}: colour mask"
        );
        assert!(gl.get_parameter_bool(glow::DEPTH_WRITEMASK), "{after}: depth mask");
        let mut v = [1f32; 4];
        gl.get_parameter_f32_slice(glow::COLOR_CLEAR_VALUE, &mut v);
        assert_eq!(v, [0.0; 4], "{after}: clear colour");
        let mut v = [0f32; 2];
        gl.get_parameter_f32_slice(glow::DEPTH_RANGE, &mut v);
        assert_eq!(v, [0.0, 1.0], "{after}: depth range");
        gl.get_parameter_f32_slice(glow::DEPTH_CLEAR_VALUE, &mut v[..1]);
        assert_eq!(v[0], 1.0, "{after}: clear depth");
    }
    host.check(after).unwrap();
}

#[test]
fn every_pipeline_call_leaves_the_documented_state_whatever_the_host_had_set() {
    let (w, h) = (40, 30);
    let host = host();
    let frames = [
        host.rgba32f_framebuffer(w, h).unwrap(),
        host.rgba32f_framebuffer(w, h).unwrap(),
    ];
    let objects = HostObjects::new(&host.gl);
    {
        hostile_state(&host, &frames, &objects);
        let ctx = adopt(&host);
        let mut scene = preset("surface", w, h);
        let mut pipeline = Pipeline::new(&ctx, &scene).unwrap();
        assert_left_as_documented(&host, &frames, "Pipeline::new");

        hostile_state(&host, &frames, &objects);
        let image = pipeline.render(&ctx, &RenderOptions::default()).unwrap().image;
        assert_left_as_documented(&host, &frames, "Pipeline::render");

        hostile_state(&host, &frames, &objects);
        scene.sun.zenith += 0.02;
        pipeline.set_scene(&ctx, &scene).unwrap();
        scene.sun.zenith -= 0.02;
        pipeline.set_scene(&ctx, &scene).unwrap();
        assert_left_as_documented(&host, &frames, "Pipeline::set_scene");

        hostile_state(&host, &frames, &objects);
        let target = HostTarget::texture(&ctx, frames[0].texture.0.get(), w, h).unwrap();
        assert_left_as_documented(&host, &frames, "HostTarget::texture");
        hostile_state(&host, &frames, &objects);
        let mut sink = IntoHost::new(&ctx, target, &scene.bands).unwrap();
        assert_left_as_documented(&host, &frames, "IntoHost::new");
        hostile_state(&host, &frames, &objects);
        pipeline
            .draw(&ctx, &RenderOptions::default(), &mut Timer::new(&ctx), &mut sink)
            .unwrap();
        assert_left_as_documented(&host, &frames, "Pipeline::draw");

        // The frame drawn under the host's state is the one rendered under it.
        let got = host.read_rgba(&frames[0]).unwrap();
        let worst = max_relative(&got, w, [0, 0], &image);
        assert!(worst <= 1e-6, "{worst:e}");
        assert!(image.mean().iter().all(|&v| v > 0.0));

        // A GL error the host left pending is its own: refused on entry, not blamed on a pass.
        // SAFETY: an invalid enum on the host's context, to leave an error pending.
        unsafe { host.gl.enable(0xdead) };
        let e = pipeline
            .draw(&ctx, &RenderOptions::default(), &mut Timer::new(&ctx), &mut sink)
            .unwrap_err()
            .to_string();
        assert!(e.contains("the host left pending"), "{e}");
    }
    // Dropping waterlight's objects and context leaves the host's own alone.
    // SAFETY: queries on the host's own objects.
    unsafe {
        for f in &frames {
            assert!(host.gl.is_texture(f.texture) && host.gl.is_framebuffer(f.fbo));
        }
        assert!(host.gl.is_program(objects.program) && host.gl.is_buffer(objects.buffer));
    }
    host.check("after dropping waterlight").unwrap();
}

#[test]
fn an_opengl_es_context_is_refused_with_its_version() {
    let host = host();
    // The host's loader, but for a glGetString that reads as OpenGL ES: adoption reads the
    // version through the loader before anything else.
    extern "system" fn get_string(_: u32) -> *const std::ffi::c_char {
        c"OpenGL ES 3.2 Mesa 24.2.8".as_ptr()
    }
    // SAFETY: the loader returns the host's entry points but for glGetString, which returns a
    // static string; adoption stops at the version.
    let e = unsafe {
        Context::from_loader(|name| {
            if name == "glGetString" {
                get_string as *const std::ffi::c_void
            } else {
                host.get_proc_address(name)
            }
        })
    }
    .err()
    .expect("refused")
    .to_string();
    assert!(e.contains("OpenGL ES") && e.contains("needs desktop OpenGL 3.3"), "{e}");
}
