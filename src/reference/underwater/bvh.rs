//! A bounding-volume hierarchy over triangles (median split on the longest axis) with exact
//! Möller–Trumbore ray–triangle intersection: the reference's ray casting against objects and
//! the floor.
use glam::Vec3;

#[derive(Clone, Copy, Debug)]
pub(crate) struct Hit {
    pub(crate) t: f32,
    pub(crate) tri: usize,
    /// Barycentric weights of corners 1 and 2 (corner 0: 1 − u − v).
    pub(crate) u: f32,
    pub(crate) v: f32,
}

struct Node {
    lo: Vec3,
    hi: Vec3,
    /// Leaf: range into `order` (count > 0); inner (count = 0): children `left`, `right`.
    start: usize,
    count: usize,
    left: usize,
    right: usize,
}

pub(crate) struct Bvh {
    pub(crate) tris: Vec<[Vec3; 3]>,
    order: Vec<usize>,
    nodes: Vec<Node>,
}

const LEAF: usize = 4;

impl Bvh {
    pub(crate) fn new(tris: Vec<[Vec3; 3]>) -> Bvh {
        let mut b = Bvh {
            order: (0..tris.len()).collect(),
            tris,
            nodes: Vec::new(),
        };
        if !b.tris.is_empty() {
            b.build(0, b.tris.len());
        }
        b
    }

    fn bounds(&self, start: usize, count: usize) -> (Vec3, Vec3) {
        let mut lo = Vec3::splat(f32::INFINITY);
        let mut hi = Vec3::splat(f32::NEG_INFINITY);
        for &i in &self.order[start..start + count] {
            for p in self.tris[i] {
                lo = lo.min(p);
                hi = hi.max(p);
            }
        }
        (lo, hi)
    }

    fn build(&mut self, start: usize, count: usize) -> usize {
        let (lo, hi) = self.bounds(start, count);
        let id = self.nodes.len();
        self.nodes.push(Node {
            lo,
            hi,
            start,
            count,
            left: 0,
            right: 0,
        });
        if count <= LEAF {
            return id;
        }
        let ext = hi - lo;
        let axis = if ext.x >= ext.y && ext.x >= ext.z {
            0
        } else if ext.y >= ext.z {
            1
        } else {
            2
        };
        let tris = &self.tris;
        let centre = |i: usize| (tris[i][0][axis] + tris[i][1][axis] + tris[i][2][axis]) / 3.0;
        let mid = count / 2;
        self.order[start..start + count].select_nth_unstable_by(mid, |&a, &b| centre(a).total_cmp(&centre(b)));
        self.nodes[id].count = 0;
        let l = self.build(start, mid);
        let r = self.build(start + mid, count - mid);
        self.nodes[id].left = l;
        self.nodes[id].right = r;
        id
    }

    /// Nearest hit with t in (t_min, t_max).
    pub(crate) fn intersect(&self, o: Vec3, d: Vec3, t_min: f32, t_max: f32) -> Option<Hit> {
        if self.nodes.is_empty() {
            return None;
        }
        let inv = d.recip();
        let mut best: Option<Hit> = None;
        let mut t_far = t_max;
        let mut stack = vec![0usize];
        while let Some(n) = stack.pop() {
            let node = &self.nodes[n];
            let (a, b) = ((node.lo - o) * inv, (node.hi - o) * inv);
            let (t0, t1) = (a.min(b).max_element().max(t_min), a.max(b).min_element().min(t_far));
            if t0 > t1 || t0.is_nan() {
                continue;
            }
            if node.count > 0 {
                for &i in &self.order[node.start..node.start + node.count] {
                    if let Some((t, u, v)) = triangle(o, d, self.tris[i]) {
                        if t > t_min && t < t_far {
                            t_far = t;
                            best = Some(Hit { t, tri: i, u, v });
                        }
                    }
                }
            } else {
                stack.push(node.left);
                stack.push(node.right);
            }
        }
        best
    }
}

/// Möller–Trumbore: (t, u, v) of the ray's hit with the triangle, None if it misses.
pub(crate) fn triangle(o: Vec3, d: Vec3, p: [Vec3; 3]) -> Option<(f32, f32, f32)> {
    let (e1, e2) = (p[1] - p[0], p[2] - p[0]);
    let pv = d.cross(e2);
    let det = e1.dot(pv);
    if det.abs() < 1e-12 {
        return None;
    }
    let inv = 1.0 / det;
    let tv = o - p[0];
    let u = tv.dot(pv) * inv;
    if !(0.0..=1.0).contains(&u) {
        return None;
    }
    let qv = tv.cross(e1);
    let v = d.dot(qv) * inv;
    if v < 0.0 || u + v > 1.0 {
        return None;
    }
    Some((e2.dot(qv) * inv, u, v))
}
