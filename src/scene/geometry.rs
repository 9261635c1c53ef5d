//! The scene's geometry as §4, §5 and their references see it: the objects cut at the
//! waterline (an albedo per vertex), the floor as a grid over the surface's extent, and the
//! floor's depth and pattern at a point. Metres, z up, the mean surface at z = 0.
use glam::{Vec2, Vec3};

use crate::scene::models::{self, TriangleMesh};
use crate::scene::{Bottom, BottomPattern, Scene};

/// Floor grid cells per side.
const FLOOR_CELLS: usize = 160;
/// The floor grid spans the surface mesh's extent grown by this factor about its centre
/// (dimensionless).
pub const FLOOR_EXTENT: f32 = 4.0;
/// Depth of the floor at (x, y) (positive metres), None without one.
pub fn floor_depth(bottom: &Bottom, p: Vec2) -> Option<f32> {
    match *bottom {
        Bottom::Infinite => None,
        Bottom::Constant { depth, .. } => Some(depth),
        Bottom::HeightMap { ref grid, .. } => Some(grid.depth(p.x, p.y)),
        Bottom::Slope {
            depth,
            origin,
            slope,
            direction,
            min_depth,
            max_depth,
            ..
        } => {
            let u = Vec2::new(direction.cos(), direction.sin());
            Some((depth + slope.tan() * u.dot(p - origin)).clamp(min_depth, max_depth))
        }
    }
}

/// The floor albedo factor at (x, y) (the ripple pattern; mirrored in `glsl/underwater/scene.frag`).
pub fn floor_pattern(bottom: &Bottom, p: Vec2) -> f32 {
    bottom
        .material()
        .map_or(1.0, |(_, pat): (_, BottomPattern)| pat.factor(p.x, p.y))
}

/// `m` cut at the mean surface z = 0 into the parts above (albedo `above`) and below
/// (`below`), with the per-vertex albedo: a triangle crossing z = 0 becomes the polygons on each
/// side (fanned into triangles); each side has its own copies of the vertices, so no triangle
/// spans both albedos. The crossing points are computed from each edge's corners in index order,
/// so the two triangles sharing an edge cut it at the same point (no cracks).
fn split_at_waterline(m: &TriangleMesh, above: f32, below: f32) -> (TriangleMesh, Vec<f32>) {
    use std::collections::HashMap;
    let mut out = TriangleMesh::default();
    let mut albedo = Vec::new();
    // (kind, a, b, side) → new index: kind 0 a vertex a, kind 1 the crossing of edge (a, b).
    let mut index: HashMap<(u8, u32, u32, bool), u32> = HashMap::new();
    let mut vertex = |key: (u8, u32, u32, bool), p: Vec3, n: Vec3, out: &mut TriangleMesh, albedo: &mut Vec<f32>| {
        *index.entry(key).or_insert_with(|| {
            out.positions.push(p);
            out.normals.push(n.normalize_or(Vec3::Z));
            albedo.push(if key.3 { below } else { above });
            (out.positions.len() - 1) as u32
        })
    };
    for t in m.indices.chunks_exact(3) {
        for side_below in [false, true] {
            // Sutherland–Hodgman against the half-space of this side (below: z < 0).
            let inside = |i: u32| (m.positions[i as usize].z < 0.0) == side_below;
            let mut poly: Vec<u32> = Vec::with_capacity(4);
            for k in 0..3 {
                let (a, b) = (t[k], t[(k + 1) % 3]);
                if inside(a) {
                    poly.push(vertex(
                        (0, a, a, side_below),
                        m.positions[a as usize],
                        m.normals[a as usize],
                        &mut out,
                        &mut albedo,
                    ));
                }
                if inside(a) != inside(b) {
                    let (lo, hi) = (a.min(b), a.max(b));
                    let (p, q) = (m.positions[lo as usize], m.positions[hi as usize]);
                    let s = p.z / (p.z - q.z);
                    let n = m.normals[lo as usize].lerp(m.normals[hi as usize], s);
                    let x = p + (q - p) * s;
                    poly.push(vertex(
                        (1, lo, hi, side_below),
                        Vec3::new(x.x, x.y, 0.0),
                        n,
                        &mut out,
                        &mut albedo,
                    ));
                }
            }
            for k in 1..poly.len().saturating_sub(1) {
                out.indices.extend([poly[0], poly[k], poly[k + 1]]);
            }
        }
    }
    (out, albedo)
}

/// The objects (merged, with a scalar albedo per vertex) and the floor, world space, metres.
#[derive(Clone, Debug, Default)]
pub struct SceneGeometry {
    /// Every object's mesh, merged, cut at the waterline where its albedo differs below it.
    pub objects: TriangleMesh,
    /// Lambertian albedo per vertex of `objects`.
    pub object_albedo: Vec<f32>,
    /// The floor as a grid over [`floor_extent`], None for infinitely deep water.
    pub floor: Option<TriangleMesh>,
}

impl SceneGeometry {
    /// The scene's objects (loaded from their models) and floor.
    pub fn build(scene: &Scene) -> Result<SceneGeometry, crate::Error> {
        SceneGeometry::build_with(scene, &models::ModelCache::default())
    }

    /// [`SceneGeometry::build`] with the objects' models taken from `cache` where it holds
    /// them.
    pub fn build_with(scene: &Scene, cache: &models::ModelCache) -> Result<SceneGeometry, crate::Error> {
        let mut g = SceneGeometry::default();
        for o in &scene.objects {
            let m = cache.placed(o)?;
            match o.albedo_below_water {
                Some(below) if below != o.albedo => {
                    let (m, albedo) = split_at_waterline(&m, o.albedo, below);
                    g.object_albedo.extend(albedo);
                    g.objects.append(&m);
                }
                _ => {
                    g.object_albedo.extend(std::iter::repeat_n(o.albedo, m.positions.len()));
                    g.objects.append(&m);
                }
            }
        }
        g.floor = floor_mesh(scene);
        Ok(g)
    }

    /// Bounds of the objects, None without objects.
    pub fn object_bounds(&self) -> Option<(Vec3, Vec3)> {
        (self.objects.triangle_count() > 0).then(|| self.objects.bounds())
    }
}

/// The floor grid's xy extent: the surface's grown by `FLOOR_EXTENT` about its centre (min, max).
pub fn floor_extent(scene: &Scene) -> (Vec2, Vec2) {
    let (lo, hi) = (scene.surface.min, scene.surface.max);
    let (c, h) = ((lo + hi) * 0.5, (hi - lo) * 0.5 * FLOOR_EXTENT);
    (c - h, c + h)
}

/// The floor as a `FLOOR_CELLS`² grid over [`floor_extent`].
fn floor_mesh(scene: &Scene) -> Option<TriangleMesh> {
    floor_depth(&scene.bottom, Vec2::ZERO)?;
    let (lo, hi) = floor_extent(scene);
    let (c, h) = ((lo + hi) * 0.5, (hi - lo) * 0.5);
    let n = FLOOR_CELLS;
    let mut m = TriangleMesh::default();
    let at = |i: usize, j: usize| {
        let p = c - h + 2.0 * h * Vec2::new(i as f32, j as f32) / n as f32;
        p.extend(-floor_depth(&scene.bottom, p).unwrap_or(0.0))
    };
    for j in 0..=n {
        for i in 0..=n {
            m.positions.push(at(i, j));
        }
    }
    for j in 0..n {
        for i in 0..n {
            let v = |a: usize, b: usize| (b * (n + 1) + a) as u32;
            m.indices.extend([
                v(i, j),
                v(i + 1, j),
                v(i + 1, j + 1),
                v(i, j),
                v(i + 1, j + 1),
                v(i, j + 1),
            ]);
        }
    }
    m.normals = models::smooth_normals(&m.positions, &m.indices);
    Some(m)
}

#[cfg(test)]
mod waterline_tests {
    use super::*;

    /// A square from z = −1 to z = 1 (two triangles, one edge across z = 0 shared), cut at z = 0.
    #[test]
    fn cutting_at_the_waterline_keeps_the_surface_and_splits_the_albedo() {
        let m = TriangleMesh {
            positions: vec![
                Vec3::new(0.0, 0.0, -1.0),
                Vec3::new(1.0, 0.0, -1.0),
                Vec3::new(1.0, 0.0, 1.0),
                Vec3::new(0.0, 0.0, 1.0),
            ],
            normals: vec![Vec3::NEG_Y; 4],
            indices: vec![0, 1, 2, 0, 2, 3],
        };
        let (cut, albedo) = split_at_waterline(&m, 0.7, 0.2);
        assert_eq!(cut.positions.len(), albedo.len());
        let area = |t: &[u32]| {
            let p = |k: usize| cut.positions[t[k] as usize];
            0.5 * (p(1) - p(0)).cross(p(2) - p(0)).length()
        };
        let (mut above, mut below) = (0.0, 0.0);
        for t in cut.indices.chunks_exact(3) {
            let a: Vec<f32> = t.iter().map(|&i| albedo[i as usize]).collect();
            assert!(a.iter().all(|&x| x == a[0]), "one albedo a triangle");
            let z: Vec<f32> = t.iter().map(|&i| cut.positions[i as usize].z).collect();
            if a[0] == 0.2 {
                assert!(z.iter().all(|&z| z <= 0.0), "below: {z:?}");
                below += area(t);
            } else {
                assert!(z.iter().all(|&z| z >= 0.0), "above: {z:?}");
                above += area(t);
            }
            // The winding is kept (normal along −y, as the original).
            let p = |k: usize| cut.positions[t[k] as usize];
            assert!((p(1) - p(0)).cross(p(2) - p(0)).y < 0.0);
        }
        assert!(
            (above - 1.0f32).abs() < 1e-6 && (below - 1.0f32).abs() < 1e-6,
            "{above} {below}"
        );
        // The shared diagonal is cut at one point: both triangles use it (no crack).
        let on_water: Vec<Vec3> = cut.positions.iter().copied().filter(|p| p.z == 0.0).collect();
        let distinct: Vec<Vec3> = on_water.iter().fold(Vec::new(), |mut v, p| {
            if !v.contains(p) {
                v.push(*p);
            }
            v
        });
        assert_eq!(
            distinct.len(),
            3,
            "x = 0, the diagonal's midpoint and x = 1: {distinct:?}"
        );
    }
}
