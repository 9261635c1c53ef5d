//! Light tracing from the sun for §5: the refracted and the reflected caustics.
//!
//! The launch grid is `light_trace`'s ([`RayGrid`]: one jittered ray per stratum of horizontal
//! area ΔA, flux E_sun s_z ΔA, the same seeding per strata row, so with no objects these are
//! the very rays of `light_trace::caustics_on_plane`). Each ray starts above the highest crest
//! and object and goes along −s:
//! 1. if it meets an object before the surface it is blocked: that light is the objects' direct
//!    sun (V_s in the shading), and the water behind gets nothing (the objects' shadow on the
//!    water and everything under it);
//! 2. at the surface (shading normal n, rays with n·s ≤ 0 carry nothing) it splits:
//!    (a) the refracted ray (`illumination::enter_water`: Snell with the band-mean index,
//!    Fresnel T per band) carries Φ T e^{−c l} to its first hit with an object or the floor
//!    below the water (l its path length): an object deposit, or floor bins;
//!    (b) the reflected ray reflect(−s, n) carries Φ R (R = 1 − T; no attenuation in air) to
//!    its first hit with an object: a reflective deposit. Reflected rays going down (possible
//!    only on slopes steeper than the sun's elevation allows) and rays missing every object
//!    leave the scene.
//!
//! Neither ray is tested against the surface again (the eye rays are not either): a reflected
//! ray grazing a crest, or a refracted one leaving through a steep flank, is not re-scattered.
//!
//! Work is split into fixed chunks of strata rows whose object deposits are concatenated in
//! chunk order and whose floor flux is summed in fixed point: the result does not depend on
//! the number of threads.

use glam::{Vec2, Vec3};

use super::density::{Deposits, FloorBins};
use super::geometry::{floor_hit, Objects};
use crate::illumination::enter_water;
use crate::optics::interface::reflect;
use crate::reference::light_trace::RayGrid;
use crate::surface::{SplitMix64, SurfaceMesh};

/// What the tracer needs to know of the scene, per band where it says so.
pub(crate) struct Tracer<'a> {
    pub(crate) mesh: &'a SurfaceMesh,
    pub(crate) objects: &'a Objects,
    pub(crate) floor: Option<f32>,
    /// Unit direction toward the sun.
    pub(crate) sun: Vec3,
    pub(crate) n_path: f32,
    pub(crate) n_band: Vec<f32>,
    pub(crate) c_band: Vec<f32>,
    pub(crate) grid: RayGrid,
    /// Flux of one ray per band, E_sun s_z ΔA.
    pub(crate) ray_flux: Vec<f32>,
}

/// The traced flux.
pub(crate) struct Traced {
    /// Refracted deposits on objects under the water.
    pub(crate) under: Deposits,
    /// Reflected deposits on objects above the water.
    pub(crate) reflected: Deposits,
    /// Per band: Σ Φ T over the rays entering the water, and Σ Φ over the rays blocked by
    /// objects before reaching it (f64, summed in chunk order).
    pub(crate) transmitted: Vec<f64>,
    pub(crate) blocked: Vec<f64>,
}

struct Chunk {
    under: Deposits,
    reflected: Deposits,
    transmitted: Vec<f64>,
    blocked: Vec<f64>,
}

impl Tracer<'_> {
    /// Traces every ray on the pool's threads (64 chunks of launch rows at most, merged in
    /// chunk order: the same bits on any number of threads), adding the floor's flux to
    /// `bins`. `bar` advances a row of the launch grid at a time.
    pub(crate) fn run(&self, bins: &FloorBins, bar: Option<&indicatif::ProgressBar>) -> Traced {
        let nb = self.ray_flux.len();
        let ny = self.grid.ny;
        let chunks = ny.clamp(1, 64);
        let per = ny.div_ceil(chunks);
        let parts = crate::parallel::map_each(chunks, |k| {
            let rows = (k * per).min(ny)..((k + 1) * per).min(ny);
            let n = rows.len() as u64;
            let c = self.rows(rows, bins);
            if let Some(b) = bar {
                b.inc(n);
            }
            c
        });
        let mut out = Traced {
            under: Deposits::new(nb),
            reflected: Deposits::new(nb),
            transmitted: vec![0.0; nb],
            blocked: vec![0.0; nb],
        };
        for c in parts {
            out.under.append(&c.under);
            out.reflected.append(&c.reflected);
            for b in 0..nb {
                out.transmitted[b] += c.transmitted[b];
                out.blocked[b] += c.blocked[b];
            }
        }
        out
    }

    fn rows(&self, rows: std::ops::Range<usize>, bins: &FloorBins) -> Chunk {
        let nb = self.ray_flux.len();
        let mut c = Chunk {
            under: Deposits::new(nb),
            reflected: Deposits::new(nb),
            transmitted: vec![0.0; nb],
            blocked: vec![0.0; nb],
        };
        let s = self.sun.normalize();
        if s.z <= 0.0 {
            return c; // the sun at or below the horizon: no direct light reaches the water
        }
        let g = &self.grid;
        let cell = (g.max - g.min) / Vec2::new(g.nx as f32, g.ny as f32);
        // Start above the highest crest and object; the ray still crosses z = 0 at q.
        let lift = (self.mesh.z_max.max(self.objects.top).max(0.0) + 1.0) / s.z;
        let (mut t, mut fl) = (vec![0.0f32; nb], vec![0.0f32; nb]);
        for j in rows {
            // The seeding of `light_trace` (one stream per strata row).
            let mut rng = SplitMix64::new(g.seed ^ (j as u64 + 1).wrapping_mul(0x9E37_79B9_7F4A_7C15));
            for i in 0..g.nx {
                let (u, v) = (rng.uniform() as f32, rng.uniform() as f32);
                let q = g.min + cell * Vec2::new(i as f32 + u, j as f32 + v);
                let origin = q.extend(0.0) + s * lift;
                let Some(hit) = self.mesh.intersect(origin, -s, 0.0) else {
                    continue;
                };
                if self.objects.blocks(origin, -s, 0.0, hit.t) {
                    for b in 0..nb {
                        c.blocked[b] += self.ray_flux[b] as f64;
                    }
                    continue;
                }
                let n = hit.normal;
                if n.dot(s) <= 0.0 {
                    continue; // T = R = 0 is not physical, but the ray's facet faces away
                }
                let p = hit.position;
                // (a) Refracted: Φ T e^{−c l} to the first object or the floor.
                let dir = enter_water(s, n, self.n_path, &self.n_band, &mut t);
                for ((acc, f), tb) in c.transmitted.iter_mut().zip(&self.ray_flux).zip(&t) {
                    *acc += (f * tb) as f64;
                }
                let t_floor = floor_hit(self.floor, p, dir);
                let hit = self.objects.hit(p, dir, 1e-5, t_floor.unwrap_or(f32::INFINITY));
                if let Some(l) = hit.map(|o| o.t).or(t_floor) {
                    for b in 0..nb {
                        fl[b] = self.ray_flux[b] * t[b] * (-self.c_band[b] * l).exp();
                    }
                    match hit {
                        Some(o) => c.under.push(o.p, o.ng, &fl),
                        None => bins.add((p + dir * l).truncate(), &fl),
                    }
                }
                // (b) Reflected: Φ R to the first object above the water.
                let r = reflect(-s, n);
                if r.z > 0.0 {
                    if let Some(o) = self.objects.hit(p, r, 1e-5, f32::INFINITY) {
                        for b in 0..nb {
                            fl[b] = self.ray_flux[b] * (1.0 - t[b]);
                        }
                        c.reflected.push(o.p, o.ng, &fl);
                    }
                }
            }
        }
        c
    }
}
