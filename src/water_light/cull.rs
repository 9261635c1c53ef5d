//! Conservative culling of the sub-volumes for §4's caustics (figure 7) and shafts (§4.1),
//! and of §5's reflected sub-volumes: only geometry that cannot change a pixel is left out, so
//! the images are those of drawing every sub-volume up to the order of the float sums.
//!
//! **Scene depth per tile.** The G-buffer (normals, distance t along the viewing ray) is read
//! back once and, per [`TILE`]-pixel tile of the batching (`caustics`), the nearest and
//! farthest *view depth* z = (x − eye)·f̂ = t (d·f̂) of the objects and floor over the tile's
//! pixels is kept (f̂ the camera's forward axis; pixels with t = 0 see neither). Along one
//! viewing ray z grows with t, so a point lies in front of the pixel's surface exactly when
//! its z is smaller. A sub-volume's points have z between the smallest and largest z of its
//! six corners (it lies in their convex hull), and it covers no pixel outside its footprint
//! (`caustics`' docs, "Batching"). Both bounds are widened by [`MARGIN_REL`] |z| +
//! [`MARGIN_ABS`] against the rounding of the G-buffer's t and of the Z-buffer; they also
//! cover the caustics' faces moved out of their slab by `caustics::OVERLAP`.
//!
//! - **Caustics.** A sub-volume lights a pixel only where the pixel's object point lies inside
//!   it (step 2 sets the stencil only where a back face lies behind the object, step 3 adds
//!   light only where a front face lies in front of it). If the object points of every
//!   footprint tile are all nearer than the sub-volume's nearest corner, or all farther than
//!   its farthest, or the tile has none, it lights no pixel and is not drawn; fewer
//!   sub-volumes also pile up less on a tile, so there are fewer batches.
//! - **Shafts.** Only sub-volumes wholly off screen (the footprint's clip-plane test) or wholly
//!   under a flat floor ("Under the floor") are left out here, and tetrahedra wholly outside
//!   one clip plane in the shafts' geometry (§4): they draw no fragment, so the image is bit
//!   for bit the same. Depth culling is *not* applied to the shafts: a sub-volume behind the
//!   scene over its whole footprint adds F(t_s) on its back faces and −F(t_s) on its front
//!   faces (clamped to the scene distance), 0 in real arithmetic, but these terms are ~Q t_s
//!   and the per-pixel sum cancels them only to its rounding.
//!
//! **Under the floor.** With a flat floor (`bottom.kind = "constant"`, at z = −D over
//! `scene::geometry::floor_extent`) and a perspective camera above it, a sub-volume whose six
//! corners all lie under z = −D (the sample planes may reach below the floor) lies wholly
//! under it: every viewing ray meets the floor first, its shaft faces are all clamped to the
//! floor's distance and add 0 up to rounding, and it is left out.
//!
//! Sub-volumes carrying no light (flux 0 in every band) are skipped: their caustics add 0 and
//! their shaft radiance is 0 at every vertex.
use glam::{Mat4, Vec2, Vec3};

use super::batch::{footprint, Batch, Batcher, TILE};
use crate::illumination::IlluminationVolumes;
use crate::scene::camera::CameraFrame;

/// Relative widening of the depth bounds (module docs).
pub const MARGIN_REL: f32 = 1e-3;
/// Absolute widening of the depth bounds, metres.
pub const MARGIN_ABS: f32 = 1e-3;

/// Per tile the nearest and farthest view depth of the scene surfaces (module docs).
pub struct DepthTiles {
    /// Tiles a row.
    tiles_x: usize,
    /// Nearest surface view depth over the tile's pixels (+∞ when none).
    near: Vec<f32>,
    /// Farthest surface view depth over the tile's pixels (−∞ when none).
    far: Vec<f32>,
}

impl DepthTiles {
    /// From the read-back G-buffer (RGBA per pixel, t in w, row 0 at the bottom, `width` ×
    /// `height`) of the camera `cam`.
    pub fn from_gbuffer(gbuffer: &[f32], width: usize, height: usize, cam: &CameraFrame) -> DepthTiles {
        let (tx, ty) = (width.div_ceil(TILE), height.div_ceil(TILE));
        let mut out = DepthTiles {
            tiles_x: tx,
            near: vec![f32::INFINITY; tx * ty],
            far: vec![f32::NEG_INFINITY; tx * ty],
        };
        for y in 0..height {
            // camera_ray in glsl/common/camera.glsl: pixel centres, NDC y up as GL rows.
            let ny = (y as f32 + 0.5) / height as f32 * 2.0 - 1.0;
            for x in 0..width {
                let t = gbuffer[(y * width + x) * 4 + 3];
                let tile = (y / TILE) * tx + x / TILE;
                if t <= 0.0 {
                    continue; // no object or floor: the ray ends at the water surface
                }
                let z = if cam.orthographic {
                    t
                } else {
                    let nx = (x as f32 + 0.5) / width as f32 * 2.0 - 1.0;
                    let (ox, oy) = (nx * cam.half[0], ny * cam.half[1]);
                    // d·f̂ for d = normalize(f̂ + ox r̂ + oy û), r̂ ⟂ û ⟂ f̂.
                    t / (1.0 + ox * ox + oy * oy).sqrt()
                };
                out.near[tile] = out.near[tile].min(z);
                out.far[tile] = out.far[tile].max(z);
            }
        }
        out
    }
}

/// The sub-volumes that can add to the image.
pub struct Culled {
    /// The caustics' batches of the sub-volumes that can light an object point (module docs).
    pub batches: Vec<Batch>,
    /// Per sub-volume (`volume * planes + slab`): whether its shaft tetrahedra can add to a
    /// pixel (lit and not wholly off screen).
    pub shafts: Vec<bool>,
}

/// The view-depth bounds [lo, hi] of a sub-volume's corners (it lies in their convex hull),
/// widened against rounding (module docs).
fn depth_bounds(corners: &[Vec3; 6], cam: &CameraFrame) -> (f32, f32) {
    let (mut lo, mut hi) = (f32::INFINITY, f32::NEG_INFINITY);
    for p in corners {
        let z = (*p - cam.position).dot(cam.forward);
        lo = lo.min(z);
        hi = hi.max(z);
    }
    (
        lo - (MARGIN_REL * lo.abs() + MARGIN_ABS),
        hi + MARGIN_REL * hi.abs() + MARGIN_ABS,
    )
}

impl DepthTiles {
    /// The box `[x0, y0, x1, y1]` (tiles, inclusive) of the tiles of `tiles` where a surface
    /// point can lie at a view depth in [lo, hi]; None when there are none.
    fn meeting_box(&self, tiles: &[usize], lo: f32, hi: f32) -> Option<[usize; 4]> {
        let mut out: Option<[usize; 4]> = None;
        for &i in tiles {
            if self.near[i] <= hi && self.far[i] >= lo {
                let (x, y) = (i % self.tiles_x, i / self.tiles_x);
                out = Some(match out {
                    None => [x, y, x, y],
                    Some(r) => [r[0].min(x), r[1].min(y), r[2].max(x), r[3].max(y)],
                });
            }
        }
        out
    }
}

/// The figure-7 batches of any sub-volumes given as (index, six corners) that can light a
/// surface point of the scene depth `depth` (module docs, "Caustics"), in the order given: §5's
/// reflective caustics on the objects above the water use it with the objects' G-buffer.
pub fn caustic_batches(
    items: impl IntoIterator<Item = (usize, [Vec3; 6])>,
    view_projection: Mat4,
    cam: &CameraFrame,
    (width, height): (usize, usize),
    depth: &DepthTiles,
) -> Vec<Batch> {
    let items: Vec<(usize, [Vec3; 6])> = items.into_iter().collect();
    // The footprints on the cores (independent), then the first-fit batching in order.
    let kept = crate::parallel::map_ranges(items.len(), 512, |range| {
        let mut out = Vec::new();
        let mut tiles = Vec::new();
        for (index, corners) in &items[range] {
            let Some(near) = footprint(corners, view_projection, [width, height], &mut tiles) else {
                continue;
            };
            let (lo, hi) = depth_bounds(corners, cam);
            if let Some(lit) = depth.meeting_box(&tiles, lo, hi) {
                out.push((*index, near, tiles.clone(), lit));
            }
        }
        out
    });
    let mut batcher = Batcher::new(width, height);
    for (index, near, tiles, lit) in kept.iter().flatten() {
        batcher.push(*index, tiles, *near, *lit);
    }
    batcher.finish()
}

/// A flat floor at height `z` over the xy rectangle [min, max] (module docs, "Under the floor").
#[derive(Clone, Copy, Debug)]
pub struct Floor {
    /// Height of the floor, metres (−D).
    pub z: f32,
    /// Lower xy corner of its extent, metres.
    pub min: Vec2,
    /// Upper xy corner of its extent, metres.
    pub max: Vec2,
}

impl Floor {
    /// Whether the points (a sub-volume's corners) all lie on or under the floor, within its
    /// extent (a slab whose top is the floor's own sample plane counts: its corners there are
    /// at the floor's height exactly).
    fn holds(&self, corners: &[Vec3]) -> bool {
        corners
            .iter()
            .all(|p| p.z <= self.z && p.truncate().cmpgt(self.min).all() && p.truncate().cmplt(self.max).all())
    }
}

/// Culls and batches the lit sub-volumes of `vols` for the view `view_projection` of camera
/// `cam`, `width` × `height` pixels, against the scene depth `depth` (module docs). `caustics`:
/// whether to batch for the caustics at all. `under_floor`: a flat floor a perspective camera is
/// above (module docs, "Under the floor").
pub fn cull(
    vols: &IlluminationVolumes,
    view_projection: Mat4,
    cam: &CameraFrame,
    (width, height): (usize, usize),
    depth: &DepthTiles,
    caustics: bool,
    under_floor: Option<Floor>,
) -> Culled {
    let planes = vols.planes().len();
    let bands = vols.bands();
    let mut shafts = vec![false; vols.slab_count()];
    // The footprints on the cores, volume ranges in order (independent); then the shaft flags
    // and the first-fit batching in that order, as one loop would.
    let parts = crate::parallel::map_ranges(vols.volume_count(), 256, |range| {
        let (mut shaft, mut kept) = (Vec::new(), Vec::new());
        let mut tiles = Vec::new();
        for t in range {
            if !(0..bands).any(|b| vols.flux(t, b) > 0.0) {
                continue;
            }
            for s in 0..planes {
                let corners = vols.slab_corners(t, s);
                let Some(near) = footprint(&corners, view_projection, [width, height], &mut tiles) else {
                    continue;
                };
                let (lo, hi) = depth_bounds(&corners, cam);
                let index = t * planes + s;
                // On screen (module docs: no depth culling for the shafts), and not wholly
                // under the floor.
                shaft.push((index, under_floor.is_none_or(|f| !f.holds(&corners))));
                if let Some(lit) = caustics.then(|| depth.meeting_box(&tiles, lo, hi)).flatten() {
                    kept.push((index, near, tiles.clone(), lit));
                }
            }
        }
        (shaft, kept)
    });
    let mut batcher = Batcher::new(width, height);
    for (shaft, kept) in &parts {
        for &(index, on) in shaft {
            shafts[index] = on;
        }
        for (index, near, tiles, lit) in kept {
            batcher.push(*index, tiles, *near, *lit);
        }
    }
    let batches = batcher.finish();
    log::debug!(
        "cull: {} of {} sub-volumes kept for the shafts, {} for the caustics in {} batches",
        shafts.iter().filter(|&&k| k).count(),
        vols.slab_count(),
        batches.iter().map(|b| b.slabs.len()).sum::<usize>(),
        batches.len()
    );
    Culled { batches, shafts }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A slab between the floor's own plane and one under it is under the floor; one corner
    /// above it, or outside the floor's extent, is not.
    #[test]
    fn under_the_floor() {
        let f = Floor {
            z: -6.0,
            min: Vec2::splat(-40.0),
            max: Vec2::splat(40.0),
        };
        let slab = |top: f32, x: f32| {
            let c = [Vec2::new(x, 0.0), Vec2::new(x + 0.3, 0.0), Vec2::new(x, 0.3)];
            [
                c[0].extend(top),
                c[1].extend(top),
                c[2].extend(top),
                c[0].extend(-6.5),
                c[1].extend(-6.5),
                c[2].extend(-6.5),
            ]
        };
        assert!(f.holds(&slab(-6.0, 0.0)), "top on the floor's plane");
        assert!(!f.holds(&slab(-5.999, 0.0)), "top above the floor");
        assert!(!f.holds(&slab(-6.0, 39.9)), "past the floor's extent");
    }

    /// The box of the tiles whose depth range meets [lo, hi]; a batch's box is the union of
    /// its sub-volumes' boxes and its scissor their pixels, clipped to the image (a 10 × 7
    /// image: tiles of 4 pixels, the last row and column partial).
    #[test]
    fn lit_tiles_bound_the_batches_scissor() {
        // 3 × 2 tiles; tile (1, 0) at depth 2–3, tile (2, 1) at 5–6, the others empty.
        let mut d = DepthTiles {
            tiles_x: 3,
            near: vec![f32::INFINITY; 6],
            far: vec![f32::NEG_INFINITY; 6],
        };
        (d.near[1], d.far[1]) = (2.0, 3.0);
        (d.near[5], d.far[5]) = (5.0, 6.0);
        let all: Vec<usize> = (0..6).collect();
        assert_eq!(d.meeting_box(&all, 2.5, 2.6), Some([1, 0, 1, 0]));
        assert_eq!(d.meeting_box(&all, 0.0, 10.0), Some([1, 0, 2, 1]));
        assert_eq!(d.meeting_box(&all, 3.5, 4.5), None, "between the two depths");
        assert_eq!(d.meeting_box(&[0, 2, 3, 4], 0.0, 10.0), None, "only empty tiles");
        let mut b = Batcher::new(10, 7);
        b.push(0, &[1], false, [1, 0, 1, 0]);
        b.push(1, &[5], false, [2, 1, 2, 1]);
        let batches = b.finish();
        assert_eq!(batches.len(), 1, "disjoint footprints share a batch");
        assert_eq!(batches[0].lit_tiles, Some([1, 0, 2, 1]));
        assert_eq!(batches[0].scissor((10, 7)), Some([4, 0, 6, 7]), "clipped to the image");
        assert_eq!(Batch::default().scissor((10, 7)), None, "no bound: the whole image");
    }
}
