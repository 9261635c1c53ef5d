//! The dispatcher over the sections: the pipeline a scene asks for (its `pipeline = …`), built
//! once and rendered any number of times, or given a new scene of the same kind. It sits above
//! the sections; none of them imports it.
use crate::gl::Context;
pub use crate::kit::RenderOptions;
use crate::kit::{check_finite, Rendered, Section};

/// The pipeline a scene asks for, built once and rendered any number of times.
pub enum Pipeline {
    /// The foundation's view from above: Fresnel reflection and the refracted floor.
    Surface(Box<crate::above_water::AboveWater>),
    /// §3: the colour of the sea with single and second-order scattering.
    SeaColour(Box<crate::sea_colour::SeaColour>),
    /// §4: light shafts and caustics under water.
    Underwater(Box<crate::underwater::Underwater>),
    /// §5: caustics seen from above, with reflective caustics and reflections.
    SurfaceCaustics(Box<crate::surface_caustics::SurfaceCaustics>),
}

impl Pipeline {
    /// Checks `scene` ([`Pipeline::check`]) and builds its section's pipeline: compiles the
    /// programs, makes the targets and the scene's data (an animated §5 scene at the frame
    /// nearest its `surface.time`).
    /// This and every method below run as a guest in the context ([`Context::as_guest`]):
    /// they leave the GL state that [`crate::gl::guest`] describes.
    /// A size the GL limits allow and the driver cannot hold is refused first, before the
    /// section's CPU work ([`crate::gl::FloatTarget::probe`]).
    pub fn new(ctx: &Context, scene: &crate::scene::Scene) -> Result<Pipeline, crate::Error> {
        Self::check(scene)?;
        ctx.as_guest(|| {
            crate::gl::FloatTarget::probe(ctx, scene.image.width, scene.image.height)?;
            Self::build(ctx, scene)
        })
    }

    fn build(ctx: &Context, scene: &crate::scene::Scene) -> Result<Pipeline, crate::Error> {
        use crate::scene::PipelineKind;
        Ok(match scene.pipeline {
            PipelineKind::Surface => Pipeline::Surface(Box::new(crate::above_water::AboveWater::new(ctx, scene)?)),
            PipelineKind::SeaColour => Pipeline::SeaColour(Box::new(crate::sea_colour::SeaColour::with_orders_tally(
                ctx,
                scene,
                crate::reference::sea_colour::orders_beyond_the_second,
            )?)),
            PipelineKind::Underwater => Pipeline::Underwater(Box::new(crate::underwater::Underwater::new(ctx, scene)?)),
            PipelineKind::SurfaceCaustics => {
                let mut scene = scene.clone();
                crate::surface_caustics::animate::at_time(&mut scene)?;
                Pipeline::SurfaceCaustics(Box::new(crate::surface_caustics::SurfaceCaustics::new(ctx, &scene)?))
            }
        })
    }

    /// Whether the scene's pipeline can render it (camera side, bottom, grid, sizes) within the
    /// machine's memory (an estimate of what the pipeline allocates, against what the machine
    /// has free), checked
    /// before any GL or CPU work: the GPU pipelines and the references both start with it.
    pub fn check(scene: &crate::scene::Scene) -> Result<(), crate::Error> {
        use crate::scene::PipelineKind;
        match scene.pipeline {
            PipelineKind::Surface => crate::above_water::check_scene(scene),
            PipelineKind::SeaColour => crate::sea_colour::check_scene(scene),
            PipelineKind::Underwater => crate::underwater::check_scene(scene),
            PipelineKind::SurfaceCaustics => crate::surface_caustics::check_scene(scene),
        }?;
        crate::memory::Estimate::of(scene).check(scene, crate::memory::available())
    }

    /// Renders one image; an image with any NaN or infinite pixel is an error, never returned.
    pub fn render(&self, ctx: &Context, opts: &RenderOptions) -> Result<Rendered, crate::Error> {
        let (r, scene) = ctx.as_guest(|| -> Result<_, crate::Error> {
            Ok(match self {
                Pipeline::Surface(p) => (p.render(ctx)?, &p.scene().name),
                Pipeline::SeaColour(p) => (
                    p.render(ctx, opts.scattering, opts.dump_maps.as_deref())?,
                    &p.scene().name,
                ),
                Pipeline::Underwater(p) => (p.render(ctx)?, &p.scene().name),
                Pipeline::SurfaceCaustics(p) => (p.render(ctx)?, &p.scene().name),
            })
        })?;
        check_finite("the GPU image", scene, &r.image)?;
        Ok(r)
    }

    /// Takes a new scene of the same kind (another time, sun, camera or water), keeping the
    /// compiled programs where the section can ([`Section::set_scene`]).
    pub fn set_scene(&mut self, ctx: &Context, scene: &crate::scene::Scene) -> Result<(), crate::Error> {
        Self::check(scene)?;
        ctx.as_guest(|| match self {
            Pipeline::Surface(p) => Section::set_scene(p.as_mut(), ctx, scene),
            Pipeline::SeaColour(p) => Section::set_scene(p.as_mut(), ctx, scene),
            Pipeline::Underwater(p) => Section::set_scene(p.as_mut(), ctx, scene),
            Pipeline::SurfaceCaustics(p) => {
                let mut scene = scene.clone();
                crate::surface_caustics::animate::at_time(&mut scene)?;
                Section::set_scene(p.as_mut(), ctx, &scene)
            }
        })
    }

    /// Draws one frame, handing each band group's radiance (four wavelengths per RGBA32F
    /// target, [`crate::kit::band_groups`]) to `sink`: [`crate::kit::ReadBack`] for memory,
    /// a sink of the caller's for its own texture or framebuffer.
    pub fn draw(
        &self,
        ctx: &Context,
        opts: &RenderOptions,
        timer: &mut crate::kit::Timer,
        sink: &mut dyn crate::kit::GroupSink,
    ) -> Result<(), crate::Error> {
        ctx.as_guest(|| match self {
            Pipeline::Surface(p) => Section::draw(p.as_ref(), ctx, opts, timer, sink),
            Pipeline::SeaColour(p) => Section::draw(p.as_ref(), ctx, opts, timer, sink),
            Pipeline::Underwater(p) => Section::draw(p.as_ref(), ctx, opts, timer, sink),
            Pipeline::SurfaceCaustics(p) => Section::draw(p.as_ref(), ctx, opts, timer, sink),
        })
    }

    /// CPU time spent on precomputed tables at creation, ms (0 when there are none).
    pub fn precompute_ms(&self) -> f64 {
        match self {
            Pipeline::Surface(_) | Pipeline::Underwater(_) | Pipeline::SurfaceCaustics(_) => 0.0,
            Pipeline::SeaColour(p) => p.precompute_ms,
        }
    }
}
