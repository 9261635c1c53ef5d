//! The view's first half (§5): the objects (their parts above the water, with their
//! reflective caustics: radiance) and the water surface mesh (per grid point P_S the viewing
//! ray refracted at the vertex normal and interpolated, the thesis's per-vertex refraction
//! mapping: the point, the normal facing the eye and the refracted ray) into the view's
//! G-buffer, what each pixel shows into its stencil ([`KIND_OBJECT`], [`KIND_SURFACE`], else
//! [`KIND_NOTHING`]); [`super::shading`] shades it. `glsl/surface_caustics/view.vert` +
//! `object_view.frag`, `surface.vert` + `surface.frag`.
use glam::{Mat4, Vec3};

use super::objects::SlicedObjects;
use super::shadow_maps::SunShadowUniforms;
use crate::gl::{
    Clear, CompareFunc, Context, FloatTarget, Geometry, GlError, Pass, PassDesc, Program, RenderState, StencilOp,
    StencilState, Texture2d,
};

crate::uniforms! {
    /// The uniforms of `view.vert` + `object_view.frag`: the objects seen directly,
    /// ρ/π (E_sun max(0, n·s) V_s + E_refl + E_air).
    pub(super) struct ObjectViewUniforms<'a> {
        /// World → clip, column-major.
        pub view_projection: Mat4,
        /// The camera's position, metres.
        pub eye: Vec3,
        /// Unit direction toward the sun.
        pub sun_dir: Vec3,
        /// Solar irradiance, and the ambient irradiance above the water, W m⁻² nm⁻¹ per band.
        pub e_sun: [f32; 4],
        pub e_air: [f32; 4],
        /// The reflective caustics' irradiance E_refl a pixel, W m⁻² nm⁻¹ per band.
        pub reflective: &'a Texture2d,
        /// The sun's shadow map.
        pub sun_shadow: SunShadowUniforms<'a>,
    }
}

crate::uniforms! {
    /// The uniforms of `surface.vert` + `surface.frag`.
    pub(super) struct SurfaceUniforms {
        /// World → clip, column-major.
        pub view_projection: Mat4,
        /// The camera's position (metres) and unit forward direction.
        pub eye: Vec3,
        pub forward: Vec3,
        /// 1 for an orthographic camera (every ray along `forward`).
        pub ortho: i32,
        /// The band-mean index of refraction of the refracted rays.
        pub n_path: f32,
    }
}

/// What a pixel of the view shows, as the G-buffer pass leaves it in the stencil: nothing
/// drawn, the water surface, an object.
pub(super) const KIND_NOTHING: i32 = 0;
pub(super) const KIND_SURFACE: i32 = 1;
pub(super) const KIND_OBJECT: i32 = 2;

/// Depth-tested drawing that leaves `kind` in the stencil where it draws.
const fn kind_written(kind: i32) -> RenderState {
    RenderState {
        stencil: Some(StencilState {
            func: CompareFunc::Always,
            reference: kind,
            mask: 0xff,
            fail: StencilOp::Keep,
            depth_fail: StencilOp::Keep,
            pass: StencilOp::Replace,
            write_mask: 0xff,
        }),
        ..RenderState::OPAQUE_DEPTH
    }
}

/// The view's G-buffer pass.
pub(super) struct View {
    objects: Program<ObjectViewUniforms<'static>>,
    surface: Program<SurfaceUniforms>,
    /// A pixel of the view: attachment 0 the object's radiance (W m⁻² sr⁻¹ nm⁻¹ per band),
    /// 1 the surface point (metres) and the kind, 2 its normal facing the eye, 3 its
    /// refracted ray; the kind in the stencil.
    pub gbuffer: FloatTarget,
}

impl View {
    /// The programs, and the G-buffer of `width` × `height` pixels.
    pub(super) fn new(ctx: &Context, width: usize, height: usize) -> Result<View, GlError> {
        Ok(View {
            objects: Program::new(
                ctx,
                crate::glsl!("surface_caustics/view.vert"),
                crate::glsl!("surface_caustics/object_view.frag").with_libraries(&[
                    crate::glsl!("surface_caustics/light.glsl"),
                    crate::glsl!("surface_caustics/shadow.glsl"),
                ]),
            )?,
            surface: Program::new(
                ctx,
                crate::glsl!("surface_caustics/surface.vert"),
                crate::glsl!("surface_caustics/surface.frag").with_libraries(&[]),
            )?,
            gbuffer: FloatTarget::with_attachments(
                ctx,
                "view G-buffer (objects' radiance; surface point + kind, normal, refracted ray)",
                width,
                height,
                4,
            )?,
        })
    }

    /// The objects' triangles `objects.seen` (uniforms `o`), then the water surface mesh
    /// `surface` (uniforms `s`), into the G-buffer, in one pass.
    pub(super) fn run(
        &self,
        ctx: &Context,
        (objects, o): (&SlicedObjects, &ObjectViewUniforms),
        (surface, s): (&Geometry, &SurfaceUniforms),
    ) -> Result<(), GlError> {
        let mut pass = Pass::begin(
            ctx,
            PassDesc {
                name: "view: objects and the water surface into the view's G-buffer",
                thesis: "§5: the objects seen directly, with their reflective caustics (radiance); the surface mesh with the refracted viewing ray of every grid point P_S (§5.1 refraction mapping), its point and normal; the stencil holds what each pixel shows (2 an object, 1 the surface, 0 nothing)",
                target: &self.gbuffer,
                // Each attachment is read only where the stencil says the object or the
                // surface that wrote it was drawn last: no colour to clear.
                clear: Clear::DEPTH_STENCIL,
                state: kind_written(KIND_OBJECT),
            },
        )?;
        if let Some(g) = &objects.geometry {
            let (first, count) = objects.seen;
            pass.draw_range(&self.objects, g, o, first, count)?;
        }
        pass.set_state(kind_written(KIND_SURFACE));
        pass.draw(&self.surface, surface, s, 1)?;
        pass.end()
    }
}
