//! The programs of §5 and the uniforms they share.
use super::slices::{ABOVE, UNDER};
use super::Programs;
use crate::gl::*;
use crate::kit::CAMERA_UNIFORMS;
use crate::water_light::ShadowFrame;

pub(super) const SLICE_UNIFORMS: [(&str, UniformKind); 9] = [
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

pub(super) fn shadow_uniforms(prefix: &str) -> Vec<(&'static str, UniformKind)> {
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

pub(super) fn shadow_values<'a>(
    prefix: &str,
    f: &ShadowFrame,
    map: &'a FloatTarget,
) -> Vec<(&'static str, Uniform<'a>)> {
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

/// Whether the view's shading of the surface (`resolve.frag`, kind 1) takes the uniform
/// `name` of those where nothing was drawn (kind 0): of the camera's only the eye, its
/// forward direction and whether it is orthographic (the viewing ray runs from the eye to the
/// surface point; kind 0 forms the camera's ray), and not n_path (the refracted ray is the
/// G-buffer's).
pub(super) fn surface_shading_uses(name: &str) -> bool {
    let camera = name.starts_with("cam_") || name == "viewport";
    name != "n_path" && (!camera || ["cam_pos", "cam_forward", "cam_ortho"].contains(&name))
}

pub(super) fn programs(ctx: &Context) -> Result<Programs, GlError> {
    use UniformKind::*;
    let light = crate::glsl!("surface_caustics/light.glsl");
    let shadow = crate::glsl!("surface_caustics/shadow.glsl");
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
    // water_shade.glsl's uniforms and surface_light.glsl's.
    let mut shade_u = vec![
        ("n_path", Float),
        ("attenuation", Vec4),
        ("water_colour", Vec4),
        ("under_img", Sampler2d),
        ("under_aux", Sampler2d),
        ("floor_caustic", Sampler2d),
        ("floor_rect_min", Vec2),
        ("floor_rect_size", Vec2),
        ("floor_depth", Float),
        ("floor_albedo", Vec4),
        ("floor_pattern", Int),
        ("ambient0", Vec4),
        ("k_d", Vec4),
    ];
    let stack = [Vec3, Vec3, Vec3, Vec2, Vec2, Vec2, Int, Int];
    shade_u.extend(UNDER.into_iter().zip(stack));
    shade_u.extend(water.iter().copied());
    shade_u.extend(crate::kit::SURFACE_LIGHT_UNIFORMS);
    // The same with the stack above the water (ABOVE_STACK 1).
    let mut shade_above_u = shade_u.clone();
    shade_above_u.extend([("above_img", Sampler2d), ("above_aux", Sampler2d)]);
    shade_above_u.extend(ABOVE.into_iter().zip(stack));
    let surface_cam = [
        ("view_projection", Mat4),
        ("eye", Vec3),
        ("forward", Vec3),
        ("ortho", Int),
    ];
    let resolve_frag = || {
        crate::glsl!("surface_caustics/resolve.frag").with_libraries(&[
            cam,
            crate::glsl!("common/surface_light.glsl"),
            shadow,
            crate::glsl!("surface_caustics/stacks.glsl"),
            crate::glsl!("surface_caustics/water_shade.glsl"),
        ])
    };
    let view_gbuffer = [
        ("view_point", Sampler2d),
        ("view_normal", Sampler2d),
        ("view_refracted", Sampler2d),
    ];
    // The view's shading where nothing was drawn (kind 0) or on the surface (kind 1), without
    // or with the stack above the water.
    let resolve = |kind: i32, above: i32| {
        let shade = if above == 0 { &shade_u } else { &shade_above_u };
        let gbuffer = if kind == 1 { &view_gbuffer[..] } else { &[] };
        let declared: Vec<_> = with(&CAMERA_UNIFORMS, &[shade, gbuffer])
            .into_iter()
            .filter(|(n, _)| kind == 0 || surface_shading_uses(n))
            .collect();
        RawProgram::new(
            ctx,
            crate::glsl!("common/fullscreen.vert"),
            resolve_frag().define("KIND", kind).define("ABOVE_STACK", above),
            &declared,
        )
    };
    // The objects' depth along a light: everything (CLIP 0), or the parts a `clip` uniform keeps.
    let depth = |clip: i32| {
        let u = [("view_projection", Mat4), ("light_dir", Vec3), ("clip", Int)];
        RawProgram::new(
            ctx,
            view(),
            crate::glsl!("surface_caustics/depth.frag")
                .with_libraries(&[])
                .define("CLIP", clip),
            &u[..2 + clip as usize],
        )
    };
    Ok(Programs {
        depth: depth(0)?,
        depth_clipped: depth(1)?,
        cross_section: RawProgram::new(
            ctx,
            slice(),
            crate::glsl!("surface_caustics/cross_section.frag").with_libraries(&[tile]),
            &with(&[("tile_px", Int)], &[&SLICE_UNIFORMS]),
        )?,
        floor_cross_section: RawProgram::new(
            ctx,
            slice(),
            crate::glsl!("surface_caustics/cross_section.frag")
                .with_libraries(&[tile])
                .define("DIRECTION", 0),
            &with(&[("tile_px", Int)], &[&SLICE_UNIFORMS]),
        )?,
        object_under: RawProgram::new(
            ctx,
            slice(),
            crate::glsl!("surface_caustics/object_under.frag").with_libraries(&[light, shadow, tile]),
            &with(
                &[
                    ("tile_px", Int),
                    ("slab", Vec2),
                    ("flat_dir", Vec3),
                    ("proj_dir", Vec3),
                    ("caustic_e", Sampler2d),
                    ("caustic_dir", Sampler2d),
                    ("attenuation", Vec4),
                    ("ambient0", Vec4),
                    ("k_d", Vec4),
                ],
                &[&SLICE_UNIFORMS, &water],
            ),
        )?,
        object_above: RawProgram::new(
            ctx,
            slice(),
            crate::glsl!("surface_caustics/object_above.frag").with_libraries(&[light, shadow, tile]),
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
        gbuffer: RawProgram::new(
            ctx,
            view(),
            crate::glsl!("surface_caustics/gbuffer.frag").with_libraries(&[cam]),
            &with(&[("view_projection", Mat4)], &[&CAMERA_UNIFORMS]),
        )?,
        stencil_caustics: crate::water_light::caustics::StencilCaustics::new(ctx)?,
        object_view: RawProgram::new(
            ctx,
            view(),
            crate::glsl!("surface_caustics/object_view.frag").with_libraries(&[light, shadow]),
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
        surface: RawProgram::new(
            ctx,
            crate::glsl!("surface_caustics/surface.vert"),
            crate::glsl!("surface_caustics/surface.frag").with_libraries(&[]),
            &with(&surface_cam, &[&[("n_path", Float)]]),
        )?,
        resolve: [[resolve(0, 0)?, resolve(0, 1)?], [resolve(1, 0)?, resolve(1, 1)?]],
        resolve_objects: RawProgram::new(
            ctx,
            crate::glsl!("common/fullscreen.vert"),
            resolve_frag().define("KIND", 2).define("ABOVE_STACK", 0),
            &[("view_radiance", Sampler2d)],
        )?,
    })
}
