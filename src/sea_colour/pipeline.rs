//! The §3 GPU pipeline: building the tables, textures, programs and targets (per frame: `frame.rs`).
use glam::{Vec2, Vec3};

use super::directions::Directions;
use super::model::{water_lights, Bathymetry, WaterLight};
use super::tables::{
    beam_texture, cap_radius, cell_vsf_table, floor_table, l1_table, vsf_table, FloorTable, PEAK_CONE, VSF_ENTRIES,
};
use crate::above_water::physics::{path_index, BandOptics};
use crate::gl::objects::Sampling;
use crate::gl::*;
use crate::kit::{band_groups, CAMERA_UNIFORMS, SURFACE_LIGHT_UNIFORMS};
use crate::optics::water::Iop;
use crate::scene::lighting::Lighting;
use crate::scene::Scene;
use crate::surface::SurfaceMesh;

use super::present::FLOOR_UNIFORMS;
pub use super::scattering::Scattering;

/// Grid of view directions over which the VSF map's cell integrals are tabulated.
pub(super) const CELL_VSF_GRID: usize = 24;

pub(super) struct Group {
    pub(super) sky: Texture2d,
    pub(super) vsf: Texture2d,
    pub(super) cell_vsf: Texture2d,
    pub(super) peak_b: [f32; 4],
    pub(super) beams: Texture2d,
    pub(super) l1: Texture2d,
    pub(super) n: [f32; 4],
    pub(super) c: [f32; 4],
    pub(super) sun: [f32; 4],
    pub(super) sun_e: [f32; 4],
    pub(super) albedo: [f32; 4],
}

pub struct SeaColour {
    pub(super) scene: Scene,
    pub(super) mesh: SurfaceMesh,
    pub(super) light: Lighting,
    pub(super) n_path: f32,
    pub(super) bathy: Bathymetry,
    pub(super) beams: Vec<WaterLight>,
    pub(super) dirs: Directions,
    pub(super) floor: FloorTable,
    pub(super) groups: Vec<Group>,
    pub(super) grid: [usize; 2],
    pub(super) tiles: [usize; 2],
    pub(super) l1_scale: f32,
    /// The sample planes' spacing in use, metres ([`plane_spacing`]).
    pub(super) spacing: f32,
    // GL objects
    pub(super) single_prog: RawProgram,
    pub(super) second_prog: RawProgram,
    pub(super) atten_prog: RawProgram,
    pub(super) image_prog: RawProgram,
    pub(super) integrate_prog: RawProgram,
    pub(super) peak_prog: RawProgram,
    pub(super) integrated: FloatTarget,
    pub(super) corner: Geometry,
    pub(super) surface: Geometry,
    pub(super) quad: Geometry,
    pub(super) directions_uniform: Vec<[f32; 4]>,
    pub(super) floor_tex: Texture2d,
    /// The height map's depths (R32F, linear), 1×1 for other floors.
    pub(super) floor_map: Texture2d,
    pub(super) floor_map_size: [f32; 2],
    pub(super) single_atlas: FloatTarget,
    pub(super) double_atlas: FloatTarget,
    pub(super) atten_atlas: FloatTarget,
    pub(super) image: FloatTarget,
    pub(super) accum: Accumulator,
    /// Time spent building the tables (CPU), ms.
    pub precompute_ms: f64,
}

fn pack(v: &[f32], g: usize) -> [f32; 4] {
    [0, 1, 2, 3].map(|k| v[(g * 4 + k).min(v.len() - 1)])
}

pub(super) fn rgba(ctx: &Context, w: usize, h: usize, linear: bool, data: &[f32]) -> Result<Texture2d, GlError> {
    Texture2d::new(
        ctx,
        w,
        h,
        TextureFormat::Rgba32f,
        Sampling {
            linear,
            repeat_s: false,
        },
        Some(data),
    )
}

/// What §3 (and its reference) can render, before any GL: a camera above the water, at most
/// 256 sample directions (a uniform array), a surface grid the maps' stride divides.
pub fn check_scene(scene: &Scene) -> Result<(), crate::Error> {
    if scene.camera.position.z <= 0.0 {
        return Err(crate::Error::Unsupported(format!(
            "scene `{}`: the sea-colour view (§3) is seen from above: camera.position z must be > 0",
            scene.name
        )));
    }
    let p = &scene.sea_colour;
    let nd = p.n_theta * p.n_phi;
    if nd > 256 {
        return Err(crate::Error::Unsupported(format!(
            "scene `{}`: sea_colour.n_theta × n_phi = {nd} must be ≤ 256 (the directions are a uniform array)",
            scene.name
        )));
    }
    let (cells, stride) = (scene.surface.cells, p.map_stride);
    if cells[0] % stride != 0 || cells[1] % stride != 0 {
        return Err(crate::Error::Unsupported(format!(
            "scene `{}`: surface.cells {cells:?} must be multiples of sea_colour.map_stride = {stride}",
            scene.name
        )));
    }
    Ok(())
}

impl SeaColour {
    /// The scene this pipeline renders.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    pub fn new(ctx: &Context, scene: &Scene) -> Result<SeaColour, crate::Error> {
        let t0 = std::time::Instant::now();
        check_scene(scene)?;
        let p = &scene.sea_colour;
        let s = &scene.surface;
        let mesh = SurfaceMesh::build(&s.field, s.time, s.min, s.max, s.cells[0], s.cells[1])?;
        let light = Lighting::new(scene);
        let optics = BandOptics::all(scene, &light);
        let n_path = path_index(&optics);
        let beams = water_lights(scene, &light, n_path, p.sky_theta, p.sky_phi);
        let bathy = Bathymetry::from_scene(&scene.bottom);
        let axis = beams.iter().find(|b| b.is_sun).map(|b| b.dir).unwrap_or(Vec3::NEG_Z);
        let mid = scene.bands.centres[scene.bands.len() / 2];
        let dirs = Directions::new(axis, &scene.water.model.iop(mid), p.n_theta, p.n_phi);
        let nd = dirs.len();
        let c_min = optics.iter().map(|o| o.c).fold(f32::INFINITY, f32::min).max(1e-4);
        let spacing = plane_spacing(p.spacing, c_min);
        let depths: Vec<f32> = (0..p.planes).map(|k| (k as f32 + 0.5) * spacing).collect();
        let max_tex = ctx.info().max_texture_size as usize;
        if p.planes * nd > max_tex || p.table_grid * p.table_grid > max_tex {
            return Err(crate::Error::Unsupported(format!(
                "scene `{}`: sea_colour.planes × n_theta × n_phi = {} and table_grid² = {} must each be ≤ {max_tex} (GL_MAX_TEXTURE_SIZE)",
                scene.name,
                p.planes * nd,
                p.table_grid * p.table_grid
            )));
        }
        // The distance table covers the mesh extent widened by how far a refracted ray can
        // drift sideways down to the deepest plane (tan 48.6° < 1.14).
        let margin = 1.2 * depths[depths.len() - 1];
        let floor = floor_table(
            &bathy,
            &dirs,
            &depths,
            p.table_grid,
            s.min - Vec2::splat(margin),
            s.max + Vec2::splat(margin),
        );
        let l1_scale = 1.0 / c_min;
        // The maps live on every `map_stride`-th vertex of the surface grid.
        let stride = p.map_stride;
        let grid = [s.cells[0] / stride + 1, s.cells[1] / stride + 1];
        let tx = (p.planes as f32).sqrt().ceil() as usize;
        let tiles = [tx, p.planes.div_ceil(tx)];
        let mut groups = Vec::new();
        let nb = scene.bands.len();
        for (g, lambdas) in band_groups(&scene.bands).iter().enumerate() {
            let iops: [Iop; 4] = lambdas.map(|l| scene.water.model.iop(l));
            let sky = crate::kit::sky_texture(ctx, &light, lambdas)?;
            let l1 = l1_table(&dirs, &beams, &iops, g, &depths, p.table_lengths, l1_scale);
            let albedo = match scene.bottom.material() {
                Some((a, _)) => lambdas.map(|l| a.at(l)),
                None => [0.0; 4],
            };
            groups.push(Group {
                sky,
                vsf: rgba(ctx, VSF_ENTRIES, 1, true, &vsf_table(&iops))?,
                peak_b: [0, 1, 2, 3].map(|b| Directions::peak_scattering(&iops[b], PEAK_CONE)),
                cell_vsf: rgba(
                    ctx,
                    CELL_VSF_GRID,
                    CELL_VSF_GRID * nd,
                    true,
                    &cell_vsf_table(&dirs, &iops, CELL_VSF_GRID),
                )?,
                beams: rgba(ctx, beams.len().max(1), 2, false, &beam_texture(&beams, g, nb))?,
                l1: rgba(ctx, p.table_lengths, p.planes * nd, true, &l1)?,
                n: pack(&optics.iter().map(|o| o.n).collect::<Vec<_>>(), g),
                c: pack(&optics.iter().map(|o| o.c).collect::<Vec<_>>(), g),
                sun: pack(&optics.iter().map(|o| o.sun_radiance).collect::<Vec<_>>(), g),
                sun_e: pack(&optics.iter().map(|o| o.sun_irradiance).collect::<Vec<_>>(), g),
                albedo,
            });
        }
        let dir_data: Vec<f32> = dirs
            .dirs
            .iter()
            .zip(&dirs.solid_angle)
            .flat_map(|(d, &o)| [d.x, d.y, d.z, cap_radius(o)])
            .collect();
        let directions_uniform: Vec<[f32; 4]> = dir_data.chunks(4).map(|c| [c[0], c[1], c[2], c[3]]).collect();
        let floor_tex = Texture2d::new(
            ctx,
            floor.g * floor.g,
            p.planes * nd,
            TextureFormat::R32f,
            Sampling {
                linear: false,
                repeat_s: false,
            },
            Some(&floor.data),
        )?;
        let precompute_ms = t0.elapsed().as_secs_f64() * 1e3;

        let map_uniforms = [
            ("tiles", UniformKind::IVec2),
            ("grid", UniformKind::IVec2),
            ("per_tile", UniformKind::Int),
            ("sample_origin", UniformKind::Sampler2d),
            ("sample_dir", UniformKind::Sampler2d),
            ("plane_spacing", UniformKind::Float),
            ("vsf_table", UniformKind::Sampler2d),
            ("vsf_size", UniformKind::Vec4),
        ];
        let with = |extra: &[(&'static str, UniformKind)]| -> Vec<(&'static str, UniformKind)> {
            map_uniforms.iter().chain(extra).copied().collect()
        };
        let maps_lib = [crate::glsl!("sea_colour/maps.glsl")];
        let vs = || crate::glsl!("sea_colour/atlas.vert");
        let single_prog = RawProgram::new(
            ctx,
            vs(),
            crate::glsl!("sea_colour/single.frag").with_libraries(&maps_lib),
            &with(&[
                ("beams", UniformKind::Sampler2d),
                ("beam_count", UniformKind::Int),
                ("attenuation", UniformKind::Vec4),
            ]),
        )?;
        let second_prog = RawProgram::new(
            ctx,
            crate::glsl!("sea_colour/second.vert").define("N_DIRECTIONS", nd),
            crate::glsl!("sea_colour/second.frag").with_libraries(&maps_lib),
            &[
                ("tiles", UniformKind::IVec2),
                ("grid", UniformKind::IVec2),
                ("per_tile", UniformKind::Int),
                ("sample_origin", UniformKind::Sampler2d),
                ("sample_dir", UniformKind::Sampler2d),
                ("plane_spacing", UniformKind::Float),
                ("tile_by_direction", UniformKind::Int),
                ("fixed_plane", UniformKind::Int),
                ("mode", UniformKind::Int),
                ("directions", UniformKind::Vec4Array(nd)),
                ("flat_floor", UniformKind::Vec2),
                ("cell_vsf", UniformKind::Sampler2d),
                ("cell_vsf_size", UniformKind::Vec2),
                ("l1_table", UniformKind::Sampler2d),
                ("l1_size", UniformKind::Vec4),
                ("floor_table", UniformKind::Sampler2d),
                ("floor_grid", UniformKind::Vec4),
                ("floor_extent", UniformKind::Vec4),
            ],
        )?;
        let atten_prog = RawProgram::new(
            ctx,
            vs(),
            crate::glsl!("sea_colour/attenuation.frag").with_libraries(&maps_lib),
            &with(&[
                ("plane_count", UniformKind::Int),
                ("attenuation", UniformKind::Vec4),
                ("source_decay", UniformKind::Float),
            ])
            .into_iter()
            .filter(|(n, _)| !n.starts_with("vsf_"))
            .collect::<Vec<_>>(),
        )?;
        let peak_prog = RawProgram::new(
            ctx,
            vs(),
            crate::glsl!("sea_colour/peak.frag").with_libraries(&[maps_lib[0], crate::glsl!("sea_colour/floor.glsl")]),
            &with(&[
                ("beams", UniformKind::Sampler2d),
                ("beam_count", UniformKind::Int),
                ("attenuation", UniformKind::Vec4),
                ("peak_b", UniformKind::Vec4),
            ])
            .into_iter()
            .chain(FLOOR_UNIFORMS)
            .collect::<Vec<_>>(),
        )?;
        let image_prog = RawProgram::new(
            ctx,
            crate::glsl!("sea_colour/image.vert"),
            crate::glsl!("sea_colour/image.frag").with_libraries(&[
                crate::glsl!("common/camera.glsl"),
                crate::glsl!("common/surface_light.glsl"),
                crate::glsl!("sea_colour/floor.glsl"),
            ]),
            &[
                &IMAGE_UNIFORMS[..],
                &CAMERA_UNIFORMS,
                &SURFACE_LIGHT_UNIFORMS,
                &FLOOR_UNIFORMS,
            ]
            .concat(),
        )?;
        let integrate_prog = RawProgram::new(
            ctx,
            vs(),
            crate::glsl!("sea_colour/integrate.frag"),
            &[
                ("tiles", UniformKind::IVec2),
                ("grid", UniformKind::IVec2),
                ("per_tile", UniformKind::Int),
                ("atlas_tiles", UniformKind::IVec2),
                ("single_maps", UniformKind::Sampler2d),
                ("double_maps", UniformKind::Sampler2d),
                ("order_weights", UniformKind::Vec2),
            ],
        )?;
        let pos: Vec<f32> = mesh.positions.iter().flat_map(|p| p.to_array()).collect();
        let nrm: Vec<f32> = mesh.normals.iter().flat_map(|p| p.to_array()).collect();
        let inv = 1.0 / stride as f32;
        let uv: Vec<f32> = (0..=s.cells[1])
            .flat_map(|j| (0..=s.cells[0]).flat_map(move |i| [i as f32 * inv, j as f32 * inv]))
            .collect();
        let surface = Geometry::new(
            ctx,
            "water surface mesh",
            Primitive::Triangles,
            &[(0, 3, &pos), (1, 3, &nrm), (2, 2, &uv)],
            Some(&mesh.indices),
        )?;
        let corner = Geometry::new(
            ctx,
            "map tile quad",
            Primitive::Triangles,
            &[(0, 2, &[0., 0., 1., 0., 1., 1., 0., 0., 1., 1., 0., 1.])],
            None,
        )?;
        let (aw, ah) = (tiles[0] * grid[0], tiles[1] * grid[1]);
        let (floor_map, floor_map_size) = match &bathy {
            Bathymetry::Grid(g) => (
                Texture2d::new(
                    ctx,
                    g.nx,
                    g.ny,
                    TextureFormat::R32f,
                    Sampling {
                        linear: true,
                        repeat_s: false,
                    },
                    Some(&g.depths),
                )?,
                [g.nx as f32, g.ny as f32],
            ),
            _ => (
                Texture2d::new(
                    ctx,
                    1,
                    1,
                    TextureFormat::R32f,
                    Sampling {
                        linear: false,
                        repeat_s: false,
                    },
                    Some(&[0.0]),
                )?,
                [1.0, 1.0],
            ),
        };
        Ok(SeaColour {
            single_atlas: FloatTarget::new(ctx, "single-scattering maps (atlas of sample planes)", aw, ah)?,
            double_atlas: FloatTarget::new(ctx, "scattering maps, Eq. (1) accumulation (atlas)", aw, ah)?,
            atten_atlas: FloatTarget::new(ctx, "attenuation maps (atlas)", aw, ah)?,
            image: FloatTarget::new(ctx, "radiance", scene.image.width, scene.image.height)?,
            integrated: FloatTarget::new(ctx, "integrated scattering map (surface grid)", grid[0], grid[1])?,
            integrate_prog,
            peak_prog,
            accum: Accumulator::new(ctx)?,
            quad: Geometry::fullscreen_quad(ctx)?,
            scene: scene.clone(),
            mesh,
            light,
            n_path,
            bathy,
            beams,
            dirs,
            floor,
            groups,
            grid,
            tiles,
            l1_scale,
            spacing,
            single_prog,
            second_prog,
            atten_prog,
            image_prog,
            corner,
            surface,
            directions_uniform,
            floor_tex,
            floor_map,
            floor_map_size,
            precompute_ms,
        })
    }

    pub fn directions(&self) -> &Directions {
        &self.dirs
    }

    /// The sample planes' spacing in use, metres: `sea_colour.spacing`, or less in turbid
    /// water ([`plane_spacing`]).
    pub fn spacing(&self) -> f32 {
        self.spacing
    }
}

/// The largest optical thickness c_min Δz of one sample plane's slab of water.
///
/// Each plane stands for a slab of the view ray, and the attenuation map integrates the slab
/// assuming the light scattered inside it falls off with depth as the sun's beam does
/// (`attenuation.frag`). That holds for single scattering of the sun, not for the sky's beams
/// nor for the second order (which rises from the surface, z ln z, and falls off more slowly
/// than the sun's beam), and the error grows with the slab's optical thickness: light
/// scattered in water with c = 10 m⁻¹ dies within 0.3 m, inside one 2 m slab. Measured on a
/// flat sea, custom water (c = 2.05 m⁻¹, Petzold, fig3a's sun and sky, 4 × 8 directions),
/// second order vs the reference: c Δz = 0.05 +1.1%, 0.1 +1.3%, 0.2 +2.0%, 0.4 +4.7% (the
/// floor of ~1% is the direction grid's).
pub const MAX_SLAB_OPTICAL_DEPTH: f32 = 0.1;

/// The sample planes' spacing: `sea_colour.spacing`, reduced where the clearest band's slab
/// would be optically thicker than [`MAX_SLAB_OPTICAL_DEPTH`]. The planes then span
/// K × 0.1 optical depths of that band or more (24 planes: 2.4, where the light scattered
/// toward the eye has fallen to e^{−2.4 (1 + μ_v/μ_s)} < 1%); the deepest plane's slab runs on
/// to the floor or to infinity as before.
pub fn plane_spacing(spacing: f32, c_min: f32) -> f32 {
    spacing.min(MAX_SLAB_OPTICAL_DEPTH / c_min)
}

/// The image program's own uniforms (plus CAMERA_UNIFORMS and SURFACE_LIGHT_UNIFORMS).
const IMAGE_UNIFORMS: [(&str, UniformKind); 11] = [
    ("view_projection", UniformKind::Mat4),
    ("from_mesh", UniformKind::Int),
    ("n_path", UniformKind::Float),
    ("attenuation", UniformKind::Vec4),
    ("scattering", UniformKind::Sampler2d),
    ("grid", UniformKind::IVec2),
    ("grid_extent", UniformKind::Vec4),
    ("beams", UniformKind::Sampler2d),
    ("beam_count", UniformKind::Int),
    ("floor_albedo", UniformKind::Vec4),
    ("floor_pattern", UniformKind::Int),
];
