//! The GL passes of §5 (the order is in the module docs of [`super`]).
use glam::Vec3;

use super::frame::{Frame, FrameStats, Volumes};
use super::slices::{ABOVE, UNDER};
use super::{Group, Programs, SurfaceCaustics};
use crate::gl::*;
use crate::illumination::SlabVertices;
use crate::render::{assemble, camera_uniforms, PassTime, Rendered, Timer, CAMERA_UNIFORMS};
use crate::scene::models::TriangleMesh;
use crate::scene::BottomPattern;
use crate::underwater::model::ShadowFrame;

const fn state(blend: Option<Blend>, depth: Option<CompareFunc>, write: bool, colour: bool) -> RenderState {
    RenderState {
        blend,
        depth: DepthState { test: depth, write },
        stencil: None,
        color_mask: [colour; 4],
        cull: None,
    }
}

const DEPTH_DRAW: RenderState = state(None, Some(CompareFunc::Less), true, true);
const ADD: RenderState = state(Some(Blend::ADD), None, false, true);

type Draw<'a> = (&'a Program, &'a Geometry, &'a [(&'a str, Uniform<'a>)]);

fn run(
    ctx: &Context,
    (name, thesis): (&str, &str),
    target: &FloatTarget,
    clear: Clear,
    st: RenderState,
    draws: &[Draw],
) -> Result<(), GlError> {
    let mut p = Pass::begin(
        ctx,
        PassDesc {
            name,
            thesis,
            target,
            clear,
            state: st,
        },
    )?;
    for (prog, geo, u) in draws {
        p.draw(prog, geo, u, 1)?;
    }
    p.end()
}

const SLICE_UNIFORMS: [(&str, UniformKind); 9] = [
    ("frame_u", UniformKind::Vec3),
    ("frame_v", UniformKind::Vec3),
    ("frame_n", UniformKind::Vec3),
    ("rect_min", UniformKind::Vec2),
    ("rect_size", UniformKind::Vec2),
    ("offset_range", UniformKind::Vec2),
    ("tiles", UniformKind::Int),
    ("tile", UniformKind::Int),
    ("clip_slab", UniformKind::Int),
];

fn shadow_uniforms(prefix: &str) -> Vec<(&'static str, UniformKind)> {
    let names: [&'static str; 4] = match prefix {
        "water" => [
            "water_shadow",
            "water_shadow_matrix",
            "water_shadow_dir",
            "water_shadow_bias",
        ],
        "sun" => ["sun_shadow", "sun_shadow_matrix", "", "sun_shadow_bias"],
        _ => [
            "refl_shadow",
            "refl_shadow_matrix",
            "refl_shadow_dir",
            "refl_shadow_bias",
        ],
    };
    let kinds = [
        UniformKind::Sampler2d,
        UniformKind::Mat4,
        UniformKind::Vec3,
        UniformKind::Float,
    ];
    names.into_iter().zip(kinds).filter(|(n, _)| !n.is_empty()).collect()
}

fn shadow_values<'a>(prefix: &str, f: &ShadowFrame, map: &'a FloatTarget) -> Vec<(&'static str, Uniform<'a>)> {
    shadow_uniforms(prefix)
        .into_iter()
        .map(|(n, k)| {
            let v = match k {
                UniformKind::Sampler2d => Uniform::Texture(map.color()),
                UniformKind::Mat4 => Uniform::Mat4(f.matrix.to_cols_array()),
                UniformKind::Vec3 => Uniform::Vec3(f.dir.to_array()),
                _ => Uniform::Float(f.bias),
            };
            (n, v)
        })
        .collect()
}

pub(super) fn programs(ctx: &Context) -> Result<Programs, GlError> {
    use UniformKind::*;
    let light = crate::glsl!("surface_caustics/light.glsl");
    let tile = crate::glsl!("surface_caustics/tile.glsl");
    let cam = crate::glsl!("common/camera.glsl");
    let view = || crate::glsl!("surface_caustics/view.vert");
    let slice = || crate::glsl!("surface_caustics/slice.vert");
    let with = |own: &[(&'static str, UniformKind)], extra: &[&[(&'static str, UniformKind)]]| {
        let mut v = own.to_vec();
        for e in extra {
            v.extend_from_slice(e);
        }
        v
    };
    let water = shadow_uniforms("water");
    let sun = shadow_uniforms("sun");
    let refl = shadow_uniforms("refl");
    // water_shade.glsl's uniforms and surface_light.glsl's.
    let mut shade_u = vec![
        ("n_path", Float),
        ("attenuation", Vec4),
        ("water_colour", Vec4),
        ("under_img", Sampler2d),
        ("under_aux", Sampler2d),
        ("floor_img", Sampler2d),
        ("floor_rect_min", Vec2),
        ("floor_rect_size", Vec2),
        ("floor_depth", Float),
        ("floor_albedo", Vec4),
        ("floor_pattern", Int),
        ("ambient0", Vec4),
        ("k_d", Vec4),
        ("above_img", Sampler2d),
        ("above_aux", Sampler2d),
    ];
    for names in [UNDER, ABOVE] {
        shade_u.extend(names.into_iter().zip([Vec3, Vec3, Vec3, Vec2, Vec2, Vec2, Int, Int]));
    }
    shade_u.extend(crate::render::SURFACE_LIGHT_UNIFORMS);
    let surface_u = with(
        &[
            ("view_projection", Mat4),
            ("eye", Vec3),
            ("forward", Vec3),
            ("ortho", Int),
        ],
        &[&shade_u],
    );
    let beyond_u = with(&CAMERA_UNIFORMS, &[&shade_u]);
    Ok(Programs {
        depth: Program::new(
            ctx,
            view(),
            crate::glsl!("surface_caustics/depth.frag").with_libraries(&[]),
            &[("view_projection", Mat4), ("light_dir", Vec3), ("clip", Int)],
        )?,
        cross_section: Program::new(
            ctx,
            slice(),
            crate::glsl!("surface_caustics/cross_section.frag").with_libraries(&[tile]),
            &with(&[("tile_px", Int)], &[&SLICE_UNIFORMS]),
        )?,
        object_under: Program::new(
            ctx,
            slice(),
            crate::glsl!("surface_caustics/object_under.frag").with_libraries(&[light, tile]),
            &with(
                &[
                    ("tile_px", Int),
                    ("slab", Vec2),
                    ("mid_depth", Float),
                    ("flat_dir", Vec3),
                    ("caustic_e", Sampler2d),
                    ("caustic_dir", Sampler2d),
                    ("attenuation", Vec4),
                    ("ambient0", Vec4),
                    ("k_d", Vec4),
                ],
                &[&SLICE_UNIFORMS, &water],
            ),
        )?,
        floor: Program::new(
            ctx,
            crate::glsl!("common/fullscreen.vert"),
            crate::glsl!("surface_caustics/floor.frag").with_libraries(&[light]),
            &with(
                &[
                    ("rect_min", Vec2),
                    ("rect_size", Vec2),
                    ("floor_depth", Float),
                    ("floor_albedo", Vec4),
                    ("floor_pattern", Int),
                    ("caustic_e", Sampler2d),
                    ("ambient0", Vec4),
                    ("k_d", Vec4),
                ],
                &[&water],
            ),
        )?,
        object_above: Program::new(
            ctx,
            slice(),
            crate::glsl!("surface_caustics/object_above.frag").with_libraries(&[light, tile]),
            &with(
                &[
                    ("tile_px", Int),
                    ("slab", Vec2),
                    ("sun_dir", Vec3),
                    ("e_sun", Vec4),
                    ("e_air", Vec4),
                ],
                &[&SLICE_UNIFORMS, &sun],
            ),
        )?,
        gbuffer: Program::new(
            ctx,
            view(),
            crate::glsl!("surface_caustics/gbuffer.frag").with_libraries(&[cam]),
            &with(&[("view_projection", Mat4)], &[&CAMERA_UNIFORMS]),
        )?,
        stencil: Program::new(
            ctx,
            crate::glsl!("underwater/caustic.vert"),
            crate::glsl!("surface_caustics/depth.frag").with_libraries(&[]),
            &[("view_projection", Mat4), ("light_dir", Vec3), ("clip", Int)],
        )?,
        reflective: Program::new(
            ctx,
            crate::glsl!("underwater/caustic.vert"),
            crate::glsl!("surface_caustics/reflective.frag").with_libraries(&[cam, light]),
            &with(
                &[("view_projection", Mat4), ("gbuffer", Sampler2d)],
                &[&CAMERA_UNIFORMS, &refl],
            ),
        )?,
        object_view: Program::new(
            ctx,
            view(),
            crate::glsl!("surface_caustics/object_view.frag").with_libraries(&[light]),
            &with(
                &[
                    ("view_projection", Mat4),
                    ("eye", Vec3),
                    ("sun_dir", Vec3),
                    ("e_sun", Vec4),
                    ("e_air", Vec4),
                    ("reflective", Sampler2d),
                ],
                &[&sun],
            ),
        )?,
        surface: Program::new(
            ctx,
            crate::glsl!("surface_caustics/surface.vert"),
            crate::glsl!("surface_caustics/surface.frag").with_libraries(&[
                crate::glsl!("common/surface_light.glsl"),
                crate::glsl!("surface_caustics/stacks.glsl"),
                crate::glsl!("surface_caustics/water_shade.glsl"),
            ]),
            &surface_u,
        )?,
        beyond: Program::new(
            ctx,
            crate::glsl!("common/fullscreen_far.vert"),
            crate::glsl!("surface_caustics/beyond.frag").with_libraries(&[
                cam,
                crate::glsl!("common/surface_light.glsl"),
                crate::glsl!("surface_caustics/stacks.glsl"),
                crate::glsl!("surface_caustics/water_shade.glsl"),
            ]),
            &beyond_u,
        )?,
    })
}

fn mesh_geometry(ctx: &Context, name: &str, m: &TriangleMesh, albedo: &[f32]) -> Result<Geometry, GlError> {
    let pos: Vec<f32> = m.positions.iter().flat_map(|p| p.to_array()).collect();
    let nrm: Vec<f32> = m.normals.iter().flat_map(|p| p.to_array()).collect();
    Geometry::new(
        ctx,
        name,
        Primitive::Triangles,
        &[(0, 3, &pos), (1, 3, &nrm), (2, 1, albedo)],
        Some(&m.indices),
    )
}

/// The vertices of band group `g`: position, direction, E (E_h or E_⊥) as a vec4.
fn group_geometry(
    ctx: &Context,
    name: &str,
    v: &SlabVertices,
    e: &[f32],
    g: usize,
    indices: Option<&[u32]>,
) -> Result<Option<Geometry>, GlError> {
    if v.count == 0 {
        return Ok(None);
    }
    let w = v.band_groups * 4;
    let eg: Vec<f32> = (0..v.count)
        .flat_map(|i| e[i * w + g * 4..i * w + g * 4 + 4].to_vec())
        .collect();
    Geometry::new(
        ctx,
        name,
        Primitive::Triangles,
        &[(0, 3, &v.positions), (1, 3, &v.directions), (2, 4, &eg)],
        indices,
    )
    .map(Some)
}

impl SurfaceCaustics {
    /// Renders the current scene: the image, and the frame's counts.
    pub fn render_detail(&self, ctx: &Context) -> Result<(Rendered, FrameStats), crate::Error> {
        let sc = &self.scene;
        let t = &self.targets;
        let p = &sc.surface_caustics;
        let (w, h) = (sc.image.width, sc.image.height);
        let aspect = w as f32 / h as f32;
        let cf = sc.camera.frame(aspect);
        let vpa = sc.camera.view_projection(aspect).to_cols_array();
        let mut timer = Timer::default();
        let t0 = std::time::Instant::now();
        let fr = Frame::new(sc, &self.bands, self.n_path)?;
        let objects = match fr.objects.triangle_count() {
            0 => None,
            _ => Some(mesh_geometry(ctx, "objects", &fr.objects, &fr.albedo)?),
        };
        let surf = TriangleMesh {
            positions: fr.mesh.positions.clone(),
            normals: fr.mesh.normals.clone(),
            indices: fr.mesh.indices.clone(),
        };
        let surface = mesh_geometry(ctx, "water surface mesh", &surf, &vec![0.0; surf.positions.len()])?;
        timer.passes.push(PassTime {
            name: "surface mesh, objects (CPU) + upload".into(),
            ms: t0.elapsed().as_secs_f64() * 1e3,
        });
        let far = Clear {
            color: Some([1e30; 4]),
            depth: Some(1.0),
            stencil: Some(0),
        };
        let pr = &self.programs;
        let depth_pass = |name: (&str, &str), target: &FloatTarget, f: &ShadowFrame, clip: i32| {
            let u = [
                ("view_projection", Uniform::Mat4(f.matrix.to_cols_array())),
                ("light_dir", Uniform::Vec3(f.dir.to_array())),
                ("clip", Uniform::Int(clip)),
            ];
            let draws: Vec<Draw> = objects.iter().map(|o| (&pr.depth, o, &u[..])).collect();
            run(ctx, name, target, far, DEPTH_DRAW, &draws)
        };
        let sm = p.shadow_map;
        timer.time(ctx, "shadow maps", || {
            depth_pass(
                (
                    "sun shadow map",
                    "§5: objects' depth along the sun (shadows above the water, and on the surface)",
                ),
                &t.sun_shadow,
                &fr.sun_frame,
                0,
            )
        })?;
        let sun_map = timer.time(ctx, "shadow map read back", || t.sun_shadow.read_rgba(ctx))?;
        let t0 = std::time::Instant::now();
        let blocked = fr.blocked_vertices(&sun_map, sm);
        let vols = fr.volumes(sc, &self.bands, self.n_path, &blocked);
        let vp = sc.camera.view_projection(aspect);
        let corners: Vec<[Vec3; 6]> = vols
            .reflected
            .vertices
            .positions
            .chunks_exact(18)
            .map(|c| std::array::from_fn(|i| Vec3::new(c[3 * i], c[3 * i + 1], c[3 * i + 2])))
            .collect();
        let refl_batches = crate::underwater::caustics::batches_of(corners.into_iter().enumerate(), vp, w, h);
        timer.passes.push(PassTime {
            name: "illumination volumes, culling, batching (CPU)".into(),
            ms: t0.elapsed().as_secs_f64() * 1e3,
        });
        timer.time(ctx, "shadow maps", || {
            depth_pass(
                (
                    "water shadow map",
                    "§5.1 shadows: objects under z = 0, depth along the mean refracted sun",
                ),
                &t.water_shadow,
                &fr.water_frame,
                1,
            )?;
            depth_pass(
                (
                    "reflection shadow map",
                    "§5.2 shadows: objects above z = 0, depth along the mean reflected sun",
                ),
                &t.refl_shadow,
                &fr.refl_frame,
                2,
            )
        })?;
        let mut stats = FrameStats {
            surface_triangles: fr.mesh.triangle_count(),
            object_triangles: fr.objects.triangle_count(),
            blocked_vertices: vols.blocked,
            slab_cross_sections: vols.slabs.iter().map(|s| s.count / 3).sum(),
            floor_cross_sections: vols.floor.as_ref().map_or(0, |f| f.count / 3),
            reflected_sub_volumes: vols.reflected.vertices.count / 6,
            reflected_batches: refl_batches.len(),
            under_slabs: fr.under.count,
            above_slabs: fr.above.count,
        };
        log::info!("§5 frame: {stats:?}");
        let mut reads = Vec::new();
        for (gi, g) in self.groups.iter().enumerate() {
            self.refraction_slices(ctx, &mut timer, &fr, &vols, objects.as_ref(), g, gi)?;
            self.reflective_caustics(ctx, &mut timer, &fr, &vols, &refl_batches, objects.as_ref(), gi)?;
            self.reflection_slices(ctx, &mut timer, &fr, objects.as_ref(), g)?;
            // The view.
            let mut ou = vec![
                ("view_projection", Uniform::Mat4(vpa)),
                ("eye", Uniform::Vec3(cf.position.to_array())),
                ("sun_dir", Uniform::Vec3(self.light.sun_dir.to_array())),
                ("e_sun", Uniform::Vec4(g.e_sun)),
                ("e_air", Uniform::Vec4(g.e_air)),
                ("reflective", Uniform::Texture(t.reflective.color())),
            ];
            ou.extend(shadow_values("sun", &fr.sun_frame, &t.sun_shadow));
            let (floor_min, floor_size) = Frame::floor_rect(sc);
            let mut su = vec![
                ("n_path", Uniform::Float(self.n_path)),
                ("attenuation", Uniform::Vec4(g.c)),
                ("water_colour", Uniform::Vec4(g.water_colour)),
                ("under_img", Uniform::Texture(t.under.color_at(0))),
                ("under_aux", Uniform::Texture(t.under.color_at(1))),
                ("floor_img", Uniform::Texture(t.floor.color_at(0))),
                ("floor_rect_min", Uniform::Vec2(floor_min.to_array())),
                ("floor_rect_size", Uniform::Vec2(floor_size.to_array())),
                ("floor_depth", Uniform::Float(fr.floor_depth.unwrap_or(0.0))),
                ("floor_albedo", Uniform::Vec4(g.floor_albedo)),
                ("floor_pattern", Uniform::Int(self.floor_pattern())),
                ("ambient0", Uniform::Vec4(g.ambient0)),
                ("k_d", Uniform::Vec4(g.k_d)),
                ("above_img", Uniform::Texture(t.above.color_at(0))),
                ("above_aux", Uniform::Texture(t.above.color_at(1))),
            ];
            su.extend(fr.under.lookup_uniforms(&UNDER));
            su.extend(fr.above.lookup_uniforms(&ABOVE));
            let light = crate::render::SurfaceLight {
                n: g.n,
                sun_radiance: g.sun_radiance,
                sun_irradiance: g.e_sun,
                sky: &g.sky,
            };
            su.extend(light.uniforms(&self.light, sc.surface.slope_variance));
            let mut bu = su.clone();
            bu.extend(camera_uniforms(&cf, w, h));
            su.extend([
                ("view_projection", Uniform::Mat4(vpa)),
                ("eye", Uniform::Vec3(cf.position.to_array())),
                ("forward", Uniform::Vec3(cf.forward.to_array())),
                ("ortho", Uniform::Int(cf.orthographic as i32)),
            ]);
            timer.time(ctx, "view", || {
                let mut pass = Pass::begin(
                    ctx,
                    PassDesc {
                        name: "view: objects, water surface, then the sky and the sea beyond the mesh",
                        thesis: "§5.1 refraction mapping / §5.2 reflection mapping of the sliced object images; objects above the water with their reflective caustics; last, at the far plane where nothing was drawn, the sky and the flat sea z = 0 beyond the mesh with the same mapping",
                        target: &t.radiance,
                        clear: Clear::ALL,
                        state: DEPTH_DRAW,
                    },
                )?;
                for o in objects.iter() {
                    pass.draw(&pr.object_view, o, &ou, 1)?;
                }
                pass.draw(&pr.surface, &surface, &su, 1)?;
                pass.set_state(state(None, Some(CompareFunc::LessEqual), false, true));
                pass.draw(&pr.beyond, &self.quad, &bu, 1)?;
                pass.end()
            })?;
            reads.push(timer.time(ctx, "read back", || t.radiance.read_rgba(ctx))?);
        }
        let (image, spectral) = assemble(w, h, &sc.bands, &reads);
        stats.under_slabs = fr.under.count;
        Ok((
            Rendered {
                image,
                spectral,
                timings: timer.passes,
            },
            stats,
        ))
    }

    #[allow(clippy::too_many_arguments)]
    fn refraction_slices(
        &self,
        ctx: &Context,
        timer: &mut Timer,
        fr: &Frame,
        vols: &Volumes,
        objects: Option<&Geometry>,
        g: &Group,
        gi: usize,
    ) -> Result<(), crate::Error> {
        let t = &self.targets;
        let pr = &self.programs;
        let p = &self.scene.surface_caustics;
        let st = &fr.under;
        timer.time(ctx, "refraction slices", || {
            // Every slab's cross-sections in one upload, each slab a vertex range.
            let mut ranges = Vec::with_capacity(st.count);
            let mut all = SlabVertices::empty(vols.slabs.first().map_or(1, |v| v.band_groups));
            for v in &vols.slabs[..st.count] {
                ranges.push((all.count, v.count));
                all.append(v);
            }
            let geo = group_geometry(ctx, "cross-sections S′ of every slab", &all, &all.e_h, gi, None)?;
            // One pass: slab k's cross-sections into tile k of the caustic atlas.
            let mut pass = Pass::begin(
                ctx,
                PassDesc {
                    name: "slabs: cross-sections S′",
                    thesis: "§5.1: triangles where the illumination volumes meet each slab's sample plane, intensity E_h (flux conservation, attenuation), additive, slab k into tile k",
                    target: &t.caustic,
                    clear: Clear::ALL,
                    state: ADD,
                },
            )?;
            if let Some(geo) = &geo {
                for (k, &(first, count)) in ranges.iter().enumerate() {
                    let mut cu: Vec<(&str, Uniform)> = st.slice_uniforms(k, p.planes).to_vec();
                    cu.push(("tile_px", Uniform::Int(st.size as i32)));
                    pass.draw_range(&pr.cross_section, geo, &cu, first, count)?;
                }
            }
            pass.end()?;
            // One pass: slab k's objects, lit by tile k's caustic, into tile k of the images.
            let mut pass = Pass::begin(
                ctx,
                PassDesc {
                    name: "slabs: sliced object images",
                    thesis: "§5.1: the object surface between two sample planes projected onto the plane, lit by the caustic stored there, slab k into tile k",
                    target: &t.under,
                    clear: Clear::ALL,
                    state: DEPTH_DRAW,
                },
            )?;
            for k in 0..st.count {
                let (lo, hi) = st.slab(k);
                let mut ou: Vec<(&str, Uniform)> = st.slab_uniforms(k, p.planes).to_vec();
                ou.extend([
                    ("tile_px", Uniform::Int(st.size as i32)),
                    ("slab", Uniform::Vec2([lo, hi])),
                    ("mid_depth", Uniform::Float(st.mid(k))),
                    ("flat_dir", Uniform::Vec3(fr.flat_dir.to_array())),
                    ("caustic_e", Uniform::Texture(t.caustic.color_at(0))),
                    ("caustic_dir", Uniform::Texture(t.caustic.color_at(1))),
                    ("attenuation", Uniform::Vec4(g.c)),
                    ("ambient0", Uniform::Vec4(g.ambient0)),
                    ("k_d", Uniform::Vec4(g.k_d)),
                ]);
                ou.extend(shadow_values("water", &fr.water_frame, &t.water_shadow));
                if let Some(o) = objects {
                    pass.draw(&pr.object_under, o, &ou, 1)?;
                }
            }
            pass.end()?;
            Ok(())
        })?;
        let geo = timer.time(ctx, "floor cross-sections upload", || match &vols.floor {
            Some(f) => group_geometry(ctx, "floor cross-sections S′", f, &f.e_h, gi, None),
            None => Ok(None),
        })?;
        timer.time(ctx, "floor image", || {
            let (rect_min, rect_size) = Frame::floor_rect(&self.scene);
            let frame = super::slices::Stack {
                u: Vec3::X,
                v: Vec3::Y,
                n: Vec3::NEG_Z,
                rect_min,
                rect_size,
                off0: 0.0,
                step: fr.floor_depth.unwrap_or(1.0),
                count: 1,
                size: p.floor_size,
            };
            let mut cu: Vec<(&str, Uniform)> = frame.slice_uniforms(0, 1).to_vec();
            cu.push(("tile_px", Uniform::Int(p.floor_size as i32)));
            let draws: Vec<Draw> = geo.iter().map(|o| (&pr.cross_section, o, &cu[..])).collect();
            run(
                ctx,
                (
                    "floor: cross-sections S′",
                    "§5.1: the illumination volumes cut at the floor's depth, additive",
                ),
                &t.floor_caustic,
                Clear::ALL,
                ADD,
                &draws,
            )?;
            let pattern = self.floor_pattern();
            let mut fu = vec![
                ("rect_min", Uniform::Vec2(rect_min.to_array())),
                ("rect_size", Uniform::Vec2(rect_size.to_array())),
                ("floor_depth", Uniform::Float(fr.floor_depth.unwrap_or(0.0))),
                ("floor_albedo", Uniform::Vec4(g.floor_albedo)),
                ("floor_pattern", Uniform::Int(pattern)),
                ("caustic_e", Uniform::Texture(t.floor_caustic.color_at(0))),
                ("ambient0", Uniform::Vec4(g.ambient0)),
                ("k_d", Uniform::Vec4(g.k_d)),
            ];
            fu.extend(shadow_values("water", &fr.water_frame, &t.water_shadow));
            run(
                ctx,
                (
                    "floor image",
                    "§5.1: the floor plane's radiance, lit by its caustics, as the last image under the slices",
                ),
                &t.floor,
                Clear::ALL,
                state(None, None, false, true),
                &[(&pr.floor, &self.quad, &fu[..])],
            )
        })?;
        Ok(())
    }

    #[allow(clippy::too_many_arguments)]
    fn reflective_caustics(
        &self,
        ctx: &Context,
        timer: &mut Timer,
        fr: &Frame,
        vols: &Volumes,
        batches: &[crate::underwater::caustics::Batch],
        objects: Option<&Geometry>,
        gi: usize,
    ) -> Result<(), crate::Error> {
        let t = &self.targets;
        let pr = &self.programs;
        let sc = &self.scene;
        let (w, h) = (sc.image.width, sc.image.height);
        let aspect = w as f32 / h as f32;
        let cf = sc.camera.frame(aspect);
        let vpa = sc.camera.view_projection(aspect).to_cols_array();
        let cam = camera_uniforms(&cf, w, h);
        timer.time(ctx, "reflective caustics", || {
            let mut gu: Vec<(&str, Uniform)> = vec![("view_projection", Uniform::Mat4(vpa))];
            gu.extend(cam);
            let draws: Vec<Draw> = objects.into_iter().map(|o| (&pr.gbuffer, o, &gu[..])).collect();
            run(
                ctx,
                ("G-buffer", "§5.2: object normals and eye distances for the reflective caustics"),
                &t.gbuffer,
                Clear::ALL,
                DEPTH_DRAW,
                &draws,
            )?;
            let du = [
                ("view_projection", Uniform::Mat4(vpa)),
                ("light_dir", Uniform::Vec3(Vec3::Z.to_array())),
                ("clip", Uniform::Int(0)),
            ];
            let draws: Vec<Draw> = objects.into_iter().map(|o| (&pr.depth, o, &du[..])).collect();
            run(
                ctx,
                (
                    "reflective caustics: objects' depth",
                    "§5.2 with §4.2 fig. 7 step 1: the objects' depth in the Z-buffer",
                ),
                &t.reflective,
                Clear::ALL,
                state(None, Some(CompareFunc::Less), true, false),
                &draws,
            )?;
            let sub = &vols.reflected;
            let mut ru: Vec<(&str, Uniform)> = vec![
                ("view_projection", Uniform::Mat4(vpa)),
                ("gbuffer", Uniform::Texture(t.gbuffer.color())),
            ];
            ru.extend(cam);
            ru.extend(shadow_values("refl", &fr.refl_frame, &t.refl_shadow));
            let su = [
                ("view_projection", Uniform::Mat4(vpa)),
                ("light_dir", Uniform::Vec3(Vec3::Z.to_array())),
                ("clip", Uniform::Int(0)),
            ];
            let Some(batched) = crate::underwater::caustics::batched_geometry(
                ctx,
                "reflected sub-volume faces",
                &sub.vertices,
                &sub.faces,
                batches,
                |i| 6 * i,
                gi,
            )?
            else {
                return Ok(());
            };
            crate::underwater::caustics::stencil_passes(
                ctx,
                (
                    "reflective caustics: back faces, front faces per batch",
                    "§5.2 with §4.2 fig. 7 steps 2 and 3 per batch of screen-disjoint reflected sub-volumes: back faces set stencil 1 behind the object; front faces where stencil = 1 and in front add E_perp max(0, -r.n) V and reset it",
                ),
                &t.reflective,
                &batched,
                (&pr.stencil, &su),
                (&pr.reflective, &ru),
            )?;
            Ok(())
        })?;
        Ok(())
    }

    /// 1 when the floor carries sand ripple marks.
    fn floor_pattern(&self) -> i32 {
        self.scene
            .bottom
            .material()
            .is_some_and(|(_, p)| p == BottomPattern::Ripples) as i32
    }

    fn reflection_slices(
        &self,
        ctx: &Context,
        timer: &mut Timer,
        fr: &Frame,
        objects: Option<&Geometry>,
        g: &Group,
    ) -> Result<(), crate::Error> {
        let t = &self.targets;
        let pr = &self.programs;
        let p = &self.scene.surface_caustics;
        let st = &fr.above;
        timer.time(ctx, "reflection slices", || {
            run(
                ctx,
                ("reflection images: clear", "§5.2: empty sliced object images"),
                &t.above,
                Clear::ALL,
                DEPTH_DRAW,
                &[],
            )?;
            for j in 0..st.count {
                let (lo, hi) = st.slab(j);
                let mut ou: Vec<(&str, Uniform)> = st.slab_uniforms(j, p.reflection_planes).to_vec();
                ou.extend([
                    ("tile_px", Uniform::Int(st.size as i32)),
                    ("slab", Uniform::Vec2([lo, hi])),
                    ("sun_dir", Uniform::Vec3(self.light.sun_dir.to_array())),
                    ("e_sun", Uniform::Vec4(g.e_sun)),
                    ("e_air", Uniform::Vec4(g.e_air)),
                ]);
                ou.extend(shadow_values("sun", &fr.sun_frame, &t.sun_shadow));
                let draws: Vec<Draw> = objects.into_iter().map(|o| (&pr.object_above, o, &ou[..])).collect();
                run(
                    ctx,
                    (
                        "reflection slab: sliced object image",
                        "§5.2: the objects above the water between two vertical planes, seen along the camera's horizontal direction, for the reflection mapping",
                    ),
                    &t.above,
                    Clear::NONE,
                    DEPTH_DRAW,
                    &draws,
                )?;
            }
            Ok(())
        })?;
        Ok(())
    }
}
