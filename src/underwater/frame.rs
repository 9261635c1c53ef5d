//! A frame of the under-water view: the passes in the order of [`super`]'s module docs, the
//! read-backs between them and the CPU work they feed (culling and batching, the shafts'
//! vertex radiance and tetrahedra).
use glam::Vec3;

use super::caustics::{CausticInputs, Caustics};
use super::composite::CompositeUniforms;
use super::data::Group;
use super::objects::Scenery;
use super::shafts::{self, ShaftsUniforms, TetraGeometry};
use super::surface::SurfaceUniforms;
use super::view::View;
use super::Underwater;
use crate::gl::Context;
use crate::kit::{assemble, GroupSink, ReadBack, Rendered, Timer};
use crate::scene::{Bottom, BottomPattern, PhaseAt, Scene};
use crate::water_light::cull::{self, Culled, DepthTiles, Floor};
use crate::water_light::ShadowFrame;

/// Which parts of the light an image contains.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Parts {
    /// Ambient light, the surface from below, the water colour.
    pub ambient: bool,
    /// Direct sunlight on objects and floor (caustics, §4.2).
    pub caustics: bool,
    /// Light shafts (§4.1).
    pub shafts: bool,
}

impl Parts {
    /// Every part: the full image.
    pub const ALL: Parts = Parts {
        ambient: true,
        caustics: true,
        shafts: true,
    };
}

/// What the band groups of a frame share.
struct Frame {
    view: View,
    parts: Parts,
    /// The shadow map, read back (light-space depth per texel, metres).
    shadow: Vec<f32>,
    culled: Culled,
}

/// The shadow map's test of a point, on the CPU (for the shafts' vertices).
struct ShadowLookup<'a> {
    frame: &'a ShadowFrame,
    map: &'a [f32],
    /// Texels a side.
    size: usize,
}

impl ShadowLookup<'_> {
    /// 0 where `x` lies behind the nearest occluder of its texel, else 1 (also off the map).
    fn visible(&self, x: Vec3) -> f32 {
        let uv = self.frame.uv(x);
        if !(0.0..1.0).contains(&uv.x) || !(0.0..1.0).contains(&uv.y) {
            return 1.0;
        }
        let sm = self.size;
        let (i, j) = ((uv.x * sm as f32) as usize, (uv.y * sm as f32) as usize);
        if self.frame.shadowed(x, self.map[j * sm + i]) {
            0.0
        } else {
            1.0
        }
    }
}

/// A flat floor a perspective camera is above (`water_light::cull`'s docs, "Under the floor").
fn floor_under(scene: &Scene, view: &View) -> Option<Floor> {
    let (lo, hi) = crate::scene::geometry::floor_extent(scene);
    let eye = scene.camera.position;
    let over = !view.frame.orthographic && eye.truncate().cmpgt(lo).all() && eye.truncate().cmplt(hi).all();
    match scene.bottom {
        Bottom::Constant { depth, .. } if over && eye.z > -depth => Some(Floor {
            z: -depth,
            min: lo,
            max: hi,
        }),
        _ => None,
    }
}

impl Underwater {
    /// Renders the parts `parts`; also returns the caustic irradiance on the visible objects
    /// and floor (E on the surface, W m⁻² nm⁻¹, spectral per pixel, row 0 at the top).
    pub fn render_parts(&self, ctx: &Context, parts: Parts) -> Result<(Rendered, Vec<f32>), crate::Error> {
        let mut timer = Timer::new(ctx);
        let (mut reads, mut irr_reads) = (ReadBack::default(), ReadBack::default());
        self.draw_parts(ctx, parts, &mut timer, &mut reads, &mut irr_reads)?;
        let sc = &self.scene;
        let (w, h) = (sc.image.width, sc.image.height);
        let (image, spectral) = assemble(w, h, &sc.bands, &reads.groups);
        let (_, irradiance) = assemble(w, h, &sc.bands, &irr_reads.groups);
        Ok((
            Rendered {
                image,
                spectral,
                timings: timer.passes,
            },
            irradiance,
        ))
    }

    /// Draws the parts `parts`, handing each band group's radiance to `sink` and the caustic
    /// irradiance on the visible objects and floor to `irradiance`.
    pub fn draw_parts(
        &self,
        ctx: &Context,
        parts: Parts,
        timer: &mut Timer,
        sink: &mut dyn GroupSink,
        irradiance: &mut dyn GroupSink,
    ) -> Result<(), crate::Error> {
        let view = View::of(&self.scene);
        let shadow = self.shadow_map(ctx, &view, timer)?;
        let culled = self.gbuffer_and_cull(ctx, &view, parts, timer)?;
        let frame = Frame {
            view,
            parts,
            shadow,
            culled,
        };
        for (gi, g) in self.data.groups.iter().enumerate() {
            self.caustics(ctx, &frame, gi, g, timer)?;
            irradiance.take(ctx, timer, gi, &self.data.targets.irradiance)?;
            self.shafts(ctx, &frame, gi, g, timer)?;
            self.composite(ctx, &frame, g, timer)?;
            sink.take(ctx, timer, gi, &self.data.targets.radiance)?;
        }
        Ok(())
    }

    /// What the objects' passes draw in band group `g`.
    fn scenery<'a>(&'a self, g: &Group) -> Scenery<'a> {
        let o = &self.data.objects;
        Scenery {
            objects: o.objects.as_ref(),
            floor: o.floor.as_ref(),
            floor_albedo: g.floor_albedo,
            ripples: self
                .scene
                .bottom
                .material()
                .is_some_and(|(_, p)| p == BottomPattern::Ripples),
            shadow: &self.data.shadow_frame,
        }
    }

    /// The shadow map, drawn and read back.
    fn shadow_map(&self, ctx: &Context, view: &View, timer: &mut Timer) -> Result<Vec<f32>, crate::Error> {
        let t = &self.data.targets;
        let s = self.scenery(&self.data.groups[0]);
        timer.time(ctx, "shadow map", || {
            self.passes.objects.shadow_map(ctx, &t.shadow, view, &s)
        })?;
        Ok(timer.time(ctx, "shadow map read back", || t.shadow.read_red(ctx))?)
    }

    /// The G-buffer of normals and distances, drawn and read back, and the sub-volumes culled
    /// against it (`water_light::cull`) and batched for the caustics.
    fn gbuffer_and_cull(
        &self,
        ctx: &Context,
        view: &View,
        parts: Parts,
        timer: &mut Timer,
    ) -> Result<Culled, crate::Error> {
        let t = &self.data.targets;
        let s = self.scenery(&self.data.groups[0]);
        timer.time(ctx, "G-buffer", || {
            self.passes.objects.normals_distance(ctx, &t.gbuffer, view, &s)
        })?;
        let gbuffer = timer.time(ctx, "G-buffer read back", || t.gbuffer.read_rgba(ctx))?;
        let t0 = std::time::Instant::now();
        let culled = if parts.caustics || parts.shafts {
            let (w, h) = view.size;
            let depth = DepthTiles::from_gbuffer(&gbuffer, w, h, &view.frame);
            let vols = &self.data.illumination.vols;
            let floor = floor_under(&self.scene, view);
            cull::cull(
                vols,
                view.view_projection,
                &view.frame,
                view.size,
                &depth,
                parts.caustics,
                floor,
            )
        } else {
            Culled {
                batches: Vec::new(),
                shafts: Vec::new(),
            }
        };
        drop(gbuffer);
        timer.cpu("culling, caustic batching (CPU)", t0);
        Ok(culled)
    }

    /// Band group `gi`'s albedo and caustic irradiance (figure 7).
    fn caustics(&self, ctx: &Context, f: &Frame, gi: usize, g: &Group, timer: &mut Timer) -> Result<(), crate::Error> {
        let (t, p, v) = (&self.data.targets, &self.passes, &f.view);
        let s = self.scenery(g);
        timer.time(ctx, "G-buffer albedo", || p.objects.albedo(ctx, &t.albedo, v, &s))?;
        timer.time(ctx, "caustics", || p.objects.objects_depth(ctx, &t.irradiance, v, &s))?;
        let ill = &self.data.illumination;
        let batched = timer.time(ctx, "caustic upload", || {
            Caustics::upload(ctx, ill, &f.culled.batches, gi, v)
        })?;
        let inputs = CausticInputs {
            gbuffer: t.gbuffer.color(),
            shadow_map: t.shadow.color(),
            shadow: &self.data.shadow_frame,
            attenuation: g.c,
            method: self.scene.method,
        };
        timer.time(ctx, "caustics", || match &batched {
            Some(b) => p.caustics.run(ctx, &t.irradiance, b, v, &inputs),
            None => Ok(()),
        })?;
        Ok(())
    }

    /// Band group `gi`'s light shafts: the tetrahedra (CPU) and their pass.
    fn shafts(&self, ctx: &Context, f: &Frame, gi: usize, g: &Group, timer: &mut Timer) -> Result<(), crate::Error> {
        let t0 = std::time::Instant::now();
        let tets = if f.parts.shafts {
            self.tetrahedra(ctx, f, gi)?
        } else {
            TetraGeometry {
                single: Vec::new(),
                pairs: Vec::new(),
            }
        };
        timer.cpu("shaft vertex radiance (CPU) + upload", t0);
        let t = &self.data.targets;
        let u = ShaftsUniforms {
            camera: f.view.camera(),
            view_projection: f.view.view_projection,
            gbuffer: t.gbuffer.color(),
            phase_table: &g.phase,
            phase_at: (self.scene.underwater.phase_at == PhaseAt::Vertex) as i32,
        };
        timer.time(ctx, "shafts", || self.passes.shafts.run(ctx, &t.shafts, &tets, &u))?;
        Ok(())
    }

    /// The drawn tetrahedra of band group `gi` with their vertices' Q (`shafts`' docs).
    fn tetrahedra(&self, ctx: &Context, f: &Frame, gi: usize) -> Result<TetraGeometry, crate::Error> {
        let ill = &self.data.illumination;
        let (planes, levels) = (ill.vols.planes().len(), ill.vols.level_count());
        let keep = &f.culled.shafts;
        // Vertex (volume · levels + level) · 3 + corner bounds the slabs level − 1 and level.
        let needed = |v: usize| {
            let (t, k) = (v / 3 / levels, v / 3 % levels);
            (k < planes && keep[t * planes + k]) || (k > 0 && keep[t * planes + k - 1])
        };
        let lookup = ShadowLookup {
            frame: &self.data.shadow_frame,
            map: &f.shadow,
            size: self.scene.underwater.shadow_map,
        };
        let rad = shafts::vertex_radiance(
            &ill.verts,
            &self.data.optics.bands,
            gi,
            &f.view.frame,
            self.scene.underwater.phase_at,
            |x| lookup.visible(x),
            needed,
        );
        let vp = f.view.view_projection;
        Ok(shafts::tetra_geometry(
            ctx,
            &ill.vols,
            &ill.verts,
            &rad,
            keep,
            vp,
            &f.view.frame,
        )?)
    }

    /// Band group `g`'s image: the surface from below, the objects and floor, the shafts.
    fn composite(&self, ctx: &Context, f: &Frame, g: &Group, timer: &mut Timer) -> Result<(), crate::Error> {
        let (t, optics) = (&self.data.targets, &self.data.optics);
        let a = f.parts.ambient as i32 as f32;
        let water_colour = g.water_colour.map(|x| x * a);
        let surface = SurfaceUniforms {
            camera: f.view.camera(),
            view_projection: f.view.view_projection,
            n_path: optics.n_path,
            attenuation: g.c,
            water_colour,
            n_water: g.n,
            sun_dir: optics.light.sun_dir.to_array(),
            sun_radiance: g.sun_radiance.map(|x| x * a),
            sun_cos_radius: optics.light.sun_cos_radius(),
            sky: &g.sky,
        };
        let objects = CompositeUniforms {
            camera: f.view.camera(),
            gbuffer: t.gbuffer.color(),
            albedo_map: t.albedo.color(),
            irradiance_map: t.irradiance.color(),
            attenuation: g.c,
            water_colour,
            ambient0: g.ambient0.map(|x| x * a),
            k_d: g.k_d,
        };
        let mesh = f.parts.ambient.then_some(&self.data.illumination.surface);
        timer.time(ctx, "compositing", || {
            self.passes.surface.run(ctx, &t.radiance, mesh, &surface)?;
            self.passes.composite.run(ctx, &t.radiance, &objects, t.shafts.color())
        })?;
        Ok(())
    }
}
