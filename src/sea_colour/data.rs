//! What §3 builds from a scene before it draws: the surface mesh, the light and the floor in
//! the water at the method's sampling (beams, direction grid, sample planes), and each band
//! group's precomputed tables (`tables.rs`) as textures. A table is kept across `set_scene`
//! while the inputs it is built from are equal ([`Kept`]); the mesh and the CPU model are
//! rebuilt for every scene (the surface is what an animation changes; the model is cheap).
use glam::{Vec2, Vec3};

use super::directions::Directions;
use super::floor::FloorMap;
use super::kept::Kept;
use super::maps::{rgba, BeamUniforms, Layout, VsfUniforms};
use super::model::{water_lights, Bathymetry, WaterLight};
use super::tables::{
    beam_texture, cap_radius, cell_vsf_table, floor_table, l1_table, sun_plane_table, vsf_table, PEAK_CONE,
    SUN_FLOOR_LEVELS, VSF_ENTRIES,
};
use crate::gl::objects::Sampling;
use crate::gl::{Context, Geometry, GlError, Primitive, Texture2d, TextureFormat};
use crate::kit::{band_groups, pack};
use crate::optics::water::{Iop, WaterModel};
use crate::scene::lighting::Lighting;
use crate::scene::{Method, Scene, Sky, Sun};
use crate::surface::SurfaceMesh;

/// View directions per side of the grid over which the VSF map's cell integrals are tabulated.
pub(super) const CELL_VSF_GRID: usize = 24;

/// One band's optics at the surface.
struct BandOptics {
    /// Refractive index of the water.
    n: f32,
    /// Beam attenuation c = a + b, m⁻¹.
    c: f32,
    /// Radiance inside the sun's disc, W m⁻² sr⁻¹ nm⁻¹.
    sun_radiance: f32,
    /// Solar irradiance perpendicular to the rays, W m⁻² nm⁻¹.
    sun_irradiance: f32,
}

/// The scene's light and floor in the water at the method's sampling (CPU).
pub(super) struct Model {
    /// The sun and the sky above the water.
    pub(super) lighting: Lighting,
    /// The band-mean refractive index, for ray directions.
    pub(super) n_path: f32,
    /// The beams in the water: the sun first (if it shines), then the sky's patches.
    pub(super) beams: Vec<WaterLight>,
    /// The sea floor.
    pub(super) bathy: Bathymetry,
    /// The n_d directions ω_m of Eq. (1): the thesis's (θ, φ) grid, or (corrected) about the
    /// sun's refracted beam.
    pub(super) dirs: Directions,
    /// Per direction m: ω_m (xyz) and the angular radius of the cap of its cell's solid angle
    /// (w, radians): `second.vert`'s `directions`.
    pub(super) directions: Vec<[f32; 4]>,
    /// The sample planes and the maps' texels.
    pub(super) layout: Layout,
    /// The luminance table's length scale 1/c_min, metres.
    pub(super) l1_scale: f32,
    /// Per band.
    optics: Vec<BandOptics>,
}

impl Model {
    fn new(scene: &Scene) -> Model {
        let p = &scene.sea_colour;
        let lighting = Lighting::new(scene);
        let optics: Vec<BandOptics> = scene
            .bands
            .centres
            .iter()
            .map(|&l| BandOptics {
                n: scene.water.index(l),
                c: scene.water.model.iop(l).c(),
                sun_radiance: lighting.sun_radiance(l),
                sun_irradiance: lighting.sun_irradiance(l),
            })
            .collect();
        let n_path = optics.iter().map(|o| o.n).sum::<f32>() / optics.len().max(1) as f32;
        let beams = water_lights(scene, &lighting, n_path, p.sky_theta, p.sky_phi);
        let axis = beams.iter().find(|b| b.is_sun).map_or(Vec3::NEG_Z, |b| b.dir);
        let mid = scene.bands.centres[scene.bands.len() / 2];
        let dirs = match scene.method {
            Method::Thesis => Directions::published(p.n_theta, p.n_phi),
            Method::Corrected => Directions::new(axis, &scene.water.model.iop(mid), p.n_theta, p.n_phi),
        };
        let directions = dirs
            .dirs
            .iter()
            .zip(&dirs.solid_angle)
            .map(|(d, &o)| [d.x, d.y, d.z, cap_radius(o)])
            .collect();
        let c_min = optics.iter().map(|o| o.c).fold(f32::INFINITY, f32::min).max(1e-4);
        Model {
            lighting,
            n_path,
            beams,
            bathy: Bathymetry::from_scene(&scene.bottom),
            dirs,
            directions,
            layout: Layout::new(scene, c_min),
            l1_scale: 1.0 / c_min,
            optics,
        }
    }
}

/// The water at a band group's four wavelengths (nm): what its VSF tables are built from.
#[derive(Clone, PartialEq)]
pub(super) struct GroupWater {
    model: WaterModel,
    lambdas: [f32; 4],
}

impl GroupWater {
    fn iops(&self) -> [Iop; 4] {
        self.lambdas.map(|l| self.model.iop(l))
    }
}

/// The VSF map's tables: none in the thesis method (`second.frag` evaluates β(α′) ΔΩ_m at
/// each sample point); in the corrected method the cell integrals of β toward the eye
/// (`tables::cell_vsf_table`) and the sun's light scattered twice, integrated over the cells
/// with β and summed (`tables::sun_plane_table`), both over a [`CELL_VSF_GRID`]² grid of
/// directions to the eye.
// One per band group, built in place and never moved about: the size of the variant is no cost.
#[allow(clippy::large_enum_variant)]
pub(super) enum VsfTables {
    /// β at the directions themselves.
    Published,
    /// Cell integrals.
    Cells {
        /// ∫_cell β(ω·v) dω per band.
        cell_vsf: Kept<(Directions, GroupWater), Texture2d>,
        /// J2_sun(z_k, v, h) per band.
        sun_plane: Kept<SunInputs, Texture2d>,
        /// Floor heights of `sun_plane` (1: no floor).
        sun_levels: usize,
    },
}

/// What the sun's table is built from: directions, water, plane depths (metres), the sun's
/// beam (irradiance per band, μ), floor heights, length scale (metres).
pub(super) type SunInputs = (Directions, GroupWater, Vec<f32>, ([f32; 4], f32), usize, f32);

/// What the luminance table is built from: directions, beams, water, group, plane depths
/// (metres), columns, length scale (metres).
type L1Inputs = (Directions, Vec<WaterLight>, GroupWater, usize, Vec<f32>, usize, f32);

/// One band group's tables (textures, each with the inputs it was built from) and constants.
pub(super) struct Group {
    /// The lat-long sky (`kit::sky_texture`), from the sun, the sky and the wavelengths.
    pub(super) sky: Kept<(Sun, Sky, [f32; 4]), Texture2d>,
    /// β by angle (`tables::vsf_table`).
    pub(super) vsf: Kept<GroupWater, Texture2d>,
    /// The VSF map's tables ([`VsfTables`]).
    pub(super) vsf_tables: VsfTables,
    /// The beams (`tables::beam_texture`), from the beams, the group and the band count.
    pub(super) beams: Kept<(Vec<WaterLight>, usize, usize), Texture2d>,
    /// The luminance table L1(z_k, ω_m, L) (`tables::l1_table`).
    pub(super) l1: Kept<L1Inputs, Texture2d>,
    /// ∫ β over the forward peak's cone ([`PEAK_CONE`]) per band, m⁻¹.
    pub(super) peak_b: [f32; 4],
    /// Refractive index per band.
    pub(super) n: [f32; 4],
    /// Beam attenuation c per band, m⁻¹.
    pub(super) c: [f32; 4],
    /// Radiance inside the sun's disc per band, W m⁻² sr⁻¹ nm⁻¹.
    pub(super) sun_radiance: [f32; 4],
    /// Solar irradiance per band, W m⁻² nm⁻¹.
    pub(super) sun_irradiance: [f32; 4],
    /// Floor albedo per band (0 without a floor).
    pub(super) albedo: [f32; 4],
    /// Beams in [`Group::beams`].
    beam_count: usize,
}

impl Group {
    /// Group `g` (wavelengths `lambdas`, nm), sharing what `old` built from the same inputs.
    fn build(
        ctx: &Context,
        scene: &Scene,
        model: &Model,
        (g, lambdas): (usize, [f32; 4]),
        old: Option<&Group>,
    ) -> Result<Group, GlError> {
        let water = GroupWater {
            model: scene.water.model.clone(),
            lambdas,
        };
        let nd = model.dirs.len();
        let (dirs, beams) = (&model.dirs, &model.beams);
        let sun_beam = beams.iter().find(|b| b.is_sun).map_or(([0.0; 4], 1.0), |b| {
            let nb = b.e.len();
            ([0, 1, 2, 3].map(|k| b.e[(g * 4 + k).min(nb - 1)]), b.mu)
        });
        let l1_inputs = (
            dirs.clone(),
            beams.clone(),
            water.clone(),
            g,
            model.layout.depths(),
            scene.sea_colour.table_lengths,
            model.l1_scale,
        );
        Ok(Group {
            sky: Kept::reuse(
                old.map(|o| &o.sky),
                (scene.sun.clone(), scene.sky.clone(), lambdas),
                |_| crate::kit::sky_texture(ctx, &model.lighting, &lambdas),
            )?,
            vsf: Kept::reuse(old.map(|o| &o.vsf), water.clone(), |w| {
                rgba(ctx, VSF_ENTRIES, 1, true, &vsf_table(&w.iops()))
            })?,
            vsf_tables: if dirs.published {
                VsfTables::Published
            } else {
                let (old_cells, old_sun) = match old.map(|o| &o.vsf_tables) {
                    Some(VsfTables::Cells {
                        cell_vsf, sun_plane, ..
                    }) => (Some(cell_vsf), Some(sun_plane)),
                    _ => (None, None),
                };
                let levels = match model.bathy {
                    Bathymetry::Infinite => 1,
                    _ => SUN_FLOOR_LEVELS,
                };
                let sun_inputs = (
                    dirs.clone(),
                    water.clone(),
                    model.layout.depths(),
                    sun_beam,
                    levels,
                    model.l1_scale,
                );
                VsfTables::Cells {
                    cell_vsf: Kept::reuse(old_cells, (dirs.clone(), water.clone()), |(d, w)| {
                        let table = cell_vsf_table(d, &w.iops(), CELL_VSF_GRID);
                        rgba(ctx, CELL_VSF_GRID, CELL_VSF_GRID * nd, true, &table)
                    })?,
                    sun_plane: Kept::reuse(old_sun, sun_inputs, |(d, w, depths, sun, levels, scale)| {
                        let nv = CELL_VSF_GRID;
                        let table = sun_plane_table(d, &w.iops(), nv, depths, *sun, *levels, *scale);
                        rgba(ctx, levels * nv, depths.len() * nv, true, &table)
                    })?,
                    sun_levels: levels,
                }
            },
            beams: Kept::reuse(
                old.map(|o| &o.beams),
                (beams.clone(), g, scene.bands.len()),
                |(b, g, nb)| rgba(ctx, b.len().max(1), 2, false, &beam_texture(b, *g, *nb)),
            )?,
            l1: Kept::reuse(old.map(|o| &o.l1), l1_inputs, |(d, b, w, g, depths, columns, scale)| {
                let table = l1_table(d, b, &w.iops(), *g, depths, *columns, *scale);
                rgba(ctx, *columns, depths.len() * d.len(), true, &table)
            })?,
            peak_b: water.iops().map(|iop| Directions::peak_scattering(&iop, PEAK_CONE)),
            n: pack(&model.optics, g, |o| o.n),
            c: pack(&model.optics, g, |o| o.c),
            sun_radiance: pack(&model.optics, g, |o| o.sun_radiance),
            sun_irradiance: pack(&model.optics, g, |o| o.sun_irradiance),
            albedo: match scene.bottom.material() {
                Some((a, _)) => lambdas.map(|l| a.at(l)),
                None => [0.0; 4],
            },
            beam_count: beams.len(),
        })
    }

    /// `maps.glsl`'s β by angle.
    pub(super) fn vsf_uniforms(&self) -> VsfUniforms<'_> {
        VsfUniforms {
            vsf_table: &self.vsf,
            vsf_size: [VSF_ENTRIES as f32, 0.0, 0.0, 0.0],
        }
    }

    /// The beams in the water.
    pub(super) fn beam_uniforms(&self) -> BeamUniforms<'_> {
        BeamUniforms {
            beams: &self.beams,
            beam_count: self.beam_count as i32,
        }
    }
}

/// What the distance table is built from: floor, directions, plane depths (metres), grid
/// points per side, and the grid's extent (metres).
type DistanceInputs = (Bathymetry, Directions, Vec<f32>, usize, Vec2, Vec2);

/// The distance table |P_k Q_P| (`tables::floor_table`) as an R32F texture, with its grid.
pub(super) struct DistanceTable {
    /// Row k·n_d + m, column gy·G + gx: metres, 1e30 where the path never meets the floor.
    pub(super) texture: Texture2d,
    /// (G, min x, min y, 0), metres.
    pub(super) grid: [f32; 4],
    /// (max x, max y, 0, 0), metres.
    pub(super) extent: [f32; 4],
}

impl DistanceTable {
    fn new(ctx: &Context, (bathy, dirs, depths, g, min, max): &DistanceInputs) -> Result<DistanceTable, GlError> {
        let t = floor_table(bathy, dirs, depths, *g, *min, *max);
        let sampling = Sampling {
            linear: false,
            repeat_s: false,
        };
        let (w, h) = (t.g * t.g, depths.len() * dirs.len());
        Ok(DistanceTable {
            texture: Texture2d::new(ctx, w, h, TextureFormat::R32f, sampling, Some(&t.data))?,
            grid: [t.g as f32, t.min.x, t.min.y, 0.0],
            extent: [t.max.x, t.max.y, 0.0, 0.0],
        })
    }
}

/// Everything §3 draws a frame from.
pub(super) struct SceneData {
    /// The CPU model.
    pub(super) model: Model,
    /// The surface grid mesh.
    pub(super) mesh: SurfaceMesh,
    /// The mesh as geometry: position, normal, map grid coordinates (i, j) / map_stride.
    pub(super) surface: Geometry,
    /// |P_k Q_P| for the sloping floors (`second.frag`).
    pub(super) distances: Kept<DistanceInputs, DistanceTable>,
    /// The floor as `floor.glsl` reads it.
    pub(super) floor: Kept<Bathymetry, FloorMap>,
    /// Per band group.
    pub(super) groups: Vec<Group>,
}

impl SceneData {
    /// Builds `scene`'s data, sharing with `old` every table whose inputs are unchanged.
    pub(super) fn build(ctx: &Context, scene: &Scene, old: Option<&SceneData>) -> Result<SceneData, crate::Error> {
        let (p, s) = (&scene.sea_colour, &scene.surface);
        let mesh = SurfaceMesh::build(&s.field, s.time, s.min, s.max, s.cells[0], s.cells[1])?;
        let model = Model::new(scene);
        check_texture_sizes(ctx, scene, model.dirs.len())?;
        // The distance table covers the mesh extent widened by how far a refracted ray can
        // drift sideways down to the deepest plane (tan 48.6° < 1.14).
        let depths = model.layout.depths();
        let margin = Vec2::splat(1.2 * depths[depths.len() - 1]);
        let inputs = (
            model.bathy.clone(),
            model.dirs.clone(),
            depths,
            p.table_grid,
            s.min - margin,
            s.max + margin,
        );
        let distances = Kept::reuse(old.map(|o| &o.distances), inputs, |k| DistanceTable::new(ctx, k))?;
        let floor = Kept::reuse(old.map(|o| &o.floor), model.bathy.clone(), |b| FloorMap::new(ctx, b))?;
        let groups = band_groups(&scene.bands)
            .into_iter()
            .enumerate()
            .map(|group| Group::build(ctx, scene, &model, group, old.and_then(|o| o.groups.get(group.0))))
            .collect::<Result<_, _>>()?;
        Ok(SceneData {
            surface: surface_geometry(ctx, &mesh, s.cells, p.map_stride)?,
            model,
            mesh,
            distances,
            floor,
            groups,
        })
    }
}

/// The tables' textures must fit GL_MAX_TEXTURE_SIZE: K × n_d rows, table_grid² columns.
fn check_texture_sizes(ctx: &Context, scene: &Scene, nd: usize) -> Result<(), crate::Error> {
    let p = &scene.sea_colour;
    let max_tex = ctx.info().max_texture_size as usize;
    if p.planes * nd.max(CELL_VSF_GRID) > max_tex || p.table_grid * p.table_grid > max_tex {
        return Err(crate::Error::Unsupported(format!(
            "scene `{}`: sea_colour.planes × n_theta × n_phi = {} and table_grid² = {} must each be ≤ {max_tex} (GL_MAX_TEXTURE_SIZE)",
            scene.name,
            p.planes * nd,
            p.table_grid * p.table_grid
        )));
    }
    Ok(())
}

/// The surface mesh with each vertex's map grid coordinates (i, j) / map_stride (location 2).
fn surface_geometry(ctx: &Context, mesh: &SurfaceMesh, cells: [usize; 2], stride: usize) -> Result<Geometry, GlError> {
    let pos: Vec<f32> = mesh.positions.iter().flat_map(|p| p.to_array()).collect();
    let nrm: Vec<f32> = mesh.normals.iter().flat_map(|p| p.to_array()).collect();
    let inv = 1.0 / stride as f32;
    let uv: Vec<f32> = (0..=cells[1])
        .flat_map(|j| (0..=cells[0]).flat_map(move |i| [i as f32 * inv, j as f32 * inv]))
        .collect();
    Geometry::new(
        ctx,
        "water surface mesh",
        Primitive::Triangles,
        &[(0, 3, &pos), (1, 3, &nrm), (2, 2, &uv)],
        Some(&mesh.indices),
    )
}
