//! The interface every section's pipeline offers: checked against a scene without GL, built
//! once, given a new scene (a later time, a moved sun or camera) without recompiling its
//! programs, and drawn either into its own targets and read back, or into a target the
//! caller owns.
use crate::gl::{Context, FloatTarget, GlError};
use crate::scene::Scene;

use super::{Rendered, Timer};

/// What a render can ask of a pipeline beyond the scene.
#[derive(Clone, Debug, Default)]
pub struct RenderOptions {
    /// §3: which scattering orders the image contains.
    pub scattering: super::Scattering,
    /// §3: write every map as EXR into this folder.
    pub dump_maps: Option<std::path::PathBuf>,
}

impl RenderOptions {
    /// The options of a plain render under `method`: its default scattering orders
    /// ([`super::Scattering::for_method`]), no dumps.
    pub fn for_method(method: crate::scene::Method) -> RenderOptions {
        RenderOptions {
            scattering: super::Scattering::default_for(method),
            dump_maps: None,
        }
    }
}

/// Where a section's frame goes, one band group at a time: the section draws a group (four
/// wavelengths, [`super::band_groups`]) into its own RGBA32F target, then hands the target to
/// the sink before it draws the next group into the same target.
pub trait GroupSink {
    /// Takes band group `group`'s radiance (GL's convention, row 0 at the bottom).
    fn take(&mut self, ctx: &Context, timer: &mut Timer, group: usize, target: &FloatTarget) -> Result<(), GlError>;
}

/// The library's own sink: reads each group back to memory ([`super::assemble`] makes the
/// image from them).
#[derive(Default)]
pub struct ReadBack {
    /// Per group, the RGBA values, row 0 at the bottom.
    pub groups: Vec<Vec<f32>>,
}

impl GroupSink for ReadBack {
    fn take(&mut self, ctx: &Context, timer: &mut Timer, group: usize, target: &FloatTarget) -> Result<(), GlError> {
        debug_assert_eq!(group, self.groups.len());
        self.groups
            .push(timer.time(ctx, "read back", || target.read_rgba(ctx))?);
        Ok(())
    }
}

/// A sink that drops what it is given (a by-product nobody asked for).
pub struct Discard;

impl GroupSink for Discard {
    fn take(&mut self, _: &Context, _: &mut Timer, _: usize, _: &FloatTarget) -> Result<(), GlError> {
        Ok(())
    }
}

/// A section's pipeline (§3 sea colour, §4 under water, §5 caustics from above, the
/// foundation's surface view).
pub trait Section: Sized {
    /// Whether the section can render `scene` (camera side, bottom, grid, sizes), without GL.
    fn check_scene(scene: &Scene) -> Result<(), crate::Error>;
    /// Compiles the programs and builds the targets and the scene's data.
    fn new(ctx: &Context, scene: &Scene) -> Result<Self, crate::Error>;
    /// The scene being rendered.
    fn scene(&self) -> &Scene;
    /// Takes a new scene (another time, sun, camera or water), rebuilding only what depends on
    /// what changed: the programs are kept unless their compile-time sizes changed.
    fn set_scene(&mut self, ctx: &Context, scene: &Scene) -> Result<(), crate::Error>;
    /// Draws the frame, handing each band group's radiance to `sink`.
    fn draw(
        &self,
        ctx: &Context,
        opts: &RenderOptions,
        timer: &mut Timer,
        sink: &mut dyn GroupSink,
    ) -> Result<(), crate::Error>;
    /// Draws the frame, reads it back and assembles the image (spectral and linear sRGB).
    fn render(&self, ctx: &Context, opts: &RenderOptions) -> Result<Rendered, crate::Error> {
        let mut timer = Timer::new(ctx);
        let mut reads = ReadBack::default();
        self.draw(ctx, opts, &mut timer, &mut reads)?;
        let sc = self.scene();
        let (image, spectral) = super::assemble(sc.image.width, sc.image.height, &sc.bands, &reads.groups);
        Ok(Rendered {
            image,
            spectral,
            timings: timer.passes,
        })
    }
}
