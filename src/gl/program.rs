//! Shader programs from `glsl/`, compiled at pipeline creation.
//!
//! One set of sources for both profiles: every file starts `#version 330 core`, and on
//! [`Profile::Es30`](super::Profile::Es30) that line becomes `#version 300 es` plus default
//! precisions, here and nowhere else ([`Profile::adapt`](super::Profile::adapt)).
//!
//! A compile error names the file and shows the numbered source. Every uniform a program uses
//! is declared with its type when the program is built and checked against the linked
//! program's active uniforms then (missing, optimised away, wrong type or undeclared are all
//! errors at creation). Each draw must then set every declared uniform — so no value can leak
//! from an earlier pass — and a name or type that does not match is an error, never a panic.
use std::collections::HashMap;
use std::rc::Rc;

use glow::HasContext;

use super::objects::Texture2d;
use super::{Context, GlError};

/// A shader's text and the path it was embedded from (see the `glsl!` macro).
#[derive(Clone, Copy, Debug)]
pub struct ShaderSource {
    /// Its path, `glsl/…`, as errors and the pass trace name it.
    pub name: &'static str,
    /// The GLSL source.
    pub text: &'static str,
}

/// A shader assembled from a main file and shared function libraries (GLSL has no
/// `#include`): the libraries are inserted after the main file's `#version` line, in order.
#[derive(Clone, Debug)]
pub struct ShaderText {
    /// The main file's path with its libraries and defines, for errors.
    pub name: String,
    /// The assembled GLSL source.
    pub text: String,
}

impl ShaderText {
    /// Inserts `#define name value` after the `#version` line (array sizes fixed per pipeline).
    pub fn define(mut self, name: &str, value: impl std::fmt::Display) -> ShaderText {
        let at = self.text.find('\n').map_or(self.text.len(), |i| i + 1);
        self.text.insert_str(at, &format!("#define {name} {value}\n"));
        self.name.push_str(&format!(" [{name} = {value}]"));
        self
    }
}

impl From<ShaderSource> for ShaderText {
    fn from(s: ShaderSource) -> ShaderText {
        ShaderText {
            name: s.name.to_string(),
            text: s.text.to_string(),
        }
    }
}

impl ShaderSource {
    /// See [`ShaderText::define`].
    pub fn define(self, name: &str, value: impl std::fmt::Display) -> ShaderText {
        ShaderText::from(self).define(name, value)
    }

    /// The shader with `libs` inserted after its `#version` line, in order.
    pub fn with_libraries(self, libs: &[ShaderSource]) -> ShaderText {
        let (first, rest) = self.text.split_once('\n').unwrap_or((self.text, ""));
        let mut text = format!("{first}\n");
        let mut name = self.name.to_string();
        for l in libs {
            text.push_str(&format!("// ---- {} ----\n{}\n", l.name, l.text));
            name.push_str(&format!(" (with {})", l.name));
        }
        text.push_str(&format!("// ---- {} ----\n{rest}", self.name));
        ShaderText { name, text }
    }
}

/// The GLSL type of a uniform, as declared by the pipeline.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum UniformKind {
    /// `float`.
    Float,
    /// `vec2`.
    Vec2,
    /// `vec3`.
    Vec3,
    /// `vec4`.
    Vec4,
    /// `int` (or `bool`).
    Int,
    /// `ivec2`.
    IVec2,
    /// `mat4`.
    Mat4,
    /// `sampler2D`.
    Sampler2d,
    /// `float name[n]`
    FloatArray(usize),
    /// `vec4 name[n]`
    Vec4Array(usize),
}

impl UniformKind {
    fn gl_type(self) -> u32 {
        match self {
            UniformKind::Float | UniformKind::FloatArray(_) => glow::FLOAT,
            UniformKind::Vec2 => glow::FLOAT_VEC2,
            UniformKind::Vec3 => glow::FLOAT_VEC3,
            UniformKind::Vec4 | UniformKind::Vec4Array(_) => glow::FLOAT_VEC4,
            UniformKind::Int => glow::INT,
            UniformKind::IVec2 => glow::INT_VEC2,
            UniformKind::Mat4 => glow::FLOAT_MAT4,
            UniformKind::Sampler2d => glow::SAMPLER_2D,
        }
    }
    fn array_len(self) -> i32 {
        match self {
            UniformKind::FloatArray(n) | UniformKind::Vec4Array(n) => n as i32,
            _ => 1,
        }
    }
}

/// A uniform value for one draw.
#[derive(Clone, Copy)]
pub enum Uniform<'a> {
    /// A `float`.
    Float(f32),
    /// A `vec2`.
    Vec2([f32; 2]),
    /// A `vec3`.
    Vec3([f32; 3]),
    /// A `vec4`.
    Vec4([f32; 4]),
    /// An `int` (or `bool`).
    Int(i32),
    /// An `ivec2`.
    IVec2([i32; 2]),
    /// A `mat4`, column-major.
    Mat4([f32; 16]),
    /// A `sampler2D`'s texture (bound to a texture unit for the draw).
    Texture(&'a Texture2d),
    /// A `float name[n]`, exactly n values.
    FloatArray(&'a [f32]),
    /// A `vec4 name[n]`, exactly n values.
    Vec4Array(&'a [[f32; 4]]),
}

impl Uniform<'_> {
    fn matches(&self, k: UniformKind) -> bool {
        matches!(
            (self, k),
            (Uniform::Float(_), UniformKind::Float)
                | (Uniform::Vec2(_), UniformKind::Vec2)
                | (Uniform::Vec3(_), UniformKind::Vec3)
                | (Uniform::Vec4(_), UniformKind::Vec4)
                | (Uniform::Int(_), UniformKind::Int)
                | (Uniform::IVec2(_), UniformKind::IVec2)
                | (Uniform::Mat4(_), UniformKind::Mat4)
                | (Uniform::Texture(_), UniformKind::Sampler2d)
        ) || matches!((self, k), (Uniform::FloatArray(a), UniformKind::FloatArray(n)) if a.len() == n)
            || matches!((self, k), (Uniform::Vec4Array(a), UniformKind::Vec4Array(n)) if a.len() == n)
    }
}

struct Slot {
    location: glow::UniformLocation,
    kind: UniformKind,
}

/// A linked program with its checked uniform table, set from `(name, value)` lists: the
/// untyped form under [`Program`].
pub struct RawProgram {
    gl: Rc<glow::Context>,
    id: glow::Program,
    /// Its shaders' files, for errors and the pass trace.
    pub name: String,
    uniforms: HashMap<String, Slot>,
    order: Vec<String>,
}

fn numbered(text: &str) -> String {
    text.lines()
        .enumerate()
        .map(|(i, l)| format!("{:4} | {l}\n", i + 1))
        .collect()
}

impl RawProgram {
    /// Compiles and links `vertex` + `fragment`, then checks `uniforms` (name, type) against
    /// the program's active uniforms.
    pub fn new(
        ctx: &Context,
        vertex: impl Into<ShaderText>,
        fragment: impl Into<ShaderText>,
        uniforms: &[(&str, UniformKind)],
    ) -> Result<RawProgram, GlError> {
        let (vertex, fragment): (ShaderText, ShaderText) = (vertex.into(), fragment.into());
        let gl = ctx.gl().clone();
        let name = format!("{} + {}", vertex.name, fragment.name);
        // SAFETY: shader/program objects are created on the current context and deleted on
        // every error path; strings are passed by copy.
        let id = unsafe {
            let mut shaders = Vec::new();
            for (stage, src) in [(glow::VERTEX_SHADER, vertex), (glow::FRAGMENT_SHADER, fragment)] {
                // The one place the profiles differ in GLSL: the version line and precisions.
                let src = ShaderText {
                    text: ctx.profile().adapt(&src.text),
                    name: src.name,
                };
                let sh = gl.create_shader(stage).map_err(GlError::Invalid)?;
                gl.shader_source(sh, &src.text);
                gl.compile_shader(sh);
                if !gl.get_shader_compile_status(sh) {
                    let log = gl.get_shader_info_log(sh);
                    gl.delete_shader(sh);
                    for s in shaders {
                        gl.delete_shader(s);
                    }
                    return Err(GlError::Compile {
                        file: src.name.to_string(),
                        log,
                        source_listing: numbered(&src.text),
                    });
                }
                shaders.push(sh);
            }
            let p = gl.create_program().map_err(GlError::Invalid)?;
            for &s in &shaders {
                gl.attach_shader(p, s);
            }
            gl.link_program(p);
            for s in shaders {
                gl.detach_shader(p, s);
                gl.delete_shader(s);
            }
            if !gl.get_program_link_status(p) {
                let log = gl.get_program_info_log(p);
                gl.delete_program(p);
                return Err(GlError::Link { files: name, log });
            }
            p
        };
        let mut program = RawProgram {
            gl,
            id,
            name,
            uniforms: HashMap::new(),
            order: Vec::new(),
        };
        program.check_uniforms(uniforms)?;
        ctx.count_program();
        ctx.check_errors(&format!("building program {}", program.name))?;
        Ok(program)
    }

    fn check_uniforms(&mut self, declared: &[(&str, UniformKind)]) -> Result<(), GlError> {
        let gl = &self.gl;
        let err = |name: &str, problem: String| GlError::Uniform {
            program: self.name.clone(),
            name: name.to_string(),
            problem,
        };
        // SAFETY: reflection queries on a linked program of this context.
        let active: Vec<glow::ActiveUniform> = unsafe {
            (0..gl.get_active_uniforms(self.id))
                .filter_map(|i| gl.get_active_uniform(self.id, i))
                .collect()
        };
        for a in &active {
            let base = a.name.trim_end_matches("[0]");
            if !declared.iter().any(|(n, _)| *n == base) {
                return Err(err(base, "used by the shader but not declared by the pipeline".into()));
            }
        }
        let mut samplers = 0;
        for &(n, kind) in declared {
            let Some(a) = active.iter().find(|a| a.name.trim_end_matches("[0]") == n) else {
                return Err(err(
                    n,
                    "declared but not active in the linked program (unused or misspelt)".into(),
                ));
            };
            // An array declared with length 0 (a typed struct's slice field) takes the
            // program's own (`#define`d) length.
            let kind = match kind {
                UniformKind::FloatArray(0) => UniformKind::FloatArray(a.size as usize),
                UniformKind::Vec4Array(0) => UniformKind::Vec4Array(a.size as usize),
                k => k,
            };
            if a.utype != kind.gl_type() || a.size != kind.array_len() {
                return Err(err(
                    n,
                    format!(
                        "declared {kind:?}, program has type 0x{:x} × {} (see glGetActiveUniform)",
                        a.utype, a.size
                    ),
                ));
            }
            // SAFETY: the name is active, so the location exists.
            let location =
                unsafe { gl.get_uniform_location(self.id, &a.name) }.ok_or_else(|| err(n, "no location".into()))?;
            if kind == UniformKind::Sampler2d {
                // Each sampler gets a fixed texture unit, assigned once here.
                // SAFETY: program is linked; setting a sampler's unit requires it bound.
                unsafe {
                    gl.use_program(Some(self.id));
                    gl.uniform_1_i32(Some(&location), samplers);
                    gl.use_program(None);
                }
                samplers += 1;
            }
            self.uniforms.insert(n.to_string(), Slot { location, kind });
            self.order.push(n.to_string());
        }
        Ok(())
    }

    /// Binds the program and sets every declared uniform from `values`. Returns an error if
    /// one is missing, unknown, or of the wrong type.
    pub(crate) fn bind(&self, values: &[(&str, Uniform)]) -> Result<(), GlError> {
        let err = |name: &str, problem: &str| GlError::Uniform {
            program: self.name.clone(),
            name: name.to_string(),
            problem: problem.to_string(),
        };
        for n in &self.order {
            if !values.iter().any(|(v, _)| v == n) {
                return Err(err(n, "not set for this draw (every declared uniform must be)"));
            }
        }
        let gl = &self.gl;
        // SAFETY: program of this context; locations come from it; texture units were fixed
        // at creation in declaration order.
        unsafe {
            gl.use_program(Some(self.id));
            let mut unit = 0u32;
            for n in &self.order {
                let slot = &self.uniforms[n];
                let (_, v) = values.iter().find(|(v, _)| v == n).expect("checked above");
                if !v.matches(slot.kind) {
                    return Err(err(n, &format!("value does not match declared {:?}", slot.kind)));
                }
                let l = Some(&slot.location);
                match *v {
                    Uniform::Float(x) => gl.uniform_1_f32(l, x),
                    Uniform::Vec2(x) => gl.uniform_2_f32_slice(l, &x),
                    Uniform::Vec3(x) => gl.uniform_3_f32_slice(l, &x),
                    Uniform::Vec4(x) => gl.uniform_4_f32_slice(l, &x),
                    Uniform::Int(x) => gl.uniform_1_i32(l, x),
                    Uniform::IVec2(x) => gl.uniform_2_i32_slice(l, &x),
                    Uniform::Mat4(m) => gl.uniform_matrix_4_f32_slice(l, false, &m),
                    Uniform::FloatArray(a) => gl.uniform_1_f32_slice(l, a),
                    Uniform::Vec4Array(a) => gl.uniform_4_f32_slice(l, a.as_flattened()),
                    Uniform::Texture(t) => {
                        gl.active_texture(glow::TEXTURE0 + unit);
                        gl.bind_texture(glow::TEXTURE_2D, Some(t.id));
                        unit += 1;
                    }
                }
            }
            for (v, _) in values {
                if !self.uniforms.contains_key(*v) {
                    return Err(err(v, "not declared by this program"));
                }
            }
        }
        Ok(())
    }

    pub(crate) fn unbind(&self) {
        // SAFETY: unbinding program and the texture units it may have used.
        unsafe {
            let n = self
                .uniforms
                .values()
                .filter(|s| s.kind == UniformKind::Sampler2d)
                .count();
            for u in 0..n as u32 {
                self.gl.active_texture(glow::TEXTURE0 + u);
                self.gl.bind_texture(glow::TEXTURE_2D, None);
            }
            self.gl.active_texture(glow::TEXTURE0);
            self.gl.use_program(None);
        }
    }
}

impl Drop for RawProgram {
    fn drop(&mut self) {
        // SAFETY: created by this context, deleted once.
        unsafe { self.gl.delete_program(self.id) }
    }
}

/// One GLSL uniform type as a Rust value: what a field of a [`uniforms!`](crate::uniforms)
/// struct may hold. A field that is itself a uniform struct (the camera of
/// `glsl/common/camera.glsl`, …) adds its own fields under their own names.
pub trait UniformField {
    /// Adds the field's declaration(s) under `name`.
    fn declare_field(name: &'static str, out: &mut Vec<(&'static str, UniformKind)>);
    /// Adds the field's value(s) under `name`.
    fn push_field<'s>(&'s self, name: &'static str, out: &mut Vec<(&'static str, Uniform<'s>)>);
}

macro_rules! uniform_field {
    ($ty:ty, $kind:expr, |$v:ident| $value:expr) => {
        impl UniformField for $ty {
            fn declare_field(name: &'static str, out: &mut Vec<(&'static str, UniformKind)>) {
                out.push((name, $kind));
            }
            fn push_field<'s>(&'s self, name: &'static str, out: &mut Vec<(&'static str, Uniform<'s>)>) {
                let $v = self;
                out.push((name, $value));
            }
        }
    };
}
uniform_field!(f32, UniformKind::Float, |v| Uniform::Float(*v));
uniform_field!([f32; 2], UniformKind::Vec2, |v| Uniform::Vec2(*v));
uniform_field!([f32; 3], UniformKind::Vec3, |v| Uniform::Vec3(*v));
uniform_field!([f32; 4], UniformKind::Vec4, |v| Uniform::Vec4(*v));
uniform_field!(i32, UniformKind::Int, |v| Uniform::Int(*v));
uniform_field!(bool, UniformKind::Int, |v| Uniform::Int(*v as i32));
uniform_field!([i32; 2], UniformKind::IVec2, |v| Uniform::IVec2(*v));
uniform_field!(glam::Vec2, UniformKind::Vec2, |v| Uniform::Vec2(v.to_array()));
uniform_field!(glam::Vec3, UniformKind::Vec3, |v| Uniform::Vec3(v.to_array()));
uniform_field!(glam::Vec4, UniformKind::Vec4, |v| Uniform::Vec4(v.to_array()));
uniform_field!(glam::Mat4, UniformKind::Mat4, |v| Uniform::Mat4(v.to_cols_array()));
uniform_field!(&Texture2d, UniformKind::Sampler2d, |v| Uniform::Texture(v));
// Arrays are sized by the program (`#define`d lengths): declared with length 0, which the
// check against the linked program replaces by the program's own length.
uniform_field!(&[f32], UniformKind::FloatArray(0), |v| Uniform::FloatArray(v));
uniform_field!(&[[f32; 4]], UniformKind::Vec4Array(0), |v| Uniform::Vec4Array(v));
uniform_field!(Vec<f32>, UniformKind::FloatArray(0), |v| Uniform::FloatArray(v));
uniform_field!(Vec<[f32; 4]>, UniformKind::Vec4Array(0), |v| Uniform::Vec4Array(v));

/// A program's uniforms as one struct (made by [`uniforms!`](crate::uniforms)): the
/// declaration checked against the linked program when it is built, the values set by field.
pub trait Uniforms {
    /// Every uniform of the struct, with its GLSL type.
    fn declaration() -> Vec<(&'static str, UniformKind)>;
    /// Every uniform's value for one draw.
    fn values(&self) -> Vec<(&'static str, Uniform<'_>)>;
}

/// The family of a uniform struct over the lifetime of the textures and arrays it borrows,
/// so a [`Program`] names its struct once (`Program<ShaftsUniforms<'static>>`) and each draw
/// passes it with the borrows of that draw.
pub trait UniformSet: 'static {
    /// The struct with the borrows of one draw.
    type Of<'a>: Uniforms;
}

/// Declares a program's uniforms once, as a struct whose field names are the GLSL names:
///
/// ```ignore
/// waterlight::uniforms! {
///     /// The uniforms of `glsl/underwater/shafts.frag`.
///     pub struct ShaftsUniforms<'a> {
///         pub camera: Camera,          // a uniform struct: its fields, flattened
///         pub plane_count: i32,
///         pub phase_table: &'a Texture2d,
///     }
/// }
/// ```
///
/// It implements [`Uniforms`], [`UniformSet`] (for the `'static` form) and [`UniformField`]
/// (so the struct can be a field of another).
#[macro_export]
macro_rules! uniforms {
    ($(#[$m:meta])* $vis:vis struct $name:ident<$lt:lifetime> { $($(#[$fm:meta])* $fvis:vis $field:ident : $ty:ty),* $(,)? }) => {
        $(#[$m])* $vis struct $name<$lt> { $($(#[$fm])* $fvis $field: $ty),* }
        impl<$lt> $crate::gl::Uniforms for $name<$lt> {
            fn declaration() -> Vec<(&'static str, $crate::gl::UniformKind)> {
                let mut out = Vec::new();
                $(<$ty as $crate::gl::UniformField>::declare_field(stringify!($field), &mut out);)*
                out
            }
            fn values(&self) -> Vec<(&'static str, $crate::gl::Uniform<'_>)> {
                let mut out = Vec::new();
                $($crate::gl::UniformField::push_field(&self.$field, stringify!($field), &mut out);)*
                out
            }
        }
        impl $crate::gl::UniformSet for $name<'static> {
            type Of<'a> = $name<'a>;
        }
        impl<$lt> $crate::gl::UniformField for $name<$lt> {
            fn declare_field(_: &'static str, out: &mut Vec<(&'static str, $crate::gl::UniformKind)>) {
                out.extend(<Self as $crate::gl::Uniforms>::declaration());
            }
            fn push_field<'s>(&'s self, _: &'static str, out: &mut Vec<(&'static str, $crate::gl::Uniform<'s>)>) {
                out.extend($crate::gl::Uniforms::values(self));
            }
        }
    };
    ($(#[$m:meta])* $vis:vis struct $name:ident { $($(#[$fm:meta])* $fvis:vis $field:ident : $ty:ty),* $(,)? }) => {
        $(#[$m])* $vis struct $name { $($(#[$fm])* $fvis $field: $ty),* }
        impl $crate::gl::Uniforms for $name {
            fn declaration() -> Vec<(&'static str, $crate::gl::UniformKind)> {
                let mut out = Vec::new();
                $(<$ty as $crate::gl::UniformField>::declare_field(stringify!($field), &mut out);)*
                out
            }
            fn values(&self) -> Vec<(&'static str, $crate::gl::Uniform<'_>)> {
                let mut out = Vec::new();
                $($crate::gl::UniformField::push_field(&self.$field, stringify!($field), &mut out);)*
                out
            }
        }
        impl $crate::gl::UniformSet for $name {
            type Of<'a> = $name;
        }
        impl $crate::gl::UniformField for $name {
            fn declare_field(_: &'static str, out: &mut Vec<(&'static str, $crate::gl::UniformKind)>) {
                out.extend(<Self as $crate::gl::Uniforms>::declaration());
            }
            fn push_field<'s>(&'s self, _: &'static str, out: &mut Vec<(&'static str, $crate::gl::Uniform<'s>)>) {
                out.extend($crate::gl::Uniforms::values(self));
            }
        }
    };
}

/// A linked program with its uniform struct `U`: built from `U`'s declaration (checked against
/// the linked program), drawn with a value of `U` (every field set, by name).
pub struct Program<U: UniformSet> {
    raw: RawProgram,
    _uniforms: std::marker::PhantomData<fn() -> U>,
}

impl<U: UniformSet> Program<U> {
    /// Compiles and links `vertex` + `fragment` and checks `U`'s fields against the program's
    /// active uniforms (missing, optimised away, wrong type or undeclared are all errors).
    pub fn new(
        ctx: &Context,
        vertex: impl Into<ShaderText>,
        fragment: impl Into<ShaderText>,
    ) -> Result<Program<U>, GlError> {
        let decl = <U::Of<'static> as Uniforms>::declaration();
        Ok(Program {
            raw: RawProgram::new(ctx, vertex, fragment, &decl)?,
            _uniforms: std::marker::PhantomData,
        })
    }

    /// The program's name (its shader files).
    pub fn name(&self) -> &str {
        &self.raw.name
    }

    /// The untyped program underneath (for [`crate::gl::Pass`]).
    pub(crate) fn raw(&self) -> &RawProgram {
        &self.raw
    }
}
