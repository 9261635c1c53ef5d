//! The scene model of §3, shared by the GPU method and the CPU reference: the light in the
//! water, the bathymetry, and the closed forms for homogeneous water.
//!
//! **Light in the water.** Sunlight and skylight enter through the *mean* (flat) surface — the
//! focusing of light by the waves (caustics) belongs to §4/§5 — as a list of parallel beams:
//! the sun, and the sky split into `sky_theta × sky_phi` patches of equal Δθ Δφ, each a beam
//! from the patch centre carrying L_sky ΔΩ. A beam from zenith angle θ with irradiance E
//! (perpendicular to its rays) refracts to θ′ (sin θ = n sin θ′) and has, just below the
//! surface, the perpendicular irradiance
//!     E′ = E T(θ) cos θ / cos θ′          (flux per horizontal area E cos θ T, spread over 1/cos θ′)
//! and at depth z: E′ exp(−c z / cos θ′).
//!
//! **Bathymetry.** Infinite, constant depth, or a sloping plane clamped between a shallowest
//! and a deepest depth (a shore or reef slope).
use glam::{Vec2, Vec3};

use crate::optics::interface::fresnel_reflectance;
use crate::scene::lighting::Lighting;
use crate::scene::Scene;

/// A parallel beam in the water.
#[derive(Clone, Debug, PartialEq)]
pub struct WaterLight {
    /// Direction of travel in the water (unit, z < 0).
    pub dir: Vec3,
    /// cos θ′ = −dir.z.
    pub mu: f32,
    /// Perpendicular irradiance just below the surface per band, W m⁻² nm⁻¹.
    pub e: Vec<f32>,
    /// True for the sun's beam.
    pub is_sun: bool,
}

/// The refracted direction of travel of light from zenith angle θ, azimuth φ (toward the
/// light), and cos θ′.
fn refracted_beam(theta: f32, phi: f32, n: f32) -> (Vec3, f32) {
    let s = theta.sin() / n;
    let mu = (1.0 - s * s).max(0.0).sqrt();
    (Vec3::new(-s * phi.cos(), -s * phi.sin(), -mu), mu)
}

/// The beams in the water: the sun (if its irradiance is > 0) first, then the sky patches
/// (those with non-zero radiance). The beam geometry uses `n_path` (the band-mean index);
/// Fresnel uses each band's index.
pub fn water_lights(scene: &Scene, light: &Lighting, n_path: f32, sky_theta: usize, sky_phi: usize) -> Vec<WaterLight> {
    let bands = &scene.bands.centres;
    let mut out = Vec::new();
    let beam = |theta: f32, phi: f32, e_of: &dyn Fn(f32) -> f32, is_sun: bool| {
        let (dir, mu) = refracted_beam(theta, phi, n_path);
        let e = bands
            .iter()
            .map(|&l| {
                let n = scene.water.index(l);
                let t = 1.0 - fresnel_reflectance(theta.cos(), 1.0, n);
                e_of(l) * t * theta.cos() / mu
            })
            .collect();
        WaterLight { dir, mu, e, is_sun }
    };
    if scene.sun.irradiance > 0.0 {
        out.push(beam(
            scene.sun.zenith,
            scene.sun.azimuth,
            &|l| light.sun_irradiance(l),
            true,
        ));
    }
    let (dt, dp) = (
        std::f32::consts::FRAC_PI_2 / sky_theta as f32,
        std::f32::consts::TAU / sky_phi as f32,
    );
    for j in 0..sky_theta {
        let th = (j as f32 + 0.5) * dt;
        // Solid angle of the patch: (cos θ0 − cos θ1) Δφ, exact for the band of zenith angles.
        let d_omega = ((j as f32 * dt).cos() - ((j + 1) as f32 * dt).cos()) * dp;
        for i in 0..sky_phi {
            let ph = (i as f32 + 0.5) * dp;
            let d = Vec3::new(th.sin() * ph.cos(), th.sin() * ph.sin(), th.cos());
            let b = beam(th, ph, &|l| light.sky(d, l) * d_omega, false);
            if b.e.iter().any(|&e| e > 0.0) {
                out.push(b);
            }
        }
    }
    out
}

/// The sea floor.
#[derive(Clone, Debug, PartialEq)]
pub enum Bathymetry {
    /// No floor: deep water.
    Infinite,
    /// Depth D (metres) everywhere.
    Constant(f32),
    /// A depth map, bilinear between its samples.
    Grid(std::sync::Arc<crate::scene::DepthGrid>),
    /// depth(x) = clamp(d0 + tan(slope) (x − origin)·u, d_min, d_max), u the unit direction of
    /// increasing depth.
    Slope {
        /// Where the depth is d0, metres.
        origin: Vec2,
        /// Depth at the origin, metres.
        d0: f32,
        /// tan(slope) u: depth gained per metre along x and y.
        gradient: Vec2,
        /// Shallowest depth, metres.
        d_min: f32,
        /// Deepest depth, metres.
        d_max: f32,
    },
}

impl Bathymetry {
    /// The scene's `[bottom]`.
    pub fn from_scene(bottom: &crate::scene::Bottom) -> Bathymetry {
        use crate::scene::Bottom;
        match *bottom {
            Bottom::Infinite => Bathymetry::Infinite,
            Bottom::Constant { depth, .. } => Bathymetry::Constant(depth),
            Bottom::HeightMap { ref grid, .. } => Bathymetry::Grid(grid.clone()),
            Bottom::Slope {
                depth,
                origin,
                slope,
                direction,
                min_depth,
                max_depth,
                ..
            } => Bathymetry::Slope {
                origin,
                d0: depth,
                gradient: Vec2::new(direction.cos(), direction.sin()) * slope.tan(),
                d_min: min_depth,
                d_max: max_depth,
            },
        }
    }

    /// Depth under the mean surface at (x, y) (positive, metres); None for infinite.
    fn depth(&self, x: f32, y: f32) -> Option<f32> {
        match *self {
            Bathymetry::Infinite => None,
            Bathymetry::Constant(d) => Some(d),
            Bathymetry::Grid(ref g) => Some(g.depth(x, y)),
            Bathymetry::Slope {
                origin,
                d0,
                gradient,
                d_min,
                d_max,
            } => Some((d0 + gradient.dot(Vec2::new(x, y) - origin)).clamp(d_min, d_max)),
        }
    }

    /// Upward unit normal of the floor at (x, y).
    pub fn normal(&self, x: f32, y: f32) -> Vec3 {
        match *self {
            Bathymetry::Grid(ref g) => {
                // Central differences over one sample spacing (mirrored in floor.glsl).
                let h = g.cell();
                let dx = (g.depth(x + h.x, y) - g.depth(x - h.x, y)) / (2.0 * h.x);
                let dy = (g.depth(x, y + h.y) - g.depth(x, y - h.y)) / (2.0 * h.y);
                Vec3::new(dx, dy, 1.0).normalize()
            }
            Bathymetry::Slope {
                origin,
                d0,
                gradient,
                d_min,
                d_max,
            } => {
                let d = d0 + gradient.dot(Vec2::new(x, y) - origin);
                if d > d_min && d < d_max {
                    // z_floor = −depth, so ∇z = −gradient; normal ∝ (gradient, 1).
                    Vec3::new(gradient.x, gradient.y, 1.0).normalize()
                } else {
                    Vec3::Z
                }
            }
            _ => Vec3::Z,
        }
    }

    /// Distance along `dir` (unit) from `p` (in the water, z < 0) to the floor, or None when the
    /// ray never meets it. Exact for the piecewise-planar floors.
    pub fn ray_distance(&self, p: Vec3, dir: Vec3) -> Option<f32> {
        match *self {
            Bathymetry::Infinite => None,
            Bathymetry::Constant(d) => (dir.z < 0.0).then(|| (p.z + d) / -dir.z),
            Bathymetry::Grid(ref g) => {
                // March in steps of half a sample spacing until the ray is below the floor, then
                // bisect. A ray going up never meets it; one going down does before the deepest
                // sample's depth.
                if dir.z >= 0.0 {
                    return None;
                }
                let below = |l: f32| {
                    let q = p + dir * l;
                    q.z + g.depth(q.x, q.y) < 0.0
                };
                let end = (p.z + g.max_depth()) / -dir.z + 1e-3;
                let step = 0.5 * g.cell().min_element().max(1e-3);
                let (mut a, mut l) = (0.0f32, 0.0f32);
                loop {
                    let next = (l + step).min(end);
                    if below(next) {
                        let mut b = next;
                        a = l;
                        for _ in 0..30 {
                            let m = 0.5 * (a + b);
                            if below(m) {
                                b = m;
                            } else {
                                a = m;
                            }
                        }
                        return Some(0.5 * (a + b));
                    }
                    if next >= end {
                        return Some(end.max(a));
                    }
                    l = next;
                }
            }
            Bathymetry::Slope {
                origin,
                d0,
                gradient,
                d_min,
                d_max,
            } => {
                // f(l) = z(l) + depth(x(l)) crosses 0 where the ray goes below the floor. Each
                // of the three planes (shallow flat, slope, deep flat) is tried; a candidate
                // counts where that plane is the active piece.
                let mut best: Option<f32> = None;
                let mut consider = |l: f32| {
                    if l > 1e-6 && l.is_finite() {
                        let q = p + dir * l;
                        let dep = self.depth(q.x, q.y).unwrap_or(f32::INFINITY);
                        if (q.z + dep).abs() <= 1e-3 * (1.0 + dep) && best.is_none_or(|b| l < b) {
                            best = Some(l);
                        }
                    }
                };
                for flat in [d_min, d_max] {
                    if dir.z != 0.0 {
                        consider((p.z + flat) / -dir.z);
                    }
                }
                // z + d0 + g·(xy − o) = 0 along the ray: (p.z + d0 + g·(p.xy − o)) + l (dir.z + g·dir.xy) = 0
                let a = dir.z + gradient.dot(Vec2::new(dir.x, dir.y));
                if a != 0.0 {
                    consider(-(p.z + d0 + gradient.dot(Vec2::new(p.x, p.y) - origin)) / a);
                }
                best
            }
        }
    }
}

/// The path integral of single scattering arriving at a point P at depth z0 along a direction
/// of travel ω: the scattering points Q(l) = P − l ω lie at depth z0 + l w with w = ω.z, the
/// beam (cos θ′ = μ) reaches Q attenuated by exp(−c depth/μ), and the scattered light is
/// attenuated by exp(−c l) on its way to P:
///     ∫_0^L exp(−c (z0 + l w)/μ) exp(−c l) dl = e^{−c z0/μ} (1 − e^{−κL})/κ,  κ = c (1 + w/μ).
/// So L1(P, ω) = Σ_beams β(ω_j·ω) E_j · l1_path_integral(c, z0, μ_j, ω.z, L).
pub fn l1_path_integral(c: f32, z0: f32, mu: f32, w: f32, length: f32) -> f32 {
    let kappa = c * (1.0 + w / mu);
    let head = (-c * z0 / mu).exp();
    if kappa.abs() < 1e-7 {
        head * length
    } else if length.is_infinite() {
        if kappa > 0.0 {
            head / kappa
        } else {
            f32::INFINITY
        }
    } else {
        head * (-(-kappa * length).exp_m1()) / kappa
    }
}

/// The length L of the backward path from `p` in direction `back` (unit, the reverse of the
/// light's travel) inside the water: to the mean surface z = 0 (going up) or to the floor
/// (|P Q_P| of the thesis's figure 2), infinite in deep water going down.
pub fn backward_length(bathy: &Bathymetry, p: Vec3, back: Vec3) -> f32 {
    let to_surface = if back.z > 0.0 { -p.z / back.z } else { f32::INFINITY };
    let to_floor = bathy.ray_distance(p, back).unwrap_or(f32::INFINITY);
    to_surface.min(to_floor)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn path_integral_matches_quadrature() {
        let (c, z0, mu) = (0.2f32, 3.0f32, 0.8f32);
        for (w, len) in [(0.5f32, 4.0f32), (-0.6, 4.9), (0.0, 10.0), (-0.8, 3.0)] {
            let n = 200_000;
            let dl = len as f64 / n as f64;
            let q: f64 = (0..n)
                .map(|i| {
                    let l = (i as f64 + 0.5) * dl;
                    (-(c as f64) * (z0 as f64 + l * w as f64) / mu as f64).exp() * (-(c as f64) * l).exp() * dl
                })
                .sum();
            let q = q as f32;
            let f = l1_path_integral(c, z0, mu, w, len);
            assert!((f - q).abs() < 1e-4 * q, "w {w}: {f} vs {q}");
        }
    }

    #[test]
    fn slope_distance_hits_the_floor() {
        let b = Bathymetry::Slope {
            origin: Vec2::ZERO,
            d0: 5.0,
            gradient: Vec2::new(0.0, 0.2),
            d_min: 1.0,
            d_max: 12.0,
        };
        let mut rng = 12345u32;
        let mut r = || {
            rng ^= rng << 13;
            rng ^= rng >> 17;
            rng ^= rng << 5;
            rng as f32 / u32::MAX as f32
        };
        for _ in 0..500 {
            let p = Vec3::new(r() * 40.0 - 20.0, r() * 60.0 - 30.0, -0.2 - r() * 0.5);
            let dir = Vec3::new(r() - 0.5, r() - 0.5, -r()).normalize();
            if let Some(l) = b.ray_distance(p, dir) {
                let q = p + dir * l;
                assert!((q.z + b.depth(q.x, q.y).unwrap()).abs() < 2e-3, "{q:?}");
                // No earlier crossing: march.
                let steps = 400;
                for i in 1..steps {
                    let s = p + dir * (l * i as f32 / steps as f32 * 0.995);
                    assert!(s.z + b.depth(s.x, s.y).unwrap() > -1e-3, "crossed earlier at {s:?}");
                }
            }
        }
    }

    #[test]
    fn depth_grid_sampling_a_slope_meets_rays_where_the_slope_does() {
        let slope = Bathymetry::Slope {
            origin: Vec2::ZERO,
            d0: 5.0,
            gradient: Vec2::new(0.0, 0.2),
            d_min: 1.0,
            d_max: 12.0,
        };
        let (nx, ny, min, max) = (5usize, 121usize, Vec2::new(-50.0, -60.0), Vec2::new(50.0, 60.0));
        let depths = (0..ny)
            .flat_map(|j| {
                let y = min.y + (max.y - min.y) * j as f32 / (ny - 1) as f32;
                let d = slope.depth(0.0, y).unwrap();
                std::iter::repeat_n(d, nx)
            })
            .collect();
        let grid = Bathymetry::Grid(std::sync::Arc::new(crate::scene::DepthGrid {
            nx,
            ny,
            min,
            max,
            depths,
        }));
        let mut rng = 777u32;
        let mut r = || {
            rng ^= rng << 13;
            rng ^= rng >> 17;
            rng ^= rng << 5;
            rng as f32 / u32::MAX as f32
        };
        for _ in 0..300 {
            let p = Vec3::new(r() * 40.0 - 20.0, r() * 60.0 - 30.0, -0.2 - r() * 0.5);
            let dir = Vec3::new(r() - 0.5, r() - 0.5, -r() - 0.05).normalize();
            let (a, b) = (slope.ray_distance(p, dir).unwrap(), grid.ray_distance(p, dir).unwrap());
            assert!((a - b).abs() < 0.02 + 0.01 * a, "slope {a} vs grid {b}");
            let n = grid.normal(p.x, p.y);
            assert!(
                n.z > 0.9 && (n - slope.normal(p.x, p.y)).length() < 0.05
                    || (p.y - (-20.0)).abs() < 2.0
                    || (p.y - 35.0).abs() < 2.0
            );
        }
        assert!(grid.ray_distance(Vec3::new(0.0, 0.0, -1.0), Vec3::Z).is_none());
    }
}
