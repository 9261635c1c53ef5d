//! §5 — caustics due to water-surface waves seen from above: sliced object images for the
//! refractive caustics on underwater objects and the refraction mapping that shows them
//! through the surface (§5.1), reflective caustics on objects above the water by the §4.2
//! stencil method on *reflected* illumination volumes, and reflections of those objects by
//! reflection-mapping sliced images of them (§5.2). Iwasaki, Dobashi & Nishita, "A Fast
//! Rendering Method for Refractive and Reflective Caustics Due to Water Surfaces", Computer
//! Graphics Forum 22(3), 2003. The light model is [`model`]'s, the slices' frames [`slices`].
//!
//! Per frame (`--trace-passes` lists them):
//! 1. CPU: the surface mesh; `sun shadow map` (objects' depth along the sun, read back): a
//!    surface vertex an object hides from the sun lets no light in or out
//!    ([`crate::illumination::IlluminationVolumes::block_vertices`]); the reflective caustics'
//!    `G-buffer` of the objects above the water (normals, eye distances), read back.
//! 2. CPU: the refracted volumes cut at the sample planes (the slabs' boundaries) and the
//!    floor (`illumination`, shared with §4), the reflected volumes cut at heights above the
//!    water; which cross-sections and sub-volumes lie near the objects; the reflected
//!    sub-volumes culled against the G-buffer's depth and batched (`water_light::cull`).
//!    Meanwhile the GL renders `water shadow map` (the objects' parts under z = 0 along the
//!    mean refracted sun) and `reflection shadow map` (parts above z = 0 along the mean
//!    reflected sun), and the first band group's steps 4 and 5's first pass (they read no
//!    volume).
//!
//! Per group of four bands (the reflected sub-volumes' vertex arrays for the group are built
//! on the CPU during step 3):
//! 3. Refractive caustics into the sliced object images (thesis §5.1), two passes for all
//!    slabs: `slabs: cross-sections S′` — for each sample plane j (depth jΔ, j = 0 the surface)
//!    the triangles where the volumes meet it, additive into tile j of the caustic atlas (E_h,
//!    flux-weighted direction; one upload, a vertex range per plane; cross-sections under a
//!    texel are splatted whole into one texel, [`splat`]); `slabs: sliced object images` — for
//!    each slab k the objects projected onto tile k of the image atlas, clipped to the slab by
//!    the near and far planes (the slab's offsets are the depth range), each texel the object's
//!    radiance lit by the caustic of the slab's two planes interpolated in depth
//!    (`glsl/surface_caustics/object_under.frag`) and its depth. Then `floor: cross-sections`:
//!    the volumes cut at the floor's depth into the floor's caustic target (the floor plane is
//!    exact, not sliced; its radiance is evaluated in step 6 where a refracted ray meets it).
//! 4. `reflection slabs` — the parts above the water between vertical planes along the
//!    camera's horizontal forward direction, lit by the sun and sky, clipped to their slab.
//! 5. Reflective caustics (§5.2 with §4.2's figure 7): `reflective caustics: objects' depth`
//!    (the parts above the water in the Z-buffer), then in one pass, per batch of screen-disjoint reflected sub-volumes,
//!    back faces (stencil := 1 behind the object) and front faces (where stencil = 1 in front
//!    of it: add E_⊥ max(0, −r·n) V, reset the stencil) — `water_light::caustics::stencil_passes`.
//!    The value added is the reflected volume's model evaluated at the object point, as in
//!    §4 (`water_light::caustics`, "Shading at P"; `glsl/water_light/caustic.frag` with no
//!    attenuation in air and the reflection shadow map), not E_⊥ interpolated on the face.
//! 6. `view` — two passes. The objects (their parts above the water, with the reflective
//!    caustics: radiance) and the water surface (per grid vertex the refracted viewing ray:
//!    the point, the normal facing the eye and the interpolated refracted ray) into the view's
//!    G-buffer (`surface.frag`, `object_view.frag`); then `view: shading` once a pixel
//!    (`resolve.frag`): the surface's reflected ray from its normal, the lookups in the stacks
//!    (first covered slab along the ray, `stacks.glsl`, skipping the slabs the ray crosses
//!    outside the images' rectangle), composited with Fresnel, the water's attenuation and
//!    colour, and the sky (a refracted ray that meets no slab's object meets the floor: its
//!    radiance from the floor's caustic texel there, with the water shadow map and the
//!    ambient light, `floor_radiance` in `water_shade.glsl`); where nothing was drawn, the sky
//!    and the flat sea z = 0 beyond the mesh with the same mapping (the floor beyond the mesh's
//!    extent is lit by the ambient light only, as in the reference: no sun ray is traced there).
//!
//! The CPU work beside the GL ([`crate::kit::Timer::beside`]) runs in line instead while
//! the context profiles (`bench`'s per-pass times, `render --stats`); the image is the same
//! (`tests/surface_caustics.rs`: `overlapped_frame_equals_the_profiled_frame`).
//!
//! **Choosing the slice per pixel.** The refracted ray crosses the slabs in depth order; the
//! first slab whose image is covered where the ray crosses its mid-plane holds what the ray
//! meets; one secant step then moves the lookup to where the ray reaches the depth stored in
//! that texel. The images are projected along the camera's mean refracted viewing direction
//! (`slices::Stack::refraction`; depth still the offset), not straight down as the thesis's:
//! straight down a steep face turned toward the eye is a thin ring in its slab's image, and a
//! ray crossing the mid-plane beside the ring, or crossing a face just under a plane ("cracks"
//! between slabs), falls through to what lies behind; along the view a ray meets in its slab's
//! image the point it meets. Measured against exact ray tracing with exact light
//! (`reference::surface_caustics::matched`, a submerged teapot close-up): 14.5% at 2 slabs,
//! 8.6% at 8, 5.8% at 32, falling steadily (straight down it was 36%, 38%, 18%; the lookup alone,
//! CPU-emulated: 11.5%, 5.8%, 3.2%) (`tests/surface_caustics.rs`:
//! `caustic_error_falls_with_more_planes`, `sliced_lookup_converges_when_projected_along_the_view`).
//! A ray crossing a surface just under a sample plane at a slant to the projection is bridged
//! from the slab above (`stacks.glsl`).
pub mod animate;
mod frame;
mod masks;
pub mod model;
mod passes;
mod programs;
mod slabs;
pub mod slices;
mod splat;
mod view;

use crate::gl::*;
use crate::kit::{band_groups, Rendered};
use crate::scene::lighting::Lighting;
use crate::scene::{Bottom, Scene};
use model::Band;

/// Per group of four bands: the sky texture and packed uniforms.
struct Group {
    sky: Texture2d,
    n: [f32; 4],
    c: [f32; 4],
    k_d: [f32; 4],
    e_sun: [f32; 4],
    e_air: [f32; 4],
    sun_radiance: [f32; 4],
    ambient0: [f32; 4],
    water_colour: [f32; 4],
    floor_albedo: [f32; 4],
}

struct Programs {
    /// Objects' depth along a light (or the camera): everything, and (`depth_clipped`) only
    /// the parts under or above z = 0.
    depth: RawProgram,
    depth_clipped: RawProgram,
    cross_section: RawProgram,
    /// The same writing E_h only, for the floor's caustics.
    floor_cross_section: RawProgram,
    object_under: RawProgram,
    object_above: RawProgram,
    gbuffer: RawProgram,
    /// Figure 7 steps 2 and 3 on the reflected volumes (`water_light::stencil`).
    stencil_caustics: crate::water_light::caustics::StencilCaustics,
    object_view: RawProgram,
    /// The view's surface mesh into its G-buffer (`view`, step 6).
    surface: RawProgram,
    /// The view's shading of its G-buffer (`resolve.frag`), `[kind][above]`: kind 0 where
    /// nothing was drawn, 1 the surface (the stencil tells them apart); above 0 without the
    /// stack above the water, for frames with nothing above it (its lookup cost ~5–8 ms of
    /// fig12a's view even when empty).
    resolve: [[RawProgram; 2]; 2],
    /// The objects' pixels of the view, copied (kind 2).
    resolve_objects: RawProgram,
}

struct Targets {
    sun_shadow: FloatTarget,
    water_shadow: FloatTarget,
    refl_shadow: FloatTarget,
    caustic: FloatTarget,
    under: FloatTarget,
    /// The volumes cut at the floor's depth (E_h), over the surface's extent; the view
    /// evaluates the floor's radiance from it where a refracted ray meets the floor.
    floor_caustic: FloatTarget,
    above: FloatTarget,
    gbuffer: FloatTarget,
    reflective: FloatTarget,
    /// The objects' radiance and the surface's point, normal and refracted ray a pixel.
    view: FloatTarget,
    radiance: FloatTarget,
}

/// The §5 pipeline: programs and targets, built once; [`SurfaceCaustics::set_scene`] swaps in
/// the next frame of an animation.
pub struct SurfaceCaustics {
    scene: Scene,
    light: Lighting,
    bands: Vec<Band>,
    n_path: f32,
    programs: Programs,
    groups: Vec<Group>,
    targets: Targets,
    quad: Geometry,
    /// The objects' models, loaded once; each frame places them.
    models: crate::scene::models::ModelCache,
}

fn pack(bands: &[Band], g: usize, f: impl Fn(&Band) -> f32) -> [f32; 4] {
    std::array::from_fn(|k| bands.get(g * 4 + k).map_or(0.0, &f))
}

/// What §5 (and its reference) can render: a camera above the water and a flat floor or none.
pub fn check_scene(scene: &Scene) -> Result<(), crate::Error> {
    if scene.camera.position.z <= 0.0 {
        return Err(crate::Error::Unsupported(format!(
            "scene `{}`: §5 looks from above the water: camera.position z must be > 0 (got {})",
            scene.name, scene.camera.position.z
        )));
    }
    match scene.bottom {
        Bottom::Infinite | Bottom::Constant { .. } => Ok(()),
        _ => Err(crate::Error::Unsupported(format!(
            "scene `{}`: pipeline surface_caustics takes bottom.kind = \"constant\" or \"infinite\"",
            scene.name
        ))),
    }
}

/// The atlases stack one tile a slab (or sample plane) vertically: their heights must fit
/// GL_MAX_TEXTURE_SIZE.
fn check_atlases(ctx: &Context, scene: &Scene) -> Result<(), crate::Error> {
    let p = &scene.surface_caustics;
    let max = ctx.info().max_texture_size.max(1) as usize;
    for (what, tiles) in [
        ("(planes + 1)", p.planes + 1),
        ("reflection_planes", p.reflection_planes),
    ] {
        if tiles * p.slice_size > max {
            return Err(crate::Error::Unsupported(format!(
                "scene `{}`: surface_caustics {what} × slice_size = {} × {} = {} must be ≤ {max} (GL_MAX_TEXTURE_SIZE): lower the planes or slice_size",
                scene.name,
                tiles,
                p.slice_size,
                tiles * p.slice_size
            )));
        }
    }
    Ok(())
}

impl SurfaceCaustics {
    /// The scene this pipeline renders.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    pub fn new(ctx: &Context, scene: &Scene) -> Result<SurfaceCaustics, crate::Error> {
        check_scene(scene)?;
        check_atlases(ctx, scene)?;
        let light = Lighting::new(scene);
        let bands = Band::all(scene, &light);
        let under: Vec<_> = bands.iter().map(|b| b.under.clone()).collect();
        let n_path = model::path_index(&under);
        let programs = programs::programs(ctx)?;
        let mut groups = Vec::new();
        for (g, lambdas) in band_groups(&scene.bands).iter().enumerate() {
            groups.push(Group {
                sky: crate::kit::sky_texture(ctx, &light, lambdas)?,
                n: pack(&bands, g, |b| b.under.n),
                c: pack(&bands, g, |b| b.under.c),
                k_d: pack(&bands, g, |b| b.under.k_d),
                e_sun: pack(&bands, g, |b| b.under.e_sun),
                e_air: pack(&bands, g, |b| b.e_air),
                sun_radiance: pack(&bands, g, |b| light.sun_radiance(b.under.lambda)),
                ambient0: pack(&bands, g, |b| b.under.e_amb0),
                water_colour: pack(&bands, g, |b| b.water_colour),
                floor_albedo: pack(&bands, g, |b| b.under.floor_albedo),
            });
        }
        let p = &scene.surface_caustics;
        let (s, f, sm) = (p.slice_size, p.floor_size, p.shadow_map);
        let (w, h) = (scene.image.width, scene.image.height);
        let mrt = |name: &str, w: usize, h: usize| FloatTarget::with_attachments(ctx, name, w, h, 2);
        // The view's G-buffer; the kind of each pixel stays in its stencil for the shading.
        let view = FloatTarget::with_attachments(
            ctx,
            "view G-buffer (objects' radiance; surface point + kind, normal, refracted ray)",
            w,
            h,
            4,
        )?;
        let targets = Targets {
            sun_shadow: FloatTarget::red(ctx, "sun shadow map", sm, sm)?,
            water_shadow: FloatTarget::red(ctx, "water shadow map", sm, sm)?,
            refl_shadow: FloatTarget::red(ctx, "reflection shadow map", sm, sm)?,
            caustic: mrt(
                "sample-plane caustics (E_h, direction), one tile a plane",
                s,
                s * (p.planes + 1),
            )?,
            under: mrt(
                "sliced object images under the water (radiance, depth)",
                s,
                s * p.planes,
            )?,
            floor_caustic: FloatTarget::new(ctx, "floor caustics (E_h)", f, f)?,
            above: mrt(
                "sliced object images above the water (radiance, offset)",
                s,
                s * p.reflection_planes,
            )?,
            gbuffer: FloatTarget::new(ctx, "G-buffer (normal, distance)", w, h)?,
            reflective: FloatTarget::new(ctx, "reflective caustic irradiance", w, h)?,
            radiance: FloatTarget::sharing_depth_stencil(ctx, "radiance (the view's depth and stencil)", &view)?,
            view,
        };
        Ok(SurfaceCaustics {
            scene: scene.clone(),
            light,
            bands,
            n_path,
            programs,
            groups,
            targets,
            quad: Geometry::fullscreen_quad(ctx)?,
            models: {
                let mut m = crate::scene::models::ModelCache::default();
                m.load(&scene.objects)?;
                m
            },
        })
    }

    /// The next frame: a scene with the same image size, bands and §5 parameters (the surface
    /// and the objects' placement may change).
    pub fn set_scene(&mut self, scene: &Scene) -> Result<(), crate::Error> {
        check_scene(scene)?;
        let same = scene.image.width == self.scene.image.width
            && scene.image.height == self.scene.image.height
            && scene.bands == self.scene.bands
            && scene.surface_caustics == self.scene.surface_caustics;
        if !same {
            return Err(crate::Error::Unsupported(
                "set_scene: the image size, bands and [surface_caustics] must stay the same".into(),
            ));
        }
        self.models.load(&scene.objects)?;
        self.scene = scene.clone();
        Ok(())
    }

    pub fn render(&self, ctx: &Context) -> Result<Rendered, crate::Error> {
        Ok(self.render_detail(ctx)?.0)
    }
}

pub use frame::FrameStats;

impl crate::kit::Section for SurfaceCaustics {
    fn check_scene(scene: &Scene) -> Result<(), crate::Error> {
        check_scene(scene)
    }
    fn new(ctx: &Context, scene: &Scene) -> Result<SurfaceCaustics, crate::Error> {
        SurfaceCaustics::new(ctx, scene)
    }
    fn scene(&self) -> &Scene {
        &self.scene
    }
    fn set_scene(&mut self, _ctx: &Context, scene: &Scene) -> Result<(), crate::Error> {
        SurfaceCaustics::set_scene(self, scene)
    }
    fn draw(
        &self,
        ctx: &Context,
        _opts: &crate::kit::RenderOptions,
        timer: &mut crate::kit::Timer,
        sink: &mut dyn crate::kit::GroupSink,
    ) -> Result<(), crate::Error> {
        self.draw_detail(ctx, timer, sink).map(|_| ())
    }
}
