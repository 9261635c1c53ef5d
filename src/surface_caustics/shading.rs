//! The view's second half (§5.1 refraction mapping, §5.2 reflection mapping): the view's
//! G-buffer ([`super::view`]) shaded once a pixel in three full-screen passes, each only where
//! the stencil holds its kind. The surface: its reflected ray formed from the normal, the
//! refracted ray traced through the sliced object images (first covered slab, one secant
//! step, `stacks.glsl`), else to the floor (its caustic target, shadowed, with the ambient
//! light) or deep water, the reflected ray through the images above the water else the sky;
//! composited as R L_reflected + (1 − R)/n² (L_end e^{−c l} + L_w (1 − e^{−c l}))
//! (`water_shade.glsl`). Where nothing was drawn: the sky, and beyond the mesh the flat sea
//! z = 0 shaded the same way. The objects: their radiance as drawn.
//! `glsl/common/fullscreen.vert` + `glsl/surface_caustics/resolve.frag`.
use glam::Vec2;

use super::shadow_maps::WaterShadowUniforms;
use super::slices::{AboveStackUniforms, UnderStackUniforms};
use super::view::{View, KIND_NOTHING, KIND_OBJECT, KIND_SURFACE};
use crate::gl::{
    Clear, CompareFunc, Context, FloatTarget, Geometry, GlError, Pass, PassDesc, Program, RenderState, StencilOp,
    StencilState, Texture2d, UniformSet,
};
use crate::kit::{Camera, SurfaceLightUniforms};
use crate::scene::camera::CameraFrame;

crate::uniforms! {
    /// The uniforms of `water_shade.glsl` (with `surface_light.glsl`'s and `shadow.glsl`'s):
    /// what the water shows at a point, without the stack above the water.
    pub(super) struct WaterShadeUniforms<'a> {
        /// Beam attenuation c (m⁻¹) and deep-water radiance L_w (W m⁻² sr⁻¹ nm⁻¹) per band.
        pub attenuation: [f32; 4],
        pub water_colour: [f32; 4],
        /// The sliced object images under the water.
        pub under: UnderStackUniforms<'a>,
        /// The floor's caustic target (E_h, W m⁻² nm⁻¹) over its rectangle (metres).
        pub floor_caustic: &'a Texture2d,
        pub floor_rect_min: Vec2,
        pub floor_rect_size: Vec2,
        /// The floor's depth, metres (0: no floor), albedo per band, 1 for sand ripple marks.
        pub floor_depth: f32,
        pub floor_albedo: [f32; 4],
        pub floor_pattern: i32,
        /// Ambient irradiance under the surface E_a0 (W m⁻² nm⁻¹) and its diffuse attenuation
        /// K (m⁻¹) per band.
        pub ambient0: [f32; 4],
        pub k_d: [f32; 4],
        /// The shadow map along the refracted sun.
        pub water_shadow: WaterShadowUniforms<'a>,
        /// The light at the surface.
        pub light: SurfaceLightUniforms<'a>,
    }
}

crate::uniforms! {
    /// `resolve.frag` with KIND 1, ABOVE_STACK 0: the surface's pixels.
    pub(super) struct SurfacePixelUniforms<'a> {
        /// Of the camera only the eye (metres), its forward direction and whether it is
        /// orthographic: the viewing ray runs from the eye to the surface point.
        pub cam_pos: [f32; 3],
        pub cam_forward: [f32; 3],
        pub cam_ortho: i32,
        pub water: WaterShadeUniforms<'a>,
        /// The view's G-buffer: surface point, normal facing the eye, refracted ray.
        pub view_point: &'a Texture2d,
        pub view_normal: &'a Texture2d,
        pub view_refracted: &'a Texture2d,
    }
}

crate::uniforms! {
    /// `resolve.frag` with KIND 1, ABOVE_STACK 1.
    pub(super) struct SurfacePixelAboveUniforms<'a> {
        pub pixel: SurfacePixelUniforms<'a>,
        /// The sliced object images above the water.
        pub above: AboveStackUniforms<'a>,
    }
}

crate::uniforms! {
    /// `resolve.frag` with KIND 0, ABOVE_STACK 0: where nothing was drawn (the camera's ray).
    pub(super) struct OpenPixelUniforms<'a> {
        pub camera: Camera,
        /// The band-mean index of refraction of the flat sea's refracted ray.
        pub n_path: f32,
        pub water: WaterShadeUniforms<'a>,
    }
}

crate::uniforms! {
    /// `resolve.frag` with KIND 0, ABOVE_STACK 1.
    pub(super) struct OpenPixelAboveUniforms<'a> {
        pub pixel: OpenPixelUniforms<'a>,
        /// The sliced object images above the water.
        pub above: AboveStackUniforms<'a>,
    }
}

crate::uniforms! {
    /// `resolve.frag` with KIND 2: the objects' pixels.
    pub(super) struct ObjectPixelUniforms<'a> {
        /// The view's G-buffer's radiance.
        pub view_radiance: &'a Texture2d,
    }
}

/// Only where the stencil holds `kind`, overwriting.
const fn kind_tested(kind: i32) -> RenderState {
    RenderState {
        stencil: Some(StencilState {
            func: CompareFunc::Equal,
            reference: kind,
            mask: 0xff,
            fail: StencilOp::Keep,
            depth_fail: StencilOp::Keep,
            pass: StencilOp::Keep,
            write_mask: 0,
        }),
        ..RenderState::OVERWRITE
    }
}

const THESIS: &str = "§5.1 refraction mapping / §5.2 reflection mapping of the sliced object images once a pixel of the surface, Fresnel-composited with the water's colour and the sky; where nothing was drawn the sky and the flat sea z = 0 beyond the mesh with the same mapping; the objects as drawn. Each only where the stencil holds its kind";

/// The view's shading passes. Without anything above the water a frame takes the programs
/// without that stack (ABOVE_STACK 0), which skip its lookups.
pub(super) struct Shading {
    surface: Program<SurfacePixelUniforms<'static>>,
    surface_above: Program<SurfacePixelAboveUniforms<'static>>,
    open: Program<OpenPixelUniforms<'static>>,
    open_above: Program<OpenPixelAboveUniforms<'static>>,
    objects: Program<ObjectPixelUniforms<'static>>,
    quad: Geometry,
    /// The frame's radiance (W m⁻² sr⁻¹ nm⁻¹ of four bands a pixel), with the depth and
    /// stencil of the view's G-buffer.
    pub radiance: FloatTarget,
}

impl Shading {
    /// The programs, and the radiance target sharing `view`'s depth and stencil.
    pub(super) fn new(ctx: &Context, view: &View) -> Result<Shading, GlError> {
        let frag = |kind: i32, above: i32| {
            crate::glsl!("surface_caustics/resolve.frag")
                .with_libraries(&[
                    crate::glsl!("common/camera.glsl"),
                    crate::glsl!("common/surface_light.glsl"),
                    crate::glsl!("surface_caustics/shadow.glsl"),
                    crate::glsl!("surface_caustics/stacks.glsl"),
                    crate::glsl!("surface_caustics/water_shade.glsl"),
                ])
                .define("KIND", kind)
                .define("ABOVE_STACK", above)
        };
        let vert = || crate::glsl!("common/fullscreen.vert");
        Ok(Shading {
            surface: Program::new(ctx, vert(), frag(KIND_SURFACE, 0))?,
            surface_above: Program::new(ctx, vert(), frag(KIND_SURFACE, 1))?,
            open: Program::new(ctx, vert(), frag(KIND_NOTHING, 0))?,
            open_above: Program::new(ctx, vert(), frag(KIND_NOTHING, 1))?,
            objects: Program::new(ctx, vert(), frag(KIND_OBJECT, 0))?,
            quad: Geometry::fullscreen_quad(ctx)?,
            radiance: FloatTarget::sharing_depth_stencil(
                ctx,
                "radiance (the view's depth and stencil)",
                &view.gbuffer,
            )?,
        })
    }

    /// Shades the G-buffer of `view` seen by `camera` on `size` pixels: the surface, where
    /// nothing was drawn (the flat sea's refracted rays with the band-mean index `n_path`),
    /// the objects; `water` the water's uniforms, `above` the stack above the water (None:
    /// nothing there).
    pub(super) fn run<'a>(
        &self,
        ctx: &Context,
        (camera, (width, height)): (&CameraFrame, (usize, usize)),
        n_path: f32,
        water: impl Fn() -> WaterShadeUniforms<'a>,
        above: Option<AboveStackUniforms<'a>>,
        view: &'a View,
    ) -> Result<(), GlError> {
        let g = &view.gbuffer;
        let surface = SurfacePixelUniforms {
            cam_pos: camera.position.to_array(),
            cam_forward: camera.forward.to_array(),
            cam_ortho: camera.orthographic as i32,
            water: water(),
            view_point: g.color_at(1),
            view_normal: g.color_at(2),
            view_refracted: g.color_at(3),
        };
        let open = OpenPixelUniforms {
            camera: Camera::new(camera, width, height),
            n_path,
            water: water(),
        };
        const SURFACE: &str = "view: shading the surface";
        const OPEN: &str = "view: shading where nothing was drawn";
        match above {
            None => {
                self.shade(ctx, SURFACE, KIND_SURFACE, &self.surface, &surface)?;
                self.shade(ctx, OPEN, KIND_NOTHING, &self.open, &open)?;
            }
            Some(above) => {
                let surface = SurfacePixelAboveUniforms { pixel: surface, above };
                self.shade(ctx, SURFACE, KIND_SURFACE, &self.surface_above, &surface)?;
                let open = OpenPixelAboveUniforms { pixel: open, above };
                self.shade(ctx, OPEN, KIND_NOTHING, &self.open_above, &open)?;
            }
        }
        let objects = ObjectPixelUniforms {
            view_radiance: g.color_at(0),
        };
        self.shade(ctx, "view: the objects", KIND_OBJECT, &self.objects, &objects)
    }

    /// One full-screen pass of `program` where the stencil holds `kind`.
    fn shade<U: UniformSet>(
        &self,
        ctx: &Context,
        name: &str,
        kind: i32,
        program: &Program<U>,
        uniforms: &U::Of<'_>,
    ) -> Result<(), GlError> {
        let mut pass = Pass::begin(
            ctx,
            PassDesc {
                name,
                thesis: THESIS,
                target: &self.radiance,
                clear: Clear::NONE,
                state: kind_tested(kind),
            },
        )?;
        pass.draw(program, &self.quad, uniforms, 1)?;
        pass.end()
    }
}
