//! The precomputed tables of §3 (CPU, once per scene; "Precomputation: tables" in the thesis):
//! the VSF by angle, the beams, the luminance table L1(z_k, ω_m, L) ΔΩ_m over path length, and
//! the distance table |P_k Q_P| from points of each sample plane to the floor along each
//! sample direction (figure 2).
use glam::{Vec2, Vec3};
use rayon::prelude::*;

use super::directions::{Directions, VsfLookup};
use super::model::{l1_path_integral, Bathymetry, WaterLight};
use crate::optics::water::Iop;

/// Entries of the VSF table over u = sin(θ/2) (θ ≈ 2u near the forward peak: 0.11° steps).
pub(super) const VSF_ENTRIES: usize = 1024;

/// β(θ) for four bands (RGBA) at u = sin(θ/2) = i / (N − 1), i.e. cos θ = 1 − 2u².
pub(super) fn vsf_table(iops: &[Iop; 4]) -> Vec<f32> {
    let mut out = Vec::with_capacity(VSF_ENTRIES * 4);
    for i in 0..VSF_ENTRIES {
        let u = i as f32 / (VSF_ENTRIES - 1) as f32;
        let cos = 1.0 - 2.0 * u * u;
        out.extend(iops.iter().map(|iop| iop.vsf(cos)));
    }
    out
}

/// Largest cell radius [`cap_average`] is asked for, radians (larger cells are clamped to it).
const CAP_R_MAX: f32 = 0.6;

/// Mean of `f(cos γ)` over a cap of radius r centred at angle α from the pole: for f = β, the
/// cell-averaged β̄(α, r). A direction cell of Eq. (1) stands for all of its directions, so a
/// sky beam's first scattering into it is β averaged over the cell (as a cap of the same solid
/// angle) rather than at its centre: a forward peak falling between cell centres is otherwise
/// missed or, falling on one, spikes.
fn cap_average(f: impl Fn(f32) -> f32, alpha: f32, r: f32) -> f32 {
    if r <= 1e-6 {
        return f(alpha.cos());
    }
    let (nr, npsi) = (12, 16);
    let (mut sum, mut wsum) = (0.0f32, 0.0f32);
    for i in 0..nr {
        let rho = (i as f32 + 0.5) / nr as f32 * r;
        let w = rho.sin();
        for j in 0..npsi {
            let psi = (j as f32 + 0.5) / npsi as f32 * std::f32::consts::PI;
            let c = alpha.cos() * rho.cos() + alpha.sin() * rho.sin() * psi.cos();
            sum += w * f(c.clamp(-1.0, 1.0));
            wsum += w;
        }
    }
    sum / wsum
}

/// The radius of the cap with solid angle ω: ω = 2π (1 − cos r).
pub(super) fn cap_radius(omega: f32) -> f32 {
    (1.0 - omega / std::f32::consts::TAU).clamp(-1.0, 1.0).acos()
}

/// Directions to the eye covered by the cell-integrated VSF table: |v.xy| ≤ V_RADIUS (the
/// refracted view directions from above lie within 48.6° of the vertical, sin = 0.75).
pub(super) const V_RADIUS: f32 = 0.8;

/// Half-angle of the second scattering's forward peak about the direction to the eye that
/// the peak pass integrates analytically (the cells integrate the rest of β), radians (12°).
pub(super) const PEAK_CONE: f32 = 0.2094;

/// The VSF map's table: for each cell m and direction to the eye v on an nv × nv grid over
/// v.xy ∈ [−V_RADIUS, V_RADIUS]² (v.z > 0), ∫_cell β(ω·v) dω per band (RGBA), leaving out the
/// peak cone (`Directions::cell_quadrature`). Row m·nv + j, column i. Directions beyond the
/// refraction cone are clamped to its rim.
pub(super) fn cell_vsf_table(dirs: &Directions, iops: &[Iop; 4], nv: usize) -> Vec<f32> {
    let nd = dirs.len();
    let mut out = vec![0f32; nd * nv * nv * 4];
    let points: Vec<(usize, usize)> = (0..nv).flat_map(|j| (0..nv).map(move |i| (i, j))).collect();
    let results: Vec<Vec<[f32; 4]>> = points
        .par_iter()
        .map(|&(i, j)| {
            let v = view_direction(i, j, nv);
            let per_band: Vec<Vec<f32>> = iops
                .iter()
                .map(|iop| dirs.cell_quadrature(iop, v, 8, PEAK_CONE))
                .collect();
            (0..nd).map(|m| [0, 1, 2, 3].map(|b| per_band[b][m])).collect()
        })
        .collect();
    for (p, &(i, j)) in points.iter().enumerate() {
        for m in 0..nd {
            out[((m * nv + j) * nv + i) * 4..][..4].copy_from_slice(&results[p][m]);
        }
    }
    out
}

/// Heights of the floor above a plane in the sun's table where there is a floor.
pub(super) const SUN_FLOOR_LEVELS: usize = 12;

/// Sub-cells per cell of the sun's table (θ × φ, [`Directions::axis_samples`]).
const SUN_SUB: [usize; 2] = [16, 8];

/// The corrected method's table of the sun's light scattered twice toward the eye, summed over
/// the cells: for each plane k, direction to the eye v on the grid of [`cell_vsf_table`] and
/// height h of the floor above the plane, per band (RGBA),
///   J2_sun(z_k, v, h) = E Σ_m Σ_n W_mn(v) F(z_k, w̄_mn(v), L),   L = z_k/(−w̄) going down, h/w̄ up
/// with W_mn and w̄_mn the two nodes of cell m ([`Directions::sun_quadrature`]: ∫ β(axis·ω)
/// β(ω·v) dω over each half of the cell, and its mean ω.z), E and μ the sun's beam (`sun`), F
/// the path integral ([`l1_path_integral`]), the peak cone about v left out. The floor's height
/// h = length_of(l/(H − 1)) on `levels` = H columns blocks (the last ∞; H = 1: no floor).
/// Row k·nv + j, column l·nv + i. The peak pass adds it to each plane once (`peak.frag`), the
/// floor's height taken straight below the sample point.
#[allow(clippy::too_many_arguments)]
pub(super) fn sun_plane_table(
    dirs: &Directions,
    iops: &[Iop; 4],
    nv: usize,
    depths: &[f32],
    (e, mu): ([f32; 4], f32),
    levels: usize,
    scale: f32,
) -> Vec<f32> {
    let width = levels * nv;
    let mut out = vec![0f32; depths.len() * nv * width * 4];
    if e.iter().all(|&x| x <= 0.0) {
        return out;
    }
    let samples: Vec<_> = iops
        .iter()
        .map(|iop| dirs.axis_samples(iop, SUN_SUB[0], SUN_SUB[1]))
        .collect();
    let lookups: Vec<VsfLookup> = iops.iter().map(VsfLookup::new).collect();
    let heights: Vec<f32> = (0..levels)
        .map(|l| {
            if levels == 1 {
                f32::INFINITY
            } else {
                length_of(l as f32 / (levels - 1) as f32, scale)
            }
        })
        .collect();
    let points: Vec<(usize, usize)> = (0..nv).flat_map(|j| (0..nv).map(move |i| (i, j))).collect();
    // F = e^{−c z/μ} (1 − e^{−κL})/κ, κ = c (1 + w/μ): the light going down (its path to the
    // surface z/(−w)) depends on the plane, the light coming up (h/w to the floor) on the level.
    let tail = |kappa: f32, len: f32| -> f32 {
        if kappa.abs() < 1e-7 {
            len
        } else if len.is_infinite() {
            if kappa > 0.0 {
                1.0 / kappa
            } else {
                0.0
            }
        } else {
            -(-kappa * len).exp_m1() / kappa
        }
    };
    // Per view point: [plane][level][band].
    let results: Vec<Vec<Vec<[f32; 4]>>> = points
        .par_iter()
        .map(|&(i, j)| {
            let v = view_direction(i, j, nv);
            let nodes: Vec<Vec<[f32; 2]>> = (0..4)
                .map(|b| {
                    let cells = dirs.sun_quadrature(&lookups[b], &samples[b], v, PEAK_CONE);
                    cells
                        .iter()
                        .flat_map(|c| [[c[0], c[1]], [c[2], c[3]]])
                        .filter(|n| n[0] > 0.0)
                        .collect()
                })
                .collect();
            let c: [f32; 4] = [0, 1, 2, 3].map(|b| iops[b].c());
            let up: Vec<[f32; 4]> = heights
                .iter()
                .map(|&h| {
                    [0, 1, 2, 3].map(|b| {
                        let sum: f32 = nodes[b]
                            .iter()
                            .filter(|n| n[1] >= 0.0)
                            .map(|&[w_sun, w]| {
                                let len = if w > 1e-6 { h / w } else { f32::INFINITY };
                                w_sun * tail(c[b] * (1.0 + w / mu), len)
                            })
                            .sum();
                        e[b] * sum
                    })
                })
                .collect();
            depths
                .iter()
                .map(|&z| {
                    let head_down = [0, 1, 2, 3].map(|b| {
                        let down: f32 = nodes[b]
                            .iter()
                            .filter(|n| n[1] < 0.0)
                            .map(|&[w_sun, w]| w_sun * tail(c[b] * (1.0 + w / mu), z / -w))
                            .sum();
                        ((-c[b] * z / mu).exp(), e[b] * down)
                    });
                    up.iter()
                        .map(|u| [0, 1, 2, 3].map(|b| (head_down[b].0 * (head_down[b].1 + u[b])).min(TABLE_MAX)))
                        .collect()
                })
                .collect()
        })
        .collect();
    for (p, &(i, j)) in points.iter().enumerate() {
        for (k, per_level) in results[p].iter().enumerate() {
            for (l, x) in per_level.iter().enumerate() {
                out[((k * nv + j) * width + l * nv + i) * 4..][..4].copy_from_slice(x);
            }
        }
    }
    out
}

/// The direction to the eye at point (i, j) of the VSF tables' nv × nv grid over v.xy, clamped
/// inside the refraction cone.
fn view_direction(i: usize, j: usize, nv: usize) -> Vec3 {
    let f = |k: usize| -V_RADIUS + 2.0 * V_RADIUS * k as f32 / (nv - 1) as f32;
    let mut xy = Vec2::new(f(i), f(j));
    if xy.length() > 0.95 {
        xy = xy.normalize() * 0.95;
    }
    Vec3::new(xy.x, xy.y, (1.0 - xy.length_squared()).sqrt())
}

/// The beams as a 2-row texture: row 0 (direction of travel, μ), row 1 the irradiance of the
/// group's four bands.
pub(super) fn beam_texture(beams: &[WaterLight], group: usize, nbands: usize) -> Vec<f32> {
    let mut out = vec![0f32; beams.len().max(1) * 2 * 4];
    let w = beams.len().max(1);
    for (j, b) in beams.iter().enumerate() {
        out[j * 4..j * 4 + 4].copy_from_slice(&[b.dir.x, b.dir.y, b.dir.z, b.mu]);
        for k in 0..4 {
            out[(w + j) * 4 + k] = b.e[(group * 4 + k).min(nbands - 1)];
        }
    }
    out
}

/// The path-length parameter of the luminance table: u = L / (L + scale), u = 1 at L = ∞.
fn length_of(u: f32, scale: f32) -> f32 {
    if u >= 1.0 {
        f32::INFINITY
    } else {
        scale * u / (1.0 - u)
    }
}

/// Largest value the luminance table holds (a finite cap for columns past the physical path).
const TABLE_MAX: f32 = 1e30;

/// The luminance table for four bands: row k·n_d + m, column i ↔ L = length_of(i/(N−1)):
///   Σ_j E_j W_jm ∫_0^L e^{−c (z_k + l ω_m.z)/μ_j} e^{−c l} dl
/// divided by ΔΩ_m: L1(z_k, ω_m), the luminance map of Eq. (1).
/// - The thesis method: W_jm = β(ω_j·ω_m) ΔΩ_m for every beam — L1 at the direction itself.
/// - The corrected method: the radiance arriving from cell m averaged over the cell, with
///   W_jm = ∫_cell β(ω_j·ω) dω: the cap-averaged β times ΔΩ_m for the sky's beams; the sun's
///   beam (the grid's axis) is left out, `sun_cell_table` integrating it with the VSF.
#[allow(clippy::too_many_arguments)]
pub(super) fn l1_table(
    dirs: &Directions,
    beams: &[WaterLight],
    iops: &[Iop; 4],
    group: usize,
    depths: &[f32],
    columns: usize,
    scale: f32,
) -> Vec<f32> {
    let nd = dirs.len();
    // W_jm, the first scattering of beam j into cell m (independent of the plane).
    let weights: Vec<Vec<[f32; 4]>> = beams
        .iter()
        .map(|beam| {
            (0..nd)
                .map(|m| {
                    let alpha = beam.dir.dot(dirs.dirs[m]).clamp(-1.0, 1.0).acos();
                    let omega = dirs.solid_angle[m];
                    if dirs.published {
                        [0, 1, 2, 3].map(|b| iops[b].vsf(alpha.cos()) * omega)
                    } else if beam.is_sun {
                        [0.0; 4]
                    } else {
                        let r = cap_radius(omega).min(CAP_R_MAX);
                        [0, 1, 2, 3].map(|b| cap_average(|c| iops[b].vsf(c), alpha, r) * omega)
                    }
                })
                .collect()
        })
        .collect();
    let mut out = vec![0f32; depths.len() * nd * columns * 4];
    for (k, &z) in depths.iter().enumerate() {
        for (m, w) in dirs.dirs.iter().enumerate() {
            for (beam, bw) in beams.iter().zip(&weights) {
                let weight = bw[m].map(|x| x / dirs.solid_angle[m]);
                for i in 0..columns {
                    let len = length_of(i as f32 / (columns - 1) as f32, scale);
                    let row = ((k * nd + m) * columns + i) * 4;
                    for b in 0..4 {
                        let e = beam.e[(group * 4 + b).min(beam.e.len() - 1)];
                        // Columns past the physical path (above the surface, where light
                        // going down would grow back up) can overflow: they are never
                        // looked up, but a filtered lookup beside one must stay finite.
                        let v = e * weight[b] * l1_path_integral(iops[b].c(), z, beam.mu, w.z, len);
                        if v.is_finite() {
                            out[row + b] = (out[row + b] + v).min(TABLE_MAX);
                        }
                    }
                }
            }
        }
    }
    out
}

/// The distance table |P Q_P| for every plane k and direction m with ω_m.z > 0 (light coming
/// up from the floor): a G×G grid of points over `[min, max]` on the plane, row k·n_d + m,
/// column gy·G + gx; 1e30 where the path never meets the floor. Constant depth and infinite
/// water need no grid (G = 1, exact).
pub(super) struct FloorTable {
    /// Grid points G per side.
    pub(super) g: usize,
    /// The grid's corners, metres.
    pub(super) min: Vec2,
    pub(super) max: Vec2,
    /// Distances, metres.
    pub(super) data: Vec<f32>,
}

/// The distance table of `bathy` for `dirs` on the planes at `depths` (metres), on a `g` × `g`
/// grid over [`min`, `max`] (on the pool's threads).
pub(super) fn floor_table(
    bathy: &Bathymetry,
    dirs: &Directions,
    depths: &[f32],
    g: usize,
    min: Vec2,
    max: Vec2,
) -> FloorTable {
    let g = match bathy {
        Bathymetry::Slope { .. } | Bathymetry::Grid(_) => g.max(2),
        _ => 1,
    };
    let nd = dirs.len();
    let mut data = vec![1e30f32; depths.len() * nd * g * g];
    let rows: Vec<(usize, usize)> = (0..depths.len()).flat_map(|k| (0..nd).map(move |m| (k, m))).collect();
    let fill = |(k, m): (usize, usize), out: &mut [f32]| {
        let w = dirs.dirs[m];
        if w.z <= 0.0 {
            return;
        }
        for gy in 0..g {
            for gx in 0..g {
                let f = |i: usize, lo: f32, hi: f32| {
                    if g == 1 {
                        0.0
                    } else {
                        lo + (hi - lo) * i as f32 / (g - 1) as f32
                    }
                };
                let p = Vec3::new(f(gx, min.x, max.x), f(gy, min.y, max.y), -depths[k]);
                out[gy * g + gx] = bathy.ray_distance(p, -w).unwrap_or(1e30);
            }
        }
    };
    data.par_chunks_mut(g * g)
        .enumerate()
        .for_each(|(i, out)| fill(rows[i], out));
    FloorTable { g, min, max, data }
}
