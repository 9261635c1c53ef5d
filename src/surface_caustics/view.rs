//! Step 6 of §5's frame (the module docs of [`super`]), the view: the objects and the surface
//! mesh into the view's G-buffer, what each pixel shows into its stencil, then the shading in
//! one pass a kind of pixel (`glsl/surface_caustics/resolve.frag`).
use super::frame::Frame;
use super::passes::DEPTH_DRAW;
use super::programs::{shadow_values, surface_shading_uses};
use super::slabs::SlicedObjects;
use super::slices::{ABOVE, UNDER};
use super::{Group, SurfaceCaustics};
use crate::gl::*;
use crate::kit::{camera_uniforms, Timer};

/// What a pixel of the view shows, as the view's pass leaves it in the stencil.
const KIND_NOTHING: i32 = 0;
const KIND_SURFACE: i32 = 1;
const KIND_OBJECT: i32 = 2;

/// The view's pass: depth-tested drawing that leaves `kind` in the stencil where it draws.
const fn kind_written(kind: i32) -> RenderState {
    RenderState {
        stencil: Some(StencilState {
            func: CompareFunc::Always,
            reference: kind,
            mask: 0xff,
            fail: StencilOp::Keep,
            depth_fail: StencilOp::Keep,
            pass: StencilOp::Replace,
            write_mask: 0xff,
        }),
        ..DEPTH_DRAW
    }
}

/// The view's shading: only where the stencil holds `kind`.
const fn kind_tested(kind: i32) -> RenderState {
    RenderState {
        stencil: Some(StencilState {
            func: CompareFunc::Equal,
            reference: kind,
            mask: 0xff,
            fail: StencilOp::Keep,
            depth_fail: StencilOp::Keep,
            pass: StencilOp::Keep,
            write_mask: 0,
        }),
        ..RenderState::OVERWRITE
    }
}

impl SurfaceCaustics {
    /// Step 6, the view (module docs): the objects and the surface mesh into the view's
    /// G-buffer, the kind of each pixel into its stencil; then the shading, a pass a kind.
    pub(super) fn view(
        &self,
        ctx: &Context,
        timer: &mut Timer,
        fr: &Frame,
        sliced: &SlicedObjects,
        surface: &Geometry,
        g: &Group,
    ) -> Result<(), crate::Error> {
        let sc = &self.scene;
        let t = &self.targets;
        let pr = &self.programs;
        let (w, h) = (sc.image.width, sc.image.height);
        let (cf, vpa) = (fr.camera, fr.view_projection.to_cols_array());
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
            ("floor_caustic", Uniform::Texture(t.floor_caustic.color_at(0))),
            ("floor_rect_min", Uniform::Vec2(floor_min.to_array())),
            ("floor_rect_size", Uniform::Vec2(floor_size.to_array())),
            ("floor_depth", Uniform::Float(fr.floor_depth.unwrap_or(0.0))),
            ("floor_albedo", Uniform::Vec4(g.floor_albedo)),
            ("floor_pattern", Uniform::Int(self.floor_pattern())),
            ("ambient0", Uniform::Vec4(g.ambient0)),
            ("k_d", Uniform::Vec4(g.k_d)),
        ];
        su.extend(fr.under.lookup_uniforms(&UNDER));
        su.extend(shadow_values("water", &fr.water_frame, &t.water_shadow));
        // Nothing above the water: the programs without that stack, and without its uniforms.
        let above = fr.above.count > 0;
        if above {
            su.extend([
                ("above_img", Uniform::Texture(t.above.color_at(0))),
                ("above_aux", Uniform::Texture(t.above.color_at(1))),
            ]);
            su.extend(fr.above.lookup_uniforms(&ABOVE));
        }
        let light = crate::kit::SurfaceLight {
            n: g.n,
            sun_radiance: g.sun_radiance,
            sun_irradiance: g.e_sun,
            sky: &g.sky,
        };
        su.extend(light.uniforms(&self.light, sc.surface.slope_variance));
        su.extend(camera_uniforms(&cf, w, h));
        // The surface's shading reads its G-buffer; where nothing was drawn it forms the
        // camera's ray instead.
        let mut surface_u: Vec<_> = su.iter().filter(|(n, _)| surface_shading_uses(n)).cloned().collect();
        surface_u.extend([
            ("view_point", Uniform::Texture(t.view.color_at(1))),
            ("view_normal", Uniform::Texture(t.view.color_at(2))),
            ("view_refracted", Uniform::Texture(t.view.color_at(3))),
        ]);
        let objects_u = [("view_radiance", Uniform::Texture(t.view.color_at(0)))];
        let gu = [
            ("view_projection", Uniform::Mat4(vpa)),
            ("eye", Uniform::Vec3(cf.position.to_array())),
            ("forward", Uniform::Vec3(cf.forward.to_array())),
            ("ortho", Uniform::Int(cf.orthographic as i32)),
            ("n_path", Uniform::Float(self.n_path)),
        ];
        timer.time(ctx, "view", || {
            let mut pass = Pass::begin(
                ctx,
                PassDesc {
                    name: "view: objects and the water surface into the view's G-buffer",
                    thesis: "§5: the objects seen directly, with their reflective caustics (radiance); the surface mesh with the refracted viewing ray of every grid point P_S (§5.1 refraction mapping), its point and normal; the stencil holds what each pixel shows (2 an object, 1 the surface, 0 nothing)",
                    target: &t.view,
                    // Each attachment is read only where the stencil says the object or the
                    // surface that wrote it was drawn last: no colour to clear.
                    clear: Clear::DEPTH_STENCIL,
                    state: kind_written(KIND_OBJECT),
                },
            )?;
            if let Some(o) = &sliced.geometry {
                pass.draw_range_raw(&pr.object_view, o, &ou, sliced.seen.0, sliced.seen.1)?;
            }
            pass.set_state(kind_written(KIND_SURFACE));
            pass.draw_raw(&pr.surface, surface, &gu, 1)?;
            pass.end()
        })?;
        timer.time(ctx, "view: shading", || {
            let above = above as usize;
            let passes: [(&str, i32, Draw); 3] = [
                (
                    "view: shading the surface",
                    KIND_SURFACE,
                    (&pr.resolve[1][above], &self.quad, &surface_u[..]),
                ),
                (
                    "view: shading where nothing was drawn",
                    KIND_NOTHING,
                    (&pr.resolve[0][above], &self.quad, &su[..]),
                ),
                ("view: the objects", KIND_OBJECT, (&pr.resolve_objects, &self.quad, &objects_u[..])),
            ];
            for (name, kind, draw) in passes {
                run(
                    ctx,
                    (
                        name,
                        "§5.1 refraction mapping / §5.2 reflection mapping of the sliced object images once a pixel of the surface, Fresnel-composited with the water's colour and the sky; where nothing was drawn the sky and the flat sea z = 0 beyond the mesh with the same mapping; the objects as drawn. Each only where the stencil holds its kind",
                    ),
                    &t.radiance,
                    Clear::NONE,
                    kind_tested(kind),
                    &[draw],
                )?;
            }
            Ok(())
        })?;
        Ok(())
    }
}
