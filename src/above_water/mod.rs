//! The foundation scene (preset `surface`): the sea seen from above — sun and sky reflected at
//! the wavy surface with unpolarised Fresnel reflectance, and the refracted view of a flat
//! Lambertian bottom with Beer–Lambert attenuation along the refracted path ([`physics`] has
//! the equations). The thesis sections add to this: §3 the light scattered in the water, §4/§5
//! the shafts and caustics.
//!
//! Per group of four wavelength bands, two passes of one program (`shade`): `sea beyond the
//! mesh + sky`, then `surface mesh`. The program has no compile-time sizes:
//! [`Section::set_scene`] keeps it, uploads the surface mesh again only where its vertices
//! changed (the height field is sampled again and compared bit for bit), the sky textures
//! only where the sun, the sky or the bands changed, and the target only for a new size.
pub mod physics;
mod shade;

use crate::gl::{Context, FloatTarget, Geometry, GlError, Primitive, Texture2d};
use crate::kit::{band_groups, pack, GroupSink, RenderOptions, Rendered, Section, SurfaceLight, Timer};
use crate::scene::lighting::Lighting;
use crate::scene::{Bottom, BottomPattern, Scene};
use crate::surface::SurfaceMesh;
use physics::{path_index, BandOptics};
use shade::{Shade, ShadeUniforms};

/// Per band group: the sky texture and the 4-band values of the uniforms.
struct Group {
    sky: Texture2d,
    /// Refractive index.
    n: [f32; 4],
    /// Beam attenuation c, m⁻¹.
    c: [f32; 4],
    /// Radiance inside the sun's disc, W m⁻² sr⁻¹ nm⁻¹.
    sun: [f32; 4],
    /// Solar irradiance, W m⁻² nm⁻¹.
    sun_e: [f32; 4],
    /// Lambertian bottom radiance, W m⁻² sr⁻¹ nm⁻¹.
    bottom: [f32; 4],
}

impl Group {
    /// The 4-band values of group `g` of `bands`; the last group is padded by repeating the last
    /// band (as `band_groups` pads the wavelengths), so the padded channels stay finite.
    fn set_values(&mut self, bands: &[BandOptics], g: usize) {
        let padded: Vec<BandOptics> = (0..bands.len().div_ceil(4) * 4)
            .map(|i| bands[i.min(bands.len() - 1)])
            .collect();
        self.n = pack(&padded, g, |b| b.n);
        self.c = pack(&padded, g, |b| b.c);
        self.sun = pack(&padded, g, |b| b.sun_radiance);
        self.sun_e = pack(&padded, g, |b| b.sun_irradiance);
        self.bottom = pack(&padded, g, |b| b.bottom_radiance);
    }
}

/// The surface mesh as GL geometry: position (location 0), normal (1).
fn mesh_geometry(ctx: &Context, mesh: &SurfaceMesh) -> Result<Geometry, GlError> {
    let pos: Vec<f32> = mesh.positions.iter().flat_map(|p| p.to_array()).collect();
    let nrm: Vec<f32> = mesh.normals.iter().flat_map(|p| p.to_array()).collect();
    Geometry::new(
        ctx,
        "water surface mesh",
        Primitive::Triangles,
        &[(0, 3, &pos), (1, 3, &nrm)],
        Some(&mesh.indices),
    )
}

/// Whether two meshes have the same vertices and triangles, bit for bit.
fn same_mesh(a: &SurfaceMesh, b: &SurfaceMesh) -> bool {
    let bits = |v: &[glam::Vec3]| {
        v.iter()
            .flat_map(|p| p.to_array().map(f32::to_bits))
            .collect::<Vec<_>>()
    };
    a.indices == b.indices && bits(&a.positions) == bits(&b.positions) && bits(&a.normals) == bits(&b.normals)
}

/// The foundation pipeline: its program and the data of the scene it renders.
pub struct AboveWater {
    shade: Shade,
    /// The surface mesh at the scene's time, and as GL geometry.
    surface: SurfaceMesh,
    mesh: Geometry,
    target: FloatTarget,
    groups: Vec<Group>,
    scene: Scene,
    n_path: f32,
    light: Lighting,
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

/// The surface mesh of a scene at its time.
fn surface_mesh(scene: &Scene) -> Result<SurfaceMesh, crate::Error> {
    let s = &scene.surface;
    Ok(SurfaceMesh::build(
        &s.field, s.time, s.min, s.max, s.cells[0], s.cells[1],
    )?)
}

fn new_groups(ctx: &Context, scene: &Scene, light: &Lighting, bands: &[BandOptics]) -> Result<Vec<Group>, GlError> {
    let mut groups = Vec::new();
    for (g, lambdas) in band_groups(&scene.bands).iter().enumerate() {
        let mut group = Group {
            sky: crate::kit::sky_texture(ctx, light, lambdas)?,
            n: [0.0; 4],
            c: [0.0; 4],
            sun: [0.0; 4],
            sun_e: [0.0; 4],
            bottom: [0.0; 4],
        };
        group.set_values(bands, g);
        groups.push(group);
    }
    Ok(groups)
}

impl AboveWater {
    /// The scene this pipeline renders.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// Compiles the program and builds the scene's data (`check_scene` first).
    pub fn new(ctx: &Context, scene: &Scene) -> Result<AboveWater, crate::Error> {
        check_scene(scene)?;
        let surface = surface_mesh(scene)?;
        let light = Lighting::new(scene);
        let bands = BandOptics::all(scene, &light);
        Ok(AboveWater {
            shade: Shade::new(ctx)?,
            mesh: mesh_geometry(ctx, &surface)?,
            surface,
            target: FloatTarget::new(ctx, "radiance", scene.image.width, scene.image.height)?,
            groups: new_groups(ctx, scene, &light, &bands)?,
            scene: scene.clone(),
            n_path: path_index(&bands),
            light,
        })
    }

    /// Takes `scene`, keeping the program and what does not depend on what changed (module
    /// docs). On an error the pipeline is left partly updated: build a new one.
    fn update(&mut self, ctx: &Context, scene: &Scene) -> Result<(), crate::Error> {
        check_scene(scene)?;
        let surface = surface_mesh(scene)?;
        if !same_mesh(&surface, &self.surface) {
            self.mesh = mesh_geometry(ctx, &surface)?;
            self.surface = surface;
        }
        let old = &self.scene;
        self.light = Lighting::new(scene);
        let bands = BandOptics::all(scene, &self.light);
        if (&old.sun, &old.sky, &old.bands) != (&scene.sun, &scene.sky, &scene.bands) {
            self.groups = new_groups(ctx, scene, &self.light, &bands)?;
        } else {
            for (g, group) in self.groups.iter_mut().enumerate() {
                group.set_values(&bands, g);
            }
        }
        if (old.image.width, old.image.height) != (scene.image.width, scene.image.height) {
            self.target = FloatTarget::new(ctx, "radiance", scene.image.width, scene.image.height)?;
        }
        self.n_path = path_index(&bands);
        self.scene = scene.clone();
        Ok(())
    }

    /// Draws the frame, handing each band group's radiance to `sink` ([`Section::draw`]).
    pub fn draw(&self, ctx: &Context, timer: &mut Timer, sink: &mut dyn GroupSink) -> Result<(), crate::Error> {
        let sc = &self.scene;
        let (w, h) = (sc.image.width, sc.image.height);
        let aspect = w as f32 / h as f32;
        let f = sc.camera.frame(aspect);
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
            let mut u = ShadeUniforms {
                camera: crate::kit::Camera::new(&f, w, h),
                light: surface.typed(&self.light, sc.surface.slope_variance),
                view_projection: sc.camera.view_projection(aspect),
                from_mesh: 0,
                n_path: self.n_path,
                attenuation: g.c,
                bottom_radiance: g.bottom,
                bottom_depth: depth,
                bottom_pattern: pattern,
            };
            timer.time(ctx, "sea beyond the mesh + sky", || {
                self.shade.beyond_mesh(ctx, &self.target, &mut u)
            })?;
            timer.time(ctx, "surface mesh", || {
                self.shade.mesh(ctx, &self.target, &self.mesh, &mut u)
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
        self.update(ctx, scene)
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
