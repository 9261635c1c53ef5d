//! The float accumulation target: the thesis's accumulation buffer.
//!
//! One RGBA32F colour texture (so later passes can sample it) and a DEPTH24_STENCIL8
//! renderbuffer in one FBO (an R32F one for a shadow map's depth, [`FloatTarget::red`]).
//! Accumulation is additive blending (ONE, ONE) and map-by-map multiplication is (DST_COLOR,
//! ZERO) — see [`super::Blend`]. RGBA16F is never used for accumulation: it rounds toward zero
//! on every blend, whereas RGBA32F blending equals a sequential f32 sum.
use std::rc::Rc;

use glow::HasContext;

use super::objects::{Framebuffer, Renderbuffer, Sampling, Texture2d, TextureFormat};
use super::{Context, GlError};

/// A framebuffer of float colour textures (RGBA32F, or R32F) and a DEPTH24_STENCIL8
/// renderbuffer: what every pass draws into. Values are whatever the passes write (radiance
/// W m⁻² sr⁻¹ nm⁻¹, irradiance, depths), never clamped.
pub struct FloatTarget {
    fbo: Framebuffer,
    color: Texture2d,
    /// Further colour attachments (COLOR_ATTACHMENT1…), written by `out` locations 1….
    extra: Vec<Texture2d>,
    /// Shared with the targets made by [`FloatTarget::sharing_depth_stencil`].
    depth_stencil: Rc<Renderbuffer>,
    /// RGBA32F, or R32F for [`FloatTarget::red`].
    format: TextureFormat,
    /// Pixels across.
    pub width: usize,
    /// Pixels down.
    pub height: usize,
    /// Its name in the pass trace and errors.
    pub name: String,
}

impl FloatTarget {
    /// A target with one RGBA32F colour texture of `width` × `height` pixels.
    pub fn new(ctx: &Context, name: &str, width: usize, height: usize) -> Result<FloatTarget, GlError> {
        FloatTarget::with_attachments(ctx, name, width, height, 1)
    }

    /// A target with `attachments` RGBA32F colour textures (multiple render targets: fragment
    /// output location i writes attachment i), 1 ≤ attachments ≤ 4 (GL 3.3 guarantees 8).
    pub fn with_attachments(
        ctx: &Context,
        name: &str,
        width: usize,
        height: usize,
        attachments: usize,
    ) -> Result<FloatTarget, GlError> {
        FloatTarget::build(ctx, name, width, height, (attachments, TextureFormat::Rgba32f), None)
    }

    /// A target with one R32F colour texture: a shadow map's depth (a quarter of RGBA32F's
    /// bytes to clear and write; llvmpipe clears RGBA32F texel by texel). Sampled, it reads
    /// (r, 0, 0, 1).
    pub fn red(ctx: &Context, name: &str, width: usize, height: usize) -> Result<FloatTarget, GlError> {
        FloatTarget::build(ctx, name, width, height, (1, TextureFormat::R32f), None)
    }

    /// A target with one RGBA32F colour texture of its own and `other`'s depth-stencil buffer
    /// (its size): a pass into it tests against the depth and stencil that passes into
    /// `other` left, while sampling `other`'s colour textures (not attached here).
    pub fn sharing_depth_stencil(ctx: &Context, name: &str, other: &FloatTarget) -> Result<FloatTarget, GlError> {
        FloatTarget::build(
            ctx,
            name,
            other.width,
            other.height,
            (1, TextureFormat::Rgba32f),
            Some(other.depth_stencil.clone()),
        )
    }

    /// Makes and frees one RGBA32F target of `width` × `height` with its depth-stencil buffer:
    /// the largest allocation a pipeline makes at the image's size, tried before any work so
    /// that a size the GL limits allow and the driver cannot hold is refused first, naming the
    /// size ([`GlError::TargetTooLarge`]).
    pub fn probe(ctx: &Context, width: usize, height: usize) -> Result<(), GlError> {
        let too_large = |why: String| GlError::TargetTooLarge {
            width,
            height,
            gib: (width * height * 16) as f64 / (1u64 << 30) as f64,
            renderer: ctx.info().renderer.clone(),
            max: ctx.info().max_texture_size as usize,
            why,
        };
        match FloatTarget::new(ctx, "size probe", width, height) {
            Ok(_) => Ok(()),
            Err(GlError::Framebuffer { status, .. }) => {
                // The refused allocation may also have left GL_OUT_OF_MEMORY.
                let reported = match ctx.check_errors("the size probe") {
                    Err(GlError::Pass { errors, .. }) => format!("; {errors}"),
                    _ => String::new(),
                };
                Err(too_large(format!(
                    "its framebuffer is incomplete (status 0x{status:x}{reported})"
                )))
            }
            Err(GlError::Pass { errors, .. }) => Err(too_large(errors)),
            Err(e) => Err(e),
        }
    }

    fn build(
        ctx: &Context,
        name: &str,
        width: usize,
        height: usize,
        (attachments, format): (usize, TextureFormat),
        shared: Option<Rc<Renderbuffer>>,
    ) -> Result<FloatTarget, GlError> {
        if !(1..=4).contains(&attachments) {
            return Err(GlError::Invalid(format!(
                "render target `{name}`: {attachments} colour attachments (1..=4)"
            )));
        }
        let info = ctx.info();
        let max = (info.max_renderbuffer_size.min(info.max_texture_size))
            .min(info.max_viewport[0].min(info.max_viewport[1]))
            .max(1) as usize;
        if width == 0 || height == 0 || width > max || height > max {
            return Err(GlError::Size {
                what: format!("render target `{name}`"),
                width,
                height,
                max,
            });
        }
        let sampling = Sampling {
            linear: false,
            repeat_s: false,
        };
        let color = Texture2d::new(ctx, width, height, format, sampling, None)?;
        let extra = (1..attachments)
            .map(|_| Texture2d::new(ctx, width, height, format, sampling, None))
            .collect::<Result<Vec<_>, _>>()?;
        let ds = match shared {
            Some(ds) => ds,
            None => Rc::new(Renderbuffer::depth_stencil(ctx, width, height)?),
        };
        let fbo = Framebuffer::new(ctx)?;
        let gl = ctx.gl();
        // SAFETY: attaching objects of this context to a new FBO, then unbinding it.
        let status = unsafe {
            gl.bind_framebuffer(glow::FRAMEBUFFER, Some(fbo.id));
            gl.framebuffer_texture_2d(
                glow::FRAMEBUFFER,
                glow::COLOR_ATTACHMENT0,
                glow::TEXTURE_2D,
                Some(color.id),
                0,
            );
            for (i, t) in extra.iter().enumerate() {
                gl.framebuffer_texture_2d(
                    glow::FRAMEBUFFER,
                    glow::COLOR_ATTACHMENT1 + i as u32,
                    glow::TEXTURE_2D,
                    Some(t.id),
                    0,
                );
            }
            gl.framebuffer_renderbuffer(
                glow::FRAMEBUFFER,
                glow::DEPTH_STENCIL_ATTACHMENT,
                glow::RENDERBUFFER,
                Some(ds.id),
            );
            let s = gl.check_framebuffer_status(glow::FRAMEBUFFER);
            gl.bind_framebuffer(glow::FRAMEBUFFER, None);
            s
        };
        if status != glow::FRAMEBUFFER_COMPLETE {
            return Err(GlError::Framebuffer {
                name: name.into(),
                status,
            });
        }
        ctx.check_errors(&format!("creating target `{name}`"))?;
        Ok(FloatTarget {
            fbo,
            color,
            extra,
            depth_stencil: ds,
            format,
            width,
            height,
            name: name.into(),
        })
    }

    /// The colour attachment, for sampling in a later pass.
    pub fn color(&self) -> &Texture2d {
        &self.color
    }

    /// Colour attachment `i` (0 is [`FloatTarget::color`]).
    pub fn color_at(&self, i: usize) -> &Texture2d {
        if i == 0 {
            &self.color
        } else {
            &self.extra[i - 1]
        }
    }

    /// Number of colour attachments.
    pub fn attachments(&self) -> usize {
        1 + self.extra.len()
    }

    pub(crate) fn bind(&self, ctx: &Context) {
        let buffers: Vec<u32> = (0..self.attachments() as u32)
            .map(|i| glow::COLOR_ATTACHMENT0 + i)
            .collect();
        // SAFETY: binding our FBO and setting the viewport to its size.
        unsafe {
            let gl = ctx.gl();
            gl.bind_framebuffer(glow::FRAMEBUFFER, Some(self.fbo.id));
            gl.draw_buffers(&buffers);
            gl.viewport(0, 0, self.width as i32, self.height as i32);
        }
    }

    /// A one-line description for the pass trace.
    pub fn describe(&self) -> String {
        let colour = (0..self.attachments())
            .map(|i| format!("COLOR_ATTACHMENT{i}"))
            .collect::<Vec<_>>()
            .join(", ");
        format!(
            "FBO `{}` {}x{}: {colour} {} texture, DEPTH_STENCIL_ATTACHMENT DEPTH24_STENCIL8 renderbuffer",
            self.name,
            self.width,
            self.height,
            self.format.name()
        )
    }

    /// Reads the colour attachment back as RGBA f32, row 0 at the bottom (GL order).
    pub fn read_rgba(&self, ctx: &Context) -> Result<Vec<f32>, GlError> {
        self.read_rgba_at(ctx, 0)
    }

    /// Reads colour attachment `i` back as RGBA f32, row 0 at the bottom.
    pub fn read_rgba_at(&self, ctx: &Context, i: usize) -> Result<Vec<f32>, GlError> {
        self.read_at(ctx, i, glow::RGBA, 4)
    }

    /// Reads the red channel of the colour attachment back, one f32 a texel, row 0 at the
    /// bottom (a quarter of [`FloatTarget::read_rgba`]'s bytes: a shadow map's depth).
    ///
    /// On ES 3.0 glReadPixels of a float buffer is guaranteed for `RGBA`/`FLOAT` only (with
    /// `EXT_color_buffer_float`), so there the texels are read as RGBA and the red channel
    /// kept: the same floats, four times the bytes.
    pub fn read_red(&self, ctx: &Context) -> Result<Vec<f32>, GlError> {
        if ctx.profile() == super::Profile::Es30 {
            let rgba = self.read_at(ctx, 0, glow::RGBA, 4)?;
            return Ok(rgba.chunks_exact(4).map(|t| t[0]).collect());
        }
        self.read_at(ctx, 0, glow::RED, 1)
    }

    fn read_at(&self, ctx: &Context, i: usize, format: u32, channels: usize) -> Result<Vec<f32>, GlError> {
        if i >= self.attachments() {
            return Err(GlError::Invalid(format!(
                "target `{}` has no attachment {i}",
                self.name
            )));
        }
        let mut out = vec![0f32; self.width * self.height * channels];
        // SAFETY: `out` holds width × height × channels floats; PACK_ALIGNMENT 4 matches f32
        // rows.
        unsafe {
            let gl = ctx.gl();
            gl.bind_framebuffer(glow::READ_FRAMEBUFFER, Some(self.fbo.id));
            gl.read_buffer(glow::COLOR_ATTACHMENT0 + i as u32);
            gl.pixel_store_i32(glow::PACK_ALIGNMENT, 4);
            let bytes = std::slice::from_raw_parts_mut(out.as_mut_ptr() as *mut u8, out.len() * 4);
            gl.read_pixels(
                0,
                0,
                self.width as i32,
                self.height as i32,
                format,
                glow::FLOAT,
                glow::PixelPackData::Slice(Some(bytes)),
            );
            gl.bind_framebuffer(glow::READ_FRAMEBUFFER, None);
        }
        ctx.check_errors(&format!("reading back `{}`", self.name))?;
        Ok(out)
    }

    /// Reads the stencil buffer back (row 0 at the bottom), for tests and debugging. Desktop
    /// GL only (`glReadPixels(STENCIL_INDEX)`, which ES 3.0 lacks): an error on
    /// [`Profile::Es30`](super::Profile::Es30). No pass reads the stencil back.
    pub fn read_stencil(&self, ctx: &Context) -> Result<Vec<u8>, GlError> {
        if ctx.profile() == super::Profile::Es30 {
            return Err(GlError::Invalid(format!(
                "reading the stencil of `{}`: glReadPixels(STENCIL_INDEX) is desktop GL only (not in OpenGL ES 3.0)",
                self.name
            )));
        }
        let mut out = vec![0u8; self.width * self.height];
        // SAFETY: `out` holds width × height bytes with PACK_ALIGNMENT 1.
        unsafe {
            let gl = ctx.gl();
            gl.bind_framebuffer(glow::READ_FRAMEBUFFER, Some(self.fbo.id));
            gl.pixel_store_i32(glow::PACK_ALIGNMENT, 1);
            gl.read_pixels(
                0,
                0,
                self.width as i32,
                self.height as i32,
                glow::STENCIL_INDEX,
                glow::UNSIGNED_BYTE,
                glow::PixelPackData::Slice(Some(&mut out)),
            );
            gl.pixel_store_i32(glow::PACK_ALIGNMENT, 4);
            gl.bind_framebuffer(glow::READ_FRAMEBUFFER, None);
        }
        ctx.check_errors(&format!("reading stencil of `{}`", self.name))?;
        Ok(out)
    }
}
