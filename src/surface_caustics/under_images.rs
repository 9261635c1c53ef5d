//! §5.1's sliced object images under the water: slab k (depths kΔ … (k+1)Δ) of the objects
//! projected along the refraction stack's direction onto tile k of the image atlas, clipped to
//! the slab by the near and far planes. Each texel holds the object's radiance
//! ρ/π (E + E_a0 e^{−K d}) and its depth d: E is the caustic of the slab's two sample planes
//! (tiles k and k + 1 of the caustic atlas, [`super::cross_sections`]) where the refracted sun
//! through the point meets them, carried to the point along the light's mean direction and
//! interpolated in depth, times the shadow map along the refracted sun.
//! `glsl/surface_caustics/slice.vert` + `object_under.frag`.
use glam::Vec3;

use super::light::BandGroup;
use super::objects::SlicedObjects;
use super::shadow_maps::WaterShadowUniforms;
use super::slices::{SliceUniforms, Stack};
use crate::gl::{Clear, Context, FloatTarget, GlError, Pass, PassDesc, Program, RenderState, Texture2d};
use crate::scene::SurfaceCausticsParams;

crate::uniforms! {
    /// The uniforms of `slice.vert` + `object_under.frag`.
    pub(super) struct ObjectUnderUniforms<'a> {
        /// Where slab k's tile lies, its offsets clipped ([`Stack::slab_uniforms`]).
        pub slice: SliceUniforms,
        /// Texels per side of a tile (`tile.glsl`).
        pub tile_px: i32,
        /// The slab's depths, metres.
        pub slab: [f32; 2],
        /// How far past the slab's depths an object point still counts as in it, metres
        /// ([`super::slices::SEAM`]).
        pub seam: f32,
        /// The flat-water refracted sun (unit, going down).
        pub flat_dir: Vec3,
        /// The direction the images are projected along ([`Stack::proj`]).
        pub proj_dir: Vec3,
        /// The caustic atlas: E_h per band (W m⁻² nm⁻¹), the flux-weighted direction.
        pub caustic_e: &'a Texture2d,
        pub caustic_dir: &'a Texture2d,
        /// Beam attenuation c, m⁻¹; ambient irradiance under the surface E_a0 (W m⁻² nm⁻¹)
        /// and its diffuse attenuation K (m⁻¹), per band.
        pub attenuation: [f32; 4],
        pub ambient0: [f32; 4],
        pub k_d: [f32; 4],
        /// The shadow map along the refracted sun.
        pub water_shadow: WaterShadowUniforms<'a>,
    }
}

/// The sliced object images under the water.
pub(super) struct UnderImages {
    program: Program<ObjectUnderUniforms<'static>>,
    /// One tile of `slice_size`² texels a slab (attachment 0: radiance, W m⁻² sr⁻¹ nm⁻¹;
    /// 1: (depth in metres, 1 where covered, 0, 0)).
    pub atlas: FloatTarget,
}

impl UnderImages {
    /// The program and the atlas for the parameters `p`.
    pub(super) fn new(ctx: &Context, p: &SurfaceCausticsParams) -> Result<UnderImages, GlError> {
        Ok(UnderImages {
            program: Program::new(
                ctx,
                crate::glsl!("surface_caustics/slice.vert"),
                crate::glsl!("surface_caustics/object_under.frag").with_libraries(&[
                    crate::glsl!("surface_caustics/light.glsl"),
                    crate::glsl!("surface_caustics/shadow.glsl"),
                    crate::glsl!("surface_caustics/tile.glsl"),
                ]),
            )?,
            atlas: FloatTarget::with_attachments(
                ctx,
                "sliced object images under the water (radiance, depth)",
                p.slice_size,
                p.slice_size * p.planes,
                2,
            )?,
        })
    }

    /// Every slab k of `stack` (its objects' triangles `objects.under[k]`) into tile k of the
    /// atlas's `tiles`, lit by the caustic atlas `caustics` ([`super::cross_sections`]) and the
    /// light of band group `g`, shadowed by `shadow`; `flat_dir` the flat-water refracted sun.
    pub(super) fn run(
        &self,
        ctx: &Context,
        (stack, tiles): (&Stack, usize),
        objects: &SlicedObjects,
        caustics: &FloatTarget,
        flat_dir: Vec3,
        (g, shadow): (&BandGroup, WaterShadowUniforms),
    ) -> Result<(), GlError> {
        let mut pass = Pass::begin(
            ctx,
            PassDesc {
                name: "slabs: sliced object images",
                thesis: "§5.1: the object surface between two sample planes projected onto the plane, lit by the caustic stored there, slab k into tile k",
                target: &self.atlas,
                clear: Clear::DEPTH_STENCIL,
                state: RenderState::OPAQUE_DEPTH,
            },
        )?;
        // The radiance (attachment 0) is read only where the aux image says a slab holds
        // object surface (stacks.glsl), so only the aux image is cleared.
        pass.clear_attachment(1, [0.0; 4]);
        for k in 0..stack.count {
            let (Some(o), Some(&(first, count))) = (&objects.geometry, objects.under.get(k)) else {
                continue;
            };
            let (lo, hi) = stack.slab(k);
            let u = ObjectUnderUniforms {
                slice: stack.slab_uniforms(k, tiles),
                tile_px: stack.size as i32,
                slab: [lo, hi],
                seam: super::slices::SEAM,
                flat_dir,
                proj_dir: stack.proj,
                caustic_e: caustics.color_at(0),
                caustic_dir: caustics.color_at(1),
                attenuation: g.c,
                ambient0: g.ambient0,
                k_d: g.k_d,
                water_shadow: shadow,
            };
            pass.draw_range(&self.program, o, &u, first, count)?;
        }
        pass.end()
    }
}
