//! §5.2's sliced object images above the water, for their reflection: the objects' parts
//! above z = 0 between two vertical planes across the camera's horizontal forward direction n
//! (slab j of `reflection_planes`), seen along n, into tile j of the image atlas, clipped to
//! the slab by the near and far planes. Each texel holds the radiance
//! ρ/π (E_sun max(0, n·s) V_s + E_air) (the reflective caustics are not carried into the
//! reflection) and its offset along n. `glsl/surface_caustics/slice.vert` + `object_above.frag`.
use glam::Vec3;

use super::light::BandGroup;
use super::objects::SlicedObjects;
use super::shadow_maps::SunShadowUniforms;
use super::slices::{SliceUniforms, Stack};
use crate::gl::{Clear, Context, FloatTarget, GlError, Pass, PassDesc, Program, RenderState};
use crate::scene::SurfaceCausticsParams;

crate::uniforms! {
    /// The uniforms of `slice.vert` + `object_above.frag`.
    pub(super) struct ObjectAboveUniforms<'a> {
        /// Where slab j's tile lies, its offsets clipped ([`Stack::slab_uniforms`]).
        pub slice: SliceUniforms,
        /// Texels per side of a tile (`tile.glsl`).
        pub tile_px: i32,
        /// The slab's offsets along n, metres.
        pub slab: [f32; 2],
        /// Unit direction toward the sun.
        pub sun_dir: Vec3,
        /// Solar irradiance, and the ambient irradiance above the water, W m⁻² nm⁻¹ per band.
        pub e_sun: [f32; 4],
        pub e_air: [f32; 4],
        /// The sun's shadow map.
        pub sun_shadow: SunShadowUniforms<'a>,
    }
}

/// The sliced object images above the water.
pub(super) struct AboveImages {
    program: Program<ObjectAboveUniforms<'static>>,
    /// One tile of `slice_size`² texels a slab (attachment 0: radiance, W m⁻² sr⁻¹ nm⁻¹;
    /// 1: (offset in metres, 1 where covered, 0, 0)).
    pub atlas: FloatTarget,
}

impl AboveImages {
    /// The program and the atlas for the parameters `p`.
    pub(super) fn new(ctx: &Context, p: &SurfaceCausticsParams) -> Result<AboveImages, GlError> {
        Ok(AboveImages {
            program: Program::new(
                ctx,
                crate::glsl!("surface_caustics/slice.vert"),
                crate::glsl!("surface_caustics/object_above.frag").with_libraries(&[
                    crate::glsl!("surface_caustics/light.glsl"),
                    crate::glsl!("surface_caustics/shadow.glsl"),
                    crate::glsl!("surface_caustics/tile.glsl"),
                ]),
            )?,
            atlas: FloatTarget::with_attachments(
                ctx,
                "sliced object images above the water (radiance, offset)",
                p.slice_size,
                p.slice_size * p.reflection_planes,
                2,
            )?,
        })
    }

    /// Every slab j of `stack` (its objects' triangles `objects.above[j]`) into tile j of the
    /// atlas's `tiles`, lit by the sun `sun_dir` and the light of band group `g`, shadowed by
    /// `shadow`.
    pub(super) fn run(
        &self,
        ctx: &Context,
        (stack, tiles): (&Stack, usize),
        objects: &SlicedObjects,
        sun_dir: Vec3,
        g: &BandGroup,
        shadow: SunShadowUniforms,
    ) -> Result<(), GlError> {
        let mut pass = Pass::begin(
            ctx,
            PassDesc {
                name: "reflection slabs: sliced object images",
                thesis: "§5.2: the objects above the water between two vertical planes, seen along the camera's horizontal direction, for the reflection mapping, slab j into tile j",
                target: &self.atlas,
                clear: Clear::DEPTH_STENCIL,
                state: RenderState::OPAQUE_DEPTH,
            },
        )?;
        pass.clear_attachment(1, [0.0; 4]); // only aux is read where nothing was written
        for j in 0..stack.count {
            let (Some(o), Some(&(first, count))) = (&objects.geometry, objects.above.get(j)) else {
                continue;
            };
            let (lo, hi) = stack.slab(j);
            let u = ObjectAboveUniforms {
                slice: stack.slab_uniforms(j, tiles),
                tile_px: stack.size as i32,
                slab: [lo, hi],
                sun_dir,
                e_sun: g.e_sun,
                e_air: g.e_air,
                sun_shadow: shadow,
            };
            pass.draw_range(&self.program, o, &u, first, count)?;
        }
        pass.end()
    }
}
