//! §4.2 caustics on objects: the sub-volumes' closed surfaces in batches for the figure-7
//! stencil passes (Iwasaki et al., CGF 21(4) 2002), shared by §4's caustics and §5's
//! reflective caustics (on the reflected volumes: no attenuation in air, the reflection's
//! shadow map).
//!
//! **Batching.** Figure 7 works for one sub-volume at a time: a front face in step 3 may use
//! the stencil bit that *another* sub-volume's back face set in step 2. So a batch holds only
//! sub-volumes whose screen footprints never share a pixel: each footprint is bounded by the
//! convex hull of the six projected corners grown by one pixel, as the [`TILE`]-pixel tiles it
//! touches (separating axes; a corner behind the eye: the whole screen), and sub-volumes go
//! first fit into the lowest batch that uses none of their tiles. A batch of screen-disjoint
//! sub-volumes gives per pixel exactly what one sub-volume per pass would. The batches are as
//! many as the deepest pile of footprints on one tile, two draws each, so tight footprints
//! and the depth culling (`cull`: only sub-volumes that can light an object point) are most
//! of the caustics' speed.
//!
//! **Stencil.** Step 3 resets the stencil wherever a front face is drawn, and a closed surface
//! seen from outside covers its back faces with front faces, so after a batch the stencil is 0
//! again — unless the near plane clipped a front face: the stencil is cleared after a batch
//! with a corner nearer than the near plane ([`Batch::near`]).
//!
//! **Shading at P.** The stencil decides *which* pixels a sub-volume may light; the value added
//! is the volume model (`illumination`, flux conservation) at the pixel's object point P, as
//! `reference::underwater::volume_caustics` evaluates it, not at the front face where the ray
//! enters (another beam, another cross-section). Every corner carries its slab's
//! [`SlabTerms`] as flat attributes; `glsl/water_light/caustic.frag` reads P from the
//! G-buffer and at P's height z forms the cross-section x_v = o_v + r_v (z − o_v.z) / r_v.z,
//! P's barycentric weights λ_v in it (P outside: no light) and
//!     E_⊥(P) = Σ λ_v K_v e^{−c l_v} / max(|A(z)|, A_min),   K_v = Φ T_v / |r_v.z|
//! in the corrected method: the exact irradiance of the prism, whose cross-section's area A(z)
//! is quadratic in depth (its corners move linearly), so the cross-section delivers the flux
//! that entered the volume at any depth. The thesis computes the intensity "at the
//! sub-volume's vertices and interpolated" (§4.2): its figure-7 pass draws the front faces with
//! the corners' intensities and lets the hardware interpolate them. Read here as the linear
//! interpolant of the six corner intensities through the sub-volume, evaluated at P (the
//! face's interpolation is that interpolant where the view ray enters the sub-volume, not at
//! the object point the stencil found; at P both methods light the same pixels):
//!     E_⊥(P) = Σ λ_v [(1 − t_v) E_⊥,v(top) + t_v E_⊥,v(bottom)],
//!     E_⊥,v(level) = K_v e^{−c l_v(level)} / max(|A(level)|, A_min),
//! t_v the fraction of corner v's edge above P's depth. On the sample planes the two agree;
//! between them 1/A is interpolated linearly where it is 1/quadratic, which loses or gains
//! flux where the cross-section changes fast (near a focus). Both then take
//! max(0, −r·n) (r = Σ λ_v r_v) and the shadow-map visibility V ([`SlabTerms::irradiance_at`]
//! is the CPU form; `glsl/water_light/caustic.frag` the GPU's). Each P belongs to the
//! one slab whose (top, bottom] height range holds z; so that a surface lying *on* a sample
//! plane is found although it z-fights with the faces there, the corners on a sample plane are
//! moved out of their slab by [`OVERLAP`] along the rays (both slabs' stencils cover it, the
//! height test gives it to one).
//!
//! **Stencil surface.** The faces a sub-volume draws must enclose every point the shading at P
//! gives its light to: its cross-sections between its two planes. Its rays are straight but
//! not parallel, so its sides are ruled patches, not planes, and its own 8 triangles (the
//! tetrahedra's outer faces) enclose another solid: slivers of its cross-sections outside
//! them, slivers of its neighbours' inside, and a slab holding a focus (an hourglass) wound
//! inward on one side of the focus; points in those slivers would get no sub-volume's light.
//! The stencil passes draw instead the convex hull of the six corners (`hull`), which holds
//! every cross-section, is closed and outward, and lies in the footprint the batching bounds;
//! where the hulls of neighbours overlap, the shading at P gives each point each volume's
//! light once.
//!
//! **One pass.** All batches go into one uploaded geometry and one GL pass
//! ([`StencilCaustics::run`]): per batch, steps 2 and 3 are two ranged draws with the render
//! state switched between them (rebinding the framebuffer per step would make llvmpipe flush
//! and rasterise each step on its own).
use glam::{Mat4, Vec2, Vec3};

use crate::gl::{Context, Geometry, GlError, Primitive};
use crate::illumination::{clamp_area, signed_area_xy, IlluminationVolumes, SlabVertices, BAND_GROUP};

pub use super::batch::{Batch, TILE};
use super::hull::convex_hull;
pub use super::stencil::{Batched, CausticUniforms, StencilCaustics, StencilUniforms, BACK_FACES, FRONT_FACES};

/// What `glsl/water_light/caustic.frag` needs to evaluate the volume model at an object point
/// P inside one sub-volume (module docs, "Shading at P"), for one band group: per corner v of
/// its volume its ray's surface point o_v and unit direction r_v, and the flux term
/// K_v = Φ T_v / |r_v.z| (4 bands); the focusing clamp's floor
/// A_min = [`AREA_CLAMP`](crate::illumination::AREA_CLAMP) |A_h(surface)|
/// (`illumination::clamp_area`); and the heights z of the sample planes bounding the slab
/// (top, bottom; the first slab's top, the surface, as [`NO_PLANE`] above it — a slab of
/// reflected volumes, going up, has its top below its bottom).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SlabTerms {
    /// o_v: where corner v's ray leaves the surface, metres.
    pub origin: [Vec3; 3],
    /// r_v: corner v's unit ray direction.
    pub ray: [Vec3; 3],
    /// K_v = Φ T_v / |r_v.z| per band of the group, W nm⁻¹ (flux over horizontal area: E_h × m²).
    pub flux: [[f32; 4]; 3],
    /// A_min, the focusing clamp's floor of the cross-section's horizontal area, m².
    pub area_min: f32,
    /// Heights z of the slab's top and bottom boundaries, metres ([`NO_PLANE`] for the surface).
    pub levels: [f32; 2],
}

impl SlabTerms {
    /// E_⊥ at the object point `p` inside this slab's volume (4 bands; beam attenuation
    /// `attenuation` per band, m⁻¹) with the interpolated ray direction Σ λ_v r_v (not
    /// normalised), or None when `p` lies outside the cross-section at its depth or outside
    /// the slab's height range (module docs, "Shading at P"): the cross-section at `p`'s depth
    /// when `exact_section` (the corrected method), else the six corner intensities
    /// interpolated (the thesis's). `glsl/water_light/caustic.frag` evaluates the same.
    pub fn irradiance_at(&self, p: Vec3, attenuation: [f32; 4], exact_section: bool) -> Option<([f32; 4], Vec3)> {
        let [top, bottom] = self.levels;
        let side = (bottom - top).signum();
        if !(side * p.z > side * top && side * p.z <= side * bottom) {
            return None;
        }
        let (x, l) = self.section(p.z, false);
        let a = signed_area_xy(x[0], x[1], x[2]);
        if a == 0.0 {
            return None;
        }
        let lam = [(1, 2), (2, 0), (0, 1)].map(|(j, k)| signed_area_xy(p, x[j], x[k]) / a);
        if lam.iter().any(|&w| w < 0.0) {
            return None;
        }
        let r = (0..3).map(|v| lam[v] * self.ray[v]).sum::<Vec3>();
        let mut e = [0.0f32; 4];
        if exact_section {
            let area = a.abs().max(self.area_min);
            for (b, e) in e.iter_mut().enumerate() {
                *e = (0..3)
                    .map(|v| lam[v] * self.flux[v][b] * (-attenuation[b] * l[v]).exp())
                    .sum::<f32>()
                    / area;
            }
        } else {
            let (e_top, z_top) = self.level_e_perp(top, top.abs() >= NO_PLANE, attenuation);
            let (e_bottom, z_bottom) = self.level_e_perp(bottom, false, attenuation);
            for v in 0..3 {
                let t = ((p.z - z_top[v]) / (z_bottom[v] - z_top[v])).clamp(0.0, 1.0);
                for (b, e) in e.iter_mut().enumerate() {
                    *e += lam[v] * ((1.0 - t) * e_top[v][b] + t * e_bottom[v][b]);
                }
            }
        }
        Some((e, r))
    }

    /// The flux through the cross-section at height `z` (within the slab) per unit of E_h ×
    /// m² (4 bands): ∫ E_⊥ |r_z| dA over it, with E_⊥ as [`Self::irradiance_at`] gives it and
    /// |r_z| taken linear across the section (the rays of one volume differ by a few
    /// degrees): |A(z)| / 3 Σ_v X_v |r_v.z| for the interpolant λ-weighted values X_v. The
    /// corrected method's gives Φ mean_v(T_v e^{−c l_v}) at any depth (unless clamped).
    pub fn flux_through(&self, z: f32, attenuation: [f32; 4], exact_section: bool) -> [f32; 4] {
        let (x, l) = self.section(z, false);
        let a = signed_area_xy(x[0], x[1], x[2]).abs();
        let mut out = [0.0f32; 4];
        if exact_section {
            let area = a.max(self.area_min);
            for (b, o) in out.iter_mut().enumerate() {
                *o = (0..3)
                    .map(|v| self.flux[v][b] * (-attenuation[b] * l[v]).exp() * self.ray[v].z.abs())
                    .sum::<f32>()
                    * a
                    / (3.0 * area);
            }
        } else {
            let [top, bottom] = self.levels;
            let (e_top, z_top) = self.level_e_perp(top, top.abs() >= NO_PLANE, attenuation);
            let (e_bottom, z_bottom) = self.level_e_perp(bottom, false, attenuation);
            for v in 0..3 {
                let t = ((z - z_top[v]) / (z_bottom[v] - z_top[v])).clamp(0.0, 1.0);
                for (b, o) in out.iter_mut().enumerate() {
                    *o += ((1.0 - t) * e_top[v][b] + t * e_bottom[v][b]) * self.ray[v].z.abs() * a / 3.0;
                }
            }
        }
        out
    }

    /// The corners of the cross-section at height `z` (the surface triangle itself when
    /// `surface`) and their path lengths from the surface, metres.
    fn section(&self, z: f32, surface: bool) -> ([Vec3; 3], [f32; 3]) {
        let mut x = [Vec3::ZERO; 3];
        let mut l = [0.0; 3];
        for v in 0..3 {
            let s = if surface {
                0.0
            } else {
                (z - self.origin[v].z) / self.ray[v].z
            };
            x[v] = self.origin[v] + self.ray[v] * s;
            l[v] = s.max(0.0);
        }
        (x, l)
    }

    /// The thesis's corner intensities on a level of the slab at height `z` (the surface when
    /// `surface`): E_⊥,v = K_v e^{−c l_v} / max(|A|, A_min) per band, and each corner's height.
    fn level_e_perp(&self, z: f32, surface: bool, attenuation: [f32; 4]) -> ([[f32; 4]; 3], [f32; 3]) {
        let (x, l) = self.section(z, surface);
        let area = signed_area_xy(x[0], x[1], x[2]).abs().max(self.area_min);
        let e =
            std::array::from_fn(|v| std::array::from_fn(|b| self.flux[v][b] * (-attenuation[b] * l[v]).exp() / area));
        (e, x.map(|p| p.z))
    }
}

/// How far the faces of a sub-volume on a sample plane are moved out along the rays (metres)
/// for the stencil passes, so that a surface lying on the plane is inside both slabs there
/// (module docs, "Shading at P"); well inside the culling's depth margins (`cull::MARGIN_ABS`).
pub const OVERLAP: f32 = 2e-4;

/// |z| of [`SlabTerms::levels`]' top when the slab's top is the surface, not a plane.
pub const NO_PLANE: f32 = 1e30;

/// The [`SlabTerms`] of slab `s` of volume `t` of `vols` for band group `group` (bands
/// 4 g .. 4 g + 4, 0 past the last band).
pub fn slab_terms(vols: &IlluminationVolumes, t: usize, s: usize, group: usize) -> SlabTerms {
    let v = vols.volume_triangle(t).map(|i| i as usize);
    let mut flux = [[0.0; 4]; 3];
    for (c, &vc) in v.iter().enumerate() {
        let rz = vols.ray_direction(vc).z.abs();
        for (i, k) in flux[c].iter_mut().enumerate() {
            let b = group * BAND_GROUP + i;
            if b < vols.bands() {
                *k = vols.flux(t, b) * vols.transmittance(vc, b) / rz;
            }
        }
    }
    // Refracted rays go down to z = −d, reflected ones up to z = +d.
    let side = if vols.ray_direction(v[0]).z < 0.0 { -1.0 } else { 1.0 };
    let planes = vols.planes();
    let top = if s == 0 { -side * NO_PLANE } else { side * planes[s - 1] };
    SlabTerms {
        origin: v.map(|i| vols.level_position(i, 0)),
        ray: v.map(|i| vols.ray_direction(i)),
        flux,
        // clamp_area(A, A_top) = max(|A|, AREA_CLAMP |A_top|, MIN_POSITIVE).
        area_min: clamp_area(0.0, vols.signed_area(t, 0)),
        levels: [top, side * planes[s]],
    }
}

/// Which way triangles face the camera on screen, as the rasteriser's face culling decides it:
/// by the sign of the projected triangle's area in window coordinates (counter-clockwise:
/// facing the camera).
pub struct ScreenFacing {
    /// World → clip of the camera, column-major.
    pub view_projection: Mat4,
    /// The viewport, pixels.
    pub size: (usize, usize),
}

impl ScreenFacing {
    /// 1 facing the camera, −1 facing away, 0 when the rasteriser could decide either way: a
    /// corner on or behind the eye plane (the triangle is clipped), or a projected area within
    /// what snapping the corners to the rasteriser's sub-pixel grid can change (llvmpipe snaps
    /// to 1/256 pixel; bounded here by the perimeter / 64 pixels², four times over).
    pub fn of(&self, a: Vec3, b: Vec3, c: Vec3) -> i8 {
        let half = Vec2::new(self.size.0 as f32, self.size.1 as f32) * 0.5;
        let mut w = [Vec2::ZERO; 3];
        for (o, p) in w.iter_mut().zip([a, b, c]) {
            let q = self.view_projection * p.extend(1.0);
            if q.w <= 1e-6 {
                return 0;
            }
            *o = Vec2::new(q.x, q.y) / q.w * half;
        }
        let area = 0.5 * (w[1] - w[0]).perp_dot(w[2] - w[0]);
        let perimeter = w[0].distance(w[1]) + w[1].distance(w[2]) + w[2].distance(w[0]);
        if !area.is_finite() || area.abs() <= perimeter / 64.0 + 1e-3 {
            0
        } else {
            area.signum() as i8
        }
    }
}

/// The vertex arrays of [`batched_arrays`], for [`BatchedArrays::upload`].
pub struct BatchedArrays {
    pos: Vec<f32>,
    dir: Vec<f32>,
    e: Vec<f32>,
    /// Per corner: o_v (3 × vec3), r_v (3 × vec3), K_v (3 × vec4), A_min, the slab's levels.
    origin: [Vec<f32>; 3],
    ray: [Vec<f32>; 3],
    flux: [Vec<f32>; 3],
    area_min: Vec<f32>,
    levels: Vec<f32>,
    idx: Vec<u32>,
    ranges: Vec<[(usize, usize); 2]>,
    near: Vec<bool>,
    scissors: Vec<Option<[usize; 4]>>,
}

/// The stencil surfaces of the batches' sub-volumes for band group `group`: per sub-volume
/// its 6 corners (position, ray direction, E_⊥ of 4 bands, and its slab's [`SlabTerms`]
/// from `terms` (sub-volume index → terms), the same on all six: flat attributes 3..=13 of
/// `caustic.vert`, for the shading at P), the corners on a sample plane moved out of the slab
/// by [`OVERLAP`] along their rays (module docs, "Shading at P"), and the convex hull of those
/// corners (module docs, "Stencil surface"). Each batch's triangles are split by how they
/// face the camera on screen (`facing`): those facing away for step 2 and those facing it for
/// step 3 (the undecided ones in both), so each draw sends the rasteriser only the triangles
/// its face culling keeps — the same fragments as all of them in both draws, half the
/// primitives. `first` gives a sub-volume's first vertex in `verts` (its top corners, then
/// the bottom ones); None when no batch holds a sub-volume. Built on the CPU (any thread);
/// [`BatchedArrays::upload`] makes the geometry.
pub fn batched_arrays(
    verts: &SlabVertices,
    batches: &[Batch],
    first: impl Fn(usize) -> usize,
    group: usize,
    terms: &dyn Fn(usize) -> SlabTerms,
    facing: &ScreenFacing,
) -> Option<BatchedArrays> {
    let n: usize = batches.iter().map(|b| b.slabs.len()).sum();
    if n == 0 {
        return None;
    }
    let (mut pos, mut dir, mut e) = (
        Vec::with_capacity(18 * n),
        Vec::with_capacity(18 * n),
        Vec::with_capacity(24 * n),
    );
    let m = 6 * n;
    let mut origin: [Vec<f32>; 3] = std::array::from_fn(|_| Vec::with_capacity(3 * m));
    let mut ray: [Vec<f32>; 3] = std::array::from_fn(|_| Vec::with_capacity(3 * m));
    let mut flux: [Vec<f32>; 3] = std::array::from_fn(|_| Vec::with_capacity(4 * m));
    let mut area_min = Vec::with_capacity(m);
    let mut levels = Vec::with_capacity(2 * m);
    let mut idx = Vec::with_capacity(24 * n);
    let mut ranges = Vec::with_capacity(batches.len());
    let mut k = 0u32;
    let (mut front, mut hull) = (Vec::new(), Vec::with_capacity(20));
    for b in batches {
        let start = idx.len();
        front.clear();
        for &slab in &b.slabs {
            let f = first(slab);
            let vt = terms(slab);
            let mut corners = [Vec3::ZERO; 6];
            for (c, v) in (f..f + 6).enumerate() {
                let mut p = Vec3::from_slice(&verts.positions[3 * v..3 * v + 3]);
                let r = Vec3::from_slice(&verts.directions[3 * v..3 * v + 3]);
                // Out of the slab along the ray: back up at the top, on at the bottom
                // (the first slab's top is the surface itself).
                if c >= 3 {
                    p += OVERLAP * r;
                } else if vt.levels[0].abs() < NO_PLANE {
                    p -= OVERLAP * r;
                }
                corners[c] = p;
                pos.extend(p.to_array());
                dir.extend(r.to_array());
                let at = (v * verts.band_groups + group) * 4;
                e.extend_from_slice(&verts.e_perp[at..at + 4]);
            }
            for _ in 0..6 {
                for c in 0..3 {
                    origin[c].extend(vt.origin[c].to_array());
                    ray[c].extend(vt.ray[c].to_array());
                    flux[c].extend(vt.flux[c]);
                }
                area_min.push(vt.area_min);
                levels.extend(vt.levels);
            }
            hull.clear();
            convex_hull(&corners, &mut hull);
            for face in &hull {
                let side = facing.of(
                    corners[face[0] as usize],
                    corners[face[1] as usize],
                    corners[face[2] as usize],
                );
                let tri = face.map(|i| i + 6 * k);
                if side <= 0 {
                    idx.extend(tri);
                }
                if side >= 0 {
                    front.extend(tri);
                }
            }
            k += 1;
        }
        let back = (start, idx.len() - start);
        ranges.push([back, (idx.len(), front.len())]);
        idx.extend_from_slice(&front);
    }
    Some(BatchedArrays {
        pos,
        dir,
        e,
        origin,
        ray,
        flux,
        area_min,
        levels,
        idx,
        ranges,
        near: batches.iter().map(|b| b.near).collect(),
        scissors: batches.iter().map(|b| b.scissor(facing.size)).collect(),
    })
}

impl BatchedArrays {
    /// Uploads the arrays as one geometry (`name` for errors and the trace).
    pub fn upload(self, ctx: &Context, name: &str) -> Result<Batched, GlError> {
        let mut attributes: Vec<(u32, i32, &[f32])> = vec![(0, 3, &self.pos), (1, 3, &self.dir), (2, 4, &self.e)];
        for c in 0..3 {
            attributes.push((3 + c as u32, 3, &self.origin[c]));
            attributes.push((6 + c as u32, 3, &self.ray[c]));
            attributes.push((9 + c as u32, 4, &self.flux[c]));
        }
        attributes.push((12, 1, &self.area_min));
        attributes.push((13, 2, &self.levels));
        let geometry = Geometry::new(ctx, name, Primitive::Triangles, &attributes, Some(&self.idx))?;
        Ok(Batched {
            geometry,
            ranges: self.ranges,
            near: self.near,
            scissors: self.scissors,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A slab between planes at z = −1 and −2 of a volume whose rays converge from a
    /// surface triangle at z = 0 toward a focus near z = −2.5 (the cross-section's area falls
    /// 8× over the slab), with the same flux term K on every corner and c = 0: the flux
    /// through the cross-section at height z, ∫ E_⊥ dA over a fine grid of points.
    fn focusing_slab() -> SlabTerms {
        let origin = [
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(0.0, 1.0, 0.0),
        ];
        let focus = Vec3::new(0.3, 0.3, -2.5);
        SlabTerms {
            origin,
            ray: origin.map(|o| (focus - o).normalize()),
            flux: [[1.0; 4]; 3],
            area_min: 1e-3 * 0.5,
            levels: [-1.0, -2.0],
        }
    }

    /// Midpoint sums over a grid of 800² points on the cross-section's bounding box.
    fn flux_through(slab: &SlabTerms, z: f32, exact: bool) -> f64 {
        let (x, _) = slab.section(z, false);
        let lo = x[0].min(x[1]).min(x[2]);
        let size = x[0].max(x[1]).max(x[2]) - lo;
        let n = 800;
        let mut sum = 0.0f64;
        for j in 0..n {
            for i in 0..n {
                let f = Vec3::new((i as f32 + 0.5) / n as f32, (j as f32 + 0.5) / n as f32, 0.0);
                let p = Vec3::new(lo.x + f.x * size.x, lo.y + f.y * size.y, z);
                if let Some((e, _)) = slab.irradiance_at(p, [0.0; 4], exact) {
                    sum += e[0] as f64;
                }
            }
        }
        sum * (size.x * size.y) as f64 / (n * n) as f64
    }

    /// The corrected method's irradiance (the cross-section at the point's depth) delivers the
    /// volume's flux K through every cross-section between the planes; the thesis's (the
    /// corners' intensities interpolated in depth) only on the planes, and between them
    /// K A(z) ((1 − t)/A_top + t/A_bottom) — here 2.2× at mid-slab, where the
    /// cross-section shrinks toward the focus.
    #[test]
    fn corrected_section_conserves_flux_between_planes_and_thesis_interpolation_does_not() {
        let slab = focusing_slab();
        let area = |z: f32| {
            let (x, _) = slab.section(z, false);
            signed_area_xy(x[0], x[1], x[2]).abs() as f64
        };
        let (a_top, a_bottom) = (area(-1.0), area(-2.0));
        assert!(a_top / a_bottom > 5.0, "the slab should focus: {a_top} → {a_bottom}");
        for z in [-1.001f32, -1.25, -1.5, -1.75, -2.0] {
            let exact = flux_through(&slab, z, true);
            assert!((exact - 1.0).abs() < 5e-3, "corrected at z = {z}: flux {exact}");
            let t = ((-1.0 - z) / 1.0) as f64;
            let want = area(z) * ((1.0 - t) / a_top + t / a_bottom);
            let thesis = flux_through(&slab, z, false);
            assert!(
                (thesis / want - 1.0).abs() < 5e-3,
                "thesis at z = {z}: flux {thesis}, its interpolant's closed form {want}"
            );
        }
        // flux_through's closed form, with |r_z| ≈ 0.93–0.98 here (K = 1 on every corner).
        let rz = slab.ray.map(|r| r.z.abs() as f64).iter().sum::<f64>() / 3.0;
        for exact in [true, false] {
            let closed = slab.flux_through(-1.5, [0.0; 4], exact)[0] as f64;
            let numeric = flux_through(&slab, -1.5, exact) * rz;
            assert!(
                (closed / numeric - 1.0).abs() < 5e-3,
                "flux_through {closed} vs {numeric}"
            );
        }
        let mid = flux_through(&slab, -1.5, false);
        assert!(
            mid > 1.3,
            "thesis mid-slab flux {mid}: the interpolation should gain light here"
        );
        // Outside the slab's height range, or outside the cross-section: nothing.
        assert!(slab.irradiance_at(Vec3::new(0.3, 0.3, -0.5), [0.0; 4], true).is_none());
        assert!(slab.irradiance_at(Vec3::new(5.0, 5.0, -1.5), [0.0; 4], false).is_none());
    }

    /// A camera at z = 5 looking down −z over a 100 × 100 viewport: a triangle counter-clockwise
    /// seen from it faces it, clockwise faces away; edge-on, a sliver under the snapping
    /// bound, and a corner behind the eye are undecided.
    #[test]
    fn screen_facing_follows_the_winding_on_screen() {
        let cam = crate::scene::camera::Camera {
            projection: crate::scene::camera::Projection::Perspective { fov_y: 1.0 },
            position: Vec3::new(0.0, 0.0, 5.0),
            look_at: Vec3::ZERO,
            up: Vec3::Y,
            near: 0.1,
            far: 100.0,
        };
        let f = ScreenFacing {
            view_projection: cam.view_projection(1.0),
            size: (100, 100),
        };
        let (a, b, c) = (Vec3::ZERO, Vec3::X, Vec3::Y);
        assert_eq!(f.of(a, b, c), 1);
        assert_eq!(f.of(a, c, b), -1);
        // In a plane through the eye: a line on screen.
        assert_eq!(f.of(Vec3::ZERO, Vec3::Y, Vec3::new(0.0, 0.5, 2.5)), 0);
        // 1 m long, 10 µm wide at 5 m: ~0.002 px² on ~40 px of perimeter.
        assert_eq!(f.of(Vec3::ZERO, Vec3::X, Vec3::new(0.5, 1e-5, 0.0)), 0);
        assert_eq!(f.of(Vec3::ZERO, Vec3::X, Vec3::new(0.0, 0.0, 6.0)), 0, "behind the eye");
    }
}
