//! The passes of the under-water view (see the module docs of [`super`] for the order).
use super::{caustics, shafts, Group, Underwater};
use crate::gl::*;
use crate::kit::{assemble, GroupSink, ReadBack, Rendered, Timer};
use crate::scene::BottomPattern;
use crate::water_light::cull;

/// The uniforms of `glsl/common/camera.glsl`.
pub(super) const CAMERA_UNIFORMS: [(&str, UniformKind); 7] = [
    ("viewport", UniformKind::Vec2),
    ("cam_pos", UniformKind::Vec3),
    ("cam_forward", UniformKind::Vec3),
    ("cam_right", UniformKind::Vec3),
    ("cam_up", UniformKind::Vec3),
    ("cam_half", UniformKind::Vec2),
    ("cam_ortho", UniformKind::Int),
];

/// Which light the image contains (all for `render`; tests isolate one).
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
    pub const ALL: Parts = Parts {
        ambient: true,
        caustics: true,
        shafts: true,
    };
}

/// A draw whose uniforms it owns.
type OwnedDraw<'a> = (&'a RawProgram, &'a Geometry, Vec<(&'a str, Uniform<'a>)>);

const DEPTH_DRAW: RenderState = RenderState::plain(None, Some(CompareFunc::Less), true, true);

impl Underwater {
    /// Renders the parts `parts`; also returns the caustic irradiance on the visible objects
    /// and floor (E on the surface, spectral per pixel, row 0 at the top).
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
        let sc = &self.scene;
        let t = &self.targets;
        let (w, h) = (sc.image.width, sc.image.height);
        let aspect = w as f32 / h as f32;
        let f = sc.camera.frame(aspect);
        let vp = sc.camera.view_projection(aspect);
        let vpa = vp.to_cols_array();
        let cam: [(&str, Uniform); 7] = [
            ("viewport", Uniform::Vec2([w as f32, h as f32])),
            ("cam_pos", Uniform::Vec3(f.position.to_array())),
            ("cam_forward", Uniform::Vec3(f.forward.to_array())),
            ("cam_right", Uniform::Vec3(f.right.to_array())),
            ("cam_up", Uniform::Vec3(f.up.to_array())),
            ("cam_half", Uniform::Vec2(f.half)),
            ("cam_ortho", Uniform::Int(f.orthographic as i32)),
        ];
        let with_cam = |own: &[(&'static str, Uniform<'static>)]| -> Vec<(&'static str, Uniform<'static>)> {
            own.iter().copied().chain(cam.iter().copied()).collect()
        };
        let sf = &self.shadow_frame;
        let pattern = sc.bottom.material().is_some_and(|(_, p)| p == BottomPattern::Ripples) as i32;
        let scene_u = |m: i32, matrix: [f32; 16], g: &Group| {
            with_cam(&[
                ("view_projection", Uniform::Mat4(matrix)),
                ("mode", Uniform::Int(m)),
                ("floor_albedo", Uniform::Vec4(g.floor_albedo)),
                ("floor_pattern", Uniform::Int(pattern)),
                ("light_dir", Uniform::Vec3(sf.dir.to_array())),
            ])
        };
        let scene_draws = |u: &[(&'static str, Uniform<'static>)], floor: bool| {
            let mut d: Vec<OwnedDraw> = Vec::new();
            if let Some(o) = &self.objects {
                d.push((&self.programs.scene, o, u.to_vec()));
            }
            if let (true, Some(fl)) = (floor, &self.floor) {
                d.push((&self.programs.scene, fl, u.to_vec()));
            }
            d
        };
        let g0 = &self.groups[0];
        let far = Clear {
            color: Some([1e30; 4]),
            depth: Some(1.0),
            stencil: Some(0),
        };
        let d = scene_draws(&scene_u(2, sf.matrix.to_cols_array(), g0), false);
        let dr: Vec<_> = d.iter().map(|(p, g, u)| (*p, *g, u.as_slice())).collect();
        timer.time(ctx, "shadow map", || {
            let name = (
                "shadow map",
                "§4.2 shadows: objects' depth along the mean refracted sun ray (orthographic)",
            );
            run(ctx, name, &t.shadow, far, DEPTH_DRAW, &dr)
        })?;
        let shadow = timer.time(ctx, "shadow map read back", || t.shadow.read_red(ctx))?;
        let d = scene_draws(&scene_u(0, vpa, g0), true);
        let dr: Vec<_> = d.iter().map(|(p, g, u)| (*p, *g, u.as_slice())).collect();
        timer.time(ctx, "G-buffer", || {
            let name = (
                "G-buffer: normals, distance",
                "§4.2: object normals and eye distances for the caustic and shaft passes",
            );
            run(ctx, name, &t.gbuffer, Clear::ALL, DEPTH_DRAW, &dr)
        })?;
        // Conservative culling against the scene depth (super::cull).
        let gbuffer = timer.time(ctx, "G-buffer read back", || t.gbuffer.read_rgba(ctx))?;
        let t0 = std::time::Instant::now();
        let culled = if parts.caustics || parts.shafts {
            let depth = cull::DepthTiles::from_gbuffer(&gbuffer, w, h, &f);
            // A flat floor a perspective camera is above (cull's module docs, "Under the floor").
            let (lo, hi) = crate::scene::geometry::floor_extent(sc);
            let eye = sc.camera.position;
            let over = !f.orthographic && eye.truncate().cmpgt(lo).all() && eye.truncate().cmplt(hi).all();
            let under_floor = match sc.bottom {
                crate::scene::Bottom::Constant { depth, .. } if over && eye.z > -depth => Some(cull::Floor {
                    z: -depth,
                    min: lo,
                    max: hi,
                }),
                _ => None,
            };
            cull::cull(&self.vols, vp, &f, (w, h), &depth, parts.caustics, under_floor)
        } else {
            cull::Culled {
                batches: Vec::new(),
                shafts: Vec::new(),
            }
        };
        drop(gbuffer);
        timer.cpu("culling, caustic batching (CPU)", t0);
        let batches = culled.batches;
        let sm = sc.underwater.shadow_map;
        let visible = |x: glam::Vec3| {
            let uv = sf.uv(x);
            if !(0.0..1.0).contains(&uv.x) || !(0.0..1.0).contains(&uv.y) {
                return 1.0;
            }
            let (i, j) = ((uv.x * sm as f32) as usize, (uv.y * sm as f32) as usize);
            if sf.shadowed(x, shadow[j * sm + i]) {
                0.0
            } else {
                1.0
            }
        };
        for (gi, g) in self.groups.iter().enumerate() {
            let d = scene_draws(&scene_u(1, vpa, g), true);
            let dr: Vec<_> = d.iter().map(|(p, g, u)| (*p, *g, u.as_slice())).collect();
            timer.time(ctx, "G-buffer albedo", || {
                run(
                    ctx,
                    ("G-buffer: albedo", "§4: albedo per band of objects and floor"),
                    &t.albedo,
                    Clear::ALL,
                    DEPTH_DRAW,
                    &dr,
                )
            })?;
            // Caustics, figure 7.
            let d = scene_draws(&scene_u(0, vpa, g), true);
            let dr: Vec<_> = d.iter().map(|(p, g, u)| (*p, *g, u.as_slice())).collect();
            let depth_only = RenderState::plain(None, Some(CompareFunc::Less), true, false);
            timer.time(ctx, "caustics", || {
                let name = (
                    "caustics: objects' depth",
                    "§4.2 fig. 7 step 1: the objects' depth in the Z-buffer",
                );
                run(ctx, name, &t.irradiance, Clear::ALL, depth_only, &dr)
            })?;
            let planes = self.vols.planes().len();
            let levels = self.vols.level_count();
            let batched = timer.time(ctx, "caustic upload", || {
                caustics::batched_arrays(
                    &self.verts,
                    &self.faces,
                    &batches,
                    |slab| (slab / planes * levels + slab % planes) * 3,
                    gi,
                    Some(&|slab| caustics::slab_terms(&self.vols, slab / planes, slab % planes, gi)),
                    &caustics::ScreenFacing {
                        view_projection: vp,
                        size: (w, h),
                    },
                )
                .map(|a| a.upload(ctx, "sub-volume faces"))
                .transpose()
            })?;
            let cu = caustics::CausticUniforms {
                camera: crate::kit::Camera::new(&f, w, h),
                view_projection: glam::Mat4::from_cols_array(&vpa),
                gbuffer: t.gbuffer.color(),
                shadow_map: t.shadow.color(),
                shadow_matrix: sf.matrix,
                light_dir: sf.dir,
                shadow_bias: sf.bias,
                attenuation: g.c,
            };
            timer.time(ctx, "caustics", || match &batched {
                Some(b) => self.programs.stencil_caustics.run(
                    ctx,
                    (
                        "caustics: back faces, front faces per batch",
                        "§4.2 fig. 7 steps 2 and 3 per batch of screen-disjoint sub-volumes: back faces set stencil 1 where they lie behind the object; front faces where stencil = 1 and in front add E_perp max(0, -r.n) V and reset it",
                    ),
                    &t.irradiance,
                    b,
                    &cu,
                ),
                None => Ok(()),
            })?;
            irradiance.take(ctx, timer, gi, &t.irradiance)?;
            // Shafts, §4.1.
            let zero = Clear {
                color: Some([0.0; 4]),
                ..Clear::NONE
            };
            let t0 = std::time::Instant::now();
            let tets = if parts.shafts {
                // Vertex (volume · levels + level) · 3 + corner bounds the slabs level − 1 and level.
                let levels = self.vols.level_count();
                let keep = &culled.shafts;
                let needed = |v: usize| {
                    let (t, k) = (v / 3 / levels, v / 3 % levels);
                    (k < planes && keep[t * planes + k]) || (k > 0 && keep[t * planes + k - 1])
                };
                let rad = shafts::vertex_radiance(
                    &self.verts,
                    &self.bands,
                    gi,
                    &f,
                    sc.underwater.phase_at,
                    visible,
                    needed,
                );
                shafts::tetra_geometry(ctx, &self.vols, &self.verts, &rad, &culled.shafts, vp, &f)?
            } else {
                shafts::TetraGeometry {
                    single: Vec::new(),
                    pairs: Vec::new(),
                }
            };
            timer.cpu("shaft vertex radiance (CPU) + upload", t0);
            let mut su: Vec<(&str, Uniform)> = with_cam(&[("view_projection", Uniform::Mat4(vpa))]);
            su.push(("gbuffer", Uniform::Texture(t.gbuffer.color())));
            su.push(("phase_table", Uniform::Texture(&g.phase)));
            let vertex_phase = sc.underwater.phase_at == crate::scene::PhaseAt::Vertex;
            su.push(("phase_at", Uniform::Int(vertex_phase as i32)));
            timer.time(ctx, "shafts", || {
                let name = ("shafts: tetrahedra", "§4.1: tetrahedra of the sub-volumes, vertex radiance interpolated; back faces +F(t), front faces -F(t) give the integral over each chord (additive)");
                let single = tets.single.iter().map(|g| (&self.programs.shafts, g, su.as_slice()));
                let pairs = tets.pairs.iter().map(|g| (&self.programs.shafts_pair, g, su.as_slice()));
                let draws: Vec<Draw> = single.chain(pairs).collect();
                run(ctx, name, &t.shafts, zero, RenderState::plain(Some(Blend::ADD), None, false, true), &draws)
            })?;
            // Composition.
            let a = parts.ambient as i32 as f32;
            let wc = g.water_colour.map(|x| x * a);
            let mut surf_u: Vec<(&str, Uniform)> = with_cam(&[
                ("view_projection", Uniform::Mat4(vpa)),
                ("n_path", Uniform::Float(self.n_path)),
                ("attenuation", Uniform::Vec4(g.c)),
                ("water_colour", Uniform::Vec4(wc)),
                ("n_water", Uniform::Vec4(g.n)),
                ("sun_dir", Uniform::Vec3(self.light.sun_dir.to_array())),
                ("sun_radiance", Uniform::Vec4(g.sun_radiance.map(|x| x * a))),
                ("sun_cos_radius", Uniform::Float(self.light.sun_cos_radius())),
            ]);
            surf_u.push(("sky", Uniform::Texture(&g.sky)));
            let mut comp_u: Vec<(&str, Uniform)> = with_cam(&[
                ("attenuation", Uniform::Vec4(g.c)),
                ("water_colour", Uniform::Vec4(wc)),
                ("ambient0", Uniform::Vec4(g.ambient0.map(|x| x * a))),
                ("k_d", Uniform::Vec4(g.k_d)),
            ]);
            comp_u.push(("gbuffer", Uniform::Texture(t.gbuffer.color())));
            comp_u.push(("albedo_map", Uniform::Texture(t.albedo.color())));
            comp_u.push(("irradiance_map", Uniform::Texture(t.irradiance.color())));
            timer.time(ctx, "compositing", || {
                let bg = Clear {
                    color: Some(wc),
                    depth: Some(1.0),
                    stencil: Some(0),
                };
                let name = (
                    "surface from below",
                    "§4: Snell's window (sky x T x n^2) and total internal reflection, attenuated toward the eye",
                );
                let surface_on = if parts.ambient {
                    vec![(&self.programs.surface, &self.surface, surf_u.as_slice())]
                } else {
                    vec![]
                };
                run(ctx, name, &t.radiance, bg, DEPTH_DRAW, &surface_on)?;
                let name = (
                    "objects and floor",
                    "§4: rho/pi (E_caustic + E_ambient) exp(-c t) + water colour (1 - exp(-c t))",
                );
                run(
                    ctx,
                    name,
                    &t.radiance,
                    Clear::NONE,
                    RenderState::OVERWRITE,
                    &[(&self.programs.composite, &self.quad, &comp_u)],
                )?;
                self.accum.add(
                    ctx,
                    &t.radiance,
                    t.shafts.color(),
                    [1.0; 4],
                    "§4.1: the light shafts added to the image",
                )
            })?;
            sink.take(ctx, timer, gi, &t.radiance)?;
        }
        Ok(())
    }
}
