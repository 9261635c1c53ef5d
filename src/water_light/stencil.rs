//! The pass of figure 7's steps 2 and 3 (`caustics`' docs, "Batching", "Stencil", "Shading
//! at P"), shared by §4's caustics and §5's reflective caustics: its two programs
//! (`glsl/water_light/stencil.*` for the back faces, `glsl/water_light/caustic.*` for the
//! front faces), their uniforms, render states, and every batch in one GL pass.
use crate::gl::{
    Blend, Clear, CompareFunc, Context, CullFace, FloatTarget, Geometry, GlError, Pass, PassDesc, Program, RenderState,
    StencilOp, StencilState, Texture2d,
};
use crate::kit::Camera;

crate::uniforms! {
    /// The uniforms of `glsl/water_light/stencil.vert`.
    pub struct StencilUniforms {
        /// World → clip, column-major.
        pub view_projection: glam::Mat4,
    }
}

crate::uniforms! {
    /// The uniforms of `glsl/water_light/caustic.vert` + `caustic.frag`: the volume model at
    /// the object point P read from the G-buffer, shadowed by the shadow map.
    pub struct CausticUniforms<'a> {
        /// The camera (`glsl/common/camera.glsl`).
        pub camera: Camera,
        /// World → clip, column-major.
        pub view_projection: glam::Mat4,
        /// The G-buffer: object point P (xyz, metres) and its facing (w) per pixel.
        pub gbuffer: &'a Texture2d,
        /// The shadow map: light-space depth of the nearest occluder, metres.
        pub shadow_map: &'a Texture2d,
        /// World → shadow-map clip ([`super::ShadowFrame::matrix`]).
        pub shadow_matrix: glam::Mat4,
        /// Unit direction of the light in the shadow map's frame.
        pub light_dir: glam::Vec3,
        /// Shadow depth bias, metres.
        pub shadow_bias: f32,
        /// Beam attenuation c per band, m⁻¹ (0 in air).
        pub attenuation: [f32; 4],
        /// 1: the irradiance of the cross-section at P's depth (the corrected method); 0: the
        /// sub-volume's corner intensities interpolated (the thesis's;
        /// [`super::caustics::SlabTerms::irradiance_at`]).
        pub exact_section: i32,
    }
}

/// Figure 7 steps 2 and 3: the programs of the back and the front faces.
pub struct StencilCaustics {
    /// Step 2: positions only and an empty fragment shader (the stencil does the work, colour
    /// writes are off). The back faces cover as much of the screen as the front faces; with
    /// the front faces' program they would run its vertex outputs and shading for nothing.
    stencil: Program<StencilUniforms>,
    /// Step 3: the volume model at the object point P.
    caustic: Program<CausticUniforms<'static>>,
}

/// Figure 7 step 2: back faces, no colour or depth writes, stencil := 1 where they fail LESS
/// (behind the object surface in the Z-buffer, or at its depth: a face the depth buffer cannot
/// tell from the surface counts as behind it).
pub const BACK_FACES: RenderState = RenderState {
    stencil: Some(StencilState {
        func: CompareFunc::Always,
        reference: 1,
        mask: 0xff,
        fail: StencilOp::Keep,
        depth_fail: StencilOp::Replace,
        pass: StencilOp::Keep,
        write_mask: 0xff,
    }),
    cull: Some(CullFace::Front),
    ..RenderState::plain(None, Some(CompareFunc::Less), false, false)
};

/// Figure 7 step 3: front faces where stencil = 1 and they pass LEQUAL (in front of the object
/// surface, or at its depth) add (ONE, ONE); the stencil is reset on pass and on depth fail.
/// Ties count as inside in both steps: a face that the depth buffer rounds onto the object
/// point (within its resolution, ~5·10⁻⁴ m at 20 m from a camera with a 5 cm near plane; a
/// hull side face passing next to the point) would otherwise leave the point unlit, and a
/// point wrongly taken inside gets no light from the shading at P (`caustics`' docs), which
/// tests the sub-volume's cross-section at the point's own depth.
pub const FRONT_FACES: RenderState = RenderState {
    stencil: Some(StencilState {
        func: CompareFunc::Equal,
        reference: 1,
        mask: 0xff,
        fail: StencilOp::Keep,
        depth_fail: StencilOp::Zero,
        pass: StencilOp::Zero,
        write_mask: 0xff,
    }),
    cull: Some(CullFace::Back),
    ..RenderState::plain(Some(Blend::ADD), Some(CompareFunc::LessEqual), false, true)
};

/// Every batch's sub-volume faces in one uploaded geometry, batch after batch, and each
/// batch's index ranges, near flag and scissor (for [`StencilCaustics::run`]).
pub struct Batched {
    /// The faces (`caustics::batched_arrays`' attributes, indexed).
    pub geometry: Geometry,
    /// Per batch: first index and index count of the faces facing away from the camera
    /// (step 2), then of those facing it (step 3) (`caustics::ScreenFacing`).
    pub ranges: Vec<[(usize, usize); 2]>,
    /// Per batch: [`super::caustics::Batch::near`].
    pub near: Vec<bool>,
    /// Per batch: [`super::caustics::Batch::scissor`], pixels.
    pub scissors: Vec<Option<[usize; 4]>>,
}

impl StencilCaustics {
    /// Compiles both programs.
    pub fn new(ctx: &Context) -> Result<StencilCaustics, GlError> {
        Ok(StencilCaustics {
            stencil: Program::new(
                ctx,
                crate::glsl!("water_light/stencil.vert"),
                crate::glsl!("water_light/stencil.frag"),
            )?,
            caustic: Program::new(
                ctx,
                crate::glsl!("water_light/caustic.vert"),
                crate::glsl!("water_light/caustic.frag").with_libraries(&[crate::glsl!("common/camera.glsl")]),
            )?,
        })
    }

    /// Figure 7 steps 2 and 3 for every batch, in one pass on `target` (whose depth already
    /// holds the objects, step 1, and whose stencil is 0): per batch the back faces set
    /// stencil 1 behind the objects, then the front faces add their light where stencil = 1
    /// and reset it. The stencil is cleared after a batch with a near-clipped sub-volume
    /// (`caustics`' docs). Each batch's two draws are scissored to the tiles its sub-volumes
    /// can light ([`super::caustics::Batch::scissor`]: the same image, fewer fragments).
    pub fn run(
        &self,
        ctx: &Context,
        (name, thesis): (&str, &str),
        target: &FloatTarget,
        batched: &Batched,
        front: &CausticUniforms,
    ) -> Result<(), GlError> {
        let back = StencilUniforms {
            view_projection: front.view_projection,
        };
        let mut pass = Pass::begin(
            ctx,
            PassDesc {
                name,
                thesis,
                target,
                clear: Clear::NONE,
                state: BACK_FACES,
            },
        )?;
        let g = &batched.geometry;
        let mut dirty = false;
        for ((&[(b0, bn), (f0, fn_)], &near), &scissor) in
            batched.ranges.iter().zip(&batched.near).zip(&batched.scissors)
        {
            if dirty {
                pass.clear_stencil(0);
            }
            dirty = near;
            pass.set_scissor(scissor);
            pass.set_state(BACK_FACES);
            pass.draw_range(&self.stencil, g, &back, b0, bn)?;
            pass.set_state(FRONT_FACES);
            pass.draw_range(&self.caustic, g, front, f0, fn_)?;
        }
        pass.end()
    }
}
