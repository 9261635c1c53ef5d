//! The §3 pipeline, [`SeaColour`]: built once for a scene, given new scenes without recompiling
//! its programs, and its frame — steps 1–5 for each band group.
use std::path::Path;
use std::time::Instant;

use super::attenuation::AttenuationMaps;
use super::data::{Group, SceneData};
use super::dump;
use super::higher::{HigherOrders, OrdersTally};
use super::image::{ImagePass, MapReading};
use super::integrate::Integration;
use super::peak::ForwardPeak;
use super::samples::SamplePoints;
use super::second::ScatteringMaps;
use super::single::SingleMaps;
use crate::gl::Context;
use crate::kit::Scattering;
use crate::kit::{GroupSink, RenderOptions, Rendered, Section, Timer};
use crate::scene::Scene;

/// What §3 (and its reference) can render, before any GL: a camera above the water, at most
/// 256 sample directions (a uniform array), a surface grid the maps' stride divides.
pub fn check_scene(scene: &Scene) -> Result<(), crate::Error> {
    if scene.camera.position.z <= 0.0 {
        return Err(crate::Error::Unsupported(format!(
            "scene `{}`: the sea-colour view (§3) is seen from above: camera.position z must be > 0",
            scene.name
        )));
    }
    let p = &scene.sea_colour;
    let nd = p.n_theta * p.n_phi;
    if nd > 256 {
        return Err(crate::Error::Unsupported(format!(
            "scene `{}`: sea_colour.n_theta × n_phi = {nd} must be ≤ 256 (the directions are a uniform array)",
            scene.name
        )));
    }
    let (cells, stride) = (scene.surface.cells, p.map_stride);
    if cells[0] % stride != 0 || cells[1] % stride != 0 {
        return Err(crate::Error::Unsupported(format!(
            "scene `{}`: surface.cells {cells:?} must be multiples of sea_colour.map_stride = {stride}",
            scene.name
        )));
    }
    Ok(())
}

/// The passes of a frame, each with its program(s) and target.
struct Passes {
    single: SingleMaps,
    second: ScatteringMaps,
    peak: ForwardPeak,
    attenuation: AttenuationMaps,
    integrate: Integration,
    higher: HigherOrders,
    image: ImagePass,
}

impl Passes {
    /// The passes for `scene`'s sizes, the map read as `reading` says, sharing with `old` every
    /// program and target of the same `#define`s and size.
    fn new(
        ctx: &Context,
        scene: &Scene,
        data: &SceneData,
        (reading, tally): (MapReading, Option<OrdersTally>),
        old: Option<&Passes>,
    ) -> Result<Passes, crate::Error> {
        let layout = &data.model.layout;
        let atlas = layout.atlas_size();
        let image = [scene.image.width, scene.image.height];
        Ok(Passes {
            single: SingleMaps::new(ctx, atlas, old.map(|o| &o.single))?,
            second: ScatteringMaps::new(
                ctx,
                (data.model.dirs.len(), data.model.dirs.published),
                atlas,
                old.map(|o| &o.second),
            )?,
            peak: ForwardPeak::new(ctx, old.map(|o| &o.peak))?,
            attenuation: AttenuationMaps::new(ctx, atlas, old.map(|o| &o.attenuation))?,
            integrate: Integration::new(ctx, layout.grid, old.map(|o| &o.integrate))?,
            higher: HigherOrders::new(ctx, scene, old.map(|o| &o.higher), tally)?,
            image: ImagePass::new(ctx, image, reading, old.map(|o| &o.image))?,
        })
    }
}

/// §3's GPU pipeline for one scene: the colour of the sea with single and second-order
/// scattering by scattering maps.
pub struct SeaColour {
    scene: Scene,
    data: SceneData,
    passes: Passes,
    /// CPU time the last [`SeaColour::new`] or [`Section::set_scene`] spent on the scene's
    /// data and tables, ms.
    pub(crate) precompute_ms: f64,
    /// How the image reads the integrated scattering map between its vertices, where
    /// [`SeaColour::set_map_reading`] chose it (else the method's, [`MapReading::of`]).
    map_reading: Option<MapReading>,
    /// The Monte Carlo the corrected method's orders ≥ 3 are fitted to, if given.
    tally: Option<OrdersTally>,
}

impl SeaColour {
    /// Compiles the programs and builds the targets and the scene's tables. Without a Monte
    /// Carlo for the orders beyond the second, the corrected method renders orders 1 and 2
    /// and refuses `--scattering all` ([`SeaColour::with_orders_tally`] gives it one).
    pub fn new(ctx: &Context, scene: &Scene) -> Result<SeaColour, crate::Error> {
        SeaColour::build(ctx, scene, None, None)
    }

    /// As [`SeaColour::new`], with `tally` the Monte Carlo of the orders ≥ 3 that the
    /// corrected method's table is fitted to (the CPU reference's,
    /// `reference::sea_colour::orders_beyond_the_second`, as `Pipeline::new` gives it).
    pub fn with_orders_tally(ctx: &Context, scene: &Scene, tally: OrdersTally) -> Result<SeaColour, crate::Error> {
        SeaColour::build(ctx, scene, None, Some(tally))
    }

    /// The pipeline for `scene`, sharing with `old` what was built from the same inputs.
    fn build(
        ctx: &Context,
        scene: &Scene,
        old: Option<&SeaColour>,
        tally: Option<OrdersTally>,
    ) -> Result<SeaColour, crate::Error> {
        let t0 = Instant::now();
        check_scene(scene)?;
        let data = SceneData::build(ctx, scene, old.map(|o| &o.data))?;
        let precompute_ms = t0.elapsed().as_secs_f64() * 1e3;
        let map_reading = old.and_then(|o| o.map_reading);
        let reading = map_reading.unwrap_or(MapReading::of(scene.method));
        let passes = Passes::new(ctx, scene, &data, (reading, tally), old.map(|o| &o.passes))?;
        // The corrected method's table of the orders beyond the second is precomputation too.
        let precompute_ms = precompute_ms + passes.higher.table_ms;
        Ok(SeaColour {
            scene: scene.clone(),
            data,
            passes,
            precompute_ms,
            map_reading,
            tally,
        })
    }

    /// How the image reads the integrated scattering map between the grid vertices that hold
    /// it: [`MapReading::Bilinear`] (the thesis method's) or [`MapReading::CatmullRom`] (the
    /// corrected method's: no seams on the map's grid lines), over the scene's method.
    /// Compiles the image program for it; kept across [`Section::set_scene`].
    pub fn set_map_reading(&mut self, ctx: &Context, reading: MapReading) -> Result<(), crate::Error> {
        let size = [self.scene.image.width, self.scene.image.height];
        self.passes.image = ImagePass::new(ctx, size, reading, Some(&self.passes.image))?;
        self.map_reading = Some(reading);
        Ok(())
    }

    /// The map reading in use: [`SeaColour::set_map_reading`]'s, else the scene's method's.
    pub fn map_reading(&self) -> MapReading {
        self.map_reading.unwrap_or(MapReading::of(self.scene.method))
    }

    /// The scene this pipeline renders.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The sample planes' spacing Δz in use, metres: `sea_colour.spacing`, or less in turbid
    /// water (at most 0.1 / c_min, c_min the clearest band's attenuation).
    pub fn spacing(&self) -> f32 {
        self.data.model.layout.spacing
    }

    /// Renders the image; `dump` writes every map of the first band group as EXR into a folder.
    pub fn render(&self, ctx: &Context, scattering: Scattering, dump: Option<&Path>) -> Result<Rendered, crate::Error> {
        let opts = RenderOptions {
            scattering,
            dump_maps: dump.map(Path::to_path_buf),
        };
        Section::render(self, ctx, &opts)
    }

    /// Steps 2–5 for band group `gi` into the image target (`--dump-maps`: the first group's
    /// maps are written).
    fn draw_group(
        &self,
        ctx: &Context,
        (gi, g): (usize, &Group),
        samples: &SamplePoints,
        opts: &RenderOptions,
        timer: &mut Timer,
    ) -> Result<(), crate::Error> {
        let (d, p) = (&self.data, &self.passes);
        let (scattering, dump) = (opts.scattering, opts.dump_maps.as_deref().filter(|_| gi == 0));
        let dumping = opts.dump_maps.is_some();
        let [need_single, need_double] = scattering.weights().map(|w| w > 0.0 || dumping);
        let (single, double) = (p.single.atlas(), p.second.atlas());
        if need_single {
            timer.time(ctx, "single-scattering maps", || p.single.run(ctx, d, g, samples))?;
        }
        if need_double {
            timer.time(ctx, "scattering maps (Eq. 1 accumulation)", || {
                p.second.run(ctx, d, g, samples)
            })?;
            if !d.model.dirs.published {
                timer.time(ctx, "forward peak of the second scattering", || {
                    p.peak.run(ctx, double, d, g, samples)
                })?;
            }
        }
        timer.time(ctx, "attenuation maps", || p.attenuation.run(ctx, d, g, samples))?;
        if let Some(dir) = dump {
            let atlases = [single, double, p.attenuation.atlas()];
            dump::before_attenuation(ctx, dir, atlases, &p.second, (d, g, samples))?;
        }
        timer.time(ctx, "× attenuation maps (blending)", || {
            for (need, atlas) in [(need_single, single), (need_double, double)] {
                if need {
                    p.attenuation.multiply(ctx, atlas)?;
                }
            }
            Ok(())
        })?;
        if let Some(dir) = dump {
            dump::after_attenuation(ctx, dir, [single, double])?;
        }
        timer.time(ctx, "integrate maps along the view ray", || {
            p.integrate.run(ctx, &d.model.layout, (single, double), scattering)
        })?;
        if scattering.higher() {
            let table = p.higher.table(self.scene.method)?;
            timer.time(ctx, "orders beyond the second (corrected method)", || {
                p.higher
                    .run(ctx, (table, gi), &d.model.layout, samples, p.integrate.target())
            })?;
        }
        timer.time(ctx, "image: surface, reflection, scattering, floor", || {
            p.image.run(ctx, &self.scene, d, g, p.integrate.map())
        })?;
        Ok(())
    }
}

impl Section for SeaColour {
    fn check_scene(scene: &Scene) -> Result<(), crate::Error> {
        check_scene(scene)
    }
    fn new(ctx: &Context, scene: &Scene) -> Result<SeaColour, crate::Error> {
        SeaColour::new(ctx, scene)
    }
    fn scene(&self) -> &Scene {
        SeaColour::scene(self)
    }
    /// Rebuilds the surface mesh and the CPU model, and of the tables, targets and programs
    /// only those whose inputs changed (the Eq. (1) program only with n_d, its `#define`).
    fn set_scene(&mut self, ctx: &Context, scene: &Scene) -> Result<(), crate::Error> {
        *self = SeaColour::build(ctx, scene, Some(self), self.tally)?;
        Ok(())
    }
    fn draw(
        &self,
        ctx: &Context,
        opts: &RenderOptions,
        timer: &mut Timer,
        sink: &mut dyn GroupSink,
    ) -> Result<(), crate::Error> {
        let samples = timer.time(ctx, "sample points (CPU, surface grid)", || {
            SamplePoints::new(ctx, &self.scene, &self.data)
        })?;
        for (gi, g) in self.data.groups.iter().enumerate() {
            self.draw_group(ctx, (gi, g), &samples, opts, timer)?;
            sink.take(ctx, timer, gi, self.passes.image.image())?;
        }
        Ok(())
    }
}
