//! §4 — the viewpoint under water: light shafts through illumination volumes split into
//! tetrahedra (§4.1) and caustics on objects by the Z-buffer and stencil buffer (§4.2), with
//! shadow maps. Iwasaki, Dobashi & Nishita, "Efficient Rendering of Optical Effects within
//! Water Using Graphics Hardware" (Pacific Graphics 2001) and "An Efficient Method for
//! Rendering Underwater Optical Effects Using Graphics Hardware" (CGF 21(4), 2002).
//!
//! The surface mesh refracts the sun at every vertex; the illumination volumes, their
//! flux-conserving irradiance and the sub-volumes between the sample planes (depths (k + 1) ·
//! `underwater.spacing` metres, k < `underwater.planes`) come from `illumination`. The light
//! model (ambient light, attenuation toward the eye, Snell's window) is `water_light`'s.
//! Passes (`--trace-passes`), each in the file of its unit:
//!
//! 1. `shadow map` (once, `objects`): the objects' light-space depth s = r̄·x along the mean
//!    refracted sun ray r̄ (`underwater.shadow_map`² texels); read back for the shafts' vertices.
//! 2. `G-buffer: normals, distance` (once, `objects`): the normal facing the eye and the
//!    distance t along the viewing ray; read back for `water_light::cull`, which leaves out
//!    the sub-volumes that cannot light an object point from the caustics and batches the rest,
//!    and leaves out of the shafts what is off screen or wholly under a flat floor.
//!
//! Per group of four bands:
//!
//! 3. `G-buffer: albedo` (`objects`).
//! 4. Caustics (figure 7) into an irradiance target: `caustics: objects' depth` (step 1,
//!    `objects`), then per batch of screen-disjoint sub-volumes back faces (step 2: stencil := 1
//!    where a back face lies behind the object) and front faces (step 3: where stencil = 1 and
//!    the face lies in front, add E_⊥(P) max(0, −r·n) V, the volume model at the object point
//!    P; reset the stencil) in one pass, `caustics: back faces, front faces per batch`
//!    (`caustics`).
//! 5. `shafts: tetrahedra` (`shafts`): ∫ L dt per pixel by ±F on back/front faces.
//! 6. `surface from below` (`surface`: Snell's window, total internal reflection), `objects
//!    and floor` (`composite`: ρ/π (E_caustic + E_ambient) e^{−ct} + L_w (1 − e^{−ct})), then
//!    the shafts added.
//!
//! `--dump-caustics` (`dump`) draws the sample planes' irradiance by the pass of `planes`.
//! No program has compile-time sizes: [`Section::set_scene`] keeps them all and rebuilds only
//! the scene data whose inputs changed (`data`).
mod caustics;
mod composite;
mod data;
mod dump;
mod frame;
mod objects;
mod phase_table;
mod planes;
mod shafts;
mod surface;
mod view;

use crate::gl::{Context, GlError};
use crate::illumination::IlluminationVolumes;
use crate::kit::{Discard, GroupSink, RenderOptions, Rendered, Section, Timer};
use crate::scene::Scene;
use crate::surface::SurfaceMesh;
use crate::water_light::BandOptics;

pub use dump::{PlaneMaps, PLANE_TEXELS_PER_CELL};
pub use frame::Parts;

/// Samples along a pixel's side with which the GPU's caustics are box-filtered where they are
/// compared with the reference's pixel averages (`waterlight bench`, tests): the caustic
/// network's lines are far finer than the comparison's pixels, so fewer point samples alias
/// them.
pub const CAUSTIC_SUPERSAMPLING: usize = 32;

/// The surface mesh and illumination volumes of a scene, for the bands `bands` under `light`
/// (shared with the reference).
pub fn volumes(
    scene: &Scene,
    bands: &[BandOptics],
    light: &crate::scene::lighting::Lighting,
) -> Result<(SurfaceMesh, IlluminationVolumes), crate::Error> {
    let mesh = data::surface_mesh(scene)?;
    let vols = data::VolumeInputs::new(scene, bands, light.sun_dir).build(&mesh);
    Ok((mesh, vols))
}

/// What §4 (and its reference) can render: a camera under the water.
pub fn check_scene(scene: &Scene) -> Result<(), crate::Error> {
    if scene.camera.position.z >= 0.0 {
        return Err(crate::Error::Unsupported(format!(
            "scene `{}`: the under-water view needs camera.position z < 0 (got {})",
            scene.name, scene.camera.position.z
        )));
    }
    Ok(())
}

/// The programs of every pass.
struct Passes {
    objects: objects::ObjectPasses,
    caustics: caustics::Caustics,
    shafts: shafts::ShaftPasses,
    surface: surface::SurfaceFromBelow,
    composite: composite::Composite,
    /// `--dump-caustics`: cross-sections on a sample plane.
    planes: planes::PlanePass,
}

impl Passes {
    fn new(ctx: &Context) -> Result<Passes, GlError> {
        Ok(Passes {
            objects: objects::ObjectPasses::new(ctx)?,
            caustics: caustics::Caustics::new(ctx)?,
            shafts: shafts::ShaftPasses::new(ctx)?,
            surface: surface::SurfaceFromBelow::new(ctx)?,
            composite: composite::Composite::new(ctx)?,
            planes: planes::PlanePass::new(ctx)?,
        })
    }
}

/// The §4 pipeline: its programs and the data of the scene it renders.
pub struct Underwater {
    scene: Scene,
    passes: Passes,
    data: data::SceneData,
}

impl Underwater {
    /// Compiles the programs and builds the scene's data (`check_scene` first).
    pub fn new(ctx: &Context, scene: &Scene) -> Result<Underwater, crate::Error> {
        check_scene(scene)?;
        Ok(Underwater {
            passes: Passes::new(ctx)?,
            data: data::SceneData::new(ctx, scene)?,
            scene: scene.clone(),
        })
    }

    /// The scene this pipeline renders.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// Renders the image ([`Section::render`]).
    pub fn render(&self, ctx: &Context) -> Result<Rendered, crate::Error> {
        Section::render(self, ctx, &RenderOptions::default())
    }

    /// The illumination volumes the pipeline uses.
    pub fn volumes(&self) -> &IlluminationVolumes {
        &self.data.illumination.vols
    }
}

impl Section for Underwater {
    fn check_scene(scene: &Scene) -> Result<(), crate::Error> {
        check_scene(scene)
    }
    fn new(ctx: &Context, scene: &Scene) -> Result<Underwater, crate::Error> {
        Underwater::new(ctx, scene)
    }
    fn scene(&self) -> &Scene {
        &self.scene
    }
    /// Keeps the programs; rebuilds the data whose inputs changed (`data`'s docs). On an error
    /// the pipeline is left partly updated: build a new one.
    fn set_scene(&mut self, ctx: &Context, scene: &Scene) -> Result<(), crate::Error> {
        check_scene(scene)?;
        self.data.update(ctx, &self.scene, scene)?;
        self.scene = scene.clone();
        Ok(())
    }
    fn draw(
        &self,
        ctx: &Context,
        _opts: &RenderOptions,
        timer: &mut Timer,
        sink: &mut dyn GroupSink,
    ) -> Result<(), crate::Error> {
        self.draw_parts(ctx, Parts::ALL, timer, sink, &mut Discard)
    }
}
