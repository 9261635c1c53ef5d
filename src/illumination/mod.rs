//! Illumination volumes, shared by §4 (light shafts §4.1, caustics on underwater objects §4.2)
//! and §5 (refractive caustics seen from above, §5.1) — Iwasaki, Dobashi & Nishita, Pacific
//! Graphics 2001; Computer Graphics Forum 21(4) 2002; Computer Graphics Forum 22(3) 2003.
//!
//! **Volumes (§4.1).** Sunlight (parallel rays) is refracted at every vertex of the surface
//! mesh; sweeping each surface triangle along its three vertices' refracted rays gives an
//! *illumination volume*, a prism whose cross-section follows the rays. At a horizontal plane
//! z = −d the cross-section's corners are where each vertex ray p_v + t r_v reaches z = −d.
//!
//! **Flux conservation.** The triangle (area A, unit geometric normal n, both from
//! ½ (p₁−p₀)×(p₂−p₀)) intercepts the flux Φ = E_sun A max(0, n·s) per band (s = sun direction,
//! E_sun perpendicular irradiance). Fresnel transmittance T_v (per vertex, from the vertex normal)
//! and attenuation exp(−c l_v) along the ray (l_v its path length) remove energy; what is left is
//! spread over the cross-section of horizontal area A_h(d), so the irradiance on the horizontal
//! plane is E_h = Φ T_v exp(−c l_v) / A_h(d), evaluated at the volume's vertices (per vertex T and
//! l, area per volume) and interpolated linearly in between. Integrating that interpolant over
//! the cross-section gives A_h · mean_v(E_h) = Φ · mean_v(T_v e^{−c l_v}): every volume delivers
//! exactly the flux that entered it (unless clamped, below). The beam's perpendicular irradiance
//! (what single scattering uses, as in `sea_colour::model`) is E_⊥ = E_h / |r_v.z|.
//!
//! **Focusing (choice).** Where rays of a volume cross, its cross-section shrinks to zero and
//! flips (negative signed area). The irradiance uses |A_h| clamped from below to
//! [`AREA_CLAMP`] × the surface triangle's horizontal area, which bounds the caustic peak at
//! 1000 × the flat-water value (energy is lost only inside clamped volumes;
//! [`IlluminationVolumes::is_clamped`] reports them).
//!
//! **Sub-volumes (§4.1, §4.2).** Each volume is cut by the sample planes (depths d₁ < d₂ < …)
//! into slabs; the top of the first slab is the surface triangle itself. Level k = 0 is the
//! surface, level k ≥ 1 the plane d_k. A slab is a prism with a top and a bottom triangle. Each
//! slab's closed surface and tetrahedra are wound outward (CCW seen from outside):
//! the canonical winding (top as the mesh's CCW triangle, bottom reversed, sides outward for a
//! CCW cross-section) is reversed for slabs whose signed volume is negative, i.e. after a focus
//! has flipped the cross-section. A slab that contains the focus itself (an hourglass) keeps
//! the winding of its larger part. Each slab is split into 3 tetrahedra (the §4.1 fast
//! version) with the diagonal of every side quad chosen by global surface-vertex index
//! (Dompierre et al. 1999, "How to subdivide pyramids, prisms and hexahedra into tetrahedra"),
//! so neighbouring slabs split their shared quad the same way (see `topology`). The stencil
//! test of §4.2 draws a slab's convex hull instead of these faces (`water_light::caustics`,
//! "Stencil surface"): where rays converge the side quads are twisted, and two triangles
//! bound the slab's cross-sections on one side of the twist only.
//!
//! Vertices of a plane above a vertex (a sample plane higher than a wave trough) lie on the
//! ray's backward extension, with path length clamped to 0; callers should place the sample
//! planes below `mesh.z_min`.

mod buffers;
mod raster;
mod topology;

#[cfg(test)]
mod tests;

pub use buffers::{SlabVertices, BAND_GROUP};

use crate::optics::interface::{fresnel_reflectance, refract};
use crate::surface::SurfaceMesh;
use glam::Vec3;

/// Lower bound of a cross-section's horizontal area, relative to the horizontal area of the
/// surface triangle it comes from (the focusing clamp, see the module docs).
pub const AREA_CLAMP: f32 = 1e-3;

/// One slab of one illumination volume: corners 0..3 on the top level, 3..6 below them.
#[derive(Clone, Debug, PartialEq)]
pub struct SubVolume {
    /// Corner positions (top triangle in the mesh's corner order, then the bottom one).
    pub positions: [Vec3; 6],
    /// Horizontal irradiance E_h, corner-major: `e_h[corner * bands + band]`.
    pub e_h: Vec<f32>,
    /// Perpendicular irradiance E_⊥ = E_h / |r_v.z|, same layout.
    pub e_perp: Vec<f32>,
    /// Mean direction of the volume's three rays (unit).
    pub mean_dir: Vec3,
    /// +1 when the canonical winding is outward, −1 when it was reversed (focused slab).
    pub orientation: i8,
}

/// The illumination volumes of one surface mesh, sun and set of sample planes.
#[derive(Clone, Debug)]
pub struct IlluminationVolumes {
    bands: usize,
    planes: Vec<f32>,
    tris: Vec<[u32; 3]>,
    surface_vertices: usize,
    ray_dir: Vec<Vec3>,
    transmittance: Vec<f32>,
    c: Vec<f32>,
    /// Level-major: `k * surface_vertices + v`.
    level_pos: Vec<Vec3>,
    level_len: Vec<f32>,
    /// Φ per volume and band, before Fresnel and attenuation.
    flux: Vec<f32>,
    /// Signed horizontal cross-section area per volume and level (`t * levels + k`).
    area: Vec<f32>,
}

/// Signed horizontal area ½ (b−a)×(c−a)·ẑ of a triangle.
pub(crate) fn signed_area_xy(a: Vec3, b: Vec3, c: Vec3) -> f32 {
    0.5 * (b - a).truncate().perp_dot((c - a).truncate())
}

/// Refracted direction and per-band Fresnel transmittance of sunlight at a surface point with
/// unit normal `n` (z > 0): r = refract(−s, n, 1/n_geom) (Snell, `optics::interface`) and
/// T = 1 − R(n·s) (Fresnel, as `sea_colour::model`). Where the sun is behind the local tangent
/// plane (n·s ≤ 0) no light enters (T = 0) and the ray follows flat-water refraction, so the
/// geometry stays well defined.
pub(crate) fn enter_water(s: Vec3, n: Vec3, n_geom: f32, n_band: &[f32], t_out: &mut [f32]) -> Vec3 {
    let cos_i = n.dot(s);
    let flat = || refract(-s, Vec3::Z, 1.0 / n_geom).unwrap_or(Vec3::NEG_Z);
    let dir = if cos_i > 0.0 {
        refract(-s, n, 1.0 / n_geom)
            .filter(|r| r.z < -1e-4)
            .unwrap_or_else(flat)
    } else {
        flat()
    };
    for (t, &nb) in t_out.iter_mut().zip(n_band) {
        // T = 1 − R: energy conservation at a non-absorbing interface (Born & Wolf §1.5.3).
        *t = if cos_i > 0.0 {
            1.0 - fresnel_reflectance(cos_i, 1.0, nb)
        } else {
            0.0
        };
    }
    dir
}

impl IlluminationVolumes {
    /// Build the volumes of `mesh` for the sun direction `sun_dir` (unit, toward the sun),
    /// perpendicular solar irradiance `e_sun` per band, ray index `n_geom`, Fresnel index
    /// `n_band` and attenuation `c_band` (m⁻¹) per band, and sample-plane depths `planes`
    /// (increasing, > 0, metres below z = 0).
    ///
    /// # Panics
    /// If the band slices differ in length or are empty, or `planes` is not increasing and > 0.
    pub fn build(
        mesh: &SurfaceMesh,
        sun_dir: Vec3,
        e_sun: &[f32],
        n_geom: f32,
        n_band: &[f32],
        c_band: &[f32],
        planes: &[f32],
    ) -> IlluminationVolumes {
        let bands = e_sun.len();
        assert!(bands > 0, "at least one band");
        assert!(n_band.len() == bands && c_band.len() == bands, "one value per band");
        let s = sun_dir.normalize();
        let nv = mesh.positions.len();
        let mut ray_dir = Vec::with_capacity(nv);
        let mut transmittance = vec![0.0; nv * bands];
        for (v, n) in mesh.normals.iter().enumerate() {
            let t = &mut transmittance[v * bands..(v + 1) * bands];
            ray_dir.push(enter_water(s, *n, n_geom, n_band, t));
        }
        Self::sweep(mesh, s, e_sun, ray_dir, transmittance, c_band, planes, -1.0)
    }

    /// The *reflected* illumination volumes of §5.2 (reflective caustics): sunlight reflected
    /// at every vertex, r = reflect(−s, n) = 2 (n·s) n − s, swept *up* to the planes at
    /// heights `heights` (increasing, > 0, metres above z = 0), carrying the Fresnel
    /// reflectance R_v instead of T_v and no attenuation (air). A reflected ray that would go
    /// down (grazing sun on a steep facet) follows the flat-water reflection. Everything else —
    /// flux conservation, sub-volumes, tetrahedra, outward winding — is as for the refracted
    /// volumes; `planes()` then returns the heights.
    pub fn build_reflected(
        mesh: &SurfaceMesh,
        sun_dir: Vec3,
        e_sun: &[f32],
        n_band: &[f32],
        heights: &[f32],
    ) -> IlluminationVolumes {
        let bands = e_sun.len();
        assert!(bands > 0 && n_band.len() == bands, "one value per band");
        let s = sun_dir.normalize();
        let nv = mesh.positions.len();
        let mut ray_dir = Vec::with_capacity(nv);
        let mut reflectance = vec![0.0; nv * bands];
        let flat = Vec3::new(-s.x, -s.y, s.z.abs()).normalize();
        for (v, n) in mesh.normals.iter().enumerate() {
            let cos_i = n.dot(s);
            let r = (2.0 * cos_i * *n - s).normalize();
            ray_dir.push(if cos_i > 0.0 && r.z > 1e-4 { r } else { flat });
            for (b, &nb) in n_band.iter().enumerate() {
                reflectance[v * bands + b] = if cos_i > 0.0 {
                    fresnel_reflectance(cos_i, 1.0, nb)
                } else {
                    0.0
                };
            }
        }
        Self::sweep(mesh, s, e_sun, ray_dir, reflectance, &vec![0.0; bands], heights, 1.0)
    }

    /// Sweeps the mesh's triangles along `ray_dir` to the planes z = `side` · d (d in
    /// `planes`), with per-vertex, per-band energy factors `transmittance` and attenuation
    /// `c_band`.
    #[allow(clippy::too_many_arguments)]
    fn sweep(
        mesh: &SurfaceMesh,
        s: Vec3,
        e_sun: &[f32],
        ray_dir: Vec<Vec3>,
        transmittance: Vec<f32>,
        c_band: &[f32],
        planes: &[f32],
        side: f32,
    ) -> IlluminationVolumes {
        let bands = e_sun.len();
        assert!(
            planes.first().is_none_or(|&d| d > 0.0) && planes.windows(2).all(|w| w[0] < w[1]),
            "sample planes must be increasing and > 0"
        );
        let nv = mesh.positions.len();
        let levels = planes.len() + 1;
        let mut level_pos = mesh.positions.clone();
        let mut level_len = vec![0.0; nv * levels];
        for &d in planes {
            for (p, r) in mesh.positions.iter().zip(&ray_dir) {
                // Ray p + t r meets z = ±d at t = (±d − p.z) / r.z (|r| = 1: t = path length).
                let t = (side * d - p.z) / r.z;
                level_len[level_pos.len()] = t.max(0.0);
                level_pos.push(*p + t * *r);
            }
        }
        let tris: Vec<[u32; 3]> = mesh.indices.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
        let mut flux = Vec::with_capacity(tris.len() * bands);
        let mut area = Vec::with_capacity(tris.len() * levels);
        for tri in &tris {
            let [a, b, c] = tri.map(|i| mesh.positions[i as usize]);
            // A n = ½ (b−a)×(c−a), so Φ = E_sun A max(0, n·s) = E_sun max(0, ½ (b−a)×(c−a)·s).
            let projected = (0.5 * (b - a).cross(c - a).dot(s)).max(0.0);
            flux.extend(e_sun.iter().map(|e| e * projected));
            for k in 0..levels {
                let [p, q, r] = tri.map(|i| level_pos[k * nv + i as usize]);
                area.push(signed_area_xy(p, q, r));
            }
        }
        IlluminationVolumes {
            bands,
            planes: planes.to_vec(),
            tris,
            surface_vertices: nv,
            ray_dir,
            transmittance,
            c: c_band.to_vec(),
            level_pos,
            level_len,
            flux,
            area,
        }
    }

    /// Number of wavelength bands.
    pub fn bands(&self) -> usize {
        self.bands
    }
    /// The sample-plane depths.
    pub fn planes(&self) -> &[f32] {
        &self.planes
    }
    /// Number of illumination volumes (one per surface triangle).
    pub fn volume_count(&self) -> usize {
        self.tris.len()
    }
    /// Levels per volume: the surface plus one per sample plane.
    pub fn level_count(&self) -> usize {
        self.planes.len() + 1
    }
    /// Number of sub-volumes (slabs): volumes × planes.
    pub fn slab_count(&self) -> usize {
        self.tris.len() * self.planes.len()
    }
    /// Vertices of the GL vertex arrays: 3 per volume and level (slabs of a volume share
    /// their cut triangles), index `(volume * levels + level) * 3 + corner`.
    pub fn slab_vertex_count(&self) -> usize {
        self.tris.len() * self.level_count() * 3
    }
    /// Triangles of [`IlluminationVolumes::slab_faces`]: 8 per slab.
    pub fn face_count(&self) -> usize {
        8 * self.slab_count()
    }
    /// Tetrahedra of [`IlluminationVolumes::tetrahedra`]: 3 per slab.
    pub fn tetrahedron_count(&self) -> usize {
        3 * self.slab_count()
    }
    /// Surface-vertex indices of volume `t` (the mesh triangle's corners).
    pub fn volume_triangle(&self, t: usize) -> [u32; 3] {
        self.tris[t]
    }
    /// Refracted unit ray direction at surface vertex `v`.
    pub fn ray_direction(&self, v: usize) -> Vec3 {
        self.ray_dir[v]
    }
    /// Fresnel transmittance at surface vertex `v` in `band`.
    pub fn transmittance(&self, v: usize, band: usize) -> f32 {
        self.transmittance[v * self.bands + band]
    }
    /// Flux Φ = E_sun A max(0, n·s) entering volume `t` in `band` (before Fresnel).
    pub fn flux(&self, t: usize, band: usize) -> f32 {
        self.flux[t * self.bands + band]
    }
    /// Position of surface vertex `v`'s ray at `level` (0: the surface).
    pub fn level_position(&self, v: usize, level: usize) -> Vec3 {
        self.level_pos[level * self.surface_vertices + v]
    }
    /// Path length along surface vertex `v`'s ray from the surface to `level`.
    pub fn path_length(&self, v: usize, level: usize) -> f32 {
        self.level_len[level * self.surface_vertices + v]
    }
    /// Signed horizontal cross-section area of volume `t` at `level` (negative once flipped).
    pub fn signed_area(&self, t: usize, level: usize) -> f32 {
        self.area[t * self.level_count() + level]
    }
    /// The area the irradiance divides by: max(|A_h|, [`AREA_CLAMP`] × A_h(surface)).
    pub fn effective_area(&self, t: usize, level: usize) -> f32 {
        clamp_area(self.signed_area(t, level), self.signed_area(t, 0))
    }
    /// Whether the focusing clamp is active for volume `t` at `level`.
    pub fn is_clamped(&self, t: usize, level: usize) -> bool {
        self.signed_area(t, level).abs() < AREA_CLAMP * self.signed_area(t, 0).abs()
    }
    /// Orientation (+1 canonical outward, −1 reversed) of slab `s` of volume `t`.
    /// Computed from the corners when asked (§5 draws only a few slabs of many).
    pub fn slab_orientation(&self, t: usize, s: usize) -> i8 {
        topology::slab_orientation(&self.slab_corners(t, s), self.tris[t])
    }

    /// Horizontal irradiance E_h = Φ T_v exp(−c l_v) / A_h at corner `corner` of volume `t`,
    /// `level`, `band` (module docs, flux conservation).
    pub fn e_h(&self, t: usize, level: usize, corner: usize, band: usize) -> f32 {
        let v = self.tris[t][corner] as usize;
        let att = (-self.c[band] * self.path_length(v, level)).exp(); // Beer–Lambert e^{−c l}
        self.flux(t, band) * self.transmittance(v, band) * att / self.effective_area(t, level)
    }

    /// Perpendicular irradiance E_⊥ = E_h / |r_v.z| of the beam at the same corner.
    pub fn e_perp(&self, t: usize, level: usize, corner: usize, band: usize) -> f32 {
        let v = self.tris[t][corner] as usize;
        self.e_h(t, level, corner, band) / self.ray_dir[v].z.abs()
    }

    /// Mean (normalised) direction of volume `t`'s three rays.
    pub fn mean_direction(&self, t: usize) -> Vec3 {
        let sum: Vec3 = self.tris[t].iter().map(|&v| self.ray_dir[v as usize]).sum();
        sum.normalize_or(Vec3::NEG_Z)
    }

    /// The six corner positions of slab `s` of volume `t` (top then bottom, corner order).
    pub fn slab_corners(&self, t: usize, s: usize) -> [Vec3; 6] {
        let [a, b, c] = self.tris[t].map(|v| v as usize);
        let p = |v, k| self.level_position(v, k);
        [p(a, s), p(b, s), p(c, s), p(a, s + 1), p(b, s + 1), p(c, s + 1)]
    }

    /// Slab `s` of volume `t` with its irradiances and orientation.
    pub fn sub_volume(&self, t: usize, s: usize) -> SubVolume {
        let nb = self.bands;
        let mut e_h = Vec::with_capacity(6 * nb);
        let mut e_perp = Vec::with_capacity(6 * nb);
        for corner in 0..6 {
            let (level, c) = (s + corner / 3, corner % 3);
            e_h.extend((0..nb).map(|b| self.e_h(t, level, c, b)));
            e_perp.extend((0..nb).map(|b| self.e_perp(t, level, c, b)));
        }
        SubVolume {
            positions: self.slab_corners(t, s),
            e_h,
            e_perp,
            mean_dir: self.mean_direction(t),
            orientation: self.slab_orientation(t, s),
        }
    }

    /// The (surface vertex, level) that GL vertex `index` stands for.
    pub fn vertex_source(&self, index: u32) -> (usize, usize) {
        let index = index as usize;
        let (tk, corner) = (index / 3, index % 3);
        let (t, k) = (tk / self.level_count(), tk % self.level_count());
        (self.tris[t][corner] as usize, k)
    }
}

/// max(|A|, AREA_CLAMP |A_top|): the focusing clamp of the module docs.
pub(crate) fn clamp_area(signed: f32, top: f32) -> f32 {
    signed.abs().max(AREA_CLAMP * top.abs()).max(f32::MIN_POSITIVE)
}
