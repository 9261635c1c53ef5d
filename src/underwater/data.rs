//! The data of one scene that §4's passes draw, in parts by what each depends on, so that a new
//! scene ([`crate::kit::Section::set_scene`]) rebuilds only the parts whose inputs changed:
//!
//! | part | depends on |
//! |---|---|
//! | [`Optics`] (light, band optics) | sun, sky, water, bands, bottom (rebuilt always: cheap) |
//! | [`Illumination`] (surface mesh, illumination volumes) | the surface mesh's vertices, the sun's direction and irradiance, n and c per band, the sample planes |
//! | [`Objects`] (objects and floor as GL geometry) | `objects`, `bottom`, the surface's extent |
//! | [`Group`]s' sky textures | sun, sky, bands |
//! | [`Group`]s' phase tables | water, bands |
//! | [`Targets`] | image size, `underwater.shadow_map` |
//!
//! The height field has no equality, so the surface mesh is sampled again for every scene and
//! compared bit for bit with the last one; the volumes' other inputs are compared the same way.
use glam::{Vec2, Vec3};

use super::phase_table;
use crate::gl::{Context, FloatTarget, Geometry, GlError, Texture2d, TextureFormat};
use crate::illumination::{IlluminationVolumes, SlabVertices};
use crate::kit::{band_groups, mesh_arrays_geometry, mesh_geometry, pack};
use crate::scene::geometry::SceneGeometry;
use crate::scene::lighting::Lighting;
use crate::scene::Scene;
use crate::surface::SurfaceMesh;
use crate::water_light::{path_index, BandOptics, ShadowFrame};

/// The light and the optics of every band.
pub(super) struct Optics {
    /// The sun and the sky.
    pub(super) light: Lighting,
    /// Per band of the scene.
    pub(super) bands: Vec<BandOptics>,
    /// The band-mean refractive index, for the refracted rays' directions.
    pub(super) n_path: f32,
}

impl Optics {
    pub(super) fn new(scene: &Scene) -> Optics {
        let light = Lighting::new(scene);
        let bands = BandOptics::all(scene, &light);
        Optics {
            n_path: path_index(&bands),
            light,
            bands,
        }
    }
}

/// The water surface mesh at the scene's time (`surface.*`).
pub(super) fn surface_mesh(scene: &Scene) -> Result<SurfaceMesh, crate::Error> {
    let s = &scene.surface;
    Ok(SurfaceMesh::build(
        &s.field, s.time, s.min, s.max, s.cells[0], s.cells[1],
    )?)
}

/// The sample-plane depths of a scene, metres: (k + 1) · `underwater.spacing`, k <
/// `underwater.planes`.
fn sample_planes(scene: &Scene) -> Vec<f32> {
    let u = &scene.underwater;
    (0..u.planes).map(|k| (k + 1) as f32 * u.spacing).collect()
}

/// What the illumination volumes depend on besides the surface mesh.
pub(super) struct VolumeInputs {
    sun_dir: Vec3,
    /// Sun irradiance, refractive index and beam attenuation per band.
    e: Vec<f32>,
    n: Vec<f32>,
    c: Vec<f32>,
    n_path: f32,
    planes: Vec<f32>,
}

impl VolumeInputs {
    /// The inputs for the bands `b` of `scene` and the unit direction toward the sun.
    pub(super) fn new(scene: &Scene, b: &[BandOptics], sun_dir: Vec3) -> VolumeInputs {
        VolumeInputs {
            sun_dir,
            e: b.iter().map(|b| b.e_sun).collect(),
            n: b.iter().map(|b| b.n).collect(),
            c: b.iter().map(|b| b.c).collect(),
            n_path: path_index(b),
            planes: sample_planes(scene),
        }
    }

    /// The volumes under `mesh`.
    pub(super) fn build(&self, mesh: &SurfaceMesh) -> IlluminationVolumes {
        IlluminationVolumes::build(mesh, self.sun_dir, &self.e, self.n_path, &self.n, &self.c, &self.planes)
    }

    /// Every input, bit for bit.
    fn bits(&self) -> Vec<u32> {
        let scalars = self.sun_dir.to_array().into_iter().chain([self.n_path]);
        let lists = [&self.e, &self.n, &self.c, &self.planes];
        // The lengths too, so that lists of other lengths never compare equal.
        let lens = lists.iter().map(|l| l.len() as u32);
        let values = scalars.chain(lists.iter().flat_map(|l| l.iter().copied()));
        lens.chain(values.map(f32::to_bits)).collect()
    }
}

/// Whether two meshes are the same bit for bit.
fn same_mesh(a: &SurfaceMesh, b: &SurfaceMesh) -> bool {
    let bits = |v: &[Vec3]| {
        v.iter()
            .flat_map(|p| p.to_array().map(f32::to_bits))
            .collect::<Vec<_>>()
    };
    let corners = |m: &SurfaceMesh| [m.min, m.max].map(|c: Vec2| c.to_array().map(f32::to_bits));
    (a.cells_x, a.cells_y) == (b.cells_x, b.cells_y)
        && corners(a) == corners(b)
        && a.indices == b.indices
        && bits(&a.positions) == bits(&b.positions)
        && bits(&a.normals) == bits(&b.normals)
}

/// The water surface and the illumination volumes under it, with their vertex arrays.
pub(super) struct Illumination {
    mesh: SurfaceMesh,
    inputs: VolumeInputs,
    /// The illumination volumes under the mesh, cut by the sample planes.
    pub(super) vols: IlluminationVolumes,
    /// Every sub-volume vertex ([`IlluminationVolumes::slab_vertices`]).
    pub(super) verts: SlabVertices,
    /// The surface mesh as GL geometry, for the surface seen from below.
    pub(super) surface: Geometry,
}

impl Illumination {
    fn new(ctx: &Context, mesh: SurfaceMesh, inputs: VolumeInputs) -> Result<Illumination, GlError> {
        let vols = inputs.build(&mesh);
        let no_albedo = vec![0.0; mesh.positions.len()];
        let surface = mesh_arrays_geometry(
            ctx,
            "water surface mesh",
            &mesh.positions,
            &mesh.normals,
            &mesh.indices,
            &no_albedo,
        )?;
        Ok(Illumination {
            verts: vols.slab_vertices(),
            vols,
            surface,
            mesh,
            inputs,
        })
    }

    /// The mean refracted sun direction over the surface's vertices.
    fn mean_direction(&self) -> Vec3 {
        let v: Vec3 = (0..self.mesh.positions.len()).map(|v| self.vols.ray_direction(v)).sum();
        v.normalize_or(Vec3::NEG_Z)
    }
}

/// The objects and the floor as GL geometry (position, normal, albedo; the floor's albedo −1:
/// the band's from the uniforms).
pub(super) struct Objects {
    /// Every object, merged (None without objects).
    pub(super) objects: Option<Geometry>,
    /// The floor grid (None without a floor).
    pub(super) floor: Option<Geometry>,
    /// The objects' bounds, metres (None without objects).
    bounds: Option<(Vec3, Vec3)>,
}

impl Objects {
    fn new(ctx: &Context, scene: &Scene) -> Result<Objects, crate::Error> {
        let geo = SceneGeometry::build(scene)?;
        let objects = match geo.objects.triangle_count() {
            0 => None,
            _ => Some(mesh_geometry(ctx, "objects", &geo.objects, &geo.object_albedo)?),
        };
        let floor = match &geo.floor {
            Some(f) => Some(mesh_geometry(ctx, "floor", f, &vec![-1.0; f.positions.len()])?),
            None => None,
        };
        Ok(Objects {
            objects,
            floor,
            bounds: geo.object_bounds(),
        })
    }

    /// Whether the objects or the floor differ between the scenes.
    fn changed(old: &Scene, new: &Scene) -> bool {
        let extent = |s: &Scene| (s.surface.min, s.surface.max);
        old.objects != new.objects || old.bottom != new.bottom || extent(old) != extent(new)
    }
}

/// Per band group: the sky, the phase table and the 4-band values of the uniforms.
pub(super) struct Group {
    /// The lat-long sky texture (`kit::sky_texture`).
    pub(super) sky: Texture2d,
    /// β(α) of the group's bands ([`phase_table`]), for the shafts' per-fragment phase.
    pub(super) phase: Texture2d,
    /// Refractive index.
    pub(super) n: [f32; 4],
    /// Beam attenuation c, m⁻¹.
    pub(super) c: [f32; 4],
    /// Diffuse attenuation of the ambient light K, m⁻¹.
    pub(super) k_d: [f32; 4],
    /// Radiance inside the sun's disc, W m⁻² sr⁻¹ nm⁻¹.
    pub(super) sun_radiance: [f32; 4],
    /// Ambient irradiance just below the surface E_a0, W m⁻² nm⁻¹.
    pub(super) ambient0: [f32; 4],
    /// The water colour L_w seen from the eye, W m⁻² sr⁻¹ nm⁻¹.
    pub(super) water_colour: [f32; 4],
    /// The floor's albedo.
    pub(super) floor_albedo: [f32; 4],
}

fn sky_texture(ctx: &Context, optics: &Optics, lambdas: &[f32; 4]) -> Result<Texture2d, GlError> {
    crate::kit::sky_texture(ctx, &optics.light, lambdas)
}

fn phase_texture(ctx: &Context, optics: &Optics, g: usize) -> Result<Texture2d, GlError> {
    let sampling = crate::gl::objects::Sampling {
        linear: true,
        repeat_s: false,
    };
    let table = phase_table::PhaseTable::new(&optics.bands, g);
    Texture2d::new(
        ctx,
        phase_table::TEXELS,
        1,
        TextureFormat::Rgba32f,
        sampling,
        Some(&table.rgba),
    )
}

impl Group {
    fn new(ctx: &Context, scene: &Scene, optics: &Optics, g: usize, lambdas: &[f32; 4]) -> Result<Group, GlError> {
        let mut group = Group {
            sky: sky_texture(ctx, optics, lambdas)?,
            phase: phase_texture(ctx, optics, g)?,
            n: [0.0; 4],
            c: [0.0; 4],
            k_d: [0.0; 4],
            sun_radiance: [0.0; 4],
            ambient0: [0.0; 4],
            water_colour: [0.0; 4],
            floor_albedo: [0.0; 4],
        };
        group.set_values(scene, optics, g);
        Ok(group)
    }

    /// The 4-band values of group `g`.
    fn set_values(&mut self, scene: &Scene, optics: &Optics, g: usize) {
        let (bands, light) = (&optics.bands, &optics.light);
        let z_eye = scene.camera.position.z;
        self.n = pack(bands, g, |b| b.n);
        self.c = pack(bands, g, |b| b.c);
        self.k_d = pack(bands, g, |b| b.k_d);
        self.sun_radiance = pack(bands, g, |b| light.sun_radiance(b.lambda));
        self.ambient0 = pack(bands, g, |b| b.e_amb0);
        self.water_colour = pack(bands, g, |b| b.water_colour(z_eye));
        self.floor_albedo = pack(bands, g, |b| b.floor_albedo);
    }
}

/// The passes' render targets.
pub(super) struct Targets {
    /// Light-space depth of the objects (R32F, `underwater.shadow_map`² texels).
    pub(super) shadow: FloatTarget,
    /// Per pixel the normal facing the eye (xyz) and the distance along the viewing ray (w,
    /// metres; 0: no object or floor).
    pub(super) gbuffer: FloatTarget,
    /// Albedo per band of the objects and floor.
    pub(super) albedo: FloatTarget,
    /// The caustic irradiance on the objects and floor, W m⁻² nm⁻¹.
    pub(super) irradiance: FloatTarget,
    /// The light shafts' radiance, W m⁻² sr⁻¹ nm⁻¹.
    pub(super) shafts: FloatTarget,
    /// The image's radiance, W m⁻² sr⁻¹ nm⁻¹.
    pub(super) radiance: FloatTarget,
}

impl Targets {
    fn new(ctx: &Context, scene: &Scene) -> Result<Targets, GlError> {
        let sm = scene.underwater.shadow_map;
        let (w, h) = (scene.image.width, scene.image.height);
        Ok(Targets {
            shadow: FloatTarget::red(ctx, "shadow map", sm, sm)?,
            gbuffer: FloatTarget::new(ctx, "G-buffer (normal, distance)", w, h)?,
            albedo: FloatTarget::new(ctx, "G-buffer (albedo)", w, h)?,
            irradiance: FloatTarget::new(ctx, "caustic irradiance", w, h)?,
            shafts: FloatTarget::new(ctx, "light shafts", w, h)?,
            radiance: FloatTarget::new(ctx, "radiance", w, h)?,
        })
    }

    fn changed(old: &Scene, new: &Scene) -> bool {
        let size = |s: &Scene| (s.image.width, s.image.height, s.underwater.shadow_map);
        size(old) != size(new)
    }
}

/// Everything the passes draw of one scene.
pub(super) struct SceneData {
    pub(super) optics: Optics,
    pub(super) illumination: Illumination,
    pub(super) objects: Objects,
    pub(super) groups: Vec<Group>,
    /// The shadow map's frame: along the mean refracted sun direction, around the objects.
    pub(super) shadow_frame: ShadowFrame,
    pub(super) targets: Targets,
}

impl SceneData {
    pub(super) fn new(ctx: &Context, scene: &Scene) -> Result<SceneData, crate::Error> {
        let optics = Optics::new(scene);
        let inputs = VolumeInputs::new(scene, &optics.bands, optics.light.sun_dir);
        let illumination = Illumination::new(ctx, surface_mesh(scene)?, inputs)?;
        let objects = Objects::new(ctx, scene)?;
        let groups = band_groups(&scene.bands)
            .iter()
            .enumerate()
            .map(|(g, lambdas)| Group::new(ctx, scene, &optics, g, lambdas))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(SceneData {
            shadow_frame: shadow_frame(scene, &illumination, &objects),
            targets: Targets::new(ctx, scene)?,
            optics,
            illumination,
            objects,
            groups,
        })
    }

    /// Takes `new` in place of `old`, rebuilding the parts whose inputs changed (module docs).
    /// On an error the data is left partly updated.
    pub(super) fn update(&mut self, ctx: &Context, old: &Scene, new: &Scene) -> Result<(), crate::Error> {
        self.optics = Optics::new(new);
        let mesh = surface_mesh(new)?;
        let inputs = VolumeInputs::new(new, &self.optics.bands, self.optics.light.sun_dir);
        if !same_mesh(&mesh, &self.illumination.mesh) || inputs.bits() != self.illumination.inputs.bits() {
            self.illumination = Illumination::new(ctx, mesh, inputs)?;
        }
        if Objects::changed(old, new) {
            self.objects = Objects::new(ctx, new)?;
        }
        self.update_groups(ctx, old, new)?;
        self.shadow_frame = shadow_frame(new, &self.illumination, &self.objects);
        if Targets::changed(old, new) {
            self.targets = Targets::new(ctx, new)?;
        }
        Ok(())
    }

    /// The groups' textures where their inputs changed, and their values.
    fn update_groups(&mut self, ctx: &Context, old: &Scene, new: &Scene) -> Result<(), GlError> {
        let lambdas = band_groups(&new.bands);
        if old.bands != new.bands {
            self.groups = (lambdas.iter().enumerate())
                .map(|(g, l)| Group::new(ctx, new, &self.optics, g, l))
                .collect::<Result<Vec<_>, _>>()?;
            return Ok(());
        }
        let sky = (&old.sun, &old.sky) != (&new.sun, &new.sky);
        let phase = old.water != new.water;
        for (g, group) in self.groups.iter_mut().enumerate() {
            if sky {
                group.sky = sky_texture(ctx, &self.optics, &lambdas[g])?;
            }
            if phase {
                group.phase = phase_texture(ctx, &self.optics, g)?;
            }
            group.set_values(new, &self.optics, g);
        }
        Ok(())
    }
}

fn shadow_frame(scene: &Scene, illumination: &Illumination, objects: &Objects) -> ShadowFrame {
    ShadowFrame::new(
        illumination.mean_direction(),
        objects.bounds,
        scene.underwater.shadow_map,
    )
}
