//! §4 — the viewpoint under water: light shafts through illumination volumes split into
//! tetrahedra (§4.1) and caustics on objects by the Z-buffer and stencil buffer (§4.2), with
//! shadow maps. Iwasaki, Dobashi & Nishita, "Efficient Rendering of Optical Effects within
//! Water Using Graphics Hardware" (Pacific Graphics 2001) and "An Efficient Method for
//! Rendering Underwater Optical Effects Using Graphics Hardware" (CGF 21(4), 2002).
//!
//! The surface mesh (`surface`) refracts the sun at every vertex; the illumination volumes,
//! their flux-conserving irradiance and the sub-volumes between the sample planes (depths
//! (k + 1) · `underwater.spacing`) come from `illumination`. The light model (ambient light,
//! attenuation toward the eye, Snell's window) is [`model`]'s. Passes (`--trace-passes`):
//!
//! 1. `shadow map` (once): the objects' light-space depth s = r̄·x, orthographic along the mean
//!    refracted sun ray r̄ ([`model::ShadowFrame`]); read back for the shaft vertices.
//! 2. `G-buffer: normals, distance` (once): objects and floor, the normal facing the eye and the
//!    distance t along the viewing ray; read back for [`cull`]: per 4-pixel tile the range of
//!    the surfaces' view depth, against which the sub-volumes that cannot light an object
//!    point are left out of the caustics (exactly: they would add 0), and the caustics'
//!    batches are made; the shafts leave out what is off screen or wholly under a flat floor.
//!
//! Per group of four bands:
//! 3. `G-buffer: albedo`.
//! 4. Caustics (figure 7) into an irradiance target: `caustics: objects' depth` (step 1), then
//!    per batch of screen-disjoint sub-volumes ([`caustics`]) `caustics: back faces` (step 2:
//!    stencil := 1 where a back face lies behind the object) and `caustics: front faces`
//!    (step 3: where stencil = 1 and the face lies in front, add E_⊥ max(0, −r·n) V and reset
//!    the stencil; n from the G-buffer, V the shadow-map test at the object point). The
//!    front-face shader evaluates the volume model at the object point P itself: the
//!    sub-volume's cross-section at P's depth, P's barycentrics in it, the corners' flux
//!    terms over the area, e^{−c l} along each corner's ray ([`caustics`], "Shading at P").
//! 5. `shafts: tetrahedra`: ∫ L dt per pixel by ±F on back/front faces ([`shafts`]), a face
//!    two drawn tetrahedra share drawn once (within a sub-volume, and between the
//!    sub-volumes of neighbouring volumes: `glsl/underwater/shafts_pair.frag`).
//! 6. `surface from below` (Snell's window, total internal reflection), `objects and floor`
//!    (ρ/π (E_caustic + E_ambient) e^{−ct} + L_w (1 − e^{−ct})), then the shafts added.
mod dump;
mod passes;
pub mod phase_table;
pub mod shafts;

use glam::Vec3;

use crate::gl::*;
use crate::illumination::{IlluminationVolumes, SlabVertices};
use crate::kit::mesh_geometry;
use crate::kit::{band_groups, Rendered};
use crate::scene::geometry::SceneGeometry;
use crate::scene::lighting::Lighting;
use crate::scene::models::TriangleMesh;
use crate::scene::Scene;
use crate::surface::SurfaceMesh;
use crate::water_light::{caustics, path_index, BandOptics, ShadowFrame};

/// The sample-plane depths of a scene: (k + 1) · spacing, k < planes.
pub fn sample_planes(scene: &Scene) -> Vec<f32> {
    let u = &scene.underwater;
    (0..u.planes).map(|k| (k + 1) as f32 * u.spacing).collect()
}

/// The surface mesh and illumination volumes of a scene (shared with the reference).
pub fn volumes(
    scene: &Scene,
    bands: &[BandOptics],
    light: &Lighting,
) -> Result<(SurfaceMesh, IlluminationVolumes), crate::Error> {
    let s = &scene.surface;
    let mesh = SurfaceMesh::build(&s.field, s.time, s.min, s.max, s.cells[0], s.cells[1])?;
    let e: Vec<f32> = bands.iter().map(|b| b.e_sun).collect();
    let n: Vec<f32> = bands.iter().map(|b| b.n).collect();
    let c: Vec<f32> = bands.iter().map(|b| b.c).collect();
    let vols = IlluminationVolumes::build(
        &mesh,
        light.sun_dir,
        &e,
        path_index(bands),
        &n,
        &c,
        &sample_planes(scene),
    );
    Ok((mesh, vols))
}

/// Per band group: the sky texture and the 4-band uniforms.
struct Group {
    sky: Texture2d,
    /// β(α) of the group's bands (`phase_table`), for the shafts' per-fragment phase.
    phase: Texture2d,
    n: [f32; 4],
    c: [f32; 4],
    k_d: [f32; 4],
    sun_radiance: [f32; 4],
    ambient0: [f32; 4],
    water_colour: [f32; 4],
    floor_albedo: [f32; 4],
}

struct Programs {
    scene: RawProgram,
    surface: RawProgram,
    /// Figure 7 steps 2 and 3 (`water_light::stencil`).
    stencil_caustics: caustics::StencilCaustics,
    shafts: RawProgram,
    /// Faces between two neighbouring sub-volumes, drawn once (`shafts::tetra_geometry`).
    shafts_pair: RawProgram,
    composite: RawProgram,
    /// `--dump-caustics`: cross-sections on a sample plane.
    plane: RawProgram,
}

struct Targets {
    shadow: FloatTarget,
    gbuffer: FloatTarget,
    albedo: FloatTarget,
    irradiance: FloatTarget,
    shafts: FloatTarget,
    radiance: FloatTarget,
}

pub struct Underwater {
    scene: Scene,
    bands: Vec<BandOptics>,
    n_path: f32,
    light: Lighting,
    vols: IlluminationVolumes,
    verts: SlabVertices,
    faces: Vec<u32>,
    programs: Programs,
    accum: Accumulator,
    objects: Option<Geometry>,
    floor: Option<Geometry>,
    surface: Geometry,
    quad: Geometry,
    groups: Vec<Group>,
    shadow_frame: ShadowFrame,
    targets: Targets,
}

fn pack(bands: &[BandOptics], g: usize, f: impl Fn(&BandOptics) -> f32) -> [f32; 4] {
    std::array::from_fn(|k| bands.get(g * 4 + k).map_or(0.0, &f))
}

fn program(
    ctx: &Context,
    vert: ShaderSource,
    frag: ShaderText,
    own: &[(&'static str, UniformKind)],
) -> Result<RawProgram, GlError> {
    let mut all = own.to_vec();
    all.extend(passes::CAMERA_UNIFORMS);
    RawProgram::new(ctx, vert, frag, &all)
}

/// What §4 (and its reference) can render: a camera under the water.
pub fn check_scene(scene: &Scene) -> Result<(), crate::Error> {
    if scene.camera.position.z >= 0.0 {
        return Err(crate::Error::Unsupported(format!(
            "scene `{}`: the under-water view needs camera.position z < 0 (got {})",
            scene.name, scene.camera.position.z
        )));
    }
    Ok(())
}

impl Underwater {
    /// The scene this pipeline renders.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    pub fn new(ctx: &Context, scene: &Scene) -> Result<Underwater, crate::Error> {
        check_scene(scene)?;
        let light = Lighting::new(scene);
        let bands = BandOptics::all(scene, &light);
        let n_path = path_index(&bands);
        let (mesh, vols) = volumes(scene, &bands, &light)?;
        let geo = SceneGeometry::build(scene)?;
        let cam = crate::glsl!("common/camera.glsl");
        let uk = UniformKind::Mat4;
        let shafts_common = crate::glsl!("underwater/shafts_common.glsl");
        let shaft_uniforms = &[
            ("view_projection", uk),
            ("gbuffer", UniformKind::Sampler2d),
            ("phase_table", UniformKind::Sampler2d),
            ("phase_at", UniformKind::Int),
        ];
        let programs = Programs {
            scene: program(
                ctx,
                crate::glsl!("underwater/scene.vert"),
                crate::glsl!("underwater/scene.frag").with_libraries(&[cam]),
                &[
                    ("view_projection", uk),
                    ("mode", UniformKind::Int),
                    ("floor_albedo", UniformKind::Vec4),
                    ("floor_pattern", UniformKind::Int),
                    ("light_dir", UniformKind::Vec3),
                ],
            )?,
            surface: program(
                ctx,
                crate::glsl!("underwater/surface.vert"),
                crate::glsl!("underwater/surface.frag")
                    .with_libraries(&[cam, crate::glsl!("common/surface_light.glsl")]),
                &[
                    ("view_projection", uk),
                    ("n_path", UniformKind::Float),
                    ("attenuation", UniformKind::Vec4),
                    ("water_colour", UniformKind::Vec4),
                    ("n_water", UniformKind::Vec4),
                    ("sun_dir", UniformKind::Vec3),
                    ("sun_radiance", UniformKind::Vec4),
                    ("sun_cos_radius", UniformKind::Float),
                    ("sky", UniformKind::Sampler2d),
                ],
            )?,
            stencil_caustics: caustics::StencilCaustics::new(ctx)?,
            shafts: program(
                ctx,
                crate::glsl!("underwater/shafts.vert"),
                crate::glsl!("underwater/shafts.frag").with_libraries(&[cam, shafts_common]),
                shaft_uniforms,
            )?,
            shafts_pair: program(
                ctx,
                crate::glsl!("underwater/shafts_pair.vert"),
                crate::glsl!("underwater/shafts_pair.frag").with_libraries(&[cam, shafts_common]),
                shaft_uniforms,
            )?,
            composite: program(
                ctx,
                crate::glsl!("common/fullscreen.vert"),
                crate::glsl!("underwater/composite.frag").with_libraries(&[cam]),
                &[
                    ("gbuffer", UniformKind::Sampler2d),
                    ("albedo_map", UniformKind::Sampler2d),
                    ("irradiance_map", UniformKind::Sampler2d),
                    ("attenuation", UniformKind::Vec4),
                    ("water_colour", UniformKind::Vec4),
                    ("ambient0", UniformKind::Vec4),
                    ("k_d", UniformKind::Vec4),
                ],
            )?,
            plane: RawProgram::new(
                ctx,
                crate::glsl!("underwater/plane.vert"),
                crate::glsl!("underwater/plane.frag"),
                &[("projection", uk)],
            )?,
        };
        let z_eye = scene.camera.position.z;
        let mut groups = Vec::new();
        for (g, lambdas) in band_groups(&scene.bands).iter().enumerate() {
            groups.push(Group {
                sky: crate::kit::sky_texture(ctx, &light, lambdas)?,
                phase: Texture2d::new(
                    ctx,
                    phase_table::TEXELS,
                    1,
                    TextureFormat::Rgba32f,
                    crate::gl::objects::Sampling {
                        linear: true,
                        repeat_s: false,
                    },
                    Some(&phase_table::PhaseTable::new(&bands, g).rgba),
                )?,
                n: pack(&bands, g, |b| b.n),
                c: pack(&bands, g, |b| b.c),
                k_d: pack(&bands, g, |b| b.k_d),
                sun_radiance: pack(&bands, g, |b| light.sun_radiance(b.lambda)),
                ambient0: pack(&bands, g, |b| b.e_amb0),
                water_colour: pack(&bands, g, |b| b.water_colour(z_eye)),
                floor_albedo: pack(&bands, g, |b| b.floor_albedo),
            });
        }
        let mean_dir = {
            let v: Vec3 = (0..mesh.positions.len()).map(|v| vols.ray_direction(v)).sum();
            v.normalize_or(Vec3::NEG_Z)
        };
        let sm = scene.underwater.shadow_map;
        let (w, h) = (scene.image.width, scene.image.height);
        let targets = Targets {
            shadow: FloatTarget::red(ctx, "shadow map", sm, sm)?,
            gbuffer: FloatTarget::new(ctx, "G-buffer (normal, distance)", w, h)?,
            albedo: FloatTarget::new(ctx, "G-buffer (albedo)", w, h)?,
            irradiance: FloatTarget::new(ctx, "caustic irradiance", w, h)?,
            shafts: FloatTarget::new(ctx, "light shafts", w, h)?,
            radiance: FloatTarget::new(ctx, "radiance", w, h)?,
        };
        let objects = match geo.objects.triangle_count() {
            0 => None,
            _ => Some(mesh_geometry(ctx, "objects", &geo.objects, &geo.object_albedo)?),
        };
        let floor = match &geo.floor {
            Some(f) => Some(mesh_geometry(ctx, "floor", f, &vec![-1.0; f.positions.len()])?),
            None => None,
        };
        let no_albedo = vec![0.0; mesh.positions.len()];
        let surf = TriangleMesh {
            positions: mesh.positions.clone(),
            normals: mesh.normals.clone(),
            indices: mesh.indices.clone(),
        };
        Ok(Underwater {
            verts: vols.slab_vertices(),
            faces: vols.slab_faces(),
            shadow_frame: ShadowFrame::new(mean_dir, geo.object_bounds(), sm),
            surface: mesh_geometry(ctx, "water surface mesh", &surf, &no_albedo)?,
            quad: Geometry::fullscreen_quad(ctx)?,
            accum: Accumulator::new(ctx)?,
            scene: scene.clone(),
            bands,
            n_path,
            light,
            vols,
            programs,
            objects,
            floor,
            groups,
            targets,
        })
    }

    pub fn render(&self, ctx: &Context) -> Result<Rendered, crate::Error> {
        crate::kit::Section::render(self, ctx, &crate::kit::RenderOptions::default())
    }

    /// The illumination volumes the pipeline uses.
    pub fn volumes(&self) -> &IlluminationVolumes {
        &self.vols
    }
}

pub use dump::PLANE_TEXELS_PER_CELL;

/// Samples along a pixel's side with which the GPU's caustics are box-filtered where they are
/// compared with the reference's pixel averages (`waterlight bench`, tests): the caustic
/// network's lines are far finer than the comparison's pixels (80×60, 64×48), so fewer point
/// samples alias them (fig8a's caustic radiance against light tracing: 32% of the part at 8×8,
/// 7.1% at 16×16, 5.7% at 32×32).
pub const CAUSTIC_SUPERSAMPLING: usize = 32;
pub use passes::Parts;

impl crate::kit::Section for Underwater {
    fn check_scene(scene: &Scene) -> Result<(), crate::Error> {
        check_scene(scene)
    }
    fn new(ctx: &Context, scene: &Scene) -> Result<Underwater, crate::Error> {
        Underwater::new(ctx, scene)
    }
    fn scene(&self) -> &Scene {
        &self.scene
    }
    fn set_scene(&mut self, ctx: &Context, scene: &Scene) -> Result<(), crate::Error> {
        *self = Underwater::new(ctx, scene)?;
        Ok(())
    }
    fn draw(
        &self,
        ctx: &Context,
        _opts: &crate::kit::RenderOptions,
        timer: &mut crate::kit::Timer,
        sink: &mut dyn crate::kit::GroupSink,
    ) -> Result<(), crate::Error> {
        self.draw_parts(ctx, passes::Parts::ALL, timer, sink, &mut crate::kit::Discard)
    }
}
