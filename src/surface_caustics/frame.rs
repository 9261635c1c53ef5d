//! One frame's CPU data for §5: the surface mesh, the sun's visibility at its vertices, the
//! refracted and reflected illumination volumes, and which of their cross-sections and
//! sub-volumes lie near the objects (only those are drawn).
use glam::{Vec2, Vec3};

use super::model::{self, refracted_sun, Band};
use super::slices::Stack;
use crate::illumination::{IlluminationVolumes, SlabSubset, SlabVertices};
use crate::scene::models::TriangleMesh;
use crate::scene::Scene;
use crate::surface::SurfaceMesh;
use crate::underwater::model::{SceneGeometry, ShadowFrame};

/// Counts for the benchmark and the trace.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FrameStats {
    pub surface_triangles: usize,
    pub object_triangles: usize,
    /// Surface vertices an object hides from the sun.
    pub blocked_vertices: usize,
    /// Cross-sections S′ drawn into the sample planes (all planes), and into the floor.
    pub slab_cross_sections: usize,
    pub floor_cross_sections: usize,
    /// Of those, the ones under a texel splatted into one texel (`splat`).
    pub splatted_cross_sections: usize,
    /// Reflected sub-volumes near the objects above the water, and their stencil batches.
    pub reflected_sub_volumes: usize,
    pub reflected_batches: usize,
    pub under_slabs: usize,
    pub above_slabs: usize,
}

pub(super) struct Frame {
    pub mesh: SurfaceMesh,
    pub objects: TriangleMesh,
    pub albedo: Vec<f32>,
    pub floor_depth: Option<f32>,
    pub under: Stack,
    pub above: Stack,
    pub sun_frame: ShadowFrame,
    pub water_frame: ShadowFrame,
    pub refl_frame: ShadowFrame,
    pub flat_dir: Vec3,
}

/// The sub-volume data the GL passes draw.
pub(super) struct Volumes {
    /// Per sample plane of the refraction stack (the slabs' boundaries, j = 0 the surface):
    /// its cross-sections S′.
    pub slabs: Vec<SlabVertices>,
    pub floor: Option<SlabVertices>,
    /// Cross-sections splatted into one texel (`splat`), planes and floor.
    pub splatted: usize,
    pub reflected: SlabSubset,
    /// The reflected volumes the subset was cut from, and per sub-volume of the subset its
    /// (volume, slab): the terms of the shading at the object point
    /// (`underwater::caustics::slab_terms`).
    pub reflected_volumes: IlluminationVolumes,
    pub reflected_keys: Vec<(usize, usize)>,
    pub blocked: usize,
}

impl Frame {
    pub fn new(scene: &Scene, bands: &[Band], n_path: f32) -> Result<Frame, crate::Error> {
        let s = &scene.surface;
        let mesh = SurfaceMesh::build(&s.field, s.time, s.min, s.max, s.cells[0], s.cells[1])?;
        let geo = SceneGeometry::build(scene)?;
        let p = &scene.surface_caustics;
        let aspect = scene.image.width as f32 / scene.image.height as f32;
        let forward = scene.camera.frame(aspect).forward;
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
        let floor_depth = model::floor_depth(&scene.bottom, Vec2::ZERO);
        let _ = bands;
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
        })
    }

    /// Surface vertices hidden from the sun by an object, from the read-back sun shadow map
    /// (light-space depth in channel 0 of `map`, `size`² texels).
    pub fn blocked_vertices(&self, map: &[f32], size: usize) -> Vec<bool> {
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
                sf.shadowed(x, map[(j * size + i) * 4])
            })
            .collect()
    }

    /// The volumes of this frame with the blocked vertices dark, culled to what the passes draw.
    pub fn volumes(&self, scene: &Scene, bands: &[Band], n_path: f32, blocked: &[bool]) -> Volumes {
        let sun = crate::scene::lighting::Lighting::new(scene).sun_dir;
        let e: Vec<f32> = bands.iter().map(|b| b.under.e_sun).collect();
        let n: Vec<f32> = bands.iter().map(|b| b.under.n).collect();
        let c: Vec<f32> = bands.iter().map(|b| b.under.c).collect();
        let p = &scene.surface_caustics;
        // The reflected volumes on a second thread while this one builds the refracted ones
        // (independent; the GPU is idle meanwhile, and the result does not depend on it).
        let (slabs, floor, reflected) = std::thread::scope(|scope| {
            let reflected = scope.spawn(|| {
                let heights = model::reflected_heights(p);
                let mut refl = IlluminationVolumes::build_reflected(&self.mesh, sun, &e, &n, &heights);
                refl.block_vertices(blocked);
                let keep = match self.above_occupancy() {
                    None => Vec::new(),
                    Some(occ) => {
                        let mut keep = Vec::new();
                        for t in 0..refl.volume_count() {
                            if !(0..refl.bands()).any(|b| refl.flux(t, b) > 0.0) {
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
            });
            let planes = model::illumination_planes(p, self.floor_depth);
            let mut vols = IlluminationVolumes::build(&self.mesh, sun, &e, n_path, &n, &c, &planes);
            vols.block_vertices(blocked);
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
            // The slabs' boundaries j = 0 … count at depth jΔ: level j of the volumes (level 0
            // the surface triangles themselves, just under the water); none without slabs.
            let planes_drawn = match self.under.count {
                0 => 0,
                n => n + 1,
            };
            let slabs: Vec<(SlabVertices, usize)> = (0..planes_drawn)
                .map(|j| {
                    let keep: Vec<usize> = (0..vols.volume_count())
                        .filter(|&t| lit(t))
                        .filter(|&t| {
                            let (lo, hi) = tri_bounds(&vols, t, j);
                            let grow = Vec2::splat(2.0 * texel);
                            self.under.covers(lo, hi, 2.0 * texel) && masks.touches(j, lo - grow, hi + grow)
                        })
                        .collect();
                    let mut cut = vols.level_triangles(&keep, j);
                    let n = super::splat::splat_small(&mut cut, &self.under);
                    (cut, n)
                })
                .collect();
            let floor = self.floor_depth.and_then(|d| {
                let level = planes.iter().position(|&q| (q - d).abs() < 1e-6)? + 1;
                let keep: Vec<usize> = (0..vols.volume_count()).filter(|&t| lit(t)).collect();
                let mut cut = vols.level_triangles(&keep, level);
                let n = super::splat::splat_small(&mut cut, &Stack::floor(scene, Some(d)));
                Some((cut, n))
            });
            (slabs, floor, reflected.join().expect("reflected volumes thread"))
        });
        let (reflected, reflected_keys, reflected_volumes) = reflected;
        let (slabs, splatted): (Vec<SlabVertices>, Vec<usize>) = slabs.into_iter().unzip();
        let splatted = splatted.iter().sum::<usize>() + floor.as_ref().map_or(0, |f| f.1);
        Volumes {
            slabs,
            floor: floor.map(|f| f.0),
            splatted,
            reflected,
            reflected_volumes,
            reflected_keys,
            blocked: blocked.iter().filter(|&&b| b).count(),
        }
    }

    /// Which cells of a 32³ grid over the objects' parts above the water hold object surface.
    pub fn above_occupancy(&self) -> Option<Occupancy> {
        let m = &self.objects;
        let tris: Vec<[Vec3; 3]> = m.triangles().filter(|t| t.iter().any(|p| p.z > 0.0)).collect();
        Occupancy::new(&tris, 32)
    }

    /// The floor image's rectangle: the surface grid's extent.
    pub fn floor_rect(scene: &Scene) -> (Vec2, Vec2) {
        (scene.surface.min, scene.surface.max - scene.surface.min)
    }
}

/// A conservative occupancy grid of triangles (each marks the cells its bounding box meets):
/// culls the reflected sub-volumes that cannot meet an object.
pub(super) struct Occupancy {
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

    /// Whether the box a..b meets an occupied cell.
    pub fn touches(&self, a: Vec3, b: Vec3) -> bool {
        let hi = self.lo + self.cell * self.n as f32;
        if a.cmpgt(hi).any() || b.cmplt(self.lo).any() {
            return false;
        }
        let (i0, i1) = (self.index(a), self.index(b));
        let n = self.n;
        (i0[2]..=i1[2]).any(|z| (i0[1]..=i1[1]).any(|y| (i0[0]..=i1[0]).any(|x| self.full[(z * n + y) * n + x])))
    }
}

/// Per sample plane of the refraction stack, the cells of its image (4 × 4 texels) that the
/// sliced object images can read: `object_under.frag` looks plane j up (slabs j − 1 and j
/// read it) where the flat-water refracted sun `dir` through an object point of those slabs
/// meets the plane. A cross-section S′ whose box meets none of them lights no texel that is
/// read, so it is not drawn (fig12b's legs cover a small part of their rectangle); the texels
/// that are read get the same triangles in the same order, so the images are the same bit for
/// bit. Conservative: a triangle's part in a slab projects inside the projection of its
/// corners (the projection along `dir` onto a plane is affine), and the marks grow by a cell.
pub(super) struct PlaneMasks {
    /// Cells per side.
    n: usize,
    /// Per plane, the summed-area table of marked cells, (n + 1)² entries.
    sums: Vec<Vec<u32>>,
    rect_min: Vec2,
    cell: f32,
}

impl PlaneMasks {
    pub fn new(stack: &Stack, objects: &TriangleMesh, dir: Vec3) -> PlaneMasks {
        let n = (stack.size / 4).max(1);
        let planes = if stack.count == 0 { 0 } else { stack.count + 1 };
        let cell = stack.rect_size.x / n as f32;
        let mut marks = vec![vec![false; n * n]; planes];
        let index = |uv: Vec2| {
            let f = ((uv - stack.rect_min) / cell).floor();
            (f.x as i64, f.y as i64)
        };
        for c in objects.triangles() {
            if !c.iter().any(|q| q.z < 0.0) {
                continue;
            }
            // The slabs its depth range meets (grown as `Stack::slab_triangles`), and so the
            // planes read there.
            let d = c.map(|q| -q.z);
            let (a, b) = (d[0].min(d[1]).min(d[2]) - 1e-5, d[0].max(d[1]).max(d[2]) + 1e-5);
            let (j0, j1) = ((a - stack.off0) / stack.step, (b - stack.off0) / stack.step);
            if j1 < 0.0 || j0 > stack.count as f32 {
                continue;
            }
            let from = j0.floor().max(0.0) as usize;
            let to = (j1.floor().max(0.0) as usize).min(stack.count - 1) + 1;
            for (j, mark) in marks.iter_mut().enumerate().take(to + 1).skip(from) {
                let depth = stack.off0 + j as f32 * stack.step;
                let uv = c.map(|q| stack.uv(q + dir * ((-depth - q.z) / dir.z)));
                let (lo, hi) = (uv[0].min(uv[1]).min(uv[2]), uv[0].max(uv[1]).max(uv[2]));
                let ((x0, y0), (x1, y1)) = (index(lo), index(hi));
                let clampi = |v: i64| v.clamp(0, n as i64 - 1) as usize;
                if x1 < -1 || y1 < -1 || x0 > n as i64 || y0 > n as i64 {
                    continue;
                }
                for y in clampi(y0 - 1)..=clampi(y1 + 1) {
                    for x in clampi(x0 - 1)..=clampi(x1 + 1) {
                        mark[y * n + x] = true;
                    }
                }
            }
        }
        let sums = marks
            .iter()
            .map(|m| {
                let mut s = vec![0u32; (n + 1) * (n + 1)];
                for y in 0..n {
                    for x in 0..n {
                        s[(y + 1) * (n + 1) + x + 1] =
                            m[y * n + x] as u32 + s[y * (n + 1) + x + 1] + s[(y + 1) * (n + 1) + x]
                                - s[y * (n + 1) + x];
                    }
                }
                s
            })
            .collect();
        PlaneMasks {
            n,
            sums,
            rect_min: stack.rect_min,
            cell,
        }
    }

    /// Whether the (u, v) box lo..hi of plane `j` meets a marked cell.
    pub fn touches(&self, j: usize, lo: Vec2, hi: Vec2) -> bool {
        let Some(s) = self.sums.get(j) else {
            return false;
        };
        let n = self.n as i64;
        let f = |v: Vec2| ((v - self.rect_min) / self.cell).floor();
        let (a, b) = (f(lo), f(hi));
        let (x0, y0) = ((a.x as i64).max(0), (a.y as i64).max(0));
        let (x1, y1) = ((b.x as i64).min(n - 1), (b.y as i64).min(n - 1));
        if x0 > x1 || y0 > y1 {
            return false;
        }
        let w = self.n + 1;
        let at = |x: i64, y: i64| s[y as usize * w + x as usize] as i64;
        at(x1 + 1, y1 + 1) - at(x0, y1 + 1) - at(x1 + 1, y0) + at(x0, y0) > 0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A small triangle 1.2 m deep under a stack of 0.5 m slabs, the sun refracted at 45°: the
    /// cells where its points project along the sun onto the planes it reads (1.0 m and 1.5 m,
    /// slab 2) are marked; plane 0, the point straight under it on plane 3 (0.3 m from where
    /// the sun takes it), and a box half-way to a second triangle are not.
    #[test]
    fn plane_masks_mark_where_the_objects_look_the_caustic_up() {
        let p = crate::scene::SurfaceCausticsParams {
            planes: 4,
            spacing: 0.5,
            slice_size: 256,
            floor_size: 256,
            reflection_planes: 1,
            reflected_planes: 1,
            reflected_spacing: 0.1,
            shadow_map: 256,
        };
        let mut objects = TriangleMesh::default();
        let tri = [
            Vec3::new(-1.0, -1.0, -1.2),
            Vec3::new(-0.98, -1.0, -1.2),
            Vec3::new(-1.0, -0.98, -1.19),
        ];
        // A second, far triangle widens the stack's rectangle.
        let far = [
            Vec3::new(1.0, 1.0, -1.8),
            Vec3::new(1.02, 1.0, -1.8),
            Vec3::new(1.0, 1.02, -1.8),
        ];
        for (k, q) in tri.iter().chain(&far).enumerate() {
            objects.positions.push(*q);
            objects.normals.push(Vec3::Z);
            objects.indices.push(k as u32);
        }
        let dir = Vec3::new(1.0, 0.0, -1.0).normalize();
        let st = Stack::refraction(&p, &objects, Vec3::NEG_Z, dir);
        let masks = PlaneMasks::new(&st, &objects, dir);
        let at = |j: usize, q: Vec3| {
            let d = j as f32 * st.step;
            let uv = st.uv(q + dir * ((-d - q.z) / dir.z));
            masks.touches(j, uv, uv)
        };
        for (wa, wb) in [(0.2, 0.3), (0.5, 0.1), (0.1, 0.8), (0.0, 0.0)] {
            let q = tri[0] + (tri[1] - tri[0]) * wa + (tri[2] - tri[0]) * wb;
            assert!(at(2, q) && at(3, q), "a point of the triangle: planes 2 and 3 read it");
        }
        assert!(
            !at(0, tri[0]),
            "plane 0 is read only by slab 0, which the triangle misses"
        );
        let under = st.uv(Vec3::new(tri[0].x, tri[0].y, -1.5));
        assert!(
            !masks.touches(3, under, under),
            "straight under it: not where the sun goes"
        );
        let uv = st.uv(Vec3::new(0.0, 0.0, -0.1));
        assert!(
            !masks.touches(2, uv, uv),
            "half-way between the triangles: nothing to read"
        );
        assert!(!masks.touches(99, uv, uv), "no such plane");
    }
}
