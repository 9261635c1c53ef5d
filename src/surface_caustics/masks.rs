//! Which texels of the sample planes' caustic images the sliced object images read, so that
//! the cross-sections S′ lighting no read texel are not drawn. Conservative (a texel that can
//! be read is always marked; cells of 4 × 4 texels, grown by a cell); the texels that are read
//! get the same triangles in the same order as without it, so the images are the same bit for
//! bit. (The floor's image is read nearly everywhere the view sees through the waves, so it
//! is drawn whole.)
use glam::{Vec2, Vec3};

use super::slices::Stack;
use crate::scene::models::TriangleMesh;

/// Marks of `n` × `n` cells with a summed-area table: box queries in O(1).
struct Marks {
    n: usize,
    /// (n + 1)² entries.
    sums: Vec<u32>,
}

impl Marks {
    fn new(n: usize, marked: &[bool]) -> Marks {
        let mut s = vec![0u32; (n + 1) * (n + 1)];
        for y in 0..n {
            for x in 0..n {
                s[(y + 1) * (n + 1) + x + 1] =
                    marked[y * n + x] as u32 + s[y * (n + 1) + x + 1] + s[(y + 1) * (n + 1) + x] - s[y * (n + 1) + x];
            }
        }
        Marks { n, sums: s }
    }

    /// Whether the cells (x0..=x1, y0..=y1), clamped to the grid, hold a mark.
    fn any(&self, (x0, y0): (i64, i64), (x1, y1): (i64, i64)) -> bool {
        let n = self.n as i64;
        let (x0, y0, x1, y1) = (x0.max(0), y0.max(0), x1.min(n - 1), y1.min(n - 1));
        if x0 > x1 || y0 > y1 {
            return false;
        }
        let w = self.n + 1;
        let at = |x: i64, y: i64| self.sums[y as usize * w + x as usize] as i64;
        at(x1 + 1, y1 + 1) - at(x0, y1 + 1) - at(x1 + 1, y0) + at(x0, y0) > 0
    }
}

/// Marks the cells of the box lo..hi (cell units), grown by one cell, clamped to the grid.
fn mark_box(marked: &mut [bool], n: usize, lo: Vec2, hi: Vec2) {
    let (a, b) = (lo.floor(), hi.floor());
    if b.x < -1.0 || b.y < -1.0 || a.x > n as f32 || a.y > n as f32 {
        return;
    }
    let c = |v: f32| (v as i64).clamp(0, n as i64 - 1) as usize;
    for y in c(a.y - 1.0)..=c(b.y + 1.0) {
        for x in c(a.x - 1.0)..=c(b.x + 1.0) {
            marked[y * n + x] = true;
        }
    }
}

/// Per sample plane of the refraction stack, the cells of its image that the sliced object
/// images can read: `object_under.frag` looks plane j up (slabs j − 1 and j read it) where the
/// flat-water refracted sun `dir` through an object point of those slabs meets the plane.
/// Conservative: a triangle's part in a slab projects inside the projection of its corners
/// (the projection along `dir` onto a plane is affine).
pub(super) struct PlaneMasks {
    /// Per plane its marks.
    planes: Vec<Marks>,
    rect_min: Vec2,
    cell: f32,
}

impl PlaneMasks {
    pub(super) fn new(stack: &Stack, objects: &TriangleMesh, dir: Vec3) -> PlaneMasks {
        let n = (stack.size / 4).max(1);
        let planes = if stack.count == 0 { 0 } else { stack.count + 1 };
        let cell = stack.rect_size.x / n as f32;
        let mut marks = vec![vec![false; n * n]; planes];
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
                let uv = c.map(|q| (stack.uv(q + dir * ((-depth - q.z) / dir.z)) - stack.rect_min) / cell);
                let (lo, hi) = (uv[0].min(uv[1]).min(uv[2]), uv[0].max(uv[1]).max(uv[2]));
                mark_box(mark, n, lo, hi);
            }
        }
        PlaneMasks {
            planes: marks.iter().map(|m| Marks::new(n, m)).collect(),
            rect_min: stack.rect_min,
            cell,
        }
    }

    /// The texels of plane `j`'s tile that hold every marked cell, as (x0, y0, width, height)
    /// within the tile of `size`² texels (None: nothing marked): all that the sliced object
    /// images can read there (the stack's rectangle is square; cell c covers the texels
    /// ⌊c size / n⌋ … ⌈(c + 1) size / n⌉ − 1, and the marks are grown by a cell), so all that
    /// needs clearing.
    pub(super) fn marked_texels(&self, j: usize, size: usize) -> Option<[usize; 4]> {
        let m = self.planes.get(j)?;
        let n = m.n as i64;
        let span = |hit: &dyn Fn(i64) -> bool| {
            let first = (0..n).find(|&c| hit(c))?;
            let last = (0..n).rev().find(|&c| hit(c))?;
            let (a, b) = (first as usize * size / m.n, ((last as usize + 1) * size).div_ceil(m.n));
            Some((a, b.min(size) - a))
        };
        let (x, w) = span(&|c| m.any((c, 0), (c, n - 1)))?;
        let (y, h) = span(&|c| m.any((0, c), (n - 1, c)))?;
        Some([x, y, w, h])
    }

    /// Whether the (u, v) box lo..hi of plane `j` meets a marked cell.
    pub(super) fn touches(&self, j: usize, lo: Vec2, hi: Vec2) -> bool {
        let Some(m) = self.planes.get(j) else {
            return false;
        };
        let f = |v: Vec2| {
            let c = ((v - self.rect_min) / self.cell).floor();
            (c.x as i64, c.y as i64)
        };
        m.any(f(lo), f(hi))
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
        // The texels to clear: every texel a point of the triangle reads on plane 2 lies in
        // the box, which is a small part of the tile; plane 0 has none.
        let size = st.size;
        let [x, y, w, h] = masks.marked_texels(2, size).expect("plane 2 is read");
        assert!(w * h < size * size / 16, "{w} × {h} of {size}²");
        for (wa, wb) in [(0.2, 0.3), (0.5, 0.1), (0.1, 0.8), (0.0, 0.0), (1.0, 0.0), (0.0, 1.0)] {
            let q = tri[0] + (tri[1] - tri[0]) * wa + (tri[2] - tri[0]) * wb;
            let m = q + dir * ((-2.0 * st.step - q.z) / dir.z);
            let t = ((st.uv(m) - st.rect_min) / st.rect_size * size as f32).floor();
            let (tx, ty) = (t.x as usize, t.y as usize);
            assert!(
                (x..x + w).contains(&tx) && (y..y + h).contains(&ty),
                "texel ({tx}, {ty}) outside {x}, {y}, {w} × {h}"
            );
        }
        assert_eq!(masks.marked_texels(0, size), None);
        assert_eq!(masks.marked_texels(99, size), None);
    }
}
