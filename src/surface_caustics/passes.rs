//! The GL passes of §5 (the order is in the module docs of [`super`]): the frame, shadow
//! maps and reflective caustics; the slabs' passes are in [`super::slabs`], the view's in
//! [`super::view`].
use glam::Vec3;

use super::frame::{Frame, FrameStats};
use super::slabs::SlicedObjects;
use super::SurfaceCaustics;
use crate::gl::*;
use crate::kit::mesh_arrays_geometry;
use crate::kit::{assemble, camera_uniforms, GroupSink, ReadBack, Rendered, Timer};
use crate::water_light::ShadowFrame;

pub(super) const DEPTH_DRAW: RenderState = RenderState::plain(None, Some(CompareFunc::Less), true, true);
pub(super) const ADD: RenderState = RenderState::plain(Some(Blend::ADD), None, false, true);

impl SurfaceCaustics {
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
    pub fn draw_detail(
        &self,
        ctx: &Context,
        timer: &mut Timer,
        sink: &mut dyn GroupSink,
    ) -> Result<FrameStats, crate::Error> {
        let sc = &self.scene;
        let t = &self.targets;
        let p = &sc.surface_caustics;
        let (w, h) = (sc.image.width, sc.image.height);
        let t0 = std::time::Instant::now();
        let fr = Frame::new(sc, self.n_path, &self.models)?;
        let sliced = SlicedObjects::new(ctx, &fr)?;
        let m = &fr.mesh;
        let zero = vec![0.0; m.positions.len()];
        let surface = mesh_arrays_geometry(ctx, "water surface mesh", &m.positions, &m.normals, &m.indices, &zero)?;
        timer.cpu("surface mesh, objects (CPU) + upload", t0);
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
            let (program, u) = match clip {
                0 => (&pr.depth, &u[..2]),
                _ => (&pr.depth_clipped, &u[..]),
            };
            // The parts under (clip 1) or above (clip 2) the water: only the triangles reaching
            // there (the shader clips at z = 0 all the same).
            let range = match clip {
                1 => sliced.below_water,
                2 => sliced.above_water,
                _ => sliced.all,
            };
            let g = sliced.geometry.as_ref();
            run_range(ctx, name, target, far, DEPTH_DRAW, (program, g, u), range)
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
        let sun_map = timer.time(ctx, "shadow map read back", || t.sun_shadow.read_red(ctx))?;
        let blocked = fr.blocked_vertices(&sun_map, sm);
        // The reflective caustics' G-buffer of the objects above the water (the same for every
        // band group), read back for culling the reflected sub-volumes.
        let (cf, vp) = (fr.camera, fr.view_projection);
        let gbuffer = timer.time(ctx, "reflective caustics", || {
            self.reflective_gbuffer(ctx, &fr, &sliced)
        })?;
        // CPU: the volumes, and the reflected sub-volumes culled and batched; the GL meanwhile
        // renders the other two shadow maps, the first band group's reflection slices and the
        // reflective caustics' Z-buffer (the CPU work reads none of them, nor they a volume).
        let (bands, n_path) = (&self.bands, self.n_path);
        let ((vols, batches), shadows) = timer.beside(
            "illumination volumes, culling, batching (CPU)",
            || {
                let vols = fr.volumes(sc, bands, n_path, &blocked);
                let corners: Vec<[Vec3; 6]> = vols
                    .reflected
                    .vertices
                    .positions
                    .chunks_exact(18)
                    .map(|c| std::array::from_fn(|i| Vec3::new(c[3 * i], c[3 * i + 1], c[3 * i + 2])))
                    .collect();
                // Conservative culling against the objects' depth, as §4's caustics
                // (`water_light::cull`): only sub-volumes that can hold a visible object point.
                let batches = match (&gbuffer, corners.is_empty()) {
                    (Some(g), false) => {
                        let depth = crate::water_light::cull::DepthTiles::from_gbuffer(g, w, h, &cf);
                        crate::water_light::cull::caustic_batches(
                            corners.iter().copied().enumerate(),
                            vp,
                            &cf,
                            (w, h),
                            &depth,
                        )
                    }
                    _ => Vec::new(),
                };
                (vols, batches)
            },
            |timer| -> Result<(), crate::Error> {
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
                    if gbuffer.is_none() {
                        return Ok(()); // no reflective caustics: nothing reads it
                    }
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
                // The first band group's passes that do not read the volumes.
                self.reflection_slices(ctx, timer, &fr, &sliced, &self.groups[0])?;
                timer.time(ctx, "reflective caustics", || self.reflective_depth(ctx, &fr, &sliced))?;
                Ok(())
            },
        );
        shadows?;
        let stats = FrameStats {
            surface_triangles: fr.mesh.triangle_count(),
            object_triangles: fr.objects.triangle_count(),
            blocked_vertices: vols.blocked,
            slab_cross_sections: vols.slabs.iter().map(|s| s.count / 3).sum(),
            floor_cross_sections: vols.floor.as_ref().map_or(0, |f| f.count / 3),
            splatted_cross_sections: vols.splatted,
            reflected_sub_volumes: vols.reflected.vertices.count / 6,
            reflected_batches: batches.len(),
            under_slabs: fr.under.count,
            above_slabs: fr.above.count,
        };
        for (gi, g) in self.groups.iter().enumerate() {
            if gi > 0 {
                self.reflection_slices(ctx, timer, &fr, &sliced, g)?;
                timer.time(ctx, "reflective caustics", || self.reflective_depth(ctx, &fr, &sliced))?;
            }
            // CPU: the reflected sub-volumes' arrays for this band group; the GL meanwhile
            // renders the slabs and the floor (which do not read them).
            let facing = crate::water_light::caustics::ScreenFacing {
                view_projection: vp,
                size: (w, h),
            };
            let (rv, keys) = (&vols.reflected_volumes, &vols.reflected_keys);
            let terms = |i: usize| crate::water_light::caustics::slab_terms(rv, keys[i].0, keys[i].1, gi);
            let (arrays, slices) = timer.beside(
                "reflected sub-volume arrays (CPU)",
                || {
                    crate::water_light::caustics::batched_arrays(
                        &vols.reflected.vertices,
                        &vols.reflected.faces,
                        &batches,
                        |i| 6 * i,
                        gi,
                        Some(&terms),
                        &facing,
                    )
                },
                |timer| self.refraction_slices(ctx, timer, &fr, &vols, &sliced, g, gi),
            );
            slices?;
            self.reflective_caustics(ctx, timer, &fr, arrays)?;
            self.view(ctx, timer, &fr, &sliced, &surface, g)?;
            sink.take(ctx, timer, gi, &t.radiance)?;
        }
        log::info!("§5 frame: {stats:?}");
        Ok(stats)
    }

    /// The objects above the water (the parts that take reflective caustics; a camera above
    /// the water never sees a part under it in front of one above) into the reflective
    /// caustics' G-buffer, read back; None when there are none.
    fn reflective_gbuffer(
        &self,
        ctx: &Context,
        fr: &Frame,
        sliced: &SlicedObjects,
    ) -> Result<Option<Vec<f32>>, GlError> {
        let (Some(objects), above) = (sliced.geometry.as_ref(), sliced.above_water) else {
            return Ok(None);
        };
        if above.1 == 0 {
            return Ok(None);
        }
        let (w, h) = (self.scene.image.width, self.scene.image.height);
        let mut gu: Vec<(&str, Uniform)> = vec![("view_projection", Uniform::Mat4(fr.view_projection.to_cols_array()))];
        gu.extend(camera_uniforms(&fr.camera, w, h));
        let g = &self.targets.gbuffer;
        run_range(
            ctx,
            (
                "G-buffer",
                "§5.2: object normals and eye distances for the reflective caustics",
            ),
            g,
            Clear::ALL,
            DEPTH_DRAW,
            (&self.programs.gbuffer, Some(objects), &gu),
            above,
        )?;
        g.read_rgba(ctx).map(Some)
    }

    /// Figure 7's step 1 for §5.2's reflective caustics: `targets.reflective` cleared, the
    /// objects above the water in its Z-buffer (nothing drawn without them).
    fn reflective_depth(&self, ctx: &Context, fr: &Frame, sliced: &SlicedObjects) -> Result<(), GlError> {
        let t = &self.targets;
        let Some(objects) = sliced.geometry.as_ref() else {
            return run(
                ctx,
                ("reflective caustics: none", "§5.2: nothing above the water to light"),
                &t.reflective,
                Clear::ALL,
                DEPTH_DRAW,
                &[],
            );
        };
        let du = [
            ("view_projection", Uniform::Mat4(fr.view_projection.to_cols_array())),
            ("light_dir", Uniform::Vec3(Vec3::Z.to_array())),
        ];
        run_range(
            ctx,
            (
                "reflective caustics: objects' depth",
                "§5.2 with §4.2 fig. 7 step 1: the objects' depth in the Z-buffer",
            ),
            &t.reflective,
            Clear::ALL,
            RenderState::plain(None, Some(CompareFunc::Less), true, false),
            (&self.programs.depth, Some(objects), &du),
            sliced.above_water,
        )
    }

    /// §5.2's reflective caustics added into `targets.reflective` (its Z-buffer holding the
    /// objects, [`Self::reflective_depth`]): the batched reflected sub-volumes `arrays` (none:
    /// nothing added) with figure 7's stencil passes.
    fn reflective_caustics(
        &self,
        ctx: &Context,
        timer: &mut Timer,
        fr: &Frame,
        arrays: Option<crate::water_light::caustics::BatchedArrays>,
    ) -> Result<(), crate::Error> {
        let t = &self.targets;
        let pr = &self.programs;
        let (w, h) = (self.scene.image.width, self.scene.image.height);
        let vpa = fr.view_projection.to_cols_array();
        timer.time(ctx, "reflective caustics", || {
            let Some(arrays) = arrays else {
                return Ok(()); // nothing above the water to light: the target stays clear
            };
            let rf = &fr.refl_frame;
            let ru = crate::water_light::caustics::CausticUniforms {
                camera: crate::kit::Camera::new(&fr.camera, w, h),
                view_projection: glam::Mat4::from_cols_array(&vpa),
                gbuffer: t.gbuffer.color(),
                shadow_map: t.refl_shadow.color(),
                shadow_matrix: rf.matrix,
                light_dir: rf.dir,
                shadow_bias: rf.bias,
                attenuation: [0.0; 4], // no attenuation in air
            };
            let batched = arrays.upload(ctx, "reflected sub-volume faces")?;
            pr.stencil_caustics.run(
                ctx,
                (
                    "reflective caustics: back faces, front faces per batch",
                    "§5.2 with §4.2 fig. 7 steps 2 and 3 per batch of screen-disjoint reflected sub-volumes: back faces set stencil 1 behind the object; front faces where stencil = 1 and in front add E_perp max(0, -r.n) V and reset it",
                ),
                &t.reflective,
                &batched,
                &ru,
            )
        })
        .map_err(Into::into)
    }
}
