//! Batching for figure 7 (`caustics`' docs, "Batching"): sub-volumes whose screen footprints
//! share no tile go into one batch, first fit.
use glam::{Mat4, Vec2, Vec3, Vec4};

/// Screen tile size for the batching, pixels.
pub const TILE: usize = 4;

/// The most corners [`footprint`] takes (sub-volumes have 6).
const MAX_CORNERS: usize = 8;

/// One batch of screen-disjoint sub-volumes.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Batch {
    /// Sub-volume indices (`volume * planes + slab`).
    pub slabs: Vec<usize>,
    /// Whether a sub-volume of the batch reaches nearer than the near plane (its front faces
    /// may be clipped, leaving stencil bits set: clear after it).
    pub near: bool,
    /// The tiles where its sub-volumes can light an object point, as their bounding box
    /// `[x0, y0, x1, y1]` (tiles, inclusive; None: no bound known, the whole screen): figure
    /// 7's passes of the batch are scissored to it ([`Batch::scissor`]).
    pub lit_tiles: Option<[usize; 4]>,
}

impl Batch {
    /// The pixel rectangle `[x, y, width, height]` (from the lower left) of [`Batch::lit_tiles`]
    /// on a `width` × `height` image; None: the whole image.
    ///
    /// Exact: outside it no sub-volume of the batch can light a pixel (`water_light::cull`: the
    /// object depth of each such tile misses every one of its sub-volumes covering it), and
    /// there step 3's front faces reset every stencil bit step 2's back faces set (a closed
    /// surface; a near-clipped one is cleared after the batch, unscissored), so the scissored
    /// passes leave the same image and the same stencil.
    pub fn scissor(&self, (width, height): (usize, usize)) -> Option<[usize; 4]> {
        let [x0, y0, x1, y1] = self.lit_tiles?;
        let (x, y) = (x0 * TILE, y0 * TILE);
        Some([
            x,
            y,
            ((x1 + 1) * TILE).min(width) - x,
            ((y1 + 1) * TILE).min(height) - y,
        ])
    }
}

/// First-fit assignment of sub-volumes to batches by the tiles of their footprints (module
/// docs), for the depth-culled batching of `cull` (§4's caustics and §5's reflective
/// caustics).
pub(in crate::water_light) struct Batcher {
    /// Per tile, the batches using it: 64 per word.
    used: Vec<Vec<u64>>,
    out: Vec<Batch>,
    free: Vec<u64>,
}

impl Batcher {
    pub(in crate::water_light) fn new(width: usize, height: usize) -> Batcher {
        let (tx, ty) = (width.div_ceil(TILE), height.div_ceil(TILE));
        Batcher {
            used: vec![Vec::new(); tx * ty],
            out: Vec::new(),
            free: Vec::new(),
        }
    }

    /// Puts sub-volume `index` (footprint `tiles`, [`Batch::near`] flag `near`, the box of the
    /// tiles it can light `lit`, as [`Batch::lit_tiles`]) into the lowest batch that uses none
    /// of its tiles.
    pub(in crate::water_light) fn push(&mut self, index: usize, tiles: &[usize], near: bool, lit: [usize; 4]) {
        let (used, free) = (&mut self.used, &mut self.free);
        free.clear();
        for &i in tiles {
            let u = &used[i];
            if free.len() < u.len() {
                free.resize(u.len(), 0);
            }
            for (f, w) in free.iter_mut().zip(u) {
                *f |= w;
            }
        }
        let k = free
            .iter()
            .position(|w| *w != u64::MAX)
            .map_or(64 * free.len(), |i| 64 * i + free[i].trailing_ones() as usize);
        for &i in tiles {
            let u = &mut used[i];
            if u.len() <= k / 64 {
                u.resize(k / 64 + 1, 0);
            }
            u[k / 64] |= 1 << (k % 64);
        }
        if self.out.len() <= k {
            self.out.resize_with(k + 1, Batch::default);
        }
        let b = &mut self.out[k];
        b.slabs.push(index);
        b.near |= near;
        b.lit_tiles = Some(match b.lit_tiles {
            None => lit,
            Some(r) => [r[0].min(lit[0]), r[1].min(lit[1]), r[2].max(lit[2]), r[3].max(lit[3])],
        });
    }

    pub(in crate::water_light) fn finish(self) -> Vec<Batch> {
        self.out
    }
}

/// The tiles (`y * tiles_x + x`, into `tiles`) that the projected sub-volume may cover, and
/// whether it reaches nearer than the near plane; None when off screen.
pub(in crate::water_light) fn footprint(
    corners: &[Vec3],
    vp: Mat4,
    size: [usize; 2],
    tiles: &mut Vec<usize>,
) -> Option<bool> {
    let (tx, ty) = (size[0].div_ceil(TILE), size[1].div_ceil(TILE));
    tiles.clear();
    // Fixed-size scratch (no allocation a call: it runs for every sub-volume): up to 8 corners.
    assert!(
        corners.len() <= MAX_CORNERS,
        "footprint of more than {MAX_CORNERS} corners"
    );
    let mut clip_buf = [Vec4::ZERO; MAX_CORNERS];
    for (c, p) in clip_buf.iter_mut().zip(corners) {
        *c = vp * p.extend(1.0);
    }
    let clip = &clip_buf[..corners.len()];
    // Wholly outside one clip plane: invisible.
    for axis in 0..3 {
        if clip.iter().all(|c| c[axis] > c.w) || clip.iter().all(|c| c[axis] < -c.w) {
            return None;
        }
    }
    let near = clip.iter().any(|c| c.z < -c.w);
    if clip.iter().any(|c| c.w <= 1e-6) {
        tiles.extend(0..tx * ty); // crosses the eye plane: the whole screen
        return Some(true);
    }
    // NDC → tile units.
    let mut pts = [Vec2::ZERO; MAX_CORNERS];
    for (q, c) in pts.iter_mut().zip(clip) {
        let n = Vec2::new(c.x, c.y) / c.w;
        *q = (n * 0.5 + 0.5) * Vec2::new(size[0] as f32, size[1] as f32) / TILE as f32;
    }
    let mut hull_buf = [Vec2::ZERO; 2 * MAX_CORNERS];
    let hull = convex_hull(&mut pts[..clip.len()], &mut hull_buf);
    let margin = 1.0 / TILE as f32; // one pixel, in tiles
    let (mut lo, mut hi) = (Vec2::splat(f32::INFINITY), Vec2::splat(f32::NEG_INFINITY));
    for p in hull {
        lo = lo.min(*p);
        hi = hi.max(*p);
    }
    let clampi = |v: f32, n: usize| (v.floor() as i64).clamp(0, n as i64 - 1) as usize;
    if hi.x + margin < 0.0 || hi.y + margin < 0.0 || lo.x - margin > tx as f32 || lo.y - margin > ty as f32 {
        return None;
    }
    let (x0, x1) = (clampi(lo.x - margin, tx), clampi(hi.x + margin, tx));
    let (y0, y1) = (clampi(lo.y - margin, ty), clampi(hi.y + margin, ty));
    // Hull edges as outward half-planes n·p ≤ d (CCW hull), grown by the margin.
    let mut edge_buf = [(Vec2::ZERO, 0.0f32); 2 * MAX_CORNERS];
    let mut n_edges = 0;
    for i in 0..hull.len() {
        let (a, b) = (hull[i], hull[(i + 1) % hull.len()]);
        let e = b - a;
        if let Some(n) = Vec2::new(e.y, -e.x).try_normalize() {
            edge_buf[n_edges] = (n, n.dot(a) + margin);
            n_edges += 1;
        }
    }
    let edges = &edge_buf[..n_edges];
    for y in y0..=y1 {
        for x in x0..=x1 {
            let (a, b) = (Vec2::new(x as f32, y as f32), Vec2::new(x as f32 + 1.0, y as f32 + 1.0));
            // The tile is clear of an edge when its corner nearest the edge's inside is outside.
            let separated = edges.iter().any(|(n, d)| {
                let nearest = Vec2::new(if n.x > 0.0 { a.x } else { b.x }, if n.y > 0.0 { a.y } else { b.y });
                n.dot(nearest) > *d
            });
            if !separated {
                tiles.push(y * tx + x);
            }
        }
    }
    Some(near)
}

/// Convex hull (counter-clockwise, Andrew's monotone chain) of a few points (sorted in
/// place), written into `out` (room for twice the points); the hull's points.
fn convex_hull<'a>(p: &mut [Vec2], out: &'a mut [Vec2]) -> &'a [Vec2] {
    p.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    // Dedup in place (as Vec::dedup: equal neighbours).
    let mut m = 0;
    for i in 0..p.len() {
        if m == 0 || p[i] != p[m - 1] {
            p[m] = p[i];
            m += 1;
        }
    }
    let p = &mut p[..m];
    if p.len() < 3 {
        out[..p.len()].copy_from_slice(p);
        return &out[..p.len()];
    }
    let cross = |o: Vec2, a: Vec2, b: Vec2| (a - o).perp_dot(b - o);
    let mut h = 0;
    for pass in 0..2 {
        let start = h;
        for &q in p.iter() {
            while h >= start + 2 && cross(out[h - 2], out[h - 1], q) <= 0.0 {
                h -= 1;
            }
            out[h] = q;
            h += 1;
        }
        h -= 1;
        if pass == 0 {
            p.reverse();
        }
    }
    &out[..h]
}
