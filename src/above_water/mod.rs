//! The foundation scene (preset `surface`): the sea seen from above — sun and sky reflected at
//! the wavy surface with unpolarised Fresnel reflectance, and the refracted view of a flat
//! Lambertian bottom with Beer–Lambert attenuation along the refracted path
//! ([`physics`] has the equations). The thesis sections add to this: §3 the light scattered in
//! the water, §4/§5 the shafts and caustics.
//!
//! Passes, per group of four wavelength bands (`glsl/above_water/shade.{vert,frag}`):
//! 1. `sea beyond the mesh + sky`: a full-screen pass shading the plane z = 0 (or the sky);
//! 2. `surface mesh`: the grid mesh of the height field, depth-tested, overwriting pass 1
//!    where it covers the image, with the vertex normals interpolated.
pub mod physics;

use crate::gl::*;
use crate::kit::{
    band_groups, camera_uniforms, GroupSink, RenderOptions, Rendered, Section, SurfaceLight, Timer, CAMERA_UNIFORMS,
    SURFACE_LIGHT_UNIFORMS,
};
use crate::scene::lighting::Lighting;
use crate::scene::{Bottom, BottomPattern, Scene};
use crate::surface::SurfaceMesh;
use physics::{path_index, BandOptics};

struct Group {
    sky: Texture2d,
    n: [f32; 4],
    c: [f32; 4],
    sun: [f32; 4],
    sun_e: [f32; 4],
    bottom: [f32; 4],
}

pub struct AboveWater {
    program: RawProgram,
    mesh: Geometry,
    quad: Geometry,
    target: FloatTarget,
    groups: Vec<Group>,
    scene: Scene,
    n_path: f32,
    light: Lighting,
}

fn pack(bands: &[BandOptics], g: usize, f: impl Fn(&BandOptics) -> f32) -> [f32; 4] {
    let mut out = [0.0; 4];
    for (k, o) in out.iter_mut().enumerate() {
        *o = f(&bands[(g * 4 + k).min(bands.len() - 1)]);
    }
    out
}

/// What the foundation view (and its reference) can render: a camera above the water and a
/// flat bottom.
pub fn check_scene(scene: &Scene) -> Result<(), crate::Error> {
    if scene.camera.position.z <= 0.0 {
        return Err(crate::Error::Unsupported(format!(
            "scene `{}`: the above-water view needs camera.position z > 0 (got {})",
            scene.name, scene.camera.position.z
        )));
    }
    if matches!(scene.bottom, Bottom::Slope { .. } | Bottom::HeightMap { .. }) {
        return Err(crate::Error::Unsupported(format!(
            "scene `{}`: the foundation view (pipeline = \"surface\") handles a flat bottom only: \
             bottom.kind = \"constant\" or \"infinite\" (a sloping bottom needs pipeline = \"sea_colour\")",
            scene.name
        )));
    }
    Ok(())
}

impl AboveWater {
    /// The scene this pipeline renders.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    pub fn new(ctx: &Context, scene: &Scene) -> Result<AboveWater, crate::Error> {
        check_scene(scene)?;
        let s = &scene.surface;
        let mesh = SurfaceMesh::build(&s.field, s.time, s.min, s.max, s.cells[0], s.cells[1])?;
        let pos: Vec<f32> = mesh.positions.iter().flat_map(|p| p.to_array()).collect();
        let nrm: Vec<f32> = mesh.normals.iter().flat_map(|p| p.to_array()).collect();
        let mesh = Geometry::new(
            ctx,
            "water surface mesh",
            Primitive::Triangles,
            &[(0, 3, &pos), (1, 3, &nrm)],
            Some(&mesh.indices),
        )?;
        let program = RawProgram::new(
            ctx,
            crate::glsl!("above_water/shade.vert"),
            crate::glsl!("above_water/shade.frag").with_libraries(&[
                crate::glsl!("common/camera.glsl"),
                crate::glsl!("common/surface_light.glsl"),
            ]),
            &[&UNIFORMS[..], &CAMERA_UNIFORMS, &SURFACE_LIGHT_UNIFORMS].concat(),
        )?;
        let light = Lighting::new(scene);
        let bands = BandOptics::all(scene, &light);
        let mut groups = Vec::new();
        for (g, lambdas) in band_groups(&scene.bands).iter().enumerate() {
            let sky = crate::kit::sky_texture(ctx, &light, lambdas)?;
            groups.push(Group {
                sky,
                n: pack(&bands, g, |b| b.n),
                c: pack(&bands, g, |b| b.c),
                sun: pack(&bands, g, |b| b.sun_radiance),
                sun_e: pack(&bands, g, |b| b.sun_irradiance),
                bottom: pack(&bands, g, |b| b.bottom_radiance),
            });
        }
        let target = FloatTarget::new(ctx, "radiance", scene.image.width, scene.image.height)?;
        Ok(AboveWater {
            program,
            mesh,
            quad: Geometry::fullscreen_quad(ctx)?,
            target,
            groups,
            scene: scene.clone(),
            n_path: path_index(&bands),
            light,
        })
    }

    /// Draws the frame, handing each band group's radiance to `sink` ([`Section::draw`]).
    pub fn draw(&self, ctx: &Context, timer: &mut Timer, sink: &mut dyn GroupSink) -> Result<(), crate::Error> {
        let sc = &self.scene;
        let (w, h) = (sc.image.width, sc.image.height);
        let aspect = w as f32 / h as f32;
        let f = sc.camera.frame(aspect);
        let vp = sc.camera.view_projection(aspect).to_cols_array();
        let (depth, pattern) = match &sc.bottom {
            Bottom::Infinite | Bottom::Slope { .. } | Bottom::HeightMap { .. } => (0.0, 0),
            Bottom::Constant { depth, pattern, .. } => (*depth, (*pattern == BottomPattern::Ripples) as i32),
        };
        for (gi, g) in self.groups.iter().enumerate() {
            let surface = SurfaceLight {
                n: g.n,
                sun_radiance: g.sun,
                sun_irradiance: g.sun_e,
                sky: &g.sky,
            };
            let uniforms = |from_mesh: i32| {
                let mut u = vec![
                    ("view_projection", Uniform::Mat4(vp)),
                    ("from_mesh", Uniform::Int(from_mesh)),
                    ("n_path", Uniform::Float(self.n_path)),
                    ("attenuation", Uniform::Vec4(g.c)),
                    ("bottom_radiance", Uniform::Vec4(g.bottom)),
                    ("bottom_depth", Uniform::Float(depth)),
                    ("bottom_pattern", Uniform::Int(pattern)),
                ];
                u.extend(camera_uniforms(&f, w, h));
                u.extend(surface.uniforms(&self.light, sc.surface.slope_variance));
                u
            };
            timer.time(ctx, "sea beyond the mesh + sky", || {
                let mut p = Pass::begin(
                    ctx,
                    PassDesc {
                        name: "sea beyond the mesh + sky",
                        thesis: "foundation: Fresnel reflection of sun and sky, refracted bottom view (plane z = 0 beyond the surface grid)",
                        target: &self.target,
                        clear: Clear::ALL,
                        state: RenderState::OVERWRITE,
                    },
                )?;
                p.draw_raw(&self.program, &self.quad, &uniforms(0), 1)?;
                p.end()
            })?;
            timer.time(ctx, "surface mesh", || {
                let mut p = Pass::begin(
                    ctx,
                    PassDesc {
                        name: "surface mesh",
                        thesis: "foundation: the water surface as a grid triangle mesh (thesis §4.1), Fresnel reflection and refraction per fragment",
                        target: &self.target,
                        clear: Clear::NONE,
                        state: RenderState::OPAQUE_DEPTH,
                    },
                )?;
                p.draw_raw(&self.program, &self.mesh, &uniforms(1), 1)?;
                p.end()
            })?;
            sink.take(ctx, timer, gi, &self.target)?;
        }
        Ok(())
    }

    /// Renders the image ([`Section::render`]).
    pub fn render(&self, ctx: &Context) -> Result<Rendered, crate::Error> {
        Section::render(self, ctx, &RenderOptions::default())
    }
}

/// The program's own uniforms; those of its GLSL libraries are added from
/// `kit::{CAMERA_UNIFORMS, SURFACE_LIGHT_UNIFORMS}`.
const UNIFORMS: [(&str, UniformKind); 7] = [
    ("view_projection", UniformKind::Mat4),
    ("from_mesh", UniformKind::Int),
    ("n_path", UniformKind::Float),
    ("attenuation", UniformKind::Vec4),
    ("bottom_radiance", UniformKind::Vec4),
    ("bottom_depth", UniformKind::Float),
    ("bottom_pattern", UniformKind::Int),
];

impl Section for AboveWater {
    fn check_scene(scene: &Scene) -> Result<(), crate::Error> {
        check_scene(scene)
    }
    fn new(ctx: &Context, scene: &Scene) -> Result<AboveWater, crate::Error> {
        AboveWater::new(ctx, scene)
    }
    fn scene(&self) -> &Scene {
        &self.scene
    }
    fn set_scene(&mut self, ctx: &Context, scene: &Scene) -> Result<(), crate::Error> {
        *self = AboveWater::new(ctx, scene)?;
        Ok(())
    }
    fn draw(
        &self,
        ctx: &Context,
        _opts: &RenderOptions,
        timer: &mut Timer,
        sink: &mut dyn GroupSink,
    ) -> Result<(), crate::Error> {
        AboveWater::draw(self, ctx, timer, sink)
    }
}
