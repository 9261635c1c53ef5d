//! Monte Carlo of the full radiative transfer equation (all orders) for the §3 scene model: a
//! volumetric path tracer in the water, from the surface point P_s along the refracted view
//! ray t, one band at a time.
//!
//! * Free flights l ~ c e^{−c l} (c of the band); a flight that reaches the mean surface z = 0
//!   going up ends the path (light comes in only as the beams, by next-event estimation), one
//!   that reaches the floor reflects there.
//! * At a volume vertex x (the path arriving along u): next-event estimation to every beam,
//!   (1/c) Σ_j β(ω_j·(−u)) E_j e^{−c depth(x)/μ_j} (the beams reach x straight from the flat
//!   mean surface, as in the model), then the path carries on with weight × b/c into a
//!   direction drawn from the phase function about u (`Iop::sample_cos`, uniform azimuth).
//! * At the floor Q: next-event estimation ρ pattern/π Σ_j E_j e^{−c depth(Q)/μ_j}
//!   max(0, −ω_j·n_b), then a cosine-weighted bounce with weight × ρ pattern.
//! * Russian roulette from the third interaction on (survival = weight, at least 0.05).
//! * Tallies by order k = the number of interactions (volume scatterings and floor
//!   reflections) of the vertex whose next-event estimate is added: [1, 2, ≥ 3].
//!
//! Each (pixel, band) has its own SplitMix64 stream from `pixel_seed`, so results depend only
//! on the seed, not on threading.
use glam::Vec3;

use super::view::ViewRay;
use super::Setup;
use crate::optics::water::Iop;
use crate::surface::SplitMix64;

/// Per-order mean radiance in the water per band and its standard error.
#[derive(Clone, Debug, PartialEq)]
pub struct Tally {
    /// Mean radiance by order [1, 2, ≥ 3] per band, W m⁻² sr⁻¹ nm⁻¹ (in the water).
    pub mean: [Vec<f32>; 3],
    /// Its standard error by order per band.
    pub stderr: [Vec<f32>; 3],
    /// Standard error of the sum of the orders.
    pub stderr_total: Vec<f32>,
    /// Order 2 of the paths that never met the floor (two volume scatterings: the model's
    /// double term, also over a floor) and its standard error.
    pub volume_double: Vec<f32>,
    /// Standard error of `volume_double`.
    pub volume_double_stderr: Vec<f32>,
}

/// A pixel's seed from the run's seed (SplitMix64 finaliser of both).
pub fn pixel_seed(seed: u64, pixel: u64) -> u64 {
    let mut r = SplitMix64::new(seed ^ pixel.wrapping_mul(0xD1B5_4A32_D192_ED03));
    r.next_u64()
}

fn u01(r: &mut SplitMix64) -> f32 {
    (r.uniform() as f32).min(1.0 - f32::EPSILON)
}

/// A unit vector at cos θ from `axis`, azimuth 2π u.
fn around(axis: Vec3, cos: f32, u: f32) -> Vec3 {
    let helper = if axis.x.abs() < 0.7 { Vec3::X } else { Vec3::Y };
    let t1 = axis.cross(helper).normalize();
    let t2 = axis.cross(t1);
    let s = (1.0 - cos * cos).max(0.0).sqrt();
    let phi = std::f32::consts::TAU * u;
    (axis * cos + (t1 * phi.cos() + t2 * phi.sin()) * s).normalize()
}

/// `paths` paths per band along `ray`; radiance in the water (multiply by T/n² for air).
pub fn trace(setup: &Setup, ray: &ViewRay, paths: usize, seed: u64) -> Tally {
    let nb = setup.bands.len();
    let mut t = Tally {
        mean: std::array::from_fn(|_| vec![0.0; nb]),
        stderr: std::array::from_fn(|_| vec![0.0; nb]),
        stderr_total: vec![0.0; nb],
        volume_double: vec![0.0; nb],
        volume_double_stderr: vec![0.0; nb],
    };
    if paths == 0 {
        return t;
    }
    for b in 0..nb {
        let iop = setup.scene.water.model.iop(setup.bands[b].lambda);
        let mut rng = SplitMix64::new(seed.wrapping_add((b as u64 + 1).wrapping_mul(0x9E37_79B9_7F4A_7C15)));
        let (mut s1, mut s2) = ([0f64; 4], [0f64; 4]);
        let (mut t1, mut t2) = (0f64, 0f64);
        for _ in 0..paths {
            let v = path(setup, &iop, b, ray, &mut rng);
            for k in 0..4 {
                s1[k] += v[k];
                s2[k] += v[k] * v[k];
            }
            let tot = v[0] + v[1] + v[2];
            t1 += tot;
            t2 += tot * tot;
        }
        let n = paths as f64;
        let se = |s: f64, q: f64| ((q / n - (s / n).powi(2)).max(0.0) / (n - 1.0).max(1.0)).sqrt() as f32;
        for k in 0..3 {
            t.mean[k][b] = (s1[k] / n) as f32;
            t.stderr[k][b] = se(s1[k], s2[k]);
        }
        t.stderr_total[b] = se(t1, t2);
        t.volume_double[b] = (s1[3] / n) as f32;
        t.volume_double_stderr[b] = se(s1[3], s2[3]);
    }
    t
}

/// Next-event estimate of the beams' light scattered at `x` toward −`u` (the path's travel
/// `u`), without the 1/c.
fn beams_at(setup: &Setup, iop: &Iop, band: usize, x: Vec3, u: Vec3) -> f32 {
    let depth = (-x.z).max(0.0);
    let c = setup.c[band];
    setup
        .beams
        .iter()
        .map(|j| iop.vsf(-j.dir.dot(u)) * j.e[band] * (-c * depth / j.mu).exp())
        .sum()
}

/// One path: its contributions by order [1, 2, ≥ 3], then order 2 without the floor.
fn path(setup: &Setup, iop: &Iop, band: usize, ray: &ViewRay, rng: &mut SplitMix64) -> [f64; 4] {
    let c = setup.c[band];
    let albedo = iop.b / c;
    let material = setup.scene.bottom.material();
    let mut out = [0f64; 4];
    let mut floor_met = false;
    let (mut x, mut u) = (ray.origin, ray.dir);
    let mut weight = 1f32;
    let mut first = true;
    for order in 1..=10_000usize {
        let slot = order.min(3) - 1;
        // Boundaries along u: the floor, and (after the first segment) the mean surface.
        let floor = if first {
            ray.floor
        } else {
            setup.bathy.ray_distance(x, u)
        };
        let surface = if u.z > 0.0 && !first { -x.z / u.z } else { f32::INFINITY };
        first = false;
        let l = -(1.0 - u01(rng)).ln() / c;
        let to_floor = floor.unwrap_or(f32::INFINITY);
        if l < to_floor.min(surface) {
            x += u * l;
            x.z = x.z.min(0.0);
            let e = f64::from(weight * beams_at(setup, iop, band, x, u) / c);
            out[slot] += e;
            if order == 2 && !floor_met {
                out[3] += e;
            }
            weight *= albedo;
            let cos = iop.sample_cos(u01(rng), u01(rng));
            u = around(u, cos, u01(rng));
        } else if to_floor <= surface && to_floor.is_finite() {
            let Some((alb, pattern)) = material else {
                break;
            };
            let q = x + u * to_floor;
            let nrm = setup.bathy.normal(q.x, q.y);
            let rho = alb.at(setup.bands[band].lambda) * pattern.factor(q.x, q.y);
            let depth = (-q.z).max(0.0);
            let e: f32 = setup
                .beams
                .iter()
                .map(|j| j.e[band] * (-c * depth / j.mu).exp() * (-j.dir.dot(nrm)).max(0.0))
                .sum();
            out[slot] += f64::from(weight * rho / std::f32::consts::PI * e);
            weight *= rho;
            floor_met = true;
            // Cosine-weighted about the floor normal.
            let cos = u01(rng).sqrt();
            u = around(nrm, cos, u01(rng));
            x = q + nrm * 1e-4;
        } else {
            break; // leaves through the surface, or deep water beyond any floor
        }
        if order >= 3 {
            let q = weight.clamp(0.05, 1.0);
            if u01(rng) >= q {
                break;
            }
            weight /= q;
        }
        if weight <= 0.0 {
            break;
        }
    }
    out
}
