//! The closed surface the figure-7 stencil passes draw for a sub-volume (`caustics`' docs,
//! "Stencil surface"): the convex hull of its six corners.
//!
//! A sub-volume's rays are straight, so at a height z its cross-section is the triangle of the
//! three points where its rays reach z, and the sub-volume is swept by those triangles: its
//! sides are ruled (bilinear) patches between pairs of rays, not planes, wherever the rays of
//! a side are not parallel — most near a focus, where they cross. Two triangles cannot bound
//! such a patch from both sides, so the sub-volume's own 8 triangles leave slivers of its
//! cross-sections outside them (and take in slivers of the neighbours'), and a slab holding a
//! focus (an hourglass) is wound inward on one side of it. The convex hull of the six corners
//! contains every cross-section between the slab's planes (their corners lie on the segments
//! between the slab's top and bottom corners), is closed and outward, and its footprint is
//! the convex hull the batching already bounds (`batch::footprint`).
use glam::{DVec3, Vec3};

/// Appends to `out` the faces of the convex hull of `p` (indices into `p`, counter-clockwise
/// seen from outside). Every triangle of three corners that has the other three on or inside
/// its plane is a face (within a rounding tolerance, so nearly coplanar corners may give a
/// quad both of its triangulations: the stencil passes only count a face once a pixel), and
/// triangles of collinear corners are skipped; in general position that is the hull's 8
/// triangles.
pub(super) fn convex_hull(p: &[Vec3; 6], out: &mut Vec<[u32; 3]>) {
    let centre = p.iter().map(|v| v.as_dvec3()).sum::<DVec3>() / 6.0;
    let q = p.map(|v| v.as_dvec3() - centre);
    let scale = q.iter().map(|v| v.length()).fold(0.0, f64::max);
    if scale == 0.0 {
        return;
    }
    for i in 0..6 {
        for j in i + 1..6 {
            for k in j + 1..6 {
                let n = (q[j] - q[i]).cross(q[k] - q[i]);
                let len = n.length();
                if len <= 1e-12 * scale * scale {
                    continue;
                }
                // Signed distances of the other corners from the plane, × |n|; the tolerance
                // (1e-6 of the slab's size) covers the rounding of f32 corners.
                let tol = 1e-6 * scale * len;
                let (mut below, mut above) = (true, true);
                for (m, qm) in q.iter().enumerate() {
                    if m != i && m != j && m != k {
                        let s = n.dot(*qm - q[i]);
                        below &= s <= tol;
                        above &= s >= -tol;
                    }
                }
                let (i, j, k) = (i as u32, j as u32, k as u32);
                if below {
                    out.push([i, j, k]);
                } else if above {
                    out.push([i, k, j]);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Signed volume enclosed by the faces (divergence theorem).
    fn volume(p: &[Vec3; 6], faces: &[[u32; 3]]) -> f64 {
        faces
            .iter()
            .map(|f| {
                let [a, b, c] = f.map(|i| p[i as usize].as_dvec3());
                a.dot(b.cross(c)) / 6.0
            })
            .sum()
    }

    /// How many faces the ray x + t d, t > 0, crosses, and whether each crossing leaves the
    /// solid (the face's normal along d).
    fn crossings(p: &[Vec3; 6], faces: &[[u32; 3]], x: Vec3, d: Vec3) -> (usize, bool) {
        let (mut n, mut outward) = (0, true);
        for f in faces {
            let [a, b, c] = f.map(|i| p[i as usize].as_dvec3());
            let (x, d) = (x.as_dvec3(), d.as_dvec3());
            let (e1, e2) = (b - a, c - a);
            let h = d.cross(e2);
            let det = e1.dot(h);
            if det.abs() < 1e-12 {
                continue;
            }
            let s = x - a;
            let u = s.dot(h) / det;
            let q = s.cross(e1);
            let v = d.dot(q) / det;
            let t = e2.dot(q) / det;
            if u >= 0.0 && v >= 0.0 && u + v <= 1.0 && t > 0.0 {
                n += 1;
                outward &= e1.cross(e2).dot(d) > 0.0;
            }
        }
        (n, outward)
    }

    /// Points of the cross-sections of the slab `p` (corners v and v + 3 on one ray) at 11
    /// heights between its planes (a hair inside them), inside and on the edges.
    fn cross_section_points(p: &[Vec3; 6]) -> Vec<Vec3> {
        let mut out = Vec::new();
        for s in 0..=10 {
            let s = (s as f32 / 10.0).clamp(1e-3, 1.0 - 1e-3);
            let x = [0, 1, 2].map(|v| p[v].lerp(p[v + 3], s));
            for (a, b) in [(0.2, 0.3), (0.0, 0.0), (1.0, 0.0), (0.45, 0.45), (0.0, 0.5), (0.5, 0.5)] {
                // Pulled a hair toward the centroid: on an edge is on the hull's boundary.
                let y = x[0] + (x[1] - x[0]) * a + (x[2] - x[0]) * b;
                out.push(y.lerp((x[0] + x[1] + x[2]) / 3.0, 1e-3));
            }
        }
        out
    }

    const DIRECTIONS: [Vec3; 5] = [
        Vec3::new(0.0, 0.0, 1.0),
        Vec3::new(0.0, 0.0, -1.0),
        Vec3::new(0.3, 0.7, 0.2),
        Vec3::new(-0.8, 0.1, -0.4),
        Vec3::new(0.05, -0.9, 0.6),
    ];

    /// A slab whose rays twist (the side patches not planar) and one holding a focus (its
    /// bottom triangle flipped): 8 outward faces, and every ray from a point of a
    /// cross-section between the planes leaves through exactly one of them.
    #[test]
    fn the_hull_holds_every_cross_section() {
        let top = [
            Vec3::new(0.0, 0.0, -1.0),
            Vec3::new(1.0, 0.0, -1.0),
            Vec3::new(0.0, 1.0, -1.0),
        ];
        let twisted = [
            Vec3::new(0.3, -0.2, -1.5),
            Vec3::new(0.9, 0.4, -1.5),
            Vec3::new(-0.1, 0.8, -1.5),
        ];
        let focused = [
            Vec3::new(0.6, 0.5, -1.5),
            Vec3::new(0.1, 0.45, -1.5),
            Vec3::new(0.5, 0.1, -1.5),
        ];
        for bottom in [twisted, focused] {
            let p = [top[0], top[1], top[2], bottom[0], bottom[1], bottom[2]];
            let mut faces = Vec::new();
            convex_hull(&p, &mut faces);
            assert_eq!(faces.len(), 8, "{faces:?}");
            assert!(volume(&p, &faces) > 0.0, "outward");
            for x in cross_section_points(&p) {
                for d in DIRECTIONS {
                    assert_eq!(crossings(&p, &faces, x, d), (1, true), "{x} along {d}");
                }
            }
        }
    }

    /// Under a flat sea the rays are parallel and the sides planar: each side quad comes with
    /// both its triangulations (14 faces), and every ray from inside still leaves through a
    /// face, outward.
    #[test]
    fn planar_sides_are_covered() {
        let d = Vec3::new(-0.2, 0.0, -0.5);
        let top = [
            Vec3::new(0.0, 0.0, -1.0),
            Vec3::new(1.0, 0.0, -1.0),
            Vec3::new(0.0, 1.0, -1.0),
        ];
        let p = [top[0], top[1], top[2], top[0] + d, top[1] + d, top[2] + d];
        let mut faces = Vec::new();
        convex_hull(&p, &mut faces);
        assert_eq!(faces.len(), 2 + 3 * 4, "{faces:?}");
        for x in cross_section_points(&p) {
            for d in DIRECTIONS {
                let (n, outward) = crossings(&p, &faces, x, d);
                assert!(n >= 1 && outward, "{x} along {d}: {n} crossings");
            }
        }
    }
}
