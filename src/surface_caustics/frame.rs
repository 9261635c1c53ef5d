//! One frame's CPU data for §5: the surface mesh, the sun's visibility at its vertices, the
//! refracted and reflected illumination volumes, and which of their cross-sections and
//! sub-volumes lie near the objects (only those are drawn).
use glam::{Mat4, Vec2, Vec3};

use super::masks::PlaneMasks;
use super::model::{self, refracted_sun, Band};
use super::slices::Stack;
use crate::illumination::{IlluminationVolumes, SlabVertices};
use crate::scene::camera::CameraFrame;
use crate::scene::geometry::SceneGeometry;
use crate::scene::models::{ModelCache, TriangleMesh};
use crate::scene::{Scene, SurfaceCausticsParams};
use crate::surface::SurfaceMesh;
use crate::water_light::ShadowFrame;

/// A frame's counts ([`super::SurfaceCaustics::render_detail`]; logged at debug level).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FrameStats {
    /// Triangles of the surface mesh.
    pub surface_triangles: usize,
    /// Triangles of the objects.
    pub object_triangles: usize,
    /// Surface vertices an object hides from the sun.
    pub blocked_vertices: usize,
    /// Cross-sections S′ drawn into the sample planes (all planes).
    pub slab_cross_sections: usize,
    /// Cross-sections S′ drawn into the floor's caustic target.
    pub floor_cross_sections: usize,
    /// Of those two, the ones under a texel splatted into one texel (`splat`).
    pub splatted_cross_sections: usize,
    /// Reflected sub-volumes near the objects above the water.
    pub reflected_sub_volumes: usize,
    /// Their figure-7 batches (screen-disjoint sub-volumes a batch).
    pub reflected_batches: usize,
    /// Slabs of the refraction stack (under the water) holding object surface.
    pub under_slabs: usize,
    /// Slabs of the reflection stack (above the water) holding object surface.
    pub above_slabs: usize,
}

impl FrameStats {
    /// The counts of frame `fr` with its volumes `vols` and `batches` reflected batches.
    pub(super) fn new(fr: &Frame, vols: &Volumes, batches: usize) -> FrameStats {
        FrameStats {
            surface_triangles: fr.mesh.triangle_count(),
            object_triangles: fr.objects.triangle_count(),
            blocked_vertices: vols.blocked,
            slab_cross_sections: vols.slabs.iter().map(|s| s.count / 3).sum(),
            floor_cross_sections: vols.floor.as_ref().map_or(0, |f| f.count / 3),
            splatted_cross_sections: vols.splatted,
            reflected_sub_volumes: vols.reflected.count / 6,
            reflected_batches: batches,
            under_slabs: fr.under.count,
            above_slabs: fr.above.count,
        }
    }
}

impl std::fmt::Display for FrameStats {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        write!(
            f,
            "{} surface and {} object triangles, {} surface vertices in the objects' shadow; \
             {} + {} slabs under + above the water; cross-sections S′: {} on the sample planes, \
             {} on the floor ({} splatted); {} reflected sub-volumes in {} batches",
            self.surface_triangles,
            self.object_triangles,
            self.blocked_vertices,
            self.under_slabs,
            self.above_slabs,
            self.slab_cross_sections,
            self.floor_cross_sections,
            self.splatted_cross_sections,
            self.reflected_sub_volumes,
            self.reflected_batches
        )
    }
}

/// The CPU data of one frame: the surface mesh, the objects placed, the two stacks of sliced
/// object images, the shadow maps' frames and the camera.
pub(super) struct Frame {
    pub mesh: SurfaceMesh,
    pub objects: TriangleMesh,
    /// Per object vertex its albedo.
    pub albedo: Vec<f32>,
    /// The floor's depth, metres (None: no floor).
    pub floor_depth: Option<f32>,
    /// The refraction stack (under the water) and the reflection stack (above it).
    pub under: Stack,
    pub above: Stack,
    /// The shadow maps' frames: along the sun, the mean refracted sun and the mean reflected
    /// sun.
    pub sun_frame: ShadowFrame,
    pub water_frame: ShadowFrame,
    pub refl_frame: ShadowFrame,
    /// The flat-water refracted sun direction (unit, going down).
    pub flat_dir: Vec3,
    /// The camera's position, None for an orthographic camera.
    pub eye: Option<Vec3>,
    /// The camera's frame and view-projection matrix at the image's aspect.
    pub camera: CameraFrame,
    pub view_projection: Mat4,
}

/// The sub-volume data the GL passes draw.
pub(super) struct Volumes {
    /// Per sample plane of the refraction stack (the slabs' boundaries, j = 0 the surface):
    /// its cross-sections S′.
    pub slabs: Vec<SlabVertices>,
    /// Per sample plane the texels of its caustic tile the sliced object images can read
    /// ([`PlaneMasks::marked_texels`]): the rest is neither cleared nor read.
    pub read_texels: Vec<Option<[usize; 4]>>,
    /// The cross-sections S′ at the floor's depth.
    pub floor: Option<SlabVertices>,
    /// Cross-sections splatted into one texel (`splat`), planes and floor.
    pub splatted: usize,
    /// The reflected sub-volumes near the objects above the water.
    pub reflected: SlabVertices,
    /// The reflected volumes the subset was cut from, and per sub-volume of the subset its
    /// (volume, slab): the terms of the shading at the object point
    /// (`water_light::caustics::slab_terms`).
    pub reflected_volumes: IlluminationVolumes,
    pub reflected_keys: Vec<(usize, usize)>,
    /// Surface vertices an object hides from the sun.
    pub blocked: usize,
}

/// The refracted volumes' cross-sections the passes draw (see [`Volumes`]).
struct Refracted {
    slabs: Vec<(SlabVertices, usize)>,
    read_texels: Vec<Option<[usize; 4]>>,
    floor: Option<(SlabVertices, usize)>,
}

/// The reflected sub-volumes the passes draw (see [`Volumes`]): the subset, its keys and the
/// volumes it was cut from.
type Reflected = (SlabVertices, Vec<(usize, usize)>, IlluminationVolumes);

impl Frame {
    /// The frame of `scene` (its surface at `surface.time`, its objects placed from `models`),
    /// with the band-mean index of refraction `n_path`.
    pub(super) fn new(scene: &Scene, n_path: f32, models: &ModelCache) -> Result<Frame, crate::Error> {
        let s = &scene.surface;
        let mesh = SurfaceMesh::build(&s.field, s.time, s.min, s.max, s.cells[0], s.cells[1])?;
        let geo = SceneGeometry::build_with(scene, models)?;
        let p = &scene.surface_caustics;
        let aspect = scene.image.width as f32 / scene.image.height as f32;
        let cam = scene.camera.frame(aspect);
        let forward = cam.forward;
        let sun = crate::scene::lighting::Lighting::new(scene).sun_dir;
        let flat_dir = refracted_sun(sun, n_path);
        let under = Stack::refraction(p, &geo.objects, Stack::refraction_direction(forward, n_path), flat_dir);
        if under.uncovered_depth(&geo.objects) > 0.0 && !geo.objects.positions.is_empty() {
            log::warn!(
                "scene `{}`: objects reach {:.3} m below the last of {} slabs × {} m; that part is not sliced",
                scene.name,
                under.uncovered_depth(&geo.objects),
                p.planes,
                p.spacing
            );
        }
        let above = Stack::reflection(p, &geo.objects, forward);
        let refl_dir = Vec3::new(-sun.x, -sun.y, sun.z);
        let bounds = |pred: &dyn Fn(&Vec3) -> bool| {
            let pts: Vec<Vec3> = geo.objects.positions.iter().copied().filter(|q| pred(q)).collect();
            (!pts.is_empty()).then(|| {
                pts.iter().fold(
                    (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
                    |(lo, hi), q| (lo.min(*q), hi.max(*q)),
                )
            })
        };
        let sm = p.shadow_map;
        let floor_depth = crate::scene::geometry::floor_depth(&scene.bottom, Vec2::ZERO);
        Ok(Frame {
            sun_frame: ShadowFrame::new(-sun, bounds(&|_| true), sm),
            water_frame: ShadowFrame::new(flat_dir, bounds(&|q| q.z < 0.0), sm),
            refl_frame: ShadowFrame::new(refl_dir, bounds(&|q| q.z > 0.0), sm),
            mesh,
            albedo: geo.object_albedo,
            objects: geo.objects,
            floor_depth,
            under,
            above,
            flat_dir,
            eye: (!cam.orthographic).then_some(cam.position),
            camera: cam,
            view_projection: scene.camera.view_projection(aspect),
        })
    }

    /// Surface vertices hidden from the sun by an object, from the read-back sun shadow map
    /// (light-space depth, one value a texel of `map`, `size`² texels).
    pub(super) fn blocked_vertices(&self, map: &[f32], size: usize) -> Vec<bool> {
        let sf = &self.sun_frame;
        self.mesh
            .positions
            .iter()
            .map(|&x| {
                let uv = sf.uv(x);
                if !(0.0..1.0).contains(&uv.x) || !(0.0..1.0).contains(&uv.y) {
                    return false;
                }
                let (i, j) = ((uv.x * size as f32) as usize, (uv.y * size as f32) as usize);
                sf.shadowed(x, map[j * size + i])
            })
            .collect()
    }

    /// The volumes of this frame with the blocked vertices dark, culled to what the passes draw.
    pub(super) fn volumes(&self, scene: &Scene, bands: &[Band], n_path: f32, blocked: &[bool]) -> Volumes {
        let sun = crate::scene::lighting::Lighting::new(scene).sun_dir;
        let e: Vec<f32> = bands.iter().map(|b| b.under.e_sun).collect();
        let n: Vec<f32> = bands.iter().map(|b| b.under.n).collect();
        let c: Vec<f32> = bands.iter().map(|b| b.under.c).collect();
        let p = &scene.surface_caustics;
        // The reflected volumes on a second thread while this one builds the refracted ones
        // (independent, and neither reads the GL's work that runs beside them).
        let (refracted, reflected) = std::thread::scope(|scope| {
            let reflected = scope.spawn(|| self.reflected(p, sun, &e, &n, blocked));
            let mut vols = IlluminationVolumes::build(
                &self.mesh,
                sun,
                &e,
                n_path,
                &n,
                &c,
                &model::illumination_planes(p, self.floor_depth).depths,
            );
            vols.block_vertices(blocked);
            let refracted = self.refracted(scene, &vols);
            (refracted, reflected.join().expect("reflected volumes thread"))
        });
        let (reflected, reflected_keys, reflected_volumes) = reflected;
        let Refracted {
            slabs,
            read_texels,
            floor,
        } = refracted;
        let (slabs, splatted): (Vec<SlabVertices>, Vec<usize>) = slabs.into_iter().unzip();
        let splatted = splatted.iter().sum::<usize>() + floor.as_ref().map_or(0, |f| f.1);
        Volumes {
            slabs,
            read_texels,
            floor: floor.map(|f| f.0),
            splatted,
            reflected,
            reflected_volumes,
            reflected_keys,
            blocked: blocked.iter().filter(|&&b| b).count(),
        }
    }

    /// The reflected volumes (sun `sun`, per band E_sun `e` and index `n`) with the blocked
    /// vertices dark, and the sub-volumes of them near the objects above the water.
    fn reflected(&self, p: &SurfaceCausticsParams, sun: Vec3, e: &[f32], n: &[f32], blocked: &[bool]) -> Reflected {
        let heights = model::reflected_heights(p);
        let mut refl = IlluminationVolumes::build_reflected(&self.mesh, sun, e, n, &heights);
        refl.block_vertices(blocked);
        let keep = match self.above_occupancy() {
            None => Vec::new(),
            Some(occ) => {
                let span = [0, 1.min(heights.len()), heights.len()];
                let mut keep = Vec::new();
                for t in 0..refl.volume_count() {
                    if !(0..refl.bands()).any(|b| refl.flux(t, b) > 0.0) {
                        continue;
                    }
                    // The whole volume's box first: most volumes miss the objects.
                    let c = spanning_corners(&refl, t, span);
                    let (a, b) = c.iter().fold((c[0], c[0]), |(a, b), q| (a.min(*q), b.max(*q)));
                    if !occ.meets_box(a - Vec3::splat(ROUNDING), b + Vec3::splat(ROUNDING)) {
                        continue;
                    }
                    for s in 0..heights.len() {
                        let c = refl.slab_corners(t, s);
                        let (a, b) = c.iter().fold((c[0], c[0]), |(a, b), q| (a.min(*q), b.max(*q)));
                        if occ.touches(a, b) {
                            keep.push((t, s));
                        }
                    }
                }
                keep
            }
        };
        (refl.slab_subset(&keep), keep, refl)
    }

    /// The refracted volumes `vols` cut at the sample planes and the floor: per plane the
    /// cross-sections near the objects, and the floor's.
    fn refracted(&self, scene: &Scene, vols: &IlluminationVolumes) -> Refracted {
        let planes = model::illumination_planes(&scene.surface_caustics, self.floor_depth);
        let lit = |t: usize| (0..vols.bands()).any(|b| vols.flux(t, b) > 0.0);
        // A cross-section's box in the refraction stack's (u, v) (where slice.vert draws it).
        let tri_bounds = |v: &IlluminationVolumes, t: usize, level: usize| {
            let pts = v
                .volume_triangle(t)
                .map(|i| self.under.uv(v.level_position(i as usize, level)));
            let lo = pts[0].min(pts[1]).min(pts[2]);
            let hi = pts[0].max(pts[1]).max(pts[2]);
            (lo, hi)
        };
        let texel = self.under.rect_size.x / self.under.size as f32;
        let masks = PlaneMasks::new(&self.under, &self.objects, self.flat_dir);
        // The slabs' boundaries j = 0 … count at depth jΔ: level `planes.stack[j]` of the
        // volumes (level 0 the surface triangles themselves, just under the water); none
        // without slabs.
        let planes_drawn = match self.under.count {
            0 => 0,
            n => n + 1,
        };
        // The lit volumes whose box over all the drawn planes meets the stack's rectangle
        // (most of the mesh is far from the objects); then plane by plane.
        let near_stack: Vec<usize> = match planes_drawn {
            0 => Vec::new(),
            n => {
                let span = [0, planes.stack[1.min(n - 1)], planes.stack[n - 1]];
                (0..vols.volume_count())
                    .filter(|&t| lit(t))
                    .filter(|&t| {
                        let uv = spanning_corners(vols, t, span).map(|q| self.under.uv(q));
                        let (lo, hi) = uv.iter().fold((uv[0], uv[0]), |(a, b), q| (a.min(*q), b.max(*q)));
                        self.under.covers(lo, hi, 2.0 * texel + ROUNDING)
                    })
                    .collect()
            }
        };
        let slabs = (0..planes_drawn)
            .map(|j| {
                let keep: Vec<usize> = near_stack
                    .iter()
                    .copied()
                    .filter(|&t| {
                        let (lo, hi) = tri_bounds(vols, t, planes.stack[j]);
                        let grow = Vec2::splat(2.0 * texel);
                        self.under.covers(lo, hi, 2.0 * texel) && masks.touches(j, lo - grow, hi + grow)
                    })
                    .collect();
                let mut cut = vols.level_triangles(&keep, planes.stack[j]);
                let n = super::splat::splat_small(&mut cut, &self.under);
                (cut, n)
            })
            .collect();
        let floor = self.floor_depth.and_then(|d| {
            let level = planes.floor?;
            let keep: Vec<usize> = (0..vols.volume_count()).filter(|&t| lit(t)).collect();
            let mut cut = vols.level_triangles(&keep, level);
            let n = super::splat::splat_small(&mut cut, &Stack::floor(scene, Some(d)));
            Some((cut, n))
        });
        Refracted {
            slabs,
            read_texels: (0..planes_drawn)
                .map(|j| masks.marked_texels(j, self.under.size))
                .collect(),
            floor,
        }
    }

    /// Whether the camera certainly sees triangle `c` only through the surface mesh, so that
    /// the mesh hides it in the view's depth test: every corner deeper than the mesh's lowest
    /// vertex (by 1 mm, ~100 depth-buffer steps at these distances), and the line of sight to
    /// every corner crossing the mesh's height range [z_min, z_max] inside its extent (by 1 mm).
    /// The lines of sight to the triangle's points cross those two planes inside the convex
    /// hull of the corners' crossings, so inside the extent: each such line passes from above
    /// the piecewise-linear surface to under it there, and meets it nearer than the triangle.
    /// (A perspective camera above z_max only.)
    pub(super) fn hidden_under_the_surface(&self, c: &[Vec3; 3]) -> bool {
        const MARGIN: f32 = 1e-3;
        let m = &self.mesh;
        let Some(e) = self.eye else {
            return false;
        };
        if e.z <= m.z_max + MARGIN {
            return false;
        }
        c.iter().all(|q| {
            q.z < m.z_min - MARGIN
                && [m.z_min, m.z_max].iter().all(|&z| {
                    let p = e + (*q - e) * ((e.z - z) / (e.z - q.z));
                    p.x > m.min.x + MARGIN && p.y > m.min.y + MARGIN && p.x < m.max.x - MARGIN && p.y < m.max.y - MARGIN
                })
        })
    }

    /// Which cells of a 32³ grid over the objects' parts above the water hold object surface.
    fn above_occupancy(&self) -> Option<Occupancy> {
        let m = &self.objects;
        let tris: Vec<[Vec3; 3]> = m.triangles().filter(|t| t.iter().any(|p| p.z > 0.0)).collect();
        Occupancy::new(&tris, 32)
    }
}

/// Slack for the rounding of the level positions in the whole-volume tests of
/// [`Frame::volumes`] (metres; far under a texel or an occupancy cell), so that they reject
/// only volumes that every per-plane test would reject too ([`spanning_corners`]).
const ROUNDING: f32 = 1e-4;

/// Volume `t`'s corners on the levels `[0, first, last]`, which span level 0 and every level
/// from `first` to `last`: each corner's points on those lie on its ray between the points on
/// `first` and `last` (the position is linear in the plane's depth), and level 0 is the surface
/// vertex itself. Their box (in any coordinates linear in the position) holds the volume's
/// cross-sections on those levels.
fn spanning_corners(v: &IlluminationVolumes, t: usize, levels: [usize; 3]) -> [Vec3; 9] {
    let tri = v.volume_triangle(t);
    std::array::from_fn(|i| v.level_position(tri[i % 3] as usize, levels[i / 3]))
}

/// A conservative occupancy grid of triangles (each marks the cells its bounding box meets):
/// culls the reflected sub-volumes that cannot meet an object.
struct Occupancy {
    lo: Vec3,
    cell: Vec3,
    n: usize,
    full: Vec<bool>,
}

impl Occupancy {
    fn new(tris: &[[Vec3; 3]], n: usize) -> Option<Occupancy> {
        let first = tris.first()?[0];
        let (lo, hi) = tris
            .iter()
            .flatten()
            .fold((first, first), |(l, h), p| (l.min(*p), h.max(*p)));
        let cell = ((hi - lo) / n as f32).max(Vec3::splat(1e-4));
        let mut o = Occupancy {
            lo,
            cell,
            n,
            full: vec![false; n * n * n],
        };
        for t in tris {
            let (a, b) = (t[0].min(t[1]).min(t[2]), t[0].max(t[1]).max(t[2]));
            let (i0, i1) = (o.index(a), o.index(b));
            for z in i0[2]..=i1[2] {
                for y in i0[1]..=i1[1] {
                    for x in i0[0]..=i1[0] {
                        o.full[(z * n + y) * n + x] = true;
                    }
                }
            }
        }
        Some(o)
    }

    fn index(&self, p: Vec3) -> [usize; 3] {
        let f = ((p - self.lo) / self.cell).floor();
        [f.x, f.y, f.z].map(|v| (v.max(0.0) as usize).min(self.n - 1))
    }

    /// Whether the box a..b meets the grid's box (one outside it meets no cell).
    fn meets_box(&self, a: Vec3, b: Vec3) -> bool {
        let hi = self.lo + self.cell * self.n as f32;
        !(a.cmpgt(hi).any() || b.cmplt(self.lo).any())
    }

    /// Whether the box a..b meets an occupied cell.
    fn touches(&self, a: Vec3, b: Vec3) -> bool {
        if !self.meets_box(a, b) {
            return false;
        }
        let (i0, i1) = (self.index(a), self.index(b));
        let n = self.n;
        (i0[2]..=i1[2]).any(|z| (i0[1]..=i1[1]).any(|y| (i0[0]..=i1[0]).any(|x| self.full[(z * n + y) * n + x])))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// fig12a's camera (at (0, −1.45, 1.25), over a mesh on [−1.6, 1.6]²): a triangle 0.3 m
    /// down under the middle, or deep beyond the mesh's edge, is seen only through the mesh;
    /// one reaching above the lowest wave, one whose line of sight enters the water beyond the
    /// mesh's edge, and any triangle seen by an orthographic camera are drawn.
    #[test]
    fn hidden_under_the_surface_only_where_the_mesh_covers_the_view() {
        let mut scene = Scene::load("fig12a").unwrap();
        let fr = Frame::new(&scene, 1.34, &ModelCache::default()).unwrap();
        let tri = |x: f32, y: f32, z: f32| [Vec3::new(x, y, z), Vec3::new(x + 0.05, y, z), Vec3::new(x, y + 0.05, z)];
        assert!(fr.hidden_under_the_surface(&tri(0.0, 0.0, -0.3)));
        assert!(
            !fr.hidden_under_the_surface(&tri(0.0, 0.0, fr.mesh.z_min + 1e-4)),
            "within the waves' range"
        );
        // Deep beyond the far edge, yet seen through the mesh (the line of sight enters the
        // water at y ≈ 1.35): hidden; shallow beyond it, the line of sight enters past y = 1.6.
        assert!(fr.hidden_under_the_surface(&tri(0.0, 2.5, -0.5)));
        assert!(
            !fr.hidden_under_the_surface(&tri(0.0, 1.9, -0.05)),
            "seen past the mesh's edge"
        );
        scene.camera.projection = crate::scene::camera::Projection::Orthographic { height: 2.0 };
        let ortho = Frame::new(&scene, 1.34, &ModelCache::default()).unwrap();
        assert!(!ortho.hidden_under_the_surface(&tri(0.0, 0.0, -0.3)));
    }
}
