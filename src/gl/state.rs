//! The whole render state of a pass. Every pass states all of it; `RenderState::apply` sets
//! every piece (nothing is inherited from the pass before), and [`RenderState::describe`] writes
//! the same values for `--trace-passes`, so the trace cannot drift from what runs.
use std::fmt::Write;

use glow::HasContext;

/// A blend factor (glBlendFunc's GL_ZERO, …).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BlendFactor {
    /// 0.
    Zero,
    /// 1.
    One,
    /// The destination's colour.
    DstColor,
    /// The source's alpha.
    SrcAlpha,
    /// 1 − the source's alpha.
    OneMinusSrcAlpha,
}

impl BlendFactor {
    fn gl(self) -> u32 {
        match self {
            BlendFactor::Zero => glow::ZERO,
            BlendFactor::One => glow::ONE,
            BlendFactor::DstColor => glow::DST_COLOR,
            BlendFactor::SrcAlpha => glow::SRC_ALPHA,
            BlendFactor::OneMinusSrcAlpha => glow::ONE_MINUS_SRC_ALPHA,
        }
    }
    fn name(self) -> &'static str {
        match self {
            BlendFactor::Zero => "ZERO",
            BlendFactor::One => "ONE",
            BlendFactor::DstColor => "DST_COLOR",
            BlendFactor::SrcAlpha => "SRC_ALPHA",
            BlendFactor::OneMinusSrcAlpha => "ONE_MINUS_SRC_ALPHA",
        }
    }
}

/// Blending with equation FUNC_ADD: dst = src·src_factor + dst·dst_factor (same for alpha).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Blend {
    /// Factor on the fragment's value.
    pub src: BlendFactor,
    /// Factor on the value in the target.
    pub dst: BlendFactor,
}

impl Blend {
    /// Accumulate: dst += src (the accumulation buffer's ADD).
    pub const ADD: Blend = Blend {
        src: BlendFactor::One,
        dst: BlendFactor::One,
    };
    /// Multiply: dst *= src (map-by-map multiplication by blending).
    pub const MULTIPLY: Blend = Blend {
        src: BlendFactor::DstColor,
        dst: BlendFactor::Zero,
    };
}

/// A depth or stencil comparison (GL_NEVER, GL_LESS, …): for depth, the fragment's depth
/// against the stored one; for stencil, the reference against the stored value (both masked).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CompareFunc {
    /// Never passes.
    Never,
    /// Passes if less.
    Less,
    /// Passes if equal.
    Equal,
    /// Passes if less or equal.
    LessEqual,
    /// Passes if greater.
    Greater,
    /// Passes if not equal.
    NotEqual,
    /// Passes if greater or equal.
    GreaterEqual,
    /// Always passes.
    Always,
}

impl CompareFunc {
    fn gl(self) -> u32 {
        match self {
            CompareFunc::Never => glow::NEVER,
            CompareFunc::Less => glow::LESS,
            CompareFunc::Equal => glow::EQUAL,
            CompareFunc::LessEqual => glow::LEQUAL,
            CompareFunc::Greater => glow::GREATER,
            CompareFunc::NotEqual => glow::NOTEQUAL,
            CompareFunc::GreaterEqual => glow::GEQUAL,
            CompareFunc::Always => glow::ALWAYS,
        }
    }
    fn name(self) -> &'static str {
        match self {
            CompareFunc::Never => "NEVER",
            CompareFunc::Less => "LESS",
            CompareFunc::Equal => "EQUAL",
            CompareFunc::LessEqual => "LEQUAL",
            CompareFunc::Greater => "GREATER",
            CompareFunc::NotEqual => "NOTEQUAL",
            CompareFunc::GreaterEqual => "GEQUAL",
            CompareFunc::Always => "ALWAYS",
        }
    }
}

/// What a stencil test does to the stored value (GL_KEEP, …), through the write mask.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StencilOp {
    /// Leaves it.
    Keep,
    /// Sets it to 0.
    Zero,
    /// Sets it to the reference value.
    Replace,
    /// Adds 1, clamped at the maximum (255).
    Incr,
    /// Subtracts 1, clamped at 0.
    Decr,
    /// Inverts its bits.
    Invert,
}

impl StencilOp {
    fn gl(self) -> u32 {
        match self {
            StencilOp::Keep => glow::KEEP,
            StencilOp::Zero => glow::ZERO,
            StencilOp::Replace => glow::REPLACE,
            StencilOp::Incr => glow::INCR,
            StencilOp::Decr => glow::DECR,
            StencilOp::Invert => glow::INVERT,
        }
    }
    fn name(self) -> &'static str {
        match self {
            StencilOp::Keep => "KEEP",
            StencilOp::Zero => "ZERO",
            StencilOp::Replace => "REPLACE",
            StencilOp::Incr => "INCR",
            StencilOp::Decr => "DECR",
            StencilOp::Invert => "INVERT",
        }
    }
}

/// Depth test (None = GL_DEPTH_TEST disabled) and depth writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct DepthState {
    /// The comparison, None for no depth test.
    pub test: Option<CompareFunc>,
    /// Whether passing fragments write their depth.
    pub write: bool,
}

/// Stencil test for both faces: passes where (ref & mask) func (stencil & mask).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct StencilState {
    /// The comparison of the reference with the stored value.
    pub func: CompareFunc,
    /// The reference value (8 bits are stored).
    pub reference: i32,
    /// Mask on the reference and the stored value before the comparison.
    pub mask: u32,
    /// What a fragment failing the stencil test does.
    pub fail: StencilOp,
    /// What a fragment passing the stencil test and failing the depth test does.
    pub depth_fail: StencilOp,
    /// What a fragment passing both does.
    pub pass: StencilOp,
    /// The bits the ops may write.
    pub write_mask: u32,
}

/// Which faces are culled (counter-clockwise is front).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CullFace {
    /// Front faces.
    Front,
    /// Back faces.
    Back,
}

/// Everything a pass sets. There is no `Default`: each pass writes its state out.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RenderState {
    /// Blending, None to overwrite.
    pub blend: Option<Blend>,
    /// The depth test and depth writes.
    pub depth: DepthState,
    /// The stencil test, None for none.
    pub stencil: Option<StencilState>,
    /// Which of R, G, B, A are written.
    pub color_mask: [bool; 4],
    /// Face culling, None for none.
    pub cull: Option<CullFace>,
}

impl RenderState {
    /// No stencil, no culling: `blend`, the depth test `depth` (None: off) with depth writes
    /// `write`, and all colour channels written or none (`colour`).
    pub const fn plain(blend: Option<Blend>, depth: Option<CompareFunc>, write: bool, colour: bool) -> RenderState {
        RenderState {
            blend,
            depth: DepthState { test: depth, write },
            stencil: None,
            color_mask: [colour; 4],
            cull: None,
        }
    }

    /// Additive blending (ONE, ONE) into every channel, no depth or stencil: accumulating
    /// contributions into a float target.
    pub const ADDITIVE: RenderState = RenderState::plain(Some(Blend::ADD), None, false, true);

    /// Opaque drawing with no depth or stencil: a full-screen image pass.
    pub const OVERWRITE: RenderState = RenderState {
        blend: None,
        depth: DepthState {
            test: None,
            write: false,
        },
        stencil: None,
        color_mask: [true; 4],
        cull: None,
    };

    /// Opaque drawing with the depth test (LESS) and depth writes: geometry that hides what is
    /// behind it, e.g. the water surface mesh.
    pub const OPAQUE_DEPTH: RenderState = RenderState {
        blend: None,
        depth: DepthState {
            test: Some(CompareFunc::Less),
            write: true,
        },
        stencil: None,
        color_mask: [true; 4],
        cull: None,
    };

    /// Sets every piece of GL state this type covers.
    pub(crate) fn apply(&self, gl: &glow::Context) {
        // SAFETY: state setters on the current context with valid enums.
        unsafe {
            match self.blend {
                Some(b) => {
                    gl.enable(glow::BLEND);
                    gl.blend_equation(glow::FUNC_ADD);
                    gl.blend_func(b.src.gl(), b.dst.gl());
                }
                None => gl.disable(glow::BLEND),
            }
            match self.depth.test {
                Some(f) => {
                    gl.enable(glow::DEPTH_TEST);
                    gl.depth_func(f.gl());
                }
                None => gl.disable(glow::DEPTH_TEST),
            }
            gl.depth_mask(self.depth.write);
            match self.stencil {
                Some(s) => {
                    gl.enable(glow::STENCIL_TEST);
                    gl.stencil_func(s.func.gl(), s.reference, s.mask);
                    gl.stencil_op(s.fail.gl(), s.depth_fail.gl(), s.pass.gl());
                    gl.stencil_mask(s.write_mask);
                }
                None => {
                    gl.disable(glow::STENCIL_TEST);
                    gl.stencil_mask(0);
                }
            }
            let m = self.color_mask;
            gl.color_mask(m[0], m[1], m[2], m[3]);
            match self.cull {
                Some(f) => {
                    gl.enable(glow::CULL_FACE);
                    gl.front_face(glow::CCW);
                    gl.cull_face(match f {
                        CullFace::Front => glow::FRONT,
                        CullFace::Back => glow::BACK,
                    });
                }
                None => gl.disable(glow::CULL_FACE),
            }
            gl.disable(glow::SCISSOR_TEST);
        }
    }

    /// The state in plain GL terms, one item a line, for `--trace-passes`.
    pub fn describe(&self) -> String {
        let mut s = String::new();
        match self.blend {
            Some(b) => writeln!(
                s,
                "  blend: enabled, equation FUNC_ADD, src {}, dst {}",
                b.src.name(),
                b.dst.name()
            ),
            None => writeln!(s, "  blend: disabled"),
        }
        .ok();
        match self.depth.test {
            Some(f) => writeln!(s, "  depth: test {}, write {}", f.name(), on(self.depth.write)),
            None => writeln!(s, "  depth: test disabled, write {}", on(self.depth.write)),
        }
        .ok();
        match self.stencil {
            Some(st) => writeln!(
                s,
                "  stencil: func {} ref {} mask 0x{:02x}; ops sfail {} dpfail {} dppass {}; write mask 0x{:02x}",
                st.func.name(),
                st.reference,
                st.mask,
                st.fail.name(),
                st.depth_fail.name(),
                st.pass.name(),
                st.write_mask
            ),
            None => writeln!(s, "  stencil: disabled, write mask 0x00"),
        }
        .ok();
        let m = self.color_mask;
        let ch: String = ["R", "G", "B", "A"]
            .iter()
            .zip(m)
            .map(|(c, e)| if e { *c } else { "-" })
            .collect();
        writeln!(s, "  colour mask: {ch}").ok();
        match self.cull {
            Some(CullFace::Front) => writeln!(s, "  cull: FRONT (front face CCW)"),
            Some(CullFace::Back) => writeln!(s, "  cull: BACK (front face CCW)"),
            None => writeln!(s, "  cull: disabled"),
        }
        .ok();
        s
    }
}

fn on(b: bool) -> &'static str {
    if b {
        "on"
    } else {
        "off"
    }
}
