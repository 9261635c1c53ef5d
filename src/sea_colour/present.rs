//! The §3 image pass, and `--dump-maps`.
use std::path::Path;

use super::model::Bathymetry;
use super::pipeline::{Group, Scattering, SeaColour};
use crate::gl::*;
use crate::kit::{camera_uniforms, SurfaceLight};
use crate::output::{write_exr, Image};

/// The uniforms of `glsl/sea_colour/floor.glsl`, declared once for every program using it.
pub(super) const FLOOR_UNIFORMS: [(&str, UniformKind); 5] = [
    ("floor_kind", UniformKind::Int),
    ("floor_plane", UniformKind::Vec4),
    ("floor_slope", UniformKind::Vec4),
    ("floor_map", UniformKind::Sampler2d),
    ("floor_map_size", UniformKind::Vec2),
];

/// Runs the Eq. (1) pass: (target, tile by direction, fixed plane, mode, clear first).
pub(super) type SecondPass<'a> = dyn Fn(&FloatTarget, bool, usize, i32, bool) -> Result<(), GlError> + 'a;

impl SeaColour {
    /// Values for [`FLOOR_UNIFORMS`] (`glsl/sea_colour/floor.glsl`).
    pub(super) fn floor_uniforms(&self) -> [(&'static str, Uniform<'_>); 5] {
        let (kind, plane, slope) = match self.bathy {
            Bathymetry::Infinite => (0, [0.0; 4], [0.0; 4]),
            Bathymetry::Grid(ref g) => (
                3,
                [g.min.x, g.min.y, g.max.x, g.max.y],
                [g.cell().x, g.cell().y, g.max_depth(), 0.0],
            ),
            Bathymetry::Constant(d) => (1, [d, 0.0, 0.0, 0.0], [0.0; 4]),
            Bathymetry::Slope {
                origin,
                d0,
                gradient,
                d_min,
                d_max,
            } => (2, [d0, origin.x, origin.y, 0.0], [gradient.x, gradient.y, d_min, d_max]),
        };
        [
            ("floor_kind", Uniform::Int(kind)),
            ("floor_plane", Uniform::Vec4(plane)),
            ("floor_slope", Uniform::Vec4(slope)),
            ("floor_map", Uniform::Texture(&self.floor_map)),
            ("floor_map_size", Uniform::Vec2(self.floor_map_size)),
        ]
    }

    /// Step 5a: the scattering maps of all planes added into one map on the surface grid.
    pub(super) fn integrate(&self, ctx: &Context, scattering: Scattering) -> Result<(), GlError> {
        let k = self.scene.sea_colour.planes;
        let mut pass = Pass::begin(ctx, PassDesc {
            name: "integrate the scattering maps along the view ray",
            thesis: "§3.1: the scattering maps of the sample planes accumulated (ONE, ONE) into the light along each viewing ray",
            target: &self.integrated,
            clear: Clear::ALL,
            state: RenderState { blend: Some(Blend::ADD), ..RenderState::OVERWRITE },
        })?;
        let u = [
            ("tiles", Uniform::IVec2([1, 1])),
            ("grid", Uniform::IVec2([self.grid[0] as i32, self.grid[1] as i32])),
            ("per_tile", Uniform::Int(k as i32)),
            (
                "atlas_tiles",
                Uniform::IVec2([self.tiles[0] as i32, self.tiles[1] as i32]),
            ),
            ("single_maps", Uniform::Texture(self.single_atlas.color())),
            ("double_maps", Uniform::Texture(self.double_atlas.color())),
            ("order_weights", Uniform::Vec2(scattering.weights())),
        ];
        pass.draw_raw(&self.integrate_prog, &self.corner, &u, k)?;
        pass.end()
    }

    /// Step 5b: the image.
    pub(super) fn image_passes(&self, ctx: &Context, g: &Group) -> Result<(), GlError> {
        let sc = &self.scene;
        let (w, h) = (sc.image.width, sc.image.height);
        let aspect = w as f32 / h as f32;
        let f = sc.camera.frame(aspect);
        let vp = sc.camera.view_projection(aspect).to_cols_array();
        let pattern = sc
            .bottom
            .material()
            .is_some_and(|(_, p)| p == crate::scene::BottomPattern::Ripples) as i32;
        let s = &sc.surface;
        let uniforms = |from_mesh: i32| {
            [
                ("view_projection", Uniform::Mat4(vp)),
                ("from_mesh", Uniform::Int(from_mesh)),
                ("n_path", Uniform::Float(self.n_path)),
                ("attenuation", Uniform::Vec4(g.c)),
                ("scattering", Uniform::Texture(self.integrated.color())),
                ("grid", Uniform::IVec2([self.grid[0] as i32, self.grid[1] as i32])),
                ("grid_extent", Uniform::Vec4([s.min.x, s.min.y, s.max.x, s.max.y])),
                ("beams", Uniform::Texture(&g.beams)),
                ("beam_count", Uniform::Int(self.beams.len() as i32)),
                ("floor_albedo", Uniform::Vec4(g.albedo)),
                ("floor_pattern", Uniform::Int(pattern)),
            ]
        };
        let surface = SurfaceLight {
            n: g.n,
            sun_radiance: g.sun,
            sun_irradiance: g.sun_e,
            sky: &g.sky,
        };
        let with_floor = |from_mesh: i32| {
            let mut u = uniforms(from_mesh).to_vec();
            u.extend(self.floor_uniforms());
            u.extend(camera_uniforms(&f, w, h));
            u.extend(surface.uniforms(&self.light, s.slope_variance));
            u
        };
        let thesis =
            "§3: light from the sea — Fresnel reflection, the scattering maps integrated along the view ray, the floor";
        let mut pass = Pass::begin(
            ctx,
            PassDesc {
                name: "image: sea beyond the grid + sky",
                thesis,
                target: &self.image,
                clear: Clear::ALL,
                state: RenderState::OVERWRITE,
            },
        )?;
        pass.draw_raw(&self.image_prog, &self.quad, &with_floor(0), 1)?;
        pass.end()?;
        let mut pass = Pass::begin(
            ctx,
            PassDesc {
                name: "image: surface mesh",
                thesis,
                target: &self.image,
                clear: Clear::NONE,
                state: RenderState::OPAQUE_DEPTH,
            },
        )?;
        pass.draw_raw(&self.image_prog, &self.surface, &with_floor(1), 1)?;
        pass.end()
    }

    /// `--dump-maps DIR`: for every sample plane k, `plane_k_luminance.exr` and
    /// `plane_k_vsf.exr` (atlases with one tile per direction m, in the order of
    /// `Directions::dirs`), and from the plane atlases `attenuation.exr`, `single.exr` and
    /// `scattering.exr` (before the attenuation multiply: `*_accumulated.exr`). Bands: the first
    /// three of the first group, as R, G, B.
    pub(super) fn dump_maps(
        &self,
        ctx: &Context,
        dir: &Path,
        stage: &str,
        second: &SecondPass,
    ) -> Result<(), crate::Error> {
        let save = |t: &FloatTarget, name: &str| -> Result<(), crate::Error> {
            let img = Image::from_rgba_f32_bottom_up(t.width, t.height, &t.read_rgba(ctx)?);
            write_exr(&dir.join(name), &img)?;
            Ok(())
        };
        if stage == "before" {
            save(&self.atten_atlas, "attenuation.exr")?;
            save(&self.single_atlas, "single_accumulated.exr")?;
            save(&self.double_atlas, "scattering_accumulated.exr")?;
            let nd = self.dirs.len();
            let tx = (nd as f32).sqrt().ceil() as usize;
            let (tw, th) = (tx * self.grid[0], nd.div_ceil(tx) * self.grid[1]);
            let t = FloatTarget::new(ctx, "dump: maps by direction", tw, th)?;
            for k in 0..self.scene.sea_colour.planes {
                for (mode, name) in [(1, "luminance"), (2, "vsf")] {
                    second(&t, true, k, mode, true)?;
                    save(&t, &format!("plane_{k:03}_{name}.exr"))?;
                }
            }
        } else {
            save(&self.single_atlas, "single.exr")?;
            save(&self.double_atlas, "scattering.exr")?;
        }
        Ok(())
    }
}
