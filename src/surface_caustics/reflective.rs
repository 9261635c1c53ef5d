//! §5.2's reflective caustics: sunlight reflected by the waves onto the objects above the
//! water, by §4.2's stencil method (figure 7, `water_light::stencil`) on the *reflected*
//! illumination volumes. The objects above the water go into a G-buffer (unit normal facing
//! the eye, distance along the viewing ray), read back to cull and batch the reflected
//! sub-volumes (`water_light::cull`); step 1 puts them in the Z-buffer; steps 2 and 3 add, per
//! batch of screen-disjoint sub-volumes, the reflected volume's model at the object point
//! (E_⊥ max(0, −r·n) V with no attenuation in air, V the shadow map along the mean reflected
//! sun). `glsl/surface_caustics/view.vert` + `gbuffer.frag`, `depth.frag`; `glsl/water_light/`.
use glam::{Mat4, Vec3};

use super::objects::SlicedObjects;
use super::shadow_maps::DepthUniforms;
use crate::gl::{Clear, CompareFunc, Context, FloatTarget, GlError, Pass, PassDesc, Program, RenderState, Texture2d};
use crate::kit::Camera;
use crate::scene::Method;
use crate::water_light::caustics::{BatchedArrays, CausticUniforms, StencilCaustics};
use crate::water_light::ShadowFrame;

crate::uniforms! {
    /// The uniforms of `view.vert` + `gbuffer.frag`.
    pub(super) struct GBufferUniforms {
        /// The camera (`glsl/common/camera.glsl`).
        pub camera: Camera,
        /// World → clip, column-major.
        pub view_projection: Mat4,
    }
}

/// Figure 7 step 1: depth only, no colour.
const DEPTH_ONLY: RenderState = RenderState::plain(None, Some(CompareFunc::Less), true, false);

/// The reflective caustics' programs and targets.
pub(super) struct ReflectiveCaustics {
    gbuffer_program: Program<GBufferUniforms>,
    /// Figure 7 steps 2 and 3.
    stencil: StencilCaustics,
    /// The objects above the water: unit normal facing the eye (xyz), distance along the
    /// viewing ray (w, metres), a pixel of the view.
    pub gbuffer: FloatTarget,
    /// The reflective caustics' irradiance on them, W m⁻² nm⁻¹ per band, a pixel of the view.
    pub irradiance: FloatTarget,
}

impl ReflectiveCaustics {
    /// The programs, and targets of the view's `width` × `height` pixels.
    pub(super) fn new(ctx: &Context, width: usize, height: usize) -> Result<ReflectiveCaustics, GlError> {
        Ok(ReflectiveCaustics {
            gbuffer_program: Program::new(
                ctx,
                crate::glsl!("surface_caustics/view.vert"),
                crate::glsl!("surface_caustics/gbuffer.frag").with_libraries(&[crate::glsl!("common/camera.glsl")]),
            )?,
            stencil: StencilCaustics::new(ctx)?,
            gbuffer: FloatTarget::new(ctx, "G-buffer (normal, distance)", width, height)?,
            irradiance: FloatTarget::new(ctx, "reflective caustic irradiance", width, height)?,
        })
    }

    /// The objects above the water (the parts that take reflective caustics; a camera above
    /// the water never sees a part under it in front of one above) into the G-buffer, read
    /// back (RGBA a pixel, row 0 at the bottom); None when there are none.
    pub(super) fn gbuffer(
        &self,
        ctx: &Context,
        objects: &SlicedObjects,
        camera: Camera,
        view_projection: Mat4,
    ) -> Result<Option<Vec<f32>>, GlError> {
        let (Some(geometry), (first, count)) = (objects.geometry.as_ref(), objects.above_water) else {
            return Ok(None);
        };
        if count == 0 {
            return Ok(None);
        }
        let mut pass = Pass::begin(
            ctx,
            PassDesc {
                name: "G-buffer",
                thesis: "§5.2: object normals and eye distances for the reflective caustics",
                target: &self.gbuffer,
                clear: Clear::ALL,
                state: RenderState::OPAQUE_DEPTH,
            },
        )?;
        let u = GBufferUniforms {
            camera,
            view_projection,
        };
        pass.draw_range(&self.gbuffer_program, geometry, &u, first, count)?;
        pass.end()?;
        self.gbuffer.read_rgba(ctx).map(Some)
    }

    /// Figure 7 step 1: the irradiance target cleared, the objects above the water in its
    /// Z-buffer, drawn with the shadow maps' `depth` program (nothing drawn without objects).
    pub(super) fn depth(
        &self,
        ctx: &Context,
        depth: &Program<DepthUniforms>,
        objects: &SlicedObjects,
        view_projection: Mat4,
    ) -> Result<(), GlError> {
        let Some(geometry) = objects.geometry.as_ref() else {
            let names = ("reflective caustics: none", "§5.2: nothing above the water to light");
            return Pass::begin(ctx, desc(names, &self.irradiance, RenderState::OPAQUE_DEPTH))?.end();
        };
        let mut pass = Pass::begin(
            ctx,
            desc(
                (
                    "reflective caustics: objects' depth",
                    "§5.2 with §4.2 fig. 7 step 1: the objects' depth in the Z-buffer",
                ),
                &self.irradiance,
                DEPTH_ONLY,
            ),
        )?;
        let u = DepthUniforms {
            view_projection,
            light_dir: Vec3::Z,
        };
        let (first, count) = objects.above_water;
        pass.draw_range(depth, geometry, &u, first, count)?;
        pass.end()
    }

    /// Figure 7 steps 2 and 3: the batched reflected sub-volumes `arrays` (None: nothing to
    /// add) added into the irradiance target, whose Z-buffer holds the objects
    /// ([`Self::depth`]); the object point P from the G-buffer, shadowed by the reflection
    /// shadow map `shadow_map` of frame `shadow`; the irradiance inside a sub-volume by
    /// `method` (`water_light::caustics`, "Shading at P").
    pub(super) fn caustics(
        &self,
        ctx: &Context,
        arrays: Option<BatchedArrays>,
        (camera, view_projection): (Camera, Mat4),
        (shadow_map, shadow): (&Texture2d, &ShadowFrame),
        method: Method,
    ) -> Result<(), GlError> {
        let Some(arrays) = arrays else {
            return Ok(()); // nothing above the water to light: the target stays clear
        };
        let u = CausticUniforms {
            camera,
            view_projection,
            gbuffer: self.gbuffer.color(),
            shadow_map,
            shadow_matrix: shadow.matrix,
            light_dir: shadow.dir,
            shadow_bias: shadow.bias,
            attenuation: [0.0; 4], // no attenuation in air
            exact_section: (method == Method::Corrected) as i32,
        };
        let batched = arrays.upload(ctx, "reflected sub-volume faces")?;
        self.stencil.run(
            ctx,
            (
                "reflective caustics: back faces, front faces per batch",
                "§5.2 with §4.2 fig. 7 steps 2 and 3 per batch of screen-disjoint reflected sub-volumes: back faces set stencil 1 behind the object; front faces where stencil = 1 and in front add E_perp max(0, -r.n) V and reset it",
            ),
            &self.irradiance,
            &batched,
            &u,
        )
    }
}

fn desc<'a>((name, thesis): (&'a str, &'a str), target: &'a FloatTarget, state: RenderState) -> PassDesc<'a> {
    PassDesc {
        name,
        thesis,
        target,
        clear: Clear::ALL,
        state,
    }
}

/// The six corners of every reflected sub-volume in `positions` (its vertex positions, six
/// vertices of three floats a sub-volume), for culling and batching (`water_light::cull`).
pub(super) fn corners(positions: &[f32]) -> Vec<[Vec3; 6]> {
    positions
        .chunks_exact(18)
        .map(|c| std::array::from_fn(|i| Vec3::new(c[3 * i], c[3 * i + 1], c[3 * i + 2])))
        .collect()
}
