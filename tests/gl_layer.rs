//! The GL layer on llvmpipe, tier: closed forms and exact properties. Accumulation exactness,
//! the two-pass stencil intersection of the thesis's figure 7, uniform checking, shader errors,
//! the pass trace, pipeline statistics, clears and scissors.
mod common;

use common::ctx_on as ctx;
use waterlight::gl::objects::Sampling;
use waterlight::gl::*;

const IDENTITY: [f32; 16] = [1., 0., 0., 0., 0., 1., 0., 0., 0., 0., 1., 0., 0., 0., 0., 1.];

fn flat_program(c: &Context) -> RawProgram {
    RawProgram::new(
        c,
        waterlight::glsl!("common/flat.vert"),
        waterlight::glsl!("common/flat.frag"),
        &[("transform", UniformKind::Mat4), ("colour", UniformKind::Vec4)],
    )
    .unwrap()
}

/// 1000 additions of 0.1 into RGBA32F equal the sequential f32 sum exactly; RGBA16F would
/// give 84.06, so this also proves the target is 32-bit.
fn accumulation_is_exact(backend: BackendChoice) {
    let c = ctx(backend);
    let (w, h) = (8, 4);
    let target = FloatTarget::new(&c, "accum", w, h).unwrap();
    let vals: Vec<f32> = (0..w * h * 4).map(|i| 0.1 + 0.001 * i as f32).collect();
    let map = Texture2d::new(
        &c,
        w,
        h,
        TextureFormat::Rgba32f,
        Sampling {
            linear: false,
            repeat_s: false,
        },
        Some(&vals),
    )
    .unwrap();
    let acc = Accumulator::new(&c).unwrap();
    Pass::begin(
        &c,
        PassDesc {
            name: "clear",
            thesis: "-",
            target: &target,
            clear: Clear::ALL,
            state: RenderState::OVERWRITE,
        },
    )
    .unwrap()
    .end()
    .unwrap();
    for _ in 0..1000 {
        acc.add(&c, &target, &map, [1.0; 4], "test").unwrap();
    }
    let got = target.read_rgba(&c).unwrap();
    for (i, (&g, &v)) in got.iter().zip(&vals).enumerate() {
        let mut s = 0f32;
        for _ in 0..1000 {
            s += v;
        }
        assert_eq!(g, s, "texel component {i}: GPU sum {g} vs sequential f32 sum {s}");
    }
    assert!((got[0] - 100.0).abs() < 0.01, "1000 × 0.1 = {}", got[0]);
    // Multiply by blending: (DST_COLOR, ZERO).
    let half = vec![0.5f32; w * h * 4];
    let m2 = Texture2d::new(
        &c,
        w,
        h,
        TextureFormat::Rgba32f,
        Sampling {
            linear: false,
            repeat_s: false,
        },
        Some(&half),
    )
    .unwrap();
    acc.multiply(&c, &target, &m2, [1.0; 4], "test").unwrap();
    let prod = target.read_rgba(&c).unwrap();
    for (p, g) in prod.iter().zip(&got) {
        assert_eq!(*p, g * 0.5);
    }
}

#[test]
fn accumulation_exact_egl() {
    accumulation_is_exact(BackendChoice::Egl);
}

#[test]
fn accumulation_exact_osmesa() {
    accumulation_is_exact(BackendChoice::Osmesa);
}

fn quad(x0: f32, x1: f32, y0: f32, y1: f32, z: f32, ccw: bool) -> Vec<f32> {
    let (a, b, cc, d) = ([x0, y0, z], [x1, y0, z], [x1, y1, z], [x0, y1, z]);
    let tri = if ccw {
        [a, b, cc, a, cc, d]
    } else {
        [a, cc, b, a, d, cc]
    };
    tri.concat()
}

/// Figure 7: objects' depth in the Z-buffer; back faces of the sub-volume set stencil 1 where
/// they fail the depth test (lie behind the object); front faces draw where stencil = 1 and
/// they pass it (lie in front of the object), accumulating and resetting stencil.
/// Box: NDC x,y ∈ [−0.5, 0.5], z ∈ [−0.5, 0.5] on a 64×64 target = pixels 16..48.
/// Plane A (z = 0, x < 0) cuts the box; plane B (z = −0.8, x ≥ 0) lies in front of it.
/// Exactly the 16×32 pixels where A is inside the box get light; stencil ends all zero.
fn stencil_intersection(backend: BackendChoice) {
    let c = ctx(backend);
    let t = FloatTarget::new(&c, "caustics", 64, 64).unwrap();
    let prog = flat_program(&c);
    let mut objects = quad(-1.0, 0.0, -1.0, 1.0, 0.0, true);
    objects.extend(quad(0.0, 1.0, -1.0, 1.0, -0.8, true));
    let objects = Geometry::new(&c, "objects", Primitive::Triangles, &[(0, 3, &objects)], None).unwrap();
    let front = quad(-0.5, 0.5, -0.5, 0.5, -0.5, true);
    let back = quad(-0.5, 0.5, -0.5, 0.5, 0.5, false);
    let mut boxv = front.clone();
    boxv.extend(&back);
    let sub_volume = Geometry::new(&c, "sub-volume", Primitive::Triangles, &[(0, 3, &boxv)], None).unwrap();
    let u = |col: [f32; 4]| [("transform", Uniform::Mat4(IDENTITY)), ("colour", Uniform::Vec4(col))];
    let depth_write = RenderState {
        blend: None,
        depth: DepthState {
            test: Some(CompareFunc::Less),
            write: true,
        },
        stencil: None,
        color_mask: [false; 4],
        cull: None,
    };
    let mut p = Pass::begin(
        &c,
        PassDesc {
            name: "objects' depth",
            thesis: "fig. 7 step 1",
            target: &t,
            clear: Clear::ALL,
            state: depth_write,
        },
    )
    .unwrap();
    p.draw_raw(&prog, &objects, &u([0.0; 4]), 1).unwrap();
    p.end().unwrap();
    let back_state = RenderState {
        blend: None,
        depth: DepthState {
            test: Some(CompareFunc::Less),
            write: false,
        },
        stencil: Some(StencilState {
            func: CompareFunc::Always,
            reference: 1,
            mask: 0xff,
            fail: StencilOp::Keep,
            depth_fail: StencilOp::Replace,
            pass: StencilOp::Keep,
            write_mask: 0xff,
        }),
        color_mask: [false; 4],
        cull: Some(CullFace::Front),
    };
    let mut p = Pass::begin(
        &c,
        PassDesc {
            name: "back faces",
            thesis: "fig. 7 step 2",
            target: &t,
            clear: Clear::NONE,
            state: back_state,
        },
    )
    .unwrap();
    p.draw_raw(&prog, &sub_volume, &u([0.0; 4]), 1).unwrap();
    p.end().unwrap();
    let st = t.read_stencil(&c).unwrap();
    assert_eq!(
        st.iter().filter(|&&s| s == 1).count(),
        32 * 32,
        "stencil after back faces"
    );
    let front_state = RenderState {
        blend: Some(Blend::ADD),
        depth: DepthState {
            test: Some(CompareFunc::Less),
            write: false,
        },
        stencil: Some(StencilState {
            func: CompareFunc::Equal,
            reference: 1,
            mask: 0xff,
            fail: StencilOp::Keep,
            depth_fail: StencilOp::Zero,
            pass: StencilOp::Zero,
            write_mask: 0xff,
        }),
        color_mask: [true; 4],
        cull: Some(CullFace::Back),
    };
    let mut p = Pass::begin(
        &c,
        PassDesc {
            name: "front faces",
            thesis: "fig. 7 step 3",
            target: &t,
            clear: Clear::NONE,
            state: front_state,
        },
    )
    .unwrap();
    p.draw_raw(&prog, &sub_volume, &u([0.25, 0.5, 1.0, 1.0]), 1).unwrap();
    p.end().unwrap();
    let px = t.read_rgba(&c).unwrap();
    let lit: Vec<usize> = (0..64 * 64).filter(|&i| px[i * 4] > 0.0).collect();
    assert_eq!(lit.len(), 16 * 32, "lit pixels");
    for &i in &lit {
        let (x, y) = (i % 64, i / 64);
        assert!((16..32).contains(&x) && (16..48).contains(&y), "pixel ({x},{y}) lit");
        assert_eq!(&px[i * 4..i * 4 + 4], &[0.25, 0.5, 1.0, 1.0]);
    }
    assert!(t.read_stencil(&c).unwrap().iter().all(|&s| s == 0), "stencil reset");
}

#[test]
fn stencil_intersection_egl() {
    stencil_intersection(BackendChoice::Egl);
}

#[test]
fn stencil_intersection_osmesa() {
    stencil_intersection(BackendChoice::Osmesa);
}

#[test]
fn uniforms_checked_at_creation_and_draw() {
    let c = ctx(BackendChoice::Auto);
    let missing = RawProgram::new(
        &c,
        waterlight::glsl!("common/flat.vert"),
        waterlight::glsl!("common/flat.frag"),
        &[("transform", UniformKind::Mat4)],
    );
    let e = missing.err().expect("undeclared uniform must fail").to_string();
    assert!(e.contains("colour") && e.contains("not declared"), "{e}");
    let wrong = RawProgram::new(
        &c,
        waterlight::glsl!("common/flat.vert"),
        waterlight::glsl!("common/flat.frag"),
        &[("transform", UniformKind::Mat4), ("colour", UniformKind::Vec3)],
    );
    assert!(wrong.err().unwrap().to_string().contains("colour"));
    let extra = RawProgram::new(
        &c,
        waterlight::glsl!("common/flat.vert"),
        waterlight::glsl!("common/flat.frag"),
        &[
            ("transform", UniformKind::Mat4),
            ("colour", UniformKind::Vec4),
            ("ghost", UniformKind::Float),
        ],
    );
    assert!(extra.err().unwrap().to_string().contains("ghost"));
    // At draw time: every declared uniform must be set, with the declared type.
    let prog = flat_program(&c);
    let t = FloatTarget::new(&c, "t", 4, 4).unwrap();
    let g = Geometry::fullscreen_quad(&c).unwrap();
    let mut p = Pass::begin(
        &c,
        PassDesc {
            name: "x",
            thesis: "-",
            target: &t,
            clear: Clear::ALL,
            state: RenderState::OVERWRITE,
        },
    )
    .unwrap();
    let e = p
        .draw_raw(&prog, &g, &[("transform", Uniform::Mat4(IDENTITY))], 1)
        .unwrap_err()
        .to_string();
    assert!(e.contains("colour") && e.contains("not set"), "{e}");
    let e = p
        .draw_raw(
            &prog,
            &g,
            &[("transform", Uniform::Mat4(IDENTITY)), ("colour", Uniform::Float(1.0))],
            1,
        )
        .unwrap_err()
        .to_string();
    assert!(e.contains("does not match"), "{e}");
}

#[test]
fn compile_error_names_file_and_numbers_source() {
    let c = ctx(BackendChoice::Auto);
    let bad = ShaderSource {
        name: "glsl/test/broken.frag",
        text: "#version 330 core\nout vec4 o;\nvoid main() { o = undefined_thing; }\n",
    };
    let e = RawProgram::new(&c, waterlight::glsl!("common/flat.vert"), bad, &[])
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("glsl/test/broken.frag"), "{e}");
    assert!(e.contains("   3 | void main()"), "{e}");
}

#[test]
fn trace_records_full_state_of_each_pass() {
    let c = ctx(BackendChoice::Auto);
    c.enable_trace();
    let t = FloatTarget::new(&c, "accum", 4, 4).unwrap();
    let prog = flat_program(&c);
    let g = Geometry::fullscreen_quad(&c).unwrap();
    let state = RenderState {
        blend: Some(Blend::MULTIPLY),
        depth: DepthState {
            test: Some(CompareFunc::LessEqual),
            write: false,
        },
        stencil: Some(StencilState {
            func: CompareFunc::Equal,
            reference: 1,
            mask: 0xff,
            fail: StencilOp::Keep,
            depth_fail: StencilOp::Zero,
            pass: StencilOp::Zero,
            write_mask: 0xff,
        }),
        color_mask: [true, true, true, false],
        cull: Some(CullFace::Back),
    };
    let mut p = Pass::begin(
        &c,
        PassDesc {
            name: "demo",
            thesis: "§4.2 step 3",
            target: &t,
            clear: Clear::NONE,
            state,
        },
    )
    .unwrap();
    p.draw_raw(
        &prog,
        &g,
        &[
            ("transform", Uniform::Mat4(IDENTITY)),
            ("colour", Uniform::Vec4([1.0; 4])),
        ],
        3,
    )
    .unwrap();
    p.end().unwrap();
    let trace = c.take_trace().join("\n");
    for needle in [
        "pass 1: demo",
        "thesis: §4.2 step 3",
        "RGBA32F",
        "DEPTH24_STENCIL8",
        "src DST_COLOR, dst ZERO",
        "depth: test LEQUAL, write off",
        "func EQUAL ref 1 mask 0xff; ops sfail KEEP dpfail ZERO dppass ZERO",
        "colour mask: RGB-",
        "cull: BACK",
        "TRIANGLES 6 vertices × 3 instance(s)",
    ] {
        assert!(trace.contains(needle), "trace lacks `{needle}`:\n{trace}");
    }
}

#[test]
fn absurd_target_size_is_an_error() {
    let c = ctx(BackendChoice::Auto);
    let e = FloatTarget::new(&c, "huge", 1 << 20, 4).err().unwrap().to_string();
    assert!(e.contains("out of range"), "{e}");
    assert!(FloatTarget::new(&c, "zero", 0, 4).is_err());
}

/// With WATERLIGHT_GL_DEBUG set (ci/test.sh sets it), the context collects KHR_debug
/// messages, so a GL error reported through KHR_debug fails the pass that caused it.
#[test]
fn debug_output_is_on_in_tests() {
    std::env::set_var("WATERLIGHT_GL_DEBUG", "1");
    for b in [BackendChoice::Egl, BackendChoice::Osmesa] {
        let c = ctx(b);
        assert!(c.info().khr_debug, "{:?} offers KHR_debug", b);
        assert!(c.debug_output(), "{:?}: KHR_debug output enabled", b);
    }
}

/// The pipeline statistics the benchmark prints per pass (`Context::pipeline_counts`): two
/// triangles covering a 64 × 64 target are 2 primitives and at least its 4096 pixels of
/// fragment-shader invocations, at most the pixels of the 4 × 4 blocks each triangle touches
/// (llvmpipe shades whole blocks: 4096 + the 16 blocks on the diagonal, twice); one
/// more triangle over 512 pixels (36 blocks) adds 1 primitive and 512..=576 invocations.
/// Only with counting on (`Context::set_counting`).
#[test]
fn pipeline_counts_count_primitives_and_fragments() {
    let c = ctx(BackendChoice::Egl);
    let t = FloatTarget::new(&c, "counts", 64, 64).unwrap();
    // Off by default: nothing counted.
    let (_, off) = c.pipeline_counts(|| Ok::<(), GlError>(())).unwrap();
    assert!(off.is_none());
    c.set_counting(true);
    let prog = flat_program(&c);
    let full = quad(-1.0, 1.0, -1.0, 1.0, 0.0, true);
    let full = Geometry::new(&c, "full", Primitive::Triangles, &[(0, 3, &full)], None).unwrap();
    // Lower-left triangle of the lower-left quarter: (-1,-1), (0,-1), (-1,0).
    let tri = [-1.0f32, -1.0, 0.0, 0.0, -1.0, 0.0, -1.0, 0.0, 0.0];
    let tri = Geometry::new(&c, "tri", Primitive::Triangles, &[(0, 3, &tri)], None).unwrap();
    let u = [
        ("transform", Uniform::Mat4(IDENTITY)),
        ("colour", Uniform::Vec4([1.0; 4])),
    ];
    let desc = |name, target| PassDesc {
        name,
        thesis: "-",
        target,
        clear: Clear::ALL,
        state: RenderState::OVERWRITE,
    };
    let (_, one) = c
        .pipeline_counts(|| {
            let mut p = Pass::begin(&c, desc("full", &t))?;
            p.draw_raw(&prog, &full, &u, 1)?;
            p.end()
        })
        .unwrap();
    let (_, two) = c
        .pipeline_counts(|| {
            let mut p = Pass::begin(&c, desc("full and a triangle", &t))?;
            p.draw_raw(&prog, &full, &u, 1)?;
            p.draw_raw(&prog, &tri, &u, 1)?;
            p.end()
        })
        .unwrap();
    let (one, two) = (one.expect("pipeline statistics on llvmpipe"), two.unwrap());
    assert_eq!((one.primitives, two.primitives), (2, 3), "{one:?} {two:?}");
    assert_eq!((one.vertices, two.vertices), (6, 9), "{one:?} {two:?}");
    assert!((4096..=4096 + 16 * 16).contains(&one.fragments), "{one:?}");
    assert!(
        (512..=36 * 16).contains(&(two.fragments - one.fragments)),
        "{one:?} {two:?}"
    );
}

/// A pass into `target` that only clears (`clear`).
fn clearing(target: &FloatTarget, clear: Clear) -> PassDesc<'_> {
    PassDesc {
        name: "clear",
        thesis: "-",
        target,
        clear,
        state: RenderState::OVERWRITE,
    }
}

/// `Pass::clear_attachment` clears one colour attachment of a multiple-render-target FBO and
/// leaves the others as they were (the sliced object images clear only their aux image);
/// `Clear::DEPTH_STENCIL` clears no colour; an R32F target (`FloatTarget::red`, the shadow
/// maps) holds the red channel and says so in the trace.
#[test]
fn one_attachment_cleared_alone_and_red_targets() {
    let c = ctx(BackendChoice::Auto);
    let t = FloatTarget::with_attachments(&c, "two", 4, 3, 2).unwrap();
    let all = |v: f32| Clear {
        color: Some([v, v + 1.0, v + 2.0, v + 3.0]),
        depth: Some(1.0),
        stencil: Some(0),
    };
    let desc = |clear| clearing(&t, clear);
    Pass::begin(&c, desc(all(3.0))).unwrap().end().unwrap();
    let mut p = Pass::begin(&c, desc(Clear::DEPTH_STENCIL)).unwrap();
    p.clear_attachment(1, [0.5, 0.25, 0.125, 2.0]);
    p.end().unwrap();
    let a0 = t.read_rgba_at(&c, 0).unwrap();
    let a1 = t.read_rgba_at(&c, 1).unwrap();
    assert_eq!(a0.len(), 4 * 3 * 4);
    for (i, px) in a0.chunks_exact(4).enumerate() {
        assert_eq!(
            px,
            [3.0, 4.0, 5.0, 6.0],
            "attachment 0, texel {i}: left as cleared before"
        );
    }
    for (i, px) in a1.chunks_exact(4).enumerate() {
        assert_eq!(px, [0.5, 0.25, 0.125, 2.0], "attachment 1, texel {i}: cleared alone");
    }
    let r = FloatTarget::red(&c, "depth along the sun", 5, 2).unwrap();
    assert!(
        r.describe().contains("COLOR_ATTACHMENT0 R32F texture"),
        "{}",
        r.describe()
    );
    Pass::begin(
        &c,
        PassDesc {
            name: "far",
            thesis: "-",
            target: &r,
            clear: Clear {
                color: Some([1e30, 7.0, 8.0, 9.0]),
                depth: Some(1.0),
                stencil: Some(0),
            },
            state: RenderState::OVERWRITE,
        },
    )
    .unwrap()
    .end()
    .unwrap();
    assert_eq!(r.read_red(&c).unwrap(), vec![1e30; 10]);
    // Read as RGBA, an R32F texel is (r, 0, 0, 1): nothing but red is stored.
    assert_eq!(&r.read_rgba(&c).unwrap()[..4], &[1e30, 0.0, 0.0, 1.0]);
}

/// `Pass::clear_color_rect` clears every colour attachment inside its rectangle only (the
/// caustic atlas clears just the texels the object images read).
#[test]
fn a_scissored_clear_clears_its_rectangle_only() {
    let c = ctx(BackendChoice::Auto);
    let (w, h) = (5, 4);
    let t = FloatTarget::with_attachments(&c, "two", w, h, 2).unwrap();
    let desc = |clear| clearing(&t, clear);
    let five = Clear {
        color: Some([5.0; 4]),
        depth: Some(1.0),
        stencil: Some(0),
    };
    Pass::begin(&c, desc(five)).unwrap().end().unwrap();
    let mut p = Pass::begin(&c, desc(Clear::NONE)).unwrap();
    p.clear_color_rect([1, 2, 3, 1], [0.5; 4]);
    p.end().unwrap();
    for a in 0..2 {
        let got = t.read_rgba_at(&c, a).unwrap();
        for y in 0..h {
            for x in 0..w {
                let inside = (1..4).contains(&x) && y == 2;
                let want = if inside { 0.5 } else { 5.0 };
                assert_eq!(got[(y * w + x) * 4], want, "attachment {a}, texel ({x}, {y})");
            }
        }
    }
}

/// `Pass::set_scissor` limits the draws that follow to its rectangle, across state changes and
/// the pass's clears (which themselves ignore it: `clear_stencil` clears the whole stencil,
/// `clear_color_rect` its own rectangle), until lifted (figure 7's batches are scissored to the
/// tiles they can light).
#[test]
fn a_scissor_limits_the_draws_across_states_and_clears() {
    let c = ctx(BackendChoice::Auto);
    let (w, h) = (8, 6);
    let t = FloatTarget::new(&c, "scissored", w, h).unwrap();
    let prog = flat_program(&c);
    let full = quad(-1.0, 1.0, -1.0, 1.0, 0.0, true);
    let full = Geometry::new(&c, "full screen", Primitive::Triangles, &[(0, 3, &full)], None).unwrap();
    let u = [
        ("transform", Uniform::Mat4(IDENTITY)),
        ("colour", Uniform::Vec4([1.0; 4])),
    ];
    let add = RenderState::plain(Some(Blend::ADD), None, false, true);
    // The stencil 1 everywhere first.
    let mark = RenderState {
        stencil: Some(StencilState {
            func: CompareFunc::Always,
            reference: 1,
            mask: 0xff,
            fail: StencilOp::Keep,
            depth_fail: StencilOp::Keep,
            pass: StencilOp::Replace,
            write_mask: 0xff,
        }),
        ..add
    };
    let mut p = Pass::begin(&c, clearing(&t, Clear::ALL)).unwrap();
    p.set_state(mark);
    p.set_scissor(Some([2, 1, 3, 2])); // x 2..5, y 1..3
    p.draw_raw(&prog, &full, &u, 1).unwrap(); // 1 inside
    p.set_state(add);
    p.draw_raw(&prog, &full, &u, 1).unwrap(); // 2 inside: the scissor stayed
    p.clear_stencil(0);
    p.draw_raw(&prog, &full, &u, 1).unwrap(); // 3 inside
    p.clear_color_rect([0, 0, 1, 1], [7.0; 4]);
    p.draw_raw(&prog, &full, &u, 1).unwrap(); // 4 inside
    p.set_scissor(None);
    p.draw_raw(&prog, &full, &u, 1).unwrap(); // +1 everywhere
    p.end().unwrap();
    let got = t.read_rgba(&c).unwrap();
    for y in 0..h {
        for x in 0..w {
            let inside = (2..5).contains(&x) && (1..3).contains(&y);
            let want = match (x, y) {
                (0, 0) => 8.0,
                _ if inside => 5.0,
                _ => 1.0,
            };
            assert_eq!(got[(y * w + x) * 4], want, "pixel ({x}, {y})");
        }
    }
    // The stencil was set inside the rectangle only, and cleared whole by `clear_stencil`.
    assert!(
        t.read_stencil(&c).unwrap().iter().all(|&s| s == 0),
        "stencil cleared whole"
    );
}
