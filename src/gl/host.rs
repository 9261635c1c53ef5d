//! The host's own texture or framebuffer as the target of a waterlight pass ([`HostTarget`]).
use glow::HasContext;

use super::objects::Framebuffer;
use super::{Context, GlError};

/// What a [`HostTarget`] draws into.
enum Destination {
    /// The host's texture, attached to a framebuffer of waterlight's (deleted on drop; the
    /// texture is not).
    Texture { fbo: Framebuffer, texture: u32 },
    /// The host's framebuffer (0: the default framebuffer), never deleted by waterlight.
    Framebuffer(Option<glow::Framebuffer>),
}

/// A texture or framebuffer the host owns, as the target of a waterlight pass
/// ([`crate::gl::Pass`]): waterlight binds it, draws and leaves its contents to the host.
pub struct HostTarget {
    destination: Destination,
    /// Where the pass draws, `[x, y, width, height]` in pixels from the lower left.
    viewport: [usize; 4],
    /// The name in the pass trace.
    pub name: String,
}

impl HostTarget {
    /// The host's RGBA32F 2D texture `texture` (its GL name in this context) of
    /// `width` × `height` texels, level 0: waterlight draws into all of it through a framebuffer
    /// of its own. Refused when `texture` is no texture of this context or not RGBA32F. Runs as
    /// a guest in the context ([`Context::as_guest`]).
    pub fn texture(ctx: &Context, texture: u32, width: usize, height: usize) -> Result<HostTarget, GlError> {
        ctx.as_guest(|| HostTarget::attach(ctx, texture, width, height))
    }

    fn attach(ctx: &Context, texture: u32, width: usize, height: usize) -> Result<HostTarget, GlError> {
        let name = format!("host texture {texture}");
        let id = std::num::NonZeroU32::new(texture)
            .map(glow::NativeTexture)
            .ok_or_else(|| GlError::Invalid("host target: texture name 0".into()))?;
        check_size(ctx, &name, width, height)?;
        let gl = ctx.gl();
        // SAFETY: a query on a name of the current context.
        if !unsafe { gl.is_texture(id) } {
            return Err(GlError::Invalid(format!(
                "{name}: not a texture of the current context (glIsTexture)"
            )));
        }
        let fbo = Framebuffer::new(ctx)?;
        // SAFETY: attaching the host's texture (checked above) to our new FBO, querying the
        // attachment, and unbinding (the caller's state is restored by `Context::as_guest`).
        let (status, float32) = unsafe {
            gl.bind_framebuffer(glow::FRAMEBUFFER, Some(fbo.id));
            gl.framebuffer_texture_2d(
                glow::FRAMEBUFFER,
                glow::COLOR_ATTACHMENT0,
                glow::TEXTURE_2D,
                Some(id),
                0,
            );
            let status = gl.check_framebuffer_status(glow::FRAMEBUFFER);
            let query = |p| gl.get_framebuffer_attachment_parameter_i32(glow::FRAMEBUFFER, glow::COLOR_ATTACHMENT0, p);
            let float32 = status == glow::FRAMEBUFFER_COMPLETE
                && query(glow::FRAMEBUFFER_ATTACHMENT_COMPONENT_TYPE) as u32 == glow::FLOAT
                && [
                    glow::FRAMEBUFFER_ATTACHMENT_RED_SIZE,
                    glow::FRAMEBUFFER_ATTACHMENT_GREEN_SIZE,
                    glow::FRAMEBUFFER_ATTACHMENT_BLUE_SIZE,
                    glow::FRAMEBUFFER_ATTACHMENT_ALPHA_SIZE,
                ]
                .into_iter()
                .all(|p| query(p) == 32);
            gl.bind_framebuffer(glow::FRAMEBUFFER, None);
            (status, float32)
        };
        ctx.check_errors(&format!("attaching {name}"))?;
        if status != glow::FRAMEBUFFER_COMPLETE {
            return Err(GlError::Framebuffer { name, status });
        }
        if !float32 {
            return Err(GlError::Invalid(format!("{name}: not RGBA32F")));
        }
        Ok(HostTarget {
            destination: Destination::Texture { fbo, texture },
            viewport: [0, 0, width, height],
            name,
        })
    }

    /// The host's framebuffer `framebuffer` (its GL name in this context; 0 for the default
    /// framebuffer), drawn in the rectangle `viewport` = `[x, y, width, height]` (pixels from
    /// the lower left), with the draw buffers the host gave it. Values are written as they are
    /// (a fixed-point attachment clamps them to [0, 1]).
    pub fn framebuffer(ctx: &Context, framebuffer: u32, viewport: [usize; 4]) -> Result<HostTarget, GlError> {
        let name = format!("host framebuffer {framebuffer}");
        check_size(ctx, &name, viewport[2], viewport[3])?;
        let fbo = std::num::NonZeroU32::new(framebuffer).map(glow::NativeFramebuffer);
        if let Some(id) = fbo {
            // SAFETY: a query on a name of the current context.
            if !unsafe { ctx.gl().is_framebuffer(id) } {
                return Err(GlError::Invalid(format!(
                    "{name}: not a framebuffer of the current context (glIsFramebuffer)"
                )));
            }
        }
        Ok(HostTarget {
            destination: Destination::Framebuffer(fbo),
            viewport,
            name,
        })
    }

    /// Width of the drawn rectangle, pixels.
    pub fn width(&self) -> usize {
        self.viewport[2]
    }

    /// Height of the drawn rectangle, pixels.
    pub fn height(&self) -> usize {
        self.viewport[3]
    }

    /// The drawn rectangle's lower-left corner, pixels from the lower left of the target.
    pub fn origin(&self) -> [usize; 2] {
        [self.viewport[0], self.viewport[1]]
    }

    /// Binds the target for drawing: its framebuffer, its draw buffer (our framebuffer's
    /// only attachment; the host's framebuffer keeps its own) and viewport.
    pub(crate) fn bind(&self, ctx: &Context) {
        let gl = ctx.gl();
        let [x, y, w, h] = self.viewport.map(|v| v as i32);
        // SAFETY: binding a framebuffer of this context (ours, or the host's checked at
        // creation) and setting the viewport.
        unsafe {
            match &self.destination {
                Destination::Texture { fbo, .. } => {
                    gl.bind_framebuffer(glow::FRAMEBUFFER, Some(fbo.id));
                    gl.draw_buffers(&[glow::COLOR_ATTACHMENT0]);
                }
                Destination::Framebuffer(fbo) => gl.bind_framebuffer(glow::FRAMEBUFFER, *fbo),
            }
            gl.viewport(x, y, w, h);
        }
    }

    /// A one-line description for the pass trace.
    pub fn describe(&self) -> String {
        let [x, y, w, h] = self.viewport;
        match &self.destination {
            Destination::Texture { texture, .. } => {
                format!("host texture {texture} (RGBA32F {w}x{h}) through an FBO of waterlight's, COLOR_ATTACHMENT0")
            }
            Destination::Framebuffer(_) => {
                format!(
                    "`{}` (the host's draw buffers), viewport x {x}, y {y}, {w} × {h}",
                    self.name
                )
            }
        }
    }
}

fn check_size(ctx: &Context, name: &str, width: usize, height: usize) -> Result<(), GlError> {
    let info = ctx.info();
    let max = info.max_viewport[0].min(info.max_viewport[1]).max(1) as usize;
    if width == 0 || height == 0 || width > max || height > max {
        return Err(GlError::Size {
            what: name.to_string(),
            width,
            height,
            max,
        });
    }
    Ok(())
}
