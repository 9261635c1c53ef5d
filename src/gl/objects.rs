//! Owning wrappers: each GL object is deleted when its wrapper drops.
use std::rc::Rc;

use glow::HasContext;

use super::{Context, GlError};

/// Primitive topology of a draw.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Primitive {
    /// Independent triangles, three vertices each.
    Triangles,
    /// A strip: each vertex after the second makes a triangle with the two before it.
    TriangleStrip,
    /// Independent lines, two vertices each.
    Lines,
    /// Points.
    Points,
}

impl Primitive {
    pub(crate) fn gl(self) -> u32 {
        match self {
            Primitive::Triangles => glow::TRIANGLES,
            Primitive::TriangleStrip => glow::TRIANGLE_STRIP,
            Primitive::Lines => glow::LINES,
            Primitive::Points => glow::POINTS,
        }
    }
    /// GL's name for it (`TRIANGLES`), for the pass trace.
    pub fn name(self) -> &'static str {
        match self {
            Primitive::Triangles => "TRIANGLES",
            Primitive::TriangleStrip => "TRIANGLE_STRIP",
            Primitive::Lines => "LINES",
            Primitive::Points => "POINTS",
        }
    }
}

struct Buffer {
    gl: Rc<glow::Context>,
    id: glow::Buffer,
}

impl Drop for Buffer {
    fn drop(&mut self) {
        // SAFETY: id was created by this context and is deleted once.
        unsafe { self.gl.delete_buffer(self.id) }
    }
}

/// A vertex array with its float attribute buffers and optional u32 index buffer.
pub struct Geometry {
    gl: Rc<glow::Context>,
    vao: glow::VertexArray,
    _buffers: Vec<Buffer>,
    /// How its vertices make primitives.
    pub primitive: Primitive,
    /// Vertices drawn (index count when indexed).
    pub count: usize,
    indexed: bool,
    /// Its name in the pass trace and in errors.
    pub name: String,
}

impl Geometry {
    /// `attributes`: (location, components per vertex, data), all with the same vertex count.
    pub fn new(
        ctx: &Context,
        name: &str,
        primitive: Primitive,
        attributes: &[(u32, i32, &[f32])],
        indices: Option<&[u32]>,
    ) -> Result<Geometry, GlError> {
        let gl = ctx.gl().clone();
        let vertices = attributes
            .first()
            .map(|(_, c, d)| d.len() / (*c as usize).max(1))
            .unwrap_or(0);
        for (loc, c, d) in attributes {
            if *c < 1 || *c > 4 || d.len() != vertices * *c as usize {
                return Err(GlError::Invalid(format!(
                    "geometry `{name}`: attribute {loc} has {} floats, expected {vertices}×{c}",
                    d.len()
                )));
            }
        }
        // SAFETY: objects are created, bound and filled on the current context; slices are
        // uploaded by copy; the VAO is unbound before returning.
        unsafe {
            let vao = gl.create_vertex_array().map_err(GlError::Invalid)?;
            gl.bind_vertex_array(Some(vao));
            let mut buffers = Vec::new();
            for (loc, comps, data) in attributes {
                let id = gl.create_buffer().map_err(GlError::Invalid)?;
                gl.bind_buffer(glow::ARRAY_BUFFER, Some(id));
                gl.buffer_data_u8_slice(glow::ARRAY_BUFFER, as_bytes(data), glow::STATIC_DRAW);
                gl.enable_vertex_attrib_array(*loc);
                gl.vertex_attrib_pointer_f32(*loc, *comps, glow::FLOAT, false, 0, 0);
                buffers.push(Buffer { gl: gl.clone(), id });
            }
            let mut count = vertices;
            if let Some(idx) = indices {
                if let Some(&bad) = idx.iter().find(|&&i| i as usize >= vertices) {
                    gl.bind_vertex_array(None);
                    gl.delete_vertex_array(vao);
                    return Err(GlError::Invalid(format!(
                        "geometry `{name}`: index {bad} ≥ vertex count {vertices}"
                    )));
                }
                let id = gl.create_buffer().map_err(GlError::Invalid)?;
                gl.bind_buffer(glow::ELEMENT_ARRAY_BUFFER, Some(id));
                gl.buffer_data_u8_slice(glow::ELEMENT_ARRAY_BUFFER, as_bytes_u32(idx), glow::STATIC_DRAW);
                buffers.push(Buffer { gl: gl.clone(), id });
                count = idx.len();
            }
            gl.bind_vertex_array(None);
            gl.bind_buffer(glow::ARRAY_BUFFER, None);
            Ok(Geometry {
                gl,
                vao,
                _buffers: buffers,
                primitive,
                count,
                indexed: indices.is_some(),
                name: name.to_string(),
            })
        }
    }

    /// A full-screen triangle pair in clip space at location 0 (vec2).
    pub fn fullscreen_quad(ctx: &Context) -> Result<Geometry, GlError> {
        let v = [-1.0, -1.0, 1.0, -1.0, 1.0, 1.0, -1.0, -1.0, 1.0, 1.0, -1.0, 1.0];
        Geometry::new(ctx, "fullscreen quad", Primitive::Triangles, &[(0, 2, &v)], None)
    }

    /// Issues the draw of elements `first..first + count` (indices when indexed, else
    /// vertices), one instance; the caller (a [`super::Pass`]) has bound program, target and
    /// state. Out-of-range parts are clamped to the geometry's count.
    pub(crate) fn draw_range(&self, first: usize, count: usize) {
        let first = first.min(self.count);
        let count = count.min(self.count - first);
        if count == 0 {
            return;
        }
        // SAFETY: the VAO belongs to this context; the range lies inside the buffers.
        unsafe {
            self.gl.bind_vertex_array(Some(self.vao));
            if self.indexed {
                self.gl.draw_elements(
                    self.primitive.gl(),
                    count as i32,
                    glow::UNSIGNED_INT,
                    (4 * first) as i32,
                );
            } else {
                self.gl.draw_arrays(self.primitive.gl(), first as i32, count as i32);
            }
            self.gl.bind_vertex_array(None);
        }
    }

    /// Issues the draw; the caller (a [`super::Pass`]) has bound program, target and state.
    pub(crate) fn draw(&self, instances: usize) {
        // SAFETY: the VAO belongs to this context; counts were validated at creation.
        unsafe {
            self.gl.bind_vertex_array(Some(self.vao));
            match (self.indexed, instances) {
                (true, 1) => self
                    .gl
                    .draw_elements(self.primitive.gl(), self.count as i32, glow::UNSIGNED_INT, 0),
                (true, n) => self.gl.draw_elements_instanced(
                    self.primitive.gl(),
                    self.count as i32,
                    glow::UNSIGNED_INT,
                    0,
                    n as i32,
                ),
                (false, 1) => self.gl.draw_arrays(self.primitive.gl(), 0, self.count as i32),
                (false, n) => self
                    .gl
                    .draw_arrays_instanced(self.primitive.gl(), 0, self.count as i32, n as i32),
            }
            self.gl.bind_vertex_array(None);
        }
    }
}

impl Drop for Geometry {
    fn drop(&mut self) {
        // SAFETY: the VAO was created by this context and is deleted once.
        unsafe { self.gl.delete_vertex_array(self.vao) }
    }
}

fn as_bytes(data: &[f32]) -> &[u8] {
    // SAFETY: f32 has no padding or invalid bit patterns as bytes; length scaled by size.
    unsafe { std::slice::from_raw_parts(data.as_ptr() as *const u8, std::mem::size_of_val(data)) }
}

fn as_bytes_u32(data: &[u32]) -> &[u8] {
    // SAFETY: as above, for u32.
    unsafe { std::slice::from_raw_parts(data.as_ptr() as *const u8, std::mem::size_of_val(data)) }
}

/// Texel formats used by waterlight (all float, so radiance is never clamped).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TextureFormat {
    /// Four 32-bit float channels (four wavelength bands, or RGBA).
    Rgba32f,
    /// One 32-bit float channel.
    R32f,
    /// Depth for shadow maps.
    Depth32f,
}

impl TextureFormat {
    fn gl(self) -> (i32, u32, u32, usize) {
        match self {
            TextureFormat::Rgba32f => (glow::RGBA32F as i32, glow::RGBA, glow::FLOAT, 4),
            TextureFormat::R32f => (glow::R32F as i32, glow::RED, glow::FLOAT, 1),
            TextureFormat::Depth32f => (glow::DEPTH_COMPONENT32F as i32, glow::DEPTH_COMPONENT, glow::FLOAT, 1),
        }
    }
    /// GL's name for it (`RGBA32F`), for the pass trace.
    pub fn name(self) -> &'static str {
        match self {
            TextureFormat::Rgba32f => "RGBA32F",
            TextureFormat::R32f => "R32F",
            TextureFormat::Depth32f => "DEPTH_COMPONENT32F",
        }
    }
}

/// Filtering and wrapping of a texture.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Sampling {
    /// Bilinear filtering (else nearest).
    pub linear: bool,
    /// Repeat in s (longitude of a sky map); t is always clamped.
    pub repeat_s: bool,
}

/// An owning 2D float texture.
pub struct Texture2d {
    gl: Rc<glow::Context>,
    pub(crate) id: glow::Texture,
    /// Texels across.
    pub width: usize,
    /// Texels down.
    pub height: usize,
    /// Its texel format.
    pub format: TextureFormat,
}

impl Texture2d {
    /// Creates a texture; `data` (row 0 at the bottom, tightly packed floats) may be `None`.
    pub fn new(
        ctx: &Context,
        width: usize,
        height: usize,
        format: TextureFormat,
        sampling: Sampling,
        data: Option<&[f32]>,
    ) -> Result<Texture2d, GlError> {
        let max = ctx.info().max_texture_size.max(1) as usize;
        if width == 0 || height == 0 || width > max || height > max {
            return Err(GlError::Size {
                what: "texture".into(),
                width,
                height,
                max,
            });
        }
        let (internal, fmt, ty, comps) = format.gl();
        if let Some(d) = data {
            if d.len() != width * height * comps {
                return Err(GlError::Invalid(format!(
                    "texture data has {} floats, expected {}",
                    d.len(),
                    width * height * comps
                )));
            }
        }
        let gl = ctx.gl().clone();
        // SAFETY: texture created and filled on the current context; the slice length was
        // checked against width × height × components; unbound afterwards.
        unsafe {
            let id = gl.create_texture().map_err(GlError::Invalid)?;
            gl.bind_texture(glow::TEXTURE_2D, Some(id));
            gl.pixel_store_i32(glow::UNPACK_ALIGNMENT, 4);
            gl.tex_image_2d(
                glow::TEXTURE_2D,
                0,
                internal,
                width as i32,
                height as i32,
                0,
                fmt,
                ty,
                glow::PixelUnpackData::Slice(data.map(as_bytes)),
            );
            let filter = if sampling.linear { glow::LINEAR } else { glow::NEAREST } as i32;
            gl.tex_parameter_i32(glow::TEXTURE_2D, glow::TEXTURE_MIN_FILTER, filter);
            gl.tex_parameter_i32(glow::TEXTURE_2D, glow::TEXTURE_MAG_FILTER, filter);
            let ws = if sampling.repeat_s {
                glow::REPEAT
            } else {
                glow::CLAMP_TO_EDGE
            } as i32;
            gl.tex_parameter_i32(glow::TEXTURE_2D, glow::TEXTURE_WRAP_S, ws);
            gl.tex_parameter_i32(glow::TEXTURE_2D, glow::TEXTURE_WRAP_T, glow::CLAMP_TO_EDGE as i32);
            gl.bind_texture(glow::TEXTURE_2D, None);
            Ok(Texture2d {
                gl,
                id,
                width,
                height,
                format,
            })
        }
    }

    /// Replaces the whole texture's contents (same layout as [`Texture2d::new`]).
    pub fn upload(&self, data: &[f32]) -> Result<(), GlError> {
        let (_, fmt, ty, comps) = self.format.gl();
        if data.len() != self.width * self.height * comps {
            return Err(GlError::Invalid("texture upload size mismatch".into()));
        }
        // SAFETY: size checked; the texture belongs to this context.
        unsafe {
            self.gl.bind_texture(glow::TEXTURE_2D, Some(self.id));
            self.gl.tex_sub_image_2d(
                glow::TEXTURE_2D,
                0,
                0,
                0,
                self.width as i32,
                self.height as i32,
                fmt,
                ty,
                glow::PixelUnpackData::Slice(Some(as_bytes(data))),
            );
            self.gl.bind_texture(glow::TEXTURE_2D, None);
        }
        Ok(())
    }
}

impl Drop for Texture2d {
    fn drop(&mut self) {
        // SAFETY: created by this context, deleted once.
        unsafe { self.gl.delete_texture(self.id) }
    }
}

pub(crate) struct Renderbuffer {
    gl: Rc<glow::Context>,
    pub(crate) id: glow::Renderbuffer,
}

impl Renderbuffer {
    pub(crate) fn depth_stencil(ctx: &Context, w: usize, h: usize) -> Result<Renderbuffer, GlError> {
        let gl = ctx.gl().clone();
        // SAFETY: created and allocated on the current context, then unbound.
        unsafe {
            let id = gl.create_renderbuffer().map_err(GlError::Invalid)?;
            gl.bind_renderbuffer(glow::RENDERBUFFER, Some(id));
            gl.renderbuffer_storage(glow::RENDERBUFFER, glow::DEPTH24_STENCIL8, w as i32, h as i32);
            gl.bind_renderbuffer(glow::RENDERBUFFER, None);
            Ok(Renderbuffer { gl, id })
        }
    }
}

impl Drop for Renderbuffer {
    fn drop(&mut self) {
        // SAFETY: created by this context, deleted once.
        unsafe { self.gl.delete_renderbuffer(self.id) }
    }
}

pub(crate) struct Framebuffer {
    gl: Rc<glow::Context>,
    pub(crate) id: glow::Framebuffer,
}

impl Framebuffer {
    pub(crate) fn new(ctx: &Context) -> Result<Framebuffer, GlError> {
        let gl = ctx.gl().clone();
        // SAFETY: plain object creation on the current context.
        let id = unsafe { gl.create_framebuffer() }.map_err(GlError::Invalid)?;
        Ok(Framebuffer { gl, id })
    }
}

impl Drop for Framebuffer {
    fn drop(&mut self) {
        // SAFETY: created by this context, deleted once.
        unsafe { self.gl.delete_framebuffer(self.id) }
    }
}
