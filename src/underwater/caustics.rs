//! §4.2 caustics on the objects and the floor, figure 7 steps 2 and 3 on §4's sub-volumes
//! (`water_light::caustics` has the method): the culled batches' closed surfaces, each corner
//! with its slab's terms, drawn by [`StencilCaustics`] into the irradiance target, whose
//! Z-buffer holds the objects (step 1, `objects`). Per pixel it adds
//!     E = E_⊥(P) max(0, −r·n) V(P)   (W m⁻² nm⁻¹)
//! for the sub-volume holding the pixel's object point P, V the shadow-map visibility; E_⊥(P)
//! the sub-volume's corner intensities interpolated in the thesis method, the cross-section at
//! P's depth in the corrected one (`water_light::caustics`, "Shading at P").
use super::data::Illumination;
use super::view::View;
use crate::gl::{Context, FloatTarget, GlError, Texture2d};
use crate::scene::Method;
use crate::water_light::caustics::{
    batched_arrays, slab_terms, Batch, Batched, CausticUniforms, ScreenFacing, StencilCaustics,
};
use crate::water_light::ShadowFrame;

/// The pass's name and thesis step.
const NAMES: (&str, &str) = (
    "caustics: back faces, front faces per batch",
    "§4.2 fig. 7 steps 2 and 3 per batch of screen-disjoint sub-volumes: back faces set stencil 1 where they lie behind the object; front faces where stencil = 1 and in front add E_perp max(0, -r.n) V and reset it",
);

/// What the front faces' shader reads besides the camera.
pub(super) struct CausticInputs<'a> {
    /// The G-buffer of normals and distances.
    pub(super) gbuffer: &'a Texture2d,
    /// The shadow map (light-space depth, metres).
    pub(super) shadow_map: &'a Texture2d,
    /// The shadow map's frame.
    pub(super) shadow: &'a ShadowFrame,
    /// Beam attenuation c per band of the group, m⁻¹.
    pub(super) attenuation: [f32; 4],
    /// The scene's method (the irradiance inside a sub-volume, `water_light::caustics`).
    pub(super) method: Method,
}

/// Figure 7 steps 2 and 3 (`water_light::caustics::StencilCaustics`'s two programs).
pub(super) struct Caustics {
    stencil: StencilCaustics,
}

impl Caustics {
    /// Compiles the pass's program(s).
    pub(super) fn new(ctx: &Context) -> Result<Caustics, GlError> {
        Ok(Caustics {
            stencil: StencilCaustics::new(ctx)?,
        })
    }

    /// The batches' faces for band group `group`, uploaded (None when no batch holds a
    /// sub-volume): the corners of sub-volume `volume * planes + slab` are vertices
    /// `(volume * levels + slab) * 3 ..` of the slab vertices, with their [`slab_terms`].
    pub(super) fn upload(
        ctx: &Context,
        ill: &Illumination,
        batches: &[Batch],
        group: usize,
        view: &View,
    ) -> Result<Option<Batched>, GlError> {
        let vols = &ill.vols;
        let (planes, levels) = (vols.planes().len(), vols.level_count());
        let facing = ScreenFacing {
            view_projection: view.view_projection,
            size: view.size,
        };
        batched_arrays(
            &ill.verts,
            batches,
            |slab| (slab / planes * levels + slab % planes) * 3,
            group,
            &|slab| slab_terms(vols, slab / planes, slab % planes, group),
            &facing,
        )
        .map(|a| a.upload(ctx, "sub-volume faces"))
        .transpose()
    }

    /// `caustics: back faces, front faces per batch` into `target` (irradiance; its depth
    /// holds the objects, its stencil is 0).
    pub(super) fn run(
        &self,
        ctx: &Context,
        target: &FloatTarget,
        batched: &Batched,
        view: &View,
        inputs: &CausticInputs,
    ) -> Result<(), GlError> {
        let u = CausticUniforms {
            camera: view.camera(),
            view_projection: view.view_projection,
            gbuffer: inputs.gbuffer,
            shadow_map: inputs.shadow_map,
            shadow_matrix: inputs.shadow.matrix,
            light_dir: inputs.shadow.dir,
            shadow_bias: inputs.shadow.bias,
            attenuation: inputs.attenuation,
            exact_section: (inputs.method == Method::Corrected) as i32,
        };
        self.stencil.run(ctx, NAMES, target, batched, &u)
    }
}
