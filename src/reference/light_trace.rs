//! Light tracing: the ground truth for the caustic irradiance of §4.2 and §5.1 (Iwasaki,
//! Dobashi & Nishita, CGF 21(4) 2002; CGF 22(3) 2003), sharing none of the illumination
//! volumes' discretisation (no vertex rays, no cross-sections, no sample planes).
//!
//! Sunlight is a bundle of parallel rays. Rays are launched on a stratified, jittered grid of
//! points where they would cross the plane z = 0 (one ray per stratum of horizontal area ΔA, a
//! seeded [`SplitMix64`] per stratum row, so the result depends only on the seed), from above
//! the mesh along −s. A parallel beam of perpendicular irradiance E crosses a horizontal plane
//! with irradiance E cos θ_s = E s_z, so each ray carries the flux E s_z ΔA. Each ray is
//! intersected exactly with the mesh ([`SurfaceMesh::intersect`], also the flat plane z = 0
//! around it), refracted with the interpolated shading normal (Snell,
//! [`crate::optics::interface::refract`]) and weighted by the Fresnel transmittance
//! T = 1 − R(n·s) per band; rays whose shading normal faces away from the sun (n·s ≤ 0) carry
//! nothing. In the water the flux decays as exp(−c l) along the path length l (Beer–Lambert).
//! Refracted rays are not tested against the surface again (they travel down, away from a
//! height field, except at extreme slopes).
//!
//! [`caustics_on_plane`] splats the rays where they cross a horizontal receiving plane into a
//! grid (box filter): irradiance = flux per cell area. [`trace_refracted`] hands every
//! refracted ray to the caller, for any other receiver (the bottom, object triangles).

use crate::illumination::enter_water;
use crate::surface::{SplitMix64, SurfaceMesh};
use glam::{Vec2, Vec3};
use std::ops::Range;

/// The launch grid: `nx × ny` strata over `[min, max]` on the plane z = 0, one jittered ray
/// each, seeded by `seed`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RayGrid {
    /// Corner of least x and y, metres.
    pub min: Vec2,
    /// Corner of greatest x and y, metres.
    pub max: Vec2,
    /// Strata along x.
    pub nx: usize,
    /// Strata along y.
    pub ny: usize,
    /// Seed of the jitter (one SplitMix64 stream per stratum row).
    pub seed: u64,
}

impl RayGrid {
    /// Strata over the mesh's xy extent with about `density` rays per square metre.
    pub fn over_mesh(mesh: &SurfaceMesh, density: f32, seed: u64) -> RayGrid {
        let size = mesh.max - mesh.min;
        let per_m = density.max(0.0).sqrt();
        RayGrid {
            min: mesh.min,
            max: mesh.max,
            nx: ((size.x * per_m).ceil() as usize).max(1),
            ny: ((size.y * per_m).ceil() as usize).max(1),
            seed,
        }
    }

    /// Horizontal area ΔA of one stratum, m².
    pub fn stratum_area(&self) -> f32 {
        let s = (self.max - self.min) / Vec2::new(self.nx as f32, self.ny as f32);
        s.x * s.y
    }

    /// Flux of one ray of a beam with perpendicular irradiance `e` (W m⁻² nm⁻¹) from
    /// `sun_dir`: E s_z ΔA (the beam's irradiance on a horizontal plane, times the stratum
    /// area), W nm⁻¹.
    pub fn ray_flux(&self, sun_dir: Vec3, e: f32) -> f32 {
        e * sun_dir.normalize().z.max(0.0) * self.stratum_area()
    }
}

/// Trace the strata rows `rows` of `rays`; see [`trace_refracted`].
#[allow(clippy::too_many_arguments)]
fn trace_rows(
    mesh: &SurfaceMesh,
    sun_dir: Vec3,
    n_geom: f32,
    n_band: &[f32],
    rays: &RayGrid,
    rows: Range<usize>,
    f: &mut impl FnMut(Vec3, Vec3, &[f32]),
    bar: Option<&indicatif::ProgressBar>,
) {
    let s = sun_dir.normalize();
    if s.z <= 0.0 {
        return; // sun at or below the horizon: no direct light enters
    }
    let cell = (rays.max - rays.min) / Vec2::new(rays.nx as f32, rays.ny as f32);
    // Start above the highest crest: x(0) + s (z_max + 1) / s_z still crosses z = 0 at x(0).
    let lift = (mesh.z_max.max(0.0) + 1.0) / s.z;
    let mut t_band = vec![0.0; n_band.len()];
    for j in rows {
        let mut rng = SplitMix64::new(rays.seed ^ (j as u64 + 1).wrapping_mul(0x9E37_79B9_7F4A_7C15));
        for i in 0..rays.nx {
            let (u, v) = (rng.uniform() as f32, rng.uniform() as f32);
            let q = rays.min + cell * Vec2::new(i as f32 + u, j as f32 + v);
            let origin = q.extend(0.0) + s * lift;
            let Some(hit) = mesh.intersect(origin, -s, 0.0) else {
                continue;
            };
            if hit.normal.dot(s) <= 0.0 {
                continue; // T = 0: the shading normal faces away from the sun
            }
            let dir = enter_water(s, hit.normal, n_geom, n_band, &mut t_band);
            f(hit.position, dir, &t_band);
        }
        if let Some(b) = bar {
            b.inc(1);
        }
    }
}

/// Every refracted sun ray of the launch grid `rays`: `f(origin, dir, t_band)` with the
/// surface hit point, the unit refracted direction (z < 0) and the Fresnel transmittance per
/// band (index `n_band`; `n_geom` bends the ray). The ray's flux in the water just below the
/// surface is `rays.ray_flux(sun_dir, E_sun) × t_band`. Rays that miss or carry nothing are
/// skipped. `bar` advances a row of strata at a time.
pub fn trace_refracted(
    mesh: &SurfaceMesh,
    sun_dir: Vec3,
    n_geom: f32,
    n_band: &[f32],
    rays: &RayGrid,
    mut f: impl FnMut(Vec3, Vec3, &[f32]),
    bar: Option<&indicatif::ProgressBar>,
) {
    trace_rows(mesh, sun_dir, n_geom, n_band, rays, 0..rays.ny, &mut f, bar);
}

/// [`trace_refracted`] over the strata rows `rows` of `rays` only (each row's jitter is its
/// own: the rows traced apart give the same rays as the whole grid).
#[allow(clippy::too_many_arguments)]
pub fn trace_refracted_rows(
    mesh: &SurfaceMesh,
    sun_dir: Vec3,
    n_geom: f32,
    n_band: &[f32],
    rays: &RayGrid,
    rows: Range<usize>,
    mut f: impl FnMut(Vec3, Vec3, &[f32]),
    bar: Option<&indicatif::ProgressBar>,
) {
    trace_rows(mesh, sun_dir, n_geom, n_band, rays, rows, &mut f, bar);
}

/// Caustic irradiance per band on the horizontal plane z = −`depth`, on the `nx × ny` grid over
/// `[grid_min, grid_max]` (row-major, `j * nx + i`), by light tracing with about
/// `rays_per_cell` rays per receiving cell launched over the whole mesh extent (seed `seed`).
/// Irradiance is the flux landing in a cell per cell area; `e_sun` is the perpendicular solar
/// irradiance and `c_band` the attenuation (m⁻¹) per band. Runs on all cores; the result does
/// not depend on their number.
#[allow(clippy::too_many_arguments)]
pub fn caustics_on_plane(
    mesh: &SurfaceMesh,
    sun_dir: Vec3,
    e_sun: &[f32],
    n_geom: f32,
    n_band: &[f32],
    c_band: &[f32],
    depth: f32,
    grid_min: Vec2,
    grid_max: Vec2,
    nx: usize,
    ny: usize,
    rays_per_cell: usize,
    seed: u64,
) -> Vec<Vec<f32>> {
    let nb = e_sun.len();
    assert!(n_band.len() == nb && c_band.len() == nb, "one value per band");
    let cell = (grid_max - grid_min) / Vec2::new(nx as f32, ny as f32);
    let cell_area = cell.x * cell.y;
    let rays = RayGrid::over_mesh(mesh, rays_per_cell as f32 / cell_area, seed);
    let flux: Vec<f32> = e_sun.iter().map(|&e| rays.ray_flux(sun_dir, e)).collect();
    // Fixed chunks of strata rows, summed in chunk order: deterministic for any thread count.
    let chunks = rays.ny.clamp(1, 32);
    let rows_per = rays.ny.div_ceil(chunks);
    let grids = crate::parallel::map_each(chunks, |k| {
        let mut grid = vec![0.0f32; nb * nx * ny];
        let rows = (k * rows_per).min(rays.ny)..((k + 1) * rows_per).min(rays.ny);
        let mut splat = |o: Vec3, d: Vec3, t: &[f32]| {
            let l = (-depth - o.z) / d.z; // path length to z = −depth (|d| = 1)
            if l.is_nan() || l < 0.0 {
                return; // hit below the receiving plane, or NaN
            }
            let q = (o + l * d).truncate();
            let c = ((q - grid_min) / cell).floor();
            if c.x < 0.0 || c.y < 0.0 || c.x >= nx as f32 || c.y >= ny as f32 {
                return;
            }
            let idx = c.y as usize * nx + c.x as usize;
            for b in 0..nb {
                // Φ_ray T e^{−c l} (Fresnel, Beer–Lambert).
                grid[b * nx * ny + idx] += flux[b] * t[b] * (-c_band[b] * l).exp();
            }
        };
        trace_rows(mesh, sun_dir, n_geom, n_band, &rays, rows, &mut splat, None);
        grid
    });
    let mut out = vec![vec![0.0f32; nx * ny]; nb];
    for grid in grids {
        for (b, band) in out.iter_mut().enumerate() {
            for (o, g) in band.iter_mut().zip(grid.iter().skip(b * nx * ny)) {
                *o += g / cell_area; // irradiance = flux per cell area
            }
        }
    }
    out
}
