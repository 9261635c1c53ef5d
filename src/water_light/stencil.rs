//! Figure 7's steps 2 and 3 (the parent module's docs, "Batching", "Stencil"): the render
//! states, the back faces' program, and the batches' passes in one GL pass.
use crate::gl::{
    Blend, Clear, CompareFunc, Context, CullFace, FloatTarget, Geometry, GlError, Pass, PassDesc, RawProgram,
    RenderState, StencilOp, StencilState, Uniform, UniformKind,
};

/// Figure 7 step 2: back faces, no colour or depth writes, stencil := 1 where they fail LESS
/// (behind the object surface in the Z-buffer).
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

/// Figure 7 step 3: front faces where stencil = 1 and they pass LESS (in front of the object
/// surface) add (ONE, ONE); the stencil is reset on pass and on depth fail.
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
    ..RenderState::plain(Some(Blend::ADD), Some(CompareFunc::Less), false, true)
};

/// Every batch's sub-volume faces in one uploaded geometry, batch after batch, and each
/// batch's index range and near flag (for [`stencil_passes`]).
pub struct Batched {
    pub geometry: Geometry,
    /// Per batch: first index and index count of the faces facing away from the camera
    /// (step 2), then of those facing it (step 3) (`facing`).
    pub ranges: Vec<[(usize, usize); 2]>,
    /// Per batch: [`Batch::near`].
    pub near: Vec<bool>,
    /// Per batch: [`Batch::scissor`].
    pub scissors: Vec<Option<[usize; 4]>>,
}

/// Figure 7 step 2's program: positions only and an empty fragment shader (the stencil does
/// the work, colour writes are off), its one uniform `view_projection`. The back faces cover
/// as much of the screen as the front faces, and with the front faces' program they ran its
/// vertex outputs and shading for nothing.
pub fn stencil_program(ctx: &Context) -> Result<RawProgram, GlError> {
    RawProgram::new(
        ctx,
        crate::glsl!("water_light/stencil.vert"),
        crate::glsl!("water_light/stencil.frag"),
        &[("view_projection", UniformKind::Mat4)],
    )
}

/// Figure 7 steps 2 and 3 for every batch, in one pass on `target` (whose depth already holds
/// the objects, step 1, and whose stencil is 0): per batch the back faces with `back`'s
/// program and uniforms set stencil 1 behind the objects, then the front faces with `front`'s
/// add their light where stencil = 1 and reset it. The stencil is cleared after a batch with
/// a near-clipped sub-volume (module docs). Each batch's two draws are scissored to the tiles
/// its sub-volumes can light ([`Batch::scissor`]: the same image, fewer fragments).
pub fn stencil_passes(
    ctx: &Context,
    (name, thesis): (&str, &str),
    target: &FloatTarget,
    batched: &Batched,
    back: (&RawProgram, &[(&str, Uniform)]),
    front: (&RawProgram, &[(&str, Uniform)]),
) -> Result<(), GlError> {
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
    for ((&[(b0, bn), (f0, fn_)], &near), &scissor) in batched.ranges.iter().zip(&batched.near).zip(&batched.scissors) {
        if dirty {
            pass.clear_stencil(0);
        }
        dirty = near;
        pass.set_scissor(scissor);
        pass.set_state(BACK_FACES);
        pass.draw_range_raw(back.0, g, back.1, b0, bn)?;
        pass.set_state(FRONT_FACES);
        pass.draw_range_raw(front.0, g, front.1, f0, fn_)?;
    }
    pass.end()
}
