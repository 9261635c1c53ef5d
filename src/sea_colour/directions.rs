//! The n_d = n_θ × n_φ sample directions of Eq. (1) and their weights, in the two methods
//! ([`crate::scene::Method`]).
//!
//! **The weight.** The in-scattering term of the radiative transfer equation is
//! ∫_{4π} β(ω·ω_o) L(ω) dω, and in any spherical coordinates (θ, φ) about an axis,
//! dω = sin θ dθ dφ — so a (θ, φ) grid is weighted by sin θ_m Δθ Δφ, θ being the grid's polar
//! angle. The summary's sin α′ (α′ the scattering angle toward the eye) is the same weight
//! exactly when the grid's polar axis is the reversed viewing direction, so that θ = α′; for a
//! grid about any other axis (the paper's θ, φ are about the vertical) sin α′ would weight the
//! directions by how far they scatter, not by their solid angle, and the sum would not be the
//! integral. Both methods therefore weight by sin θ: the thesis method by the midpoint rule,
//! sin θ_m Δθ Δφ; the corrected method by the cell's exact solid angle
//! ΔΩ_m = (cos θ_i − cos θ_{i+1}) Δφ.
//!
//! **The thesis method's grid** ([`Directions::published`]): the paper's (θ, φ), θ the polar
//! angle from the zenith of the direction the light arrives from, in n_θ equal steps over
//! [0, π] and φ in n_φ equal steps, each direction at its cell's centre. Eq. (1) then samples
//! L1 and β at the n_d centres.
//!
//! **The corrected method's grid** ([`Directions::new`]). Its polar axis is the sun's refracted
//! beam (straight down without a sun): the first scattering of the beam, β(ω_sun·ω), is sharply
//! forward peaked (Petzold: two thirds within 10°), and about this axis it depends on θ only,
//! so each ring's share of it can be integrated exactly ([`Directions::sun_weight`]). The ring
//! edges split the cumulative distribution C(θ) = ½ C_β(θ) + ½ C_iso(θ) in equal steps: half
//! the rings resolve the forward peak, half cover the sphere evenly (C_β: the fraction of
//! scattering within θ; C_iso: of solid angle). The sun's light is integrated with the VSF
//! toward the eye over each cell as one product ([`Directions::sun_quadrature`]): the two
//! peaks, the sun's beam scattered once and β toward the eye, lie in different cells, and the
//! product of their cell averages misses where in a wide cell the VSF puts its weight.
use glam::Vec3;

use crate::optics::water::Iop;

/// The n_d = n_θ × n_φ cells of directions and their centres.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Directions {
    /// Rings n_θ about the axis.
    pub(super) n_theta: usize,
    /// Cells n_φ per ring.
    pub(super) n_phi: usize,
    /// Ring edges θ_0 = 0 < … < θ_{n_θ} = π, radians.
    pub(super) edges: Vec<f32>,
    /// Unit directions (of travel of the light L1 carries), ring-major: m = i·n_φ + j.
    pub(super) dirs: Vec<Vec3>,
    /// The solid-angle weight of each cell, sr: exact (corrected), sin θ_m Δθ Δφ (published).
    pub(super) solid_angle: Vec<f32>,
    /// The thesis's (θ, φ) grid about the vertical, sampled at the centres.
    pub(super) published: bool,
    axis: Vec3,
}

/// A sub-cell of [`Directions::axis_samples`]: its centre and β(axis·ω) dω over it (m⁻¹).
#[derive(Clone, Copy, Debug)]
pub(super) struct AxisSample {
    /// Unit direction of travel.
    pub(super) dir: Vec3,
    /// β(axis·ω) dω, m⁻¹.
    pub(super) weight: f32,
}

/// β by angle on a fine table over u = sin(θ/2) (θ steps of 0.03° at the forward peak),
/// linear between entries: the fast β of the tables' quadratures.
pub(super) struct VsfLookup {
    table: Vec<f32>,
}

impl VsfLookup {
    const ENTRIES: usize = 4096;

    pub(super) fn new(iop: &Iop) -> VsfLookup {
        let n = Self::ENTRIES;
        let table = (0..n)
            .map(|i| {
                let u = i as f32 / (n - 1) as f32;
                iop.vsf(1.0 - 2.0 * u * u)
            })
            .collect();
        VsfLookup { table }
    }

    /// β at the angle of cosine `cos`, m⁻¹ sr⁻¹.
    pub(super) fn at(&self, cos: f32) -> f32 {
        let x = (0.5 - 0.5 * cos).clamp(0.0, 1.0).sqrt() * (Self::ENTRIES - 1) as f32;
        let i = (x as usize).min(Self::ENTRIES - 2);
        let w = x - i as f32;
        self.table[i] + w * (self.table[i + 1] - self.table[i])
    }
}

/// Cumulative fraction of scattering within θ of the forward direction, on a fine table.
pub(super) struct Cdf {
    theta: Vec<f64>,
    frac: Vec<f64>,
}

impl Cdf {
    pub(super) fn new(iop: &Iop) -> Cdf {
        // Log-spaced from 1e-4 rad to π, fine enough for Petzold's peak.
        let n = 4000;
        let (lo, hi) = (1e-4f64.ln(), std::f64::consts::PI.ln());
        let mut theta = vec![0.0];
        theta.extend((0..n).map(|i| (lo + (hi - lo) * i as f64 / (n - 1) as f64).exp()));
        let mut frac = vec![0.0; theta.len()];
        for i in 1..theta.len() {
            let (a, b) = (theta[i - 1], theta[i]);
            let m = 0.5 * (a + b);
            let p = iop.phase(m.cos() as f32) as f64;
            frac[i] = frac[i - 1] + p * 2.0 * std::f64::consts::PI * (a.cos() - b.cos());
        }
        let total = frac[frac.len() - 1];
        frac.iter_mut().for_each(|f| *f /= total);
        Cdf { theta, frac }
    }

    /// ½ C_β + ½ C_iso at θ.
    fn mixed(&self, th: f64) -> f64 {
        0.5 * self.fraction(th) + 0.5 * (1.0 - th.cos()) / 2.0
    }

    /// C_β(θ): the fraction of scattering within θ of the forward direction.
    pub(super) fn fraction(&self, th: f64) -> f64 {
        let i = self.theta.partition_point(|&t| t < th).clamp(1, self.theta.len() - 1);
        let (a, b) = (self.theta[i - 1], self.theta[i]);
        let w = ((th - a) / (b - a)).clamp(0.0, 1.0);
        self.frac[i - 1] + w * (self.frac[i] - self.frac[i - 1])
    }

    /// θ with C_β(θ) = u: the scattering angle at cumulative fraction u of the phase function.
    #[cfg(test)]
    fn invert_phase(&self, u: f64) -> f64 {
        let i = self.frac.partition_point(|&f| f < u).clamp(1, self.frac.len() - 1);
        let (a, b) = (self.frac[i - 1], self.frac[i]);
        let w = if b > a {
            ((u - a) / (b - a)).clamp(0.0, 1.0)
        } else {
            0.0
        };
        self.theta[i - 1] + w * (self.theta[i] - self.theta[i - 1])
    }

    fn invert(&self, u: f64) -> f64 {
        let (mut lo, mut hi) = (0.0, std::f64::consts::PI);
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if self.mixed(mid) < u {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    }
}

/// An orthonormal frame (u, v, axis).
fn frame(axis: Vec3) -> (Vec3, Vec3) {
    let helper = if axis.x.abs() < 0.9 { Vec3::X } else { Vec3::Y };
    let u = axis.cross(helper).normalize();
    (u, axis.cross(u))
}

impl Directions {
    /// The grid about `axis` (the sun's refracted beam), ring edges from `iop`'s phase function
    /// (the band in the middle of the spectrum stands for all: the Petzold shape is the same
    /// at every wavelength, only the molecular share changes).
    pub(super) fn new(axis: Vec3, iop: &Iop, n_theta: usize, n_phi: usize) -> Directions {
        let cdf = Cdf::new(iop);
        let mut edges: Vec<f32> = (0..=n_theta)
            .map(|i| cdf.invert(i as f64 / n_theta as f64) as f32)
            .collect();
        edges[0] = 0.0;
        edges[n_theta] = std::f32::consts::PI;
        let (u, v) = frame(axis);
        let dphi = std::f32::consts::TAU / n_phi as f32;
        let mut dirs = Vec::with_capacity(n_theta * n_phi);
        let mut solid_angle = Vec::with_capacity(n_theta * n_phi);
        for i in 0..n_theta {
            let th = cdf.invert((i as f64 + 0.5) / n_theta as f64) as f32;
            let omega = (edges[i].cos() - edges[i + 1].cos()) * dphi;
            for j in 0..n_phi {
                let ph = (j as f32 + 0.5) * dphi;
                dirs.push((axis * th.cos() + (u * ph.cos() + v * ph.sin()) * th.sin()).normalize());
                solid_angle.push(omega);
            }
        }
        Directions {
            n_theta,
            n_phi,
            edges,
            dirs,
            solid_angle,
            published: false,
            axis,
        }
    }

    /// The thesis method's grid: θ_i = (i + ½) π / n_θ from the zenith (the direction the
    /// light comes from; ω_m is its direction of travel), φ_j = (j + ½) 2π / n_φ, weighted by
    /// sin θ_i Δθ Δφ (the midpoint rule of dω = sin θ dθ dφ).
    pub(super) fn published(n_theta: usize, n_phi: usize) -> Directions {
        let (dth, dphi) = (
            std::f32::consts::PI / n_theta as f32,
            std::f32::consts::TAU / n_phi as f32,
        );
        let mut dirs = Vec::with_capacity(n_theta * n_phi);
        let mut solid_angle = Vec::with_capacity(n_theta * n_phi);
        for i in 0..n_theta {
            let th = (i as f32 + 0.5) * dth;
            for j in 0..n_phi {
                let ph = (j as f32 + 0.5) * dphi;
                let from = Vec3::new(th.sin() * ph.cos(), th.sin() * ph.sin(), th.cos());
                dirs.push(-from);
                solid_angle.push(th.sin() * dth * dphi);
            }
        }
        Directions {
            n_theta,
            n_phi,
            edges: (0..=n_theta).map(|i| i as f32 * dth).collect(),
            dirs,
            solid_angle,
            published: true,
            axis: Vec3::Z,
        }
    }

    /// n_d.
    pub(super) fn len(&self) -> usize {
        self.dirs.len()
    }

    /// ∫ over cell m of β(axis·ω) dω for a VSF symmetric about the axis: the ring's share of
    /// the first scattering of a beam along the axis, split evenly over its n_φ cells.
    pub(super) fn sun_weight(&self, m: usize, iop: &Iop) -> f32 {
        let i = m / self.n_phi;
        let (a, b) = (self.edges[i] as f64, self.edges[i + 1] as f64);
        let steps = 256;
        // Substeps in log(θ) inside the ring where it starts near 0 (the peak), else linear.
        let mut sum = 0.0f64;
        for s in 0..steps {
            let (t0, t1) = if a < 1e-6 {
                let lo = 1e-6f64;
                let f = |k: usize| {
                    if k == 0 {
                        0.0
                    } else {
                        lo * (b / lo).powf(k as f64 / steps as f64)
                    }
                };
                (f(s), f(s + 1))
            } else {
                (
                    a + (b - a) * s as f64 / steps as f64,
                    a + (b - a) * (s + 1) as f64 / steps as f64,
                )
            };
            let m = 0.5 * (t0 + t1);
            sum += iop.vsf(m.cos() as f32) as f64 * 2.0 * std::f64::consts::PI * (t0.cos() - t1.cos());
        }
        (sum / self.n_phi as f64) as f32
    }

    /// ∫ over every cell m of β(ω·v) dω for a direction v to the eye, leaving out the cone of
    /// half-angle `cone` about v (the peak pass integrates it analytically): `sub` × `sub`
    /// midpoint sub-cells per cell in (θ, φ) about the grid's axis. Outside the cone β(ω·v)
    /// is smooth on the sub-cells' scale, and the sub-cells resolve the smallest cells near the
    /// axis, whose luminance (the sun's forward-scattered light) is the largest.
    pub(super) fn cell_quadrature(&self, iop: &Iop, v: Vec3, sub: usize, cone: f32) -> Vec<f32> {
        let (u, w) = frame(self.axis);
        let dphi = std::f32::consts::TAU / self.n_phi as f32;
        let cos_cone = cone.cos();
        let mut out = vec![0f32; self.len()];
        for i in 0..self.n_theta {
            let (t0, t1) = (self.edges[i], self.edges[i + 1]);
            for a in 0..sub {
                let ta = t0 + (t1 - t0) * a as f32 / sub as f32;
                let tb = t0 + (t1 - t0) * (a + 1) as f32 / sub as f32;
                let tm = 0.5 * (ta + tb);
                let d_omega = (ta.cos() - tb.cos()) * dphi / sub as f32;
                let (st, ct) = tm.sin_cos();
                for j in 0..self.n_phi {
                    let mut sum = 0.0;
                    for k in 0..sub {
                        let ph = (j as f32 + (k as f32 + 0.5) / sub as f32) * dphi;
                        let d = self.axis * ct + (u * ph.cos() + w * ph.sin()) * st;
                        let c = d.dot(v);
                        if c <= cos_cone {
                            sum += iop.vsf(c);
                        }
                    }
                    out[i * self.n_phi + j] += sum * d_omega;
                }
            }
        }
        out
    }

    /// The sun's light scattered toward the eye, cell by cell: for a beam along the grid's axis
    /// and a direction v to the eye, per cell m
    ///   W_m = ∫_cell β(axis·ω) β(ω·v) dω            (m⁻² sr⁻¹)
    /// as two nodes, the cell's directions split at the W-weighted median of ω.z: each half's
    /// W and its W-weighted mean ω.z, where the path integral of the beam's light toward the
    /// sample point is evaluated (smooth in ω.z, but curved over a wide cell: one node at the
    /// mean leaves 1–3%). The cone of half-angle `cone` about v is left out (the peak pass
    /// integrates it). `samples` holds the first factor on the sub-cells
    /// ([`Directions::axis_samples`]). Per cell: [W_1, w̄_1, W_2, w̄_2].
    pub(super) fn sun_quadrature(&self, vsf: &VsfLookup, samples: &[AxisSample], v: Vec3, cone: f32) -> Vec<[f32; 4]> {
        let cos_cone = cone.cos();
        let per_cell = samples.len() / self.len();
        let mut kept: Vec<(f32, f64)> = Vec::with_capacity(per_cell);
        samples
            .chunks(per_cell)
            .map(|cell| {
                kept.clear();
                kept.extend(cell.iter().filter_map(|s| {
                    let c = s.dir.dot(v);
                    (c <= cos_cone).then(|| (s.dir.z, (s.weight * vsf.at(c)) as f64))
                }));
                kept.sort_by(|a, b| a.0.total_cmp(&b.0));
                let total: f64 = kept.iter().map(|k| k.1).sum();
                let mut nodes = [(0.0f64, 0.0f64); 2];
                let mut below = 0.0;
                for &(w, x) in &kept {
                    // The share of x below the median goes to node 0, the rest to node 1.
                    let lo = (0.5 * total - below).clamp(0.0, x);
                    below += x;
                    nodes[0].0 += lo;
                    nodes[0].1 += lo * w as f64;
                    nodes[1].0 += x - lo;
                    nodes[1].1 += (x - lo) * w as f64;
                }
                let mean = |(w, wz): (f64, f64)| if w > 0.0 { (wz / w) as f32 } else { 0.0 };
                [nodes[0].0 as f32, mean(nodes[0]), nodes[1].0 as f32, mean(nodes[1])]
            })
            .collect()
    }

    /// The sub-cells of [`Directions::sun_quadrature`], cell-major: each sub-cell's centre
    /// direction and β(axis·ω) dω there (m⁻¹), scaled so that each cell's sub-cells sum to its
    /// exact share of the beam's scattering ([`Directions::sun_weight`]).
    pub(super) fn axis_samples(&self, iop: &Iop, sub_theta: usize, sub_phi: usize) -> Vec<AxisSample> {
        let (u, w) = frame(self.axis);
        let dphi = std::f32::consts::TAU / self.n_phi as f32;
        let mut out = Vec::with_capacity(self.len() * sub_theta * sub_phi);
        for i in 0..self.n_theta {
            let (a, b) = (self.edges[i] as f64, self.edges[i + 1] as f64);
            let edge = |k: usize| {
                let f = k as f64 / sub_theta as f64;
                if a < 1e-6 {
                    if k == 0 {
                        0.0
                    } else {
                        1e-4 * (b / 1e-4).powf(f)
                    }
                } else {
                    a + (b - a) * f
                }
            };
            for j in 0..self.n_phi {
                let start = out.len();
                for s in 0..sub_theta {
                    let (t0, t1) = (edge(s), edge(s + 1));
                    let tm = 0.5 * (t0 + t1);
                    let d_omega = (t0.cos() - t1.cos()) * dphi as f64 / sub_phi as f64;
                    let beta = iop.vsf(tm.cos() as f32) as f64 * d_omega;
                    let (st, ct) = (tm.sin() as f32, tm.cos() as f32);
                    for k in 0..sub_phi {
                        let ph = (j as f32 + (k as f32 + 0.5) / sub_phi as f32) * dphi;
                        let dir = self.axis * ct + (u * ph.cos() + w * ph.sin()) * st;
                        out.push(AxisSample {
                            dir,
                            weight: beta as f32,
                        });
                    }
                }
                let sum: f32 = out[start..].iter().map(|s| s.weight).sum();
                let exact = self.sun_weight(i * self.n_phi + j, iop);
                if sum > 0.0 {
                    out[start..].iter_mut().for_each(|s| s.weight *= exact / sum);
                }
            }
        }
        out
    }

    /// ∫ of β over the cone of half-angle `cone` about the forward direction (m⁻¹).
    pub(super) fn peak_scattering(iop: &Iop, cone: f32) -> f32 {
        iop.b * Cdf::new(iop).fraction(cone as f64) as f32
    }

    /// The cell m containing direction ω.
    #[cfg(test)]
    fn cell_of(&self, w: Vec3) -> usize {
        let th = w.dot(self.axis).clamp(-1.0, 1.0).acos();
        let i = self.edges.partition_point(|&e| e <= th).clamp(1, self.n_theta) - 1;
        let (u, v) = frame(self.axis);
        let ph = w.dot(v).atan2(w.dot(u)).rem_euclid(std::f32::consts::TAU);
        let j = ((ph / std::f32::consts::TAU * self.n_phi as f32) as usize).min(self.n_phi - 1);
        i * self.n_phi + j
    }

    /// ∫ over every cell m of β(ω·v) dω, for a direction v to the eye: the phase function about
    /// v sampled by its own cumulative distribution (`rings` × `azimuths` stratified directions,
    /// each carrying b / count), each direction credited to its cell. The sum over the cells is
    /// b exactly, however sharp the forward peak.
    /// Scattering within `cone` of v is left out (`peak.rs` integrates it analytically). A check
    /// of [`Directions::cell_quadrature`], which the VSF map's table uses.
    #[cfg(test)]
    fn cell_integrals(&self, iop: &Iop, v: Vec3, rings: usize, azimuths: usize, cone: f32) -> Vec<f32> {
        let cdf = Cdf::new(iop);
        let mut out = vec![0f32; self.len()];
        let (a, b) = frame(v);
        let w = iop.b / (rings * azimuths) as f32;
        let u0 = cdf.fraction(cone as f64);
        let w = w * (1.0 - u0 as f32);
        for r in 0..rings {
            let th = cdf.invert_phase(u0 + (1.0 - u0) * (r as f64 + 0.5) / rings as f64) as f32;
            let (st, ct) = th.sin_cos();
            for k in 0..azimuths {
                let ph = (k as f32 + 0.5) / azimuths as f32 * std::f32::consts::TAU;
                let d = v * ct + (a * ph.cos() + b * ph.sin()) * st;
                out[self.cell_of(d)] += w;
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::optics::phase::{PetzoldStation, PhaseFunction};
    use crate::optics::water::WaterModel;

    fn iop() -> Iop {
        WaterModel::Custom {
            a: 0.05,
            b: 0.2,
            phase: PhaseFunction::Petzold(PetzoldStation::ClearOcean),
        }
        .iop(500.0)
    }

    #[test]
    fn cells_tile_the_sphere() {
        let d = Directions::new(Vec3::new(0.3, 0.1, -0.9).normalize(), &iop(), 8, 16);
        let total: f32 = d.solid_angle.iter().sum();
        assert!((total - 4.0 * std::f32::consts::PI).abs() < 1e-4, "{total}");
        assert!(d.edges.windows(2).all(|w| w[1] > w[0]));
        assert!(d.dirs.iter().all(|v| (v.length() - 1.0).abs() < 1e-5));
        // Half the rings resolve the forward peak: the first edges are small angles.
        assert!(d.edges[1] < 0.05, "{:?}", d.edges);
    }

    #[test]
    fn cell_integrals_partition_b() {
        let i = iop();
        let d = Directions::new(Vec3::new(0.2, 0.0, -0.98).normalize(), &i, 8, 16);
        let v = Vec3::new(0.1, 0.3, 0.95).normalize();
        let w = d.cell_integrals(&i, v, 128, 32, 0.0);
        let total: f32 = w.iter().sum();
        assert!((total - i.b).abs() < 1e-4 * i.b, "{total}");
        let cone = 0.2;
        let rest: f32 = d.cell_integrals(&i, v, 128, 32, cone).iter().sum();
        let peak = Directions::peak_scattering(&i, cone);
        assert!((rest + peak - i.b).abs() < 1e-4 * i.b, "{rest} + {peak} vs {}", i.b);
        let quad: f32 = d.cell_quadrature(&i, v, 8, cone).iter().sum();
        assert!(
            (quad + peak - i.b).abs() < 0.01 * i.b,
            "quadrature {quad} + {peak} vs {}",
            i.b
        );
        // The forward peak lands in the cell containing v.
        let m = d.cell_of(v);
        assert!(w[m] > 0.3 * i.b, "peak cell holds {} of b = {}", w[m], i.b);
        for m in 0..d.len() {
            assert_eq!(d.cell_of(d.dirs[m]), m, "cell centre {m}");
        }
    }

    #[test]
    fn sun_weights_sum_to_b() {
        let i = iop();
        let d = Directions::new(Vec3::NEG_Z, &i, 8, 16);
        let total: f32 = (0..d.len()).map(|m| d.sun_weight(m, &i)).sum();
        assert!((total - i.b).abs() < 2e-3 * i.b, "{total} vs b = {}", i.b);
    }
}
