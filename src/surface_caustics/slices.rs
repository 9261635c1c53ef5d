//! The sliced object images' frames (§5.1, §5.2): where each stack of slabs lies, how a world
//! point maps to a texel, and the uniforms that `glsl/surface_caustics/slice.vert` (drawing
//! into a slice) and `stacks.glsl` (looking a slice up from the surface) take.
//!
//! A stack is `count` slabs along a unit axis n, slab j between offsets off0 + j·step and
//! off0 + (j+1)·step (offset = x·n). Its image plane is spanned by unit u, v ⟂ n; each slab's
//! image covers the same square rectangle of (u, v) with `size`² texels, the slabs' tiles
//! stacked vertically in one atlas (tile j = rows j·size … (j+1)·size − 1).
//!
//! - **Under the water** (refraction mapping): n = −z (offset = depth), off0 = 0, step = Δ: slab
//!   k is the part of the objects between the sample planes at depths kΔ and (k+1)Δ; its
//!   caustic light comes from the illumination volumes cut at those two planes, interpolated in
//!   depth (tiles k and k + 1 of the caustic atlas, which has one tile more than the images).
//!   Only slabs down to the objects' deepest point are drawn. The images are projected along `proj`, the
//!   camera's forward direction refracted by the flat surface (−z where that does not go down
//!   by more than 0.05, as the thesis's straight-down images): u = (1, 0, −p_x/p_z), v = (0, 1,
//!   −p_y/p_z), so (q·u, q·v) is where the line through q along `proj` meets z = 0 (an oblique
//!   projection; u, v are neither unit nor ⟂ n). A refracted viewing ray runs nearly along
//!   `proj`, so a face turned to the eye is seen in its slab's image as the ray sees it, where
//!   straight down a steep face is a thin ring the rays slip past at the planes. The rectangle
//!   holds the submerged surface's (u, v) and the caustic lookups of `object_under.frag` (taken
//!   up to Δ away along the refracted sun, at the slab's two planes).
//! - **Above the water** (reflection mapping): n = the camera's forward direction made
//!   horizontal, v = z, u = v × n; the slabs split the objects' parts above z = 0 along n into
//!   `reflection_planes` equal parts. Seen along n they are what a reflected ray travelling
//!   away from the camera meets.
use glam::{Vec2, Vec3};

use crate::gl::Texture2d;
use crate::scene::models::TriangleMesh;
use crate::scene::SurfaceCausticsParams;

/// Margin around the objects' rectangle, in texels.
const MARGIN_TEXELS: f32 = 2.0;

/// How far past its two planes a slab's image still takes object surface, metres: a surface
/// lying on a sample plane is clipped by one slab's far plane and dropped by the other's
/// fragment test when rounding puts its interpolated offset a hair on the wrong side of the
/// plane in both (a horizontal plate exactly on a plane was black); within the seam both
/// slabs hold it, and both give it the same light (the plane's own caustic, `object_under.frag`).
pub(super) const SEAM: f32 = 1e-5;

/// One stack of slabs and its images (module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Stack {
    /// Image-plane axes: a point's (u, v) is (x·u, x·v), metres.
    pub u: Vec3,
    pub v: Vec3,
    /// The slabs' unit axis: a point's offset is x·n, metres.
    pub n: Vec3,
    /// The direction the images are projected along (unit; the side of a surface seen in an
    /// image is the one facing −proj): the refracted view under the water, n above it.
    pub proj: Vec3,
    /// The images' square rectangle in (u, v), metres: lower corner and size (both
    /// components of the size equal).
    pub rect_min: Vec2,
    pub rect_size: Vec2,
    /// Slab j spans offsets off0 + j·step … off0 + (j+1)·step, metres.
    pub off0: f32,
    pub step: f32,
    /// Slabs holding object surface (0: an empty stack, nothing to look up).
    pub count: usize,
    /// Texels per side of one slab's image.
    pub size: usize,
}

/// Square rectangle covering `lo..hi` with a margin of `MARGIN_TEXELS` texels of `size`.
fn square(lo: Vec2, hi: Vec2, size: usize) -> (Vec2, Vec2) {
    let side = (hi - lo).max_element().max(1e-3);
    let side = side * (1.0 + 2.0 * MARGIN_TEXELS / size as f32);
    let centre = (lo + hi) * 0.5;
    (centre - Vec2::splat(side * 0.5), Vec2::splat(side))
}

impl Stack {
    fn empty(u: Vec3, v: Vec3, n: Vec3, proj: Vec3, size: usize) -> Stack {
        Stack {
            u,
            v,
            n,
            proj,
            rect_min: Vec2::ZERO,
            rect_size: Vec2::ONE,
            off0: 0.0,
            step: 1.0,
            count: 0,
            size,
        }
    }

    /// The direction the refraction stack's images are projected along: the camera's
    /// `forward` refracted into the water (index ratio 1/`n_path`), −z where it would not go
    /// down by more than 0.05 (the same rule as `reference::surface_caustics::Lookup::Oblique`).
    pub(super) fn refraction_direction(forward: Vec3, n_path: f32) -> Vec3 {
        crate::optics::interface::refract(forward.normalize(), Vec3::Z, 1.0 / n_path)
            .filter(|t| t.z < -0.05)
            .unwrap_or(Vec3::NEG_Z)
    }

    /// The refraction stack of the objects' parts under z = 0 (at most `p.planes` slabs;
    /// parts deeper than planes × spacing are not represented, see [`Stack::uncovered_depth`]),
    /// its images projected along `proj` (unit, going down: [`Stack::refraction_direction`]),
    /// with room for caustic lookups along the refracted sun `sun` (unit, going down).
    pub(super) fn refraction(p: &SurfaceCausticsParams, objects: &TriangleMesh, proj: Vec3, sun: Vec3) -> Stack {
        let n = Vec3::NEG_Z;
        let u = Vec3::new(1.0, 0.0, -proj.x / proj.z);
        let v = Vec3::new(0.0, 1.0, -proj.y / proj.z);
        // The submerged surface: the vertices under z = 0 and where edges cross z = 0.
        let mut under: Vec<Vec3> = objects.positions.iter().copied().filter(|q| q.z < 0.0).collect();
        for t in objects.triangles() {
            for (a, b) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
                if (a.z < 0.0) != (b.z < 0.0) {
                    under.push(a + (b - a) * (a.z / (a.z - b.z)));
                }
            }
        }
        if under.is_empty() {
            return Stack::empty(u, v, n, proj, p.slice_size);
        }
        let (mut lo, mut hi) = (Vec2::splat(f32::INFINITY), Vec2::splat(f32::NEG_INFINITY));
        let mut deepest: f32 = 0.0;
        for q in &under {
            let uv = Vec2::new(q.dot(u), q.dot(v));
            lo = lo.min(uv);
            hi = hi.max(uv);
            deepest = deepest.max(-q.z);
        }
        // A point looks its caustic up where the refracted sun through it meets its slab's two
        // sample planes, up to Δ away: (u, v) moved by up to Δ |s_xy/s_z − p_xy/p_z|.
        let reach = (sun.truncate() / sun.z - proj.truncate() / proj.z).abs() * p.spacing;
        let (rect_min, rect_size) = square(lo - reach, hi + reach, p.slice_size);
        let count = ((deepest / p.spacing).ceil() as usize).clamp(1, p.planes);
        Stack {
            u,
            v,
            n,
            proj,
            rect_min,
            rect_size,
            off0: 0.0,
            step: p.spacing,
            count,
            size: p.slice_size,
        }
    }

    /// How far below the stack's last slab the objects reach (0 when they are all covered).
    pub(super) fn uncovered_depth(&self, objects: &TriangleMesh) -> f32 {
        let deepest = objects.positions.iter().map(|q| -q.z).fold(0.0, f32::max);
        (deepest - (self.off0 + self.count as f32 * self.step)).max(0.0)
    }

    /// The reflection stack of the objects' parts above z = 0, split along the horizontal
    /// `forward` direction of the camera.
    pub(super) fn reflection(p: &SurfaceCausticsParams, objects: &TriangleMesh, forward: Vec3) -> Stack {
        let n = Vec3::new(forward.x, forward.y, 0.0).try_normalize().unwrap_or(Vec3::X);
        let v = Vec3::Z;
        let u = v.cross(n);
        let above: Vec<Vec3> = objects.positions.iter().copied().filter(|q| q.z > 0.0).collect();
        if above.is_empty() {
            return Stack::empty(u, v, n, n, p.slice_size);
        }
        let (mut lo, mut hi) = (Vec2::splat(f32::INFINITY), Vec2::splat(f32::NEG_INFINITY));
        let (mut omin, mut omax) = (f32::INFINITY, f32::NEG_INFINITY);
        for q in &above {
            let uv = Vec2::new(q.dot(u), q.z);
            lo = lo.min(uv);
            hi = hi.max(uv);
            omin = omin.min(q.dot(n));
            omax = omax.max(q.dot(n));
        }
        lo.y = 0.0;
        let (rect_min, rect_size) = square(lo, hi, p.slice_size);
        let pad = 1e-4 * (omax - omin).max(1e-3);
        let count = p.reflection_planes;
        Stack {
            u,
            v,
            n,
            proj: n,
            rect_min,
            rect_size,
            off0: omin - pad,
            step: (omax - omin + 2.0 * pad) / count as f32,
            count,
            size: p.slice_size,
        }
    }

    /// The floor's image: one slab down to the floor at `depth` (1 m without one), seen
    /// straight down over the surface mesh's rectangle, `floor_size`² texels.
    pub(super) fn floor(scene: &crate::scene::Scene, depth: Option<f32>) -> Stack {
        let (rect_min, rect_size) = floor_rect(scene);
        Stack {
            u: Vec3::X,
            v: Vec3::Y,
            n: Vec3::NEG_Z,
            proj: Vec3::NEG_Z,
            rect_min,
            rect_size,
            off0: 0.0,
            step: depth.unwrap_or(1.0),
            count: 1,
            size: scene.surface_caustics.floor_size,
        }
    }

    /// The triangles of `mesh` each slab can hold: per slab j the index triples of the triangles
    /// whose offset range meets [lo, hi) and that reach the stack's side of the water (below
    /// z = 0 for `under`, above it otherwise), appended to `out`; returns per slab (first index,
    /// index count) in `out`. A slab's pass then draws its range instead of the whole mesh
    /// (the near and far planes and the fragment tests still clip to the slab exactly).
    pub(super) fn slab_triangles(&self, mesh: &TriangleMesh, under: bool, out: &mut Vec<u32>) -> Vec<(usize, usize)> {
        // Per slab the triangles meeting it: each triangle's offset range (grown by 10 µm, for
        // fragments interpolated a rounding past a corner) gives its first and last slab.
        let mut per_slab: Vec<Vec<u32>> = vec![Vec::new(); self.count];
        if self.count > 0 {
            let last = self.count as f32 - 1.0;
            for (t, c) in mesh.triangles().enumerate() {
                let reaches = if under {
                    c.iter().any(|q| q.z < 0.0)
                } else {
                    c.iter().any(|q| q.z > 0.0)
                };
                if !reaches {
                    continue;
                }
                let o = c.map(|q| q.dot(self.n));
                let (a, b) = (o[0].min(o[1]).min(o[2]) - 1e-5, o[0].max(o[1]).max(o[2]) + 1e-5);
                let (j0, j1) = ((a - self.off0) / self.step, (b - self.off0) / self.step);
                if j1 < 0.0 || j0 > last + 1.0 {
                    continue;
                }
                let (from, to) = (j0.floor().max(0.0) as usize, j1.floor().min(last) as usize);
                for slab in &mut per_slab[from..=to] {
                    slab.extend_from_slice(&mesh.indices[3 * t..3 * t + 3]);
                }
            }
        }
        per_slab
            .into_iter()
            .map(|tris| {
                let first = out.len();
                out.extend(tris);
                (first, out.len() - first)
            })
            .collect()
    }

    /// Offsets [lo, hi) of slab j.
    pub(super) fn slab(&self, j: usize) -> (f32, f32) {
        (self.off0 + j as f32 * self.step, self.off0 + (j + 1) as f32 * self.step)
    }

    /// Whether `p`'s (u, v) lies in the rectangle (grown by `grow` metres).
    pub(super) fn covers(&self, lo: Vec2, hi: Vec2, grow: f32) -> bool {
        let (a, b) = (self.rect_min - grow, self.rect_min + self.rect_size + grow);
        lo.x < b.x && lo.y < b.y && hi.x > a.x && hi.y > a.y
    }

    /// (u, v) of a world point.
    pub(super) fn uv(&self, p: Vec3) -> Vec2 {
        Vec2::new(p.dot(self.u), p.dot(self.v))
    }

    /// The uniforms of `slice.vert` for drawing into tile `tile` of `tiles`, the whole stack's
    /// offsets (a slab beyond each end) mapped to the depth range.
    pub(super) fn slice_uniforms(&self, tile: usize, tiles: usize) -> SliceUniforms {
        let depth = (
            self.off0 - self.step,
            self.off0 + (self.count.max(1) + 1) as f32 * self.step,
        );
        self.uniforms(tile, tiles, depth, false)
    }

    /// As [`Stack::slice_uniforms`] for drawing the objects of slab `tile` only: the slab's
    /// offsets grown by [`SEAM`] map to the depth range and geometry outside it is clipped by
    /// the near and far planes (no fragment shaded outside the slab and its seams).
    pub(super) fn slab_uniforms(&self, tile: usize, tiles: usize) -> SliceUniforms {
        let (lo, hi) = self.slab(tile);
        self.uniforms(tile, tiles, (lo - SEAM, hi + SEAM), true)
    }

    fn uniforms(&self, tile: usize, tiles: usize, (near, far): (f32, f32), clip: bool) -> SliceUniforms {
        SliceUniforms {
            frame_u: self.u,
            frame_v: self.v,
            frame_n: self.n,
            rect_min: self.rect_min,
            rect_size: self.rect_size,
            offset_range: [near, far],
            tiles: tiles as i32,
            tile: tile as i32,
            clip_slab: clip as i32,
        }
    }

    /// The uniforms of `stacks.glsl`'s lookup in the refraction stack, whose images are the
    /// atlases `img` (radiance) and `aux` (offset, coverage).
    pub(super) fn under_lookup<'a>(&self, img: &'a Texture2d, aux: &'a Texture2d) -> UnderStackUniforms<'a> {
        UnderStackUniforms {
            under_img: img,
            under_aux: aux,
            under_u: self.u,
            under_v: self.v,
            under_n: self.n,
            under_rect_min: self.rect_min,
            under_rect_size: self.rect_size,
            under_off: [self.off0, self.step],
            under_count: self.count as i32,
            under_size: self.size as i32,
        }
    }

    /// The same for the reflection stack.
    pub(super) fn above_lookup<'a>(&self, img: &'a Texture2d, aux: &'a Texture2d) -> AboveStackUniforms<'a> {
        AboveStackUniforms {
            above_img: img,
            above_aux: aux,
            above_u: self.u,
            above_v: self.v,
            above_n: self.n,
            above_rect_min: self.rect_min,
            above_rect_size: self.rect_size,
            above_off: [self.off0, self.step],
            above_count: self.count as i32,
            above_size: self.size as i32,
        }
    }
}

/// The floor's caustic target's rectangle (metres, min and size): the surface grid's extent.
pub(super) fn floor_rect(scene: &crate::scene::Scene) -> (Vec2, Vec2) {
    (scene.surface.min, scene.surface.max - scene.surface.min)
}

crate::uniforms! {
    /// The uniforms of `glsl/surface_caustics/slice.vert`: the orthographic projection of a
    /// stack onto one tile of its atlas.
    #[derive(Clone, Copy)]
    pub(super) struct SliceUniforms {
        /// Image-plane axes (a point's (u, v) is (x·u, x·v), metres) and the slabs' unit axis.
        pub frame_u: Vec3,
        pub frame_v: Vec3,
        pub frame_n: Vec3,
        /// The images' rectangle in (u, v), metres: its lower corner and size.
        pub rect_min: Vec2,
        pub rect_size: Vec2,
        /// The offsets along `frame_n` mapped to depth 0 and 1, metres.
        pub offset_range: [f32; 2],
        /// Tiles in the atlas, and the one drawn into.
        pub tiles: i32,
        pub tile: i32,
        /// 1: `offset_range` is one slab's, the near and far planes clip to it; 0: clamped.
        pub clip_slab: i32,
    }
}

crate::uniforms! {
    /// The refraction stack as `glsl/surface_caustics/stacks.glsl` looks it up
    /// (`water_shade.glsl`'s `under_*`).
    #[derive(Clone, Copy)]
    pub(super) struct UnderStackUniforms<'a> {
        /// The atlases: radiance, and (offset of the object point, metres; 1 where covered).
        pub under_img: &'a Texture2d,
        pub under_aux: &'a Texture2d,
        /// [`Stack::u`], [`Stack::v`], [`Stack::n`].
        pub under_u: Vec3,
        pub under_v: Vec3,
        pub under_n: Vec3,
        /// The images' rectangle in (u, v), metres.
        pub under_rect_min: Vec2,
        pub under_rect_size: Vec2,
        /// (off0, step), metres.
        pub under_off: [f32; 2],
        /// Slabs, and texels per side of a tile.
        pub under_count: i32,
        pub under_size: i32,
    }
}

crate::uniforms! {
    /// The reflection stack as `stacks.glsl` looks it up (`water_shade.glsl`'s `above_*`, with
    /// `ABOVE_STACK` 1).
    #[derive(Clone, Copy)]
    pub(super) struct AboveStackUniforms<'a> {
        /// The atlases: radiance, and (offset of the object point, metres; 1 where covered).
        pub above_img: &'a Texture2d,
        pub above_aux: &'a Texture2d,
        /// [`Stack::u`], [`Stack::v`], [`Stack::n`].
        pub above_u: Vec3,
        pub above_v: Vec3,
        pub above_n: Vec3,
        /// The images' rectangle in (u, v), metres.
        pub above_rect_min: Vec2,
        pub above_rect_size: Vec2,
        /// (off0, step), metres.
        pub above_off: [f32; 2],
        /// Slabs, and texels per side of a tile.
        pub above_count: i32,
        pub above_size: i32,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params() -> SurfaceCausticsParams {
        SurfaceCausticsParams {
            planes: 10,
            spacing: 0.1,
            slice_size: 64,
            floor_size: 64,
            reflection_planes: 4,
            reflected_planes: 4,
            reflected_spacing: 0.1,
            shadow_map: 64,
        }
    }

    fn mesh(points: &[Vec3]) -> TriangleMesh {
        TriangleMesh {
            positions: points.to_vec(),
            normals: vec![Vec3::Z; points.len()],
            indices: vec![],
        }
    }

    #[test]
    fn refraction_stack_covers_the_submerged_part() {
        let m = mesh(&[
            Vec3::new(-0.2, 0.1, -0.35),
            Vec3::new(0.3, 0.4, -0.05),
            Vec3::new(0.0, 0.0, 0.5),
        ]);
        let s = Stack::refraction(&params(), &m, Vec3::NEG_Z, Vec3::NEG_Z);
        assert_eq!(s.count, 4, "0.35 m deep in 0.1 m slabs");
        assert!(s.covers(Vec2::new(-0.2, 0.1), Vec2::new(0.3, 0.4), 0.0));
        assert!(s.rect_min.x < -0.2 && s.rect_min.x + s.rect_size.x > 0.3);
        assert!(s.rect_min.y < 0.1 && s.rect_min.y + s.rect_size.y > 0.4);
        let (lo, hi) = s.slab(2);
        assert!((lo - 0.2).abs() < 1e-6 && (hi - 0.3).abs() < 1e-6);
        assert_eq!(s.uncovered_depth(&m), 0.0);
        let deep = mesh(&[Vec3::new(0.0, 0.0, -1.5)]);
        let s = Stack::refraction(&params(), &deep, Vec3::NEG_Z, Vec3::NEG_Z);
        assert_eq!(s.count, 10);
        assert!((s.uncovered_depth(&deep) - 0.5).abs() < 1e-5);
    }

    #[test]
    fn refraction_stack_projects_along_the_refracted_view() {
        let forward = Vec3::new(0.0, 1.0, -1.0).normalize();
        let proj = Stack::refraction_direction(forward, 1.34);
        assert!(proj.y > 0.4 && proj.y < 0.6 && proj.z < -0.8, "{proj}");
        // Looking up: no refracted view under the water, straight down.
        let up = Vec3::new(0.0, 0.6, 0.8);
        assert_eq!(Stack::refraction_direction(up, 1.34), Vec3::NEG_Z);
        let m = mesh(&[Vec3::new(0.0, 0.0, -0.1), Vec3::new(0.0, 0.2, -0.4)]);
        let s = Stack::refraction(&params(), &m, proj, Vec3::NEG_Z);
        // Points on one line along proj share their (u, v): where it meets z = 0.
        let q = Vec3::new(0.1, 0.05, -0.3);
        let (a, b) = (s.uv(q), s.uv(q + proj * 0.2));
        assert!((a - b).length() < 1e-6);
        let top = q - proj * (q.z / proj.z);
        assert!((a - top.truncate()).length() < 1e-6 && top.z.abs() < 1e-6);
        for p in &m.positions {
            assert!(s.covers(s.uv(*p), s.uv(*p), 0.0));
        }
        // Room for the caustic lookups along the refracted sun, Δ/2 = 0.05 from the points.
        let sun = Vec3::new(0.3, 0.0, -1.0).normalize();
        let lit = Stack::refraction(&params(), &m, proj, sun);
        let reach = Vec2::new(0.05 * 0.3, 0.05 * proj.y / -proj.z);
        for p in &m.positions {
            assert!(lit.covers(s.uv(*p) - reach, s.uv(*p) + reach, 0.0));
        }
    }

    #[test]
    fn reflection_stack_is_ordered_along_the_view() {
        let m = mesh(&[
            Vec3::new(0.0, 1.0, 0.5),
            Vec3::new(0.0, 2.0, 1.0),
            Vec3::new(0.0, 1.5, -0.3),
        ]);
        let s = Stack::reflection(&params(), &m, Vec3::new(0.0, 1.0, -0.7));
        assert!((s.n - Vec3::Y).length() < 1e-6);
        assert_eq!(s.v, Vec3::Z);
        assert!(s.off0 < 1.0 && s.off0 + 4.0 * s.step > 2.0);
        assert_eq!(s.count, 4);
        let empty = Stack::reflection(&params(), &mesh(&[Vec3::new(0.0, 0.0, -1.0)]), Vec3::Y);
        assert_eq!(empty.count, 0);
    }
}
