//! The scene model of §4, shared by the GPU passes (as uniforms and vertex data) and the CPU
//! reference (`reference::underwater`, directly).
//!
//! **Direct sunlight** under the waves is the illumination volumes' flux-conserving irradiance
//! (`illumination`): E_⊥ at the volume vertices, so a surface with unit normal n facing the
//! light receives E = E_⊥ max(0, −r·n) (r the refracted ray direction), and a Lambertian
//! surface of albedo ρ returns ρ/π E (the caustic). Only the surface mesh's extent is lit.
//!
//! **Ambient light (choice; the thesis's scenes are lit by the sun only).** The sky enters
//! through the mean surface with irradiance E_a0 = ∫ L_sky T(θ) cos θ dω on a horizontal plane
//! just below it, and is treated as an isotropic radiance field L_a(z) = E_a0 e^{−K z}/π at
//! depth z, with the diffuse attenuation K = a + b_b (Kirk 1994's first-order estimate; no
//! multiple scattering beyond that). A surface point gets ρ/π E_a0 e^{−K z}.
//!
//! **Along a viewing ray** of length d from the eye: L_eye = L_end e^{−c d} + L_w (1 − e^{−c d})
//! where L_w = (2 b_b / c) L_a(z_eye) is the in-scattered ambient — distant things fade to the
//! water colour L_w. (An isotropic field would give b L_a per metre, but the phase functions of
//! sea water are strongly forward-peaked, so a downwelling field scatters little toward a
//! horizontal or upward-looking ray: the scattering past 90°, b_b, doubled for the side lobes,
//! is the share used — a deliberately crude closure, the same in the GPU and the reference.) The sun's in-scattering is the
//! light shafts (§4.1), added separately.
//!
//! **The surface from below.** A viewing ray meeting the surface (normal n, up) at cos θ_w =
//! d·n refracts into air when sin θ_w < 1/n (Snell's window, a cone of half-angle
//! asin(1/n) ≈ 48.6° about the normal) and carries L_air T n² (radiance gains n² entering the
//! denser medium, Nicodemus 1963) plus R L_w; outside it is totally reflected: L_w.
use glam::{Mat4, Vec2, Vec3};

use crate::optics::interface::{fresnel_reflectance, refract};
use crate::optics::water::Iop;
use crate::scene::lighting::Lighting;
use crate::scene::models::{self, TriangleMesh};
use crate::scene::{Bottom, BottomPattern, Scene};

/// Floor grid cells per side.
pub const FLOOR_CELLS: usize = 160;
/// The floor grid spans the surface mesh's extent grown by this factor about its centre.
pub const FLOOR_EXTENT: f32 = 4.0;

/// Everything the under-water view needs at one wavelength.
#[derive(Clone, Debug)]
pub struct BandOptics {
    pub lambda: f32,
    pub n: f32,
    pub iop: Iop,
    /// Beam attenuation c = a + b, m⁻¹.
    pub c: f32,
    /// Diffuse attenuation of the ambient light K = a + b_b, m⁻¹.
    pub k_d: f32,
    /// Sun irradiance perpendicular to its rays, above the water.
    pub e_sun: f32,
    /// Ambient (sky) irradiance just below the mean surface, E_a0.
    pub e_amb0: f32,
    /// Floor albedo (0 without a floor).
    pub floor_albedo: f32,
}

impl BandOptics {
    pub fn all(scene: &Scene, light: &Lighting) -> Vec<BandOptics> {
        scene
            .bands
            .centres
            .iter()
            .map(|&lambda| {
                let n = scene.water.index(lambda);
                let iop = scene.water.model.iop(lambda);
                let e_amb0 = light.sky_integral(lambda, |t| 1.0 - fresnel_reflectance(t.cos(), 1.0, n));
                BandOptics {
                    lambda,
                    n,
                    c: iop.c(),
                    k_d: iop.a + iop.backscattering(),
                    e_sun: light.sun_irradiance(lambda),
                    e_amb0,
                    floor_albedo: scene.bottom.material().map_or(0.0, |(a, _)| a.at(lambda)),
                    iop,
                }
            })
            .collect()
    }

    /// Ambient irradiance on a surface at height z (< 0): E_a0 e^{−K |z|}.
    pub fn ambient(&self, z: f32) -> f32 {
        self.e_amb0 * (-self.k_d * z.min(0.0).abs()).exp()
    }

    /// The water colour seen from the eye at height z: L_w = (2 b_b / c) E_a(z)/π.
    pub fn water_colour(&self, z_eye: f32) -> f32 {
        if self.c > 0.0 {
            2.0 * self.iop.backscattering() / self.c * self.ambient(z_eye) / std::f32::consts::PI
        } else {
            0.0
        }
    }

    /// Radiance just below the surface toward the eye, for a viewing ray `dir` (going up) at a
    /// surface point with unit normal `n` (z > 0); `sky(ω)` is the radiance above the water.
    /// The refracted direction uses `n_path` (see [`path_index`]), Fresnel this band's index.
    /// Mirrored in `glsl/underwater/surface.frag`.
    pub fn from_below(&self, dir: Vec3, n: Vec3, n_path: f32, water_colour: f32, sky: impl Fn(Vec3) -> f32) -> f32 {
        let cos_w = dir.dot(n).abs();
        let r = fresnel_reflectance(cos_w, self.n, 1.0);
        if r >= 1.0 {
            return water_colour; // total internal reflection
        }
        let n_facing = if dir.dot(n) > 0.0 { -n } else { n };
        match refract(dir, n_facing, n_path) {
            Some(t) if t.z > 0.0 => (1.0 - r) * self.n * self.n * sky(t) + r * water_colour,
            _ => water_colour,
        }
    }
}

/// The band-mean index, for ray directions (dispersion bends rays by < 0.3° over 400–700 nm).
pub fn path_index(bands: &[BandOptics]) -> f32 {
    bands.iter().map(|b| b.n).sum::<f32>() / bands.len().max(1) as f32
}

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
pub fn split_at_waterline(m: &TriangleMesh, above: f32, below: f32) -> (TriangleMesh, Vec<f32>) {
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

/// The objects (merged, with a scalar albedo per vertex) and the floor.
#[derive(Clone, Debug, Default)]
pub struct SceneGeometry {
    pub objects: TriangleMesh,
    pub object_albedo: Vec<f32>,
    pub floor: Option<TriangleMesh>,
}

impl SceneGeometry {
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
pub fn floor_mesh(scene: &Scene) -> Option<TriangleMesh> {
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

/// The shadow map's frame: an orthographic view along the mean refracted sun direction `r`
/// covering the objects' bounds. Light-space depth is s = r·x (metres along the light).
#[derive(Clone, Copy, Debug)]
pub struct ShadowFrame {
    /// World → clip (x, y in −1..1 over the map; z from s).
    pub matrix: Mat4,
    pub dir: Vec3,
    /// Depth bias, metres.
    pub bias: f32,
}

impl ShadowFrame {
    pub fn new(r: Vec3, bounds: Option<(Vec3, Vec3)>, size: usize) -> ShadowFrame {
        let dir = r.normalize();
        let (lo, hi) = bounds.unwrap_or((Vec3::splat(-1.0), Vec3::splat(1.0)));
        let centre = (lo + hi) * 0.5;
        let radius = ((hi - lo).length() * 0.5).max(1e-3) * 1.02;
        let up = if dir.x.abs() < 0.9 { Vec3::X } else { Vec3::Y };
        let view = Mat4::look_to_rh(centre - dir * 2.0 * radius, dir, up);
        let proj = Mat4::orthographic_rh_gl(-radius, radius, -radius, radius, 0.0, 4.0 * radius);
        ShadowFrame {
            matrix: proj * view,
            dir,
            // Two texels of slope-scaled slack (texel = 2 radius / size).
            bias: 4.0 * radius / size as f32 + 1e-3,
        }
    }

    /// Map coordinates (0..1, 0..1) of a world point.
    pub fn uv(&self, x: Vec3) -> Vec2 {
        let c = self.matrix.project_point3(x);
        Vec2::new(c.x * 0.5 + 0.5, c.y * 0.5 + 0.5)
    }

    /// Whether `x` lies behind the occluder depth `map_depth` stored at its texel.
    pub fn shadowed(&self, x: Vec3, map_depth: f32) -> bool {
        self.dir.dot(x) > map_depth + self.bias
    }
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
