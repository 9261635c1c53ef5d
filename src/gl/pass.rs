//! Running a pass: bind the target, clear, apply the whole state, draw, check for errors, and
//! record it for `--trace-passes`.
use glow::HasContext;

use super::host::HostTarget;
use super::objects::Geometry;
use super::program::{Program, RawProgram, Uniform, UniformSet, Uniforms};
use super::state::RenderState;
use super::target::FloatTarget;
use super::{Context, GlError};

/// What a pass draws into: waterlight's own [`FloatTarget`] or a [`HostTarget`] (a texture or
/// framebuffer the host owns).
pub trait RenderTarget {
    /// Binds the framebuffer for drawing, with its draw buffers and viewport.
    fn bind_for_pass(&self, ctx: &Context);
    /// A one-line description for the pass trace.
    fn describe(&self) -> String;
}

impl RenderTarget for FloatTarget {
    fn bind_for_pass(&self, ctx: &Context) {
        self.bind(ctx);
    }
    fn describe(&self) -> String {
        FloatTarget::describe(self)
    }
}

impl RenderTarget for HostTarget {
    fn bind_for_pass(&self, ctx: &Context) {
        self.bind(ctx);
    }
    fn describe(&self) -> String {
        HostTarget::describe(self)
    }
}

/// What a pass clears before drawing (with all write masks on, whatever the pass's state).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Clear {
    /// Every colour attachment to this RGBA value, or left.
    pub color: Option<[f32; 4]>,
    /// The depth buffer to this depth (0..=1, 1 the far plane), or left.
    pub depth: Option<f32>,
    /// The stencil buffer to this value, or left.
    pub stencil: Option<i32>,
}

impl Clear {
    /// Clears nothing: the pass draws over what the target holds.
    pub const NONE: Clear = Clear {
        color: None,
        depth: None,
        stencil: None,
    };
    /// Colour to 0, depth to 1, stencil to 0.
    pub const ALL: Clear = Clear {
        color: Some([0.0; 4]),
        depth: Some(1.0),
        stencil: Some(0),
    };
    /// Depth and stencil only: for targets whose colour is read only where this pass writes
    /// it (the stencil or another attachment says where).
    pub const DEPTH_STENCIL: Clear = Clear {
        color: None,
        depth: Some(1.0),
        stencil: Some(0),
    };
}

/// A pass: its name, the thesis step it implements, its target, clear and render state.
pub struct PassDesc<'a> {
    /// The pass's name in the trace, the timings and errors.
    pub name: &'a str,
    /// The thesis step it implements (`§3.2 single scattering`), for the trace.
    pub thesis: &'a str,
    /// Where it draws: a float target of waterlight's or a host's target.
    pub target: &'a dyn RenderTarget,
    /// What it clears first.
    pub clear: Clear,
    /// Its whole render state.
    pub state: RenderState,
}

/// A pass in progress; created by [`Pass::begin`], finished by [`Pass::end`].
pub struct Pass<'a> {
    ctx: &'a Context,
    desc: PassDesc<'a>,
    /// The state now applied (the pass's, or the last [`Pass::set_state`]).
    state: RenderState,
    /// The scissor rectangle now applied ([`Pass::set_scissor`]; None: off).
    scissor: Option<[usize; 4]>,
    draws: Vec<String>,
}

impl<'a> Pass<'a> {
    /// Starts a pass: checks for earlier GL errors, binds the target, clears it and applies
    /// the pass's state.
    pub fn begin(ctx: &'a Context, desc: PassDesc<'a>) -> Result<Pass<'a>, GlError> {
        ctx.check_errors(&format!("before pass `{}`", desc.name))?;
        desc.target.bind_for_pass(ctx);
        let gl = ctx.gl();
        let c = desc.clear;
        let mut bits = 0;
        // SAFETY: clearing the bound FBO with every write mask on, then applying the state.
        unsafe {
            gl.disable(glow::SCISSOR_TEST);
            if let Some(col) = c.color {
                gl.color_mask(true, true, true, true);
                gl.clear_color(col[0], col[1], col[2], col[3]);
                bits |= glow::COLOR_BUFFER_BIT;
            }
            if let Some(d) = c.depth {
                gl.depth_mask(true);
                // glClearDepth on desktop GL, glClearDepthf on ES (glow picks).
                gl.clear_depth(d as f64);
                bits |= glow::DEPTH_BUFFER_BIT;
            }
            if let Some(s) = c.stencil {
                gl.stencil_mask(0xff);
                gl.clear_stencil(s);
                bits |= glow::STENCIL_BUFFER_BIT;
            }
            if bits != 0 {
                gl.clear(bits);
            }
        }
        desc.state.apply(gl);
        Ok(Pass {
            ctx,
            state: desc.state,
            scissor: None,
            desc,
            draws: Vec::new(),
        })
    }

    /// Draws `geometry` with `program`, every uniform set from the fields of `uniforms`.
    pub fn draw<U: UniformSet>(
        &mut self,
        program: &Program<U>,
        geometry: &Geometry,
        uniforms: &U::Of<'_>,
        instances: usize,
    ) -> Result<(), GlError> {
        self.draw_raw(program.raw(), geometry, &uniforms.values(), instances)
    }

    /// Draws elements `first..first + count` of `geometry` with `program` (see
    /// [`Pass::draw_range_raw`]), every uniform set from the fields of `uniforms`.
    pub fn draw_range<U: UniformSet>(
        &mut self,
        program: &Program<U>,
        geometry: &Geometry,
        uniforms: &U::Of<'_>,
        first: usize,
        count: usize,
    ) -> Result<(), GlError> {
        self.draw_range_raw(program.raw(), geometry, &uniforms.values(), first, count)
    }

    /// Draws `geometry` with an untyped `program`, setting every declared uniform from the
    /// `(name, value)` list `uniforms`.
    pub fn draw_raw(
        &mut self,
        program: &RawProgram,
        geometry: &Geometry,
        uniforms: &[(&str, Uniform)],
        instances: usize,
    ) -> Result<(), GlError> {
        program.bind(uniforms)?;
        geometry.draw(instances.max(1));
        program.unbind();
        self.draws.push(format!(
            "  draw: {} {} vertices × {} instance(s), geometry `{}`, program {}",
            geometry.primitive.name(),
            geometry.count,
            instances.max(1),
            geometry.name,
            program.name
        ));
        Ok(())
    }

    /// Draws elements `first..first + count` of `geometry` (indices when indexed) with
    /// `program`: many draws of one uploaded geometry inside one pass (no framebuffer rebind,
    /// which on llvmpipe flushes and rasterises the scene so far).
    pub fn draw_range_raw(
        &mut self,
        program: &RawProgram,
        geometry: &Geometry,
        uniforms: &[(&str, Uniform)],
        first: usize,
        count: usize,
    ) -> Result<(), GlError> {
        program.bind(uniforms)?;
        geometry.draw_range(first, count);
        program.unbind();
        if self.ctx.tracing() {
            self.draws.push(format!(
                "  draw: {} elements {first}..{} of geometry `{}`, program {}",
                geometry.primitive.name(),
                first + count,
                geometry.name,
                program.name
            ));
        }
        Ok(())
    }

    /// Changes the render state between draws of the pass (recorded in the trace); the
    /// scissor rectangle stays.
    pub fn set_state(&mut self, state: RenderState) {
        self.state = state;
        self.reapply();
        if self.ctx.tracing() {
            self.draws.push(format!("  state →\n{}", state.describe()));
        }
    }

    /// Limits the following draws to the rectangle `[x, y, width, height]` (pixels from the
    /// lower left; glScissor), or lifts the limit (None), until the next call; the clears of
    /// the pass ignore it.
    pub fn set_scissor(&mut self, rect: Option<[usize; 4]>) {
        if rect == self.scissor {
            return;
        }
        self.scissor = rect;
        self.reapply();
        if self.ctx.tracing() {
            self.draws.push(match rect {
                Some([x, y, w, h]) => format!("  scissor → x {x}, y {y}, {w} × {h}"),
                None => "  scissor → off".to_string(),
            });
        }
    }

    /// Applies the current state and scissor (after a clear changed the masks).
    fn reapply(&self) {
        let gl = self.ctx.gl();
        self.state.apply(gl); // scissor off
        if let Some([x, y, w, h]) = self.scissor {
            // SAFETY: setting the scissor rectangle of the bound FBO.
            unsafe {
                gl.enable(glow::SCISSOR_TEST);
                gl.scissor(x as i32, y as i32, w as i32, h as i32);
            }
        }
    }

    /// Clears the stencil to `value` between draws (all stencil bits, the whole target: no
    /// scissor), then re-applies the current state and scissor.
    pub fn clear_stencil(&mut self, value: i32) {
        let gl = self.ctx.gl();
        // SAFETY: clearing the bound FBO's stencil with its write mask on and no scissor.
        unsafe {
            gl.disable(glow::SCISSOR_TEST);
            gl.stencil_mask(0xff);
            gl.clear_stencil(value);
            gl.clear(glow::STENCIL_BUFFER_BIT);
        }
        self.reapply();
        if self.ctx.tracing() {
            self.draws.push(format!("  clear: stencil {value}"));
        }
    }

    /// Clears colour attachment `i` alone to `value` (glClearBufferfv, all channels, no
    /// scissor), then re-applies the current state: for a pass that begins clearing only depth
    /// and stencil because it reads an attachment only where another says it was written.
    pub fn clear_attachment(&mut self, i: usize, value: [f32; 4]) {
        let gl = self.ctx.gl();
        // SAFETY: clearing a draw buffer of the bound FBO with its colour mask on, no scissor.
        unsafe {
            gl.disable(glow::SCISSOR_TEST);
            gl.color_mask(true, true, true, true);
            gl.clear_buffer_f32_slice(glow::COLOR, i as u32, &value);
        }
        self.reapply();
        if self.ctx.tracing() {
            self.draws
                .push(format!("  clear: COLOR_ATTACHMENT{i} only, colour {value:?}"));
        }
    }

    /// Clears every colour attachment to `value` inside the rectangle `[x, y, width, height]`
    /// (pixels from the lower left; a scissored glClear), then re-applies the current state
    /// and scissor: for a target of which a pass reads only known parts.
    pub fn clear_color_rect(&mut self, [x, y, w, h]: [usize; 4], value: [f32; 4]) {
        let gl = self.ctx.gl();
        // SAFETY: a scissored colour clear of the bound FBO with its colour mask on.
        unsafe {
            gl.enable(glow::SCISSOR_TEST);
            gl.scissor(x as i32, y as i32, w as i32, h as i32);
            gl.color_mask(true, true, true, true);
            gl.clear_color(value[0], value[1], value[2], value[3]);
            gl.clear(glow::COLOR_BUFFER_BIT);
        }
        self.reapply();
        if self.ctx.tracing() {
            self.draws.push(format!(
                "  clear: colour {value:?} in x {x}, y {y}, {w} × {h} (scissored)"
            ));
        }
    }

    /// Ends the pass: restores the neutral state, records the trace and checks GL errors.
    pub fn end(self) -> Result<(), GlError> {
        let d = &self.desc;
        // SAFETY: lifting the scissor, unbinding the FBO.
        unsafe {
            self.ctx.gl().disable(glow::SCISSOR_TEST);
            self.ctx.gl().bind_framebuffer(glow::FRAMEBUFFER, None);
        }
        self.ctx.record_trace(|n| {
            let c = d.clear;
            let clear = match (c.color, c.depth, c.stencil) {
                (None, None, None) => "none".to_string(),
                _ => [
                    c.color.map(|v| format!("colour {v:?}")),
                    c.depth.map(|v| format!("depth {v}")),
                    c.stencil.map(|v| format!("stencil {v}")),
                ]
                .into_iter()
                .flatten()
                .collect::<Vec<_>>()
                .join(", "),
            };
            format!(
                "pass {n}: {}\n  thesis: {}\n  target: {}\n  clear: {clear}\n{}{}\n",
                d.name,
                d.thesis,
                d.target.describe(),
                d.state.describe(),
                self.draws.join("\n")
            )
        });
        self.ctx.check_errors(&format!("pass `{}`", d.name))
    }
}
