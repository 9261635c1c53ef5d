//! The §5 pipeline: its pass units built once, and the frame's order of passes (the module
//! docs of [`super`]), the CPU work beside the GL where it reads nothing the GL writes.
use std::time::Instant;

use super::above_images::AboveImages;
use super::cross_sections::CrossSections;
use super::frame::{Frame, FrameStats, Volumes};
use super::light::{same_light, BandGroup, SceneLight};
use super::objects::SlicedObjects;
use super::reflective::{self, ReflectiveCaustics};
use super::shading::{Shading, WaterShadeUniforms};
use super::shadow_maps::ShadowMaps;
use super::slices::{floor_rect, Stack};
use super::under_images::UnderImages;
use super::view::{ObjectViewUniforms, SurfaceUniforms, View};
use crate::gl::{Context, Geometry};
use crate::kit::{assemble, mesh_arrays_geometry, Camera, GroupSink, ReadBack, Rendered, Timer};
use crate::scene::models::ModelCache;
use crate::scene::{Bottom, BottomPattern, Scene};
use crate::water_light::caustics::{batched_arrays, slab_terms, BatchedArrays, ScreenFacing};
use crate::water_light::cull::{caustic_batches, DepthTiles};

/// The §5 pipeline: programs and targets built once; [`SurfaceCaustics::set_scene`] swaps in
/// the next frame of an animation.
pub struct SurfaceCaustics {
    scene: Scene,
    light: SceneLight,
    /// The objects' models, loaded once; each frame places them.
    models: ModelCache,
    shadows: ShadowMaps,
    cross_sections: CrossSections,
    under: UnderImages,
    above: AboveImages,
    reflective: ReflectiveCaustics,
    view: View,
    shading: Shading,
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

/// 1 when the floor carries sand ripple marks.
fn floor_pattern(scene: &Scene) -> i32 {
    scene
        .bottom
        .material()
        .is_some_and(|(_, p)| p == BottomPattern::Ripples) as i32
}

impl SurfaceCaustics {
    /// Compiles the programs and builds the targets for `scene`, which it then renders.
    pub fn new(ctx: &Context, scene: &Scene) -> Result<SurfaceCaustics, crate::Error> {
        check_scene(scene)?;
        check_atlases(ctx, scene)?;
        let p = &scene.surface_caustics;
        let (w, h) = (scene.image.width, scene.image.height);
        let view = View::new(ctx, w, h)?;
        Ok(SurfaceCaustics {
            light: SceneLight::new(ctx, scene)?,
            models: {
                let mut m = ModelCache::default();
                m.load(&scene.objects)?;
                m
            },
            shadows: ShadowMaps::new(ctx, p.shadow_map)?,
            cross_sections: CrossSections::new(ctx, p)?,
            under: UnderImages::new(ctx, p)?,
            above: AboveImages::new(ctx, p)?,
            reflective: ReflectiveCaustics::new(ctx, w, h)?,
            shading: Shading::new(ctx, &view)?,
            view,
            scene: scene.clone(),
        })
    }

    /// The scene this pipeline renders.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The next frame: a scene with the same image size, bands and §5 parameters (the
    /// surface, the objects' placement, the camera, sun, sky, water and floor may change).
    /// The programs and targets are kept; the light is rebuilt only when the sun, sky, water
    /// or floor changed.
    pub fn set_scene(&mut self, ctx: &Context, scene: &Scene) -> Result<(), crate::Error> {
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
        if !same_light(scene, &self.scene) {
            self.light = SceneLight::new(ctx, scene)?;
        }
        self.models.load(&scene.objects)?;
        self.scene = scene.clone();
        Ok(())
    }

    /// Renders the current scene.
    pub fn render(&self, ctx: &Context) -> Result<Rendered, crate::Error> {
        Ok(self.render_detail(ctx)?.0)
    }

    /// Renders the current scene: the image, and the frame's counts.
    pub fn render_detail(&self, ctx: &Context) -> Result<(Rendered, FrameStats), crate::Error> {
        let mut timer = Timer::new(ctx);
        let mut reads = ReadBack::default();
        let stats = self.draw_detail(ctx, &mut timer, &mut reads)?;
        let sc = &self.scene;
        let (image, spectral) = assemble(sc.image.width, sc.image.height, &sc.bands, &reads.groups);
        Ok((
            Rendered {
                image,
                spectral,
                timings: timer.passes,
            },
            stats,
        ))
    }

    /// Draws the current scene, handing each band group's radiance to `sink`; returns the
    /// frame's counts.
    fn draw_detail(
        &self,
        ctx: &Context,
        timer: &mut Timer,
        sink: &mut dyn GroupSink,
    ) -> Result<FrameStats, crate::Error> {
        let sc = &self.scene;
        let (w, h) = (sc.image.width, sc.image.height);
        let t0 = Instant::now();
        let fr = Frame::new(sc, self.light.n_path, &self.models)?;
        let objects = SlicedObjects::new(ctx, &fr)?;
        let m = &fr.mesh;
        let zero = vec![0.0; m.positions.len()];
        let surface = mesh_arrays_geometry(ctx, "water surface mesh", &m.positions, &m.normals, &m.indices, &zero)?;
        timer.cpu("surface mesh, objects (CPU) + upload", t0);
        timer.time(ctx, "shadow maps", || self.shadows.sun(ctx, &objects, &fr.sun_frame))?;
        let sun_map = timer.time(ctx, "shadow map read back", || self.shadows.sun_map.read_red(ctx))?;
        let blocked = fr.blocked_vertices(&sun_map, sc.surface_caustics.shadow_map);
        // The reflective caustics' G-buffer of the objects above the water (the same for every
        // band group), read back for culling the reflected sub-volumes.
        let (cf, vp) = (fr.camera, fr.view_projection);
        let gbuffer = timer.time(ctx, "reflective caustics", || {
            self.reflective.gbuffer(ctx, &objects, Camera::new(&cf, w, h), vp)
        })?;
        // CPU: the volumes, and the reflected sub-volumes culled against the objects' depth
        // and batched, as §4's caustics (`water_light::cull`: only sub-volumes that can hold a
        // visible object point); the GL meanwhile renders what reads no volume.
        let (bands, n_path) = (&self.light.bands, self.light.n_path);
        let ((vols, batches), gl) = timer.beside(
            "illumination volumes, culling, batching (CPU)",
            || {
                let vols = fr.volumes(sc, bands, n_path, &blocked);
                let corners = reflective::corners(&vols.reflected.positions);
                let batches = match (&gbuffer, corners.is_empty()) {
                    (Some(g), false) => {
                        let depth = DepthTiles::from_gbuffer(g, w, h, &cf);
                        caustic_batches(corners.iter().copied().enumerate(), vp, &cf, (w, h), &depth)
                    }
                    _ => Vec::new(),
                };
                (vols, batches)
            },
            |timer| self.draw_beside_volumes(ctx, timer, (&fr, &objects), gbuffer.is_some()),
        );
        gl?;
        let stats = FrameStats::new(&fr, &vols, batches.len());
        let facing = ScreenFacing {
            view_projection: vp,
            size: (w, h),
        };
        for gi in 0..self.light.groups.len() {
            let (rv, keys) = (&vols.reflected_volumes, &vols.reflected_keys);
            let terms = |i: usize| slab_terms(rv, keys[i].0, keys[i].1, gi);
            let r = &vols.reflected;
            let arrays = || batched_arrays(r, &batches, |i| 6 * i, gi, &terms, &facing);
            self.draw_group(ctx, timer, (&fr, &objects, &surface), &vols, gi, arrays)?;
            sink.take(ctx, timer, gi, &self.shading.radiance)?;
        }
        log::debug!("§5 frame: {stats}");
        Ok(stats)
    }

    /// What the GL draws while the CPU builds the volumes (it reads none): the water shadow
    /// map, the reflection shadow map when there are `reflective` caustics (nothing reads it
    /// otherwise), and the first band group's reflection slices and reflective-caustics
    /// Z-buffer.
    fn draw_beside_volumes(
        &self,
        ctx: &Context,
        timer: &mut Timer,
        (fr, objects): (&Frame, &SlicedObjects),
        reflective: bool,
    ) -> Result<(), crate::Error> {
        timer.time(ctx, "shadow maps", || {
            self.shadows.water(ctx, objects, &fr.water_frame)?;
            if reflective {
                self.shadows.reflection(ctx, objects, &fr.refl_frame)?;
            }
            Ok(())
        })?;
        self.reflection_slices(ctx, timer, (fr, objects), &self.light.groups[0])?;
        self.reflective_depth(ctx, timer, (fr, objects))
    }

    /// Band group `gi`'s passes; `arrays` builds its reflected sub-volumes' vertex arrays (on
    /// the CPU beside the slabs' and the floor's passes, which do not read them).
    fn draw_group(
        &self,
        ctx: &Context,
        timer: &mut Timer,
        (fr, objects, surface): (&Frame, &SlicedObjects, &Geometry),
        vols: &Volumes,
        gi: usize,
        arrays: impl FnOnce() -> Option<BatchedArrays> + Send,
    ) -> Result<(), crate::Error> {
        let g = &self.light.groups[gi];
        if gi > 0 {
            self.reflection_slices(ctx, timer, (fr, objects), g)?;
            self.reflective_depth(ctx, timer, (fr, objects))?;
        }
        let (arrays, slices) = timer.beside("reflected sub-volume arrays (CPU)", arrays, |timer| {
            self.refraction_slices(ctx, timer, (fr, objects), vols, gi)
        });
        slices?;
        let (w, h) = (self.scene.image.width, self.scene.image.height);
        timer.time(ctx, "reflective caustics", || {
            self.reflective.caustics(
                ctx,
                arrays,
                (Camera::new(&fr.camera, w, h), fr.view_projection),
                (self.shadows.reflection_map.color(), &fr.refl_frame),
                self.scene.method,
            )
        })?;
        self.view(ctx, timer, (fr, objects, surface), g)
    }

    /// The reflection slabs' images of band group `g` (none when nothing is above the water:
    /// the view never reads them).
    fn reflection_slices(
        &self,
        ctx: &Context,
        timer: &mut Timer,
        (fr, objects): (&Frame, &SlicedObjects),
        g: &BandGroup,
    ) -> Result<(), crate::Error> {
        if fr.above.count == 0 {
            return Ok(());
        }
        let tiles = self.scene.surface_caustics.reflection_planes;
        let sun = self.shadows.sun_lookup(&fr.sun_frame);
        let sun_dir = self.light.lighting.sun_dir;
        timer.time(ctx, "reflection slices", || {
            self.above.run(ctx, (&fr.above, tiles), objects, sun_dir, g, sun)
        })?;
        Ok(())
    }

    /// Figure 7's step 1 of the reflective caustics.
    fn reflective_depth(
        &self,
        ctx: &Context,
        timer: &mut Timer,
        (fr, objects): (&Frame, &SlicedObjects),
    ) -> Result<(), crate::Error> {
        timer.time(ctx, "reflective caustics", || {
            self.reflective
                .depth(ctx, &self.shadows.depth, objects, fr.view_projection)
        })?;
        Ok(())
    }

    /// Band group `gi`'s refractive caustics: the sample planes' cross-sections and the
    /// sliced object images under the water, then the floor's cross-sections.
    fn refraction_slices(
        &self,
        ctx: &Context,
        timer: &mut Timer,
        (fr, objects): (&Frame, &SlicedObjects),
        vols: &Volumes,
        gi: usize,
    ) -> Result<(), crate::Error> {
        let p = &self.scene.surface_caustics;
        let g = &self.light.groups[gi];
        let water = self.shadows.water_lookup(&fr.water_frame);
        timer.time(ctx, "refraction slices", || {
            let planes = (&vols.slabs[..], &vols.read_texels[..]);
            self.cross_sections.planes(ctx, &fr.under, p.planes + 1, planes, gi)?;
            let caustics = &self.cross_sections.atlas;
            self.under
                .run(ctx, (&fr.under, p.planes), objects, caustics, fr.flat_dir, (g, water))
        })?;
        let geo = timer.time(ctx, "floor cross-sections upload", || {
            CrossSections::upload_floor(ctx, vols.floor.as_ref(), gi)
        })?;
        let frame = Stack::floor(&self.scene, fr.floor_depth);
        timer.time(ctx, "floor caustics", || {
            self.cross_sections.floor(ctx, geo.as_ref(), &frame)
        })?;
        Ok(())
    }

    /// Band group `g`'s view: the G-buffer pass, then its shading.
    fn view(
        &self,
        ctx: &Context,
        timer: &mut Timer,
        (fr, objects, surface): (&Frame, &SlicedObjects, &Geometry),
        g: &BandGroup,
    ) -> Result<(), crate::Error> {
        let (w, h) = (self.scene.image.width, self.scene.image.height);
        let cf = &fr.camera;
        let o = ObjectViewUniforms {
            view_projection: fr.view_projection,
            eye: cf.position,
            sun_dir: self.light.lighting.sun_dir,
            e_sun: g.e_sun,
            e_air: g.e_air,
            reflective: self.reflective.irradiance.color(),
            sun_shadow: self.shadows.sun_lookup(&fr.sun_frame),
        };
        let s = SurfaceUniforms {
            view_projection: fr.view_projection,
            eye: cf.position,
            forward: cf.forward,
            ortho: cf.orthographic as i32,
            n_path: self.light.n_path,
        };
        timer.time(ctx, "view", || self.view.run(ctx, (objects, &o), (surface, &s)))?;
        let atlas = &self.above.atlas;
        let above = (fr.above.count > 0).then(|| fr.above.above_lookup(atlas.color_at(0), atlas.color_at(1)));
        timer.time(ctx, "view: shading", || {
            let water = || self.water_shade(fr, g);
            self.shading
                .run(ctx, (cf, (w, h)), self.light.n_path, water, above, &self.view)
        })?;
        Ok(())
    }

    /// What the water shows at a point for band group `g` (`water_shade.glsl`).
    fn water_shade<'a>(&'a self, fr: &Frame, g: &'a BandGroup) -> WaterShadeUniforms<'a> {
        let (floor_rect_min, floor_rect_size) = floor_rect(&self.scene);
        let under = &self.under.atlas;
        WaterShadeUniforms {
            attenuation: g.c,
            water_colour: g.water_colour,
            under: fr.under.under_lookup(under.color_at(0), under.color_at(1)),
            floor_caustic: self.cross_sections.floor_caustic.color_at(0),
            floor_rect_min,
            floor_rect_size,
            floor_depth: fr.floor_depth.unwrap_or(0.0),
            floor_albedo: g.floor_albedo,
            floor_pattern: floor_pattern(&self.scene),
            ambient0: g.ambient0,
            k_d: g.k_d,
            water_shadow: self.shadows.water_lookup(&fr.water_frame),
            light: g.surface_light(&self.light.lighting, self.scene.surface.slope_variance),
        }
    }
}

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
    fn set_scene(&mut self, ctx: &Context, scene: &Scene) -> Result<(), crate::Error> {
        SurfaceCaustics::set_scene(self, ctx, scene)
    }
    fn draw(
        &self,
        ctx: &Context,
        _opts: &crate::kit::RenderOptions,
        timer: &mut Timer,
        sink: &mut dyn GroupSink,
    ) -> Result<(), crate::Error> {
        self.draw_detail(ctx, timer, sink).map(|_| ())
    }
}
